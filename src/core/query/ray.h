// A ray and what it hits: the value types shared by the BVH queries
// (raycast.h), the ray readers in src/io and the raycast command.
#pragma once

#include <cstdint>
#include <limits>

#include "core/base/math.h"

namespace solidkit {

// The points origin + t·direction for t in [t_min, t_max]. `direction` need not
// be unit; t is measured in its lengths (with a unit direction, t is the distance).
struct Ray {
    Vec3 origin;
    Vec3 direction;
    double t_min = 0;
    double t_max = std::numeric_limits<double>::infinity();
};

struct RayHit {
    double t = 0;
    uint32_t triangle = 0;
    double u = 0, v = 0;  // barycentric: point = (1 - u - v)·a + u·b + v·c for triangle (a, b, c)
    Vec3 normal;          // the triangle's geometric unit normal, (b - a) × (c - a) normalised
    bool front = true;    // the ray meets the front side: normal · direction < 0 (slide 15)
};

}  // namespace solidkit
