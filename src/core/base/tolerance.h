// solidkit tolerances (docs/conventions.md, "Tolerances"): one per input,
// relative to its bounding-box diagonal, passed explicitly. Never derived from
// the largest coordinate, which moves with the origin.
#pragma once

#include "core/base/math.h"

namespace solidkit {

// Default relative tolerance: 1e-9 of the bounding-box diagonal.
inline constexpr double kDefaultRelTol = 1e-9;

// Absolute tolerance in mesh units for a box: rel_tol × diagonal. Zero for an
// empty or single-point box, where every distinct position is distinct.
inline double absoluteTolerance(const Aabb& box, double rel_tol = kDefaultRelTol) {
    return rel_tol * box.diagonal();
}

}  // namespace solidkit
