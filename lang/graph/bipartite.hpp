// The equation-variable incidence graph that matching, BLT and tearing work on: rows are
// equations, columns are unknowns, both numbered 0..n-1 by the caller. Pure integer structures,
// no symbolic content; dae/ builds them from equations and reads the results back.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace lbrm::graph {

/// Compressed sparse rows: row r's columns are cols[start[r] .. start[r+1]).
struct Bipartite {
    std::int32_t rows = 0, columns = 0;
    std::vector<std::int32_t> start{0};
    std::vector<std::int32_t> cols;

    /// From one column list per row (duplicates removed, order kept).
    static Bipartite from_rows(std::int32_t columns, const std::vector<std::vector<std::int32_t>>& rows);
    std::span<const std::int32_t> row(std::int32_t r) const {
        return {cols.data() + start[r], cols.data() + start[r + 1]};
    }
    std::int64_t edges() const { return static_cast<std::int64_t>(cols.size()); }
    /// Rows of each column (the transpose), in increasing row order.
    Bipartite transposed() const;
};

/// A matching: var_of[eq] is the column matched to row eq (-1 if none), eq_of[var] the row.
struct Matching {
    std::vector<std::int32_t> var_of;
    std::vector<std::int32_t> eq_of;
    std::int32_t size = 0;  ///< number of matched pairs
    bool perfect() const {
        return size == static_cast<std::int32_t>(var_of.size()) &&
               size == static_cast<std::int32_t>(eq_of.size());
    }
};

}  // namespace lbrm::graph
