// Numbers, vectors and matrices as lbr literals, for code that writes lbr text (lbr_writer,
// the IK models of runtime/ik): the shortest text that reads back as the same double.
#pragma once

#include <Eigen/Dense>

#include <string>

namespace lbrm::robot {

/// `0` for +-0, else the shortest round-trip text.
std::string lbr_number(double x);
/// `{x, y, z}`.
std::string lbr_vector(const Eigen::Vector3d& v);
/// `{{row 1}, {row 2}, {row 3}}` (M[i, j] is row i, column j).
std::string lbr_matrix(const Eigen::Matrix3d& M);

}  // namespace lbrm::robot
