#include "runtime/robot/assembly.hpp"

#include <fmt/format.h>

#include <cmath>

namespace lbrm::robot {

namespace {

std::string describe(const std::vector<KitPart>& parts, std::size_t i) {
    return fmt::format("part {} `{}` ({})", i + 1, parts[i].name, kind_name(parts[i].kind));
}

bool is_link(const KitPart& p) { return p.kind == PartKind::Link || p.kind == PartKind::Bracket; }

/// `{a1, a2, ...}` of `field` over the names.
std::string array_of(const std::vector<std::string>& names, const std::string& field) {
    std::string out = "{";
    for (std::size_t i = 0; i < names.size(); ++i)
        out += (i ? ", " : "") + names[i] + (field.empty() ? "" : "." + field);
    return out + "}";
}

}  // namespace

std::vector<AssemblyProblem> check_assembly(const std::vector<KitPart>& parts) {
    std::vector<AssemblyProblem> problems;
    auto problem = [&](const char* code, std::string message, bool warning = false) {
        problems.push_back({code, std::move(message), warning});
    };
    if (parts.size() < 3) {
        problem("L091", fmt::format("{} part{} make no robot: a robot is drive unit, link, ..., "
                                    "drive unit, flange (3 parts at least)",
                                    parts.size(), parts.size() == 1 ? "" : "s"));
        return problems;
    }
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const KitPart& p = parts[i];
        bool last = i + 1 == parts.size();
        if (p.kind == PartKind::Wrist) {
            problem("L091", fmt::format("{} is a composite of three drive units and the gimbal "
                                        "bracket: list its parts in chain order (DriveSmall, a "
                                        "link, DriveSmall, GimbalBracket, DriveSmall)",
                                        describe(parts, i)));
            continue;
        }
        if (i == 0 && p.kind != PartKind::Drive) {
            problem("L091", fmt::format("{} cannot be first: the chain starts at the base with a "
                                        "drive unit (joint 1)",
                                        describe(parts, i)));
            continue;
        }
        if (i == 0) continue;
        const KitPart& before = parts[i - 1];
        if (before.kind == PartKind::Drive && !is_link(p) && p.kind != PartKind::Flange)
            problem("L091", fmt::format("{} cannot follow {}: a drive unit's output carries a "
                                        "link, a gimbal bracket or the flange",
                                        describe(parts, i), describe(parts, i - 1)));
        if (is_link(before) && p.kind != PartKind::Drive)
            problem("L091", fmt::format("{} cannot follow {}: a link's output marker carries the "
                                        "next drive unit",
                                        describe(parts, i), describe(parts, i - 1)));
        if (p.kind == PartKind::Flange && !last)
            problem("L091", fmt::format("{} must be last: {} follows it", describe(parts, i),
                                        describe(parts, i + 1)));
        if (last && p.kind != PartKind::Flange)
            problem("L091", fmt::format("the chain ends with {}: it must end with a flange",
                                        describe(parts, i)));
    }
    // one family for all links (the bracket and the flange belong to both)
    std::optional<std::size_t> first_link;
    std::optional<std::size_t> previous_link;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const KitPart& p = parts[i];
        if (p.kind != PartKind::Link) continue;
        if (!first_link) first_link = i;
        const KitPart& f = parts[*first_link];
        if (!p.family.empty() && !f.family.empty() && p.family != f.family)
            problem("L092", fmt::format("{} is of the {} family, {} of the {} family: the links "
                                        "of one robot are of one family",
                                        describe(parts, i), p.family, describe(parts, *first_link),
                                        f.family));
        // an S-link takes back the side offset (x) of the link before it
        if (p.shape == "S") {
            double back = p.r.x();
            if (!previous_link) {
                problem("L093", fmt::format("{} takes back a side offset of {} m, but no link "
                                            "comes before it",
                                            describe(parts, i), -back));
            } else {
                double offset = parts[*previous_link].r.x();
                if (std::abs(offset + back) > 1e-9 || offset == 0)
                    problem("L093",
                            fmt::format("{} takes back a side offset of {} m, but {} before it "
                                        "has a side offset of {} m",
                                        describe(parts, i), -back, describe(parts, *previous_link),
                                        offset));
            }
        }
        previous_link = i;
    }
    // a drive unit carries the ones after it: they should not be stronger
    for (std::size_t i = 0; i < parts.size(); ++i)
        for (std::size_t j = i + 1; j < parts.size(); ++j)
            if (parts[i].kind == PartKind::Drive && parts[j].kind == PartKind::Drive &&
                parts[j].tau_max > parts[i].tau_max) {
                problem("L094",
                        fmt::format("{} ({} N.m) is carried by {} ({} N.m): the drive units "
                                    "usually get smaller towards the flange",
                                    describe(parts, j), parts[j].tau_max, describe(parts, i),
                                    parts[i].tau_max),
                        true);
                j = parts.size();
            }
    return problems;
}

std::string write_assembled_model(const std::string& name, const std::vector<KitPart>& parts) {
    std::vector<std::string> drives, links;  // parameter names, joint by joint
    std::string declarations, list;
    std::size_t joint = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const KitPart& p = parts[i];
        list += fmt::format("{}{}", i ? ", " : "", p.name);
        if (p.kind == PartKind::Drive) {
            ++joint;
            drives.push_back(fmt::format("drive{}", joint));
            declarations += fmt::format("    parameter {} {} \"joint {}\";\n", p.qualified,
                                        drives.back(), joint);
            continue;
        }
        bool flange = p.kind == PartKind::Flange;
        links.push_back(flange ? std::string("flange")
                               : fmt::format("{}{}", p.kind == PartKind::Bracket ? "bracket" : "link",
                                             joint));
        declarations += fmt::format("    parameter {} {} \"{}\";\n", p.qualified, links.back(),
                                    flange ? std::string("the end-effector flange")
                                           : fmt::format("joint {} to joint {}", joint, joint + 1));
    }
    std::size_t n = drives.size();
    // the housing of drive i + 1 moves with segment i; the last segment carries none
    std::string mH = "{", cHo = "{", IHo = "{";
    for (std::size_t i = 1; i <= n; ++i) {
        std::string sep = i > 1 ? ", " : "";
        if (i < n) {
            mH += sep + drives[i] + ".m";
            cHo += sep + drives[i] + ".r_CM";
            IHo += sep + drives[i] + ".I";
        } else {
            mH += sep + "0";
            cHo += sep + "zeros(3)";
            IHo += sep + "zeros(3, 3)";
        }
    }
    mH += "}";
    cHo += "}";
    IHo += "}";
    std::string out;
    out += fmt::format("// {}: assembled by `lbrm assemble` from the construction kit, base to "
                       "flange:\n//   {}\n",
                       name, list);
    out += "// The parts are record parameters of `Arm`; their geometry, masses and drive data\n"
           "// make the description table and the drive arrays of Lbrm.Robots.Arms.DrivenArm, as\n"
           "// Lbrm.Robots.Arms.Lbr3 does. Segment i moves with joint i: the link after drive i\n"
           "// and the housing of drive i + 1, mounted at the link's output marker.\n";
    out += fmt::format("//   lbrm run {}.lbr                     every joint point to point\n", name);
    out += fmt::format("//   lbrm export {}.lbr --format ik-json\n", name);
    out += fmt::format("model {} \"a {}-joint arm assembled from the kit, moving point to point\"\n",
                       name, n);
    out += fmt::format("  model Arm \"{}\"\n", list);
    out += declarations;
    out += fmt::format("    extends Lbrm.Robots.Arms.DrivenArm(n = {},\n", n);
    out += fmt::format("      r = {},\n      R = {},\n", array_of(links, "r"), array_of(links, "R"));
    out += fmt::format("      m = {{mL[i] + mH[i] for i in 1:{}}},\n", n);
    out += fmt::format("      r_CM = {{(mL[i] * cL[i, :] + mH[i] * cH[i, :]) / (mL[i] + mH[i]) "
                       "for i in 1:{}}},\n",
                       n);
    out += "      I = {IL[i, :, :] + RL[i, :, :] * IHo[i, :, :] * transpose(RL[i, :, :]) +\n"
           "        mL[i] * (dL[i, :] * dL[i, :] * identity(3) - outerProduct(dL[i, :], dL[i, :])) +\n"
           "        mH[i] * (dH[i, :] * dH[i, :] * identity(3) - outerProduct(dH[i, :], dH[i, :]))\n";
    out += fmt::format("        for i in 1:{}}},\n", n);
    const char* fields[] = {"ratio", "k", "R_winding", "L_winding", "J_motor", "i_max", "v_max",
                            "c", "d", "tau_c", "d_v", "tau_hold", "phi_max", "w_max", "tau_max"};
    for (std::size_t f = 0; f < std::size(fields); ++f)
        out += fmt::format("      {} = {}{}\n", fields[f], array_of(drives, fields[f]),
                           f + 1 < std::size(fields) ? "," : ");");
    out += fmt::format("    final parameter Lbrm.Units.Mass m_robot = m_total + {}.m\n"
                       "      \"weight of the robot (the moving mass and joint 1's drive unit on "
                       "the base)\";\n",
                       drives[0]);
    out += "  protected\n";
    out += fmt::format("    parameter Real mL[{}] = {};\n", n, array_of(links, "m"));
    out += fmt::format("    parameter Real cL[{}, 3] = {};\n", n, array_of(links, "r_CM"));
    out += fmt::format("    parameter Real IL[{}, 3, 3] = {};\n", n, array_of(links, "I"));
    out += fmt::format("    parameter Real RL[{}, 3, 3] = {};\n", n, array_of(links, "R"));
    out += fmt::format("    parameter Real rL[{}, 3] = {};\n", n, array_of(links, "r"));
    out += fmt::format("    parameter Real mH[{}] = {};\n", n, mH);
    out += fmt::format("    parameter Real cHo[{}, 3] = {};\n", n, cHo);
    out += fmt::format("    parameter Real IHo[{}, 3, 3] = {};\n", n, IHo);
    out += fmt::format("    parameter Real cH[{0}, 3] = {{rL[i, :] + RL[i, :, :] * cHo[i, :] for i in "
                       "1:{0}}};\n",
                       n);
    out += fmt::format("    parameter Real cS[{0}, 3] = {{(mL[i] * cL[i, :] + mH[i] * cH[i, :]) / "
                       "(mL[i] + mH[i]) for i in 1:{0}}};\n",
                       n);
    out += fmt::format("    parameter Real dL[{0}, 3] = {{cL[i, :] - cS[i, :] for i in 1:{0}}};\n", n);
    out += fmt::format("    parameter Real dH[{0}, 3] = {{cH[i, :] - cS[i, :] for i in 1:{0}}};\n", n);
    out += "  end Arm;\n\n";
    // the task: from rest at zero to a third of each joint's range (signs alternating), and hold
    std::string q_end = "{";
    for (std::size_t i = 0; i < n; ++i)
        q_end += fmt::format("{}{}{}", i ? ", " : "", i % 2 ? "-" : "",
                             fmt::format("{:.3g}", parts[2 * i].phi_max / 3));
    q_end += "}";
    out += fmt::format("  parameter Real q_begin[{0}] = zeros({0}) \"start pose (rad)\";\n", n);
    out += fmt::format("  parameter Real q_end[{}] = {} \"goal pose (rad)\";\n", n, q_end);
    out += "  inner Lbrm.Mechanics.World world(n = {0, 0, -1});\n";
    out += "  Arm arm(q_start = q_begin);\n";
    out += fmt::format("  Lbrm.Blocks.Sources.KinematicPTP2 path(q_begin = q_begin, q_end = q_end,\n"
                       "    qd_max = 0.8 * arm.w_max, qdd_max = fill(3, {}), startTime = 0.2);\n",
                       n);
    out += "equation\n"
           "  connect(world.frame_b, arm.frame_a);\n"
           "  connect(path.q, arm.q_ref);\n"
           "  connect(path.qd, arm.qd_ref);\n"
           "  connect(path.qdd, arm.qdd_ref);\n"
           "  annotation(experiment(StartTime = 0, StopTime = 3, Tolerance = 1e-6));\n";
    out += fmt::format("end {};\n", name);
    return out;
}

}  // namespace lbrm::robot
