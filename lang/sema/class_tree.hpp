// The class tree: classes in their lexical context, with inheritance expanded (Modelica 3.6
// chapters 5 and 7), and name lookup over it.
//
// A ClassNode is one class definition as seen from one place: its AST, its enclosing class (the
// lexical parent that lookup continues in), the redeclarations of member classes that apply, and,
// once elaborated, its element list with the elements of its base classes merged in (7.1), each
// element remembering the class node that declared it (so names in inherited text are looked up
// where they were written) and the modifiers of the extends clauses on the way (7.2). Nodes are
// created on first use and cached per (definition, parent); a node with class redeclarations is
// a fresh copy. The builtin types Real, Integer, Boolean, String and enumerations are nodes
// without elements; their attributes are modifiers.
//
// Lookup (5.3): a simple name is searched in the class's elements (inherited included), then its
// imports (not inherited), then the enclosing classes, stopping at an encapsulated class except
// for the builtin names; then the top level of the library. Composite names look up the first
// part this way and the rest among members.
#pragma once

#include "lang/library/library.hpp"
#include "lang/sema/modifier.hpp"
#include "lang/syntax/ast.hpp"
#include "lang/syntax/diagnostics.hpp"

#include <deque>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace lbrm::sema {

enum class BuiltinType { None, Real, Integer, Boolean, String, Enumeration, StateSelect,
                         AssertionLevel, Unsupported };

struct ClassNode;

/// A component or class element of an elaborated class.
struct ElementEntry {
    std::string name;
    const ast::Element* element = nullptr;  ///< null for folder members and enum literals
    ClassNode* scope = nullptr;             ///< the class node whose text declares it
    ModPtr inherited_mod;  ///< modifiers of the extends clauses above it (outer first, merged)
    bool inherited = false;
    bool is_class = false;
    ast::Visibility visibility = ast::Visibility::Public;
    // classes
    ClassNode* cls = nullptr;              ///< resolved lazily (classes)
    const ast::ClassDef* class_def = nullptr;
    // a redeclaration from a modifier (classes; components are redeclared per instance)
    const ast::Element* redeclared = nullptr;
    Env redeclare_env;
    std::int64_t enum_index = 0;  ///< enumeration literal (1-based) when > 0
};

struct DimSpec {
    ast::ExprPtr expr;  ///< may be a Colon
    Env env;
};

struct ClassNode {
    const ast::ClassDef* def = nullptr;
    ClassNode* parent = nullptr;
    std::string name;  ///< fully qualified
    BuiltinType builtin = BuiltinType::None;
    ast::Restriction restriction = ast::Restriction::Class;
    bool is_partial = false;
    bool is_encapsulated = false;
    bool from_library_folder = false;
    /// Class redeclarations that apply to this node: member name -> modifier holding it.
    std::vector<std::pair<std::string, ModPtr>> redeclares;

    // elaboration results
    bool elaborated = false;
    bool elaborating = false;
    std::deque<ElementEntry> elements;
    std::deque<ElementEntry> early;  ///< local classes looked up during elaboration
    std::unordered_map<std::string, std::size_t> name_to_element;
    /// Modifier of builtin attributes (`type T = Real(unit = "m")`) and short-class modifiers,
    /// applied to every instance of this class (innermost).
    ModPtr type_mod;
    std::vector<DimSpec> type_dims;   ///< `type V = Real[3]` (outermost first)
    ast::TypePrefix type_prefix;      ///< `connector RealInput = input Real`
    /// Equation and algorithm sections, inherited ones first (in extends order), each with the
    /// node that wrote it.
    std::vector<std::pair<const ast::EquationSection*, ClassNode*>> equations;
    std::vector<std::pair<const ast::AlgorithmSection*, ClassNode*>> algorithms;
    std::vector<ClassNode*> bases;
    ClassNode* enum_node = nullptr;  ///< for enumeration types: the node defining the literals
    std::int32_t flat_enum = -1;     ///< index into FlatModel::enums once registered
    /// Nested class nodes created for this parent, by definition.
    std::unordered_map<const ast::ClassDef*, ClassNode*> nested;
    std::unordered_map<std::string, ClassNode*> folder_members;
    ModPtr annotation_holder;  ///< unused
    bool has_unsupported = false;

    const ElementEntry* find_local(std::string_view name) const;
};

struct LookupResult {
    enum class Kind { None, Component, Class, Builtin } kind = Kind::None;
    const ElementEntry* entry = nullptr;  ///< Component or Class found in an element list
    ClassNode* cls = nullptr;             ///< Class: the class node
    ClassNode* found_in = nullptr;        ///< the class whose elements held it
    bool via_enclosing = false;           ///< found in an enclosing class (not the start class)
    bool via_import = false;
};

/// Owns all class nodes of one flattening run and answers lookups.
class ClassTree {
public:
    ClassTree(library::Library& lib, syntax::Diagnostics& diags);

    /// The top-level class `name` or a dotted path `A.B.C` from the top; null if unknown.
    ClassNode* resolve_qualified(std::string_view dotted);
    /// The builtin type node (Real, Integer, Boolean, String, StateSelect, AssertionLevel).
    ClassNode* builtin(BuiltinType t);
    ClassNode* builtin_by_name(std::string_view name);

    /// Elaborates `c` (extends expanded, element list built); idempotent. Returns false when it
    /// failed (errors reported).
    bool elaborate(ClassNode* c);

    /// The class of a class element, resolved (with its redeclaration) and cached.
    ClassNode* class_of(const ElementEntry& e, ClassNode* owner);

    /// A nested class node for `def` inside `parent` (cached), with `redeclares` if any.
    ClassNode* make_node(const ast::ClassDef* def, ClassNode* parent,
                         std::vector<std::pair<std::string, ModPtr>> redeclares = {});

    /// Member `name` of class `c` (elements, inherited included, and folder members).
    const ElementEntry* find_member(ClassNode* c, std::string_view name);

    /// Lookup of the first part of a name starting in class `start` (5.3.1).
    LookupResult lookup_first(ClassNode* start, std::string_view name);
    /// Lookup of a type name (all parts) as a class from `start`; reports [S003] when unknown.
    ClassNode* lookup_class(ClassNode* start, const ast::TypeName& name, bool report = true);
    /// The names visible from `start` (for "did you mean" hints).
    std::vector<std::string> visible_names(ClassNode* start, bool classes);

    /// Reports `unknown <what> \`name\`` with a did-you-mean note.
    void report_unknown(const char* code, const char* what, const ast::Name& name,
                        ClassNode* scope, bool classes);

    /// The essentials of 6.4: every public component of `base` exists in `derived` with the
    /// same number of dimensions; builtin types must agree.
    bool is_subtype(ClassNode* derived, ClassNode* base);
    /// A package, or a class holding only classes and constants (5.3.2).
    bool package_like(ClassNode* c);
    /// Checks one step `cur.m` of a composite name: protected, and the encapsulation rule of
    /// non-package classes (5.3.2).
    bool member_step_ok(ClassNode* cur, const ElementEntry* m, syntax::Span span, bool report);

    library::Library& lib() { return lib_; }
    syntax::Diagnostics& diags() { return diags_; }
    std::size_t max_depth = 100;

private:
    ClassNode* new_node();
    void elaborate_short(ClassNode* c);
    void elaborate_long(ClassNode* c);
    void add_entry(ClassNode* c, ElementEntry e);
    const ElementEntry* lookup_import(ClassNode* c, std::string_view name, ClassNode** cls_out);

    library::Library& lib_;
    syntax::Diagnostics& diags_;
    std::deque<ClassNode> nodes_;
    std::unordered_map<std::string, ClassNode*> top_level_;
    ClassNode* builtins_[9] = {};
    std::size_t elaboration_depth_ = 0;
};

/// Levenshtein distance (for did-you-mean hints); stops counting past `limit`.
std::size_t edit_distance(std::string_view a, std::string_view b, std::size_t limit = 3);

}  // namespace lbrm::sema
