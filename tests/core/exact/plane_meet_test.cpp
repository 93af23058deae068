// The predicates on planes given by coefficients (planeSideAtMeet,
// planesMeetInOnePoint, planeMeet on Plane) against GMP rationals: every
// double is an exact rational, so Cramer's rule in mpq_class is the exact
// reference. Inputs are built to be degenerate in real numbers or within a
// rounding of it (a fourth plane through the rounded meet of three, four
// planes through one integer point, dependent integer normals), at mixed
// magnitudes, so the last bits decide and the exact fallback is reached.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "core/exact/predicates.h"
#include "support/rational.h"

namespace solidkit {
namespace {

using namespace rational;

// X = -S / den by Cramer's rule, in rationals.
struct QMeet {
    Q den;
    QVec s;
};
QMeet meetQ(const Plane& p0, const Plane& p1, const Plane& p2) {
    const QVec n0 = toQ(p0.n), n1 = toQ(p1.n), n2 = toQ(p2.n);
    const QVec c12 = crossQ(n1, n2), c20 = crossQ(n2, n0), c01 = crossQ(n0, n1);
    const Q d0(p0.d), d1(p1.d), d2(p2.d);
    return {dotQ(n0, c12), {d0 * c12.x + d1 * c20.x + d2 * c01.x, d0 * c12.y + d1 * c20.y + d2 * c01.y,
                            d0 * c12.z + d1 * c20.z + d2 * c01.z}};
}

int exactSide(const Plane& p0, const Plane& p1, const Plane& p2, const Plane& h) {
    const QMeet m = meetQ(p0, p1, p2);
    if (sgn(m.den) == 0) return 0;
    return sgn(Q(h.d) * m.den - dotQ(toQ(h.n), m.s)) * sgn(m.den);
}

class Rng {
public:
    explicit Rng(uint64_t seed) : rng_(seed) {}
    double unit() { return std::uniform_real_distribution<double>(-1, 1)(rng_); }
    Vec3 unitVec() { return {unit(), unit(), unit()}; }
    // Magnitude 10^[lo, hi) with a random sign.
    double mixed(double lo, double hi) {
        const double x = std::pow(10.0, std::uniform_real_distribution<double>(lo, hi)(rng_));
        return rng_() % 2 ? x : -x;
    }
    int small(int n) { return static_cast<int>(rng_() % static_cast<uint64_t>(2 * n + 1)) - n; }
    uint64_t bits() { return rng_(); }

private:
    std::mt19937_64 rng_;
};

Plane randomPlane(Rng& r, double d_lo, double d_hi) { return {normalized(r.unitVec()), r.mixed(d_lo, d_hi)}; }

// The plane with normal n through x, offset rounded once: x is on it only up
// to that rounding.
Plane planeThrough(Vec3 n, Vec3 x) { return {n, -dot(n, x)}; }

TEST(CoefficientPlaneMeet, SideAtMeetOfAxisPlanesIsTheCornerValue) {
    // x = 1, y = 2, z = 3 meet at (1, 2, 3); h = x + y + z - 6 passes through it.
    const Plane x{{1, 0, 0}, -1}, y{{0, 1, 0}, -2}, z{{0, 0, 1}, -3};
    EXPECT_EQ(planeSideAtMeet(x, y, z, {{1, 1, 1}, -6}), 0);
    EXPECT_EQ(planeSideAtMeet(x, y, z, {{1, 1, 1}, -5}), 1);
    EXPECT_EQ(planeSideAtMeet(x, y, z, {{1, 1, 1}, -7}), -1);
    // The order of the three meeting planes and their scale do not matter.
    EXPECT_EQ(planeSideAtMeet(z, x, y, {{1, 1, 1}, -5}), 1);
    EXPECT_EQ(planeSideAtMeet({{-3, 0, 0}, 3}, y, z, {{1, 1, 1}, -5}), 1);
    Vec3 m;
    ASSERT_TRUE(planeMeet(x, y, z, m));
    EXPECT_EQ(m, (Vec3{1, 2, 3}));
}

TEST(CoefficientPlaneMeet, DependentNormalsDoNotMeetInOnePoint) {
    const Plane a{{1, 2, 3}, 1}, b{{2, -1, 0.5}, -4}, c{{3, 1, 3.5}, 7};  // c's normal is a's plus b's
    EXPECT_FALSE(planesMeetInOnePoint(a, b, c));
    EXPECT_EQ(planeSideAtMeet(a, b, c, {{1, 0, 0}, 0}), 0);
    Vec3 m{9, 9, 9};
    EXPECT_FALSE(planeMeet(a, b, c, m));
    EXPECT_EQ(m, (Vec3{9, 9, 9})) << "meet must be left untouched";
    EXPECT_FALSE(planesMeetInOnePoint(a, a, b)) << "a plane twice";
}

TEST(CoefficientPlaneMeet, SideAtMeetMatchesRationals) {
    constexpr uint64_t kSeed = 141;
    Rng r(kSeed);
    const uint64_t before = exactFallbackCounts().coefficient_side;
    int zeros = 0, nonzero_near = 0;
    for (int i = 0; i < 20000; ++i) {
        Plane q[4];
        switch (i % 4) {
            case 0:  // anywhere, offsets of mixed magnitude
                for (Plane& p : q) p = randomPlane(r, -20, 20);
                break;
            case 1: {  // h through the rounded meet of the other three, its offset rounded
                for (int k = 0; k < 3; ++k) q[k] = randomPlane(r, -8, 8);
                Vec3 x;
                if (!planeMeet(q[0], q[1], q[2], x)) x = {};
                q[3] = planeThrough(normalized(r.unitVec()), x);
                break;
            }
            case 2: {  // four planes through one integer point, integer normals: exactly degenerate
                const Vec3 x{double(r.small(50)), double(r.small(50)), double(r.small(50))};
                for (Plane& p : q) {
                    const Vec3 n{double(r.small(6)), double(r.small(6)), double(r.small(6)) + 0.5};
                    p = planeThrough(n, x);
                }
                break;
            }
            default: {  // far from the origin: a point at 1e6, unit normals, offsets a rounding away
                const Vec3 x = Vec3{1e6, -1e6, 2e6} + r.unitVec();
                for (Plane& p : q) p = planeThrough(normalized(r.unitVec()), x);
                break;
            }
        }
        const int want = exactSide(q[0], q[1], q[2], q[3]);
        zeros += want == 0;
        nonzero_near += (i % 4 == 1 || i % 4 == 3) && want != 0;
        ASSERT_EQ(planeSideAtMeet(q[0], q[1], q[2], q[3]), want) << "seed " << kSeed << " case " << i;
        ASSERT_EQ(planeSideAtMeet(q[1], q[0], q[2], q[3]), want) << "seed " << kSeed << " case " << i;
        // Scaling a plane by a positive power of two is the same plane.
        const Plane scaled{q[3].n * 0x1p-40, q[3].d * 0x1p-40};
        ASSERT_EQ(planeSideAtMeet(q[0], q[1], q[2], scaled), want) << "seed " << kSeed << " case " << i;
        ASSERT_EQ(planeSideAtMeet(q[0], q[1], q[2], {-q[3].n, -q[3].d}), -want) << "seed " << kSeed << " case " << i;
    }
    EXPECT_GT(zeros, 4000) << "the integer cases are exactly degenerate";
    EXPECT_GT(nonzero_near, 1000) << "rounded-through cases are decided by the last bits";
    EXPECT_GT(exactFallbackCounts().coefficient_side - before, 5000u) << "the expansion fallback should be reached";
}

TEST(CoefficientPlaneMeet, MeetInOnePointAndRoundedMeetMatchRationals) {
    constexpr uint64_t kSeed = 142;
    Rng r(kSeed);
    const uint64_t before = exactFallbackCounts().coefficient_meet;
    int dependent = 0, meets = 0;
    for (int i = 0; i < 20000; ++i) {
        Plane q[3];
        if (i % 2 == 0) {  // integer normals, the third a combination of the first two or nearly
            const Vec3 a{double(r.small(9)), double(r.small(9)), double(r.small(9))};
            const Vec3 b{double(r.small(9)), double(r.small(9)), double(r.small(9))};
            Vec3 c = a * double(r.small(3)) + b * double(r.small(3));
            if (i % 4 == 2) {  // nearly dependent: one ulp off, then scaled
                c.z = std::nextafter(c.z, 1e9);
                c = c * 0x1p-30;
            }
            q[0] = {a, r.mixed(-3, 3)}, q[1] = {b, r.mixed(-3, 3)}, q[2] = {c, r.mixed(-3, 3)};
        } else {
            for (Plane& p : q) p = randomPlane(r, -20, 20);
        }
        if (q[0].n == Vec3{} || q[1].n == Vec3{} || q[2].n == Vec3{}) continue;
        const QMeet m = meetQ(q[0], q[1], q[2]);
        const bool want = sgn(m.den) != 0;
        ASSERT_EQ(planesMeetInOnePoint(q[0], q[1], q[2]), want) << "seed " << kSeed << " case " << i;
        Vec3 x;
        ASSERT_EQ(planeMeet(q[0], q[1], q[2], x), want) << "seed " << kSeed << " case " << i;
        if (!want) {
            ++dependent;
            continue;
        }
        ++meets;
        // Each coordinate within 4 ulps of the exact one.
        const QVec exact{-m.s.x / m.den, -m.s.y / m.den, -m.s.z / m.den};
        const Q* e[3] = {&exact.x, &exact.y, &exact.z};
        for (int k = 0; k < 3; ++k) {
            const double rounded = e[k]->get_d();
            const double ulp = std::fabs(std::nextafter(rounded, INFINITY) - rounded);
            const Q err = abs(Q(x[k]) - *e[k]);
            ASSERT_LE(err, Q(4 * ulp) + Q(0x1p-1074)) << "seed " << kSeed << " case " << i << " axis " << k;
        }
    }
    EXPECT_GT(dependent, 2000);
    EXPECT_GT(meets, 10000);
    EXPECT_GT(exactFallbackCounts().coefficient_meet - before, 2000u) << "the expansion fallback should be reached";
}

// Offsets from 1e-90 to 1e100 beside each other and normal coefficients down
// to 1e-45 of the largest: inside the documented exact range (2^-650 and
// 2^-200), and nearly parallel planes whose meet is far out.
TEST(CoefficientPlaneMeet, ExactAcrossWideMagnitudes) {
    constexpr uint64_t kSeed = 143;
    Rng r(kSeed);
    int zeros = 0;
    for (int i = 0; i < 6000; ++i) {
        Plane q[4];
        for (Plane& p : q) {
            p = {r.unitVec(), r.mixed(-90, 100)};
            if (r.bits() % 2) p.n[static_cast<int>(r.bits() % 3)] = r.mixed(-45, -30);
        }
        if (i % 3 == 1) q[1].n = q[0].n + Vec3{r.mixed(-12, -8), 0, 0};  // nearly parallel: a far meet
        if (i % 3 == 2) {                                                // h through the rounded meet
            Vec3 x;
            if (planeMeet(q[0], q[1], q[2], x)) q[3].d = -dot(q[3].n, x);
        }
        const int want = exactSide(q[0], q[1], q[2], q[3]);
        zeros += want == 0;
        ASSERT_EQ(planeSideAtMeet(q[0], q[1], q[2], q[3]), want) << "seed " << kSeed << " case " << i;
        const QMeet m = meetQ(q[0], q[1], q[2]);
        Vec3 x;
        ASSERT_EQ(planeMeet(q[0], q[1], q[2], x), sgn(m.den) != 0) << "seed " << kSeed << " case " << i;
        if (sgn(m.den) == 0) continue;
        for (int k = 0; k < 3; ++k) {
            const Q exact = -(k == 0 ? m.s.x : (k == 1 ? m.s.y : m.s.z)) / m.den;
            const double rounded = exact.get_d();
            if (!std::isfinite(rounded) || std::fabs(rounded) > 1e300) continue;
            const double ulp = std::fabs(std::nextafter(rounded, INFINITY) - rounded);
            ASSERT_LE(abs(Q(x[k]) - exact), Q(4 * ulp)) << "seed " << kSeed << " case " << i << " axis " << k;
        }
    }
    EXPECT_LT(zeros, 6000);
}

}  // namespace
}  // namespace solidkit
