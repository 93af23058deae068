// Self-intersections: a BVH over the triangles' boxes is walked against
// itself for pairs of overlapping boxes (each pair of subtrees once), and every
// candidate pair whose own boxes overlap goes to the exact test
// (trianglesIntersect, intersect.h) on the welded corners. The top of the walk
// is expanded into independent tasks that run in parallel; the pairs found are
// sorted, so the result does not depend on the thread count.
#include <algorithm>

#include "core/spatial/bvh.h"
#include "core/exact/intersect.h"
#include "core/base/parallel.h"
#include "core/exact/predicates.h"
#include "core/check/solid_check.h"

namespace solidkit {
namespace {

bool overlap(const BvhNode& a, const BvhNode& b) {
    for (int k = 0; k < 3; ++k)
        if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
    return true;
}

bool overlap(const Aabb& a, const Aabb& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
           b.lo.z <= a.hi.z;
}

// Exactly collinear corners: every axis-aligned projection is a segment.
bool collinear(Vec3 a, Vec3 b, Vec3 c) {
    return orient2d(a.x, a.y, b.x, b.y, c.x, c.y) == 0 && orient2d(a.y, a.z, b.y, b.z, c.y, c.z) == 0 &&
           orient2d(a.z, a.x, b.z, b.x, c.z, c.x) == 0;
}

struct NodePair {
    uint32_t a, b;  // a == b: pairs within one subtree
};

class PairWalk {
public:
    PairWalk(const Mesh& mesh, const Weld& weld) {
        const size_t n = mesh.triangles.size();
        corners_.resize(n);
        ids_.resize(n);
        boxes_.resize(n);
        usable_.resize(n);
        for (size_t t = 0; t < n; ++t) {
            for (int k = 0; k < 3; ++k) {
                ids_[t][k] = weld.representative[mesh.triangles[t][k]];
                corners_[t][k] = mesh.positions[ids_[t][k]];
                boxes_[t].grow(corners_[t][k]);
            }
            const auto& v = ids_[t];
            usable_[t] = v[0] != v[1] && v[1] != v[2] && v[2] != v[0] && !collinear(corners_[t][0], corners_[t][1], corners_[t][2]);
        }
        BvhOptions options;
        options.bins = 8;  // a coarser build than for rays: pair culling needs tight boxes less
        bvh_ = buildBvh(boxes_, options);
    }

    bool empty() const { return bvh_.nodes.empty(); }

    // Splits the walk from the root into about `want` pending node pairs
    // (fewer when the tree runs out), level by level.
    std::vector<NodePair> tasks(size_t want) const {
        std::vector<NodePair> ready, frontier{{0, 0}}, next, children;
        while (!frontier.empty() && ready.size() + frontier.size() < want) {
            next.clear();
            for (const NodePair p : frontier) {
                children.clear();
                if (expand(p, children)) {
                    next.insert(next.end(), children.begin(), children.end());
                } else {
                    ready.push_back(p);
                }
            }
            frontier.swap(next);
        }
        ready.insert(ready.end(), frontier.begin(), frontier.end());
        return ready;
    }

    // Every intersecting triangle pair under `start`, (lower, higher) index.
    void walk(NodePair start, std::vector<TrianglePair>& found) const {
        std::vector<NodePair> stack{start};
        std::vector<NodePair> children;
        while (!stack.empty()) {
            const NodePair p = stack.back();
            stack.pop_back();
            children.clear();
            if (expand(p, children)) {
                stack.insert(stack.end(), children.begin(), children.end());
                continue;
            }
            leafPairs(p, found);
        }
    }

private:
    // The node pairs p stands for, or false when p is a pair of leaves (or one
    // leaf with itself). Pairs whose boxes are apart are dropped.
    bool expand(NodePair p, std::vector<NodePair>& out) const {
        const BvhNode& a = bvh_.nodes[p.a];
        const BvhNode& b = bvh_.nodes[p.b];
        if (p.a == p.b) {
            if (a.leaf()) return false;
            out.push_back({a.start, a.start});
            out.push_back({a.start + 1, a.start + 1});
            if (overlap(bvh_.nodes[a.start], bvh_.nodes[a.start + 1])) out.push_back({a.start, a.start + 1});
            return true;
        }
        if (a.leaf() && b.leaf()) return false;
        // Split the inner node with the larger box (a when b is a leaf).
        const bool split_a = b.leaf() || (!a.leaf() && volume(a) >= volume(b));
        const BvhNode& s = split_a ? a : b;
        for (uint32_t c = s.start; c < s.start + 2; ++c) {
            const NodePair q = split_a ? NodePair{c, p.b} : NodePair{p.a, c};
            if (overlap(bvh_.nodes[q.a], bvh_.nodes[q.b])) out.push_back(q);
        }
        return true;
    }

    static double volume(const BvhNode& n) {
        return (double(n.hi[0]) - n.lo[0]) * (double(n.hi[1]) - n.lo[1]) * (double(n.hi[2]) - n.lo[2]);
    }

    void leafPairs(NodePair p, std::vector<TrianglePair>& found) const {
        const BvhNode& a = bvh_.nodes[p.a];
        const BvhNode& b = bvh_.nodes[p.b];
        for (uint32_t i = a.start; i < a.start + a.count; ++i) {
            const uint32_t s = bvh_.order[i];
            for (uint32_t j = p.a == p.b ? i + 1 : b.start; j < b.start + b.count; ++j) {
                const uint32_t t = bvh_.order[j];
                if (!usable_[s] || !usable_[t] || !overlap(boxes_[s], boxes_[t])) continue;
                if (trianglesIntersect(corners_[s], ids_[s], corners_[t], ids_[t]))
                    found.push_back({std::min(s, t), std::max(s, t)});
            }
        }
    }

    Bvh bvh_;
    std::vector<std::array<Vec3, 3>> corners_;
    std::vector<std::array<uint32_t, 3>> ids_;
    std::vector<Aabb> boxes_;
    std::vector<char> usable_;
};

}  // namespace

Finding<TrianglePair> findSelfIntersections(const Mesh& mesh, const Weld& weld, size_t max_examples, int threads) {
    Finding<TrianglePair> out;
    const PairWalk walk(mesh, weld);
    if (walk.empty()) return out;
    const std::vector<NodePair> tasks = walk.tasks(64);
    std::vector<std::vector<TrianglePair>> found(tasks.size());
    parallelChunks(tasks.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) walk.walk(tasks[i], found[i]);
    });
    std::vector<TrianglePair> all;
    for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
    std::sort(all.begin(), all.end());
    out.count = all.size();
    out.examples.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(std::min(max_examples, all.size())));
    return out;
}

}  // namespace solidkit
