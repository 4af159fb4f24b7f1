// What the REPL tells about a class: its kind, description and place, its bases, and its
// components (inherited ones included) with their declarations as written, units and limits.
// Read from the class tree (sema/class_tree.hpp), so it works for partial classes, connectors
// and packages too, which cannot be flattened.
#pragma once

#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lbrm::cli {

struct ComponentInfo {
    std::string name;         ///< `J`
    std::string type;         ///< the class, qualified: `Lbrm.Units.Inertia` (or as written)
    std::string declaration;  ///< the source text: `parameter SI.Inertia J(min = 0) = 1 "..."`
    std::string description;
    std::string unit;         ///< from the declaration's or the type's `unit`, "" if none
    std::string binding;      ///< `= ...` as written, "" if none
    std::string min, max, start;  ///< as written in the declaration, "" if not
    std::string variability;  ///< "parameter", "constant", "discrete" or ""
    std::string causality;    ///< "input", "output" or ""
    bool is_connector = false;
    bool is_protected = false;
    std::string declared_in;  ///< the base class that declares it; "" for the class itself

    bool is_parameter() const { return variability == "parameter" || variability == "constant"; }
};

struct ClassInfo {
    std::string name;  ///< qualified
    std::string kind;  ///< `model`, `partial block`, `package`, ...
    std::string description;
    std::string location;  ///< `file:line`
    std::vector<std::string> bases;
    std::vector<ComponentInfo> components;  ///< in declaration order, inherited ones first
    std::vector<std::string> classes;       ///< the member classes' simple names
};

/// The class `qualified`; nullopt (with an error reported) if it cannot be read.
std::optional<ClassInfo> describe_class(library::Library& lib, syntax::Diagnostics& diags,
                                        const std::string& qualified);

/// The simple names of the member classes of package `qualified` ("" = the top level), with
/// their kinds (`model`, `package`, ...), sorted.
std::vector<std::pair<std::string, std::string>> member_classes(library::Library& lib,
                                                                syntax::Diagnostics& diags,
                                                                const std::string& qualified);

}  // namespace lbrm::cli
