// Causalization: a square system -> blocks evaluated one after the other (dae.hpp).
//
// A perfect matching (Hopcroft-Karp) and Tarjan's BLT give the blocks. A scalar block is an
// explicit assignment when the equation is linear in its variable (-rest / coefficient of its
// linear form, as symbolic::solve_for; linear forms are memoized across systems); a loop is torn (Cellier's heuristic, graph::tear) with the incidences that can be solved explicitly
// (solvability Constant or Parameter: the coefficient cannot vanish at run time) as the allowed
// assignments. The torn loop is Linear when its residuals are affine in the tearing variables
// (the total derivatives through the loop's assignments are free of the loop's unknowns): the
// matrix is those derivatives, or, when they are too large to write out, the matrix is assembled
// at run time from evaluations of the loop (linearity then checked structurally). Otherwise it
// is a Residual block, whose tearing variables the integrator (or Newton at initialization)
// iterates on.
//
// Variables the integrator gives (state derivatives, `CausalSystem::given`) are never assigned:
// they are kept out of the solvable incidences, so tearing must make them tearing variables. A
// Residual block that holds one gives a row of F per residual; a Linear block solves them with
// its other unknowns and gives the row y' - z per state derivative (the ODE form).
#include "lang/dae/reduce_internal.hpp"
#include "lang/graph/blt.hpp"
#include "lang/graph/dulmage_mendelsohn.hpp"
#include "lang/graph/matching.hpp"
#include "lang/graph/tearing.hpp"
#include "lang/symbolic/solve.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <functional>
#include <unordered_map>

namespace lbrm::dae::detail {

namespace {

bool is_explicitly_solvable(symbolic::Solvability s) {
    return s == symbolic::Solvability::Constant || s == symbolic::Solvability::Parameter;
}

class Causalizer {
public:
    Causalizer(EquationSystem& sys, ReductionRules& rules, LinearForms& forms,
               const CausalSystem& system, std::int32_t max_tearing_block,
               syntax::Diagnostics& diags, CausalStats& stats, const KnownBlt* known)
        : sys_(sys), rules_(rules), forms_(forms), cs_(system), max_tearing_(max_tearing_block), diags_(diags),
          stats_(stats), known_(known) {
        unknown_.assign(sys.symbols.size(), 0);
        mark_.assign(sys.symbols.size(), 0);
        for (std::int32_t s : cs_.column_symbol) unknown_[static_cast<std::size_t>(s)] = 1;
        is_unknown_ = [this](std::int32_t s) {
            return static_cast<std::size_t>(s) < unknown_.size() &&
                   unknown_[static_cast<std::size_t>(s)];
        };
    }

    std::optional<std::vector<Block>> run(std::vector<graph::Block>* order_out) {
        const graph::Bipartite& g = cs_.incidence;
        Stopwatch blt_time;
        std::vector<graph::Block> computed;
        if (!known_) {
            graph::Matching m =
                graph::maximum_matching(g, cs_.warm.var_of.empty() ? nullptr : &cs_.warm);
            if (!m.perfect()) {
                report_singular(m);
                return std::nullopt;
            }
            computed = graph::blt(g, m);
        }
        const std::vector<graph::Block>& order = known_ ? known_->order : computed;
        stats_.blt_seconds = blt_time.seconds();

        Stopwatch tearing_time;
        build_solvable(order);
        std::vector<Block> blocks;
        blocks.reserve(order.size());
        bool ok = true;
        for (std::size_t k = 0; k < order.size(); ++k) {
            const graph::Block& b = order[k];
            std::optional<Block> block;
            if (const Block* ready = this->ready(k)) {
                block = *ready;
                if (ready->symbols.size() > 1) {
                    stats_.loop_unknowns += static_cast<std::int64_t>(ready->symbols.size());
                    stats_.torn_unknowns += static_cast<std::int64_t>(ready->tearing.size());
                }
            } else {
                block = b.rows.size() == 1 ? scalar_block(b.rows[0], b.columns[0]) : loop_block(b);
            }
            if (!block) {
                ok = false;
                continue;
            }
            switch (block->kind) {
            case BlockKind::Explicit: ++stats_.explicit_blocks; break;
            case BlockKind::Linear: ++stats_.linear_blocks; break;
            case BlockKind::Residual: ++stats_.residual_blocks; break;
            }
            blocks.push_back(std::move(*block));
        }
        stats_.tearing_seconds = tearing_time.seconds();
        if (!ok) return std::nullopt;
        if (order_out) *order_out = known_ ? known_->order : std::move(computed);
        return blocks;
    }

private:
    const Block* ready(std::size_t k) const {
        return known_ && k < known_->ready.size() ? known_->ready[k] : nullptr;
    }
    std::int32_t symbol(std::int32_t c) const {
        return cs_.column_symbol[static_cast<std::size_t>(c)];
    }
    bool given(std::int32_t c) const {
        return !cs_.given.empty() && cs_.given[static_cast<std::size_t>(c)];
    }
    bool discrete(std::int32_t c) const {
        return !cs_.discrete.empty() && cs_.discrete[static_cast<std::size_t>(c)];
    }
    NodeId residual(std::int32_t r) const { return cs_.residuals[static_cast<std::size_t>(r)]; }
    const std::string& name(std::int32_t c) const {
        return sys_.symbols[static_cast<std::size_t>(symbol(c))].name;
    }

    void report_singular(const graph::Matching& m) {
        graph::DulmageMendelsohn dm = graph::dulmage_mendelsohn(cs_.incidence, m);
        std::vector<std::int32_t> vars;
        for (std::int32_t c : dm.free_columns) vars.push_back(symbol(c));
        Span span = dm.free_rows.empty() ? Span{} : cs_.span_of(dm.free_rows.front());
        diags_.error("G042", span,
                     fmt::format("the system to solve is structurally singular: {} equations "
                                 "cannot be matched, and {} variables have no equation{}",
                                 dm.free_rows.size(), dm.free_columns.size(),
                                 vars.empty() ? "" : ": " + name_list(sys_, vars)));
        for (std::size_t i = 0; i < dm.over_rows.size() && i < 20; ++i)
            diags_.note(cs_.span_of(dm.over_rows[i]),
                        fmt::format("over-determined equation {}", cs_.describe_row(dm.over_rows[i])));
    }

    /// Below this fraction of a row's largest constant coefficient, a coefficient is rounding
    /// noise (a few units of the last place of double precision).
    static constexpr double noise_ratio = 1e-14;

    /// The coefficient of column c in row r when it is a constant, else nullopt.
    std::optional<double> constant_coefficient(std::int32_t r, std::int32_t c) {
        std::optional<symbolic::LinearForm> lf =
            symbolic::linear_form(sys_.dag, residual(r), symbol(c));
        if (!lf) return std::nullopt;
        return sys_.dag.constant_value(lf->coefficient);
    }

    // The explicitly solvable incidences of the rows of loops (other rows stay empty).
    void build_solvable(const std::vector<graph::Block>& order) {
        std::vector<std::vector<std::int32_t>> rows(static_cast<std::size_t>(cs_.incidence.rows));
        std::vector<char> in_block(static_cast<std::size_t>(cs_.incidence.columns), 0);
        for (std::size_t k = 0; k < order.size(); ++k) {
            const graph::Block& b = order[k];
            if (b.rows.size() < 2 || ready(k)) continue;
            for (std::int32_t c : b.columns) in_block[static_cast<std::size_t>(c)] = 1;
            for (std::int32_t r : b.rows) {
                // A constant coefficient within rounding noise of the row's largest one (the
                // 2e-23 of a rotation matrix typed from a URDF's rpy) is no pivot: solving for
                // it would divide by noise, so tearing must not assign through it.
                std::vector<std::pair<std::int32_t, double>> candidates;
                double largest = 0;
                for (std::int32_t c : cs_.incidence.row(r)) {
                    std::optional<double> coefficient = constant_coefficient(r, c);
                    if (coefficient) largest = std::max(largest, std::abs(*coefficient));
                    if (!in_block[static_cast<std::size_t>(c)] || given(c)) continue;
                    if (!is_explicitly_solvable(
                            symbolic::solvability(sys_.dag, residual(r), symbol(c), is_unknown_)))
                        continue;
                    candidates.emplace_back(c, coefficient ? std::abs(*coefficient) : -1.0);
                }
                for (const auto& [c, size] : candidates)
                    if (size < 0 || size >= noise_ratio * largest)
                        rows[static_cast<std::size_t>(r)].push_back(c);
            }
            for (std::int32_t c : b.columns) in_block[static_cast<std::size_t>(c)] = 0;
        }
        solvable_ = graph::Bipartite::from_rows(cs_.incidence.columns, rows);
    }

    std::optional<Block> scalar_block(std::int32_t r, std::int32_t c) {
        Block block;
        const std::int32_t s = symbol(c);
        block.symbols = {s};
        // One linear form decides both: explicit when linear in s with a coefficient that is not
        // the constant 0. A coefficient that depends on unknowns (`x * y = 1` for y) is still
        // solved explicitly: a zero there is a singular point of the model, which the run-time
        // reports with the equation's span.
        if (!given(c)) {
            if (auto value = forms_.solve(sys_.dag, residual(r), s)) {
                block.kind = BlockKind::Explicit;
                block.inner.push_back({s, *value, cs_.equation_of[static_cast<std::size_t>(r)]});
                return block;
            }
            if (discrete(c)) {
                diags_.error("G040", cs_.span_of(r),
                             fmt::format("unsupported: the discrete variable `{}` cannot be "
                                         "solved for explicitly from {}",
                                         name(c), cs_.describe_row(r)));
                return std::nullopt;
            }
        }
        block.kind = BlockKind::Residual;
        block.tearing = {s};
        block.residuals = {residual(r)};
        block.residual_equations = {cs_.equation_of[static_cast<std::size_t>(r)]};
        const auto lf = forms_.get(sys_.dag, residual(r), s);
        const auto coefficient = lf ? sys_.dag.constant_value(lf->coefficient) : std::nullopt;
        if (!lf || (coefficient && *coefficient == 0.0)) {
            block.nonlinear = true;
        } else if (!coefficient) {
            mark(block.symbols, 1);
            block.nonlinear = depends_on_marked(lf->coefficient);
            mark(block.symbols, 0);
        }
        return block;
    }

    // Marks of the symbols of the block being built (mark_ is all zero between blocks).
    void mark(const std::vector<std::int32_t>& symbols, char value) {
        for (std::int32_t s : symbols) mark_[static_cast<std::size_t>(s)] = value;
    }
    bool marked(std::int32_t s) const {
        return static_cast<std::size_t>(s) < mark_.size() && mark_[static_cast<std::size_t>(s)];
    }
    bool depends_on_marked(NodeId node) {
        scratch_.clear();
        symbolic::collect_symbols(sys_.dag, node, scratch_);
        for (std::int32_t s : scratch_)
            if (marked(s)) return true;
        return false;
    }

    std::optional<Block> loop_block(const graph::Block& b) {
        Block block;
        for (std::int32_t c : b.columns) block.symbols.push_back(symbol(c));
        stats_.loop_unknowns += static_cast<std::int64_t>(b.columns.size());

        graph::TearingInput in;
        in.incidence = &cs_.incidence;
        in.solvable = &solvable_;
        in.max_block_size = max_tearing_;
        graph::Tearing t = graph::tear(b, in);
        stats_.torn_unknowns += static_cast<std::int64_t>(t.tearing_columns.size());

        bool ok = true;
        for (std::int32_t c : t.tearing_columns)
            if (discrete(c)) {
                diags_.error("G040", cs_.span_of(b.rows.front()),
                             fmt::format("unsupported: the discrete variable `{}` is part of an "
                                         "algebraic loop of {} equations and cannot be solved "
                                         "for explicitly",
                                         name(c), b.rows.size()));
                ok = false;
            }
        for (std::size_t k = 0; k < t.inner_rows.size(); ++k) {
            const std::int32_t r = t.inner_rows[k], c = t.inner_columns[k];
            auto value = forms_.solve(sys_.dag, residual(r), symbol(c));
            if (!value) {
                diags_.error("G049", cs_.span_of(r),
                             fmt::format("internal: tearing assigned `{}` from {}, which cannot "
                                         "be solved for it",
                                         name(c), cs_.describe_row(r)));
                ok = false;
                continue;
            }
            block.inner.push_back({symbol(c), *value, cs_.equation_of[static_cast<std::size_t>(r)]});
        }
        if (!ok) return std::nullopt;
        for (std::int32_t c : t.tearing_columns) block.tearing.push_back(symbol(c));
        for (std::int32_t r : t.residual_rows) {
            block.residuals.push_back(residual(r));
            block.residual_equations.push_back(cs_.equation_of[static_cast<std::size_t>(r)]);
        }

        mark(block.symbols, 1);
        // Unmarked on every return (a copy: `block` may be moved out before this runs).
        struct Unmark {
            Causalizer* self;
            std::vector<std::int32_t> symbols;
            ~Unmark() { self->mark(symbols, 0); }
        } unmark{this, block.symbols};
        const bool untorn = static_cast<std::int32_t>(b.rows.size()) > max_tearing_;
        if (untorn) {
            // No dense matrix for a loop this large: it stays a Residual block (the integrator's
            // sparse Jacobian solves it); linearity is checked equation by equation.
            block.kind = BlockKind::Residual;
            for (std::size_t i = 0; i < block.residuals.size() && !block.nonlinear; ++i) {
                std::vector<std::int32_t> syms;
                symbolic::collect_symbols(sys_.dag, block.residuals[i], syms);
                for (std::int32_t s : syms) {
                    if (!marked(s)) continue;
                    auto lf = forms_.get(sys_.dag, block.residuals[i], s);
                    if (!lf || depends_on_marked(lf->coefficient)) {
                        block.nonlinear = true;
                        break;
                    }
                }
            }
            return block;
        }

        // d residual / d tearing through the inner assignments (forward mode).
        std::unordered_map<std::int32_t, SparseDerivative> d;
        for (std::size_t j = 0; j < block.tearing.size(); ++j)
            d[block.tearing[j]] = {{static_cast<std::int32_t>(j), sys_.dag.one()}};
        auto lookup = [&d](std::int32_t s) -> const SparseDerivative* {
            auto it = d.find(s);
            return it == d.end() ? nullptr : &it->second;
        };
        bool failed = false;
        std::vector<std::int32_t> oversized;
        // (the first oversized entry decides: the matrix will not be written out, so the rest
        // of the chain rule, quadratic in a long chain, is not worked out; a 7-joint arm's
        // translation spent 96 % of its time here)
        for (const Assignment& a : block.inner) {
            if (rules_.is_discrete(a.symbol)) continue;  // piecewise constant: derivative 0
            d[a.symbol] = chain_rule(sys_.dag, rules_, a.value, lookup, failed, oversized);
            if (!oversized.empty() || failed) break;
        }
        const std::size_t n = block.tearing.size();
        std::vector<NodeId> matrix(n * n, sys_.dag.zero());
        for (std::size_t i = 0; i < n && oversized.empty() && !failed; ++i)
            for (const auto& [j, entry] :
                 chain_rule(sys_.dag, rules_, block.residuals[i], lookup, failed, oversized))
                matrix[i * n + static_cast<std::size_t>(j)] = entry;
        if (!oversized.empty() && !failed) {
            // The matrix would be too large to write out (a long chain inside the loop, like the
            // Newton-Euler equations of a multibody system). If the loop is affine in its
            // unknowns, the run time assembles the matrix column by column from n + 1
            // evaluations of the loop; otherwise the integrator iterates on it.
            if (n <= kMaxAssembledLinear && affine_loop(block)) {
                block.kind = BlockKind::Linear;
                block.matrix.clear();
                return block;
            }
            block.kind = BlockKind::Residual;
            block.nonlinear = true;
            return block;
        }
        bool linear = !failed;
        for (std::size_t k = 0; k < matrix.size() && linear; ++k)
            if (!sys_.dag.is_constant(matrix[k]) && depends_on_marked(matrix[k]))
                linear = false;
        // A linear loop holding state derivatives is solved like any other (the ODE form: each
        // state derivative among its tearing variables adds the row y' - z to F), so that the
        // integrator sees neither its unknowns nor its algebraic variables.
        if (!linear) {
            block.kind = BlockKind::Residual;
            block.nonlinear = true;
            return block;
        }
        // A matrix of constants can be checked now: a singular one is an error of the model
        // (equations that are linearly dependent, like `x + y = 1; 2*x + 2*y = 3`).
        bool all_constant = true;
        for (NodeId e : matrix) all_constant = all_constant && sys_.dag.is_constant(e);
        if (all_constant) {
            Eigen::MatrixXd a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j)
                    a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                        *sys_.dag.constant_value(matrix[i * n + j]);
            Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
            if (lu.rank() < static_cast<Eigen::Index>(n)) {
                diags_.error("G041", cs_.span_of(t.residual_rows.front()),
                             fmt::format("singular linear system: the {} equations of this "
                                         "loop are linearly dependent in {}",
                                         b.rows.size(), name_list(sys_, block.symbols)));
                for (std::size_t i = 0; i < b.rows.size() && i < 20; ++i)
                    diags_.note(cs_.span_of(b.rows[i]),
                                fmt::format("equation {}", cs_.describe_row(b.rows[i])));
                return std::nullopt;
            }
        }
        block.kind = BlockKind::Linear;
        block.matrix = std::move(matrix);
        return block;
    }

    // Whether the loop's residuals are affine in its tearing variables through the inner
    // assignments, decided structurally where the symbolic matrix is too large to build: sums of
    // affine terms, products with at most one factor that depends on the loop, powers and
    // functions of loop-free arguments, if-expressions with loop-free conditions. Conservative:
    // `x * x / x` is not recognized.
    bool affine_loop(const Block& block) {
        const symbolic::Dag& dag = sys_.dag;
        std::unordered_map<NodeId, std::uint8_t> memo;  // bit 0: depends on the loop, bit 1: affine
        std::unordered_map<std::int32_t, bool> symbol_affine;
        for (std::int32_t z : block.tearing) symbol_affine[z] = true;
        const std::function<std::uint8_t(NodeId)> visit = [&](NodeId id) -> std::uint8_t {
            if (auto it = memo.find(id); it != memo.end()) return it->second;
            const symbolic::Node& nd = dag.node(id);
            constexpr std::uint8_t kDep = 1, kAffine = 2, kFree = kAffine;
            std::uint8_t out = kFree;
            auto kids = dag.children(id);
            auto all = [&](bool need_affine) {
                std::uint8_t r = kFree;
                for (NodeId c : kids) {
                    const std::uint8_t k = visit(c);
                    if (k & kDep) r |= kDep;
                    if (need_affine && !(k & kAffine)) r &= static_cast<std::uint8_t>(~kAffine);
                }
                return r;
            };
            switch (nd.kind) {
            case symbolic::Kind::Const:
            case symbolic::Kind::Time: out = kFree; break;
            case symbolic::Kind::Symbol:
                if (!marked(nd.symbol)) {
                    out = kFree;
                } else {
                    auto it = symbol_affine.find(nd.symbol);
                    out = static_cast<std::uint8_t>(kDep | (it != symbol_affine.end() && it->second ? kAffine : 0));
                }
                break;
            case symbolic::Kind::Add: out = all(true); break;
            case symbolic::Kind::Mul: {
                int dependent = 0;
                bool affine = true;
                for (NodeId c : kids) {
                    const std::uint8_t k = visit(c);
                    if (k & kDep) ++dependent;
                    affine = affine && (k & kAffine);
                }
                out = static_cast<std::uint8_t>((dependent ? kDep : 0) | (affine && dependent <= 1 ? kAffine : 0));
                break;
            }
            case symbolic::Kind::Pow: {
                const std::uint8_t base = visit(kids[0]), exponent = visit(kids[1]);
                const auto e = dag.constant_value(kids[1]);
                if (!(base & kDep) && !(exponent & kDep)) out = kFree;
                else if (e && *e == 1.0) out = base;
                else out = kDep;
                break;
            }
            case symbolic::Kind::Fn: {
                const auto f = static_cast<symbolic::Fn>(nd.op);
                if (f == symbolic::Fn::NoEvent) out = visit(kids[0]);
                else if (f == symbolic::Fn::Smooth) out = visit(kids[1]);
                else out = (all(false) & kDep) ? kDep : kFree;
                break;
            }
            case symbolic::Kind::If: {
                const std::uint8_t c = visit(kids[0]);
                if (c & kDep) { out = kDep; break; }
                const std::uint8_t a = visit(kids[1]), b = visit(kids[2]);
                out = static_cast<std::uint8_t>(((a | b) & kDep) | (a & b & kAffine));
                break;
            }
            default: out = (all(false) & kDep) ? kDep : kFree; break;
            }
            memo.emplace(id, out);
            return out;
        };
        for (const Assignment& a : block.inner) {
            const std::uint8_t k = visit(a.value);
            symbol_affine[a.symbol] = (k & 2) != 0 && !rules_.is_discrete(a.symbol);
        }
        for (NodeId r : block.residuals)
            if (!(visit(r) & 2)) return false;
        return true;
    }
    /// Loops with more tearing variables than this are not assembled at run time: each column
    /// costs one evaluation of the whole loop.
    static constexpr std::size_t kMaxAssembledLinear = 64;

    EquationSystem& sys_;
    ReductionRules& rules_;
    LinearForms& forms_;
    const CausalSystem& cs_;
    std::int32_t max_tearing_;
    syntax::Diagnostics& diags_;
    CausalStats& stats_;
    const KnownBlt* known_;
    std::vector<char> unknown_;
    std::vector<char> mark_;
    std::function<bool(std::int32_t)> is_unknown_;
    graph::Bipartite solvable_;
    std::vector<std::int32_t> scratch_;
};

}  // namespace

LinearForms::Entry& LinearForms::entry(std::uint64_t k) {
    if (2 * (used_ + 1) > table_.size()) {
        std::vector<Entry> old = std::move(table_);
        table_.assign(std::max<std::size_t>(1024, 2 * old.size()), Entry{});
        used_ = 0;
        for (const Entry& e : old)
            if (e.key != kEmpty) entry(e.key) = e;
    }
    const std::size_t mask = table_.size() - 1;
    // Fibonacci hashing: the top bits of the product depend on every bit of the key.
    const int bits = std::countr_zero(table_.size());
    std::size_t i = static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> (64 - bits));
    while (table_[i].key != kEmpty && table_[i].key != k) i = (i + 1) & mask;
    if (table_[i].key == kEmpty) {
        table_[i].key = k;
        ++used_;
    }
    return table_[i];
}

std::optional<symbolic::LinearForm> LinearForms::get(symbolic::Dag& dag, NodeId residual,
                                                      std::int32_t s) {
    Entry& e = entry(key(residual, s));
    if (!e.has_form) {
        auto lf = symbolic::linear_form(dag, residual, s);
        e.form = lf ? *lf : symbolic::LinearForm{};
        e.has_form = true;
    }
    if (e.form.coefficient == symbolic::kNoNode) return std::nullopt;
    return e.form;
}

std::optional<NodeId> LinearForms::solve(symbolic::Dag& dag, NodeId residual, std::int32_t s) {
    const std::uint64_t k = key(residual, s);
    {
        const Entry& e = entry(k);
        if (e.has_solution) {
            if (e.solution == symbolic::kNoNode) return std::nullopt;
            return e.solution;
        }
    }
    NodeId value = symbolic::kNoNode;
    if (auto lf = get(dag, residual, s)) {
        // The common coefficients +-1 and constants take one DAG operation, not three.
        auto c = dag.constant_value(lf->coefficient);
        if (!c) value = dag.div(dag.neg(lf->rest), lf->coefficient);
        else if (*c == -1.0) value = lf->rest;
        else if (*c == 1.0) value = dag.neg(lf->rest);
        else if (*c != 0.0) value = dag.mul(dag.constant(-1.0 / *c), lf->rest);
    }
    Entry& e = entry(k);  // get() may have grown the table
    e.solution = value;
    e.has_solution = true;
    if (value == symbolic::kNoNode) return std::nullopt;
    return value;
}

std::optional<std::vector<Block>> causalize(EquationSystem& sys, ReductionRules& rules,
                                            LinearForms& forms, const CausalSystem& system,
                                            std::int32_t max_tearing_block,
                                            syntax::Diagnostics& diags, CausalStats& stats,
                                            const KnownBlt* known,
                                            std::vector<graph::Block>* order_out) {
    return Causalizer(sys, rules, forms, system, max_tearing_block, diags, stats, known)
        .run(order_out);
}

}  // namespace lbrm::dae::detail
