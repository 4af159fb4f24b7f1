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
// Then a clean-up pass drops the tearing columns that the others make computable anyway (the
// greedy order can tear a column that a later tear would have freed).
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

// The block in local numbers, and the state of one causalization of it: which columns are known
// and which rows are assigned (or left as residuals since all their columns became known).
struct Loop {
    static constexpr char open = 0, assigned = 1, residual = 2;
    Index n = 0;
    std::vector<std::vector<Index>> row_cols, col_rows;
    std::vector<std::vector<char>> row_solvable;  // parallel to row_cols

    std::vector<Index> unknowns;  // per row: its columns not yet known
    std::vector<char> known, closed;
    std::vector<Index> ready;     // rows that had one unknown left when last counted
    std::vector<Index> assigned_rows, assigned_columns;
    Index known_count = 0;

    void reset() {
        unknowns.resize(at(n));
        known.assign(at(n), 0);
        closed.assign(at(n), open);
        ready.clear();
        assigned_rows.clear();
        assigned_columns.clear();
        known_count = 0;
        for (Index i = 0; i < n; ++i) {
            unknowns[at(i)] = static_cast<Index>(row_cols[at(i)].size());
            if (unknowns[at(i)] == 1) ready.push_back(i);
            if (unknowns[at(i)] == 0) closed[at(i)] = residual;
        }
    }
    void make_known(Index lc) {
        known[at(lc)] = 1;
        ++known_count;
        for (Index i : col_rows[at(lc)]) {
            if (closed[at(i)] != open) continue;
            if (--unknowns[at(i)] == 1) ready.push_back(i);
            if (unknowns[at(i)] == 0) closed[at(i)] = residual;
        }
    }
    // Assigns rows with one unknown left while there are any. A row that cannot be solved for
    // its last unknown waits: it becomes a residual once that column is known otherwise.
    void propagate() {
        while (!ready.empty()) {
            const Index i = ready.back();
            ready.pop_back();
            if (closed[at(i)] != open || unknowns[at(i)] != 1) continue;
            const Index lc = single_unknown(i);
            if (lc < 0) continue;
            closed[at(i)] = assigned;
            assigned_rows.push_back(i);
            assigned_columns.push_back(lc);
            make_known(lc);
        }
    }
    // The single unknown of row i if i can be solved for it, else -1.
    Index single_unknown(Index i) const {
        const auto& cs = row_cols[at(i)];
        for (std::size_t k = 0; k < cs.size(); ++k)
            if (!known[at(cs[k])]) return row_solvable[at(i)][k] ? cs[k] : Index{-1};
        return -1;
    }
    // Rows that become assignable once lc is known: open, two unknowns, solvable for the other.
    Index freed_by(Index lc) const {
        Index count = 0;
        for (Index i : col_rows[at(lc)]) {
            if (closed[at(i)] != open || unknowns[at(i)] != 2) continue;
            const auto& cs = row_cols[at(i)];
            for (std::size_t k = 0; k < cs.size(); ++k)
                if (!known[at(cs[k])] && cs[k] != lc && row_solvable[at(i)][k]) ++count;
        }
        return count;
    }
};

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
    Loop loop;
    loop.n = n;
    loop.row_cols.resize(at(n));
    loop.col_rows.resize(at(n));
    loop.row_solvable.resize(at(n));
    for (Index i = 0; i < n; ++i) {
        const Index r = block.rows[at(i)];
        for (Index c : g.row(r)) {
            const Index lc = local(c);
            if (lc < 0 || contains(loop.row_cols[at(i)], lc)) continue;
            loop.row_cols[at(i)].push_back(lc);
            loop.col_rows[at(lc)].push_back(i);
            loop.row_solvable[at(i)].push_back(!in.solvable || contains(in.solvable->row(r), c));
        }
    }
    auto preference = [&](Index lc) {
        return in.preference.empty() ? 0 : in.preference[at(block.columns[at(lc)])];
    };

    // The heuristic proper: causalize, and when stuck tear the best column and go on.
    std::vector<Index> torn;
    loop.reset();
    while (loop.propagate(), loop.known_count < n) {
        Index best = -1, best_freed = -1;
        for (Index lc = 0; lc < n; ++lc) {
            if (loop.known[at(lc)]) continue;
            if (best >= 0) {
                const Index pb = preference(best), pc = preference(lc);
                if (pc != pb) {
                    if (pc < pb) continue;
                } else {
                    const auto db = loop.col_rows[at(best)].size();
                    const auto dc = loop.col_rows[at(lc)].size();
                    if (dc < db) continue;
                    if (dc == db) {
                        const Index freed = loop.freed_by(lc);
                        if (best_freed < 0) best_freed = loop.freed_by(best);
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
        torn.push_back(best);
        loop.make_known(best);
    }

    // A column torn early may have become computable through columns torn after it: drop every
    // tearing column the others make redundant (least preferred and latest chosen first). Each
    // test is one causalization, O(E); the closure is monotone, so the order within it is free.
    std::vector<Index> order(torn.rbegin(), torn.rend());
    std::stable_sort(order.begin(), order.end(),
                     [&](Index a, Index b) { return preference(a) < preference(b); });
    std::vector<char> keep(at(n), 0);
    for (Index lc : torn) keep[at(lc)] = 1;
    for (Index candidate : order) {
        keep[at(candidate)] = 0;
        loop.reset();
        for (Index lc : torn)
            if (keep[at(lc)]) loop.make_known(lc);
        loop.propagate();
        if (loop.known_count < n) keep[at(candidate)] = 1;
    }

    // The final causalization, recorded.
    loop.reset();
    for (Index lc : torn)
        if (keep[at(lc)]) {
            out.tearing_columns.push_back(block.columns[at(lc)]);
            loop.make_known(lc);
        }
    loop.propagate();
    for (std::size_t k = 0; k < loop.assigned_rows.size(); ++k) {
        out.inner_rows.push_back(block.rows[at(loop.assigned_rows[k])]);
        out.inner_columns.push_back(block.columns[at(loop.assigned_columns[k])]);
    }
    for (Index i = 0; i < n; ++i)
        if (loop.closed[at(i)] == Loop::residual) out.residual_rows.push_back(block.rows[at(i)]);
    return out;
}

}  // namespace lbrm::graph
