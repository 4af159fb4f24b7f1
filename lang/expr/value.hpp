// Compile-time values: scalars and rectangular arrays of Real, Integer, Boolean, String and
// enumeration literals, as the evaluator computes them for parameters, array sizes and functions.
#pragma once

#include "lang/flatten/flat_model.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lbrm::expr {

using flat::ScalarType;

/// A scalar or an array value. Elements are stored flat in row-major order; `dims` is empty for
/// a scalar. Integer, Boolean (0/1) and enumeration (1-based literal index) elements live in
/// `ints`, Real in `reals`, String in `strings`.
struct Value {
    ScalarType type = ScalarType::Real;
    std::int32_t enum_type = -1;  ///< into FlatModel::enums for Enumeration
    std::vector<std::int64_t> dims;
    std::vector<double> reals;
    std::vector<std::int64_t> ints;
    std::vector<std::string> strings;

    static Value real(double x);
    static Value integer(std::int64_t x);
    static Value boolean(bool x);
    static Value string(std::string s);
    static Value enumeration(std::int32_t enum_type, std::int64_t index);

    bool is_scalar() const { return dims.empty(); }
    std::int64_t element_count() const;
    /// The scalar at flat position i, as a value of its own.
    Value element(std::int64_t i) const;
    /// Numeric view (Real, Integer, Boolean, Enumeration) of a scalar or of element i.
    double as_real(std::int64_t i = 0) const;
    std::int64_t as_integer(std::int64_t i = 0) const;
    bool as_bool(std::int64_t i = 0) const;
    const std::string& as_string(std::int64_t i = 0) const;
};

/// Modelica-style text of a value: `3`, `2.5`, `true`, `"s"`, `{1, 2}`, `E.a` (needs enums).
std::string to_string(const Value& v, const std::vector<flat::EnumType>* enums = nullptr);

}  // namespace lbrm::expr

