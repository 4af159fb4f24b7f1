// Lowering, the driver and the equations: flat model -> equation system (lower.hpp).
//
// Order: the variables assigned in when-clauses are found first (a Real assigned there is
// discrete-time, Modelica 3.8.3), then the symbols and folded parameters
// (lower_parameters.cpp), then every flat equation in order:
// - `lhs = rhs`: one residual lhs - rhs per scalar element; `(a, b) = f(x)` one per target
//   element on the Call nodes of output k.
// - if-equations: one residual per position, `if c1 then r1 elseif ... else rn`; an assert
//   inside a branch holds only while that branch is active.
// - when-equations: a WhenClause (assignments `v := e`, reinits); a vector condition `{c1, c2}`
//   fires when any element becomes true, so it is `edge(c1) or edge(c2)` (the edge dropped for
//   elements that are already instants: initial(), sample(), edge(), change()).
// - assert: an Assertion (an initial-equation assert is guarded by `initial()`).
// - algorithm sections: lower_algorithm.cpp.
// Initial equations and algorithms go to `initial_equations`.
#include "lang/dae/lower.hpp"

#include "lang/dae/lower_context.hpp"
#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <functional>
#include <map>

namespace lbrm::dae {

namespace detail {

using flat::ExprKind;
using symbolic::kNoNode;

Lowerer::Lowerer(EquationSystem& sys, syntax::Diagnostics& d)
    : system(sys), diags(d), params(sys.model), types(sys.model, params), rules(sys),
      assigned_in_when(sys.model.variables.size(), 0) {}

// ---- derivative rules ------------------------------------------------------------------------

std::optional<std::int32_t> SystemDerivativeRules::time_derivative(std::int32_t s) {
    switch (system_.symbols[static_cast<std::size_t>(s)].kind) {
    case SymbolKind::Unknown:
    case SymbolKind::Derivative:
    case SymbolKind::Input: return system_.derivative_symbol(s);
    case SymbolKind::Discrete:
    case SymbolKind::Parameter: break;
    }
    return std::nullopt;
}

bool SystemDerivativeRules::is_discrete(std::int32_t s) const {
    auto k = system_.symbols[static_cast<std::size_t>(s)].kind;
    return k == SymbolKind::Discrete || k == SymbolKind::Parameter;
}

// ---- when-assigned variables -----------------------------------------------------------------

namespace {

void mark_targets(const flat::Expr* lhs, std::vector<char>& marks) {
    if (!lhs) return;
    if (lhs->kind == ExprKind::Var) {
        if (static_cast<std::size_t>(lhs->index) < marks.size())
            marks[static_cast<std::size_t>(lhs->index)] = 1;
        return;
    }
    if (lhs->kind == ExprKind::Tuple || lhs->kind == ExprKind::Array)
        for (const auto& a : lhs->args) mark_targets(a.get(), marks);
}

void mark_when_body(const std::vector<flat::Equation>& body, std::vector<char>& marks) {
    for (const auto& q : body) {
        if (q.kind == flat::EquationKind::Equal) mark_targets(q.lhs.get(), marks);
        for (const auto& b : q.branches) mark_when_body(b.body, marks);
    }
}

/// False when `e` cannot be Boolean (arithmetic, a Real variable, time): spares typing it.
bool maybe_boolean(const flat::FlatModel& model, const flat::Expr& e) {
    switch (e.kind) {
    case ExprKind::Time: return false;
    case ExprKind::Unary: return e.op == flat::Op::Not;
    case ExprKind::Binary:
        return e.op >= flat::Op::Lt;  // relations, and, or (Modelica has no Boolean arithmetic)
    case ExprKind::Constant: return !e.value || e.value->type == flat::ScalarType::Boolean;
    case ExprKind::Var:
        return static_cast<std::size_t>(e.index) >= model.variables.size() ||
               model.variables[static_cast<std::size_t>(e.index)].type == flat::ScalarType::Boolean;
    default: return true;
    }
}

/// Whether `value()` of `e` is `scalar()` of it: no array, call or function-local form.
bool is_scalar_form(const flat::Expr& e) {
    switch (e.kind) {
    case ExprKind::Var:
    case ExprKind::Time:
    case ExprKind::Unary:
    case ExprKind::Binary:
    case ExprKind::If: return true;
    case ExprKind::Constant: return e.value && e.value->is_scalar();
    case ExprKind::Call:  // builtins from der to String(): scalar-valued
        return e.builtin >= flat::Builtin::Der && e.builtin <= flat::Builtin::StringOf;
    default: return false;
    }
}

bool is_instant(const symbolic::Dag& dag, NodeId n) {
    const symbolic::Node& node = dag.node(n);
    if (node.kind != symbolic::Kind::Event) return false;
    auto op = static_cast<symbolic::EventOp>(node.op);
    return op == symbolic::EventOp::Initial || op == symbolic::EventOp::Sample ||
           op == symbolic::EventOp::Edge || op == symbolic::EventOp::Change;
}

bool contains_initial(const symbolic::Dag& dag, NodeId n) {
    const symbolic::Node& node = dag.node(n);
    if (node.kind == symbolic::Kind::Event)
        return static_cast<symbolic::EventOp>(node.op) == symbolic::EventOp::Initial;
    if (node.kind == symbolic::Kind::Or)
        for (NodeId c : dag.children(n))
            if (contains_initial(dag, c)) return true;
    return false;
}

}  // namespace

void Lowerer::mark_when_assigned() {
    std::vector<std::int32_t> targets;
    for (const auto& eq : system.model.equations) {
        if (eq.kind == flat::EquationKind::When)
            for (const auto& b : eq.branches) mark_when_body(b.body, assigned_in_when);
        if (eq.kind != flat::EquationKind::Algorithm) continue;
        for (const auto& s : eq.statements)  // when-statements are top-level (11.2.7)
            if (s.kind == flat::StatementKind::When)
                for (const auto& b : s.branches) statement_targets(b.body, targets);
    }
    for (std::int32_t v : targets)
        if (v >= 0 && static_cast<std::size_t>(v) < assigned_in_when.size())
            assigned_in_when[static_cast<std::size_t>(v)] = 1;
}

// ---- equations and if-equations --------------------------------------------------------------

bool Lowerer::residuals(const flat::Equation& eq, std::vector<NodeId>& out, NodeId guard) {
    symbolic::Dag& dag = system.dag;
    switch (eq.kind) {
    case flat::EquationKind::Equal: {
        if (!eq.lhs || !eq.rhs) return false;
        if (eq.lhs->kind == ExprKind::Tuple) {
            const flat::Expr& call = *eq.rhs;
            if (call.kind == ExprKind::Constant && !eq.lhs->args.empty()) {
                // the flattener folded a call of constant arguments to its first output
                bool first_only = eq.lhs->args[0] != nullptr;
                for (std::size_t k = 1; k < eq.lhs->args.size(); ++k)
                    first_only = first_only && !eq.lhs->args[k];
                if (first_only) {
                    LoweredValue l, r;
                    if (!value(*eq.lhs->args[0], l) || !value(call, r)) return false;
                    if (l.elements.size() != r.elements.size()) {
                        unsupported(eq.span, "unsupported: the sides of the tuple equation have "
                                             "different sizes");
                        return false;
                    }
                    for (std::size_t j = 0; j < l.elements.size(); ++j)
                        out.push_back(dag.sub(l.elements[j], r.elements[j]));
                    return true;
                }
                unsupported(eq.span, "unsupported: a tuple equation whose function call was folded "
                                     "to one value before lowering (its other outputs are lost)");
                return false;
            }
            if (call.kind != ExprKind::Call || call.builtin != flat::Builtin::None) {
                unsupported(eq.span, "unsupported: a tuple equation whose right side is not a "
                                     "function call");
                return false;
            }
            if (eq.lhs->args.empty()) {
                // `f(x);` as an equation: a pure call without used outputs has no effect
                if (system.model.functions[static_cast<std::size_t>(call.index)].impure) {
                    unsupported(eq.span, "unsupported: an impure function called as an equation");
                    return false;
                }
                return true;
            }
            for (std::size_t k = 0; k < eq.lhs->args.size(); ++k) {
                const auto& target = eq.lhs->args[k];
                if (!target) continue;
                LoweredValue l, r;
                if (!value(*target, l)) return false;
                if (!call_outputs(call, static_cast<std::int32_t>(k), r)) return false;
                if (l.elements.size() != r.elements.size()) {
                    unsupported(eq.span, fmt::format("output {} has {} elements, its target {}",
                                                     k + 1, r.elements.size(), l.elements.size()));
                    return false;
                }
                for (std::size_t j = 0; j < l.elements.size(); ++j)
                    out.push_back(dag.sub(l.elements[j], r.elements[j]));
            }
            return true;
        }
        if (string_valued(*eq.lhs) || string_valued(*eq.rhs)) {
            // the Strings known at compile time were folded before (lower_strings.cpp)
            std::string name = runtime_string(*eq.lhs);
            if (name.empty()) name = runtime_string(*eq.rhs);
            unsupported(eq.span, name.empty()
                                     ? std::string("unsupported: an equation between String "
                                                   "values")
                                     : fmt::format("unsupported: the String variable `{}` "
                                                   "changes at run time (its value is not known "
                                                   "at compile time)",
                                                   name));
            return false;
        }
        // (typing only when needed: a variable on either side makes it an assignment)
        if (eq.lhs->kind != ExprKind::Var && eq.rhs->kind != ExprKind::Var &&
            maybe_boolean(system.model, *eq.lhs))
            if (auto t = type_of(*eq.lhs); t && t->scalar == flat::ScalarType::Boolean) {
                diags.error("R002", eq.span,
                            "a Boolean equation must give a variable its value (`b = ...`)");
                return false;
            }
        if (is_scalar_form(*eq.lhs) && is_scalar_form(*eq.rhs)) {  // most equations
            NodeId l = scalar(*eq.lhs);
            NodeId r = l == kNoNode ? kNoNode : scalar(*eq.rhs);
            if (r == kNoNode) return false;
            out.push_back(dag.sub(l, r));
            return true;
        }
        LoweredValue l, r;
        if (!value(*eq.lhs, l) || !value(*eq.rhs, r)) return false;
        if (l.elements.size() != r.elements.size()) {
            unsupported(eq.span, fmt::format("unsupported: the sides of the equation have {} and "
                                             "{} elements",
                                             l.elements.size(), r.elements.size()));
            return false;
        }
        for (std::size_t j = 0; j < l.elements.size(); ++j)
            out.push_back(dag.sub(l.elements[j], r.elements[j]));
        return true;
    }
    case flat::EquationKind::If: {
        std::vector<NodeId> conditions;
        std::vector<std::vector<NodeId>> lists;
        NodeId none_before = kNoNode;  // no earlier branch was taken
        bool has_else = false;
        for (const auto& b : eq.branches) {
            NodeId c = kNoNode;
            if (b.condition) {
                c = scalar(*b.condition);
                if (c == kNoNode) return false;
            } else {
                has_else = true;
            }
            // the branch is active when its condition holds and no earlier one did
            std::vector<NodeId> parts;
            if (guard != kNoNode) parts.push_back(guard);
            if (none_before != kNoNode) parts.push_back(none_before);
            if (c != kNoNode) parts.push_back(c);
            NodeId active = parts.empty() ? kNoNode : dag.logical_and(parts);
            std::vector<NodeId> list;
            for (const auto& q : b.body)
                if (!residuals(q, list, active)) return false;
            conditions.push_back(c);
            lists.push_back(std::move(list));
            if (c != kNoNode) {
                NodeId nc = dag.logical_not(c);
                NodeId both[] = {none_before, nc};
                none_before = none_before == kNoNode ? nc : dag.logical_and(both);
            }
            if (!b.condition) break;
        }
        if (lists.empty()) return true;
        for (const auto& list : lists)
            if (list.size() != lists[0].size()) {
                diags.error("R003", eq.span,
                            fmt::format("the branches of an if-equation have different numbers of "
                                        "equations ({} and {})",
                                        lists[0].size(), list.size()));
                return false;
            }
        if (!has_else && !lists[0].empty()) {
            diags.error("R003", eq.span,
                        "an if-equation with a non-parameter condition needs an else branch");
            return false;
        }
        for (std::size_t p = 0; p < lists[0].size(); ++p) {
            NodeId r = lists.back()[p];
            for (std::size_t k = lists.size() - 1; k-- > 0;)
                r = dag.if_then_else(conditions[k], lists[k][p], r);
            out.push_back(r);
        }
        return true;
    }
    case flat::EquationKind::Assert: {
        if (!eq.lhs) return false;
        NodeId c = scalar(*eq.lhs);
        if (c == kNoNode) return false;
        if (guard != kNoNode) {
            NodeId ops[] = {dag.logical_not(guard), c};
            c = dag.logical_or(ops);
        }
        system.assertions.push_back(Assertion{c, eq.rhs, eq.level, eq.span});
        return true;
    }
    case flat::EquationKind::Terminate:
        unsupported(eq.span, "unsupported: `terminate` outside a when-equation");
        return false;
    case flat::EquationKind::When:
        unsupported(eq.span, "unsupported: a when-equation inside an if-equation");
        return false;
    case flat::EquationKind::Reinit:
        unsupported(eq.span, "unsupported: `reinit` outside a when-equation");
        return false;
    case flat::EquationKind::Algorithm:
        unsupported(eq.span, "unsupported: an algorithm section inside an if-equation");
        return false;
    }
    return false;
}

// ---- when-equations --------------------------------------------------------------------------

namespace {

/// What one when-branch (or one branch of an if-equation inside it) does.
struct WhenActions {
    std::vector<std::pair<std::int32_t, NodeId>> assignments, reinits;
    std::vector<syntax::Span> assignment_spans, reinit_spans;
    std::vector<Termination> terminations;
};

/// `a and b` where kNoNode stands for true.
NodeId both(symbolic::Dag& dag, NodeId a, NodeId b) {
    if (a == kNoNode) return b;
    if (b == kNoNode) return a;
    NodeId ops[] = {a, b};
    return dag.logical_and(ops);
}

}  // namespace

NodeId Lowerer::when_condition(const flat::ExprPtr& c) {
    symbolic::Dag& dag = system.dag;
    if (c->kind != ExprKind::Array) return scalar(*c);
    std::vector<NodeId> any;
    for (const auto& el : expr::array_elements(c)) {
        NodeId x = scalar(*el);
        if (x == kNoNode) return kNoNode;
        if (!is_instant(dag, x)) x = dag.event(symbolic::EventOp::Edge, std::span(&x, 1));
        any.push_back(x);
    }
    return dag.logical_or(any);
}

NodeId Lowerer::fired(NodeId condition) {
    symbolic::Dag& dag = system.dag;
    bool instant = is_instant(dag, condition);
    if (!instant && dag.node(condition).kind == symbolic::Kind::Or) {
        instant = true;
        for (NodeId c : dag.children(condition)) instant = instant && is_instant(dag, c);
    }
    return instant ? condition : dag.event(symbolic::EventOp::Edge, std::span(&condition, 1));
}

bool Lowerer::is_initial_condition(NodeId condition) const {
    return contains_initial(system.dag, condition);
}

void Lowerer::add_guarded_assertion(const flat::Expr& condition, const flat::ExprPtr& message,
                                    const flat::ExprPtr& level, syntax::Span span, NodeId guard) {
    symbolic::Dag& dag = system.dag;
    NodeId c = scalar(condition);
    if (c == kNoNode) return;
    if (guard != kNoNode) {
        NodeId ops[] = {dag.logical_not(guard), c};
        c = dag.logical_or(ops);
    }
    system.assertions.push_back(Assertion{c, message, level, span});
}

void Lowerer::lower_when(const flat::Equation& eq) {
    symbolic::Dag& dag = system.dag;
    bool ok = true;
    auto target_symbol = [&](const flat::Expr& x, syntax::Span span) -> std::int32_t {
        if (x.kind != ExprKind::Var) {
            diags.error("R004", x.span.valid() ? x.span : span,
                        "the left side of an equation in a when-clause must be a variable");
            return -1;
        }
        std::int32_t s = system.symbol_of_variable[static_cast<std::size_t>(x.index)];
        if (s < 0) {
            diags.error("R004", x.span.valid() ? x.span : span,
                        fmt::format("`{}` cannot be assigned in a when-clause",
                                    system.model.variables[static_cast<std::size_t>(x.index)].name));
        }
        return s;
    };
    // the body of a branch; recursion only over nested if-equations (bounded by the parser's
    // nesting limit). `fired`: the branch fires; `inner`: the enclosing if-branches are active
    // (kNoNode = true).
    NodeId fired_now = kNoNode;
    std::function<bool(const std::vector<flat::Equation>&, WhenActions&, NodeId)> body =
        [&](const std::vector<flat::Equation>& eqs, WhenActions& act, NodeId inner) -> bool {
        for (const auto& q : eqs) {
            switch (q.kind) {
            case flat::EquationKind::Equal: {
                if (!q.lhs || !q.rhs) return false;
                const flat::Expr& l = *q.lhs;
                if (l.kind == ExprKind::Var) {
                    std::int32_t s = target_symbol(l, q.span);
                    NodeId v = s < 0 ? kNoNode : scalar(*q.rhs);
                    if (v == kNoNode) return false;
                    act.assignments.emplace_back(s, v);
                    act.assignment_spans.push_back(q.span);
                    break;
                }
                const bool tuple = l.kind == ExprKind::Tuple;
                if ((tuple || l.kind == ExprKind::Array) && q.rhs->kind == ExprKind::Call &&
                    q.rhs->builtin == flat::Builtin::None) {
                    const std::size_t outputs = tuple ? l.args.size() : 1;
                    for (std::size_t k = 0; k < outputs; ++k) {
                        const flat::ExprPtr& t = tuple ? l.args[k] : q.lhs;
                        if (!t) continue;
                        auto targets = expr::array_elements(t);
                        LoweredValue r;
                        if (!call_outputs(*q.rhs, static_cast<std::int32_t>(k), r)) return false;
                        if (targets.size() != r.elements.size()) {
                            unsupported(q.span, "unsupported: targets and outputs of different "
                                                "sizes");
                            return false;
                        }
                        for (std::size_t j = 0; j < targets.size(); ++j) {
                            std::int32_t s = target_symbol(*targets[j], q.span);
                            if (s < 0) return false;
                            act.assignments.emplace_back(s, r.elements[j]);
                            act.assignment_spans.push_back(q.span);
                        }
                    }
                    break;
                }
                diags.error("R004", q.span,
                            "the left side of an equation in a when-clause must be a variable");
                return false;
            }
            case flat::EquationKind::Reinit: {
                if (!q.lhs || !q.rhs) return false;
                std::int32_t s = target_symbol(*q.lhs, q.span);
                NodeId v = s < 0 ? kNoNode : scalar(*q.rhs);
                if (v == kNoNode) return false;
                act.reinits.emplace_back(s, v);
                act.reinit_spans.push_back(q.span);
                break;
            }
            case flat::EquationKind::If: {
                // assignments: `v := if c1 then e1 elseif ... else en` (every branch assigns
                // the same variables); reinits: `reinit(x, if c then e else x)`
                std::vector<NodeId> conds;
                std::vector<WhenActions> branches;
                bool has_else = false;
                NodeId none_before = kNoNode;  // no earlier if-branch was taken
                for (const auto& b : q.branches) {
                    NodeId c = kNoNode;
                    if (b.condition) {
                        c = scalar(*b.condition);
                        if (c == kNoNode) return false;
                    } else {
                        has_else = true;
                    }
                    WhenActions a;
                    if (!body(b.body, a, both(dag, inner, both(dag, none_before, c))))
                        return false;
                    conds.push_back(c);
                    for (auto& t : a.terminations) act.terminations.push_back(std::move(t));
                    a.terminations.clear();
                    branches.push_back(std::move(a));
                    if (!b.condition) break;
                    none_before = both(dag, none_before, dag.logical_not(c));
                }
                if (!has_else) {
                    conds.push_back(kNoNode);
                    branches.emplace_back();
                }
                const auto& first = branches[0].assignments;
                for (const auto& br : branches) {
                    bool same = br.assignments.size() == first.size();
                    for (std::size_t j = 0; same && j < first.size(); ++j)
                        same = br.assignments[j].first == first[j].first;
                    if (!same) {
                        diags.error("R004", q.span,
                                    "the branches of an if-equation in a when-clause must assign "
                                    "the same variables in the same order");
                        return false;
                    }
                }
                for (std::size_t j = 0; j < first.size(); ++j) {
                    NodeId v = branches.back().assignments[j].second;
                    for (std::size_t k = branches.size() - 1; k-- > 0;)
                        v = dag.if_then_else(conds[k], branches[k].assignments[j].second, v);
                    act.assignments.emplace_back(first[j].first, v);
                    act.assignment_spans.push_back(branches[0].assignment_spans[j]);
                }
                for (std::size_t k = 0; k < branches.size(); ++k) {
                    for (std::size_t j = 0; j < branches[k].reinits.size(); ++j) {
                        auto [s, v] = branches[k].reinits[j];
                        // active in branch k only: no earlier condition, this one
                        NodeId r = dag.symbol(s);
                        NodeId sel = dag.if_then_else(conds[k] == kNoNode ? dag.one() : conds[k],
                                                      v, r);
                        for (std::size_t m = k; m-- > 0;) sel = dag.if_then_else(conds[m], r, sel);
                        act.reinits.emplace_back(s, sel);
                        act.reinit_spans.push_back(branches[k].reinit_spans[j]);
                    }
                }
                break;
            }
            case flat::EquationKind::Assert:
                // checked at the event only: `not (fired and inner) or condition`
                if (!q.lhs) return false;
                add_guarded_assertion(*q.lhs, q.rhs, q.level, q.span,
                                      both(dag, fired_now, inner));
                break;
            case flat::EquationKind::Terminate:
                act.terminations.push_back(Termination{inner, q.rhs, q.span});
                break;
            case flat::EquationKind::When:
            case flat::EquationKind::Algorithm:
                unsupported(q.span, "unsupported: this construct in a when-equation");
                return false;
            }
        }
        return true;
    };

    WhenClause clause;
    clause.span = eq.span;
    NodeId none_fired = kNoNode;  // no earlier branch fires
    for (const auto& b : eq.branches) {
        if (!b.condition) continue;
        WhenClause::Branch out;
        out.condition = when_condition(b.condition);
        if (out.condition == kNoNode) return;
        // the branch fires at its condition's instant unless an earlier branch does
        fired_now = both(dag, fired(out.condition), none_fired);
        none_fired = both(dag, none_fired, dag.logical_not(fired(out.condition)));
        WhenActions act;
        if (!body(b.body, act, kNoNode)) {
            ok = false;
            continue;
        }
        out.assignments = std::move(act.assignments);
        out.reinits = std::move(act.reinits);
        out.spans = std::move(act.assignment_spans);
        out.spans.insert(out.spans.end(), act.reinit_spans.begin(), act.reinit_spans.end());
        out.terminations = std::move(act.terminations);
        clause.branches.push_back(std::move(out));
    }
    if (!ok || clause.branches.empty()) return;
    clause.initial = contains_initial(dag, clause.branches[0].condition);
    system.whens.push_back(std::move(clause));
}

// ---- the driver ------------------------------------------------------------------------------

void Lowerer::lower_equations() {
    const auto& eqs = system.model.equations;
    system.equations.reserve(system.equations.size() + eqs.size());
    for (std::size_t i = 0; i < eqs.size(); ++i) {
        if (folded_equations[i]) continue;
        const flat::Equation& eq = eqs[i];
        const auto source = static_cast<std::int32_t>(i);
        auto& target = eq.initial ? system.initial_equations : system.equations;
        switch (eq.kind) {
        case flat::EquationKind::Equal:
        case flat::EquationKind::If: {
            std::vector<NodeId> rs;
            if (!residuals(eq, rs, kNoNode)) break;
            for (NodeId r : rs) {
                ScalarEquation se;
                se.residual = r;
                se.span = eq.span;
                se.origin = eq.origin;
                se.source = source;
                target.push_back(std::move(se));
            }
            break;
        }
        case flat::EquationKind::Assert: {
            std::vector<NodeId> none;
            NodeId guard = kNoNode;
            if (eq.initial) guard = system.dag.event(symbolic::EventOp::Initial, {});
            residuals(eq, none, guard);
            break;
        }
        case flat::EquationKind::When: lower_when(eq); break;
        case flat::EquationKind::Algorithm: lower_algorithm(eq, source, target); break;
        case flat::EquationKind::Terminate:
        case flat::EquationKind::Reinit: {
            std::vector<NodeId> none;
            residuals(eq, none, kNoNode);  // reports
            break;
        }
        }
    }
}

}  // namespace detail

std::optional<EquationSystem> lower(flat::FlatModel model, syntax::Diagnostics& diags) {
    EquationSystem system;
    system.model = std::move(model);
    const std::size_t before = diags.error_count();
    {
        detail::Lowerer low(system, diags);
        low.mark_when_assigned();
        if (!low.make_symbols()) return std::nullopt;
        low.fold_strings();
        low.lower_equations();
    }
    if (diags.error_count() != before) return std::nullopt;
    return system;
}

}  // namespace lbrm::dae
