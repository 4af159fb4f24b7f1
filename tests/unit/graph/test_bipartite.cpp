#include "lang/graph/bipartite.hpp"

#include "support.hpp"

#include <set>
#include <stdexcept>

using namespace lbrm::graph;
using lbrm::graph::test::Rows;

TEST_CASE("from_rows removes duplicates and keeps the first-seen order") {
    const Bipartite g = Bipartite::from_rows(5, {{3, 1, 3, 0, 1}, {}, {4, 4}});
    CHECK(g.rows == 3);
    CHECK(g.columns == 5);
    CHECK(g.edges() == 4);
    CHECK(std::vector<std::int32_t>(g.row(0).begin(), g.row(0).end()) ==
          std::vector<std::int32_t>{3, 1, 0});
    CHECK(g.row(1).empty());
    CHECK(std::vector<std::int32_t>(g.row(2).begin(), g.row(2).end()) ==
          std::vector<std::int32_t>{4});
}

TEST_CASE("from_rows refuses columns outside the graph") {
    CHECK_THROWS_AS(Bipartite::from_rows(2, {{0, 2}}), std::out_of_range);
    CHECK_THROWS_AS(Bipartite::from_rows(2, {{-1}}), std::out_of_range);
}

TEST_CASE("an empty graph and its transpose") {
    const Bipartite g = Bipartite::from_rows(3, {});
    CHECK(g.rows == 0);
    CHECK(g.edges() == 0);
    const Bipartite t = g.transposed();
    CHECK(t.rows == 3);
    CHECK(t.columns == 0);
    for (std::int32_t c = 0; c < 3; ++c) CHECK(t.row(c).empty());
}

TEST_CASE("transposed lists each column's rows in increasing order, and twice is the identity") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const std::int32_t rows = std::uniform_int_distribution<std::int32_t>(0, 30)(rng);
        const std::int32_t columns = std::uniform_int_distribution<std::int32_t>(1, 30)(rng);
        const Rows lists = test::random_rows(rng, rows, columns, 6);
        const Bipartite g = Bipartite::from_rows(columns, lists);
        const Bipartite t = g.transposed();
        REQUIRE(t.rows == columns);
        REQUIRE(t.columns == rows);
        REQUIRE(t.edges() == g.edges());
        std::set<std::pair<std::int32_t, std::int32_t>> edges, back;
        for (std::int32_t r = 0; r < rows; ++r)
            for (std::int32_t c : g.row(r)) edges.insert({r, c});
        for (std::int32_t c = 0; c < columns; ++c) {
            const auto rs = t.row(c);
            CHECK(std::is_sorted(rs.begin(), rs.end()));
            for (std::int32_t r : rs) back.insert({r, c});
        }
        CHECK(edges == back);
        const Bipartite tt = t.transposed();
        // Row lists come back sorted (the transpose fills in increasing order).
        for (std::int32_t r = 0; r < rows; ++r) {
            std::vector<std::int32_t> expected(g.row(r).begin(), g.row(r).end());
            std::sort(expected.begin(), expected.end());
            CHECK(std::vector<std::int32_t>(tt.row(r).begin(), tt.row(r).end()) == expected);
        }
    }
}
