// The subcommands of `lbrm`: a table of names, help texts, option specs and entry points.
//
// Each command lives in its own file (check_command.cpp, flatten_command.cpp, ...) and is listed
// in `commands()`; the dispatcher (cli.cpp) parses its options with the command's own table and
// calls it. Later issues add run, ik, export and repl the same way.
#pragma once

#include "runtime/cli/options.hpp"

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

/// What a command may touch: its output streams and the environment (injected, so tests can run
/// commands without changing the process environment).
struct CommandContext {
    std::ostream& out;
    std::ostream& err;
    std::optional<std::string> lbrm_path;  ///< the value of `LBRM_PATH`, if set
};

struct Command {
    std::string name;
    std::string summary;      ///< one line for `lbrm --help`
    std::string usage;        ///< `lbrm check FILE [options]`
    std::string description;  ///< paragraphs for `lbrm help COMMAND`
    std::vector<OptionSpec> options;
    int min_positional = 0;
    int max_positional = 0;
    int (*run)(const ParsedOptions& options, CommandContext& ctx) = nullptr;
};

/// Every command, in the order `lbrm --help` lists them.
const std::vector<Command>& commands();
const Command* find_command(const std::string& name);

// The commands (one file each).
Command check_command();
Command flatten_command();
Command run_command();
Command repl_command();
Command fk_command();
Command export_command();
Command import_command();
Command parts_command();
Command assemble_command();
Command ik_command();
Command linearize_command();

/// The options every model command shares: --class, --lib, --timings, --help.
std::vector<OptionSpec> model_options();

}  // namespace lbrm::cli
