// The Dulmage-Mendelsohn decomposition of a structurally singular system: which equations and
// variables are over-determined (more equations than the variables they reach), which are
// under-determined, and the well-determined rest. What `G` diagnostics name.
#pragma once

#include "lang/graph/bipartite.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::graph {

struct DulmageMendelsohn {
    /// Over-determined part: rows reachable by alternating paths from unmatched rows, and the
    /// columns they reach (every such column is matched, the part has more rows than columns).
    std::vector<std::int32_t> over_rows, over_columns;
    /// Under-determined part: columns reachable by alternating paths from unmatched columns, and
    /// the rows they reach.
    std::vector<std::int32_t> under_rows, under_columns;
    /// Unmatched rows and columns (subsets of over_rows / under_columns): the "excess" ones.
    std::vector<std::int32_t> free_rows, free_columns;
};

/// Decomposes g given a maximum matching m of it. All lists sorted ascending.
DulmageMendelsohn dulmage_mendelsohn(const Bipartite& g, const Matching& m);

}  // namespace lbrm::graph
