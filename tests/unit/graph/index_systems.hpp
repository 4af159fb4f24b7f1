// IndexSystem fixtures for the Pantelides and dummy-derivative tests.
//
// PolynomialSystem: every equation is a polynomial in the columns, differentiated in time by the
// chain rule (d/dt of c^e is e c^(e-1) der(c)), so the incidence of a derivative row is what a
// symbolic differentiation gives (der(x) - vx differentiated has no x), and its Jacobian can be
// evaluated at a point: an independent, explicit model of what dae/ does symbolically.
//
// StructuralSystem: rows are column lists; a derivative row lists the row's columns and their
// derivative columns. Cheap, for the scale tests.
#pragma once

#include "lang/graph/pantelides.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lbrm::graph::test {

/// prefix + number, built by appending: g++ 12 at -O2 warns falsely (-Wrestrict, GCC bug 105329)
/// on `"literal" + std::string`.
inline std::string indexed(const char* prefix, std::int32_t i) {
    std::string s(prefix);
    s += std::to_string(i);
    return s;
}

/// coef * prod column^exponent; powers sorted by column.
struct Monomial {
    double coef = 0;
    std::vector<std::pair<std::int32_t, std::int32_t>> powers;
};
using Polynomial = std::vector<Monomial>;

class PolynomialSystem : public IndexSystem {
public:
    std::int32_t add_column(const std::string& name) {
        names_.push_back(name);
        derivative_.push_back(-1);
        values_.push_back(0.0);
        return static_cast<std::int32_t>(names_.size()) - 1;
    }
    /// der(c) as a model variable (the model writes der(x) itself).
    std::int32_t der(std::int32_t c) {
        return derivative_[at(c)] >= 0 ? derivative_[at(c)] : add_derivative_column(c);
    }
    std::int32_t add_row(const std::string& name, Polynomial p) {
        row_names_.push_back(name);
        polys_.push_back(normalized(std::move(p)));
        incidence_.push_back(columns_of(polys_.back()));
        return static_cast<std::int32_t>(polys_.size()) - 1;
    }
    void refuse_differentiation(std::int32_t r) { refused_.insert(r); }
    void set_value(std::int32_t c, double v) { values_[at(c)] = v; }

    std::int32_t rows() const override { return static_cast<std::int32_t>(polys_.size()); }
    std::int32_t columns() const override { return static_cast<std::int32_t>(names_.size()); }
    std::span<const std::int32_t> row(std::int32_t r) const override { return incidence_[at(r)]; }
    std::int32_t derivative_column(std::int32_t c) const override { return derivative_[at(c)]; }
    std::int32_t add_derivative_column(std::int32_t c) override {
        if (derivative_[at(c)] >= 0) throw std::logic_error("derivative exists: " + names_[at(c)]);
        std::string name("der(");
        name += names_[at(c)];
        name += ')';
        const std::int32_t d = add_column(name);
        derivative_[at(c)] = d;
        return d;
    }
    std::int32_t differentiate_row(std::int32_t r) override {
        if (refused_.count(r)) return -1;
        Polynomial out;
        // copy: der() may add columns, and polys_ grows below
        const Polynomial p = polys_[at(r)];
        for (const Monomial& m : p)
            for (std::size_t k = 0; k < m.powers.size(); ++k) {
                const auto [c, e] = m.powers[k];
                Monomial t{m.coef * e, m.powers};
                if (e == 1)
                    t.powers.erase(t.powers.begin() + static_cast<std::ptrdiff_t>(k));
                else
                    t.powers[k].second = e - 1;
                t.powers.push_back({der(c), 1});
                out.push_back(std::move(t));
            }
        std::string name = row_names_[at(r)];
        name += '\'';
        return add_row(name, std::move(out));
    }

    /// d row / d column at the values set (unset columns are 0).
    double partial(std::int32_t r, std::int32_t c) const {
        double s = 0;
        for (const Monomial& m : polys_[at(r)]) {
            double t = m.coef;
            bool has = false;
            for (const auto& [v, e] : m.powers)
                if (v == c) {
                    has = true;
                    t *= e * std::pow(values_[at(v)], e - 1);
                } else {
                    t *= std::pow(values_[at(v)], e);
                }
            if (has) s += t;
        }
        return s;
    }
    /// Whether d row / d column is a constant: each monomial with the column has it linearly
    /// and nothing else.
    bool partial_constant(std::int32_t r, std::int32_t c) const {
        for (const Monomial& m : polys_[at(r)])
            for (const auto& [v, e] : m.powers)
                if (v == c && (e != 1 || m.powers.size() != 1)) return false;
        return true;
    }

    const std::string& name(std::int32_t c) const { return names_[at(c)]; }
    const std::string& row_name(std::int32_t r) const { return row_names_[at(r)]; }
    std::int32_t column(const std::string& name) const {
        const auto it = std::find(names_.begin(), names_.end(), name);
        if (it == names_.end()) throw std::out_of_range(name);
        return static_cast<std::int32_t>(it - names_.begin());
    }
    std::int32_t row_named(const std::string& name) const {
        const auto it = std::find(row_names_.begin(), row_names_.end(), name);
        if (it == row_names_.end()) throw std::out_of_range(name);
        return static_cast<std::int32_t>(it - row_names_.begin());
    }

private:
    static std::size_t at(std::int32_t i) { return static_cast<std::size_t>(i); }
    static Polynomial normalized(Polynomial p) {
        std::map<std::vector<std::pair<std::int32_t, std::int32_t>>, double> terms;
        for (Monomial& m : p) {
            std::sort(m.powers.begin(), m.powers.end());
            // merge repeated columns (x * x) into one power
            std::vector<std::pair<std::int32_t, std::int32_t>> merged;
            for (const auto& pw : m.powers)
                if (!merged.empty() && merged.back().first == pw.first)
                    merged.back().second += pw.second;
                else
                    merged.push_back(pw);
            terms[merged] += m.coef;
        }
        Polynomial out;
        for (auto& [powers, coef] : terms)
            if (coef != 0) out.push_back({coef, powers});
        return out;
    }
    static std::vector<std::int32_t> columns_of(const Polynomial& p) {
        std::set<std::int32_t> s;
        for (const Monomial& m : p)
            for (const auto& pw : m.powers) s.insert(pw.first);
        return {s.begin(), s.end()};
    }

    std::vector<std::string> names_, row_names_;
    std::vector<std::int32_t> derivative_;
    std::vector<double> values_;
    std::vector<Polynomial> polys_;
    std::vector<std::vector<std::int32_t>> incidence_;
    std::set<std::int32_t> refused_;
};

/// Shorthands for writing polynomials: term(2.0, {{x, 2}}) is 2 x^2.
inline Monomial term(double coef, std::vector<std::pair<std::int32_t, std::int32_t>> powers = {}) {
    return {coef, std::move(powers)};
}
inline Monomial lin(double coef, std::int32_t c) { return {coef, {{c, 1}}}; }

class StructuralSystem : public IndexSystem {
public:
    std::int32_t add_column() {
        derivative_.push_back(-1);
        return static_cast<std::int32_t>(derivative_.size()) - 1;
    }
    std::int32_t add_row(std::vector<std::int32_t> cols) {
        rows_.push_back(std::move(cols));
        return static_cast<std::int32_t>(rows_.size()) - 1;
    }
    std::int32_t der(std::int32_t c) {
        return derivative_[at(c)] >= 0 ? derivative_[at(c)] : add_derivative_column(c);
    }
    std::int32_t rows() const override { return static_cast<std::int32_t>(rows_.size()); }
    std::int32_t columns() const override { return static_cast<std::int32_t>(derivative_.size()); }
    std::span<const std::int32_t> row(std::int32_t r) const override { return rows_[at(r)]; }
    std::int32_t derivative_column(std::int32_t c) const override { return derivative_[at(c)]; }
    std::int32_t add_derivative_column(std::int32_t c) override {
        if (derivative_[at(c)] >= 0) throw std::logic_error("derivative exists");
        const std::int32_t d = add_column();
        derivative_[at(c)] = d;
        return d;
    }
    std::int32_t differentiate_row(std::int32_t r) override {
        std::vector<std::int32_t> cols = rows_[at(r)];
        for (std::int32_t c : rows_[at(r)]) {
            const std::int32_t d = der(c);
            // as the derivative of y = floor(c) has no der(c)
            if (std::find(drop.begin(), drop.end(), std::pair{r, c}) == drop.end())
                cols.push_back(d);
        }
        return add_row(std::move(cols));
    }

    /// (row, column): the derivative of the row does not depend on der(column).
    std::vector<std::pair<std::int32_t, std::int32_t>> drop;

private:
    static std::size_t at(std::int32_t i) { return static_cast<std::size_t>(i); }
    std::vector<std::vector<std::int32_t>> rows_;
    std::vector<std::int32_t> derivative_;
};

/// A DAE as its signature matrix: sigma[i][j] is the highest derivative order of variable j in
/// equation i, or -1 where it does not occur.
using Signature = std::vector<std::vector<std::int32_t>>;

/// n x n, about half the entries absent, orders 0..2.
inline Signature random_signature(std::mt19937& rng, std::int32_t n) {
    Signature sigma(static_cast<std::size_t>(n),
                    std::vector<std::int32_t>(static_cast<std::size_t>(n), -1));
    std::uniform_int_distribution<std::int32_t> entry(-3, 2);
    for (auto& row : sigma)
        for (auto& e : row) e = std::max(-1, entry(rng));
    return sigma;
}

/// Variable j gets columns for orders 0..max_i sigma_ij; equation i lists the highest one of
/// each variable it has.
inline void build_from_signature(const Signature& sigma, StructuralSystem& s) {
    const std::size_t n = sigma.size();
    std::vector<std::vector<std::int32_t>> column(n);  // variable j, order k
    for (std::size_t j = 0; j < n; ++j) {
        std::int32_t top = 0;
        for (std::size_t i = 0; i < n; ++i) top = std::max(top, sigma[i][j]);
        column[j].push_back(s.add_column());
        for (std::int32_t k = 1; k <= top; ++k) column[j].push_back(s.der(column[j].back()));
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::int32_t> row;
        for (std::size_t j = 0; j < n; ++j)
            if (sigma[i][j] >= 0) row.push_back(column[j][static_cast<std::size_t>(sigma[i][j])]);
        s.add_row(row);
    }
}

}  // namespace lbrm::graph::test
