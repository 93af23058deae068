// Exact rational vectors for the tests that check exact predicates against
// GMP (mpq_class holds any double exactly).
#pragma once

#include <gmpxx.h>

#include "core/base/math.h"

namespace solidkit::rational {

using Q = mpq_class;

struct QVec {
    Q x, y, z;
};

inline QVec toQ(Vec3 v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
inline QVec operator-(const QVec& a, const QVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline QVec operator+(const QVec& a, const QVec& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline QVec operator*(const QVec& a, const Q& s) { return {a.x * s, a.y * s, a.z * s}; }
inline QVec crossQ(const QVec& a, const QVec& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Q dotQ(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

}  // namespace solidkit::rational
