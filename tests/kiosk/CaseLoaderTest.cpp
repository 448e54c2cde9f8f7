#include "kiosk/CaseLoader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace volfocus;
using namespace volfocus::kiosk;

TEST(CaseLoaderTest, ABuiltInPhantomLoadsOnTheWorkerWithItsPresetAndBodyMask) {
    CaseLoader loader;
    loader.start(builtInCases(), "phantom-tiny", "/nonexistent/library", true, 123);
    EXPECT_TRUE(loader.busy());
    EXPECT_EQ(loader.caseId(), "phantom-tiny");
    EXPECT_TRUE(loader.forPlayback());
    EXPECT_EQ(loader.startUs(), 123);
    auto result = loader.take(true);
    ASSERT_TRUE(result.has_value());
    ASSERT_TRUE(result->ok()) << result->error().message;
    EXPECT_EQ((*result)->volume.geometry().dimensions, glm::ivec3(64, 64, 48));
    EXPECT_EQ((*result)->preset, "ct-angio");  // a CT in HU
    ASSERT_TRUE((*result)->bodyMask.has_value());
    EXPECT_FALSE(loader.busy());
    EXPECT_FALSE(loader.take(true).has_value());  // taken once
}

TEST(CaseLoaderTest, AnUnknownCaseFailsNamingItAndTheLibrary) {
    CaseLoader loader;
    loader.start(builtInCases(), "doe_john", "/var/lib/volfocus/cases", false, 0);
    auto result = loader.take(false);  // ready at once
    ASSERT_TRUE(result.has_value());
    ASSERT_FALSE(result->ok());
    EXPECT_NE(result->error().message.find("\"doe_john\""), std::string::npos) << result->error().message;
    EXPECT_NE(result->error().message.find("/var/lib/volfocus/cases"), std::string::npos) << result->error().message;
}

TEST(CaseLoaderTest, ACancelledLoadIsNeverTaken) {
    CaseLoader loader;
    loader.start(builtInCases(), "phantom-tiny", "", false, 0);
    loader.cancel();
    EXPECT_FALSE(loader.busy());
    EXPECT_FALSE(loader.take(true).has_value());
}

TEST(CaseLoaderTest, TheFirstLookFramesTheBodyAndKeepsOnlyBuiltInPresets) {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    auto ct = prepareVolume(phantom->volume, phantom->defaultFocus, "CT");
    ASSERT_TRUE(ct.ok());
    const ui::CaseLook look = caseLook(*ct);
    EXPECT_EQ(look.preset, "ct-angio");
    EXPECT_TRUE(look.bodyMask);
    ASSERT_TRUE(look.bodyBox.has_value());
    EXPECT_EQ(look.bodyBox->first, ct->bodyMask->boundsMin);

    // Not CT: no mask (its threshold is in HU), so nothing to frame.
    auto mr = prepareVolume(phantom->volume, phantom->defaultFocus, "MR", "no-such-preset");
    ASSERT_TRUE(mr.ok());
    EXPECT_FALSE(mr->bodyMask.has_value());
    EXPECT_FALSE(caseLook(*mr).bodyMask);
    LoadedVolume unknown = std::move(*mr);
    unknown.preset = "no-such-preset";
    EXPECT_EQ(caseLook(unknown).preset, "");
}

// On a new machine the README's demo finds no library: the log says so
// calmly and how to fill one, not that a folder is wrong.
TEST(CaseLoaderTest, AMissingLibraryIsACalmSentenceNotACrash) {
    auto cases = libraryCases("/nonexistent/volfocus-library");
    ASSERT_FALSE(cases.ok());
    const std::string& m = cases.error().message;
    EXPECT_NE(m.find("No case library at /nonexistent/volfocus-library yet"), std::string::npos) << m;
    EXPECT_NE(m.find("volfocus-import"), std::string::npos) << m;
    EXPECT_EQ(m.find("not a folder"), std::string::npos) << m;
}

TEST(CaseLoaderTest, ALibraryThatIsAFileSaysSo) {
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "volfocus-library-file";
    { std::ofstream(file) << "not a library"; }
    auto cases = libraryCases(file);
    std::filesystem::remove(file);
    ASSERT_FALSE(cases.ok());
    EXPECT_NE(cases.error().message.find("is not a folder"), std::string::npos) << cases.error().message;
}
