// Watertightness needs products rounded one at a time. The ray-triangle test
// (src/core/query/watertight.h) computes the edge function of edge b -> c as cx*by - cy*bx; the
// neighbour across that edge computes bx*cy - by*cx for c -> b, and the two are
// exact negations of each other only when each product is rounded on its own.
// A compiler that contracts a*b - c*d into fma(a, b, -(c*d)) (GCC does by default
// for C++ when the target has FMA: arm64, -march=native on x86) rounds one
// product and not the other, so a ray through the shared edge can miss both
// triangles or hit both. solidkit builds its targets with -ffp-contract=off; this
// test is built with the same flags (solidkit_flags) and fails when they contract.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace {

// The edge functions of one triangle of sheared corners, written as watertight.h
// writes them: U for b -> c, V for c -> a, W for a -> b. Not inlined, so that
// the two triangles' values come from separate evaluations, as in a ray query
// (inlined into one expression, the compiler may rewrite one as the negation of
// the other, which hides what it does to each).
struct P2 {
    double x, y;
};
struct EdgeFunctions {
    double U, V, W;
};
[[gnu::noinline]] EdgeFunctions edgeFunctions(P2 a, P2 b, P2 c) {
    return {c.x * b.y - c.y * b.x, a.x * c.y - a.y * c.x, b.x * a.y - b.y * a.x};
}

// Triangles (a, b, c) and (c, b, d) share the edge b - c: U of the first (b -> c)
// and W of the second (c -> b) must be exact negations, at every point.
TEST(FpContract, EdgeFunctionsOfASharedEdgeAreExactNegations) {
    constexpr uint64_t kSeed = 2026;
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> u(-1, 1);
    size_t mismatches = 0;
    int first = -1;
    for (int i = 0; i < 20000; ++i) {
        const P2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, c{u(rng), u(rng)}, d{u(rng), u(rng)};
        const double own = edgeFunctions(a, b, c).U, other = edgeFunctions(c, b, d).W;
        if (!(own == -other)) {
            ++mismatches;
            if (first < 0) first = i;
        }
    }
    EXPECT_EQ(mismatches, 0u) << "seed " << kSeed << ": first at edge " << first
                              << " (the compiler contracted a*b - c*d into a fused multiply-add)";
}

// Edges that pass within rounding of the ray (the origin of the sheared plane):
// the two sides' functions may be zero, or of opposite signs, never the same
// sign, or a ray through the edge would hit both triangles or neither.
TEST(FpContract, NeverTheSameSignOnBothSidesOfAnEdge) {
    constexpr uint64_t kSeed = 7;
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> u(-1, 1), w(0.1, 1);
    size_t same_sign = 0;
    for (int i = 0; i < 20000; ++i) {
        // b and c on nearly opposite sides of the origin: c = -s b, off the line by rounding.
        const P2 b{u(rng), u(rng)};
        const double s = w(rng);
        const P2 c{-s * b.x * (1 + 0x1p-52 * u(rng)), -s * b.y};
        const P2 a{u(rng), u(rng)}, d{-a.x, -a.y};
        const double own = edgeFunctions(a, b, c).U, other = edgeFunctions(c, b, d).W;
        same_sign += (own > 0 && other > 0) || (own < 0 && other < 0);
    }
    EXPECT_EQ(same_sign, 0u) << "seed " << kSeed;
}

}  // namespace
