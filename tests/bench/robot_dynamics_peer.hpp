// The hand-coded peer of the benchmark "7-DOF arm residual evaluation vs hand-coded dynamics":
// rigid-body dynamics of a serial revolute chain written directly in C++ with Eigen, the way a
// robotics engineer would without a modeling tool.
//
// Featherstone, Rigid Body Dynamics Algorithms (2008): spatial vectors (angular part first) in
// link coordinates; the recursive Newton-Euler algorithm (RNEA, table 5.1) for inverse dynamics
// and the articulated-body algorithm (ABA, table 7.1) for forward dynamics. Fixed URDF joints
// are folded into their parent body (their inertia added, their transform composed into the
// next joint's origin), so a model has one body per movable joint.
//
// A const Model (the chain) and a mutable Data workspace (allocated once, Pinocchio's split):
// rnea() and aba() allocate nothing.
#pragma once

#include "chain_file.hpp"

#include <Eigen/Core>
#include <vector>

namespace lbrm::peer {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A rigid transform from frame A to frame B as Featherstone's Plücker transform B_X_A:
/// E rotates A coordinates into B coordinates, p is B's origin in A coordinates.
struct Transform {
    Mat3 E = Mat3::Identity();
    Vec3 p = Vec3::Zero();
};

struct Body {
    Transform origin;  ///< the joint frame at q = 0 relative to the parent body
    Vec3 axis;         ///< unit rotation axis, in the joint (and body) frame
    Mat6 inertia;      ///< spatial inertia about the body frame's origin, in body coordinates
};

struct Model {
    std::vector<Body> bodies;  ///< one per movable joint, base to tip
    Vec3 gravity{0, 0, -9.81};  ///< free-fall acceleration in base coordinates (m/s^2)
    int dof() const { return static_cast<int>(bodies.size()); }
};

/// Per-body workspace of rnea() and aba().
struct Data {
    explicit Data(const Model& model);
    std::vector<Transform> X;  ///< parent -> body at the current q
    std::vector<Vec6> v, a, f, c, pA, U;
    std::vector<Mat6> IA;
    std::vector<double> D, u;
};

/// The model of a chain file's chain; throws std::runtime_error for a prismatic joint.
Model make_model(const robot::Chain& chain);

/// Inverse dynamics: joint torques tau (N m) for joint angles q, rates qd, accelerations qdd.
void rnea(const Model& model, Data& data, const double* q, const double* qd, const double* qdd,
          double* tau);

/// Forward dynamics: joint accelerations qdd (rad/s^2) for q, qd and joint torques tau.
void aba(const Model& model, Data& data, const double* q, const double* qd, const double* tau,
         double* qdd);

}  // namespace lbrm::peer
