// A GLB read in a test by its JSON and BIN chunks alone (nlohmann/json and the
// glTF 2.0 specification, sections GLB File Format and Accessors), not through
// solidkit's reader: the independent facts that tests of skins and of glTF
// output compare solidkit against (tests/io/skeleton_test.cpp,
// tests/cli/decompose_bones_cli_test.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace glb_facts {

struct Glb {
    nlohmann::json json;
    std::vector<unsigned char> bin;

    // Accessor `index` as numbers, `components` per element (normalised
    // integers mapped as the specification says; no sparse accessors).
    std::vector<double> accessor(int index, int* components = nullptr) const {
        const nlohmann::json& a = json["accessors"][static_cast<size_t>(index)];
        if (a.contains("sparse")) throw std::runtime_error("glb_facts: sparse accessors are not read");
        const std::string type = a["type"];
        const int n = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : type == "MAT4" ? 16 : 0;
        if (n == 0) throw std::runtime_error("glb_facts: accessor type " + type);
        if (components) *components = n;
        const int ct = a["componentType"];
        const size_t size = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1;
        const bool normalized = a.value("normalized", false);
        const size_t count = a["count"];
        const nlohmann::json& view = json["bufferViews"][static_cast<size_t>(a["bufferView"].get<int>())];
        const size_t stride = view.value("byteStride", size_t{0}) != 0 ? view["byteStride"].get<size_t>() : size * static_cast<size_t>(n);
        const size_t base = view.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0});
        std::vector<double> out;
        for (size_t i = 0; i < count; ++i)
            for (size_t c = 0; c < static_cast<size_t>(n); ++c) {
                const unsigned char* p = bin.data() + base + i * stride + c * size;
                double v = 0;
                if (ct == 5126) {
                    float f;
                    std::memcpy(&f, p, 4);
                    v = f;
                } else if (ct == 5125) {
                    uint32_t u;
                    std::memcpy(&u, p, 4);
                    v = u;
                } else if (ct == 5123) {
                    uint16_t u;
                    std::memcpy(&u, p, 2);
                    v = normalized ? u / 65535.0 : u;
                } else if (ct == 5121) {
                    v = normalized ? *p / 255.0 : *p;
                } else {
                    throw std::runtime_error("glb_facts: component type " + std::to_string(ct));
                }
                out.push_back(v);
            }
        return out;
    }

    // Each node's parent (-1: none).
    std::vector<int> parents() const {
        std::vector<int> out(json["nodes"].size(), -1);
        for (size_t i = 0; i < json["nodes"].size(); ++i)
            for (int c : json["nodes"][i].value("children", std::vector<int>{})) out[static_cast<size_t>(c)] = static_cast<int>(i);
        return out;
    }
};

inline Glb readGlb(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    const std::string b = s.str();
    auto u32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, b.data() + at, 4);
        return v;
    };
    if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) throw std::runtime_error("glb_facts: not a GLB: " + path);
    Glb glb;
    const uint32_t json_length = u32(12);
    glb.json = nlohmann::json::parse(b.substr(20, json_length));
    const size_t bin_at = 20 + json_length;
    if (bin_at + 8 <= b.size()) {
        const uint32_t bin_length = u32(bin_at);
        glb.bin.assign(b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8),
                       b.begin() + static_cast<std::ptrdiff_t>(bin_at + 8 + bin_length));
    }
    return glb;
}

// A column-major 4x4 matrix applied to a point.
inline std::array<double, 3> apply(const double* m, const std::array<double, 3>& p) {
    return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
            m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

// The skin of the first skinned node of a GLB, as the file states it.
struct SkinFacts {
    std::vector<int> joint_nodes;          // skin.joints
    std::vector<std::string> names;        // node names, "node<N>" where a node has none (solidkit's documented name)
    std::vector<std::optional<size_t>> parent;  // index of the parent joint, when the parent node is a joint
    std::vector<std::array<double, 16>> inverse_bind;  // identity when the skin has none
    std::vector<std::array<double, 3>> positions;       // POSITION of the skinned mesh's primitives, in order
    std::vector<std::array<double, 4>> joints, weights;  // JOINTS_0, WEIGHTS_0
};

inline SkinFacts skinFacts(const Glb& glb) {
    SkinFacts f;
    const nlohmann::json& nodes = glb.json["nodes"];
    size_t skinned = nodes.size();
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].contains("skin") && nodes[i].contains("mesh")) {
            skinned = i;
            break;
        }
    if (skinned == nodes.size()) throw std::runtime_error("glb_facts: no skinned node");
    const nlohmann::json& skin = glb.json["skins"][static_cast<size_t>(nodes[skinned]["skin"].get<int>())];
    f.joint_nodes = skin["joints"].get<std::vector<int>>();
    const std::vector<int> parents = glb.parents();
    for (int j : f.joint_nodes) {
        const std::string name = nodes[static_cast<size_t>(j)].value("name", std::string{});
        f.names.push_back(name.empty() ? "node" + std::to_string(j) : name);
        std::optional<size_t> parent;
        for (size_t k = 0; k < f.joint_nodes.size(); ++k)
            if (f.joint_nodes[k] == parents[static_cast<size_t>(j)]) parent = k;
        f.parent.push_back(parent);
    }
    f.inverse_bind.assign(f.joint_nodes.size(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    if (skin.contains("inverseBindMatrices")) {
        const std::vector<double> m = glb.accessor(skin["inverseBindMatrices"]);
        for (size_t k = 0; k < f.joint_nodes.size(); ++k)
            for (size_t e = 0; e < 16; ++e) f.inverse_bind[k][e] = m[k * 16 + e];
    }
    const nlohmann::json& mesh = glb.json["meshes"][static_cast<size_t>(nodes[skinned]["mesh"].get<int>())];
    for (const nlohmann::json& primitive : mesh["primitives"]) {
        const nlohmann::json& attributes = primitive["attributes"];
        const std::vector<double> p = glb.accessor(attributes["POSITION"]);
        const std::vector<double> j = glb.accessor(attributes["JOINTS_0"]);
        const std::vector<double> w = glb.accessor(attributes["WEIGHTS_0"]);
        for (size_t i = 0; i < p.size() / 3; ++i) {
            f.positions.push_back({p[i * 3], p[i * 3 + 1], p[i * 3 + 2]});
            f.joints.push_back({j[i * 4], j[i * 4 + 1], j[i * 4 + 2], j[i * 4 + 3]});
            f.weights.push_back({w[i * 4], w[i * 4 + 1], w[i * 4 + 2], w[i * 4 + 3]});
        }
    }
    return f;
}

}  // namespace glb_facts
