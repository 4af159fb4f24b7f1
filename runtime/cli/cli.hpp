// The `lbrm` command line: dispatch to a subcommand, `--help`, `--version`, `help COMMAND`.
//
// `run_cli` is main() without the process: it takes the arguments and streams, returns the exit
// code (exit_codes.hpp) and never throws; the unit tests call it directly.
#pragma once

#include "runtime/cli/commands.hpp"

#include <string>
#include <vector>

namespace lbrm::cli {

/// Runs `lbrm ARGS...` (`args` excludes the program name).
int run_cli(const std::vector<std::string>& args, CommandContext& ctx);

/// Prints a usage error in the diagnostics format, with its hint, and returns exit_usage.
int usage_error(CommandContext& ctx, const std::string& code, const std::string& message,
                const std::string& hint,
                const std::string& help_command);

std::string version_text();

}  // namespace lbrm::cli
