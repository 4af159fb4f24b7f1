// The glTF export read back as JSON (a small reader here: the project has no JSON library):
// the node transforms composed from frame_a reproduce frames() for random robots and joint
// values, the meshes' accessors hold what they declare, the animation's samplers are
// well-formed and follow the motion (the later row at an event), the .glb holds the same
// document, and bad input is refused with a message.
#include "runtime/robot/gltf_export.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/unit/robot/random_robot.hpp"
#include "tests/unit/temp_dir.hpp"

using namespace lbrm::robot;
using lbrm::robot::test::random_q;
using lbrm::robot::test::random_robot;

namespace {

// ---- a minimal JSON reader: enough for what write_gltf writes, strict about the grammar ----

struct Json {
    enum class Type { Null, Bool, Number, String, Array, Object } type = Type::Null;
    bool boolean = false;
    double number = 0;
    std::string string;
    std::vector<Json> array;
    std::map<std::string, Json> object;

    const Json& operator[](const std::string& key) const {
        auto it = object.find(key);
        if (type != Type::Object || it == object.end())
            throw std::runtime_error("no member `" + key + "`");
        return it->second;
    }
    const Json& operator[](std::size_t i) const { return array.at(i); }
    bool has(const std::string& key) const { return object.count(key) != 0; }
    std::size_t size() const { return type == Type::Array ? array.size() : object.size(); }
    int integer() const { return static_cast<int>(number); }
};

class JsonReader {
public:
    explicit JsonReader(const std::string& text) : s_(text) {}
    Json document() {
        Json v = value();
        space();
        if (i_ != s_.size()) fail("text after the document");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) {
        throw std::runtime_error("json at " + std::to_string(i_) + ": " + what);
    }
    void space() {
        while (i_ < s_.size() && std::strchr(" \t\r\n", s_[i_]) != nullptr) ++i_;
    }
    bool eat(char c) {
        space();
        if (i_ < s_.size() && s_[i_] == c) {
            ++i_;
            return true;
        }
        return false;
    }
    void expect(char c) {
        if (!eat(c)) fail(std::string("expected `") + c + "`");
    }
    std::string string_literal() {
        expect('"');
        std::string out;
        while (i_ < s_.size() && s_[i_] != '"') {
            char c = s_[i_++];
            if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
            if (c == '\\') {
                if (i_ >= s_.size()) fail("unterminated escape");
                char e = s_[i_++];
                if (e == 'u') {
                    if (i_ + 4 > s_.size()) fail("short \\u escape");
                    out += static_cast<char>(std::stoi(s_.substr(i_, 4), nullptr, 16));
                    i_ += 4;
                } else if (e == '"' || e == '\\' || e == '/') {
                    out += e;
                } else if (e == 'n') {
                    out += '\n';
                } else {
                    fail("unknown escape");
                }
            } else {
                out += c;
            }
        }
        expect('"');
        return out;
    }
    Json value() {
        space();
        if (i_ >= s_.size()) fail("unexpected end");
        Json v;
        char c = s_[i_];
        if (c == '{') {
            v.type = Json::Type::Object;
            ++i_;
            if (eat('}')) return v;
            do {
                space();
                std::string key = string_literal();
                expect(':');
                if (!v.object.emplace(key, value()).second) fail("duplicate key " + key);
            } while (eat(','));
            expect('}');
        } else if (c == '[') {
            v.type = Json::Type::Array;
            ++i_;
            if (eat(']')) return v;
            do v.array.push_back(value());
            while (eat(','));
            expect(']');
        } else if (c == '"') {
            v.type = Json::Type::String;
            v.string = string_literal();
        } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
            v.type = Json::Type::Bool;
            v.boolean = s_[i_] == 't';
            i_ += v.boolean ? 4 : 5;
        } else if (s_.compare(i_, 4, "null") == 0) {
            i_ += 4;
        } else {
            std::size_t end = i_;
            while (end < s_.size() && std::strchr("+-0123456789.eE", s_[end]) != nullptr) ++end;
            if (end == i_) fail("unexpected character");
            v.type = Json::Type::Number;
            v.number = std::stod(s_.substr(i_, end - i_));  // strtod: correctly rounded
            i_ = end;
        }
        return v;
    }

    const std::string& s_;
    std::size_t i_ = 0;
};

std::string base64_decode(const std::string& text) {
    auto digit = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        int d = digit(c);
        if (d < 0) FAIL("not base64: " << c);
        acc = (acc << 6) | static_cast<std::uint32_t>(d);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out += static_cast<char>((acc >> bits) & 0xff);
        }
    }
    return out;
}

// ---- the document's parts ----

struct Gltf {
    Json doc;
    std::string bin;

    explicit Gltf(const std::string& text) : doc(JsonReader(text).document()) {
        const std::string prefix = "data:application/octet-stream;base64,";
        const std::string& uri = doc["buffers"][0]["uri"].string;
        REQUIRE(uri.compare(0, prefix.size(), prefix) == 0);
        bin = base64_decode(uri.substr(prefix.size()));
        REQUIRE(bin.size() == static_cast<std::size_t>(doc["buffers"][0]["byteLength"].number));
        parent_ = parents();
    }

    int node(const std::string& name) const {
        const Json& nodes = doc["nodes"];
        for (std::size_t i = 0; i < nodes.size(); ++i)
            if (nodes[i]["name"].string == name) return static_cast<int>(i);
        FAIL("no node " << name);
        return -1;
    }
    std::vector<int> parents() const {
        const Json& nodes = doc["nodes"];
        std::vector<int> parent(nodes.size(), -1);
        bool tree = true;
        for (std::size_t i = 0; i < nodes.size(); ++i)
            if (nodes[i].has("children"))
                for (const Json& c : nodes[i]["children"].array) {
                    auto k = static_cast<std::size_t>(c.integer());
                    tree = tree && k < nodes.size() && parent[k] == -1;
                    if (k < nodes.size()) parent[k] = static_cast<int>(i);
                }
        REQUIRE(tree);  // every node has at most one parent
        return parent;
    }
    Eigen::Isometry3d local(int i) const {
        const Json& n = doc["nodes"][static_cast<std::size_t>(i)];
        REQUIRE(!n.has("matrix"));
        const Json &t = n["translation"], &r = n["rotation"];
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.translation() = Eigen::Vector3d(t[0].number, t[1].number, t[2].number);
        Eigen::Quaterniond q(r[3].number, r[0].number, r[1].number, r[2].number);
        CHECK(std::abs(q.norm() - 1) < 1e-15);
        T.linear() = q.toRotationMatrix();
        return T;
    }
    /// Node `i` in frame_a: the local transforms composed up to frame_a.
    Eigen::Isometry3d in_frame_a(int i) const {
        const int frame_a = node("frame_a");
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        for (int k = i; k != frame_a; k = parent_[static_cast<std::size_t>(k)]) {
            REQUIRE(k >= 0);
            T = local(k) * T;
        }
        return T;
    }
    /// The floats of accessor `a`.
    std::vector<float> floats(int a) const {
        const Json& acc = doc["accessors"][static_cast<std::size_t>(a)];
        REQUIRE(acc["componentType"].integer() == 5126);
        const Json& view =
            doc["bufferViews"][static_cast<std::size_t>(acc["bufferView"].integer())];
        const std::map<std::string, std::size_t> width = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}};
        std::size_t n =
            static_cast<std::size_t>(acc["count"].number) * width.at(acc["type"].string);
        REQUIRE(n * 4 <= static_cast<std::size_t>(view["byteLength"].number));
        std::vector<float> out(n);
        std::size_t offset = static_cast<std::size_t>(view["byteOffset"].number);
        REQUIRE(offset % 4 == 0);
        REQUIRE(offset + 4 * n <= bin.size());
        std::memcpy(out.data(), bin.data() + offset, 4 * n);
        return out;
    }

private:
    std::vector<int> parent_;
};

double distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

Motion sample_motion(const RobotDescription& robot, std::mt19937& rng, int rows, int event_row) {
    Motion m;
    for (int k = 0; k < rows; ++k) {
        m.times.push_back(0.5 + 0.02 * k);
        m.q.push_back(random_q(rng, robot.dof()));
        if (k == event_row) {
            m.times.push_back(m.times.back());
            m.q.push_back(random_q(rng, robot.dof()));
        }
    }
    return m;
}

}  // namespace

TEST_CASE("gltf: the nodes composed from frame_a reproduce frames() to 1e-12") {
    std::mt19937 rng(8);
    for (int trial = 0; trial < 60; ++trial) {
        RobotDescription robot = random_robot(rng);
        Eigen::VectorXd q = random_q(rng, robot.dof());
        std::string error;
        auto text = write_gltf(robot, q, std::nullopt, error);
        REQUIRE_MESSAGE(text, error);
        Gltf g(*text);
        const auto expected = frames(robot, q);
        const std::size_t n = robot.dof();
        for (std::size_t i = 0; i < n; ++i) {
            CHECK(distance(g.in_frame_a(g.node("joint" + std::to_string(i + 1))), expected[i]) <
                  1e-12);
            CHECK(g.doc["nodes"][static_cast<std::size_t>(g.node("joint" + std::to_string(i + 1)))]
                       ["extras"]["joint"]
                           .string == robot.joints[i].name);
        }
        CHECK(distance(g.in_frame_a(g.node("joint" + std::to_string(n) + "_link")), expected[n]) <
              1e-12);
        CHECK(distance(g.in_frame_a(g.node("flange")), expected[n]) < 1e-12);
        CHECK(g.doc["scenes"][0]["nodes"].size() == 1);
        CHECK(g.doc["nodes"][0]["name"].string == "y_up");

        // every shape hangs below the node of its frame, where shapes.hpp places it
        const auto parent = g.parents();
        for (const Shape& s : robot_shapes(robot)) {
            int node = g.node(s.name);
            std::string frame = s.frame < 0 ? "frame_a"
                                : static_cast<std::size_t>(s.frame) < n
                                    ? "joint" + std::to_string(s.frame + 1)
                                    : "joint" + std::to_string(n) + "_link";
            CHECK(parent[static_cast<std::size_t>(node)] == g.node(frame));
            Eigen::Isometry3d frame_pose = s.frame < 0
                                               ? Eigen::Isometry3d::Identity()
                                               : expected[static_cast<std::size_t>(s.frame)];
            CHECK(distance(g.in_frame_a(node), frame_pose * s.transform) < 1e-12);
        }
    }
}

TEST_CASE("gltf: meshes declare the counts and bounds of their data") {
    std::mt19937 rng(3);
    RobotDescription robot = random_robot(rng);
    std::string error;
    auto text = write_gltf(robot, random_q(rng, robot.dof()), std::nullopt, error);
    REQUIRE(text);
    Gltf g(*text);
    const auto shapes = robot_shapes(robot);
    REQUIRE(g.doc["meshes"].size() == shapes.size());
    for (std::size_t m = 0; m < shapes.size(); ++m) {
        const Json& prim = g.doc["meshes"][m]["primitives"][0];
        int pos = prim["attributes"]["POSITION"].integer();
        int nor = prim["attributes"]["NORMAL"].integer();
        std::vector<float> p = g.floats(pos), nv = g.floats(nor);
        REQUIRE(p.size() == nv.size());
        const Json& acc = g.doc["accessors"][static_cast<std::size_t>(pos)];
        for (std::size_t k = 0; k < 3; ++k) {
            float lo = p[k], hi = p[k];
            for (std::size_t v = k; v < p.size(); v += 3) {
                lo = std::min(lo, p[v]);
                hi = std::max(hi, p[v]);
            }
            CHECK(acc["min"][k].number == static_cast<double>(lo));
            CHECK(acc["max"][k].number == static_cast<double>(hi));
        }
        // the bounds are the shape's size: the mesh is centered on the shape's origin
        const Shape& s = shapes[m];
        double extent_z = acc["max"][2].number - acc["min"][2].number;
        double expected_z = s.kind == ShapeKind::Sphere ? 2 * s.size.x() : s.size.z();
        CHECK(extent_z == doctest::Approx(expected_z).epsilon(1e-6));
        double worst_normal = 0;
        for (std::size_t v = 0; v < nv.size(); v += 3)
            worst_normal =
                std::max(worst_normal, std::abs(std::hypot(nv[v], nv[v + 1], nv[v + 2]) - 1.0));
        CHECK(worst_normal < 1e-6);
        CHECK(g.doc["accessors"][static_cast<std::size_t>(prim["indices"].integer())]["count"]
                      .integer() %
                  3 ==
              0);
        int material = prim["material"].integer();
        const Json& color = g.doc["materials"][static_cast<std::size_t>(material)]
                                 ["pbrMetallicRoughness"]["baseColorFactor"];
        CHECK(color[0].number == s.color.x());
        CHECK(color[2].number == s.color.z());
    }
}

TEST_CASE("gltf: the animation has one increasing input and one channel per joint") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 10; ++trial) {
        RobotDescription robot = random_robot(rng);
        const int rows = 40, event_row = 17;
        Motion motion = sample_motion(robot, rng, rows, event_row);
        std::string error;
        auto text = write_gltf(robot, motion.q.front(), motion, error);
        REQUIRE_MESSAGE(text, error);
        Gltf g(*text);
        REQUIRE(g.doc["animations"].size() == 1);
        const Json& anim = g.doc["animations"][0];
        REQUIRE(anim["channels"].size() == robot.dof());
        REQUIRE(anim["samplers"].size() == robot.dof());
        for (std::size_t i = 0; i < robot.dof(); ++i) {
            const Json& channel = anim["channels"][i];
            const Json& sampler =
                anim["samplers"][static_cast<std::size_t>(channel["sampler"].integer())];
            const bool revolute = robot.joints[i].type == JointType::Revolute;
            CHECK(channel["target"]["node"].integer() == g.node("joint" + std::to_string(i + 1)));
            CHECK(channel["target"]["path"].string == (revolute ? "rotation" : "translation"));
            CHECK(sampler["interpolation"].string == "LINEAR");
            int in = sampler["input"].integer(), out = sampler["output"].integer();
            std::vector<float> t = g.floats(in), v = g.floats(out);
            // the event's earlier row is dropped: one time fewer than rows
            REQUIRE(t.size() == static_cast<std::size_t>(rows));
            CHECK(v.size() == t.size() * (revolute ? 4 : 3));
            CHECK(t.front() == 0.0f);
            for (std::size_t k = 1; k < t.size(); ++k) CHECK(t[k] > t[k - 1]);
            const Json& input = g.doc["accessors"][static_cast<std::size_t>(in)];
            CHECK(input["min"][0].number == static_cast<double>(t.front()));
            CHECK(input["max"][0].number == static_cast<double>(t.back()));
            CHECK(
                !g.doc["bufferViews"][static_cast<std::size_t>(input["bufferView"].integer())].has(
                    "target"));
            // each key is the joint's motion at its row; at the event the later row
            for (std::size_t k = 0; k < t.size(); ++k) {
                std::size_t row = k <= static_cast<std::size_t>(event_row) ? k : k + 1;
                if (k == static_cast<std::size_t>(event_row)) row = k + 1;
                double qi = motion.q[row][static_cast<Eigen::Index>(i)];
                CHECK(t[k] == static_cast<float>(motion.times[row] - motion.times.front()));
                Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
                if (revolute)
                    T.linear() =
                        Eigen::Quaterniond(v[4 * k + 3], v[4 * k], v[4 * k + 1], v[4 * k + 2])
                            .normalized()
                            .toRotationMatrix();
                else
                    T.translation() = Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
                CHECK(distance(T, joint_motion(robot.joints[i], qi)) < 1e-6);
            }
        }
    }
}

TEST_CASE("gltf: the .glb holds the same document and the buffer in its BIN chunk") {
    std::mt19937 rng(5);
    RobotDescription robot = random_robot(rng);
    Motion motion = sample_motion(robot, rng, 5, -1);
    std::string error;
    auto text = write_gltf(robot, motion.q.front(), motion, error);
    auto glb = write_glb(robot, motion.q.front(), motion, error);
    REQUIRE(text);
    REQUIRE(glb);
    auto u32 = [&](std::size_t at) {
        std::uint32_t x;
        REQUIRE(at + 4 <= glb->size());
        std::memcpy(&x, glb->data() + at, 4);
        return x;
    };
    CHECK(glb->compare(0, 4, "glTF") == 0);
    CHECK(u32(4) == 2);
    CHECK(u32(8) == glb->size());
    std::uint32_t json_length = u32(12);
    CHECK(json_length % 4 == 0);
    CHECK(u32(16) == 0x4E4F534Au);
    Json doc = JsonReader(glb->substr(20, json_length)).document();
    std::size_t bin_at = 20 + json_length;
    CHECK(u32(bin_at + 4) == 0x004E4942u);
    std::string bin = glb->substr(bin_at + 8, u32(bin_at));
    Gltf g(*text);
    CHECK(!doc["buffers"][0].has("uri"));
    CHECK(bin.substr(0, g.bin.size()) == g.bin);
    CHECK(doc["nodes"].size() == g.doc["nodes"].size());
    CHECK(doc["nodes"][3]["rotation"][2].number == g.doc["nodes"][3]["rotation"][2].number);
}

TEST_CASE("gltf: bad input is refused with a message") {
    std::mt19937 rng(1);
    RobotDescription robot = random_robot(rng);
    const std::size_t n = robot.dof();
    Eigen::VectorXd q = random_q(rng, n);
    std::string error;
    CHECK(!write_gltf(robot, random_q(rng, n + 1), std::nullopt, error));
    CHECK(error.find("joint values") != std::string::npos);

    Eigen::VectorXd nan_q = q;
    nan_q[0] = std::nan("");
    CHECK(!write_gltf(robot, nan_q, std::nullopt, error));
    CHECK(error.find("not finite") != std::string::npos);

    Motion back{{0, 1, 0.5}, {q, q, q}};
    CHECK(!write_gltf(robot, q, back, error));
    CHECK(error.find("decreases at instant 3") != std::string::npos);
    Motion still{{1, 1}, {q, q}};
    CHECK(!write_glb(robot, q, still, error));
    CHECK(error.find("two distinct times") != std::string::npos);
    Motion tiny{{0, 1e-60}, {q, q}};  // distinct doubles, one float32
    CHECK(!write_gltf(robot, q, tiny, error));
    CHECK(error.find("float32") != std::string::npos);
    Motion ragged{{0, 1}, {q, random_q(rng, n + 2)}};
    CHECK(!write_gltf(robot, q, ragged, error));
    CHECK(error.find("instant 2") != std::string::npos);

    RobotDescription bent = robot;
    bent.joints[0].R(0, 0) += 0.1;
    CHECK(!write_gltf(bent, q, std::nullopt, error));
    CHECK(error.find("orthonormal") != std::string::npos);

    lbrm::test::TempDir dir("gltf_test");
    CHECK(!save_gltf(dir.file("robot.obj"), robot, q, std::nullopt, error));
    CHECK(error.find(".gltf or .glb") != std::string::npos);
    CHECK(!save_gltf(dir.file("no/such/folder/robot.gltf"), robot, q, std::nullopt, error));
    CHECK(error.find("cannot write") != std::string::npos);
    REQUIRE(save_gltf(dir.file("robot.glb"), robot, q, std::nullopt, error));
    CHECK(std::filesystem::file_size(dir.file("robot.glb")) ==
          write_glb(robot, q, std::nullopt, error)->size());
}

TEST_CASE("gltf: the shapes follow the documented rule") {
    RobotDescription robot;
    robot.r_base = Eigen::Vector3d(0, 0, 0.5);
    Joint a, b;
    a.r = Eigen::Vector3d(0, 0, -1.5);  // anti-parallel to z
    b.type = JointType::Prismatic;      // zero offset: no link shape
    robot.joints = {a, b};
    const double rho = 0.03 * 2.0;
    CHECK(link_radius(robot) == doctest::Approx(rho));
    auto shapes = robot_shapes(robot);
    std::vector<std::string> names;
    for (const Shape& s : shapes) names.push_back(s.name);
    CHECK(names == std::vector<std::string>{"base_plate", "base_link", "joint1_drive", "link1",
                                            "joint2_drive", "flange"});
    const Shape& link1 = shapes[3];
    CHECK(link1.kind == ShapeKind::Cylinder);
    CHECK(link1.size.z() == doctest::Approx(1.5));
    CHECK(link1.size.x() == doctest::Approx(rho));
    CHECK((link1.transform.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm() <
          1e-12);
    CHECK((link1.transform.translation() - Eigen::Vector3d(0, 0, -0.75)).norm() < 1e-12);
    CHECK(shapes[4].kind == ShapeKind::Box);  // a prismatic drive
    CHECK(shapes[5].frame == 2);
    // tiny and huge robots keep the clamped radius
    robot.r_base.setZero();
    robot.joints[0].r = Eigen::Vector3d(0.01, 0, 0);
    CHECK(link_radius(robot) == 0.01);
    robot.joints[0].r = Eigen::Vector3d(100, 0, 0);
    CHECK(link_radius(robot) == 0.1);
}

TEST_CASE("gltf: the same input writes the same bytes") {
    std::mt19937 rng(21);
    RobotDescription robot = random_robot(rng);
    Eigen::VectorXd q = random_q(rng, robot.dof());
    Motion motion = sample_motion(robot, rng, 7, 3);
    std::string error;
    auto a = write_gltf(robot, q, motion, error), b = write_gltf(robot, q, motion, error);
    REQUIRE(a);
    CHECK(*a == *b);
}
