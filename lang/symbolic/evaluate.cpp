// Numeric evaluation: an explicit post-order walk with one memo for all roots, the elementary
// functions shared with constant folding (elementary.hpp). If-expressions evaluate both
// branches (the walk is bottom-up); a NaN in the branch not taken does no harm.
#include "lang/symbolic/evaluate.hpp"

#include "lang/symbolic/elementary.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

namespace lbrm::symbolic {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class Evaluator {
public:
    Evaluator(const Dag& dag, const EvalPoint& at, bool initial)
        : dag_(dag), at_(at), initial_(initial) {}

    double value(NodeId root) {
        std::vector<NodeId> stack{root};
        while (!stack.empty()) {
            const NodeId id = stack.back();
            if (memo_.count(id)) {
                stack.pop_back();
                continue;
            }
            bool ready = true;
            if (!is_pre(id)) {
                for (NodeId c : dag_.children(id)) {
                    if (!memo_.count(c)) {
                        stack.push_back(c);
                        ready = false;
                    }
                }
            }
            if (!ready) continue;
            stack.pop_back();
            memo_.emplace(id, compute(id));
        }
        return memo_.at(root);
    }

private:
    bool is_pre(NodeId id) const {
        const Node& n = dag_.node(id);
        return n.kind == Kind::Event && static_cast<EventOp>(n.op) == EventOp::Pre;
    }

    double symbol_value(std::span<const double> values, std::int32_t s) const {
        if (s < 0 || static_cast<std::size_t>(s) >= values.size()) return kNaN;
        return values[static_cast<std::size_t>(s)];
    }

    double compute(NodeId id) {
        const Node& n = dag_.node(id);
        auto ch = dag_.children(id);
        auto v = [&](std::size_t i) { return memo_.at(ch[i]); };
        switch (n.kind) {
        case Kind::Const: return n.value;
        case Kind::Symbol: return symbol_value(at_.symbols, n.symbol);
        case Kind::Time: return at_.time;
        case Kind::Add: {
            double s = 0;
            for (std::size_t i = 0; i < ch.size(); ++i) s += v(i);
            return s;
        }
        case Kind::Mul: {
            double p = 1;
            for (std::size_t i = 0; i < ch.size(); ++i) p *= v(i);
            return p;
        }
        case Kind::Pow: return std::pow(v(0), v(1));
        case Kind::Fn: {
            double args[3] = {kNaN, kNaN, kNaN};
            for (std::size_t i = 0; i < ch.size() && i < 3; ++i) args[i] = v(i);
            return elementary_value(static_cast<Fn>(n.op),
                                    std::span<const double>(args, ch.size() < 3 ? ch.size() : 3));
        }
        case Kind::If: return v(0) != 0 ? v(1) : v(2);
        case Kind::Compare: return compare_value(static_cast<Cmp>(n.op), v(0), v(1));
        case Kind::And: {
            for (std::size_t i = 0; i < ch.size(); ++i)
                if (v(i) == 0) return 0;
            return 1;
        }
        case Kind::Or: {
            for (std::size_t i = 0; i < ch.size(); ++i)
                if (v(i) != 0) return 1;
            return 0;
        }
        case Kind::Not: return v(0) == 0 ? 1 : 0;
        case Kind::Event:
            switch (static_cast<EventOp>(n.op)) {
            case EventOp::Pre: {
                const std::int32_t s = dag_.node(ch[0]).symbol;
                return symbol_value(at_.pre_symbols.empty() ? at_.symbols : at_.pre_symbols, s);
            }
            case EventOp::Initial: return initial_ ? 1 : 0;
            case EventOp::Edge:
            case EventOp::Change:
            case EventOp::Sample:
            case EventOp::Terminal:
                return 0;
            }
            return kNaN;
        case Kind::Array: return kNaN;  // not a scalar: read element-wise by its call
        case Kind::Call: return call_value(id);
        }
        return kNaN;
    }

    double call_value(NodeId id) {
        const Node& n = dag_.node(id);
        if (!at_.call) return kNaN;
        auto ch = dag_.children(id);
        std::pair<std::int32_t, std::vector<NodeId>> key{n.function, {ch.begin(), ch.end()}};
        auto it = calls_.find(key);
        if (it == calls_.end()) {
            std::vector<double> args;
            for (NodeId a : ch) {
                if (dag_.node(a).kind == Kind::Array)
                    for (NodeId e : dag_.children(a)) args.push_back(memo_.at(e));
                else
                    args.push_back(memo_.at(a));
            }
            it = calls_.emplace(std::move(key), at_.call(n.function, args)).first;
        }
        const std::int64_t offset =
            at_.output_offset ? at_.output_offset(n.function, n.output) : n.output;
        const std::int64_t index = offset + n.element;
        if (index < 0 || static_cast<std::size_t>(index) >= it->second.size()) return kNaN;
        return it->second[static_cast<std::size_t>(index)];
    }

    const Dag& dag_;
    const EvalPoint& at_;
    bool initial_;
    std::unordered_map<NodeId, double> memo_;
    std::map<std::pair<std::int32_t, std::vector<NodeId>>, std::vector<double>> calls_;
};

}  // namespace

double evaluate(const Dag& dag, NodeId root, const EvalPoint& at, bool initial) {
    Evaluator e(dag, at, initial);
    return e.value(root);
}

void evaluate_all(const Dag& dag, std::span<const NodeId> roots, const EvalPoint& at,
                  std::span<double> out, bool initial) {
    Evaluator e(dag, at, initial);
    for (std::size_t i = 0; i < roots.size() && i < out.size(); ++i) out[i] = e.value(roots[i]);
}

}  // namespace lbrm::symbolic
