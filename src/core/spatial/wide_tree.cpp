// The collapse of a binary tree into the eight-wide one.
#include "core/spatial/wide_tree.h"

#include <algorithm>
#include <cassert>
#include <iterator>

namespace solidkit {

WideTree::WideTree(const Bvh& bvh) {
    if (bvh.nodes.empty()) return;
    const std::vector<BvhNode>& binary = bvh.nodes;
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
    // Slot k of node id as the leaf of slots [start, start + count), box b.
    // A leaf too long for its 16-bit count (many primitives with one centroid)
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
    // The children of the node for binary inner node b: its two, then
    // repeatedly the inner child of largest surface area replaced by its two,
    // up to kWide. Returns how many.
    auto wideChildren = [&](uint32_t b, uint32_t (&kids)[kWide]) {
        kids[0] = binary[b].start, kids[1] = binary[b].start + 1;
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
        return n;
    };
    auto makeWide = [&](uint32_t b, uint32_t id) {
        uint32_t kids[kWide];
        const int n = wideChildren(b, kids);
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
    // The nodes, counted first by the same choices: the array is allocated
    // once, at its size (growing it by doubling held the old and the new
    // array at once, a third more than the whole tree at its peak).
    size_t planned = 1;
    {
        auto sliceNodes = [&](auto& self, uint32_t count) -> size_t {  // setLeaf's nodes for a leaf of `count`
            if (count <= UINT16_MAX) return 0;
            const uint32_t slice = (count + kWide - 1) / kWide;
            size_t more = 1;
            for (uint32_t j = 0; j < static_cast<uint32_t>(kWide) && j * slice < count; ++j)
                more += self(self, std::min(slice, count - j * slice));
            return more;
        };
        size_t& count = planned;
        std::vector<uint32_t> inner;
        if (binary[0].leaf()) {
            count += sliceNodes(sliceNodes, binary[0].count);
        } else {
            inner.push_back(0);
        }
        while (!inner.empty()) {
            const uint32_t b = inner.back();
            inner.pop_back();
            uint32_t kids[kWide];
            const int n = wideChildren(b, kids);
            for (int k = 0; k < n; ++k) {
                if (binary[kids[k]].leaf()) {
                    count += sliceNodes(sliceNodes, binary[kids[k]].count);
                } else {
                    inner.push_back(kids[k]);
                    ++count;
                }
            }
        }
        nodes_.reserve(count);
    }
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
    assert(nodes_.size() == planned);
}

}  // namespace solidkit
