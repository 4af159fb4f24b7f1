// The text form of a flat model (the golden format of `lbrm flatten` and tests/lang), close to
// OpenModelica's flat output: functions first, then `class Name`, the variables in instance-tree
// declaration order with attributes in a fixed order, then `initial equation`, `equation` and
// algorithm sections, in the order flattening produced them.
#include "lang/flatten/flatten.hpp"

#include "lang/expr/print.hpp"
#include "lang/expr/value.hpp"

#include <fmt/format.h>

#include <ostream>
#include <string>

namespace lbrm::flatten {

namespace {

std::string quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        default: out += c;
        }
    }
    return out + "\"";
}

const char* type_name(const flat::Variable& v, const flat::FlatModel& m, std::string& buf) {
    switch (v.type) {
    case flat::ScalarType::Real: return "Real";
    case flat::ScalarType::Integer: return "Integer";
    case flat::ScalarType::Boolean: return "Boolean";
    case flat::ScalarType::String: return "String";
    case flat::ScalarType::Enumeration:
        if (v.enum_type >= 0 && static_cast<std::size_t>(v.enum_type) < m.enums.size()) {
            buf = m.enums[static_cast<std::size_t>(v.enum_type)].name;
            return buf.c_str();
        }
        return "enumeration";
    }
    return "Real";
}

class Printer {
public:
    Printer(const flat::FlatModel& m, std::ostream& out) : m_(m), out_(out), names_(m) {}

    std::string ex(const flat::ExprPtr& e) const {
        return e ? expr::to_string(*e, names_) : std::string("?");
    }

    void indent(int n) const {
        for (int i = 0; i < n; ++i) out_ << ' ';
    }

    void equation(const flat::Equation& eq, int ind) const {
        switch (eq.kind) {
        case flat::EquationKind::Equal:
            indent(ind);
            if (eq.lhs && eq.lhs->kind == flat::ExprKind::Tuple && eq.lhs->args.empty()) {
                out_ << ex(eq.rhs) << ";\n";
            } else {
                out_ << ex(eq.lhs) << " = " << ex(eq.rhs) << ";\n";
            }
            break;
        case flat::EquationKind::If:
        case flat::EquationKind::When: {
            bool when = eq.kind == flat::EquationKind::When;
            for (std::size_t i = 0; i < eq.branches.size(); ++i) {
                const auto& b = eq.branches[i];
                indent(ind);
                if (i == 0) out_ << (when ? "when " : "if ") << ex(b.condition) << " then\n";
                else if (b.condition) out_ << (when ? "elsewhen " : "elseif ") << ex(b.condition) << " then\n";
                else out_ << "else\n";
                for (const auto& q : b.body) equation(q, ind + 2);
            }
            indent(ind);
            out_ << (when ? "end when;\n" : "end if;\n");
            break;
        }
        case flat::EquationKind::Reinit:
            indent(ind);
            out_ << "reinit(" << ex(eq.lhs) << ", " << ex(eq.rhs) << ");\n";
            break;
        case flat::EquationKind::Assert:
            indent(ind);
            out_ << "assert(" << ex(eq.lhs) << ", " << ex(eq.rhs);
            if (eq.level) out_ << ", " << ex(eq.level);
            out_ << ");\n";
            break;
        case flat::EquationKind::Terminate:
            indent(ind);
            out_ << "terminate(" << ex(eq.rhs) << ");\n";
            break;
        case flat::EquationKind::Algorithm: statements(eq.statements, ind); break;
        }
    }

    void statements(const std::vector<flat::Statement>& body, int ind) const {
        for (const auto& s : body) {
            if (s.kind == flat::StatementKind::When) {
                for (std::size_t i = 0; i < s.branches.size(); ++i) {
                    indent(ind);
                    out_ << (i == 0 ? "when " : "elsewhen ") << ex(s.branches[i].condition)
                         << " then\n";
                    statements(s.branches[i].body, ind + 2);
                }
                indent(ind);
                out_ << "end when;\n";
            } else if (s.kind == flat::StatementKind::Reinit) {
                indent(ind);
                out_ << "reinit(" << ex(s.lhs) << ", " << ex(s.rhs) << ");\n";
            } else if (s.kind == flat::StatementKind::If) {
                for (std::size_t i = 0; i < s.branches.size(); ++i) {
                    const auto& b = s.branches[i];
                    indent(ind);
                    if (i == 0) out_ << "if " << ex(b.condition) << " then\n";
                    else if (b.condition) out_ << "elseif " << ex(b.condition) << " then\n";
                    else out_ << "else\n";
                    statements(b.body, ind + 2);
                }
                indent(ind);
                out_ << "end if;\n";
            } else if (s.kind == flat::StatementKind::While) {
                indent(ind);
                out_ << "while " << ex(s.rhs) << " loop\n";
                statements(s.body, ind + 2);
                indent(ind);
                out_ << "end while;\n";
            } else {
                expr::print_statements(out_, {s}, names_, ind);
            }
        }
    }

    void variable(const flat::Variable& v) const {
        out_ << "  ";
        if (v.is_protected) out_ << "protected ";
        switch (v.variability) {
        case flat::Variability::Constant: out_ << "constant "; break;
        case flat::Variability::Parameter: out_ << "parameter "; break;
        case flat::Variability::Discrete:
            if (v.type == flat::ScalarType::Real) out_ << "discrete ";
            break;
        default: break;
        }
        if (v.causality == flat::Causality::Input) out_ << "input ";
        if (v.causality == flat::Causality::Output) out_ << "output ";
        if (v.is_flow) out_ << "flow ";
        std::string buf;
        out_ << type_name(v, m_, buf) << ' ' << v.name;
        static const char* order[] = {"quantity", "unit",  "displayUnit", "min",       "max",
                                      "start",    "fixed", "nominal",     "stateSelect", "unbounded"};
        bool first = true;
        for (const char* a : order) {
            auto it = v.attributes.find(a);
            if (it == v.attributes.end()) continue;
            out_ << (first ? "(" : ", ") << a << " = " << ex(it->second);
            first = false;
        }
        for (const auto& [k, e] : v.attributes) {
            bool known = false;
            for (const char* a : order) known = known || k == a;
            if (known) continue;
            out_ << (first ? "(" : ", ") << k << " = " << ex(e);
            first = false;
        }
        if (!first) out_ << ')';
        if (v.binding) out_ << " = " << ex(v.binding);
        if (!v.description.empty()) out_ << ' ' << quote(v.description);
        out_ << ";\n";
    }

    void run() const {
        for (const auto& fn : m_.functions) {
            expr::FlatNames fnames(m_, &fn);
            expr::print_function(out_, fn, fnames, 0);
            out_ << '\n';
        }
        out_ << "class " << m_.name << '\n';
        for (const auto& v : m_.variables) variable(v);
        auto section = [&](bool initial, bool algorithm) {
            bool opened = false;
            for (const auto& eq : m_.equations) {
                if (eq.initial != initial) continue;
                if ((eq.kind == flat::EquationKind::Algorithm) != algorithm) continue;
                if (algorithm) {
                    out_ << (initial ? "initial algorithm\n" : "algorithm\n");
                    equation(eq, 2);
                    continue;
                }
                if (!opened) {
                    out_ << (initial ? "initial equation\n" : "equation\n");
                    opened = true;
                }
                equation(eq, 2);
            }
        };
        section(true, false);
        section(true, true);
        section(false, false);
        section(false, true);
        const flat::Experiment& ex = m_.experiment;
        if (ex.start_time || ex.stop_time || ex.tolerance || ex.interval) {
            std::vector<std::string> parts;
            if (ex.start_time) parts.push_back(fmt::format("StartTime = {}", *ex.start_time));
            if (ex.stop_time) parts.push_back(fmt::format("StopTime = {}", *ex.stop_time));
            if (ex.tolerance) parts.push_back(fmt::format("Tolerance = {}", *ex.tolerance));
            if (ex.interval) parts.push_back(fmt::format("Interval = {}", *ex.interval));
            out_ << "  annotation(experiment(" << fmt::format("{}", fmt::join(parts, ", "))
                 << "));\n";
        }
        out_ << "end " << m_.name << ";\n";
    }

private:
    const flat::FlatModel& m_;
    std::ostream& out_;
    expr::FlatNames names_;
};

}  // namespace

void print_flat(const flat::FlatModel& model, std::ostream& out) { Printer(model, out).run(); }

}  // namespace lbrm::flatten
