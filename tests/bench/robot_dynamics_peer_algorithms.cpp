// RNEA and ABA of robot_dynamics_peer.hpp (Featherstone 2008, tables 5.1 and 7.1), with
// revolute joints only: the motion subspace of body i is S_i = [axis_i; 0].
#include "robot_dynamics_peer.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace lbrm::peer {
namespace {

Mat3 skew(const Vec3& v) {
    Mat3 m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

/// URDF rpy: Rz(yaw) Ry(pitch) Rx(roll), columns the rotated axes.
Mat3 rpy_matrix(const std::array<double, 3>& rpy) {
    return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
            Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
        .toRotationMatrix();
}

Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

/// Spatial inertia about a frame's origin of mass m with centre c and inertia Ic about c.
Mat6 spatial_inertia(double m, const Vec3& c, const Mat3& Ic) {
    Mat6 I;
    const Mat3 cx = skew(c);
    I.topLeftCorner<3, 3>() = Ic - m * cx * cx;
    I.topRightCorner<3, 3>() = m * cx;
    I.bottomLeftCorner<3, 3>() = -m * cx;
    I.bottomRightCorner<3, 3>() = m * Mat3::Identity();
    return I;
}

/// A segment's link inertia in its link frame.
Mat6 link_inertia(const robot::Segment& s) {
    const auto& v = s.inertia;  // ixx ixy ixz iyy iyz izz, in the inertial frame
    Mat3 Ic;
    Ic << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    const Mat3 R = rpy_matrix(s.com_rpy);
    return spatial_inertia(s.mass, vec(s.com_xyz), R * Ic * R.transpose());
}

/// X^T I X for a spatial inertia I in B coordinates, giving A coordinates, in 3x3 blocks: with
/// X = diag(E, E) [1 0; -[p]x 1], first rotate (J = E^T I E blockwise), then shift by p.
inline Mat6 transform_inertia(const Transform& X, const Mat6& I) {
    const Mat3 Ja = X.E.transpose() * I.topLeftCorner<3, 3>() * X.E;
    const Mat3 Jb = X.E.transpose() * I.topRightCorner<3, 3>() * X.E;
    const Mat3 Jc = X.E.transpose() * I.bottomRightCorner<3, 3>() * X.E;
    const Mat3 P = skew(X.p);
    const Mat3 B = Jb + P * Jc;
    Mat6 out;
    out.topLeftCorner<3, 3>() = Ja + P * Jb.transpose() - B * P;
    out.topRightCorner<3, 3>() = B;
    out.bottomLeftCorner<3, 3>() = B.transpose();
    out.bottomRightCorner<3, 3>() = Jc;
    return out;
}

// X m for a motion vector m = [w; v] in A coordinates.
inline Vec6 apply(const Transform& X, const Vec6& m) {
    Vec6 out;
    out.head<3>() = X.E * m.head<3>();
    out.tail<3>() = X.E * (m.tail<3>() - X.p.cross(m.head<3>()));
    return out;
}

// X^T f for a force vector f = [n; f] in B coordinates, giving A coordinates.
inline Vec6 apply_transpose(const Transform& X, const Vec6& f) {
    Vec6 out;
    out.tail<3>() = X.E.transpose() * f.tail<3>();
    out.head<3>() = X.E.transpose() * f.head<3>() + X.p.cross(out.tail<3>());
    return out;
}

// v x m (motion cross product) with m = [axis * qd; 0].
inline Vec6 cross_motion_axis(const Vec6& v, const Vec3& w) {
    Vec6 out;
    out.head<3>() = v.head<3>().cross(w);
    out.tail<3>() = v.tail<3>().cross(w);
    return out;
}

// v x* f (force cross product).
inline Vec6 cross_force(const Vec6& v, const Vec6& f) {
    Vec6 out;
    out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
    out.tail<3>() = v.head<3>().cross(f.tail<3>());
    return out;
}

// Body i's transform from its parent at angle q: the joint origin, then the rotation about the
// axis (Rodrigues' formula, transposed: E = Rot(axis, q)^T E_origin).
inline void joint_transform(const Body& body, double q, Transform& X) {
    const Vec3& k = body.axis;
    const double s = std::sin(q), c = std::cos(q);
    Mat3 Rt;  // Rot(k, q)^T = c 1 + (1 - c) k k^T - s [k]x
    Rt.noalias() = (1 - c) * k * k.transpose();
    Rt.diagonal().array() += c;
    Rt(0, 1) += s * k.z();
    Rt(0, 2) -= s * k.y();
    Rt(1, 0) -= s * k.z();
    Rt(1, 2) += s * k.x();
    Rt(2, 0) += s * k.y();
    Rt(2, 1) -= s * k.x();
    X.E.noalias() = Rt * body.origin.E;
    X.p = body.origin.p;
}

}  // namespace

Data::Data(const Model& model)
    : X(model.bodies.size()), v(X.size()), a(X.size()), f(X.size()), c(X.size()),
      pA(X.size()), U(X.size()), IA(X.size()), D(X.size()), u(X.size()) {}

Model make_model(const robot::Chain& chain) {
    Model model;
    // The frame of the next joint's origin relative to the last body (or the base): the fixed
    // segments since then, composed as a rotation R (columns: axes) and a position p.
    Mat3 R = Mat3::Identity();
    Vec3 p = Vec3::Zero();
    for (const robot::Segment& s : chain.segments) {
        const Mat3 R0 = rpy_matrix(s.rpy);
        p = p + R * vec(s.xyz);
        R = R * R0;
        if (s.type == robot::JointType::prismatic)
            throw std::runtime_error("joint `" + s.joint + "`: prismatic joints are not in the peer");
        if (s.type == robot::JointType::revolute) {
            Body body;
            body.origin.E = R.transpose();
            body.origin.p = p;
            body.axis = vec(s.axis).normalized();
            body.inertia = link_inertia(s);
            model.bodies.push_back(body);
            R.setIdentity();
            p.setZero();
        } else if (!model.bodies.empty()) {  // a fixed link rides on the last body
            model.bodies.back().inertia += transform_inertia({R.transpose(), p}, link_inertia(s));
        }
    }
    return model;
}

void rnea(const Model& model, Data& d, const double* q, const double* qd, const double* qdd,
          double* tau) {
    const int n = model.dof();
    Vec6 v_parent = Vec6::Zero(), a_parent;
    a_parent << 0, 0, 0, -model.gravity;  // gravity as an upward acceleration of the base
    for (int i = 0; i < n; ++i) {
        const Body& body = model.bodies[i];
        joint_transform(body, q[i], d.X[i]);
        const Vec3 w_rel = body.axis * qd[i];
        d.v[i] = apply(d.X[i], v_parent);
        d.v[i].head<3>() += w_rel;
        d.a[i] = apply(d.X[i], a_parent) + cross_motion_axis(d.v[i], w_rel);
        d.a[i].head<3>() += body.axis * qdd[i];
        d.f[i].noalias() = body.inertia * d.a[i];
        d.f[i] += cross_force(d.v[i], body.inertia * d.v[i]);
        v_parent = d.v[i];
        a_parent = d.a[i];
    }
    for (int i = n - 1; i >= 0; --i) {
        tau[i] = model.bodies[i].axis.dot(d.f[i].head<3>());
        if (i > 0) d.f[i - 1] += apply_transpose(d.X[i], d.f[i]);
    }
}

void aba(const Model& model, Data& d, const double* q, const double* qd, const double* tau,
         double* qdd) {
    const int n = model.dof();
    Vec6 v_parent = Vec6::Zero();
    for (int i = 0; i < n; ++i) {
        const Body& body = model.bodies[i];
        joint_transform(body, q[i], d.X[i]);
        const Vec3 w_rel = body.axis * qd[i];
        d.v[i] = apply(d.X[i], v_parent);
        d.v[i].head<3>() += w_rel;
        d.c[i] = cross_motion_axis(d.v[i], w_rel);
        d.IA[i] = body.inertia;
        d.pA[i] = cross_force(d.v[i], body.inertia * d.v[i]);
        v_parent = d.v[i];
    }
    for (int i = n - 1; i >= 0; --i) {
        const Vec3& axis = model.bodies[i].axis;
        d.U[i].noalias() = d.IA[i].leftCols<3>() * axis;
        d.D[i] = axis.dot(d.U[i].head<3>());
        d.u[i] = tau[i] - axis.dot(d.pA[i].head<3>());
        if (i == 0) break;
        const Mat6 Ia = d.IA[i] - d.U[i] * d.U[i].transpose() / d.D[i];
        const Vec6 pa = d.pA[i] + Ia * d.c[i] + d.U[i] * (d.u[i] / d.D[i]);
        d.IA[i - 1] += transform_inertia(d.X[i], Ia);
        d.pA[i - 1] += apply_transpose(d.X[i], pa);
    }
    Vec6 a_parent;
    a_parent << 0, 0, 0, -model.gravity;
    for (int i = 0; i < n; ++i) {
        const Vec6 a = apply(d.X[i], a_parent) + d.c[i];
        qdd[i] = (d.u[i] - d.U[i].dot(a)) / d.D[i];
        d.a[i] = a;
        d.a[i].head<3>() += model.bodies[i].axis * qdd[i];
        a_parent = d.a[i];
    }
}

}  // namespace lbrm::peer
