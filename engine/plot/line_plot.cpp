#include "engine/plot/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "engine/io/png_writer.h"
#include "engine/plot/bitmap_font.h"

namespace fluid {
namespace {

constexpr int kTextScale = 2;   // 10×14 px glyphs: readable at 800 px wide
constexpr int kTickLength = 6;  // px
constexpr Rgb8 kGridColor{225, 225, 225};

double axisValue(double v, bool log) {
    return log ? std::log10(v) : v;
}

struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    bool empty() const { return !(lo <= hi); }
};

bool usable(double v, bool log) {
    return std::isfinite(v) && (!log || v > 0.0);
}

// Data range of one axis over all series, widened so that a single value still has a range.
Range dataRange(const PlotSpec& spec, bool xAxis) {
    const bool log = xAxis ? spec.logX : spec.logY;
    Range range;
    for (const PlotSeries& s : spec.series) {
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
            if (!usable(s.x[i], spec.logX) || !usable(s.y[i], spec.logY)) continue;
            range.add(xAxis ? s.x[i] : s.y[i]);
        }
    }
    if (range.empty()) return log ? Range{1.0, 10.0} : Range{0.0, 1.0};
    if (range.hi == range.lo) {
        if (log) return {range.lo / 2.0, range.hi * 2.0};
        const double pad = range.lo == 0.0 ? 1.0 : std::fabs(range.lo) * 0.1;
        return {range.lo - pad, range.hi + pad};
    }
    return range;
}

double niceStep(double span, int target) {
    const double raw = span / std::max(1, target);
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double m : {1.0, 2.0, 5.0, 10.0})
        if (m * decade >= raw) return m * decade;
    return 10.0 * decade;
}

void drawLegend(Canvas& canvas, const PlotSpec& spec, const PlotLayout& layout) {
    std::vector<const PlotSeries*> entries;
    int widest = 0;
    for (const PlotSeries& s : spec.series) {
        if (s.label.empty()) continue;
        entries.push_back(&s);
        widest = std::max(widest, textWidth(s.label, kTextScale));
    }
    if (entries.empty()) return;
    const int rowHeight = kGlyphHeight * kTextScale + 8;
    const int swatch = 30;
    const int boxWidth = widest + swatch + 24;
    const int boxHeight = static_cast<int>(entries.size()) * rowHeight + 8;
    // The box in a corner, as its top-left pixel.
    const auto boxAt = [&](LegendCorner corner) {
        const bool left = corner == LegendCorner::TopLeft || corner == LegendCorner::BottomLeft;
        const bool top = corner == LegendCorner::TopLeft || corner == LegendCorner::TopRight;
        return std::pair<int, int>{left ? layout.left + 10 : layout.right - 10 - boxWidth,
                                   top ? layout.top + 10 : layout.bottom - 10 - boxHeight};
    };
    // The data points a box there would hide.
    const auto hidden = [&](LegendCorner corner) {
        const auto [bx, by] = boxAt(corner);
        int count = 0;
        for (const PlotSeries& s : spec.series) {
            for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
                if (!usable(s.x[i], spec.logX) || !usable(s.y[i], spec.logY)) continue;
                const double px = layout.pixelX(s.x[i]), py = layout.pixelY(s.y[i]);
                if (px >= bx - 4 && px <= bx + boxWidth + 4 && py >= by - 4 &&
                    py <= by + boxHeight + 4)
                    ++count;
            }
        }
        return count;
    };
    // The requested corner, unless another hides fewer points.
    LegendCorner corner = spec.legend;
    for (const LegendCorner other : {LegendCorner::TopLeft, LegendCorner::TopRight,
                                     LegendCorner::BottomLeft, LegendCorner::BottomRight})
        if (hidden(other) < hidden(corner)) corner = other;
    const auto [x0, y0] = boxAt(corner);
    canvas.fillRect(x0, y0, x0 + boxWidth, y0 + boxHeight, kPlotBackground);
    canvas.line(x0, y0, x0 + boxWidth, y0, kPlotAxisColor);
    canvas.line(x0, y0 + boxHeight, x0 + boxWidth, y0 + boxHeight, kPlotAxisColor);
    canvas.line(x0, y0, x0, y0 + boxHeight, kPlotAxisColor);
    canvas.line(x0 + boxWidth, y0, x0 + boxWidth, y0 + boxHeight, kPlotAxisColor);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const PlotSeries& s = *entries[i];
        const int rowTop = y0 + 6 + static_cast<int>(i) * rowHeight;
        const int midY = rowTop + kGlyphHeight * kTextScale / 2;
        if (s.line && s.dashed) canvas.dashedLine(x0 + 8, midY, x0 + 8 + swatch, midY, s.color, 5);
        if (s.line && !s.dashed) canvas.line(x0 + 8, midY, x0 + 8 + swatch, midY, s.color, 2);
        if (s.marker) canvas.marker(x0 + 8 + swatch / 2, midY, *s.marker, 4, s.color);
        canvas.text(x0 + swatch + 16, rowTop, s.label, kPlotAxisColor, kTextScale);
    }
}

}  // namespace

double PlotLayout::pixelX(double x) const {
    const double t = (axisValue(x, logX) - axisValue(xMin, logX)) /
                     (axisValue(xMax, logX) - axisValue(xMin, logX));
    return left + t * (right - left);
}

double PlotLayout::pixelY(double y) const {
    const double t = (axisValue(y, logY) - axisValue(yMin, logY)) /
                     (axisValue(yMax, logY) - axisValue(yMin, logY));
    return bottom - t * (bottom - top);
}

Rgb8 plotColor(int index) {
    constexpr Rgb8 palette[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                {214, 39, 40},  {148, 103, 189}, {127, 127, 127}};
    return palette[static_cast<std::size_t>(index) % std::size(palette)];
}

std::vector<double> linearTicks(double lo, double hi, int target) {
    const double step = niceStep(hi - lo, target);
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
        ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
    return ticks;
}

std::vector<double> logTicks(double lo, double hi) {
    const int first = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
    const int last = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
    const bool dense = last - first <= 2;
    std::vector<double> ticks;
    for (int e = first; e <= last; ++e) {
        for (const double m : dense ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
            const double t = m * std::pow(10.0, e);
            if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
        }
    }
    return ticks;
}

std::string tickLabel(double value, double step) {
    char text[32];
    if (value == 0.0) return "0";
    const double magnitude = std::fabs(value);
    if (magnitude >= 1e5 || magnitude < 1e-3) {
        std::snprintf(text, sizeof text, "%.0e", value);
        return text;
    }
    const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

ImageRgba8 renderPlot(const PlotSpec& spec, PlotLayout* layoutOut) {
    Canvas canvas(spec.width, spec.height, kPlotBackground);
    PlotLayout layout;
    layout.logX = spec.logX;
    layout.logY = spec.logY;

    const Range xr = dataRange(spec, true);
    const Range yr = dataRange(spec, false);
    if (spec.logX) {
        layout.xMin = std::pow(10.0, std::floor(std::log10(xr.lo)));
        layout.xMax = std::pow(10.0, std::ceil(std::log10(xr.hi)));
        layout.xTicks = logTicks(layout.xMin, layout.xMax);
    } else {
        const double step = niceStep(xr.hi - xr.lo, 6);
        layout.xMin = std::floor(xr.lo / step) * step;
        layout.xMax = std::ceil(xr.hi / step) * step;
        layout.xTicks = linearTicks(layout.xMin, layout.xMax);
    }
    if (spec.logY) {
        layout.yMin = std::pow(10.0, std::floor(std::log10(yr.lo)));
        layout.yMax = std::pow(10.0, std::ceil(std::log10(yr.hi)));
        layout.yTicks = logTicks(layout.yMin, layout.yMax);
    } else {
        const double step = niceStep(yr.hi - yr.lo, 6);
        layout.yMin = std::floor(yr.lo / step) * step;
        layout.yMax = std::ceil(yr.hi / step) * step;
        layout.yTicks = linearTicks(layout.yMin, layout.yMax);
    }

    auto stepOf = [](const std::vector<double>& ticks) {
        return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
    };
    std::vector<std::string> yLabels;
    int widestY = 0;
    for (const double t : layout.yTicks) {
        yLabels.push_back(tickLabel(t, spec.logY ? t : stepOf(layout.yTicks)));
        widestY = std::max(widestY, textWidth(yLabels.back(), kTextScale));
    }
    const int glyph = kGlyphHeight * kTextScale;
    layout.left = widestY + kTickLength + 8 + (spec.yLabel.empty() ? 0 : glyph + 12);
    layout.top = spec.title.empty() ? 20 : glyph + 24;
    layout.right = spec.width - 30;
    layout.bottom = spec.height - (glyph + 16) - (spec.xLabel.empty() ? 0 : glyph + 10);

    for (std::size_t i = 0; i < layout.yTicks.size(); ++i) {
        const int py = static_cast<int>(std::lround(layout.pixelY(layout.yTicks[i])));
        canvas.line(layout.left + 1, py, layout.right, py, kGridColor);
        canvas.line(layout.left - kTickLength, py, layout.left, py, kPlotAxisColor);
        canvas.text(layout.left - kTickLength - 4 - textWidth(yLabels[i], kTextScale),
                    py - glyph / 2, yLabels[i], kPlotAxisColor, kTextScale);
    }
    for (const double t : layout.xTicks) {
        const int px = static_cast<int>(std::lround(layout.pixelX(t)));
        canvas.line(px, layout.top, px, layout.bottom - 1, kGridColor);
        canvas.line(px, layout.bottom, px, layout.bottom + kTickLength, kPlotAxisColor);
        const std::string label = tickLabel(t, spec.logX ? t : stepOf(layout.xTicks));
        canvas.text(px - textWidth(label, kTextScale) / 2, layout.bottom + kTickLength + 4, label,
                    kPlotAxisColor, kTextScale);
    }
    canvas.line(layout.left, layout.top, layout.left, layout.bottom, kPlotAxisColor, 2);
    canvas.line(layout.left, layout.bottom, layout.right, layout.bottom, kPlotAxisColor, 2);

    if (!spec.title.empty())
        canvas.text((spec.width - textWidth(spec.title, kTextScale)) / 2, 10, spec.title,
                    kPlotAxisColor, kTextScale);
    if (!spec.xLabel.empty())
        canvas.text((layout.left + layout.right - textWidth(spec.xLabel, kTextScale)) / 2,
                    spec.height - glyph - 8, spec.xLabel, kPlotAxisColor, kTextScale);
    if (!spec.yLabel.empty())
        canvas.verticalText(8,
                            (layout.top + layout.bottom - textWidth(spec.yLabel, kTextScale)) / 2,
                            spec.yLabel, kPlotAxisColor, kTextScale);

    for (const PlotSeries& s : spec.series) {
        std::vector<std::pair<double, double>> points;
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
            if (usable(s.x[i], spec.logX) && usable(s.y[i], spec.logY))
                points.emplace_back(layout.pixelX(s.x[i]), layout.pixelY(s.y[i]));
        if (s.line) {
            for (std::size_t i = 1; i < points.size(); ++i) {
                const auto [ax, ay] = points[i - 1];
                const auto [bx, by] = points[i];
                if (s.dashed)
                    canvas.dashedLine(ax, ay, bx, by, s.color, 5);
                else
                    canvas.line(ax, ay, bx, by, s.color, 2);
            }
        }
        if (s.marker)
            for (const auto& [px, py] : points) canvas.marker(px, py, *s.marker, 4, s.color);
    }
    drawLegend(canvas, spec, layout);
    if (layoutOut) *layoutOut = layout;
    return canvas.image();
}

void writePlotPng(const std::filesystem::path& path, const PlotSpec& spec) {
    writePng(path, renderPlot(spec));
}

}  // namespace fluid
