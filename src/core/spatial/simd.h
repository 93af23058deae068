// Four floats side by side, for the wide tree's box tests (wide_tree.h).
#pragma once

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace solidkit {

// SSE where the target has it, plain arrays elsewhere (the same arithmetic,
// one lane at a time). max/min return their second argument when either is
// NaN, as MAXPS and MINPS do; the slab test relies on it.
#if defined(__SSE2__)
struct F4 {
    __m128 v;
    static F4 load(const float* p) { return {_mm_load_ps(p)}; }
    static F4 splat(float x) { return {_mm_set1_ps(x)}; }
    friend F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
    friend F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
    friend F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
    friend F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
    friend F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
    friend F4 abs(F4 a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
    // Bit k set where a[k] <= b[k].
    friend unsigned lessEqual(F4 a, F4 b) { return static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(a.v, b.v))); }
    void store(float* p) const { _mm_storeu_ps(p, v); }
};
#else
struct F4 {
    float v[4];
    static F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
    static F4 splat(float x) { return {{x, x, x, x}}; }
    template <class Op>
    friend F4 lanes(F4 a, F4 b, Op op) {
        return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
    }
    friend F4 operator+(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x + y; }); }
    friend F4 operator-(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x - y; }); }
    friend F4 operator*(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x * y; }); }
    friend F4 max(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x > y ? x : y; }); }
    friend F4 min(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x < y ? x : y; }); }
    friend F4 abs(F4 a) { return {{std::fabs(a.v[0]), std::fabs(a.v[1]), std::fabs(a.v[2]), std::fabs(a.v[3])}}; }
    friend unsigned lessEqual(F4 a, F4 b) {
        unsigned m = 0;
        for (int k = 0; k < 4; ++k) m |= unsigned(a.v[k] <= b.v[k]) << k;
        return m;
    }
    void store(float* p) const { std::copy(v, v + 4, p); }
};
#endif

}  // namespace solidkit
