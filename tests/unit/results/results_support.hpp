// Support for the result-file tests: a temporary directory, whole-file reads, a MAT v4 parser
// written from the format description (independent of mat_writer.cpp), and the scenario that
// check_result_files.py knows too.
#pragma once

#include "runtime/results/result_writer.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/unit/temp_dir.hpp"

namespace lbrm::results::test {

namespace fs = std::filesystem;

struct TempDir : lbrm::test::TempDir {
    TempDir() : lbrm::test::TempDir("results_test") {}
};

inline std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// One matrix of a MAT v4 file.
struct Matrix {
    std::int32_t type = -1, rows = 0, cols = 0, imag = 0;
    std::string name;
    std::string data;  ///< the raw values, column by column
    std::size_t data_offset = 0;

    double real(std::int32_t r, std::int32_t c) const {  // 0-based
        double x;
        std::memcpy(&x, data.data() + 8 * (static_cast<std::size_t>(c) * rows + r), 8);
        return x;
    }
    std::int32_t int32(std::int32_t r, std::int32_t c) const {
        std::int32_t x;
        std::memcpy(&x, data.data() + 4 * (static_cast<std::size_t>(c) * rows + r), 4);
        return x;
    }
    /// Column `c` of a text matrix, trailing NULs dropped.
    std::string text_column(std::int32_t c) const {
        std::string s = data.substr(static_cast<std::size_t>(c) * rows, rows);
        return s.substr(0, s.find('\0'));
    }
};

/// Parses every matrix; `trailing` gets the bytes after the last whole matrix (must be 0).
inline std::vector<Matrix> parse_mat4(const std::string& bytes, std::size_t* trailing = nullptr) {
    std::vector<Matrix> out;
    std::size_t at = 0;
    while (at + 20 <= bytes.size()) {
        Matrix m;
        std::int32_t h[5];
        std::memcpy(h, bytes.data() + at, 20);
        m.type = h[0];
        m.rows = h[1];
        m.cols = h[2];
        m.imag = h[3];
        std::size_t name_len = static_cast<std::size_t>(h[4]);
        std::size_t element = m.type == 0 ? 8 : m.type == 20 ? 4 : m.type == 51 ? 1 : 0;
        std::size_t size =
            element * static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols);
        if (element == 0 || at + 20 + name_len + size > bytes.size()) break;
        m.name = bytes.substr(at + 20, name_len);
        REQUIRE_MESSAGE(!m.name.empty(), "matrix name without its NUL");
        CHECK(m.name.back() == '\0');
        m.name.pop_back();
        m.data_offset = at + 20 + name_len;
        m.data = bytes.substr(m.data_offset, size);
        at = m.data_offset + size;
        out.push_back(std::move(m));
    }
    if (trailing != nullptr) *trailing = bytes.size() - at;
    return out;
}

inline std::map<std::string, Matrix> by_name(const std::vector<Matrix>& ms) {
    std::map<std::string, Matrix> out;
    for (const Matrix& m : ms) out[m.name] = m;
    return out;
}

// ---------------------------------------------------------------------------------------------
// The scenario of check_result_files.py: x = sin t until the event at t = 0.5, sin t + 1 after
// it (two rows at 0.5); v = cos t; the parameter k = 2.5; aliases y = -x, w = v, m = -k; rows
// at 0, 0.1, ..., 1 of a run whose stop time is 2 (so data_1's end time shows the patch).

inline std::vector<ResultVariable> scenario_variables() {
    using K = ResultVariable::Kind;
    return {
        {"x", "position [m]", K::Varying, 0, false},
        {"v", "velocity [m/s]", K::Varying, 1, false},
        {"k", "stiffness", K::Parameter, 0, false},
        {"y", "minus x", K::Alias, 0, true},
        {"w", "", K::Alias, 1, false},
        {"m", "minus k", K::Alias, 2, true},
    };
}
inline const std::vector<double> scenario_parameters{2.5};

struct ScenarioRow {
    double t;
    std::vector<double> values;
};

inline std::vector<ScenarioRow> scenario_rows() {
    std::vector<ScenarioRow> rows;
    for (int i = 0; i <= 10; ++i) {
        double t = i / 10.0;
        bool after = i > 5;
        rows.push_back({t, {std::sin(t) + (after ? 1 : 0), std::cos(t)}});
        if (i == 5) rows.push_back({t, {std::sin(t) + 1, std::cos(t)}});
    }
    return rows;
}

/// Writes the first `count` scenario rows (all by default); no finish().
inline void write_scenario(ResultWriter& w, std::size_t count = SIZE_MAX) {
    REQUIRE(w.begin(scenario_variables(), scenario_parameters, 2, 0.0, 2.0));
    auto rows = scenario_rows();
    for (std::size_t i = 0; i < rows.size() && i < count; ++i)
        REQUIRE(w.write_row(rows[i].t, rows[i].values));
}

}  // namespace lbrm::results::test
