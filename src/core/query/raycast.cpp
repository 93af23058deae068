// BVH traversal (nearest child first, the interval shrinking as hits are found)
// and the watertight ray-triangle test in double precision.
#include "core/query/raycast.h"

#include "core/base/small_stack.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace solidkit {
namespace {

// The per-ray part of Woop et al.'s test: the dominant axis kz, the other two
// (swapped when the direction points down kz, to keep the winding), the shear.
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

bool lexLess2(double ax, double ay, double bx, double by) { return ax < bx || (ax == bx && ay < by); }

struct Candidate {
    double t, u, v;
    bool positive;  // det > 0: the sheared triangle is clockwise
};

// The watertight test. Edge functions: U for the edge b -> c, V for c -> a,
// W for a -> b, each computed from its two sheared endpoints only. An exactly
// zero edge function is kept only by the triangle that owns the edge under the
// infinitesimal shift (-η, ε); see raycast.h.
inline bool intersect(const Sheared& s, Vec3 o, Vec3 a, Vec3 b, Vec3 c, double t_min, double t_max, Candidate& out) {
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

// Four floats side by side: SSE where the target has it, plain arrays elsewhere
// (the same arithmetic, one lane at a time). max/min return their second
// argument when either is NaN, as MAXPS and MINPS do; the slab test relies on it.
#if defined(__SSE2__)
struct F4 {
    __m128 v;
    static F4 load(const float* p) { return {_mm_load_ps(p)}; }
    static F4 splat(float x) { return {_mm_set1_ps(x)}; }
    friend F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
    friend F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
    friend F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
    friend F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
    friend F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
    friend F4 abs(F4 a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
    // Bit k set where a[k] <= b[k].
    friend unsigned lessEqual(F4 a, F4 b) { return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(a.v, b.v))); }
    void store(float* p) const { _mm_storeu_ps(p, v); }
};
#else
struct F4 {
    float v[4];
    static F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static F4 splat(float x) { return {{x, x, x, x}}; }
    template <class Op>
    friend F4 lanes(F4 a, F4 b, Op op) {
        return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
    }
    friend F4 operator+(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x + y; }); }
    friend F4 operator-(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x - y; }); }
    friend F4 operator*(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x * y; }); }
    friend F4 max(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x > y ? x : y; }); }
    friend F4 min(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x < y ? x : y; }); }
    friend F4 abs(F4 a) { return {{std::fabs(a.v[0]), std::fabs(a.v[1]), std::fabs(a.v[2]), std::fabs(a.v[3])}}; }
    friend unsigned lessEqual(F4 a, F4 b) {
        unsigned m = 0;
        for (int k = 0; k < 4; ++k) m |= unsigned(a.v[k] <= b.v[k]) << k;
        return m;
    }
    void store(float* p) const { std::copy(v, v + 4, p); }
};
#endif

float roundDown(double x) {
    float f = static_cast<float>(x);
    return f > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float roundUp(double x) {
    float f = static_cast<float>(x);
    return f < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

// The ray as the float box test sees it, with what makes that test
// conservative: it may enter a box the exact ray misses, never the reverse.
//
// - Scale: t is measured along d·2^s, with s chosen so that the largest
//   component is in [1, 2). Scaling by a power of two is exact, so t_s = t·2^-s
//   exactly, and 1/d_s is finite and at least 1/2 on that axis.
// - The slab parameters (plane - o_f)·(1/d_s)_f are computed in float: the
//   origin rounded to float (o_f), the inverse rounded. Each computed value x
//   is within kRelative·|x| + margin of the exact one, where margin covers
//   moving the origin: max over axes of |o - o_f| / |d_s|. Where d_s is exactly
//   zero no margin is needed: rounding to nearest is monotone and the box planes
//   are floats, so o_f is inside a slab whenever o is. x ↦ x ± (c|x| + m) is
//   monotone, so widening the three-slab maximum and minimum is the same as
//   widening each slab.
// - An axis with 0 < |d_s| < 2^-100 is left out of the test (its slabs are
//   NaN, which never narrows the interval): its inverse would not fit in float.
struct BoxRay {
    static constexpr float kRelative = 0x1p-20f;  // 3 roundings are ~2^-22.4; generous
    float origin[3] = {0, 0, 0}, inverse[3] = {1, 1, 1};
    bool negative[3] = {false, false, false};
    float margin = 0;
    double scale = 1;  // t_s = t · scale

    BoxRay() = default;
    explicit BoxRay(const Ray& ray) {
        const Vec3 d = ray.direction;
        const double largest = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
        int e = 0;
        std::frexp(largest, &e);  // largest = m·2^e, m in [1/2, 1)
        const double to_scaled = std::ldexp(1.0, 1 - e);
        scale = std::ldexp(1.0, e - 1);
        double m = 0;
        for (int a = 0; a < 3; ++a) {
            const double ds = d[a] * to_scaled;
            const double inv = 1.0 / ds;
            const bool usable = ds == 0 || std::fabs(ds) >= 0x1p-100;
            inverse[a] = usable ? static_cast<float>(inv) : std::numeric_limits<float>::quiet_NaN();
            negative[a] = std::signbit(inv);
            origin[a] = static_cast<float>(ray.origin[a]);
            if (ds != 0 && usable) m = std::max(m, std::fabs(ray.origin[a] - double(origin[a])) * std::fabs(inv));
        }
        margin = roundUp(m * (1 + 0x1p-40));
        if (!std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
            margin = std::numeric_limits<float>::infinity();  // beyond float: every box is entered
    }
    float lower(double t) const { return roundDown(t * scale); }
    float upper(double t) const { return roundUp(t * scale); }
};


// How many rays RayTracer::run walks interleaved: enough to cover a memory
// read's latency with the others' work, few enough that their state stays in L1.
constexpr int kLanes = 8;

// A node or leaf still to visit, and the scaled parameter where the ray enters it.
struct Pending {
    int32_t child;   // as Node::child
    uint32_t count;  // a leaf's triangles
    float t;
};

}  // namespace

RayTracer::RayTracer(std::span<const Vec3> positions, std::span<const Triangle> triangles, const BvhOptions& options)
    : triangle_count_(triangles.size()) {
    if (options.spatial_splits) {
        bvh_ = buildSpatialBvh(positions, triangles, options);
    } else {
        std::vector<Aabb> boxes(triangles.size());
        for (size_t t = 0; t < triangles.size(); ++t)
            for (uint32_t v : triangles[t]) boxes[t].grow(positions[v]);
        bvh_ = buildBvh(boxes, options);
    }
    spatial_ = options.spatial_splits;
    for (const Triangle& tr : triangles)
        for (uint32_t v : tr)
            for (int a = 0; a < 3; ++a) float_corners_ = float_corners_ && double(static_cast<float>(positions[v][a])) == positions[v][a];
    // Leaves index these arrays directly: entry i is triangle bvh_.order[i].
    if (float_corners_) {
        float_tri_.reserve(bvh_.order.size());
        for (uint32_t t : bvh_.order) {
            FloatCorners& c = float_tri_.emplace_back();
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a) c.p[3 * k + a] = static_cast<float>(positions[triangles[t][k]][a]);
            c.index = t;
        }
    } else {
        double_tri_.reserve(bvh_.order.size());
        for (uint32_t t : bvh_.order) {
            const Triangle& tr = triangles[t];
            double_tri_.push_back({positions[tr[0]], positions[tr[1]], positions[tr[2]], t});
        }
    }
    collapse();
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

void RayTracer::collapse() {
    if (bvh_.nodes.empty()) return;
    const std::vector<BvhNode>& binary = bvh_.nodes;
    struct Task {
        uint32_t binary, parent;
        int slot;
    };
    std::vector<Task> tasks;
    auto newNode = [&] {
        Node& w = nodes_.emplace_back();
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < kWide; ++k) {
                w.lo[a][k] = std::numeric_limits<float>::infinity();
                w.hi[a][k] = -std::numeric_limits<float>::infinity();
            }
        std::fill(std::begin(w.child), std::end(w.child), 0);
        std::fill(std::begin(w.count), std::end(w.count), 0);
        w.valid = 0;
        return static_cast<uint32_t>(nodes_.size() - 1);
    };
    auto setBox = [&](uint32_t id, int k, const BvhNode& b) {
        for (int a = 0; a < 3; ++a) nodes_[id].lo[a][k] = b.lo[a], nodes_[id].hi[a][k] = b.hi[a];
        nodes_[id].valid |= 1u << k;
    };
    // Slot k of node id as the leaf of triangles [start, start + count), box b.
    // A leaf too long for its 16-bit count (many triangles with one centroid)
    // becomes a node of slices, each with the whole leaf's box.
    auto setLeaf = [&](auto& self, uint32_t id, int k, uint32_t start, uint32_t count, const BvhNode& b) -> void {
        if (count <= UINT16_MAX) {
            nodes_[id].child[k] = ~static_cast<int32_t>(start);
            nodes_[id].count[k] = static_cast<uint16_t>(count);
            return;
        }
        const uint32_t sub = newNode();
        nodes_[id].child[k] = static_cast<int32_t>(sub);
        const uint32_t slice = (count + kWide - 1) / kWide;
        for (int j = 0; j < kWide && static_cast<uint32_t>(j) * slice < count; ++j) {
            setBox(sub, j, b);
            self(self, sub, j, start + j * slice, std::min(slice, count - j * slice), b);
        }
    };
    // The node for binary inner node b: its two children, then repeatedly the
    // inner child of largest surface area replaced by its two, up to kWide.
    auto makeWide = [&](uint32_t b, uint32_t id) {
        uint32_t kids[kWide] = {binary[b].start, binary[b].start + 1};
        int n = 2;
        while (n < kWide) {
            int best = -1;
            double best_area = -1;
            for (int k = 0; k < n; ++k) {
                if (binary[kids[k]].leaf()) continue;
                const Vec3 e = binary[kids[k]].box().extent();
                const double area = e.x * e.y + e.y * e.z + e.z * e.x;
                if (area > best_area) best_area = area, best = k;
            }
            if (best < 0) break;
            const uint32_t inner = kids[best];
            kids[best] = binary[inner].start;
            kids[n++] = binary[inner].start + 1;
        }
        for (int k = 0; k < n; ++k) {
            const BvhNode& kid = binary[kids[k]];
            setBox(id, k, kid);
            if (kid.leaf()) {
                setLeaf(setLeaf, id, k, kid.start, kid.count, kid);
            } else {
                tasks.push_back({kids[k], id, k});
            }
        }
    };
    const uint32_t root = newNode();  // the root is always a node: a lone leaf is its only child
    if (binary[0].leaf()) {
        setBox(root, 0, binary[0]);
        setLeaf(setLeaf, root, 0, binary[0].start, binary[0].count, binary[0]);
    } else {
        makeWide(0, root);
    }
    while (!tasks.empty()) {
        const Task t = tasks.back();
        tasks.pop_back();
        const uint32_t id = newNode();
        nodes_[t.parent].child[t.slot] = static_cast<int32_t>(id);
        makeWide(t.binary, id);
    }
}

// One ray's walk down the tree, resumable a node at a time: `current` is the
// node or leaf to visit next (already found to be entered), `stack` the rest.
struct RayTracer::Walk {
    BoxRay box;
    int near[3] = {0, 0, 0}, far[3] = {0, 0, 0};  // offsets of the near and far planes' rows in Node::lo
    double t_max = 0;                              // shrinks as hits are found (closest)
    double t_max_seen = 0;                         // the t_max that t_hi was rounded from
    float t_lo = 0, t_hi = 0;                      // [t_min, t_max] scaled, rounded outward
    Pending current{};
    SmallStack<Pending, 64> stack;

    // Starts a walk at the root; false when [t_min, t_max] is empty.
    bool begin(const Ray& ray) {
        box = BoxRay(ray);
        constexpr int W = kWide;
        for (int a = 0; a < 3; ++a) {
            near[a] = box.negative[a] ? (3 + a) * W : a * W;
            far[a] = box.negative[a] ? a * W : (3 + a) * W;
        }
        t_max = t_max_seen = ray.t_max;
        t_lo = box.lower(ray.t_min);
        t_hi = box.upper(ray.t_max);
        current = {0, 0, t_lo};
        stack.clear();
        return t_lo <= t_hi;
    }
    void refresh() {
        if (t_max != t_max_seen) t_max_seen = t_max, t_hi = box.upper(t_max);
    }
};

void RayTracer::prefetch(const Walk& walk) const {
    const char* p;
    size_t bytes;
    if (walk.current.child >= 0) {
        p = reinterpret_cast<const char*>(&nodes_[static_cast<size_t>(walk.current.child)]);
        bytes = sizeof(Node);
    } else {
        const auto start = static_cast<size_t>(~walk.current.child);
        p = float_corners_ ? reinterpret_cast<const char*>(&float_tri_[start]) : reinterpret_cast<const char*>(&double_tri_[start]);
        bytes = walk.current.count * (float_corners_ ? sizeof(FloatCorners) : sizeof(DoubleCorners));
    }
    for (size_t k = 0; k < bytes; k += 64) __builtin_prefetch(p + k);
    __builtin_prefetch(p + bytes - 1);
}

// Visits walk.current: a leaf's triangles go to query.visit(lane, i, t_max),
// which returns false to end the walk; a node's children that the ray enters
// are queued, nearest first. Then picks the next current and prefetches it.
// Returns false when the walk is over.
template <class Query>
bool RayTracer::step(Walk& walk, Query& query, int lane) const {
    constexpr int W = kWide;
    if (walk.current.child < 0) {
        const auto start = static_cast<uint32_t>(~walk.current.child);
        for (uint32_t i = start; i < start + walk.current.count; ++i)
            if (!query.visit(lane, i, walk.t_max)) return false;
        walk.refresh();
    } else {
        const Node& w = nodes_[static_cast<size_t>(walk.current.child)];
        const BoxRay& r = walk.box;
        const F4 ox = F4::splat(r.origin[0]), oy = F4::splat(r.origin[1]), oz = F4::splat(r.origin[2]);
        const F4 ix = F4::splat(r.inverse[0]), iy = F4::splat(r.inverse[1]), iz = F4::splat(r.inverse[2]);
        const F4 relative = F4::splat(BoxRay::kRelative), margin = F4::splat(r.margin);
        const F4 lo = F4::splat(walk.t_lo), hi = F4::splat(walk.t_hi);
        const F4 minus_inf = F4::splat(-std::numeric_limits<float>::infinity());
        const F4 plus_inf = F4::splat(std::numeric_limits<float>::infinity());
        alignas(16) float near[W];
        unsigned mask = 0;
        for (int h = 0; h < W; h += 4) {
            const float* planes = &w.lo[0][0] + h;
            // NaN slabs (0 · inf: the origin in the plane of a slab the ray is
            // parallel to) come first in max/min and so are ignored.
            F4 t0 = max(ix * (F4::load(planes + walk.near[0]) - ox), minus_inf);
            t0 = max(iy * (F4::load(planes + walk.near[1]) - oy), t0);
            t0 = max(iz * (F4::load(planes + walk.near[2]) - oz), t0);
            F4 t1 = min(ix * (F4::load(planes + walk.far[0]) - ox), plus_inf);
            t1 = min(iy * (F4::load(planes + walk.far[1]) - oy), t1);
            t1 = min(iz * (F4::load(planes + walk.far[2]) - oz), t1);
            t0 = max(t0 - (abs(t0) * relative + margin), lo);
            t1 = min(t1 + (abs(t1) * relative + margin), hi);
            mask |= lessEqual(t0, t1) << h;
            t0.store(near + h);
        }
        mask &= w.valid;
        if (mask != 0) {
            // The children entered, nearest first (insertion sort).
            int order[W], hits = 0;
            for (; mask != 0; mask &= mask - 1) {
                const int k = std::countr_zero(mask);
                int j = hits++;
                while (j > 0 && near[order[j - 1]] > near[k]) order[j] = order[j - 1], --j;
                order[j] = k;
            }
            for (int j = hits - 1; j > 0; --j) {
                const int k = order[j];
                walk.stack.push({w.child[k], w.count[k], near[k]});
            }
            const int k = order[0];
            walk.current = {w.child[k], w.count[k], near[k]};
            prefetch(walk);
            return true;
        }
    }
    // Entries the shrunken interval no longer reaches are dropped unvisited.
    do {
        if (!walk.stack.pop(walk.current)) return false;
    } while (!(walk.current.t <= walk.t_hi));
    prefetch(walk);
    return true;
}

// Runs query over rays, up to Lanes walks at a time, round robin: a step of
// one walk, then of the next, so that each walk's prefetched node has arrived
// by its next turn. query.start(lane, i) and query.finish(lane, i) bracket
// ray i's walk on a lane.
template <int Lanes, class Query>
void RayTracer::run(std::span<const Ray> rays, Query& query) const {
    static_assert(Lanes <= kLanes);
    Walk walks[Lanes];
    size_t ray_of[Lanes] = {};
    bool busy[Lanes] = {};
    size_t next = 0;
    // Gives the lane the next ray that enters the tree; false when none is left.
    auto begin = [&](int lane) {
        while (next < rays.size()) {
            const size_t i = next++;
            query.start(lane, i);
            if (!nodes_.empty() && walks[lane].begin(rays[i])) {
                ray_of[lane] = i;
                prefetch(walks[lane]);
                return true;
            }
            query.finish(lane, i);
        }
        return false;
    };
    int active = 0;
    for (int lane = 0; lane < Lanes; ++lane) active += busy[lane] = begin(lane);
    while (active > 0) {
        for (int lane = 0; lane < Lanes; ++lane) {
            if (!busy[lane] || step(walks[lane], query, lane)) continue;
            query.finish(lane, ray_of[lane]);
            if (!(busy[lane] = begin(lane))) --active;
        }
    }
}

// What every query keeps for each lane: its ray and the ray's shear, and the
// watertight test of a triangle against it.
struct RayTracer::Lanes {
    const RayTracer& tracer;
    std::span<const Ray> rays;
    const Ray* ray[kLanes] = {};
    Sheared shear[kLanes] = {};

    void begin(int lane, size_t i) {
        ray[lane] = &rays[i];
        shear[lane] = Sheared(rays[i].direction);
    }
    // Whether the lane's ray hits triangle i (its corners into a, b, c) with t in [t_min, t_max].
    bool hit(int lane, uint32_t i, double t_max, Candidate& out, Vec3& a, Vec3& b, Vec3& c) const {
        tracer.corners(i, a, b, c);
        return intersect(shear[lane], ray[lane]->origin, a, b, c, ray[lane]->t_min, t_max, out);
    }
};

void RayTracer::closest(std::span<const Ray> rays, std::span<std::optional<RayHit>> out) const {
    struct Query : Lanes {
        std::span<std::optional<RayHit>> out;
        Candidate best[kLanes] = {};
        uint32_t best_i[kLanes] = {};

        void start(int lane, size_t i) {
            begin(lane, i);
            best_i[lane] = UINT32_MAX;
        }
        bool visit(int lane, uint32_t i, double& t_max) {
            Vec3 a, b, c;
            Candidate h;
            if (hit(lane, i, t_max, h, a, b, c) &&
                (best_i[lane] == UINT32_MAX || h.t < best[lane].t ||
                 (h.t == best[lane].t && tracer.inputIndex(i) < tracer.inputIndex(best_i[lane])))) {
                best[lane] = h, best_i[lane] = i, t_max = h.t;
            }
            return true;
        }
        void finish(int lane, size_t i) {
            if (best_i[lane] == UINT32_MAX) {
                out[i] = std::nullopt;
                return;
            }
            Vec3 a, b, c;
            tracer.corners(best_i[lane], a, b, c);
            out[i] = makeHit(best[lane], tracer.inputIndex(best_i[lane]), a, b, c, rays[i].direction);
        }
    } query{{*this, rays}, out};
    rays.size() == 1 ? run<1>(rays, query) : run<kLanes>(rays, query);
}

void RayTracer::any(std::span<const Ray> rays, std::span<uint8_t> out) const {
    struct Query : Lanes {
        std::span<uint8_t> out;
        bool found[kLanes] = {};

        void start(int lane, size_t i) {
            begin(lane, i);
            found[lane] = false;
        }
        bool visit(int lane, uint32_t i, double& t_max) {
            Vec3 a, b, c;
            Candidate h;
            found[lane] = hit(lane, i, t_max, h, a, b, c);
            return !found[lane];
        }
        void finish(int lane, size_t i) { out[i] = found[lane]; }
    } query{{*this, rays}, out};
    rays.size() == 1 ? run<1>(rays, query) : run<kLanes>(rays, query);
}

void RayTracer::all(std::span<const Ray> rays, std::span<std::vector<RayHit>> out) const {
    struct Query : Lanes {
        std::span<std::vector<RayHit>> out;
        size_t slot[kLanes] = {};

        void start(int lane, size_t i) {
            begin(lane, i);
            slot[lane] = i;
            out[i].clear();
        }
        bool visit(int lane, uint32_t i, double& t_max) {
            Vec3 a, b, c;
            Candidate h;
            if (hit(lane, i, t_max, h, a, b, c)) out[slot[lane]].push_back(makeHit(h, tracer.inputIndex(i), a, b, c, ray[lane]->direction));
            return true;
        }
        void finish(int, size_t i) {
            std::vector<RayHit>& hits = out[i];
            std::sort(hits.begin(), hits.end(), [](const RayHit& p, const RayHit& q) {
                return p.t != q.t ? p.t < q.t : p.triangle < q.triangle;
            });
            // With spatial splits a triangle sits in every leaf a piece of it is in: once each.
            if (tracer.spatial_)
                hits.erase(std::unique(hits.begin(), hits.end(),
                                       [](const RayHit& p, const RayHit& q) { return p.triangle == q.triangle; }),
                           hits.end());
        }
    } query{{*this, rays}, out};
    rays.size() == 1 ? run<1>(rays, query) : run<kLanes>(rays, query);
}

void RayTracer::count(std::span<const Ray> rays, std::span<uint32_t> out) const {
    if (spatial_) {  // pieces of one triangle in several leaves count once: through all()
        std::vector<RayHit> hits;
        for (size_t i = 0; i < rays.size(); ++i) {
            all(std::span(&rays[i], 1), std::span(&hits, 1));
            out[i] = static_cast<uint32_t>(hits.size());
        }
        return;
    }
    struct Query : Lanes {
        std::span<uint32_t> out;
        uint32_t n[kLanes] = {};

        void start(int lane, size_t i) {
            begin(lane, i);
            n[lane] = 0;
        }
        bool visit(int lane, uint32_t i, double& t_max) {
            Vec3 a, b, c;
            Candidate h;
            n[lane] += hit(lane, i, t_max, h, a, b, c);
            return true;
        }
        void finish(int lane, size_t i) { out[i] = n[lane]; }
    } query{{*this, rays}, out};
    rays.size() == 1 ? run<1>(rays, query) : run<kLanes>(rays, query);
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
