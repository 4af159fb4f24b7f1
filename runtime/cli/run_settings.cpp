#include "runtime/cli/run_settings.hpp"

#include "lang/expr/builder.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <regex>
#include <unordered_map>

namespace lbrm::cli {

namespace {

std::optional<double> parse_number(const std::string& text) {
    double v = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
    return v;
}

/// `a=1,b=2` -> pairs; the value may not contain `,` (OpenModelica's form has the same limit).
bool split_assignments(const std::string& text, std::vector<std::pair<std::string, std::string>>& out) {
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t comma = text.find(',', pos);
        std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        std::size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) return false;
        out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    return true;
}

}  // namespace

std::optional<RunSettings> read_run_settings(const ParsedOptions& options,
                                             const flat::Experiment& experiment,
                                             const std::string& class_name, std::string& error) {
    RunSettings s;
    solve::SimulationOptions& sim = s.simulation;
    sim.start_time = experiment.start_time.value_or(0.0);
    sim.stop_time = experiment.stop_time.value_or(1.0);
    if (experiment.tolerance) sim.tolerance = *experiment.tolerance;
    std::optional<double> interval = experiment.interval;
    std::optional<double> intervals;

    // Settings of -override, by OpenModelica's names; the rest are values.
    std::unordered_map<std::string, std::string> settings;
    for (const std::string& text : options.values("override")) {
        std::vector<std::pair<std::string, std::string>> pairs;
        if (!split_assignments(text, pairs)) {
            error = fmt::format("`-override={}` is not a list of NAME=VALUE separated by commas", text);
            return std::nullopt;
        }
        for (auto& [name, value] : pairs) {
            if (name == "startTime" || name == "stopTime" || name == "tolerance" ||
                name == "stepSize" || name == "numberOfIntervals" || name == "variableFilter")
                settings[name] = value;
            else
                s.values.push_back({name, value, "-override " + name + "=" + value});
        }
    }
    for (const std::string& text : options.values("start-value")) {
        std::size_t eq = text.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
            error = fmt::format("`--start-value {}` is not NAME=VALUE", text);
            return std::nullopt;
        }
        s.values.push_back({text.substr(0, eq), text.substr(eq + 1), "--start-value " + text});
    }

    // Command-line options win over -override settings, which win over the annotation.
    bool bad = false;
    auto number = [&](const std::string& option, const char* setting) -> std::optional<double> {
        std::optional<std::string> text = options.value(option);
        std::string shown = "--" + option;
        if (!text && settings.count(setting)) {
            text = settings[setting];
            shown = fmt::format("-override {}", setting);
        }
        if (!text || bad) return std::nullopt;
        std::optional<double> v = parse_number(*text);
        if (!v) {
            error = fmt::format("`{}` needs a finite number, not `{}`", shown, *text);
            bad = true;
        }
        return v;
    };
    if (auto v = number("start-time", "startTime")) sim.start_time = *v;
    if (auto v = number("stop-time", "stopTime")) sim.stop_time = *v;
    if (auto v = number("tolerance", "tolerance")) sim.tolerance = *v;
    if (auto v = number("output-interval", "stepSize")) interval = *v;
    if (auto v = number("intervals", "numberOfIntervals")) intervals = *v;
    if (bad) return std::nullopt;
    if (options.has("output-interval") && options.has("intervals")) {
        error = "give either `--output-interval` or `--intervals`, not both";
        return std::nullopt;
    }

    if (!(sim.stop_time > sim.start_time)) {
        error = fmt::format("the stop time ({}) must be after the start time ({})", sim.stop_time,
                            sim.start_time);
        return std::nullopt;
    }
    if (!(sim.tolerance > 0 && sim.tolerance < 1)) {
        error = fmt::format("the tolerance must be in (0, 1), not {}", sim.tolerance);
        return std::nullopt;
    }
    double span = sim.stop_time - sim.start_time;
    if (intervals) {
        if (*intervals < 1 || *intervals > 1e8 || std::floor(*intervals) != *intervals) {
            error = fmt::format("`--intervals` needs a whole number from 1 to 1e8, not {}", *intervals);
            return std::nullopt;
        }
        sim.intervals = static_cast<std::int64_t>(*intervals);
    } else if (interval && !options.has("intervals")) {
        if (!(*interval > 0) || span / *interval > 1e8) {
            error = fmt::format("the output interval must be positive and give at most 1e8 "
                                "intervals, not {}", *interval);
            return std::nullopt;
        }
        // a grid that ends at the stop time: round to whole intervals (1e-9 of slack for decimal
        // fractions such as 0.1)
        sim.intervals = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(span / *interval - 1e-9)));
    }

    s.output_file = options.value("output").value_or(class_name + "_res.mat");
    s.output_patterns = options.values("output-variable");
    if (settings.count("variableFilter")) s.output_patterns.push_back(settings["variableFilter"]);
    for (const std::string& pattern : s.output_patterns) {
        try {
            std::regex check(pattern, std::regex::ECMAScript);
        } catch (const std::regex_error& e) {
            error = fmt::format("`--output-variable {}` is not a regular expression: {}", pattern, e.what());
            return std::nullopt;
        }
    }
    if (auto backend = options.value("backend")) {
        if (*backend != "vm" && *backend != "jit") {
            error = fmt::format("`--backend` is `vm` or `jit`, not `{}`", *backend);
            return std::nullopt;
        }
        sim.backend = *backend;
    }
    return s;
}

std::string apply_value_overrides(flat::FlatModel& model, const std::vector<ValueOverride>& values) {
    if (values.empty()) return "";
    std::unordered_map<std::string, std::size_t> by_name;
    for (std::size_t i = 0; i < model.variables.size(); ++i) by_name.emplace(model.variables[i].name, i);
    for (const ValueOverride& o : values) {
        auto it = by_name.find(o.name);
        if (it == by_name.end()) {
            std::vector<std::string> names;
            names.reserve(model.variables.size());
            for (const flat::Variable& v : model.variables) names.push_back(v.name);
            std::string hint;
            if (auto near = closest_match(o.name, names)) hint = fmt::format(" (did you mean `{}`?)", *near);
            return fmt::format("`{}`: the model has no variable `{}`{}", o.given_as, o.name, hint);
        }
        flat::Variable& var = model.variables[it->second];
        if (var.variability == flat::Variability::Constant)
            return fmt::format("`{}`: `{}` is a constant; only parameters and start values can be set",
                               o.given_as, o.name);
        flat::ExprPtr value;
        switch (var.type) {
        case flat::ScalarType::Real:
            if (auto x = parse_number(o.value)) value = expr::real(*x);
            break;
        case flat::ScalarType::Integer:
            if (auto x = parse_number(o.value); x && std::floor(*x) == *x && std::fabs(*x) < 9e15)
                value = expr::integer(static_cast<std::int64_t>(*x));
            break;
        case flat::ScalarType::Boolean:
            if (o.value == "true" || o.value == "false") value = expr::boolean(o.value == "true");
            break;
        default: break;
        }
        if (!value)
            return fmt::format("`{}`: `{}` is not a value for `{}` (a {})", o.given_as, o.value, o.name,
                               var.type == flat::ScalarType::Real      ? "Real number"
                               : var.type == flat::ScalarType::Integer ? "whole number"
                               : var.type == flat::ScalarType::Boolean ? "Boolean: true or false"
                                                                       : "type that cannot be set");
        bool computed_at_init = false;
        if (auto f = var.attributes.find("fixed"); f != var.attributes.end() && f->second) {
            if (const expr::Value* fixed = expr::constant_value(*f->second))
                computed_at_init = fixed->type == flat::ScalarType::Boolean && !fixed->as_bool();
        }
        if (var.variability == flat::Variability::Parameter && !computed_at_init)
            var.binding = value;
        else
            var.attributes["start"] = value;
    }
    return "";
}

std::vector<OptionSpec> simulation_options() {
    return {
        {"start-time", 0, "T0", false, "simulation start time (s)"},
        {"stop-time", 0, "T1", false, "simulation stop time (s)"},
        {"output-interval", 0, "DT", false, "time between output rows (s)"},
        {"intervals", 0, "N", false, "number of output intervals (N + 1 rows, plus events)"},
        {"tolerance", 0, "TOL", false, "relative tolerance of the integration"},
        {"output", 'o', "FILE", false, "result file, .mat or .csv (default <Class>_res.mat)"},
        {"output-variable", 0, "REGEX", true, "write only variables whose names match"},
        {"start-value", 0, "NAME=VALUE", true, "set a start value or a parameter's value"},
        {"override", 0, "a=1,b=2", true, "OpenModelica-style settings and values", true},
        {"backend", 0, "vm|jit", false, "how compiled programs run (default: jit if built)"},
    };
}

}  // namespace lbrm::cli
