#include "runtime/robot/kit_catalog.hpp"

#include "runtime/robot/class_query.hpp"

#include <fmt/format.h>

namespace lbrm::robot {

namespace {

/// The values of `names` in part `cls` (quietly: a part without one keeps KitPart's default).
std::vector<std::optional<expr::Value>> values_of(library::Library& lib, const std::string& cls,
                                                  const std::vector<std::string>& names,
                                                  std::vector<flat::EnumType>& enums) {
    syntax::Diagnostics quiet(lib.sources());
    return parameter_values(lib, cls, "", names, quiet, &enums);
}

std::string literal_name(const expr::Value& v, const std::vector<flat::EnumType>& enums) {
    std::string text = expr::to_string(v, &enums);
    std::size_t dot = text.rfind('.');
    return dot == std::string::npos ? text : text.substr(dot + 1);
}

}  // namespace

const char* kind_name(PartKind k) {
    switch (k) {
    case PartKind::Drive: return "drive";
    case PartKind::Link: return "link";
    case PartKind::Bracket: return "bracket";
    case PartKind::Flange: return "flange";
    case PartKind::Wrist: return "wrist";
    }
    return "";
}

std::optional<PartKind> kind_by_name(const std::string& name) {
    for (PartKind k : {PartKind::Drive, PartKind::Link, PartKind::Bracket, PartKind::Flange,
                       PartKind::Wrist})
        if (name == kind_name(k)) return k;
    return std::nullopt;
}

std::vector<KitPart> read_catalog(library::Library& lib, syntax::Diagnostics& diags,
                                  const std::string& package) {
    sema::ClassTree tree(lib, diags);
    sema::ClassNode* pkg = tree.resolve_qualified(package);
    std::vector<KitPart> parts;
    if (!pkg || !pkg->def || !tree.elaborate(pkg)) return parts;
    const std::string kit = kit_package;
    std::vector<std::string> members;
    for (const sema::ElementEntry& e : pkg->elements)
        if (e.is_class) members.push_back(e.name);
    for (const std::string& m : lib.folder_member_names(*pkg->def))
        if (std::find(members.begin(), members.end(), m) == members.end()) members.push_back(m);
    for (const std::string& m : members) {
        std::string qualified = package + "." + m;
        sema::ClassNode* cls = tree.resolve_qualified(qualified);
        if (!cls || !cls->def || cls->def->partial || !tree.elaborate(cls) ||
            cls->restriction != ast::Restriction::Record)
            continue;
        if (qualified == kit + ".Component" || qualified == kit + ".Link" ||
            qualified == kit + ".DriveUnit")
            continue;  // the generic records the parts extend
        KitPart p;
        p.name = m;
        p.qualified = qualified;
        p.description = cls->def->description;
        if (extends_class(cls, kit + ".Wrist")) p.kind = PartKind::Wrist;
        else if (extends_class(cls, kit + ".DriveUnit")) p.kind = PartKind::Drive;
        else if (extends_class(cls, kit + ".GimbalBracket")) p.kind = PartKind::Bracket;
        else if (extends_class(cls, kit + ".Flange")) p.kind = PartKind::Flange;
        else if (extends_class(cls, kit + ".Link")) p.kind = PartKind::Link;
        else continue;
        std::vector<flat::EnumType> enums;
        if (p.kind == PartKind::Wrist) {
            auto v = values_of(lib, qualified,
                               {"roll1.m + pitch.m + roll2.m + bracket.m", "roll2.phi_max",
                                "roll1.w_max", "roll1.tau_max", "roll1.ratio"},
                               enums);
            if (v[0]) p.mass = v[0]->as_real();
            if (v[1]) p.phi_max = v[1]->as_real();
            if (v[2]) p.w_max = v[2]->as_real();
            if (v[3]) p.tau_max = v[3]->as_real();
            if (v[4]) p.ratio = v[4]->as_real();
            parts.push_back(std::move(p));
            continue;
        }
        std::vector<std::string> names = {"m", "r", "R"};
        if (p.kind == PartKind::Drive)
            names.insert(names.end(), {"phi_max", "w_max", "tau_max", "ratio"});
        if (p.kind == PartKind::Link || p.kind == PartKind::Bracket)
            names.insert(names.end(), {"family", "shape"});
        auto v = values_of(lib, qualified, names, enums);
        if (v[0]) p.mass = v[0]->as_real();
        if (v[1] && v[1]->element_count() == 3)
            for (int a = 0; a < 3; ++a) p.r[a] = v[1]->as_real(a);
        if (v[2] && v[2]->element_count() == 9)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) p.R(a, b) = v[2]->as_real(3 * a + b);
        if (p.kind == PartKind::Drive) {
            if (v[3]) p.phi_max = v[3]->as_real();
            if (v[4]) p.w_max = v[4]->as_real();
            if (v[5]) p.tau_max = v[5]->as_real();
            if (v[6]) p.ratio = v[6]->as_real();
        }
        if ((p.kind == PartKind::Link || p.kind == PartKind::Bracket) && v[3] && v[4]) {
            p.family = literal_name(*v[3], enums);
            p.shape = literal_name(*v[4], enums);
        }
        parts.push_back(std::move(p));
    }
    return parts;
}

}  // namespace lbrm::robot
