// A fresh temporary folder for one test, removed with everything in it at the end.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace lbrm::test {

struct TempDir {
    std::filesystem::path path;

    /// `tag` names the folder (`lbrm_<tag>_<random>`), so a leftover says whose it was.
    explicit TempDir(const std::string& tag = "test") {
        std::random_device rd;
        path = std::filesystem::temp_directory_path() /
               ("lbrm_" + tag + "_" + std::to_string(rd()));
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    /// The path of `rel` inside the folder.
    std::string file(const std::string& rel) const { return (path / rel).string(); }
    /// Writes `text` to `rel` (creating its folders); returns the path.
    std::string write(const std::string& rel, const std::string& text) const {
        std::filesystem::path p = path / rel;
        std::filesystem::create_directories(p.parent_path());
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
};

}  // namespace lbrm::test
