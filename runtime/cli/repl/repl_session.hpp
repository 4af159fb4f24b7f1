// The state of one `lbrm repl` session and its commands, apart from the terminal: a line in,
// text out (line_reader.hpp does the editing, repl_command.cpp the loop). Tests drive it
// directly.
//
// The session holds the library path, the files loaded, the current model, the modifications
// made with `set` and the results of the last simulation. Modifications are Modelica's own: the
// current model with modifications is the class `model __repl_scope_N extends Current(mods);
// end __repl_scope_N;`, so `set` accepts any element modification (`arm.J = 2`,
// `arm.phi(start = 1, fixed = true)`) with the language's meaning and checks, and an expression
// typed at the prompt is evaluated in that class (its parameters, with the modifications).
//
// The commands are split by topic: repl_session.cpp (the table, help, expressions, set),
// repl_model_commands.cpp (load, classes, documentation, check, flatten),
// repl_result_commands.cpp (simulate, print, values, plot, save), repl_completion.cpp (Tab).
#pragma once

#include "lang/flatten/flat_model.hpp"
#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"
#include "runtime/cli/repl/class_info.hpp"
#include "runtime/cli/repl/result_table.hpp"

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

struct ReplSettings {
    std::vector<std::string> lib_dirs;       ///< `--lib DIR` folders
    std::optional<std::string> lbrm_path;    ///< `LBRM_PATH`
    bool embedded_stdlib = true;
    bool interactive = false;                ///< a person at a terminal (progress bar, Ctrl-C)
    bool unicode_plots = false;              ///< braille plots (a UTF-8 terminal)
    int plot_width = 72;                     ///< characters (the terminal's width)
};

class ReplSession {
public:
    enum class Outcome { Ok, Error, Quit };

    ReplSession(ReplSettings settings, std::ostream& out, std::ostream& err);
    ~ReplSession();

    /// Runs one input line (a command or an expression); never throws for bad input.
    Outcome execute(const std::string& line);

    /// Tab completion: the candidates for the word of `line` that ends at `cursor`, as whole
    /// words (the part before `word_start` is kept).
    struct Completion {
        std::size_t word_start = 0;
        std::vector<std::string> candidates;  ///< sorted, unique
    };
    Completion complete(const std::string& line, std::size_t cursor);

    /// The name of the current model ("" if none), for the prompt.
    const std::string& current_model() const { return current_; }

private:
    struct Workspace;
    struct LastRun;
    using Args = std::vector<std::string>;
    struct CommandInfo {
        const char* name;
        const char* usage;
        const char* help;
        bool (ReplSession::*run)(const Args& args, const std::string& rest);
    };
    static const std::vector<CommandInfo>& command_table();
    const CommandInfo* find_command(const std::string& name) const;

    // repl_session.cpp
    bool cmd_help(const Args& args, const std::string& rest);
    bool cmd_quit(const Args& args, const std::string& rest);
    bool cmd_set(const Args& args, const std::string& rest);
    bool cmd_unset(const Args& args, const std::string& rest);
    bool cmd_settings(const Args& args, const std::string& rest);
    bool cmd_eval(const Args& args, const std::string& rest);
    bool evaluate(const std::string& text);
    /// Each text (an expression) evaluated in the scope class, as printed; nullopt where it has
    /// no value. Errors go to `diags` (a quiet one for listings).
    std::vector<std::optional<std::string>> value_texts(const std::vector<std::string>& texts,
                                                        syntax::Diagnostics& diags);
    bool list_model_parameters();
    // repl_model_commands.cpp
    bool cmd_load(const Args& args, const std::string& rest);
    bool cmd_lib(const Args& args, const std::string& rest);
    bool cmd_reload(const Args& args, const std::string& rest);
    bool cmd_use(const Args& args, const std::string& rest);
    bool cmd_classes(const Args& args, const std::string& rest);
    bool cmd_components(const Args& args, const std::string& rest);
    bool cmd_parameters(const Args& args, const std::string& rest);
    bool cmd_connectors(const Args& args, const std::string& rest);
    bool cmd_doc(const Args& args, const std::string& rest);
    bool cmd_check(const Args& args, const std::string& rest);
    bool cmd_flatten(const Args& args, const std::string& rest);
    bool list_members(const Args& args, const char* what);
    /// The component a dotted path names in the current model (through the components'
    /// classes), if it is one.
    std::optional<ComponentInfo> find_component(const std::string& path);
    void print_component_doc(const std::string& path, const ComponentInfo& c);
    bool print_class_doc(const std::string& qualified);
    // repl_result_commands.cpp
    bool cmd_simulate(const Args& args, const std::string& rest);
    bool cmd_variables(const Args& args, const std::string& rest);
    bool cmd_print(const Args& args, const std::string& rest);
    bool cmd_values(const Args& args, const std::string& rest);
    bool cmd_plot(const Args& args, const std::string& rest);
    bool cmd_save(const Args& args, const std::string& rest);
    bool need_results();
    std::optional<std::vector<std::string>> result_names(const Args& names);

    // shared helpers (repl_session.cpp)
    /// Rebuilds the library (path and loaded files) from scratch, so edited files are re-read.
    bool rebuild();
    /// The class that stands for the current model with its modifications (the model itself
    /// when there are none; an empty scope class when no model is loaded).
    std::string scope_class(const std::vector<std::string>& mods);
    std::string scope_class() { return scope_class(modification_texts()); }
    std::vector<std::string> modification_texts() const;
    /// The current model flattened (with modifications, named and with the experiment of the
    /// model itself); nullopt after an error.
    std::optional<flat::FlatModel> flatten_current();
    bool need_model();
    /// Prints and forgets the diagnostics; true if there was no error.
    bool report();
    void error(const std::string& code, const std::string& message, const std::string& hint = "");
    /// A class by a name as typed: qualified, or relative to the current model's package.
    std::optional<std::string> resolve_class(const std::string& name);
    /// The flat variable names of the current model (cached until the model changes).
    const std::vector<std::string>& model_variable_names();
    void model_changed();

    ReplSettings settings_;
    std::ostream& out_;
    std::ostream& err_;
    std::unique_ptr<Workspace> ws_;
    std::vector<std::string> files_;
    std::string current_;  ///< qualified class name of the current model
    /// `set` modifications: the name they start with and their text, in order
    std::vector<std::pair<std::string, std::string>> mods_;
    std::unique_ptr<LastRun> run_;
    int scope_counter_ = 0;
    std::map<std::string, std::string> scope_classes_;  ///< model + modifications -> class
    std::optional<std::vector<std::string>> variable_names_cache_;
};

}  // namespace lbrm::cli
