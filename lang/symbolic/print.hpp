// Readable text of a DAG node, Modelica syntax with minimal parentheses: sums print `a - b` for a
// negative coefficient, products `a / b` for negative exponents, `sqrt`, `noEvent`, `if ... then
// ... else ...`, `pre(x)`, user calls `f(x, y)` (with `[k]`/`.out` suffixes for an element or a
// non-first output). Stable: golden tests print it.
#pragma once

#include "lang/symbolic/dag.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace lbrm::symbolic {

struct PrintNames {
    std::function<std::string(std::int32_t symbol)> symbol;      ///< e.g. `der(x)`, `a.b[2]`
    std::function<std::string(std::int32_t function)> function;  ///< qualified name; unset: `f3`
    /// Output slot name for multi-output calls; unset: `.out<o+1>` (1-based like Modelica).
    std::function<std::string(std::int32_t function, std::int32_t output)> output;
    /// Is that output an array (so element 0 still prints `[1]`)? Unset: an element suffix
    /// `[element+1]` is printed only for element > 0.
    std::function<bool(std::int32_t function, std::int32_t output)> output_is_array;
};

// Unset `symbol` prints `s<k>`. Constants print in shortest round-trip form (`0.1`, `3`,
// `1e+20`); a non-finite one, which has no Modelica literal, prints `inf` or `nan`. Output
// suffixes come after the call: `f(x).name[2]`. Iterative: any depth; a DAG prints as its tree
// (shared subexpressions are repeated).

std::string to_string(const Dag& dag, NodeId root, const PrintNames& names);

}  // namespace lbrm::symbolic
