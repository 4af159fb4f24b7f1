// lbrm's side of the URDF import check: the RobotDescription that `lbrm import` builds
// (runtime/robot/urdf_import) and its forward kinematics (robot_description.hpp).
//
//   urdf_import_fk URDF [--base LINK] [--tip LINK] [--export-urdf FILE] [ROWS]
//
// Reads rows of joint values (the file ROWS, else stdin) and prints per row, as
// kdl_forward_kinematics does, with %.17g: the origin of each joint's output frame, then the
// flange: x y z and the rotation matrix row by row. --export-urdf also writes the imported
// description back as URDF (runtime/robot/urdf_export), for KDL to read. Exit 64 on a usage
// error, 65 when the URDF does not import or a row is malformed, 74 when FILE is not writable.
#include "runtime/robot/urdf_export.hpp"
#include "runtime/robot/urdf_import.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::string urdf, rows_path, export_path;
    lbrm::robot::ImportOptions opts;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if ((arg == "--base" || arg == "--tip") && i + 1 < argc)
            (arg == "--base" ? opts.base : opts.tip) = argv[++i];
        else if (arg == "--export-urdf" && i + 1 < argc)
            export_path = argv[++i];
        else if (!arg.empty() && arg[0] == '-') {
            std::fprintf(stderr, "usage: urdf_import_fk URDF [--base LINK] [--tip LINK] [--export-urdf FILE] [ROWS]\n");
            return 64;
        } else if (urdf.empty()) urdf = arg;
        else rows_path = arg;
    }
    if (urdf.empty()) {
        std::fprintf(stderr, "usage: urdf_import_fk URDF [--base LINK] [--tip LINK] [--export-urdf FILE] [ROWS]\n");
        return 64;
    }
    lbrm::robot::ImportResult r = lbrm::robot::read_urdf(urdf, opts);
    if (!r.robot) {
        std::fprintf(stderr, "urdf_import_fk: error: %s [%s]\n", r.error.c_str(), r.code.c_str());
        return 65;
    }
    if (!export_path.empty()) {
        std::ofstream out(export_path);
        out << lbrm::robot::write_urdf(*r.robot);
        if (!out.flush()) {
            std::fprintf(stderr, "urdf_import_fk: error: cannot write %s\n", export_path.c_str());
            return 74;
        }
    }
    std::ifstream file;
    if (!rows_path.empty()) {
        file.open(rows_path);
        if (!file) {
            std::fprintf(stderr, "urdf_import_fk: error: %s: cannot read\n", rows_path.c_str());
            return 65;
        }
    }
    std::istream& in = rows_path.empty() ? std::cin : file;
    const std::size_t n = r.robot->dof();
    std::string line;
    for (std::size_t row = 1; std::getline(in, line); ++row) {
        std::istringstream fields(line);
        std::vector<double> values;
        double v;
        while (fields >> v) values.push_back(v);
        if (values.empty()) continue;
        if (values.size() != n || !fields.eof()) {
            std::fprintf(stderr, "urdf_import_fk: error: row %zu: expected %zu numbers\n", row, n);
            return 65;
        }
        Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(n));
        std::vector<Eigen::Isometry3d> f = lbrm::robot::frames(*r.robot, q);
        for (std::size_t i = 0; i < n; ++i)
            std::printf("%.17g %.17g %.17g ", f[i].translation().x(), f[i].translation().y(),
                        f[i].translation().z());
        const Eigen::Isometry3d& tip = f.back();
        std::printf("%.17g %.17g %.17g", tip.translation().x(), tip.translation().y(),
                    tip.translation().z());
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) std::printf(" %.17g", tip.linear()(a, b));
        std::printf("\n");
    }
    return 0;
}
