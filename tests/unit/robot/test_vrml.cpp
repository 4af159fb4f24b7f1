// The VRML97 export read back: its Transform chain composed from frame_a reproduces frames()
// (axis-angle with 17 digits) for random robots and joint values, the braces pair up, and with
// a motion there is one clock, one interpolator per joint with normalized keys and as many key
// values, and two ROUTEs per joint that name DEF'd nodes.
#include "runtime/robot/vrml_export.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/unit/robot/random_robot.hpp"
#include "tests/unit/temp_dir.hpp"

using namespace lbrm::robot;
using lbrm::robot::test::random_q;

namespace {
/// Quoted names and half turns: the VRML writer's hard cases.
RobotDescription random_robot(std::mt19937& rng) {
    return lbrm::robot::test::random_robot(rng, "a \"quoted\" robot", true);
}
}  // namespace

namespace {

std::vector<double> numbers(const std::string& text) {
    std::vector<double> out;
    std::istringstream in(text);
    std::string word;
    while (in >> word) {
        while (!word.empty() && word.back() == ',') word.pop_back();
        if (!word.empty()) out.push_back(std::stod(word));
    }
    return out;
}

/// DEF name -> the Transform's translation and rotation, as written.
std::map<std::string, Eigen::Isometry3d> transforms(const std::string& wrl) {
    std::map<std::string, Eigen::Isometry3d> out;
    std::regex def(R"(DEF (\w+) Transform \{\n\s*translation ([^\n]*)\n\s*rotation ([^\n]*)\n)");
    for (auto it = std::sregex_iterator(wrl.begin(), wrl.end(), def); it != std::sregex_iterator();
         ++it) {
        std::vector<double> t = numbers((*it)[2]), r = numbers((*it)[3]);
        REQUIRE(t.size() == 3);
        REQUIRE(r.size() == 4);
        Eigen::Vector3d axis(r[0], r[1], r[2]);
        CHECK(std::abs(axis.norm() - 1) < 1e-15);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
        T.linear() = Eigen::AngleAxisd(r[3], axis.normalized()).toRotationMatrix();
        CHECK(out.emplace((*it)[1], T).second);  // DEF names are unique
    }
    return out;
}

std::size_t count(const std::string& text, const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
        ++n;
    return n;
}

double distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

/// The text between `[` after `field` in the node `def` and its `]`.
std::string field_of(const std::string& wrl, const std::string& def, const std::string& field) {
    std::size_t at = wrl.find("DEF " + def + " ");
    REQUIRE(at != std::string::npos);
    at = wrl.find(field + " [", at);
    REQUIRE(at != std::string::npos);
    at += field.size() + 2;
    return wrl.substr(at, wrl.find(']', at) - at);
}

}  // namespace

TEST_CASE("vrml: the Transform chain reproduces frames() to 1e-9") {
    std::mt19937 rng(97);
    for (int trial = 0; trial < 60; ++trial) {
        RobotDescription robot = random_robot(rng);
        Eigen::VectorXd q = random_q(rng, robot.dof());
        std::string error;
        auto wrl = write_vrml(robot, q, std::nullopt, error);
        REQUIRE_MESSAGE(wrl, error);
        CHECK(wrl->rfind("#VRML V2.0 utf8\n", 0) == 0);
        auto T = transforms(*wrl);
        const auto expected = frames(robot, q);
        Eigen::Isometry3d pose = T.at("frame_a") * T.at("base");
        double worst = 0;
        for (std::size_t i = 0; i < robot.dof(); ++i) {
            pose = pose * T.at("joint" + std::to_string(i + 1));
            worst = std::max(worst, distance(pose, expected[i]));
            pose = pose * T.at("joint" + std::to_string(i + 1) + "_link");
        }
        worst = std::max(worst, distance(pose, expected.back()));
        CHECK(worst < 1e-9);
        CHECK(count(*wrl, "{") == count(*wrl, "}"));
        CHECK(count(*wrl, "[") == count(*wrl, "]"));
        CHECK(count(*wrl, "Interpolator") == 0);
        CHECK(count(*wrl, "ROUTE") == 0);
        // a shape's Transform: its frame's pose times its own (a Cylinder turned from y to z)
        for (const Shape& s : robot_shapes(robot)) {
            Eigen::Matrix3d R = T.at(s.name).linear();
            if (s.kind == ShapeKind::Cylinder)
                R = R * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
            CHECK((R - s.transform.linear()).cwiseAbs().maxCoeff() < 1e-12);
            CHECK((T.at(s.name).translation() - s.transform.translation()).norm() < 1e-15);
        }
    }
}

TEST_CASE("vrml: the nesting puts each node inside the one before it in the chain") {
    RobotDescription robot;
    Joint a, b;
    a.r = Eigen::Vector3d(0, 0, 0.4);
    b.r = Eigen::Vector3d(0.2, 0, 0);
    robot.joints = {a, b};
    std::string error;
    auto wrl = write_vrml(robot, Eigen::Vector2d(0.1, 0.2), std::nullopt, error);
    REQUIRE(wrl);
    // depth of each DEF: the count of open braces and brackets before it
    auto depth = [&](const std::string& def) {
        std::size_t at = wrl->find("DEF " + def + " ");
        REQUIRE(at != std::string::npos);
        int d = 0;
        for (std::size_t k = 0; k < at; ++k) {
            char c = (*wrl)[k];
            d += c == '{' || c == '[' ? 1 : c == '}' || c == ']' ? -1 : 0;
        }
        return d;
    };
    CHECK(depth("base") == depth("frame_a") + 2);
    CHECK(depth("joint1") == depth("base") + 2);
    CHECK(depth("joint1_link") == depth("joint1") + 2);
    CHECK(depth("link1") == depth("joint1") + 2);
    CHECK(depth("joint2") == depth("joint1_link") + 2);
    CHECK(depth("flange") == depth("joint2_link") + 2);
}

TEST_CASE("vrml: a motion makes a clock, an interpolator per joint and its ROUTEs") {
    std::mt19937 rng(4);
    for (int trial = 0; trial < 10; ++trial) {
        RobotDescription robot = random_robot(rng);
        const std::size_t n = robot.dof();
        Motion motion;
        for (int k = 0; k < 25; ++k) {
            motion.times.push_back(-1.0 + 0.1 * k);
            motion.q.push_back(random_q(rng, n));
            if (k == 9) {  // an event: both rows stay, the key repeats
                motion.times.push_back(motion.times.back());
                motion.q.push_back(random_q(rng, n));
            }
        }
        std::string error;
        auto wrl = write_vrml(robot, motion.q.front(), motion, error);
        REQUIRE_MESSAGE(wrl, error);
        CHECK(count(*wrl, "TimeSensor") == 1);
        CHECK(wrl->find("DEF clock TimeSensor { cycleInterval 2.4") != std::string::npos);
        CHECK(count(*wrl, "Interpolator {") == n);
        CHECK(count(*wrl, "\nROUTE ") == 2 * n);
        CHECK(count(*wrl, "{") == count(*wrl, "}"));
        CHECK(count(*wrl, "[") == count(*wrl, "]"));
        auto T = transforms(*wrl);
        for (std::size_t i = 0; i < n; ++i) {
            const std::string joint = "joint" + std::to_string(i + 1), path = joint + "_path";
            const bool revolute = robot.joints[i].type == JointType::Revolute;
            CHECK(wrl->find("DEF " + path +
                            (revolute ? " OrientationInterpolator {"
                                      : " PositionInterpolator {")) != std::string::npos);
            CHECK(wrl->find("ROUTE clock.fraction_changed TO " + path + ".set_fraction\n") !=
                  std::string::npos);
            CHECK(wrl->find("ROUTE " + path + ".value_changed TO " + joint +
                            (revolute ? ".set_rotation\n" : ".set_translation\n")) !=
                  std::string::npos);
            CHECK(T.count(joint) == 1);
            std::vector<double> keys = numbers(field_of(*wrl, path, "key"));
            std::vector<double> values = numbers(field_of(*wrl, path, "keyValue"));
            REQUIRE(keys.size() == motion.times.size());
            REQUIRE(values.size() == keys.size() * (revolute ? 4 : 3));
            CHECK(keys.front() == 0);
            CHECK(keys.back() == 1);
            for (std::size_t k = 1; k < keys.size(); ++k) CHECK(keys[k] >= keys[k - 1]);
            CHECK(keys[10] == keys[9]);
            for (std::size_t k = 0; k < keys.size(); ++k) {
                double qi = motion.q[k][static_cast<Eigen::Index>(i)];
                Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
                if (revolute)
                    M.linear() = Eigen::AngleAxisd(values[4 * k + 3],
                                                   Eigen::Vector3d(values[4 * k], values[4 * k + 1],
                                                                   values[4 * k + 2]))
                                     .toRotationMatrix();
                else
                    M.translation() =
                        Eigen::Vector3d(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
                CHECK(distance(M, joint_motion(robot.joints[i], qi)) < 1e-15);
            }
        }
    }
}

TEST_CASE("vrml: bad input is refused with a message and the file is written") {
    std::mt19937 rng(2);
    RobotDescription robot = random_robot(rng);
    Eigen::VectorXd q = random_q(rng, robot.dof());
    std::string error;
    Motion one{{0.5}, {q}};
    CHECK(!write_vrml(robot, q, one, error));
    CHECK(error.find("two distinct times") != std::string::npos);
    CHECK(!write_vrml(robot, Eigen::VectorXd(0), std::nullopt, error));
    CHECK(error.find("joint values") != std::string::npos);
    lbrm::test::TempDir dir("vrml_test");
    CHECK(!save_vrml(dir.file("missing/robot.wrl"), robot, q, std::nullopt, error));
    CHECK(error.find("cannot write") != std::string::npos);
    REQUIRE(save_vrml(dir.file("robot.wrl"), robot, q, std::nullopt, error));
    CHECK(std::filesystem::file_size(dir.file("robot.wrl")) ==
          write_vrml(robot, q, std::nullopt, error)->size());
}
