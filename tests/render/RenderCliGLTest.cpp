// The volfocus-render command line, run as a user runs it.
#include "RenderTestSupport.h"

#include "io/SnapshotFile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace volfocus::test {
namespace {

CommandRun run(const std::string& arguments) { return runCommand(std::string(VOLFOCUS_RENDER_CLI) + " " + arguments); }

TEST(RenderCliGLTest, RendersTheQuadViewAndReportsRendererTimeAndError) {
    const auto out = outputDirectory() / "cli-quad.png";
    std::filesystem::remove(out);
    const CommandRun r =
        run("--phantom tiny --view quad --size 96x64 --frames 1 --mapping bifocal --attenuation viewpoint "
            "--overlays --reference --out '" +
            out.string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("GL renderer: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("3d: 48x32, median "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("axial edges: left R, right L, top A, bottom P"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("error against the CPU reference: RMSE "), std::string::npos) << r.output;
    auto image = io::readPng(out);
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_EQ(image->width, 96);
    EXPECT_EQ(image->height, 64);
}

TEST(RenderCliGLTest, AppliesASnapshot) {
    io::Snapshot sna;
    sna.layout = io::ViewLayout::Axial;
    sna.rendering = io::RenderMode::Mip;
    const auto snaPath = outputDirectory() / "cli.sna";
    ASSERT_TRUE(io::writeSnapshotFile(snaPath, sna).ok());
    const auto out = outputDirectory() / "cli-snapshot.png";
    const CommandRun r = run("--phantom tiny --snapshot '" + snaPath.string() + "' --size 40x40 --frames 1 --out '" +
                             out.string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // The snapshot's layout chose the axial view.
    EXPECT_NE(r.output.find("axial: 40x40"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("3d:"), std::string::npos) << r.output;
}

TEST(RenderCliGLTest, AWrongCommandLineGetsASentenceTheUsageAndExitCode64) {
    struct Case {
        const char* arguments;
        const char* message;
    };
    const Case cases[] = {
        {"--phantom tiny --out x.png --view diagonal",
         "--view is 3d, axial, coronal, sagittal or quad, not \"diagonal\"."},
        {"--phantom tiny --out x.png --size 10", "--size takes WxH"},
        {"--phantom tiny --out x.png --mapping warp", "--mapping is none, bifocal, fisheye or lens, not \"warp\"."},
        {"--phantom tiny --out x.png --step fast", "--step needs a number, not \"fast\"."},
        {"--phantom tiny --out", "--out needs a value."},
        {"--phantom tiny --out x.png --bogus", "unknown option \"--bogus\"."},
        {"--phantom tiny --view 3d", "--out FILE.png is required"},
        {"--phantom huge --out x.png", "'huge' is not a phantom"},
        {"--phantom tiny --case /tmp --out x.png", "give one of --case DIR and --phantom SIZE"},
    };
    for (const Case& c : cases) {
        const CommandRun r = run(c.arguments);
        EXPECT_EQ(r.exitCode, 64) << c.arguments << "\n" << r.output;
        EXPECT_NE(r.output.find(std::string("volfocus-render: ") + c.message), std::string::npos) << c.arguments << "\n"
                                                                                                  << r.output;
        EXPECT_NE(r.output.find("usage: volfocus-render"), std::string::npos) << c.arguments << "\n" << r.output;
    }
}

TEST(RenderCliGLTest, ACaseThatCannotBeReadGetsASentenceNamingItAndExitCodeOne) {
    const CommandRun r = run("--case /nonexistent/case --out x.png");
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/case"), std::string::npos) << r.output;
}

// The number N of the output's line "3d: N LINE"; NaN without that line.
double perPixel(const std::string& output, const std::string& line) {
    const auto end = output.find(" " + line + "\n");
    const auto start = end == std::string::npos ? end : output.rfind("3d: ", end);
    if (start == std::string::npos) return std::nan("");
    return std::stod(output.substr(start + 4, end - start - 4));
}

TEST(RenderCliGLTest, CountsTheFetchesPerPixelByKindBesideTheSamples) {
    const auto out = outputDirectory() / "cli-count-fetches.png";
    const CommandRun r = run("--phantom tiny --size 64x48 --frames 1 --shading off --body-mask off --count-samples "
                             "--count-fetches --out '" +
                             out.string() + "'");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const double samples = perPixel(r.output, "samples per pixel");
    EXPECT_GT(samples, 1.0) << r.output;
    // Unshaded, no effects, no body mask: each sample reads its voxel and
    // classifies it, and the leaps over empty space read their map.
    struct KindLine {
        const char* kind;
        double expected;  // NaN: some, more than none
    };
    const KindLine kPlainPicture[] = {
        {"volume", samples},   {"gradient", 0.0},  {"effect-lut", 0.0},         {"jacobian", 0.0},
        {"transfer", samples}, {"body-mask", 0.0}, {"leap-grid", std::nan("")},
    };
    double sum = 0.0;
    for (const KindLine& k : kPlainPicture) {
        const double n = perPixel(r.output, std::string(k.kind) + " fetches per pixel");
        sum += n;
        if (std::isnan(k.expected)) EXPECT_GT(n, 0.0) << k.kind << ":\n" << r.output;
        else EXPECT_EQ(n, k.expected) << k.kind << ":\n" << r.output;
    }
    EXPECT_NEAR(perPixel(r.output, "fetches per pixel in all"), sum, 1e-4 * sum) << r.output;
}

TEST(RenderCliGLTest, HelpPrintsTheUsageAndSucceeds) {
    const CommandRun r = run("--help");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("usage: volfocus-render"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace volfocus::test
