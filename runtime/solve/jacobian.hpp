// The Jacobian IDA asks for, J = dF/dy + cj dF/dy', from the DAE's entries (Dae::jacobian):
// symbolic entries by the `jacobian` program, `numeric` ones by a finite difference of the
// residual over their column. Fills a dense matrix or a CSC sparse one (KLU) with a pattern
// fixed once.
#pragma once

#include "runtime/solve/loaded_model.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::solve {

class JacobianFill {
public:
    explicit JacobianFill(LoadedModel& m);

    /// Number of distinct (row, column) positions: the nonzeros of the sparse matrix.
    std::int64_t nonzeros() const { return static_cast<std::int64_t>(col_rows_.size()); }

    /// Computes every entry at (t, y, y') for `cj`; `y`/`yp` are modified and restored for the
    /// finite differences. False if some entry is not finite.
    bool evaluate(double t, double* y, double* yp, double cj);

    /// Writes the last evaluation into a dense column-major n x n array (zeroed first).
    void fill_dense(double* column_major, std::int64_t n) const;
    /// Writes the CSC pattern and values (colptr has n + 1 entries).
    template <class Index>
    void fill_csc(Index* colptr, Index* rowval, double* data) const {
        for (std::size_t c = 0; c < col_start_.size(); ++c) colptr[c] = static_cast<Index>(col_start_[c]);
        for (std::size_t k = 0; k < col_rows_.size(); ++k) {
            rowval[k] = static_cast<Index>(col_rows_[k]);
            data[k] = 0.0;
        }
        for (std::size_t e = 0; e < values_.size(); ++e) data[position_[e]] += values_[e];
    }

    /// Entry values of the last evaluation, by Dae::jacobian index.
    const std::vector<double>& values() const { return values_; }

private:
    void compare_with_differences(double t, double* y, double* yp, double cj);

    LoadedModel& m_;
    bool check_ = false;
    std::vector<double> values_, f0_, f1_;
    std::vector<std::int32_t> numeric_columns_;
    /// per numeric column (parallel to numeric_columns_): its entries whose y part, and those
    /// whose y' part, are finite differences (a column without the latter is not perturbed in y')
    std::vector<std::vector<std::int32_t>> numeric_y_entries_, numeric_yp_entries_;
    std::vector<std::int64_t> col_start_;  // CSC
    std::vector<std::int32_t> col_rows_;
    std::vector<std::size_t> position_;    // entry -> index into col_rows_
};

}  // namespace lbrm::solve
