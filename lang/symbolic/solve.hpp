// Solving one equation for one symbol, and the linear structure of an expression in a symbol:
// what BLT causalization, tearing (which incidences are explicitly solvable) and alias
// elimination need.
#pragma once

#include "lang/symbolic/dag.hpp"

#include <cstdint>
#include <functional>
#include <optional>

namespace lbrm::symbolic {

/// `root` written as coefficient * s + rest, with coefficient and rest free of s.
struct LinearForm {
    NodeId coefficient = kNoNode;
    NodeId rest = kNoNode;
};

/// The linear form of `root` in s, or nullopt when root is not linear in s (s inside a
/// nonlinear function, a power, a product with itself, an if-condition, a call argument...).
/// A root free of s gives coefficient 0.
std::optional<LinearForm> linear_form(Dag& dag, NodeId root, std::int32_t s);

/// How an equation residual = 0 can be solved for s.
enum class Solvability {
    None,         ///< s does not occur
    Nonlinear,    ///< not linear in s: needs Newton (a tearing residual)
    Variable,     ///< linear with a coefficient that may be zero at run time (depends on unknowns)
    Parameter,    ///< linear with a coefficient that depends only on parameters (non-zero assumed)
    Constant,     ///< linear with a non-zero constant coefficient
};
/// `is_unknown(symbol)` says which symbols are unknowns of the system (others are parameters or
/// known inputs: coefficients depending only on them are Parameter).
Solvability solvability(Dag& dag, NodeId residual, std::int32_t s,
                        const std::function<bool(std::int32_t)>& is_unknown);

/// s = -rest / coefficient for residual = 0 when linear in s; nullopt otherwise, or when the
/// coefficient is the constant 0.
std::optional<NodeId> solve_for(Dag& dag, NodeId residual, std::int32_t s);

}  // namespace lbrm::symbolic
