#include "support.hpp"

using namespace lbrm::expr;
using namespace lbrm::expr::test;

TEST_CASE("value text: integers, reals, booleans, strings") {
    CHECK(to_string(Value::integer(3)) == "3");
    CHECK(to_string(Value::integer(-42)) == "-42");
    CHECK(to_string(Value::real(2)) == "2.0");
    CHECK(to_string(Value::real(-2.5)) == "-2.5");
    CHECK(to_string(Value::real(0.1)) == "0.1");
    CHECK(to_string(Value::real(1e-5)) == "0.00001");
    CHECK(to_string(Value::real(1e-6)) == "1e-6");
    CHECK(to_string(Value::real(2.5e20)) == "2.5e20");
    CHECK(to_string(Value::real(1e100)) == "1e100");
    CHECK(to_string(Value::real(100000)) == "100000.0");
    CHECK(to_string(Value::real(1.0 / 3.0)) == "0.3333333333333333");
    CHECK(to_string(Value::boolean(true)) == "true");
    CHECK(to_string(Value::boolean(false)) == "false");
    CHECK(to_string(Value::string("a\"b\\c\n")) == "\"a\\\"b\\\\c\\n\"");
}

TEST_CASE("value text: reals read back exactly") {
    for (double x : {0.1, 1.0 / 7.0, 6.02214076e23, -1.5e-300, 123456.789, 3.0}) {
        std::string s = to_string(Value::real(x));
        CHECK(std::stod(s) == x);
    }
}

TEST_CASE("value text: arrays and enumerations") {
    CHECK(to_string(ints({1, 2})) == "{1, 2}");
    CHECK(to_string(ints({1, 2, 3, 4}, {2, 2})) == "{{1, 2}, {3, 4}}");
    CHECK(to_string(reals({}, {0})) == "{}");
    std::vector<lbrm::flat::EnumType> enums = {{"Pkg.E", {"a", "b"}}};
    CHECK(to_string(Value::enumeration(0, 2), &enums) == "Pkg.E.b");
    CHECK(to_string(Value::enumeration(0, 2)) == "enumeration(2)");
}

TEST_CASE("value elements, filled, from_elements, slices") {
    Value m = ints({1, 2, 3, 4, 5, 6}, {2, 3});
    CHECK(m.element_count() == 6);
    CHECK(m.element(4).as_integer() == 5);
    CHECK(to_string(m.slice_first(2)) == "{4, 5, 6}");
    CHECK(to_string(Value::filled(Value::real(1), {2})) == "{1.0, 1.0}");
    Value mixed = Value::from_elements({Value::integer(1), Value::real(2.5)}, {2});
    CHECK(mixed.type == ScalarType::Real);
    CHECK(to_string(mixed) == "{1.0, 2.5}");
    CHECK(Value::integer(3) == Value::integer(3));
    CHECK(!(Value::integer(3) == Value::real(3)));
}
