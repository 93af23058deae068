// Point-to-triangle distance.
#include "core/spatial/distance.h"

#include <algorithm>

namespace solidkit {

// By the Voronoi region of the closest feature (Ericson, "Real-Time Collision
// Detection" 5.1.5). An edge region is taken only for an edge of non-zero
// length (its parameter's denominator): a triangle with two corners the same
// would otherwise divide 0 by 0 there; it goes on to the other regions or the
// degenerate case.
double pointTriangleDistanceSquared(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return lengthSquared(ap);
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return lengthSquared(bp);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return lengthSquared(ap - ab * (d1 / (d1 - d3)));
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return lengthSquared(cp);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return lengthSquared(ap - ac * (d2 / (d2 - d6)));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0 && (d4 - d3) + (d5 - d6) > 0)
        return lengthSquared(bp - (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
    const double denom = va + vb + vc;
    if (!(denom != 0)) {  // degenerate triangle: the nearest of its edges
        auto seg = [&](Vec3 s, Vec3 e) {
            const Vec3 d = e - s;
            const double l = lengthSquared(d);
            const double t = l > 0 ? std::clamp(dot(p - s, d) / l, 0.0, 1.0) : 0.0;
            return lengthSquared(p - (s + d * t));
        };
        return std::min({seg(a, b), seg(b, c), seg(c, a)});
    }
    const double v = vb / denom, w = vc / denom;
    return lengthSquared(p - (a + ab * v + ac * w));
}

}  // namespace solidkit
