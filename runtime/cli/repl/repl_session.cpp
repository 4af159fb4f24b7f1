#include "runtime/cli/repl/repl_session.hpp"

#include "lang/expr/value.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/syntax/parser.hpp"
#include "runtime/cli/model_input.hpp"
#include "runtime/cli/options.hpp"
#include "runtime/cli/repl/repl_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>
#include <regex>

namespace lbrm::cli {

// clang-format off
const std::vector<ReplSession::CommandInfo>& ReplSession::command_table() {
    static const std::vector<CommandInfo> table = {
        {"help", "help [COMMAND]", "list the commands, or show one command's help", &ReplSession::cmd_help},
        {"load", "load FILE [CLASS]", "read a file; its class (or CLASS) becomes the current model", &ReplSession::cmd_load},
        {"lib", "lib DIR", "add a library folder to the path (as `--lib DIR`)", &ReplSession::cmd_lib},
        {"reload", "reload", "read every loaded file again (after editing them)", &ReplSession::cmd_reload},
        {"use", "use CLASS", "make a class the current model (a qualified name, e.g. Lbrm.Robots.Arms.Lbr3)", &ReplSession::cmd_use},
        {"classes", "classes [PACKAGE]", "list the top-level classes, or the classes of a package", &ReplSession::cmd_classes},
        {"components", "components [CLASS]", "list the components of the current model or of CLASS", &ReplSession::cmd_components},
        {"parameters", "parameters [CLASS]", "list the parameters, with their values for the current model", &ReplSession::cmd_parameters},
        {"connectors", "connectors [CLASS]", "list the connectors of the current model or of CLASS", &ReplSession::cmd_connectors},
        {"doc", "doc NAME   (or ?NAME)", "documentation of a class or of a component of the current model: description, declarations, units, limits", &ReplSession::cmd_doc},
        {"check", "check", "check the current model through symbolic reduction; print its sizes", &ReplSession::cmd_check},
        {"flatten", "flatten [--reduced]", "print the flat model (or the reduced DAE)", &ReplSession::cmd_flatten},
        {"set", "set MODIFICATION   (or NAME = VALUE)", "modify the current model as Modelica does: `set arm.J = 2`, `set arm.phi(start = 1, fixed = true)`", &ReplSession::cmd_set},
        {"unset", "unset NAME... | unset --all", "remove modifications made with `set`", &ReplSession::cmd_unset},
        {"settings", "settings", "list the modifications in force", &ReplSession::cmd_settings},
        {"simulate", "simulate [--stop-time T] [--tolerance TOL] [--intervals N] [-o FILE] ...", "simulate the current model (the options of `lbrm run`); the results stay in memory", &ReplSession::cmd_simulate},
        {"variables", "variables [REGEX]", "list the variables of the last simulation's results", &ReplSession::cmd_variables},
        {"print", "print NAME... [at T]", "values at the end of the last simulation, or at time T", &ReplSession::cmd_print},
        {"values", "values NAME... [--rows N] [--from T0] [--to T1]", "a table of values over time (at most N rows, default 20)", &ReplSession::cmd_values},
        {"plot", "plot NAME... [--from T0] [--to T1] [--width W] [--height H] [--ascii|--unicode]", "plot variables over time in the terminal", &ReplSession::cmd_plot},
        {"save", "save FILE.mat|FILE.csv [REGEX]...", "write the last results to a file (all variables, or those matching)", &ReplSession::cmd_save},
        {"eval", "eval EXPRESSION   (or just EXPRESSION)", "evaluate an expression in the current model's scope", &ReplSession::cmd_eval},
        {"quit", "quit   (or exit, or Ctrl-D)", "end the session", &ReplSession::cmd_quit},
        {"exit", "exit", "end the session", &ReplSession::cmd_quit},
    };
    return table;
}
// clang-format on

ReplSession::ReplSession(ReplSettings settings, std::ostream& out, std::ostream& err)
    : settings_(std::move(settings)), out_(out), err_(err) {
    rebuild();
}

ReplSession::~ReplSession() = default;

const ReplSession::CommandInfo* ReplSession::find_command(const std::string& name) const {
    for (const CommandInfo& c : command_table())
        if (name == c.name) return &c;
    return nullptr;
}

bool ReplSession::rebuild() {
    ws_ = std::make_unique<Workspace>();
    ModelInput input;
    input.lib_dirs = settings_.lib_dirs;
    input.lbrm_path = settings_.lbrm_path;
    input.embedded_stdlib = settings_.embedded_stdlib;
    setup_library_path(ws_->lib, ws_->diags, input);
    for (const std::string& f : files_) ws_->lib.add_file(f);
    scope_classes_.clear();
    model_changed();
    return report();
}

void ReplSession::model_changed() { variable_names_cache_.reset(); }

bool ReplSession::report() {
    ws_->diags.render(err_);
    bool ok = !ws_->diags.has_errors();
    ws_->diags.clear();
    return ok;
}

void ReplSession::error(const std::string& code, const std::string& message,
                        const std::string& hint) {
    ws_->diags.error(code, {}, message);
    if (!hint.empty()) ws_->diags.note({}, hint);
}

bool ReplSession::need_model() {
    if (!current_.empty()) return true;
    error("L050", "no model is loaded", "load one with `load FILE` or `use CLASS`");
    return false;
}

std::vector<std::string> ReplSession::modification_texts() const {
    std::vector<std::string> texts;
    for (const auto& [name, text] : mods_) texts.push_back(text);
    return texts;
}

std::string ReplSession::scope_class(const std::vector<std::string>& mods) {
    if (!current_.empty() && mods.empty()) return current_;
    std::string key = current_;
    for (const std::string& m : mods) key += "\n" + m;
    if (auto it = scope_classes_.find(key); it != scope_classes_.end()) return it->second;
    std::string name = fmt::format("{}{}", scope_prefix, ++scope_counter_);
    std::string text = fmt::format("model {} \"the REPL's scope\"\n", name);
    if (!current_.empty()) {
        text += fmt::format("  extends {}", current_);
        if (!mods.empty()) {
            text += "(";
            for (std::size_t i = 0; i < mods.size(); ++i)
                text += fmt::format("{}\n    {}", i ? "," : "", mods[i]);
            text += ")";
        }
        text += ";\n";
    }
    text += fmt::format("end {};\n", name);
    ws_->lib.add_embedded("<set>", std::move(text));
    scope_classes_.emplace(key, name);
    return name;
}

std::optional<flat::FlatModel> ReplSession::flatten_current() {
    if (!need_model()) return std::nullopt;
    std::optional<flat::FlatModel> model =
        flatten::flatten_class(ws_->lib, scope_class(), ws_->diags);
    if (!model) return std::nullopt;
    if (!mods_.empty()) {  // the model's own name and experiment, not the scope class's
        model->name = current_;
        if (ast::ClassDefPtr def = find_qualified(ws_->lib, current_))
            model->experiment = flatten::experiment_of(*def);
    }
    return model;
}

std::optional<std::string> ReplSession::resolve_class(const std::string& name) {
    if (find_qualified(ws_->lib, name)) return name;
    // relative to the current model's enclosing packages, innermost first
    std::string prefix = current_;
    for (;;) {
        std::size_t dot = prefix.rfind('.');
        if (dot == std::string::npos) break;
        prefix.resize(dot);
        std::string candidate = prefix + "." + name;
        if (find_qualified(ws_->lib, candidate)) return candidate;
    }
    error("L051", fmt::format("unknown class `{}`", name),
          "class names are qualified from the top: `Lbrm.Rotational.Inertia`; `classes` lists "
          "the top level");
    return std::nullopt;
}

const std::vector<std::string>& ReplSession::model_variable_names() {
    if (!variable_names_cache_) {
        std::vector<std::string> names;
        if (!current_.empty()) {
            syntax::Diagnostics quiet(ws_->sources);  // completion never prints
            if (auto model = flatten::flatten_class(ws_->lib, scope_class(), quiet))
                for (const flat::Variable& v : model->variables) names.push_back(v.name);
        }
        variable_names_cache_ = std::move(names);
    }
    return *variable_names_cache_;
}

ReplSession::Outcome ReplSession::execute(const std::string& line) {
    std::string text = trim(line);
    if (text.empty() || text.starts_with("//")) return Outcome::Ok;
    bool ok = true;
    if (text[0] == '?') {
        ok = cmd_doc(split_words(text.substr(1)).value_or(Args{}), trim(text.substr(1)));
    } else {
        std::size_t word_end = text.find_first_of(" \t");
        std::string word = text.substr(0, word_end);
        std::string rest = word_end == std::string::npos ? "" : trim(text.substr(word_end));
        static const std::regex assignment(
            R"(^[A-Za-z_][A-Za-z0-9_]*(\[[^\]]*\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[[^\]]*\])?)*\s*=[^=].*)");
        if (const CommandInfo* c = find_command(word)) {
            if (c->run == &ReplSession::cmd_quit) return Outcome::Quit;
            std::optional<Args> args = split_words(rest);
            if (!args) {
                error("L052", "unbalanced quotes");
                ok = false;
            } else {
                ok = (this->*(c->run))(*args, rest);
            }
        } else if (std::regex_match(text, assignment)) {
            ok = cmd_set({}, text);
        } else {
            ok = evaluate(text);
        }
    }
    ok = report() && ok;
    return ok ? Outcome::Ok : Outcome::Error;
}

bool ReplSession::cmd_help(const Args& args, const std::string&) {
    if (args.size() > 1) {
        error("L053", "`help` takes one command name");
        return false;
    }
    if (args.empty()) {
        out_ << "commands (a line that is not a command is an expression, evaluated in the "
                "current model):\n";
        for (const CommandInfo& c : command_table()) {
            if (std::string(c.name) == "exit") continue;
            out_ << fmt::format("  {:<11} {}\n", c.name, c.help);
        }
        out_ << "Tab completes commands, classes, components and variables; `help COMMAND` "
                "shows a command's arguments.\n";
        return true;
    }
    const CommandInfo* c = find_command(args[0]);
    if (!c) {
        std::vector<std::string> names;
        for (const CommandInfo& x : command_table()) names.emplace_back(x.name);
        std::optional<std::string> near = closest_match(args[0], names);
        error("L054", fmt::format("unknown command `{}`", args[0]),
              near ? fmt::format("did you mean `{}`?", *near) : "");
        return false;
    }
    out_ << fmt::format("usage: {}\n  {}\n", c->usage, c->help);
    return true;
}

bool ReplSession::cmd_quit(const Args&, const std::string&) { return true; }

namespace {

/// The component a modification starts with: `arm.J` of `arm.J = 2` and `arm.phi(start = 1)`.
std::string modified_name(const std::string& text) {
    std::size_t end = text.find_first_of("=(");
    return trim(text.substr(0, end));
}

}  // namespace

bool ReplSession::cmd_set(const Args&, const std::string& rest) {
    if (!need_model()) return false;
    std::string text = trim(rest);
    if (text.ends_with(";")) text = trim(text.substr(0, text.size() - 1));
    if (text.empty()) {
        error("L055", "`set` needs a modification", "e.g. `set arm.J = 2` or "
                                                    "`set arm.phi(start = 1, fixed = true)`");
        return false;
    }
    std::string name = modified_name(text);
    std::vector<std::pair<std::string, std::string>> changed = mods_;
    auto same = std::find_if(changed.begin(), changed.end(),
                             [&](const auto& m) { return m.first == name; });
    if (same != changed.end()) same->second = text;
    else changed.emplace_back(name, text);
    std::vector<std::string> texts;
    for (const auto& [n, t] : changed) texts.push_back(t);
    // instantiate with the new modification: unknown names, wrong types, final and
    // structural problems are reported now, and the set is refused
    if (!flatten::instantiate_class(ws_->lib, scope_class(texts), ws_->diags)) {
        ws_->diags.note({}, "the modification was not made");
        return false;
    }
    mods_ = std::move(changed);
    model_changed();
    // show the value a parameter now has
    if (text.find('(') == std::string::npos) {
        syntax::Diagnostics quiet(ws_->sources);
        if (auto v = value_texts({name}, quiet).front()) {
            out_ << fmt::format("{} = {}\n", name, *v);
            return true;
        }
    }
    out_ << fmt::format("set {}\n", text);
    return true;
}

bool ReplSession::cmd_unset(const Args& args, const std::string&) {
    if (args.empty()) {
        error("L055", "`unset` needs the names of modifications, or `--all`",
              "`settings` lists them");
        return false;
    }
    if (args.size() == 1 && args[0] == "--all") {
        mods_.clear();
        model_changed();
        return true;
    }
    bool ok = true;
    for (const std::string& name : args) {
        auto it = std::find_if(mods_.begin(), mods_.end(),
                               [&](const auto& m) { return m.first == name; });
        if (it == mods_.end()) {
            std::vector<std::string> names;
            for (const auto& m : mods_) names.push_back(m.first);
            std::optional<std::string> near = closest_match(name, names);
            error("L056", fmt::format("`{}` was not set", name),
                  near ? fmt::format("did you mean `{}`?", *near) : "`settings` lists them");
            ok = false;
            continue;
        }
        mods_.erase(it);
    }
    model_changed();
    return ok;
}

bool ReplSession::cmd_settings(const Args&, const std::string&) {
    if (current_.empty()) {
        out_ << "no model is loaded\n";
        return true;
    }
    out_ << fmt::format("model {}\n", current_);
    if (mods_.empty()) out_ << "  no modifications\n";
    for (const auto& [name, text] : mods_) out_ << fmt::format("  {}\n", text);
    return true;
}

bool ReplSession::cmd_eval(const Args&, const std::string& rest) {
    if (trim(rest).empty()) {
        error("L057", "`eval` needs an expression");
        return false;
    }
    return evaluate(rest);
}

std::vector<std::optional<std::string>> ReplSession::value_texts(
    const std::vector<std::string>& texts, syntax::Diagnostics& diags) {
    std::vector<flat::EnumType> enums;
    std::vector<std::optional<expr::Value>> found = flatten::evaluate_texts_in_class(
        ws_->lib, scope_class(), texts, "<input>", diags, &enums);
    std::vector<std::optional<std::string>> values(texts.size());
    for (std::size_t k = 0; k < found.size(); ++k)
        if (found[k]) values[k] = expr::to_string(*found[k], &enums);
    return values;
}

bool ReplSession::evaluate(const std::string& text) {
    std::uint32_t file = ws_->sources.add("<input>", text);
    ast::ExprPtr e = syntax::parse_expression(ws_->sources, file, ws_->diags);
    if (!e) {  // perhaps a command misspelt
        std::string word = text.substr(0, text.find_first_of(" \t"));
        std::vector<std::string> names;
        for (const CommandInfo& c : command_table()) names.emplace_back(c.name);
        if (auto near = closest_match(word, names); near && *near != word)
            ws_->diags.note({}, fmt::format("not an expression; did you mean the command `{}`?",
                                            *near));
        return false;
    }
    std::vector<flat::EnumType> enums;
    std::optional<expr::Value> v =
        flatten::evaluate_in_class(ws_->lib, scope_class(), {e.get()}, ws_->diags, &enums).front();
    if (v) {
        out_ << expr::to_string(*v, &enums) << "\n";
        return true;
    }
    if (run_ && run_->table.has(trim(text)))
        ws_->diags.note({}, fmt::format("`{}` changes in time: `print {}` shows its value at the "
                                        "end of the last simulation",
                                        trim(text), trim(text)));
    return false;
}

}  // namespace lbrm::cli
