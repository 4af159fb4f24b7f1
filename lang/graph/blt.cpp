// Block lower triangular form by Tarjan's strongly connected components (Tarjan 1972, "Depth-first
// search and linear graph algorithms"), on the rows: row r points to the row that computes each
// variable r uses. Tarjan completes a component only after every component it reaches, i.e.
// after everything it depends on, so the order of completion is already the solving order.
//
// The DFS keeps its own stack of (row, next edge): a chain of 10^6 equations is 10^6 deep.
#include "lang/graph/blt.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lbrm::graph {

namespace {

using Index = std::int32_t;
std::size_t at(Index i) { return static_cast<std::size_t>(i); }

}  // namespace

std::vector<Block> blt(const Bipartite& g, const Matching& m) {
    if (m.var_of.size() != at(g.rows) || m.eq_of.size() != at(g.columns))
        throw std::invalid_argument("blt: matching does not fit the graph");
    // Every row must be matched; unmatched columns are allowed and act as known inputs.
    for (Index r = 0; r < g.rows; ++r)
        if (m.var_of[at(r)] < 0)
            throw std::invalid_argument("blt: row " + std::to_string(r) + " is not matched");

    constexpr Index unvisited = -1;
    std::vector<Index> order(at(g.rows), unvisited);  // DFS discovery number
    std::vector<Index> low(at(g.rows), 0);
    std::vector<char> on_stack(at(g.rows), 0);
    std::vector<Index> component;                   // Tarjan's stack of open rows
    std::vector<std::pair<Index, Index>> calls;     // (row, position of its next edge)
    std::vector<Block> blocks;
    Index counter = 0;

    auto enter = [&](Index r) {
        order[at(r)] = low[at(r)] = counter++;
        on_stack[at(r)] = 1;
        component.push_back(r);
        calls.emplace_back(r, g.start[at(r)]);
    };

    // Roots in increasing row order and edges in row order: the result depends on nothing else.
    for (Index root = 0; root < g.rows; ++root) {
        if (order[at(root)] != unvisited) continue;
        enter(root);
        while (!calls.empty()) {
            auto& [r, pos] = calls.back();
            if (pos < g.start[at(r) + 1]) {
                const Index c = g.cols[at(pos++)];
                const Index dep = m.eq_of[at(c)];
                if (dep < 0 || dep == r) continue;  // a known input, or r's own variable
                if (order[at(dep)] == unvisited) {
                    enter(dep);  // invalidates r and pos: the loop re-reads calls.back()
                } else if (on_stack[at(dep)]) {
                    low[at(r)] = std::min(low[at(r)], order[at(dep)]);
                }
                continue;
            }
            const Index done = r;
            calls.pop_back();
            if (!calls.empty()) {
                const Index parent = calls.back().first;
                low[at(parent)] = std::min(low[at(parent)], low[at(done)]);
            }
            if (low[at(done)] != order[at(done)]) continue;
            Block block;
            Index top;
            do {
                top = component.back();
                component.pop_back();
                on_stack[at(top)] = 0;
                block.rows.push_back(top);
            } while (top != done);
            std::sort(block.rows.begin(), block.rows.end());
            block.columns.reserve(block.rows.size());
            for (Index row : block.rows) block.columns.push_back(m.var_of[at(row)]);
            blocks.push_back(std::move(block));
        }
    }
    return blocks;
}

}  // namespace lbrm::graph
