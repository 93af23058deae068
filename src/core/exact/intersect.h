// Exact intersection tests between segments and triangles, decided by the
// signs of orient3d and orient2d alone (predicates.h), so they never err on
// touching, coplanar or nearly parallel input. Triangles and segments are
// closed sets: touching counts as meeting.
#pragma once

#include <array>
#include <cstdint>

#include "core/base/math.h"

namespace solidkit {

// Whether the segment [a, b] and the triangle (p, q, r) share a point. The
// triangle must not be degenerate (p, q, r not collinear).
bool segmentMeetsTriangle(Vec3 a, Vec3 b, Vec3 p, Vec3 q, Vec3 r);

// Whether two non-degenerate triangles share a point.
bool trianglesMeet(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t);

// Whether two non-degenerate triangles of one mesh intersect other than in
// what they share by construction: `si` and `ti` name their corners (welded
// vertex ids), and a shared id is a point they are allowed to have in common.
// - no shared corner: any common point is an intersection;
// - one (v): a common point other than v, which exists exactly when the edge
//   opposite v in one triangle meets the other triangle;
// - two (an edge): the triangles are coplanar and fold onto each other, their
//   third corners on the same side of the edge;
// - three (a duplicate): false; duplicates are reported as such.
bool trianglesIntersect(const std::array<Vec3, 3>& s, const std::array<uint32_t, 3>& si, const std::array<Vec3, 3>& t,
                        const std::array<uint32_t, 3>& ti);

}  // namespace solidkit
