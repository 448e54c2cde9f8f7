// Measuring in true millimetres with volfocus-render (issue 16): a patient
// point is located in each view, and a distance measured between pixels of
// a magnified view is the distance in the patient.
#include "RenderTestSupport.h"

#include "core/CtaPhantom.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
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
};

Aneurysm phantomAneurysm() {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    EXPECT_TRUE(phantom.ok());
    return {phantom->aneurysmCentreLps, phantom->aneurysmRadiusMm};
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

std::vector<double> measuredMm(const std::string& output) {
    std::vector<double> mm;
    const std::regex line("\nmeasure \\([^)]*\\) mm to \\([^)]*\\) mm: ([0-9.e+-]+) mm");
    for (std::sregex_iterator m(output.begin(), output.end(), line), end; m != end; ++m) {
        mm.push_back(std::stod((*m)[1]));
    }
    return mm;
}

std::string measureArgument(glm::dvec2 a, glm::dvec2 b) {
    return " --measure " + std::to_string(a.x) + "," + std::to_string(a.y) + "," + std::to_string(b.x) + "," +
           std::to_string(b.y);
}

const std::vector<std::string> kMappings{"none", "bifocal", "fisheye", "lens"};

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

// Where the grey along a line of pixels from `centre` in `direction` first
// falls below `level`, between pixel centres.
glm::dvec2 edgeCrossing(const Image& image, glm::ivec2 centre, glm::ivec2 direction, double level) {
    auto grey = [&](glm::ivec2 p) { return static_cast<double>(image.row(p.y)[p.x * image.channels]); };
    glm::ivec2 inside = centre;
    for (int step = 1; step < 200; ++step) {
        const glm::ivec2 next = centre + step * direction;
        if (grey(next) < level) {
            const double t = (grey(inside) - level) / (grey(inside) - grey(next));
            return glm::dvec2(inside) + 0.5 + t * glm::dvec2(direction);
        }
        inside = next;
    }
    ADD_FAILURE() << "no edge found";
    return glm::dvec2(centre);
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
        auto image = readPng(out);
        ASSERT_TRUE(image.ok()) << image.error().message;
        const glm::ivec2 c(glm::floor(centre[0]));
        const double dome = image->row(c.y)[c.x * image->channels];
        const double brain = image->row(c.y)[(c.x - 60) * image->channels];
        ASSERT_GT(dome - brain, 50.0) << "the dome is not bright at the located centre";
        const double level = 0.5 * (dome + brain);
        std::string measures;
        for (glm::ivec2 d : {glm::ivec2(0, 1), glm::ivec2(1, 1)}) {
            measures += measureArgument(edgeCrossing(*image, c, -d, level), edgeCrossing(*image, c, d, level));
        }
        const CommandRun measured = run(axialView(mapping, a, out) + measures);
        ASSERT_EQ(measured.exitCode, 0) << measured.output;
        const std::vector<double> mm = measuredMm(measured.output);
        ASSERT_EQ(mm.size(), 2u) << measured.output;
        for (double d : mm) EXPECT_NEAR(d, 2.0 * a.radiusMm, 0.5) << measured.output;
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
        {"a measurement on the 3D view", "--view quad --measure 40,30,50,40", 1, "is on the 3D view"},
        {"a measurement off the picture", "--view axial --measure 10,10,500,10", 1, "is off the picture"},
        {"a located point off the slice", "--view axial --locate 0,0,30", 0, "axial does not show it"},
        {"a located point outside the volume", "--view 3d --locate 0,0,500", 0,
         "3d does not show it: the point is outside the volume"},
        {"three numbers for four", "--view axial --measure 1,2,3", 64, "--measure needs 4 numbers"},
    };
    for (const RefusalCase& c : cases) {
        SCOPED_TRACE(c.name);
        const CommandRun r = run("--phantom tiny --size 64x48 --frames 1 --out '" +
                                 (outputDirectory() / "measure-refused.png").string() + "' " + c.arguments);
        EXPECT_EQ(r.exitCode, c.exitCode) << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    }
}

}  // namespace
}  // namespace volfocus::test
