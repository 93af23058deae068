// glTF and GLB output: a Mesh as one glTF 2.0 scene, serialised by tinygltf.
//
// 1. Coordinates, texture coordinates and weights must fit float32, which glTF
//    stores (rounding is a warning); normals are made unit length and skin
//    weights made to sum to one, as glTF requires (glTF-Validator checks both).
// 2. One node, mesh and TRIANGLES primitive per part, re-indexed to the part's
//    own vertices (u16 indices while they fit, else u32); vertices no triangle
//    uses are a POINTS primitive.
// 3. Joints become nodes under one "skeleton" root with one skin over them.
//    With WriteOptions::part_joints the parts hang on the skeleton instead: a
//    node per joint, named and parented as the skeleton, with its rest
//    transform, each part the mesh of its joint's node, no skin.
// 4. With WriteOptions::colour_parts each part has its own material, its base
//    colour the hue k * 0.618... turns (the golden ratio's fraction: any run
//    of consecutive parts gets well-spread hues), saturation 0.65, value 0.95.
// 5. Attributes are float32 in one buffer of 4-byte-aligned views (base64 in
//    .gltf, the BIN chunk in .glb); nothing depends on time or addresses, so
//    equal meshes give equal bytes.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>

#include "core/base/error.h"
#include "core/mesh/mesh.h"
#include "io/gltf_internal.h"
#include "io/readers.h"

namespace solidkit::io::detail {
namespace gltf {
namespace {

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

// Part k's base colour (linear RGBA): hue k * (golden ratio - 1) turns, as
// the top of this file says.
std::vector<double> partColour(size_t k) {
    const double turns = static_cast<double>(k) * 0.6180339887498949;
    const double h = (turns - std::floor(turns)) * 6.0, s = 0.65, v = 0.95;
    const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h) % 6) {
        case 0: r = c, g = x; break;
        case 1: r = x, g = c; break;
        case 2: g = c, b = x; break;
        case 3: g = x, b = c; break;
        case 4: r = x, b = c; break;
        default: r = c, b = x; break;
    }
    return {r + m, g + m, b + m, 1.0};
}

class GltfWriter {
public:
    GltfWriter(const Mesh& mesh, const std::vector<Vec3>& normals, const std::vector<std::array<double, 4>>& weights,
               const WriteOptions& options)
        : mesh_(mesh), normals_(normals), weights_(weights), options_(options) {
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
        if (!options_.part_joints.empty()) {
            checkPartJoints(part_triangles.size());
            scene_nodes = addSkeletonNodes();
            for (size_t p = 0; p < part_triangles.size(); ++p) {
                if (part_triangles[p].empty()) continue;
                tinygltf::Node& node = model_.nodes[options_.part_joints[p]];
                node.mesh = addMesh(names[p], partPrimitive(part_triangles[p], false, p));
            }
            if (!loose.empty()) report.dropped.push_back("vertices no triangle uses (parts on joints hold triangles only)");
            return finish(scene_nodes);
        }
        for (size_t p = 0; p < part_triangles.size(); ++p) {
            if (part_triangles[p].empty()) continue;
            scene_nodes.push_back(addNode(names[p], partPrimitive(part_triangles[p], skin, p), skin));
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
        return finish(scene_nodes);
    }

private:
    tinygltf::Model finish(std::vector<int> scene_nodes) {
        if (options_.morph_animation) addMorphAnimation(*options_.morph_animation);
        if (options_.rotation_animation) scene_nodes = {addRotationAnimation(*options_.rotation_animation, scene_nodes)};
        tinygltf::Scene scene;
        scene.nodes = scene_nodes;
        model_.scenes.push_back(std::move(scene));
        model_.defaultScene = 0;
        if (model_.buffers[0].data.empty()) model_.buffers.clear();  // glTF buffers must not be empty
        return std::move(model_);
    }

    // WriteOptions::morph_animation: one POSITION target per frame, the
    // displacements of the primitive's vertices (in its order) from the
    // positions written.
    void addMorphTargets(tinygltf::Primitive& p, const std::vector<uint32_t>& vertices) {
        const WriteOptions::MorphAnimation& a = *options_.morph_animation;
        for (const std::vector<Vec3>& frame : a.frames) {
            if (frame.size() != mesh_.positions.size())
                throw Error(Errc::Internal, "glTF output: a morph frame of " + std::to_string(frame.size()) +
                                                " positions for a mesh of " + std::to_string(mesh_.positions.size()));
            std::vector<float> d(vertices.size() * 3);
            std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
            for (size_t i = 0; i < vertices.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    // The displacement from the float32 position written, so that base + target is the frame's float.
                    const auto base = static_cast<float>(mesh_.positions[vertices[i]][c]);
                    const auto f = static_cast<float>(static_cast<double>(static_cast<float>(frame[vertices[i]][c])) - base);
                    d[i * 3 + static_cast<size_t>(c)] = f;
                    lo[static_cast<size_t>(c)] = std::min(lo[static_cast<size_t>(c)], static_cast<double>(f));
                    hi[static_cast<size_t>(c)] = std::max(hi[static_cast<size_t>(c)], static_cast<double>(f));
                }
            std::map<std::string, int> target;
            target["POSITION"] = addAccessor(d.data(), d.size() * 4, kFloat, TINYGLTF_TYPE_VEC3, vertices.size(), kTargetVertices);
            model_.accessors.back().minValues = lo;  // required for POSITION, targets too
            model_.accessors.back().maxValues = hi;
            p.targets.push_back(std::move(target));
        }
    }

    // WriteOptions::morph_animation: every mesh's weights stepped through the
    // frames, one channel per node with a mesh over one shared sampler.
    void addMorphAnimation(const WriteOptions::MorphAnimation& a) {
        const size_t n = a.times.size();
        if (n == 0 || a.frames.size() != n)
            throw Error(Errc::Internal, "glTF output: a morph animation with " + std::to_string(n) + " times and " +
                                            std::to_string(a.frames.size()) + " frames");
        for (tinygltf::Mesh& mesh : model_.meshes) mesh.weights.assign(n, 0.0);
        std::vector<float> times(n), weights(n * n, 0.0f);
        for (size_t k = 0; k < n; ++k) {
            times[k] = static_cast<float>(a.times[k]);
            weights[k * n + k] = 1.0f;
        }
        tinygltf::AnimationSampler sampler;
        sampler.input = addAccessor(times.data(), times.size() * 4, kFloat, TINYGLTF_TYPE_SCALAR, n, 0);
        model_.accessors.back().minValues = {static_cast<double>(times.front())};
        model_.accessors.back().maxValues = {static_cast<double>(times.back())};
        sampler.output = addAccessor(weights.data(), weights.size() * 4, kFloat, TINYGLTF_TYPE_SCALAR, n * n, 0);
        sampler.interpolation = "STEP";
        tinygltf::Animation animation;
        animation.name = "frames";
        animation.samplers.push_back(std::move(sampler));
        for (size_t node = 0; node < model_.nodes.size(); ++node) {
            if (model_.nodes[node].mesh < 0) continue;
            tinygltf::AnimationChannel channel;
            channel.sampler = 0;
            channel.target_node = static_cast<int>(node);
            channel.target_path = "weights";
            animation.channels.push_back(std::move(channel));
        }
        model_.animations.push_back(std::move(animation));
    }

    // WriteOptions::rotation_animation: the "spin" node over the "pivot" node
    // over `children`, and the animation of spin's rotation; returns spin.
    int addRotationAnimation(const WriteOptions::RotationAnimation& a, const std::vector<int>& children) {
        const size_t n = a.times.size();
        if (n == 0 || a.rotations.size() != n)
            throw Error(Errc::Internal, "glTF output: a rotation animation with " + std::to_string(n) + " times and " +
                                            std::to_string(a.rotations.size()) + " rotations");
        tinygltf::Node pivot;
        pivot.name = "pivot";
        pivot.translation = {-a.pivot.x, -a.pivot.y, -a.pivot.z};
        pivot.children = children;
        model_.nodes.push_back(std::move(pivot));
        tinygltf::Node spin;
        spin.name = "spin";
        spin.translation = {a.pivot.x, a.pivot.y, a.pivot.z};
        spin.children = {static_cast<int>(model_.nodes.size() - 1)};
        model_.nodes.push_back(std::move(spin));
        const int spin_index = static_cast<int>(model_.nodes.size() - 1);

        std::vector<float> times(n), rotations(n * 4);
        for (size_t k = 0; k < n; ++k) {
            times[k] = static_cast<float>(a.times[k]);
            const Quat q = a.rotations[k];
            const std::array<double, 4> xyzw{q.x, q.y, q.z, q.w};
            for (size_t c = 0; c < 4; ++c) rotations[k * 4 + c] = static_cast<float>(xyzw[c]);
        }
        tinygltf::AnimationSampler sampler;
        sampler.input = addAccessor(times.data(), times.size() * 4, kFloat, TINYGLTF_TYPE_SCALAR, n, 0);
        model_.accessors.back().minValues = {static_cast<double>(times.front())};  // required for an animation input
        model_.accessors.back().maxValues = {static_cast<double>(times.back())};
        sampler.output = addAccessor(rotations.data(), rotations.size() * 4, kFloat, TINYGLTF_TYPE_VEC4, n, 0);
        sampler.interpolation = "LINEAR";
        tinygltf::AnimationChannel channel;
        channel.sampler = 0;
        channel.target_node = spin_index;
        channel.target_path = "rotation";
        tinygltf::Animation animation;
        animation.name = "spin";
        animation.samplers.push_back(std::move(sampler));
        animation.channels.push_back(std::move(channel));
        model_.animations.push_back(std::move(animation));
        return spin_index;
    }

    // part_joints is one joint per part, each a joint of the skeleton, none twice
    // (the contract of WriteOptions::part_joints; a broken one is solidkit's bug).
    void checkPartJoints(size_t parts) const {
        const size_t joints = mesh_.skeleton.size();
        if (options_.part_joints.size() != parts || joints != mesh_.joint_names.size())
            throw Error(Errc::Internal, "glTF output: part_joints has " + std::to_string(options_.part_joints.size()) +
                                            " entries for " + std::to_string(parts) + " parts and " +
                                            std::to_string(joints) + " joints");
        std::vector<bool> taken(joints, false);
        for (uint32_t j : options_.part_joints) {
            if (j >= joints || taken[j])
                throw Error(Errc::Internal, "glTF output: part_joints names joint " + std::to_string(j) +
                                                " twice or past the skeleton's " + std::to_string(joints));
            taken[j] = true;
        }
    }

    // One node per joint (node index = joint index), named, parented and placed
    // as the skeleton; returns the scene's roots: the root joints whose parent
    // transform is identity, and a "skeleton_root" node per distinct parent
    // transform of the others (in joint order; "skeleton_root_2"... after the first).
    std::vector<int> addSkeletonNodes() {
        const size_t joints = mesh_.skeleton.size();
        for (size_t j = 0; j < joints; ++j) {
            const SkinJoint& joint = mesh_.skeleton[j];
            tinygltf::Node node;
            node.name = mesh_.joint_names[j];
            if (joint.matrix) {
                node.matrix.assign(joint.matrix->begin(), joint.matrix->end());
            } else {
                if (!(joint.translation == Vec3{})) node.translation = {joint.translation.x, joint.translation.y, joint.translation.z};
                if (!(joint.rotation == Quat{})) node.rotation = {joint.rotation.x, joint.rotation.y, joint.rotation.z, joint.rotation.w};
                if (!(joint.scale == Vec3{1, 1, 1})) node.scale = {joint.scale.x, joint.scale.y, joint.scale.z};
            }
            model_.nodes.push_back(std::move(node));
        }
        std::vector<int> roots;
        std::vector<std::pair<AffineMap, int>> wrappers;
        for (size_t j = 0; j < joints; ++j) {
            const SkinJoint& joint = mesh_.skeleton[j];
            if (joint.parent) {
                model_.nodes[*joint.parent].children.push_back(static_cast<int>(j));
                continue;
            }
            if (joint.parent_world == AffineMap{}) {
                roots.push_back(static_cast<int>(j));
                continue;
            }
            auto it = std::find_if(wrappers.begin(), wrappers.end(),
                                   [&](const auto& w) { return w.first == joint.parent_world; });
            if (it == wrappers.end()) {
                tinygltf::Node wrapper;
                wrapper.name = wrappers.empty() ? "skeleton_root" : "skeleton_root_" + std::to_string(wrappers.size() + 1);
                const AffineMap& a = joint.parent_world;
                wrapper.matrix = {a.linear[0][0], a.linear[1][0], a.linear[2][0], 0, a.linear[0][1], a.linear[1][1],
                                  a.linear[2][1], 0, a.linear[0][2], a.linear[1][2], a.linear[2][2], 0,
                                  a.offset.x,     a.offset.y,     a.offset.z,     1};
                model_.nodes.push_back(std::move(wrapper));
                wrappers.emplace_back(joint.parent_world, static_cast<int>(model_.nodes.size() - 1));
                roots.push_back(wrappers.back().second);
                it = wrappers.end() - 1;
            }
            model_.nodes[static_cast<size_t>(it->second)].children.push_back(static_cast<int>(j));
        }
        return roots;
    }

    // The TRIANGLES primitive of part `part`: its vertices re-indexed in
    // ascending mesh order, its own material when colour_parts asks.
    tinygltf::Primitive partPrimitive(const std::vector<Triangle>& triangles, bool skin, size_t part) {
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
        tinygltf::Primitive p = primitive(vertices, indices, skin);
        if (options_.colour_parts) p.material = addMaterial(part);
        return p;
    }

    int addMaterial(size_t part) {
        tinygltf::Material material;
        material.name = "part_" + std::to_string(part);
        material.pbrMetallicRoughness.baseColorFactor = partColour(part);
        // Not metal (glTF's default metallicFactor is 1, which shows a base colour dark).
        material.pbrMetallicRoughness.metallicFactor = 0.0;
        material.pbrMetallicRoughness.roughnessFactor = 0.9;
        model_.materials.push_back(std::move(material));
        return static_cast<int>(model_.materials.size() - 1);
    }

    int addMesh(const std::string& name, tinygltf::Primitive&& only_primitive) {
        tinygltf::Mesh mesh;
        mesh.name = name;
        mesh.primitives.push_back(std::move(only_primitive));
        model_.meshes.push_back(std::move(mesh));
        return static_cast<int>(model_.meshes.size() - 1);
    }

    int addNode(const std::string& name, tinygltf::Primitive&& only_primitive, bool skin) {
        tinygltf::Node node;
        node.name = name;
        node.mesh = addMesh(name, std::move(only_primitive));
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
        if (options_.morph_animation) addMorphTargets(p, vertices);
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
    const WriteOptions& options_;
    tinygltf::Model model_;
};

}  // namespace
}  // namespace gltf

std::string writeGltf(const Mesh& mesh, Format format, const WriteOptions& options, WriteReport& report) {
    const bool binary = format == Format::Glb;
    report.encoding = binary ? "glb" : "gltf_embedded";
    bool exact = true;
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        for (int c = 0; c < 3; ++c) exact = gltf::checkFloat(mesh.positions[i][c], "a coordinate", i) && exact;
    for (size_t i = 0; i < mesh.uvs.size(); ++i)
        for (double v : mesh.uvs[i]) gltf::checkFloat(v, "a texture coordinate", i);
    for (size_t i = 0; i < mesh.weights.size(); ++i)
        for (double v : mesh.weights[i]) gltf::checkFloat(v, "a skin weight", i);
    if (!exact) report.warnings.push_back("glTF stores float32: coordinates are rounded");

    const std::vector<Vec3> normals = gltf::unitNormals(mesh, report);
    const std::vector<std::array<double, 4>> weights = mesh.hasSkin() ? gltf::normalisedWeights(mesh, report)
                                                                      : std::vector<std::array<double, 4>>{};
    const tinygltf::Model model = gltf::GltfWriter(mesh, normals, weights, options).build(report);
    std::ostringstream out;
    tinygltf::TinyGLTF writer;
    // note: .gltf is indented for people who read it; GLB's JSON chunk is compact.
    if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/!binary, /*writeBinary=*/binary) || !out)
        throw Error(Errc::Internal, "glTF output: tinygltf could not serialise the model");
    return std::move(out).str();
}

}  // namespace solidkit::io::detail
