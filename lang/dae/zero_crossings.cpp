// Zero crossings: the relations whose change of value is an event (Modelica 3.6 section 8.5),
// collected once so that the runtime can watch their sign. A relation generates events when it
// is outside noEvent(...) and depends on a continuous-time value (a continuous unknown, a state,
// time): relations of discrete variables and parameters change only at events anyway. The
// event-triggering functions ceil, floor, integer, div, mod and rem (section 3.7.1.1) of a
// continuous argument are collected too (the node itself: an event where its value jumps).
// Sources: the continuous equations and the when-conditions. smooth(...) is not treated
// specially (Modelica allows, not requires, omitting its events).
#include "lang/dae/reduce_internal.hpp"

#include <unordered_map>
#include <unordered_set>

namespace lbrm::dae::detail {

namespace {

class Collector {
public:
    Collector(Dae& dae, const Classified& cls) : dae_(dae), cls_(cls) {}

    void walk(NodeId root) {
        if (root == symbolic::kNoNode) return;
        const symbolic::Dag& dag = dae_.system.dag;
        std::vector<NodeId> stack{root};
        while (!stack.empty()) {
            NodeId n = stack.back();
            stack.pop_back();
            if (!visited_.insert(n).second) continue;
            const symbolic::Node& node = dag.node(n);
            if (node.kind == symbolic::Kind::Fn &&
                static_cast<symbolic::Fn>(node.op) == symbolic::Fn::NoEvent)
                continue;
            if (node.kind == symbolic::Kind::Compare && continuous(n)) add(n);
            if (node.kind == symbolic::Kind::Fn && triggers_events(static_cast<symbolic::Fn>(node.op)) &&
                continuous(n))
                add(n);
            for (NodeId c : dag.children(n)) stack.push_back(c);
        }
    }

private:
    static bool triggers_events(symbolic::Fn f) {
        using symbolic::Fn;
        return f == Fn::Ceil || f == Fn::Floor || f == Fn::Integer || f == Fn::Div ||
               f == Fn::Mod || f == Fn::Rem;
    }

    void add(NodeId n) {
        if (added_.insert(n).second) dae_.zero_crossings.push_back(n);
    }

    // Does n depend on time or a continuous unknown (not through pre)? Iterative, memoized.
    bool continuous(NodeId root) {
        const symbolic::Dag& dag = dae_.system.dag;
        if (auto it = memo_.find(root); it != memo_.end()) return it->second;
        std::vector<std::pair<NodeId, bool>> stack{{root, false}};
        while (!stack.empty()) {
            auto [n, expanded] = stack.back();
            stack.pop_back();
            if (memo_.count(n)) continue;
            const symbolic::Node& node = dag.node(n);
            if (node.kind == symbolic::Kind::Time) {
                memo_[n] = true;
                continue;
            }
            if (node.kind == symbolic::Kind::Symbol) {
                memo_[n] = cls_.of(node.symbol) == SymbolClass::Continuous;
                continue;
            }
            if (node.kind == symbolic::Kind::Event &&
                static_cast<symbolic::EventOp>(node.op) == symbolic::EventOp::Pre) {
                memo_[n] = false;
                continue;
            }
            if (!expanded) {
                stack.push_back({n, true});
                for (NodeId c : dag.children(n))
                    if (!memo_.count(c)) stack.push_back({c, false});
                continue;
            }
            bool any = false;
            for (NodeId c : dag.children(n)) any = any || memo_[c];
            memo_[n] = any;
        }
        return memo_[root];
    }

    Dae& dae_;
    const Classified& cls_;
    std::unordered_set<NodeId> visited_, added_;
    std::unordered_map<NodeId, bool> memo_;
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
