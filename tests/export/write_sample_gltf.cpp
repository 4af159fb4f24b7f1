// Writes sample robots as glTF (.gltf and .glb) and VRML97 (.wrl) for the validators in this
// folder: `write_sample_gltf DIR` writes DIR/iiwa.* (7 revolute joints like a KUKA LBR iiwa,
// with a motion that has an event: two rows at one time) and DIR/mixed.* (a prismatic joint, a
// zero-length offset, a tilted base; with a motion).
#include "runtime/robot/gltf_export.hpp"
#include "runtime/robot/vrml_export.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

using namespace lbrm::robot;

namespace {

Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

RobotDescription iiwa() {
    RobotDescription robot;
    robot.name = "iiwa7 \"sample\"";
    robot.r_base = Eigen::Vector3d(0, 0, 0.1575);
    const double d[7] = {0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081, 0.126};
    for (int i = 0; i < 7; ++i) {
        Joint j;
        j.name = "lbr_joint_" + std::to_string(i + 1);
        j.r = Eigen::Vector3d(0, 0, d[i]);
        j.R = i == 6 ? Eigen::Matrix3d::Identity() : rot_x(i % 2 == 0 ? M_PI / 2 : -M_PI / 2);
        j.mass = 3;
        robot.joints.push_back(j);
    }
    return robot;
}

RobotDescription mixed() {
    RobotDescription robot;
    robot.name = "mixed";
    robot.r_base = Eigen::Vector3d(0.1, -0.05, 0.2);
    robot.R_base = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    Joint a;
    a.name = "turn";
    a.r = Eigen::Vector3d(0.3, 0, 0.1);
    a.R = rot_x(M_PI / 2);
    Joint b;
    b.name = "slide";
    b.type = JointType::Prismatic;
    b.r = Eigen::Vector3d::Zero();  // no link shape
    Joint c;
    c.name = "wrist";
    c.r = Eigen::Vector3d(0, 0, -0.15);  // pointing down z: the rod's rotation is a half turn
    c.R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).matrix();
    robot.joints = {a, b, c};
    return robot;
}

Motion motion_of(const RobotDescription& robot, int rows) {
    Motion m;
    const auto n = static_cast<Eigen::Index>(robot.dof());
    for (int k = 0; k <= rows; ++k) {
        double t = 0.01 * k;
        Eigen::VectorXd q(n);
        for (Eigen::Index i = 0; i < n; ++i)
            q[i] = 0.8 * std::sin(2 * t + 0.5 * double(i)) + 0.1 * double(i);
        m.times.push_back(t);
        m.q.push_back(q);
        if (k == rows / 2) {  // an event: the same time again, the joints jump a little
            m.times.push_back(t);
            m.q.push_back(q + Eigen::VectorXd::Constant(n, 0.05));
        }
    }
    return m;
}

bool write_all(const std::string& stem, const RobotDescription& robot) {
    Motion m = motion_of(robot, 300);
    std::string error;
    for (const char* ext : {".gltf", ".glb"})
        if (!save_gltf(stem + ext, robot, m.q.front(), m, error)) {
            std::fprintf(stderr, "write_sample_gltf: %s\n", error.c_str());
            return false;
        }
    if (!save_vrml(stem + ".wrl", robot, m.q.front(), m, error)) {
        std::fprintf(stderr, "write_sample_gltf: %s\n", error.c_str());
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: write_sample_gltf DIR\n");
        return 64;
    }
    std::string dir = argv[1];
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        std::fprintf(stderr, "write_sample_gltf: cannot create `%s`: %s\n", dir.c_str(),
                     ec.message().c_str());
        return 1;
    }
    return write_all(dir + "/iiwa", iiwa()) && write_all(dir + "/mixed", mixed()) ? 0 : 1;
}
