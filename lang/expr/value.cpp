// Values: construction, element access and the stable text form described in value.hpp.
#include "lang/expr/value.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace lbrm::expr {

Value Value::real(double x) {
    Value v;
    v.type = ScalarType::Real;
    v.reals.push_back(x);
    return v;
}

Value Value::integer(std::int64_t x) {
    Value v;
    v.type = ScalarType::Integer;
    v.ints.push_back(x);
    return v;
}

Value Value::boolean(bool x) {
    Value v;
    v.type = ScalarType::Boolean;
    v.ints.push_back(x ? 1 : 0);
    return v;
}

Value Value::string(std::string s) {
    Value v;
    v.type = ScalarType::String;
    v.strings.push_back(std::move(s));
    return v;
}

Value Value::enumeration(std::int32_t enum_type, std::int64_t index) {
    Value v;
    v.type = ScalarType::Enumeration;
    v.enum_type = enum_type;
    v.ints.push_back(index);
    return v;
}

std::int64_t element_count(const std::vector<std::int64_t>& dims) {
    std::int64_t n = 1;
    for (std::int64_t d : dims) {
        if (d < 0) return -1;
        n *= d;
    }
    return n;
}

Value Value::filled(const Value& fill, std::vector<std::int64_t> dims) {
    Value v;
    v.type = fill.type;
    v.enum_type = fill.enum_type;
    std::int64_t n = lbrm::expr::element_count(dims);
    v.dims = std::move(dims);
    auto count = static_cast<std::size_t>(n < 0 ? 0 : n);
    switch (fill.type) {
    case ScalarType::Real: v.reals.assign(count, fill.reals.at(0)); break;
    case ScalarType::String: v.strings.assign(count, fill.strings.at(0)); break;
    default: v.ints.assign(count, fill.ints.at(0)); break;
    }
    return v;
}

Value Value::from_elements(const std::vector<Value>& elements, std::vector<std::int64_t> dims) {
    Value v;
    if (!elements.empty()) {
        v.type = elements[0].type;
        v.enum_type = elements[0].enum_type;
        for (const Value& e : elements)
            if (e.type == ScalarType::Real) v.type = ScalarType::Real;
    }
    v.dims = std::move(dims);
    for (const Value& e : elements) {
        switch (v.type) {
        case ScalarType::Real: v.reals.push_back(e.as_real()); break;
        case ScalarType::String: v.strings.push_back(e.as_string()); break;
        default: v.ints.push_back(e.ints.at(0)); break;
        }
    }
    return v;
}

std::int64_t Value::element_count() const {
    switch (type) {
    case ScalarType::Real: return static_cast<std::int64_t>(reals.size());
    case ScalarType::String: return static_cast<std::int64_t>(strings.size());
    default: return static_cast<std::int64_t>(ints.size());
    }
}

Value Value::element(std::int64_t i) const {
    auto k = static_cast<std::size_t>(i);
    Value v;
    v.type = type;
    v.enum_type = enum_type;
    switch (type) {
    case ScalarType::Real: v.reals.push_back(reals.at(k)); break;
    case ScalarType::String: v.strings.push_back(strings.at(k)); break;
    default: v.ints.push_back(ints.at(k)); break;
    }
    return v;
}

double Value::as_real(std::int64_t i) const {
    auto k = static_cast<std::size_t>(i);
    if (type == ScalarType::Real) return reals.at(k);
    if (type == ScalarType::String) throw std::logic_error("as_real of a String value");
    return static_cast<double>(ints.at(k));
}

std::int64_t Value::as_integer(std::int64_t i) const {
    auto k = static_cast<std::size_t>(i);
    if (type == ScalarType::Real) return static_cast<std::int64_t>(reals.at(k));
    if (type == ScalarType::String) throw std::logic_error("as_integer of a String value");
    return ints.at(k);
}

bool Value::as_bool(std::int64_t i) const { return as_integer(i) != 0; }

const std::string& Value::as_string(std::int64_t i) const {
    return strings.at(static_cast<std::size_t>(i));
}

void Value::set_element(std::int64_t i, const Value& scalar) {
    auto k = static_cast<std::size_t>(i);
    switch (type) {
    case ScalarType::Real: reals.at(k) = scalar.as_real(); break;
    case ScalarType::String: strings.at(k) = scalar.as_string(); break;
    default: ints.at(k) = scalar.as_integer(); break;
    }
}

Value Value::slice_first(std::int64_t k) const {
    Value v;
    v.type = type;
    v.enum_type = enum_type;
    v.dims.assign(dims.begin() + 1, dims.end());
    std::int64_t n = lbrm::expr::element_count(v.dims);
    auto first = static_cast<std::size_t>((k - 1) * n);
    auto last = first + static_cast<std::size_t>(n);
    switch (type) {
    case ScalarType::Real: v.reals.assign(reals.begin() + first, reals.begin() + last); break;
    case ScalarType::String:
        v.strings.assign(strings.begin() + first, strings.begin() + last);
        break;
    default: v.ints.assign(ints.begin() + first, ints.begin() + last); break;
    }
    return v;
}

bool Value::operator==(const Value& other) const {
    return type == other.type && enum_type == other.enum_type && dims == other.dims &&
           reals == other.reals && ints == other.ints && strings == other.strings;
}

namespace {

std::string real_text(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x < 0 ? "-inf" : "inf";
    // fixed notation for magnitudes in [1e-5, 1e16), scientific outside (both shortest digits)
    char buf[400];
    double mag = std::abs(x);
    bool fixed = mag == 0 || (mag >= 1e-5 && mag < 1e16);
    auto res = std::to_chars(buf, buf + sizeof buf, x,
                             fixed ? std::chars_format::fixed : std::chars_format::scientific);
    std::string s(buf, res.ptr);
    auto e = s.find('e');
    if (e == std::string::npos) {
        if (s.find('.') == std::string::npos) s += ".0";
        return s;
    }
    // normalize the exponent: `1e-05` -> `1e-5`, `1e+20` -> `1e20`
    std::string mant = s.substr(0, e);
    std::string exp = s.substr(e + 1);
    bool neg = !exp.empty() && exp[0] == '-';
    if (!exp.empty() && (exp[0] == '-' || exp[0] == '+')) exp.erase(0, 1);
    while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
    return mant + "e" + (neg ? "-" : "") + exp;
}

std::string string_text(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default: out += c; break;
        }
    }
    return out + "\"";
}

std::string scalar_text(const Value& v, std::int64_t i, const std::vector<flat::EnumType>* enums) {
    auto k = static_cast<std::size_t>(i);
    switch (v.type) {
    case ScalarType::Real: return real_text(v.reals.at(k));
    case ScalarType::Integer: return std::to_string(v.ints.at(k));
    case ScalarType::Boolean: return v.ints.at(k) != 0 ? "true" : "false";
    case ScalarType::String: return string_text(v.strings.at(k));
    case ScalarType::Enumeration: {
        std::int64_t lit = v.ints.at(k);
        if (enums && v.enum_type >= 0 && static_cast<std::size_t>(v.enum_type) < enums->size()) {
            const flat::EnumType& et = (*enums)[static_cast<std::size_t>(v.enum_type)];
            if (lit >= 1 && static_cast<std::size_t>(lit) <= et.literals.size())
                return et.name + "." + et.literals[static_cast<std::size_t>(lit - 1)];
        }
        return "enumeration(" + std::to_string(lit) + ")";
    }
    }
    return "?";
}

void array_text(std::string& out, const Value& v, std::size_t dim, std::int64_t& pos,
                const std::vector<flat::EnumType>* enums) {
    out += '{';
    std::int64_t n = v.dims[dim];
    for (std::int64_t j = 0; j < n; ++j) {
        if (j) out += ", ";
        if (dim + 1 == v.dims.size())
            out += scalar_text(v, pos++, enums);
        else
            array_text(out, v, dim + 1, pos, enums);
    }
    out += '}';
}

}  // namespace

std::string to_string(const Value& v, const std::vector<flat::EnumType>* enums) {
    if (v.is_scalar()) return v.element_count() > 0 ? scalar_text(v, 0, enums) : "?";
    std::string out;
    std::int64_t pos = 0;
    array_text(out, v, 0, pos, enums);
    return out;
}

}  // namespace lbrm::expr
