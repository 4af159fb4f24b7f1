// Modelica text of a DAG node with minimal parentheses.
//
// Precedence follows the Modelica grammar (3.6 appendix A), loosest first: if-expression,
// `or`, `and`, `not`, relation, arithmetic expression (which alone may start with a unary
// minus), term (`*`, `/`), factor (`^`, whose operands must be primaries), primary. Each node
// has a level; an operand that needs a tighter level is parenthesized.
//
// Printing is a stack machine over output items rather than recursion, and it writes into one
// string: an expression 200,000 levels deep prints in linear time.
#include "lang/symbolic/print.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

namespace lbrm::symbolic {

namespace {

enum Level : int {
    kIf = 0,
    kOr = 1,
    kAnd = 2,
    kNot = 3,
    kRelation = 4,
    kArithmetic = 5,  // a sum, or a term with a leading unary minus
    kTerm = 6,
    kFactor = 7,
    kPrimary = 8,
};

std::string number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format("{}", v);
}

std::string_view fn_name(Fn f) {
    switch (f) {
    case Fn::Sin: return "sin";
    case Fn::Cos: return "cos";
    case Fn::Tan: return "tan";
    case Fn::Asin: return "asin";
    case Fn::Acos: return "acos";
    case Fn::Atan: return "atan";
    case Fn::Sinh: return "sinh";
    case Fn::Cosh: return "cosh";
    case Fn::Tanh: return "tanh";
    case Fn::Exp: return "exp";
    case Fn::Log: return "log";
    case Fn::Log10: return "log10";
    case Fn::Sqrt: return "sqrt";
    case Fn::Abs: return "abs";
    case Fn::Sign: return "sign";
    case Fn::Ceil: return "ceil";
    case Fn::Floor: return "floor";
    case Fn::Integer: return "integer";
    case Fn::NoEvent: return "noEvent";
    case Fn::Atan2: return "atan2";
    case Fn::Min: return "min";
    case Fn::Max: return "max";
    case Fn::Mod: return "mod";
    case Fn::Rem: return "rem";
    case Fn::Div: return "div";
    case Fn::Smooth: return "smooth";
    case Fn::Homotopy: return "homotopy";
    case Fn::SemiLinear: return "semiLinear";
    case Fn::Delay: return "delay";
    }
    return "?";
}

std::string_view cmp_text(Cmp c) {
    switch (c) {
    case Cmp::Lt: return " < ";
    case Cmp::Le: return " <= ";
    case Cmp::Gt: return " > ";
    case Cmp::Ge: return " >= ";
    case Cmp::Eq: return " == ";
    case Cmp::Ne: return " <> ";
    }
    return " ? ";
}

std::string_view event_name(EventOp e) {
    switch (e) {
    case EventOp::Pre: return "pre";
    case EventOp::Edge: return "edge";
    case EventOp::Change: return "change";
    case EventOp::Sample: return "sample";
    case EventOp::Initial: return "initial";
    case EventOp::Terminal: return "terminal";
    }
    return "?";
}

// One thing to output: literal text, a node (optionally negated: a sum prints `a - b` as `a`,
// ` - `, b negated), or a power with a literal exponent (the denominators of a product).
struct Item {
    enum class What { Text, Node, Power } what = What::Text;
    std::string text;
    NodeId node = kNoNode;
    int min_level = 0;
    bool negate = false;
    double exponent = 1;
};

class Printer {
public:
    Printer(const Dag& dag, const PrintNames& names) : d_(dag), names_(names) {}

    std::string run(NodeId root) {
        push_node(root, kIf, false);
        std::vector<Item> expansion;
        while (!stack_.empty()) {
            Item item = std::move(stack_.back());
            stack_.pop_back();
            if (item.what == Item::What::Text) {
                out_ += item.text;
                continue;
            }
            const int level = item.what == Item::What::Power ? kFactor
                                                              : level_of(item.node, item.negate);
            expansion.clear();
            if (level < item.min_level) {
                expansion.push_back(text("("));
                item.min_level = kIf;
                expansion.push_back(item);
                expansion.push_back(text(")"));
            } else if (item.what == Item::What::Power) {
                expansion.push_back(node(item.node, kPrimary));
                expansion.push_back(text("^" + exponent_text(item.exponent)));
            } else {
                expand(item.node, item.negate, expansion);
            }
            for (auto it = expansion.rbegin(); it != expansion.rend(); ++it)
                stack_.push_back(std::move(*it));
        }
        return std::move(out_);
    }

private:
    static Item text(std::string t) {
        Item i;
        i.text = std::move(t);
        return i;
    }
    static Item node(NodeId id, int min_level, bool negate = false) {
        Item i;
        i.what = Item::What::Node;
        i.node = id;
        i.min_level = min_level;
        i.negate = negate;
        return i;
    }
    static Item power(NodeId base, double exponent) {
        Item i;
        i.what = Item::What::Power;
        i.node = base;
        i.exponent = exponent;
        i.min_level = kFactor;
        return i;
    }
    void push_node(NodeId id, int min_level, bool negate) {
        stack_.push_back(node(id, min_level, negate));
    }
    static std::string exponent_text(double e) {
        return e < 0 ? "(" + number(e) + ")" : number(e);
    }

    // A product's parts: coefficient (the leading constant), factors above and below the line.
    struct Product {
        double coefficient = 1;
        std::vector<NodeId> numerator;
        std::vector<std::pair<NodeId, double>> denominator;  // base, positive exponent
    };
    Product product(NodeId id, bool negate) const {
        Product p;
        auto ch = d_.children(id);
        std::size_t i = 0;
        if (d_.node(id).kind == Kind::Mul && !ch.empty() && d_.is_constant(ch[0]))
            p.coefficient = d_.node(ch[i++]).value;
        if (d_.node(id).kind == Kind::Mul) {
            for (; i < ch.size(); ++i) {
                if (auto e = negative_exponent(ch[i]))
                    p.denominator.emplace_back(d_.children(ch[i])[0], -*e);
                else
                    p.numerator.push_back(ch[i]);
            }
        } else {  // a lone power with a negative exponent
            p.denominator.emplace_back(d_.children(id)[0], -*negative_exponent(id));
        }
        if (negate) p.coefficient = -p.coefficient;
        return p;
    }
    std::optional<double> negative_exponent(NodeId id) const {
        const Node& n = d_.node(id);
        if (n.kind != Kind::Pow) return std::nullopt;
        const auto e = d_.constant_value(d_.children(id)[1]);
        if (!e || !(*e < 0)) return std::nullopt;
        return e;
    }
    bool is_negative_term(NodeId id) const {
        const Node& n = d_.node(id);
        if (n.kind == Kind::Const) return n.value < 0;
        if (n.kind != Kind::Mul) return false;
        const auto c = d_.constant_value(d_.children(id)[0]);
        return c && *c < 0;
    }

    int level_of(NodeId id, bool negate) const {
        const Node& n = d_.node(id);
        switch (n.kind) {
        case Kind::Const: {
            const double v = negate ? -n.value : n.value;
            return v < 0 ? kArithmetic : kPrimary;
        }
        case Kind::Add: return kArithmetic;
        case Kind::Mul:
        case Kind::Pow: {
            if (n.kind == Kind::Pow && !negative_exponent(id))
                return negate ? kArithmetic : kFactor;
            const Product p = product(id, negate);
            if (p.coefficient < 0) return kArithmetic;
            if (p.coefficient == 1 && p.denominator.empty() && p.numerator.size() == 1)
                return level_of(p.numerator[0], false);
            return kTerm;
        }
        case Kind::If: return kIf;
        case Kind::Or: return kOr;
        case Kind::And: return kAnd;
        case Kind::Not: return kNot;
        case Kind::Compare: return kRelation;
        default: return negate ? kArithmetic : kPrimary;
        }
    }

    void expand(NodeId id, bool negate, std::vector<Item>& out) {
        const Node& n = d_.node(id);
        auto ch = d_.children(id);
        if (negate && n.kind != Kind::Const && n.kind != Kind::Mul &&
            !(n.kind == Kind::Pow && negative_exponent(id))) {
            out.push_back(text("-"));
            out.push_back(node(id, kFactor));
            return;
        }
        switch (n.kind) {
        case Kind::Const: out.push_back(text(number(negate ? -n.value : n.value))); return;
        case Kind::Symbol:
            out.push_back(text(names_.symbol ? names_.symbol(n.symbol)
                                             : "s" + std::to_string(n.symbol)));
            return;
        case Kind::Time: out.push_back(text("time")); return;
        case Kind::Add: {
            // Non-constant terms in order, the constant last, a positive term first if any.
            std::vector<NodeId> terms;
            for (NodeId t : ch)
                if (!d_.is_constant(t)) terms.push_back(t);
            for (NodeId t : ch)
                if (d_.is_constant(t)) terms.push_back(t);
            for (std::size_t i = 0; i < terms.size(); ++i) {
                if (!is_negative_term(terms[i])) {
                    std::rotate(terms.begin(), terms.begin() + static_cast<long>(i),
                                terms.begin() + static_cast<long>(i) + 1);
                    break;
                }
            }
            out.push_back(node(terms[0], kArithmetic));
            for (std::size_t i = 1; i < terms.size(); ++i) {
                const bool minus = is_negative_term(terms[i]);
                out.push_back(text(minus ? " - " : " + "));
                out.push_back(node(terms[i], kTerm, minus));
            }
            return;
        }
        case Kind::Mul:
        case Kind::Pow: {
            if (n.kind == Kind::Pow && !negative_exponent(id)) {
                out.push_back(node(ch[0], kPrimary));
                out.push_back(text("^"));
                out.push_back(node(ch[1], kPrimary));
                return;
            }
            const Product p = product(id, negate);
            if (p.coefficient == 1 && p.denominator.empty() && p.numerator.size() == 1) {
                out.push_back(node(p.numerator[0], kIf));  // -(-f): level checked by the caller
                return;
            }
            bool first = true;
            if (p.coefficient < 0) out.push_back(text("-"));
            const double magnitude = std::fabs(p.coefficient);
            if (magnitude != 1 || std::isnan(p.coefficient) || p.numerator.empty()) {
                out.push_back(text(number(std::isnan(p.coefficient) ? p.coefficient : magnitude)));
                first = false;
            }
            for (NodeId f : p.numerator) {
                if (!first) out.push_back(text(" * "));
                out.push_back(node(f, kFactor));
                first = false;
            }
            if (!p.denominator.empty()) {
                out.push_back(text(" / "));
                const bool group = p.denominator.size() > 1;
                if (group) out.push_back(text("("));
                for (std::size_t i = 0; i < p.denominator.size(); ++i) {
                    if (i > 0) out.push_back(text(" * "));
                    const auto [base, e] = p.denominator[i];
                    out.push_back(e == 1 ? node(base, kFactor) : power(base, e));
                }
                if (group) out.push_back(text(")"));
            }
            return;
        }
        case Kind::Fn:
            out.push_back(text(std::string(fn_name(static_cast<Fn>(n.op))) + "("));
            arguments(ch, out);
            out.push_back(text(")"));
            return;
        case Kind::If: {
            // An else branch that is itself an if prints as `elseif`.
            NodeId at = id;
            out.push_back(text("if "));
            for (;;) {
                auto c = d_.children(at);
                out.push_back(node(c[0], kOr));
                out.push_back(text(" then "));
                out.push_back(node(c[1], kOr));
                if (d_.node(c[2]).kind != Kind::If) {
                    out.push_back(text(" else "));
                    out.push_back(node(c[2], kIf));
                    return;
                }
                out.push_back(text(" elseif "));
                at = c[2];
            }
        }
        case Kind::Compare:
            out.push_back(node(ch[0], kArithmetic));
            out.push_back(text(std::string(cmp_text(static_cast<Cmp>(n.op)))));
            out.push_back(node(ch[1], kArithmetic));
            return;
        case Kind::And:
        case Kind::Or: {
            const bool is_and = n.kind == Kind::And;
            for (std::size_t i = 0; i < ch.size(); ++i) {
                if (i > 0) out.push_back(text(is_and ? " and " : " or "));
                out.push_back(node(ch[i], is_and ? kNot : kAnd));
            }
            return;
        }
        case Kind::Not:
            out.push_back(text("not "));
            out.push_back(node(ch[0], kRelation));
            return;
        case Kind::Event:
            out.push_back(text(std::string(event_name(static_cast<EventOp>(n.op))) + "("));
            arguments(ch, out);
            out.push_back(text(")"));
            return;
        case Kind::Call: {
            out.push_back(text((names_.function ? names_.function(n.function)
                                                : "f" + std::to_string(n.function)) +
                               "("));
            arguments(ch, out);
            std::string suffix = ")";
            if (n.output != 0)
                suffix += "." + (names_.output ? names_.output(n.function, n.output)
                                               : "out" + std::to_string(n.output + 1));
            const bool is_array = names_.output_is_array
                                      ? names_.output_is_array(n.function, n.output)
                                      : n.element > 0;
            if (is_array) suffix += "[" + std::to_string(n.element + 1) + "]";
            out.push_back(text(std::move(suffix)));
            return;
        }
        case Kind::Array: {
            // Row-major elements, one brace level per dimension.
            auto dims = d_.dims(id);
            // group[k]: elements under one brace of level k, the product of dims[k..].
            std::vector<std::int64_t> group(dims.size() + 1, 1);
            for (std::size_t k = dims.size(); k-- > 0;) group[k] = group[k + 1] * dims[k];
            if (dims.empty() || ch.empty()) {
                out.push_back(text("{}"));
                return;
            }
            for (std::size_t i = 0; i < ch.size(); ++i) {
                std::string open, close;
                for (std::size_t k = 0; k < dims.size(); ++k) {
                    if (group[k] == 0) continue;
                    if (static_cast<std::int64_t>(i) % group[k] == 0) open += "{";
                    if (static_cast<std::int64_t>(i + 1) % group[k] == 0) close += "}";
                }
                if (i > 0) out.push_back(text(", "));
                out.push_back(text(open));
                out.push_back(node(ch[i], kIf));
                out.push_back(text(close));
            }
            return;
        }
        }
    }

    void arguments(std::span<const NodeId> args, std::vector<Item>& out) {
        for (std::size_t i = 0; i < args.size(); ++i) {
            if (i > 0) out.push_back(text(", "));
            out.push_back(node(args[i], kIf));
        }
    }

    const Dag& d_;
    const PrintNames& names_;
    std::vector<Item> stack_;
    std::string out_;
};

}  // namespace

std::string to_string(const Dag& dag, NodeId root, const PrintNames& names) {
    Printer p(dag, names);
    return p.run(root);
}

}  // namespace lbrm::symbolic
