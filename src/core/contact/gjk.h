// The distance between two posed convex shapes by GJK (Gilbert, Johnson and
// Keerthi 1988): the point of the Minkowski difference A - B nearest the
// origin, approached through simplices of its support points.
//
// Each support point is a corner of A minus a corner of B, found by
// climbSupport (the direction taken into each shape's own frame, so no
// corner is moved), warm-started from the corners of the previous step. The
// nearest point of a simplex is found by its Voronoi regions (Ericson,
// Real-Time Collision Detection, 5.1), keeping only the corners it needs.
// The loop ends when the new support point brings the lower bound
// v·w/|v| within a relative 1e-13 of |v|, when it repeats a corner pair
// already in the simplex, when |v| stops falling (rounding), or when |v|
// falls to the tolerance (touching or overlapping). On polyhedra GJK ends
// after finitely many steps; the loop still has a limit, and reaching it is
// reported (`exhausted`), never silent.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "core/base/math.h"
#include "core/contact/convex_shape.h"
#include "core/mesh/mesh.h"

namespace solidkit {

struct GjkResult {
    bool within_tolerance = false;  // |v| fell to the tolerance: the shapes touch or overlap
    double distance = 0;            // |closest_b - closest_a| when apart; 0 when within_tolerance
    Vec3 closest_a, closest_b;      // world points of A and of B realising the distance (when apart)
    // The corners of A and of B that the last simplex is made of (1 to 3 of
    // each, UINT32_MAX past the end): the closest features.
    std::array<uint32_t, 3> features_a{UINT32_MAX, UINT32_MAX, UINT32_MAX};
    std::array<uint32_t, 3> features_b{UINT32_MAX, UINT32_MAX, UINT32_MAX};
    int iterations = 0;
    bool exhausted = false;         // the iteration limit ended the loop (kGjkMaxIterations)
    // A support point proved the shapes farther apart than gjkDistance's
    // `apart_beyond`, and the loop ended there: distance and closest points
    // are not known.
    bool proved_apart = false;
};

inline constexpr int kGjkMaxIterations = 256;

// GJK distance between A (placed by pose_a) and B (placed by pose_b);
// `tolerance` (world units) is the distance at or under which they count
// as touching. Poses need positive determinants (posed() checks it). With
// a finite `apart_beyond`, the loop ends as soon as the plane through a
// support point at right angles to the search direction leaves more than
// it between the shapes (`proved_apart`: a proof, where a stalled loop's
// "apart" is only a bound); the steps before are the same, so a pair it
// does not prove apart gets the result it would get without it.
GjkResult gjkDistance(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                      double tolerance, double apart_beyond = std::numeric_limits<double>::infinity());

// Whether A and B are within `tolerance` of each other: gjkDistance's loop,
// ended as soon as a support point proves a gap larger than the tolerance.
bool gjkIntersects(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                   double tolerance);

}  // namespace solidkit
