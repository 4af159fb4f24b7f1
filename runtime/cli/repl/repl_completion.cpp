// Tab completion: what the word being typed can become, from where it stands in the line (a
// command name first; after `load` a file, after `use` a class, after `plot` a result
// variable, ...). Dotted names complete one part at a time: `arm.` offers `arm.J`, `arm.flange_a.`.
#include "runtime/cli/repl/class_info.hpp"
#include "runtime/cli/repl/repl_internal.hpp"
#include "runtime/cli/run_settings.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

namespace lbrm::cli {

namespace {

/// The names of `all` that start with `word`, each cut after the next `.` past `word` (so a
/// path completes one part at a time).
void add_path_parts(std::set<std::string>& out, const std::vector<std::string>& all,
                    const std::string& word) {
    for (const std::string& name : all) {
        if (!name.starts_with(word)) continue;
        std::size_t dot = name.find('.', word.size());
        out.insert(dot == std::string::npos ? name : name.substr(0, dot + 1));
    }
}

void add_words(std::set<std::string>& out, const std::vector<std::string>& all,
               const std::string& word) {
    for (const std::string& w : all)
        if (w.starts_with(word)) out.insert(w);
}

/// Files and folders starting with `word`; folders end in `/`. `extensions` empty: any file.
void add_files(std::set<std::string>& out, const std::string& word,
               const std::vector<std::string>& extensions, bool folders_only) {
    namespace fs = std::filesystem;
    std::size_t slash = word.rfind('/');
    std::string dir = slash == std::string::npos ? "" : word.substr(0, slash + 1);
    std::string prefix = slash == std::string::npos ? word : word.substr(slash + 1);
    std::error_code ec;
    fs::directory_iterator it(dir.empty() ? fs::path(".") : fs::path(dir), ec), end;
    for (; !ec && it != end; it.increment(ec)) {
        std::string name = it->path().filename().string();
        if (!name.starts_with(prefix) || (name.starts_with(".") && !prefix.starts_with(".")))
            continue;
        std::error_code e2;
        if (it->is_directory(e2)) {
            out.insert(dir + name + "/");
            continue;
        }
        if (folders_only) continue;
        std::string ext = it->path().extension().string();
        if (extensions.empty() ||
            std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
            out.insert(dir + name);
    }
}

/// The builtin functions an expression can call.
const std::vector<std::string>& builtin_functions() {
    static const std::vector<std::string> names = {
        "abs",   "acos",     "asin",     "atan",   "atan2",  "ceil",  "cos",   "cosh",
        "cross", "diagonal", "div",      "exp",    "fill",   "floor", "identity", "integer",
        "linspace", "log",   "log10",    "max",    "min",    "mod",   "ndims", "ones",
        "product", "rem",    "sign",     "sin",    "sinh",   "size",  "skew",  "sqrt",
        "sum",   "tan",      "tanh",     "transpose", "zeros",
    };
    return names;
}

}  // namespace

ReplSession::Completion ReplSession::complete(const std::string& line, std::size_t cursor) {
    std::string before = line.substr(0, std::min(cursor, line.size()));
    // a word is a name with dots and subscripts, or a path; operators and brackets end it
    std::size_t start = before.find_last_of(" \t(),=+-*^<>{};?");
    start = start == std::string::npos ? 0 : start + 1;
    // an option (`--stop-time`) keeps its dashes
    std::size_t dashes = start;
    while (dashes > 0 && before[dashes - 1] == '-') --dashes;
    if (dashes < start && (dashes == 0 || before[dashes - 1] == ' ' || before[dashes - 1] == '\t'))
        start = dashes;
    std::string word = before.substr(start);
    std::vector<std::string> words_before = split_words(before.substr(0, start)).value_or(Args{});
    std::string first = words_before.empty() ? "" : words_before[0];
    bool first_word = words_before.empty();
    std::size_t arg_index = words_before.empty() ? 0 : words_before.size() - 1;
    if (trim(before).starts_with("?")) {  // `?name`: documentation
        first = "doc";
        first_word = false;
    }

    std::set<std::string> out;
    auto classes = [&]() {
        std::size_t dot = word.rfind('.');
        std::string package = dot == std::string::npos ? "" : word.substr(0, dot);
        std::string prefix = dot == std::string::npos ? "" : package + ".";
        syntax::Diagnostics quiet(ws_->sources);
        for (const auto& [name, kind] : member_classes(ws_->lib, quiet, package)) {
            std::string full = prefix + name;
            if (!full.starts_with(word)) continue;
            out.insert(kind == "package" ? full + "." : full);
        }
    };
    auto components = [&]() { add_path_parts(out, model_variable_names(), word); };
    auto results = [&]() {
        if (!run_) return;
        std::vector<std::string> names = run_->table.names();
        names.push_back("time");
        add_path_parts(out, names, word);
    };

    if (first_word) {
        for (const CommandInfo& c : command_table())
            if (std::string(c.name).starts_with(word)) out.insert(c.name);
        components();
    } else if (first == "load") {
        add_files(out, word, {".lbr", ".mo"}, false);
    } else if (first == "lib") {
        add_files(out, word, {}, true);
    } else if (first == "save") {
        if (arg_index == 0) add_files(out, word, {".mat", ".csv"}, false);
        else results();
    } else if (first == "use" || first == "classes" || first == "components" ||
               first == "parameters" || first == "connectors") {
        classes();
    } else if (first == "doc") {
        classes();
        components();
    } else if (first == "set") {
        components();
    } else if (first == "unset") {
        std::vector<std::string> names = {"--all"};
        for (const auto& m : mods_) names.push_back(m.first);
        add_words(out, names, word);
    } else if (first == "print" || first == "values" || first == "plot" ||
               first == "variables") {
        if (word.starts_with("-")) {
            add_words(out, {"--from", "--to", "--rows", "--width", "--height", "--ascii",
                            "--unicode"},
                      word);
        } else {
            results();
        }
    } else if (first == "simulate") {
        std::vector<std::string> names;
        for (const OptionSpec& o : simulation_options()) names.push_back("--" + o.name);
        add_words(out, names, word);
    } else if (first == "help") {
        for (const CommandInfo& c : command_table())
            if (std::string(c.name).starts_with(word)) out.insert(c.name);
    } else {  // an expression (or `eval`)
        components();
        if (!word.empty()) {
            add_words(out, builtin_functions(), word);
            classes();
        }
    }
    Completion c;
    c.word_start = start;
    c.candidates.assign(out.begin(), out.end());
    return c;
}

}  // namespace lbrm::cli
