// Evaluation of flat expressions: leaves, operators on scalars and arrays, indexing, ranges,
// array constructors and reductions (Modelica 3.6 sections 3.4-3.5, 10.4-10.6). Built-in functions
// are in builtins.cpp, user functions in interpret.cpp.
#include "lang/expr/builtins.hpp"
#include "lang/expr/eval_internal.hpp"
#include "lang/expr/print.hpp"
#include "lang/expr/types.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace lbrm::expr {

using flat::Op;

namespace detail {

std::vector<std::int64_t> strides(const std::vector<std::int64_t>& dims) {
    std::vector<std::int64_t> s(dims.size(), 1);
    for (std::size_t k = dims.size(); k-- > 1;) s[k - 1] = s[k] * dims[k];
    return s;
}

void Evaluator::error(const char* code, Span span, std::string message) {
    if (diags_) diags_->error(code, span, std::move(message));
}

void Evaluator::warning(const char* code, Span span, std::string message) {
    if (diags_) diags_->warning(code, span, std::move(message));
}

bool Evaluator::check_elements(std::int64_t n, Span span) {
    if (n < 0 || n > limits_.max_array_elements) {
        error("S230", span,
              fmt::format("array of {} elements exceeds the array element limit ({})", n,
                          limits_.max_array_elements));
        return false;
    }
    return true;
}

bool Evaluator::count_iteration(Span span) {
    if (++iterations_ > limits_.max_loop_iterations) {
        error("S229", span,
              fmt::format("loop iteration limit ({}) exceeded", limits_.max_loop_iterations));
        return false;
    }
    return true;
}

std::optional<std::int64_t> Evaluator::checked(bool overflow, std::int64_t r, Span span) {
    if (overflow) {
        error("S221", span, "integer overflow");
        return std::nullopt;
    }
    return r;
}

std::optional<Value> Evaluator::finite(double x, Span span, const char* what) {
    if (!std::isfinite(x)) {
        error("S225", span, fmt::format("result of `{}` is not finite", what));
        return std::nullopt;
    }
    return Value::real(x);
}

std::string Evaluator::type_text(const Value& v) const {
    return to_string(type_of_value(v), &ctx_.enums());
}

std::optional<Value> Evaluator::eval(const flat::ExprPtr& e, Span where) {
    if (!e) {
        error("S200", where, "missing expression");
        return std::nullopt;
    }
    return eval(*e);
}

std::optional<Value> Evaluator::eval(const Expr& e) {
    switch (e.kind) {
    case ExprKind::Constant:
        if (!e.value) {
            error("S200", e.span, "constant without a value");
            return std::nullopt;
        }
        return *e.value;
    case ExprKind::Var: return ctx_.variable(e.index, e.span);
    case ExprKind::Local: {
        if (!frame_) {
            error("S212", e.span, "function-local variable outside a function");
            return std::nullopt;
        }
        auto slot = static_cast<std::size_t>(e.index);
        if (e.index < 0 || slot >= frame_->locals.size()) {
            error("S212", e.span, "invalid function-local slot");
            return std::nullopt;
        }
        if (!frame_->locals[slot]) {
            error("S231", e.span,
                  fmt::format("`{}` is used before it has a value", frame_->fn->locals[slot].name));
            return std::nullopt;
        }
        return frame_->locals[slot];
    }
    case ExprKind::Iterator: {
        auto it = iterators_.find(e.index);
        if (it != iterators_.end()) return it->second;
        if (auto v = ctx_.iterator(e.index)) return v;
        error("S220", e.span, "iterator has no value at compile time");
        return std::nullopt;
    }
    case ExprKind::Time:
        if (auto t = ctx_.time()) return Value::real(*t);
        error("S220", e.span, "`time` is not a compile-time constant");
        return std::nullopt;
    case ExprKind::Unary: return unary(e);
    case ExprKind::Binary: return binary(e);
    case ExprKind::If: return if_expr(e);
    case ExprKind::Call: {
        if (e.builtin != flat::Builtin::None) return builtin(e);
        std::vector<std::optional<Value>> args;
        for (const flat::ExprPtr& a : e.args) {
            if (!a) {
                args.emplace_back();
                continue;
            }
            auto v = eval(*a);
            if (!v) return std::nullopt;
            args.push_back(std::move(v));
        }
        auto outs = call(e.index, std::move(args), e.span);
        if (!outs) return std::nullopt;
        if (outs->empty()) {
            error("S210", e.span, "a function without outputs has no value");
            return std::nullopt;
        }
        return std::move((*outs)[0]);
    }
    case ExprKind::Array: return array(e);
    case ExprKind::Index: return index(e);
    case ExprKind::Colon:
        error("S208", e.span, "`:` is only allowed as a subscript");
        return std::nullopt;
    case ExprKind::Range: return range(e);
    case ExprKind::Reduction: return reduction(e);
    case ExprKind::Tuple: error("S200", e.span, "an output list has no value"); return std::nullopt;
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Operators

std::optional<Value> Evaluator::unary(const Expr& e) {
    auto a = eval(e.args.empty() ? nullptr : e.args[0], e.span);
    if (!a) return std::nullopt;
    Value r = *a;
    if (e.op == Op::Not) {
        if (r.type != ScalarType::Boolean) {
            error("S201", e.span,
                  fmt::format("`not` needs a Boolean operand, got `{}`", type_text(r)));
            return std::nullopt;
        }
        for (auto& x : r.ints) x = x ? 0 : 1;
        return r;
    }
    if (r.type == ScalarType::Real) {
        for (auto& x : r.reals) x = -x;
        return r;
    }
    if (r.type == ScalarType::Integer) {
        for (auto& x : r.ints) {
            if (x == std::numeric_limits<std::int64_t>::min()) {
                error("S221", e.span, "integer overflow");
                return std::nullopt;
            }
            x = -x;
        }
        return r;
    }
    error("S201", e.span, fmt::format("unary `-` needs a numeric operand, got `{}`", type_text(r)));
    return std::nullopt;
}

std::optional<Value> Evaluator::binary(const Expr& e) {
    if (e.args.size() != 2) {
        error("S200", e.span, "malformed binary expression");
        return std::nullopt;
    }
    auto a = eval(e.args[0], e.span);
    if (!a) return std::nullopt;
    // short-circuit scalar `and`/`or`, so `n > 0 and x[n] > 0` does not fail for n = 0
    if ((e.op == Op::And || e.op == Op::Or) && a->is_scalar() && a->type == ScalarType::Boolean) {
        bool av = a->as_bool();
        if (e.op == Op::And && !av) return Value::boolean(false);
        if (e.op == Op::Or && av) return Value::boolean(true);
    }
    auto b = eval(e.args[1], e.span);
    if (!b) return std::nullopt;
    return binary_values(e.op, *a, *b, e.span);
}

namespace {

Op scalar_op(Op op) {
    switch (op) {
    case Op::ElemAdd: return Op::Add;
    case Op::ElemSub: return Op::Sub;
    case Op::ElemMul: return Op::Mul;
    case Op::ElemDiv: return Op::Div;
    case Op::ElemPow: return Op::Pow;
    default: return op;
    }
}

bool is_relation(Op op) {
    return op == Op::Lt || op == Op::Le || op == Op::Gt || op == Op::Ge || op == Op::Eq ||
           op == Op::Ne;
}

template <class T>
bool compare(Op op, const T& a, const T& b) {
    switch (op) {
    case Op::Lt: return a < b;
    case Op::Le: return a <= b;
    case Op::Gt: return a > b;
    case Op::Ge: return a >= b;
    case Op::Eq: return a == b;
    default: return a != b;
    }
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
    default: return "combine";
    }
}

}  // namespace

std::optional<Value> Evaluator::scalar_binary(Op op, const Value& a, const Value& b, Span span) {
    auto mismatch = [&]() -> std::optional<Value> {
        error("S201", span,
              fmt::format("operator `{}` cannot be applied to `{}` and `{}`", op_text(op),
                          type_text(a), type_text(b)));
        return std::nullopt;
    };
    op = scalar_op(op);
    if (a.type == ScalarType::String || b.type == ScalarType::String) {
        if (a.type != b.type) return mismatch();
        if (op == Op::Add) return Value::string(a.as_string() + b.as_string());
        if (is_relation(op)) return Value::boolean(compare(op, a.as_string(), b.as_string()));
        return mismatch();
    }
    if (a.type == ScalarType::Boolean || b.type == ScalarType::Boolean) {
        if (a.type != b.type) return mismatch();
        if (op == Op::And) return Value::boolean(a.as_bool() && b.as_bool());
        if (op == Op::Or) return Value::boolean(a.as_bool() || b.as_bool());
        if (is_relation(op)) return Value::boolean(compare(op, a.ints[0], b.ints[0]));
        return mismatch();
    }
    if (a.type == ScalarType::Enumeration || b.type == ScalarType::Enumeration) {
        if (a.type != b.type || a.enum_type != b.enum_type || !is_relation(op)) return mismatch();
        return Value::boolean(compare(op, a.ints[0], b.ints[0]));
    }
    if (op == Op::And || op == Op::Or) return mismatch();
    if (is_relation(op)) {
        if (a.type == ScalarType::Integer && b.type == ScalarType::Integer)
            return Value::boolean(compare(op, a.ints[0], b.ints[0]));
        return Value::boolean(compare(op, a.as_real(), b.as_real()));
    }
    if (a.type == ScalarType::Integer && b.type == ScalarType::Integer) {
        std::int64_t x = a.ints[0], y = b.ints[0], r = 0;
        switch (op) {
        case Op::Add: {
            bool overflow = __builtin_add_overflow(x, y, &r);
            auto v = checked(overflow, r, span);
            return v ? std::optional(Value::integer(*v)) : std::nullopt;
        }
        case Op::Sub: {
            bool overflow = __builtin_sub_overflow(x, y, &r);
            auto v = checked(overflow, r, span);
            return v ? std::optional(Value::integer(*v)) : std::nullopt;
        }
        case Op::Mul: {
            bool overflow = __builtin_mul_overflow(x, y, &r);
            auto v = checked(overflow, r, span);
            return v ? std::optional(Value::integer(*v)) : std::nullopt;
        }
        default: break;
        }
    }
    double x = a.as_real(), y = b.as_real();
    switch (op) {
    case Op::Add: return finite(x + y, span, "+");
    case Op::Sub: return finite(x - y, span, "-");
    case Op::Mul: return finite(x * y, span, "*");
    case Op::Div:
        if (y == 0) {
            error("S222", span, "division by zero");
            return std::nullopt;
        }
        return finite(x / y, span, "/");
    case Op::Pow:
        if (x == 0 && y < 0) {
            error("S222", span, "division by zero: `0` raised to a negative power");
            return std::nullopt;
        }
        if (x < 0 && std::floor(y) != y) {
            error("S225", span,
                  fmt::format("negative base `{}` raised to the non-integer power `{}`",
                              describe(a), describe(b)));
            return std::nullopt;
        }
        return finite(std::pow(x, y), span, "^");
    default: return mismatch();
    }
}

std::optional<Value> Evaluator::matrix_product(const Value& a, const Value& b, Span span) {
    // shapes: [n] * [n] -> scalar; [n] * [n, p] -> [p]; [n, m] * [m] -> [n]; [n, m] * [m, p]
    bool ints = a.type == ScalarType::Integer && b.type == ScalarType::Integer;
    if (!a.is_numeric() || !b.is_numeric() || a.dims.size() > 2 || b.dims.size() > 2) {
        error("S201", span,
              fmt::format("cannot multiply `{}` and `{}`", type_text(a), type_text(b)));
        return std::nullopt;
    }
    std::int64_t n = a.dims.size() == 2 ? a.dims[0] : 1;
    std::int64_t m = a.dims.back();
    std::int64_t mb = b.dims[0];
    std::int64_t p = b.dims.size() == 2 ? b.dims[1] : 1;
    if (m != mb) {
        error("S224", span,
              fmt::format("cannot multiply `{}` and `{}`: inner sizes differ", type_text(a),
                          type_text(b)));
        return std::nullopt;
    }
    std::vector<std::int64_t> dims;
    if (a.dims.size() == 2) dims.push_back(n);
    if (b.dims.size() == 2) dims.push_back(p);
    Value r;
    r.type = ints ? ScalarType::Integer : ScalarType::Real;
    r.dims = dims;
    for (std::int64_t i = 0; i < n; ++i) {
        for (std::int64_t j = 0; j < p; ++j) {
            if (ints) {
                std::int64_t s = 0, t = 0;
                for (std::int64_t k = 0; k < m; ++k) {
                    if (__builtin_mul_overflow(a.ints[static_cast<std::size_t>(i * m + k)],
                                               b.ints[static_cast<std::size_t>(k * p + j)], &t) ||
                        __builtin_add_overflow(s, t, &s)) {
                        error("S221", span, "integer overflow");
                        return std::nullopt;
                    }
                }
                r.ints.push_back(s);
            } else {
                double s = 0;
                for (std::int64_t k = 0; k < m; ++k)
                    s += a.as_real(i * m + k) * b.as_real(k * p + j);
                r.reals.push_back(s);
            }
        }
    }
    return r;
}

std::optional<Value> Evaluator::binary_values(Op op, const Value& a, const Value& b, Span span) {
    if (a.is_scalar() && b.is_scalar()) return scalar_binary(op, a, b, span);
    if (is_relation(op)) {
        error("S202", span,
              fmt::format("relation `{}` needs scalar operands, got `{}` and `{}`", op_text(op),
                          type_text(a), type_text(b)));
        return std::nullopt;
    }
    bool broadcast = false;
    switch (op) {
    case Op::Mul:
        if (!a.is_scalar() && !b.is_scalar()) return matrix_product(a, b, span);
        broadcast = true;
        break;
    case Op::Div:
        if (!b.is_scalar()) {
            error("S207", span,
                  fmt::format("cannot divide `{}` by the array `{}`", type_text(a), type_text(b)));
            return std::nullopt;
        }
        broadcast = true;
        break;
    case Op::Pow: {
        if (a.dims.size() == 2 && a.dims[0] == a.dims[1] && b.is_scalar() &&
            b.type == ScalarType::Integer && b.ints[0] >= 0) {
            // A^k = A * A * ... (k times); A^0 = identity
            Value r = Value::filled(a.type == ScalarType::Real ? Value::real(0) : Value::integer(0),
                                    a.dims);
            for (std::int64_t i = 0; i < a.dims[0]; ++i)
                r.set_element(i * a.dims[0] + i, Value::integer(1));
            for (std::int64_t k = 0; k < b.ints[0]; ++k) {
                if (!count_iteration(span)) return std::nullopt;
                auto next = matrix_product(r, a, span);
                if (!next) return std::nullopt;
                r = std::move(*next);
            }
            return r;
        }
        error("S207", span,
              fmt::format("`^` needs a square matrix and a non-negative Integer, got "
                          "`{}` and `{}`",
                          type_text(a), type_text(b)));
        return std::nullopt;
    }
    case Op::ElemAdd:
    case Op::ElemSub:
    case Op::ElemMul:
    case Op::ElemDiv:
    case Op::ElemPow: broadcast = true; break;
    default: break;
    }
    if (!broadcast && (a.is_scalar() || b.is_scalar())) {
        error("S207", span,
              fmt::format("cannot {} `{}` and `{}`", verb(op), type_text(a), type_text(b)));
        return std::nullopt;
    }
    if (!a.is_scalar() && !b.is_scalar() && a.dims != b.dims) {
        error("S224", span,
              fmt::format("array sizes differ: cannot {} `{}` and `{}`", verb(op), type_text(a),
                          type_text(b)));
        return std::nullopt;
    }
    const std::vector<std::int64_t>& dims = a.is_scalar() ? b.dims : a.dims;
    std::int64_t n = element_count(dims);
    std::vector<Value> out;
    out.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
        auto r = scalar_binary(op, a.is_scalar() ? a : a.element(i),
                               b.is_scalar() ? b : b.element(i), span);
        if (!r) return std::nullopt;
        out.push_back(std::move(*r));
    }
    if (out.empty()) {
        Value r;
        r.type =
            (a.type == ScalarType::Real || b.type == ScalarType::Real || scalar_op(op) == Op::Div)
                ? ScalarType::Real
                : a.type;
        r.dims = dims;
        return r;
    }
    return Value::from_elements(out, dims);
}

std::optional<Value> Evaluator::if_expr(const Expr& e) {
    std::size_t n = e.args.size();
    if (n % 2 != 1) {
        error("S200", e.span, "malformed if-expression");
        return std::nullopt;
    }
    for (std::size_t i = 0; i + 1 < n; i += 2) {
        auto c = eval(e.args[i], e.span);
        if (!c) return std::nullopt;
        if (c->type != ScalarType::Boolean || !c->is_scalar()) {
            error("S206", e.args[i]->span,
                  fmt::format("if-expression condition must be a Boolean scalar, got `{}`",
                              type_text(*c)));
            return std::nullopt;
        }
        if (c->as_bool()) return eval(e.args[i + 1], e.span);
    }
    return eval(e.args[n - 1], e.span);
}

// ---------------------------------------------------------------------------------------------
// Arrays

std::optional<Value> Evaluator::array_of(const std::vector<Value>& elems, Span span) {
    Value r;
    if (elems.empty()) {
        r.dims = {0};
        return r;
    }
    r.type = elems[0].type;
    r.enum_type = elems[0].enum_type;
    for (const Value& x : elems) {
        bool numeric_mix = x.is_numeric() && r.is_numeric();
        if (x.type != r.type && !numeric_mix) {
            error("S209", span,
                  fmt::format("array elements of different types: `{}` and `{}`",
                              type_text(elems[0]), type_text(x)));
            return std::nullopt;
        }
        if (x.type == ScalarType::Enumeration && x.enum_type != r.enum_type) {
            error("S209", span, "array elements of different enumeration types");
            return std::nullopt;
        }
        if (x.dims != elems[0].dims) {
            error("S209", span,
                  fmt::format("array elements of different sizes: `{}` and `{}`",
                              type_text(elems[0]), type_text(x)));
            return std::nullopt;
        }
        if (x.type == ScalarType::Real) r.type = ScalarType::Real;
    }
    r.dims = {static_cast<std::int64_t>(elems.size())};
    r.dims.insert(r.dims.end(), elems[0].dims.begin(), elems[0].dims.end());
    if (!check_elements(element_count(r.dims), span)) return std::nullopt;
    for (const Value& x : elems) {
        if (r.type == ScalarType::Real) {
            for (std::int64_t i = 0; i < x.element_count(); ++i) r.reals.push_back(x.as_real(i));
        } else if (r.type == ScalarType::String) {
            r.strings.insert(r.strings.end(), x.strings.begin(), x.strings.end());
        } else {
            r.ints.insert(r.ints.end(), x.ints.begin(), x.ints.end());
        }
    }
    return r;
}

std::optional<Value> Evaluator::array(const Expr& e) {
    std::vector<Value> elems;
    elems.reserve(e.args.size());
    for (const flat::ExprPtr& a : e.args) {
        auto v = eval(a, e.span);
        if (!v) return std::nullopt;
        elems.push_back(std::move(*v));
    }
    return array_of(elems, e.span);
}

std::optional<Value> Evaluator::range(const Expr& e) {
    if (e.args.size() != 3 || !e.args[0] || !e.args[2]) {
        error("S200", e.span, "malformed range");
        return std::nullopt;
    }
    auto a = eval(*e.args[0]);
    if (!a) return std::nullopt;
    std::optional<Value> step;
    if (e.args[1]) {
        step = eval(*e.args[1]);
        if (!step) return std::nullopt;
    }
    auto b = eval(*e.args[2]);
    if (!b) return std::nullopt;
    if (!a->is_scalar() || !b->is_scalar() || (step && !step->is_scalar())) {
        error("S214", e.span, "range bounds must be scalars");
        return std::nullopt;
    }
    Value r;
    if ((a->type == ScalarType::Enumeration || a->type == ScalarType::Boolean) && !step) {
        if (b->type != a->type || b->enum_type != a->enum_type) {
            error("S214", e.span,
                  fmt::format("range bounds of different types: `{}` and `{}`", type_text(*a),
                              type_text(*b)));
            return std::nullopt;
        }
        r.type = a->type;
        r.enum_type = a->enum_type;
        for (std::int64_t k = a->ints[0]; k <= b->ints[0]; ++k) r.ints.push_back(k);
        r.dims = {static_cast<std::int64_t>(r.ints.size())};
        return r;
    }
    if (!a->is_numeric() || !b->is_numeric() || (step && !step->is_numeric())) {
        error("S214", e.span, "range bounds must be Integer, Real, Boolean or enumeration values");
        return std::nullopt;
    }
    bool ints = a->type == ScalarType::Integer && b->type == ScalarType::Integer &&
                (!step || step->type == ScalarType::Integer);
    if (ints) {
        std::int64_t s = step ? step->ints[0] : 1, lo = a->ints[0], hi = b->ints[0];
        if (s == 0) {
            error("S214", e.span, "range step is zero");
            return std::nullopt;
        }
        // count = floor((hi - lo) / s) + 1 when the direction fits, in 128 bits against overflow
        Int128 span_len = static_cast<Int128>(hi) - lo;
        Int128 count = (span_len >= 0) == (s > 0) || span_len == 0 ? span_len / s + 1 : 0;
        if (count < 0) count = 0;
        if (count > limits_.max_array_elements) {
            check_elements(count > std::numeric_limits<std::int64_t>::max()
                               ? std::numeric_limits<std::int64_t>::max()
                               : static_cast<std::int64_t>(count),
                           e.span);
            return std::nullopt;
        }
        r.type = ScalarType::Integer;
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(count); ++k)
            r.ints.push_back(lo + k * s);
        r.dims = {static_cast<std::int64_t>(count)};
        return r;
    }
    double lo = a->as_real(), hi = b->as_real(), s = step ? step->as_real() : 1.0;
    if (s == 0) {
        error("S214", e.span, "range step is zero");
        return std::nullopt;
    }
    // Modelica 3.4.1: {a, a + s, ..., a + n*s} with n = floor((b - a) / s); a relative tolerance
    // keeps 0:0.1:1 at 11 elements despite rounding
    double q = (hi - lo) / s;
    double n = q < 0 ? -1 : std::floor(q + 1e-10 * std::max(1.0, std::abs(q)));
    if (!std::isfinite(n) || n + 1 > static_cast<double>(limits_.max_array_elements)) {
        check_elements(n + 1 < 9e18 ? static_cast<std::int64_t>(n + 1)
                                    : std::numeric_limits<std::int64_t>::max(),
                       e.span);
        return std::nullopt;
    }
    r.type = ScalarType::Real;
    auto count = static_cast<std::int64_t>(n) + 1;
    for (std::int64_t k = 0; k < count; ++k) r.reals.push_back(lo + static_cast<double>(k) * s);
    r.dims = {count};
    return r;
}

std::optional<std::vector<std::int64_t>> Evaluator::shape(const Expr& e) {
    if (e.kind == ExprKind::Array) {
        std::vector<std::int64_t> dims = {static_cast<std::int64_t>(e.args.size())};
        if (!e.args.empty() && e.args[0]) {
            auto inner = shape(*e.args[0]);
            if (!inner) return std::nullopt;
            dims.insert(dims.end(), inner->begin(), inner->end());
        }
        return dims;
    }
    if (e.kind == ExprKind::Var) return std::vector<std::int64_t>{};  // flat variables are scalars
    auto v = eval(e);
    if (!v) return std::nullopt;
    return v->dims;
}

std::optional<Value> Evaluator::index(const Expr& e) {
    if (e.args.empty() || !e.args[0]) {
        error("S200", e.span, "malformed subscript expression");
        return std::nullopt;
    }
    const Expr& base_expr = *e.args[0];
    std::size_t nsubs = e.args.size() - 1;
    // `{a, b, c}[2]`: pick the element without evaluating the others (they may not be constant)
    if (base_expr.kind == ExprKind::Array && nsubs >= 1 && e.args[1] &&
        e.args[1]->kind != ExprKind::Colon) {
        auto s = eval(*e.args[1]);
        if (!s) return std::nullopt;
        if (s->is_scalar() && s->type != ScalarType::Real && s->type != ScalarType::String) {
            std::int64_t k = s->type == ScalarType::Boolean ? s->ints[0] + 1 : s->ints[0];
            auto size = static_cast<std::int64_t>(base_expr.args.size());
            if (k < 1 || k > size) {
                error("S223", e.args[1]->span,
                      fmt::format("index {} is out of bounds for size {}", k, size));
                return std::nullopt;
            }
            const flat::ExprPtr& elem = base_expr.args[static_cast<std::size_t>(k - 1)];
            if (nsubs == 1) return eval(elem, e.span);
            Expr rest = e;
            rest.args.erase(rest.args.begin() + 1);
            rest.args[0] = elem;
            return index(rest);
        }
    }
    auto base = eval(base_expr);
    if (!base) return std::nullopt;
    const Value& v = *base;
    if (nsubs > v.dims.size()) {
        error("S208", e.span, fmt::format("too many subscripts: {} for `{}`", nsubs, type_text(v)));
        return std::nullopt;
    }
    std::vector<std::vector<std::int64_t>> picks(v.dims.size());
    std::vector<bool> keep(v.dims.size(), true);
    for (std::size_t k = 0; k < v.dims.size(); ++k) {
        std::int64_t size = v.dims[k];
        const flat::ExprPtr* sub = k < nsubs ? &e.args[k + 1] : nullptr;
        if (!sub || !*sub || (*sub)->kind == ExprKind::Colon) {
            for (std::int64_t i = 1; i <= size; ++i) picks[k].push_back(i);
            continue;
        }
        auto s = eval(**sub);
        if (!s) return std::nullopt;
        if (s->type == ScalarType::Real || s->type == ScalarType::String || s->dims.size() > 1) {
            error("S208", (*sub)->span,
                  fmt::format("subscript must be an Integer, Boolean or enumeration scalar or "
                              "vector, got `{}`",
                              type_text(*s)));
            return std::nullopt;
        }
        keep[k] = !s->is_scalar();
        for (std::int64_t i = 0; i < s->element_count(); ++i) {
            std::int64_t x = s->type == ScalarType::Boolean
                                 ? s->ints[static_cast<std::size_t>(i)] + 1
                                 : s->ints[static_cast<std::size_t>(i)];
            if (x < 1 || x > size) {
                error("S223", (*sub)->span,
                      fmt::format("index {} is out of bounds for size {}", x, size));
                return std::nullopt;
            }
            picks[k].push_back(x);
        }
    }
    Value r;
    r.type = v.type;
    r.enum_type = v.enum_type;
    for (std::size_t k = 0; k < picks.size(); ++k)
        if (keep[k]) r.dims.push_back(static_cast<std::int64_t>(picks[k].size()));
    std::int64_t total = element_count(r.dims);
    if (!check_elements(total, e.span)) return std::nullopt;
    auto st = strides(v.dims);
    std::vector<std::size_t> pos(picks.size(), 0);
    for (std::int64_t n = 0; n < total; ++n) {
        std::int64_t flat_index = 0;
        for (std::size_t k = 0; k < picks.size(); ++k) flat_index += (picks[k][pos[k]] - 1) * st[k];
        auto fi = static_cast<std::size_t>(flat_index);
        switch (v.type) {
        case ScalarType::Real: r.reals.push_back(v.reals[fi]); break;
        case ScalarType::String: r.strings.push_back(v.strings[fi]); break;
        default: r.ints.push_back(v.ints[fi]); break;
        }
        for (std::size_t k = picks.size(); k-- > 0;) {
            if (++pos[k] < picks[k].size()) break;
            pos[k] = 0;
        }
    }
    return r;
}

std::optional<Value> Evaluator::reduction(const Expr& e) {
    if (e.args.size() < 2 || !e.args[0]) {
        error("S200", e.span, "malformed reduction");
        return std::nullopt;
    }
    std::size_t niter = e.args.size() - 1;
    std::vector<Value> ranges;
    for (std::size_t k = 0; k < niter; ++k) {
        auto r = eval(e.args[k + 1], e.span);
        if (!r) return std::nullopt;
        if (r->is_scalar()) {
            error("S214", e.args[k + 1]->span, "iterator range must be an array");
            return std::nullopt;
        }
        ranges.push_back(std::move(*r));
    }
    flat::Builtin kind = e.builtin;
    // save shadowed bindings of our slots
    std::vector<std::optional<Value>> saved(niter);
    for (std::size_t k = 0; k < niter; ++k) {
        auto it = iterators_.find(e.index + static_cast<std::int32_t>(k));
        if (it != iterators_.end()) saved[k] = it->second;
    }
    std::vector<Value> collected;
    std::optional<Value> acc;
    bool ok = true;
    // last iterator outermost (Modelica 10.4.2.1)
    auto loop = [&](auto& self, std::size_t level) -> void {
        if (!ok) return;
        if (level == niter) {
            if (!count_iteration(e.span)) {
                ok = false;
                return;
            }
            auto v = eval(*e.args[0]);
            if (!v) {
                ok = false;
                return;
            }
            if (kind == flat::Builtin::ArrayCtor) {
                collected.push_back(std::move(*v));
            } else if (!acc) {
                acc = std::move(*v);
            } else {
                std::optional<Value> next;
                if (kind == flat::Builtin::Sum)
                    next = binary_values(Op::Add, *acc, *v, e.span);
                else if (kind == flat::Builtin::Product)
                    next = binary_values(Op::ElemMul, *acc, *v, e.span);
                else {
                    auto less = scalar_binary(Op::Lt, *v, *acc, e.span);
                    if (less) next = (less->as_bool() == (kind == flat::Builtin::Min)) ? *v : *acc;
                }
                if (!next) {
                    ok = false;
                    return;
                }
                acc = std::move(*next);
            }
            return;
        }
        std::size_t k = niter - 1 - level;
        const Value& r = ranges[k];
        auto slot = e.index + static_cast<std::int32_t>(k);
        for (std::int64_t i = 1; i <= r.dims[0] && ok; ++i) {
            iterators_[slot] = r.dims.size() == 1 ? r.element(i - 1) : r.slice_first(i);
            self(self, level + 1);
        }
    };
    loop(loop, 0);
    for (std::size_t k = 0; k < niter; ++k) {
        auto slot = e.index + static_cast<std::int32_t>(k);
        if (saved[k])
            iterators_[slot] = *saved[k];
        else
            iterators_.erase(slot);
    }
    if (!ok) return std::nullopt;
    if (kind == flat::Builtin::ArrayCtor) {
        std::vector<std::int64_t> outer;
        for (std::size_t k = niter; k-- > 0;) outer.push_back(ranges[k].dims[0]);
        auto flat_array = array_of(collected, e.span);
        if (!flat_array) return std::nullopt;
        Value r = std::move(*flat_array);
        std::vector<std::int64_t> inner =
            collected.empty() ? std::vector<std::int64_t>{} : collected[0].dims;
        r.dims = outer;
        r.dims.insert(r.dims.end(), inner.begin(), inner.end());
        return r;
    }
    if (acc) return acc;
    switch (kind) {
    case flat::Builtin::Sum: return Value::integer(0);
    case flat::Builtin::Product: return Value::integer(1);
    case flat::Builtin::Min: return Value::real(std::numeric_limits<double>::infinity());
    case flat::Builtin::Max: return Value::real(-std::numeric_limits<double>::infinity());
    default: error("S200", e.span, "unknown reduction"); return std::nullopt;
    }
}

}  // namespace detail

std::optional<Value> evaluate(const flat::Expr& e, EvalContext& ctx, syntax::Diagnostics& diags,
                              const EvalLimits& limits) {
    detail::Evaluator ev(ctx, &diags, limits);
    return ev.eval(e);
}

std::optional<Value> try_evaluate(const flat::Expr& e, EvalContext& ctx, const EvalLimits& limits) {
    bool was = ctx.quiet();
    ctx.set_quiet(true);
    detail::Evaluator ev(ctx, nullptr, limits);
    auto v = ev.eval(e);
    ctx.set_quiet(was);
    return v;
}

std::optional<std::vector<Value>> call_function(std::int32_t index, const std::vector<Value>& args,
                                                EvalContext& ctx, syntax::Diagnostics& diags,
                                                syntax::Span call_site, const EvalLimits& limits) {
    detail::Evaluator ev(ctx, &diags, limits);
    std::vector<std::optional<Value>> opt(args.begin(), args.end());
    return ev.call(index, std::move(opt), call_site);
}

bool is_constant_structure(const flat::Expr& e, const std::vector<flat::Variable>& vars) {
    switch (e.kind) {
    case flat::ExprKind::Var: {
        if (e.index < 0 || static_cast<std::size_t>(e.index) >= vars.size()) return false;
        auto v = vars[static_cast<std::size_t>(e.index)].variability;
        return v == flat::Variability::Parameter || v == flat::Variability::Constant;
    }
    case flat::ExprKind::Time:
    case flat::ExprKind::Local: return false;
    case flat::ExprKind::Call:
        if (is_dynamic_builtin(e.builtin)) return false;
        break;
    default: break;
    }
    for (const flat::ExprPtr& a : e.args)
        if (a && !is_constant_structure(*a, vars)) return false;
    return true;
}

}  // namespace lbrm::expr
