// The text of `lbrm flatten --reduced` and the JSON of `lbrm check --json` (reduce.hpp). The text
// is a golden format: sizes and choices only, no times (they are in the JSON), expressions in
// the DAG's canonical order.
#include "lang/dae/reduce.hpp"
#include "lang/dae/reduce_internal.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

namespace lbrm::dae {

namespace {

const char* state_select_name(graph::StatePriority p) {
    switch (p) {
    case graph::StatePriority::Never: return "never";
    case graph::StatePriority::Avoid: return "avoid";
    case graph::StatePriority::Default: return "default";
    case graph::StatePriority::Prefer: return "prefer";
    case graph::StatePriority::Always: return "always";
    }
    return "default";
}

const char* kind_name(BlockKind k) {
    switch (k) {
    case BlockKind::Explicit: return "explicit";
    case BlockKind::Linear: return "linear";
    case BlockKind::Residual: return "residual";
    }
    return "explicit";
}

std::string format_number(double v) { return fmt::format("{}", v); }

class Printer {
public:
    Printer(const Dae& dae, std::ostream& out)
        : dae_(dae), out_(out), names_(detail::print_names(dae.system)) {}

    std::string name(std::int32_t s) const {
        return dae_.system.symbols[static_cast<std::size_t>(s)].name;
    }
    std::string expr(NodeId n) const { return symbolic::to_string(dae_.system.dag, n, names_); }
    std::string names(const std::vector<std::int32_t>& symbols) const {
        std::string s;
        for (std::size_t i = 0; i < symbols.size(); ++i) s += (i ? ", " : "") + name(symbols[i]);
        return s;
    }

    void blocks(const std::vector<Block>& list, const char* indent) {
        for (std::size_t k = 0; k < list.size(); ++k) {
            const Block& b = list[k];
            if (b.kind == BlockKind::Explicit && b.inner.size() == 1) {
                out_ << fmt::format("{}[{}] {} := {}\n", indent, k + 1, name(b.inner[0].symbol),
                                    expr(b.inner[0].value));
                continue;
            }
            out_ << fmt::format("{}[{}] {}, size {}, torn to {}{}: {}\n", indent, k + 1,
                                kind_name(b.kind), b.symbols.size(), b.tearing.size(),
                                b.nonlinear ? ", nonlinear" : "", names(b.tearing));
            for (const Assignment& a : b.inner)
                out_ << fmt::format("{}      {} := {}\n", indent, name(a.symbol), expr(a.value));
            for (NodeId r : b.residuals) out_ << fmt::format("{}      0 = {}\n", indent, expr(r));
            if (b.kind == BlockKind::Linear && b.matrix.empty()) {
                out_ << fmt::format("{}      matrix: assembled at run time ({} evaluations)\n",
                                    indent, b.tearing.size() + 1);
            } else if (b.kind == BlockKind::Linear) {
                const std::size_t n = b.tearing.size();
                for (std::size_t i = 0; i < n; ++i) {
                    std::string row;
                    for (std::size_t j = 0; j < n; ++j)
                        row += (j ? ", " : "") + expr(b.matrix[i * n + j]);
                    out_ << fmt::format("{}      matrix row {}: [{}]\n", indent, i + 1, row);
                }
            }
        }
    }

    void print() {
        const EquationSystem& sys = dae_.system;
        out_ << fmt::format("reduced model {}\n", sys.model.name);
        out_ << "passes:\n";
        for (const PassReport& p : dae_.passes) {
            out_ << fmt::format("  {}: {} unknowns, {} equations", p.name, p.unknowns, p.equations);
            if (!p.detail.empty()) out_ << " (" << p.detail << ")";
            out_ << '\n';
        }
        out_ << fmt::format("states ({}):\n", dae_.states.size());
        for (std::size_t i = 0; i < dae_.states.size(); ++i) {
            const Symbol& s = sys.symbols[static_cast<std::size_t>(dae_.states[i])];
            out_ << fmt::format("  {}, derivative {}, stateSelect = {}\n", s.name,
                                name(dae_.derivatives[i]),
                                state_select_name(sys.symbols[static_cast<std::size_t>(
                                    detail::base_symbol(sys, dae_.states[i]))].state_select));
        }
        out_ << fmt::format("dummy derivatives ({}){}{}\n", dae_.dummy_derivatives.size(),
                            dae_.dummy_derivatives.empty() ? "" : ": ",
                            names(dae_.dummy_derivatives));
        out_ << fmt::format("algebraic components ({}){}{}\n", dae_.algebraic_components.size(),
                            dae_.algebraic_components.empty() ? "" : ": ",
                            names(dae_.algebraic_components));
        out_ << fmt::format("aliases ({}):\n", dae_.aliases.size());
        for (const Alias& a : dae_.aliases) {
            if (a.representative < 0)
                out_ << fmt::format("  {} = {}\n", name(a.symbol), format_number(a.value));
            else
                out_ << fmt::format("  {} = {}{}{}\n", name(a.symbol),
                                    a.sign == 1 ? "" : a.sign == -1 ? "-" : format_number(a.sign) + " * ",
                                    name(a.representative),
                                    a.value == 0 ? std::string{}
                                                 : (a.value < 0 ? " - " : " + ") +
                                                       format_number(std::abs(a.value)));
        }
        out_ << fmt::format("blocks ({}):\n", dae_.blocks.size());
        blocks(dae_.blocks, "  ");
        std::size_t numeric = 0;
        for (const auto& e : dae_.jacobian) numeric += e.numeric ? 1 : 0;
        out_ << fmt::format("jacobian: {} entries ({} numeric)\n", dae_.jacobian.size(), numeric);
        out_ << fmt::format("zero crossings ({}):\n", dae_.zero_crossings.size());
        for (NodeId z : dae_.zero_crossings) out_ << fmt::format("  {}\n", expr(z));
        const InitProblem& init = dae_.init;
        out_ << fmt::format("initialization: {} unknowns\n", init.unknowns.size());
        out_ << "  assumed fixed:";
        for (std::int32_t s : init.assumed_fixed) {
            const Symbol& sym = sys.symbols[static_cast<std::size_t>(s)];
            out_ << fmt::format(" {} (start = {})", sym.name, format_number(sym.start.value_or(0.0)));
        }
        out_ << '\n';
        out_ << fmt::format("  redundant equations: {}\n", init.redundant_equations.size());
        const auto n_dae = static_cast<std::int32_t>(dae_.equations.size());
        for (std::int32_t id : init.redundant_equations) {
            const ScalarEquation& eq =
                id < n_dae ? dae_.equations[static_cast<std::size_t>(id)]
                           : init.equations[static_cast<std::size_t>(id - n_dae)];
            out_ << fmt::format("    0 = {}\n", expr(eq.residual));
        }
        out_ << fmt::format("  blocks ({}):\n", init.blocks.size());
        blocks(init.blocks, "    ");
    }

private:
    const Dae& dae_;
    std::ostream& out_;
    symbolic::PrintNames names_;
};

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        case '\r': out += "\\r"; break;
        default:
            if (c < 0x20) out += fmt::format("\\u{:04x}", c);
            else out += static_cast<char>(c);
        }
    }
    return out + "\"";
}

std::string json_names(const Dae& dae, const std::vector<std::int32_t>& symbols) {
    std::string out = "[";
    for (std::size_t i = 0; i < symbols.size(); ++i)
        out += (i ? ", " : "") +
               json_string(dae.system.symbols[static_cast<std::size_t>(symbols[i])].name);
    return out + "]";
}

std::string json_blocks(const std::vector<Block>& blocks) {
    std::string out = "[";
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        const Block& b = blocks[i];
        out += fmt::format("{}{{\"size\": {}, \"torn\": {}, \"kind\": \"{}\"}}", i ? ", " : "",
                           b.symbols.size(), b.tearing.size(), kind_name(b.kind));
    }
    return out + "]";
}

}  // namespace

void print_reduced(const Dae& dae, std::ostream& out) { Printer(dae, out).print(); }

void print_json(const Dae& dae, std::ostream& out) {
    // unknowns/equations: of the reduced DAE (after alias elimination and index reduction),
    // with the states among the unknowns.
    std::int64_t unknowns = 0;
    for (Role r : dae.roles)
        if (r == Role::State || r == Role::StateDerivative || r == Role::DummyDerivative ||
            r == Role::Algebraic)
            ++unknowns;
    out << "{\n";
    out << "  \"model\": " << json_string(dae.system.model.name) << ",\n";
    out << "  \"unknowns\": " << unknowns << ",\n";
    out << "  \"equations\": " << dae.equations.size() << ",\n";
    out << "  \"aliases\": " << dae.aliases.size() << ",\n";
    out << "  \"states\": " << json_names(dae, dae.states) << ",\n";
    out << "  \"dummy_derivatives\": " << json_names(dae, dae.dummy_derivatives) << ",\n";
    out << "  \"algebraic_components\": " << json_names(dae, dae.algebraic_components) << ",\n";
    out << "  \"blocks\": " << json_blocks(dae.blocks) << ",\n";
    out << "  \"jacobian_entries\": " << dae.jacobian.size() << ",\n";
    out << "  \"zero_crossings\": " << dae.zero_crossings.size() << ",\n";
    out << "  \"init\": {\"unknowns\": " << dae.init.unknowns.size()
        << ", \"assumed_fixed\": " << json_names(dae, dae.init.assumed_fixed)
        << ", \"redundant_equations\": " << dae.init.redundant_equations.size()
        << ", \"blocks\": " << json_blocks(dae.init.blocks) << "},\n";
    out << "  \"passes\": [";
    for (std::size_t i = 0; i < dae.passes.size(); ++i) {
        const PassReport& p = dae.passes[i];
        out << (i ? ",\n    " : "\n    ")
            << fmt::format("{{\"name\": {}, \"unknowns\": {}, \"equations\": {}, \"seconds\": "
                           "{:.6f}, \"detail\": {}}}",
                           json_string(p.name), p.unknowns, p.equations, p.seconds,
                           json_string(p.detail));
    }
    out << "\n  ]\n}\n";
}

}  // namespace lbrm::dae
