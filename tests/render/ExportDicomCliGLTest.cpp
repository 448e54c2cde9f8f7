// volfocus-render --export-dicom (issue 27): the rendered picture as a
// secondary capture and its measurements as a TID 1500 report, in an
// outbox, from a case imported from a real scanner's series (phantom-tilt);
// dsrdump reads back the lengths the run printed.
#include "RenderTestSupport.h"

#include "core/Format.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace volfocus::test {
namespace {

namespace fs = std::filesystem;

CommandRun render(const std::string& arguments) {
    return runCommand(std::string(VOLFOCUS_RENDER_CLI) + " " + arguments);
}

std::vector<double> numbersAfter(const std::string& text, const std::string& pattern) {
    std::vector<double> values;
    const std::regex r(pattern);
    for (std::sregex_iterator m(text.begin(), text.end(), r), end; m != end; ++m) values.push_back(std::stod((*m)[1]));
    return values;
}

class ExportDicomCliGLTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / format("volfocus-export-dicom-{}", ::getpid());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const CommandRun imported =
            runCommand(std::string(VOLFOCUS_IMPORT_EXE) + " '" +
                       (fs::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt").string() + "' '" +
                       (dir_ / "tilt").string() + "'");
        ASSERT_EQ(imported.exitCode, 0) << imported.output;
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};
fs::path ExportDicomCliGLTest::dir_;

TEST_F(ExportDicomCliGLTest, WritesTheCaptureAndTheReportOfWhatItPrinted) {
    const fs::path outbox = dir_ / "outbox";
    const CommandRun run =
        render("--case '" + (dir_ / "tilt").string() +
               "' --view axial --size 256x256 --frames 1 --mapping fisheye --out '" + (dir_ / "axial.png").string() +
               "' --measure 70,50,110,90 --dome 75,55,100,60 --neck 75,70,85,73 --height 82,50 --export-dicom '" +
               outbox.string() + "'");
    ASSERT_EQ(run.exitCode, 0) << run.output;
    std::smatch sc, sr;
    ASSERT_TRUE(std::regex_search(run.output, sc, std::regex("wrote (\\S+/SC-[0-9.]+\\.dcm)\n"))) << run.output;
    ASSERT_TRUE(std::regex_search(run.output, sr, std::regex("wrote (\\S+/SR-[0-9.]+\\.dcm)\n"))) << run.output;
    EXPECT_EQ(fs::path(sc[1].str()).parent_path(), outbox);
    EXPECT_TRUE(fs::is_directory(outbox / "sent"));

    const std::vector<double> printed =
        numbersAfter(run.output, "\n(?:measure|dome|neck|height) \\([^)]*\\) mm(?: \\(the neck's centre\\))? to "
                                 "\\([^)]*\\) mm: ([0-9.e+-]+) mm");
    ASSERT_EQ(printed.size(), 4u) << run.output;
    const CommandRun dump = runCommand("dsrdump +Pl +Pc '" + sr[1].str() + "'");
    ASSERT_EQ(dump.exitCode, 0) << dump.output;
    const std::vector<double> reported =
        numbersAfter(dump.output, "NUM:\\(410668003,SCT,\"Length\"\\)=\"([0-9.]+)\" \\(mm,UCUM");
    ASSERT_EQ(reported.size(), printed.size()) << dump.output;
    for (std::size_t i = 0; i < printed.size(); ++i) EXPECT_NEAR(reported[i], printed[i], 0.01) << i;
    EXPECT_EQ(numbersAfter(dump.output, "SCOORD3D:=\\(POLYLINE,[0-9.]*,([-0-9.e+]+)/").size(), 4u) << dump.output;
    EXPECT_NE(dump.output.find("\"Tracking Identifier\")=\"height\""), std::string::npos) << dump.output;
    EXPECT_NE(dump.output.find("Dome to neck ratio"), std::string::npos) << dump.output;
    // The aspect ratio it printed (to 0.01) is the report's.
    const std::vector<double> aspect = numbersAfter(run.output, "\naspect ratio ([0-9.]+) \\(");
    const std::vector<double> reportedAspect =
        numbersAfter(dump.output, "\"Aneurysm aspect ratio, height to neck\"\\)=\"([0-9.]+)\"");
    ASSERT_EQ(aspect.size(), 1u) << run.output;
    ASSERT_EQ(reportedAspect.size(), 1u) << dump.output;
    EXPECT_NEAR(reportedAspect[0], aspect[0], 0.005);
    EXPECT_NE(dump.output.find("through the fisheye mapping"), std::string::npos) << dump.output;
    const CommandRun comments = runCommand("dcmdump +P ImageComments +P BurnedInAnnotation '" + sc[1].str() + "'");
    EXPECT_NE(comments.output.find("DISTORTED - NOT TO SCALE"), std::string::npos) << comments.output;
    EXPECT_NE(comments.output.find("[YES]"), std::string::npos) << comments.output;
}

TEST_F(ExportDicomCliGLTest, APhantomHasNoStudyAndNothingIsWritten) {
    const fs::path outbox = dir_ / "phantom-outbox";
    const CommandRun run = render("--phantom tiny --view axial --size 64x64 --frames 1 --out '" +
                                  (dir_ / "phantom.png").string() + "' --export-dicom '" + outbox.string() + "'");
    EXPECT_NE(run.exitCode, 0) << run.output;
    EXPECT_NE(run.output.find("a phantom comes from no DICOM study"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("nothing is written"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(outbox));
    EXPECT_FALSE(fs::exists(dir_ / "phantom.png"));
}

}  // namespace
}  // namespace volfocus::test
