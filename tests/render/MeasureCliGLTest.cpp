// Measuring in true millimetres with volfocus-render (issue 16): a patient
// point is located in each view, and a distance measured between pixels of
// a magnified view is the distance in the patient.
#include "RenderTestSupport.h"

#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "support/Sanitizers.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace volfocus::test {
namespace {

CommandRun run(const std::string& arguments) { return runCommand(std::string(VOLFOCUS_RENDER_CLI) + " " + arguments); }

std::string lpsArgument(glm::dvec3 p) {
    return std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.z);
}

// The phantom's aneurysm, the same in millimetres at every size.
struct Aneurysm {
    glm::dvec3 centreLps;
    double radiusMm;
    std::array<glm::dvec3, 2> neckLps;  // its neck's corners in the axial slice through the centre
};

Aneurysm phantomAneurysm() {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    EXPECT_TRUE(phantom.ok());
    return {phantom->aneurysmCentreLps, phantom->aneurysmRadiusMm, phantom->aneurysmNeckLps};
}

// 512 x 512 pixels over the full phantom's 230 mm: 0.45 mm per pixel, its
// voxel size. The slices are locked to the focus, put on the aneurysm.
std::string axialView(const std::string& mapping, const Aneurysm& a, const std::string& out) {
    return "--phantom full --view axial --size 512x512 --frames 1 --body-mask off --mapping " + mapping + " --focus " +
           lpsArgument(a.centreLps) + " --out '" + out + "'";
}

std::vector<glm::dvec2> locatedPixels(const std::string& output, const std::string& view) {
    std::vector<glm::dvec2> pixels;
    const std::regex line(": " + view + " at pixel \\(([-0-9.e+]+), ([-0-9.e+]+)\\)");
    for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m) {
        pixels.push_back({std::stod((*m)[1]), std::stod((*m)[2])});
    }
    return pixels;
}

// The distances of the lines --measure (or --dome, --neck: `label`) printed.
std::vector<double> measuredMm(const std::string& output, const std::string& label = "measure") {
    std::vector<double> mm;
    const std::regex line("\n" + label + " \\([^)]*\\) mm to \\([^)]*\\) mm: ([0-9.e+-]+) mm");
    for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m) {
        mm.push_back(std::stod((*m)[1]));
    }
    return mm;
}

std::string measureArgument(glm::dvec2 a, glm::dvec2 b, const std::string& option = "--measure") {
    return " " + option + " " + std::to_string(a.x) + "," + std::to_string(a.y) + "," + std::to_string(b.x) + "," +
           std::to_string(b.y);
}

// Under AddressSanitizer the plain view (what the first test compares the
// others with) and the lens, the hardest inverse (its blend): each run of
// volfocus-render builds the full phantom, 8 s there, and the accuracy of
// every mapping is the normal suite's to prove.
const std::vector<std::string> kMappings = test::kUnderAddressSanitizer
                                               ? std::vector<std::string>{"none", "lens"}
                                               : std::vector<std::string>{"none", "bifocal", "fisheye", "lens"};

TEST(MeasureCliGLTest, TwoPointsMoveUnderEveryMappingAndMeasureTheirTrueDistanceInEach) {
    const Aneurysm a = phantomAneurysm();
    const glm::dvec3 p = a.centreLps + glm::dvec3(-2.5, 0.0, 0.0);
    const glm::dvec3 q = a.centreLps + glm::dvec3(1.5, 2.0, 0.0);
    const double truth = glm::length(q - p);
    std::vector<glm::dvec2> plain;
    for (const std::string& mapping : kMappings) {
        SCOPED_TRACE(mapping);
        const std::string out = (outputDirectory() / ("measure-two-points-" + mapping + ".png")).string();
        const CommandRun located =
            run(axialView(mapping, a, out) + " --locate " + lpsArgument(p) + " --locate " + lpsArgument(q));
        ASSERT_EQ(located.exitCode, 0) << located.output;
        const std::vector<glm::dvec2> pixels = locatedPixels(located.output, "axial");
        ASSERT_EQ(pixels.size(), 2u) << located.output;
        if (mapping == "none") {
            plain = pixels;
        } else {
            EXPECT_GT(glm::length(pixels[0] - plain[0]), 2.0) << "the point did not move under " << mapping;
            EXPECT_GT(glm::length(pixels[1] - pixels[0]), 1.5 * glm::length(plain[1] - plain[0]))
                << "the focus is not magnified";
        }
        const CommandRun measured = run(axialView(mapping, a, out) + measureArgument(pixels[0], pixels[1]));
        ASSERT_EQ(measured.exitCode, 0) << measured.output;
        const std::vector<double> mm = measuredMm(measured.output);
        ASSERT_EQ(mm.size(), 1u) << measured.output;
        // Half the full phantom's in-plane voxel, 0.449 mm.
        EXPECT_NEAR(mm[0], truth, 0.22) << measured.output;
        if (mapping != "none") {
            EXPECT_NE(measured.output.find("(true mm, through the"), std::string::npos);
        }
    }
}

// The grey at a point of the picture (pixel (i, j) spans [i, i + 1) x
// [j, j + 1)), interpolated between pixel centres; at a centre, its pixel's.
double greyAt(const Image& image, glm::dvec2 p) {
    const glm::dvec2 q = p - 0.5;
    const glm::ivec2 i(glm::floor(q));
    const glm::dvec2 f = q - glm::dvec2(i);
    auto grey = [&](int x, int y) { return static_cast<double>(image.row(y)[x * image.channels]); };
    return (1 - f.y) * ((1 - f.x) * grey(i.x, i.y) + f.x * grey(i.x + 1, i.y)) +
           f.y * ((1 - f.x) * grey(i.x, i.y + 1) + f.x * grey(i.x + 1, i.y + 1));
}

// Where the grey along a line from `from` in steps of `step` first falls
// below `level`, between the two samples around it.
glm::dvec2 edgeCrossing(const Image& image, glm::dvec2 from, glm::dvec2 step, double level) {
    glm::dvec2 inside = from;
    for (int n = 1; n < 400; ++n) {
        const glm::dvec2 next = from + static_cast<double>(n) * step;
        if (greyAt(image, next) < level) {
            const double t = (greyAt(image, inside) - level) / (greyAt(image, inside) - greyAt(image, next));
            return inside + t * step;
        }
        inside = next;
    }
    ADD_FAILURE() << "no edge found";
    return from;
}

// Along the grid, from a pixel's centre.
glm::dvec2 edgeCrossing(const Image& image, glm::ivec2 centre, glm::ivec2 direction, double level) {
    return edgeCrossing(image, glm::dvec2(centre) + 0.5, glm::dvec2(direction), level);
}

// Half-way between the contrast at the dome's centre pixel and the brain 60
// pixels to its left, where the view shows the dome's edge; none when the
// centre is not bright.
std::optional<double> domeEdgeLevel(const Image& image, glm::ivec2 centre) {
    const double dome = image.row(centre.y)[centre.x * image.channels];
    const double brain = image.row(centre.y)[(centre.x - 60) * image.channels];
    if (dome - brain <= 50.0) return std::nullopt;
    return 0.5 * (dome + brain);
}

// What a surgeon does: put the two points at the edges of the dome as the
// view shows it (half-way between the contrast and the brain around it), in
// every mapping. The parent vessel joins the dome from the lower left of the
// axial view, so the dome is measured down the picture and along the
// diagonal square to the neck, where neither end touches the vessel.
TEST(MeasureCliGLTest, ThePhantomsFiveMillimetreAneurysmMeasuresWithinHalfAMillimetreInEveryMapping) {
    const Aneurysm a = phantomAneurysm();
    for (const std::string& mapping : kMappings) {
        SCOPED_TRACE(mapping);
        const std::string out = (outputDirectory() / ("measure-aneurysm-" + mapping + ".png")).string();
        const CommandRun located = run(axialView(mapping, a, out) + " --locate " + lpsArgument(a.centreLps));
        ASSERT_EQ(located.exitCode, 0) << located.output;
        const std::vector<glm::dvec2> centre = locatedPixels(located.output, "axial");
        ASSERT_EQ(centre.size(), 1u) << located.output;
        auto image = io::readPng(out);
        ASSERT_TRUE(image.ok()) << image.error().message;
        const glm::ivec2 c(glm::floor(centre[0]));
        const auto level = domeEdgeLevel(*image, c);
        ASSERT_TRUE(level.has_value()) << "the dome is not bright at the located centre";
        std::string measures;
        for (glm::ivec2 d : {glm::ivec2(0, 1), glm::ivec2(1, 1)}) {
            measures += measureArgument(edgeCrossing(*image, c, -d, *level), edgeCrossing(*image, c, d, *level));
        }
        const CommandRun measured = run(axialView(mapping, a, out) + measures);
        ASSERT_EQ(measured.exitCode, 0) << measured.output;
        const std::vector<double> mm = measuredMm(measured.output);
        ASSERT_EQ(mm.size(), 2u) << measured.output;
        for (double d : mm) EXPECT_NEAR(d, 2.0 * a.radiusMm, 0.5) << measured.output;
    }
}

// The figures of the line --dome with --neck prints:
// "dome/neck 1.41 (1.14-1.76), wide neck: ...".
struct PrintedRatio {
    double ratio = 0.0;
    double lowest = 0.0;
    double highest = 0.0;
    std::string neckClass;
};

std::optional<PrintedRatio> printedRatio(const std::string& output) {
    const std::regex line("\ndome/neck ([0-9.]+) \\(([0-9.]+)-([0-9.]+)\\), ([a-z]+ neck):");
    std::smatch m;
    if (!std::regex_search(output, m, line)) return std::nullopt;
    return PrintedRatio{std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), m[4]};
}

// The clip choice's measurement: the dome across its widest chord parallel
// to the neck, between its edges as the view shows them, and the neck between
// the corners where the dome meets its parent artery. The phantom's dome is
// 5 mm across and its neck 3.55 mm: a ratio of 1.41, a wide neck, whatever
// the mapping magnifies.
TEST(MeasureCliGLTest, ThePhantomsAneurysmHasAWideNeckByItsDomeAndNeckInEveryMapping) {
    const Aneurysm a = phantomAneurysm();
    const double trueDome = 2.0 * a.radiusMm;
    const double trueNeck = glm::length(a.neckLps[1] - a.neckLps[0]);
    for (const std::string& mapping : kMappings) {
        SCOPED_TRACE(mapping);
        const std::string out = (outputDirectory() / ("dome-neck-" + mapping + ".png")).string();
        const CommandRun located =
            run(axialView(mapping, a, out) + " --locate " + lpsArgument(a.centreLps) + " --locate " +
                lpsArgument(a.neckLps[0]) + " --locate " + lpsArgument(a.neckLps[1]));
        ASSERT_EQ(located.exitCode, 0) << located.output;
        const std::vector<glm::dvec2> pixels = locatedPixels(located.output, "axial");
        ASSERT_EQ(pixels.size(), 3u) << located.output;
        auto image = io::readPng(out);
        ASSERT_TRUE(image.ok()) << image.error().message;
        const auto level = domeEdgeLevel(*image, glm::ivec2(glm::floor(pixels[0])));
        ASSERT_TRUE(level.has_value()) << "the dome is not bright at the located centre";
        // Half a pixel a step, along the neck's direction on the picture.
        const glm::dvec2 step = 0.5 * glm::normalize(pixels[2] - pixels[1]);
        const std::string dome = measureArgument(edgeCrossing(*image, pixels[0], -step, *level),
                                                 edgeCrossing(*image, pixels[0], step, *level), "--dome");
        const CommandRun measured =
            run(axialView(mapping, a, out) + dome + measureArgument(pixels[1], pixels[2], "--neck"));
        ASSERT_EQ(measured.exitCode, 0) << measured.output;
        const std::vector<double> domeMm = measuredMm(measured.output, "dome");
        const std::vector<double> neckMm = measuredMm(measured.output, "neck");
        const std::optional<PrintedRatio> ratio = printedRatio(measured.output);
        ASSERT_EQ(domeMm.size(), 1u) << measured.output;
        ASSERT_EQ(neckMm.size(), 1u) << measured.output;
        ASSERT_TRUE(ratio.has_value()) << measured.output;
        // Half the full phantom's in-plane voxel: the corners are shown by
        // the voxels around them.
        EXPECT_NEAR(neckMm[0], trueNeck, 0.225) << measured.output;
        EXPECT_NEAR(domeMm[0], trueDome, 0.5) << measured.output;
        EXPECT_LE(ratio->lowest, trueDome / trueNeck) << measured.output;
        EXPECT_GE(ratio->highest, trueDome / trueNeck) << measured.output;
        EXPECT_EQ(ratio->neckClass, "wide neck") << measured.output;
        std::cout << mapping << ": dome " << domeMm[0] << " mm, neck " << neckMm[0] << " mm (true " << trueDome << ", "
                  << trueNeck << "), ratio " << ratio->ratio << " (" << ratio->lowest << "-" << ratio->highest << "), "
                  << ratio->neckClass << "\n";
        RecordProperty("dome_neck_" + mapping, format("{} / {} = {}", domeMm[0], neckMm[0], ratio->ratio));
    }
}

struct RefusalCase {
    std::string name;
    std::string arguments;
    int exitCode;
    std::string says;
};

TEST(MeasureCliGLTest, APointNoViewShowsIsRefusedWithTheReason) {
    const std::vector<RefusalCase> cases{
        {"a focus outside the volume", "--view axial --focus 0,0,500", 1, "outside the volume"},
        {"a measurement over the 3D view's background", "--view quad --measure 40,30,50,40", 1,
         "--measure: the pixel (40, 30) of the picture, (8, 6) of the 3D view, picks nothing. The ray through (8, 6) "
         "gathers an opacity of 0"},
        {"a measurement off the picture", "--view axial --measure 10,10,500,10", 1, "is off the picture"},
        {"a located point off the slice", "--view axial --locate 0,0,30", 0, "axial does not show it"},
        {"a located point outside the volume", "--view 3d --locate 0,0,500", 0,
         "3d does not show it: the point is outside the volume"},
        {"three numbers for four", "--view axial --measure 1,2,3", 64, "--measure needs 4 numbers"},
        {"a neck with one point twice", "--view axial --dome 20,20,40,30 --neck 30,25,30,25", 1,
         "The neck's two points are 0.00 mm apart, within the"},
        {"a second neck", "--view axial --neck 20,20,40,30 --neck 20,20,40,31", 64, "--neck is given twice"},
        {"a second dome", "--view axial --dome 20,20,40,30 --dome 20,20,40,31", 64, "--dome is given twice"},
        {"a dome over the 3D view's background", "--view quad --dome 40,30,50,40", 1,
         "--dome: the pixel (40, 30) of the picture, (8, 6) of the 3D view, picks nothing."},
        {"a pick on a slice", "--view quad --pick 5,5", 1, "--pick: the pixel (5, 5) is on the axial view"},
        {"a pick off the picture", "--view 3d --pick 64,10", 1, "--pick: the pixel (64, 10) is off the picture"},
        {"a pick of background", "--view 3d --pick 1,1", 0, "pick (1, 1): nothing: The ray through (1, 1)"},
        {"a height with no neck", "--view axial --height 20,20", 1, "--height needs --neck"},
        {"a second height", "--view axial --height 20,20 --height 21,20", 64, "--height is given twice"},
        {"a neck off the picture", "--view axial --neck 10,10,10,60", 1,
         "--neck: the pixel (10, 60) is off the picture"},
        {"a neck alone", "--view axial --neck 20,20,40,30", 0, "\nneck ("},
    };
    const std::filesystem::path out = outputDirectory() / "measure-refused.png";
    for (const RefusalCase& c : cases) {
        SCOPED_TRACE(c.name);
        std::filesystem::remove(out);
        const CommandRun r = run("--phantom tiny --size 64x48 --frames 1 --out '" + out.string() + "' " + c.arguments);
        EXPECT_EQ(r.exitCode, c.exitCode) << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
        // A refusal is made before anything is written.
        EXPECT_EQ(std::filesystem::exists(out), c.exitCode == 0) << r.output;
    }
}

}  // namespace
}  // namespace volfocus::test
