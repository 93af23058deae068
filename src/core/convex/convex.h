// Convex polyhedra and their queries (the talk Interaction With 3D Geometry,
// slides 21-23): the shape every collision proxy solidkit makes is one of these.
//
// A ConvexPolyhedron keeps both views (docs/conventions.md, "Types and
// conventions"): its corners with convex polygon faces, and one outward plane
// per face. Queries that decide against planes are floating point; pass a
// tolerance (mesh units) where "on the boundary" matters.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct ConvexPolyhedron {
    PolygonMesh boundary;       // corners and faces, counter-clockwise from outside
    std::vector<Plane> planes;  // planes[f]: face f's outward unit plane

    const std::vector<Vec3>& vertices() const { return boundary.positions; }
    size_t faceCount() const { return planes.size(); }
};

// Outward unit plane of a convex face: the exact normal (exactCross, rounded)
// of its largest fan triangle from the first corner, offset so that no corner
// of the face is above it (d = -max n·corner). Exact normals keep a sliver
// face's plane where the face is: a floating-point cross product of nearly
// collinear corners does not.
Plane facePlane(std::span<const Vec3> positions, std::span<const uint32_t> face);

// The faces split into triangles, each fanned from its lexicographically smallest
// corner (so the triangulation depends on the geometry, not on corner order).
std::vector<Triangle> triangulateFaces(const PolygonMesh& boundary);

// Largest signed distance of `p` above the planes: <= 0 inside, 0 on the boundary.
double maxPlaneDistance(const ConvexPolyhedron& c, Vec3 p);

// True when p is below every plane by no less than -tolerance (on the boundary
// within tolerance counts as inside).
bool contains(const ConvexPolyhedron& c, Vec3 p, double tolerance = 0);

// Volume and surface area (fans about each face, tetrahedra about the centroid of
// the corners, compensated sums).
double volume(const ConvexPolyhedron& c);
double area(const ConvexPolyhedron& c);

// The corner farthest in `direction` (largest dot product; the lowest index on a
// tie). `direction` need not be unit.
uint32_t support(const ConvexPolyhedron& c, Vec3 direction);

struct ConvexRayHit {
    double t = 0;                 // the ray's parameter where it enters: origin + t·direction
    uint32_t face = UINT32_MAX;   // the face it enters through; UINT32_MAX when it starts inside
    Vec3 normal;                  // that face's outward normal (zero when it starts inside)
    bool starts_inside = false;   // origin + t_min·direction is already inside: t = t_min
};

// First entry of the ray origin + t·direction, t in [t_min, t_max], into the
// polyhedron: the ray is clipped by every plane (front-facing planes raise the
// entry, back-facing ones lower the exit, slide 22). nullopt: no hit in the
// interval. A ray parallel to a plane and on its positive side misses.
std::optional<ConvexRayHit> raycast(const ConvexPolyhedron& c, Vec3 origin, Vec3 direction, double t_min = 0,
                                    double t_max = std::numeric_limits<double>::infinity());

struct SegmentClip {
    double t0 = 0, t1 = 1;  // the part a + t·(b - a), t in [t0, t1], inside the polyhedron
};

// The part of segment a-b inside the polyhedron, both ends trimmed (slide 23),
// or nullopt when it misses.
std::optional<SegmentClip> clipSegment(const ConvexPolyhedron& c, Vec3 a, Vec3 b);

// Largest signed distance of any of `points` above any of the polyhedron's
// planes, or 0 when none is above one (Qhull's `Tv` check). It is the maximum
// over all planes without testing all of them: points inside the inscribed ball
// about the corners' centroid are skipped; for the others a walk over the face
// graph finds the face the ray from that centroid leaves through, and only a
// point above it (outside) is compared with the connected set of planes it is
// above. Points are visited by direction, each starting where the one before
// it ended, and the walk crosses a face of many corners (a flat cap) by
// bisecting its fan, so a point's cost does not grow with the faces it passes.
// The faces must be a closed polyhedron sharing corners (convexHull's).
double maxOutsideDistance(const ConvexPolyhedron& c, std::span<const Vec3> points);

// How many of `points` are strictly outside c, decided exactly: above the
// plane through the first three corners of some face (orient3d > 0). The
// faces must be strictly convex, counter-clockwise from outside, so that those
// corners span the face's plane (convexHull's are). 0 proves that every point
// is inside c or on its boundary.
size_t countOutside(const ConvexPolyhedron& c, std::span<const Vec3> points);

// Euclidean distance from p to the solid c: 0 when no plane has p above it,
// else the distance to the nearest face.
double distanceToConvex(const ConvexPolyhedron& c, Vec3 p);

}  // namespace solidkit
