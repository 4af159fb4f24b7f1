// libFuzzer target for the parser: any bytes, small limits; must never crash, hang or overflow
// the stack. Besides the sanitizers, it checks that every span it can reach lies inside the text
// and that the diagnostics render.
#include "lang/syntax/parser.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

using namespace lbrm;

std::size_t text_size = 0;

void check(syntax::Span s) {
    if (!s.valid()) return;
    if (s.begin > s.end || s.end > text_size) std::abort();
}

void walk(const ast::ExprPtr &e);
void walk(const ast::ModificationPtr &m);
void walk(const ast::ClassDef &c);

void walk(const ast::ComponentRef &r) {
    check(r.span);
    for (const ast::RefPart &p : r.parts) {
        check(p.name.span);
        for (const ast::ExprPtr &s : p.subscripts)
            walk(s);
    }
}

void walk(const ast::ExprPtr &e) {
    if (!e) return;
    check(e->span);
    walk(e->ref);
    for (const ast::ExprPtr &a : e->args)
        walk(a);
    for (const ast::NamedArg &a : e->named)
        walk(a.value);
    for (const ast::ForIndex &i : e->iterators)
        walk(i.range);
    for (const auto &row : e->rows)
        for (const ast::ExprPtr &x : row)
            walk(x);
}

void walk(const ast::Element &el) {
    check(el.span);
    check(el.name.span);
    walk(el.type);
    for (const ast::ExprPtr &d : el.dims)
        walk(d);
    walk(el.mod);
    walk(el.condition);
    walk(el.annotation);
    if (el.class_def) walk(*el.class_def);
}

void walk(const ast::ModificationPtr &m) {
    if (!m) return;
    check(m->span);
    walk(m->binding);
    for (const ast::ModArg &a : m->args) {
        check(a.span);
        walk(a.mod);
        if (a.element) walk(*a.element);
    }
}

void walk(const ast::Equation &eq) {
    check(eq.span);
    walk(eq.lhs);
    walk(eq.rhs);
    for (const ast::Equation &b : eq.body)
        walk(b);
    for (const ast::EquationBranch &br : eq.branches) {
        walk(br.condition);
        for (const ast::Equation &b : br.body)
            walk(b);
    }
}

void walk(const ast::Statement &st) {
    check(st.span);
    walk(st.lhs);
    walk(st.rhs);
    walk(st.condition);
    for (const ast::Statement &b : st.body)
        walk(b);
    for (const ast::StatementBranch &br : st.branches) {
        walk(br.condition);
        for (const ast::Statement &b : br.body)
            walk(b);
    }
}

void walk(const ast::ClassDef &c) {
    check(c.span);
    check(c.name.span);
    for (const ast::ElementPtr &e : c.elements)
        walk(*e);
    for (const ast::EquationSection &s : c.equations)
        for (const ast::Equation &e : s.equations)
            walk(e);
    for (const ast::AlgorithmSection &s : c.algorithms)
        for (const ast::Statement &st : s.statements)
            walk(st);
    walk(c.mod);
    walk(c.annotation);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
    syntax::ParseLimits limits;
    limits.max_source_bytes = 1u << 16;
    limits.max_nesting = 40;
    limits.max_expression_depth = 200;
    limits.max_literal_bytes = 4096;
    limits.max_identifier_bytes = 256;
    std::string text(reinterpret_cast<const char *>(data), size);
    text_size = text.size();
    syntax::SourceManager sources;
    const std::uint32_t file = sources.add("fuzz.mo", text);
    syntax::Diagnostics diags(sources, 20);
    ast::StoredDefinition def = syntax::parse_file(sources, file, diags, limits);
    for (const ast::ClassDefPtr &c : def.classes)
        walk(*c);
    for (const syntax::Diagnostic &d : diags.all())
        check(d.span);
    std::ostringstream out;
    diags.render(out);
    // the same bytes as a lone expression
    syntax::Diagnostics expr_diags(sources, 20);
    walk(syntax::parse_expression(sources, file, expr_diags, limits));
    expr_diags.render(out);
    return 0;
}
