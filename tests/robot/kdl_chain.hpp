// A KDL::Chain from a chain file (chain_file.hpp), built the way ROS's kdl_parser builds one from
// a URDF: per segment the joint axis turned into the parent frame at the joint origin, the
// origin as the tip frame, and the link inertia moved from its inertial frame into the link
// frame by KDL's own frame transform. Shared by kdl_inverse_dynamics and robot_dynamics_peer's
// cross-check.
#pragma once

#include "chain_file.hpp"

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

namespace lbrm::robot {

inline KDL::Frame kdl_frame(const std::array<double, 3>& xyz, const std::array<double, 3>& rpy) {
    return KDL::Frame(KDL::Rotation::RPY(rpy[0], rpy[1], rpy[2]),
                      KDL::Vector(xyz[0], xyz[1], xyz[2]));
}

inline KDL::Chain kdl_chain(const Chain& chain) {
    KDL::Chain out;
    for (const Segment& s : chain.segments) {
        KDL::Frame origin = kdl_frame(s.xyz, s.rpy);
        KDL::Vector axis = origin.M * KDL::Vector(s.axis[0], s.axis[1], s.axis[2]);
        KDL::Joint joint =
            s.type == JointType::fixed
                ? KDL::Joint(s.joint, KDL::Joint::Fixed)
                : KDL::Joint(s.joint, origin.p, axis,
                             s.type == JointType::revolute ? KDL::Joint::RotAxis
                                                           : KDL::Joint::TransAxis);
        const auto& I = s.inertia;  // ixx ixy ixz iyy iyz izz
        KDL::RigidBodyInertia in_inertial_frame(
            s.mass, KDL::Vector::Zero(), KDL::RotationalInertia(I[0], I[3], I[5], I[1], I[2], I[4]));
        out.addSegment(KDL::Segment(s.child, joint, origin,
                                    kdl_frame(s.com_xyz, s.com_rpy) * in_inertial_frame));
    }
    return out;
}

}  // namespace lbrm::robot
