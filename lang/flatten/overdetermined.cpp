// Overdetermined connectors and the virtual connection graph (Modelica 3.6 section 9.4).
//
// A type or record that declares `function equalityConstraint` is overdetermined: it carries more
// variables than degrees of freedom (a 3x3 orientation matrix for three rotations). Its instances
// inside connectors are the nodes of the virtual connection graph; connect() between connectors
// holding them adds optional edges, `Connections.branch(a, b)` required ones. Every connected
// part of the graph gets one root: its `Connections.root`, or else the `Connections.potentialRoot`
// of lowest priority (the first met on a tie). A spanning tree from the roots then says which side
// of each branch is closer to the root, which `Connections.rooted` reports, and which nodes are
// roots (`Connections.isRoot`); equations that ask are translated only after the graph is built.
//
// In a tree no optional edge is removed, so the ordinary potential equations of the connection
// sets (connections.cpp) are the right ones and the balance is unchanged. A closed loop needs one
// connect dropped from the tree, its equalities of the overdetermined instance replaced by
// `zeros(n) = equalityConstraint(a, b)`. lbrm does that for overdetermined types (Real arrays,
// which functions take); for records, which lbrm functions cannot take as arguments, a loop (a
// kinematic loop of MultiBody frames) is reported as unsupported.
//
// A part without a root is an error, unless it reaches a public connector of the flattened class
// itself: a component model checked alone (a joint, a fixed translation), whose root is outside.
// Its tree is walked from that connector and counts size(record) - size(equalityConstraint
// residue) equations more (4.7); FlatModel::unrooted marks the model as not simulatable.
//
// The spanning tree is found Kruskal-style with union-find: required edges first (a loop of them
// is an error), then connect edges in statement order; a connect edge whose ends are already
// joined closes a loop. Then a breadth-first walk from each root gives the tree's parents.
#include "lang/flatten/flattener.hpp"

#include "lang/expr/builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <numeric>

namespace lbrm::flatten {

using sema::InstKind;

namespace {

const ast::Expr* argument(const ast::Expr& call, std::size_t pos, const char* name) {
    if (pos < call.args.size()) return call.args[pos].get();
    for (const auto& na : call.named)
        if (na.name.text == name) return na.value.get();
    return nullptr;
}

bool enabled_path(const Instance* n) {
    for (; n; n = n->parent)
        if (!n->enabled) return false;
    return true;
}

bool is_connections_call(const ast::Expr& e) {
    return e.kind == ast::ExprKind::Call && e.ref.parts.size() == 2 &&
           e.ref.parts[0].name.text == "Connections";
}

bool expr_mentions_query(const ast::Expr* e) {
    if (!e) return false;
    if (e->kind == ast::ExprKind::Call) {
        if (is_connections_call(*e)) {
            const std::string& op = e->ref.parts[1].name.text;
            if (op == "isRoot" || op == "rooted") return true;
        }
        // the deprecated builtin `rooted(x)` (Modelica 3.6 section 9.4.1)
        if (e->ref.parts.size() == 1 && !e->ref.global && e->ref.parts[0].name.text == "rooted")
            return true;
    }
    for (const auto& a : e->args)
        if (expr_mentions_query(a.get())) return true;
    for (const auto& na : e->named)
        if (expr_mentions_query(na.value.get())) return true;
    for (const auto& it : e->iterators)
        if (expr_mentions_query(it.range.get())) return true;
    for (const auto& row : e->rows)
        for (const auto& a : row)
            if (expr_mentions_query(a.get())) return true;
    for (const auto& p : e->ref.parts)
        for (const auto& s : p.subscripts)
            if (expr_mentions_query(s.get())) return true;
    return false;
}

class NodeDsu {
public:
    explicit NodeDsu(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    std::size_t find(std::size_t x) {
        while (parent_[x] != x) {
            parent_[x] = parent_[parent_[x]];
            x = parent_[x];
        }
        return x;
    }
    /// false when a and b were already joined
    bool unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a == b) return false;
        parent_[std::max(a, b)] = std::min(a, b);  // the earlier node names the part
        return true;
    }

private:
    std::vector<std::size_t> parent_;
};

/// The overdetermined instance an argument of a Connections operator names. nullopt after an
/// error; a null pointer for an instance of a disabled conditional component (the statement
/// vanishes with it, as its connections do, 4.4.5).
std::optional<Instance*> overdetermined_arg(Flattener& f, const ast::Expr* a, TranslateCtx& ctx,
                                            const std::string& op, syntax::Span call_span) {
    std::string what = fmt::format("the argument of `Connections.{}`", op);
    if (!a) {
        f.diags.error("F020", call_span, fmt::format("`Connections.{}` needs an argument", op));
        return std::nullopt;
    }
    Instance* node = nullptr;
    if (a->kind == ast::ExprKind::Ref) node = f.resolve_instance_ref(a->ref, ctx, nullptr);
    if (!node) {
        // let the ordinary translation report an unknown name or a bad subscript
        std::size_t before = f.diags.error_count();
        auto t = f.translate(*a, ctx);
        if (f.diags.error_count() != before) return std::nullopt;
        f.diags.error("F020", a->span,
                      fmt::format("{} must be an overdetermined type or record instance of a "
                                  "connector (`c.R` or `m.c.R`)",
                                  what));
        return std::nullopt;
    }
    if (!enabled_path(node)) return nullptr;
    if (node->kind == InstKind::Array) {
        f.diags.error("F020", a->span,
                      fmt::format("{} must be one instance, not the array `{}`", what,
                                  node->path()));
        return std::nullopt;
    }
    if (!f.is_overdetermined(node->cls)) {
        f.diags.error("F020", a->span,
                      fmt::format("{} must be an overdetermined type or record instance: the "
                                  "class of `{}` has no function `equalityConstraint`",
                                  what, node->path()));
        return std::nullopt;
    }
    if (!node->in_connector) {
        f.diags.error("F020", a->span,
                      fmt::format("{} must be part of a connector: `{}` is not", what,
                                  node->path()));
        return std::nullopt;
    }
    return node;
}

}  // namespace

bool Flattener::is_overdetermined(ClassNode* c) {
    if (!c || (c->restriction != ast::Restriction::Record &&
               c->restriction != ast::Restriction::Type))
        return false;
    if (!c->elaborated && !tree.elaborate(c)) return false;
    const ElementEntry* e = c->find_local("equalityConstraint");
    return e && e->is_class;
}

bool Flattener::mentions_connections_query(const ast::Equation& eq) const {
    if (expr_mentions_query(eq.lhs.get()) || expr_mentions_query(eq.rhs.get())) return true;
    for (const auto& it : eq.iterators)
        if (expr_mentions_query(it.range.get())) return true;
    for (const auto& b : eq.body)
        if (mentions_connections_query(b)) return true;
    for (const auto& br : eq.branches) {
        if (expr_mentions_query(br.condition.get())) return true;
        for (const auto& b : br.body)
            if (mentions_connections_query(b)) return true;
    }
    return false;
}

void Flattener::connections_statement(const ast::Expr& call, TranslateCtx& ctx) {
    const std::string& op = call.ref.parts[1].name.text;
    if (op == "isRoot" || op == "rooted") {
        diags.error("F020", call.span,
                    fmt::format("`Connections.{}` is a Boolean expression, not an equation", op));
        return;
    }
    if (op == "uniqueRoot" || op == "uniqueRootIndices") {
        diags.error("S001", call.span,
                    fmt::format("unsupported: `Connections.{}` (Modelica 3.6 section 9.4.1.1)",
                                op));
        return;
    }
    if (op != "root" && op != "potentialRoot" && op != "branch") {
        diags.error("S003", call.ref.parts[1].name.span,
                    fmt::format("unknown function `Connections.{}`; the operators are root, "
                                "potentialRoot, branch, isRoot and rooted",
                                op));
        return;
    }
    if (graph_built) {
        diags.error("S001", call.span,
                    fmt::format("unsupported: `Connections.{}` in an equation that depends on "
                                "Connections.isRoot or Connections.rooted",
                                op));
        return;
    }
    if (ctx.in_when) {
        diags.error("F020", call.span,
                    fmt::format("`Connections.{}` inside a when-equation", op));
        return;
    }
    if (ctx.in_dynamic_if) {
        diags.error("F020", call.span,
                    fmt::format("`Connections.{}` inside an if-equation whose condition is not a "
                                "parameter expression",
                                op));
        return;
    }
    std::size_t nargs = op == "branch" ? 2 : op == "potentialRoot" ? 2 : 1;
    if (call.args.size() > nargs || (op != "potentialRoot" && !call.named.empty())) {
        diags.error("F020", call.span,
                    fmt::format("`Connections.{}` takes {} argument{}", op,
                                op == "root" ? "one" : op == "branch" ? "two" : "one or two",
                                op == "root" ? "" : "s"));
        return;
    }
    auto a = overdetermined_arg(*this, argument(call, 0, "R"), ctx, op, call.span);
    if (!a) return;
    if (op == "branch") {
        auto b = overdetermined_arg(*this, argument(call, 1, "R"), ctx, op, call.span);
        if (!b) return;
        if (!*a || !*b) return;
        if ((*a)->cls != (*b)->cls) {
            diags.error("F020", call.span,
                        fmt::format("`Connections.branch` of `{}` and `{}`, instances of "
                                    "different classes `{}` and `{}`",
                                    (*a)->path(), (*b)->path(), (*a)->cls->name,
                                    (*b)->cls->name));
            return;
        }
        od_edges.push_back(OverdeterminedEdge{*a, *b, true, false, call.span});
        return;
    }
    std::int64_t priority = 0;
    if (op == "potentialRoot") {
        for (const auto& na : call.named) {
            if (na.name.text != "priority") {
                diags.error("F020", na.name.span,
                            fmt::format("`Connections.potentialRoot` has no argument `{}`",
                                        na.name.text));
                return;
            }
        }
        if (const ast::Expr* p = argument(call, 1, "priority")) {
            auto v = eval_structural(*p, ctx, "potentialRoot priority");
            if (!v) return;
            if (v->type != flat::ScalarType::Integer || !v->is_scalar() || v->as_integer() < 0) {
                diags.error("F020", p->span,
                            "the priority of `Connections.potentialRoot` must be an Integer "
                            "parameter expression >= 0");
                return;
            }
            priority = v->as_integer();
        }
    }
    if (!*a) return;
    od_roots.push_back(OverdeterminedRoot{*a, op == "root", priority, call.span});
}

void Flattener::add_overdetermined_edges(Instance* a, Instance* b, syntax::Span span) {
    if (!a || !b) return;
    if (a->is_outer && a->outer_target) a = a->outer_target;
    if (b->is_outer && b->outer_target) b = b->outer_target;
    if (!a->enabled || !b->enabled) return;
    if (a->kind != InstKind::Array && is_overdetermined(a->cls)) {
        od_edges.push_back(OverdeterminedEdge{a, b, false, false, span});
        return;
    }
    if (a->kind == InstKind::Scalar) return;
    if (a->kind == InstKind::Array) {
        if (b->kind != InstKind::Array || a->children.size() != b->children.size()) return;
        for (std::size_t i = 0; i < a->children.size(); ++i)
            add_overdetermined_edges(a->children[i].get(), b->children[i].get(), span);
        return;
    }
    for (const auto& ch : a->children) {
        if (ch->prefix.variability == ast::Variability::Parameter ||
            ch->prefix.variability == ast::Variability::Constant)
            continue;
        add_overdetermined_edges(ch.get(), b->child(ch->name), span);
    }
}

void Flattener::build_connection_graph() {
    graph_built = true;
    // nodes in order of first mention (statements in instance order, then connects)
    std::vector<const Instance*> nodes;
    std::unordered_map<const Instance*, std::size_t> id;
    std::vector<syntax::Span> first_span;
    auto node_id = [&](const Instance* n, syntax::Span sp) {
        auto [it, fresh] = id.emplace(n, nodes.size());
        if (fresh) {
            nodes.push_back(n);
            first_span.push_back(sp);
        }
        return it->second;
    };
    for (const auto& r : od_roots) node_id(r.node, r.span);
    // required edges first so that the statement order of connects cannot make a branch the
    // loop-closing edge
    std::vector<OverdeterminedEdge*> edges;
    for (auto& e : od_edges)
        if (e.required) edges.push_back(&e);
    for (auto& e : od_edges)
        if (!e.required) edges.push_back(&e);
    for (const auto* e : edges) {
        node_id(e->a, e->span);
        node_id(e->b, e->span);
    }
    // the overdetermined instances of the class's own public connectors are nodes even when no
    // statement names them (a sensor's frame): alone, each is a tree without a root (4.7)
    std::function<void(const Instance*)> interface_nodes = [&](const Instance* n) {
        if (!n->enabled) return;
        if (n->kind != InstKind::Array && is_overdetermined(n->cls)) {
            node_id(n, syntax::Span{});
            return;
        }
        if (n->kind == InstKind::Scalar) return;
        for (const auto& ch : n->children) interface_nodes(ch.get());
    };
    for (const auto& ch : root->children)
        if (ch->in_connector && ch->visibility == ast::Visibility::Public && !ch->is_outer)
            interface_nodes(ch.get());
    if (nodes.empty()) return;

    NodeDsu tree_dsu(nodes.size());
    std::vector<std::vector<std::pair<std::size_t, const OverdeterminedEdge*>>> adj(nodes.size());
    bool failed = false;
    std::unordered_set<std::size_t> loop_reported;  // one loop report per connected part
    for (auto* e : edges) {
        std::size_t a = id[e->a], b = id[e->b];
        if (!tree_dsu.unite(a, b)) {
            if (e->required) {
                diags.error("F024", e->span,
                            fmt::format("`Connections.branch({}, {})` closes a loop of "
                                        "Connections.branch edges; branches must form a tree",
                                        e->a->path(), e->b->path()));
            } else if (e->a->kind == InstKind::Scalar) {
                // an overdetermined type (an array or scalar of Real): the connect leaves the
                // tree and its equalities become `zeros(n) = equalityConstraint(a, b)`
                e->broken = true;
                continue;
            } else if (loop_reported.insert(tree_dsu.find(a)).second) {
                diags.error("S001", e->span,
                            "unsupported: a closed loop of overdetermined connectors (kinematic "
                            "loop) needs equalityConstraint, which lbrm does not support yet");
                diags.note(syntax::Span{},
                           fmt::format("this connect joins `{}` and `{}`, which are already "
                                       "connected through other connections and branches",
                                       e->a->path(), e->b->path()));
            }
            failed = true;
            continue;
        }
        adj[a].emplace_back(b, e);
        adj[b].emplace_back(a, e);
    }
    if (failed) return;

    // one root per connected part; errors point at the part's first connect, which is in the
    // model that assembles the parts (the root statements are in the library's components)
    std::unordered_map<std::size_t, syntax::Span> part_span;
    for (const auto* e : edges)
        if (!e->required) part_span.emplace(tree_dsu.find(id[e->a]), e->span);
    auto span_of_part = [&](std::size_t part, syntax::Span fallback) {
        auto it = part_span.find(part);
        return it == part_span.end() ? fallback : it->second;
    };
    std::unordered_map<std::size_t, const OverdeterminedRoot*> definite, potential;
    for (const auto& r : od_roots) {
        std::size_t part = tree_dsu.find(id[r.node]);
        if (r.definite) {
            auto [it, fresh] = definite.emplace(part, &r);
            if (!fresh && it->second->node != r.node) {
                diags.error("F022", span_of_part(part, r.span),
                            fmt::format("`{}` and `{}` are both definite roots (Connections.root) "
                                        "of one connected set of overdetermined connectors; "
                                        "each set needs exactly one root",
                                        it->second->node->path(), r.node->path()));
                diags.note(it->second->span,
                           fmt::format("`{}` is made a root", it->second->node->path()));
                diags.note(r.span, fmt::format("`{}` is made a root", r.node->path()));
                failed = true;
            }
        } else {
            auto [it, fresh] = potential.emplace(part, &r);
            if (!fresh && r.priority < it->second->priority) it->second = &r;
        }
    }
    // per part, its first node in a top-level public connector of the flattened class
    std::unordered_map<std::size_t, std::size_t> interface_node;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        const Instance* c = nodes[n];
        while (c->parent && c->parent != root.get()) c = c->parent;
        if (c->parent == root.get() && c->in_connector &&
            c->visibility == ast::Visibility::Public)
            interface_node.emplace(tree_dsu.find(n), n);
    }
    std::vector<std::size_t> roots, walk_from;
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        if (tree_dsu.find(n) != n) continue;  // n names its part (the earliest member)
        if (auto d = definite.find(n); d != definite.end()) {
            roots.push_back(id[d->second->node]);
        } else if (auto p = potential.find(n); p != potential.end()) {
            roots.push_back(id[p->second->node]);
        } else if (auto t = interface_node.find(n); t != interface_node.end()) {
            // a component model checked alone (4.7): the tree hangs from a top-level connector
            // whose root is outside; it counts size(record) - size(residue) equations more
            std::optional<std::int64_t> residue = equality_constraint_size(nodes[t->second]);
            if (!residue) {
                failed = true;
                continue;
            }
            walk_from.push_back(t->second);
            model.unrooted.push_back(nodes[t->second]->path());
            model.unrooted_equations += unknowns_of(nodes[t->second]) - *residue;
        } else {
            diags.error("F021", span_of_part(n, first_span[n]),
                        fmt::format("the overdetermined connector `{}` is not connected to a "
                                    "root: add Connections.root in one component of its "
                                    "connection set (e.g. a World or fixed frame)",
                                    nodes[n]->path()));
            failed = true;
        }
    }
    if (failed) return;
    std::vector<char> seen(nodes.size(), 0);  // the parts are disjoint: one pass over all
    for (std::size_t r : roots) od_selected_roots.insert(nodes[r]);
    roots.insert(roots.end(), walk_from.begin(), walk_from.end());
    for (std::size_t r : roots) {
        std::deque<std::size_t> queue{r};
        seen[r] = 1;
        while (!queue.empty()) {
            std::size_t n = queue.front();
            queue.pop_front();
            for (const auto& [m, e] : adj[n]) {
                if (seen[m]) continue;
                seen[m] = 1;
                od_parent[nodes[m]] = nodes[n];
                queue.push_back(m);
            }
        }
    }
}

std::int64_t Flattener::unknowns_of(const Instance* node) const {
    if (node->prefix.variability == ast::Variability::Parameter ||
        node->prefix.variability == ast::Variability::Constant)
        return 0;
    if (node->kind == InstKind::Scalar) return node->scalar_count();
    std::int64_t n = 0;
    for (const auto& ch : node->children) n += unknowns_of(ch.get());
    return n;
}

std::optional<std::int64_t> Flattener::equality_constraint_size(const Instance* node) {
    const ElementEntry* entry = node->cls->find_local("equalityConstraint");
    ClassNode* fn = entry ? tree.class_of(*entry, node->cls) : nullptr;
    if (fn && (fn->elaborated || tree.elaborate(fn))) {
        for (const auto& e : fn->elements) {
            if (e.is_class || !e.element || e.element->prefix.causality != ast::Causality::Output)
                continue;
            TranslateCtx ctx;
            ctx.env = Env{fn, nullptr};
            std::int64_t n = 1;
            for (const auto* dims : {&e.element->type_dims, &e.element->dims})
                for (const auto& d : *dims) {
                    auto v = d ? eval_structural(*d, ctx, "the size of the residue") : std::nullopt;
                    if (!v || v->type != flat::ScalarType::Integer || !v->is_scalar())
                        return std::nullopt;
                    n *= v->as_integer();
                }
            return n;
        }
    }
    diags.error("F020", syntax::Span{},
                fmt::format("`{}.equalityConstraint` needs one output whose size is a constant",
                            node->cls->name));
    return std::nullopt;
}

flat::ExprPtr Flattener::connections_query(const ast::Expr& call, const std::string& op,
                                           TranslateCtx& ctx) {
    if (!graph_built) {
        diags.error("S001", call.span,
                    fmt::format("unsupported: `Connections.{}` outside an equation section (lbrm "
                                "resolves it in equations, once the connection graph is known)",
                                op));
        return nullptr;
    }
    if (call.args.size() != 1 || !call.named.empty()) {
        diags.error("F020", call.span, fmt::format("`Connections.{}` takes one argument", op));
        return nullptr;
    }
    auto a = overdetermined_arg(*this, call.args[0].get(), ctx, op, call.span);
    if (!a) return nullptr;
    if (!*a) return expr::boolean(false, call.span);
    const Instance* x = *a;
    if (op == "isRoot") return expr::boolean(od_selected_roots.count(x) != 0, call.span);
    // rooted(x): x is the first argument of exactly one branch(x, y); true iff the spanning
    // tree reaches x before y
    const Instance* y = nullptr;
    std::size_t count = 0;
    for (const auto& e : od_edges) {
        if (!e.required || e.a != x) continue;
        ++count;
        y = e.b;
    }
    if (count != 1) {
        diags.error("F023", call.span,
                    count == 0
                        ? fmt::format("`Connections.rooted({})`: `{}` is not the first argument "
                                      "of a Connections.branch",
                                      x->path(), x->path())
                        : fmt::format("`Connections.rooted({})`: `{}` is the first argument of "
                                      "{} Connections.branch statements; it must be of exactly "
                                      "one",
                                      x->path(), x->path(), count));
        return nullptr;
    }
    auto it = od_parent.find(y);
    return expr::boolean(it != od_parent.end() && it->second == x, call.span);
}

void Flattener::add_equality_constraints() {
    for (const auto& e : od_edges) {
        if (!e.broken) continue;
        const ElementEntry* entry = e.a->cls->find_local("equalityConstraint");
        ClassNode* fn = entry ? tree.class_of(*entry, e.a->cls) : nullptr;
        if (!fn || fn->restriction != ast::Restriction::Function) {
            diags.error("F020", e.span,
                        fmt::format("`{}.equalityConstraint` is not a function", e.a->cls->name));
            continue;
        }
        std::int32_t idx = function_index(fn, e.span);
        if (idx < 0) continue;
        TranslateCtx ctx;
        ctx.env = Env{e.a->cls, e.a};
        auto xa = instance_expr(e.a, ctx, e.span);
        auto xb = instance_expr(e.b, ctx, e.span);
        if (!xa || !xb) continue;
        auto call = expr::call_user(idx, {xa, xb}, e.span);
        auto t = expr::type_of(*call, type_ctx, diags);
        if (!t) continue;
        if (t->scalar != flat::ScalarType::Real || t->dims.size() != 1) {
            diags.error("F020", e.span,
                        fmt::format("the residue of `{}` must be a Real vector, not `{}`",
                                    fn->name, expr::to_string(*t, &model.enums)));
            continue;
        }
        if (t->dims[0] == 0) continue;  // the connect then adds no equation at all
        auto zero = expr::constant(expr::Value::filled(expr::Value::real(0.0), t->dims), e.span);
        std::size_t first = model.equations.size();
        add_equal(zero, call, e.span, ctx, model.equations, false);
        for (std::size_t i = first; i < model.equations.size(); ++i)
            model.equations[i].origin = "connect";
    }
}

void Flattener::translate_deferred() {
    if (deferred.empty()) return;
    std::vector<std::pair<std::size_t, std::vector<flat::Equation>>> made;
    for (DeferredEquation& d : deferred) {
        std::vector<flat::Equation> out;
        translate_equation(*d.eq, d.ctx, out, d.initial);
        std::string origin = d.ctx.env.inst ? origin_of(d.ctx.env.inst) : std::string();
        for (auto& q : out) q.origin = origin;
        made.emplace_back(d.position, std::move(out));
    }
    // in place of the deferred equations, keeping the order of the source
    for (auto it = made.rbegin(); it != made.rend(); ++it)
        model.equations.insert(model.equations.begin() + static_cast<std::ptrdiff_t>(it->first),
                               std::make_move_iterator(it->second.begin()),
                               std::make_move_iterator(it->second.end()));
    deferred.clear();
}

}  // namespace lbrm::flatten
