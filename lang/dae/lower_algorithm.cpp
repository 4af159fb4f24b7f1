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
// value as an extra input). An array target `{x[1], x[2]} := f(...)` (what scalarization makes
// of `x := f(...)`) goes through a protected array local of the function: `tmp := f(...);
// x[1] := tmp[1]; ...`.
//
// Top-level when-statements become when-clauses (lower_when_statement.cpp); the other
// statements of the section are lowered as above, or, if they assign nothing (asserts,
// if-statements of asserts, empty ones), become assertions. Left out (R001): a section in which
// a statement reads a variable before a when-statement further down assigns it (or a
// when-statement one that a later ordinary statement assigns), since the value it sees is the
// pre/start value, not the current one; a variable assigned both inside and outside
// when-statements (or in two of them); assignments to subscripted elements with run-time
// subscripts (the target set would not be known statically).
#include "lang/dae/lower_context.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/scalarize.hpp"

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

/// Flat variables `e` reads (not inside pre(), whose value is the same wherever it is read).
void read_variables(const flat::Expr* e, std::vector<std::int32_t>& out) {
    if (!e) return;
    if (e->kind == ExprKind::Var) out.push_back(e->index);
    if (e->kind == ExprKind::Call && e->builtin == flat::Builtin::Pre) return;
    for (const auto& a : e->args) read_variables(a.get(), out);
}

void statement_reads(const std::vector<flat::Statement>& body, std::vector<std::int32_t>& out) {
    for (const auto& s : body) {
        if (s.kind != flat::StatementKind::Assign) read_variables(s.lhs.get(), out);
        read_variables(s.rhs.get(), out);
        read_variables(s.message.get(), out);
        read_variables(s.level.get(), out);
        statement_reads(s.body, out);
        for (const auto& b : s.branches) {
            read_variables(b.condition.get(), out);
            statement_reads(b.body, out);
        }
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
    /// Protected array locals for array targets, after the inputs and outputs.
    struct Temporary {
        flat::ScalarType type = flat::ScalarType::Real;
        std::int32_t enum_type = -1;
        std::vector<std::int64_t> dims;
    };
    std::vector<Temporary> temporaries;

    /// An assignment target: an array of variables becomes a temporary, copied into the
    /// variables' output slots by the statements appended to `after`.
    flat::ExprPtr rewrite_target(const flat::ExprPtr& t, std::vector<flat::Statement>& after,
                                 syntax::Span span) {
        if (!t || t->kind != ExprKind::Array) return rewrite(t);
        const auto elements = expr::array_elements(t);
        Temporary tmp;
        tmp.dims = expr::array_shape(*t);
        if (!elements.empty() && elements[0]->kind == ExprKind::Var) {
            const auto& v = low_.system.model.variables[static_cast<std::size_t>(elements[0]->index)];
            tmp.type = v.type;
            tmp.enum_type = v.enum_type;
        }
        const auto slot = static_cast<std::int32_t>(inputs.size() + assigned.size() + temporaries.size());
        for (std::size_t j = 0; j < elements.size(); ++j) {
            std::vector<flat::ExprPtr> subs(tmp.dims.size());
            std::size_t rest = j;
            for (std::size_t d = tmp.dims.size(); d-- > 0;) {
                const auto n = static_cast<std::size_t>(tmp.dims[d]);
                subs[d] = expr::integer(static_cast<std::int64_t>(rest % n + 1), span);
                rest /= n;
            }
            flat::Statement copy;
            copy.kind = flat::StatementKind::Assign;
            copy.span = span;
            copy.lhs = rewrite(elements[j]);
            copy.rhs = expr::index(expr::local(slot, span), std::move(subs), span);
            after.push_back(std::move(copy));
        }
        temporaries.push_back(std::move(tmp));
        return expr::local(slot, span);
    }

    std::vector<flat::Statement> rewrite(const std::vector<flat::Statement>& body) {
        std::vector<flat::Statement> out;
        out.reserve(body.size());
        for (const auto& s : body) {
            flat::Statement r = s;
            std::vector<flat::Statement> after;
            if (s.kind == flat::StatementKind::Assign && s.lhs && s.lhs->kind == ExprKind::Tuple) {
                std::vector<flat::ExprPtr> targets;
                for (const auto& t : s.lhs->args) targets.push_back(rewrite_target(t, after, s.span));
                r.lhs = expr::tuple(std::move(targets), s.lhs->span);
            } else if (s.kind == flat::StatementKind::Assign) {
                r.lhs = rewrite_target(s.lhs, after, s.span);
            } else {
                r.lhs = rewrite(s.lhs);
            }
            r.rhs = rewrite(s.rhs);
            r.message = rewrite(s.message);
            r.level = rewrite(s.level);
            r.body = rewrite(s.body);
            for (auto& b : r.branches) {
                b.condition = rewrite(b.condition);
                b.body = rewrite(b.body);
            }
            out.push_back(std::move(r));
            for (auto& a : after) out.push_back(std::move(a));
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
        if (lhs->kind == ExprKind::Tuple || lhs->kind == ExprKind::Array) {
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

bool Lowerer::lower_checks(const std::vector<flat::Statement>& body, NodeId guard) {
    symbolic::Dag& dag = system.dag;
    for (const auto& s : body) {
        switch (s.kind) {
        case flat::StatementKind::Assert:
            if (!s.rhs) return false;
            add_guarded_assertion(*s.rhs, s.message, s.level, s.span, guard);
            break;
        case flat::StatementKind::If: {
            NodeId none_before = kNoNode;  // no earlier branch was taken
            for (const auto& b : s.branches) {
                NodeId c = kNoNode;
                if (b.condition) {
                    c = scalar(*b.condition);
                    if (c == kNoNode) return false;
                }
                std::vector<NodeId> parts;
                for (NodeId p : {guard, none_before, c})
                    if (p != kNoNode) parts.push_back(p);
                if (!lower_checks(b.body, parts.empty() ? kNoNode : dag.logical_and(parts)))
                    return false;
                if (!b.condition) break;
                NodeId nc = dag.logical_not(c);
                NodeId ops[] = {none_before, nc};
                none_before = none_before == kNoNode ? nc : dag.logical_and(ops);
            }
            break;
        }
        case flat::StatementKind::Terminate:
            unsupported(s.span, "unsupported: `terminate` outside a when-statement");
            return false;
        default:
            unsupported(s.span, "unsupported: an algorithm section that assigns no variable and "
                                "has statements other than assert and if");
            return false;
        }
    }
    return true;
}

void Lowerer::lower_algorithm(const flat::Equation& eq, std::int32_t source,
                              std::vector<ScalarEquation>& out) {
    const auto& stmts = eq.statements;
    std::vector<std::size_t> whens;  // positions of the top-level when-statements
    for (std::size_t i = 0; i < stmts.size(); ++i) {
        const flat::Statement& s = stmts[i];
        if (s.kind == flat::StatementKind::When) {
            whens.push_back(i);
            continue;
        }
        const flat::Statement* w = find_when(s.body);
        for (const auto& b : s.branches)
            if (!w) w = find_when(b.body);
        if (w) {
            diags.error("R005", w->span,
                        "a when-statement must not be nested in another statement (Modelica "
                        "11.2.7)");
            return;
        }
    }
    if (whens.empty()) {
        lower_statements(stmts, eq, source, out);
        return;
    }
    if (eq.initial) {
        diags.error("R005", stmts[whens[0]].span,
                    "a when-statement is not allowed in an initial algorithm section");
        return;
    }
    // which statement assigns each variable: one when-statement, or only ordinary statements
    const auto& vars = system.model.variables;
    std::unordered_map<std::int32_t, std::size_t> when_owner, first_plain;
    std::vector<std::int32_t> targets;
    std::vector<flat::Statement> plain;  // the ordinary statements, in order
    bool ok = true;
    for (std::size_t i = 0; i < stmts.size() && ok; ++i) {
        targets.clear();
        const bool is_when = stmts[i].kind == flat::StatementKind::When;
        if (is_when) {
            for (const auto& b : stmts[i].branches) statement_targets(b.body, targets);
        } else {
            statement_targets(std::vector<flat::Statement>{stmts[i]}, targets);
            plain.push_back(stmts[i]);
        }
        for (std::int32_t v : targets) {
            auto w = when_owner.find(v);
            auto p = first_plain.find(v);
            if ((w != when_owner.end() && (!is_when || w->second != i)) ||
                (is_when && p != first_plain.end())) {
                unsupported(stmts[i].span,
                            fmt::format("unsupported: `{}` is assigned {} in one algorithm section",
                                        vars[static_cast<std::size_t>(v)].name,
                                        is_when && w != when_owner.end()
                                            ? "in two when-statements"
                                            : "both inside and outside a when-statement"));
                ok = false;
                break;
            }
            if (is_when) when_owner.emplace(v, i);
            else first_plain.emplace(v, i);
        }
    }
    if (!ok) return;
    // a read before the statement that assigns the variable would see its pre/start value
    std::vector<std::int32_t> reads;
    for (std::size_t i = 0; i < stmts.size() && ok; ++i) {
        reads.clear();
        const bool is_when = stmts[i].kind == flat::StatementKind::When;
        statement_reads(std::vector<flat::Statement>{stmts[i]}, reads);
        for (std::int32_t v : reads) {
            const auto& owners = is_when ? first_plain : when_owner;
            auto o = owners.find(v);
            if (o != owners.end() && o->second > i) {
                unsupported(stmts[i].span,
                            fmt::format("unsupported: `{}` is read here before a later {} of the "
                                        "same algorithm section assigns it",
                                        vars[static_cast<std::size_t>(v)].name,
                                        is_when ? "statement" : "when-statement"));
                ok = false;
                break;
            }
        }
    }
    if (!ok) return;
    for (std::size_t w : whens) {
        // variables of this and later when-statements read as pre(v) (a section starts from the
        // pre values of the discrete variables it assigns); earlier ones as their new values
        std::vector<std::int32_t> as_pre;
        for (const auto& [v, owner] : when_owner)
            if (owner >= w) as_pre.push_back(v);
        lower_when_statement(stmts[w], as_pre);
    }
    if (!plain.empty()) lower_statements(plain, eq, source, out);
}

void Lowerer::lower_statements(const std::vector<flat::Statement>& stmts, const flat::Equation& eq,
                               std::int32_t source, std::vector<ScalarEquation>& out) {
    AlgorithmBuilder b(*this);
    b.collect(stmts);
    if (!b.ok) return;
    b.resolve_reads();
    if (b.assigned.empty()) {
        // nothing computed: only its assertions matter (an initial section's at initialization)
        lower_checks(stmts, eq.initial ? system.dag.event(symbolic::EventOp::Initial, {}) : kNoNode);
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
    fn.body = b.rewrite(stmts);
    for (const auto& t : b.temporaries) {
        flat::FunctionVar v;
        v.name = fmt::format("$tmp{}", fn.locals.size());
        v.type = t.type;
        v.enum_type = t.enum_type;
        v.role = flat::FunctionVar::Role::Protected;
        v.span = eq.span;
        for (std::int64_t d : t.dims) v.dims.push_back(expr::integer(d));
        fn.locals.push_back(std::move(v));
    }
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
