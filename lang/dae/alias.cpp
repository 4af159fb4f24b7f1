// Alias elimination (alias.hpp): union-find with signs and constant offsets.
//
// Candidates are the continuous equations whose residual is c0 + c1*a (a = -c0/c1) or
// c0 + c1*a + c2*b with |c1| = |c2| (a = s*b + t, s = -c2/c1 = +-1, t = -c0/c1); on the DAG's
// canonical form that is a sum of at most two symbol terms and a constant. Each symbol is a
// union-find node related to its parent by x = sign * parent + offset; a virtual node G of value
// 0 stands for the constants (a = c is a = 1*G + c). Equations are taken in order: one whose two
// sides are already in one class closes a cycle and is kept (a consistent one is redundant, an
// inconsistent one, `a = b` and `a = -b`, leaves `2b = 0` to the solver: nothing is hidden).
// Finds compress paths iteratively and unions go by size, so the pass is near-linear; only the
// two-term form is used (no Bareiss step over longer integer rows: equations like a + b + c = 0
// stay for matching).
//
// What may be eliminated: continuous unknowns and discrete symbols not assigned in a when-clause
// nor reinitialized (those, derivatives, parameters kept symbolic, inputs and G are anchors: a
// class holds at most one, and it is the representative; a merge that would join two anchors is
// refused and its equation kept). Continuous and discrete symbols are not mixed in a class.
// Eliminating a state y into x also replaces der(y) by sign * der(x) (so a class of a state has
// a representative of derivative order 0): a class with a derivative or input anchor may not
// hold a state. That rule is what keeps the substitution free of cycles (never x = der(y),
// y = der(x) turned into x = der(der(x))): every replacement resolves in at most two steps.
//
// Without an anchor the representative is a state over an algebraic variable, then the higher
// stateSelect, then a public variable, then the shorter name, then the lower symbol number.
// Attributes are merged into it through each alias's relation (start and min/max transformed by
// sign and offset); conflicts are G020-G023.
#include "lang/dae/alias.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lbrm::dae {

namespace {

using symbolic::Kind;
using symbolic::kNoNode;

/// An equation of the alias form: a = sign * b + offset (b < 0: a = offset).
struct AliasForm {
    std::int32_t a = -1, b = -1;
    double sign = 1, offset = 0;
};

std::optional<AliasForm> alias_form(const symbolic::Dag& dag, NodeId r) {
    double c0 = 0;
    struct Term {
        std::int32_t s;
        double c;
    } terms[2];
    int n = 0;
    auto term = [&](NodeId t) -> bool {
        const symbolic::Node& node = dag.node(t);
        if (node.kind == Kind::Symbol) {
            if (n == 2) return false;
            terms[n++] = {node.symbol, 1.0};
            return true;
        }
        if (node.kind == Kind::Mul) {
            auto ch = dag.children(t);
            if (ch.size() != 2 || !dag.is_constant(ch[0])) return false;
            const symbolic::Node& f = dag.node(ch[1]);
            if (f.kind != Kind::Symbol || n == 2) return false;
            terms[n++] = {f.symbol, dag.node(ch[0]).value};
            return true;
        }
        return false;
    };
    const symbolic::Node& root = dag.node(r);
    if (root.kind == Kind::Add) {
        auto ch = dag.children(r);
        for (std::size_t k = 0; k < ch.size(); ++k) {
            if (k == 0 && dag.is_constant(ch[0])) {
                c0 = dag.node(ch[0]).value;
                continue;
            }
            if (!term(ch[k])) return std::nullopt;
        }
    } else if (!term(r)) {
        return std::nullopt;
    }
    if (n == 0 || !std::isfinite(c0)) return std::nullopt;
    const double c1 = terms[0].c;
    if (c1 == 0 || !std::isfinite(c1)) return std::nullopt;
    AliasForm f;
    f.a = terms[0].s;
    f.offset = -c0 / c1;
    if (!std::isfinite(f.offset)) return std::nullopt;
    if (n == 2) {
        const double c2 = terms[1].c;
        if (std::abs(c2) != std::abs(c1)) return std::nullopt;
        f.b = terms[1].s;
        f.sign = -c2 / c1;
    }
    return f;
}

enum class Domain : std::uint8_t { Any, Continuous, Discrete };

/// What a class is made of, kept at its union-find root.
struct ClassInfo {
    std::int32_t anchor = -1;  ///< the anchor member's node (a symbol or G), -1 if none
    std::int32_t best = -1;    ///< the best free member's node
    bool has_state = false;    ///< a free member has a derivative symbol
    Domain domain = Domain::Any;
    std::int32_t size = 1;
};

/// Union-find over nodes: node 0 is G (the constant 0), node s + 1 is symbol s.
class AliasEliminator {
public:
    AliasEliminator(EquationSystem& sys, syntax::Diagnostics& diags) : sys_(sys), diags_(diags) {}

    AliasResult run();

private:
    static constexpr std::int32_t kGround = 0;
    static std::int32_t node_of(std::int32_t symbol) { return symbol + 1; }
    static std::int32_t symbol_of(std::int32_t node) { return node - 1; }
    const Symbol& sym_at(std::int32_t node) const {
        return sys_.symbols[static_cast<std::size_t>(symbol_of(node))];
    }
    void ensure_nodes();  // a node for every symbol (derivatives are created on the way)
    std::int32_t find(std::int32_t x, double& sign, double& offset);
    bool better(std::int32_t a, std::int32_t b) const;  // a better free representative than b
    std::int32_t representative(std::int32_t root) const {
        const ClassInfo& c = info_[static_cast<std::size_t>(root)];
        return c.anchor >= 0 ? c.anchor : c.best;
    }
    /// Joins the classes of f's two sides; returns the former representative that lost (now an
    /// alias), or -1 when the merge is refused (one class already, two anchors, ...).
    std::int32_t merge(const AliasForm& f);
    /// x = sign * representative + offset, for the representative of x's class now.
    std::int32_t relation(std::int32_t x, double& sign, double& offset);
    /// The relations replacing eliminated `node` and its derivatives (der^k(y) = sign *
    /// der^k(rep), 0 for a constant or parameter), recorded in replacement_; the symbols are
    /// appended to `replaced`. Derivative symbols of the representative are made as needed.
    void relate_eliminated(std::int32_t node, std::vector<std::int32_t>& replaced);
    /// The node of replacement_[s], built on first use (only where the symbol still occurs).
    NodeId replacement_node(std::int32_t s);
    void resolve_chains(const std::vector<std::int32_t>& replaced);
    void merge_attributes(const std::vector<Alias>& aliases);
    /// The symbols of `root`, also those under pre() (which substitution replaces too), each
    /// once; visited marks are stamps, so a call costs the size of `root` only.
    void symbols_of(NodeId root, std::vector<std::int32_t>& out);
    void final_aliases(std::vector<Alias>& out);

    EquationSystem& sys_;
    syntax::Diagnostics& diags_;
    std::vector<std::int32_t> parent_;
    std::vector<double> sign_, offset_;
    std::vector<ClassInfo> info_;  // valid at roots
    std::vector<char> pinned_;     // by symbol
    std::vector<std::int32_t> path_;
    // substitution state
    struct Replacement {
        bool set = false;
        std::int32_t rep = -1;  // symbol; -1: the constant `offset`
        double sign = 1, offset = 0;
        NodeId node = kNoNode;
    };
    std::vector<Replacement> replacement_;  // by symbol, this round
    std::vector<std::vector<std::int32_t>> incidence_; // by symbol: equations (may repeat)
    std::vector<std::uint32_t> node_stamp_, symbol_stamp_;
    std::uint32_t walk_ = 0;
    std::vector<NodeId> stack_;
};

void AliasEliminator::ensure_nodes() {
    const std::size_t total = sys_.symbols.size() + 1;
    for (std::size_t i = parent_.size(); i < total; ++i) {
        parent_.push_back(static_cast<std::int32_t>(i));
        sign_.push_back(1.0);
        offset_.push_back(0.0);
        ClassInfo c;
        if (i == static_cast<std::size_t>(kGround)) {
            c.anchor = kGround;
        } else {
            const auto s = static_cast<std::size_t>(symbol_of(static_cast<std::int32_t>(i)));
            const Symbol& x = sys_.symbols[s];
            switch (x.kind) {
            case SymbolKind::Unknown:
            case SymbolKind::Derivative: c.domain = Domain::Continuous; break;
            case SymbolKind::Discrete: c.domain = Domain::Discrete; break;
            case SymbolKind::Parameter:
            case SymbolKind::Input: break;
            }
            const bool is_pinned = s < pinned_.size() && pinned_[s];
            const bool free =
                (x.kind == SymbolKind::Unknown || x.kind == SymbolKind::Discrete) && !is_pinned;
            if (free) {
                c.best = static_cast<std::int32_t>(i);
                c.has_state = x.derivative >= 0;
            } else {
                c.anchor = static_cast<std::int32_t>(i);
            }
        }
        info_.push_back(c);
    }
    if (replacement_.size() < sys_.symbols.size()) {
        replacement_.resize(sys_.symbols.size());
        incidence_.resize(sys_.symbols.size());
    }
}

std::int32_t AliasEliminator::find(std::int32_t x, double& sign, double& offset) {
    path_.clear();
    std::int32_t r = x;
    while (parent_[static_cast<std::size_t>(r)] != r) {
        path_.push_back(r);
        r = parent_[static_cast<std::size_t>(r)];
    }
    // compress from the node nearest the root outwards: each gets its relation to r directly
    for (std::size_t k = path_.size(); k-- > 0;) {
        const auto v = static_cast<std::size_t>(path_[k]);
        const auto p = static_cast<std::size_t>(parent_[v]);
        if (static_cast<std::int32_t>(p) != r) {  // v = sv*p + ov and p = sp*r + op
            offset_[v] = sign_[v] * offset_[p] + offset_[v];
            sign_[v] = sign_[v] * sign_[p];
            parent_[v] = r;
        }
    }
    sign = x == r ? 1.0 : sign_[static_cast<std::size_t>(x)];
    offset = x == r ? 0.0 : offset_[static_cast<std::size_t>(x)];
    return r;
}

bool AliasEliminator::better(std::int32_t a, std::int32_t b) const {
    const Symbol& x = sym_at(a);
    const Symbol& y = sym_at(b);
    const bool xs = x.derivative >= 0, ys = y.derivative >= 0;
    if (xs != ys) return xs;
    if (x.state_select != y.state_select) return x.state_select > y.state_select;
    auto is_public = [&](const Symbol& s) {
        return s.flat_variable < 0 ||
               !sys_.model.variables[static_cast<std::size_t>(s.flat_variable)].is_protected;
    };
    if (is_public(x) != is_public(y)) return is_public(x);
    if (x.name.size() != y.name.size()) return x.name.size() < y.name.size();
    return a < b;
}

std::int32_t AliasEliminator::merge(const AliasForm& f) {
    // a = s * b + t, with b = G for a constant
    const std::int32_t a = node_of(f.a);
    const std::int32_t b = f.b < 0 ? kGround : node_of(f.b);
    double sa, oa, sb, ob;
    const std::int32_t ra = find(a, sa, oa);
    const std::int32_t rb = find(b, sb, ob);
    if (ra == rb) return -1;  // closes a cycle: keep the equation
    const ClassInfo ia = info_[static_cast<std::size_t>(ra)];
    const ClassInfo ib = info_[static_cast<std::size_t>(rb)];
    if (ia.anchor >= 0 && ib.anchor >= 0) return -1;
    if (ia.domain != Domain::Any && ib.domain != Domain::Any && ia.domain != ib.domain) return -1;
    ClassInfo m;
    m.anchor = ia.anchor >= 0 ? ia.anchor : ib.anchor;
    m.has_state = ia.has_state || ib.has_state;
    if (m.anchor > kGround && m.has_state) {
        // a state's representative must be of derivative order 0 and have derivatives
        SymbolKind k = sym_at(m.anchor).kind;
        if (k == SymbolKind::Derivative || k == SymbolKind::Input) return -1;
    }
    if (ia.best < 0) m.best = ib.best;
    else if (ib.best < 0) m.best = ia.best;
    else m.best = better(ia.best, ib.best) ? ia.best : ib.best;
    m.domain = ia.domain != Domain::Any ? ia.domain : ib.domain;
    m.size = ia.size + ib.size;
    const std::int32_t rep_a = representative(ra), rep_b = representative(rb);
    // sa*ra + oa = s*(sb*rb + ob) + t  =>  ra = (sa*s*sb) rb + sa*(s*ob + t - oa)
    const double rel_sign = sa * f.sign * sb;
    const double rel_offset = sa * (f.sign * ob + f.offset - oa);
    if (ia.size >= ib.size) {  // rb under ra: rb = rel_sign * ra - rel_sign * rel_offset
        parent_[static_cast<std::size_t>(rb)] = ra;
        sign_[static_cast<std::size_t>(rb)] = rel_sign;
        offset_[static_cast<std::size_t>(rb)] = -rel_sign * rel_offset;
        info_[static_cast<std::size_t>(ra)] = m;
    } else {
        parent_[static_cast<std::size_t>(ra)] = rb;
        sign_[static_cast<std::size_t>(ra)] = rel_sign;
        offset_[static_cast<std::size_t>(ra)] = rel_offset;
        info_[static_cast<std::size_t>(rb)] = m;
    }
    const std::int32_t winner = m.anchor >= 0 ? m.anchor : m.best;
    return winner == rep_a ? rep_b : rep_a;
}

std::int32_t AliasEliminator::relation(std::int32_t x, double& sign, double& offset) {
    double sx, ox, sr, orr;
    const std::int32_t root = find(x, sx, ox);
    const std::int32_t rep = representative(root);
    find(rep, sr, orr);
    // x = sx*root + ox and rep = sr*root + orr  =>  x = sx*sr*rep + ox - sx*sr*orr
    sign = sx * sr;
    offset = ox - sign * orr;
    return rep;
}

void AliasEliminator::relate_eliminated(std::int32_t node, std::vector<std::int32_t>& replaced) {
    double s, o;
    const std::int32_t rep = relation(node, s, o);
    std::int32_t y = symbol_of(node);
    const auto set = [&](std::int32_t sym, std::int32_t refers_to, double sign, double offset) {
        Replacement& r = replacement_[static_cast<std::size_t>(sym)];
        r = Replacement{true, refers_to, refers_to < 0 ? 1.0 : sign, offset, kNoNode};
        replaced.push_back(sym);
    };
    set(y, rep == kGround ? -1 : symbol_of(rep), s, o);
    std::int32_t r = rep;
    while (sys_.symbols[static_cast<std::size_t>(y)].derivative >= 0) {
        y = sys_.symbols[static_cast<std::size_t>(y)].derivative;
        if (r == kGround || sym_at(r).kind == SymbolKind::Parameter) {
            r = kGround;
            set(y, -1, 1, 0);
            continue;
        }
        const std::int32_t dr = sys_.derivative_symbol(symbol_of(r));
        ensure_nodes();
        r = node_of(dr);
        set(y, dr, s, 0);
    }
}

// Two losers of one round can chain: `zb = der(wb)` makes der(wb) zb's replacement while
// `wb = wa` replaces der(wb) by der(wa) in the same round. Substitution is one level deep, so
// each replacement is composed here until it names a symbol that stays (at most two steps,
// see the header; the guard only protects against a cycle that the merge rules exclude).
void AliasEliminator::resolve_chains(const std::vector<std::int32_t>& replaced) {
    for (std::int32_t s : replaced) {
        Replacement& r = replacement_[static_cast<std::size_t>(s)];
        for (int step = 0; step < 8 && r.rep >= 0; ++step) {
            if (static_cast<std::size_t>(r.rep) >= replacement_.size()) break;
            const Replacement& next = replacement_[static_cast<std::size_t>(r.rep)];
            if (!next.set || r.rep == s) break;
            // s = sign * rep + offset, rep = next.sign * next.rep + next.offset
            r.offset = r.sign * next.offset + r.offset;
            r.sign = next.rep < 0 ? 1.0 : r.sign * next.sign;
            r.rep = next.rep;
            r.node = kNoNode;
        }
    }
}

NodeId AliasEliminator::replacement_node(std::int32_t s) {
    if (static_cast<std::size_t>(s) >= replacement_.size()) return kNoNode;
    Replacement& r = replacement_[static_cast<std::size_t>(s)];
    if (!r.set) return kNoNode;
    if (r.node == kNoNode) {
        symbolic::Dag& dag = sys_.dag;
        r.node = r.rep < 0 ? dag.constant(r.offset)
                           : dag.add(dag.mul(dag.constant(r.sign), dag.symbol(r.rep)),
                                     dag.constant(r.offset));
    }
    return r.node;
}

void AliasEliminator::symbols_of(NodeId root, std::vector<std::int32_t>& out) {
    const symbolic::Dag& dag = sys_.dag;
    if (node_stamp_.size() < dag.size()) node_stamp_.resize(dag.size() + dag.size() / 2, 0);
    if (symbol_stamp_.size() < sys_.symbols.size()) symbol_stamp_.resize(sys_.symbols.size(), 0);
    ++walk_;
    stack_.assign(1, root);
    while (!stack_.empty()) {
        const NodeId id = stack_.back();
        stack_.pop_back();
        if (node_stamp_[id] == walk_) continue;
        node_stamp_[id] = walk_;
        const symbolic::Node& n = dag.node(id);
        if (n.kind == Kind::Symbol) {
            const auto k = static_cast<std::size_t>(n.symbol);
            if (k < symbol_stamp_.size() && symbol_stamp_[k] != walk_) {
                symbol_stamp_[k] = walk_;
                out.push_back(n.symbol);
            }
            continue;
        }
        for (NodeId c : dag.children(id))
            if (node_stamp_[c] != walk_) stack_.push_back(c);
    }
}

AliasResult AliasEliminator::run() {
    AliasResult result;
    pinned_.assign(sys_.symbols.size(), 0);
    for (const auto& w : sys_.whens)
        for (const auto& b : w.branches) {
            for (const auto& [s, v] : b.assignments) pinned_[static_cast<std::size_t>(s)] = 1;
            for (const auto& [s, v] : b.reinits) pinned_[static_cast<std::size_t>(s)] = 1;
        }
    ensure_nodes();
    auto& eqs = sys_.equations;
    std::vector<char> alive(eqs.size(), 1);
    std::vector<std::int32_t> stamp(eqs.size(), -1);
    std::vector<char> settled(eqs.size(), 0);
    std::vector<std::int32_t> syms;
    for (std::size_t e = 0; e < eqs.size(); ++e) {
        syms.clear();
        symbols_of(eqs[e].residual, syms);
        for (auto s : syms) incidence_[static_cast<std::size_t>(s)].push_back(static_cast<std::int32_t>(e));
    }

    // rounds: alias equations merge classes; the symbols that stopped being representatives are
    // substituted in the equations using them, which may make those alias equations in turn
    std::vector<std::int32_t> queue(eqs.size());
    for (std::size_t e = 0; e < eqs.size(); ++e) queue[e] = static_cast<std::int32_t>(e);
    std::vector<std::int32_t> losers, replaced;
    for (std::int32_t round = 0; !queue.empty(); ++round) {
        losers.clear();
        for (std::int32_t e : queue) {
            if (!alive[static_cast<std::size_t>(e)] || settled[static_cast<std::size_t>(e)]) continue;
            auto f = alias_form(sys_.dag, eqs[static_cast<std::size_t>(e)].residual);
            if (!f) continue;
            const std::int32_t loser = merge(*f);
            if (loser < 0) {
                // refused or closing a cycle: kept as it is, not re-read as an alias later
                settled[static_cast<std::size_t>(e)] = 1;
                continue;
            }
            alive[static_cast<std::size_t>(e)] = 0;
            ++result.removed_equations;
            losers.push_back(loser);
        }
        queue.clear();
        replaced.clear();
        for (std::int32_t l : losers) relate_eliminated(l, replaced);
        resolve_chains(replaced);
        auto replace = [&](std::int32_t s) { return replacement_node(s); };
        for (std::int32_t s : replaced) {
            // the incidence list may grow below (for the representative): index, not iterate
            for (std::size_t k = 0; k < incidence_[static_cast<std::size_t>(s)].size(); ++k) {
                const std::int32_t e = incidence_[static_cast<std::size_t>(s)][k];
                const auto ei = static_cast<std::size_t>(e);
                if (!alive[ei] || stamp[ei] == round) continue;
                stamp[ei] = round;
                NodeId before = eqs[ei].residual;
                eqs[ei].residual = symbolic::substitute(sys_.dag, before, replace);
                if (eqs[ei].residual == before) continue;
                queue.push_back(e);
                // the representatives now occur in it
                syms.clear();
                symbols_of(before, syms);
                for (std::int32_t t : syms) {
                    const Replacement& r = replacement_[static_cast<std::size_t>(t)];
                    const std::int32_t rep = r.set ? r.rep : -1;
                    if (rep >= 0) incidence_[static_cast<std::size_t>(rep)].push_back(e);
                }
            }
        }
        for (std::int32_t s : replaced) {
            replacement_[static_cast<std::size_t>(s)] = Replacement{};
            incidence_[static_cast<std::size_t>(s)].clear();
            incidence_[static_cast<std::size_t>(s)].shrink_to_fit();
        }
    }
    std::vector<ScalarEquation> kept;
    kept.reserve(eqs.size() - static_cast<std::size_t>(result.removed_equations));
    for (std::size_t e = 0; e < eqs.size(); ++e)
        if (alive[e]) kept.push_back(std::move(eqs[e]));
    eqs = std::move(kept);

    final_aliases(result.aliases);
    merge_attributes(result.aliases);

    // the other places symbols occur: initial equations, when-clauses, assertions
    replacement_.assign(sys_.symbols.size(), Replacement{});
    for (const Alias& a : result.aliases)
        replacement_[static_cast<std::size_t>(a.symbol)] =
            Replacement{true, a.representative, a.sign, a.value, kNoNode};
    auto replace = [&](std::int32_t s) { return replacement_node(s); };
    for (auto& eq : sys_.initial_equations)
        eq.residual = symbolic::substitute(sys_.dag, eq.residual, replace);
    for (auto& w : sys_.whens)
        for (auto& b : w.branches) {
            b.condition = symbolic::substitute(sys_.dag, b.condition, replace);
            for (auto& [s, v] : b.assignments) v = symbolic::substitute(sys_.dag, v, replace);
            for (auto& [s, v] : b.reinits) v = symbolic::substitute(sys_.dag, v, replace);
            for (auto& t : b.terminations)
                if (t.condition != kNoNode)
                    t.condition = symbolic::substitute(sys_.dag, t.condition, replace);
        }
    for (auto& a : sys_.assertions)
        a.condition = symbolic::substitute(sys_.dag, a.condition, replace);
    return result;
}

void AliasEliminator::final_aliases(std::vector<Alias>& out) {
    // every symbol that is not its class's representative, and the derivatives of eliminated
    // states (their class is a single anchor: they are replaced through their base)
    const std::size_t n = sys_.symbols.size();
    std::vector<char> done(n, 0);
    std::vector<std::int32_t> replaced;
    for (std::size_t s = 0; s < n; ++s) {
        const std::int32_t node = node_of(static_cast<std::int32_t>(s));
        double sign, offset;
        const std::int32_t rep = relation(node, sign, offset);
        if (rep == node) continue;
        replaced.clear();
        relate_eliminated(node, replaced);  // the same relations the rounds used, resolved now
        for (std::int32_t y : replaced) {
            if (done.size() < sys_.symbols.size()) done.resize(sys_.symbols.size(), 0);
            if (done[static_cast<std::size_t>(y)]) continue;
            done[static_cast<std::size_t>(y)] = 1;
            Alias a;
            a.symbol = y;
            const Replacement& r = replacement_[static_cast<std::size_t>(y)];
            a.representative = r.rep;
            a.sign = r.sign;
            a.value = r.offset;
            out.push_back(a);
        }
        for (std::int32_t y : replaced) replacement_[static_cast<std::size_t>(y)] = Replacement{};
    }
    // an alias of a derivative anchor whose base state was eliminated resolves through it
    std::vector<std::int32_t> alias_index(sys_.symbols.size(), -1);
    for (std::size_t k = 0; k < out.size(); ++k)
        alias_index[static_cast<std::size_t>(out[k].symbol)] = static_cast<std::int32_t>(k);
    for (Alias& a : out) {
        if (a.representative < 0) continue;
        const std::int32_t via = alias_index[static_cast<std::size_t>(a.representative)];
        if (via < 0) continue;
        // the representative is an induced alias (a derivative), itself resolved: one step
        const Alias d = out[static_cast<std::size_t>(via)];
        a.value = a.sign * d.value + a.value;
        a.sign = d.representative < 0 ? 1.0 : a.sign * d.sign;
        a.representative = d.representative;
    }
}

void AliasEliminator::merge_attributes(const std::vector<Alias>& aliases) {
    // per representative (or constant class), its direct aliases' attributes
    struct Merge {
        Symbol merged;
        std::int32_t start_from = -1;
        bool start_fixed = false;
        bool used = false;
    };
    std::vector<std::int32_t> slot(sys_.symbols.size(), -1);  // representative -> merges
    std::vector<Merge> merges;
    for (const Alias& a : aliases) {
        const Symbol& xs = sys_.symbols[static_cast<std::size_t>(a.symbol)];
        const double o = a.value;
        if (a.representative < 0) {  // a constant: check, nothing to merge
            if (xs.fixed && xs.start && *xs.start != o)
                diags_.error("G023", xs.span,
                             fmt::format("`{}` is the constant {} by its equations but has the "
                                         "fixed start value {}",
                                         xs.name, o, *xs.start));
            if ((xs.min && o < *xs.min) || (xs.max && o > *xs.max))
                diags_.error("G022", xs.span,
                             fmt::format("`{}` is the constant {} by its equations, outside its "
                                         "range [{}, {}]",
                                         xs.name, o, xs.min.value_or(-INFINITY),
                                         xs.max.value_or(INFINITY)));
            continue;
        }
        const auto rep = static_cast<std::size_t>(a.representative);
        if (slot[rep] < 0) {
            slot[rep] = static_cast<std::int32_t>(merges.size());
            merges.emplace_back();
        }
        Merge& m = merges[static_cast<std::size_t>(slot[rep])];
        if (!m.used) {
            m.used = true;
            m.merged = sys_.symbols[rep];
            m.start_from = m.merged.start ? a.representative : -1;
            m.start_fixed = m.merged.fixed;
        }
        Symbol& merged = m.merged;
        const double s = a.sign;
        // start / fixed, as values of the representative: rep = s * (x - o)
        if (xs.start) {
            const double v = s * (*xs.start - o);
            if (!merged.start) {
                merged.start = v;
                m.start_fixed = m.start_fixed || xs.fixed;
                m.start_from = a.symbol;
            } else if (*merged.start != v) {
                const Symbol& other = sys_.symbols[static_cast<std::size_t>(m.start_from)];
                if (xs.fixed && m.start_fixed) {
                    diags_.error("G020", xs.span,
                                 fmt::format("aliases `{}` and `{}` have different fixed start "
                                             "values ({} and {} for `{}`)",
                                             xs.name, other.name, v, *merged.start, merged.name));
                    diags_.note(other.span, fmt::format("`{}` declared", other.name));
                } else if (xs.fixed) {  // the fixed one wins
                    merged.start = v;
                    m.start_fixed = true;
                    m.start_from = a.symbol;
                } else if (!m.start_fixed) {
                    diags_.warning("G021", xs.span,
                                   fmt::format("aliases `{}` and `{}` have different start values "
                                               "({} and {} for `{}`); {} is used",
                                               xs.name, other.name, v, *merged.start, merged.name,
                                               *merged.start));
                }
            } else if (xs.fixed) {
                m.start_fixed = true;
            }
        } else if (xs.fixed) {
            m.start_fixed = true;  // fixed at the representative's start
        }
        // nominal: a scale, which sign and offset do not change
        if (!merged.nominal && xs.nominal) merged.nominal = std::abs(*xs.nominal);
        // min/max through rep = s * (x - o)
        std::optional<double> lo, hi;
        if (s > 0) {
            if (xs.min) lo = *xs.min - o;
            if (xs.max) hi = *xs.max - o;
        } else {
            if (xs.max) lo = o - *xs.max;
            if (xs.min) hi = o - *xs.min;
        }
        if (lo) merged.min = merged.min ? std::max(*merged.min, *lo) : *lo;
        if (hi) merged.max = merged.max ? std::min(*merged.max, *hi) : *hi;
        if (merged.min && merged.max && *merged.min > *merged.max) {
            diags_.error("G022", xs.span,
                         fmt::format("the range of `{}` does not overlap those of its aliases "
                                     "(`{}` would need {} <= {} <= {})",
                                     xs.name, merged.name, *merged.min, merged.name, *merged.max));
            merged.min.reset();
            merged.max.reset();
        }
        merged.state_select = std::max(merged.state_select, xs.state_select);
    }
    for (std::size_t r = 0; r < slot.size(); ++r) {
        if (slot[r] < 0) continue;
        const Merge& mr = merges[static_cast<std::size_t>(slot[r])];
        Symbol& s = sys_.symbols[r];
        const Symbol& m = mr.merged;
        s.start = m.start;
        s.fixed = mr.start_fixed;
        s.nominal = m.nominal;
        s.min = m.min;
        s.max = m.max;
        s.state_select = m.state_select;
    }
}

}  // namespace

AliasResult eliminate_aliases(EquationSystem& system, syntax::Diagnostics& diags) {
    AliasEliminator e(system, diags);
    return e.run();
}

}  // namespace lbrm::dae
