// The table of builtin names and parameters (builtins.hpp), Modelica 3.6 sections 3.7, 8.3.7 and
// 10.3.
#include "lang/expr/builtins.hpp"

#include <array>
#include <string>
#include <unordered_map>

namespace lbrm::expr {

using flat::Builtin;

namespace {

struct Entry {
    Builtin builtin;
    std::string_view name;
    std::vector<std::string_view> params;
};

const std::vector<Entry>& table() {
    static const std::vector<Entry> entries = {
        {Builtin::None, "", {}},
        {Builtin::Der, "der", {"expr"}},
        {Builtin::Pre, "pre", {"y"}},
        {Builtin::Edge, "edge", {"b"}},
        {Builtin::Change, "change", {"v"}},
        {Builtin::Initial, "initial", {}},
        {Builtin::Terminal, "terminal", {}},
        {Builtin::Sample, "sample", {"start", "interval"}},
        {Builtin::NoEvent, "noEvent", {"expr"}},
        {Builtin::Smooth, "smooth", {"p", "expr"}},
        {Builtin::Reinit, "reinit", {"x", "expr"}},
        {Builtin::Homotopy, "homotopy", {"actual", "simplified"}},
        {Builtin::Delay, "delay", {"expr", "delayTime", "delayMax"}},
        {Builtin::Cardinality, "cardinality", {"c"}},
        {Builtin::Gradient, "gradient", {"f", "x"}},
        {Builtin::Jacobian, "jacobian", {"h", "x"}},
        {Builtin::Sin, "sin", {"u"}},
        {Builtin::Cos, "cos", {"u"}},
        {Builtin::Tan, "tan", {"u"}},
        {Builtin::Asin, "asin", {"u"}},
        {Builtin::Acos, "acos", {"u"}},
        {Builtin::Atan, "atan", {"u"}},
        {Builtin::Atan2, "atan2", {"u1", "u2"}},
        {Builtin::Sinh, "sinh", {"u"}},
        {Builtin::Cosh, "cosh", {"u"}},
        {Builtin::Tanh, "tanh", {"u"}},
        {Builtin::Exp, "exp", {"u"}},
        {Builtin::Log, "log", {"u"}},
        {Builtin::Log10, "log10", {"u"}},
        {Builtin::Sqrt, "sqrt", {"v"}},
        {Builtin::Abs, "abs", {"v"}},
        {Builtin::Sign, "sign", {"v"}},
        {Builtin::Min, "min", {"x", "y"}},
        {Builtin::Max, "max", {"x", "y"}},
        {Builtin::Mod, "mod", {"x", "y"}},
        {Builtin::Rem, "rem", {"x", "y"}},
        {Builtin::Div, "div", {"x", "y"}},
        {Builtin::Ceil, "ceil", {"x"}},
        {Builtin::Floor, "floor", {"x"}},
        {Builtin::Integer, "integer", {"x"}},
        {Builtin::IntegerOfEnum, "Integer", {"e"}},
        {Builtin::RealOf, "Real", {"x"}},
        {Builtin::StringOf,
         "String",
         {"x", "minimumLength", "leftJustified", "significantDigits", "format"}},
        {Builtin::Size, "size", {"A", "i"}},
        {Builtin::Ndims, "ndims", {"A"}},
        {Builtin::Sum, "sum", {"A"}},
        {Builtin::Product, "product", {"A"}},
        {Builtin::Transpose, "transpose", {"A"}},
        {Builtin::Cross, "cross", {"x", "y"}},
        {Builtin::Skew, "skew", {"x"}},
        {Builtin::Identity, "identity", {"n"}},
        {Builtin::Diagonal, "diagonal", {"v"}},
        {Builtin::Zeros, "zeros", {"n..."}},
        {Builtin::Ones, "ones", {"n..."}},
        {Builtin::Fill, "fill", {"s", "n..."}},
        {Builtin::Linspace, "linspace", {"x1", "x2", "n"}},
        {Builtin::Cat, "cat", {"k", "A..."}},
        {Builtin::Vector, "vector", {"A"}},
        {Builtin::Matrix, "matrix", {"A"}},
        {Builtin::Scalar, "scalar", {"A"}},
        {Builtin::OuterProduct, "outerProduct", {"v1", "v2"}},
        {Builtin::Symmetric, "symmetric", {"A"}},
        {Builtin::ArrayCtor, "array", {"A..."}},
        {Builtin::Assert, "assert", {"condition", "message", "level"}},
        {Builtin::Terminate, "terminate", {"message"}},
    };
    return entries;
}

const Entry& entry(Builtin b) {
    static const auto by_builtin = [] {
        std::unordered_map<int, const Entry*> m;
        for (const Entry& e : table()) m[static_cast<int>(e.builtin)] = &e;
        return m;
    }();
    auto it = by_builtin.find(static_cast<int>(b));
    return it != by_builtin.end() ? *it->second : table()[0];
}

}  // namespace

std::string_view builtin_name(Builtin b) { return entry(b).name; }

std::optional<Builtin> builtin_by_name(std::string_view name) {
    static const auto by_name = [] {
        std::unordered_map<std::string, Builtin> m;
        for (const Entry& e : table())
            if (!e.name.empty()) m.emplace(std::string(e.name), e.builtin);
        return m;
    }();
    auto it = by_name.find(std::string(name));
    if (it == by_name.end()) return std::nullopt;
    return it->second;
}

const std::vector<std::string_view>& builtin_params(Builtin b) { return entry(b).params; }

bool is_dynamic_builtin(Builtin b) {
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
    case Builtin::Jacobian: return true;
    default: return false;
    }
}

}  // namespace lbrm::expr
