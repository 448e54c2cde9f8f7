#include "ParetoPlot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volfocus::bench {

namespace {
constexpr unsigned char kColours[][3] = {{230, 25, 75},  {60, 180, 75},  {0, 130, 200}, {245, 130, 48},
                                         {145, 30, 180}, {70, 240, 240}, {240, 50, 230}, {128, 128, 0},
                                         {0, 0, 0}};

void put(Image& image, int x, int y, const unsigned char* rgb) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    unsigned char* p = image.row(y) + x * 3;
    p[0] = rgb[0];
    p[1] = rgb[1];
    p[2] = rgb[2];
}

void line(Image& image, int x0, int y0, int x1, int y1, const unsigned char* rgb) {
    const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
    for (int i = 0; i <= steps; ++i) {
        const double t = steps > 0 ? static_cast<double>(i) / steps : 0.0;
        put(image, static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))),
            rgb);
    }
}
} // namespace

std::string groupColour(int group) {
    const auto& c = kColours[static_cast<std::size_t>(group) % std::size(kColours)];
    char text[8];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
    return text;
}

Image paretoPlot(const std::vector<PlotPoint>& points, int width, int height, PlotRanges& ranges) {
    Image image = Image::blank(width, height, 3);
    std::fill(image.pixels.begin(), image.pixels.end(), static_cast<std::uint8_t>(255));
    ranges = {1e30, 0.0, 1e30, 0.0};
    for (const PlotPoint& p : points) {
        ranges.msMin = std::min(ranges.msMin, p.ms);
        ranges.msMax = std::max(ranges.msMax, p.ms);
        const double e = std::max(p.error, 1e-5);
        ranges.errorMin = std::min(ranges.errorMin, e);
        ranges.errorMax = std::max(ranges.errorMax, e);
    }
    // Whole decades on both axes, so gridlines are powers of ten.
    ranges.msMin = std::pow(10.0, std::floor(std::log10(std::max(ranges.msMin, 1e-3))));
    ranges.msMax = std::pow(10.0, std::ceil(std::log10(std::max(ranges.msMax, ranges.msMin * 10.0))));
    ranges.errorMin = std::pow(10.0, std::floor(std::log10(ranges.errorMin)));
    ranges.errorMax = std::pow(10.0, std::ceil(std::log10(std::max(ranges.errorMax, ranges.errorMin * 10.0))));
    const int left = 40, right = width - 20, top = 20, bottom = height - 40;
    auto px = [&](double ms) {
        const double t = std::log10(ms / ranges.msMin) / std::log10(ranges.msMax / ranges.msMin);
        return static_cast<int>(std::lround(left + t * (right - left)));
    };
    auto py = [&](double e) {
        const double t = std::log10(std::max(e, 1e-5) / ranges.errorMin) / std::log10(ranges.errorMax / ranges.errorMin);
        return static_cast<int>(std::lround(bottom - t * (bottom - top)));
    };
    const unsigned char grid[3] = {220, 220, 220}, axis[3] = {0, 0, 0};
    for (double d = ranges.msMin; d <= ranges.msMax * 1.0001; d *= 10.0) line(image, px(d), top, px(d), bottom, grid);
    for (double d = ranges.errorMin; d <= ranges.errorMax * 1.0001; d *= 10.0) line(image, left, py(d), right, py(d), grid);
    line(image, left, bottom, right, bottom, axis);
    line(image, left, top, left, bottom, axis);
    // Pareto front: sorted by time, each point better than all faster ones.
    std::vector<PlotPoint> sorted = points;
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.ms < b.ms; });
    const unsigned char frontColour[3] = {120, 120, 120};
    double best = 1e30;
    int lastX = -1, lastY = -1;
    for (const PlotPoint& p : sorted) {
        if (p.error < best) {
            best = p.error;
            if (lastX >= 0) line(image, lastX, lastY, px(p.ms), py(p.error), frontColour);
            lastX = px(p.ms);
            lastY = py(p.error);
        }
    }
    for (const PlotPoint& p : points) {
        const auto& c = kColours[static_cast<std::size_t>(p.group) % std::size(kColours)];
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) put(image, px(p.ms) + dx, py(p.error) + dy, c);
    }
    return image;
}

} // namespace volfocus::bench
