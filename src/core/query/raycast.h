// Ray queries against a triangle mesh through the triangle tree (the talk
// Interaction With 3D Geometry, slides 14-18): closest hit, any hit
// (occlusion), every hit, and the number of crossings.
//
// Triangles are tested with the watertight algorithm of Woop, Benthin and Wald
// (2013; watertight.h): a ray through an edge or a vertex exactly is given to
// one triangle only, by a fixed rule. So on a closed mesh a ray through a shared
// edge or vertex hits exactly one of the triangles there, never zero and never
// two (where the surface folds over in the ray's view, at a silhouette, it hits
// both or neither, which keeps inside/outside parity).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/mesh/mesh.h"
#include "core/query/ray.h"
#include "core/spatial/triangle_tree.h"

namespace solidkit {

class RayTracer;

// The containment test of the talk Interaction With 3D Geometry, slide 18, for
// a closed, consistently oriented mesh: a ray from p in the fixed direction
// kContainmentProbe; p is inside when its first hit is a back face. The signed count of crossings along the same ray (back
// faces +1, front faces -1) is the winding number of p.
struct RayContainment {
    bool inside = false;
    long winding = 0;
};
// (3, 2, 1) / √14: off every axis and diagonal, so axis-aligned meshes are not met edge-on.
inline constexpr Vec3 kContainmentProbe{0.8017837257372732, 0.5345224838248488, 0.2672612419124244};
RayContainment containsByRay(const RayTracer& tracer, Vec3 p);

// The tree options rays are traced with: the surface area heuristic with a
// node visit costing 3 triangle tests, and leaves of up to 8. Rays walk the
// eight-wide collapse of the tree, whose visit tests eight boxes at once, so
// a binary node's cost of 1 (BvhOptions' default, right for the binary walks)
// split too far: leaves of 1.8 triangles on average, wide nodes half full. On
// spot_loop4 (1.5M triangles) this holds 64 bytes a triangle instead of 93,
// builds in half the time, and traces rays at the same rate within this
// machine's noise (bench/README, "Memory").
inline BvhOptions rayTreeOptions() {
    BvhOptions options;
    options.traversal_cost = 3.0;
    options.max_leaf = 8;
    return options;
}

class RayTracer {
public:
    // Builds the triangle tree over `triangles` (indices into `positions`):
    // binned SAH, or the SBVH with options.spatial_splits. Degenerate triangles are
    // kept (they are never hit).
    RayTracer(std::span<const Vec3> positions, std::span<const Triangle> triangles,
              const BvhOptions& options = rayTreeOptions());

    // The nearest hit with t in [t_min, t_max]; on equal t, the lowest triangle index.
    std::optional<RayHit> closest(const Ray& ray) const;
    // Whether anything is hit in [t_min, t_max].
    bool any(const Ray& ray) const;
    // Every hit in [t_min, t_max], by t and then triangle index.
    std::vector<RayHit> all(const Ray& ray) const;
    // How many triangles the ray crosses in [t_min, t_max] (all().size()).
    size_t count(const Ray& ray) const;

    // The same queries for many rays at once, out[i] for rays[i] (out has
    // rays.size() slots). The answers are the single-ray ones; batches are
    // faster because several rays walk the tree interleaved, each one's next
    // node fetched while the others work.
    void closest(std::span<const Ray> rays, std::span<std::optional<RayHit>> out) const;
    void any(std::span<const Ray> rays, std::span<uint8_t> out) const;
    void all(std::span<const Ray> rays, std::span<std::vector<RayHit>> out) const;
    void count(std::span<const Ray> rays, std::span<uint32_t> out) const;

    // The binary tree's node count (the tree is collapsed to the eight-wide
    // one rays walk, and the binary nodes freed) and the wide tree's.
    size_t binaryNodeCount() const { return binary_nodes_; }
    size_t wideNodeCount() const { return tree_.wideNodeCount(); }
    size_t slotCount() const { return tree_.slotCount(); }
    size_t triangleCount() const { return triangle_count_; }
    // What the tracer holds, in bytes: the tree's arrays and the corners in
    // tree order (`raycast --stats`; bench/memory.sh).
    struct Bytes {
        TriangleTree::Bytes tree;
        size_t corners = 0;
        size_t total() const { return tree.binary_nodes + tree.order + tree.wide_nodes + corners; }
    };
    Bytes bytes() const {
        return {tree_.bytes(), float_tri_.capacity() * sizeof(FloatCorners) + double_tri_.capacity() * sizeof(DoubleCorners)};
    }

private:
    // A triangle's corners in tree order (by slot), and its index in the input.
    // Corners are kept in float when every one is exactly a float (a float32
    // file or a float-exact OBJ): half the memory per ray, and the test, run in
    // double on the converted corners, is the same to the bit. Otherwise in double.
    struct FloatCorners {
        float p[9];
        uint32_t index;
    };
    struct DoubleCorners {
        Vec3 a, b, c;
        uint32_t index;
    };
    struct Test;  // the tree's per-triangle test: the watertight one
    void corners(uint32_t slot, Vec3& a, Vec3& b, Vec3& c) const;
    // The input index of the triangle in `slot` (tree_.primitive(slot)), read
    // from the corners' record, which a hit has just brought into the cache.
    uint32_t inputIndex(uint32_t slot) const { return float_corners_ ? float_tri_[slot].index : double_tri_[slot].index; }

    bool float_corners_ = true;
    std::vector<FloatCorners> float_tri_;
    std::vector<DoubleCorners> double_tri_;
    size_t triangle_count_ = 0;
    TriangleTree tree_;
    size_t binary_nodes_ = 0;
};

}  // namespace solidkit
