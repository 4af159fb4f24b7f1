// Interpreting flat functions at compile time (Modelica 3.6 chapter 12): binding arguments and
// defaults, sizing locals, executing the algorithm, collecting outputs. Recursion is bounded by
// EvalLimits::max_call_depth, loops by max_loop_iterations (a budget shared by one evaluation).
#include "lang/expr/eval_internal.hpp"
#include "lang/expr/native_functions.hpp"
#include "lang/expr/types.hpp"

#include <fmt/format.h>

namespace lbrm::expr::detail {

using flat::FunctionVar;
using flat::StatementKind;

namespace {

// Converts a value to the declared element type of a local (Integer -> Real); false if the
// types are not assignable.
bool convert_to(Value& v, const FunctionVar& decl) {
    if (v.type == decl.type) {
        return decl.type != ScalarType::Enumeration || decl.enum_type < 0 ||
               v.enum_type == decl.enum_type;
    }
    if (decl.type == ScalarType::Real && v.type == ScalarType::Integer) {
        v.type = ScalarType::Real;
        for (auto x : v.ints) v.reals.push_back(static_cast<double>(x));
        v.ints.clear();
        return true;
    }
    return false;
}

const char* type_word(const FunctionVar& d) {
    switch (d.type) {
    case ScalarType::Real: return "Real";
    case ScalarType::Integer: return "Integer";
    case ScalarType::Boolean: return "Boolean";
    case ScalarType::String: return "String";
    case ScalarType::Enumeration: return "enumeration";
    }
    return "?";
}

Value default_element(const FunctionVar& d) {
    switch (d.type) {
    case ScalarType::Real: return Value::real(0);
    case ScalarType::Integer: return Value::integer(0);
    case ScalarType::Boolean: return Value::boolean(false);
    case ScalarType::String: return Value::string("");
    case ScalarType::Enumeration: return Value::enumeration(d.enum_type, 1);
    }
    return Value::real(0);
}

}  // namespace

std::optional<std::vector<Value>>
Evaluator::call(std::int32_t index, std::vector<std::optional<Value>> args, Span site) {
    const auto& fns = ctx_.functions();
    if (index < 0 || static_cast<std::size_t>(index) >= fns.size()) {
        error("S210", site, "call of an unknown function");
        return std::nullopt;
    }
    const flat::Function& fn = fns[static_cast<std::size_t>(index)];
    if (depth_ == 0) root_site_ = site;
    if (depth_ >= limits_.max_call_depth) {
        // reported where the evaluation entered the recursion (the model's expression), with the
        // call that hit the limit as a note
        error("S228", root_site_.valid() ? root_site_ : site,
              fmt::format("function call depth limit ({}) exceeded calling `{}`",
                          limits_.max_call_depth, fn.name));
        if (diags_ && root_site_.valid() && site.valid())
            diags_->note(site, "the limit was reached in this call");
        return std::nullopt;
    }
    if (args.size() > fn.inputs.size()) {
        error("S204", site,
              fmt::format("`{}` takes {} argument{}, got {}", fn.name, fn.inputs.size(),
                          fn.inputs.size() == 1 ? "" : "s", args.size()));
        return std::nullopt;
    }
    Frame frame;
    frame.fn = &fn;
    frame.locals.resize(fn.locals.size());
    Frame* caller = frame_;
    frame_ = &frame;
    ++depth_;
    struct Restore {
        Evaluator& ev;
        Frame* caller;
        ~Restore() {
            ev.frame_ = caller;
            --ev.depth_;
        }
    } restore{*this, caller};

    auto local_dims = [&](const FunctionVar& d, std::vector<std::int64_t>& dims) -> bool {
        // false on error; a `:` dimension gives -1
        dims.clear();
        for (const flat::ExprPtr& de : d.dims) {
            if (!de) {
                dims.push_back(-1);
                continue;
            }
            auto v = eval(*de);
            if (!v) return false;
            if (!v->is_scalar() || v->type == ScalarType::Real || v->type == ScalarType::String) {
                error("S208", de->span,
                      fmt::format("array size of `{}` must be an Integer", d.name));
                return false;
            }
            dims.push_back(
                v->type == ScalarType::Enumeration
                    ? static_cast<std::int64_t>(
                          ctx_.enums().at(static_cast<std::size_t>(v->enum_type)).literals.size())
                    : v->ints[0]);
        }
        return true;
    };
    auto bind = [&](std::size_t slot, Value v, Span span) -> bool {
        const FunctionVar& d = fn.locals[slot];
        if (!convert_to(v, d)) {
            error("S210", span,
                  fmt::format("`{}` of `{}` is {}, got `{}`", d.name, fn.name, type_word(d),
                              type_text(v)));
            return false;
        }
        std::vector<std::int64_t> dims;
        if (!local_dims(d, dims)) return false;
        bool fits = dims.size() == v.dims.size();
        for (std::size_t k = 0; fits && k < dims.size(); ++k)
            fits = dims[k] < 0 || dims[k] == v.dims[k];
        if (!fits) {
            Value shape_only = default_element(d);
            shape_only.dims = dims;
            error("S224", span,
                  fmt::format(
                      "`{}` of `{}` has size {}, got `{}`", d.name, fn.name,
                      to_string(type_of_value(shape_only)).substr(std::string(type_word(d)).size()),
                      type_text(v)));
            return false;
        }
        frame.locals[slot] = std::move(v);
        return true;
    };

    // inputs: given arguments, then defaults in declaration order (a default may use earlier
    // inputs)
    for (std::size_t k = 0; k < fn.inputs.size(); ++k) {
        auto slot = static_cast<std::size_t>(fn.inputs[k]);
        const FunctionVar& d = fn.locals.at(slot);
        if (k < args.size() && args[k]) {
            if (!bind(slot, std::move(*args[k]), site)) return std::nullopt;
            continue;
        }
        if (!d.default_value) {
            error("S211", site,
                  fmt::format("missing argument `{}` of `{}`, which has no default", d.name,
                              fn.name));
            return std::nullopt;
        }
        auto v = eval(*d.default_value);
        if (!v || !bind(slot, std::move(*v), d.default_value->span)) return std::nullopt;
    }
    if (NativeFunction native = native_function(fn.name)) {  // computed in C++ (native_functions.hpp)
        std::vector<Value> in;
        for (std::int32_t slot : fn.inputs) in.push_back(*frame.locals.at(static_cast<std::size_t>(slot)));
        return native(in, site, diags_);
    }
    // outputs and protected: bindings, or zero-filled arrays of known size so elements can be set
    for (std::size_t slot = 0; slot < fn.locals.size(); ++slot) {
        const FunctionVar& d = fn.locals[slot];
        if (d.role == FunctionVar::Role::Input) continue;
        if (d.default_value) {
            auto v = eval(*d.default_value);
            if (!v || !bind(slot, std::move(*v), d.default_value->span)) return std::nullopt;
            continue;
        }
        if (d.dims.empty()) continue;
        std::vector<std::int64_t> dims;
        if (!local_dims(d, dims)) return std::nullopt;
        bool known = true;
        for (auto x : dims) known &= x >= 0;
        if (!known) continue;
        if (!check_elements(element_count(dims), d.span)) return std::nullopt;
        frame.locals[slot] = Value::filled(default_element(d), dims);
    }

    Flow flow = exec(fn.body);
    if (flow == Flow::Error) return std::nullopt;
    std::vector<Value> outs;
    for (std::int32_t slot : fn.outputs) {
        auto& v = frame.locals.at(static_cast<std::size_t>(slot));
        if (!v) {
            error("S232", site,
                  fmt::format("output `{}` of `{}` is not assigned",
                              fn.locals[static_cast<std::size_t>(slot)].name, fn.name));
            if (diags_) diags_->note(fn.locals[static_cast<std::size_t>(slot)].span, "declared");
            return std::nullopt;
        }
        outs.push_back(*v);
    }
    return outs;
}

Flow Evaluator::exec(const std::vector<flat::Statement>& body) {
    for (const flat::Statement& s : body) {
        Flow f = exec(s);
        if (f != Flow::Normal) return f;
    }
    return Flow::Normal;
}

bool Evaluator::assign(const Expr& lhs, const Value& value, Span span) {
    if (lhs.kind == ExprKind::Var) {
        error("S220", lhs.span, "assignment to a model variable is not evaluated at compile time");
        return false;
    }
    const Expr* target = &lhs;
    if (lhs.kind == ExprKind::Index) target = lhs.args.empty() ? nullptr : lhs.args[0].get();
    if (!target || target->kind != ExprKind::Local || !frame_ || target->index < 0 ||
        static_cast<std::size_t>(target->index) >= frame_->locals.size()) {
        error("S213", lhs.span, "invalid assignment target");
        return false;
    }
    auto slot = static_cast<std::size_t>(target->index);
    const FunctionVar& d = frame_->fn->locals[slot];
    Value v = value;
    if (!convert_to(v, d)) {
        error("S213", span,
              fmt::format("cannot assign `{}` to `{}` of type {}", type_text(v), d.name,
                          type_word(d)));
        return false;
    }
    if (lhs.kind == ExprKind::Local) {
        // a `:` dimension takes the size of the assigned value; declared sizes must match
        auto& cur = frame_->locals[slot];
        std::size_t nd = d.dims.size();
        bool fits = v.dims.size() == nd;
        if (fits && cur && !cur->dims.empty()) {
            for (std::size_t k = 0; k < nd; ++k)
                if (d.dims[k] && cur->dims[k] != v.dims[k]) fits = false;
        }
        if (!fits) {
            error("S224", span,
                  fmt::format("cannot assign `{}` to `{}`: sizes differ", type_text(v), d.name));
            return false;
        }
        cur = std::move(v);
        return true;
    }
    // element or slice assignment: compute the selected flat positions
    auto& cur = frame_->locals[slot];
    if (!cur) {
        error("S231", lhs.span, fmt::format("`{}` is used before it has a value", d.name));
        return false;
    }
    Value& arr = *cur;
    std::size_t nsubs = lhs.args.size() - 1;
    if (nsubs > arr.dims.size()) {
        error("S208", lhs.span, fmt::format("too many subscripts for `{}`", d.name));
        return false;
    }
    std::vector<std::vector<std::int64_t>> picks(arr.dims.size());
    std::vector<std::int64_t> kept;
    for (std::size_t k = 0; k < arr.dims.size(); ++k) {
        const flat::ExprPtr* sub = k < nsubs ? &lhs.args[k + 1] : nullptr;
        if (!sub || !*sub || (*sub)->kind == ExprKind::Colon) {
            for (std::int64_t i = 1; i <= arr.dims[k]; ++i) picks[k].push_back(i);
            kept.push_back(arr.dims[k]);
            continue;
        }
        auto s = eval(**sub);
        if (!s) return false;
        if (s->type == ScalarType::Real || s->type == ScalarType::String || s->dims.size() > 1) {
            error("S208", (*sub)->span, "subscript must be an Integer scalar or vector");
            return false;
        }
        if (!s->is_scalar()) kept.push_back(s->element_count());
        for (std::int64_t i = 0; i < s->element_count(); ++i) {
            std::int64_t x =
                s->ints[static_cast<std::size_t>(i)] + (s->type == ScalarType::Boolean ? 1 : 0);
            if (x < 1 || x > arr.dims[k]) {
                error("S223", (*sub)->span,
                      fmt::format("index {} is out of bounds for size {}", x, arr.dims[k]));
                return false;
            }
            picks[k].push_back(x);
        }
    }
    if (v.dims != kept) {
        error("S224", span,
              fmt::format("cannot assign `{}` to a part of `{}` of size {}", type_text(v), d.name,
                          kept.empty() ? 1 : element_count(kept)));
        return false;
    }
    auto st = strides(arr.dims);
    std::vector<std::size_t> pos(picks.size(), 0);
    std::int64_t total = element_count(kept);
    for (std::int64_t n = 0; n < total; ++n) {
        std::int64_t fi = 0;
        for (std::size_t k = 0; k < picks.size(); ++k) fi += (picks[k][pos[k]] - 1) * st[k];
        arr.set_element(fi, v.is_scalar() ? v : v.element(n));
        for (std::size_t k = picks.size(); k-- > 0;) {
            if (++pos[k] < picks[k].size()) break;
            pos[k] = 0;
        }
    }
    return true;
}

Flow Evaluator::exec(const flat::Statement& s) {
    switch (s.kind) {
    case StatementKind::Assign: {
        if (!s.lhs || !s.rhs) {
            error("S200", s.span, "malformed assignment");
            return Flow::Error;
        }
        if (s.lhs->kind == ExprKind::Tuple) {
            const Expr& c = *s.rhs;
            if (c.kind != ExprKind::Call || c.builtin != flat::Builtin::None) {
                error("S213", s.span, "an output list must be assigned from a function call");
                return Flow::Error;
            }
            std::vector<std::optional<Value>> args;
            for (const flat::ExprPtr& a : c.args) {
                if (!a) {
                    args.emplace_back();
                    continue;
                }
                auto v = eval(*a);
                if (!v) return Flow::Error;
                args.push_back(std::move(v));
            }
            auto outs = call(c.index, std::move(args), c.span);
            if (!outs) return Flow::Error;
            if (s.lhs->args.size() > outs->size()) {
                error("S213", s.span,
                      fmt::format("{} targets for a function with {} outputs", s.lhs->args.size(),
                                  outs->size()));
                return Flow::Error;
            }
            for (std::size_t k = 0; k < s.lhs->args.size(); ++k)
                if (s.lhs->args[k] && !assign(*s.lhs->args[k], (*outs)[k], s.span))
                    return Flow::Error;
            return Flow::Normal;
        }
        auto v = eval(*s.rhs);
        if (!v) return Flow::Error;
        return assign(*s.lhs, *v, s.span) ? Flow::Normal : Flow::Error;
    }
    case StatementKind::Call: {
        if (!s.rhs) return Flow::Normal;
        const Expr& c = *s.rhs;
        if (c.kind == ExprKind::Call && c.builtin == flat::Builtin::None) {
            std::vector<std::optional<Value>> args;
            for (const flat::ExprPtr& a : c.args) {
                if (!a) {
                    args.emplace_back();
                    continue;
                }
                auto v = eval(*a);
                if (!v) return Flow::Error;
                args.push_back(std::move(v));
            }
            return call(c.index, std::move(args), c.span) ? Flow::Normal : Flow::Error;
        }
        return eval(c) ? Flow::Normal : Flow::Error;
    }
    case StatementKind::If:
        for (const flat::StatementBranch& b : s.branches) {
            if (b.condition) {
                auto c = eval(*b.condition);
                if (!c) return Flow::Error;
                if (c->type != ScalarType::Boolean || !c->is_scalar()) {
                    error("S206", b.condition->span,
                          fmt::format("if condition must be a Boolean scalar, got `{}`",
                                      type_text(*c)));
                    return Flow::Error;
                }
                if (!c->as_bool()) continue;
            }
            return exec(b.body);
        }
        return Flow::Normal;
    case StatementKind::For: {
        if (!s.rhs || !frame_ || s.iterator < 0 ||
            static_cast<std::size_t>(s.iterator) >= frame_->locals.size()) {
            error("S200", s.span, "malformed for statement");
            return Flow::Error;
        }
        auto r = eval(*s.rhs);
        if (!r) return Flow::Error;
        if (r->is_scalar()) {
            error("S214", s.rhs->span, "for range must be an array");
            return Flow::Error;
        }
        auto slot = static_cast<std::size_t>(s.iterator);
        for (std::int64_t i = 1; i <= r->dims[0]; ++i) {
            if (!count_iteration(s.span)) return Flow::Error;
            frame_->locals[slot] = r->dims.size() == 1 ? r->element(i - 1) : r->slice_first(i);
            Flow f = exec(s.body);
            if (f == Flow::Break) break;
            if (f != Flow::Normal) return f;
        }
        return Flow::Normal;
    }
    case StatementKind::While:
        for (;;) {
            if (!s.rhs) return Flow::Error;
            auto c = eval(*s.rhs);
            if (!c) return Flow::Error;
            if (c->type != ScalarType::Boolean || !c->is_scalar()) {
                error("S206", s.rhs->span,
                      fmt::format("while condition must be a Boolean scalar, got `{}`",
                                  type_text(*c)));
                return Flow::Error;
            }
            if (!c->as_bool()) return Flow::Normal;
            if (!count_iteration(s.span)) return Flow::Error;
            Flow f = exec(s.body);
            if (f == Flow::Break) return Flow::Normal;
            if (f != Flow::Normal) return f;
        }
    case StatementKind::Break: return Flow::Break;
    case StatementKind::Return: return Flow::Return;
    case StatementKind::Assert: {
        auto c = s.rhs ? eval(*s.rhs) : std::nullopt;
        if (!c) return Flow::Error;
        if (c->type != ScalarType::Boolean || !c->is_scalar()) {
            error("S206", s.rhs->span, "assert condition must be a Boolean scalar");
            return Flow::Error;
        }
        if (c->as_bool()) return Flow::Normal;
        std::string msg;
        if (s.message) {
            auto m = eval(*s.message);
            if (!m) return Flow::Error;
            msg = m->type == ScalarType::String && m->is_scalar() ? m->as_string() : describe(*m);
        }
        bool warn = false;
        if (s.level) {
            auto l = eval(*s.level);
            if (!l) return Flow::Error;
            warn = l->type == ScalarType::Enumeration && l->ints[0] == 2;
        }
        if (warn) {
            warning("S233", s.span, fmt::format("assertion warning: {}", msg));
            return Flow::Normal;
        }
        error("S226", s.span, fmt::format("assertion failed: {}", msg));
        return Flow::Error;
    }
    case StatementKind::Terminate: {
        std::string msg;
        if (s.message) {
            auto m = eval(*s.message);
            if (!m) return Flow::Error;
            msg = m->type == ScalarType::String && m->is_scalar() ? m->as_string() : describe(*m);
        }
        error("S227", s.span, fmt::format("terminate called: {}", msg));
        return Flow::Error;
    }
    case StatementKind::When:
    case StatementKind::Reinit:
        error("S220", s.span, "`when` and `reinit` are not evaluated at compile time");
        return Flow::Error;
    }
    return Flow::Error;
}

}  // namespace lbrm::expr::detail
