// The structural incidence of a reduced DAE as a plain text file, for outside analysis (the
// reduction benchmark hands it to SciPy's matching and SCC as a peer). Format: a first line
// `ROWS COLUMNS`, then one `row column` pair per line, 0-based; rows are Dae::equations in order,
// columns the unknowns the equations are solved for (algebraic variables, state derivatives,
// dummy derivatives), numbered in symbol order.
#pragma once

#include "lang/dae/dae.hpp"

#include <iosfwd>

namespace lbrm::cli {

void write_incidence(const dae::Dae& d, std::ostream& out);

}  // namespace lbrm::cli
