#pragma once
// A scatter plot of milliseconds per frame against error, drawn into an
// image without a plotting library: logarithmic axes with their decades
// labelled, one colour per row group with a legend, the Pareto front joined
// by a line. Text is set with SDL_ttf in a Debian font (fonts-dejavu-core);
// without the font the plot is drawn unlabelled and says so.

#include "io/PngImage.h"

#include <string>
#include <vector>

namespace volfocus::bench {

struct PlotPoint {
    double ms = 0.0;
    double error = 0.0;  // RMSE, full scale 1
    int group = 0;
};

struct PlotRanges {
    double msMin, msMax, errorMin, errorMax;
};

struct PlotLabels {
    std::string title;                    // e.g. "small phantom, 640x480, llvmpipe"
    std::vector<std::string> groupNames;  // index = PlotPoint::group
};

inline constexpr const char* kPlotFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// The colour of group g, as "#rrggbb" for the report's legend.
std::string groupColour(int group);

struct ParetoPlot {
    Image image;
    PlotRanges ranges{};
    bool labelled = false;  // false: the font could not be opened
};

ParetoPlot paretoPlot(const std::vector<PlotPoint>& points, const PlotLabels& labels, int width, int height);

}  // namespace volfocus::bench
