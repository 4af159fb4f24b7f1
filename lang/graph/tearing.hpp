// Tearing of one algebraic loop (a BLT block of more than one equation): choose few tearing
// variables and residual equations such that all other variables of the block are computed one
// after the other by explicit assignments. Heuristic after Cellier and Kofman (Continuous System
// Simulation, ch. 7): repeatedly make causal the equations with one unknown left, and when none is
// left, tear the variable occurring in most remaining equations (ties: the one whose removal
// makes most equations causal, then the lowest column), preferring variables the caller marks
// (preference is compared first, the occurrence count only among equally preferred columns).
#pragma once

#include "lang/graph/bipartite.hpp"
#include "lang/graph/blt.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::graph {

struct TearingInput {
    const Bipartite* incidence = nullptr;  ///< all rows/columns of the system
    /// solvable->row(r) lists the columns row r can be solved for explicitly (linear with a
    /// coefficient that cannot be zero); only these may be assigned by r. nullptr = every
    /// incidence pair is solvable.
    const Bipartite* solvable = nullptr;
    /// Optional, by column: higher is a better tearing variable (e.g. states' derivatives that the
    /// integrator provides anyway); empty = all equal.
    std::vector<std::int32_t> preference;
    /// Blocks above this size are not torn (all their variables become tearing variables); the
    /// heuristic is O(n^2) in the block size.
    std::int32_t max_block_size = 2000;
};

struct Tearing {
    std::vector<std::int32_t> tearing_columns;  ///< variables iterated on
    std::vector<std::int32_t> residual_rows;    ///< equations left as residuals, same count
    /// The causal part, in evaluation order: row inner_rows[k] assigns column inner_columns[k].
    std::vector<std::int32_t> inner_rows, inner_columns;
};

/// Tears `block` (rows and columns of a BLT block). The result partitions the block's rows and
/// columns; |tearing_columns| == |residual_rows|.
Tearing tear(const Block& block, const TearingInput& in);

}  // namespace lbrm::graph
