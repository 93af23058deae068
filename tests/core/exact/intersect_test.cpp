// The exact segment-triangle and triangle-triangle tests: hand cases at the
// edges of each rule, and random integer triangles against a separating-axis
// test written independently in exact integer arithmetic.
#include "core/exact/intersect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace solidkit {
namespace {

using Tri = std::array<Vec3, 3>;

TEST(Intersect, SegmentsAgainstATriangle) {
    const Vec3 p{0, 0, 0}, q{4, 0, 0}, r{0, 4, 0};
    EXPECT_TRUE(segmentMeetsTriangle({1, 1, -1}, {1, 1, 1}, p, q, r));     // through the inside
    EXPECT_TRUE(segmentMeetsTriangle({1, 1, 0}, {1, 1, 1}, p, q, r));      // ends on it
    EXPECT_TRUE(segmentMeetsTriangle({2, 2, -1}, {2, 2, 1}, p, q, r));     // through the hypotenuse
    EXPECT_TRUE(segmentMeetsTriangle({0, 0, -1}, {0, 0, 1}, p, q, r));     // through a corner
    EXPECT_FALSE(segmentMeetsTriangle({2, 2 + std::ldexp(1.0, -50), -1}, {2, 2 + std::ldexp(1.0, -50), 1}, p, q, r));
    EXPECT_FALSE(segmentMeetsTriangle({1, 1, std::ldexp(1.0, -60)}, {1, 1, 1}, p, q, r));  // stops just short
    EXPECT_TRUE(segmentMeetsTriangle({-1, 1, 0}, {5, 1, 0}, p, q, r));     // in the plane, across
    EXPECT_TRUE(segmentMeetsTriangle({1, 1, 0}, {1.5, 1, 0}, p, q, r));    // in the plane, inside
    EXPECT_FALSE(segmentMeetsTriangle({5, 5, 0}, {6, 1, 0}, p, q, r));     // in the plane, outside
    EXPECT_TRUE(segmentMeetsTriangle({4, 0, 0}, {6, 0, 0}, p, q, r));      // in the plane, from a corner
    // A triangle in a plane no axis-aligned projection flattens, and one only
    // the z projection flattens (its plane contains the z axis).
    EXPECT_TRUE(segmentMeetsTriangle({0, 0, 0}, {1, 1, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}));
    EXPECT_TRUE(segmentMeetsTriangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, {0, 0, -2}, {1, 1, -2}, {0, 0, 2}));
}

TEST(Intersect, SharedCornersAreAllowed) {
    const Tri s{{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}}};
    const std::array<uint32_t, 3> si{0, 1, 2};
    // One shared corner (0): touching only there, and piercing through.
    EXPECT_FALSE(trianglesIntersect(s, si, {{{0, 0, 0}, {-1, 0, 1}, {0, -1, 1}}}, {0, 7, 8}));
    EXPECT_TRUE(trianglesIntersect(s, si, {{{0, 0, 0}, {1, 1, -1}, {1, 1, 1}}}, {0, 7, 8}));
    // The same touching pair without the shared id does meet.
    EXPECT_TRUE(trianglesIntersect(s, si, {{{0, 0, 0}, {-1, 0, 1}, {0, -1, 1}}}, {6, 7, 8}));
    // One shared corner, coplanar, the wedges overlapping.
    EXPECT_TRUE(trianglesIntersect(s, si, {{{0, 0, 0}, {3, 1, 0}, {1, 3, 0}}}, {0, 7, 8}));
    EXPECT_FALSE(trianglesIntersect(s, si, {{{0, 0, 0}, {-3, 1, 0}, {-1, -3, 0}}}, {0, 7, 8}));
    // A shared edge (1, 2): bent away, flat and unfolded, and folded over.
    EXPECT_FALSE(trianglesIntersect(s, si, {{{2, 0, 0}, {0, 2, 0}, {2, 2, 1}}}, {1, 2, 9}));
    EXPECT_FALSE(trianglesIntersect(s, si, {{{2, 0, 0}, {0, 2, 0}, {2, 2, 0}}}, {1, 2, 9}));
    EXPECT_TRUE(trianglesIntersect(s, si, {{{2, 0, 0}, {0, 2, 0}, {0.5, 0.5, 0}}}, {1, 2, 9}));
    // All three shared: a duplicate, not an intersection.
    EXPECT_FALSE(trianglesIntersect(s, si, s, {2, 0, 1}));
}

// Independent reference: two triangles with integer corners are disjoint
// exactly when some axis separates them strictly. For triangles the candidates
// are the two normals, the nine edge-edge cross products and, for coplanar
// pairs, the six in-plane edge normals.
using I3 = std::array<int64_t, 3>;
I3 sub(const I3& a, const I3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
I3 crossI(const I3& a, const I3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
int64_t dotI(const I3& a, const I3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

bool separatedI(const std::array<I3, 3>& s, const std::array<I3, 3>& t) {
    std::vector<I3> axes;
    const I3 ns = crossI(sub(s[1], s[0]), sub(s[2], s[0])), nt = crossI(sub(t[1], t[0]), sub(t[2], t[0]));
    axes.push_back(ns), axes.push_back(nt);
    for (int i = 0; i < 3; ++i) {
        const I3 es = sub(s[(i + 1) % 3], s[i]), et = sub(t[(i + 1) % 3], t[i]);
        for (int j = 0; j < 3; ++j) axes.push_back(crossI(es, sub(t[(j + 1) % 3], t[j])));
        axes.push_back(crossI(ns, es)), axes.push_back(crossI(nt, et));
    }
    for (const I3& a : axes) {
        if (a[0] == 0 && a[1] == 0 && a[2] == 0) continue;
        int64_t lo_s = INT64_MAX, hi_s = INT64_MIN, lo_t = INT64_MAX, hi_t = INT64_MIN;
        for (int k = 0; k < 3; ++k) {
            lo_s = std::min(lo_s, dotI(a, s[k])), hi_s = std::max(hi_s, dotI(a, s[k]));
            lo_t = std::min(lo_t, dotI(a, t[k])), hi_t = std::max(hi_t, dotI(a, t[k]));
        }
        if (hi_s < lo_t || hi_t < lo_s) return true;
    }
    return false;
}

TEST(Intersect, RandomTrianglesAgreeWithSeparatingAxes) {
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> u(-4, 4);  // a small grid: many touching and coplanar pairs
    size_t meeting = 0, coplanar = 0;
    for (int trial = 0; trial < 100000; ++trial) {
        std::array<I3, 3> si, ti;
        Tri s, t;
        for (int k = 0; k < 3; ++k) {
            si[k] = {u(rng), u(rng), trial % 4 == 0 ? 0 : u(rng)};  // a quarter in the plane z = 0
            ti[k] = {u(rng), u(rng), trial % 4 == 0 ? 0 : u(rng)};
            s[k] = {double(si[k][0]), double(si[k][1]), double(si[k][2])};
            t[k] = {double(ti[k][0]), double(ti[k][1]), double(ti[k][2])};
        }
        const I3 ns = crossI(sub(si[1], si[0]), sub(si[2], si[0])), nt = crossI(sub(ti[1], ti[0]), sub(ti[2], ti[0]));
        if (ns == I3{0, 0, 0} || nt == I3{0, 0, 0}) continue;  // degenerate
        const bool expected = !separatedI(si, ti);
        ASSERT_EQ(trianglesMeet(s, t), expected) << "trial " << trial;
        ASSERT_EQ(trianglesIntersect(s, {0, 1, 2}, t, {3, 4, 5}), expected);
        meeting += expected;
        coplanar += trial % 4 == 0;
    }
    EXPECT_GT(meeting, 10000u);
    EXPECT_GT(coplanar, 10000u);
}

}  // namespace
}  // namespace solidkit
