#include "runtime/cli/incidence_export.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <ostream>
#include <vector>

namespace lbrm::cli {

void write_incidence(const dae::Dae& d, std::ostream& out) {
    std::vector<std::int32_t> column_of(d.roles.size(), -1);
    std::int32_t columns = 0;
    for (std::size_t s = 0; s < d.roles.size(); ++s) {
        dae::Role r = d.roles[s];
        if (r == dae::Role::Algebraic || r == dae::Role::StateDerivative ||
            r == dae::Role::DummyDerivative)
            column_of[s] = columns++;
    }
    out << d.equations.size() << ' ' << columns << '\n';
    std::vector<std::int32_t> symbols;
    for (std::size_t row = 0; row < d.equations.size(); ++row) {
        symbols.clear();
        symbolic::collect_symbols(d.system.dag, d.equations[row].residual, symbols);
        for (std::int32_t s : symbols) {
            if (s < 0 || static_cast<std::size_t>(s) >= column_of.size()) continue;
            if (column_of[static_cast<std::size_t>(s)] >= 0)
                out << fmt::format("{} {}\n", row, column_of[static_cast<std::size_t>(s)]);
        }
    }
}

}  // namespace lbrm::cli
