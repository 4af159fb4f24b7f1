// Forward symbolic differentiation over the DAG (rules in differentiate.hpp).
//
// One engine serves d/dt and d/ds: they differ only at the leaves (symbols, time, pre) and at
// delay(). The walk is an explicit post-order over the children each rule needs (an if's
// condition and the non-Real inputs of a call are never differentiated), memoized per node, so a
// shared subexpression is differentiated once and any depth is fine.
#include "lang/symbolic/differentiate.hpp"

#include "lang/symbolic/dense_memo.hpp"
#include "lang/symbolic/small_vector.hpp"

#include <cmath>
#include <numbers>

namespace lbrm::symbolic {

namespace {

enum class Mode { Time, Partial };

class Differentiator {
public:
    /// With the caller's `shared` memo, or else the thread's dense one (`local`).
    Differentiator(Dag& dag, DerivativeRules& rules, Mode mode, std::int32_t s,
                   std::unordered_map<NodeId, NodeId>* shared, detail::DenseMemo* local)
        : d_(dag), rules_(rules), mode_(mode), s_(s), shared_(shared), local_(local) {}

    Derivative run(NodeId root);

private:
    /// Children of `id` whose derivatives the rule for `id` needs; false with failure_ set when
    /// the node cannot be differentiated at all.
    using Children = detail::SmallVector<NodeId, 8>;
    bool needed_children(NodeId id, Children& out);
    /// The derivative of `id`, all needed children's derivatives memoized.
    NodeId derive(NodeId id);
    NodeId der(NodeId child) const { return memo_find(child); }
    /// The memoized derivative of id, or kNoNode.
    NodeId memo_find(NodeId id) const {
        if (!shared_) return local_->find(id);
        auto it = shared_->find(id);
        return it == shared_->end() ? kNoNode : it->second;
    }
    bool memoized(NodeId id) const { return memo_find(id) != kNoNode; }
    void memo_set(NodeId id, NodeId derivative) {
        if (shared_) shared_->emplace(id, derivative);
        else local_->set(id, derivative);
    }
    NodeId c(double v) { return d_.constant(v); }
    bool is_zero(NodeId id) const;
    /// function_derivative(f), asked once per function; nullptr with failure_ set.
    const FunctionDerivative* base_derivative(std::int32_t f);
    static bool takes_derivative(const FunctionDerivative& fd, std::size_t input) {
        return input < fd.derivative_input.size() && fd.derivative_input[input] >= 0;
    }

    Dag& d_;
    DerivativeRules& rules_;
    Mode mode_;
    std::int32_t s_;
    std::unordered_map<NodeId, NodeId>* shared_;
    detail::DenseMemo* local_;
    std::unordered_map<std::int32_t, const FunctionDerivative*> function_derivatives_;
    /// Per call node: the derivative its chain rule uses (the annotation's, or the derived
    /// algorithm when a zeroDerivative argument varies).
    std::unordered_map<NodeId, const FunctionDerivative*> call_derivative_;
    std::string failure_;
};

bool Differentiator::is_zero(NodeId id) const {
    const Node& n = d_.node(id);
    if (n.kind == Kind::Const) return n.value == 0;
    if (n.kind != Kind::Array) return false;
    for (NodeId e : d_.children(id))
        if (!is_zero(e)) return false;  // arrays of arrays do not occur: elements are scalars
    return true;
}

const FunctionDerivative* Differentiator::base_derivative(std::int32_t f) {
    auto [it, inserted] = function_derivatives_.emplace(f, nullptr);
    if (inserted) {
        std::string why;
        it->second = rules_.function_derivative(f, why);
        if (!it->second) {
            function_derivatives_.erase(it);
            failure_ = why.empty() ? "function has no derivative" : why;
            return nullptr;
        }
    }
    return it->second;
}

Derivative Differentiator::run(NodeId root) {
    detail::SmallVector<NodeId, 32> stack;
    stack.push_back(root);
    Children needed;
    while (!stack.empty()) {
        const NodeId id = stack.back();
        if (memoized(id)) {
            stack.pop_back();
            continue;
        }
        needed.clear();
        if (!needed_children(id, needed)) return {kNoNode, failure_};
        bool ready = true;
        for (NodeId ch : needed) {
            if (!memoized(ch)) {
                stack.push_back(ch);
                ready = false;
            }
        }
        if (!ready) continue;
        stack.pop_back();
        const NodeId r = derive(id);
        if (r == kNoNode) return {kNoNode, failure_};
        memo_set(id, r);
    }
    return {memo_find(root), {}};
}

bool Differentiator::needed_children(NodeId id, Children& out) {
    const Node n = d_.node(id);
    auto ch = d_.children(id);
    switch (n.kind) {
    case Kind::Const:
    case Kind::Symbol:
    case Kind::Time:
        return true;
    case Kind::Add:
    case Kind::Mul:
    case Kind::Pow:
    case Kind::Array:
        for (NodeId c : ch) out.push_back(c);
        return true;
    case Kind::If:
        out.push_back(ch[1]);
        out.push_back(ch[2]);
        return true;
    case Kind::Compare:
    case Kind::And:
    case Kind::Or:
    case Kind::Not:
        failure_ = "der of a Boolean expression";
        return false;
    case Kind::Event:
        if (static_cast<EventOp>(n.op) == EventOp::Pre) return true;
        failure_ = "der of a Boolean expression";  // edge, change, sample, initial, terminal
        return false;
    case Kind::Fn:
        switch (static_cast<Fn>(n.op)) {
        case Fn::Sign:
        case Fn::Ceil:
        case Fn::Floor:
        case Fn::Integer:
        case Fn::Div:
            return true;  // piecewise constant: derivative 0 between events
        case Fn::Smooth:
            out.push_back(ch[1]);
            return true;
        case Fn::Delay:
            if (mode_ == Mode::Partial) return true;  // a past value: independent of s now
            out.push_back(ch[0]);
            out.push_back(ch[1]);
            return true;
        default:
            for (NodeId c : ch) out.push_back(c);
            return true;
        }
    case Kind::Call: {
        const FunctionDerivative* base = base_derivative(n.function);
        if (!base) return false;
        // First the inputs the derivative takes, and the zeroDerivative ones, whose derivative
        // must be zero for it to hold.
        bool known = true;
        for (std::size_t i = 0; i < ch.size(); ++i) {
            if (!takes_derivative(*base, i) && !rules_.needs_zero_derivative(n.function, i))
                continue;
            out.push_back(ch[i]);
            known = known && memoized(ch[i]);
        }
        call_derivative_[id] = base;
        if (!known) return true;  // asked again once those are differentiated
        std::vector<bool> nonzero(ch.size(), false);
        bool zero_input_varies = false;
        for (std::size_t i = 0; i < ch.size(); ++i) {
            const bool zero_only =
                !takes_derivative(*base, i) && rules_.needs_zero_derivative(n.function, i);
            if (!takes_derivative(*base, i) && !zero_only) continue;
            nonzero[i] = !is_zero(der(ch[i]));
            zero_input_varies = zero_input_varies || (zero_only && nonzero[i]);
        }
        if (!zero_input_varies) return true;
        // A varying zeroDerivative argument: the annotation does not hold for this call.
        std::string why;
        const FunctionDerivative* alt =
            rules_.function_derivative_for_call(n.function, nonzero, why);
        if (!alt) {
            failure_ = why.empty() ? "function has no derivative for a varying zeroDerivative input"
                                   : why;
            return false;
        }
        call_derivative_[id] = alt;
        out.clear();
        for (std::size_t i = 0; i < ch.size(); ++i)
            if (takes_derivative(*alt, i)) out.push_back(ch[i]);
        return true;
    }
    }
    return true;
}

NodeId Differentiator::derive(NodeId id) {
    const Node n = d_.node(id);
    Children ch;  // a copy: creating nodes may move the child table
    for (NodeId c : d_.children(id)) ch.push_back(c);
    switch (n.kind) {
    case Kind::Const:
        return d_.zero();
    case Kind::Time:
        return mode_ == Mode::Time ? d_.one() : d_.zero();
    case Kind::Symbol:
        if (mode_ == Mode::Partial) return n.symbol == s_ ? d_.one() : d_.zero();
        if (auto ds = rules_.time_derivative(n.symbol)) return d_.symbol(*ds);
        return d_.zero();
    case Kind::Add: {
        Children terms;
        for (NodeId t : ch) terms.push_back(der(t));
        return d_.add(terms);
    }
    case Kind::Mul: {
        // Leibniz: sum over factors with a non-zero derivative of (that derivative times the
        // others). O(k^2) for k varying factors; products are short in models.
        Children terms;
        Children factors;
        for (std::size_t i = 0; i < ch.size(); ++i) {
            const NodeId di = der(ch[i]);
            if (is_zero(di)) continue;
            factors.clear();
            for (std::size_t j = 0; j < ch.size(); ++j)
                if (j != i) factors.push_back(ch[j]);
            factors.push_back(di);
            terms.push_back(d_.mul(factors));
        }
        return d_.add(terms);
    }
    case Kind::Pow: {
        const NodeId b = ch[0], e = ch[1];
        const NodeId db = der(b), de = der(e);
        NodeId from_base = d_.zero(), from_exponent = d_.zero();
        if (!is_zero(db)) {  // e * b^(e-1) * db
            const NodeId factors[3] = {e, d_.pow(b, d_.sub(e, d_.one())), db};
            from_base = d_.mul(factors);
        }
        if (!is_zero(de)) {  // b^e * log(b) * de
            const NodeId factors[3] = {id, d_.fn(Fn::Log, b), de};
            from_exponent = d_.mul(factors);
        }
        return d_.add(from_base, from_exponent);
    }
    case Kind::If:
        return d_.if_then_else(ch[0], der(ch[1]), der(ch[2]));
    case Kind::Array: {
        std::vector<NodeId> elements;
        elements.reserve(ch.size());
        for (NodeId e : ch) elements.push_back(der(e));
        const auto dims_span = d_.dims(id);
        const std::vector<std::int64_t> dims(dims_span.begin(), dims_span.end());
        return d_.array(dims, elements);
    }
    case Kind::Event: {  // pre(x); other events failed in needed_children
        const std::int32_t x = d_.node(ch[0]).symbol;
        if (mode_ == Mode::Partial) return d_.zero();  // pre(x) is a known value, not s
        if (rules_.is_discrete(x)) return d_.zero();
        failure_ = "der of `pre` of a continuous variable";
        return kNoNode;
    }
    case Kind::Call: {
        const FunctionDerivative& fd = *call_derivative_.at(id);
        bool all_zero = true;
        for (std::size_t i = 0; i < ch.size(); ++i)
            if (takes_derivative(fd, i)) all_zero = all_zero && is_zero(der(ch[i]));
        if (all_zero) return d_.zero();
        if (n.output < 0 || static_cast<std::size_t>(n.output) >= fd.output_of.size()) {
            failure_ = "derivative of a function call: output out of range";
            return kNoNode;
        }
        const std::int32_t derived_output = fd.output_of[static_cast<std::size_t>(n.output)];
        if (derived_output < 0) return d_.zero();
        std::vector<NodeId> args(ch.begin(), ch.end());
        for (std::size_t i = 0; i < ch.size() && i < fd.derivative_input.size(); ++i) {
            const std::int32_t at = fd.derivative_input[i];
            if (at < 0) continue;
            if (static_cast<std::size_t>(at) >= args.size())
                args.resize(static_cast<std::size_t>(at) + 1, kNoNode);
            args[static_cast<std::size_t>(at)] = der(ch[i]);
        }
        for (NodeId a : args) {
            if (a == kNoNode) {
                failure_ = "derivative of a function call: derivative inputs leave a gap";
                return kNoNode;
            }
        }
        return d_.call(fd.function, derived_output, n.element, args);
    }
    case Kind::Fn:
        break;
    case Kind::Compare:
    case Kind::And:
    case Kind::Or:
    case Kind::Not:
        failure_ = "der of a Boolean expression";
        return kNoNode;
    }

    // Elementary functions: chain rule f'(x) * dx.
    const Fn f = static_cast<Fn>(n.op);
    const NodeId x = ch[0];
    auto dx = [&] { return der(x); };
    auto times_dx = [&](NodeId fprime) { return d_.mul(fprime, dx()); };
    auto square = [&](NodeId a) { return d_.pow(a, c(2)); };
    switch (f) {
    case Fn::Sin: return times_dx(d_.fn(Fn::Cos, x));
    case Fn::Cos: return times_dx(d_.neg(d_.fn(Fn::Sin, x)));
    case Fn::Tan: return times_dx(d_.pow(d_.fn(Fn::Cos, x), c(-2)));
    case Fn::Asin:  // 1 / sqrt(1 - x^2)
        return times_dx(d_.pow(d_.fn(Fn::Sqrt, d_.sub(d_.one(), square(x))), c(-1)));
    case Fn::Acos:
        return times_dx(d_.neg(d_.pow(d_.fn(Fn::Sqrt, d_.sub(d_.one(), square(x))), c(-1))));
    case Fn::Atan: return times_dx(d_.pow(d_.add(d_.one(), square(x)), c(-1)));
    case Fn::Sinh: return times_dx(d_.fn(Fn::Cosh, x));
    case Fn::Cosh: return times_dx(d_.fn(Fn::Sinh, x));
    case Fn::Tanh: return times_dx(d_.sub(d_.one(), square(id)));
    case Fn::Exp: return times_dx(id);
    case Fn::Log: return times_dx(d_.pow(x, c(-1)));
    case Fn::Log10: return times_dx(d_.mul(c(1 / std::numbers::ln10), d_.pow(x, c(-1))));
    case Fn::Sqrt: return times_dx(d_.mul(c(0.5), d_.pow(id, c(-1))));
    case Fn::Abs: return times_dx(d_.fn(Fn::Sign, x));
    case Fn::Sign:
    case Fn::Ceil:
    case Fn::Floor:
    case Fn::Integer:
    case Fn::Div:
        return d_.zero();
    case Fn::NoEvent: return d_.fn(Fn::NoEvent, dx());
    case Fn::Smooth: {
        // smooth(p, e)' = smooth(p - 1, e') (Modelica 3.7.5); p = 0 leaves plain e'.
        const NodeId de = der(ch[1]);
        if (auto p = d_.constant_value(x); p && *p <= 0) return de;
        return d_.fn(Fn::Smooth, d_.sub(x, d_.one()), de);
    }
    case Fn::Homotopy: return d_.fn(Fn::Homotopy, dx(), der(ch[1]));
    case Fn::Atan2: {  // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2), here y = ch[0]
        const NodeId y = ch[0], xx = ch[1];
        const NodeId num = d_.sub(d_.mul(xx, der(y)), d_.mul(y, der(xx)));
        return d_.div(num, d_.add(square(xx), square(y)));
    }
    case Fn::Min:
        return d_.if_then_else(d_.compare(Cmp::Lt, ch[0], ch[1]), der(ch[0]), der(ch[1]));
    case Fn::Max:
        return d_.if_then_else(d_.compare(Cmp::Gt, ch[0], ch[1]), der(ch[0]), der(ch[1]));
    case Fn::Mod:  // x - floor(x/y)*y, the floor constant between events
        return d_.sub(der(ch[0]), d_.mul(d_.fn(Fn::Floor, d_.div(ch[0], ch[1])), der(ch[1])));
    case Fn::Rem:  // x - div(x, y)*y
        return d_.sub(der(ch[0]), d_.mul(d_.fn(Fn::Div, ch[0], ch[1]), der(ch[1])));
    case Fn::SemiLinear: {  // if x >= 0 then kp*x else km*x
        const NodeId pos = d_.add(d_.mul(ch[1], der(ch[0])), d_.mul(ch[0], der(ch[1])));
        const NodeId negv = d_.add(d_.mul(ch[2], der(ch[0])), d_.mul(ch[0], der(ch[2])));
        return d_.if_then_else(d_.compare(Cmp::Ge, ch[0], d_.zero()), pos, negv);
    }
    case Fn::Delay: {
        if (mode_ == Mode::Partial) return d_.zero();
        // d/dt e(t - T(t)) = e'(t - T) * (1 - T'); the derivative's history is e's derivative.
        const NodeId args[3] = {der(ch[0]), ch[1], ch[2]};
        const NodeId delayed = d_.fn(Fn::Delay, args);
        return d_.mul(delayed, d_.sub(d_.one(), der(ch[1])));
    }
    }
    failure_ = "unknown function";
    return kNoNode;
}

}  // namespace

Derivative time_derivative(Dag& dag, NodeId root, DerivativeRules& rules,
                           std::unordered_map<NodeId, NodeId>* memo) {
    if (memo) return Differentiator(dag, rules, Mode::Time, -1, memo, nullptr).run(root);
    detail::MemoLease local;
    return Differentiator(dag, rules, Mode::Time, -1, nullptr, &local.get()).run(root);
}

Derivative partial_derivative(Dag& dag, NodeId root, std::int32_t s, DerivativeRules& rules,
                              std::unordered_map<NodeId, NodeId>* memo) {
    if (memo) return Differentiator(dag, rules, Mode::Partial, s, memo, nullptr).run(root);
    detail::MemoLease local;
    return Differentiator(dag, rules, Mode::Partial, s, nullptr, &local.get()).run(root);
}

}  // namespace lbrm::symbolic
