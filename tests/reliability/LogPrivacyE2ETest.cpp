// Patient names and IDs never go to the log in clear text (issue 6 item 6).
// The kiosk's stderr is the journal (systemd/volfocus-kiosk.service); the
// journal is read by whoever maintains the machine and is kept for weeks.
// Case folder names are chosen by whoever imports a case and are often the
// patient's name or number, so the log names library cases by alias
// ("case #" and a hash) as well. The screen shows the names; that is where
// the surgeon needs them.
//
// The runs below take the kiosk through the paths that log a case: resuming
// a saved view, a saved view of another case, a case folder that has gone,
// a broken case, playing a session. The patient's name, in the forms folder
// names spell it, and ID must appear nowhere in what it writes.
#include "KioskProcess.h"
#include "core/CtaPhantom.h"
#include "io/CaseFile.h"
#include "kiosk/ui/Scene.h"
#include "kiosk/ui/SceneText.h"
#include "kiosk/ui/SessionFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>
#include <vector>

namespace volfocus {
namespace {

namespace fs = std::filesystem;
using namespace reliability;

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The words that must not show, matched without regard to case.
const std::vector<std::string> kSecrets{"OKONKWO^ADAEZE", "OKONKWO ADAEZE", "OKONKWO_ADAEZE", "okonkwo-adaeze",
                                        "MRN-4711-93",    "NIEMINEN^TUULI", "MRN-5150-07"};

struct PrivacyRun {
    std::string name;
    std::vector<std::string> args;
    std::string expectInLog;  // shows that the run reached the path that logs the case
};

TEST(LogPrivacyE2ETest, PatientNamesIdsAndCaseFolderNamesNeverReachTheLog) {
    const fs::path dir = freshDir("privacy");
    const fs::path cases = dir / "cases";
    fs::create_directories(cases);
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    io::CaseInfo info;
    info.patientName = "OKONKWO^ADAEZE";
    info.patientId = "MRN-4711-93";
    info.studyDate = "20260301";
    info.studyDescription = "CTA circle of Willis";
    info.defaultFocus = phantom->defaultFocus;
    // Folders named as a busy radiographer names them.
    const std::string caseName = "okonkwo_adaeze", brokenName = "MRN-5150-07", goneName = "nieminen^tuuli";
    ASSERT_TRUE(io::writeCase(cases / caseName, phantom->volume, info).ok());
    fs::create_directories(cases / brokenName);
    std::ofstream(cases / brokenName / "case.json") << "{\"patient\": {\"name\": \"NIEMINEN^TUULI\"";

    const std::string view =
        ui::viewStateText(ui::makeScene(caseName, phantom->volume.geometry(), phantom->defaultFocus));
    auto stateDir = [&](const std::string& name, const std::string& text) {
        const fs::path d = dir / name;
        fs::create_directories(d);
        std::ofstream(d / "view-state.txt") << text;
        return d.string();
    };
    ui::Session session;
    session.caseId = caseName;
    session.initialView = view;
    for (int f = 0; f < 30; ++f) session.lines.push_back({true, f == 0 ? 0 : 33'333, {}});
    ASSERT_TRUE(writeFileAtomically(dir / "session.txt", ui::toText(session)).ok());
    std::string otherView = view;
    otherView.replace(otherView.find("case " + caseName), 5 + caseName.size(), "case " + goneName);

    const std::vector<PrivacyRun> runs{
        {"resume",
         {"--state-dir", stateDir("s1", "volfocus-kiosk-state 1\ncase " + caseName + "\n" + view)},
         "Resuming case #"},
        {"resume-other-view",
         {"--state-dir", stateDir("s2", "volfocus-kiosk-state 1\ncase " + caseName + "\n" + otherView)},
         "is the view of case"},
        {"resume-gone",
         {"--state-dir", stateDir("s3", "volfocus-kiosk-state 1\ncase " + goneName + "\n" + view)},
         "Resuming case #"},
        {"broken", {"--case", brokenName}, "cases in the library"},
        {"play", {"--play", (dir / "session.txt").string()}, "cases in the library"},
    };
    for (const PrivacyRun& run : runs) {
        std::vector<std::string> args{"--windowed",
                                      "160x120",
                                      "--no-evdev",
                                      "--cases",
                                      cases.string(),
                                      "--frames",
                                      "20",
                                      "--frames-out",
                                      (dir / ("frames-" + run.name)).string(),
                                      "--resource-report",
                                      "10"};
        args.insert(args.end(), run.args.begin(), run.args.end());
        const fs::path log = dir / ("log-" + run.name);
        const int code = runKiosk(args, log);
        const std::string text = slurp(log);
        std::printf("privacy: run %s exit %d, %zu bytes of log:\n%s", run.name.c_str(), code, text.size(),
                    text.c_str());
        EXPECT_EQ(code, 0) << run.name << ": " << text;
        EXPECT_NE(text.find(run.expectInLog), std::string::npos) << run.name << " did not reach its path: " << text;
        for (const std::string& secret : kSecrets)
            EXPECT_EQ(lower(text).find(lower(secret)), std::string::npos)
                << run.name << ": \"" << secret << "\" is in the log:\n"
                << text;
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace volfocus
