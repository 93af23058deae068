// Robust geometric predicates: decisions that must be consistent, made exactly.
//
// A floating-point evaluation decides when its error bound proves the sign; only
// near-degenerate inputs fall through to exact expansion arithmetic. The answer
// is the sign of the exact real-number determinant of the double inputs, so two
// calls on the same points never contradict each other (the talk Interaction
// With 3D Geometry, slides 27 and 29).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/base/math.h"

namespace solidkit {

// Sign of det[b - a, c - a, p - a] = ((b - a) × (c - a)) · (p - a), computed exactly:
// +1 when p lies on the side the counter-clockwise normal of (a, b, c) points to,
// -1 on the other side, 0 when the four points are coplanar (or a, b, c collinear).
// Inputs must be finite.
int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 p);

// Sign of ((b - a) × (c - a)) · axis_z for the projection on the xy plane, exactly:
// +1 when (a, b, c) turn counter-clockwise seen from +z, -1 clockwise, 0 collinear.
// Inline: the floating-point filter (Shewchuk's first bound), which decides
// all but near-collinear triples, costs no call.
inline int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

// (b - a) × (c - a) with each coordinate computed exactly and rounded once
// (to about an ulp): the normal of a triangle, its direction accurate however
// thin the triangle is (a floating-point cross product of nearly parallel
// edges can point anywhere). Exactly zero when a, b, c are collinear.
Vec3 exactCross(Vec3 a, Vec3 b, Vec3 c);

// Sign of n·x + d for the plane's double coefficients and the point x, computed
// exactly: +1 above the plane (the side n points to), -1 below, 0 on it. The
// same point gets the same answer in every call, so a vertex shared by many
// triangles is on one side for all of them (crop's cut, issue 14). Exact while
// no product n_i·x_i underflows (nonzero ones above about 1e-292).
// Inline, as orient2d: the filter decides points not near the plane.
inline int planeSide(const Plane& plane, Vec3 x);

// n·x + d as accurately as if computed in twice the precision and rounded
// (Ogita, Rump and Oishi's Dot2): where along an edge it crosses the plane.
// Not a decision: planeSide decides the side.
double planeValue(const Plane& plane, Vec3 x);

// How many calls since the program started needed each exact fallback, the
// expansion arithmetic that decides what the floating-point filter cannot
// (relaxed counters: for tests and measurements; no answer depends on them).
struct ExactFallbackCounts {
    uint64_t orient2d = 0;
    uint64_t orient3d = 0;                      // of which ...
    uint64_t orient3d_inexact_differences = 0;  // ... had a coordinate difference that is not a double
    uint64_t point_plane = 0;                   // planeSide
    uint64_t plane_side = 0;                    // planeSideAtMeet
    uint64_t planes_meet = 0;                   // planesMeetInOnePoint
    uint64_t coefficient_side = 0;              // planeSideAtMeet on Plane coefficients
    uint64_t coefficient_meet = 0;              // planesMeetInOnePoint on Plane coefficients
};
ExactFallbackCounts exactFallbackCounts();

}  // namespace solidkit

// ---- Meets of planes given by three points (simplify-hull's exact corners) ----
namespace solidkit {

// The plane through a, b, c; its positive side is where orient3d(a, b, c, ·) > 0
// (where the counter-clockwise normal of a, b, c points). a, b, c must not be collinear.
struct PointPlane {
    Vec3 a, b, c;
};

// Sign of orient3d(p.a, p.b, p.c, X) at the point X where q0, q1 and q2 meet,
// decided exactly: +1 above p, -1 below, 0 when the four planes pass through
// one point. Returns 0 as well when q0, q1, q2 do not meet in one point (their
// normals are dependent; planeMeet says which). The decision is a polynomial
// of degree 9 in the coordinates: an interval filter settles it, else exact
// expansion arithmetic, both on the points scaled by one power of two (exact)
// that brings the largest coordinate to about 2^100: products of degree 9 then
// neither overflow nor underflow while every nonzero coordinate of the twelve
// points is more than 2^-160 (about 1e-48) times the largest. Past that (the
// accepted coordinate range, 1e-80 to 1e100, is wider) an input the filter
// cannot decide gets +1, "not through one point", the answer that merges no
// corners in simplify-hull.
int planeSideAtMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, const PointPlane& p);

// True when q0, q1, q2 meet in exactly one point (their normals are
// independent), decided exactly within planeSideAtMeet's range; past it an
// input the filter cannot decide gets false.
bool planesMeetInOnePoint(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2);

// The point where q0, q1, q2 meet, computed exactly and rounded: each
// coordinate within a few units in the last place of the exact one (three
// roundings). False (and
// `meet` untouched) when their normals are dependent (no single point).
bool planeMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, Vec3& meet);

}  // namespace solidkit

// ---- Meets of planes given by their coefficients (the convex path of crop) ----
namespace solidkit {

// Three planes n_i·x + d_i = 0 meet at X = -(d0 (n1 × n2) + d1 (n2 × n0) +
// d2 (n0 × n1)) / det[n0; n1; n2] (Cramer). The planes' coefficients are used
// as given: |n| need not be 1 (quantized planes have integer normals), and a
// plane scaled by a positive factor is the same plane to every function here.
//
// Range: each plane's coefficients are scaled by a power of two (exact, sign
// kept) so that its largest normal coefficient is in [1, 2), and all the d by
// one common power of two (space scaled, side unchanged). The answers are
// exact while every nonzero normal coefficient is at least 2^-200 of its
// plane's largest and every nonzero d at least 2^-650 of the largest |d|
// (after each plane's scaling): then no product of the coefficients, nor its
// rounding error, reaches the subnormals. Past that range the scaling or a
// product can lose its lowest bits, and a value that small beside the others
// can get the wrong sign. Coefficients must be finite and each normal nonzero.

// Sign of h at the point where q0, q1, q2 meet, decided exactly: +1 above h
// (the side its normal points to), -1 below, 0 when the four planes pass
// through one point. 0 as well when q0, q1, q2 do not meet in one point
// (dependent normals; planesMeetInOnePoint says which). The decision is the
// sign of a 4×4 determinant times that of a 3×3 one (degree 4 and 3): an
// interval filter, then expansion arithmetic.
int planeSideAtMeet(const Plane& q0, const Plane& q1, const Plane& q2, const Plane& h);

// True when q0, q1, q2 meet in exactly one point: det[n0; n1; n2] != 0, exactly.
bool planesMeetInOnePoint(const Plane& q0, const Plane& q1, const Plane& q2);

// The point where q0, q1, q2 meet, from the exact numerator and denominator,
// each rounded once, then divided: each coordinate within a few units in the
// last place of the exact one. False (and `meet` untouched) when the normals
// are dependent.
bool planeMeet(const Plane& q0, const Plane& q1, const Plane& q2, Vec3& meet);

// ---- The inline filters; near-degenerate inputs go to the exact paths ----

namespace detail {
constexpr double kUnitRoundoff = 0x1p-53;  // half an ulp of 1
int orient2dNear(double ax, double ay, double bx, double by, double cx, double cy);
int planeSideNear(const Plane& plane, Vec3 x);
}  // namespace detail

inline int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
    const double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
    const double det = l - r;
    const double bound = (3 + 16 * detail::kUnitRoundoff) * detail::kUnitRoundoff * (std::fabs(l) + std::fabs(r));
    if (det > bound) return 1;
    if (-det > bound) return -1;
    return detail::orient2dNear(ax, ay, bx, by, cx, cy);
}

// The floating-point n·x + d and a bound on its error: three products and
// three sums, each rounding by at most the unit roundoff of its magnitude,
// bounded by the sum of the magnitudes (the permanent) times (4 + 16 u) u (a
// loose form of Higham's gamma_4).
inline int planeSide(const Plane& plane, Vec3 x) {
    const double px = plane.n.x * x.x, py = plane.n.y * x.y, pz = plane.n.z * x.z;
    const double value = px + py + pz + plane.d;
    const double bound = (4 + 16 * detail::kUnitRoundoff) * detail::kUnitRoundoff * (std::fabs(px) + std::fabs(py) + std::fabs(pz) + std::fabs(plane.d));
    if (value > bound) return 1;
    if (-value > bound) return -1;
    return detail::planeSideNear(plane, x);
}

}  // namespace solidkit
