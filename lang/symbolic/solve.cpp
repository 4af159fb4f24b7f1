// Linear structure in one symbol, and solving for it.
//
// One post-order walk classifies every node under the root: free of s, linear in s (kept as
// coefficient and rest), or nonlinear. Free subtrees are not rebuilt. Linear passes through sums,
// products with one s-dependent factor, if-expressions whose condition is free of s, and the
// identity-valued wrappers noEvent, smooth, homotopy (homotopy(a, b) is linear when both are).
#include "lang/symbolic/solve.hpp"

#include "lang/symbolic/dense_memo.hpp"
#include "lang/symbolic/small_vector.hpp"

#include <unordered_map>
#include <vector>

namespace lbrm::symbolic {

namespace {

struct Form {
    enum class Class { Free, Linear, Nonlinear } cls = Class::Free;
    NodeId coefficient = kNoNode;  ///< Linear only
    NodeId rest = kNoNode;         ///< Linear only
};

class LinearWalk {
public:
    LinearWalk(Dag& dag, std::int32_t s, detail::DenseTable<Form>& memo)
        : d_(dag), s_(s), memo_(memo) {}

    Form run(NodeId root) {
        detail::SmallVector<NodeId, 32> stack;
        stack.push_back(root);
        while (!stack.empty()) {
            const NodeId id = stack.back();
            if (memo_.lookup(id)) {
                stack.pop_back();
                continue;
            }
            const Node n = d_.node(id);
            const bool leaf =
                n.count == 0 || (n.kind == Kind::Event && static_cast<EventOp>(n.op) == EventOp::Pre);
            bool ready = true;
            if (!leaf) {
                for (NodeId c : d_.children(id)) {
                    if (!memo_.lookup(c)) {
                        stack.push_back(c);
                        ready = false;
                    }
                }
            }
            if (!ready) continue;
            stack.pop_back();
            memo_.set(id, leaf ? classify_leaf(id) : combine(id));
        }
        return *memo_.lookup(root);
    }

private:
    Form classify_leaf(NodeId id) const {
        const Node& n = d_.node(id);
        if (n.kind == Kind::Symbol && n.symbol == s_) return {Form::Class::Linear, d_.one(), d_.zero()};
        return {};  // constants, time, other symbols, pre(anything), calls without arguments
    }

    // The coefficient and rest of a child, a free child being 0 * s + child.
    std::pair<NodeId, NodeId> parts(NodeId child) const {
        const Form& f = form(child);
        if (f.cls == Form::Class::Free) return {d_.zero(), child};
        return {f.coefficient, f.rest};
    }

    const Form& form(NodeId child) const { return *memo_.lookup(child); }

    Form combine(NodeId id) {
        const Node n = d_.node(id);
        detail::SmallVector<NodeId, 8> ch;  // a copy: creating nodes may move the child table
        for (NodeId c : d_.children(id)) ch.push_back(c);
        int dependent = 0, nonlinear = 0;
        for (NodeId c : ch) {
            const auto cls = form(c).cls;
            dependent += cls != Form::Class::Free;
            nonlinear += cls == Form::Class::Nonlinear;
        }
        if (dependent == 0) return {};
        const Form bad{Form::Class::Nonlinear};
        if (nonlinear > 0) return bad;
        switch (n.kind) {
        case Kind::Add: {
            detail::SmallVector<NodeId, 8> coefficients, rests;
            for (NodeId c : ch) {
                auto [a, b] = parts(c);
                coefficients.push_back(a);
                rests.push_back(b);
            }
            return {Form::Class::Linear, d_.add(coefficients), d_.add(rests)};
        }
        case Kind::Mul: {
            if (dependent > 1) return bad;  // s * s, s * f(s)
            detail::SmallVector<NodeId, 8> others;
            NodeId a = kNoNode, b = kNoNode;
            for (NodeId c : ch) {
                if (form(c).cls == Form::Class::Free) {
                    others.push_back(c);
                } else {
                    std::tie(a, b) = parts(c);
                }
            }
            const NodeId k = d_.mul(others);
            return {Form::Class::Linear, d_.mul(k, a), d_.mul(k, b)};
        }
        case Kind::If: {
            if (form(ch[0]).cls != Form::Class::Free) return bad;
            auto [a1, b1] = parts(ch[1]);
            auto [a2, b2] = parts(ch[2]);
            return {Form::Class::Linear, d_.if_then_else(ch[0], a1, a2),
                    d_.if_then_else(ch[0], b1, b2)};
        }
        case Kind::Fn: {
            const Fn f = static_cast<Fn>(n.op);
            if (f == Fn::NoEvent) {
                auto [a, b] = parts(ch[0]);
                return {Form::Class::Linear, d_.fn(Fn::NoEvent, a), d_.fn(Fn::NoEvent, b)};
            }
            if (f == Fn::Smooth && form(ch[0]).cls == Form::Class::Free) {
                auto [a, b] = parts(ch[1]);
                return {Form::Class::Linear, d_.fn(Fn::Smooth, ch[0], a), d_.fn(Fn::Smooth, ch[0], b)};
            }
            if (f == Fn::Homotopy) {  // lambda*actual + (1 - lambda)*simplified is linear
                auto [a1, b1] = parts(ch[0]);
                auto [a2, b2] = parts(ch[1]);
                return {Form::Class::Linear, d_.fn(Fn::Homotopy, a1, a2),
                        d_.fn(Fn::Homotopy, b1, b2)};
            }
            return bad;
        }
        default:
            return bad;  // powers, other functions, conditions, calls, arrays
        }
    }

    Dag& d_;
    std::int32_t s_;
    detail::DenseTable<Form>& memo_;
};

bool depends_on_time(const Dag& dag, NodeId root) {
    std::vector<NodeId> stack{root};
    std::unordered_map<NodeId, bool> seen;
    while (!stack.empty()) {
        const NodeId id = stack.back();
        stack.pop_back();
        if (!seen.emplace(id, true).second) continue;
        const Node& n = dag.node(id);
        if (n.kind == Kind::Time) return true;
        // pre(x), sample, edge... change at events: time-varying, so possibly zero
        if (n.kind == Kind::Event) return true;
        for (NodeId c : dag.children(id)) stack.push_back(c);
    }
    return false;
}

}  // namespace

std::optional<LinearForm> linear_form(Dag& dag, NodeId root, std::int32_t s) {
    detail::Lease<detail::DenseTable<Form>> memo;  // linear_form runs per equation and symbol
    LinearWalk walk(dag, s, memo.get());
    const Form f = walk.run(root);
    switch (f.cls) {
    case Form::Class::Free: return LinearForm{dag.zero(), root};
    case Form::Class::Linear: return LinearForm{f.coefficient, f.rest};
    case Form::Class::Nonlinear: return std::nullopt;
    }
    return std::nullopt;
}

Solvability solvability(Dag& dag, NodeId residual, std::int32_t s,
                        const std::function<bool(std::int32_t)>& is_unknown) {
    const auto lf = linear_form(dag, residual, s);
    if (!lf) return Solvability::Nonlinear;
    if (auto c = dag.constant_value(lf->coefficient)) {
        if (*c == 0) return Solvability::None;
        return Solvability::Constant;
    }
    std::vector<std::int32_t> symbols;
    collect_symbols(dag, lf->coefficient, symbols);
    for (std::int32_t x : symbols)
        if (is_unknown(x)) return Solvability::Variable;
    // A coefficient of parameters that still varies with time or at events may cross zero
    // during simulation. (Calls are pure: a call of parameters is a parameter.)
    if (depends_on_time(dag, lf->coefficient)) return Solvability::Variable;
    return Solvability::Parameter;
}

std::optional<NodeId> solve_for(Dag& dag, NodeId residual, std::int32_t s) {
    const auto lf = linear_form(dag, residual, s);
    if (!lf) return std::nullopt;
    if (auto c = dag.constant_value(lf->coefficient); c && *c == 0) return std::nullopt;
    return dag.div(dag.neg(lf->rest), lf->coefficient);
}

}  // namespace lbrm::symbolic
