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
// Only the rare near-degenerate input pays for step 2, and it allocates nothing:
// every expansion lives in a fixed buffer on the stack whose size is the worst
// case of the quantity it holds (derived where each size is chosen below).
#include "core/exact/predicates.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "core/base/error.h"

namespace solidkit {
namespace {

constexpr double kEps = 0x1p-53;  // half an ulp of 1: the unit roundoff of double

// How often each exact fallback ran (exactFallbackCounts()).
std::atomic<uint64_t> g_orient2d_exact{0}, g_orient3d_exact{0}, g_orient3d_inexact_differences{0}, g_plane_side_exact{0}, g_point_plane_exact{0},
    g_planes_meet_exact{0}, g_coefficient_side_exact{0},
    g_coefficient_meet_exact{0};
void count(std::atomic<uint64_t>& counter) { counter.fetch_add(1, std::memory_order_relaxed); }

// ---- Expansion arithmetic on fixed buffers ----
//
// An expansion is a sum of doubles, nonoverlapping (the lowest set bit of each
// component lies above the highest set bit of the one before it), in increasing
// magnitude, zeros dropped. Every routine below returns a nonoverlapping
// expansion when given nonoverlapping ones (Shewchuk's theorems for
// Grow-Expansion, Scale-Expansion and Compress; TwoSum is exact for all doubles),
// so its components occupy disjoint ranges of bit positions: no expansion ever
// has more components than the bit positions its components can occupy. That
// count, and the growth of each operation, size the buffers.

// a + b = s + e exactly (Knuth's TwoSum).
inline void twoSum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a;
    e = (a - (s - bv)) + (b - bv);
}

// a * b = p + e exactly (when a * b neither overflows nor underflows).
inline void twoProduct(double a, double b, double& p, double& e) {
    p = a * b;
    e = std::fma(a, b, -p);
}

[[noreturn]] void overflow() {
    throw Error(Errc::Internal, "exact predicates: an expansion outgrew the bound derived for it");
}

// h = e + b exactly (Grow-Expansion with zero elimination); h may be e (each
// component is written at or below the index it is read from). Returns h's
// length, at most n + 1; `cap` is h's capacity.
int grow(const double* e, int n, double b, double* h, int cap) {
    int k = 0;
    double q = b;
    for (int i = 0; i < n; ++i) {
        double s, err;
        twoSum(q, e[i], s, err);
        if (err != 0) h[k++] = err;
        q = s;
    }
    if (q != 0) {
        if (k == cap) overflow();
        h[k++] = q;
    }
    return k;
}

// h += f exactly, one component at a time (h has length n, capacity cap).
int addTo(double* h, int n, const double* f, int nf, int cap) {
    for (int j = 0; j < nf; ++j) n = grow(h, n, f[j], h, cap);
    return n;
}

// h = e × b exactly: each component's product is two doubles, grown in one by
// one; h must not be e. At most 2n components.
int scaleTo(const double* e, int n, double b, double* h, int cap) {
    int k = 0;
    for (int i = 0; i < n; ++i) {
        double p, err;
        twoProduct(e[i], b, p, err);
        k = grow(h, k, err, h, cap);
        k = grow(h, k, p, h, cap);
    }
    return k;
}

// h = e × f exactly: the sum of e × f_j over f's components; `scratch` holds
// one e × f_j (capacity scratch_cap). At most 2 ne nf components.
int productTo(const double* e, int ne, const double* f, int nf, double* h, int cap, double* scratch, int scratch_cap) {
    int k = 0;
    for (int j = 0; j < nf; ++j) {
        const int m = scaleTo(e, ne, f[j], scratch, scratch_cap);
        k = addTo(h, k, scratch, m, cap);
    }
    return k;
}

// Shewchuk's Compress, in place: the same value in (nearly) as few components
// as possible. Never lengthens.
int compress(double* e, int n) {
    if (n < 2) return n;
    int bottom = n - 1;
    double q = e[n - 1];
    for (int i = n - 1; i-- > 0;) {
        double s, err;
        twoSum(q, e[i], s, err);
        if (err != 0) {
            e[bottom--] = s;
            q = err;
        } else {
            q = s;
        }
    }
    e[bottom] = q;
    int k = 0;
    for (int i = bottom + 1; i < n; ++i) {
        double s, err;
        twoSum(e[i], q, s, err);
        if (err != 0) e[k++] = err;
        q = s;
    }
    if (q != 0) e[k++] = q;
    return k;
}

// An expansion of at most N components, inline.
template <int N>
struct Expansion {
    static constexpr int kCapacity = N;
    double c[N];
    int n = 0;

    Expansion() = default;
    Expansion(const Expansion& o) : n(o.n) { std::copy(o.c, o.c + o.n, c); }
    Expansion& operator=(const Expansion& o) {
        n = o.n;
        std::copy(o.c, o.c + o.n, c);
        return *this;
    }
    // The sign of the value: that of the largest component, which zero elimination keeps last.
    int sign() const { return n == 0 ? 0 : (c[n - 1] > 0 ? 1 : -1); }
    // The value to about one ulp (components are nonoverlapping, smallest first).
    double estimate() const {
        double s = 0;
        for (int i = 0; i < n; ++i) s += c[i];
        return s;
    }
};

template <int N>
Expansion<N> negated(Expansion<N> e) {
    for (int i = 0; i < e.n; ++i) e.c[i] = -e.c[i];
    return e;
}

// ---- orient2d and orient3d: buffers sized by the operations' growth ----
//
// A difference of two doubles has at most 2 components; a sum of expansions of
// A and B components at most A + B; e × f at most 2AB. The sizes follow the
// formula of each predicate, so the types carry them.

// a - b exactly: at most two components.
Expansion<2> difference(double a, double b) {
    double s, e;
    twoSum(a, -b, s, e);
    Expansion<2> r;
    if (e != 0) r.c[r.n++] = e;
    if (s != 0) r.c[r.n++] = s;
    return r;
}

template <int A, int B>
Expansion<A + B> sum(const Expansion<A>& e, const Expansion<B>& f) {
    Expansion<A + B> r;
    std::copy(e.c, e.c + e.n, r.c);
    r.n = addTo(r.c, e.n, f.c, f.n, A + B);
    return r;
}

template <int A>
Expansion<2 * A> scale(const Expansion<A>& e, double b) {
    Expansion<2 * A> r;
    r.n = scaleTo(e.c, e.n, b, r.c, 2 * A);
    return r;
}

template <int A, int B>
Expansion<2 * A * B> product(const Expansion<A>& e, const Expansion<B>& f) {
    Expansion<2 * A * B> r;
    double scratch[2 * A];
    r.n = productTo(e.c, e.n, f.c, f.n, r.c, 2 * A * B, scratch, 2 * A);
    return r;
}

int signOf(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

// a·b - c·d exactly: 2 + 2 = 4 components.
Expansion<4> crossTerm(double a, double b, double c, double d) {
    double p, pe, q, qe;
    twoProduct(a, b, p, pe);
    twoProduct(c, d, q, qe);
    Expansion<4> r;
    for (double x : {pe, p, -qe, -q}) r.n = grow(r.c, r.n, x, r.c, 4);
    return r;
}

// orient3d when every coordinate difference is exact (a single double): each
// cross term has 4 components, scaled by a difference 8, three of them summed 24.
int orient3dShort(const double u[3], const double v[3], const double w[3]) {
    Expansion<24> det;
    const Expansion<8> terms[3] = {scale(crossTerm(u[1], v[2], u[2], v[1]), w[0]), scale(crossTerm(u[2], v[0], u[0], v[2]), w[1]),
                                   scale(crossTerm(u[0], v[1], u[1], v[0]), w[2])};
    for (const Expansion<8>& t : terms) det.n = addTo(det.c, det.n, t.c, t.n, 24);
    return det.sign();
}

// orient3d from two-component differences: a product of two differences has
// 2·2·2 = 8 components, a cross-product coordinate 16, its product with a
// difference 2·16·2 = 64, and the sum of three 192 (the size Shewchuk's own
// orient3dexact uses).
// note: never inlined, so that its buffers (about 5 KB of stack) stay out of
// the frame of orient3d's filter, which the hull calls millions of times.
[[gnu::noinline, gnu::cold]] int orient3dExact(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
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
    count(g_orient3d_inexact_differences);
    Expansion<2> u[3], v[3], w[3];
    for (int k = 0; k < 3; ++k) {
        u[k] = difference(b[k], a[k]);
        v[k] = difference(c[k], a[k]);
        w[k] = difference(p[k], a[k]);
    }
    // (u × v) · w
    const Expansion<16> cx = sum(product(u[1], v[2]), negated(product(u[2], v[1])));
    const Expansion<16> cy = sum(product(u[2], v[0]), negated(product(u[0], v[2])));
    const Expansion<16> cz = sum(product(u[0], v[1]), negated(product(u[1], v[0])));
    const Expansion<192> det = sum(sum(product(cx, w[0]), product(cy, w[1])), product(cz, w[2]));
    return det.sign();
}

// orient2d's exact fallback: a product of two differences has 8 components,
// their difference 16. Kept out of the filter's frame, as orient3dExact.
[[gnu::noinline, gnu::cold]] int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy) {
    const Expansion<2> ux = difference(bx, ax), uy = difference(by, ay), vx = difference(cx, ax), vy = difference(cy, ay);
    return sum(product(ux, vy), negated(product(uy, vx))).sign();
}

}  // namespace

Vec3 exactCross(Vec3 a, Vec3 b, Vec3 c) {
    const Expansion<2> u[3] = {difference(b.x, a.x), difference(b.y, a.y), difference(b.z, a.z)};
    const Expansion<2> v[3] = {difference(c.x, a.x), difference(c.y, a.y), difference(c.z, a.z)};
    // Coordinate k: u[i] v[j] - u[j] v[i] for (i, j) the next two axes; a
    // product of two differences has 8 components, the difference 16.
    auto coordinate = [&](int i, int j) { return sum(product(u[i], v[j]), negated(product(u[j], v[i]))).estimate(); };
    return {coordinate(1, 2), coordinate(2, 0), coordinate(0, 1)};
}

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
    count(g_orient3d_exact);
    return orient3dExact(a, b, c, p);
}

// orient2d's exact path, where its inline filter (predicates.h) could not decide.
int detail::orient2dNear(double ax, double ay, double bx, double by, double cx, double cy) {
    count(g_orient2d_exact);
    return orient2dExact(ax, ay, bx, by, cx, cy);
}

namespace {

// n·x + d exactly: three products of two components each and d, grown into one
// expansion of at most 7 components. Exact while no product underflows (every
// nonzero |n_i x_i| above about 1e-292), which holds for a unit-size normal and
// coordinates in the accepted range.
[[gnu::noinline, gnu::cold]] Expansion<7> planeValueExact(const Plane& plane, Vec3 x) {
    Expansion<7> r;
    for (int k = 0; k < 3; ++k) {
        double p, e;
        twoProduct(plane.n[k], x[k], p, e);
        r.n = grow(r.c, r.n, e, r.c, 7);
        r.n = grow(r.c, r.n, p, r.c, 7);
    }
    r.n = grow(r.c, r.n, plane.d, r.c, 7);
    return r;
}

}  // namespace

// planeSide's exact path, where its inline filter (predicates.h) could not decide.
int detail::planeSideNear(const Plane& plane, Vec3 x) {
    count(g_point_plane_exact);
    return planeValueExact(plane, x).sign();
}

double planeValue(const Plane& plane, Vec3 x) {
    // Ogita, Rump and Oishi's Dot2 (2005, "Accurate sum and dot product"):
    // every product and sum error kept and added back once.
    double sum = plane.d, err = 0;
    for (int k = 0; k < 3; ++k) {
        double p, pe, s, se;
        twoProduct(plane.n[k], x[k], p, pe);
        twoSum(sum, p, s, se);
        sum = s;
        err += pe + se;
    }
    return sum + err;
}

ExactFallbackCounts exactFallbackCounts() {
    ExactFallbackCounts c;
    c.orient2d = g_orient2d_exact.load(std::memory_order_relaxed);
    c.orient3d = g_orient3d_exact.load(std::memory_order_relaxed);
    c.orient3d_inexact_differences = g_orient3d_inexact_differences.load(std::memory_order_relaxed);
    c.plane_side = g_plane_side_exact.load(std::memory_order_relaxed);
    c.point_plane = g_point_plane_exact.load(std::memory_order_relaxed);
    c.planes_meet = g_planes_meet_exact.load(std::memory_order_relaxed);
    c.coefficient_side = g_coefficient_side_exact.load(std::memory_order_relaxed);
    c.coefficient_meet = g_coefficient_meet_exact.load(std::memory_order_relaxed);
    return c;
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
    static Interval lift(double x) { return {x, x}; }
};

// std::nextafter(x, ±∞), inline: one step of the representation (the library
// call, with its errno handling, was a quarter of an exact clip's time).
double up(double x) {
    if (!(x < std::numeric_limits<double>::infinity())) return x;  // +∞ and NaN stay
    if (x == 0) return std::numeric_limits<double>::denorm_min();
    const auto bits = std::bit_cast<int64_t>(x);
    return std::bit_cast<double>(x > 0 ? bits + 1 : bits - 1);  // away from 0 above it, toward 0 below
}
double down(double x) { return -up(-x); }

Interval add(Interval a, Interval b) { return {down(a.lo + b.lo), up(a.hi + b.hi)}; }
Interval sub(Interval a, Interval b) { return {down(a.lo - b.hi), up(a.hi - b.lo)}; }
Interval mul(Interval a, Interval b) {
    const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
    return {down(std::min(std::min(p[0], p[1]), std::min(p[2], p[3]))), up(std::max(std::max(p[0], p[1]), std::max(p[2], p[3])))};
}
// The sign the interval proves, or 2 when it straddles zero.
int intervalSign(Interval a) { return a.lo > 0 ? 1 : (a.hi < 0 ? -1 : 2); }

// The exact value of a polynomial of degree D in the (scaled) coordinates, as a
// compressed expansion. Its buffer holds every component it can have:
//
// Magnitude. The coordinates are scaled below 2^101 (scaledPlanes), so a
// difference is below 2^102, N below 2·2^204 = 2^205, e = N·a below 3·2^306,
// N1 × N2 below 2^411, den below 3·2^616, num below 3·2^719, and the side
// below 9·2^924 + 9·2^922: a quantity of degree D here is a sum of absolute
// values of monomials below 2^(103 D + 2). Every TwoSum and TwoProduct keeps the
// sum of the absolute values of the components it outputs within (1 + 2⁻⁵³)² of
// that of its inputs, a factor that stays below 2 for 2^40 operations (far more
// than one predicate does), so every component of a degree-D quantity, and of
// each partial sum on the way to it, is below 2^(103 D + 3): its highest set bit
// is at most 103 D + 2.
//
// Granularity. In the exact range (`exact` from scaledPlanes) every nonzero
// scaled coordinate is at least 2^-60, so a multiple of its ulp, 2^-112; sums,
// differences and products of multiples keep being multiples (a rounded sum or
// product of magnitude at least 2^53 × 2^g is still a multiple of 2^g, a smaller
// one is exact, and nothing reaches the subnormals), so every component of a
// degree-D quantity is a multiple of 2^(-112 D). Past the exact range (only
// planeMeet computes there) a component is still a multiple of 2^-1074, the
// smallest subnormal.
//
// Nonoverlapping components use disjoint bit positions between those two ends:
// at most (103 D + 2) + 112 D + 1 = 215 D + 3 components in the exact range
// (1938 for the side, degree 9: 15 KB), at most 103 D + 1077 past it.
template <int D, bool Wide>
struct Poly {
    static constexpr int kCapacity = Wide ? 103 * D + 1077 : 215 * D + 3;
    Expansion<kCapacity> e;
    static Poly lift(double x) {
        Poly r;
        if (x != 0) r.e.c[r.e.n++] = x;
        return r;
    }
    int sign() const { return e.sign(); }
    double estimate() const { return e.estimate(); }
};

template <int D, bool W>
Poly<D, W> add(const Poly<D, W>& a, const Poly<D, W>& b) {
    Poly<D, W> r = a;
    r.e.n = compress(r.e.c, addTo(r.e.c, r.e.n, b.e.c, b.e.n, Poly<D, W>::kCapacity));
    return r;
}

template <int D, bool W>
Poly<D, W> sub(const Poly<D, W>& a, const Poly<D, W>& b) {
    Poly<D, W> r = a;
    const Expansion<Poly<D, W>::kCapacity> nb = negated(b.e);
    r.e.n = compress(r.e.c, addTo(r.e.c, r.e.n, nb.c, nb.n, Poly<D, W>::kCapacity));
    return r;
}

// The product's partial sums and each e × f_j are values of degree A + B too,
// within the same bound.
template <int A, int B, bool W>
Poly<A + B, W> mul(const Poly<A, W>& a, const Poly<B, W>& b) {
    constexpr int kCap = Poly<A + B, W>::kCapacity;
    Poly<A + B, W> r;
    double scratch[kCap];
    r.e.n = compress(r.e.c, productTo(a.e.c, a.e.n, b.e.c, b.e.n, r.e.c, kCap, scratch, kCap));
    return r;
}

template <class T>
struct V3 {
    T x, y, z;
};

template <class A, class B>
using MulT = decltype(mul(std::declval<const A&>(), std::declval<const B&>()));

template <class A, class B>
V3<MulT<A, B>> vcross(const V3<A>& u, const V3<B>& v) {
    return {sub(mul(u.y, v.z), mul(u.z, v.y)), sub(mul(u.z, v.x), mul(u.x, v.z)), sub(mul(u.x, v.y), mul(u.y, v.x))};
}
template <class A, class B>
MulT<A, B> vdot(const V3<A>& u, const V3<B>& v) {
    return add(add(mul(u.x, v.x), mul(u.y, v.y)), mul(u.z, v.z));
}
template <class A, class B>
V3<MulT<A, B>> vscale(const V3<A>& u, const B& s) {
    return {mul(u.x, s), mul(u.y, s), mul(u.z, s)};
}
template <class T>
V3<T> vplus(const V3<T>& u, const V3<T>& v) {
    return {add(u.x, v.x), add(u.y, v.y), add(u.z, v.z)};
}

// The type of each quantity in the arithmetic T of a lifted coordinate (for
// expansions, each of its own degree).
template <class T>
struct Types {
    using Normal = MulT<T, T>;           // N: degree 2
    using Offset = MulT<Normal, T>;      // e: degree 3
    using Cross = MulT<Normal, Normal>;  // N1 × N2: degree 4
    using Den = MulT<Normal, Cross>;     // degree 6
    using Num = MulT<Cross, Offset>;     // degree 7
};

// N and e of a plane.
template <class T>
struct PlaneEq {
    V3<typename Types<T>::Normal> n;
    typename Types<T>::Offset e;
};

template <class T>
PlaneEq<T> planeOf(const PointPlane& p) {
    const V3<T> a{T::lift(p.a.x), T::lift(p.a.y), T::lift(p.a.z)};
    const V3<T> u{sub(T::lift(p.b.x), a.x), sub(T::lift(p.b.y), a.y), sub(T::lift(p.b.z), a.z)};
    const V3<T> v{sub(T::lift(p.c.x), a.x), sub(T::lift(p.c.y), a.y), sub(T::lift(p.c.z), a.z)};
    PlaneEq<T> q;
    q.n = vcross(u, v);
    q.e = vdot(q.n, a);
    return q;
}

// den and num of the meet of three planes (the three cross products one at a
// time, in the order of the formula).
template <class T>
struct Meet {
    typename Types<T>::Den den;
    V3<typename Types<T>::Num> num;
};

template <class T>
void meetOf(const PlaneEq<T> q[3], Meet<T>& m) {
    {
        const V3<typename Types<T>::Cross> c12 = vcross(q[1].n, q[2].n);
        m.den = vdot(q[0].n, c12);
        m.num = vscale(c12, q[0].e);
    }
    m.num = vplus(m.num, vscale(vcross(q[2].n, q[0].n), q[1].e));
    m.num = vplus(m.num, vscale(vcross(q[0].n, q[1].n), q[2].e));
}

int signOf(const Interval& a) { return intervalSign(a); }
template <int D, bool W>
int signOf(const Poly<D, W>& a) {
    return a.sign();
}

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

// The signs of den (the meet of planes s[0..2]) and of plane s[3]'s value there
// scaled by den: their product is the side (with intervals, 2 when undecided).
// note: this and the two below are never inlined: the exact instantiations'
// buffers (up to about 200 KB of stack) must stay out of the callers' frames,
// which the interval filter alone usually decides.
template <class T>
[[gnu::noinline]] void sideAtMeet(const std::array<PointPlane, 4>& s, int& den_sign, int& side_sign) {
    PlaneEq<T> q[4];
    for (size_t i = 0; i < 4; ++i) q[i] = planeOf<T>(s[i]);
    Meet<T> m;
    meetOf<T>(q, m);
    den_sign = signOf(m.den);
    side_sign = signOf(sub(vdot(q[3].n, m.num), mul(q[3].e, m.den)));
}

// The sign of n0 · (n1 × n2) of planes s[0..2] (2 when an interval straddles
// zero): zero exactly when they do not meet in one point.
template <class T>
[[gnu::noinline]] int normalsTriple(const std::array<PointPlane, 4>& s) {
    PlaneEq<T> q[3];
    for (size_t i = 0; i < 3; ++i) q[i] = planeOf<T>(s[i]);
    return signOf(vdot(q[0].n, vcross(q[1].n, q[2].n)));
}

// The rounded meet of planes s[0..2], scaled back by 2^-exponent; false when
// they do not meet in one point.
template <bool Wide>
[[gnu::noinline]] bool roundedMeet(const std::array<PointPlane, 4>& s, int exponent, Vec3& meet) {
    using T = Poly<1, Wide>;
    PlaneEq<T> q[3];
    for (size_t i = 0; i < 3; ++i) q[i] = planeOf<T>(s[i]);
    Meet<T> m;
    meetOf<T>(q, m);
    if (m.den.sign() == 0) return false;
    // Three roundings (two estimates and the quotient), each within an ulp;
    // the scaled coordinates come back by the same power of two.
    const double d = m.den.estimate();
    meet = {std::ldexp(m.num.x.estimate() / d, -exponent), std::ldexp(m.num.y.estimate() / d, -exponent),
            std::ldexp(m.num.z.estimate() / d, -exponent)};
    return true;
}

}  // namespace

int planeSideAtMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, const PointPlane& p) {
    int exponent = 0;
    bool exact = true;
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2, &p}, exponent, exact);
    int sd = 0, sv = 0;
    sideAtMeet<Interval>(s, sd, sv);
    if (sd != 2 && sv != 2) return sd * sv;
    if (!exact) return 1;  // undecidable here: "not through one point", the answer that merges nothing
    count(g_plane_side_exact);
    sideAtMeet<Poly<1, false>>(s, sd, sv);
    return sd * sv;
}

bool planesMeetInOnePoint(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2) {
    int exponent = 0;
    bool exact = true;
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2}, exponent, exact);
    if (normalsTriple<Interval>(s) != 2) return true;
    if (!exact) return false;  // undecidable here: not known to meet in one point
    count(g_planes_meet_exact);
    return normalsTriple<Poly<1, false>>(s) != 0;
}

bool planeMeet(const PointPlane& q0, const PointPlane& q1, const PointPlane& q2, Vec3& meet) {
    int exponent = 0;
    bool exact = true;  // past the exact range the rounded meet is still within a few ulps of the largest terms
    const std::array<PointPlane, 4> s = scaledPlanes({&q0, &q1, &q2}, exponent, exact);
    return exact ? roundedMeet<false>(s, exponent, meet) : roundedMeet<true>(s, exponent, meet);
}

}  // namespace solidkit

// ---- Meets of planes given by their coefficients (the convex path of crop) ----
//
// Planes n_i·x + d_i = 0: three meet at X = -S / den, den = n0·(n1 × n2),
// S = d0 (n1 × n2) + d1 (n2 × n0) + d2 (n0 × n1), and a fourth plane h is
// there h(X) = (d_h den - n_h·S) / den: its side is sign(d_h den - n_h·S) ×
// sign(den), a polynomial of degree 4 (the 4×4 determinant of the rows
// (n_i, d_i)) times one of degree 3. Each plane is first scaled by a power of
// two and the offsets by one more (exact; the side does not change), so the
// coefficients are about 1. An interval filter decides when it excludes zero;
// otherwise fixed expansions: a cross-product coordinate a·b - c·d has at most
// 4 components (crossTerm), its product with a coefficient 8, a sum of three
// 24 (den and each S_k), and the side 2·24 + 3·2·24 = 192.
namespace solidkit {
namespace {

// The planes scaled: each by the power of two that brings its largest normal
// coefficient into [1, 2), then every offset by the one that brings the
// largest |d| into [2^400, 2^401); `d_exponent` is that second shift (the meet
// of the scaled planes is the meet of the given ones times 2^d_exponent).
// note: the offsets are put high because each term of the side has one
// offset and three normal coefficients: the largest stays below 2^405, far
// from overflow, and an offset down to 2^-250 (2^-650 of the largest) still
// keeps its products' rounding errors above the subnormals, while normal
// coefficients go down to 2^-200 of their plane's largest.
std::array<Plane, 4> scaledCoefficients(std::initializer_list<const Plane*> planes, int& d_exponent) {
    std::array<Plane, 4> out{};
    size_t i = 0;
    double largest_d = 0;
    for (const Plane* p : planes) {
        const double largest_n = std::max(std::max(std::fabs(p->n.x), std::fabs(p->n.y)), std::fabs(p->n.z));
        const int shift = largest_n > 0 ? -std::ilogb(largest_n) : 0;
        Plane s;
        for (int k = 0; k < 3; ++k) s.n[k] = std::ldexp(p->n[k], shift);
        s.d = std::ldexp(p->d, shift);
        largest_d = std::max(largest_d, std::fabs(s.d));
        out[i++] = s;
    }
    d_exponent = largest_d > 0 ? 400 - std::ilogb(largest_d) : 0;
    for (size_t j = 0; j < i; ++j) out[j].d = std::ldexp(out[j].d, d_exponent);
    return out;
}

Interval crossTermInterval(double a, double b, double c, double d) {
    return sub(mul(Interval::lift(a), Interval::lift(b)), mul(Interval::lift(c), Interval::lift(d)));
}

std::array<Interval, 3> crossInterval(Vec3 u, Vec3 v) {
    return {crossTermInterval(u.y, v.z, u.z, v.y), crossTermInterval(u.z, v.x, u.x, v.z),
            crossTermInterval(u.x, v.y, u.y, v.x)};
}

Interval dotInterval(Vec3 n, const std::array<Interval, 3>& c) {
    return add(add(mul(Interval::lift(n.x), c[0]), mul(Interval::lift(n.y), c[1])), mul(Interval::lift(n.z), c[2]));
}

// The signs of den and of d_h den - n_h·S (2 where the interval straddles zero).
void coefficientSideInterval(const std::array<Plane, 4>& s, int& den_sign, int& value_sign) {
    const std::array<Interval, 3> c12 = crossInterval(s[1].n, s[2].n), c20 = crossInterval(s[2].n, s[0].n),
                                  c01 = crossInterval(s[0].n, s[1].n);
    const Interval den = dotInterval(s[0].n, c12);
    Interval n_dot_s = Interval::lift(0);
    for (size_t k = 0; k < 3; ++k) {
        const Interval sk = add(add(mul(Interval::lift(s[0].d), c12[k]), mul(Interval::lift(s[1].d), c20[k])),
                                mul(Interval::lift(s[2].d), c01[k]));
        n_dot_s = add(n_dot_s, mul(Interval::lift(s[3].n[static_cast<int>(k)]), sk));
    }
    den_sign = intervalSign(den);
    value_sign = intervalSign(sub(mul(Interval::lift(s[3].d), den), n_dot_s));
}

std::array<Expansion<4>, 3> crossExact(Vec3 u, Vec3 v) {
    return {crossTerm(u.y, v.z, u.z, v.y), crossTerm(u.z, v.x, u.x, v.z), crossTerm(u.x, v.y, u.y, v.x)};
}

// den and S of the scaled planes s[0..2], exactly.
struct CoefficientMeet {
    Expansion<24> den;
    std::array<Expansion<24>, 3> s;
};

CoefficientMeet coefficientMeet(const std::array<Plane, 4>& s) {
    const std::array<Expansion<4>, 3> c12 = crossExact(s[1].n, s[2].n), c20 = crossExact(s[2].n, s[0].n),
                                      c01 = crossExact(s[0].n, s[1].n);
    CoefficientMeet m;
    m.den = sum(sum(scale(c12[0], s[0].n.x), scale(c12[1], s[0].n.y)), scale(c12[2], s[0].n.z));
    for (size_t k = 0; k < 3; ++k)
        m.s[k] = sum(sum(scale(c12[k], s[0].d), scale(c20[k], s[1].d)), scale(c01[k], s[2].d));
    return m;
}

// note: the exact stages are never inlined, so that their buffers (about
// 4 KB) stay out of the filters' frames; clip calls the filter for every
// corner at every cut.
[[gnu::noinline, gnu::cold]] int coefficientSideExact(const std::array<Plane, 4>& s) {
    const CoefficientMeet m = coefficientMeet(s);
    const Expansion<144> n_dot_s = sum(sum(scale(m.s[0], s[3].n.x), scale(m.s[1], s[3].n.y)), scale(m.s[2], s[3].n.z));
    return sum(scale(m.den, s[3].d), negated(n_dot_s)).sign() * m.den.sign();
}

[[gnu::noinline, gnu::cold]] int coefficientDenExact(const std::array<Plane, 4>& s) {
    const std::array<Expansion<4>, 3> c12 = crossExact(s[1].n, s[2].n);
    return sum(sum(scale(c12[0], s[0].n.x), scale(c12[1], s[0].n.y)), scale(c12[2], s[0].n.z)).sign();
}

}  // namespace

int planeSideAtMeet(const Plane& q0, const Plane& q1, const Plane& q2, const Plane& h) {
    int d_exponent = 0;
    const std::array<Plane, 4> s = scaledCoefficients({&q0, &q1, &q2, &h}, d_exponent);
    int den_sign = 0, value_sign = 0;
    coefficientSideInterval(s, den_sign, value_sign);
    if (den_sign != 2 && value_sign != 2) return den_sign * value_sign;
    count(g_coefficient_side_exact);
    return coefficientSideExact(s);
}

bool planesMeetInOnePoint(const Plane& q0, const Plane& q1, const Plane& q2) {
    int d_exponent = 0;
    const std::array<Plane, 4> s = scaledCoefficients({&q0, &q1, &q2}, d_exponent);
    const int filtered = intervalSign(dotInterval(s[0].n, crossInterval(s[1].n, s[2].n)));
    if (filtered != 2) return true;
    count(g_coefficient_meet_exact);
    return coefficientDenExact(s) != 0;
}

bool planeMeet(const Plane& q0, const Plane& q1, const Plane& q2, Vec3& meet) {
    int d_exponent = 0;
    const std::array<Plane, 4> s = scaledCoefficients({&q0, &q1, &q2}, d_exponent);
    CoefficientMeet m = coefficientMeet(s);
    if (m.den.sign() == 0) return false;
    // Compressed first, so that each estimate is the exact value rounded
    // within about an ulp; then one division of the significands, the
    // exponents and the offsets' scaling applied once (no intermediate
    // overflow where nearly parallel planes meet far away).
    m.den.n = compress(m.den.c, m.den.n);
    int den_exponent = 0;
    const double den = std::frexp(m.den.estimate(), &den_exponent);
    for (size_t k = 0; k < 3; ++k) {
        m.s[k].n = compress(m.s[k].c, m.s[k].n);
        int s_exponent = 0;
        const double sk = std::frexp(m.s[k].estimate(), &s_exponent);
        meet[static_cast<int>(k)] = std::ldexp(-sk / den, s_exponent - den_exponent - d_exponent);
    }
    return true;
}

}  // namespace solidkit
