// The symbolic Jacobian of F(t, y, y') = 0 (dae.hpp): for each row of F (a residual of a Residual
// block) its derivatives with respect to the IDA components y (states, then algebraic tearing
// variables) and y' (state derivatives), total derivatives through every assignment the row
// depends on. Forward mode over the blocks in evaluation order: each computed symbol carries its
// sparse derivative with respect to the components (seeds), so the cost is the size of the
// assignments times the number of components each depends on (no pass over all rows x columns).
//
// Derivatives through a Linear block with a constant matrix use A^-1, computed here. Left out:
// derivatives through other Linear blocks (z = A^-1 b has no DAG form), and
// derivatives that would grow past kMaxDerivativeSize (long chains of products, see
// chain_rule); entries reached that way are marked `numeric` for the runtime to approximate.
#include "lang/dae/reduce_internal.hpp"

#include <Eigen/Dense>

#include <algorithm>

namespace lbrm::dae::detail {

namespace {

using SeedSet = std::vector<std::int32_t>;  // sorted, unique

void merge_into(SeedSet& into, const SeedSet& from) {
    if (from.empty()) return;
    SeedSet out;
    out.reserve(into.size() + from.size());
    std::set_union(into.begin(), into.end(), from.begin(), from.end(), std::back_inserter(out));
    into.swap(out);
}

SeedSet seeds_of(const SparseDerivative& d) {
    SeedSet s;
    s.reserve(d.size());
    for (const auto& [seed, node] : d) s.push_back(seed);
    return s;
}

class Forward {
public:
    Forward(Dae& dae, ReductionRules& rules) : dae_(dae), rules_(rules) {
        const std::size_t n = dae.system.symbols.size();
        d_.resize(n);
        numeric_.resize(n);
    }

    void seed(std::int32_t s, std::int32_t index) {
        d_[static_cast<std::size_t>(s)] = {{index, dae_.system.dag.one()}};
        if (static_cast<std::size_t>(s) >= column_of_.size()) column_of_.resize(static_cast<std::size_t>(s) + 1, -1);
        column_of_[static_cast<std::size_t>(s)] = index;
    }

    /// The seed of a state derivative (n_y + its column; seed() recorded it before the blocks ran).
    std::int32_t derivative_column(std::int32_t s) const {
        return static_cast<std::size_t>(s) < column_of_.size() ? column_of_[static_cast<std::size_t>(s)] : -1;
    }
    /// The derivative of a symbol a block computed, and its non-symbolic seeds.
    std::pair<SparseDerivative, SeedSet> solved(std::int32_t s) const {
        return {d_[static_cast<std::size_t>(s)], numeric_[static_cast<std::size_t>(s)]};
    }

    // The derivative of a value, and the seeds it depends on non-symbolically.
    std::pair<SparseDerivative, SeedSet> of(NodeId value) {
        bool failed = false;
        oversized_.clear();
        symbols_.clear();
        symbolic::collect_symbols(dae_.system.dag, value, symbols_);
        SparseDerivative d = chain_rule(
            dae_.system.dag, rules_, value,
            [this](std::int32_t s) -> const SparseDerivative* {
                return &d_[static_cast<std::size_t>(s)];
            },
            failed, oversized_, &symbols_);
        SeedSet numeric(oversized_.begin(), oversized_.end());
        std::sort(numeric.begin(), numeric.end());
        numeric.erase(std::unique(numeric.begin(), numeric.end()), numeric.end());
        for (std::int32_t s : symbols_) {
            merge_into(numeric, numeric_[static_cast<std::size_t>(s)]);
            // A partial derivative that could not be formed: everything that symbol depends on
            // becomes numeric (conservative).
            if (failed) merge_into(numeric, seeds_of(d_[static_cast<std::size_t>(s)]));
        }
        return {std::move(d), std::move(numeric)};
    }

    void assign(std::int32_t s, NodeId value) {
        // A discrete variable is constant between events: derivative 0 (its relation is not
        // differentiated).
        if (rules_.is_discrete(s)) {
            d_[static_cast<std::size_t>(s)].clear();
            numeric_[static_cast<std::size_t>(s)].clear();
            return;
        }
        auto [d, numeric] = of(value);
        d_[static_cast<std::size_t>(s)] = std::move(d);
        numeric_[static_cast<std::size_t>(s)] = std::move(numeric);
    }

    // A Linear block: its unknowns depend on everything its equations depend on, numerically.
    void linear_block(const Block& b) {
        if (constant_linear_block(b)) return;
        SeedSet numeric;
        auto add = [&](NodeId value) {
            symbols_.clear();
            symbolic::collect_symbols(dae_.system.dag, value, symbols_);
            for (std::int32_t s : symbols_) {
                merge_into(numeric, numeric_[static_cast<std::size_t>(s)]);
                merge_into(numeric, seeds_of(d_[static_cast<std::size_t>(s)]));
            }
        };
        for (const Assignment& a : b.inner) add(a.value);
        for (NodeId r : b.residuals) add(r);
        for (NodeId e : b.matrix) add(e);
        for (std::int32_t s : b.symbols) {
            d_[static_cast<std::size_t>(s)].clear();
            numeric_[static_cast<std::size_t>(s)] = numeric;
        }
    }

private:
    // A Linear block with a constant matrix A (the common case: circuits, rigid couplings):
    // A z + r0(p) = 0 gives dz = -A^-1 dr0, where dr0 is the residuals' derivative with z held
    // fixed (through the inner assignments); A^-1 is computed now. Larger blocks, or matrices
    // that depend on parameters, are left numeric (A^-1 has no DAG form).
    bool constant_linear_block(const Block& b) {
        symbolic::Dag& dag = dae_.system.dag;
        const std::size_t n = b.tearing.size();
        if (n == 0 || n > kMaxConstantInverse || b.matrix.empty()) return false;
        Eigen::MatrixXd a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) {
                auto v = dag.constant_value(b.matrix[i * n + j]);
                if (!v) return false;
                a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = *v;
            }
        Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
        if (!lu.isInvertible()) return false;
        const Eigen::MatrixXd inverse = lu.inverse();
        for (std::int32_t z : b.tearing) {
            d_[static_cast<std::size_t>(z)].clear();
            numeric_[static_cast<std::size_t>(z)].clear();
        }
        for (const Assignment& as : b.inner) assign(as.symbol, as.value);
        std::vector<std::pair<SparseDerivative, SeedSet>> dr;
        for (NodeId r : b.residuals) dr.push_back(of(r));
        for (std::size_t j = 0; j < n; ++j) {
            SparseDerivative terms;
            SeedSet numeric;
            for (std::size_t k = 0; k < n; ++k) {
                const double c = -inverse(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k));
                if (c == 0.0) continue;
                for (const auto& [seed, node] : dr[k].first)
                    terms.emplace_back(seed, dag.mul(dag.constant(c), node));
                merge_into(numeric, dr[k].second);
            }
            std::stable_sort(terms.begin(), terms.end(),
                             [](const auto& x, const auto& y) { return x.first < y.first; });
            SparseDerivative dz;
            for (std::size_t i = 0; i < terms.size();) {
                std::size_t e = i + 1;
                std::vector<NodeId> parts{terms[i].second};
                while (e < terms.size() && terms[e].first == terms[i].first) parts.push_back(terms[e++].second);
                NodeId sum = parts.size() == 1 ? parts[0] : dag.add(parts);
                if (auto v = dag.constant_value(sum); !(v && *v == 0.0)) dz.emplace_back(terms[i].first, sum);
                i = e;
            }
            d_[static_cast<std::size_t>(b.tearing[j])] = std::move(dz);
            numeric_[static_cast<std::size_t>(b.tearing[j])] = std::move(numeric);
        }
        // The inner assignments again, now with the tearing variables' derivatives.
        for (const Assignment& as : b.inner) assign(as.symbol, as.value);
        return true;
    }
    static constexpr std::size_t kMaxConstantInverse = 32;

    Dae& dae_;
    ReductionRules& rules_;
    std::vector<SparseDerivative> d_;
    std::vector<SeedSet> numeric_;
    std::vector<std::int32_t> symbols_;
    std::vector<std::int32_t> oversized_;
    std::vector<std::int32_t> column_of_;  ///< by symbol: the column seeded for it
};

// Entries of one row by column, y and y' parts of a column in one entry.
void merge_columns(std::vector<Dae::JacobianEntry>& entries) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& x, const auto& y) { return x.column < y.column; });
    std::size_t kept = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (kept > 0 && entries[kept - 1].column == entries[i].column) {
            auto& e = entries[kept - 1];
            if (entries[i].d_y != symbolic::kNoNode) e.d_y = entries[i].d_y;
            if (entries[i].d_yp != symbolic::kNoNode) e.d_yp = entries[i].d_yp;
            e.numeric = e.numeric || entries[i].numeric;
            e.numeric_y = e.numeric_y || entries[i].numeric_y;
            e.numeric_yp = e.numeric_yp || entries[i].numeric_yp;
        } else {
            entries[kept++] = entries[i];
        }
    }
    entries.resize(kept);
}

}  // namespace

void build_jacobian(Dae& dae, ReductionRules& rules) {
    dae.jacobian.clear();
    const auto n_states = static_cast<std::int32_t>(dae.states.size());
    const auto n_y = n_states + static_cast<std::int32_t>(dae.algebraic_components.size());
    Forward fw(dae, rules);
    for (std::int32_t i = 0; i < n_states; ++i) {
        fw.seed(dae.states[static_cast<std::size_t>(i)], i);
        fw.seed(dae.derivatives[static_cast<std::size_t>(i)], n_y + i);
    }
    for (std::size_t k = 0; k < dae.algebraic_components.size(); ++k)
        fw.seed(dae.algebraic_components[k], n_states + static_cast<std::int32_t>(k));

    std::int32_t row = 0;
    for (const Block& b : dae.blocks) {
        switch (b.kind) {
        case BlockKind::Explicit:
            for (const Assignment& a : b.inner) fw.assign(a.symbol, a.value);
            break;
        case BlockKind::Linear:
            fw.linear_block(b);
            // the ODE-form rows y'_s - z_s of its state derivatives (dae.hpp block_rows)
            for (std::int32_t s : b.tearing) {
                if (dae.roles[static_cast<std::size_t>(s)] != Role::StateDerivative) continue;
                const std::int32_t column = fw.derivative_column(s);
                auto [d, numeric] = fw.solved(s);
                std::vector<Dae::JacobianEntry> entries;
                for (const auto& [seed, node] : d) {
                    const NodeId minus = dae.system.dag.neg(node);
                    if (seed < n_y) entries.push_back({row, seed, minus, symbolic::kNoNode, false});
                    else entries.push_back({row, seed - n_y, symbolic::kNoNode, minus, false});
                }
                for (std::int32_t seed : numeric)
                    entries.push_back({row, seed < n_y ? seed : seed - n_y, symbolic::kNoNode,
                                       symbolic::kNoNode, true, seed < n_y, seed >= n_y});
                entries.push_back({row, column - n_y, symbolic::kNoNode, dae.system.dag.one(), false});
                merge_columns(entries);
                dae.jacobian.insert(dae.jacobian.end(), entries.begin(), entries.end());
                ++row;
            }
            break;
        case BlockKind::Residual: {
            for (const Assignment& a : b.inner) fw.assign(a.symbol, a.value);
            for (NodeId r : b.residuals) {
                auto [d, numeric] = fw.of(r);
                // Seeds y (column c) and y' (column c - n_y) of one column share an entry.
                std::vector<Dae::JacobianEntry> entries;
                for (const auto& [seed, node] : d) {
                    if (seed < n_y) entries.push_back({row, seed, node, symbolic::kNoNode, false});
                    else entries.push_back({row, seed - n_y, symbolic::kNoNode, node, false});
                }
                for (std::int32_t seed : numeric)
                    entries.push_back({row, seed < n_y ? seed : seed - n_y, symbolic::kNoNode,
                                       symbolic::kNoNode, true, seed < n_y, seed >= n_y});
                merge_columns(entries);
                dae.jacobian.insert(dae.jacobian.end(), entries.begin(), entries.end());
                ++row;
            }
            break;
        }
        }
    }
}

}  // namespace lbrm::dae::detail
