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
#include "core/exact/predicates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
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

// ---- Meets of planes given by three points (simplify-hull's exact corners) ----
//
// Plane i through a, b, c is N·x = e with N = (b - a) × (c - a), e = N·a, so
// orient3d(a, b, c, x) = N·x - e. Three planes meet at X = num / den,
// den = N0·(N1 × N2), num = e0 (N1 × N2) + e1 (N2 × N0) + e2 (N0 × N1)
// (Cramer), and a fourth plane's side there is sign(N3·num - e3 den)·sign(den):
// degree 9. An interval evaluation (each operation rounded outward by one ulp)
// decides when it excludes zero; otherwise expansions, compressed after each
// operation (Shewchuk's Compress) so that they stay a few components long.
namespace solidkit {
namespace {

struct Interval {
    double lo = 0, hi = 0;
};

double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

Interval operator+(Interval a, Interval b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Interval operator-(Interval a, Interval b) { return {down(a.lo - b.hi), up(a.hi - b.lo)}; }
Interval operator*(Interval a, Interval b) {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {down(std::min(std::min(p[0], p[1]), std::min(p[2], p[3]))), up(std::max(std::max(p[0], p[1]), std::max(p[2], p[3])))};
}
// The sign the interval proves, or 2 when it straddles zero.
int intervalSign(Interval a) { return a.lo > 0 ? 1 : (a.hi < 0 ? -1 : 2); }

// Shewchuk's Compress: the same value in (nearly) as few components as possible.
Expansion compress(const Expansion& e) {
    if (e.size() < 2) return e;
    std::vector<double> g(e.size());
    size_t bottom = e.size() - 1;
    double q = e.back();
    for (size_t i = e.size() - 1; i-- > 0;) {
        double s, err;
        twoSum(q, e[i], s, err);
        if (err != 0) {
            g[bottom--] = s;
            q = err;
        } else {
            q = s;
        }
    }
    g[bottom] = q;
    Expansion h;
    for (size_t i = bottom + 1; i < g.size(); ++i) {
        double s, err;
        twoSum(g[i], q, s, err);
        if (err != 0) h.push_back(err);
        q = s;
    }
    if (q != 0) h.push_back(q);
    return h;
}

Expansion add(const Expansion& a, const Expansion& b) { return compress(sum(a, b)); }
Expansion sub(const Expansion& a, const Expansion& b) { return compress(sum(a, negate(b))); }
Expansion mul(const Expansion& a, const Expansion& b) { return compress(product(a, b)); }

// The value to about one ulp (the components are non-overlapping, smallest first).
double estimate(const Expansion& e) {
    double s = 0;
    for (double x : e) s += x;
    return s;
}

template <class T>
struct V3 {
    T x, y, z;
};

template <class T, class Add, class Sub, class Mul>
struct Ops {
    Add add;
    Sub sub;
    Mul mul;
    V3<T> cross(const V3<T>& u, const V3<T>& v) const {
        return {sub(mul(u.y, v.z), mul(u.z, v.y)), sub(mul(u.z, v.x), mul(u.x, v.z)), sub(mul(u.x, v.y), mul(u.y, v.x))};
    }
    T dot(const V3<T>& u, const V3<T>& v) const { return add(add(mul(u.x, v.x), mul(u.y, v.y)), mul(u.z, v.z)); }
    V3<T> scale(const V3<T>& u, const T& s) const { return {mul(u.x, s), mul(u.y, s), mul(u.z, s)}; }
    V3<T> plus(const V3<T>& u, const V3<T>& v) const { return {add(u.x, v.x), add(u.y, v.y), add(u.z, v.z)}; }
};

// N and e of a plane, in the arithmetic T.
template <class T, class O>
void planeOf(const O& o, const PointPlane& p, T (*lift)(double), V3<T>& n, T& e) {
    const V3<T> a{lift(p.a.x), lift(p.a.y), lift(p.a.z)};
    const V3<T> u{o.sub(lift(p.b.x), a.x), o.sub(lift(p.b.y), a.y), o.sub(lift(p.b.z), a.z)};
    const V3<T> v{o.sub(lift(p.c.x), a.x), o.sub(lift(p.c.y), a.y), o.sub(lift(p.c.z), a.z)};
    n = o.cross(u, v);
    e = o.dot(n, a);
}

// den and num of the meet of three planes.
template <class T, class O>
void meetOf(const O& o, const V3<T> n[3], const T e[3], T& den, V3<T>& num) {
    const V3<T> c12 = o.cross(n[1], n[2]), c20 = o.cross(n[2], n[0]), c01 = o.cross(n[0], n[1]);
    den = o.dot(n[0], c12);
    num = o.plus(o.plus(o.scale(c12, e[0]), o.scale(c20, e[1])), o.scale(c01, e[2]));
}

Interval liftInterval(double x) { return {x, x}; }
Expansion liftExpansion(double x) { return x == 0 ? Expansion{} : Expansion{x}; }

const auto kIntervalOps = Ops<Interval, Interval (*)(Interval, Interval), Interval (*)(Interval, Interval), Interval (*)(Interval, Interval)>{
    [](Interval a, Interval b) { return a + b; }, [](Interval a, Interval b) { return a - b; }, [](Interval a, Interval b) { return a * b; }};
const auto kExactOps = Ops<Expansion, Expansion (*)(const Expansion&, const Expansion&), Expansion (*)(const Expansion&, const Expansion&),
                           Expansion (*)(const Expansion&, const Expansion&)>{add, sub, mul};

// The planes scaled by one power of two, exactly, bringing the largest
// coordinate to about 2^100; `exponent` is the shift applied. `exact` is false
// when the smallest nonzero coordinate is so much smaller (below about 2^-60
// after scaling, 2^-160 of the largest) that the lowest bits of a product of
// nine could underflow: then the expansion path is not exact.
std::array<PointPlane, 4> scaledPlanes(std::initializer_list<const PointPlane*> planes, int& exponent, bool& exact) {
    double largest = 0, smallest = std::numeric_limits<double>::infinity();
    for (const PointPlane* p : planes)
        for (const Vec3& v : {p->a, p->b, p->c})
            for (int k = 0; k < 3; ++k) {
                largest = std::max(largest, std::fabs(v[k]));
                if (v[k] != 0) smallest = std::min(smallest, std::fabs(v[k]));
            }
    exponent = largest > 0 ? 100 - std::ilogb(largest) : 0;
    exact = largest == 0 || std::ilogb(smallest) + exponent >= -60;
    std::array<PointPlane, 4> out{};
    size_t i = 0;
    for (const PointPlane* p : planes) {
        PointPlane s = *p;
        for (Vec3* v : {&s.a, &s.b, &s.c})
            for (int k = 0; k < 3; ++k) (*v)[k] = std::ldexp((*v)[k], exponent);
        out[i++] = s;
    }
    return out;
}

// The meet of planes s[0..2] (den, and num = den × the meet point) and the
// value of plane s[3] there, scaled by den: its sign times den's is the side.
template <class T, class O>
void sideAtMeet(const O& o, const std::array<PointPlane, 4>& s, T (*lift)(double), T& den, T& side) {
    V3<T> n[4];
    T e[4];
    for (size_t i = 0; i < 4; ++i) planeOf<T>(o, s[i], lift, n[i], e[i]);
    V3<T> num;
    meetOf<T>(o, n, e, den, num);
    side = o.sub(o.dot(n[3], num), o.mul(e[3], den));
}

// n0 · (n1 × n2) of planes s[0..2]: zero exactly when they do not meet in one point.
template <class T, class O>
T normalsTriple(const O& o, const std::array<PointPlane, 4>& s, T (*lift)(double)) {
    V3<T> n[3];
    T e[3];
    for (size_t i = 0; i < 3; ++i) planeOf<T>(o, s[i], lift, n[i], e[i]);
    return o.dot(n[0], o.cross(n[1], n[2]));
}

}  // namespace

int planeSideAtMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, const PointPlane& p) {
    int exponent = 0;
    bool exact = true;
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2, &p}, exponent, exact);
    Interval den, side;
    sideAtMeet(kIntervalOps, s, liftInterval, den, side);
    const int sd = intervalSign(den), sv = intervalSign(side);
    if (sd != 2 && sv != 2) return sd * sv;
    if (!exact) return 1;  // undecidable here: "not through one point", the answer that merges nothing
    Expansion exact_den, exact_side;
    sideAtMeet(kExactOps, s, liftExpansion, exact_den, exact_side);
    return sign(exact_den) * sign(exact_side);
}

bool planesMeetInOnePoint(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2) {
    int exponent = 0;
    bool exact = true;
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2}, exponent, exact);
    if (const int sd = intervalSign(normalsTriple(kIntervalOps, s, liftInterval)); sd != 2) return true;
    if (!exact) return false;  // undecidable here: not known to meet in one point
    return sign(normalsTriple(kExactOps, s, liftExpansion)) != 0;
}

bool planeMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, Vec3& meet) {
    int exponent = 0;
    bool exact = true;  // past the exact range the rounded meet is still within a few ulps of the largest terms
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2}, exponent, exact);
    const auto& o = kExactOps;
    V3<Expansion> n[3];
    Expansion e[3], den;
    V3<Expansion> num;
    for (int i = 0; i < 3; ++i) planeOf<Expansion>(o, s[static_cast<size_t>(i)], liftExpansion, n[i], e[i]);
    meetOf<Expansion>(o, n, e, den, num);
    if (sign(den) == 0) return false;
    // Three roundings (two estimates and the quotient), each within an ulp;
    // the scaled coordinates come back by the same power of two.
    const double d = estimate(den);
    meet = {std::ldexp(estimate(num.x) / d, -exponent), std::ldexp(estimate(num.y) / d, -exponent),
            std::ldexp(estimate(num.z) / d, -exponent)};
    return true;
}

}  // namespace solidkit
