// Bounding volume hierarchy over boxes (the talk Interaction With 3D Geometry,
// slides 14-18): its nodes and its two builds. The queries over it are the
// triangle tree's (triangle_tree.h), which ray queries, containment,
// self-intersection checks and decomposition walk instead of testing every
// triangle.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/base/math.h"

namespace solidkit {

// 32 bytes: the box is kept in float, rounded outward, so a node still
// contains everything under it; two nodes share a cache line.
struct BvhNode {
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    uint32_t start = 0;  // leaf: first index into Bvh::order; inner: index of the first child (the second is start + 1)
    uint32_t count = 0;  // leaf: how many primitives (> 0); inner: 0
    bool leaf() const { return count > 0; }
    Aabb box() const { return {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
    void setBox(const Aabb& b) { roundOutward(b, lo, hi); }

    // b's float box, rounded outward: every point of b is inside it. A
    // double beyond float's range becomes float's largest value or infinity.
    static void roundOutward(const Aabb& b, float (&lo)[3], float (&hi)[3]) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = static_cast<float>(b.lo[k]);
            if (lo[k] > b.lo[k]) lo[k] = std::nextafter(lo[k], -std::numeric_limits<float>::infinity());
            hi[k] = static_cast<float>(b.hi[k]);
            if (hi[k] < b.hi[k]) hi[k] = std::nextafter(hi[k], std::numeric_limits<float>::infinity());
        }
    }
};

// A box in float, rounded outward (BvhNode::roundOutward): half an Aabb's
// memory, for the boxes a build or a pair walk keeps per primitive. Boxes
// that meet in double meet here too (the reverse need not hold).
struct FloatBox {
    float lo[3], hi[3];
    static FloatBox around(const Aabb& b) {
        FloatBox f;
        BvhNode::roundOutward(b, f.lo, f.hi);
        return f;
    }
    bool meets(const FloatBox& o) const {
        return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1] && lo[2] <= o.hi[2] &&
               o.lo[2] <= hi[2];
    }
};

struct BvhOptions {
    uint32_t max_leaf = 4;            // a node with more primitives is always split (when its centroids differ)
    uint32_t bins = 32;               // binned surface area heuristic: candidate planes per axis
    double traversal_cost = 1.0;      // SAH cost of visiting a node, relative to testing one primitive
    // buildBvh builds the subtrees below its top levels on this many threads
    // (0: one per core); the tree is the same for any number.
    int threads = 0;
    // TriangleTree over triangles (and so RayTracer): build with
    // buildSpatialBvh (the SBVH) instead of buildBvh.
    bool spatial_splits = false;
    // buildSpatialBvh only: spatial splits are tried where the two children of
    // the best object split overlap by more than spatial_alpha × the root's
    // surface area, and stop once the duplicated references reach
    // max_duplication × the number of triangles.
    double spatial_alpha = 1e-5;
    double max_duplication = 1.0;
};

struct Bvh {
    std::vector<BvhNode> nodes;   // nodes[0] is the root (no nodes for no primitives); siblings are adjacent
    std::vector<uint32_t> order;  // primitive indices, leaf after leaf
};

// Top-down build with the binned surface area heuristic (Wald 2007, "On fast
// construction of SAH-based bounding volume hierarchies"): each node is split at
// the bin boundary, on the axis of largest centroid extent or any other, that
// minimises traversal_cost + (area_left·n_left + area_right·n_right) / area;
// a node stays a leaf when that is no cheaper than testing its primitives and
// it holds at most max_leaf. The top is split serially into up to 16 subtrees,
// which are built in parallel. Deterministic: the same boxes give the same tree,
// whatever the number of threads. Throws Error{Geometry} for 2^32 - 1 boxes or
// more (the tree's indices are 32-bit).
Bvh buildBvh(std::span<const Aabb> boxes, const BvhOptions& options = {});
// The same tree over triangles' bounding boxes (indices into positions), each
// taken from its corners as the build needs it: no array of the boxes is held.
Bvh buildBvh(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles,
             const BvhOptions& options = {});

// A BVH over triangles with spatial splits (Stich, Friedrich and Dietrich 2009,
// "Spatial splits in bounding volume hierarchies", the SBVH): where the best
// object split leaves children that overlap, split space instead, clipping the
// triangles that straddle the plane into both children. Long thin triangles no
// longer inflate every box around them. `order` then names some triangles more
// than once (once per leaf a piece of them is in); a leaf's box bounds the
// pieces of its triangles, not necessarily the whole triangles. Deterministic.
// Throws Error{Geometry} for 2^32 - 1 triangles or more.
Bvh buildSpatialBvh(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles,
                    const BvhOptions& options = {});

}  // namespace solidkit
