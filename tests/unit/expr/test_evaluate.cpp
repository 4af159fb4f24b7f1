#include "support.hpp"

using namespace lbrm::expr;
using namespace lbrm::expr::test;
using lbrm::flat::Builtin;
using lbrm::flat::Op;

TEST_CASE("integer arithmetic is exact; / gives Real; ^ gives Real") {
    Run r;
    CHECK(r.show(bin(Op::Add, I(2), I(3))) == "5");
    CHECK(r.show(bin(Op::Sub, I(2), I(3))) == "-1");
    CHECK(r.show(bin(Op::Mul, I(4), I(3))) == "12");
    CHECK(r.show(bin(Op::Div, I(7), I(2))) == "3.5");
    CHECK(r.show(bin(Op::Div, I(6), I(2))) == "3.0");
    CHECK(r.show(bin(Op::Pow, I(2), I(10))) == "1024.0");
    CHECK(r.show(bin(Op::Pow, I(2), I(-1))) == "0.5");
    CHECK(r.show(bin(Op::Add, I(1), R(0.5))) == "1.5");
    CHECK(r.show(unary(Op::Neg, I(5))) == "-5");
    CHECK(r.show(bin(Op::Mul, I(3037000500), I(3037000500))) == "error S221: integer overflow");
    CHECK(r.show(bin(Op::Add, I(INT64_MAX), I(1))) == "error S221: integer overflow");
    CHECK(r.show(unary(Op::Neg, I(INT64_MIN))) == "error S221: integer overflow");
}

TEST_CASE("division by zero and domain errors") {
    Run r;
    CHECK(r.show(bin(Op::Div, I(1), I(0))) == "error S222: division by zero");
    CHECK(r.show(bin(Op::Div, R(1), R(0))) == "error S222: division by zero");
    CHECK(r.show(fn(Builtin::Div, {I(1), I(0)})) == "error S222: division by zero in `div`");
    CHECK(r.show(fn(Builtin::Mod, {R(1), R(0)})) == "error S222: division by zero in `mod`");
    CHECK(r.show(fn(Builtin::Sqrt, {R(-1)})).starts_with("error S225"));
    CHECK(r.show(fn(Builtin::Log, {I(0)})).starts_with("error S225"));
    CHECK(r.show(fn(Builtin::Asin, {R(2)})).starts_with("error S225"));
    CHECK(r.show(bin(Op::Pow, R(-8), R(1.0 / 3))).starts_with("error S225"));
    CHECK(r.show(bin(Op::Pow, I(0), I(-1))).starts_with("error S222"));
    CHECK(r.show(fn(Builtin::Exp, {R(1000)})) == "error S225: result of `exp` is not finite");
}

TEST_CASE("div, mod, rem follow Modelica") {
    Run r;
    CHECK(r.show(fn(Builtin::Div, {I(7), I(2)})) == "3");
    CHECK(r.show(fn(Builtin::Div, {I(-7), I(2)})) == "-3");
    CHECK(r.show(fn(Builtin::Mod, {I(-7), I(2)})) == "1");
    CHECK(r.show(fn(Builtin::Mod, {I(7), I(-2)})) == "-1");
    CHECK(r.show(fn(Builtin::Rem, {I(-7), I(2)})) == "-1");
    CHECK(r.show(fn(Builtin::Mod, {R(5.5), R(2)})) == "1.5");
    CHECK(r.show(fn(Builtin::Mod, {R(-5.5), R(2)})) == "0.5");
    CHECK(r.show(fn(Builtin::Rem, {R(-5.5), R(2)})) == "-1.5");
    CHECK(r.show(fn(Builtin::Div, {R(-5.5), R(2)})) == "-2.0");
    CHECK(r.show(fn(Builtin::Integer, {R(-1.5)})) == "-2");
    CHECK(r.show(fn(Builtin::Ceil, {R(1.2)})) == "2.0");
    CHECK(r.show(fn(Builtin::Floor, {I(3)})) == "3.0");
    CHECK(r.show(fn(Builtin::Sign, {R(-0.3)})) == "-1");
    CHECK(r.show(fn(Builtin::Abs, {I(-4)})) == "4");
    CHECK(r.show(fn(Builtin::Min, {I(3), I(2)})) == "2");
    CHECK(r.show(fn(Builtin::Max, {I(3), R(2)})) == "3.0");
    CHECK(r.show(fn(Builtin::Max, {C(ints({4, 9, 2}))})) == "9");
    CHECK(r.show(fn(Builtin::Atan2, {R(1), R(1)})) == to_string(Value::real(std::atan2(1.0, 1.0))));
}

TEST_CASE("relations, logic, strings, enumerations, if") {
    Run r;
    r.ctx.ens = {{"E", {"a", "b", "c"}}};
    CHECK(r.show(bin(Op::Lt, I(1), R(1.5))) == "true");
    CHECK(r.show(bin(Op::Eq, S("ab"), S("ab"))) == "true");
    CHECK(r.show(bin(Op::Add, S("ab"), S("cd"))) == "\"abcd\"");
    CHECK(r.show(bin(Op::And, B(true), B(false))) == "false");
    CHECK(r.show(unary(Op::Not, B(false))) == "true");
    CHECK(r.show(bin(Op::Lt, enumeration(0, 1), enumeration(0, 3))) == "true");
    CHECK(r.show(bin(Op::Lt, C(ints({1, 2})), I(3))).starts_with("error S202: relation `<`"));
    CHECK(r.show(bin(Op::Add, B(true), I(1))).starts_with("error S201"));
    CHECK(r.show(if_expr({B(false), I(1), B(true), I(2), I(3)})) == "2");
    // short circuit: the right side is not evaluated
    CHECK(r.show(bin(Op::And, B(false), bin(Op::Gt, bin(Op::Div, I(1), I(0)), I(0)))) == "false");
    CHECK(r.show(fn(Builtin::IntegerOfEnum, {enumeration(0, 2)})) == "2");
    CHECK(r.show(fn(Builtin::StringOf, {enumeration(0, 3)})) == "\"c\"");
    CHECK(r.show(enumeration(0, 3)) == "E.c");
}

TEST_CASE("String() conversions") {
    Run r;
    CHECK(r.show(fn(Builtin::StringOf, {I(42)})) == "\"42\"");
    CHECK(r.show(fn(Builtin::StringOf, {R(1.0 / 3)})) == "\"0.333333\"");
    CHECK(r.show(fn(Builtin::StringOf, {R(1.0 / 3), nullptr, nullptr, I(3)})) == "\"0.333\"");
    CHECK(r.show(fn(Builtin::StringOf, {I(7), I(4), B(false)})) == "\"   7\"");
    CHECK(r.show(fn(Builtin::StringOf, {I(7), I(3)})) == "\"7  \"");
    CHECK(r.show(fn(Builtin::StringOf, {R(2.5), nullptr, nullptr, nullptr, S("6.2f")})) ==
          "\"  2.50\"");
    CHECK(r.show(fn(Builtin::StringOf, {B(true)})) == "\"true\"");
    CHECK(r.show(fn(Builtin::StringOf, {R(1), nullptr, nullptr, nullptr, S("%n")}))
              .starts_with("error S203"));
}

TEST_CASE("array arithmetic, broadcasting and matrix products") {
    Run r;
    auto v = C(ints({1, 2, 3}));
    auto w = C(reals({0.5, 1, 2}));
    auto m = C(ints({1, 2, 3, 4}, {2, 2}));
    CHECK(r.show(bin(Op::Add, v, w)) == "{1.5, 3.0, 5.0}");
    CHECK(r.show(bin(Op::Mul, I(2), v)) == "{2, 4, 6}");
    CHECK(r.show(bin(Op::Div, v, I(2))) == "{0.5, 1.0, 1.5}");
    CHECK(r.show(bin(Op::ElemMul, v, v)) == "{1, 4, 9}");
    CHECK(r.show(bin(Op::ElemAdd, v, I(1))) == "{2, 3, 4}");
    CHECK(r.show(bin(Op::ElemPow, v, I(2))) == "{1.0, 4.0, 9.0}");
    CHECK(r.show(bin(Op::Mul, v, v)) == "14");
    CHECK(r.show(bin(Op::Mul, m, C(ints({1, 1})))) == "{3, 7}");
    CHECK(r.show(bin(Op::Mul, C(ints({1, 1})), m)) == "{4, 6}");
    CHECK(r.show(bin(Op::Mul, m, m)) == "{{7, 10}, {15, 22}}");
    CHECK(r.show(bin(Op::Pow, m, I(2))) == "{{7, 10}, {15, 22}}");
    CHECK(r.show(bin(Op::Pow, m, I(0))) == "{{1, 0}, {0, 1}}");
    CHECK(r.show(bin(Op::Add, v, C(ints({1, 2})))) ==
          "error S224: array sizes differ: cannot add `Integer[3]` and `Integer[2]`");
    CHECK(r.show(bin(Op::Add, v, I(1))).starts_with("error S207"));
    CHECK(r.show(bin(Op::Mul, m, v)).starts_with("error S224"));
    CHECK(r.show(bin(Op::Div, I(1), v)).starts_with("error S207"));
    CHECK(r.show(unary(Op::Neg, v)) == "{-1, -2, -3}");
    CHECK(r.show(arr({I(1), R(2)})) == "{1.0, 2.0}");
    CHECK(r.show(arr({v, v})) == "{{1, 2, 3}, {1, 2, 3}}");
    CHECK(r.show(arr({v, C(ints({1}))})).starts_with("error S209"));
}

TEST_CASE("indexing and slicing") {
    Run r;
    auto m = C(ints({1, 2, 3, 4, 5, 6}, {2, 3}));
    CHECK(r.show(index(m, {I(2), I(3)})) == "6");
    CHECK(r.show(index(m, {I(2)})) == "{4, 5, 6}");
    CHECK(r.show(index(m, {colon(), I(2)})) == "{2, 5}");
    CHECK(r.show(index(m, {I(1), range(I(2), nullptr, I(3))})) == "{2, 3}");
    CHECK(r.show(index(m, {C(ints({2, 1})), colon()})) == "{{4, 5, 6}, {1, 2, 3}}");
    CHECK(r.show(index(m, {I(3), I(1)})) == "error S223: index 3 is out of bounds for size 2");
    CHECK(r.show(index(m, {I(1), I(0)})) == "error S223: index 0 is out of bounds for size 3");
    CHECK(r.show(index(m, {I(1), I(1), I(1)})).starts_with("error S208: too many subscripts"));
    CHECK(r.show(index(m, {R(1)})).starts_with("error S208"));
    // an element of an Array node whose other elements are not constant
    auto xs = arr({var(0), I(7), var(1)});
    CHECK(r.show(index(xs, {I(2)})) == "7");
}

TEST_CASE("ranges") {
    Run r;
    r.ctx.ens = {{"E", {"a", "b", "c"}}};
    CHECK(r.show(range(I(1), nullptr, I(4))) == "{1, 2, 3, 4}");
    CHECK(r.show(range(I(4), I(-2), I(1))) == "{4, 2}");
    CHECK(r.show(range(I(4), nullptr, I(1))) == "{}");
    CHECK(r.show(range(R(0), R(0.25), R(1))) == "{0.0, 0.25, 0.5, 0.75, 1.0}");
    CHECK(r.show(fn(Builtin::Size, {range(R(0), R(0.1), R(1))})) == "{11}");
    CHECK(r.show(range(enumeration(0, 2), nullptr, enumeration(0, 3))) == "{E.b, E.c}");
    CHECK(r.show(range(I(1), I(0), I(3))) == "error S214: range step is zero");
    EvalLimits small;
    small.max_array_elements = 100;
    CHECK(r.show(range(I(1), nullptr, I(1000)), small) ==
          "error S230: array of 1000 elements exceeds the array element limit (100)");
    CHECK(r.show(range(I(1), nullptr, I(INT64_MAX))).starts_with("error S230"));
}

TEST_CASE("reductions and comprehensions") {
    Run r;
    auto i0 = iterator(0), i1 = iterator(1);
    auto r13 = range(I(1), nullptr, I(3));
    CHECK(r.show(reduction(Builtin::Sum, i0, 0, {r13})) == "6");
    CHECK(r.show(reduction(Builtin::Product, bin(Op::Mul, I(2), i0), 0, {r13})) == "48");
    CHECK(r.show(reduction(Builtin::Min, bin(Op::Sub, I(2), i0), 0, {r13})) == "-1");
    CHECK(r.show(reduction(Builtin::Max, bin(Op::Sub, I(2), i0), 0, {r13})) == "1");
    CHECK(r.show(reduction(Builtin::ArrayCtor, bin(Op::Mul, i0, i0), 0, {r13})) == "{1, 4, 9}");
    // {i - 10 j for i in 1:3, j in 1:2} = {{i - 10 j for i in 1:3} for j in 1:2}
    auto body = bin(Op::Sub, i0, bin(Op::Mul, I(10), i1));
    CHECK(r.show(reduction(Builtin::ArrayCtor, body, 0, {r13, range(I(1), nullptr, I(2))})) ==
          "{{-9, -8, -7}, {-19, -18, -17}}");
    CHECK(r.show(reduction(Builtin::Sum, body, 0, {r13, range(I(1), nullptr, I(2))})) == "-78");
    CHECK(r.show(reduction(Builtin::Sum, i0, 0, {range(I(1), nullptr, I(0))})) == "0");
    // sum of vectors
    CHECK(r.show(reduction(Builtin::Sum, arr({i0, I(1)}), 0, {r13})) == "{6, 3}");
    // iterate over a vector of values
    CHECK(r.show(reduction(Builtin::Sum, i0, 0, {C(reals({0.5, 0.25}))})) == "0.75");
    // nested reductions with distinct slots
    auto inner = reduction(Builtin::Sum, bin(Op::Mul, i0, i1), 1, {r13});
    CHECK(r.show(reduction(Builtin::Sum, inner, 0, {r13})) == "36");
    EvalLimits small;
    small.max_loop_iterations = 5;
    CHECK(r.show(reduction(Builtin::Sum, i0, 0, {range(I(1), nullptr, I(10))}), small) ==
          "error S229: loop iteration limit (5) exceeded");
}

TEST_CASE("array builtins") {
    Run r;
    auto v = C(ints({1, 2, 3}));
    auto m = C(ints({1, 2, 3, 4, 5, 6}, {2, 3}));
    CHECK(r.show(fn(Builtin::Size, {m})) == "{2, 3}");
    CHECK(r.show(fn(Builtin::Size, {m, I(2)})) == "3");
    CHECK(r.show(fn(Builtin::Size, {m, I(3)})).starts_with("error S223"));
    CHECK(r.show(fn(Builtin::Size, {arr({var(0), var(1)})})) == "{2}");
    CHECK(r.show(fn(Builtin::Ndims, {m})) == "2");
    CHECK(r.show(fn(Builtin::Sum, {m})) == "21");
    CHECK(r.show(fn(Builtin::Product, {v})) == "6");
    CHECK(r.show(fn(Builtin::Transpose, {m})) == "{{1, 4}, {2, 5}, {3, 6}}");
    CHECK(r.show(fn(Builtin::Cross, {v, C(ints({0, 0, 1}))})) == "{2, -1, 0}");
    CHECK(r.show(fn(Builtin::Skew, {v})) == "{{0, -3, 2}, {3, 0, -1}, {-2, 1, 0}}");
    CHECK(r.show(fn(Builtin::Identity, {I(2)})) == "{{1, 0}, {0, 1}}");
    CHECK(r.show(fn(Builtin::Diagonal, {C(ints({1, 2}))})) == "{{1, 0}, {0, 2}}");
    CHECK(r.show(fn(Builtin::Zeros, {I(2)})) == "{0, 0}");
    CHECK(r.show(fn(Builtin::Ones, {I(1), I(2)})) == "{{1, 1}}");
    CHECK(r.show(fn(Builtin::Fill, {R(1.5), I(2)})) == "{1.5, 1.5}");
    CHECK(r.show(fn(Builtin::Fill, {v, I(2)})) == "{{1, 2, 3}, {1, 2, 3}}");
    CHECK(r.show(fn(Builtin::Linspace, {I(0), I(1), I(5)})) == "{0.0, 0.25, 0.5, 0.75, 1.0}");
    CHECK(r.show(fn(Builtin::Linspace, {I(0), I(1), I(1)})).starts_with("error S203"));
    CHECK(r.show(fn(Builtin::Cat, {I(1), v, C(ints({4}))})) == "{1, 2, 3, 4}");
    CHECK(r.show(fn(Builtin::Cat, {I(2), m, C(ints({7, 8}, {2, 1}))})) ==
          "{{1, 2, 3, 7}, {4, 5, 6, 8}}");
    CHECK(r.show(fn(Builtin::Cat, {I(1), m, C(ints({7, 8}, {1, 2}))})).starts_with("error S224"));
    CHECK(r.show(fn(Builtin::Vector, {C(ints({1, 2}, {2, 1}))})) == "{1, 2}");
    CHECK(r.show(fn(Builtin::Vector, {m})).starts_with("error S203"));
    CHECK(r.show(fn(Builtin::Matrix, {v})) == "{{1}, {2}, {3}}");
    CHECK(r.show(fn(Builtin::Scalar, {C(ints({5}, {1, 1}))})) == "5");
    CHECK(r.show(fn(Builtin::OuterProduct, {C(ints({1, 2})), C(ints({3, 4}))})) ==
          "{{3, 4}, {6, 8}}");
    CHECK(r.show(fn(Builtin::Symmetric, {C(ints({1, 2, 3, 4}, {2, 2}))})) == "{{1, 2}, {2, 4}}");
    CHECK(r.show(fn(Builtin::ArrayCtor, {I(1), I(2)})) == "{1, 2}");
    CHECK(r.show(fn(Builtin::Sin, {C(reals({0, 0}))})) == "{0.0, 0.0}");
    CHECK(r.show(fn(Builtin::Zeros, {I(100000), I(100000), I(100000)})).starts_with("error S230"));
    CHECK(r.show(fn(Builtin::Identity, {I(-1)})).starts_with("error S203"));
}

TEST_CASE("non-constant things") {
    Run r;
    CHECK(r.show(time_var()) == "error S220: `time` is not a compile-time constant");
    CHECK(r.show(fn(Builtin::Der, {var(0)})) == "error S220: `der` is not a compile-time constant");
    CHECK(r.show(fn(Builtin::Pre, {var(0)})).starts_with("error S220"));
    CHECK(r.show(fn(Builtin::NoEvent, {I(3)})) == "3");
    CHECK(r.show(fn(Builtin::Homotopy, {I(3), I(4)})) == "3");
    CHECK(r.show(fn(Builtin::Smooth, {I(1), I(4)})) == "4");
    r.ctx.values[0] = Value::real(2);
    CHECK(r.show(bin(Op::Mul, var(0), I(3))) == "6.0");
    // try_evaluate is silent
    std::size_t before = r.diags.all().size();
    CHECK(!try_evaluate(*fn(Builtin::Der, {var(0)}), r.ctx));
    CHECK(r.diags.all().size() == before);
    CHECK(!r.ctx.quiet());
}

TEST_CASE("assert and terminate at compile time") {
    Run r;
    CHECK(r.show(fn(Builtin::Assert, {B(true), S("m")})) == "true");
    CHECK(r.show(fn(Builtin::Assert, {B(false), S("too big")})) ==
          "error S226: assertion failed: too big");
    CHECK(r.show(fn(Builtin::Terminate, {S("done")})) == "error S227: terminate called: done");
}

TEST_CASE("is_constant_structure") {
    std::vector<lbrm::flat::Variable> vars(2);
    vars[0].variability = lbrm::flat::Variability::Parameter;
    vars[1].variability = lbrm::flat::Variability::Continuous;
    CHECK(is_constant_structure(*bin(Op::Gt, var(0), I(1)), vars));
    CHECK(!is_constant_structure(*bin(Op::Gt, var(1), I(1)), vars));
    CHECK(!is_constant_structure(*bin(Op::Gt, time_var(), I(1)), vars));
    CHECK(!is_constant_structure(*fn(Builtin::Initial, {}), vars));
}
