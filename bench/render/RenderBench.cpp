// volfocus-bench-render: the renderer's speed against its error. Every row
// is a rendering configuration: median milliseconds per frame over an
// orbiting camera, and RMSE / max error / PSNR of its first frame against
// the CPU reference renderer (double precision, 0.125-voxel step, exact
// effects), plus the largest mapping error of the effect LUT in voxels.
// Writes report.md, results.csv and one Pareto plot per case and size.
#include "ParetoPlot.h"

#include "core/CommandLine.h"
#include "core/CtaPhantom.h"
#include "core/EffectLut.h"
#include "core/EmptySpaceMap.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "core/ReferenceRenderer.h"
#include "core/SceneSetup.h"
#include "io/CaseLibrary.h"
#include "io/PngImage.h"
#include "render/EglContext.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace volfocus;
using io::LoadedCase, io::loadCase, io::writePng;
using namespace volfocus::render;

constexpr const char* kProgram = "volfocus-bench-render";
constexpr const char* kUsage =
    "usage: volfocus-bench-render [--cases small,full,noisy,CASE_DIR] [--sizes 640x480,1920x1080] [--frames N>=5]\n"
    "           [--out DIR] [--reference-step VOXELS]\n"
    "           [--groups plain,effects,lut,switches,limit,interaction,mip,neutral,nojitter,shading]\n";

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string part;
    while (std::getline(in, part, sep)) out.push_back(part);
    return out;
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum Group {
    PlainStep,
    EffectsStep,
    LutChoice,
    Switches,
    Limit,
    Interaction,
    Mip,
    Neutral,
    NoJitter,
    Shading,
    GroupCount
};
const char* const kGroupNames[] = {
    "plain renderer, by step",          "all effects, by step",
    "all effects, LUT format and size", "all effects, skipping / adaptive off",
    "limit: volume fetches only",       "interaction levels (all effects)",
    "MIP with bifocal mapping",         "effects path, neutral parameters (same image as plain)",
    "without the ray start jitter",     "shaded (core/Shading.h), gradients on the fly"};
// Short names for --groups.
const char* const kGroupKeys[] = {"plain",       "effects", "lut",     "switches", "limit",
                                  "interaction", "mip",     "neutral", "nojitter", "shading"};

struct Row {
    std::string caseName, size;
    Group group;
    std::string config;
    double ms = 0.0;
    double cpuMs = 0.0;  // CPU time of the process (llvmpipe's threads): steadier under load
    double rmse = kNaN, maxAbs = kNaN, psnr = kNaN;
    double structureRmse = kNaN;
    double mappingVoxels = kNaN;
    double samplesPerPixel = kNaN;  // of the first frame (GpuRaycastOptions::countSamples)
};

struct Config {
    Group group;
    std::string name;
    bool effects = true;
    bool mip = false;
    double step = 0.5;
    bool skipping = true;
    bool leaping = true;  // GpuRaycastOptions::blockLeaping
    bool adaptive = true;
    bool limit = false;
    LutFormat lutFormat = kDefaultEffectLutFormat;
    int lutSize = kDefaultEffectLutSize;
    int divisor = 1;
    bool neutral = false;         // the effects shader with identity effects
    bool direct = true;           // the effects' formulas in the shader (the product); false: the LUTs
    bool jitter = true;           // the ray start jitter (RaycastSettings::jitter)
    bool supportSkipping = true;  // GpuRaycastOptions::effectSupportSkipping
    bool displayedGrid = true;    // GpuRaycastOptions::displayedBlockGrid
    bool shaded = false;          // VolumeRenderParams::lighting, the default Lighting
    bool precomputed = false;     // shaded: gradients from GpuVolumeOptions::precomputedGradients
};

// llvmpipe rasterizes on the process's own threads, so on a shared machine
// their CPU time is a steadier measure of the work than wall time.
double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Largest distance between the original point read from the LUT (as a GPU
// filters it, 8-bit subtexel weights) and the exact one, in voxels.
double mappingErrorVoxels(const FocusContext& context, const EffectLut& lut, glm::ivec3 dims) {
    double worst = 0.0;
    constexpr int n = 40;
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const glm::dvec3 x(i / double(n), j / double(n), k / double(n));
                const glm::dvec3 exact = evaluateEffects(context, x).original;
                const glm::dvec3 fromLut = evaluateFromLut(lut, x, 8).original;
                worst = std::max(worst, glm::length((fromLut - exact) * glm::dvec3(dims)));
            }
    // The LUT errs most at the mapping's knees, between texels: sweep each
    // axis densely through the focus centre as well.
    for (int a = 0; a < 3; ++a) {
        for (int i = 0; i <= 20000; ++i) {
            glm::dvec3 x(context.axes[0].centre, context.axes[1].centre, context.axes[2].centre);
            x[a] = i / 20000.0;
            const glm::dvec3 exact = evaluateEffects(context, x).original;
            const glm::dvec3 fromLut = evaluateFromLut(lut, x, 8).original;
            worst = std::max(worst, glm::length((fromLut - exact) * glm::dvec3(dims)));
        }
    }
    return worst;
}

std::string fixed(double v, int digits) {
    if (std::isnan(v)) return "-";
    if (std::isinf(v)) return "inf";
    std::ostringstream out;
    out.setf(std::ios::fixed);
    out.precision(digits);
    out << v;
    return out.str();
}

struct Options {
    std::string cases = "small", sizes = "640x480", outDir = "bench-render";
    int frames = 5;
    double referenceStep = 0.125;
    std::vector<std::string> groups;  // empty: all
    bool help = false;
};

Result<Options> parseOptions(CommandLine& line) {
    Options o;
    while (line.next()) {
        if (line.is("--cases")) o.cases = line.value();
        else if (line.is("--sizes")) o.sizes = line.value();
        else if (line.is("--out")) o.outDir = line.value();
        else if (line.is("--frames")) o.frames = std::max(5, static_cast<int>(line.integer(1, 10000)));
        else if (line.is("--reference-step")) o.referenceStep = line.number();
        else if (line.is("--groups")) o.groups = split(line.value(), ',');
        else if (line.isHelp()) o.help = true;
        else line.unknown();
    }
    if (!line.ok()) return line.error();
    for (const std::string& size : split(o.sizes, ',')) {
        const std::size_t x = size.find('x');
        if (x == std::string::npos || !parseWholeNumber<int>(std::string_view(size).substr(0, x), 1) ||
            !parseWholeNumber<int>(std::string_view(size).substr(x + 1), 1)) {
            return Error{format("--sizes are WxH, such as 640x480, not \"{}\".", size)};
        }
    }
    for (const std::string& g : o.groups) {
        if (std::find(std::begin(kGroupKeys), std::end(kGroupKeys), g) == std::end(kGroupKeys)) {
            return Error{format("--groups has no group \"{}\".", g)};
        }
    }
    return o;
}

// The plain renderer and all effects by step, and all effects by LUT format and size.
void addStepAndLutConfigs(std::vector<Config>& configs, const GlInfo& gl) {

    for (double s : {0.25, 0.5, 1.0, 2.0}) configs.push_back({PlainStep, format("step {}", s), false, false, s});
    for (double s : {0.25, 0.5, 1.0, 2.0}) configs.push_back({EffectsStep, format("step {}", s), true, false, s});
    for (LutFormat f : {LutFormat::Float32, LutFormat::Float16, LutFormat::Unorm8})
        for (int n : {64, 256, 1024, 4096}) {
            Config c{LutChoice, format("{} x {}", toString(f), n)};
            c.direct = false;
            c.lutFormat = supportedLutFormat(gl, f);
            c.lutSize = n;
            configs.push_back(c);
        }
    {
        Config c{LutChoice, "direct in the shader (no LUT)"};
        c.direct = true;
        configs.push_back(c);
    }
}

// Empty space skipping and the adaptive step off, the limit shader, the interaction levels.
void addSwitchConfigs(std::vector<Config>& configs) {
    {
        Config c{Switches, "no empty space skipping"};
        c.skipping = false;
        configs.push_back(c);
        c = {Switches, "occupied box only, no leaps inside it"};
        c.leaping = false;
        configs.push_back(c);
        c = {Switches, "plain, no empty space skipping"};
        c.effects = false;
        c.skipping = false;
        configs.push_back(c);
        c = {Switches, "plain, occupied box only"};
        c.effects = false;
        c.leaping = false;
        configs.push_back(c);
        // The leaps before the displayed block grid: what leaping through
        // the mapping on that grid gains.
        c = {Switches, "leaps by the speed bound"};
        c.displayedGrid = false;
        configs.push_back(c);
        c = {Switches, "no adaptive step"};
        c.adaptive = false;
        configs.push_back(c);
        c = {Limit, "limit, step 0.5"};
        c.limit = true;
        configs.push_back(c);
    }
    for (auto [d, s] : {std::pair{2, 1.0}, std::pair{2, 2.0}, std::pair{3, 1.0}, std::pair{4, 2.0}}) {
        Config c{Interaction, format("1/{} pixels, step {}", d, s)};
        c.divisor = d;
        c.step = s;
        configs.push_back(c);
    }
}

// The effects path with neutral parameters, MIP, no jitter, and shading.
void addModeConfigs(std::vector<Config>& configs) {
    {
        Config c{Neutral, "step 0.5"};
        c.neutral = true;
        configs.push_back(c);
        // The LUTs read at every sample although they hold the identity:
        // what evaluating the effects costs per sample.
        c = {Neutral, "step 0.5, LUTs read at every sample"};
        c.neutral = true;
        c.direct = false;
        c.supportSkipping = false;
        configs.push_back(c);
        c = {Neutral, "step 0.5, formulas evaluated at every sample"};
        c.neutral = true;
        c.supportSkipping = false;
        configs.push_back(c);
    }
    {
        Config c{Mip, "MIP step 0.5"};
        c.mip = true;
        configs.push_back(c);
        c = {Mip, "MIP step 0.5, no empty space skipping"};
        c.mip = true;
        c.skipping = false;
        configs.push_back(c);
    }

    for (double s : {0.5, 1.0}) {
        Config c{NoJitter, format("plain, step {}", s), false, false, s};
        c.jitter = false;
        configs.push_back(c);
        c = {NoJitter, format("all effects, step {}", s), true, false, s};
        c.jitter = false;
        configs.push_back(c);
    }
    // Shaded against unshaded at equal samples: the same rays, steps and
    // skipping, each composited sample lit.
    for (bool effects : {false, true}) {
        for (double s : {0.5, 1.0}) {
            Config c{Shading, format("{}, step {}, shaded", effects ? "all effects" : "plain", s), effects, false, s};
            c.shaded = true;
            configs.push_back(c);
        }
        Config p{Shading, format("{}, step 0.5, shaded, precomputed gradients", effects ? "all effects" : "plain"),
                 effects};
        p.shaded = p.precomputed = true;
        configs.push_back(p);
        Config c{Shading, format("{}, interaction level, shaded", effects ? "all effects" : "plain"), effects};
        c.divisor = qualityLevel(Quality::Interactive).pixelDivisor;
        c.step = qualityLevel(Quality::Interactive).stepVoxels;
        c.shaded = true;
        configs.push_back(c);
    }
}

std::vector<Config> chosenConfigs(const GlInfo& gl, const std::vector<std::string>& groups) {
    std::vector<Config> configs;
    addStepAndLutConfigs(configs, gl);
    addSwitchConfigs(configs);
    addModeConfigs(configs);
    if (!groups.empty()) {
        std::erase_if(configs, [&](const Config& c) {
            return std::find(groups.begin(), groups.end(), kGroupKeys[c.group]) == groups.end();
        });
    }
    return configs;
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string one;
    in >> one;
    return one.empty() ? std::string("unknown") : one;
}

// The rows so far and the summary of every case and size, written after
// each of them, so that a long run leaves what it has.
struct Report {
    const Options& options;
    std::string renderer;
    std::string loadBefore;
    std::vector<Row> rows;
    std::ostringstream summary;

    void write() const;
};

void Report::write() const {
    const std::string& outDir = options.outDir;
    const int frames = options.frames;
    const double referenceStep = options.referenceStep;
    std::ofstream csv(std::filesystem::path(outDir) / "results.csv");
    csv << "case,size,group,config,median_ms,median_cpu_ms,rmse,max_abs,psnr_db,structure_rmse,mapping_error_voxels,"
           "samples_per_pixel\n";
    std::ostringstream table;
    table << "| case | size | group | configuration | median ms | CPU ms | RMSE | max | PSNR dB | structure RMSE | "
             "mapping error (voxels) | samples per pixel |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        csv << r.caseName << "," << r.size << ",\"" << kGroupNames[r.group] << "\",\"" << r.config << "\"," << r.ms
            << "," << r.cpuMs << "," << r.rmse << "," << r.maxAbs << "," << r.psnr << "," << r.structureRmse << ","
            << r.mappingVoxels << "," << r.samplesPerPixel << "\n";
        table << "| " << r.caseName << " | " << r.size << " | " << kGroupNames[r.group] << " | " << r.config << " | "
              << fixed(r.ms, 1) << " | " << fixed(r.cpuMs, 1) << " | " << fixed(r.rmse, 4) << " | "
              << fixed(r.maxAbs, 3) << " | " << fixed(r.psnr, 1) << " | " << fixed(r.structureRmse, 4) << " | "
              << fixed(r.mappingVoxels, 3) << " | " << fixed(r.samplesPerPixel, 1) << " |\n";
    }
    // Samples per pixel side by side: how much the noisy cases' tissue
    // everywhere (and a real scanner's noise) costs the skipping.
    std::ostringstream perCase;
    perCase << "## Samples per pixel by case\n\n"
            << "| case | size | plain, step 0.5 | all effects, step 0.5 | all effects / plain |\n"
            << "|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        if (r.group != PlainStep || r.config != "step 0.5") continue;
        for (const Row& e : rows)
            if (e.caseName == r.caseName && e.size == r.size && e.group == EffectsStep && e.config == "step 0.5")
                perCase << "| " << r.caseName << " | " << r.size << " | " << fixed(r.samplesPerPixel, 1) << " | "
                        << fixed(e.samplesPerPixel, 1) << " | " << fixed(e.samplesPerPixel / r.samplesPerPixel, 1)
                        << "x |\n";
    }
    perCase << "\n";
    std::ofstream md(std::filesystem::path(outDir) / "report.md");
    md << "# Renderer: speed against error\n\n"
       << "GL renderer: **" << renderer << "**. Median of " << frames
       << " frames of a camera orbiting 3 degrees per frame about the patient's superior axis (the effect LUTs are "
          "rebuilt every frame, as viewpoint attenuation needs); errors of the first frame against the CPU reference "
          "(double precision, step "
       << referenceStep
       << " voxel, exact effects), over RGB of the 8-bit image. Scene: bone and contrast-filled "
          "vessels (colour window 400/1000 HU, opacity 300/300 HU); all effects = bifocal mapping (x2.5) around the "
          "aneurysm, viewpoint attenuation (power 8) and highlighting. Mapping error: largest distance, in voxels, "
          "between the point the LUT samples (8-bit subtexel filtering) and the exact one. Structure RMSE: the "
          "error after a 5 x 5 box filter, its mean removed (rings and bands; not pixel noise). Every row but "
          "\"without the ray start jitter\" jitters, and so does the reference.\n\n"
       << "Rows are measured round robin (frame f of every row before frame f + 1 of any) so that load on "
          "the shared machine hits all rows alike; the 1-minute load average was "
       << loadBefore << " at the start and " << loadAverage() << " at the end.\n\n"
       << summary.str() << perCase.str() << "## All rows\n\n"
       << table.str();
}

// A phantom (tiny, small, full, or noisy: full on the couch with a CTA's
// noise), or the folder of a case (volfocus-import makes one of
// ../shared/data/dicom/phantom-tilt).
struct BenchCase {
    std::optional<CtaPhantom> phantom;
    std::optional<LoadedCase> loaded;
    FocusRegion focus;
    std::string shortName, title;

    const Volume& volume() const { return phantom ? phantom->volume : loaded->volume; }
};

void loadBenchCase(const std::string& caseName, BenchCase& c) {
    if (parseCtaPhantomSize(caseName).ok()) {
        c.phantom = orFail(makeCtaPhantom(ctaPhantomParams(*parseCtaPhantomSize(caseName))));
        c.focus = c.phantom->defaultFocus;
    } else {
        c.loaded = orFail(loadCase(caseName));
        c.focus = c.loaded->summary.info.defaultFocus.value_or(
            FocusRegion{0.5 * c.loaded->volume.geometry().extentMm(), glm::dvec3(15.0)});
    }
    c.shortName = std::filesystem::path(caseName).filename().string();
    c.title = c.phantom ? caseName + " phantom" : "case " + c.shortName;
}

// The precomputed gradients' rows draw from a second upload of the case that
// has them; made only when a row asks for it.
std::optional<GpuVolume> uploadWithGradients(const GlInfo& gl, const std::vector<Config>& configs, const Volume& volume,
                                             const std::string& caseTitle, std::ostringstream& summary) {
    std::optional<GpuVolume> gpuWithGradients;
    for (const Config& c : configs) {
        if (c.precomputed && !gpuWithGradients) {
            GpuVolumeOptions options;
            options.precomputedGradients = true;
            const auto t0 = std::chrono::steady_clock::now();
            gpuWithGradients = orFail(GpuVolume::create(gl, volume, options));
            summary << "Upload with precomputed gradients of " << caseTitle << ": "
                    << fixed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
                             0)
                    << " ms (packGradients and the RGB16F texture of "
                    << fixed(static_cast<double>(volume.geometry().voxelCount()) * 6.0 / 1048576.0, 0) << " MB).\n\n";
        }
    }
    return gpuWithGradients;
}

// What the empty space map costs: its ranges once per case (at
// GpuVolume::create), its distances and the sub-blocks' leap codes at every
// transfer function change.
void measureEmptySpaceMap(const Volume& volume, const std::string& caseTitle, std::ostringstream& summary) {
    std::vector<double> rangesMs, distancesMs;
    EmptySpaceRanges ranges;
    for (int i = 0; i < 5; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        ranges = computeEmptySpaceRanges(volume);
        rangesMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::vector<std::uint8_t> codes;  // reused, as GpuVolume does
    for (int i = 0; i < 5; ++i) {
        const auto t1 = std::chrono::steady_clock::now();
        const EmptySpaceMap map = buildEmptySpaceMap(ranges.blocks, 150.0 + 10.0 * i);
        subBlockLeapCodes(map, ranges.subBlocks, codes);
        distancesMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    }
    const auto dims = [](glm::ivec3 v) {
        return std::to_string(v.x) + " x " + std::to_string(v.y) + " x " + std::to_string(v.z);
    };
    summary << "Empty space map of " << caseTitle << ": " << dims(ranges.blocks.blocks) << " blocks of "
            << dims(ranges.blocks.blockVoxels) << " voxels, " << dims(ranges.subBlocks.blocks) << " sub-blocks of "
            << dims(ranges.subBlocks.blockVoxels) << "; ranges " << fixed(median(rangesMs), 1)
            << " ms once per case, distances and leap codes " << fixed(median(distancesMs), 1)
            << " ms per transfer function change (medians of 5).\n\n";
}

// One case at one size: every row's first frame against its reference, then
// the rows' frames round robin, the Pareto plot and the case's summary.
class SizeBench {
public:
    SizeBench(const Options& o, const std::vector<Config>& configs, const BenchCase& bench, GpuVolume& gpu,
              std::optional<GpuVolume>& gpuWithGradients, VolumeRenderer& vr, const std::string& size,
              const std::string& glRenderer, Report& report);
    void run();

private:
    VolumeRenderParams paramsFor(const Config& c, int frame) const;
    const RgbaImage& referenceFor(const Config& c);
    void draw(std::size_t index, int frame, bool countSamples = false);
    void measureFirstFrames();
    void timeRoundRobin();
    bench::PlotRanges plotPareto();
    const Row* rowOf(Group gr, const std::string& name) const;
    const Image& frameOf(Group gr, const std::string& name) const;
    void summarizeSpeed();
    void summarizeEqualError();
    void summarizeSkipping();
    void summarizeJitterAndPlot(const bench::PlotRanges& ranges);

    const std::vector<Config>& configs;
    const Volume& volume;
    const VolumeGeometry& g;
    const FocusRegion& focusRegion;
    const std::string& shortName;
    const std::string& caseTitle;
    GpuVolume& gpu;
    std::optional<GpuVolume>& gpuWithGradients;
    VolumeRenderer& vr;
    const std::string size, label, glRenderer, outDir;
    const int width, height, frames;
    const double referenceStep;
    std::vector<Row>& rows;
    std::ostringstream& summary;
    Camera camera0;
    FocusContextParams fp, neutral, mipEffects;
    // One reference per scene kind, for frame 0.
    std::map<int, RgbaImage> references;
    RenderTarget target;
    std::vector<RenderTarget> smallTargets;
    std::map<std::string, Image> firstFrames;
    std::vector<bench::PlotPoint> points;
};

// Of a --sizes entry, which parseOptions has checked.
int widthOf(const std::string& size) {
    return *parseWholeNumber<int>(std::string_view(size).substr(0, size.find('x')));
}
int heightOf(const std::string& size) {
    return *parseWholeNumber<int>(std::string_view(size).substr(size.find('x') + 1));
}

SizeBench::SizeBench(const Options& o, const std::vector<Config>& configs_, const BenchCase& bench, GpuVolume& gpu_,
                     std::optional<GpuVolume>& gpuWithGradients_, VolumeRenderer& vr_, const std::string& size_,
                     const std::string& glRenderer_, Report& report)
    : configs(configs_), volume(bench.volume()), g(volume.geometry()), focusRegion(bench.focus),
      shortName(bench.shortName), caseTitle(bench.title), gpu(gpu_), gpuWithGradients(gpuWithGradients_), vr(vr_),
      size(size_), label(bench.shortName + "-" + size_), glRenderer(glRenderer_), outDir(o.outDir),
      width(widthOf(size_)), height(heightOf(size_)), frames(o.frames), referenceStep(o.referenceStep),
      rows(report.rows), summary(report.summary), camera0(zoom(frameVolume(g, Projection::Perspective), 1.3)),
      target(orFail(RenderTarget::create(width, height))) {
    fp.mapping.kind = MappingKind::Bifocal;
    fp.attenuation.mode = AttenuationMode::Viewpoint;
    fp.highlight.enabled = true;
    mipEffects.mapping.kind = MappingKind::Bifocal;
    for (const Config& c : configs) {
        smallTargets.push_back(
            orFail(RenderTarget::create(std::max(1, width / c.divisor), std::max(1, height / c.divisor))));
    }
}

void SizeBench::run() {
    measureFirstFrames();
    timeRoundRobin();
    const bench::PlotRanges ranges = plotPareto();
    summarizeSpeed();
    summarizeEqualError();
    summarizeSkipping();
    summarizeJitterAndPlot(ranges);
}

VolumeRenderParams SizeBench::paramsFor(const Config& c, int frame) const {
    VolumeRenderParams p;
    p.camera = orbit(camera0, {0.0, 0.0, 1.0}, frame * 3.0 * kPi / 180.0);
    p.transfer = {{400.0, 1000.0}, {300.0, 300.0}};
    if (c.effects || c.mip) {
        const FocusContextParams& chosen = c.mip ? mipEffects : (c.neutral ? neutral : fp);
        p.effects = orFail(focusContextForCamera(g, focusRegion, chosen, p.camera));
    }
    p.raycast.mode = c.mip ? CompositeMode::Mip : CompositeMode::Composite;
    p.raycast.stepVoxels = c.step;
    p.raycast.adaptiveStep = c.adaptive;
    p.raycast.jitter = c.jitter;
    if (c.shaded) p.lighting = Lighting{};
    return p;
}

const RgbaImage& SizeBench::referenceFor(const Config& c) {
    const int key = (c.mip ? 2 : (c.effects && !c.neutral ? 1 : 0)) + (c.shaded ? 10 : 0);
    auto it = references.find(key);
    if (it != references.end()) return it->second;
    const auto start = std::chrono::steady_clock::now();
    VolumeRenderParams referenceParams = paramsFor(c, 0);
    referenceParams.raycast.jitter = true;  // one reference for rows with and without
    RgbaImage r = orFail(renderReferenceVolume(volume, referenceParams, width, height, {referenceStep}));
    std::cout << "  reference " << key << ": "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s" << std::endl;
    orFail(writePng(std::filesystem::path(outDir) / format("{}-reference-{}.png", label, key), toImage(r)));
    return references.emplace(key, std::move(r)).first->second;
}

// Round robin: every configuration renders frame f before any renders frame
// f + 1, so a load change on the machine (two cores, shared) hits all rows
// alike and the ratios stay fair.
void SizeBench::draw(std::size_t index, int frame, bool countSamples) {
    const Config& c = configs[index];
    GpuVolume& drawn = c.precomputed ? *gpuWithGradients : gpu;
    orFail(drawn.setEffectLutFormat(c.lutFormat, c.lutSize));
    GpuRaycastOptions options;
    options.emptySpaceSkipping = c.skipping;
    options.blockLeaping = c.leaping;
    options.limitShader = c.limit;
    options.directEffects = c.direct;
    options.effectSupportSkipping = c.supportSkipping;
    options.displayedBlockGrid = c.displayedGrid;
    options.countSamples = countSamples;
    const RenderTarget& into = c.divisor > 1 ? smallTargets[index] : target;
    orFail(vr.render(drawn, paramsFor(c, frame), into, options));
    if (c.divisor > 1 && !countSamples) orFail(smallTargets[index].blitTo(target));
    glFinish();
}

void SizeBench::measureFirstFrames() {
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        draw(i, 0);  // compiles the program, warms the caches
        Image first = orFail(target.read());
        Row row{shortName, size, c.group, c.name};
        if (!c.limit) {
            const ImageError e = orFail(compareImages(toRgbaImage(first), referenceFor(c)));
            row.rmse = e.rmse;
            row.maxAbs = e.maxAbs;
            row.psnr = e.psnr;
            row.structureRmse = e.structureRmse;
        }
        if (c.effects && !c.limit && !c.neutral && !c.direct) {
            const VolumeRenderParams p0 = paramsFor(c, 0);
            const EffectLut lut = orFail(buildEffectLut(*p0.effects, c.lutSize, c.lutFormat));
            row.mappingVoxels = mappingErrorVoxels(*p0.effects, lut, g.dimensions);
        }
        if (!c.limit) {
            draw(i, 0, true);
            const RenderTarget& counted = c.divisor > 1 ? smallTargets[i] : target;
            row.samplesPerPixel = static_cast<double>(samplesPerImage(orFail(counted.read()))) /
                                  (static_cast<double>(counted.width()) * counted.height());
        }
        firstFrames.emplace(format("{}/{}", static_cast<int>(c.group), c.name), std::move(first));
        rows.push_back(row);
    }
}

void SizeBench::timeRoundRobin() {
    std::vector<std::vector<double>> times(configs.size());
    std::vector<std::vector<double>> cpuTimes(configs.size());
    for (int f = 0; f < frames; ++f) {
        for (std::size_t i = 0; i < configs.size(); ++i) {
            const auto start = std::chrono::steady_clock::now();
            const double cpuStart = processCpuMs();
            draw(i, f);
            times[i].push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
            cpuTimes[i].push_back(processCpuMs() - cpuStart);
        }
        std::cout << "  frame " << f + 1 << " of " << frames << " done" << std::endl;
    }
    for (std::size_t i = 0; i < configs.size(); ++i) {
        Row& row = rows[rows.size() - configs.size() + i];
        row.ms = median(times[i]);
        row.cpuMs = median(cpuTimes[i]);
        if (!configs[i].limit) points.push_back({row.ms, row.rmse, configs[i].group});
        std::cout << "  " << kGroupNames[row.group] << " / " << row.config << ": " << fixed(row.ms, 1) << " ms (CPU "
                  << fixed(row.cpuMs, 1) << " ms), PSNR " << fixed(row.psnr, 1) << " dB" << std::endl;
    }
}

bench::PlotRanges SizeBench::plotPareto() {
    const bench::ParetoPlot plot =
        bench::paretoPlot(points,
                          {caseTitle + ", " + size + ", " + glRenderer,
                           std::vector<std::string>(std::begin(kGroupNames), std::end(kGroupNames))},
                          960, 480);
    if (!plot.labelled) {
        std::cerr << "The Pareto plot has no labels: the font " << bench::kPlotFont << " cannot be opened.\n";
    }
    orFail(writePng(std::filesystem::path(outDir) / ("pareto-" + label + ".png"), plot.image));
    return plot.ranges;
}

const Row* SizeBench::rowOf(Group gr, const std::string& name) const {
    for (const Row& r : rows)
        if (r.caseName == shortName && r.size == size && r.group == gr && r.config == name) return &r;
    return nullptr;  // left out by --groups
}

const Image& SizeBench::frameOf(Group gr, const std::string& name) const {
    return firstFrames.at(format("{}/{}", static_cast<int>(gr), name));
}

// The effects' overheads over the plain renderer, shading's, and the
// interaction level's speed-up.
void SizeBench::summarizeSpeed() {
    const Row* plain = rowOf(PlainStep, "step 0.5");
    const Row* full = rowOf(EffectsStep, "step 0.5");
    // The kiosk's own level (core/SceneSetup.h), one of the rows.
    const QualityLevel moving = qualityLevel(Quality::Interactive);
    const std::string movingName = format("1/{} pixels, step {}", moving.pixelDivisor, moving.stepVoxels);
    const Row* interactive = rowOf(Interaction, movingName);
    const Row* neutralRow = rowOf(Neutral, "step 0.5");
    summary << "### " << caseTitle << " (" << g.dimensions.x << " x " << g.dimensions.y << " x " << g.dimensions.z
            << "), " << size << "\n\n"
            << "| measure | value | target |\n|---|---|---|\n";
    if (full && plain) {
        const double overhead = full->ms / plain->ms - 1.0;
        summary << "| all effects over the plain renderer, step 0.5 (more samples: attenuation opens the skull) | "
                << fixed(100.0 * overhead, 1) << " % | <= 5 % " << (overhead <= 0.05 ? "(met)" : "(not met)") << " |\n";
    }
    // Wall and CPU time; on the shared machine the CPU time is the steadier.
    auto overheadOf = [&](const Row& r) {
        const double cpu = r.cpuMs / plain->cpuMs - 1.0;
        return format("{} % (wall {} %) | <= 5 % {}", fixed(100.0 * cpu, 1), fixed(100.0 * (r.ms / plain->ms - 1.0), 1),
                      cpu <= 0.05 ? "(met)" : "(not met)");
    };
    // Shading at equal samples: the shaded row against the unshaded
    // one of the same group and step.
    for (const auto& [unshadedGroup, unshadedName, shadedName] :
         {std::tuple{PlainStep, "step 0.5", "plain, step 0.5, shaded"},
          std::tuple{EffectsStep, "step 0.5", "all effects, step 0.5, shaded"},
          std::tuple{PlainStep, "step 1", "plain, step 1, shaded"},
          std::tuple{EffectsStep, "step 1", "all effects, step 1, shaded"},
          std::tuple{PlainStep, "step 0.5", "plain, step 0.5, shaded, precomputed gradients"},
          std::tuple{EffectsStep, "step 0.5", "all effects, step 0.5, shaded, precomputed gradients"}}) {
        const Row* off = rowOf(unshadedGroup, unshadedName);
        const Row* on = rowOf(Shading, shadedName);
        if (!off || !on) continue;
        const double ratio = on->cpuMs / off->cpuMs;
        summary << "| shaded over unshaded, " << shadedName << " (CPU time; samples per pixel "
                << fixed(on->samplesPerPixel, 1) << " and " << fixed(off->samplesPerPixel, 1) << ") | "
                << fixed(ratio, 2) << "x (wall " << fixed(on->ms / off->ms, 2) << "x) | <= 1.25x "
                << (ratio <= 1.25 ? "(met)" : "(not met)") << " |\n";
    }
    if (neutralRow && plain) {
        summary << "| effects path with neutral parameters over the plain renderer (equal samples), CPU time | "
                << overheadOf(*neutralRow) << " |\n";
    }
    if (const Row* forced = rowOf(Neutral, "step 0.5, LUTs read at every sample"); forced && plain) {
        summary << "| the same with the three LUTs read at every sample (the cost of evaluating the effects) | "
                << overheadOf(*forced) << " |\n";
    }
    if (full && interactive) {
        const double speedup = full->ms / interactive->ms;
        summary << "| interaction level (" << movingName << ") speed-up over full quality | " << fixed(speedup, 2)
                << "x at " << fixed(interactive->psnr, 1) << " dB | >= 5x at >= 30 dB "
                << (speedup >= 5.0 && interactive->psnr >= 30.0 ? "(met)" : "(not met)") << " |\n";
    }
    if (full) {
        summary << "| full quality (step 0.5, all effects) PSNR | " << fixed(full->psnr, 1) << " dB | >= 40 dB "
                << (full->psnr >= 40.0 ? "(met)" : "(not met)") << " |\n";
    }
}

// The target read at equal error: a step finer than the plain
// renderer's may be what the effects need for its PSNR.
void SizeBench::summarizeEqualError() {
    const Row* plain = rowOf(PlainStep, "step 0.5");
    if (plain) {
        const Row* best = nullptr;
        for (const Row& r : rows)
            if (r.caseName == shortName && r.size == size && r.group == EffectsStep && r.psnr >= plain->psnr &&
                (!best || r.cpuMs < best->cpuMs))
                best = &r;
        summary << "| all effects at equal PSNR: the fastest all-effects row at least as good as the plain "
                   "renderer at step 0.5 ("
                << fixed(plain->psnr, 1) << " dB, " << fixed(plain->samplesPerPixel, 1)
                << " samples per pixel), CPU time over the plain renderer's | ";
        if (best) {
            const double ratio = best->cpuMs / plain->cpuMs;
            summary << fixed(ratio, 2) << "x (wall " << fixed(best->ms / plain->ms, 2) << "x), " << best->config << ", "
                    << fixed(best->psnr, 1) << " dB, " << fixed(best->samplesPerPixel, 1)
                    << " samples per pixel | <= 1.5x " << (ratio <= 1.5 ? "(met)" : "(not met)") << " |\n";
        } else {
            summary << "no all-effects step of this run reaches it | <= 1.5x (not met) |\n";
        }
    }
}

void SizeBench::summarizeSkipping() {
    const Row* full = rowOf(EffectsStep, "step 0.5");
    const Row* limit = rowOf(Limit, "limit, step 0.5");
    // Empty space skipping, CPU time against the same renderer without it
    // (and with the occupied box only, where there is such a row).
    auto skippingLine = [&](const char* what, Group withGroup, const char* withName, const char* boxName,
                            Group offGroup, const char* offName) {
        const Row* with = rowOf(withGroup, withName);
        const Row* box = rowOf(Switches, boxName);
        const Row* off = rowOf(offGroup, offName);
        if (!with || !off) return;
        const ImageError change =
            orFail(compareImages(toRgbaImage(frameOf(withGroup, withName)), toRgbaImage(frameOf(offGroup, offName))));
        summary << "| empty space skipping, " << what << ": CPU time with / without (occupied box only) | "
                << fixed(with->cpuMs / off->cpuMs, 2) << " (" << (box ? fixed(box->cpuMs / off->cpuMs, 2) : "-")
                << "), samples per pixel " << fixed(off->samplesPerPixel, 1) << " -> "
                << fixed(with->samplesPerPixel, 1) << ", largest pixel change " << fixed(change.maxAbs * 255.0, 1)
                << "/255 | pays for itself, <= 1/255 "
                << (with->cpuMs < off->cpuMs && change.maxAbs <= 1.0 / 255.0 + 1e-9 ? "(met)" : "(not met)") << " |\n";
    };
    skippingLine("plain, step 0.5", PlainStep, "step 0.5", "plain, occupied box only", Switches,
                 "plain, no empty space skipping");
    skippingLine("all effects, step 0.5", EffectsStep, "step 0.5", "occupied box only, no leaps inside it", Switches,
                 "no empty space skipping");
    skippingLine("MIP with bifocal mapping, step 0.5", Mip, "MIP step 0.5", "", Mip,
                 "MIP step 0.5, no empty space skipping");
    if (const Row* speedBound = rowOf(Switches, "leaps by the speed bound"); speedBound && full) {
        const ImageError change = orFail(compareImages(toRgbaImage(frameOf(EffectsStep, "step 0.5")),
                                                       toRgbaImage(frameOf(Switches, "leaps by the speed bound"))));
        summary << "| leaps through the mapping on the displayed block grid, all effects, step 0.5: CPU time "
                   "against the leaps by the speed bound | "
                << fixed(full->cpuMs / speedBound->cpuMs, 2) << ", samples per pixel "
                << fixed(speedBound->samplesPerPixel, 1) << " -> " << fixed(full->samplesPerPixel, 1)
                << ", largest pixel change " << fixed(change.maxAbs * 255.0, 1) << "/255 | <= 1/255 "
                << (change.maxAbs <= 1.0 / 255.0 + 1e-9 ? "(met)" : "(not met)") << " |\n";
    }
    if (full && limit) {
        summary << "| full quality against the limit shader | " << fixed(full->ms / limit->ms, 2)
                << "x the time of fetching the volume only | - |\n";
    }
}

void SizeBench::summarizeJitterAndPlot(const bench::PlotRanges& ranges) {
    for (const auto& [gr, withJitter, without] :
         {std::tuple{PlainStep, "step 0.5", "plain, step 0.5"}, std::tuple{PlainStep, "step 1", "plain, step 1"},
          std::tuple{EffectsStep, "step 0.5", "all effects, step 0.5"},
          std::tuple{EffectsStep, "step 1", "all effects, step 1"}}) {
        const Row* on = rowOf(gr, withJitter);
        const Row* off = rowOf(NoJitter, without);
        if (!on || !off) continue;
        summary << "| ray start jitter, " << without << ": PSNR / structure RMSE without -> with | "
                << fixed(off->psnr, 1) << " -> " << fixed(on->psnr, 1) << " dB, " << fixed(off->structureRmse, 4)
                << " -> " << fixed(on->structureRmse, 4) << " (" << fixed(on->cpuMs / off->cpuMs, 2)
                << "x the CPU time) | PSNR kept |\n";
    }
    summary << "\n"
            << "Pareto plot: `pareto-" << label << ".png`, x = ms per frame from " << ranges.msMin << " to "
            << ranges.msMax << " (log), y = RMSE from " << ranges.errorMin << " to " << ranges.errorMax
            << " (log); the grey line is the Pareto front. Colours:";
    for (int gr = 0; gr < GroupCount; ++gr) summary << " " << bench::groupColour(gr) << " " << kGroupNames[gr] << ";";
    summary << "\n\n";
}

void benchCase(const Options& o, const GlInfo& gl, const std::vector<Config>& configs, const std::string& caseName,
               Report& report) {
    BenchCase bench;
    loadBenchCase(caseName, bench);
    const Volume& volume = bench.volume();
    const VolumeGeometry& g = volume.geometry();
    GpuVolume gpu = orFail(GpuVolume::create(gl, volume));
    std::optional<GpuVolume> gpuWithGradients = uploadWithGradients(gl, configs, volume, bench.title, report.summary);
    measureEmptySpaceMap(volume, bench.title, report.summary);
    VolumeRenderer vr = orFail(VolumeRenderer::create());
    for (const std::string& size : split(o.sizes, ',')) {
        std::cout << "case " << caseName << " (" << g.dimensions.x << "x" << g.dimensions.y << "x" << g.dimensions.z
                  << "), " << size << "\n";
        SizeBench(o, configs, bench, gpu, gpuWithGradients, vr, size, gl.renderer, report).run();
        report.write();
    }
}

}  // namespace

int main(int argc, char** argv) {
    reportFailuresAs(kProgram);
    CommandLine line(argc, argv);
    const Result<Options> parsed = parseOptions(line);
    if (!parsed) return usageError(kProgram, parsed.error().message, kUsage);
    const Options& o = *parsed;
    if (o.help) {
        std::cout << kUsage;
        return 0;
    }
    std::filesystem::create_directories(o.outDir);
    EglContext context = orFail(EglContext::createFromEnvironment());
    const std::string renderer = context.info().renderer + " (" + context.info().version + ")";
    std::cout << "GL renderer: " << renderer << "\n";
    Report report{o, renderer, loadAverage(), {}, {}};
    const std::vector<Config> configs = chosenConfigs(context.info(), o.groups);
    for (const std::string& caseName : split(o.cases, ',')) benchCase(o, context.info(), configs, caseName, report);
    report.write();
    std::cout << "wrote " << o.outDir << "/report.md, results.csv and the Pareto plots\n";
    return 0;
}
