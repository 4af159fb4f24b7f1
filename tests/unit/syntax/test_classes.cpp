// Classes, components, modifications, equations and statements: AST shape and spans.
#include "parse_helpers.hpp"

#include <doctest/doctest.h>

using lbrm::syntax::test::parse;
using lbrm::syntax::test::show;
namespace ast = lbrm::ast;

namespace {

std::unique_ptr<lbrm::syntax::test::Parsed> ok(const std::string& text) {
    auto p = parse(text);
    INFO(text << "\n" << p->rendered());
    CHECK(p->diags->error_count() == 0);
    return p;
}

}  // namespace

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
    const ast::ClassDef& c = p->cls();
    CHECK(c.name.text == "Joint");
    CHECK(c.partial);
    CHECK(c.restriction == ast::Restriction::Model);
    CHECK(c.description == "a joint");
    REQUIRE(c.elements.size() == 6);
    const ast::Element& k = *c.elements[0];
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
