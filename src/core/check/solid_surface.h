// Is this surface a solid? The precondition shared by the operations that need
// an inside (mass properties, the ray containment test of the talk Interaction
// With 3D Geometry, slide 18): judged after the weld, as every topology fact
// is (docs/conventions.md, "Tolerances"), with the counts a message needs when
// it is not one, and, when it is, the welded triangles turned outward.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/mesh/mesh.h"
#include "core/mesh/topology.h"

namespace solidkit {

struct SolidSurface {
    EdgeFacts edges;               // of the triangles after the weld
    size_t flipped_triangles = 0;  // triangles to turn for a consistent winding; 0 when consistently oriented
    // Some triangles, every edge used twice, once in each direction.
    bool solid = false;
    // When solid: the triangles with each corner replaced by its weld
    // representative and the collapsed ones (two corners welded together)
    // dropped, which are what was judged closed; turned outward when they
    // enclosed a negative signed volume. Empty when not solid.
    std::vector<Triangle> welded;
    bool inward = false;  // when solid: the welded triangles faced inward (and `welded` is turned)
};

// The facts of `triangles` (indices into `positions`) under `weld`, on up to
// `threads` threads (0: one per core): the same facts on any count.
SolidSurface solidSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles, const Weld& weld,
                          int threads = 1);

// The same for the whole mesh, welded at `weld_tolerance` (mesh units).
SolidSurface solidSurface(const Mesh& mesh, double weld_tolerance, int threads = 1);

}  // namespace solidkit
