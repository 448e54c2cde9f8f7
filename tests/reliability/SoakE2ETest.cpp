// Soak of the real kiosk: a played session of 100,000 frames (55 minutes of
// simulated time at 30 Hz) at the smallest window, 64x64, on SDL's offscreen
// driver. Every 20 simulated seconds the session turns the camera, steps to
// the next mode, deflects the stick in it, takes the mode's option, moves
// to the next pane, then holds button 1 to reset the view and the effects
// and rests: the panes, the effect LUTs, the overlays and the persistence
// keep working, and the kiosk comes back to the same states again and
// again (a cycle through all modes), so a leak cannot pass for new states
// (llvmpipe compiles and keeps a shader variant per new state).
//
// Measured from outside, in /proc/PID: resident memory (VmRSS) and open
// file descriptors, sampled five times a second. After the warm-up (the
// first fifth of the run) the floor of resident memory must rise by less
// than 2 MB and that of the descriptor count not at all. From inside: the
// kiosk's --resource-report line every 1000 frames gives the GL names its
// RAII owners hold, per kind (render/GlObjects.h). After the warm-up no
// kind may rise above the highest count of the warm-up, the textures that
// are not text must stay exactly as many, and those of text (they come and
// go with the UI painter's cache) within the cache's bound. The test prints
// the figures; what they showed over time is in bench/README.md.
#include "KioskProcess.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/SceneText.h"
#include "kiosk/ui/SessionFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

namespace volfocus {
namespace {

namespace fs = std::filesystem;
using namespace reliability;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 100'000;
constexpr std::int64_t kFrameUs = 33'333;

// The session: per 600 frames (20 s), a camera turn, the next mode, a
// deflection in it, the mode's option, another pane, a reset, then rest.
ui::Session soakSession() {
    const CtaPhantom phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny)).value();
    ui::Session s;
    s.caseId = "phantom-tiny";
    s.initialView = ui::viewStateText(ui::makeScene(s.caseId, phantom.volume.geometry(), phantom.defaultFocus));
    auto event = [&](std::int64_t frame, input::InputType type) {
        ui::SessionLine l;
        l.event.type = type;
        l.event.device = input::DeviceClass::Joystick;
        l.event.timeUs = frame * kFrameUs;
        return l;
    };
    auto axes = [&](std::int64_t frame, double x, double y) {
        ui::SessionLine l = event(frame, input::InputType::Axes);
        l.event.axes[0] = x;
        l.event.axes[1] = y;
        s.lines.push_back(l);
    };
    auto button = [&](std::int64_t frame, int b, bool pressed) {
        ui::SessionLine l = event(frame, input::InputType::Button);
        l.event.button = b;
        l.event.pressed = pressed;
        s.lines.push_back(l);
    };
    for (std::int64_t f = 0; f < kFrames; ++f) {
        switch (f % 600) {
        case 10: axes(f, 0.6, 0.0); break;  // turn
        case 70: axes(f, 0.0, 0.0); break;
        case 100: button(f, 0, true); break;  // next mode (a tap, far below the 1.5 s hold)
        case 103: button(f, 0, false); break;
        case 130: axes(f, 0.3, -0.4); break;  // deflect in that mode
        case 160: axes(f, 0.0, 0.0); break;
        case 200: button(f, 1, true); break;  // the mode's option
        case 203: button(f, 1, false); break;
        case 260: button(f, 3, true); break;  // next pane
        case 263: button(f, 3, false); break;
        case 400: button(f, 0, true); break;  // held 2 s: reset view, magnification, effects
        case 460: button(f, 0, false); break;
        default: break;
        }
        ui::SessionLine tick;
        tick.tick = true;
        tick.dtUs = f == 0 ? 0 : kFrameUs;
        s.lines.push_back(tick);
    }
    return s;
}

struct Sample {
    double seconds;
    long rssKb;
    long fds;
};

long rssKb(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    return -1;
}

long fdCount(pid_t pid) {
    std::error_code ec;
    long n = 0;
    for (fs::directory_iterator it("/proc/" + std::to_string(pid) + "/fd", ec), end; !ec && it != end; it.increment(ec))
        ++n;
    return ec ? -1 : n;
}

// One --resource-report line: "Frame F: live GL objects T textures, B
// buffers, F framebuffers, R renderbuffers, V vertex arrays, S shaders, P
// programs (C cached text textures); D open file descriptors; K kB resident."
struct Report {
    long frame = 0;
    std::array<long, 7> gl{};  // in the order of render::GlKind
    long texts = 0, fds = 0;
};
constexpr std::array<const char*, 7> kGlKinds{"textures",      "buffers", "framebuffers", "renderbuffers",
                                              "vertex arrays", "shaders", "programs"};

std::vector<Report> resourceReports(const std::string& log) {
    static const std::regex line(
        "Frame ([0-9]+): live GL objects ([0-9]+) textures, ([0-9]+) buffers, ([0-9]+) framebuffers, ([0-9]+) "
        "renderbuffers, ([0-9]+) vertex arrays, ([0-9]+) shaders, ([0-9]+) programs \\(([0-9]+) cached text "
        "textures\\); ([0-9]+) open file descriptors");
    std::vector<Report> out;
    for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it) {
        Report r;
        r.frame = std::stol((*it)[1]);
        for (std::size_t k = 0; k < r.gl.size(); ++k) r.gl[k] = std::stol((*it)[2 + k]);
        r.texts = std::stol((*it)[9]);
        r.fds = std::stol((*it)[10]);
        out.push_back(r);
    }
    return out;
}

TEST(SoakE2ETest, HundredThousandFramesLeakNeitherMemoryNorFileDescriptors) {
    const fs::path dir = freshDir("soak");
    ASSERT_TRUE(writeFileAtomically(dir / "soak-session.txt", ui::toText(soakSession())).ok());

    const auto start = Clock::now();
    std::vector<Sample> samples;
    int code = -1;
    {
        // A few frames more than the session: the load comes first.
        KioskProcess kiosk({"--windowed", "64x64", "--no-evdev", "--timing", "--state-dir", (dir / "state").string(),
                            "--play", (dir / "soak-session.txt").string(), "--frames", std::to_string(kFrames + 300),
                            "--resource-report", "1000"},
                           dir / "log");
        while (kiosk.alive()) {
            const Sample s{std::chrono::duration<double>(Clock::now() - start).count(), rssKb(kiosk.pid()),
                           fdCount(kiosk.pid())};
            if (s.rssKb > 0 && s.fds > 0) samples.push_back(s);
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
        code = kiosk.wait();
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const std::string log = slurp(dir / "log");
    ASSERT_EQ(code, 0) << log;
    ASSERT_GE(samples.size(), 10u) << "too short a run to sample: " << log;

    // --timing: "<n> frames showing the case at 64x64 on <renderer>: median frame <ms> ms; ..."
    long shown = 0;
    double frameMs = 0;
    const auto at = log.find(" frames showing the case");
    if (at != std::string::npos) {
        const auto begin = log.rfind('\n', at);
        shown = std::strtol(log.c_str() + (begin == std::string::npos ? 0 : begin + 1), nullptr, 10);
        const auto median = log.find("median frame ", at);
        if (median != std::string::npos) frameMs = std::strtod(log.c_str() + median + 13, nullptr);
    }
    EXPECT_GE(shown, kFrames) << log;

    // The floor of each tenth of the run: the smallest value sampled in it.
    // Transient allocations (a render target re-made when the 3D pane
    // drops to the interactive level, a temporary file while the view is
    // saved) come and go between samples; a leak raises the floor.
    std::vector<long> rssFloor(10, -1), fdFloor(10, -1);
    long peakRss = 0, peakFds = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const std::size_t tenth = std::min<std::size_t>(9, i * 10 / samples.size());
        auto lower = [](long& floor, long v) { floor = floor < 0 ? v : std::min(floor, v); };
        lower(rssFloor[tenth], samples[i].rssKb);
        lower(fdFloor[tenth], samples[i].fds);
        peakRss = std::max(peakRss, samples[i].rssKb);
        peakFds = std::max(peakFds, samples[i].fds);
    }
    // Warm-up: the first two tenths.
    const long warmRss = rssFloor[2], warmFds = fdFloor[2];
    long endRss = 0, endFds = 0;
    std::string trend;
    for (std::size_t t = 2; t < 10; ++t) {
        endRss = std::max(endRss, rssFloor[t]);
        endFds = std::max(endFds, fdFloor[t]);
        trend += volfocus::format(" {}", rssFloor[t]);
    }
    std::printf("soak: %ld frames showing the case at 64x64 in %.0f s (median frame %.2f ms), %zu samples\n", shown,
                seconds, frameMs, samples.size());
    std::printf("soak: resident memory floor per tenth after warm-up (kB):%s; growth %+ld kB (limit 2048 kB); "
                "transient peak %ld kB\n",
                trend.c_str(), endRss - warmRss, peakRss);
    std::printf("soak: open file descriptors after warm-up %ld, highest floor later %ld, transient peak %ld\n", warmFds,
                endFds, peakFds);
    EXPECT_LT(endRss - warmRss, 2048) << "resident memory grew";
    EXPECT_LE(endFds, warmFds) << "file descriptors leaked";

    // Live GL objects, as the kiosk's owners count them: the highest count
    // of the warm-up (its first fifth) against the highest later.
    const std::vector<Report> reports = resourceReports(log);
    ASSERT_GE(reports.size(), static_cast<std::size_t>(kFrames / 1000)) << log;
    const long warmUpEnd = reports.back().frame / 5;
    std::array<long, 7> warmGl{}, laterGl{};
    long warmOther = -1, texts = 0, warmFdsInside = 0, laterFdsInside = 0;
    std::string otherChanges;
    for (const Report& r : reports) {
        auto& gl = r.frame <= warmUpEnd ? warmGl : laterGl;
        for (std::size_t k = 0; k < gl.size(); ++k) gl[k] = std::max(gl[k], r.gl[k]);
        texts = std::max(texts, r.texts);
        long& fds = r.frame <= warmUpEnd ? warmFdsInside : laterFdsInside;
        fds = std::max(fds, r.fds);
        const long other = r.gl[0] - r.texts;  // textures that are not text: volume, LUTs, pane targets
        if (r.frame <= warmUpEnd) warmOther = other;
        else if (other != warmOther) otherChanges += volfocus::format(" frame {}: {};", r.frame, other);
    }
    std::string figures;
    for (std::size_t k = 0; k < kGlKinds.size(); ++k)
        figures += volfocus::format("{}{} {} -> {}", k == 0 ? "" : ", ", kGlKinds[k], warmGl[k], laterGl[k]);
    std::printf("soak: live GL objects, highest in the warm-up -> highest later (%zu reports): %s; at most %ld "
                "cached text textures; %ld other textures after warm-up%s; descriptors %ld -> %ld\n",
                reports.size(), figures.c_str(), texts, warmOther, otherChanges.empty() ? ", unchanged" : "",
                warmFdsInside, laterFdsInside);
    // Textures: those of text are bounded by the UI painter's cache and its
    // spares (kiosk/app/UiPainter.h: 256 + 64); how many strings a frame shows
    // depends on timing (a notice stays 3 s of wall time), so their count
    // is held to that bound, and every other texture to an exact count.
    for (std::size_t k = 1; k < kGlKinds.size(); ++k)
        EXPECT_LE(laterGl[k], warmGl[k]) << "GL " << kGlKinds[k] << " leaked";
    EXPECT_LE(texts, 256 + 64) << "the UI painter's text textures are not bounded";
    EXPECT_TRUE(otherChanges.empty()) << "textures other than text changed in number:" << otherChanges;
    EXPECT_LE(laterFdsInside, warmFdsInside) << "file descriptors leaked (the kiosk's own count)";

    // It played the case to the end and saved a view of it.
    const std::string state = slurp(dir / "state" / "view-state.txt");
    EXPECT_EQ(state.rfind("volfocus-kiosk-state 1\ncase phantom-tiny\n", 0), 0u) << state;
    fs::remove_all(dir);
}

}  // namespace
}  // namespace volfocus
