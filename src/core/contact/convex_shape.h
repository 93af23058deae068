// A convex polyhedron prepared for contact queries (the talk Interaction With
// 3D Geometry, slide 24): its corners and face planes, its edges with the two
// faces each one bounds (the arcs of its Gauss map), and the corner graph that
// support queries climb.
//
// A shape lives in its own frame; a query places it by an AffineMap (its
// pose: a rotation and a translation, or any map with a positive
// determinant). Support queries need no posed copy: the direction is taken
// into the shape's frame by the transposed linear part instead.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/csr.h"
#include "core/base/math.h"
#include "core/base/tolerance.h"
#include "core/convex/convex.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct ConvexShape {
    // A solid, or a degenerate convex: a flat polygon (two faces, front and
    // back, over the same corners), a segment (two corners, one edge, no
    // face) or a point (one corner).
    enum class Dimension { Point = 0, Segment = 1, Flat = 2, Solid = 3 };
    Dimension dimension = Dimension::Solid;
    ConvexPolyhedron polyhedron;                       // corners, faces and outward planes, in the shape's frame
    std::vector<std::array<uint32_t, 2>> edges;        // each edge once, as its corners (lower index first)
    std::vector<std::array<uint32_t, 2>> edge_faces;   // edge_faces[e]: the two faces edge e bounds (UINT32_MAX: none, a segment's)
    Csr<uint32_t, uint32_t> neighbours;                // the corners adjacent to each corner
    // Where support climbs start: the farthest corner along the middle
    // direction of each cell of a cube map (kStartCells × kStartCells cells
    // on each of the cube's 6 faces), so a climb from the cell of its
    // direction is a step or two. Empty for a shape that climbSupport
    // scans (kScanSupportCorners).
    static constexpr size_t kStartCells = 8;
    std::vector<uint32_t> starts;
    Vec3 centre;                                       // the mean of the corners (inside the shape)
    double diagonal = 0;                               // of the corners' bounding box
    double radius = 0;                                 // the largest |x| + |y| + |z| of a corner (the rounding scale of its dot products)

    const std::vector<Vec3>& corners() const { return polyhedron.vertices(); }
};

// The shape of a closed convex polyhedron (convexHull's: faces counter-
// clockwise from outside, sharing corners, every edge bounding two faces);
// also of a flat one (two faces over the same corners, opposite ways), a
// segment (two corners, no face) or a point (one corner, no face). Throws
// Error{Geometry} when it is none of these, naming the edge that is not
// shared by two faces one each way. Each face's corners are taken to be on
// its plane to within rounding (a hull's are: it merges only exactly
// coplanar triangles); the separating axis test's edge bounds rely on it.
ConvexShape makeConvexShape(ConvexPolyhedron polyhedron);

// The convex shape of a point set: its hull (convexHull), or, when the
// points span fewer than three dimensions within rel_tol × their bounding-box
// diagonal (what convexHull refuses), the flat convex polygon of their 2D
// hull in their plane, the segment between the two farthest apart, or the
// point. Throws Error{Geometry} for no points.
ConvexShape convexShapeOf(std::span<const Vec3> points, double rel_tol = kDefaultRelTol);

// A shape of at most this many corners answers support queries by scanning
// them all: on shapes this small the scan costs less than a climb, and it
// reads the corners in order, from one block of memory.
inline constexpr size_t kScanSupportCorners = 32;

// The corner of `corners` farthest along `direction`, by scanning them all
// (the lowest index on a tie): climbSupport's answer for a shape of at most
// kScanSupportCorners corners, inline, as the contact queries ask it
// thousands of times a second of small shapes.
inline uint32_t scanSupport(std::span<const Vec3> corners, Vec3 direction) {
    uint32_t far = 0;
    double far_value = dot(direction, corners[0]);
    for (uint32_t v = 1; v < static_cast<uint32_t>(corners.size()); ++v)
        if (const double value = dot(direction, corners[v]); value > far_value) far_value = value, far = v;
    return far;
}

namespace detail {
// The climb on `corners` (a shape's own, or posed: `radius` is theirs, the
// largest |x| + |y| + |z|) over the shape's corner graph.
uint32_t climbCorners(const ConvexShape& shape, std::span<const Vec3> corners, double radius, Vec3 direction,
                      uint32_t start);
uint32_t climbStartOf(const ConvexShape& shape, Vec3 direction);
}  // namespace detail

// The corner of `shape` farthest along `direction` (in the shape's frame),
// found by climbing the corner graph from `start`: on a convex polyhedron a
// corner no neighbour of which is farther is a farthest corner. Where the
// climb ends beside a neighbour as far to within rounding (a plateau at
// right angles to the direction), the plateau is flooded, since rounding
// can hide the way up across it: the answer is the one a scan of every
// corner gives (the farthest, the lowest index on a tie), and depends only
// on the arguments. A shape of at most kScanSupportCorners corners is
// scanned instead (the same answer).
inline uint32_t climbSupport(const ConvexShape& shape, Vec3 direction, uint32_t start = 0) {
    if (shape.corners().size() <= kScanSupportCorners) return scanSupport(shape.corners(), direction);
    return detail::climbCorners(shape, shape.corners(), shape.radius, direction, start);
}

// A corner to start a climb along `direction` from: the farthest corner
// along the middle of its cell of the shape's cube map (`starts`); 0 for a
// shape that climbSupport scans.
inline uint32_t climbStart(const ConvexShape& shape, Vec3 direction) {
    return shape.corners().size() <= kScanSupportCorners ? 0 : detail::climbStartOf(shape, direction);
}

// An edge's arc on the Gauss map of a posed shape: the unit normals of its
// two faces (zero for a segment's edge, which bounds none), the normal of
// the arc's great circle (to x from), and the edge from its first corner to
// its second. The circle is zero in two cases: a segment's edge or a flat
// polygon's, whose faces are opposite (`degenerate`: its arc could be any,
// and crosses every arc), and a solid's edge between two faces whose posed
// normals are the same to rounding (`point`: nearly coplanar faces that the
// hull kept apart; its arc has no length and crosses none).
struct GaussArc {
    Vec3 from, to, circle, edge;
    bool degenerate = false;
    bool point = false;
};

// What PosedShape keeps of an arc: its circle and kind (GaussArc), the part
// that the separating axis test reads for every edge of a pair. The rest is
// read from the planes and corners (PosedShape::arc), so that a shape's
// data stays small: a broad phase's parts do not all fit in the cache.
struct ArcCircle {
    Vec3 normal;
    bool degenerate = false;
    bool point = false;
};

// A shape placed by a pose: the corners, planes and Gauss-map arcs in world
// coordinates, for the queries (SAT, manifolds) that read every face. The
// planes are the posed faces' planes recomputed from their posed corners.
struct PosedShape {
    const ConvexShape* shape = nullptr;
    AffineMap pose;
    std::vector<Vec3> corners;
    std::vector<Plane> planes;
    Vec3 centre;
    double diagonal = 0;  // of the posed corners' bounding box
    double radius = 0;    // the largest |x| + |y| + |z| of a posed corner
    std::vector<ArcCircle> circles;  // circles[e]: edge e's arc's (ConvexShape::edges)
    bool degenerate_arcs = false;    // some arc is degenerate (a flat polygon's or a segment's)
    // The corner farthest along +x, -x, +y, -y, +z, -z (the lowest index on
    // a tie): points of the shape known to lie far out along those
    // directions, for bounds that need some point of it far along one.
    std::array<uint32_t, 6> extremes{};

    // Edge e's arc, whole.
    GaussArc arc(uint32_t e) const {
        const std::array<uint32_t, 2>& f = shape->edge_faces[e];
        const std::array<uint32_t, 2>& v = shape->edges[e];
        return {f[0] == UINT32_MAX ? Vec3{} : planes[f[0]].n, f[1] == UINT32_MAX ? Vec3{} : planes[f[1]].n,
                circles[e].normal, corners[v[1]] - corners[v[0]], circles[e].degenerate, circles[e].point};
    }
};

// The extreme corner (PosedShape::extremes) along the axis `direction` is
// nearest to: far along `direction`, and exactly the farthest when it is
// along an axis.
inline uint32_t axisExtreme(const PosedShape& s, Vec3 direction) {
    const double ax = direction.x < 0 ? -direction.x : direction.x, ay = direction.y < 0 ? -direction.y : direction.y,
                 az = direction.z < 0 ? -direction.z : direction.z;
    // Selections rather than branches: the axis is as likely one as another.
    const int axis = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
    return s.extremes[static_cast<size_t>(2 * axis + (direction[axis] < 0 ? 1 : 0))];
}

// Throws Error{Geometry} when the pose's linear part does not have a
// positive determinant (a mirror or a collapse turns the shape inside out).
PosedShape posed(const ConvexShape& shape, const AffineMap& pose);

// climbSupport on posed corners: the corner of `shape` farthest along a
// world direction.
inline uint32_t climbSupport(const PosedShape& shape, Vec3 direction, uint32_t start = 0) {
    if (shape.corners.size() <= kScanSupportCorners) return scanSupport(shape.corners, direction);
    return detail::climbCorners(*shape.shape, shape.corners, shape.radius, direction, start);
}

}  // namespace solidkit
