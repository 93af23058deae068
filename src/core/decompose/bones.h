// Hulls from bones (the talk Interaction With 3D Geometry, slide 32: ragdolls,
// a hand catching coins): one convex hull per skin joint, in the joint's bind
// space, so that an engine can attach each hull to its bone.
//
// 1. Each vertex goes to its dominant joint: the joint with the largest share
//    of the vertex's skin weight (weights of one joint in several slots are
//    added; a tie goes to the lower joint index). A vertex whose dominant
//    share is below BonesOptions::min_weight, or that has no weight, goes to
//    no joint.
// 2. A joint's vertices are mapped to its bind space (SkinJoint::
//    bind_from_positions: the inverse bind matrix) and their convex hull is
//    its hull (convex/hull.h), within the per-hull budget through
//    simplify-hull's outer mode, which still contains every vertex.
// 3. A joint with fewer than four vertices, or whose vertices span no volume
//    (flat within the hull's tolerance, or a slab thinner than
//    BonesOptions::min_thickness_rel of its diagonal), gets no hull; the
//    reason is kept. note: a ring of vertices around a bone is often coplanar
//    in bind space to float rounding; its hull is no collision shape, and its
//    float32 corners, pushed out past their rounding, would travel along the
//    slab far from the vertices (measured on the Fox at --min-weight 0.9:
//    corners 2.6 units out on a 28-unit ring 6e-6 thick).
// Deterministic: joints are independent and written by index, so the result
// is the same on any thread count. CoACD and V-HACD have no such mode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/convex/convex.h"
#include "core/convex/simplify_hull.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct BonesOptions {
    // A vertex counts for its dominant joint only when that joint's share of
    // the vertex's total weight is at least this (0..1). 0 (the default): every
    // weighted vertex counts, so the hulls together hold every vertex.
    double min_weight = 0;
    HullBudget hull_budget;  // per-hull limits (simplify-hull's outer mode); zero: none
    // Corners as float32 values pushed outward past their rounding, for
    // formats that store float32 (glTF, GLB): the written hull still holds
    // its vertices.
    bool float32_corners = false;
    // A hull thinner than this fraction of its points' bounding-box diagonal
    // (thickness 2 * volume / area, a slab's) is flat: skipped. 1e-5 is about
    // 150 float32 rounding steps.
    double min_thickness_rel = 1e-5;
    int threads = 0;  // 0: one per core; the result is the same on any count
};

struct BoneHull {
    uint32_t joint = 0;     // index into Mesh::joint_names and Mesh::skeleton
    size_t vertices = 0;    // vertices bound to the joint (dominant, at or above min_weight)
    std::optional<ConvexPolyhedron> hull;  // in the joint's bind space; nullopt: skipped
    std::string skipped;    // why there is no hull ("2 vertices, fewer than four", ...)
    bool simplified = false;  // replaced by its outer hull within the budget
};

struct BoneDecomposition {
    std::vector<BoneHull> joints;  // one per joint, in joint order
    size_t unbound_vertices = 0;   // vertices below min_weight or without weight
};

// The joint a vertex's weights bind it to most, and that joint's share of its
// total weight (in 0..1); nullopt when the weights sum to zero or less.
struct DominantJoint {
    uint16_t joint = 0;
    double share = 0;
};
std::optional<DominantJoint> dominantJoint(const std::array<uint16_t, 4>& joints, const std::array<double, 4>& weights);

// One hull per joint of a skinned mesh (see the top of this file). Requires
// mesh.hasSkin() and a skeleton of one entry per joint name (asserted; the
// caller reports a mesh without one). Throws Error{Geometry} when no vertex
// is bound to any joint, and what convexHull and simplifyHull throw other than
// for a flat joint.
BoneDecomposition decomposeByBones(const Mesh& mesh, const BonesOptions& options = {});

}  // namespace solidkit
