// The binary tree collapsed to eight children per node, and the ray walk over
// it: nearest child first, the interval shrinking as hits are found, several
// rays interleaved so that each one's next node is fetched while the others
// work.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/base/small_stack.h"
#include "core/spatial/box_ray.h"
#include "core/spatial/bvh.h"
#include "core/spatial/simd.h"

namespace solidkit {

class WideTree {
public:
    static constexpr int kWide = 8;
    // How many rays run() walks interleaved: enough to cover a memory read's
    // latency with the others' work, few enough that their state stays in L1.
    static constexpr int kLanes = 8;

    // A leaf child is named in its parent, with its slot range, so a leaf costs
    // no read of its own.
    struct alignas(64) Node {
        float lo[3][kWide], hi[3][kWide];  // per axis, per child: float boxes rounded outward
        int32_t child[kWide];              // >= 0: a node; < 0: a leaf, its slots from ~child on
        uint16_t count[kWide];             // a leaf's number of slots
        uint32_t valid;                    // bit k: slot k is used
    };

    WideTree() = default;
    // Each node absorbs its largest children's children, which cuts the nodes a
    // ray visits (and the dependent memory reads) by more than half.
    explicit WideTree(const Bvh& binary);

    bool empty() const { return nodes_.empty(); }
    const std::vector<Node>& nodes() const { return nodes_; }

    // Runs query over rays, up to Lanes walks at a time, round robin: a step of
    // one walk, then of the next, so that each walk's prefetched node has
    // arrived by its next turn. The query provides
    //   void start(int lane, size_t ray) / void finish(int lane, size_t ray):
    //     bracket ray's walk on a lane;
    //   bool visit(int lane, uint32_t slot, double& t_max): a slot of a leaf
    //     the ray enters; may lower t_max; false ends the walk;
    //   void prefetchLeaf(uint32_t start, uint32_t count): the leaf's data is
    //     needed soon.
    template <int Lanes, class Query>
    void run(std::span<const Ray> rays, Query& query) const;

private:
    // A node or leaf still to visit, and the scaled parameter where the ray enters it.
    struct Pending {
        int32_t child;   // as Node::child
        uint32_t count;  // a leaf's slots
        float t;
    };
    struct Walk;
    template <class Query>
    bool step(Walk& walk, Query& query, int lane) const;
    template <class Query>
    void prefetch(const Walk& walk, const Query& query) const;

    std::vector<Node> nodes_;  // nodes_[0] is the root
};

// One ray's walk down the tree, resumable a node at a time: `current` is the
// node or leaf to visit next (already found to be entered), `stack` the rest.
struct WideTree::Walk {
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

template <class Query>
void WideTree::prefetch(const Walk& walk, const Query& query) const {
    if (walk.current.child < 0) {
        query.prefetchLeaf(static_cast<uint32_t>(~walk.current.child), walk.current.count);
        return;
    }
    const char* p = reinterpret_cast<const char*>(&nodes_[static_cast<size_t>(walk.current.child)]);
    for (size_t k = 0; k < sizeof(Node); k += 64) __builtin_prefetch(p + k);
    __builtin_prefetch(p + sizeof(Node) - 1);
}

// Visits walk.current: a leaf's slots go to query.visit, which returns false
// to end the walk; a node's children that the ray enters are queued, nearest
// first (the one slab test of the tree, four children at a time). Then picks
// the next current and prefetches it. Returns false when the walk is over.
template <class Query>
bool WideTree::step(Walk& walk, Query& query, int lane) const {
    constexpr int W = kWide;
    if (walk.current.child < 0) {
        const auto start = static_cast<uint32_t>(~walk.current.child);
        for (uint32_t i = start; i < start + walk.current.count; ++i)
            if (!query.visit(lane, i, walk.t_max)) return false;
        walk.refresh();
    } else {
        const Node& w = nodes_[static_cast<size_t>(walk.current.child)];
        const BoxRay& r = walk.box;
        const F4 nx = F4::splat(r.origin_near[0]), ny = F4::splat(r.origin_near[1]), nz = F4::splat(r.origin_near[2]);
        const F4 fx = F4::splat(r.origin_far[0]), fy = F4::splat(r.origin_far[1]), fz = F4::splat(r.origin_far[2]);
        const F4 ix = F4::splat(r.inverse[0]), iy = F4::splat(r.inverse[1]), iz = F4::splat(r.inverse[2]);
        const F4 relative = F4::splat(BoxRay::kRelative);
        const F4 lo = F4::splat(walk.t_lo), hi = F4::splat(walk.t_hi);
        const F4 minus_inf = F4::splat(-std::numeric_limits<float>::infinity());
        const F4 plus_inf = F4::splat(std::numeric_limits<float>::infinity());
        alignas(16) float near[W];
        unsigned mask = 0;
        for (int h = 0; h < W; h += 4) {
            const float* planes = &w.lo[0][0] + h;
            // NaN slabs (0 · inf: the origin in the plane of a slab the ray is
            // parallel to) come first in max/min and so are ignored.
            F4 t0 = max(ix * (F4::load(planes + walk.near[0]) - nx), minus_inf);
            t0 = max(iy * (F4::load(planes + walk.near[1]) - ny), t0);
            t0 = max(iz * (F4::load(planes + walk.near[2]) - nz), t0);
            F4 t1 = min(ix * (F4::load(planes + walk.far[0]) - fx), plus_inf);
            t1 = min(iy * (F4::load(planes + walk.far[1]) - fy), t1);
            t1 = min(iz * (F4::load(planes + walk.far[2]) - fz), t1);
            // The widened values come second: where a ray parallel to a slab
            // is outside it (t0 = +inf or t1 = -inf) they are NaN, which max
            // and min keep and no comparison passes, a miss. First, they
            // returned lo and hi instead: an entry into every such box.
            t0 = max(lo, t0 - abs(t0) * relative);
            t1 = min(hi, t1 + abs(t1) * relative);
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
            prefetch(walk, query);
            return true;
        }
    }
    // Entries the shrunken interval no longer reaches are dropped unvisited.
    do {
        if (!walk.stack.pop(walk.current)) return false;
    } while (!(walk.current.t <= walk.t_hi));
    prefetch(walk, query);
    return true;
}

template <int Lanes, class Query>
void WideTree::run(std::span<const Ray> rays, Query& query) const {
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
                prefetch(walks[lane], query);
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

}  // namespace solidkit
