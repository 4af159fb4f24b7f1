// Names of symbols and equations in diagnostics and printouts (reduce_internal.hpp).
#include "lang/dae/reduce_internal.hpp"
#include "lang/expr/print.hpp"

#include <fmt/format.h>

namespace lbrm::dae::detail {

symbolic::PrintNames print_names(const EquationSystem& sys) {
    symbolic::PrintNames names;
    names.symbol = [&sys](std::int32_t s) -> std::string {
        if (s >= 0 && static_cast<std::size_t>(s) < sys.symbols.size())
            return sys.symbols[static_cast<std::size_t>(s)].name;
        return fmt::format("$s{}", s);
    };
    names.function = [&sys](std::int32_t f) -> std::string {
        if (f >= 0 && static_cast<std::size_t>(f) < sys.model.functions.size())
            return sys.model.functions[static_cast<std::size_t>(f)].name;
        return fmt::format("f{}", f);
    };
    names.output = [&sys](std::int32_t f, std::int32_t o) -> std::string {
        if (f < 0 || static_cast<std::size_t>(f) >= sys.model.functions.size()) return {};
        const flat::Function& fn = sys.model.functions[static_cast<std::size_t>(f)];
        if (o < 0 || static_cast<std::size_t>(o) >= fn.outputs.size()) return {};
        auto slot = static_cast<std::size_t>(fn.outputs[static_cast<std::size_t>(o)]);
        return slot < fn.locals.size() ? fn.locals[slot].name : std::string{};
    };
    return names;
}

namespace {

std::string shortened(std::string text, std::size_t max_chars) {
    if (text.size() > max_chars) {
        // Cut at a UTF-8 boundary (names may hold quoted identifiers with any character).
        std::size_t cut = max_chars;
        while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
        text = text.substr(0, cut) + " ...";
    }
    return text;
}

}  // namespace

std::string residual_text(const EquationSystem& sys, NodeId residual, std::size_t max_chars) {
    if (residual == symbolic::kNoNode) return "?";
    return shortened(symbolic::to_string(sys.dag, residual, print_names(sys)), max_chars) + " = 0";
}

std::string source_text(const EquationSystem& sys, const ScalarEquation& eq, std::size_t max_chars) {
    if (eq.source < 0 || eq.order > 0 ||
        static_cast<std::size_t>(eq.source) >= sys.model.equations.size())
        return {};
    const flat::Equation& source = sys.model.equations[static_cast<std::size_t>(eq.source)];
    if (source.kind != flat::EquationKind::Equal || !source.lhs || !source.rhs) return {};
    const expr::FlatNames names(sys.model);
    return shortened(expr::to_string(*source.lhs, names) + " = " + expr::to_string(*source.rhs, names),
                     max_chars);
}

std::string describe_equation(const EquationSystem& sys, const ScalarEquation& eq) {
    std::string text = fmt::format("`{}`", residual_text(sys, eq.residual));
    if (eq.order > 0) text += fmt::format(" (differentiated {}x)", eq.order);
    if (!eq.origin.empty()) text += fmt::format(" in `{}`", eq.origin);
    return text;
}

std::string name_list(const EquationSystem& sys, const std::vector<std::int32_t>& symbols,
                      std::size_t max_names) {
    std::string out;
    const std::size_t shown = std::min(max_names, symbols.size());
    for (std::size_t i = 0; i < shown; ++i) {
        if (i > 0) out += i + 1 == shown && shown == symbols.size() ? " and " : ", ";
        out += fmt::format("`{}`", sys.symbols[static_cast<std::size_t>(symbols[i])].name);
    }
    if (shown < symbols.size()) out += fmt::format(" and {} more", symbols.size() - shown);
    return out;
}

}  // namespace lbrm::dae::detail
