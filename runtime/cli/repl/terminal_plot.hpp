// A line plot as plain text, for looking at a simulated variable in the terminal (`lbrm repl`).
//
// Layout, top to bottom: `height` rows of plot area with the y tick labels right-aligned in a
// column as wide as the longest label and a y axis line; the x axis line with tick marks; the x
// tick labels; the x label (centered, omitted when empty); one legend line per series, always
// (also for a single series, since it names the variable and shows its min and max).
//
// For example, render_plot({{"arm.q1", t, q1}}, {.width = 40, .height = 5}) with q1 = t^2 / 10:
//
//   10 ┤                                ⢀⡠⠒⠋
//      │                           ⢀⣀⡤⠖⠋⠁
//    5 ┤                      ⢀⣀⠤⠖⠚⠉
//      │               ⢀⣀⡠⠤⠖⠒⠉⠁
//    0 ┤⣀⣀⣀⣀⣀⣀⠤⠤⠤⠤⠔⠒⠒⠋⠉⠁
//      └┬─────────────────┬────────────────┬
//       0                 5               10
//                     time [s]
//   ⣿ arm.q1  (min 0, max 10)
//
// (ASCII mode draws the axes with `|`, `+`, `-` and the curve with one marker per cell.)
//
// Drawing: samples are joined by line segments (Bresenham on the dot grid), so a jump at an
// event (two samples at the same time) is a vertical segment; a NaN or infinite value breaks
// the line (a gap); segments are clipped to the plot area, so x_min/x_max may cut the data.
// In unicode mode every cell is a braille character of 2x4 dots and all series share the dots
// (they cannot be told apart by glyph; the legend lists their ranges) -- for several series
// pass unicode = false. In ASCII mode each cell holds one marker per series: `*`, `+`, `o`, `x`,
// then again from `*`; where series overlap, the later one is drawn on top. No colors, no
// trailing spaces: the output is the same text for the same input, fit for pipes and tests.
//
// Ticks are at multiples of 1, 2 or 5 times a power of ten; the y range is widened to the
// next ticks outside the data, a constant y is centered; the x range is the data's (or the
// options') exactly. Labels are compact (`0.5`, `-20`, `1e12`, `2.5e-9`).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

struct PlotSeries {
    std::string name;
    std::vector<double> x, y;  ///< x ascending (time), repeated at events; same sizes
};

struct PlotOptions {
    int width = 72;       ///< characters per line, labels included; at least 30 are used
    int height = 20;      ///< rows of the plot area; at least 5 are used
    bool unicode = true;  ///< braille dots and box-drawing axes; else ASCII only
    std::string x_label = "time [s]";
    std::optional<double> x_min, x_max;  ///< the x range shown; default: the data's range
};

/// The plot as lines of text, each ending in '\n', none wider than max(width, 30) code points
/// (width and height are clamped to at most 1000 and 500). When there is nothing to draw (no
/// series, no points, only NaN/inf values, nothing in [x_min, x_max]) the text is one line that
/// starts with "nothing to plot: " (not cut to the width). Throws std::invalid_argument when a
/// series' x and y differ in size or x_min/x_max is not finite (errors of the caller, not of the
/// data).
std::string render_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace lbrm::cli
