// The REPL's commands about simulation results: simulate, variables, print, values, plot, save.
#include "runtime/cli/interrupt.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/options.hpp"
#include "runtime/cli/progress_bar.hpp"
#include "runtime/cli/repl/repl_internal.hpp"
#include "runtime/cli/repl/terminal_plot.hpp"
#include "runtime/cli/run_settings.hpp"
#include "runtime/cli/run_summary.hpp"
#include "runtime/eval/compiled_model.hpp"
#include "runtime/solve/simulate.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <regex>

namespace lbrm::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::optional<double> number_option(const ParsedOptions& o, const char* name,
                                    syntax::Diagnostics& diags) {
    std::optional<std::string> text = o.value(name);
    if (!text) return std::nullopt;
    char* end = nullptr;
    double v = std::strtod(text->c_str(), &end);
    if (end == text->c_str() || *end != '\0' || !std::isfinite(v)) {
        diags.error("L041", {}, fmt::format("`--{}` needs a number, not `{}`", name, *text));
        return std::nullopt;
    }
    return v;
}

/// `--from T0`, `--to T1` and the command's own options.
std::vector<OptionSpec> with_time_window(std::vector<OptionSpec> own) {
    own.push_back({"from", 0, "T0", false, "from time T0"});
    own.push_back({"to", 0, "T1", false, "up to time T1"});
    return own;
}

}  // namespace

bool ReplSession::cmd_simulate(const Args& args, const std::string&) {
    ParseResult parsed = parse_options(args, simulation_options(), 0, 0);
    if (parsed.error) {
        error("L031", parsed.error->message,
              parsed.error->hint.empty() ? "`help simulate` lists the options" : parsed.error->hint);
        return false;
    }
    if (!need_model()) return false;
    Clock::time_point begin = Clock::now();
    std::optional<flat::FlatModel> model = flatten_current();
    if (!model) return false;
    std::string problem;
    std::optional<RunSettings> settings =
        read_run_settings(*parsed.options, model->experiment, current_, problem);
    if (!settings) {
        error("L041", problem);
        return false;
    }
    if (problem = apply_value_overrides(*model, settings->values); !problem.empty()) {
        error("L042", problem);
        return false;
    }
    std::optional<dae::Dae> reduced = reduce_model(std::move(*model), ws_->diags);
    if (!reduced || ws_->diags.has_errors()) return false;
    std::optional<eval::CompiledModel> compiled = eval::compile(*reduced, ws_->diags);
    if (!compiled || ws_->diags.has_errors()) return false;
    double translation_seconds = seconds_since(begin);

    auto run = std::make_unique<LastRun>(LastRun{current_, ResultTable(*reduced)});
    const solve::SimulationOptions& sim = settings->simulation;
    ProgressBar progress(err_, settings_.interactive && isatty(STDERR_FILENO), sim.start_time,
                         sim.stop_time);
    TableObserver observer(run->table, progress);
    solve::SimulationResult result;
    Clock::time_point sim_begin = Clock::now();
    {
        // Ctrl-C stops the run and keeps its rows; at a terminal a second one must not end the
        // session, in a script it ends the process as in `lbrm run`
        InterruptGuard guard(settings_.interactive ? InterruptGuard::Second::Ignored
                                                   : InterruptGuard::Second::EndsProcess);
        result = solve::simulate(*reduced, *compiled, sim, observer, ws_->diags);
    }
    InterruptGuard::reset();
    progress.clear();
    double simulation_seconds = seconds_since(sim_begin);

    out_ << run_headline(current_, sim.start_time, result);
    out_ << fmt::format("  results kept:         {} rows of {} variables\n", run->table.rows(),
                        run->table.names().size() + 1);
    print_run_figures(out_, result.stats, translation_seconds, simulation_seconds);
    if (run->table.rows() > 0) run_ = std::move(run);
    bool ok = result.status == solve::SimulationStatus::Finished ||
              result.status == solve::SimulationStatus::Terminated;
    if (result.status == solve::SimulationStatus::Interrupted) {
        ws_->diags.warning("N012", {},
                           fmt::format("simulation interrupted at t = {}", result.end_time));
        ok = true;  // the user asked for it; the rows computed are kept
    }
    if (result.status == solve::SimulationStatus::Failed && run_ && run_->model == current_)
        ws_->diags.note({}, fmt::format("the results keep the {} rows computed up to t = {}",
                                        run_->table.rows(), run_->table.times().back()));
    if (parsed.options->has("output") && run_) {
        const std::string& file = settings->output_file;
        if (std::string failure = run_->table.save(file, settings->output_patterns);
            !failure.empty()) {
            error("L040", failure);
            return false;
        }
        out_ << fmt::format("  result file:          {}\n", file);
    }
    return ok;
}

bool ReplSession::need_results() {
    if (run_) return true;
    error("L060", "there are no results yet", "run `simulate` first");
    return false;
}

std::optional<std::vector<std::string>> ReplSession::result_names(const Args& names) {
    bool ok = true;
    for (const std::string& n : names) {
        if (n == "time" || run_->table.has(n)) continue;
        std::optional<std::string> near = closest_match(n, run_->table.names());
        error("L061", fmt::format("`{}` is not in the results of `{}`", n, run_->model),
              near ? fmt::format("did you mean `{}`?", *near)
                   : "`variables REGEX` lists the variables");
        ok = false;
    }
    if (!ok) return std::nullopt;
    return names;
}

bool ReplSession::cmd_variables(const Args& args, const std::string&) {
    if (args.size() > 1) {
        error("L053", "usage: variables [REGEX]");
        return false;
    }
    if (!need_results()) return false;
    std::optional<std::regex> filter;
    try {
        if (!args.empty()) filter.emplace(args[0], std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
        error("L062", fmt::format("invalid regular expression `{}`: {}", args[0], e.what()));
        return false;
    }
    std::size_t shown = 0;
    for (const std::string& n : run_->table.names()) {
        if (filter && !std::regex_search(n, *filter)) continue;
        const std::string& d = run_->table.description(n);
        out_ << "  " << n << (d.empty() ? "" : "  \"" + d + "\"") << "\n";
        ++shown;
    }
    out_ << fmt::format("{} of {} variables of {} ({} rows, t = {} .. {})\n", shown,
                        run_->table.names().size(), run_->model, run_->table.rows(),
                        run_->table.times().front(), run_->table.times().back());
    return true;
}

bool ReplSession::cmd_print(const Args& args, const std::string&) {
    Args names = args;
    std::optional<double> at;
    if (names.size() >= 2 && names[names.size() - 2] == "at") {
        const std::string& text = names.back();
        char* end = nullptr;
        double t = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(t)) {
            error("L041", fmt::format("`at` needs a time in seconds, not `{}`", text));
            return false;
        }
        at = t;
        names.resize(names.size() - 2);
    }
    if (names.empty()) {
        error("L053", "usage: print NAME... [at T]");
        return false;
    }
    if (!need_results() || !result_names(names)) return false;
    const ResultTable& table = run_->table;
    double t = at.value_or(table.times().back());
    if (t < table.times().front() || t > table.times().back()) {
        error("L063", fmt::format("t = {} is outside the results (t = {} .. {})", t,
                                  table.times().front(), table.times().back()));
        return false;
    }
    std::size_t width = 0;
    for (const std::string& n : names) width = std::max(width, n.size());
    for (const std::string& n : names)
        out_ << fmt::format("{:<{}} = {}\n", n, width, *table.value_at(n, t));
    if (at) out_ << fmt::format("(at t = {})\n", t);
    return true;
}

bool ReplSession::cmd_values(const Args& args, const std::string&) {
    std::vector<OptionSpec> specs = with_time_window({{"rows", 0, "N", false, "at most N rows"}});
    ParseResult parsed = parse_options(args, specs, 1, -1);
    if (parsed.error) {
        error("L031", parsed.error->message, "usage: values NAME... [--rows N] [--from T0] [--to T1]");
        return false;
    }
    if (!need_results() || !result_names(parsed.options->positional)) return false;
    std::size_t before = ws_->diags.error_count();
    std::optional<double> from = number_option(*parsed.options, "from", ws_->diags);
    std::optional<double> to = number_option(*parsed.options, "to", ws_->diags);
    std::optional<double> rows_wanted = number_option(*parsed.options, "rows", ws_->diags);
    if (ws_->diags.error_count() != before) return false;
    if (rows_wanted && (*rows_wanted < 2 || *rows_wanted != std::floor(*rows_wanted))) {
        error("L041", "`--rows` needs a whole number of at least 2");
        return false;
    }
    const ResultTable& table = run_->table;
    std::vector<std::size_t> in_range;
    for (std::size_t r = 0; r < table.rows(); ++r) {
        double t = table.times()[r];
        if ((!from || t >= *from) && (!to || t <= *to)) in_range.push_back(r);
    }
    if (in_range.empty()) {
        error("L063", "no rows in that time range");
        return false;
    }
    // at most N rows, evenly spread, the first and the last always shown
    auto limit = static_cast<std::size_t>(rows_wanted.value_or(20));
    std::vector<std::size_t> shown;
    if (in_range.size() <= limit) {
        shown = in_range;
    } else {
        for (std::size_t k = 0; k < limit; ++k)
            shown.push_back(in_range[k * (in_range.size() - 1) / (limit - 1)]);
    }
    const Args& names = parsed.options->positional;
    std::vector<std::vector<double>> columns;
    for (const std::string& n : names) columns.push_back(*table.series(n));
    std::vector<std::size_t> widths;
    widths.push_back(std::max<std::size_t>(4, 12));
    for (const std::string& n : names) widths.push_back(std::max<std::size_t>(n.size(), 13));
    std::string header = fmt::format("{:>{}}", "time", widths[0]);
    for (std::size_t i = 0; i < names.size(); ++i)
        header += fmt::format("  {:>{}}", names[i], widths[i + 1]);
    out_ << header << "\n";
    for (std::size_t r : shown) {
        std::string line = fmt::format("{:>{}.6g}", table.times()[r], widths[0]);
        for (std::size_t i = 0; i < names.size(); ++i)
            line += fmt::format("  {:>{}.7g}", columns[i][r], widths[i + 1]);
        out_ << line << "\n";
    }
    if (shown.size() < in_range.size())
        out_ << fmt::format("({} of {} rows; `--rows N` shows more)\n", shown.size(),
                            in_range.size());
    return true;
}

bool ReplSession::cmd_plot(const Args& args, const std::string&) {
    std::vector<OptionSpec> specs = with_time_window({
        {"width", 0, "W", false, "characters per line"},
        {"height", 0, "H", false, "rows of the plot area"},
        {"ascii", 0, "", false, "ASCII markers"},
        {"unicode", 0, "", false, "braille dots"},
    });
    ParseResult parsed = parse_options(args, specs, 1, -1);
    if (parsed.error) {
        error("L031", parsed.error->message,
              "usage: plot NAME... [--from T0] [--to T1] [--width W] [--height H] [--ascii]");
        return false;
    }
    if (!need_results() || !result_names(parsed.options->positional)) return false;
    std::size_t before = ws_->diags.error_count();
    PlotOptions options;
    options.x_min = number_option(*parsed.options, "from", ws_->diags);
    options.x_max = number_option(*parsed.options, "to", ws_->diags);
    std::optional<double> width = number_option(*parsed.options, "width", ws_->diags);
    std::optional<double> height = number_option(*parsed.options, "height", ws_->diags);
    if (ws_->diags.error_count() != before) return false;
    options.width = width ? static_cast<int>(std::clamp(*width, 1.0, 1000.0))
                          : settings_.plot_width;
    if (height) options.height = static_cast<int>(std::clamp(*height, 1.0, 500.0));
    options.unicode = parsed.options->has("unicode") ||
                      (settings_.unicode_plots && !parsed.options->has("ascii"));
    std::vector<PlotSeries> series;
    for (const std::string& n : parsed.options->positional)
        series.push_back({n, run_->table.times(), *run_->table.series(n)});
    out_ << render_plot(series, options);
    return true;
}

bool ReplSession::cmd_save(const Args& args, const std::string&) {
    if (args.empty()) {
        error("L053", "usage: save FILE.mat|FILE.csv [REGEX]...");
        return false;
    }
    if (!need_results()) return false;
    std::vector<std::string> patterns(args.begin() + 1, args.end());
    if (std::string failure = run_->table.save(args[0], patterns); !failure.empty()) {
        error("L040", failure);
        return false;
    }
    out_ << fmt::format("saved {} rows of {} to {}\n", run_->table.rows(), run_->model, args[0]);
    return true;
}

}  // namespace lbrm::cli
