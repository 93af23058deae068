// Bounding volume hierarchy over boxes (talk slides 14-18; NOTES.md items 5-9):
// what ray queries, containment, self-intersection checks and decomposition
// walk instead of testing every triangle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"

namespace solidkit {

struct BvhNode {
    Aabb box;
    uint32_t start = 0;  // leaf: first index into Bvh::order; inner: index of the first child (the second is start + 1)
    uint32_t count = 0;  // leaf: how many primitives (> 0); inner: 0
    bool leaf() const { return count > 0; }
};

struct BvhOptions {
    uint32_t max_leaf = 4;            // a node with more primitives is always split (when its centroids differ)
    uint32_t bins = 32;               // binned surface area heuristic: candidate planes per axis
    double traversal_cost = 1.0;      // SAH cost of visiting a node, relative to testing one primitive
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
// it holds at most max_leaf. Deterministic: the same boxes give the same tree.
Bvh buildBvh(std::span<const Aabb> boxes, const BvhOptions& options = {});

// The ray's entry and exit parameters for a box, [t0, t1] clipped to the given
// interval: false when it misses. `inverse` is 1 / direction per axis (±inf
// for a zero component). The exit is widened by 1 + 2γ₃ (Ize 2013, "Robust BVH
// ray traversal") so that rounding never culls a box the ray touches.
bool rayBox(const Aabb& box, Vec3 origin, Vec3 inverse, double& t0, double& t1);

}  // namespace solidkit
