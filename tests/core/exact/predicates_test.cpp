// Exact predicates against an independent exact reference: integer arithmetic in
// __int128 on coordinates that are integers times a power of two (so the doubles
// are exact and the determinant fits in 128 bits).
#include "core/exact/predicates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace solidkit {
namespace {

__extension__ typedef __int128 Int;  // GCC and clang; the exact reference only

int signOf(Int x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

struct IPoint {
    int64_t x, y, z;
};

// sign of ((b - a) × (c - a)) · (p - a), exactly.
int exactOrient3d(IPoint a, IPoint b, IPoint c, IPoint p) {
    const Int ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
    const Int vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
    const Int wx = p.x - a.x, wy = p.y - a.y, wz = p.z - a.z;
    return signOf((uy * vz - uz * vy) * wx + (uz * vx - ux * vz) * wy + (ux * vy - uy * vx) * wz);
}

constexpr double kUnit = 0x1p-20;  // coordinate = integer × 2⁻²⁰
Vec3 toVec(IPoint p) { return {static_cast<double>(p.x) * kUnit, static_cast<double>(p.y) * kUnit, static_cast<double>(p.z) * kUnit}; }

TEST(Predicates, Orient3dBasicCases) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    EXPECT_EQ(orient3d(a, b, c, {0, 0, 1}), 1);   // above the counter-clockwise triangle
    EXPECT_EQ(orient3d(a, b, c, {0, 0, -1}), -1);
    EXPECT_EQ(orient3d(a, b, c, {0.3, 0.3, 0}), 0);
    EXPECT_EQ(orient3d(a, b, c, {5, -7, 0}), 0);
    EXPECT_EQ(orient3d(a, b, b, {0, 0, 1}), 0);   // degenerate triangle
}

// Random points: most are decided by the filter, all must match the exact sign.
TEST(Predicates, Orient3dMatchesExactOnRandomPoints) {
    constexpr unsigned kSeed = 11;
    std::mt19937_64 rng(kSeed);
    std::uniform_int_distribution<int64_t> coord(-(int64_t{1} << 30), int64_t{1} << 30);
    for (int i = 0; i < 20000; ++i) {
        IPoint q[4];
        for (IPoint& p : q) p = {coord(rng), coord(rng), coord(rng)};
        ASSERT_EQ(orient3d(toVec(q[0]), toVec(q[1]), toVec(q[2]), toVec(q[3])), exactOrient3d(q[0], q[1], q[2], q[3]))
            << "seed " << kSeed << " case " << i;
    }
}

// Points exactly on the plane of (a, b, c), and one unit off it: the naive double
// determinant rounds its 62-bit products and gets many of these wrong.
TEST(Predicates, Orient3dIsExactOnNearlyCoplanarPoints) {
    constexpr unsigned kSeed = 12;
    std::mt19937_64 rng(kSeed);
    std::uniform_int_distribution<int64_t> coord(-(int64_t{1} << 26), int64_t{1} << 26);
    std::uniform_int_distribution<int64_t> step(-8, 8);
    int naive_wrong = 0;
    for (int i = 0; i < 20000; ++i) {
        const IPoint a{coord(rng), coord(rng), coord(rng)}, b{coord(rng), coord(rng), coord(rng)}, c{coord(rng), coord(rng), coord(rng)};
        const int64_t s = step(rng), t = step(rng);
        IPoint p{a.x + s * (b.x - a.x) + t * (c.x - a.x), a.y + s * (b.y - a.y) + t * (c.y - a.y),
                 a.z + s * (b.z - a.z) + t * (c.z - a.z)};
        p.z += static_cast<int64_t>(rng() % 3) - 1;  // on the plane, or one unit above or below
        const int expected = exactOrient3d(a, b, c, p);
        ASSERT_EQ(orient3d(toVec(a), toVec(b), toVec(c), toVec(p)), expected) << "seed " << kSeed << " case " << i;
        const Vec3 u = toVec(b) - toVec(a), v = toVec(c) - toVec(a), w = toVec(p) - toVec(a);
        const double naive = dot(cross(u, v), w);
        naive_wrong += (naive > 0 ? 1 : naive < 0 ? -1 : 0) != expected;
    }
    EXPECT_GT(naive_wrong, 0) << "the test set should include cases plain doubles get wrong";
}

// The same decision from every rotation of the triangle and with the triangle
// reversed: consistency is what a hull or a cut relies on.
TEST(Predicates, Orient3dIsConsistentUnderPermutation) {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 5000; ++i) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
        // p on the plane up to rounding: the hard case for a plain evaluation.
        const double s = u(rng), t = u(rng);
        const Vec3 p = a + (b - a) * s + (c - a) * t;
        const int o = orient3d(a, b, c, p);
        ASSERT_EQ(orient3d(b, c, a, p), o) << i;
        ASSERT_EQ(orient3d(c, a, b, p), o) << i;
        ASSERT_EQ(orient3d(a, c, b, p), -o) << i;
        ASSERT_EQ(orient3d(a, b, p, c), -o) << i;  // swapping the last two flips the sign
    }
}

// Shewchuk's orient2d stress: points near (0.5, 0.5), ulps apart, against the line
// through (12, 12) and (24, 24). Exact reference on integers times 2⁻⁵³.
TEST(Predicates, Orient2dNearALineMatchesExact) {
    constexpr double kUlp = 0x1p-53;
    const auto scaled = [](double x) { return static_cast<Int>(std::ldexp(x, 53)); };
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 64; ++j) {
            const double px = 0.5 + i * kUlp, py = 0.5 + j * kUlp;
            const Int ax = scaled(px), ay = scaled(py), bx = scaled(12), by = scaled(12), cx = scaled(24), cy = scaled(24);
            const int expected = signOf((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
            ASSERT_EQ(orient2d(px, py, 12, 12, 24, 24), expected) << i << " " << j;
        }
}

}  // namespace
}  // namespace solidkit
