// The robot commands at the command line (fk, export, parts, assemble): their refusals, each
// with its code, and the assembly checks with the parts they name.
#include "runtime/cli/cli.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/robot/assembly.hpp"
#include "tests/unit/cli/cli_run.hpp"
#include "tests/unit/temp_dir.hpp"

#include <doctest/doctest.h>

#include <sstream>

using namespace lbrm;
using namespace lbrm::cli;

namespace {

using lbrm::cli::test::contains;
using lbrm::cli::test::Run;
using lbrm::cli::test::run;

const char* two_arms = R"lbr(model TwoArms
  inner Lbrm.Mechanics.World world;
  Lbrm.Robots.Arms.SerialArm left(n = 1, r = {{0, 0, 0.5}}, R = {identity(3)}, m = {1},
    r_CM = {{0, 0, 0.25}}, I = {identity(3) * 0.01}, useAxisFlange = false);
  Lbrm.Robots.Arms.SerialArm right(n = 2, r = {{0, 0, 0.5}, {0, 0, 0.3}},
    R = {identity(3), identity(3)}, m = {1, 1}, r_CM = {{0, 0, 0.25}, {0, 0, 0.1}},
    I = {identity(3) * 0.01, identity(3) * 0.01}, useAxisFlange = false);
equation
  connect(world.frame_b, left.frame_a);
  connect(world.frame_b, right.frame_a);
end TwoArms;
)lbr";

robot::KitPart part(const std::string& name, robot::PartKind kind, std::string family = "",
                    std::string shape = "", double offset = 0, double torque = 0) {
    robot::KitPart p;
    p.name = name;
    p.qualified = "Lbrm.Robots.Kit." + name;
    p.kind = kind;
    p.family = std::move(family);
    p.shape = std::move(shape);
    p.r = Eigen::Vector3d(offset, 0, 0.2);
    p.tau_max = torque;
    return p;
}

std::vector<std::string> codes(const std::vector<robot::AssemblyProblem>& problems) {
    std::vector<std::string> out;
    for (const auto& p : problems) out.push_back(p.code);
    return out;
}

}  // namespace

TEST_CASE("fk and export: arms chosen with --arm, joint values checked, formats named") {
    lbrm::test::TempDir dir("robot_cli");
    std::string file = dir.write("two_arms.lbr", two_arms);
    Run r = run({"fk", file, "--q", "0"});
    CHECK(r.code == exit_model);
    CHECK(contains(r.err, "has 2 arms [L080]"));
    CHECK(contains(r.err, "`left`, `right`"));
    r = run({"fk", file, "--q", "0", "--arm", "middle"});
    CHECK(contains(r.err, "[L080]"));
    r = run({"fk", file, "--arm", "right", "--q", "0.5"});
    CHECK(r.code == exit_usage);
    CHECK(contains(r.err, "1 joint values given, the arm has 2 joints [L083]"));
    r = run({"fk", file, "--arm", "right", "--q", "0,x"});
    CHECK(contains(r.err, "--q: `x` is not a number"));
    CHECK(contains(r.err, "[L083]"));
    r = run({"fk", file, "--arm", "right", "--q", "0,0"});
    REQUIRE(r.code == exit_ok);
    CHECK(contains(r.out, "flange position: 0 0 0.80000000000000004"));
    r = run({"export", file, "--arm", "left", "--format", "ik-jsn"});
    CHECK(r.code == exit_usage);
    CHECK(contains(r.err, "[L082]"));
    CHECK(contains(r.err, "did you mean `ik-json`?"));
    r = run({"export", file, "--arm", "left", "--format", "gltf", "--result",
             dir.file("none.mat")});
    CHECK(contains(r.err, "[L084]"));
    std::string no_arm = dir.write("no_arm.lbr", "model NoArm\n  Real x = 1;\nend NoArm;\n");
    r = run({"export", no_arm, "--format", "ik-csv"});
    CHECK(contains(r.err, "`NoArm` has no arm: no component extends Lbrm.Robots.Arms.SerialArm"));
    std::string bad = dir.write(
        "bad.lbr", "model Bad\n  extends Lbrm.Robots.Arms.SerialArm(n = 1, r = {{0, 0, 1}},\n"
                   "    R = {[2, 0, 0; 0, 1, 0; 0, 0, 1]}, m = {1}, r_CM = {{0, 0, 0}},\n"
                   "    I = {identity(3)});\nend Bad;\n");
    r = run({"export", bad, "--format", "ik-csv"});
    CHECK(contains(r.err, "is not orthonormal"));
    CHECK(contains(r.err, "[L081]"));
}

TEST_CASE("parts and assemble: unknown parts and kinds, names, files") {
    lbrm::test::TempDir dir("robot_cli");
    Run r = run({"parts", "--kind", "links"});
    CHECK(r.code == exit_usage);
    CHECK(contains(r.err, "[L090]"));
    r = run({"assemble", "--name", "2arm", "--part", "DriveLarge"});
    CHECK(r.code == exit_usage);
    CHECK(contains(r.err, "[L095]"));
    r = run({"assemble", "--name", "Arm", "-o", dir.file("a.lbr"), "--part", "DriveLarge",
             "--part", "SymmetricL1", "--part", "DriveSmal", "--part", "Flange"});
    CHECK(r.code == exit_model);
    CHECK(contains(r.err, "part 3: `DriveSmal` is not in the catalog [L090]"));
    r = run({"assemble", "--name", "Arm", "-o", dir.file("a.lbr"), "--part", "DriveLarge",
             "--part", "SymmetricL1", "--part", "DriveSmall", "--part", "Flange"});
    CHECK(r.code == exit_ok);
    CHECK(contains(r.out, "Arm with 2 joints from 4 parts"));
}

TEST_CASE("assembly checks name the parts and the mismatch") {
    using robot::PartKind;
    auto drive = [](const char* n, double t) { return part(n, PartKind::Drive, "", "", 0, t); };
    robot::KitPart l_sym = part("SymmetricL1", PartKind::Link, "Symmetric", "L");
    robot::KitPart l_asym = part("AsymmetricL1", PartKind::Link, "Asymmetric", "L", 0.06);
    robot::KitPart s_asym = part("AsymmetricS2", PartKind::Link, "Asymmetric", "S", -0.06);
    robot::KitPart flange = part("Flange", PartKind::Flange);
    robot::KitPart big = drive("DriveLarge", 160), small = drive("DriveSmall", 40);
    CHECK(robot::check_assembly({big, l_sym, small, flange}).empty());
    CHECK(robot::check_assembly({big, l_asym, big, s_asym, small, flange}).empty());
    CHECK(codes(robot::check_assembly({big, flange})) == std::vector<std::string>{"L091"});
    CHECK(codes(robot::check_assembly({l_sym, big, flange})) == std::vector<std::string>{"L091"});
    auto mixed = robot::check_assembly({big, l_sym, big, l_asym, small, flange});
    REQUIRE(codes(mixed) == std::vector<std::string>{"L092"});
    CHECK(contains(mixed[0].message, "part 4 `AsymmetricL1` (link) is of the Asymmetric family"));
    CHECK(contains(mixed[0].message, "part 2 `SymmetricL1` (link) of the Symmetric family"));
    auto s_alone = robot::check_assembly({big, s_asym, small, flange});
    CHECK(codes(s_alone) == std::vector<std::string>{"L093"});
    auto growing = robot::check_assembly({small, l_sym, big, flange});
    REQUIRE(codes(growing) == std::vector<std::string>{"L094"});
    CHECK(growing[0].warning);
}
