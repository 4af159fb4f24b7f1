// Pantelides' algorithm (C. C. Pantelides 1988, "The consistent initialization of differential-
// algebraic systems", SIAM J. Sci. Stat. Comput. 9(2)), with its AUGMENTPATH as augment_from.
//
// The search works on highest derivatives only: a column with a derivative column is not a
// candidate (its derivative is). A row whose search fails lies in a structurally singular subset
// (the coloured rows, with fewer highest columns than rows): every coloured column gets its
// derivative, every coloured row is differentiated, the derivative of a coloured row inherits
// the derivative of its column, and the search is retried from the derivative of the row.
//
// Two additions keep it bounded and near-linear:
// - Termination. Differentiation never adds new base variables, so if the rows cannot be matched
//   even when a variable and all its derivatives count as one column, no number of
//   differentiations helps (Pantelides' condition); that is checked first, with one maximum
//   matching, and the over-determined part (Dulmage-Mendelsohn) is what fails. The per-row and
//   total limits guard the rest (and a DAE of absurd index).
// - Cost. The start is one maximum matching of all rows over the highest columns (Hopcroft-Karp),
//   so an index-1 model never searches row by row; only the rows left free (those needing
//   differentiation) run AUGMENTPATH, whose cost is what it reaches. The incidence is kept as a
//   compressed graph that new rows are appended to (rows never change once made), so nothing is
//   rebuilt per differentiation.
#include "lang/graph/pantelides.hpp"

#include "lang/graph/dulmage_mendelsohn.hpp"
#include "lang/graph/matching.hpp"

#include <algorithm>
#include <deque>
#include <string>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
constexpr Index none = -1;

std::size_t at(Index i) { return static_cast<std::size_t>(i); }

// The state of the algorithm besides the IndexSystem itself: the growing incidence, the
// column derivative links (cached, they are asked per edge) and the per-row counts.
class Pantelides {
public:
    Pantelides(IndexSystem& system, const PantelidesLimits& limits)
        : system_(system), limits_(limits) {}

    PantelidesResult run();

private:
    bool structurally_solvable();
    void sync_columns();
    void append_row(Index r);
    bool is_highest(Index c) const { return derivative_[at(c)] == none; }
    bool differentiate(Index root, const std::vector<Index>& rows,
                       const std::vector<Index>& columns, std::deque<Index>& pending);
    void fail(std::string why, std::vector<Index> rows) {
        result_.ok = false;
        result_.failure = std::move(why);
        std::sort(rows.begin(), rows.end());
        result_.failed_rows = std::move(rows);
    }
    void match(Index r, Index c) {
        m_.var_of[at(r)] = c;
        m_.eq_of[at(c)] = r;
        ++m_.size;
    }
    void unmatch_row(Index r) {
        const Index c = m_.var_of[at(r)];
        if (c == none) return;
        m_.var_of[at(r)] = none;
        m_.eq_of[at(c)] = none;
        --m_.size;
    }

    IndexSystem& system_;
    PantelidesLimits limits_;
    PantelidesResult result_;
    Bipartite g_;                  // the incidence of all rows so far, appended to
    Matching m_;                   // over highest columns for rows without derivative
    std::vector<Index> derivative_;   // column -> der(column) or none (cache of the system's)
    std::vector<Index> order_;        // row -> how often its original row was differentiated
    std::vector<Index> last_row_;     // column -> last row appended that lists it (dedup)
};

// Appends row r of the system to g_ (duplicates dropped), growing the column side first.
void Pantelides::append_row(Index r) {
    sync_columns();
    for (Index c : system_.row(r)) {
        if (last_row_[at(c)] == r) continue;
        last_row_[at(c)] = r;
        g_.cols.push_back(c);
    }
    g_.start.push_back(static_cast<Index>(g_.cols.size()));
    ++g_.rows;
}

// Brings the cached column data up to the system's column count. Derivative links of old
// columns are refreshed by the callers that may have created them.
void Pantelides::sync_columns() {
    const Index n = system_.columns();
    for (Index c = g_.columns; c < n; ++c) {
        derivative_.push_back(system_.derivative_column(c));
        last_row_.push_back(none);
    }
    g_.columns = n;
    if (m_.eq_of.size() < at(n)) m_.eq_of.resize(at(n), none);
}

// Pantelides' condition: a matching of all rows exists when each variable and its derivatives
// count as one column. Otherwise the over-determined rows are reported and nothing is changed.
bool Pantelides::structurally_solvable() {
    std::vector<Index> base(at(g_.columns));
    for (Index c = 0; c < g_.columns; ++c) base[at(c)] = c;
    // Derivative chains may be numbered in any order: follow each from its bottom.
    std::vector<char> is_derivative(at(g_.columns), 0);
    for (Index c = 0; c < g_.columns; ++c)
        if (derivative_[at(c)] != none) is_derivative[at(derivative_[at(c)])] = 1;
    for (Index c = 0; c < g_.columns; ++c) {
        if (is_derivative[at(c)]) continue;
        for (Index d = derivative_[at(c)]; d != none; d = derivative_[at(d)]) base[at(d)] = c;
    }
    std::vector<std::vector<Index>> rows(at(g_.rows));
    for (Index r = 0; r < g_.rows; ++r)
        for (Index c : g_.row(r)) rows[at(r)].push_back(base[at(c)]);
    const Bipartite collapsed = Bipartite::from_rows(g_.columns, rows);
    const Matching m = maximum_matching(collapsed);
    if (m.size == g_.rows) return true;
    const DulmageMendelsohn dm = dulmage_mendelsohn(collapsed, m);
    fail(std::to_string(dm.over_rows.size()) + " equations in " +
             std::to_string(dm.over_columns.size()) +
             " variables (counting each variable with its derivatives once): structurally "
             "singular, no differentiation can make them solvable",
         dm.over_rows);
    return false;
}

// Differentiates the coloured set of a failed search from `root`. Returns false (with the
// failure set) when a limit is reached or a row cannot be differentiated.
bool Pantelides::differentiate(Index root, const std::vector<Index>& rows,
                               const std::vector<Index>& columns, std::deque<Index>& pending) {
    for (Index r : rows)
        if (order_[at(r)] + 1 > limits_.max_differentiations_per_row) {
            fail("equation " + std::to_string(r) + " would need more than " +
                     std::to_string(limits_.max_differentiations_per_row) +
                     " differentiations (the index is too high, or the system is singular)",
                 rows);
            return false;
        }
    if (result_.differentiations + static_cast<std::int64_t>(rows.size()) >
        limits_.max_total_differentiations) {
        fail("more than " + std::to_string(limits_.max_total_differentiations) +
                 " equation differentiations in total",
             rows);
        return false;
    }
    for (Index c : columns) {
        const Index d = system_.add_derivative_column(c);
        sync_columns();
        derivative_[at(c)] = d;
    }
    const Index columns_before = g_.columns;
    for (Index r : rows) {
        const Index rn = system_.differentiate_row(r);
        if (rn < 0) {
            fail("equation " + std::to_string(r) + " cannot be differentiated", rows);
            return false;
        }
        if (rn != g_.rows) {  // the IndexSystem contract: new rows are numbered in sequence
            fail("equation " + std::to_string(r) + ": its derivative got row " +
                     std::to_string(rn) + ", expected " + std::to_string(g_.rows),
                 rows);
            return false;
        }
        append_row(rn);
        result_.row_derivative.push_back(none);
        result_.row_origin.push_back(r);
        result_.row_derivative[at(r)] = rn;
        order_.push_back(order_[at(r)] + 1);
        m_.var_of.push_back(none);
        ++result_.differentiations;
        // Symbolic differentiation may create der(c) for a column c outside the coloured set
        // (the structural argument says it cannot, but the system decides): refresh the links
        // of the row's columns so that such a c stops counting as a highest derivative.
        if (g_.columns != columns_before)
            for (Index c : system_.row(r)) derivative_[at(c)] = system_.derivative_column(c);
    }
    if (g_.columns != columns_before) {
        // Any column that got a derivative must not stay matched to a row still in the search.
        for (Index c = 0; c < columns_before; ++c) {
            derivative_[at(c)] = system_.derivative_column(c);
            const Index q = m_.eq_of[at(c)];
            if (derivative_[at(c)] != none && q != none && result_.row_derivative[at(q)] == none) {
                unmatch_row(q);
                pending.push_back(q);
            }
        }
    }
    // The derivative of a coloured row takes the derivative of the column it was matched to, if
    // the differentiated row contains it (a derivative may drop a column, e.g. of floor(x)).
    for (Index c : columns) {
        const Index l = m_.eq_of[at(c)];
        if (l == none) continue;
        unmatch_row(l);
        const Index ln = result_.row_derivative[at(l)];
        const Index d = derivative_[at(c)];
        const auto cs = g_.row(ln);
        if (m_.eq_of[at(d)] == none && std::find(cs.begin(), cs.end(), d) != cs.end())
            match(ln, d);
        else
            pending.push_back(ln);
    }
    unmatch_row(root);
    return true;
}

PantelidesResult Pantelides::run() {
    const Index n = system_.rows();
    result_.row_derivative.assign(at(n), none);
    result_.row_origin.assign(at(n), none);
    order_.assign(at(n), 0);
    m_.var_of.assign(at(n), none);
    for (Index r = 0; r < n; ++r) append_row(r);
    if (!structurally_solvable()) {
        result_.matching = std::move(m_);
        return result_;
    }

    // Every row that a maximum matching over the highest columns leaves free needs a search.
    m_ = maximum_matching(g_, nullptr, nullptr, [&](Index c) { return is_highest(c); });
    std::deque<Index> pending;
    for (Index r = 0; r < n; ++r)
        if (m_.var_of[at(r)] == none) pending.push_back(r);

    const auto allowed = [&](Index c) { return is_highest(c); };
    std::vector<Index> coloured_rows, coloured_columns;
    while (!pending.empty()) {
        Index row = pending.front();
        pending.pop_front();
        while (result_.row_derivative[at(row)] == none && m_.var_of[at(row)] == none) {
            if (augment_from(g_, m_, row, allowed, &coloured_rows, &coloured_columns)) break;
            if (!differentiate(row, coloured_rows, coloured_columns, pending)) {
                result_.matching = std::move(m_);
                return result_;
            }
            row = result_.row_derivative[at(row)];
        }
    }

    // The result matches each row without derivative to a highest column; differentiated rows
    // and the columns that got derivatives keep no pair (they are reached through the chains).
    for (Index r = 0; r < g_.rows; ++r)
        if (result_.row_derivative[at(r)] != none) unmatch_row(r);
    result_.ok = true;
    for (Index r = 0; r < g_.rows; ++r)
        if (result_.row_derivative[at(r)] == none && m_.var_of[at(r)] == none) {
            // Cannot happen after the solvability check; kept as a guard, never as a loop.
            result_.ok = false;
            result_.failure = "equation " + std::to_string(r) + " left unmatched";
            result_.failed_rows.push_back(r);
        }
    result_.matching = std::move(m_);
    return result_;
}

}  // namespace

PantelidesResult pantelides(IndexSystem& system, const PantelidesLimits& limits) {
    return Pantelides(system, limits).run();
}

}  // namespace lbrm::graph
