#include "lang/graph/dulmage_mendelsohn.hpp"
#include "lang/graph/matching.hpp"

#include "support.hpp"

#include <set>
#include <stdexcept>

using namespace lbrm::graph;
using lbrm::graph::test::Rows;

namespace {

using Set = std::vector<std::int32_t>;

Bipartite without_row(const Bipartite& g, std::int32_t drop) {
    Rows rows;
    for (std::int32_t r = 0; r < g.rows; ++r)
        if (r != drop) rows.emplace_back(g.row(r).begin(), g.row(r).end());
    return Bipartite::from_rows(g.columns, rows);
}

Bipartite without_column(const Bipartite& g, std::int32_t drop) {
    Rows rows(static_cast<std::size_t>(g.rows));
    for (std::int32_t r = 0; r < g.rows; ++r)
        for (std::int32_t c : g.row(r))
            if (c != drop) rows[static_cast<std::size_t>(r)].push_back(c);
    return Bipartite::from_rows(g.columns, rows);
}

bool has(const Set& s, std::int32_t x) { return std::binary_search(s.begin(), s.end(), x); }

}  // namespace

TEST_CASE("an over-determined system: two equations for one variable") {
    // r0: f(x0) = 0, r1: g(x0) = 0, r2: h(x0, x1) = 0, r3: k(x2) = 0.
    const Bipartite g = Bipartite::from_rows(3, {{0}, {0}, {1, 0}, {2}});
    const Matching m = maximum_matching(g);
    const DulmageMendelsohn dm = dulmage_mendelsohn(g, m);
    CHECK(dm.over_rows == Set{0, 1});
    CHECK(dm.over_columns == Set{0});
    CHECK(dm.under_rows.empty());
    CHECK(dm.under_columns.empty());
    CHECK(dm.free_rows.size() == 1);
    CHECK(has(dm.over_rows, dm.free_rows[0]));
    CHECK(dm.free_columns.empty());
}

TEST_CASE("an under-determined system: one equation for two variables") {
    // r0: f(x0, x1) = 0, r1: g(x2) = 0, r2: h(x3, x2) = 0.
    const Bipartite g = Bipartite::from_rows(4, {{0, 1}, {2}, {3, 2}});
    const DulmageMendelsohn dm = dulmage_mendelsohn(g, maximum_matching(g));
    CHECK(dm.under_columns == Set{0, 1});
    CHECK(dm.under_rows == Set{0});
    CHECK(dm.over_rows.empty());
    CHECK(dm.over_columns.empty());
    CHECK(dm.free_columns.size() == 1);
    CHECK(dm.free_rows.empty());
}

TEST_CASE("both at once: the parts do not depend on the matching") {
    // Over: r0, r1, r2 in x0, x1 (three equations, two variables).
    // Well: r3 in x2 (and x1, known from the over part's point of view).
    // Under: r4, r5 in x3, x4, x5.
    const Bipartite g = Bipartite::from_rows(6, {{0, 1}, {1}, {0}, {2, 1}, {3, 4}, {4, 5}});
    const Matching a = maximum_matching(g);
    Matching b;
    for (std::int32_t r = g.rows - 1; r >= 0; --r) augment_from(g, b, r, {});
    for (const Matching* m : {&a, static_cast<const Matching*>(&b)}) {
        const DulmageMendelsohn dm = dulmage_mendelsohn(g, *m);
        CHECK(dm.over_rows == Set{0, 1, 2});
        CHECK(dm.over_columns == Set{0, 1});
        CHECK(dm.under_rows == Set{4, 5});
        CHECK(dm.under_columns == Set{3, 4, 5});
        CHECK(dm.free_rows.size() == 1);
        CHECK(dm.free_columns.size() == 1);
    }
}

TEST_CASE("a square regular system has empty over and under parts") {
    const Bipartite g = Bipartite::from_rows(3, {{0, 1}, {1, 2}, {2, 0}});
    const DulmageMendelsohn dm = dulmage_mendelsohn(g, maximum_matching(g));
    CHECK(dm.over_rows.empty());
    CHECK(dm.under_columns.empty());
    CHECK(dm.free_rows.empty());
    CHECK(dm.free_columns.empty());
}

TEST_CASE("a matching that is not maximum is refused, as is one that does not fit") {
    const Bipartite g = Bipartite::from_rows(1, {{0}});
    Matching empty;
    empty.var_of = {-1};
    empty.eq_of = {-1};
    CHECK_THROWS_AS(dulmage_mendelsohn(g, empty), std::invalid_argument);
    CHECK_THROWS_AS(dulmage_mendelsohn(g, Matching{}), std::invalid_argument);
}

TEST_CASE("random graphs: invariants, and membership equals brute force") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 1500; ++trial) {
        const std::int32_t rows = std::uniform_int_distribution<std::int32_t>(0, 10)(rng);
        const std::int32_t columns = std::uniform_int_distribution<std::int32_t>(0, 10)(rng);
        const Bipartite g = Bipartite::from_rows(columns, test::random_rows(rng, rows, columns, 3));
        const Matching m = maximum_matching(g);
        const DulmageMendelsohn dm = dulmage_mendelsohn(g, m);
        const std::int32_t size = m.size;

        for (const Set* s : {&dm.over_rows, &dm.over_columns, &dm.under_rows, &dm.under_columns,
                             &dm.free_rows, &dm.free_columns})
            REQUIRE(std::is_sorted(s->begin(), s->end()));
        // Over: every column matched into the part, the part closed under the rows' columns,
        // and exactly the unmatched rows in excess.
        for (std::int32_t c : dm.over_columns) {
            REQUIRE(m.eq_of[static_cast<std::size_t>(c)] >= 0);
            CHECK(has(dm.over_rows, m.eq_of[static_cast<std::size_t>(c)]));
        }
        for (std::int32_t r : dm.over_rows)
            for (std::int32_t c : g.row(r)) CHECK(has(dm.over_columns, c));
        CHECK(dm.over_rows.size() == dm.over_columns.size() + dm.free_rows.size());
        if (!dm.free_rows.empty()) CHECK(dm.over_rows.size() > dm.over_columns.size());
        // Under: symmetric, and every row using an under column belongs to it.
        for (std::int32_t r : dm.under_rows) {
            REQUIRE(m.var_of[static_cast<std::size_t>(r)] >= 0);
            CHECK(has(dm.under_columns, m.var_of[static_cast<std::size_t>(r)]));
        }
        for (std::int32_t r = 0; r < rows; ++r)
            for (std::int32_t c : g.row(r))
                if (has(dm.under_columns, c)) CHECK(has(dm.under_rows, r));
        CHECK(dm.under_columns.size() == dm.under_rows.size() + dm.free_columns.size());
        for (std::int32_t r : dm.over_rows) CHECK(!has(dm.under_rows, r));
        for (std::int32_t c : dm.over_columns) CHECK(!has(dm.under_columns, c));
        CHECK(static_cast<std::int32_t>(dm.free_rows.size()) == rows - size);
        CHECK(static_cast<std::int32_t>(dm.free_columns.size()) == columns - size);

        // Brute force: a row is over-determined iff some maximum matching leaves it out, i.e.
        // dropping it keeps the maximum; likewise for under-determined columns.
        for (std::int32_t r = 0; r < rows; ++r)
            CHECK(has(dm.over_rows, r) ==
                  (test::brute_force_matching_size(without_row(g, r)) == size));
        for (std::int32_t c = 0; c < columns; ++c)
            CHECK(has(dm.under_columns, c) ==
                  (test::brute_force_matching_size(without_column(g, c)) == size));
    }
}
