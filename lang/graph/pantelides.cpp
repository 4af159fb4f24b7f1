// Pantelides' algorithm (C. C. Pantelides 1988, "The consistent initialization of differential-
// algebraic systems", SIAM J. Sci. Stat. Comput. 9(2)).
//
// The matching works on highest derivatives only: a column with a derivative column is not a
// candidate (its derivative is), a row with a derivative row is replaced by it. A free row after
// a maximum matching lies in a structurally singular subset (its AUGMENTPATH colouring: fewer
// highest columns than rows): every coloured column gets its derivative, every coloured row is
// differentiated, and the derivative of the free row is searched again.
//
// Rounds instead of one row at a time. Pantelides searches from one free row, differentiates,
// repeats; here every round takes a maximum matching of the current highest system (Hopcroft-
// Karp from its greedy start) and colours the rows reached by alternating paths from all free
// rows at once: the over-determined part of the Dulmage-Mendelsohn decomposition, the same for
// every maximum matching, and the union of the free rows' AUGMENTPATH colourings (no colouring
// can change another: a path into a failed colouring never leaves it), each a minimally
// structurally singular subset that every solution must differentiate. So the counts are
// Pantelides' (checked against Pryce's offsets in the tests). The reason is cost: row by row,
// the depth-first augment_from on a chain of coupled bodies in shuffled order measured n^1.3 (a
// free column far down the chain for each row), and Hopcroft-Karp warm-started from Pantelides'
// inherited pairs was worse (many short phases); a fresh matching per round is O(E) in practice,
// and there are as many rounds as differentiation levels (3 for rigidly coupled inertias), so an
// index-1 model costs one matching.
//
// Termination. Differentiation never adds base variables, so if the rows cannot be matched even
// when a variable and all its derivatives count as one column, no number of differentiations
// helps (Pantelides' condition); that is checked first, with one maximum matching, and the
// over-determined part (Dulmage-Mendelsohn) is what fails. The per-row and total limits guard
// the rest (and a DAE of absurd index).
#include "lang/graph/pantelides.hpp"

#include "lang/graph/dulmage_mendelsohn.hpp"
#include "lang/graph/matching.hpp"

#include <algorithm>
#include <string>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
constexpr Index none = -1;

std::size_t at(Index i) { return static_cast<std::size_t>(i); }

// The state of the algorithm besides the IndexSystem itself: the column derivative links
// (cached, they are asked per edge), the per-row counts and the matching.
class Pantelides {
public:
    Pantelides(IndexSystem& system, const PantelidesLimits& limits)
        : system_(system), limits_(limits) {}

    PantelidesResult run();

private:
    bool structurally_solvable();
    Bipartite highest_system() const;
    void colour(const Bipartite& h, std::vector<Index>& rows, std::vector<Index>& columns);
    bool differentiate(const std::vector<Index>& rows, const std::vector<Index>& columns);
    void sync_columns() {
        for (Index c = static_cast<Index>(derivative_.size()); c < system_.columns(); ++c)
            derivative_.push_back(system_.derivative_column(c));
    }
    void fail(std::string why, std::vector<Index> rows) {
        result_.ok = false;
        result_.failure = std::move(why);
        std::sort(rows.begin(), rows.end());
        result_.failed_rows = std::move(rows);
    }

    IndexSystem& system_;
    PantelidesLimits limits_;
    PantelidesResult result_;
    Matching m_;                     // over highest columns, for rows without derivative
    std::vector<Index> derivative_;  // column -> der(column) or none (cache of the system's)
    std::vector<Index> order_;       // row -> how often its original row was differentiated
    std::vector<char> row_mark_, column_mark_;  // scratch of colour()
};

// Pantelides' condition: a matching of all rows exists when each variable and its derivatives
// count as one column. Otherwise the over-determined rows are reported and nothing is changed.
bool Pantelides::structurally_solvable() {
    const Index n = system_.columns();
    std::vector<Index> base(at(n));
    for (Index c = 0; c < n; ++c) base[at(c)] = c;
    // Derivative chains may be numbered in any order: follow each from its bottom.
    std::vector<char> is_derivative(at(n), 0);
    for (Index c = 0; c < n; ++c)
        if (derivative_[at(c)] != none) is_derivative[at(derivative_[at(c)])] = 1;
    for (Index c = 0; c < n; ++c) {
        if (is_derivative[at(c)]) continue;
        for (Index d = derivative_[at(c)]; d != none; d = derivative_[at(d)]) base[at(d)] = c;
    }
    std::vector<std::vector<Index>> rows(at(system_.rows()));
    for (Index r = 0; r < system_.rows(); ++r)
        for (Index c : system_.row(r)) rows[at(r)].push_back(base[at(c)]);
    const Bipartite collapsed = Bipartite::from_rows(n, rows);
    const Matching m = maximum_matching(collapsed);
    if (m.size == system_.rows()) return true;
    const DulmageMendelsohn dm = dulmage_mendelsohn(collapsed, m);
    fail(std::to_string(dm.over_rows.size()) + " equations in " +
             std::to_string(dm.over_columns.size()) +
             " variables (counting each variable with its derivatives once): structurally "
             "singular, no differentiation can make them solvable",
         dm.over_rows);
    return false;
}

// The system Pantelides matches: rows without derivative row, over columns without derivative
// column (a differentiated row keeps its place, empty). Duplicates dropped.
Bipartite Pantelides::highest_system() const {
    Bipartite h;
    h.rows = system_.rows();
    h.columns = system_.columns();
    h.start.reserve(at(h.rows) + 1);
    std::vector<Index> last_row(at(h.columns), none);
    for (Index r = 0; r < h.rows; ++r) {
        if (result_.row_derivative[at(r)] == none)
            for (Index c : system_.row(r)) {
                if (derivative_[at(c)] != none || last_row[at(c)] == r) continue;
                last_row[at(c)] = r;
                h.cols.push_back(c);
            }
        h.start.push_back(static_cast<Index>(h.cols.size()));
    }
    return h;
}

// AUGMENTPATH's colouring from every free row at once: the rows and columns reached by
// alternating paths (every column reached is matched, the matching being maximum).
void Pantelides::colour(const Bipartite& h, std::vector<Index>& rows,
                        std::vector<Index>& columns) {
    rows.clear();
    columns.clear();
    row_mark_.assign(at(h.rows), 0);
    column_mark_.assign(at(h.columns), 0);
    for (Index r = 0; r < h.rows; ++r)
        if (result_.row_derivative[at(r)] == none && m_.var_of[at(r)] == none) {
            row_mark_[at(r)] = 1;
            rows.push_back(r);
        }
    for (std::size_t head = 0; head < rows.size(); ++head)
        for (Index c : h.row(rows[head])) {
            if (column_mark_[at(c)]) continue;
            column_mark_[at(c)] = 1;
            columns.push_back(c);
            const Index q = m_.eq_of[at(c)];
            if (q != none && !row_mark_[at(q)]) {
                row_mark_[at(q)] = 1;
                rows.push_back(q);
            }
        }
}

// Differentiates a coloured set. Returns false (with the failure set) when a limit is reached
// or a row cannot be differentiated.
bool Pantelides::differentiate(const std::vector<Index>& rows, const std::vector<Index>& columns) {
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
    const Index columns_before = system_.columns();
    for (Index r : rows) {
        const Index rn = system_.differentiate_row(r);
        if (rn < 0) {
            fail("equation " + std::to_string(r) + " cannot be differentiated", rows);
            return false;
        }
        if (rn != static_cast<Index>(result_.row_derivative.size())) {
            // the IndexSystem contract: new rows are numbered in sequence
            fail("equation " + std::to_string(r) + ": its derivative got row " +
                     std::to_string(rn) + ", expected " +
                     std::to_string(result_.row_derivative.size()),
                 rows);
            return false;
        }
        result_.row_derivative.push_back(none);
        result_.row_origin.push_back(r);
        result_.row_derivative[at(r)] = rn;
        order_.push_back(order_[at(r)] + 1);
        ++result_.differentiations;
    }
    sync_columns();
    // Symbolic differentiation may create der(c) for a column outside the coloured set (the
    // structural argument says it cannot, but the system decides): such a c stops being a
    // highest derivative, and the next round's matching no longer offers it.
    if (system_.columns() != columns_before)
        for (Index c = 0; c < columns_before; ++c) derivative_[at(c)] = system_.derivative_column(c);
    return true;
}

PantelidesResult Pantelides::run() {
    const Index n = system_.rows();
    result_.row_derivative.assign(at(n), none);
    result_.row_origin.assign(at(n), none);
    order_.assign(at(n), 0);
    sync_columns();
    bool ok = structurally_solvable();
    std::vector<Index> coloured_rows, coloured_columns;
    while (ok) {
        const Bipartite h = highest_system();
        m_ = maximum_matching(h);
        colour(h, coloured_rows, coloured_columns);
        if (coloured_rows.empty()) {
            result_.ok = true;
            break;
        }
        ok = differentiate(coloured_rows, coloured_columns);
    }
    // sized to the system as it is now (a failed round's matching predates its new rows)
    m_.var_of.resize(at(system_.rows()), none);
    m_.eq_of.resize(at(system_.columns()), none);
    result_.matching = std::move(m_);
    return result_;
}

}  // namespace

PantelidesResult pantelides(IndexSystem& system, const PantelidesLimits& limits) {
    return Pantelides(system, limits).run();
}

}  // namespace lbrm::graph
