#include <gtest/gtest.h>

#include <cmath>

#include "engine/plot/bitmap_font.h"
#include "engine/plot/canvas.h"
#include "engine/plot/line_plot.h"

namespace fluid {
namespace {

constexpr Rgb8 kWhite{255, 255, 255};
constexpr Rgb8 kRed{255, 0, 0};

Rgb8 pixelOf(const ImageRgba8& image, int x, int y) {
    const std::uint8_t* p = image.pixel(x, y);
    return {p[0], p[1], p[2]};
}

int countColor(const ImageRgba8& image, Rgb8 color, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) n += pixelOf(image, x, y) == color;
    return n;
}

TEST(Canvas, LineCoversItsPixelsAndNothingElse) {
    Canvas canvas(20, 10, kWhite);
    canvas.line(2, 5, 17, 5, kRed);
    for (int x = 2; x <= 17; ++x) EXPECT_EQ(canvas.at(x, 5), kRed) << x;
    EXPECT_EQ(countColor(canvas.image(), kRed, 0, 0, 19, 9), 16);
    canvas.line(0, 0, 9, 9, kRed);  // diagonal: one pixel per row
    for (int i = 0; i <= 9; ++i) EXPECT_EQ(canvas.at(i, i), kRed);
}

TEST(Canvas, ClipsOutsideTheImage) {
    Canvas canvas(8, 8, kWhite);
    canvas.line(-100, 4, 100, 4, kRed, 3);
    canvas.marker(-1, -1, MarkerShape::Square, 2, kRed);
    EXPECT_EQ(countColor(canvas.image(), kRed, 0, 3, 7, 5), 24);
    EXPECT_EQ(canvas.at(1, 1), kRed);
}

TEST(Canvas, GlyphsMatchTheFont) {
    Canvas canvas(20, 10, kWhite);
    canvas.text(1, 1, "1", kRed);
    const auto& rows = glyphFor('1');
    for (int r = 0; r < kGlyphHeight; ++r)
        for (int c = 0; c < kGlyphWidth; ++c)
            EXPECT_EQ(canvas.at(1 + c, 1 + r) == kRed, (rows[r] & (0x10 >> c)) != 0) << r << c;
    EXPECT_TRUE(fontHasGlyph('a'));
    EXPECT_TRUE(fontHasGlyph('%'));
    EXPECT_FALSE(fontHasGlyph('~'));
    EXPECT_EQ(textWidth("12", 2), 22);
}

TEST(Ticks, NiceLinearAndLogTicks) {
    EXPECT_EQ(linearTicks(0.0, 10.0), (std::vector<double>{0, 2, 4, 6, 8, 10}));
    const std::vector<double> small = linearTicks(0.0, 0.1);
    ASSERT_EQ(small.size(), 6u);
    EXPECT_NEAR(small[1], 0.02, 1e-12);
    EXPECT_EQ(logTicks(1.0, 1000.0), (std::vector<double>{1, 10, 100, 1000}));
    EXPECT_EQ(logTicks(1.0, 10.0), (std::vector<double>{1, 2, 5, 10}));
    EXPECT_EQ(tickLabel(0.02, 0.02), "0.02");
    EXPECT_EQ(tickLabel(1500, 500), "1500");
    EXPECT_EQ(tickLabel(0.0, 1), "0");
}

TEST(LinePlot, DrawsSeriesWhereTheLayoutPutsThem) {
    PlotSpec spec;
    spec.title = "Test";
    spec.xLabel = "x";
    spec.yLabel = "y";
    spec.series.push_back({"line", {0, 10}, {0, 10}, plotColor(0), true, false, std::nullopt});
    spec.series.push_back(
        {"dots", {2, 8}, {8, 2}, plotColor(1), false, false, MarkerShape::Square});
    PlotLayout layout;
    const ImageRgba8 image = renderPlot(spec, &layout);
    ASSERT_EQ(image.width, 800);
    ASSERT_EQ(image.height, 560);
    EXPECT_DOUBLE_EQ(layout.xMin, 0.0);
    EXPECT_DOUBLE_EQ(layout.xMax, 10.0);
    // The diagonal passes through the plot area's centre, the markers at their points.
    const int cx = static_cast<int>(std::lround(layout.pixelX(5)));
    const int cy = static_cast<int>(std::lround(layout.pixelY(5)));
    EXPECT_EQ(pixelOf(image, cx, cy), plotColor(0));
    const int mx = static_cast<int>(std::lround(layout.pixelX(8)));
    const int my = static_cast<int>(std::lround(layout.pixelY(2)));
    EXPECT_EQ(countColor(image, plotColor(1), mx - 4, my - 4, mx + 4, my + 4), 81);
    // Axes: a black vertical line at the left edge of the plot area, tick labels left of it.
    for (int y = layout.top; y <= layout.bottom; y += 10)
        EXPECT_EQ(pixelOf(image, layout.left, y), kPlotAxisColor) << y;
    EXPECT_GT(countColor(image, kPlotAxisColor, 0, layout.top, layout.left - 8, layout.bottom), 50);
    // Tick labels under the x axis, the title above the plot area.
    EXPECT_GT(countColor(image, kPlotAxisColor, layout.left, layout.bottom + 8, layout.right,
                         layout.bottom + 30),
              50);
    EXPECT_GT(countColor(image, kPlotAxisColor, 0, 0, image.width - 1, layout.top - 4), 20);
    // The legend (top left) shows both colours, and nothing is drawn right of the plot area.
    EXPECT_GT(
        countColor(image, plotColor(1), layout.left, layout.top, layout.left + 60, layout.top + 60),
        0);
    EXPECT_EQ(
        countColor(image, plotColor(0), layout.right + 2, 0, image.width - 1, image.height - 1), 0);
}

// Data under the requested corner moves the legend to a free one: every marker stays visible
// (the hydrostatic benchmark's slowest runs once sat under the legend).
TEST(LinePlot, LegendAvoidsCornersWithData) {
    PlotSpec spec;
    spec.legend = LegendCorner::TopRight;
    spec.series.push_back({"top right",
                           {8.5, 9.0, 9.5, 10.0},
                           {9.6, 9.7, 9.8, 10.0},
                           plotColor(0),
                           false,
                           false,
                           MarkerShape::Square});
    spec.series.push_back(
        {"bottom left", {0.0, 0.5}, {0.0, 0.5}, plotColor(1), false, false, MarkerShape::Square});
    PlotLayout layout;
    const ImageRgba8 image = renderPlot(spec, &layout);
    for (const PlotSeries& s : spec.series) {
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            const int px = static_cast<int>(std::lround(layout.pixelX(s.x[i])));
            const int py = static_cast<int>(std::lround(layout.pixelY(s.y[i])));
            EXPECT_EQ(pixelOf(image, px, py), s.color) << s.label << " point " << i;
        }
    }
    // The legend went to an empty corner: its swatches are drawn there.
    const bool topLeft = countColor(image, plotColor(0), layout.left, layout.top, layout.left + 60,
                                    layout.top + 80) > 0;
    const bool bottomRight = countColor(image, plotColor(0), layout.right - 260, layout.bottom - 80,
                                        layout.right, layout.bottom) > 0;
    EXPECT_TRUE(topLeft || bottomRight);
}

TEST(LinePlot, LogAxesSpanWholeDecadesAndDropNonPositiveValues) {
    PlotSpec spec;
    spec.logX = true;
    spec.logY = true;
    spec.series.push_back(
        {"", {0.0, 2.0, 30.0}, {5.0, 0.5, 0.05}, plotColor(2), true, false, MarkerShape::Circle});
    PlotLayout layout;
    const ImageRgba8 image = renderPlot(spec, &layout);
    EXPECT_DOUBLE_EQ(layout.xMin, 1.0);
    EXPECT_DOUBLE_EQ(layout.xMax, 100.0);
    EXPECT_DOUBLE_EQ(layout.yMin, 0.01);
    EXPECT_DOUBLE_EQ(layout.yMax, 1.0);
    const int px = static_cast<int>(std::lround(layout.pixelX(2.0)));
    const int py = static_cast<int>(std::lround(layout.pixelY(0.5)));
    EXPECT_EQ(pixelOf(image, px, py), plotColor(2));
}

}  // namespace
}  // namespace fluid
