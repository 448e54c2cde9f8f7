// Crash recovery of the real kiosk: a played session killed (SIGKILL) at
// random points of its saves, each kill followed by a restart with nothing
// but the state directory. A kill is placed by the saves it follows (new
// versions of the state file seen while the kiosk runs), not by the wall
// clock, so that a loaded machine, where loading alone can take seconds,
// still kills between saves and not only before the first. Every restart
// must come back into exactly the view that was last saved (never an older
// one), and the persisted view state must never be corrupt: each one is
// parsed and applied as the kiosk would.
// The kill points come from a fixed seed, so a failure is reproducible; the
// test prints the seed, the kills survived and the restart times.
//
// A corrupt state file (the second test) must not stop the kiosk either:
// it starts, shows the case selection, the case (with its default view
// when the saved one does not apply) or, for a case it does not have, the
// error screen that leads back; it never crashes.
#include "KioskProcess.h"
#include "core/CtaPhantom.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/SceneText.h"
#include "support/Sanitizers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <sys/stat.h>

namespace volfocus {
namespace {

namespace fs = std::filesystem;
using namespace reliability;
using Clock = std::chrono::steady_clock;

const fs::path kDemoSession = fs::path(VOLFOCUS_SOURCE_DIR) / "kiosk/demo/demo-session.txt";
constexpr const char* kStateHeader = "volfocus-kiosk-state 1\ncase phantom-small\n";

std::string viewOf(const std::string& text) {
    const auto at = text.find("volfocus-view 1");
    return at == std::string::npos ? std::string() : text.substr(at);
}

std::string stateOf(const std::string& status) {
    const auto at = status.find("\nstate ");
    if (at == std::string::npos) return "";
    const auto end = status.find('\n', at + 7);
    return status.substr(at + 7, end - at - 7);
}

const CtaPhantom& phantomSmall() {
    static const CtaPhantom phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Small)).value();
    return phantom;
}

// The view of a state or status text as the kiosk applies it to the case:
// its view text after applyViewState, or nothing when it does not apply.
std::optional<std::string> appliedView(const std::string& text) {
    ui::Scene scene = ui::makeScene("phantom-small", phantomSmall().volume.geometry(), phantomSmall().defaultFocus);
    if (!ui::applyViewState(scene, viewOf(text), "view-state.txt")) return std::nullopt;
    return ui::viewStateText(scene);
}

// The persisted view state as the kiosk reads it at start: the header, the
// case, and a complete view that applies to the case's scene. Empty when
// valid, else what is wrong.
std::string problemOf(const std::string& text) {
    if (text.rfind(kStateHeader, 0) != 0) return "no 'volfocus-kiosk-state 1' header for phantom-small";
    ui::Scene scene = ui::makeScene("phantom-small", phantomSmall().volume.geometry(), phantomSmall().defaultFocus);
    if (auto r = ui::applyViewState(scene, viewOf(text), "view-state.txt"); !r) return r.error().message;
    return "";
}

// The first line where a view and its re-written text differ, or nothing.
std::string firstDifference(const std::string& a, const std::string& b) {
    std::istringstream x(a), y(b);
    for (std::string l, m; std::getline(x, l);) {
        if (!std::getline(y, m)) return l + "\n  (missing)";
        if (l != m) return l + "\n  " + m;
    }
    return "";
}

std::vector<std::string> restartArgs(const fs::path& dir, int cycle) {
    return {"--windowed",
            "160x120",
            "--no-evdev",
            "--state-dir",
            (dir / "state").string(),
            "--status",
            (dir / "status").string(),
            "--frames-out",
            (dir / ("frames-" + std::to_string(cycle))).string(),
            "--frames",
            "2"};
}

// The state file's text and when that version was written (the rename
// keeps the temporary file's modification time).
struct Saved {
    std::string text;
    std::int64_t writtenNs = 0;
};

Saved savedState(const fs::path& file) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0) return {};
    Saved s{slurp(file), static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec};
    struct stat again {};
    // A save between the stat and the read: take the newer one next time.
    if (::stat(file.c_str(), &again) != 0 || again.st_ino != st.st_ino) return {};
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

// Fifty kills in five chains of ten, each chain with its own state directory
// and seed, so that ctest runs the chains side by side. Under AddressSanitizer
// one chain: ten kills prove the resume path free of memory errors, and a
// chain there takes 70 to 110 s on two cores where the normal build's takes 20.
constexpr int kChains = test::kUnderAddressSanitizer ? 1 : 5;
constexpr int kKillsPerChain = 10;

class CrashRecoveryChainE2ETest : public ::testing::TestWithParam<int> {};

TEST_P(CrashRecoveryChainE2ETest, KillsOfAPlayedSessionEachResumeTheLastSavedView) {
    constexpr int kKills = kKillsPerChain;
    const unsigned kSeed = 20261213u + static_cast<unsigned>(GetParam());
    const fs::path dir = freshDir("crash-" + std::to_string(GetParam()));
    const fs::path stateFile = dir / "state" / "view-state.txt";
    std::mt19937 random(kSeed);
    // Each kill follows 0 to 2 saves of this run, then up to a second, the
    // view's save interval (ViewStateStore::persist): after none it lands in
    // loading or the play's first second, before any save of this run. The
    // demo session's view changes for about two seconds after it opens, so
    // an idle machine saves it twice (at 1.2 and 2.1 s here) and a loaded
    // one, whose frames spread the changes out, more often.
    std::uniform_int_distribution<int> savesBeforeKill(0, 2);
    std::uniform_int_distribution<int> killAfterMs(0, 999);
    // A save is a frame or two after a change of view; this only bounds a
    // kiosk that stopped saving.
    constexpr auto kSaveTimeout = std::chrono::seconds(60);

    int survived = 0, resumedViews = 0, notVerbatim = 0;
    int killsAfter[3] = {};        // by the saves seen before the kill
    std::string roundTripExample;  // a saved line the kiosk writes back differently
    std::vector<double> restartSeconds;
    for (int cycle = 0; cycle < kKills; ++cycle) {
        const int saves = savesBeforeKill(random);
        const int ms = killAfterMs(random);
        ++killsAfter[saves];
        SCOPED_TRACE("kill " + std::to_string(cycle + 1) + " " + std::to_string(ms) + " ms after save " +
                     std::to_string(saves) + " (seed " + std::to_string(kSeed) + ")");
        // The last version of the state file seen while the kiosk ran: each
        // save is a new file renamed into place, stamped when it was written.
        Saved last = savedState(stateFile);
        {
            KioskProcess kiosk({"--windowed", "160x120", "--no-evdev", "--state-dir", (dir / "state").string(),
                                "--play", kDemoSession.string()},
                               dir / "played.log");
            const auto watch = [&] {
                if (Saved now = savedState(stateFile); !now.text.empty() && now.writtenNs != last.writtenNs) {
                    last = now;
                    return true;
                }
                return false;
            };
            int seen = 0;
            for (const auto giveUp = Clock::now() + kSaveTimeout; seen < saves && kiosk.alive();) {
                if (watch()) ++seen;
                if (Clock::now() > giveUp) break;
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            ASSERT_EQ(seen, saves) << "the kiosk saved its view " << seen << " times in " << kSaveTimeout.count()
                                   << " s: " << slurp(dir / "played.log");
            for (const auto killAt = Clock::now() + std::chrono::milliseconds(ms);
                 Clock::now() < killAt && kiosk.alive();) {
                watch();
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            ASSERT_TRUE(kiosk.running()) << "the kiosk ended by itself: " << slurp(dir / "played.log");
            kiosk.stop(SIGKILL);
        }
        const Saved afterKillSaved = savedState(stateFile);
        const std::string& afterKill = afterKillSaved.text;
        if (!afterKill.empty()) {
            const std::string problem = problemOf(afterKill);
            ASSERT_EQ(problem, "") << "the state file is corrupt after the kill:\n" << afterKill;
            // Never older than the last saved one: that version, or a later one.
            EXPECT_GE(afterKillSaved.writtenNs, last.writtenNs) << "the state file went back to an older version";
            if (afterKillSaved.writtenNs == last.writtenNs) {
                EXPECT_EQ(afterKill, last.text);
            }
        } else {
            EXPECT_TRUE(last.text.empty()) << "the state file vanished";
        }

        // Restart with nothing but the state directory.
        const auto start = Clock::now();
        const int code = runKiosk(restartArgs(dir, cycle), dir / "restart.log");
        restartSeconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
        ASSERT_EQ(code, 0) << slurp(dir / "restart.log");
        const std::string status = slurp(dir / "status");
        if (afterKill.empty()) {
            EXPECT_EQ(stateOf(status), "case-select") << status;
        } else {
            EXPECT_EQ(stateOf(status), "explore") << status << slurp(dir / "restart.log");
            // The same view as the kiosk reads it (equal texts once applied).
            EXPECT_EQ(appliedView(status), appliedView(afterKill)) << "the restart did not resume the saved view";
            if (viewOf(status) != viewOf(afterKill) && roundTripExample.empty()) {
                roundTripExample = firstDifference(viewOf(afterKill), viewOf(status));
            }
            if (viewOf(status) != viewOf(afterKill)) ++notVerbatim;
            ++resumedViews;
        }
        // The restart keeps what it resumed.
        if (!afterKill.empty()) {
            EXPECT_EQ(appliedView(slurp(stateFile)), appliedView(afterKill));
        }
        fs::remove_all(dir / ("frames-" + std::to_string(cycle)));
        ++survived;
    }
    // No state directory when every kill came before the first save.
    std::size_t leftovers = 0;
    if (fs::is_directory(dir / "state"))
        for (const auto& e : fs::directory_iterator(dir / "state"))
            if (e.path().filename() != "view-state.txt") ++leftovers;
    std::printf("crash recovery (seed %u): %d of %d SIGKILLs survived, %d restarts resumed a saved view, %d came "
                "back to the case selection (killed before the first save)\n",
                kSeed, survived, kKills, resumedViews, survived - resumedViews);
    std::printf("kills after 0, 1 and 2 saves of the run: %d, %d, %d\n", killsAfter[0], killsAfter[1], killsAfter[2]);
    std::printf("restart to the first frame (160x120, phantom-small, 2 frames, exit): median %.2f s, max %.2f s\n",
                median(restartSeconds), *std::max_element(restartSeconds.begin(), restartSeconds.end()));
    std::printf("temporary files left in the state directory by the kills: %zu\n", leftovers);
    std::printf("restarts whose resumed view text differs from the saved text in the last digits: %d%s%s\n",
                notVerbatim, roundTripExample.empty() ? "" : "; e.g. saved, then shown:\n  ", roundTripExample.c_str());
    EXPECT_EQ(survived, kKills);
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(KillChains, CrashRecoveryChainE2ETest, ::testing::Range(0, kChains),
                         [](const ::testing::TestParamInfo<int>& chain) {
                             return "Chain" + std::to_string(chain.param + 1) + "Of" + std::to_string(kChains);
                         });

TEST(CrashRecoveryE2ETest, ACorruptStateFileNeverStopsTheKiosk) {
    const fs::path dir = freshDir("corrupt");
    // A valid state to cut and bend.
    ASSERT_EQ(runKiosk({"--windowed", "160x120", "--no-evdev", "--case", "phantom-small", "--state-dir",
                        (dir / "state").string(), "--frames-out", (dir / "frames").string(), "--frames", "2"},
                       dir / "log"),
              0)
        << slurp(dir / "log");
    const std::string valid = slurp(dir / "state" / "view-state.txt");
    ASSERT_EQ(problemOf(valid), "") << valid;
    std::string bent = valid;
    bent.replace(bent.find("focus "), 6, "focus nan ");
    struct Row {
        const char* what;
        std::string contents;
        const char* state;  // where the kiosk comes up
    };
    const Row rows[] = {
        {"empty", "", "case-select"},
        {"binary garbage", std::string("\x00\xff\x13volfocus\x00\x01", 13), "case-select"},
        {"cut in the header", valid.substr(0, 20), "case-select"},
        {"cut in the middle of the view (power cut without rename)", valid.substr(0, valid.size() / 2), "explore"},
        {"a view value that is not a number", bent, "explore"},
        {"an unknown case", "volfocus-kiosk-state 1\ncase no-such-case\n" + viewOf(valid), "error"},
        {"a case name that leaves the library", "volfocus-kiosk-state 1\ncase ../../../etc/passwd\n", "error"},
        {"larger than a state file can be", std::string(2 << 20, 'x'), "case-select"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        {
            std::ofstream out(dir / "state" / "view-state.txt", std::ios::binary | std::ios::trunc);
            out.write(row.contents.data(), static_cast<std::streamsize>(row.contents.size()));
        }
        ASSERT_EQ(runKiosk(restartArgs(dir, 0), dir / "log"), 0) << slurp(dir / "log");
        const std::string status = slurp(dir / "status");
        EXPECT_EQ(stateOf(status), row.state) << status << slurp(dir / "log");
        if (stateOf(status) == "explore") {
            // The case with its default view, and a valid state written back.
            EXPECT_EQ(problemOf(slurp(dir / "state" / "view-state.txt")), "");
        }
        fs::remove_all(dir / "frames-0");
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace volfocus
