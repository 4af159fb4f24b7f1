#include "lang/symbolic/rebuild.hpp"

#include "lang/symbolic/dense_memo.hpp"
#include "lang/symbolic/small_vector.hpp"

#include <vector>

namespace lbrm::symbolic {

NodeId rebuild(Dag& dag, NodeId original, std::span<const NodeId> children) {
    const Node n = dag.node(original);
    switch (n.kind) {
    case Kind::Const:
    case Kind::Symbol:
    case Kind::Time:
        return original;
    case Kind::Add: return dag.add(children);
    case Kind::Mul: return dag.mul(children);
    case Kind::Pow: return dag.pow(children[0], children[1]);
    case Kind::Fn: return dag.fn(static_cast<Fn>(n.op), children);
    case Kind::If: return dag.if_then_else(children[0], children[1], children[2]);
    case Kind::Compare: return dag.compare(static_cast<Cmp>(n.op), children[0], children[1]);
    case Kind::And: return dag.logical_and(children);
    case Kind::Or: return dag.logical_or(children);
    case Kind::Not: return dag.logical_not(children[0]);
    case Kind::Event: return dag.event(static_cast<EventOp>(n.op), children);
    case Kind::Call: return dag.call(n.function, n.output, n.element, children);
    case Kind::Array: {
        auto d = dag.dims(original);
        const std::vector<std::int64_t> dims(d.begin(), d.end());  // array() may reallocate
        return dag.array(dims, children);
    }
    }
    return original;
}

NodeId map_leaves(Dag& dag, NodeId root, const std::function<NodeId(NodeId)>& leaf) {
    detail::MemoLease lease;  // `leaf` may walk again (substitute's pre): that gets its own
    detail::DenseMemo& memo = lease.get();
    detail::SmallVector<NodeId, 32> stack;
    stack.push_back(root);
    detail::SmallVector<NodeId, 8> rebuilt;
    while (!stack.empty()) {
        const NodeId id = stack.back();
        if (memo.find(id) != kNoNode) {
            stack.pop_back();
            continue;
        }
        const Node n = dag.node(id);
        const bool is_pre = n.kind == Kind::Event && static_cast<EventOp>(n.op) == EventOp::Pre;
        if (n.count == 0 || is_pre) {
            const NodeId r = leaf(id);
            memo.set(id, r == kNoNode ? id : r);
            stack.pop_back();
            continue;
        }
        bool ready = true;
        for (std::uint32_t i = 0; i < n.count; ++i) {
            const NodeId c = dag.children(id)[i];
            if (memo.find(c) == kNoNode) {
                stack.push_back(c);
                ready = false;
            }
        }
        if (!ready) continue;
        stack.pop_back();
        rebuilt.clear();
        bool changed = false;
        for (NodeId c : dag.children(id)) {
            const NodeId r = memo.find(c);
            rebuilt.push_back(r);
            changed |= r != c;
        }
        memo.set(id, changed ? rebuild(dag, id, rebuilt) : id);
    }
    return memo.find(root);
}

}  // namespace lbrm::symbolic
