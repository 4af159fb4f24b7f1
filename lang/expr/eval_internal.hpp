// The evaluator's state, shared by its three files: evaluate.cpp (expressions and operators),
// builtins.cpp (built-in functions) and interpret.cpp (user functions and statements).
// Private to lang/expr.
#pragma once

#include "lang/expr/evaluate.hpp"

#include <string>
#include <unordered_map>

namespace lbrm::expr::detail {

using flat::Expr;
using flat::ExprKind;
using syntax::Span;

// 128-bit integers for size products that must not overflow before they are checked
__extension__ typedef __int128 Int128;

/// One activation of a user function.
struct Frame {
    const flat::Function* fn = nullptr;
    std::vector<std::optional<Value>> locals;
};

enum class Flow { Normal, Break, Return, Error };

class Evaluator {
public:
    Evaluator(EvalContext& ctx, syntax::Diagnostics* diags, const EvalLimits& limits)
        : ctx_(ctx), diags_(diags), limits_(limits) {}

    std::optional<Value> eval(const Expr& e);
    std::optional<Value> eval(const flat::ExprPtr& e, Span where);

    /// Calls user function `index`; args[k] null = default of input k.
    std::optional<std::vector<Value>> call(std::int32_t index,
                                           std::vector<std::optional<Value>> args, Span site);

    // -- pieces, in evaluate.cpp
    std::optional<Value> unary(const Expr& e);
    std::optional<Value> binary(const Expr& e);
    std::optional<Value> binary_values(flat::Op op, const Value& a, const Value& b, Span span);
    std::optional<Value> scalar_binary(flat::Op op, const Value& a, const Value& b, Span span);
    std::optional<Value> matrix_product(const Value& a, const Value& b, Span span);
    std::optional<Value> index(const Expr& e);
    std::optional<Value> range(const Expr& e);
    std::optional<Value> array(const Expr& e);
    std::optional<Value> array_of(const std::vector<Value>& elems, Span span);
    std::optional<Value> reduction(const Expr& e);
    std::optional<Value> if_expr(const Expr& e);
    std::optional<std::vector<std::int64_t>> shape(const Expr& e);

    // -- builtins.cpp
    std::optional<Value> builtin(const Expr& e);

    // -- interpret.cpp
    Flow exec(const std::vector<flat::Statement>& body);
    Flow exec(const flat::Statement& s);
    bool assign(const Expr& lhs, const Value& v, Span span);

    // -- helpers
    void error(const char* code, Span span, std::string message);
    void warning(const char* code, Span span, std::string message);
    bool check_elements(std::int64_t n, Span span);
    bool count_iteration(Span span);
    std::optional<std::int64_t> checked(bool overflow, std::int64_t r, Span span);
    std::optional<Value> finite(double x, Span span, const char* what);
    std::string describe(const Value& v) const { return to_string(v, &ctx_.enums()); }
    std::string type_text(const Value& v) const;

    EvalContext& ctx_;
    syntax::Diagnostics* diags_;
    const EvalLimits& limits_;
    Frame* frame_ = nullptr;
    std::size_t depth_ = 0;
    Span root_site_;  // the outermost call of the current evaluation
    std::int64_t iterations_ = 0;
    std::unordered_map<std::int32_t, Value> iterators_;
};

/// Row-major strides of a shape.
std::vector<std::int64_t> strides(const std::vector<std::int64_t>& dims);

}  // namespace lbrm::expr::detail
