// The watertight ray-triangle test of Woop, Benthin and Wald (2013,
// "Watertight ray/triangle intersection"), in double precision: the ray is
// sheared onto the z axis, and each edge function is computed from the two
// vertices it joins only, the same way for both triangles of an edge, so
// neighbours can never both reject a ray between them. A ray through an edge or
// a vertex exactly (an edge function exactly zero) is given to one triangle
// only, by a fixed rule: the point is taken as moved by an infinitesimal amount
// in the sheared plane, (-η, ε) with η ≪ ε, and only the triangle that then
// contains it hits.
#pragma once

#include <cassert>
#include <cmath>
#include <utility>

#include "core/base/math.h"

namespace solidkit {

// The per-ray part of the test: the dominant axis kz, the other two (swapped
// when the direction points down kz, to keep the winding), the shear.
struct Sheared {
    int kx = 0, ky = 1, kz = 2;
    double sx = 0, sy = 0, sz = 1;

    Sheared() = default;
    explicit Sheared(Vec3 d) {
        assert(d.x != 0 || d.y != 0 || d.z != 0);
        const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
        kz = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (d[kz] < 0) std::swap(kx, ky);
        sx = d[kx] / d[kz];
        sy = d[ky] / d[kz];
        sz = 1.0 / d[kz];
    }
};

inline bool lexLess2(double ax, double ay, double bx, double by) { return ax < bx || (ax == bx && ay < by); }

struct Candidate {
    double t, u, v;
    bool positive;  // det > 0: the sheared triangle is clockwise
};

// Whether the ray from o, sheared by s, hits triangle (a, b, c) with t in
// [t_min, t_max]; the hit into out. Edge functions: U for the edge b -> c, V
// for c -> a, W for a -> b, each computed from its two sheared endpoints only.
// An exactly zero edge function is kept only by the triangle that owns the edge
// under the infinitesimal shift (-η, ε).
inline bool intersectWatertight(const Sheared& s, Vec3 o, Vec3 a, Vec3 b, Vec3 c, double t_min, double t_max, Candidate& out) {
    const Vec3 A = a - o, B = b - o, C = c - o;
    const double ax = A[s.kx] - s.sx * A[s.kz], ay = A[s.ky] - s.sy * A[s.kz];
    const double bx = B[s.kx] - s.sx * B[s.kz], by = B[s.ky] - s.sy * B[s.kz];
    const double cx = C[s.kx] - s.sx * C[s.kz], cy = C[s.ky] - s.sy * C[s.kz];
    const double U = cx * by - cy * bx;
    const double V = ax * cy - ay * cx;
    const double W = bx * ay - by * ax;
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
    const double det = U + V + W;
    if (det == 0) return false;  // the triangle is edge-on to the ray
    const bool positive = det > 0;
    // Ownership of an edge the ray passes through exactly: the triangle on the
    // side the shift points to. For edge p -> q that side is the right one when
    // p precedes q lexicographically (x, then y) and det > 0 (clockwise), and so on.
    if (U == 0 && lexLess2(bx, by, cx, cy) != positive) return false;
    if (V == 0 && lexLess2(cx, cy, ax, ay) != positive) return false;
    if (W == 0 && lexLess2(ax, ay, bx, by) != positive) return false;
    const double az = s.sz * A[s.kz], bz = s.sz * B[s.kz], cz = s.sz * C[s.kz];
    const double t = (U * az + V * bz + W * cz) / det;
    if (!(t >= t_min && t <= t_max)) return false;
    out = {t, V / det, W / det, positive};
    return true;
}

}  // namespace solidkit
