// Which grammar rules build AST values, and with which function.
//
// A node rule's builder runs when the rule succeeds. It sees the values its sub-rules pushed
// (`st.values[mark..]`, in source order), removes them and pushes the value of the node; `span`
// covers the rule's text from its first to its last token. Rules not listed here are
// transparent: their sub-rules' values stay on the stack for the enclosing node.
//
// The build functions live in build_expr.cpp (A.2.7), build_modification.cpp (A.2.5),
// build_equation.cpp (A.2.6) and build_class.cpp (A.2.2-A.2.4).
#pragma once

#include "lang/syntax/grammar.hpp"

namespace lbrm::syntax::detail {

template <typename Rule>
struct builder {
    static constexpr bool node = false;
};

using BuildFn = void (*)(ParseState& st, std::size_t mark, Span span);

template <detail::Kw K, typename R>
struct builder<grammar::flag<K, R>> {
    static constexpr bool node = true;
    static void build(ParseState& st, std::size_t mark, Span span) {
        st.truncate(mark);
        st.push(Flag{K, span});
    }
};

#define LBRM_NODES(X)                                                                          \
    /* A.2.7 expressions */                                                                    \
    X(add_operator, build_operator)                                                            \
    X(mul_operator, build_operator)                                                            \
    X(pow_operator, build_operator)                                                            \
    X(relational_operator, build_operator)                                                     \
    X(and_operator, build_operator)                                                            \
    X(or_operator, build_operator)                                                             \
    X(not_operator, build_operator)                                                            \
    X(type_specifier, build_type_specifier)                                                    \
    X(import_path, build_type_specifier)                                                       \
    X(component_reference, build_component_reference)                                          \
    X(subscript_colon, build_subscript_colon)                                                  \
    X(array_subscripts, build_array_subscripts)                                                \
    X(for_index, build_for_index)                                                              \
    X(for_indices, build_for_indices)                                                          \
    X(named_argument, build_named_argument)                                                    \
    X(function_partial_application, build_partial_application)                                 \
    X(function_call_args, build_function_call_args)                                            \
    X(output_comma, build_output_comma)                                                        \
    X(output_expression_list, build_output_expression_list)                                    \
    X(expression_list, build_expression_list)                                                  \
    X(primary_string, build_primary_string)                                                    \
    X(primary_false, build_primary_false)                                                      \
    X(primary_true, build_primary_true)                                                        \
    X(function_name_keyword, build_function_name_keyword)                                      \
    X(primary_call_or_ref, build_primary_call_or_ref)                                          \
    X(primary_parenthesized, build_primary_parenthesized)                                      \
    X(primary_matrix, build_primary_matrix)                                                    \
    X(primary_array, build_primary_array)                                                      \
    X(primary_end, build_primary_end)                                                          \
    X(factor, build_binary_chain)                                                              \
    X(term, build_binary_chain)                                                                \
    X(arithmetic_expression, build_binary_chain)                                               \
    X(relation, build_binary_chain)                                                            \
    X(logical_factor, build_logical_factor)                                                    \
    X(logical_term, build_binary_chain)                                                        \
    X(logical_expression, build_binary_chain)                                                  \
    X(simple_expression, build_simple_expression)                                              \
    X(if_expression, build_if_expression)                                                      \
    /* A.2.5 modifications */                                                                  \
    X(description_string, build_description_string)                                           \
    X(description, build_description)                                                          \
    X(break_value, build_break_value)                                                          \
    X(modification, build_modification)                                                        \
    X(component_declaration1, build_component_declaration)                                     \
    X(component_declaration, build_component_declaration)                                      \
    X(component_clause1, build_component_clause)                                               \
    X(component_clause, build_component_clause)                                                \
    X(element_replaceable, build_element_replaceable)                                          \
    X(element_modification_or_replaceable, build_element_modification_or_replaceable)          \
    X(element_redeclaration, build_element_redeclaration)                                      \
    X(class_modification, build_class_modification)                                            \
    X(class_or_inheritance_modification, build_class_modification)                             \
    X(annotation_clause, build_annotation_clause)                                              \
    X(inheritance_modification, build_inheritance_modification)                                \
    X(constraining_clause, build_constraining_clause)                                          \
    /* A.2.6 equations and statements */                                                      \
    X(equation_list, build_equation_list)                                                      \
    X(statement_list, build_statement_list)                                                    \
    X(section_equation_list, build_equation_list)                                              \
    X(section_statement_list, build_statement_list)                                            \
    X(if_equation, build_if_equation)                                                          \
    X(for_equation, build_for_equation)                                                        \
    X(when_equation, build_when_equation)                                                      \
    X(connect_equation, build_connect_equation)                                                \
    X(simple_equation, build_simple_equation)                                                  \
    X(some_equation, build_some_equation)                                                      \
    X(if_statement, build_if_statement)                                                        \
    X(for_statement, build_for_statement)                                                      \
    X(while_statement, build_while_statement)                                                  \
    X(when_statement, build_when_statement)                                                    \
    X(assignment_statement, build_assignment_statement)                                        \
    X(tuple_assignment_statement, build_tuple_assignment_statement)                            \
    X(break_statement, build_break_statement)                                                  \
    X(return_statement, build_return_statement)                                                \
    X(statement, build_statement)                                                              \
    X(equation_section, build_equation_section)                                                \
    X(algorithm_section, build_algorithm_section)                                              \
    /* A.2.2-A.2.4 classes and elements */                                                     \
    X(class_prefixes, build_class_prefixes)                                                    \
    X(long_class_specifier, build_long_class_specifier)                                        \
    X(long_class_specifier_extends, build_long_class_specifier)                                \
    X(short_class_specifier, build_short_class_specifier)                                      \
    X(enumeration_literal, build_enumeration_literal)                                          \
    X(enumeration_specifier, build_enumeration_specifier)                                      \
    X(der_class_specifier, build_der_class_specifier)                                          \
    X(class_definition, build_class_definition)                                                \
    X(short_class_definition, build_class_definition)                                          \
    X(element, build_element)                                                                  \
    X(extends_clause, build_extends_clause)                                                    \
    X(import_alias, build_import_alias)                                                        \
    X(import_wildcard, build_import_wildcard)                                                  \
    X(import_list, build_import_list)                                                          \
    X(import_clause, build_import_clause)                                                      \
    X(external_clause, build_external_clause)                                                  \
    X(within_clause, build_within_clause)

#define LBRM_DECLARE_BUILD(rule, fn) void fn(ParseState& st, std::size_t mark, Span span);
LBRM_NODES(LBRM_DECLARE_BUILD)
#undef LBRM_DECLARE_BUILD

#define LBRM_NODE_BUILDER(rule, fn)                                                           \
    template <>                                                                                \
    struct builder<grammar::rule> {                                                            \
        static constexpr bool node = true;                                                     \
        static void build(ParseState& st, std::size_t mark, Span span) { fn(st, mark, span); } \
    };
LBRM_NODES(LBRM_NODE_BUILDER)
#undef LBRM_NODE_BUILDER

// ---- helpers shared by the build_*.cpp files

/// The values a node's sub-rules pushed.
struct Children {
    ParseState& st;
    std::size_t mark;
    std::size_t size() const { return st.values.size() - mark; }
    Value& operator[](std::size_t i) { return st.values[mark + i]; }
    template <typename T> T* get(std::size_t i) { return std::get_if<T>(&(*this)[i]); }
    template <typename T> bool is(std::size_t i) { return std::holds_alternative<T>((*this)[i]); }
    template <typename T> T* first() {
        for (std::size_t i = 0; i < size(); ++i)
            if (T* p = get<T>(i)) return p;
        return nullptr;
    }
    bool has_flag(Kw kw) {
        for (std::size_t i = 0; i < size(); ++i)
            if (Flag* f = get<Flag>(i); f && f->kw == kw) return true;
        return false;
    }
};

inline ast::ExprPtr make_expr(ast::Expr&& e) {
    return std::make_shared<const ast::Expr>(std::move(e));
}

}  // namespace lbrm::syntax::detail
