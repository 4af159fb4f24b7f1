// The direction of each zero-crossing relation of a reduced DAE, for reading a relation's value
// from the sign of its crossing function g = lhs - rhs (the event iteration's mixed solve, the
// simulator's watch of relations leaving zero).
#pragma once

#include "lang/dae/dae.hpp"

#include <cstdint>
#include <vector>

namespace lbrm::solve {

/// Per Dae::zero_crossings: +1 `>`, 2 `>=`, -1 `<`, -2 `<=`, 0 not a comparison.
inline std::vector<std::int8_t> relation_senses(const dae::Dae& dae) {
    std::vector<std::int8_t> out;
    for (dae::NodeId z : dae.zero_crossings) {
        const symbolic::Node& node = dae.system.dag.node(z);
        std::int8_t sense = 0;
        if (node.kind == symbolic::Kind::Compare) {
            switch (static_cast<symbolic::Cmp>(node.op)) {
            case symbolic::Cmp::Gt: sense = 1; break;
            case symbolic::Cmp::Ge: sense = 2; break;
            case symbolic::Cmp::Lt: sense = -1; break;
            case symbolic::Cmp::Le: sense = -2; break;
            default: break;
            }
        }
        out.push_back(sense);
    }
    return out;
}

/// The relation's value for a crossing function g (sense from relation_senses, not 0).
inline bool relation_holds(std::int8_t sense, double g) {
    switch (sense) {
    case 1: return g > 0;
    case 2: return g >= 0;
    case -1: return g < 0;
    default: return g <= 0;
    }
}

}  // namespace lbrm::solve
