#include "runtime/solve/events.hpp"

#include "runtime/solve/diagnose.hpp"
#include "runtime/solve/relation_sense.hpp"

#include "lang/symbolic/evaluate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>

namespace lbrm::solve {

namespace {
constexpr std::size_t kMaxMixedSize = 400;  ///< IDA components up to which mixed systems are solved
constexpr int kMaxNewton = 20;
/// algebraic components up to which each output row solves them (a dense finite-difference
/// Newton: n + 1 residuals an iteration)
constexpr std::size_t kMaxOutputNewton = 64;
constexpr int kMaxRelationRounds = 16;
constexpr std::size_t kMaxCyclingRelations = 8;

/// Dense LU with partial pivoting of the column-major n x n `a`, then the solve of a x = b (b is
/// overwritten). False if singular.
bool lu_solve(std::vector<double>& a, std::vector<std::int32_t>& piv, double* b, std::size_t n) {
    double scale = 0;
    for (double v : a) scale = std::max(scale, std::abs(v));
    const double tiny = static_cast<double>(n) * 1e-15 * scale;
    auto at = [&](std::size_t r, std::size_t c) -> double& { return a[c * n + r]; };
    for (std::size_t k = 0; k < n; ++k) {
        std::size_t p = k;
        for (std::size_t r = k + 1; r < n; ++r)
            if (std::abs(at(r, k)) > std::abs(at(p, k))) p = r;
        if (!(std::abs(at(p, k)) > tiny)) return false;
        piv[k] = static_cast<std::int32_t>(p);
        if (p != k) {
            for (std::size_t c = 0; c < n; ++c) std::swap(at(k, c), at(p, c));
            std::swap(b[k], b[p]);
        }
        for (std::size_t r = k + 1; r < n; ++r) {
            const double l = at(r, k) / at(k, k);
            at(r, k) = l;
            for (std::size_t c = k + 1; c < n; ++c) at(r, c) -= l * at(k, c);
            b[r] -= l * b[k];
        }
    }
    for (std::size_t k = n; k-- > 0;) {
        double v = b[k];
        for (std::size_t c = k + 1; c < n; ++c) v -= at(k, c) * b[c];
        b[k] = v / at(k, k);
    }
    return true;
}
}  // namespace

EventHandler::EventHandler(LoadedModel& m) : m_(m) {
    std::vector<bool> is_discrete(static_cast<std::size_t>(m.layout.symbols), false);
    for (std::size_t s = 0; s < m.dae.roles.size() && s < is_discrete.size(); ++s)
        if (m.dae.roles[s] == dae::Role::Discrete) is_discrete[s] = true;
    std::map<std::int32_t, std::vector<std::size_t>> by_clause;
    for (std::size_t j = 0; j < m.model.when_branches.size(); ++j) {
        const eval::WhenBranchCode& b = m.model.when_branches[j];
        for (std::int32_t s : b.assigned) is_discrete[static_cast<std::size_t>(s)] = true;
        by_clause[b.clause].push_back(j);
    }
    for (auto& [clause, list] : by_clause) {
        std::sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) {
            return m.model.when_branches[a].branch < m.model.when_branches[b].branch;
        });
        clauses_.push_back(list);
    }
    for (std::size_t s = 0; s < is_discrete.size(); ++s)
        if (is_discrete[s]) discrete_.push_back(static_cast<std::int32_t>(s));
    conditions_.assign(m.model.when_branches.size() + 1, 0.0);
    previous_.assign(m.model.when_branches.size() + 1, 0.0);
    residual_.assign(std::max<std::size_t>(m.size(), 1), 0.0);
    relations_before_.assign(static_cast<std::size_t>(m.layout.relations), 0.0);
    g_.assign(static_cast<std::size_t>(std::max(m.layout.relations, 1)), 0.0);
    sense_ = relation_senses(m.dae);
    // the unknowns and rows of the mixed systems: the Residual blocks torn to an algebraic
    // component, with their other tearing variables (state derivatives, in y'); the states and
    // every other y' stay as IDA has them, so the relations see what IDA's zero crossings see
    std::vector<std::int32_t> component_of_derivative(static_cast<std::size_t>(m.layout.symbols), -1);
    for (std::size_t i = 0; i < m.model.yp_symbols.size(); ++i)
        if (m.model.yp_symbols[i] >= 0)
            component_of_derivative[static_cast<std::size_t>(m.model.yp_symbols[i])] = static_cast<std::int32_t>(i);
    bool representable = true;
    std::int32_t row = 0;
    for (const dae::Block& b : m.dae.blocks) {
        bool mixed = false;
        if (b.kind == dae::BlockKind::Residual)
            for (std::int32_t v : b.tearing) {
                const std::int32_t c = m.component_of_symbol[static_cast<std::size_t>(v)];
                if (c >= 0 && m.model.yp_symbols[static_cast<std::size_t>(c)] < 0) mixed = true;
            }
        if (mixed) {
            for (std::size_t k = 0; k < b.tearing.size(); ++k) {
                const auto v = static_cast<std::size_t>(b.tearing[k]);
                const std::int32_t c = m.component_of_symbol[v];
                if (c >= 0 && m.model.yp_symbols[static_cast<std::size_t>(c)] < 0) {
                    unknowns_.push_back({c, false});
                } else if (component_of_derivative[v] >= 0) {
                    unknowns_.push_back({component_of_derivative[v], true});
                } else {
                    representable = false;
                    continue;
                }
                rows_.push_back(row + static_cast<std::int32_t>(k));
            }
        }
        row += dae::block_rows(m.dae, b);
    }
    // a dense finite-difference Newton: meant for the small loops of mixed systems
    has_algebraic_ = representable && !unknowns_.empty() && unknowns_.size() <= kMaxMixedSize;
}

void EventHandler::record_conditions() {
    m_.when_conditions->run(m_.frame.data(), nullptr, nullptr, previous_.data());
}

bool EventHandler::fires_after_initialization() {
    m_.when_conditions->run(m_.frame.data(), nullptr, nullptr, conditions_.data());
    for (std::size_t j = 0; j < m_.model.when_branches.size(); ++j)
        if (conditions_[j] != 0 && previous_[j] == 0) return true;
    return false;
}

bool EventHandler::discrete_changed() const {
    for (std::int32_t s : discrete_) {
        double now = m_.frame[static_cast<std::size_t>(s)];
        double before = m_.frame[static_cast<std::size_t>(m_.layout.pre + s)];
        if (now != before && !(std::isnan(now) && std::isnan(before))) return true;
    }
    return false;
}

void EventHandler::check_terminations(std::size_t branch, EventOutcome& out) {
    const eval::WhenBranchCode& code = m_.model.when_branches[branch];
    const dae::WhenClause& clause = m_.dae.system.whens[static_cast<std::size_t>(code.clause)];
    const dae::WhenClause::Branch& b = clause.branches[static_cast<std::size_t>(code.branch)];
    for (const dae::Termination& term : b.terminations) {
        if (term.condition != symbolic::kNoNode) {
            symbolic::EvalPoint at;
            at.symbols = std::span<const double>(m_.frame.data(), static_cast<std::size_t>(m_.layout.symbols));
            at.pre_symbols = std::span<const double>(m_.frame.data() + m_.layout.pre,
                                                     static_cast<std::size_t>(m_.layout.symbols));
            at.time = m_.frame[static_cast<std::size_t>(m_.layout.time)];
            if (symbolic::evaluate(m_.dae.system.dag, term.condition, at) == 0) continue;
        }
        if (!out.terminated) {
            out.terminated = true;
            out.message = evaluate_text(m_, term.message);
        }
    }
}

bool EventHandler::run_branches(double t, double* y, double* yp, EventOutcome& out,
                                syntax::Diagnostics& diags) {
    // each action writes its reinit values (its program's outputs) into its own part
    auto outputs = [&](std::size_t j) {
        const eval::WhenBranchCode& b = m_.model.when_branches[j];
        return std::max<std::size_t>({b.reinit_states.size(), static_cast<std::size_t>(b.actions.outputs), 1});
    };
    std::size_t assigned = 0, reinits = 0;
    for (std::size_t j : firing_) {
        assigned += m_.model.when_branches[j].assigned.size();
        reinits += outputs(j);
    }
    branch_values_.resize(assigned);
    last_values_.resize(assigned);
    reinit_values_.resize(reinits);
    auto gather = [&](std::vector<double>& into) {
        std::size_t k = 0;
        for (std::size_t j : firing_)
            for (std::int32_t s : m_.model.when_branches[j].assigned) into[k++] = m_.slot(s);
    };
    auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a[k] != b[k] && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
        return true;
    };
    // Modelica solves the equations active at an event instant together: a branch reading a
    // continuous variable computed from a discrete one that a firing branch assigns sees the
    // new value. So the branches run again on the variables recomputed from what they assigned
    // until that settles (a chain of k such dependencies takes k + 1 runs).
    gather(last_values_);
    const std::size_t max_runs = assigned + 2;
    for (std::size_t run = 0;; ++run) {
        std::size_t r = 0;
        for (std::size_t j : firing_) {
            m_.actions[j]->run(m_.frame.data(), nullptr, nullptr, reinit_values_.data() + r);
            r += outputs(j);
        }
        gather(branch_values_);
        if (same(branch_values_, last_values_)) break;
        if (run + 1 == max_runs) {
            std::string names;
            for (std::size_t j : firing_)
                for (std::int32_t s : m_.model.when_branches[j].assigned)
                    names += (names.empty() ? "`" : ", `") + m_.name(s) + "`";
            out.failed = true;
            out.message = fmt::format("event iteration at t = {}: the when-branches firing keep "
                                      "changing what they assign ({}) when run again on the "
                                      "variables computed from it: an algebraic loop through "
                                      "a when-clause", t, names);
            const eval::WhenBranchCode& first = m_.model.when_branches[firing_.front()];
            diags.error("N008", m_.dae.system.whens[static_cast<std::size_t>(first.clause)].span, out.message);
            return false;
        }
        std::swap(last_values_, branch_values_);
        // the mixed systems once, after the first run: their Newton moves its unknowns in the
        // last bits each time it runs, which the exact test of settling would take for a change
        if (run == 0 && has_algebraic_) solve_mixed(t, y, yp);
        m_.set_flags(true, false);
        m_.run_residual(t, y, yp, residual_.data());
    }
    std::size_t r = 0;
    for (std::size_t j : firing_) {
        const eval::WhenBranchCode& b = m_.model.when_branches[j];
        for (std::size_t k = 0; k < b.reinit_states.size(); ++k) {
            const std::int32_t s = b.reinit_states[k];
            m_.slot(s) = reinit_values_[r + k];
            std::int32_t c = m_.component_of_symbol[static_cast<std::size_t>(s)];
            if (c >= 0) y[c] = reinit_values_[r + k];
            out.changed = true;
            out.reinit = true;
        }
        r += outputs(j);
        check_terminations(j, out);
    }
    return true;
}

EventOutcome EventHandler::iterate(double t, double* y, double* yp, std::int32_t max_iterations,
                                   syntax::Diagnostics& diags) {
    EventOutcome out;
    const auto rel = static_cast<std::size_t>(m_.layout.relation);
    std::copy_n(m_.frame.begin() + static_cast<std::ptrdiff_t>(rel), relations_before_.size(),
                relations_before_.begin());
    for (;;) {
        if (out.iterations >= max_iterations) {
            out.failed = true;
            out.message = fmt::format("event iteration at t = {} did not converge in {} iterations "
                                      "(discrete values keep changing)", t, max_iterations);
            diags.error("N008", syntax::Span{}, out.message);
            return out;
        }
        ++out.iterations;
        m_.copy_symbols_to_pre();
        out.mixed_solved = has_algebraic_ && solve_mixed(t, y, yp);
        m_.set_flags(true, false);
        m_.run_residual(t, y, yp, residual_.data());
        m_.when_conditions->run(m_.frame.data(), nullptr, nullptr, conditions_.data());
        // the first branch of each clause whose condition rose
        firing_.clear();
        for (const auto& clause : clauses_)
            for (std::size_t j : clause)
                if (conditions_[j] != 0 && previous_[j] == 0) {
                    firing_.push_back(j);
                    break;
                }
        const bool fired = !firing_.empty();
        if (fired && !run_branches(t, y, yp, out, diags)) return out;
        std::copy(conditions_.begin(), conditions_.end(), previous_.begin());
        if (discrete_changed()) {
            out.changed = true;
            continue;
        }
        if (!fired) break;
    }
    if (out.reinit) out.mixed_solved = false;
    m_.set_flags(false, false);
    for (std::size_t k = 0; k < relations_before_.size(); ++k)
        if (m_.frame[rel + k] != relations_before_[k]) out.changed = true;
    return out;
}

bool EventHandler::settle_algebraic(double t, double* y, double* yp) {
    if (!has_algebraic_ || unknowns_.size() > kMaxOutputNewton) return false;
    const std::size_t n = m_.size();
    saved_y_.assign(y, y + n);
    saved_yp_.assign(yp, yp + n);
    if (newton(t, y, yp)) return true;
    std::copy(saved_y_.begin(), saved_y_.end(), y);
    std::copy(saved_yp_.begin(), saved_yp_.end(), yp);
    return false;
}

bool EventHandler::newton(double t, double* y, double* yp) {
    const std::size_t n = unknowns_.size();
    auto unknown = [&](std::size_t j) -> double& {
        return unknowns_[j].derivative ? yp[unknowns_[j].component] : y[unknowns_[j].component];
    };
    matrix_.resize(n * n);
    step_.resize(n);
    f_shifted_.resize(residual_.size());
    pivot_.resize(n);
    m_.set_flags(false, false);
    for (int it = 0; it < kMaxNewton; ++it) {
        m_.error() = 0;
        m_.run_residual(t, y, yp, residual_.data());
        double fnorm = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double f = residual_[static_cast<std::size_t>(rows_[i])];
            if (!std::isfinite(f)) return false;
            fnorm = std::max(fnorm, std::abs(f));
        }
        if (fnorm == 0) return true;
        for (std::size_t j = 0; j < n; ++j) {
            double& z = unknown(j);
            const double saved = z;
            const double h = 1e-7 * std::max(1.0, std::abs(z));
            z = saved + h;
            m_.run_residual(t, y, yp, f_shifted_.data());
            z = saved;
            for (std::size_t i = 0; i < n; ++i) {
                const auto r = static_cast<std::size_t>(rows_[i]);
                matrix_[j * n + i] = (f_shifted_[r] - residual_[r]) / h;
            }
        }
        for (std::size_t i = 0; i < n; ++i) step_[i] = -residual_[static_cast<std::size_t>(rows_[i])];
        if (!lu_solve(matrix_, pivot_, step_.data(), n)) return false;
        double rel = 0;
        for (std::size_t j = 0; j < n; ++j) {
            double& z = unknown(j);
            z += step_[j];
            rel = std::max(rel, std::abs(step_[j]) / std::max(1.0, std::abs(z)));
        }
        if (rel < 1e-12) {
            m_.run_residual(t, y, yp, residual_.data());
            return true;
        }
    }
    return false;
}

bool EventHandler::solve_mixed(double t, double* y, double* yp) {
    const std::size_t n = m_.size();
    const auto rel = static_cast<std::size_t>(m_.layout.relation);
    const std::size_t nrel = relations_before_.size();
    const std::vector<double> y0(y, y + n), yp0(yp, yp + n);
    auto relations = [&] { return std::vector<double>(m_.frame.begin() + static_cast<std::ptrdiff_t>(rel),
                                                      m_.frame.begin() + static_cast<std::ptrdiff_t>(rel + nrel)); };
    auto set_relations = [&](const std::vector<double>& r) {
        std::copy(r.begin(), r.end(), m_.frame.begin() + static_cast<std::ptrdiff_t>(rel));
    };
    // solves with the relations frozen at `guess`, then evaluates them afresh: consistent if equal
    auto attempt = [&](const std::vector<double>& guess, std::vector<double>& fresh) {
        set_relations(guess);
        const bool ok = newton(t, y, yp);
        m_.set_flags(true, false);
        m_.run_residual(t, y, yp, residual_.data());
        fresh = relations();
        // a relation in an if-branch not taken keeps its slot (the guess): its value from the
        // sign of its function instead, which the zero-crossing program computes for all (its
        // exact sign: the noise bands are IDA's, between events; eval::Layout::relation_band)
        const bool banded = m_.layout.relation_band >= 0;
        const auto band = banded ? m_.frame.begin() + m_.layout.relation_band : m_.frame.end();
        if (banded) {
            band_saved_.assign(band, band + static_cast<std::ptrdiff_t>(nrel));
            std::fill(band, band + static_cast<std::ptrdiff_t>(nrel), 0.0);
        }
        m_.zero_crossings->run(m_.frame.data(), nullptr, nullptr, g_.data());
        if (banded) std::copy(band_saved_.begin(), band_saved_.end(), band);
        for (std::size_t k = 0; k < nrel && k < sense_.size(); ++k) {
            const double g = g_[k];
            if (sense_[k] != 0) fresh[k] = relation_holds(sense_[k], g);
        }
        return ok;
    };
    std::vector<std::vector<double>> seen;
    std::vector<double> guess = relations(), fresh;
    for (int round = 0; round < kMaxRelationRounds; ++round) {
        if (!attempt(guess, fresh)) break;
        if (fresh == guess) return true;
        seen.push_back(guess);
        if (std::find(seen.begin(), seen.end(), fresh) != seen.end()) {
            // a cycle: try the combinations of the relations (0/1) that differ along it
            std::vector<std::size_t> cycling;
            for (std::size_t k = 0; k < nrel; ++k) {
                bool differs = false, boolean = true;
                for (const auto& r : seen) {
                    differs = differs || r[k] != fresh[k];
                    boolean = boolean && (r[k] == 0 || r[k] == 1);
                }
                if (differs && boolean) cycling.push_back(k);
            }
            if (cycling.empty() || cycling.size() > kMaxCyclingRelations) break;
            std::vector<std::uint32_t> masks(std::size_t{1} << cycling.size());
            for (std::uint32_t c = 0; c < masks.size(); ++c) masks[c] = c;
            std::stable_sort(masks.begin(), masks.end(), [](std::uint32_t a, std::uint32_t b) {
                return std::popcount(a) < std::popcount(b);
            });
            const std::vector<double> base = fresh;
            for (std::uint32_t mask : masks) {
                guess = base;
                for (std::size_t b = 0; b < cycling.size(); ++b) guess[cycling[b]] = (mask >> b) & 1U;
                std::copy(y0.begin(), y0.end(), y);
                std::copy(yp0.begin(), yp0.end(), yp);
                if (attempt(guess, fresh) && fresh == guess) return true;
            }
            break;
        }
        guess = fresh;
    }
    // no consistent solution found: leave y, y' as they were
    std::copy(y0.begin(), y0.end(), y);
    std::copy(yp0.begin(), yp0.end(), yp);
    m_.set_flags(true, false);
    m_.run_residual(t, y, yp, residual_.data());
    return false;
}

}  // namespace lbrm::solve
