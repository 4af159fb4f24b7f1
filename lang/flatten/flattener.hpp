// The flattener's working state (private to lang/flatten and lang/sema's instantiation).
//
// One Flattener runs one `flatten_class` call: it owns the class tree, the instance tree and the
// flat model under construction, and implements the phases in separate files:
//   instantiate.cpp  instance tree, effective modifiers, structural parameters (values, cycles)
//   translate.cpp    AST expressions -> flat expressions (name lookup in instances), functions
//   equations.cpp    equations and algorithms of every instance (for, if, when, ...)
//   connections.cpp  connect -> connection sets (chapter 9)
//   overdetermined.cpp  Connections.* and the virtual connection graph (9.4)
//   flatten.cpp      the driver, variables, balance, counts
//   print_flat.cpp   the text form
#pragma once

#include "lang/expr/evaluate.hpp"
#include "lang/expr/types.hpp"
#include "lang/flatten/flatten.hpp"
#include "lang/sema/class_tree.hpp"
#include "lang/sema/instance.hpp"

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace lbrm::flatten {

using sema::ClassNode;
using sema::ElementEntry;
using sema::Env;
using sema::Instance;
using sema::ModPtr;

/// How component references are translated.
enum class Mode {
    Flat,        ///< variables become Var nodes (equations, bindings)
    Structural,  ///< parameters and constants are replaced by their values (sizes, conditions)
};

/// Local names of a function body being translated.
struct FunctionScope {
    std::unordered_map<std::string, std::int32_t> name_to_slot;
    flat::Function* fn = nullptr;
};

struct TranslateCtx {
    Env env;
    Mode mode = Mode::Flat;
    /// for-equation iterators with their current value (innermost last)
    std::vector<std::pair<std::string, expr::Value>> iterators;
    /// reduction/comprehension iterators -> Iterator slot (innermost last)
    std::vector<std::pair<std::string, std::int32_t>> slots;
    FunctionScope* fn = nullptr;
    /// sizes for `end` in the subscripts being translated (innermost last)
    std::vector<std::int64_t> end_values;
    bool in_when = false;
    bool in_dynamic_if = false;  ///< inside an if-equation with a non-parameter condition
    const void* dynamic_if = nullptr;
    bool in_function = false;
    int loop_depth = 0;  ///< while/for statement nesting (for `break`)
};

struct PendingConnect {
    const ast::Equation* eq;
    Env env;
    std::vector<std::pair<std::string, expr::Value>> iterators;
};

/// A Connections.root / potentialRoot / branch statement or a connect edge between two
/// overdetermined type or record instances (9.4.1).
struct OverdeterminedEdge {
    Instance* a = nullptr;
    Instance* b = nullptr;
    bool required = false;  ///< Connections.branch (true) or connect (false)
    bool broken = false;    ///< a connect left out of the spanning tree (equalityConstraint)
    syntax::Span span;
};
struct OverdeterminedRoot {
    Instance* node = nullptr;
    bool definite = false;      ///< Connections.root (true) or potentialRoot (false)
    std::int64_t priority = 0;  ///< potentialRoot: lower wins
    syntax::Span span;
};
/// An equation that uses Connections.isRoot/rooted, translated once the graph is known.
struct DeferredEquation {
    const ast::Equation* eq = nullptr;
    TranslateCtx ctx;
    bool initial = false;
    std::size_t position = 0;  ///< where in model.equations its equations go
};

class Flattener;

class EvalAdapter : public expr::EvalContext {
public:
    explicit EvalAdapter(Flattener& f) : f_(f) {}
    std::optional<expr::Value> variable(std::int32_t index, syntax::Span use) override;
    const std::vector<flat::Function>& functions() const override;
    const std::vector<flat::EnumType>& enums() const override;

private:
    Flattener& f_;
};

class TypeAdapter : public expr::TypeContext {
public:
    explicit TypeAdapter(Flattener& f) : f_(f) {}
    expr::ExprType variable(std::int32_t index) override;
    const std::vector<flat::Function>& functions() const override;
    const std::vector<flat::EnumType>& enums() const override;
    expr::EvalContext* evaluator() override;

private:
    Flattener& f_;
};

class Flattener {
public:
    Flattener(library::Library& lib, syntax::Diagnostics& diags, const FlattenLimits& limits);
    std::optional<flat::FlatModel> run(std::string_view class_name);
    /// The first half of run(): the instance tree and the variables with their bindings, so
    /// parameters can be evaluated; false after an error.
    bool prepare(std::string_view class_name);
    /// An expression in the scope of the root class (after prepare()).
    std::optional<expr::Value> evaluate_in_root(const ast::Expr& e);

    // ---- instantiate.cpp
    void instantiate_root(ClassNode* cls);
    bool expand(Instance* node);
    void instantiate_children(Instance* node);
    ModPtr class_mod_of_type(Instance* node, const sema::ElementEntry& entry);
    std::optional<expr::Value> value_of(Instance* node, syntax::Span use);
    std::optional<expr::Value> eval_structural(const ast::Expr& e, const TranslateCtx& ctx,
                                               const char* what);
    std::optional<expr::Value> package_constant(const ElementEntry* entry, syntax::Span use);
    bool is_connector_class(const ClassNode* c) const;
    bool check_attribute_mods(Instance* node);
    bool check_prefixes(Instance* node, const ast::Element* el);
    bool class_ok_for_instance(ClassNode* cls, syntax::Span where);
    void resolve_outer(Instance* node);
    std::vector<std::pair<std::string, ModPtr>> record_binding_mods(Instance* node);

    // ---- translate.cpp
    flat::ExprPtr translate(const ast::Expr& e, TranslateCtx& ctx);
    flat::ExprPtr translate_ref(const ast::Expr& e, TranslateCtx& ctx);
    flat::ExprPtr translate_call(const ast::Expr& e, TranslateCtx& ctx);
    /// The instance a component reference names (no subscripts past arrays of components
    /// resolved), for connect; null on error.
    Instance* resolve_instance_ref(const ast::ComponentRef& ref, TranslateCtx& ctx,
                                   std::vector<Instance*>* path_out);
    flat::ExprPtr instance_expr(Instance* node, TranslateCtx& ctx, syntax::Span span);
    flat::ExprPtr apply_subscripts(flat::ExprPtr base, Instance* node,
                                   const std::vector<ast::ExprPtr>& subs, TranslateCtx& ctx,
                                   syntax::Span span);
    std::int32_t function_index(ClassNode* fn, syntax::Span use);
    std::int32_t enum_index(ClassNode* e);
    flat::ExprPtr binding_expr(const sema::Mod& mod, Instance* node, Mode mode);
    flat::ExprPtr pick_element(flat::ExprPtr e, const std::vector<std::int64_t>& subs,
                               syntax::Span span);
    flat::ExprPtr scalarized(const flat::ExprPtr& e);
    /// The right side of `(a, b) = f(...)` / `(a, b) := f(...)`: a user-function call keeps its
    /// node and only its arguments are scalarized (scalarizing the call itself would fold a
    /// constant call to its first output, losing the others the output list needs).
    flat::ExprPtr scalarized_for_output_list(const flat::ExprPtr& rhs);

    // ---- equations.cpp
    void flatten_equations(Instance* node);
    void translate_equation(const ast::Equation& eq, TranslateCtx& ctx,
                            std::vector<flat::Equation>& out, bool initial);
    bool check_condition(const flat::ExprPtr& cond, syntax::Span span, const char* what,
                         const TranslateCtx& ctx);
    void translate_statements(const std::vector<ast::Statement>& body, TranslateCtx& ctx,
                              std::vector<flat::Statement>& out);
    void add_equal(flat::ExprPtr lhs, flat::ExprPtr rhs, syntax::Span span, TranslateCtx& ctx,
                   std::vector<flat::Equation>& out, bool initial);

    // ---- connections.cpp
    void build_connections();

    // ---- overdetermined.cpp
    bool is_overdetermined(ClassNode* c);
    /// `Connections.root(x)`, `potentialRoot(x[, p])`, `branch(x, y)` as an equation.
    void connections_statement(const ast::Expr& call, TranslateCtx& ctx);
    /// `Connections.isRoot(x)` / `Connections.rooted(x)`: a Boolean constant once the graph is
    /// built (equations using them are deferred until then).
    flat::ExprPtr connections_query(const ast::Expr& call, const std::string& op,
                                    TranslateCtx& ctx);
    bool mentions_connections_query(const ast::Equation& eq) const;
    /// The overdetermined instances inside two connected connectors, matched by name.
    void add_overdetermined_edges(Instance* a, Instance* b, syntax::Span span);
    /// Called by build_connections once all connect edges are known; marks the broken edges.
    void build_connection_graph();
    /// `zeros(n) = equalityConstraint(a, b)` for each broken edge.
    void add_equality_constraints();
    void translate_deferred();
    /// the variables of an overdetermined instance (not its parameters)
    std::int64_t unknowns_of(const Instance* node) const;
    /// the size of the output of the instance's equalityConstraint (a constant), nullopt after
    /// an error
    std::optional<std::int64_t> equality_constraint_size(const Instance* node);

    // ---- flatten.cpp
    void create_variables(Instance* node);
    void fill_variable(std::int32_t index);
    void check_balance();
    void check_parameter_cycles();
    void check_block_connectors(Instance* node);
    std::string origin_of(const Instance* node) const;

    library::Library& lib;
    syntax::Diagnostics& diags;
    FlattenLimits limits;
    sema::ClassTree tree;
    flat::FlatModel model;
    EvalAdapter eval_ctx{*this};
    TypeAdapter type_ctx{*this};
    std::unique_ptr<Instance> root;
    ClassNode* root_cls = nullptr;
    std::int64_t scalar_total = 0;
    bool size_limit_hit = false;
    std::vector<Instance*> eval_stack;  ///< parameters being evaluated (for cycle messages)
    std::vector<Instance*> var_node;    ///< flat variable -> its Scalar instance
    std::vector<std::int32_t> var_elem; ///< flat variable -> element index in the instance
    std::vector<PendingConnect> connects;
    std::vector<std::pair<const Instance*, std::int32_t>> pending_origin;
    std::unordered_map<const ClassNode*, std::int32_t> function_of;
    std::unordered_map<const ElementEntry*, std::optional<expr::Value>> package_values;
    std::unordered_map<const ElementEntry*, bool> package_evaluating;
    std::vector<std::vector<flat::ExprPtr>> var_types_cache;
    std::unordered_map<const ClassNode*, std::vector<Instance*>> inner_cache;
    std::size_t function_depth = 0;
    std::unordered_set<const void*> reported_once;
    // overdetermined connectors (overdetermined.cpp)
    std::vector<OverdeterminedEdge> od_edges;
    std::vector<OverdeterminedRoot> od_roots;
    std::vector<DeferredEquation> deferred;
    bool graph_built = false;
    std::unordered_set<const Instance*> od_selected_roots;
    std::unordered_map<const Instance*, const Instance*> od_parent;  ///< spanning-tree parent
};

}  // namespace lbrm::flatten
