// The IK model of a robot: one of the stdlib's IK classes (stdlib/Lbrm/IK) extended with the
// robot's description table and joint limits as modifications, as lbr text that `lbrm ik`
// adds to the library and compiles once. The target pose and the seed stay top-level inputs,
// so one compiled model solves every target.
#pragma once

#include "runtime/robot/robot_description.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::ik {

/// Lagrange: constrained optimization; Passive: the massless chain; PassiveBodies: the chain of
/// the arm's own bodies (its masses, m, r_CM and I of the description), no gravity.
enum class IkMethod { Lagrange, Passive, PassiveBodies };

/// "lagrange" / "passive" / "passive-bodies".
const char* method_name(IkMethod method);
std::optional<IkMethod> parse_method(const std::string& name);

/// The stdlib class a method extends: Lbrm.IK.LagrangeFromSeed, Lbrm.IK.PassiveChain or
/// Lbrm.IK.PassiveBodyChain.
const char* method_class(IkMethod method);

/// Where a joint without limits may be drawn from (a seed, a restart): +-pi for a revolute joint.
double lower_limit(const robot::Joint& joint);
double upper_limit(const robot::Joint& joint);

/// The lbr text of `model NAME extends <method class>(n = ..., r_base = ..., ...)`, with the
/// robot's limits (joints without them get none), for PassiveBodies and Lagrange its masses
/// (m, r_CM, I: the chain's bodies, the dynamic criteria's inverse dynamics),
/// and `modifications` (e.g. `tau = 0.02`) appended as further modifications of the extended
/// class.
std::string ik_model_text(const robot::RobotDescription& robot, IkMethod method,
                          const std::string& name,
                          const std::vector<std::string>& modifications = {});

}  // namespace lbrm::ik
