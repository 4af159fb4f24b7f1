// `lbrm assemble`: a robot from catalog parts in chain order, base to flange:
// drive unit, link, drive unit, link, ..., drive unit, flange (a gimbal bracket may stand for a
// link). The parts list is checked before anything is written (every problem names the parts
// and the mismatch), then written as a readable lbr model in Lbr3's manner: the parts are
// record parameters of the arm, combined into the description table and the drive arrays of
// Lbrm.Robots.Arms.DrivenArm, and the file's model moves every joint point to point.
#pragma once

#include "runtime/robot/kit_catalog.hpp"

#include <string>
#include <vector>

namespace lbrm::robot {

struct AssemblyProblem {
    std::string code;  ///< L091 (order), L092 (family), L093 (side offset), L094 (drive sizes)
    std::string message;
    bool warning = false;
};

/// The problems of a parts list (empty: it fits).
std::vector<AssemblyProblem> check_assembly(const std::vector<KitPart>& parts);

/// The lbr text of model `name` assembled from `parts` (a list check_assembly accepts).
std::string write_assembled_model(const std::string& name, const std::vector<KitPart>& parts);

}  // namespace lbrm::robot
