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
// - The slab parameters (plane - o_f)·(1/d_s)_f are computed in float: the
//   origin rounded to float (o_f), the inverse rounded. Axis a's computed
//   value x is within kRelative·|x| + margin[a] of the exact one, where
//   margin[a] covers moving the origin on that axis: |o_a - o_f,a| / |d_s,a|,
//   grown by 2^-19 of itself (below). Where d_s is exactly zero no margin is
//   needed: rounding to nearest is monotone and the box planes are floats, so
//   o_f is inside a slab whenever o is. Each axis's slab is widened by its own
//   margin, then the three-slab maximum and minimum by the relative term
//   (x ↦ x ± c|x| is monotone, so widening those is the same as widening each
//   slab; the relative term of a value the margin moved towards 0 can fall
//   short of the unmoved one's by c·margin[a], which the 2^-19 growth covers).
//   The margin is per axis so that a direction nearly parallel to an axis
//   (|d_s,a| of 1e-9) widens only its own slab, by a huge amount, and not
//   every slab: one shared margin, the largest, made every box on the ray's
//   way entered (bun_zipper's rays at 800 a second instead of millions).
// - An axis with 0 < |d_s| < 2^-100 is left out of the test (its slabs are
//   NaN, which never narrows the interval): its inverse would not fit in float.
struct BoxRay {
    static constexpr float kRelative = 0x1p-20f;  // 3 roundings are ~2^-22.4; generous
    float origin[3] = {0, 0, 0}, inverse[3] = {1, 1, 1};
    bool negative[3] = {false, false, false};
    float margin[3] = {0, 0, 0};
    double scale = 1;  // t_s = t · scale

    BoxRay() = default;
    explicit BoxRay(const Ray& ray) {
        const Vec3 d = ray.direction;
        const double largest = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
        int e = 0;
        std::frexp(largest, &e);  // largest = m·2^e, m in [1/2, 1)
        const double to_scaled = std::ldexp(1.0, 1 - e);
        scale = std::ldexp(1.0, e - 1);
        for (int a = 0; a < 3; ++a) {
            const double ds = d[a] * to_scaled;
            const double inv = 1.0 / ds;
            const bool usable = ds == 0 || std::fabs(ds) >= 0x1p-100;
            inverse[a] = usable ? static_cast<float>(inv) : std::numeric_limits<float>::quiet_NaN();
            negative[a] = std::signbit(inv);
            origin[a] = static_cast<float>(ray.origin[a]);
            const double m = ds != 0 && usable ? std::fabs(ray.origin[a] - double(origin[a])) * std::fabs(inv) : 0.0;
            margin[a] = roundUp(m * (1 + 0x1p-19));
        }
        if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
            for (float& m : margin) m = std::numeric_limits<float>::infinity();  // beyond float: every box is entered
    }
    float lower(double t) const { return roundDown(t * scale); }
    float upper(double t) const { return roundUp(t * scale); }
};

}  // namespace solidkit
