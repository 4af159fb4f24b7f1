// Builders for equations and statements (Modelica 3.6 A.2.6), see builders.hpp.
#include "lang/syntax/builders.hpp"

namespace lbrm::syntax::detail {

namespace {

template <typename Out, typename Branch, typename List>
void collect_branches(Children &c, Out &out) {
    // condition, list, condition, list, ..., [Else, list]
    ast::ExprPtr pending;
    bool else_next = false;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) {
            pending = std::move(*e);
        } else if (Flag *f = c.get<Flag>(i); f && f->kw == Kw::Else) {
            else_next = true;
        } else if (List *l = c.get<List>(i)) {
            Branch b;
            b.condition = else_next ? nullptr : std::move(pending);
            b.body = std::move(l->list);
            out.branches.push_back(std::move(b));
            pending = nullptr;
        }
    }
}

} // namespace

void build_equation_list(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    EquationList l;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::Equation *e = c.get<ast::Equation>(i)) l.list.push_back(std::move(*e));
    st.truncate(mark);
    st.push(std::move(l));
}

void build_statement_list(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    StatementList l;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::Statement *s = c.get<ast::Statement>(i)) l.list.push_back(std::move(*s));
    st.truncate(mark);
    st.push(std::move(l));
}

void build_if_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation eq;
    eq.kind = ast::EquationKind::If;
    eq.span = span;
    collect_branches<ast::Equation, ast::EquationBranch, EquationList>(c, eq);
    st.truncate(mark);
    st.push(std::move(eq));
}

void build_when_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation eq;
    eq.kind = ast::EquationKind::When;
    eq.span = span;
    collect_branches<ast::Equation, ast::EquationBranch, EquationList>(c, eq);
    st.truncate(mark);
    st.push(std::move(eq));
}

void build_for_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation eq;
    eq.kind = ast::EquationKind::For;
    eq.span = span;
    if (ForIndices *f = c.first<ForIndices>()) eq.iterators = std::move(f->list);
    if (EquationList *l = c.first<EquationList>()) eq.body = std::move(l->list);
    st.truncate(mark);
    st.push(std::move(eq));
}

void build_connect_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation eq;
    eq.kind = ast::EquationKind::Connect;
    eq.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::ComponentRef *r = c.get<ast::ComponentRef>(i)) {
            ast::Expr e;
            e.kind = ast::ExprKind::Ref;
            e.span = r->span;
            e.ref = std::move(*r);
            (eq.lhs ? eq.rhs : eq.lhs) = make_expr(std::move(e));
        }
    }
    st.truncate(mark);
    st.push(std::move(eq));
}

// simple-expression "=" expression | component-reference function-call-args
void build_simple_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation eq;
    eq.span = span;
    ast::ExprPtr *lhs = c.get<ast::ExprPtr>(0);
    eq.lhs = lhs ? std::move(*lhs) : nullptr;
    if (c.size() > 1) {
        if (ast::ExprPtr *rhs = c.get<ast::ExprPtr>(1)) eq.rhs = std::move(*rhs);
        eq.kind = ast::EquationKind::Equal;
    } else if (eq.lhs && eq.lhs->kind == ast::ExprKind::Call) {
        eq.kind = ast::EquationKind::Call;
    } else {
        fail("P018", span,
             "an equation needs `=` (only a function call may stand alone, e.g. `assert(...)`)");
    }
    st.truncate(mark);
    st.push(std::move(eq));
}

void build_some_equation(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Equation *eq = c.first<ast::Equation>();
    ast::Equation out = eq ? std::move(*eq) : ast::Equation{};
    out.span = span;
    if (Description *d = c.first<Description>()) {
        out.description = std::move(d->text);
        out.annotation = std::move(d->annotation);
    }
    st.truncate(mark);
    st.push(std::move(out));
}

void build_if_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.kind = ast::StatementKind::If;
    s.span = span;
    collect_branches<ast::Statement, ast::StatementBranch, StatementList>(c, s);
    st.truncate(mark);
    st.push(std::move(s));
}

void build_when_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.kind = ast::StatementKind::When;
    s.span = span;
    collect_branches<ast::Statement, ast::StatementBranch, StatementList>(c, s);
    st.truncate(mark);
    st.push(std::move(s));
}

void build_for_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.kind = ast::StatementKind::For;
    s.span = span;
    if (ForIndices *f = c.first<ForIndices>()) s.iterators = std::move(f->list);
    if (StatementList *l = c.first<StatementList>()) s.body = std::move(l->list);
    st.truncate(mark);
    st.push(std::move(s));
}

void build_while_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.kind = ast::StatementKind::While;
    s.span = span;
    if (ast::ExprPtr *e = c.first<ast::ExprPtr>()) s.condition = std::move(*e);
    if (StatementList *l = c.first<StatementList>()) s.body = std::move(l->list);
    st.truncate(mark);
    st.push(std::move(s));
}

// component-reference ( ":=" expression | function-call-args )
void build_assignment_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.span = span;
    ast::ComponentRef *r = c.first<ast::ComponentRef>();
    ast::Expr ref;
    ref.kind = ast::ExprKind::Ref;
    if (r) {
        ref.span = r->span;
        ref.ref = std::move(*r);
    }
    if (Args *a = c.first<Args>()) {
        s.kind = ast::StatementKind::Call;
        ref.kind = ast::ExprKind::Call;
        ref.span = Span::cover(ref.span, a->span);
        ref.args = std::move(a->args);
        ref.named = std::move(a->named);
        ref.iterators = std::move(a->iterators);
        s.lhs = make_expr(std::move(ref));
    } else {
        s.kind = ast::StatementKind::Assign;
        s.lhs = make_expr(std::move(ref));
        if (ast::ExprPtr *e = c.first<ast::ExprPtr>()) s.rhs = std::move(*e);
    }
    st.truncate(mark);
    st.push(std::move(s));
}

// "(" output-expression-list ")" ":=" component-reference function-call-args
void build_tuple_assignment_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement s;
    s.kind = ast::StatementKind::Assign;
    s.span = span;
    if (ast::ExprPtr *e = c.first<ast::ExprPtr>()) {
        if (*e && (*e)->kind == ast::ExprKind::Tuple) {
            s.lhs = std::move(*e);
        } else { // `(a) := f(x)`: a one-element output list
            ast::Expr t;
            t.kind = ast::ExprKind::Tuple;
            t.span = *e ? (*e)->span : span;
            t.args.push_back(std::move(*e));
            s.lhs = make_expr(std::move(t));
        }
    }
    ast::Expr call;
    call.kind = ast::ExprKind::Call;
    if (ast::ComponentRef *r = c.first<ast::ComponentRef>()) {
        call.span = r->span;
        call.ref = std::move(*r);
    }
    if (Args *a = c.first<Args>()) {
        call.span = Span::cover(call.span, a->span);
        call.args = std::move(a->args);
        call.named = std::move(a->named);
        call.iterators = std::move(a->iterators);
    }
    s.rhs = make_expr(std::move(call));
    st.truncate(mark);
    st.push(std::move(s));
}

void build_break_statement(ParseState &st, std::size_t mark, Span span) {
    ast::Statement s;
    s.kind = ast::StatementKind::Break;
    s.span = span;
    st.truncate(mark);
    st.push(std::move(s));
}

void build_return_statement(ParseState &st, std::size_t mark, Span span) {
    ast::Statement s;
    s.kind = ast::StatementKind::Return;
    s.span = span;
    st.truncate(mark);
    st.push(std::move(s));
}

void build_statement(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::Statement *s = c.first<ast::Statement>();
    ast::Statement out = s ? std::move(*s) : ast::Statement{};
    out.span = span;
    if (Description *d = c.first<Description>()) {
        out.description = std::move(d->text);
        out.annotation = std::move(d->annotation);
    }
    st.truncate(mark);
    st.push(std::move(out));
}

void build_equation_section(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::EquationSection sec;
    sec.span = span;
    sec.initial = c.has_flag(Kw::Initial);
    if (EquationList *l = c.first<EquationList>()) sec.equations = std::move(l->list);
    st.truncate(mark);
    st.push(std::move(sec));
}

void build_algorithm_section(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::AlgorithmSection sec;
    sec.span = span;
    sec.initial = c.has_flag(Kw::Initial);
    if (StatementList *l = c.first<StatementList>()) sec.statements = std::move(l->list);
    st.truncate(mark);
    st.push(std::move(sec));
}

} // namespace lbrm::syntax::detail
