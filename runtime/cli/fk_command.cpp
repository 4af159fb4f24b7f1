// `lbrm fk FILE --q q1,...`: the pose of the arm's flange (frame_b in frame_a) for joint values,
// from the model's description table (the same numbers every export writes).
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/robot_input.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

namespace lbrm::cli {

namespace {

std::string row(const Eigen::Vector3d& v) {
    return fmt::format("{:.17g} {:.17g} {:.17g}", v[0], v[1], v[2]);
}

void print_pose(std::ostream& out, const std::string& label, const Eigen::Isometry3d& T) {
    const Eigen::Matrix3d R = T.linear();
    // R = Rz(yaw) Ry(pitch) Rx(roll), the convention of `lbrm ik --target`
    double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
    double yaw = std::atan2(R(1, 0), R(0, 0));
    double roll = std::atan2(R(2, 1), R(2, 2));
    out << fmt::format("{} position: {}\n", label, row(T.translation()));
    for (int i = 0; i < 3; ++i)
        out << fmt::format("{} rotation row {}: {}\n", label, i + 1, row(R.row(i).transpose()));
    out << fmt::format("{} roll pitch yaw: {}\n", label, row({roll, pitch, yaw}));
}

int run_fk(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    std::optional<ModelRobot> mr = load_robot(session, options.value("arm"));
    if (!mr) return session.finish(false);
    std::string problem;
    std::optional<Eigen::VectorXd> q =
        parse_joint_vector(options.value("q").value_or(""), mr->robot.dof(), problem);
    if (!q) {
        session.diagnostics().error("L083", {}, "--q: " + problem);
        return session.finish_with(exit_usage);
    }
    std::vector<Eigen::Isometry3d> frames = robot::frames(mr->robot, *q);
    ctx.out << fmt::format("{}{}: {} joints, flange (frame_b) in frame_a [m]\n",
                           mr->robot.name, mr->arm.empty() ? "" : " arm " + mr->arm,
                           mr->robot.dof());
    if (options.has("frames"))
        for (std::size_t i = 0; i + 1 < frames.size(); ++i)
            print_pose(ctx.out, mr->robot.joints[i].name, frames[i]);
    print_pose(ctx.out, "flange", frames.back());
    return session.finish(true);
}

}  // namespace

Command fk_command() {
    Command c;
    c.name = "fk";
    c.summary = "forward kinematics: the flange pose of a robot model for joint values";
    c.usage = "lbrm fk FILE --q q1,q2,... [--arm PATH] [--frames] [--class NAME] [--lib DIR]...";
    c.description =
        "Reads the robot of FILE (its Lbrm.Robots.Arms.SerialArm, with the model's parameter\n"
        "values) and prints the pose of the flange (frame_b) in frame_a for the joint values q\n"
        "(rad, or m for prismatic joints): the position, the rotation matrix by rows (its\n"
        "columns are the flange's axes in frame_a), and roll, pitch, yaw with\n"
        "R = Rz(yaw) Ry(pitch) Rx(roll). Numbers have 17 significant digits. --frames also\n"
        "prints every joint's output frame.";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = {
        {"q", 0, "q1,q2,...", false, "the joint values (as many as the arm has joints)"},
        arm_option(),
        {"frames", 0, "", false, "also print every joint's output frame"},
    };
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_fk;
    return c;
}

}  // namespace lbrm::cli
