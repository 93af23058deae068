// Exact 3D convex hull of a point set (talk slides 25-29; NOTES.md items 10-17).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh.h"

namespace solidkit {

struct HullResult {
    std::vector<Triangle> triangles;  // indices into the input points, counter-clockwise from outside
    std::vector<uint32_t> vertices;   // the input points on the hull's corners, ascending
};

// Convex hull of `points` by incremental construction from an extreme
// tetrahedron, farthest point first (QuickHull order). Every decision "is this
// point above this face" is the exact sign of orient3d, so the result is a
// closed, outward, convex triangulated surface for any finite input: points on a
// face or an edge, duplicates and coplanar clusters are never corners.
// Coplanar neighbouring triangles are not merged here.
// Throws Error{Geometry} when the points span fewer than three dimensions
// exactly: fewer than four points, all coincident, all collinear, or all coplanar
// (the message says which).
HullResult convexHull(std::span<const Vec3> points);

}  // namespace solidkit
