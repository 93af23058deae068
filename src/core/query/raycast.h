// Ray queries against a triangle mesh through a BVH (talk slides 14-18):
// closest hit, any hit (occlusion), every hit, and the number of crossings.
//
// Triangles are tested with the watertight algorithm of Woop, Benthin and Wald
// (JCGT 2013): the ray is sheared onto the z axis, and each edge function is
// computed from the two vertices it joins only, the same way for both triangles
// of an edge, so neighbours can never both reject a ray between them. A ray
// through an edge or a vertex exactly (an edge function exactly zero) is given
// to one triangle only, by a fixed rule: the point is taken as moved by an
// infinitesimal amount in the sheared plane, (-η, ε) with η ≪ ε, and only the
// triangle that then contains it hits. So on a closed mesh a ray through a shared
// edge or vertex hits exactly one of the triangles there, never zero and never
// two (where the surface folds over in the ray's view, at a silhouette, it hits
// both or neither, which keeps inside/outside parity).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/spatial/bvh.h"
#include "core/mesh/mesh.h"
#include "core/query/ray.h"

namespace solidkit {

class RayTracer;

// Slide 18's containment test for a closed, consistently oriented mesh: a ray
// from p in the fixed direction kContainmentProbe; p is inside when its first
// hit is a back face. The signed count of crossings along the same ray (back
// faces +1, front faces -1) is the winding number of p.
struct RayContainment {
    bool inside = false;
    long winding = 0;
};
// (3, 2, 1) / √14: off every axis and diagonal, so axis-aligned meshes are not met edge-on.
inline constexpr Vec3 kContainmentProbe{0.8017837257372732, 0.5345224838248488, 0.2672612419124244};
RayContainment containsByRay(const RayTracer& tracer, Vec3 p);

class RayTracer {
public:
    // Builds the hierarchy over `triangles` (indices into `positions`): binned
    // SAH, or the SBVH with options.spatial_splits. Degenerate triangles are
    // kept (they are never hit).
    RayTracer(std::span<const Vec3> positions, std::span<const Triangle> triangles, const BvhOptions& options = {});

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

    const Bvh& bvh() const { return bvh_; }
    size_t triangleCount() const { return triangle_count_; }

private:
    // A triangle's corners in BVH order, and its index in the input. Corners
    // are kept in float when every one is exactly a float (a float32 file or
    // a float-exact OBJ): half the memory per ray, and the test, run in double
    // on the converted corners, is the same to the bit. Otherwise in double.
    struct FloatCorners {
        float p[9];
        uint32_t index;
    };
    struct DoubleCorners {
        Vec3 a, b, c;
        uint32_t index;
    };
    // The binary BVH collapsed to eight children per node: each node absorbs
    // its largest children's children, which cuts the nodes a ray visits (and
    // the dependent memory reads) by more than half. A leaf child is named in
    // its parent, with its triangle range, so a leaf costs no read of its own.
    static constexpr int kWide = 8;
    struct alignas(64) Node {
        float lo[3][kWide], hi[3][kWide];  // per axis, per child: float boxes rounded outward
        int32_t child[kWide];              // >= 0: a node; < 0: a leaf, its triangles from ~child on
        uint16_t count[kWide];             // a leaf's number of triangles
        uint32_t valid;                    // bit k: slot k is used
    };
    struct Walk;
    struct Lanes;
    template <int Lanes, class Query>
    void run(std::span<const Ray> rays, Query& query) const;
    template <class Query>
    bool step(Walk& walk, Query& query, int lane) const;
    void prefetch(const Walk& walk) const;
    void corners(uint32_t i, Vec3& a, Vec3& b, Vec3& c) const;
    uint32_t inputIndex(uint32_t i) const { return float_corners_ ? float_tri_[i].index : double_tri_[i].index; }
    void collapse();

    bool float_corners_ = true;
    std::vector<FloatCorners> float_tri_;
    std::vector<DoubleCorners> double_tri_;
    size_t triangle_count_ = 0;
    Bvh bvh_;
    bool spatial_ = false;
    std::vector<Node> nodes_;  // nodes_[0] is the root
};

}  // namespace solidkit
