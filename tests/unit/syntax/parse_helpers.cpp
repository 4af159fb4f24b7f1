#include "parse_helpers.hpp"

namespace lbrm::syntax::test {

namespace {

const char *op_text(ast::Op op) {
    using ast::Op;
    switch (op) {
    case Op::Neg: return "-";
    case Op::Plus: return "+";
    case Op::Not: return "not ";
    case Op::Add: return "+";
    case Op::Sub: return "-";
    case Op::Mul: return "*";
    case Op::Div: return "/";
    case Op::Pow: return "^";
    case Op::ElemAdd: return ".+";
    case Op::ElemSub: return ".-";
    case Op::ElemMul: return ".*";
    case Op::ElemDiv: return "./";
    case Op::ElemPow: return ".^";
    case Op::Lt: return "<";
    case Op::Le: return "<=";
    case Op::Gt: return ">";
    case Op::Ge: return ">=";
    case Op::Eq: return "==";
    case Op::Ne: return "<>";
    case Op::And: return "and";
    case Op::Or: return "or";
    }
    return "?";
}

std::string show_ref(const ast::ComponentRef &r) {
    std::string s = r.global ? "." : "";
    for (std::size_t i = 0; i < r.parts.size(); ++i) {
        if (i) s += ".";
        s += r.parts[i].name.text;
        if (!r.parts[i].subscripts.empty()) {
            s += "[";
            for (std::size_t k = 0; k < r.parts[i].subscripts.size(); ++k)
                s += (k ? ", " : "") + show(r.parts[i].subscripts[k]);
            s += "]";
        }
    }
    return s;
}

std::string list(const std::vector<ast::ExprPtr> &xs) {
    std::string s;
    for (std::size_t i = 0; i < xs.size(); ++i)
        s += (i ? ", " : "") + show(xs[i]);
    return s;
}

std::string iters(const std::vector<ast::ForIndex> &it) {
    std::string s;
    for (std::size_t i = 0; i < it.size(); ++i) {
        s += (i ? ", " : "") + it[i].name.text;
        if (it[i].range) s += " in " + show(it[i].range);
    }
    return s;
}

} // namespace

std::string show(const ast::ExprPtr &e) {
    if (!e) return "_";
    using K = ast::ExprKind;
    switch (e->kind) {
    case K::Real:
    case K::Integer: return e->literal_text;
    case K::Boolean: return e->boolean ? "true" : "false";
    case K::String: return "\"" + e->string + "\"";
    case K::Ref: return show_ref(e->ref);
    case K::Call:
    case K::Function: {
        std::string s =
            (e->kind == K::Function ? "function " : "") + show_ref(e->ref) + "(" + list(e->args);
        for (const ast::NamedArg &a : e->named)
            s += (s.back() == '(' ? "" : ", ") + a.name.text + "=" + show(a.value);
        if (!e->iterators.empty()) s += " for " + iters(e->iterators);
        return s + ")";
    }
    case K::Unary: return std::string("(") + op_text(e->op) + show(e->args[0]) + ")";
    case K::Binary:
        return "(" + show(e->args[0]) + " " + op_text(e->op) + " " + show(e->args[1]) + ")";
    case K::If: {
        std::string s = "(if " + show(e->args[0]) + " then " + show(e->args[1]);
        for (std::size_t i = 2; i + 1 < e->args.size(); i += 2)
            s += " elseif " + show(e->args[i]) + " then " + show(e->args[i + 1]);
        return s + " else " + show(e->args.back()) + ")";
    }
    case K::Range:
        return "(" + show(e->args[0]) + ":" + (e->args[1] ? show(e->args[1]) + ":" : "") +
               show(e->args[2]) + ")";
    case K::Array: return "{" + list(e->args) + "}";
    case K::Comprehension: return "{" + list(e->args) + " for " + iters(e->iterators) + "}";
    case K::Matrix: {
        std::string s = "[";
        for (std::size_t i = 0; i < e->rows.size(); ++i)
            s += (i ? "; " : "") + list(e->rows[i]);
        return s + "]";
    }
    case K::Tuple: return "(" + list(e->args) + ")";
    case K::End: return "end";
    case K::Colon: return ":";
    }
    return "?";
}

} // namespace lbrm::syntax::test
