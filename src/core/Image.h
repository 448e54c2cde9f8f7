#pragma once
// Images in memory: the 8-bit pictures the GL reads back, PNG files hold and
// tests look at (rows top to bottom, channels interleaved), the linear RGBA
// images the CPU reference renders, and how far one is from the other.

#include "core/Result.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volfocus {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;                  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
    std::vector<std::uint8_t> pixels;  // width * height * channels

    static Image blank(int width, int height, int channels);
    std::uint8_t* row(int y) { return pixels.data() + static_cast<std::size_t>(y) * rowBytes(); }
    const std::uint8_t* row(int y) const { return pixels.data() + static_cast<std::size_t>(y) * rowBytes(); }
    std::size_t rowBytes() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(channels); }
};

// Linear RGBA in [0, 1], row 0 at the top.
struct RgbaImage {
    int width = 0;
    int height = 0;
    std::vector<glm::dvec4> pixels;

    glm::dvec4& at(int x, int y) {
        return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
    }
    const glm::dvec4& at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
    }
};

// 8-bit to linear and back (rounded, clamped); grey and grey + alpha become RGBA.
RgbaImage toRgbaImage(const Image& image);
Image toImage(const RgbaImage& image);

// The error of a displayed image against the reference, over R, G and B of
// the reference rounded to 8 bits as a display would show it.
struct ImageError {
    double rmse = 0.0;    // in units of full scale (1.0)
    double maxAbs = 0.0;  // largest channel difference
    double psnr = 0.0;    // dB, 20 log10(1 / rmse); infinite for identical images
    glm::ivec2 worstPixel{0};
    double meanDiff = 0.0;  // signed mean difference over R, G, B: a uniform offset
    // RMS of the difference less meanDiff after a 5 x 5 box filter: the
    // error of the image's structures (rings, bands, shifted edges) that a
    // viewer sees at a distance, where pixel noise such as the ray start
    // jitter's averages out and a uniform offset is no structure.
    double structureRmse = 0.0;
};

Result<ImageError> compareImages(const RgbaImage& actual, const RgbaImage& reference);

}  // namespace volfocus
