#include "runtime/robot/gltf_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace lbrm::robot {

namespace {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kSegments = 32, kStacks = 16;

struct Mesh {
    std::vector<float> positions, normals;  // xyz per vertex
    std::vector<std::uint32_t> indices;     // three per triangle

    std::uint32_t vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
        auto index = static_cast<std::uint32_t>(positions.size() / 3);
        Eigen::Vector3d u = n.normalized();
        for (int k = 0; k < 3; ++k) {
            positions.push_back(static_cast<float>(p[k]));
            normals.push_back(static_cast<float>(u[k]));
        }
        return index;
    }
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        indices.insert(indices.end(), {a, b, c});
    }
};

// The triangles are counter-clockwise seen from outside (glTF's front faces).
Mesh cylinder(double radius, double length) {
    Mesh m;
    const double h = length / 2;
    auto ring = [&](double z, const Eigen::Vector3d* normal) {
        std::uint32_t first = 0;
        for (int k = 0; k < kSegments; ++k) {
            double a = 2 * std::numbers::pi * k / kSegments;
            Eigen::Vector3d radial(std::cos(a), std::sin(a), 0);
            std::uint32_t v =
                m.vertex(radius * radial + Eigen::Vector3d(0, 0, z), normal ? *normal : radial);
            if (k == 0) first = v;
        }
        return first;
    };
    std::uint32_t bottom = ring(-h, nullptr), top = ring(h, nullptr);
    for (std::uint32_t k = 0; k < kSegments; ++k) {
        std::uint32_t k1 = (k + 1) % kSegments;
        m.triangle(bottom + k, bottom + k1, top + k1);
        m.triangle(bottom + k, top + k1, top + k);
    }
    for (double sign : {1.0, -1.0}) {
        const Eigen::Vector3d n(0, 0, sign);
        std::uint32_t center = m.vertex(Eigen::Vector3d(0, 0, sign * h), n);
        std::uint32_t rim = ring(sign * h, &n);
        for (std::uint32_t k = 0; k < kSegments; ++k) {
            std::uint32_t k1 = (k + 1) % kSegments;
            if (sign > 0)
                m.triangle(center, rim + k, rim + k1);
            else
                m.triangle(center, rim + k1, rim + k);
        }
    }
    return m;
}

Mesh box(const Eigen::Vector3d& size) {
    Mesh m;
    const Eigen::Vector3d half = size / 2;
    for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {1.0, -1.0}) {
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = sign;
            // u x v = n, so the corners (-,-), (+,-), (+,+), (-,+) go counter-clockwise about n
            int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
            if (sign < 0) std::swap(iu, iv);
            Eigen::Vector3d u = Eigen::Vector3d::Unit(iu) * half[iu];
            Eigen::Vector3d v = Eigen::Vector3d::Unit(iv) * half[iv];
            Eigen::Vector3d c = n * half[axis];
            std::uint32_t a = m.vertex(c - u - v, n);
            m.vertex(c + u - v, n);
            m.vertex(c + u + v, n);
            m.vertex(c - u + v, n);
            m.triangle(a, a + 1, a + 2);
            m.triangle(a, a + 2, a + 3);
        }
    }
    return m;
}

Mesh sphere(double radius) {
    Mesh m;
    std::uint32_t north = m.vertex(Eigen::Vector3d(0, 0, radius), Eigen::Vector3d::UnitZ());
    std::uint32_t first_ring = north + 1;
    for (int i = 1; i < kStacks; ++i) {
        double phi = std::numbers::pi * i / kStacks;
        for (int k = 0; k < kSegments; ++k) {
            double a = 2 * std::numbers::pi * k / kSegments;
            Eigen::Vector3d n(std::sin(phi) * std::cos(a), std::sin(phi) * std::sin(a),
                              std::cos(phi));
            m.vertex(radius * n, n);
        }
    }
    std::uint32_t south = m.vertex(Eigen::Vector3d(0, 0, -radius), -Eigen::Vector3d::UnitZ());
    auto at = [&](int ring, std::uint32_t k) {
        return first_ring + static_cast<std::uint32_t>(ring) * kSegments + k % kSegments;
    };
    for (std::uint32_t k = 0; k < kSegments; ++k) {
        m.triangle(north, at(0, k), at(0, k + 1));
        for (int i = 0; i + 1 < kStacks - 1; ++i) {
            m.triangle(at(i, k), at(i + 1, k), at(i + 1, k + 1));
            m.triangle(at(i, k), at(i + 1, k + 1), at(i, k + 1));
        }
        m.triangle(south, at(kStacks - 2, k + 1), at(kStacks - 2, k));
    }
    return m;
}

Mesh triangulate(const Shape& s) {
    switch (s.kind) {
    case ShapeKind::Cylinder: return cylinder(s.size.x(), s.size.z());
    case ShapeKind::Box: return box(s.size);
    case ShapeKind::Sphere: return sphere(s.size.x());
    }
    return {};
}

/// A double that reads back as itself.
std::string num(double x) { return fmt::format("{:.17g}", x); }

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += static_cast<char>(c);
        } else if (c < 0x20) {
            out += fmt::format("\\u{:04x}", c);
        } else {
            out += static_cast<char>(c);
        }
    }
    return out + '"';
}

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 2]);
        out += digits[(n >> 18) & 63];
        out += digits[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[n & 63] : '=';
    }
    return out;
}

/// The JSON parts and the binary buffer as they are built.
class Document {
public:
    /// Appends `data` to the buffer (4-byte aligned) as a new buffer view; returns its index.
    int buffer_view(const void* data, std::size_t bytes, int target) {
        bin_.resize((bin_.size() + 3) / 4 * 4, '\0');
        std::string view =
            fmt::format("{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}", bin_.size(), bytes);
        if (target != 0) view += fmt::format(",\"target\":{}", target);
        buffer_views_.push_back(view + "}");
        bin_.append(static_cast<const char*>(data), bytes);
        return static_cast<int>(buffer_views_.size()) - 1;
    }

    /// A float accessor of `width` components per element ("SCALAR", "VEC3", "VEC4").
    int float_accessor(const std::vector<float>& values, int width, const char* type, int target,
                       bool bounds) {
        int view = buffer_view(values.data(), values.size() * sizeof(float), target);
        std::size_t count = values.size() / static_cast<std::size_t>(width);
        std::string a =
            fmt::format("{{\"bufferView\":{},\"componentType\":{},\"count\":{},\"type\":\"{}\"",
                        view, kFloat, count, type);
        if (bounds) {
            // the validator compares min/max with the float32 data: write the floats' values
            std::vector<float> lo(width, std::numeric_limits<float>::infinity()),
                hi(width, -std::numeric_limits<float>::infinity());
            for (std::size_t i = 0; i < values.size(); ++i) {
                auto k = i % static_cast<std::size_t>(width);
                lo[k] = std::min(lo[k], values[i]);
                hi[k] = std::max(hi[k], values[i]);
            }
            a += ",\"min\":" + list(lo) + ",\"max\":" + list(hi);
        }
        accessors_.push_back(a + "}");
        return static_cast<int>(accessors_.size()) - 1;
    }

    int index_accessor(const std::vector<std::uint32_t>& indices, std::uint32_t vertices) {
        int view;
        int type;
        if (vertices <= 65535) {  // 65535 is the primitive restart value, not an index
            std::vector<std::uint16_t> shorts(indices.begin(), indices.end());
            view = buffer_view(shorts.data(), shorts.size() * 2, kElementArrayBuffer);
            type = kUnsignedShort;
        } else {
            view = buffer_view(indices.data(), indices.size() * 4, kElementArrayBuffer);
            type = kUnsignedInt;
        }
        accessors_.push_back(fmt::format(
            "{{\"bufferView\":{},\"componentType\":{},\"count\":{},\"type\":\"SCALAR\"}}", view,
            type, indices.size()));
        return static_cast<int>(accessors_.size()) - 1;
    }

    static std::string list(const std::vector<float>& xs) {
        std::string s = "[";
        for (std::size_t i = 0; i < xs.size(); ++i)
            s += (i ? "," : "") + num(static_cast<double>(xs[i]));
        return s + "]";
    }

    const std::string& bin() const { return bin_; }
    const std::vector<std::string>& buffer_views() const { return buffer_views_; }
    const std::vector<std::string>& accessors() const { return accessors_; }

private:
    std::string bin_;
    std::vector<std::string> buffer_views_, accessors_;
};

std::string join(const std::vector<std::string>& items) {
    std::string s = "[";
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ",\n" : "\n") + items[i];
    return s + "\n]";
}

struct Node {
    std::string name;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    std::vector<int> children;
    int mesh = -1;
    std::string joint_name;  // extras
};

Node make_node(std::string name, const Eigen::Isometry3d& T) {
    Node n;
    n.name = std::move(name);
    n.translation = T.translation();
    n.rotation = Eigen::Quaterniond(T.linear()).normalized();
    return n;
}

std::string node_json(const Node& n) {
    const Eigen::Quaterniond& r = n.rotation;
    std::string s =
        fmt::format("{{\"name\":{},\"translation\":[{},{},{}],\"rotation\":[{},{},{},{}]",
                    quoted(n.name), num(n.translation.x()), num(n.translation.y()),
                    num(n.translation.z()), num(r.x()), num(r.y()), num(r.z()), num(r.w()));
    if (n.mesh >= 0) s += fmt::format(",\"mesh\":{}", n.mesh);
    if (!n.children.empty()) {
        s += ",\"children\":[";
        for (std::size_t i = 0; i < n.children.size(); ++i)
            s += fmt::format("{}{}", i ? "," : "", n.children[i]);
        s += "]";
    }
    if (!n.joint_name.empty()) s += ",\"extras\":{\"joint\":" + quoted(n.joint_name) + "}";
    return s + "}";
}

/// The JSON with `buffer_uri` as the buffer's uri (none for a .glb), and its binary buffer.
std::optional<std::pair<std::string, std::string>> build(const RobotDescription& robot,
                                                         const Eigen::VectorXd& q,
                                                         const std::optional<Motion>& motion,
                                                         bool embed, std::string& error) {
    if (std::string p = check_scene(robot, q, motion); !p.empty()) {
        error = p;
        return std::nullopt;
    }
    const std::size_t n = robot.dof();
    Document doc;
    std::vector<Node> nodes;

    // the chain: y_up 0, frame_a 1, base 2, joint i 3 + 2i, joint i's link 4 + 2i
    Eigen::Isometry3d y_up = Eigen::Isometry3d::Identity();
    y_up.linear() = Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()).matrix();
    nodes.push_back(make_node("y_up", y_up));
    nodes.push_back(make_node("frame_a", Eigen::Isometry3d::Identity()));
    nodes.push_back(make_node("base", base_transform(robot)));
    nodes[0].children.push_back(1);
    nodes[1].children.push_back(2);
    auto joint_node = [](std::size_t i) { return static_cast<int>(3 + 2 * i); };
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = robot.joints[i];
        nodes.push_back(make_node(fmt::format("joint{}", i + 1),
                                  joint_motion(j, q[static_cast<Eigen::Index>(i)])));
        nodes.back().joint_name = j.name;
        nodes.push_back(make_node(fmt::format("joint{}_link", i + 1), link_transform(j)));
        int parent = i == 0 ? 2 : joint_node(i - 1) + 1;
        nodes[static_cast<std::size_t>(parent)].children.push_back(joint_node(i));
        nodes[static_cast<std::size_t>(joint_node(i))].children.push_back(joint_node(i) + 1);
    }

    // shapes: a mesh and a node each, materials shared by color
    std::vector<std::string> meshes, materials;
    std::vector<Eigen::Vector3d> material_colors;
    for (const Shape& s : robot_shapes(robot)) {
        Mesh m = triangulate(s);
        int position = doc.float_accessor(m.positions, 3, "VEC3", kArrayBuffer, true);
        int normal = doc.float_accessor(m.normals, 3, "VEC3", kArrayBuffer, true);
        int index =
            doc.index_accessor(m.indices, static_cast<std::uint32_t>(m.positions.size() / 3));
        auto found = std::find(material_colors.begin(), material_colors.end(), s.color);
        int material = static_cast<int>(found - material_colors.begin());
        if (found == material_colors.end()) {
            material_colors.push_back(s.color);
            materials.push_back(
                fmt::format("{{\"name\":\"color{}\",\"pbrMetallicRoughness\":{{\"baseColorFactor\":"
                            "[{},{},{},1],"
                            "\"metallicFactor\":0,\"roughnessFactor\":0.6}}}}",
                            material, num(s.color.x()), num(s.color.y()), num(s.color.z())));
        }
        meshes.push_back(fmt::format(
            "{{\"name\":{},\"primitives\":[{{\"attributes\":{{\"POSITION\":{},\"NORMAL\":{}}},"
            "\"indices\":{},\"material\":{},\"mode\":4}}]}}",
            quoted(s.name), position, normal, index, material));
        Node node = make_node(s.name, s.transform);
        node.mesh = static_cast<int>(meshes.size()) - 1;
        int parent = s.frame < 0 ? 1
                     : static_cast<std::size_t>(s.frame) < n
                         ? joint_node(static_cast<std::size_t>(s.frame))
                         : joint_node(n - 1) + 1;
        nodes[static_cast<std::size_t>(parent)].children.push_back(static_cast<int>(nodes.size()));
        nodes.push_back(std::move(node));
    }

    // the animation: float32 times from 0, strictly increasing; at equal times the later row
    std::string animation;
    if (motion) {
        std::vector<float> times;
        std::vector<std::size_t> rows;
        const double t0 = motion->times.front();
        for (std::size_t k = 0; k < motion->times.size(); ++k) {
            auto t = static_cast<float>(motion->times[k] - t0);
            if (!times.empty() && !(t > times.back())) {
                rows.back() = k;
            } else {
                times.push_back(t);
                rows.push_back(k);
            }
        }
        if (times.size() < 2) {
            error = "the motion's times are too close together to tell apart in float32";
            return std::nullopt;
        }
        int input = doc.float_accessor(times, 1, "SCALAR", 0, true);
        std::vector<std::string> samplers, channels;
        for (std::size_t i = 0; i < n; ++i) {
            const Joint& j = robot.joints[i];
            const bool revolute = j.type == JointType::Revolute;
            std::vector<float> values;
            for (std::size_t k : rows) {
                double qi = motion->q[k][static_cast<Eigen::Index>(i)];
                if (revolute) {
                    // [0 0 sin(q/2) cos(q/2)]: continuous in q (no sign flips between rows)
                    values.insert(values.end(), {0.0f, 0.0f, static_cast<float>(std::sin(qi / 2)),
                                                 static_cast<float>(std::cos(qi / 2))});
                } else {
                    values.insert(values.end(), {0.0f, 0.0f, static_cast<float>(qi)});
                }
            }
            int output =
                doc.float_accessor(values, revolute ? 4 : 3, revolute ? "VEC4" : "VEC3", 0, false);
            samplers.push_back(fmt::format(
                "{{\"input\":{},\"output\":{},\"interpolation\":\"LINEAR\"}}", input, output));
            channels.push_back(
                fmt::format("{{\"sampler\":{},\"target\":{{\"node\":{},\"path\":\"{}\"}}}}", i,
                            joint_node(i), revolute ? "rotation" : "translation"));
        }
        animation = fmt::format(
            ",\n\"animations\":[{{\"name\":\"motion\",\"samplers\":{},"
            "\"channels\":{}}}]",
            join(samplers), join(channels));
    }

    std::vector<std::string> node_texts;
    for (const Node& node : nodes) node_texts.push_back(node_json(node));
    std::string buffer = fmt::format("{{\"byteLength\":{}", doc.bin().size());
    if (embed)
        buffer += ",\"uri\":\"data:application/octet-stream;base64," + base64(doc.bin()) + "\"";
    buffer += "}";

    std::string json = "{\n\"asset\":{\"version\":\"2.0\",\"generator\":\"lbrm\"";
    if (!robot.name.empty()) json += ",\"extras\":{\"robot\":" + quoted(robot.name) + "}";
    json += "},\n\"scene\":0,\n\"scenes\":[{\"name\":" +
            quoted(robot.name.empty() ? "robot" : robot.name) + ",\"nodes\":[0]}],\n";
    json += "\"nodes\":" + join(node_texts) + ",\n";
    json += "\"meshes\":" + join(meshes) + ",\n";
    json += "\"materials\":" + join(materials) + ",\n";
    json += "\"accessors\":" + join(doc.accessors()) + ",\n";
    json += "\"bufferViews\":" + join(doc.buffer_views()) + ",\n";
    json += "\"buffers\":[" + buffer + "]";
    json += animation + "\n}\n";
    return std::make_pair(std::move(json), doc.bin());
}

void append_u32(std::string& out, std::uint32_t x) {
    char b[4];
    std::memcpy(b, &x, 4);  // GLB is little-endian, as is every machine lbrm builds for
    out.append(b, 4);
}

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::optional<std::string> write_gltf(const RobotDescription& robot, const Eigen::VectorXd& q,
                                      const std::optional<Motion>& motion, std::string& error) {
    auto parts = build(robot, q, motion, true, error);
    if (!parts) return std::nullopt;
    return std::move(parts->first);
}

std::optional<std::string> write_glb(const RobotDescription& robot, const Eigen::VectorXd& q,
                                     const std::optional<Motion>& motion, std::string& error) {
    auto parts = build(robot, q, motion, false, error);
    if (!parts) return std::nullopt;
    auto& [json, bin] = *parts;
    json.resize((json.size() + 3) / 4 * 4, ' ');  // chunks are 4-byte aligned
    bin.resize((bin.size() + 3) / 4 * 4, '\0');
    std::string out;
    append_u32(out, 0x46546C67);  // "glTF"
    append_u32(out, 2);
    append_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    append_u32(out, static_cast<std::uint32_t>(json.size()));
    append_u32(out, 0x4E4F534A);  // "JSON"
    out += json;
    append_u32(out, static_cast<std::uint32_t>(bin.size()));
    append_u32(out, 0x004E4942);  // "BIN\0"
    out += bin;
    return out;
}

bool save_gltf(const std::string& path, const RobotDescription& robot, const Eigen::VectorXd& q,
               const std::optional<Motion>& motion, std::string& error) {
    std::optional<std::string> bytes;
    if (ends_with(path, ".gltf"))
        bytes = write_gltf(robot, q, motion, error);
    else if (ends_with(path, ".glb"))
        bytes = write_glb(robot, q, motion, error);
    else {
        error = fmt::format("`{}`: a glTF file ends in .gltf or .glb", path);
        return false;
    }
    if (!bytes) {
        error = fmt::format("`{}`: {}", path, error);
        return false;
    }
    return write_scene_file(path, *bytes, error);
}

}  // namespace lbrm::robot
