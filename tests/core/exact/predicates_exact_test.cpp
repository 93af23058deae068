// Every public exact predicate against GMP rationals (mpq_class holds any double
// exactly), on inputs whose coordinate differences are not exact in double:
// mixed magnitudes (1e-30 beside 1e30), large offsets beside small ones, and
// configurations that are degenerate in real numbers but rounded to double, so
// that the sign is decided by the last bits. These inputs reach the expansion
// fallbacks, which the integer-grid tests of predicates_test.cpp (whose
// differences are always exact) never do past the short path; the fallback
// counters show that they are reached.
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

int exactOrient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
    const QVec qa = toQ(a);
    return sgn(dotQ(crossQ(toQ(b) - qa, toQ(c) - qa), toQ(p) - qa));
}

int exactOrient2d(double ax, double ay, double bx, double by, double cx, double cy) {
    const Q det = (Q(bx) - Q(ax)) * (Q(cy) - Q(ay)) - (Q(by) - Q(ay)) * (Q(cx) - Q(ax));
    return sgn(det);
}

// N·x = e of a plane through three points.
struct QPlane {
    QVec n;
    Q e;
};
QPlane planeQ(const PointPlane& p) {
    const QVec a = toQ(p.a);
    QPlane q;
    q.n = crossQ(toQ(p.b) - a, toQ(p.c) - a);
    q.e = dotQ(q.n, a);
    return q;
}

// The meet of three planes by Cramer's rule: X = num / den.
struct QMeet {
    Q den;
    QVec num;
};
QMeet meetQ(const PointPlane& p0, const PointPlane& p1, const PointPlane& p2) {
    const QPlane q0 = planeQ(p0), q1 = planeQ(p1), q2 = planeQ(p2);
    const QVec c12 = crossQ(q1.n, q2.n), c20 = crossQ(q2.n, q0.n), c01 = crossQ(q0.n, q1.n);
    return {dotQ(q0.n, c12), c12 * q0.e + c20 * q1.e + c01 * q2.e};
}

// Side of plane p at the meet of p0, p1, p2: sign(N·num - e den) × sign(den).
int exactSideAtMeet(const PointPlane& p0, const PointPlane& p1, const PointPlane& p2, const PointPlane& p) {
    const QMeet m = meetQ(p0, p1, p2);
    const QPlane q = planeQ(p);
    return sgn(dotQ(q.n, m.num) - q.e * m.den) * sgn(m.den);
}

// A double of random sign and magnitude 10^[lo, hi).
class Mixed {
public:
    Mixed(uint64_t seed, double lo, double hi) : rng_(seed), exponent_(lo, hi), unit_(-1, 1) {}
    double operator()() {
        const double x = std::pow(10.0, exponent_(rng_));
        return rng_() % 2 ? x : -x;
    }
    double unit() { return unit_(rng_); }
    Vec3 vec() { return {(*this)(), (*this)(), (*this)()}; }
    Vec3 unitVec() { return {unit(), unit(), unit()}; }
    uint64_t bits() { return rng_(); }

private:
    std::mt19937_64 rng_;
    std::uniform_real_distribution<double> exponent_, unit_;
};

// Whether b - a is not a double: the difference the fallback must carry in two parts.
bool inexactDifference(double a, double b) { return Q(b - a) != Q(b) - Q(a); }

TEST(PredicatesExact, Orient3dMatchesRationalsOnMixedMagnitudes) {
    constexpr uint64_t kSeed = 31;
    Mixed r(kSeed, -30, 30);
    const ExactFallbackCounts before = exactFallbackCounts();
    int inexact = 0, zeros = 0;
    for (int i = 0; i < 30000; ++i) {
        Vec3 a = r.vec(), b = r.vec(), c = r.vec(), p;
        switch (i % 5) {
            case 0:  // anywhere
                p = r.vec();
                break;
            case 1:  // on the plane of a, b, c, rounded: the last bits decide
                p = a + (b - a) * r.unit() + (c - a) * r.unit();
                break;
            case 2:  // a, b, c on a line, rounded: a nearly degenerate triangle
                c = a + (b - a) * r.unit();
                p = r.vec();
                break;
            case 3: {  // large offsets beside small ones: 1e8 plus a few units, and a few units
                const Vec3 o{1e8, -1e8, 1e8};
                a = o + r.unitVec();
                b = r.unitVec() * 3.0;
                c = o * 0.5 + r.unitVec();
                p = a + (b - a) * r.unit() + (c - a) * r.unit();
                break;
            }
            default:  // p one of the corners, moved by an ulp or not at all
                p = b;
                p.x = std::nextafter(p.x, r.bits() % 2 ? INFINITY : -INFINITY);
                if (r.bits() % 3 == 0) p = b;
                break;
        }
        const int expected = exactOrient3d(a, b, c, p);
        zeros += expected == 0;
        for (int k = 0; k < 3; ++k) inexact += inexactDifference(a[k], b[k]) || inexactDifference(a[k], p[k]);
        ASSERT_EQ(orient3d(a, b, c, p), expected) << "seed " << kSeed << " case " << i;
        // The same decision from the other orders of the same four points.
        ASSERT_EQ(orient3d(b, c, a, p), expected) << "seed " << kSeed << " case " << i;
        ASSERT_EQ(orient3d(a, c, b, p), -expected) << "seed " << kSeed << " case " << i;
    }
    const ExactFallbackCounts after = exactFallbackCounts();
    EXPECT_GT(inexact, 30000) << "the inputs should have inexact coordinate differences";
    EXPECT_GT(zeros, 100) << "some inputs should be exactly degenerate";
    EXPECT_GT(after.orient3d_inexact_differences - before.orient3d_inexact_differences, 5000u)
        << "the expansion fallback with two-part differences should be reached";
}

TEST(PredicatesExact, Orient2dMatchesRationalsOnMixedMagnitudes) {
    constexpr uint64_t kSeed = 32;
    Mixed r(kSeed, -30, 30);
    const ExactFallbackCounts before = exactFallbackCounts();
    int zeros = 0;
    for (int i = 0; i < 30000; ++i) {
        double ax = r(), ay = r(), bx = r(), by = r(), cx, cy;
        switch (i % 4) {
            case 0:
                cx = r(), cy = r();
                break;
            case 1: {  // on the line through a and b, rounded
                const double t = r.unit();
                cx = ax + (bx - ax) * t, cy = ay + (by - ay) * t;
                break;
            }
            case 2: {  // far out on the line, beyond b
                const double t = 1 + std::fabs(r());
                cx = ax + (bx - ax) * t, cy = ay + (by - ay) * t;
                break;
            }
            default: {  // near 1e8, a few units apart, and one point near the origin
                ax = 1e8 + r.unit(), ay = 1e8 + r.unit();
                bx = r.unit(), by = r.unit();
                const double t = r.unit();
                cx = ax + (bx - ax) * t, cy = ay + (by - ay) * t;
                break;
            }
        }
        const int expected = exactOrient2d(ax, ay, bx, by, cx, cy);
        zeros += expected == 0;
        ASSERT_EQ(orient2d(ax, ay, bx, by, cx, cy), expected) << "seed " << kSeed << " case " << i;
        ASSERT_EQ(orient2d(bx, by, cx, cy, ax, ay), expected) << "seed " << kSeed << " case " << i;
        ASSERT_EQ(orient2d(bx, by, ax, ay, cx, cy), -expected) << "seed " << kSeed << " case " << i;
    }
    EXPECT_GT(zeros, 100);
    EXPECT_GT(exactFallbackCounts().orient2d - before.orient2d, 5000u) << "the expansion fallback should be reached";
}

// Three points of a plane through x with directions u and v, each rounded to
// double: the plane passes x only up to the roundings.
PointPlane planeThrough(Vec3 x, Vec3 u, Vec3 v, Mixed& r) {
    return {x + u * r.unit(), x + v * r.unit(), x + (u + v) * r.unit()};
}

// Random planes of mixed magnitudes within the range where the plane predicates
// are exact (every nonzero coordinate more than 2^-160 times the largest: here
// 1e-20 to 1e20).
TEST(PredicatesExact, PlaneSideAtMeetMatchesRationals) {
    constexpr uint64_t kSeed = 33;
    Mixed r(kSeed, -20, 20);
    const ExactFallbackCounts before = exactFallbackCounts();
    int zeros = 0, decided_by_bits = 0;
    for (int i = 0; i < 6000; ++i) {
        PointPlane q[4];
        if (i % 3 == 0) {  // anywhere
            for (PointPlane& p : q) p = {r.vec(), r.vec(), r.vec()};
        } else if (i % 3 == 1) {  // four planes through one point, rounded
            const Vec3 x = r.vec();
            for (PointPlane& p : q) p = planeThrough(x, r.vec(), r.vec(), r);
        } else {  // through one point exactly: small integers, planes spanned from an integer point
            const Vec3 x{double(r.bits() % 64), double(r.bits() % 64), double(r.bits() % 64)};
            for (PointPlane& p : q) {
                const Vec3 u{double(r.bits() % 9) - 4, double(r.bits() % 9) - 4, double(r.bits() % 9) - 4};
                const Vec3 v{double(r.bits() % 9) - 4, double(r.bits() % 9) - 4, double(r.bits() % 9) - 4};
                p = {x + u, x + v, x + u * 2.0 - v};
            }
        }
        const int expected = exactSideAtMeet(q[0], q[1], q[2], q[3]);
        zeros += expected == 0;
        decided_by_bits += i % 3 == 1 && expected != 0;
        ASSERT_EQ(planeSideAtMeet(q[0], q[1], q[2], q[3]), expected) << "seed " << kSeed << " case " << i;
        // Swapping two of the meeting planes changes neither the point nor the side.
        ASSERT_EQ(planeSideAtMeet(q[1], q[0], q[2], q[3]), expected) << "seed " << kSeed << " case " << i;
    }
    EXPECT_GT(zeros, 500);
    EXPECT_GT(decided_by_bits, 500);
    EXPECT_GT(exactFallbackCounts().plane_side - before.plane_side, 2000u) << "the expansion fallback should be reached";
}

TEST(PredicatesExact, PlanesMeetInOnePointAndPlaneMeetMatchRationals) {
    constexpr uint64_t kSeed = 34;
    Mixed r(kSeed, -20, 20);
    const ExactFallbackCounts before = exactFallbackCounts();
    int dependent = 0, meets = 0;
    for (int i = 0; i < 6000; ++i) {
        PointPlane q[3];
        if (i % 3 == 0) {  // anywhere
            for (PointPlane& p : q) p = {r.vec(), r.vec(), r.vec()};
        } else if (i % 3 == 1) {  // three planes containing one direction d, rounded: normals nearly dependent
            const Vec3 d = r.vec();
            for (PointPlane& p : q) p = planeThrough(r.vec(), d, r.vec(), r);
        } else {  // normals dependent exactly: every plane contains the direction (1, 2, 0)
            for (PointPlane& p : q) {
                const Vec3 x{double(r.bits() % 64), double(r.bits() % 64), double(r.bits() % 64)};
                const Vec3 w{double(r.bits() % 9) - 4, double(r.bits() % 9) - 4, double(r.bits() % 9) - 4};
                const Vec3 d{1, 2, 0};
                p = {x, x + d * double(r.bits() % 5 + 1), x + w};
            }
        }
        const QMeet m = meetQ(q[0], q[1], q[2]);
        const bool one_point = sgn(m.den) != 0;
        dependent += !one_point;
        ASSERT_EQ(planesMeetInOnePoint(q[0], q[1], q[2]), one_point) << "seed " << kSeed << " case " << i;
        Vec3 x{7, 7, 7};
        ASSERT_EQ(planeMeet(q[0], q[1], q[2], x), one_point) << "seed " << kSeed << " case " << i;
        if (!one_point) {
            EXPECT_EQ(x, (Vec3{7, 7, 7})) << "untouched when there is no single point";
            continue;
        }
        ++meets;
        // Each coordinate within a few ulps of the exact one (three roundings).
        const Q exact[3] = {m.num.x / m.den, m.num.y / m.den, m.num.z / m.den};
        for (int k = 0; k < 3; ++k) {
            const Q error = abs(Q(x[k]) - exact[k]);
            ASSERT_LE(error, abs(exact[k]) * Q(std::ldexp(1.0, -50)))
                << "seed " << kSeed << " case " << i << " coordinate " << k << ": " << x[k] << " vs " << exact[k].get_d();
        }
    }
    EXPECT_GT(dependent, 1000);
    EXPECT_GT(meets, 2000);
    EXPECT_GT(exactFallbackCounts().planes_meet - before.planes_meet, 1000u) << "the expansion fallback should be reached";
}

// Past the exact range (1e-30 beside 1e30) an input the filter cannot decide gets
// the documented answer: planeSideAtMeet +1, planesMeetInOnePoint false. Every
// other answer is the exact one. planeMeet computes there too, in its wider
// buffers (an expansion that outgrew them would throw).
TEST(PredicatesExact, PlanePredicatesPastTheExactRangeAnswerExactlyOrAsDocumented) {
    constexpr uint64_t kSeed = 35;
    Mixed r(kSeed, -30, 30);
    for (int i = 0; i < 3000; ++i) {
        const Vec3 x = r.vec();
        PointPlane q[4];
        for (PointPlane& p : q) p = planeThrough(x, r.vec(), r.vec(), r);
        const int expected = exactSideAtMeet(q[0], q[1], q[2], q[3]);
        const int side = planeSideAtMeet(q[0], q[1], q[2], q[3]);
        ASSERT_TRUE(side == expected || side == 1) << "seed " << kSeed << " case " << i;
        const bool one_point = sgn(meetQ(q[0], q[1], q[2]).den) != 0;
        const bool meets = planesMeetInOnePoint(q[0], q[1], q[2]);
        ASSERT_TRUE(meets == one_point || !meets) << "seed " << kSeed << " case " << i;
        Vec3 m;
        planeMeet(q[0], q[1], q[2], m);
    }
}

// exactCross: each coordinate within an ulp of the exact cross product, on
// slivers (c within 1e-9 to 1e-15 of the line ab, where a floating cross
// product loses every digit) at several magnitudes; exactly zero on collinear points.
TEST(PredicatesExact, ExactCrossMatchesRationalsOnSlivers) {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(-1, 1), t(0.1, 0.9), exponent(-15, -9);
    for (int trial = 0; trial < 2000; ++trial) {
        const double scale = std::ldexp(1.0, static_cast<int>(rng() % 40) - 20);
        const Vec3 a{u(rng) * scale, u(rng) * scale, u(rng) * scale}, b{u(rng) * scale, u(rng) * scale, u(rng) * scale};
        const double off = std::pow(10.0, exponent(rng)) * scale;
        const Vec3 c = a + (b - a) * t(rng) + Vec3{u(rng), u(rng), u(rng)} * off;
        const Vec3 n = exactCross(a, b, c);
        const rational::QVec q = rational::crossQ(rational::toQ(b) - rational::toQ(a), rational::toQ(c) - rational::toQ(a));
        const rational::Q* exact[3] = {&q.x, &q.y, &q.z};
        for (int k = 0; k < 3; ++k) {
            const double e = exact[k]->get_d();
            EXPECT_LE(std::fabs(n[k] - e), 0x1p-51 * std::fabs(e)) << "trial " << trial << " coordinate " << k;
        }
    }
    // Collinear exactly (dyadic points on one line): zero, not rounding noise.
    const Vec3 a{0.5, -0.25, 0.75}, step{0.125, 0.25, -0.0625};
    EXPECT_EQ(exactCross(a, a + step, a + step * 3.0), (Vec3{0, 0, 0}));
}

}  // namespace
}  // namespace solidkit
