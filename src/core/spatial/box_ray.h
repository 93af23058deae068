// A ray, and the ray as the tree's float box test sees it.
#pragma once

#include <algorithm>
#include <cmath>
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

// x rounded to a float towards -inf, and towards +inf.
inline float roundDown(double x) {
    float f = static_cast<float>(x);
    return f > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
inline float roundUp(double x) {
    float f = static_cast<float>(x);
    return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// The ray set up for the float slab test, with what makes that test
// conservative: it may enter a box the exact ray misses, never the reverse.
//
// - Scale: t is measured along d·2^s, with s chosen so that the largest
//   component is in [1, 2). Scaling by a power of two is exact, so t_s = t·2^-s
//   exactly, and 1/d_s is finite and at least 1/2 on that axis.
// - The slab parameters (plane - o')·(1/d_s)_f are computed in float, the
//   inverse rounded to float and the origin rounded to a float o' on the side
//   that can only widen the slab: towards the far plane for the near one
//   (o_near), towards the near plane for the far one (o_far). Then each
//   computed value x is within kRelative·|x| of a value on the wide side of
//   the exact one, and no error of the origin's rounding is left to add. (An
//   earlier margin of |o - o_f| / |d_s| for a nearest rounding o_f widened
//   every slab by millions for a direction 1e-9 off an axis: every box on
//   the ray's way was entered.) Where d_s is exactly zero, o' is inside a
//   slab whenever o is, the box planes being floats. x ↦ x ± c|x| is
//   monotone, so widening the three-slab maximum and minimum is the same as
//   widening each slab.
// - A ray parallel to a slab it is outside of has an infinite value there,
//   whose widening is NaN (inf - inf): the walk puts it second in max and min,
//   which then keep it, and NaN enters no box (wide_tree.h).
// - An axis with 0 < |d_s| < 2^-100 is left out of the test (its slabs are
//   NaN, which never narrows the interval): its inverse would not fit in float.
struct BoxRay {
    static constexpr float kRelative = 0x1p-20f;  // 3 roundings are ~2^-22.4; generous
    float origin_near[3] = {0, 0, 0}, origin_far[3] = {0, 0, 0}, inverse[3] = {1, 1, 1};
    bool negative[3] = {false, false, false};
    double scale = 1;  // t_s = t · scale

    BoxRay() = default;
    explicit BoxRay(const Ray& ray) {
        const Vec3 d = ray.direction;
        const double largest = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
        int e = 0;
        std::frexp(largest, &e);  // largest = m·2^e, m in [1/2, 1)
        const double to_scaled = std::ldexp(1.0, 1 - e);
        scale = std::ldexp(1.0, e - 1);
        bool beyond_float = false;
        for (int a = 0; a < 3; ++a) {
            const double ds = d[a] * to_scaled;
            const double inv = 1.0 / ds;
            const bool usable = ds == 0 || std::fabs(ds) >= 0x1p-100;
            inverse[a] = usable ? static_cast<float>(inv) : std::numeric_limits<float>::quiet_NaN();
            negative[a] = std::signbit(inv);
            // Moving +: the near plane is the low one, and its origin rounds up.
            const float up = roundUp(ray.origin[a]), down = roundDown(ray.origin[a]);
            origin_near[a] = negative[a] ? down : up;
            origin_far[a] = negative[a] ? up : down;
            beyond_float = beyond_float || !std::isfinite(up) || !std::isfinite(down);
        }
        if (beyond_float)  // every box is entered: t0 = -inf and t1 = +inf on every axis
            for (int a = 0; a < 3; ++a) {
                const float inf = std::numeric_limits<float>::infinity();
                origin_near[a] = negative[a] ? -inf : inf;
                origin_far[a] = negative[a] ? inf : -inf;
            }
    }
    float lower(double t) const { return roundDown(t * scale); }
    float upper(double t) const { return roundUp(t * scale); }
};

}  // namespace solidkit
