#include "lang/graph/pantelides.hpp"

#include "index_systems.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <set>

using namespace lbrm::graph;
using namespace lbrm::graph::test;

namespace {

std::size_t at(std::int32_t i) { return static_cast<std::size_t>(i); }

// The invariants of a successful run, checked from the system itself: the chains are
// consistent, and every row without derivative is matched to a distinct highest column it
// contains (so the highest derivatives are determined: the index-reduced system is square).
void check_result(const IndexSystem& s, const PantelidesResult& p) {
    REQUIRE(p.ok);
    REQUIRE(p.row_derivative.size() == at(s.rows()));
    REQUIRE(p.row_origin.size() == at(s.rows()));
    REQUIRE(p.matching.var_of.size() == at(s.rows()));
    std::int32_t made = 0, highest_rows = 0;
    std::set<std::int32_t> used;
    for (std::int32_t r = 0; r < s.rows(); ++r) {
        if (p.row_origin[at(r)] >= 0) {
            ++made;
            CHECK(p.row_derivative[at(p.row_origin[at(r)])] == r);
        }
        const std::int32_t c = p.matching.var_of[at(r)];
        if (p.row_derivative[at(r)] >= 0) {
            CHECK(c == -1);
            continue;
        }
        ++highest_rows;
        REQUIRE(c >= 0);
        CHECK(s.derivative_column(c) == -1);
        const auto cs = s.row(r);
        CHECK(std::find(cs.begin(), cs.end(), c) != cs.end());
        CHECK(used.insert(c).second);
        CHECK(p.matching.eq_of[at(c)] == r);
    }
    CHECK(made == p.differentiations);
    CHECK(p.matching.size == highest_rows);
}

// How often row r (an original row) was differentiated.
std::int32_t times(const PantelidesResult& p, std::int32_t r) {
    std::int32_t n = 0;
    for (; p.row_derivative[at(r)] >= 0; r = p.row_derivative[at(r)]) ++n;
    return n;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("pantelides: Cartesian pendulum is index 3 (constraint twice, velocities once)") {
    PolynomialSystem s;
    const auto x = s.add_column("x"), y = s.add_column("y"), vx = s.add_column("vx"),
               vy = s.add_column("vy"), lambda = s.add_column("lambda");
    const double L = 1, m = 1, g = 9.81;
    const auto c = s.add_row("c", {term(1, {{x, 2}}), term(1, {{y, 2}}), term(-L * L)});
    const auto k1 = s.add_row("k1", {lin(1, s.der(x)), lin(-1, vx)});
    const auto k2 = s.add_row("k2", {lin(1, s.der(y)), lin(-1, vy)});
    const auto d1 = s.add_row("d1", {lin(m, s.der(vx)), term(1, {{lambda, 1}, {x, 1}})});
    const auto d2 =
        s.add_row("d2", {lin(m, s.der(vy)), term(1, {{lambda, 1}, {y, 1}}), term(m * g)});
    const auto p = pantelides(s);
    check_result(s, p);
    CHECK(times(p, c) == 2);
    CHECK(times(p, k1) == 1);
    CHECK(times(p, k2) == 1);
    CHECK(times(p, d1) == 0);
    CHECK(times(p, d2) == 0);
    CHECK(p.differentiations == 4);
    // der(der(x)) and der(der(y)) were introduced; the highest derivatives are matched.
    CHECK(s.derivative_column(s.der(x)) >= 0);
    CHECK(s.derivative_column(s.der(y)) >= 0);
    CHECK(s.row_name(p.row_derivative[at(p.row_derivative[at(c)])]) == "c''");
    CHECK(p.matching.var_of[at(d1)] != -1);
    CHECK(p.matching.eq_of[at(lambda)] != -1);
}

TEST_CASE("pantelides: two rigidly coupled inertias are index 3 in angles, 2 in speeds") {
    PolynomialSystem s;
    const auto phi1 = s.add_column("phi1"), w1 = s.add_column("w1"), phi2 = s.add_column("phi2"),
               w2 = s.add_column("w2"), tau = s.add_column("tau");
    s.add_row("k1", {lin(1, s.der(phi1)), lin(-1, w1)});
    s.add_row("k2", {lin(1, s.der(phi2)), lin(-1, w2)});
    s.add_row("d1", {lin(2, s.der(w1)), lin(1, tau), term(-1)});
    s.add_row("d2", {lin(3, s.der(w2)), lin(-1, tau)});
    const auto cpl = s.add_row("coupling", {lin(1, phi1), lin(-1, phi2)});
    const auto p = pantelides(s);
    check_result(s, p);
    CHECK(times(p, cpl) == 2);
    CHECK(p.differentiations == 4);

    // Coupled in speed only: index 2, the coupling is differentiated once, nothing else.
    PolynomialSystem v;
    const auto u1 = v.add_column("w1"), u2 = v.add_column("w2"), t = v.add_column("tau");
    v.add_row("d1", {lin(2, v.der(u1)), lin(1, t), term(-1)});
    v.add_row("d2", {lin(3, v.der(u2)), lin(-1, t)});
    const auto vc = v.add_row("coupling", {lin(1, u1), lin(-1, u2)});
    const auto q = pantelides(v);
    check_result(v, q);
    CHECK(times(q, vc) == 1);
    CHECK(q.differentiations == 1);
}

TEST_CASE("pantelides: an index-1 model is left alone") {
    PolynomialSystem s;
    const auto x = s.add_column("x"), y = s.add_column("y"), z = s.add_column("z");
    s.add_row("ode", {lin(1, s.der(x)), lin(1, x), lin(-1, y)});
    s.add_row("alg1", {lin(1, y), term(-1, {{x, 2}}), lin(1, z)});
    s.add_row("alg2", {lin(1, z), term(-2, {{x, 1}, {y, 1}})});
    const auto rows = s.rows(), columns = s.columns();
    const auto p = pantelides(s);
    check_result(s, p);
    CHECK(p.differentiations == 0);
    CHECK(s.rows() == rows);
    CHECK(s.columns() == columns);
    CHECK(p.matching.size == rows);  // every row, over the highest columns (x is a state)
}

TEST_CASE("pantelides: structurally singular models fail with the over-determined rows") {
    SUBCASE("algebraic: three equations in two unknowns") {
        PolynomialSystem s;
        const auto x = s.add_column("x"), y = s.add_column("y");
        s.add_row("a", {lin(1, x), lin(1, y), term(-1)});
        s.add_row("b", {lin(1, x), lin(-1, y), term(-2)});
        s.add_row("c", {lin(1, x), term(-3)});
        const auto p = pantelides(s);
        CHECK_FALSE(p.ok);
        CHECK(p.failed_rows == std::vector<std::int32_t>{0, 1, 2});
        CHECK(p.differentiations == 0);
        CHECK(p.failure.find("structurally singular") != std::string::npos);
    }
    SUBCASE("with a state: x = 1 and x = 2 would be differentiated forever") {
        PolynomialSystem s;
        const auto x = s.add_column("x"), y = s.add_column("y");
        s.add_row("ode", {lin(1, s.der(x)), lin(-1, y)});
        s.add_row("one", {lin(1, x), term(-1)});
        s.add_row("two", {lin(1, x), term(-2)});
        const auto rows = s.rows();
        const auto p = pantelides(s);
        CHECK_FALSE(p.ok);
        CHECK(p.failed_rows == std::vector<std::int32_t>{1, 2});
        CHECK(p.differentiations == 0);
        CHECK(s.rows() == rows);  // nothing was differentiated
    }
    SUBCASE("an equation without unknowns") {
        StructuralSystem s;
        const auto x = s.add_column();
        s.add_row({s.der(x)});
        s.add_row({});
        const auto p = pantelides(s);
        CHECK_FALSE(p.ok);
        CHECK(p.failed_rows == std::vector<std::int32_t>{1});
    }
}

TEST_CASE("pantelides: a row that cannot be differentiated stops it with the singular set") {
    PolynomialSystem s;
    const auto x = s.add_column("x"), y = s.add_column("y"), lambda = s.add_column("lambda");
    s.add_row("d1", {lin(1, s.der(s.der(x))), term(1, {{lambda, 1}, {x, 1}})});
    s.add_row("d2", {lin(1, s.der(s.der(y))), term(1, {{lambda, 1}, {y, 1}}), term(1)});
    const auto c = s.add_row("c", {term(1, {{x, 2}}), term(1, {{y, 2}}), term(-1)});
    s.refuse_differentiation(c);
    const auto p = pantelides(s);
    CHECK_FALSE(p.ok);
    CHECK(p.failed_rows == std::vector<std::int32_t>{c});
    CHECK(p.failure.find("cannot be differentiated") != std::string::npos);
}

TEST_CASE("pantelides: a derivative row that drops the derivative of its column") {
    // x = 0, der(x) = v, der(v) = -u: the constraint is differentiated twice and der(x) = v
    // once; here the derivative of der(x) = v lacks der(der(x)) (as if it were
    // v = floor(der(x))), so it takes der(v) and der(v) = -u takes u.
    StructuralSystem s;
    const auto x = s.add_column(), v = s.add_column(), u = s.add_column();
    const auto k = s.add_row({s.der(x), v});
    const auto c = s.add_row({x});
    s.add_row({s.der(v), u});
    s.drop.push_back({k, s.der(x)});
    const auto p = pantelides(s);
    check_result(s, p);
    CHECK(times(p, c) == 2);
    CHECK(times(p, k) == 1);
    const auto kd = p.row_derivative[at(k)];
    CHECK(p.matching.var_of[at(kd)] == s.derivative_column(v));
    CHECK(p.matching.eq_of[at(u)] != -1);
}

TEST_CASE("pantelides: an index above the limit is refused, not looped on") {
    // der(x1) = x2, ..., der(x{n-1}) = xn, x1 = 0: the constraint is differentiated n - 1 times.
    const auto chain = [](PolynomialSystem& s, std::int32_t n) {
        std::vector<std::int32_t> x;
        for (std::int32_t i = 0; i < n; ++i) x.push_back(s.add_column(indexed("x", i)));
        for (std::int32_t i = 0; i + 1 < n; ++i)
            s.add_row(indexed("k", i),
                      {lin(1, s.der(x[at(i)])), lin(-1, x[at(i + 1)])});
        return s.add_row("c", {lin(1, x[0])});
    };
    {
        PolynomialSystem s;
        const auto c = chain(s, 6);
        const auto p = pantelides(s);
        check_result(s, p);
        CHECK(times(p, c) == 5);
        CHECK(p.differentiations == 5 + 4 + 3 + 2 + 1);
    }
    {
        PolynomialSystem s;
        const auto c = chain(s, 6);
        PantelidesLimits limits;
        limits.max_differentiations_per_row = 4;
        const auto p = pantelides(s, limits);
        CHECK_FALSE(p.ok);
        CHECK(p.failure.find("more than 4 differentiations") != std::string::npos);
        CHECK(std::find(p.failed_rows.begin(), p.failed_rows.end(),
                        p.row_derivative[at(p.row_derivative[at(p.row_derivative[at(
                            p.row_derivative[at(c)])])])]) != p.failed_rows.end());
    }
    {
        PolynomialSystem s;
        chain(s, 13);  // index 13: 12 differentiations of the constraint, over the default 10
        const auto p = pantelides(s);
        CHECK_FALSE(p.ok);
        CHECK(p.failure.find("more than 10 differentiations") != std::string::npos);
        CHECK(p.differentiations < 100);
    }
    {
        PolynomialSystem s;
        chain(s, 6);
        PantelidesLimits limits;
        limits.max_total_differentiations = 7;
        const auto p = pantelides(s, limits);
        CHECK_FALSE(p.ok);
        CHECK(p.failure.find("in total") != std::string::npos);
        CHECK(p.differentiations <= 7);
    }
}

TEST_CASE("pantelides: differentiation counts are the same for every row order") {
    // The pendulum's equations in reversed order give the same differentiations.
    PolynomialSystem s;
    const auto x = s.add_column("x"), y = s.add_column("y"), vx = s.add_column("vx"),
               vy = s.add_column("vy"), lambda = s.add_column("lambda");
    s.add_row("d2", {lin(1, s.der(vy)), term(1, {{lambda, 1}, {y, 1}}), term(9.81)});
    s.add_row("d1", {lin(1, s.der(vx)), term(1, {{lambda, 1}, {x, 1}})});
    const auto k2 = s.add_row("k2", {lin(1, s.der(y)), lin(-1, vy)});
    const auto k1 = s.add_row("k1", {lin(1, s.der(x)), lin(-1, vx)});
    const auto c = s.add_row("c", {term(1, {{x, 2}}), term(1, {{y, 2}}), term(-1)});
    const auto p = pantelides(s);
    check_result(s, p);
    CHECK(times(p, c) == 2);
    CHECK(times(p, k1) == 1);
    CHECK(times(p, k2) == 1);
    CHECK(p.differentiations == 4);
}

TEST_CASE("pantelides: scale (timings printed)") {
    using clock = std::chrono::steady_clock;
    SUBCASE("100,000 equations of index 1") {
        // der(x_i) = -x_i + y_i, y_i = x_i * x_{i+1}: 50,000 states, nothing to differentiate.
        StructuralSystem s;
        const std::int32_t n = 50'000;
        std::vector<std::int32_t> x(at(n)), y(at(n));
        for (std::int32_t i = 0; i < n; ++i) x[at(i)] = s.add_column();
        for (std::int32_t i = 0; i < n; ++i) y[at(i)] = s.add_column();
        for (std::int32_t i = 0; i < n; ++i) s.add_row({s.der(x[at(i)]), x[at(i)], y[at(i)]});
        for (std::int32_t i = 0; i < n; ++i)
            s.add_row({y[at(i)], x[at(i)], x[at((i + 1) % n)]});
        const auto t0 = clock::now();
        const auto p = pantelides(s);
        const double sec = seconds_since(t0);
        check_result(s, p);
        CHECK(p.differentiations == 0);
        std::printf("pantelides: 100000 equations of index 1 in %.1f ms\n", 1e3 * sec);
    }
    SUBCASE("chains of speed-coupled inertias (index 2)") {
        // J_i der(w_i) = t_{i-1} - t_i, w_i = w_{i+1}: every coupling differentiated once.
        double per_coupling[2] = {0, 0};
        const std::int32_t sizes[2] = {20'000, 200'000};
        for (int k = 0; k < 2; ++k) {
            const std::int32_t n = sizes[k];
            StructuralSystem s;
            std::vector<std::int32_t> w(at(n)), t(at(n - 1));
            for (auto& c : w) c = s.add_column();
            for (auto& c : t) c = s.add_column();
            for (std::int32_t i = 0; i < n; ++i) {
                std::vector<std::int32_t> row{s.der(w[at(i)])};
                if (i > 0) row.push_back(t[at(i - 1)]);
                if (i + 1 < n) row.push_back(t[at(i)]);
                s.add_row(row);
            }
            for (std::int32_t i = 0; i + 1 < n; ++i) s.add_row({w[at(i)], w[at(i + 1)]});
            const auto t0 = clock::now();
            const auto p = pantelides(s);
            const double sec = seconds_since(t0);
            check_result(s, p);
            CHECK(p.differentiations == n - 1);
            per_coupling[k] = sec / (n - 1);
            std::printf("pantelides: %d index-2 couplings in %.1f ms\n", n - 1, 1e3 * sec);
        }
        std::printf("pantelides: time per coupling, 10x larger chain: x%.2f\n",
                    per_coupling[1] / per_coupling[0]);
    }
    SUBCASE("rigidly coupled inertias in shuffled order (index 3)") {
        // Row by row, AUGMENTPATH walked far along such a chain for every coupling; the rounds
        // must stay near-linear in any equation order.
        double per_inertia[2] = {0, 0};
        const std::int32_t sizes[2] = {10'000, 80'000};
        for (int k = 0; k < 2; ++k) {
            const std::int32_t n = sizes[k];
            StructuralSystem s;
            std::vector<std::int32_t> phi, w, t;
            for (std::int32_t i = 0; i < n; ++i) {
                phi.push_back(s.add_column());
                w.push_back(s.add_column());
            }
            for (std::int32_t i = 0; i + 1 < n; ++i) t.push_back(s.add_column());
            std::vector<std::vector<std::int32_t>> rows;
            for (std::int32_t i = 0; i < n; ++i) {
                rows.push_back({s.der(phi[at(i)]), w[at(i)]});
                std::vector<std::int32_t> d{s.der(w[at(i)])};
                if (i > 0) d.push_back(t[at(i - 1)]);
                if (i + 1 < n) d.push_back(t[at(i)]);
                rows.push_back(d);
            }
            for (std::int32_t i = 0; i + 1 < n; ++i) rows.push_back({phi[at(i)], phi[at(i + 1)]});
            std::mt19937 rng(3);
            std::shuffle(rows.begin(), rows.end(), rng);
            for (auto& r : rows) std::shuffle(r.begin(), r.end(), rng);
            for (auto& r : rows) s.add_row(r);
            const auto t0 = clock::now();
            const auto p = pantelides(s);
            const double sec = seconds_since(t0);
            check_result(s, p);
            CHECK(p.differentiations == 3 * n - 2);
            per_inertia[k] = sec / n;
            std::printf("pantelides: %d shuffled coupled inertias in %.1f ms\n", n, 1e3 * sec);
        }
        std::printf("pantelides: time per inertia, 8x larger shuffled chain: x%.2f\n",
                    per_inertia[1] / per_inertia[0]);
    }
}

namespace {

// Pryce's structural analysis (J. D. Pryce 2001, "A simple structural analysis method for
// DAEs", BIT 41): from a highest-value transversal, the fixed-point iteration
// d_j = max_i sigma_ij + c_i, c_i = d_T(i) - sigma_iT(i) from c = 0 gives the smallest offsets
// c, which are how often each equation must be differentiated; Pantelides must find the same.
// Empty when no transversal exists (structurally singular). Brute force over permutations.
std::vector<std::int32_t> pryce_offsets(const Signature& sigma) {
    const std::size_t n = sigma.size();
    std::vector<std::size_t> perm(n), best;
    for (std::size_t i = 0; i < n; ++i) perm[i] = i;
    std::int64_t best_value = -1;
    do {
        std::int64_t v = 0;
        bool ok = true;
        for (std::size_t i = 0; i < n && ok; ++i) {
            ok = sigma[i][perm[i]] >= 0;
            v += sigma[i][perm[i]];
        }
        if (ok && v > best_value) {
            best_value = v;
            best = perm;
        }
    } while (std::next_permutation(perm.begin(), perm.end()));
    if (best_value < 0) return {};
    std::vector<std::int32_t> c(n, 0), d(n, 0);
    for (bool changed = true; changed;) {
        changed = false;
        for (std::size_t j = 0; j < n; ++j) {
            d[j] = -1;
            for (std::size_t i = 0; i < n; ++i)
                if (sigma[i][j] >= 0) d[j] = std::max(d[j], sigma[i][j] + c[i]);
        }
        for (std::size_t i = 0; i < n; ++i) {
            const std::int32_t ci = d[best[i]] - sigma[i][best[i]];
            if (ci != c[i]) changed = true;
            c[i] = ci;
        }
    }
    return c;
}

}  // namespace

TEST_CASE("pantelides: differentiation counts equal Pryce's offsets on random DAEs") {
    std::mt19937 rng(7);
    std::int32_t singular = 0, reduced = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const std::int32_t n = std::uniform_int_distribution<std::int32_t>(1, 6)(rng);
        StructuralSystem s;
        const Signature sigma = random_signature(rng, n);
        build_from_signature(sigma, s);
        const auto expected = pryce_offsets(sigma);
        const auto p = pantelides(s);
        INFO("trial " << trial);
        if (expected.empty()) {
            CHECK_FALSE(p.ok);
            CHECK_FALSE(p.failed_rows.empty());
            ++singular;
            continue;
        }
        check_result(s, p);
        bool any = false;
        for (std::int32_t i = 0; i < n; ++i) {
            CHECK(times(p, i) == expected[at(i)]);
            any = any || expected[at(i)] > 0;
        }
        reduced += any ? 1 : 0;
    }
    MESSAGE("random DAEs: " << singular << " singular, " << reduced << " needing differentiation");
    CHECK(singular > 100);
    CHECK(reduced > 100);
}
