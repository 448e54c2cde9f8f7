// volfocus-inbox as a PACS meets it: DCMTK's storescu and echoscu, a sender
// that tampers with its requests, and kills in the middle of an
// association. Everything on 127.0.0.1, on ports chosen at run time; every
// server is started and stopped here.
#include "InboxFixture.h"
#include "TamperingScu.h"
#include "TempDir.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"
#include "io/DicomCodecs.h"

#include <gtest/gtest.h>

#include <dcmtk/dcmdata/dcfilefo.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace volfocus;
using io::CaseSummary, io::isSupportedTransferSyntax, io::listCases, io::summarizeCase;
using namespace volfocus::testing;

namespace {

class InboxE2ETest : public InboxFixture {};

}  // namespace

TEST_F(InboxE2ETest, StorescuSeriesBecomesTheCaseVolfocusImportMakes) {
    const std::string expected = importedChecksum(work());
    ASSERT_FALSE(expected.empty());
    auto inbox = startInbox();
    EXPECT_EQ(storescu(kPacsAe), 0) << slurp(work() / "storescu.log");
    ASSERT_TRUE(inbox->waitFor("wrote case ")) << inbox->log();
    const auto cases = listCases(library(), true);
    ASSERT_TRUE(cases) << cases.error().message;
    ASSERT_EQ(cases->size(), 1u) << inbox->log();
    const CaseSummary& received = cases->front();
    EXPECT_FALSE(received.broken) << received.problem;
    EXPECT_EQ(received.checksum, expected);
    EXPECT_EQ(received.geometry.dimensions.z, 54);
    // The DIRFILE is no image: refused, with the reason in the log.
    EXPECT_TRUE(inbox->logged("refused object")) << inbox->log();
    // Sent again: the same series with the same volume is not a second case.
    EXPECT_EQ(storescu(kPacsAe, "again.log"), 0) << slurp(work() / "again.log");
    ASSERT_TRUE(inbox->waitFor("already in the library as case " + received.id)) << inbox->log();
    EXPECT_EQ(libraryEntries(library()), std::vector<std::string>{received.id});
    // Never a patient's name in the log.
    ASSERT_FALSE(received.info.patientName.empty());
    EXPECT_EQ(inbox->log().find(received.info.patientName), std::string::npos) << received.info.patientName;
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    EXPECT_TRUE(inbox->logged("Stopped.")) << inbox->log();
}

TEST_F(InboxE2ETest, EchoSucceedsAndAnUnknownCallerIsRefusedAtAssociation) {
    auto inbox = startInbox();
    EXPECT_EQ(runTool(format("echoscu -aet ECHOSCU -aec {} 127.0.0.1 {}", kInboxAe, port_), work() / "echo.log"), 0)
        << slurp(work() / "echo.log");
    // A-ASSOCIATE-RJ: echoscu and storescu fail, and the inbox logs who tried.
    EXPECT_NE(runTool(format("echoscu -aet INTRUDER -aec {} 127.0.0.1 {}", kInboxAe, port_), work() / "bad.log"), 0);
    EXPECT_NE(slurp(work() / "bad.log").find("Calling AE Title Not Recognized"), std::string::npos)
        << slurp(work() / "bad.log");
    EXPECT_NE(storescu("INTRUDER"), 0);
    EXPECT_TRUE(inbox->waitFor("from AE \"INTRUDER\" at 127.0.0.1: calling AE title not recognized")) << inbox->log();
    EXPECT_EQ(inbox->count("AE \"INTRUDER\""), 2) << inbox->log();
    // The wrong called AE title is refused too.
    EXPECT_NE(runTool(format("echoscu -aet ECHOSCU -aec SOMEONE 127.0.0.1 {}", port_), work() / "called.log"), 0);
    EXPECT_TRUE(inbox->waitFor("called AE title not recognized")) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    EXPECT_TRUE(libraryEntries(library()).empty());
    EXPECT_EQ(filesUnder(spool()), 0);
}

// Each limit refuses with 0xA700 (Out of Resources) and leaves nothing.
struct LimitCase {
    const char* name;
    std::vector<std::string> options;
    const char* logged;
};

void PrintTo(const LimitCase& c, std::ostream* out) { *out << c.name; }

class InboxLimitE2ETest : public InboxE2ETest, public ::testing::WithParamInterface<LimitCase> {};

TEST_P(InboxLimitE2ETest, AnObjectBeyondTheLimitIsRefusedAndTheLibraryIsUnchanged) {
    auto inbox = startInbox(GetParam().options);
    EXPECT_EQ(storescu(kPacsAe), 0) << slurp(work() / "storescu.log");
    const std::string sent = slurp(work() / "storescu.log");
    EXPECT_NE(sent.find("Received Store Response (Refused: OutOfResources)"), std::string::npos) << sent;
    ASSERT_TRUE(inbox->waitFor(GetParam().logged)) << inbox->log();
    // The association's end is logged after its objects: nothing is left to
    // settle, and nothing reached the library.
    ASSERT_TRUE(eventually([&] { return inbox->logged(" released: ") || inbox->logged(" discarded ("); }))
        << inbox->log();
    EXPECT_EQ(filesUnder(spool()), 0) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    EXPECT_FALSE(inbox->logged("wrote case")) << inbox->log();
    EXPECT_TRUE(libraryEntries(library()).empty());
}

// The phantom's series is 54 slices of 512 x 512 x 16 bits, 28 MB.
INSTANTIATE_TEST_SUITE_P(
    Limits, InboxLimitE2ETest,
    ::testing::Values(LimitCase{"series", {"--max-series-mb", "10"}, "over --max-series-mb"},
                      LimitCase{"association", {"--max-association-mb", "10"}, "more than --max-association-mb 10"},
                      LimitCase{"freeSpace", {"--min-free-mb", "1000000000"}, "--min-free-mb"}),
    [](const auto& limit) { return std::string(limit.param.name); });

// Stopped in the middle of an association: SIGKILL leaves its objects in
// incoming/, which the next start discards; SIGTERM cuts the association at
// its next command and discards them at once. Either way nothing of it
// reaches the library, also once the restarted inbox has settled.
struct StopCase {
    const char* name;
    int signal;
    int exitCode;             // of the stopped inbox: -signal when killed
    bool leftInIncoming;      // objects still in incoming/ after the stop
    const char* restartLogs;  // what the restarted inbox says of them, if anything
};

void PrintTo(const StopCase& c, std::ostream* out) { *out << c.name; }

class InboxStopE2ETest : public InboxE2ETest, public ::testing::WithParamInterface<StopCase> {};

TEST_P(InboxStopE2ETest, StoppedDuringAnAssociationLeavesTheLibraryUnchanged) {
    const StopCase& c = GetParam();
    auto inbox = startInbox();
    // The series listed many times over, all sent in one association, so
    // that it is still going when the stop comes (storescu's --repeat sends
    // one object every few seconds).
    std::vector<std::string> args{"-aet", kPacsAe, "-aec", kInboxAe, "127.0.0.1", std::to_string(port_)};
    for (int copy = 0; copy < 20; ++copy)
        for (const auto& entry : fs::directory_iterator(kPhantom))
            if (entry.path().filename().string().rfind('I', 0) == 0) args.push_back(entry.path().string());
    ChildProcess sender("storescu", args, work() / "storescu.log");
    ASSERT_TRUE(eventually([&] { return filesUnder(spool() / "incoming") >= 5; })) << inbox->log();
    EXPECT_EQ(inbox->stop(c.signal), c.exitCode) << inbox->log();
    // Whatever storescu makes of the broken association, it is not waited for.
    sender.stop(SIGKILL);
    EXPECT_TRUE(libraryEntries(library()).empty());
    EXPECT_EQ(filesUnder(spool() / "incoming") >= 5, c.leftInIncoming) << inbox->log();
    if (!c.leftInIncoming) {
        EXPECT_TRUE(inbox->logged("the inbox is stopping")) << inbox->log();
    }
    // Restarted on the same spool; once more than the settle time has
    // passed, nothing has been imported.
    auto restarted = startInbox();
    if (*c.restartLogs) {
        EXPECT_TRUE(restarted->logged(c.restartLogs)) << restarted->log();
    }
    EXPECT_EQ(filesUnder(spool()), 0);
    const auto settledAt = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    EXPECT_FALSE(eventually(
        [&] { return restarted->logged("wrote case"); },
        std::chrono::duration_cast<std::chrono::milliseconds>(settledAt - std::chrono::steady_clock::now())));
    EXPECT_EQ(restarted->stop(SIGTERM), 0) << restarted->log();
    EXPECT_TRUE(libraryEntries(library()).empty());
}

INSTANTIATE_TEST_SUITE_P(Signals, InboxStopE2ETest,
                         ::testing::Values(StopCase{"sigkill", SIGKILL, -SIGKILL, true,
                                                    "cut off before it was released"},
                                           StopCase{"sigterm", SIGTERM, 0, false, ""}),
                         [](const auto& stop) { return std::string(stop.param.name); });

// A released series waits in the spool across a restart and is imported
// by the next inbox once it has settled.
TEST_F(InboxE2ETest, ASeriesReleasedBeforeARestartIsImportedAfterIt) {
    const std::string expected = importedChecksum(work());
    auto first = startInbox({"--settle", "3600"});
    EXPECT_EQ(storescu(kPacsAe), 0) << slurp(work() / "storescu.log");
    ASSERT_TRUE(first->waitFor("filed in the spool")) << first->log();
    EXPECT_EQ(first->stop(SIGKILL), -SIGKILL);
    EXPECT_TRUE(libraryEntries(library()).empty());
    EXPECT_EQ(filesUnder(spool() / "series"), 54);
    auto second = startInbox();
    EXPECT_TRUE(second->logged("is waiting in the spool to be imported")) << second->log();
    ASSERT_TRUE(second->waitFor("wrote case ")) << second->log();
    const auto cases = listCases(library(), true);
    ASSERT_TRUE(cases) << cases.error().message;
    ASSERT_EQ(cases->size(), 1u);
    EXPECT_EQ(cases->front().checksum, expected);
    EXPECT_EQ(filesUnder(spool()), 0);
    EXPECT_EQ(second->stop(SIGTERM), 0) << second->log();
}

// What the sender claims and what it sends disagree, or the object is no
// whole image: refused with a failure status, nothing reaches the library.
struct TamperCase {
    const char* name;
    Uint16 status;
    // Changes the data set and says which SOP Class and Instance UIDs the request names.
    void (*tamper)(DcmDataset& data, std::string& sopClass, std::string& sopInstance);
};

const TamperCase kTamperCases[] = {
    {"noPixelData", 0xA900, [](DcmDataset& d, std::string&, std::string&) { d.findAndDeleteElement(DCM_PixelData); }},
    {"instanceDiffers", 0xA900, [](DcmDataset&, std::string&, std::string& i) { i += ".9"; }},
    {"classDiffers", 0xA900,
     [](DcmDataset& d, std::string&, std::string&) { d.putAndInsertString(DCM_SOPClassUID, UID_MRImageStorage); }},
    {"truncatedPixels", 0xA900,
     [](DcmDataset& d, std::string&, std::string&) {
         const Uint8 few[64] = {};
         d.putAndInsertUint8Array(DCM_PixelData, few, sizeof few);
     }},
};

TEST_F(InboxE2ETest, TamperedAndNonImageObjectsAreRefusedWithAFailureStatus) {
    auto inbox = startInbox();
    TamperingScu sender(kPacsAe, kInboxAe, port_);
    OFList<OFString> syntaxes;
    syntaxes.push_back(UID_LittleEndianExplicitTransferSyntax);
    sender.addPresentationContext(UID_CTImageStorage, syntaxes);
    sender.addPresentationContext(UID_EncapsulatedPDFStorage, syntaxes);
    ASSERT_TRUE(sender.initNetwork().good());
    ASSERT_TRUE(sender.negotiateAssociation().good()) << inbox->log();
    // A storage class that is no image is not even negotiated.
    EXPECT_EQ(sender.findPresentationContextID(UID_EncapsulatedPDFStorage, UID_LittleEndianExplicitTransferSyntax), 0);
    const T_ASC_PresentationContextID ct =
        sender.findPresentationContextID(UID_CTImageStorage, UID_LittleEndianExplicitTransferSyntax);
    ASSERT_NE(ct, 0);
    for (const TamperCase& c : kTamperCases) {
        DcmFileFormat file;
        ASSERT_TRUE(file.loadFile((kPhantom / "I10").c_str()).good());
        DcmDataset& data = *file.getDataset();
        OFString sopInstance;
        data.findAndGetOFString(DCM_SOPInstanceUID, sopInstance);
        std::string requestClass = UID_CTImageStorage;
        std::string requestInstance = sopInstance.c_str();
        c.tamper(data, requestClass, requestInstance);
        EXPECT_EQ(sender.store(ct, requestClass, requestInstance, data), c.status) << c.name << "\n" << inbox->log();
    }
    EXPECT_TRUE(sender.releaseAssociation().good());
    ASSERT_TRUE(inbox->waitFor(format("released: 0 objects stored, {} refused", std::size(kTamperCases))))
        << inbox->log();
    EXPECT_EQ(inbox->count("refused object"), static_cast<int>(std::size(kTamperCases))) << inbox->log();
    EXPECT_EQ(filesUnder(spool()), 0);
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    EXPECT_TRUE(libraryEntries(library()).empty());
}

// A series the importer refuses (a slice missing in the middle of the
// stack) writes nothing to the library; it is kept in failed/ with why.
TEST_F(InboxE2ETest, ASeriesThatFailsToImportIsMovedToFailedWithItsReason) {
    auto inbox = startInbox();
    std::string files;
    for (const auto& entry : fs::directory_iterator(kPhantom)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind('I', 0) == 0 && name != "I270") files += " '" + entry.path().string() + "'";
    }
    ASSERT_EQ(runTool(format("storescu -aet {} -aec {} 127.0.0.1 {}{}", kPacsAe, kInboxAe, port_, files),
                      work() / "storescu.log"),
              0)
        << slurp(work() / "storescu.log");
    ASSERT_TRUE(inbox->waitFor("import failed, nothing written to the library")) << inbox->log();
    EXPECT_TRUE(inbox->logged("a slice is missing")) << inbox->log();
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
    EXPECT_TRUE(libraryEntries(library()).empty());
    std::vector<fs::path> failed;
    for (const auto& entry : fs::directory_iterator(spool() / "failed")) failed.push_back(entry.path());
    ASSERT_EQ(failed.size(), 1u);
    EXPECT_EQ(filesUnder(failed.front()), 53);
    EXPECT_NE(slurp(failed.front() / "reason.txt").find("a slice is missing"), std::string::npos);
    EXPECT_EQ(filesUnder(spool() / "series"), 0);
}

// dicom/ts: one slice in nine transfer syntaxes, each sent in its own
// association in its own syntax (storescu -R and the proposal option). The
// inbox accepts exactly the syntaxes the importer decodes, and each makes
// the volume volfocus-import makes of 1.dcm.
struct SyntaxCase {
    const char* file;
    const char* propose;  // storescu's option proposing the file's own syntax
};
const SyntaxCase kSyntaxCases[] = {{"1.dcm", "-xe"}, {"2.dcm", "-xi"}, {"3.dcm", "-xb"},
                                   {"4.dcm", "-xr"}, {"5.dcm", "-xs"}, {"6.dcm", "-xs"},
                                   {"7.dcm", "-xt"}, {"8.dcm", "-xt"}, {"9.dcm", "-xv"}};

TEST_F(InboxE2ETest, EverySyntaxTheImporterDecodesIsAcceptedAndMakesTheSameCase) {
    const fs::path ts = fs::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "ts";
    ASSERT_EQ(runTool(std::string(VOLFOCUS_IMPORT_BINARY) + " '" + (ts / "1.dcm").string() + "' '" +
                          (work() / "reference").string() + "'",
                      work() / "import.log"),
              0)
        << slurp(work() / "import.log");
    const std::string expected = summarizeCase(work() / "reference").checksum;
    auto inbox = startInbox();
    int imported = 0;
    for (const SyntaxCase& c : kSyntaxCases) {
        DcmFileFormat file;
        ASSERT_TRUE(file.loadFile((ts / c.file).c_str()).good()) << c.file;
        OFString syntax;
        file.getMetaInfo()->findAndGetOFString(DCM_TransferSyntaxUID, syntax);
        const fs::path log = work() / (std::string(c.file) + ".log");
        runTool(format("storescu -v -R {} -aet {} -aec {} 127.0.0.1 {} '{}'", c.propose, kPacsAe, kInboxAe, port_,
                       (ts / c.file).string()),
                log);
        const bool stored = slurp(log).find("Received Store Response (Success)") != std::string::npos;
        EXPECT_EQ(stored, isSupportedTransferSyntax(syntax.c_str())) << c.file << " in " << syntax << "\n"
                                                                     << slurp(log) << inbox->log();
        if (!stored) continue;
        ++imported;
        ASSERT_TRUE(eventually([&] {
            return inbox->count("wrote case") + inbox->count("already in the library") == imported;
        })) << c.file
            << "\n"
            << inbox->log();
    }
    EXPECT_GE(imported, 8);
    // The files carry different Series Numbers, so the case ids differ; the
    // voxels do not.
    const auto cases = listCases(library(), true);
    ASSERT_TRUE(cases) << cases.error().message;
    EXPECT_EQ(static_cast<int>(cases->size()), inbox->count("wrote case"));
    for (const CaseSummary& c : *cases) EXPECT_EQ(c.checksum, expected) << c.id;
    EXPECT_EQ(inbox->stop(SIGTERM), 0) << inbox->log();
}
