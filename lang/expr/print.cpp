// Modelica-like text of flat expressions with minimal parentheses (print.hpp). The precedence
// levels follow the expression grammar of Modelica 3.6 appendix A.2.7.
#include "lang/expr/print.hpp"

#include "lang/expr/builtins.hpp"
#include "lang/expr/value.hpp"

#include <cmath>
#include <ostream>

namespace lbrm::expr {

using flat::Expr;
using flat::ExprKind;
using flat::Op;

std::string NameContext::function_name(std::int32_t index) const {
    return "f" + std::to_string(index);
}
std::string NameContext::local_name(std::int32_t slot) const { return "l" + std::to_string(slot); }
std::string NameContext::iterator_name(std::int32_t slot) const {
    return "i" + std::to_string(slot);
}

std::string FlatNames::variable_name(std::int32_t index) const {
    if (index >= 0 && static_cast<std::size_t>(index) < model_.variables.size())
        return model_.variables[static_cast<std::size_t>(index)].name;
    return "v" + std::to_string(index);
}

std::string FlatNames::function_name(std::int32_t index) const {
    if (index >= 0 && static_cast<std::size_t>(index) < model_.functions.size())
        return model_.functions[static_cast<std::size_t>(index)].name;
    return NameContext::function_name(index);
}

std::string FlatNames::local_name(std::int32_t slot) const {
    if (fn_ && slot >= 0 && static_cast<std::size_t>(slot) < fn_->locals.size())
        return fn_->locals[static_cast<std::size_t>(slot)].name;
    return NameContext::local_name(slot);
}

const char* op_text(Op op) {
    switch (op) {
    case Op::Neg: return "-";
    case Op::Not: return "not";
    case Op::Add: return "+";
    case Op::Sub: return "-";
    case Op::Mul: return "*";
    case Op::Div: return "/";
    case Op::Pow: return "^";
    case Op::ElemAdd: return ".+";
    case Op::ElemSub: return ".-";
    case Op::ElemMul: return ".*";
    case Op::ElemDiv: return "./";
    case Op::ElemPow: return ".^";
    case Op::Lt: return "<";
    case Op::Le: return "<=";
    case Op::Gt: return ">";
    case Op::Ge: return ">=";
    case Op::Eq: return "==";
    case Op::Ne: return "<>";
    case Op::And: return "and";
    case Op::Or: return "or";
    }
    return "?";
}

namespace {

// Precedence levels, lowest first.
enum Level : int {
    kIf = 0,
    kRange = 1,
    kOr = 2,
    kAnd = 3,
    kNot = 4,
    kRelation = 5,
    kAdd = 6,
    kMul = 7,
    kPow = 8,
    kPrimary = 9,
};

int binary_level(Op op) {
    switch (op) {
    case Op::Add:
    case Op::Sub:
    case Op::ElemAdd:
    case Op::ElemSub: return kAdd;
    case Op::Mul:
    case Op::Div:
    case Op::ElemMul:
    case Op::ElemDiv: return kMul;
    case Op::Pow:
    case Op::ElemPow: return kPow;
    case Op::And: return kAnd;
    case Op::Or: return kOr;
    default: return kRelation;
    }
}

bool is_negative_constant(const Expr& e) {
    if (e.kind != ExprKind::Constant || !e.value || !e.value->is_scalar()) return false;
    const Value& v = *e.value;
    if (v.type == ScalarType::Real) return std::signbit(v.reals.at(0)) && v.reals[0] == v.reals[0];
    if (v.type == ScalarType::Integer) return v.ints.at(0) < 0;
    return false;
}

// True when the printed text starts with a bare unary minus: `-a`, `-2`, `-a * b` (the left
// factor of `*` and `/` keeps its minus bare, see print.hpp).
bool starts_with_minus(const Expr& e) {
    if (e.kind == ExprKind::Unary) return e.op == Op::Neg;
    if (is_negative_constant(e)) return true;
    if (e.kind == ExprKind::Binary && binary_level(e.op) == kMul && !e.args.empty() && e.args[0])
        return starts_with_minus(*e.args[0]);
    return false;
}

class Printer {
public:
    explicit Printer(const NameContext& names) : names_(names) {}

    int level(const Expr& e) const {
        switch (e.kind) {
        case ExprKind::Constant: return is_negative_constant(e) ? kAdd : kPrimary;
        case ExprKind::Unary: return e.op == Op::Not ? kNot : kAdd;
        case ExprKind::Binary:
            // `-a * b` reads as a negation: it needs the parentheses a unary minus needs
            return binary_level(e.op) == kMul && starts_with_minus(e) ? kAdd : binary_level(e.op);
        case ExprKind::If: return kIf;
        case ExprKind::Range: return kRange;
        default: return kPrimary;
        }
    }

    void print(std::string& out, const flat::ExprPtr& e) {
        if (!e) return;
        print(out, *e);
    }

    void operand(std::string& out, const flat::ExprPtr& e, int min_level) {
        if (!e) return;
        if (level(*e) < min_level) {
            out += '(';
            print(out, *e);
            out += ')';
        } else {
            print(out, *e);
        }
    }

    void list(std::string& out, const std::vector<flat::ExprPtr>& args, std::size_t from = 0) {
        for (std::size_t i = from; i < args.size(); ++i) {
            if (i > from) out += ", ";
            print(out, args[i]);
        }
    }

    void print(std::string& out, const Expr& e) {
        switch (e.kind) {
        case ExprKind::Constant:
            out += e.value ? to_string(*e.value, names_.enum_types()) : "?";
            return;
        case ExprKind::Var: out += names_.variable_name(e.index); return;
        case ExprKind::Local: out += names_.local_name(e.index); return;
        case ExprKind::Iterator: out += names_.iterator_name(e.index); return;
        case ExprKind::Time: out += "time"; return;
        case ExprKind::Colon: out += ':'; return;
        case ExprKind::Unary:
            if (e.op == Op::Not) {
                out += "not ";
                operand(out, arg(e, 0), kRelation);
            } else {
                out += '-';
                operand(out, arg(e, 0), kMul);
            }
            return;
        case ExprKind::Binary: binary(out, e); return;
        case ExprKind::If: if_expr(out, e); return;
        case ExprKind::Call: call(out, e); return;
        case ExprKind::Array:
            out += '{';
            list(out, e.args);
            out += '}';
            return;
        case ExprKind::Index: {
            const flat::ExprPtr& base = arg(e, 0);
            if (base && base->kind == ExprKind::Call)
                print(out, *base);
            else
                operand(out, base, kPrimary);
            out += '[';
            list(out, e.args, 1);
            out += ']';
            return;
        }
        case ExprKind::Range:
            operand(out, arg(e, 0), kOr);
            if (arg(e, 1)) {
                out += ':';
                operand(out, arg(e, 1), kOr);
            }
            out += ':';
            operand(out, arg(e, 2), kOr);
            return;
        case ExprKind::Reduction: reduction(out, e); return;
        case ExprKind::Tuple:
            out += '(';
            list(out, e.args);
            out += ')';
            return;
        }
    }

private:
    static const flat::ExprPtr& arg(const Expr& e, std::size_t i) {
        static const flat::ExprPtr none;
        return i < e.args.size() ? e.args[i] : none;
    }

    void binary(std::string& out, const Expr& e) {
        int l = binary_level(e.op);
        const flat::ExprPtr& a = arg(e, 0);
        const flat::ExprPtr& b = arg(e, 1);
        int left_min = l, right_min = l + 1;
        if (l == kPow || l == kRelation) left_min = l + 1;
        // `-k * x`: a negation as the left factor is printed bare (same value either way)
        bool bare_neg = l == kMul && a && starts_with_minus(*a);
        if (bare_neg) {
            print(out, *a);
        } else {
            operand(out, a, left_min);
        }
        out += ' ';
        out += op_text(e.op);
        out += ' ';
        operand(out, b, right_min);
    }

    void if_expr(std::string& out, const Expr& e) {
        std::size_t n = e.args.size();
        for (std::size_t i = 0; i + 1 < n; i += 2) {
            out += i == 0 ? "if " : " elseif ";
            operand(out, e.args[i], kRange);
            out += " then ";
            operand(out, e.args[i + 1], kRange);
        }
        out += " else ";
        if (n) print(out, e.args[n - 1]);
    }

    void call(std::string& out, const Expr& e) {
        if (e.builtin == flat::Builtin::None) {
            out += names_.function_name(e.index);
        } else {
            out += builtin_name(e.builtin);
        }
        out += '(';
        const auto& params = builtin_params(e.builtin);
        bool named = false, first = true;
        for (std::size_t i = 0; i < e.args.size(); ++i) {
            if (!e.args[i]) {
                named = true;
                continue;
            }
            if (!first) out += ", ";
            first = false;
            if (named && e.builtin != flat::Builtin::None && i < params.size() &&
                !params[i].ends_with("...")) {
                out += params[i];
                out += " = ";
            }
            print(out, e.args[i]);
        }
        out += ')';
    }

    void reduction(std::string& out, const Expr& e) {
        bool ctor = e.builtin == flat::Builtin::ArrayCtor;
        if (ctor) {
            out += '{';
        } else {
            out += builtin_name(e.builtin);
            out += '(';
        }
        print(out, arg(e, 0));
        for (std::size_t k = 1; k < e.args.size(); ++k) {
            out += k == 1 ? " for " : ", ";
            out += names_.iterator_name(e.index + static_cast<std::int32_t>(k - 1));
            out += " in ";
            print(out, e.args[k]);
        }
        out += ctor ? '}' : ')';
    }

    const NameContext& names_;
};

std::string type_name(const flat::FunctionVar& v, const NameContext& names) {
    switch (v.type) {
    case ScalarType::Real: return "Real";
    case ScalarType::Integer: return "Integer";
    case ScalarType::Boolean: return "Boolean";
    case ScalarType::String: return "String";
    case ScalarType::Enumeration: {
        const auto* enums = names.enum_types();
        if (enums && v.enum_type >= 0 && static_cast<std::size_t>(v.enum_type) < enums->size())
            return (*enums)[static_cast<std::size_t>(v.enum_type)].name;
        return "enumeration";
    }
    }
    return "?";
}

void pad(std::ostream& out, int indent) {
    for (int i = 0; i < indent; ++i) out << ' ';
}

}  // namespace

std::string to_string(const flat::Expr& e, const NameContext& names) {
    std::string out;
    Printer(names).print(out, e);
    return out;
}

void print_statements(std::ostream& out, const std::vector<flat::Statement>& body,
                      const NameContext& names, int indent) {
    auto text = [&](const flat::ExprPtr& e) { return e ? to_string(*e, names) : std::string(); };
    for (const flat::Statement& s : body) {
        pad(out, indent);
        switch (s.kind) {
        case flat::StatementKind::Assign:
            out << text(s.lhs) << " := " << text(s.rhs) << ";\n";
            break;
        case flat::StatementKind::Call: out << text(s.rhs) << ";\n"; break;
        case flat::StatementKind::If:
            for (std::size_t i = 0; i < s.branches.size(); ++i) {
                const auto& b = s.branches[i];
                if (i) pad(out, indent);
                if (!b.condition)
                    out << "else\n";
                else
                    out << (i == 0 ? "if " : "elseif ") << text(b.condition) << " then\n";
                print_statements(out, b.body, names, indent + 2);
            }
            pad(out, indent);
            out << "end if;\n";
            break;
        case flat::StatementKind::For:
            out << "for " << names.local_name(s.iterator) << " in " << text(s.rhs) << " loop\n";
            print_statements(out, s.body, names, indent + 2);
            pad(out, indent);
            out << "end for;\n";
            break;
        case flat::StatementKind::While:
            out << "while " << text(s.rhs) << " loop\n";
            print_statements(out, s.body, names, indent + 2);
            pad(out, indent);
            out << "end while;\n";
            break;
        case flat::StatementKind::Break: out << "break;\n"; break;
        case flat::StatementKind::Return: out << "return;\n"; break;
        case flat::StatementKind::Assert:
            out << "assert(" << text(s.rhs) << ", " << text(s.message);
            if (s.level) out << ", " << text(s.level);
            out << ");\n";
            break;
        case flat::StatementKind::Terminate:
            out << "terminate(" << text(s.message) << ");\n";
            break;
        case flat::StatementKind::When:
            for (std::size_t i = 0; i < s.branches.size(); ++i) {
                if (i) pad(out, indent);
                out << (i == 0 ? "when " : "elsewhen ") << text(s.branches[i].condition)
                    << " then\n";
                print_statements(out, s.branches[i].body, names, indent + 2);
            }
            pad(out, indent);
            out << "end when;\n";
            break;
        case flat::StatementKind::Reinit:
            out << "reinit(" << text(s.lhs) << ", " << text(s.rhs) << ");\n";
            break;
        }
    }
}

void print_function(std::ostream& out, const flat::Function& fn, const NameContext& names,
                    int indent) {
    pad(out, indent);
    out << (fn.impure ? "impure function " : "function ") << fn.name << '\n';
    auto declare = [&](const flat::FunctionVar& v) {
        pad(out, indent + 2);
        if (v.role == flat::FunctionVar::Role::Input) out << "input ";
        if (v.role == flat::FunctionVar::Role::Output) out << "output ";
        out << type_name(v, names) << ' ' << v.name;
        if (!v.dims.empty()) {
            out << '[';
            for (std::size_t i = 0; i < v.dims.size(); ++i) {
                if (i) out << ", ";
                out << (v.dims[i] ? to_string(*v.dims[i], names) : ":");
            }
            out << ']';
        }
        if (v.default_value) out << " = " << to_string(*v.default_value, names);
        out << ";\n";
    };
    for (const flat::FunctionVar& v : fn.locals)
        if (v.role != flat::FunctionVar::Role::Protected) declare(v);
    bool any_protected = false;
    for (const flat::FunctionVar& v : fn.locals) {
        if (v.role != flat::FunctionVar::Role::Protected) continue;
        if (!any_protected) {
            pad(out, indent);
            out << "protected\n";
            any_protected = true;
        }
        declare(v);
    }
    pad(out, indent);
    out << "algorithm\n";
    print_statements(out, fn.body, names, indent + 2);
    pad(out, indent);
    out << "end " << fn.name << ";\n";
}

}  // namespace lbrm::expr
