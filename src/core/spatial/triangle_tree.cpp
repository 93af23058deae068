// The tree's construction and the non-template part of its pair walk.
#include "core/spatial/triangle_tree.h"

namespace solidkit {

TriangleTree::TriangleTree(std::span<const Aabb> boxes, const BvhOptions& options) : bvh_(buildBvh(boxes, options)) {}

TriangleTree::TriangleTree(std::span<const Vec3> positions, std::span<const std::array<uint32_t, 3>> triangles,
                           const BvhOptions& options)
    : spatial_(options.spatial_splits) {
    if (options.spatial_splits) {
        bvh_ = buildSpatialBvh(positions, triangles, options);
        return;
    }
    bvh_ = buildBvh(positions, triangles, options);
}

bool TriangleTree::expandPair(const TriangleTree& ta, const TriangleTree& tb, bool self, NodePair p, std::vector<NodePair>& out) {
    const std::vector<BvhNode>& na = ta.bvh_.nodes;
    const std::vector<BvhNode>& nb = tb.bvh_.nodes;
    const BvhNode& a = na[p.a];
    const BvhNode& b = nb[p.b];
    if (self && p.a == p.b) {
        if (a.leaf()) return false;
        out.push_back({a.start, a.start});
        out.push_back({a.start + 1, a.start + 1});
        if (meet(na[a.start], na[a.start + 1])) out.push_back({a.start, a.start + 1});
        return true;
    }
    if (a.leaf() && b.leaf()) return false;
    // Split the inner node with the larger box (a when b is a leaf).
    const bool split_a = b.leaf() || (!a.leaf() && volume(a) >= volume(b));
    const BvhNode& s = split_a ? a : b;
    for (uint32_t c = s.start; c < s.start + 2; ++c) {
        const NodePair q = split_a ? NodePair{c, p.b} : NodePair{p.a, c};
        if (meet(na[q.a], nb[q.b])) out.push_back(q);
    }
    return true;
}

// Level by level from the root until there are about `want` pending pairs
// (fewer when the tree runs out).
std::vector<TriangleTree::NodePair> TriangleTree::selfPairTasks(size_t want) const {
    if (empty()) return {};
    std::vector<NodePair> ready, frontier{{0, 0}}, next, children;
    while (!frontier.empty() && ready.size() + frontier.size() < want) {
        next.clear();
        for (const NodePair p : frontier) {
            children.clear();
            if (expandPair(*this, *this, true, p, children)) {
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

}  // namespace solidkit
