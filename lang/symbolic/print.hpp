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
    /// Output slot name for multi-output calls; unset: `[o]`-style suffix.
    std::function<std::string(std::int32_t function, std::int32_t output)> output;
};

std::string to_string(const Dag& dag, NodeId root, const PrintNames& names);

}  // namespace lbrm::symbolic
