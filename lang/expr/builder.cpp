// Node constructors and small rewriting helpers for flat expressions (builder.hpp).
#include "lang/expr/builder.hpp"

namespace lbrm::expr {

using flat::Expr;
using flat::ExprKind;

namespace {

ExprPtr node(ExprKind kind, syntax::Span span, std::vector<ExprPtr> args = {}) {
    auto e = std::make_shared<Expr>();
    e->kind = kind;
    e->span = span;
    e->args = std::move(args);
    return e;
}

ExprPtr indexed(ExprKind kind, std::int32_t index, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = kind;
    e->span = span;
    e->index = index;
    return e;
}

}  // namespace

ExprPtr constant(Value v, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Constant;
    e->span = span;
    e->value = std::make_shared<const Value>(std::move(v));
    return e;
}

ExprPtr real(double x, syntax::Span span) { return constant(Value::real(x), span); }
ExprPtr integer(std::int64_t x, syntax::Span span) { return constant(Value::integer(x), span); }
ExprPtr boolean(bool x, syntax::Span span) { return constant(Value::boolean(x), span); }
ExprPtr string(std::string s, syntax::Span span) {
    return constant(Value::string(std::move(s)), span);
}
ExprPtr enumeration(std::int32_t enum_type, std::int64_t index, syntax::Span span) {
    return constant(Value::enumeration(enum_type, index), span);
}

ExprPtr var(std::int32_t index, syntax::Span span) { return indexed(ExprKind::Var, index, span); }
ExprPtr local(std::int32_t slot, syntax::Span span) { return indexed(ExprKind::Local, slot, span); }
ExprPtr iterator(std::int32_t slot, syntax::Span span) {
    return indexed(ExprKind::Iterator, slot, span);
}
ExprPtr time_var(syntax::Span span) { return node(ExprKind::Time, span); }

ExprPtr unary(flat::Op op, ExprPtr a, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Unary;
    e->span = span;
    e->op = op;
    e->args = {std::move(a)};
    return e;
}

ExprPtr binary(flat::Op op, ExprPtr a, ExprPtr b, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Binary;
    e->span = span;
    e->op = op;
    e->args = {std::move(a), std::move(b)};
    return e;
}

ExprPtr if_expr(std::vector<ExprPtr> parts, syntax::Span span) {
    return node(ExprKind::If, span, std::move(parts));
}

ExprPtr call(flat::Builtin b, std::vector<ExprPtr> args, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Call;
    e->span = span;
    e->builtin = b;
    e->args = std::move(args);
    return e;
}

ExprPtr call_user(std::int32_t function_index, std::vector<ExprPtr> args, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Call;
    e->span = span;
    e->builtin = flat::Builtin::None;
    e->index = function_index;
    e->args = std::move(args);
    return e;
}

ExprPtr array(std::vector<ExprPtr> elements, syntax::Span span) {
    return node(ExprKind::Array, span, std::move(elements));
}

ExprPtr index(ExprPtr a, std::vector<ExprPtr> subscripts, syntax::Span span) {
    subscripts.insert(subscripts.begin(), std::move(a));
    return node(ExprKind::Index, span, std::move(subscripts));
}

ExprPtr colon(syntax::Span span) { return node(ExprKind::Colon, span); }

ExprPtr range(ExprPtr start, ExprPtr step, ExprPtr stop, syntax::Span span) {
    return node(ExprKind::Range, span, {std::move(start), std::move(step), std::move(stop)});
}

ExprPtr reduction(flat::Builtin b, ExprPtr body, std::int32_t first_slot,
                  std::vector<ExprPtr> ranges, syntax::Span span) {
    auto e = std::make_shared<Expr>();
    e->kind = ExprKind::Reduction;
    e->span = span;
    e->builtin = b;
    e->index = first_slot;
    e->args.push_back(std::move(body));
    for (auto& r : ranges) e->args.push_back(std::move(r));
    return e;
}

ExprPtr tuple(std::vector<ExprPtr> elements, syntax::Span span) {
    return node(ExprKind::Tuple, span, std::move(elements));
}

ExprPtr with_args(const flat::Expr& e, std::vector<ExprPtr> args) {
    auto n = std::make_shared<Expr>(e);
    n->args = std::move(args);
    return n;
}

namespace {

template <class F>
ExprPtr rewrite(const ExprPtr& e, const F& leaf) {
    if (!e) return e;
    if (ExprPtr r = leaf(*e)) return r;
    bool changed = false;
    std::vector<ExprPtr> args;
    args.reserve(e->args.size());
    for (const ExprPtr& a : e->args) {
        args.push_back(rewrite(a, leaf));
        changed |= args.back() != a;
    }
    return changed ? with_args(*e, std::move(args)) : e;
}

}  // namespace

ExprPtr substitute_iterator(const ExprPtr& e, std::int32_t slot, const Value& value) {
    return rewrite(e, [&](const Expr& n) -> ExprPtr {
        if (n.kind == ExprKind::Iterator && n.index == slot) return constant(value, n.span);
        return nullptr;
    });
}

ExprPtr substitute_vars(const ExprPtr& e,
                        const std::function<ExprPtr(std::int32_t, syntax::Span)>& replace) {
    return rewrite(e, [&](const Expr& n) -> ExprPtr {
        if (n.kind == ExprKind::Var) return replace(n.index, n.span);
        return nullptr;
    });
}

const Value* constant_value(const flat::Expr& e) {
    return e.kind == ExprKind::Constant ? e.value.get() : nullptr;
}

bool same_expr(const flat::Expr& a, const flat::Expr& b) {
    if (a.kind != b.kind || a.index != b.index || a.op != b.op || a.builtin != b.builtin ||
        a.args.size() != b.args.size())
        return false;
    if (a.kind == ExprKind::Constant) {
        if (!a.value || !b.value) return a.value == b.value;
        if (!(*a.value == *b.value)) return false;
    }
    for (std::size_t i = 0; i < a.args.size(); ++i) {
        if (!a.args[i] || !b.args[i]) {
            if (a.args[i] != b.args[i]) return false;
            continue;
        }
        if (!same_expr(*a.args[i], *b.args[i])) return false;
    }
    return true;
}

}  // namespace lbrm::expr
