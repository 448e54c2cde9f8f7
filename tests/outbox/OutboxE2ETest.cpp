// The outbox against a real PACS (issue 27): Debian's Orthanc, started here
// on 127.0.0.1 holding the phantom-tilt series (POST /instances), receives
// the secondary capture and the measurement report that the io writers put
// into an outbox, from the real volfocus-outbox binary. Orthanc's REST API
// says where they landed.
#include "DicomTestSupport.h"
#include "io/MeasurementReport.h"
#include "io/Outbox.h"
#include "io/SecondaryCapture.h"
#include "support/Orthanc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <regex>
#include <set>
#include <thread>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using namespace volfocus::testing;

const std::string kSender = VOLFOCUS_OUTBOX_BINARY;
const fs::path kPhantom = dicomData("phantom-tilt");

const CaseInfo& tiltInfo() {
    static const CaseInfo info = [] {
        auto imported = importFolder(kPhantom);
        EXPECT_TRUE(imported) << imported.error().message;
        return imported ? imported->info : CaseInfo{};
    }();
    return info;
}

Image gradient(int width, int height) {
    Image picture = Image::blank(width, height, 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = picture.row(y) + x * 3;
            p[0] = static_cast<std::uint8_t>(x * 255 / width);
            p[1] = static_cast<std::uint8_t>(y * 255 / height);
            p[2] = static_cast<std::uint8_t>((x ^ y) & 0xff);
        }
    return picture;
}

MeasurementReport aReport() {
    MeasurementReport r;
    const glm::dvec3 a{-12.25, 30.5, 101.75}, b{-4.125, 33.0, 99.5};
    r.lengths.push_back({"distance 1", a, b, {glm::length(b - a), 0.5}});
    return r;
}

// The SOP Instance UIDs written: an SC of `side` x `side` pixels per
// `captures`, and one SR.
std::set<std::string> fillOutbox(const fs::path& outbox, int captures, int side) {
    std::set<std::string> uids;
    for (int i = 0; i < captures; ++i) {
        auto sc = writeSecondaryCapture(outbox, tiltInfo(), {gradient(side, side), "3D view", std::nullopt});
        EXPECT_TRUE(sc) << sc.error().message;
        if (sc) uids.insert(sc->sopInstanceUid);
    }
    auto sr = writeMeasurementReport(outbox, tiltInfo(), aReport());
    EXPECT_TRUE(sr) << sr.error().message;
    if (sr) uids.insert(sr->sopInstanceUid);
    return uids;
}

int filesIn(const fs::path& dir, const std::string& suffix = ".dcm") {
    int n = 0;
    if (!fs::is_directory(dir)) return 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        n += e.is_regular_file() && name.size() >= suffix.size() &&
             name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    }
    return n;
}

std::vector<std::string> quotedIds(const std::string& json) {
    std::vector<std::string> ids;
    const std::regex id("\"([0-9a-f-]{20,})\"");
    for (std::sregex_iterator m(json.begin(), json.end(), id), end; m != end; ++m) ids.push_back((*m)[1]);
    return ids;
}

// A PACS for one test: Orthanc with its DICOM server on a free port,
// holding the source series.
struct Pacs {
    TempDir& temp;
    int dicomPort = freePort();
    int httpPort = freePort();
    std::optional<Orthanc> orthanc;

    explicit Pacs(TempDir& t) : temp(t) {}
    void start() {
        orthanc.emplace(temp.path(), OrthancSetup{temp / "orthanc", httpPort, dicomPort, ""});
        ASSERT_TRUE(orthanc->waitUntilUp()) << orthanc->log();
    }
    void uploadSource() {
        for (const auto& entry : fs::directory_iterator(kPhantom)) {
            if (entry.path().filename().string().rfind('I', 0) != 0) continue;
            ASSERT_EQ(
                runTool("curl -s -f --data-binary @'" + entry.path().string() + "' " + orthanc->rest() + "/instances",
                        temp / "upload.log"),
                0)
                << slurp(temp / "upload.log");
        }
    }
    std::string address() const { return format("ORTHANC@127.0.0.1:{}", dicomPort); }
    // The SOP Instance UIDs Orthanc holds in series other than the source
    // (each series' main tags name its own Series Instance UID; an SR's
    // evidence, deeper down, names the source's too).
    std::multiset<std::string> resultUids() const {
        std::multiset<std::string> uids;
        const std::regex sop("\"SOPInstanceUID\"\\s*:\\s*\"([^\"]+)\"");
        for (const std::string& series : quotedIds(orthanc->get("/series"))) {
            if (orthanc->get("/series/" + series).find(tiltInfo().seriesUid) != std::string::npos) continue;
            const std::string instances = orthanc->get("/series/" + series + "/instances");
            for (std::sregex_iterator m(instances.begin(), instances.end(), sop), end; m != end; ++m)
                uids.insert((*m)[1]);
        }
        return uids;
    }
};

std::vector<std::string> senderArgs(const fs::path& outbox, const Pacs& pacs, std::vector<std::string> more) {
    std::vector<std::string> args{"--outbox", outbox.string(), "--pacs", pacs.address(), "--aet", "VOLFOCUS"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

bool orthancInstalled() { return fs::exists(kOrthanc); }

TEST(OutboxE2ETest, TheCaptureAndTheReportLandInTheSourceSeriesStudy) {
    if (!orthancInstalled()) GTEST_SKIP() << "no " << kOrthanc << " (scripts/install-deps.sh installs orthanc)";
    TempDir temp;
    Pacs pacs(temp);
    ASSERT_NO_FATAL_FAILURE(pacs.start());
    ASSERT_NO_FATAL_FAILURE(pacs.uploadSource());
    const std::set<std::string> written = fillOutbox(temp / "outbox", 1, 64);
    ASSERT_EQ(written.size(), 2u);

    ChildProcess sender(kSender, senderArgs(temp / "outbox", pacs, {"--once"}), temp / "sender.log");
    EXPECT_EQ(sender.wait(), 0) << sender.log();
    EXPECT_EQ(sender.count("sent '"), 2) << sender.log();
    EXPECT_EQ(filesIn(temp / "outbox"), 0);
    EXPECT_EQ(filesIn(temp / "outbox" / kOutboxSent), 2);

    // One study, the source's, now with three series: the CT, the SC, the SR.
    const std::vector<std::string> studies = quotedIds(pacs.orthanc->get("/studies"));
    ASSERT_EQ(studies.size(), 1u) << pacs.orthanc->get("/studies");
    const std::string study = pacs.orthanc->get("/studies/" + studies[0]);
    EXPECT_NE(study.find(tiltInfo().studyUid), std::string::npos) << study;
    const std::string series = pacs.orthanc->get("/studies/" + studies[0] + "/series");
    EXPECT_NE(series.find("\"Modality\" : \"OT\""), std::string::npos) << series;
    EXPECT_NE(series.find("\"Modality\" : \"SR\""), std::string::npos) << series;
    EXPECT_EQ(quotedIds(pacs.orthanc->get("/series")).size(), 3u);
    const auto stored = pacs.resultUids();
    EXPECT_EQ(std::set<std::string>(stored.begin(), stored.end()), written);
    EXPECT_EQ(stored.size(), written.size());
    EXPECT_EQ(pacs.orthanc->stop(), 0) << pacs.orthanc->log();
}

TEST(OutboxE2ETest, WhatWaitsWhileThePacsIsDownArrivesWhenItComesBack) {
    if (!orthancInstalled()) GTEST_SKIP() << "no " << kOrthanc;
    TempDir temp;
    Pacs pacs(temp);
    const std::set<std::string> written = fillOutbox(temp / "outbox", 1, 64);

    // Down: --once keeps everything and says so with 75.
    ChildProcess once(kSender, senderArgs(temp / "outbox", pacs, {"--once", "--timeout", "5"}), temp / "once.log");
    EXPECT_EQ(once.wait(), 75) << once.log();
    EXPECT_TRUE(once.logged("2 objects wait for the next try")) << once.log();
    EXPECT_EQ(filesIn(temp / "outbox"), 2);

    // Running, retrying with backoff; then the PACS comes up.
    ChildProcess sender(kSender, senderArgs(temp / "outbox", pacs, {"--retry", "1", "--timeout", "5"}),
                        temp / "sender.log");
    ASSERT_TRUE(sender.waitFor("next try in 2 s")) << sender.log();
    EXPECT_EQ(filesIn(temp / "outbox"), 2);
    ASSERT_NO_FATAL_FAILURE(pacs.start());
    ASSERT_TRUE(eventually([&] { return filesIn(temp / "outbox" / kOutboxSent) == 2; })) << sender.log();
    EXPECT_EQ(filesIn(temp / "outbox"), 0);
    const auto stored = pacs.resultUids();
    EXPECT_EQ(std::set<std::string>(stored.begin(), stored.end()), written);
    EXPECT_EQ(sender.stop(SIGTERM), 0) << sender.log();
    EXPECT_TRUE(sender.logged("stopped.")) << sender.log();
    EXPECT_EQ(pacs.orthanc->stop(), 0);
}

// SIGKILL at moments spread over the sending of large captures: each kill
// falls before, during or after a transfer. Whatever it hit, nothing is
// lost (every object is waiting or sent) and, once a last run has sent the
// rest, the PACS holds each object once, under the UIDs it was written with.
TEST(OutboxE2ETest, AKilledSenderLosesNothingAndStoresNothingTwice) {
    if (!orthancInstalled()) GTEST_SKIP() << "no " << kOrthanc;
    TempDir temp;
    Pacs pacs(temp);
    ASSERT_NO_FATAL_FAILURE(pacs.start());
    const std::set<std::string> written = fillOutbox(temp / "outbox", 6, 1500);  // 6.75 MB each
    ASSERT_EQ(written.size(), 7u);
    for (int round = 0; round < 8 && filesIn(temp / "outbox") > 0; ++round) {
        ChildProcess sender(kSender, senderArgs(temp / "outbox", pacs, {"--once"}),
                            temp / format("sender-{}.log", round));
        std::this_thread::sleep_for(std::chrono::milliseconds(40 + 60 * round));
        sender.stop(SIGKILL);
        // Where the kill fell, for the reader: the objects sent by then.
        std::printf("round %d: SIGKILL after %d ms, %d of 7 sent\n", round, 40 + 60 * round,
                    filesIn(temp / "outbox" / kOutboxSent));
        std::fflush(stdout);  // before the next fork copies the buffer
        EXPECT_EQ(filesIn(temp / "outbox") + filesIn(temp / "outbox" / kOutboxSent), 7) << "round " << round;
        EXPECT_EQ(filesIn(temp / "outbox" / kOutboxFailed), 0);
    }
    ChildProcess last(kSender, senderArgs(temp / "outbox", pacs, {"--once"}), temp / "last.log");
    EXPECT_EQ(last.wait(), 0) << last.log();
    EXPECT_EQ(filesIn(temp / "outbox" / kOutboxSent), 7);
    const auto stored = pacs.resultUids();
    EXPECT_EQ(stored.size(), 7u);
    EXPECT_EQ(std::set<std::string>(stored.begin(), stored.end()), written);
    EXPECT_EQ(pacs.orthanc->stop(), 0);
}

TEST(OutboxE2ETest, AFileThatIsNotDicomIsSetAsideAndBlocksNothing) {
    if (!orthancInstalled()) GTEST_SKIP() << "no " << kOrthanc;
    TempDir temp;
    Pacs pacs(temp);
    ASSERT_NO_FATAL_FAILURE(pacs.start());
    const std::set<std::string> written = fillOutbox(temp / "outbox", 1, 64);
    // Sorted first, so that it is met before the objects.
    std::ofstream(temp / "outbox" / "0-notes.dcm") << "not an image, a note someone left\n";
    std::ofstream(temp / "outbox" / "SC-x.dcm.tmp-abc123") << "half a write";

    ChildProcess sender(kSender, senderArgs(temp / "outbox", pacs, {"--once"}), temp / "sender.log");
    EXPECT_EQ(sender.wait(), 0) << sender.log();
    EXPECT_TRUE(sender.logged("moved '0-notes.dcm' to failed/: it is not a DICOM file")) << sender.log();
    EXPECT_EQ(filesIn(temp / "outbox" / kOutboxSent), 2) << sender.log();
    EXPECT_TRUE(fs::exists(temp / "outbox" / kOutboxFailed / "0-notes.dcm"));
    EXPECT_NE(slurp(temp / "outbox" / kOutboxFailed / "0-notes.dcm.reason.txt").find("not a DICOM file"),
              std::string::npos);
    // A write in progress is no object: left alone.
    EXPECT_TRUE(fs::exists(temp / "outbox" / "SC-x.dcm.tmp-abc123"));
    const auto stored = pacs.resultUids();
    EXPECT_EQ(std::set<std::string>(stored.begin(), stored.end()), written);
    EXPECT_EQ(pacs.orthanc->stop(), 0);
}

// A SOP class the PACS does not take (Orthanc 1.10 refuses unknown ones:
// UnknownSopClassAccepted is false) is a final refusal: the object moves to
// failed/ with the reason, and the next one is sent.
TEST(OutboxE2ETest, AnObjectThePacsRefusesForGoodIsSetAsideWithTheReason) {
    if (!orthancInstalled()) GTEST_SKIP() << "no " << kOrthanc;
    TempDir temp;
    Pacs pacs(temp);
    ASSERT_NO_FATAL_FAILURE(pacs.start());
    auto refused = writeSecondaryCapture(temp / "outbox", tiltInfo(), {gradient(32, 32), "3D view", std::nullopt});
    ASSERT_TRUE(refused) << refused.error().message;
    {
        const char* const kPrivateClass = "1.2.826.0.1.3680043.9.7433.27.1";
        DcmFileFormat f;
        ASSERT_TRUE(f.loadFile(refused->file.c_str()).good());
        ASSERT_TRUE(f.getDataset()->putAndInsertString(DCM_SOPClassUID, kPrivateClass).good());
        ASSERT_TRUE(f.getMetaInfo()->putAndInsertString(DCM_MediaStorageSOPClassUID, kPrivateClass).good());
        ASSERT_TRUE(f.saveFile(refused->file.c_str(), EXS_LittleEndianExplicit).good());
    }
    const std::set<std::string> written = fillOutbox(temp / "outbox", 1, 32);
    ChildProcess sender(kSender, senderArgs(temp / "outbox", pacs, {"--once"}), temp / "sender.log");
    EXPECT_EQ(sender.wait(), 0) << sender.log();
    const fs::path failed = temp / "outbox" / kOutboxFailed / refused->file.filename();
    EXPECT_TRUE(fs::exists(failed)) << sender.log();
    const std::string reason = slurp(fs::path(failed.string() + kOutboxReasonSuffix));
    EXPECT_NE(reason.find("accepts no"), std::string::npos) << reason;
    EXPECT_TRUE(sender.logged("moved '" + refused->file.filename().string() + "' to failed/")) << sender.log();
    EXPECT_EQ(filesIn(temp / "outbox" / kOutboxSent), 2) << sender.log();
    const auto stored = pacs.resultUids();
    EXPECT_EQ(std::set<std::string>(stored.begin(), stored.end()), written);
    EXPECT_EQ(pacs.orthanc->stop(), 0);
}

}  // namespace
}  // namespace volfocus::io
