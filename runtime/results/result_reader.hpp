// Reading lbrm's own result files back (mat_writer.cpp, csv_writer.cpp): for the exports that
// play a run (VRML97, glTF animations) and for tools that compare runs.
//
// MAT: the MATLAB v4 trajectory layout (Aclass "Atrajectory" with binTrans, name, description,
// dataInfo, data_1, data_2; little-endian, doubles or float32 in data_1/data_2); each variable's
// dataInfo [block, signed column] resolves it: block 0 is time, 1 a constant of data_1 (its
// start-time column), 2 a column of data_2, a negative column a negated alias. CSV: a header of
// names ("time" first; quoted, `""` for a quote, or bare), then one line of numbers per instant
// (inf, -inf and nan as words).
//
// Nothing here throws or aborts on a bad file: a missing file, one that is not a result file,
// and one that is cut short (a matrix or a line that ends early) come back as a message that
// names the file.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace lbrm::results {

struct ResultData {
    /// Where a variable's values live.
    struct Source {
        enum class Kind { Time, Varying, Constant } kind = Kind::Time;
        std::size_t index = 0;  ///< into `varying` or `constants`
        double sign = 1;        ///< -1 for a negated alias
    };

    std::vector<std::string> names;            ///< every variable in file order, "time" first
    std::vector<std::string> descriptions;     ///< parallel to names (empty strings for CSV)
    std::vector<double> times;                 ///< one per instant; an event's time twice
    std::vector<Source> sources;               ///< parallel to names
    std::vector<std::vector<double>> varying;  ///< columns of values, one value per instant
    std::vector<double> constants;

    /// The index of `name` in names, or nullopt.
    std::optional<std::size_t> find(const std::string& name) const;
    /// The values of `name` at every instant (a constant repeated, an alias with its sign), or
    /// nullopt for a name the file does not have.
    std::optional<std::vector<double>> series(const std::string& name) const;
};

/// Reads `path` by its extension, .mat or .csv, also with the `.tmp` of a killed run after it;
/// nullopt with `error` set otherwise.
std::optional<ResultData> read_results(const std::string& path, std::string& error);

/// Parses the bytes of a file, for the tests and for callers that hold them; `path` names the
/// file in messages.
std::optional<ResultData> parse_mat_results(const std::string& bytes, const std::string& path,
                                            std::string& error);
std::optional<ResultData> parse_csv_results(const std::string& text, const std::string& path,
                                            std::string& error);

}  // namespace lbrm::results
