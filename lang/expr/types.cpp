// Typing of flat expressions (types.hpp): Modelica 3.6 sections 3.4-3.7 (operators and
// built-in functions), 10.3-10.6 (array functions, constructors, indexing, arithmetic) and 12.4
// (function calls). Each rule reports at the sub-expression that breaks it.
#include "lang/expr/types.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/builtins.hpp"
#include "lang/expr/print.hpp"

#include <fmt/format.h>

#include <unordered_map>

namespace lbrm::expr {

using flat::Builtin;
using flat::Expr;
using flat::ExprKind;
using flat::Op;
using syntax::Span;

ExprType ExprType::real(std::vector<std::int64_t> dims) {
    return {ScalarType::Real, -1, std::move(dims), false};
}
ExprType ExprType::integer(std::vector<std::int64_t> dims) {
    return {ScalarType::Integer, -1, std::move(dims), false};
}
ExprType ExprType::boolean(std::vector<std::int64_t> dims) {
    return {ScalarType::Boolean, -1, std::move(dims), false};
}
ExprType ExprType::string(std::vector<std::int64_t> dims) {
    return {ScalarType::String, -1, std::move(dims), false};
}
ExprType ExprType::enumeration(std::int32_t enum_type, std::vector<std::int64_t> dims) {
    return {ScalarType::Enumeration, enum_type, std::move(dims), false};
}
ExprType ExprType::none() { return {ScalarType::Real, -1, {}, true}; }

std::string to_string(const ExprType& t, const std::vector<flat::EnumType>* enums) {
    if (t.no_value) return "no value";
    std::string s;
    switch (t.scalar) {
    case ScalarType::Real: s = "Real"; break;
    case ScalarType::Integer: s = "Integer"; break;
    case ScalarType::Boolean: s = "Boolean"; break;
    case ScalarType::String: s = "String"; break;
    case ScalarType::Enumeration:
        if (enums && t.enum_type >= 0 && static_cast<std::size_t>(t.enum_type) < enums->size())
            s = (*enums)[static_cast<std::size_t>(t.enum_type)].name;
        else
            s = "enumeration";
        break;
    }
    if (!t.dims.empty()) {
        s += '[';
        for (std::size_t i = 0; i < t.dims.size(); ++i) {
            if (i) s += ", ";
            s += t.dims[i] < 0 ? std::string(":") : std::to_string(t.dims[i]);
        }
        s += ']';
    }
    return s;
}

ExprType type_of_value(const Value& v) {
    return {v.type, v.type == ScalarType::Enumeration ? v.enum_type : -1, v.dims, false};
}

namespace {

bool size_fits(std::int64_t a, std::int64_t b) { return a < 0 || b < 0 || a == b; }

bool dims_fit(const std::vector<std::int64_t>& a, const std::vector<std::int64_t>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!size_fits(a[i], b[i])) return false;
    return true;
}

std::vector<std::int64_t> merge_dims(const std::vector<std::int64_t>& a,
                                     const std::vector<std::int64_t>& b) {
    std::vector<std::int64_t> r = a;
    for (std::size_t i = 0; i < r.size() && i < b.size(); ++i)
        if (r[i] < 0) r[i] = b[i];
    return r;
}

bool same_element_type(const ExprType& a, const ExprType& b) {
    if (a.is_numeric() && b.is_numeric()) return true;
    if (a.scalar != b.scalar) return false;
    return a.scalar != ScalarType::Enumeration || a.enum_type < 0 || b.enum_type < 0 ||
           a.enum_type == b.enum_type;
}

ScalarType promote(const ExprType& a, const ExprType& b) {
    return (a.scalar == ScalarType::Real || b.scalar == ScalarType::Real) ? ScalarType::Real
                                                                          : a.scalar;
}

class Typer {
public:
    Typer(TypeContext& ctx, syntax::Diagnostics& diags) : ctx_(ctx), diags_(diags) {}

    std::optional<ExprType> type(const flat::ExprPtr& e, Span where) {
        if (!e) {
            diags_.error("S200", where, "missing expression");
            return std::nullopt;
        }
        return type(*e);
    }

    std::optional<ExprType> type(const Expr& e);
    std::optional<std::vector<ExprType>> outputs(const Expr& call);

private:
    std::string text(const ExprType& t) const { return to_string(t, &ctx_.enums()); }

    std::optional<ExprType> fail(const char* code, Span span, std::string message) {
        diags_.error(code, span, std::move(message));
        return std::nullopt;
    }

    /// The value of an Integer-valued size argument, -1 when unknown at compile time.
    std::int64_t size_value(const flat::ExprPtr& e) {
        if (!e) return -1;
        if (const Value* v = constant_value(*e))
            return v->is_scalar() && v->type == ScalarType::Integer ? v->ints[0] : -1;
        if (EvalContext* ev = ctx_.evaluator()) {
            auto v = try_evaluate(*e, *ev);
            if (v && v->is_scalar() && v->type == ScalarType::Integer) return v->ints[0];
        }
        return -1;
    }

    std::optional<ExprType> unary(const Expr& e);
    std::optional<ExprType> binary(const Expr& e);
    std::optional<ExprType> if_expr(const Expr& e);
    std::optional<ExprType> array(const Expr& e, const std::vector<flat::ExprPtr>& elems,
                                  std::size_t from);
    std::optional<ExprType> index(const Expr& e);
    std::optional<ExprType> range(const Expr& e);
    std::optional<ExprType> reduction(const Expr& e);
    std::optional<ExprType> builtin(const Expr& e);
    std::optional<ExprType> user_call(const Expr& e, std::vector<ExprType>* all_outputs);
    std::vector<std::int64_t> declared_dims(const flat::Function& fn, const flat::FunctionVar& d,
                                            const Expr& call,
                                            const std::vector<std::optional<ExprType>>& args);

    TypeContext& ctx_;
    syntax::Diagnostics& diags_;
    std::unordered_map<std::int32_t, ExprType> iterators_;
};

std::optional<ExprType> Typer::type(const Expr& e) {
    switch (e.kind) {
    case ExprKind::Constant:
        if (!e.value) return fail("S200", e.span, "constant without a value");
        return type_of_value(*e.value);
    case ExprKind::Var: return ctx_.variable(e.index);
    case ExprKind::Local: {
        auto t = ctx_.local(e.index);
        if (!t) return fail("S212", e.span, "function-local variable outside a function");
        return t;
    }
    case ExprKind::Iterator: {
        auto it = iterators_.find(e.index);
        if (it != iterators_.end()) return it->second;
        if (EvalContext* ev = ctx_.evaluator())
            if (auto v = ev->iterator(e.index)) return type_of_value(*v);
        return fail("S200", e.span, "iterator outside its reduction");
    }
    case ExprKind::Time: return ExprType::real();
    case ExprKind::Unary: return unary(e);
    case ExprKind::Binary: return binary(e);
    case ExprKind::If: return if_expr(e);
    case ExprKind::Call:
        if (e.builtin == Builtin::None) return user_call(e, nullptr);
        return builtin(e);
    case ExprKind::Array: return array(e, e.args, 0);
    case ExprKind::Index: return index(e);
    case ExprKind::Colon: return fail("S208", e.span, "`:` is only allowed as a subscript");
    case ExprKind::Range: return range(e);
    case ExprKind::Reduction: return reduction(e);
    case ExprKind::Tuple:
        return fail("S200", e.span, "an output list is only allowed as an equation's left side");
    }
    return std::nullopt;
}

std::optional<ExprType> Typer::unary(const Expr& e) {
    auto a = type(e.args.empty() ? nullptr : e.args[0], e.span);
    if (!a) return std::nullopt;
    if (e.op == Op::Not) {
        if (a->scalar != ScalarType::Boolean || a->no_value)
            return fail("S201", e.span,
                        fmt::format("`not` needs a Boolean operand, got `{}`", text(*a)));
        return a;
    }
    if (!a->is_numeric() || a->no_value)
        return fail("S201", e.span,
                    fmt::format("unary `-` needs a numeric operand, got `{}`", text(*a)));
    return a;
}

const char* verb(Op op) {
    switch (op) {
    case Op::Add:
    case Op::ElemAdd: return "add";
    case Op::Sub:
    case Op::ElemSub: return "subtract";
    case Op::Mul:
    case Op::ElemMul: return "multiply";
    case Op::Div:
    case Op::ElemDiv: return "divide";
    case Op::Pow:
    case Op::ElemPow: return "raise";
    case Op::And:
    case Op::Or: return "combine";
    default: return "compare";
    }
}

std::optional<ExprType> Typer::binary(const Expr& e) {
    if (e.args.size() != 2) return fail("S200", e.span, "malformed binary expression");
    auto a = type(e.args[0], e.span);
    if (!a) return std::nullopt;
    auto b = type(e.args[1], e.span);
    if (!b) return std::nullopt;
    Op op = e.op;
    auto mismatch = [&](const char* code) {
        return fail(
            code, e.span,
            fmt::format("type mismatch: cannot {} `{}` and `{}`", verb(op), text(*a), text(*b)));
    };
    if (a->no_value || b->no_value) return mismatch("S201");
    switch (op) {
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge:
    case Op::Eq:
    case Op::Ne:
        if (!a->is_scalar() || !b->is_scalar())
            return fail("S202", a->is_scalar() ? e.args[1]->span : e.args[0]->span,
                        fmt::format("relation `{}` needs scalar operands, got `{}`", op_text(op),
                                    text(a->is_scalar() ? *b : *a)));
        if (!same_element_type(*a, *b)) return mismatch("S201");
        return ExprType::boolean();
    case Op::And:
    case Op::Or:
        if (a->scalar != ScalarType::Boolean || b->scalar != ScalarType::Boolean)
            return fail("S201", e.span,
                        fmt::format("`{}` needs Boolean operands, got `{}` and `{}`", op_text(op),
                                    text(*a), text(*b)));
        if (!dims_fit(a->dims, b->dims)) return mismatch("S207");
        return ExprType::boolean(merge_dims(a->dims, b->dims));
    case Op::Add:
    case Op::Sub:
    case Op::ElemAdd:
    case Op::ElemSub: {
        bool strings = a->scalar == ScalarType::String && b->scalar == ScalarType::String &&
                       (op == Op::Add || op == Op::ElemAdd);
        if (!strings && (!a->is_numeric() || !b->is_numeric())) return mismatch("S201");
        ScalarType t = strings ? ScalarType::String : promote(*a, *b);
        bool elem = op == Op::ElemAdd || op == Op::ElemSub;
        if (elem && (a->is_scalar() || b->is_scalar()))
            return ExprType{t, -1, a->is_scalar() ? b->dims : a->dims, false};
        if (!dims_fit(a->dims, b->dims)) return mismatch("S207");
        return ExprType{t, -1, merge_dims(a->dims, b->dims), false};
    }
    case Op::ElemMul:
    case Op::ElemDiv:
    case Op::ElemPow: {
        if (!a->is_numeric() || !b->is_numeric()) return mismatch("S201");
        ScalarType t = op == Op::ElemMul ? promote(*a, *b) : ScalarType::Real;
        if (a->is_scalar() || b->is_scalar())
            return ExprType{t, -1, a->is_scalar() ? b->dims : a->dims, false};
        if (!dims_fit(a->dims, b->dims)) return mismatch("S207");
        return ExprType{t, -1, merge_dims(a->dims, b->dims), false};
    }
    case Op::Mul: {
        if (!a->is_numeric() || !b->is_numeric()) return mismatch("S201");
        ScalarType t = promote(*a, *b);
        if (a->is_scalar()) return ExprType{t, -1, b->dims, false};
        if (b->is_scalar()) return ExprType{t, -1, a->dims, false};
        if (a->ndims() > 2 || b->ndims() > 2) return mismatch("S207");
        if (!size_fits(a->dims.back(), b->dims[0])) return mismatch("S207");
        std::vector<std::int64_t> dims;
        if (a->ndims() == 2) dims.push_back(a->dims[0]);
        if (b->ndims() == 2) dims.push_back(b->dims[1]);
        return ExprType{t, -1, dims, false};
    }
    case Op::Div:
        if (!a->is_numeric() || !b->is_numeric()) return mismatch("S201");
        if (!b->is_scalar()) return mismatch("S207");
        return ExprType::real(a->dims);
    case Op::Pow:
        if (!a->is_numeric() || !b->is_numeric()) return mismatch("S201");
        if (a->is_scalar() && b->is_scalar()) return ExprType::real();
        if (a->ndims() == 2 && size_fits(a->dims[0], a->dims[1]) && b->is_scalar() &&
            b->scalar == ScalarType::Integer)
            return ExprType{a->scalar, -1, merge_dims(a->dims, {a->dims[1], a->dims[0]}), false};
        return mismatch("S207");
    default: break;
    }
    return mismatch("S201");
}

std::optional<ExprType> Typer::if_expr(const Expr& e) {
    std::size_t n = e.args.size();
    if (n % 2 != 1) return fail("S200", e.span, "malformed if-expression");
    std::optional<ExprType> result;
    bool sizes_differ = false;
    for (std::size_t i = 0; i < n; ++i) {
        bool is_cond = i + 1 < n && i % 2 == 0;
        auto t = type(e.args[i], e.span);
        if (!t) return std::nullopt;
        if (is_cond) {
            if (t->scalar != ScalarType::Boolean || !t->is_scalar())
                return fail("S206", e.args[i]->span,
                            fmt::format("if-expression condition must be a Boolean scalar, got "
                                        "`{}`",
                                        text(*t)));
            continue;
        }
        if (!result) {
            result = t;
            continue;
        }
        if (!same_element_type(*result, *t) || !dims_fit(result->dims, t->dims))
            return fail("S205", e.args[i]->span,
                        fmt::format("if-expression branches have different types: `{}` and `{}`",
                                    text(*result), text(*t)));
        result->scalar = promote(*result, *t);
        if (result->dims != t->dims) sizes_differ = true;
        result->dims = merge_dims(result->dims, t->dims);
    }
    if (sizes_differ) {
        // branches of different (or unknown) sizes: the size is the chosen branch's, when the
        // conditions can be evaluated now (the scalarizer then expands only that branch)
        EvalContext* ev = ctx_.evaluator();
        std::size_t chosen = n - 1;
        for (std::size_t i = 0; i + 1 < n; i += 2) {
            std::optional<Value> v = ev ? try_evaluate(*e.args[i], *ev) : std::nullopt;
            if (!v || v->type != ScalarType::Boolean || !v->is_scalar()) {
                // which branch is not known yet: neither is the size where the branches differ
                // (a caller that needs it evaluates the whole expression)
                for (std::size_t b = 1; b <= n; b += 2) {
                    auto t = type(e.args[std::min(b, n - 1)], e.span);
                    for (std::size_t d = 0; t && d < t->dims.size() && d < result->dims.size(); ++d)
                        if (t->dims[d] != result->dims[d]) result->dims[d] = -1;
                }
                return result;
            }
            if (v->as_bool()) {
                chosen = i + 1;
                break;
            }
        }
        return type(e.args[chosen], e.span);
    }
    return result;
}

std::optional<ExprType> Typer::array(const Expr& e, const std::vector<flat::ExprPtr>& elems,
                                     std::size_t from) {
    std::optional<ExprType> elem;
    for (std::size_t i = from; i < elems.size(); ++i) {
        auto t = type(elems[i], e.span);
        if (!t) return std::nullopt;
        if (t->no_value) return fail("S209", elems[i]->span, "array element has no value");
        if (!elem) {
            elem = t;
            continue;
        }
        if (!same_element_type(*elem, *t))
            return fail("S209", elems[i]->span,
                        fmt::format("array elements of different types: `{}` and `{}`", text(*elem),
                                    text(*t)));
        if (!dims_fit(elem->dims, t->dims))
            return fail("S209", elems[i]->span,
                        fmt::format("array elements of different sizes: `{}` and `{}`", text(*elem),
                                    text(*t)));
        elem->scalar = promote(*elem, *t);
        elem->dims = merge_dims(elem->dims, t->dims);
    }
    ExprType r = elem ? *elem : ExprType::real();
    r.dims.insert(r.dims.begin(), static_cast<std::int64_t>(elems.size() - from));
    return r;
}

std::optional<ExprType> Typer::index(const Expr& e) {
    if (e.args.empty()) return fail("S200", e.span, "malformed subscript expression");
    auto base = type(e.args[0], e.span);
    if (!base) return std::nullopt;
    std::size_t nsubs = e.args.size() - 1;
    if (nsubs > base->ndims())
        return fail("S208", e.span,
                    fmt::format("too many subscripts: {} for `{}`", nsubs, text(*base)));
    ExprType r = *base;
    r.dims.clear();
    for (std::size_t k = 0; k < base->ndims(); ++k) {
        std::int64_t size = base->dims[k];
        const flat::ExprPtr sub = k < nsubs ? e.args[k + 1] : nullptr;
        if (!sub || sub->kind == ExprKind::Colon) {
            r.dims.push_back(size);
            continue;
        }
        auto t = type(*sub);
        if (!t) return std::nullopt;
        if (t->scalar == ScalarType::Real || t->scalar == ScalarType::String || t->ndims() > 1 ||
            t->no_value)
            return fail("S208", sub->span,
                        fmt::format("subscript must be an Integer, Boolean or enumeration scalar "
                                    "or vector, got `{}`",
                                    text(*t)));
        if (!t->is_scalar()) {
            r.dims.push_back(t->dims[0]);
            continue;
        }
        if (const Value* v = constant_value(*sub)) {
            std::int64_t x = v->type == ScalarType::Boolean ? v->ints[0] + 1 : v->ints[0];
            if (size >= 0 && (x < 1 || x > size))
                return fail("S223", sub->span,
                            fmt::format("index {} is out of bounds for size {}", x, size));
        }
    }
    return r;
}

std::optional<ExprType> Typer::range(const Expr& e) {
    if (e.args.size() != 3) return fail("S200", e.span, "malformed range");
    std::vector<ExprType> parts;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!e.args[i]) continue;
        auto t = type(*e.args[i]);
        if (!t) return std::nullopt;
        if (!t->is_scalar())
            return fail("S214", e.args[i]->span,
                        fmt::format("range bounds must be scalars, got `{}`", text(*t)));
        parts.push_back(*t);
    }
    const ExprType& a = parts.front();
    if (a.scalar == ScalarType::Enumeration || a.scalar == ScalarType::Boolean) {
        if (parts.size() != 2 || !same_element_type(a, parts[1]))
            return fail("S214", e.span, "range bounds of different types");
        std::int64_t n = -1;
        const Value* lo = e.args[0] ? constant_value(*e.args[0]) : nullptr;
        const Value* hi = e.args[2] ? constant_value(*e.args[2]) : nullptr;
        if (lo && hi) n = std::max<std::int64_t>(0, hi->ints[0] - lo->ints[0] + 1);
        ExprType r = a;
        r.dims = {n};
        return r;
    }
    for (const ExprType& p : parts)
        if (!p.is_numeric())
            return fail("S214", e.span,
                        fmt::format("range bounds must be numeric, got `{}`", text(p)));
    bool ints = true;
    for (const ExprType& p : parts) ints &= p.scalar == ScalarType::Integer;
    std::int64_t n = -1;
    if (EvalContext* ev = ctx_.evaluator()) {
        if (auto v = try_evaluate(e, *ev)) n = v->dims.at(0);
    } else {
        bool all_const = true;
        for (const auto& a2 : e.args) all_const &= !a2 || constant_value(*a2);
        if (all_const && ints) {
            std::int64_t lo = constant_value(*e.args[0])->ints[0];
            std::int64_t st = e.args[1] ? constant_value(*e.args[1])->ints[0] : 1;
            std::int64_t hi = constant_value(*e.args[2])->ints[0];
            if (st != 0) n = std::max<std::int64_t>(0, (hi - lo) / st + 1);
            if (st != 0 && (hi - lo) != 0 && ((hi - lo) > 0) != (st > 0)) n = 0;
        }
    }
    return ints ? ExprType::integer({n}) : ExprType::real({n});
}

std::optional<ExprType> Typer::reduction(const Expr& e) {
    if (e.args.size() < 2) return fail("S200", e.span, "malformed reduction");
    std::size_t niter = e.args.size() - 1;
    std::vector<std::int64_t> outer;
    std::vector<std::pair<std::int32_t, std::optional<ExprType>>> saved;
    for (std::size_t k = 0; k < niter; ++k) {
        auto r = type(e.args[k + 1], e.span);
        if (!r) return std::nullopt;
        if (r->is_scalar() || r->no_value)
            return fail("S214", e.args[k + 1]->span,
                        fmt::format("iterator range must be an array, got `{}`", text(*r)));
        outer.insert(outer.begin(), r->dims[0]);
        ExprType elem = *r;
        elem.dims.erase(elem.dims.begin());
        auto slot = e.index + static_cast<std::int32_t>(k);
        auto it = iterators_.find(slot);
        saved.emplace_back(slot, it == iterators_.end() ? std::nullopt
                                                        : std::optional<ExprType>(it->second));
        iterators_[slot] = elem;
    }
    auto body = type(e.args[0], e.span);
    for (auto& [slot, old] : saved) {
        if (old)
            iterators_[slot] = *old;
        else
            iterators_.erase(slot);
    }
    if (!body) return std::nullopt;
    switch (e.builtin) {
    case Builtin::ArrayCtor: {
        ExprType r = *body;
        outer.insert(outer.end(), body->dims.begin(), body->dims.end());
        r.dims = outer;
        return r;
    }
    case Builtin::Sum:
    case Builtin::Product:
        if (!body->is_numeric() || body->no_value)
            return fail("S203", e.args[0]->span,
                        fmt::format("`{}` needs a numeric expression, got `{}`",
                                    builtin_name(e.builtin), text(*body)));
        return body;
    case Builtin::Min:
    case Builtin::Max:
        if (!body->is_scalar() || body->scalar == ScalarType::String)
            return fail("S203", e.args[0]->span,
                        fmt::format("`{}` needs a scalar expression, got `{}`",
                                    builtin_name(e.builtin), text(*body)));
        return body;
    default: return fail("S200", e.span, "unknown reduction");
    }
}

std::vector<std::int64_t> Typer::declared_dims(const flat::Function& fn, const flat::FunctionVar& d,
                                               const Expr& call,
                                               const std::vector<std::optional<ExprType>>& args) {
    // A declared size may use the inputs (`output Real y[size(x, 1)]`, `input Integer n;
    // output Real z[n]`): replace `size(input, k)` by the argument's known size and an input by
    // its argument, then fold.
    std::unordered_map<std::int32_t, std::size_t> slot_to_input;
    for (std::size_t k = 0; k < fn.inputs.size(); ++k) slot_to_input[fn.inputs[k]] = k;
    std::function<flat::ExprPtr(const flat::ExprPtr&)> subst =
        [&](const flat::ExprPtr& x) -> flat::ExprPtr {
        if (!x) return x;
        if (x->kind == ExprKind::Call && x->builtin == Builtin::Size && x->args.size() == 2 &&
            x->args[0] && x->args[0]->kind == ExprKind::Local) {
            auto it = slot_to_input.find(x->args[0]->index);
            std::int64_t k = size_value(subst(x->args[1]));
            if (it != slot_to_input.end() && it->second < args.size() && args[it->second] &&
                k >= 1 && static_cast<std::size_t>(k) <= args[it->second]->ndims()) {
                std::int64_t n = args[it->second]->dims[static_cast<std::size_t>(k - 1)];
                return n >= 0 ? integer(n) : x;
            }
            return x;
        }
        if (x->kind == ExprKind::Local) {
            auto it = slot_to_input.find(x->index);
            if (it != slot_to_input.end()) {
                if (it->second < call.args.size() && call.args[it->second])
                    return call.args[it->second];
                const auto& def = fn.locals[static_cast<std::size_t>(x->index)].default_value;
                if (def) return subst(def);
            }
            return x;
        }
        std::vector<flat::ExprPtr> a;
        bool changed = false;
        for (const auto& y : x->args) {
            a.push_back(subst(y));
            changed |= a.back() != y;
        }
        return changed ? with_args(*x, std::move(a)) : x;
    };
    std::vector<std::int64_t> dims;
    for (const flat::ExprPtr& de : d.dims) {
        if (!de) {
            dims.push_back(-1);
            continue;
        }
        flat::ExprPtr folded = subst(de);
        std::int64_t n = size_value(folded);
        if (n < 0 && folded) {
            // literal-only arithmetic like `2 * 3` without an evaluator
            struct NoVars : EvalContext {
                const std::vector<flat::Function>& fns;
                const std::vector<flat::EnumType>& ens;
                NoVars(const std::vector<flat::Function>& f, const std::vector<flat::EnumType>& en)
                    : fns(f), ens(en) {}
                std::optional<Value> variable(std::int32_t, Span) override { return std::nullopt; }
                const std::vector<flat::Function>& functions() const override { return fns; }
                const std::vector<flat::EnumType>& enums() const override { return ens; }
            } none(ctx_.functions(), ctx_.enums());
            auto v = try_evaluate(*folded, none);
            if (v && v->is_scalar() && v->type == ScalarType::Integer) n = v->ints[0];
        }
        dims.push_back(n);
    }
    return dims;
}

ExprType var_type(const flat::FunctionVar& d, std::vector<std::int64_t> dims) {
    return {d.type, d.type == ScalarType::Enumeration ? d.enum_type : -1, std::move(dims), false};
}

std::optional<ExprType> Typer::user_call(const Expr& e, std::vector<ExprType>* all_outputs) {
    const auto& fns = ctx_.functions();
    if (e.index < 0 || static_cast<std::size_t>(e.index) >= fns.size())
        return fail("S210", e.span, "call of an unknown function");
    const flat::Function& fn = fns[static_cast<std::size_t>(e.index)];
    if (e.args.size() > fn.inputs.size())
        return fail("S204", e.span,
                    fmt::format("`{}` takes {} argument{}, got {}", fn.name, fn.inputs.size(),
                                fn.inputs.size() == 1 ? "" : "s", e.args.size()));
    std::vector<std::optional<ExprType>> args(fn.inputs.size());
    for (std::size_t k = 0; k < fn.inputs.size(); ++k) {
        const auto& d = fn.locals.at(static_cast<std::size_t>(fn.inputs[k]));
        if (k < e.args.size() && e.args[k]) {
            auto t = type(*e.args[k]);
            if (!t) return std::nullopt;
            args[k] = t;
        } else if (!d.default_value) {
            return fail("S211", e.span,
                        fmt::format("missing argument `{}` of `{}`, which has no default", d.name,
                                    fn.name));
        }
    }
    for (std::size_t k = 0; k < fn.inputs.size(); ++k) {
        if (!args[k]) continue;
        const auto& d = fn.locals.at(static_cast<std::size_t>(fn.inputs[k]));
        ExprType want = var_type(d, declared_dims(fn, d, e, args));
        if (!assignable(*args[k], want))
            return fail("S210", e.args[k]->span,
                        fmt::format("argument `{}` of `{}` must be `{}`, got `{}`", d.name, fn.name,
                                    text(want), text(*args[k])));
    }
    if (fn.outputs.empty()) {
        if (all_outputs) all_outputs->clear();
        return ExprType::none();
    }
    std::vector<ExprType> outs;
    for (std::int32_t slot : fn.outputs) {
        const auto& d = fn.locals.at(static_cast<std::size_t>(slot));
        outs.push_back(var_type(d, declared_dims(fn, d, e, args)));
    }
    if (all_outputs) *all_outputs = outs;
    return outs[0];
}

std::optional<std::vector<ExprType>> Typer::outputs(const Expr& call) {
    if (call.kind != ExprKind::Call || call.builtin != Builtin::None) {
        auto t = type(call);
        if (!t) return std::nullopt;
        return std::vector<ExprType>{*t};
    }
    std::vector<ExprType> outs;
    if (!user_call(call, &outs)) return std::nullopt;
    return outs;
}

std::optional<ExprType> Typer::builtin(const Expr& e) {
    Builtin b = e.builtin;
    std::string name(builtin_name(b));
    const auto& args = e.args;
    std::size_t given = args.size();
    while (given > 0 && !args[given - 1]) --given;
    auto count = [&](std::size_t lo, std::size_t hi) -> bool {
        if (given >= lo && given <= hi) return true;
        if (lo == hi)
            fail("S204", e.span,
                 fmt::format("`{}` takes {} argument{}, got {}", name, lo, lo == 1 ? "" : "s",
                             given));
        else
            fail("S204", e.span,
                 fmt::format("`{}` takes {} to {} arguments, got {}", name, lo, hi, given));
        return false;
    };
    std::vector<std::optional<ExprType>> t(args.size());
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (!args[i]) continue;
        t[i] = type(*args[i]);
        if (!t[i]) return std::nullopt;
        if (t[i]->no_value)
            return fail("S203", args[i]->span, fmt::format("argument of `{}` has no value", name));
    }
    auto need = [&](std::size_t i, const std::string& what) {
        return fail("S203", args[i]->span,
                    fmt::format("`{}` needs {}, got `{}`", name, what, text(*t[i])));
    };
    auto numeric = [&](std::size_t i) { return t[i] && t[i]->is_numeric(); };
    auto numeric_scalar = [&](std::size_t i) { return numeric(i) && t[i]->is_scalar(); };
    auto int_scalar = [&](std::size_t i) {
        return t[i] && t[i]->scalar == ScalarType::Integer && t[i]->is_scalar();
    };

    switch (b) {
    case Builtin::Der:
        if (!count(1, 1)) return std::nullopt;
        if (t[0]->scalar != ScalarType::Real) return need(0, "a Real argument");
        return t[0];
    case Builtin::Pre:
        if (!count(1, 1)) return std::nullopt;
        return t[0];
    case Builtin::Edge:
        if (!count(1, 1)) return std::nullopt;
        if (t[0]->scalar != ScalarType::Boolean) return need(0, "a Boolean argument");
        return t[0];
    case Builtin::Change:
        if (!count(1, 1)) return std::nullopt;
        return ExprType::boolean(t[0]->dims);
    case Builtin::Initial:
    case Builtin::Terminal:
        if (!count(0, 0)) return std::nullopt;
        return ExprType::boolean();
    case Builtin::Sample:
        if (!count(2, 2)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a numeric scalar `start`");
        if (!numeric_scalar(1)) return need(1, "a numeric scalar `interval`");
        return ExprType::boolean();
    case Builtin::NoEvent:
        if (!count(1, 1)) return std::nullopt;
        return t[0];
    case Builtin::Smooth:
        if (!count(2, 2)) return std::nullopt;
        if (!int_scalar(0)) return need(0, "an Integer order");
        return t[1];
    case Builtin::Reinit:
        if (!count(2, 2)) return std::nullopt;
        if (t[0]->scalar != ScalarType::Real) return need(0, "a Real variable");
        if (!numeric(1) || !dims_fit(t[0]->dims, t[1]->dims))
            return need(1, fmt::format("a value of type `{}`", text(*t[0])));
        return ExprType::none();
    case Builtin::Homotopy:
        if (!count(2, 2)) return std::nullopt;
        if (!same_element_type(*t[0], *t[1]) || !dims_fit(t[0]->dims, t[1]->dims))
            return need(1, fmt::format("`simplified` of the type of `actual` (`{}`)", text(*t[0])));
        return t[0];
    case Builtin::Delay:
        if (!count(2, 3)) return std::nullopt;
        if (!numeric(0)) return need(0, "a numeric expression");
        if (!numeric_scalar(1)) return need(1, "a numeric scalar `delayTime`");
        if (given == 3 && !numeric_scalar(2)) return need(2, "a numeric scalar `delayMax`");
        return ExprType::real(t[0]->dims);
    case Builtin::Cardinality:
        if (!count(1, 1)) return std::nullopt;
        return ExprType::integer();
    case Builtin::Gradient:  // the shape of x: one partial derivative per element
        if (!count(2, 2)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a scalar expression `f`");
        if (t[1]->scalar != ScalarType::Real) return need(1, "a Real variable or array of variables `x`");
        return ExprType::real(t[1]->dims);
    case Builtin::Jacobian: {  // h's shape, then x's: d h[i] / d x[j]
        if (!count(2, 2)) return std::nullopt;
        if (!numeric(0)) return need(0, "a numeric expression `h`");
        if (t[1]->scalar != ScalarType::Real) return need(1, "a Real variable or array of variables `x`");
        std::vector<std::int64_t> dims = t[0]->dims;
        dims.insert(dims.end(), t[1]->dims.begin(), t[1]->dims.end());
        return ExprType::real(dims);
    }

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
    case Builtin::Ceil:
    case Builtin::Floor:
    case Builtin::RealOf:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0)) return need(0, "a numeric argument");
        return ExprType::real(t[0]->dims);
    case Builtin::Atan2:
        if (!count(2, 2)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a numeric scalar");
        if (!numeric_scalar(1)) return need(1, "a numeric scalar");
        return ExprType::real();
    case Builtin::Abs:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0)) return need(0, "a numeric argument");
        return t[0];
    case Builtin::Sign:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0)) return need(0, "a numeric argument");
        return ExprType::integer(t[0]->dims);
    case Builtin::Min:
    case Builtin::Max:
        if (!count(1, 2)) return std::nullopt;
        if (given == 1) {
            if (t[0]->is_scalar() || t[0]->scalar == ScalarType::String)
                return need(0, "an array argument (or two scalars)");
            ExprType r = *t[0];
            r.dims.clear();
            return r;
        }
        if (!t[0]->is_scalar() || t[0]->scalar == ScalarType::String) return need(0, "a scalar");
        if (!t[1]->is_scalar() || !same_element_type(*t[0], *t[1]))
            return need(1, fmt::format("a scalar like `{}`", text(*t[0])));
        return ExprType{promote(*t[0], *t[1]), t[0]->enum_type, {}, false};
    case Builtin::Mod:
    case Builtin::Rem:
    case Builtin::Div:
        if (!count(2, 2)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a numeric scalar");
        if (!numeric_scalar(1)) return need(1, "a numeric scalar");
        return ExprType{promote(*t[0], *t[1]), -1, {}, false};
    case Builtin::Integer:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a numeric scalar");
        return ExprType::integer();
    case Builtin::IntegerOfEnum:
        if (!count(1, 1)) return std::nullopt;
        if (!t[0]->is_scalar() ||
            (t[0]->scalar != ScalarType::Enumeration && t[0]->scalar != ScalarType::Boolean))
            return need(0, "an enumeration value");
        return ExprType::integer();
    case Builtin::StringOf:
        if (!count(1, 5)) return std::nullopt;
        if (!t[0]->is_scalar()) return need(0, "a scalar");
        if (args.size() > 1 && t[1] && !int_scalar(1)) return need(1, "an Integer `minimumLength`");
        if (args.size() > 2 && t[2] && (t[2]->scalar != ScalarType::Boolean || !t[2]->is_scalar()))
            return need(2, "a Boolean `leftJustified`");
        if (args.size() > 3 && t[3] && !int_scalar(3))
            return need(3, "an Integer `significantDigits`");
        if (args.size() > 4 && t[4] && (t[4]->scalar != ScalarType::String || !t[4]->is_scalar()))
            return need(4, "a String `format`");
        if (args.size() > 3 && t[3] && t[0]->scalar != ScalarType::Real)
            return need(0, "a Real value with `significantDigits`");
        return ExprType::string();
    case Builtin::Size:
        if (!count(1, 2)) return std::nullopt;
        if (given == 1) return ExprType::integer({static_cast<std::int64_t>(t[0]->ndims())});
        if (!int_scalar(1)) return need(1, "an Integer dimension");
        {
            std::int64_t k = size_value(args[1]);
            if (k >= 0 && (k < 1 || k > static_cast<std::int64_t>(t[0]->ndims())))
                return fail("S223", args[1]->span,
                            fmt::format("dimension {} is out of bounds for `{}`", k, text(*t[0])));
        }
        return ExprType::integer();
    case Builtin::Ndims:
        if (!count(1, 1)) return std::nullopt;
        return ExprType::integer();
    case Builtin::Sum:
    case Builtin::Product:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0) || t[0]->is_scalar()) return need(0, "a numeric array");
        return ExprType{t[0]->scalar, -1, {}, false};
    case Builtin::Transpose: {
        if (!count(1, 1)) return std::nullopt;
        if (t[0]->ndims() < 2) return need(0, "an array of at least 2 dimensions");
        ExprType r = *t[0];
        std::swap(r.dims[0], r.dims[1]);
        return r;
    }
    case Builtin::Cross:
        if (!count(2, 2)) return std::nullopt;
        for (std::size_t i = 0; i < 2; ++i)
            if (!numeric(i) || !dims_fit(t[i]->dims, {3})) return need(i, "a numeric 3-vector");
        return ExprType{promote(*t[0], *t[1]), -1, {3}, false};
    case Builtin::Skew:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0) || !dims_fit(t[0]->dims, {3})) return need(0, "a numeric 3-vector");
        return ExprType{t[0]->scalar, -1, {3, 3}, false};
    case Builtin::Identity: {
        if (!count(1, 1)) return std::nullopt;
        if (!int_scalar(0)) return need(0, "an Integer size");
        std::int64_t n = size_value(args[0]);
        return ExprType::integer({n, n});
    }
    case Builtin::Diagonal:
        if (!count(1, 1)) return std::nullopt;
        if (!numeric(0) || t[0]->ndims() != 1) return need(0, "a numeric vector");
        return ExprType{t[0]->scalar, -1, {t[0]->dims[0], t[0]->dims[0]}, false};
    case Builtin::Zeros:
    case Builtin::Ones:
    case Builtin::Fill: {
        std::size_t first = b == Builtin::Fill ? 1 : 0;
        if (args.size() < first + 1)
            return fail("S204", e.span,
                        fmt::format("`{}` needs at least {} argument{}", name, first + 1,
                                    first ? "s" : ""));
        std::vector<std::int64_t> dims;
        for (std::size_t i = first; i < args.size(); ++i) {
            if (!int_scalar(i)) return need(i, "Integer sizes");
            dims.push_back(size_value(args[i]));
        }
        if (b != Builtin::Fill) return ExprType::integer(dims);
        ExprType r = *t[0];
        dims.insert(dims.end(), r.dims.begin(), r.dims.end());
        r.dims = dims;
        return r;
    }
    case Builtin::Linspace:
        if (!count(3, 3)) return std::nullopt;
        if (!numeric_scalar(0)) return need(0, "a numeric scalar");
        if (!numeric_scalar(1)) return need(1, "a numeric scalar");
        if (!int_scalar(2)) return need(2, "an Integer `n`");
        return ExprType::real({size_value(args[2])});
    case Builtin::Cat: {
        if (args.size() < 2)
            return fail("S204", e.span, "`cat` needs a dimension and at least one array");
        if (!int_scalar(0)) return need(0, "an Integer dimension");
        std::int64_t k = size_value(args[0]);
        const ExprType& first = *t[1];
        if (k >= 0 && (k < 1 || k > static_cast<std::int64_t>(first.ndims())))
            return fail("S203", args[0]->span,
                        fmt::format("`cat` dimension {} is out of range for `{}`", k, text(first)));
        ExprType r = first;
        for (std::size_t i = 2; i < args.size(); ++i) {
            const ExprType& p = *t[i];
            if (!same_element_type(r, p))
                return fail("S209", args[i]->span, "`cat` of arrays of different types");
            bool fits = p.ndims() == r.ndims();
            for (std::size_t d = 0; fits && d < p.ndims(); ++d)
                if (k < 0 || static_cast<std::int64_t>(d) != k - 1)
                    fits = size_fits(p.dims[d], r.dims[d]);
            if (!fits)
                return fail("S207", args[i]->span,
                            fmt::format("`cat` along dimension {}: `{}` does not fit `{}`", k,
                                        text(p), text(first)));
            r.scalar = promote(r, p);
            if (k >= 1) {
                auto kd = static_cast<std::size_t>(k - 1);
                r.dims[kd] = r.dims[kd] < 0 || p.dims[kd] < 0 ? -1 : r.dims[kd] + p.dims[kd];
            }
        }
        if (k < 0)
            for (auto& d : r.dims) d = -1;
        return r;
    }
    case Builtin::Vector: {
        if (!count(1, 1)) return std::nullopt;
        std::int64_t n = 1;
        int big = 0;
        for (auto d : t[0]->dims) {
            if (d != 1) ++big;
            n = (n < 0 || d < 0) ? -1 : n * d;
        }
        bool unknown = false;
        for (auto d : t[0]->dims) unknown |= d < 0;
        if (big > 1 && !unknown) return need(0, "an array with at most one size different from 1");
        ExprType r = *t[0];
        r.dims = {n};
        return r;
    }
    case Builtin::Matrix: {
        if (!count(1, 1)) return std::nullopt;
        ExprType r = *t[0];
        for (std::size_t d = 2; d < r.ndims(); ++d)
            if (r.dims[d] > 1) return need(0, "an array with sizes 1 beyond the second");
        if (r.dims.empty())
            r.dims = {1, 1};
        else if (r.dims.size() == 1)
            r.dims = {r.dims[0], 1};
        else
            r.dims.resize(2);
        return r;
    }
    case Builtin::Scalar: {
        if (!count(1, 1)) return std::nullopt;
        for (auto d : t[0]->dims)
            if (d > 1 || d == 0) return need(0, "an array with all sizes 1");
        ExprType r = *t[0];
        r.dims.clear();
        return r;
    }
    case Builtin::OuterProduct:
        if (!count(2, 2)) return std::nullopt;
        if (!numeric(0) || t[0]->ndims() != 1) return need(0, "a numeric vector");
        if (!numeric(1) || t[1]->ndims() != 1) return need(1, "a numeric vector");
        return ExprType{promote(*t[0], *t[1]), -1, {t[0]->dims[0], t[1]->dims[0]}, false};
    case Builtin::Symmetric:
        if (!count(1, 1)) return std::nullopt;
        if (t[0]->ndims() != 2 || !size_fits(t[0]->dims[0], t[0]->dims[1]))
            return need(0, "a square matrix");
        return t[0];
    case Builtin::ArrayCtor: return array(e, args, 0);
    case Builtin::Assert:
        if (!count(2, 3)) return std::nullopt;
        if (t[0]->scalar != ScalarType::Boolean || !t[0]->is_scalar())
            return need(0, "a Boolean condition");
        if (t[1]->scalar != ScalarType::String || !t[1]->is_scalar())
            return need(1, "a String message");
        if (given == 3 && t[2]->scalar != ScalarType::Enumeration)
            return need(2, "an `AssertionLevel`");
        return ExprType::none();
    case Builtin::Terminate:
        if (!count(1, 1)) return std::nullopt;
        if (t[0]->scalar != ScalarType::String || !t[0]->is_scalar())
            return need(0, "a String message");
        return ExprType::none();
    case Builtin::None: break;
    }
    return fail("S200", e.span, "unknown built-in function");
}

}  // namespace

bool assignable(const ExprType& from, const ExprType& to) {
    if (from.no_value || to.no_value) return false;
    bool type_ok = from.scalar == to.scalar ||
                   (from.scalar == ScalarType::Integer && to.scalar == ScalarType::Real);
    if (!type_ok) return false;
    if (to.scalar == ScalarType::Enumeration && from.enum_type >= 0 && to.enum_type >= 0 &&
        from.enum_type != to.enum_type)
        return false;
    return dims_fit(from.dims, to.dims);
}

FunctionTypeContext::FunctionTypeContext(TypeContext& outer, const flat::Function& fn)
    : outer_(outer) {
    for (const flat::FunctionVar& d : fn.locals) {
        std::vector<std::int64_t> dims;
        for (const flat::ExprPtr& de : d.dims) {
            std::int64_t n = -1;
            if (de) {
                if (const Value* v = constant_value(*de)) {
                    if (v->is_scalar() && v->type == ScalarType::Integer) n = v->ints[0];
                } else if (EvalContext* ev = outer_.evaluator()) {
                    auto val = try_evaluate(*de, *ev);
                    if (val && val->is_scalar() && val->type == ScalarType::Integer)
                        n = val->ints[0];
                }
            }
            dims.push_back(n);
        }
        locals_.push_back(var_type(d, std::move(dims)));
    }
}

std::optional<ExprType> FunctionTypeContext::local(std::int32_t slot) {
    if (slot < 0 || static_cast<std::size_t>(slot) >= locals_.size()) return std::nullopt;
    return locals_[static_cast<std::size_t>(slot)];
}

std::optional<ExprType> type_of(const flat::Expr& e, TypeContext& ctx, syntax::Diagnostics& diags) {
    return Typer(ctx, diags).type(e);
}

std::optional<std::vector<ExprType>> call_output_types(const flat::Expr& call, TypeContext& ctx,
                                                       syntax::Diagnostics& diags) {
    return Typer(ctx, diags).outputs(call);
}

namespace {

bool check_statements(const std::vector<flat::Statement>& body, TypeContext& ctx,
                      syntax::Diagnostics& diags) {
    bool ok = true;
    auto text = [&](const ExprType& t) { return to_string(t, &ctx.enums()); };
    auto condition = [&](const flat::ExprPtr& c, const char* what) {
        if (!c) return;
        auto t = type_of(*c, ctx, diags);
        if (!t) {
            ok = false;
        } else if (t->scalar != ScalarType::Boolean || !t->is_scalar()) {
            diags.error(
                "S206", c->span,
                fmt::format("{} condition must be a Boolean scalar, got `{}`", what, text(*t)));
            ok = false;
        }
    };
    for (const flat::Statement& s : body) {
        switch (s.kind) {
        case flat::StatementKind::Assign: {
            if (!s.lhs || !s.rhs) break;
            if (s.lhs->kind == ExprKind::Tuple) {
                auto outs = call_output_types(*s.rhs, ctx, diags);
                if (!outs) {
                    ok = false;
                    break;
                }
                if (s.lhs->args.size() > outs->size()) {
                    diags.error("S213", s.span,
                                fmt::format("{} targets for a function with {} outputs",
                                            s.lhs->args.size(), outs->size()));
                    ok = false;
                    break;
                }
                for (std::size_t k = 0; k < s.lhs->args.size(); ++k) {
                    if (!s.lhs->args[k]) continue;
                    auto lt = type_of(*s.lhs->args[k], ctx, diags);
                    if (!lt) {
                        ok = false;
                    } else if (!assignable((*outs)[k], *lt)) {
                        diags.error(
                            "S213", s.lhs->args[k]->span,
                            fmt::format("cannot assign `{}` to `{}`", text((*outs)[k]), text(*lt)));
                        ok = false;
                    }
                }
                break;
            }
            auto lt = type_of(*s.lhs, ctx, diags);
            auto rt = type_of(*s.rhs, ctx, diags);
            if (!lt || !rt) {
                ok = false;
            } else if (!assignable(*rt, *lt)) {
                diags.error("S213", s.rhs->span,
                            fmt::format("cannot assign `{}` to `{}`", text(*rt), text(*lt)));
                ok = false;
            }
            break;
        }
        case flat::StatementKind::Call:
            if (s.rhs && !type_of(*s.rhs, ctx, diags)) ok = false;
            break;
        case flat::StatementKind::If:
            for (const auto& b : s.branches) {
                condition(b.condition, "if");
                ok &= check_statements(b.body, ctx, diags);
            }
            break;
        case flat::StatementKind::For:
            if (s.rhs) {
                auto t = type_of(*s.rhs, ctx, diags);
                if (!t) {
                    ok = false;
                } else if (t->is_scalar()) {
                    diags.error("S214", s.rhs->span,
                                fmt::format("for range must be an array, got `{}`", text(*t)));
                    ok = false;
                }
            }
            ok &= check_statements(s.body, ctx, diags);
            break;
        case flat::StatementKind::While:
            condition(s.rhs, "while");
            ok &= check_statements(s.body, ctx, diags);
            break;
        case flat::StatementKind::Assert: condition(s.rhs, "assert"); break;
        case flat::StatementKind::When:
            for (const auto& b : s.branches) {
                if (b.condition && !type_of(*b.condition, ctx, diags)) ok = false;
                ok &= check_statements(b.body, ctx, diags);
            }
            break;
        default: break;
        }
    }
    return ok;
}

}  // namespace

bool check_function(const flat::Function& fn, TypeContext& ctx, syntax::Diagnostics& diags) {
    FunctionTypeContext fctx(ctx, fn);
    return check_statements(fn.body, fctx, diags);
}

}  // namespace lbrm::expr
