// Maximum bipartite matching (Hopcroft and Karp 1973, "An n^{5/2} algorithm for maximum matchings
// in bipartite graphs"), started from a Karp-Sipser greedy matching (Karp and Sipser 1981): on
// the sparse, nearly triangular incidence of equation systems the greedy start is usually
// already maximum, so Hopcroft-Karp only confirms it in one BFS.
//
// Everything is iterative: an augmenting path in a chain of 10^6 equations is 10^6 rows long.
#include "lang/graph/matching.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
constexpr Index none = -1;
constexpr Index unreached = std::numeric_limits<Index>::max();

std::size_t at(Index i) { return static_cast<std::size_t>(i); }

// Asked once per column: a std::function call per edge in the inner loops would dominate.
std::vector<char> allowed_mask(const Bipartite& g, const std::function<bool(Index)>& allowed) {
    std::vector<char> ok(at(g.columns), 1);
    if (allowed)
        for (Index c = 0; c < g.columns; ++c) ok[at(c)] = allowed(c) ? 1 : 0;
    return ok;
}

void match(Matching& m, Index r, Index c) {
    m.var_of[at(r)] = c;
    m.eq_of[at(c)] = r;
    ++m.size;
}

// Keeps the pairs of `warm` that are still edges of g over allowed columns (warm may predate rows
// or columns added since, so it may be shorter than g).
void take_warm(const Bipartite& g, const Matching& warm, const std::vector<char>& ok, Matching& m) {
    const Index n = std::min<Index>(g.rows, static_cast<Index>(warm.var_of.size()));
    for (Index r = 0; r < n; ++r) {
        const Index c = warm.var_of[at(r)];
        if (c < 0 || c >= g.columns || !ok[at(c)] || m.eq_of[at(c)] != none) continue;
        const auto cs = g.row(r);
        if (std::find(cs.begin(), cs.end(), c) != cs.end()) match(m, r, c);
    }
}

// Karp-Sipser on the row side: a row with a single free column must take it in some maximum
// matching, so those go first (and each match may create new ones); when none is left, the next
// free row takes its first free column. O(E) with the transpose.
void greedy(const Bipartite& g, const std::vector<char>& ok, Matching& m) {
    const Bipartite t = g.transposed();
    std::vector<Index> degree(at(g.rows), 0);  // free allowed columns of each free row
    std::vector<Index> forced;                 // free rows of degree one
    for (Index r = 0; r < g.rows; ++r) {
        if (m.var_of[at(r)] != none) continue;
        for (Index c : g.row(r))
            if (ok[at(c)] && m.eq_of[at(c)] == none) ++degree[at(r)];
        if (degree[at(r)] == 1) forced.push_back(r);
    }
    auto take = [&](Index r) {
        for (Index c : g.row(r)) {
            if (!ok[at(c)] || m.eq_of[at(c)] != none) continue;
            match(m, r, c);
            for (Index other : t.row(c))
                if (m.var_of[at(other)] == none && --degree[at(other)] == 1) forced.push_back(other);
            return;
        }
    };
    Index next = 0;
    for (;;) {
        while (!forced.empty()) {
            const Index r = forced.back();
            forced.pop_back();
            if (m.var_of[at(r)] == none && degree[at(r)] > 0) take(r);
        }
        while (next < g.rows && (m.var_of[at(next)] != none || degree[at(next)] <= 0)) ++next;
        if (next == g.rows) break;
        take(next);
    }
}

// One Hopcroft-Karp phase: BFS layers from all free rows up to the shortest augmenting length,
// then a maximal set of vertex-disjoint shortest augmenting paths by iterative DFS. Returns
// whether any path was found.
bool hopcroft_karp_phase(const Bipartite& g, const std::vector<char>& ok, Matching& m,
                         std::vector<Index>& free_rows, std::vector<Index>& dist,
                         std::vector<Index>& pos, std::vector<Index>& stack) {
    std::fill(dist.begin(), dist.end(), unreached);
    std::vector<Index>& queue = stack;  // the BFS queue, reused as the DFS stack below
    queue.clear();
    for (Index r : free_rows) {
        dist[at(r)] = 0;
        queue.push_back(r);
    }
    Index shortest = unreached;  // layer of the rows that reach a free column
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const Index r = queue[head];
        if (dist[at(r)] >= shortest) break;  // layers are in order: nothing shorter follows
        for (Index c : g.row(r)) {
            if (!ok[at(c)]) continue;
            const Index next = m.eq_of[at(c)];
            if (next == none) {
                shortest = dist[at(r)];
            } else if (dist[at(next)] == unreached) {
                dist[at(next)] = dist[at(r)] + 1;
                queue.push_back(next);
            }
        }
    }
    if (shortest == unreached) return false;

    for (Index r = 0; r < g.rows; ++r) pos[at(r)] = g.start[at(r)];
    bool found = false;
    for (Index root : free_rows) {
        stack.clear();
        stack.push_back(root);
        while (!stack.empty()) {
            const Index r = stack.back();
            if (pos[at(r)] == g.start[at(r) + 1] || dist[at(r)] > shortest) {
                dist[at(r)] = unreached;  // dead end for the rest of the phase
                stack.pop_back();
                continue;
            }
            const Index c = g.cols[at(pos[at(r)])];
            const Index next = ok[at(c)] ? m.eq_of[at(c)] : none;
            if (ok[at(c)] && next == none && dist[at(r)] == shortest) {
                // Augment: every row on the stack takes the column it left by (pos points at it).
                for (Index s : stack) {
                    const Index sc = g.cols[at(pos[at(s)])];
                    m.var_of[at(s)] = sc;
                    m.eq_of[at(sc)] = s;
                    dist[at(s)] = unreached;  // keeps this phase's paths vertex-disjoint
                }
                ++m.size;
                found = true;
                break;
            }
            if (ok[at(c)] && next != none && dist[at(next)] == dist[at(r)] + 1) {
                stack.push_back(next);  // pos[r] stays on c until next turns out dead
                continue;
            }
            ++pos[at(r)];
        }
    }
    return found;
}

}  // namespace

Matching maximum_matching(const Bipartite& g, const Matching* warm, MatchingStats* stats,
                          const std::function<bool(std::int32_t)>& allowed) {
    const std::vector<char> ok = allowed_mask(g, allowed);
    Matching m;
    m.var_of.assign(at(g.rows), none);
    m.eq_of.assign(at(g.columns), none);
    if (warm) take_warm(g, *warm, ok, m);
    greedy(g, ok, m);
    MatchingStats local;
    local.warm_start_size = m.size;

    std::vector<Index> free_rows, dist(at(g.rows)), pos(at(g.rows)), stack;
    for (Index r = 0; r < g.rows; ++r)
        if (m.var_of[at(r)] == none) free_rows.push_back(r);
    while (!free_rows.empty() && m.size < g.columns) {
        ++local.phases;
        if (!hopcroft_karp_phase(g, ok, m, free_rows, dist, pos, stack)) break;
        std::erase_if(free_rows, [&](Index r) { return m.var_of[at(r)] != none; });
    }
    if (stats) *stats = local;
    return m;
}

bool augment_from(const Bipartite& g, Matching& m, std::int32_t row,
                  const std::function<bool(std::int32_t)>& allowed,
                  std::vector<std::int32_t>* visited_rows,
                  std::vector<std::int32_t>* visited_columns) {
    if (row < 0 || row >= g.rows)
        throw std::out_of_range("augment_from: row " + std::to_string(row) + " outside the graph");
    // Pantelides adds rows and columns between calls: the matching grows with the graph.
    if (m.var_of.size() < at(g.rows)) m.var_of.resize(at(g.rows), none);
    if (m.eq_of.size() < at(g.columns)) m.eq_of.resize(at(g.columns), none);
    if (m.var_of[at(row)] != none)
        throw std::invalid_argument("augment_from: row " + std::to_string(row) + " is matched");

    // Marks are kept between calls (and cleared through the visit lists) so that one search costs
    // what it reaches, not O(rows + columns): Pantelides calls this once per row and more.
    thread_local std::vector<char> row_seen, column_seen;
    thread_local std::vector<Index> rows_list, columns_list;
    if (row_seen.size() < at(g.rows)) row_seen.resize(at(g.rows), 0);
    if (column_seen.size() < at(g.columns)) column_seen.resize(at(g.columns), 0);
    rows_list.clear();
    columns_list.clear();
    auto usable = [&](Index c) { return !allowed || allowed(c); };

    // Pantelides' AUGMENTPATH: a row first looks for a free column of its own, only then descends
    // through its matched columns not yet coloured. stack[k] left by columns via[k].
    std::vector<Index> stack{row}, via{none}, pos{g.start[at(row)]};
    row_seen[at(row)] = 1;
    rows_list.push_back(row);
    Index free_column = none;
    auto find_free = [&](Index r) {
        for (Index c : g.row(r))
            if (m.eq_of[at(c)] == none && usable(c)) return c;
        return none;
    };
    free_column = find_free(row);
    while (free_column == none && !stack.empty()) {
        const Index r = stack.back();
        Index& p = pos.back();
        if (p == g.start[at(r) + 1]) {
            stack.pop_back();
            via.pop_back();
            pos.pop_back();
            continue;
        }
        const Index c = g.cols[at(p++)];
        if (column_seen[at(c)] || !usable(c)) continue;
        column_seen[at(c)] = 1;
        columns_list.push_back(c);
        const Index next = m.eq_of[at(c)];
        if (next == none || row_seen[at(next)]) continue;  // free ones were found by find_free
        row_seen[at(next)] = 1;
        rows_list.push_back(next);
        via.back() = c;
        stack.push_back(next);
        via.push_back(none);
        pos.push_back(g.start[at(next)]);
        free_column = find_free(next);
    }
    const bool found = free_column != none;
    if (found) {
        via.back() = free_column;
        for (std::size_t k = 0; k < stack.size(); ++k) {
            m.var_of[at(stack[k])] = via[k];
            m.eq_of[at(via[k])] = stack[k];
        }
        ++m.size;
    }
    for (Index r : rows_list) row_seen[at(r)] = 0;
    for (Index c : columns_list) column_seen[at(c)] = 0;
    if (visited_rows) {
        visited_rows->clear();
        if (!found) *visited_rows = rows_list;
    }
    if (visited_columns) {
        visited_columns->clear();
        if (!found) *visited_columns = columns_list;
    }
    return found;
}

}  // namespace lbrm::graph
