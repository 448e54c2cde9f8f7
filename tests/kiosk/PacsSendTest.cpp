// Send to PACS's pure part (kiosk/PacsSend.h): the scene's measurements as
// the report names and reads them, and what the kiosk says of the objects it
// queued from the outbox's folders (io/Outbox.h), as volfocus-outbox leaves
// them. Writing and reading back the DICOM objects is KioskE2ETest's.
#include "kiosk/PacsSend.h"

#include "UiTestSupport.h"
#include "io/Outbox.h"
#include "io/TempDir.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;
namespace fs = std::filesystem;

TEST(PacsSendTest, ABuiltInPhantomOrAVolSendsNothingAndTheSentenceSaysWhy) {
    auto phantom = kiosk::checkSendable(nullptr);
    ASSERT_FALSE(phantom);
    EXPECT_NE(phantom.error().message.find("no DICOM study"), std::string::npos) << phantom.error().message;
    EXPECT_NE(phantom.error().message.find("nothing is written"), std::string::npos) << phantom.error().message;
    io::CaseInfo vol;
    vol.sourceKind = "vol";
    vol.source = "head.vol";
    auto refused = kiosk::checkSendable(&vol);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("nothing is written"), std::string::npos) << refused.error().message;
    volfocus::testing::TempDir temp;
    auto sent = kiosk::sendView(temp / "outbox", nullptr, Image::blank(8, 8, 4), loadedScene());
    ASSERT_FALSE(sent);
    EXPECT_FALSE(fs::exists(temp / "outbox"));
}

TEST(PacsSendTest, TheReportNamesEachMeasurementAndReadsTheRatiosOfTheLastPair) {
    Scene scene = loadedScene();
    const glm::dvec3 o{0.0};
    scene.measurements = {
        {o, {30, 0, 0}, MeasurementKind::Distance}, {o, {10, 0, 0}, MeasurementKind::DomeWidth},
        {o, {5, 0, 0}, MeasurementKind::NeckWidth}, {{2.5, 0, 0}, {2.5, 8, 0}, MeasurementKind::DomeHeight},
        {o, {0, 12, 0}, MeasurementKind::Distance},
    };
    const io::MeasurementReport r = kiosk::sceneReport(scene);
    ASSERT_EQ(r.lengths.size(), 5u);
    const char* labels[] = {"distance 1", "dome", "neck", "height", "distance 2"};
    const double mm[] = {30, 10, 5, 8, 12};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(r.lengths[i].label, labels[i]);
        EXPECT_NEAR(r.lengths[i].width.mm, mm[i], 1e-9) << labels[i];
        EXPECT_GT(r.lengths[i].width.toleranceMm, 0.0) << labels[i];
    }
    ASSERT_TRUE(r.domeNeck.has_value());
    EXPECT_NEAR(r.domeNeck->ratio, 2.0, 1e-9);
    ASSERT_TRUE(r.aspect.has_value());
    EXPECT_NEAR(r.aspect->ratio, 8.0 / 5.0, 1e-9);
    EXPECT_LT(r.aspect->lowestRatio, r.aspect->ratio);
    EXPECT_GT(r.aspect->highestRatio, r.aspect->ratio);
    EXPECT_FALSE(r.distortion.has_value());
    scene.effects.mapping.kind = MappingKind::Fisheye;
    EXPECT_EQ(kiosk::sceneReport(scene).distortion, std::optional<std::string>("fisheye"));
    scene.measurements.push_back({o, {11, 0, 0}, MeasurementKind::DomeWidth});
    EXPECT_EQ(kiosk::sceneReport(scene).lengths[1].label, "dome 1") << "numbered where there are several";
}

// The state is where the sender left each file.
TEST(PacsSendTest, TheStateIsWhereTheSenderLeftEachObject) {
    volfocus::testing::TempDir temp;
    const fs::path outbox = temp / "outbox";
    ASSERT_TRUE(io::prepareOutbox(outbox));
    const kiosk::QueuedSend queued{outbox, {"SC-1.dcm"}, {"SR-2.dcm"}};
    std::ofstream(outbox / "SC-1.dcm") << "x";
    std::ofstream(outbox / "SR-2.dcm") << "x";
    EXPECT_EQ(kiosk::sendState(queued), "view waiting for the sender, measurements waiting for the sender");
    fs::rename(outbox / "SC-1.dcm", outbox / io::kOutboxSent / "SC-1.dcm");
    EXPECT_EQ(kiosk::sendState(queued), "view sent, measurements waiting for the sender");
    fs::rename(outbox / "SR-2.dcm", outbox / io::kOutboxFailed / "SR-2.dcm");
    ASSERT_STREQ(io::kOutboxReasonSuffix, ".reason.txt");
    std::ofstream(outbox / io::kOutboxFailed / "SR-2.dcm.reason.txt")
        << "The PACS refused it: 0xa900 (dataset does not match SOP class).\n";
    EXPECT_EQ(kiosk::sendState(queued),
              "view sent, measurements refused: The PACS refused it: 0xa900 (dataset does not match SOP class).");
    EXPECT_EQ(kiosk::queuedNotice(queued), "Queued for the PACS: the view and its measurements.");
}
