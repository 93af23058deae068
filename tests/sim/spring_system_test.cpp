// The implicit step's spring systems and their multigrid: the product
// against a dense matrix assembled in the test; the V-cycle symmetric
// (⟨z(r), s⟩ = ⟨r, z(s)⟩, which conjugate gradients needs of a
// preconditioner) and positive; and conjugate gradients with it solving a
// stiff cloth's system to the residual asked in far fewer steps than with
// the diagonal alone, to the same solution as a dense solve.
#include "sim/spring_system.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace solidkit::sim {
namespace {

// An n x n cloth's system: unit-spaced points, springs along the grid lines
// and both diagonals, each block k h² times the projection on its direction
// (the stretch part of the implicit step's block), masses m, the corner 0 fixed.
SpringSystem cloth(int n, double kh2, double m) {
    SpringSystem s;
    auto at = [n](int i, int j) { return static_cast<uint32_t>(i + n * j); };
    std::vector<Vec3> p;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) p.push_back({double(i), double(j), 0.1 * std::sin(i + 2.0 * j)});
    s.masses.assign(p.size(), m);
    s.fixed.assign(p.size(), 0);
    s.fixed[0] = 1;
    auto spring = [&](uint32_t a, uint32_t b) {
        const Vec3 u = normalized(p[a] - p[b]);
        Mat3 block;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) block[r][c] = kh2 * u[r] * u[c] + (r == c ? 1e-3 * kh2 : 0.0);
        s.ends.push_back({a, b});
        s.blocks.push_back(block);
    };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            if (i + 1 < n) spring(at(i, j), at(i + 1, j));
            if (j + 1 < n) spring(at(i, j), at(i, j + 1));
            if (i + 1 < n && j + 1 < n) spring(at(i, j), at(i + 1, j + 1)), spring(at(i + 1, j), at(i, j + 1));
        }
    return s;
}

std::vector<Vec3> randomVector(size_t n, unsigned seed, const SpringSystem& s) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    std::vector<Vec3> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = s.fixed[i] ? Vec3{} : Vec3{normal(rng), normal(rng), normal(rng)};
    return v;
}

double dotAll(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += dot(a[i], b[i]);
    return s;
}

TEST(SpringSystem, TheProductIsTheAssembledMatrixTimesTheVector) {
    const SpringSystem s = cloth(4, 10, 0.5);
    const size_t n = s.points(), m = 3 * n;
    std::vector<double> dense(m * m, 0.0);
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) dense[(3 * i + c) * m + 3 * i + c] = s.masses[i];
    for (size_t k = 0; k < s.ends.size(); ++k)
        for (size_t r = 0; r < 3; ++r)
            for (size_t c = 0; c < 3; ++c) {
                const auto [a, b] = s.ends[k];
                const double v = s.blocks[k][int(r)][int(c)];
                dense[(3 * a + r) * m + 3 * a + c] += v;
                dense[(3 * b + r) * m + 3 * b + c] += v;
                dense[(3 * a + r) * m + 3 * b + c] -= v;
                dense[(3 * b + r) * m + 3 * a + c] -= v;
            }
    const std::vector<Vec3> x = randomVector(n, 1, s);
    std::vector<Vec3> y(n);
    s.multiply(x, y);
    for (size_t i = 1; i < n; ++i)  // point 0 is fixed: its row is filtered
        for (size_t r = 0; r < 3; ++r) {
            double want = 0;
            for (size_t j = 0; j < n; ++j)
                for (size_t c = 0; c < 3; ++c) want += dense[(3 * i + r) * m + 3 * j + c] * x[j][int(c)];
            EXPECT_NEAR(y[i][int(r)], want, 1e-12);
        }
    EXPECT_EQ(y[0], Vec3{});
}

TEST(SpringMultigrid, ItsCycleIsSymmetricAndPositive) {
    const SpringMultigrid mg(cloth(30, 1000, 1e-3));
    ASSERT_GE(mg.levels(), 3u);
    const size_t n = mg.fine().points();
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const std::vector<Vec3> r = randomVector(n, seed, mg.fine()), s = randomVector(n, seed + 100, mg.fine());
        std::vector<Vec3> zr(n), zs(n);
        mg.apply(r, zr);
        mg.apply(s, zs);
        const double left = dotAll(zr, s), right = dotAll(r, zs);
        EXPECT_NEAR(left, right, 1e-10 * (std::fabs(left) + std::fabs(right))) << seed;
        EXPECT_GT(dotAll(zr, r), 0) << seed;
    }
}

// Preconditioned conjugate gradients on A x = b to |r| <= tol |b|; the steps taken.
template <class Precondition>
int solve(const SpringSystem& s, const std::vector<Vec3>& b, std::vector<Vec3>& x, double tol, Precondition precondition) {
    const size_t n = s.points();
    x.assign(n, Vec3{});
    std::vector<Vec3> r = b, z(n), d(n), q(n);
    precondition(r, z);
    d = z;
    double delta = dotAll(r, z);
    const double b_norm = std::sqrt(dotAll(b, b));
    int steps = 0;
    while (std::sqrt(dotAll(r, r)) > tol * b_norm && steps < 5000) {
        s.multiply(d, q);
        const double alpha = delta / dotAll(d, q);
        for (size_t i = 0; i < n; ++i) x[i] += d[i] * alpha, r[i] -= q[i] * alpha;
        precondition(r, z);
        const double next = dotAll(r, z);
        for (size_t i = 0; i < n; ++i) d[i] = z[i] + d[i] * (next / delta);
        delta = next;
        ++steps;
    }
    return steps;
}

TEST(SpringMultigrid, ConjugateGradientsWithItSolveAStiffClothInFarFewerSteps) {
    const SpringSystem system = cloth(40, 1000, 1e-3);
    const SpringMultigrid mg(system);
    const size_t n = system.points();
    const std::vector<Vec3> b = randomVector(n, 7, system);
    std::vector<Vec3> with, without;
    const int steps_mg = solve(system, b, with, 1e-10, [&](const std::vector<Vec3>& r, std::vector<Vec3>& z) { mg.apply(r, z); });
    std::vector<Vec3> diagonal(n, Vec3{});
    for (size_t i = 0; i < n; ++i) diagonal[i] = {system.masses[i], system.masses[i], system.masses[i]};
    for (size_t k = 0; k < system.ends.size(); ++k)
        for (uint32_t e : system.ends[k])
            diagonal[e] += Vec3{system.blocks[k][0][0], system.blocks[k][1][1], system.blocks[k][2][2]};
    const int steps_jacobi = solve(system, b, without, 1e-10, [&](const std::vector<Vec3>& r, std::vector<Vec3>& z) {
        for (size_t i = 0; i < n; ++i) z[i] = system.fixed[i] ? Vec3{} : Vec3{r[i].x / diagonal[i].x, r[i].y / diagonal[i].y, r[i].z / diagonal[i].z};
    });
    EXPECT_LT(steps_mg * 4, steps_jacobi) << steps_mg << " " << steps_jacobi;
    // Both reached the residual asked: the same solution to its order.
    std::vector<Vec3> check(n);
    system.multiply(with, check);
    double err = 0, scale = 0;
    for (size_t i = 0; i < n; ++i) err = std::max(err, length(check[i] - b[i])), scale = std::max(scale, length(b[i]));
    EXPECT_LT(err, 1e-9 * scale * std::sqrt(double(n)));
    double diff = 0, size = 0;
    for (size_t i = 0; i < n; ++i) diff = std::max(diff, length(with[i] - without[i])), size = std::max(size, length(with[i]));
    EXPECT_LT(diff, 1e-6 * size);
}

TEST(SpringMultigrid, ManyFixedPointsCoarsenAsOne) {
    // A whole row of the cloth fixed: the fixed points are one aggregate, so
    // the levels still shrink to a few dozen points (each fixed point its own
    // would leave the coarsest level with the row).
    SpringSystem system = cloth(40, 1000, 1e-3);
    for (size_t i = 0; i < 40; ++i) system.fixed[i] = 1;
    const SpringMultigrid mg(system);
    ASSERT_GE(mg.levels(), 3u);
    const std::vector<Vec3> b = randomVector(system.points(), 3, system);
    std::vector<Vec3> x;
    const int steps = solve(system, b, x, 1e-10, [&](const std::vector<Vec3>& r, std::vector<Vec3>& z) { mg.apply(r, z); });
    EXPECT_LT(steps, 200);
    for (size_t i = 0; i < 40; ++i) EXPECT_EQ(x[i], Vec3{});
}

}  // namespace
}  // namespace solidkit::sim
