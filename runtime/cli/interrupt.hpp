// Ctrl-C during a run: the first SIGINT sets a flag that the simulation polls between steps, so
// the run stops cleanly and the result file keeps its rows; a second SIGINT ends the process at
// once (the default action), for a run that does not reach a poll. The REPL keeps the flag for
// every SIGINT instead (ending the process would lose the session), and also uses it at its
// prompt, where a Ctrl-C discards the line being typed.
#pragma once

#include <csignal>

namespace lbrm::cli {

/// Installs the handler for the life of the object; restores the previous one after.
class InterruptGuard {
public:
    enum class Second { EndsProcess, Ignored };
    explicit InterruptGuard(Second second = Second::EndsProcess);
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;
    static bool requested();
    /// Forgets a Ctrl-C seen so far.
    static void reset();

private:
    struct sigaction previous_ {};
};

}  // namespace lbrm::cli
