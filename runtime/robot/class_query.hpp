// What the robot readers ask of a model's classes: whether a class extends another, and the
// values of named parameters as flattening evaluates them (modifications applied).
#pragma once

#include "lang/expr/value.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/library/library.hpp"
#include "lang/sema/class_tree.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::robot {

/// True if `node` is class `qualified` or extends it, directly or through its bases.
bool extends_class(const sema::ClassNode* node, const std::string& qualified);

/// The values of `prefix + name` for each of `names` in class `class_name`; nullopt for one
/// without a value (reported into `diags`). `enums` receives the enumeration types.
std::vector<std::optional<expr::Value>> parameter_values(
    library::Library& lib, const std::string& class_name, const std::string& prefix,
    const std::vector<std::string>& names, syntax::Diagnostics& diags,
    std::vector<flat::EnumType>* enums = nullptr);

}  // namespace lbrm::robot
