// The triangle tree's queries against brute force over every primitive, on
// random triangle sets (with and without spatial splits): the boxes a box
// meets, the pairs of boxes that meet within one set and between two, the
// nearest triangle to a point, and rays (closest, any, every hit) with a
// per-triangle test of the test's own.
#include "core/spatial/triangle_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "core/spatial/distance.h"

namespace solidkit {
namespace {

using Tri = std::array<uint32_t, 3>;

struct Soup {
    std::vector<Vec3> p;
    std::vector<Tri> t;
    std::vector<Aabb> boxes;
};

// n triangles with corners within `size` of a centre uniform in [-1, 1]^3;
// every fifth one long and thin across the set.
Soup randomSoup(std::mt19937_64& rng, int n, double size) {
    std::uniform_real_distribution<double> u(-1, 1);
    Soup s;
    for (int i = 0; i < n; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const auto base = static_cast<uint32_t>(s.p.size());
        for (int k = 0; k < 3; ++k) s.p.push_back(c + Vec3{u(rng), u(rng), u(rng)} * size);
        if (i % 5 == 0) s.p[base + 1] = -c;
        s.t.push_back({base, base + 1, base + 2});
    }
    for (const Tri& t : s.t) {
        Aabb b;
        for (uint32_t v : t) b.grow(s.p[v]);
        s.boxes.push_back(b);
    }
    return s;
}

bool meet(const Aabb& a, const Aabb& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}

BvhOptions withSpatialSplits(bool on) {
    BvhOptions o;
    o.spatial_splits = on;
    return o;
}

TEST(TriangleTree, EmptyTreesAnswerNothing) {
    const TriangleTree tree(std::span<const Aabb>{});
    EXPECT_TRUE(tree.empty());
    int visits = 0;
    tree.overlapping(Aabb{{-1, -1, -1}, {1, 1, 1}}, [&](uint32_t) { ++visits; });
    tree.selfPairs([&](uint32_t, uint32_t) { ++visits; });
    tree.pairsWith(tree, [&](uint32_t, uint32_t) { ++visits; });
    tree.descend([&](uint32_t) { return ++visits, true; });
    EXPECT_EQ(visits, 0);
    EXPECT_TRUE(tree.selfPairTasks(8).empty());
    EXPECT_EQ(tree.nearest({0, 0, 0}, 1.0, [](uint32_t) { return 0.0; }).slot, TriangleTree::kNoSlot);
}

// Slots name every primitive (once without spatial splits), and descend and
// bottomUp reach every node, a parent before its children and after them.
TEST(TriangleTree, SlotsAndNodeOrders) {
    std::mt19937_64 rng(1);
    for (const bool spatial : {false, true}) {
        const Soup s = randomSoup(rng, 500, 0.05);
        const TriangleTree tree(s.p, s.t, withSpatialSplits(spatial));
        EXPECT_EQ(tree.duplicates(), spatial);
        std::vector<int> seen(s.t.size(), 0);
        for (uint32_t slot = 0; slot < tree.slotCount(); ++slot) ++seen[tree.primitive(slot)];
        for (int k : seen) EXPECT_TRUE(spatial ? k >= 1 : k == 1) << k;
        std::vector<int> pre(tree.nodeCount(), -1), post(tree.nodeCount(), -1);
        int clock = 0;
        tree.descend([&](uint32_t i) { return pre[i] = clock++, true; });
        clock = 0;
        tree.bottomUp([&](uint32_t i) { post[i] = clock++; });
        for (uint32_t i = 0; i < tree.nodeCount(); ++i) {
            ASSERT_GE(pre[i], 0);
            ASSERT_GE(post[i], 0);
            const BvhNode& n = tree.node(i);
            if (n.leaf()) continue;
            for (uint32_t c : {n.start, n.start + 1}) {
                EXPECT_LT(pre[i], pre[c]);
                EXPECT_GT(post[i], post[c]);
            }
        }
    }
}

bool inside(const Aabb& box, Vec3 p) {
    return box.lo.x <= p.x && p.x <= box.hi.x && box.lo.y <= p.y && p.y <= box.hi.y && box.lo.z <= p.z && p.z <= box.hi.z;
}

// Without spatial splits, exactly the triangles whose boxes meet the query box.
// With them a leaf bounds pieces of triangles: the triangles found are among
// those, and they include every triangle with a point in the box (tried at a
// grid of points on each triangle).
TEST(TriangleTree, BoxOverlapEqualsBruteForce) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1.2, 1.2), w(0, 0.4);
    size_t found = 0;
    for (const bool spatial : {false, true})
        for (int trial = 0; trial < 4; ++trial) {
            const Soup s = randomSoup(rng, 400, 0.1);
            const TriangleTree tree(s.p, s.t, withSpatialSplits(spatial));
            for (int q = 0; q < 200; ++q) {
                const Vec3 c{u(rng), u(rng), u(rng)};
                const Vec3 h = q % 10 == 0 ? Vec3{} : Vec3{w(rng), w(rng), w(rng)};  // some are points
                const Aabb box{c - h, c + h};
                std::set<uint32_t> got;
                tree.overlapping(box, [&](uint32_t slot) {
                    if (meet(s.boxes[tree.primitive(slot)], box)) got.insert(tree.primitive(slot));
                });
                std::set<uint32_t> expected, touching;
                for (uint32_t t = 0; t < s.t.size(); ++t) {
                    if (meet(s.boxes[t], box)) expected.insert(t);
                    const Vec3 a = s.p[s.t[t][0]], b = s.p[s.t[t][1]], cc = s.p[s.t[t][2]];
                    for (int i = 0; i <= 20; ++i)
                        for (int j = 0; i + j <= 20; ++j)
                            if (inside(box, a + (b - a) * (i / 20.0) + (cc - a) * (j / 20.0))) touching.insert(t);
                }
                if (!spatial) {
                    ASSERT_EQ(got, expected) << "trial " << trial << " query " << q;
                } else {
                    ASSERT_TRUE(std::includes(expected.begin(), expected.end(), got.begin(), got.end())) << "trial " << trial << " query " << q;
                    ASSERT_TRUE(std::includes(got.begin(), got.end(), touching.begin(), touching.end())) << "trial " << trial << " query " << q;
                }
                found += got.size();
            }
        }
    EXPECT_GT(found, 5000u);
}

std::set<std::pair<uint32_t, uint32_t>> bruteSelfPairs(const std::vector<Aabb>& boxes) {
    std::set<std::pair<uint32_t, uint32_t>> out;
    for (uint32_t i = 0; i < boxes.size(); ++i)
        for (uint32_t j = i + 1; j < boxes.size(); ++j)
            if (meet(boxes[i], boxes[j])) out.insert({i, j});
    return out;
}

// Every pair of meeting boxes, each once; the same pairs from the parallel
// tasks, which share none.
TEST(TriangleTree, SelfPairsEqualBruteForce) {
    std::mt19937_64 rng(3);
    size_t pairs = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const Soup s = randomSoup(rng, 100 + 150 * trial, 0.08);
        BvhOptions options;
        options.bins = trial % 2 ? 8 : 32;
        const TriangleTree tree(s.boxes, options);
        const auto expected = bruteSelfPairs(s.boxes);
        auto collect = [&](auto&& walk) {
            std::vector<std::pair<uint32_t, uint32_t>> got;
            walk([&](uint32_t i, uint32_t j) {
                EXPECT_NE(i, j);
                uint32_t a = tree.primitive(i), b = tree.primitive(j);
                if (a > b) std::swap(a, b);
                if (meet(s.boxes[a], s.boxes[b])) got.emplace_back(a, b);
            });
            return got;
        };
        std::vector<std::pair<uint32_t, uint32_t>> whole = collect([&](auto visit) { tree.selfPairs(visit); });
        std::vector<std::pair<uint32_t, uint32_t>> tasks;
        for (const TriangleTree::NodePair start : tree.selfPairTasks(16)) {
            const auto part = collect([&](auto visit) { tree.selfPairs(start, visit); });
            tasks.insert(tasks.end(), part.begin(), part.end());
        }
        for (auto* got : {&whole, &tasks}) {
            std::sort(got->begin(), got->end());
            EXPECT_EQ(std::adjacent_find(got->begin(), got->end()), got->end()) << "a pair twice, trial " << trial;
            EXPECT_EQ(std::set(got->begin(), got->end()), expected) << "trial " << trial;
        }
        pairs += expected.size();
    }
    EXPECT_GT(pairs, 1000u);
}

TEST(TriangleTree, PairsBetweenTwoTreesEqualBruteForce) {
    std::mt19937_64 rng(4);
    size_t pairs = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const Soup a = randomSoup(rng, 50 + 100 * trial, 0.08);
        Soup b = randomSoup(rng, 400 - 50 * trial, 0.05);
        if (trial == 5)  // apart: nothing
            for (Aabb& box : b.boxes) box.lo.x += 10, box.hi.x += 10;
        const TriangleTree ta(a.boxes), tb(b.boxes);
        std::vector<std::pair<uint32_t, uint32_t>> got;
        ta.pairsWith(tb, [&](uint32_t i, uint32_t j) {
            const uint32_t x = ta.primitive(i), y = tb.primitive(j);
            if (meet(a.boxes[x], b.boxes[y])) got.emplace_back(x, y);
        });
        std::sort(got.begin(), got.end());
        EXPECT_EQ(std::adjacent_find(got.begin(), got.end()), got.end());
        std::set<std::pair<uint32_t, uint32_t>> expected;
        for (uint32_t x = 0; x < a.boxes.size(); ++x)
            for (uint32_t y = 0; y < b.boxes.size(); ++y)
                if (meet(a.boxes[x], b.boxes[y])) expected.insert({x, y});
        EXPECT_EQ(std::set(got.begin(), got.end()), expected) << "trial " << trial;
        if (trial == 5) {
            EXPECT_TRUE(expected.empty());
        }
        pairs += expected.size();
    }
    EXPECT_GT(pairs, 500u);
}

// The nearest triangle's squared distance is the brute-force minimum (the same
// distance function, so equal to the bit); a bound below it finds nothing.
TEST(TriangleTree, NearestEqualsBruteForce) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-2, 2);
    for (const bool spatial : {false, true})
        for (int trial = 0; trial < 4; ++trial) {
            const Soup s = randomSoup(rng, 300, 0.1);
            const TriangleTree tree(s.p, s.t, withSpatialSplits(spatial));
            for (int q = 0; q < 300; ++q) {
                const Vec3 p{u(rng), u(rng), u(rng)};
                auto dist = [&](uint32_t slot) {
                    const Tri& t = s.t[tree.primitive(slot)];
                    return pointTriangleDistanceSquared(p, s.p[t[0]], s.p[t[1]], s.p[t[2]]);
                };
                double best = std::numeric_limits<double>::infinity();
                for (const Tri& t : s.t) best = std::min(best, pointTriangleDistanceSquared(p, s.p[t[0]], s.p[t[1]], s.p[t[2]]));
                const TriangleTree::Nearest n = tree.nearest(p, std::numeric_limits<double>::infinity(), dist);
                ASSERT_NE(n.slot, TriangleTree::kNoSlot);
                EXPECT_EQ(n.squared, best) << "trial " << trial << " query " << q;
                EXPECT_EQ(dist(n.slot), best);
                EXPECT_EQ(tree.nearest(p, best * 0.999, dist).slot, TriangleTree::kNoSlot);
                EXPECT_EQ(tree.nearest(p, best, dist).squared, best);
            }
        }
}

// anyWithin says whether the brute-force minimum is within the bound: true at
// the minimum itself, false just below it.
TEST(TriangleTree, AnyWithinEqualsBruteForce) {
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> u(-2, 2);
    for (const bool spatial : {false, true}) {
        const Soup s = randomSoup(rng, 300, 0.1);
        const TriangleTree tree(s.p, s.t, withSpatialSplits(spatial));
        EXPECT_FALSE(TriangleTree().anyWithin({0, 0, 0}, 1.0, [](uint32_t) { return 0.0; }));
        for (int q = 0; q < 300; ++q) {
            const Vec3 p{u(rng), u(rng), u(rng)};
            auto dist = [&](uint32_t slot) {
                const Tri& t = s.t[tree.primitive(slot)];
                return pointTriangleDistanceSquared(p, s.p[t[0]], s.p[t[1]], s.p[t[2]]);
            };
            double best = std::numeric_limits<double>::infinity();
            for (const Tri& t : s.t) best = std::min(best, pointTriangleDistanceSquared(p, s.p[t[0]], s.p[t[1]], s.p[t[2]]));
            EXPECT_TRUE(tree.anyWithin(p, best, dist)) << "query " << q;
            EXPECT_FALSE(tree.anyWithin(p, best * 0.999, dist)) << "query " << q;
        }
    }
}

// A ray-triangle test of this file's own (Möller and Trumbore 1997), for the
// tree and for brute force alike: what is checked is the walk, which must
// reach every triangle the test hits.
struct Hit {
    double t;
};
struct Moller {
    using Hit = solidkit::Hit;
    const Soup& soup;
    const TriangleTree& tree;
    const Ray* ray[WideTree::kLanes] = {};

    static bool hit(const Ray& r, Vec3 a, Vec3 b, Vec3 c, double t_max, double& t) {
        const Vec3 e1 = b - a, e2 = c - a, p = cross(r.direction, e2);
        const double det = dot(e1, p);
        if (det == 0) return false;
        const Vec3 s = r.origin - a;
        const double u = dot(s, p) / det;
        if (u < 0 || u > 1) return false;
        const Vec3 q = cross(s, e1);
        const double v = dot(r.direction, q) / det;
        if (v < 0 || u + v > 1) return false;
        t = dot(e2, q) / det;
        return t >= r.t_min && t <= t_max;
    }
    bool hitTriangle(const Ray& r, uint32_t tri, double t_max, double& t) const {
        const Tri& x = soup.t[tri];
        return hit(r, soup.p[x[0]], soup.p[x[1]], soup.p[x[2]], t_max, t);
    }
    void begin(int lane, const Ray& r) { ray[lane] = &r; }
    bool operator()(int lane, uint32_t slot, double t_max, Hit& h) const { return hitTriangle(*ray[lane], tree.primitive(slot), t_max, h.t); }
    void prefetchLeaf(uint32_t, uint32_t) const {}
};

TEST(TriangleTree, RaysEqualBruteForce) {
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    size_t hits = 0;
    for (const bool spatial : {false, true})
        for (int trial = 0; trial < 3; ++trial) {
            const Soup s = randomSoup(rng, 400, 0.15);
            TriangleTree tree(s.p, s.t, withSpatialSplits(spatial));
            tree.collapseForRays();
            std::vector<Ray> rays;
            for (int r = 0; r < 1500; ++r) {
                Ray ray{{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
                if (r % 4 == 1) ray.direction[r % 3] = 0;  // parallel to a plane
                if (r % 6 == 0) ray.t_max = 0.5;
                if (r % 9 == 0) ray.t_min = 0.25;
                rays.push_back(ray);
            }
            const Moller test{s, tree};
            // One ray at a time and in batches (interleaved walks): the same answers.
            for (const size_t batch : {size_t{1}, rays.size()}) {
                std::vector<std::pair<uint32_t, double>> closest(rays.size());
                std::vector<int> any(rays.size(), -1);
                std::vector<std::vector<uint32_t>> all(rays.size());
                std::vector<int> done(rays.size(), 0);
                for (size_t b = 0; b < rays.size(); b += batch) {
                    const std::span<const Ray> part = std::span(rays).subspan(b, std::min(batch, rays.size() - b));
                    tree.closestHits(part, test, [&](size_t i, uint32_t slot, const Hit& h) {
                        closest[b + i] = {slot == TriangleTree::kNoSlot ? UINT32_MAX : tree.primitive(slot), h.t};
                    });
                    tree.anyHits(part, test, [&](size_t i, bool hit) { any[b + i] = hit; });
                    tree.allHits(
                        part, test, [&](size_t i, uint32_t slot, const Hit&) { all[b + i].push_back(tree.primitive(slot)); },
                        [&](size_t i) { ++done[b + i]; });
                }
                for (size_t r = 0; r < rays.size(); ++r) {
                    std::vector<uint32_t> expected;
                    uint32_t best = UINT32_MAX;
                    double best_t = 0;
                    for (uint32_t t = 0; t < s.t.size(); ++t) {
                        double th;
                        if (!test.hitTriangle(rays[r], t, rays[r].t_max, th)) continue;
                        expected.push_back(t);
                        if (best == UINT32_MAX || th < best_t) best = t, best_t = th;  // ascending t: the lowest index on ties
                    }
                    std::vector<uint32_t>& got = all[r];
                    std::sort(got.begin(), got.end());
                    if (spatial) got.erase(std::unique(got.begin(), got.end()), got.end());
                    ASSERT_EQ(got, expected) << "ray " << r;
                    EXPECT_EQ(done[r], 1);
                    EXPECT_EQ(any[r], !expected.empty());
                    ASSERT_EQ(closest[r].first, best) << "ray " << r;
                    if (best != UINT32_MAX) {
                        EXPECT_EQ(closest[r].second, best_t);
                    }
                    hits += !expected.empty();
                }
            }
        }
    EXPECT_GT(hits, 3000u);
}

// Triangles in one plane, of many sizes, all over the point a ray meets them
// at: every hit is at t = 1 exactly, and the closest is the lowest index,
// whatever slot the build put it in.
TEST(TriangleTree, ClosestTiesGoToTheLowestIndex) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(1, 50);
    Soup s;
    for (uint32_t i = 0; i < 200; ++i) {
        s.p.push_back({-u(rng), -u(rng), 0}), s.p.push_back({u(rng), -u(rng), 0}), s.p.push_back({0, u(rng), 0});
        s.t.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    BvhOptions one_per_leaf;
    one_per_leaf.max_leaf = 1;
    TriangleTree tree(s.p, s.t, one_per_leaf);
    tree.collapseForRays();
    uint32_t moved = 0;  // slots whose triangle is not the one of that index
    for (uint32_t slot = 0; slot < tree.slotCount(); ++slot) moved += tree.primitive(slot) != slot;
    EXPECT_GT(moved, 100u);
    const Moller test{s, tree};
    const std::vector<Ray> rays{{{0, 0, 1}, {0, 0, -1}}, {{0, 0, -1}, {0, 0, 1}}};
    std::vector<uint32_t> got(rays.size(), UINT32_MAX);
    tree.closestHits(rays, test, [&](size_t i, uint32_t slot, const Hit& h) {
        got[i] = tree.primitive(slot);
        EXPECT_EQ(h.t, 1.0);
    });
    EXPECT_EQ(got, (std::vector<uint32_t>{0, 0}));
}

// A ray parallel to an axis (or nearly: a direction component of 1e-9) enters
// only the boxes it meets. Outside a slab it is parallel to, its slab values
// are infinite, and their relative widening (inf - inf) once made NaN, which
// the walk's max and min read as an entry: such a ray visited every triangle
// (bun_zipper at 400 rays a second). And one shared origin margin, the
// largest over the axes, made a nearly parallel direction widen every slab
// by |o - float(o)| / 1e-9. Here: a 100 x 100 grid of small triangles in
// z = 0, a unit apart, and rays down z at cell centres that are not floats:
// each may look at a few leaves near its cell, never at hundreds.
TEST(TriangleTree, AxisParallelRaysEnterOnlyTheBoxesTheyMeet) {
    Soup s;
    constexpr int kSide = 100;
    for (int i = 0; i < kSide; ++i)
        for (int j = 0; j < kSide; ++j) {
            const auto base = static_cast<uint32_t>(s.p.size());
            const double x = i, y = j;
            s.p.push_back({x - 0.2, y - 0.2, 0}), s.p.push_back({x + 0.2, y - 0.2, 0}), s.p.push_back({x, y + 0.2, 0});
            s.t.push_back({base, base + 1, base + 2});
        }
    TriangleTree tree(s.p, s.t);
    tree.collapseForRays();
    struct Counting : Moller {
        mutable size_t* tested;
        bool operator()(int lane, uint32_t slot, double t_max, Hit& h) const {
            ++*tested;
            return hitTriangle(*ray[lane], tree.primitive(slot), t_max, h.t);
        }
    };
    size_t tested = 0;
    const Counting test{{s, tree}, &tested};
    std::mt19937_64 rng(8);
    std::uniform_int_distribution<int> cell(0, kSide - 1);
    for (const Vec3 direction : {Vec3{0, 0, -1}, Vec3{0, 1e-9, -1}, Vec3{1e-9, 0, -1}, Vec3{1e-9, -1e-9, -1}})
        for (int r = 0; r < 50; ++r) {
            // 0.01 is no float: the origin's rounding sets the margins.
            const Ray ray{{cell(rng) + 0.01, cell(rng) + 0.01, 1}, direction};
            tested = 0;
            uint32_t got = TriangleTree::kNoSlot;
            tree.closestHits(std::span(&ray, 1), test, [&](size_t, uint32_t slot, const Hit&) { got = slot; });
            EXPECT_NE(got, TriangleTree::kNoSlot) << "ray " << r;
            EXPECT_LE(tested, 64u) << "ray " << r << " along (" << direction.x << ", " << direction.y << ", "
                                   << direction.z << ") tested " << tested << " of " << s.t.size() << " triangles";
        }
}

}  // namespace
}  // namespace solidkit
