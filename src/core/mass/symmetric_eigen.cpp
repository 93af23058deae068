// Cyclic Jacobi eigenvalue algorithm for a symmetric 3x3 matrix (Golub and Van
// Loan 2013, "Matrix Computations", 4th ed., §8.5.2).
//
// 1. Sweep over the three off-diagonal entries; for each non-zero (p, q) compute
//    the rotation that zeroes it (the stable tangent t = sign(θ)/(|θ| + √(θ²+1))),
//    apply it to the matrix and accumulate it into V.
// 2. Stop when the off-diagonal mass is below the rounding level of the diagonal
//    (at most 50 sweeps; in practice 4-6).
// 3. Sort the eigenpairs ascending, and flip the last column if det(V) < 0 so
//    that V is a proper rotation.
// Jacobi never divides by a difference of eigenvalues, so equal moments (a
// sphere, a cube) need no special case and cannot produce NaN.
#include "core/mass/symmetric_eigen.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace solidkit {

SymmetricEigen symmetricEigen(const Mat3& input) {
    Mat3 a = input;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < i; ++j) a[i][j] = a[j][i];  // symmetric from the upper triangle
    Mat3 v = Mat3::identity();

    for (int sweep = 0; sweep < 50; ++sweep) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if (!(off > 1e-36 * diag) || off == 0) break;  // also stops on NaN input
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                const double apq = a[p][q];
                if (apq == 0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2 * apq);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), s = t * c;
                // A <- Jᵀ A J with J the rotation in the (p, q) plane.
                for (int k = 0; k < 3; ++k) {
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                a[p][q] = a[q][p] = 0;
                for (int k = 0; k < 3; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }

    std::array<int, 3> order{0, 1, 2};
    std::stable_sort(order.begin(), order.end(), [&a](int i, int j) { return a[i][i] < a[j][j]; });
    SymmetricEigen result;
    for (int k = 0; k < 3; ++k) {
        result.values[k] = a[order[k]][order[k]];
        for (int r = 0; r < 3; ++r) result.vectors[r][k] = v[r][order[k]];
    }
    if (determinant(result.vectors) < 0)
        for (int r = 0; r < 3; ++r) result.vectors[r][2] = -result.vectors[r][2];
    return result;
}

}  // namespace solidkit
