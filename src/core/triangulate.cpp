// Polygon triangulation by ear clipping (Meisters 1975, "Polygons have ears").
//
// 1. Newell's method gives the polygon's normal even for non-convex or slightly
//    non-planar polygons; the corners are projected on the plane of the two
//    axes most orthogonal to it, oriented so the polygon winds counter-clockwise.
// 2. A convex polygon (every corner turns left) is fanned from corner 0: the
//    common case, and the same triangles every other tool makes.
// 3. Otherwise ears are clipped: a convex corner whose triangle contains no other
//    remaining corner is cut off, until three corners remain. O(n^2) per polygon.
// 4. If no ear exists (self-intersecting or zero-area polygon) the remainder is
//    fanned and the result says so.
#include "core/triangulate.h"

#include <cmath>

namespace solidkit {
namespace {

struct P2 {
    double x, y;
};

double orient(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

bool insideOrOnTriangle(P2 p, P2 a, P2 b, P2 c) {
    return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

Vec3 newellNormal(std::span<const Vec3> c) {
    Vec3 n{};
    for (size_t i = 0, k = c.size(); i < k; ++i) {
        const Vec3 a = c[i], b = c[(i + 1) % k];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

void fan(std::vector<uint32_t>& ring, std::vector<Triangle>& out) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
}

}  // namespace

PolygonTriangulation triangulatePolygon(std::span<const Vec3> corners) {
    PolygonTriangulation result;
    const size_t n = corners.size();
    if (n < 3) return result;
    std::vector<uint32_t> ring(n);
    for (size_t i = 0; i < n; ++i) ring[i] = static_cast<uint32_t>(i);
    if (n == 3) {
        result.triangles.push_back({0, 1, 2});
        return result;
    }

    const Vec3 normal = newellNormal(corners);
    const double ax = std::fabs(normal.x), ay = std::fabs(normal.y), az = std::fabs(normal.z);
    if (!(ax > 0 || ay > 0 || az > 0)) {
        result.fallback_fan = true;
        fan(ring, result.triangles);
        return result;
    }
    // Drop the dominant axis; flip one axis so the projection winds counter-clockwise.
    std::vector<P2> p(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 c = corners[i];
        if (az >= ax && az >= ay)
            p[i] = {c.x, normal.z > 0 ? c.y : -c.y};
        else if (ax >= ay)
            p[i] = {c.y, normal.x > 0 ? c.z : -c.z};
        else
            p[i] = {c.z, normal.y > 0 ? c.x : -c.x};
    }

    bool convex = true;
    for (size_t i = 0; i < n && convex; ++i)
        convex = orient(p[i], p[(i + 1) % n], p[(i + 2) % n]) >= 0;
    if (convex) {
        fan(ring, result.triangles);
        return result;
    }

    result.convex = false;
    result.triangles.reserve(n - 2);
    size_t guard = 0;  // corners inspected since the last ear was cut
    size_t i = 0;
    while (ring.size() > 3) {
        const size_t k = ring.size();
        const uint32_t a = ring[(i + k - 1) % k], b = ring[i % k], c = ring[(i + 1) % k];
        bool ear = orient(p[a], p[b], p[c]) > 0;
        for (size_t j = 0; ear && j < k; ++j) {
            const uint32_t q = ring[j];
            if (q == a || q == b || q == c) continue;
            // Corners coinciding with the ear's corners do not block it.
            if ((p[q].x == p[a].x && p[q].y == p[a].y) || (p[q].x == p[b].x && p[q].y == p[b].y) ||
                (p[q].x == p[c].x && p[q].y == p[c].y))
                continue;
            ear = !insideOrOnTriangle(p[q], p[a], p[b], p[c]);
        }
        if (ear) {
            result.triangles.push_back({a, b, c});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % k));
            guard = 0;
            if (i >= ring.size()) i = 0;
            continue;
        }
        if (++guard > k) {  // no ear left: self-intersecting or degenerate remainder
            result.fallback_fan = true;
            fan(ring, result.triangles);
            return result;
        }
        i = (i + 1) % k;
    }
    result.triangles.push_back({ring[0], ring[1], ring[2]});
    return result;
}

}  // namespace solidkit
