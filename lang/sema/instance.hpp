// The instance tree: one node per component of the model being flattened (Modelica 3.6 5.6).
//
// A component of a builtin type (`Real x[3]`) is one Scalar node holding its dimensions; a
// component of a class (model, block, connector, record) is a Class node with children; an array
// of class components (`M m[3]`) is an Array node whose children are the elements `m[1]`,
// `m[2]`, ... (one Class node each, so element-wise modifiers are simple). Nodes are created
// declared-but-not-expanded for every element of a class first, then expanded in declaration
// order; evaluating a structural parameter may expand a node early (lazily, with cycle
// detection). Flat variable indices are attached when flattening walks the tree.
#pragma once

#include "lang/expr/value.hpp"
#include "lang/sema/class_tree.hpp"
#include "lang/sema/modifier.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace lbrm::sema {

enum class InstKind { Class, Scalar, Array };

struct Instance {
    InstKind kind = InstKind::Class;
    std::string name;  ///< `m`, or `m[2]` for an array element, `` for the root
    Instance* parent = nullptr;
    const ElementEntry* entry = nullptr;  ///< the declaring element (root: null)
    ClassNode* cls = nullptr;             ///< the component's class (resolved at expansion)
    ModPtr mod;                           ///< effective modifier
    ast::TypePrefix prefix;               ///< merged with enclosing components' prefixes
    ast::Visibility visibility = ast::Visibility::Public;
    bool is_final = false;
    bool is_inner = false, is_outer = false;
    Instance* outer_target = nullptr;     ///< outer: the inner it stands for
    const ast::Element* element = nullptr;  ///< the (possibly redeclared) declaration
    ClassNode* decl_scope = nullptr;        ///< where its type, dims and condition are looked up
    std::vector<std::int64_t> dims;  ///< Scalar: all dims; Array: the element grid
    std::vector<std::int64_t> subscripts;  ///< array element: its position
    std::vector<std::unique_ptr<Instance>> children;
    std::unordered_map<std::string, Instance*> child_map;  ///< built for large classes

    enum class State { Declared, Expanding, Expanded, Failed } state = State::Declared;
    bool enabled = true;       ///< false: conditional component with a false condition
    bool in_connector = false; ///< part of a connector instance
    std::size_t depth = 0;
    // structural evaluation
    std::optional<expr::Value> value;
    bool evaluating = false;
    // flattening
    std::int32_t first_var = -1;  ///< Scalar: index of its first flat variable
    bool is_top_io() const;

    Instance* child(std::string_view n) const {
        if (!child_map.empty()) {
            auto it = child_map.find(std::string(n));
            return it == child_map.end() ? nullptr : it->second;
        }
        for (const auto& c : children)
            if (c->name == n) return c.get();
        return nullptr;
    }
    std::int64_t scalar_count() const {
        std::int64_t n = 1;
        for (auto d : dims) n *= d;
        return n;
    }
    /// `a.b[2].c`
    std::string path() const;
};

}  // namespace lbrm::sema
