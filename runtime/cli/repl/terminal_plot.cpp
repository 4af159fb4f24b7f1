// The terminal line plot (terminal_plot.hpp). Segments are clipped to the dot grid
// (Liang-Barsky 1984) before Bresenham (1965) draws them, so far-away samples cost nothing.
#include "runtime/cli/repl/terminal_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <tuple>

namespace lbrm::cli {

namespace {

constexpr int min_width = 30, min_height = 5, max_width = 1000, max_height = 500;

struct Range {
    double lo, hi;
};

/// Dot coordinates: long double, so that mapping samples far outside a narrow window (1e300
/// against [0, 1]) does not overflow where long double is wider than double.
using Dot = long double;

/// The smallest of 1, 2, 5 times a power of ten that cuts `span` into at most `intervals`.
double nice_step(double span, int intervals) {
    double raw = span / std::max(intervals, 1);
    double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double f = raw / magnitude;
    double nice = f <= 1 + 1e-9 ? 1 : f <= 2 + 1e-9 ? 2 : f <= 5 + 1e-9 ? 5 : 10;
    return nice * magnitude;
}

/// A range too narrow to cut into ticks (constant data, a single point) is padded around its
/// middle so the data sits mid-plot.
Range padded(Range r) {
    double scale = std::max(std::abs(r.lo), std::abs(r.hi));
    if (r.hi - r.lo > 1e-9 * scale && r.hi > r.lo) return r;
    double mid = r.lo / 2 + r.hi / 2;
    double pad = mid == 0 ? 1 : 0.1 * std::abs(mid);
    return {mid - pad, mid + pad};
}

/// The multiples of `step` inside `r` (with a little slack for rounding).
std::vector<double> ticks_in(Range r, double step) {
    std::vector<double> ticks;
    double first = std::ceil(r.lo / step - 1e-9), last = std::floor(r.hi / step + 1e-9);
    for (double k = first; k <= last && ticks.size() < 1000; ++k)
        ticks.push_back(k == 0 ? 0.0 : k * step);
    return ticks;
}

/// "1.0e+12" -> "1e12", "2.50e-09" -> "2.5e-9".
std::string compact_exponent(std::string s) {
    size_t e = s.find('e');
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    if (mantissa.find('.') != std::string::npos) {
        mantissa.erase(mantissa.find_last_not_of('0') + 1);
        if (mantissa.back() == '.') mantissa.pop_back();
    }
    bool negative = exponent[0] == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    return mantissa + "e" + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}

/// A value for the legend: 5 significant digits, "1e12" rather than "1e+12".
std::string compact(double v) {
    std::string s = fmt::format("{:.5g}", v);
    return s.find('e') == std::string::npos ? s : compact_exponent(s);
}

/// Tick labels with one format for the whole axis: fixed-point with as many decimals as the
/// step needs, unless that is longer than 6 characters and scientific notation is shorter.
std::vector<std::string> tick_labels(const std::vector<double>& ticks, double step) {
    int step_exponent = static_cast<int>(std::floor(std::log10(step) + 1e-9));
    double largest = 0;
    for (double t : ticks) largest = std::max(largest, std::abs(t));
    int digits = largest > 0 ? static_cast<int>(std::floor(std::log10(largest) + 1e-9)) : 0;
    std::vector<std::string> fixed, scientific;
    size_t fixed_len = 0, scientific_len = 0;
    for (double t : ticks) {
        fixed.push_back(fmt::format("{:.{}f}", t, std::max(0, -step_exponent)));
        scientific.push_back(t == 0 ? "0"
                                    : compact_exponent(fmt::format(
                                          "{:.{}e}", t, std::max(0, digits - step_exponent))));
        fixed_len = std::max(fixed_len, fixed.back().size());
        scientific_len = std::max(scientific_len, scientific.back().size());
    }
    return fixed_len <= 6 || fixed_len <= scientific_len ? fixed : scientific;
}

/// Clips the segment a-b to [0, w] x [0, h] (Liang-Barsky); false when nothing is left (or a
/// coordinate overflowed, which only samples far outside the plot can do). Each parameter t
/// comes with 1 - t computed directly, and the new ends are interpolated from the nearer old
/// end: a sample at x = -1e300 must not cancel away the visible part of its segment.
bool clip(Dot& ax, Dot& ay, Dot& bx, Dot& by, Dot w, Dot h) {
    struct Param {
        Dot t, u;  // u = 1 - t
    };
    Param enter{0, 1}, leave{1, 0};
    for (auto [a, b, size] : {std::tuple{ax, bx, w}, std::tuple{ay, by, h}}) {
        Dot d = b - a;
        if (!std::isfinite(d)) return false;
        if (d == 0) {
            if (a < 0 || a > size) return false;
            continue;
        }
        Param at_0{-a / d, b / d}, at_size{(size - a) / d, (b - size) / d};
        Param in = d > 0 ? at_0 : at_size, out = d > 0 ? at_size : at_0;
        if (in.t > enter.t) enter = in;
        if (out.t < leave.t) leave = out;
    }
    if (enter.t > leave.t) return false;
    auto at = [](Param p, Dot a, Dot b) {
        return p.t <= 0.5 ? a + p.t * (b - a) : b - p.u * (b - a);
    };
    Dot nax = at(enter, ax, bx), nay = at(enter, ay, by);
    Dot nbx = at(leave, ax, bx), nby = at(leave, ay, by);
    ax = nax, ay = nay, bx = nbx, by = nby;
    return true;
}

/// The dot grid: `sub_x` x `sub_y` dots per character cell (2x4 braille, 1x1 ASCII).
struct Canvas {
    int cols, rows, sub_x, sub_y;
    std::vector<std::uint8_t> braille;  // dot mask per cell
    std::vector<char> marker;           // ASCII marker per cell, ' ' when empty

    void set(int dx, int dy, char m) {
        int cell = dy / sub_y * cols + dx / sub_x;
        if (sub_x == 1) {
            marker[cell] = m;
            return;
        }
        static constexpr std::uint8_t bit[4][2] = {
            {0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
        braille[cell] |= bit[dy % 4][dx % 2];
    }
    void line(int x0, int y0, int x1, int y1, char m) {  // Bresenham, all octants
        int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
        int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1, err = dx + dy;
        for (;;) {
            set(x0, y0, m);
            if (x0 == x1 && y0 == y1) return;
            int e2 = 2 * err;
            if (e2 >= dy) err += dy, x0 += sx;
            if (e2 <= dx) err += dx, y0 += sy;
        }
    }
    std::string cell(int row, int col) const {
        int i = row * cols + col;
        if (sub_x == 1) return std::string(1, marker[i]);
        std::uint8_t m = braille[i];
        if (m == 0) return " ";
        // U+2800 + mask in UTF-8.
        return {static_cast<char>(0xE2), static_cast<char>(0xA0 | (m >> 6)),
                static_cast<char>(0x80 | (m & 0x3F))};
    }
};

size_t display_width(const std::string& s) {
    return static_cast<size_t>(std::count_if(
        s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

/// Drops trailing spaces, cuts to `width` code points, appends the newline.
std::string finish_line(std::string s, size_t width) {
    s.erase(s.find_last_not_of(' ') + 1);
    while (!s.empty() && display_width(s) > width) {
        do s.pop_back();
        while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80);
    }
    return s + '\n';
}

bool finite_at(const PlotSeries& s, size_t i) {
    return std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
}

/// The y range of what is visible in `xr`: samples inside it and the values where segments
/// cross its ends; nullopt when nothing is visible.
std::optional<Range> visible_y(const PlotSeries& s, Range xr) {
    std::optional<Range> yr;
    auto add = [&](double y) {
        yr = yr ? Range{std::min(yr->lo, y), std::max(yr->hi, y)} : Range{y, y};
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
        if (!finite_at(s, i)) continue;
        if (s.x[i] >= xr.lo && s.x[i] <= xr.hi) add(s.y[i]);
        if (i + 1 == s.x.size() || !finite_at(s, i + 1)) continue;
        double x0 = s.x[i], x1 = s.x[i + 1], y0 = s.y[i], y1 = s.y[i + 1];
        for (double edge : {xr.lo, xr.hi})
            if (std::min(x0, x1) < edge && edge < std::max(x0, x1))
                add(y0 + (y1 - y0) * (edge - x0) / (x1 - x0));
    }
    return yr;
}

}  // namespace

std::string render_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
    for (const PlotSeries& s : series)
        if (s.x.size() != s.y.size())
            throw std::invalid_argument(
                fmt::format("plot: series `{}` has {} x values but {} y values", s.name, s.x.size(),
                            s.y.size()));
    for (const std::optional<double>& v : {options.x_min, options.x_max})
        if (v && !std::isfinite(*v))
            throw std::invalid_argument("plot: x_min/x_max must be finite");

    // The x range: the options', else the finite samples'.
    std::optional<Range> data_x;
    bool any_points = false;
    for (const PlotSeries& s : series)
        for (size_t i = 0; i < s.x.size(); ++i) {
            any_points = true;
            if (!finite_at(s, i)) continue;
            data_x = data_x ? Range{std::min(data_x->lo, s.x[i]), std::max(data_x->hi, s.x[i])}
                            : Range{s.x[i], s.x[i]};
        }
    if (!any_points) return "nothing to plot: no points\n";
    if (!data_x) return "nothing to plot: all values are NaN or infinite\n";
    Range xr{options.x_min.value_or(data_x->lo), options.x_max.value_or(data_x->hi)};
    if (xr.lo > xr.hi && options.x_min && options.x_max)
        return fmt::format("nothing to plot: the x range [{:g}, {:g}] is empty\n", xr.lo, xr.hi);
    if (xr.lo > xr.hi)
        return options.x_min ? fmt::format("nothing to plot: no points at x >= {:g}\n", xr.lo)
                             : fmt::format("nothing to plot: no points at x <= {:g}\n", xr.hi);
    std::optional<Range> data_y;
    std::vector<std::optional<Range>> series_y;
    for (const PlotSeries& s : series) {
        series_y.push_back(visible_y(s, xr));
        if (series_y.back())
            data_y = data_y ? Range{std::min(data_y->lo, series_y.back()->lo),
                                    std::max(data_y->hi, series_y.back()->hi)}
                            : series_y.back();
    }
    if (!data_y)
        return fmt::format("nothing to plot: no points in the x range [{:g}, {:g}]\n", xr.lo,
                           xr.hi);
    xr = padded(xr);
    if (!std::isfinite(xr.hi - xr.lo) || !std::isfinite(data_y->hi - data_y->lo))
        return "nothing to plot: the values span more than the floating-point range\n";

    const int width = std::clamp(options.width, min_width, max_width);
    const int height = std::clamp(options.height, min_height, max_height);

    // The y axis: widened to the ticks around the data unless the data was padded.
    Range yr = padded(*data_y);
    double y_step = nice_step(yr.hi - yr.lo, std::max(2, height / 4));
    if (yr.lo == data_y->lo && yr.hi == data_y->hi)
        yr = {std::floor(yr.lo / y_step + 1e-9) * y_step,
              std::ceil(yr.hi / y_step - 1e-9) * y_step};
    std::vector<double> y_ticks = ticks_in(yr, y_step);
    std::vector<std::string> y_labels = tick_labels(y_ticks, y_step);
    size_t label_width = 0;
    for (const std::string& l : y_labels) label_width = std::max(label_width, l.size());
    const int left = static_cast<int>(label_width) + 2;  // labels, a space, the axis
    const int cols = width - left;

    Canvas canvas{cols, height, options.unicode ? 2 : 1, options.unicode ? 4 : 1, {}, {}};
    canvas.braille.assign(static_cast<size_t>(cols * height), 0);
    canvas.marker.assign(static_cast<size_t>(cols * height), ' ');
    const double dots_x = cols * canvas.sub_x - 1, dots_y = height * canvas.sub_y - 1;
    auto to_dx = [&](double x) { return (Dot{x} - xr.lo) / (Dot{xr.hi} - xr.lo) * dots_x; };
    auto to_dy = [&](double y) { return (Dot{yr.hi} - y) / (Dot{yr.hi} - yr.lo) * dots_y; };
    static constexpr char markers[] = {'*', '+', 'o', 'x'};
    for (size_t k = 0; k < series.size(); ++k) {
        const PlotSeries& s = series[k];
        char m = markers[k % 4];
        for (size_t i = 0; i < s.x.size(); ++i) {
            if (!finite_at(s, i)) continue;
            bool joined = i + 1 < s.x.size() && finite_at(s, i + 1);
            bool alone = !joined && (i == 0 || !finite_at(s, i - 1));
            if (!joined && !alone) continue;  // drawn as the end of the previous segment
            size_t j = joined ? i + 1 : i;
            // Clipped to half a dot around the grid, so samples on the frame round onto it.
            Dot ax = to_dx(s.x[i]) + 0.5, ay = to_dy(s.y[i]) + 0.5;
            Dot bx = to_dx(s.x[j]) + 0.5, by = to_dy(s.y[j]) + 0.5;
            if (!clip(ax, ay, bx, by, dots_x + 1, dots_y + 1)) continue;
            auto dot = [](Dot v, Dot hi) {
                return static_cast<int>(std::clamp(std::round(v - 0.5L), Dot{0}, hi));
            };
            canvas.line(dot(ax, dots_x), dot(ay, dots_y), dot(bx, dots_x), dot(by, dots_y), m);
        }
    }

    const bool u = options.unicode;
    const size_t w = static_cast<size_t>(width);
    std::string out;
    // Plot rows with the y ticks: a label on the row of the tick's dot, the first one wins.
    std::vector<std::string> row_label(static_cast<size_t>(height));
    for (size_t t = 0; t < y_ticks.size(); ++t) {
        int row = static_cast<int>(std::round(to_dy(y_ticks[t]))) / canvas.sub_y;
        if (row >= 0 && row < height && row_label[row].empty()) row_label[row] = y_labels[t];
    }
    for (int r = 0; r < height; ++r) {
        const std::string& l = row_label[r];
        std::string line = std::string(label_width - l.size(), ' ') + l + ' ';
        line += l.empty() ? (u ? "│" : "|") : (u ? "┤" : "+");
        for (int c = 0; c < cols; ++c) line += canvas.cell(r, c);
        out += finish_line(line, w);
    }

    // The x axis: ticks at nice values, as many as fit with their labels two apart.
    std::vector<double> x_ticks;
    std::vector<std::string> x_labels;
    for (int intervals = std::max(2, cols / 10);; --intervals) {
        double step = nice_step(xr.hi - xr.lo, intervals);
        x_ticks = ticks_in(xr, step);
        x_labels = tick_labels(x_ticks, step);
        size_t longest = 0;
        for (const std::string& l : x_labels) longest = std::max(longest, l.size());
        if (intervals <= 1 || step / (xr.hi - xr.lo) * cols >= static_cast<double>(longest + 2))
            break;
    }
    std::string labels(w, ' ');
    std::vector<bool> tick_at(static_cast<size_t>(cols), false);
    int free_from = 0;  // the first column a label may use
    for (size_t t = 0; t < x_ticks.size(); ++t) {
        int c =
            std::clamp(static_cast<int>(std::round(to_dx(x_ticks[t]))) / canvas.sub_x, 0, cols - 1);
        tick_at[c] = true;
        const std::string& l = x_labels[t];
        int n = static_cast<int>(l.size());
        int start = std::clamp(left + c - (n - 1) / 2, 0, width - n);
        if (start < free_from) continue;
        labels.replace(static_cast<size_t>(start), l.size(), l);
        free_from = start + n + 1;
    }
    std::string axis_line = std::string(label_width + 1, ' ') + (u ? "└" : "+");
    for (int c = 0; c < cols; ++c) axis_line += tick_at[c] ? (u ? "┬" : "+") : (u ? "─" : "-");
    out += finish_line(axis_line, w);
    out += finish_line(labels, w);
    if (!options.x_label.empty()) {
        int n = static_cast<int>(display_width(options.x_label));
        int start = std::max(0, left + (cols - n) / 2);
        out += finish_line(std::string(static_cast<size_t>(start), ' ') + options.x_label, w);
    }

    // The legend: marker, name, the visible y range.
    for (size_t k = 0; k < series.size(); ++k) {
        std::string name =
            series[k].name.empty() ? fmt::format("series {}", k + 1) : series[k].name;
        std::string range = series_y[k] ? fmt::format("min {}, max {}", compact(series_y[k]->lo),
                                                      compact(series_y[k]->hi))
                                        : "nothing in the x range";
        out += finish_line(
            fmt::format("{} {}  ({})", u ? "⣿" : std::string(1, markers[k % 4]), name, range), w);
    }
    return out;
}

}  // namespace lbrm::cli
