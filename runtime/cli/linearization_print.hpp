// Printing a linearization (runtime/solve/linearize.hpp): the eigenvalues, slowest first, with
// time constants and the states that make up each mode.
#pragma once

#include "runtime/solve/linearize.hpp"

#include <iosfwd>

namespace lbrm::cli {

void print_linearization(std::ostream& out, const solve::Linearization& lin);

}  // namespace lbrm::cli
