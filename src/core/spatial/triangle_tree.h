// The one tree over a mesh's triangles (or any primitives given by their
// boxes) that every query of the core walks (the talk Interaction With 3D
// Geometry, slides 14-18): rays (closest, any, every hit), the nearest
// primitive to a point, the primitives whose boxes meet a box, and the pairs of
// primitives whose boxes meet, within one tree or between two.
//
// The tree names primitives by slot: a position in bvh().order, leaf after
// leaf, so that a consumer keeps its per-primitive data in slot order and a
// leaf reads it in sequence. primitive(slot) is the input index. With spatial
// splits a primitive may sit in several slots. Per-node data (a consumer's
// summary of the primitives under a node) is kept by node index, in a vector of
// nodeCount() entries; bottomUp() visits children before their parents.
//
// The per-primitive tests are the caller's, as template functors, so that the
// traversal's inner loops inline them.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/base/small_stack.h"
#include "core/spatial/box_ray.h"
#include "core/spatial/bvh.h"
#include "core/spatial/wide_tree.h"

namespace solidkit {

class TriangleTree {
public:
    static constexpr uint32_t kNoSlot = UINT32_MAX;

    TriangleTree() = default;
    // Over primitives given by their boxes: binned SAH (buildBvh).
    explicit TriangleTree(std::span<const Aabb> boxes, const BvhOptions& options = {});
    // Over triangles (indices into positions): binned SAH, or the SBVH with
    // options.spatial_splits. Degenerate triangles are kept.
    TriangleTree(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles,
                 const BvhOptions& options = {});

    bool empty() const { return bvh_.nodes.empty(); }
    const Bvh& bvh() const { return bvh_; }
    size_t nodeCount() const { return bvh_.nodes.size(); }
    const BvhNode& node(uint32_t i) const { return bvh_.nodes[i]; }
    size_t slotCount() const { return bvh_.order.size(); }
    uint32_t primitive(uint32_t slot) const { return bvh_.order[slot]; }
    // Whether a primitive may be in several slots (the tree has spatial splits).
    bool duplicates() const { return spatial_; }

    // Every node index, each node's children before it: visit(uint32_t node).
    template <class Visit>
    void bottomUp(Visit visit) const {
        for (size_t i = bvh_.nodes.size(); i-- > 0;) visit(static_cast<uint32_t>(i));
    }

    // Depth first from the root, first child before second: visit(uint32_t node)
    // returns whether to go on into an inner node's children (a leaf's answer is
    // not used).
    template <class Visit>
    void descend(Visit visit) const;

    // ---- Rays, on the eight-wide collapse of the tree (collapseForRays()
    // first; before it no ray hits anything). Test is the per-primitive test:
    //   using Hit = ...;                             a candidate, with a double t
    //   void begin(int lane, const Ray& ray);       the lane's next ray
    //   bool operator()(int lane, uint32_t slot, double t_max, Hit& hit);
    //                                                hit with t in [ray.t_min, t_max]
    //   void prefetchLeaf(uint32_t start, uint32_t count) const;  slots soon tested
    // Several rays are walked interleaved (up to WideTree::kLanes); each answer
    // is the one a lone ray gets. Each query works on its own copy of the test
    // (the walk's state and the test's per-lane state then sit in one object,
    // a load fewer per triangle), so the test should be cheap to copy.
    void collapseForRays() { wide_ = WideTree(bvh_); }
    // For a tree that only rays will walk (RayTracer): collapseForRays(), then
    // the binary nodes freed (a third of the tree's memory). The slots and
    // primitive() stay; every other query then finds nothing (empty()).
    void collapseForRaysOnly() {
        collapseForRays();
        std::vector<BvhNode>().swap(bvh_.nodes);
    }
    // The bytes the tree holds (its arrays' capacities): the binary nodes, the
    // slot order and the eight-wide nodes.
    struct Bytes {
        size_t binary_nodes = 0, order = 0, wide_nodes = 0;
    };
    Bytes bytes() const {
        return {bvh_.nodes.capacity() * sizeof(BvhNode), bvh_.order.capacity() * sizeof(uint32_t),
                wide_.nodes().capacity() * sizeof(WideTree::Node)};
    }
    size_t wideNodeCount() const { return wide_.nodes().size(); }

    // The nearest hit of each ray (on equal t, the lowest primitive index):
    // done(size_t ray, uint32_t slot, const Hit&), slot kNoSlot for none.
    template <class Test, class Done>
    void closestHits(std::span<const Ray> rays, const Test& test, Done done) const;
    // Whether each ray hits anything: done(size_t ray, bool).
    template <class Test, class Done>
    void anyHits(std::span<const Ray> rays, const Test& test, Done done) const;
    // Every hit of each ray, in traversal order (with duplicates(), a primitive
    // once per slot it is hit in): found(size_t ray, uint32_t slot, const Hit&),
    // then done(size_t ray).
    template <class Test, class Found, class Done>
    void allHits(std::span<const Ray> rays, const Test& test, Found found, Done done) const;

    // ---- The nearest primitive to q: distance(uint32_t slot) is the squared
    // distance from q to the slot's primitive. Nodes whose boxes are farther
    // than `bound` (squared) are skipped, nearer child first; a slot at no more
    // than the best so far becomes the best.
    struct Nearest {
        double squared = std::numeric_limits<double>::infinity();
        uint32_t slot = kNoSlot;  // kNoSlot: nothing within bound
    };
    template <class Distance>
    Nearest nearest(Vec3 q, double bound, Distance distance) const;

    // ---- Whether some slot is within `bound` (squared) of q, by the same
    // squared distance: the walk stops at the first one found, nearer child
    // first. (A Hausdorff distance asks this of most points: only those with
    // nothing within the largest distance so far need their nearest.)
    template <class Distance>
    bool anyWithin(Vec3 q, double bound, Distance distance) const;

    // ---- visit(uint32_t slot) for every slot of every leaf whose box meets
    // `box` (closed boxes): a superset of the primitives whose boxes meet it.
    // (With spatial splits a leaf bounds pieces of triangles: then a superset
    // of the triangles that meet the box, not of those whose boxes do.)
    template <class Visit>
    void overlapping(const Aabb& box, Visit visit) const;

    // ---- Pairs of slots in leaves whose boxes meet: visit(uint32_t i, uint32_t j)
    // (for trees over boxes; with spatial splits, as for overlapping()).
    // Within the tree each unordered pair of distinct slots comes at most once;
    // the walk from the root can be cut into independent tasks (selfPairTasks)
    // to run in parallel.
    struct NodePair {
        uint32_t a, b;  // a == b: the pairs within one subtree
    };
    std::vector<NodePair> selfPairTasks(size_t want) const;
    template <class Visit>
    void selfPairs(NodePair start, Visit visit) const;
    template <class Visit>
    void selfPairs(Visit visit) const {
        if (!empty()) selfPairs(NodePair{0, 0}, visit);
    }
    // Between this tree and other: i a slot here, j one of other's.
    template <class Visit>
    void pairsWith(const TriangleTree& other, Visit visit) const;

private:
    static bool meet(const BvhNode& a, const BvhNode& b) {
        for (int k = 0; k < 3; ++k)
            if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
        return true;
    }
    static double volume(const BvhNode& n) {
        return (double(n.hi[0]) - n.lo[0]) * (double(n.hi[1]) - n.lo[1]) * (double(n.hi[2]) - n.lo[2]);
    }
    static double squaredDistance(const BvhNode& n, Vec3 p) {
        double s = 0;
        for (int k = 0; k < 3; ++k) {
            const double d = std::max({double(n.lo[k]) - p[k], 0.0, p[k] - double(n.hi[k])});
            s += d * d;
        }
        return s;
    }
    // The node pairs p stands for, or false when p is a pair of leaves (or, in
    // one tree, a leaf with itself). Pairs whose boxes are apart are dropped.
    static bool expandPair(const TriangleTree& ta, const TriangleTree& tb, bool self, NodePair p, std::vector<NodePair>& out);
    template <class Visit>
    static void walkPairs(const TriangleTree& ta, const TriangleTree& tb, bool self, NodePair start, Visit& visit);

    Bvh bvh_;
    bool spatial_ = false;
    WideTree wide_;
};

template <class Visit>
void TriangleTree::descend(Visit visit) const {
    if (empty()) return;
    SmallStack<uint32_t, 64> stack;
    stack.push(0);
    for (uint32_t i; stack.pop(i);) {
        const BvhNode& n = bvh_.nodes[i];
        if (visit(i) && !n.leaf()) {
            stack.push(n.start + 1);
            stack.push(n.start);
        }
    }
}

// Each ray query is the caller's test with what the query keeps per lane.
template <class Test, class Done>
void TriangleTree::closestHits(std::span<const Ray> rays, const Test& test, Done done) const {
    using Hit = typename Test::Hit;
    struct Query : Test {
        const TriangleTree& owner;
        std::span<const Ray> rays;
        Done& done;
        Hit best[WideTree::kLanes] = {};
        uint32_t best_slot[WideTree::kLanes] = {};

        void start(int lane, size_t i) {
            Test::begin(lane, rays[i]);
            best_slot[lane] = kNoSlot;
        }
        bool visit(int lane, uint32_t slot, double& t_max) {
            Hit h;
            if ((*this)(lane, slot, t_max, h) &&
                (best_slot[lane] == kNoSlot || h.t < best[lane].t ||
                 (h.t == best[lane].t && owner.primitive(slot) < owner.primitive(best_slot[lane])))) {
                best[lane] = h, best_slot[lane] = slot, t_max = h.t;
            }
            return true;
        }
        void finish(int lane, size_t i) { done(i, best_slot[lane], best[lane]); }
    } query{{test}, *this, rays, done};
    rays.size() == 1 ? wide_.run<1>(rays, query) : wide_.run<WideTree::kLanes>(rays, query);
}

template <class Test, class Done>
void TriangleTree::anyHits(std::span<const Ray> rays, const Test& test, Done done) const {
    using Hit = typename Test::Hit;
    struct Query : Test {
        std::span<const Ray> rays;
        Done& done;
        bool found[WideTree::kLanes] = {};

        void start(int lane, size_t i) {
            Test::begin(lane, rays[i]);
            found[lane] = false;
        }
        bool visit(int lane, uint32_t slot, double& t_max) {
            Hit h;
            found[lane] = (*this)(lane, slot, t_max, h);
            return !found[lane];
        }
        void finish(int lane, size_t i) { done(i, found[lane]); }
    } query{{test}, rays, done};
    rays.size() == 1 ? wide_.run<1>(rays, query) : wide_.run<WideTree::kLanes>(rays, query);
}

template <class Test, class Found, class Done>
void TriangleTree::allHits(std::span<const Ray> rays, const Test& test, Found found, Done done) const {
    using Hit = typename Test::Hit;
    struct Query : Test {
        std::span<const Ray> rays;
        Found& found;
        Done& done;
        size_t ray_of[WideTree::kLanes] = {};

        void start(int lane, size_t i) {
            Test::begin(lane, rays[i]);
            ray_of[lane] = i;
        }
        bool visit(int lane, uint32_t slot, double& t_max) {
            Hit h;
            if ((*this)(lane, slot, t_max, h)) found(ray_of[lane], slot, h);
            return true;
        }
        void finish(int, size_t i) { done(i); }
    } query{{test}, rays, found, done};
    rays.size() == 1 ? wide_.run<1>(rays, query) : wide_.run<WideTree::kLanes>(rays, query);
}

template <class Distance>
bool TriangleTree::anyWithin(Vec3 q, double bound, Distance distance) const {
    if (empty()) return false;
    SmallStack<uint32_t, 64> stack;
    if (squaredDistance(bvh_.nodes[0], q) <= bound) stack.push(0);
    for (uint32_t i; stack.pop(i);) {
        const BvhNode& n = bvh_.nodes[i];
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k)
                if (distance(k) <= bound) return true;
            continue;
        }
        const double dl = squaredDistance(bvh_.nodes[n.start], q), dr = squaredDistance(bvh_.nodes[n.start + 1], q);
        // The nearer child is popped first; a child beyond the bound is not pushed.
        const uint32_t near = dl <= dr ? n.start : n.start + 1, far = near == n.start ? n.start + 1 : n.start;
        if (std::max(dl, dr) <= bound) stack.push(far);
        if (std::min(dl, dr) <= bound) stack.push(near);
    }
    return false;
}

template <class Distance>
TriangleTree::Nearest TriangleTree::nearest(Vec3 q, double bound, Distance distance) const {
    Nearest best;
    best.squared = bound;
    if (empty()) return best;
    struct Near {  // a node and the squared distance to its box (trivial: the stack's slots stay uninitialised)
        double d;
        uint32_t node;
    };
    SmallStack<Near, 64> stack;
    stack.push({squaredDistance(bvh_.nodes[0], q), 0});
    for (Near top; stack.pop(top);) {
        if (top.d > best.squared) continue;
        const BvhNode& n = bvh_.nodes[top.node];
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                const double s = distance(k);
                if (s <= best.squared) best.squared = s, best.slot = k;
            }
            continue;
        }
        const double dl = squaredDistance(bvh_.nodes[n.start], q), dr = squaredDistance(bvh_.nodes[n.start + 1], q);
        // The nearer child is popped first.
        if (dl <= dr) {
            stack.push({dr, n.start + 1});
            stack.push({dl, n.start});
        } else {
            stack.push({dl, n.start});
            stack.push({dr, n.start + 1});
        }
    }
    return best;
}

template <class Visit>
void TriangleTree::overlapping(const Aabb& box, Visit visit) const {
    if (empty()) return;
    SmallStack<uint32_t, 64> stack;
    stack.push(0);
    for (uint32_t i; stack.pop(i);) {
        const BvhNode& n = bvh_.nodes[i];
        if (box.hi.x < n.lo[0] || box.lo.x > n.hi[0] || box.hi.y < n.lo[1] || box.lo.y > n.hi[1] || box.hi.z < n.lo[2] ||
            box.lo.z > n.hi[2])
            continue;
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) visit(k);
        } else {
            stack.push(n.start + 1);
            stack.push(n.start);
        }
    }
}

template <class Visit>
void TriangleTree::walkPairs(const TriangleTree& ta, const TriangleTree& tb, bool self, NodePair start, Visit& visit) {
    std::vector<NodePair> stack{start};
    std::vector<NodePair> children;
    while (!stack.empty()) {
        const NodePair p = stack.back();
        stack.pop_back();
        children.clear();
        if (expandPair(ta, tb, self, p, children)) {
            stack.insert(stack.end(), children.begin(), children.end());
            continue;
        }
        const BvhNode& a = ta.bvh_.nodes[p.a];
        const BvhNode& b = tb.bvh_.nodes[p.b];
        const bool same = self && p.a == p.b;
        for (uint32_t i = a.start; i < a.start + a.count; ++i)
            for (uint32_t j = same ? i + 1 : b.start; j < b.start + b.count; ++j) visit(i, j);
    }
}

template <class Visit>
void TriangleTree::selfPairs(NodePair start, Visit visit) const {
    walkPairs(*this, *this, true, start, visit);
}

template <class Visit>
void TriangleTree::pairsWith(const TriangleTree& other, Visit visit) const {
    if (empty() || other.empty() || !meet(bvh_.nodes[0], other.bvh_.nodes[0])) return;
    walkPairs(*this, other, false, NodePair{0, 0}, visit);
}

}  // namespace solidkit
