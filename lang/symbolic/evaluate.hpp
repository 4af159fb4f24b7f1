// Numeric evaluation of a DAG node, for tests (finite differences), the numeric choice of dummy
// derivatives at the start point, and the initialization guess. The runtime compiles instead.
#pragma once

#include "lang/symbolic/dag.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace lbrm::symbolic {

struct EvalPoint {
    std::span<const double> symbols;  ///< value of symbol s is symbols[s]
    double time = 0;
    /// Evaluates a user-function call: outputs of `function` at `args` (arrays row-major,
    /// concatenated in input order), returned as all outputs concatenated row-major in output
    /// order. Unset: calls evaluate to NaN.
    std::function<std::vector<double>(std::int32_t function, std::span<const double> args)> call;
    /// Index of the first element of output `output` in what `call` returns. Unset: every
    /// output is taken as a scalar (index = output).
    std::function<std::int64_t(std::int32_t function, std::int32_t output)> output_offset;
    /// pre(x): value of the symbol before the event; unset means the current value.
    std::span<const double> pre_symbols;
};

/// Value of `root` at `at`. Comparisons, logic give 1/0; Event operators evaluate as outside an
/// event (edge/change false, initial() false unless `initial` is set, sample false). Domain
/// errors give NaN, never raise.
double evaluate(const Dag& dag, NodeId root, const EvalPoint& at, bool initial = false);

/// Evaluates many roots sharing one memo (faster than separate calls for a system).
void evaluate_all(const Dag& dag, std::span<const NodeId> roots, const EvalPoint& at,
                  std::span<double> out, bool initial = false);

}  // namespace lbrm::symbolic
