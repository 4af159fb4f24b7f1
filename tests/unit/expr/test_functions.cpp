#include "support.hpp"

using namespace lbrm::expr;
using namespace lbrm::expr::test;
using lbrm::flat::Builtin;
using lbrm::flat::Function;
using lbrm::flat::FunctionVar;
using lbrm::flat::Op;
using lbrm::flat::ScalarType;
using lbrm::flat::Statement;
using lbrm::flat::StatementKind;

namespace {

FunctionVar input(std::string name, ScalarType t = ScalarType::Real,
                  std::vector<lbrm::flat::ExprPtr> dims = {}, lbrm::flat::ExprPtr def = nullptr) {
    FunctionVar v;
    v.name = std::move(name);
    v.type = t;
    v.role = FunctionVar::Role::Input;
    v.dims = std::move(dims);
    v.default_value = std::move(def);
    return v;
}
FunctionVar output(std::string name, ScalarType t = ScalarType::Real,
                   std::vector<lbrm::flat::ExprPtr> dims = {}) {
    FunctionVar v = input(std::move(name), t, std::move(dims));
    v.role = FunctionVar::Role::Output;
    return v;
}
FunctionVar protected_var(std::string name, ScalarType t = ScalarType::Real,
                          std::vector<lbrm::flat::ExprPtr> dims = {}) {
    FunctionVar v = input(std::move(name), t, std::move(dims));
    v.role = FunctionVar::Role::Protected;
    return v;
}

Function make(std::string name, std::vector<FunctionVar> locals, std::vector<Statement> body) {
    Function f;
    f.name = std::move(name);
    f.locals = std::move(locals);
    for (std::size_t i = 0; i < f.locals.size(); ++i) {
        auto slot = static_cast<std::int32_t>(i);
        if (f.locals[i].role == FunctionVar::Role::Input) f.inputs.push_back(slot);
        if (f.locals[i].role == FunctionVar::Role::Output) f.outputs.push_back(slot);
    }
    f.body = std::move(body);
    return f;
}

Statement assign(lbrm::flat::ExprPtr lhs, lbrm::flat::ExprPtr rhs) {
    Statement s;
    s.kind = StatementKind::Assign;
    s.lhs = std::move(lhs);
    s.rhs = std::move(rhs);
    return s;
}
Statement if_stmt(lbrm::flat::ExprPtr c, std::vector<Statement> then_body,
                  std::vector<Statement> else_body) {
    Statement s;
    s.kind = StatementKind::If;
    s.branches.push_back({std::move(c), std::move(then_body)});
    s.branches.push_back({nullptr, std::move(else_body)});
    return s;
}
Statement for_stmt(std::int32_t slot, lbrm::flat::ExprPtr range_expr, std::vector<Statement> body) {
    Statement s;
    s.kind = StatementKind::For;
    s.iterator = slot;
    s.rhs = std::move(range_expr);
    s.body = std::move(body);
    return s;
}
Statement while_stmt(lbrm::flat::ExprPtr c, std::vector<Statement> body) {
    Statement s;
    s.kind = StatementKind::While;
    s.rhs = std::move(c);
    s.body = std::move(body);
    return s;
}
Statement simple(StatementKind k) {
    Statement s;
    s.kind = k;
    return s;
}

// function fact: input Integer n; output Integer y; if n <= 1 then y := 1 else y := n*fact(n-1)
Function factorial() {
    return make("fact", {input("n", ScalarType::Integer), output("y", ScalarType::Integer)},
                {if_stmt(bin(Op::Le, local(0), I(1)), {assign(local(1), I(1))},
                         {assign(local(1), bin(Op::Mul, local(0),
                                               call_user(0, {bin(Op::Sub, local(0), I(1))})))})});
}

}  // namespace

TEST_CASE("recursive function and the call depth limit") {
    Run r;
    r.ctx.fns.push_back(factorial());
    CHECK(r.show(call_user(0, {I(10)})) == "3628800");
    CHECK(r.show(call_user(0, {I(21)})) == "error S221: integer overflow");
    // function down: input Integer n; output Integer y; if n <= 0 then y := 0 else
    //   y := down(n - 1) + 1
    r.ctx.fns.push_back(
        make("down", {input("n", ScalarType::Integer), output("y", ScalarType::Integer)},
             {if_stmt(bin(Op::Le, local(0), I(0)), {assign(local(1), I(0))},
                      {assign(local(1), bin(Op::Add, call_user(1, {bin(Op::Sub, local(0), I(1))}),
                                            I(1)))})}));
    EvalLimits lim;
    lim.max_call_depth = 50;
    CHECK(r.show(call_user(1, {I(49)}), lim) == "49");
    CHECK(r.show(call_user(1, {I(50)}), lim) ==
          "error S228: function call depth limit (50) exceeded calling `down`");
    // the default limit stops an unbounded recursion without a stack overflow
    Function loop =
        make("loop", {input("n", ScalarType::Integer), output("y", ScalarType::Integer)},
             {assign(local(1), call_user(2, {bin(Op::Add, local(0), I(1))}))});
    r.ctx.fns.push_back(loop);
    CHECK(r.show(call_user(2, {I(0)})).starts_with("error S228"));
    auto outs = call_function(0, {Value::integer(5)}, r.ctx, r.diags, {});
    REQUIRE(outs);
    CHECK(to_string((*outs)[0]) == "120");
}

TEST_CASE("defaults for missing inputs, evaluated in order") {
    Run r;
    // function f: input Real x; input Real y = x + 1; output Real z = x * y;
    FunctionVar z = output("z");
    z.default_value = bin(Op::Mul, local(0), local(1));
    r.ctx.fns.push_back(make(
        "f", {input("x"), input("y", ScalarType::Real, {}, bin(Op::Add, local(0), I(1))), z}, {}));
    CHECK(r.show(call_user(0, {R(2)})) == "6.0");
    CHECK(r.show(call_user(0, {R(2), nullptr})) == "6.0");
    CHECK(r.show(call_user(0, {R(2), R(5)})) == "10.0");
    CHECK(r.show(call_user(0, {I(2), I(5)})) == "10.0");  // Integer arguments become Real
    CHECK(r.show(call_user(0, {})) ==
          "error S211: missing argument `x` of `f`, which has no default");
    CHECK(r.show(call_user(0, {R(1), R(2), R(3)})).starts_with("error S204"));
    CHECK(r.show(call_user(0, {S("a")})).starts_with("error S210"));
}

TEST_CASE("multiple outputs, tuple assignment, return") {
    Run r;
    // function sp: input Real a, b; output Real s, p; s := a + b; p := a * b; return; p := 0
    r.ctx.fns.push_back(make("sp", {input("a"), input("b"), output("s"), output("p")},
                             {assign(local(2), bin(Op::Add, local(0), local(1))),
                              assign(local(3), bin(Op::Mul, local(0), local(1))),
                              simple(StatementKind::Return), assign(local(3), R(0))}));
    auto outs = call_function(0, {Value::real(2), Value::real(3)}, r.ctx, r.diags, {});
    REQUIRE(outs);
    REQUIRE(outs->size() == 2);
    CHECK(to_string((*outs)[0]) == "5.0");
    CHECK(to_string((*outs)[1]) == "6.0");
    CHECK(r.show(call_user(0, {R(2), R(3)})) == "5.0");  // first output in an expression
    // function g: input Real a; output Real q; protected Real s, p; (s, p) := sp(a, a); q := p - s
    r.ctx.fns.push_back(
        make("g", {input("a"), output("q"), protected_var("s"), protected_var("p")},
             {assign(tuple({local(2), local(3)}), call_user(0, {local(0), local(0)})),
              assign(local(1), bin(Op::Sub, local(3), local(2)))}));
    CHECK(r.show(call_user(1, {R(4)})) == "8.0");
    // skipped output
    r.ctx.fns.push_back(
        make("h", {input("a"), output("q")},
             {assign(tuple({nullptr, local(1)}), call_user(0, {local(0), R(10)}))}));
    CHECK(r.show(call_user(2, {R(4)})) == "40.0");
}

TEST_CASE("`:` sized inputs and locals, element assignment, for loops") {
    Run r;
    // function dbl: input Real v[:]; output Real w[size(v, 1)]; protected Real t[:];
    //   t := v .* v; for i in 1:size(v, 1) loop w[i] := 2 * v[i] + t[i]; end for;
    auto n = fn(Builtin::Size, {local(0), I(1)});
    r.ctx.fns.push_back(make(
        "dbl",
        {input("v", ScalarType::Real, {nullptr}), output("w", ScalarType::Real, {n}),
         protected_var("t", ScalarType::Real, {nullptr}), protected_var("i", ScalarType::Integer)},
        {assign(local(2), bin(Op::ElemMul, local(0), local(0))),
         for_stmt(3, range(I(1), nullptr, n),
                  {assign(index(local(1), {local(3)}),
                          bin(Op::Add, bin(Op::Mul, I(2), index(local(0), {local(3)})),
                              index(local(2), {local(3)})))})}));
    CHECK(r.show(call_user(0, {C(reals({1, 2, 3}))})) == "{3.0, 8.0, 15.0}");
    CHECK(r.show(call_user(0, {C(ints({1, 2}))})) == "{3.0, 8.0}");
    CHECK(r.show(call_user(0, {R(1)})).starts_with("error S224"));
    // fixed-size input checks its argument
    r.ctx.fns.push_back(make("three", {input("v", ScalarType::Real, {I(3)}), output("s")},
                             {assign(local(1), fn(Builtin::Sum, {local(0)}))}));
    CHECK(r.show(call_user(1, {C(reals({1, 2, 3}))})) == "6.0");
    CHECK(r.show(call_user(1, {C(reals({1, 2}))})) ==
          "error S224: `v` of `three` has size [3], got `Real[2]`");
    // slice assignment: w[2:3] := {7, 8}
    r.ctx.fns.push_back(
        make("sl", {input("n", ScalarType::Integer), output("w", ScalarType::Real, {I(3)})},
             {assign(index(local(1), {range(I(2), nullptr, I(3))}), arr({I(7), I(8)})),
              assign(index(local(1), {I(4)}), I(1))}));
    CHECK(r.show(call_user(2, {I(0)})) == "error S223: index 4 is out of bounds for size 3");
}

TEST_CASE("while, break and the loop iteration limit") {
    Run r;
    // function cnt: input Integer n; output Integer k = 0; while true loop if k >= n then break;
    //   end if; k := k + 1; end while;
    FunctionVar k = output("k", ScalarType::Integer);
    k.default_value = I(0);
    r.ctx.fns.push_back(make(
        "cnt", {input("n", ScalarType::Integer), k},
        {while_stmt(B(true),
                    {if_stmt(bin(Op::Ge, local(1), local(0)), {simple(StatementKind::Break)}, {}),
                     assign(local(1), bin(Op::Add, local(1), I(1)))})}));
    CHECK(r.show(call_user(0, {I(1000)})) == "1000");
    EvalLimits lim;
    lim.max_loop_iterations = 100;
    CHECK(r.show(call_user(0, {I(1000)}), lim) ==
          "error S229: loop iteration limit (100) exceeded");
}

TEST_CASE("assert, unassigned outputs and use before assignment") {
    Run r;
    Statement a;
    a.kind = StatementKind::Assert;
    a.rhs = bin(Op::Gt, local(0), I(0));
    a.message = S("x must be positive");
    r.ctx.fns.push_back(make("chk", {input("x"), output("y")},
                             {a, assign(local(1), fn(Builtin::Sqrt, {local(0)}))}));
    CHECK(r.show(call_user(0, {R(4)})) == "2.0");
    CHECK(r.show(call_user(0, {R(-4)})) == "error S226: assertion failed: x must be positive");
    r.ctx.fns.push_back(make("noout", {input("x"), output("y")}, {}));
    CHECK(r.show(call_user(1, {R(1)})) == "error S232: output `y` of `noout` is not assigned");
    r.ctx.fns.push_back(
        make("early", {input("x"), output("y"), protected_var("t")}, {assign(local(1), local(2))}));
    CHECK(r.show(call_user(2, {R(1)})) == "error S231: `t` is used before it has a value");
    // warning level continues
    r.ctx.ens = {{"AssertionLevel", {"error", "warning"}}};
    a.level = enumeration(0, 2);
    r.ctx.fns.push_back(make("warn", {input("x"), output("y")}, {a, assign(local(1), local(0))}));
    CHECK(r.show(call_user(3, {R(-1)})) == "-1.0");
    CHECK(r.diags.all().back().code == "S233");
}

TEST_CASE("types of function calls and function bodies") {
    Run r;
    auto n = fn(Builtin::Size, {local(0), I(1)});
    r.ctx.fns.push_back(
        make("dbl", {input("v", ScalarType::Real, {nullptr}), output("w", ScalarType::Real, {n})},
             {assign(local(1), bin(Op::Mul, I(2), local(0)))}));
    r.ctx.fns.push_back(make(
        "zeros_n", {input("m", ScalarType::Integer), output("w", ScalarType::Real, {local(0)})},
        {assign(local(1), fn(Builtin::Fill, {R(0), local(0)}))}));
    CHECK(r.type(call_user(0, {C(reals({1, 2, 3}))})) == "Real[3]");
    CHECK(r.type(call_user(0, {arr({var(0), var(1)})})) == "Real[2]");
    CHECK(r.type(call_user(1, {I(4)})) == "Real[4]");
    CHECK(r.type(call_user(0, {S("x")})) ==
          "error S210: argument `v` of `dbl` must be `Real[:]`, got `String`");
    CHECK(r.type(call_user(0, {})).starts_with("error S211"));
    CHECK(check_function(r.ctx.fns[0], r.ctx, r.diags));
    Function bad =
        make("bad", {input("x"), output("y", ScalarType::Boolean)}, {assign(local(1), local(0))});
    CHECK(!check_function(bad, r.ctx, r.diags));
    CHECK(r.diags.all().back().message == "cannot assign `Real` to `Boolean`");
}
