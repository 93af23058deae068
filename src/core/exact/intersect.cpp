// Segment-triangle: the segment's ends on one strict side of the triangle's
// plane miss it; both in the plane go to a 2D test in a projection that keeps
// the triangle non-degenerate (chosen by an exact orient2d, so never a
// projection that flattens it); otherwise the supporting line passes through
// the triangle exactly when the three tetrahedra it spans with the triangle's
// edges do not have strictly opposite orientations.
#include "core/exact/intersect.h"

#include <algorithm>

#include "core/exact/predicates.h"

namespace solidkit {
namespace {

struct P2 {
    double x, y;
};

int orient(P2 a, P2 b, P2 c) { return orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

// p is collinear with a and b: whether it lies between them.
bool between(P2 a, P2 b, P2 p) {
    return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

bool segmentsMeet(P2 a, P2 b, P2 c, P2 d) {
    const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    return (o1 == 0 && between(a, b, c)) || (o2 == 0 && between(a, b, d)) || (o3 == 0 && between(c, d, a)) ||
           (o4 == 0 && between(c, d, b));
}

// For a non-degenerate triangle (a, b, c).
bool insideTriangle(P2 p, P2 a, P2 b, P2 c) {
    const int o1 = orient(a, b, p), o2 = orient(b, c, p), o3 = orient(c, a, p);
    return !((o1 > 0 || o2 > 0 || o3 > 0) && (o1 < 0 || o2 < 0 || o3 < 0));
}

// The two axes kept when dropping the first axis along which (p, q, r) does
// not project to a segment; false for a degenerate triangle.
bool keptAxes(Vec3 p, Vec3 q, Vec3 r, int& u, int& v) {
    for (int k = 2; k >= 0; --k) {
        u = (k + 1) % 3;
        v = (k + 2) % 3;
        if (orient2d(p[u], p[v], q[u], q[v], r[u], r[v]) != 0) return true;
    }
    return false;
}

P2 project(Vec3 p, int u, int v) { return {p[u], p[v]}; }

}  // namespace

bool segmentMeetsTriangle(Vec3 a, Vec3 b, Vec3 p, Vec3 q, Vec3 r) {
    const int sa = orient3d(p, q, r, a), sb = orient3d(p, q, r, b);
    if (sa * sb > 0) return false;
    if (sa == 0 && sb == 0) {
        int u = 0, v = 1;
        if (!keptAxes(p, q, r, u, v)) return false;
        const P2 a2 = project(a, u, v), b2 = project(b, u, v);
        const P2 p2 = project(p, u, v), q2 = project(q, u, v), r2 = project(r, u, v);
        return insideTriangle(a2, p2, q2, r2) || insideTriangle(b2, p2, q2, r2) || segmentsMeet(a2, b2, p2, q2) ||
               segmentsMeet(a2, b2, q2, r2) || segmentsMeet(a2, b2, r2, p2);
    }
    const int o1 = orient3d(a, b, p, q), o2 = orient3d(a, b, q, r), o3 = orient3d(a, b, r, p);
    return !((o1 > 0 || o2 > 0 || o3 > 0) && (o1 < 0 || o2 < 0 || o3 < 0));
}

bool trianglesMeet(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
    for (int k = 0; k < 3; ++k) {
        if (segmentMeetsTriangle(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return true;
        if (segmentMeetsTriangle(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return true;
    }
    return false;
}

bool trianglesIntersect(const std::array<Vec3, 3>& s, const std::array<uint32_t, 3>& si, const std::array<Vec3, 3>& t,
                        const std::array<uint32_t, 3>& ti) {
    int shared = 0, in_s[3], in_t[3];
    bool s_shared[3] = {false, false, false}, t_shared[3] = {false, false, false};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (si[i] == ti[j]) {
                in_s[shared] = i, in_t[shared] = j, ++shared;
                s_shared[i] = t_shared[j] = true;
            }
    if (shared == 0) return trianglesMeet(s, t);
    if (shared == 1) {
        const int i = in_s[0], j = in_t[0];
        return segmentMeetsTriangle(s[(i + 1) % 3], s[(i + 2) % 3], t[0], t[1], t[2]) ||
               segmentMeetsTriangle(t[(j + 1) % 3], t[(j + 2) % 3], s[0], s[1], s[2]);
    }
    if (shared == 2) {
        const int k = !s_shared[0] ? 0 : !s_shared[1] ? 1 : 2;  // the corners off the shared edge
        const int m = !t_shared[0] ? 0 : !t_shared[1] ? 1 : 2;
        if (orient3d(s[0], s[1], s[2], t[m]) != 0) return false;  // not coplanar: they meet along the edge only
        int u = 0, v = 1;
        if (!keptAxes(s[0], s[1], s[2], u, v)) return false;
        const P2 e0 = project(s[in_s[0]], u, v), e1 = project(s[in_s[1]], u, v);
        return orient(e0, e1, project(s[k], u, v)) == orient(e0, e1, project(t[m], u, v));
    }
    return false;
}

}  // namespace solidkit
