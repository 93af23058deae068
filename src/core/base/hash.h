// Hashing for position keys: grid cells of the weld (three integers) and exact
// positions (three doubles).
//
// mix64 is a bijective 64-bit finaliser of the splitmix64 kind (Steele, Lea &
// Flood 2014; the multipliers are Stafford's 2011 "variant 13" of the
// murmur3 finaliser): xor-shifts and odd multiplications, each invertible, so
// distinct inputs never collide in it, and every input bit reaches every
// output bit. Keys of several words are folded one word at a time through it,
// so that the low bits an open-addressing table masks depend on all of them.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

#include "core/base/math.h"

namespace solidkit {

constexpr uint64_t mix64(uint64_t x) {
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    x ^= x >> 31;
    return x;
}

// Hash of a sequence of words: each is added to the running state (offset
// by the golden-ratio increment, so that zeros still move it) and mixed.
constexpr uint64_t hashWords(uint64_t a, uint64_t b, uint64_t c) {
    constexpr uint64_t kStep = 0x9E3779B97F4A7C15ull;
    uint64_t h = mix64(a + kStep);
    h = mix64(h ^ (b + 2 * kStep));
    h = mix64(h ^ (c + 3 * kStep));
    return h;
}

// A weld grid cell, by its integer coordinates.
struct CellKey {
    int64_t x = 0, y = 0, z = 0;
    friend constexpr bool operator==(const CellKey&, const CellKey&) = default;
};
struct CellHash {
    constexpr size_t operator()(const CellKey& k) const noexcept {
        return static_cast<size_t>(hashWords(static_cast<uint64_t>(k.x), static_cast<uint64_t>(k.y), static_cast<uint64_t>(k.z)));
    }
};

// The bits of a coordinate as the weld compares it: -0 is +0 (they are equal
// positions), every other value its own bits.
constexpr uint64_t positionBits(double v) { return std::bit_cast<uint64_t>(v == 0 ? 0.0 : v); }

// An exact position: equal when every coordinate compares equal (-0 == +0;
// NaN is equal to nothing, not even itself).
struct PositionKey {
    Vec3 p;
    friend constexpr bool operator==(const PositionKey& a, const PositionKey& b) { return a.p == b.p; }
};
struct PositionHash {
    constexpr size_t operator()(const PositionKey& k) const noexcept {
        return static_cast<size_t>(hashWords(positionBits(k.p.x), positionBits(k.p.y), positionBits(k.p.z)));
    }
};

}  // namespace solidkit
