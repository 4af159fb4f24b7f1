// Lowering, part 2: flat expressions -> DAG nodes.
//
// Variables become their symbols, folded parameters their values; operators and elementary
// builtins map to DAG constructors (which establish the canonical form); the DAE operators (pre,
// edge, change, sample, initial, terminal) to Event nodes. der(x) of a variable is the symbol
// der(x); der(e) of an expression is expanded by symbolic time differentiation. A user call is
// one Call node per scalar element of the output used, array arguments Array nodes. Builtins
// that scalarization leaves (array reductions of call results, size, ...) are folded when their
// value is known at compile time, else reduced elementwise where that is exact, else R001.
#include "lang/dae/lower_context.hpp"

#include "lang/expr/builtins.hpp"
#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace lbrm::dae::detail {

using flat::Builtin;
using flat::ExprKind;
using symbolic::kNoNode;

namespace {

std::string builtin_text(Builtin b) { return std::string(expr::builtin_name(b)); }

}  // namespace

NodeId Lowerer::symbol_node(std::int32_t s) {
    const auto k = static_cast<std::size_t>(s);
    if (k >= symbol_nodes_.size()) symbol_nodes_.resize(std::max(k + 1, system.symbols.size()), kNoNode);
    if (symbol_nodes_[k] == kNoNode) symbol_nodes_[k] = system.dag.symbol(s);
    return symbol_nodes_[k];
}

void Lowerer::unsupported(syntax::Span span, const std::string& what) {
    diags.error("R001", span, what);
}

std::optional<expr::ExprType> Lowerer::type_of(const flat::Expr& e) {
    syntax::Diagnostics quiet(quiet_sources);
    return expr::type_of(e, types, quiet);
}

NodeId Lowerer::constant_of(const expr::Value& v, syntax::Span span) {
    if (!v.is_scalar()) {
        unsupported(span, "unsupported: an array value where a scalar is expected");
        return kNoNode;
    }
    if (v.type == flat::ScalarType::String) {
        unsupported(span, "unsupported: a String value in an equation");
        return kNoNode;
    }
    return system.dag.constant(v.as_real());
}

NodeId Lowerer::scalar(const flat::Expr& e) {
    symbolic::Dag& dag = system.dag;
    switch (e.kind) {
    case ExprKind::Constant:
        if (!e.value) return kNoNode;
        return constant_of(*e.value, e.span);
    case ExprKind::Var: {
        const auto idx = static_cast<std::size_t>(e.index);
        if (idx >= system.model.variables.size()) {
            unsupported(e.span, "unsupported: a reference to an unknown variable");
            return kNoNode;
        }
        if (!var_values.empty())
            if (auto it = var_values.find(e.index); it != var_values.end()) return it->second;
        std::int32_t s = system.symbol_of_variable[idx];
        if (s >= 0) return symbol_node(s);
        if (const auto& v = params.value(e.index)) return constant_of(*v, e.span);
        unsupported(e.span, fmt::format("unsupported: the String variable `{}` changes at run "
                                        "time (its value is not known at compile time)",
                                        system.model.variables[idx].name));
        return kNoNode;
    }
    case ExprKind::Local: {
        auto it = locals_.find(e.index);
        if (it == locals_.end() || it->second.elements.size() != 1 || !it->second.dims.empty()) {
            unsupported(e.span, "unsupported: a function-local variable in an equation");
            return kNoNode;
        }
        return it->second.elements[0];
    }
    case ExprKind::Time: return dag.time();
    case ExprKind::Unary: {
        if (e.args.empty() || !e.args[0]) return kNoNode;
        NodeId a = scalar(*e.args[0]);
        if (a == kNoNode) return kNoNode;
        return e.op == flat::Op::Not ? dag.logical_not(a) : dag.neg(a);
    }
    case ExprKind::Binary: {
        if (e.args.size() != 2 || !e.args[0] || !e.args[1]) return kNoNode;
        if (e.op >= flat::Op::Lt && e.op <= flat::Op::Ne &&
            (string_valued(*e.args[0]) || string_valued(*e.args[1]))) {
            // Strings are not in the DAG: a comparison of compile-time Strings folds
            if (auto v = expr::try_evaluate(e, params); v && v->is_scalar())
                return constant_of(*v, e.span);
            std::string name = runtime_string(e);
            unsupported(e.span, name.empty()
                                    ? std::string("unsupported: a comparison of String values "
                                                  "not known at compile time")
                                    : fmt::format("unsupported: the String variable `{}` changes "
                                                  "at run time (its value is not known at "
                                                  "compile time)",
                                                  name));
            return kNoNode;
        }
        NodeId a = scalar(*e.args[0]);
        if (a == kNoNode) return kNoNode;
        NodeId b = scalar(*e.args[1]);
        if (b == kNoNode) return kNoNode;
        switch (e.op) {
        case flat::Op::Add:
        case flat::Op::ElemAdd: return dag.add(a, b);
        case flat::Op::Sub:
        case flat::Op::ElemSub: return dag.sub(a, b);
        case flat::Op::Mul:
        case flat::Op::ElemMul: return dag.mul(a, b);
        case flat::Op::Div:
        case flat::Op::ElemDiv: return dag.div(a, b);
        case flat::Op::Pow:
        case flat::Op::ElemPow: return dag.pow(a, b);
        case flat::Op::Lt: return dag.compare(symbolic::Cmp::Lt, a, b);
        case flat::Op::Le: return dag.compare(symbolic::Cmp::Le, a, b);
        case flat::Op::Gt: return dag.compare(symbolic::Cmp::Gt, a, b);
        case flat::Op::Ge: return dag.compare(symbolic::Cmp::Ge, a, b);
        case flat::Op::Eq: return dag.compare(symbolic::Cmp::Eq, a, b);
        case flat::Op::Ne: return dag.compare(symbolic::Cmp::Ne, a, b);
        case flat::Op::And: {
            NodeId ops[] = {a, b};
            return dag.logical_and(ops);
        }
        case flat::Op::Or: {
            NodeId ops[] = {a, b};
            return dag.logical_or(ops);
        }
        case flat::Op::Neg:
        case flat::Op::Not: break;
        }
        return kNoNode;
    }
    case ExprKind::If: {
        // {c1, t1, c2, t2, ..., else}, built from the else branch outwards
        if (e.args.empty() || e.args.size() % 2 == 0) return kNoNode;
        NodeId result = scalar(*e.args.back());
        if (result == kNoNode) return kNoNode;
        for (std::size_t k = e.args.size() - 1; k >= 2; k -= 2) {
            NodeId c = scalar(*e.args[k - 2]);
            if (c == kNoNode) return kNoNode;
            NodeId t = scalar(*e.args[k - 1]);
            if (t == kNoNode) return kNoNode;
            result = dag.if_then_else(c, t, result);
        }
        return result;
    }
    case ExprKind::Call:
        if (e.builtin != Builtin::None) return builtin(e);
        {
            LoweredValue out;
            if (!call_outputs(e, 0, out)) return kNoNode;
            if (out.elements.size() != 1 || !out.dims.empty()) {
                unsupported(e.span,
                            "unsupported: an array-valued function call where a scalar is "
                            "expected");
                return kNoNode;
            }
            return out.elements[0];
        }
    case ExprKind::Index: return index(e);
    case ExprKind::Reduction:
    case ExprKind::Array:
    case ExprKind::Range:
    case ExprKind::Colon:
    case ExprKind::Iterator:
    case ExprKind::Tuple: break;
    }
    // what scalarization left and is constant folds; the rest cannot be lowered
    if (auto v = expr::try_evaluate(e, params)) return constant_of(*v, e.span);
    unsupported(e.span, "unsupported: this expression in an equation (a reduction, range or array "
                        "that is not expanded to scalars)");
    return kNoNode;
}

NodeId Lowerer::der(const flat::Expr& e) {
    if (e.args.empty() || !e.args[0]) return kNoNode;
    const flat::Expr& arg = *e.args[0];
    if (arg.kind == ExprKind::Var) {
        std::int32_t s = system.symbol_of_variable[static_cast<std::size_t>(arg.index)];
        if (s < 0) return system.dag.zero();  // a folded parameter
        auto d = rules.time_derivative(s);
        return d ? symbol_node(*d) : system.dag.zero();
    }
    NodeId inner = scalar(arg);
    if (inner == kNoNode) return kNoNode;
    auto d = symbolic::time_derivative(system.dag, inner, rules, &derivative_memo);
    if (!d) {
        diags.error("R006", e.span, fmt::format("cannot differentiate the argument of `der`: {}",
                                                d.failure));
        return kNoNode;
    }
    return d.node;
}

NodeId Lowerer::builtin(const flat::Expr& e) {
    symbolic::Dag& dag = system.dag;
    // arguments as scalars (null = absent)
    auto arg = [&](std::size_t k) -> NodeId {
        if (k >= e.args.size() || !e.args[k]) return kNoNode;
        return scalar(*e.args[k]);
    };
    auto has = [&](std::size_t k) { return k < e.args.size() && e.args[k]; };
    auto fn1 = [&](symbolic::Fn f) -> NodeId {
        NodeId a = arg(0);
        return a == kNoNode ? kNoNode : dag.fn(f, a);
    };
    auto fn2 = [&](symbolic::Fn f) -> NodeId {
        NodeId a = arg(0);
        if (a == kNoNode) return kNoNode;
        NodeId b = arg(1);
        return b == kNoNode ? kNoNode : dag.fn(f, a, b);
    };
    auto event = [&](symbolic::EventOp op, std::size_t nargs) -> NodeId {
        std::vector<NodeId> xs;
        for (std::size_t k = 0; k < nargs; ++k) {
            NodeId a = arg(k);
            if (a == kNoNode) return kNoNode;
            xs.push_back(a);
        }
        return dag.event(op, xs);
    };
    switch (e.builtin) {
    case Builtin::Der: return der(e);
    case Builtin::Gradient: return gradient(e);
    case Builtin::Pre:
    case Builtin::Edge:
    case Builtin::Change: {
        if (!var_values.empty() && has(0) && e.args[0]->kind == ExprKind::Var) {
            // in a when-statement: pre(v) is the value before the event even when the branch
            // assigned v already; edge/change compare the new value with it
            const std::int32_t v = e.args[0]->index;
            const std::int32_t s = system.symbol_of_variable[static_cast<std::size_t>(v)];
            auto it = var_values.find(v);
            if (s >= 0 && it != var_values.end()) {
                NodeId sym = dag.symbol(s);
                NodeId before = dag.event(symbolic::EventOp::Pre, std::span<const NodeId>(&sym, 1));
                if (e.builtin == Builtin::Pre) return before;
                if (e.builtin == Builtin::Change)
                    return dag.compare(symbolic::Cmp::Ne, it->second, before);
                NodeId ops[] = {it->second, dag.logical_not(before)};
                return dag.logical_and(ops);
            }
        }
        NodeId a = arg(0);
        if (a == kNoNode) return kNoNode;
        if (dag.is_constant(a)) {  // of a folded parameter
            if (e.builtin == Builtin::Pre) return a;
            return dag.zero();
        }
        if (e.builtin == Builtin::Pre && dag.node(a).kind != symbolic::Kind::Symbol) {
            unsupported(e.span, "unsupported: `pre` of an expression that is not a variable");
            return kNoNode;
        }
        return dag.event(e.builtin == Builtin::Pre    ? symbolic::EventOp::Pre
                         : e.builtin == Builtin::Edge ? symbolic::EventOp::Edge
                                                      : symbolic::EventOp::Change,
                         std::span<const NodeId>(&a, 1));
    }
    case Builtin::Initial: return event(symbolic::EventOp::Initial, 0);
    case Builtin::Terminal: return event(symbolic::EventOp::Terminal, 0);
    case Builtin::Sample: return event(symbolic::EventOp::Sample, 2);
    case Builtin::NoEvent: return fn1(symbolic::Fn::NoEvent);
    case Builtin::Smooth: return fn2(symbolic::Fn::Smooth);
    case Builtin::Homotopy: {
        if (!has(1)) {  // no simplified model given: the actual one
            return arg(0);
        }
        return fn2(symbolic::Fn::Homotopy);
    }
    case Builtin::Delay: {
        NodeId x = arg(0), dt = x == kNoNode ? kNoNode : arg(1);
        if (dt == kNoNode) return kNoNode;
        NodeId dmax = has(2) ? arg(2) : dt;  // delay(e, d) = delay(e, d, d)
        if (dmax == kNoNode) return kNoNode;
        NodeId xs[] = {x, dt, dmax};
        return dag.fn(symbolic::Fn::Delay, xs);
    }
    case Builtin::Sin: return fn1(symbolic::Fn::Sin);
    case Builtin::Cos: return fn1(symbolic::Fn::Cos);
    case Builtin::Tan: return fn1(symbolic::Fn::Tan);
    case Builtin::Asin: return fn1(symbolic::Fn::Asin);
    case Builtin::Acos: return fn1(symbolic::Fn::Acos);
    case Builtin::Atan: return fn1(symbolic::Fn::Atan);
    case Builtin::Atan2: return fn2(symbolic::Fn::Atan2);
    case Builtin::Sinh: return fn1(symbolic::Fn::Sinh);
    case Builtin::Cosh: return fn1(symbolic::Fn::Cosh);
    case Builtin::Tanh: return fn1(symbolic::Fn::Tanh);
    case Builtin::Exp: return fn1(symbolic::Fn::Exp);
    case Builtin::Log: return fn1(symbolic::Fn::Log);
    case Builtin::Log10: return fn1(symbolic::Fn::Log10);
    case Builtin::Sqrt: return fn1(symbolic::Fn::Sqrt);
    case Builtin::Abs: return fn1(symbolic::Fn::Abs);
    case Builtin::Sign: return fn1(symbolic::Fn::Sign);
    case Builtin::Ceil: return fn1(symbolic::Fn::Ceil);
    case Builtin::Floor: return fn1(symbolic::Fn::Floor);
    case Builtin::Integer: return fn1(symbolic::Fn::Integer);
    case Builtin::Mod: return fn2(symbolic::Fn::Mod);
    case Builtin::Rem: return fn2(symbolic::Fn::Rem);
    case Builtin::Div: return fn2(symbolic::Fn::Div);
    case Builtin::IntegerOfEnum:  // an enumeration value is its ordinal already
    case Builtin::RealOf: return arg(0);
    case Builtin::Min:
    case Builtin::Max:
    case Builtin::Sum:
    case Builtin::Product: {
        const bool two = (e.builtin == Builtin::Min || e.builtin == Builtin::Max) && has(1);
        if (two) return fn2(e.builtin == Builtin::Min ? symbolic::Fn::Min : symbolic::Fn::Max);
        // of one array argument (e.g. an array-valued call scalarization kept): elementwise
        if (auto v = expr::try_evaluate(e, params)) return constant_of(*v, e.span);
        if (!has(0)) return kNoNode;
        LoweredValue xs;
        if (!value(*e.args[0], xs)) return kNoNode;
        if (e.builtin == Builtin::Sum) return dag.add(xs.elements);
        if (e.builtin == Builtin::Product) return dag.mul(xs.elements);
        if (xs.elements.empty()) {
            unsupported(e.span, fmt::format("unsupported: `{}` of an empty array",
                                            builtin_text(e.builtin)));
            return kNoNode;
        }
        NodeId r = xs.elements[0];
        for (std::size_t k = 1; k < xs.elements.size(); ++k)
            r = dag.fn(e.builtin == Builtin::Min ? symbolic::Fn::Min : symbolic::Fn::Max, r,
                       xs.elements[k]);
        return r;
    }
    default: break;
    }
    if (!expr::is_dynamic_builtin(e.builtin))
        if (auto v = expr::try_evaluate(e, params)) return constant_of(*v, e.span);
    unsupported(e.span,
                fmt::format("unsupported: `{}` in an equation", builtin_text(e.builtin)));
    return kNoNode;
}

NodeId Lowerer::index(const flat::Expr& e) {
    if (e.args.size() < 2 || !e.args[0]) return kNoNode;
    if (auto v = expr::try_evaluate(e, params)) return constant_of(*v, e.span);
    LoweredValue base;
    if (!value(*e.args[0], base)) return kNoNode;
    const std::size_t nsubs = e.args.size() - 1;
    if (nsubs != base.dims.size()) {
        unsupported(e.span, "unsupported: a slice where a scalar is expected");
        return kNoNode;
    }
    // constant subscripts select an element; run-time ones an if-chain over the elements
    std::vector<std::int64_t> fixed(nsubs, -1);
    std::vector<NodeId> dynamic(nsubs, kNoNode);
    for (std::size_t d = 0; d < nsubs; ++d) {
        const flat::Expr* sub = e.args[d + 1].get();
        if (!sub || sub->kind == ExprKind::Colon) {
            unsupported(e.span, "unsupported: a slice where a scalar is expected");
            return kNoNode;
        }
        if (auto v = expr::try_evaluate(*sub, params); v && v->is_scalar()) {
            std::int64_t k = v->as_integer();
            if (k < 1 || k > base.dims[d]) {
                unsupported(sub->span, fmt::format("index {} out of bounds 1..{}", k, base.dims[d]));
                return kNoNode;
            }
            fixed[d] = k - 1;
        } else {
            dynamic[d] = scalar(*sub);
            if (dynamic[d] == kNoNode) return kNoNode;
        }
    }
    symbolic::Dag& dag = system.dag;
    // walk all elements matching the fixed subscripts; the last match is the else branch
    NodeId result = kNoNode;
    const std::size_t count = base.elements.size();
    for (std::size_t lin = count; lin-- > 0;) {
        std::size_t rest = lin;
        std::vector<std::int64_t> at(nsubs);
        for (std::size_t d = nsubs; d-- > 0;) {
            at[d] = static_cast<std::int64_t>(rest % static_cast<std::size_t>(base.dims[d]));
            rest /= static_cast<std::size_t>(base.dims[d]);
        }
        bool match = true;
        std::vector<NodeId> conds;
        for (std::size_t d = 0; d < nsubs; ++d) {
            if (fixed[d] >= 0) {
                if (at[d] != fixed[d]) match = false;
            } else {
                conds.push_back(dag.compare(symbolic::Cmp::Eq, dynamic[d],
                                            dag.constant(static_cast<double>(at[d] + 1))));
            }
        }
        if (!match) continue;
        NodeId el = base.elements[lin];
        result = result == kNoNode ? el : dag.if_then_else(dag.logical_and(conds), el, result);
    }
    if (result == kNoNode) unsupported(e.span, "unsupported: indexing an empty array");
    return result;
}

bool Lowerer::value(const flat::Expr& e, LoweredValue& out) {
    out.dims.clear();
    out.elements.clear();
    switch (e.kind) {
    case ExprKind::Array: {
        bool first = true;
        std::vector<std::int64_t> inner;
        for (const auto& a : e.args) {
            if (!a) return false;
            LoweredValue x;
            if (!value(*a, x)) return false;
            if (first) inner = x.dims;
            else if (x.dims != inner) {
                unsupported(e.span, "unsupported: an array whose elements differ in shape");
                return false;
            }
            first = false;
            out.elements.insert(out.elements.end(), x.elements.begin(), x.elements.end());
        }
        out.dims.push_back(static_cast<std::int64_t>(e.args.size()));
        out.dims.insert(out.dims.end(), inner.begin(), inner.end());
        return true;
    }
    case ExprKind::Constant:
        if (e.value && !e.value->is_scalar()) {
            if (e.value->type == flat::ScalarType::String) {
                unsupported(e.span, "unsupported: a String value in an equation");
                return false;
            }
            out.dims = e.value->dims;
            for (std::int64_t k = 0; k < e.value->element_count(); ++k)
                out.elements.push_back(system.dag.constant(e.value->as_real(k)));
            return true;
        }
        break;
    case ExprKind::Local: {
        auto it = locals_.find(e.index);
        if (it != locals_.end()) {
            out = it->second;
            return true;
        }
        break;
    }
    case ExprKind::Call:
        if (e.builtin == Builtin::None) return call_outputs(e, 0, out);
        if (e.builtin != Builtin::Der && !expr::is_dynamic_builtin(e.builtin)) {
            // array-valued builtins (zeros, fill, ...) of constants
            if (auto v = expr::try_evaluate(e, params); v && !v->is_scalar()) {
                flat::Expr c;
                c.kind = ExprKind::Constant;
                c.span = e.span;
                c.value = std::make_shared<const expr::Value>(std::move(*v));
                return value(c, out);
            }
        }
        break;
    default: break;
    }
    NodeId n = scalar(e);
    if (n == kNoNode) return false;
    out.elements.push_back(n);
    return true;
}

bool Lowerer::call_arguments(const flat::Expr& call, std::vector<NodeId>& out) {
    // memoized only outside default arguments, where the same call node may see other locals
    const bool memoize = locals_.empty() && var_values.empty();
    if (auto it = call_args_memo_.find(&call); memoize && it != call_args_memo_.end()) {
        out = it->second;
        return true;
    }
    const auto fi = static_cast<std::size_t>(call.index);
    // copies: deriving functions may append to model.functions while arguments are lowered
    const std::vector<std::int32_t> inputs = system.model.functions[fi].inputs;
    out.clear();
    auto saved_locals = std::move(locals_);
    locals_.clear();
    bool ok = true;
    for (std::size_t k = 0; k < inputs.size() && ok; ++k) {
        LoweredValue v;
        const flat::Expr* given = k < call.args.size() ? call.args[k].get() : nullptr;
        if (given) {
            // arguments are expressions of the caller, not of the callee's locals
            auto callee_locals = std::move(locals_);
            locals_ = saved_locals;
            ok = value(*given, v);
            locals_ = std::move(callee_locals);
        } else {
            flat::ExprPtr def =
                system.model.functions[fi].locals[static_cast<std::size_t>(inputs[k])].default_value;
            if (!def) {
                unsupported(call.span,
                            fmt::format("argument {} of `{}` is missing and has no default", k + 1,
                                        system.model.functions[fi].name));
                ok = false;
                break;
            }
            // a default may use earlier inputs: they are bound in locals_
            ok = value(*def, v);
        }
        if (!ok) break;
        out.push_back(v.dims.empty() ? v.elements[0] : system.dag.array(v.dims, v.elements));
        locals_[inputs[k]] = std::move(v);
    }
    locals_ = std::move(saved_locals);
    if (ok && memoize) call_args_memo_[&call] = out;
    return ok;
}

bool Lowerer::call_outputs(const flat::Expr& call, std::int32_t output, LoweredValue& out) {
    out.dims.clear();
    out.elements.clear();
    if (call.index < 0 || static_cast<std::size_t>(call.index) >= system.model.functions.size())
        return false;
    const auto& fn = system.model.functions[static_cast<std::size_t>(call.index)];
    if (output < 0 || static_cast<std::size_t>(output) >= fn.outputs.size()) {
        unsupported(call.span, fmt::format("`{}` has no output {}", fn.name, output + 1));
        return false;
    }
    std::string fname = fn.name;
    std::vector<expr::ExprType> outs;
    {
        syntax::Diagnostics quiet(quiet_sources);
        auto ts = expr::call_output_types(call, types, quiet);
        if (!ts || static_cast<std::size_t>(output) >= ts->size()) {
            unsupported(call.span, fmt::format("unsupported: the outputs of `{}` cannot be typed "
                                               "at compile time",
                                               fname));
            return false;
        }
        outs = std::move(*ts);
    }
    const expr::ExprType& t = outs[static_cast<std::size_t>(output)];
    for (auto d : t.dims)
        if (d < 0) {
            unsupported(call.span, fmt::format("unsupported: an output of `{}` whose size is not "
                                               "known at compile time",
                                               fname));
            return false;
        }
    if (t.scalar == flat::ScalarType::String) {
        unsupported(call.span, fmt::format("unsupported: the String output of `{}` in an equation",
                                           fname));
        return false;
    }
    std::vector<NodeId> args;
    if (!call_arguments(call, args)) return false;
    out.dims = t.dims;
    const std::int64_t n = expr::element_count(t.dims);
    for (std::int64_t k = 0; k < n; ++k)
        out.elements.push_back(
            system.dag.call(call.index, output, static_cast<std::int32_t>(k), args));
    return true;
}

}  // namespace lbrm::dae::detail
