// Shared fixtures for the expr unit tests: a context that answers variables from a table, and
// small helpers to evaluate or type an expression and look at the diagnostics.
#pragma once

#include "lang/expr/builder.hpp"
#include "lang/expr/evaluate.hpp"
#include "lang/expr/print.hpp"
#include "lang/expr/types.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include <map>
#include <sstream>
#include <string>

namespace lbrm::expr::test {

using flat::Builtin;
using flat::Op;

/// Variables: index -> value (known at compile time) and/or type; functions and enums.
struct Ctx : EvalContext, TypeContext, NameContext {
    std::map<std::int32_t, Value> values;
    std::map<std::int32_t, ExprType> types;
    std::vector<flat::Function> fns;
    std::vector<flat::EnumType> ens;
    bool use_evaluator = true;

    std::optional<Value> variable(std::int32_t index, syntax::Span) override {
        auto it = values.find(index);
        if (it == values.end()) return std::nullopt;
        return it->second;
    }
    ExprType variable(std::int32_t index) override {
        auto it = types.find(index);
        if (it != types.end()) return it->second;
        auto v = values.find(index);
        if (v != values.end()) return type_of_value(v->second);
        return ExprType::real();
    }
    const std::vector<flat::Function>& functions() const override { return fns; }
    const std::vector<flat::EnumType>& enums() const override { return ens; }
    EvalContext* evaluator() override { return use_evaluator ? this : nullptr; }
    std::string variable_name(std::int32_t index) const override {
        return index < 26 ? std::string(1, static_cast<char>('a' + index))
                          : "v" + std::to_string(index);
    }
    std::string function_name(std::int32_t index) const override {
        return index >= 0 && static_cast<std::size_t>(index) < fns.size()
                   ? fns[static_cast<std::size_t>(index)].name
                   : "f" + std::to_string(index);
    }
    const std::vector<flat::EnumType>* enum_types() const override { return &ens; }
};

struct Run {
    syntax::SourceManager sources;
    syntax::Diagnostics diags{sources};
    Ctx ctx;

    std::optional<Value> eval(const flat::ExprPtr& e, const EvalLimits& limits = {}) {
        return evaluate(*e, ctx, diags, limits);
    }
    /// Evaluates and prints the value, or "error <code>: <message>" of the first diagnostic.
    std::string show(const flat::ExprPtr& e, const EvalLimits& limits = {}) {
        std::size_t before = diags.all().size();
        auto v = eval(e, limits);
        if (v) return to_string(*v, &ctx.ens);
        if (diags.all().size() > before)
            return "error " + diags.all()[before].code + ": " + diags.all()[before].message;
        return "error (none reported)";
    }
    std::string type(const flat::ExprPtr& e) {
        std::size_t before = diags.all().size();
        auto t = type_of(*e, ctx, diags);
        if (t) return to_string(*t, &ctx.ens);
        if (diags.all().size() > before)
            return "error " + diags.all()[before].code + ": " + diags.all()[before].message;
        return "error (none reported)";
    }
    std::string text(const flat::ExprPtr& e) { return to_string(*e, ctx); }
};

inline Value reals(std::vector<double> xs, std::vector<std::int64_t> dims = {}) {
    Value v;
    v.type = ScalarType::Real;
    v.reals = std::move(xs);
    v.dims =
        dims.empty() ? std::vector<std::int64_t>{static_cast<std::int64_t>(v.reals.size())} : dims;
    return v;
}
inline Value ints(std::vector<std::int64_t> xs, std::vector<std::int64_t> dims = {}) {
    Value v;
    v.type = ScalarType::Integer;
    v.ints = std::move(xs);
    v.dims =
        dims.empty() ? std::vector<std::int64_t>{static_cast<std::int64_t>(v.ints.size())} : dims;
    return v;
}

// short names for building expressions in tests
inline flat::ExprPtr I(std::int64_t x) { return integer(x); }
inline flat::ExprPtr R(double x) { return real(x); }
inline flat::ExprPtr B(bool x) { return boolean(x); }
inline flat::ExprPtr S(std::string s) { return string(std::move(s)); }
inline flat::ExprPtr C(Value v) { return constant(std::move(v)); }
inline flat::ExprPtr bin(Op op, flat::ExprPtr a, flat::ExprPtr b) {
    return binary(op, std::move(a), std::move(b));
}
inline flat::ExprPtr arr(std::vector<flat::ExprPtr> xs) { return array(std::move(xs)); }
inline flat::ExprPtr fn(Builtin b, std::vector<flat::ExprPtr> xs) { return call(b, std::move(xs)); }

}  // namespace lbrm::expr::test
