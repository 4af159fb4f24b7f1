#include "runtime/results/result_reader.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

namespace lbrm::results {

static_assert(std::endian::native == std::endian::little,
              "the MAT reader takes type code M = 0 (little-endian) as the machine's order");

std::optional<std::size_t> ResultData::find(const std::string& name) const {
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return std::nullopt;
    return static_cast<std::size_t>(it - names.begin());
}

std::optional<std::vector<double>> ResultData::series(const std::string& name) const {
    std::optional<std::size_t> i = find(name);
    if (!i) return std::nullopt;
    const Source& s = sources[*i];
    std::vector<double> out;
    switch (s.kind) {
    case Source::Kind::Time: out = times; break;
    case Source::Kind::Varying: out = varying[s.index]; break;
    case Source::Kind::Constant: out.assign(times.size(), constants[s.index]); break;
    }
    if (s.sign < 0)
        for (double& x : out) x = -x;
    return out;
}

namespace {

// ---- MAT v4 ----

struct Matrix {
    std::string name;
    std::int32_t precision = 0;  ///< P of the type code MOPT: 0 double, 1 float, 2 int32, ...
    bool text = false;           ///< T = 1
    std::size_t rows = 0, cols = 0;
    const char* data = nullptr;  ///< column by column

    std::size_t element_size() const {
        static const std::size_t sizes[] = {8, 4, 4, 2, 2, 1};
        return sizes[precision];
    }
    /// Element (r, c) as a double.
    double at(std::size_t r, std::size_t c) const {
        const char* p = data + (c * rows + r) * element_size();
        switch (precision) {
        case 0: return load<double>(p);
        case 1: return load<float>(p);
        case 2: return load<std::int32_t>(p);
        case 3: return load<std::int16_t>(p);
        case 4: return load<std::uint16_t>(p);
        default: return static_cast<std::uint8_t>(*p);
        }
    }
    template <typename T>
    static double load(const char* p) {
        T x;
        std::memcpy(&x, p, sizeof x);
        return static_cast<double>(x);
    }
    /// Column `c` of a text matrix, trailing NULs and blanks dropped.
    std::string column_text(std::size_t c) const {
        std::string s;
        for (std::size_t r = 0; r < rows; ++r) s += character(at(r, c));
        return trimmed(std::move(s));
    }
    /// Row `r` of a text matrix (Aclass is read by rows).
    std::string row_text(std::size_t r) const {
        std::string s;
        for (std::size_t c = 0; c < cols; ++c) s += character(at(r, c));
        return trimmed(std::move(s));
    }
    /// A text matrix element as a byte; a value no byte has (a corrupt file) becomes `?`
    /// rather than an out-of-range conversion.
    static char character(double v) {
        if (!(v >= 0 && v < 256)) return '?';
        return static_cast<char>(static_cast<unsigned char>(v));
    }
    static std::string trimmed(std::string s) {
        std::size_t end = s.find('\0');
        if (end != std::string::npos) s.resize(end);
        while (!s.empty() && s.back() == ' ') s.pop_back();
        return s;
    }
};

/// Reads the matrix at `at`; false with `error` for one that does not fit in the file.
bool read_matrix(const std::string& bytes, std::size_t& at, Matrix& m, std::string& error) {
    if (bytes.size() - at < 20) {
        error = "it ends inside a matrix header (truncated)";
        return false;
    }
    std::int32_t h[5];
    std::memcpy(h, bytes.data() + at, 20);
    const std::int32_t type = h[0];
    if (type < 0 || type >= 1000 || (type / 100) % 10 != 0 || (type % 10) > 1 ||
        (type / 10) % 10 > 5) {
        error = "type code " + std::to_string(type) + " at byte " + std::to_string(at) +
                " is not a little-endian MAT v4 matrix";
        return false;
    }
    if (h[1] < 0 || h[2] < 0 || h[4] < 1) {
        error = "a matrix header at byte " + std::to_string(at) + " has negative sizes";
        return false;
    }
    if (h[3] != 0) {
        error = "a matrix at byte " + std::to_string(at) + " is complex";
        return false;
    }
    m.precision = (type / 10) % 10;
    m.text = type % 10 == 1;
    m.rows = static_cast<std::size_t>(h[1]);
    m.cols = static_cast<std::size_t>(h[2]);
    const auto name_length = static_cast<std::size_t>(h[4]);
    std::size_t left = bytes.size() - at - 20;
    if (name_length > left) {
        error = "it ends inside a matrix name (truncated)";
        return false;
    }
    m.name.assign(bytes.data() + at + 20, name_length);
    if (m.name.back() != '\0') {
        error = "a matrix name at byte " + std::to_string(at + 20) + " does not end in NUL";
        return false;
    }
    m.name.pop_back();
    left -= name_length;
    // rows and cols are below 2^31: their product times 8 fits in 64 bits
    const std::uint64_t size = std::uint64_t{m.rows} * m.cols * m.element_size();
    if (size > left) {
        error = "matrix `" + m.name + "` needs " + std::to_string(size) + " bytes, the file has " +
                std::to_string(left) + " left (truncated)";
        return false;
    }
    m.data = bytes.data() + at + 20 + name_length;
    at += 20 + name_length + static_cast<std::size_t>(size);
    return true;
}

bool fail(std::string& error, const std::string& path, const std::string& what) {
    error = "`" + path + "`: " + what;
    return false;
}

}  // namespace

std::optional<ResultData> parse_mat_results(const std::string& bytes, const std::string& path,
                                            std::string& error) {
    const char* order[6] = {"Aclass", "name", "description", "dataInfo", "data_1", "data_2"};
    Matrix m[6];
    std::size_t at = 0;
    for (int i = 0; i < 6; ++i) {
        std::string what;
        if (!read_matrix(bytes, at, m[i], what)) {
            if (i == 0) what = "not a MAT v4 result file: " + what;
            fail(error, path, what);
            return std::nullopt;
        }
        if (m[i].name != order[i]) {
            fail(error, path,
                 std::string(i == 0 ? "not a result file: " : "") + "matrix " +
                     std::to_string(i + 1) + " is `" + m[i].name +
                     "`, the trajectory layout has `" + order[i] + "` there");
            return std::nullopt;
        }
    }
    const Matrix &aclass = m[0], &name = m[1], &desc = m[2], &info = m[3], &data_1 = m[4],
                 &data_2 = m[5];
    if (!aclass.text || aclass.rows < 4 || aclass.row_text(0) != "Atrajectory") {
        fail(error, path, "not a result file: Aclass does not say `Atrajectory`");
        return std::nullopt;
    }
    if (aclass.row_text(3) != "binTrans") {
        fail(error, path,
             "Aclass says `" + aclass.row_text(3) +
                 "`; only the transposed layout `binTrans` is read");
        return std::nullopt;
    }
    const std::size_t n = name.cols;
    if (!name.text || !desc.text || desc.cols != n || info.rows != 4 || info.cols != n ||
        info.text || n == 0) {
        fail(error, path, "name, description and dataInfo do not describe the same variables");
        return std::nullopt;
    }
    if (data_1.cols != 2 && data_1.cols != 0) {
        fail(error, path, "data_1 has " + std::to_string(data_1.cols) + " columns, not 2");
        return std::nullopt;
    }
    if (data_2.rows == 0 || data_1.text || data_2.text) {
        fail(error, path, "data_2 has no time row");
        return std::nullopt;
    }

    ResultData r;
    const std::size_t instants = data_2.cols;
    r.times.resize(instants);
    for (std::size_t k = 0; k < instants; ++k) r.times[k] = data_2.at(0, k);
    std::vector<std::ptrdiff_t> varying_of_row(data_2.rows, -1), constant_of_row(data_1.rows, -1);
    for (std::size_t i = 0; i < n; ++i) {
        r.names.push_back(name.column_text(i));
        r.descriptions.push_back(desc.column_text(i));
        const auto block = static_cast<long long>(info.at(0, i));
        const auto column = static_cast<long long>(info.at(1, i));
        const auto row = static_cast<std::size_t>(column < 0 ? -column : column) - 1;  // 0-based
        ResultData::Source s;
        s.sign = column < 0 ? -1 : 1;
        bool ok = column != 0;
        if (block == 0 || (block == 2 && row == 0)) {
            s.kind = ResultData::Source::Kind::Time;  // time, or an alias of it
        } else if (block == 1) {
            ok = ok && row < data_1.rows;
            if (ok) {
                if (constant_of_row[row] < 0) {
                    constant_of_row[row] = static_cast<std::ptrdiff_t>(r.constants.size());
                    r.constants.push_back(data_1.at(row, 0));
                }
                s.kind = ResultData::Source::Kind::Constant;
                s.index = static_cast<std::size_t>(constant_of_row[row]);
            }
        } else if (block == 2) {
            ok = ok && row < data_2.rows;
            if (ok) {
                if (varying_of_row[row] < 0) {
                    varying_of_row[row] = static_cast<std::ptrdiff_t>(r.varying.size());
                    std::vector<double> values(instants);
                    for (std::size_t k = 0; k < instants; ++k) values[k] = data_2.at(row, k);
                    r.varying.push_back(std::move(values));
                }
                s.kind = ResultData::Source::Kind::Varying;
                s.index = static_cast<std::size_t>(varying_of_row[row]);
            }
        } else {
            ok = false;
        }
        if (!ok) {
            fail(error, path,
                 "dataInfo of `" + r.names.back() + "` names block " + std::to_string(block) +
                     " column " + std::to_string(column) + ", which the file does not have");
            return std::nullopt;
        }
        r.sources.push_back(s);
    }
    return r;
}

// ---- CSV ----

namespace {

/// Splits one line into fields; quoted fields lose their quotes, `""` becomes `"`.
bool split(const std::string& line, std::vector<std::string>& fields, std::string& error) {
    fields.clear();
    std::size_t i = 0;
    while (true) {
        std::string field;
        if (i < line.size() && line[i] == '"') {
            ++i;
            while (true) {
                if (i >= line.size()) {
                    error = "a quoted name is not closed";
                    return false;
                }
                if (line[i] == '"') {
                    if (i + 1 < line.size() && line[i + 1] == '"') {
                        field += '"';
                        i += 2;
                        continue;
                    }
                    ++i;
                    break;
                }
                field += line[i++];
            }
            if (i < line.size() && line[i] != ',') {
                error = "text after a quoted name";
                return false;
            }
        } else {
            std::size_t end = line.find(',', i);
            if (end == std::string::npos) end = line.size();
            field = line.substr(i, end - i);
            i = end;
        }
        fields.push_back(std::move(field));
        if (i >= line.size()) return true;
        ++i;  // the comma
    }
}

bool parse_number(const std::string& text, double& x) {
    const char* first = text.data();
    const char* last = first + text.size();
    while (first < last && *first == ' ') ++first;
    while (last > first && last[-1] == ' ') --last;
    if (first < last && *first == '+') ++first;
    auto [end, ec] = std::from_chars(first, last, x);
    return ec == std::errc() && end == last && first != last;
}

}  // namespace

std::optional<ResultData> parse_csv_results(const std::string& text, const std::string& path,
                                            std::string& error) {
    std::size_t at = 0, line_number = 0;
    std::string line, what;
    std::vector<std::string> fields;
    // false at the end of the text; a last line without its newline was cut short
    auto next_line = [&]() -> int {
        if (at >= text.size()) return 0;
        std::size_t end = text.find('\n', at);
        ++line_number;
        if (end == std::string::npos) {
            line = text.substr(at);
            at = text.size();
            return -1;
        }
        line = text.substr(at, end - at);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        at = end + 1;
        return 1;
    };
    auto failed = [&](const std::string& message) {
        fail(error, path, "line " + std::to_string(line_number) + ": " + message);
        return std::nullopt;
    };

    int got = next_line();
    if (got == 0) {
        fail(error, path, "the file is empty, not a result file");
        return std::nullopt;
    }
    if (got < 0) return failed("the header line has no end (truncated)");
    if (!split(line, fields, what)) return failed(what + ", not a result file's header");
    if (fields.empty() || fields[0] != "time")
        return failed("the first column is `" + (fields.empty() ? "" : fields[0]) +
                      "`, not `time`: not a result file");
    ResultData r;
    r.names = fields;
    r.descriptions.assign(fields.size(), "");
    r.varying.resize(fields.size() - 1);
    for (std::size_t i = 0; i < fields.size(); ++i) {
        ResultData::Source s;
        s.kind = i == 0 ? ResultData::Source::Kind::Time : ResultData::Source::Kind::Varying;
        s.index = i == 0 ? 0 : i - 1;
        r.sources.push_back(s);
    }
    while ((got = next_line()) != 0) {
        if (got < 0) return failed("the last line has no end (truncated)");
        if (!split(line, fields, what)) return failed(what);
        if (fields.size() != r.names.size())
            return failed(std::to_string(fields.size()) + " values, the header names " +
                          std::to_string(r.names.size()));
        for (std::size_t i = 0; i < fields.size(); ++i) {
            double x;
            if (!parse_number(fields[i], x))
                return failed("`" + fields[i] + "` (column `" + r.names[i] + "`) is not a number");
            if (i == 0)
                r.times.push_back(x);
            else
                r.varying[i - 1].push_back(x);
        }
    }
    return r;
}

std::optional<ResultData> read_results(const std::string& path, std::string& error) {
    // `<path>.tmp` is what a killed run leaves: a readable file of the same format
    std::string name = path;
    if (name.size() > 8 && name.compare(name.size() - 4, 4, ".tmp") == 0)
        name.resize(name.size() - 4);
    auto ends_with = [&](const char* tail) {
        std::size_t n = std::strlen(tail);
        return name.size() >= n && name.compare(name.size() - n, n, tail) == 0;
    };
    const bool mat = ends_with(".mat"), csv = ends_with(".csv");
    if (!mat && !csv) {
        fail(error, path, "a result file ends in .mat or .csv (or .mat.tmp, .csv.tmp)");
        return std::nullopt;
    }
    // stdio, not streams: an ifstream on a folder throws from its buffer
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
        fail(error, path, std::string("cannot open: ") + std::strerror(errno));
        return std::nullopt;
    }
    std::string bytes;
    char chunk[65536];
    std::size_t got;
    while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0) bytes.append(chunk, got);
    const bool failed = std::ferror(file) != 0;
    const int reason = errno;
    std::fclose(file);
    if (failed) {
        fail(error, path, std::string("cannot read: ") + std::strerror(reason));
        return std::nullopt;
    }
    return mat ? parse_mat_results(bytes, path, error) : parse_csv_results(bytes, path, error);
}

}  // namespace lbrm::results
