// Forward-mode differentiation of flat expressions inside function bodies (see the header).
#include "lang/symbolic/function_derivative_expr.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/builtins.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace lbrm::symbolic::detail {

using flat::Builtin;
using flat::ExprKind;
using flat::ExprPtr;
using flat::Op;
namespace ex = lbrm::expr;

namespace {

// Builders that read a null operand as zero, so zero terms vanish where they arise.
ExprPtr neg(const ExprPtr& a) { return a ? ex::unary(Op::Neg, a, a->span) : nullptr; }
ExprPtr plus(Op op, const ExprPtr& a, const ExprPtr& b) {  // op: Add or ElemAdd
    if (!a) return b;
    if (!b) return a;
    return ex::binary(op, a, b, a->span);
}
ExprPtr minus(Op op, const ExprPtr& a, const ExprPtr& b) {  // op: Sub or ElemSub
    if (!b) return a;
    if (!a) return neg(b);
    return ex::binary(op, a, b, a->span);
}
ExprPtr times(Op op, const ExprPtr& a, const ExprPtr& b) {  // op: Mul or ElemMul
    if (!a || !b) return nullptr;
    return ex::binary(op, a, b, a->span);
}
ExprPtr over(Op op, const ExprPtr& a, const ExprPtr& b) {  // op: Div or ElemDiv; a / b
    if (!a) return nullptr;
    return ex::binary(op, a, b, a->span);
}
ExprPtr fn1(Builtin b, const ExprPtr& x) { return ex::call(b, {x}, x->span); }

/// The exponent minus one, folded when it is a literal.
ExprPtr minus_one(const ExprPtr& b, Op sub) {
    if (const ex::Value* v = ex::constant_value(*b); v && v->is_scalar() && v->is_numeric()) {
        if (v->type == flat::ScalarType::Integer) return ex::integer(v->ints[0] - 1, b->span);
        return ex::real(v->reals[0] - 1, b->span);
    }
    return ex::binary(sub, b, ex::integer(1, b->span), b->span);
}

bool is_zero_builtin(Builtin b) {
    switch (b) {
    // piecewise constant between events, or not numeric
    case Builtin::Sign:
    case Builtin::Ceil:
    case Builtin::Floor:
    case Builtin::Integer:
    case Builtin::IntegerOfEnum:
    case Builtin::StringOf:
    case Builtin::Div:
    case Builtin::Size:
    case Builtin::Ndims:
    case Builtin::Identity:
    case Builtin::Zeros:
    case Builtin::Ones:
    case Builtin::Assert:
    case Builtin::Terminate:
    case Builtin::None: return true;
    default: return false;
    }
}

bool is_arithmetic(Op op) {
    switch (op) {
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
    case Op::ElemAdd:
    case Op::ElemSub:
    case Op::ElemMul:
    case Op::ElemDiv:
    case Op::ElemPow: return true;
    default: return false;
    }
}

const ExprPtr kZero;

}  // namespace

expr::ExprType ModelTypes::variable(std::int32_t index) {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.variables.size())
        return expr::ExprType::real();
    const flat::Variable& v = model_.variables[static_cast<std::size_t>(index)];
    expr::ExprType t;
    t.scalar = v.type;
    t.enum_type = v.enum_type;
    return t;
}

ExprDeriver::ExprDeriver(const flat::FlatModel& model, const flat::Function& fn,
                         std::vector<std::int32_t> companion, CallDerivative calls)
    : model_(model), model_types_(model), types_(model_types_, fn),
      companion_(std::move(companion)), calls_(std::move(calls)) {}

bool ExprDeriver::fail(std::string why) {
    why_ = std::move(why);
    return false;
}

const ExprPtr& ExprDeriver::d_of(const ExprPtr& e) const {
    if (!e) return kZero;
    auto it = memo_.find(e.get());
    return it == memo_.end() ? kZero : it->second;
}

std::optional<expr::ExprType> ExprDeriver::type_of(const ExprPtr& e) {
    if (auto it = type_memo_.find(e.get()); it != type_memo_.end()) return it->second;
    syntax::SourceManager sources;
    syntax::Diagnostics scratch(sources);
    // Iterators of enclosing reductions are typed only inside their reduction: a subexpression
    // of a reduction body is typed with them taken as Integer scalars (ranges of numbers; a
    // reduction over the rows of a matrix is not typed right, and zero_like fails safely below
    // only if type_of fails).
    ExprPtr typed = e;
    std::vector<const flat::Expr*> stack{e.get()};
    std::vector<std::int32_t> slots;
    while (!stack.empty()) {
        const flat::Expr* n = stack.back();
        stack.pop_back();
        if (n->kind == ExprKind::Iterator) slots.push_back(n->index);
        for (const auto& a : n->args)
            if (a) stack.push_back(a.get());
    }
    for (std::int32_t s : slots) typed = ex::substitute_iterator(typed, s, ex::Value::integer(1));
    auto t = ex::type_of(*typed, types_, scratch);
    if (!t) {
        why_ = "unsupported: the shape of a subexpression cannot be determined";
        return std::nullopt;
    }
    type_memo_.emplace(e.get(), *t);
    return t;
}

int ExprDeriver::rank(const ExprPtr& e) {
    if (const ex::Value* v = ex::constant_value(*e)) return static_cast<int>(v->dims.size());
    auto t = type_of(e);
    return t ? static_cast<int>(t->dims.size()) : -1;
}

ExprPtr ExprDeriver::zero_like(const ExprPtr& e) {
    if (const ex::Value* v = ex::constant_value(*e))
        return v->is_scalar() ? ex::real(0, e->span)
                              : ex::constant(ex::Value::filled(ex::Value::real(0), v->dims), e->span);
    auto t = type_of(e);
    if (!t) return nullptr;
    if (t->dims.empty()) return ex::real(0, e->span);
    bool known = true;
    for (auto n : t->dims) known = known && n >= 0;
    if (known) return ex::constant(ex::Value::filled(ex::Value::real(0), t->dims), e->span);
    std::vector<ExprPtr> sizes;
    for (std::size_t k = 0; k < t->dims.size(); ++k)
        sizes.push_back(ex::call(Builtin::Size, {e, ex::integer(static_cast<std::int64_t>(k) + 1)},
                                 e->span));
    return ex::call(Builtin::Zeros, std::move(sizes), e->span);
}

ExprPtr ExprDeriver::derive_or_zero(const ExprPtr& e) {
    ExprPtr d;
    if (!derive(e, d)) return nullptr;
    return d ? d : zero_like(e);
}

void ExprDeriver::needed_args(const flat::Expr& e, std::vector<std::size_t>& out) const {
    out.clear();
    auto all = [&](std::size_t from) {
        for (std::size_t k = from; k < e.args.size(); ++k) out.push_back(k);
    };
    switch (e.kind) {
    case ExprKind::Unary:
        if (e.op == Op::Neg) all(0);
        return;
    case ExprKind::Binary:
        if (is_arithmetic(e.op)) all(0);
        return;
    case ExprKind::If:
        for (std::size_t k = 1; k < e.args.size(); k += 2) out.push_back(k);
        if (!e.args.empty()) out.push_back(e.args.size() - 1);
        return;
    case ExprKind::Call:
        if (e.builtin == Builtin::None) {
            all(0);
            return;
        }
        if (is_zero_builtin(e.builtin)) return;
        if (e.builtin == Builtin::Fill || e.builtin == Builtin::Smooth)
            out.push_back(e.builtin == Builtin::Fill ? 0 : 1);
        else if (e.builtin == Builtin::Linspace)
            out = {0, 1};
        else if (e.builtin == Builtin::Cat)
            all(1);
        else
            all(0);
        return;
    case ExprKind::Array:
    case ExprKind::Range:
    case ExprKind::Reduction: all(0); return;
    case ExprKind::Index: out.push_back(0); return;
    default: return;
    }
}

bool ExprDeriver::derive(const ExprPtr& root, ExprPtr& out) {
    out = nullptr;
    if (!root) return true;
    struct Item {
        ExprPtr e;
        bool expanded;
    };
    std::vector<Item> stack{{root, false}};
    std::vector<std::size_t> need;
    while (!stack.empty()) {
        if (memo_.count(stack.back().e.get())) {
            stack.pop_back();
            continue;
        }
        if (!stack.back().expanded) {
            stack.back().expanded = true;
            ExprPtr e = stack.back().e;
            needed_args(*e, need);
            for (std::size_t k : need)
                if (k < e->args.size() && e->args[k] && !memo_.count(e->args[k].get()))
                    stack.push_back({e->args[k], false});
            continue;
        }
        ExprPtr e = std::move(stack.back().e);
        stack.pop_back();
        ExprPtr d;
        if (!combine(e, d)) return false;
        memo_.emplace(e.get(), std::move(d));
    }
    out = d_of(root);
    return true;
}

bool ExprDeriver::combine(const ExprPtr& ep, ExprPtr& out) {
    const flat::Expr& e = *ep;
    out = nullptr;
    switch (e.kind) {
    case ExprKind::Constant:
    case ExprKind::Var:  // a package constant: functions read no time-varying model variable
    case ExprKind::Iterator:
    case ExprKind::Time:
    case ExprKind::Colon: return true;
    case ExprKind::Local:
        if (e.index >= 0 && static_cast<std::size_t>(e.index) < companion_.size() &&
            companion_[static_cast<std::size_t>(e.index)] >= 0)
            out = ex::local(companion_[static_cast<std::size_t>(e.index)], e.span);
        return true;
    case ExprKind::Unary:
        if (e.op == Op::Neg) out = neg(d_of(e.args[0]));
        return true;
    case ExprKind::Binary: return binary_rule(ep, out);
    case ExprKind::If: {
        bool any = false;
        for (std::size_t k = 1; k < e.args.size(); k += 2) any = any || d_of(e.args[k]);
        any = any || d_of(e.args.back());
        if (!any) return true;
        std::vector<ExprPtr> parts = e.args;
        for (std::size_t k = 0; k < parts.size(); ++k) {
            bool value_part = k % 2 == 1 || k + 1 == parts.size();
            if (!value_part) continue;
            ExprPtr d = d_of(e.args[k]);
            parts[k] = d ? d : zero_like(e.args[k]);
            if (!parts[k]) return false;
        }
        out = ex::if_expr(std::move(parts), e.span);
        return true;
    }
    case ExprKind::Call:
        if (e.builtin == Builtin::None) {
            // in an expression a call yields its first output
            const FunctionDerivative* used = nullptr;
            ExprPtr call;
            if (!derive_call(ep, call, used)) return false;
            if (!used || used->output_of.empty() || used->output_of[0] < 0) return true;
            if (used->output_of[0] != 0)
                return fail("the derivative of a call's first output is not the first output "
                            "of its derivative function");
            out = call;
            return true;
        }
        return builtin_rule(ep, out);
    case ExprKind::Array: {
        bool any = false;
        for (const auto& a : e.args) any = any || d_of(a);
        if (!any) return true;
        std::vector<ExprPtr> elems;
        for (const auto& a : e.args) {
            ExprPtr d = d_of(a);
            elems.push_back(d ? d : zero_like(a));
            if (!elems.back()) return false;
        }
        out = ex::array(std::move(elems), e.span);
        return true;
    }
    case ExprKind::Index: {
        ExprPtr d = d_of(e.args[0]);
        if (!d) return true;
        std::vector<ExprPtr> args = e.args;
        args[0] = d;
        out = ex::with_args(e, std::move(args));
        return true;
    }
    case ExprKind::Range:
        for (const auto& a : e.args)
            if (d_of(a))
                return fail("unsupported: derivative of a range whose bounds vary with the inputs");
        return true;
    case ExprKind::Reduction: {
        for (std::size_t k = 1; k < e.args.size(); ++k)
            if (d_of(e.args[k]))
                return fail(
                    "unsupported: derivative of a reduction whose iterator range varies with the "
                    "inputs");
        ExprPtr body = d_of(e.args[0]);
        if (!body) return true;
        if (e.builtin != Builtin::Sum && e.builtin != Builtin::ArrayCtor)
            return fail(fmt::format("unsupported: derivative of a `{}` reduction",
                                    ex::builtin_name(e.builtin)));
        std::vector<ExprPtr> args = e.args;
        args[0] = body;
        out = ex::with_args(e, std::move(args));
        return true;
    }
    case ExprKind::Tuple: return fail("an output list is not an expression");
    }
    return true;
}

bool ExprDeriver::binary_rule(const ExprPtr& ep, ExprPtr& out) {
    const flat::Expr& e = *ep;
    const ExprPtr& a = e.args[0];
    const ExprPtr& b = e.args[1];
    const ExprPtr& da = d_of(a);
    const ExprPtr& db = d_of(b);
    if (!da && !db) return true;
    switch (e.op) {
    case Op::Add: out = plus(Op::Add, da, db); return true;
    case Op::Sub: out = minus(Op::Sub, da, db); return true;
    case Op::ElemAdd:
    case Op::ElemSub: {
        // `s .+ A`: a zero d(A) still gives the result its shape
        ExprPtr x = da, y = db;
        if (!da || !db) {
            const ExprPtr& zero_side = da ? b : a;
            const ExprPtr& other = da ? a : b;
            int rz = rank(zero_side);
            if (rz < 0) return false;
            if (rz > 0) {
                int ro = rank(other);
                if (ro < 0) return false;
                if (ro == 0) {
                    (da ? y : x) = zero_like(zero_side);
                    if (!(da ? y : x)) return false;
                }
            }
        }
        out = e.op == Op::ElemAdd ? plus(Op::ElemAdd, x, y) : minus(Op::ElemSub, x, y);
        return true;
    }
    case Op::Mul:
    case Op::ElemMul:
        // bilinear: holds for scalar, elementwise, matrix and dot products
        out = plus(e.op == Op::Mul ? Op::Add : Op::ElemAdd, times(e.op, da, b), times(e.op, a, db));
        return true;
    case Op::Div: {
        // d(a / b) = da / b - (a / b) * db / b   (b scalar)
        ExprPtr t2 = db ? ex::binary(Op::Div, ex::binary(Op::Mul, ep, db, e.span), b, e.span)
                        : nullptr;
        out = minus(Op::Sub, over(Op::Div, da, b), t2);
        return true;
    }
    case Op::ElemDiv: {
        ExprPtr t2 = db ? ex::binary(Op::ElemDiv, ex::binary(Op::ElemMul, ep, db, e.span), b,
                                     e.span)
                        : nullptr;
        out = minus(Op::ElemSub, over(Op::ElemDiv, da, b), t2);
        return true;
    }
    case Op::Pow: {
        int ra = rank(a);
        if (ra < 0) return false;
        if (ra > 0) {
            // A ^ k of a square matrix: d = sum_{j<k} A^j dA A^(k-1-j)
            const ex::Value* k = ex::constant_value(*b);
            if (db || !k || !k->is_scalar() || k->type != flat::ScalarType::Integer ||
                k->ints[0] < 0)
                return fail("unsupported: derivative of a matrix power with a non-literal "
                            "exponent");
            std::int64_t n = k->ints[0];
            auto power = [&](std::int64_t j) -> ExprPtr {
                if (j == 1) return a;
                return ex::binary(Op::Pow, a, ex::integer(j), e.span);
            };
            ExprPtr sum;
            for (std::int64_t j = 0; j < n; ++j) {
                ExprPtr term = da;
                if (j > 0) term = ex::binary(Op::Mul, power(j), term, e.span);
                if (n - 1 - j > 0) term = ex::binary(Op::Mul, term, power(n - 1 - j), e.span);
                sum = plus(Op::Add, sum, term);
            }
            out = sum;
            return true;
        }
        // d(a ^ b) = b * a ^ (b - 1) * da + a ^ b * log(a) * db
        ExprPtr t1;
        if (da) {
            const ex::Value* k = ex::constant_value(*b);
            if (k && k->is_scalar() && k->is_numeric() && k->as_real() == 1) {
                t1 = da;
            } else if (!(k && k->is_scalar() && k->is_numeric() && k->as_real() == 0)) {
                bool square = k && k->is_scalar() && k->is_numeric() && k->as_real() == 2;
                ExprPtr p = square ? a : ex::binary(Op::Pow, a, minus_one(b, Op::Sub), e.span);
                t1 = ex::binary(Op::Mul, ex::binary(Op::Mul, b, p, e.span), da, e.span);
            }
        }
        ExprPtr t2 = db ? ex::binary(Op::Mul, ex::binary(Op::Mul, ep, fn1(Builtin::Log, a), e.span),
                                     db, e.span)
                        : nullptr;
        out = plus(Op::Add, t1, t2);
        return true;
    }
    case Op::ElemPow: {
        ExprPtr t1 =
            da ? ex::binary(Op::ElemMul,
                            ex::binary(Op::ElemMul, b,
                                       ex::binary(Op::ElemPow, a, minus_one(b, Op::ElemSub),
                                                  e.span),
                                       e.span),
                            da, e.span)
               : nullptr;
        ExprPtr t2 = db ? ex::binary(Op::ElemMul,
                                     ex::binary(Op::ElemMul, ep, fn1(Builtin::Log, a), e.span),
                                     db, e.span)
                        : nullptr;
        out = plus(Op::ElemAdd, t1, t2);
        return true;
    }
    default: return true;  // relations and logic: Boolean, no derivative
    }
}

bool ExprDeriver::builtin_rule(const ExprPtr& ep, ExprPtr& out) {
    const flat::Expr& e = *ep;
    out = nullptr;
    if (is_zero_builtin(e.builtin)) return true;
    const ExprPtr& x = e.args.empty() ? kZero : e.args[0];
    const ExprPtr& dx = e.args.empty() ? kZero : d_of(x);
    auto arg = [&](std::size_t k) -> const ExprPtr& { return k < e.args.size() ? e.args[k] : kZero; };
    auto d = [&](std::size_t k) -> const ExprPtr& { return d_of(arg(k)); };
    auto square = [&](const ExprPtr& v) { return ex::binary(Op::ElemPow, v, ex::integer(2), v->span); };
    auto one = [&] { return ex::real(1, e.span); };
    // elementwise one-argument functions: d f(x) = f'(x) .* dx
    switch (e.builtin) {
    case Builtin::Sin: out = times(Op::ElemMul, fn1(Builtin::Cos, x), dx); return true;
    case Builtin::Cos: out = neg(times(Op::ElemMul, fn1(Builtin::Sin, x), dx)); return true;
    case Builtin::Tan: out = over(Op::ElemDiv, dx, square(fn1(Builtin::Cos, x))); return true;
    case Builtin::Asin:
    case Builtin::Acos: {
        if (!dx) return true;
        ExprPtr root =
            fn1(Builtin::Sqrt, ex::binary(Op::ElemSub, one(), square(x), e.span));
        out = over(Op::ElemDiv, dx, root);
        if (e.builtin == Builtin::Acos) out = neg(out);
        return true;
    }
    case Builtin::Atan:
        if (dx) out = over(Op::ElemDiv, dx, ex::binary(Op::ElemAdd, one(), square(x), e.span));
        return true;
    case Builtin::Sinh: out = times(Op::ElemMul, fn1(Builtin::Cosh, x), dx); return true;
    case Builtin::Cosh: out = times(Op::ElemMul, fn1(Builtin::Sinh, x), dx); return true;
    case Builtin::Tanh:
        if (dx) out = over(Op::ElemDiv, dx, square(fn1(Builtin::Cosh, x)));
        return true;
    case Builtin::Exp: out = times(Op::ElemMul, ep, dx); return true;
    case Builtin::Log: out = over(Op::ElemDiv, dx, x); return true;
    case Builtin::Log10:
        if (dx)
            out = over(Op::ElemDiv, dx,
                       ex::binary(Op::ElemMul, ex::real(std::log(10.0)), x, e.span));
        return true;
    case Builtin::Sqrt:
        if (dx) out = over(Op::ElemDiv, dx, ex::binary(Op::ElemMul, ex::real(2), ep, e.span));
        return true;
    case Builtin::Abs: out = times(Op::ElemMul, fn1(Builtin::Sign, x), dx); return true;
    case Builtin::RealOf: out = dx; return true;
    case Builtin::NoEvent:
        if (dx) out = fn1(Builtin::NoEvent, dx);
        return true;
    case Builtin::Smooth: out = d(1); return true;
    case Builtin::Atan2: {
        // atan2(y, x): (x dy - y dx) / (x^2 + y^2)
        const ExprPtr& y = arg(0);
        const ExprPtr& xx = arg(1);
        ExprPtr num = minus(Op::Sub, times(Op::Mul, xx, d(0)), times(Op::Mul, y, d(1)));
        if (!num) return true;
        ExprPtr den = ex::binary(Op::Add, ex::binary(Op::Pow, xx, ex::integer(2), e.span),
                                 ex::binary(Op::Pow, y, ex::integer(2), e.span), e.span);
        out = ex::binary(Op::Div, num, den, e.span);
        return true;
    }
    case Builtin::Min:
    case Builtin::Max: {
        if (e.args.size() < 2) {
            if (!dx) return true;
            return fail(fmt::format("unsupported: derivative of `{}` of a whole array",
                                    ex::builtin_name(e.builtin)));
        }
        if (!d(0) && !d(1)) return true;
        ExprPtr da = d(0) ? d(0) : ex::real(0, e.span);
        ExprPtr db = d(1) ? d(1) : ex::real(0, e.span);
        ExprPtr cond = ex::binary(e.builtin == Builtin::Min ? Op::Le : Op::Ge, arg(0), arg(1),
                                  e.span);
        out = ex::if_expr({cond, da, db}, e.span);
        return true;
    }
    case Builtin::Mod:
    case Builtin::Rem: {
        // mod(x, y) = x - floor(x / y) * y, rem(x, y) = x - div(x, y) * y: the quotient is
        // piecewise constant
        ExprPtr q = e.builtin == Builtin::Mod
                        ? fn1(Builtin::Floor, ex::binary(Op::Div, arg(0), arg(1), e.span))
                        : ex::call(Builtin::Div, {arg(0), arg(1)}, e.span);
        out = minus(Op::Sub, d(0), times(Op::Mul, q, d(1)));
        return true;
    }
    case Builtin::Homotopy: {
        if (!d(0) && !d(1)) return true;
        ExprPtr a = d(0) ? d(0) : zero_like(arg(0));
        ExprPtr s = d(1) ? d(1) : zero_like(arg(1));
        if (!a || !s) return false;
        out = ex::call(Builtin::Homotopy, {a, s}, e.span);
        return true;
    }
    // linear in their (only varying) argument
    case Builtin::Sum:
    case Builtin::Transpose:
    case Builtin::Skew:
    case Builtin::Diagonal:
    case Builtin::Vector:
    case Builtin::Matrix:
    case Builtin::Scalar:
    case Builtin::Symmetric:
        if (dx) out = ex::call(e.builtin, {dx}, e.span);
        return true;
    case Builtin::Fill: {
        if (!dx) return true;
        std::vector<ExprPtr> args = e.args;
        args[0] = dx;
        out = ex::with_args(e, std::move(args));
        return true;
    }
    case Builtin::Cross:
    case Builtin::OuterProduct: {
        ExprPtr t1 = d(0) ? ex::call(e.builtin, {d(0), arg(1)}, e.span) : nullptr;
        ExprPtr t2 = d(1) ? ex::call(e.builtin, {arg(0), d(1)}, e.span) : nullptr;
        out = plus(Op::Add, t1, t2);
        return true;
    }
    case Builtin::Linspace: {
        if (!d(0) && !d(1)) return true;
        ExprPtr a = d(0) ? d(0) : ex::real(0, e.span);
        ExprPtr b = d(1) ? d(1) : ex::real(0, e.span);
        out = ex::call(Builtin::Linspace, {a, b, arg(2)}, e.span);
        return true;
    }
    case Builtin::Cat:
    case Builtin::ArrayCtor: {
        std::size_t first = e.builtin == Builtin::Cat ? 1 : 0;
        bool any = false;
        for (std::size_t k = first; k < e.args.size(); ++k) any = any || d(k);
        if (!any) return true;
        std::vector<ExprPtr> args = e.args;
        for (std::size_t k = first; k < args.size(); ++k) {
            args[k] = d(k) ? d(k) : zero_like(arg(k));
            if (!args[k]) return false;
        }
        out = ex::with_args(e, std::move(args));
        return true;
    }
    case Builtin::Product:
        if (!dx) return true;
        return fail("unsupported: derivative of `product` of an array");
    default: break;
    }
    // der, pre, edge, change, sample, delay, ...: not in a function that can be differentiated
    bool any = false;
    for (const auto& a : e.args) any = any || d_of(a);
    if (!any) return true;
    return fail(fmt::format("`{}` cannot be differentiated inside a function",
                            ex::builtin_name(e.builtin)));
}

bool ExprDeriver::derive_call(const ExprPtr& ep, ExprPtr& out, const FunctionDerivative*& used) {
    out = nullptr;
    used = nullptr;
    const flat::Expr& e = *ep;
    // the argument derivatives first (a Tuple assignment calls this without derive())
    std::vector<bool> nonzero(e.args.size(), false);
    bool any = false;
    for (std::size_t k = 0; k < e.args.size(); ++k) {
        if (!e.args[k]) continue;
        ExprPtr d;
        if (!derive(e.args[k], d)) return false;
        nonzero[k] = d != nullptr;
        any = any || nonzero[k];
    }
    if (!any) return true;
    const auto& fns = model_.functions;
    const std::string callee = e.index >= 0 && static_cast<std::size_t>(e.index) < fns.size()
                                   ? fns[static_cast<std::size_t>(e.index)].name
                                   : std::string("?");
    std::string why;
    const FunctionDerivative* fd = calls_(e.index, nonzero, why);
    if (!fd) return fail(fmt::format("cannot differentiate the call of `{}`: {}", callee, why));
    const flat::Function& f = fns[static_cast<std::size_t>(e.index)];
    const flat::Function& g = fns[static_cast<std::size_t>(fd->function)];
    std::vector<ExprPtr> args(g.inputs.size());
    auto has_default = [&](std::size_t pos) {
        return pos < g.inputs.size() &&
               g.locals[static_cast<std::size_t>(g.inputs[pos])].default_value != nullptr;
    };
    for (std::size_t i = 0; i < f.inputs.size(); ++i) {
        const ExprPtr& a = i < e.args.size() ? e.args[i] : kZero;
        if (i < args.size()) args[i] = a;
        if (!a && !has_default(i))
            return fail(fmt::format("the call of `{}` leaves input `{}` to its default, which "
                                    "derivative `{}` does not declare",
                                    callee, f.locals[static_cast<std::size_t>(f.inputs[i])].name,
                                    g.name));
        std::int32_t pos = i < fd->derivative_input.size() ? fd->derivative_input[i] : -1;
        if (pos < 0) continue;
        if (static_cast<std::size_t>(pos) >= args.size())
            return fail(fmt::format("derivative `{}` of `{}` has too few inputs", g.name, callee));
        if (!a) {
            if (!has_default(static_cast<std::size_t>(pos)))
                return fail(fmt::format(
                    "the call of `{}` leaves input `{}` to its default, which derivative `{}` "
                    "does not declare",
                    callee, f.locals[static_cast<std::size_t>(f.inputs[i])].name, g.name));
            continue;
        }
        ExprPtr d = d_of(a);
        args[static_cast<std::size_t>(pos)] = d ? d : zero_like(a);
        if (!args[static_cast<std::size_t>(pos)]) return false;
    }
    used = fd;
    out = ex::call_user(fd->function, std::move(args), e.span);
    return true;
}

}  // namespace lbrm::symbolic::detail
