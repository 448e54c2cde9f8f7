// volfocus-render: renders a case headless (EGL surfaceless) to a PNG and
// prints the GL renderer, the frame time and, with --reference, the error
// against the CPU reference renderer.
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "core/LutFile.h"
#include "core/ReferenceRenderer.h"
#include "core/RenderPreset.h"
#include "io/CaseLibrary.h"
#include "io/PngImage.h"
#include "io/SnapshotFile.h"
#include "render/EglContext.h"
#include "render/RenderTarget.h"
#include "render/SceneSetup.h"
#include "render/SliceRenderer.h"
#include "render/ViewMarkers.h"
#include "render/VolumeRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace volfocus;
using namespace volfocus::render;

constexpr const char* kUsage =
    "usage: volfocus-render (--case DIR | --phantom tiny|small|full|noisy) [--snapshot FILE.sna]\n"
    "                       [--view 3d|axial|coronal|sagittal|quad] [--size WxH] --out FILE.png\n"
    "                       [--reference [--reference-out FILE.png]] [--frames N]\n"
    "                       [--mapping none|bifocal|fisheye|lens] [--magnification M]\n"
    "                       [--attenuation off|distance|viewpoint] [--power P] [--highlight]\n"
    "                       [--mip] [--step VOXELS] [--orthographic] [--turn DEGREES] [--zoom F]\n"
    "                       [--quality full|interactive] [--overlays] [--no-jitter]\n"
    "                       [--colour-map FILE.lut] [--shading on|off] [--preset NAME]\n"
    "                       [--body-mask on|off] [--count-samples]\n"
    "       volfocus-render --list-presets | --list-gl-devices\n"
    "--overlays draws the focus region (3D and slices) and the slice axes; --reference\n"
    "then compares the picture without them. --no-jitter starts every ray's samples on\n"
    "the volume's face (the wood-grain rings the per-pixel ray start jitter removes).\n"
    "--colour-map tints the slices by a .lut colour map: the window's grey blended toward\n"
    "the map's colour by its alpha. --shading off renders the 3D view unshaded, as the\n"
    "thesis did (\"as is\"); on, the default, lights it with a headlight (Blinn-Phong).\n"
    "--preset picks the 3D view's colours, opacities, lighting and mode (--list-presets);\n"
    "without it the case's modality and value range choose one, and a snapshot keeps its\n"
    "own grey window ramps. --body-mask (on for CT) hides the table and head holder in the\n"
    "3D view; the camera frames the body (or the whole volume) to fill the picture.\n"
    "--count-samples prints how many samples the 3D view's rays took per pixel.\n"
    "--list-gl-devices lists the EGL devices with the GL renderer each gives; VOLFOCUS_EGL_DEVICE=N\n"
    "renders on device N (a GPU through the NVIDIA driver), unset on the surfaceless platform (llvmpipe).\n";

struct Options {
    std::string phantom;
    std::string caseDir;
    std::string snapshot;
    std::string view;
    int width = 640;
    int height = 480;
    std::string out;
    bool reference = false;
    std::string referenceOut;
    int frames = 5;
    FocusContextParams effects;
    bool anyEffect = false;
    bool mip = false;
    std::optional<double> step;
    bool orthographic = false;
    double turnDegrees = 0.0;
    double zoom = 1.0;
    Quality quality = Quality::Full;
    bool overlays = false;
    bool jitter = true;
    std::string colourMap;
    bool shading = true;
    std::string preset;
    std::optional<bool> bodyMask;
    bool countSamples = false;
};

[[noreturn]] void fail(const std::string& message) {
    std::cerr << "volfocus-render: " << message << "\n";
    std::exit(1);
}

double number(const std::string& option, const std::string& text) {
    try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    fail(format("{} needs a number, not \"{}\".", option, text));
}

Options parse(int argc, char** argv) {
    Options o;
    std::vector<std::string> args(argv + 1, argv + argc);
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) fail(format("{} needs a value.\n{}", a, kUsage));
            return args[++i];
        };
        if (a == "--phantom") o.phantom = value();
        else if (a == "--case") o.caseDir = value();
        else if (a == "--snapshot") o.snapshot = value();
        else if (a == "--view") o.view = value();
        else if (a == "--size") {
            const std::string s = value();
            const auto x = s.find('x');
            if (x == std::string::npos) fail(format("--size takes WxH such as 640x480, not \"{}\".", s));
            o.width = static_cast<int>(number("--size", s.substr(0, x)));
            o.height = static_cast<int>(number("--size", s.substr(x + 1)));
        } else if (a == "--out") o.out = value();
        else if (a == "--reference") o.reference = true;
        else if (a == "--reference-out") o.referenceOut = value();
        else if (a == "--frames") o.frames = std::max(1, static_cast<int>(number(a, value())));
        else if (a == "--mapping") {
            const std::string m = value();
            o.anyEffect = true;
            if (m == "none") o.effects.mapping.kind = MappingKind::None;
            else if (m == "bifocal") o.effects.mapping.kind = MappingKind::Bifocal;
            else if (m == "fisheye") o.effects.mapping.kind = MappingKind::Fisheye;
            else if (m == "lens") o.effects.mapping.kind = MappingKind::VolumeLens;
            else fail(format("--mapping is none, bifocal, fisheye or lens, not \"{}\".", m));
        } else if (a == "--magnification") o.effects.mapping.magnification = number(a, value());
        else if (a == "--attenuation") {
            const std::string m = value();
            o.anyEffect = true;
            if (m == "off") o.effects.attenuation.mode = AttenuationMode::Off;
            else if (m == "distance") o.effects.attenuation.mode = AttenuationMode::Distance;
            else if (m == "viewpoint") o.effects.attenuation.mode = AttenuationMode::Viewpoint;
            else fail(format("--attenuation is off, distance or viewpoint, not \"{}\".", m));
        } else if (a == "--power") o.effects.attenuation.viewpointPower = number(a, value());
        else if (a == "--highlight") {
            o.anyEffect = true;
            o.effects.highlight.enabled = true;
        } else if (a == "--mip") o.mip = true;
        else if (a == "--step") o.step = number(a, value());
        else if (a == "--orthographic") o.orthographic = true;
        else if (a == "--overlays") o.overlays = true;
        else if (a == "--no-jitter") o.jitter = false;
        else if (a == "--count-samples") o.countSamples = true;
        else if (a == "--colour-map") o.colourMap = value();
        else if (a == "--preset") o.preset = value();
        else if (a == "--body-mask") {
            const std::string v = value();
            if (v == "on") o.bodyMask = true;
            else if (v == "off") o.bodyMask = false;
            else fail(format("--body-mask is on or off, not \"{}\".", v));
        }
        else if (a == "--list-gl-devices") {
            const auto devices = listEglDevices();
            if (!devices) fail(devices.error().message);
            for (const EglDeviceInfo& d : *devices) {
                EglContextOptions on;
                on.device = d.index;
                const auto context = EglContext::create(on);
                std::cout << d.describe() << ": "
                          << (context ? context->info().renderer + " (" + context->info().version + ")"
                                      : "no context: " + context.error().message)
                          << "\n";
            }
            std::exit(0);
        } else if (a == "--list-presets") {
            for (const RenderPreset& p : builtInPresets()) {
                std::cout << p.name << "\t" << p.title << " (" << toString(p.values) << ", " << toString(p.mode)
                          << (p.lighting ? ", shaded" : ", unshaded") << ")\n";
            }
            std::exit(0);
        } else if (a == "--shading") {
            const std::string v = value();
            if (v == "on") o.shading = true;
            else if (v == "off") o.shading = false;
            else fail(format("--shading is on or off, not \"{}\".", v));
        }
        else if (a == "--turn") o.turnDegrees = number(a, value());
        else if (a == "--zoom") o.zoom = number(a, value());
        else if (a == "--quality") {
            const std::string q = value();
            if (q == "full") o.quality = Quality::Full;
            else if (q == "interactive") o.quality = Quality::Interactive;
            else fail(format("--quality is full or interactive, not \"{}\".", q));
        } else if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else fail(format("unknown option \"{}\".\n{}", a, kUsage));
    }
    if (o.out.empty()) fail(format("--out FILE.png is required.\n{}", kUsage));
    if (o.phantom.empty() == o.caseDir.empty()) fail(format("give one of --case DIR and --phantom SIZE.\n{}", kUsage));
    if (o.width < 2 || o.height < 2 || o.width > 8192 || o.height > 8192) {
        fail(format("--size {}x{} is outside 2x2 to 8192x8192.", o.width, o.height));
    }
    return o;
}

template <typename T>
T orFail(Result<T> r) {
    if (!r) fail(r.error().message);
    return std::move(r.value());
}

void orFail(Result<void> r) {
    if (!r) fail(r.error().message);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Pane {
    std::string view;
    int x, y, width, height;
};

} // namespace

int main(int argc, char** argv) {
    Options o = parse(argc, argv);
    std::optional<CtaPhantom> phantom;
    std::optional<LoadedCase> loaded;
    FocusRegion focus;
    if (!o.phantom.empty()) {
        auto size = parseCtaPhantomSize(o.phantom);
        if (!size) fail(size.error().message);
        phantom = orFail(makeCtaPhantom(ctaPhantomParams(*size)));
        focus = phantom->defaultFocus;
    } else {
        loaded = orFail(loadCase(o.caseDir));
        const CaseInfo& info = loaded->summary.info;
        std::cout << "case " << loaded->summary.id << ": " << info.patientName << " (" << info.patientId << "), "
                  << info.seriesDescription << "\n";
        // Without a stored focus: 15 mm around the volume's centre.
        focus = info.defaultFocus.value_or(
            FocusRegion{0.5 * loaded->volume.geometry().extentMm(), glm::dvec3(15.0)});
    }
    const Volume& volume = phantom ? phantom->volume : loaded->volume;
    const VolumeGeometry& g = volume.geometry();

    const RenderPreset* preset = nullptr;
    if (!o.preset.empty()) {
        preset = findPreset(o.preset);
        if (!preset) fail(format("There is no preset \"{}\"; --list-presets lists them.", o.preset));
    } else if (o.snapshot.empty()) {
        const HuRange range = volume.huRange();
        preset = loaded ? findPreset(loaded->summary.info.preset) : nullptr;
        if (!preset) preset = &defaultPreset(loaded ? loaded->summary.info.modality : "CT", range.min, range.max);
    }
    TransferFunction transfer = preset ? preset->window : TransferFunction{{400.0, 1000.0}, {300.0, 300.0}};
    if (preset && preset->mode == CompositeMode::Mip) o.mip = true;
    if (!o.snapshot.empty()) {
        const SnapshotRead read = orFail(readSnapshotFile(o.snapshot));
        for (const std::string& w : read.warnings) std::cout << "snapshot: " << w << "\n";
        const Snapshot& sna = read.snapshot;
        transfer = sna.transfer;
        o.mip = sna.rendering == RenderMode::Mip;
        if (sna.effectsEnabled) {
            o.effects = sna.effects;
            o.anyEffect = true;
        }
        if (sna.roi != std::array<int, 6>{0, 0, 0, 0, 0, 0}) focus = focusFromRoi(sna.roi, g);
        if (o.view.empty()) {
            switch (sna.layout) {
            case ViewLayout::FourViews: o.view = "quad"; break;
            case ViewLayout::Axial: o.view = "axial"; break;
            case ViewLayout::Sagittal: o.view = "sagittal"; break;
            case ViewLayout::Coronal: o.view = "coronal"; break;
            case ViewLayout::Volume: o.view = "3d"; break;
            }
        }
    }
    if (o.view.empty()) o.view = "3d";
    std::vector<glm::vec4> colourMap;
    if (!o.colourMap.empty()) colourMap = orFail(readLutFile(o.colourMap));

    EglContext context = orFail(EglContext::createFromEnvironment());
    std::cout << "GL renderer: " << context.info().renderer << " (" << context.info().version << ")\n";
    GpuVolume gpu = orFail(GpuVolume::create(context.info(), volume));
    VolumeRenderer volumeRenderer = orFail(VolumeRenderer::create());
    SliceRenderer sliceRenderer = orFail(SliceRenderer::create());
    ViewMarkerRenderer overlayRenderer = orFail(ViewMarkerRenderer::create());

    std::vector<Pane> panes;
    if (o.view == "quad") {
        const int w = o.width / 2, h = o.height / 2;
        panes = {{"axial", 0, 0, w, h}, {"coronal", w, 0, o.width - w, h},
                 {"sagittal", 0, h, w, o.height - h}, {"3d", w, h, o.width - w, o.height - h}};
    } else if (o.view == "3d" || o.view == "axial" || o.view == "coronal" || o.view == "sagittal") {
        panes = {{o.view, 0, 0, o.width, o.height}};
    } else {
        fail(format("--view is 3d, axial, coronal, sagittal or quad, not \"{}\".", o.view));
    }

    // The body mask is for CT: a phantom is one, a case says so.
    const bool ct = !loaded || loaded->summary.info.modality == "CT";
    std::optional<BodyMask> bodyMask;
    if (o.bodyMask.value_or(ct)) {
        bodyMask = orFail(computeBodyMask(volume));
        std::cout << "body mask: " << bodyMask->outsideVoxels << " voxels outside the body hidden\n";
    }
    Camera camera = frameVolume(g, o.orthographic ? Projection::Orthographic : Projection::Perspective);
    {
        const bool body = bodyMask && bodyMask->bodyFound;
        const auto corners = voxelBoxCornersLps(g, body ? bodyMask->boundsMin : glm::ivec3(0),
                                                body ? bodyMask->boundsMax : g.dimensions - 1);
        camera = frameBox(camera, corners, static_cast<double>(o.width) / o.height);
    }
    camera = zoom(orbit(camera, {0.0, 0.0, 1.0}, o.turnDegrees * 3.14159265358979323846 / 180.0), o.zoom);
    const QualityLevel level = qualityLevel(o.quality);
    std::optional<FocusContext> effects;
    if (o.anyEffect) effects = orFail(focusContextForCamera(g, focus, o.effects, camera));

    Image out = Image::blank(o.width, o.height, 4);
    bool anyReference = false;
    RgbaImage reference{o.width, o.height,
                        std::vector<glm::dvec4>(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height))};
    for (const Pane& pane : panes) {
        RenderTarget target = orFail(RenderTarget::create(pane.width, pane.height));
        std::vector<double> times;
        std::optional<RgbaImage> paneReference;
        std::vector<ViewMarkerLine> overlay;
        if (pane.view == "3d") {
            VolumeRenderParams params;
            params.camera = camera;
            params.transfer = transfer;
            params.effects = effects;
            params.raycast.mode = o.mip ? CompositeMode::Mip : CompositeMode::Composite;
            params.raycast.stepVoxels = o.step.value_or(level.stepVoxels);
            params.raycast.jitter = o.jitter;
            if (o.shading) params.lighting = preset ? preset->lighting : std::optional<Lighting>(Lighting{});
            params.preset = preset;
            params.colourMap = colourMap;
            params.bodyMask = bodyMask ? &*bodyMask : nullptr;
            const int d = level.pixelDivisor;
            RenderTarget small = orFail(RenderTarget::create(std::max(1, pane.width / d), std::max(1, pane.height / d)));
            if (o.countSamples) {
                const RenderTarget& counted = d > 1 ? small : target;
                orFail(volumeRenderer.render(gpu, params, counted, GpuRaycastOptions{.countSamples = true}));
                const double pixels = static_cast<double>(counted.width()) * counted.height();
                std::cout << "3d: " << static_cast<double>(samplesPerImage(orFail(counted.read()))) / pixels
                          << " samples per pixel\n";
            }
            // The first frame compiles the program; it is not timed.
            orFail(volumeRenderer.render(gpu, params, d > 1 ? small : target));
            glFinish();
            for (int f = 0; f < o.frames; ++f) {
                const auto start = std::chrono::steady_clock::now();
                orFail(volumeRenderer.render(gpu, params, d > 1 ? small : target));
                if (d > 1) orFail(small.blitTo(target));
                glFinish();
                times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
            }
            if (o.reference) {
                // One oracle with and without --no-jitter: the fine step's own jitter is on.
                VolumeRenderParams referenceParams = params;
                referenceParams.raycast.jitter = true;
                paneReference = orFail(renderReferenceVolume(volume, referenceParams, pane.width, pane.height));
            }
            if (o.overlays && effects) overlay = focusBoxLines(camera, g, *effects, pane.width, pane.height);
            if (const auto c = projectToScreen(camera, pane.width, pane.height, focusCentreLps(g, focus))) {
                std::cout << "3d: the focus centre is at pixel (" << c->x << ", " << c->y << ") of the pane\n";
            }
        } else {
            SliceRenderParams params;
            const SliceOrientation orientation = pane.view == "axial"     ? SliceOrientation::Axial
                                                 : pane.view == "coronal" ? SliceOrientation::Coronal
                                                                          : SliceOrientation::Sagittal;
            // Slices locked to the focus centre, the thesis users' request.
            params.view = frameSlice(g, orientation, focusCentreLps(g, focus));
            params.transfer = transfer;
            params.effects = effects;
            params.colourMap = colourMap;
            orFail(sliceRenderer.render(gpu, params, target));
            glFinish();
            for (int f = 0; f < o.frames; ++f) {
                const auto start = std::chrono::steady_clock::now();
                orFail(sliceRenderer.render(gpu, params, target));
                glFinish();
                times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
            }
            const EdgeLetters letters = sliceEdgeLetters(orientation);
            std::cout << pane.view << " edges: left " << letters.left << ", right " << letters.right << ", top "
                      << letters.top << ", bottom " << letters.bottom << "\n";
            if (o.reference) paneReference = orFail(renderReferenceSlice(volume, params, pane.width, pane.height));
            if (o.overlays) {
                overlay = sliceMarkerLines(params.view, g, effects, focusCentreLps(g, focus), pane.width, pane.height);
            }
        }
        Image image = orFail(target.read());
        if (!overlay.empty()) {
            // The error is measured on the picture itself, before the overlay.
            if (paneReference) {
                const ImageError e = orFail(compareImages(toRgbaImage(image), *paneReference));
                std::cout << pane.view << " error before overlays: PSNR " << e.psnr << " dB\n";
            }
            orFail(overlayRenderer.draw(overlay, target));
            image = orFail(target.read());
            if (paneReference) paneReference = toRgbaImage(image);
        }
        for (int y = 0; y < pane.height; ++y) {
            std::copy(image.row(y), image.row(y) + image.rowBytes(), out.row(pane.y + y) + pane.x * 4);
            if (paneReference) {
                for (int x = 0; x < pane.width; ++x) reference.at(pane.x + x, pane.y + y) = paneReference->at(x, y);
            }
        }
        anyReference = anyReference || paneReference.has_value();
        std::cout << pane.view << ": " << pane.width << "x" << pane.height << ", median " << median(times)
                  << " ms over " << times.size() << " frames (" << toString(o.quality) << " quality)\n";
    }
    // The 3D view is composited over black: the picture is opaque.
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) out.row(y)[x * 4 + 3] = 255;
    orFail(writePng(o.out, out));
    std::cout << "wrote " << o.out << "\n";
    if (anyReference) {
        const ImageError e = orFail(compareImages(toRgbaImage(out), reference));
        std::cout << "error against the CPU reference: RMSE " << e.rmse << ", max " << e.maxAbs << ", PSNR " << e.psnr
                  << " dB, structure RMSE " << e.structureRmse << "\n";
        if (!o.referenceOut.empty()) {
            Image r = toImage(reference);
            for (int y = 0; y < r.height; ++y)
                for (int x = 0; x < r.width; ++x) r.row(y)[x * 4 + 3] = 255;
            orFail(writePng(o.referenceOut, r));
            std::cout << "wrote the reference " << o.referenceOut << "\n";
        }
    }
    return 0;
}
