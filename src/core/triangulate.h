// Triangulation of one planar (or nearly planar) polygon face.
#pragma once

#include <span>
#include <vector>

#include "core/mesh.h"

namespace solidkit {

struct PolygonTriangulation {
    std::vector<Triangle> triangles;  // indices into the polygon's corners, same winding
    bool convex = true;               // false when ear clipping was needed
    bool fallback_fan = false;        // true when the polygon is self-intersecting or
                                      // degenerate and was fanned from its first corner
};

// Triangulates the polygon with corners `corners` (in order, 3 or more) into
// corners.size() - 2 triangles that keep its winding. Convex polygons are fanned
// from corner 0; non-convex ones are ear-clipped in the plane of their Newell
// normal, so the triangles cover exactly the polygon. A polygon that cannot be
// ear-clipped (self-intersecting, or of zero area) is fanned and flagged.
PolygonTriangulation triangulatePolygon(std::span<const Vec3> corners);

}  // namespace solidkit
