// Maximum bipartite matching: Hopcroft-Karp (O(E sqrt(V)), iterative, no recursion so that chains
// of 10^6 equations do not overflow the stack), started from a cheap greedy matching (Karp-Sipser:
// degree-one rows first, then any free column).
#pragma once

#include "lang/graph/bipartite.hpp"

#include <cstdint>
#include <functional>

namespace lbrm::graph {

struct MatchingStats {
    std::int32_t warm_start_size = 0;  ///< pairs before Hopcroft-Karp (kept warm pairs + greedy)
    std::int32_t phases = 0;           ///< Hopcroft-Karp BFS phases
};

/// A maximum matching of g. `warm` (optional) is a valid partial matching to start from (e.g. the
/// matching before index reduction added rows). `allowed(column)` (optional) excludes columns,
/// e.g. variables that are not unknowns of this step.
Matching maximum_matching(const Bipartite& g, const Matching* warm = nullptr,
                          MatchingStats* stats = nullptr,
                          const std::function<bool(std::int32_t)>& allowed = {});

/// Tries to extend `m` by one augmenting path from free row `row`, over allowed columns only
/// (`allowed` empty = all). On failure, fills `visited_rows` and `visited_columns` with what the
/// search reached (the rows and columns Pantelides colours: `row`, every allowed column of a
/// reached row, and the rows matched to those), in visiting order; on success they are emptied.
/// `m` is first grown with unmatched entries to g's rows and columns (Pantelides adds both).
/// Throws std::invalid_argument if `row` is already matched. Iterative DFS, cost of what it
/// reaches.
bool augment_from(const Bipartite& g, Matching& m, std::int32_t row,
                  const std::function<bool(std::int32_t)>& allowed,
                  std::vector<std::int32_t>* visited_rows = nullptr,
                  std::vector<std::int32_t>* visited_columns = nullptr);

}  // namespace lbrm::graph
