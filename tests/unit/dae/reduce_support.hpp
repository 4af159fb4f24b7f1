// Helpers of the reduction tests: flatten .lbr text, reduce it, look up symbols by name, and
// evaluate the blocks at a point (Newton on Residual blocks, a dense solve for Linear blocks) so
// that a test can check that every equation of the DAE holds there.
#pragma once

#include "lang/dae/reduce.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/symbolic/evaluate.hpp"
#include "lang/symbolic/print.hpp"

#include <Eigen/Dense>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace reduce_test {

using namespace lbrm;

struct Reduced {
    std::unique_ptr<syntax::SourceManager> sources = std::make_unique<syntax::SourceManager>();
    std::unique_ptr<syntax::Diagnostics> diags;
    std::optional<dae::Dae> dae;
    std::string messages;  ///< rendered diagnostics
    bool flattened = false;

    const std::vector<syntax::Diagnostic>& all() const { return diags->all(); }
    bool has_code(const std::string& code) const {
        for (const auto& d : diags->all())
            if (d.code == code) return true;
        return false;
    }
    /// The message and notes of the first diagnostic with `code` ("" if none).
    std::string text_of(const std::string& code) const {
        for (const auto& d : diags->all())
            if (d.code == code) {
                std::string s = d.message;
                for (const auto& n : d.notes) s += "\n  note: " + n.message;
                return s;
            }
        return {};
    }
    std::int32_t symbol(const std::string& name) const {
        const auto& syms = dae->system.symbols;
        for (std::size_t i = 0; i < syms.size(); ++i)
            if (syms[i].name == name) return static_cast<std::int32_t>(i);
        return -1;
    }
    dae::Role role(const std::string& name) const {
        std::int32_t s = symbol(name);
        REQUIRE_MESSAGE(s >= 0, "no symbol " << name);
        return dae->roles[static_cast<std::size_t>(s)];
    }
    std::vector<std::string> names(const std::vector<std::int32_t>& symbols) const {
        std::vector<std::string> out;
        for (std::int32_t s : symbols) out.push_back(dae->system.symbols[static_cast<std::size_t>(s)].name);
        return out;
    }
    std::string printed() const {
        std::ostringstream out;
        dae::print_reduced(*dae, out);
        return out.str();
    }
};

inline Reduced reduce_source(const std::string& text, const std::string& cls,
                             const dae::ReduceOptions& options = {}) {
    Reduced r;
    r.diags = std::make_unique<syntax::Diagnostics>(*r.sources, 200);
    library::Library lib(*r.sources, *r.diags);
    lib.add_embedded("test.lbr", text);
    auto flat = flatten::flatten_class(lib, cls, *r.diags);
    if (flat) {
        r.flattened = true;
        r.dae = dae::reduce(std::move(*flat), *r.diags, options);
    }
    std::ostringstream d;
    r.diags->render(d);
    r.messages = d.str();
    return r;
}

inline bool contains(const std::string& hay, const std::string& needle) {
    return hay.find(needle) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// Evaluating blocks.

struct Evaluator {
    const dae::Dae& dae;
    std::vector<double> values;
    double time = 0;

    explicit Evaluator(const dae::Dae& d) : dae(d), values(d.system.symbols.size(), 0.0) {
        for (std::size_t s = 0; s < values.size(); ++s)
            if (d.system.symbols[s].start) values[s] = *d.system.symbols[s].start;
    }
    double eval(symbolic::NodeId n) const {
        symbolic::EvalPoint at;
        at.symbols = values;
        at.time = time;
        return symbolic::evaluate(dae.system.dag, n, at);
    }
    void set(std::int32_t s, double v) { values[static_cast<std::size_t>(s)] = v; }
    double get(std::int32_t s) const { return values[static_cast<std::size_t>(s)]; }

    void run_inner(const dae::Block& b) {
        for (const auto& a : b.inner) set(a.symbol, eval(a.value));
    }
    Eigen::VectorXd residuals(const dae::Block& b) {
        run_inner(b);
        Eigen::VectorXd r(static_cast<Eigen::Index>(b.residuals.size()));
        for (std::size_t i = 0; i < b.residuals.size(); ++i)
            r(static_cast<Eigen::Index>(i)) = eval(b.residuals[i]);
        return r;
    }
    /// Runs the blocks; Residual blocks are solved by Newton on their tearing variables (what
    /// the integrator does for y' and algebraic components). False if Newton did not converge.
    bool run(const std::vector<dae::Block>& blocks) {
        for (const dae::Block& b : blocks) {
            switch (b.kind) {
            case dae::BlockKind::Explicit: run_inner(b); break;
            case dae::BlockKind::Linear: {
                const auto n = static_cast<Eigen::Index>(b.tearing.size());
                for (std::int32_t z : b.tearing) set(z, 0.0);
                Eigen::VectorXd rhs = -residuals(b);
                Eigen::MatrixXd a(n, n);
                for (Eigen::Index i = 0; i < n; ++i)
                    for (Eigen::Index j = 0; j < n; ++j)
                        a(i, j) = eval(b.matrix[static_cast<std::size_t>(i * n + j)]);
                Eigen::VectorXd z = a.fullPivLu().solve(rhs);
                for (Eigen::Index j = 0; j < n; ++j) set(b.tearing[static_cast<std::size_t>(j)], z(j));
                run_inner(b);
                break;
            }
            case dae::BlockKind::Residual:
                if (!newton(b)) return false;
                break;
            }
        }
        return true;
    }
    bool newton(const dae::Block& b) {
        const auto n = static_cast<Eigen::Index>(b.tearing.size());
        for (int it = 0; it < 100; ++it) {
            Eigen::VectorXd r = residuals(b);
            if (r.lpNorm<Eigen::Infinity>() < 1e-12) return true;
            Eigen::MatrixXd j(n, n);
            for (Eigen::Index k = 0; k < n; ++k) {
                std::int32_t z = b.tearing[static_cast<std::size_t>(k)];
                double z0 = get(z), h = 1e-7 * std::max(1.0, std::abs(z0));
                set(z, z0 + h);
                j.col(k) = (residuals(b) - r) / h;
                set(z, z0);
            }
            Eigen::VectorXd dz = j.fullPivLu().solve(-r);
            for (Eigen::Index k = 0; k < n; ++k) {
                std::int32_t z = b.tearing[static_cast<std::size_t>(k)];
                set(z, get(z) + dz(k));
            }
        }
        return residuals(b).lpNorm<Eigen::Infinity>() < 1e-9;
    }
    /// The largest |residual| over the equations of the DAE.
    double worst_residual() const {
        double worst = 0;
        for (const auto& eq : dae.equations) worst = std::max(worst, std::abs(eval(eq.residual)));
        return worst;
    }
    /// The value of an eliminated symbol through its alias.
    double alias_value(std::int32_t s) const {
        for (const auto& a : dae.aliases)
            if (a.symbol == s) return a.representative < 0 ? a.value : a.sign * get(a.representative) + a.value;
        return get(s);
    }
};

}  // namespace reduce_test
