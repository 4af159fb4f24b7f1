#include "runtime/cli/ik_trajectory.hpp"

#include "runtime/cli/sample_statistics.hpp"
#include "runtime/ik/flange_jacobian.hpp"
#include "runtime/ik/pose_error.hpp"

#include <Eigen/SVD>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <ostream>

namespace lbrm::cli {

namespace {

bool parse_row(const std::string& line, std::vector<double>& values) {
    values.clear();
    std::size_t pos = 0;
    while (pos <= line.size()) {
        std::size_t comma = line.find(',', pos);
        std::string item = line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        std::size_t a = item.find_first_not_of(" \t\r"), b = item.find_last_not_of(" \t\r");
        if (a == std::string::npos) return false;
        item = item.substr(a, b - a + 1);
        double v = 0;
        auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
        if (ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v)) return false;
        values.push_back(v);
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    return true;
}

}  // namespace

std::optional<PoseCommand> read_pose_command(const std::string& path, std::string& error) {
    std::ifstream in(path);
    if (!in) {
        error = fmt::format("cannot read `{}`", path);
        return std::nullopt;
    }
    PoseCommand c;
    std::string line;
    std::vector<double> v;
    bool header_allowed = true;
    for (int number = 1; std::getline(in, line); ++number) {
        if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
        if (!parse_row(line, v)) {
            if (header_allowed) {
                header_allowed = false;
                continue;
            }
            error = fmt::format("{}:{}: not a row of numbers `t,x,y,z,roll,pitch,yaw`", path, number);
            return std::nullopt;
        }
        header_allowed = false;
        if (v.size() != 7) {
            error = fmt::format("{}:{}: {} numbers, a row has 7 (t,x,y,z,roll,pitch,yaw)", path,
                                number, v.size());
            return std::nullopt;
        }
        if (!c.time.empty() && !(v[0] > c.time.back())) {
            error = fmt::format("{}:{}: time {} does not increase", path, number, v[0]);
            return std::nullopt;
        }
        c.time.push_back(v[0]);
        c.pose.push_back({v[1], v[2], v[3], v[4], v[5], v[6]});
    }
    if (c.time.empty()) {
        error = fmt::format("`{}` has no rows", path);
        return std::nullopt;
    }
    return c;
}

std::array<double, 6> pose_at(const PoseCommand& c, double t) {
    if (t <= c.time.front()) return c.pose.front();
    if (t >= c.time.back()) return c.pose.back();
    auto k = static_cast<std::size_t>(std::upper_bound(c.time.begin(), c.time.end(), t) - c.time.begin());
    const double w = (t - c.time[k - 1]) / (c.time[k] - c.time[k - 1]);
    std::array<double, 6> p{};
    for (int i = 0; i < 6; ++i) p[i] = (1 - w) * c.pose[k - 1][i] + w * c.pose[k][i];
    return p;
}

namespace {

/// The projector onto the null space of the flange's Jacobian at q (by differences: the
/// self-motion's direction needs no more accuracy than that).
Eigen::MatrixXd null_space_projector(const robot::RobotDescription& robot, const Eigen::VectorXd& q) {
    const Eigen::Index n = q.size();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(ik::flange_jacobian(robot, q), Eigen::ComputeFullV);
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
    const Eigen::VectorXd& sigma = svd.singularValues();
    for (Eigen::Index j = 0; j < n; ++j)
        if (j >= sigma.size() || sigma[j] < 1e-9 * sigma[0])
            P += svd.matrixV().col(j) * svd.matrixV().col(j).transpose();
    return P;
}

/// Sums of the dynamic criteria's quantities over the converged samples that have them.
struct DynamicsSums {
    std::int64_t samples = 0;
    double power2 = 0, max_power = 0, force2 = 0, torque2 = 0;
    void add(const ik::IkSolution& s) {
        if (s.drive_power.size() == 0 || s.base_reaction.size() != 6) return;
        ++samples;
        power2 += s.drive_power.squaredNorm();
        max_power = std::max(max_power, s.drive_power.cwiseAbs().maxCoeff());
        force2 += s.base_reaction.head<3>().squaredNorm();
        torque2 += s.base_reaction.tail<3>().squaredNorm();
    }
};

}  // namespace

JointMotion joint_motion(const robot::RobotDescription& robot, const std::vector<Eigen::VectorXd>& q,
                         double period) {
    JointMotion m;
    double speed2 = 0, acceleration2 = 0, self_speed2 = 0, self_acceleration2 = 0;
    for (std::size_t k = 1; k < q.size(); ++k) {
        const Eigen::MatrixXd N = null_space_projector(robot, q[k - 1]);
        const Eigen::VectorXd qd = (q[k] - q[k - 1]) / period;
        speed2 += qd.squaredNorm();
        self_speed2 += (N * qd).squaredNorm();
        m.max_speed = std::max(m.max_speed, qd.cwiseAbs().maxCoeff());
        if (k < 2) continue;
        const Eigen::VectorXd qdd = (q[k] - 2 * q[k - 1] + q[k - 2]) / (period * period);
        acceleration2 += qdd.squaredNorm();
        self_acceleration2 += (N * qdd).squaredNorm();
        m.max_acceleration = std::max(m.max_acceleration, qdd.cwiseAbs().maxCoeff());
    }
    if (q.size() > 1) {
        m.rms_speed = std::sqrt(speed2 / static_cast<double>(q.size() - 1));
        m.rms_self_speed = std::sqrt(self_speed2 / static_cast<double>(q.size() - 1));
    }
    if (q.size() > 2) {
        m.rms_acceleration = std::sqrt(acceleration2 / static_cast<double>(q.size() - 2));
        m.rms_self_acceleration = std::sqrt(self_acceleration2 / static_cast<double>(q.size() - 2));
    }
    return m;
}

void run_trajectory(std::ostream& out, ik::IkSolver& solver, const PoseCommand& command,
                    double period, const Eigen::VectorXd& seed, std::ostream* each) {
    const auto samples =
        static_cast<std::int64_t>(std::floor((command.time.back() - command.time.front()) / period + 1e-9)) + 1;
    std::vector<double> us;
    std::int64_t converged = 0, newton = 0, steps = 0, attempts = 0;
    double worst = 0;
    Eigen::VectorXd q = seed;
    ik::IkHistory history{seed, seed};
    std::vector<Eigen::VectorXd> solutions;
    solutions.reserve(static_cast<std::size_t>(samples));
    DynamicsSums dynamics;
    if (each) {
        *each << "time";
        for (std::size_t j = 1; j <= solver.robot().dof(); ++j) *each << ",q" << j;
        *each << ",converged\n";
    }
    for (std::int64_t k = 0; k < samples; ++k) {
        const double t = command.time.front() + static_cast<double>(k) * period;
        std::array<double, 6> p = pose_at(command, t);
        Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
        target.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
        target.linear() = ik::roll_pitch_yaw(p[3], p[4], p[5]);
        ik::IkSolution s = solver.solve(target, q, &history);
        us.push_back(s.seconds * 1e6);
        newton += s.newton_iterations;
        steps += s.steps;
        attempts += s.attempts;
        if (s.converged) ++converged;
        dynamics.add(s);
        worst = std::max(worst, s.error.cwiseAbs().maxCoeff());
        q = s.q;
        history.before_last = history.last;
        history.last = q;
        solutions.push_back(q);
        if (each) {
            std::string row = fmt::format("{:.17g}", t);
            for (Eigen::Index j = 0; j < q.size(); ++j) row += fmt::format(",{:.17g}", q[j]);
            *each << row << (s.converged ? ",1\n" : ",0\n");
        }
    }
    const auto n = static_cast<double>(samples);
    const double mean_us = mean(us);
    const JointMotion motion = joint_motion(solver.robot(), solutions, period);
    out << fmt::format("ik online: {}, {} samples every {:g} s, {} method, each from the last "
                       "solution\n",
                       solver.robot().name, samples, period, ik::method_name(solver.settings().method));
    out << fmt::format("converged: {} of {}; largest error component left {:.3g}\n", converged,
                       samples, worst);
    out << fmt::format("IK time per sample: mean {:.4g} us, median {:.4g} us, p95 {:.4g} us, max "
                       "{:.4g} us\n",
                       mean_us, percentile(us, 0.5), percentile(us, 0.95), percentile(us, 1.0));
    out << fmt::format("per sample: {:.3g} Newton iterations, {:.3g} integration steps, {:.3g} "
                       "attempts (means)\n",
                       static_cast<double>(newton) / n, static_cast<double>(steps) / n,
                       static_cast<double>(attempts) / n);
    out << fmt::format("joint motion (sampled): speed RMS {:.4g} rad/s, max {:.4g} rad/s; "
                       "acceleration RMS {:.4g} rad/s^2, max {:.4g} rad/s^2\n",
                       motion.rms_speed, motion.max_speed, motion.rms_acceleration,
                       motion.max_acceleration);
    out << fmt::format("self-motion (the null space's part): speed RMS {:.4g} rad/s, "
                       "acceleration RMS {:.4g} rad/s^2\n",
                       motion.rms_self_speed, motion.rms_self_acceleration);
    std::string dynamic_figures;
    if (dynamics.samples > 0) {
        const auto m = static_cast<double>(dynamics.samples);
        const double power = std::sqrt(dynamics.power2 / m), force = std::sqrt(dynamics.force2 / m),
                     torque = std::sqrt(dynamics.torque2 / m);
        out << fmt::format("dynamics (the IK model's, at the {} converged samples): drive power "
                           "RMS {:.4g} W, max {:.4g} W; base force RMS {:.4g} N, base torque RMS "
                           "{:.4g} N m\n",
                           dynamics.samples, power, dynamics.max_power, force, torque);
        dynamic_figures = fmt::format(" rms_power={:.4g} rms_base_force={:.4g} rms_base_torque={:.4g}",
                                      power, force, torque);
    }
    out << fmt::format("ik-online: samples={} converged={} mean_us={:.4g} median_us={:.4g} "
                       "p95_us={:.4g} max_us={:.4g} mean_newton={:.3g} max_error={:.3g} "
                       "rms_qd={:.4g} rms_qdd={:.4g} rms_self_qd={:.4g} rms_self_qdd={:.4g}{}\n",
                       samples, converged, mean_us, percentile(us, 0.5), percentile(us, 0.95),
                       percentile(us, 1.0), static_cast<double>(newton) / n, worst,
                       motion.rms_speed, motion.rms_acceleration, motion.rms_self_speed,
                       motion.rms_self_acceleration, dynamic_figures);
}

}  // namespace lbrm::cli
