// The expression DAG of symbolic reduction: every expression is a node of one Dag, hash-consed so
// that equal subexpressions are one node (common subexpressions are shared by construction).
//
// Leaves are constants (double), `time` and symbols. A symbol is an integer the caller gives
// meaning to (dae/ uses it for unknowns, their derivatives, parameters kept symbolic, inputs).
//
// Canonical form, established by the constructors (there is no separate "simplify" pass, so two
// expressions that are equal after these rules are the same NodeId):
// - Sums are n-ary `Add` nodes: nested sums flattened, constants folded into one constant term
//   (first child, omitted if 0), like terms merged (`2*x + 3*x` -> `5*x`), terms that cancel
//   dropped; a sum of one term is that term; the empty sum is 0.
// - Products are n-ary `Mul` nodes: nested products flattened, constants folded into one
//   coefficient (first child, omitted if 1; a 0 coefficient gives 0), equal bases merged by
//   adding exponents, constant or symbolic (`x * x^2` -> `x^3`, `x / x` -> 1, `x^y * x` ->
//   `x^(y + 1)`); a product of one factor is it.
// - A coefficient times one sum is distributed (`2*(x + y)` -> `2*x + 2*y`, so that `s - s` is 0
//   for a sum s); a sum that is one factor among others gives up its content (`z*(3*x + 6*y)` ->
//   `3*z*(x + 2*y)`: the term with the smallest base id gets coefficient 1) when the division
//   is exact, so that products are associative with sums inside. Sums are never expanded
//   (`(x + y)*(x - y)` stays a product).
// - Integer powers distribute over products and take the content out of sums: `(2*x*y)^2` ->
//   `4*x^2*y^2`; non-integer powers do not (`(x*y)^0.5` stays: x, y may be negative).
// - `a - b` is `a + (-1)*b`, `-a` is `(-1)*a`, `a / b` is `a * b^-1`, `a / c` for a constant c is
//   `(1/c) * a`. Building an n-term sum pairwise with add(a, b) copies the sum each time
//   (quadratic); build it with one add(span) call.
// - Children of Add and Mul, other than the leading constant, are ordered by NodeId, a total
//   order fixed by construction order, so results are deterministic for a deterministic input.
// - `Pow`: `x^0` -> 1, `x^1` -> x, constants folded, `(x^a)^b` -> `x^(a*b)` for integer b.
// - Elementary functions, comparisons, logic and `If` of constant arguments are folded;
//   `if c then a else a` -> a; `not not b` -> b.
// Folding never raises: a constant result that is not finite (`log(0)`, `1/0`) is not folded,
// the node is kept, so the error happens at run time where it can name time and equation.
// Constants are compared by value: -0 is 0, all NaNs are one. Floating-point coefficients make
// some identities hold only to rounding (`c*c^2` and `c^3` may differ in the last bit).
// Interning is O(children) amortized: an open-addressing table, no allocation per node.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lbrm::symbolic {

using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = 0xffffffffu;

// clang-format off
enum class Kind : std::uint8_t {
    Const,    // `value`
    Symbol,   // `symbol`
    Time,
    Add,      // n-ary sum of children
    Mul,      // n-ary product of children
    Pow,      // children[0] ^ children[1]
    Fn,       // elementary function `fn` of children (one or two arguments, see Fn)
    If,       // children = {condition, then, else}
    Compare,  // children[0] `cmp` children[1]: 1 or 0
    And, Or,  // n-ary, Boolean children
    Not,      // children[0]
    Event,    // event operator `event` of children (see EventOp)
    Call,     // user function `function`, output slot `output`, element `element` (row-major
              // within that output, 0 for a scalar output) of a call with arguments = children
    Array,    // an array argument of a Call: children = elements in row-major order, shape dims()
};
enum class Fn : std::uint8_t {
    Sin, Cos, Tan, Asin, Acos, Atan, Sinh, Cosh, Tanh, Exp, Log, Log10, Sqrt,
    Abs, Sign, Ceil, Floor, Integer,           // one argument
    NoEvent,                                   // one argument: the value, with no event
    Atan2, Min, Max, Mod, Rem, Div,            // two arguments
    Smooth,                                    // two: smooth(order, e); the value is e
    Homotopy,                                  // two: homotopy(actual, simplified)
    SemiLinear,                                // three: semiLinear(x, k+, k-)
    Delay,                                     // three: delay(e, delayTime, delayMax)
};
enum class Cmp : std::uint8_t { Lt, Le, Gt, Ge, Eq, Ne };
enum class EventOp : std::uint8_t {
    Pre,       // pre(children[0]); children[0] is a Symbol
    Edge,      // edge(b)
    Change,    // change(v)
    Sample,    // sample(start, interval)
    Initial,   // initial()
    Terminal,  // terminal()
};
// clang-format on

// Field order packs the struct into 40 bytes (no padding but 2 after `op`): the pool holds
// millions of them.
struct Node {
    Kind kind = Kind::Const;
    std::uint8_t op = 0;        ///< Fn, Cmp or EventOp, by kind
    std::int32_t symbol = -1;   ///< Symbol
    std::uint32_t first = 0;    ///< first child in the child table
    std::uint32_t count = 0;    ///< number of children
    double value = 0;           ///< Const
    std::int32_t function = -1; ///< Call: into FlatModel::functions
    std::int32_t output = 0;    ///< Call: output slot
    std::int32_t element = 0;   ///< Call: element within the output
    std::int32_t shape = -1;    ///< Array: into the shape table
};
static_assert(sizeof(Node) == 40);

/// A pool of hash-consed nodes. Node ids stay valid for the life of the Dag; nodes are never
/// removed (a reduction creates garbage freely and lets the Dag go at the end).
class Dag {
public:
    Dag();

    // Leaves.
    NodeId constant(double v);
    NodeId symbol(std::int32_t s);
    NodeId time();
    NodeId zero() const { return zero_; }
    NodeId one() const { return one_; }

    // Arithmetic (canonical form above).
    NodeId add(NodeId a, NodeId b);
    NodeId add(std::span<const NodeId> terms);
    NodeId sub(NodeId a, NodeId b);
    NodeId neg(NodeId a);
    NodeId mul(NodeId a, NodeId b);
    NodeId mul(std::span<const NodeId> factors);
    NodeId div(NodeId a, NodeId b);
    NodeId pow(NodeId base, NodeId exponent);

    // Functions and conditions.
    NodeId fn(Fn f, std::span<const NodeId> args);
    NodeId fn(Fn f, NodeId a) { return fn(f, std::span<const NodeId>(&a, 1)); }
    NodeId fn(Fn f, NodeId a, NodeId b);
    NodeId if_then_else(NodeId condition, NodeId then_value, NodeId else_value);
    NodeId compare(Cmp c, NodeId a, NodeId b);
    NodeId logical_and(std::span<const NodeId> operands);
    NodeId logical_or(std::span<const NodeId> operands);
    NodeId logical_not(NodeId a);
    NodeId event(EventOp e, std::span<const NodeId> args);

    // User functions.
    NodeId call(std::int32_t function, std::int32_t output, std::int32_t element,
                std::span<const NodeId> args);
    NodeId array(std::span<const std::int64_t> dims, std::span<const NodeId> elements);

    // Access.
    const Node& node(NodeId id) const { return nodes_[id]; }
    std::span<const NodeId> children(NodeId id) const;
    std::span<const std::int64_t> dims(NodeId array_node) const;
    std::size_t size() const { return nodes_.size(); }
    bool is_constant(NodeId id) const { return nodes_[id].kind == Kind::Const; }
    /// The constant value, or nullopt if the node is not a Const.
    std::optional<double> constant_value(NodeId id) const;

private:
    /// One slot of the interning table: the node and its hash, so that a probe compares hashes
    /// without touching the node pool (and rehashing reads no node at all).
    struct Slot {
        NodeId id = kNoNode;
        std::uint32_t hash = 0;
    };
    /// The node equal to `n` with `children` (which may point into the child table), created if
    /// new.
    NodeId intern(const Node& n, std::span<const NodeId> children);
    std::uint32_t hash_of(const Node& n, std::span<const NodeId> children) const;
    bool same_node(NodeId existing, const Node& n, std::span<const NodeId> children) const;
    void grow_table();
    /// Product of base^exponent pairs (integer exponents), the canonical-form work of mul/pow.
    NodeId mul_powers(std::span<const std::pair<NodeId, double>> factors);
    /// Two-term sum or product in canonical form when no merging can happen (the common case),
    /// else kNoNode and the general constructor decides.
    NodeId add_two(NodeId a, NodeId b);
    NodeId mul_two(NodeId a, NodeId b);
    /// Base of a sum term (coefficient * base) when known without creating a node, else kNoNode.
    NodeId plain_base(NodeId term) const;
    std::vector<Node> nodes_;
    std::vector<NodeId> child_table_;
    std::vector<std::vector<std::int64_t>> shapes_;
    /// Open-addressing set of node ids, linear probing, at most half full: interning costs one
    /// or two probes, with no allocation per node.
    std::vector<Slot> table_;
    std::vector<NodeId> symbol_nodes_;  ///< symbol s >= 0 -> its node (kNoNode: none yet)
    NodeId zero_ = 0, one_ = 0;
};

/// Every distinct symbol `root` depends on, in first-seen order, appended to `out` (an
/// equation's incidence). `pre(x)` does not count as depending on x.
void collect_symbols(const Dag& dag, NodeId root, std::vector<std::int32_t>& out);

/// `root` with symbols replaced: replace(s) gives the new node for symbol s or kNoNode to keep
/// it. Shared subexpressions are rebuilt once (memoized within the call).
NodeId substitute(Dag& dag, NodeId root, const std::function<NodeId(std::int32_t)>& replace);

}  // namespace lbrm::symbolic
