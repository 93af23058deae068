// The linear systems of the implicit spring step (soft_body.h) and the
// preconditioner that solves them fast: an aggregation multigrid whose every
// level is again a spring system.
//
// A spring system is A = M + Σ_k S_k (x_a - x_b) at a and its opposite at b:
// a diagonal of point masses and one symmetric 3 × 3 block per spring, with
// fixed points (pinned: their rows and columns are the identity, and what
// reaches them is filtered to 0). The implicit step's A = M - h ∂f/∂v -
// h² ∂f/∂x is one, with S_k = -h ∂f_a/∂v_a - h² ∂f_a/∂x_a.
//
// The multigrid (plain aggregation, as in Vaněk, Mandel and Brezina's
// algebraic multigrid, without the prolongator smoothing): points are
// grouped into aggregates of a point and its free neighbours (a greedy pass,
// then the rest joined to an aggregate beside them); the coarse system's
// point is an aggregate, its mass the sum, and every spring between two
// aggregates a coarse spring with the same block, summed where several join
// the same two (the piecewise-constant prolongation P gives Pᵀ A P exactly
// that: a spring inside an aggregate adds nothing, as A is blind to
// translations). The fixed points are one aggregate, fixed again. Down to a
// few dozen points, solved there by a dense Cholesky factorisation (or,
// where the coarsening stalls above a few hundred, by more smoothing). One
// cycle (a W-cycle: two coarse corrections a level, but on the coarsest
// two), with the same damped block-Jacobi sweep before and after, is a
// symmetric positive definite preconditioner for conjugate gradients.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/base/math.h"

namespace solidkit::sim {

struct SpringSystem {
    std::vector<double> masses;                  // the diagonal's point masses, each positive
    std::vector<std::array<uint32_t, 2>> ends;   // each spring's two points
    std::vector<Mat3> blocks;                    // each spring's symmetric block S
    std::vector<char> fixed;                     // pinned points

    size_t points() const { return masses.size(); }
    // y = A x, with the fixed points' entries of y set to 0.
    void multiply(const std::vector<Vec3>& x, std::vector<Vec3>& y) const;
};

// A symmetric 3 × 3 block by its six entries: a third of a Mat3's memory
// in float, two thirds in double.
template <class T>
struct Sym3 {
    T xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

class SpringMultigrid {
public:
    // `threads`: for the products of the largest levels (0: one per core);
    // the numbers do not depend on it.
    explicit SpringMultigrid(SpringSystem fine, int threads = 1);
    // Whether `s` has the springs (their ends, in order), points and fixed
    // points this multigrid was built for: the next step of the same body.
    bool sameShape(const SpringSystem& s) const;
    // New masses and blocks for the same shape: the aggregates are kept, every
    // number of every level is redone, and the cycle is the one a new
    // multigrid of `fine` would have. Throws Error{Usage} when !sameShape(fine).
    void refresh(const SpringSystem& fine);
    // y = A x for the fine system, as SpringSystem::multiply, from the six
    // entries of each block (a large system's springs summed in two halves:
    // multiplyBlocks in spring_system.cpp).
    void multiply(const std::vector<Vec3>& x, std::vector<Vec3>& y) const;
    // z = one cycle from zero on A z = r (r's fixed entries 0); z's fixed entries are 0.
    void apply(const std::vector<Vec3>& r, std::vector<Vec3>& z) const;
    size_t levels() const { return levels_.size(); }
    const SpringSystem& fine() const { return fine_; }

private:
    // A level of the cycle. Its blocks and smoother are in float: the cycle
    // is a preconditioner, which need only be a fixed symmetric positive
    // definite operator, and single precision halves the memory its
    // products read. Its vectors stay double.
    struct Level {
        std::vector<double> masses;
        std::vector<std::array<uint32_t, 2>> ends;
        std::vector<Sym3<float>> blocks;
        std::vector<char> fixed;
        std::vector<Sym3<float>> smoother;  // per point, the inverse of its diagonal block (0 for a fixed point)
        std::vector<uint32_t> coarse;       // per point, its aggregate on the next level (the last level has none)
        mutable std::vector<Vec3> x, b, r;  // the cycle's scratch
        size_t points() const { return masses.size(); }
    };
    void cycle(size_t level) const;  // solves levels_[level]'s A x = b, both in its scratch
    void computeNumbers();           // every level's masses, blocks, smoother, and the dense factor
    SpringSystem fine_;
    // The coarse levels in double (ends and fixed points kept; masses and
    // blocks summed again by computeNumbers), each level's aggregate of a
    // point (of_) and coarse spring of a spring (into_).
    std::vector<SpringSystem> coarse_;
    std::vector<std::vector<uint32_t>> of_, into_;
    std::vector<Mat3> diagonal_;  // computeNumbers' scratch
    int threads_ = 1;
    mutable std::vector<Vec3> half_;  // a split product's second half (multiplyBlocks)
    std::vector<Sym3<double>> fine_blocks_;
    std::vector<Level> levels_;
    std::vector<double> dense_;  // the coarsest level's Cholesky factor (3n x 3n, lower, by rows)
    size_t dense_size_ = 0;
};

}  // namespace solidkit::sim
