// Lowering, part 4: when-statements of algorithm sections (Modelica 11.2.7) -> when-clauses.
//
// A when-statement's branch runs its statements in order at the event, so a later statement
// sees what an earlier one assigned (`d := pre(d) + 1; e := d * 2` uses the new d). The branch
// is lowered by symbolic substitution rather than by a synthesized function: while it is
// lowered, `var_values` maps each variable it assigned so far to its new value, so every
// assignment becomes a closed form `v := value` over pre() values and other variables (what a
// WhenClause holds). Variables that this or a later when-statement of the section assigns but
// that are not assigned yet read as pre(v): an algorithm starts from the pre values of the
// discrete variables it assigns (11.1.2). pre(v) inside the branch is always the value before
// the event; edge(v) and change(v) compare the new value with it.
//
// - if-statements: each branch from the same starting values; after it, a variable assigned in
//   some branch is `if c1 then v1 elseif ... else v_before`; a reinit in an if-branch is
//   `reinit(x, if active then e else x)`.
// - assert: an assertion checked when the branch fires (`not (fired and active) or c`).
// - terminate: a Termination of the branch.
// Left out (R005): nested when-statements (not allowed, 11.2.7), for-, while- and
// call-statements, break and return inside a when-statement.
#include "lang/dae/lower_context.hpp"

#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <functional>

namespace lbrm::dae::detail {

using flat::ExprKind;
using flat::StatementKind;
using symbolic::kNoNode;

namespace {

NodeId both(symbolic::Dag& dag, NodeId a, NodeId b) {
    if (a == kNoNode) return b;
    if (b == kNoNode) return a;
    NodeId ops[] = {a, b};
    return dag.logical_and(ops);
}

/// What a branch (or an if-branch inside it) did: variables in order of first assignment.
struct Actions {
    std::vector<std::int32_t> assigned;  // flat variables
    std::vector<syntax::Span> assigned_spans;
    std::vector<std::pair<std::int32_t, NodeId>> reinits;  // symbol, value
    std::vector<syntax::Span> reinit_spans;
    std::vector<Termination> terminations;

    void note(std::int32_t var, syntax::Span span) {
        for (std::int32_t v : assigned)
            if (v == var) return;
        assigned.push_back(var);
        assigned_spans.push_back(span);
    }
};

class WhenStatementLowerer {
public:
    explicit WhenStatementLowerer(Lowerer& low) : low_(low), dag_(low.system.dag) {}

    NodeId fired = kNoNode;  // the branch being lowered fires

    /// Lowers `body` (under the if-branches `inner`, kNoNode = none) into `act`.
    bool body(const std::vector<flat::Statement>& stmts, NodeId inner, Actions& act) {
        for (const flat::Statement& s : stmts)
            if (!statement(s, inner, act)) return false;
        return true;
    }

private:
    std::int32_t target(const flat::Expr& x, syntax::Span span) {
        if (x.kind != ExprKind::Var) {
            low_.diags.error("R004", x.span.valid() ? x.span : span,
                             "the target of an assignment in a when-statement must be a variable");
            return -1;
        }
        std::int32_t s = low_.system.symbol_of_variable[static_cast<std::size_t>(x.index)];
        if (s < 0)
            low_.diags.error("R004", x.span.valid() ? x.span : span,
                             fmt::format("`{}` cannot be assigned in a when-statement",
                                         low_.system.model.variables[static_cast<std::size_t>(x.index)].name));
        return s;
    }

    bool statement(const flat::Statement& s, NodeId inner, Actions& act) {
        switch (s.kind) {
        case StatementKind::Assign: return assign(s, act);
        case StatementKind::Reinit: {
            if (!s.lhs || !s.rhs) return false;
            std::int32_t sym = target(*s.lhs, s.span);
            NodeId v = sym < 0 ? kNoNode : low_.scalar(*s.rhs);
            if (v == kNoNode) return false;
            if (inner != kNoNode) v = dag_.if_then_else(inner, v, dag_.symbol(sym));
            act.reinits.emplace_back(sym, v);
            act.reinit_spans.push_back(s.span);
            return true;
        }
        case StatementKind::If: return if_statement(s, inner, act);
        case StatementKind::Assert:
            if (!s.rhs) return false;
            low_.add_guarded_assertion(*s.rhs, s.message, s.level, s.span, both(dag_, fired, inner));
            return true;
        case StatementKind::Terminate:
            act.terminations.push_back(Termination{inner, s.message, s.span});
            return true;
        case StatementKind::When:
            low_.diags.error("R005", s.span, "a when-statement cannot be nested in another one");
            return false;
        case StatementKind::For:
        case StatementKind::While:
        case StatementKind::Call:
        case StatementKind::Break:
        case StatementKind::Return: break;
        }
        static const char* const names[] = {"assignment", "call", "if", "for", "while",
                                            "break", "return", "assert", "terminate", "when",
                                            "reinit"};
        low_.diags.error("R005", s.span,
                         fmt::format("unsupported: a `{}` statement inside a when-statement",
                                     names[static_cast<int>(s.kind)]));
        return false;
    }

    bool assign(const flat::Statement& s, Actions& act) {
        if (!s.lhs || !s.rhs) return false;
        const flat::Expr& l = *s.lhs;
        if (l.kind == ExprKind::Var) {
            if (target(l, s.span) < 0) return false;
            NodeId v = low_.scalar(*s.rhs);
            if (v == kNoNode) return false;
            low_.var_values[l.index] = v;
            act.note(l.index, s.span);
            return true;
        }
        const bool tuple = l.kind == ExprKind::Tuple;
        if (!(tuple || l.kind == ExprKind::Array) || s.rhs->kind != ExprKind::Call ||
            s.rhs->builtin != flat::Builtin::None) {
            low_.diags.error("R004", s.span,
                             "the target of an assignment in a when-statement must be a variable");
            return false;
        }
        // all outputs first (they read the values before this statement), then the targets
        std::vector<std::pair<std::int32_t, NodeId>> values;
        const std::size_t outputs = tuple ? l.args.size() : 1;
        for (std::size_t k = 0; k < outputs; ++k) {
            const flat::ExprPtr& t = tuple ? l.args[k] : s.lhs;
            if (!t) continue;
            auto targets = expr::array_elements(t);
            LoweredValue r;
            if (!low_.call_outputs(*s.rhs, static_cast<std::int32_t>(k), r)) return false;
            if (targets.size() != r.elements.size()) {
                low_.unsupported(s.span, "unsupported: targets and outputs of different sizes");
                return false;
            }
            for (std::size_t j = 0; j < targets.size(); ++j) {
                if (target(*targets[j], s.span) < 0) return false;
                values.emplace_back(targets[j]->index, r.elements[j]);
            }
        }
        for (auto [var, v] : values) {
            low_.var_values[var] = v;
            act.note(var, s.span);
        }
        return true;
    }

    bool if_statement(const flat::Statement& s, NodeId inner, Actions& act) {
        const auto before = low_.var_values;
        std::vector<NodeId> conds;
        std::vector<std::unordered_map<std::int32_t, NodeId>> values;
        std::vector<std::int32_t> assigned;  // union over the branches, in order
        std::vector<syntax::Span> spans;
        NodeId none_before = kNoNode;  // no earlier branch was taken
        bool has_else = false;
        for (const auto& b : s.branches) {
            low_.var_values = before;
            NodeId c = kNoNode;
            if (b.condition) {
                c = low_.scalar(*b.condition);
                if (c == kNoNode) return false;
            } else {
                has_else = true;
            }
            Actions sub;
            if (!body(b.body, both(dag_, inner, both(dag_, none_before, c)), sub)) return false;
            for (std::size_t j = 0; j < sub.assigned.size(); ++j) {
                bool seen = false;
                for (std::int32_t v : assigned) seen = seen || v == sub.assigned[j];
                if (!seen) {
                    assigned.push_back(sub.assigned[j]);
                    spans.push_back(sub.assigned_spans[j]);
                }
            }
            for (std::size_t j = 0; j < sub.reinits.size(); ++j) {
                act.reinits.push_back(sub.reinits[j]);
                act.reinit_spans.push_back(sub.reinit_spans[j]);
            }
            for (auto& t : sub.terminations) act.terminations.push_back(std::move(t));
            conds.push_back(c);
            values.push_back(low_.var_values);
            if (!b.condition) break;
            none_before = both(dag_, none_before, dag_.logical_not(c));
        }
        if (!has_else) {  // no branch taken: the values from before
            conds.push_back(kNoNode);
            values.push_back(before);
        }
        low_.var_values = before;
        for (std::size_t j = 0; j < assigned.size(); ++j) {
            const std::int32_t var = assigned[j];
            // every variable the when-statement assigns has a value before (at least pre(v))
            auto value_in = [&](std::size_t k) { return values[k].at(var); };
            NodeId v = value_in(values.size() - 1);
            for (std::size_t k = values.size() - 1; k-- > 0;)
                v = dag_.if_then_else(conds[k], value_in(k), v);
            low_.var_values[var] = v;
            act.note(var, spans[j]);
        }
        return true;
    }

    Lowerer& low_;
    symbolic::Dag& dag_;
};

/// Flat variables a statement list assigns (targets of assignments, also inside branches).
void assigned_variables(const std::vector<flat::Statement>& body, std::vector<std::int32_t>& out) {
    std::function<void(const flat::Expr*)> add = [&](const flat::Expr* lhs) {
        if (!lhs) return;
        if (lhs->kind == ExprKind::Var) out.push_back(lhs->index);
        if (lhs->kind == ExprKind::Tuple || lhs->kind == ExprKind::Array)
            for (const auto& a : lhs->args) add(a.get());
    };
    for (const auto& s : body) {
        if (s.kind == StatementKind::Assign) add(s.lhs.get());
        assigned_variables(s.body, out);
        for (const auto& b : s.branches) assigned_variables(b.body, out);
    }
}

}  // namespace

void Lowerer::lower_when_statement(const flat::Statement& s,
                                   const std::vector<std::int32_t>& as_pre) {
    symbolic::Dag& dag = system.dag;
    std::vector<std::int32_t> own;
    for (const auto& b : s.branches) assigned_variables(b.body, own);
    std::unordered_map<std::int32_t, NodeId> start;  // the values at the start of the section
    auto add_pre = [&](std::int32_t var) {
        std::int32_t sym = system.symbol_of_variable[static_cast<std::size_t>(var)];
        if (sym < 0) return;  // reported when assigned
        NodeId x = dag.symbol(sym);
        start[var] = dag.event(symbolic::EventOp::Pre, std::span<const NodeId>(&x, 1));
    };
    for (std::int32_t v : as_pre) add_pre(v);
    for (std::int32_t v : own) add_pre(v);

    WhenStatementLowerer w(*this);
    WhenClause clause;
    clause.span = s.span;
    NodeId none_fired = kNoNode;  // no earlier branch fires
    bool ok = true;
    for (const auto& b : s.branches) {
        if (!b.condition) continue;
        var_values = start;
        WhenClause::Branch out;
        out.condition = when_condition(b.condition);
        if (out.condition == kNoNode) {
            ok = false;
            break;
        }
        NodeId f = fired(out.condition);
        w.fired = both(dag, f, none_fired);
        none_fired = both(dag, none_fired, dag.logical_not(f));
        Actions act;
        if (!w.body(b.body, kNoNode, act)) {
            ok = false;
            continue;
        }
        for (std::size_t j = 0; j < act.assigned.size(); ++j) {
            const std::int32_t var = act.assigned[j];
            out.assignments.emplace_back(system.symbol_of_variable[static_cast<std::size_t>(var)],
                                         var_values.at(var));
            out.spans.push_back(act.assigned_spans[j]);
        }
        out.reinits = std::move(act.reinits);
        out.spans.insert(out.spans.end(), act.reinit_spans.begin(), act.reinit_spans.end());
        out.terminations = std::move(act.terminations);
        clause.branches.push_back(std::move(out));
    }
    var_values.clear();
    if (!ok || clause.branches.empty()) return;
    clause.initial = is_initial_condition(clause.branches[0].condition);
    system.whens.push_back(std::move(clause));
}

void Lowerer::statement_targets(const std::vector<flat::Statement>& body,
                                std::vector<std::int32_t>& out) {
    assigned_variables(body, out);
}

}  // namespace lbrm::dae::detail
