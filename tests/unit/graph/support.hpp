// Shared fixtures for the graph unit tests: seeded random incidence graphs and independent,
// deliberately naive reference computations to compare the library's algorithms with.
#pragma once

#include "lang/graph/bipartite.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace lbrm::graph::test {

using Rows = std::vector<std::vector<std::int32_t>>;

/// A random graph: each row gets 0..max_degree columns drawn uniformly (duplicates allowed, so
/// from_rows' deduplication is exercised too).
inline Rows random_rows(std::mt19937& rng, std::int32_t rows, std::int32_t columns,
                        std::int32_t max_degree) {
    Rows out(static_cast<std::size_t>(rows));
    if (columns == 0) return out;
    std::uniform_int_distribution<std::int32_t> degree(0, max_degree), column(0, columns - 1);
    for (auto& r : out) {
        const std::int32_t d = degree(rng);
        for (std::int32_t k = 0; k < d; ++k) r.push_back(column(rng));
    }
    return out;
}

/// Maximum matching size by dynamic programming over the subsets of used columns (columns <= 16):
/// shares nothing with augmenting paths.
inline std::int32_t brute_force_matching_size(const Bipartite& g) {
    REQUIRE(g.columns <= 16);
    const std::size_t masks = std::size_t{1} << g.columns;
    std::vector<std::int32_t> best(masks, -1), next(masks, -1);
    best[0] = 0;
    for (std::int32_t r = 0; r < g.rows; ++r) {
        next = best;  // row r left unmatched
        for (std::size_t mask = 0; mask < masks; ++mask) {
            if (best[mask] < 0) continue;
            for (std::int32_t c : g.row(r)) {
                const std::size_t bit = std::size_t{1} << c;
                if (mask & bit) continue;
                next[mask | bit] = std::max(next[mask | bit], best[mask] + 1);
            }
        }
        best.swap(next);
    }
    return *std::max_element(best.begin(), best.end());
}

/// Kuhn's simple augmenting-path matching (one DFS per row, recursive: test graphs are small).
inline std::int32_t kuhn_matching_size(const Bipartite& g) {
    std::vector<std::int32_t> eq_of(static_cast<std::size_t>(g.columns), -1);
    std::vector<char> seen;
    auto try_row = [&](auto& self, std::int32_t r) -> bool {
        for (std::int32_t c : g.row(r)) {
            if (seen[static_cast<std::size_t>(c)]) continue;
            seen[static_cast<std::size_t>(c)] = 1;
            const std::int32_t other = eq_of[static_cast<std::size_t>(c)];
            if (other < 0 || self(self, other)) {
                eq_of[static_cast<std::size_t>(c)] = r;
                return true;
            }
        }
        return false;
    };
    std::int32_t size = 0;
    for (std::int32_t r = 0; r < g.rows; ++r) {
        seen.assign(static_cast<std::size_t>(g.columns), 0);
        if (try_row(try_row, r)) ++size;
    }
    return size;
}

/// A matching is consistent: var_of and eq_of are inverse, pairs are edges, size counts them.
inline void check_matching(const Bipartite& g, const Matching& m) {
    REQUIRE(m.var_of.size() == static_cast<std::size_t>(g.rows));
    REQUIRE(m.eq_of.size() == static_cast<std::size_t>(g.columns));
    std::int32_t pairs = 0;
    for (std::int32_t r = 0; r < g.rows; ++r) {
        const std::int32_t c = m.var_of[static_cast<std::size_t>(r)];
        if (c < 0) continue;
        ++pairs;
        REQUIRE(c < g.columns);
        REQUIRE(m.eq_of[static_cast<std::size_t>(c)] == r);
        const auto cs = g.row(r);
        REQUIRE(std::find(cs.begin(), cs.end(), c) != cs.end());
    }
    for (std::int32_t c = 0; c < g.columns; ++c) {
        const std::int32_t r = m.eq_of[static_cast<std::size_t>(c)];
        if (r >= 0) REQUIRE(m.var_of[static_cast<std::size_t>(r)] == c);
    }
    REQUIRE(pairs == m.size);
}

}  // namespace lbrm::graph::test
