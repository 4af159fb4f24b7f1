// Derivatives of user functions (see function_derivative.hpp): the `derivative` annotation's
// calling convention (Modelica 3.6 section 12.7.1), or the algorithm differentiated source to
// source in forward mode into a new function `f.$der`.
//
// Layout of f.$der: f's inputs (same order), then one derivative input `$der.u` per Real input u;
// then f's outputs (now protected: their values are needed, not returned) and protected locals;
// then the companions of the Real outputs (the outputs of f.$der, in f's output order) and of the
// Real protected locals. A companion has its primal's dimensions, and as initial value the
// derivative of the primal's (a zero if the primal's does not vary), so a companion has a value
// wherever its primal has one. Loop iterators, Integer, Boolean, String and enumeration locals
// have no companion: their derivative is zero; nor have protected locals that cannot vary with
// the inputs (activity analysis: never assigned from an expression reading a varying local).
//
// Statements: `v := e` becomes `$der.v := d(e); v := e` (the derivative first: e may read v);
// `(a, b) := g(x)` becomes `($der.a, $der.b) := g'(x, dx); (a, b) := g(x)` with g' the
// derivative of g; if/while conditions, for ranges, break, return, assert, terminate and calls
// without result are kept; a for loop over values that vary with the inputs is not supported.
// Statement nesting is bounded by the parser's nesting limit, so the statement walk recurses;
// expressions are walked with explicit stacks (function_derivative_expr.hpp).
#include "lang/symbolic/function_derivative.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/types.hpp"
#include "lang/symbolic/function_derivative_expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_map>

namespace lbrm::symbolic {

using flat::ExprKind;
using flat::ExprPtr;
using flat::Statement;
using flat::StatementKind;
namespace ex = lbrm::expr;

namespace {

/// Renumbers Local slots in expressions (iteratively: expressions may be deep), sharing the
/// rewritten nodes.
class SlotRenumber {
public:
    explicit SlotRenumber(const std::vector<std::int32_t>& old_to_new) : old_to_new_(old_to_new) {}

    ExprPtr operator()(const ExprPtr& root) {
        if (!root) return root;
        std::vector<std::pair<ExprPtr, bool>> stack{{root, false}};
        while (!stack.empty()) {
            auto [e, expanded] = stack.back();
            if (memo_.count(e.get())) {
                stack.pop_back();
                continue;
            }
            if (!expanded) {
                stack.back().second = true;
                for (const ExprPtr& a : e->args)
                    if (a && !memo_.count(a.get())) stack.emplace_back(a, false);
                continue;
            }
            stack.pop_back();
            ExprPtr r = e;
            if (e->kind == ExprKind::Local && e->index >= 0 &&
                static_cast<std::size_t>(e->index) < old_to_new_.size()) {
                r = ex::local(old_to_new_[static_cast<std::size_t>(e->index)], e->span);
            } else if (!e->args.empty()) {
                bool changed = false;
                std::vector<ExprPtr> args;
                args.reserve(e->args.size());
                for (const ExprPtr& a : e->args) {
                    args.push_back(a ? memo_.at(a.get()) : a);
                    changed = changed || args.back() != a;
                }
                if (changed) r = ex::with_args(*e, std::move(args));
            }
            memo_.emplace(e.get(), r);
        }
        return memo_.at(root.get());
    }

    std::int32_t slot(std::int32_t old) const {
        return old >= 0 && static_cast<std::size_t>(old) < old_to_new_.size()
                   ? old_to_new_[static_cast<std::size_t>(old)]
                   : old;
    }

    std::vector<Statement> body(const std::vector<Statement>& in) {
        std::vector<Statement> out;
        out.reserve(in.size());
        for (const Statement& s : in) {
            Statement t = s;
            t.lhs = (*this)(s.lhs);
            t.rhs = (*this)(s.rhs);
            t.message = (*this)(s.message);
            t.level = (*this)(s.level);
            t.iterator = s.kind == StatementKind::For ? slot(s.iterator) : s.iterator;
            t.body = body(s.body);
            for (auto& b : t.branches) {
                b.condition = (*this)(b.condition);
                b.body = body(b.body);
            }
            out.push_back(std::move(t));
        }
        return out;
    }

private:
    const std::vector<std::int32_t>& old_to_new_;
    std::unordered_map<const flat::Expr*, ExprPtr> memo_;
};

void collect_iterators(const std::vector<Statement>& body, std::vector<bool>& is_iterator) {
    for (const Statement& s : body) {
        if (s.kind == StatementKind::For && s.iterator >= 0 &&
            static_cast<std::size_t>(s.iterator) < is_iterator.size())
            is_iterator[static_cast<std::size_t>(s.iterator)] = true;
        collect_iterators(s.body, is_iterator);
        for (const auto& b : s.branches) collect_iterators(b.body, is_iterator);
    }
}

/// Does e read one of the `active` locals?
bool reads_active(const ExprPtr& root, const std::vector<bool>& active) {
    if (!root) return false;
    std::vector<const flat::Expr*> stack{root.get()};
    while (!stack.empty()) {
        const flat::Expr* e = stack.back();
        stack.pop_back();
        if (e->kind == ExprKind::Local && e->index >= 0 &&
            static_cast<std::size_t>(e->index) < active.size() &&
            active[static_cast<std::size_t>(e->index)])
            return true;
        for (const ExprPtr& a : e->args)
            if (a) stack.push_back(a.get());
    }
    return false;
}

/// The local an assignment target (`v`, `v[i]`) writes, or -1.
std::int32_t target_slot(const ExprPtr& lhs) {
    const flat::Expr* e = lhs.get();
    if (e && e->kind == ExprKind::Index) e = e->args.empty() ? nullptr : e->args[0].get();
    return e && e->kind == ExprKind::Local ? e->index : -1;
}

/// Marks the locals whose value may depend on the Real inputs (activity analysis, flow
/// insensitive: a local assigned from an active expression anywhere is active everywhere, so it
/// over-approximates, which is safe). Returns true when something changed.
bool mark_active(const std::vector<Statement>& body, std::vector<bool>& active) {
    bool changed = false;
    auto mark = [&](std::int32_t slot) {
        if (slot >= 0 && static_cast<std::size_t>(slot) < active.size() &&
            !active[static_cast<std::size_t>(slot)]) {
            active[static_cast<std::size_t>(slot)] = true;
            changed = true;
        }
    };
    for (const Statement& s : body) {
        if (s.kind == StatementKind::Assign && s.lhs && reads_active(s.rhs, active)) {
            if (s.lhs->kind == ExprKind::Tuple)
                for (const ExprPtr& t : s.lhs->args) mark(target_slot(t));
            else
                mark(target_slot(s.lhs));
        }
        changed = mark_active(s.body, active) || changed;
        for (const auto& b : s.branches) changed = mark_active(b.body, active) || changed;
    }
    return changed;
}

/// The statements of f.$der from those of f (already renumbered to f.$der's slots).
class BodyDeriver {
public:
    BodyDeriver(detail::ExprDeriver& d, const std::vector<std::int32_t>& companion)
        : d_(d), companion_(companion) {}

    bool body(const std::vector<Statement>& in, std::vector<Statement>& out) {
        for (const Statement& s : in)
            if (!statement(s, out)) return false;
        return true;
    }

    std::string why;

private:
    bool fail(std::string w) {
        why = std::move(w);
        return false;
    }
    bool fail_expr() { return fail(d_.why()); }

    /// The companion of an assignment target (`v` or `v[i, :]`) into `out`, null when the target
    /// has none (not Real).
    bool target(const ExprPtr& lhs, ExprPtr& out) {
        out = nullptr;
        if (!lhs) return true;
        const flat::Expr* base = lhs.get();
        if (base->kind == ExprKind::Index) base = base->args.empty() ? nullptr : base->args[0].get();
        if (!base || base->kind == ExprKind::Var)
            return fail("an assignment to a model variable is not part of a function");
        if (base->kind != ExprKind::Local)
            return fail("unsupported: an assignment target that is not a local or an element of one");
        std::int32_t c = base->index >= 0 && static_cast<std::size_t>(base->index) < companion_.size()
                             ? companion_[static_cast<std::size_t>(base->index)]
                             : -1;
        if (c < 0) return true;
        ExprPtr dl = ex::local(c, lhs->span);
        if (lhs->kind == ExprKind::Index) {
            std::vector<ExprPtr> args = lhs->args;
            args[0] = dl;
            dl = ex::with_args(*lhs, std::move(args));
        }
        out = dl;
        return true;
    }

    Statement assign(ExprPtr lhs, ExprPtr rhs, syntax::Span span) {
        Statement s;
        s.kind = StatementKind::Assign;
        s.span = span;
        s.lhs = std::move(lhs);
        s.rhs = std::move(rhs);
        return s;
    }

    bool tuple_assign(const Statement& s, std::vector<Statement>& out) {
        const flat::Expr& tup = *s.lhs;
        std::vector<ExprPtr> targets(tup.args.size());
        bool any = false;
        for (std::size_t k = 0; k < tup.args.size(); ++k) {
            if (!target(tup.args[k], targets[k])) return false;
            any = any || targets[k];
        }
        if (any) {
            ExprPtr dcall;
            const FunctionDerivative* used = nullptr;
            if (!d_.derive_call(s.rhs, dcall, used)) return fail_expr();
            std::vector<ExprPtr> dtuple;
            for (std::size_t k = 0; k < targets.size(); ++k) {
                if (!targets[k]) continue;
                std::int32_t pos = used && k < used->output_of.size() ? used->output_of[k] : -1;
                if (pos < 0) {
                    // this output does not vary here: its companion is zero
                    ExprPtr z = d_.zero_like(tup.args[k]);
                    if (!z) return fail_expr();
                    out.push_back(assign(targets[k], z, s.span));
                    continue;
                }
                if (dtuple.size() <= static_cast<std::size_t>(pos))
                    dtuple.resize(static_cast<std::size_t>(pos) + 1);
                dtuple[static_cast<std::size_t>(pos)] = targets[k];
            }
            if (!dtuple.empty()) out.push_back(assign(ex::tuple(dtuple, tup.span), dcall, s.span));
        }
        out.push_back(s);
        return true;
    }

    bool statement(const Statement& s, std::vector<Statement>& out) {
        switch (s.kind) {
        case StatementKind::Assign: {
            if (!s.lhs || !s.rhs) return fail("a malformed assignment");
            if (s.lhs->kind == ExprKind::Tuple) return tuple_assign(s, out);
            ExprPtr dl;
            if (!target(s.lhs, dl)) return false;
            if (dl) {
                ExprPtr dr = d_.derive_or_zero(s.rhs);
                if (!dr) return fail_expr();
                out.push_back(assign(dl, dr, s.span));
            }
            out.push_back(s);
            return true;
        }
        case StatementKind::If: {
            Statement t = s;
            for (auto& b : t.branches) {
                std::vector<Statement> body;
                if (!this->body(b.body, body)) return false;
                b.body = std::move(body);
            }
            out.push_back(std::move(t));
            return true;
        }
        case StatementKind::For:
        case StatementKind::While: {
            if (s.kind == StatementKind::For) {
                ExprPtr dr;
                if (!d_.derive(s.rhs, dr)) return fail_expr();
                if (dr)
                    return fail("unsupported: a for loop over values that vary with the inputs");
            }
            Statement t = s;
            t.body.clear();
            if (!body(s.body, t.body)) return false;
            out.push_back(std::move(t));
            return true;
        }
        case StatementKind::Call:
        case StatementKind::Break:
        case StatementKind::Return:
        case StatementKind::Assert:
        case StatementKind::Terminate: out.push_back(s); return true;
        case StatementKind::When:
        case StatementKind::Reinit: return fail("`when` and `reinit` are not part of a function");
        }
        return fail("an unknown statement");
    }

    detail::ExprDeriver& d_;
    const std::vector<std::int32_t>& companion_;
};

flat::FunctionVar companion_of(const flat::FunctionVar& v, flat::FunctionVar::Role role) {
    flat::FunctionVar c;
    c.name = "$der." + v.name;
    c.type = flat::ScalarType::Real;
    c.role = role;
    c.dims = v.dims;
    c.span = v.span;
    return c;
}

}  // namespace

bool FunctionDeriver::needs_zero_derivative(std::int32_t f, std::size_t k) const {
    auto it = zero_derivative_.find(f);
    return it != zero_derivative_.end() && k < it->second.size() && it->second[k];
}

const FunctionDerivative* FunctionDeriver::derive(std::int32_t f, std::string& why) {
    if (auto it = derived_.find(f); it != derived_.end()) return &it->second;
    if (auto it = failed_.find(f); it != failed_.end()) {
        why = it->second;
        return nullptr;
    }
    if (f < 0 || static_cast<std::size_t>(f) >= model_.functions.size()) {
        why = fmt::format("no function with index {}", f);
        return nullptr;
    }
    const flat::Function& fn = model_.functions[static_cast<std::size_t>(f)];
    bool annotated = std::any_of(fn.derivatives.begin(), fn.derivatives.end(),
                                 [](const auto& a) { return a.order == 1; });
    if (annotated) {
        const FunctionDerivative* r = from_annotation(f, why);  // stored in derived_
        if (!r) failed_.insert_or_assign(f, why);
        return r;
    }
    const FunctionDerivative* r = derive_algorithm(f, why);
    if (!r) {
        failed_.insert_or_assign(f, why);
        return nullptr;
    }
    return &derived_.insert_or_assign(f, *r).first->second;
}

const FunctionDerivative* FunctionDeriver::from_annotation(std::int32_t f, std::string& why) {
    const flat::Function& fn = model_.functions[static_cast<std::size_t>(f)];
    const flat::DerivativeAnnotation* a = nullptr;
    for (const auto& d : fn.derivatives)
        if (d.order == 1 && !a) a = &d;
    if (fn.impure) {
        why = fmt::format("function `{}` is impure", fn.name);
        return nullptr;
    }
    if (!a || a->function < 0 || static_cast<std::size_t>(a->function) >= model_.functions.size()) {
        why = fmt::format("the derivative annotation of `{}` names no function", fn.name);
        return nullptr;
    }
    const flat::Function& g = model_.functions[static_cast<std::size_t>(a->function)];
    auto listed = [](const std::vector<std::string>& names, const std::string& n) {
        return std::find(names.begin(), names.end(), n) != names.end();
    };
    FunctionDerivative fd;
    fd.function = a->function;
    std::size_t n = fn.inputs.size();
    fd.derivative_input.assign(n, -1);
    std::vector<bool> zero(n, false);
    auto next = static_cast<std::int32_t>(n);
    for (std::size_t i = 0; i < n; ++i) {
        const flat::FunctionVar& v = fn.locals[static_cast<std::size_t>(fn.inputs[i])];
        if (listed(a->zero_derivative, v.name)) {
            zero[i] = true;
            continue;
        }
        if (listed(a->no_derivative, v.name) || v.type != flat::ScalarType::Real) continue;
        fd.derivative_input[i] = next++;
    }
    if (g.inputs.size() != static_cast<std::size_t>(next)) {
        why = fmt::format("derivative `{}` of `{}` has {} inputs, expected {} (the inputs of `{}`, "
                          "then one derivative per Real input not declared noDerivative or "
                          "zeroDerivative)",
                          g.name, fn.name, g.inputs.size(), next, fn.name);
        return nullptr;
    }
    for (std::size_t i = 0; i < g.inputs.size(); ++i) {
        const flat::FunctionVar& gv = g.locals[static_cast<std::size_t>(g.inputs[i])];
        flat::ScalarType want =
            i < n ? fn.locals[static_cast<std::size_t>(fn.inputs[i])].type : flat::ScalarType::Real;
        if (gv.type != want) {
            why = fmt::format("input `{}` of derivative `{}` of `{}` has the wrong type", gv.name,
                              g.name, fn.name);
            return nullptr;
        }
    }
    std::int32_t k = 0;
    for (std::int32_t slot : fn.outputs) {
        bool real = fn.locals[static_cast<std::size_t>(slot)].type == flat::ScalarType::Real;
        fd.output_of.push_back(real ? k++ : -1);
    }
    if (g.outputs.size() < static_cast<std::size_t>(k)) {
        why = fmt::format("derivative `{}` of `{}` has {} outputs, expected one per Real output "
                          "({})",
                          g.name, fn.name, g.outputs.size(), k);
        return nullptr;
    }
    for (std::int32_t o = 0; o < k; ++o)
        if (g.locals[static_cast<std::size_t>(g.outputs[static_cast<std::size_t>(o)])].type !=
            flat::ScalarType::Real) {
            why = fmt::format("output {} of derivative `{}` of `{}` is not Real", o + 1, g.name,
                              fn.name);
            return nullptr;
        }
    if (std::find(zero.begin(), zero.end(), true) != zero.end()) zero_derivative_[f] = zero;
    return &derived_.insert_or_assign(f, fd).first->second;
}

const FunctionDerivative* FunctionDeriver::derive_for_call(std::int32_t f,
                                                           const std::vector<bool>& nonzero,
                                                           std::string& why) {
    const FunctionDerivative* fd = derive(f, why);
    if (!fd) return nullptr;
    for (std::size_t k = 0; k < nonzero.size(); ++k) {
        if (!nonzero[k] || !needs_zero_derivative(f, k)) continue;
        // the annotation holds only for a constant input k: differentiate the algorithm instead
        std::string inner;
        const FunctionDerivative* alt = derive_algorithm(f, inner);
        if (!alt) {
            const flat::Function& fn = model_.functions[static_cast<std::size_t>(f)];
            why = fmt::format("input `{}` is zeroDerivative in the derivative annotation of `{}` "
                              "but varies here, and the algorithm cannot be differentiated: {}",
                              fn.locals[static_cast<std::size_t>(fn.inputs[k])].name, fn.name,
                              inner);
        }
        return alt;
    }
    return fd;
}

const FunctionDerivative* FunctionDeriver::derive_algorithm(std::int32_t f, std::string& why) {
    if (auto it = algorithm_derived_.find(f); it != algorithm_derived_.end()) return &it->second;
    if (auto it = algorithm_failed_.find(f); it != algorithm_failed_.end()) {
        why = it->second;
        return nullptr;
    }
    if (f < 0 || static_cast<std::size_t>(f) >= model_.functions.size()) {
        why = fmt::format("no function with index {}", f);
        return nullptr;
    }
    // a copy: deriving nested calls appends to model_.functions
    const flat::Function src = model_.functions[static_cast<std::size_t>(f)];
    if (in_progress_.count(f)) {
        // not cached: the outermost derivation of the cycle records the failure
        why = fmt::format("`{}` is recursive (calls itself through the functions being "
                          "differentiated)",
                          src.name);
        return nullptr;
    }
    auto failure = [&](std::string w) -> const FunctionDerivative* {
        why = w;
        algorithm_failed_.insert_or_assign(f, std::move(w));
        return nullptr;
    };
    if (src.impure) return failure(fmt::format("function `{}` is impure", src.name));
    in_progress_.insert(f);
    struct Leave {
        std::set<std::int32_t>& s;
        std::int32_t f;
        ~Leave() { s.erase(f); }
    } leave{in_progress_, f};

    const std::size_t n = src.locals.size();
    std::vector<bool> is_iterator(n, false);
    collect_iterators(src.body, is_iterator);
    // Real inputs and outputs always have a companion (the calling convention); a protected
    // local only when it can vary with the inputs
    std::vector<bool> active(n, false);
    for (std::int32_t s : src.inputs)
        active[static_cast<std::size_t>(s)] =
            src.locals[static_cast<std::size_t>(s)].type == flat::ScalarType::Real;
    for (bool changed = true; changed;) {
        changed = mark_active(src.body, active);
        for (std::size_t s = 0; s < n; ++s)
            if (!active[s] && reads_active(src.locals[s].default_value, active)) {
                active[s] = true;
                changed = true;
            }
    }
    auto has_companion = [&](std::size_t s) {
        return src.locals[s].type == flat::ScalarType::Real && !is_iterator[s] &&
               (active[s] || src.locals[s].role == flat::FunctionVar::Role::Output);
    };
    using Role = flat::FunctionVar::Role;
    flat::Function out;
    out.name = src.name + ".$der";
    out.span = src.span;
    std::vector<std::int32_t> old_to_new(n, -1), companion_old(n, -1);
    auto add = [&](flat::FunctionVar v) {
        out.locals.push_back(std::move(v));
        return static_cast<std::int32_t>(out.locals.size() - 1);
    };
    for (std::int32_t s : src.inputs) {
        old_to_new[static_cast<std::size_t>(s)] = add(src.locals[static_cast<std::size_t>(s)]);
        out.inputs.push_back(old_to_new[static_cast<std::size_t>(s)]);
    }
    for (std::int32_t s : src.inputs)
        if (has_companion(static_cast<std::size_t>(s))) {
            companion_old[static_cast<std::size_t>(s)] =
                add(companion_of(src.locals[static_cast<std::size_t>(s)], Role::Input));
            out.inputs.push_back(companion_old[static_cast<std::size_t>(s)]);
        }
    for (std::size_t s = 0; s < n; ++s)
        if (old_to_new[s] < 0) {
            flat::FunctionVar v = src.locals[s];
            v.role = Role::Protected;  // f's outputs: computed, not returned
            old_to_new[s] = add(std::move(v));
        }
    for (std::size_t s = 0; s < n; ++s)
        if (src.locals[s].role != Role::Input && has_companion(s))
            companion_old[s] = add(companion_of(
                src.locals[s], src.locals[s].role == Role::Output ? Role::Output : Role::Protected));

    FunctionDerivative fd;
    for (std::int32_t s : src.inputs) {
        std::int32_t c = companion_old[static_cast<std::size_t>(s)];
        auto pos = std::find(out.inputs.begin(), out.inputs.end(), c) - out.inputs.begin();
        fd.derivative_input.push_back(c < 0 ? -1 : static_cast<std::int32_t>(pos));
    }
    for (std::int32_t s : src.outputs) {
        std::int32_t c = companion_old[static_cast<std::size_t>(s)];
        fd.output_of.push_back(c < 0 ? -1 : static_cast<std::int32_t>(out.outputs.size()));
        if (c >= 0) out.outputs.push_back(c);
    }

    // dims and initial values in the new slots; a companion shares its primal's dims
    SlotRenumber renumber(old_to_new);
    std::vector<std::int32_t> companion(out.locals.size(), -1);
    for (std::size_t s = 0; s < n; ++s) {
        flat::FunctionVar& v = out.locals[static_cast<std::size_t>(old_to_new[s])];
        for (auto& d : v.dims) d = renumber(d);
        v.default_value = renumber(v.default_value);
        if (companion_old[s] >= 0) {
            out.locals[static_cast<std::size_t>(companion_old[s])].dims = v.dims;
            companion[static_cast<std::size_t>(old_to_new[s])] = companion_old[s];
        }
    }
    std::vector<Statement> body = renumber.body(src.body);

    detail::ExprDeriver d(model_, out, companion,
                          [this](std::int32_t g, const std::vector<bool>& nonzero, std::string& w) {
                              return derive_for_call(g, nonzero, w);
                          });
    for (std::size_t s = 0; s < n; ++s) {
        if (companion_old[s] < 0) continue;
        const ExprPtr& init = out.locals[static_cast<std::size_t>(old_to_new[s])].default_value;
        if (!init) continue;
        ExprPtr di = d.derive_or_zero(init);
        if (!di)
            return failure(fmt::format("cannot differentiate `{}`: {}", src.name, d.why()));
        out.locals[static_cast<std::size_t>(companion_old[s])].default_value = di;
    }
    BodyDeriver bd(d, companion);
    if (!bd.body(body, out.body))
        return failure(fmt::format("cannot differentiate `{}`: {}", src.name, bd.why));

    // Lowering and reduction each own a deriver on the same model: when the other one derived f
    // already, its `f.$der` (the same function: there is one per f) is reused, not appended twice.
    fd.function = -1;
    for (std::size_t i = 0; i < model_.functions.size() && fd.function < 0; ++i)
        if (model_.functions[i].name == out.name) fd.function = static_cast<std::int32_t>(i);
    if (fd.function < 0) {
        fd.function = static_cast<std::int32_t>(model_.functions.size());
        model_.functions.push_back(std::move(out));
    }
    return &algorithm_derived_.insert_or_assign(f, std::move(fd)).first->second;
}

}  // namespace lbrm::symbolic
