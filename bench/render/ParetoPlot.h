#pragma once
// A scatter plot of milliseconds per frame against error, drawn into an
// image without a plotting library: logarithmic axes, one colour per row
// group, the Pareto front joined by a line. The report's table names the
// colours and the axis ranges.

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

// The colour of group g, as "#rrggbb" for the report's legend.
std::string groupColour(int group);

Image paretoPlot(const std::vector<PlotPoint>& points, int width, int height, PlotRanges& ranges);

} // namespace volfocus::bench
