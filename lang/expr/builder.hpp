// Building flat expressions (flat_model.hpp) in one line each: for tests, for the flattener when
// it translates AST expressions, and for scalarization when it rewrites array expressions.
//
// Every builder returns a fresh immutable node (flat::ExprPtr); sub-expressions are shared, never
// copied. The span defaults to "no location"; pass the source span where there is one, since
// diagnostics point at it.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/flatten/flat_model.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lbrm::expr {

using flat::ExprPtr;

ExprPtr constant(Value v, syntax::Span span = {});
ExprPtr real(double x, syntax::Span span = {});
ExprPtr integer(std::int64_t x, syntax::Span span = {});
ExprPtr boolean(bool x, syntax::Span span = {});
ExprPtr string(std::string s, syntax::Span span = {});
ExprPtr enumeration(std::int32_t enum_type, std::int64_t index, syntax::Span span = {});
ExprPtr var(std::int32_t index, syntax::Span span = {});
ExprPtr local(std::int32_t slot, syntax::Span span = {});
ExprPtr iterator(std::int32_t slot, syntax::Span span = {});
ExprPtr time_var(syntax::Span span = {});
ExprPtr unary(flat::Op op, ExprPtr a, syntax::Span span = {});
ExprPtr binary(flat::Op op, ExprPtr a, ExprPtr b, syntax::Span span = {});
/// `if c1 then t1 elseif c2 then t2 ... else e`: parts = {c1, t1, c2, t2, ..., e}.
ExprPtr if_expr(std::vector<ExprPtr> parts, syntax::Span span = {});
ExprPtr call(flat::Builtin b, std::vector<ExprPtr> args, syntax::Span span = {});
/// A call of user function `function_index` (into FlatModel::functions); args positional, null =
/// default.
ExprPtr call_user(std::int32_t function_index, std::vector<ExprPtr> args, syntax::Span span = {});
ExprPtr array(std::vector<ExprPtr> elements, syntax::Span span = {});
/// `a[subs...]`; use colon() for `:`.
ExprPtr index(ExprPtr a, std::vector<ExprPtr> subscripts, syntax::Span span = {});
ExprPtr colon(syntax::Span span = {});
/// `start:stop` (step null) or `start:step:stop`.
ExprPtr range(ExprPtr start, ExprPtr step, ExprPtr stop, syntax::Span span = {});
/// Reduction or comprehension (`b` = Sum, Product, Min, Max or ArrayCtor) of `body` over
/// iterators at slots first_slot, first_slot + 1, ... ranging over `ranges`.
ExprPtr reduction(flat::Builtin b, ExprPtr body, std::int32_t first_slot,
                  std::vector<ExprPtr> ranges, syntax::Span span = {});
/// `(a, , b)` as the target of a multi-output call; null entries are skipped outputs.
ExprPtr tuple(std::vector<ExprPtr> elements, syntax::Span span = {});

/// A copy of `e` with the same kind and fields but other args (for rewriting passes).
ExprPtr with_args(const flat::Expr& e, std::vector<ExprPtr> args);

/// `e` with Iterator slot `slot` replaced by the constant `value` (nodes not containing it are
/// shared). Used to unroll for-equations and constant reductions.
ExprPtr substitute_iterator(const ExprPtr& e, std::int32_t slot, const Value& value);

/// `e` with every Var node replaced by `replace(index, span)` when it returns non-null.
ExprPtr substitute_vars(const ExprPtr& e,
                        const std::function<ExprPtr(std::int32_t, syntax::Span)>& replace);

/// The constant value of `e` if it is a Constant node, else null.
const Value* constant_value(const flat::Expr& e);

/// Structural equality (kinds, fields, values, args; spans ignored).
bool same_expr(const flat::Expr& a, const flat::Expr& b);

}  // namespace lbrm::expr
