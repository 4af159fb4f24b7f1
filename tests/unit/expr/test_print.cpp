#include "lang/expr/builtins.hpp"
#include "lang/syntax/parser.hpp"
#include "support.hpp"

#include <random>
#include <sstream>

using namespace lbrm;
using namespace lbrm::expr;
using namespace lbrm::expr::test;
using lbrm::flat::Builtin;
using lbrm::flat::ExprKind;
using lbrm::flat::ExprPtr;
using lbrm::flat::Op;

TEST_CASE("printer: minimal parentheses by precedence") {
    Run r;
    auto a = var(0), b = var(1), c = var(2), k = var(10), x = var(23);
    CHECK(r.text(bin(Op::Mul, unary(Op::Neg, k), x)) == "-k * x");
    CHECK(r.text(unary(Op::Neg, bin(Op::Mul, k, x))) == "-k * x");
    CHECK(r.text(if_expr({bin(Op::Gt, x, I(0)), R(1), R(-1)})) == "if x > 0 then 1.0 else -1.0");
    CHECK(r.text(bin(Op::Sub, a, bin(Op::Sub, b, c))) == "a - (b - c)");
    CHECK(r.text(bin(Op::Sub, bin(Op::Sub, a, b), c)) == "a - b - c");
    CHECK(r.text(bin(Op::Mul, bin(Op::Add, a, b), c)) == "(a + b) * c");
    CHECK(r.text(bin(Op::Add, a, bin(Op::Mul, b, c))) == "a + b * c");
    CHECK(r.text(bin(Op::Div, a, bin(Op::Mul, b, c))) == "a / (b * c)");
    CHECK(r.text(bin(Op::Pow, a, bin(Op::Pow, b, c))) == "a ^ (b ^ c)");
    CHECK(r.text(bin(Op::Pow, bin(Op::Pow, a, b), c)) == "(a ^ b) ^ c");
    CHECK(r.text(bin(Op::Pow, unary(Op::Neg, a), I(2))) == "(-a) ^ 2");
    CHECK(r.text(unary(Op::Neg, bin(Op::Pow, a, I(2)))) == "-a ^ 2");
    CHECK(r.text(bin(Op::Pow, a, I(-1))) == "a ^ (-1)");
    CHECK(r.text(bin(Op::Mul, I(2), I(-3))) == "2 * (-3)");
    CHECK(r.text(bin(Op::Add, a, unary(Op::Neg, b))) == "a + (-b)");
    CHECK(r.text(bin(Op::Add, c, bin(Op::Mul, unary(Op::Neg, a), b))) == "c + (-a * b)");
    CHECK(r.text(unary(Op::Neg, bin(Op::Add, a, b))) == "-(a + b)");
    CHECK(r.text(unary(Op::Not, bin(Op::And, B(true), B(false)))) == "not (true and false)");
    CHECK(r.text(bin(Op::And, unary(Op::Not, B(true)), B(false))) == "not true and false");
    CHECK(r.text(bin(Op::Or, bin(Op::And, a, b), c)) == "a and b or c");
    CHECK(r.text(bin(Op::And, bin(Op::Or, a, b), c)) == "(a or b) and c");
    CHECK(r.text(bin(Op::Eq, bin(Op::Lt, a, b), c)) == "(a < b) == c");
    CHECK(r.text(bin(Op::Lt, bin(Op::Add, a, b), c)) == "a + b < c");
    CHECK(r.text(bin(Op::Add, if_expr({a, b, c}), I(1))) == "(if a then b else c) + 1");
    CHECK(r.text(if_expr({a, if_expr({b, I(1), I(2)}), if_expr({c, I(3), I(4)})})) ==
          "if a then (if b then 1 else 2) else if c then 3 else 4");
    CHECK(r.text(if_expr({a, I(1), b, I(2), I(3)})) == "if a then 1 elseif b then 2 else 3");
    CHECK(r.text(bin(Op::ElemMul, a, bin(Op::ElemAdd, b, c))) == "a .* (b .+ c)");
}

TEST_CASE("printer: calls, arrays, subscripts, ranges, reductions") {
    Run r;
    lbrm::flat::Function f;
    f.name = "Pkg.f";
    r.ctx.fns.push_back(f);
    r.ctx.ens = {{"E", {"one", "two"}}};
    auto x = var(23);
    CHECK(r.text(call_user(0, {x, I(2)})) == "Pkg.f(x, 2)");
    CHECK(r.text(fn(Builtin::Der, {x})) == "der(x)");
    CHECK(r.text(fn(Builtin::NoEvent, {x})) == "noEvent(x)");
    CHECK(r.text(fn(Builtin::IntegerOfEnum, {enumeration(0, 2)})) == "Integer(E.two)");
    CHECK(r.text(fn(Builtin::OuterProduct, {x, x})) == "outerProduct(x, x)");
    CHECK(r.text(fn(Builtin::StringOf, {x, nullptr, nullptr, I(3)})) ==
          "String(x, significantDigits = 3)");
    CHECK(r.text(arr({I(1), I(2)})) == "{1, 2}");
    CHECK(r.text(C(ints({1, 2, 3, 4}, {2, 2}))) == "{{1, 2}, {3, 4}}");
    CHECK(r.text(index(arr({x, x}), {I(2)})) == "{x, x}[2]");
    CHECK(r.text(index(range(I(1), nullptr, I(3)), {I(2)})) == "(1:3)[2]");
    CHECK(r.text(index(local(0), {colon(), I(1)})) == "l0[:, 1]");
    CHECK(r.text(range(I(1), I(2), bin(Op::Add, var(13), I(1)))) == "1:2:n + 1");
    CHECK(r.text(index(call_user(0, {x}), {I(1)})) == "Pkg.f(x)[1]");
    CHECK(r.text(reduction(Builtin::Sum, bin(Op::Mul, iterator(0), I(2)), 0,
                           {range(I(1), nullptr, I(3))})) == "sum(i0 * 2 for i0 in 1:3)");
    CHECK(r.text(reduction(Builtin::ArrayCtor, iterator(0), 0,
                           {range(I(1), nullptr, I(3)), C(ints({1}))})) ==
          "{i0 for i0 in 1:3, i1 in {1}}");
    CHECK(r.text(tuple({x, nullptr, x})) == "(x, , x)");
    CHECK(r.text(time_var()) == "time");
    CHECK(r.text(S("a\"b")) == "\"a\\\"b\"");
}

namespace {

// AST -> flat for the subset the random generator produces: names a..e, literals, operators,
// if-expressions and a few calls.
ExprPtr to_flat(const ast::Expr& e) {
    switch (e.kind) {
    case ast::ExprKind::Real: return R(e.real);
    case ast::ExprKind::Integer: return I(e.integer);
    case ast::ExprKind::Boolean: return B(e.boolean);
    case ast::ExprKind::Ref: return var(e.ref.parts.at(0).name.text[0] - 'a');
    case ast::ExprKind::Unary:
        if (e.op == ast::Op::Plus) return to_flat(*e.args[0]);
        return unary(e.op == ast::Op::Not ? Op::Not : Op::Neg, to_flat(*e.args[0]));
    case ast::ExprKind::Binary: {
        // ast::Op lists the unary operators first (Neg, Plus, Not), then the same binary order
        auto op = static_cast<Op>(static_cast<int>(e.op) - 1);
        return bin(op, to_flat(*e.args[0]), to_flat(*e.args[1]));
    }
    case ast::ExprKind::If: {
        std::vector<ExprPtr> parts;
        for (const auto& a : e.args) parts.push_back(to_flat(*a));
        return if_expr(parts);
    }
    case ast::ExprKind::Call: {
        std::vector<ExprPtr> args;
        for (const auto& a : e.args) args.push_back(to_flat(*a));
        return call(*builtin_by_name(e.ref.parts.at(0).name.text), args);
    }
    default: FAIL("unexpected AST node"); return nullptr;
    }
}

// Normal form for comparing trees that print alike: the value-preserving identities
// `(-a) * b` = `-(a * b)` (also `/`, `.*`, `./`), `-(-a)` = `a` and `-(c)` = `(-c)` for a literal.
bool negative_literal(const ExprPtr& e) {
    const Value* v = constant_value(*e);
    if (!v || !v->is_scalar()) return false;
    if (v->type == ScalarType::Real) return std::signbit(v->reals[0]);
    return v->type == ScalarType::Integer && v->ints[0] < 0;
}
ExprPtr negate_literal(const ExprPtr& e) {
    const Value& v = *e->value;
    return v.type == ScalarType::Real ? R(-v.reals[0]) : I(-v.ints[0]);
}
ExprPtr normalize(const ExprPtr& e);
ExprPtr normalize_once(const ExprPtr& e) {
    std::vector<ExprPtr> args;
    for (const auto& a : e->args) args.push_back(normalize_once(a));
    ExprPtr n = with_args(*e, args);
    if (n->kind == ExprKind::Unary && n->op == Op::Neg) {
        const ExprPtr& a = n->args[0];
        if (a->kind == ExprKind::Constant && a->value->is_numeric()) return negate_literal(a);
        if (a->kind == ExprKind::Unary && a->op == Op::Neg) return a->args[0];
    }
    if (n->kind == ExprKind::Binary &&
        (n->op == Op::Mul || n->op == Op::Div || n->op == Op::ElemMul || n->op == Op::ElemDiv)) {
        const ExprPtr& l = n->args[0];
        if (l->kind == ExprKind::Unary && l->op == Op::Neg)
            return normalize_once(unary(Op::Neg, bin(n->op, l->args[0], n->args[1])));
        if (negative_literal(l))
            return normalize_once(unary(Op::Neg, bin(n->op, negate_literal(l), n->args[1])));
    }
    return n;
}
// A rewrite deep in the tree (a sign pulled out of a product) can enable one above it (a double
// negation), so apply the identities until nothing changes.
ExprPtr normalize(const ExprPtr& e) {
    ExprPtr current = e;
    for (int i = 0; i < 64; ++i) {
        ExprPtr next = normalize_once(current);
        if (same_expr(*next, *current)) return next;
        current = next;
    }
    return current;
}

struct Gen {
    std::mt19937 rng{7};
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }

    ExprPtr numeric(int depth) {
        if (depth == 0 || pick(4) == 0) {
            switch (pick(4)) {
            case 0: return var(pick(5));
            case 1: {  // no 0: `-0` and `0` are the same Integer, so its sign cannot round trip
                int k = pick(6) - 3;
                return I(k >= 0 ? k + 1 : k);
            }
            case 2: return R((pick(9) - 4) * 0.5);
            default: return var(pick(5));
            }
        }
        switch (pick(9)) {
        case 0: return unary(Op::Neg, numeric(depth - 1));
        case 1: {  // sequenced: argument evaluation order is unspecified (g++ and clang differ)
            ExprPtr c = boolean_expr(depth - 1);
            ExprPtr t = numeric(depth - 1);
            return if_expr({c, t, numeric(depth - 1)});
        }
        case 2: return fn(Builtin::Sin, {numeric(depth - 1)});
        default: {
            static const Op ops[] = {Op::Add, Op::Sub,     Op::Mul,     Op::Div,
                                     Op::Pow, Op::ElemAdd, Op::ElemSub, Op::ElemMul};
            Op op = ops[pick(8)];
            ExprPtr a = numeric(depth - 1);
            return bin(op, a, numeric(depth - 1));
        }
        }
    }
    ExprPtr boolean_expr(int depth) {
        if (depth == 0) return B(pick(2) == 0);
        switch (pick(4)) {
        case 0: return unary(Op::Not, boolean_expr(depth - 1));
        case 1:
        {
            Op op = pick(2) ? Op::And : Op::Or;
            ExprPtr a = boolean_expr(depth - 1);
            return bin(op, a, boolean_expr(depth - 1));
        }
        default: {
            static const Op rel[] = {Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne};
            Op op = rel[pick(6)];
            ExprPtr a = numeric(depth - 1);
            return bin(op, a, numeric(depth - 1));
        }
        }
    }
};

}  // namespace

TEST_CASE("printer round trip through the parser keeps the tree") {
    Gen gen;
    int checked = 0;
    for (int i = 0; i < 300; ++i) {
        ExprPtr e = i % 3 == 0 ? gen.boolean_expr(4) : gen.numeric(4);
        Run r;
        std::string text = r.text(e);
        CAPTURE(text);
        std::uint32_t file = r.sources.add("<expr>", text);
        ast::ExprPtr parsed = syntax::parse_expression(r.sources, file, r.diags);
        for (const auto& d : r.diags.all()) CAPTURE(d.message);
        REQUIRE(parsed);
        ExprPtr back = to_flat(*parsed);
        CAPTURE(r.text(back));
        CHECK(same_expr(*normalize(back), *normalize(e)));
        // printing is stable: the reparsed tree prints as the text it came from, up to the
        // identities normalize() applies
        CHECK(r.text(normalize(back)) == r.text(normalize(e)));
        ++checked;
    }
    CHECK(checked == 300);
}

TEST_CASE("print_function and print_statements") {
    Run r;
    lbrm::flat::Function f;
    f.name = "P.f";
    lbrm::flat::FunctionVar x, y, t;
    x.name = "x";
    x.role = lbrm::flat::FunctionVar::Role::Input;
    x.dims = {nullptr};
    y.name = "y";
    y.role = lbrm::flat::FunctionVar::Role::Output;
    t.name = "i";
    t.type = ScalarType::Integer;
    f.locals = {x, t, y};
    f.inputs = {0};
    f.outputs = {2};
    lbrm::flat::Statement init, loop, body;
    init.lhs = local(2);
    init.rhs = R(0);
    body.lhs = local(2);
    body.rhs = bin(Op::Add, local(2), index(local(0), {local(1)}));
    loop.kind = lbrm::flat::StatementKind::For;
    loop.iterator = 1;
    loop.rhs = range(I(1), nullptr, fn(Builtin::Size, {local(0), I(1)}));
    loop.body = {body};
    f.body = {init, loop};
    lbrm::flat::FlatModel m;
    m.functions = {f};
    std::ostringstream out;
    print_function(out, f, FlatNames(m, &f), 2);
    CHECK(out.str() == "  function P.f\n"
                       "    input Real x[:];\n"
                       "    output Real y;\n"
                       "  protected\n"
                       "    Integer i;\n"
                       "  algorithm\n"
                       "    y := 0.0;\n"
                       "    for i in 1:size(x, 1) loop\n"
                       "      y := y + x[i];\n"
                       "    end for;\n"
                       "  end P.f;\n");
}
