// Rebuilding nodes with new children, and bottom-up rewriting of the leaves of an expression:
// the shared machinery of substitute, differentiation and solving. Both go through the
// canonical constructors, so a rewritten expression is canonical again.
#pragma once

#include "lang/symbolic/dag.hpp"

#include <functional>
#include <span>

namespace lbrm::symbolic {

/// A node like `original` (same kind, operator, call fields, shape) with `children` instead.
NodeId rebuild(Dag& dag, NodeId original, std::span<const NodeId> children);

/// Leaves of the expression `root` are Const, Time, Symbol and pre(Symbol) nodes; `leaf(id)`
/// gives the replacement of one (kNoNode: keep). Everything above a replaced leaf is rebuilt
/// once (memoized), the rest is kept as is. Iterative: any depth.
NodeId map_leaves(Dag& dag, NodeId root, const std::function<NodeId(NodeId)>& leaf);

}  // namespace lbrm::symbolic
