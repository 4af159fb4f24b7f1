// Builders for modifications and component clauses (Modelica 3.6 A.2.4-A.2.5), see builders.hpp.
#include "lang/syntax/builders.hpp"

namespace lbrm::syntax::detail {

void build_description_string(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    StrTok s;
    s.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (StrTok *part = c.get<StrTok>(i)) s.text += part->text;
    st.truncate(mark);
    st.push(std::move(s));
}

void build_description(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    Description d;
    if (StrTok *s = c.first<StrTok>()) d.text = std::move(s->text);
    if (Annotation *a = c.first<Annotation>()) d.annotation = std::move(a->mod);
    st.truncate(mark);
    st.push(std::move(d));
}

void build_break_value(ParseState &st, std::size_t mark, Span span) {
    st.truncate(mark);
    st.push(Flag{Kw::Break, span});
}

// modification : class-modification [ "=" modification-expression ]
//              | "=" modification-expression | ":=" modification-expression
void build_modification(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto m = std::make_shared<ast::Modification>();
    m->span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ClassMod *cm = c.get<ClassMod>(i)) {
            m->args = std::move(cm->args);
            m->has_args = true;
        } else if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) {
            m->binding = std::move(*e);
        } else if (Flag *f = c.get<Flag>(i)) {
            if (f->kw == Kw::Break) m->binding_is_break = true;
            if (f->kw == Kw::Assign) m->binding_is_assign = true;
        }
    }
    st.truncate(mark);
    st.push(ast::ModificationPtr(std::move(m)));
}

// component-declaration : declaration [ condition-attribute ] description
// declaration : IDENT [ array-subscripts ] [ modification ]
void build_component_declaration(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Declaration d;
    d.span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (ast::Name *n = c.get<ast::Name>(i)) d.name = std::move(*n);
        if (Subscripts *s = c.get<Subscripts>(i)) d.dims = std::move(s->list);
        if (ast::ModificationPtr *m = c.get<ast::ModificationPtr>(i)) d.mod = std::move(*m);
        if (ast::ExprPtr *e = c.get<ast::ExprPtr>(i)) d.condition = std::move(*e);
        if (Description *desc = c.get<Description>(i)) d.description = std::move(*desc);
    }
    st.truncate(mark);
    st.push(std::move(d));
}

// component-clause : type-prefix type-specifier [ array-subscripts ] component-list
// One Element per declared name; they share the type and the prefixes.
void build_component_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::TypePrefix prefix;
    ast::TypeName type;
    std::vector<ast::ExprPtr> type_dims;
    Elements out;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (Flag *f = c.get<Flag>(i)) {
            switch (f->kw) {
            case Kw::Flow: prefix.connector = ast::ConnectorKind::Flow; break;
            case Kw::Stream: prefix.connector = ast::ConnectorKind::Stream; break;
            case Kw::Discrete: prefix.variability = ast::Variability::Discrete; break;
            case Kw::Parameter: prefix.variability = ast::Variability::Parameter; break;
            case Kw::Constant: prefix.variability = ast::Variability::Constant; break;
            case Kw::Input: prefix.causality = ast::Causality::Input; break;
            case Kw::Output: prefix.causality = ast::Causality::Output; break;
            default: break;
            }
        } else if (ast::ComponentRef *r = c.get<ast::ComponentRef>(i)) {
            type = std::move(*r);
        } else if (Subscripts *s = c.get<Subscripts>(i)) {
            type_dims = std::move(s->list);
        } else if (Declaration *d = c.get<Declaration>(i)) {
            auto e = std::make_shared<ast::Element>();
            e->kind = ast::ElementKind::Component;
            // the first element's span starts at the type, the others' at their names
            e->span = out.list.empty() ? Span{span.file, span.begin, d->span.end} : d->span;
            e->prefix = prefix;
            e->type = type;
            e->type_dims = type_dims;
            e->name = std::move(d->name);
            e->dims = std::move(d->dims);
            e->mod = std::move(d->mod);
            e->condition = std::move(d->condition);
            e->description = std::move(d->description.text);
            e->annotation = std::move(d->description.annotation);
            out.list.push_back(std::move(e));
        }
    }
    st.truncate(mark);
    st.push(std::move(out));
}

namespace {

/// The element a redeclaration or replaceable in a modification stands for.
MutElement element_of(Children &c) {
    if (Elements *es = c.first<Elements>(); es && !es->list.empty()) return es->list.front();
    if (ClassDefV *cd = c.first<ClassDefV>(); cd && cd->def) {
        auto e = std::make_shared<ast::Element>();
        e->kind = ast::ElementKind::Class;
        e->span = cd->def->span;
        e->name = cd->def->name;
        e->class_def = cd->def;
        return e;
    }
    return nullptr;
}

} // namespace

// element-replaceable : replaceable ( short-class-definition | component-clause1 )
//                       [ constraining-clause ]
void build_element_replaceable(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    MutElement e = element_of(c);
    if (!e) e = std::make_shared<ast::Element>();
    e->replaceable = true;
    e->span = span;
    if (ast::ConstrainingClause *cc = c.first<ast::ConstrainingClause>())
        e->constrainedby = std::move(*cc);
    st.truncate(mark);
    st.push(Elements{{std::move(e)}});
}

// element-modification-or-replaceable : [ each ] [ final ]
//                                       ( element-modification | element-replaceable )
// element-modification : name [ modification ] description-string
void build_element_modification_or_replaceable(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ModArg a;
    a.span = span;
    a.each = c.has_flag(Kw::Each);
    a.final = c.has_flag(Kw::Final);
    if (MutElement e = element_of(c)) {
        a.kind = ast::ModArg::Kind::Replaceable;
        a.element = std::move(e);
    } else {
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (ast::Name *n = c.get<ast::Name>(i)) a.path.push_back(std::move(*n));
            if (ast::ModificationPtr *m = c.get<ast::ModificationPtr>(i)) a.mod = std::move(*m);
            if (StrTok *s = c.get<StrTok>(i)) a.description = std::move(s->text);
        }
    }
    st.truncate(mark);
    st.push(std::move(a));
}

// element-redeclaration : redeclare [ each ] [ final ]
//                         ( short-class-definition | component-clause1 | element-replaceable )
void build_element_redeclaration(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ModArg a;
    a.kind = ast::ModArg::Kind::Redeclare;
    a.span = span;
    a.each = c.has_flag(Kw::Each);
    a.final = c.has_flag(Kw::Final);
    if (MutElement e = element_of(c)) {
        e->redeclare = true;
        e->final = e->final || a.final;
        a.element = std::move(e);
    }
    st.truncate(mark);
    st.push(std::move(a));
}

void build_class_modification(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ClassMod m;
    m.span = span;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::ModArg *a = c.get<ast::ModArg>(i)) m.args.push_back(std::move(*a));
    st.truncate(mark);
    st.push(std::move(m));
}

void build_annotation_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto m = std::make_shared<ast::Modification>();
    m->span = span;
    m->has_args = true;
    if (ClassMod *cm = c.first<ClassMod>()) m->args = std::move(cm->args);
    st.truncate(mark);
    st.push(Annotation{std::move(m)});
}

// inheritance-modification : break ( connect-equation | IDENT )
void build_inheritance_modification(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ModArg a;
    a.kind = ast::ModArg::Kind::Break;
    a.span = span;
    if (ast::Name *n = c.first<ast::Name>()) a.path.push_back(std::move(*n));
    if (ast::Equation *eq = c.first<ast::Equation>()) {
        a.break_connect.push_back(eq->lhs);
        a.break_connect.push_back(eq->rhs);
    }
    st.truncate(mark);
    st.push(std::move(a));
}

// constraining-clause : constrainedby type-specifier [ class-modification ]
void build_constraining_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ast::ConstrainingClause cc;
    cc.span = span;
    if (ast::ComponentRef *r = c.first<ast::ComponentRef>()) cc.type = std::move(*r);
    if (ClassMod *cm = c.first<ClassMod>()) {
        auto m = std::make_shared<ast::Modification>();
        m->span = cm->span;
        m->has_args = true;
        m->args = std::move(cm->args);
        cc.mod = std::move(m);
    }
    st.truncate(mark);
    st.push(std::move(cc));
}

} // namespace lbrm::syntax::detail
