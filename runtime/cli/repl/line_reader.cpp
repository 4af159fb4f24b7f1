#include "runtime/cli/repl/line_reader.hpp"

#include "runtime/cli/interrupt.hpp"

#include <editline/readline.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

namespace lbrm::cli {

namespace {

// libedit's readline interface is C with global state: one reader at a time.
LineReader::Completer* g_completer = nullptr;
std::vector<std::string> g_matches;
// the word breaks of ReplSession::complete, so libedit's word is ours
char g_word_breaks[] = " \t(),=+-*^<>{};?";

char* next_match(const char*, int state) {
    static std::size_t index = 0;
    if (state == 0) index = 0;
    if (index >= g_matches.size()) return nullptr;
    return strdup(g_matches[index++].c_str());
}

char** attempt_completion(const char* text, int start, int end) {
    rl_attempted_completion_over = 1;  // no file-name completion in place of ours
    g_matches.clear();
    if (!g_completer) return nullptr;
    std::string line = rl_line_buffer ? rl_line_buffer : "";
    LineReader::Completion c = (*g_completer)(line, static_cast<std::size_t>(end));
    auto offset = static_cast<std::size_t>(start) > c.word_start
                      ? static_cast<std::size_t>(start) - c.word_start
                      : 0;
    for (const std::string& m : c.candidates)
        if (m.size() >= offset) g_matches.push_back(m.substr(offset));
    if (g_matches.empty()) return nullptr;
    // a package, a component with members or a folder goes on after the completion
    char last = g_matches.size() == 1 ? g_matches[0].back() : ' ';
    rl_completion_append_character = last == '.' || last == '/' ? '\0' : ' ';
    return rl_completion_matches(text, next_match);
}

/// Reads a key; a Ctrl-C (SIGINT without SA_RESTART interrupts read()) ends the line.
int read_key(FILE*) {
    for (;;) {
        unsigned char c = 0;
        ssize_t n = ::read(STDIN_FILENO, &c, 1);
        if (n == 1) return c;
        if (n < 0 && errno == EINTR) {
            if (InterruptGuard::requested()) return EOF;
            continue;
        }
        return EOF;
    }
}

}  // namespace

std::string default_history_file() {
    if (const char* h = std::getenv("LBRM_HISTORY")) return h;
    std::filesystem::path dir;
    if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) dir = x;
    else if (const char* home = std::getenv("HOME"); home && *home)
        dir = std::filesystem::path(home) / ".local" / "state";
    else return "";
    return (dir / "lbrm" / "history").string();
}

LineReader::LineReader(bool interactive, std::string history_file, Completer completer)
    : interactive_(interactive), history_file_(std::move(history_file)) {
    if (!interactive_) return;
    static Completer stored;
    stored = std::move(completer);
    g_completer = &stored;
    rl_readline_name = "lbrm";  // `lbrm:` lines of ~/.editrc apply
    rl_attempted_completion_function = attempt_completion;
    rl_completer_word_break_characters = g_word_breaks;
    rl_getc_function = read_key;
    using_history();
    stifle_history(2000);
    if (!history_file_.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(history_file_).parent_path(), ec);
        read_history(history_file_.c_str());
    }
}

LineReader::~LineReader() {
    if (!interactive_) return;
    if (!history_file_.empty()) write_history(history_file_.c_str());
    g_completer = nullptr;
}

LineReader::Status LineReader::read(const std::string& prompt, std::string& line) {
    line.clear();
    if (!interactive_) {
        if (!std::getline(std::cin, line)) return Status::End;
        return Status::Line;
    }
    InterruptGuard::reset();
    char* text = readline(prompt.c_str());
    if (InterruptGuard::requested()) {
        InterruptGuard::reset();
        std::free(text);
        return Status::Interrupted;
    }
    if (!text) return Status::End;
    line = text;
    std::free(text);
    if (line.find_first_not_of(" \t") != std::string::npos) {
        HIST_ENTRY* last = history_length > 0 ? history_get(history_base + history_length - 1)
                                              : nullptr;
        if (!last || line != last->line) {
            add_history(line.c_str());
            // saved at once, so a session that is killed keeps its history
            if (!history_file_.empty()) write_history(history_file_.c_str());
        }
    }
    return Status::Line;
}

}  // namespace lbrm::cli
