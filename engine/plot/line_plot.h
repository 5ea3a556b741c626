#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/image.h"
#include "engine/plot/canvas.h"

namespace fluid {

// One data set of a plot: a polyline, markers at its points, or both.
struct PlotSeries {
    std::string label;  // legend text; empty = not in the legend
    std::vector<double> x, y;
    Rgb8 color;
    bool line = true;
    bool dashed = false;
    std::optional<MarkerShape> marker;  // none: no markers
};

enum class LegendCorner { TopLeft, TopRight, BottomLeft, BottomRight };

// An x–y chart: axes with ticks and tick labels, axis titles, a title and a legend.
struct PlotSpec {
    std::string title;
    std::string xLabel;
    std::string yLabel;
    bool logX = false;  // log axes drop points ≤ 0
    bool logY = false;
    // Where the legend goes: this corner, or another where its box hides fewer data points.
    LegendCorner legend = LegendCorner::TopLeft;
    std::vector<PlotSeries> series;
    int width = 800;   // px
    int height = 560;  // px
};

// Where the data went: the plot area in pixels (inclusive) and the data range it shows, so a
// caller (and a test) can map a data point to its pixel.
struct PlotLayout {
    int left = 0, top = 0, right = 0, bottom = 0;   // px
    double xMin = 0, xMax = 1, yMin = 0, yMax = 1;  // data units (not logs)
    bool logX = false, logY = false;
    std::vector<double> xTicks, yTicks;  // data units

    double pixelX(double x) const;
    double pixelY(double y) const;
};

// The palette series use by default: blue, orange, green, red, purple, grey.
Rgb8 plotColor(int index);
inline constexpr Rgb8 kPlotBackground{255, 255, 255};
inline constexpr Rgb8 kPlotAxisColor{0, 0, 0};

// Tick positions for [lo, hi]: 1-2-5 steps on a linear axis, decades (with 2 and 5 between
// when the range is under two decades) on a log axis.
std::vector<double> linearTicks(double lo, double hi, int target = 6);
std::vector<double> logTicks(double lo, double hi);
// The tick label: few digits, no trailing zeros ("0.5", "12", "1e-3").
std::string tickLabel(double value, double step);

ImageRgba8 renderPlot(const PlotSpec& spec, PlotLayout* layout = nullptr);
// renderPlot, written as a PNG (atomically; OutputError if the path can't be written).
void writePlotPng(const std::filesystem::path& path, const PlotSpec& spec);

}  // namespace fluid
