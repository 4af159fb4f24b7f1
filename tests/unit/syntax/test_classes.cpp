// Classes, components, modifications, equations and statements: AST shape and spans.
#include "parse_helpers.hpp"

#include <doctest/doctest.h>

using lbrm::syntax::test::parse;
using lbrm::syntax::test::show;
namespace ast = lbrm::ast;

namespace {

std::unique_ptr<lbrm::syntax::test::Parsed> ok(const std::string &text) {
    auto p = parse(text);
    INFO(text << "\n" << p->rendered());
    CHECK(p->diags->error_count() == 0);
    return p;
}

} // namespace

TEST_CASE("a small model") {
    auto p = ok(R"(within Robots.Arms;
/* a model */
partial model Joint "a joint"
  parameter Real k(unit = "N.m/rad", min = 0) = 2 "stiffness";
  Real phi(start = 0, fixed = true), w;
  input Real[3] u;
  output Real y[2, n] annotation(Dialog(group = "out"));
protected
  constant Integer n = 3;
equation
  der(phi) = w;
  k * w = -phi "spring";
initial equation
  phi = 0;
annotation(Icon(graphics = {Line(points = {{0, 0}, {1, 1}})}));
end Joint;
)");
    REQUIRE(p->def.classes.size() == 1);
    CHECK(p->def.has_within);
    REQUIRE(p->def.within.size() == 2);
    CHECK(p->def.within[1].text == "Arms");
    const ast::ClassDef &c = p->cls();
    CHECK(c.name.text == "Joint");
    CHECK(c.partial);
    CHECK(c.restriction == ast::Restriction::Model);
    CHECK(c.description == "a joint");
    REQUIRE(c.elements.size() == 6);
    const ast::Element &k = *c.elements[0];
    CHECK(k.name.text == "k");
    CHECK(k.prefix.variability == ast::Variability::Parameter);
    CHECK(k.description == "stiffness");
    REQUIRE(k.mod);
    CHECK(show(k.mod->binding) == "2");
    REQUIRE(k.mod->args.size() == 2);
    CHECK(k.mod->args[0].path[0].text == "unit");
    CHECK(show(k.mod->args[0].mod->binding) == "\"N.m/rad\"");
    CHECK(p->text(k.span) == "parameter Real k(unit = \"N.m/rad\", min = 0) = 2 \"stiffness\"");
    CHECK(c.elements[1]->name.text == "phi");
    CHECK(c.elements[2]->name.text == "w");
    CHECK(p->text(c.elements[2]->span) == "w");
    CHECK(c.elements[2]->type.parts[0].name.text == "Real");
    CHECK(c.elements[3]->type_dims.size() == 1);
    CHECK(c.elements[3]->prefix.causality == ast::Causality::Input);
    CHECK(c.elements[4]->dims.size() == 2);
    CHECK(c.elements[4]->annotation);
    CHECK(c.elements[5]->visibility == ast::Visibility::Protected);
    CHECK(c.elements[5]->prefix.variability == ast::Variability::Constant);
    REQUIRE(c.equations.size() == 2);
    CHECK_FALSE(c.equations[0].initial);
    CHECK(c.equations[1].initial);
    REQUIRE(c.equations[0].equations.size() == 2);
    CHECK(show(c.equations[0].equations[0].lhs) == "der(phi)");
    CHECK(c.equations[0].equations[1].description == "spring");
    CHECK(p->text(c.equations[0].equations[0].span) == "der(phi) = w");
    REQUIRE(c.annotation);
    CHECK(c.annotation->args[0].path[0].text == "Icon");
    CHECK(p->text(c.end_name_span) == "Joint");
    CHECK(p->text(c.name.span) == "Joint");
}

TEST_CASE("class restrictions and prefixes") {
    auto p = ok(R"(
package P
  encapsulated package Q end Q;
  class C end C;
  block B end B;
  connector K end K;
  expandable connector EK end EK;
  record R end R;
  operator record OR
    operator '+'
      function add input OR a; input OR b; output OR c; algorithm c := a; end add;
    end '+';
    encapsulated operator function '*' input OR a; output OR c; algorithm c := a; end '*';
  end OR;
  type T = Real;
  function F end F;
  pure function PF end PF;
  impure function IF end IF;
  partial model M end M;
end P;
final model Top end Top;
)");
    REQUIRE(p->def.classes.size() == 2);
    CHECK(p->def.class_final == std::vector<bool>{false, true});
    const ast::ClassDef &pk = p->cls();
    CHECK(pk.restriction == ast::Restriction::Package);
    using R = ast::Restriction;
    std::vector<R> expected = {
        R::Package,  R::Class,          R::Block, R::Connector, R::ExpandableConnector,
        R::Record,   R::OperatorRecord, R::Type,  R::Function,  R::Function,
        R::Function, R::Model};
    REQUIRE(pk.elements.size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        INFO(i);
        REQUIRE(pk.elements[i]->kind == ast::ElementKind::Class);
        CHECK(pk.elements[i]->class_def->restriction == expected[i]);
    }
    CHECK(pk.elements[0]->class_def->encapsulated);
    CHECK(pk.elements[9]->class_def->pure);
    CHECK(pk.elements[10]->class_def->impure);
    CHECK(pk.elements[11]->class_def->partial);
    const ast::ClassDef &opr = *pk.elements[6]->class_def;
    REQUIRE(opr.elements.size() == 2);
    CHECK(opr.elements[0]->class_def->restriction == R::Operator);
    CHECK(opr.elements[0]->name.text == "'+'");
    CHECK(opr.elements[1]->class_def->restriction == R::OperatorFunction);
    CHECK(pk.elements[7]->class_def->form == ast::ClassDef::Form::Short);
}

TEST_CASE("short class definitions, enumerations and der") {
    auto p = ok(R"(package P
  type A = Real[3](each unit = "m") "positions";
  type B = input Real;
  type E = enumeration(a "first", b, c annotation(x = 1)) "an enum";
  type Open = enumeration(:);
  function df = der(f, x, y) "derivative";
  connector RealInput = input Real "input";
  model M2 = .Lib.M(k = 2) annotation(Icon);
end P;)");
    const auto &els = p->cls().elements;
    REQUIRE(els.size() == 7);
    const ast::ClassDef &a = *els[0]->class_def;
    CHECK(a.form == ast::ClassDef::Form::Short);
    CHECK(a.name.text == "A");
    CHECK(a.base.parts[0].name.text == "Real");
    CHECK(a.short_dims.size() == 1);
    REQUIRE(a.mod);
    CHECK(a.mod->args[0].each);
    CHECK(a.description == "positions");
    CHECK(els[1]->class_def->short_prefix.causality == ast::Causality::Input);
    const ast::ClassDef &e = *els[2]->class_def;
    CHECK(e.form == ast::ClassDef::Form::Enumeration);
    REQUIRE(e.literals.size() == 3);
    CHECK(e.literals[0].description == "first");
    CHECK(e.literals[2].annotation);
    CHECK(e.description == "an enum");
    CHECK(els[3]->class_def->enum_colon);
    CHECK(els[3]->class_def->literals.empty());
    const ast::ClassDef &d = *els[4]->class_def;
    CHECK(d.form == ast::ClassDef::Form::Der);
    CHECK(d.restriction == ast::Restriction::Function);
    CHECK(d.base.parts[0].name.text == "f");
    CHECK(els[6]->class_def->base.global);
    CHECK(els[6]->class_def->annotation);
    CHECK(p->text(els[0]->span) == "type A = Real[3](each unit = \"m\") \"positions\"");
}

TEST_CASE("class extends, extends clauses and imports") {
    auto p = ok(R"(package P
  import A.B.C;
  import D = A.B.C "renamed";
  import A.B.{C, D};
  import A.B.*;
  extends Base(k = 1, break x, break connect(a.b, c)) annotation(IconMap(visible = false));
  redeclare model extends M(p = 2) "more"
    Real y;
  end M;
end P;)");
    const auto &els = p->cls().elements;
    REQUIRE(els.size() == 6);
    CHECK(els[0]->kind == ast::ElementKind::Import);
    CHECK(els[0]->import_kind == ast::ImportKind::Qualified);
    CHECK(els[0]->name.text == "C");
    CHECK(els[0]->type.parts.size() == 3);
    CHECK(els[1]->import_kind == ast::ImportKind::Renaming);
    CHECK(els[1]->name.text == "D");
    CHECK(els[1]->description == "renamed");
    CHECK(els[2]->import_kind == ast::ImportKind::Single);
    REQUIRE(els[2]->import_names.size() == 2);
    CHECK(els[2]->import_names[1].text == "D");
    CHECK(els[3]->import_kind == ast::ImportKind::Wildcard);
    CHECK(els[3]->type.parts.size() == 2);
    const ast::Element &ext = *els[4];
    CHECK(ext.kind == ast::ElementKind::Extends);
    CHECK(ext.type.parts[0].name.text == "Base");
    REQUIRE(ext.mod);
    REQUIRE(ext.mod->args.size() == 3);
    CHECK(ext.mod->args[1].kind == ast::ModArg::Kind::Break);
    CHECK(ext.mod->args[1].path[0].text == "x");
    CHECK(ext.mod->args[2].break_connect.size() == 2);
    CHECK(ext.annotation);
    const ast::Element &ce = *els[5];
    CHECK(ce.redeclare);
    CHECK(ce.class_def->form == ast::ClassDef::Form::ExtendsLong);
    CHECK(ce.class_def->name.text == "M");
    CHECK(ce.class_def->restriction == ast::Restriction::Model);
    CHECK(ce.class_def->description == "more");
    REQUIRE(ce.class_def->mod);
    CHECK(ce.class_def->elements.size() == 1);
    CHECK(p->text(ce.class_def->end_name_span) == "M");
}

TEST_CASE("element prefixes, replaceable, constrainedby, conditional components") {
    auto p = ok(R"(model M
  inner outer Real io;
  final parameter Real k = 1;
  replaceable Real x constrainedby Real(min = 0) "constraint" annotation(choicesAllMatching = true);
  replaceable package Medium = Water constrainedby PartialMedium;
  redeclare final Real y = 2;
  Pin p if useP "optional";
  flow Real i;
  stream Real h;
  discrete Integer n;
  Real z[:] := {1, 2};
end M;)");
    const auto &els = p->cls().elements;
    REQUIRE(els.size() == 10);
    CHECK(els[0]->inner);
    CHECK(els[0]->outer);
    CHECK(els[1]->final);
    CHECK(els[2]->replaceable);
    REQUIRE(els[2]->constrainedby);
    CHECK(els[2]->constrainedby->type.parts[0].name.text == "Real");
    CHECK(els[2]->constrainedby->mod);
    CHECK(els[2]->constrainedby->description == "constraint");
    CHECK(els[2]->annotation);
    CHECK(els[3]->kind == ast::ElementKind::Class);
    CHECK(els[3]->replaceable);
    CHECK(els[3]->constrainedby->type.parts[0].name.text == "PartialMedium");
    CHECK(els[4]->redeclare);
    CHECK(els[4]->final);
    REQUIRE(els[5]->condition);
    CHECK(show(els[5]->condition) == "useP");
    CHECK(els[5]->description == "optional");
    CHECK(els[6]->prefix.connector == ast::ConnectorKind::Flow);
    CHECK(els[7]->prefix.connector == ast::ConnectorKind::Stream);
    CHECK(els[8]->prefix.variability == ast::Variability::Discrete);
    REQUIRE(els[9]->mod);
    CHECK(els[9]->mod->binding_is_assign);
    CHECK(els[9]->dims[0]->kind == ast::ExprKind::Colon);
}

TEST_CASE("modifications: nested, each, final, redeclare, replaceable, break") {
    auto p = ok(R"(model M
  A a(b(c = 1, d(start = 2) = 3), each final e = {1, 2}, f "desc",
      redeclare Real g = 1, redeclare each model H = K(x = 1), replaceable Real r = 2,
      redeclare replaceable package Med = W constrainedby PM, s = break);
end M;)");
    const ast::Element &a = *p->cls().elements.at(0);
    REQUIRE(a.mod);
    const auto &args = a.mod->args;
    REQUIRE(args.size() == 8);
    CHECK(args[0].path[0].text == "b");
    REQUIRE(args[0].mod);
    REQUIRE(args[0].mod->args.size() == 2);
    CHECK(show(args[0].mod->args[1].mod->binding) == "3");
    CHECK(args[0].mod->args[1].mod->args[0].path[0].text == "start");
    CHECK(args[1].each);
    CHECK(args[1].final);
    CHECK(args[2].mod == nullptr);
    CHECK(args[2].description == "desc");
    CHECK(args[3].kind == ast::ModArg::Kind::Redeclare);
    CHECK(args[3].element->name.text == "g");
    CHECK(args[4].kind == ast::ModArg::Kind::Redeclare);
    CHECK(args[4].each);
    CHECK(args[4].element->kind == ast::ElementKind::Class);
    CHECK(args[4].element->class_def->name.text == "H");
    CHECK(args[5].kind == ast::ModArg::Kind::Replaceable);
    CHECK(args[5].element->replaceable);
    CHECK(args[6].kind == ast::ModArg::Kind::Redeclare);
    CHECK(args[6].element->replaceable);
    CHECK(args[6].element->constrainedby);
    CHECK(args[7].mod->binding_is_break);
    CHECK(p->text(args[0].span) == "b(c = 1, d(start = 2) = 3)");
}

TEST_CASE("equations") {
    auto p = ok(R"(model M
equation
  connect(a.p, b[1].n) annotation(Line(points = {{0, 0}, {1, 1}}));
  for i in 1:n, j in 1:m loop
    x[i, j] = i * j;
  end for;
  if a > 1 then
    y = 1;
  elseif a > 0 then
    y = 2;
  else
    y = 3;
  end if;
  when sample(0, 1) then
    reinit(x, 0);
  elsewhen initial() then
    z = pre(z) + 1;
  end when;
  assert(x > 0, "positive");
  (a, , b) = f(x);
  terminate("done");
end M;)");
    const auto &eqs = p->cls().equations.at(0).equations;
    REQUIRE(eqs.size() == 7);
    CHECK(eqs[0].kind == ast::EquationKind::Connect);
    CHECK(show(eqs[0].lhs) == "a.p");
    CHECK(show(eqs[0].rhs) == "b[1].n");
    CHECK(eqs[0].annotation);
    CHECK(eqs[1].kind == ast::EquationKind::For);
    REQUIRE(eqs[1].iterators.size() == 2);
    CHECK(eqs[1].iterators[1].name.text == "j");
    CHECK(eqs[1].body.size() == 1);
    CHECK(eqs[2].kind == ast::EquationKind::If);
    REQUIRE(eqs[2].branches.size() == 3);
    CHECK(eqs[2].branches[2].condition == nullptr);
    CHECK(show(eqs[2].branches[1].condition) == "(a > 0)");
    CHECK(eqs[3].kind == ast::EquationKind::When);
    REQUIRE(eqs[3].branches.size() == 2);
    CHECK(eqs[3].branches[0].body[0].kind == ast::EquationKind::Call);
    CHECK(show(eqs[3].branches[1].condition) == "initial()");
    CHECK(eqs[4].kind == ast::EquationKind::Call);
    CHECK(eqs[5].kind == ast::EquationKind::Equal);
    CHECK(show(eqs[5].lhs) == "(a, _, b)");
    CHECK(eqs[6].kind == ast::EquationKind::Call);
    CHECK(p->text(eqs[1].span) == "for i in 1:n, j in 1:m loop\n    x[i, j] = i * j;\n  end for");
}

TEST_CASE("algorithms and statements") {
    auto p = ok(R"(function F
  input Real x;
  output Real y;
  output Real z;
protected
  Real t;
algorithm
  y := x;
  (y, z) := g(x);
  (, z) := g(x);
  (y) := g(x);
  for i in 1:3 loop
    if i == 2 then
      break;
    elseif i == 3 then
      return;
    else
      t := t + i "accumulate";
    end if;
  end for;
  while t > 0 loop
    t := t - 1;
  end while;
  when t > 1 then
    y := 2;
  elsewhen t < 0 then
    y := 3;
  end when;
  print("x");
initial algorithm
  t := 0;
end F;)");
    const ast::ClassDef &f = p->cls();
    CHECK(f.restriction == ast::Restriction::Function);
    REQUIRE(f.algorithms.size() == 2);
    CHECK(f.algorithms[1].initial);
    const auto &st = f.algorithms[0].statements;
    REQUIRE(st.size() == 8);
    CHECK(st[0].kind == ast::StatementKind::Assign);
    CHECK(show(st[1].lhs) == "(y, z)");
    CHECK(show(st[1].rhs) == "g(x)");
    CHECK(show(st[2].lhs) == "(_, z)");
    CHECK(show(st[3].lhs) == "(y)");
    CHECK(st[4].kind == ast::StatementKind::For);
    const ast::Statement &iff = st[4].body.at(0);
    CHECK(iff.kind == ast::StatementKind::If);
    REQUIRE(iff.branches.size() == 3);
    CHECK(iff.branches[0].body[0].kind == ast::StatementKind::Break);
    CHECK(iff.branches[1].body[0].kind == ast::StatementKind::Return);
    CHECK(iff.branches[2].body[0].description == "accumulate");
    CHECK(st[5].kind == ast::StatementKind::While);
    CHECK(show(st[5].condition) == "(t > 0)");
    CHECK(st[6].kind == ast::StatementKind::When);
    CHECK(st[6].branches.size() == 2);
    CHECK(st[7].kind == ast::StatementKind::Call);
    CHECK(f.elements[3]->visibility == ast::Visibility::Protected);
}

TEST_CASE("external functions, several class annotations, description concatenation") {
    auto p = ok(R"(function f "a " + "function"
  input Real x;
  output Real y;
  annotation(Inline = true);
external "C" y = c_f(x, 2) annotation(Library = "m");
  annotation(derivative = df);
end f;
model Empty
end Empty;)");
    const ast::ClassDef &f = p->cls();
    CHECK(f.description == "a function");
    CHECK(f.has_external);
    CHECK(p->text(f.external_span).rfind("external \"C\"", 0) == 0);
    REQUIRE(f.annotation);
    CHECK(f.annotation->args.size() == 3);
    CHECK(p->cls(1).elements.empty());
}

TEST_CASE("an empty file and a file of comments are valid empty stored definitions") {
    CHECK(ok("")->def.classes.empty());
    CHECK(ok("// nothing\n/* here */\n")->def.classes.empty());
    CHECK(ok("\xEF\xBB\xBFmodel M end M;")->def.classes.size() == 1);
    auto w = ok("within;");
    CHECK(w->def.has_within);
    CHECK(w->def.within.empty());
}
