// The symmetric 3x3 eigen-decomposition against matrices built from known
// eigenpairs (A = Rᵀ D R, diagonal and repeated spectra), and the contract of
// its header: ascending values, a right-handed orthonormal basis, the upper
// triangle alone read, the same answer every time.
#include "core/mass/symmetric_eigen.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

namespace solidkit {
namespace {

void expectMatNear(const Mat3& a, const Mat3& b, double tol, const std::string& what = "") {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(a[i][j], b[i][j], tol) << what << " [" << i << "][" << j << "]";
}

Mat3 diag(double a, double b, double c) { return Mat3{{{{a, 0, 0}, {0, b, 0}, {0, 0, c}}}}; }

Vec3 column(const Mat3& m, int k) { return {m[0][k], m[1][k], m[2][k]}; }

Vec3 row(const Mat3& m, int k) { return {m[k][0], m[k][1], m[k][2]}; }

// How far the unit vector `v` is from the axis of the unit vector `axis`,
// whichever way it points.
double axisDistance(Vec3 v, Vec3 axis) { return length(v - (dot(v, axis) < 0 ? -axis : axis)); }

// The largest absolute entry: the scale the residuals are measured against.
double maxAbs(const Mat3& a) {
    double m = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m = std::max(m, std::fabs(a[i][j]));
    return m;
}

// A rotation from a random direction on the unit quaternion sphere.
Mat3 randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> g;
    return toMatrix(Quat{g(rng), g(rng), g(rng), g(rng)});
}

// Every eigenpair of `e` satisfies A v = λ v to within `tol` · max|A|, its
// vectors are orthonormal and right-handed, and its values ascend.
void expectDecomposes(const Mat3& a, const SymmetricEigen& e, double tol, const std::string& what) {
    const double scale = std::max(maxAbs(a), 1e-300);
    for (int k = 0; k < 3; ++k) {
        const Vec3 v = column(e.vectors, k);
        const Vec3 residual = a * v - e.values[k] * v;
        EXPECT_LE(length(residual), tol * scale) << what << ", eigenpair " << k;
    }
    expectMatNear(transpose(e.vectors) * e.vectors, Mat3::identity(), 1e-14, what);
    EXPECT_NEAR(determinant(e.vectors), 1.0, 1e-14) << what;
    EXPECT_LE(e.values[0], e.values[1]) << what;
    EXPECT_LE(e.values[1], e.values[2]) << what;
}

// A diagonal matrix is its own decomposition: the values are its diagonal
// sorted, exactly, and each vector is a coordinate axis (up to sign).
TEST(SymmetricEigen, DiagonalMatrixGivesItsDiagonalSortedAndTheAxes) {
    const SymmetricEigen e = symmetricEigen(diag(3, -1, 2));
    EXPECT_EQ(e.values[0], -1.0);
    EXPECT_EQ(e.values[1], 2.0);
    EXPECT_EQ(e.values[2], 3.0);
    // -1 belongs to y, 2 to z, 3 to x.
    const std::array<Vec3, 3> axes = {Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}};
    for (int k = 0; k < 3; ++k)
        EXPECT_EQ(std::fabs(dot(column(e.vectors, k), axes[static_cast<size_t>(k)])), 1.0) << "eigenvector " << k;
    EXPECT_EQ(determinant(e.vectors), 1.0);
}

// Equal eigenvalues (a sphere, a cube) must give a rotation, not NaN.
TEST(SymmetricEigen, DegenerateMomentsGiveARotation) {
    for (const Mat3& a : {diag(2, 2, 2), diag(1, 3, 3), diag(5, 5, 1), Mat3{}}) {
        const SymmetricEigen e = symmetricEigen(a);
        EXPECT_NEAR(determinant(e.vectors), 1.0, 1e-15);
        const Mat3 vtv = transpose(e.vectors) * e.vectors;
        expectMatNear(vtv, Mat3::identity(), 1e-15);
        for (int k = 0; k < 3; ++k) EXPECT_FALSE(std::isnan(e.values[k]));
    }
}

// A = Rᵀ D R has the eigenvalues of D, and row k of R as the eigenvector of
// D's k-th value: a random rotation is recovered, up to the sign of each axis.
TEST(SymmetricEigen, RandomRotationOfADiagonalIsRecovered) {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(-10, 10);
    for (int trial = 0; trial < 500; ++trial) {
        std::array<double, 3> d = {u(rng), u(rng), u(rng)};
        std::sort(d.begin(), d.end());
        if (d[1] - d[0] < 0.1 || d[2] - d[1] < 0.1) continue;  // well separated: the vectors are determined
        const Mat3 r = randomRotation(rng);
        const Mat3 a = transpose(r) * diag(d[0], d[1], d[2]) * r;
        const SymmetricEigen e = symmetricEigen(a);
        const std::string what = "trial " + std::to_string(trial);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(e.values[k], d[static_cast<size_t>(k)], 1e-13) << what << ", value " << k;
            // A perturbation of size ε turns a vector by about ε / gap (gap >= 0.1).
            EXPECT_LE(axisDistance(column(e.vectors, k), row(r, k)), 1e-13) << what << ", vector " << k;
        }
        expectDecomposes(a, e, 1e-14, what);
    }
}

// A double eigenvalue: its two vectors are any orthonormal pair of the plane
// orthogonal to the single one, and the single one is recovered.
TEST(SymmetricEigen, RepeatedEigenvalueUnderARotation) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const Mat3 r = randomRotation(rng);
        const std::string what = "trial " + std::to_string(trial);
        // A double value at the bottom (an oblate body) and at the top (a prolate one).
        {
            const SymmetricEigen e = symmetricEigen(transpose(r) * diag(1, 1, 4) * r);
            EXPECT_NEAR(e.values[0], 1.0, 1e-14) << what;
            EXPECT_NEAR(e.values[1], 1.0, 1e-14) << what;
            EXPECT_NEAR(e.values[2], 4.0, 1e-14) << what;
            EXPECT_LE(axisDistance(column(e.vectors, 2), row(r, 2)), 1e-14) << what;
            expectDecomposes(transpose(r) * diag(1, 1, 4) * r, e, 1e-14, what + " (1, 1, 4)");
        }
        {
            const SymmetricEigen e = symmetricEigen(transpose(r) * diag(-2, 5, 5) * r);
            EXPECT_NEAR(e.values[0], -2.0, 1e-14) << what;
            EXPECT_NEAR(e.values[1], 5.0, 1e-14) << what;
            EXPECT_NEAR(e.values[2], 5.0, 1e-14) << what;
            EXPECT_LE(axisDistance(column(e.vectors, 0), row(r, 0)), 1e-14) << what;
            expectDecomposes(transpose(r) * diag(-2, 5, 5) * r, e, 1e-14, what + " (-2, 5, 5)");
        }
    }
}

// A multiple of the identity: every vector is an eigenvector, so the value
// comes three times and any rotation is a valid basis.
TEST(SymmetricEigen, TripleEigenvalueGivesThatValueThreeTimes) {
    const SymmetricEigen e = symmetricEigen(diag(-3.5, -3.5, -3.5));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(e.values[k], -3.5);
    expectDecomposes(diag(-3.5, -3.5, -3.5), e, 0.0, "-3.5 I");
}

TEST(SymmetricEigen, RandomSymmetricMatricesDecomposeExactly) {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 1000; ++trial) {
        Mat3 a;
        for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) a[i][j] = a[j][i] = u(rng) * std::pow(10.0, trial % 7 - 3);
        const SymmetricEigen e = symmetricEigen(a);
        EXPECT_LE(e.values[0], e.values[1]);
        EXPECT_LE(e.values[1], e.values[2]);
        const Mat3 back = e.vectors * diag(e.values[0], e.values[1], e.values[2]) * transpose(e.vectors);
        const double scale = std::max({std::fabs(e.values[0]), std::fabs(e.values[2]), 1e-300});
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) ASSERT_NEAR(back[i][j], a[i][j], 1e-14 * scale) << "trial " << trial;
        ASSERT_NEAR(determinant(e.vectors), 1.0, 1e-14) << "trial " << trial;
    }
}

// Residuals and the basis on random symmetric matrices of mixed-sign spectra
// and scales from 1e-8 to 1e8: ‖A v − λ v‖ stays at the rounding level of A.
TEST(SymmetricEigen, ResidualsAreAtTheRoundingLevel) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 1000; ++trial) {
        const double scale = std::pow(10.0, trial % 17 - 8);
        Mat3 a;
        for (int i = 0; i < 3; ++i)
            for (int j = i; j < 3; ++j) a[i][j] = a[j][i] = u(rng) * scale;
        expectDecomposes(a, symmetricEigen(a), 1e-14, "trial " + std::to_string(trial));
    }
}

// Only the upper triangle is read: whatever the lower one holds, the answer is
// that of the symmetric matrix of the upper triangle, bit for bit.
TEST(SymmetricEigen, OnlyTheUpperTriangleIsRead) {
    const Mat3 upper{{{{4, 1, -2}, {1, 3, 0.5}, {-2, 0.5, -1}}}};
    Mat3 garbage = upper;
    garbage[1][0] = 100;
    garbage[2][0] = std::nan("");
    garbage[2][1] = -7;
    const SymmetricEigen a = symmetricEigen(upper), b = symmetricEigen(garbage);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
    expectDecomposes(upper, a, 1e-14, "the upper triangle");
}

// The same matrix gives the same bits, call after call.
TEST(SymmetricEigen, Deterministic) {
    std::mt19937 rng(5);
    const Mat3 r = randomRotation(rng);
    const Mat3 a = transpose(r) * diag(0.25, 1, 9) * r;
    const SymmetricEigen first = symmetricEigen(a);
    for (int run = 0; run < 10; ++run) {
        const SymmetricEigen again = symmetricEigen(a);
        ASSERT_EQ(std::memcmp(&first, &again, sizeof first), 0) << "run " << run;
    }
}

}  // namespace
}  // namespace solidkit
