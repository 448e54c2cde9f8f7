// Speed against error of the 3 x 1D effect LUT (6.8): for each mapping, LUT
// size and storage format, the time to build the three rows and the error of
// the mapping read back through a GPU-style linear filter against the
// analytic inverse, in voxels of a 512-voxel axis.
//
// Prints a markdown table; bench/README.md keeps the results and the reading.
// Times are medians of repeated builds; the "x1024" column is the ratio to the
// 1024-texel float32 build of the same mapping, measured in the same run.

#include "core/EffectLut.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace volfocus;

namespace {

constexpr int kAxisVoxels = 512;
constexpr int kErrorSamples = kAxisVoxels * 64;

struct Scenario {
    const char* name;
    MappingParams mapping;
};

FocusContext makeContext(const MappingParams& mapping) {
    FocusContextParams p;
    p.mapping = mapping;
    p.attenuation = {AttenuationMode::Viewpoint, EffectFunction::Linear, 8.0, 0.0};
    p.highlight = {true, EffectFunction::Quadratic, false, {0, 1, 0}};
    // An aneurysm of 12 mm across in a 230 mm head, off centre.
    NormalizedFocus f;
    f.axis[0] = {0.41, 0.026};
    f.axis[1] = {0.55, 0.026};
    f.axis[2] = {0.35, 0.05};
    return *makeFocusContext(p, f, {-0.3, -1.0, 0.2});
}

double medianBuildMicroseconds(const FocusContext& c, int size, LutFormat format) {
    std::vector<double> times;
    const int repeats = std::max(5, 200000 / size);
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        auto lut = buildEffectLut(c, size, format);
        const auto t1 = std::chrono::steady_clock::now();
        if (!lut) std::abort();
        times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::nth_element(times.begin(), times.begin() + static_cast<long>(times.size() / 2), times.end());
    return times[times.size() / 2];
}

struct Errors {
    double max = 0, mean = 0, max8bit = 0;
};

Errors mappingErrors(const FocusContext& c, const EffectLut& lut) {
    Errors e;
    double sum = 0;
    for (int i = 0; i <= kErrorSamples; ++i) {
        const double x = static_cast<double>(i) / kErrorSamples;
        const double u = lutTextureCoordinate(lut.size, x);
        const double exact = inverseMap(c.axes[0], x);
        const double err = std::abs(x - sampleLut(lut, 0, u).x - exact) * kAxisVoxels;
        const double err8 = std::abs(x - sampleLut(lut, 0, u, 8).x - exact) * kAxisVoxels;
        e.max = std::max(e.max, err);
        e.max8bit = std::max(e.max8bit, err8);
        sum += err;
    }
    e.mean = sum / (kErrorSamples + 1);
    return e;
}

// The alternative to a LUT: the shader evaluates the mapping in highp float.
double directFloatMaxError(const FocusContext& c) {
    double worst = 0;
    for (int i = 0; i <= kErrorSamples; ++i) {
        const auto x = static_cast<float>(static_cast<double>(i) / kErrorSamples);
        const double exact = inverseMap(c.axes[0], static_cast<double>(x));
        worst = std::max(worst, std::abs(static_cast<double>(inverseMap(c.axes[0], x)) - exact));
    }
    return worst * kAxisVoxels;
}

}  // namespace

int main() {
    const Scenario scenarios[] = {
        {"bifocal mag 2.5", {MappingKind::Bifocal, 2.5, 0, 0.25}},
        {"fisheye d 1.5", {MappingKind::Fisheye, 1, 1.5, 0.25}},
        {"lens mag 2.5 trans 0.25", {MappingKind::VolumeLens, 2.5, 0, 0.25}},
    };
    const int sizes[] = {64, 128, 256, 512, 1024, 2048, 4096};
    const LutFormat formats[] = {LutFormat::Float32, LutFormat::Float16, LutFormat::Unorm8};

    std::printf("| mapping | texels | format | build us (median) | x1024 | max err vox | mean err vox | "
                "max err vox, 8-bit filter |\n");
    std::printf("|---|---:|---|---:|---:|---:|---:|---:|\n");
    for (const auto& s : scenarios) {
        const FocusContext c = makeContext(s.mapping);
        const double baseline = medianBuildMicroseconds(c, 1024, LutFormat::Float32);
        std::printf("| %s | direct | float (shader math) | - | - | %.1e | - | - |\n", s.name, directFloatMaxError(c));
        for (int size : sizes) {
            for (LutFormat format : formats) {
                const double us = medianBuildMicroseconds(c, size, format);
                const Errors e = mappingErrors(c, *buildEffectLut(c, size, format));
                std::printf("| %s | %d | %s | %.1f | %.2f | %.4f | %.5f | %.4f |\n", s.name, size, toString(format), us,
                            us / baseline, e.max, e.mean, e.max8bit);
            }
        }
    }
    return 0;
}
