// Building the compressed incidence structure and its transpose. Both are counting sorts, O(E):
// the graph of a 100,000-equation model is built and transposed many times during reduction.
#include "lang/graph/bipartite.hpp"

#include <stdexcept>
#include <string>

namespace lbrm::graph {

Bipartite Bipartite::from_rows(std::int32_t columns,
                               const std::vector<std::vector<std::int32_t>>& rows) {
    if (columns < 0) throw std::invalid_argument("Bipartite::from_rows: negative column count");
    Bipartite g;
    g.rows = static_cast<std::int32_t>(rows.size());
    g.columns = columns;
    g.start.reserve(rows.size() + 1);
    std::size_t total = 0;
    for (const auto& r : rows) total += r.size();
    g.cols.reserve(total);
    // last_row[c] == r marks c as already listed in row r: duplicates go in O(1) each without
    // clearing a set per row.
    std::vector<std::int32_t> last_row(static_cast<std::size_t>(columns), -1);
    for (std::int32_t r = 0; r < g.rows; ++r) {
        for (std::int32_t c : rows[static_cast<std::size_t>(r)]) {
            if (c < 0 || c >= columns)
                throw std::out_of_range("Bipartite::from_rows: column " + std::to_string(c) +
                                        " of row " + std::to_string(r) + " outside 0.." +
                                        std::to_string(columns - 1));
            if (last_row[static_cast<std::size_t>(c)] == r) continue;
            last_row[static_cast<std::size_t>(c)] = r;
            g.cols.push_back(c);
        }
        g.start.push_back(static_cast<std::int32_t>(g.cols.size()));
    }
    return g;
}

Bipartite Bipartite::transposed() const {
    Bipartite t;
    t.rows = columns;
    t.columns = rows;
    t.start.assign(static_cast<std::size_t>(columns) + 1, 0);
    for (std::int32_t c : cols) ++t.start[static_cast<std::size_t>(c) + 1];
    for (std::int32_t c = 0; c < columns; ++c)
        t.start[static_cast<std::size_t>(c) + 1] += t.start[static_cast<std::size_t>(c)];
    t.cols.resize(cols.size());
    // Filling rows in increasing order keeps each column's row list sorted.
    std::vector<std::int32_t> next(t.start.begin(), t.start.end() - 1);
    for (std::int32_t r = 0; r < rows; ++r)
        for (std::int32_t c : row(r)) t.cols[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = r;
    return t;
}

}  // namespace lbrm::graph
