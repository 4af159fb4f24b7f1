// The reduced DAE: what symbolic reduction hands to the runtime (DESIGN.md "reduced DAE IR").
//
// The runtime integrates F(t, y, y') = 0 with IDA, where y = [states; algebraic tearing
// variables] and y' holds the state derivatives (the derivative of an algebraic component is not
// used). One evaluation at (t, y, y') runs `blocks` in order:
// - Explicit: one assignment variable := expression of earlier values.
// - Linear: a linear loop solved in place: run `inner` with the tearing variables z set to 0 to
//   get b = -residuals, A = `matrix` (d residual / d z, free of z), solve A z = b, run `inner`
//   again with z.
// - Residual: its tearing variables are IDA components (state derivatives, which y' gives, or
//   algebraic tearing variables, which y gives); `inner` computes the rest, `residuals` are rows
//   of F.
// Every variable is known after the blocks ran, so the F rows are the residuals of the Residual
// blocks in order, and their count equals the number of IDA components.
#pragma once

#include "lang/dae/alias.hpp"
#include "lang/dae/equation_system.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lbrm::dae {

enum class Role {
    State,             ///< integrated by IDA (a differential component of y)
    StateDerivative,   ///< der(state): y' of that component
    DummyDerivative,   ///< a derivative made algebraic by index reduction
    Algebraic,         ///< computed by the blocks (or an algebraic IDA component if tearing)
    Discrete,          ///< changes only at events (when-clauses, or discrete equations)
    Parameter,         ///< symbolic parameter (computed at initialization)
    Input,             ///< given at run time
    Alias,             ///< eliminated: see `aliases`
    Unused,            ///< occurs in no equation (e.g. a folded parameter's symbol)
};

struct Assignment {
    std::int32_t symbol = -1;
    NodeId value = symbolic::kNoNode;
    std::int32_t equation = -1;  ///< into Dae::equations (its span names the source line)
};

enum class BlockKind { Explicit, Linear, Residual };

struct Block {
    BlockKind kind = BlockKind::Explicit;
    std::vector<std::int32_t> symbols;   ///< all unknowns of the block: its size before tearing
    std::vector<std::int32_t> tearing;   ///< tearing variables: its size after tearing
    std::vector<Assignment> inner;       ///< causal part, in evaluation order
    std::vector<NodeId> residuals;       ///< one per tearing variable
    std::vector<std::int32_t> residual_equations;  ///< into Dae::equations, parallel
    /// Linear: row-major |tearing| x |tearing|; empty when too large to write out, then the run
    /// time assembles it from evaluations of the residuals at unit vectors (the loop is affine).
    std::vector<NodeId> matrix;
    bool nonlinear = false;              ///< Residual: some residual is nonlinear in `tearing`
};

/// The initialization problem (Modelica 8.6): the DAE's equations (with the differentiated
/// ones), initial equations, `x = x.start` for fixed = true, and the assumptions added where it
/// was under-determined; solved once at the start time by the blocks in order, with the
/// Residual blocks' tearing variables found by Newton.
struct InitProblem {
    std::vector<Block> blocks;
    std::vector<std::int32_t> unknowns;  ///< all symbols it determines
    /// Symbols whose start value was assumed fixed because the problem was under-determined
    /// (reported as a warning naming them), and the equations left out because it was
    /// over-determined (reported; consistent redundant equations are allowed by Modelica tools
    /// only with a check, so they stay in `redundant` to be checked at run time).
    std::vector<std::int32_t> assumed_fixed;
    std::vector<std::int32_t> redundant_equations;
    /// Its equations that are not in Dae::equations: initial equations, `x = x.start` for
    /// fixed = true, and the assumed ones. Equation ids of `blocks` and `redundant_equations`
    /// below Dae::equations.size() are into Dae::equations, the others into this list (minus
    /// Dae::equations.size()).
    std::vector<ScalarEquation> equations;
};

/// Sizes and times of one pass, for `lbrm flatten --reduced` and `lbrm check --json`.
struct PassReport {
    std::string name;  ///< "lower", "alias", "matching", "index reduction", "blt", "tearing", ...
    std::int64_t unknowns = 0, equations = 0;
    double seconds = 0;
    std::string detail;  ///< one line, e.g. "3 equations differentiated"
};

struct Dae {
    EquationSystem system;        ///< symbols, the DAG, functions; equations after alias elimination
    std::vector<ScalarEquation> equations;  ///< all continuous equations incl. differentiated
    std::vector<Role> roles;      ///< by symbol
    std::vector<Alias> aliases;
    std::vector<std::int32_t> states;       ///< by IDA order
    /// derivatives[i] = der(states[i]); when der(x) is itself a state (a second-order state),
    /// a symbol `$der(x)` of its own with the equation `$der(x) = der(x)` in `equations`.
    std::vector<std::int32_t> derivatives;
    /// der(v) of model variables v that index reduction made algebraic (v is no state then);
    /// the higher derivatives it created (der(der(x))) have role DummyDerivative too but are
    /// not listed here.
    std::vector<std::int32_t> dummy_derivatives;
    std::vector<std::int32_t> algebraic_components;  ///< tearing variables that are IDA components
    std::vector<Block> blocks;
    /// Sparsity of dF/dy and dF/dy' over F rows x IDA components (y = states then algebraic
    /// components), with the symbolic entries (total derivatives through the blocks' assignments;
    /// kNoNode where an entry is structurally zero for that part).
    /// `numeric_y` / `numeric_yp`: the y (y') part of the entry depends on the column through
    /// the solution of a Linear block (or a function without derivative), which has no symbolic
    /// form here; the runtime approximates that part by a finite difference of the whole
    /// residual, and d_y (d_yp) is then not used. `numeric` is either.
    struct JacobianEntry {
        std::int32_t row = 0, column = 0;
        NodeId d_y = symbolic::kNoNode;
        NodeId d_yp = symbolic::kNoNode;
        bool numeric = false;
        bool numeric_y = false, numeric_yp = false;
    };
    std::vector<JacobianEntry> jacobian;
    InitProblem init;
    std::vector<NodeId> zero_crossings;  ///< relations outside noEvent that generate events
    std::vector<PassReport> passes;
};

/// Rows of F a block contributes, in block order: one per residual of a Residual block; one per
/// state derivative among the tearing variables of a Linear block (`y' - z`, the ODE form).
inline std::int32_t block_rows(const Dae& dae, const Block& b) {
    if (b.kind == BlockKind::Residual) return static_cast<std::int32_t>(b.residuals.size());
    if (b.kind != BlockKind::Linear) return 0;
    std::int32_t rows = 0;
    for (std::int32_t s : b.tearing)
        if (dae.roles[static_cast<std::size_t>(s)] == Role::StateDerivative) ++rows;
    return rows;
}

}  // namespace lbrm::dae
