// A library root: a folder of class files, on disk or embedded in the binary.
//
// The Library sees both kinds through one small interface, so the embedded stdlib behaves
// exactly like a folder on disk: the same `X.lbr` / `X/package.lbr` / `package.order` rules, the
// same diagnostics. A disk root is listed and read on demand (a large library costs a few `stat`
// calls per class named); an embedded root is a map from relative path to text.
//
// Paths inside a root are relative and use `/` (`Lbrm/Rotational/Inertia.lbr`); `display_path`
// is what diagnostics print (`stdlib/Lbrm/Rotational/Inertia.lbr` or the disk path).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::library {

enum class EntryKind { None, File, Folder, Other };

/// Why reading a file failed (the Library turns it into a diagnostic).
enum class ReadError { None, NotFound, IsFolder, TooLarge, Unreadable };

class FolderTree {
public:
    /// A folder on disk.
    static FolderTree disk(std::string dir);
    /// An in-memory folder whose files are added with add_file; `prefix` starts display paths.
    static FolderTree embedded(std::string prefix);

    bool is_embedded() const { return embedded_; }
    const std::string& location() const { return location_; }

    void add_file(const std::string& rel, std::string text);  ///< embedded roots only
    EntryKind kind(const std::string& rel) const;
    /// The names directly inside folder `rel` ("" is the root), sorted; empty if not a folder.
    std::vector<std::string> list(const std::string& rel) const;
    /// Reads a file of at most `max_bytes` bytes.
    std::optional<std::string> read(const std::string& rel, std::size_t max_bytes,
                                    ReadError& error) const;
    std::string display_path(const std::string& rel) const;

private:
    bool embedded_ = false;
    std::string location_;  // disk folder, or the embedded prefix
    std::map<std::string, std::string> rel_to_text_;
};

/// `a/b` from `a` and `b`, with "" as the root.
std::string join_rel(const std::string& dir, const std::string& name);

/// Reads a file named by the user (not inside a library root), with the same checks.
std::optional<std::string> read_disk_file(const std::string& path, std::size_t max_bytes,
                                          ReadError& error);

}  // namespace lbrm::library
