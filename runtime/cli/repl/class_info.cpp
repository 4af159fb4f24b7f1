#include "runtime/cli/repl/class_info.hpp"

#include "lang/sema/class_tree.hpp"
#include "runtime/cli/repl/repl_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace lbrm::cli {

namespace {

std::string source_text(const syntax::SourceManager& sources, syntax::Span span) {
    if (!span.valid() || span.file >= sources.size()) return "";
    const std::string& text = sources.file(span.file).text();
    if (span.end > text.size() || span.begin > span.end) return "";
    return std::string(text.substr(span.begin, span.end - span.begin));
}

/// One line: runs of blanks (newlines included) become one space.
std::string one_line(const std::string& text) {
    std::string out;
    bool blank = false;
    for (char c : text) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
            blank = true;
            continue;
        }
        if (blank && !out.empty()) out += ' ';
        blank = false;
        out += c;
    }
    return out;
}

std::string kind_of(const ast::ClassDef& def) {
    std::string kind = def.partial ? "partial " : "";
    return kind + ast::restriction_keyword(def.restriction);
}

/// The text of attribute `name` (`unit`, `min`, ...) in a modification, if written there.
std::string attribute_text(const syntax::SourceManager& sources, const ast::Modification* mod,
                           const std::string& name) {
    if (!mod) return "";
    for (const ast::ModArg& a : mod->args)
        if (a.kind == ast::ModArg::Kind::Modify && a.path.size() == 1 &&
            a.path[0].text == name && a.mod && a.mod->binding)
            return one_line(source_text(sources, a.mod->binding->span));
    return "";
}

/// `unit` of a type: in its own modifier, else in its bases'.
std::string type_unit(const syntax::SourceManager& sources, const sema::ClassNode* node,
                      int depth = 0) {
    if (!node || depth > 20) return "";
    if (node->type_mod)
        if (const sema::Mod* u = node->type_mod->find("unit"); u && u->binding)
            return one_line(source_text(sources, u->binding->span));
    for (const sema::ClassNode* b : node->bases)
        if (std::string u = type_unit(sources, b, depth + 1); !u.empty()) return u;
    return "";
}

std::string unquoted(std::string text) {
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"')
        return text.substr(1, text.size() - 2);
    return text;
}

}  // namespace

std::optional<ClassInfo> describe_class(library::Library& lib, syntax::Diagnostics& diags,
                                        const std::string& qualified) {
    sema::ClassTree tree(lib, diags);
    sema::ClassNode* node = tree.resolve_qualified(qualified);
    if (!node || !node->def) {
        diags.error("L051", {}, fmt::format("unknown class `{}`", qualified));
        return std::nullopt;
    }
    if (!tree.elaborate(node)) return std::nullopt;
    const syntax::SourceManager& sources = lib.sources();
    ClassInfo info;
    info.name = node->name;
    info.kind = kind_of(*node->def);
    info.description = node->def->description;
    if (node->def->name.span.valid() && node->def->name.span.file < sources.size()) {
        const syntax::SourceFile& f = sources.file(node->def->name.span.file);
        info.location = fmt::format("{}:{}", f.path(), f.line_col(node->def->name.span.begin).line);
    }
    for (const sema::ClassNode* b : node->bases) info.bases.push_back(b->name);
    if (node->def->form == ast::ClassDef::Form::Short)
        info.bases.push_back(one_line(source_text(sources, node->def->span)));
    for (const sema::ElementEntry& e : node->elements) {
        if (e.is_class) {
            info.classes.push_back(e.name);
            continue;
        }
        if (!e.element || e.element->kind != ast::ElementKind::Component) continue;
        const ast::Element& el = *e.element;
        ComponentInfo c;
        c.name = e.name;
        c.declaration = one_line(source_text(sources, el.span));
        c.description = el.description;
        c.is_protected = e.visibility == ast::Visibility::Protected;
        if (e.inherited && e.scope) c.declared_in = e.scope->name;
        switch (el.prefix.variability) {
        case ast::Variability::Parameter: c.variability = "parameter"; break;
        case ast::Variability::Constant: c.variability = "constant"; break;
        case ast::Variability::Discrete: c.variability = "discrete"; break;
        case ast::Variability::Continuous: break;
        }
        if (el.prefix.causality == ast::Causality::Input) c.causality = "input";
        if (el.prefix.causality == ast::Causality::Output) c.causality = "output";
        // a type that does not resolve is shown as written (flattening reports it)
        sema::ClassNode* type = tree.lookup_class(e.scope ? e.scope : node, el.type, false);
        std::string written;
        for (const ast::RefPart& p : el.type.parts)
            written += (written.empty() ? "" : ".") + p.name.text;
        c.type = type ? type->name : written;
        if (type && !tree.elaborate(type)) type = nullptr;
        if (type) {
            c.is_connector = type->restriction == ast::Restriction::Connector ||
                             type->restriction == ast::Restriction::ExpandableConnector;
            if (c.variability.empty() && type->type_prefix.variability == ast::Variability::Parameter)
                c.variability = "parameter";
            if (c.causality.empty() && type->type_prefix.causality == ast::Causality::Input)
                c.causality = "input";
            if (c.causality.empty() && type->type_prefix.causality == ast::Causality::Output)
                c.causality = "output";
        }
        const ast::Modification* mod = el.mod.get();
        c.unit = unquoted(attribute_text(sources, mod, "unit"));
        if (c.unit.empty()) c.unit = unquoted(type_unit(sources, type));
        c.min = attribute_text(sources, mod, "min");
        c.max = attribute_text(sources, mod, "max");
        c.start = attribute_text(sources, mod, "start");
        if (mod && mod->binding) c.binding = one_line(source_text(sources, mod->binding->span));
        info.components.push_back(std::move(c));
    }
    for (const std::string& m : lib.folder_member_names(*node->def))
        if (std::find(info.classes.begin(), info.classes.end(), m) == info.classes.end())
            info.classes.push_back(m);
    return info;
}

std::vector<std::pair<std::string, std::string>> member_classes(library::Library& lib,
                                                                syntax::Diagnostics& diags,
                                                                const std::string& qualified) {
    std::set<std::pair<std::string, std::string>> out;
    if (qualified.empty()) {
        for (const std::string& n : lib.top_level_names()) {
            if (n.starts_with(scope_prefix)) continue;
            ast::ClassDefPtr def = lib.top_level(n);
            out.emplace(n, def ? kind_of(*def) : "class");
        }
        return {out.begin(), out.end()};
    }
    sema::ClassTree tree(lib, diags);
    sema::ClassNode* node = tree.resolve_qualified(qualified);
    if (!node || !node->def || !tree.elaborate(node)) return {};
    for (const sema::ElementEntry& e : node->elements)
        if (e.is_class && e.visibility == ast::Visibility::Public)
            out.emplace(e.name, e.class_def ? kind_of(*e.class_def) : "class");
    for (const std::string& m : lib.folder_member_names(*node->def)) {
        ast::ClassDefPtr def = lib.folder_member(*node->def, m);
        out.emplace(m, def ? kind_of(*def) : "class");
    }
    return {out.begin(), out.end()};
}

}  // namespace lbrm::cli
