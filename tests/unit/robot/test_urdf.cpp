// URDF import and export and the lbr model writer: the axis handling (the joint frame turned
// onto the URDF axis, checked against the URDF's own meaning of an axis), fixed joints merged
// into the body before them (mass properties computed by hand), round trips
// description -> URDF -> description for random robots (forward kinematics of the flange and
// every joint frame to 1e-12, mass properties to 1e-12), limits, and each refusal with its
// diagnostic code.
#include "runtime/robot/lbr_writer.hpp"
#include "runtime/robot/urdf_export.hpp"
#include "runtime/robot/urdf_import.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "tests/unit/robot/random_robot.hpp"
#include "tests/unit/temp_dir.hpp"

using namespace lbrm::robot;
using lbrm::robot::test::random_rotation;

namespace {

constexpr double pi = 3.14159265358979323846;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

/// A URDF around the given joints and links (inner XML).
std::string urdf(const std::string& body) {
    return "<?xml version=\"1.0\"?>\n<robot name=\"test_bot\">\n" + body + "</robot>\n";
}

/// One movable joint `j1` from `base` to `tip` with the given type, axis and origin.
std::string one_joint(const std::string& type, const std::string& axis,
                      const std::string& xyz = "0.1 0.2 0.3",
                      const std::string& rpy = "0.4 -0.5 0.6") {
    return urdf("<link name=\"base\"/><link name=\"tip\"/>\n"
                "<joint name=\"j1\" type=\"" + type + "\"><parent link=\"base\"/>"
                "<child link=\"tip\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>"
                "<axis xyz=\"" + axis + "\"/>"
                "<limit lower=\"-1\" upper=\"2\" effort=\"30\" velocity=\"1.5\"/></joint>\n");
}

ImportResult import_text(const std::string& xml, const ImportOptions& opts = {}) {
    return read_urdf_text(xml, "test.urdf", opts);
}

Eigen::Matrix3d rpy_matrix(double roll, double pitch, double yaw) {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}


/// A random valid robot: rotations anywhere (also exactly at pitch 90 degrees now and then),
/// positive-definite inertias, limits on some joints only.
RobotDescription random_robot(std::mt19937& rng, std::size_t n) {
    std::uniform_real_distribution<double> u(-0.5, 0.5), pos(0.1, 3.0);
    RobotDescription d;
    d.name = "random_bot";
    d.r_base = Eigen::Vector3d(u(rng), u(rng), u(rng));
    d.R_base = random_rotation(rng);
    for (std::size_t i = 0; i < n; ++i) {
        Joint j;
        j.name = "axis_" + std::to_string(i + 1);
        j.type = i == 2 ? JointType::Prismatic : JointType::Revolute;
        j.r = Eigen::Vector3d(u(rng), u(rng), u(rng));
        j.R = i == 1 ? rpy_matrix(0.3, pi / 2, -1.1) : random_rotation(rng);
        j.mass = pos(rng);
        j.r_cm = Eigen::Vector3d(u(rng), u(rng), u(rng));
        Eigen::Matrix3d Q = random_rotation(rng);
        j.inertia = Q * Eigen::Vector3d(pos(rng), pos(rng), pos(rng)).asDiagonal() * Q.transpose();
        j.inertia = (j.inertia + j.inertia.transpose()) / 2;
        if (i % 2 == 0 || j.type == JointType::Prismatic) {
            j.limits.q_min = -pos(rng);
            j.limits.q_max = pos(rng);
        }
        if (i != 3) j.limits.speed = pos(rng);
        if (i != 4) j.limits.effort = 10 * pos(rng);
        d.joints.push_back(j);
    }
    return d;
}

}  // namespace

TEST_CASE("urdf: rotation_from_z takes e_z to the axis by the minimal rotation") {
    CHECK(max_abs(rotation_from_z(Eigen::Vector3d::UnitZ()) - Eigen::Matrix3d::Identity()) == 0);
    Eigen::Matrix3d half_turn_x = Eigen::Vector3d(1, -1, -1).asDiagonal();
    CHECK(max_abs(rotation_from_z(-Eigen::Vector3d::UnitZ()) - half_turn_x) == 0);
    Eigen::Matrix3d quarter_turn_y;  // +90 degrees about y takes z to x
    quarter_turn_y << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    CHECK(max_abs(rotation_from_z(Eigen::Vector3d::UnitX()) - quarter_turn_y) < 1e-16);
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    for (int k = 0; k < 200; ++k) {
        Eigen::Vector3d a(g(rng), g(rng), g(rng));
        if (k % 4 == 0) a = Eigen::Vector3d(1e-9 * g(rng), 1e-9 * g(rng), -1);  // near -z
        a.normalize();
        Eigen::Matrix3d A = rotation_from_z(a);
        CHECK(max_abs(A.transpose() * A - Eigen::Matrix3d::Identity()) < 1e-15);
        CHECK(A.determinant() == doctest::Approx(1).epsilon(1e-15));
        CHECK(max_abs(A.col(2) - a) < 1e-16);
        // minimal: the rotation axis is perpendicular to both e_z and a
        Eigen::AngleAxisd aa(A);
        if (aa.angle() > 1e-6) CHECK(std::abs(aa.axis().z()) < 1e-9);
    }
}

TEST_CASE("urdf: a joint about any axis moves its child as the URDF says") {
    // URDF: child frame = origin * (rotation by q about the axis, in the joint frame)
    for (const char* axis : {"0 0 1", "0 0 -1", "1 0 0", "0 -1 0", "0.3 -0.5 0.8", "-2 1 -0.5"}) {
        CAPTURE(axis);
        ImportResult r = import_text(one_joint("revolute", axis));
        REQUIRE(r.robot);
        std::istringstream in(axis);
        Eigen::Vector3d a;
        in >> a.x() >> a.y() >> a.z();
        a.normalize();
        Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
        origin.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
        origin.linear() = rpy_matrix(0.4, -0.5, 0.6);
        for (double q : {0.0, 0.7, -2.5}) {
            Eigen::Isometry3d expected = origin * Eigen::AngleAxisd(q, a);
            Eigen::Isometry3d got = forward_kinematics(*r.robot, Eigen::VectorXd::Constant(1, q));
            CHECK(max_abs(got.matrix() - expected.matrix()) < 1e-15);
            // the joint frame turns about its own z: its z axis is the URDF axis
            Eigen::Isometry3d joint_frame = frames(*r.robot, Eigen::VectorXd::Constant(1, q))[0];
            CHECK(max_abs(joint_frame.linear().col(2) - origin.linear() * a) < 1e-15);
        }
    }
    // prismatic: child = origin * translation q * axis
    ImportResult p = import_text(one_joint("prismatic", "0 3 -4"));
    REQUIRE(p.robot);
    CHECK(p.robot->joints[0].type == JointType::Prismatic);
    Eigen::Isometry3d got = forward_kinematics(*p.robot, Eigen::VectorXd::Constant(1, 0.5));
    Eigen::Vector3d expected =
        Eigen::Vector3d(0.1, 0.2, 0.3) + rpy_matrix(0.4, -0.5, 0.6) * Eigen::Vector3d(0, 0.3, -0.4);
    CHECK(max_abs(got.translation() - expected) < 1e-15);
}

TEST_CASE("urdf: limits of revolute, continuous and prismatic joints") {
    ImportResult r = import_text(one_joint("revolute", "0 0 1"));
    REQUIRE(r.robot);
    const JointLimits& l = r.robot->joints[0].limits;
    CHECK(r.robot->joints[0].name == "j1");
    CHECK(r.robot->name == "test_bot");
    CHECK(l.q_min == -1.0);
    CHECK(l.q_max == 2.0);
    CHECK(l.speed == 1.5);
    CHECK(l.effort == 30.0);
    ImportResult c = import_text(one_joint("continuous", "0 0 1"));
    REQUIRE(c.robot);
    CHECK_FALSE(c.robot->joints[0].limits.q_min);
    CHECK_FALSE(c.robot->joints[0].limits.q_max);
    CHECK(c.robot->joints[0].limits.speed == 1.5);
    // URDF requires effort and velocity; 0 is what files write when they have none
    ImportResult z = import_text(urdf(
        "<link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent "
        "link=\"a\"/><child link=\"b\"/><limit lower=\"-1\" upper=\"1\" effort=\"0\" "
        "velocity=\"0\"/></joint>"));
    REQUIRE(z.robot);
    CHECK_FALSE(z.robot->joints[0].limits.speed);
    CHECK_FALSE(z.robot->joints[0].limits.effort);
    // no <axis>: URDF's default is x
    CHECK(max_abs(base_transform(*z.robot).linear().col(2) - Eigen::Vector3d::UnitX()) < 1e-16);
}

TEST_CASE("urdf: fixed joints merge their links into the body before them") {
    // joint j1 about x; link1: 2 kg at its origin, inertia 1 1 1; a fixed joint 1 m along x,
    // turned 90 degrees about z, carries link2: 2 kg at (1, 0, 0) of link2 = (1, 1, 0) of link1,
    // inertia diag(1, 2, 3) in link2's axes = diag(2, 1, 3) in link1's. By hand, in link1's
    // frame: mass 4, center (0.5, 0.5, 0); each part is 0.5 m from it along +-(1, 1, 0)/sqrt(2):
    // parallel axis terms 2 * (0.5 I - d d^T) = [[0.5, -0.5, 0], [-0.5, 0.5, 0], [0, 0, 1]] each.
    const std::string text = urdf(
        "<link name=\"base\"/>"
        "<link name=\"link1\"><inertial><origin xyz=\"0 0 0\"/><mass value=\"2\"/>"
        "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        "<link name=\"link2\"><inertial><origin xyz=\"1 0 0\" rpy=\"0 0 0\"/><mass value=\"2\"/>"
        "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>"
        "<joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child link=\"link1\"/>"
        "<origin xyz=\"0 0 0.5\"/><axis xyz=\"1 0 0\"/></joint>"
        "<joint name=\"weld\" type=\"fixed\"><parent link=\"link1\"/><child link=\"link2\"/>"
        "<origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>");
    ImportResult r = import_text(text);
    REQUIRE(r.robot);
    REQUIRE(r.robot->dof() == 1);
    const Joint& j = r.robot->joints[0];
    Eigen::Matrix3d inertia_link1;
    inertia_link1 << 4, -1, 0, -1, 3, 0, 0, 0, 6;
    // the body's frame is joint j1's output frame: link1's frame turned by A (e_z onto x)
    Eigen::Matrix3d A;
    A << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    CHECK(j.mass == 4);
    CHECK(max_abs(j.r_cm - A.transpose() * Eigen::Vector3d(0.5, 0.5, 0)) < 1e-15);
    CHECK(max_abs(j.inertia - A.transpose() * inertia_link1 * A) < 1e-15);
    // the flange is link2's frame, the leaf
    Eigen::Isometry3d flange = forward_kinematics(*r.robot, Eigen::VectorXd::Zero(1));
    CHECK(max_abs(flange.translation() - Eigen::Vector3d(1, 0, 0.5)) < 1e-15);
    CHECK(max_abs(flange.linear() - rpy_matrix(0, 0, pi / 2)) < 1e-15);
    CHECK(r.warnings.empty());
}

TEST_CASE("urdf: links before the first movable joint stay with frame_a") {
    ImportResult r = import_text(urdf(
        "<link name=\"world\"/><link name=\"plate\"><inertial><mass value=\"5\"/><inertia "
        "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        "<link name=\"arm\"/>"
        "<joint name=\"mount\" type=\"fixed\"><parent link=\"world\"/><child link=\"plate\"/>"
        "<origin xyz=\"0 0 1\" rpy=\"0 0 0.5\"/></joint>"
        "<joint name=\"j1\" type=\"revolute\"><parent link=\"plate\"/><child link=\"arm\"/>"
        "<origin xyz=\"0.2 0 0\"/><axis xyz=\"0 0 1\"/>"
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"));
    REQUIRE(r.robot);
    CHECK(max_abs(r.robot->r_base -
                  (Eigen::Vector3d(0, 0, 1) + rpy_matrix(0, 0, 0.5) * Eigen::Vector3d(0.2, 0, 0))) <
          1e-15);
    CHECK(r.robot->joints[0].mass == 0);  // the plate's 5 kg do not move
    REQUIRE(r.warnings.size() == 1);
    CHECK(r.warnings[0].find("mass 0") != std::string::npos);
    CHECK(std::string(urdf_massless_code) == "L074");
}

TEST_CASE("urdf: round trip description -> URDF -> description") {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> uq(-3, 3);
    for (int robot_index = 0; robot_index < 20; ++robot_index) {
        RobotDescription d = random_robot(rng, 2 + robot_index % 6);
        REQUIRE(check(d) == "");
        const std::string text = write_urdf(d);
        ImportResult r = import_text(text, {"base_link", "flange"});
        INFO(text);
        REQUIRE(r.robot);
        const RobotDescription& e = *r.robot;
        REQUIRE(e.dof() == d.dof());
        for (int k = 0; k < 20; ++k) {
            Eigen::VectorXd q(d.dof());
            for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = uq(rng);
            std::vector<Eigen::Isometry3d> fd = frames(d, q), fe = frames(e, q);
            for (std::size_t i = 0; i < fd.size(); ++i)
                CHECK(max_abs(fd[i].matrix() - fe[i].matrix()) < 1e-12);
        }
        for (std::size_t i = 0; i < d.dof(); ++i) {
            const Joint &a = d.joints[i], &b = e.joints[i];
            CHECK(a.name == b.name);
            CHECK(a.type == b.type);
            CHECK(b.mass == doctest::Approx(a.mass).epsilon(1e-15));
            CHECK(max_abs(a.r_cm - b.r_cm) < 1e-15);
            CHECK(max_abs(a.inertia - b.inertia) < 1e-12);
            CHECK(a.limits.q_min == b.limits.q_min);
            CHECK(a.limits.q_max == b.limits.q_max);
            CHECK(a.limits.speed == b.limits.speed);
            CHECK(a.limits.effort == b.limits.effort);
        }
    }
}

TEST_CASE("urdf: round trip URDF -> description -> URDF -> description") {
    // an arbitrary-axis URDF: the second description's frames are the first's (A is identity
    // the second time), so every joint frame agrees, not only the flange
    const std::string text = urdf(
        "<link name=\"b\"/><link name=\"l1\"><inertial><origin xyz=\"0.1 0 0.2\" rpy=\"0.3 0.2 "
        "0.1\"/><mass value=\"1.5\"/><inertia ixx=\"0.1\" ixy=\"0.01\" ixz=\"0\" iyy=\"0.2\" "
        "iyz=\"0.02\" izz=\"0.3\"/></inertial></link><link name=\"l2\"><inertial><mass "
        "value=\"0.5\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" "
        "izz=\"0.02\"/></inertial></link><link name=\"tool\"/>"
        "<joint name=\"a\" type=\"revolute\"><parent link=\"b\"/><child link=\"l1\"/><origin "
        "xyz=\"0 0 0.3\" rpy=\"0 0 0\"/><axis xyz=\"0 -1 0\"/><limit lower=\"-2\" upper=\"2\" "
        "effort=\"100\" velocity=\"2\"/></joint>"
        "<joint name=\"c\" type=\"continuous\"><parent link=\"l1\"/><child link=\"l2\"/><origin "
        "xyz=\"0.4 0 0\" rpy=\"1.5707963267948966 0 0\"/><axis xyz=\"0.6 0 0.8\"/></joint>"
        "<joint name=\"t\" type=\"fixed\"><parent link=\"l2\"/><child link=\"tool\"/><origin "
        "xyz=\"0 0 0.1\"/></joint>");
    ImportResult first = import_text(text);
    REQUIRE(first.robot);
    ImportResult second = import_text(write_urdf(*first.robot), {"base_link", "flange"});
    REQUIRE(second.robot);
    Eigen::VectorXd q(2);
    q << 0.7, -1.9;
    std::vector<Eigen::Isometry3d> f1 = frames(*first.robot, q), f2 = frames(*second.robot, q);
    for (std::size_t i = 0; i < f1.size(); ++i) CHECK(max_abs(f1[i].matrix() - f2[i].matrix()) < 1e-12);
    CHECK_FALSE(second.robot->joints[1].limits.q_min);  // continuous stays continuous
    CHECK(second.robot->joints[0].limits.q_max == 2.0);
}

TEST_CASE("urdf: rpy_from_rotation reproduces rotations, also at pitch +-90 degrees") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-pi, pi);
    for (int k = 0; k < 500; ++k) {
        double pitch = k % 5 == 0 ? pi / 2 : k % 5 == 1 ? -pi / 2 : k % 5 == 2 ? pi / 2 - 1e-7 : u(rng) / 2;
        Eigen::Matrix3d R = rpy_matrix(u(rng), pitch, u(rng));
        Eigen::Vector3d rpy = rpy_from_rotation(R);
        CHECK(max_abs(rpy_matrix(rpy[0], rpy[1], rpy[2]) - R) < 2e-15);
    }
}

TEST_CASE("urdf: the exported URDF has the links, joints and visuals described") {
    std::mt19937 rng(5);
    RobotDescription d = random_robot(rng, 3);
    d.joints[1].limits.q_min.reset();
    const std::string text = write_urdf(d);
    CHECK(text.find("<link name=\"base_link\">") != std::string::npos);
    CHECK(text.find("<joint name=\"axis_1\" type=\"revolute\">") != std::string::npos);
    CHECK(text.find("<joint name=\"axis_2\" type=\"continuous\">") != std::string::npos);
    CHECK(text.find("<joint name=\"axis_3\" type=\"prismatic\">") != std::string::npos);
    CHECK(text.find("<joint name=\"flange_joint\" type=\"fixed\">") != std::string::npos);
    CHECK(text.find("<cylinder radius=") != std::string::npos);
    CHECK(text.find("<visual name=\"joint1_drive\">") != std::string::npos);
    CHECK(write_urdf(d, {false}).find("<visual") == std::string::npos);
}

TEST_CASE("urdf: refusals name the file and the element, with their codes") {
    auto fails = [](const ImportResult& r, const char* code, const std::string& part) {
        CHECK_FALSE(r.robot);
        CHECK(r.code == code);
        INFO(r.error);
        CHECK(r.error.find(part) != std::string::npos);
    };
    fails(import_text("<robot name=\"x\"><link name=\"a\"/><joint "), "L070", "test.urdf: not a URDF");
    fails(import_text("<model/>"), "L070", "test.urdf");
    fails(read_urdf("/nonexistent/robot.urdf", {}), "L070", "cannot read `/nonexistent/robot.urdf`");
    lbrm::test::TempDir dir("urdf");
    fails(read_urdf(dir.path.string(), {}), "L070", "it is a folder");
    fails(import_text(one_joint("floating", "0 0 1")), "L072", "unsupported: floating joint `j1`");
    fails(import_text(one_joint("planar", "0 0 1")), "L072", "unsupported: planar joint `j1`");
    fails(import_text(one_joint("revolute", "0 0 0")), "L072", "joint `j1` has the axis (0 0 0)");
    fails(import_text(one_joint("revolute", "0 0 1"), {"", "hand"}), "L071", "no link `hand`");
    fails(import_text(one_joint("revolute", "0 0 1"), {"tip", "base"}), "L071",
          "link `base` is not below link `tip`");
    fails(import_text(urdf("<link name=\"a\"/><link name=\"b\"/><joint name=\"w\" "
                           "type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>")),
          "L071", "no movable joint between link `a` and link `b`");
    const std::string tree = urdf(
        "<link name=\"a\"/><link name=\"b\"/><link name=\"finger1\"/><link name=\"finger2\"/>"
        "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint>"
        "<joint name=\"f1\" type=\"fixed\"><parent link=\"b\"/><child link=\"finger1\"/></joint>"
        "<joint name=\"f2\" type=\"fixed\"><parent link=\"b\"/><child link=\"finger2\"/></joint>");
    fails(import_text(tree), "L071", "branches into the leaves `finger1`, `finger2`");
    CHECK(import_text(tree, {"", "finger2"}).robot);
    CHECK(import_text(tree, {"", "b"}).robot);
}

TEST_CASE("urdf: the lbr model writer") {
    ImportResult r = import_text(one_joint("revolute", "1 0 0"));
    REQUIRE(r.robot);
    std::string error;
    std::optional<std::string> text = write_lbr_model(*r.robot, {"MyBot", "bot.urdf"}, error);
    REQUIRE(text);
    CHECK(text->find("model MyBot \"imported from bot.urdf\"\n") != std::string::npos);
    CHECK(text->find("end MyBot;\n") != std::string::npos);
    CHECK(text->find("Lbrm.Robots.Arms.SerialArm arm(n = n,") != std::string::npos);
    CHECK(text->find("fixStart = true, useAxisFlange = false") != std::string::npos);
    CHECK(text->find("connect(world.frame_b, arm.frame_a);") != std::string::npos);
    CHECK(text->find("1: j1: angle -1 .. 2, speed 1.5 rad/s, torque 30 N.m") != std::string::npos);
    CHECK(text->find("parameter Lbrm.Units.Angle q_max[n] = {\n    2  // 1: j1\n") != std::string::npos);
    // the base marker: origin * A with A taking z to x, written with the shortest round trip
    CHECK(text->find("r_base[3] = {0.1, 0.2, 0.3}") != std::string::npos);
    // the massless body is pointed out
    CHECK(text->find("have mass 0") != std::string::npos);

    ImportResult p = import_text(one_joint("prismatic", "0 0 1"));
    REQUIRE(p.robot);
    CHECK_FALSE(write_lbr_model(*p.robot, {"P", ""}, error));
    CHECK(error == "unsupported: prismatic joint `j1` (Lbrm.Robots.Arms.SerialArm has revolute "
                   "joints only)");
    CHECK(std::string(lbr_unsupported_code) == "L073");

    CHECK(model_identifier("kuka lbr-iiwa") == "kuka_lbr_iiwa");
    CHECK(model_identifier("7dof") == "R7dof");
    CHECK(model_identifier("") == "Robot");
}

TEST_CASE("urdf: a mimic joint on the chain is imported as an independent joint, with a warning") {
    ImportResult r = import_text(urdf(
        "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        "<link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        "<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
        "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
        "<joint name=\"j1\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint>"
        "<joint name=\"j2\" type=\"continuous\"><parent link=\"b\"/><child link=\"c\"/>"
        "<mimic joint=\"j1\" multiplier=\"2\"/></joint>"));
    REQUIRE(r.robot);
    CHECK(r.robot->dof() == 2);
    REQUIRE(r.warnings.size() == 1);
    CHECK(r.warnings[0] == "test.urdf: mimic joints `j2` (of `j1`) are imported as independent "
                           "joints");
}
