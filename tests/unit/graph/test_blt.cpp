#include "lang/graph/blt.hpp"
#include "lang/graph/matching.hpp"

#include "support.hpp"

#include <chrono>
#include <numeric>
#include <stdexcept>

using namespace lbrm::graph;
using lbrm::graph::test::Rows;

namespace {

// A random square graph with a perfect matching: row r always uses column perm[r].
Bipartite random_regular(std::mt19937& rng, std::int32_t n, std::int32_t extra) {
    std::vector<std::int32_t> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Rows rows = test::random_rows(rng, n, n, extra);
    for (std::int32_t r = 0; r < n; ++r)
        rows[static_cast<std::size_t>(r)].push_back(perm[static_cast<std::size_t>(r)]);
    return Bipartite::from_rows(n, rows);
}

// Checks the blocks against g and m: a partition of the rows, columns the matched ones, and each
// block uses only variables of itself and of earlier blocks. Returns row -> block.
std::vector<std::int32_t> check_blocks(const Bipartite& g, const Matching& m,
                                       const std::vector<Block>& blocks) {
    std::vector<std::int32_t> block_of(static_cast<std::size_t>(g.rows), -1);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        REQUIRE(!blocks[b].rows.empty());
        REQUIRE(blocks[b].rows.size() == blocks[b].columns.size());
        REQUIRE(std::is_sorted(blocks[b].rows.begin(), blocks[b].rows.end()));
        for (std::size_t k = 0; k < blocks[b].rows.size(); ++k) {
            const std::int32_t r = blocks[b].rows[k];
            REQUIRE(block_of[static_cast<std::size_t>(r)] == -1);
            block_of[static_cast<std::size_t>(r)] = static_cast<std::int32_t>(b);
            REQUIRE(blocks[b].columns[k] == m.var_of[static_cast<std::size_t>(r)]);
        }
    }
    for (std::int32_t r = 0; r < g.rows; ++r) REQUIRE(block_of[static_cast<std::size_t>(r)] >= 0);
    for (std::int32_t r = 0; r < g.rows; ++r)
        for (std::int32_t c : g.row(r)) {
            const std::int32_t source = m.eq_of[static_cast<std::size_t>(c)];
            if (source >= 0)
                REQUIRE(block_of[static_cast<std::size_t>(source)] <=
                        block_of[static_cast<std::size_t>(r)]);
        }
    return block_of;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("a hand-made system: blocks in solving order") {
    // r0: x0 = f(x1, x2)   (loop with r1)      r2: x2 = 1
    // r1: x1 = g(x0)                            r3: x3 = h(x0, x2)
    const Bipartite g = Bipartite::from_rows(4, {{0, 1, 2}, {1, 0}, {2}, {3, 0, 2}});
    const Matching m = maximum_matching(g);
    REQUIRE(m.perfect());
    const std::vector<Block> blocks = blt(g, m);
    REQUIRE(blocks.size() == 3);
    CHECK(blocks[0].rows == std::vector<std::int32_t>{2});
    CHECK(blocks[1].rows == std::vector<std::int32_t>{0, 1});
    CHECK(blocks[2].rows == std::vector<std::int32_t>{3});
    check_blocks(g, m, blocks);
}

TEST_CASE("unmatched columns are known inputs; an unmatched row is refused") {
    // x2 is a state: used, never computed.
    const Bipartite g = Bipartite::from_rows(3, {{0, 2}, {1, 0, 2}});
    const Matching m = maximum_matching(g, nullptr, nullptr, [](std::int32_t c) { return c != 2; });
    const std::vector<Block> blocks = blt(g, m);
    REQUIRE(blocks.size() == 2);
    CHECK(blocks[0].rows == std::vector<std::int32_t>{0});
    CHECK(blocks[1].rows == std::vector<std::int32_t>{1});
    const Bipartite over = Bipartite::from_rows(1, {{0}, {0}});
    CHECK_THROWS_AS(blt(over, maximum_matching(over)), std::invalid_argument);
}

TEST_CASE("random graphs: blocks are the strongly connected components, in dependency order") {
    std::mt19937 rng(21);
    for (int trial = 0; trial < 1000; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(1, 40)(rng);
        const std::int32_t extra = std::uniform_int_distribution<std::int32_t>(0, 3)(rng);
        const Bipartite g = random_regular(rng, n, extra);
        const Matching m = maximum_matching(g);
        REQUIRE(m.perfect());
        const std::vector<Block> blocks = blt(g, m);
        const std::vector<std::int32_t> block_of = check_blocks(g, m, blocks);

        // Brute-force reachability on the dependency graph (Warshall's closure).
        std::vector<std::vector<char>> reach(static_cast<std::size_t>(n),
                                             std::vector<char>(static_cast<std::size_t>(n), 0));
        for (std::int32_t r = 0; r < n; ++r) {
            reach[static_cast<std::size_t>(r)][static_cast<std::size_t>(r)] = 1;
            for (std::int32_t c : g.row(r))
                reach[static_cast<std::size_t>(r)]
                     [static_cast<std::size_t>(m.eq_of[static_cast<std::size_t>(c)])] = 1;
        }
        for (std::size_t k = 0; k < reach.size(); ++k)
            for (std::size_t i = 0; i < reach.size(); ++i)
                if (reach[i][k])
                    for (std::size_t j = 0; j < reach.size(); ++j)
                        if (reach[k][j]) reach[i][j] = 1;
        for (std::size_t i = 0; i < reach.size(); ++i)
            for (std::size_t j = 0; j < reach.size(); ++j)
                REQUIRE((block_of[i] == block_of[j]) == (reach[i][j] && reach[j][i]));

        // Deterministic: the same input gives the same blocks.
        const std::vector<Block> again = blt(g, m);
        REQUIRE(again.size() == blocks.size());
        for (std::size_t b = 0; b < blocks.size(); ++b) CHECK(again[b].rows == blocks[b].rows);
    }
}

TEST_CASE("scale: a chain and a ring of 1,000,000 equations, matched and sorted") {
    const std::int32_t n = 1'000'000;
    // Chain: row i computes x_i from x_{i+1}, so row 0 depends (indirectly) on all others and
    // the depth-first search goes 10^6 rows deep.
    Rows chain(static_cast<std::size_t>(n)), ring(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) {
        chain[static_cast<std::size_t>(i)] = {i};
        if (i + 1 < n) chain[static_cast<std::size_t>(i)].push_back(i + 1);
        ring[static_cast<std::size_t>(i)] = {i, (i + 1) % n};
    }
    const Bipartite g = Bipartite::from_rows(n, chain);
    auto t0 = std::chrono::steady_clock::now();
    const Matching m = maximum_matching(g);
    const double match_time = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const std::vector<Block> blocks = blt(g, m);
    const double blt_time = seconds_since(t0);
    REQUIRE(m.perfect());
    REQUIRE(blocks.size() == static_cast<std::size_t>(n));
    for (std::int32_t b = 0; b < n; ++b)
        REQUIRE(blocks[static_cast<std::size_t>(b)].rows == std::vector<std::int32_t>{n - 1 - b});

    const Bipartite h = Bipartite::from_rows(n, ring);
    t0 = std::chrono::steady_clock::now();
    const Matching mr = maximum_matching(h);
    const std::vector<Block> loop = blt(h, mr);
    const double ring_time = seconds_since(t0);
    REQUIRE(mr.perfect());
    REQUIRE(loop.size() == 1);
    CHECK(loop[0].rows.size() == static_cast<std::size_t>(n));
    MESSAGE("1e6-equation chain: matching " << match_time << " s, BLT " << blt_time
            << " s; 1e6-equation ring: matching + BLT " << ring_time << " s");
}
