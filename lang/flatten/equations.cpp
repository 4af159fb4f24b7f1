// Equations and algorithms of every instance (Modelica 3.6 chapter 8 and 11): array equations
// scalarized, for-equations unrolled over their (structural) ranges, if-equations with parameter
// conditions reduced to the chosen branch, others kept with branches of equal size, when-equations
// kept with their reinit, connect equations set aside for connections.cpp.
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/builtins.hpp"
#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace lbrm::flatten {

using sema::InstKind;

namespace {

/// Argument `pos` of a call (assert, terminate, reinit), given positionally or by `name`.
const ast::Expr* call_argument(const ast::Expr& call, std::size_t pos, const char* name) {
    if (pos < call.args.size()) return call.args[pos].get();
    for (const auto& na : call.named)
        if (na.name.text == name) return na.value.get();
    return nullptr;
}

std::int32_t equation_size(const flat::Equation& e) {
    switch (e.kind) {
    case flat::EquationKind::Equal:
    case flat::EquationKind::Algorithm: return e.size;
    case flat::EquationKind::If:
    case flat::EquationKind::When: {
        if (e.branches.empty()) return 0;
        std::int32_t n = 0;
        for (const auto& q : e.branches[0].body) n += equation_size(q);
        return n;
    }
    default: return 0;
    }
}

void collect_assigned(const std::vector<flat::Statement>& body, std::set<std::int32_t>& out) {
    std::function<void(const flat::ExprPtr&)> lhs_vars = [&](const flat::ExprPtr& e) {
        if (!e) return;
        if (e->kind == flat::ExprKind::Var) {
            out.insert(e->index);
        } else if (e->kind == flat::ExprKind::Index && !e->args.empty()) {
            // x[i] := ... with a run-time i: every element of x may be assigned
            lhs_vars(e->args[0]);
        } else {
            for (const auto& a : e->args) lhs_vars(a);
        }
    };
    for (const auto& s : body) {
        if (s.kind == flat::StatementKind::Assign) lhs_vars(s.lhs);
        for (const auto& b : s.branches) collect_assigned(b.body, out);
        collect_assigned(s.body, out);
    }
}

}  // namespace

bool Flattener::check_condition(const flat::ExprPtr& cond, syntax::Span span, const char* what,
                                const TranslateCtx& ctx) {
    if (!cond) return false;
    std::optional<expr::ExprType> t;
    std::size_t before = diags.error_count();
    if (ctx.fn) {
        expr::FunctionTypeContext ftc(type_ctx, *ctx.fn->fn);
        t = expr::type_of(*cond, ftc, diags);
    } else {
        t = expr::type_of(*cond, type_ctx, diags);
    }
    if (!t) return diags.error_count() == before;
    if (t->scalar != flat::ScalarType::Boolean || !t->dims.empty()) {
        diags.error("S028", span,
                    fmt::format("the condition of {} must be a Boolean scalar, not `{}`", what,
                                expr::to_string(*t, &model.enums)));
        return false;
    }
    return true;
}

std::string Flattener::origin_of(const Instance* node) const { return node->path(); }

void Flattener::flatten_equations(Instance* node) {
    if (!node->enabled || node->is_outer) return;
    if (node->kind == InstKind::Array) {
        for (const auto& ch : node->children) flatten_equations(ch.get());
        return;
    }
    if (node->kind != InstKind::Class || !node->cls) return;
    ClassNode* c = node->cls;
    std::string origin = origin_of(node);
    if ((c->restriction == ast::Restriction::Connector ||
         c->restriction == ast::Restriction::Record || c->restriction == ast::Restriction::Type) &&
        (!c->equations.empty() || !c->algorithms.empty())) {
        syntax::Span sp = !c->equations.empty() ? c->equations[0].first->span
                                                : c->algorithms[0].first->span;
        diags.error("S033", sp,
                    fmt::format("a {} cannot have equations or algorithms: `{}`",
                                c->restriction == ast::Restriction::Connector ? "connector"
                                : c->restriction == ast::Restriction::Record  ? "record"
                                                                              : "type",
                                c->name));
    } else {
        for (const auto& [sec, owner] : c->equations) {
            TranslateCtx ctx;
            ctx.env = Env{owner, node};
            std::size_t first = model.equations.size();
            for (const auto& eq : sec->equations)
                translate_equation(eq, ctx, model.equations, sec->initial);
            for (std::size_t i = first; i < model.equations.size(); ++i)
                model.equations[i].origin = origin;
        }
        for (const auto& [sec, owner] : c->algorithms) {
            TranslateCtx ctx;
            ctx.env = Env{owner, node};
            flat::Equation eq;
            eq.kind = flat::EquationKind::Algorithm;
            eq.span = sec->span;
            eq.initial = sec->initial;
            eq.origin = origin;
            translate_statements(sec->statements, ctx, eq.statements);
            std::set<std::int32_t> assigned;
            collect_assigned(eq.statements, assigned);
            eq.size = static_cast<std::int32_t>(assigned.size());
            for (auto v : assigned) {
                const auto& var = model.variables[static_cast<std::size_t>(v)];
                if (var.variability == flat::Variability::Parameter ||
                    var.variability == flat::Variability::Constant) {
                    diags.error("F005", sec->span,
                                fmt::format("algorithm assigns to {} `{}`",
                                            var.variability == flat::Variability::Constant
                                                ? "constant"
                                                : "parameter",
                                            var.name));
                }
            }
            model.equations.push_back(std::move(eq));
        }
    }
    for (const auto& ch : node->children) flatten_equations(ch.get());
}

void Flattener::add_equal(flat::ExprPtr lhs, flat::ExprPtr rhs, syntax::Span span,
                          TranslateCtx& ctx, std::vector<flat::Equation>& out, bool initial) {
    (void)ctx;
    if (!lhs || !rhs) return;
    if (lhs->kind == flat::ExprKind::Tuple) {
        if (rhs->kind == flat::ExprKind::Call && rhs->builtin == flat::Builtin::None &&
            rhs->index >= 0 && !lhs->args.empty()) {
            std::size_t nout =
                model.functions[static_cast<std::size_t>(rhs->index)].outputs.size();
            if (lhs->args.size() > nout) {
                diags.error("F015", span,
                            fmt::format("{} targets for a function with {} outputs",
                                        lhs->args.size(), nout));
                return;
            }
        } else if (!lhs->args.empty() && rhs->kind != flat::ExprKind::Call) {
            diags.error("F015", span, "the right side of `(a, b) = ...` must be a function call");
            return;
        }
        flat::Equation eq;
        eq.kind = flat::EquationKind::Equal;
        eq.span = span;
        eq.initial = initial;
        std::vector<flat::ExprPtr> elems;
        std::int32_t n = 0;
        for (const auto& a : lhs->args) {
            if (!a) {
                elems.push_back(nullptr);
                continue;
            }
            auto s = scalarized(a);
            if (!s) return;
            n += static_cast<std::int32_t>(expr::array_elements(s).size());
            elems.push_back(s);
        }
        eq.lhs = expr::tuple(std::move(elems), lhs->span);
        eq.rhs = scalarized_for_output_list(rhs);
        if (!eq.rhs) return;
        eq.size = n;
        out.push_back(std::move(eq));
        return;
    }
    {
        std::size_t before = diags.error_count();
        auto lt = expr::type_of(*lhs, type_ctx, diags);
        auto rt = lt ? expr::type_of(*rhs, type_ctx, diags) : std::nullopt;
        if (!lt || !rt) return;
        if (diags.error_count() != before) return;
        bool lnum = lt->is_numeric(), rnum = rt->is_numeric();
        if (lnum != rnum || (!lnum && lt->scalar != rt->scalar)) {
            diags.error("F011", span,
                        fmt::format("the two sides of the equation have different types: `{}` "
                                    "and `{}`",
                                    expr::to_string(*lt, &model.enums),
                                    expr::to_string(*rt, &model.enums)));
            return;
        }
    }
    auto l = scalarized(lhs);
    if (!l) return;
    auto r = scalarized(rhs);
    if (!r) return;
    auto parts = expr::split_equation(l, r, span, type_ctx, diags);
    if (!parts) return;
    for (auto& p : *parts) {
        flat::Equation eq;
        eq.kind = flat::EquationKind::Equal;
        eq.span = span;
        eq.initial = initial;
        eq.lhs = p.lhs;
        eq.rhs = p.rhs;
        eq.size = p.size;
        out.push_back(std::move(eq));
    }
}

void Flattener::translate_equation(const ast::Equation& eq, TranslateCtx& ctx,
                                   std::vector<flat::Equation>& out, bool initial) {
    if (size_limit_hit) return;
    // Connections.isRoot/rooted are known once all equations have given the connection graph:
    // the outermost equation using them waits until then (overdetermined.cpp)
    if (!graph_built && !ctx.fn && mentions_connections_query(eq)) {
        if (&out != &model.equations) {
            diags.error("S001", eq.span,
                        "unsupported: Connections.isRoot or Connections.rooted inside a "
                        "when-equation or an if-equation with a non-parameter condition");
            return;
        }
        deferred.push_back(DeferredEquation{&eq, ctx, initial, out.size()});
        return;
    }
    switch (eq.kind) {
    case ast::EquationKind::Equal: {
        if (!eq.lhs || !eq.rhs) return;
        auto l = translate(*eq.lhs, ctx);
        auto r = l ? translate(*eq.rhs, ctx) : nullptr;
        if (!l || !r) return;
        add_equal(l, r, eq.span, ctx, out, initial);
        return;
    }
    case ast::EquationKind::Connect: {
        if (ctx.in_when) {
            diags.error("F010", eq.span, "connect inside a when-equation");
            return;
        }
        if (ctx.in_dynamic_if) {
            diags.error("F012", eq.span,
                        "connect inside an if-equation whose condition is not a parameter "
                        "expression");
            return;
        }
        if (graph_built) {
            // the connection sets are already built (overdetermined.cpp defers such equations)
            diags.error("S001", eq.span,
                        "unsupported: connect in an equation that depends on Connections.isRoot "
                        "or Connections.rooted");
            return;
        }
        PendingConnect pc;
        pc.eq = &eq;
        pc.env = ctx.env;
        pc.iterators = ctx.iterators;
        connects.push_back(std::move(pc));
        return;
    }
    case ast::EquationKind::For: {
        // nested iterators: the first is the outermost loop
        std::function<void(std::size_t)> loop = [&](std::size_t k) {
            if (k == eq.iterators.size()) {
                for (const auto& b : eq.body) translate_equation(b, ctx, out, initial);
                return;
            }
            const ast::ForIndex& it = eq.iterators[k];
            if (!it.range) {
                diags.error("S001", it.name.span, "unsupported: for-equations with implicit ranges");
                return;
            }
            auto v = eval_structural(*it.range, ctx, "for-equation range");
            if (!v) return;
            if (v->dims.size() != 1) {
                diags.error("F007", it.range->span, "a for range must be a vector");
                return;
            }
            std::int64_t n = v->is_scalar() ? 1 : v->element_count();
            for (std::int64_t i = 0; i < n && !size_limit_hit; ++i) {
                ctx.iterators.emplace_back(it.name.text, v->is_scalar() ? *v : v->element(i));
                loop(k + 1);
                ctx.iterators.pop_back();
                if (diags.error_count() > 50) return;
            }
        };
        loop(0);
        return;
    }
    case ast::EquationKind::If: {
        std::vector<flat::EquationBranch> kept;
        bool all_static = true;
        for (const auto& br : eq.branches) {
            flat::ExprPtr cond;
            if (br.condition) {
                cond = translate(*br.condition, ctx);
                if (!cond) return;
                syntax::Diagnostics quiet(lib.sources());
                auto ct = expr::type_of(*cond, type_ctx, quiet);
                if (ct && (ct->scalar != flat::ScalarType::Boolean || !ct->dims.empty())) {
                    diags.error("S028", br.condition->span,
                                "an if-equation condition must be a Boolean scalar");
                    return;
                }
                if (all_static && expr::is_constant_structure(*cond, model.variables)) {
                    auto v = expr::evaluate(*cond, eval_ctx, diags);
                    if (!v) return;
                    if (!v->as_bool()) continue;  // branch not taken
                    for (const auto& b : br.body) translate_equation(b, ctx, out, initial);
                    return;
                }
                all_static = false;
            } else if (all_static) {
                for (const auto& b : br.body) translate_equation(b, ctx, out, initial);
                return;
            }
            flat::EquationBranch fb;
            fb.condition = cond;
            bool saved = ctx.in_dynamic_if;
            const void* saved_if = ctx.dynamic_if;
            ctx.in_dynamic_if = true;
            ctx.dynamic_if = &eq;
            for (const auto& b : br.body) translate_equation(b, ctx, fb.body, initial);
            ctx.in_dynamic_if = saved;
            ctx.dynamic_if = saved_if;
            kept.push_back(std::move(fb));
        }
        if (kept.empty()) return;
        if (!kept.back().condition || true) {
            std::int32_t n0 = -1;
            bool has_else = !kept.back().condition;
            for (const auto& b : kept) {
                std::int32_t n = 0;
                for (const auto& q : b.body) n += equation_size(q);
                if (n0 < 0) n0 = n;
                else if (n != n0 && !initial) {
                    diags.error("F004", eq.span,
                                fmt::format("the branches of an if-equation with a non-parameter "
                                            "condition have different numbers of equations ({} "
                                            "and {})",
                                            n0, n));
                    return;
                }
            }
            if (!has_else && n0 > 0 && !initial) {
                diags.error("F004", eq.span,
                            "an if-equation with a non-parameter condition needs an else branch");
                return;
            }
        }
        flat::Equation fe;
        fe.kind = flat::EquationKind::If;
        fe.span = eq.span;
        fe.initial = initial;
        fe.branches = std::move(kept);
        out.push_back(std::move(fe));
        return;
    }
    case ast::EquationKind::When: {
        if (ctx.in_when) {
            diags.error("F010", eq.span, "when-equations cannot be nested");
            return;
        }
        if (ctx.in_dynamic_if) {
            if (reported_once.insert(ctx.dynamic_if).second)
                diags.error("F010", eq.span,
                            "when-equations cannot be inside an if-equation with a non-parameter "
                            "condition");
            return;
        }
        if (initial) {
            diags.error("F010", eq.span, "when-equations are not allowed in initial equations");
            return;
        }
        flat::Equation fe;
        fe.kind = flat::EquationKind::When;
        fe.span = eq.span;
        ctx.in_when = true;
        for (const auto& br : eq.branches) {
            flat::EquationBranch fb;
            if (!br.condition) continue;
            fb.condition = translate(*br.condition, ctx);
            if (!fb.condition) {
                ctx.in_when = false;
                return;
            }
            fb.condition = scalarized(fb.condition);
            for (const auto& b : br.body) translate_equation(b, ctx, fb.body, false);
            fe.branches.push_back(std::move(fb));
        }
        ctx.in_when = false;
        out.push_back(std::move(fe));
        return;
    }
    case ast::EquationKind::Call: {
        if (!eq.lhs || eq.lhs->kind != ast::ExprKind::Call) return;
        const ast::Expr& call = *eq.lhs;
        if (call.ref.parts.size() == 2 && call.ref.parts[0].name.text == "Connections") {
            connections_statement(call, ctx);
            return;
        }
        std::string name = call.ref.parts.size() == 1 ? call.ref.parts[0].name.text : "";
        auto arg = [&](std::size_t pos, const char* nm) { return call_argument(call, pos, nm); };
        if (name == "assert") {
            const ast::Expr* c = arg(0, "condition");
            const ast::Expr* m = arg(1, "message");
            const ast::Expr* lv = arg(2, "level");
            if (!c || !m) {
                diags.error("F008", eq.span, "assert needs a condition and a message");
                return;
            }
            flat::Equation fe;
            fe.kind = flat::EquationKind::Assert;
            fe.span = eq.span;
            fe.initial = initial;
            fe.lhs = translate(*c, ctx);
            fe.rhs = translate(*m, ctx);
            if (lv) fe.level = translate(*lv, ctx);
            if (!fe.lhs || !fe.rhs || (lv && !fe.level)) return;
            {
                std::size_t before = diags.error_count();
                auto ct = expr::type_of(*fe.lhs, type_ctx, diags);
                if (diags.error_count() != before) return;
                if (ct && (ct->scalar != flat::ScalarType::Boolean || !ct->dims.empty())) {
                    diags.error("S028", c->span, "the condition of assert must be a Boolean scalar");
                    return;
                }
                auto mt = expr::type_of(*fe.rhs, type_ctx, diags);
                if (mt && mt->scalar != flat::ScalarType::String) {
                    diags.error("F008", m->span, "the message of assert must be a String");
                    return;
                }
            }
            if (fe.level && !expr::is_constant_structure(*fe.level, model.variables)) {
                diags.error("F008", lv->span, "the level of assert must be a parameter expression");
                return;
            }
            fe.lhs = scalarized(fe.lhs);
            fe.rhs = scalarized(fe.rhs);
            if (!fe.lhs || !fe.rhs) return;
            // an assertion that fails for certain is a model error (checked at compile time)
            if (expr::is_constant_structure(*fe.lhs, model.variables)) {
                syntax::Diagnostics quiet(lib.sources());
                auto v = expr::evaluate(*fe.lhs, eval_ctx, quiet);
                bool warning_level = false;
                if (fe.level) {
                    auto lvv = expr::try_evaluate(*fe.level, eval_ctx);
                    warning_level = lvv && lvv->as_integer() == 2;
                }
                if (v && v->is_scalar() && !v->as_bool() && !warning_level) {
                    auto msg = expr::try_evaluate(*fe.rhs, eval_ctx);
                    diags.error("F009", eq.span,
                                fmt::format("assertion fails for all times: {}",
                                            msg && msg->type == flat::ScalarType::String
                                                ? msg->as_string()
                                                : std::string("(message not constant)")));
                }
            }
            out.push_back(std::move(fe));
            return;
        }
        if (name == "terminate") {
            const ast::Expr* m = arg(0, "message");
            flat::Equation fe;
            fe.kind = flat::EquationKind::Terminate;
            fe.span = eq.span;
            fe.initial = initial;
            if (m) fe.rhs = translate(*m, ctx);
            out.push_back(std::move(fe));
            return;
        }
        if (name == "reinit") {
            if (!ctx.in_when) {
                diags.error("F006", eq.span, "reinit is only allowed in a when-equation");
                return;
            }
            const ast::Expr* x = arg(0, "x");
            const ast::Expr* v = arg(1, "expr");
            if (!x || !v) {
                diags.error("F006", eq.span, "reinit needs two arguments");
                return;
            }
            auto fx = translate(*x, ctx);
            auto fv = translate(*v, ctx);
            if (!fx || !fv) return;
            fx = scalarized(fx);
            fv = scalarized(fv);
            if (!fx || !fv) return;
            auto xs = expr::array_elements(fx);
            auto vs = expr::array_elements(fv);
            if (xs.size() != vs.size()) {
                diags.error("F006", eq.span, "reinit: sizes of the variable and value differ");
                return;
            }
            for (std::size_t i = 0; i < xs.size(); ++i) {
                if (xs[i]->kind != flat::ExprKind::Var) {
                    diags.error("F006", x->span, "reinit needs a variable as its first argument");
                    return;
                }
                const auto& rv = model.variables[static_cast<std::size_t>(xs[i]->index)];
                if (rv.type != flat::ScalarType::Real ||
                    rv.variability != flat::Variability::Continuous) {
                    diags.error("F006", x->span,
                                fmt::format("reinit of `{}`: only continuous Real variables can "
                                            "be reinitialized",
                                            rv.name));
                    return;
                }
                flat::Equation fe;
                fe.kind = flat::EquationKind::Reinit;
                fe.span = eq.span;
                fe.lhs = xs[i];
                fe.rhs = vs[i];
                fe.size = 0;
                out.push_back(std::move(fe));
            }
            return;
        }
        auto fc = translate(call, ctx);
        if (!fc) return;
        flat::Equation fe;
        fe.kind = flat::EquationKind::Equal;
        fe.span = eq.span;
        fe.initial = initial;
        fe.lhs = expr::tuple({}, eq.span);
        fe.rhs = scalarized(fc);
        fe.size = 0;
        if (!fe.rhs) return;
        out.push_back(std::move(fe));
        return;
    }
    }
}

void Flattener::translate_statements(const std::vector<ast::Statement>& body, TranslateCtx& ctx,
                                     std::vector<flat::Statement>& out) {
    for (const ast::Statement& st : body) {
        if (size_limit_hit) return;
        switch (st.kind) {
        case ast::StatementKind::Assign: {
            if (!st.lhs || !st.rhs) break;
            auto l = translate(*st.lhs, ctx);
            if (l) {
                // time is a built-in variable that only the simulator advances (3.6.7)
                bool to_time = l->kind == flat::ExprKind::Time;
                if (l->kind == flat::ExprKind::Tuple)
                    for (const auto& a : l->args)
                        if (a && a->kind == flat::ExprKind::Time) to_time = true;
                if (to_time) {
                    diags.error("F005", st.lhs->span,
                                "assignment to `time`; the built-in variable cannot be assigned");
                    break;
                }
            }
            auto r = l ? translate(*st.rhs, ctx) : nullptr;
            if (!l || !r) break;
            if (ctx.fn) {
                if (l->kind == flat::ExprKind::Var) {
                    diags.error("F005", st.lhs->span, "assignment to a non-local variable");
                    break;
                }
                {
                    const flat::Expr* target = l.get();
                    while (target && target->kind == flat::ExprKind::Index && !target->args.empty())
                        target = target->args[0].get();
                    std::vector<const flat::Expr*> targets;
                    if (target && target->kind == flat::ExprKind::Tuple) {
                        for (const auto& a : target->args) targets.push_back(a.get());
                    } else {
                        targets.push_back(target);
                    }
                    bool bad = false;
                    for (const flat::Expr* t : targets) {
                        if (t && t->kind == flat::ExprKind::Local &&
                            ctx.fn->fn->locals[static_cast<std::size_t>(t->index)].role ==
                                flat::FunctionVar::Role::Input) {
                            diags.error("F005", st.lhs->span,
                                        fmt::format("assignment to input `{}` of a function",
                                                    ctx.fn->fn->locals[static_cast<std::size_t>(
                                                                           t->index)]
                                                        .name));
                            bad = true;
                        }
                    }
                    if (bad) break;
                }
                flat::Statement s;
                s.kind = flat::StatementKind::Assign;
                s.span = st.span;
                s.lhs = l;
                s.rhs = r;
                out.push_back(std::move(s));
                break;
            }
            // model algorithm: scalar assignments over flat variables
            if (l->kind == flat::ExprKind::Tuple) {
                if (r->kind == flat::ExprKind::Call && r->builtin == flat::Builtin::None &&
                    r->index >= 0 &&
                    l->args.size() >
                        model.functions[static_cast<std::size_t>(r->index)].outputs.size()) {
                    diags.error("F015", st.span, "more targets than the function has outputs");
                    break;
                }
                flat::Statement s;
                s.kind = flat::StatementKind::Assign;
                s.span = st.span;
                s.lhs = l;
                s.rhs = scalarized_for_output_list(r);
                if (!s.rhs) break;
                out.push_back(std::move(s));
                break;
            }
            auto sl = scalarized(l);
            auto sr = sl ? scalarized(r) : nullptr;
            if (!sl || !sr) break;
            auto parts = expr::split_equation(sl, sr, st.span, type_ctx, diags);
            if (!parts) break;
            for (auto& p : *parts) {
                if (p.lhs->kind == flat::ExprKind::Var) {
                    const auto& var = model.variables[static_cast<std::size_t>(p.lhs->index)];
                    if (var.variability == flat::Variability::Parameter ||
                        var.variability == flat::Variability::Constant) {
                        diags.error("F005", st.lhs->span,
                                    fmt::format("assignment to {} `{}`",
                                                var.variability == flat::Variability::Constant
                                                    ? "constant"
                                                    : "parameter",
                                                var.name));
                        continue;
                    }
                }
                flat::Statement s;
                s.kind = flat::StatementKind::Assign;
                s.span = st.span;
                s.lhs = p.lhs;
                s.rhs = p.rhs;
                out.push_back(std::move(s));
            }
            break;
        }
        case ast::StatementKind::Call: {
            if (!st.lhs || st.lhs->kind != ast::ExprKind::Call) break;
            const ast::Expr& call = *st.lhs;
            std::string name = call.ref.parts.size() == 1 ? call.ref.parts[0].name.text : "";
            auto arg = [&](std::size_t pos, const char* nm) {
                return call_argument(call, pos, nm);
            };
            flat::Statement s;
            s.span = st.span;
            if (name == "assert") {
                const ast::Expr* c = arg(0, "condition");
                const ast::Expr* m = arg(1, "message");
                const ast::Expr* lv = arg(2, "level");
                if (!c || !m) break;
                s.kind = flat::StatementKind::Assert;
                s.rhs = translate(*c, ctx);
                s.message = translate(*m, ctx);
                if (lv) s.level = translate(*lv, ctx);
                if (!s.rhs || !s.message || (lv && !s.level)) break;
                if (!check_condition(s.rhs, c->span, "assert", ctx)) break;
                {
                    std::optional<expr::ExprType> mt;
                    syntax::Diagnostics quiet(lib.sources());
                    if (ctx.fn) {
                        expr::FunctionTypeContext ftc(type_ctx, *ctx.fn->fn);
                        mt = expr::type_of(*s.message, ftc, quiet);
                    } else {
                        mt = expr::type_of(*s.message, type_ctx, quiet);
                    }
                    if (mt && mt->scalar != flat::ScalarType::String) {
                        diags.error("F008", m->span, "the message of assert must be a String");
                        break;
                    }
                }
                if (s.level && !ctx.fn &&
                    !expr::is_constant_structure(*s.level, model.variables)) {
                    diags.error("F008", lv->span,
                                "the level of assert must be a parameter expression");
                    break;
                }
            } else if (name == "terminate") {
                const ast::Expr* m = arg(0, "message");
                s.kind = flat::StatementKind::Terminate;
                if (m) s.message = translate(*m, ctx);
            } else if (name == "reinit") {
                if (ctx.fn || !ctx.in_when) {
                    diags.error("F006", st.span, "reinit is only allowed in a when-statement");
                    break;
                }
                const ast::Expr* x = arg(0, "x");
                const ast::Expr* v = arg(1, "expr");
                if (!x || !v) break;
                s.kind = flat::StatementKind::Reinit;
                s.lhs = translate(*x, ctx);
                s.rhs = translate(*v, ctx);
            } else {
                s.kind = flat::StatementKind::Call;
                s.rhs = translate(call, ctx);
                if (!s.rhs) break;
            }
            out.push_back(std::move(s));
            break;
        }
        case ast::StatementKind::If: {
            flat::Statement s;
            s.kind = flat::StatementKind::If;
            s.span = st.span;
            for (const auto& br : st.branches) {
                flat::StatementBranch fb;
                if (br.condition) {
                    fb.condition = translate(*br.condition, ctx);
                    if (!fb.condition) return;
                    if (!check_condition(fb.condition, br.condition->span, "an if-statement",
                                         ctx))
                        return;
                }
                translate_statements(br.body, ctx, fb.body);
                s.branches.push_back(std::move(fb));
            }
            out.push_back(std::move(s));
            break;
        }
        case ast::StatementKind::For: {
            if (st.iterators.empty()) break;
            if (!ctx.fn) {
                // model algorithm: unrolled over the structural range
                std::function<void(std::size_t)> loop = [&](std::size_t k) {
                    if (k == st.iterators.size()) {
                        ++ctx.loop_depth;
                        translate_statements(st.body, ctx, out);
                        --ctx.loop_depth;
                        return;
                    }
                    const auto& it = st.iterators[k];
                    if (!it.range) {
                        diags.error("S001", it.name.span, "unsupported: implicit ranges");
                        return;
                    }
                    auto v = eval_structural(*it.range, ctx, "for range");
                    if (!v) return;
                    std::int64_t n = v->is_scalar() ? 1 : v->element_count();
                    for (std::int64_t i = 0; i < n; ++i) {
                        ctx.iterators.emplace_back(it.name.text,
                                                   v->is_scalar() ? *v : v->element(i));
                        loop(k + 1);
                        ctx.iterators.pop_back();
                    }
                };
                loop(0);
                break;
            }
            // function: a loop over a local slot
            std::vector<std::pair<std::string, std::int32_t>> saved;
            std::vector<flat::Statement>* target = &out;
            std::vector<flat::Statement> nested_holder;
            for (std::size_t k = 0; k < st.iterators.size(); ++k) {
                const auto& it = st.iterators[k];
                if (!it.range) {
                    diags.error("S001", it.name.span, "unsupported: implicit ranges");
                    return;
                }
                auto rg = translate(*it.range, ctx);
                if (!rg) return;
                flat::FunctionVar lv;
                lv.name = it.name.text;
                lv.type = flat::ScalarType::Integer;
                {
                    syntax::Diagnostics quiet(lib.sources());
                    expr::FunctionTypeContext ftc(type_ctx, *ctx.fn->fn);
                    auto t = expr::type_of(*rg, ftc, quiet);
                    if (t) {
                        lv.type = t->scalar;
                        lv.enum_type = t->enum_type;
                    }
                }
                lv.role = flat::FunctionVar::Role::Protected;
                lv.span = it.name.span;
                auto slot = static_cast<std::int32_t>(ctx.fn->fn->locals.size());
                ctx.fn->fn->locals.push_back(std::move(lv));
                auto old = ctx.fn->name_to_slot.find(it.name.text);
                saved.emplace_back(it.name.text,
                                   old == ctx.fn->name_to_slot.end() ? -1 : old->second);
                ctx.fn->name_to_slot[it.name.text] = slot;
                flat::Statement s;
                s.kind = flat::StatementKind::For;
                s.span = st.span;
                s.iterator = slot;
                s.rhs = rg;
                target->push_back(std::move(s));
                target = &target->back().body;
            }
            ++ctx.loop_depth;
            translate_statements(st.body, ctx, *target);
            --ctx.loop_depth;
            for (auto it = saved.rbegin(); it != saved.rend(); ++it) {
                if (it->second < 0) ctx.fn->name_to_slot.erase(it->first);
                else ctx.fn->name_to_slot[it->first] = it->second;
            }
            break;
        }
        case ast::StatementKind::While: {
            flat::Statement s;
            s.kind = flat::StatementKind::While;
            s.span = st.span;
            if (!st.condition) break;
            s.rhs = translate(*st.condition, ctx);
            if (!s.rhs) break;
            if (!check_condition(s.rhs, st.condition->span, "a while-statement", ctx)) break;
            ++ctx.loop_depth;
            translate_statements(st.body, ctx, s.body);
            --ctx.loop_depth;
            out.push_back(std::move(s));
            break;
        }
        case ast::StatementKind::When: {
            if (ctx.fn) {
                diags.error("F010", st.span, "when-statements are not allowed in functions");
                break;
            }
            if (ctx.in_when) {
                diags.error("F010", st.span, "when-statements cannot be nested");
                break;
            }
            flat::Statement s;
            s.kind = flat::StatementKind::When;
            s.span = st.span;
            ctx.in_when = true;
            for (const auto& br : st.branches) {
                flat::StatementBranch fb;
                if (br.condition) {
                    fb.condition = translate(*br.condition, ctx);
                    if (!fb.condition) break;
                }
                translate_statements(br.body, ctx, fb.body);
                s.branches.push_back(std::move(fb));
            }
            ctx.in_when = false;
            out.push_back(std::move(s));
            break;
        }
        case ast::StatementKind::Break: {
            if (ctx.loop_depth == 0) {
                diags.error("F010", st.span, "`break` outside a loop");
                break;
            }
            flat::Statement s;
            s.kind = flat::StatementKind::Break;
            s.span = st.span;
            out.push_back(std::move(s));
            break;
        }
        case ast::StatementKind::Return: {
            if (!ctx.fn) {
                diags.error("F010", st.span, "`return` is only allowed in functions");
                break;
            }
            flat::Statement s;
            s.kind = flat::StatementKind::Return;
            s.span = st.span;
            out.push_back(std::move(s));
            break;
        }
        }
    }
}

}  // namespace lbrm::flatten
