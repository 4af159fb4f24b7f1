// Zero crossings: the relations whose change of value is an event (Modelica 3.6 section 8.5),
// collected once so that the runtime can watch their sign. A relation generates events when it
// is outside noEvent(...) and depends on a continuous-time value (a continuous unknown, a state,
// time): relations of discrete variables and parameters change only at events anyway. The
// event-triggering functions ceil, floor, integer, div, mod and rem (section 3.7.1.1) of a
// continuous argument are collected too (the node itself: an event where its value jumps).
// Sources: the continuous equations and the when-conditions. smooth(...) is not treated
// specially (Modelica allows, not requires, omitting its events).
#include "lang/dae/reduce_internal.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::dae::detail {

namespace {

class Collector {
public:
    Collector(Dae& dae, const Classified& cls)
        : dae_(dae), cls_(cls), visited_(dae.system.dag.size(), 0), added_(dae.system.dag.size(), 0),
          memo_(dae.system.dag.size(), kUnknown) {}

    void walk(NodeId root) {
        if (root == symbolic::kNoNode) return;
        const symbolic::Dag& dag = dae_.system.dag;
        std::vector<NodeId> stack{root};
        while (!stack.empty()) {
            NodeId n = stack.back();
            stack.pop_back();
            if (visited_[n]) continue;
            visited_[n] = 1;
            const symbolic::Node& node = dag.node(n);
            if (node.kind == symbolic::Kind::Fn &&
                static_cast<symbolic::Fn>(node.op) == symbolic::Fn::NoEvent)
                continue;
            if (node.kind == symbolic::Kind::Compare && continuous(n)) add(n);
            if (node.kind == symbolic::Kind::Fn && triggers_events(static_cast<symbolic::Fn>(node.op)) &&
                continuous(n))
                add(n);
            for (NodeId c : dag.children(n))
                if (!visited_[c]) stack.push_back(c);
        }
    }

private:
    static bool triggers_events(symbolic::Fn f) {
        using symbolic::Fn;
        return f == Fn::Ceil || f == Fn::Floor || f == Fn::Integer || f == Fn::Div ||
               f == Fn::Mod || f == Fn::Rem;
    }

    void add(NodeId n) {
        if (added_[n]) return;
        added_[n] = 1;
        dae_.zero_crossings.push_back(n);
    }

    // Does n depend on time or a continuous unknown (not through pre)? Iterative, memoized.
    bool continuous(NodeId root) {
        const symbolic::Dag& dag = dae_.system.dag;
        if (memo_[root] != kUnknown) return memo_[root];
        std::vector<std::pair<NodeId, bool>>& stack = stack_;
        stack.assign(1, {root, false});
        while (!stack.empty()) {
            auto [n, expanded] = stack.back();
            stack.pop_back();
            if (memo_[n] != kUnknown) continue;
            const symbolic::Node& node = dag.node(n);
            if (node.kind == symbolic::Kind::Time) {
                memo_[n] = 1;
                continue;
            }
            if (node.kind == symbolic::Kind::Symbol) {
                memo_[n] = cls_.of(node.symbol) == SymbolClass::Continuous;
                continue;
            }
            if (node.kind == symbolic::Kind::Event &&
                static_cast<symbolic::EventOp>(node.op) == symbolic::EventOp::Pre) {
                memo_[n] = 0;
                continue;
            }
            if (!expanded) {
                stack.push_back({n, true});
                for (NodeId c : dag.children(n))
                    if (memo_[c] == kUnknown) stack.push_back({c, false});
                continue;
            }
            std::int8_t any = 0;
            for (NodeId c : dag.children(n)) any = static_cast<std::int8_t>(any | memo_[c]);
            memo_[n] = any;
        }
        return memo_[root] == 1;
    }

    static constexpr std::int8_t kUnknown = -1;
    Dae& dae_;
    const Classified& cls_;
    // By node (the DAG does not grow while collecting).
    std::vector<char> visited_, added_;
    std::vector<std::int8_t> memo_;  // kUnknown, 0 or 1
    std::vector<std::pair<NodeId, bool>> stack_;
};

}  // namespace

void collect_zero_crossings(Dae& dae, const Classified& cls) {
    dae.zero_crossings.clear();
    Collector c(dae, cls);
    for (const ScalarEquation& eq : dae.equations) c.walk(eq.residual);
    for (const WhenClause& w : dae.system.whens)
        for (const WhenClause::Branch& b : w.branches) c.walk(b.condition);
}

}  // namespace lbrm::dae::detail
