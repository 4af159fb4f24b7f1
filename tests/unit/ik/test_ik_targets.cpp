// The benchmark's target sets (runtime/ik/ik_targets): the documented draws, bit for bit and
// repeatable; every joint within its limits; the singular set's zeroed elbow; the unreachable
// set at exactly `distance` from the shoulder; and the refusals.
#include "runtime/ik/ik_targets.hpp"
#include "tests/unit/ik/ik_support.hpp"

#include <doctest/doctest.h>

#include <random>

using namespace lbrm;
using ik_test::four_joint_arm;

namespace {

bool same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return a.matrix() == b.matrix();
}

std::vector<ik::Target> draw(const robot::RobotDescription& robot, ik::TargetOptions o) {
    std::string error;
    std::optional<std::vector<ik::Target>> t = ik::make_targets(robot, o, error);
    REQUIRE_MESSAGE(t, error);
    REQUIRE(t->size() == static_cast<std::size_t>(o.count));
    return *t;
}

std::string refusal(const robot::RobotDescription& robot, ik::TargetOptions o) {
    std::string error;
    std::optional<std::vector<ik::Target>> t = ik::make_targets(robot, o, error);
    CHECK_FALSE(t);
    CHECK_FALSE(error.empty());
    return error;
}

}  // namespace

TEST_CASE("random set: the documented draws, the same for the same seed, within the limits") {
    const robot::RobotDescription robot = four_joint_arm();
    ik::TargetOptions o;
    o.count = 50;
    o.seed = 42;
    std::vector<ik::Target> a = draw(robot, o), b = draw(robot, o);
    // rng = mt19937_64(seed); u = (rng() >> 11) * 2^-53; q_j = lower_j + u (upper_j - lower_j)
    std::mt19937_64 rng(42);
    for (std::size_t i = 0; i < a.size(); ++i) {
        CAPTURE(i);
        for (std::size_t j = 0; j < robot.dof(); ++j) {
            const auto& l = robot.joints[j].limits;
            const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
            CHECK(a[i].q[static_cast<Eigen::Index>(j)] == *l.q_min + u * (*l.q_max - *l.q_min));
        }
        CHECK(a[i].q == b[i].q);
        CHECK(same_pose(a[i].pose, b[i].pose));
        CHECK(ik_test::within_limits(robot, a[i].q));
        const std::vector<Eigen::Isometry3d> frames = robot::frames(robot, a[i].q);
        CHECK(same_pose(a[i].pose, robot::forward_kinematics(robot, a[i].q)));
        CHECK(a[i].shoulder == frames[1].translation());
    }
    // another seed, other draws
    o.seed = 43;
    std::vector<ik::Target> c = draw(robot, o);
    CHECK(c[0].q != a[0].q);
    // a shorter set is the start of the longer one
    o.seed = 42;
    o.count = 3;
    std::vector<ik::Target> d = draw(robot, o);
    for (std::size_t i = 0; i < d.size(); ++i) CHECK(d[i].q == a[i].q);
    o.count = 0;
    std::string error;
    auto none = ik::make_targets(robot, o, error);
    REQUIRE(none);
    CHECK(none->empty());
}

TEST_CASE("singular set: the same draws with the elbow at 0") {
    const robot::RobotDescription robot = four_joint_arm();
    ik::TargetOptions o;
    o.count = 20;
    o.seed = 5;
    std::vector<ik::Target> random = draw(robot, o);
    o.set = ik::TargetSet::Singular;  // elbow 4 by default
    std::vector<ik::Target> singular = draw(robot, o);
    for (std::size_t i = 0; i < singular.size(); ++i) {
        CAPTURE(i);
        CHECK(singular[i].q[3] == 0.0);
        CHECK(singular[i].q.head(3) == random[i].q.head(3));
        CHECK(same_pose(singular[i].pose, robot::forward_kinematics(robot, singular[i].q)));
    }
    o.elbow = 2;
    singular = draw(robot, o);
    for (std::size_t i = 0; i < singular.size(); ++i) {
        CHECK(singular[i].q[1] == 0.0);
        CHECK(singular[i].q[3] == random[i].q[3]);
        CHECK(ik_test::within_limits(robot, singular[i].q));
    }
}

TEST_CASE("unreachable set: the random poses moved to exactly `distance` from the shoulder") {
    const robot::RobotDescription robot = four_joint_arm();
    ik::TargetOptions o;
    o.count = 30;
    o.seed = 9;
    std::vector<ik::Target> random = draw(robot, o);
    o.set = ik::TargetSet::Unreachable;
    o.distance = 2.5;
    std::vector<ik::Target> far = draw(robot, o);
    const double reach = ik::reach_from_shoulder(robot);
    for (std::size_t i = 0; i < far.size(); ++i) {
        CAPTURE(i);
        const Eigen::Vector3d arm = far[i].pose.translation() - far[i].shoulder;
        CHECK(arm.norm() == doctest::Approx(2.5).epsilon(1e-14));
        CHECK(arm.norm() > reach);
        // along shoulder -> the drawn flange, orientation kept
        const Eigen::Vector3d drawn = random[i].pose.translation() - random[i].shoulder;
        CHECK(arm.normalized().dot(drawn.normalized()) == doctest::Approx(1).epsilon(1e-14));
        CHECK(far[i].pose.linear() == random[i].pose.linear());
        CHECK(far[i].q == random[i].q);
        CHECK(far[i].shoulder == random[i].shoulder);
    }
}

TEST_CASE("reach_from_shoulder bounds every flange's distance from the shoulder") {
    const robot::RobotDescription robot = four_joint_arm();
    // joint 2's origin to joint 3's (0.4), to joint 4's (0.35), to the flange (0.1)
    CHECK(ik::reach_from_shoulder(robot) == doctest::Approx(0.85).epsilon(1e-15));
    ik::TargetOptions o;
    o.count = 200;
    for (const ik::Target& t : draw(robot, o))
        CHECK((t.pose.translation() - t.shoulder).norm() <= ik::reach_from_shoulder(robot) + 1e-12);
    // at q = 0 the links of 0.4 and 0.35 m line up, and the flange's 0.1 m runs along joint
    // 4's axis, which points back (two quarter turns about x): 0.65 m, below the bound, which
    // is a sum of lengths
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
    std::vector<Eigen::Isometry3d> f = robot::frames(robot, q);
    CHECK((f.back().translation() - f[1].translation()).norm() ==
          doctest::Approx(0.65).epsilon(1e-14));
    Eigen::VectorXd mid = ik::mid_limits(robot);
    CHECK(mid[0] == 0);
    CHECK(mid[1] == 0.25);
    CHECK(mid[2] == 0);
    CHECK(mid[3] == 0);
}

TEST_CASE("target sets that cannot be drawn: no limits, no such elbow, 0 outside the elbow's limits") {
    robot::RobotDescription robot = four_joint_arm();
    ik::TargetOptions o;
    o.count = 3;
    robot.joints[2].limits.q_max.reset();
    CHECK(ik_test::contains(refusal(robot, o), "`j3`"));
    robot = four_joint_arm();
    robot.joints[0].limits.q_min.reset();
    CHECK(ik_test::contains(refusal(robot, o), "`j1`"));
    robot = four_joint_arm();
    o.set = ik::TargetSet::Singular;
    o.elbow = 0;
    CHECK(ik_test::contains(refusal(robot, o), "joint 0"));
    o.elbow = 5;
    CHECK(ik_test::contains(refusal(robot, o), "joint 5"));
    o.elbow = -1;
    refusal(robot, o);
    robot.joints[1].limits.q_min = 0.2;  // 0 is outside j2's range
    o.elbow = 2;
    CHECK(ik_test::contains(refusal(robot, o), "outside its limits"));
    o.elbow = 4;  // the other joints are fine
    draw(robot, o);
    // the unreachable set needs a shoulder
    robot::RobotDescription one;
    one.joints.push_back(ik_test::joint("only", {0, 0, 1}, Eigen::Matrix3d::Identity(), -1, 1));
    o.set = ik::TargetSet::Unreachable;
    refusal(one, o);
    o.set = ik::TargetSet::Random;
    draw(one, o);
}

TEST_CASE("the iiwa's target sets: within its limits, q4 = 0 in the singular set") {
    ik_test::Workspace ws;
    const robot::RobotDescription iiwa = ws.robot("examples/robots/iiwa14.lbr");
    REQUIRE(iiwa.dof() == 7);
    for (const robot::Joint& j : iiwa.joints) {
        REQUIRE(j.limits.q_min);
        REQUIRE(j.limits.q_max);
    }
    CHECK(*iiwa.joints[3].limits.q_max == doctest::Approx(2.0942));
    ik::TargetOptions o;
    o.count = 100;
    o.set = ik::TargetSet::Singular;
    for (const ik::Target& t : draw(iiwa, o)) {
        CHECK(t.q[3] == 0.0);
        CHECK(ik_test::within_limits(iiwa, t.q));
        // q4 = 0 lines up the upper and lower arm: the wrist centre is 0.42 + 0.4 m from the
        // shoulder whatever the other joints are
        const std::vector<Eigen::Isometry3d> f = robot::frames(iiwa, t.q);
        CHECK((f[5].translation() - t.shoulder).norm() == doctest::Approx(0.82).epsilon(1e-6));
    }
}

TEST_CASE("unreachable_bound: no configuration of the iiwa gets closer, and it is the shoulder circle's distance") {
    ik_test::Workspace ws;
    const robot::RobotDescription robot = ws.robot("examples/robots/iiwa14.lbr");
    std::mt19937_64 rng(7);
    auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    const Eigen::Vector3d target(1.1, -0.9, 1.4);
    const double bound = ik::unreachable_bound(robot, target);
    for (int k = 0; k < 3000; ++k) {
        Eigen::VectorXd q(7);
        for (int j = 0; j < 7; ++j) {
            const auto& l = robot.joints[static_cast<std::size_t>(j)].limits;
            q[j] = *l.q_min + unit() * (*l.q_max - *l.q_min);
        }
        CHECK((robot::forward_kinematics(robot, q).translation() - target).norm() >= bound);
    }
    // the shoulder's circle: at the q1 that turns joint 2's origin towards the target, the bound
    // is that origin's distance less the reach (checked by a fine scan of q1)
    double closest = INFINITY;
    for (int k = 0; k <= 200000; ++k) {
        Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
        q[0] = -M_PI + 2 * M_PI * k / 200000.0;
        closest = std::min(closest, (robot::frames(robot, q)[1].translation() - target).norm());
    }
    CHECK(bound == doctest::Approx(closest - ik::reach_from_shoulder(robot)).epsilon(1e-9));
}
