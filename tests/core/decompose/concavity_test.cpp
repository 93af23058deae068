// CoACD's concavity (concavity.h) on solids whose answer is known
// analytically: a box (its own hull: 0) and the L prism (the volume term from
// the hull's extra 0.5, the Hausdorff term 0.5: the middle of the hull's face
// x + y = 3 is 0.5 from both inner walls, and no point of the inner walls is
// farther than 0.5 from the hull's top or bottom).
#include "core/decompose/concavity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/convex/hull.h"
#include "core/mass/mass.h"
#include "shapes.h"

namespace solidkit {
namespace {

Concavity of(const Mesh& m, double unit) {
    ConcavityOptions o;
    o.unit = unit;
    return concavity(m.positions, m.triangles, signedVolume(m.positions, m.triangles), convexHull(m.positions).polyhedron, o);
}

TEST(Concavity, ABoxIsItsOwnHull) {
    const Concavity c = of(shapes::box({0, 0, 0}, {1, 2, 3}), 1.5);
    EXPECT_LT(c.hausdorff, 1e-12);
    EXPECT_LT(c.volume_term, 1e-4);  // ∛ of a volume difference of rounding size
}

TEST(Concavity, TheLShapeMatchesItsAnalyticTerms) {
    const Concavity c = of(shapes::lShape(), 1);
    // k ∛(3 · 0.5 / 4π), k = 0.3.
    EXPECT_NEAR(c.volume_term, 0.3 * std::cbrt(1.5 / (4 * std::numbers::pi)), 1e-12);
    // Samples reach 0.5 within their spacing (about 5,000 on the hull's
    // face of area √2, of a hull area of 14.4 and 28,800 samples).
    EXPECT_LE(c.hausdorff, 0.5 + 1e-12);
    EXPECT_GT(c.hausdorff, 0.49);
    EXPECT_DOUBLE_EQ(c.value(), c.hausdorff);
}

TEST(Concavity, SamplesDoNotDependOnTheOrderOfTrianglesOrCorners) {
    // The same surface listed another way (triangles reversed in order, each
    // one's corners rotated, the vertices renumbered): the same samples, so a
    // hull read back from a file with its faces in another order is measured
    // as it was.
    const Mesh m = shapes::lShape();
    Mesh other;
    const uint32_t n = static_cast<uint32_t>(m.positions.size());
    for (uint32_t v = 0; v < n; ++v) other.positions.push_back(m.positions[n - 1 - v]);
    for (size_t t = m.triangles.size(); t-- > 0;) {
        const Triangle& tri = m.triangles[t];
        const int r = static_cast<int>(t % 3);
        other.triangles.push_back({n - 1 - tri[r], n - 1 - tri[(r + 1) % 3], n - 1 - tri[(r + 2) % 3]});
    }
    EXPECT_EQ(sampleSurface(m.positions, m.triangles, 3000, 7), sampleSurface(other.positions, other.triangles, 3000, 7));
}

TEST(Concavity, SamplesAreOnTheSurfaceDeterministicAndSpread) {
    const Mesh m = shapes::lShape();
    const std::vector<Vec3> a = sampleSurface(m.positions, m.triangles, 5000, 3);
    EXPECT_EQ(a, sampleSurface(m.positions, m.triangles, 5000, 3));
    EXPECT_NE(a, sampleSurface(m.positions, m.triangles, 5000, 4));
    ASSERT_EQ(a.size(), 5000u);
    const SurfaceDistance to(m.positions, m.triangles);
    size_t top = 0;
    for (const Vec3& p : a) {
        EXPECT_LT(to(p), 1e-12);
        top += p.z == 1.0 || std::fabs(p.z - 1.0) < 1e-12;
    }
    // Area-weighted: the top is 3 of the surface's 14.
    EXPECT_NEAR(static_cast<double>(top) / 5000, 3.0 / 14, 0.01);
    EXPECT_EQ(sampleCount(14, ConcavityOptions{}), 28000u);
    EXPECT_EQ(sampleCount(0.1, ConcavityOptions{}), 1000u);
}

}  // namespace
}  // namespace solidkit
