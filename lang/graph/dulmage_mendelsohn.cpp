// Coarse Dulmage-Mendelsohn decomposition (Dulmage and Mendelsohn 1958; Pothen and Fan 1990,
// "Computing the block triangular form of a sparse matrix"): alternating-path reachability from
// the unmatched rows gives the over-determined part, from the unmatched columns the
// under-determined part. Both are the same for every maximum matching, so the equations and
// variables a `G` diagnostic names do not depend on which matching was found. O(E).
#include "lang/graph/dulmage_mendelsohn.hpp"

#include <stdexcept>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
std::size_t at(Index i) { return static_cast<std::size_t>(i); }

std::vector<Index> marked(const std::vector<char>& mark) {
    std::vector<Index> out;
    for (std::size_t i = 0; i < mark.size(); ++i)
        if (mark[i]) out.push_back(static_cast<Index>(i));
    return out;
}

}  // namespace

DulmageMendelsohn dulmage_mendelsohn(const Bipartite& g, const Matching& m) {
    if (m.var_of.size() != at(g.rows) || m.eq_of.size() != at(g.columns))
        throw std::invalid_argument("dulmage_mendelsohn: matching does not fit the graph");
    DulmageMendelsohn dm;
    std::vector<Index> todo;

    // Over-determined: from each unmatched row, any column, then that column's matched row.
    std::vector<char> row_over(at(g.rows), 0), column_over(at(g.columns), 0);
    for (Index r = 0; r < g.rows; ++r)
        if (m.var_of[at(r)] < 0) {
            row_over[at(r)] = 1;
            todo.push_back(r);
            dm.free_rows.push_back(r);
        }
    while (!todo.empty()) {
        const Index r = todo.back();
        todo.pop_back();
        for (Index c : g.row(r)) {
            if (column_over[at(c)]) continue;
            column_over[at(c)] = 1;
            const Index next = m.eq_of[at(c)];
            // A free column reached from a free row is an augmenting path.
            if (next < 0)
                throw std::invalid_argument("dulmage_mendelsohn: the matching is not maximum");
            if (!row_over[at(next)]) {
                row_over[at(next)] = 1;
                todo.push_back(next);
            }
        }
    }

    // Under-determined: from each unmatched column, any row using it, then that row's column.
    const Bipartite t = g.transposed();
    std::vector<char> row_under(at(g.rows), 0), column_under(at(g.columns), 0);
    for (Index c = 0; c < g.columns; ++c)
        if (m.eq_of[at(c)] < 0) {
            column_under[at(c)] = 1;
            todo.push_back(c);
            dm.free_columns.push_back(c);
        }
    while (!todo.empty()) {
        const Index c = todo.back();
        todo.pop_back();
        for (Index r : t.row(c)) {
            if (row_under[at(r)]) continue;
            row_under[at(r)] = 1;
            const Index next = m.var_of[at(r)];
            if (next < 0)
                throw std::invalid_argument("dulmage_mendelsohn: the matching is not maximum");
            if (!column_under[at(next)]) {
                column_under[at(next)] = 1;
                todo.push_back(next);
            }
        }
    }

    dm.over_rows = marked(row_over);
    dm.over_columns = marked(column_over);
    dm.under_rows = marked(row_under);
    dm.under_columns = marked(column_under);
    return dm;
}

}  // namespace lbrm::graph
