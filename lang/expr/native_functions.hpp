// Functions of the stdlib that lbr declares but C++ computes, in place of an algorithm: the
// documented lbr extensions that Modelica writes as external C code. Each is declared as an
// ordinary lbr function (inputs with defaults, outputs); the interpreter binds the inputs as for
// any call and hands them here. They run at translation time only (their arguments are
// parameters), so the compiled model never calls them.
//
//   Lbrm.Blocks.Tables.readCSV(fileName, skipRows = 0) -> Real[:, :]
//     the numbers of a comma-separated file, one table row per line; blank lines and lines
//     starting with `#` are skipped, and the first skipRows lines (a header). A relative path is
//     resolved against the folder of the file holding the call, or, for a call inside the
//     embedded stdlib (CombiTimeTable's fileName), of the model file given on the command line.
//     Errors (L001 missing file, S250 malformed row or ragged rows, with the file's line number)
//     point at the call.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/syntax/source.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace lbrm::syntax {
class Diagnostics;
}

namespace lbrm::expr {

/// The computation of a native stdlib function.
using NativeFunction = std::optional<std::vector<Value>> (*)(const std::vector<Value>& inputs,
                                                              syntax::Span site,
                                                              syntax::Diagnostics* diags);

/// The native implementation of the function with this fully qualified name, if it has one.
NativeFunction native_function(std::string_view qualified_name);

}  // namespace lbrm::expr
