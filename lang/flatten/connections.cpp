// Connect equations -> connection sets -> equations (Modelica 3.6 chapter 9).
//
// Each connect(a, b) pairs the scalar elements of two connectors (arrays of connectors element by
// element), after checking that they fit: the same element names, types, sizes and flow prefixes
// (9.3). A set element is a flat variable together with its side: an *outside* connector is one
// of the class writing the connect (`c`), an *inside* one belongs to a component (`m.c`); the
// same variable is outside in its own class and inside one level up, and those are distinct set
// elements (9.2). Sets are found with union-find (path halving, union by size), linear in the
// number of connections. Each set of potentials gives `a = b` for all members against the first;
// each set of flows gives `sum(inside) - sum(outside) = 0`; a flow variable that is not part of
// any inside connection gets `v = 0`.
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace lbrm::flatten {

using sema::InstKind;

namespace {

struct Leaf {
    std::int32_t var;
    std::string rel;  ///< name relative to the connector, `v`, `sub.x[2]`
};

struct Item {
    Instance* node;
    std::int64_t elem;  ///< Scalar node element (row-major), -1 for a class instance
    std::string text;   ///< for messages
};

std::string elem_subs(const std::vector<std::int64_t>& dims, std::int64_t lin) {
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

class Dsu {
public:
    explicit Dsu(std::size_t n) : parent_(n), size_(n, 1) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    std::size_t find(std::size_t x) {
        while (parent_[x] != x) {
            parent_[x] = parent_[parent_[x]];
            x = parent_[x];
        }
        return x;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        if (size_[a] < size_[b]) std::swap(a, b);
        parent_[b] = a;
        size_[a] += size_[b];
    }

private:
    std::vector<std::size_t> parent_;
    std::vector<std::size_t> size_;
};

void collect_leaves(Instance* node, const std::string& prefix, std::vector<Leaf>& out) {
    if (node->is_outer && node->outer_target) node = node->outer_target;
    if (!node->enabled) return;
    if (node->kind == InstKind::Scalar) {
        if (node->first_var < 0) return;
        std::int64_t n = node->scalar_count();
        for (std::int64_t k = 0; k < n; ++k)
            out.push_back(Leaf{node->first_var + static_cast<std::int32_t>(k),
                               prefix + elem_subs(node->dims, k)});
        return;
    }
    if (node->kind == InstKind::Array) {
        for (const auto& ch : node->children) {
            std::string n = ch->name.substr(ch->name.find('['));
            collect_leaves(ch.get(), prefix + n, out);
        }
        return;
    }
    for (const auto& ch : node->children) {
        if (ch->prefix.variability == ast::Variability::Parameter ||
            ch->prefix.variability == ast::Variability::Constant)
            continue;
        collect_leaves(ch.get(), prefix.empty() ? ch->name : prefix + "." + ch->name, out);
    }
}

}  // namespace

void Flattener::build_connections() {
    const std::size_t nvars = model.variables.size();
    const std::size_t errors_before = diags.error_count();
    struct EdgeUnion {
        std::size_t a, b;
        std::size_t edge;  ///< into od_edges
    };
    std::vector<EdgeUnion> edge_unions;
    Dsu dsu(2 * nvars);
    std::vector<char> touched(2 * nvars, 0);
    std::vector<char> is_connector_var(nvars, 0);
    std::vector<syntax::Span> node_span(2 * nvars);  // the connect that added a set element

    for (const PendingConnect& pc : connects) {
        const ast::Equation& eq = *pc.eq;
        TranslateCtx ctx;
        ctx.env = pc.env;
        ctx.iterators = pc.iterators;
        std::vector<Item> sides[2];
        bool outside[2] = {false, false};
        bool skip = false;
        bool failed = false;
        const ast::Expr* args[2] = {eq.lhs.get(), eq.rhs.get()};
        for (int s = 0; s < 2 && !failed && !skip; ++s) {
            const ast::Expr* a = args[s];
            if (!a || a->kind != ast::ExprKind::Ref) {
                diags.error("F001", a ? a->span : eq.span,
                            "the arguments of connect must be connector references");
                failed = true;
                break;
            }
            std::vector<Instance*> path;
            // resolve with array-of-component slices: expand to items
            const ast::ComponentRef& ref = a->ref;
            sema::LookupResult r = tree.lookup_first(ctx.env.cls, ref.parts[0].name.text);
            if (r.kind != sema::LookupResult::Kind::Component || r.via_enclosing ||
                !ctx.env.inst) {
                if (r.kind == sema::LookupResult::Kind::None)
                    tree.report_unknown("S004", "variable", ref.parts[0].name, ctx.env.cls, false);
                else
                    diags.error("F001", a->span, "the arguments of connect must be connector "
                                                 "references");
                failed = true;
                break;
            }
            Instance* first = ctx.env.inst->child(ref.parts[0].name.text);
            if (!first) {
                failed = true;
                break;
            }
            // outside: the first part is itself a connector of this class (9.1.2)
            if (first->is_outer && first->outer_target) first = first->outer_target;
            expand(first);
            outside[s] = first->cls && (is_connector_class(first->cls) || first->in_connector);
            std::function<void(Instance*, std::size_t, const std::string&)> walk =
                [&](Instance* node, std::size_t k, const std::string& /*text*/) {
                    if (failed || skip) return;
                    if (node->is_outer && node->outer_target) node = node->outer_target;
                    expand(node);
                    if (!node->enabled) {
                        skip = true;  // a disabled component's connections vanish (4.4.5)
                        return;
                    }
                    if (k == 1 && !outside[s] &&
                        !(node->cls && (is_connector_class(node->cls) || node->in_connector))) {
                        // 9.1: `c` or `m.c`, with c a connector
                        diags.error("F013", a->span,
                                    "a connect argument must be a connector `c` or a connector "
                                    "of a component `m.c`");
                        failed = true;
                        return;
                    }
                    const auto& subs = ref.parts[k].subscripts;
                    std::vector<std::vector<std::int64_t>> sel;
                    if (node->kind == InstKind::Array || node->kind == InstKind::Scalar) {
                        for (std::size_t d = 0; d < node->dims.size(); ++d) {
                            std::vector<std::int64_t> ss;
                            if (d < subs.size() && subs[d]->kind != ast::ExprKind::Colon) {
                                ctx.end_values.push_back(node->dims[d]);
                                auto v = eval_structural(*subs[d], ctx, "connect subscript");
                                ctx.end_values.pop_back();
                                if (!v) {
                                    failed = true;
                                    return;
                                }
                                for (std::int64_t i = 0; i < std::max<std::int64_t>(
                                                                 1, v->element_count());
                                     ++i)
                                    ss.push_back(v->is_scalar() ? v->as_integer()
                                                                : v->as_integer(i));
                            } else {
                                for (std::int64_t i = 1; i <= node->dims[d]; ++i) ss.push_back(i);
                            }
                            for (auto i : ss) {
                                if (i < 1 || i > node->dims[d]) {
                                    diags.error("S031", a->span,
                                                fmt::format("subscript {} of `{}` out of bounds "
                                                            "1..{}",
                                                            i, node->path(), node->dims[d]));
                                    failed = true;
                                    return;
                                }
                            }
                            sel.push_back(std::move(ss));
                        }
                    } else if (!subs.empty()) {
                        diags.error("S031", a->span,
                                    fmt::format("`{}` is not an array", node->path()));
                        failed = true;
                        return;
                    }
                    // enumerate the selected elements
                    std::vector<std::int64_t> lins{0};
                    for (std::size_t d = 0; d < sel.size(); ++d) {
                        std::vector<std::int64_t> next;
                        for (auto l : lins)
                            for (auto i : sel[d]) next.push_back(l * node->dims[d] + (i - 1));
                        lins.swap(next);
                    }
                    bool last = k + 1 == ref.parts.size();
                    for (auto lin : lins) {
                        Instance* target = node;
                        std::int64_t elem = -1;
                        if (node->kind == InstKind::Array)
                            target = node->children[static_cast<std::size_t>(lin)].get();
                        else if (node->kind == InstKind::Scalar)
                            elem = node->dims.empty() ? 0 : lin;
                        std::string t = node->kind == InstKind::Array
                                            ? target->path()
                                            : node->path() + elem_subs(node->dims, lin);
                        if (last) {
                            sides[s].push_back(Item{target, elem, t});
                            continue;
                        }
                        if (target->kind != InstKind::Class) {
                            diags.error("F001", a->span,
                                        fmt::format("`{}` has no element `{}`", t,
                                                    ref.parts[k + 1].name.text));
                            failed = true;
                            return;
                        }
                        Instance* ch = target->child(ref.parts[k + 1].name.text);
                        if (!ch) {
                            diags.error("S004", ref.parts[k + 1].name.span,
                                        fmt::format("unknown variable `{}` in `{}`",
                                                    ref.parts[k + 1].name.text, target->path()));
                            failed = true;
                            return;
                        }
                        if (ch->entry && ch->entry->visibility == ast::Visibility::Protected) {
                            diags.error("S008", ref.parts[k + 1].name.span,
                                        fmt::format("`{}` is protected in `{}`",
                                                    ref.parts[k + 1].name.text, target->path()));
                            failed = true;
                            return;
                        }
                        walk(ch, k + 1, t);
                        if (failed || skip) return;
                    }
                };
            walk(first, 0, "");
            (void)path;
        }
        if (failed || skip) continue;
        // every item must be a connector
        for (int s = 0; s < 2 && !failed; ++s) {
            for (const Item& it : sides[s]) {
                bool ok = it.node->cls && (is_connector_class(it.node->cls) ||
                                           it.node->in_connector);
                if (!ok) {
                    diags.error("F001", args[s]->span,
                                fmt::format("`{}` is not a connector", it.text));
                    failed = true;
                    break;
                }
            }
        }
        if (failed) continue;
        if (sides[0].size() != sides[1].size()) {
            diags.error("F002", eq.span,
                        fmt::format("connect of arrays of different sizes: {} and {} connectors",
                                    sides[0].size(), sides[1].size()));
            continue;
        }
        for (std::size_t i = 0; i < sides[0].size() && !failed; ++i) {
            // overdetermined instances inside the pair: their potentials are united only once
            // the graph says the edge stays in the spanning tree (overdetermined.cpp)
            std::size_t first_edge = od_edges.size();
            if (sides[0][i].elem < 0 && sides[1][i].elem < 0)
                add_overdetermined_edges(sides[0][i].node, sides[1][i].node, eq.span);
            auto edge_of_var = [&](std::int32_t var) -> std::int64_t {
                if (first_edge == od_edges.size()) return -1;
                for (const Instance* n = var_node[static_cast<std::size_t>(var)]; n;
                     n = n->parent)
                    for (std::size_t k = first_edge; k < od_edges.size(); ++k)
                        if (od_edges[k].a == n) return static_cast<std::int64_t>(k);
                return -1;
            };
            std::vector<Leaf> leaves[2];
            for (int s = 0; s < 2; ++s) {
                const Item& it = sides[s][i];
                if (it.elem >= 0) {
                    if (it.node->first_var >= 0)
                        leaves[s].push_back(
                            Leaf{it.node->first_var + static_cast<std::int32_t>(it.elem), ""});
                } else {
                    collect_leaves(it.node, "", leaves[s]);
                }
            }
            const Item& A = sides[0][i];
            const Item& B = sides[1][i];
            auto mismatch = [&](const std::string& why) {
                diags.error("F002", eq.span,
                            fmt::format("incompatible connectors `{}` and `{}`: {}", A.text, B.text,
                                        why));
                failed = true;
            };
            if (leaves[0].size() != leaves[1].size()) {
                mismatch(fmt::format("{} and {} scalar elements", leaves[0].size(),
                                     leaves[1].size()));
                break;
            }
            std::map<std::string, std::int32_t> right;
            for (const auto& l : leaves[1]) right[l.rel] = l.var;
            for (const auto& l : leaves[0]) {
                auto it = right.find(l.rel);
                if (it == right.end()) {
                    mismatch(fmt::format("`{}` has no element `{}`", B.text, l.rel));
                    break;
                }
                const flat::Variable& va = model.variables[static_cast<std::size_t>(l.var)];
                const flat::Variable& vb = model.variables[static_cast<std::size_t>(it->second)];
                std::string nm = l.rel.empty() ? std::string("the connectors") : "`" + l.rel + "`";
                if (va.is_flow != vb.is_flow) {
                    mismatch(fmt::format("{} is a flow variable on one side only", nm));
                    break;
                }
                ast::Causality ca = var_node[static_cast<std::size_t>(l.var)]->prefix.causality;
                ast::Causality cb =
                    var_node[static_cast<std::size_t>(it->second)]->prefix.causality;
                if (!va.is_flow && ((ca == ast::Causality::None) != (cb == ast::Causality::None))) {
                    mismatch(fmt::format("{} is an input/output on one side only", nm));
                    break;
                }
                bool num_a = va.type == flat::ScalarType::Real || va.type == flat::ScalarType::Integer;
                if (va.type != vb.type && !(num_a && false)) {
                    mismatch(fmt::format("{} has different types", nm));
                    break;
                }
                if (va.causality != vb.causality && va.causality != flat::Causality::None &&
                    vb.causality != flat::Causality::None && false) {
                }
                std::size_t na = static_cast<std::size_t>(l.var) * 2 + (outside[0] ? 1 : 0);
                std::size_t nb = static_cast<std::size_t>(it->second) * 2 + (outside[1] ? 1 : 0);
                if (!touched[na]) node_span[na] = eq.span;
                if (!touched[nb]) node_span[nb] = eq.span;
                touched[na] = touched[nb] = 1;
                is_connector_var[static_cast<std::size_t>(l.var)] = 1;
                is_connector_var[static_cast<std::size_t>(it->second)] = 1;
                if (std::int64_t k = edge_of_var(l.var); k >= 0)
                    edge_unions.push_back({na, nb, static_cast<std::size_t>(k)});
                else
                    dsu.unite(na, nb);
            }
        }
    }

    // the spanning tree of the overdetermined connectors decides which of their unions stay
    build_connection_graph();
    if (diags.error_count() != errors_before) return;
    for (const EdgeUnion& u : edge_unions)
        if (!od_edges[u.edge].broken) dsu.unite(u.a, u.b);

    // gather sets in order of their first member
    std::vector<std::vector<std::size_t>> sets;
    std::vector<std::int64_t> root_to_set(2 * nvars, -1);
    for (std::size_t n = 0; n < 2 * nvars; ++n) {
        if (!touched[n]) continue;
        std::size_t r = dsu.find(n);
        if (root_to_set[r] < 0) {
            root_to_set[r] = static_cast<std::int64_t>(sets.size());
            sets.emplace_back();
        }
        sets[static_cast<std::size_t>(root_to_set[r])].push_back(n);
    }
    for (const auto& set : sets) {
        if (set.size() < 2) continue;
        auto var_of = [](std::size_t n) { return static_cast<std::int32_t>(n / 2); };
        const flat::Variable& v0 = model.variables[static_cast<std::size_t>(var_of(set[0]))];
        if (!v0.is_flow) {
            // 9.3: at most one source (an inside output or an outside input) per set
            std::vector<std::int32_t> sources;
            syntax::Span where;
            for (std::size_t n : set) {
                Instance* node = var_node[static_cast<std::size_t>(var_of(n))];
                bool out_side = n % 2 == 1;
                ast::Causality c = node->prefix.causality;
                if ((out_side && c == ast::Causality::Input) ||
                    (!out_side && c == ast::Causality::Output)) {
                    sources.push_back(var_of(n));
                    if (sources.size() == 2) where = node_span[n];
                }
            }
            if (sources.size() > 1) {
                diags.error("F013", where,
                            fmt::format("connection set has more than one source: `{}` and `{}`",
                                        model.variables[static_cast<std::size_t>(sources[0])].name,
                                        model.variables[static_cast<std::size_t>(sources[1])].name));
                return;
            }
            // potentials: all equal to the first (skip the same variable met on both sides)
            std::int32_t a = var_of(set[0]);
            for (std::size_t k = 1; k < set.size(); ++k) {
                std::int32_t b = var_of(set[k]);
                if (b == a) continue;
                flat::Equation eq;
                eq.kind = flat::EquationKind::Equal;
                eq.lhs = expr::var(a);
                eq.rhs = expr::var(b);
                eq.span = model.variables[static_cast<std::size_t>(b)].span;
                eq.origin = "connect";
                model.equations.push_back(std::move(eq));
            }
            continue;
        }
        flat::ExprPtr sum;
        for (std::size_t n : set) {
            bool out_side = n % 2 == 1;
            auto v = expr::var(var_of(n));
            if (!sum) sum = out_side ? expr::unary(flat::Op::Neg, v) : v;
            else sum = expr::binary(out_side ? flat::Op::Sub : flat::Op::Add, sum, v);
        }
        flat::Equation eq;
        eq.kind = flat::EquationKind::Equal;
        eq.lhs = sum;
        eq.rhs = expr::real(0.0);
        eq.origin = "connect";
        model.equations.push_back(std::move(eq));
    }
    // flows not connected as inside connectors: v = 0
    for (std::size_t v = 0; v < nvars; ++v) {
        const flat::Variable& var = model.variables[v];
        if (!var.is_flow || !var_node[v]->in_connector) continue;
        if (touched[2 * v]) continue;
        flat::Equation eq;
        eq.kind = flat::EquationKind::Equal;
        eq.lhs = expr::var(static_cast<std::int32_t>(v));
        eq.rhs = expr::real(0.0);
        eq.span = var.span;
        eq.origin = "unconnected flow";
        model.equations.push_back(std::move(eq));
    }
    add_equality_constraints();
}

}  // namespace lbrm::flatten
