// pose_error (the TRAC-IK benchmark's measure: position difference and rotation vector, both in
// frame_a), within, and roll_pitch_yaw against hand-written elementary rotations and the
// angle extraction `lbrm fk` prints (R = Rz(yaw) Ry(pitch) Rx(roll)).
#include "runtime/ik/pose_error.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace lbrm;

namespace {

Eigen::Matrix3d Rx(double a) {
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return R;
}
Eigen::Matrix3d Ry(double a) {
    Eigen::Matrix3d R;
    R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return R;
}
Eigen::Matrix3d Rz(double a) {
    Eigen::Matrix3d R;
    R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return R;
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = p;
    T.linear() = R;
    return T;
}

/// The angles `lbrm fk` prints for R (runtime/cli/fk_command.cpp).
Eigen::Vector3d fk_angles(const Eigen::Matrix3d& R) {
    return {std::atan2(R(2, 1), R(2, 2)), std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0))),
            std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace

TEST_CASE("pose_error: the position difference, target minus reached") {
    const Eigen::Matrix3d R = Rz(0.4) * Rx(-1.1);
    ik::PoseError e = ik::pose_error(pose({1, 2, 3}, R), pose({0.5, 2.25, -1}, R));
    CHECK(e[0] == doctest::Approx(0.5).epsilon(1e-15));
    CHECK(e[1] == doctest::Approx(-0.25).epsilon(1e-15));
    CHECK(e[2] == doctest::Approx(4).epsilon(1e-15));
    CHECK(e.tail<3>().norm() < 1e-15);
    CHECK(ik::pose_error(pose({1, 2, 3}, R), pose({1, 2, 3}, R)).norm() == 0);
}

TEST_CASE("pose_error: the rotation vector of a known turn, in frame_a") {
    // target = turn(angle about axis, in frame_a) * reached: the error is angle * axis, whatever
    // the reached axes are (an error in the flange frame would be R0' * axis * angle instead)
    const Eigen::Matrix3d R0 = Rz(0.7) * Ry(-0.3) * Rx(1.9);
    struct Turn {
        Eigen::Vector3d axis;
        double angle;
    };
    const Turn turns[] = {
        {Eigen::Vector3d::UnitZ(), 0.3},
        {Eigen::Vector3d::UnitX(), -0.8},
        {Eigen::Vector3d(1, 2, 2) / 3, 1.2},
        {Eigen::Vector3d(-2, 1, 2) / 3, 3.0},  // near half a turn
        {Eigen::Vector3d(0, 0.6, 0.8), 1e-4},  // small
    };
    for (const Turn& t : turns) {
        CAPTURE(t.angle);
        const Eigen::Matrix3d turn = Eigen::AngleAxisd(t.angle, t.axis).toRotationMatrix();
        ik::PoseError e = ik::pose_error(pose({0, 0, 0}, turn * R0), pose({0, 0, 0}, R0));
        const Eigen::Vector3d expected = t.angle * t.axis;
        CHECK(e.head<3>().norm() == 0);
        CHECK((e.tail<3>() - expected).norm() < 1e-12);
        // and the other way round: the opposite turn
        ik::PoseError back = ik::pose_error(pose({0, 0, 0}, R0), pose({0, 0, 0}, turn * R0));
        CHECK((back.tail<3>() + expected).norm() < 1e-12);
    }
    // a turn about z by 0.3 of the identity, written out
    ik::PoseError e = ik::pose_error(pose({0, 0, 0}, Rz(0.3)), pose({0, 0, 0}, Eigen::Matrix3d::Identity()));
    CHECK(e[3] == doctest::Approx(0).epsilon(1e-15));
    CHECK(std::abs(e[4]) < 1e-15);
    CHECK(e[5] == doctest::Approx(0.3).epsilon(1e-13));
}

TEST_CASE("within: every component, both signs, the tolerance itself included") {
    ik::PoseError e = ik::PoseError::Zero();
    CHECK(ik::within(e, 1e-5));
    e[2] = 1e-5;
    CHECK(ik::within(e, 1e-5));
    e[2] = -1e-5;
    CHECK(ik::within(e, 1e-5));
    for (int i = 0; i < 6; ++i) {
        CAPTURE(i);
        ik::PoseError one = ik::PoseError::Zero();
        one[i] = -1.01e-5;
        CHECK_FALSE(ik::within(one, 1e-5));
        one[i] = 1.01e-5;
        CHECK_FALSE(ik::within(one, 1e-5));
    }
    e.setConstant(std::nan(""));
    CHECK_FALSE(ik::within(e, 1e-5));
}

TEST_CASE("roll_pitch_yaw is Rz(yaw) Ry(pitch) Rx(roll), the angles lbrm fk prints") {
    CHECK((ik::roll_pitch_yaw(0.6, 0, 0) - Rx(0.6)).norm() < 1e-15);
    CHECK((ik::roll_pitch_yaw(0, 0.6, 0) - Ry(0.6)).norm() < 1e-15);
    CHECK((ik::roll_pitch_yaw(0, 0, 0.6) - Rz(0.6)).norm() < 1e-15);
    // the order matters: roll about x first (in frame_a), then pitch about y, then yaw about z
    const Eigen::Matrix3d R = ik::roll_pitch_yaw(0.3, -0.5, 1.2);
    CHECK((R - Rz(1.2) * Ry(-0.5) * Rx(0.3)).norm() < 1e-15);
    CHECK((R - Rx(0.3) * Ry(-0.5) * Rz(1.2)).norm() > 0.1);
    // a point on the x axis: roll leaves it, pitch -0.5 lifts it (z = sin 0.5), yaw turns it
    const Eigen::Vector3d x = R * Eigen::Vector3d::UnitX();
    CHECK(x.z() == doctest::Approx(std::sin(0.5)).epsilon(1e-14));
    CHECK(std::atan2(x.y(), x.x()) == doctest::Approx(1.2).epsilon(1e-14));
    // round trip through lbrm fk's extraction, pitch inside (-pi/2, pi/2)
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-3.1, 3.1), pitch(-1.5, 1.5);
    for (int k = 0; k < 200; ++k) {
        const Eigen::Vector3d a(angle(rng), pitch(rng), angle(rng));
        const Eigen::Matrix3d M = ik::roll_pitch_yaw(a[0], a[1], a[2]);
        CHECK((M * M.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
        CHECK(M.determinant() == doctest::Approx(1).epsilon(1e-14));
        CHECK((fk_angles(M) - a).norm() < 1e-12);
    }
}
