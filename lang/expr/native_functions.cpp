// Native stdlib functions (see native_functions.hpp): the CSV reader of Lbrm.Blocks.Tables.
#include "lang/expr/native_functions.hpp"

#include "lang/syntax/diagnostics.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lbrm::expr {

namespace {

namespace fs = std::filesystem;

// The folder a relative path is read from: the call's file when it is on disk, else the first
// source file (the model file of the command line), else the working directory.
fs::path base_folder(syntax::Span site, const syntax::Diagnostics* diags) {
    if (!diags) return {};
    const syntax::SourceManager& sources = diags->sources();
    auto on_disk = [&](std::uint32_t id) -> std::optional<fs::path> {
        if (id == 0 || id >= sources.size()) return std::nullopt;
        std::error_code ec;
        fs::path p(sources.file(id).path());
        if (!fs::is_regular_file(p, ec)) return std::nullopt;
        return p.parent_path();
    };
    if (auto p = on_disk(site.file)) return *p;
    for (std::uint32_t id = 1; id < sources.size(); ++id)
        if (auto p = on_disk(id)) return *p;
    return {};
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

std::optional<std::vector<Value>> read_csv(const std::vector<Value>& in, syntax::Span site,
                                           syntax::Diagnostics* diags) {
    auto fail = [&](const char* code, std::string message) -> std::optional<std::vector<Value>> {
        if (diags) diags->error(code, site, std::move(message));
        return std::nullopt;
    };
    if (in.size() < 2 || in[0].type != flat::ScalarType::String || !in[0].is_scalar() ||
        in[1].type != flat::ScalarType::Integer || !in[1].is_scalar())
        return fail("S210", "`readCSV` takes a file name and an Integer skipRows");
    const std::string name = in[0].strings.at(0);
    const std::int64_t skip = in[1].ints.at(0);
    if (name.empty()) return fail("L001", "table file name is empty");
    fs::path path(name);
    if (path.is_relative()) path = base_folder(site, diags) / path;
    std::error_code ec;
    if (fs::is_directory(path, ec)) return fail("L001", fmt::format("table file `{}` is a folder", path.string()));
    std::ifstream file(path);
    if (!file) return fail("L001", fmt::format("table file `{}` cannot be read", path.string()));

    std::vector<double> values;
    std::int64_t columns = -1, rows = 0, first_line = 0;
    std::string line;
    for (std::int64_t number = 1; std::getline(file, line); ++number) {
        if (number <= skip) continue;
        std::string_view text = trim(line);
        if (text.empty() || text.front() == '#') continue;
        std::int64_t count = 0;
        for (;;) {
            const std::size_t comma = text.find(',');
            std::string field(trim(text.substr(0, comma)));
            char* end = nullptr;
            errno = 0;
            const double x = std::strtod(field.c_str(), &end);
            if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x))
                return fail("S250", fmt::format("{}:{}: field {} `{}` is not a number", path.string(),
                                                number, count + 1, field));
            values.push_back(x);
            ++count;
            if (comma == std::string_view::npos) break;
            text.remove_prefix(comma + 1);
        }
        if (columns < 0) {
            columns = count;
            first_line = number;
        } else if (count != columns) {
            return fail("S250", fmt::format("{}:{}: row has {} fields, but the first row (line {}) "
                                            "has {}",
                                            path.string(), number, count, first_line, columns));
        }
        ++rows;
    }
    if (rows == 0) return fail("S250", fmt::format("table file `{}` has no rows", path.string()));
    Value table;
    table.type = flat::ScalarType::Real;
    table.dims = {rows, columns};
    table.reals = std::move(values);
    return std::vector<Value>{std::move(table)};
}

}  // namespace

NativeFunction native_function(std::string_view qualified_name) {
    if (qualified_name == "Lbrm.Blocks.Tables.readCSV") return &read_csv;
    return nullptr;
}

}  // namespace lbrm::expr
