#include "lang/library/folder_tree.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <system_error>

namespace lbrm::library {

namespace fs = std::filesystem;

std::string join_rel(const std::string& dir, const std::string& name) {
    if (dir.empty()) return name;
    return dir + "/" + name;
}

FolderTree FolderTree::disk(std::string dir) {
    FolderTree t;
    t.embedded_ = false;
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    t.location_ = std::move(dir);
    return t;
}

FolderTree FolderTree::embedded(std::string prefix) {
    FolderTree t;
    t.embedded_ = true;
    t.location_ = std::move(prefix);
    return t;
}

void FolderTree::add_file(const std::string& rel, std::string text) {
    rel_to_text_[rel] = std::move(text);
}

std::string FolderTree::display_path(const std::string& rel) const {
    if (location_.empty()) return rel;
    if (rel.empty()) return location_;
    if (location_ == "/") return "/" + rel;
    return location_ + "/" + rel;
}

EntryKind FolderTree::kind(const std::string& rel) const {
    if (embedded_) {
        if (rel.empty()) return EntryKind::Folder;
        if (rel_to_text_.count(rel)) return EntryKind::File;
        // a folder exists if some file lies below it
        std::string prefix = rel + "/";
        auto it = rel_to_text_.lower_bound(prefix);
        if (it != rel_to_text_.end() && it->first.compare(0, prefix.size(), prefix) == 0)
            return EntryKind::Folder;
        return EntryKind::None;
    }
    std::error_code ec;
    fs::file_status st = fs::status(display_path(rel), ec);
    if (ec || st.type() == fs::file_type::not_found) return EntryKind::None;
    if (st.type() == fs::file_type::directory) return EntryKind::Folder;
    if (st.type() == fs::file_type::regular) return EntryKind::File;
    return EntryKind::Other;
}

std::vector<std::string> FolderTree::list(const std::string& rel) const {
    std::vector<std::string> names;
    if (embedded_) {
        std::string prefix = rel.empty() ? "" : rel + "/";
        for (auto it = rel_to_text_.lower_bound(prefix); it != rel_to_text_.end(); ++it) {
            if (it->first.compare(0, prefix.size(), prefix) != 0) break;
            std::string rest = it->first.substr(prefix.size());
            std::string first = rest.substr(0, rest.find('/'));
            if (names.empty() || names.back() != first) names.push_back(first);
        }
    } else {
        std::error_code ec;
        fs::directory_iterator it(display_path(rel), ec), end;
        for (; !ec && it != end; it.increment(ec)) names.push_back(it->path().filename().string());
    }
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    return names;
}

std::optional<std::string> FolderTree::read(const std::string& rel, std::size_t max_bytes,
                                            ReadError& error) const {
    error = ReadError::None;
    if (!embedded_) return read_disk_file(display_path(rel), max_bytes, error);
    auto it = rel_to_text_.find(rel);
    if (it == rel_to_text_.end()) {
        error = kind(rel) == EntryKind::Folder ? ReadError::IsFolder : ReadError::NotFound;
        return std::nullopt;
    }
    if (it->second.size() > max_bytes) {
        error = ReadError::TooLarge;
        return std::nullopt;
    }
    return it->second;
}

std::optional<std::string> read_disk_file(const std::string& path, std::size_t max_bytes,
                                          ReadError& error) {
    error = ReadError::None;
    std::error_code ec;
    fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found) {
        error = ReadError::NotFound;
        return std::nullopt;
    }
    if (st.type() == fs::file_type::directory) {
        error = ReadError::IsFolder;
        return std::nullopt;
    }
    if (ec) {
        error = ReadError::Unreadable;
        return std::nullopt;
    }
    if (st.type() == fs::file_type::regular) {
        auto size = fs::file_size(path, ec);
        if (!ec && size > max_bytes) {
            error = ReadError::TooLarge;
            return std::nullopt;
        }
    }
    // Read with a cap, so a device or a pipe that never ends cannot exhaust memory.
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
    if (!f) {
        error = ReadError::Unreadable;
        return std::nullopt;
    }
    std::string text;
    char buf[1 << 16];
    for (;;) {
        std::size_t n = std::fread(buf, 1, sizeof buf, f.get());
        if (n == 0) break;
        if (text.size() + n > max_bytes) {
            error = ReadError::TooLarge;
            return std::nullopt;
        }
        text.append(buf, n);
    }
    if (std::ferror(f.get())) {
        error = ReadError::Unreadable;
        return std::nullopt;
    }
    return text;
}

}  // namespace lbrm::library
