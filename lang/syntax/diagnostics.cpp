#include "lang/syntax/diagnostics.hpp"

#include <fmt/format.h>

#include <ostream>

namespace lbrm::syntax {

namespace {

const char* severity_name(Severity s) {
    switch (s) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
    }
    return "error";
}

std::string location(const SourceManager& sources, Span span) {
    if (!span.valid() || span.file >= sources.size()) return {};
    const SourceFile& f = sources.file(span.file);
    LineCol lc = f.line_col(span.begin);
    return fmt::format("{}:{}:{}", f.path(), lc.line, lc.column);
}

// Prints the source line with a caret under the span's first character and tildes under the rest
// of it (up to the end of that line). Tabs are kept so the caret lines up.
void print_excerpt(std::ostream& out, const SourceManager& sources, Span span) {
    if (!span.valid() || span.file >= sources.size()) return;
    const SourceFile& f = sources.file(span.file);
    LineCol lc = f.line_col(span.begin);
    std::string_view text = f.line(lc.line);
    // keep excerpts readable for minified or binary input
    constexpr std::size_t max_width = 200;
    std::string shown;
    std::size_t cp = 0;
    std::size_t caret_col = lc.column - 1;
    for (std::size_t i = 0; i < text.size() && cp < max_width; ++i) {
        unsigned char c = static_cast<unsigned char>(text[i]);
        if ((c & 0xC0) != 0x80) ++cp;
        shown += (c < 0x20 && c != '\t') ? ' ' : static_cast<char>(c);
    }
    std::string gutter = fmt::format("{:>5}", lc.line);
    out << gutter << " | " << shown << '\n';
    std::string marks;
    for (std::size_t i = 0, col = 0; col < caret_col && i < shown.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(shown[i]);
        if ((c & 0xC0) == 0x80) continue;
        marks += shown[i] == '\t' ? '\t' : ' ';
        ++col;
    }
    std::size_t width = 1;
    LineCol end_lc = f.line_col(span.end > span.begin ? span.end : span.begin + 1);
    if (end_lc.line == lc.line && end_lc.column > lc.column) width = end_lc.column - lc.column;
    if (caret_col + width > max_width) width = caret_col < max_width ? max_width - caret_col : 1;
    marks += '^';
    marks.append(width > 1 ? width - 1 : 0, '~');
    out << std::string(gutter.size(), ' ') << " | " << marks << '\n';
}

}  // namespace

Diagnostic& Diagnostics::error(std::string code, Span span, std::string message) {
    ++error_count_;
    if (list_.size() >= max_errors_) {
        overflow_ = Diagnostic{};
        return overflow_;
    }
    list_.push_back(Diagnostic{Severity::Error, std::move(code), span, std::move(message), {}});
    return list_.back();
}

Diagnostic& Diagnostics::warning(std::string code, Span span, std::string message) {
    if (list_.size() >= max_errors_) {
        overflow_ = Diagnostic{};
        return overflow_;
    }
    list_.push_back(Diagnostic{Severity::Warning, std::move(code), span, std::move(message), {}});
    return list_.back();
}

void Diagnostics::note(Span span, std::string message) {
    if (list_.empty()) return;
    list_.back().notes.push_back(DiagnosticNote{span, std::move(message)});
}

void Diagnostics::render_one(std::ostream& out, const SourceManager& sources, const Diagnostic& d) {
    std::string loc = location(sources, d.span);
    if (!loc.empty()) out << loc << ": ";
    out << severity_name(d.severity) << ": " << d.message;
    if (!d.code.empty()) out << " [" << d.code << "]";
    out << '\n';
    print_excerpt(out, sources, d.span);
    for (const DiagnosticNote& n : d.notes) {
        out << "note: " << n.message;
        std::string nloc = location(sources, n.span);
        if (!nloc.empty()) out << " at " << nloc;  // "previous declaration at f.lbr:3:7"
        out << '\n';
    }
}

void Diagnostics::render(std::ostream& out) const {
    for (const Diagnostic& d : list_) render_one(out, sources_, d);
    if (error_count_ > max_errors_)
        out << "note: " << (error_count_ - max_errors_) << " more errors not shown\n";
}

}  // namespace lbrm::syntax
