#include "ParetoPlot.h"

#include <SDL_ttf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

namespace volfocus::bench {

namespace {
constexpr unsigned char kColours[][3] = {{230, 25, 75},  {60, 180, 75},  {0, 130, 200}, {245, 130, 48}, {145, 30, 180},
                                         {70, 240, 240}, {240, 50, 230}, {128, 128, 0}, {0, 0, 0}};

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

// SDL_ttf for the plot's text, closed with it.
class PlotFont {
public:
    explicit PlotFont(int px) {
        if (TTF_Init() != 0) return;
        initialised_ = true;
        font_ = TTF_OpenFont(kPlotFont, px);
    }
    ~PlotFont() {
        if (font_) TTF_CloseFont(font_);
        if (initialised_) TTF_Quit();
    }
    PlotFont(const PlotFont&) = delete;
    PlotFont& operator=(const PlotFont&) = delete;

    bool ok() const { return font_ != nullptr; }

    int width(const std::string& text) const {
        int w = 0, h = 0;
        if (font_ && TTF_SizeUTF8(font_, text.c_str(), &w, &h) != 0) w = 0;
        return w;
    }

    // Draws `text` in black with its top-left corner at (x, y), or, with
    // alignRight, its top-right corner; returns its width in pixels.
    int draw(Image& image, int x, int y, const std::string& text, bool alignRight = false) const {
        if (!font_ || text.empty()) return 0;
        SDL_Surface* s = TTF_RenderUTF8_Blended(font_, text.c_str(), SDL_Color{0, 0, 0, 255});
        if (!s) return 0;
        std::unique_ptr<SDL_Surface, decltype(&SDL_FreeSurface)> surface(s, SDL_FreeSurface);
        if (alignRight) x -= s->w;
        SDL_LockSurface(s);
        for (int sy = 0; sy < s->h; ++sy) {
            const auto* row = reinterpret_cast<const Uint32*>(static_cast<const Uint8*>(s->pixels) + sy * s->pitch);
            for (int sx = 0; sx < s->w; ++sx) {
                Uint8 r, g, b, a;
                SDL_GetRGBA(row[sx], s->format, &r, &g, &b, &a);
                const int px = x + sx, py = y + sy;
                if (a == 0 || px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
                unsigned char* p = image.row(py) + px * 3;
                const Uint8 ink[3] = {r, g, b};
                for (int c = 0; c < 3; ++c) p[c] = static_cast<unsigned char>((p[c] * (255 - a) + ink[c] * a) / 255);
            }
        }
        SDL_UnlockSurface(s);
        return s->w;
    }

private:
    bool initialised_ = false;
    TTF_Font* font_ = nullptr;
};

std::string decade(double v) {
    std::ostringstream text;
    text << v;
    return text.str();
}
}  // namespace

std::string groupColour(int group) {
    const auto& c = kColours[static_cast<std::size_t>(group) % std::size(kColours)];
    char text[8];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", c[0], c[1], c[2]);
    return text;
}

ParetoPlot paretoPlot(const std::vector<PlotPoint>& points, const PlotLabels& labels, int width, int height) {
    ParetoPlot plot;
    Image& image = plot.image;
    PlotRanges& ranges = plot.ranges;
    image = Image::blank(width, height, 3);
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
    const PlotFont font(13);
    plot.labelled = font.ok();
    // The legend takes what its longest name needs on the right.
    int legendWidth = 0;
    for (const std::string& name : labels.groupNames) legendWidth = std::max(legendWidth, font.width(name));
    const int left = 70, right = width - std::max(legendWidth, 120) - 50, top = 40, bottom = height - 50;
    auto px = [&](double ms) {
        const double t = std::log10(ms / ranges.msMin) / std::log10(ranges.msMax / ranges.msMin);
        return static_cast<int>(std::lround(left + t * (right - left)));
    };
    auto py = [&](double e) {
        const double t =
            std::log10(std::max(e, 1e-5) / ranges.errorMin) / std::log10(ranges.errorMax / ranges.errorMin);
        return static_cast<int>(std::lround(bottom - t * (bottom - top)));
    };
    const unsigned char grid[3] = {220, 220, 220}, axis[3] = {0, 0, 0};
    for (double d = ranges.msMin; d <= ranges.msMax * 1.0001; d *= 10.0) {
        line(image, px(d), top, px(d), bottom, grid);
        const std::string text = decade(d);
        font.draw(image, px(d) - 4 * static_cast<int>(text.size()), bottom + 6, text);
    }
    for (double d = ranges.errorMin; d <= ranges.errorMax * 1.0001; d *= 10.0) {
        line(image, left, py(d), right, py(d), grid);
        font.draw(image, left - 6, py(d) - 8, decade(d), true);
    }
    line(image, left, bottom, right, bottom, axis);
    line(image, left, top, left, bottom, axis);
    font.draw(image, left, 8, labels.title);
    font.draw(image, left, top - 18, "RMSE against the CPU reference (log)");
    font.draw(image, left, bottom + 26, "median ms per frame (log)");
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
    auto square = [&](int x, int y, int group) {
        const auto& c = kColours[static_cast<std::size_t>(group) % std::size(kColours)];
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) put(image, x + dx, y + dy, c);
    };
    for (const PlotPoint& p : points) square(px(p.ms), py(p.error), p.group);
    // Legend: the groups that have points, then the front.
    int y = top + 6;
    const int legendX = right + 24;
    for (std::size_t g = 0; g < labels.groupNames.size(); ++g) {
        if (std::none_of(points.begin(), points.end(), [&](const PlotPoint& p) { return p.group == int(g); })) continue;
        square(legendX, y, static_cast<int>(g));
        font.draw(image, legendX + 10, y - 8, labels.groupNames[g]);
        y += 20;
    }
    line(image, legendX - 4, y, legendX + 4, y, frontColour);
    font.draw(image, legendX + 10, y - 8, "Pareto front");
    return plot;
}

}  // namespace volfocus::bench
