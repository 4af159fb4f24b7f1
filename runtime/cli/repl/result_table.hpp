// The results of the REPL's last simulation, kept in memory: every output row of the columns a
// result file would hold (result_columns.hpp), so values can be printed, plotted and saved
// after the run, also when it failed or was interrupted (the rows computed so far stay).
#pragma once

#include "runtime/cli/result_columns.hpp"
#include "runtime/results/result_writer.hpp"
#include "runtime/solve/simulate.hpp"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace lbrm::cli {

class ResultTable {
public:
    explicit ResultTable(const dae::Dae& dae);

    /// Appends an output row from the simulator's frame (the first call also takes the
    /// parameters' values).
    void add_row(double t, std::span<const double> frame);

    std::size_t rows() const { return times_.size(); }
    const std::vector<double>& times() const { return times_; }
    /// The names of every column but time, in file order.
    std::vector<std::string> names() const;
    bool has(const std::string& name) const { return column_of(name).has_value(); }
    /// The values of `name` ("time" too) in every row; nullopt if there is no such column.
    std::optional<std::vector<double>> series(const std::string& name) const;
    /// The value at time `t` (linear between rows; at an event time, the value after it);
    /// nullopt for an unknown name or a time outside the rows.
    std::optional<double> value_at(const std::string& name, double t) const;
    const std::string& description(const std::string& name) const;

    /// Writes the rows to FILE.mat or FILE.csv (atomically, through results::make_writer);
    /// `patterns` selects columns as `--output-variable` does (empty: all). "" or the problem.
    std::string save(const std::string& path, const std::vector<std::string>& patterns) const;

private:
    std::optional<std::size_t> column_of(const std::string& name) const;
    double value(std::size_t column, std::size_t row) const;

    ResultColumns columns_;
    std::vector<double> parameters_;
    std::vector<double> times_;
    std::vector<std::vector<double>> rows_;  ///< Varying values per row
    std::vector<double> scratch_;
};

class ProgressBar;

/// Feeds a ResultTable from a running simulation, polls Ctrl-C and drives the progress bar.
class TableObserver : public solve::Observer {
public:
    TableObserver(ResultTable& table, ProgressBar& progress)
        : table_(table), progress_(progress) {}
    bool row(double t, std::span<const double> frame) override {
        table_.add_row(t, frame);
        return true;
    }
    bool interrupted() override;
    void progress(double t) override;

private:
    ResultTable& table_;
    ProgressBar& progress_;
};

}  // namespace lbrm::cli
