// The equation system's one operation of its own: derivative symbols made on demand, so a
// symbol of der(x) exists only where an equation (or index reduction) needs it.
#include "lang/dae/equation_system.hpp"

namespace lbrm::dae {

std::int32_t EquationSystem::derivative_symbol(std::int32_t s) {
    const auto index = static_cast<std::size_t>(s);
    if (symbols[index].derivative >= 0) return symbols[index].derivative;
    Symbol d;
    d.name = "der(" + symbols[index].name + ")";
    d.kind = SymbolKind::Derivative;
    d.type = flat::ScalarType::Real;
    d.derivative_of = s;
    d.span = symbols[index].span;
    const auto id = static_cast<std::int32_t>(symbols.size());
    symbols[index].derivative = id;  // before push_back: it may reallocate
    symbols.push_back(std::move(d));
    return id;
}

}  // namespace lbrm::dae
