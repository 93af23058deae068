// solidkit::Mesh: an indexed triangle mesh with the attributes a round trip keeps.
//
// Triangles are counter-clockwise seen from outside. Optional per-vertex
// attributes are either empty or exactly one entry per position. A mesh with
// positions and no triangles is a point cloud, and valid.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/base/math.h"

namespace solidkit {

using Triangle = std::array<uint32_t, 3>;

// A named piece of a mesh: an OBJ object/group, a glTF node's primitive set.
struct Part {
    std::string name;
};

// x -> linear * x + offset: a glTF node transform or inverse bind matrix
// (glTF requires both to be affine).
struct AffineMap {
    Mat3 linear = Mat3::identity();
    Vec3 offset;

    Vec3 apply(Vec3 p) const { return linear * p + offset; }
    friend bool operator==(const AffineMap&, const AffineMap&) = default;
};

// The composition a * b (b first).
AffineMap operator*(const AffineMap& a, const AffineMap& b);

// The inverse of `m`; nullopt when its linear part is singular (|det| not
// above 1e-300, or not finite).
std::optional<AffineMap> inverse(const AffineMap& m);

// A skin joint (bone) as the file gives it (glTF 2.0, section Skins): where it
// hangs in the skeleton, its rest transform, and its bind space.
struct SkinJoint {
    // The joint above it, an index into Mesh::skeleton; nullopt for a root
    // joint (its parent node, if any, is not a joint of the skin).
    std::optional<uint32_t> parent;
    // The joint node's local rest transform, as the file gives it: a matrix
    // (column-major, 16 numbers) when the node has one, else translation,
    // rotation and scale (T * R * S).
    std::optional<std::array<double, 16>> matrix;
    Vec3 translation;
    Quat rotation;
    Vec3 scale{1, 1, 1};
    // A root joint's parent node's world transform at rest (identity when the
    // root joint is a root of the scene): what places the skeleton in the scene.
    AffineMap parent_world;
    // The inverse bind matrix from the file (identity when the skin has none):
    // the skinned mesh's own space to the joint's bind space.
    AffineMap inverse_bind;
    // Mesh::positions to the joint's bind space: inverse_bind after the inverse
    // of the transform the reader applied to the skinned positions (a glTF
    // reader places every primitive by its node; skinning ignores that node's
    // transform, so bind space is reached from the mesh's own space).
    AffineMap bind_from_positions;
};

struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;

    // Per-vertex attributes: empty, or one entry per position.
    std::vector<std::array<double, 2>> uvs;      // texture coordinates (u, v), glTF convention (v down)
    std::vector<Vec3> normals;                   // unit vertex normals
    std::vector<std::array<uint16_t, 4>> joints; // skin: JOINTS_0, indices into joint_names
    std::vector<std::array<double, 4>> weights;  // skin: WEIGHTS_0

    // Per-triangle part id (index into parts): empty when the mesh is one part.
    std::vector<uint32_t> triangle_parts;
    std::vector<Part> parts;

    // Skin joints (bones) by name, in the order JOINTS_0 indexes them.
    std::vector<std::string> joint_names;
    // The joints' skeleton: empty, or one entry per joint name, in that order.
    std::vector<SkinJoint> skeleton;

    bool hasUvs() const { return !uvs.empty(); }
    bool hasNormals() const { return !normals.empty(); }
    bool hasSkin() const { return !joints.empty() && !weights.empty(); }
    bool hasParts() const { return !triangle_parts.empty(); }
};

// Convex (or any simple) polygon faces over shared positions: what a convex
// polyhedron's faces are and what polygon-capable formats (OBJ, OFF, PLY) write.
// Face f is corners[face_offsets[f] .. face_offsets[f + 1]), counter-clockwise
// seen from outside; face_offsets has faceCount() + 1 entries and starts at 0.
struct PolygonMesh {
    std::vector<Vec3> positions;
    std::vector<uint32_t> corners;
    std::vector<uint32_t> face_offsets{0};

    size_t faceCount() const { return face_offsets.size() - 1; }
    std::span<const uint32_t> face(size_t f) const {
        return {corners.data() + face_offsets[f], corners.data() + face_offsets[f + 1]};
    }
    void addFace(std::span<const uint32_t> face) {
        corners.insert(corners.end(), face.begin(), face.end());
        face_offsets.push_back(static_cast<uint32_t>(corners.size()));
    }
};

// Bounding box of the positions (all of them, referenced by a triangle or not).
Aabb bounds(const Mesh& mesh);

// Whether every coordinate of every corner of `triangles` is exactly a float
// (a float32 file, or text that holds float values): such corners can be kept
// in float and converted back to the same doubles.
bool cornersAreFloats(std::span<const Vec3> positions, std::span<const Triangle> triangles);

// First structural problem of `mesh`, or nullopt when it is well formed:
// a triangle index past the positions, an attribute array of the wrong size,
// a part id past `parts`, a joint index past `joint_names`, a non-finite value,
// a skeleton not one entry per joint name, or whose parents do not form trees.
// Positions, triangles and part ids are scanned on up to `threads` threads
// (0: one per core); the problem found is the same on any count.
std::optional<std::string> findInvariantViolation(const Mesh& mesh, int threads = 1);

// The triangle indices of each part, in order (size == parts.size(); empty
// when the mesh has no part ids).
std::vector<std::vector<uint32_t>> trianglesByPart(const Mesh& mesh);

// Appends `other` to `mesh`, re-indexing its triangles and parts. Attributes
// present in only one of the two are filled with zeros for the other's vertices;
// joint indices are remapped by joint name. A joint `mesh` already names keeps
// its skeleton entry; a new one takes `other`'s (its parent remapped by name;
// the last of a name `other` repeats), or a root with identity transforms when
// `other` has no skeleton. Where repeated names close a cycle of parents, the
// joint whose link closes it becomes a root.
void append(Mesh& mesh, const Mesh& other);

}  // namespace solidkit
