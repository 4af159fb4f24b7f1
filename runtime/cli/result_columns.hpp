// Which values a result file holds and where each comes from: every public model variable (and
// der() of each state), filtered by --output-variable patterns; aliases as signed references to
// their representative's column (offset aliases and constants get values of their own).
#pragma once

#include "lang/dae/dae.hpp"
#include "runtime/results/result_writer.hpp"

#include <cstdint>
#include <regex>
#include <span>
#include <string>
#include <vector>

namespace lbrm::cli {

/// The names `--output-variable` patterns choose: ECMAScript regular expressions, one of which
/// must match the whole name; no pattern chooses every name. The constructor throws
/// std::regex_error for a malformed pattern (read_run_settings checks them first).
class NameFilter {
public:
    explicit NameFilter(const std::vector<std::string>& patterns);
    bool operator()(const std::string& name) const;

private:
    std::vector<std::regex> filters_;
};

class ResultColumns {
public:
    /// `patterns`: regular expressions a name must match (whole name) to be written; empty: all.
    ResultColumns(const dae::Dae& dae, const std::vector<std::string>& patterns);

    const std::vector<results::ResultVariable>& variables() const { return variables_; }
    std::int32_t row_size() const { return static_cast<std::int32_t>(row_map_.size()); }
    /// The values of the Parameter columns (constants and parameters) from a frame after
    /// initialization.
    std::vector<double> parameters(std::span<const double> frame) const;
    /// One row of the Varying columns from a frame.
    void fill_row(std::span<const double> frame, std::vector<double>& row) const;

private:
    /// value = scale * frame[slot] + offset (slot < 0: just offset)
    struct Source {
        std::int32_t slot = -1;
        double scale = 1, offset = 0;
    };
    std::vector<results::ResultVariable> variables_;
    std::vector<Source> row_map_;        ///< per Varying source index
    std::vector<Source> parameter_map_;  ///< per Parameter source index
};

}  // namespace lbrm::cli
