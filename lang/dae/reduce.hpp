// Symbolic reduction: flat model -> reduced DAE (dae.hpp). The passes, each timed and counted in
// Dae::passes: lower, alias elimination, matching (structural singularity: Dulmage-Mendelsohn,
// naming the over- and under-determined equations and variables, G001/G002), index reduction
// (Pantelides + dummy derivatives, G01x), BLT, causalization (solving each scalar block for its
// variable), tearing of loops, Jacobian, initialization problem (G03x).
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <iosfwd>
#include <optional>

namespace lbrm::dae {

struct ReduceOptions {
    std::int32_t max_tearing_block = 2000;  ///< larger loops are not torn
    bool jacobian = true;                   ///< build the symbolic Jacobian
};

/// Reduces `model`. Returns nullopt if an error was reported (structural singularity, index
/// reduction failure, ...); warnings (assumed initial values, start-dependent state selection)
/// do not stop it.
std::optional<Dae> reduce(flat::FlatModel model, syntax::Diagnostics& diags,
                          const ReduceOptions& options = {});

/// The text of `lbrm flatten --reduced`: sizes after each pass, the states chosen (with their
/// stateSelect), dummy derivatives, aliases, every block with its size before and after tearing
/// and its assignments/residuals, and the initialization problem. Stable (golden tests).
void print_reduced(const Dae& dae, std::ostream& out);

/// The JSON object of `lbrm check --json` (keys: model, unknowns, equations, aliases, states
/// (names), dummy_derivatives, blocks [{size, torn, kind}], init {unknowns, assumed_fixed,
/// blocks}, passes [{name, unknowns, equations, seconds}]).
void print_json(const Dae& dae, std::ostream& out);

}  // namespace lbrm::dae
