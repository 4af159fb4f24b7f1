// Types of flat expressions: the element type and the shape an expression has, and the errors of
// operators applied to operands that do not fit (Modelica 3.6 sections 3.4-3.7 and chapter 10).
//
// An ExprType is a scalar type (Real, Integer, Boolean, String or one enumeration) plus the sizes
// of its dimensions; a size not known at compile time is -1 (e.g. a function input declared `[:]`,
// or `zeros(n)` with a non-constant n). Rules implemented by type_of:
// - Numeric operators take Real and Integer; Integer is promoted to Real where the other operand
//   is Real. `/` and scalar `^` always give Real. Boolean appears only in `and`,
//   `or`, `not`, relations, `==`/`<>` and if-conditions. String supports `+` (concatenation) and
//   relations. Enumerations support relations with the same enumeration.
// - Relations need scalar operands (an error for arrays).
// - `+`, `-`, `.op`: equal sizes elementwise; `.op` also broadcasts a scalar operand; `+`/`-`
//   of a scalar and an array is an error (Modelica 10.6.2 allows it only with `.+`/`.-`).
// - `*`: scalar*array, array*scalar, vector*vector (dot product: scalar), vector*matrix,
//   matrix*vector, matrix*matrix with matching inner size (10.6.4). `/`: array by scalar.
//   `^`: scalar^scalar or square matrix ^ Integer scalar.
// - if-expressions: Boolean scalar conditions; branches of compatible types (Integer/Real mix
//   gives Real) and equal sizes (a size unknown in one branch is taken from the other).
// - Builtins: section 3.7 and 10.3 argument and result rules (see types.cpp for each).
// - User function calls: args in `Function::inputs` order, null or missing = default (an error if
//   the input has none); each argument must be assignable to the input (Integer to Real is fine);
//   a `[:]` input accepts any size; the result is the first output's type (a call in an expression
//   yields its first output); output sizes given by `size(input, k)` or constants are computed.
// Unknown sizes (-1) are compatible with every size; the evaluator checks them later.
#pragma once

#include "lang/expr/evaluate.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::expr {

struct ExprType {
    ScalarType scalar = ScalarType::Real;
    std::int32_t enum_type = -1;     ///< into FlatModel::enums for Enumeration
    std::vector<std::int64_t> dims;  ///< empty for a scalar; -1 = size unknown at compile time
    bool no_value = false;           ///< a statement-like call: assert, terminate, reinit, or a
                                     ///< function without outputs

    bool is_scalar() const { return dims.empty() && !no_value; }
    bool is_numeric() const { return scalar == ScalarType::Real || scalar == ScalarType::Integer; }
    std::size_t ndims() const { return dims.size(); }

    static ExprType real(std::vector<std::int64_t> dims = {});
    static ExprType integer(std::vector<std::int64_t> dims = {});
    static ExprType boolean(std::vector<std::int64_t> dims = {});
    static ExprType string(std::vector<std::int64_t> dims = {});
    static ExprType enumeration(std::int32_t enum_type, std::vector<std::int64_t> dims = {});
    static ExprType none();

    bool operator==(const ExprType& other) const = default;
};

/// `Real`, `Integer[3]`, `Real[2, :]` (an unknown size prints `:`), `E` (qualified enumeration
/// name, needs enums), `Boolean[0]`, `no value`.
std::string to_string(const ExprType& t, const std::vector<flat::EnumType>* enums = nullptr);

/// The type of a constant value.
ExprType type_of_value(const Value& v);

/// What type_of needs from its caller.
class TypeContext {
public:
    virtual ~TypeContext() = default;
    /// The type of flat variable `index` (a scalar in a flat model).
    virtual ExprType variable(std::int32_t index) = 0;
    /// The type of function-local slot `slot` while a function body is checked; nullopt (the
    /// default) makes a Local node an error. FunctionTypeContext provides it from a Function.
    virtual std::optional<ExprType> local(std::int32_t slot) {
        (void)slot;
        return std::nullopt;
    }
    virtual const std::vector<flat::Function>& functions() const = 0;
    virtual const std::vector<flat::EnumType>& enums() const = 0;
    /// For sizes that type_of must know (`zeros(n)`, `fill(x, n)`, `identity(n)`, `linspace`,
    /// `cat(k, ...)`, `size(A, k)`, output sizes of functions): an evaluator used silently
    /// (try_evaluate). Null (the default): only literal constants are folded, others give -1.
    virtual EvalContext* evaluator() { return nullptr; }
};

/// Types the locals of one function from its FunctionVar declarations (dims folded where
/// constant, `:` and input-dependent sizes -1); everything else is delegated to `outer`.
class FunctionTypeContext : public TypeContext {
public:
    FunctionTypeContext(TypeContext& outer, const flat::Function& fn);
    ExprType variable(std::int32_t index) override { return outer_.variable(index); }
    std::optional<ExprType> local(std::int32_t slot) override;
    const std::vector<flat::Function>& functions() const override { return outer_.functions(); }
    const std::vector<flat::EnumType>& enums() const override { return outer_.enums(); }
    EvalContext* evaluator() override { return outer_.evaluator(); }

private:
    TypeContext& outer_;
    std::vector<ExprType> locals_;
};

/// The type of `e`, or nullopt after reporting an S2xx error at the offending sub-expression
/// (one error per failing expression: the innermost failure is reported, its parents stay quiet).
std::optional<ExprType> type_of(const flat::Expr& e, TypeContext& ctx, syntax::Diagnostics& diags);

/// The types of all outputs of user function `index` called with `args` (for `(a, b) = f(x)`);
/// nullopt after an error.
std::optional<std::vector<ExprType>> call_output_types(const flat::Expr& call, TypeContext& ctx,
                                                       syntax::Diagnostics& diags);

/// Can a value of type `from` be assigned/bound to something of type `to` (Integer -> Real
/// promotion, equal enumeration, equal known sizes, -1 matches any size)?
bool assignable(const ExprType& from, const ExprType& to);

/// Checks the statements of a function body (assignment types, Boolean conditions, for ranges)
/// using FunctionTypeContext; reports errors and returns false if any.
bool check_function(const flat::Function& fn, TypeContext& ctx, syntax::Diagnostics& diags);

}  // namespace lbrm::expr
