// planeSide, the exact sign of n·x + d, against GMP rationals (every double is
// an exact rational), on points that are on the plane in real numbers or
// within a few roundings of it; and planeValue's accuracy against the same.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/exact/predicates.h"

namespace solidkit {
namespace {

mpq_class exactValue(const Plane& p, Vec3 x) {
    return mpq_class(p.n.x) * mpq_class(x.x) + mpq_class(p.n.y) * mpq_class(x.y) + mpq_class(p.n.z) * mpq_class(x.z) +
           mpq_class(p.d);
}

TEST(PlaneSide, AxisPlaneThroughVertexCoordinatesIsZero) {
    const Plane p{{1, 0, 0}, -0.1};  // x = 0.1 (the double nearest 0.1)
    EXPECT_EQ(planeSide(p, {0.1, 5, -3}), 0);
    EXPECT_EQ(planeSide(p, {std::nextafter(0.1, 1.0), 0, 0}), 1);
    EXPECT_EQ(planeSide(p, {std::nextafter(0.1, 0.0), 0, 0}), -1);
}

TEST(PlaneSide, MatchesGmpNearThePlane) {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(-1, 1);
    const uint64_t before = exactFallbackCounts().point_plane;
    int zeros = 0, nonzero = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 n{u(rng), u(rng), u(rng)};
        const double scale = std::ldexp(1.0, static_cast<int>(rng() % 60) - 30);
        const Vec3 x{u(rng) * scale, u(rng) * scale, u(rng) * scale};
        // d chosen so that x is on the plane up to one rounding; then x nudged by
        // 0 to 3 ulps in one coordinate: the sign is in the last bits.
        const Plane p{n, -(n.x * x.x + n.y * x.y + n.z * x.z)};
        Vec3 q = x;
        const int k = static_cast<int>(rng() % 3);
        for (int s = static_cast<int>(rng() % 4); s > 0; --s) q[k] = std::nextafter(q[k], rng() % 2 ? 1e300 : -1e300);
        const int want = sgn(exactValue(p, q));
        ASSERT_EQ(planeSide(p, q), want) << i;
        (want == 0 ? zeros : nonzero) += 1;
    }
    EXPECT_GT(exactFallbackCounts().point_plane, before) << "the inputs never reached the exact fallback";
    EXPECT_GT(nonzero, 0);
}

TEST(PlaneSide, ExactZeroOnPlanesWithRepresentableCoefficients) {
    // n = (1, 2, 4) scaled by powers of two and points on the integer grid:
    // n·x + d = 0 holds exactly for these, and the filter cannot see it.
    const Plane p{{0.5, 1, 2}, -3.5};
    EXPECT_EQ(planeSide(p, {1, 1, 1}), 0);
    EXPECT_EQ(planeSide(p, {3, 0, 1}), 0);
    EXPECT_EQ(sgn(exactValue(p, {3, 0, 1})), 0);
}

TEST(PlaneValue, IsCloseToTheExactValue) {
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 2000; ++i) {
        const Plane p{{u(rng), u(rng), u(rng)}, u(rng)};
        const Vec3 x{u(rng) * 1e3, u(rng) * 1e3, u(rng) * 1e3};
        const mpq_class exact = exactValue(p, x);
        const double got = planeValue(p, x);
        const double scale = std::fabs(p.n.x * x.x) + std::fabs(p.n.y * x.y) + std::fabs(p.n.z * x.z) + std::fabs(p.d);
        // Dot2: |error| <= eps |value| + a small multiple of eps^2 * permanent.
        const mpq_class diff = mpq_class(got) - exact;
        const double err = std::fabs(diff.get_d());
        EXPECT_LE(err, 0x1p-52 * std::fabs(exact.get_d()) + 0x1p-100 * scale) << i;
    }
}

}  // namespace
}  // namespace solidkit
