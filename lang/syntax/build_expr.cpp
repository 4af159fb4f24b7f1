// Builders for expressions (Modelica 3.6 A.2.7), see builders.hpp.
//
// Operator precedence and associativity come from the grammar's layering (section 3.2): each
// level's builder folds its operands left to right; `^` and the relations have at most one
// operator (the grammar rejects chains), and the unary sign of arithmetic-expression applies to
// the first term only (`-a*b` is `-(a*b)`, `-a^2` is `-(a^2)`).
#include "lang/syntax/builders.hpp"

#include <fmt/format.h>

namespace lbrm::syntax::detail {

namespace {

ast::Op op_from_text(std::string_view t) {
    using ast::Op;
    if (t == "+") return Op::Add;
    if (t == "-") return Op::Sub;
    if (t == ".+") return Op::ElemAdd;
    if (t == ".-") return Op::ElemSub;
    if (t == "*") return Op::Mul;
    if (t == "/") return Op::Div;
    if (t == ".*") return Op::ElemMul;
    if (t == "./") return Op::ElemDiv;
    if (t == "^") return Op::Pow;
    if (t == ".^") return Op::ElemPow;
    if (t == "<") return Op::Lt;
    if (t == "<=") return Op::Le;
    if (t == ">") return Op::Gt;
    if (t == ">=") return Op::Ge;
    if (t == "==") return Op::Eq;
    if (t == "<>") return Op::Ne;
    if (t == "and") return Op::And;
    if (t == "or") return Op::Or;
    return Op::Not; // "not"
}

ast::ExprPtr take_expr(Children &c, std::size_t i) {
    ast::ExprPtr *e = c.get<ast::ExprPtr>(i);
    return e ? std::move(*e) : nullptr;
}

void finish(ParseState &st, std::size_t mark, ast::Expr &&e) {
    st.truncate(mark);
    st.push(make_expr(std::move(e)));
}

} // namespace

void build_operator(ParseState &st, std::size_t mark, Span span) {
    std::string_view text = std::string_view(st.text).substr(span.begin, span.end - span.begin);
    st.truncate(mark);
    st.push(OpTok{op_from_text(text), span});
}

// type-specifier : ["."] name   ->  a ComponentRef without subscripts
void build_type_specifier(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ComponentRef ref;
    ref.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (Flag *f = c.get<Flag>(i); f && f->kw == Kw::Global) ref.global = true;
        if (ast::Name *n = c.get<ast::Name>(i))
            ref.parts.push_back(ast::RefPart{std::move(*n), {}});
    }
    st.truncate(mark);
    st.push(std::move(ref));
}

void build_component_reference(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ComponentRef ref;
    ref.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (Flag *f = c.get<Flag>(i); f && f->kw == Kw::Global) ref.global = true;
        if (ast::Name *n = c.get<ast::Name>(i))
            ref.parts.push_back(ast::RefPart{std::move(*n), {}});
        if (Subscripts *s = c.get<Subscripts>(i); s && !ref.parts.empty())
            ref.parts.back().subscripts = std::move(s->list);
    }
    st.truncate(mark);
    st.push(std::move(ref));
}

void build_subscript_colon(ParseState &st, std::size_t mark, Span span) {
    ast::Expr e;
    e.kind = ast::ExprKind::Colon;
    e.span = span;
    finish(st, mark, std::move(e));
}

void build_array_subscripts(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Subscripts s;
    s.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) s.list.push_back(std::move(*e));
    st.truncate(mark);
    st.push(std::move(s));
}

void build_for_index(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    ast::ForIndex f;
    if (ast::Name *n = c.first<ast::Name>()) f.name = std::move(*n);
    if (ast::ExprPtr *e = c.first<ast::ExprPtr>()) f.range = std::move(*e);
    st.truncate(mark);
    st.push(std::move(f));
}

void build_for_indices(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    ForIndices list;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::ForIndex *f = c.get<ast::ForIndex>(i)) list.list.push_back(std::move(*f));
    st.truncate(mark);
    st.push(std::move(list));
}

void build_named_argument(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    ast::NamedArg a;
    if (ast::Name *n = c.first<ast::Name>()) a.name = std::move(*n);
    if (ast::ExprPtr *e = c.first<ast::ExprPtr>()) a.value = std::move(*e);
    st.truncate(mark);
    st.push(std::move(a));
}

void build_partial_application(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.kind = ast::ExprKind::Function;
    e.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ComponentRef *r = c.get<ast::ComponentRef>(i)) e.ref = std::move(*r);
        if (ast::NamedArg *a = c.get<ast::NamedArg>(i)) e.named.push_back(std::move(*a));
    }
    finish(st, mark, std::move(e));
}

void build_function_call_args(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Args args;
    args.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) {
            if (!args.named.empty())
                fail("P017", (*e)->span,
                     fmt::format("positional argument after the named argument `{}`; positional "
                                 "arguments come first",
                                 args.named.back().name.text));
            args.args.push_back(std::move(*e));
        } else if (ast::NamedArg *a = c.get<ast::NamedArg>(i)) {
            args.named.push_back(std::move(*a));
        } else if (ForIndices *f = c.get<ForIndices>(i)) {
            if (args.args.size() != 1 || !args.named.empty())
                fail("P001", span,
                     "a reduction `f(expr for i in ...)` takes exactly one expression");
            args.iterators = std::move(f->list);
        }
    }
    st.truncate(mark);
    st.push(std::move(args));
}

void build_output_comma(ParseState &st, std::size_t mark, Span span) {
    st.truncate(mark);
    st.push(Flag{Kw::Comma, span});
}

// output-expression-list: a lone expression is just that expression (parentheses for grouping);
// with commas it is a Tuple whose omitted positions are null.
void build_output_expression_list(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr tuple;
    tuple.kind = ast::ExprKind::Tuple;
    tuple.span = span;
    bool commas = false;
    bool pending = true; // a position is open and nothing filled it yet
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) {
            tuple.args.push_back(std::move(*e));
            pending = false;
        } else if (c.is<Flag>(i)) {
            commas = true;
            if (pending) tuple.args.push_back(nullptr);
            pending = true;
        }
    }
    if (commas && pending) tuple.args.push_back(nullptr);
    if (!commas && tuple.args.size() == 1) {
        ast::ExprPtr only = std::move(tuple.args[0]);
        st.truncate(mark);
        st.push(std::move(only));
        return;
    }
    finish(st, mark, std::move(tuple));
}

void build_expression_list(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Row row;
    row.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) row.list.push_back(std::move(*e));
    st.truncate(mark);
    st.push(std::move(row));
}

void build_primary_string(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.kind = ast::ExprKind::String;
    e.span = span;
    if (StrTok *s = c.first<StrTok>()) e.string = std::move(s->text);
    finish(st, mark, std::move(e));
}

void build_primary_false(ParseState &st, std::size_t mark, Span span) {
    ast::Expr e;
    e.kind = ast::ExprKind::Boolean;
    e.span = span;
    e.boolean = false;
    finish(st, mark, std::move(e));
}

void build_primary_true(ParseState &st, std::size_t mark, Span span) {
    ast::Expr e;
    e.kind = ast::ExprKind::Boolean;
    e.span = span;
    e.boolean = true;
    finish(st, mark, std::move(e));
}

// `der`, `initial` and `pure` are keywords, but name functions in a call.
void build_function_name_keyword(ParseState &st, std::size_t mark, Span span) {
    ast::ComponentRef ref;
    ref.span = span;
    ref.parts.push_back(ast::RefPart{
        ast::Name{std::string(st.text.substr(span.begin, span.end - span.begin)), span}, {}});
    st.truncate(mark);
    st.push(std::move(ref));
}

void build_primary_call_or_ref(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.span = span;
    e.kind = ast::ExprKind::Ref;
    if (ast::ComponentRef *r = c.first<ast::ComponentRef>()) e.ref = std::move(*r);
    if (Args *a = c.first<Args>()) {
        e.kind = ast::ExprKind::Call;
        e.args = std::move(a->args);
        e.named = std::move(a->named);
        e.iterators = std::move(a->iterators);
    }
    finish(st, mark, std::move(e));
}

void build_primary_parenthesized(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ExprPtr *inner = c.first<ast::ExprPtr>();
    if (!inner || !*inner || ((*inner)->kind == ast::ExprKind::Tuple && (*inner)->args.empty()))
        fail("P001", span, "empty parentheses `()` are not an expression");
    ast::ExprPtr e = std::move(*inner);
    st.truncate(mark);
    st.push(std::move(e));
}

void build_primary_matrix(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.kind = ast::ExprKind::Matrix;
    e.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (Row *r = c.get<Row>(i)) e.rows.push_back(std::move(r->list));
    finish(st, mark, std::move(e));
}

void build_primary_array(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.kind = ast::ExprKind::Array;
    e.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ExprPtr *x = c.get<ast::ExprPtr>(i)) e.args.push_back(std::move(*x));
        if (ForIndices *f = c.get<ForIndices>(i)) {
            e.kind = ast::ExprKind::Comprehension;
            e.iterators = std::move(f->list);
        }
    }
    finish(st, mark, std::move(e));
}

void build_primary_end(ParseState &st, std::size_t mark, Span span) {
    ast::Expr e;
    e.kind = ast::ExprKind::End;
    e.span = span;
    finish(st, mark, std::move(e));
}

// factor, term, arithmetic-expression, relation, logical-term, logical-expression:
// [unary-op] operand { op operand }, folded to the left.
void build_binary_chain(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    if (c.size() == 1 && c.is<ast::ExprPtr>(0)) return; // a lone operand: nothing to build
    std::size_t i = 0;
    ast::ExprPtr acc;
    if (OpTok *u = c.get<OpTok>(0)) {
        ast::Expr e;
        e.kind = ast::ExprKind::Unary;
        e.op = (u->op == ast::Op::Sub || u->op == ast::Op::ElemSub) ? ast::Op::Neg : ast::Op::Plus;
        ast::ExprPtr operand = take_expr(c, 1);
        e.span = Span::cover(u->span, operand ? operand->span : u->span);
        e.args.push_back(std::move(operand));
        acc = make_expr(std::move(e));
        i = 2;
    } else {
        acc = take_expr(c, 0);
        i = 1;
    }
    while (i + 1 < c.size()) {
        OpTok *op = c.get<OpTok>(i);
        ast::ExprPtr rhs = take_expr(c, i + 1);
        ast::Expr e;
        e.kind = ast::ExprKind::Binary;
        e.op = op ? op->op : ast::Op::Add;
        e.span = Span::cover(acc ? acc->span : span, rhs ? rhs->span : span);
        e.args.push_back(std::move(acc));
        e.args.push_back(std::move(rhs));
        acc = make_expr(std::move(e));
        i += 2;
    }
    st.truncate(mark);
    st.push(std::move(acc));
}

void build_logical_factor(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    if (!c.is<OpTok>(0)) return; // no `not`
    ast::Expr e;
    e.kind = ast::ExprKind::Unary;
    e.op = ast::Op::Not;
    e.span = span;
    e.args.push_back(take_expr(c, 1));
    finish(st, mark, std::move(e));
}

// simple-expression: `a:b` is Range{a, null, b}, `a:b:c` is Range{a, b, c} (the step in the middle)
void build_simple_expression(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    if (c.size() == 1) return;
    ast::Expr e;
    e.kind = ast::ExprKind::Range;
    e.span = span;
    if (c.size() == 2) {
        e.args = {take_expr(c, 0), nullptr, take_expr(c, 1)};
    } else {
        e.args = {take_expr(c, 0), take_expr(c, 1), take_expr(c, 2)};
    }
    finish(st, mark, std::move(e));
}

void build_if_expression(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Expr e;
    e.kind = ast::ExprKind::If;
    e.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::ExprPtr *x = c.get<ast::ExprPtr>(i)) e.args.push_back(std::move(*x));
    finish(st, mark, std::move(e));
}

} // namespace lbrm::syntax::detail
