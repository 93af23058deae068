// A ray and what it hits: the value types shared by the ray queries
// (raycast.h), the ray readers in src/io and the raycast command. Ray itself
// is defined with the tree's ray set-up (core/spatial/box_ray.h), which walks it.
#pragma once

#include <cstdint>

#include "core/base/math.h"
#include "core/spatial/box_ray.h"  // Ray

namespace solidkit {

struct RayHit {
    double t = 0;
    uint32_t triangle = 0;
    double u = 0, v = 0;  // barycentric: point = (1 - u - v)·a + u·b + v·c for triangle (a, b, c)
    Vec3 normal;          // the triangle's geometric unit normal, (b - a) × (c - a) normalised
    bool front = true;    // the ray meets the front side: normal · direction < 0 (the talk Interaction With 3D Geometry, slide 15)
};

}  // namespace solidkit
