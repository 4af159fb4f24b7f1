// Forward-mode differentiation of the flat expressions of one function body (internal to
// function_derivative.cpp).
//
// Works on flat::Expr as the function holds them: array-valued, with Modelica's operator meaning
// (`*` of matrices is the matrix product). Each local slot may have a companion slot holding its
// derivative; d(Local v) is Local companion(v), or zero when v has none (Integer, Boolean,
// loop iterators). A derivative is an expression or null, null meaning "identically zero": zero
// terms are dropped as they arise, and a zero is written out (a Real zero of the primal's shape,
// `zero_like`) only where an expression needs one, e.g. one branch of an if-expression.
//
// Rules: sums and differences; the product rule for `*` and `.*` (bilinear, so it holds for
// matrix and dot products alike); the quotient rule for `/` and `./`; `a ^ b` with constant and
// variable exponents, `A ^ k` of a square matrix by the k-term sum A^j dA A^(k-1-j); elementary
// functions elementwise (abs through sign, min/max of two scalars and if-expressions piecewise,
// their condition kept); the linear array builtins (sum, transpose, cat, fill, ...) applied to
// the derivatives; cross and outerProduct bilinear; sum and array reductions over ranges that do
// not vary; calls of user functions through their FunctionDerivative (CallDerivative).
// Not differentiated (a failure with the reason): min/max/product of a whole array, product and
// min/max reductions, ranges with varying Real bounds, and the event operators (der, pre, ...).
//
// Expression trees may be deep (a sum of thousands of terms is a left-nested chain), so the
// traversal uses an explicit stack; derivatives are memoized per node, so a shared subexpression
// is differentiated once.
#pragma once

#include "lang/expr/types.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/symbolic/differentiate.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lbrm::symbolic::detail {

/// The derivative to call for a call of user function f whose arguments with a non-zero
/// derivative are marked in `nonzero`, or nullptr with the reason in `why`.
using CallDerivative = std::function<const FunctionDerivative*(
    std::int32_t f, const std::vector<bool>& nonzero, std::string& why)>;

/// Types of flat expressions of the model, for the shapes of zeros (no evaluator: sizes that are
/// not literal constants stay unknown and are taken with size() at run time).
class ModelTypes : public expr::TypeContext {
public:
    explicit ModelTypes(const flat::FlatModel& model) : model_(model) {}
    expr::ExprType variable(std::int32_t index) override;
    const std::vector<flat::Function>& functions() const override { return model_.functions; }
    const std::vector<flat::EnumType>& enums() const override { return model_.enums; }

private:
    const flat::FlatModel& model_;
};

class ExprDeriver {
public:
    /// `fn` is the derived function being built (its locals complete: the primal locals and the
    /// companions); companion[slot] is the slot of d(slot), or -1.
    ExprDeriver(const flat::FlatModel& model, const flat::Function& fn,
                std::vector<std::int32_t> companion, CallDerivative calls);

    /// d(e) into `out` (null = zero); false when e cannot be differentiated (see why()).
    bool derive(const flat::ExprPtr& e, flat::ExprPtr& out);

    /// The derivative of the user call `call` as a call of its FunctionDerivative with every
    /// argument and argument derivative in place (null when all argument derivatives are
    /// zero); `used` gets the FunctionDerivative (null when all are zero). False with why().
    bool derive_call(const flat::ExprPtr& call, flat::ExprPtr& out,
                     const FunctionDerivative*& used);

    /// A Real zero of e's shape (a literal when the shape is known, else zeros(size(e, 1), ...)),
    /// or null with why() when e's type cannot be found.
    flat::ExprPtr zero_like(const flat::ExprPtr& e);

    /// d(e), or zero_like(e) where d(e) is zero; null with why() on failure.
    flat::ExprPtr derive_or_zero(const flat::ExprPtr& e);

    const std::string& why() const { return why_; }

private:
    bool combine(const flat::ExprPtr& e, flat::ExprPtr& out);
    bool binary_rule(const flat::ExprPtr& e, flat::ExprPtr& out);
    bool builtin_rule(const flat::ExprPtr& e, flat::ExprPtr& out);
    /// Children whose derivative `combine` reads.
    void needed_args(const flat::Expr& e, std::vector<std::size_t>& out) const;
    const flat::ExprPtr& d_of(const flat::ExprPtr& e) const;
    /// The type of a primal subexpression (the expr library's type_of, which recurses: it is
    /// asked only for operands whose shape a rule needs), nullopt with why() set.
    std::optional<expr::ExprType> type_of(const flat::ExprPtr& e);
    /// Number of dimensions of e (-1 after a failure, why() set).
    int rank(const flat::ExprPtr& e);
    bool fail(std::string why);

    const flat::FlatModel& model_;
    ModelTypes model_types_;
    expr::FunctionTypeContext types_;
    std::vector<std::int32_t> companion_;
    CallDerivative calls_;
    std::unordered_map<const flat::Expr*, flat::ExprPtr> memo_;
    std::unordered_map<const flat::Expr*, expr::ExprType> type_memo_;
    std::string why_;
};

}  // namespace lbrm::symbolic::detail
