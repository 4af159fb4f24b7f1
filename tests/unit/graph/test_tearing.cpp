#include "lang/graph/tearing.hpp"
#include "lang/graph/matching.hpp"

#include "support.hpp"

#include <chrono>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>

using namespace lbrm::graph;
using lbrm::graph::test::Rows;

namespace {

using Set = std::set<std::int32_t>;

bool solvable_pair(const Bipartite* solvable, std::int32_t r, std::int32_t c) {
    if (!solvable) return true;
    const auto cs = solvable->row(r);
    return std::find(cs.begin(), cs.end(), c) != cs.end();
}

// The result partitions the block, pairs are solvable, and the inner part is causal: at its turn
// each inner row has exactly its assigned column unknown, given the tearing columns.
void check_tearing(const Block& block, const TearingInput& in, const Tearing& t) {
    const Set rows(block.rows.begin(), block.rows.end()), columns(block.columns.begin(), block.columns.end());
    Set seen_rows, seen_columns;
    for (std::int32_t r : t.inner_rows) REQUIRE(seen_rows.insert(r).second);
    for (std::int32_t r : t.residual_rows) REQUIRE(seen_rows.insert(r).second);
    for (std::int32_t c : t.inner_columns) REQUIRE(seen_columns.insert(c).second);
    for (std::int32_t c : t.tearing_columns) REQUIRE(seen_columns.insert(c).second);
    REQUIRE(seen_rows == rows);
    REQUIRE(seen_columns == columns);
    REQUIRE(t.tearing_columns.size() == t.residual_rows.size());
    REQUIRE(t.inner_rows.size() == t.inner_columns.size());

    Set known(t.tearing_columns.begin(), t.tearing_columns.end());
    for (std::size_t k = 0; k < t.inner_rows.size(); ++k) {
        const std::int32_t r = t.inner_rows[k], c = t.inner_columns[k];
        REQUIRE(solvable_pair(in.solvable, r, c));
        Set unknown;
        for (std::int32_t x : in.incidence->row(r))
            if (columns.count(x) && !known.count(x)) unknown.insert(x);
        REQUIRE(unknown == Set{c});
        known.insert(c);
    }
}

// Whether knowing `torn` makes every block column computable by causal assignments. The set of
// computable columns is a monotone closure, so the greedy order does not matter.
bool feasible(const Block& block, const TearingInput& in, const Set& torn) {
    const Set columns(block.columns.begin(), block.columns.end());
    Set known = torn;
    std::vector<char> used(block.rows.size(), 0);
    for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t i = 0; i < block.rows.size(); ++i) {
            if (used[i]) continue;
            std::vector<std::int32_t> unknown;
            for (std::int32_t x : in.incidence->row(block.rows[i]))
                if (columns.count(x) && !known.count(x)) unknown.push_back(x);
            if (unknown.size() == 1 && solvable_pair(in.solvable, block.rows[i], unknown[0])) {
                used[i] = 1;
                known.insert(unknown[0]);
                progress = true;
            }
        }
    }
    return known == columns;
}

// The least number of tearing variables, by trying all column subsets by size (small blocks).
std::size_t minimum_tearing(const Block& block, const TearingInput& in) {
    const std::size_t n = block.columns.size();
    for (std::size_t size = 0; size <= n; ++size)
        for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
            if (static_cast<std::size_t>(__builtin_popcount(mask)) != size) continue;
            Set torn;
            for (std::size_t k = 0; k < n; ++k)
                if (mask >> k & 1u) torn.insert(block.columns[k]);
            if (feasible(block, in, torn)) return size;
        }
    return n;
}

Block whole(std::int32_t n) {
    Block b;
    b.rows.resize(static_cast<std::size_t>(n));
    std::iota(b.rows.begin(), b.rows.end(), 0);
    b.columns = b.rows;
    return b;
}

Rows ring_rows(std::int32_t n) {
    Rows rows(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) rows[static_cast<std::size_t>(i)] = {i, (i + 1) % n};
    return rows;
}

}  // namespace

TEST_CASE("a ring of n equations needs one tearing variable") {
    for (std::int32_t n = 2; n <= 60; ++n) {
        const Bipartite g = Bipartite::from_rows(n, ring_rows(n));
        TearingInput in;
        in.incidence = &g;
        const Tearing t = tear(whole(n), in);
        check_tearing(whole(n), in, t);
        CHECK(t.tearing_columns.size() == 1);
        CHECK(t.inner_rows.size() == static_cast<std::size_t>(n - 1));
    }
}

TEST_CASE("a dense block of n equations needs n - 1 tearing variables") {
    for (std::int32_t n = 1; n <= 12; ++n) {
        Rows rows(static_cast<std::size_t>(n));
        for (auto& r : rows)
            for (std::int32_t c = 0; c < n; ++c) r.push_back(c);
        const Bipartite g = Bipartite::from_rows(n, rows);
        TearingInput in;
        in.incidence = &g;
        const Tearing t = tear(whole(n), in);
        check_tearing(whole(n), in, t);
        CHECK(t.tearing_columns.size() == static_cast<std::size_t>(n - 1));
    }
}

TEST_CASE("only solvable pairs are assigned") {
    // r0 and r1 both in x0, x1; r0 can be solved for x0 only, r1 for x1 only.
    const Bipartite g = Bipartite::from_rows(2, {{0, 1}, {0, 1}});
    const Bipartite solvable = Bipartite::from_rows(2, {{0}, {1}});
    TearingInput in;
    in.incidence = &g;
    in.solvable = &solvable;
    const Tearing t = tear(whole(2), in);
    check_tearing(whole(2), in, t);
    REQUIRE(t.inner_rows.size() == 1);
    CHECK(((t.inner_rows[0] == 0 && t.inner_columns[0] == 0) ||
           (t.inner_rows[0] == 1 && t.inner_columns[0] == 1)));

    // Nothing solvable explicitly: everything is torn, every equation is a residual.
    const Bipartite none = Bipartite::from_rows(2, {{}, {}});
    in.solvable = &none;
    const Tearing all = tear(whole(2), in);
    check_tearing(whole(2), in, all);
    CHECK(all.tearing_columns.size() == 2);
    CHECK(all.inner_rows.empty());

    // A ring whose equations are solvable only for their second variable is still torn once.
    const std::int32_t n = 7;
    const Bipartite ring = Bipartite::from_rows(n, ring_rows(n));
    Rows second(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) second[static_cast<std::size_t>(i)] = {(i + 1) % n};
    const Bipartite ring_solvable = Bipartite::from_rows(n, second);
    in.incidence = &ring;
    in.solvable = &ring_solvable;
    const Tearing r = tear(whole(n), in);
    check_tearing(whole(n), in, r);
    CHECK(r.tearing_columns.size() == 1);
}

TEST_CASE("the preferred column is torn") {
    const std::int32_t n = 9;
    const Bipartite g = Bipartite::from_rows(n, ring_rows(n));
    TearingInput in;
    in.incidence = &g;
    in.preference.assign(static_cast<std::size_t>(n), 0);
    in.preference[5] = 1;
    const Tearing t = tear(whole(n), in);
    check_tearing(whole(n), in, t);
    CHECK(t.tearing_columns == std::vector<std::int32_t>{5});
    in.preference.clear();
    CHECK(tear(whole(n), in).tearing_columns == std::vector<std::int32_t>{0});  // lowest column
}

TEST_CASE("the most frequent variable is torn first") {
    // x3 occurs in all four equations; knowing it makes the rest a chain.
    const Bipartite g = Bipartite::from_rows(4, {{0, 3}, {1, 0, 3}, {2, 1, 3}, {3, 2, 0}});
    TearingInput in;
    in.incidence = &g;
    const Tearing t = tear(whole(4), in);
    check_tearing(whole(4), in, t);
    CHECK(t.tearing_columns == std::vector<std::int32_t>{3});
}

TEST_CASE("a block above max_block_size is left untorn; blocks are local to the system") {
    const std::int32_t n = 6;
    const Bipartite g = Bipartite::from_rows(n, ring_rows(n));
    TearingInput in;
    in.incidence = &g;
    in.max_block_size = 5;
    const Tearing t = tear(whole(n), in);
    check_tearing(whole(n), in, t);
    CHECK(t.tearing_columns.size() == static_cast<std::size_t>(n));

    // A block of a larger system: columns outside the block are known and ignored.
    const Bipartite big = Bipartite::from_rows(5, {{4}, {0, 1, 4}, {1, 0, 4}, {2}, {3, 2}});
    Block b;
    b.rows = {1, 2};
    b.columns = {0, 1};
    in.incidence = &big;
    in.max_block_size = 2000;
    const Tearing u = tear(b, in);
    check_tearing(b, in, u);
    CHECK(u.tearing_columns.size() == 1);
}

TEST_CASE("bad input is refused") {
    const Bipartite g = Bipartite::from_rows(2, {{0, 1}, {0, 1}});
    TearingInput in;
    CHECK_THROWS_AS(tear(whole(2), in), std::invalid_argument);
    in.incidence = &g;
    Block uneven = whole(2);
    uneven.columns.pop_back();
    CHECK_THROWS_AS(tear(uneven, in), std::invalid_argument);
    Block twice = whole(2);
    twice.columns = {1, 1};
    CHECK_THROWS_AS(tear(twice, in), std::invalid_argument);
    in.preference = {1};
    CHECK_THROWS_AS(tear(whole(2), in), std::invalid_argument);
}

TEST_CASE("random blocks: valid tearings, and how far from the optimum") {
    std::mt19937 rng(31);
    std::size_t heuristic = 0, optimum = 0, blocks = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(2, 9)(rng);
        Rows rows = test::random_rows(rng, n, n, 3);
        Rows solvable_rows(static_cast<std::size_t>(n));
        for (std::int32_t r = 0; r < n; ++r) {
            rows[static_cast<std::size_t>(r)].push_back(r);  // the diagonal keeps it regular
            for (std::int32_t c : rows[static_cast<std::size_t>(r)])
                if (rng() % 4 != 0) solvable_rows[static_cast<std::size_t>(r)].push_back(c);
        }
        const Bipartite g = Bipartite::from_rows(n, rows);
        const Bipartite solvable = Bipartite::from_rows(n, solvable_rows);
        TearingInput in;
        in.incidence = &g;
        in.solvable = &solvable;
        if (trial % 3 == 0) {
            in.preference.resize(static_cast<std::size_t>(n));
            for (auto& p : in.preference) p = static_cast<std::int32_t>(rng() % 3);
        }
        // Tear the whole system as one block (not necessarily strongly connected: tearing must
        // still be valid), and a random sub-block in shuffled order.
        Block all = whole(n);
        std::shuffle(all.columns.begin(), all.columns.end(), rng);
        const Tearing t = tear(all, in);
        check_tearing(all, in, t);
        const Set torn(t.tearing_columns.begin(), t.tearing_columns.end());
        REQUIRE(feasible(all, in, torn));
        for (std::int32_t c : torn) {  // minimal by inclusion: no tearing column is redundant
            Set fewer = torn;
            fewer.erase(c);
            CHECK(!feasible(all, in, fewer));
        }
        const std::size_t best = minimum_tearing(all, in);
        REQUIRE(t.tearing_columns.size() >= best);
        heuristic += t.tearing_columns.size();
        optimum += best;
        ++blocks;

        Block part;
        for (std::int32_t k = 0; k < n; ++k)
            if (rng() % 2) {
                part.rows.push_back(all.rows[static_cast<std::size_t>(k)]);
                part.columns.push_back(all.columns[static_cast<std::size_t>(k)]);
            }
        check_tearing(part, in, tear(part, in));
    }
    MESSAGE("random blocks of 2..9 equations: " << heuristic << " tearing variables, optimum "
            << optimum << " (" << blocks << " blocks)");
    // Measured 544 against 530: a guard against the heuristic getting worse, not a proof.
    CHECK(heuristic * 100 <= optimum * 105);
}

TEST_CASE("scale: blocks of 2000 equations") {
    const std::int32_t n = 2000;
    std::mt19937 rng(41);
    Rows random = test::random_rows(rng, n, n, 2);
    for (std::int32_t r = 0; r < n; ++r) {
        random[static_cast<std::size_t>(r)].push_back(r);
        random[static_cast<std::size_t>(r)].push_back((r + 1) % n);  // one loop through all
    }
    for (const auto& [name, rows] : {std::pair<std::string, Rows>{"ring", ring_rows(n)},
                                     std::pair<std::string, Rows>{"random", random}}) {
        const Bipartite g = Bipartite::from_rows(n, rows);
        TearingInput in;
        in.incidence = &g;
        const auto t0 = std::chrono::steady_clock::now();
        const Tearing t = tear(whole(n), in);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        check_tearing(whole(n), in, t);
        if (name == "ring") CHECK(t.tearing_columns.size() == 1);
        MESSAGE(name << " block of " << n << " equations (" << g.edges() << " incidences): "
                << t.tearing_columns.size() << " tearing variables in " << seconds << " s");
    }
}
