// Mass properties against closed-form references (never solidkit's own output),
// and the invariances the method promises.
#include "core/mass/mass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "core/base/error.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

using std::numbers::pi;

MassProperties props(const Mesh& m, double density = 1.0) {
    return solidMassProperties(m.positions, m.triangles, density).properties;
}

void expectMatNear(const Mat3& a, const Mat3& b, double tol, const std::string& what = "") {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(a[i][j], b[i][j], tol) << what << " [" << i << "][" << j << "]";
}

Mat3 diag(double a, double b, double c) { return Mat3{{{{a, 0, 0}, {0, b, 0}, {0, 0, c}}}}; }

Mat3 rotationOf(Quat q) { return toMatrix(q); }

TEST(Mass, UnitCube) {
    const MassProperties p = props(shapes::box({0, 0, 0}, {1, 1, 1}));
    EXPECT_NEAR(p.volume, 1.0, 1e-15);
    EXPECT_NEAR(p.area, 6.0, 1e-15);
    EXPECT_NEAR(length(p.center_of_mass - Vec3{0.5, 0.5, 0.5}), 0.0, 1e-15);
    expectMatNear(p.covariance, diag(1.0 / 12, 1.0 / 12, 1.0 / 12), 1e-16);
    expectMatNear(p.inertia, diag(1.0 / 6, 1.0 / 6, 1.0 / 6), 1e-16);
}

// An a×b×c box rotated by R and moved: its inertia must be R·diag·Rᵀ, with
// diag = m/12 (b²+c², a²+c², a²+b²).
TEST(Mass, RotatedBoxInertiaIsRDiagRt) {
    const double a = 3, b = 1.5, c = 0.5, density = 7.5;
    Mesh m = shapes::box({-a / 2, -b / 2, -c / 2}, {a / 2, b / 2, c / 2});
    const Mat3 r = rotationOf(Quat{0.3, -0.5, 0.2, 0.78});
    shapes::transform(m, r, {10, -20, 30});
    const MassProperties p = props(m, density);
    const double mass = density * a * b * c;
    EXPECT_NEAR(p.mass, mass, 1e-12 * mass);
    EXPECT_NEAR(length(p.center_of_mass - Vec3{10, -20, 30}), 0.0, 1e-13);
    const Mat3 expected = r * diag(mass / 12 * (b * b + c * c), mass / 12 * (a * a + c * c), mass / 12 * (a * a + b * b)) * transpose(r);
    expectMatNear(p.inertia, expected, 1e-12 * mass * a * a);

    const PrincipalFrame f = principalFrame(p.inertia);
    EXPECT_NEAR(f.moments[0], mass / 12 * (b * b + c * c), 1e-12 * mass);
    EXPECT_NEAR(f.moments[2], mass / 12 * (a * a + b * b), 1e-12 * mass);
    EXPECT_NEAR(determinant(f.axes), 1.0, 1e-14);
    // The inertia is diagonal in the principal frame.
    const Mat3 local = transpose(f.axes) * p.inertia * f.axes;
    EXPECT_NEAR(local[0][1], 0.0, 1e-12 * mass);
    EXPECT_NEAR(local[0][2], 0.0, 1e-12 * mass);
    EXPECT_NEAR(local[1][2], 0.0, 1e-12 * mass);
    // The quaternion is the same rotation as the matrix.
    expectMatNear(toMatrix(f.rotation), f.axes, 1e-14);
}

// Regular tetrahedron of edge a: V = a³/(6√2); all principal moments m a²/20.
TEST(Mass, RegularTetrahedron) {
    const double a = 2.0;
    const MassProperties p = props(shapes::regularTetrahedron(a));
    const double v = a * a * a / (6 * std::sqrt(2.0));
    EXPECT_NEAR(p.volume, v, 1e-15 * v);
    EXPECT_NEAR(length(p.center_of_mass), 0.0, 1e-15);
    expectMatNear(p.inertia, diag(v * a * a / 20, v * a * a / 20, v * a * a / 20), 1e-15);
    EXPECT_NEAR(p.area, std::sqrt(3.0) * a * a, 1e-14);
}

// A UV sphere is a polyhedron whose volume has a closed form: each band between
// polar angles θᵢ and θᵢ₊₁ is n planar trapezoids, and the fan of tetrahedra
// from the centre gives V = r³ · n·sin(2π/n)/6 · Σ (sin θᵢ + sin θᵢ₊₁)·sin(θᵢ₊₁ - θᵢ).
TEST(Mass, PolyhedralSphereVolumeIsExact) {
    const double r = 1.7;
    for (const auto& [n, stacks] : {std::pair{8, 4}, {32, 16}, {96, 47}}) {
        const MassProperties p = props(shapes::uvSphere(r, n, stacks));
        double sum = 0;
        for (int i = 0; i < stacks; ++i) {
            const double t0 = pi * i / stacks, t1 = pi * (i + 1) / stacks;
            sum += (std::sin(t0) + std::sin(t1)) * std::sin(t1 - t0);
        }
        const double v = r * r * r * n * std::sin(2 * pi / n) / 6 * sum;
        EXPECT_NEAR(p.volume, v, 1e-14 * v) << n << "x" << stacks;
        EXPECT_NEAR(length(p.center_of_mass), 0.0, 1e-14) << n << "x" << stacks;
        // Symmetric about every axis: the principal moments of x and y are equal.
        EXPECT_NEAR(p.inertia[0][0], p.inertia[1][1], 1e-13 * p.inertia[0][0]);
    }
}

TEST(Mass, SignedVolumeIsExactOnAnyThreadCountAndJoinsTwoLists) {
    // 400 x 199 slices: about 159,000 triangles, several fixed runs of the sum.
    const double r = 1.7;
    const int n = 400, stacks = 199;
    const Mesh m = shapes::uvSphere(r, n, stacks);
    double sum = 0;
    for (int i = 0; i < stacks; ++i) {
        const double t0 = pi * i / stacks, t1 = pi * (i + 1) / stacks;
        sum += (std::sin(t0) + std::sin(t1)) * std::sin(t1 - t0);
    }
    const double v = r * r * r * n * std::sin(2 * pi / n) / 6 * sum;
    const double one = signedVolume(m.positions, m.triangles, 1);
    EXPECT_NEAR(one, v, 1e-14 * v);
    for (int threads : {2, 3, 0}) EXPECT_EQ(signedVolume(m.positions, m.triangles, threads), one) << threads;
    // Split in two lists over two copies of the positions: the same number.
    const size_t half = m.triangles.size() / 2 + 7;
    const std::vector<Triangle> a(m.triangles.begin(), m.triangles.begin() + static_cast<std::ptrdiff_t>(half));
    const std::vector<Triangle> b(m.triangles.begin() + static_cast<std::ptrdiff_t>(half), m.triangles.end());
    const std::vector<Vec3> copy = m.positions;
    EXPECT_EQ(signedVolume(m.positions, a, copy, b, 2), one);
}

TEST(Mass, IntegralsAreTheSameBitsOnAnyThreadCount) {
    // About 159,000 triangles: five fixed runs of the sums, the last one short.
    const double r = 1.7;
    const int n = 400, stacks = 199;
    Mesh m = shapes::uvSphere(r, n, stacks);
    // Off the origin and tilted, so that no moment is zero by symmetry.
    const Mat3 tilt = toMatrix(Quat{0.3, -0.2, 0.5, 0.8});
    for (Vec3& p : m.positions) p = tilt * p + Vec3{3.25, -1.5, 0.75};
    const VolumeIntegrals one = integrateVolume(m.positions, m.triangles, 1);
    double sum = 0;
    for (int i = 0; i < stacks; ++i) {
        const double t0 = pi * i / stacks, t1 = pi * (i + 1) / stacks;
        sum += (std::sin(t0) + std::sin(t1)) * std::sin(t1 - t0);
    }
    const double v = r * r * r * n * std::sin(2 * pi / n) / 6 * sum;
    EXPECT_NEAR(one.volume, v, 1e-14 * v);
    EXPECT_NEAR(length(one.center_of_mass - Vec3{3.25, -1.5, 0.75}), 0.0, 1e-14);
    for (int threads : {2, 3, 0}) {
        const VolumeIntegrals t = integrateVolume(m.positions, m.triangles, threads);
        EXPECT_EQ(t.volume, one.volume) << threads;
        EXPECT_EQ(t.unsigned_sum, one.unsigned_sum) << threads;
        EXPECT_EQ(t.area, one.area) << threads;
        for (int k = 0; k < 3; ++k) EXPECT_EQ(t.center_of_mass[k], one.center_of_mass[k]) << threads;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) EXPECT_EQ(t.covariance[i][j], one.covariance[i][j]) << threads;
    }
    // The volume alone is the same number from the cheaper pass.
    EXPECT_EQ(signedVolume(m.positions, m.triangles, 2), one.volume);
}

// Regular n-gon prism: V = n/2 · r² · sin(2π/n) · h, centre at half height.
TEST(Mass, PolyhedralCylinder) {
    const double r = 0.75, h = 2.5;
    for (int n : {3, 7, 64, 1000}) {
        const MassProperties p = props(shapes::prism(r, h, n));
        const double v = n / 2.0 * r * r * std::sin(2 * pi / n) * h;
        EXPECT_NEAR(p.volume, v, 1e-14 * v) << n;
        EXPECT_NEAR(p.center_of_mass.z, h / 2, 1e-14) << n;
        EXPECT_NEAR(std::hypot(p.center_of_mass.x, p.center_of_mass.y), 0.0, 1e-14) << n;
    }
}

// Two boxes: the parallel-axis combination equals the analytic sum, and equals
// integrating both as one mesh.
TEST(Mass, TwoPartsCombineByParallelAxis) {
    const Mesh a = shapes::box({0, 0, 0}, {2, 1, 1}), b = shapes::box({5, 0, 0}, {6, 3, 1});
    const double density_a = 1.0, density_b = 3.0;
    const MassProperties pa = props(a, density_a), pb = props(b, density_b);
    const MassProperties both = combine(std::vector<MassProperties>{pa, pb});
    const double ma = 2, mb = 9, m = ma + mb;
    EXPECT_NEAR(both.mass, m, 1e-14);
    const Vec3 c = (Vec3{1, 0.5, 0.5} * ma + Vec3{5.5, 1.5, 0.5} * mb) / m;
    EXPECT_NEAR(length(both.center_of_mass - c), 0.0, 1e-14);
    // Box inertia about its centre plus m (|d|² I - d dᵀ) for each part.
    auto boxInertia = [](double mass, double x, double y, double z) {
        return diag(mass / 12 * (y * y + z * z), mass / 12 * (x * x + z * z), mass / 12 * (x * x + y * y));
    };
    auto shift = [](double mass, Vec3 d) {
        Mat3 s;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) s[i][j] = mass * ((i == j ? dot(d, d) : 0.0) - d[i] * d[j]);
        return s;
    };
    Mat3 expected;
    const Mat3 ia = boxInertia(ma, 2, 1, 1), ib = boxInertia(mb, 1, 3, 1);
    const Mat3 sa = shift(ma, Vec3{1, 0.5, 0.5} - c), sb = shift(mb, Vec3{5.5, 1.5, 0.5} - c);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) expected[i][j] = ia[i][j] + ib[i][j] + sa[i][j] + sb[i][j];
    expectMatNear(both.inertia, expected, 1e-12);

    Mesh one = a;
    append(one, b);
    const MassProperties same_density = combine(std::vector<MassProperties>{props(a), props(b)});
    expectMatNear(props(one).inertia, same_density.inertia, 1e-12);
}

// Moving a mesh 1e6 units away changes nothing but the centre, by the move
// (coordinates are dyadic, so the moved mesh is exact and only the method is tested).
TEST(Mass, TranslationInvarianceToOneMillion) {
    Mesh base = shapes::uvSphere(1.0, 24, 12);
    for (Vec3& p : base.positions)
        for (int k = 0; k < 3; ++k) p[k] = std::round(p[k] * 1024) / 1024;
    const MassProperties ref = props(base);
    for (const Vec3 offset : {Vec3{1e3, 0, 0}, Vec3{-1e4, 2e4, 5e3}, Vec3{1e6, -1e6, 1e6}}) {
        Mesh moved = base;
        for (Vec3& p : moved.positions) p += offset;
        const MassProperties p = props(moved);
        EXPECT_NEAR(p.volume, ref.volume, 1e-10 * ref.volume) << offset.x;
        EXPECT_NEAR(length(p.center_of_mass - offset - ref.center_of_mass), 0.0, 1e-10) << offset.x;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.inertia[i][j], ref.inertia[i][j], 1e-10 * ref.inertia[0][0]) << offset.x;
    }
}

TEST(Mass, RotationKeepsPrincipalMomentsAndScaleGoesAsPowers) {
    Mesh m = shapes::box({0, 0, 0}, {1, 2, 3});
    append(m, shapes::regularTetrahedron(1.0));  // a lopsided two-piece body
    const PrincipalFrame ref = principalFrame(props(m).inertia);
    std::mt19937 rng(99);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 20; ++trial) {
        Mesh r = m;
        shapes::transform(r, toMatrix(Quat{g(rng), g(rng), g(rng), g(rng)}), {g(rng), g(rng), g(rng)});
        const PrincipalFrame f = principalFrame(props(r).inertia);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.moments[k], ref.moments[k], 1e-12 * ref.moments[2]) << "trial " << trial;
    }
    const double s = 3.5;
    Mesh scaled = m;
    shapes::transform(scaled, Mat3::identity(), {}, s);
    const MassProperties a = props(m), b = props(scaled);
    EXPECT_NEAR(b.volume, a.volume * s * s * s, 1e-13 * b.volume);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(b.inertia[i][j], a.inertia[i][j] * std::pow(s, 5), 1e-12 * b.inertia[0][0]);
}

// Renumbering vertices, reordering triangles and rotating each triangle's
// corners describe the same solid.
TEST(Mass, ReindexingAndCornerRotationChangeNothing) {
    const Mesh m = shapes::uvSphere(2.0, 16, 9);
    const MassProperties ref = props(m);
    std::mt19937 rng(5);
    std::vector<uint32_t> perm(m.positions.size());
    for (size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<uint32_t>(i);
    std::shuffle(perm.begin(), perm.end(), rng);
    Mesh r;
    r.positions.resize(m.positions.size());
    for (size_t i = 0; i < perm.size(); ++i) r.positions[perm[i]] = m.positions[i];
    for (const Triangle& t : m.triangles) {
        const int k = static_cast<int>(rng() % 3);
        r.triangles.push_back({perm[t[k]], perm[t[(k + 1) % 3]], perm[t[(k + 2) % 3]]});
    }
    std::shuffle(r.triangles.begin(), r.triangles.end(), rng);
    const MassProperties p = props(r);
    EXPECT_NEAR(p.volume, ref.volume, 1e-14 * ref.volume);
    EXPECT_NEAR(length(p.center_of_mass - ref.center_of_mass), 0.0, 1e-14);
    expectMatNear(p.inertia, ref.inertia, 1e-13);
}

TEST(Mass, DegenerateTrianglesAndDuplicateVerticesChangeNothing) {
    const Mesh m = shapes::box({0, 0, 0}, {1, 2, 3});
    Mesh d = m;
    d.triangles.push_back({0, 0, 1});  // collapsed
    d.triangles.push_back({0, 1, 1});
    // Every corner of the first face gets its own copy of the position.
    for (int k = 0; k < 3; ++k) {
        d.positions.push_back(d.positions[d.triangles[0][k]]);
        d.triangles[0][k] = static_cast<uint32_t>(d.positions.size() - 1);
    }
    const MassProperties a = props(m), b = props(d);
    EXPECT_EQ(a.volume, b.volume);
    expectMatNear(a.inertia, b.inertia, 1e-15);
}

TEST(Mass, InsideOutIsReversedAndFlagged) {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 2});
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
    const SolidMass s = solidMassProperties(m.positions, m.triangles, 1.0);
    EXPECT_FALSE(s.outward);
    EXPECT_NEAR(s.properties.volume, 2.0, 1e-15);
    EXPECT_GT(s.properties.inertia[0][0], 0.0);
}

TEST(Mass, FlatSurfaceIsAGeometryError) {
    Mesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    flat.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};  // both sides of a square
    EXPECT_THROW(solidMassProperties(flat.positions, flat.triangles, 1.0), Error);
    try {
        solidMassProperties(flat.positions, flat.triangles, 1.0);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Geometry);
    }
}

TEST(Mass, QuaternionFromRotationRoundTrips) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 200; ++trial) {
        const Mat3 r = toMatrix(Quat{g(rng), g(rng), g(rng), g(rng)});
        const Quat q = quaternionFromRotation(r);
        EXPECT_GE(q.w, 0.0);
        expectMatNear(toMatrix(q), r, 1e-14, "trial " + std::to_string(trial));
    }
}

}  // namespace
}  // namespace solidkit

namespace solidkit {
namespace {

TEST(Mass, WithDensityScalesMassAndInertiaOnly) {
    const Mesh m = shapes::box({0, 0, 0}, {1, 2, 3});
    const MassProperties one = solidMassProperties(m.positions, m.triangles, 1.0).properties;
    const MassProperties direct = solidMassProperties(m.positions, m.triangles, 7.5).properties;
    const MassProperties scaled = withDensity(one, 7.5);
    EXPECT_DOUBLE_EQ(scaled.mass, direct.mass);
    EXPECT_EQ(scaled.volume, one.volume);
    EXPECT_DOUBLE_EQ(scaled.area, 22.0);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(scaled.inertia[i][i], direct.inertia[i][i]);
}

}  // namespace
}  // namespace solidkit
