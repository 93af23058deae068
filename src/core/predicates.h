// Robust geometric predicates: decisions that must be consistent, made exactly.
//
// A floating-point evaluation decides when its error bound proves the sign; only
// near-degenerate inputs fall through to exact expansion arithmetic. The answer
// is the sign of the exact real-number determinant of the double inputs, so two
// calls on the same points never contradict each other (talk slides 27, 29).
#pragma once

#include "core/math.h"

namespace solidkit {

// Sign of det[b - a, c - a, p - a] = ((b - a) × (c - a)) · (p - a), computed exactly:
// +1 when p lies on the side the counter-clockwise normal of (a, b, c) points to,
// -1 on the other side, 0 when the four points are coplanar (or a, b, c collinear).
// Inputs must be finite.
int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 p);

// Sign of ((b - a) × (c - a)) · axis_z for the projection on the xy plane, exactly:
// +1 when (a, b, c) turn counter-clockwise seen from +z, -1 clockwise, 0 collinear.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

}  // namespace solidkit
