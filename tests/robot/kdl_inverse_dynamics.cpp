// The independent side of the robot cross-checks: Orocos KDL's solvers on a chain file.
//
//   kdl_inverse_dynamics CHAIN [--gravity GX GY GZ] [--fk | --fd] [ROWS]
//
// Reads rows of numbers (the file ROWS, else stdin), one sample a line, and prints one line per
// row with %.17g:
//   (default) q qd qdd -> the joint torques/forces of ChainIdSolver_RNE (recursive Newton-Euler)
//   --fd      q qd tau -> the joint accelerations of ChainFdSolver_RNE
//   --fk      q [...]  -> the tip frame in the base frame (ChainFkSolverPos_recursive): x y z,
//                         then the rotation matrix row by row (extra numbers on a row are ignored)
// Gravity is the base-frame acceleration of free fall, default 0 0 -9.81 (lbrm's World with
// n = {0, 0, -1}, g = 9.81). Exit 64 on a usage error, 65 on a bad chain or row, 70 when a
// solver fails.
#include "chain_file.hpp"
#include "kdl_chain.hpp"

#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

namespace {

int usage(const char* message) {
    std::fprintf(stderr,
                 "kdl_inverse_dynamics: error: %s\n"
                 "usage: kdl_inverse_dynamics CHAIN [--gravity GX GY GZ] [--fk | --fd] [ROWS]\n",
                 message);
    return 64;
}

}  // namespace

int main(int argc, char** argv) {
    std::string chain_path, rows_path;
    enum class Mode { id, fd, fk } mode = Mode::id;
    KDL::Vector gravity(0, 0, -9.81);
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--fk") mode = Mode::fk;
        else if (arg == "--fd") mode = Mode::fd;
        else if (arg == "--gravity") {
            if (i + 3 >= argc) return usage("--gravity needs three numbers");
            for (int k = 0; k < 3; ++k) {
                char* end = nullptr;
                gravity[k] = std::strtod(argv[++i], &end);
                if (*end != '\0') return usage("--gravity needs three numbers");
            }
        } else if (arg.size() > 1 && arg[0] == '-') return usage(("unknown option " + arg).c_str());
        else if (chain_path.empty()) chain_path = arg;
        else if (rows_path.empty()) rows_path = arg;
        else return usage("too many arguments");
    }
    if (chain_path.empty()) return usage("missing CHAIN");

    lbrm::robot::Chain chain;
    std::vector<std::vector<double>> rows;
    try {
        chain = lbrm::robot::read_chain(chain_path);
        if (rows_path.empty()) rows = lbrm::robot::read_rows(std::cin);
        else {
            std::ifstream in(rows_path);
            if (!in) throw std::runtime_error(rows_path + ": cannot read");
            rows = lbrm::robot::read_rows(in);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kdl_inverse_dynamics: error: %s\n", e.what());
        return 65;
    }
    const KDL::Chain kdl = lbrm::robot::kdl_chain(chain);
    const unsigned n = kdl.getNrOfJoints();
    KDL::ChainIdSolver_RNE id(kdl, gravity);
    KDL::ChainFdSolver_RNE fd(kdl, gravity);
    KDL::ChainFkSolverPos_recursive fk(kdl);
    KDL::JntArray q(n), qd(n), x(n), out(n);
    KDL::Wrenches no_wrenches(kdl.getNrOfSegments(), KDL::Wrench::Zero());
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const std::vector<double>& row = rows[r];
        const std::size_t need = mode == Mode::fk ? n : 3 * n;
        if (row.size() < need || (mode != Mode::fk && row.size() != need)) {
            std::fprintf(stderr, "kdl_inverse_dynamics: error: row %zu: %zu numbers for %u joints\n",
                         r + 1, row.size(), n);
            return 65;
        }
        for (unsigned j = 0; j < n; ++j) {
            q(j) = row[j];
            if (mode != Mode::fk) {
                qd(j) = row[n + j];
                x(j) = row[2 * n + j];
            }
        }
        int status = 0;
        if (mode == Mode::fk) {
            KDL::Frame tip;
            status = fk.JntToCart(q, tip);
            std::printf("%.17g %.17g %.17g", tip.p.x(), tip.p.y(), tip.p.z());
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) std::printf(" %.17g", tip.M(a, b));
            std::printf("\n");
        } else {
            status = mode == Mode::id ? id.CartToJnt(q, qd, x, no_wrenches, out)
                                      : fd.CartToJnt(q, qd, x, no_wrenches, out);
            for (unsigned j = 0; j < n; ++j) std::printf(j ? " %.17g" : "%.17g", out(j));
            std::printf("\n");
        }
        if (status < 0) {
            std::fprintf(stderr, "kdl_inverse_dynamics: error: row %zu: KDL solver error %d\n",
                         r + 1, status);
            return 70;
        }
    }
    return 0;
}
