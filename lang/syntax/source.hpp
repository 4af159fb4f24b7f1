// Source text and locations.
//
// Every later structure (AST node, flat variable, flat equation) points back at the text that
// produced it through a `Span`: a file id and a byte range. Line and column are computed only when
// a diagnostic is printed, so spans stay two words wide and cheap to copy.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lbrm::syntax {

/// A half-open byte range [begin, end) in one source file.
struct Span {
    std::uint32_t file = 0;  ///< index into SourceManager; 0 is "no file" (built-in, command line)
    std::uint32_t begin = 0;
    std::uint32_t end = 0;

    bool valid() const { return file != 0; }
    /// The smallest span covering both (they must be in the same file).
    static Span cover(Span a, Span b);
};

struct LineCol {
    std::uint32_t line = 0;    ///< 1-based
    std::uint32_t column = 0;  ///< 1-based, counted in UTF-8 code points
};

class SourceFile {
public:
    SourceFile(std::string path, std::string text);

    const std::string& path() const { return path_; }
    const std::string& text() const { return text_; }
    LineCol line_col(std::uint32_t offset) const;
    /// The text of a 1-based line, without its line terminator.
    std::string_view line(std::uint32_t line) const;
    std::uint32_t line_count() const { return static_cast<std::uint32_t>(line_starts_.size()); }

private:
    std::string path_;
    std::string text_;
    std::vector<std::uint32_t> line_starts_;
};

/// Owns every source file of a run; file ids are stable for its lifetime.
class SourceManager {
public:
    SourceManager();
    std::uint32_t add(std::string path, std::string text);
    const SourceFile& file(std::uint32_t id) const { return *files_.at(id); }
    std::uint32_t size() const { return static_cast<std::uint32_t>(files_.size()); }

private:
    std::vector<std::unique_ptr<SourceFile>> files_;  // files_[0] is the empty "no file"
};

}  // namespace lbrm::syntax
