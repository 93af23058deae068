// The glTF scene: the default scene's node trees walked into one mesh, a part
// per (node, mesh) pair (glTF 2.0 specification, sections Scenes, Meshes, Skins).
//
// 1. The roots are the default scene's nodes (with no scenes: every node that
//    is nobody's child); the trees are walked depth first, children in file
//    order, each node reached once.
// 2. Transforms compose in double: a node's matrix, or T * R * S.
// 3. Each primitive of an instanced mesh is read in world coordinates: POINTS
//    as vertices alone, TRIANGLES, strips and fans as triangles in the
//    specification's order, flipped where the transform mirrors; normals map
//    through the inverse transpose; skin joints are named by the node's skin.
//    The skin's skeleton is kept too (SkinJoint): each joint's parent joint,
//    local rest transform and inverse bind matrix, and the map from the
//    positions as placed back to bind space (skinning ignores the skinned
//    node's transform, so bind space is IBM * (the node's world)^-1 * position).
// 4. Lines and primitives without POSITION are skipped with a warning, and the
//    vertices and triangles of the whole scene stay below GltfLimits::max_elements.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "core/base/error.h"
#include "core/mesh/mesh.h"
#include "io/gltf_internal.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace gltf {
namespace {

// x -> linear * x + offset; glTF node transforms are affine.
using Affine = AffineMap;

bool isIdentity(const Affine& a) { return a == Affine{}; }

// Maps normals: the inverse transpose up to a positive factor (rows of the
// cofactor matrix, signed by the determinant), so only the direction is exact.
Mat3 normalMatrix(const Mat3& m) {
    const Vec3 r0{m[0][0], m[0][1], m[0][2]}, r1{m[1][0], m[1][1], m[1][2]}, r2{m[2][0], m[2][1], m[2][2]};
    const Vec3 c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
    const double s = determinant(m) < 0 ? -1.0 : 1.0;
    return Mat3{{{{s * c0.x, s * c0.y, s * c0.z}, {s * c1.x, s * c1.y, s * c1.z}, {s * c2.x, s * c2.y, s * c2.z}}}};
}

// One (node, mesh) pair of the scene, with the node's world transform.
struct Instance {
    int node = 0;
    int mesh = 0;
    Affine world;
};

class GltfReader {
public:
    GltfReader(const tinygltf::Model& model, const std::string& name, const GltfLimits& limits, bool binary)
        : model_(model), name_(name), binary_(binary), max_elements_(limits.max_elements),
          decoder_(model, name, limits, binary) {}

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

    // Adds `count` to the running total of vertices or triangles, which must stay
    // below GltfLimits::max_elements (solidkit's 32-bit indices).
    void countElements(size_t& total, size_t count, const char* what, const std::string& where) const {
        if (count >= max_elements_ - total)
            fail(name_,
                 where + " takes the " + what + " of the scene to " + std::to_string(total) + " + " +
                     std::to_string(count) + ", past solidkit's limit of " + std::to_string(max_elements_ - 1),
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

    // A skin's joints as the file has them, decoded once per skin.
    struct SkinData {
        std::vector<std::string> names;
        std::vector<SkinJoint> joints;  // bind_from_positions not yet set
    };

    // Joint names and skeleton of a node's skin (empty when it has none): the
    // joint nodes' names, "node<N>" where unnamed; bind_from_positions set for
    // positions placed by `world`. Throws for a skin, joint or inverse bind
    // matrix accessor that is broken.
    SkinData skinOf(const tinygltf::Node& node, int index, const Affine& world) {
        if (node.skin < 0) return {};
        if (static_cast<size_t>(node.skin) >= model_.skins.size())
            corrupt("node " + std::to_string(index) + " refers to skin " + std::to_string(node.skin) +
                    ", which does not exist (the file has " + std::to_string(model_.skins.size()) + ")");
        skins_.resize(model_.skins.size());
        std::optional<SkinData>& cached = skins_[static_cast<size_t>(node.skin)];
        if (!cached) cached = readSkinJoints(node.skin);
        // note: charged per instance, as each keeps its own copy of the names and skeleton.
        decoder_.charge(cached->names.size() * (1 + sizeof(SkinJoint) / sizeof(double)),
                        "the joints of skin " + std::to_string(node.skin) + " for node " + std::to_string(index));
        SkinData out = *cached;
        const std::optional<Affine> to_mesh = inverse(world);
        if (!to_mesh) {
            // note: the positions were collapsed by the node's transform; bind space cannot be reached from them.
            report_.warnings.push_back("node " + std::to_string(index) +
                                       "'s transform is singular: the skeleton of its skin is not kept");
            out.joints.clear();
            return out;
        }
        for (SkinJoint& j : out.joints) j.bind_from_positions = j.inverse_bind * *to_mesh;
        return out;
    }

    SkinData readSkinJoints(int skin_index) {
        const tinygltf::Skin& skin = model_.skins[static_cast<size_t>(skin_index)];
        const std::string where = "skin " + std::to_string(skin_index);
        if (skin.joints.size() > std::numeric_limits<uint16_t>::max())
            fail(name_, where + " has " + std::to_string(skin.joints.size()) + " joints",
                 "solidkit keeps at most 65535 joints per mesh");
        SkinData out;
        std::unordered_map<int, uint32_t> joint_of_node;  // node -> joint index
        for (size_t k = 0; k < skin.joints.size(); ++k) {
            const int j = skin.joints[k];
            if (j < 0 || static_cast<size_t>(j) >= model_.nodes.size())
                corrupt(where + " has joint node " + std::to_string(j) + ", which does not exist");
            if (!joint_of_node.emplace(j, static_cast<uint32_t>(k)).second)
                corrupt(where + " lists node " + std::to_string(j) + " twice among its joints");
            const std::string& n = model_.nodes[static_cast<size_t>(j)].name;
            out.names.push_back(n.empty() ? "node" + std::to_string(j) : n);
        }
        // Inverse bind matrices: identity when the skin has none (glTF 2.0, Skins).
        std::vector<Affine> inverse_binds(skin.joints.size());
        if (skin.inverseBindMatrices >= 0) {
            const Elements m = decoder_.decode(skin.inverseBindMatrices, Semantic::InverseBindMatrix,
                                               "inverseBindMatrices of " + where);
            if (m.count < skin.joints.size())
                corrupt("accessor " + std::to_string(skin.inverseBindMatrices) + " (inverseBindMatrices of " + where +
                        ") has " + std::to_string(m.count) + " matrices for " + std::to_string(skin.joints.size()) +
                        " joints");
            for (size_t k = 0; k < skin.joints.size(); ++k) {
                std::array<double, 16> c{};  // column-major
                for (int e = 0; e < 16; ++e) {
                    c[static_cast<size_t>(e)] = m.at(k, e);
                    if (!std::isfinite(c[static_cast<size_t>(e)]))
                        corrupt(where + "'s inverse bind matrix " + std::to_string(k) + " has a number that is not finite");
                }
                // note: glTF matrices are affine; float exporters leave the last row
                // a few ulps off 0 0 0 1, which is taken as affine.
                if (!(std::fabs(c[3]) <= 1e-5 && std::fabs(c[7]) <= 1e-5 && std::fabs(c[11]) <= 1e-5 &&
                      std::fabs(c[15] - 1) <= 1e-5))
                    fail(name_, where + "'s inverse bind matrix " + std::to_string(k) +
                                    " is not affine (its last row is not 0 0 0 1)",
                         "glTF inverse bind matrices must be affine; export the skin again");
                inverse_binds[k] = affineFromColumns(c);
            }
        }
        // note: once per file, not per skin: a file of many skins stays linear.
        if (!parents_) {
            parents_ = nodeParents();
            worlds_.assign(model_.nodes.size(), std::nullopt);
        }
        const std::vector<int>& parents = *parents_;
        for (size_t k = 0; k < skin.joints.size(); ++k) {
            const int node = skin.joints[k];
            const tinygltf::Node& n = model_.nodes[static_cast<size_t>(node)];
            SkinJoint joint;
            joint.inverse_bind = inverse_binds[k];
            const int parent = parents[static_cast<size_t>(node)];
            if (const auto above = joint_of_node.find(parent); above != joint_of_node.end())
                joint.parent = above->second;
            else if (parent >= 0)
                joint.parent_world = nodeWorld(parent, parents, worlds_);
            // Checked (sizes, affine) as the scene's transforms are.
            (void)localTransform(n, node);
            if (!n.matrix.empty()) {
                std::array<double, 16> c{};
                std::copy(n.matrix.begin(), n.matrix.end(), c.begin());
                joint.matrix = c;
            } else {
                if (!n.translation.empty()) joint.translation = {n.translation[0], n.translation[1], n.translation[2]};
                if (!n.rotation.empty()) joint.rotation = {n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]};
                if (!n.scale.empty()) joint.scale = {n.scale[0], n.scale[1], n.scale[2]};
            }
            out.joints.push_back(joint);
        }
        return out;
    }

    static Affine affineFromColumns(const std::array<double, 16>& c) {
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 3; ++col) a.linear[r][col] = c[static_cast<size_t>(col * 4 + r)];
        a.offset = {c[12], c[13], c[14]};
        return a;
    }

    // Each node's parent (-1: none), over every node of the file; throws when
    // a child does not exist or has two parents, or the nodes form a cycle.
    std::vector<int> nodeParents() const {
        const size_t count = model_.nodes.size();
        std::vector<int> parents(count, -1);
        for (size_t i = 0; i < count; ++i)
            for (int c : model_.nodes[i].children) {
                if (c < 0 || static_cast<size_t>(c) >= count)
                    corrupt("node " + std::to_string(i) + " has child " + std::to_string(c) +
                            ", which does not exist (the file has " + std::to_string(count) + " nodes)");
                if (parents[static_cast<size_t>(c)] >= 0)
                    corrupt("node " + std::to_string(c) + " is a child of nodes " +
                            std::to_string(parents[static_cast<size_t>(c)]) + " and " + std::to_string(i) +
                            " (glTF nodes form trees: one parent each)");
                parents[static_cast<size_t>(c)] = static_cast<int>(i);
            }
        // No cycle: each walk up stops at a root or at a node already cleared
        // (state 2); meeting a node of the walk itself (state 1) is a cycle. O(nodes).
        std::vector<uint8_t> state(count, 0);
        std::vector<int> walk;
        for (size_t i = 0; i < count; ++i) {
            walk.clear();
            for (int at = static_cast<int>(i); at >= 0 && state[static_cast<size_t>(at)] != 2;
                 at = parents[static_cast<size_t>(at)]) {
                if (state[static_cast<size_t>(at)] == 1) corrupt("node " + std::to_string(at) + " is its own ancestor");
                state[static_cast<size_t>(at)] = 1;
                walk.push_back(at);
            }
            for (int w : walk) state[static_cast<size_t>(w)] = 2;
        }
        return parents;
    }

    // The world transform of `node` at rest: its own and its ancestors', each
    // node's kept in `worlds` (one slot per node), so that many calls cost
    // O(nodes) together.
    Affine nodeWorld(int node, const std::vector<int>& parents, std::vector<std::optional<Affine>>& worlds) const {
        std::vector<int> chain;
        for (int at = node; at >= 0 && !worlds[static_cast<size_t>(at)]; at = parents[static_cast<size_t>(at)]) chain.push_back(at);
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const int parent = parents[static_cast<size_t>(*it)];
            const Affine above = parent >= 0 ? *worlds[static_cast<size_t>(parent)] : Affine{};
            worlds[static_cast<size_t>(*it)] = above * localTransform(model_.nodes[static_cast<size_t>(*it)], *it);
        }
        return *worlds[static_cast<size_t>(node)];
    }

    // All primitives of one (node, mesh) pair, in world coordinates, as one part.
    Mesh readInstance(const Instance& instance) {
        const tinygltf::Node& node = model_.nodes[static_cast<size_t>(instance.node)];
        const tinygltf::Mesh& gltf_mesh = model_.meshes[static_cast<size_t>(instance.mesh)];
        const SkinData skin = skinOf(node, instance.node, instance.world);
        Mesh part;
        for (size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
            Mesh primitive = readPrimitive(instance, p, skin);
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

    // One primitive of an instance, in world coordinates; empty when it is
    // skipped (a line primitive, or one without POSITION), which read() counts.
    Mesh readPrimitive(const Instance& instance, size_t index, const SkinData& skin) {
        const tinygltf::Primitive& primitive = model_.meshes[static_cast<size_t>(instance.mesh)].primitives[index];
        const std::string where = "mesh " + std::to_string(instance.mesh) + " primitive " + std::to_string(index);
        const std::optional<int> mode = readableMode(primitive, where);
        if (!mode) return {};
        const std::optional<int> position = positionAccessor(primitive, where);
        if (!position) return {};
        Mesh out;
        readPositions(*position, where, instance.world, out);
        const size_t n = out.positions.size();
        readNormalsAndUvs(primitive, where, instance.world, out);
        // note: JOINTS_0/WEIGHTS_0 mean nothing without the node's skin, which names the joints.
        if (!skin.names.empty()) readSkin(primitive, where, n, skin, out);
        // note: a POINTS primitive's indices are checked too, though they make no triangles.
        const std::vector<uint32_t> order = indexOrder(primitive, where, n);
        if (*mode != kModePoints) buildTriangles(*mode, order, where, determinant(instance.world.linear) < 0, out);
        countElements(total_triangles_, out.triangles.size(), "triangles", where);
        return out;
    }

    // The primitive's mode (TRIANGLES when it has none); nullopt for the line
    // modes, which are counted and skipped.
    std::optional<int> readableMode(const tinygltf::Primitive& primitive, const std::string& where) {
        const int mode = primitive.mode == -1 ? kModeTriangles : primitive.mode;  // tinygltf: -1 when absent
        if (mode < 0 || mode > kModeFan) corrupt(where + " has mode " + std::to_string(mode) + ", which glTF does not define");
        // note: a POINTS primitive is read as vertices without triangles, not skipped:
        // it is how a point cloud is stored (and how writeGltf stores one).
        if (mode != kModePoints && mode != kModeTriangles && mode != kModeStrip && mode != kModeFan) {
            ++line_primitives_;
            return std::nullopt;
        }
        return mode;
    }

    // The POSITION accessor of the primitive; nullopt when it has none (counted
    // and skipped). A Draco-compressed primitive is refused.
    std::optional<int> positionAccessor(const tinygltf::Primitive& primitive, const std::string& where) {
        const auto position_it = primitive.attributes.find("POSITION");
        if (primitive.extensions.count("KHR_draco_mesh_compression") > 0 &&
            (position_it == primitive.attributes.end() || decoder_.hasNoData(position_it->second)))
            fail(name_, where + " is compressed with KHR_draco_mesh_compression, which solidkit does not decode",
                 decompressFix(binary_));
        if (position_it == primitive.attributes.end()) {
            ++positionless_primitives_;
            return std::nullopt;
        }
        return position_it->second;
    }

    // The positions of accessor `accessor`, mapped by `world`, into `out`; they
    // count towards the scene's vertices.
    void readPositions(int accessor, const std::string& where, const Affine& world, Mesh& out) {
        const Elements positions = decoder_.decode(accessor, Semantic::Position, "POSITION of " + where);
        const size_t n = positions.count;
        countElements(total_vertices_, n, "vertices", where);
        report_.file_vertices += n;
        const bool identity = isIdentity(world);
        out.positions.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const Vec3 p = positions.vec3(i);
            out.positions[i] = identity ? p : world.linear * p + world.offset;
        }
    }

    // The attribute `key` of the primitive decoded, checked to have one element per
    // vertex (`n`); nullopt when the primitive has none.
    std::optional<Elements> vertexAttribute(const tinygltf::Primitive& primitive, const char* key, Semantic semantic,
                                            const std::string& where, size_t n) {
        const auto it = primitive.attributes.find(key);
        if (it == primitive.attributes.end()) return std::nullopt;
        Elements e = decoder_.decode(it->second, semantic, std::string(key) + " of " + where);
        if (e.count != n)
            corrupt("accessor " + std::to_string(it->second) + " (" + key + " of " + where + ") has " +
                    std::to_string(e.count) + " elements, but POSITION has " + std::to_string(n));
        return e;
    }

    // NORMAL (mapped to world directions, unit length) and TEXCOORD_0 into `out`.
    void readNormalsAndUvs(const tinygltf::Primitive& primitive, const std::string& where, const Affine& world,
                           Mesh& out) {
        const size_t n = out.positions.size();
        if (auto normals = vertexAttribute(primitive, "NORMAL", Semantic::Normal, where, n)) {
            const Mat3 to_world = normalMatrix(world.linear);
            out.normals.resize(n);
            for (size_t i = 0; i < n; ++i) out.normals[i] = normalized(to_world * normals->vec3(i));
        }
        if (auto uvs = vertexAttribute(primitive, "TEXCOORD_0", Semantic::TexCoord, where, n)) {
            out.uvs.resize(n);
            for (size_t i = 0; i < n; ++i) out.uvs[i] = {uvs->at(i, 0), uvs->at(i, 1)};
        }
    }

    // The vertex order of the primitive: its indices, each checked to be below
    // the `n` vertices, or 0 .. n-1 when it has none.
    std::vector<uint32_t> indexOrder(const tinygltf::Primitive& primitive, const std::string& where, size_t n) {
        std::vector<uint32_t> order;
        if (primitive.indices >= 0) {
            const Elements indices = decoder_.decode(primitive.indices, Semantic::Indices, "indices of " + where);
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
        return order;
    }

    // JOINTS_0 and WEIGHTS_0 into `out`, with the skin's joint names and
    // skeleton; a used joint index must name one of them. Either attribute
    // alone is ignored, with a warning.
    void readSkin(const tinygltf::Primitive& primitive, const std::string& where, size_t n, const SkinData& skin,
                  Mesh& out) {
        const std::vector<std::string>& joint_names = skin.names;
        const auto joints_it = primitive.attributes.find("JOINTS_0");
        const auto weights_it = primitive.attributes.find("WEIGHTS_0");
        if (joints_it == primitive.attributes.end() || weights_it == primitive.attributes.end()) {
            if (joints_it != weights_it)
                report_.warnings.push_back(where + ": JOINTS_0 without WEIGHTS_0 (or the reverse) ignored");
            return;
        }
        const Elements joints = decoder_.decode(joints_it->second, Semantic::Joints, "JOINTS_0 of " + where);
        const Elements weights = decoder_.decode(weights_it->second, Semantic::Weights, "WEIGHTS_0 of " + where);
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
        out.skeleton = skin.joints;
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

    const tinygltf::Model& model_;
    const std::string& name_;
    const bool binary_;
    const size_t max_elements_;
    AccessorDecoder decoder_;
    size_t total_vertices_ = 0;
    size_t total_triangles_ = 0;
    ReadReport report_;
    size_t line_primitives_ = 0;
    size_t positionless_primitives_ = 0;
    size_t stitch_triangles_ = 0;
    std::vector<std::optional<SkinData>> skins_;  // by skin index, decoded on first use
    std::optional<std::vector<int>> parents_;     // every node's parent (-1: none), once a skin needs them
    std::vector<std::optional<Affine>> worlds_;   // nodes' rest world transforms, as nodeWorld finds them
};

}  // namespace
}  // namespace gltf

ReadResult readGltfWithLimits(std::string_view bytes, Format format, const std::string& name,
                              const std::filesystem::path& base_dir, const GltfLimits& limits) {
    bool binary = false;
    std::vector<std::string> warnings;
    const tinygltf::Model model = gltf::loadModel(bytes, format, name, base_dir, binary, warnings);
    ReadResult result = gltf::GltfReader(model, name, limits, binary).read();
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

}  // namespace solidkit::io::detail
