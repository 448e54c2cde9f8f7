// A real PACS pushes to the inbox: Debian's Orthanc, started here with a
// temporary configuration, is given the phantom's series over its REST API
// (POST /instances) and told to send it (POST /modalities/inbox/store). The
// case that appears must be the one volfocus-import makes of the folder,
// also while connections that never speak are held against the inbox.
#include "HeldConnection.h"
#include "InboxProcess.h"
#include "TempDir.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"
#include "support/Orthanc.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace volfocus;
using io::listCases, io::summarizeCase;
using namespace volfocus::testing;

namespace {

const fs::path kPhantom = fs::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt";
// Connections held open, silent, from another address than Orthanc's,
// for longer than the push takes (--request-timeout 60).
struct OrthancCase {
    const char* name;
    std::vector<std::string> heldFrom;
};

void PrintTo(const OrthancCase& c, std::ostream* out) { *out << c.name; }

class OrthancE2ETest : public ::testing::TestWithParam<OrthancCase> {};

}  // namespace

TEST_P(OrthancE2ETest, OrthancPushesTheSeriesAndTheCaseAppears) {
    if (!fs::exists(kOrthanc)) GTEST_SKIP() << "no " << kOrthanc << " (scripts/install-deps.sh installs orthanc)";
    TempDir temp;
    const fs::path library = temp / "cases";
    fs::create_directories(library);
    fs::create_directories(temp / "orthanc");
    ASSERT_EQ(runTool(std::string(VOLFOCUS_IMPORT_BINARY) + " '" + kPhantom.string() + "' '" +
                          (temp / "imported").string() + "'",
                      temp / "import.log"),
              0)
        << slurp(temp / "import.log");
    const std::string expected = summarizeCase(temp / "imported").checksum;
    ASSERT_FALSE(expected.empty());

    ChildProcess inbox(kInbox,
                       {"--port", "0", "--bind", "127.0.0.1", "--aet", "VFINBOX", "--allow", "ORTHANC", "--cases",
                        library.string(), "--spool", (temp / "spool").string(), "--settle", "1", "--min-free-mb", "1",
                        "--request-timeout", "60"},
                       temp / "inbox.log");
    const int inboxPort = listeningPort(inbox);
    ASSERT_GT(inboxPort, 0) << inbox.log();
    std::vector<std::unique_ptr<HeldConnection>> held;
    for (const std::string& source : GetParam().heldFrom) {
        held.push_back(std::make_unique<HeldConnection>(source, inboxPort));
        ASSERT_TRUE(held.back()->connected()) << source;
    }
    const int httpPort = freePort();
    std::ofstream(temp / "orthanc.json") << orthancConfig(
        {temp / "orthanc", httpPort, 0, format(R"("inbox" : [ "VFINBOX", "127.0.0.1", {} ])", inboxPort)});
    ChildProcess orthanc(kOrthanc, {(temp / "orthanc.json").string()}, temp / "orthanc.log");
    const std::string rest = format("http://127.0.0.1:{}", httpPort);
    ASSERT_TRUE(eventually([&] { return runTool("curl -s -f " + rest + "/system", temp / "system.log") == 0; }))
        << slurp(temp / "orthanc.log");

    // The image files; the DIRFILE and the LICENSE are not instances.
    std::string series;
    int uploaded = 0;
    for (const auto& entry : fs::directory_iterator(kPhantom)) {
        if (entry.path().filename().string().rfind('I', 0) != 0) continue;
        ASSERT_EQ(runTool("curl -s -f --data-binary @'" + entry.path().string() + "' " + rest + "/instances",
                          temp / "upload.log"),
                  0)
            << slurp(temp / "upload.log");
        std::smatch m;
        const std::string answer = slurp(temp / "upload.log");
        ASSERT_TRUE(std::regex_search(answer, m, std::regex("\"ParentSeries\"\\s*:\\s*\"([^\"]+)\""))) << answer;
        series = m[1];
        ++uploaded;
    }
    EXPECT_EQ(uploaded, 54);
    ASSERT_EQ(runTool("curl -s -f -X POST -d '" + series + "' " + rest + "/modalities/inbox/store", temp / "store.log"),
              0)
        << slurp(temp / "store.log") << slurp(temp / "orthanc.log") << inbox.log();

    ASSERT_TRUE(inbox.waitFor("wrote case ")) << inbox.log();
    EXPECT_TRUE(inbox.logged("from AE \"ORTHANC\" at 127.0.0.1 accepted")) << inbox.log();
    const auto cases = listCases(library, true);
    ASSERT_TRUE(cases) << cases.error().message;
    ASSERT_EQ(cases->size(), 1u) << inbox.log();
    EXPECT_FALSE(cases->front().broken) << cases->front().problem;
    EXPECT_EQ(cases->front().checksum, expected);
    // The held ones were never closed: the push did not need their places.
    for (auto& connection : held) EXPECT_FALSE(connection->closedByInbox(std::chrono::milliseconds(0)));
    EXPECT_EQ(orthanc.stop(SIGTERM), 0) << slurp(temp / "orthanc.log");
    EXPECT_EQ(inbox.stop(SIGTERM), 0) << inbox.log();
}

INSTANTIATE_TEST_SUITE_P(Pacs, OrthancE2ETest,
                         ::testing::Values(OrthancCase{"alone", {}},
                                           // The default --max-per-address from one address, and more from others.
                                           OrthancCase{"besideHeldConnections",
                                                       {"127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.3",
                                                        "127.0.0.3"}}),
                         [](const auto& c) { return std::string(c.param.name); });
