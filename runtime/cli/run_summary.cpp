#include "runtime/cli/run_summary.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <ostream>
#include <vector>

namespace lbrm::cli {

namespace {

const char* status_word(solve::SimulationStatus s) {
    switch (s) {
    case solve::SimulationStatus::Finished: return "finished";
    case solve::SimulationStatus::Terminated: return "terminated by terminate()";
    case solve::SimulationStatus::Failed: return "FAILED";
    case solve::SimulationStatus::Interrupted: return "interrupted";
    }
    return "";
}

/// Names of `symbols`, comma-separated, at most `limit` of them then `...`.
std::string name_list(const dae::Dae& d, const std::vector<std::int32_t>& symbols,
                      std::size_t limit = 8) {
    std::string text;
    for (std::size_t i = 0; i < symbols.size() && i < limit; ++i)
        text += (i ? ", " : "") + d.system.symbols[static_cast<std::size_t>(symbols[i])].name;
    if (symbols.size() > limit) text += ", ...";
    return text;
}

}  // namespace

std::string run_headline(const std::string& class_name, double start_time,
                         const solve::SimulationResult& result) {
    return fmt::format("{}: simulated {} .. {} s: {}\n", class_name, start_time, result.end_time,
                       status_word(result.status));
}

void print_run_figures(std::ostream& out, const solve::SimulationStats& st,
                       double translation_seconds, double simulation_seconds) {
    out << fmt::format("  steps:                {}\n", st.steps);
    out << fmt::format("  residual evaluations: {}\n", st.residual_evaluations);
    out << fmt::format("  Jacobian evaluations: {}\n", st.jacobian_evaluations);
    out << fmt::format("  events:               {} state, {} time ({} iterations; {} without "
                       "restarting the integrator)\n",
                       st.state_events, st.time_events, st.event_iterations, st.continued_events);
    if (st.noise_crossings > 0)
        out << fmt::format("  crossings ignored:    {} (within rounding noise of zero)\n",
                           st.noise_crossings);
    if (!st.backend.empty()) out << fmt::format("  programs run on:      {}\n", st.backend);
    out << fmt::format("  translation time:     {:.3f} s\n", translation_seconds);
    out << fmt::format("  simulation time:      {:.3f} s (initialization {:.3f} s)\n",
                       simulation_seconds, st.init_seconds);
}

void print_check_summary(std::ostream& out, const std::string& class_name,
                         const flatten::ModelCounts& counts, const dae::Dae& reduced) {
    std::size_t largest = 0, largest_torn = 0;
    for (const dae::Block& b : reduced.blocks) {
        if (b.symbols.size() <= largest) continue;
        largest = b.symbols.size();
        largest_torn = b.tearing.size();
    }
    out << fmt::format("{}: ok\n", class_name);
    out << fmt::format("  unknowns:          {:>10}\n", counts.unknowns);
    out << fmt::format("  equations:         {:>10}\n", counts.equations);
    out << fmt::format("  states:            {:>10}  (differentiated variables)\n",
                       counts.states);
    out << fmt::format("  parameters:        {:>10}\n", counts.parameters);
    out << fmt::format("  initial equations: {:>10}\n", counts.initial_equations);
    out << "after reduction:\n";
    out << fmt::format("  aliases:           {:>10}\n", reduced.aliases.size());
    out << fmt::format("  selected states:   {:>10}  {}\n", reduced.states.size(),
                       name_list(reduced, reduced.states));
    out << fmt::format("  dummy derivatives: {:>10}  {}\n", reduced.dummy_derivatives.size(),
                       name_list(reduced, reduced.dummy_derivatives));
    out << fmt::format("  blocks:            {:>10}  (largest {} unknowns, torn to {})\n",
                       reduced.blocks.size(), largest, largest_torn);
    out << fmt::format("  solver unknowns:   {:>10}  (states and algebraic tearing "
                       "variables)\n",
                       reduced.states.size() + reduced.algebraic_components.size());
}

}  // namespace lbrm::cli
