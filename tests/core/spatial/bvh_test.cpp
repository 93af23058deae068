// The tree's two builds: every primitive referenced and every box contained,
// the same tree on any number of threads, and spatial splits cheaper where long
// triangles overlap.
#include "core/spatial/bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace solidkit {
namespace {

using Triangle = std::array<uint32_t, 3>;

TEST(Bvh, EveryPrimitiveOnceAndEveryBoxContained) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-10, 10), s(0, 0.5);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<Aabb> boxes(1 + trial * 97);
        for (Aabb& b : boxes) {
            const Vec3 c{u(rng), u(rng), trial % 4 == 0 ? 0.0 : u(rng)};  // some sets are flat
            b.grow(c - Vec3{s(rng), s(rng), s(rng)});
            b.grow(c + Vec3{s(rng), s(rng), s(rng)});
        }
        if (trial == 5) std::fill(boxes.begin(), boxes.end(), boxes[0]);  // coincident centroids
        const Bvh bvh = buildBvh(boxes);
        std::vector<int> seen(boxes.size(), 0);
        for (uint32_t p : bvh.order) ++seen[p];
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; })) << trial;
        auto inside = [](const Aabb& outer, const Aabb& inner) {
            return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
                   inner.hi.x <= outer.hi.x && inner.hi.y <= outer.hi.y && inner.hi.z <= outer.hi.z;
        };
        size_t in_leaves = 0;
        for (const BvhNode& n : bvh.nodes) {
            if (n.leaf()) {
                in_leaves += n.count;
                for (uint32_t i = n.start; i < n.start + n.count; ++i) EXPECT_TRUE(inside(n.box(), boxes[bvh.order[i]]));
            } else {
                ASSERT_LT(n.start + 1, bvh.nodes.size());
                EXPECT_TRUE(inside(n.box(), bvh.nodes[n.start].box()) && inside(n.box(), bvh.nodes[n.start + 1].box()));
            }
        }
        EXPECT_EQ(in_leaves, boxes.size()) << trial;
    }
    EXPECT_TRUE(buildBvh({}).nodes.empty());
}

// Every node's box is the tightest float box around what it holds: the union
// of its primitives' double boxes rounded outward (the build keeps the boxes
// in float; rounding outward commutes with the union). The tree over a
// triangle mesh is the one over the triangles' boxes.
TEST(Bvh, NodeBoxesAreTheRoundedUnionsOfTheirPrimitives) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-3, 3), s(0, 0.1);
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;
    for (uint32_t t = 0; t < 20000; ++t) {
        const Vec3 c{u(rng) * 1e3 + 0.1, u(rng), u(rng) * 1e-3};  // unequal scales, and no exact floats
        for (int k = 0; k < 3; ++k) positions.push_back(c + Vec3{s(rng), s(rng), s(rng)});
        triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    std::vector<Aabb> boxes(triangles.size());
    for (size_t t = 0; t < triangles.size(); ++t)
        for (uint32_t v : triangles[t]) boxes[t].grow(positions[v]);
    const Bvh bvh = buildBvh(positions, triangles);
    const Bvh from_boxes = buildBvh(boxes);
    EXPECT_EQ(bvh.order, from_boxes.order);
    ASSERT_EQ(bvh.nodes.size(), from_boxes.nodes.size());
    // Bottom up: each node's double union, then its float rounding.
    std::vector<Aabb> held(bvh.nodes.size());
    for (size_t i = bvh.nodes.size(); i-- > 0;) {
        const BvhNode& n = bvh.nodes[i];
        if (n.leaf()) {
            for (uint32_t k = n.start; k < n.start + n.count; ++k) {
                held[i].grow(boxes[bvh.order[k]].lo);
                held[i].grow(boxes[bvh.order[k]].hi);
            }
        } else {
            ASSERT_GT(n.start, i);
            for (uint32_t c = n.start; c < n.start + 2; ++c) held[i].grow(held[c].lo), held[i].grow(held[c].hi);
        }
        BvhNode expected;
        expected.setBox(held[i]);
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(n.lo[k], expected.lo[k]) << "node " << i;
            EXPECT_EQ(n.hi[k], expected.hi[k]) << "node " << i;
            EXPECT_EQ(n.lo[k], from_boxes.nodes[i].lo[k]);
            EXPECT_EQ(n.hi[k], from_boxes.nodes[i].hi[k]);
        }
    }
}

// Large enough to be cut into subtrees built in parallel: the same tree on one
// thread and on three.
TEST(Bvh, SameTreeOnAnyNumberOfThreads) {
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Aabb> boxes(100000);
    for (Aabb& b : boxes) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        b.grow(c - Vec3{0.01, 0.01, 0.01});
        b.grow(c + Vec3{0.01, 0.02, 0.005});
    }
    BvhOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const Bvh a = buildBvh(boxes, one), b = buildBvh(boxes, three);
    EXPECT_EQ(a.order, b.order);
    ASSERT_EQ(a.nodes.size(), b.nodes.size());
    for (size_t i = 0; i < a.nodes.size(); ++i) {
        EXPECT_EQ(a.nodes[i].start, b.nodes[i].start);
        EXPECT_EQ(a.nodes[i].count, b.nodes[i].count);
        EXPECT_EQ(a.nodes[i].box().lo, b.nodes[i].box().lo);
        EXPECT_EQ(a.nodes[i].box().hi, b.nodes[i].box().hi);
    }
}

// SAH cost of a hierarchy relative to its root: Σ inner area × traversal cost +
// Σ leaf area × primitives, over the root's area.
double sahCost(const Bvh& bvh) {
    auto area = [](const Aabb& b) {
        const Vec3 e = b.extent();
        return e.x * e.y + e.y * e.z + e.z * e.x;
    };
    const double root = area(bvh.nodes[0].box());
    double cost = 0;
    for (size_t i = 0; i < bvh.nodes.size(); ++i) {
        const BvhNode& n = bvh.nodes[i];
        cost += area(n.box()) * (n.leaf() ? n.count : 1.0);
    }
    return cost / root;
}

// Long thin triangles across a box: their boxes overlap whatever the object
// split, so splitting space must give a cheaper tree, and every triangle must
// still be referenced.
TEST(Bvh, SpatialSplitsCutLongTriangles) {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Vec3> p;
    std::vector<Triangle> t;
    for (int i = 0; i < 400; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{1 - a.x, 1 - a.y, u(rng)};
        const auto base = static_cast<uint32_t>(p.size());
        p.push_back(a), p.push_back(b), p.push_back(a + Vec3{0.01, 0, 0.01});
        t.push_back({base, base + 1, base + 2});
    }
    std::vector<Aabb> boxes(t.size());
    for (size_t i = 0; i < t.size(); ++i)
        for (uint32_t v : t[i]) boxes[i].grow(p[v]);
    const Bvh plain = buildBvh(boxes);
    const Bvh spatial = buildSpatialBvh(p, t);
    EXPECT_LT(sahCost(spatial), 0.95 * sahCost(plain)) << sahCost(spatial) << " vs " << sahCost(plain);  // measured: 214 vs 242
    std::vector<int> seen(t.size(), 0);
    for (uint32_t i : spatial.order) ++seen[i];
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k >= 1; }));
    EXPECT_GT(spatial.order.size(), t.size());       // some were split
    EXPECT_LE(spatial.order.size(), 2 * t.size());   // within max_duplication
}

}  // namespace
}  // namespace solidkit
