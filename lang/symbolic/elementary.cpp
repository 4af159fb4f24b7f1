#include "lang/symbolic/elementary.hpp"

#include <cmath>
#include <limits>

namespace lbrm::symbolic {

int arity(Fn f) {
    switch (f) {
    case Fn::Atan2: case Fn::Min: case Fn::Max: case Fn::Mod: case Fn::Rem: case Fn::Div:
    case Fn::Smooth: case Fn::Homotopy:
        return 2;
    case Fn::SemiLinear: case Fn::Delay:
        return 3;
    default:
        return 1;
    }
}

double elementary_value(Fn f, std::span<const double> a) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (static_cast<int>(a.size()) != arity(f)) return nan;
    const double x = a[0];
    switch (f) {
    case Fn::Sin: return std::sin(x);
    case Fn::Cos: return std::cos(x);
    case Fn::Tan: return std::tan(x);
    case Fn::Asin: return std::asin(x);
    case Fn::Acos: return std::acos(x);
    case Fn::Atan: return std::atan(x);
    case Fn::Sinh: return std::sinh(x);
    case Fn::Cosh: return std::cosh(x);
    case Fn::Tanh: return std::tanh(x);
    case Fn::Exp: return std::exp(x);
    case Fn::Log: return x < 0 ? nan : std::log(x);
    case Fn::Log10: return x < 0 ? nan : std::log10(x);
    case Fn::Sqrt: return x < 0 ? nan : std::sqrt(x);
    case Fn::Abs: return std::fabs(x);
    case Fn::Sign: return x > 0 ? 1.0 : x < 0 ? -1.0 : x == 0 ? 0.0 : nan;
    case Fn::Ceil: return std::ceil(x);
    case Fn::Floor: case Fn::Integer: return std::floor(x);
    case Fn::NoEvent: return x;
    case Fn::Atan2: return std::atan2(x, a[1]);
    case Fn::Min: return std::isnan(x) || std::isnan(a[1]) ? nan : std::fmin(x, a[1]);
    case Fn::Max: return std::isnan(x) || std::isnan(a[1]) ? nan : std::fmax(x, a[1]);
    case Fn::Mod: return a[1] == 0 ? nan : x - std::floor(x / a[1]) * a[1];
    case Fn::Rem: return a[1] == 0 ? nan : x - std::trunc(x / a[1]) * a[1];
    case Fn::Div: return a[1] == 0 ? nan : std::trunc(x / a[1]);
    case Fn::Smooth: return a[1];
    case Fn::Homotopy: return x;
    case Fn::SemiLinear: return x >= 0 ? a[1] * x : a[2] * x;
    case Fn::Delay: return x;
    }
    return nan;
}

double compare_value(Cmp c, double a, double b) {
    bool r = false;
    switch (c) {
    case Cmp::Lt: r = a < b; break;
    case Cmp::Le: r = a <= b; break;
    case Cmp::Gt: r = a > b; break;
    case Cmp::Ge: r = a >= b; break;
    case Cmp::Eq: r = a == b; break;
    case Cmp::Ne: r = a != b; break;
    }
    return r ? 1.0 : 0.0;
}

}  // namespace lbrm::symbolic
