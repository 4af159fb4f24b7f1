// Flattening: class name -> flat model (flat_model.hpp).
//
// Instantiates the class (Modelica 3.6 chapter 5 lookup, chapter 7 inheritance and modification),
// evaluates structural parameters, expands arrays to scalars, unrolls for-equations, selects
// parameter if-branches, builds connection sets (chapter 9: potentials equal, flows summing to
// zero under the inside/outside sign rule, unconnected flows zero), and checks the balance.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/flatten/flat_model.hpp"
#include "lang/library/library.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lbrm::flatten {

struct FlattenLimits {
    std::int64_t max_scalars = 50'000'000;  ///< flat variables; checked before allocating
    std::size_t max_instance_depth = 100;   ///< nested components (catches `model A A a; end A;`)
};

/// Flattens `class_name` (fully qualified). Returns nullopt if any error was reported.
std::optional<flat::FlatModel> flatten_class(library::Library& lib, std::string_view class_name,
                                             syntax::Diagnostics& diags,
                                             const FlattenLimits& limits = {});

/// Evaluates each of `exprs` as if written in class `class_name` (fully qualified): its
/// parameters and constants, the functions and classes it can see (the REPL's expressions); the
/// class is instantiated once for all. An entry is nullopt after an error, reported (e.g. S220
/// for a variable without a value known before simulation); all are when the class fails.
/// `enums`, if given, receives the enumeration types the values refer to (for printing them).
std::vector<std::optional<expr::Value>> evaluate_in_class(
    library::Library& lib, std::string_view class_name, const std::vector<const ast::Expr*>& exprs,
    syntax::Diagnostics& diags, std::vector<flat::EnumType>* enums = nullptr);

/// evaluate_in_class for expressions given as text (each parsed as a source of its own, named
/// `origin` in messages); an entry that does not parse is nullopt, its error reported.
std::vector<std::optional<expr::Value>> evaluate_texts_in_class(
    library::Library& lib, std::string_view class_name, const std::vector<std::string>& texts,
    const std::string& origin, syntax::Diagnostics& diags,
    std::vector<flat::EnumType>* enums = nullptr);

/// Instantiates the class and evaluates what it needs to (sizes, conditions, structural
/// parameters) without its equations: a quick check of a modification. false after an error.
bool instantiate_class(library::Library& lib, std::string_view class_name,
                       syntax::Diagnostics& diags);

/// The settings of a class's `annotation(experiment(StartTime, StopTime, Tolerance, Interval))`.
flat::Experiment experiment_of(const ast::ClassDef& def);

/// The counts `lbrm check` prints.
struct ModelCounts {
    std::int64_t unknowns = 0;       ///< continuous and discrete variables (not parameters)
    std::int64_t equations = 0;      ///< scalar equations (not initial)
    std::int64_t states = 0;         ///< variables appearing differentiated
    std::int64_t parameters = 0;     ///< parameters and constants
    std::int64_t initial_equations = 0;
};
ModelCounts count(const flat::FlatModel& model);

/// Stable, readable Modelica-like text of the flat model (the golden format of tests/lang).
void print_flat(const flat::FlatModel& model, std::ostream& out);

}  // namespace lbrm::flatten
