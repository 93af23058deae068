// Exact 3D convex hull of a point set (the talk Interaction With 3D Geometry,
// slides 25-29).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/convex/convex.h"
#include "core/mesh/mesh.h"
#include "core/base/tolerance.h"

namespace solidkit {

struct HullOptions {
    // Inputs flatter than rel_tol × bounding-box diagonal are refused (see convexHull).
    double rel_tol = kDefaultRelTol;
    // Threads for handing large conflict lists to the new faces (the seed's
    // every point, the first cones' lists): 0 is one per core. The hull is
    // the same on any count (each face's list keeps the one-thread order).
    int threads = 1;
};

// The hull as the construction leaves it: triangles over input indices,
// counter-clockwise from outside, with their neighbours (neighbours[t][i] is the
// triangle across edge t[i] -> t[(i + 1) % 3]). Coplanar neighbours are not merged.
struct HullTriangulation {
    std::vector<Triangle> triangles;
    std::vector<std::array<uint32_t, 3>> neighbours;
};

// Convex hull by incremental construction from an extreme tetrahedron, farthest
// point first (QuickHull order). Every decision "is this point above this face"
// is the exact sign of orient3d, so the result is a closed, outward, convex
// triangulated surface for any finite input: points on a face or an edge,
// duplicates and coplanar clusters are never added as corners (a point added
// before its face grew flat around it can remain a vertex of the triangulation;
// convexHull drops those).
// Throws Error{Geometry} when the input spans fewer than three dimensions within
// rel_tol × its bounding-box diagonal, saying which: fewer than four points, all
// coincident, all collinear or all coplanar. The test is made on the starting
// simplex, whose vertices are extreme points: the two farthest apart found from
// the lowest point, the farthest from their line, the farthest from their plane.
// Also Error{Geometry} for more than 2^31 points (corner indices are 32-bit).
HullTriangulation triangulatedHull(std::span<const Vec3> points, const HullOptions& options = {});

// The starting simplex triangulatedHull builds on, as indices into `points`:
// a, the lexicographically lowest point (lexLess); b, the farthest from a; c,
// the farthest from the line ab among the points exactly off it (orient2d on
// the three coordinate planes); d, the farthest from the plane abc among the
// points exactly off it (orient3d != 0). Distances are compared in floating
// point, ties going to the lowest index. Returned in that order (not
// oriented: orient3d(a, b, c, d) may have either sign, never 0). Throws
// Error{Geometry} as triangulatedHull does when the points are fewer than
// four, or coincident, collinear or coplanar within rel_tol × their
// bounding-box diagonal.
std::array<uint32_t, 4> hullSeed(std::span<const Vec3> points, const HullOptions& options = {});

struct ConvexHull {
    ConvexPolyhedron polyhedron;   // corners, convex faces (coplanar triangles merged), outward planes
    std::vector<uint32_t> source;  // source[v]: the input index of polyhedron vertex v (ascending)
};

// The hull as a convex polyhedron: triangulatedHull, then neighbouring triangles
// that are exactly coplanar (orient3d == 0) are merged into one convex polygon,
// and vertices that end up inside a face or on a straight edge (fewer than three
// distinct planes meet there) are removed. What remains is canonical: the same
// point set in any order, or translated by an offset that keeps every coordinate
// exact, gives the same corners and faces. Corners keep the order of the input;
// where the input repeats a corner, its first occurrence is its source.
ConvexHull convexHull(std::span<const Vec3> points, const HullOptions& options = {});

// The hull with its verification, as `hull` and solidkit.hull return it: no
// input point may be above a face plane by more than the tolerance
// (absoluteTolerance of the points' box and options.rel_tol). A failure is
// solidkit's bug, not the input's: Error{Internal}.
struct VerifiedHull {
    ConvexHull hull;
    Aabb box;                   // of the points
    double tolerance = 0;       // mesh units
    double max_outside = 0;     // the farthest any point is above a face plane (<= tolerance)
};
VerifiedHull verifiedHull(std::span<const Vec3> points, const HullOptions& options = {});

}  // namespace solidkit
