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

namespace solidkit {

struct Point2 {
    double x = 0, y = 0;
    bool operator==(const Point2&) const = default;
};

struct LoopTriangulation {
    std::vector<Triangle> triangles;  // indices into the points
    size_t fallback_fans = 0;         // polygons (an outer loop with its holes) that had no ear left and were fanned
};

// Triangulates the region bounded by closed loops of 2D points (crop's caps):
// each loop is a list of indices into `points`, its last corner joined to its
// first. The region is the non-zero winding region, counted with sign:
// - a counter-clockwise loop is an outer boundary; a clockwise one is a hole
//   of the smallest counter-clockwise loop that contains it (its first corner
//   not on that loop, by the exact even-odd crossing test), so islands inside
//   holes inside outer loops nest to any depth;
// - a clockwise loop inside no counter-clockwise one is triangulated on its
//   own, clockwise (a negative region: what overlapping loops of a
//   self-intersecting surface give), so the triangles' signed areas always add
//   up to the loops' signed areas;
// - loops of zero area are fanned (their triangles have zero area; they close
//   the surface they bound).
// Each outer loop's holes are joined to it by bridges (Eberly's method: from
// the hole's rightmost corner to a corner of the outer loop it can see along
// +x), and the one polygon is ear-clipped with exact orient2d, the ear of
// smallest circumradius first; triangles are counter-clockwise for outer
// loops. Loops may share corners (a cut through a
// vertex where two loops touch). Lawson's edge flips then bring it towards the
// constrained Delaunay triangulation (the loops' edges fixed), which replaces
// the slivers ear clipping leaves at nearly straight corners.
LoopTriangulation triangulateLoops(std::span<const Point2> points, std::span<const std::vector<uint32_t>> loops);

}  // namespace solidkit
