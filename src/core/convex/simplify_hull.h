// Convex hulls within a budget (the talk Interaction With 3D Geometry, slides
// 30-31): physics engines cap the corners and planes of a collision hull, and
// the full hull of a scanned mesh has thousands.
//
// Inner (slide 30): grow the hull greedily from the extreme tetrahedron of the
// full hull's corners, each step adding the corner farthest outside the
// current hull (Euclidean distance: the error that corner leaves), until the
// budget is spent or every corner is within the error asked. The result's
// corners are input points, and it lies inside the full hull.
//
// Outer (slide 31, the plane budget through the dual): the full hull's planes
// (n, d) become dual points n / h about an interior point c, h = -(n·c + d)
// the plane's distance from c, and a set of chosen planes is the hull of their
// dual points; turned back (polarDual), that is the solid the chosen planes
// bound. The first planes are chosen in the dual: the dual points' extreme
// tetrahedron, then more until their hull encloses the origin (the solid is
// bounded). The solid is built from those planes alone (convexFromPlanes, the
// half-space intersection of halfspace.h, each plane exactly through three
// corners of its full-hull face: a PointPlane), then cut at the worst corner
// each step (clip): the corner of the current solid farthest above a plane of
// the full hull, by that plane. Every plane is one of the full hull's, so the
// solid contains every input point the full hull contains. Its connectivity
// comes from exact predicates on the planes: four or more planes through one
// point meet in one corner, the corner is the exact meet of three of its
// planes rounded to a double (planeMeet), and the budget is counted on these
// corners. Planes that are distinct but pass within a rounding of one point
// (or nearly coplanar ones) give exact corners that `check` cannot tell
// apart: a cut that would leave such a sliver (corners or a fan triangle
// within the check's weld tolerance) is set aside like one that breaks a
// limit.
//
// Decision on rounding: a rounded corner may lie below one of its planes,
// which would move a face inward past the input points on it. A written
// corner is therefore kept only where it is on or above every plane of its
// faces, decided exactly (orient3d on the plane's three full-hull corners),
// and is otherwise pushed outward, away from the interior point c, until it
// is strictly above them; then every triangle the faces are split into lies
// on or above its face's plane, and the written solid contains the exact one. The command verifies this on what it writes: the exact convex
// hull of the written corners, every input point tested exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/convex/convex.h"
#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {

struct HullBudget {
    size_t max_vertices = 0;          // corners of the result; 0: no limit
    size_t max_planes = 0;            // faces (planes) of the result; 0: no limit
    size_t max_faces_per_vertex = 0;  // planes meeting at one corner; 0: no limit
    double max_error = 0;             // mesh units: stop once the result is this close to the full hull; 0: never early
};

// The limits of a physics engine's convex shape, from the engines'
// documentation: "physx", PhysX's PxConvexMeshDesc (at most 255 vertices and
// 255 polygons); "physx-gpu", its GPU-compatible hulls (64 vertices, 64
// polygons, 32 polygons per vertex); "jolt", Jolt's
// ConvexHullShape::cMaxPointsInHull (256 points). nullopt for any other name.
std::optional<HullBudget> engineBudget(std::string_view engine);

enum class SimplifyMode { Inner, Outer };

struct SimplifiedHull {
    ConvexPolyhedron polyhedron;
    std::vector<uint32_t> vertex_source;  // inner: each corner's index in the points; outer: empty
    std::vector<uint32_t> plane_source;   // outer: each face's index among the full hull's faces; inner: empty
    bool unchanged = false;               // the full hull met the budget and is the result
    size_t corners_merged = 0;            // outer: over the corners, the planes past three that meet there
    double max_corner_push = 0;           // outer: mesh units, the most a written corner moved out from its exact meet
    size_t sliver_cuts = 0;               // outer: cuts within the limits set aside because they would leave a sliver
};

struct SimplifyOptions {
    // Outer corners are pushed past float32 rounding (and are float32 values),
    // for formats that store float32 (binary STL, glTF, GLB).
    bool float32_corners = false;
};

// The hull of a point set within `budget`, from its full hull (convexHull).
// Every limit holds for the result: a step that would break one is not taken.
// In inner mode the vertex budget ends the growth; the other limits skip that
// corner or plane and try the next, and 64 skips in a row end it. A full hull
// that already meets the count limits is returned unchanged, unless an error
// budget asks for the smallest hull within it. Throws Error{Geometry} when the
// budget is too small for a bounded outer hull (the chosen planes must enclose
// c) or for any inner one (a tetrahedron breaks a limit).
SimplifiedHull simplifyHull(const ConvexHull& full, SimplifyMode mode, const HullBudget& budget,
                            const SimplifyOptions& options = {});

// The two one-sided Hausdorff distances between convex solids. Each is a
// maximum of a convex function over a convex solid, so it is reached at a
// corner: the largest distanceToConvex of one's corners to the other.
struct HullDistances {
    double full_to_result = 0;  // how far the full hull reaches outside the result (inner: the error)
    double result_to_full = 0;  // how far the result reaches outside the full hull (outer: the error)
};
HullDistances hullDistances(const ConvexPolyhedron& result, const ConvexPolyhedron& full);

// The polar dual of p about a point strictly inside it: a corner
// center + n / h for each face (n, d), h = -(n·center + d) its distance from
// the center, and a face for each corner u, through the corners of the faces
// around u, in the plane (u - center)·(x - center) = 1. The dual of the dual is
// p again (up to rounding). Faces are counter-clockwise from outside.
ConvexPolyhedron polarDual(const ConvexPolyhedron& p, Vec3 center);

// The most planes that meet at one corner of c.
size_t maxFacesPerVertex(const ConvexPolyhedron& c);

}  // namespace solidkit
