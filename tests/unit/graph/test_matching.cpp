#include "lang/graph/matching.hpp"

#include "support.hpp"

#include <chrono>
#include <set>
#include <stdexcept>

using namespace lbrm::graph;
using lbrm::graph::test::Rows;

namespace {

// The graph without the columns `allowed` excludes, for an independent reference size.
Bipartite restricted(const Bipartite& g, const std::function<bool(std::int32_t)>& allowed) {
    Rows rows(static_cast<std::size_t>(g.rows));
    for (std::int32_t r = 0; r < g.rows; ++r)
        for (std::int32_t c : g.row(r))
            if (allowed(c)) rows[static_cast<std::size_t>(r)].push_back(c);
    return Bipartite::from_rows(g.columns, rows);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("maximum matching size equals brute force on small random graphs") {
    std::mt19937 rng(1);
    int greedy_not_maximum = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const std::int32_t rows = std::uniform_int_distribution<std::int32_t>(0, 12)(rng);
        const std::int32_t columns = std::uniform_int_distribution<std::int32_t>(0, 12)(rng);
        const std::int32_t degree = std::uniform_int_distribution<std::int32_t>(1, 4)(rng);
        const Bipartite g = Bipartite::from_rows(columns, test::random_rows(rng, rows, columns, degree));
        MatchingStats stats;
        const Matching m = maximum_matching(g, nullptr, &stats);
        test::check_matching(g, m);
        REQUIRE(m.size == test::brute_force_matching_size(g));
        CHECK(stats.warm_start_size <= m.size);
        if (stats.warm_start_size < m.size) ++greedy_not_maximum;
    }
    // Hopcroft-Karp itself must have been exercised, not only the greedy start.
    CHECK(greedy_not_maximum > 0);
    MESSAGE("greedy start not maximum in " << greedy_not_maximum << " of 3000 graphs");
}

TEST_CASE("maximum matching size equals Kuhn's augmenting paths on larger random graphs") {
    std::mt19937 rng(2);
    for (int trial = 0; trial < 300; ++trial) {
        const std::int32_t rows = std::uniform_int_distribution<std::int32_t>(1, 300)(rng);
        const std::int32_t columns = std::uniform_int_distribution<std::int32_t>(1, 300)(rng);
        const std::int32_t degree = std::uniform_int_distribution<std::int32_t>(1, 5)(rng);
        const Bipartite g = Bipartite::from_rows(columns, test::random_rows(rng, rows, columns, degree));
        const Matching m = maximum_matching(g);
        test::check_matching(g, m);
        REQUIRE(m.size == test::kuhn_matching_size(g));
    }
}

TEST_CASE("excluded columns are never matched and the size is the restricted maximum") {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 1000; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(1, 12)(rng);
        const Bipartite g = Bipartite::from_rows(n, test::random_rows(rng, n, n, 4));
        const std::uint32_t excluded = std::uniform_int_distribution<std::uint32_t>(0, (1u << n) - 1)(rng);
        const auto allowed = [excluded](std::int32_t c) { return ((excluded >> c) & 1u) == 0; };
        const Matching m = maximum_matching(g, nullptr, nullptr, allowed);
        test::check_matching(g, m);
        for (std::int32_t c = 0; c < n; ++c)
            if (!allowed(c)) REQUIRE(m.eq_of[static_cast<std::size_t>(c)] == -1);
        REQUIRE(m.size == test::brute_force_matching_size(restricted(g, allowed)));
    }
}

TEST_CASE("a maximum warm start is kept as it is") {
    std::mt19937 rng(4);
    for (int trial = 0; trial < 500; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(1, 40)(rng);
        const Rows lists = test::random_rows(rng, n, n, 4);
        const Bipartite g = Bipartite::from_rows(n, lists);
        // A maximum matching found by a different method (augment_from from the last row down).
        Matching warm;
        warm.var_of.assign(static_cast<std::size_t>(n), -1);
        warm.eq_of.assign(static_cast<std::size_t>(n), -1);
        for (std::int32_t r = n - 1; r >= 0; --r) augment_from(g, warm, r, {});
        MatchingStats stats;
        const Matching m = maximum_matching(g, &warm, &stats);
        CHECK(m.var_of == warm.var_of);
        CHECK(m.size == warm.size);
        CHECK(stats.warm_start_size == warm.size);
    }
}

TEST_CASE("a partial warm start: its rows stay matched, invalid pairs are dropped") {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 500; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(2, 12)(rng);
        const Bipartite g = Bipartite::from_rows(n, test::random_rows(rng, n, n, 3));
        const Matching full = maximum_matching(g);
        // Keep about half of a maximum matching's pairs, for the first rows only (as if rows
        // had been added since), and add one pair that is not an edge.
        Matching warm;
        warm.var_of.assign(static_cast<std::size_t>(n - 1), -1);
        warm.eq_of.assign(static_cast<std::size_t>(n), -1);
        for (std::int32_t r = 0; r + 1 < n; ++r) {
            const std::int32_t c = full.var_of[static_cast<std::size_t>(r)];
            if (c >= 0 && rng() % 2 == 0) {
                warm.var_of[static_cast<std::size_t>(r)] = c;
                warm.eq_of[static_cast<std::size_t>(c)] = r;
                ++warm.size;
            }
        }
        std::int32_t bogus_row = -1;
        for (std::int32_t r = 0; r + 1 < n && bogus_row < 0; ++r) {
            if (warm.var_of[static_cast<std::size_t>(r)] >= 0) continue;
            const auto cs = g.row(r);
            for (std::int32_t c = 0; c < n; ++c)
                if (warm.eq_of[static_cast<std::size_t>(c)] < 0 &&
                    std::find(cs.begin(), cs.end(), c) == cs.end()) {
                    warm.var_of[static_cast<std::size_t>(r)] = c;  // not an edge of g
                    bogus_row = r;
                    break;
                }
        }
        const Matching m = maximum_matching(g, &warm);
        test::check_matching(g, m);
        REQUIRE(m.size == full.size);
        for (std::int32_t r = 0; r + 1 < n; ++r)
            if (r != bogus_row && warm.var_of[static_cast<std::size_t>(r)] >= 0)
                CHECK(m.var_of[static_cast<std::size_t>(r)] >= 0);
    }
}

TEST_CASE("augment_from row by row reaches the maximum; a failed search reports its colouring") {
    std::mt19937 rng(6);
    for (int trial = 0; trial < 2000; ++trial) {
        const std::int32_t rows = std::uniform_int_distribution<std::int32_t>(1, 12)(rng);
        const std::int32_t columns = std::uniform_int_distribution<std::int32_t>(1, 12)(rng);
        const Bipartite g = Bipartite::from_rows(columns, test::random_rows(rng, rows, columns, 3));
        const std::uint32_t excluded = std::uniform_int_distribution<std::uint32_t>(0, 7)(rng) == 0
                                           ? static_cast<std::uint32_t>(rng())
                                           : 0u;
        const auto allowed = [excluded](std::int32_t c) { return ((excluded >> c) & 1u) == 0; };
        Matching m;  // empty: augment_from grows it to the graph
        for (std::int32_t r = 0; r < rows; ++r) {
            std::vector<std::int32_t> vr{99}, vc{99};
            const std::int32_t before = m.size;
            const bool ok = augment_from(g, m, r, allowed, &vr, &vc);
            REQUIRE(m.size == before + (ok ? 1 : 0));
            if (ok) {
                CHECK(vr.empty());
                CHECK(vc.empty());
                continue;
            }
            // Independent alternating reachability from r: rows reached through matched columns.
            std::set<std::int32_t> reach_rows{r}, reach_cols;
            std::vector<std::int32_t> todo{r};
            while (!todo.empty()) {
                const std::int32_t x = todo.back();
                todo.pop_back();
                for (std::int32_t c : g.row(x)) {
                    if (!allowed(c) || !reach_cols.insert(c).second) continue;
                    const std::int32_t y = m.eq_of[static_cast<std::size_t>(c)];
                    REQUIRE(y >= 0);  // a free allowed column would have been an augmenting path
                    if (reach_rows.insert(y).second) todo.push_back(y);
                }
            }
            CHECK(std::set<std::int32_t>(vr.begin(), vr.end()) == reach_rows);
            CHECK(std::set<std::int32_t>(vc.begin(), vc.end()) == reach_cols);
            CHECK(vr.size() == vc.size() + 1);  // structurally singular: one row too many
        }
        test::check_matching(g, m);
        REQUIRE(m.size == test::brute_force_matching_size(restricted(g, allowed)));
    }
}

TEST_CASE("augment_from refuses a matched row or a row outside the graph") {
    const Bipartite g = Bipartite::from_rows(1, {{0}});
    Matching m;
    CHECK(augment_from(g, m, 0, {}));
    CHECK_THROWS_AS(augment_from(g, m, 0, {}), std::invalid_argument);
    CHECK_THROWS_AS(augment_from(g, m, 1, {}), std::out_of_range);
}

TEST_CASE("scale: a chain of 1,000,000 equations, and one augmenting path through all of it") {
    const std::int32_t n = 1'000'000;
    // Row i uses x_i and x_{i+1}; the last row only x_{n-1}.
    Rows lists(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) {
        lists[static_cast<std::size_t>(i)].push_back(i);
        if (i + 1 < n) lists[static_cast<std::size_t>(i)].push_back(i + 1);
    }
    const Bipartite g = Bipartite::from_rows(n, lists);

    auto t0 = std::chrono::steady_clock::now();
    MatchingStats stats;
    const Matching m = maximum_matching(g, nullptr, &stats);
    const double cold = seconds_since(t0);
    CHECK(m.perfect());
    CHECK(stats.warm_start_size == n);

    // A maximal but not maximum warm start: row i -> x_{i+1}, so the last row's only column is
    // taken and the single augmenting path runs through every row.
    Matching warm;
    warm.var_of.assign(static_cast<std::size_t>(n), -1);
    warm.eq_of.assign(static_cast<std::size_t>(n), -1);
    for (std::int32_t i = 0; i + 1 < n; ++i) {
        warm.var_of[static_cast<std::size_t>(i)] = i + 1;
        warm.eq_of[static_cast<std::size_t>(i + 1)] = i;
    }
    warm.size = n - 1;
    t0 = std::chrono::steady_clock::now();
    const Matching hk = maximum_matching(g, &warm, &stats);
    const double deep = seconds_since(t0);
    CHECK(hk.perfect());
    CHECK(stats.warm_start_size == n - 1);
    CHECK(stats.phases == 1);
    for (std::int32_t i = 0; i < n; ++i) REQUIRE(hk.var_of[static_cast<std::size_t>(i)] == i);

    Matching again = warm;
    t0 = std::chrono::steady_clock::now();
    CHECK(augment_from(g, again, n - 1, {}));
    const double single = seconds_since(t0);
    CHECK(again.var_of == hk.var_of);
    MESSAGE("1e6-row chain: greedy+Hopcroft-Karp " << cold << " s, 2e6-edge augmenting path "
            << deep << " s (Hopcroft-Karp) / " << single << " s (augment_from)");
}
