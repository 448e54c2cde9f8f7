// The real volfocus-kiosk binary on SDL's offscreen video driver (a GLES 3
// context through EGL on Mesa llvmpipe), driven by virtual SDL joysticks
// and recorded 3D-mouse streams; the test reads the state it reports after
// every frame (--status) and the frames it writes (--frames-out).
#include "core/CtaPhantom.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/PngImage.h"
#include "kiosk/ui/ModeMenu.h"
#include "kiosk/ui/ScreenLayout.h"
#include "support/ChildProcess.h"
#include "support/Orthanc.h"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <csignal>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace volfocus;
using io::CaseInfo, io::readPng, io::writeCase;

namespace {

const std::string kKiosk = VOLFOCUS_KIOSK_BINARY;
const std::string kImport = VOLFOCUS_IMPORT_BINARY;
const std::string kSender = VOLFOCUS_OUTBOX_BINARY;
const fs::path kData = fs::path(VOLFOCUS_SOURCE_DIR) / "tests/kiosk/data";

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("volfocus-e2e-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

using volfocus::testing::ChildProcess;
using volfocus::testing::runTool;
using volfocus::testing::slurp;

int runKiosk(const std::string& args, const fs::path& log) {
    return runTool("SDL_VIDEODRIVER=offscreen " + kKiosk + " --windowed 320x240 --no-evdev " + args, log);
}

// The kiosk headless (SDL's offscreen driver) at 320 x 240, its output in `log`.
ChildProcess startKiosk(const std::vector<std::string>& args, const fs::path& log,
                        ChildProcess::Environment environment = {}) {
    environment.push_back({"SDL_VIDEODRIVER", "offscreen"});
    std::vector<std::string> all{"--windowed", "320x240", "--no-evdev"};
    all.insert(all.end(), args.begin(), args.end());
    return ChildProcess(kKiosk, all, log, environment);
}

// The --status file: "frame", "state", "mode" and the view-state lines.
struct Status {
    std::map<std::string, std::string> lines;
    std::string view;  // from "volfocus-view 1" on

    std::vector<double> values(const std::string& key) const {
        std::vector<double> out;
        auto it = lines.find(key);
        if (it == lines.end()) return out;
        std::istringstream in(it->second);
        for (std::string w; in >> w;) out.push_back(std::strtod(w.c_str(), nullptr));
        return out;
    }
    std::string word(const std::string& key) const {
        auto it = lines.find(key);
        if (it == lines.end()) return "";
        return it->second.substr(0, it->second.find(' '));
    }
};

Status readStatus(const fs::path& p) {
    Status s;
    const std::string text = slurp(p);
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const auto space = line.find(' ');
        if (space == std::string::npos) continue;
        s.lines[line.substr(0, space)] = line.substr(space + 1);
    }
    const auto at = text.find("volfocus-view 1");
    if (at != std::string::npos) s.view = text.substr(at);
    return s;
}

std::string writeScript(const fs::path& dir, const std::string& text) {
    const fs::path p = dir / "joystick.script";
    std::ofstream(p) << text;
    return p.string();
}

// The kiosk driven by a joystick script: its status, state, frames and log
// in `dir`.
ChildProcess startScriptedKiosk(const fs::path& dir, const std::string& scriptPath) {
    return startKiosk({"--joystick-script", scriptPath, "--state-dir", (dir / "state").string(), "--status",
                       (dir / "status").string(), "--frames-out", (dir / "frames").string()},
                      dir / "log");
}

// Mean colour of a box of a frame.
glm::dvec3 meanColour(const Image& image, int x0, int y0, int x1, int y1) {
    glm::dvec3 sum(0.0);
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
            const std::uint8_t* p = image.row(y) + 4 * x;
            sum += glm::dvec3(p[0], p[1], p[2]);
            ++n;
        }
    return n ? sum / double(n) : sum;
}

// Spread of the green channel in a box: an opaque surface is flat, vessels
// seen through a cleared skull are not.
double greenSpread(const Image& image, int x0, int y0, int x1, int y1) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
            const double g = image.row(y)[4 * x + 1];
            sum += g;
            sum2 += g * g;
            ++n;
        }
    if (n == 0) return 0;
    const double mean = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

std::string frameName(long frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05ld.png", frame);
    return name;
}

// Taps of button b at time t ms (down for 100 ms).
std::string tap(int t, int b) {
    return std::to_string(t) + " button " + std::to_string(b) + " 1\n" + std::to_string(t + 100) + " button " +
           std::to_string(b) + " 0\n";
}

// The joystick choosing `mode` in the mode menu from time t ms: a tap of
// button 0 opens it, then the group's direction and the mode's
// (ui::menuPlace), each pushed for 150 ms and let go for 150 ms. Returns
// the time after it.
int chooseMode(std::string& script, int t, ui::Mode mode) {
    script += tap(t, 0);
    t += 250;
    const ui::MenuPlace place = ui::menuPlace(mode);
    for (const ui::Direction d : {place.group, place.slot}) {
        const int axis = d == ui::Direction::Right || d == ui::Direction::Left ? 0 : 1;
        const int value = d == ui::Direction::Right || d == ui::Direction::Down ? 32767 : -32767;  // SDL's y grows down
        script += std::to_string(t) + " axis " + std::to_string(axis) + " " + std::to_string(value) + "\n" +
                  std::to_string(t + 150) + " axis " + std::to_string(axis) + " 0\n";
        t += 300;
    }
    return t;
}

// The state right after opening phantom-small, nothing touched.
Status baseline() {
    static const Status status = [] {
        const fs::path dir = freshDir("baseline");
        const std::string args = "--case phantom-small --frames 2 --frames-out " + (dir / "frames").string() +
                                 " --status " + (dir / "status").string();
        EXPECT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
        return readStatus(dir / "status");
    }();
    return status;
}

}  // namespace

TEST(KioskE2ETest, VirtualJoystickDrivesEveryModeAndSurvivesUnplugging) {
    const fs::path dir = freshDir("modes");
    std::string script = "0 attach\n" + tap(100, 0);  // open the first case
    int t = 600;
    auto deflect = [&](int axis, int value, int ms) {
        script += std::to_string(t) + " axis " + std::to_string(axis) + " " + std::to_string(value) + "\n";
        script += std::to_string(t + ms) + " axis " + std::to_string(axis) + " 0\n";
        t += ms + 100;
    };
    auto press = [&](int b) {
        script += tap(t, b);
        t += 250;
    };
    auto choose = [&](ui::Mode mode) { t = chooseMode(script, t, mode); };
    deflect(0, 20000, 400);  // rotate
    press(1);                // MIP
    choose(ui::Mode::FocusMove);
    deflect(0, 30000, 500);
    choose(ui::Mode::FocusSize);
    deflect(1, -30000, 400);  // stick forward: bigger
    choose(ui::Mode::Magnify);
    press(1);  // bifocal
    deflect(1, -30000, 400);
    // Unplugged and plugged back in mid-session.
    script += std::to_string(t) + " detach\n" + std::to_string(t + 300) + " attach\n";
    t += 600;
    choose(ui::Mode::Attenuate);
    press(1);  // distance linear
    choose(ui::Mode::Highlight);
    press(1);  // linear highlight
    choose(ui::Mode::Slice);
    press(1);  // unlock
    deflect(1, -30000, 300);
    choose(ui::Mode::Window);
    press(1);  // next preset: ct-bone
    deflect(0, 30000, 300);
    choose(ui::Mode::Opacity);
    press(1);  // table shown
    choose(ui::Mode::Crop);
    deflect(0, 30000, 300);
    choose(ui::Mode::View);
    press(3);  // next pane (button 4)
    choose(ui::Mode::Snapshot);
    press(1);  // save snapshot
    const int frames = t / 33 + 10;
    const std::string args = "--joystick-script " + writeScript(dir, script) + " --status " +
                             (dir / "status").string() + " --state-dir " + (dir / "state").string() + " --frames-out " +
                             (dir / "frames").string() + " --frames " + std::to_string(frames);
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    ASSERT_EQ(s.word("state"), "explore") << slurp(dir / "status");
    EXPECT_EQ(s.lines.at("mode"), "Snapshot");
    EXPECT_EQ(s.word("render"), "shaded") << "ct-bone's lighting, over the MIP set in Rotate mode";
    EXPECT_EQ(s.word("mapping"), "bifocal");
    EXPECT_GT(s.values("mapping")[1], 2.5) << "magnified with the stick";
    EXPECT_EQ(s.word("attenuation"), "distance");
    EXPECT_EQ(s.values("highlight")[0], 1.0);
    const Status fresh = baseline();
    EXPECT_GT(s.values("focus")[0], fresh.values("focus")[0] + 5.0) << "the focus moved to the patient's left";
    EXPECT_GT(s.values("focus")[3], fresh.values("focus")[3] * 1.2) << "the focus grew";
    EXPECT_EQ(s.word("preset"), "ct-bone") << "the preset after ct-angio";
    EXPECT_GT(s.values("colour")[0], 500.0) << "window centre moved from ct-bone's own";
    EXPECT_EQ(s.word("outside-body"), "shown");
    EXPECT_GT(s.values("crop")[0], 0.0) << "crop after the joystick came back";
    EXPECT_EQ(s.values("slices")[3], 0.0) << "slices unlocked";
    EXPECT_EQ(s.values("layout")[0], 0.0) << "pane after 3D is axial";
    EXPECT_TRUE(fs::exists(dir / "state/snapshots/phantom-small.view"));
    const std::string log = slurp(dir / "log");
    EXPECT_NE(log.find("was unplugged"), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(dir / "frames" / frameName(frames - 1)));
}

TEST(KioskE2ETest, HighlightColoursTheFocusAndAttenuationRevealsTheAneurysm) {
    const fs::path dir = freshDir("pixels");
    // Highlight and Attenuate through the mode menu.
    std::string script = "0 attach\n";
    int t = chooseMode(script, 100, ui::Mode::Highlight);
    const int beforeHighlight = t / 33;  // frame showing the plain volume
    script += tap(t + 200, 1);           // highlight on (linear)
    t += 700;
    const int highlighted = t / 33;
    t = chooseMode(script, t, ui::Mode::Attenuate) - 300;
    script += tap(t + 300, 1);   // distance linear
    script += tap(t + 600, 1);   // quadratic
    script += tap(t + 900, 1);   // cubic
    script += tap(t + 1200, 1);  // viewpoint
    t += 1800;
    const int attenuated = t / 33;
    const std::string args = "--case phantom-small --joystick-script " + writeScript(dir, script) + " --status " +
                             (dir / "status").string() + " --frames-out " + (dir / "frames").string() + " --frames " +
                             std::to_string(attenuated + 2);
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    ASSERT_EQ(s.word("attenuation"), "viewpoint") << slurp(dir / "status");
    ASSERT_EQ(s.values("highlight")[0], 1.0);
    const auto f = s.values("focus-on-screen-3");
    ASSERT_EQ(f.size(), 4u);
    const int x0 = int(f[0] - 0.5 * f[2]), x1 = int(f[0] + 0.5 * f[2]), y0 = int(f[1] - 0.5 * f[3]),
              y1 = int(f[1] + 0.5 * f[3]);
    auto frame = [&](int n) {
        auto image = readPng(dir / "frames" / frameName(n), 4);
        EXPECT_TRUE(image.ok()) << frameName(n);
        return image.ok() ? *image : Image::blank(1, 1, 4);
    };
    const glm::dvec3 plain = meanColour(frame(beforeHighlight), x0, y0, x1, y1);
    const glm::dvec3 green = meanColour(frame(highlighted), x0, y0, x1, y1);
    const glm::dvec3 revealed = meanColour(frame(attenuated), x0, y0, x1, y1);
    std::printf("focus box mean RGB: plain %.1f %.1f %.1f, highlighted %.1f %.1f %.1f, attenuated %.1f %.1f %.1f\n",
                plain.r, plain.g, plain.b, green.r, green.g, green.b, revealed.r, revealed.g, revealed.b);
    // The case's preset (ct-angio) colours it; the highlight (eq. 5.5 towards
    // green) takes red and blue away and keeps the green.
    EXPECT_GT(plain.r - green.r, 10.0);
    EXPECT_GT(plain.b - green.b, 10.0);
    EXPECT_GT(green.g, plain.g - 3.0);
    // The skull in front is cleared: the focus box no longer shows a flat
    // bone surface (lit, and by the preset's curves a little grainy) but the
    // vessels and the aneurysm inside it.
    const double flat = greenSpread(frame(highlighted), x0, y0, x1, y1);
    const double inside = greenSpread(frame(attenuated), x0, y0, x1, y1);
    std::printf("green spread in the focus box: highlighted %.1f, attenuated %.1f\n", flat, inside);
    EXPECT_LT(flat, 10.0);
    EXPECT_GT(inside, 2.0 * flat);
    EXPECT_GT(inside, 10.0);
    EXPECT_GT(glm::length(revealed - green), 10.0);
}

TEST(KioskE2ETest, RecordedSpaceMouseStreamMovesTheFocusRegion) {
    const fs::path dir = freshDir("spacemouse");
    const std::string args = "--case phantom-small --evdev-replay " + (kData / "spacemouse-push-right.evdev").string() +
                             " --status " + (dir / "status").string() + " --frames-out " + (dir / "frames").string() +
                             " --frames 60";
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    const Status fresh = baseline();
    ASSERT_EQ(s.word("state"), "explore");
    // Held right for a second at full deflection (40 mm/s), seen from the
    // front: toward the patient's left, along the volume's +x.
    EXPECT_GT(s.values("focus")[0], fresh.values("focus")[0] + 25.0);
    EXPECT_NEAR(s.values("focus")[1], fresh.values("focus")[1], 1e-6);
    EXPECT_NEAR(s.values("focus")[2], fresh.values("focus")[2], 1e-6);
    EXPECT_EQ(s.lines.at("camera"), fresh.lines.at("camera")) << "translation does not turn the volume";
    // Slices follow the focus centre.
    EXPECT_NE(s.values("slices")[0], fresh.values("slices")[0]);
}

// The README's reach table: the presses it says `target` takes with the
// 3D mouse from any mode.
int spaceMousePresses(const std::string& target) {
    const std::string readme = slurp(fs::path(VOLFOCUS_SOURCE_DIR) / "README.md");
    const auto row = readme.find("| " + target + " |");
    if (row == std::string::npos) return -1;
    std::istringstream cells(readme.substr(row, readme.find('\n', row) - row));
    std::vector<std::string> cell;
    for (std::string c; std::getline(cells, c, '|');) cell.push_back(c);
    return cell.size() > 4 ? std::atoi(cell[4].c_str()) : -1;  // "", target, mouse, joystick, 3D mouse
}

// The 3D mouse alone, as a recorded evdev stream: Rotate to Dome/neck through
// the mode menu, a dome and its neck placed under the puck's cursor, and back
// to Rotate, each way in the presses the README's table says.
TEST(KioskE2ETest, TheThreeDMouseAloneReachesDomeNeckPlacesADomeAndANeckAndComesBack) {
    const fs::path dir = freshDir("spacemouse-dome");
    std::string stream =
        "volfocus-evdev 1\nname 3Dconnexion SpaceMouse Compact\nid 256f c635\n"
        "axis ABS_X -350 350\naxis ABS_Y -350 350\naxis ABS_Z -350 350\n"
        "axis ABS_RX -350 350\naxis ABS_RY -350 350\naxis ABS_RZ -350 350\nbutton BTN_0\nbutton BTN_1\n";
    long t = 1'000'000;  // microseconds
    int presses = 0;
    auto report = [&](long at, const std::string& what) {
        stream +=
            "event " + std::to_string(at) + " " + what + "\nevent " + std::to_string(at) + " EV_SYN SYN_REPORT 0\n";
    };
    auto tapButton = [&](int b) {
        report(t, "EV_KEY BTN_" + std::to_string(b) + " 1");
        report(t + 100'000, "EV_KEY BTN_" + std::to_string(b) + " 0");
        t += 300'000;
        ++presses;
    };
    // The puck pushed on an axis (ABS_X right, ABS_Z down) for `ms`, and let go.
    auto pushPuck = [&](const char* axis, int value, int ms) {
        report(t, std::string("EV_ABS ") + axis + " " + std::to_string(value));
        report(t + ms * 1000L, std::string("EV_ABS ") + axis + " 0");
        t += ms * 1000L + 200'000;
    };
    auto choose = [&](ui::Mode mode) {
        const int before = presses;
        tapButton(0);
        const ui::MenuPlace place = ui::menuPlace(mode);
        for (const ui::Direction d : {place.group, place.slot}) {
            const bool across = d == ui::Direction::Right || d == ui::Direction::Left;
            pushPuck(across ? "ABS_X" : "ABS_Z", d == ui::Direction::Right || d == ui::Direction::Down ? 350 : -350,
                     150);
            ++presses;
        }
        return presses - before;
    };
    const int toDomeNeck = choose(ui::Mode::DomeNeck);
    tapButton(1);                  // the dome's first edge, at the cursor (the axial pane's centre: the focus)
    pushPuck("ABS_X", 350, 250);   // across
    tapButton(1);                  // its other edge
    pushPuck("ABS_Z", 350, 300);   // down, below the dome
    tapButton(1);                  // the neck's first edge
    pushPuck("ABS_X", -350, 200);  // back across
    tapButton(1);                  // its other edge
    const int toRotate = choose(ui::Mode::Rotate);
    const long end = t;
    std::ofstream(dir / "puck.evdev") << stream;
    const std::string args = "--case phantom-small --evdev-replay " + (dir / "puck.evdev").string() + " --status " +
                             (dir / "status").string() + " --state-dir " + (dir / "state").string() + " --frames-out " +
                             (dir / "frames").string() + " --frames " + std::to_string(end / 33'333 + 30);
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    EXPECT_EQ(s.lines.at("mode"), "Rotate") << slurp(dir / "status");
    const std::string state = slurp(dir / "state/view-state.txt");
    EXPECT_NE(state.find("\nmeasurement-kinds dome neck\n"), std::string::npos) << state << slurp(dir / "log");
    const std::vector<double> r = s.values("dome-neck");
    ASSERT_EQ(r.size(), 7u) << slurp(dir / "status");
    EXPECT_GT(r[0], r[1]) << "the dome wider than its neck, as placed";
    EXPECT_NEAR(r[2], r[0] / r[1], 1e-4);
    // The table the README prints (ModeReachTest finds it) for the 3D mouse.
    EXPECT_EQ(toDomeNeck, spaceMousePresses("Tools: Dome/neck"));
    EXPECT_EQ(toRotate, spaceMousePresses("View: Rotate"));
    std::printf("3D mouse alone: Rotate to Dome/neck in %d presses, back in %d; dome %.2f mm, neck %.2f mm\n",
                toDomeNeck, toRotate, r[0], r[1]);
}

TEST(KioskE2ETest, RecordedSessionPlaysBackToTheSameViewAndFrames) {
    const fs::path dir = freshDir("session");
    std::string script = "0 attach\n300 axis 0 25000\n800 axis 0 0\n";
    const int t = chooseMode(script, 1000, ui::Mode::Magnify);
    script += tap(t, 1) + std::to_string(t + 300) + " axis 1 -30000\n" + std::to_string(t + 700) + " axis 1 0\n";
    const std::string record = "--case phantom-small --joystick-script " + writeScript(dir, script) + " --record " +
                               (dir / "session.txt").string() + " --status " + (dir / "status1").string() +
                               " --frames-out " + (dir / "frames1").string() + " --frames 100";
    ASSERT_EQ(runKiosk(record, dir / "log1"), 0) << slurp(dir / "log1");
    const Status recorded = readStatus(dir / "status1");
    ASSERT_EQ(recorded.word("mapping"), "bifocal") << slurp(dir / "status1");
    const std::string play = "--play " + (dir / "session.txt").string() + " --status " + (dir / "status2").string() +
                             " --frames-out " + (dir / "frames2").string();
    ASSERT_EQ(runKiosk(play, dir / "log2"), 0) << slurp(dir / "log2");
    const Status played = readStatus(dir / "status2");
    EXPECT_EQ(played.lines.at("frame"), recorded.lines.at("frame")) << "frame for frame";
    EXPECT_EQ(played.view, recorded.view);
    // The last frames show the same picture.
    auto a = readPng(dir / "frames1" / frameName(99), 4);
    auto b = readPng(dir / "frames2" / frameName(99), 4);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(a->pixels == b->pixels);
}

TEST(KioskE2ETest, RestartAfterAKillResumesTheSameCaseAndView) {
    const fs::path dir = freshDir("restart");
    std::string script = "0 attach\n" + tap(100, 0);
    chooseMode(script, 600, ui::Mode::Magnify);  // until 1450
    script += tap(1500, 1) + "1800 axis 1 -30000\n2200 axis 1 0\n";
    const std::string scriptPath = writeScript(dir, script);
    ChildProcess kiosk = startScriptedKiosk(dir, scriptPath);
    ASSERT_GT(kiosk.pid(), 0);
    // Wait until it has shown the magnified case for a while (the view state
    // is at most a second behind), then pull the plug.
    bool shown = false;
    for (int i = 0; i < 600 && !shown; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const Status s = readStatus(dir / "status");
        const auto frame = s.values("frame");
        shown = !frame.empty() && frame[0] > 140 && s.word("mapping") == "bifocal";
    }
    kiosk.stop(SIGKILL);
    ASSERT_TRUE(shown) << slurp(dir / "log");
    const Status before = readStatus(dir / "status");
    const std::string persisted = slurp(dir / "state/view-state.txt");
    ASSERT_NE(persisted.find("bifocal"), std::string::npos) << persisted;

    // Restarted with no case named: it comes back into the same case and view.
    const auto start = std::chrono::steady_clock::now();
    const std::string args = "--state-dir " + (dir / "state").string() + " --status " + (dir / "status2").string() +
                             " --frames-out " + (dir / "frames2").string() + " --frames 2";
    ASSERT_EQ(runKiosk(args, dir / "log2"), 0) << slurp(dir / "log2");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("restart to the resumed view (2 frames, 320x240, phantom-small): %.2f s\n", seconds);
    const Status after = readStatus(dir / "status2");
    EXPECT_EQ(after.word("state"), "explore") << slurp(dir / "log2");
    EXPECT_EQ(after.view, before.view);
}

namespace {
// Pixels of the rulers' and labels' colour (render/ViewMarkers.h kRulerColour)
// in a box of a frame.
int rulerPixels(const Image& image, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
            const std::uint8_t* p = image.row(y) + 4 * x;
            n += p[0] < 110 && p[1] > 200 && p[2] > 235 ? 1 : 0;
        }
    return n;
}
}  // namespace

// Issue 16: a distance and then a dome and its neck measured with the
// joystick on a magnified slice are kept through a kill and the resume,
// still shown with the distance and the ratio, and the held reset clears
// them.
TEST(KioskE2ETest, MeasurementsUnderMagnificationSurviveAKillAndTheResetClearsThem) {
    const fs::path dir = freshDir("measure");
    // Open, Magnify, bifocal, stick forward: magnified; then on to Measure.
    std::string script = "0 attach\n" + tap(100, 0);
    chooseMode(script, 600, ui::Mode::Magnify);  // until 1450
    script += tap(1500, 1) + "1800 axis 1 -30000\n2200 axis 1 0\n";
    int t = chooseMode(script, 2500, ui::Mode::Measure);
    // The stick held at `value` on `axis` for `ms`, then the option: a point.
    auto moveAndPlace = [&](int axis, int value, int ms) {
        script += std::to_string(t) + " axis " + std::to_string(axis) + " " + std::to_string(value) + "\n" +
                  std::to_string(t + ms) + " axis " + std::to_string(axis) + " 0\n";
        script += tap(t + ms + 100, 1);
        t += ms + 400;
    };
    script += tap(t, 1);  // the first point, under the cursor (the axial pane's centre)
    t += 400;
    script += std::to_string(t) + " axis 0 24000\n" + std::to_string(t + 500) + " axis 0 0\n";
    script += std::to_string(t + 600) + " axis 1 16000\n" + std::to_string(t + 900) + " axis 1 0\n";
    script += tap(t + 1000, 1);  // the second point
    t += 1400;
    // Dome/neck: the dome's edges across, then the neck's below them.
    t = chooseMode(script, t, ui::Mode::DomeNeck);
    script += tap(t, 1);  // the dome's first edge where the distance ended
    t += 400;
    moveAndPlace(0, -24000, 500);
    moveAndPlace(1, 16000, 300);
    moveAndPlace(0, 24000, 300);
    const int lastInputFrame = t / 33;
    const std::string scriptPath = writeScript(dir, script);
    ChildProcess kiosk = startScriptedKiosk(dir, scriptPath);
    ASSERT_GT(kiosk.pid(), 0);
    // Measured, and shown for more than the second the view state may lag.
    bool measured = false;
    for (int i = 0; i < 1200 && !measured; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const Status s = readStatus(dir / "status");
        const auto frame = s.values("frame");
        measured = !frame.empty() && frame[0] > lastInputFrame + 45 && s.lines.count("dome-neck");
    }
    kiosk.stop(SIGKILL);
    ASSERT_TRUE(measured) << slurp(dir / "log") << slurp(dir / "status");
    const Status before = readStatus(dir / "status");
    EXPECT_EQ(before.lines.at("mode"), "Dome/neck");
    EXPECT_EQ(before.word("mapping"), "bifocal");
    EXPECT_GT(before.values("mapping")[1], 2.0) << "magnified";
    const std::vector<double> m = before.values("measurement");  // the last: the neck
    ASSERT_EQ(m.size(), 8u) << before.lines.at("measurement");
    EXPECT_TRUE(before.lines.at("measurement").ends_with(" neck")) << before.lines.at("measurement");
    EXPECT_NEAR(m[0], std::hypot(m[4] - m[1], m[5] - m[2], m[6] - m[3]), 1e-3) << "the width of its ends";
    const std::vector<double> r = before.values("dome-neck");
    ASSERT_EQ(r.size(), 7u) << before.lines.at("dome-neck");
    EXPECT_NEAR(r[1], m[0], 1e-9);
    EXPECT_NEAR(r[2], r[0] / r[1], 1e-4) << before.lines.at("dome-neck");
    EXPECT_LE(r[3], r[2]);
    EXPECT_GE(r[4], r[2]);
    const std::string state = slurp(dir / "state/view-state.txt");
    EXPECT_NE(state.find("\nmeasurements 3 "), std::string::npos) << state;
    EXPECT_NE(state.find("\nmeasurement-kinds distance dome neck\n"), std::string::npos) << state;

    // Resumed with no case named: the same measurement, drawn.
    const std::string args = "--state-dir " + (dir / "state").string() + " --status " + (dir / "status2").string() +
                             " --frames-out " + (dir / "frames2").string() + " --frames 2";
    ASSERT_EQ(runKiosk(args, dir / "log2"), 0) << slurp(dir / "log2");
    const Status after = readStatus(dir / "status2");
    EXPECT_EQ(after.word("state"), "explore") << slurp(dir / "log2");
    EXPECT_EQ(after.lines.count("measurement") ? after.lines.at("measurement") : "", before.lines.at("measurement"));
    EXPECT_EQ(after.lines.count("dome-neck") ? after.lines.at("dome-neck") : "", before.lines.at("dome-neck"));
    EXPECT_EQ(after.view, before.view);
    auto resumed = readPng(dir / "frames2" / frameName(1), 4);
    ASSERT_TRUE(resumed.ok()) << resumed.error().message;
    const ui::ScreenLayout l = ui::computeLayout(resumed->width, resumed->height, ui::Layout{});
    const ui::Rect axial = *l.panes[static_cast<std::size_t>(ui::Pane::Axial)];
    const int ruler = rulerPixels(*resumed, static_cast<int>(axial.x), static_cast<int>(axial.y),
                                  static_cast<int>(axial.x + axial.w), static_cast<int>(axial.y + axial.h));

    // Held button 1: the reset clears it, and the picture loses its ruler.
    const std::string reset = writeScript(dir, "0 attach\n300 button 0 1\n2300 button 0 0\n");
    const std::string args3 = "--joystick-script " + reset + " --state-dir " + (dir / "state").string() + " --status " +
                              (dir / "status3").string() + " --frames-out " + (dir / "frames3").string() +
                              " --frames 90";
    ASSERT_EQ(runKiosk(args3, dir / "log3"), 0) << slurp(dir / "log3");
    const Status cleared = readStatus(dir / "status3");
    EXPECT_EQ(cleared.word("state"), "explore") << slurp(dir / "log3");
    EXPECT_EQ(cleared.lines.count("measurement"), 0u) << slurp(dir / "status3");
    EXPECT_EQ(cleared.lines.count("dome-neck"), 0u) << slurp(dir / "status3");
    EXPECT_EQ(cleared.word("mapping"), "none");
    EXPECT_EQ(slurp(dir / "state/view-state.txt").find("measurements"), std::string::npos);
    auto resetFrame = readPng(dir / "frames3" / frameName(89), 4);
    ASSERT_TRUE(resetFrame.ok()) << resetFrame.error().message;
    const int left = rulerPixels(*resetFrame, static_cast<int>(axial.x), static_cast<int>(axial.y),
                                 static_cast<int>(axial.x + axial.w), static_cast<int>(axial.y + axial.h));
    std::printf("ruler-coloured pixels in the axial pane: %d with the measurement, %d after the reset\n", ruler, left);
    EXPECT_GT(ruler, left + 20);
}

// Issue 25, with the joystick alone: "focus here" on the maximised 3D view
// puts the focus on the phantom's aneurysm (its centre within 2 mm), then a
// distance and a dome, its neck and its height are placed on the 3D view as
// picks; they, the aspect ratio and the mark survive a kill and the resume.
// A first run finds where the cursor starts and where the view shows the
// aneurysm (the case's default focus is centred on it: focus-on-screen);
// the second steers there open-loop, as the stick's rate control and the
// fixed 30 Hz clock make exact.
TEST(KioskE2ETest, FocusHereWithTheJoystickAndThreeDMeasurementsSurviveAKill) {
    const fs::path dir = freshDir("focus-here");
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Small));
    ASSERT_TRUE(phantom.ok());
    int t = 0;
    std::string script;
    auto press = [&](int b) {
        script += tap(t, b);
        t += 300;
    };
    auto deflect = [&](int axis, int value, int ms) {
        script += std::to_string(t) + " axis " + std::to_string(axis) + " " + std::to_string(value) + "\n" +
                  std::to_string(t + ms) + " axis " + std::to_string(axis) + " 0\n";
        t += ms + 200;
    };
    // Open; viewpoint attenuation (Attenuate's option: off, linear,
    // quadratic, cubic, viewpoint); the 3D view maximised (View's option);
    // then Focus here, each mode through the menu. `away`: first the focus moved off
    // the aneurysm (Focus move, stick right).
    auto setUp = [&](bool away) {
        script = "0 attach\n" + tap(100, 0);
        t = 1500;
        if (away) {
            t = chooseMode(script, t, ui::Mode::FocusMove);
            deflect(0, 32767, 500);
        }
        t = chooseMode(script, t, ui::Mode::Attenuate);
        for (int i = 0; i < 4; ++i) press(1);  // viewpoint
        t = chooseMode(script, t, ui::Mode::View);
        press(1);  // maximise the 3D view
        t = chooseMode(script, t, ui::Mode::FocusHere);
    };
    setUp(false);
    const std::string first = "--joystick-script " + writeScript(dir, script) + " --status " +
                              (dir / "status0").string() + " --state-dir " + (dir / "state0").string() +
                              " --frames-out " + (dir / "frames0").string() + " --frames " +
                              std::to_string(t / 33 + 20);
    ASSERT_EQ(runKiosk(first, dir / "log0"), 0) << slurp(dir / "log0");
    const Status found = readStatus(dir / "status0");
    ASSERT_EQ(found.lines.count("mode") ? found.lines.at("mode") : "", "Focus here") << slurp(dir / "status0");
    ASSERT_EQ(found.word("attenuation"), "viewpoint");
    const std::vector<double> cursor = found.values("focus-cursor");
    const std::vector<double> aneurysm = found.values("focus-on-screen-3");
    ASSERT_EQ(cursor.size(), 2u) << slurp(dir / "status0");
    ASSERT_EQ(aneurysm.size(), 4u) << slurp(dir / "status0");
    EXPECT_NEAR(glm::distance(glm::dvec3(found.values("focus")[0], found.values("focus")[1], found.values("focus")[2]),
                              phantom->defaultFocus.centreMm),
                0.0, 1e-3)
        << "the case's focus is the phantom's, on its aneurysm";
    const ui::ScreenLayout l = ui::computeLayout(320, 240, ui::Layout{ui::Pane::Volume, ui::Pane::Volume});
    const double paneHeight = l.panes[static_cast<std::size_t>(ui::Pane::Volume)]->h;

    // The stick at half deflection: the rate ((0.5 - 0.15) / 0.85)^2
    // (input/AxisResponse.h), half a pane height per second at full rate
    // (FocusHereTool), so many 30 Hz ticks per pixel.
    constexpr int kHalf = 16384;
    const double rate = std::pow((kHalf / 32767.0 - 0.15) / 0.85, 2.0);
    const double pixelsPerTick = rate * 0.5 * paneHeight / 30.0;
    auto steer = [&](int axis, double pixels) {
        const int ticks = static_cast<int>(std::lround(std::abs(pixels) / pixelsPerTick));
        if (ticks == 0) return;
        const int start = t;
        script += std::to_string(start) + " axis " + std::to_string(axis) + " " +
                  std::to_string(pixels > 0 ? kHalf : -kHalf) + "\n" +
                  std::to_string(start + (ticks * 1000 + 15) / 30) + " axis " + std::to_string(axis) + " 0\n";
        t = start + (ticks * 1000 + 15) / 30 + 300;
    };
    setUp(true);
    const glm::dvec2 target = glm::floor(glm::dvec2(aneurysm[0], aneurysm[1])) + 0.5;
    steer(0, target.x - cursor[0]);
    steer(1, target.y - cursor[1]);
    press(1);  // focus here
    // Measure: a distance from the pane's centre, 60 pixels up; then
    // Dome/neck: a dome across, its neck below, its far wall above.
    t = chooseMode(script, t, ui::Mode::Measure);
    press(1);
    deflect(1, -32767, 400);
    press(1);
    t = chooseMode(script, t, ui::Mode::DomeNeck);
    press(1);
    deflect(0, 32767, 200);
    press(1);
    deflect(1, 32767, 300);
    press(1);
    deflect(0, -32767, 200);
    press(1);
    deflect(1, -32767, 500);
    press(1);  // the far wall: the height
    const int lastInputFrame = t / 33;
    ChildProcess kiosk = startScriptedKiosk(dir, writeScript(dir, script));
    ASSERT_GT(kiosk.pid(), 0);
    // Measured, and shown for more than the second the view state may lag.
    bool measured = false;
    for (int i = 0; i < 1500 && !measured; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const auto frame = readStatus(dir / "status").values("frame");
        measured = !frame.empty() && frame[0] > lastInputFrame + 45;
    }
    kiosk.stop(SIGKILL);
    ASSERT_TRUE(measured) << slurp(dir / "log") << slurp(dir / "status");
    const Status before = readStatus(dir / "status");
    const std::vector<double> f = before.values("focus");
    ASSERT_EQ(f.size(), 6u);
    const glm::dvec3 centre =
        focusCentreLps(phantom->volume.geometry(), FocusRegion{{f[0], f[1], f[2]}, {f[3], f[4], f[5]}});
    std::printf("focus here: the focus centre %.2f mm from the aneurysm's centre (its radius %.1f mm)\n",
                glm::distance(centre, phantom->aneurysmCentreLps), phantom->aneurysmRadiusMm);
    EXPECT_LT(glm::distance(centre, phantom->aneurysmCentreLps), 2.0) << before.lines.at("focus");
    const std::vector<double> mark = before.values("focus-pick");
    ASSERT_EQ(mark.size(), 3u) << slurp(dir / "status");
    EXPECT_NEAR(glm::distance(glm::dvec3(mark[0], mark[1], mark[2]), centre), 0.0, 1e-3)
        << "the picked point is marked";
    const std::string state = slurp(dir / "state/view-state.txt");
    EXPECT_NE(state.find("\nmeasurements 4 "), std::string::npos) << slurp(dir / "log") << state;
    EXPECT_NE(state.find("\nmeasurement-kinds distance dome neck height\n"), std::string::npos) << state;
    EXPECT_NE(state.find("\nfocus-pick "), std::string::npos) << state;
    ASSERT_EQ(before.lines.count("aspect-ratio"), 1u) << slurp(dir / "status");
    const std::vector<double> r = before.values("aspect-ratio");
    ASSERT_EQ(r.size(), 5u);
    EXPECT_NEAR(r[2], r[0] / r[1], 1e-4);
    EXPECT_LE(r[3], r[2]);
    EXPECT_GE(r[4], r[2]);

    // Resumed with no case named: the same view, measurements, ratio and mark.
    const std::string args = "--state-dir " + (dir / "state").string() + " --status " + (dir / "status2").string() +
                             " --frames-out " + (dir / "frames2").string() + " --frames 2";
    ASSERT_EQ(runKiosk(args, dir / "log2"), 0) << slurp(dir / "log2");
    const Status after = readStatus(dir / "status2");
    EXPECT_EQ(after.word("state"), "explore") << slurp(dir / "log2");
    EXPECT_EQ(after.lines.count("aspect-ratio") ? after.lines.at("aspect-ratio") : "", before.lines.at("aspect-ratio"));
    EXPECT_EQ(after.lines.count("measurement") ? after.lines.at("measurement") : "", before.lines.at("measurement"));
    EXPECT_EQ(after.view, before.view);
}

// What systemd sees (Type=notify): READY=1 after the first frame, WATCHDOG=1
// from the loop, and on SIGTERM a clean end with STOPPING=1.
TEST(KioskE2ETest, NotifiesSystemdAndStopsCleanlyOnSigterm) {
    const fs::path dir = freshDir("notify");
    const fs::path socketPath = dir / "notify.sock";
    const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(fd, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::snprintf(address.sun_path, sizeof address.sun_path, "%s", socketPath.c_str());
    ASSERT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);  // the sockets API's cast
    ChildProcess kiosk = startKiosk({"--kiosk", "--allow-root", "--case", "phantom-tiny", "--state-dir",
                                     (dir / "state").string(), "--status", (dir / "status").string()},
                                    dir / "log", {{"NOTIFY_SOCKET", socketPath}});
    ASSERT_GT(kiosk.pid(), 0);
    std::string received;
    timeval timeout{0, 200'000};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    // Two watchdog pings (the loop runs) and the case open, as its status
    // says: under load the case can take longer than the pings.
    auto pings = [&] {
        int n = 0;
        for (auto at = received.find("WATCHDOG=1"); at != std::string::npos; at = received.find("WATCHDOG=1", at + 1))
            ++n;
        return n;
    };
    const auto caseOpen = [&] { return readStatus(dir / "status").word("state") == "explore"; };
    for (int i = 0; i < 600 && (pings() < 2 || !caseOpen()); ++i) {
        char buffer[512];
        const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
        if (n > 0) received.append(buffer, static_cast<std::size_t>(n)).append("\n");
    }
    const int code = kiosk.stop(SIGTERM);  // the exit code; -15 had SIGTERM killed it
    for (int i = 0; i < 5; ++i) {
        char buffer[512];
        const ssize_t n = recv(fd, buffer, sizeof buffer, 0);
        if (n > 0) received.append(buffer, static_cast<std::size_t>(n)).append("\n");
    }
    close(fd);
    EXPECT_NE(received.find("READY=1"), std::string::npos) << received;
    EXPECT_NE(received.find("WATCHDOG=1"), std::string::npos) << received;
    EXPECT_NE(received.find("STOPPING=1"), std::string::npos) << received;
    EXPECT_EQ(code, 0) << "a clean exit, not killed by the signal: " << slurp(dir / "log");
    // The view was written on the way out.
    EXPECT_NE(slurp(dir / "state/view-state.txt").find("case phantom-tiny"), std::string::npos);
}

TEST(KioskE2ETest, KioskModeRefusesRootUnlessAllowed) {
    if (geteuid() != 0) GTEST_SKIP() << "needs root to check the refusal";
    const fs::path dir = freshDir("root");
    EXPECT_EQ(runKiosk("--kiosk --frames 1", dir / "log"), 2);
    EXPECT_NE(slurp(dir / "log").find("refusing to run as root"), std::string::npos) << slurp(dir / "log");
    EXPECT_EQ(runKiosk("--kiosk --allow-root --frames 1 --frames-out " + (dir / "frames").string(), dir / "log2"), 0)
        << slurp(dir / "log2");
}

TEST(KioskE2ETest, BadOptionsAndFilesAreRefusedWithTheirNames) {
    const fs::path dir = freshDir("bad");
    EXPECT_EQ(runKiosk("--windowed 10x10", dir / "log"), 64);
    EXPECT_NE(slurp(dir / "log").find("--windowed takes WxH from 64x64 to 16384x16384, not \"10x10\"."),
              std::string::npos)
        << slurp(dir / "log");
    EXPECT_EQ(runKiosk("--frames none", dir / "log1"), 64);
    EXPECT_NE(slurp(dir / "log1").find("--frames needs a positive whole number, not \"none\"."), std::string::npos)
        << slurp(dir / "log1");
    EXPECT_EQ(runKiosk("--bogus", dir / "log1"), 64);
    EXPECT_NE(slurp(dir / "log1").find("volfocus-kiosk: unknown option \"--bogus\".\nusage: volfocus-kiosk"),
              std::string::npos)
        << slurp(dir / "log1");
    std::ofstream(dir / "bad.session") << "volfocus-session 1\ncase phantom-small\nview\nend\ntick -5\n";
    EXPECT_EQ(runKiosk("--frames 1 --play " + (dir / "bad.session").string(), dir / "log2"), 1);
    EXPECT_NE(slurp(dir / "log2").find("bad.session line 5"), std::string::npos) << slurp(dir / "log2");
    EXPECT_EQ(runKiosk("--frames 1 --joystick-script " + (dir / "missing.script").string(), dir / "log3"), 1);
    EXPECT_NE(slurp(dir / "log3").find("missing.script"), std::string::npos) << slurp(dir / "log3");
}

// Both bundled sessions, the tests' (small phantom) and the README main
// job's (full phantom), end with every effect on; one test each, so that
// ctest plays them side by side.
class BundledDemoSessionE2ETest : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledDemoSessionE2ETest, PlaysHeadless) {
    const char* session = GetParam();
    const fs::path dir = freshDir(std::string("demo-") + session);
    const std::string args = "--play " + (fs::path(VOLFOCUS_SOURCE_DIR) / "kiosk/demo" / session).string() +
                             " --status " + (dir / "status").string() + " --frames-out " + (dir / "frames").string();
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    EXPECT_EQ(s.values("frame")[0], 419.0);
    EXPECT_EQ(s.word("state"), "explore") << "the playback ended";
    EXPECT_EQ(s.word("mapping"), "bifocal");
    EXPECT_EQ(s.word("attenuation"), "viewpoint");
    EXPECT_TRUE(fs::exists(dir / "frames" / frameName(419)));
    EXPECT_NE(slurp(dir / "log").find("Frames written to"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(KioskDemo, BundledDemoSessionE2ETest,
                         ::testing::Values("demo-session.txt", "demo-session-full.txt"),
                         [](const ::testing::TestParamInfo<const char*>& session) {
                             return std::string(session.param).find("full") == std::string::npos ? "SmallPhantom"
                                                                                                 : "FullPhantom";
                         });

TEST(KioskE2ETest, ALivePressTakesOverFromAPlaybackAndTheJoystickThenWorks) {
    const fs::path dir = freshDir("takeover");
    const std::string session = (fs::path(VOLFOCUS_SOURCE_DIR) / "kiosk/demo/demo-session.txt").string();
    auto run = [&](const std::string& name, const std::string& script) {
        const std::string args = "--play " + session + " --joystick-script " + writeScript(dir / "", script) +
                                 " --status " + (dir / name).string() + " --frames-out " +
                                 (dir / (name + "-frames")).string() + " --frames 120";
        EXPECT_EQ(runKiosk(args, dir / (name + ".log")), 0) << slurp(dir / (name + ".log"));
        return readStatus(dir / name);
    };
    const std::string takeOver = "0 attach\n" + tap(1500, 1);
    const Status still = run("still", takeOver);
    const Status turned = run("turned", takeOver + "2200 axis 0 30000\n3200 axis 0 0\n");
    EXPECT_EQ(still.word("state"), "explore") << "the 420-frame session was stopped";
    EXPECT_EQ(turned.word("state"), "explore");
    EXPECT_NE(turned.lines.at("camera"), still.lines.at("camera")) << "the live joystick turns the volume";
    EXPECT_EQ(turned.lines.at("mapping"), still.lines.at("mapping"));
}

TEST(KioskE2ETest, CasesComeFromTheCaseLibraryAndBrokenOnesLeadToTheErrorScreen) {
    const fs::path dir = freshDir("library");
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    CaseInfo info;
    info.patientName = "DOE^JOHN";
    info.patientId = "LIB-7";
    info.studyDate = "20251224";
    info.studyDescription = "CTA circle of Willis";
    info.defaultFocus = phantom->defaultFocus;
    fs::create_directories(dir / "cases");
    auto written = writeCase(dir / "cases" / "doe-cta", phantom->volume, info);
    ASSERT_TRUE(written.ok()) << written.error().message;
    fs::create_directories(dir / "cases" / "bad-case");
    std::ofstream(dir / "cases" / "bad-case" / "case.json") << "{";
    const std::string common = " --cases " + (dir / "cases").string() + " --frames-out " + (dir / "frames").string() +
                               " --frames 2 --status " + (dir / "status").string();
    ASSERT_EQ(runKiosk("--case doe-cta" + common, dir / "log"), 0) << slurp(dir / "log");
    Status s = readStatus(dir / "status");
    EXPECT_EQ(s.word("state"), "explore") << slurp(dir / "log");
    EXPECT_EQ(s.word("case"), "doe-cta");
    EXPECT_NE(slurp(dir / "log").find("2 cases in the library"), std::string::npos) << slurp(dir / "log");
    ASSERT_EQ(runKiosk("--case bad-case" + common, dir / "log2"), 0) << slurp(dir / "log2");
    s = readStatus(dir / "status");
    EXPECT_EQ(s.word("state"), "error");
}

namespace {

// The case tiles the status file lists, in order.
std::vector<std::string> tileIds(const Status& s) {
    std::vector<std::string> ids;
    for (std::size_t i = 0; s.lines.count("tile-" + std::to_string(i)); ++i)
        ids.push_back(s.word("tile-" + std::to_string(i)));
    return ids;
}

bool hasTile(const Status& s, const std::string& id) {
    const auto ids = tileIds(s);
    return std::find(ids.begin(), ids.end(), id) != ids.end();
}

void writeLibraryCase(const fs::path& dir, const std::string& patient, bool resampled = false,
                      std::vector<std::string> warnings = {}) {
    static const auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    CaseInfo info;
    info.patientName = patient;
    info.patientId = "LIVE-1";
    info.studyDate = "20261220";
    info.studyDescription = "CTA circle of Willis";
    info.defaultFocus = phantom->defaultFocus;
    info.resampled = resampled;
    info.warnings = std::move(warnings);
    auto written = writeCase(dir, phantom->volume, info);
    ASSERT_TRUE(written.ok()) << written.error().message;
}

// The kiosk on the case library, on its own until stopped.
class RunningKiosk {
public:
    RunningKiosk(const fs::path& dir, const fs::path& library)
        : status_(dir / "status"),
          process_(startKiosk({"--cases", library.string(), "--status", status_.string()}, dir / "log")) {}
    ~RunningKiosk() { process_.stop(SIGTERM); }
    RunningKiosk(const RunningKiosk&) = delete;
    RunningKiosk& operator=(const RunningKiosk&) = delete;

    // Polls the status file until `shown` holds (a generous minute); the
    // seconds it took, or a negative number.
    double waitFor(const std::function<bool(const Status&)>& shown) const {
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < 1200; ++i) {
            if (shown(readStatus(status_)))
                return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        return -1.0;
    }
    Status status() const { return readStatus(status_); }
    std::string log() const { return process_.log(); }

private:
    fs::path status_;
    ChildProcess process_;
};

}  // namespace

// volfocus-inbox writes cases into the library while the kiosk runs: the
// case select screen shows a new one and drops a removed one without a
// restart, and the highlight stays on its case.
TEST(KioskE2ETest, CasesWrittenIntoTheLibraryWhileItRunsAppearAndRemovedOnesGo) {
    const fs::path dir = freshDir("live");
    const fs::path library = dir / "cases";
    fs::create_directories(library);
    writeLibraryCase(library / "beta", "DOE^BETA");
    const RunningKiosk kiosk(dir, library);
    ASSERT_GE(kiosk.waitFor([](const Status& s) { return s.word("state") == "case-select" && hasTile(s, "beta"); }), 0)
        << kiosk.log();
    // Highlight the library's case, as a user would have: it is the first tile.
    ASSERT_EQ(kiosk.status().lines.at("selected"), "0 beta");
    ASSERT_EQ(tileIds(kiosk.status()).size(), 4u) << "beta and the three phantoms";

    writeLibraryCase(library / "alpha", "DOE^ALPHA");  // a hidden folder renamed into place
    const double appeared = kiosk.waitFor([](const Status& s) { return hasTile(s, "alpha"); });
    ASSERT_GE(appeared, 0) << kiosk.log();
    Status s = kiosk.status();
    EXPECT_EQ(tileIds(s), (std::vector<std::string>{"alpha", "beta", "phantom-small", "phantom-full", "phantom-tiny"}));
    EXPECT_EQ(s.lines.at("selected"), "1 beta") << "the highlight stays on its case, not its place";
    EXPECT_EQ(s.word("state"), "case-select");

    fs::remove_all(library / "beta");
    const double gone = kiosk.waitFor([](const Status& st) { return !hasTile(st, "beta") && hasTile(st, "alpha"); });
    ASSERT_GE(gone, 0) << kiosk.log();
    s = kiosk.status();
    EXPECT_EQ(tileIds(s), (std::vector<std::string>{"alpha", "phantom-small", "phantom-full", "phantom-tiny"}));
    EXPECT_EQ(s.lines.at("selected"), "1 phantom-small") << "the case that slid into the removed one's place";
    // The importer's own write (what volfocus-inbox runs too).
    ASSERT_EQ(runTool(kImport + " --phantom tiny " + (library / "gamma").string(), dir / "import.log"), 0)
        << slurp(dir / "import.log");
    const double imported = kiosk.waitFor([](const Status& st) { return hasTile(st, "gamma"); });
    ASSERT_GE(imported, 0) << kiosk.log();
    EXPECT_EQ(kiosk.status().lines.at("selected"), "2 phantom-small");
    std::printf("a case written into the library showed after %.2f s, a removed one went after %.2f s, an imported "
                "one showed %.2f s after volfocus-import returned\n",
                appeared, gone, imported);
    const std::string log = kiosk.log();
    EXPECT_NE(log.find("2 cases in the library"), std::string::npos) << log;
    EXPECT_NE(log.find("1 case in the library"), std::string::npos) << log;
    EXPECT_EQ(log.find("DOE^ALPHA"), std::string::npos) << "the log names no patient";
    EXPECT_EQ(log.find("alpha"), std::string::npos) << "nor a library case by its folder name";
}

// A resampled case (gantry tilt, variable spacing) carries the importer's
// warnings: its tile is marked, and the highlighted case's sentences are
// written above the toolbar (kiosk/screenshots/case-select.png).
TEST(KioskE2ETest, AResampledCaseShowsItsMarkAndItsImportWarnings) {
    const fs::path dir = freshDir("warnings");
    const fs::path library = dir / "cases";
    fs::create_directories(library);
    const std::vector<std::string> warnings = {
        "The gantry was tilted by 15 degrees: the slices were resampled onto a regular grid.",
        "The slice spacing changes from 2.5 mm to 1.25 mm at slice 30: the series was resampled at 1.25 mm."};
    writeLibraryCase(library / "angio-tilted", "DOE^TILT", true, warnings);
    fs::create_directories(library / "broken-case");
    std::ofstream(library / "broken-case" / "case.json") << "{";
    const std::string args = "--windowed 960x540 --cases " + library.string() + " --frames 2 --frames-out " +
                             (dir / "frames").string() + " --status " + (dir / "status").string();
    ASSERT_EQ(runKiosk(args, dir / "log"), 0) << slurp(dir / "log");
    const Status s = readStatus(dir / "status");
    EXPECT_EQ(s.lines.at("tile-0"), "angio-tilted resampled warnings 2");
    EXPECT_EQ(s.word("tile-1"), "broken-case");
    EXPECT_NE(s.lines.at("tile-1").find(" broken"), std::string::npos) << "a broken case stays shown as broken";
    EXPECT_EQ(s.lines.at("selected"), "0 angio-tilted");
    const std::string text = slurp(dir / "status");
    for (const auto& w : warnings) EXPECT_NE(text.find("selected-warning " + w + "\n"), std::string::npos) << text;
    // The sentences are drawn: white and yellow text in the band above the
    // toolbar, which is otherwise the bar's dark grey.
    auto frame = readPng(dir / "frames" / frameName(1), 4);
    ASSERT_TRUE(frame.ok());
    const ui::Rect band = ui::computeLayout(960, 540, ui::Layout{}).caseNotes;
    int yellow = 0, white = 0;
    for (int y = static_cast<int>(band.y); y < static_cast<int>(band.y + band.h); ++y)
        for (int x = 0; x < frame->width; ++x) {
            const std::uint8_t* p = frame->row(y) + 4 * x;
            if (p[0] > 200 && p[1] > 170 && p[2] < 90) ++yellow;
            if (p[0] > 200 && p[1] > 200 && p[2] > 200) ++white;
        }
    EXPECT_GT(yellow, 500) << "the heading";
    EXPECT_GT(white, 1500) << "the warnings";
}

namespace {

// dciodvfy's error lines ("Error - ..."); its warnings are its opinions.
std::string dciodvfyErrors(const fs::path& file) {
    const std::string all = volfocus::testing::runCommand("/usr/bin/dciodvfy '" + file.string() + "'").output;
    std::string errors;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("Error", 0) == 0) errors += line + "\n";
    return errors;
}

// One attribute's value as dcmdump prints it: "(0020,000d) UI [1.2.3]".
std::string dicomValue(const fs::path& file, const std::string& tag) {
    const std::string out = volfocus::testing::runCommand("dcmdump +P " + tag + " '" + file.string() + "'").output;
    const auto open = out.find('['), close = out.find(']');
    return open == std::string::npos || close == std::string::npos ? "" : out.substr(open + 1, close - open - 1);
}

std::vector<fs::path> outboxFiles(const fs::path& dir, const std::string& prefix) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().filename().string().rfind(prefix, 0) == 0) files.push_back(e.path());
    return files;
}

// Mean absolute difference of R, G and B over rows [0, rows) of two
// pictures; `flipped`: b upside down.
double meanDifference(const Image& a, const Image& b, int rows, bool flipped) {
    double sum = 0.0;
    long n = 0;
    for (int y = 0; y < rows; ++y)
        for (int x = 0; x < std::min(a.width, b.width); ++x) {
            const std::uint8_t* p = a.row(y) + a.channels * x;
            const std::uint8_t* q = b.row(flipped ? b.height - 1 - y : y) + b.channels * x;
            for (int c = 0; c < 3; ++c) sum += std::abs(int(p[c]) - int(q[c]));
            n += 3;
        }
    return n ? sum / double(n) : 0.0;
}

}  // namespace

// Issue 27, with the joystick alone: on an imported study (phantom-tilt, a
// real scanner's) a distance is placed in Measure mode, then Send to PACS's
// option queues the view as a secondary capture and the distance as a
// TID 1500 report into the outbox: valid for dciodvfy, in the source's
// study, the length the kiosk showed, the picture the screen showed (right
// way up, the toolbar left out). The mode's values line says they wait,
// and, once the real volfocus-outbox has given them to a real PACS (Orthanc,
// where installed), that they were sent. The session played back sends
// nothing again; on a built-in phantom nothing is written and the values
// line says why.
TEST(KioskE2ETest, SendToPacsQueuesTheViewAndItsMeasurementOfAStudyAndNothingOfAPhantom) {
    const fs::path dir = freshDir("send");
    const fs::path library = dir / "cases", outbox = dir / "outbox";
    fs::create_directories(library);
    ASSERT_EQ(runTool(kImport + " " + (fs::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom/phantom-tilt").string() + " " +
                          (library / "tilt").string(),
                      dir / "import.log"),
              0)
        << slurp(dir / "import.log");
    // Rotate -> Measure, a point at the cursor (the axial pane's centre),
    // the stick right, the second point; on to Send to PACS, its option.
    std::string script = "0 attach\n";
    int t = 1500;
    auto press = [&](int b) {
        script += tap(t, b);
        t += 300;
    };
    t = chooseMode(script, t, ui::Mode::Measure);
    press(1);
    script += std::to_string(t) + " axis 0 24000\n" + std::to_string(t + 500) + " axis 0 0\n";
    t += 700;
    press(1);
    t = chooseMode(script, t, ui::Mode::Send);
    press(1);
    const int sendFrame = t / 33;
    ChildProcess kiosk =
        startKiosk({"--cases", library.string(), "--case", "tilt", "--outbox", outbox.string(), "--joystick-script",
                    writeScript(dir, script), "--status", (dir / "status").string(), "--frames-out",
                    (dir / "frames").string(), "--record", (dir / "session.txt").string()},
                   dir / "log");
    ASSERT_GT(kiosk.pid(), 0);
    Status s;
    const bool queued = volfocus::testing::eventually([&] {
        s = readStatus(dir / "status");
        const auto frame = s.values("frame");
        return !frame.empty() && frame[0] > sendFrame + 30 && s.lines.count("send-state");
    });
    ASSERT_TRUE(queued) << slurp(dir / "log") << slurp(dir / "status");
    EXPECT_EQ(s.lines.at("mode"), "Send to PACS");
    EXPECT_EQ(s.lines.at("send-state"), "view waiting for the sender, measurements waiting for the sender");
    const std::vector<double> m = s.values("measurement");
    ASSERT_EQ(m.size(), 8u) << slurp(dir / "status");
    EXPECT_GT(m[0], 5.0) << "a distance across the pane";
    const long lastFrame = static_cast<long>(s.values("frame")[0]);

    const std::vector<fs::path> captures = outboxFiles(outbox, "SC-"), reports = outboxFiles(outbox, "SR-");
    ASSERT_EQ(captures.size(), 1u) << slurp(dir / "log");
    ASSERT_EQ(reports.size(), 1u) << slurp(dir / "log");
    EXPECT_NE(slurp(dir / "log").find("Send to PACS: queued " + captures[0].filename().string()), std::string::npos)
        << slurp(dir / "log");
    auto tilt = io::loadCase(library / "tilt");
    ASSERT_TRUE(tilt) << tilt.error().message;
    const std::string study = tilt->summary.info.studyUid;
    ASSERT_FALSE(study.empty());
    for (const fs::path& file : {captures[0], reports[0]}) {
        SCOPED_TRACE(file.filename().string());
        EXPECT_EQ(dciodvfyErrors(file), "");
        EXPECT_EQ(dicomValue(file, "0020,000d"), study) << "the source's study";
        EXPECT_EQ(dicomValue(file, "0010,0020"), tilt->summary.info.patientId);
    }
    // The report's length is the one the kiosk showed.
    const auto dump = volfocus::testing::runCommand("dsrdump +Pl +Pc '" + reports[0].string() + "'");
    std::smatch length;
    ASSERT_TRUE(std::regex_search(dump.output, length, std::regex(R"re(\(410668003,SCT,"Length"\)="([0-9.]+)")re")))
        << dump.output;
    EXPECT_NEAR(std::stod(length[1]), m[0], 0.01) << dump.output;
    EXPECT_NE(dump.output.find("SCOORD3D"), std::string::npos) << dump.output;

    // The capture is the screen above the toolbar, right way up: against
    // the last frame (the same view; the notice, drawn just above the
    // toolbar at this size, left out), and against it upside down.
    const ui::ScreenLayout l = ui::computeLayout(320, 240, ui::Layout{});
    const fs::path png = dir / "capture.png";
    ASSERT_EQ(runTool("dcmj2pnm +on '" + captures[0].string() + "' '" + png.string() + "'", dir / "dcmj2pnm.log"), 0)
        << slurp(dir / "dcmj2pnm.log");
    auto capture = readPng(png, 4);
    ASSERT_TRUE(capture.ok()) << capture.error().message;
    EXPECT_EQ(capture->width, 320);
    EXPECT_EQ(capture->height, static_cast<int>(l.toolbar.y));
    auto frame = readPng(dir / "frames" / frameName(lastFrame), 4);
    ASSERT_TRUE(frame.ok()) << frame.error().message;
    const int rows = static_cast<int>(l.toolbar.y - 2.5 * l.noticePx);
    const double same = meanDifference(*capture, *frame, rows, false);
    Image shown = Image::blank(320, capture->height, 4);  // the frame's rows the capture holds
    for (int y = 0; y < shown.height; ++y) std::copy(frame->row(y), frame->row(y) + shown.rowBytes(), shown.row(y));
    const double upsideDown = meanDifference(*capture, shown, rows, true);
    std::printf("the capture against the screen: mean difference %.3f, upside down %.1f (of 255)\n", same, upsideDown);
    std::fflush(stdout);  // before the sender's fork copies the buffer
    EXPECT_LT(same, 1.0);
    EXPECT_GT(upsideDown, 10.0 * std::max(same, 0.5));

    // The real sender gives them to a real PACS; the kiosk reads that off
    // the outbox.
    if (fs::exists(volfocus::testing::kOrthanc)) {
        const fs::path pacsDir = dir / "pacs";
        fs::create_directories(pacsDir);
        const int dicomPort = volfocus::testing::freePort();
        volfocus::testing::Orthanc pacs(pacsDir, {pacsDir / "storage", volfocus::testing::freePort(), dicomPort, ""});
        ASSERT_TRUE(pacs.waitUntilUp()) << pacs.log();
        ChildProcess sender(kSender,
                            {"--outbox", outbox.string(), "--pacs", "ORTHANC@127.0.0.1:" + std::to_string(dicomPort),
                             "--aet", "VOLFOCUS", "--once"},
                            dir / "sender.log");
        EXPECT_EQ(sender.wait(), 0) << sender.log();
        const bool sent = volfocus::testing::eventually([&] {
            s = readStatus(dir / "status");
            return s.lines.count("send-state") && s.lines.at("send-state") == "view sent, measurements sent";
        });
        EXPECT_TRUE(sent) << slurp(dir / "status") << sender.log();
        EXPECT_NE(pacs.get("/studies").find("\""), std::string::npos) << "the PACS holds a study";
        pacs.stop();
    } else {
        std::printf("no %s (scripts/install-deps.sh installs orthanc): the send itself is not tried\n",
                    volfocus::testing::kOrthanc);
    }
    kiosk.stop(SIGTERM);

    // The session played back (teaching) sends nothing again.
    const std::string replay = "--cases " + library.string() + " --play " + (dir / "session.txt").string() +
                               " --outbox " + (dir / "replayed-outbox").string() + " --frames-out " +
                               (dir / "frames-replayed").string();
    ASSERT_EQ(runKiosk(replay, dir / "replay.log"), 0) << slurp(dir / "replay.log");
    EXPECT_NE(slurp(dir / "replay.log").find("A session played back sends nothing to the PACS."), std::string::npos)
        << slurp(dir / "replay.log");
    EXPECT_FALSE(fs::exists(dir / "replayed-outbox"));

    // A built-in phantom: nothing is written, and the values line says why.
    const fs::path phantomDir = dir / "phantom";
    fs::create_directories(phantomDir);
    script = "0 attach\n";
    t = chooseMode(script, 1500, ui::Mode::Send);
    press(1);
    const std::string args = "--case phantom-tiny --outbox " + (phantomDir / "outbox").string() +
                             " --joystick-script " + writeScript(phantomDir, script) + " --status " +
                             (phantomDir / "status").string() + " --frames-out " + (phantomDir / "frames").string() +
                             " --frames " + std::to_string(t / 33 + 20);
    ASSERT_EQ(runKiosk(args, phantomDir / "log"), 0) << slurp(phantomDir / "log");
    const Status p = readStatus(phantomDir / "status");
    EXPECT_EQ(p.lines.count("mode") ? p.lines.at("mode") : "", "Send to PACS") << slurp(phantomDir / "status");
    const std::string why = p.lines.count("send-state") ? p.lines.at("send-state") : "";
    EXPECT_NE(why.find("no DICOM study"), std::string::npos) << why;
    EXPECT_NE(why.find("nothing is written"), std::string::npos) << why;
    EXPECT_FALSE(fs::exists(phantomDir / "outbox")) << "nothing written";
}
