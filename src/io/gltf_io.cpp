// glTF 2.0 and GLB through tinygltf, which parses and serialises; the geometry is ours.
// (glTF 2.0 specification, sections Scenes, Meshes, Accessors, Skins.)
//
// Reading: 1. The JSON is checked first (gltf_json.cpp): glTF 1.0, required
// extensions solidkit cannot decode (Draco, meshopt) and wrong JSON types on the
// geometry path are refused. 2. tinygltf loads the JSON or GLB and its buffers
// (data: URIs, the BIN chunk, files under base_dir only); images are never
// decoded. 3. The default scene's trees are walked, transforms (matrix, or
// T * R * S) composed in double; each (node, mesh) pair becomes one Part.
// 4. Accessors are decoded here: bounds-checked, strided, normalised, sparse
// applied, each charged to one per-file budget (GltfLimits) before it is allocated.
// 5. Strips and fans become triangles in the specification's order; a mirroring
// transform flips the winding; normals use the inverse transpose.
// Writing: one node, mesh and TRIANGLES primitive per part, float32 attributes in one
// buffer of 4-byte-aligned views (base64 in .gltf, the BIN chunk in .glb); nothing
// depends on time or addresses, so equal meshes give equal bytes.
#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/base/error.h"
#include "core/mesh/mesh.h"
#include "io/file_guard.h"
#include "io/gltf_json.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian and are copied into numbers as they are");

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

constexpr int kModePoints = TINYGLTF_MODE_POINTS;
constexpr int kModeTriangles = TINYGLTF_MODE_TRIANGLES;
constexpr int kModeStrip = TINYGLTF_MODE_TRIANGLE_STRIP;
constexpr int kModeFan = TINYGLTF_MODE_TRIANGLE_FAN;

const std::string kCorruptFix = "the file is corrupt or truncated; export it again";

// ---------------------------------------------------------------------------
// File access for tinygltf.

// tinygltf looks a URI up as JoinPath(base_dir, uri) and then as "./" + uri. Only
// paths under `prefix` are answered, so buffers resolve against base_dir alone
// (and never against the working directory); an empty prefix answers nothing.
// note: ".." inside a URI is allowed, as relative references in asset folders are common.
struct FileAccess {
    std::string prefix;  // base_dir with a trailing '/', or empty
};

bool fileExists(const std::string& path, void* user) {
    const auto* access = static_cast<const FileAccess*>(user);
    if (access->prefix.empty() || path.compare(0, access->prefix.size(), access->prefix) != 0) return false;
    std::error_code ec;
    return std::filesystem::is_regular_file(path, ec);
}

std::string keepPath(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    if (!fileExists(path, user)) {
        *err = "not readable";
        return false;
    }
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
    if (size < 0) {
        *err = "cannot be opened";
        return false;
    }
    out->resize(static_cast<size_t>(size));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(out->data()), size);
    if (!in) {
        *err = "read error";
        return false;
    }
    rememberInput(path);  // an external buffer is an input too: no output may replace it
    return true;
}

bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    *err = "solidkit writes glTF through a stream";
    return false;
}

// Images carry no geometry: never decoded, and a missing image file is no error.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

// tinygltf's error text on one line, without trailing blanks, at most 400 characters.
std::string oneLine(const std::string& text) {
    std::string out;
    bool separate = false;
    for (char c : text) {
        if (c == '\n' || c == '\r') {
            separate = !out.empty();
            continue;
        }
        if (separate) out += "; ";
        separate = false;
        out += c;
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == '.' || out.back() == ';')) out.pop_back();
    if (out.size() > 400) out = out.substr(0, 397) + "...";
    return out.empty() ? "no reason given" : out;
}

bool isGlbContainer(std::string_view bytes) { return bytes.substr(0, 4) == "glTF"; }

bool looksLikeJson(std::string_view bytes) {
    const size_t first = bytes.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    return first != std::string_view::npos && bytes[first] == '{';
}

// Checks the JSON (checkGltfJson: glTF 1.0, required extensions, wrong types),
// then parses the document and loads its buffers; throws Error{InvalidInput} with
// tinygltf's reason and a fix. Sets `binary` to whether it was a GLB container and
// adds the JSON check's warnings to `warnings`.
tinygltf::Model loadModel(std::string_view bytes, Format format, const std::string& name,
                          const std::filesystem::path& base_dir, bool& binary, std::vector<std::string>& warnings) {
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        fail(name, "is larger than 4 GiB", "glTF and GLB files are limited to 4 GiB");
    // note: the content decides, not the extension: a .gltf may hold a GLB and a .glb JSON.
    binary = isGlbContainer(bytes) || (format == Format::Glb && !looksLikeJson(bytes));
    GltfJsonCheck check = checkGltfJson(bytes, binary, name);
    warnings = std::move(check.warnings);
    if (!check.stripped.empty()) bytes = check.stripped;

    FileAccess access;
    if (!base_dir.empty()) {
        access.prefix = base_dir.string();
        if (access.prefix.back() != '/') access.prefix += '/';
    }
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skipImage, nullptr);
    loader.SetFsCallbacks(tinygltf::FsCallbacks{&fileExists, &keepPath, &readWholeFile, &refuseWrite, &access});

    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    const auto length = static_cast<unsigned int>(bytes.size());
    try {
        ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                  length, base_dir.string())
                    : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), length, base_dir.string());
    } catch (const std::exception& e) {
        ok = false;
        err = e.what();
    }
    if (ok) return model;

    std::string fix = binary ? "check that it is a complete GLB (binary glTF 2.0) file"
                             : "check that it is a complete glTF 2.0 JSON file";
    if (err.find("File not found") != std::string::npos || err.find("File read error") != std::string::npos)
        fix = base_dir.empty()
                  ? "external buffers are looked up in the glTF file's folder, and none was given: read it by its "
                    "path, or embed the buffers (data: URIs or GLB)"
                  : "put the buffer file in " + base_dir.string() + ", or embed the buffers (data: URIs or GLB)";
    else if (err.find("File size mismatch") != std::string::npos)
        fix = "the buffer file is not the size the glTF says; export the file again";
    fail(name, std::string("cannot be read as ") + (binary ? "GLB" : "glTF") + " (tinygltf: " + oneLine(err) + ")", fix);
}

// ---------------------------------------------------------------------------
// Transforms.

// x -> linear * x + offset; glTF node transforms are affine.
struct Affine {
    Mat3 linear = Mat3::identity();
    Vec3 offset;

    bool isIdentity() const { return linear == Mat3::identity() && offset == Vec3{}; }
};

Affine operator*(const Affine& a, const Affine& b) { return {a.linear * b.linear, a.linear * b.offset + a.offset}; }

// Maps normals: the inverse transpose up to a positive factor (rows of the
// cofactor matrix, signed by the determinant), so only the direction is exact.
Mat3 normalMatrix(const Mat3& m) {
    const Vec3 r0{m[0][0], m[0][1], m[0][2]}, r1{m[1][0], m[1][1], m[1][2]}, r2{m[2][0], m[2][1], m[2][2]};
    const Vec3 c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
    const double s = determinant(m) < 0 ? -1.0 : 1.0;
    return Mat3{{{{s * c0.x, s * c0.y, s * c0.z}, {s * c1.x, s * c1.y, s * c1.z}, {s * c2.x, s * c2.y, s * c2.z}}}};
}

// ---------------------------------------------------------------------------
// Accessors.

enum class Semantic { Position, Normal, TexCoord, Joints, Weights, Indices };

int componentSize(int component_type) {
    switch (component_type) {
        case kByte:
        case kUnsignedByte: return 1;
        case kShort:
        case kUnsignedShort: return 2;
        case kUnsignedInt:
        case kFloat: return 4;
        default: return 0;
    }
}

std::string componentName(int component_type) {
    switch (component_type) {
        case kByte: return "byte";
        case kUnsignedByte: return "unsigned byte";
        case kShort: return "short";
        case kUnsignedShort: return "unsigned short";
        case TINYGLTF_COMPONENT_TYPE_INT: return "int";
        case kUnsignedInt: return "unsigned int";
        case kFloat: return "float";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "double";
        default: return "component type " + std::to_string(component_type);
    }
}

template <class T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// One component as a number; normalised integers as the specification maps them.
double readComponent(const unsigned char* p, int component_type, bool normalized) {
    switch (component_type) {
        case kByte: {
            const double v = load<int8_t>(p);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case kUnsignedByte: {
            const double v = load<uint8_t>(p);
            return normalized ? v / 255.0 : v;
        }
        case kShort: {
            const double v = load<int16_t>(p);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case kUnsignedShort: {
            const double v = load<uint16_t>(p);
            return normalized ? v / 65535.0 : v;
        }
        case kUnsignedInt: return load<uint32_t>(p);
        case kFloat: return load<float>(p);
        default: return 0.0;
    }
}

// An accessor's elements, `components` numbers each, in order.
struct Elements {
    size_t count = 0;
    int components = 0;
    std::vector<double> values;

    double at(size_t i, int c) const { return values[i * static_cast<size_t>(components) + static_cast<size_t>(c)]; }
    Vec3 vec3(size_t i) const { return {at(i, 0), at(i, 1), at(i, 2)}; }
};

struct ViewBytes {
    const unsigned char* data = nullptr;
    size_t length = 0;
    size_t stride = 0;  // 0: tightly packed
};

bool hasMeshoptExtension(const tinygltf::ExtensionMap& extensions) {
    return extensions.count("EXT_meshopt_compression") > 0 || extensions.count("KHR_meshopt_compression") > 0;
}

// ---------------------------------------------------------------------------
// The reader.

struct Instance {
    int node = 0;
    int mesh = 0;
    Affine world;
};

// The bytes of all of a model's buffers (the BIN chunk, data: URIs, external files).
size_t bufferBytes(const tinygltf::Model& model) {
    size_t total = 0;
    for (const tinygltf::Buffer& b : model.buffers) total += b.data.size();
    return total;
}

class GltfReader {
public:
    GltfReader(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits, bool binary)
        : model_(model), name_(name), binary_(binary), limits_(limits),
          budget_total_(bufferBytes(model) + limits.extra_numbers), budget_left_(budget_total_) {}

    ReadResult read() {
        ReadResult result;
        Mesh& mesh = result.mesh;
        for (const Instance& instance : collectInstances()) {
            Mesh part = readInstance(instance);
            if (part.positions.empty()) continue;
            if (mesh.positions.empty() && mesh.parts.empty())
                mesh = std::move(part);  // note: append() into an empty mesh would add an unnamed empty part
            else
                append(mesh, part);
        }
        report_.reader = "tinygltf";
        report_.polygons = mesh.triangles.size();
        if (line_primitives_ > 0)
            report_.warnings.push_back(std::to_string(line_primitives_) +
                                       " line primitive(s) skipped: solidkit reads triangles and points");
        if (positionless_primitives_ > 0)
            report_.warnings.push_back(std::to_string(positionless_primitives_) +
                                       " primitive(s) without POSITION skipped");
        if (stitch_triangles_ > 0)
            report_.warnings.push_back(std::to_string(stitch_triangles_) +
                                       " degenerate triangle(s) of triangle strips (strip restarts) dropped");
        if (mesh.positions.empty()) report_.warnings.push_back("the default scene holds no triangles or points");
        result.report = std::move(report_);
        return result;
    }

private:
    [[noreturn]] void corrupt(const std::string& fact) const { fail(name_, fact, kCorruptFix); }

    // Charges `numbers` decoded (or copied) numbers to the file's budget
    // (GltfLimits::extra_numbers), before they are allocated.
    void charge(size_t numbers, const std::string& what) {
        if (numbers <= budget_left_) {
            budget_left_ -= numbers;
            return;
        }
        fail(name_,
             what + " would take what solidkit decodes from this file past " + std::to_string(budget_total_) +
                 " numbers (the " + std::to_string(budget_total_ - limits_.extra_numbers) +
                 " bytes of its buffers plus " + std::to_string(limits_.extra_numbers) +
                 " for zero-filled accessors and instanced meshes)",
             "the file is corrupt, or expands to more geometry than solidkit reads from a file of its size; "
             "instance the meshes less, or store the geometry itself");
    }

    // Adds `count` to the running total of vertices or triangles, which must stay
    // below GltfLimits::max_elements (solidkit's 32-bit indices).
    void countElements(size_t& total, size_t count, const char* what, const std::string& where) const {
        if (count >= limits_.max_elements - total)
            fail(name_,
                 where + " takes the " + what + " of the scene to " + std::to_string(total) + " + " +
                     std::to_string(count) + ", past solidkit's limit of " + std::to_string(limits_.max_elements - 1),
                 "split the scene into smaller files");
        total += count;
    }

    // The default scene's (node, mesh) pairs, depth first, children in file order.
    std::vector<Instance> collectInstances() const {
        const size_t node_count = model_.nodes.size();
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (static_cast<size_t>(scene) >= model_.scenes.size())
                corrupt("default scene " + std::to_string(scene) + " does not exist (the file has " +
                        std::to_string(model_.scenes.size()) + ")");
            roots = model_.scenes[static_cast<size_t>(scene)].nodes;
        } else {
            // No scenes: every node that is nobody's child is a root.
            std::vector<bool> is_child(node_count, false);
            for (const tinygltf::Node& node : model_.nodes)
                for (int c : node.children)
                    if (c >= 0 && static_cast<size_t>(c) < node_count) is_child[static_cast<size_t>(c)] = true;
            for (size_t i = 0; i < node_count; ++i)
                if (!is_child[i]) roots.push_back(static_cast<int>(i));
        }

        std::vector<Instance> instances;
        std::vector<bool> visited(node_count, false);
        std::vector<std::pair<int, Affine>> stack;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, Affine{});
        while (!stack.empty()) {
            const auto [index, parent] = stack.back();
            stack.pop_back();
            if (index < 0 || static_cast<size_t>(index) >= node_count)
                corrupt("the scene refers to node " + std::to_string(index) + ", which does not exist (the file has " +
                        std::to_string(node_count) + ")");
            if (visited[static_cast<size_t>(index)])
                corrupt("node " + std::to_string(index) +
                        " is reached twice in the scene (glTF nodes form trees: one parent each)");
            visited[static_cast<size_t>(index)] = true;
            const tinygltf::Node& node = model_.nodes[static_cast<size_t>(index)];
            const Affine world = parent * localTransform(node, index);
            if (node.mesh >= 0) {
                if (static_cast<size_t>(node.mesh) >= model_.meshes.size())
                    corrupt("node " + std::to_string(index) + " refers to mesh " + std::to_string(node.mesh) +
                            ", which does not exist (the file has " + std::to_string(model_.meshes.size()) + ")");
                instances.push_back({index, node.mesh, world});
            }
            for (auto c = node.children.rbegin(); c != node.children.rend(); ++c) stack.emplace_back(*c, world);
        }
        return instances;
    }

    Affine localTransform(const tinygltf::Node& node, int index) const {
        const std::string where = "node " + std::to_string(index);
        Affine local;
        if (!node.matrix.empty()) {
            const std::vector<double>& m = node.matrix;  // column-major
            if (m.size() != 16) corrupt(where + "'s matrix has " + std::to_string(m.size()) + " numbers, not 16");
            if (!(m[3] == 0 && m[7] == 0 && m[11] == 0 && m[15] == 1))
                fail(name_, where + "'s matrix is not affine (its last row is not 0 0 0 1)",
                     "glTF node matrices must be translation * rotation * scale");
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) local.linear[r][c] = m[static_cast<size_t>(c * 4 + r)];
            local.offset = {m[12], m[13], m[14]};
            return local;
        }
        auto checkSize = [&](const std::vector<double>& v, size_t n, const char* what) {
            if (!v.empty() && v.size() != n)
                corrupt(where + "'s " + what + " has " + std::to_string(v.size()) + " numbers, not " + std::to_string(n));
        };
        checkSize(node.translation, 3, "translation");
        checkSize(node.rotation, 4, "rotation");
        checkSize(node.scale, 3, "scale");
        const Mat3 rotation = node.rotation.empty()
                                  ? Mat3::identity()
                                  : toMatrix(Quat{node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]});
        const Vec3 scale = node.scale.empty() ? Vec3{1, 1, 1} : Vec3{node.scale[0], node.scale[1], node.scale[2]};
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) local.linear[r][c] = rotation[r][c] * scale[c];
        if (!node.translation.empty()) local.offset = {node.translation[0], node.translation[1], node.translation[2]};
        return local;
    }

    // Joint names of a node's skin: the joint nodes' names, "node<N>" where unnamed.
    std::vector<std::string> jointNames(const tinygltf::Node& node, int index) {
        if (node.skin < 0) return {};
        if (static_cast<size_t>(node.skin) >= model_.skins.size())
            corrupt("node " + std::to_string(index) + " refers to skin " + std::to_string(node.skin) +
                    ", which does not exist (the file has " + std::to_string(model_.skins.size()) + ")");
        const tinygltf::Skin& skin = model_.skins[static_cast<size_t>(node.skin)];
        if (skin.joints.size() > std::numeric_limits<uint16_t>::max())
            fail(name_, "skin " + std::to_string(node.skin) + " has " + std::to_string(skin.joints.size()) + " joints",
                 "solidkit keeps at most 65535 joints per mesh");
        charge(skin.joints.size(), "the joint names of skin " + std::to_string(node.skin) + " for node " +
                                       std::to_string(index));
        std::vector<std::string> names;
        for (int j : skin.joints) {
            if (j < 0 || static_cast<size_t>(j) >= model_.nodes.size())
                corrupt("skin " + std::to_string(node.skin) + " has joint node " + std::to_string(j) +
                        ", which does not exist");
            const std::string& n = model_.nodes[static_cast<size_t>(j)].name;
            names.push_back(n.empty() ? "node" + std::to_string(j) : n);
        }
        return names;
    }

    // All primitives of one (node, mesh) pair, in world coordinates, as one part.
    Mesh readInstance(const Instance& instance) {
        const tinygltf::Node& node = model_.nodes[static_cast<size_t>(instance.node)];
        const tinygltf::Mesh& gltf_mesh = model_.meshes[static_cast<size_t>(instance.mesh)];
        const std::vector<std::string> joints = jointNames(node, instance.node);
        Mesh part;
        for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
            Mesh primitive = readPrimitive(instance, p, joints);
            if (primitive.positions.empty()) continue;
            if (part.positions.empty())
                part = std::move(primitive);
            else
                append(part, primitive);
        }
        if (part.positions.empty()) return part;
        const std::string& part_name = !node.name.empty() ? node.name : gltf_mesh.name;
        part.parts = {Part{part_name.empty() ? "node" + std::to_string(instance.node) : part_name}};
        part.triangle_parts.assign(part.triangles.size(), 0);
        return part;
    }

    Mesh readPrimitive(const Instance& instance, size_t index, const std::vector<std::string>& joint_names) {
        const tinygltf::Primitive& primitive = model_.meshes[static_cast<size_t>(instance.mesh)].primitives[index];
        const std::string where = "mesh " + std::to_string(instance.mesh) + " primitive " + std::to_string(index);
        const int mode = primitive.mode == -1 ? kModeTriangles : primitive.mode;  // tinygltf: -1 when absent
        if (mode < 0 || mode > kModeFan) corrupt(where + " has mode " + std::to_string(mode) + ", which glTF does not define");
        // note: a POINTS primitive is read as vertices without triangles, not skipped:
        // it is how a point cloud is stored (and how writeGltf stores one).
        if (mode != kModePoints && mode != kModeTriangles && mode != kModeStrip && mode != kModeFan) {
            ++line_primitives_;
            return {};
        }
        const auto position_it = primitive.attributes.find("POSITION");
        if (primitive.extensions.count("KHR_draco_mesh_compression") > 0 &&
            (position_it == primitive.attributes.end() || accessorHasNoData(position_it->second)))
            fail(name_, where + " is compressed with KHR_draco_mesh_compression, which solidkit does not decode",
                 decompressFix(binary_));
        if (position_it == primitive.attributes.end()) {
            ++positionless_primitives_;
            return {};
        }

        const Elements positions = decode(position_it->second, Semantic::Position, "POSITION of " + where);
        const size_t n = positions.count;
        countElements(total_vertices_, n, "vertices", where);
        report_.file_vertices += n;
        const Affine& world = instance.world;
        const bool identity = world.isIdentity();
        Mesh out;
        out.positions.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const Vec3 p = positions.vec3(i);
            out.positions[i] = identity ? p : world.linear * p + world.offset;
        }

        auto attribute = [&](const char* key, Semantic semantic) -> std::optional<Elements> {
            const auto it = primitive.attributes.find(key);
            if (it == primitive.attributes.end()) return std::nullopt;
            Elements e = decode(it->second, semantic, std::string(key) + " of " + where);
            if (e.count != n)
                corrupt("accessor " + std::to_string(it->second) + " (" + key + " of " + where + ") has " +
                        std::to_string(e.count) + " elements, but POSITION has " + std::to_string(n));
            return e;
        };
        if (auto normals = attribute("NORMAL", Semantic::Normal)) {
            const Mat3 to_world = normalMatrix(world.linear);
            out.normals.resize(n);
            for (size_t i = 0; i < n; ++i) out.normals[i] = normalized(to_world * normals->vec3(i));
        }
        if (auto uvs = attribute("TEXCOORD_0", Semantic::TexCoord)) {
            out.uvs.resize(n);
            for (size_t i = 0; i < n; ++i) out.uvs[i] = {uvs->at(i, 0), uvs->at(i, 1)};
        }
        // note: JOINTS_0/WEIGHTS_0 mean nothing without the node's skin, which names the joints.
        if (!joint_names.empty()) readSkin(primitive, where, n, joint_names, out);

        std::vector<uint32_t> order;
        if (primitive.indices >= 0) {
            const Elements indices = decode(primitive.indices, Semantic::Indices, "indices of " + where);
            order.resize(indices.count);
            for (size_t k = 0; k < indices.count; ++k) {
                const double v = indices.values[k];
                if (!(v < static_cast<double>(n)))
                    fail(name_,
                         "accessor " + std::to_string(primitive.indices) + " (indices of " + where + "): index " +
                             std::to_string(static_cast<uint64_t>(v)) + " at position " + std::to_string(k) +
                             " is past the primitive's " + std::to_string(n) + " vertices",
                         kCorruptFix);
                order[k] = static_cast<uint32_t>(v);
            }
        } else {
            order.resize(n);
            for (size_t k = 0; k < n; ++k) order[k] = static_cast<uint32_t>(k);
        }
        if (mode != kModePoints) buildTriangles(mode, order, where, determinant(world.linear) < 0, out);
        countElements(total_triangles_, out.triangles.size(), "triangles", where);
        return out;
    }

    void readSkin(const tinygltf::Primitive& primitive, const std::string& where, size_t n,
                  const std::vector<std::string>& joint_names, Mesh& out) {
        const auto joints_it = primitive.attributes.find("JOINTS_0");
        const auto weights_it = primitive.attributes.find("WEIGHTS_0");
        if (joints_it == primitive.attributes.end() || weights_it == primitive.attributes.end()) {
            if (joints_it != weights_it)
                report_.warnings.push_back(where + ": JOINTS_0 without WEIGHTS_0 (or the reverse) ignored");
            return;
        }
        const Elements joints = decode(joints_it->second, Semantic::Joints, "JOINTS_0 of " + where);
        const Elements weights = decode(weights_it->second, Semantic::Weights, "WEIGHTS_0 of " + where);
        if (joints.count != n || weights.count != n)
            corrupt(where + ": JOINTS_0 has " + std::to_string(joints.count) + " elements and WEIGHTS_0 " +
                    std::to_string(weights.count) + ", but POSITION has " + std::to_string(n));
        out.joints.resize(n);
        out.weights.resize(n);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) {
                const double j = joints.at(i, c), w = weights.at(i, c);
                out.weights[i][static_cast<size_t>(c)] = w;
                // note: exporters leave any index under a zero weight; only a used index must name a joint.
                if (j >= static_cast<double>(joint_names.size())) {
                    if (w != 0)
                        fail(name_,
                             "accessor " + std::to_string(joints_it->second) + " (JOINTS_0 of " + where + "): vertex " +
                                 std::to_string(i) + " uses joint " + std::to_string(static_cast<int>(j)) +
                                 " but the skin has " + std::to_string(joint_names.size()),
                             kCorruptFix);
                    out.joints[i][static_cast<size_t>(c)] = 0;
                } else {
                    out.joints[i][static_cast<size_t>(c)] = static_cast<uint16_t>(j);
                }
            }
        out.joint_names = joint_names;
    }

    // Triangles of a TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN index sequence, in
    // the specification's vertex order; `mirrored` flips each to stay counter-clockwise.
    void buildTriangles(int mode, const std::vector<uint32_t>& o, const std::string& where, bool mirrored, Mesh& out) {
        auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
            out.triangles.push_back(mirrored ? Triangle{a, c, b} : Triangle{a, b, c});
        };
        const size_t count = o.size();
        if (mode == kModeTriangles) {
            if (count % 3 != 0)
                report_.warnings.push_back(where + ": " + std::to_string(count) +
                                           " triangle indices, not a multiple of three; the last " +
                                           std::to_string(count % 3) + " ignored");
            out.triangles.reserve(count / 3);
            for (size_t k = 0; k + 2 < count; k += 3) add(o[k], o[k + 1], o[k + 2]);
        } else if (mode == kModeStrip) {
            for (size_t i = 0; i + 2 < count; ++i) {
                const uint32_t a = o[i], b = o[i + 1 + i % 2], c = o[i + 2 - i % 2];
                // Repeated indices are how strips restart: no surface, so not kept.
                if (a == b || b == c || a == c) {
                    ++stitch_triangles_;
                    continue;
                }
                add(a, b, c);
            }
        } else {  // fan
            for (size_t i = 1; i + 1 < count; ++i) add(o[i], o[i + 1], o[0]);
        }
    }

    bool accessorHasNoData(int index) const {
        return index < 0 || static_cast<size_t>(index) >= model_.accessors.size() ||
               (model_.accessors[static_cast<size_t>(index)].bufferView < 0 &&
                !model_.accessors[static_cast<size_t>(index)].sparse.isSparse);
    }

    // The bytes of bufferView `index`, checked to lie inside its buffer.
    ViewBytes viewBytes(int index, const std::string& label) const {
        if (index < 0 || static_cast<size_t>(index) >= model_.bufferViews.size())
            corrupt(label + " uses bufferView " + std::to_string(index) + ", which does not exist (the file has " +
                    std::to_string(model_.bufferViews.size()) + ")");
        const tinygltf::BufferView& view = model_.bufferViews[static_cast<size_t>(index)];
        if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size())
            corrupt(label + ": bufferView " + std::to_string(index) + " uses buffer " + std::to_string(view.buffer) +
                    ", which does not exist (the file has " + std::to_string(model_.buffers.size()) + ")");
        const tinygltf::Buffer& buffer = model_.buffers[static_cast<size_t>(view.buffer)];
        if (hasMeshoptExtension(view.extensions) && hasMeshoptExtension(buffer.extensions))
            fail(name_, label + ": bufferView " + std::to_string(index) + " is meshopt-compressed (EXT_meshopt_compression)",
                 decompressFix(binary_));
        const size_t size = buffer.data.size();
        if (view.byteOffset > size || view.byteLength > size - view.byteOffset)
            corrupt(label + ": bufferView " + std::to_string(index) + " spans bytes " + std::to_string(view.byteOffset) +
                    " to " + std::to_string(view.byteOffset + view.byteLength) + " of buffer " +
                    std::to_string(view.buffer) + ", which has " + std::to_string(size));
        return {buffer.data.data() + view.byteOffset, view.byteLength, view.byteStride};
    }

    void checkFormat(const tinygltf::Accessor& a, Semantic semantic, const std::string& label) const {
        int type = TINYGLTF_TYPE_VEC3;
        bool ok = false;
        const int t = a.componentType;
        const bool norm = a.normalized;
        const bool small_int = t == kByte || t == kUnsignedByte || t == kShort || t == kUnsignedShort;
        switch (semantic) {
            case Semantic::Position:  // integers: KHR_mesh_quantization
            case Semantic::TexCoord:
                type = semantic == Semantic::Position ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
                ok = t == kFloat || small_int;
                break;
            case Semantic::Normal: ok = t == kFloat || ((t == kByte || t == kShort) && norm); break;
            case Semantic::Joints:
                type = TINYGLTF_TYPE_VEC4;
                ok = (t == kUnsignedByte || t == kUnsignedShort) && !norm;
                break;
            case Semantic::Weights:
                type = TINYGLTF_TYPE_VEC4;
                ok = t == kFloat || ((t == kUnsignedByte || t == kUnsignedShort) && norm);
                break;
            case Semantic::Indices:
                type = TINYGLTF_TYPE_SCALAR;
                ok = (t == kUnsignedByte || t == kUnsignedShort || t == kUnsignedInt) && !norm;
                break;
        }
        if (a.type != type)
            corrupt(label + " has type " + typeName(a.type) + ", but this attribute needs " + typeName(type));
        if (!ok)
            corrupt(label + " has " + (norm ? "normalized " : "") + componentName(t) +
                    " components, which glTF does not allow here");
    }

    static std::string typeName(int type) {
        switch (type) {
            case TINYGLTF_TYPE_SCALAR: return "SCALAR";
            case TINYGLTF_TYPE_VEC2: return "VEC2";
            case TINYGLTF_TYPE_VEC3: return "VEC3";
            case TINYGLTF_TYPE_VEC4: return "VEC4";
            case TINYGLTF_TYPE_MAT2: return "MAT2";
            case TINYGLTF_TYPE_MAT3: return "MAT3";
            case TINYGLTF_TYPE_MAT4: return "MAT4";
            default: return "type " + std::to_string(type);
        }
    }

    // Accessor `index` decoded: bounds-checked, strided, normalised, sparse applied.
    Elements decode(int index, Semantic semantic, const std::string& what) {
        const std::string label = "accessor " + std::to_string(index) + " (" + what + ")";
        if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
            corrupt(label + " does not exist (the file has " + std::to_string(model_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
        checkFormat(a, semantic, label);
        Elements out;
        out.count = a.count;
        out.components = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
        const auto components = static_cast<size_t>(out.components);
        const auto size = static_cast<size_t>(componentSize(a.componentType));
        const size_t element = size * components;
        if (a.count > std::numeric_limits<size_t>::max() / components)
            corrupt(label + " claims " + std::to_string(a.count) + " elements");
        // note: charged whether the bytes are in the file or not: zeros, sparse
        // bases and a mesh instanced again allocate as much as stored data.
        const std::string charged = label + ": its " + std::to_string(a.count) + " elements";

        if (a.bufferView >= 0) {
            const ViewBytes view = viewBytes(a.bufferView, label);
            const size_t stride = view.stride != 0 ? view.stride : element;
            if (stride < element)
                corrupt(label + ": bufferView " + std::to_string(a.bufferView) + " has byteStride " +
                        std::to_string(stride) + ", less than the " + std::to_string(element) + "-byte element");
            const bool fits = a.count == 0 || (a.byteOffset <= view.length && view.length - a.byteOffset >= element &&
                                               (a.count - 1) <= (view.length - a.byteOffset - element) / stride);
            if (!fits)
                corrupt(label + ": " + std::to_string(a.count) + " elements of " + std::to_string(element) +
                        " bytes, " + std::to_string(stride) + " apart from byte " + std::to_string(a.byteOffset) +
                        ", do not fit in bufferView " + std::to_string(a.bufferView) + " of " +
                        std::to_string(view.length) + " bytes");
            charge(a.count * components, charged);
            out.values.resize(a.count * components);
            const unsigned char* p = view.data + a.byteOffset;
            for (size_t i = 0; i < a.count; ++i, p += stride)
                for (size_t c = 0; c < components; ++c)
                    out.values[i * components + c] = readComponent(p + c * size, a.componentType, a.normalized);
        } else {
            charge(a.count * components, charged);
            out.values.assign(a.count * components, 0.0);  // the specification's zeros
        }
        if (a.sparse.isSparse) applySparse(a, label, out);
        return out;
    }

    void applySparse(const tinygltf::Accessor& a, const std::string& label, Elements& out) const {
        const auto& sparse = a.sparse;
        if (sparse.count < 0 || static_cast<size_t>(sparse.count) > a.count)
            corrupt(label + " has " + std::to_string(sparse.count) + " sparse elements for " + std::to_string(a.count));
        const int index_type = sparse.indices.componentType;
        if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
            corrupt(label + " has sparse indices of " + componentName(index_type) + ", not an unsigned integer type");
        if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
            corrupt(label + " has a negative sparse byteOffset");
        const auto count = static_cast<size_t>(sparse.count);
        const auto components = static_cast<size_t>(out.components);
        const auto size = static_cast<size_t>(componentSize(a.componentType));
        const auto index_size = static_cast<size_t>(componentSize(index_type));
        const ViewBytes indices = viewBytes(sparse.indices.bufferView, label + " sparse indices");
        const ViewBytes values = viewBytes(sparse.values.bufferView, label + " sparse values");
        const auto index_offset = static_cast<size_t>(sparse.indices.byteOffset);
        const auto value_offset = static_cast<size_t>(sparse.values.byteOffset);
        if (index_offset > indices.length || (indices.length - index_offset) / index_size < count)
            corrupt(label + ": its " + std::to_string(count) + " sparse indices do not fit in bufferView " +
                    std::to_string(sparse.indices.bufferView));
        if (value_offset > values.length || (values.length - value_offset) / (size * components) < count)
            corrupt(label + ": its " + std::to_string(count) + " sparse values do not fit in bufferView " +
                    std::to_string(sparse.values.bufferView));
        for (size_t k = 0; k < count; ++k) {
            const auto target =
                static_cast<size_t>(readComponent(indices.data + index_offset + k * index_size, index_type, false));
            if (target >= a.count)
                corrupt(label + ": sparse index " + std::to_string(target) + " is past its " + std::to_string(a.count) +
                        " elements");
            const unsigned char* p = values.data + value_offset + k * size * components;
            for (size_t c = 0; c < components; ++c)
                out.values[target * components + c] = readComponent(p + c * size, a.componentType, a.normalized);
        }
    }

    const tinygltf::Model& model_;
    const std::string& name_;
    const bool binary_;
    const GltfLimits limits_;
    const size_t budget_total_;
    size_t budget_left_;
    size_t total_vertices_ = 0;
    size_t total_triangles_ = 0;
    ReadReport report_;
    size_t line_primitives_ = 0;
    size_t positionless_primitives_ = 0;
    size_t stitch_triangles_ = 0;
};

// ---------------------------------------------------------------------------
// The writer.

constexpr int kTargetVertices = TINYGLTF_TARGET_ARRAY_BUFFER;
constexpr int kTargetIndices = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

std::string shortest(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

// Throws when `v` cannot be a float32 at all; returns whether it is one exactly.
bool checkFloat(double v, const char* what, size_t vertex) {
    if (!(std::fabs(v) <= static_cast<double>(std::numeric_limits<float>::max())))
        throw Error(Errc::OutputFailed, std::string("glTF output: ") + what + " of vertex " + std::to_string(vertex) +
                                            " is " + shortest(v) +
                                            ", beyond float32 range, and glTF stores float32; scale the mesh down "
                                            "or write another format");
    return static_cast<double>(static_cast<float>(v)) == v;
}

// The normals to write: glTF requires unit length (glTF-Validator's
// ACCESSOR_VECTOR3_NON_UNIT). Each normal more than 1e-6 off unit length is
// normalised, with a warning counting those more than 0.1% off; a zero-length or
// non-finite normal has no direction, and then the mesh's normals are dropped
// (`dropped`, and a warning naming the first). Empty when none are written.
std::vector<Vec3> unitNormals(const Mesh& mesh, WriteReport& report) {
    if (!mesh.hasNormals()) return {};
    std::vector<Vec3> out(mesh.normals);
    size_t bad = 0, first_bad = 0, rescaled = 0;
    for (size_t i = 0; i < out.size(); ++i) {
        const double len = length(out[i]);
        if (!(len > 1e-30) || !std::isfinite(len)) {
            if (bad++ == 0) first_bad = i;
            continue;
        }
        if (std::fabs(len - 1) <= 1e-6) continue;
        if (std::fabs(len - 1) > 1e-3) ++rescaled;
        out[i] = out[i] / len;
    }
    if (bad > 0) {
        report.dropped.push_back("normals");
        report.warnings.push_back(std::to_string(bad) + " normal(s) are zero-length or not finite (the first at vertex " +
                                  std::to_string(first_bad) +
                                  "); glTF normals must be unit vectors, so no normals were written");
        return {};
    }
    if (rescaled > 0)
        report.warnings.push_back(std::to_string(rescaled) +
                                  " normal(s) were not of unit length and were normalised, as glTF requires");
    return out;
}

// The skin weights to write: glTF requires each vertex's weights to sum to one
// (glTF-Validator's ACCESSOR_WEIGHTS_NON_NORMALIZED; some exporters leave them
// short). A set whose sum is positive and more than 1e-6 off one is divided by
// it, with a warning counting them; other sets are written as they are.
std::vector<std::array<double, 4>> normalisedWeights(const Mesh& mesh, WriteReport& report) {
    std::vector<std::array<double, 4>> out(mesh.weights);
    size_t rescaled = 0;
    for (std::array<double, 4>& w : out) {
        const double sum = w[0] + w[1] + w[2] + w[3];
        if (!(sum > 0) || std::fabs(sum - 1) <= 1e-6) continue;
        for (double& v : w) v /= sum;
        ++rescaled;
    }
    if (rescaled > 0)
        report.warnings.push_back(std::to_string(rescaled) +
                                  " vertex skin weight set(s) did not sum to one and were normalised, as glTF requires");
    return out;
}

class GltfWriter {
public:
    GltfWriter(const Mesh& mesh, const std::vector<Vec3>& normals, const std::vector<std::array<double, 4>>& weights)
        : mesh_(mesh), normals_(normals), weights_(weights) {
        model_.asset.version = "2.0";
        model_.asset.generator = "solidkit";
        model_.buffers.emplace_back();
    }

    tinygltf::Model build(WriteReport& report) {
        const size_t n = mesh_.positions.size();
        const bool skin = mesh_.hasSkin();
        if (!skin && !mesh_.joints.empty()) report.dropped.push_back("joints (there are no weights)");
        if (!skin && !mesh_.weights.empty()) report.dropped.push_back("weights (there are no joints)");

        // Triangles per part, in mesh order.
        std::vector<std::string> names;
        std::vector<std::vector<Triangle>> part_triangles;
        if (mesh_.hasParts()) {
            for (const Part& p : mesh_.parts) names.push_back(p.name);
            part_triangles.resize(mesh_.parts.size());
            for (size_t t = 0; t < mesh_.triangles.size(); ++t)
                part_triangles[mesh_.triangle_parts[t]].push_back(mesh_.triangles[t]);
        } else {
            names.push_back(mesh_.parts.size() == 1 ? mesh_.parts[0].name : "mesh");
            part_triangles.push_back(mesh_.triangles);
        }

        std::vector<bool> used(n, false);
        for (const Triangle& t : mesh_.triangles)
            for (uint32_t v : t) used[v] = true;
        std::vector<uint32_t> loose;
        for (size_t v = 0; v < n; ++v)
            if (!used[v]) loose.push_back(static_cast<uint32_t>(v));

        std::vector<int> scene_nodes;
        for (size_t p = 0; p < part_triangles.size(); ++p) {
            if (part_triangles[p].empty()) continue;
            scene_nodes.push_back(addPartNode(names[p], part_triangles[p], skin));
        }
        // Vertices no triangle uses (all of them in a point cloud) are a POINTS
        // primitive, in the first node's mesh or in a node of their own.
        if (!loose.empty()) {
            tinygltf::Primitive points = primitive(loose, {}, skin);
            if (scene_nodes.empty()) {
                scene_nodes.push_back(addNode(names.size() == 1 ? names[0] : "mesh", std::move(points), skin));
            } else {
                model_.meshes[static_cast<size_t>(model_.nodes[static_cast<size_t>(scene_nodes[0])].mesh)]
                    .primitives.push_back(std::move(points));
            }
        }
        // note: joint names are written even when no vertex is skinned; they are read
        // back only through a node that uses the skin, which needs JOINTS_0/WEIGHTS_0.
        if (skin || !mesh_.joint_names.empty()) addSkin(scene_nodes);

        tinygltf::Scene scene;
        scene.nodes = scene_nodes;
        model_.scenes.push_back(std::move(scene));
        model_.defaultScene = 0;
        if (model_.buffers[0].data.empty()) model_.buffers.clear();  // glTF buffers must not be empty
        return std::move(model_);
    }

private:
    int addPartNode(const std::string& name, const std::vector<Triangle>& triangles, bool skin) {
        // Re-indexed: the part's vertices in ascending mesh order.
        std::vector<uint32_t> local(mesh_.positions.size(), UINT32_MAX);
        for (const Triangle& t : triangles)
            for (uint32_t v : t) local[v] = 0;
        std::vector<uint32_t> vertices;
        for (size_t v = 0; v < local.size(); ++v)
            if (local[v] == 0) {
                local[v] = static_cast<uint32_t>(vertices.size());
                vertices.push_back(static_cast<uint32_t>(v));
            }
        std::vector<uint32_t> indices;
        indices.reserve(triangles.size() * 3);
        for (const Triangle& t : triangles)
            for (uint32_t v : t) indices.push_back(local[v]);
        return addNode(name, primitive(vertices, indices, skin), skin);
    }

    int addNode(const std::string& name, tinygltf::Primitive&& only_primitive, bool skin) {
        tinygltf::Mesh mesh;
        mesh.name = name;
        mesh.primitives.push_back(std::move(only_primitive));
        model_.meshes.push_back(std::move(mesh));
        tinygltf::Node node;
        node.name = name;
        node.mesh = static_cast<int>(model_.meshes.size() - 1);
        if (skin) node.skin = 0;
        model_.nodes.push_back(std::move(node));
        return static_cast<int>(model_.nodes.size() - 1);
    }

    // A primitive over mesh vertices `vertices`; TRIANGLES with `indices` (into
    // `vertices`), or POINTS when there are none.
    tinygltf::Primitive primitive(const std::vector<uint32_t>& vertices, const std::vector<uint32_t>& indices, bool skin) {
        tinygltf::Primitive p;
        p.mode = indices.empty() ? kModePoints : kModeTriangles;
        const size_t k = vertices.size();

        std::vector<float> xyz(k * 3);
        std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
        for (size_t i = 0; i < k; ++i)
            for (int c = 0; c < 3; ++c) {
                const auto f = static_cast<float>(mesh_.positions[vertices[i]][c]);
                xyz[i * 3 + static_cast<size_t>(c)] = f;
                lo[static_cast<size_t>(c)] = std::min(lo[static_cast<size_t>(c)], static_cast<double>(f));
                hi[static_cast<size_t>(c)] = std::max(hi[static_cast<size_t>(c)], static_cast<double>(f));
            }
        p.attributes["POSITION"] = addAccessor(xyz.data(), xyz.size() * 4, kFloat, TINYGLTF_TYPE_VEC3, k, kTargetVertices);
        model_.accessors.back().minValues = lo;  // required for POSITION
        model_.accessors.back().maxValues = hi;

        if (!normals_.empty()) {
            std::vector<float> v(k * 3);
            for (size_t i = 0; i < k; ++i)
                for (int c = 0; c < 3; ++c)
                    v[i * 3 + static_cast<size_t>(c)] = static_cast<float>(normals_[vertices[i]][c]);
            p.attributes["NORMAL"] = addAccessor(v.data(), v.size() * 4, kFloat, TINYGLTF_TYPE_VEC3, k, kTargetVertices);
        }
        if (mesh_.hasUvs()) {
            std::vector<float> v(k * 2);
            for (size_t i = 0; i < k; ++i)
                for (size_t c = 0; c < 2; ++c) v[i * 2 + c] = static_cast<float>(mesh_.uvs[vertices[i]][c]);
            p.attributes["TEXCOORD_0"] = addAccessor(v.data(), v.size() * 4, kFloat, TINYGLTF_TYPE_VEC2, k, kTargetVertices);
        }
        if (skin) {
            std::vector<uint16_t> j(k * 4);
            std::vector<float> w(k * 4);
            for (size_t i = 0; i < k; ++i)
                for (size_t c = 0; c < 4; ++c) {
                    j[i * 4 + c] = mesh_.joints[vertices[i]][c];
                    w[i * 4 + c] = static_cast<float>(weights_[vertices[i]][c]);
                }
            p.attributes["JOINTS_0"] =
                addAccessor(j.data(), j.size() * 2, kUnsignedShort, TINYGLTF_TYPE_VEC4, k, kTargetVertices);
            p.attributes["WEIGHTS_0"] = addAccessor(w.data(), w.size() * 4, kFloat, TINYGLTF_TYPE_VEC4, k, kTargetVertices);
        }
        if (!indices.empty()) {
            // u16 while every index stays below 65535 (glTF reserves each type's maximum), else u32.
            if (k <= 65535) {
                std::vector<uint16_t> i16(indices.begin(), indices.end());
                p.indices = addAccessor(i16.data(), i16.size() * 2, kUnsignedShort, TINYGLTF_TYPE_SCALAR, i16.size(),
                                        kTargetIndices);
            } else {
                p.indices = addAccessor(indices.data(), indices.size() * 4, kUnsignedInt, TINYGLTF_TYPE_SCALAR,
                                        indices.size(), kTargetIndices);
            }
        }
        return p;
    }

    // One joint node per name (no transform) under a common "skeleton" root (the
    // specification requires joints to share a root), and one skin over them, with
    // identity inverse bind matrices: the mesh is stored in its bind pose.
    void addSkin(std::vector<int>& scene_nodes) {
        std::vector<std::string> names = mesh_.joint_names;
        if (names.empty()) {
            // Joints without names: name them by index so that JOINTS_0 stays meaningful.
            uint16_t top = 0;
            for (const auto& j : mesh_.joints)
                for (uint16_t k : j) top = std::max(top, k);
            for (uint32_t k = 0; k <= top; ++k) names.push_back("joint" + std::to_string(k));
        }
        tinygltf::Skin skin;
        tinygltf::Node root;
        root.name = "skeleton";
        model_.nodes.push_back(std::move(root));
        const int root_index = static_cast<int>(model_.nodes.size() - 1);
        scene_nodes.push_back(root_index);
        skin.skeleton = root_index;
        for (const std::string& name : names) {
            tinygltf::Node joint;
            joint.name = name;
            model_.nodes.push_back(std::move(joint));
            skin.joints.push_back(static_cast<int>(model_.nodes.size() - 1));
            model_.nodes[static_cast<size_t>(root_index)].children.push_back(skin.joints.back());
        }
        std::vector<float> matrices(names.size() * 16, 0.0f);
        for (size_t j = 0; j < names.size(); ++j)
            for (size_t d = 0; d < 4; ++d) matrices[j * 16 + d * 5] = 1.0f;
        skin.inverseBindMatrices =
            addAccessor(matrices.data(), matrices.size() * 4, kFloat, TINYGLTF_TYPE_MAT4, names.size(), 0);
        model_.skins.push_back(std::move(skin));
    }

    // Appends `bytes` as a new 4-byte-aligned bufferView with one accessor over it.
    int addAccessor(const void* bytes, size_t size, int component_type, int type, size_t count, int target) {
        std::vector<unsigned char>& data = model_.buffers[0].data;
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data.size();
        view.byteLength = size;
        view.target = target;
        const auto* begin = static_cast<const unsigned char*>(bytes);
        data.insert(data.end(), begin, begin + size);
        data.resize((data.size() + 3) / 4 * 4, 0);
        model_.bufferViews.push_back(view);

        tinygltf::Accessor accessor;
        accessor.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
        accessor.componentType = component_type;
        accessor.type = type;
        accessor.count = count;
        model_.accessors.push_back(std::move(accessor));
        return static_cast<int>(model_.accessors.size() - 1);
    }

    const Mesh& mesh_;
    const std::vector<Vec3>& normals_;
    const std::vector<std::array<double, 4>>& weights_;
    tinygltf::Model model_;
};

}  // namespace

ReadResult readGltfWithLimits(std::string_view bytes, Format format, const std::string& name,
                              const std::filesystem::path& base_dir, const GltfLimits& limits) {
    bool binary = false;
    std::vector<std::string> warnings;
    const tinygltf::Model model = loadModel(bytes, format, name, base_dir, binary, warnings);
    ReadResult result = GltfReader(model, name, limits, binary).read();
    result.report.warnings.insert(result.report.warnings.begin(), warnings.begin(), warnings.end());
    if (binary) {
        result.report.encoding = "glb";
    } else {
        const bool external = std::any_of(model.buffers.begin(), model.buffers.end(),
                                          [](const tinygltf::Buffer& b) { return !b.uri.starts_with("data:"); });
        result.report.encoding = external ? "gltf_external" : "gltf_embedded";
    }
    return result;
}

ReadResult readGltf(std::string_view bytes, Format format, const std::string& name, const std::filesystem::path& base_dir) {
    return readGltfWithLimits(bytes, format, name, base_dir, GltfLimits{});
}

std::string writeGltf(const Mesh& mesh, Format format, WriteReport& report) {
    const bool binary = format == Format::Glb;
    report.encoding = binary ? "glb" : "gltf_embedded";
    bool exact = true;
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        for (int c = 0; c < 3; ++c) exact = checkFloat(mesh.positions[i][c], "a coordinate", i) && exact;
    for (size_t i = 0; i < mesh.uvs.size(); ++i)
        for (double v : mesh.uvs[i]) checkFloat(v, "a texture coordinate", i);
    for (size_t i = 0; i < mesh.weights.size(); ++i)
        for (double v : mesh.weights[i]) checkFloat(v, "a skin weight", i);
    if (!exact) report.warnings.push_back("glTF stores float32: coordinates are rounded");

    const std::vector<Vec3> normals = unitNormals(mesh, report);
    const std::vector<std::array<double, 4>> weights = mesh.hasSkin() ? normalisedWeights(mesh, report)
                                                                      : std::vector<std::array<double, 4>>{};
    const tinygltf::Model model = GltfWriter(mesh, normals, weights).build(report);
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    // note: .gltf is indented for people who read it; GLB's JSON chunk is compact.
    if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, /*writeBinary=*/binary) || !out)
        throw Error(Errc::Internal, "glTF output: tinygltf could not serialise the model");
    return std::move(out).str();
}

}  // namespace solidkit::io::detail
