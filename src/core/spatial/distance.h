// Distances between points and triangles, shared by the winding-number queries
// and the hull error measures.
#pragma once

#include "core/base/math.h"

namespace solidkit {

// Squared distance from p to the closed triangle (a, b, c); a degenerate
// triangle is treated as its edges.
double pointTriangleDistanceSquared(Vec3 p, Vec3 a, Vec3 b, Vec3 c);

}  // namespace solidkit
