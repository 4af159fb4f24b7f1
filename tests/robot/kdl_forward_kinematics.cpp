// The independent side of the URDF import check: Orocos KDL's forward kinematics
// (ChainFkSolverPos_recursive) on a chain file of tests/robot/urdf_chain.py.
//
//   kdl_forward_kinematics CHAIN [ROWS]
//
// Reads rows of joint values (the file ROWS, else stdin), one sample a line, and prints per row
// with %.17g: the origin (x y z) of each movable joint's child link frame in the base frame, in
// chain order, then the tip frame: x y z and the rotation matrix row by row. Exit 64 on a usage
// error, 65 on a bad chain or row, 70 when the solver fails.
#include "chain_file.hpp"
#include "kdl_chain.hpp"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3 || argv[1][0] == '-') {
        std::fprintf(stderr, "usage: kdl_forward_kinematics CHAIN [ROWS]\n");
        return 64;
    }
    lbrm::robot::Chain chain;
    std::vector<std::vector<double>> rows;
    try {
        chain = lbrm::robot::read_chain(argv[1]);
        if (argc == 2) rows = lbrm::robot::read_rows(std::cin);
        else {
            std::ifstream in(argv[2]);
            if (!in) throw std::runtime_error(std::string(argv[2]) + ": cannot read");
            rows = lbrm::robot::read_rows(in);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdl_forward_kinematics: error: %s\n", e.what());
        return 65;
    }
    const KDL::Chain kdl = lbrm::robot::kdl_chain(chain);
    const unsigned n = kdl.getNrOfJoints();
    KDL::ChainFkSolverPos_recursive fk(kdl);
    KDL::JntArray q(n);
    for (std::size_t r = 0; r < rows.size(); ++r) {
        if (rows[r].size() != n) {
            std::fprintf(stderr, "kdl_forward_kinematics: error: row %zu: %zu numbers for %u joints\n",
                         r + 1, rows[r].size(), n);
            return 65;
        }
        for (unsigned j = 0; j < n; ++j) q(j) = rows[r][j];
        for (std::size_t s = 0; s < chain.segments.size(); ++s) {
            if (chain.segments[s].type == lbrm::robot::JointType::fixed) continue;
            KDL::Frame f;
            if (fk.JntToCart(q, f, static_cast<int>(s + 1)) < 0) {
                std::fprintf(stderr, "kdl_forward_kinematics: error: row %zu: solver failed\n", r + 1);
                return 70;
            }
            std::printf("%.17g %.17g %.17g ", f.p.x(), f.p.y(), f.p.z());
        }
        KDL::Frame tip;
        if (fk.JntToCart(q, tip) < 0) {
            std::fprintf(stderr, "kdl_forward_kinematics: error: row %zu: solver failed\n", r + 1);
            return 70;
        }
        std::printf("%.17g %.17g %.17g", tip.p.x(), tip.p.y(), tip.p.z());
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) std::printf(" %.17g", tip.M(a, b));
        std::printf("\n");
    }
    return 0;
}
