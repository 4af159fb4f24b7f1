// The built-in functions and operators of Modelica (3.6 sections 3.7 and 10.3) that flat
// expressions name by `flat::Builtin`: their Modelica names and their parameters.
//
// The flattener resolves a call's named arguments into positions with builtin_params(): the
// argument for parameter k goes to `Call.args[k]`; a parameter not given is a null entry (or left
// off when it is the last), which means its Modelica default. Variadic builtins (`cat`, `fill`,
// `zeros`, `ones`, `array`, `size` with 1 or 2 args, `min`/`max` with 1 or 2 args, `assert`)
// take their arguments as written.
//
// Names: `integer(x)` (Real -> Integer, floor) is Builtin::Integer; `Integer(e)` (enumeration ->
// ordinal) is Builtin::IntegerOfEnum; `Real(x)` is Builtin::RealOf (an explicit conversion the
// flattener may insert); `String(...)` is Builtin::StringOf; `array(...)` and `{...}` used as a
// call are Builtin::ArrayCtor. A reduction `sum(e for i in r)` is not a Call but a Reduction node.
#pragma once

#include "lang/flatten/flat_model.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace lbrm::expr {

/// The Modelica name of a builtin, as printed and as written: `der`, `noEvent`, `Integer`,
/// `String`, `outerProduct`, `array` (ArrayCtor), ...
std::string_view builtin_name(flat::Builtin b);

/// The builtin a (unqualified) Modelica function name denotes, if any. `Integer` maps to
/// IntegerOfEnum, `integer` to Integer, `String` to StringOf, `array` to ArrayCtor.
std::optional<flat::Builtin> builtin_by_name(std::string_view name);

/// Parameter names in positional order, for resolving named arguments. Examples:
///   der(x), pre(y), sample(start, interval), smooth(order, x), homotopy(actual, simplified),
///   delay(expr, delayTime, delayMax), atan2(u1, u2), mod(x, y), size(A, i), fill(s, n...),
///   linspace(x1, x2, n), cat(k, A...), assert(condition, message, level), terminate(message),
///   String(x, minimumLength, leftJustified, significantDigits, format)  -- the flattener puts
///   `String(r, significantDigits = 3)` as {r, null, null, 3} and `String(r, format = "%g")` as
///   {r, null, null, null, "%g"}; defaults minimumLength = 0, leftJustified = true,
///   significantDigits = 6.
/// Variadic tails (`n...`, `A...`) are listed once with the suffix "...".
const std::vector<std::string_view>& builtin_params(flat::Builtin b);

/// True for the operators whose value depends on the simulation (der, pre, edge, change, sample,
/// initial, terminal, delay, cardinality, reinit): never constant at compile time.
bool is_dynamic_builtin(flat::Builtin b);

}  // namespace lbrm::expr
