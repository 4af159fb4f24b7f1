// Compile-time evaluation of the built-in functions (Modelica 3.6 sections 3.7.1-3.7.5 and
// 10.3). Functions of one scalar argument apply elementwise to arrays (10.6.12).
#include "lang/expr/builtins.hpp"
#include "lang/expr/eval_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lbrm::expr::detail {

using flat::Builtin;
using flat::Op;

namespace {

std::string fn_name(Builtin b) { return std::string(builtin_name(b)); }

}  // namespace

std::optional<Value> Evaluator::builtin(const Expr& e) {
    Builtin b = e.builtin;
    std::string name = fn_name(b);
    const auto& args = e.args;
    auto arg_count = [&](std::size_t lo, std::size_t hi) {
        std::size_t n = args.size();
        while (n > lo && !args[n - 1]) --n;  // trailing defaults
        if (n < lo || n > hi) {
            error("S204", e.span,
                  lo == hi ? fmt::format("`{}` takes {} argument{}, got {}", name, lo,
                                         lo == 1 ? "" : "s", n)
                           : fmt::format("`{}` takes {} to {} arguments, got {}", name, lo, hi, n));
            return false;
        }
        return true;
    };
    auto arg = [&](std::size_t i) -> std::optional<Value> {
        return eval(i < args.size() ? args[i] : nullptr, e.span);
    };
    auto has = [&](std::size_t i) { return i < args.size() && args[i] != nullptr; };
    auto span_of = [&](std::size_t i) { return has(i) ? args[i]->span : e.span; };
    auto bad = [&](std::size_t i, const std::string& what, const Value& v) -> std::optional<Value> {
        error("S203", span_of(i), fmt::format("`{}` needs {}, got `{}`", name, what, type_text(v)));
        return std::nullopt;
    };
    auto int_arg = [&](std::size_t i) -> std::optional<std::int64_t> {
        auto v = arg(i);
        if (!v) return std::nullopt;
        if (!v->is_scalar() || v->type != ScalarType::Integer) {
            bad(i, "an Integer argument", *v);
            return std::nullopt;
        }
        return v->ints[0];
    };

    // elementwise application of a scalar function on a numeric value
    auto map_real = [&](const Value& v, auto f) -> std::optional<Value> {
        if (!v.is_numeric()) return bad(0, "a numeric argument", v);
        Value r;
        r.type = ScalarType::Real;
        r.dims = v.dims;
        for (std::int64_t i = 0; i < v.element_count(); ++i) {
            auto y = f(v.as_real(i));
            if (!y) return std::nullopt;
            r.reals.push_back(*y);
        }
        return r;
    };
    auto math = [&](double (*f)(double), auto domain) -> std::optional<Value> {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        return map_real(*v, [&](double x) -> std::optional<double> {
            if (!domain(x)) {
                error("S225", span_of(0),
                      fmt::format("argument `{}` is outside the domain of `{}`",
                                  describe(Value::real(x)), name));
                return std::nullopt;
            }
            double y = f(x);
            if (!std::isfinite(y)) {
                error("S225", e.span, fmt::format("result of `{}` is not finite", name));
                return std::nullopt;
            }
            return y;
        });
    };
    auto any = [](double) { return true; };

    switch (b) {
    case Builtin::Der:
    case Builtin::Pre:
    case Builtin::Edge:
    case Builtin::Change:
    case Builtin::Initial:
    case Builtin::Terminal:
    case Builtin::Sample:
    case Builtin::Reinit:
    case Builtin::Delay:
    case Builtin::Cardinality:
    case Builtin::Gradient:
    case Builtin::Jacobian:
        error("S220", e.span, fmt::format("`{}` is not a compile-time constant", name));
        return std::nullopt;
    case Builtin::NoEvent:
        if (!arg_count(1, 1)) return std::nullopt;
        return arg(0);
    case Builtin::Smooth:
        if (!arg_count(2, 2)) return std::nullopt;
        return arg(1);
    case Builtin::Homotopy:
        if (!arg_count(2, 2)) return std::nullopt;
        return arg(0);

    case Builtin::Sin: return math(std::sin, any);
    case Builtin::Cos: return math(std::cos, any);
    case Builtin::Tan: return math(std::tan, any);
    case Builtin::Asin: return math(std::asin, [](double x) { return x >= -1 && x <= 1; });
    case Builtin::Acos: return math(std::acos, [](double x) { return x >= -1 && x <= 1; });
    case Builtin::Atan: return math(std::atan, any);
    case Builtin::Sinh: return math(std::sinh, any);
    case Builtin::Cosh: return math(std::cosh, any);
    case Builtin::Tanh: return math(std::tanh, any);
    case Builtin::Exp: return math(std::exp, any);
    case Builtin::Log: return math(std::log, [](double x) { return x > 0; });
    case Builtin::Log10: return math(std::log10, [](double x) { return x > 0; });
    case Builtin::Sqrt: return math(std::sqrt, [](double x) { return x >= 0; });
    case Builtin::Atan2: {
        if (!arg_count(2, 2)) return std::nullopt;
        auto y = arg(0), x = arg(1);
        if (!y || !x) return std::nullopt;
        if (!y->is_scalar() || !y->is_numeric()) return bad(0, "a numeric scalar argument", *y);
        if (!x->is_scalar() || !x->is_numeric()) return bad(1, "a numeric scalar argument", *x);
        return Value::real(std::atan2(y->as_real(), x->as_real()));
    }
    case Builtin::Abs:
    case Builtin::Sign: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_numeric()) return bad(0, "a numeric argument", *v);
        Value r = *v;
        if (b == Builtin::Sign) {
            r.type = ScalarType::Integer;
            r.ints.clear();
            for (std::int64_t i = 0; i < v->element_count(); ++i) {
                double x = v->as_real(i);
                r.ints.push_back(x > 0 ? 1 : (x < 0 ? -1 : 0));
            }
            r.reals.clear();
            return r;
        }
        for (auto& x : r.reals) x = std::abs(x);
        for (auto& x : r.ints) {
            if (x == std::numeric_limits<std::int64_t>::min()) {
                error("S221", e.span, "integer overflow");
                return std::nullopt;
            }
            x = x < 0 ? -x : x;
        }
        return r;
    }
    case Builtin::Min:
    case Builtin::Max: {
        if (!arg_count(1, 2)) return std::nullopt;
        bool is_min = b == Builtin::Min;
        if (!has(1)) {  // min(A): the least element of an array
            auto v = arg(0);
            if (!v) return std::nullopt;
            if (v->is_scalar()) return bad(0, "an array argument (or two scalars)", *v);
            if (v->type == ScalarType::String) return bad(0, "a numeric array", *v);
            if (v->element_count() == 0) {
                if (v->type == ScalarType::Real)
                    return Value::real((is_min ? 1 : -1) * std::numeric_limits<double>::infinity());
                error("S224", e.span, fmt::format("`{}` of an empty array", name));
                return std::nullopt;
            }
            Value best = v->element(0);
            for (std::int64_t i = 1; i < v->element_count(); ++i) {
                Value x = v->element(i);
                bool less = x.type == ScalarType::Real ? x.reals[0] < best.reals[0]
                                                       : x.ints[0] < best.ints[0];
                bool greater = x.type == ScalarType::Real ? x.reals[0] > best.reals[0]
                                                          : x.ints[0] > best.ints[0];
                if (is_min ? less : greater) best = x;
            }
            return best;
        }
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        if (!x->is_scalar() || x->type == ScalarType::String) return bad(0, "a scalar", *x);
        if (!y->is_scalar() || y->type == ScalarType::String) return bad(1, "a scalar", *y);
        auto less = scalar_binary(Op::Lt, *y, *x, e.span);
        if (!less) return std::nullopt;
        const Value& pick = (less->as_bool() == is_min) ? *y : *x;
        if (x->type == ScalarType::Real || y->type == ScalarType::Real)
            return Value::real(pick.as_real());
        return pick;
    }
    case Builtin::Mod:
    case Builtin::Rem:
    case Builtin::Div: {
        if (!arg_count(2, 2)) return std::nullopt;
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        if (!x->is_scalar() || !x->is_numeric()) return bad(0, "a numeric scalar", *x);
        if (!y->is_scalar() || !y->is_numeric()) return bad(1, "a numeric scalar", *y);
        if (y->as_real() == 0) {
            error("S222", span_of(1), fmt::format("division by zero in `{}`", name));
            return std::nullopt;
        }
        if (x->type == ScalarType::Integer && y->type == ScalarType::Integer) {
            std::int64_t a = x->ints[0], c = y->ints[0];
            if (a == std::numeric_limits<std::int64_t>::min() && c == -1) {
                if (b == Builtin::Div) {
                    error("S221", e.span, "integer overflow");
                    return std::nullopt;
                }
                return Value::integer(0);
            }
            std::int64_t q = a / c;  // truncates towards zero
            if (b == Builtin::Div) return Value::integer(q);
            std::int64_t r = a - q * c;
            if (b == Builtin::Rem) return Value::integer(r);
            // mod: x - floor(x / y) * y, the sign of y
            if (r != 0 && ((r < 0) != (c < 0))) r += c;
            return Value::integer(r);
        }
        double a = x->as_real(), c = y->as_real();
        double q = std::trunc(a / c);
        if (b == Builtin::Div) return finite(q, e.span, "div");
        if (b == Builtin::Rem) return finite(a - q * c, e.span, "rem");
        return finite(a - std::floor(a / c) * c, e.span, "mod");
    }
    case Builtin::Ceil:
    case Builtin::Floor: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        return map_real(*v, [&](double x) -> std::optional<double> {
            return b == Builtin::Ceil ? std::ceil(x) : std::floor(x);
        });
    }
    case Builtin::Integer: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_scalar() || !v->is_numeric()) return bad(0, "a numeric scalar", *v);
        if (v->type == ScalarType::Integer) return v;
        double f = std::floor(v->reals[0]);
        if (!(f >= -9.2233720368547758e18 && f < 9.2233720368547758e18)) {
            error("S221", e.span, "integer overflow: value too large for `integer`");
            return std::nullopt;
        }
        return Value::integer(static_cast<std::int64_t>(f));
    }
    case Builtin::IntegerOfEnum: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_scalar() || (v->type != ScalarType::Enumeration &&
                                v->type != ScalarType::Integer && v->type != ScalarType::Boolean))
            return bad(0, "an enumeration argument", *v);
        return Value::integer(v->ints[0]);
    }
    case Builtin::RealOf: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        return map_real(*v, [](double x) -> std::optional<double> { return x; });
    }
    case Builtin::StringOf: {
        if (!arg_count(1, 5)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_scalar()) return bad(0, "a scalar", *v);
        std::int64_t min_length = 0, digits = 6;
        bool left = true;
        if (has(1)) {
            auto m = int_arg(1);
            if (!m) return std::nullopt;
            min_length = *m;
        }
        if (has(2)) {
            auto l = arg(2);
            if (!l) return std::nullopt;
            if (l->type != ScalarType::Boolean || !l->is_scalar())
                return bad(2, "a Boolean `leftJustified`", *l);
            left = l->as_bool();
        }
        if (has(3)) {
            auto d = int_arg(3);
            if (!d) return std::nullopt;
            digits = std::clamp<std::int64_t>(*d, 1, 40);
        }
        std::string text;
        if (has(4)) {
            auto f = arg(4);
            if (!f) return std::nullopt;
            if (f->type != ScalarType::String || !f->is_scalar())
                return bad(4, "a String `format`", *f);
            // accept `[flags][width][.precision]conversion`, with or without a leading `%`
            std::string spec = f->as_string();
            if (!spec.empty() && spec[0] == '%') spec.erase(0, 1);
            std::size_t i = 0;
            while (i < spec.size() && std::string_view("-+ #0").find(spec[i]) != std::string::npos)
                ++i;
            while (i < spec.size() && std::isdigit(static_cast<unsigned char>(spec[i]))) ++i;
            if (i < spec.size() && spec[i] == '.') {
                ++i;
                while (i < spec.size() && std::isdigit(static_cast<unsigned char>(spec[i]))) ++i;
            }
            bool valid = i + 1 == spec.size() && spec.size() < 16 &&
                         std::string_view("feEgGdioxXc").find(spec[i]) != std::string::npos;
            if (!valid || v->type == ScalarType::String) {
                error("S203", span_of(4),
                      fmt::format("invalid `format` string `{}` for `String`", f->as_string()));
                return std::nullopt;
            }
            std::string fmt_spec = "%" + spec;
            char buf[512];
            char conv = spec[i];
            bool int_conv = std::string_view("dioxXc").find(conv) != std::string::npos;
            if (int_conv) {
                std::string lf = "%" + spec.substr(0, i) + "ll" + conv;
                std::snprintf(buf, sizeof buf, lf.c_str(), static_cast<long long>(v->as_integer()));
            } else {
                std::snprintf(buf, sizeof buf, fmt_spec.c_str(), v->as_real());
            }
            text = buf;
        } else {
            switch (v->type) {
            case ScalarType::Real: {
                char buf[128];
                std::snprintf(buf, sizeof buf, "%.*g", static_cast<int>(digits), v->reals[0]);
                text = buf;
                break;
            }
            case ScalarType::Integer: text = std::to_string(v->ints[0]); break;
            case ScalarType::Boolean: text = v->as_bool() ? "true" : "false"; break;
            case ScalarType::String: text = v->as_string(); break;
            case ScalarType::Enumeration: {
                const auto& enums = ctx_.enums();
                auto t = static_cast<std::size_t>(v->enum_type);
                std::int64_t lit = v->ints[0];
                if (v->enum_type >= 0 && t < enums.size() && lit >= 1 &&
                    static_cast<std::size_t>(lit) <= enums[t].literals.size())
                    text = enums[t].literals[static_cast<std::size_t>(lit - 1)];
                else
                    text = std::to_string(lit);
                break;
            }
            }
        }
        if (min_length > 1000000) min_length = 1000000;
        if (static_cast<std::int64_t>(text.size()) < min_length) {
            std::string padding(static_cast<std::size_t>(min_length) - text.size(), ' ');
            text = left ? text + padding : padding + text;
        }
        return Value::string(text);
    }

    case Builtin::Size: {
        if (!arg_count(1, 2)) return std::nullopt;
        if (!has(0)) return arg(0);
        auto dims = shape(*args[0]);
        if (!dims) return std::nullopt;
        if (!has(1)) {
            Value r;
            r.type = ScalarType::Integer;
            r.ints = *dims;
            r.dims = {static_cast<std::int64_t>(dims->size())};
            return r;
        }
        auto k = int_arg(1);
        if (!k) return std::nullopt;
        if (*k < 1 || *k > static_cast<std::int64_t>(dims->size())) {
            error("S223", span_of(1),
                  fmt::format("dimension {} is out of bounds for an array with {} dimension{}", *k,
                              dims->size(), dims->size() == 1 ? "" : "s"));
            return std::nullopt;
        }
        return Value::integer((*dims)[static_cast<std::size_t>(*k - 1)]);
    }
    case Builtin::Ndims: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto dims = shape(*args[0]);
        if (!dims) return std::nullopt;
        return Value::integer(static_cast<std::int64_t>(dims->size()));
    }
    case Builtin::Sum:
    case Builtin::Product: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_numeric()) return bad(0, "a numeric array", *v);
        Value acc = b == Builtin::Sum ? Value::integer(0) : Value::integer(1);
        if (v->type == ScalarType::Real) acc = Value::real(acc.as_real());
        for (std::int64_t i = 0; i < v->element_count(); ++i) {
            auto next =
                scalar_binary(b == Builtin::Sum ? Op::Add : Op::Mul, acc, v->element(i), e.span);
            if (!next) return std::nullopt;
            acc = std::move(*next);
        }
        return acc;
    }
    case Builtin::Transpose: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (v->dims.size() < 2) return bad(0, "an array of at least 2 dimensions", *v);
        Value r = *v;
        std::swap(r.dims[0], r.dims[1]);
        std::int64_t n = v->dims[0], m = v->dims[1];
        std::int64_t rest = element_count(v->dims) / std::max<std::int64_t>(1, n * m);
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < m; ++j)
                for (std::int64_t k = 0; k < rest; ++k)
                    r.set_element((j * n + i) * rest + k, v->element((i * m + j) * rest + k));
        return r;
    }
    case Builtin::Cross: {
        if (!arg_count(2, 2)) return std::nullopt;
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        auto is3 = [](const Value& v) {
            return v.is_numeric() && v.dims == std::vector<std::int64_t>{3};
        };
        if (!is3(*x)) return bad(0, "a numeric 3-vector", *x);
        if (!is3(*y)) return bad(1, "a numeric 3-vector", *y);
        std::vector<Value> out;
        for (int i = 0; i < 3; ++i) {
            int j = (i + 1) % 3, k = (i + 2) % 3;
            auto p = scalar_binary(Op::Mul, x->element(j), y->element(k), e.span);
            auto q = scalar_binary(Op::Mul, x->element(k), y->element(j), e.span);
            if (!p || !q) return std::nullopt;
            auto d = scalar_binary(Op::Sub, *p, *q, e.span);
            if (!d) return std::nullopt;
            out.push_back(*d);
        }
        return Value::from_elements(out, {3});
    }
    case Builtin::Skew: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto x = arg(0);
        if (!x) return std::nullopt;
        if (!x->is_numeric() || x->dims != std::vector<std::int64_t>{3})
            return bad(0, "a numeric 3-vector", *x);
        Value zero = x->type == ScalarType::Real ? Value::real(0) : Value::integer(0);
        Value r = Value::filled(zero, {3, 3});
        auto neg = [&](std::int64_t i) -> std::optional<Value> {
            return scalar_binary(Op::Sub, zero, x->element(i), e.span);
        };
        auto n0 = neg(0), n1 = neg(1), n2 = neg(2);
        if (!n0 || !n1 || !n2) return std::nullopt;
        r.set_element(1, *n2);
        r.set_element(2, x->element(1));
        r.set_element(3, x->element(2));
        r.set_element(5, *n0);
        r.set_element(6, *n1);
        r.set_element(7, x->element(0));
        return r;
    }
    case Builtin::Identity: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto n = int_arg(0);
        if (!n) return std::nullopt;
        if (*n < 0 || !check_elements(*n > 3037000499 ? -1 : *n * *n, e.span)) {
            if (*n < 0) error("S203", span_of(0), "`identity` needs a non-negative size");
            return std::nullopt;
        }
        Value r = Value::filled(Value::integer(0), {*n, *n});
        for (std::int64_t i = 0; i < *n; ++i) r.ints[static_cast<std::size_t>(i * *n + i)] = 1;
        return r;
    }
    case Builtin::Diagonal: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (!v->is_numeric() || v->dims.size() != 1) return bad(0, "a numeric vector", *v);
        std::int64_t n = v->dims[0];
        if (!check_elements(n > 3037000499 ? -1 : n * n, e.span)) return std::nullopt;
        Value r =
            Value::filled(v->type == ScalarType::Real ? Value::real(0) : Value::integer(0), {n, n});
        for (std::int64_t i = 0; i < n; ++i) r.set_element(i * n + i, v->element(i));
        return r;
    }
    case Builtin::Zeros:
    case Builtin::Ones:
    case Builtin::Fill: {
        std::size_t first = b == Builtin::Fill ? 1 : 0;
        if (args.size() < first + 1) {
            error("S204", e.span,
                  fmt::format("`{}` needs at least {} argument{}", name, first + 1,
                              first ? "s" : ""));
            return std::nullopt;
        }
        Value fill = Value::integer(b == Builtin::Ones ? 1 : 0);
        if (b == Builtin::Fill) {
            auto s = arg(0);
            if (!s) return std::nullopt;
            fill = *s;
        }
        std::vector<std::int64_t> dims = fill.dims;
        std::vector<std::int64_t> lead;
        Int128 total = element_count(fill.dims);
        for (std::size_t i = first; i < args.size(); ++i) {
            auto n = int_arg(i);
            if (!n) return std::nullopt;
            if (*n < 0) {
                error("S203", span_of(i), fmt::format("`{}` needs non-negative sizes", name));
                return std::nullopt;
            }
            lead.push_back(*n);
            total *= *n;
            if (total > limits_.max_array_elements) {
                check_elements(total > std::numeric_limits<std::int64_t>::max()
                                   ? std::numeric_limits<std::int64_t>::max()
                                   : static_cast<std::int64_t>(total),
                               e.span);
                return std::nullopt;
            }
        }
        lead.insert(lead.end(), dims.begin(), dims.end());
        if (fill.is_scalar()) return Value::filled(fill, lead);
        // fill with an array value: repeat its elements
        Value r;
        r.type = fill.type;
        r.enum_type = fill.enum_type;
        r.dims = lead;
        std::int64_t reps = element_count(lead) / std::max<std::int64_t>(1, fill.element_count());
        for (std::int64_t k = 0; k < reps; ++k) {
            r.reals.insert(r.reals.end(), fill.reals.begin(), fill.reals.end());
            r.ints.insert(r.ints.end(), fill.ints.begin(), fill.ints.end());
            r.strings.insert(r.strings.end(), fill.strings.begin(), fill.strings.end());
        }
        return r;
    }
    case Builtin::Linspace: {
        if (!arg_count(3, 3)) return std::nullopt;
        auto x1 = arg(0), x2 = arg(1);
        if (!x1 || !x2) return std::nullopt;
        auto n = int_arg(2);
        if (!n) return std::nullopt;
        if (!x1->is_scalar() || !x1->is_numeric()) return bad(0, "a numeric scalar", *x1);
        if (!x2->is_scalar() || !x2->is_numeric()) return bad(1, "a numeric scalar", *x2);
        if (*n < 2) {
            error("S203", span_of(2), fmt::format("`linspace` needs n >= 2, got {}", *n));
            return std::nullopt;
        }
        if (!check_elements(*n, e.span)) return std::nullopt;
        Value r;
        r.type = ScalarType::Real;
        r.dims = {*n};
        double a = x1->as_real(), c = x2->as_real();
        for (std::int64_t i = 0; i < *n; ++i)
            r.reals.push_back(a + (c - a) * static_cast<double>(i) / static_cast<double>(*n - 1));
        return r;
    }
    case Builtin::Cat: {
        if (args.size() < 2) {
            error("S204", e.span, "`cat` needs a dimension and at least one array");
            return std::nullopt;
        }
        auto k = int_arg(0);
        if (!k) return std::nullopt;
        std::vector<Value> parts;
        for (std::size_t i = 1; i < args.size(); ++i) {
            auto v = arg(i);
            if (!v) return std::nullopt;
            parts.push_back(std::move(*v));
        }
        std::size_t nd = parts[0].dims.size();
        if (*k < 1 || *k > static_cast<std::int64_t>(nd)) {
            error("S203", span_of(0),
                  fmt::format("`cat` dimension {} is out of range for `{}`", *k,
                              type_text(parts[0])));
            return std::nullopt;
        }
        auto kd = static_cast<std::size_t>(*k - 1);
        std::vector<std::int64_t> dims = parts[0].dims;
        dims[kd] = 0;
        ScalarType t = parts[0].type;
        for (std::size_t i = 0; i < parts.size(); ++i) {
            const Value& p = parts[i];
            bool same_others = p.dims.size() == nd;
            for (std::size_t d = 0; same_others && d < nd; ++d)
                if (d != kd && p.dims[d] != parts[0].dims[d]) same_others = false;
            if (!same_others) {
                error("S224", span_of(i + 1),
                      fmt::format("`cat` along dimension {}: `{}` does not fit `{}`", *k,
                                  type_text(p), type_text(parts[0])));
                return std::nullopt;
            }
            if (p.type != t && !(p.is_numeric() && parts[0].is_numeric())) {
                error("S209", span_of(i + 1), "`cat` of arrays of different types");
                return std::nullopt;
            }
            if (p.type == ScalarType::Real) t = ScalarType::Real;
            dims[kd] += p.dims[kd];
        }
        if (!check_elements(element_count(dims), e.span)) return std::nullopt;
        // outer = product of dims before k, inner = product of dims after k
        std::int64_t outer = 1, inner = 1;
        for (std::size_t d = 0; d < kd; ++d) outer *= dims[d];
        for (std::size_t d = kd + 1; d < nd; ++d) inner *= dims[d];
        std::vector<Value> out;
        for (std::int64_t o = 0; o < outer; ++o)
            for (const Value& p : parts) {
                std::int64_t chunk = p.dims[kd] * inner;
                for (std::int64_t c = 0; c < chunk; ++c) out.push_back(p.element(o * chunk + c));
            }
        Value r = Value::from_elements(out, dims);
        if (out.empty()) r.type = t;
        if (t == ScalarType::Real && r.type != ScalarType::Real) {
            r.type = ScalarType::Real;
            for (auto x : r.ints) r.reals.push_back(static_cast<double>(x));
            r.ints.clear();
        }
        return r;
    }
    case Builtin::Vector:
    case Builtin::Matrix:
    case Builtin::Scalar: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        Value r = *v;
        if (b == Builtin::Scalar) {
            for (auto d : v->dims)
                if (d != 1) return bad(0, "an array with all sizes 1", *v);
            r.dims.clear();
            return r;
        }
        if (b == Builtin::Vector) {
            int big = 0;
            for (auto d : v->dims) big += d != 1;
            if (big > 1) return bad(0, "an array with at most one size different from 1", *v);
            r.dims = {v->element_count()};
            return r;
        }
        // matrix: the first two dimensions; the others must be 1
        for (std::size_t d = 2; d < v->dims.size(); ++d)
            if (v->dims[d] != 1) return bad(0, "an array with sizes 1 beyond the second", *v);
        if (v->dims.empty())
            r.dims = {1, 1};
        else if (v->dims.size() == 1)
            r.dims = {v->dims[0], 1};
        else
            r.dims = {v->dims[0], v->dims[1]};
        return r;
    }
    case Builtin::OuterProduct: {
        if (!arg_count(2, 2)) return std::nullopt;
        auto x = arg(0), y = arg(1);
        if (!x || !y) return std::nullopt;
        if (!x->is_numeric() || x->dims.size() != 1) return bad(0, "a numeric vector", *x);
        if (!y->is_numeric() || y->dims.size() != 1) return bad(1, "a numeric vector", *y);
        if (!check_elements(x->dims[0] * y->dims[0], e.span)) return std::nullopt;
        std::vector<Value> out;
        for (std::int64_t i = 0; i < x->dims[0]; ++i)
            for (std::int64_t j = 0; j < y->dims[0]; ++j) {
                auto p = scalar_binary(Op::Mul, x->element(i), y->element(j), e.span);
                if (!p) return std::nullopt;
                out.push_back(*p);
            }
        Value r = Value::from_elements(out, {x->dims[0], y->dims[0]});
        if (out.empty()) r.type = x->type == ScalarType::Real ? x->type : y->type;
        return r;
    }
    case Builtin::Symmetric: {
        if (!arg_count(1, 1)) return std::nullopt;
        auto v = arg(0);
        if (!v) return std::nullopt;
        if (v->dims.size() != 2 || v->dims[0] != v->dims[1]) return bad(0, "a square matrix", *v);
        Value r = *v;
        std::int64_t n = v->dims[0];
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t j = 0; j < i; ++j) r.set_element(i * n + j, v->element(j * n + i));
        return r;
    }
    case Builtin::ArrayCtor: {
        std::vector<Value> elems;
        for (std::size_t i = 0; i < args.size(); ++i) {
            auto v = arg(i);
            if (!v) return std::nullopt;
            elems.push_back(std::move(*v));
        }
        return array_of(elems, e.span);
    }
    case Builtin::Assert: {
        if (!arg_count(2, 3)) return std::nullopt;
        auto c = arg(0);
        if (!c) return std::nullopt;
        if (c->type != ScalarType::Boolean || !c->is_scalar()) return bad(0, "a Boolean", *c);
        if (c->as_bool()) return Value::boolean(true);
        auto m = arg(1);
        if (!m) return std::nullopt;
        std::string msg =
            m->type == ScalarType::String && m->is_scalar() ? m->as_string() : describe(*m);
        bool warn = false;
        if (has(2)) {
            auto l = arg(2);
            if (!l) return std::nullopt;
            warn = l->type == ScalarType::Enumeration && l->ints[0] == 2;
        }
        if (warn) {
            warning("S233", e.span, fmt::format("assertion warning: {}", msg));
            return Value::boolean(true);
        }
        error("S226", e.span, fmt::format("assertion failed: {}", msg));
        return std::nullopt;
    }
    case Builtin::Terminate: {
        auto m = arg(0);
        if (!m) return std::nullopt;
        error("S227", e.span,
              fmt::format("terminate called: {}", m->type == ScalarType::String && m->is_scalar()
                                                      ? m->as_string()
                                                      : describe(*m)));
        return std::nullopt;
    }
    case Builtin::None: break;
    }
    error("S200", e.span, "unknown built-in function");
    return std::nullopt;
}

}  // namespace lbrm::expr::detail
