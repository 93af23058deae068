// Triangulation of one planar (or nearly planar) polygon face.
#pragma once

#include <span>
#include <vector>

#include "core/mesh/mesh.h"

namespace solidkit {

// How a polygon was cut into triangles.
enum class TriangulationPath {
    SingleTriangle, // three corners: the polygon itself
    ConvexFan,      // convex: fanned from corner 0
    EarClipping,    // simple but not convex: ear-clipped
    BadPolygonFan,  // self-intersecting, of zero area, or with no ear left: fanned
                    // from corner 0, and the triangles overlap or have zero area
};

struct PolygonTriangulation {
    std::vector<Triangle> triangles;  // indices into the polygon's corners, same winding
    TriangulationPath path = TriangulationPath::SingleTriangle;
    bool convex = true;               // path is SingleTriangle or ConvexFan
    bool fallback_fan = false;        // path is BadPolygonFan
};

// Triangulates the polygon with corners `corners` (in order, 3 or more) into
// corners.size() - 2 triangles that keep its winding, working in the plane of
// its Newell normal (the two axes most orthogonal to it; every decision is the
// exact orient2d on those coordinates).
// - Convex (every turn left or straight, no turning back, and one turn in all):
//   fanned from corner 0, as every other tool does.
// - Otherwise, unless two of its edges cross: ear-clipped, so the triangles
//   cover exactly the polygon. Edges that only touch (a keyhole's bridge, a
//   corner on another edge) do not count as crossing.
// - Self-intersecting (two edges cross: a pentagram, a bow-tie) or of zero area:
//   fanned from corner 0 and flagged (path BadPolygonFan); so is the remainder
//   of one that ear clipping finds no ear in (the ears cut so far are kept).
// Fewer than three corners give no triangles.
PolygonTriangulation triangulatePolygon(std::span<const Vec3> corners);

}  // namespace solidkit
