// volfocus-inbox under load and attack (issue 28): connections that never
// speak, up to its limits and beyond, a sender that stops in the middle of
// a message, a flood of connections and garbage, an association whose
// process crashes, and several storescu pushes at once. In each, a push from
// an allowed sender still lands, and the library ends as it should: each
// series once, whole, none lost. Everything on this machine's loopback
// (127.0.0.1 for the inbox and storescu; the connections held against it
// come from 127.0.0.2 and beyond, which are this machine too, so that the
// per-address limit can be seen); every server is started and stopped here.
#include "HeldConnection.h"
#include "InboxFixture.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"

#include <gtest/gtest.h>

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace volfocus;
using namespace volfocus::testing;
using io::CaseSummary, io::listCases;

namespace {

// The phantom's slices as another series: new Series and SOP Instance UIDs
// and Series Number, the same voxels, so the same volume checksum.
void writeSeriesCopy(const fs::path& dir, int seriesNumber) {
    fs::create_directories(dir);
    char seriesUid[100];
    dcmGenerateUniqueIdentifier(seriesUid, SITE_SERIES_UID_ROOT);
    for (const auto& entry : fs::directory_iterator(kPhantom)) {
        if (entry.path().filename().string().rfind('I', 0) != 0) continue;
        DcmFileFormat file;
        ASSERT_TRUE(file.loadFile(entry.path().c_str()).good()) << entry.path();
        DcmDataset& data = *file.getDataset();
        char instanceUid[100];
        dcmGenerateUniqueIdentifier(instanceUid, SITE_INSTANCE_UID_ROOT);
        data.putAndInsertString(DCM_SeriesInstanceUID, seriesUid);
        data.putAndInsertString(DCM_SOPInstanceUID, instanceUid);
        data.putAndInsertString(DCM_SeriesNumber, std::to_string(seriesNumber).c_str());
        ASSERT_TRUE(file.saveFile((dir / entry.path().filename()).c_str(), EXS_Unknown, EET_UndefinedLength,
                                  EGL_recalcGL, EPD_noChange, 0, 0, EWM_updateMeta)
                        .good());
    }
}

// storescu pushing a folder, as a process the test holds; `times` over in
// one association (each object sent again replaces itself in the spool).
std::unique_ptr<ChildProcess> startPush(int port, const fs::path& folder, const fs::path& log, int times = 1) {
    std::vector<std::string> args{"-v",  "-aet", kPacsAe, "-aec",      kInboxAe,
                                  "+sd", "+r",   "-nh",   "127.0.0.1", std::to_string(port)};
    for (int n = 0; n < times; ++n) args.push_back(folder.string());
    return std::make_unique<ChildProcess>("storescu", args, log);
}

class InboxLoadE2ETest : public InboxFixture {
protected:
    // The library holds exactly `count` cases, each whole, each with the
    // phantom's volume, each of another series: none lost, none twice, none partial.
    void expectLibraryOf(std::size_t count, const std::string& checksum, ChildProcess& inbox) {
        const auto cases = listCases(library(), true);
        ASSERT_TRUE(cases) << cases.error().message;
        EXPECT_EQ(cases->size(), count) << inbox.log();
        std::set<std::string> series;
        for (const CaseSummary& c : *cases) {
            EXPECT_FALSE(c.broken) << c.id << ": " << c.problem;
            EXPECT_EQ(c.checksum, checksum) << c.id;
            EXPECT_EQ(c.geometry.dimensions.z, 54) << c.id;
            series.insert(c.info.seriesUid);
        }
        EXPECT_EQ(series.size(), count);
        EXPECT_EQ(libraryEntries(library()).size(), count) << "a case half written is left in the library";
        EXPECT_EQ(inbox.count("wrote case"), static_cast<int>(count)) << inbox.log();
    }

    // Nothing left in the spool once every association has ended and every
    // series has been imported.
    bool spoolIsEmpty() const { return filesUnder(spool()) == 0; }
};

// Connections held open against the inbox, from one address or several,
// some sending the start of an A-ASSOCIATE-RQ PDU and nothing more.
struct HeldCase {
    const char* name;
    std::vector<std::string> options;
    std::vector<std::string> sources;  // one held connection per entry
    std::string sends;                 // what each sends, then nothing
    int refused;                       // how many of them the inbox closes at once
    const char* refusedBecause;        // the option named in the log for them
    bool pushWaits;                    // the push is refused until the held ones time out
};

void PrintTo(const HeldCase& c, std::ostream* out) { *out << c.name; }

class InboxHeldE2ETest : public InboxLoadE2ETest, public ::testing::WithParamInterface<HeldCase> {};

TEST_P(InboxHeldE2ETest, HeldConnectionsNeverKeepAnAllowedPushOut) {
    const HeldCase& c = GetParam();
    const std::string expected = importedChecksum(work());
    auto inbox = startInbox(c.options);
    std::vector<std::unique_ptr<HeldConnection>> held;
    for (const std::string& source : c.sources) {
        held.push_back(std::make_unique<HeldConnection>(source, port_));
        ASSERT_TRUE(held.back()->connected()) << source;
        if (!c.sends.empty()) {
            EXPECT_TRUE(held.back()->send(c.sends));
        }
    }
    // Those beyond a limit, the last ones, are closed at once; the others
    // are held (looked at once, now: they are closed only by their
    // --request-timeout).
    const std::size_t kept = held.size() - static_cast<std::size_t>(c.refused);
    for (std::size_t n = kept; n < held.size(); ++n)
        EXPECT_TRUE(held[n]->closedByInbox(kGenerous)) << n << "\n" << inbox->log();
    for (std::size_t n = 0; n < kept; ++n)
        EXPECT_FALSE(held[n]->closedByInbox(std::chrono::milliseconds(0))) << n << "\n" << inbox->log();
    // The inbox closes a refused connection, then logs it: the line may
    // come a moment after the test sees the close.
    EXPECT_TRUE(eventually([&] { return inbox->count("Refused the connection from 127.0.0.") >= c.refused; }))
        << inbox->log();
    EXPECT_EQ(inbox->count("Refused the connection from 127.0.0."), c.refused) << inbox->log();
    if (c.refused > 0) {
        EXPECT_TRUE(inbox->logged(c.refusedBecause)) << inbox->log();
    }
    if (c.pushWaits) {
        // Every place is taken: the push is refused at once, not queued ...
        EXPECT_NE(storescu(kPacsAe, "refused.log"), 0) << slurp(work() / "refused.log");
        // ... until the held connections' --request-timeout frees them.
        ASSERT_TRUE(eventually([&] { return storescu(kPacsAe) == 0; })) << inbox->log();
    } else {
        EXPECT_EQ(storescu(kPacsAe), 0) << slurp(work() / "storescu.log") << inbox->log();
    }
    ASSERT_TRUE(inbox->waitFor("wrote case ")) << inbox->log();
    held.clear();
    ASSERT_TRUE(eventually([&] { return spoolIsEmpty(); })) << inbox->log();
    EXPECT_TRUE(inbox->alive());
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    expectLibraryOf(1, expected, *inbox);
}

// The start of an A-ASSOCIATE-RQ (PS3.8 9.3.2): type 01H, a length of 256
// bytes, the protocol version, and then the sender stops.
const std::string kHalfAssociateRq{"\x01\x00\x00\x00\x01\x00\x00\x01\x00\x00", 10};

INSTANTIATE_TEST_SUITE_P(Held, InboxHeldE2ETest,
                         ::testing::Values(
                             // --request-timeout 60: the held connections outlast the push.
                             HeldCase{"perAddressLimitHeld",
                                      {"--request-timeout", "60"},
                                      {"127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2"},
                                      "",
                                      0,
                                      "",
                                      false},
                             HeldCase{"beyondThePerAddressLimit",
                                      {"--request-timeout", "60"},
                                      {"127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2"},
                                      "",
                                      2,
                                      "as many as --max-per-address allows",
                                      false},
                             HeldCase{"stoppedInTheMiddleOfTheAssociationRequest",
                                      {"--request-timeout", "60"},
                                      {"127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.2"},
                                      kHalfAssociateRq,
                                      1,
                                      "as many as --max-per-address allows",
                                      false},
                             // Beyond every limit: from three addresses, more than
                             // --max-associations, freed by --request-timeout (10 s here, so
                             // that the first push surely meets them held on a loaded machine).
                             HeldCase{"beyondTheTotalLimit",
                                      {"--max-associations", "6", "--max-per-address", "3", "--request-timeout", "10"},
                                      {"127.0.0.2", "127.0.0.2", "127.0.0.2", "127.0.0.3", "127.0.0.3", "127.0.0.3",
                                       "127.0.0.4"},
                                      kHalfAssociateRq,
                                      1,
                                      "as many as --max-associations allows",
                                      true}),
                         [](const auto& held) { return std::string(held.param.name); });

// A sender that stops in the middle of its push (SIGSTOP: its connection
// stays open, in the middle of a PDU or between two) ends its own
// association after --dimse-timeout, which is discarded; a push from
// another sender meanwhile lands.
TEST_F(InboxLoadE2ETest, ASenderThatStopsMidPushEndsOnlyItsOwnAssociation) {
    const std::string expected = importedChecksum(work());
    writeSeriesCopy(work() / "stopped", 901);
    writeSeriesCopy(work() / "other", 902);
    auto inbox = startInbox({"--dimse-timeout", "2"});
    auto stopped = startPush(port_, work() / "stopped", work() / "stopped.log");
    ASSERT_TRUE(eventually([&] { return filesUnder(spool() / "incoming") >= 3; })) << inbox->log();
    ::kill(stopped->pid(), SIGSTOP);
    auto other = startPush(port_, work() / "other", work() / "other.log");
    EXPECT_EQ(other->wait(), 0) << slurp(work() / "other.log");
    ASSERT_TRUE(inbox->waitFor("wrote case ")) << inbox->log();
    ASSERT_TRUE(inbox->waitFor("discarded (")) << inbox->log();
    ::kill(stopped->pid(), SIGKILL);
    stopped->wait();
    ASSERT_TRUE(eventually([&] { return spoolIsEmpty(); })) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    expectLibraryOf(1, expected, *inbox);
}

// A flood of connections from one address, most sending garbage (random
// bytes, or a PDU header announcing more than follows), each closed at once
// by its sender, while an allowed sender pushes from another: the push
// lands, and the inbox still answers an echo.
TEST_F(InboxLoadE2ETest, AFloodOfConnectionsAndGarbageLeavesTheInboxServing) {
    const std::string expected = importedChecksum(work());
    auto inbox = startInbox();
    auto push = startPush(port_, kPhantom, work() / "push.log");
    std::mt19937 random(28);  // a fixed seed: the same flood every run
    int connected = 0;
    for (int n = 0; n < 400; ++n) {
        HeldConnection flood("127.0.0.2", port_);
        if (!flood.connected()) continue;
        ++connected;
        std::string bytes;
        switch (n % 4) {
        case 0: break;  // connect and close
        case 1:
            for (int i = 0; i < 200; ++i) bytes += static_cast<char>(random() & 0xff);
            break;
        case 2: bytes = kHalfAssociateRq; break;
        case 3:
            // Every PDU type, with a length beyond any Maximum Length.
            bytes = std::string{static_cast<char>(1 + random() % 7), 0, '\x7f', '\xff', '\xff', '\xff'};
            for (int i = 0; i < 64; ++i) bytes += static_cast<char>(random() & 0xff);
            break;
        }
        if (!bytes.empty()) flood.send(bytes);
    }
    EXPECT_GT(connected, 300);
    EXPECT_EQ(push->wait(), 0) << slurp(work() / "push.log") << inbox->log();
    ASSERT_TRUE(inbox->waitFor("wrote case ")) << inbox->log();
    EXPECT_TRUE(inbox->alive());
    ASSERT_TRUE(eventually([&] {
        return runTool(format("echoscu -aet ECHOSCU -aec {} 127.0.0.1 {}", kInboxAe, port_), work() / "echo.log") == 0;
    })) << slurp(work() / "echo.log")
        << inbox->log();
    ASSERT_TRUE(eventually([&] { return spoolIsEmpty(); })) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    expectLibraryOf(1, expected, *inbox);
}

// Whatever goes wrong inside one association's process, here a crash
// (SIGSEGV sent to it in the middle of its push), ends that association
// alone: what it brought is discarded and logged, the other push lands,
// and the same series sent again afterwards lands too.
TEST_F(InboxLoadE2ETest, AnAssociationWhoseProcessCrashesIsDiscardedAndTheOthersGoOn) {
    const std::string expected = importedChecksum(work());
    writeSeriesCopy(work() / "crashed", 903);
    writeSeriesCopy(work() / "other", 904);
    auto inbox = startInbox();
    // Three times over: still going when the signal comes.
    auto crashed = startPush(port_, work() / "crashed", work() / "crashed.log", 3);
    pid_t process = 0;
    ASSERT_TRUE(eventually([&] {
        std::smatch m;
        const std::string log = inbox->log();
        if (std::regex_search(log, m, std::regex("accepted \\(process ([0-9]+)\\)"))) process = std::stoi(m[1]);
        return process != 0;
    })) << inbox->log();
    auto other = startPush(port_, work() / "other", work() / "other.log");
    ASSERT_TRUE(eventually([&] { return filesUnder(spool() / "incoming") >= 6; })) << inbox->log();
    ASSERT_EQ(::kill(process, SIGSEGV), 0);
    EXPECT_NE(crashed->wait(), 0) << slurp(work() / "crashed.log");
    EXPECT_EQ(other->wait(), 0) << slurp(work() / "other.log");
    // By SIGSEGV (11), or under AddressSanitizer, which takes the signal, by its abort (6).
    ASSERT_TRUE(inbox->waitFor("was ended by signal ")) << inbox->log();
    ASSERT_TRUE(inbox->waitFor("wrote case ")) << inbox->log();
    EXPECT_TRUE(inbox->logged("cut off before it was released")) << inbox->log();
    // Sent again, whole.
    auto again = startPush(port_, work() / "crashed", work() / "again.log");
    EXPECT_EQ(again->wait(), 0) << slurp(work() / "again.log");
    ASSERT_TRUE(eventually([&] { return inbox->count("wrote case") == 2; })) << inbox->log();
    ASSERT_TRUE(eventually([&] { return spoolIsEmpty(); })) << inbox->log();
    EXPECT_TRUE(inbox->alive());
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    expectLibraryOf(2, expected, *inbox);
}

// Several senders pushing different series at once: served side by side,
// each series lands once and whole.
struct ConcurrentCase {
    const char* name;
    int pushes;
};

void PrintTo(const ConcurrentCase& c, std::ostream* out) { *out << c.name; }

class InboxConcurrentE2ETest : public InboxLoadE2ETest, public ::testing::WithParamInterface<ConcurrentCase> {};

TEST_P(InboxConcurrentE2ETest, ConcurrentPushesOfDifferentSeriesEachLandOnce) {
    const ConcurrentCase& c = GetParam();
    const std::string expected = importedChecksum(work());
    for (int n = 0; n < c.pushes; ++n) writeSeriesCopy(work() / format("series-{}", n), 910 + n);
    auto inbox = startInbox();
    std::vector<std::unique_ptr<ChildProcess>> pushes;
    for (int n = 0; n < c.pushes; ++n)
        pushes.push_back(startPush(port_, work() / format("series-{}", n), work() / format("push-{}.log", n)));
    for (int n = 0; n < c.pushes; ++n)
        EXPECT_EQ(pushes[static_cast<std::size_t>(n)]->wait(), 0)
            << slurp(work() / format("push-{}.log", n)) << inbox->log();
    // Each association's process logs its release after the sender has its answer.
    ASSERT_TRUE(eventually([&] { return inbox->count(" released: ") >= c.pushes; })) << inbox->log();
    // Side by side: every push's association was accepted before the first ended.
    const std::string log = inbox->log();
    const auto firstEnd = log.find(" released: ");
    ASSERT_NE(firstEnd, std::string::npos) << log;
    EXPECT_EQ(inbox->count("accepted (process"), c.pushes) << log;
    int acceptedBefore = 0;
    for (auto at = log.find("accepted (process"); at != std::string::npos && at < firstEnd;
         at = log.find("accepted (process", at + 1))
        ++acceptedBefore;
    EXPECT_EQ(acceptedBefore, c.pushes) << log;
    ASSERT_TRUE(eventually([&] { return inbox->count("wrote case") == c.pushes; })) << inbox->log();
    ASSERT_TRUE(eventually([&] { return spoolIsEmpty(); })) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    expectLibraryOf(static_cast<std::size_t>(c.pushes), expected, *inbox);
}

INSTANTIATE_TEST_SUITE_P(Pushes, InboxConcurrentE2ETest,
                         ::testing::Values(ConcurrentCase{"two", 2}, ConcurrentCase{"four", 4}),
                         [](const auto& pushes) { return std::string(pushes.param.name); });

}  // namespace
