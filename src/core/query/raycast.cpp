// The ray queries: the triangle tree's ray walks with the watertight test.
#include "core/query/raycast.h"

#include "core/query/watertight.h"

#include <algorithm>

namespace solidkit {
namespace {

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

constexpr int kLanes = WideTree::kLanes;

}  // namespace

// Each lane's ray and its shear, and the watertight test of a slot's triangle
// against it. The corner arrays are held directly: the tree's walk copies the
// test into its own state, one load away from the triangles.
struct RayTracer::Test {
    using Hit = Candidate;
    const FloatCorners* float_tri = nullptr;    // when the corners are floats
    const DoubleCorners* double_tri = nullptr;  // otherwise
    const Ray* ray[kLanes] = {};
    Sheared shear[kLanes] = {};

    explicit Test(const RayTracer& tracer)
        : float_tri(tracer.float_corners_ ? tracer.float_tri_.data() : nullptr),
          double_tri(tracer.float_corners_ ? nullptr : tracer.double_tri_.data()) {}

    void begin(int lane, const Ray& r) {
        ray[lane] = &r;
        shear[lane] = Sheared(r.direction);
    }
    bool operator()(int lane, uint32_t slot, double t_max, Candidate& out) const {
        Vec3 a, b, c;
        if (float_tri) {
            const float* p = float_tri[slot].p;
            a = {p[0], p[1], p[2]}, b = {p[3], p[4], p[5]}, c = {p[6], p[7], p[8]};
        } else {
            const DoubleCorners& d = double_tri[slot];
            a = d.a, b = d.b, c = d.c;
        }
        return intersectWatertight(shear[lane], ray[lane]->origin, a, b, c, ray[lane]->t_min, t_max, out);
    }
    void prefetchLeaf(uint32_t start, uint32_t count) const {
        const char* p = float_tri ? reinterpret_cast<const char*>(float_tri + start) : reinterpret_cast<const char*>(double_tri + start);
        const size_t bytes = count * (float_tri ? sizeof(FloatCorners) : sizeof(DoubleCorners));
        for (size_t k = 0; k < bytes; k += 64) __builtin_prefetch(p + k);
        __builtin_prefetch(p + bytes - 1);
    }
};

RayTracer::RayTracer(std::span<const Vec3> positions, std::span<const Triangle> triangles, const BvhOptions& options)
    : triangle_count_(triangles.size()), tree_(positions, triangles, options) {
    float_corners_ = cornersAreFloats(positions, triangles);
    // The wide tree first, and the binary one freed before the corners are
    // laid out: the three are never held at once.
    binary_nodes_ = tree_.nodeCount();
    tree_.collapseForRaysOnly();
    // Leaves index these arrays directly: entry i is triangle tree_.primitive(i).
    const std::vector<uint32_t>& order = tree_.bvh().order;
    if (float_corners_) {
        float_tri_.reserve(order.size());
        for (uint32_t t : order) {
            FloatCorners& c = float_tri_.emplace_back();
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) c.p[3 * k + a] = static_cast<float>(positions[triangles[t][k]][a]);
            c.index = t;
        }
    } else {
        double_tri_.reserve(order.size());
        for (uint32_t t : order) {
            const Triangle& tr = triangles[t];
            double_tri_.push_back({positions[tr[0]], positions[tr[1]], positions[tr[2]], t});
        }
    }
}

void RayTracer::corners(uint32_t i, Vec3& a, Vec3& b, Vec3& c) const {
    if (float_corners_) {
        const float* p = float_tri_[i].p;
        a = {p[0], p[1], p[2]}, b = {p[3], p[4], p[5]}, c = {p[6], p[7], p[8]};
    } else {
        const DoubleCorners& d = double_tri_[i];
        a = d.a, b = d.b, c = d.c;
    }
}

void RayTracer::closest(std::span<const Ray> rays, std::span<std::optional<RayHit>> out) const {
    const Test test(*this);
    tree_.closestHits(rays, test, [&](size_t i, uint32_t slot, const Candidate& best) {
        if (slot == TriangleTree::kNoSlot) {
            out[i] = std::nullopt;
            return;
        }
        Vec3 a, b, c;
        corners(slot, a, b, c);
        out[i] = makeHit(best, inputIndex(slot), a, b, c, rays[i].direction);
    });
}

void RayTracer::any(std::span<const Ray> rays, std::span<uint8_t> out) const {
    const Test test(*this);
    tree_.anyHits(rays, test, [&](size_t i, bool found) { out[i] = found; });
}

void RayTracer::all(std::span<const Ray> rays, std::span<std::vector<RayHit>> out) const {
    for (size_t i = 0; i < rays.size(); ++i) out[i].clear();
    const Test test(*this);
    tree_.allHits(
        rays, test,
        [&](size_t i, uint32_t slot, const Candidate& h) {
            Vec3 a, b, c;
            corners(slot, a, b, c);
            out[i].push_back(makeHit(h, inputIndex(slot), a, b, c, rays[i].direction));
        },
        [&](size_t i) {
            std::vector<RayHit>& hits = out[i];
            std::sort(hits.begin(), hits.end(), [](const RayHit& p, const RayHit& q) {
                return p.t != q.t ? p.t < q.t : p.triangle < q.triangle;
            });
            // With spatial splits a triangle sits in every leaf a piece of it is in: once each.
            if (tree_.duplicates())
                hits.erase(std::unique(hits.begin(), hits.end(),
                                       [](const RayHit& p, const RayHit& q) { return p.triangle == q.triangle; }),
                           hits.end());
        });
}

void RayTracer::count(std::span<const Ray> rays, std::span<uint32_t> out) const {
    if (tree_.duplicates()) {  // pieces of one triangle in several leaves count once: through all()
        std::vector<RayHit> hits;
        for (size_t i = 0; i < rays.size(); ++i) {
            all(std::span(&rays[i], 1), std::span(&hits, 1));
            out[i] = static_cast<uint32_t>(hits.size());
        }
        return;
    }
    for (size_t i = 0; i < rays.size(); ++i) out[i] = 0;
    const Test test(*this);
    tree_.allHits(
        rays, test, [&](size_t i, uint32_t, const Candidate&) { ++out[i]; }, [](size_t) {});
}

std::optional<RayHit> RayTracer::closest(const Ray& ray) const {
    std::optional<RayHit> hit;
    closest(std::span(&ray, 1), std::span(&hit, 1));
    return hit;
}

bool RayTracer::any(const Ray& ray) const {
    uint8_t hit = 0;
    any(std::span(&ray, 1), std::span(&hit, 1));
    return hit != 0;
}

std::vector<RayHit> RayTracer::all(const Ray& ray) const {
    std::vector<RayHit> hits;
    all(std::span(&ray, 1), std::span(&hits, 1));
    return hits;
}

size_t RayTracer::count(const Ray& ray) const {
    uint32_t n = 0;
    count(std::span(&ray, 1), std::span(&n, 1));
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
