// Picking on the 3D view with volfocus-render (issue 25): the pixel where
// --locate puts the phantom's aneurysm picks a point on its dome under every
// mapping; --measure takes 3D pixels as --pick picks them; --height with
// --neck gives the dome's height and the aspect ratio.
#include "RenderTestSupport.h"

#include "core/CtaPhantom.h"
#include "core/DomeNeckRatio.h"
#include "support/Sanitizers.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <array>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace volfocus::test {
namespace {

CommandRun run(const std::string& arguments) { return runCommand(std::string(VOLFOCUS_RENDER_CLI) + " " + arguments); }

std::string pairArgument(double a, double b) { return std::to_string(a) + "," + std::to_string(b); }
std::string lpsArgument(glm::dvec3 p) {
    return std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.z);
}

const CtaPhantom& phantom() {
    static const CtaPhantom p = std::move(*makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny)));
    return p;  // the anatomy is in millimetres: the full phantom's aneurysm is the tiny one's
}

constexpr const char* kNumber = "([-0-9.e+]+)";

std::vector<glm::dvec2> locatedPixels(const std::string& output, const std::string& view) {
    std::vector<glm::dvec2> pixels;
    const std::regex line(": " + view + " at pixel \\(" + kNumber + ", " + kNumber + "\\)");
    for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m) {
        pixels.push_back({std::stod((*m)[1]), std::stod((*m)[2])});
    }
    return pixels;
}

// The points --pick printed, in order; none for a pixel that picked nothing.
std::vector<std::optional<glm::dvec3>> pickedPoints(const std::string& output) {
    std::vector<std::optional<glm::dvec3>> points;
    const std::regex line(std::string("\npick \\([^)]*\\): (nothing|\\(") + kNumber + ", " + kNumber + ", " + kNumber +
                          "\\) mm, accumulated opacity 0.5)");
    for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m) {
        if ((*m)[1] == "nothing") points.push_back(std::nullopt);
        else points.push_back(glm::dvec3(std::stod((*m)[2]), std::stod((*m)[3]), std::stod((*m)[4])));
    }
    return points;
}

// "--mapping M" with viewpoint attenuation, which lets the view see the dome
// through the skull, on the full phantom (0.45 x 0.45 x 0.70 mm voxels).
std::string view3d(const std::string& mapping, const std::string& out) {
    return "--phantom full --view 3d --size 240x180 --frames 1 --attenuation viewpoint --magnification 2.5 "
           "--mapping " +
           mapping + " --out '" + out + "'";
}

constexpr double kFullVoxelMm = 0.7;  // the full phantom's largest spacing

const std::vector<std::string> kMappings = test::kUnderAddressSanitizer
                                               ? std::vector<std::string>{"none", "lens"}
                                               : std::vector<std::string>{"none", "bifocal", "fisheye", "lens"};

TEST(PickCliGLTest, ThePixelLocatingTheAneurysmPicksItsDomeUnderEveryMapping) {
    const CtaPhantom& p = phantom();
    for (const std::string& mapping : kMappings) {
        SCOPED_TRACE(mapping);
        const std::string out = (outputDirectory() / ("pick-aneurysm-" + mapping + ".png")).string();
        const CommandRun located = run(view3d(mapping, out) + " --locate " + lpsArgument(p.aneurysmCentreLps));
        ASSERT_EQ(located.exitCode, 0) << located.output;
        const std::vector<glm::dvec2> pixel = locatedPixels(located.output, "3d");
        ASSERT_EQ(pixel.size(), 1u) << located.output;
        const CommandRun picked =
            run(view3d(mapping, out) + " --pick " + pairArgument(pixel[0].x, pixel[0].y) + " --pick 2,2");
        ASSERT_EQ(picked.exitCode, 0) << picked.output;
        const auto points = pickedPoints(picked.output);
        ASSERT_EQ(points.size(), 2u) << picked.output;
        ASSERT_TRUE(points[0].has_value()) << picked.output;
        EXPECT_NEAR(glm::distance(*points[0], p.aneurysmCentreLps), p.aneurysmRadiusMm, kFullVoxelMm) << picked.output;
        EXPECT_FALSE(points[1].has_value()) << "the corner is background: " << picked.output;
    }
}

TEST(PickCliGLTest, WithoutAttenuationTheSamePixelPicksTheHeadInFrontAsThePictureShowsIt) {
    const CtaPhantom& p = phantom();
    const std::string out = (outputDirectory() / "pick-no-attenuation.png").string();
    const std::string view = "--phantom full --view 3d --size 240x180 --frames 1 --out '" + out + "'";
    const CommandRun located = run(view + " --locate " + lpsArgument(p.aneurysmCentreLps));
    ASSERT_EQ(located.exitCode, 0) << located.output;
    const std::vector<glm::dvec2> pixel = locatedPixels(located.output, "3d");
    ASSERT_EQ(pixel.size(), 1u) << located.output;
    const CommandRun picked = run(view + " --pick " + pairArgument(pixel[0].x, pixel[0].y));
    ASSERT_EQ(picked.exitCode, 0) << picked.output;
    const auto points = pickedPoints(picked.output);
    ASSERT_EQ(points.size(), 1u) << picked.output;
    ASSERT_TRUE(points[0].has_value()) << picked.output;
    // The camera looks from the front (+y, posterior): the head's front is
    // tens of millimetres before the dome.
    EXPECT_LT(points[0]->y, p.aneurysmCentreLps.y - 30.0) << picked.output;
}

TEST(PickCliGLTest, AMeasurementBetweenTwoPicksIsTheirTrueDistanceUnderTheLens) {
    const CtaPhantom& p = phantom();
    const std::string out = (outputDirectory() / "pick-measure-lens.png").string();
    const CommandRun located = run(view3d("lens", out) + " --locate " + lpsArgument(p.aneurysmCentreLps));
    ASSERT_EQ(located.exitCode, 0) << located.output;
    const std::vector<glm::dvec2> pixel = locatedPixels(located.output, "3d");
    ASSERT_EQ(pixel.size(), 1u) << located.output;
    // From the dome to the top of the head.
    const glm::dvec2 top(120.5, 40.5);
    const CommandRun measured = run(view3d("lens", out) + " --pick " + pairArgument(pixel[0].x, pixel[0].y) +
                                    " --pick " + pairArgument(top.x, top.y) + " --measure " +
                                    pairArgument(pixel[0].x, pixel[0].y) + "," + pairArgument(top.x, top.y));
    ASSERT_EQ(measured.exitCode, 0) << measured.output;
    const auto points = pickedPoints(measured.output);
    ASSERT_EQ(points.size(), 2u) << measured.output;
    ASSERT_TRUE(points[0] && points[1]) << measured.output;
    const std::regex line(std::string("\nmeasure \\([^)]*\\) mm to \\([^)]*\\) mm: ") + kNumber +
                          " mm \\(true mm, through the lens mapping\\)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(measured.output, m, line)) << measured.output;
    EXPECT_NEAR(std::stod(m[1]), glm::distance(*points[0], *points[1]), 1e-3) << measured.output;
    EXPECT_GT(std::stod(m[1]), 40.0) << "the dome is deep in the head";
}

TEST(PickCliGLTest, TheHeightFromTheNecksCentreGivesTheAspectRatio) {
    // The neck's corners on the axial slice through the dome, the far wall
    // picked on the 3D view where it shows the dome's centre.
    const CtaPhantom& p = phantom();
    const std::string out = (outputDirectory() / "pick-height.png").string();
    const std::string view = "--phantom full --view quad --size 640x480 --frames 1 --attenuation viewpoint --focus " +
                             lpsArgument(p.aneurysmCentreLps) + " --out '" + out + "'";
    const CommandRun located = run(view + " --locate " + lpsArgument(p.aneurysmNeckLps[0]) + " --locate " +
                                   lpsArgument(p.aneurysmNeckLps[1]) + " --locate " + lpsArgument(p.aneurysmCentreLps));
    ASSERT_EQ(located.exitCode, 0) << located.output;
    const std::vector<glm::dvec2> axial = locatedPixels(located.output, "axial");
    const std::vector<glm::dvec2> volume = locatedPixels(located.output, "3d");
    ASSERT_EQ(axial.size(), 3u) << located.output;
    ASSERT_EQ(volume.size(), 3u) << located.output;
    const CommandRun measured = run(
        view + " --neck " + pairArgument(axial[0].x, axial[0].y) + "," + pairArgument(axial[1].x, axial[1].y) +
        " --height " + pairArgument(volume[2].x, volume[2].y) + " --pick " + pairArgument(volume[2].x, volume[2].y));
    ASSERT_EQ(measured.exitCode, 0) << measured.output;
    const auto points = pickedPoints(measured.output);
    ASSERT_EQ(points.size(), 1u) << measured.output;
    ASSERT_TRUE(points[0].has_value()) << measured.output;
    const std::regex neckLine(std::string("\nneck \\(") + kNumber + ", " + kNumber + ", " + kNumber + "\\) mm to \\(" +
                              kNumber + ", " + kNumber + ", " + kNumber + "\\) mm: " + kNumber + " mm");
    const std::regex heightLine(std::string("\nheight \\([^)]*\\) mm \\(the neck's centre\\) to \\([^)]*\\) mm: ") +
                                kNumber + " mm\naspect ratio " + kNumber + " \\(" + kNumber + "-" + kNumber + "\\)");
    std::smatch neck, height;
    ASSERT_TRUE(std::regex_search(measured.output, neck, neckLine)) << measured.output;
    ASSERT_TRUE(std::regex_search(measured.output, height, heightLine)) << measured.output;
    const glm::dvec3 from(std::stod(neck[1]), std::stod(neck[2]), std::stod(neck[3]));
    const glm::dvec3 to(std::stod(neck[4]), std::stod(neck[5]), std::stod(neck[6]));
    const double heightMm = std::stod(height[1]);
    EXPECT_NEAR(heightMm, glm::distance(0.5 * (from + to), *points[0]), 1e-3) << measured.output;
    EXPECT_NEAR(std::stod(height[2]), heightMm / std::stod(neck[7]), 0.006) << measured.output;
    EXPECT_LT(std::stod(height[3]), std::stod(height[2]));
    EXPECT_GT(std::stod(height[4]), std::stod(height[2]));
    EXPECT_NE(measured.output.find(std::string("for information, ")), std::string::npos);
    EXPECT_NE(measured.output.find(kAspectRatioSource), std::string::npos) << measured.output;
}

}  // namespace
}  // namespace volfocus::test
