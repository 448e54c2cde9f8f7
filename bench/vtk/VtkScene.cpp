// volfocus-bench-vtk-scene: our side of the comparison with VTK 9
// (bench/vtk/README.md). It writes the scene of the plain 3D view as data a
// VTK script can rebuild exactly (volume geometry, camera, the transfer
// function's ramps as points, the opacity unit length, the step), renders
// the CPU reference and our GPU image of it, times ours, and compares any
// image against the reference with the same measure as the render bench.
//
//   volfocus-bench-vtk-scene --case DIR --size WxH --step VOXELS --frames N --out DIR
//   volfocus-bench-vtk-scene --compare IMAGE.png REFERENCE.png

#include "core/AtomicFile.h"
#include "core/Camera.h"
#include "core/CommandLine.h"
#include "core/Format.h"
#include "core/ReferenceRenderer.h"
#include "core/SceneSetup.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/Json.h"
#include "io/PngImage.h"
#include "render/EglContext.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

using namespace volfocus;
using io::Json, io::LoadedCase, io::kVolumeRawName, io::loadCase, io::readPng, io::writePng;
using namespace volfocus::render;
namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: volfocus-bench-vtk-scene --case DIR [--size WxH] [--step VOXELS] [--frames N] --out DIR\n"
    "           [--interactive-too]   also time the kiosk's interaction level (core/SceneSetup.h)\n"
    "           [--shading]           lit (core/Shading.h's default Lighting), the reference too\n"
    "       volfocus-bench-vtk-scene --compare IMAGE.png REFERENCE.png\n";

Json vec3(glm::dvec3 v) { return Json::numbers({v.x, v.y, v.z}); }

// The two knots of a DICOM linear ramp (TransferFunction.h): 0 at its start,
// 1 at its end; VTK's piecewise-linear functions clamp outside them, as
// rampValue does.
Json rampKnots(const WindowRamp& ramp) {
    const double start = ramp.centre - 0.5 - (ramp.width - 1.0) / 2.0;
    const double end = ramp.centre - 0.5 + (ramp.width - 1.0) / 2.0;
    return Json::numbers({start, 0.0, end, 1.0});
}

int compare(const fs::path& imagePath, const fs::path& referencePath) {
    const Image image = orFail(readPng(imagePath, 4));
    const Image reference = orFail(readPng(referencePath, 4));
    if (image.width != reference.width || image.height != reference.height) {
        fail(format("'{}' is {}x{} and '{}' is {}x{}; the images must be the same size.", imagePath.string(),
                    image.width, image.height, referencePath.string(), reference.width, reference.height));
    }
    const ImageError e = orFail(compareImages(toRgbaImage(image), toRgbaImage(reference)));
    Json out;
    out["rmse"] = e.rmse;
    out["max"] = e.maxAbs;
    out["psnr"] = e.psnr;
    std::cout << out.dump() << "\n";
    return 0;
}

// Both pictures are composited over black; as PNGs they are opaque, as a
// viewer and VTK's window show them.
Image opaque(Image image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) image.row(y)[x * 4 + 3] = 255;
    return image;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Options {
    fs::path caseDir, outDir;
    PixelSize size{640, 480};
    int frames = 5;
    double step = 0.5;
    bool interactiveToo = false;
    bool shading = false;
    bool help = false;
    fs::path compareImage, compareReference;  // --compare: no scene, the error of one image against another
};

Result<Options> parseOptions(CommandLine& line) {
    Options o;
    while (line.next()) {
        if (line.is("--case")) o.caseDir = line.value();
        else if (line.is("--out")) o.outDir = line.value();
        else if (line.is("--size")) o.size = line.size({2, 2}, {8192, 8192});
        else if (line.is("--step")) o.step = line.number();
        else if (line.is("--frames")) o.frames = static_cast<int>(line.integer(1, 10000));
        else if (line.is("--interactive-too")) o.interactiveToo = true;
        else if (line.is("--shading")) o.shading = true;
        else if (line.is("--compare")) {
            o.compareImage = line.value();
            o.compareReference = line.value();
        } else if (line.isHelp()) o.help = true;
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    if (o.help || !o.compareImage.empty()) return o;
    if (o.caseDir.empty() || o.outDir.empty()) return Error{"give --case DIR and --out DIR."};
    if (!(o.step > 0.0)) return Error{format("--step takes a positive number of voxels, not {}.", o.step)};
    return o;
}

// What a VTK script needs to rebuild the scene exactly: the volume's file
// and geometry, the camera, the ramps as knots, the opacity unit and step.
void describeSceneForVtk(Json& scene, const Options& o, const VolumeGeometry& g, const VolumeRenderParams& params) {
    const CameraFrame frame = cameraFrame(params.camera);
    scene["volume_raw"] = fs::absolute(o.caseDir / kVolumeRawName).string();
    scene["dimensions"] = Json::numbers({double(g.dimensions.x), double(g.dimensions.y), double(g.dimensions.z)});
    scene["spacing_mm"] = vec3(g.spacingMm);
    Json::Array rows;
    for (int r = 0; r < 4; ++r) {
        rows.push_back(Json::numbers({g.voxelToLps[0][r], g.voxelToLps[1][r], g.voxelToLps[2][r], g.voxelToLps[3][r]}));
    }
    scene["voxel_to_lps"] = Json(rows);
    scene["size"] = Json::numbers({double(o.size.width), double(o.size.height)});
    scene["camera"]["eye"] = vec3(frame.eye);
    scene["camera"]["target"] = vec3(params.camera.target);
    scene["camera"]["up"] = vec3(frame.up);
    scene["camera"]["field_of_view_y_degrees"] = params.camera.fieldOfViewY * 180.0 / 3.14159265358979323846;
    scene["colour_knots"] = rampKnots(params.transfer.colour);
    scene["opacity_knots"] = rampKnots(params.transfer.opacity);
    scene["opacity_unit_mm"] = opacityUnitMm(g);
    scene["step_mm"] = stepMm(g, o.step);
    scene["step_voxels"] = o.step;
    // VTK's headlight with the same terms; it has no gradient gate.
    if (params.lighting) {
        scene["shading"] = Json::numbers({params.lighting->ambient, params.lighting->diffuse, params.lighting->specular,
                                          params.lighting->specularPower});
    }
}

}  // namespace

int main(int argc, char** argv) {
    reportFailuresAs("volfocus-bench-vtk-scene");
    CommandLine line(argc, argv);
    const Result<Options> parsed = parseOptions(line);
    if (!parsed) return usageError("volfocus-bench-vtk-scene", parsed.error().message, kUsage);
    const Options& o = *parsed;
    if (o.help) {
        std::cout << kUsage;
        return 0;
    }
    if (!o.compareImage.empty()) return compare(o.compareImage, o.compareReference);
    const fs::path& caseDir = o.caseDir;
    const fs::path& outDir = o.outDir;
    const int width = o.size.width, height = o.size.height, frames = o.frames;
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) fail(format("Cannot create '{}': {}.", outDir.string(), ec.message()));

    const LoadedCase loaded = orFail(loadCase(caseDir));
    const Volume& volume = loaded.volume;
    const VolumeGeometry& g = volume.geometry();

    // The render bench's plain scene (bench/render/RenderBench.cpp), frame 0.
    VolumeRenderParams params;
    params.camera = zoom(frameVolume(g, Projection::Perspective), 1.3);
    params.transfer = {{400.0, 1000.0}, {300.0, 300.0}};
    params.raycast.stepVoxels = o.step;
    if (o.shading) params.lighting = Lighting{};

    EglContext context = orFail(EglContext::createFromEnvironment());
    GpuVolume gpu = orFail(GpuVolume::create(context.info(), volume));
    VolumeRenderer renderer = orFail(VolumeRenderer::create());
    RenderTarget target = orFail(RenderTarget::create(width, height));
    const RgbaImage reference = orFail(renderReferenceVolume(volume, params, width, height));
    orFail(writePng(outDir / "reference.png", opaque(toImage(reference))));

    // Median time of `frames` frames after one untimed one (which compiles
    // the program), the picture and its error against the reference.
    auto measure = [&](const VolumeRenderParams& p, int pixelDivisor, const char* png) {
        // Fewer pixels are drawn into their own target and scaled up, as the kiosk does.
        std::optional<RenderTarget> small;
        if (pixelDivisor > 1) small = orFail(RenderTarget::create(width / pixelDivisor, height / pixelDivisor));
        auto frame = [&] {
            orFail(renderer.render(gpu, p, small ? *small : target));
            if (small) orFail(small->blitTo(target));
            glFinish();
        };
        frame();
        std::vector<double> times;
        for (int f = 0; f < frames; ++f) {
            const auto start = std::chrono::steady_clock::now();
            frame();
            times.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        const Image picture = opaque(orFail(target.read()));
        orFail(writePng(outDir / png, picture));
        const ImageError error = orFail(compareImages(toRgbaImage(picture), reference));
        Json result;
        result["median_ms"] = median(times);
        result["frames"] = frames;
        result["rmse"] = error.rmse;
        result["max"] = error.maxAbs;
        result["psnr"] = error.psnr;
        result["step_voxels"] = p.raycast.stepVoxels;
        result["pixel_divisor"] = pixelDivisor;
        return result;
    };
    Json scene;
    scene["renderer"] = context.info().renderer;
    scene["volfocus"] = measure(params, 1, "volfocus.png");
    // Without refinement (RaycastSettings::refinePieces): one sample per
    // segment, as VTK takes; the reference still refines.
    VolumeRenderParams unrefined = params;
    unrefined.raycast.refinePieces = 1;
    scene["volfocus_unrefined"] = measure(unrefined, 1, "volfocus-unrefined.png");
    if (o.interactiveToo) {
        const QualityLevel level = qualityLevel(Quality::Interactive);
        VolumeRenderParams moving = params;
        moving.raycast.stepVoxels = level.stepVoxels;
        scene["volfocus_interactive"] = measure(moving, level.pixelDivisor, "volfocus-interactive.png");
    }

    describeSceneForVtk(scene, o, g, params);
    orFail(writeFileAtomically(outDir / "scene.json", scene.dump()));
    std::cout << scene.dump() << "\n";
    return 0;
}
