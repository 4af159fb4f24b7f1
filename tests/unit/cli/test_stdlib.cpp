// The embedded stdlib and the examples: every stdlib file parses and every non-partial model or
// block of it flattens on its own; the main example has the counts worked out by hand.
#include "runtime/cli/cli.hpp"
#include "runtime/cli/embedded_stdlib.hpp"
#include "runtime/cli/exit_codes.hpp"
#include "runtime/cli/model_input.hpp"

#include "lang/flatten/flatten.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <sstream>

using namespace lbrm;
using namespace lbrm::cli;

namespace {

struct Session {
    syntax::SourceManager sources;
    syntax::Diagnostics diags{sources};
    library::Library lib{sources, diags};
    Session() {
        ModelInput input;
        setup_library_path(lib, diags, input);
    }
    std::string rendered() const {
        std::ostringstream out;
        diags.render(out);
        return out.str();
    }
};

// Qualified names of every class of the stdlib, through the library (folders and nested classes).
void collect(library::Library& lib, const ast::ClassDefPtr& cls, const std::string& name,
             std::vector<std::pair<std::string, ast::ClassDefPtr>>& out) {
    out.emplace_back(name, cls);
    for (const ast::ElementPtr& e : cls->elements)
        if (e && e->kind == ast::ElementKind::Class && e->class_def)
            collect(lib, e->class_def, name + "." + e->class_def->name.text, out);
    if (cls->restriction == ast::Restriction::Package)
        for (const std::string& m : lib.folder_member_names(*cls))
            if (ast::ClassDefPtr member = lib.folder_member(*cls, m))
                collect(lib, member, name + "." + m, out);
}

// The number after `key:` in the output of `lbrm check`, or -1.
long count_of(const std::string& text, const std::string& key) {
    std::size_t pos = text.find("  " + key + ":");
    if (pos == std::string::npos) return -1;
    return std::strtol(text.c_str() + pos + key.size() + 3, nullptr, 10);
}

}  // namespace

TEST_CASE("every stdlib class parses, and every non-partial model and block flattens") {
    Session s;
    ast::ClassDefPtr root = s.lib.top_level("Lbrm");
    REQUIRE(root);
    std::vector<std::pair<std::string, ast::ClassDefPtr>> classes;
    collect(s.lib, root, "Lbrm", classes);
    CHECK(classes.size() > 30);
    // every embedded file was reached
    std::size_t lbr_files = 0;
    for (const EmbeddedFile& f : embedded_stdlib())
        if (f.path.size() > 4 && f.path.substr(f.path.size() - 4) == ".lbr") ++lbr_files;
    CHECK(s.sources.size() - 1 == lbr_files);
    CHECK_MESSAGE(!s.diags.has_errors(), s.rendered());
    for (const auto& entry : classes) {
        const std::string& name = entry.first;  // not a structured binding: INFO captures it
        const ast::ClassDefPtr& cls = entry.second;
        if (cls->partial) continue;
        if (cls->restriction != ast::Restriction::Model &&
            cls->restriction != ast::Restriction::Block)
            continue;
        INFO(name);
        std::optional<flat::FlatModel> model = flatten::flatten_class(s.lib, name, s.diags);
        CHECK_MESSAGE(model.has_value(), s.rendered());
        if (model) {
            flatten::ModelCounts counts = flatten::count(*model);
            CHECK(counts.unknowns == counts.equations);
        }
    }
    CHECK_MESSAGE(!s.diags.has_errors(), s.rendered());
}

TEST_CASE("the main example checks with the counts worked out by hand") {
    std::ostringstream out, err;
    CommandContext ctx{out, err, std::nullopt};
    int code = run_cli({"check", LBRM_SOURCE_DIR "/examples/two_axis_drive.lbr"}, ctx);
    INFO(err.str());
    CHECK(code == exit_ok);
    std::string text = out.str();
    // per axis: 44 unknowns (reference 1, gain 2, feedback 3, PI 3, torque 4 with phi_support,
    // motor 7, sensor 3, gear 7 with phi_support, elasticity 7, link 7); states: motor and link
    // phi and w, PI x, elasticity phi_rel, the sensor's flange.phi; parameters: 5 at the top, 19
    // in axis 1 and 20 in axis 2 (the PI's initType, x_start, y_start; useSupport of torque and
    // gear; the elasticity's stateSelect and phi_nominal; the ramp's duration in axis 2)
    CHECK(count_of(text, "unknowns") == 88);
    CHECK(count_of(text, "equations") == 88);
    CHECK(count_of(text, "states") == 14);
    CHECK(count_of(text, "parameters") == 44);
}
