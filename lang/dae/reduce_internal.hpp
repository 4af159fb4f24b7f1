// What the passes of reduce() share (not part of the contract): the classification of symbols,
// the derivative rules of one system, the causalization of a square system into blocks, and the
// helpers that name symbols and equations in diagnostics.
//
// The passes run in reduce.cpp in this order: lower, alias, classify, structure (matching with
// Dulmage-Mendelsohn diagnostics), index reduction (Pantelides + dummy derivatives), BLT +
// causalization (tearing), Jacobian, initialization problem, zero crossings.
#pragma once

#include "lang/dae/dae.hpp"
#include "lang/dae/reduce.hpp"
#include "lang/graph/bipartite.hpp"
#include "lang/graph/blt.hpp"
#include "lang/symbolic/differentiate.hpp"
#include "lang/symbolic/function_derivative.hpp"
#include "lang/symbolic/print.hpp"
#include "lang/symbolic/solve.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lbrm::dae::detail {

class Stopwatch {
public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_;
};

/// How a symbol takes part in the continuous system.
enum class SymbolClass : std::uint8_t {
    Known,       ///< parameter, input, alias, or a discrete variable assigned in a when-clause
    Continuous,  ///< a Real unknown or a derivative: a column of matching and index reduction
    Discrete,    ///< a discrete unknown given by an equation outside when (e.g. `b = x > 0`)
};

/// The classification of symbols and the incidence of the equations, computed once after alias
/// elimination (and extended as index reduction adds derivatives and equations).
struct Classified {
    std::vector<SymbolClass> klass;        ///< by symbol
    std::vector<char> when_assigned;       ///< by symbol
    std::vector<char> aliased;             ///< by symbol: eliminated by alias elimination
    std::vector<std::vector<std::int32_t>> incidence;  ///< by equation: its unknown symbols
    /// Derivatives that aliases refer to (`v = der(x)` eliminated v): they must be computed even
    /// when no equation uses them, so index reduction gives them columns.
    std::vector<std::int32_t> alias_derivatives;

    SymbolClass of(std::int32_t s) const {
        return static_cast<std::size_t>(s) < klass.size() ? klass[static_cast<std::size_t>(s)]
                                                          : SymbolClass::Continuous;
    }
    bool unknown(std::int32_t s) const { return of(s) != SymbolClass::Known; }
};

Classified classify(const EquationSystem& sys, const std::vector<Alias>& aliases,
                    const std::vector<ScalarEquation>& equations);

/// The unknown symbols of `root` under `cls` (the incidence of an equation).
std::vector<std::int32_t> unknowns_of(const symbolic::Dag& dag, NodeId root, const Classified& cls);

/// The variable a derivative is of, followed to the end (`der(der(x))` -> x).
std::int32_t base_symbol(const EquationSystem& sys, std::int32_t s);

/// DerivativeRules of one system: der(s) is the symbol `der(s)` (created on demand, reported to
/// `on_new_derivative`), parameters, inputs and discrete variables have derivative 0, user
/// functions are derived by FunctionDeriver (annotation or derived algorithm).
class ReductionRules final : public symbolic::FunctionDeriverRules {
public:
    explicit ReductionRules(EquationSystem& sys)
        : symbolic::FunctionDeriverRules(sys.model), sys_(sys) {}
    std::optional<std::int32_t> time_derivative(std::int32_t s) override;
    bool is_discrete(std::int32_t s) const override;

    std::function<void(std::int32_t derivative_symbol)> on_new_derivative;
    /// Set after classification: variables assigned in when-clauses are discrete too.
    const Classified* classified = nullptr;
    /// The first top-level input a time derivative was asked for (-1: none); the caller resets
    /// it before a differentiation and reports it as a failure.
    std::int32_t failed_input = -1;

private:
    EquationSystem& sys_;
};

// ---------------------------------------------------------------------------------------------
// Naming things in diagnostics and printouts.

symbolic::PrintNames print_names(const EquationSystem& sys);
/// `lhs = 0` text of a residual, shortened to about `max_chars`.
std::string residual_text(const EquationSystem& sys, NodeId residual, std::size_t max_chars = 120);
/// "`x^2 - 4 = 0` in `a.b`" for a note about an equation.
std::string describe_equation(const EquationSystem& sys, const ScalarEquation& eq);
/// The flat equation `eq` comes from as the user wrote it (`2 * x = time`), shortened to about
/// `max_chars`; empty when it has none (differentiated, generated) or is no `lhs = rhs`.
std::string source_text(const EquationSystem& sys, const ScalarEquation& eq,
                        std::size_t max_chars = 120);
/// "`a`, `b`, `c` and 4 more".
std::string name_list(const EquationSystem& sys, const std::vector<std::int32_t>& symbols,
                      std::size_t max_names = 8);

// ---------------------------------------------------------------------------------------------
// Forward-mode chain rule on the DAG: the derivatives of a value with respect to a set of seeds
// (tearing variables, IDA components) through assignments done before.

/// Derivatives by seed index, sorted by seed, no zero entries.
using SparseDerivative = std::vector<std::pair<std::int32_t, NodeId>>;

/// d(root) = sum over the symbols s of root of (d root / d s) * derivative_of(s); symbols whose
/// derivative_of is null or empty do not depend on the seeds. `failed` is set when a partial
/// derivative cannot be formed (a Boolean, a function without derivative).
///
/// Canonical products and sums are flat, so a chain v_k := f(v_{k-1}) would give derivatives
/// with k factors each, built in O(k): quadratic over the chain. Entries larger than
/// kMaxDerivativeSize (children over two levels) are dropped and their seeds appended to
/// `oversized` (the caller treats them numerically), which keeps the pass linear.
/// `symbols_of_root`: collect_symbols(root) when the caller has it already.
inline constexpr std::size_t kMaxDerivativeSize = 64;
/// A root whose distinct nodes times its symbols that depend on the seeds exceed this is not
/// differentiated at all: its seeds all go to `oversized`. (A gradient() row of a criterion
/// through an arm's inverse dynamics has some 3e3 nodes and 21 such symbols: its partial
/// derivatives took 10 s to build and were then dropped as oversized; the largest root of the
/// examples otherwise is 3.6e3 nodes of one symbol.)
inline constexpr std::size_t kMaxDifferentiationWork = 1 << 13;
SparseDerivative chain_rule(symbolic::Dag& dag, symbolic::DerivativeRules& rules, NodeId root,
                            const std::function<const SparseDerivative*(std::int32_t)>& derivative_of,
                            bool& failed, std::vector<std::int32_t>& oversized,
                            const std::vector<std::int32_t>* symbols_of_root = nullptr);

// ---------------------------------------------------------------------------------------------
// Passes.

/// Matching of the equations to the unknowns with each derivative merged into its base variable
/// (the structural test of Pantelides' theorem): on failure, the Dulmage-Mendelsohn parts name
/// the over-determined equations (G001, also equations left without unknowns) and the
/// under-determined variables (G002). Returns false if an error was reported.
/// On success, `matched[row]` is the variable (not derivative) the row was matched to.
bool check_structure(const EquationSystem& sys, const std::vector<ScalarEquation>& equations,
                     const Classified& cls, syntax::Diagnostics& diags, PassReport& report,
                     std::vector<std::int32_t>& matched);

struct IndexReduction {
    bool ok = false;
    std::vector<std::int32_t> states;       ///< symbols, ascending
    std::vector<std::int32_t> dummies;      ///< der(v) of model variables v that are no states
    /// Higher derivatives index reduction made (der(der(x))) that are no state derivatives:
    /// algebraic too (role DummyDerivative), not listed in Dae::dummy_derivatives.
    std::vector<std::int32_t> higher_dummies;
    /// States whose derivative is a state too (x and der(x) both integrated).
    std::vector<std::int32_t> higher_order;
    std::vector<std::int32_t> algebraic;    ///< the other continuous unknowns of the final system
    std::int32_t differentiations = 0;
};

/// Pantelides and dummy derivatives over the continuous rows (index 1 systems take a fast path:
/// a perfect matching of the highest derivatives). Differentiated equations are appended to
/// `equations` (and their incidence to cls). Reports G010-G019 and R040-R049.
/// `matched` is check_structure's: rows matched to a discrete unknown stay out.
IndexReduction reduce_index(EquationSystem& sys, std::vector<ScalarEquation>& equations,
                            Classified& cls, ReductionRules& rules,
                            const std::vector<std::int32_t>& matched, syntax::Diagnostics& diags,
                            PassReport& report);

/// A square system to causalize: rows are residuals, columns unknown symbols.
struct CausalSystem {
    std::vector<NodeId> residuals;          ///< by row
    std::vector<std::int32_t> equation_of;  ///< by row: the equation id kept in blocks
    std::vector<std::int32_t> column_symbol;
    graph::Bipartite incidence;             ///< rows x columns
    /// Columns the integrator gives (state derivatives): they must be tearing variables of
    /// Residual blocks. Empty = none.
    std::vector<char> given;
    std::vector<char> discrete;             ///< by column: must be assigned explicitly
    /// A matching to start from (perfect when the caller already has one), or empty.
    graph::Matching warm;
    std::function<Span(std::int32_t row)> span_of;
    std::function<std::string(std::int32_t row)> describe_row;
};

struct CausalStats {
    std::int32_t explicit_blocks = 0, linear_blocks = 0, residual_blocks = 0;
    std::int64_t loop_unknowns = 0, torn_unknowns = 0;
    double blt_seconds = 0, tearing_seconds = 0;
};

/// Linear forms of residuals in symbols, computed once per (residual, symbol): the DAE and the
/// initialization problem causalize mostly the same equations.
class LinearForms {
public:
    /// The linear form of `residual` in s, or nullopt when it is not linear in s.
    std::optional<symbolic::LinearForm> get(symbolic::Dag& dag, NodeId residual, std::int32_t s);
    /// residual = 0 solved for s (-rest / coefficient), or nullopt when not linear in s or the
    /// coefficient is the constant 0.
    std::optional<NodeId> solve(symbolic::Dag& dag, NodeId residual, std::int32_t s);

private:
    // One open-addressing table for both (a node-based map allocated per entry and dominated
    // the scalar blocks of large models).
    struct Entry {
        std::uint64_t key = kEmpty;
        symbolic::LinearForm form;         ///< coefficient kNoNode: nonlinear
        NodeId solution = symbolic::kNoNode;
        bool has_form = false, has_solution = false;
    };
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
    static std::uint64_t key(NodeId residual, std::int32_t s) {
        return (static_cast<std::uint64_t>(residual) << 32) | static_cast<std::uint32_t>(s);
    }
    Entry& entry(std::uint64_t k);
    std::vector<Entry> table_;  // size a power of two, at most half full
    std::size_t used_ = 0;
};

/// A BLT known beforehand (the initialization problem reuses the DAE's, see init_problem.cpp):
/// the blocks in solving order over the rows and columns of the CausalSystem, and by block a
/// causalized Block to copy as it is (null: causalize that block).
struct KnownBlt {
    std::vector<graph::Block> order;
    std::vector<const Block*> ready;
};

/// Perfect matching, BLT (Tarjan), then each block: scalar blocks solved with solve_for when
/// explicit, loops torn (Cellier) with solvability from symbolic::solvability; linear loops
/// become Linear blocks (matrix from total partial derivatives), the others Residual blocks.
/// Reports G040-G049. Returns nullopt on error. With `known`, its order replaces matching and
/// BLT (it must be a valid BLT of `system`); `order_out`, if given, receives the BLT used, one
/// graph::Block per returned Block.
std::optional<std::vector<Block>> causalize(EquationSystem& sys, ReductionRules& rules,
                                            LinearForms& forms, const CausalSystem& system,
                                            std::int32_t max_tearing_block,
                                            syntax::Diagnostics& diags, CausalStats& stats,
                                            const KnownBlt* known = nullptr,
                                            std::vector<graph::Block>* order_out = nullptr);

/// dF/dy and dF/dy' of the Residual blocks' rows (dae.hpp), forward mode through the blocks.
void build_jacobian(Dae& dae, ReductionRules& rules);

/// The DAE's causalization as the initialization problem may reuse it: the columns of its
/// CausalSystem (rows are Dae::equations) and the BLT that gave Dae::blocks.
struct DaeBlt {
    std::vector<std::int32_t> column_symbol;
    std::vector<graph::Block> order;
};

/// Modelica 8.6 initialization (G030-G039). Returns false on error. `dae_blt` (optional) lets
/// the common case (no initial equations, fixed start values only on states) take the DAE's
/// BLT and copy its blocks instead of matching and causalizing again.
bool build_init_problem(Dae& dae, const Classified& cls, ReductionRules& rules, LinearForms& forms,
                        const ReduceOptions& options, syntax::Diagnostics& diags,
                        PassReport& report, const DaeBlt* dae_blt = nullptr);

/// Relations outside noEvent (and event-generating functions) of equations and when-conditions.
void collect_zero_crossings(Dae& dae, const Classified& cls);

}  // namespace lbrm::dae::detail
