// The separating axis test between two posed convex polyhedra (the talk
// Interaction With 3D Geometry, slide 24): they are disjoint exactly when a
// face normal of one, or the cross product of an edge of each, separates
// them.
//
// Edge pairs are pruned on the Gauss map (Gregorius, "The Separating Axis
// Test between Convex Polyhedra", GDC 2013): an edge of A and an edge of B
// give a face of the Minkowski difference A - B only when the arc between
// A's two face normals crosses the arc between B's two negated face
// normals. The face normals of A, of B and those crossings are every face
// normal of A - B, so the largest separation over them is exact: the gap
// when it is positive (along a face of A - B), and minus the penetration
// depth (the least translation that separates the shapes) when it is not.
//
// Most axes are never read, by bounds that cannot be wrong: a face's
// separation is at most its plane's signed distance of any one corner of
// the other shape, and an edge pair's at most the gap between the two
// edges' own ends along it, so each kind is read in falling order of its
// bounds until the next bound is below the best read (the answer a loop
// over all of them gives, ties included). Between solids, an edge whose
// every axis is bounded below the best face (over its whole arc) is left
// out before any pairing, since best() takes the face then. The pairs left
// are paired by tables of signs when there are few (at most kDirectPairs),
// else by a sweep over boxes that hold the arcs (only O(E_A + E_B) of the
// E_A x E_B pairs cross). Each axis's separation is read from the support
// function (climbSupport), never assumed from the features that proposed
// it, so a rounding slip in the pruning can add an axis but never a wrong
// value.
//
// Arcs that only touch (a dot product exactly 0) are pruned: the face of
// A - B they would give has no area, and its normal is a face normal
// already tested. Edge pairs within 1e-8 of parallel (sine of their angle)
// are skipped too: their cross product has no reliable direction, and the
// faces next to them along the Gauss map bound the separation there to that
// order. So is an edge between two faces of one normal to rounding (nearly
// coplanar faces the hull kept apart: an arc of no length), whose axes are
// that normal to rounding, already tested. A segment's or a flat polygon's
// edges have no arc (no faces, or two opposite ones): their pairs are all
// tested.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/base/math.h"
#include "core/contact/convex_shape.h"

namespace solidkit {

struct SatAxis {
    enum class Kind { FaceOfA, FaceOfB, Edges };
    Kind kind = Kind::FaceOfA;
    uint32_t face = UINT32_MAX;    // FaceOfA, FaceOfB: the face whose normal this is
    uint32_t edge_a = UINT32_MAX;  // Edges: the edge of A (an index into ConvexShape::edges)
    uint32_t edge_b = UINT32_MAX;  // Edges: the edge of B
    Vec3 normal;                   // unit, from A towards B
    // The gap along `normal` between A's farthest and B's nearest corners:
    // positive apart, negative overlapping (minus the depth along this axis).
    double separation = -std::numeric_limits<double>::infinity();
    uint32_t corner_a = UINT32_MAX;  // A's corner farthest along normal
    uint32_t corner_b = UINT32_MAX;  // B's corner farthest against normal
    // The witness features in world coordinates: FaceOfA, FaceOfB the face's
    // outward plane (its own shape's); Edges the two edges' ends.
    Plane plane;
    std::array<Vec3, 2> segment_a{}, segment_b{};
};

struct SatResult {
    SatAxis face_of_a;  // the face of A with the largest separation
    SatAxis face_of_b;  // the face of B with the largest separation
    SatAxis edges;      // the edge pair with the largest separation (separation -inf when none is a face of A - B)
    size_t edge_axes = 0;  // edge pairs that passed the Gauss-map test

    // The axis of largest separation; a face wins over an edge pair, and a
    // face of A over one of B, when it is within `tolerance` of the best:
    // faces give the contact polygons engines clip (slide 24).
    const SatAxis& best(double tolerance) const;
};

// stop_at: once the best face of A, or then of B, separates the shapes by at
// least this much, the axes after it are not read (their parts of the result
// stay empty, separation -inf): a caller that knows no axis can separate them
// by more than stop_at + tolerance (a distance from GJK) gets the same best()
// for less. +inf reads every axis. `edges` holds the best edge pair only
// where one can beat the best face (-inf where none can).
SatResult separatingAxes(const PosedShape& a, const PosedShape& b,
                         double stop_at = std::numeric_limits<double>::infinity());

}  // namespace solidkit
