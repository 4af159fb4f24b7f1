// Diagnostics: the one format every phase reports in.
//
//   examples/arm2.lbr:14:12: error: unknown class `Revolut` [S003]
//      14 |   joint1 : Revolut(axis = {0, 0, 1});
//         |            ^~~~~~~
//   note: did you mean `Revolute`? declared at stdlib/.../joints.lbr:3:7
//
// A note with a span prints its message, then " at " and the location: write notes so that
// reads well ("previous declaration", "did you mean `Revolute`? declared").
//
// Messages are lowercase, without a trailing period, with code in backticks. The code's letter
// names the phase (P parse, S sema, F flatten, G graph, R reduce, N numeric); every code is listed
// with a one-line summary in diagnostic_codes.def, and a test checks that each one is exercised.
// Constructs outside the supported subset are errors whose message starts with "unsupported: ".
#pragma once

#include "lang/syntax/source.hpp"

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace lbrm::syntax {

enum class Severity { Error, Warning, Note };

struct DiagnosticNote {
    Span span;  ///< may be invalid: then the note has no location
    std::string message;
};

struct Diagnostic {
    Severity severity = Severity::Error;
    std::string code;  ///< e.g. "S003"
    Span span;         ///< may be invalid for whole-run errors
    std::string message;
    std::vector<DiagnosticNote> notes;
};

/// Collects diagnostics of a run. Phases keep going after an error where they can, so one run
/// reports several problems; past `max_errors` further errors are counted but not stored.
class Diagnostics {
public:
    explicit Diagnostics(const SourceManager& sources, std::size_t max_errors = 50)
        : sources_(sources), max_errors_(max_errors) {}

    /// Report; the returned reference may be used to attach notes (valid until the next report).
    Diagnostic& error(std::string code, Span span, std::string message);
    Diagnostic& warning(std::string code, Span span, std::string message);
    void note(Span span, std::string message);  ///< attaches to the last report

    std::size_t error_count() const { return error_count_; }
    bool has_errors() const { return error_count_ != 0; }
    const std::vector<Diagnostic>& all() const { return list_; }
    /// The files the spans refer to (e.g. to resolve a path relative to the file of a call).
    const SourceManager& sources() const { return sources_; }

    /// Forgets every report (a REPL prints each command's reports, then starts afresh).
    void clear() {
        list_.clear();
        error_count_ = 0;
    }

    /// Prints every diagnostic in the format above (with a summary line when errors were dropped).
    void render(std::ostream& out) const;
    static void render_one(std::ostream& out, const SourceManager& sources, const Diagnostic& d);

private:
    const SourceManager& sources_;
    std::size_t max_errors_;
    std::size_t error_count_ = 0;
    std::vector<Diagnostic> list_;
    Diagnostic overflow_;  // sink for reports past the limit
};

}  // namespace lbrm::syntax
