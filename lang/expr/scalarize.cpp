// Scalarization (scalarize.hpp): array expressions over scalar leaves rewritten into arrays of
// scalar expressions, following the elementwise definitions of Modelica 3.6 section 10.6 and the
// array functions of 10.3.
//
// Internally an expression becomes a Shaped: its dimensions and its scalar elements in row-major
// order, or, for an array-valued call that cannot be expanded, the call itself ("opaque"), whose
// elements are produced on demand as `Index(call, i, j)`.
#include "lang/expr/scalarize.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/builtins.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <functional>
#include <unordered_map>

namespace lbrm::expr {

using flat::Builtin;
using flat::Expr;
using flat::ExprKind;
using flat::ExprPtr;
using flat::Op;
using syntax::Span;

namespace {

struct Shaped {
    std::vector<std::int64_t> dims;  // empty: scalar
    std::vector<ExprPtr> elems;      // row-major; unused when opaque
    ExprPtr opaque;                  // an unexpanded array-valued expression

    bool is_scalar() const { return dims.empty(); }
    std::int64_t count() const { return element_count(dims); }
};

std::string dims_text(const std::vector<std::int64_t>& dims) {
    std::string s = "[";
    for (std::size_t i = 0; i < dims.size(); ++i) {
        if (i) s += ", ";
        s += std::to_string(dims[i]);
    }
    return s + "]";
}

std::vector<std::int64_t> strides_of(const std::vector<std::int64_t>& dims) {
    std::vector<std::int64_t> st(dims.size(), 1);
    for (std::size_t k = dims.size(); k-- > 1;) st[k - 1] = st[k] * dims[k];
    return st;
}

bool is_literal(const ExprPtr& e) { return e && e->kind == ExprKind::Constant && e->value; }

// The caller's evaluator, with the iterators of the reductions being unrolled bound to their
// current values (so subscripts like `x[i]` evaluate without rewriting the body per iteration).
class BoundEval : public EvalContext {
public:
    BoundEval(EvalContext& outer, const std::unordered_map<std::int32_t, ExprPtr>& bound)
        : outer_(outer), bound_(bound) {}
    std::optional<Value> variable(std::int32_t index, Span use) override {
        bool was = outer_.quiet();
        outer_.set_quiet(quiet());
        auto v = outer_.variable(index, use);
        outer_.set_quiet(was);
        return v;
    }
    const std::vector<flat::Function>& functions() const override { return outer_.functions(); }
    const std::vector<flat::EnumType>& enums() const override { return outer_.enums(); }
    std::optional<double> time() const override { return outer_.time(); }
    std::optional<Value> iterator(std::int32_t slot) const override {
        auto it = bound_.find(slot);
        if (it == bound_.end()) return outer_.iterator(slot);
        if (const Value* v = constant_value(*it->second)) return *v;
        return std::nullopt;
    }

private:
    EvalContext& outer_;
    const std::unordered_map<std::int32_t, ExprPtr>& bound_;
};

class Scalarizer {
public:
    Scalarizer(TypeContext& types, EvalContext& eval, syntax::Diagnostics& diags,
               const ScalarizeLimits& limits)
        : types_(types), eval_(eval, bound_), diags_(diags), limits_(limits) {}

    std::optional<Shaped> expand(const Expr& e);
    ExprPtr rebuild(const Shaped& s, Span span, bool keep_opaque);

private:
    bool fail(const char* code, Span span, std::string message) {
        diags_.error(code, span, std::move(message));
        return false;
    }
    std::optional<Shaped> none(const char* code, Span span, std::string message) {
        fail(code, span, std::move(message));
        return std::nullopt;
    }
    bool check_count(std::int64_t n, Span span) {
        if (n < 0 || n > limits_.max_elements)
            return fail("S230", span,
                        fmt::format("array of {} elements exceeds the array element limit ({})", n,
                                    limits_.max_elements));
        return true;
    }

    static Shaped scalar(ExprPtr e) { return Shaped{{}, {std::move(e)}, nullptr}; }
    std::optional<Shaped> expand(const ExprPtr& e, Span where) {
        if (!e) return none("S200", where, "missing expression");
        return expand(*e);
    }
    /// The elements of s (materializing an opaque array as Index nodes).
    bool materialize(Shaped& s, Span span);
    /// Evaluates a structural value (subscript, size, range) that must be known.
    std::optional<Value> known_value(const Expr& e, const char* what);
    std::optional<std::int64_t> int_constant(const ExprPtr& e, Span where, const char* what);

    // node constructors with folding of literal-only operands
    ExprPtr fold(ExprPtr e);
    ExprPtr bin(Op op, ExprPtr a, ExprPtr b, Span span) {
        return fold(binary(op, std::move(a), std::move(b), span));
    }
    /// Joins terms with `join`: left to right (`a + b + c`, as written) for up to kChunk terms;
    /// longer lists as left-deep chunks combined pairwise, so a sum of 10^5 terms is a tree of
    /// depth ~80, not 10^5 (deep trees overflow the stack of every recursive pass, even the
    /// destructor).
    static constexpr std::size_t kChunk = 64;
    template <class Join>
    ExprPtr chain(const std::vector<ExprPtr>& terms, const Join& join) {
        std::vector<ExprPtr> level;
        for (std::size_t i = 0; i < terms.size(); i += kChunk) {
            ExprPtr acc = terms[i];
            for (std::size_t j = i + 1; j < terms.size() && j < i + kChunk; ++j)
                acc = join(acc, terms[j]);
            level.push_back(acc);
        }
        while (level.size() > 1) {
            std::vector<ExprPtr> next;
            for (std::size_t i = 0; i < level.size(); i += 2)
                next.push_back(i + 1 < level.size() ? join(level[i], level[i + 1]) : level[i]);
            level = std::move(next);
        }
        return level.at(0);
    }
    ExprPtr op_chain(Op op, const std::vector<ExprPtr>& terms, Span span) {
        return chain(terms,
                     [&](const ExprPtr& a, const ExprPtr& b) { return bin(op, a, b, span); });
    }
    ExprPtr sum_of(std::vector<ExprPtr> terms, Span span, bool real) {
        if (terms.empty()) return real ? expr::real(0, span) : integer(0, span);
        return op_chain(Op::Add, terms, span);
    }

    std::optional<Shaped> elementwise(Op op, Shaped a, Shaped b, Span span);
    std::optional<Shaped> binary_expr(const Expr& e);
    std::optional<Shaped> if_expr(const Expr& e);
    /// The branch of an if-expression chosen at translation time, when its branches' sizes differ.
    std::optional<std::size_t> structural_branch(const Expr& e);
    std::optional<Shaped> index_expr(const Expr& e);
    std::optional<Shaped> reduction(const Expr& e);
    std::optional<Shaped> builtin(const Expr& e);
    std::optional<Shaped> opaque_call(const Expr& e, std::vector<ExprPtr> args);
    std::optional<Shaped> stack(std::vector<Shaped> parts, std::vector<std::int64_t> outer,
                                Span span);
    bool element_real(const Expr& e) {
        syntax::SourceManager sm;
        syntax::Diagnostics quiet(sm);
        auto t = type_of(e, types_, quiet);
        return !t || t->scalar == ScalarType::Real;
    }

    TypeContext& types_;
    std::unordered_map<std::int32_t, ExprPtr> bound_;  // iterator slot -> current value
    BoundEval eval_;
    syntax::Diagnostics& diags_;
    const ScalarizeLimits& limits_;
};

ExprPtr Scalarizer::fold(ExprPtr e) {
    for (const ExprPtr& a : e->args)
        if (!is_literal(a)) return e;
    if (e->kind == ExprKind::Call && is_dynamic_builtin(e->builtin)) return e;
    if (auto v = try_evaluate(*e, eval_)) {
        if (v->is_scalar()) return expr::constant(std::move(*v), e->span);
    }
    return e;
}

std::optional<Value> Scalarizer::known_value(const Expr& e, const char* what) {
    std::size_t before = diags_.error_count();
    auto v = evaluate(e, eval_, diags_);
    if (!v && diags_.error_count() == before)
        diags_.error("S241", e.span, fmt::format("{} is not known at compile time", what));
    return v;
}

std::optional<std::int64_t> Scalarizer::int_constant(const ExprPtr& e, Span where,
                                                     const char* what) {
    if (!e) {
        fail("S200", where, "missing expression");
        return std::nullopt;
    }
    auto v = known_value(*e, what);
    if (!v) return std::nullopt;
    if (!v->is_scalar() || v->type != ScalarType::Integer) {
        fail("S203", e->span, fmt::format("{} must be an Integer", what));
        return std::nullopt;
    }
    return v->ints[0];
}

bool Scalarizer::materialize(Shaped& s, Span span) {
    if (!s.opaque) return true;
    std::int64_t n = s.count();
    if (n < 0)
        return fail("S241", span, "array size of a function result is not known at compile time");
    if (!check_count(n, span)) return false;
    auto st = strides_of(s.dims);
    for (std::int64_t k = 0; k < n; ++k) {
        std::vector<ExprPtr> subs;
        std::int64_t rest = k;
        for (std::size_t d = 0; d < s.dims.size(); ++d) {
            subs.push_back(integer(rest / st[d] + 1, span));
            rest %= st[d];
        }
        s.elems.push_back(index(s.opaque, std::move(subs), span));
    }
    s.opaque = nullptr;
    return true;
}

ExprPtr Scalarizer::rebuild(const Shaped& s, Span span, bool keep_opaque) {
    if (s.opaque) {
        if (keep_opaque) return s.opaque;
        Shaped m = s;
        if (!materialize(m, span)) return nullptr;
        return rebuild(m, span, false);
    }
    if (s.is_scalar()) return s.elems.at(0);
    std::size_t pos = 0;
    std::function<ExprPtr(std::size_t)> level = [&](std::size_t d) -> ExprPtr {
        std::vector<ExprPtr> items;
        for (std::int64_t i = 0; i < s.dims[d]; ++i)
            items.push_back(d + 1 == s.dims.size() ? s.elems[pos++] : level(d + 1));
        return array(std::move(items), span);
    };
    return level(0);
}

std::optional<Shaped> Scalarizer::stack(std::vector<Shaped> parts, std::vector<std::int64_t> outer,
                                        Span span) {
    Shaped r;
    r.dims = std::move(outer);
    std::vector<std::int64_t> inner;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        if (!materialize(parts[i], span)) return std::nullopt;
        if (i == 0) inner = parts[i].dims;
        if (parts[i].dims != inner)
            return none("S209", span,
                        fmt::format("array elements of different sizes: {} and {}",
                                    dims_text(inner), dims_text(parts[i].dims)));
    }
    r.dims.insert(r.dims.end(), inner.begin(), inner.end());
    if (!check_count(r.count(), span)) return std::nullopt;
    for (Shaped& p : parts) r.elems.insert(r.elems.end(), p.elems.begin(), p.elems.end());
    return r;
}

std::optional<Shaped> Scalarizer::expand(const Expr& e) {
    switch (e.kind) {
    case ExprKind::Constant: {
        if (!e.value) return none("S200", e.span, "constant without a value");
        const Value& v = *e.value;
        if (v.is_scalar()) return scalar(std::make_shared<Expr>(e));
        Shaped s;
        s.dims = v.dims;
        if (!check_count(v.element_count(), e.span)) return std::nullopt;
        for (std::int64_t i = 0; i < v.element_count(); ++i)
            s.elems.push_back(expr::constant(v.element(i), e.span));
        return s;
    }
    case ExprKind::Iterator: {
        auto it = bound_.find(e.index);
        if (it != bound_.end()) return expand(*it->second);
        return scalar(std::make_shared<Expr>(e));
    }
    case ExprKind::Var:
    case ExprKind::Time: return scalar(std::make_shared<Expr>(e));
    case ExprKind::Local: {
        auto t = types_.local(e.index);
        if (t && !t->is_scalar()) {
            Shaped s;
            s.dims = t->dims;
            s.opaque = std::make_shared<Expr>(e);
            return s;
        }
        return scalar(std::make_shared<Expr>(e));
    }
    case ExprKind::Unary: {
        auto a = expand(e.args.empty() ? nullptr : e.args[0], e.span);
        if (!a || !materialize(*a, e.span)) return std::nullopt;
        for (ExprPtr& x : a->elems) x = fold(unary(e.op, x, e.span));
        return a;
    }
    case ExprKind::Binary: return binary_expr(e);
    case ExprKind::If: return if_expr(e);
    case ExprKind::Call: {
        if (e.builtin != Builtin::None) return builtin(e);
        std::vector<ExprPtr> args;
        for (const ExprPtr& a : e.args) {
            if (!a) {
                args.push_back(nullptr);
                continue;
            }
            auto s = expand(*a);
            if (!s) return std::nullopt;
            args.push_back(rebuild(*s, a->span, true));
        }
        return opaque_call(e, std::move(args));
    }
    case ExprKind::Array: {
        std::vector<Shaped> parts;
        for (const ExprPtr& a : e.args) {
            auto s = expand(a, e.span);
            if (!s) return std::nullopt;
            parts.push_back(std::move(*s));
        }
        return stack(std::move(parts), {static_cast<std::int64_t>(e.args.size())}, e.span);
    }
    case ExprKind::Index: return index_expr(e);
    case ExprKind::Colon: return none("S208", e.span, "`:` is only allowed as a subscript");
    case ExprKind::Range: {
        auto v = known_value(e, "range bound");
        if (!v) return std::nullopt;
        return expand(*expr::constant(std::move(*v), e.span));
    }
    case ExprKind::Reduction: return reduction(e);
    case ExprKind::Tuple:
        return none("S200", e.span, "an output list is only allowed as an equation's left side");
    }
    return std::nullopt;
}

std::optional<Shaped> Scalarizer::opaque_call(const Expr& e, std::vector<ExprPtr> args) {
    ExprPtr c = fold(with_args(e, std::move(args)));
    auto t = type_of(*c, types_, diags_);
    if (!t) return std::nullopt;
    if (t->is_scalar() || t->no_value) return scalar(c);
    if (std::find(t->dims.begin(), t->dims.end(), -1) != t->dims.end()) {
        // a result sized by the function's algorithm (`output Real t[:, :]`): its size is known
        // when the call can be evaluated now (all arguments known), as for a table read from a
        // file; otherwise it stays unknown (S241 where an element is needed)
        if (auto v = try_evaluate(*c, eval_)) return expand(*expr::constant(std::move(*v), e.span));
        if (std::all_of(c->args.begin(), c->args.end(),
                        [&](const ExprPtr& a) { return !a || is_literal(a) || try_evaluate(*a, eval_); })) {
            // known arguments: evaluated with diagnostics, which also give a native function
            // the file of the call (a table file relative to the model); a failure says why
            const std::size_t before = diags_.error_count();
            if (auto v = evaluate(*c, eval_, diags_)) return expand(*expr::constant(std::move(*v), e.span));
            if (diags_.error_count() != before) return std::nullopt;
        }
    }
    Shaped s;
    s.dims = t->dims;
    s.opaque = c;
    return s;
}

std::optional<Shaped> Scalarizer::elementwise(Op op, Shaped a, Shaped b, Span span) {
    if (!materialize(a, span) || !materialize(b, span)) return std::nullopt;
    if (!a.is_scalar() && !b.is_scalar() && a.dims != b.dims)
        return none("S207", span,
                    fmt::format("array sizes differ: cannot combine {} and {}", dims_text(a.dims),
                                dims_text(b.dims)));
    Shaped r;
    r.dims = a.is_scalar() ? b.dims : a.dims;
    std::int64_t n = r.count();
    Op sop = op;
    switch (op) {
    case Op::ElemAdd: sop = Op::Add; break;
    case Op::ElemSub: sop = Op::Sub; break;
    case Op::ElemMul: sop = Op::Mul; break;
    case Op::ElemDiv: sop = Op::Div; break;
    case Op::ElemPow: sop = Op::Pow; break;
    default: break;
    }
    for (std::int64_t i = 0; i < n; ++i) {
        auto k = static_cast<std::size_t>(i);
        r.elems.push_back(bin(sop, a.is_scalar() ? a.elems[0] : a.elems[k],
                              b.is_scalar() ? b.elems[0] : b.elems[k], span));
    }
    return r;
}

std::optional<Shaped> Scalarizer::binary_expr(const Expr& e) {
    if (e.args.size() != 2) return none("S200", e.span, "malformed binary expression");
    auto a = expand(e.args[0], e.span);
    if (!a) return std::nullopt;
    auto b = expand(e.args[1], e.span);
    if (!b) return std::nullopt;
    if (a->is_scalar() && b->is_scalar())
        return scalar(bin(e.op, a->elems[0], b->elems[0], e.span));
    switch (e.op) {
    case Op::Mul: {
        if (a->is_scalar() || b->is_scalar()) return elementwise(Op::Mul, *a, *b, e.span);
        if (!materialize(*a, e.span) || !materialize(*b, e.span)) return std::nullopt;
        if (a->dims.size() > 2 || b->dims.size() > 2 || a->dims.back() != b->dims[0])
            return none(
                "S207", e.span,
                fmt::format("cannot multiply {} and {}", dims_text(a->dims), dims_text(b->dims)));
        std::int64_t n = a->dims.size() == 2 ? a->dims[0] : 1, m = a->dims.back();
        std::int64_t p = b->dims.size() == 2 ? b->dims[1] : 1;
        Shaped r;
        if (a->dims.size() == 2) r.dims.push_back(n);
        if (b->dims.size() == 2) r.dims.push_back(p);
        if (!check_count(n * p, e.span)) return std::nullopt;
        bool real = element_real(e);
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < p; ++j) {
                std::vector<ExprPtr> terms;
                for (std::int64_t k = 0; k < m; ++k)
                    terms.push_back(bin(Op::Mul, a->elems[static_cast<std::size_t>(i * m + k)],
                                        b->elems[static_cast<std::size_t>(k * p + j)], e.span));
                r.elems.push_back(sum_of(std::move(terms), e.span, real));
            }
        return r;
    }
    case Op::Pow: {
        // square matrix ^ constant Integer: repeated products
        auto k = int_constant(e.args[1], e.span, "matrix exponent");
        if (!k) return std::nullopt;
        if (!materialize(*a, e.span)) return std::nullopt;
        if (a->dims.size() != 2 || a->dims[0] != a->dims[1] || *k < 0)
            return none("S207", e.span, "`^` needs a square matrix and a non-negative Integer");
        std::int64_t n = a->dims[0];
        Shaped r;
        r.dims = a->dims;
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < n; ++j) r.elems.push_back(integer(i == j ? 1 : 0, e.span));
        for (std::int64_t step = 0; step < *k; ++step) {
            Shaped next;
            next.dims = a->dims;
            for (std::int64_t i = 0; i < n; ++i)
                for (std::int64_t j = 0; j < n; ++j) {
                    std::vector<ExprPtr> terms;
                    for (std::int64_t q = 0; q < n; ++q)
                        terms.push_back(bin(Op::Mul, r.elems[static_cast<std::size_t>(i * n + q)],
                                            a->elems[static_cast<std::size_t>(q * n + j)], e.span));
                    next.elems.push_back(sum_of(std::move(terms), e.span, false));
                }
            r = std::move(next);
        }
        return r;
    }
    case Op::Div:
        if (!b->is_scalar()) return none("S207", e.span, "cannot divide by an array");
        return elementwise(Op::Div, *a, *b, e.span);
    case Op::Add:
    case Op::Sub:
        if (a->is_scalar() || b->is_scalar())
            return none("S207", e.span,
                        fmt::format("type mismatch: cannot {} a scalar and an array",
                                    e.op == Op::Add ? "add" : "subtract"));
        return elementwise(e.op, *a, *b, e.span);
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne: return none("S202", e.span, "relation needs scalar operands");
    default: return elementwise(e.op, *a, *b, e.span);
    }
}

std::optional<std::size_t> Scalarizer::structural_branch(const Expr& e) {
    // Branches whose sizes differ, or one whose size only its evaluation tells (a table read from
    // a file), need their condition at translation time (Modelica 3.6.6: the conditions are then
    // parameter expressions); the branch not taken is never expanded, so `if tableOnFile then
    // readCSV(fileName) else table` does not read a file it will not use.
    const std::size_t n = e.args.size();
    std::optional<std::vector<std::int64_t>> dims;
    bool uniform = true;
    for (std::size_t i = 1; i <= n; i += 2) {
        const std::size_t branch = std::min(i, n - 1);  // the then-branches, then the else
        syntax::Diagnostics quiet(diags_.sources());
        auto t = type_of(*e.args[branch], types_, quiet);
        if (!t) return std::nullopt;
        if (std::find(t->dims.begin(), t->dims.end(), -1) != t->dims.end() || (dims && *dims != t->dims))
            uniform = false;
        dims = t->dims;
    }
    if (uniform) return std::nullopt;
    for (std::size_t i = 0; i + 1 < n; i += 2) {
        auto v = try_evaluate(*e.args[i], eval_);
        if (!v || v->type != ScalarType::Boolean || !v->is_scalar()) return std::nullopt;
        if (v->as_bool()) return i + 1;
    }
    return n - 1;
}

std::optional<Shaped> Scalarizer::if_expr(const Expr& e) {
    std::size_t n = e.args.size();
    if (n % 2 != 1) return none("S200", e.span, "malformed if-expression");
    if (auto chosen = structural_branch(e)) return expand(e.args[*chosen], e.span);
    std::vector<ExprPtr> conds;
    std::vector<Shaped> branches;
    for (std::size_t i = 0; i + 1 < n; i += 2) {
        auto c = expand(e.args[i], e.span);
        if (!c) return std::nullopt;
        if (!c->is_scalar()) return none("S206", e.args[i]->span, "condition is not a scalar");
        // a literal condition selects its branch
        if (const Value* v = constant_value(*c->elems[0])) {
            if (v->type == ScalarType::Boolean && v->is_scalar()) {
                if (!v->as_bool()) continue;
                if (conds.empty()) return expand(e.args[i + 1], e.span);
                auto t = expand(e.args[i + 1], e.span);
                if (!t) return std::nullopt;
                branches.push_back(std::move(*t));
                goto build;
            }
        }
        {
            auto t = expand(e.args[i + 1], e.span);
            if (!t) return std::nullopt;
            conds.push_back(c->elems[0]);
            branches.push_back(std::move(*t));
        }
    }
    {
        auto el = expand(e.args[n - 1], e.span);
        if (!el) return std::nullopt;
        if (conds.empty()) return el;
        branches.push_back(std::move(*el));
    }
build:
    for (Shaped& b : branches)
        if (!materialize(b, e.span)) return std::nullopt;
    Shaped r;
    r.dims = branches[0].dims;
    for (const Shaped& b : branches)
        if (b.dims != r.dims)
            return none("S205", e.span,
                        fmt::format("if-expression branches have different sizes: {} and {}",
                                    dims_text(r.dims), dims_text(b.dims)));
    std::int64_t count = r.count();
    for (std::int64_t k = 0; k < count; ++k) {
        std::vector<ExprPtr> parts;
        for (std::size_t i = 0; i < conds.size(); ++i) {
            parts.push_back(conds[i]);
            parts.push_back(branches[i].elems[static_cast<std::size_t>(k)]);
        }
        parts.push_back(branches.back().elems[static_cast<std::size_t>(k)]);
        r.elems.push_back(expr::if_expr(std::move(parts), e.span));
    }
    return r;
}

std::optional<Shaped> Scalarizer::index_expr(const Expr& e) {
    if (e.args.empty()) return none("S200", e.span, "malformed subscript expression");
    // `{x1, x2, ...}[k, ...]`: descend into element k without expanding the others, so that
    // `sum(x[i] for i in 1:n)` stays linear in n
    if (e.args[0] && e.args[0]->kind == ExprKind::Array && e.args.size() >= 2 && e.args[1] &&
        e.args[1]->kind != ExprKind::Colon) {
        auto v = known_value(*e.args[1], "subscript");
        if (!v) return std::nullopt;
        if (v->is_scalar() && v->type != ScalarType::Real && v->type != ScalarType::String) {
            std::int64_t k = v->ints[0] + (v->type == ScalarType::Boolean ? 1 : 0);
            auto size = static_cast<std::int64_t>(e.args[0]->args.size());
            if (k < 1 || k > size)
                return none("S223", e.args[1]->span,
                            fmt::format("index {} is out of bounds for size {}", k, size));
            const ExprPtr& elem = e.args[0]->args[static_cast<std::size_t>(k - 1)];
            if (e.args.size() == 2) return expand(elem, e.span);
            std::vector<ExprPtr> rest(e.args.begin() + 2, e.args.end());
            return expand(*index(elem, std::move(rest), e.span));
        }
    }
    auto base = expand(e.args[0], e.span);
    if (!base) return std::nullopt;
    std::size_t nsubs = e.args.size() - 1;
    if (nsubs > base->dims.size())
        return none("S208", e.span,
                    fmt::format("too many subscripts: {} for an array of {} dimension{}", nsubs,
                                base->dims.size(), base->dims.size() == 1 ? "" : "s"));
    std::vector<std::vector<std::int64_t>> picks(base->dims.size());
    std::vector<std::int64_t> kept;
    for (std::size_t k = 0; k < base->dims.size(); ++k) {
        std::int64_t size = base->dims[k];
        const ExprPtr sub = k < nsubs ? e.args[k + 1] : nullptr;
        if (!sub || sub->kind == ExprKind::Colon) {
            for (std::int64_t i = 1; i <= size; ++i) picks[k].push_back(i);
            kept.push_back(size);
            continue;
        }
        auto v = known_value(*sub, "subscript");
        if (!v) return std::nullopt;
        if (v->type == ScalarType::Real || v->type == ScalarType::String || v->dims.size() > 1)
            return none("S208", sub->span,
                        "subscript must be an Integer, Boolean or enumeration scalar or vector");
        if (!v->is_scalar()) kept.push_back(v->element_count());
        for (std::int64_t i = 0; i < v->element_count(); ++i) {
            std::int64_t x =
                v->ints[static_cast<std::size_t>(i)] + (v->type == ScalarType::Boolean ? 1 : 0);
            if (x < 1 || x > size)
                return none("S223", sub->span,
                            fmt::format("index {} is out of bounds for size {}", x, size));
            picks[k].push_back(x);
        }
    }
    if (!materialize(*base, e.span)) return std::nullopt;
    Shaped r;
    r.dims = kept;
    std::int64_t total = element_count(kept);
    if (!check_count(total, e.span)) return std::nullopt;
    auto st = strides_of(base->dims);
    std::vector<std::size_t> pos(picks.size(), 0);
    for (std::int64_t n = 0; n < total; ++n) {
        std::int64_t fi = 0;
        for (std::size_t k = 0; k < picks.size(); ++k) fi += (picks[k][pos[k]] - 1) * st[k];
        r.elems.push_back(base->elems[static_cast<std::size_t>(fi)]);
        for (std::size_t k = picks.size(); k-- > 0;) {
            if (++pos[k] < picks[k].size()) break;
            pos[k] = 0;
        }
    }
    return r;
}

std::optional<Shaped> Scalarizer::reduction(const Expr& e) {
    if (e.args.size() < 2 || !e.args[0]) return none("S200", e.span, "malformed reduction");
    std::size_t niter = e.args.size() - 1;
    // each iterator's values, as expressions (constants when the range is known)
    std::vector<std::vector<ExprPtr>> values(niter);
    for (std::size_t k = 0; k < niter; ++k) {
        const ExprPtr& r = e.args[k + 1];
        auto v = r ? try_evaluate(*r, eval_) : std::nullopt;
        if (v && !v->is_scalar()) {
            for (std::int64_t i = 1; i <= v->dims[0]; ++i)
                values[k].push_back(expr::constant(
                    v->dims.size() == 1 ? v->element(i - 1) : v->slice_first(i), r->span));
            continue;
        }
        auto s = expand(r, e.span);
        if (!s || !materialize(*s, e.span)) return std::nullopt;
        if (s->dims.size() != 1)
            return none("S241", r->span, "iterator range must be a vector known at compile time");
        values[k] = s->elems;
    }
    std::vector<Shaped> items;
    bool ok = true;
    std::int64_t produced = 0;
    // bind each iterator in turn (saving an enclosing binding of the same slot)
    std::vector<std::optional<ExprPtr>> saved(niter);
    for (std::size_t k = 0; k < niter; ++k) {
        auto it = bound_.find(e.index + static_cast<std::int32_t>(k));
        if (it != bound_.end()) saved[k] = it->second;
    }
    auto loop = [&](auto& self, std::size_t level) -> void {
        if (!ok) return;
        if (level == niter) {
            if (++produced > limits_.max_elements) {
                ok = check_count(produced, e.span);
                return;
            }
            auto s = expand(*e.args[0]);
            if (!s) {
                ok = false;
                return;
            }
            items.push_back(std::move(*s));
            return;
        }
        std::size_t k = niter - 1 - level;  // the last iterator is the outermost
        auto slot = e.index + static_cast<std::int32_t>(k);
        for (const ExprPtr& v : values[k]) {
            bound_[slot] = v;
            self(self, level + 1);
        }
    };
    loop(loop, 0);
    for (std::size_t k = 0; k < niter; ++k) {
        auto slot = e.index + static_cast<std::int32_t>(k);
        if (saved[k])
            bound_[slot] = *saved[k];
        else
            bound_.erase(slot);
    }
    if (!ok) return std::nullopt;
    if (e.builtin == Builtin::ArrayCtor) {
        std::vector<std::int64_t> outer;
        for (std::size_t k = niter; k-- > 0;)
            outer.push_back(static_cast<std::int64_t>(values[k].size()));
        return stack(std::move(items), std::move(outer), e.span);
    }
    if (items.empty()) {
        bool real = element_real(e);
        switch (e.builtin) {
        case Builtin::Sum: return scalar(real ? expr::real(0, e.span) : integer(0, e.span));
        case Builtin::Product: return scalar(real ? expr::real(1, e.span) : integer(1, e.span));
        default: return none("S241", e.span, "`min`/`max` over an empty range");
        }
    }
    for (Shaped& it : items)
        if (!materialize(it, e.span)) return std::nullopt;
    Shaped acc;
    acc.dims = items[0].dims;
    for (const Shaped& it : items)
        if (it.dims != acc.dims)
            return none("S207", e.span,
                        fmt::format("reduction over arrays of different sizes: {} and {}",
                                    dims_text(acc.dims), dims_text(it.dims)));
    bool minmax = e.builtin == Builtin::Min || e.builtin == Builtin::Max;
    if (minmax && !acc.is_scalar())
        return none("S203", e.span, "`min`/`max` reduction needs a scalar expression");
    if (!minmax && e.builtin != Builtin::Sum && e.builtin != Builtin::Product)
        return none("S200", e.span, "unknown reduction");
    std::vector<ExprPtr> terms(items.size());
    for (std::size_t k = 0; k < items[0].elems.size(); ++k) {
        for (std::size_t i = 0; i < items.size(); ++i) terms[i] = items[i].elems[k];
        if (minmax)
            acc.elems.push_back(chain(terms, [&](const ExprPtr& a, const ExprPtr& b) {
                return fold(call(e.builtin, {a, b}, e.span));
            }));
        else
            acc.elems.push_back(
                op_chain(e.builtin == Builtin::Sum ? Op::Add : Op::Mul, terms, e.span));
    }
    return acc;
}

std::optional<Shaped> Scalarizer::builtin(const Expr& e) {
    Builtin b = e.builtin;
    const auto& args = e.args;
    auto arg = [&](std::size_t i) -> std::optional<Shaped> {
        if (i >= args.size() || !args[i])
            return none("S204", e.span,
                        fmt::format("missing argument {} of `{}`", i + 1, builtin_name(b)));
        auto s = expand(*args[i]);
        if (s && !materialize(*s, e.span)) return std::nullopt;
        return s;
    };
    auto zero = [&](bool real) { return real ? expr::real(0, e.span) : integer(0, e.span); };
    auto each = [&](std::size_t which,
                    const std::function<ExprPtr(const ExprPtr&)>& make) -> std::optional<Shaped> {
        auto a = arg(which);
        if (!a) return std::nullopt;
        for (ExprPtr& x : a->elems) x = fold(make(x));
        return a;
    };
    auto rest_args = [&](std::size_t skip, const ExprPtr& x) {
        std::vector<ExprPtr> v(args.begin(), args.end());
        v[skip] = x;
        return v;
    };
    switch (b) {
    // vectorized scalar operators and functions (Modelica 10.6.12)
    case Builtin::Der:
    case Builtin::Pre:
    case Builtin::Edge:
    case Builtin::Change:
    case Builtin::NoEvent:
    case Builtin::Sin:
    case Builtin::Cos:
    case Builtin::Tan:
    case Builtin::Asin:
    case Builtin::Acos:
    case Builtin::Atan:
    case Builtin::Sinh:
    case Builtin::Cosh:
    case Builtin::Tanh:
    case Builtin::Exp:
    case Builtin::Log:
    case Builtin::Log10:
    case Builtin::Sqrt:
    case Builtin::Abs:
    case Builtin::Sign:
    case Builtin::Ceil:
    case Builtin::Floor:
    case Builtin::RealOf:
        if (args.size() != 1) break;
        return each(0, [&](const ExprPtr& x) { return call(b, {x}, e.span); });
    case Builtin::Gradient: {  // gradient(f, x[i]) for each element of x, f as a scalar
        if (args.size() != 2) break;
        auto f = arg(0);
        if (!f) return std::nullopt;
        if (!f->is_scalar()) return none("S203", e.span, "`gradient` needs a scalar expression `f`");
        const ExprPtr scalar_f = f->elems[0];
        auto x = arg(1);
        if (!x) return std::nullopt;
        for (const ExprPtr& xi : x->elems)  // (once for the array, rather than per element later)
            if (xi->kind != ExprKind::Var)
                return none("R008", args[1]->span, "`gradient(f, x)` needs a variable x (or an array of "
                                                   "variables), not a parameter or an expression");
        for (ExprPtr& xi : x->elems) xi = call(b, {scalar_f, xi}, e.span);
        return x;
    }
    case Builtin::Jacobian: {  // gradient(h[i], x[j]) for each element of h and of x
        if (args.size() != 2) break;
        auto h = arg(0);
        auto x = arg(1);
        if (!h || !x) return std::nullopt;
        for (const ExprPtr& xj : x->elems)
            if (xj->kind != ExprKind::Var)
                return none("R008", args[1]->span, "`jacobian(h, x)` needs a variable x (or an array of "
                                                   "variables), not a parameter or an expression");
        Shaped out;
        out.dims = h->dims;
        out.dims.insert(out.dims.end(), x->dims.begin(), x->dims.end());
        for (const ExprPtr& hi : h->elems)
            for (const ExprPtr& xj : x->elems) out.elems.push_back(call(Builtin::Gradient, {hi, xj}, e.span));
        return out;
    }
    case Builtin::Smooth:
        if (args.size() != 2) break;
        return each(1, [&](const ExprPtr& x) { return call(b, {args[0], x}, e.span); });
    case Builtin::Delay:
        if (args.empty()) break;
        return each(0, [&](const ExprPtr& x) { return call(b, rest_args(0, x), e.span); });
    case Builtin::Homotopy: {
        if (args.size() != 2) break;
        auto a = arg(0), s = arg(1);
        if (!a || !s) return std::nullopt;
        if (a->dims != s->dims)
            return none("S207", e.span, "`homotopy` arguments of different sizes");
        for (std::size_t i = 0; i < a->elems.size(); ++i)
            a->elems[i] = call(b, {a->elems[i], s->elems[i]}, e.span);
        return a;
    }
    case Builtin::Size:
    case Builtin::Ndims: {
        auto a = expand(args.empty() ? nullptr : args[0], e.span);
        if (!a) return std::nullopt;
        if (b == Builtin::Ndims)
            return scalar(integer(static_cast<std::int64_t>(a->dims.size()), e.span));
        for (auto d : a->dims)
            if (d < 0) return none("S241", e.span, "array size is not known at compile time");
        if (args.size() == 1 || !args[1]) {
            Value v;
            v.type = ScalarType::Integer;
            v.ints = a->dims;
            v.dims = {static_cast<std::int64_t>(a->dims.size())};
            return expand(*expr::constant(std::move(v), e.span));
        }
        auto k = int_constant(args[1], e.span, "dimension of `size`");
        if (!k) return std::nullopt;
        if (*k < 1 || *k > static_cast<std::int64_t>(a->dims.size()))
            return none("S223", args[1]->span,
                        fmt::format("dimension {} is out of bounds for an array with {} "
                                    "dimension{}",
                                    *k, a->dims.size(), a->dims.size() == 1 ? "" : "s"));
        return scalar(integer(a->dims[static_cast<std::size_t>(*k - 1)], e.span));
    }
    case Builtin::Sum:
    case Builtin::Product: {
        auto a = arg(0);
        if (!a) return std::nullopt;
        bool real = element_real(e);
        if (a->elems.empty())
            return scalar(b == Builtin::Sum ? zero(real)
                                            : (real ? expr::real(1, e.span) : integer(1, e.span)));
        return scalar(op_chain(b == Builtin::Sum ? Op::Add : Op::Mul, a->elems, e.span));
    }
    case Builtin::Min:
    case Builtin::Max: {
        if (args.size() == 2 && args[1]) break;
        auto a = arg(0);
        if (!a) return std::nullopt;
        if (a->is_scalar()) return a;
        if (a->elems.empty()) return none("S241", e.span, "`min`/`max` of an empty array");
        return scalar(chain(a->elems, [&](const ExprPtr& x, const ExprPtr& y) {
            return fold(call(b, {x, y}, e.span));
        }));
    }
    case Builtin::Transpose: {
        auto a = arg(0);
        if (!a) return std::nullopt;
        if (a->dims.size() < 2) return none("S203", e.span, "`transpose` needs a matrix");
        Shaped r;
        r.dims = a->dims;
        std::swap(r.dims[0], r.dims[1]);
        std::int64_t n = a->dims[0], m = a->dims[1];
        std::int64_t rest = n * m == 0 ? 0 : a->count() / (n * m);
        r.elems.resize(a->elems.size());
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < m; ++j)
                for (std::int64_t k = 0; k < rest; ++k)
                    r.elems[static_cast<std::size_t>((j * n + i) * rest + k)] =
                        a->elems[static_cast<std::size_t>((i * m + j) * rest + k)];
        return r;
    }
    case Builtin::Cross: {
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        if (x->dims != std::vector<std::int64_t>{3} || y->dims != std::vector<std::int64_t>{3})
            return none("S203", e.span, "`cross` needs two 3-vectors");
        Shaped r;
        r.dims = {3};
        for (int i = 0; i < 3; ++i) {
            auto j = static_cast<std::size_t>((i + 1) % 3),
                 k = static_cast<std::size_t>((i + 2) % 3);
            r.elems.push_back(bin(Op::Sub, bin(Op::Mul, x->elems[j], y->elems[k], e.span),
                                  bin(Op::Mul, x->elems[k], y->elems[j], e.span), e.span));
        }
        return r;
    }
    case Builtin::Skew: {
        auto x = arg(0);
        if (!x) return std::nullopt;
        if (x->dims != std::vector<std::int64_t>{3})
            return none("S203", e.span, "`skew` needs a 3-vector");
        auto z = zero(element_real(*args[0]));
        auto neg = [&](std::size_t i) { return fold(unary(Op::Neg, x->elems[i], e.span)); };
        Shaped r;
        r.dims = {3, 3};
        r.elems = {z, neg(2), x->elems[1], x->elems[2], z, neg(0), neg(1), x->elems[0], z};
        return r;
    }
    case Builtin::OuterProduct: {
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        if (x->dims.size() != 1 || y->dims.size() != 1)
            return none("S203", e.span, "`outerProduct` needs two vectors");
        Shaped r;
        r.dims = {x->dims[0], y->dims[0]};
        if (!check_count(r.count(), e.span)) return std::nullopt;
        for (const ExprPtr& a : x->elems)
            for (const ExprPtr& c : y->elems) r.elems.push_back(bin(Op::Mul, a, c, e.span));
        return r;
    }
    case Builtin::Symmetric: {
        auto a = arg(0);
        if (!a) return std::nullopt;
        if (a->dims.size() != 2 || a->dims[0] != a->dims[1])
            return none("S203", e.span, "`symmetric` needs a square matrix");
        std::int64_t n = a->dims[0];
        Shaped r = *a;
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < i; ++j)
                r.elems[static_cast<std::size_t>(i * n + j)] =
                    a->elems[static_cast<std::size_t>(j * n + i)];
        return r;
    }
    case Builtin::Identity:
    case Builtin::Zeros:
    case Builtin::Ones:
    case Builtin::Fill:
    case Builtin::Linspace:
    case Builtin::Cat: {
        // sizes must be known: evaluate the size arguments, keep the element expressions
        if (b == Builtin::Identity || b == Builtin::Zeros || b == Builtin::Ones) {
            auto v = known_value(e, "array size");
            if (!v) return std::nullopt;
            return expand(*expr::constant(std::move(*v), e.span));
        }
        if (b == Builtin::Fill) {
            auto s = arg(0);
            if (!s) return std::nullopt;
            std::vector<std::int64_t> dims;
            for (std::size_t i = 1; i < args.size(); ++i) {
                auto n = int_constant(args[i], e.span, "size of `fill`");
                if (!n) return std::nullopt;
                dims.push_back(*n);
            }
            std::int64_t reps = element_count(dims);
            if (!check_count(reps * std::max<std::int64_t>(1, s->count()), e.span))
                return std::nullopt;
            Shaped r;
            r.dims = dims;
            r.dims.insert(r.dims.end(), s->dims.begin(), s->dims.end());
            for (std::int64_t k = 0; k < reps; ++k)
                r.elems.insert(r.elems.end(), s->elems.begin(), s->elems.end());
            return r;
        }
        if (b == Builtin::Linspace) {
            auto x1 = arg(0), x2 = arg(1);
            if (!x1 || !x2) return std::nullopt;
            auto n = int_constant(args.size() > 2 ? args[2] : nullptr, e.span, "`n` of `linspace`");
            if (!n) return std::nullopt;
            if (*n < 2) return none("S203", e.span, "`linspace` needs n >= 2");
            if (!check_count(*n, e.span)) return std::nullopt;
            Shaped r;
            r.dims = {*n};
            ExprPtr a = x1->elems[0], c = x2->elems[0];
            for (std::int64_t i = 0; i < *n; ++i) {
                double f = static_cast<double>(i) / static_cast<double>(*n - 1);
                r.elems.push_back(i == 0 ? fold(call(Builtin::RealOf, {a}, e.span))
                                         : bin(Op::Add, a,
                                               bin(Op::Mul, bin(Op::Sub, c, a, e.span),
                                                   expr::real(f, e.span), e.span),
                                               e.span));
            }
            return r;
        }
        // cat(k, A, B, ...)
        auto k = int_constant(args.empty() ? nullptr : args[0], e.span, "dimension of `cat`");
        if (!k) return std::nullopt;
        std::vector<Shaped> parts;
        for (std::size_t i = 1; i < args.size(); ++i) {
            auto p = arg(i);
            if (!p) return std::nullopt;
            parts.push_back(std::move(*p));
        }
        if (parts.empty()) return none("S204", e.span, "`cat` needs at least one array");
        std::size_t nd = parts[0].dims.size();
        if (*k < 1 || *k > static_cast<std::int64_t>(nd))
            return none("S203", args[0]->span, "`cat` dimension out of range");
        auto kd = static_cast<std::size_t>(*k - 1);
        std::vector<std::int64_t> dims = parts[0].dims;
        dims[kd] = 0;
        for (const Shaped& p : parts) {
            bool fits = p.dims.size() == nd;
            for (std::size_t d = 0; fits && d < nd; ++d)
                if (d != kd && p.dims[d] != parts[0].dims[d]) fits = false;
            if (!fits)
                return none("S207", e.span,
                            fmt::format("`cat` along dimension {}: {} does not fit {}", *k,
                                        dims_text(p.dims), dims_text(parts[0].dims)));
            dims[kd] += p.dims[kd];
        }
        std::int64_t outer = 1, inner = 1;
        for (std::size_t d = 0; d < kd; ++d) outer *= dims[d];
        for (std::size_t d = kd + 1; d < nd; ++d) inner *= dims[d];
        Shaped r;
        r.dims = dims;
        for (std::int64_t o = 0; o < outer; ++o)
            for (const Shaped& p : parts) {
                std::int64_t chunk = p.dims[kd] * inner;
                for (std::int64_t c = 0; c < chunk; ++c)
                    r.elems.push_back(p.elems[static_cast<std::size_t>(o * chunk + c)]);
            }
        return r;
    }
    case Builtin::Diagonal: {
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (v->dims.size() != 1) return none("S203", e.span, "`diagonal` needs a vector");
        std::int64_t n = v->dims[0];
        if (!check_count(n * n, e.span)) return std::nullopt;
        auto z = zero(element_real(*args[0]));
        Shaped r;
        r.dims = {n, n};
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < n; ++j)
                r.elems.push_back(i == j ? v->elems[static_cast<std::size_t>(i)] : z);
        return r;
    }
    case Builtin::Vector:
    case Builtin::Matrix:
    case Builtin::Scalar: {
        auto a = arg(0);
        if (!a) return std::nullopt;
        if (b == Builtin::Scalar) {
            if (a->count() != 1) return none("S203", e.span, "`scalar` needs an array of size 1");
            return scalar(a->elems[0]);
        }
        if (b == Builtin::Vector) {
            int big = 0;
            for (auto d : a->dims) big += d != 1;
            if (big > 1)
                return none("S203", e.span,
                            "`vector` needs an array with at most one size different from 1");
            a->dims = {a->count()};
            return a;
        }
        for (std::size_t d = 2; d < a->dims.size(); ++d)
            if (a->dims[d] != 1)
                return none("S203", e.span, "`matrix` needs sizes 1 beyond the second dimension");
        if (a->dims.empty())
            a->dims = {1, 1};
        else if (a->dims.size() == 1)
            a->dims = {a->dims[0], 1};
        else
            a->dims.resize(2);
        return a;
    }
    case Builtin::ArrayCtor: {
        std::vector<Shaped> parts;
        for (std::size_t i = 0; i < args.size(); ++i) {
            auto p = arg(i);
            if (!p) return std::nullopt;
            parts.push_back(std::move(*p));
        }
        return stack(std::move(parts), {static_cast<std::int64_t>(args.size())}, e.span);
    }
    default: break;
    }
    // everything else: a call with scalarized arguments
    std::vector<ExprPtr> new_args;
    for (const ExprPtr& a : args) {
        if (!a) {
            new_args.push_back(nullptr);
            continue;
        }
        auto s = expand(*a);
        if (!s) return std::nullopt;
        new_args.push_back(rebuild(*s, a->span, true));
    }
    return opaque_call(e, std::move(new_args));
}

}  // namespace

flat::ExprPtr scalarize(const flat::ExprPtr& e, TypeContext& types, EvalContext& eval,
                        syntax::Diagnostics& diags, const ScalarizeLimits& limits) {
    if (!e) return nullptr;
    if (!type_of(*e, types, diags)) return nullptr;
    Scalarizer s(types, eval, diags, limits);
    auto shaped = s.expand(*e);
    if (!shaped) return nullptr;
    return s.rebuild(*shaped, e->span, true);
}

std::vector<std::int64_t> array_shape(const flat::Expr& e) {
    std::vector<std::int64_t> dims;
    const Expr* cur = &e;
    while (cur && cur->kind == ExprKind::Array) {
        dims.push_back(static_cast<std::int64_t>(cur->args.size()));
        cur = cur->args.empty() ? nullptr : cur->args[0].get();
    }
    return dims;
}

std::vector<flat::ExprPtr> array_elements(const flat::ExprPtr& e) {
    std::vector<flat::ExprPtr> out;
    std::function<void(const flat::ExprPtr&)> walk = [&](const flat::ExprPtr& x) {
        if (x && x->kind == ExprKind::Array) {
            for (const flat::ExprPtr& a : x->args) walk(a);
        } else {
            out.push_back(x);
        }
    };
    walk(e);
    return out;
}

std::optional<std::vector<ScalarEquation>> split_equation(const flat::ExprPtr& lhs,
                                                          const flat::ExprPtr& rhs,
                                                          syntax::Span span, TypeContext& types,
                                                          syntax::Diagnostics& diags) {
    if (!lhs || !rhs) {
        diags.error("S200", span, "missing side of an equation");
        return std::nullopt;
    }
    auto shape_of = [&](const flat::ExprPtr& x) -> std::optional<ExprType> {
        if (x->kind == ExprKind::Array) {
            auto t = type_of(*x, types, diags);
            return t;
        }
        return type_of(*x, types, diags);
    };
    auto lt = shape_of(lhs);
    if (!lt) return std::nullopt;
    auto rt = shape_of(rhs);
    if (!rt) return std::nullopt;
    const auto* enums = &types.enums();
    if (lt->dims != rt->dims) {
        diags.error("S240", span,
                    fmt::format("array equation sizes differ: `{}` = `{}`", to_string(*lt, enums),
                                to_string(*rt, enums)));
        return std::nullopt;
    }
    std::vector<ScalarEquation> out;
    if (lt->is_scalar()) {
        out.push_back({lhs, rhs, 1});
        return out;
    }
    bool lhs_expanded = lhs->kind == ExprKind::Array;
    bool rhs_expanded = rhs->kind == ExprKind::Array;
    std::int64_t n = element_count(lt->dims);
    if (!lhs_expanded || !rhs_expanded) {
        // one side is an unexpanded array-valued call: keep `{x[1], x[2]} = f(y)` whole
        out.push_back({lhs, rhs, static_cast<std::int32_t>(n)});
        return out;
    }
    auto ls = array_elements(lhs), rs = array_elements(rhs);
    for (std::size_t i = 0; i < ls.size() && i < rs.size(); ++i) out.push_back({ls[i], rs[i], 1});
    return out;
}

}  // namespace lbrm::expr
