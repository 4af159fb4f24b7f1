// The exit codes of `lbrm`, after BSD sysexits.h as Crafting Interpreters uses them.
#pragma once

namespace lbrm::cli {

enum ExitCode : int {
    exit_ok = 0,
    exit_usage = 64,     ///< EX_USAGE: bad command line (unknown command or option, missing FILE)
    exit_model = 65,     ///< EX_DATAERR: the model or its files have errors
    exit_internal = 70,  ///< EX_SOFTWARE: run-time or internal error (out of memory, a bug)
    exit_io = 74,        ///< EX_IOERR: an output file cannot be written
};

}  // namespace lbrm::cli
