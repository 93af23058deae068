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

#include <optional>
#include <span>
#include <vector>

#include "core/bvh.h"
#include "core/mesh.h"
#include "core/ray.h"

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

    const Bvh& bvh() const { return bvh_; }
    size_t triangleCount() const { return tri_.size(); }

private:
    struct Packed {  // a triangle's corners, in BVH order
        Vec3 a, b, c;
        uint32_t index;
    };
    // The binary BVH collapsed to four children per node (each node absorbs its
    // largest children's children): half the depth, so half the dependent memory
    // reads per ray, with the four boxes side by side.
    struct alignas(64) Node4 {
        float lo[3][4], hi[3][4];  // per axis, per child: float boxes rounded outward; unused slots empty
        int32_t child[4];          // >= 0: a Node4; < 0: the leaf ~child (an index into leaves_)
    };
    struct Leaf {
        uint32_t start, count;  // triangles tri_[start, start + count)
    };
    void collapse();
    template <class Visit>
    void traverse(const Ray& ray, double& t_max, Visit&& visit) const;

    std::vector<Packed> tri_;
    Bvh bvh_;
    bool spatial_ = false;
    std::vector<Node4> wide_;
    std::vector<Leaf> leaves_;
    int32_t root_ = 0;  // as Node4::child; meaningless without triangles
};

}  // namespace solidkit
