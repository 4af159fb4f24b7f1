// The REPL's commands about models: load, lib, reload, use, classes, components, parameters,
// connectors, doc, check, flatten.
#include "lang/dae/reduce.hpp"
#include "lang/expr/value.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/syntax/parser.hpp"
#include "runtime/cli/model_input.hpp"
#include "runtime/cli/model_session.hpp"
#include "runtime/cli/repl/class_info.hpp"
#include "runtime/cli/repl/repl_internal.hpp"
#include "runtime/cli/run_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <ostream>

namespace lbrm::cli {

namespace {

bool wrong_count(syntax::Diagnostics& diags, const char* usage) {
    diags.error("L053", {}, fmt::format("usage: {}", usage));
    return false;
}

std::string quoted_description(const std::string& d) { return d.empty() ? "" : "\"" + d + "\""; }

}  // namespace

bool ReplSession::cmd_load(const Args& args, const std::string&) {
    if (args.empty() || args.size() > 2) return wrong_count(ws_->diags, "load FILE [CLASS]");
    const std::string& file = args[0];
    std::optional<std::string> wanted;
    if (args.size() == 2) wanted = args[1];
    if (std::find(files_.begin(), files_.end(), file) != files_.end()) {
        if (!rebuild()) return false;  // loaded before: read it (and the others) again
    } else {
        if (!ws_->lib.add_file(file)) return false;
        files_.push_back(file);
    }
    std::optional<std::string> cls = choose_class(ws_->lib, ws_->diags, file, wanted);
    if (!cls) return false;
    current_ = *cls;
    mods_.clear();
    model_changed();
    ast::ClassDefPtr def = find_qualified(ws_->lib, current_);
    out_ << fmt::format("{}: {} {} {}\n", file, def ? ast::restriction_keyword(def->restriction) : "class",
                        current_, def ? quoted_description(def->description) : "");
    return true;
}

bool ReplSession::cmd_lib(const Args& args, const std::string&) {
    if (args.size() != 1) return wrong_count(ws_->diags, "lib DIR");
    std::size_t before = ws_->diags.error_count();
    ws_->lib.add_directory(args[0]);
    if (ws_->diags.error_count() != before) return false;
    settings_.lib_dirs.push_back(args[0]);
    out_ << fmt::format("library folder {} added\n", args[0]);
    return true;
}

bool ReplSession::cmd_reload(const Args& args, const std::string&) {
    if (!args.empty()) return wrong_count(ws_->diags, "reload");
    bool ok = rebuild();
    if (!current_.empty() && !find_qualified(ws_->lib, current_)) {
        error("L058", fmt::format("`{}` is no longer defined; no model is current", current_));
        current_.clear();
        mods_.clear();
        return false;
    }
    out_ << fmt::format("reloaded {} file{}\n", files_.size(), files_.size() == 1 ? "" : "s");
    return ok;
}

bool ReplSession::cmd_use(const Args& args, const std::string&) {
    if (args.size() != 1) return wrong_count(ws_->diags, "use CLASS");
    std::optional<std::string> cls = resolve_class(args[0]);
    if (!cls) return false;
    current_ = *cls;
    mods_.clear();
    model_changed();
    ast::ClassDefPtr def = find_qualified(ws_->lib, current_);
    out_ << fmt::format("{} {} {}\n", def ? ast::restriction_keyword(def->restriction) : "class",
                        current_, def ? quoted_description(def->description) : "");
    return true;
}

bool ReplSession::cmd_classes(const Args& args, const std::string&) {
    if (args.size() > 1) return wrong_count(ws_->diags, "classes [PACKAGE]");
    std::string package;
    if (!args.empty()) {
        std::optional<std::string> p = resolve_class(args[0]);
        if (!p) return false;
        package = *p;
    }
    auto members = member_classes(ws_->lib, ws_->diags, package);
    if (members.empty()) out_ << (package.empty() ? "no classes\n" : package + " has no classes\n");
    std::size_t width = 0;
    for (const auto& [name, kind] : members) width = std::max(width, kind.size());
    for (const auto& [name, kind] : members)
        out_ << fmt::format("  {:<{}}  {}{}\n", kind, width, package.empty() ? "" : package + ".",
                            name);
    return true;
}

bool ReplSession::list_members(const Args& args, const char* what) {
    std::string usage = fmt::format("{} [CLASS]", what);
    if (args.size() > 1) return wrong_count(ws_->diags, usage.c_str());
    std::string cls;
    if (args.empty()) {
        if (!need_model()) return false;
        cls = current_;
    } else {
        std::optional<std::string> c = resolve_class(args[0]);
        if (!c) return false;
        cls = *c;
    }
    std::optional<ClassInfo> info = describe_class(ws_->lib, ws_->diags, cls);
    if (!info) return false;
    std::string kind = what;
    bool values = kind == "parameters" && cls == current_;
    std::vector<const ComponentInfo*> chosen;
    for (const ComponentInfo& c : info->components) {
        if ((kind == "parameters" && c.is_parameter()) || (kind == "connectors" && c.is_connector) ||
            kind == "components")
            chosen.push_back(&c);
    }
    if (chosen.empty()) {
        out_ << fmt::format("{} has no {}\n", cls, kind);
        return true;
    }
    std::size_t name_w = 0, type_w = 0;
    for (const ComponentInfo* c : chosen) {
        name_w = std::max(name_w, c->name.size());
        type_w = std::max(type_w, c->type.size());
    }
    for (const ComponentInfo* c : chosen) {
        std::string line = fmt::format("  {:<{}}  {:<{}}", c->name, name_w, c->type, type_w);
        if (kind == "parameters") {
            std::string value = c->binding.empty() ? "(no value)" : "= " + c->binding;
            if (values) {  // the value in force, with the modifications
                syntax::Diagnostics quiet(ws_->sources);
                if (auto v = value_texts({c->name}, quiet).front()) value = "= " + *v;
            }
            line += "  " + value;
        }
        if (!c->unit.empty()) line += fmt::format("  [{}]", c->unit);
        if (!c->causality.empty() && kind != "parameters") line += "  " + c->causality;
        if (c->is_protected) line += "  protected";
        if (!c->description.empty()) line += "  " + quoted_description(c->description);
        out_ << line.substr(0, line.find_last_not_of(' ') + 1) << "\n";
    }
    return true;
}

bool ReplSession::cmd_components(const Args& args, const std::string&) {
    return list_members(args, "components");
}
bool ReplSession::cmd_parameters(const Args& args, const std::string&) {
    if (args.empty()) return list_model_parameters();
    return list_members(args, "parameters");
}

bool ReplSession::list_model_parameters() {
    std::optional<flat::FlatModel> model = flatten_current();
    if (!model) return false;
    std::vector<const flat::Variable*> chosen;
    std::vector<std::string> names;
    for (const flat::Variable& v : model->variables)
        if ((v.variability == flat::Variability::Parameter ||
             v.variability == flat::Variability::Constant) &&
            !v.is_protected) {
            chosen.push_back(&v);
            names.push_back(v.name);
        }
    if (chosen.empty()) {
        out_ << fmt::format("{} has no parameters\n", current_);
        return true;
    }
    syntax::Diagnostics quiet(ws_->sources);
    std::vector<std::optional<std::string>> values = value_texts(names, quiet);
    std::vector<std::string> shown(chosen.size());
    std::size_t name_w = 0, value_w = 0;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        shown[i] = values[i].value_or("(not known before simulation)");
        name_w = std::max(name_w, names[i].size());
        value_w = std::max(value_w, shown[i].size());
    }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        std::string line = fmt::format("  {:<{}} = {:<{}}", names[i], name_w, shown[i], value_w);
        auto unit = chosen[i]->attributes.find("unit");
        if (unit != chosen[i]->attributes.end() && unit->second &&
            unit->second->kind == flat::ExprKind::Constant && unit->second->value &&
            unit->second->value->type == flat::ScalarType::String &&
            !unit->second->value->as_string().empty())
            line += fmt::format("  [{}]", unit->second->value->as_string());
        if (!chosen[i]->description.empty()) line += "  \"" + chosen[i]->description + "\"";
        out_ << trim(line).insert(0, "  ") << "\n";
    }
    return true;
}
bool ReplSession::cmd_connectors(const Args& args, const std::string&) {
    return list_members(args, "connectors");
}

std::optional<ComponentInfo> ReplSession::find_component(const std::string& path) {
    if (current_.empty()) return std::nullopt;
    syntax::Diagnostics quiet(ws_->sources);  // a path that is no component is no error here
    std::string owner = current_;
    std::size_t pos = 0;
    for (;;) {
        std::size_t dot = path.find('.', pos);
        std::string part = path.substr(pos, dot == std::string::npos ? dot : dot - pos);
        std::string bare = part.substr(0, part.find('['));
        std::optional<ClassInfo> info = describe_class(ws_->lib, quiet, owner);
        if (!info) return std::nullopt;
        auto found = std::find_if(info->components.begin(), info->components.end(),
                                  [&](const ComponentInfo& c) { return c.name == bare; });
        if (found == info->components.end()) return std::nullopt;
        if (dot == std::string::npos) return *found;
        owner = found->type;
        pos = dot + 1;
    }
}

void ReplSession::print_component_doc(const std::string& path, const ComponentInfo& c) {
    out_ << fmt::format("{}: {}\n", path, c.declaration);
    out_ << fmt::format("  type:        {}\n", c.type);
    auto field = [&](const char* label, const std::string& value) {
        if (!value.empty()) out_ << fmt::format("  {:<12} {}\n", label, value);
    };
    field("description:", c.description);
    field("unit:", c.unit);
    field("min:", c.min);
    field("max:", c.max);
    field("start:", c.start);
    field("declared in:", c.declared_in);
    if (c.is_parameter()) {
        syntax::Diagnostics quiet(ws_->sources);
        if (auto v = value_texts({path}, quiet).front()) field("value:", *v);
    }
    if (run_ && run_->table.has(path))
        if (auto v = run_->table.value_at(path, run_->table.times().back()))
            out_ << fmt::format("  final value: {} (last simulation)\n", *v);
}

bool ReplSession::print_class_doc(const std::string& qualified) {
    std::optional<ClassInfo> info = describe_class(ws_->lib, ws_->diags, qualified);
    if (!info) return false;
    out_ << fmt::format("{} {} {}\n", info->kind, info->name, quoted_description(info->description));
    if (!info->location.empty()) out_ << fmt::format("  defined at {}\n", info->location);
    for (const std::string& b : info->bases) out_ << fmt::format("  extends {}\n", b);
    auto section = [&](const char* title, auto pick) {
        std::vector<const ComponentInfo*> chosen;
        for (const ComponentInfo& c : info->components)
            if (!c.is_protected && pick(c)) chosen.push_back(&c);
        if (chosen.empty()) return;
        out_ << title << ":\n";
        for (const ComponentInfo* c : chosen) {
            std::string line = "  " + c->declaration;
            if (!c->unit.empty() && c->declaration.find("unit") == std::string::npos)
                line += fmt::format("  [{}]", c->unit);
            out_ << line << "\n";
        }
    };
    section("parameters", [](const ComponentInfo& c) { return c.is_parameter(); });
    section("connectors", [](const ComponentInfo& c) { return c.is_connector; });
    section("inputs and outputs", [](const ComponentInfo& c) {
        return !c.is_connector && !c.is_parameter() && !c.causality.empty();
    });
    section("variables and components", [](const ComponentInfo& c) {
        return !c.is_connector && !c.is_parameter() && c.causality.empty();
    });
    auto hidden = std::count_if(info->components.begin(), info->components.end(),
                                [](const ComponentInfo& c) { return c.is_protected; });
    if (hidden) out_ << fmt::format("  ({} protected components not shown)\n", hidden);
    if (!info->classes.empty()) {
        out_ << "classes:\n ";
        for (const std::string& c : info->classes) out_ << " " << c;
        out_ << "\n";
    }
    return true;
}

bool ReplSession::cmd_doc(const Args& args, const std::string&) {
    if (args.size() != 1) return wrong_count(ws_->diags, "doc NAME   (or ?NAME)");
    const std::string& name = args[0];
    if (find_qualified(ws_->lib, name)) return print_class_doc(name);
    if (std::optional<ComponentInfo> c = find_component(name)) {
        print_component_doc(name, *c);
        // a component of a model class: its class's documentation follows
        ast::ClassDefPtr def = find_qualified(ws_->lib, c->type);
        if (!def || def->restriction == ast::Restriction::Type) return true;
        out_ << "\n";
        return print_class_doc(c->type);
    }
    std::optional<std::string> relative = resolve_class(name);
    if (!relative) {
        if (!current_.empty())
            ws_->diags.note({}, fmt::format("nor is it a component of `{}`", current_));
        return false;
    }
    return print_class_doc(*relative);
}

bool ReplSession::cmd_check(const Args& args, const std::string&) {
    if (!args.empty()) return wrong_count(ws_->diags, "check");
    std::optional<flat::FlatModel> model = flatten_current();
    if (!model) return false;
    flatten::ModelCounts counts = flatten::count(*model);
    std::string name = model->name;
    std::optional<dae::Dae> reduced = reduce_model(std::move(*model), ws_->diags);
    if (!reduced || ws_->diags.has_errors()) return false;
    print_check_summary(out_, name, counts, *reduced);
    return true;
}

bool ReplSession::cmd_flatten(const Args& args, const std::string&) {
    bool reduced = args.size() == 1 && args[0] == "--reduced";
    if (!args.empty() && !reduced) return wrong_count(ws_->diags, "flatten [--reduced]");
    std::optional<flat::FlatModel> model = flatten_current();
    if (!model) return false;
    if (!reduced) {
        flatten::print_flat(*model, out_);
        return true;
    }
    std::optional<dae::Dae> dae = reduce_model(std::move(*model), ws_->diags);
    if (!dae || ws_->diags.has_errors()) return false;
    dae::print_reduced(*dae, out_);
    return true;
}

}  // namespace lbrm::cli
