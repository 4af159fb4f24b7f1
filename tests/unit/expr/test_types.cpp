#include "support.hpp"

using namespace lbrm::expr;
using namespace lbrm::expr::test;
using lbrm::flat::Builtin;
using lbrm::flat::ExprPtr;
using lbrm::flat::Op;

namespace {

// vars: 0 = Real, 1 = Integer, 2 = Boolean, 3 = String, 4 = E (enumeration 0)
Run typed() {
    Run r;
    r.ctx.types[0] = ExprType::real();
    r.ctx.types[1] = ExprType::integer();
    r.ctx.types[2] = ExprType::boolean();
    r.ctx.types[3] = ExprType::string();
    r.ctx.types[4] = ExprType::enumeration(0);
    r.ctx.ens = {{"E", {"a", "b"}}};
    return r;
}
ExprPtr vr(int n) {
    std::vector<ExprPtr> xs;
    for (int i = 0; i < n; ++i) xs.push_back(var(0));
    return arr(xs);
}
ExprPtr mr(int n, int m) {
    std::vector<ExprPtr> rows;
    for (int i = 0; i < n; ++i) rows.push_back(vr(m));
    return arr(rows);
}

}  // namespace

TEST_CASE("types of arithmetic: promotion, strings, booleans") {
    Run r = typed();
    CHECK(r.type(bin(Op::Add, var(1), var(1))) == "Integer");
    CHECK(r.type(bin(Op::Add, var(1), var(0))) == "Real");
    CHECK(r.type(bin(Op::Div, var(1), var(1))) == "Real");
    CHECK(r.type(bin(Op::Pow, var(1), var(1))) == "Real");
    CHECK(r.type(bin(Op::Add, var(3), var(3))) == "String");
    CHECK(r.type(bin(Op::Sub, var(3), var(3))) ==
          "error S201: type mismatch: cannot subtract `String` and `String`");
    CHECK(r.type(bin(Op::Add, var(2), var(0))) ==
          "error S201: type mismatch: cannot add `Boolean` and `Real`");
    CHECK(r.type(bin(Op::And, var(2), var(2))) == "Boolean");
    CHECK(r.type(bin(Op::And, var(2), var(0))) ==
          "error S201: `and` needs Boolean operands, got `Boolean` and `Real`");
    CHECK(r.type(unary(Op::Not, var(0))) ==
          "error S201: `not` needs a Boolean operand, got `Real`");
    CHECK(r.type(unary(Op::Neg, var(2))).starts_with("error S201"));
    CHECK(r.type(unary(Op::Neg, var(1))) == "Integer");
    CHECK(r.type(time_var()) == "Real");
}

TEST_CASE("types of relations") {
    Run r = typed();
    CHECK(r.type(bin(Op::Lt, var(0), var(1))) == "Boolean");
    CHECK(r.type(bin(Op::Eq, var(3), var(3))) == "Boolean");
    CHECK(r.type(bin(Op::Lt, var(4), enumeration(0, 2))) == "Boolean");
    CHECK(r.type(bin(Op::Lt, vr(2), var(0))) ==
          "error S202: relation `<` needs scalar operands, got `Real[2]`");
    CHECK(r.type(bin(Op::Lt, var(0), var(3))).starts_with("error S201"));
}

TEST_CASE("types of array arithmetic") {
    Run r = typed();
    CHECK(r.type(bin(Op::Add, vr(3), vr(3))) == "Real[3]");
    CHECK(r.type(bin(Op::Add, vr(3), vr(2))) ==
          "error S207: type mismatch: cannot add `Real[3]` and `Real[2]`");
    CHECK(r.type(bin(Op::Add, vr(3), var(0))) ==
          "error S207: type mismatch: cannot add `Real[3]` and `Real`");
    CHECK(r.type(bin(Op::ElemAdd, vr(3), var(0))) == "Real[3]");
    CHECK(r.type(bin(Op::ElemMul, vr(3), vr(3))) == "Real[3]");
    CHECK(r.type(bin(Op::ElemMul, vr(3), vr(2))).starts_with("error S207"));
    CHECK(r.type(bin(Op::Mul, var(1), vr(3))) == "Real[3]");
    CHECK(r.type(bin(Op::Mul, vr(3), vr(3))) == "Real");
    CHECK(r.type(bin(Op::Mul, mr(2, 3), vr(3))) == "Real[2]");
    CHECK(r.type(bin(Op::Mul, vr(2), mr(2, 3))) == "Real[3]");
    CHECK(r.type(bin(Op::Mul, mr(2, 3), mr(3, 4))) == "Real[2, 4]");
    CHECK(r.type(bin(Op::Mul, mr(2, 3), mr(2, 3))) ==
          "error S207: type mismatch: cannot multiply `Real[2, 3]` and `Real[2, 3]`");
    CHECK(r.type(bin(Op::Div, mr(2, 3), var(1))) == "Real[2, 3]");
    CHECK(r.type(bin(Op::Div, var(1), vr(2))).starts_with("error S207"));
    CHECK(r.type(bin(Op::Pow, mr(2, 2), I(2))) == "Real[2, 2]");
    CHECK(r.type(bin(Op::Pow, mr(2, 3), I(2))).starts_with("error S207"));
    CHECK(r.type(bin(Op::Pow, mr(2, 2), R(2))).starts_with("error S207"));
    CHECK(r.type(unary(Op::Neg, mr(2, 2))) == "Real[2, 2]");
}

TEST_CASE("types of if-expressions, arrays, ranges, subscripts") {
    Run r = typed();
    CHECK(r.type(if_expr({var(2), var(1), var(0)})) == "Real");
    CHECK(r.type(if_expr({var(2), vr(2), vr(2)})) == "Real[2]");
    CHECK(r.type(if_expr({var(2), vr(2), vr(3)})) ==
          "error S205: if-expression branches have different types: `Real[2]` and `Real[3]`");
    CHECK(r.type(if_expr({var(0), I(1), I(2)})) ==
          "error S206: if-expression condition must be a Boolean scalar, got `Real`");
    CHECK(r.type(if_expr({var(2), var(3), I(2)})).starts_with("error S205"));
    CHECK(r.type(arr({var(1), var(0)})) == "Real[2]");
    CHECK(r.type(arr({var(1), var(3)})).starts_with("error S209"));
    CHECK(r.type(arr({vr(2), vr(3)})).starts_with("error S209"));
    CHECK(r.type(range(I(1), nullptr, I(5))) == "Integer[5]");
    CHECK(r.type(range(I(1), nullptr, var(1))) == "Integer[:]");
    CHECK(r.type(range(R(0), R(0.5), I(2))) == "Real[5]");
    CHECK(r.type(range(enumeration(0, 1), nullptr, enumeration(0, 2))) == "E[2]");
    CHECK(r.type(index(mr(2, 3), {I(1)})) == "Real[3]");
    CHECK(r.type(index(mr(2, 3), {colon(), I(1)})) == "Real[2]");
    CHECK(r.type(index(mr(2, 3), {range(I(1), nullptr, I(2)), C(ints({1, 3}))})) == "Real[2, 2]");
    CHECK(r.type(index(mr(2, 3), {I(3)})) == "error S223: index 3 is out of bounds for size 2");
    CHECK(r.type(index(vr(2), {var(0)})).starts_with("error S208: subscript must be"));
    CHECK(r.type(index(vr(2), {I(1), I(1)})) == "error S208: too many subscripts: 2 for `Real[2]`");
    CHECK(r.type(reduction(Builtin::ArrayCtor, vr(2), 0, {range(I(1), nullptr, I(3))})) ==
          "Real[3, 2]");
    CHECK(r.type(reduction(Builtin::Sum, iterator(0), 0, {range(I(1), nullptr, I(3))})) ==
          "Integer");
    CHECK(r.type(reduction(Builtin::ArrayCtor, iterator(0), 0,
                           {range(I(1), nullptr, I(3)), range(I(1), nullptr, I(2))})) ==
          "Integer[2, 3]");
    CHECK(r.type(reduction(Builtin::Max, vr(2), 0, {range(I(1), nullptr, I(3))}))
              .starts_with("error S203"));
}

TEST_CASE("types of builtins") {
    Run r = typed();
    auto x = var(0), n = var(1), b = var(2), s = var(3), e = var(4);
    CHECK(r.type(fn(Builtin::Der, {x})) == "Real");
    CHECK(r.type(fn(Builtin::Der, {vr(3)})) == "Real[3]");
    CHECK(r.type(fn(Builtin::Der, {n})) ==
          "error S203: `der` needs a Real argument, got `Integer`");
    CHECK(r.type(fn(Builtin::Pre, {n})) == "Integer");
    CHECK(r.type(fn(Builtin::Edge, {b})) == "Boolean");
    CHECK(r.type(fn(Builtin::Edge, {x})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Change, {n})) == "Boolean");
    CHECK(r.type(fn(Builtin::Initial, {})) == "Boolean");
    CHECK(r.type(fn(Builtin::Initial, {x})) == "error S204: `initial` takes 0 arguments, got 1");
    CHECK(r.type(fn(Builtin::Sample, {I(0), R(0.1)})) == "Boolean");
    CHECK(r.type(fn(Builtin::Smooth, {I(1), x})) == "Real");
    CHECK(r.type(fn(Builtin::NoEvent, {vr(2)})) == "Real[2]");
    CHECK(r.type(fn(Builtin::Reinit, {x, I(0)})) == "no value");
    CHECK(r.type(fn(Builtin::Homotopy, {x, n})) == "Real");
    CHECK(r.type(fn(Builtin::Delay, {x, R(0.1)})) == "Real");
    CHECK(r.type(fn(Builtin::Sin, {n})) == "Real");
    CHECK(r.type(fn(Builtin::Sqrt, {s})) ==
          "error S203: `sqrt` needs a numeric argument, got `String`");
    CHECK(r.type(fn(Builtin::Atan2, {x, n})) == "Real");
    CHECK(r.type(fn(Builtin::Abs, {n})) == "Integer");
    CHECK(r.type(fn(Builtin::Sign, {x})) == "Integer");
    CHECK(r.type(fn(Builtin::Min, {n, n})) == "Integer");
    CHECK(r.type(fn(Builtin::Min, {n, x})) == "Real");
    CHECK(r.type(fn(Builtin::Max, {vr(3)})) == "Real");
    CHECK(r.type(fn(Builtin::Max, {x})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Mod, {n, n})) == "Integer");
    CHECK(r.type(fn(Builtin::Div, {x, n})) == "Real");
    CHECK(r.type(fn(Builtin::Ceil, {n})) == "Real");
    CHECK(r.type(fn(Builtin::Integer, {x})) == "Integer");
    CHECK(r.type(fn(Builtin::IntegerOfEnum, {e})) == "Integer");
    CHECK(r.type(fn(Builtin::IntegerOfEnum, {x})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::StringOf, {x, nullptr, nullptr, I(3)})) == "String");
    CHECK(r.type(fn(Builtin::StringOf, {n, nullptr, nullptr, I(3)})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::StringOf, {e})) == "String");
    CHECK(r.type(fn(Builtin::Size, {mr(2, 3)})) == "Integer[2]");
    CHECK(r.type(fn(Builtin::Size, {mr(2, 3), I(2)})) == "Integer");
    CHECK(r.type(fn(Builtin::Size, {mr(2, 3), I(3)})).starts_with("error S223"));
    CHECK(r.type(fn(Builtin::Ndims, {mr(2, 3)})) == "Integer");
    CHECK(r.type(fn(Builtin::Sum, {mr(2, 3)})) == "Real");
    CHECK(r.type(fn(Builtin::Sum, {x})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Transpose, {mr(2, 3)})) == "Real[3, 2]");
    CHECK(r.type(fn(Builtin::Cross, {vr(3), vr(3)})) == "Real[3]");
    CHECK(r.type(fn(Builtin::Cross, {vr(3), vr(2)})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Skew, {vr(3)})) == "Real[3, 3]");
    CHECK(r.type(fn(Builtin::Identity, {I(3)})) == "Integer[3, 3]");
    CHECK(r.type(fn(Builtin::Diagonal, {vr(2)})) == "Real[2, 2]");
    CHECK(r.type(fn(Builtin::Zeros, {I(2), I(3)})) == "Integer[2, 3]");
    CHECK(r.type(fn(Builtin::Ones, {n})) == "Integer[:]");
    CHECK(r.type(fn(Builtin::Fill, {x, I(2)})) == "Real[2]");
    CHECK(r.type(fn(Builtin::Fill, {vr(3), I(2)})) == "Real[2, 3]");
    CHECK(r.type(fn(Builtin::Fill, {x, x})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Linspace, {I(0), I(1), I(5)})) == "Real[5]");
    CHECK(r.type(fn(Builtin::Cat, {I(1), vr(2), vr(3)})) == "Real[5]");
    CHECK(r.type(fn(Builtin::Cat, {I(2), mr(2, 3), mr(2, 1)})) == "Real[2, 4]");
    CHECK(r.type(fn(Builtin::Cat, {I(1), mr(2, 3), mr(2, 1)})).starts_with("error S207"));
    CHECK(r.type(fn(Builtin::Vector, {mr(3, 1)})) == "Real[3]");
    CHECK(r.type(fn(Builtin::Vector, {mr(3, 2)})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Matrix, {vr(3)})) == "Real[3, 1]");
    CHECK(r.type(fn(Builtin::Scalar, {mr(1, 1)})) == "Real");
    CHECK(r.type(fn(Builtin::OuterProduct, {vr(2), vr(3)})) == "Real[2, 3]");
    CHECK(r.type(fn(Builtin::Symmetric, {mr(2, 2)})) == "Real[2, 2]");
    CHECK(r.type(fn(Builtin::Symmetric, {mr(2, 3)})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::ArrayCtor, {x, n})) == "Real[2]");
    CHECK(r.type(fn(Builtin::Assert, {b, S("m")})) == "no value");
    CHECK(r.type(fn(Builtin::Assert, {x, S("m")})).starts_with("error S203"));
    CHECK(r.type(fn(Builtin::Terminate, {S("m")})) == "no value");
    CHECK(r.type(bin(Op::Add, fn(Builtin::Terminate, {S("m")}), I(1))).starts_with("error S201"));
}

TEST_CASE("assignable and type text") {
    CHECK(assignable(ExprType::integer(), ExprType::real()));
    CHECK(!assignable(ExprType::real(), ExprType::integer()));
    CHECK(assignable(ExprType::real({3}), ExprType::real({-1})));
    CHECK(!assignable(ExprType::real({3}), ExprType::real({2})));
    CHECK(!assignable(ExprType::enumeration(0), ExprType::enumeration(1)));
    CHECK(to_string(ExprType::real({2, -1})) == "Real[2, :]");
}
