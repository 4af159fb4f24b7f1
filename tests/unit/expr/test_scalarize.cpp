#include "lang/expr/scalarize.hpp"
#include "support.hpp"

#include <functional>
#include <random>

using namespace lbrm::expr;
using namespace lbrm::expr::test;
using lbrm::flat::Builtin;
using lbrm::flat::ExprPtr;
using lbrm::flat::Op;

namespace {

// vars 0..2 = x, 3..5 = y, 6..14 = A (3x3 row-major), 15..23 = B
ExprPtr vec(int first, int n = 3) {
    std::vector<ExprPtr> xs;
    for (int i = 0; i < n; ++i) xs.push_back(var(first + i));
    return arr(xs);
}
ExprPtr mat(int first, int n = 3, int m = 3) {
    std::vector<ExprPtr> rows;
    for (int i = 0; i < n; ++i) rows.push_back(vec(first + i * m, m));
    return arr(rows);
}

// Checks that scalarizing `e` gives an Array (or scalar) of scalar expressions whose values equal
// the direct evaluation of `e`, for several random variable values.
void check_same(const ExprPtr& e, const char* what) {
    CAPTURE(what);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> dist(-2.0, 2.0);
    for (int round = 0; round < 4; ++round) {
        Run r;
        for (int i = 0; i < 30; ++i) r.ctx.values[i] = Value::real(dist(rng));
        auto direct = r.eval(e);
        REQUIRE(direct);
        ExprPtr s = scalarize(e, r.ctx, r.ctx, r.diags);
        for (const auto& d : r.diags.all()) CAPTURE(d.message);
        REQUIRE(s);
        CHECK(array_shape(*s) == direct->dims);
        auto elems = array_elements(s);
        REQUIRE(static_cast<std::int64_t>(elems.size()) ==
                std::max<std::int64_t>(1, direct->element_count()));
        for (std::size_t k = 0; k < elems.size(); ++k) {
            REQUIRE(elems[k]);
            CHECK(elems[k]->kind != lbrm::flat::ExprKind::Array);
            auto v = r.eval(elems[k]);
            REQUIRE(v);
            REQUIRE(v->is_scalar());
            CHECK(v->as_real() ==
                  doctest::Approx(direct->as_real(static_cast<std::int64_t>(k))).epsilon(1e-12));
        }
    }
}

}  // namespace

TEST_CASE("scalarized matrix and vector algebra equals direct evaluation") {
    auto x = vec(0), y = vec(3), A = mat(6), B = mat(15);
    check_same(bin(Op::Mul, A, x), "A * x");
    check_same(bin(Op::Mul, x, A), "x * A");
    check_same(bin(Op::Mul, x, y), "x * y");
    check_same(bin(Op::Mul, A, B), "A * B");
    check_same(bin(Op::Pow, A, I(3)), "A ^ 3");
    check_same(bin(Op::Pow, A, I(0)), "A ^ 0");
    check_same(bin(Op::Add, bin(Op::Mul, R(2), x), y), "2 * x + y");
    check_same(bin(Op::ElemDiv, bin(Op::ElemMul, x, y), I(3)), "x .* y ./ 3");
    check_same(bin(Op::ElemPow, x, I(2)), "x .^ 2");
    check_same(bin(Op::ElemAdd, A, R(1)), "A .+ 1");
    check_same(bin(Op::Div, A, var(20)), "A / b");
    check_same(unary(Op::Neg, A), "-A");
    check_same(fn(Builtin::Transpose, {A}), "transpose(A)");
    check_same(bin(Op::Mul, fn(Builtin::Transpose, {A}), x), "transpose(A) * x");
    check_same(fn(Builtin::Cross, {x, y}), "cross(x, y)");
    check_same(bin(Op::Mul, fn(Builtin::Skew, {x}), y), "skew(x) * y");
    check_same(fn(Builtin::OuterProduct, {x, y}), "outerProduct(x, y)");
    check_same(fn(Builtin::Symmetric, {A}), "symmetric(A)");
    check_same(fn(Builtin::Sum, {A}), "sum(A)");
    check_same(fn(Builtin::Product, {x}), "product(x)");
    check_same(fn(Builtin::Min, {x}), "min(x)");
    check_same(fn(Builtin::Max, {A}), "max(A)");
    check_same(fn(Builtin::Abs, {x}), "abs(x)");
    check_same(fn(Builtin::Sin, {A}), "sin(A)");
}

TEST_CASE("scalarized constructors, slicing and reductions") {
    auto x = vec(0), y = vec(3), A = mat(6);
    check_same(if_expr({bin(Op::Gt, var(0), R(0)), x, y}), "if x1 > 0 then x else y");
    check_same(index(A, {I(2), colon()}), "A[2, :]");
    check_same(index(A, {colon(), C(ints({1, 3}))}), "A[:, {1, 3}]");
    check_same(index(A, {range(I(2), nullptr, I(3)), I(1)}), "A[2:3, 1]");
    check_same(index(A, {I(3)}), "A[3]");
    check_same(fn(Builtin::Cat, {I(1), x, y}), "cat(1, x, y)");
    check_same(fn(Builtin::Cat, {I(2), A, fn(Builtin::Matrix, {x})}), "cat(2, A, matrix(x))");
    check_same(fn(Builtin::Cat, {I(1), A, arr({y})}), "cat(1, A, {y})");
    check_same(fn(Builtin::Diagonal, {x}), "diagonal(x)");
    check_same(fn(Builtin::Fill, {var(1), I(2), I(2)}), "fill(x2, 2, 2)");
    check_same(fn(Builtin::Linspace, {var(0), var(1), I(4)}), "linspace(x1, x2, 4)");
    check_same(fn(Builtin::Vector, {fn(Builtin::Matrix, {x})}), "vector(matrix(x))");
    check_same(bin(Op::Mul, fn(Builtin::Identity, {I(3)}), x), "identity(3) * x");
    check_same(bin(Op::Add, fn(Builtin::Zeros, {I(3)}), x), "zeros(3) + x");
    check_same(bin(Op::Mul, fn(Builtin::Ones, {I(2), I(3)}), x), "ones(2, 3) * x");
    check_same(bin(Op::Mul, fn(Builtin::Size, {A, I(1)}), x), "size(A, 1) * x");
    check_same(fn(Builtin::Scalar, {arr({arr({var(2)})})}), "scalar({{x3}})");
    auto i0 = iterator(0), i1 = iterator(1);
    check_same(reduction(Builtin::ArrayCtor, bin(Op::Mul, index(x, {i0}), i0), 0,
                         {range(I(1), nullptr, I(3))}),
               "{x[i] * i for i in 1:3}");
    check_same(reduction(Builtin::Sum, bin(Op::Mul, index(x, {i0}), index(y, {i0})), 0,
                         {range(I(1), nullptr, I(3))}),
               "sum(x[i] * y[i] for i in 1:3)");
    check_same(reduction(Builtin::ArrayCtor, index(A, {i1, i0}), 0,
                         {range(I(1), nullptr, I(3)), range(I(1), nullptr, I(2))}),
               "{A[j, i] for i in 1:3, j in 1:2}");
    check_same(reduction(Builtin::Max, index(x, {i0}), 0, {range(I(1), nullptr, I(3))}),
               "max(x[i] for i in 1:3)");
    check_same(reduction(Builtin::Sum, bin(Op::Mul, i0, i0), 0, {x}), "sum(v * v for v in x)");
    check_same(arr({x, y}), "{x, y}");
    check_same(fn(Builtin::ArrayCtor, {x, y}), "array(x, y)");
    check_same(range(I(1), nullptr, I(4)), "1:4");
}

TEST_CASE("scalarization keeps parameters symbolic and folds literal subtrees") {
    Run r;
    r.ctx.values[0] = Value::real(3);
    ExprPtr s = scalarize(bin(Op::Mul, I(2), I(3)), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(r.text(s) == "6");
    s = scalarize(bin(Op::Mul, var(0), vec(1, 2)), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(r.text(s) == "{a * b, a * c}");
    s = scalarize(bin(Op::Mul, vec(0, 2), vec(2, 2)), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(r.text(s) == "a * c + b * d");
    s = scalarize(fn(Builtin::Der, {vec(0, 2)}), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(r.text(s) == "{der(a), der(b)}");
    // subscripts may be parameter expressions: they are evaluated
    s = scalarize(index(vec(1, 3), {bin(Op::Sub, fn(Builtin::Integer, {var(0)}), I(1))}), r.ctx,
                  r.ctx, r.diags);
    REQUIRE(s);
    CHECK(r.text(s) == "c");
}

TEST_CASE("scalarization errors") {
    Run r;
    auto x = vec(0), y2 = vec(3, 2);
    CHECK(!scalarize(bin(Op::Add, x, y2), r.ctx, r.ctx, r.diags));
    CHECK(r.diags.all().back().message == "type mismatch: cannot add `Real[3]` and `Real[2]`");
    CHECK(!scalarize(index(x, {I(4)}), r.ctx, r.ctx, r.diags));
    CHECK(r.diags.all().back().code == "S223");
    CHECK(!scalarize(index(x, {fn(Builtin::Integer, {var(9)})}), r.ctx, r.ctx, r.diags));
    CHECK(r.diags.all().back().code == "S241");
    ScalarizeLimits lim;
    lim.max_elements = 10;
    CHECK(!scalarize(fn(Builtin::Fill, {var(0), I(4), I(4)}), r.ctx, r.ctx, r.diags, lim));
    CHECK(r.diags.all().back().code == "S230");
}

TEST_CASE("array-valued function calls stay calls; elements become Index nodes") {
    Run r;
    for (int i = 0; i < 6; ++i) r.ctx.values[i] = Value::real(i + 1);
    lbrm::flat::Function f;
    f.name = "twice";
    lbrm::flat::FunctionVar v, w;
    v.name = "v";
    v.role = lbrm::flat::FunctionVar::Role::Input;
    v.dims = {nullptr};
    w.name = "w";
    w.role = lbrm::flat::FunctionVar::Role::Output;
    w.dims = {fn(Builtin::Size, {local(0), I(1)})};
    f.locals = {v, w};
    f.inputs = {0};
    f.outputs = {1};
    lbrm::flat::Statement s;
    s.kind = lbrm::flat::StatementKind::Assign;
    s.lhs = local(1);
    s.rhs = bin(Op::Mul, I(2), local(0));
    f.body = {s};
    r.ctx.fns.push_back(f);
    auto c = call_user(0, {bin(Op::Add, vec(0), vec(3))});
    ExprPtr top = scalarize(c, r.ctx, r.ctx, r.diags);
    REQUIRE(top);
    CHECK(r.text(top) == "twice({a + d, b + e, c + f})");
    ExprPtr sum = scalarize(bin(Op::Add, c, vec(0)), r.ctx, r.ctx, r.diags);
    REQUIRE(sum);
    CHECK(r.text(sum) ==
          "{twice({a + d, b + e, c + f})[1] + a, twice({a + d, b + e, c + f})[2] + b, "
          "twice({a + d, b + e, c + f})[3] + c}");
    auto elems = array_elements(sum);
    CHECK(to_string(*r.eval(elems[2])) == "21.0");
    // equations: expanded sides pair up; a call side stays whole
    auto eqs = split_equation(vec(0), top, {}, r.ctx, r.diags);
    REQUIRE(eqs);
    REQUIRE(eqs->size() == 1);
    CHECK((*eqs)[0].size == 3);
    eqs = split_equation(vec(0), vec(3), {}, r.ctx, r.diags);
    REQUIRE(eqs);
    CHECK(eqs->size() == 3);
    CHECK(r.text((*eqs)[1].lhs) == "b");
    CHECK(r.text((*eqs)[1].rhs) == "e");
    CHECK(!split_equation(vec(0), vec(3, 2), {}, r.ctx, r.diags));
    CHECK(r.diags.all().back().message == "array equation sizes differ: `Real[3]` = `Real[2]`");
    CHECK(r.diags.all().back().code == "S240");
}

TEST_CASE("scalarization stays linear on long vectors") {
    Run r;
    const int n = 20000;
    std::vector<ExprPtr> xs, ys;
    for (int i = 0; i < n; ++i) {
        xs.push_back(var(i));
        ys.push_back(var(n + i));
    }
    auto x = arr(xs), y = arr(ys);
    ExprPtr s = scalarize(bin(Op::Add, x, bin(Op::Mul, R(2), y)), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(array_shape(*s) == std::vector<std::int64_t>{n});
    // sum(x[i] * y[i] for i in 1:n) picks elements without expanding x and y each time
    auto i0 = iterator(0);
    s = scalarize(reduction(Builtin::Sum, bin(Op::Mul, index(x, {i0}), index(y, {i0})), 0,
                            {range(I(1), nullptr, I(n))}),
                  r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    CHECK(array_shape(*s).empty());
}

TEST_CASE("long sums are trees of bounded depth") {
    Run r;
    std::vector<ExprPtr> xs;
    for (int i = 0; i < 100000; ++i) xs.push_back(var(i % 26));
    ExprPtr s = scalarize(fn(Builtin::Sum, {arr(xs)}), r.ctx, r.ctx, r.diags);
    REQUIRE(s);
    std::function<int(const lbrm::flat::Expr&)> depth = [&](const lbrm::flat::Expr& e) {
        int d = 0;
        for (const auto& a : e.args) d = std::max(d, a ? depth(*a) : 0);
        return d + 1;
    };
    CHECK(depth(*s) < 100);
    // short sums read as written
    CHECK(r.text(scalarize(fn(Builtin::Sum, {vec(0, 4)}), r.ctx, r.ctx, r.diags)) ==
          "a + b + c + d");
}
