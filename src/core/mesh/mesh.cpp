// Mesh helpers: bounds, invariant checks, part statistics and concatenation.
#include "core/mesh/mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/base/parallel.h"

namespace solidkit {

AffineMap operator*(const AffineMap& a, const AffineMap& b) { return {a.linear * b.linear, a.linear * b.offset + a.offset}; }

std::optional<AffineMap> inverse(const AffineMap& m) {
    const Mat3& a = m.linear;
    const double det = determinant(a);
    if (!(std::fabs(det) > 1e-300) || !std::isfinite(det)) return std::nullopt;
    // The adjugate over the determinant: row i of the inverse is column i of the cofactors.
    const Vec3 r0{a[0][0], a[0][1], a[0][2]}, r1{a[1][0], a[1][1], a[1][2]}, r2{a[2][0], a[2][1], a[2][2]};
    const Vec3 c0 = cross(r1, r2) / det, c1 = cross(r2, r0) / det, c2 = cross(r0, r1) / det;
    AffineMap out;
    out.linear = Mat3{{{{c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z}}}};
    out.offset = -(out.linear * m.offset);
    return out;
}

Aabb bounds(const Mesh& mesh) {
    Aabb box;
    for (const Vec3& p : mesh.positions) box.grow(p);
    return box;
}

bool cornersAreFloats(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
    for (const Triangle& t : triangles)
        for (uint32_t v : t)
            for (int a = 0; a < 3; ++a)
                if (double(static_cast<float>(positions[v][a])) != positions[v][a]) return false;
    return true;
}

std::optional<std::string> findInvariantViolation(const Mesh& mesh, int threads) {
    constexpr size_t kChunk = size_t{1} << 16;
    const size_t n = mesh.positions.size();
    if (const size_t i = parallelFindFirst(n, kChunk, threads,
                                           [&](size_t begin, size_t end) {
                                               while (begin < end && isFinite(mesh.positions[begin])) ++begin;
                                               return begin;
                                           });
        i < n)
        return "position " + std::to_string(i) + " is not finite";
    const size_t triangles = mesh.triangles.size();
    if (const size_t t = parallelFindFirst(triangles, kChunk, threads,
                                           [&](size_t begin, size_t end) {
                                               for (; begin < end; ++begin) {
                                                   const Triangle& tri = mesh.triangles[begin];
                                                   if (tri[0] >= n || tri[1] >= n || tri[2] >= n) break;
                                               }
                                               return begin;
                                           });
        t < triangles)
        for (uint32_t v : mesh.triangles[t])
            if (v >= n)
                return "triangle " + std::to_string(t) + " indexes vertex " + std::to_string(v) + " of " +
                       std::to_string(n);
    auto sized = [n](size_t s) { return s == 0 || s == n; };
    if (!sized(mesh.uvs.size())) return "uvs has " + std::to_string(mesh.uvs.size()) + " entries, not " + std::to_string(n);
    if (!sized(mesh.normals.size()))
        return "normals has " + std::to_string(mesh.normals.size()) + " entries, not " + std::to_string(n);
    if (!sized(mesh.joints.size()))
        return "joints has " + std::to_string(mesh.joints.size()) + " entries, not " + std::to_string(n);
    if (!sized(mesh.weights.size()))
        return "weights has " + std::to_string(mesh.weights.size()) + " entries, not " + std::to_string(n);
    if (!mesh.triangle_parts.empty()) {
        if (mesh.triangle_parts.size() != mesh.triangles.size()) return "triangle_parts does not match triangles";
        for (uint32_t p : mesh.triangle_parts)
            if (p >= mesh.parts.size()) return "part id " + std::to_string(p) + " has no part";
    }
    for (const auto& j : mesh.joints)
        for (uint16_t k : j)
            if (!mesh.joint_names.empty() && k >= mesh.joint_names.size())
                return "joint index " + std::to_string(k) + " has no joint name";
    if (!mesh.skeleton.empty()) {
        const size_t joints = mesh.skeleton.size();
        if (joints != mesh.joint_names.size())
            return "skeleton has " + std::to_string(joints) + " joints, joint_names " + std::to_string(mesh.joint_names.size());
        for (size_t j = 0; j < joints; ++j) {
            // Following parents from any joint must reach a root within `joints` steps.
            std::optional<uint32_t> at = static_cast<uint32_t>(j);
            for (size_t steps = 0; at; ++steps) {
                if (*at >= joints) return "joint " + std::to_string(j) + "'s ancestor " + std::to_string(*at) + " is past the skeleton";
                if (steps > joints) return "joint " + std::to_string(j) + " is its own ancestor";
                at = mesh.skeleton[*at].parent;
            }
        }
    }
    return std::nullopt;
}

std::vector<std::vector<uint32_t>> trianglesByPart(const Mesh& mesh) {
    std::vector<std::vector<uint32_t>> members(mesh.triangle_parts.empty() ? 0 : mesh.parts.size());
    for (size_t t = 0; t < mesh.triangle_parts.size(); ++t) members[mesh.triangle_parts[t]].push_back(static_cast<uint32_t>(t));
    return members;
}

namespace {

template <class T>
void appendAttribute(std::vector<T>& dst, size_t dst_vertices, const std::vector<T>& src, size_t src_vertices) {
    if (dst.empty() && src.empty()) return;
    dst.resize(dst_vertices);  // zero-fills when `mesh` had none
    if (src.empty())
        dst.resize(dst_vertices + src_vertices);
    else
        dst.insert(dst.end(), src.begin(), src.end());
}

// The skeleton after `other`'s joints were merged into `mesh.joint_names`
// (which had `joints_before` names; joint_map maps other's joints to mesh's):
// one entry per name, the joints new to `mesh` taking other's entries.
void appendSkeleton(Mesh& mesh, size_t joints_before, const Mesh& other, const std::vector<uint16_t>& joint_map) {
    if (mesh.skeleton.empty() && other.skeleton.empty()) return;
    mesh.skeleton.resize(joints_before);  // a mesh with names and no skeleton: identity roots
    mesh.skeleton.resize(mesh.joint_names.size());
    if (other.skeleton.size() != other.joint_names.size()) return;
    for (size_t i = 0; i < other.skeleton.size(); ++i) {
        if (joint_map[i] < joints_before) continue;  // named before: keeps its own entry
        SkinJoint joint = other.skeleton[i];
        if (joint.parent) {
            if (*joint.parent < joint_map.size())
                joint.parent = joint_map[*joint.parent];
            else
                joint.parent.reset();
        }
        mesh.skeleton[joint_map[i]] = joint;
    }
    // note: a name `other` repeats is one joint here, and parents remapped by
    // name can then close a cycle (A under B under another A). Each walk up
    // that returns into itself cuts the link that closed it: that joint
    // becomes a root. Walk states keep it linear.
    const size_t n = mesh.skeleton.size();
    std::vector<uint8_t> state(n, 0);  // 0 unseen, 1 on this walk, 2 reaches a root
    std::vector<size_t> walk;
    for (size_t i = 0; i < n; ++i) {
        walk.clear();
        for (size_t at = i; state[at] != 2;) {
            if (state[at] == 1) {
                mesh.skeleton[walk.back()].parent.reset();
                break;
            }
            state[at] = 1;
            walk.push_back(at);
            const std::optional<uint32_t> up = mesh.skeleton[at].parent;
            if (!up) break;
            at = *up;
        }
        for (size_t w : walk) state[w] = 2;
    }
}

}  // namespace

void append(Mesh& mesh, const Mesh& other) {
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    const size_t other_vertices = other.positions.size();

    // Joint indices of `other` are remapped onto `mesh`'s joint names.
    const size_t joints_before = mesh.joint_names.size();
    std::vector<uint16_t> joint_map(other.joint_names.size());
    if (!other.joint_names.empty()) {
        std::unordered_map<std::string, uint16_t> index;
        for (size_t i = 0; i < mesh.joint_names.size(); ++i) index.emplace(mesh.joint_names[i], static_cast<uint16_t>(i));
        for (size_t i = 0; i < other.joint_names.size(); ++i) {
            auto [it, inserted] = index.emplace(other.joint_names[i], static_cast<uint16_t>(mesh.joint_names.size()));
            if (inserted) mesh.joint_names.push_back(other.joint_names[i]);
            joint_map[i] = it->second;
        }
    }
    appendSkeleton(mesh, joints_before, other, joint_map);
    std::vector<std::array<uint16_t, 4>> other_joints = other.joints;
    if (!joint_map.empty())
        for (auto& j : other_joints)
            for (auto& k : j)
                if (k < joint_map.size()) k = joint_map[k];

    appendAttribute(mesh.uvs, base, other.uvs, other_vertices);
    appendAttribute(mesh.normals, base, other.normals, other_vertices);
    appendAttribute(mesh.joints, base, other_joints, other_vertices);
    appendAttribute(mesh.weights, base, other.weights, other_vertices);
    mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());

    // Parts: a mesh without part ids is one unnamed part.
    const bool either_has_parts = !mesh.parts.empty() || !other.parts.empty();
    if (either_has_parts) {
        // An empty mesh takes `other`'s parts as they are; otherwise a mesh
        // without part ids becomes one unnamed part first.
        if (mesh.parts.empty() && !mesh.triangles.empty()) mesh.parts.push_back(Part{});
        if (mesh.triangle_parts.empty()) mesh.triangle_parts.assign(mesh.triangles.size(), 0);
        const auto part_base = static_cast<uint32_t>(mesh.parts.size());
        if (other.parts.empty()) {
            mesh.parts.push_back(Part{});
            mesh.triangle_parts.insert(mesh.triangle_parts.end(), other.triangles.size(), part_base);
        } else {
            mesh.parts.insert(mesh.parts.end(), other.parts.begin(), other.parts.end());
            for (size_t t = 0; t < other.triangles.size(); ++t)
                mesh.triangle_parts.push_back(part_base + (other.triangle_parts.empty() ? 0 : other.triangle_parts[t]));
        }
    }
    mesh.triangles.reserve(mesh.triangles.size() + other.triangles.size());
    for (const Triangle& t : other.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

}  // namespace solidkit
