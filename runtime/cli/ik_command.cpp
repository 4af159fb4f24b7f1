// `lbrm ik FILE --target x,y,z,roll,pitch,yaw [--seed q1,...] [--method lagrange|passive|passive-bodies]`:
// inverse kinematics of the model's arm with the stdlib's IK models (runtime/ik), one target;
// with --sample N the TRAC-IK benchmark protocol on a set of N targets instead.
#include "runtime/cli/atomic_file.hpp"
#include "runtime/cli/cli.hpp"
#include "runtime/cli/commands.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/ik_report.hpp"
#include "runtime/cli/ik_trajectory.hpp"
#include "runtime/cli/robot_input.hpp"
#include "runtime/ik/ik_solver.hpp"
#include "runtime/ik/ik_targets.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <ostream>

namespace lbrm::cli {

namespace {

constexpr int exit_not_converged = 1;

template <class T>
std::optional<T> parse_value(const std::string& text) {
    T v{};
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(v)) return std::nullopt;
    return v;
}

/// Reads the options into settings; false with `error` set (L101).
bool read_settings(const ParsedOptions& options, ik::IkSettings& s, std::string& error) {
    if (auto m = options.value("method")) {
        auto method = ik::parse_method(*m);
        if (!method) {
            error = fmt::format("--method: `{}` is not a method (lagrange, passive, passive-bodies)", *m);
            return false;
        }
        s.method = *method;
    }
    auto real = [&](const char* name, double& into, double min) {
        if (auto text = options.value(name)) {
            auto v = parse_value<double>(*text);
            if (!v || *v <= min) {
                error = fmt::format("--{}: `{}` is not a number above {}", name, *text, min);
                return false;
            }
            into = *v;
        }
        return true;
    };
    auto integer = [&](const char* name, auto& into, long long min) {
        if (auto text = options.value(name)) {
            auto v = parse_value<long long>(*text);
            if (!v || *v < min) {
                error = fmt::format("--{}: `{}` is not a whole number of at least {}", name, *text, min);
                return false;
            }
            into = static_cast<std::remove_reference_t<decltype(into)>>(*v);
        }
        return true;
    };
    if (!real("tolerance", s.tolerance, 0) || !real("solver-tolerance", s.solver_tolerance, 0) ||
        !real("settle-time", s.settle_time, 0) || !integer("max-attempts", s.max_attempts, 1) ||
        !integer("step-budget", s.step_budget, 1))
        return false;
    // many queries: native code, compiled once, pays off; one query: the VM, ready at once
    s.backend = options.has("target") ? "vm" : "auto";
    if (auto b = options.value("backend")) {
        if (*b != "vm" && *b != "jit" && *b != "tiered") {
            error = fmt::format("--backend: `{}` is not a back end (vm, jit, tiered)", *b);
            return false;
        }
        s.backend = *b == "tiered" ? "" : *b;
    }
    s.modifications = options.values("modify");
    return true;
}

/// The benchmark's target set from --sample, --random-seed, --set, --elbow, --distance.
bool read_target_options(const ParsedOptions& options, ik::TargetOptions& set, std::string& error) {
    auto count = parse_value<int>(*options.value("sample"));
    if (!count || *count < 1) {
        error = fmt::format("--sample: `{}` is not a whole number of at least 1", *options.value("sample"));
        return false;
    }
    set.count = *count;
    if (auto text = options.value("random-seed")) {
        auto v = parse_value<std::uint64_t>(*text);
        if (!v) return error = fmt::format("--random-seed: `{}` is not a whole number", *text), false;
        set.seed = *v;
    }
    if (auto text = options.value("set")) {
        auto v = ik::parse_target_set(*text);
        if (!v) return error = fmt::format("--set: `{}` is not a set (random, singular, unreachable)", *text), false;
        set.set = *v;
    }
    if (auto text = options.value("elbow")) {
        auto v = parse_value<int>(*text);
        if (!v) return error = fmt::format("--elbow: `{}` is not a joint number", *text), false;
        set.elbow = *v;
    }
    if (auto text = options.value("distance")) {
        auto v = parse_value<double>(*text);
        if (!v || *v <= 0) return error = fmt::format("--distance: `{}` is not a positive number", *text), false;
        set.distance = *v;
    }
    return true;
}

/// --target x,y,z,roll,pitch,yaw as a pose.
std::optional<Eigen::Isometry3d> read_target(const ParsedOptions& options, std::string& error) {
    auto v = parse_joint_vector(*options.value("target"), 6, error);
    if (!v) return error = "--target x,y,z,roll,pitch,yaw: " + error, std::nullopt;
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = v->head<3>();
    target.linear() = ik::roll_pitch_yaw((*v)[3], (*v)[4], (*v)[5]);
    return target;
}

/// Tracking with the Lagrange method (Lbrm.IK.LagrangeFromSeed): a posture criterion about the
/// start (the seed) keeps the arm from drifting along its self-motion from sample to sample
/// (--posture-weight); the sampled joint-speed and joint-acceleration criteria (--speed-weight,
/// --acceleration-weight, with T_s the sampling period) smooth its motion. Each weight W makes
/// the criterion's matrix W * identity(n).
bool add_online_criteria(const ParsedOptions& options, const Eigen::VectorXd& seed, double period,
                         ik::IkSettings& settings, std::string& error) {
    auto weight = [&](const char* name, double& into) {
        if (auto text = options.value(name)) {
            auto v = parse_value<double>(*text);
            if (!v || *v < 0) return error = fmt::format("--{}: `{}` is not a number >= 0", name, *text), false;
            into = *v;
        }
        return true;
    };
    double posture = 1e-2, speed = 0, acceleration = 0, power = 0, base = 0;
    if (!weight("posture-weight", posture) || !weight("speed-weight", speed) ||
        !weight("acceleration-weight", acceleration) || !weight("power-weight", power) ||
        !weight("base-weight", base))
        return false;
    std::string q;
    for (Eigen::Index j = 0; j < seed.size(); ++j) q += fmt::format("{}{}", j ? ", " : "", seed[j]);
    std::vector<std::string> criteria = {fmt::format("q_posture = {{{}}}", q),
                                         fmt::format("P_posture = {} * identity({})", posture, seed.size())};
    // the model as before unless asked: the sampled criteria's defaults are zero weights
    if (options.has("speed-weight"))
        criteria.push_back(fmt::format("P_qd = {} * identity({})", speed, seed.size()));
    if (options.has("acceleration-weight"))
        criteria.push_back(fmt::format("P_qdd = {} * identity({})", acceleration, seed.size()));
    // the dynamic criteria: the arm's inverse dynamics in the model whenever one is asked for,
    // even with a zero weight (then only to report its drive power and base reaction)
    const bool dynamic = options.has("power-weight") || options.has("base-weight");
    if (options.has("power-weight"))
        criteria.push_back(fmt::format("P_p = {} * identity({})", power, seed.size()));
    if (options.has("base-weight")) criteria.push_back(fmt::format("P_F = {} * identity(6)", base));
    if (dynamic) criteria.push_back("dynamicCriteria = true");
    if (auto text = options.value("gravity")) {
        if (!dynamic) return error = "--gravity goes with --power-weight or --base-weight", false;
        auto g = parse_joint_vector(*text, 3, error);
        if (!g) return error = "--gravity gx,gy,gz: " + error, false;
        criteria.push_back(fmt::format("g = {{{}, {}, {}}}", (*g)[0], (*g)[1], (*g)[2]));
    }
    if (options.has("speed-weight") || options.has("acceleration-weight") || dynamic)
        criteria.push_back(fmt::format("T_s = {}", period));
    settings.modifications.insert(settings.modifications.begin(), criteria.begin(), criteria.end());
    return true;
}

/// Runs `report`, giving it the stream of `path` (written atomically: it grows as results come
/// and gets its name when complete) when one is given; "" or what kept the file from being written.
std::string with_result_file(const std::optional<std::string>& path,
                             const std::function<void(std::ostream*)>& report) {
    if (!path) {
        report(nullptr);
        return "";
    }
    return write_file_atomically(*path, [&](std::ostream& file) { report(&file); });
}

/// The arm must be one the IK models handle (L102).
bool check_arm(const robot::RobotDescription& robot, ik::IkMethod method, syntax::Diagnostics& diags) {
    for (const robot::Joint& j : robot.joints)
        if (j.type != robot::JointType::Revolute) {
            diags.error("L102", {}, fmt::format("unsupported: IK of prismatic joints (joint `{}`): "
                                                "the stdlib's IK models have revolute joints only",
                                                j.name));
            return false;
        }
    if (method == ik::IkMethod::Lagrange && robot.dof() < 6) {
        diags.error("L102", {}, fmt::format("the Lagrange method needs at least 6 joints (the arm "
                                            "has {}): use --method passive or passive-bodies", robot.dof()));
        return false;
    }
    return true;
}

int run_ik(const ParsedOptions& options, CommandContext& ctx) {
    ModelSession session(options, ctx);
    syntax::Diagnostics& diags = session.diagnostics();
    auto usage = [&](const std::string& message) {
        diags.error("L101", {}, message);
        return session.finish_with(exit_usage);
    };
    ik::IkSettings settings;
    std::string error;
    if (!read_settings(options, settings, error)) return usage(error);
    const bool sample = options.has("sample"), trajectory = options.has("trajectory");
    if (int(sample) + int(trajectory) + int(options.has("target")) != 1)
        return usage("give one of --target x,y,z,roll,pitch,yaw, --sample N and --trajectory FILE");
    double period = 0.001;
    if (auto text = options.value("sample-period")) {
        auto v = parse_value<double>(*text);
        if (!trajectory || !v || *v <= 0)
            return usage(fmt::format("--sample-period: `{}` {}", *text,
                                     trajectory ? "is not a positive number of seconds"
                                                : "goes with --trajectory"));
        period = *v;
    }
    for (const char* name : {"posture-weight", "speed-weight", "acceleration-weight", "power-weight",
                             "base-weight", "gravity"})
        if (options.has(name) && !(trajectory && settings.method == ik::IkMethod::Lagrange))
            return usage(fmt::format("--{} goes with --trajectory and the Lagrange method", name));
    std::optional<PoseCommand> command;
    if (trajectory && !(command = read_pose_command(*options.value("trajectory"), error)))
        return usage("--trajectory: " + error);
    ik::TargetOptions set;
    if (sample && !read_target_options(options, set, error)) return usage(error);
    std::optional<Eigen::Isometry3d> target;
    if (options.has("target") && !(target = read_target(options, error))) return usage(error);

    std::optional<ModelRobot> mr = load_robot(session, options.value("arm"));
    if (!mr) return session.finish(false);
    const robot::RobotDescription& robot = mr->robot;
    if (!check_arm(robot, settings.method, diags)) return session.finish(false);
    Eigen::VectorXd seed = ik::mid_limits(robot);
    if (auto text = options.value("seed")) {
        auto q = parse_joint_vector(*text, robot.dof(), error);
        if (!q) return usage("--seed: " + error);
        seed = *q;
    }
    if (trajectory && settings.method == ik::IkMethod::Lagrange &&
        !add_online_criteria(options, seed, period, settings, error))
        return usage(error);
    std::unique_ptr<ik::IkSolver> solver = ik::IkSolver::create(session.library(), robot, settings, diags);
    session.mark("compile");
    if (!solver) return session.finish(false);

    if (target) {
        ik::IkSolution s = solver->solve(*target, seed);
        session.mark("solve");
        print_solution(ctx.out, *solver, mr->arm, s);
        if (options.has("linearize") && !print_chain_modes(ctx.out, *solver, *target, s, diags))
            return session.finish(false);
        session.finish_with(exit_ok);
        return s.converged ? exit_ok : exit_not_converged;
    }
    std::string problem;
    if (trajectory) {
        problem = with_result_file(options.value("output"), [&](std::ostream* each) {
            run_trajectory(ctx.out, *solver, *command, period, seed, each);
        });
        session.mark("trajectory");
    } else {
        std::optional<std::vector<ik::Target>> targets = ik::make_targets(robot, set, error);
        if (!targets) {
            diags.error("L103", {}, error);
            return session.finish(false);
        }
        problem = with_result_file(options.value("dump-results"), [&](std::ostream* each) {
            if (each) *each << result_file_header;
            run_benchmark(ctx.out, *solver, set, *targets, ik::mid_limits(robot), each);
        });
        session.mark("benchmark");
    }
    if (!problem.empty()) {
        diags.error("L040", {}, problem);
        return session.finish_with(exit_io);
    }
    return session.finish(true);
}

}  // namespace

Command ik_command() {
    Command c;
    c.name = "ik";
    c.summary = "inverse kinematics of a robot model with the stdlib's Lagrange or passive-chain IK";
    c.usage = "lbrm ik FILE (--target x,y,z,roll,pitch,yaw | --sample N | --trajectory FILE) "
              "[--method lagrange|passive|passive-bodies] "
              "[--seed q1,...] [options]";
    c.description =
        "Builds the IK model of FILE's arm (its description table and joint limits in\n"
        "Lbrm.IK.LagrangeFromSeed, Lbrm.IK.PassiveChain, or Lbrm.IK.PassiveBodyChain with the\n"
        "arm's masses for passive-bodies), compiles it once and solves:\n"
        "  --target  one flange pose in frame_a (m; rad, R = Rz(yaw) Ry(pitch) Rx(roll), as\n"
        "            `lbrm fk` prints it), from --seed (default: the middle of the limits);\n"
        "            prints the joint angles, the pose error left (target minus reached:\n"
        "            position, rotation vector, frame_a) and the iterations. Exit status 0\n"
        "            when every error component is within --tolerance and the limits hold,\n"
        "            1 when not (the closest configuration found is printed).\n"
        "  --sample  the TRAC-IK benchmark: N joint vectors uniform within the limits\n"
        "            (--random-seed S), their poses solved from the mid-limit seed; prints the\n"
        "            success rate, times, iterations and limit violations, and a last line\n"
        "            `ik-benchmark: success=... mean_ms=... median_ms=... p95_ms=...\n"
        "            mean_iter=... limit_violations=...`. --set singular zeroes the elbow\n"
        "            (--elbow K, default 4); --set unreachable moves each target --distance m\n"
        "            (1.5) from the shoulder and also prints the distance left.\n"
        "  --trajectory  a pose command (CSV rows t,x,y,z,roll,pitch,yaw) sampled every\n"
        "            --sample-period (1 ms), each sample solved from the last solution as a\n"
        "            controller does; prints the IK time per sample, the joint motion (RMS\n"
        "            of the sampled speed and acceleration) and a last line `ik-online:\n"
        "            samples=... mean_us=... max_error=... rms_qd=... rms_qdd=...`; -o FILE\n"
        "            writes the joint angles. Lagrange: --posture-weight pulls to the seed's\n"
        "            posture; --speed-weight W and --acceleration-weight W add the sampled\n"
        "            criteria qd' W qd and qdd' W qdd (qd = (q - q_last) / T,\n"
        "            qdd = (q - 2 q_last + q_last2) / T^2, T the --sample-period; the\n"
        "            criterion (q - q_last)' (q - q_last) is always there: W = T^2 matches it;\n"
        "            acceleration weights far above 1e6 T^4 leave Newton ill-conditioned).\n"
        "            --power-weight W and --base-weight W add the dynamic criteria p' W p and\n"
        "            F_0' W F_0 (p = tau .* qd the drives' powers, F_0 the force and torque on\n"
        "            the base, from the arm's inverse dynamics at the sampled motion, with\n"
        "            --gravity); either one, even 0, also prints them.\n"
        "A query that misses is retried from joint vectors drawn within the limits, up to\n"
        "--max-attempts runs or --step-budget integration steps; the same query always gives\n"
        "the same result. --modify changes the IK model (e.g. `--modify tau=0.02` for the\n"
        "passive chain); --linearize prints the passive chain's modes at the solution.";
    c.options = model_options();
    auto help_at = c.options.end() - 1;
    std::vector<OptionSpec> own = {
        {"target", 0, "x,y,z,roll,pitch,yaw", false, "the flange pose wanted, in frame_a"},
        {"seed", 0, "q1,q2,...", false, "where the solution starts (default: mid-limits)"},
        {"method", 'm', "lagrange|passive|passive-bodies", false, "the IK method (default lagrange)"},
        {"sample", 0, "N", false, "benchmark on N targets instead of one"},
        {"random-seed", 0, "S", false, "seed of the benchmark's draws (default 1)"},
        {"set", 0, "random|singular|unreachable", false, "the benchmark's target set"},
        {"elbow", 0, "K", false, "the joint the singular set zeroes (default 4)"},
        {"distance", 0, "D", false, "unreachable targets' distance from the shoulder (1.5 m)"},
        {"tolerance", 0, "E", false, "on each pose-error component (default 1e-5)"},
        {"max-attempts", 0, "K", false, "runs per query: the seed, then restarts (default 50)"},
        {"step-budget", 0, "K", false, "integration steps per query (default 20000)"},
        {"solver-tolerance", 0, "E", false, "the simulator's relative tolerance (1e-5 lagrange, 1e-4 passive)"},
        {"settle-time", 0, "T", false, "passive chain: how long it runs per attempt (1 s)"},
        {"backend", 0, "vm|jit|tiered", false,
         "what runs the IK model's programs (default: vm for --target, else jit if built in)"},
        {"modify", 0, "MOD", true, "a modification of the IK model, `name = value`"},
        {"linearize", 0, "", false, "passive: print the chain's eigenvalues at the solution"},
        {"dump-results", 0, "FILE", false, "benchmark: every target and its solution, one a line"},
        {"trajectory", 0, "FILE", false, "solve a pose command (CSV t,x,y,z,roll,pitch,yaw) online"},
        {"sample-period", 0, "T", false, "trajectory: the sampling period (default 0.001 s)"},
        {"posture-weight", 0, "W", false, "trajectory: weight of the pull to the seed's posture (0.01)"},
        {"speed-weight", 0, "W", false, "trajectory: weight of the sampled joint-speed criterion (0)"},
        {"acceleration-weight", 0, "W", false,
         "trajectory: weight of the sampled joint-acceleration criterion (0)"},
        {"power-weight", 0, "W", false, "trajectory: weight of the drive-power criterion (the arm's dynamics)"},
        {"base-weight", 0, "W", false,
         "trajectory: weight of the base force/torque criterion (the arm's dynamics)"},
        {"gravity", 0, "gx,gy,gz", false, "with the dynamic criteria: free fall in frame_a (0,0,-9.81)"},
        {"output", 'o', "FILE", false, "trajectory: the joint angles of every sample (CSV)"},
        arm_option(),
    };
    c.options.insert(help_at, own.begin(), own.end());
    c.min_positional = 1;
    c.max_positional = 1;
    c.run = run_ik;
    return c;
}

}  // namespace lbrm::cli
