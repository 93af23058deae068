// The coordinate range inside which solidkit's exact predicates are exact.
//
// orient2d and orient3d (predicates.h) evaluate a determinant of coordinate
// differences in doubles and, near degeneracy, again with expansion arithmetic.
// Both stages assume that no product overflows or underflows:
//  - with |x| <= kMaxCoordinate = 1e100 every difference is at most 2e100, and
//    orient3d's largest intermediate (its permanent, six products of three
//    differences) is at most 48e300 < DBL_MAX ~ 1.8e308;
//  - every nonzero double with |x| >= kMinNonzeroCoordinate = 1e-80 > 2^-266 is
//    a multiple of 2^-318, so every nonzero difference is at least 2^-318,
//    every nonzero product of three at least 2^-954, and the filter's error bound
//    (about 2^-50 of that) at least 2^-1004: all within the normal range
//    (>= 2^-1022), where rounding is relative and TwoProduct's tails are exact.
// Zero is always inside the range (0 and -0 are exact). Outside it a hull, a cut or
// a containment answer could be silently wrong, so the readers refuse such
// coordinates (io::detail::validateRead): a mesh that needs them is to be rescaled
// (a power of two rescales without rounding).
#pragma once

namespace solidkit {

// The largest coordinate magnitude solidkit computes with exactly.
inline constexpr double kMaxCoordinate = 1e100;
// The smallest nonzero coordinate magnitude solidkit computes with exactly.
inline constexpr double kMinNonzeroCoordinate = 1e-80;

// True when `x` is 0 or kMinNonzeroCoordinate <= |x| <= kMaxCoordinate (false for
// NaN and infinity).
constexpr bool inCoordinateRange(double x) {
    const double a = x < 0 ? -x : x;
    return a == 0 || (a >= kMinNonzeroCoordinate && a <= kMaxCoordinate);
}

}  // namespace solidkit
