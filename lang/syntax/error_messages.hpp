// What the parser says when a `must<Rule>` fails: one message per rule, kept apart from the
// grammar (PEGTL's error_message<Rule> convention). The parser appends ", found <token>".
#pragma once

#include "lang/syntax/grammar.hpp"

namespace lbrm::syntax::grammar {

template <typename Rule>
inline constexpr const char* error_message = nullptr;

/// Rules that expect a name: finding a keyword there is reported as such [P006].
template <typename Rule>
inline constexpr bool expects_name = false;

// clang-format off
#define LBRM_MESSAGE(rule, text) template <> inline constexpr const char* error_message<rule> = text
#define LBRM_NAME_RULE(rule) template <> inline constexpr bool expects_name<rule> = true

// A.2.7 expressions
LBRM_MESSAGE(subscript, "expected a subscript (an expression or `:`) after `[`");
LBRM_MESSAGE(subscript_after_comma, "expected a subscript after `,`");
LBRM_MESSAGE(rbracket_subscripts, "expected `,` or `]` in the subscripts");
LBRM_MESSAGE(for_index_range, "expected the range expression after `in`");
LBRM_MESSAGE(for_index_after_comma, "expected another iterator name after `,`");
LBRM_MESSAGE(for_indices, "expected an iterator (`i in 1:n`) after `for`");
LBRM_MESSAGE(reduction_indices, "expected an iterator (`i in 1:n`) after `for`");
LBRM_MESSAGE(comprehension_indices, "expected an iterator (`i in 1:n`) after `for`");
LBRM_MESSAGE(partial_application_name, "expected a function name after `function`");
LBRM_MESSAGE(lparen_partial, "expected `(` after the function name");
LBRM_MESSAGE(rparen_partial, "expected `)` after the named arguments");
LBRM_MESSAGE(named_argument_value, "expected the argument's value after `=`");
LBRM_MESSAGE(named_argument_after_comma, "expected a named argument `name = value` after `,`");
LBRM_MESSAGE(function_argument_after_comma, "expected an argument after `,`");
LBRM_MESSAGE(rparen_call, "expected `,` or `)` in the argument list");
LBRM_MESSAGE(keyword_call_args, "expected `(` after the function name");
LBRM_MESSAGE(expression_after_comma, "expected an expression after `,`");
LBRM_MESSAGE(rparen_expression, "expected `)`");
LBRM_MESSAGE(matrix_row, "expected an expression in the matrix");
LBRM_MESSAGE(rbracket_matrix, "expected `,`, `;` or `]` in the matrix");
LBRM_MESSAGE(rbrace_array, "expected `,` or `}` in the array");
LBRM_MESSAGE(pow_operand, "expected an operand after `^` (write `x^(-1)` for a negative power)");
LBRM_MESSAGE(no_chained_power, "`^` is not associative: write `(a^b)^c` or `a^(b^c)`");
LBRM_MESSAGE(mul_operand,
             "expected an operand after the operator (write `a*(-b)` for a negative factor)");
LBRM_MESSAGE(unary_operand, "expected an operand after the sign");
LBRM_MESSAGE(add_operand,
             "expected an operand after the operator (write `a + (-b)` for a negative term)");
LBRM_MESSAGE(relation_operand, "expected an operand after the relational operator");
LBRM_MESSAGE(no_chained_relation, "relational operators do not chain: write `a < b and b < c`");
LBRM_MESSAGE(not_operand, "expected an operand after `not`");
LBRM_MESSAGE(and_operand, "expected an operand after `and`");
LBRM_MESSAGE(or_operand, "expected an operand after `or`");
LBRM_MESSAGE(range_operand, "expected an expression after `:` in the range");
LBRM_MESSAGE(if_condition, "expected a condition after `if`");
LBRM_MESSAGE(then_expression, "expected `then` in the if-expression");
LBRM_MESSAGE(if_branch, "expected an expression in the if-expression");
LBRM_MESSAGE(else_expression, "expected `else`: an if-expression needs an `else` branch");
LBRM_MESSAGE(expression, "expected an expression");
LBRM_MESSAGE(expression_end, "expected the end of the expression");

// A.2.5 modifications
LBRM_MESSAGE(description_part, "expected a string after `+` in the description");
LBRM_MESSAGE(binding, "expected an expression after `=`");
LBRM_MESSAGE(component_declaration1, "expected a component name in the redeclaration");
LBRM_MESSAGE(replaceable_target,
             "expected a short class definition or a component after `replaceable`");
LBRM_MESSAGE(modification_target, "expected a name to modify after `each` or `final`");
LBRM_MESSAGE(redeclaration_target, "expected a class or component after `redeclare`");
LBRM_MESSAGE(argument_after_comma, "expected a modification after `,`");
LBRM_MESSAGE(rparen_modification, "expected `,` or `)` in the modification");
LBRM_MESSAGE(annotation_modification, "expected `(` after `annotation`");

// A.2.6 equations and statements
LBRM_MESSAGE(semi_after_equation, "expected `;` after the equation");
LBRM_MESSAGE(semi_after_statement, "expected `;` after the statement");
LBRM_MESSAGE(equation_item, "expected an equation");
LBRM_MESSAGE(statement_item, "expected a statement");
LBRM_MESSAGE(condition, "expected a condition");
LBRM_MESSAGE(then_keyword, "expected `then` after the condition");
LBRM_MESSAGE(loop_keyword, "expected `loop` after the iterators");
LBRM_MESSAGE(end_if, "expected `end if;` to close the `if`");
LBRM_MESSAGE(end_for, "expected `end for;` to close the `for`");
LBRM_MESSAGE(end_when, "expected `end when;` to close the `when`");
LBRM_MESSAGE(end_while, "expected `end while;` to close the `while`");
LBRM_MESSAGE(connect_lparen, "expected `(` after `connect`");
LBRM_MESSAGE(connector_reference, "expected a connector reference in `connect`");
LBRM_MESSAGE(connect_comma, "expected `,` between the connectors of `connect`");
LBRM_MESSAGE(connect_rparen, "expected `)` after the connectors of `connect`");
LBRM_MESSAGE(equation_rhs, "expected an expression after `=`");
LBRM_MESSAGE(assignment_rhs, "expected an expression after `:=`");
LBRM_MESSAGE(assign_or_call, "expected `:=` or a call after the name in the statement");
LBRM_MESSAGE(tuple_assign, "expected `:=` after the output list `(...)`");
LBRM_MESSAGE(tuple_call_name, "expected a function call after `:=`");
LBRM_MESSAGE(tuple_call_args, "expected `(` after the function name");

// A.2.2-A.2.4 classes and elements
LBRM_MESSAGE(condition_expression, "expected the condition after `if` in the declaration");
LBRM_MESSAGE(component_declaration_first, "expected a component name after the type");
LBRM_MESSAGE(component_declaration_after_comma, "expected another component name after `,`");
LBRM_MESSAGE(constraining_type, "expected a class name after `constrainedby`");
LBRM_MESSAGE(break_target, "expected a name or `connect(...)` after `break`");
LBRM_MESSAGE(argument_or_inheritance_after_comma, "expected a modification after `,`");
LBRM_MESSAGE(extends_base, "expected a class name after `extends`");
LBRM_MESSAGE(import_name_after_comma, "expected a name after `,` in the import list");
LBRM_MESSAGE(rbrace_import, "expected `,` or `}` in the import list");
LBRM_MESSAGE(import_list, "expected a name in `{...}`");
LBRM_MESSAGE(import_path, "expected the imported name after `=`");
LBRM_MESSAGE(import_body, "expected a name after `import`");
LBRM_MESSAGE(rparen, "expected `)`");
LBRM_MESSAGE(semi_after_external, "expected `;` after the external clause");
LBRM_MESSAGE(semi_after_annotation, "expected `;` after the class annotation");
LBRM_MESSAGE(semi_after_element, "expected `;` after the declaration");
LBRM_MESSAGE(composition_item, "expected a declaration, a section (`equation`, `algorithm`, "
                                "`public`, `protected`) or `end`");
LBRM_MESSAGE(extends_class_name, "expected the name of the class to extend after `extends`");
LBRM_MESSAGE(short_base, "expected a class name after `=`");
LBRM_MESSAGE(enumeration_literal_after_comma, "expected an enumeration literal after `,`");
LBRM_MESSAGE(enumeration_lparen, "expected `(` after `enumeration`");
LBRM_MESSAGE(rparen_enumeration, "expected `,` or `)` in the enumeration");
LBRM_MESSAGE(der_lparen, "expected `(` after `der`");
LBRM_MESSAGE(der_function, "expected a function name in `der(...)`");
LBRM_MESSAGE(der_comma, "expected `,` after the function name in `der(...)`");
LBRM_MESSAGE(der_variable, "expected an input variable name in `der(...)`");
LBRM_MESSAGE(der_rparen, "expected `)` after `der(...`");
LBRM_MESSAGE(equals, "expected `=` in the short class definition");
LBRM_MESSAGE(short_class_body, "expected a class name, `enumeration(...)` or `der(...)` after `=`");
LBRM_MESSAGE(class_specifier_expected, "expected a class name");
LBRM_MESSAGE(semi_after_within, "expected `;` after the `within` clause");
LBRM_MESSAGE(top_level_item, "expected a class definition (`model`, `package`, `function`, ...)");
LBRM_MESSAGE(semi_after_class, "expected `;` after the end of the class");

LBRM_NAME_RULE(component_declaration_first);
LBRM_NAME_RULE(component_declaration_after_comma);
LBRM_NAME_RULE(component_declaration1);
LBRM_NAME_RULE(for_indices);
LBRM_NAME_RULE(reduction_indices);
LBRM_NAME_RULE(comprehension_indices);
LBRM_NAME_RULE(for_index_after_comma);
LBRM_NAME_RULE(extends_class_name);
LBRM_NAME_RULE(class_specifier_expected);
LBRM_NAME_RULE(der_variable);
LBRM_NAME_RULE(import_name_after_comma);
LBRM_NAME_RULE(import_list);
LBRM_NAME_RULE(import_body);
LBRM_NAME_RULE(import_path);
LBRM_NAME_RULE(break_target);
LBRM_NAME_RULE(modification_target);
LBRM_NAME_RULE(extends_base);
LBRM_NAME_RULE(short_base);

#undef LBRM_MESSAGE
#undef LBRM_NAME_RULE
// clang-format on

}  // namespace lbrm::syntax::grammar
