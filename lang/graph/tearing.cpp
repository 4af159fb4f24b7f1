// Tearing of an algebraic loop after Cellier and Kofman (Continuous System Simulation, 2006,
// ch. 7, the heuristic of Elmqvist and Otter 1994 in its simplest form): assign every equation
// with a single unknown left (if it can be solved for it), and when none is left, declare one
// variable known (a tearing variable, iterated on by the solver) and continue. Equations whose
// unknowns all became known without assigning one are the residuals. Each step makes one column
// known, so |tearing| == |residual| falls out of the counting: n = inner + tearing = inner +
// residual.
//
// The choice of the tearing variable, when stuck, by decreasing priority:
//   1. the caller's preference (a deliberate statement, e.g. der(x) the integrator provides),
//   2. the number of the block's equations it occurs in (all such equations are still open:
//      an assigned or residual equation has no unknown left),
//   3. the number of equations that become assignable once it is known,
//   4. the lowest column number (determinism).
// Cost O(n * E) in the block size: blocks above max_block_size are not torn at all.
#include "lang/graph/tearing.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
std::size_t at(Index i) { return static_cast<std::size_t>(i); }

bool contains(std::span<const Index> list, Index c) {
    return std::find(list.begin(), list.end(), c) != list.end();
}

}  // namespace

Tearing tear(const Block& block, const TearingInput& in) {
    if (!in.incidence) throw std::invalid_argument("tear: no incidence graph");
    if (block.rows.size() != block.columns.size())
        throw std::invalid_argument("tear: a block needs as many rows as columns");
    const Bipartite& g = *in.incidence;
    if (in.solvable && (in.solvable->rows != g.rows))
        throw std::invalid_argument("tear: the solvable graph does not have the incidence's rows");
    if (!in.preference.empty() && in.preference.size() != at(g.columns))
        throw std::invalid_argument("tear: preference needs one entry per column");
    const Index n = static_cast<Index>(block.rows.size());
    for (Index r : block.rows)
        if (r < 0 || r >= g.rows)
            throw std::out_of_range("tear: row " + std::to_string(r) + " outside the graph");

    Tearing out;
    if (n > in.max_block_size) {
        out.tearing_columns = block.columns;
        out.residual_rows = block.rows;
        return out;
    }

    // Local numbering of the block's columns: sorted (column, local) pairs, binary searched, so a
    // block costs what it holds and not O(all columns).
    std::vector<std::pair<Index, Index>> local_of;
    local_of.reserve(at(n));
    for (Index k = 0; k < n; ++k) local_of.emplace_back(block.columns[at(k)], k);
    std::sort(local_of.begin(), local_of.end());
    for (std::size_t k = 1; k < local_of.size(); ++k)
        if (local_of[k].first == local_of[k - 1].first)
            throw std::invalid_argument("tear: column " + std::to_string(local_of[k].first) +
                                        " twice in the block");
    auto local = [&](Index c) {
        const auto it = std::lower_bound(local_of.begin(), local_of.end(), std::pair{c, Index{-1}});
        return it != local_of.end() && it->first == c ? it->second : Index{-1};
    };

    // Block-local incidence, both ways, and which pairs are solvable.
    std::vector<std::vector<Index>> row_cols(at(n)), col_rows(at(n));
    std::vector<std::vector<char>> row_solvable(at(n));
    for (Index i = 0; i < n; ++i) {
        const Index r = block.rows[at(i)];
        for (Index c : g.row(r)) {
            const Index lc = local(c);
            if (lc < 0 || contains(row_cols[at(i)], lc)) continue;
            row_cols[at(i)].push_back(lc);
            col_rows[at(lc)].push_back(i);
            row_solvable[at(i)].push_back(!in.solvable || contains(in.solvable->row(r), c));
        }
    }

    std::vector<Index> unknowns(at(n));  // per row: its columns not yet known
    std::vector<char> known(at(n), 0), closed(at(n), 0);
    std::vector<Index> ready;  // rows with one unknown left
    Index known_count = 0;
    auto close_as_residual = [&](Index i) {
        closed[at(i)] = 1;
        out.residual_rows.push_back(block.rows[at(i)]);
    };
    for (Index i = 0; i < n; ++i) {
        unknowns[at(i)] = static_cast<Index>(row_cols[at(i)].size());
        if (unknowns[at(i)] == 1) ready.push_back(i);
        if (unknowns[at(i)] == 0) close_as_residual(i);
    }
    auto make_known = [&](Index lc) {
        known[at(lc)] = 1;
        ++known_count;
        for (Index i : col_rows[at(lc)]) {
            if (closed[at(i)]) continue;
            if (--unknowns[at(i)] == 1) ready.push_back(i);
            if (unknowns[at(i)] == 0) close_as_residual(i);
        }
    };
    // The single unknown of row i, and whether i can be solved for it (-1 if it cannot).
    auto assignable = [&](Index i) {
        const auto& cs = row_cols[at(i)];
        for (std::size_t k = 0; k < cs.size(); ++k)
            if (!known[at(cs[k])]) return row_solvable[at(i)][k] ? cs[k] : Index{-1};
        return Index{-1};
    };
    // Rows that become assignable once lc is known: open, two unknowns, solvable for the other.
    auto freed_by = [&](Index lc) {
        Index count = 0;
        for (Index i : col_rows[at(lc)]) {
            if (closed[at(i)] || unknowns[at(i)] != 2) continue;
            const auto& cs = row_cols[at(i)];
            for (std::size_t k = 0; k < cs.size(); ++k)
                if (!known[at(cs[k])] && cs[k] != lc && row_solvable[at(i)][k]) ++count;
        }
        return count;
    };
    auto preference = [&](Index lc) {
        return in.preference.empty() ? 0 : in.preference[at(block.columns[at(lc)])];
    };

    while (known_count < n) {
        while (!ready.empty()) {
            const Index i = ready.back();
            ready.pop_back();
            if (closed[at(i)] || unknowns[at(i)] != 1) continue;
            const Index lc = assignable(i);
            if (lc < 0) continue;  // not solvable for its last unknown: ends as a residual
            closed[at(i)] = 1;
            out.inner_rows.push_back(block.rows[at(i)]);
            out.inner_columns.push_back(block.columns[at(lc)]);
            make_known(lc);
        }
        if (known_count == n) break;

        Index best = -1, best_freed = -1;
        for (Index lc = 0; lc < n; ++lc) {
            if (known[at(lc)]) continue;
            if (best >= 0) {
                const Index pb = preference(best), pc = preference(lc);
                if (pc != pb) {
                    if (pc < pb) continue;
                } else {
                    const auto db = col_rows[at(best)].size(), dc = col_rows[at(lc)].size();
                    if (dc < db) continue;
                    if (dc == db) {
                        const Index freed = freed_by(lc);
                        if (best_freed < 0) best_freed = freed_by(best);
                        const bool better = freed > best_freed ||
                                            (freed == best_freed &&
                                             block.columns[at(lc)] < block.columns[at(best)]);
                        if (!better) continue;
                        best = lc;
                        best_freed = freed;
                        continue;
                    }
                }
            }
            best = lc;
            best_freed = -1;  // computed only when a tie needs it
        }
        out.tearing_columns.push_back(block.columns[at(best)]);
        make_known(best);
    }
    return out;
}

}  // namespace lbrm::graph
