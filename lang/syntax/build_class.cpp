// Builders for class definitions and elements (Modelica 3.6 A.2.2-A.2.3), see builders.hpp.
#include "lang/syntax/builders.hpp"

namespace lbrm::syntax::detail {

namespace {

/// Appends the arguments of a further class annotation to the first one.
void merge_annotation(ast::ModificationPtr &into, ast::ModificationPtr more) {
    if (!more) return;
    if (!into) {
        into = std::move(more);
        return;
    }
    auto merged = std::make_shared<ast::Modification>(*into);
    merged->args.insert(merged->args.end(), more->args.begin(), more->args.end());
    merged->span = Span::cover(merged->span, more->span);
    into = std::move(merged);
}

ast::ModificationPtr to_modification(ClassMod &&cm) {
    auto m = std::make_shared<ast::Modification>();
    m->span = cm.span;
    m->has_args = true;
    m->args = std::move(cm.args);
    return m;
}

} // namespace

// class-prefixes : [ partial ] ( class | model | [ operator ] record | block
//                  | [ expandable ] connector | type | package
//                  | [ pure | impure ] [ operator ] function | operator )
void build_class_prefixes(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ClassPrefixes p;
    p.span = span;
    bool op = false;
    bool expandable = false;
    for (std::size_t i = 0; i < c.size(); ++i) {
        Flag *f = c.get<Flag>(i);
        if (!f) continue;
        using R = ast::Restriction;
        switch (f->kw) {
        case Kw::Partial: p.partial = true; break;
        case Kw::Pure: p.pure = true; break;
        case Kw::Impure: p.impure = true; break;
        case Kw::Operator:
            op = true;
            p.restriction = R::Operator;
            break;
        case Kw::Expandable: expandable = true; break;
        case Kw::Class: p.restriction = R::Class; break;
        case Kw::Model: p.restriction = R::Model; break;
        case Kw::Record: p.restriction = op ? R::OperatorRecord : R::Record; break;
        case Kw::Block: p.restriction = R::Block; break;
        case Kw::Connector:
            p.restriction = expandable ? R::ExpandableConnector : R::Connector;
            break;
        case Kw::Type: p.restriction = R::Type; break;
        case Kw::Package: p.restriction = R::Package; break;
        case Kw::Function: p.restriction = op ? R::OperatorFunction : R::Function; break;
        default: break;
        }
    }
    st.truncate(mark);
    st.push(std::move(p));
}

// long-class-specifier : IDENT description-string composition end IDENT
//                      | extends IDENT [ class-modification ] description-string composition
//                        end IDENT
// The composition's parts arrive in source order: visibility flags, elements, sections,
// external clause and annotations. The class name of the first form was pushed before this
// node (class_specifier); class_end pushed the name after `end`, if there was one.
void build_long_class_specifier(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto def = std::make_shared<ast::ClassDef>();
    def->form = ast::ClassDef::Form::Long;
    def->span = span;
    ast::Visibility visibility = ast::Visibility::Public;
    std::size_t i = 0;
    if (c.size() > 0 && c.is<ast::Name>(0)) { // `extends IDENT`
        def->form = ast::ClassDef::Form::ExtendsLong;
        def->name = std::move(*c.get<ast::Name>(0));
        def->base.parts.push_back(ast::RefPart{def->name, {}});
        def->base.span = def->name.span;
        i = 1;
        if (c.size() > 1 && c.is<ClassMod>(1)) {
            def->mod = to_modification(std::move(*c.get<ClassMod>(1)));
            i = 2;
        }
    }
    for (; i < c.size(); ++i) {
        Value &v = c[i];
        if (StrTok *s = std::get_if<StrTok>(&v)) {
            def->description = std::move(s->text);
        } else if (Flag *f = std::get_if<Flag>(&v)) {
            if (f->kw == Kw::Public) visibility = ast::Visibility::Public;
            if (f->kw == Kw::Protected) visibility = ast::Visibility::Protected;
        } else if (Elements *es = std::get_if<Elements>(&v)) {
            for (MutElement &e : es->list) {
                e->visibility = visibility;
                def->elements.push_back(std::move(e));
            }
        } else if (ast::EquationSection *eq = std::get_if<ast::EquationSection>(&v)) {
            def->equations.push_back(std::move(*eq));
        } else if (ast::AlgorithmSection *al = std::get_if<ast::AlgorithmSection>(&v)) {
            def->algorithms.push_back(std::move(*al));
        } else if (External *x = std::get_if<External>(&v)) {
            def->has_external = true;
            def->external_span = x->span;
        } else if (Annotation *a = std::get_if<Annotation>(&v)) {
            merge_annotation(def->annotation, std::move(a->mod));
        } else if (ast::Name *n = std::get_if<ast::Name>(&v)) {
            def->end_name_span = n->span; // from class_end
        }
    }
    st.truncate(mark);
    st.push(ClassDefV{std::move(def)});
}

// short-class-specifier : IDENT "=" base-prefix type-specifier [ array-subscripts ]
//                         [ class-modification ] description
void build_short_class_specifier(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto def = std::make_shared<ast::ClassDef>();
    def->form = ast::ClassDef::Form::Short;
    def->span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        Value &v = c[i];
        if (Flag *f = std::get_if<Flag>(&v)) {
            switch (f->kw) {
            case Kw::Flow: def->short_prefix.connector = ast::ConnectorKind::Flow; break;
            case Kw::Stream: def->short_prefix.connector = ast::ConnectorKind::Stream; break;
            case Kw::Discrete: def->short_prefix.variability = ast::Variability::Discrete; break;
            case Kw::Parameter: def->short_prefix.variability = ast::Variability::Parameter; break;
            case Kw::Constant: def->short_prefix.variability = ast::Variability::Constant; break;
            case Kw::Input: def->short_prefix.causality = ast::Causality::Input; break;
            case Kw::Output: def->short_prefix.causality = ast::Causality::Output; break;
            default: break;
            }
        } else if (ast::ComponentRef *r = std::get_if<ast::ComponentRef>(&v)) {
            def->base = std::move(*r);
        } else if (Subscripts *s = std::get_if<Subscripts>(&v)) {
            def->short_dims = std::move(s->list);
        } else if (ClassMod *cm = std::get_if<ClassMod>(&v)) {
            def->mod = to_modification(std::move(*cm));
        } else if (Description *d = std::get_if<Description>(&v)) {
            def->description = std::move(d->text);
            def->annotation = std::move(d->annotation);
        }
    }
    st.truncate(mark);
    st.push(ClassDefV{std::move(def)});
}

void build_enumeration_literal(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    ast::EnumLiteral lit;
    if (ast::Name *n = c.first<ast::Name>()) lit.name = std::move(*n);
    if (Description *d = c.first<Description>()) {
        lit.description = std::move(d->text);
        lit.annotation = std::move(d->annotation);
    }
    st.truncate(mark);
    st.push(std::move(lit));
}

// IDENT "=" enumeration "(" ( [ enum-list ] | ":" ) ")" description
void build_enumeration_specifier(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto def = std::make_shared<ast::ClassDef>();
    def->form = ast::ClassDef::Form::Enumeration;
    def->span = span;
    for (std::size_t i = 0; i < c.size(); ++i) {
        Value &v = c[i];
        if (Flag *f = std::get_if<Flag>(&v); f && f->kw == Kw::Colon) def->enum_colon = true;
        if (ast::EnumLiteral *l = std::get_if<ast::EnumLiteral>(&v))
            def->literals.push_back(std::move(*l));
        if (Description *d = std::get_if<Description>(&v)) {
            def->description = std::move(d->text);
            def->annotation = std::move(d->annotation);
        }
    }
    st.truncate(mark);
    st.push(ClassDefV{std::move(def)});
}

// der-class-specifier : IDENT "=" der "(" type-specifier "," IDENT { "," IDENT } ")" description
void build_der_class_specifier(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto def = std::make_shared<ast::ClassDef>();
    def->form = ast::ClassDef::Form::Der;
    def->span = span;
    if (ast::ComponentRef *r = c.first<ast::ComponentRef>()) def->base = std::move(*r);
    if (Description *d = c.first<Description>()) {
        def->description = std::move(d->text);
        def->annotation = std::move(d->annotation);
    }
    st.truncate(mark);
    st.push(ClassDefV{std::move(def)});
}

// class-definition : [ encapsulated ] class-prefixes class-specifier
// short-class-definition : class-prefixes short-class-specifier
void build_class_definition(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    ClassDefV *body = c.first<ClassDefV>();
    if (!body || !body->def) { // cannot happen: class_specifier succeeded
        st.truncate(mark);
        return;
    }
    std::shared_ptr<ast::ClassDef> def = std::move(body->def);
    def->span = span;
    def->encapsulated = c.has_flag(Kw::Encapsulated);
    if (ClassPrefixes *p = c.first<ClassPrefixes>()) {
        def->restriction = p->restriction;
        def->partial = p->partial;
        def->pure = p->pure;
        def->impure = p->impure;
    }
    if (def->form != ast::ClassDef::Form::ExtendsLong)
        if (ast::Name *n = c.first<ast::Name>()) def->name = std::move(*n);
    st.truncate(mark);
    st.push(ClassDefV{std::move(def)});
}

// element : import-clause | extends-clause
//         | [ redeclare ] [ final ] [ inner ] [ outer ]
//           ( class-definition | component-clause
//           | replaceable ( class-definition | component-clause )
//             [ constraining-clause description ] )
void build_element(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Elements out;
    bool redeclare = false, final = false, inner = false, outer = false, replaceable = false;
    std::optional<ast::ConstrainingClause> constraint;
    for (std::size_t i = 0; i < c.size(); ++i) {
        Value &v = c[i];
        if (Flag *f = std::get_if<Flag>(&v)) {
            redeclare |= f->kw == Kw::Redeclare;
            final |= f->kw == Kw::Final;
            inner |= f->kw == Kw::Inner;
            outer |= f->kw == Kw::Outer;
            replaceable |= f->kw == Kw::Replaceable;
        } else if (Elements *es = std::get_if<Elements>(&v)) {
            for (MutElement &e : es->list)
                out.list.push_back(std::move(e));
        } else if (ClassDefV *cd = std::get_if<ClassDefV>(&v)) {
            auto e = std::make_shared<ast::Element>();
            e->kind = ast::ElementKind::Class;
            e->span = cd->def->span;
            e->name = cd->def->name;
            e->class_def = std::move(cd->def);
            out.list.push_back(std::move(e));
        } else if (ast::ConstrainingClause *cc = std::get_if<ast::ConstrainingClause>(&v)) {
            constraint = std::move(*cc);
        } else if (Description *d = std::get_if<Description>(&v); d && constraint) {
            constraint->description = std::move(d->text);
            if (d->annotation)
                for (MutElement &e : out.list)
                    if (!e->annotation) e->annotation = d->annotation;
        }
    }
    for (MutElement &e : out.list) {
        e->redeclare = e->redeclare || redeclare;
        e->final = e->final || final;
        e->inner = inner;
        e->outer = outer;
        e->replaceable = e->replaceable || replaceable;
        if (constraint) e->constrainedby = constraint;
        if (out.list.size() == 1) e->span = span;
    }
    st.truncate(mark);
    st.push(std::move(out));
}

// extends-clause : extends type-specifier [ class-or-inheritance-modification ]
//                  [ annotation-clause ]
void build_extends_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto e = std::make_shared<ast::Element>();
    e->kind = ast::ElementKind::Extends;
    e->span = span;
    if (ast::ComponentRef *r = c.first<ast::ComponentRef>()) e->type = std::move(*r);
    if (ClassMod *cm = c.first<ClassMod>()) e->mod = to_modification(std::move(*cm));
    if (Annotation *a = c.first<Annotation>()) e->annotation = std::move(a->mod);
    st.truncate(mark);
    st.push(Elements{{std::move(e)}});
}

void build_import_alias(ParseState &st, std::size_t, Span span) {
    st.push(Flag{Kw::Equal, span}); // keeps the alias Name before it
}

void build_import_wildcard(ParseState &st, std::size_t mark, Span span) {
    st.truncate(mark);
    st.push(Flag{Kw::Wildcard, span});
}

void build_import_list(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    ImportNames names;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::Name *n = c.get<ast::Name>(i)) names.names.push_back(std::move(*n));
    st.truncate(mark);
    st.push(std::move(names));
}

// import-clause : import ( IDENT "=" name | name [ ".*" | "." ( "*" | "{" import-list "}" ) ] )
//                 description
void build_import_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    auto e = std::make_shared<ast::Element>();
    e->kind = ast::ElementKind::Import;
    e->span = span;
    e->import_kind = ast::ImportKind::Qualified;
    for (std::size_t i = 0; i < c.size(); ++i) {
        Value &v = c[i];
        if (ast::Name *n = std::get_if<ast::Name>(&v)) {
            e->name = std::move(*n); // the alias, followed by the Equal flag
        } else if (Flag *f = std::get_if<Flag>(&v)) {
            if (f->kw == Kw::Equal) e->import_kind = ast::ImportKind::Renaming;
            if (f->kw == Kw::Wildcard) e->import_kind = ast::ImportKind::Wildcard;
        } else if (ast::ComponentRef *r = std::get_if<ast::ComponentRef>(&v)) {
            e->type = std::move(*r);
        } else if (ImportNames *names = std::get_if<ImportNames>(&v)) {
            e->import_kind = ast::ImportKind::Single;
            e->import_names = std::move(names->names);
        } else if (Description *d = std::get_if<Description>(&v)) {
            e->description = std::move(d->text);
            e->annotation = std::move(d->annotation);
        }
    }
    if (e->import_kind == ast::ImportKind::Qualified && !e->type.parts.empty())
        e->name = e->type.parts.back().name;
    st.truncate(mark);
    st.push(Elements{{std::move(e)}});
}

void build_external_clause(ParseState &st, std::size_t mark, Span span) {
    Children c{st, mark};
    Annotation *a = c.first<Annotation>();
    Annotation ann = a ? std::move(*a) : Annotation{};
    st.truncate(mark);
    st.push(External{span});
    // the external clause's annotation (e.g. Library="...") is kept with the class annotation
    if (ann.mod) st.push(std::move(ann));
}

void build_within_clause(ParseState &st, std::size_t mark, Span) {
    Children c{st, mark};
    Within w;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (ast::Name *n = c.get<ast::Name>(i)) w.names.push_back(std::move(*n));
    st.truncate(mark);
    st.push(std::move(w));
}

} // namespace lbrm::syntax::detail
