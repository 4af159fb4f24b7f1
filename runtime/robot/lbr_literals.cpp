#include "runtime/robot/lbr_literals.hpp"

#include <fmt/format.h>

namespace lbrm::robot {

std::string lbr_number(double x) {
    if (x == 0) return "0";  // also for -0
    return fmt::format("{}", x);
}

std::string lbr_vector(const Eigen::Vector3d& v) {
    return fmt::format("{{{}, {}, {}}}", lbr_number(v.x()), lbr_number(v.y()), lbr_number(v.z()));
}

std::string lbr_matrix(const Eigen::Matrix3d& M) {
    return fmt::format("{{{}, {}, {}}}", lbr_vector(M.row(0).transpose()),
                       lbr_vector(M.row(1).transpose()), lbr_vector(M.row(2).transpose()));
}

}  // namespace lbrm::robot
