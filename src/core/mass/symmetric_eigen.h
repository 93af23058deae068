// Eigen-decomposition of a symmetric 3x3 matrix.
#pragma once

#include "core/base/math.h"

namespace solidkit {

struct SymmetricEigen {
    Vec3 values;  // ascending
    Mat3 vectors; // column k is the unit eigenvector of values[k]; a proper rotation (det +1)
};

// Eigenvalues (ascending) and orthonormal eigenvectors of the symmetric matrix
// `a` (only its upper triangle is read), by cyclic Jacobi rotations to full
// double precision. Equal eigenvalues give an arbitrary but orthonormal basis of
// their eigenspace, never NaN; the vectors always form a right-handed rotation.
// Deterministic: the same matrix gives the same vectors.
SymmetricEigen symmetricEigen(const Mat3& a);

}  // namespace solidkit
