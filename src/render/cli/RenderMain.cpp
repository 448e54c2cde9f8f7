// volfocus-render: renders a case headless (EGL surfaceless) to a PNG and
// prints the GL renderer, the frame time and, with --reference, the error
// against the CPU reference renderer.
#include "core/CaseDefaults.h"
#include "core/CommandLine.h"
#include "core/CropBox.h"
#include "core/CtaPhantom.h"
#include "core/DisplayedPoint.h"
#include "core/DomeNeckRatio.h"
#include "core/Format.h"
#include "core/LutFile.h"
#include "core/ReferenceRenderer.h"
#include "core/RenderPreset.h"
#include "core/SceneSetup.h"
#include "core/Shading.h"
#include "core/SliceScreen.h"
#include "core/VolumePick.h"
#include "io/CaseLibrary.h"
#include "io/PngImage.h"
#include "io/SnapshotFile.h"
#include "render/EglContext.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"
#include "render/ViewMarkers.h"
#include "render/VolumeRenderer.h"
#include "render/cli/ResultExport.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace volfocus;
using io::CaseInfo, io::LoadedCase, io::RenderMode, io::Snapshot, io::SnapshotRead, io::ViewLayout, io::focusFromRoi,
    io::loadCase, io::readSnapshotFile, io::writePng;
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
    "                       [--body-mask on|off] [--count-samples] [--count-fetches]\n"
    "                       [--gradients texture|neighbours] [--effects-from formulas|luts]\n"
    "                       [--focus X,Y,Z] [--locate X,Y,Z]... [--measure PX1,PY1,PX2,PY2]...\n"
    "                       [--dome PX1,PY1,PX2,PY2] [--neck PX1,PY1,PX2,PY2] [--height PX,PY]\n"
    "                       [--pick PX,PY]... [--export-dicom DIR]\n"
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
    "--count-samples prints how many samples the 3D view's rays took per pixel, --count-fetches\n"
    "how many texture fetches they made per pixel, by kind (volume, gradient, effect-lut,\n"
    "jacobian, transfer, body-mask, leap-grid) and in all; both average over the pane's pixels.\n"
    "--gradients: where shading reads the gradient, from a texture of 6 bytes a voxel (the\n"
    "default where it takes at most 512 MiB, as the kiosk does) or from 6 neighbours per sample.\n"
    "--effects-from: the 3D view evaluates the effects' formulas per sample (the default) or\n"
    "reads them from their LUTs (three fetches per point, and six more per lit sample).\n"
    "--focus puts the focus centre at a patient point (LPS mm); the slice views are locked\n"
    "to it. --locate prints the pixel of the picture that shows a patient point in each view,\n"
    "or why a view does not show it. --pick prints the patient point a pixel of the 3D view\n"
    "shows: along its ray, through the picture's own mapping, attenuation, crop and body mask,\n"
    "the first point where the accumulated opacity reaches 0.5, and marks it; or why it picks\n"
    "nothing. --measure takes two pixels of the picture (a slice's, or the 3D view's as\n"
    "--pick picks them), prints the patient points they show and the true distance between\n"
    "them, and draws the ruler in every view that shows it; under a mapping too. --dome and\n"
    "--neck measure an aneurysm's dome and neck widths the same way and, given both, print\n"
    "their ratio with the range a voxel's uncertainty at each end allows and the neck's class.\n"
    "--height takes a pixel on the dome's far wall and, with --neck, prints the dome's height\n"
    "from the neck's centre and the aspect ratio (height / neck) with its range, beside a\n"
    "published figure (Weir et al., J Neurosurg 2003) given as information.\n"
    "--export-dicom writes the picture as a DICOM secondary capture in the case's study and\n"
    "the measurements as a structured report into DIR, an outbox volfocus-outbox sends.\n"
    "--list-gl-devices lists the EGL devices with the GL renderer each gives; VOLFOCUS_EGL_DEVICE=N\n"
    "renders on device N (a GPU through the NVIDIA driver), unset on the surfaceless platform (llvmpipe).\n";

constexpr const char* kProgram = "volfocus-render";

// Two pixels of the picture, the ends of a measurement.
using PixelPair = std::pair<glm::dvec2, glm::dvec2>;

enum class Action { Render, ListPresets, ListGlDevices, Help };

struct Options {
    Action action = Action::Render;
    std::string phantom;
    std::string caseDir;
    std::string snapshot;
    std::optional<ViewLayout> layout;  // else the snapshot's, else the 3D view
    PixelSize size{640, 480};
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
    bool countFetches = false;
    std::optional<bool> gradientTexture;
    bool effectsFromFormulas = true;
    std::optional<glm::dvec3> focusLps;
    std::vector<glm::dvec3> locate;
    std::vector<PixelPair> measure;
    std::optional<PixelPair> dome;           // across the aneurysm's dome
    std::optional<PixelPair> neck;           // across its neck, corner to corner
    std::optional<glm::dvec2> height;        // on the dome's far wall
    std::vector<glm::dvec2> pick;            // pixels of the 3D view
    std::optional<std::string> exportDicom;  // an outbox (src/render/cli/ResultExport.h)
};

constexpr Choice<ViewLayout> kViews[] = {{"3d", ViewLayout::Volume},
                                         {"axial", ViewLayout::Axial},
                                         {"coronal", ViewLayout::Coronal},
                                         {"sagittal", ViewLayout::Sagittal},
                                         {"quad", ViewLayout::FourViews}};
constexpr Choice<MappingKind> kMappings[] = {{"none", MappingKind::None},
                                             {"bifocal", MappingKind::Bifocal},
                                             {"fisheye", MappingKind::Fisheye},
                                             {"lens", MappingKind::VolumeLens}};
constexpr Choice<AttenuationMode> kAttenuations[] = {
    {"off", AttenuationMode::Off}, {"distance", AttenuationMode::Distance}, {"viewpoint", AttenuationMode::Viewpoint}};
constexpr Choice<Quality> kQualities[] = {{"full", Quality::Full}, {"interactive", Quality::Interactive}};
constexpr Choice<bool> kOnOff[] = {{"on", true}, {"off", false}};
constexpr Choice<bool> kGradientSources[] = {{"texture", true}, {"neighbours", false}};
constexpr Choice<bool> kEffectSources[] = {{"formulas", true}, {"luts", false}};

glm::dvec3 point3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
glm::dvec2 point2(const std::vector<double>& v) { return {v[0], v[1]}; }

PixelPair pixelPair(CommandLine& line) {
    const std::vector<double> v = line.numbers(4, "PX1,PY1,PX2,PY2");
    return {{v[0], v[1]}, {v[2], v[3]}};
}

// --dome and --neck: an aneurysm has one of each, so a second is a mistake
// rather than a second ruler.
void readWidthOnce(CommandLine& line, std::optional<PixelPair>& width) {
    if (width) {
        line.reject(format("{} is given twice; an aneurysm has one {}, give it once.", line.current(),
                           line.current().substr(2)));
        return;
    }
    width = pixelPair(line);
}

Result<Options> parseOptions(CommandLine& line) {
    Options o;
    while (line.next()) {
        if (line.is("--phantom")) o.phantom = line.value();
        else if (line.is("--case")) o.caseDir = line.value();
        else if (line.is("--snapshot")) o.snapshot = line.value();
        else if (line.is("--view")) o.layout = line.choice(kViews);
        else if (line.is("--size")) o.size = line.size({2, 2}, {8192, 8192});
        else if (line.is("--out")) o.out = line.value();
        else if (line.is("--reference")) o.reference = true;
        else if (line.is("--reference-out")) o.referenceOut = line.value();
        else if (line.is("--frames")) o.frames = static_cast<int>(line.integer(1, 10000));
        else if (line.is("--mapping")) {
            o.effects.mapping.kind = line.choice(kMappings);
            o.anyEffect = true;
        } else if (line.is("--magnification")) o.effects.mapping.magnification = line.number();
        else if (line.is("--attenuation")) {
            o.effects.attenuation.mode = line.choice(kAttenuations);
            o.anyEffect = true;
        } else if (line.is("--power")) o.effects.attenuation.viewpointPower = line.number();
        else if (line.is("--highlight")) {
            o.effects.highlight.enabled = true;
            o.anyEffect = true;
        } else if (line.is("--mip")) o.mip = true;
        else if (line.is("--step")) o.step = line.number();
        else if (line.is("--orthographic")) o.orthographic = true;
        else if (line.is("--turn")) o.turnDegrees = line.number();
        else if (line.is("--zoom")) o.zoom = line.number();
        else if (line.is("--quality")) o.quality = line.choice(kQualities);
        else if (line.is("--overlays")) o.overlays = true;
        else if (line.is("--no-jitter")) o.jitter = false;
        else if (line.is("--colour-map")) o.colourMap = line.value();
        else if (line.is("--shading")) o.shading = line.choice(kOnOff);
        else if (line.is("--preset")) o.preset = line.value();
        else if (line.is("--body-mask")) o.bodyMask = line.choice(kOnOff);
        else if (line.is("--gradients")) o.gradientTexture = line.choice(kGradientSources);
        else if (line.is("--effects-from")) o.effectsFromFormulas = line.choice(kEffectSources);
        else if (line.is("--count-samples")) o.countSamples = true;
        else if (line.is("--count-fetches")) o.countFetches = true;
        else if (line.is("--focus")) o.focusLps = point3(line.numbers(3, "X,Y,Z"));
        else if (line.is("--locate")) o.locate.push_back(point3(line.numbers(3, "X,Y,Z")));
        else if (line.is("--measure")) o.measure.push_back(pixelPair(line));
        else if (line.is("--dome")) readWidthOnce(line, o.dome);
        else if (line.is("--export-dicom")) o.exportDicom = line.value();
        else if (line.is("--neck")) readWidthOnce(line, o.neck);
        else if (line.is("--height")) {
            if (o.height) line.reject("--height is given twice; an aneurysm has one height, give it once.");
            else o.height = point2(line.numbers(2, "PX,PY"));
        } else if (line.is("--pick")) o.pick.push_back(point2(line.numbers(2, "PX,PY")));
        else if (line.is("--list-presets")) o.action = Action::ListPresets;
        else if (line.is("--list-gl-devices")) o.action = Action::ListGlDevices;
        else if (line.isHelp()) o.action = Action::Help;
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    if (o.action != Action::Render) return o;
    if (o.out.empty()) return Error{"--out FILE.png is required."};
    if (o.phantom.empty() == o.caseDir.empty()) return Error{"give one of --case DIR and --phantom SIZE."};
    if (!o.phantom.empty()) {
        if (auto size = parseCtaPhantomSize(o.phantom); !size) return size.error();
    }
    return o;
}

int listGlDevices() {
    const auto devices = orFail(listEglDevices());
    for (const EglDeviceInfo& d : devices) {
        EglContextOptions on;
        on.device = d.index;
        const auto context = EglContext::create(on);
        std::cout << d.describe() << ": "
                  << (context ? context->info().renderer + " (" + context->info().version + ")"
                              : "no context: " + context.error().message)
                  << "\n";
    }
    return 0;
}

int listPresets() {
    for (const RenderPreset& p : builtInPresets()) {
        std::cout << p.name << "\t" << p.title << " (" << toString(p.values) << ", " << toString(p.mode)
                  << (p.lighting ? ", shaded" : ", unshaded") << ")\n";
    }
    return 0;
}

// The volume on show and its focus region: a phantom, or a case from the disk.
struct Subject {
    std::optional<CtaPhantom> phantom;
    std::optional<LoadedCase> loaded;
    FocusRegion focus;

    const Volume& volume() const { return phantom ? phantom->volume : loaded->volume; }
    // A phantom is a CT, in HU; a case says what it is.
    std::string_view modality() const { return loaded ? std::string_view(loaded->summary.info.modality) : "CT"; }
    // The body mask is for CT.
    bool isCt() const { return modality() == "CT"; }
};

void loadSubject(const Options& o, Subject& s) {
    if (!o.phantom.empty()) {
        s.phantom = orFail(makeCtaPhantom(ctaPhantomParams(orFail(parseCtaPhantomSize(o.phantom)))));
        s.focus = s.phantom->defaultFocus;
        return;
    }
    s.loaded = orFail(loadCase(o.caseDir));
    const CaseInfo& info = s.loaded->summary.info;
    std::cout << "case " << s.loaded->summary.id << ": " << info.patientName << " (" << info.patientId << "), "
              << info.seriesDescription << "\n";
    // Without a stored focus: 15 mm around the volume's centre.
    s.focus = info.defaultFocus.value_or(FocusRegion{0.5 * s.loaded->volume.geometry().extentMm(), glm::dvec3(15.0)});
}

// What the volume looks like: the preset (none for a snapshot without
// --preset, which keeps its own grey window ramps), the window and the
// slices' colour map.
struct Look {
    const RenderPreset* preset = nullptr;
    TransferFunction transfer{{400.0, 1000.0}, {300.0, 300.0}};
    std::vector<glm::vec4> colourMap;
};

const RenderPreset* choosePreset(const Options& o, const Subject& s) {
    if (!o.preset.empty()) {
        const RenderPreset* named = findPreset(o.preset);
        if (!named) fail(format("There is no preset \"{}\"; --list-presets lists them.", o.preset));
        return named;
    }
    if (!o.snapshot.empty()) return nullptr;
    return &startingPreset(s.loaded ? s.loaded->summary.info.preset : "", s.modality(), s.volume().huRange());
}

// A snapshot (.sna, B.3.3) sets the window, the mode, the effects, the focus
// and, unless --view is given, the layout.
void applySnapshot(Options& o, Look& look, Subject& s) {
    const SnapshotRead read = orFail(readSnapshotFile(o.snapshot));
    for (const std::string& w : read.warnings) std::cout << "snapshot: " << w << "\n";
    const Snapshot& sna = read.snapshot;
    look.transfer = sna.transfer;
    o.mip = sna.rendering == RenderMode::Mip;
    if (sna.effectsEnabled) {
        o.effects = sna.effects;
        o.anyEffect = true;
    }
    if (sna.roi != std::array<int, 6>{0, 0, 0, 0, 0, 0}) s.focus = focusFromRoi(sna.roi, s.volume().geometry());
    if (!o.layout) o.layout = sna.layout;
}

Look chooseLook(Options& o, Subject& s) {
    Look look;
    look.preset = choosePreset(o, s);
    if (look.preset) look.transfer = look.preset->window;
    if (look.preset && look.preset->mode == CompositeMode::Mip) o.mip = true;
    if (!o.snapshot.empty()) applySnapshot(o, look, s);
    if (!o.colourMap.empty()) look.colourMap = orFail(readLutFile(o.colourMap));
    return look;
}

struct Pane {
    std::string_view view;  // a name of kViews but quad
    int x, y, width, height;
};

std::string_view viewName(ViewLayout layout) {
    for (const Choice<ViewLayout>& v : kViews) {
        if (v.value == layout) return v.name;
    }
    return "3d";
}

std::vector<Pane> choosePanes(ViewLayout layout, PixelSize size) {
    if (layout != ViewLayout::FourViews) return {{viewName(layout), 0, 0, size.width, size.height}};
    const int w = size.width / 2, h = size.height / 2;
    return {{"axial", 0, 0, w, h},
            {"coronal", w, 0, size.width - w, h},
            {"sagittal", 0, h, w, size.height - h},
            {"3d", w, h, size.width - w, size.height - h}};
}

// Framed on the body (or the whole volume) to fill the picture, then turned
// about the patient's superior axis and zoomed.
Camera chooseCamera(const Options& o, const VolumeGeometry& g, const std::optional<BodyMask>& bodyMask) {
    const Framing framing{o.orthographic ? Projection::Orthographic : Projection::Perspective,
                          static_cast<double>(o.size.width) / o.size.height};
    const Camera camera = framedCamera(g, bodyBox(bodyMask), framing);
    return zoom(orbit(camera, {0.0, 0.0, 1.0}, o.turnDegrees * 3.14159265358979323846 / 180.0), o.zoom);
}

// What every pane shows and how.
struct Scene {
    const Options& options;
    const Volume& volume;
    const FocusRegion& focus;
    const Look& look;
    const Camera& camera;
    const std::optional<FocusContext>& effects;
    const BodyMask* bodyMask;
    // --measure's, --dome's and --neck's pairs of patient points, once read
    // off the picture; each is drawn as a ruler.
    std::vector<std::pair<glm::dvec3, glm::dvec3>> measurements;
    // --pick's points (and the 3D view's ends of the others), each marked:
    // the patient point, and where the 3D view shows it.
    std::vector<VolumePick> picks;
};

struct Renderers {
    GpuVolume& gpu;
    VolumeRenderer& volume;
    SliceRenderer& slice;
    ViewMarkerRenderer& markers;
    GpuRaycastOptions raycast;  // --effects-from
};

// A pane as drawn: its frame times, the CPU reference of its picture and the
// lines to draw over it.
struct DrawnPane {
    std::vector<double> times;
    std::optional<RgbaImage> reference;
    std::vector<ViewMarkerLine> markers;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Milliseconds of each of `frames` calls of `draw`, which ends with glFinish.
template <typename Draw>
std::vector<double> timeFrames(int frames, const Draw& draw) {
    std::vector<double> times;
    for (int f = 0; f < frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        draw();
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    return times;
}

// A counting pass (GpuRaycastOptions::countSamples or countFetches) of the
// pane's rays: its count (both are encoded alike) averaged over the pixels drawn.
double countPerPixel(Renderers& renderers, const VolumeRenderParams& params, const RenderTarget& drawn,
                     std::optional<FetchKind> kind) {
    GpuRaycastOptions counting = renderers.raycast;
    counting.countSamples = !kind;
    counting.countFetches = kind;
    orFail(renderers.volume.render(renderers.gpu, params, drawn, counting));
    const double pixels = static_cast<double>(drawn.width()) * drawn.height();
    return static_cast<double>(fetchesPerImage(orFail(drawn.read()))) / pixels;
}

// --count-samples and --count-fetches: one pass per count, since each pass's
// 24-bit colour holds one.
void printCounts(const Options& o, Renderers& renderers, const VolumeRenderParams& params, const RenderTarget& drawn) {
    if (o.countSamples) {
        std::cout << "3d: " << countPerPixel(renderers, params, drawn, std::nullopt) << " samples per pixel\n";
    }
    if (!o.countFetches) return;
    double total = 0.0;
    for (const FetchKind kind : kFetchKinds) {
        const double fetches = countPerPixel(renderers, params, drawn, kind);
        std::cout << "3d: " << fetches << " " << toString(kind) << " fetches per pixel\n";
        total += fetches;
    }
    std::cout << "3d: " << total << " fetches per pixel in all\n";
}

// The 3D view's scene, as drawn and as picked.
VolumeRenderParams volumeParams(const Scene& scene) {
    const Options& o = scene.options;
    const QualityLevel level = qualityLevel(o.quality);
    VolumeRenderParams params;
    params.camera = scene.camera;
    params.transfer = scene.look.transfer;
    params.effects = scene.effects;
    params.raycast.mode = o.mip ? CompositeMode::Mip : CompositeMode::Composite;
    params.raycast.stepVoxels = o.step.value_or(level.stepVoxels);
    params.raycast.jitter = o.jitter;
    if (o.shading) {
        params.lighting = scene.look.preset ? scene.look.preset->lighting : std::optional<Lighting>(Lighting{});
    }
    params.preset = scene.look.preset;
    params.colourMap = scene.look.colourMap;
    params.bodyMask = scene.bodyMask;
    return params;
}

// A cross of `size` pixels around `at`.
void addCross(std::vector<ViewMarkerLine>& lines, glm::dvec2 at, double size, glm::vec4 colour) {
    lines.push_back({at - glm::dvec2(size, 0.0), at + glm::dvec2(size, 0.0), colour});
    lines.push_back({at - glm::dvec2(0.0, size), at + glm::dvec2(0.0, size), colour});
}

constexpr glm::vec4 kPickColour{1.0f, 0.3f, 0.8f, 1.0f};

DrawnPane drawVolumePane(const Scene& scene, const Pane& pane, Renderers& renderers, const RenderTarget& target) {
    const Options& o = scene.options;
    const VolumeGeometry& g = scene.volume.geometry();
    const QualityLevel level = qualityLevel(o.quality);
    const VolumeRenderParams params = volumeParams(scene);
    // The interaction level draws fewer pixels into a target of their own and scales them up.
    const int d = level.pixelDivisor;
    RenderTarget small = orFail(RenderTarget::create(std::max(1, pane.width / d), std::max(1, pane.height / d)));
    const RenderTarget& drawn = d > 1 ? small : target;
    printCounts(o, renderers, params, drawn);
    // The first frame compiles the program; it is not timed.
    orFail(renderers.volume.render(renderers.gpu, params, drawn, renderers.raycast));
    glFinish();
    DrawnPane result;
    result.times = timeFrames(o.frames, [&] {
        orFail(renderers.volume.render(renderers.gpu, params, drawn, renderers.raycast));
        if (d > 1) orFail(small.blitTo(target));
        glFinish();
    });
    if (o.reference) {
        // One oracle with and without --no-jitter: the fine step's own jitter is on.
        VolumeRenderParams referenceParams = params;
        referenceParams.raycast.jitter = true;
        result.reference = orFail(renderReferenceVolume(scene.volume, referenceParams, pane.width, pane.height));
    }
    if (o.overlays && scene.effects) {
        result.markers = focusBoxLines(scene.camera, g, *scene.effects, pane.width, pane.height);
    }
    // Each ruler depth-tested against the picture: dashed where it passes behind a surface.
    const PickAt pickAt = [&](glm::dvec2 point) {
        return pickVolume(scene.volume, params, pane.width, pane.height, point);
    };
    for (const auto& [from, to] : scene.measurements) {
        const std::vector<bool> hidden = orFail(hiddenRulerPieces(g, scene.camera, scene.effects, pane.width,
                                                                  pane.height, from, to, kRulerSegments, pickAt));
        const auto ruler = volumeRulerLines(scene.camera, g, scene.effects, from, to, pane.width, pane.height, &hidden);
        result.markers.insert(result.markers.end(), ruler.begin(), ruler.end());
    }
    for (const VolumePick& pick : scene.picks) {
        if (const auto at = projectToScreen(scene.camera, pane.width, pane.height, pick.displayedLps)) {
            addCross(result.markers, *at, 6.0, kPickColour);
        }
    }
    if (const auto c = projectToScreen(scene.camera, pane.width, pane.height, focusCentreLps(g, scene.focus))) {
        std::cout << "3d: the focus centre is at pixel (" << c->x << ", " << c->y << ") of the pane\n";
    }
    return result;
}

SliceOrientation paneOrientation(const Pane& pane) {
    return pane.view == "axial"     ? SliceOrientation::Axial
           : pane.view == "coronal" ? SliceOrientation::Coronal
                                    : SliceOrientation::Sagittal;
}

// A slice pane as drawn, slices locked to the focus centre (the thesis
// users' request).
SliceScreen paneScreen(const Scene& scene, const Pane& pane) {
    const VolumeGeometry& g = scene.volume.geometry();
    return {frameSlice(g, paneOrientation(pane), focusCentreLps(g, scene.focus)), g, scene.effects, pane.width,
            pane.height};
}

DrawnPane drawSlicePane(const Scene& scene, const Pane& pane, Renderers& renderers, const RenderTarget& target) {
    const Options& o = scene.options;
    const VolumeGeometry& g = scene.volume.geometry();
    const SliceOrientation orientation = paneOrientation(pane);
    const SliceScreen screen = paneScreen(scene, pane);
    SliceRenderParams params;
    params.view = screen.view;
    params.transfer = scene.look.transfer;
    params.effects = scene.effects;
    params.colourMap = scene.look.colourMap;
    orFail(renderers.slice.render(renderers.gpu, params, target));
    glFinish();
    DrawnPane result;
    result.times = timeFrames(o.frames, [&] {
        orFail(renderers.slice.render(renderers.gpu, params, target));
        glFinish();
    });
    const EdgeLetters letters = sliceEdgeLetters(orientation);
    std::cout << pane.view << " edges: left " << letters.left << ", right " << letters.right << ", top " << letters.top
              << ", bottom " << letters.bottom << "\n";
    if (o.reference) result.reference = orFail(renderReferenceSlice(scene.volume, params, pane.width, pane.height));
    if (o.overlays) {
        result.markers =
            sliceMarkerLines(params.view, g, scene.effects, focusCentreLps(g, scene.focus), pane.width, pane.height);
    }
    for (const auto& [from, to] : scene.measurements) {
        const auto ruler = sliceRulerLines(screen, from, to);
        result.markers.insert(result.markers.end(), ruler.begin(), ruler.end());
    }
    for (const VolumePick& pick : scene.picks) {
        if (const auto at = pixelShowing(screen, *pick.lps)) addCross(result.markers, *at, 6.0, kPickColour);
    }
    return result;
}

// The pane's picture with its overlay drawn over it. The error is measured
// on the picture itself, before the overlay; then the reference becomes the
// overlaid picture, so that the overlay adds no error to the whole.
Image overlaidPicture(const Pane& pane, DrawnPane& drawn, Renderers& renderers, RenderTarget& target) {
    Image image = orFail(target.read());
    if (drawn.markers.empty()) return image;
    if (drawn.reference) {
        const ImageError e = orFail(compareImages(toRgbaImage(image), *drawn.reference));
        std::cout << pane.view << " error before overlays: PSNR " << e.psnr << " dB\n";
    }
    orFail(renderers.markers.draw(drawn.markers, target));
    image = orFail(target.read());
    if (drawn.reference) drawn.reference = toRgbaImage(image);
    return image;
}

// The 3D view is composited over black: the picture is opaque.
void makeOpaque(Image& image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) image.row(y)[x * 4 + 3] = 255;
}

void writeOutputs(const Options& o, Image picture, const RgbaImage* reference) {
    makeOpaque(picture);
    orFail(writePng(o.out, picture));
    std::cout << "wrote " << o.out << "\n";
    if (!reference) return;
    const ImageError e = orFail(compareImages(toRgbaImage(picture), *reference));
    std::cout << "error against the CPU reference: RMSE " << e.rmse << ", max " << e.maxAbs << ", PSNR " << e.psnr
              << " dB, structure RMSE " << e.structureRmse << "\n";
    if (o.referenceOut.empty()) return;
    Image r = toImage(*reference);
    makeOpaque(r);
    orFail(writePng(o.referenceOut, r));
    std::cout << "wrote the reference " << o.referenceOut << "\n";
}

std::string lpsText(glm::dvec3 p) { return format("({}, {}, {}) mm", p.x, p.y, p.z); }

// --locate: in each pane, the picture's pixel that shows the point. The 3D
// view's is where the displayed point projects; tissue in front may hide it.
void printLocations(const Scene& scene, const std::vector<Pane>& panes) {
    const VolumeGeometry& g = scene.volume.geometry();
    for (const glm::dvec3& lps : scene.options.locate) {
        for (const Pane& pane : panes) {
            std::optional<glm::dvec2> pixel;
            std::string why = "it projects behind the eye";
            if (pane.view == "3d") {
                const glm::dvec3 t(lpsToTexture(g) * glm::dvec4(lps, 1.0));
                const auto d = displayedPatientPoint(g, scene.effects, lps);
                if (!insideUnitBox(t)) {
                    why = "the point is outside the volume";
                } else if (!d) {
                    why = d.error().message;
                } else if ((pixel = projectToScreen(scene.camera, pane.width, pane.height, *d)) &&
                           (pixel->x < 0 || pixel->y < 0 || pixel->x > pane.width || pixel->y > pane.height)) {
                    why = format("it projects off the view, at ({}, {})", pixel->x, pixel->y);
                    pixel.reset();
                }
            } else if (auto p = pixelShowing(paneScreen(scene, pane), lps)) {
                pixel = *p;
            } else {
                why = p.error().message;
            }
            std::cout << "locate " << lpsText(lps) << ": " << pane.view;
            if (pixel) std::cout << " at pixel (" << pane.x + pixel->x << ", " << pane.y + pixel->y << ")\n";
            else std::cout << " does not show it: " << why << "\n";
        }
    }
}

// The pane of the picture that holds `pixel`; --`label` fails off the picture.
const Pane& paneAt(const std::vector<Pane>& panes, std::string_view label, glm::dvec2 pixel) {
    const auto pane = std::find_if(panes.begin(), panes.end(), [&](const Pane& p) {
        return pixel.x >= p.x && pixel.y >= p.y && pixel.x < p.x + p.width && pixel.y < p.y + p.height;
    });
    if (pane == panes.end()) fail(format("--{}: the pixel ({}, {}) is off the picture.", label, pixel.x, pixel.y));
    return *pane;
}

// The pick at a pixel of the picture (its centre for a whole pixel), on
// the 3D pane, marked in every view.
VolumePick pickAt(Scene& scene, const Pane& pane, glm::dvec2 pixel) {
    VolumePick pick = orFail(
        pickVolume(scene.volume, volumeParams(scene), pane.width, pane.height, pixel - glm::dvec2(pane.x, pane.y)));
    if (pick.lps) scene.picks.push_back(pick);
    return pick;
}

// The patient point a pixel of any pane shows: a slice's, or the 3D view's pick.
glm::dvec3 pointAt(Scene& scene, const std::vector<Pane>& panes, std::string_view label, glm::dvec2 pixel) {
    const Pane& pane = paneAt(panes, label, pixel);
    if (pane.view != "3d") return orFail(patientPointAt(paneScreen(scene, pane), pixel - glm::dvec2(pane.x, pane.y)));
    const VolumePick pick = pickAt(scene, pane, pixel);
    if (!pick.lps) {
        fail(format("--{}: the pixel ({}, {}) of the picture, ({}, {}) of the 3D view, picks nothing. {}", label,
                    pixel.x, pixel.y, pixel.x - pane.x, pixel.y - pane.y, pick.missed));
    }
    return *pick.lps;
}

std::string lpsText(glm::dvec3 p);

// --pick: each pixel's point on the 3D view, or why it picks nothing.
void printPicks(Scene& scene, const std::vector<Pane>& panes) {
    for (const glm::dvec2 pixel : scene.options.pick) {
        const Pane& pane = paneAt(panes, "pick", pixel);
        if (pane.view != "3d") {
            fail(format("--pick: the pixel ({}, {}) is on the {} view; --pick picks on the 3D view (--measure "
                        "reads a slice's pixel).",
                        pixel.x, pixel.y, pane.view));
        }
        const VolumePick pick = pickAt(scene, pane, pixel);
        std::cout << "pick (" << pixel.x << ", " << pixel.y << "): ";
        if (pick.lps) std::cout << lpsText(*pick.lps) << ", accumulated opacity " << pick.opacity << "\n";
        else if (pane.x == 0 && pane.y == 0) std::cout << "nothing: " << pick.missed << "\n";
        else {
            std::cout << "nothing, at (" << pixel.x - pane.x << ", " << pixel.y - pane.y
                      << ") of the 3D pane: " << pick.missed << "\n";
        }
    }
}

// --measure, --dome or --neck (`label` without its dashes): the patient
// points under two pixels of the picture (slices, or picks on the 3D view),
// printed with their distance.
std::pair<glm::dvec3, glm::dvec3> measuredPoints(Scene& scene, const std::vector<Pane>& panes, std::string_view label,
                                                 PixelPair pixels) {
    const glm::dvec3 points[2] = {pointAt(scene, panes, label, pixels.first),
                                  pointAt(scene, panes, label, pixels.second)};
    const MappingKind kind = scene.effects ? scene.effects->params.mapping.kind : MappingKind::None;
    std::cout << label << " " << lpsText(points[0]) << " to " << lpsText(points[1]) << ": "
              << glm::length(points[1] - points[0]) << " mm"
              << (kind == MappingKind::None ? "" : format(" (true mm, through the {} mapping)", toString(kind)))
              << "\n";
    return {points[0], points[1]};
}

std::string mmText(double mm) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(2) << mm << " mm";
    return out.str();
}

// --dome and --neck: each width drawn and printed; with both, the ratio the
// clip choice reads. A ratio refused (a neck no wider than its points'
// uncertainty) ends the run here, before anything is written.
std::string mmText(double mm);

void measureAneurysm(Scene& scene, const std::vector<Pane>& panes) {
    const Options& o = scene.options;
    auto measuredWidth = [&](std::string_view label, const std::optional<PixelPair>& pixels) -> std::optional<Width> {
        if (!pixels) return std::nullopt;
        const auto points = measuredPoints(scene, panes, label, *pixels);
        scene.measurements.push_back(points);
        return widthBetween(scene.volume.geometry(), points.first, points.second);
    };
    const std::optional<Width> dome = measuredWidth("dome", o.dome);
    const std::optional<Width> neck = measuredWidth("neck", o.neck);
    if (o.height) {
        if (!o.neck) fail("--height needs --neck: the dome's height runs from the neck's centre.");
        const auto [from, to] = scene.measurements.back();  // the neck, just read
        const glm::dvec3 centre = 0.5 * (from + to);
        const glm::dvec3 wall = pointAt(scene, panes, "height", *o.height);
        scene.measurements.push_back({centre, wall});
        const Width height = domeHeight(scene.volume.geometry(), from, to, wall);
        const AspectRatio r = orFail(aspectRatio(height, *neck));
        std::cout << "height " << lpsText(centre) << " (the neck's centre) to " << lpsText(wall) << ": "
                  << glm::length(wall - centre) << " mm\n"
                  << aspectRatioText(r) << ": the height is known to " << mmText(r.height.toleranceMm)
                  << ", the neck to " << mmText(r.neck.toleranceMm) << "; for information, " << aspectRatioReference(r)
                  << "\n";
    }
    if (!dome || !neck) return;
    const DomeNeckRatio r = orFail(domeNeckRatio(*dome, *neck));
    std::cout << domeNeckText(r) << ": each width is known to a voxel's extent along it (dome "
              << mmText(r.dome.toleranceMm) << ", neck " << mmText(r.neck.toleranceMm) << "); a neck of " << kWideNeckMm
              << " mm or more, or a ratio under " << kWideNeckRatio << ", is wide\n";
}

int renderPicture(Options& o) {
    Subject subject;
    loadSubject(o, subject);
    if (o.exportDicom) orFail(checkDicomExport(subject.loaded ? &subject.loaded->summary.info : nullptr));
    const Look look = chooseLook(o, subject);
    const Volume& volume = subject.volume();
    const VolumeGeometry& g = volume.geometry();
    if (o.focusLps) subject.focus = orFail(focusCentredAt(subject.focus, g, *o.focusLps));

    EglContext context = orFail(EglContext::createFromEnvironment());
    std::cout << "GL renderer: " << context.info().renderer << " (" << context.info().version << ")\n";
    GpuVolumeOptions volumeOptions;
    volumeOptions.precomputedGradients = o.gradientTexture.value_or(gradientTextureFits(volume.dimensions()));
    GpuVolume gpu = orFail(GpuVolume::create(context.info(), volume, volumeOptions));
    VolumeRenderer volumeRenderer = orFail(VolumeRenderer::create());
    SliceRenderer sliceRenderer = orFail(SliceRenderer::create());
    ViewMarkerRenderer markerRenderer = orFail(ViewMarkerRenderer::create());
    Renderers renderers{gpu, volumeRenderer, sliceRenderer, markerRenderer, {.directEffects = o.effectsFromFormulas}};

    const std::vector<Pane> panes = choosePanes(o.layout.value_or(ViewLayout::Volume), o.size);
    std::optional<BodyMask> bodyMask;
    if (o.bodyMask.value_or(subject.isCt())) {
        bodyMask = orFail(computeBodyMask(volume));
        std::cout << "body mask: " << bodyMask->outsideVoxels << " voxels outside the body hidden\n";
    }
    const Camera camera = chooseCamera(o, g, bodyMask);
    std::optional<FocusContext> effects;
    if (o.anyEffect) effects = orFail(focusContextForCamera(g, subject.focus, o.effects, camera));
    Scene scene{o, volume, subject.focus, look, camera, effects, bodyMask ? &*bodyMask : nullptr, {}, {}};
    printLocations(scene, panes);
    printPicks(scene, panes);
    for (const auto& pixels : o.measure) scene.measurements.push_back(measuredPoints(scene, panes, "measure", pixels));
    measureAneurysm(scene, panes);

    const int width = o.size.width, height = o.size.height;
    Image picture = Image::blank(width, height, 4);
    bool anyReference = false;
    RgbaImage reference{width, height,
                        std::vector<glm::dvec4>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height))};
    for (const Pane& pane : panes) {
        RenderTarget target = orFail(RenderTarget::create(pane.width, pane.height));
        DrawnPane drawn = pane.view == "3d" ? drawVolumePane(scene, pane, renderers, target)
                                            : drawSlicePane(scene, pane, renderers, target);
        const Image image = overlaidPicture(pane, drawn, renderers, target);
        for (int y = 0; y < pane.height; ++y) {
            std::copy(image.row(y), image.row(y) + image.rowBytes(), picture.row(pane.y + y) + pane.x * 4);
            if (drawn.reference) {
                for (int x = 0; x < pane.width; ++x) reference.at(pane.x + x, pane.y + y) = drawn.reference->at(x, y);
            }
        }
        anyReference = anyReference || drawn.reference.has_value();
        std::cout << pane.view << ": " << pane.width << "x" << pane.height << ", median " << median(drawn.times)
                  << " ms over " << drawn.times.size() << " frames (" << toString(o.quality) << " quality)\n";
    }
    if (o.exportDicom) {
        const MappingKind kind = effects ? effects->params.mapping.kind : MappingKind::None;
        std::string shown;
        for (const Pane& pane : panes) shown += (shown.empty() ? "" : ", ") + std::string(pane.view);
        const auto files =
            orFail(exportView(*o.exportDicom, subject.loaded->summary.info,
                              {picture,
                               "VolFocus view: " + shown,
                               kind == MappingKind::None ? std::nullopt : std::optional<std::string>(toString(kind)),
                               g,
                               scene.measurements,
                               {o.measure.size(), o.dome.has_value(), o.neck.has_value(), o.height.has_value()}}));
        for (const auto& file : files) std::cout << "wrote " << file.string() << "\n";
    }
    writeOutputs(o, std::move(picture), anyReference ? &reference : nullptr);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    reportFailuresAs(kProgram);
    CommandLine line(argc, argv);
    Result<Options> options = parseOptions(line);
    if (!options) return usageError(kProgram, options.error().message, kUsage);
    switch (options->action) {
    case Action::Help: std::cout << kUsage; return 0;
    case Action::ListPresets: return listPresets();
    case Action::ListGlDevices: return listGlDevices();
    case Action::Render: break;
    }
    return renderPicture(*options);
}
