// The terminal line plot (repl/terminal_plot.hpp): read back the drawn dots and the tick labels
// and check what a reader relies on -- the curve's shape, continuity, gaps, clipping, round
// ticks in order, the width limit -- plus one small ASCII golden.
#include "runtime/cli/repl/terminal_plot.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

using namespace lbrm::cli;

namespace {

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// The UTF-8 code points of a line, one string each.
std::vector<std::string> code_points(const std::string& line) {
    std::vector<std::string> cps;
    for (char c : line) {
        if ((static_cast<unsigned char>(c) & 0xC0) == 0x80 && !cps.empty())
            cps.back() += c;
        else
            cps.emplace_back(1, c);
    }
    return cps;
}

bool is_axis(const std::string& cp) {
    return cp == "|" || cp == "+" || cp == "│" || cp == "┤";
}

/// What the plot area shows, read back from the text: `on[row][col]` for each dot (braille) or
/// cell (ASCII, where `marker` picks one series' cells, 0 any), row 0 at the top; and the y tick
/// labels, top first.
struct Drawn {
    std::vector<std::vector<bool>> on;
    std::vector<double> y_ticks;
    int rows() const { return static_cast<int>(on.size()); }
    int cols() const { return static_cast<int>(on[0].size()); }
    int lowest_in(int col) const {  // largest row index drawn in a column, -1 when empty
        for (int r = rows() - 1; r >= 0; --r)
            if (on[r][col]) return r;
        return -1;
    }
    int highest_in(int col) const {
        for (int r = 0; r < rows(); ++r)
            if (on[r][col]) return r;
        return -1;
    }
};

Drawn read_plot(const std::string& text, int height, bool unicode, int width, char marker = 0) {
    std::vector<std::string> lines = split_lines(text);
    REQUIRE(static_cast<int>(lines.size()) > height);
    int sub_x = unicode ? 2 : 1, sub_y = unicode ? 4 : 1;
    Drawn d;
    d.on.assign(static_cast<size_t>(height * sub_y), {});
    for (int r = 0; r < height; ++r) {
        std::vector<std::string> cps = code_points(lines[r]);
        size_t axis = 0;
        while (axis < cps.size() && !is_axis(cps[axis])) ++axis;
        REQUIRE(axis < cps.size());
        std::string label;
        for (size_t i = 0; i < axis; ++i) label += cps[i];
        if (label.find_first_not_of(' ') != std::string::npos)
            d.y_ticks.push_back(std::stod(label));
        int cols = width - static_cast<int>(axis) - 1;
        for (int s = 0; s < sub_y; ++s) d.on[r * sub_y + s].assign(cols * sub_x, false);
        for (int c = 0; c < cols; ++c) {
            size_t i = axis + 1 + c;
            if (i >= cps.size() || cps[i] == " ") continue;
            if (!unicode) {
                d.on[r][c] = marker == 0 || cps[i] == std::string(1, marker);
                continue;
            }
            const std::string& b = cps[i];  // U+2800 + mask
            REQUIRE(b.size() == 3);
            int mask = ((static_cast<unsigned char>(b[1]) & 0x03) << 6) |
                       (static_cast<unsigned char>(b[2]) & 0x3F);
            static const int bit[4][2] = {{0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
            for (int dy = 0; dy < 4; ++dy)
                for (int dx = 0; dx < 2; ++dx)
                    if (mask & bit[dy][dx]) d.on[r * 4 + dy][c * 2 + dx] = true;
        }
    }
    return d;
}

PlotSeries sampled(std::string name, double x0, double x1, int n, double (*f)(double)) {
    PlotSeries s{std::move(name), {}, {}};
    for (int i = 0; i < n; ++i) {
        double x = x0 + (x1 - x0) * i / (n - 1);
        s.x.push_back(x);
        s.y.push_back(f(x));
    }
    return s;
}

PlotOptions ascii(int width = 60, int height = 10) {
    PlotOptions o;
    o.unicode = false;
    o.width = width;
    o.height = height;
    return o;
}

size_t max_display_width(const std::string& text) {
    size_t widest = 0;
    for (const std::string& line : split_lines(text))
        widest = std::max(widest, code_points(line).size());
    return widest;
}

/// Checks that a tick list is strictly decreasing downward, evenly spaced by 1, 2 or 5 times a
/// power of ten, and at multiples of that step.
void check_round_ticks(const std::vector<double>& top_first) {
    REQUIRE(top_first.size() >= 2);
    double step = top_first[0] - top_first[1];
    REQUIRE(step > 0);
    double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    CHECK((std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
           std::abs(mantissa - 5) < 1e-6));
    for (size_t i = 0; i + 1 < top_first.size(); ++i)
        CHECK(top_first[i] - top_first[i + 1] == doctest::Approx(step).epsilon(1e-3));
    for (double t : top_first) CHECK(std::abs(t / step - std::round(t / step)) < 1e-3);
}

}  // namespace

TEST_CASE("plot: y = x rises from the bottom-left to the top-right corner") {
    PlotSeries line = sampled("y", 0, 1, 50, [](double x) { return x; });
    for (bool unicode : {false, true}) {
        CAPTURE(unicode);
        PlotOptions o = ascii();
        o.unicode = unicode;
        Drawn d = read_plot(render_plot({line}, o), o.height, unicode, o.width);
        CHECK(d.lowest_in(0) == d.rows() - 1);
        CHECK(d.highest_in(d.cols() - 1) == 0);
        for (int c = 1; c < d.cols(); ++c) {
            REQUIRE(d.lowest_in(c) >= 0);  // every column drawn: the samples are joined
            CHECK(d.lowest_in(c) <= d.lowest_in(c - 1));
        }
    }
}

TEST_CASE("plot: a sine of 500 samples is one connected braille curve") {
    PlotSeries sine = sampled("sin", 0, 10, 500, [](double x) { return std::sin(x); });
    PlotOptions o;
    Drawn d = read_plot(render_plot({sine}, o), o.height, true, o.width);
    for (int c = 0; c < d.cols(); ++c) {
        REQUIRE(d.highest_in(c) >= 0);
        if (c == 0) continue;
        // Neighboring columns' dots touch (8-connected): no jump without a segment.
        CHECK(d.highest_in(c) <= d.lowest_in(c - 1) + 1);
        CHECK(d.lowest_in(c) >= d.highest_in(c - 1) - 1);
    }
    // The extremes reach the frame: the y range is [-1, 1] widened to ticks, i.e. [-1, 1].
    int top = d.rows(), bottom = -1;
    for (int c = 0; c < d.cols(); ++c)
        top = std::min(top, d.highest_in(c)), bottom = std::max(bottom, d.lowest_in(c));
    CHECK(top == 0);
    CHECK(bottom == d.rows() - 1);
}

TEST_CASE("plot: a jump at an event is a vertical segment") {
    PlotSeries step{"v", {0, 1, 1, 2}, {0, 0, 1, 1}};
    PlotOptions o = ascii(41, 8);
    Drawn d = read_plot(render_plot({step}, o), o.height, false, o.width);
    int middle = static_cast<int>(std::lround((d.cols() - 1) / 2.0));  // x = 1 of [0, 2]
    for (int r = 0; r < d.rows(); ++r) CHECK(d.on[r][middle]);
    CHECK(d.highest_in(0) == d.rows() - 1);
    CHECK(d.lowest_in(d.cols() - 1) == 0);
}

TEST_CASE("plot: a constant series is one row in the middle") {
    for (double value : {0.0, 7.0, -3e5}) {
        CAPTURE(value);
        PlotSeries k{"k", {0, 1, 2}, {value, value, value}};
        PlotOptions o = ascii(50, 9);
        Drawn d = read_plot(render_plot({k}, o), o.height, false, o.width);
        for (int c = 0; c < d.cols(); ++c) {
            CHECK(d.highest_in(c) == 4);
            CHECK(d.lowest_in(c) == 4);
        }
        bool labeled = false;
        for (double t : d.y_ticks) labeled = labeled || t == doctest::Approx(value);
        CHECK(labeled);
    }
}

TEST_CASE("plot: y ticks for [0, 10] are round, rise upward and span the data") {
    PlotSeries s = sampled("y", 0, 1, 20, [](double x) { return 10 * x; });
    for (int height : {5, 10, 20, 40}) {
        CAPTURE(height);
        PlotOptions o = ascii(60, height);
        Drawn d = read_plot(render_plot({s}, o), height, false, o.width);
        check_round_ticks(d.y_ticks);
        CHECK(d.y_ticks.front() == 10);
        CHECK(d.y_ticks.back() == 0);
    }
}

TEST_CASE("plot: huge, tiny and negative magnitudes get short round tick labels") {
    struct Case {
        double lo, hi;
    };
    for (Case c : {Case{0, 1e12}, Case{-3e-9, 2e-9}, Case{-20, -5}, Case{1e6, 1.0005e6}}) {
        CAPTURE(c.lo);
        PlotSeries s{"v", {0, 1}, {c.lo, c.hi}};
        PlotOptions o = ascii(60, 12);
        std::string text = render_plot({s}, o);
        Drawn d = read_plot(text, o.height, false, o.width);
        check_round_ticks(d.y_ticks);
        CHECK(d.y_ticks.front() >= c.hi);
        CHECK(d.y_ticks.back() <= c.lo);
        std::vector<std::string> lines = split_lines(text);
        for (int r = 0; r < o.height; ++r)
            CHECK(lines[r].find_first_of("+|") <= 9);  // e.g. "1.0005e6 +", never 0.000000003
    }
}

TEST_CASE("plot: every line fits the width, which is clamped to at least 30") {
    PlotSeries big = sampled("a rather long series name for the legend line", -1e12, 1e12, 300,
                             [](double x) { return x * x; });
    PlotSeries tiny = sampled("b", 0, 1e-9, 7, [](double x) { return -x; });
    for (int width : {-5, 0, 5, 29, 30, 31, 45, 80, 200}) {
        for (bool unicode : {false, true}) {
            CAPTURE(width);
            CAPTURE(unicode);
            PlotOptions o = ascii(width, 1);
            o.unicode = unicode;
            o.x_label = "a very long x label that does not fit into the narrowest plots at all";
            for (const auto& set : {std::vector<PlotSeries>{big}, std::vector<PlotSeries>{tiny},
                                    std::vector<PlotSeries>{big, tiny}}) {
                std::string text = render_plot(set, o);
                CHECK(max_display_width(text) <= static_cast<size_t>(std::max(width, 30)));
                // The height is clamped to 5 rows: plot, axis, labels, x label, legend.
                CHECK(split_lines(text).size() == 5 + 3 + set.size());
            }
        }
    }
}

TEST_CASE("plot: NaN and infinite values leave a gap") {
    PlotSeries s = sampled("y", 0, 1, 101, [](double x) { return x; });
    for (size_t i = 40; i <= 60; ++i)
        s.y[i] = i % 2 ? std::numeric_limits<double>::quiet_NaN()
                       : std::numeric_limits<double>::infinity();
    PlotOptions o = ascii(62, 10);
    Drawn d = read_plot(render_plot({s}, o), o.height, false, o.width);
    // x in (0.39, 0.61) has no segment; columns are x * (cols - 1).
    for (int c = 0; c < d.cols(); ++c) {
        double x = static_cast<double>(c) / (d.cols() - 1);
        CAPTURE(c);
        if (x > 0.395 && x < 0.605) CHECK(d.lowest_in(c) == -1);
        if (x < 0.385 || x > 0.615) CHECK(d.lowest_in(c) >= 0);
    }
}

TEST_CASE("plot: x_min and x_max clip the data to the window") {
    PlotSeries s = sampled("y", 0, 10, 11, [](double x) { return x; });
    PlotOptions o = ascii(60, 10);
    o.x_min = 2.5;
    o.x_max = 4.5;
    std::string text = render_plot({s}, o);
    Drawn d = read_plot(text, o.height, false, o.width);
    // The y range is what is visible, [2.5, 4.5], widened to round ticks.
    CHECK(d.y_ticks.front() >= 4.5);
    CHECK(d.y_ticks.front() < 5.5);
    CHECK(d.y_ticks.back() <= 2.5);
    CHECK(d.y_ticks.back() > 1.5);
    for (int c = 1; c < d.cols(); ++c) CHECK(d.lowest_in(c) <= d.lowest_in(c - 1));
    CHECK(text.find("min 2.5, max 4.5") != std::string::npos);
    // Nothing below the axis but labels and the legend's marker.
    std::vector<std::string> lines = split_lines(text);
    for (size_t i = static_cast<size_t>(o.height) + 1; i + 1 < lines.size(); ++i)
        CHECK(lines[i].find('*') == std::string::npos);
    // A window between two samples still shows the segment through it.
    o.x_min = 3.2;
    o.x_max = 3.4;
    d = read_plot(render_plot({s}, o), o.height, false, o.width);
    CHECK(d.lowest_in(0) == d.rows() - 1);
    CHECK(d.highest_in(d.cols() - 1) == 0);
}

TEST_CASE("plot: a segment from a sample far outside the window still crosses it") {
    PlotSeries s{"x", {-1e300, 0.5, 1e300}, {0, 1, 0}};
    PlotOptions o = ascii(40, 5);
    o.x_min = 0;
    o.x_max = 1;
    Drawn d = read_plot(render_plot({s}, o), o.height, false, o.width);
    // Visible: y = 1 (to within 1e-300) across the window, a constant centered on row 2.
    for (int c = 0; c < d.cols(); ++c) {
        CHECK(d.highest_in(c) == 2);
        CHECK(d.lowest_in(c) == 2);
    }
}

TEST_CASE("plot: several series have their own markers and legend lines") {
    PlotSeries up = sampled("up", 0, 1, 30, [](double x) { return x; });
    PlotSeries down = sampled("down", 0, 1, 30, [](double x) { return 1 - 2 * x; });
    PlotOptions o = ascii(60, 12);
    std::string text = render_plot({up, down}, o);
    std::vector<std::string> lines = split_lines(text);
    REQUIRE(lines.size() >= 2);
    CHECK(lines[lines.size() - 2] == "* up  (min 0, max 1)");
    CHECK(lines[lines.size() - 1] == "+ down  (min -1, max 1)");
    Drawn a = read_plot(text, o.height, false, o.width, '*');
    Drawn b = read_plot(text, o.height, false, o.width, '+');
    CHECK(a.lowest_in(a.cols() - 1) == 0);             // "up" ends at the top (y = 1)
    CHECK(b.lowest_in(b.cols() - 1) == b.rows() - 1);  // "down" at the bottom (y = -1)
    CHECK(text == render_plot({up, down}, o));         // deterministic
}

TEST_CASE("plot: nothing to plot gives a one-line message") {
    double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(render_plot({}, PlotOptions{}) == "nothing to plot: no points\n");
    CHECK(render_plot({{"a", {}, {}}, {"b", {}, {}}}, PlotOptions{}) ==
          "nothing to plot: no points\n");
    CHECK(render_plot({{"a", {0, 1}, {nan, nan}}}, PlotOptions{}) ==
          "nothing to plot: all values are NaN or infinite\n");
    PlotOptions o;
    o.x_min = 5;
    CHECK(render_plot({{"a", {0, 1}, {0, 1}}}, o) == "nothing to plot: no points at x >= 5\n");
    o.x_max = 6;
    CHECK(render_plot({{"a", {0, 1}, {0, 1}}}, o) ==
          "nothing to plot: no points in the x range [5, 6]\n");
    o.x_max = 4;
    CHECK(render_plot({{"a", {0, 1}, {0, 1}}}, o) ==
          "nothing to plot: the x range [5, 4] is empty\n");
}

TEST_CASE("plot: mismatched sizes and a non-finite x range are the caller's errors") {
    CHECK_THROWS_AS(render_plot({{"a", {0, 1}, {0}}}, PlotOptions{}), std::invalid_argument);
    PlotOptions o;
    o.x_max = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(render_plot({{"a", {0, 1}, {0, 1}}}, o), std::invalid_argument);
}

TEST_CASE("plot: a single point is one marker in the middle") {
    PlotOptions o = ascii(41, 9);
    Drawn d = read_plot(render_plot({{"p", {3}, {2}}}, o), o.height, false, o.width);
    int count = 0;
    for (int r = 0; r < d.rows(); ++r)
        for (int c = 0; c < d.cols(); ++c) count += d.on[r][c];
    CHECK(count == 1);
    CHECK(d.on[4][static_cast<size_t>(std::lround((d.cols() - 1) / 2.0))]);
}

TEST_CASE("plot: golden of a small ASCII plot") {
    PlotSeries line{"y", {0, 0.5, 1}, {0, 0.5, 1}};
    PlotOptions o = ascii(30, 5);
    CHECK(render_plot({line}, o) ==
          "1.0 +                     ****\n"
          "    |               ******\n"
          "0.5 +         ******\n"
          "    |   ******\n"
          "0.0 +***\n"
          "    ++-----------+-----------+\n"
          "    0.0         0.5        1.0\n"
          "             time [s]\n"
          "* y  (min 0, max 1)\n");
}
