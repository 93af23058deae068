// The position hashes: the finaliser is a bijection that avalanches, nearby
// cells do not collide, and equal positions (+0 and -0 included) hash alike.
#include "core/base/hash.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <unordered_set>

namespace solidkit {
namespace {

// mix64 has the inverse below (each step undone in reverse order), so it
// loses nothing: no two inputs share an output.
uint64_t unmix64(uint64_t x) {
    auto unshift = [](uint64_t y, int s) {  // inverse of y ^= y >> s
        uint64_t r = y;
        for (int k = s; k < 64; k += s) r = y ^ (r >> s);
        return r;
    };
    // Inverses of the two odd multipliers modulo 2^64, by Newton's iteration.
    auto inverse = [](uint64_t a) {
        uint64_t r = a;
        for (int i = 0; i < 6; ++i) r *= 2 - a * r;
        return r;
    };
    x = unshift(x, 31);
    x *= inverse(0x94D049BB133111EBull);
    x = unshift(x, 27);
    x *= inverse(0xBF58476D1CE4E5B9ull);
    x = unshift(x, 30);
    return x;
}

TEST(Hash, Mix64IsInvertible) {
    std::mt19937_64 rng(1);
    for (int i = 0; i < 1000; ++i) {
        const uint64_t x = rng();
        EXPECT_EQ(unmix64(mix64(x)), x);
    }
    EXPECT_EQ(unmix64(mix64(0)), 0u);
}

// Flipping any one input bit flips each output bit about half the time.
TEST(Hash, Mix64Avalanches) {
    std::mt19937_64 rng(2);
    const int samples = 2000;
    for (int bit = 0; bit < 64; ++bit) {
        std::array<int, 64> flips{};
        for (int s = 0; s < samples; ++s) {
            const uint64_t x = rng();
            const uint64_t d = mix64(x) ^ mix64(x ^ (uint64_t{1} << bit));
            for (int o = 0; o < 64; ++o) flips[static_cast<size_t>(o)] += static_cast<int>((d >> o) & 1);
        }
        for (int o = 0; o < 64; ++o) {
            const double rate = flips[static_cast<size_t>(o)] / double(samples);
            EXPECT_GT(rate, 0.4) << "input bit " << bit << ", output bit " << o;
            EXPECT_LT(rate, 0.6) << "input bit " << bit << ", output bit " << o;
        }
    }
}

// A 64^3 grid of neighbouring cells (negative ones too): no two share a full
// hash, and the low 18 bits an open-addressing table of 2^18 slots would use
// fill its slots about as evenly as random placement does.
TEST(Hash, NearbyCellsDoNotCollide) {
    const CellHash hash;
    std::unordered_set<uint64_t> seen;
    std::vector<int> slot(1 << 18, 0);
    for (int64_t x = -32; x < 32; ++x)
        for (int64_t y = -32; y < 32; ++y)
            for (int64_t z = -32; z < 32; ++z) {
                const uint64_t h = hash(CellKey{x, y, z});
                EXPECT_TRUE(seen.insert(h).second) << x << " " << y << " " << z;
                ++slot[h & ((1 << 18) - 1)];
            }
    // 2^18 keys in 2^18 slots: a random placement leaves e^-1 ≈ 36.8% empty.
    const auto empty = static_cast<double>(std::count(slot.begin(), slot.end(), 0)) / static_cast<double>(slot.size());
    EXPECT_GT(empty, 0.35);
    EXPECT_LT(empty, 0.39);
    EXPECT_LE(*std::max_element(slot.begin(), slot.end()), 12);
}

TEST(Hash, OrderOfCoordinatesMatters) {
    const CellHash hash;
    EXPECT_NE(hash({1, 2, 3}), hash({3, 2, 1}));
    EXPECT_NE(hash({0, 0, 1}), hash({0, 1, 0}));
    EXPECT_NE(hash({0, 0, 0}), hash({0, 0, 1}));
}

TEST(Hash, PlusAndMinusZeroAreOnePosition) {
    const PositionHash hash;
    const PositionKey plus{{0.0, 1.5, 0.0}}, minus{{-0.0, 1.5, -0.0}};
    EXPECT_TRUE(plus == minus);
    EXPECT_EQ(hash(plus), hash(minus));
    EXPECT_EQ(positionBits(-0.0), positionBits(0.0));
    EXPECT_EQ(positionBits(0.0), 0u);
    // Neighbouring doubles are different positions and hash apart.
    const double next = std::nextafter(1.5, 2.0);
    EXPECT_FALSE(plus == (PositionKey{{0.0, next, 0.0}}));
    EXPECT_NE(hash(plus), hash(PositionKey{{0.0, next, 0.0}}));
    EXPECT_EQ(positionBits(next), std::bit_cast<uint64_t>(next));
    // NaN is no position's equal, its own neither.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE((PositionKey{{nan, 0, 0}}) == (PositionKey{{nan, 0, 0}}));
}

}  // namespace
}  // namespace solidkit
