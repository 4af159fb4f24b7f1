// Compile-time values: scalars and rectangular arrays of Real, Integer, Boolean, String and
// enumeration literals, as the evaluator computes them for parameters, array sizes and functions.
//
// A value is one element type plus a shape; arrays are rectangular (Modelica 3.6 section 10.1),
// stored flat in row-major order, so `A[i, j]` of a `Real[m, n]` is `reals[(i-1)*n + (j-1)]`.
// Empty arrays keep their shape (`Real[0, 3]`) because sizes are part of the type.
//
// Text form (`to_string`), stable because golden tests print it:
// - Integer: decimal, `-3`.
// - Real: the shortest digits that read back to the same double (std::to_chars), in fixed
//   notation for magnitudes in [1e-5, 1e16) (`0.1`, `100000.0`), else scientific with the
//   exponent written without `+` or leading zeros (`1e-6`, `2.5e20`); an integral fixed number
//   gets `.0` (`2.0`), so a Real never prints like an Integer. Non-finite values print `inf`,
//   `-inf`, `nan`.
// - Boolean: `true`, `false`. String: double-quoted with `\"`, `\\`, `\n`, `\t`, `\r` escaped.
// - Enumeration: `E.a` with the enumeration's qualified name (needs `enums`; without them
//   `enumeration(3)` style is printed as a fallback).
// - Arrays: `{1, 2}`, matrices as arrays of rows `{{1, 2}, {3, 4}}`, empty `{}`.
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
    /// An array of the given shape, all elements equal to scalar `fill` (type taken from it).
    static Value filled(const Value& fill, std::vector<std::int64_t> dims);
    /// An array from scalar elements of one type (row-major), shape `dims` (product must match).
    static Value from_elements(const std::vector<Value>& elements, std::vector<std::int64_t> dims);

    bool is_scalar() const { return dims.empty(); }
    std::int64_t element_count() const;
    /// The scalar at flat position i, as a value of its own.
    Value element(std::int64_t i) const;
    /// Numeric view (Real, Integer, Boolean, Enumeration) of a scalar or of element i.
    double as_real(std::int64_t i = 0) const;
    std::int64_t as_integer(std::int64_t i = 0) const;
    bool as_bool(std::int64_t i = 0) const;
    const std::string& as_string(std::int64_t i = 0) const;
    /// Sets element i from a scalar of a compatible type (Integer is converted into a Real array).
    void set_element(std::int64_t i, const Value& scalar);
    /// The sub-array `this[k]` (1-based along the first dimension), e.g. a row of a matrix.
    Value slice_first(std::int64_t k) const;
    bool is_numeric() const { return type == ScalarType::Real || type == ScalarType::Integer; }
    /// Same type, shape and elements (Reals compared exactly).
    bool operator==(const Value& other) const;
};

/// Number of elements of a shape (1 for a scalar); -1 if a size is negative.
std::int64_t element_count(const std::vector<std::int64_t>& dims);

/// Modelica-style text of a value: `3`, `2.5`, `true`, `"s"`, `{1, 2}`, `E.a` (needs enums).
std::string to_string(const Value& v, const std::vector<flat::EnumType>* enums = nullptr);

}  // namespace lbrm::expr
