// Rounding to float32 and back must round every coordinate. GCC 12.2's SLP
// vectorizer, at -O2, turns Vec3{toF(v.x), toF(v.y), toF(v.z)} into code that
// rounds z only (x and y come back as they were); solidkit builds without that
// pass (CMakeLists.txt), and this test, built with the same flags
// (solidkit_flags), fails when the pass is on. solidkit rounds this way where a
// format stores float32 (binary STL, glTF) and where the ray tracer keeps float
// corners, and decides exactness from the result (roundsInFloat32).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "core/base/math.h"

namespace solidkit {
namespace {

double toF(double x) { return static_cast<double>(static_cast<float>(x)); }

// Not inlined: the pattern the vectorizer broke is a function of its own that
// rounds a Vec3 in place, as the writers and the tracer do.
[[gnu::noinline]] void roundInPlace(Vec3& v, bool round) {
    if (round) v = Vec3{toF(v.x), toF(v.y), toF(v.z)};
}
[[gnu::noinline]] Vec3 rounded(Vec3 v) { return {toF(v.x), toF(v.y), toF(v.z)}; }

TEST(FloatRounding, EveryCoordinateOfAVec3IsRounded) {
    constexpr uint64_t kSeed = 12;
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> u(-1000, 1000);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        Vec3 v = p;
        roundInPlace(v, true);
        const Vec3 w = rounded(p);
        // The reference, one coordinate at a time through a float variable.
        const float fx = static_cast<float>(p.x), fy = static_cast<float>(p.y), fz = static_cast<float>(p.z);
        EXPECT_EQ(v.x, static_cast<double>(fx)) << "seed " << kSeed << ", point " << i;
        EXPECT_EQ(v.y, static_cast<double>(fy)) << "seed " << kSeed << ", point " << i;
        EXPECT_EQ(v.z, static_cast<double>(fz)) << "seed " << kSeed << ", point " << i;
        EXPECT_EQ(w.x, static_cast<double>(fx));
        EXPECT_EQ(w.y, static_cast<double>(fy));
        if (::testing::Test::HasFailure()) return;
    }
}

}  // namespace
}  // namespace solidkit
