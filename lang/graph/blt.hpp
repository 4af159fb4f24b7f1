// Block lower triangular form: the strongly connected components (Tarjan, iterative) of the
// dependency graph of a perfectly matched system, in an order where each block depends only on
// earlier blocks (so they can be solved one after the other).
#pragma once

#include "lang/graph/bipartite.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::graph {

struct Block {
    std::vector<std::int32_t> rows;     ///< equations of the block
    std::vector<std::int32_t> columns;  ///< their matched variables, columns[k] matched to rows[k]
};

/// Blocks of g under perfect matching m, in solving order. Row r depends on row r' when r uses
/// the variable matched to r'. Deterministic: ties are broken by row number; a block's rows are
/// ascending. Every row must be matched (else std::invalid_argument); unmatched columns are
/// allowed and count as known inputs (e.g. states).
std::vector<Block> blt(const Bipartite& g, const Matching& m);

}  // namespace lbrm::graph
