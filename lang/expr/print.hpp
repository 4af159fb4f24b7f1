// Printing flat expressions and function statements as Modelica-like text, with the fewest
// parentheses that keep the tree (the golden format of `lbrm flatten`).
//
// Precedence follows the Modelica 3.6 grammar (appendix A.2.7), lowest first:
//   if-expression < range `:` < `or` < `and` < `not` < relations < `+ -` (and unary `-`)
//   < `* / .* ./` < `^ .^` < primary (names, literals, calls, `{...}`, `(...)`).
// Binary operators are left-associative, so a right operand of equal precedence is parenthesized
// (`a - (b - c)`); relations and `^` are not associative in Modelica, so an operand of equal
// precedence is parenthesized on both sides (`(a ^ b) ^ c`). A unary minus as the left operand
// of `*` or `/` is printed bare (`-k * x`): `(-a) * b` and `-(a * b)` are the same number, and this
// is how such an expression is normally written. Negative constants print like a unary minus.
// Nested if-expressions are parenthesized except in the else branch; an if-expression as an
// operand is always parenthesized.
//
// Names come from a NameContext, so this file knows nothing of the flat model's tables.
#pragma once

#include "lang/flatten/flat_model.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace lbrm::expr {

class NameContext {
public:
    virtual ~NameContext() = default;
    /// Flat variable `index`: `a.b[2]`.
    virtual std::string variable_name(std::int32_t index) const = 0;
    /// User function `index`: its qualified name. Default `f<index>`.
    virtual std::string function_name(std::int32_t index) const;
    /// Function-local slot. Default `l<slot>`.
    virtual std::string local_name(std::int32_t slot) const;
    /// Iterator slot of a reduction or for-loop. Default `i<slot>` (`i`, `j`, ... would collide).
    virtual std::string iterator_name(std::int32_t slot) const;
    /// Enumerations, for printing literals `E.a`; default none.
    virtual const std::vector<flat::EnumType>* enum_types() const { return nullptr; }
};

/// Names from a FlatModel (variables, functions, enums); locals named from `fn` when given.
class FlatNames : public NameContext {
public:
    explicit FlatNames(const flat::FlatModel& model, const flat::Function* fn = nullptr)
        : model_(model), fn_(fn) {}
    std::string variable_name(std::int32_t index) const override;
    std::string function_name(std::int32_t index) const override;
    std::string local_name(std::int32_t slot) const override;
    const std::vector<flat::EnumType>* enum_types() const override { return &model_.enums; }

private:
    const flat::FlatModel& model_;
    const flat::Function* fn_;
};

std::string to_string(const flat::Expr& e, const NameContext& names);
/// Modelica spelling of an operator: `+`, `.*`, `<>`, `and`, `not`, ...
const char* op_text(flat::Op op);

/// Prints statements, one per line, each indented by `indent` spaces (nested bodies by 2 more):
/// `y := x * 2;`, `for i in 1:n loop ... end for;`, `if ... then ... elseif ... else ... end if;`.
void print_statements(std::ostream& out, const std::vector<flat::Statement>& body,
                      const NameContext& names, int indent);

/// A whole function in Modelica form (inputs, outputs, protected, algorithm), for print_flat.
void print_function(std::ostream& out, const flat::Function& fn, const NameContext& names,
                    int indent);

}  // namespace lbrm::expr
