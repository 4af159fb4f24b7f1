// The settings of `lbrm run`: simulation interval, output grid, tolerance, output file and
// variable filter, and the start/parameter values to change, from the command line over the
// model's `annotation(experiment(...))` over the defaults (0..1 s, 500 intervals, 1e-6).
// `-override=a=1,stopTime=2` (OpenModelica's form) sets both kinds.
#pragma once

#include "lang/flatten/flat_model.hpp"
#include "runtime/cli/options.hpp"
#include "runtime/solve/simulate.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

struct ValueOverride {
    std::string name;   ///< a flat variable name, `a.b[2]`
    std::string value;  ///< as written: a number, true/false
    std::string given_as;  ///< `--start-value a.b[2]=3` or `-override`, for messages
};

struct RunSettings {
    solve::SimulationOptions simulation;
    std::string output_file;                   ///< `<Class>_res.mat` by default
    std::vector<std::string> output_patterns;  ///< regular expressions over names; empty: all
    std::vector<ValueOverride> values;
};

/// The options read_run_settings() understands (`lbrm run`'s own and the REPL's `simulate`).
std::vector<OptionSpec> simulation_options();

/// Reads the options (with `experiment` as the defaults below them). A malformed or out-of-range
/// value returns nullopt with `error` set (for L041).
std::optional<RunSettings> read_run_settings(const ParsedOptions& options,
                                             const flat::Experiment& experiment,
                                             const std::string& class_name, std::string& error);

/// Applies `values` to the flat model: a parameter's binding or a variable's start value becomes
/// the given constant. Returns "" or the first problem (an unknown name, with the closest
/// candidate; a constant; a value of the wrong type).
std::string apply_value_overrides(flat::FlatModel& model, const std::vector<ValueOverride>& values);

}  // namespace lbrm::cli
