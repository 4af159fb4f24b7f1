// `lbrm repl [FILE]`: the interactive session (repl_session.hpp) at a terminal, or a script
// read from standard input when it is not one.
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/interrupt.hpp"
#include "runtime/cli/repl/line_reader.hpp"
#include "runtime/cli/repl/repl_session.hpp"

#include <fmt/format.h>

#include <sys/ioctl.h>
#include <unistd.h>

#include <clocale>
#include <cstring>
#include <iostream>
#include <memory>

namespace lbrm::cli {

namespace {

int terminal_width() {
    winsize ws{};
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 30) return ws.ws_col;
    return 72;
}

bool utf8_locale() {
    for (const char* name : {"LC_ALL", "LC_CTYPE", "LANG"})
        if (const char* v = std::getenv(name); v && *v)
            return std::strstr(v, "UTF-8") || std::strstr(v, "utf8") || std::strstr(v, "UTF8") ||
                   std::strstr(v, "utf-8");
    return false;
}

std::string quoted(const std::string& word) { return "\"" + word + "\""; }

int run_repl(const ParsedOptions& options, CommandContext& ctx) {
    bool interactive = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO) &&
                       ctx.out.rdbuf() == std::cout.rdbuf();
    ReplSettings settings;
    settings.lib_dirs = options.values("lib");
    settings.lbrm_path = ctx.lbrm_path;
    settings.interactive = interactive;
    settings.unicode_plots = interactive && utf8_locale();
    settings.plot_width = interactive ? std::min(terminal_width(), 160) : 72;
    ReplSession session(settings, ctx.out, ctx.err);
    int failures = 0;
    if (!options.positional.empty()) {
        std::string load = "load " + quoted(options.positional[0]);
        if (auto cls = options.value("class")) load += " " + *cls;
        if (session.execute(load) == ReplSession::Outcome::Error) ++failures;
    } else if (options.has("class")) {
        if (session.execute("use " + *options.value("class")) == ReplSession::Outcome::Error)
            ++failures;
    }

    std::string history;
    if (interactive && !options.has("no-history"))
        history = options.value("history").value_or(default_history_file());
    LineReader reader(interactive, history, [&](const std::string& line, std::size_t cursor) {
        ReplSession::Completion c = session.complete(line, cursor);
        return LineReader::Completion{c.word_start, std::move(c.candidates)};
    });
    std::unique_ptr<InterruptGuard> at_prompt;  // Ctrl-C discards the line, never the session
    if (interactive) {
        at_prompt = std::make_unique<InterruptGuard>(InterruptGuard::Second::Ignored);
        ctx.out << fmt::format("lbrm {} REPL: `help` lists the commands, Tab completes, Ctrl-D "
                               "ends\n",
                               version_text().substr(5, version_text().size() - 6));
    }
    std::string line;
    for (;;) {
        ctx.out.flush();
        ctx.err.flush();
        std::string prompt = session.current_model().empty()
                                 ? "lbrm> "
                                 : fmt::format("lbrm {}> ", session.current_model());
        LineReader::Status status = reader.read(prompt, line);
        if (status == LineReader::Status::End) {
            if (interactive) ctx.out << "\n";
            break;
        }
        if (status == LineReader::Status::Interrupted) {
            ctx.out << "^C\n";
            continue;
        }
        try {
            ReplSession::Outcome outcome = session.execute(line);
            if (outcome == ReplSession::Outcome::Quit) break;
            if (outcome == ReplSession::Outcome::Error) ++failures;
        } catch (const std::bad_alloc&) {  // an error never ends the session
            ctx.err << "error: out of memory\n";
            ++failures;
        } catch (const std::exception& e) {
            ctx.err << "error: internal error: " << e.what()
                    << "\nnote: this is a bug in lbrm; please report it with the input\n";
            ++failures;
        }
    }
    ctx.out.flush();
    // a script reports whether every line worked; a person saw the errors already
    return interactive || failures == 0 ? exit_ok : exit_model;
}

}  // namespace

Command repl_command() {
    Command c;
    c.name = "repl";
    c.summary = "explore models interactively: load, inspect, set, simulate, plot";
    c.usage = "lbrm repl [FILE] [--class NAME] [--lib DIR]... [--history FILE | --no-history]";
    c.description =
        "An interactive session: load files and libraries, list classes and their components,\n"
        "parameters and connectors, read documentation (`?NAME`), check and flatten, modify\n"
        "the model (`set arm.J = 2`), simulate, print, tabulate and plot results in the\n"
        "terminal, save them, and evaluate expressions (`sin(0.3)*2`, a parameter, a stdlib\n"
        "function). `help` inside lists the commands.\n"
        "At a terminal lines are edited with libedit: history (saved in\n"
        "$XDG_STATE_HOME/lbrm/history or ~/.local/state/lbrm/history, or $LBRM_HISTORY), Tab\n"
        "completion; Ctrl-C stops a simulation (its results are kept) or discards the line,\n"
        "Ctrl-D ends. When standard input is not a terminal it is read as a script: no\n"
        "prompts; the exit code is 65 if any line failed, else 0.";
    c.options = {
        {"class", 'c', "NAME", false, "the class of FILE to load (or a library class to use)"},
        {"lib", 'L', "DIR", true, "a library folder searched after the stdlib and LBRM_PATH"},
        {"history", 0, "FILE", false, "the history file"},
        {"no-history", 0, "", false, "neither read nor save the history"},
        {"help", 'h', "", false, "show this help"},
    };
    c.min_positional = 0;
    c.max_positional = 1;
    c.run = run_repl;
    return c;
}

}  // namespace lbrm::cli
