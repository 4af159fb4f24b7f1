// The flattening driver: class name -> flat model (flatten.hpp), and the balance check (4.7).
#include "lang/flatten/flattener.hpp"
#include "lang/syntax/parser.hpp"

#include "lang/expr/builder.hpp"
#include "lang/expr/scalarize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>

namespace lbrm::flatten {

using sema::BuiltinType;
using sema::InstKind;

// ---- adapters --------------------------------------------------------------------------------

std::optional<expr::Value> EvalAdapter::variable(std::int32_t index, syntax::Span use) {
    if (index < 0 || static_cast<std::size_t>(index) >= f_.var_node.size()) return std::nullopt;
    Instance* node = f_.var_node[static_cast<std::size_t>(index)];
    const auto& var = f_.model.variables[static_cast<std::size_t>(index)];
    if (var.variability != flat::Variability::Parameter &&
        var.variability != flat::Variability::Constant)
        return std::nullopt;
    // parameters with fixed = false are computed at initialization, not known now
    syntax::Diagnostics quiet(f_.lib.sources());
    auto saved = &f_.diags;
    (void)saved;
    auto v = f_.value_of(node, use);
    if (!v) return std::nullopt;
    std::int32_t k = f_.var_elem[static_cast<std::size_t>(index)];
    if (v->is_scalar()) return v;
    if (k < 0 || k >= v->element_count()) return std::nullopt;
    return v->element(k);
}
const std::vector<flat::Function>& EvalAdapter::functions() const { return f_.model.functions; }
const std::vector<flat::EnumType>& EvalAdapter::enums() const { return f_.model.enums; }

expr::ExprType TypeAdapter::variable(std::int32_t index) {
    const auto& v = f_.model.variables.at(static_cast<std::size_t>(index));
    expr::ExprType t;
    t.scalar = v.type;
    t.enum_type = v.enum_type;
    return t;
}
const std::vector<flat::Function>& TypeAdapter::functions() const { return f_.model.functions; }
const std::vector<flat::EnumType>& TypeAdapter::enums() const { return f_.model.enums; }
expr::EvalContext* TypeAdapter::evaluator() { return &f_.eval_ctx; }

// ---- driver ----------------------------------------------------------------------------------

Flattener::Flattener(library::Library& l, syntax::Diagnostics& d, const FlattenLimits& lim)
    : lib(l), diags(d), limits(lim), tree(l, d) {
    tree.max_depth = lim.max_instance_depth;
}

namespace {

flat::ScalarType scalar_type(const ClassNode* c) {
    switch (c ? c->builtin : BuiltinType::None) {
    case BuiltinType::Integer: return flat::ScalarType::Integer;
    case BuiltinType::Boolean: return flat::ScalarType::Boolean;
    case BuiltinType::String: return flat::ScalarType::String;
    case BuiltinType::Enumeration:
    case BuiltinType::StateSelect:
    case BuiltinType::AssertionLevel: return flat::ScalarType::Enumeration;
    default: return flat::ScalarType::Real;
    }
}

std::string subs_of(const std::vector<std::int64_t>& dims, std::int64_t lin) {
    if (dims.empty()) return "";
    std::vector<std::int64_t> s(dims.size());
    for (std::size_t d = dims.size(); d-- > 0;) {
        s[d] = lin % dims[d] + 1;
        lin /= dims[d];
    }
    std::string out = "[";
    for (std::size_t d = 0; d < s.size(); ++d) {
        if (d) out += ',';
        out += std::to_string(s[d]);
    }
    return out + "]";
}

std::optional<double> literal_number(const ast::Expr* e) {
    if (!e) return std::nullopt;
    if (e->kind == ast::ExprKind::Real) return e->real;
    if (e->kind == ast::ExprKind::Integer) return static_cast<double>(e->integer);
    if (e->kind == ast::ExprKind::Unary && e->op == ast::Op::Neg && !e->args.empty()) {
        auto v = literal_number(e->args[0].get());
        if (v) return -*v;
    }
    return std::nullopt;
}

void read_experiment(const ast::ClassDef* def, flat::Experiment& ex) {
    if (!def || !def->annotation) return;
    for (const auto& arg : def->annotation->args) {
        if (arg.kind != ast::ModArg::Kind::Modify || arg.path.size() != 1 ||
            arg.path[0].text != "experiment" || !arg.mod)
            continue;
        for (const auto& a : arg.mod->args) {
            if (a.path.size() != 1 || !a.mod || !a.mod->binding) continue;
            auto v = literal_number(a.mod->binding.get());
            if (!v) continue;
            const std::string& n = a.path[0].text;
            if (n == "StartTime") ex.start_time = v;
            else if (n == "StopTime") ex.stop_time = v;
            else if (n == "Tolerance") ex.tolerance = v;
            else if (n == "Interval") ex.interval = v;
        }
    }
}

void mark_states(const flat::ExprPtr& e, std::vector<flat::Variable>& vars) {
    if (!e) return;
    if (e->kind == flat::ExprKind::Call && e->builtin == flat::Builtin::Der && !e->args.empty() &&
        e->args[0] && e->args[0]->kind == flat::ExprKind::Var) {
        auto i = static_cast<std::size_t>(e->args[0]->index);
        if (i < vars.size()) vars[i].is_state = true;
    }
    for (const auto& a : e->args) mark_states(a, vars);
}

void mark_states_eq(const flat::Equation& eq, std::vector<flat::Variable>& vars) {
    mark_states(eq.lhs, vars);
    mark_states(eq.rhs, vars);
    for (const auto& b : eq.branches) {
        mark_states(b.condition, vars);
        for (const auto& q : b.body) mark_states_eq(q, vars);
    }
    std::function<void(const std::vector<flat::Statement>&)> st =
        [&](const std::vector<flat::Statement>& body) {
            for (const auto& s : body) {
                mark_states(s.lhs, vars);
                mark_states(s.rhs, vars);
                for (const auto& b : s.branches) {
                    mark_states(b.condition, vars);
                    st(b.body);
                }
                st(s.body);
            }
        };
    st(eq.statements);
}

}  // namespace

void Flattener::create_variables(Instance* node) {
    if (!node->enabled || node->is_outer) return;
    if (node->kind == InstKind::Scalar) {
        node->first_var = static_cast<std::int32_t>(model.variables.size());
        std::int64_t n = node->scalar_count();
        std::string base = node->path();
        bool prot = false;
        for (const Instance* p = node; p && p->parent; p = p->parent)
            if (p->visibility == ast::Visibility::Protected) prot = true;
        // causality is kept only for top-level inputs/outputs (also inside top-level connectors)
        bool top = true;
        for (const Instance* p = node->parent; p && p->parent; p = p->parent) {
            if (p->kind == InstKind::Array) continue;  // its elements decide
            if (!(p->cls && is_connector_class(p->cls))) top = false;
        }
        flat::ScalarType t = scalar_type(node->cls);
        std::int32_t et = t == flat::ScalarType::Enumeration ? enum_index(node->cls) : -1;
        for (std::int64_t k = 0; k < n; ++k) {
            flat::Variable v;
            v.name = base + subs_of(node->dims, k);
            v.type = t;
            v.enum_type = et;
            switch (node->prefix.variability) {
            case ast::Variability::Continuous:
                v.variability = (t == flat::ScalarType::Real) ? flat::Variability::Continuous
                                                              : flat::Variability::Discrete;
                break;
            case ast::Variability::Discrete: v.variability = flat::Variability::Discrete; break;
            case ast::Variability::Parameter: v.variability = flat::Variability::Parameter; break;
            case ast::Variability::Constant: v.variability = flat::Variability::Constant; break;
            }
            // (a top-level input with a binding is given by it, as a Modelica tool simulates it:
            // an unknown with its equation, not a value the caller supplies)
            if (top) {
                const bool bound = node->mod && node->mod->binding;
                v.causality = node->prefix.causality == ast::Causality::Input
                                  ? (bound ? flat::Causality::None : flat::Causality::Input)
                              : node->prefix.causality == ast::Causality::Output ? flat::Causality::Output
                                                                                 : flat::Causality::None;
            }
            v.is_flow = node->prefix.connector == ast::ConnectorKind::Flow;
            v.is_protected = prot;
            if (node->element) {
                v.description = node->element->description;
                v.span = node->element->name.span;
            }
            model.variables.push_back(std::move(v));
            var_node.push_back(node);
            var_elem.push_back(static_cast<std::int32_t>(k));
        }
        return;
    }
    for (const auto& ch : node->children) create_variables(ch.get());
}

void Flattener::fill_variable(std::int32_t first) {
    Instance* node = var_node[static_cast<std::size_t>(first)];
    std::int64_t n = node->scalar_count();
    auto var_at = [&](std::int64_t k) -> flat::Variable& {
        return model.variables[static_cast<std::size_t>(first + k)];
    };
    bool is_param = node->prefix.variability == ast::Variability::Parameter ||
                    node->prefix.variability == ast::Variability::Constant;
    expr::ExprType decl_type;
    decl_type.scalar = var_at(0).type;
    decl_type.enum_type = var_at(0).enum_type;
    decl_type.dims = node->dims;
    // distributes an expression over the elements; a scalar fills all (for `each` or scalars)
    auto distribute = [&](const flat::ExprPtr& e, const char* what,
                          syntax::Span span) -> std::vector<flat::ExprPtr> {
        std::vector<flat::ExprPtr> out;
        if (!e) return out;
        if (node->dims.empty()) {
            out.push_back(e);
            return out;
        }
        auto s = scalarized(e);
        if (!s) return out;
        auto shape = expr::array_shape(*s);
        if (shape.empty()) {
            // an array-valued expression that is not an array literal (a function call):
            // each element gets its element of the value
            syntax::Diagnostics quiet(lib.sources());
            auto t = expr::type_of(*s, type_ctx, quiet);
            if (t && !t->dims.empty() && t->dims == node->dims) {
                std::vector<std::int64_t> at(node->dims.size(), 1);
                for (std::int64_t k = 0; k < n; ++k) {
                    std::vector<flat::ExprPtr> subscripts;
                    for (std::int64_t i : at) subscripts.push_back(expr::integer(i, span));
                    out.push_back(expr::index(s, std::move(subscripts), span));
                    for (std::size_t d = at.size(); d-- > 0;) {  // row-major: last fastest
                        if (++at[d] <= node->dims[d]) break;
                        at[d] = 1;
                    }
                }
                return out;
            }
            out.assign(static_cast<std::size_t>(n), s);
            return out;
        }
        auto elems = expr::array_elements(s);
        if (shape != node->dims) {
            diags.error("S027", span,
                        fmt::format("the {} of `{}` has shape [{}] but `{}` has [{}]", what,
                                    node->path(), fmt::join(shape, ","), node->path(),
                                    fmt::join(node->dims, ",")));
            return {};
        }
        return elems;
    };
    if (node->mod) {
        for (const auto& [an, am] : node->mod->subs) {
            if (!am || !am->binding) continue;
            auto e = binding_expr(*am, node, Mode::Flat);
            if (!e) continue;
            {
                std::size_t before = diags.error_count();
                auto t = expr::type_of(*e, type_ctx, diags);
                if (!t && diags.error_count() != before) continue;
                bool bad = false;
                if (t) {
                    if (an == "fixed") bad = t->scalar != flat::ScalarType::Boolean;
                    else if (an == "unit" || an == "displayUnit" || an == "quantity")
                        bad = t->scalar != flat::ScalarType::String;
                    else if (an == "start" || an == "min" || an == "max" || an == "nominal") {
                        bool num = t->is_numeric();
                        bool dnum = decl_type.is_numeric();
                        bad = num != dnum || (!num && t->scalar != decl_type.scalar);
                        if (decl_type.scalar == flat::ScalarType::Integer &&
                            t->scalar == flat::ScalarType::Real)
                            bad = true;
                    }
                }
                if (bad) {
                    diags.error("S027", am->binding_span,
                                fmt::format("attribute `{}` of `{}` has the wrong type `{}`", an,
                                            node->path(), expr::to_string(*t, &model.enums)));
                    continue;
                }
            }
            auto parts = distribute(e, "attribute", am->binding_span);
            for (std::size_t k = 0; k < parts.size(); ++k)
                var_at(static_cast<std::int64_t>(k)).attributes[an] = parts[k];
        }
    }
    if (node->mod && node->mod->binding) {
        auto e = binding_expr(*node->mod, node, Mode::Flat);
        if (!e) return;
        std::size_t before = diags.error_count();
        auto t = expr::type_of(*e, type_ctx, diags);
        if (!t) {
            if (diags.error_count() == before)
                diags.error("S027", node->mod->binding_span, "ill-typed binding");
            return;
        }
        if (!expr::assignable(*t, decl_type)) {
            bool scalar_to_array = t->dims.empty() && !decl_type.dims.empty();
            diags.error("S027", node->mod->binding_span,
                        fmt::format("binding of `{}` has type `{}`, the declaration `{}`{}",
                                    node->path(), expr::to_string(*t, &model.enums),
                                    expr::to_string(decl_type, &model.enums),
                                    scalar_to_array ? " (use `each` or an array)" : ""));
            return;
        }
        if (is_param && !expr::is_constant_structure(*e, model.variables)) {
            diags.error("S032", node->mod->binding_span,
                        fmt::format("the binding of {} `{}` is not a parameter expression",
                                    node->prefix.variability == ast::Variability::Constant
                                        ? "constant"
                                        : "parameter",
                                    node->path()));
            return;
        }
        if (node->prefix.variability == ast::Variability::Constant) {
            // constants must be known at compile time
            auto v = value_of(node, node->mod->binding_span);
            if (!v) return;
        }
        if (is_param) {
            auto parts = distribute(e, "binding", node->mod->binding_span);
            for (std::size_t k = 0; k < parts.size(); ++k)
                var_at(static_cast<std::int64_t>(k)).binding = parts[k];
        } else {
            // a declaration equation
            std::vector<flat::Equation> out;
            TranslateCtx ctx;
            std::int32_t next = first;
            std::function<flat::ExprPtr(std::size_t)> lhs_of = [&](std::size_t d) -> flat::ExprPtr {
                if (d == node->dims.size()) return expr::var(next++, node->mod->binding_span);
                std::vector<flat::ExprPtr> el;
                for (std::int64_t i = 0; i < node->dims[d]; ++i) el.push_back(lhs_of(d + 1));
                return expr::array(std::move(el));
            };
            add_equal(lhs_of(0), e, node->mod->binding_span, ctx, out, false);
            std::string origin = node->parent ? origin_of(node->parent) : "";
            for (auto& q : out) {
                q.origin = origin;
                model.equations.push_back(std::move(q));
            }
        }
    } else if (node->prefix.variability == ast::Variability::Constant) {
        diags.error("S012", node->element ? node->element->name.span : syntax::Span{},
                    fmt::format("constant `{}` has no value", node->path()));
    }
}

// Parameters whose bindings depend on each other in a cycle are an error even when no
// structural use evaluates them (a parameter's binding must be solvable by evaluation in order).
// Iterative DFS over the Var references of the bindings: linear, no deep recursion.
void Flattener::check_parameter_cycles() {
    const std::size_t n = model.variables.size();
    std::vector<std::vector<std::int32_t>> deps(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& v = model.variables[i];
        if (!v.binding) continue;
        std::vector<const flat::Expr*> stack{v.binding.get()};
        while (!stack.empty()) {
            const flat::Expr* e = stack.back();
            stack.pop_back();
            if (!e) continue;
            if (e->kind == flat::ExprKind::Var) deps[i].push_back(e->index);
            for (const auto& a : e->args) stack.push_back(a.get());
        }
    }
    std::vector<char> color(n, 0);  // 0 new, 1 on stack, 2 done
    std::vector<std::pair<std::size_t, std::size_t>> st;
    for (std::size_t root = 0; root < n; ++root) {
        if (color[root]) continue;
        st.emplace_back(root, 0);
        color[root] = 1;
        while (!st.empty()) {
            auto& [v, k] = st.back();
            if (k < deps[v].size()) {
                auto w = static_cast<std::size_t>(deps[v][k++]);
                if (w >= n) continue;
                if (color[w] == 1) {
                    std::string cycle;
                    bool in = false;
                    for (const auto& fr : st) {
                        if (fr.first == w) in = true;
                        if (in) cycle += "`" + model.variables[fr.first].name + "` -> ";
                    }
                    cycle += "`" + model.variables[w].name + "`";
                    diags.error("S013", model.variables[w].span,
                                fmt::format("cyclic parameter binding: {}", cycle));
                    return;
                }
                if (color[w] == 0) {
                    color[w] = 1;
                    st.emplace_back(w, 0);
                }
            } else {
                color[v] = 2;
                st.pop_back();
            }
        }
    }
}

void Flattener::check_balance() {
    std::int64_t unknowns = 0, equations = 0;
    std::vector<char> has_eq(model.variables.size(), 0);
    std::function<void(const flat::ExprPtr&)> mark = [&](const flat::ExprPtr& e) {
        if (!e) return;
        if (e->kind == flat::ExprKind::Var && static_cast<std::size_t>(e->index) < has_eq.size())
            has_eq[static_cast<std::size_t>(e->index)] = 1;
        for (const auto& a : e->args) mark(a);
    };
    std::function<void(const flat::Equation&)> mark_eq = [&](const flat::Equation& eq) {
        mark(eq.lhs);
        mark(eq.rhs);
        for (const auto& b : eq.branches)
            for (const auto& q : b.body) mark_eq(q);
        std::function<void(const std::vector<flat::Statement>&)> st =
            [&](const std::vector<flat::Statement>& body) {
                for (const auto& s : body) {
                    mark(s.lhs);
                    st(s.body);
                    for (const auto& b : s.branches) st(b.body);
                }
            };
        st(eq.statements);
    };
    for (const auto& v : model.variables) {
        if (v.variability == flat::Variability::Parameter ||
            v.variability == flat::Variability::Constant)
            continue;
        if (v.causality == flat::Causality::Input) continue;
        ++unknowns;
    }
    std::function<std::int64_t(const flat::Equation&)> size_of =
        [&](const flat::Equation& e) -> std::int64_t {
        switch (e.kind) {
        case flat::EquationKind::Equal:
        case flat::EquationKind::Algorithm: return e.size;
        case flat::EquationKind::If:
        case flat::EquationKind::When: {
            if (e.branches.empty()) return 0;
            std::int64_t n = 0;
            for (const auto& q : e.branches[0].body) n += size_of(q);
            return n;
        }
        default: return 0;
        }
    };
    for (const auto& eq : model.equations) {
        if (eq.initial) continue;
        equations += size_of(eq);
        mark_eq(eq);
    }
    equations += model.unrooted_equations;
    if (unknowns == equations) return;
    const char* kind = root_cls && root_cls->def ? "model" : "class";
    if (root_cls && root_cls->restriction == ast::Restriction::Block) kind = "block";
    if (root_cls && root_cls->restriction == ast::Restriction::Class) kind = "class";
    diags.error("F003", root_cls && root_cls->def ? root_cls->def->name.span : syntax::Span{},
                fmt::format("{} `{}` has {} unknowns but {} equations", kind, model.name, unknowns,
                            equations));
    if (unknowns > equations) {
        std::vector<std::string> missing;
        for (std::size_t i = 0; i < model.variables.size() && missing.size() < 10; ++i) {
            const auto& v = model.variables[i];
            if (v.variability == flat::Variability::Parameter ||
                v.variability == flat::Variability::Constant ||
                v.causality == flat::Causality::Input)
                continue;
            if (!has_eq[i]) missing.push_back("`" + v.name + "`");
        }
        if (!missing.empty())
            diags.note(syntax::Span{}, fmt::format("unknowns that appear in no equation: {}",
                                                   fmt::join(missing, ", ")));
    }
}

bool Flattener::prepare(std::string_view class_name) {
    std::size_t errors_before = diags.error_count();
    root_cls = tree.resolve_qualified(class_name);
    if (!root_cls) {
        diags.error("S003", syntax::Span{}, fmt::format("unknown class `{}`", class_name));
        return false;
    }
    model.name = root_cls->name;
    // operator functions (overloaded operators, chapter 14) are outside the subset: one declared
    // in the file of the checked class is reported even when unused, never silently ignored
    if (root_cls->def && root_cls->def->name.span.valid() &&
        root_cls->def->name.span.file < lib.sources().size()) {
        const std::string& path = lib.sources().file(root_cls->def->name.span.file).path();
        for (const std::string& q : lib.classes_of_file(path)) {
            ClassNode* n = tree.resolve_qualified(q);
            if (n && n->def && n->def->restriction == ast::Restriction::OperatorFunction)
                diags.error("S001", n->def->name.span, "unsupported: operator functions");
        }
        if (diags.error_count() != errors_before) return false;
    }
    if (!tree.elaborate(root_cls)) return false;
    if (root_cls->builtin != BuiltinType::None) {
        diags.error("S002", root_cls->def ? root_cls->def->name.span : syntax::Span{},
                    fmt::format("`{}` is a type, not a model", root_cls->name));
        return false;
    }
    if (root_cls->restriction == ast::Restriction::Package ||
        root_cls->restriction == ast::Restriction::Function) {
        diags.error("S002", root_cls->def ? root_cls->def->name.span : syntax::Span{},
                    fmt::format("`{}` is a {}, not a model", root_cls->name,
                                root_cls->restriction == ast::Restriction::Package ? "package"
                                                                                   : "function"));
        return false;
    }
    if (!class_ok_for_instance(root_cls, root_cls->def ? root_cls->def->name.span : syntax::Span{}))
        return false;
    instantiate_root(root_cls);
    if (diags.error_count() != errors_before || size_limit_hit) return false;
    create_variables(root.get());
    for (std::size_t i = 0; i < var_node.size();) {
        Instance* node = var_node[i];
        fill_variable(static_cast<std::int32_t>(i));
        i += static_cast<std::size_t>(std::max<std::int64_t>(1, node->scalar_count()));
    }
    if (diags.error_count() != errors_before) return false;
    check_parameter_cycles();
    return diags.error_count() == errors_before;
}

std::optional<expr::Value> Flattener::evaluate_in_root(const ast::Expr& e) {
    TranslateCtx ctx;
    ctx.env = Env{root_cls, root.get()};
    return eval_structural(e, ctx, "expression");
}

std::optional<flat::FlatModel> Flattener::run(std::string_view class_name) {
    std::size_t errors_before = diags.error_count();
    if (!prepare(class_name)) return std::nullopt;
    flatten_equations(root.get());
    if (diags.error_count() != errors_before) return std::nullopt;
    build_connections();
    if (diags.error_count() != errors_before) return std::nullopt;
    translate_deferred();
    if (diags.error_count() != errors_before) return std::nullopt;
    for (const auto& eq : model.equations) mark_states_eq(eq, model.variables);
    // reinit applies to states only (8.3.6)
    for (const auto& eq : model.equations) {
        if (eq.kind != flat::EquationKind::When) continue;
        for (const auto& b : eq.branches)
            for (const auto& q : b.body)
                if (q.kind == flat::EquationKind::Reinit && q.lhs &&
                    q.lhs->kind == flat::ExprKind::Var &&
                    !model.variables[static_cast<std::size_t>(q.lhs->index)].is_state)
                    diags.error("F006", q.span,
                                fmt::format("reinit of `{}`, which is not a state (it does not "
                                            "appear in der)",
                                            model.variables[static_cast<std::size_t>(q.lhs->index)]
                                                .name));
    }
    if (diags.error_count() != errors_before) return std::nullopt;
    read_experiment(root_cls->def, model.experiment);
    check_balance();
    if (diags.error_count() != errors_before) return std::nullopt;
    return std::move(model);
}

// ---- public interface ------------------------------------------------------------------------

std::optional<flat::FlatModel> flatten_class(library::Library& lib, std::string_view class_name,
                                             syntax::Diagnostics& diags,
                                             const FlattenLimits& limits) {
    Flattener f(lib, diags, limits);
    return f.run(class_name);
}

std::vector<std::optional<expr::Value>> evaluate_in_class(
    library::Library& lib, std::string_view class_name, const std::vector<const ast::Expr*>& exprs,
    syntax::Diagnostics& diags, std::vector<flat::EnumType>* enums) {
    std::vector<std::optional<expr::Value>> values(exprs.size());
    Flattener f(lib, diags, {});
    if (!f.prepare(class_name)) return values;
    for (std::size_t i = 0; i < exprs.size(); ++i) values[i] = f.evaluate_in_root(*exprs[i]);
    if (enums) *enums = f.model.enums;
    return values;
}

std::vector<std::optional<expr::Value>> evaluate_texts_in_class(
    library::Library& lib, std::string_view class_name, const std::vector<std::string>& texts,
    const std::string& origin, syntax::Diagnostics& diags, std::vector<flat::EnumType>* enums) {
    std::vector<ast::ExprPtr> parsed;  // kept alive while evaluated
    std::vector<const ast::Expr*> exprs;
    std::vector<std::size_t> slot;  // parsed expression -> its text
    for (std::size_t i = 0; i < texts.size(); ++i) {
        std::uint32_t file = lib.sources().add(origin, texts[i]);
        if (ast::ExprPtr e = syntax::parse_expression(lib.sources(), file, diags)) {
            parsed.push_back(e);
            exprs.push_back(e.get());
            slot.push_back(i);
        }
    }
    std::vector<std::optional<expr::Value>> values(texts.size());
    if (exprs.empty()) return values;
    std::vector<std::optional<expr::Value>> found =
        evaluate_in_class(lib, class_name, exprs, diags, enums);
    for (std::size_t k = 0; k < found.size(); ++k) values[slot[k]] = std::move(found[k]);
    return values;
}

bool instantiate_class(library::Library& lib, std::string_view class_name,
                       syntax::Diagnostics& diags) {
    Flattener f(lib, diags, {});
    return f.prepare(class_name);
}

flat::Experiment experiment_of(const ast::ClassDef& def) {
    flat::Experiment ex;
    read_experiment(&def, ex);
    return ex;
}

ModelCounts count(const flat::FlatModel& model) {
    ModelCounts c;
    for (const auto& v : model.variables) {
        if (v.variability == flat::Variability::Parameter ||
            v.variability == flat::Variability::Constant) {
            ++c.parameters;
            continue;
        }
        if (v.causality != flat::Causality::Input) ++c.unknowns;
        if (v.is_state) ++c.states;
    }
    std::function<std::int64_t(const flat::Equation&)> size_of =
        [&](const flat::Equation& e) -> std::int64_t {
        switch (e.kind) {
        case flat::EquationKind::Equal:
        case flat::EquationKind::Algorithm: return e.size;
        case flat::EquationKind::If:
        case flat::EquationKind::When: {
            if (e.branches.empty()) return 0;
            std::int64_t n = 0;
            for (const auto& q : e.branches[0].body) n += size_of(q);
            return n;
        }
        default: return 0;
        }
    };
    for (const auto& eq : model.equations) {
        if (eq.initial) c.initial_equations += size_of(eq);
        else c.equations += size_of(eq);
    }
    c.equations += model.unrooted_equations;
    return c;
}

}  // namespace lbrm::flatten
