// Pantelides' algorithm (1988): structural index reduction. Finds the equations that must be
// differentiated (and how often) so that the highest derivatives can be matched to the
// equations; each differentiation is done by the caller (symbolically) through IndexSystem.
//
// Columns are unknowns and their time derivatives; a column that has a derivative column is a
// "state candidate" and is not matched (its derivative is). Rows are equations and their
// derivatives. The iteration guard bounds the differentiation count per equation and the total,
// so a structurally singular model ends with a failure naming the equations, never a loop.
// Before any differentiation, the rows must be matchable when a variable and its derivatives
// count as one column (Pantelides' condition for termination); if not, the over-determined rows
// (Dulmage-Mendelsohn) fail at once and the system is left unchanged.
#pragma once

#include "lang/graph/bipartite.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lbrm::graph {

/// The growing equation system Pantelides works on, implemented by dae/.
class IndexSystem {
public:
    virtual ~IndexSystem() = default;
    virtual std::int32_t rows() const = 0;
    virtual std::int32_t columns() const = 0;
    /// The columns row r depends on (after differentiation: the symbolic incidence).
    virtual std::span<const std::int32_t> row(std::int32_t r) const = 0;
    /// The column of der(c), or -1 if it does not exist (yet).
    virtual std::int32_t derivative_column(std::int32_t c) const = 0;
    /// Creates der(c) (c has none yet) and returns its column id (== columns() before the call).
    virtual std::int32_t add_derivative_column(std::int32_t c) = 0;
    /// Differentiates row r (which has no derivative row yet) and returns the new row id
    /// (== rows() before the call); columns of derivatives it needs are created through
    /// add_derivative_column. -1 if r cannot be differentiated (the caller reports why).
    virtual std::int32_t differentiate_row(std::int32_t r) = 0;
    /// Rows that must not be differentiated and whose columns are known: none by default.
};

struct PantelidesLimits {
    /// More differentiations of one equation are refused (the pendulum, index 3, needs 2).
    std::int32_t max_differentiations_per_row = 10;
    std::int64_t max_total_differentiations = 1'000'000;
};

struct PantelidesResult {
    bool ok = false;
    std::string failure;  ///< why it stopped, when !ok (limit reached, row not differentiable)
    /// The rows involved when !ok: the structurally singular set found by the last search.
    std::vector<std::int32_t> failed_rows;
    /// Matching of every row without a derivative row to a highest-derivative column (a column
    /// without derivative column); sized rows() x columns() at the end. Rows that were
    /// differentiated and columns that got a derivative are unmatched (-1): they are reached
    /// through row_derivative / derivative_column. When ok, size == number of undifferentiated
    /// rows, so perfect() holds only for a system that needed no differentiation.
    Matching matching;
    std::vector<std::int32_t> row_derivative;  ///< row -> its derivative row, or -1
    std::vector<std::int32_t> row_origin;      ///< row -> the row it is the derivative of, or -1
    std::int32_t differentiations = 0;  ///< rows created by differentiation
};

/// Runs Pantelides on `system` for rows 0..system.rows()-1 as they are on entry. Rows of an
/// over-determined system that no differentiation helps (no derivative columns reached) end
/// unmatched; result.ok is then false with failed_rows set.
PantelidesResult pantelides(IndexSystem& system, const PantelidesLimits& limits = {});

}  // namespace lbrm::graph
