// Filtered exact predicates (Shewchuk 1997, "Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", Discrete Comput. Geom. 18).
//
// 1. Evaluate the determinant in doubles from the rounded coordinate differences,
//    with the paper's a-priori error bound (errboundA = (7 + 56ε)ε × permanent for
//    orient3d, (3 + 16ε)ε for orient2d, ε = 2⁻⁵³). If |det| exceeds it, its sign
//    is the exact sign.
// 2. Otherwise recompute exactly with expansions: every difference is an exact
//    two-term sum (TwoDiff), products are exact (TwoProduct through fma), and sums
//    of expansions stay exact (GrowExpansion); the sign of the result is the sign
//    of its largest component.
// Only the rare near-degenerate input pays for step 2.
#include "core/predicates.h"

#include <cmath>
#include <vector>

namespace solidkit {
namespace {

constexpr double kEps = 0x1p-53;  // half an ulp of 1: the unit roundoff of double

using Expansion = std::vector<double>;  // non-overlapping components, increasing magnitude, zeros dropped

// a + b = s + e exactly (Knuth's TwoSum).
inline void twoSum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a;
    e = (a - (s - bv)) + (b - bv);
}

// a * b = p + e exactly.
inline void twoProduct(double a, double b, double& p, double& e) {
    p = a * b;
    e = std::fma(a, b, -p);
}

Expansion difference(double a, double b) {
    double s, e;
    twoSum(a, -b, s, e);
    Expansion r;
    if (e != 0) r.push_back(e);
    if (s != 0) r.push_back(s);
    return r;
}

// e + b, exactly (Grow-Expansion with zero elimination).
Expansion grow(const Expansion& e, double b) {
    Expansion r;
    r.reserve(e.size() + 1);
    double q = b;
    for (double x : e) {
        double s, err;
        twoSum(q, x, s, err);
        if (err != 0) r.push_back(err);
        q = s;
    }
    if (q != 0) r.push_back(q);
    return r;
}

Expansion sum(const Expansion& e, const Expansion& f) {
    Expansion r = e;
    for (double x : f) r = grow(r, x);
    return r;
}

// e * b, exactly: each component's product is split in two and accumulated.
Expansion scale(const Expansion& e, double b) {
    Expansion r;
    for (double x : e) {
        double p, err;
        twoProduct(x, b, p, err);
        r = grow(grow(r, err), p);
    }
    return r;
}

Expansion product(const Expansion& e, const Expansion& f) {
    Expansion r;
    for (double x : f) r = sum(r, scale(e, x));
    return r;
}

Expansion negate(Expansion e) {
    for (double& x : e) x = -x;
    return e;
}

int sign(const Expansion& e) {
    // note: zero elimination keeps the largest component last.
    if (e.empty()) return 0;
    return e.back() > 0 ? 1 : -1;
}

int signOf(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

// A short expansion held inline: the exact path without allocation for the
// common case where every coordinate difference is itself exact (a single double).
struct ShortExpansion {
    double c[32];
    int n = 0;
};

// r = e + b exactly (Grow-Expansion with zero elimination); r must not alias e.
void growInto(const ShortExpansion& e, double b, ShortExpansion& r) {
    r.n = 0;
    double q = b;
    for (int i = 0; i < e.n; ++i) {
        double s, err;
        twoSum(q, e.c[i], s, err);
        if (err != 0) r.c[r.n++] = err;
        q = s;
    }
    if (q != 0) r.c[r.n++] = q;
}

// e += f, exactly.
void addInto(ShortExpansion& e, const ShortExpansion& f) {
    ShortExpansion t;
    for (int i = 0; i < f.n; ++i) {
        growInto(e, f.c[i], t);
        e = t;
    }
}

// a·b - c·d exactly, as an expansion of up to four components.
ShortExpansion crossTerm(double a, double b, double c, double d) {
    double p, pe, q, qe;
    twoProduct(a, b, p, pe);
    twoProduct(c, d, q, qe);
    ShortExpansion r, t;
    for (double x : {pe, p, -qe, -q}) {
        growInto(r, x, t);
        r = t;
    }
    return r;
}

// e·w exactly (each component's product is two doubles).
ShortExpansion scaled(const ShortExpansion& e, double w) {
    ShortExpansion r, t;
    for (int i = 0; i < e.n; ++i) {
        double p, err;
        twoProduct(e.c[i], w, p, err);
        growInto(r, err, t);
        growInto(t, p, r);
    }
    return r;
}

int orient3dShort(const double u[3], const double v[3], const double w[3]) {
    ShortExpansion det = scaled(crossTerm(u[1], v[2], u[2], v[1]), w[0]);
    addInto(det, scaled(crossTerm(u[2], v[0], u[0], v[2]), w[1]));
    addInto(det, scaled(crossTerm(u[0], v[1], u[1], v[0]), w[2]));
    return det.n == 0 ? 0 : (det.c[det.n - 1] > 0 ? 1 : -1);
}

int orient3dExact(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
    {
        double u[3], v[3], w[3];
        bool exact = true;
        for (int k = 0; k < 3 && exact; ++k) {
            double e1, e2, e3;
            twoSum(b[k], -a[k], u[k], e1);
            twoSum(c[k], -a[k], v[k], e2);
            twoSum(p[k], -a[k], w[k], e3);
            exact = e1 == 0 && e2 == 0 && e3 == 0;
        }
        if (exact) return orient3dShort(u, v, w);
    }
    Expansion u[3], v[3], w[3];
    for (int k = 0; k < 3; ++k) {
        u[k] = difference(b[k], a[k]);
        v[k] = difference(c[k], a[k]);
        w[k] = difference(p[k], a[k]);
    }
    // (u × v) · w
    const Expansion cx = sum(product(u[1], v[2]), negate(product(u[2], v[1])));
    const Expansion cy = sum(product(u[2], v[0]), negate(product(u[0], v[2])));
    const Expansion cz = sum(product(u[0], v[1]), negate(product(u[1], v[0])));
    return sign(sum(sum(product(cx, w[0]), product(cy, w[1])), product(cz, w[2])));
}

}  // namespace

int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
    const Vec3 u = b - a, v = c - a, w = p - a;
    const double uvx = u.y * v.z, uvx2 = u.z * v.y;
    const double uvy = u.z * v.x, uvy2 = u.x * v.z;
    const double uvz = u.x * v.y, uvz2 = u.y * v.x;
    const double det = (uvx - uvx2) * w.x + (uvy - uvy2) * w.y + (uvz - uvz2) * w.z;
    const double permanent = (std::fabs(uvx) + std::fabs(uvx2)) * std::fabs(w.x) +
                             (std::fabs(uvy) + std::fabs(uvy2)) * std::fabs(w.y) +
                             (std::fabs(uvz) + std::fabs(uvz2)) * std::fabs(w.z);
    const double bound = (7 + 56 * kEps) * kEps * permanent;
    if (det > bound || -det > bound) return signOf(det);
    return orient3dExact(a, b, c, p);
}

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
    const double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
    const double det = l - r;
    const double bound = (3 + 16 * kEps) * kEps * (std::fabs(l) + std::fabs(r));
    if (det > bound || -det > bound) return signOf(det);
    const Expansion ux = difference(bx, ax), uy = difference(by, ay), vx = difference(cx, ax), vy = difference(cy, ay);
    return sign(sum(product(ux, vy), negate(product(uy, vx))));
}

}  // namespace solidkit
