// The figures `lbrm run` and the REPL's `simulate` print after a run, and those `lbrm check` and
// the REPL's `check` print for a reduced model: one place, so both say the same.
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/flatten/flatten.hpp"
#include "runtime/solve/simulate.hpp"

#include <iosfwd>
#include <string>

namespace lbrm::cli {

/// `Class: simulated 0 .. 1 s: finished`
std::string run_headline(const std::string& class_name, double start_time,
                         const solve::SimulationResult& result);

/// Steps, evaluations, events, back end and times, one indented line each.
void print_run_figures(std::ostream& out, const solve::SimulationStats& stats,
                       double translation_seconds, double simulation_seconds);

/// `Class: ok` and the sizes before and after reduction.
void print_check_summary(std::ostream& out, const std::string& class_name,
                         const flatten::ModelCounts& counts, const dae::Dae& reduced);

}  // namespace lbrm::cli
