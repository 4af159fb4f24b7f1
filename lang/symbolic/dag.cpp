// Hash-consed node pool and the canonical-form constructors (rules in dag.hpp).
//
// Interning: the candidate (node fields + children span) is hashed and looked up first, in a
// table whose slots hold id and hash, so a probe touches a stored node only on a hash match;
// only a new node is appended. So interning is O(children) with no temporary key objects.
// The constructors gather terms in inline buffers (small_vector.hpp) and take shortcuts for the
// commonest two-term sums and products, which produce exactly what the general path would.
#include "lang/symbolic/dag.hpp"

#include "lang/symbolic/elementary.hpp"
#include "lang/symbolic/rebuild.hpp"
#include "lang/symbolic/small_vector.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace lbrm::symbolic {

namespace {

std::size_t mix(std::size_t h, std::size_t v) {
    return h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
}

bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool is_integer(double v) { return std::isfinite(v) && v == std::floor(v); }

// Where a base sits among the terms (or factors) gathered so far: a linear scan while there are
// few, as in most sums and products, a hash map beyond; so both small and huge calls are fast.
class BaseIndex {
public:
    /// The slot of `base`, and whether it was just added with value `next`.
    std::pair<std::size_t*, bool> find_or_add(NodeId base, std::size_t next) {
        if (many_.empty()) {
            for (std::size_t k = 0; k < few_count_; ++k)
                if (few_[k].first == base) return {&few_[k].second, false};
            if (few_count_ < kFew) {
                few_[few_count_] = {base, next};
                return {&few_[few_count_++].second, true};
            }
            many_.reserve(2 * kFew);
            for (std::size_t k = 0; k < few_count_; ++k) many_.emplace(few_[k].first, few_[k].second);
        }
        auto [it, inserted] = many_.emplace(base, next);
        return {&it->second, inserted};
    }

private:
    static constexpr std::size_t kFew = 16;
    std::pair<NodeId, std::size_t> few_[kFew];
    std::size_t few_count_ = 0;
    std::unordered_map<NodeId, std::size_t> many_;
};

// A term of a sum as coefficient * base (the coefficient is a Mul's leading finite constant).
std::pair<double, NodeId> split_term(Dag& d, NodeId t) {
    const Node n = d.node(t);
    if (n.kind != Kind::Mul || n.count < 2) return {1, t};
    auto ch = d.children(t);
    const auto lead = d.constant_value(ch[0]);
    if (!lead || !std::isfinite(*lead) || d.is_constant(ch[1])) return {1, t};
    if (n.count == 2) return {*lead, ch[1]};
    const std::vector<NodeId> rest(ch.begin() + 1, ch.end());
    return {*lead, d.mul(rest)};
}

// A sum as content * primitive sum, the content being the coefficient of the term with the
// smallest base id (so the primitive sum has that term with coefficient 1, a choice that does
// not change under scaling). nullopt when the sum is primitive already, or when dividing some
// coefficient by the content would round (then the sum stays as it is).
std::optional<std::pair<double, NodeId>> content_of(Dag& d, NodeId sum) {
    auto ch = d.children(sum);
    const std::vector<NodeId> terms(ch.begin(), ch.end());
    std::vector<std::pair<double, NodeId>> split;
    split.reserve(terms.size());
    double content = 1;
    NodeId smallest = kNoNode;
    for (NodeId t : terms) {
        if (auto v = d.constant_value(t)) {
            split.emplace_back(*v, kNoNode);
            continue;
        }
        split.push_back(split_term(d, t));
        if (split.back().second < smallest) {
            smallest = split.back().second;
            content = split.back().first;
        }
    }
    if (content == 1 || content == 0 || smallest == kNoNode) return std::nullopt;
    std::vector<NodeId> scaled;
    scaled.reserve(split.size());
    for (auto [c, base] : split) {
        const double q = c / content;
        if (!std::isfinite(q) || q * content != c) return std::nullopt;
        scaled.push_back(base == kNoNode ? d.constant(q)
                         : q == 1        ? base
                                         : d.mul(d.constant(q), base));
    }
    return std::pair{content, d.add(scaled)};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Pool

Dag::Dag() : table_(1024) {
    nodes_.reserve(256);
    child_table_.reserve(512);
    zero_ = constant(0);
    one_ = constant(1);
}

std::uint32_t Dag::hash_of(const Node& n, std::span<const NodeId> children) const {
    std::size_t h = mix(static_cast<std::size_t>(n.kind), n.op);
    switch (n.kind) {  // only the fields the kind uses (the others are at their defaults)
    case Kind::Const: h = mix(h, std::bit_cast<std::uint64_t>(n.value)); break;
    case Kind::Symbol: h = mix(h, static_cast<std::uint32_t>(n.symbol)); break;
    case Kind::Call:
        h = mix(h, static_cast<std::uint32_t>(n.function));
        h = mix(h, static_cast<std::uint32_t>(n.output));
        h = mix(h, static_cast<std::uint32_t>(n.element));
        break;
    case Kind::Array:
        for (std::int64_t d : shapes_[static_cast<std::size_t>(n.shape)])
            h = mix(h, static_cast<std::size_t>(d));
        break;
    default: break;
    }
    for (NodeId c : children) h = mix(h, c);
    // Final avalanche (splitmix64): the table takes the low bits.
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    h ^= h >> 31;
    return static_cast<std::uint32_t>(h ^ (h >> 32));
}

bool Dag::same_node(NodeId existing, const Node& y, std::span<const NodeId> children) const {
    const Node& x = nodes_[existing];
    if (x.kind != y.kind || x.op != y.op || x.count != children.size() ||
        !same_bits(x.value, y.value) || x.symbol != y.symbol || x.function != y.function ||
        x.output != y.output || x.element != y.element)
        return false;
    const NodeId* xc = child_table_.data() + x.first;
    for (std::size_t i = 0; i < children.size(); ++i)
        if (xc[i] != children[i]) return false;
    if (x.kind == Kind::Array &&
        shapes_[static_cast<std::size_t>(x.shape)] != shapes_[static_cast<std::size_t>(y.shape)])
        return false;
    return true;
}

void Dag::grow_table() {
    std::vector<Slot> old(2 * table_.size());
    old.swap(table_);
    const std::size_t mask = table_.size() - 1;
    for (const Slot& s : old) {  // all distinct: find an empty slot, compare nothing
        if (s.id == kNoNode) continue;
        std::size_t i = s.hash & mask;
        while (table_[i].id != kNoNode) i = (i + 1) & mask;
        table_[i] = s;
    }
}

// Looks the node up by content first, so a hit (most calls while rebuilding) writes nothing.
NodeId Dag::intern(const Node& n, std::span<const NodeId> children) {
    const std::uint32_t h = hash_of(n, children);
    const std::size_t mask = table_.size() - 1;
    std::size_t i = h & mask;
    for (; table_[i].id != kNoNode; i = (i + 1) & mask)
        if (table_[i].hash == h && same_node(table_[i].id, n, children)) return table_[i].id;

    Node stored = n;
    stored.first = static_cast<std::uint32_t>(child_table_.size());
    stored.count = static_cast<std::uint32_t>(children.size());
    // `children` may be a span into child_table_ itself (a caller rebuilding from children()):
    // keep its offset across the resize.
    const bool aliases = !children.empty() && children.data() >= child_table_.data() &&
                         children.data() < child_table_.data() + child_table_.size();
    const std::size_t offset = aliases ? static_cast<std::size_t>(children.data() - child_table_.data()) : 0;
    child_table_.resize(child_table_.size() + children.size());
    const NodeId* from = aliases ? child_table_.data() + offset : children.data();
    std::copy(from, from + children.size(), child_table_.begin() + stored.first);
    const auto id = static_cast<NodeId>(nodes_.size());
    nodes_.push_back(stored);
    table_[i] = {id, h};
    if (2 * nodes_.size() > table_.size()) grow_table();  // at most half full: short probes
    return id;
}

std::span<const NodeId> Dag::children(NodeId id) const {
    const Node& n = nodes_[id];
    return {child_table_.data() + n.first, n.count};
}

std::span<const std::int64_t> Dag::dims(NodeId array_node) const {
    const Node& n = nodes_[array_node];
    if (n.kind != Kind::Array) return {};
    return shapes_[n.shape];
}

std::optional<double> Dag::constant_value(NodeId id) const {
    if (nodes_[id].kind != Kind::Const) return std::nullopt;
    return nodes_[id].value;
}

// ---------------------------------------------------------------------------------------------
// Leaves

NodeId Dag::constant(double v) {
    if (v == 0 && nodes_.size() > 1) return zero_;  // the commonest two, without a lookup
    if (v == 1 && nodes_.size() > 1) return one_;
    Node n;
    n.kind = Kind::Const;
    // One node per value: -0 is 0, every NaN is the same NaN.
    n.value = v == 0 ? 0.0 : std::isnan(v) ? std::numeric_limits<double>::quiet_NaN() : v;
    return intern(n, {});
}

NodeId Dag::symbol(std::int32_t s) {
    const auto index = static_cast<std::size_t>(s);
    if (s >= 0 && index < symbol_nodes_.size() && symbol_nodes_[index] != kNoNode)
        return symbol_nodes_[index];  // lowering asks for each symbol many times
    Node n;
    n.kind = Kind::Symbol;
    n.symbol = s;
    const NodeId id = intern(n, {});
    if (s >= 0) {
        if (index >= symbol_nodes_.size())
            symbol_nodes_.resize(std::max(index + 1, 2 * symbol_nodes_.size()), kNoNode);
        symbol_nodes_[index] = id;
    }
    return id;
}

NodeId Dag::time() {
    Node n;
    n.kind = Kind::Time;
    return intern(n, {});
}

// ---------------------------------------------------------------------------------------------
// Sums

// Adding to a big sum pairwise, add(sum, t), copies the sum's terms: O(n) per call, so building
// an n-term sum by repeated add(a, b) is quadratic. Callers with many terms use add(span).
NodeId Dag::add(NodeId a, NodeId b) {
    const NodeId terms[2] = {a, b};
    return add(std::span<const NodeId>(terms, 2));
}

NodeId Dag::plain_base(NodeId term) const {
    const Node& n = nodes_[term];
    if (n.kind == Kind::Add || n.kind == Kind::Const) return kNoNode;
    if (n.kind != Kind::Mul || n.count < 2) return term;
    const Node& lead = nodes_[child_table_[n.first]];
    if (lead.kind != Kind::Const || !std::isfinite(lead.value) ||
        nodes_[child_table_[n.first + 1]].kind == Kind::Const)
        return term;
    return n.count == 2 ? child_table_[n.first + 1] : kNoNode;
}

// Two terms that are not sums, with different bases, are already canonical side by side; so is
// a finite constant beside such a term. This is what the general path below would produce.
NodeId Dag::add_two(NodeId a, NodeId b) {
    const bool a_const = nodes_[a].kind == Kind::Const;
    const bool b_const = nodes_[b].kind == Kind::Const;
    if (a_const && b_const) return kNoNode;
    Node n;
    n.kind = Kind::Add;
    if (a_const || b_const) {
        const NodeId c = a_const ? a : b;
        const NodeId t = a_const ? b : a;
        if (nodes_[t].kind == Kind::Add) return kNoNode;
        const double v = nodes_[c].value;
        if (v == 0) return t;
        if (!std::isfinite(v)) return kNoNode;
        const NodeId ch[2] = {c, t};
        return intern(n, ch);
    }
    const NodeId base_a = plain_base(a);
    const NodeId base_b = plain_base(b);
    if (base_a == kNoNode || base_b == kNoNode || base_a == base_b) return kNoNode;
    const NodeId ch[2] = {std::min(a, b), std::max(a, b)};
    return intern(n, ch);
}

NodeId Dag::add(std::span<const NodeId> terms_in) {
    if (terms_in.size() == 2)
        if (const NodeId r = add_two(terms_in[0], terms_in[1]); r != kNoNode) return r;
    // Flatten nested sums first (children of a canonical Add are never Add), copying ids because
    // creating nodes below can reallocate the child table.
    detail::SmallVector<NodeId, 8> flat;
    for (NodeId t : terms_in) {
        if (nodes_[t].kind == Kind::Add) {
            for (NodeId c : children(t)) flat.push_back(c);
        } else {
            flat.push_back(t);
        }
    }

    double constant_sum = 0;
    detail::SmallVector<NodeId, 4> constants;
    struct Like {
        NodeId base;
        double coefficient;
    };
    detail::SmallVector<Like, 8> likes;
    BaseIndex like_of_base;
    for (NodeId t : flat) {
        const Node n = nodes_[t];
        if (n.kind == Kind::Const) {
            constant_sum += n.value;
            constants.push_back(t);
            continue;
        }
        // A term is coefficient * base; the coefficient is a Mul's leading finite constant.
        double coefficient = 1;
        NodeId base = t;
        if (n.kind == Kind::Mul && n.count >= 2) {
            const Node& lead = nodes_[child_table_[n.first]];
            const Node& second = nodes_[child_table_[n.first + 1]];
            if (lead.kind == Kind::Const && std::isfinite(lead.value) &&
                second.kind != Kind::Const) {
                coefficient = lead.value;
                if (n.count == 2) {
                    base = child_table_[n.first + 1];
                } else {
                    Node m;
                    m.kind = Kind::Mul;  // the rest of a canonical product is canonical
                    base = intern(m, std::span<const NodeId>(child_table_.data() + n.first + 1,
                                                             n.count - 1));
                }
            }
        }
        auto [slot, inserted] = like_of_base.find_or_add(base, likes.size());
        if (inserted) {
            likes.push_back({base, coefficient});
        } else {
            const double merged = likes[*slot].coefficient + coefficient;
            if (std::isfinite(merged)) {
                likes[*slot].coefficient = merged;
            } else {
                *slot = likes.size();  // overflow: keep the terms apart, never raise
                likes.push_back({base, coefficient});
            }
        }
    }

    detail::SmallVector<NodeId, 8> result;
    for (const Like& like : likes) {
        if (like.coefficient == 0) continue;  // cancelled
        if (like.coefficient == 1) {
            result.push_back(like.base);
            continue;
        }
        const Node b = nodes_[like.base];  // a copy: constant() below may grow nodes_
        const bool plain_product =
            b.kind == Kind::Mul && nodes_[child_table_[b.first]].kind != Kind::Const;
        if (plain_product) {
            detail::SmallVector<NodeId, 8> factors;
            factors.push_back(constant(like.coefficient));
            for (NodeId c : children(like.base)) factors.push_back(c);
            Node m;
            m.kind = Kind::Mul;
            result.push_back(intern(m, factors));
        } else if (b.kind != Kind::Mul && b.kind != Kind::Const && b.kind != Kind::Add) {
            const NodeId factors[2] = {constant(like.coefficient), like.base};
            Node m;
            m.kind = Kind::Mul;
            result.push_back(intern(m, factors));
        } else {
            result.push_back(mul(constant(like.coefficient), like.base));
        }
    }
    std::sort(result.begin(), result.end());
    if (std::isfinite(constant_sum)) {
        if (constant_sum != 0) {
            const NodeId c = constant(constant_sum);
            result.insert(0, &c, &c + 1);
        }
    } else {
        // Not folded (an infinity or NaN among the constants): keep them as written.
        std::sort(constants.begin(), constants.end());
        result.insert(0, constants.begin(), constants.end());
    }
    if (result.empty()) return zero_;
    if (result.size() == 1) return result[0];
    Node n;
    n.kind = Kind::Add;
    return intern(n, result);
}

NodeId Dag::sub(NodeId a, NodeId b) { return add(a, neg(b)); }

NodeId Dag::neg(NodeId a) { return mul(constant(-1), a); }

// ---------------------------------------------------------------------------------------------
// Products

NodeId Dag::mul(NodeId a, NodeId b) {
    if (const NodeId r = mul_two(a, b); r != kNoNode) return r;
    const std::pair<NodeId, double> work[2] = {{a, 1.0}, {b, 1.0}};
    return mul_powers(work);
}

// A constant times an atom (not a product, power, sum or constant), or two different atoms, are
// canonical as they stand: what mul_powers would build, without its bookkeeping.
NodeId Dag::mul_two(NodeId a, NodeId b) {
    auto atom = [this](NodeId x) {
        const Kind k = nodes_[x].kind;
        return k != Kind::Const && k != Kind::Mul && k != Kind::Pow && k != Kind::Add;
    };
    Node n;
    n.kind = Kind::Mul;
    const bool a_const = nodes_[a].kind == Kind::Const;
    const bool b_const = nodes_[b].kind == Kind::Const;
    if (a_const != b_const) {
        const NodeId c = a_const ? a : b;
        const NodeId t = a_const ? b : a;
        if (!atom(t)) return kNoNode;
        const double v = nodes_[c].value;
        if (v == 0) return zero_;
        if (v == 1) return t;
        const NodeId ch[2] = {c, t};
        return intern(n, ch);
    }
    if (a_const || a == b || !atom(a) || !atom(b)) return kNoNode;
    const NodeId ch[2] = {std::min(a, b), std::max(a, b)};
    return intern(n, ch);
}

NodeId Dag::mul(std::span<const NodeId> factors) {
    if (factors.size() == 2) return mul(factors[0], factors[1]);
    detail::SmallVector<std::pair<NodeId, double>, 8> work;
    for (NodeId f : factors) work.push_back({f, 1.0});
    return mul_powers(work);
}

// The product of work[i].first ^ work[i].second (integer exponents). A worklist, not recursion:
// products nest through powers ((x*y)^2 is x^2*y^2) as deep as the input does.
NodeId Dag::mul_powers(std::span<const std::pair<NodeId, double>> factors) {
    detail::SmallVector<std::pair<NodeId, double>, 8> work;
    for (const auto& f : factors) work.push_back(f);
    // base ^ (exponent + sum of symbolic): x^y * x is x^(y + 1), x^y / x^y is 1. The symbolic
    // exponents (rare) are kept apart, tagged with their power's index.
    struct Power {
        NodeId base;
        double exponent;
        bool symbolic;
    };
    detail::SmallVector<std::pair<double, double>, 8> constants;  // value ^ exponent
    detail::SmallVector<Power, 8> powers;
    detail::SmallVector<std::pair<std::size_t, NodeId>, 4> symbolic_exponents;
    BaseIndex power_of_base;
    for (;;) {
        while (!work.empty()) {
            // k is always an integer here, so (b^e)^k = b^(e*k) holds for every e.
            const auto [f, k] = work.back();
            work.pop_back();
            const Node n = nodes_[f];
            if (n.kind == Kind::Const) {
                constants.push_back({n.value, k});
                continue;
            }
            if (n.kind == Kind::Mul) {
                for (std::uint32_t i = 0; i < n.count; ++i)
                    work.push_back({child_table_[n.first + i], k});
                continue;
            }
            NodeId base = f;
            double exponent = k;
            NodeId symbolic = kNoNode;
            if (n.kind == Kind::Pow) {
                const NodeId b = child_table_[n.first];
                const NodeId e_node = child_table_[n.first + 1];
                if (nodes_[e_node].kind != Kind::Const) {
                    base = b;
                    exponent = 0;
                    symbolic = k == 1 ? e_node : mul(constant(k), e_node);
                } else if (const double e = nodes_[e_node].value * k; std::isfinite(e)) {
                    // A product base distributes when e*k is an integer.
                    if (nodes_[b].kind == Kind::Mul && is_integer(e)) {
                        work.push_back({b, e});
                        continue;
                    }
                    if (nodes_[b].kind == Kind::Const) {
                        constants.push_back({nodes_[b].value, e});
                        continue;
                    }
                    base = b;
                    exponent = e;
                }
            }
            auto [slot, inserted] = power_of_base.find_or_add(base, powers.size());
            if (inserted) powers.push_back({base, 0.0, false});
            powers[*slot].exponent += exponent;
            if (symbolic != kNoNode) {
                powers[*slot].symbolic = true;
                symbolic_exponents.push_back({*slot, symbolic});
            }
        }
        // Go round again for: a product base whose merged exponent became an integer
        // (distributes), and a sum base with an integer exponent and a content, c*(x + 2y)
        // for 3x + 6y, so that products of sums do not depend on where a coefficient went.
        bool again = false;
        for (Power& p : powers) {
            if (p.exponent == 0 || p.symbolic || !is_integer(p.exponent)) continue;
            const Kind kind = nodes_[p.base].kind;
            if (kind == Kind::Mul) {
                work.push_back({p.base, p.exponent});
                p.exponent = 0;
                again = true;
            } else if (kind == Kind::Add) {
                if (auto content = content_of(*this, p.base)) {
                    work.push_back({constant(content->first), p.exponent});
                    work.push_back({content->second, p.exponent});
                    p.exponent = 0;
                    again = true;
                }
            }
        }
        if (!again) break;
    }

    // Fold the constants, equal values first merged (0^-1 * 0^-1 is 0^-2); a value whose power
    // is not finite (0^-1) stays a factor, unfolded; so does everything on overflow.
    std::sort(constants.begin(), constants.end(), [](const auto& a, const auto& b) {
        return std::bit_cast<std::uint64_t>(a.first) < std::bit_cast<std::uint64_t>(b.first);
    });
    double coefficient = 1;
    detail::SmallVector<NodeId, 4> kept_constants;   // Const factors (an infinity, a NaN)
    detail::SmallVector<NodeId, 4> unfolded_powers;  // Pow(constant, constant) factors
    detail::SmallVector<double, 8> folded_values;
    for (std::size_t i = 0; i < constants.size();) {
        const double v = constants[i].first;
        double e = 0;
        for (; i < constants.size() && same_bits(constants[i].first, v); ++i)
            e += constants[i].second;
        const double folded = e == 1 ? v : std::pow(v, e);
        if (std::isfinite(folded)) {
            coefficient *= folded;
            folded_values.push_back(folded);
        } else if (e == 1) {
            kept_constants.push_back(constant(v));
        } else if (e != 0) {
            Node p;
            p.kind = Kind::Pow;
            const NodeId c[2] = {constant(v), constant(e)};
            unfolded_powers.push_back(intern(p, c));
        }
    }
    if (coefficient == 0) return zero_;
    if (!std::isfinite(coefficient)) {  // overflow of finite values: keep them as written
        for (double v : folded_values) kept_constants.push_back(constant(v));
        coefficient = 1;
    }

    detail::SmallVector<NodeId, 8> result;
    for (NodeId u : unfolded_powers) result.push_back(u);
    for (std::size_t pi = 0; pi < powers.size(); ++pi) {
        const Power& p = powers[pi];
        NodeId f;
        if (!p.symbolic) {
            if (p.exponent == 0) continue;  // x / x
            // Canonical as it stands (pow() would route sum and product bases back here).
            Node pw;
            pw.kind = Kind::Pow;
            const NodeId c[2] = {p.base, constant(p.exponent)};
            f = p.exponent == 1 ? p.base : intern(pw, c);
        } else {
            std::vector<NodeId> exponent;
            for (const auto& [owner, e] : symbolic_exponents)
                if (owner == pi) exponent.push_back(e);
            if (p.exponent != 0) exponent.push_back(constant(p.exponent));
            f = pow(p.base, add(exponent));  // a sum exponent 0 gives 1, folded below
        }
        const Node& fn_node = nodes_[f];
        if (fn_node.kind == Kind::Const && std::isfinite(coefficient * fn_node.value))
            coefficient *= fn_node.value;  // e.g. 1^y
        else
            result.push_back(f);
    }
    std::sort(result.begin(), result.end());
    // Two bases may power to one factor: merge those by another round.
    if (std::adjacent_find(result.begin(), result.end()) != result.end()) {
        detail::SmallVector<std::pair<NodeId, double>, 8> again;
        for (NodeId f : result) again.push_back({f, 1.0});
        for (NodeId c : kept_constants) again.push_back({c, 1.0});
        again.push_back({constant(coefficient), 1.0});
        return mul_powers(again);  // merges the duplicates: recurses at most once
    }
    if (coefficient == 0) return zero_;
    // c * (a + b) distributes, so that sums cancel term by term: (a + b) - (a + b) = 0.
    if (coefficient != 1 && kept_constants.empty() && result.size() == 1 &&
        nodes_[result[0]].kind == Kind::Add) {
        const NodeId k = constant(coefficient);
        auto c = children(result[0]);
        std::vector<NodeId> terms(c.begin(), c.end());
        for (NodeId& t : terms) t = mul(k, t);  // a term is never a sum: no deeper recursion
        return add(terms);
    }
    // Layout: the coefficient, then unfoldable constants, then the factors by id.
    std::sort(kept_constants.begin(), kept_constants.end());
    result.insert(0, kept_constants.begin(), kept_constants.end());
    if (coefficient != 1) {
        const NodeId c = constant(coefficient);
        result.insert(0, &c, &c + 1);
    }
    if (result.empty()) return one_;
    if (result.size() == 1) return result[0];
    Node n;
    n.kind = Kind::Mul;
    return intern(n, result);
}

NodeId Dag::div(NodeId a, NodeId b) {
    if (auto c = constant_value(b); c && *c != 0 && std::isfinite(1 / *c))
        return mul(constant(1 / *c), a);
    return mul(a, pow(b, constant(-1)));
}

NodeId Dag::pow(NodeId base, NodeId exponent) {
    // (x^a)^b -> x^(a*b) for integer b, as a loop over nested powers.
    for (;;) {
        const auto e = constant_value(exponent);
        if (!e) break;
        if (*e == 0) return one_;
        if (*e == 1) return base;
        const Node& b = nodes_[base];
        if (b.kind == Kind::Const) {
            const double v = std::pow(b.value, *e);
            if (std::isfinite(v)) return constant(v);
            break;
        }
        if (!is_integer(*e)) break;
        if (b.kind == Kind::Mul || b.kind == Kind::Add) {
            const std::pair<NodeId, double> work[1] = {{base, *e}};
            return mul_powers(work);
        }
        if (b.kind != Kind::Pow) break;
        const NodeId inner_base = child_table_[b.first];
        const NodeId inner_exponent = child_table_[b.first + 1];
        exponent = mul(inner_exponent, exponent);
        base = inner_base;
    }
    if (auto b = constant_value(base); b && *b == 1) return one_;
    Node n;
    n.kind = Kind::Pow;
    const NodeId c[2] = {base, exponent};
    return intern(n, c);
}

// ---------------------------------------------------------------------------------------------
// Functions and conditions

NodeId Dag::fn(Fn f, std::span<const NodeId> args) {
    std::vector<double> values;
    values.reserve(args.size());
    for (NodeId a : args) {
        if (auto v = constant_value(a)) values.push_back(*v);
    }
    // smooth(k, e) is e whatever k: fold on a constant e alone.
    if (f == Fn::Smooth && args.size() == 2 && is_constant(args[1])) return args[1];
    if (values.size() == args.size() && static_cast<int>(args.size()) == arity(f)) {
        const double v = elementary_value(f, values);
        if (std::isfinite(v)) return constant(v);
    }
    Node n;
    n.kind = Kind::Fn;
    n.op = static_cast<std::uint8_t>(f);
    return intern(n, args);
}

NodeId Dag::fn(Fn f, NodeId a, NodeId b) {
    const NodeId args[2] = {a, b};
    return fn(f, std::span<const NodeId>(args, 2));
}

NodeId Dag::if_then_else(NodeId condition, NodeId then_value, NodeId else_value) {
    if (auto c = constant_value(condition)) return *c != 0 ? then_value : else_value;
    if (then_value == else_value) return then_value;
    Node n;
    n.kind = Kind::If;
    const NodeId c[3] = {condition, then_value, else_value};
    return intern(n, c);
}

NodeId Dag::compare(Cmp c, NodeId a, NodeId b) {
    const auto x = constant_value(a);
    const auto y = constant_value(b);
    if (x && y) return constant(compare_value(c, *x, *y));
    Node n;
    n.kind = Kind::Compare;
    n.op = static_cast<std::uint8_t>(c);
    const NodeId ch[2] = {a, b};
    return intern(n, ch);
}

namespace {

// And/Or operands: flattened, constants absorbed (the neutral one dropped, the absorbing one
// decides), duplicates dropped, ordered by id. Returns the result when no node is needed
// (kNoNode otherwise, with the operands in `kept`).
NodeId junction_operands(const Dag& dag, Kind kind, bool absorbing,
                         std::span<const NodeId> operands, std::vector<NodeId>& kept) {
    for (NodeId o : operands) {
        if (dag.node(o).kind == kind) {
            auto c = dag.children(o);
            kept.insert(kept.end(), c.begin(), c.end());
        } else if (auto v = dag.constant_value(o)) {
            if ((*v != 0) == absorbing) return absorbing ? dag.one() : dag.zero();
        } else {
            kept.push_back(o);
        }
    }
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    if (kept.empty()) return absorbing ? dag.zero() : dag.one();
    if (kept.size() == 1) return kept[0];
    return kNoNode;
}

}  // namespace

NodeId Dag::logical_and(std::span<const NodeId> operands) {
    std::vector<NodeId> kept;
    if (NodeId r = junction_operands(*this, Kind::And, false, operands, kept); r != kNoNode)
        return r;
    Node n;
    n.kind = Kind::And;
    return intern(n, kept);
}

NodeId Dag::logical_or(std::span<const NodeId> operands) {
    std::vector<NodeId> kept;
    if (NodeId r = junction_operands(*this, Kind::Or, true, operands, kept); r != kNoNode)
        return r;
    Node n;
    n.kind = Kind::Or;
    return intern(n, kept);
}

NodeId Dag::logical_not(NodeId a) {
    if (auto v = constant_value(a)) return *v != 0 ? zero_ : one_;
    if (nodes_[a].kind == Kind::Not) return child_table_[nodes_[a].first];
    Node n;
    n.kind = Kind::Not;
    return intern(n, std::span<const NodeId>(&a, 1));
}

NodeId Dag::event(EventOp e, std::span<const NodeId> args) {
    // A constant does not change: pre(c) = c, edge(c) and change(c) are false.
    if (args.size() == 1 && is_constant(args[0])) {
        if (e == EventOp::Pre) return args[0];
        if (e == EventOp::Edge || e == EventOp::Change) return zero_;
    }
    Node n;
    n.kind = Kind::Event;
    n.op = static_cast<std::uint8_t>(e);
    return intern(n, args);
}

// ---------------------------------------------------------------------------------------------
// User functions

NodeId Dag::call(std::int32_t function, std::int32_t output, std::int32_t element,
                 std::span<const NodeId> args) {
    Node n;
    n.kind = Kind::Call;
    n.function = function;
    n.output = output;
    n.element = element;
    return intern(n, args);
}

NodeId Dag::array(std::span<const std::int64_t> dims_in, std::span<const NodeId> elements) {
    Node n;
    n.kind = Kind::Array;
    n.shape = static_cast<std::int32_t>(shapes_.size());
    shapes_.emplace_back(dims_in.begin(), dims_in.end());
    const NodeId id = intern(n, elements);
    if (nodes_[id].shape != n.shape) shapes_.pop_back();  // an existing array: drop our copy
    return id;
}

// ---------------------------------------------------------------------------------------------
// Traversals (explicit stacks: expressions nest as deep as the model's equations)

namespace {

// "Seen in this walk" marks for ids 0..n: a generation number per id, so a walk clears nothing
// (equations are small, the DAG is large; a hash set per call was most of the walk's cost).
class Marks {
public:
    void start() {
        if (++generation_ == 0) {  // wrapped: forget every old mark
            std::fill(stamp_.begin(), stamp_.end(), 0u);
            generation_ = 1;
        }
    }
    /// Marks id; false if it was marked already in this walk.
    bool mark(std::size_t id) {
        if (id >= stamp_.size()) stamp_.resize(std::max<std::size_t>(id + 1, 2 * stamp_.size()), 0u);
        if (stamp_[id] == generation_) return false;
        stamp_[id] = generation_;
        return true;
    }
    bool marked(std::size_t id) const { return id < stamp_.size() && stamp_[id] == generation_; }

private:
    std::vector<std::uint32_t> stamp_;
    std::uint32_t generation_ = 0;
};

}  // namespace

void collect_symbols(const Dag& dag, NodeId root, std::vector<std::int32_t>& out) {
    // Per thread, reused across calls (collect_symbols runs once per equation).
    thread_local Marks seen, found;
    thread_local std::vector<NodeId> stack;
    seen.start();
    found.start();
    std::unordered_set<std::int32_t> negative;  // symbols are >= 0 in practice; allocates if not
    stack.clear();
    stack.push_back(root);
    while (!stack.empty()) {
        const NodeId id = stack.back();
        stack.pop_back();
        if (!seen.mark(id)) continue;
        const Node& n = dag.node(id);
        if (n.kind == Kind::Symbol) {
            const bool is_new = n.symbol >= 0 ? found.mark(static_cast<std::size_t>(n.symbol))
                                              : negative.insert(n.symbol).second;
            if (is_new) out.push_back(n.symbol);
            continue;
        }
        if (n.kind == Kind::Event && static_cast<EventOp>(n.op) == EventOp::Pre) continue;
        auto c = dag.children(id);
        for (auto it = c.rbegin(); it != c.rend(); ++it)  // first child on top: first-seen order
            if (!seen.marked(*it)) stack.push_back(*it);
    }
}

NodeId substitute(Dag& dag, NodeId root, const std::function<NodeId(std::int32_t)>& replace) {
    // pre(x) with x replaced by e becomes e with every symbol s in it as pre(s).
    auto pre_of = [&dag](NodeId e) {
        return map_leaves(dag, e, [&dag](NodeId leaf) -> NodeId {
            const Node n = dag.node(leaf);
            if (n.kind == Kind::Symbol) return dag.event(EventOp::Pre, std::span(&leaf, 1));
            return kNoNode;  // time, and pre(s) already
        });
    };
    return map_leaves(dag, root, [&](NodeId leaf) -> NodeId {
        const Node n = dag.node(leaf);
        if (n.kind == Kind::Symbol) return replace(n.symbol);
        if (n.kind == Kind::Event && static_cast<EventOp>(n.op) == EventOp::Pre) {
            const NodeId r = replace(dag.node(dag.children(leaf)[0]).symbol);
            return r == kNoNode ? kNoNode : pre_of(r);
        }
        return kNoNode;
    });
}

}  // namespace lbrm::symbolic
