#include "runtime/cli/interrupt.hpp"

#include <csignal>

namespace lbrm::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_sigint(int) {
    g_interrupted = 1;
    // the next Ctrl-C takes the default action
    std::signal(SIGINT, SIG_DFL);
}

extern "C" void on_sigint_keep(int) { g_interrupted = 1; }

}  // namespace

InterruptGuard::InterruptGuard(Second second) {
    g_interrupted = 0;
    struct sigaction action {};
    // no SA_RESTART: a read() waiting at the REPL's prompt returns, so the line is discarded
    action.sa_handler = second == Second::EndsProcess ? on_sigint : on_sigint_keep;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_);
}

InterruptGuard::~InterruptGuard() { sigaction(SIGINT, &previous_, nullptr); }

bool InterruptGuard::requested() { return g_interrupted != 0; }

void InterruptGuard::reset() { g_interrupted = 0; }

}  // namespace lbrm::cli
