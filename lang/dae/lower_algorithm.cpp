// Lowering, part 3: algorithm sections (Modelica 11.1).
//
// An algorithm section becomes a synthesized function `$algorithm_k` whose inputs are the
// variables it reads (and the values of the DAE operators it uses: der(x), pre(x), time,
// sample(...), ... each as one input, since a function cannot contain them) and whose outputs
// are the variables it assigns; the section is then the equations `v_o = $algorithm_k(...)[o]`.
// So an algorithm is one multi-variable block of fixed causality, and index reduction can
// differentiate it as any function.
//
// Modelica 11.1.2: at the start of the section an assigned variable holds its start value if it
// is continuous, its pre value if discrete. The synthesized outputs start from those (the pre
// value as an extra input). Left out, with R005 / R001: when-statements (an algorithm is one
// call here, evaluated continuously), and assignments to subscripted elements with run-time
// subscripts (the target set would not be known statically).
#include "lang/dae/lower_context.hpp"

#include "lang/expr/builder.hpp"

#include <fmt/format.h>

#include <map>

namespace lbrm::dae::detail {

using flat::ExprKind;
using symbolic::kNoNode;

namespace {

bool is_dynamic(const flat::Expr& e) {
    if (e.kind == ExprKind::Time) return true;
    if (e.kind != ExprKind::Call) return false;
    switch (e.builtin) {
    case flat::Builtin::Der:
    case flat::Builtin::Pre:
    case flat::Builtin::Edge:
    case flat::Builtin::Change:
    case flat::Builtin::Sample:
    case flat::Builtin::Initial:
    case flat::Builtin::Terminal:
    case flat::Builtin::Delay: return true;
    default: return false;
    }
}

const flat::Statement* find_when(const std::vector<flat::Statement>& body) {
    for (const auto& s : body) {
        if (s.kind == flat::StatementKind::When) return &s;
        if (const flat::Statement* w = find_when(s.body)) return w;
        for (const auto& b : s.branches)
            if (const flat::Statement* w = find_when(b.body)) return w;
    }
    return nullptr;
}

class AlgorithmBuilder {
public:
    AlgorithmBuilder(Lowerer& low) : low_(low) {}

    struct Input {
        std::string name;
        flat::ScalarType type = flat::ScalarType::Real;
        std::int32_t enum_type = -1;
        NodeId argument = kNoNode;
    };
    std::vector<std::int32_t> assigned;  // flat variables, in order of first assignment
    std::vector<Input> inputs;
    bool ok = true;

    // ---- pass 1: targets, reads and dynamic subexpressions
    void collect(const std::vector<flat::Statement>& body) {
        for (const auto& s : body) {
            if (s.kind == flat::StatementKind::Assign) target(s.lhs, s.span);
            if (s.kind != flat::StatementKind::Assign) read(s.lhs.get());
            read(s.rhs.get());
            read(s.message.get());
            read(s.level.get());
            collect(s.body);
            for (const auto& b : s.branches) {
                read(b.condition.get());
                collect(b.body);
            }
        }
    }
    void finish_inputs() {
        // the start of each assigned variable: pre value (discrete) or start value (continuous)
        for (std::int32_t v : assigned) {
            std::int32_t s = low_.system.symbol_of_variable[static_cast<std::size_t>(v)];
            const Symbol& sym = low_.system.symbols[static_cast<std::size_t>(s)];
            if (sym.kind != SymbolKind::Discrete) continue;
            NodeId x = low_.system.dag.symbol(s);
            pre_input_[v] = add_input("pre(" + sym.name + ")", sym.type,
                                      low_.system.model.variables[static_cast<std::size_t>(v)].enum_type,
                                      low_.system.dag.event(symbolic::EventOp::Pre,
                                                            std::span<const NodeId>(&x, 1)));
        }
    }

    // ---- pass 2: the function body over local slots
    std::int32_t output_slot(std::int32_t var) const {
        return static_cast<std::int32_t>(inputs.size()) + output_.at(var);
    }
    std::int32_t pre_input(std::int32_t var) const {
        auto it = pre_input_.find(var);
        return it == pre_input_.end() ? -1 : it->second;
    }
    flat::ExprPtr rewrite(const flat::ExprPtr& e) {
        if (!e) return e;
        if (auto it = dynamic_input_.find(e.get()); it != dynamic_input_.end())
            return expr::local(it->second, e->span);
        if (e->kind == ExprKind::Var) {
            if (output_.count(e->index)) return expr::local(output_slot(e->index), e->span);
            if (auto it = var_input_.find(e->index); it != var_input_.end())
                return expr::local(it->second, e->span);
            if (const auto& v = low_.params.value(e->index)) return expr::constant(*v, e->span);
            return e;  // reported in pass 1
        }
        if (e->args.empty()) return e;
        std::vector<flat::ExprPtr> args;
        args.reserve(e->args.size());
        for (const auto& a : e->args) args.push_back(rewrite(a));
        return expr::with_args(*e, std::move(args));
    }
    std::vector<flat::Statement> rewrite(const std::vector<flat::Statement>& body) {
        std::vector<flat::Statement> out;
        out.reserve(body.size());
        for (const auto& s : body) {
            flat::Statement r = s;
            r.lhs = rewrite(s.lhs);
            r.rhs = rewrite(s.rhs);
            r.message = rewrite(s.message);
            r.level = rewrite(s.level);
            r.body = rewrite(s.body);
            for (auto& b : r.branches) {
                b.condition = rewrite(b.condition);
                b.body = rewrite(b.body);
            }
            out.push_back(std::move(r));
        }
        return out;
    }

private:
    std::int32_t add_input(std::string name, flat::ScalarType type, std::int32_t enum_type,
                           NodeId argument) {
        inputs.push_back(Input{std::move(name), type, enum_type, argument});
        return static_cast<std::int32_t>(inputs.size() - 1);
    }
    void target(const flat::ExprPtr& lhs, syntax::Span span) {
        if (!lhs) return;
        if (lhs->kind == ExprKind::Tuple) {
            for (const auto& a : lhs->args)
                if (a) target(a, span);
            return;
        }
        if (lhs->kind != ExprKind::Var) {
            low_.unsupported(lhs->span.valid() ? lhs->span : span,
                             "unsupported: an assignment target in an algorithm section that is "
                             "not a variable (a run-time subscript)");
            ok = false;
            return;
        }
        std::int32_t s = low_.system.symbol_of_variable[static_cast<std::size_t>(lhs->index)];
        if (s < 0) {
            low_.unsupported(lhs->span, fmt::format("unsupported: assignment to `{}` in an "
                                                    "algorithm section",
                                                    low_.system.model.variables[static_cast<std::size_t>(lhs->index)].name));
            ok = false;
            return;
        }
        if (output_.emplace(lhs->index, static_cast<std::int32_t>(assigned.size())).second)
            assigned.push_back(lhs->index);
    }
    void read(const flat::Expr* e) {
        if (!e) return;
        if (is_dynamic(*e)) {
            if (dynamic_input_.count(e)) return;
            NodeId n = low_.scalar(*e);
            if (n == kNoNode) {
                ok = false;
                return;
            }
            bool boolean = e->kind == ExprKind::Call && e->builtin != flat::Builtin::Der &&
                           e->builtin != flat::Builtin::Delay && e->builtin != flat::Builtin::Pre;
            flat::ScalarType t = boolean ? flat::ScalarType::Boolean : flat::ScalarType::Real;
            std::int32_t et = -1;
            if (e->builtin == flat::Builtin::Pre && !e->args.empty() && e->args[0] &&
                e->args[0]->kind == ExprKind::Var) {
                const auto& v = low_.system.model.variables[static_cast<std::size_t>(e->args[0]->index)];
                t = v.type;
                et = v.enum_type;
            }
            dynamic_input_[e] = add_input(fmt::format("$in{}", inputs.size() + 1), t, et, n);
            return;
        }
        if (e->kind == ExprKind::Var) {
            const auto vi = static_cast<std::size_t>(e->index);
            if (output_.count(e->index) || var_input_.count(e->index)) return;
            std::int32_t s = low_.system.symbol_of_variable[vi];
            const auto& var = low_.system.model.variables[vi];
            if (s < 0) {
                if (!low_.params.value(e->index)) {
                    low_.unsupported(e->span, fmt::format("unsupported: the String variable `{}` "
                                                          "in an algorithm section",
                                                          var.name));
                    ok = false;
                }
                return;
            }
            // a variable read before its first assignment in program order is still an input
            // only if never assigned; assigned ones are outputs (collected below, so defer)
            pending_reads_.push_back(e->index);
            return;
        }
        for (const auto& a : e->args) read(a.get());
    }

public:
    /// Reads of variables that turned out not to be assigned become inputs.
    void resolve_reads() {
        for (std::int32_t v : pending_reads_) {
            if (output_.count(v) || var_input_.count(v)) continue;
            std::int32_t s = low_.system.symbol_of_variable[static_cast<std::size_t>(v)];
            const auto& var = low_.system.model.variables[static_cast<std::size_t>(v)];
            var_input_[v] = add_input(var.name, var.type, var.enum_type, low_.system.dag.symbol(s));
        }
    }

private:
    Lowerer& low_;
    std::map<std::int32_t, std::int32_t> output_;     // flat variable -> output position
    std::map<std::int32_t, std::int32_t> var_input_;  // flat variable -> input slot
    std::map<std::int32_t, std::int32_t> pre_input_;  // assigned discrete variable -> input slot
    std::map<const flat::Expr*, std::int32_t> dynamic_input_;
    std::vector<std::int32_t> pending_reads_;
};

}  // namespace

void Lowerer::lower_algorithm(const flat::Equation& eq, std::int32_t source,
                              std::vector<ScalarEquation>& out) {
    if (const flat::Statement* w = find_when(eq.statements)) {
        diags.error("R005", w->span, "unsupported: when-statement in an algorithm section");
        return;
    }
    AlgorithmBuilder b(*this);
    b.collect(eq.statements);
    if (!b.ok) return;
    b.resolve_reads();
    if (b.assigned.empty()) {
        // nothing computed: only its assertions matter
        for (const auto& s : eq.statements) {
            if (s.kind != flat::StatementKind::Assert) {
                unsupported(s.span, "unsupported: an algorithm section that assigns no variable "
                                    "and does more than assert");
                return;
            }
            NodeId c = scalar(*s.rhs);
            if (c == kNoNode) return;
            if (eq.initial) {  // checked at initialization only: initial() or c
                NodeId ops[] = {system.dag.event(symbolic::EventOp::Initial, {}), c};
                ops[0] = system.dag.logical_not(ops[0]);
                c = system.dag.logical_or(ops);
            }
            system.assertions.push_back(Assertion{c, s.message, s.level, s.span});
        }
        return;
    }
    b.finish_inputs();

    flat::Function fn;
    fn.name = fmt::format("$algorithm_{}", algorithm_count_++);
    fn.span = eq.span;
    for (const auto& in : b.inputs) {
        flat::FunctionVar v;
        v.name = in.name;
        v.type = in.type;
        v.enum_type = in.enum_type;
        v.role = flat::FunctionVar::Role::Input;
        v.span = eq.span;
        fn.inputs.push_back(static_cast<std::int32_t>(fn.locals.size()));
        fn.locals.push_back(std::move(v));
    }
    for (std::int32_t var : b.assigned) {
        const auto& fv = system.model.variables[static_cast<std::size_t>(var)];
        const Symbol& sym =
            system.symbols[static_cast<std::size_t>(system.symbol_of_variable[static_cast<std::size_t>(var)])];
        flat::FunctionVar v;
        v.name = fv.name;
        v.type = fv.type;
        v.enum_type = fv.enum_type;
        v.role = flat::FunctionVar::Role::Output;
        v.span = fv.span;
        if (std::int32_t pre = b.pre_input(var); pre >= 0) v.default_value = expr::local(pre);
        else if (fv.type == flat::ScalarType::Real)
            v.default_value = expr::real(sym.start.value_or(0.0));
        fn.outputs.push_back(static_cast<std::int32_t>(fn.locals.size()));
        fn.locals.push_back(std::move(v));
    }
    fn.body = b.rewrite(eq.statements);
    const auto fi = static_cast<std::int32_t>(system.model.functions.size());
    system.model.functions.push_back(std::move(fn));

    std::vector<NodeId> args;
    args.reserve(b.inputs.size());
    for (const auto& in : b.inputs) args.push_back(in.argument);
    for (std::size_t o = 0; o < b.assigned.size(); ++o) {
        std::int32_t s = system.symbol_of_variable[static_cast<std::size_t>(b.assigned[o])];
        ScalarEquation se;
        se.residual = system.dag.sub(system.dag.symbol(s),
                                     system.dag.call(fi, static_cast<std::int32_t>(o), 0, args));
        se.span = eq.span;
        se.origin = eq.origin;
        se.source = source;
        out.push_back(std::move(se));
    }
}

}  // namespace lbrm::dae::detail
