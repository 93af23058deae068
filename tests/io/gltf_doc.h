// A glTF document built in a test (tests/io/gltf_test.cpp, gltf_untrusted_test.cpp):
// JSON with an embedded base64 buffer, so that each test shows the exact bytes a
// reader sees.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "io/mesh_io.h"

namespace gltf_test {

using nlohmann::json;
using solidkit::Errc;
using solidkit::Error;
using solidkit::Vec3;
using solidkit::io::Format;
using solidkit::io::ReadResult;

inline constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

inline std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
        const uint32_t v = b0 << 16 | b1 << 8 | b2;
        out += digits[v >> 18 & 63];
        out += digits[v >> 12 & 63];
        out += i + 1 < bytes.size() ? digits[v >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? digits[v & 63] : '=';
    }
    return out;
}

// A glTF document under construction: one buffer, bufferViews and accessors
// appended to it, nodes and meshes as JSON.
class Doc {
public:
    Doc() {
        j["asset"] = {{"version", "2.0"}};
        j["accessors"] = json::array();
        j["bufferViews"] = json::array();
        j["meshes"] = json::array();
        j["nodes"] = json::array();
    }

    // Appends raw values as a 4-byte-aligned bufferView; returns its index.
    template <class T>
    int view(const std::vector<T>& values, size_t stride = 0) {
        while (bin.size() % 4 != 0) bin.push_back(0);
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", values.size() * sizeof(T)}};
        if (stride != 0) v["byteStride"] = stride;
        const auto* p = reinterpret_cast<const unsigned char*>(values.data());
        bin.insert(bin.end(), p, p + values.size() * sizeof(T));
        j["bufferViews"].push_back(v);
        return static_cast<int>(j["bufferViews"].size() - 1);
    }

    int accessor(json a) {
        j["accessors"].push_back(std::move(a));
        return static_cast<int>(j["accessors"].size() - 1);
    }

    int accessor(int view_index, int component_type, size_t count, const char* type, bool normalized = false) {
        json a = {{"bufferView", view_index}, {"componentType", component_type}, {"count", count}, {"type", type}};
        if (normalized) a["normalized"] = true;
        return accessor(a);
    }

    int positions(const std::vector<Vec3>& points) {
        std::vector<float> xyz;
        for (const Vec3& p : points) xyz.insert(xyz.end(), {float(p.x), float(p.y), float(p.z)});
        return accessor(view(xyz), kFloat, points.size(), "VEC3");
    }

    int floats(const std::vector<float>& values, const char* type, size_t components) {
        return accessor(view(values), kFloat, values.size() / components, type);
    }

    template <class T>
    int indices(const std::vector<T>& values, int component_type) {
        return accessor(view(values), component_type, values.size(), "SCALAR");
    }

    int mesh(json primitives, const std::string& name = "") {
        json m = {{"primitives", std::move(primitives)}};
        if (!name.empty()) m["name"] = name;
        j["meshes"].push_back(std::move(m));
        return static_cast<int>(j["meshes"].size() - 1);
    }

    int node(json n) {
        j["nodes"].push_back(std::move(n));
        return static_cast<int>(j["nodes"].size() - 1);
    }

    void scene(std::vector<int> roots) {
        j["scenes"] = json::array({json{{"nodes", roots}}});
        j["scene"] = 0;
    }

    // The document with its buffer embedded as a data: URI.
    std::string gltf() const {
        json out = j;
        out["buffers"] = json::array(
            {json{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
        return out.dump();
    }

    // The document with its buffer in a file named `uri` (written by the caller).
    std::string gltfExternal(const std::string& uri) const {
        json out = j;
        out["buffers"] = json::array({json{{"byteLength", bin.size()}, {"uri", uri}}});
        return out.dump();
    }

    json j;
    std::vector<unsigned char> bin;
};

inline const std::vector<Vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// One triangle (u16 indices) in mesh 0, instanced by node `node` at the root.
inline Doc triangleDoc(json node = json::object()) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int idx = d.indices(std::vector<uint16_t>{0, 1, 2}, kUShort);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}), "tri_mesh");
    node["mesh"] = 0;
    d.scene({d.node(node)});
    return d;
}

inline ReadResult read(const std::string& text, const std::filesystem::path& base_dir = {}) {
    return solidkit::io::readMeshFromMemory(text, Format::Gltf, "test.gltf", base_dir);
}

// Runs `f`; expects Error{InvalidInput} and returns its message ("" otherwise).
template <class F>
inline std::string invalidInput(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::InvalidInput) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no solidkit::Error thrown";
    return "";
}

inline bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

}  // namespace gltf_test
