#include "lang/sema/instance.hpp"

namespace lbrm::sema {

std::string Instance::path() const {
    std::vector<const Instance*> chain;
    for (const Instance* p = this; p && p->parent; p = p->parent) {
        // array elements carry the full `m[2]` name; skip their Array parent
        if (p->parent && p->parent->kind == InstKind::Array) {
            chain.push_back(p);
            p = p->parent;
            continue;
        }
        chain.push_back(p);
    }
    std::string out;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        if (!out.empty()) out += '.';
        out += (*it)->name;
    }
    return out;
}

bool Instance::is_top_io() const { return false; }

}  // namespace lbrm::sema
