// The forward-mode chain rule over the DAG (reduce_internal.hpp): what Linear blocks need for
// their matrix (d residual / d tearing through the block's assignments) and the Jacobian for
// its total derivatives (through every block).
#include "lang/dae/reduce_internal.hpp"

#include <algorithm>
#include <unordered_set>

namespace lbrm::dae::detail {

namespace {

// Children of the node and of its children: what one more product or sum with it costs.
std::size_t size_of(const symbolic::Dag& dag, NodeId n) {
    auto ch = dag.children(n);
    std::size_t size = ch.size();
    for (NodeId c : ch) size += dag.children(c).size();
    return size;
}

// The number of distinct nodes of `root`, counting stops past `limit` (returns limit + 1).
std::size_t distinct_nodes(const symbolic::Dag& dag, NodeId root, std::size_t limit) {
    std::unordered_set<NodeId> seen{root};
    std::vector<NodeId> stack{root};
    while (!stack.empty()) {
        NodeId n = stack.back();
        stack.pop_back();
        for (NodeId c : dag.children(n))
            if (seen.insert(c).second) {
                if (seen.size() > limit) return limit + 1;
                stack.push_back(c);
            }
    }
    return seen.size();
}

}  // namespace

SparseDerivative chain_rule(symbolic::Dag& dag, symbolic::DerivativeRules& rules, NodeId root,
                            const std::function<const SparseDerivative*(std::int32_t)>& derivative_of,
                            bool& failed, std::vector<std::int32_t>& oversized,
                            const std::vector<std::int32_t>* symbols_of_root) {
    std::vector<std::int32_t> collected;
    if (!symbols_of_root) {
        symbolic::collect_symbols(dag, root, collected);
        symbols_of_root = &collected;
    }
    SparseDerivative terms;
    std::size_t varying = 0;  // symbols of root that depend on the seeds
    for (std::int32_t s : *symbols_of_root)
        if (const SparseDerivative* ds = derivative_of(s); ds && !ds->empty()) ++varying;
    if (varying > 0 &&
        distinct_nodes(dag, root, kMaxDifferentiationWork / varying) > kMaxDifferentiationWork / varying) {
        // its partial derivatives, each about as large as root, would cost more than they
        // are worth: the whole row is numeric
        for (std::int32_t s : *symbols_of_root)
            if (const SparseDerivative* ds = derivative_of(s))
                for (const auto& [seed, d] : *ds) oversized.push_back(seed);
        return terms;
    }
    for (std::int32_t s : *symbols_of_root) {
        const SparseDerivative* ds = derivative_of(s);
        if (!ds || ds->empty()) continue;
        symbolic::Derivative p = symbolic::partial_derivative(dag, root, s, rules);
        if (!p) {
            failed = true;
            continue;
        }
        if (auto v = dag.constant_value(p.node); v && *v == 0.0) continue;
        for (const auto& [seed, d] : *ds) terms.emplace_back(seed, dag.mul(p.node, d));
    }
    if (terms.size() > 1) {
        std::stable_sort(terms.begin(), terms.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    SparseDerivative out;
    for (std::size_t i = 0; i < terms.size();) {
        std::size_t j = i + 1;
        while (j < terms.size() && terms[j].first == terms[i].first) ++j;
        NodeId sum;
        if (j == i + 1) {
            sum = terms[i].second;
        } else {
            std::vector<NodeId> parts;
            for (std::size_t k = i; k < j; ++k) parts.push_back(terms[k].second);
            sum = dag.add(parts);
        }
        if (auto v = dag.constant_value(sum); !(v && *v == 0.0)) {
            if (size_of(dag, sum) > kMaxDerivativeSize) oversized.push_back(terms[i].first);
            else out.emplace_back(terms[i].first, sum);
        }
        i = j;
    }
    return out;
}

}  // namespace lbrm::dae::detail
