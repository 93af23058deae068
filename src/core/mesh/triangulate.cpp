// Polygon triangulation by ear clipping (Meisters 1975, "Polygons have ears").
//
// 1. Newell's method gives the polygon's normal even for non-convex or slightly
//    non-planar polygons; the corners are projected on the plane of the two
//    axes most orthogonal to it, oriented so the polygon winds counter-clockwise.
//    The projection only drops and negates coordinates, so it is exact.
// 2. Convexity, exactly: every turn, by orient2d, is left or straight (never
//    back), and the direction turns once around in all. The turns are counted
//    by how often the edge direction passes the +x direction counter-clockwise;
//    with every turn below a half turn that needs only the signs of the edge
//    vectors, which floating-point subtraction gets exactly. A corner-by-corner
//    test alone passes a pentagram, which turns left everywhere but twice around.
// 3. A convex polygon is fanned from corner 0: the common case, and the same
//    triangles every other tool makes.
// 4. Otherwise, if two edges cross (exact orient2d, O(n^2)), the polygon is bad;
//    if not, ears are clipped: a convex corner whose triangle contains no other
//    remaining corner is cut off, until three corners remain. O(n^2) per polygon.
// 5. A bad polygon (self-intersecting, zero-area, or with no ear left) is fanned
//    and the result says so.
#include "core/mesh/triangulate.h"

#include <cmath>

#include "core/exact/predicates.h"

namespace solidkit {
namespace {

struct P2 {
    double x, y;
    bool operator==(const P2&) const = default;
};

int orient(P2 a, P2 b, P2 c) { return orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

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

int signOf(double v) { return (v > 0) - (v < 0); }

// The direction of b - a lies in the upper half turn [0, π) (from +x, counter-clockwise).
bool upper(P2 a, P2 b) { return b.y > a.y || (b.y == a.y && b.x > a.x); }

// Convex in the sense of step 2: no right turn, no turning back, one turn in all.
bool isConvex(const std::vector<P2>& p) {
    // Corners equal to their predecessor add no edge.
    std::vector<P2> q;
    q.reserve(p.size());
    for (size_t i = 0; i < p.size(); ++i)
        if (!(p[i] == p[(i + p.size() - 1) % p.size()])) q.push_back(p[i]);
    const size_t k = q.size();
    if (k < 3) return false;
    long turns = 0;
    for (size_t i = 0; i < k; ++i) {
        const P2 a = q[i], b = q[(i + 1) % k], c = q[(i + 2) % k];
        const int s = orient(a, b, c);
        if (s < 0) return false;
        if (s == 0) {  // straight on, or back along the same line
            if (signOf(b.x - a.x) != signOf(c.x - b.x) || signOf(b.y - a.y) != signOf(c.y - b.y)) return false;
            continue;
        }
        if (!upper(a, b) && upper(b, c)) ++turns;
    }
    return turns == 1;
}

// Segments ab and cd cross at a point inside both (not at an end, not along a line).
bool properlyCross(P2 a, P2 b, P2 c, P2 d) {
    const int abc = orient(a, b, c), abd = orient(a, b, d);
    if (abc == 0 || abd == 0 || abc == abd) return false;
    const int cda = orient(c, d, a), cdb = orient(c, d, b);
    return cda != 0 && cdb != 0 && cda != cdb;
}

bool hasCrossingEdges(const std::vector<P2>& p) {
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
        const P2 a = p[i], b = p[(i + 1) % n];
        // Edges i and i + 1 share a corner; so do edge 0 and edge n - 1.
        for (size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;
            if (properlyCross(a, b, p[j], p[(j + 1) % n])) return true;
        }
    }
    return false;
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
    auto bad = [&] {
        result.path = TriangulationPath::BadPolygonFan;
        result.convex = false;
        result.fallback_fan = true;
        result.triangles.clear();
        fan(ring, result.triangles);
        return result;
    };

    const Vec3 normal = newellNormal(corners);
    const double ax = std::fabs(normal.x), ay = std::fabs(normal.y), az = std::fabs(normal.z);
    if (!(ax > 0 || ay > 0 || az > 0)) return bad();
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

    if (isConvex(p)) {
        result.path = TriangulationPath::ConvexFan;
        fan(ring, result.triangles);
        return result;
    }
    if (hasCrossingEdges(p)) return bad();

    result.path = TriangulationPath::EarClipping;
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
            if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
            ear = !insideOrOnTriangle(p[q], p[a], p[b], p[c]);
        }
        if (ear) {
            result.triangles.push_back({a, b, c});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % k));
            guard = 0;
            if (i >= ring.size()) i = 0;
            continue;
        }
        if (++guard > k) {  // no ear left: the ears cut so far stay, the remainder is fanned
            result.path = TriangulationPath::BadPolygonFan;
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
