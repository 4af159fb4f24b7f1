// Reading the REPL's input: at a terminal through libedit (line editing, history saved between
// sessions, Tab completion); otherwise plain lines from standard input, without prompts, so
// `lbrm repl < script` runs a script.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace lbrm::cli {

class LineReader {
public:
    /// Candidates for the word that starts at `word_start` and ends at the cursor.
    struct Completion {
        std::size_t word_start = 0;
        std::vector<std::string> candidates;
    };
    using Completer = std::function<Completion(const std::string& line, std::size_t cursor)>;

    /// `interactive`: edit lines with libedit; `history_file`: where the history is read from and
    /// saved to ("" = none).
    LineReader(bool interactive, std::string history_file, Completer completer);
    ~LineReader();
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    enum class Status {
        Line,         ///< `line` holds the input
        Interrupted,  ///< Ctrl-C while typing: the line was discarded
        End,          ///< end of input (Ctrl-D, or the end of the script)
    };
    Status read(const std::string& prompt, std::string& line);

private:
    bool interactive_;
    std::string history_file_;
};

/// Where the history is kept: `$LBRM_HISTORY`, else `$XDG_STATE_HOME/lbrm/history`, else
/// `~/.local/state/lbrm/history`; "" when no home is known.
std::string default_history_file();

}  // namespace lbrm::cli
