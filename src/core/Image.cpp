#include "core/Image.h"

#include "core/Format.h"

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace volfocus {

Image Image::blank(int width, int height, int channels) {
    Image image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.pixels.assign(
        static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels), 0);
    return image;
}

RgbaImage toRgbaImage(const Image& image) {
    RgbaImage out{
        image.width, image.height,
        std::vector<glm::dvec4>(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height))};
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t* row = image.row(y);
        for (int x = 0; x < image.width; ++x) {
            glm::dvec4 p(0.0, 0.0, 0.0, 1.0);
            for (int c = 0; c < image.channels && c < 4; ++c) {
                p[c] = row[static_cast<std::size_t>(x * image.channels + c)] / 255.0;
            }
            if (image.channels < 3) p = glm::dvec4(p.r, p.r, p.r, image.channels == 2 ? p.g : 1.0);
            out.at(x, y) = p;
        }
    }
    return out;
}

Image toImage(const RgbaImage& image) {
    Image out = Image::blank(image.width, image.height, 4);
    for (int y = 0; y < image.height; ++y) {
        std::uint8_t* row = out.row(y);
        for (int x = 0; x < image.width; ++x) {
            for (int c = 0; c < 4; ++c) {
                const double v = std::clamp(image.at(x, y)[c], 0.0, 1.0);
                row[static_cast<std::size_t>(x * 4 + c)] = static_cast<std::uint8_t>(std::lround(v * 255.0));
            }
        }
    }
    return out;
}

Result<ImageError> compareImages(const RgbaImage& actual, const RgbaImage& reference) {
    if (actual.width != reference.width || actual.height != reference.height) {
        return Error{format("The image is {} x {} pixels but its reference is {} x {}.", actual.width, actual.height,
                            reference.width, reference.height)};
    }
    ImageError e;
    double sum = 0.0;
    const std::size_t w = static_cast<std::size_t>(actual.width);
    std::vector<glm::dvec3> signedDiff(w * static_cast<std::size_t>(actual.height));
    for (int y = 0; y < actual.height; ++y) {
        for (int x = 0; x < actual.width; ++x) {
            for (int c = 0; c < 3; ++c) {
                const double shown = std::round(std::clamp(reference.at(x, y)[c], 0.0, 1.0) * 255.0) / 255.0;
                const double d = actual.at(x, y)[c] - shown;
                signedDiff[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)][c] = d;
                const double diff = std::abs(d);
                sum += diff * diff;
                if (diff > e.maxAbs) {
                    e.maxAbs = diff;
                    e.worstPixel = {x, y};
                }
            }
        }
    }
    const double count = 3.0 * actual.width * actual.height;
    e.rmse = count > 0.0 ? std::sqrt(sum / count) : 0.0;
    glm::dvec3 meanDiff(0.0);
    for (const glm::dvec3& d : signedDiff) meanDiff += d;
    meanDiff /= static_cast<double>(std::max<std::size_t>(signedDiff.size(), 1));
    e.meanDiff = (meanDiff.x + meanDiff.y + meanDiff.z) / 3.0;
    double lowSum = 0.0;
    for (int y = 0; y < actual.height; ++y) {
        for (int x = 0; x < actual.width; ++x) {
            glm::dvec3 mean(0.0);
            int n = 0;
            for (int v = std::max(0, y - 2); v <= std::min(actual.height - 1, y + 2); ++v) {
                for (int u = std::max(0, x - 2); u <= std::min(actual.width - 1, x + 2); ++u, ++n) {
                    mean += signedDiff[static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u)];
                }
            }
            mean = mean / static_cast<double>(n) - meanDiff;
            lowSum += glm::dot(mean, mean);
        }
    }
    e.structureRmse = count > 0.0 ? std::sqrt(lowSum / count) : 0.0;
    e.psnr = e.rmse > 0.0 ? 20.0 * std::log10(1.0 / e.rmse) : std::numeric_limits<double>::infinity();
    return e;
}

}  // namespace volfocus
