// GJK distance: support points of the Minkowski difference, the nearest point
// of a simplex by its Voronoi regions, and the loop's ending tests.
#include "core/contact/gjk.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace solidkit {
namespace {

// A support point of A - B: w = a - b, with the corners of A and of B it
// came from (the corners themselves are posed again where they are needed:
// the simplex is copied at every step, and is smaller without them).
struct SimplexPoint {
    Vec3 w;
    uint32_t ia = 0, ib = 0;
};

struct Simplex {
    std::array<SimplexPoint, 4> p;
    std::array<double, 4> weight{};  // barycentric weights of the nearest point
    int size = 0;

    // Keeps the listed points (in that order, increasing, so that each
    // moves down or stays: in place) with their weights.
    void keep(std::initializer_list<int> which, std::initializer_list<double> weights) {
        int k = 0;
        for (int i : which) {
            if (i != k) p[static_cast<size_t>(k)] = p[static_cast<size_t>(i)];
            ++k;
        }
        size = k;
        k = 0;
        for (double w : weights) weight[static_cast<size_t>(k++)] = w;
    }
};

// One shape's support in world directions.
class PosedSupport {
public:
    PosedSupport(const ConvexShape& shape, const AffineMap& pose)
        : shape_(shape), pose_(pose), to_local_(transpose(pose.linear)) {}

    // Every climb starts at the shape's cube-map corner for the direction
    // (climbStart), a step or two from the answer: warm starts at the last
    // answer climb farther (on hulls of 256 corners, twice the
    // instructions), as GJK's directions turn a lot between iterations.
    uint32_t farthest(Vec3 world_direction) {
        const Vec3 local = to_local_ * world_direction;
        return climbSupport(shape_, local, climbStart(shape_, local));
    }
    Vec3 corner(uint32_t i) const { return pose_.apply(shape_.corners()[i]); }
    Vec3 centre() const { return pose_.apply(shape_.centre); }

private:
    const ConvexShape& shape_;
    const AffineMap& pose_;
    Mat3 to_local_;
};

SimplexPoint supportOf(PosedSupport& a, PosedSupport& b, Vec3 v) {
    SimplexPoint s;
    s.ia = a.farthest(-v);
    s.ib = b.farthest(v);
    s.w = a.corner(s.ia) - b.corner(s.ib);
    return s;
}

Vec3 nearestOnSegment(Simplex& s) {
    const Vec3 a = s.p[0].w, b = s.p[1].w;
    const Vec3 ab = b - a;
    const double t_num = -dot(a, ab), len2 = dot(ab, ab);
    if (!(t_num > 0) || !(len2 > 0)) {
        s.keep({0}, {1.0});
        return a;
    }
    if (t_num >= len2) {
        s.keep({1}, {1.0});
        return b;
    }
    const double t = t_num / len2;
    s.keep({0, 1}, {1 - t, t});
    return a + ab * t;
}

// Ericson's closest point of a triangle to a point (here the origin), by
// the Voronoi region the origin is in.
Vec3 nearestOnTriangle(Simplex& s) {
    const Vec3 a = s.p[0].w, b = s.p[1].w, c = s.p[2].w;
    const Vec3 ab = b - a, ac = c - a;
    const double d1 = -dot(ab, a), d2 = -dot(ac, a);
    if (d1 <= 0 && d2 <= 0) {
        s.keep({0}, {1.0});
        return a;
    }
    const double d3 = -dot(ab, b), d4 = -dot(ac, b);
    if (d3 >= 0 && d4 <= d3) {
        s.keep({1}, {1.0});
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double t = d1 / (d1 - d3);
        s.keep({0, 1}, {1 - t, t});
        return a + ab * t;
    }
    const double d5 = -dot(ab, c), d6 = -dot(ac, c);
    if (d6 >= 0 && d5 <= d6) {
        s.keep({2}, {1.0});
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double t = d2 / (d2 - d6);
        s.keep({0, 2}, {1 - t, t});
        return a + ac * t;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        s.keep({1, 2}, {1 - t, t});
        return b + (c - b) * t;
    }
    const double sum = va + vb + vc;
    if (!(sum > 0)) {  // a degenerate (collinear) triangle: its nearest edge point
        Simplex best = s;
        double best_d2 = std::numeric_limits<double>::infinity();
        Vec3 best_v;
        static constexpr std::array<std::array<int, 2>, 3> kEdges{{{0, 1}, {0, 2}, {1, 2}}};
        for (const std::array<int, 2>& e : kEdges) {
            Simplex t = s;
            t.keep({e[0], e[1]}, {});
            const Vec3 v = nearestOnSegment(t);
            if (dot(v, v) < best_d2) best_d2 = dot(v, v), best = t, best_v = v;
        }
        s = best;
        return best_v;
    }
    const double v = vb / sum, w = vc / sum;
    s.weight = {1 - v - w, v, w, 0};
    return a + ab * v + ac * w;
}

// The origin against the tetrahedron's face planes: the nearest point of
// each face the origin is outside of, the nearest of those; inside all four,
// the origin is in the tetrahedron (size 4, the zero vector).
Vec3 nearestOnTetrahedron(Simplex& s) {
    // Each face's three corners (increasing, as keep needs) and the fourth.
    static constexpr std::array<std::array<int, 4>, 4> kFaces{{{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 1, 3, 2}, {1, 2, 3, 0}}};
    bool outside_any = false;
    double best_d2 = std::numeric_limits<double>::infinity();
    Simplex best = s;
    Vec3 best_v;
    for (const std::array<int, 4>& f : kFaces) {
        const Vec3 a = s.p[static_cast<size_t>(f[0])].w, b = s.p[static_cast<size_t>(f[1])].w,
                   c = s.p[static_cast<size_t>(f[2])].w, d = s.p[static_cast<size_t>(f[3])].w;
        const Vec3 n = cross(b - a, c - a);
        const double side_origin = -dot(a, n), side_d = dot(d - a, n);
        // A flat tetrahedron (side_d 0) has no inside: every face is a candidate.
        if (!(side_origin * side_d < 0) && side_d != 0) continue;
        outside_any = true;
        Simplex t = s;
        t.keep({f[0], f[1], f[2]}, {});
        const Vec3 v = nearestOnTriangle(t);
        if (dot(v, v) < best_d2) best_d2 = dot(v, v), best = t, best_v = v;
    }
    if (!outside_any) {
        s.weight = {0.25, 0.25, 0.25, 0.25};
        return {};
    }
    s = best;
    return best_v;
}

Vec3 nearestOnSimplex(Simplex& s) {
    switch (s.size) {
        case 1: s.weight[0] = 1; return s.p[0].w;
        case 2: return nearestOnSegment(s);
        case 3: return nearestOnTriangle(s);
        default: return nearestOnTetrahedron(s);
    }
}

// `apart_gap`: the loop ends, proved_apart, once a support point's plane
// leaves more than it between the shapes (infinite: never).
GjkResult run(const ConvexShape& shape_a, const AffineMap& pose_a, const ConvexShape& shape_b, const AffineMap& pose_b,
              double tolerance, double apart_gap) {
    PosedSupport a(shape_a, pose_a), b(shape_b, pose_b);
    GjkResult r;
    const double tol2 = tolerance * tolerance, gap2 = apart_gap * apart_gap;

    // The first support point is the one towards the origin from the
    // difference of the centres (supportOf(v) is farthest along -v).
    Vec3 start = a.centre() - b.centre();
    if (!(dot(start, start) > 0)) start = {1, 0, 0};
    Simplex s;
    s.p[0] = supportOf(a, b, start);
    s.weight[0] = 1;
    s.size = 1;
    Vec3 v = s.p[0].w;
    double vv = dot(v, v);

    for (r.iterations = 1;; ++r.iterations) {
        if (vv <= tol2) {
            r.within_tolerance = true;
            break;
        }
        if (r.iterations > kGjkMaxIterations) {
            r.exhausted = true;
            break;
        }
        const SimplexPoint w = supportOf(a, b, v);
        const double vw = dot(v, w.w);
        if (vw > 0 && vw * vw > gap2 * vv) {
            r.proved_apart = true;  // the plane through w normal to v leaves more than the gap between them
            return r;
        }
        // The lower bound vw/|v| has met |v|: within 1e-13 of |v|, or of |w|
        // (the rounding of v·w when w is far larger than v, as it is near a
        // touching contact).
        // (The bound is below 1e-13 (vv + w·w): the roots only when the gap is.)
        const double gap = vv - vw;
        if (gap <= 1e-13 * (vv + dot(w.w, w.w)) &&
            gap <= 1e-13 * std::sqrt(vv) * std::max(std::sqrt(vv), length(w.w)))
            break;
        bool repeated = false;
        for (int i = 0; i < s.size; ++i)
            repeated = repeated || (s.p[static_cast<size_t>(i)].ia == w.ia && s.p[static_cast<size_t>(i)].ib == w.ib);
        if (repeated) break;

        Simplex next = s;
        next.p[static_cast<size_t>(next.size++)] = w;
        const Vec3 nv = nearestOnSimplex(next);
        if (next.size == 4) {  // the origin is inside the tetrahedron
            // Unless w's plane normal to v already separates the origin by
            // more than the tolerance: then the tetrahedron is flat to
            // rounding (w on the plane of the last triangle), and the
            // origin is outside A - B.
            if (vw > tolerance * std::sqrt(vv)) break;
            s = next;
            r.within_tolerance = true;
            break;
        }
        const double nvv = dot(nv, nv);
        if (!(nvv < vv)) break;  // no progress: rounding has the last word
        s = next;
        v = nv;
        vv = nvv;
    }

    for (int i = 0; i < s.size && i < 3; ++i) {
        const size_t k = static_cast<size_t>(i);
        r.features_a[k] = s.p[k].ia;
        r.features_b[k] = s.p[k].ib;
    }
    if (r.within_tolerance) return r;
    for (int i = 0; i < s.size; ++i) {
        const size_t k = static_cast<size_t>(i);
        r.closest_a += a.corner(s.p[k].ia) * s.weight[k];
        r.closest_b += b.corner(s.p[k].ib) * s.weight[k];
    }
    r.distance = length(r.closest_a - r.closest_b);
    if (!(r.distance > tolerance)) r.within_tolerance = true, r.distance = 0;
    return r;
}

}  // namespace

GjkResult gjkDistance(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                      double tolerance, double apart_beyond) {
    return run(a, pose_a, b, pose_b, tolerance, apart_beyond);
}

bool gjkIntersects(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                   double tolerance) {
    const GjkResult r = run(a, pose_a, b, pose_b, tolerance, tolerance);
    return !r.proved_apart && r.within_tolerance;
}

}  // namespace solidkit
