#include "RenderTestSupport.h"

#include "io/DicomImport.h"
#include "io/DicomScan.h"
#include "render/RenderTarget.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

namespace volfocus::test {

render::EglContext& glContext() {
    static std::unique_ptr<render::EglContext> context;
    if (!context) {
        auto created = render::EglContext::create();
        if (!created) {
            ADD_FAILURE() << created.error().message;
            std::abort();
        }
        context = std::make_unique<render::EglContext>(std::move(*created));
        std::cout << "GL_RENDERER: " << context->info().renderer << " (" << context->info().version << ")\n";
    }
    return *context;
}

std::filesystem::path outputDirectory() {
    const char* env = std::getenv("VOLFOCUS_TEST_OUTPUT");
    std::filesystem::path dir = env != nullptr && *env != '\0' ? env : VOLFOCUS_RENDER_TEST_OUTPUT;
    std::filesystem::create_directories(dir);
    return dir;
}

void writeImage(const std::string& name, const Image& image) {
    const auto path = outputDirectory() / (name + ".png");
    if (auto written = io::writePng(path, image); !written) {
        ADD_FAILURE() << written.error().message;
    }
}

::testing::AssertionResult matchesReference(const std::string& name, const Image& actual, const RgbaImage& reference,
                                            const Tolerance& tolerance) {
    const RgbaImage actualLinear = toRgbaImage(actual);
    auto error = compareImages(actualLinear, reference);
    if (!error) return ::testing::AssertionFailure() << error.error().message;
    const bool ok = error->rmse <= tolerance.maxRmse && error->maxAbs <= tolerance.maxAbs;
    std::cout << name << ": RMSE " << error->rmse << ", max " << error->maxAbs << " at (" << error->worstPixel.x << ", "
              << error->worstPixel.y << "), PSNR " << error->psnr << " dB\n";
    if (ok) return ::testing::AssertionSuccess();
    writeImage(name + "-actual", actual);
    writeImage(name + "-expected", toImage(reference));
    Image diff = Image::blank(actual.width, actual.height, 4);
    for (int y = 0; y < actual.height; ++y) {
        for (int x = 0; x < actual.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                const double d = std::abs(actualLinear.at(x, y)[c] - reference.at(x, y)[c]) * 4.0;
                diff.row(y)[x * 4 + c] = static_cast<std::uint8_t>(std::lround(std::min(d, 1.0) * 255.0));
            }
            diff.row(y)[x * 4 + 3] = 255;
        }
    }
    writeImage(name + "-diff", diff);
    return ::testing::AssertionFailure() << name << " differs from the CPU reference: RMSE " << error->rmse
                                         << " (tolerance " << tolerance.maxRmse << "), max " << error->maxAbs
                                         << " at pixel (" << error->worstPixel.x << ", " << error->worstPixel.y
                                         << ") (tolerance " << tolerance.maxAbs << ", " << tolerance.reason
                                         << "); images in " << outputDirectory().string();
}

Volume makeOneSliceVolume() {
    const glm::ivec3 n(48, 40, 1);
    std::vector<int16_t> voxels(static_cast<std::size_t>(n.x * n.y));
    for (int j = 0; j < n.y; ++j) {
        for (int i = 0; i < n.x; ++i) {
            const double r = std::hypot(i - 20.0, j - 22.0);
            voxels[static_cast<std::size_t>(j * n.x + i)] =
                static_cast<int16_t>(r < 9.0 ? 1200 : (r < 16.0 ? 60 : -1000));
        }
    }
    auto v = Volume::create(makeAxisAlignedGeometry(n, {1.0, 1.0, 3.0}), std::move(voxels));
    if (!v) std::abort();
    return std::move(*v);
}

ReferenceQuality sameSamples(const VolumeRenderParams& p) {
    return {p.raycast.stepVoxels, p.raycast.adaptiveStep, p.raycast.refinePieces, p.raycast.refineOpacity};
}

const CtaPhantom& tinyPhantom() {
    static const auto p =
        std::make_unique<CtaPhantom>(std::move(*makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny))));
    return *p;
}

const Volume& tiltedPhantom() {
    static std::unique_ptr<Volume> volume;
    if (!volume) {
        auto scan = io::scanDicom(std::filesystem::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt");
        if (!scan) {
            ADD_FAILURE() << scan.error().message;
            std::abort();
        }
        std::vector<std::string> notes;
        auto series = io::chooseSeries(*scan, std::nullopt, notes);
        if (!series) {
            ADD_FAILURE() << series.error().message;
            std::abort();
        }
        auto imported = io::importDicomSeries(**series);
        if (!imported) {
            ADD_FAILURE() << imported.error().message;
            std::abort();
        }
        volume = std::make_unique<Volume>(std::move(imported->volume));
    }
    return *volume;
}

}  // namespace volfocus::test
