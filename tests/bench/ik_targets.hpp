// The IK benchmark's target sets (issue 6), after the TRAC-IK protocol: joint vectors uniform
// within the limits, their forward kinematics as the targets, solved from the mid-limit seed.
// Shared by the KDL peer (ik_peer.cpp) and, later, lbrm's own IK benchmark, so both solve the
// same poses. The sets are a pure function of (chain, limits, set, count, seed):
//
//   rng = std::mt19937_64(seed); u = (rng() >> 11) * 2^-53   (in [0, 1), 53 random bits)
//   per target, per movable joint j in chain order: q_j = lower_j + u * (upper_j - lower_j)
//
// (std::uniform_real_distribution is left out: its algorithm is not fixed by the standard, so
// another library or language could not reproduce the draws.)
//
//   random       the pose of q (KDL::ChainFkSolverPos_recursive)
//   singular     q drawn as for `random`, then q_k = 0 for the elbow joint k (the iiwa's joint
//                4: the arm stretched between shoulder and wrist), then its pose
//   unreachable  the `random` pose with its position moved along the line shoulder -> tip
//                (the shoulder: the origin of movable joint 2) to `distance` metres (1.5)
//                from the shoulder; orientation kept. Issue 6's "pushed 1.5 m from the
//                shoulder", read so that its figures come out: KDL's LMA leaves 0.62 m where
//                0.55 m (1.5 m less the iiwa's reach of 0.946 m) is possible. With `further`
//                the position is moved `distance` metres further from the shoulder instead.
//
// Joint limits come from the chain file's `limit` records (tests/robot/urdf_chain.py writes
// them, chain_file.hpp keeps them on each segment).
#pragma once

#include "chain_file.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lbrm::ikbench {

struct Limits {
    std::vector<double> lower, upper;  ///< per movable joint, chain order (rad or m)
    std::vector<double> mid() const {
        std::vector<double> q(lower.size());
        for (std::size_t j = 0; j < q.size(); ++j) q[j] = 0.5 * (lower[j] + upper[j]);
        return q;
    }
    bool holds(const KDL::JntArray& q) const {
        for (std::size_t j = 0; j < lower.size(); ++j)
            if (!(q(j) >= lower[j] && q(j) <= upper[j])) return false;
        return true;
    }
};

/// The limits of every movable segment of a chain read from `path` (for messages); throws
/// std::runtime_error when one has none (a continuous joint: no finite range to draw from).
inline Limits limits_of(const robot::Chain& chain, const std::string& path) {
    Limits limits;
    for (const robot::Segment& s : chain.segments) {
        if (s.type == robot::JointType::fixed) continue;
        if (!s.limit)
            throw std::runtime_error(path + ": joint `" + s.joint +
                                     "` has no `limit` record (a continuous joint has no range "
                                     "to sample within)");
        limits.lower.push_back((*s.limit)[0]);
        limits.upper.push_back((*s.limit)[1]);
    }
    return limits;
}

enum class Set { random, singular, unreachable };

inline Set parse_set(const std::string& name) {
    if (name == "random") return Set::random;
    if (name == "singular") return Set::singular;
    if (name == "unreachable") return Set::unreachable;
    throw std::runtime_error("unknown set `" + name + "` (random, singular, unreachable)");
}

struct Target {
    KDL::JntArray q;   ///< the joint vector drawn (its pose is the target; moved if unreachable)
    KDL::Frame pose;   ///< of the tip in the base frame
    KDL::Vector shoulder;  ///< origin of movable joint 2 at q, base frame
};

struct TargetSet {
    std::vector<Target> targets;
    /// An upper bound on the distance from the shoulder to the tip (sum of the distances between
    /// successive joint origins after joint 2, and to the tip): |target - shoulder| - reach is a
    /// lower bound on the distance any configuration leaves to an unreachable target.
    double reach = 0;
};

/// One draw in [0, 1) from the top 53 bits of the generator.
inline double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

inline KDL::JntArray draw_within(const Limits& limits, std::mt19937_64& rng) {
    KDL::JntArray q(static_cast<unsigned>(limits.lower.size()));
    for (std::size_t j = 0; j < limits.lower.size(); ++j)
        q(j) = limits.lower[j] + unit(rng) * (limits.upper[j] - limits.lower[j]);
    return q;
}

/// Index of the segment of the chain's movable joint `k` (1-based).
inline unsigned segment_of_joint(const KDL::Chain& chain, unsigned k) {
    unsigned movable = 0;
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
        if (chain.getSegment(s).getJoint().getType() != KDL::Joint::Fixed && ++movable == k)
            return s;
    throw std::runtime_error("the chain has no movable joint " + std::to_string(k));
}

/// The target set (file comment). elbow: 1-based joint set to 0 in the singular set; 0 must lie
/// within its limits.
inline TargetSet make_targets(const KDL::Chain& chain, const Limits& limits, Set set, int count,
                              std::uint64_t seed, unsigned elbow = 4, double distance = 1.5,
                              bool further = false) {
    if (limits.lower.size() != chain.getNrOfJoints())
        throw std::runtime_error("limits for " + std::to_string(limits.lower.size()) +
                                 " joints, the chain has " +
                                 std::to_string(chain.getNrOfJoints()));
    if (set == Set::singular) {
        if (elbow < 1 || elbow > limits.lower.size())
            throw std::runtime_error("singular set: no joint " + std::to_string(elbow));
        if (!(limits.lower[elbow - 1] <= 0 && 0 <= limits.upper[elbow - 1]))
            throw std::runtime_error("singular set: q" + std::to_string(elbow) +
                                     " = 0 is outside its limits");
    }
    KDL::ChainFkSolverPos_recursive fk(chain);
    const unsigned shoulder_segment = segment_of_joint(chain, 2);
    TargetSet out;
    // A segment's child frame sits at its joint's origin (kdl_chain.hpp), so the distances
    // between successive joint origins are the lengths of the segments' tip frames.
    for (unsigned s = shoulder_segment + 1; s < chain.getNrOfSegments(); ++s)
        out.reach += chain.getSegment(s).getFrameToTip().p.Norm();
    std::mt19937_64 rng(seed);
    for (int i = 0; i < count; ++i) {
        Target t;
        t.q = draw_within(limits, rng);
        if (set == Set::singular) t.q(elbow - 1) = 0;
        KDL::Frame shoulder_frame;
        if (fk.JntToCart(t.q, t.pose) < 0 ||
            fk.JntToCart(t.q, shoulder_frame, static_cast<int>(shoulder_segment) + 1) < 0)
            throw std::runtime_error("forward kinematics failed");
        t.shoulder = shoulder_frame.p;
        if (set == Set::unreachable) {
            KDL::Vector arm = t.pose.p - t.shoulder;
            double length = arm.Norm();
            if (length < 1e-9) throw std::runtime_error("unreachable set: tip at the shoulder");
            t.pose.p = t.shoulder + arm * ((further ? length + distance : distance) / length);
        }
        out.targets.push_back(t);
    }
    return out;
}

/// The smallest distance (m) from the tip to a target position found within the limits, an
/// upper bound on the best possible one for an unreachable target (position only, orientation
/// ignored). Bound-constrained Gauss-Newton: joints at a limit that the gradient pushes outward
/// are held, the others take a damped least-squares step (damping: the stretched arm that is
/// the answer is singular), halved until the distance drops; from each start, the best kept.
/// Starts: the drawn q (its tip lies on the line shoulder -> target), the mid-limit seed and
/// `random_starts` draws from a generator seeded with `seed`.
inline double closest_distance(const KDL::Chain& chain, const Limits& limits, const Target& t,
                               int random_starts = 4, std::uint64_t seed = 1) {
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac_solver(chain);
    const unsigned n = chain.getNrOfJoints();
    KDL::Jacobian jac(n);
    auto distance = [&](const KDL::JntArray& q) {
        KDL::Frame f;
        fk.JntToCart(q, f);
        return (t.pose.p - f.p).Norm();
    };
    std::vector<KDL::JntArray> starts{t.q};
    KDL::JntArray mid(n);
    for (unsigned j = 0; j < n; ++j) mid(j) = 0.5 * (limits.lower[j] + limits.upper[j]);
    starts.push_back(mid);
    std::mt19937_64 rng(seed);
    for (int k = 0; k < random_starts; ++k) starts.push_back(draw_within(limits, rng));
    double best = INFINITY;
    for (KDL::JntArray q : starts) {
        double d = distance(q);
        for (int iteration = 0; iteration < 300; ++iteration) {
            KDL::Frame f;
            fk.JntToCart(q, f);
            jac_solver.JntToJac(q, jac);
            Eigen::Vector3d e(t.pose.p.x() - f.p.x(), t.pose.p.y() - f.p.y(),
                              t.pose.p.z() - f.p.z());
            Eigen::MatrixXd J = jac.data.topRows(3);
            Eigen::VectorXd g = J.transpose() * e;  // descent direction of |e|^2 / 2
            for (unsigned j = 0; j < n; ++j)
                if ((q(j) <= limits.lower[j] && g(j) < 0) || (q(j) >= limits.upper[j] && g(j) > 0))
                    J.col(j).setZero();
            Eigen::Matrix3d A = J * J.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
            Eigen::VectorXd step = J.transpose() * A.ldlt().solve(e);
            bool improved = false;
            for (double scale = 1; scale > 1e-4; scale *= 0.5) {
                KDL::JntArray trial(n);
                for (unsigned j = 0; j < n; ++j)
                    trial(j) = std::clamp(q(j) + scale * step(j), limits.lower[j], limits.upper[j]);
                double dt = distance(trial);
                if (dt < d - 1e-12) {
                    q = trial;
                    d = dt;
                    improved = true;
                    break;
                }
            }
            if (!improved) break;
        }
        best = std::min(best, d);
    }
    return best;
}

}  // namespace lbrm::ikbench
