#include "runtime/robot/class_query.hpp"

#include "lang/flatten/flatten.hpp"

namespace lbrm::robot {

namespace {

bool extends_within(const sema::ClassNode* node, const std::string& qualified, int depth) {
    if (!node || depth > 50) return false;  // deeper is a cycle the class tree reports
    if (node->name == qualified) return true;
    for (const sema::ClassNode* b : node->bases)
        if (extends_within(b, qualified, depth + 1)) return true;
    return false;
}

}  // namespace

bool extends_class(const sema::ClassNode* node, const std::string& qualified) {
    return extends_within(node, qualified, 0);
}

std::vector<std::optional<expr::Value>> parameter_values(
    library::Library& lib, const std::string& class_name, const std::string& prefix,
    const std::vector<std::string>& names, syntax::Diagnostics& diags,
    std::vector<flat::EnumType>* enums) {
    std::vector<std::string> texts;
    for (const std::string& n : names) texts.push_back(prefix + n);
    return flatten::evaluate_texts_in_class(lib, class_name, texts, "<parameter>", diags, enums);
}

}  // namespace lbrm::robot
