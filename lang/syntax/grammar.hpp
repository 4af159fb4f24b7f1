// The grammar of lbr: Modelica 3.6 appendix A.2, one PEGTL rule per production.
//
// Rules are named after the productions (hyphens become underscores) and cite them. Where a
// production is written recursively in the specification (`function-arguments-non-first`,
// `named-arguments`, `array-arguments-non-first`), the rule is the equivalent iteration, so a call
// with 100,000 arguments does not recurse 100,000 levels. Where PEG ordered choice would need
// unbounded backtracking (`primary`: a call or a reference; `some-equation`: `a = b` or `f(x)`),
// the rule parses the common prefix once and its builder decides.
//
// The grammar only recognizes. The AST is built by the parser's control (parser.cpp, builders in
// build_*.cpp): rules that stand for an AST node are listed in builders.hpp. Whitespace and
// comments are skipped after every token (rule `ws`), so every rule starts at a token.
//
// Some rules are the parser's own, not the specification's:
// - `nest<R...>` counts nesting depth (parentheses, brackets, braces, if-expressions, classes,
//   nested equations and statements) and fails with an error [P013] before recursing past
//   ParseLimits::max_nesting;
// - `recover<Sync, R>` catches a syntax error in R, records it and skips to a synchronization
//   point (`;` at bracket depth 0, or a section keyword), so one file reports several errors;
// - `open_class` and `class_end` track the class whose `end Name;` is awaited.
#pragma once

#include "lang/syntax/parse_state.hpp"

#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze_traits.hpp>

namespace lbrm::syntax::grammar {

namespace pg = tao::pegtl;
using pg::at;
using pg::eof;
using pg::must;
using pg::not_at;
using pg::one;
using pg::opt;
using pg::seq;
using pg::sor;
using pg::star;
using pg::string;

using detail::ParseState;

inline std::uint32_t offset_of(const char* p, const ParseState& st) {
    return static_cast<std::uint32_t>(p - st.text.data());
}

// -------------------------------------------------------------------------------------------
// The parser's own rules (see above). Their match functions are defined in parser.cpp.

/// Whitespace and comments (A.1 "comments" and white space). Always succeeds.
struct ws {
    using rule_t = ws;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// IDENT (A.1); pushes an ast::Name.
struct IDENT {
    using rule_t = IDENT;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// STRING (A.1); pushes a detail::StrTok with the escapes decoded.
struct STRING {
    using rule_t = STRING;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// UNSIGNED-NUMBER (A.1); pushes an Integer or Real literal expression.
struct UNSIGNED_NUMBER {
    using rule_t = UNSIGNED_NUMBER;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// Depth guard around R... (see above).
template <typename... R>
struct nest {
    using rule_t = nest;
    using subs_t = pg::type_list<R...>;
    template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
              template <typename...> class Control, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// Operand { Op Next }: a chain of left-associative binary operators, counting each operator
/// against ParseLimits::max_expression_depth while the rest of the chain is parsed [P013].
template <typename Operand, typename Op, typename Next>
struct chain {
    using rule_t = chain;
    using subs_t = pg::type_list<Operand, Op, Next>;
    template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
              template <typename...> class Control, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// Synchronization points for recover<>.
enum class Sync { TopLevel, Element, Equation };

/// Error recovery around R (see above).
template <Sync S, typename R>
struct recover {
    using rule_t = recover;
    using subs_t = pg::type_list<R>;
    template <pg::apply_mode A, pg::rewind_mode M, template <typename...> class Action,
              template <typename...> class Control, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// Marks the class name just pushed as the class whose `end` is awaited. Consumes nothing.
struct open_class {
    using rule_t = open_class;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// Succeeds without consuming where class_end closed a class that lacked its `end` (so the `;`
/// that would follow it is not reported as missing too).
struct implicit_class_end {
    using rule_t = implicit_class_end;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st) {
        return st.implicit_end_at == offset_of(in.current(), st);
    }
};

/// A `;` missing at the end of a line: reports the error of `Semi` at the token found instead
/// (with a note at the end of the previous token) and succeeds without consuming, so the next
/// line parses as the next item (the usual typo loses nothing). Fails where the next token is on
/// the same line (normal recovery).
template <typename Semi>
struct missing_semi {
    using rule_t = missing_semi;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

/// `end IDENT` closing the innermost open class; reports a missing or mismatched end [P002,
/// P003] and recovers by itself (it never fails).
struct class_end {
    using rule_t = class_end;
    using subs_t = pg::empty_list;
    template <pg::apply_mode, pg::rewind_mode, template <typename...> class,
              template <typename...> class, typename ParseInput>
    static bool match(ParseInput& in, ParseState& st);
};

// clang-format off

// -------------------------------------------------------------------------------------------
// A.1 Lexical tokens: keywords and punctuation, each followed by whitespace

#define LBRM_KEYWORD(word) struct kw_##word : seq<TAO_PEGTL_KEYWORD(#word), ws> {}
LBRM_KEYWORD(algorithm); LBRM_KEYWORD(and); LBRM_KEYWORD(annotation); LBRM_KEYWORD(block);
LBRM_KEYWORD(break); LBRM_KEYWORD(class); LBRM_KEYWORD(connect); LBRM_KEYWORD(connector);
LBRM_KEYWORD(constant); LBRM_KEYWORD(constrainedby); LBRM_KEYWORD(der); LBRM_KEYWORD(discrete);
LBRM_KEYWORD(each); LBRM_KEYWORD(else); LBRM_KEYWORD(elseif); LBRM_KEYWORD(elsewhen);
LBRM_KEYWORD(encapsulated); LBRM_KEYWORD(end); LBRM_KEYWORD(enumeration); LBRM_KEYWORD(equation);
LBRM_KEYWORD(expandable); LBRM_KEYWORD(extends); LBRM_KEYWORD(external); LBRM_KEYWORD(false);
LBRM_KEYWORD(final); LBRM_KEYWORD(flow); LBRM_KEYWORD(for); LBRM_KEYWORD(function);
LBRM_KEYWORD(if); LBRM_KEYWORD(import); LBRM_KEYWORD(impure); LBRM_KEYWORD(in);
LBRM_KEYWORD(initial); LBRM_KEYWORD(inner); LBRM_KEYWORD(input); LBRM_KEYWORD(loop);
LBRM_KEYWORD(model); LBRM_KEYWORD(not); LBRM_KEYWORD(operator); LBRM_KEYWORD(or);
LBRM_KEYWORD(outer); LBRM_KEYWORD(output); LBRM_KEYWORD(package); LBRM_KEYWORD(parameter);
LBRM_KEYWORD(partial); LBRM_KEYWORD(protected); LBRM_KEYWORD(public); LBRM_KEYWORD(pure);
LBRM_KEYWORD(record); LBRM_KEYWORD(redeclare); LBRM_KEYWORD(replaceable); LBRM_KEYWORD(return);
LBRM_KEYWORD(stream); LBRM_KEYWORD(then); LBRM_KEYWORD(true); LBRM_KEYWORD(type);
LBRM_KEYWORD(when); LBRM_KEYWORD(while); LBRM_KEYWORD(within);
#undef LBRM_KEYWORD

struct semi : seq<one<';'>, ws> {};
struct comma : seq<one<','>, ws> {};
struct lparen : seq<one<'('>, ws> {};
struct rparen : seq<one<')'>, ws> {};
struct lbracket : seq<one<'['>, ws> {};
struct rbracket : seq<one<']'>, ws> {};
struct lbrace : seq<one<'{'>, ws> {};
struct rbrace : seq<one<'}'>, ws> {};
struct equals : seq<one<'='>, not_at<one<'='>>, ws> {};
struct assign : seq<string<':', '='>, ws> {};
struct colon : seq<one<':'>, not_at<one<'='>>, ws> {};
struct plus : seq<one<'+'>, ws> {};
/// the `.` between the parts of a name (not the `.` of `.*`, `./`, `.+`, `.-`, `.^`)
struct dot : seq<one<'.'>, not_at<one<'*', '/', '+', '-', '^'>>, ws> {};
struct star_token : seq<one<'*'>, ws> {};

// A.2.7 "add-operator", "mul-operator", "relational-operator" and the others; each node pushes
// the operator it read.
struct add_operator : seq<sor<string<'.', '+'>, string<'.', '-'>, one<'+'>, one<'-'>>, ws> {};
struct unary_operator : seq<add_operator> {};
struct mul_operator : seq<sor<string<'.', '*'>, string<'.', '/'>, one<'*'>, one<'/'>>, ws> {};
struct pow_operator : seq<sor<string<'.', '^'>, one<'^'>>, ws> {};
struct relational_operator
    : seq<sor<string<'<', '='>, string<'<', '>'>, one<'<'>, string<'>', '='>, one<'>'>,
              string<'=', '='>>, ws> {};
struct and_operator : seq<kw_and> {};
struct or_operator : seq<kw_or> {};
struct not_operator : seq<kw_not> {};

/// A keyword or token whose presence a builder needs to see (pushes a detail::Flag).
template <detail::Kw K, typename R> struct flag : R {};
using detail::Kw;

// -------------------------------------------------------------------------------------------
// A.2.7 Expressions

struct expression;
struct function_call_args;
struct for_indices;
struct named_arguments;
struct array_subscripts;

/// the leading `.` of a global name
struct global_dot : seq<one<'.'>, ws, at<sor<pg::alpha, one<'_', '\''>>>> {};
/// name : IDENT { "." IDENT }
struct name : seq<IDENT, star<dot, IDENT>> {};
/// type-specifier : ["."] name
struct type_specifier : seq<opt<flag<Kw::Global, global_dot>>, name> {};
/// component-reference : ["."] IDENT [ array-subscripts ] { "." IDENT [ array-subscripts ] }
struct component_reference
    : seq<opt<flag<Kw::Global, global_dot>>, IDENT, opt<array_subscripts>,
          star<dot, IDENT, opt<array_subscripts>>> {};

/// subscript : ":" | expression
struct subscript_colon : seq<colon> {};
struct subscript : sor<subscript_colon, expression> {};
struct subscript_after_comma : seq<subscript> {};
struct rbracket_subscripts : seq<rbracket> {};
/// array-subscripts : "[" subscript { "," subscript } "]"
struct array_subscripts
    : seq<lbracket, nest<must<subscript>, star<comma, must<subscript_after_comma>>>,
          must<rbracket_subscripts>> {};

/// for-index : IDENT [ in expression ]
struct for_index_name : seq<IDENT> {};
struct for_index_range : seq<expression> {};
struct for_index : seq<for_index_name, opt<kw_in, must<for_index_range>>> {};
struct for_index_after_comma : seq<for_index> {};
/// for-indices : for-index { "," for-index }
struct for_indices : seq<for_index, star<comma, must<for_index_after_comma>>> {};

/// function-partial-application : function type-specifier "(" [ named-arguments ] ")"
struct partial_application_name : seq<type_specifier> {};
struct lparen_partial : seq<lparen> {};
struct rparen_partial : seq<rparen> {};
struct function_partial_application
    : seq<kw_function, must<partial_application_name>, must<lparen_partial>,
          nest<opt<named_arguments>>, must<rparen_partial>> {};
/// function-argument : function-partial-application | expression
struct function_argument : sor<function_partial_application, expression> {};
struct named_argument_value : seq<function_argument> {};
/// named-argument : IDENT "=" function-argument
struct named_argument : seq<IDENT, equals, must<named_argument_value>> {};
struct named_argument_after_comma : seq<named_argument> {};
/// named-arguments : named-argument [ "," named-arguments ]  (as an iteration)
struct named_arguments : seq<named_argument, star<comma, must<named_argument_after_comma>>> {};
/// function-arguments : expression [ "," function-arguments-non-first | for for-indices ]
///                    | function-partial-application [ "," function-arguments-non-first ]
///                    | named-arguments
/// function-arguments-non-first : function-argument [ "," function-arguments-non-first ]
///                              | named-arguments
/// As an iteration over arguments of either kind; the builder rejects a positional argument
/// after a named one [P017] and `for` after anything but a single expression.
struct function_arguments_item : sor<named_argument, function_argument> {};
struct function_argument_after_comma : seq<function_arguments_item> {};
struct reduction_indices : seq<for_indices> {};
struct function_arguments
    : seq<function_arguments_item,
          sor<seq<kw_for, must<reduction_indices>>,
              star<comma, must<function_argument_after_comma>>>> {};
struct rparen_call : seq<rparen> {};
/// function-call-args : "(" [ function-arguments ] ")"
struct function_call_args : seq<lparen, nest<opt<function_arguments>>, must<rparen_call>> {};

/// output-expression-list : [ expression ] { "," [ expression ] }
struct output_comma : seq<comma> {};
struct output_expression_list : seq<opt<expression>, star<output_comma, opt<expression>>> {};
/// expression-list : expression { "," expression }
struct expression_after_comma : seq<expression> {};
struct expression_list : seq<expression, star<comma, must<expression_after_comma>>> {};
struct matrix_row : seq<expression_list> {};
/// array-arguments : expression [ "," array-arguments-non-first | for for-indices ]
/// array-arguments-non-first : expression [ "," array-arguments-non-first ]
struct comprehension_indices : seq<for_indices> {};
struct array_arguments
    : seq<expression, sor<seq<kw_for, must<comprehension_indices>>,
                          star<comma, must<expression_after_comma>>>> {};

/// primary : UNSIGNED-NUMBER | STRING | false | true
///         | ( component-reference | der | initial | pure ) function-call-args
///         | component-reference
///         | "(" output-expression-list ")"
///         | "[" expression-list { ";" expression-list } "]"
///         | "{" array-arguments "}"
///         | end
struct primary_string : seq<STRING> {};
struct primary_false : seq<kw_false> {};
struct primary_true : seq<kw_true> {};
struct function_name_keyword : sor<kw_der, kw_initial, kw_pure> {};
struct keyword_call_args : seq<function_call_args> {};
struct primary_call_or_ref
    : sor<seq<function_name_keyword, must<keyword_call_args>>,
          seq<component_reference, opt<function_call_args>>> {};
struct rparen_expression : seq<rparen> {};
struct primary_parenthesized
    : seq<lparen, nest<output_expression_list>, must<rparen_expression>> {};
struct rbracket_matrix : seq<rbracket> {};
struct primary_matrix
    : seq<lbracket, nest<must<matrix_row>, star<semi, must<matrix_row>>>, must<rbracket_matrix>> {};
struct rbrace_array : seq<rbrace> {};
struct primary_array : seq<lbrace, nest<opt<array_arguments>>, must<rbrace_array>> {};
struct primary_end : seq<kw_end> {};
struct primary
    : sor<UNSIGNED_NUMBER, primary_string, primary_false, primary_true, primary_call_or_ref,
          primary_parenthesized, primary_matrix, primary_array, primary_end> {};

/// factor : primary [ ("^" | ".^") primary ]   (`^` is not associative: `a^b^c` is an error)
struct pow_operand : seq<primary> {};
struct no_chained_power : not_at<pow_operator> {};
struct factor : seq<primary, opt<pow_operator, must<pow_operand>, must<no_chained_power>>> {};
/// term : factor { mul-operator factor }
struct mul_operand : seq<factor> {};
struct term : chain<factor, mul_operator, must<mul_operand>> {};
/// arithmetic-expression : [ add-operator ] term { add-operator term }
struct add_operand : seq<term> {};
struct unary_operand : seq<term> {};
struct signed_term : sor<seq<unary_operator, must<unary_operand>>, term> {};
struct arithmetic_expression : chain<signed_term, add_operator, must<add_operand>> {};
/// relation : arithmetic-expression [ relational-operator arithmetic-expression ]
struct relation_operand : seq<arithmetic_expression> {};
struct no_chained_relation : not_at<relational_operator> {};
struct relation
    : seq<arithmetic_expression,
          opt<relational_operator, must<relation_operand>, must<no_chained_relation>>> {};
/// logical-factor : [ not ] relation
struct not_operand : seq<relation> {};
struct logical_factor : sor<seq<not_operator, must<not_operand>>, relation> {};
/// logical-term : logical-factor { and logical-factor }
struct and_operand : seq<logical_factor> {};
struct logical_term : chain<logical_factor, and_operator, must<and_operand>> {};
/// logical-expression : logical-term { or logical-term }
struct or_operand : seq<logical_term> {};
struct logical_expression : chain<logical_term, or_operator, must<or_operand>> {};
/// simple-expression : logical-expression [ ":" logical-expression [ ":" logical-expression ] ]
struct range_operand : seq<logical_expression> {};
struct simple_expression
    : seq<logical_expression, opt<colon, must<range_operand>, opt<colon, must<range_operand>>>> {};
/// expression : simple-expression
///            | if expression then expression { elseif expression then expression }
///              else expression
struct if_condition : seq<expression> {};
struct then_expression : seq<kw_then> {};
struct if_branch : seq<expression> {};
struct else_expression : seq<kw_else> {};
struct if_expression
    : seq<kw_if, nest<must<if_condition>, must<then_expression>, must<if_branch>,
                      star<kw_elseif, must<if_condition>, must<then_expression>, must<if_branch>>,
                      must<else_expression>, must<if_branch>>> {};
struct expression : sor<if_expression, simple_expression> {};

// -------------------------------------------------------------------------------------------
// A.2.5 Modification

struct class_modification;
struct annotation_clause;
struct short_class_definition;
struct constraining_clause;
struct type_prefix;
struct declaration;

/// description-string : [ STRING { "+" STRING } ]
struct description_part : seq<STRING> {};
struct description_string : opt<STRING, star<plus, must<description_part>>> {};
/// description : description-string [ annotation-clause ]
struct description : seq<description_string, opt<annotation_clause>> {};

/// modification-expression : expression | break
struct break_value : seq<kw_break> {};
struct modification_expression : sor<break_value, expression> {};
struct binding : seq<modification_expression> {};
/// modification : class-modification [ "=" modification-expression ]
///              | "=" modification-expression
///              | ":=" modification-expression
struct modification
    : sor<seq<class_modification, opt<equals, must<binding>>>,
          seq<equals, must<binding>>,
          seq<flag<Kw::Assign, assign>, must<binding>>> {};
/// component-declaration1 : declaration description
struct component_declaration1 : seq<declaration, description> {};
/// component-clause1 : type-prefix type-specifier component-declaration1
struct component_clause1 : seq<type_prefix, type_specifier, must<component_declaration1>> {};
/// element-replaceable : replaceable ( short-class-definition | component-clause1 )
///                       [ constraining-clause ]
struct replaceable_target : sor<short_class_definition, component_clause1> {};
struct element_replaceable
    : seq<kw_replaceable, must<replaceable_target>, opt<constraining_clause>> {};
/// element-modification : name [ modification ] description-string
struct element_modification : seq<name, opt<modification>, description_string> {};
/// element-modification-or-replaceable : [ each ] [ final ]
///                                       ( element-modification | element-replaceable )
struct modification_target : sor<element_replaceable, element_modification> {};
struct element_modification_or_replaceable
    : seq<opt<flag<Kw::Each, kw_each>>, opt<flag<Kw::Final, kw_final>>,
          must<modification_target>> {};
/// element-redeclaration : redeclare [ each ] [ final ]
///                         ( short-class-definition | component-clause1 | element-replaceable )
struct redeclaration_target
    : sor<short_class_definition, component_clause1, element_replaceable> {};
struct element_redeclaration
    : seq<kw_redeclare, opt<flag<Kw::Each, kw_each>>, opt<flag<Kw::Final, kw_final>>,
          must<redeclaration_target>> {};
/// argument : element-modification-or-replaceable | element-redeclaration
struct argument : sor<element_redeclaration, element_modification_or_replaceable> {};
struct argument_after_comma : seq<argument> {};
/// argument-list : argument { "," argument }
struct argument_list : seq<argument, star<comma, must<argument_after_comma>>> {};
struct rparen_modification : seq<rparen> {};
/// class-modification : "(" [ argument-list ] ")"
struct class_modification : seq<lparen, nest<opt<argument_list>>, must<rparen_modification>> {};
/// annotation-clause : annotation class-modification
struct annotation_modification : seq<class_modification> {};
struct annotation_clause : seq<kw_annotation, must<annotation_modification>> {};

// -------------------------------------------------------------------------------------------
// A.2.6 Equations

struct some_equation;
struct statement;
struct semi_after_equation : sor<semi, missing_semi<semi_after_equation>> {};
struct semi_after_statement : sor<semi, missing_semi<semi_after_statement>> {};
/// where the equations or statements of a section end (checked before each item); a stray
/// `end if` or `else` is not an end but an error in the section
struct block_keyword : sor<kw_if, kw_for, kw_when, kw_while> {};
struct section_end
    : sor<seq<kw_end, not_at<block_keyword>>, kw_equation, kw_algorithm, kw_public, kw_protected,
          seq<kw_initial, sor<kw_equation, kw_algorithm>>, kw_external, kw_annotation, eof> {};
/// where the equations or statements of an if, for, when or while block end
struct block_end : sor<kw_end, kw_else, kw_elseif, kw_elsewhen, section_end> {};
struct equation_item : seq<not_at<kw_end>, some_equation, must<semi_after_equation>> {};
struct statement_item : seq<not_at<kw_end>, statement, must<semi_after_statement>> {};
/// { some-equation ";" }
struct equation_list : star<not_at<block_end>, recover<Sync::Equation, must<equation_item>>> {};
struct section_equation_list
    : star<not_at<section_end>, recover<Sync::Equation, must<equation_item>>> {};
/// { statement ";" }
struct statement_list
    : star<not_at<block_end>, recover<Sync::Equation, must<statement_item>>> {};
struct section_statement_list
    : star<not_at<section_end>, recover<Sync::Equation, must<statement_item>>> {};

struct then_keyword : seq<kw_then> {};
struct loop_keyword : seq<kw_loop> {};
struct condition : seq<expression> {};
struct else_branch : seq<flag<Kw::Else, kw_else>> {};
struct end_if : seq<kw_end, kw_if> {};
struct end_for : seq<kw_end, kw_for> {};
struct end_when : seq<kw_end, kw_when> {};
struct end_while : seq<kw_end, kw_while> {};

/// if-equation : if expression then { some-equation ";" }
///               { elseif expression then { some-equation ";" } }
///               [ else { some-equation ";" } ] end if
struct if_equation
    : seq<kw_if, nest<must<condition>, must<then_keyword>, equation_list,
                      star<kw_elseif, must<condition>, must<then_keyword>, equation_list>,
                      opt<else_branch, equation_list>, must<end_if>>> {};
/// for-equation : for for-indices loop { some-equation ";" } end for
struct for_equation
    : seq<kw_for, nest<must<for_indices>, must<loop_keyword>, equation_list, must<end_for>>> {};
/// when-equation : when expression then { some-equation ";" }
///                 { elsewhen expression then { some-equation ";" } } end when
struct when_equation
    : seq<kw_when, nest<must<condition>, must<then_keyword>, equation_list,
                        star<kw_elsewhen, must<condition>, must<then_keyword>, equation_list>,
                        must<end_when>>> {};
/// connect-equation : connect "(" component-reference "," component-reference ")"
struct connect_lparen : seq<lparen> {};
struct connect_comma : seq<comma> {};
struct connect_rparen : seq<rparen> {};
struct connector_reference : seq<component_reference> {};
struct connect_equation
    : seq<kw_connect, must<connect_lparen>, must<connector_reference>, must<connect_comma>,
          must<connector_reference>, must<connect_rparen>> {};
/// simple-expression "=" expression | component-reference function-call-args
struct equation_rhs : seq<expression> {};
struct simple_equation : seq<simple_expression, opt<equals, must<equation_rhs>>> {};
/// some-equation : ( simple-expression "=" expression | if-equation | for-equation
///                 | connect-equation | when-equation
///                 | component-reference function-call-args ) description
struct some_equation
    : seq<sor<if_equation, for_equation, connect_equation, when_equation, simple_equation>,
          description> {};

/// if-statement, for-statement, while-statement, when-statement: as the equations
struct if_statement
    : seq<kw_if, nest<must<condition>, must<then_keyword>, statement_list,
                      star<kw_elseif, must<condition>, must<then_keyword>, statement_list>,
                      opt<else_branch, statement_list>, must<end_if>>> {};
struct for_statement
    : seq<kw_for, nest<must<for_indices>, must<loop_keyword>, statement_list, must<end_for>>> {};
struct while_statement
    : seq<kw_while, nest<must<condition>, must<loop_keyword>, statement_list, must<end_while>>> {};
struct when_statement
    : seq<kw_when, nest<must<condition>, must<then_keyword>, statement_list,
                        star<kw_elsewhen, must<condition>, must<then_keyword>, statement_list>,
                        must<end_when>>> {};
struct assignment_rhs : seq<expression> {};
struct assign_or_call : sor<seq<assign, must<assignment_rhs>>, function_call_args> {};
struct assignment_statement : seq<component_reference, must<assign_or_call>> {};
struct tuple_assign : seq<assign> {};
struct tuple_call_name : seq<component_reference> {};
struct tuple_call_args : seq<function_call_args> {};
struct tuple_assignment_statement
    : seq<lparen, nest<output_expression_list>, must<rparen_expression>, must<tuple_assign>,
          must<tuple_call_name>, must<tuple_call_args>> {};
struct break_statement : seq<kw_break> {};
struct return_statement : seq<kw_return> {};
/// statement : ( component-reference ( ":=" expression | function-call-args )
///             | "(" output-expression-list ")" ":=" component-reference function-call-args
///             | break | return | if-statement | for-statement | while-statement
///             | when-statement ) description
struct statement
    : seq<sor<break_statement, return_statement, if_statement, for_statement, while_statement,
              when_statement, tuple_assignment_statement, assignment_statement>,
          description> {};

/// equation-section : [ initial ] equation { some-equation ";" }
struct equation_section
    : seq<opt<flag<Kw::Initial, kw_initial>>, kw_equation, section_equation_list> {};
/// algorithm-section : [ initial ] algorithm { statement ";" }
struct algorithm_section
    : seq<opt<flag<Kw::Initial, kw_initial>>, kw_algorithm, section_statement_list> {};

// -------------------------------------------------------------------------------------------
// A.2.3 and A.2.4 Component clauses and extends

/// type-prefix : [ flow | stream ] [ discrete | parameter | constant ] [ input | output ]
struct type_prefix
    : seq<opt<sor<flag<Kw::Flow, kw_flow>, flag<Kw::Stream, kw_stream>>>,
          opt<sor<flag<Kw::Discrete, kw_discrete>, flag<Kw::Parameter, kw_parameter>,
                  flag<Kw::Constant, kw_constant>>>,
          opt<sor<flag<Kw::Input, kw_input>, flag<Kw::Output, kw_output>>>> {};
/// declaration : IDENT [ array-subscripts ] [ modification ]
struct declaration : seq<IDENT, opt<array_subscripts>, opt<modification>> {};
/// condition-attribute : if expression
struct condition_expression : seq<expression> {};
struct condition_attribute : seq<kw_if, must<condition_expression>> {};
/// component-declaration : declaration [ condition-attribute ] description
struct component_declaration : seq<declaration, opt<condition_attribute>, description> {};
struct component_declaration_after_comma : seq<component_declaration> {};
struct component_declaration_first : seq<component_declaration> {};
/// component-list : component-declaration { "," component-declaration }
struct component_list
    : seq<must<component_declaration_first>,
          star<comma, must<component_declaration_after_comma>>> {};
/// component-clause : type-prefix type-specifier [ array-subscripts ] component-list
struct component_clause
    : seq<type_prefix, type_specifier, opt<array_subscripts>, component_list> {};

/// constraining-clause : constrainedby type-specifier [ class-modification ]
struct constraining_type : seq<type_specifier> {};
struct constraining_clause
    : seq<kw_constrainedby, must<constraining_type>, opt<class_modification>> {};

/// inheritance-modification : break ( connect-equation | IDENT )
struct break_target : sor<connect_equation, IDENT> {};
struct inheritance_modification : seq<kw_break, must<break_target>> {};
/// class-or-inheritance-modification : "(" [ argument-or-inheritance-modification-list ] ")"
/// argument-or-inheritance-modification-list :
///     ( argument | inheritance-modification ) { "," ( argument | inheritance-modification ) }
struct argument_or_inheritance : sor<inheritance_modification, argument> {};
struct argument_or_inheritance_after_comma : seq<argument_or_inheritance> {};
struct class_or_inheritance_modification
    : seq<lparen, nest<opt<argument_or_inheritance,
                           star<comma, must<argument_or_inheritance_after_comma>>>>,
          must<rparen_modification>> {};
/// extends-clause : extends type-specifier [ class-or-inheritance-modification ]
///                  [ annotation-clause ]
struct extends_base : seq<type_specifier> {};
struct extends_clause
    : seq<kw_extends, must<extends_base>, opt<class_or_inheritance_modification>,
          opt<annotation_clause>> {};

/// import-clause : import ( IDENT "=" name
///                        | name [ ".*" | "." ( "*" | "{" import-list "}" ) ] ) description
/// import-list : IDENT { "," IDENT }
struct import_alias : seq<IDENT, equals> {};
struct import_wildcard : seq<one<'.'>, ws, one<'*'>, ws> {};
struct import_name_after_comma : seq<IDENT> {};
struct rbrace_import : seq<rbrace> {};
struct import_list : seq<IDENT, star<comma, must<import_name_after_comma>>, must<rbrace_import>> {};
struct import_names : seq<one<'.'>, ws, lbrace, must<import_list>> {};
struct import_path : seq<name> {};
struct import_body
    : sor<seq<import_alias, must<import_path>>,
          seq<import_path, opt<sor<import_wildcard, import_names>>>> {};
struct import_clause : seq<kw_import, must<import_body>, description> {};

// -------------------------------------------------------------------------------------------
// A.2.2 Class definition

struct class_definition;
struct element;
struct semi_after_element : sor<semi, implicit_class_end, missing_semi<semi_after_element>> {};
struct semi_after_annotation : sor<semi, missing_semi<semi_after_annotation>> {};
struct semi_after_external : sor<semi, missing_semi<semi_after_external>> {};

/// class-prefixes : [ partial ] ( class | model | [ operator ] record | block
///                  | [ expandable ] connector | type | package
///                  | [ pure | impure ] [ operator ] function | operator )
struct class_restriction
    : sor<flag<Kw::Class, kw_class>, flag<Kw::Model, kw_model>,
          seq<opt<flag<Kw::Operator, kw_operator>>, flag<Kw::Record, kw_record>>,
          flag<Kw::Block, kw_block>,
          seq<opt<flag<Kw::Expandable, kw_expandable>>, flag<Kw::Connector, kw_connector>>,
          flag<Kw::Type, kw_type>, flag<Kw::Package, kw_package>,
          seq<opt<sor<flag<Kw::Pure, kw_pure>, flag<Kw::Impure, kw_impure>>>,
              opt<flag<Kw::Operator, kw_operator>>, flag<Kw::Function, kw_function>>,
          flag<Kw::Operator, kw_operator>> {};
struct class_prefixes : seq<opt<flag<Kw::Partial, kw_partial>>, class_restriction> {};

/// element-list : { element ";" }, and the other parts of
/// composition : element-list { public element-list | protected element-list
///               | equation-section | algorithm-section }
///               [ external [ language-specification ] [ external-function-call ]
///                 [ annotation-clause ] ";" ] [ annotation-clause ";" ]
/// The parts are accepted in any order and a class annotation may be written several times
/// (they are merged), as tools do; the builder keeps the source order.
struct language_specification : seq<STRING> {};
struct external_function_call
    : seq<opt<component_reference, equals>, IDENT, lparen, opt<expression_list>, must<rparen>> {};
struct external_clause
    : seq<kw_external, opt<language_specification>, opt<external_function_call>,
          opt<annotation_clause>, must<semi_after_external>> {};
struct class_annotation : seq<annotation_clause, must<semi_after_annotation>> {};
struct element_item : seq<element, must<semi_after_element>> {};
struct composition_item
    : sor<flag<Kw::Public, kw_public>, flag<Kw::Protected, kw_protected>, equation_section,
          algorithm_section, external_clause, class_annotation, element_item> {};
/// the end of a class body (`end if` etc. are not: they are stray and reported as errors)
struct composition_end : sor<seq<kw_end, not_at<block_keyword>>, eof> {};
struct composition
    : star<not_at<composition_end>, recover<Sync::Element, must<composition_item>>> {};

/// long-class-specifier : IDENT description-string composition end IDENT
///                      | extends IDENT [ class-modification ] description-string composition
///                        end IDENT
struct long_class_specifier : seq<open_class, description_string, composition, class_end> {};
struct extends_class_name : seq<IDENT> {};
struct long_class_specifier_extends
    : seq<kw_extends, must<extends_class_name>, opt<class_modification>, open_class,
          description_string, composition, class_end> {};
/// short-class-specifier : IDENT "=" base-prefix type-specifier [ array-subscripts ]
///                         [ class-modification ] description
///                       | IDENT "=" enumeration "(" ( [ enum-list ] | ":" ) ")" description
/// (base-prefix : [ input | output ]; the full type-prefix is accepted so that sema can
/// reject the others with a precise message)
struct short_base : seq<type_specifier> {};
struct short_class_specifier
    : seq<type_prefix, must<short_base>, opt<array_subscripts>, opt<class_modification>,
          description> {};
/// enumeration-literal : IDENT description
struct enumeration_literal : seq<IDENT, description> {};
struct enumeration_literal_after_comma : seq<enumeration_literal> {};
/// enum-list : enumeration-literal { "," enumeration-literal }
struct enum_list : seq<enumeration_literal, star<comma, must<enumeration_literal_after_comma>>> {};
struct enumeration_lparen : seq<lparen> {};
struct rparen_enumeration : seq<rparen> {};
struct enumeration_specifier
    : seq<kw_enumeration, must<enumeration_lparen>,
          opt<sor<flag<Kw::Colon, colon>, enum_list>>, must<rparen_enumeration>, description> {};
/// der-class-specifier : IDENT "=" der "(" type-specifier "," IDENT { "," IDENT } ")" description
struct der_lparen : seq<lparen> {};
struct der_function : seq<type_specifier> {};
struct der_comma : seq<comma> {};
struct der_variable : seq<IDENT> {};
struct der_rparen : seq<rparen> {};
struct der_class_specifier
    : seq<kw_der, must<der_lparen>, must<der_function>, must<der_comma>, must<der_variable>,
          star<comma, must<der_variable>>, must<der_rparen>, description> {};
struct short_class_body
    : sor<der_class_specifier, enumeration_specifier, short_class_specifier> {};
/// class-specifier : long-class-specifier | short-class-specifier | der-class-specifier
struct class_name : seq<IDENT> {};
struct class_specifier
    : sor<long_class_specifier_extends,
          seq<class_name, sor<seq<equals, must<short_class_body>>, long_class_specifier>>> {};
struct class_specifier_expected : seq<class_specifier> {};
/// class-definition : [ encapsulated ] class-prefixes class-specifier
struct class_definition
    : seq<opt<flag<Kw::Encapsulated, kw_encapsulated>>, class_prefixes,
          nest<must<class_specifier_expected>>> {};
/// short-class-definition : class-prefixes short-class-specifier
struct short_class_definition
    : seq<class_prefixes, class_name, must<equals>, must<short_class_body>> {};

/// element : import-clause | extends-clause
///         | [ redeclare ] [ final ] [ inner ] [ outer ]
///           ( class-definition | component-clause
///           | replaceable ( class-definition | component-clause )
///             [ constraining-clause description ] )
struct replaceable_element : sor<class_definition, component_clause> {};
struct element_prefixes
    : seq<opt<flag<Kw::Redeclare, kw_redeclare>>, opt<flag<Kw::Final, kw_final>>,
          opt<flag<Kw::Inner, kw_inner>>, opt<flag<Kw::Outer, kw_outer>>> {};
struct element
    : sor<import_clause, extends_clause,
          seq<element_prefixes,
              sor<seq<flag<Kw::Replaceable, kw_replaceable>, must<replaceable_element>,
                      opt<constraining_clause, description>>,
                  class_definition, component_clause>>> {};

/// stored-definition : [ within [ name ] ";" ] { [ final ] class-definition ";" }
struct semi_after_within : seq<semi> {};
struct within_clause : seq<kw_within, opt<name>, must<semi_after_within>> {};
struct semi_after_class : sor<semi, implicit_class_end, missing_semi<semi_after_class>> {};
struct top_class_definition : seq<class_definition> {};
struct top_level_item
    : seq<opt<flag<Kw::Final, kw_final>>, top_class_definition, must<semi_after_class>> {};
struct stored_definition
    : seq<ws, opt<within_clause>, star<not_at<eof>, recover<Sync::TopLevel, must<top_level_item>>>,
          eof> {};

/// A lone expression (command line, REPL).
struct expression_end : seq<eof> {};
struct expression_input : seq<ws, must<expression>, must<expression_end>> {};

// clang-format on

}  // namespace lbrm::syntax::grammar

// analyze<> needs to know how the parser's own rules consume input.
namespace tao::pegtl {
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::ws> : analyze_opt_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::IDENT> : analyze_any_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::STRING> : analyze_any_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::UNSIGNED_NUMBER> : analyze_any_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::open_class> : analyze_opt_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::class_end> : analyze_opt_traits<> {};
template <typename Name>
struct analyze_traits<Name, lbrm::syntax::grammar::implicit_class_end> : analyze_opt_traits<> {};
template <typename Name, typename Semi>
struct analyze_traits<Name, lbrm::syntax::grammar::missing_semi<Semi>> : analyze_opt_traits<> {};
template <typename Name, typename... R>
struct analyze_traits<Name, lbrm::syntax::grammar::nest<R...>> : analyze_seq_traits<R...> {};
template <typename Name, typename O, typename Op, typename N>
struct analyze_traits<Name, lbrm::syntax::grammar::chain<O, Op, N>>
    : analyze_traits<Name, typename seq<O, star<Op, N>>::rule_t> {};
template <typename Name, lbrm::syntax::grammar::Sync S, typename R>
struct analyze_traits<Name, lbrm::syntax::grammar::recover<S, R>> : analyze_seq_traits<R> {};
}  // namespace tao::pegtl
