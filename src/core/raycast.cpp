// BVH traversal (nearest child first, the interval shrinking as hits are found)
// and the watertight ray-triangle test in double precision.
#include "core/raycast.h"

#include "core/small_stack.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace solidkit {
namespace {

// The per-ray part of Woop et al.'s test: the dominant axis kz, the other two
// (swapped when the direction points down kz, to keep the winding), the shear.
struct Sheared {
    int kx, ky, kz;
    double sx, sy, sz;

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

bool lexLess2(double ax, double ay, double bx, double by) { return ax < bx || (ax == bx && ay < by); }

struct Candidate {
    double t, u, v;
    bool positive;  // det > 0: the sheared triangle is clockwise
};

// The watertight test. Edge functions: U for the edge b -> c, V for c -> a,
// W for a -> b, each computed from its two sheared endpoints only. An exactly
// zero edge function is kept only by the triangle that owns the edge under the
// infinitesimal shift (-η, ε); see raycast.h.
bool intersect(const Sheared& s, Vec3 o, Vec3 a, Vec3 b, Vec3 c, double t_min, double t_max, Candidate& out) {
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

RayHit makeHit(const Candidate& c, uint32_t triangle, Vec3 a, Vec3 b, Vec3 cc, Vec3 direction) {
    RayHit h;
    h.t = c.t;
    h.triangle = triangle;
    h.u = c.u;
    h.v = c.v;
    h.normal = normalized(cross(b - a, cc - a));
    h.front = dot(h.normal, direction) < 0;
    return h;
}

Vec3 inverse(Vec3 d) { return {1.0 / d.x, 1.0 / d.y, 1.0 / d.z}; }

}  // namespace

RayTracer::RayTracer(std::span<const Vec3> positions, std::span<const Triangle> triangles, const BvhOptions& options) {
    if (options.spatial_splits) {
        bvh_ = buildSpatialBvh(positions, triangles, options);
    } else {
        std::vector<Aabb> boxes(triangles.size());
        for (size_t t = 0; t < triangles.size(); ++t)
            for (uint32_t v : triangles[t]) boxes[t].grow(positions[v]);
        bvh_ = buildBvh(boxes, options);
    }
    spatial_ = options.spatial_splits;
    tri_.reserve(triangles.size());
    for (uint32_t t : bvh_.order) {
        const Triangle& tr = triangles[t];
        tri_.push_back({positions[tr[0]], positions[tr[1]], positions[tr[2]], t});
    }
    // Leaves now index tri_ directly: order[i] is tri_[i].index.
    collapse();
}

void RayTracer::collapse() {
    if (bvh_.nodes.empty()) return;
    const auto& nodes = bvh_.nodes;
    auto leafRef = [&](uint32_t b) {
        leaves_.push_back({nodes[b].start, nodes[b].count});
        return ~static_cast<int32_t>(leaves_.size() - 1);
    };
    struct Task {
        uint32_t binary, parent;
        int slot;
    };
    std::vector<Task> tasks;
    // A Node4 for binary inner node b: its two children, then repeatedly the
    // inner child of largest surface area replaced by its two, up to four.
    auto makeWide = [&](uint32_t b) {
        uint32_t kids[4] = {nodes[b].start, nodes[b].start + 1, 0, 0};
        int n = 2;
        while (n < 4) {
            int best = -1;
            double best_area = -1;
            for (int k = 0; k < n; ++k) {
                if (nodes[kids[k]].leaf()) continue;
                const Vec3 e = nodes[kids[k]].box().extent();
                const double area = e.x * e.y + e.y * e.z + e.z * e.x;
                if (area > best_area) best_area = area, best = k;
            }
            if (best < 0) break;
            const uint32_t inner = kids[best];
            kids[best] = nodes[inner].start;
            kids[n++] = nodes[inner].start + 1;
        }
        const auto id = static_cast<uint32_t>(wide_.size());
        Node4& w = wide_.emplace_back();
        for (int k = 0; k < 4; ++k) {
            for (int a = 0; a < 3; ++a) {
                w.lo[a][k] = k < n ? nodes[kids[k]].lo[a] : std::numeric_limits<float>::infinity();
                w.hi[a][k] = k < n ? nodes[kids[k]].hi[a] : -std::numeric_limits<float>::infinity();
            }
            w.child[k] = 0;  // unused slots: their empty boxes are never entered
        }
        for (int k = 0; k < n; ++k) {
            if (nodes[kids[k]].leaf()) {
                wide_[id].child[k] = leafRef(kids[k]);
            } else {
                tasks.push_back({kids[k], id, k});
            }
        }
        return static_cast<int32_t>(id);
    };
    root_ = nodes[0].leaf() ? leafRef(0) : makeWide(0);
    while (!tasks.empty()) {
        const Task t = tasks.back();
        tasks.pop_back();
        const int32_t id = makeWide(t.binary);
        wide_[t.parent].child[t.slot] = id;
    }
}

namespace {

// A node still to visit and the parameter where the ray enters it.
struct Pending {
    uint32_t node;
    double t;
};
using NodeStack = SmallStack<Pending, 64>;

}  // namespace

// Visits the leaves' triangles the ray may hit in [t_min, t_max], nearer child
// first; t_max may shrink while it runs (closest hit). visit(i) gets an index
// into tri_ and returns false to stop.
template <class Visit>
void RayTracer::traverse(const Ray& ray, double& t_max, Visit&& visit) const {
    if (tri_.empty()) return;
    constexpr double kWiden = 1 + 2 * (3 * 0x1p-53 / (1 - 3 * 0x1p-53));  // 1 + 2γ₃ (Ize 2013)
    const Vec3 inv = inverse(ray.direction), o = ray.origin;
    const bool negative[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
    NodeStack stack;
    int32_t node = root_;
    double entry = ray.t_min;
    for (;;) {
        if (entry <= t_max) {
            if (node < 0) {
                const Leaf& leaf = leaves_[static_cast<size_t>(~node)];
                for (uint32_t i = leaf.start; i < leaf.start + leaf.count; ++i)
                    if (!visit(i)) return;
            } else {
                // The four children's slabs. NaN (0 · inf: the origin in a slab's
                // plane, the ray parallel to it) compares false and leaves the
                // interval as it is; each exit is widened by 1 + 2γ₃; empty slots
                // (lo = +inf, hi = -inf) are never entered.
                const Node4& w = wide_[static_cast<size_t>(node)];
                double t0[4], t1[4];
                const float* nx = negative[0] ? w.hi[0] : w.lo[0];
                const float* fx = negative[0] ? w.lo[0] : w.hi[0];
                const float* ny = negative[1] ? w.hi[1] : w.lo[1];
                const float* fy = negative[1] ? w.lo[1] : w.hi[1];
                const float* nz = negative[2] ? w.hi[2] : w.lo[2];
                const float* fz = negative[2] ? w.lo[2] : w.hi[2];
                for (int k = 0; k < 4; ++k) {
                    double a = ray.t_min, b = t_max;
                    const double ex = (double(nx[k]) - o.x) * inv.x, ey = (double(ny[k]) - o.y) * inv.y;
                    const double ez = (double(nz[k]) - o.z) * inv.z;
                    const double gx = (double(fx[k]) - o.x) * inv.x * kWiden, gy = (double(fy[k]) - o.y) * inv.y * kWiden;
                    const double gz = (double(fz[k]) - o.z) * inv.z * kWiden;
                    a = ex > a ? ex : a;
                    a = ey > a ? ey : a;
                    a = ez > a ? ez : a;
                    b = gx < b ? gx : b;
                    b = gy < b ? gy : b;
                    b = gz < b ? gz : b;
                    t0[k] = a, t1[k] = b;
                }
                // The children entered, nearest first (insertion sort of up to four).
                int order[4], hits = 0;
                for (int k = 0; k < 4; ++k) {
                    if (!(t0[k] <= t1[k])) continue;
                    int j = hits++;
                    while (j > 0 && t0[order[j - 1]] > t0[k]) order[j] = order[j - 1], --j;
                    order[j] = k;
                }
                if (hits > 0) {
                    for (int j = hits - 1; j > 0; --j) stack.push({static_cast<uint32_t>(w.child[order[j]]), t0[order[j]]});
                    node = w.child[order[0]];
                    entry = t0[order[0]];
                    continue;
                }
            }
        }
        Pending next;
        if (!stack.pop(next)) return;
        node = static_cast<int32_t>(next.node);
        entry = next.t;
    }
}

std::optional<RayHit> RayTracer::closest(const Ray& ray) const {
    const Sheared s(ray.direction);
    double t_max = ray.t_max;
    Candidate best{};
    uint32_t best_i = UINT32_MAX;
    traverse(ray, t_max, [&](uint32_t i) {
        const Packed& p = tri_[i];
        Candidate c;
        if (intersect(s, ray.origin, p.a, p.b, p.c, ray.t_min, t_max, c) &&
            (best_i == UINT32_MAX || c.t < best.t || (c.t == best.t && p.index < tri_[best_i].index))) {
            best = c, best_i = i, t_max = c.t;
        }
        return true;
    });
    if (best_i == UINT32_MAX) return std::nullopt;
    const Packed& p = tri_[best_i];
    return makeHit(best, p.index, p.a, p.b, p.c, ray.direction);
}

bool RayTracer::any(const Ray& ray) const {
    const Sheared s(ray.direction);
    double t_max = ray.t_max;
    bool hit = false;
    traverse(ray, t_max, [&](uint32_t i) {
        const Packed& p = tri_[i];
        Candidate c;
        hit = intersect(s, ray.origin, p.a, p.b, p.c, ray.t_min, t_max, c);
        return !hit;
    });
    return hit;
}

std::vector<RayHit> RayTracer::all(const Ray& ray) const {
    const Sheared s(ray.direction);
    double t_max = ray.t_max;
    std::vector<RayHit> hits;
    traverse(ray, t_max, [&](uint32_t i) {
        const Packed& p = tri_[i];
        Candidate c;
        if (intersect(s, ray.origin, p.a, p.b, p.c, ray.t_min, t_max, c))
            hits.push_back(makeHit(c, p.index, p.a, p.b, p.c, ray.direction));
        return true;
    });
    std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) {
        return a.t != b.t ? a.t < b.t : a.triangle < b.triangle;
    });
    // With spatial splits a triangle sits in every leaf a piece of it is in: once each.
    if (spatial_)
        hits.erase(std::unique(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return a.triangle == b.triangle; }),
                   hits.end());
    return hits;
}

size_t RayTracer::count(const Ray& ray) const {
    if (spatial_) return all(ray).size();  // pieces of one triangle in several leaves count once
    const Sheared s(ray.direction);
    double t_max = ray.t_max;
    size_t n = 0;
    traverse(ray, t_max, [&](uint32_t i) {
        const Packed& p = tri_[i];
        Candidate c;
        n += intersect(s, ray.origin, p.a, p.b, p.c, ray.t_min, t_max, c);
        return true;
    });
    return n;
}

RayContainment containsByRay(const RayTracer& tracer, Vec3 p) {
    const Ray ray{p, kContainmentProbe};
    RayContainment r;
    const std::vector<RayHit> hits = tracer.all(ray);
    r.inside = !hits.empty() && !hits.front().front;
    for (const RayHit& h : hits) r.winding += h.front ? -1 : 1;
    return r;
}

}  // namespace solidkit
