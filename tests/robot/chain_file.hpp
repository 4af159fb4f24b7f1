// A serial robot chain as tests/robot/urdf_chain.py writes it (the format is in that script's
// docstring): segments from the base link to the tip, each a joint (type, origin, axis) and the
// inertial of its child link, exactly as the URDF states them (rpy angles not yet applied).
// Header-only and std-only, so that the KDL cross-check (tests/robot) and the hand-coded peer
// (tests/bench/robot_dynamics_peer) read the same files the same way.
#pragma once

#include <array>
#include <cstddef>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lbrm::robot {

enum class JointType { revolute, prismatic, fixed };  // continuous reads as revolute

struct Segment {
    std::string joint, child;
    JointType type = JointType::fixed;
    std::array<double, 3> xyz{}, rpy{};  ///< joint frame in the parent link frame (m, rad)
    std::array<double, 3> axis{1, 0, 0};  ///< in the joint frame
    std::array<double, 3> com_xyz{}, com_rpy{};  ///< inertial frame in the link frame
    double mass = 0;  ///< kg
    std::array<double, 6> inertia{};  ///< ixx ixy ixz iyy iyz izz about the CM (kg m^2)
    std::optional<std::array<double, 2>> limit;  ///< lower, upper (rad or m), if given
};

struct Chain {
    std::string name, base, tip;
    std::vector<Segment> segments;
    /// Movable joints (the length of q).
    std::size_t dof() const {
        std::size_t n = 0;
        for (const Segment& s : segments) n += s.type != JointType::fixed;
        return n;
    }
};

/// Reads a chain file; throws std::runtime_error("FILE:LINE: message") on bad input.
inline Chain read_chain(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    Chain chain;
    std::string line;
    int number = 0;
    auto fail = [&](const std::string& what) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": " + what);
    };
    auto numbers = [&](std::istringstream& fields, double* out, std::size_t count) {
        for (std::size_t i = 0; i < count; ++i)
            if (!(fields >> out[i])) fail("expected " + std::to_string(count) + " numbers");
        std::string extra;
        if (fields >> extra) fail("unexpected `" + extra + "`");
    };
    bool have_chain = false;
    while (std::getline(in, line)) {
        ++number;
        if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream fields(line);
        std::string key;
        if (!(fields >> key)) continue;
        if (key == "chain") {
            if (!(fields >> chain.name >> chain.base >> chain.tip)) fail("expected NAME BASE TIP");
            have_chain = true;
            continue;
        }
        if (!have_chain) fail("expected the `chain` line first");
        if (key == "segment") {
            Segment s;
            std::string type;
            if (!(fields >> s.joint >> type >> s.child)) fail("expected JOINT TYPE CHILD");
            if (type == "revolute" || type == "continuous") s.type = JointType::revolute;
            else if (type == "prismatic") s.type = JointType::prismatic;
            else if (type == "fixed") s.type = JointType::fixed;
            else fail("unknown joint type `" + type + "`");
            chain.segments.push_back(s);
            continue;
        }
        if (chain.segments.empty()) fail("`" + key + "` before the first `segment`");
        Segment& s = chain.segments.back();
        if (key == "origin") {
            double v[6];
            numbers(fields, v, 6);
            s.xyz = {v[0], v[1], v[2]};
            s.rpy = {v[3], v[4], v[5]};
        } else if (key == "axis") {
            numbers(fields, s.axis.data(), 3);
        } else if (key == "limit") {
            double v[2];
            numbers(fields, v, 2);
            if (!(v[0] <= v[1])) fail("expected `limit LOWER UPPER` with LOWER <= UPPER");
            s.limit = std::array<double, 2>{v[0], v[1]};
        } else if (key == "inertial") {
            double v[13];
            numbers(fields, v, 13);
            s.com_xyz = {v[0], v[1], v[2]};
            s.com_rpy = {v[3], v[4], v[5]};
            s.mass = v[6];
            for (int i = 0; i < 6; ++i) s.inertia[i] = v[7 + i];
        } else {
            fail("unknown record `" + key + "`");
        }
    }
    if (!have_chain) throw std::runtime_error(path + ": no `chain` line");
    return chain;
}

/// Rows of numbers, one vector per non-empty line (`#` comments allowed).
inline std::vector<std::vector<double>> read_rows(std::istream& in) {
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
        std::istringstream fields(line);
        std::vector<double> row;
        double v;
        while (fields >> v) row.push_back(v);
        if (!fields.eof())
            throw std::runtime_error("row " + std::to_string(rows.size() + 1) + ": not a number");
        if (!row.empty()) rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace lbrm::robot
