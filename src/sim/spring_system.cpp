// Spring systems and their aggregation multigrid.
#include "sim/spring_system.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "core/base/csr.h"

namespace solidkit::sim {
namespace {

// Coarsen while a level has more points than this; solve it densely then.
constexpr size_t kCoarsest = 48;
// A coarsest level of more points than this (the coarsening stalled) is not
// factorised: it gets kStalledSweeps smoothing sweeps instead.
constexpr size_t kDenseMost = 256;
constexpr int kStalledSweeps = 8;
constexpr size_t kMaxLevels = 12;
// The damped block-Jacobi smoother: its weight and its sweeps before and
// after the coarse correction.
constexpr double kSmootherWeight = 0.8;
constexpr int kSweeps = 1;

Mat3 add(const Mat3& a, const Mat3& b) {
    Mat3 out = a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[i][j] += b[i][j];
    return out;
}

// The inverse of a symmetric positive definite 3 x 3 matrix (its adjugate
// over its determinant); 0 when it is singular to rounding.
Mat3 inverse(const Mat3& a) {
    const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1], c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2],
                 c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    if (!(det > 0)) return {};
    Mat3 out;
    out[0][0] = c00;
    out[1][0] = c01;
    out[2][0] = c02;
    out[0][1] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
    out[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
    out[2][1] = a[0][1] * a[2][0] - a[0][0] * a[2][1];
    out[0][2] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
    out[1][2] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
    out[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    for (auto& row : out.m)
        for (double& x : row) x /= det;
    return out;
}

// Per point its aggregate, and the aggregate count. The fixed points are
// one aggregate, fixed (their corrections are 0 at every level: the springs
// that reach them only add to the free ends' diagonals); a free point whose
// free neighbours are all still free starts an aggregate with them; a free
// point left joins a neighbour's aggregate; a free point with no neighbour
// in one is its own.
std::pair<std::vector<uint32_t>, uint32_t> aggregate(const SpringSystem& s) {
    const size_t n = s.points();
    const Csr<uint32_t, uint32_t> neighbours = buildCsr<uint32_t, uint32_t>(n, [&](auto emit) {
        for (const auto& [a, b] : s.ends)
            if (!s.fixed[a] && !s.fixed[b]) emit(a, b), emit(b, a);
    });
    constexpr uint32_t kNone = UINT32_MAX;
    std::vector<uint32_t> of(n, kNone);
    uint32_t count = 0, fixed = kNone;
    for (uint32_t i = 0; i < n; ++i) {
        if (s.fixed[i]) {
            if (fixed == kNone) fixed = count++;
            of[i] = fixed;
            continue;
        }
        if (of[i] != kNone) continue;
        bool clear = true;
        for (uint32_t j : neighbours.row(i)) clear = clear && of[j] == kNone;
        if (!clear) continue;
        of[i] = count;
        for (uint32_t j : neighbours.row(i)) of[j] = count;
        ++count;
    }
    for (uint32_t i = 0; i < n; ++i) {
        if (of[i] != kNone) continue;
        for (uint32_t j : neighbours.row(i))
            if (of[j] != kNone && !s.fixed[j]) {
                of[i] = of[j];
                break;
            }
    }
    for (uint32_t i = 0; i < n; ++i)
        if (of[i] == kNone) of[i] = count++;
    return {std::move(of), count};
}

// Pᵀ A P for the piecewise-constant P of `of`: masses summed, springs inside
// an aggregate dropped, springs between two summed into one.
SpringSystem coarsen(const SpringSystem& s, const std::vector<uint32_t>& of, uint32_t count) {
    SpringSystem c;
    c.masses.assign(count, 0.0);
    c.fixed.assign(count, 0);
    for (size_t i = 0; i < s.points(); ++i) {
        c.masses[of[i]] += s.masses[i];
        if (s.fixed[i]) c.fixed[of[i]] = 1;
    }
    std::vector<std::pair<uint64_t, uint32_t>> keyed;
    keyed.reserve(s.ends.size());
    for (uint32_t k = 0; k < s.ends.size(); ++k) {
        uint32_t a = of[s.ends[k][0]], b = of[s.ends[k][1]];
        if (a == b) continue;
        if (a > b) std::swap(a, b);
        keyed.push_back({(uint64_t{a} << 32) | b, k});
    }
    std::sort(keyed.begin(), keyed.end());
    for (size_t k = 0; k < keyed.size(); ++k) {
        if (k == 0 || keyed[k].first != keyed[k - 1].first) {
            c.ends.push_back({static_cast<uint32_t>(keyed[k].first >> 32), static_cast<uint32_t>(keyed[k].first)});
            c.blocks.push_back(s.blocks[keyed[k].second]);
        } else {
            c.blocks.back() = add(c.blocks.back(), s.blocks[keyed[k].second]);
        }
    }
    return c;
}

}  // namespace

void SpringSystem::multiply(const std::vector<Vec3>& x, std::vector<Vec3>& y) const {
    const size_t n = points();
    for (size_t i = 0; i < n; ++i) y[i] = x[i] * masses[i];
    for (size_t k = 0; k < ends.size(); ++k) {
        const auto [a, b] = ends[k];
        const Vec3 t = blocks[k] * (x[a] - x[b]);
        y[a] += t;
        y[b] -= t;
    }
    for (size_t i = 0; i < n; ++i)
        if (fixed[i]) y[i] = {};
}

SpringMultigrid::SpringMultigrid(SpringSystem fine) {
    levels_.push_back({std::move(fine), {}, {}, {}, {}, {}});
    while (levels_.back().system.points() > kCoarsest && levels_.size() < kMaxLevels) {
        Level& level = levels_.back();
        auto [of, count] = aggregate(level.system);
        if (count > level.system.points() * 9 / 10) break;  // too little to gain from another level
        SpringSystem coarse = coarsen(level.system, of, count);
        level.coarse = std::move(of);
        levels_.push_back({std::move(coarse), {}, {}, {}, {}, {}});
    }
    for (Level& level : levels_) {
        const SpringSystem& s = level.system;
        const size_t n = s.points();
        std::vector<Mat3> diagonal(n);
        for (size_t i = 0; i < n; ++i) diagonal[i] = Mat3{{{{s.masses[i], 0, 0}, {0, s.masses[i], 0}, {0, 0, s.masses[i]}}}};
        for (size_t k = 0; k < s.ends.size(); ++k) {
            diagonal[s.ends[k][0]] = add(diagonal[s.ends[k][0]], s.blocks[k]);
            diagonal[s.ends[k][1]] = add(diagonal[s.ends[k][1]], s.blocks[k]);
        }
        level.smoother.resize(n);
        for (size_t i = 0; i < n; ++i) level.smoother[i] = s.fixed[i] ? Mat3{} : inverse(diagonal[i]);
        level.x.resize(n);
        level.b.resize(n);
        level.r.resize(n);
    }
    // The coarsest level, dense: A with the fixed rows and columns the identity.
    const SpringSystem& s = levels_.back().system;
    if (s.points() > kDenseMost) return;
    const size_t n = s.points(), m = 3 * n;
    dense_size_ = m;
    dense_.assign(m * m, 0.0);
    auto at = [&](size_t i, size_t j) -> double& { return dense_[i * m + j]; };
    for (size_t i = 0; i < n; ++i)
        for (size_t c = 0; c < 3; ++c) at(3 * i + c, 3 * i + c) = s.fixed[i] ? 1.0 : s.masses[i];
    for (size_t k = 0; k < s.ends.size(); ++k) {
        const auto [a, b] = s.ends[k];
        for (size_t r = 0; r < 3; ++r)
            for (size_t c = 0; c < 3; ++c) {
                const double v = s.blocks[k][int(r)][int(c)];
                if (!s.fixed[a]) at(3 * a + r, 3 * a + c) += v;
                if (!s.fixed[b]) at(3 * b + r, 3 * b + c) += v;
                if (!s.fixed[a] && !s.fixed[b]) at(3 * a + r, 3 * b + c) -= v, at(3 * b + r, 3 * a + c) -= v;
            }
    }
    // Cholesky, in place (lower); a pivot that is not positive (rounding, or
    // a free point with no mass and no spring) is made 1, leaving that
    // component uncorrected.
    for (size_t j = 0; j < m; ++j) {
        double d = at(j, j);
        for (size_t k = 0; k < j; ++k) d -= at(j, k) * at(j, k);
        const bool ok = d > 0;
        at(j, j) = ok ? std::sqrt(d) : 1.0;
        for (size_t i = j + 1; i < m; ++i) {
            double v = at(i, j);
            for (size_t k = 0; k < j; ++k) v -= at(i, k) * at(j, k);
            at(i, j) = ok ? v / at(j, j) : 0.0;
        }
    }
}

void SpringMultigrid::cycle(size_t index) const {
    const Level& level = levels_[index];
    const SpringSystem& s = level.system;
    const size_t n = s.points();
    std::vector<Vec3>& x = level.x;
    const std::vector<Vec3>& b = level.b;
    std::vector<Vec3>& r = level.r;
    auto smooth = [&] {
        s.multiply(x, r);
        for (size_t i = 0; i < n; ++i) x[i] += level.smoother[i] * (b[i] - r[i]) * kSmootherWeight;
    };
    if (index + 1 == levels_.size() && dense_size_ == 0) {
        for (size_t i = 0; i < n; ++i) x[i] = level.smoother[i] * b[i] * kSmootherWeight;
        for (int sweep = 1; sweep < kStalledSweeps; ++sweep) smooth();
        return;
    }
    if (index + 1 == levels_.size()) {
        const size_t m = dense_size_;
        std::vector<double> y(m);
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < 3; ++c) y[3 * i + c] = s.fixed[i] ? 0.0 : b[i][int(c)];
        for (size_t i = 0; i < m; ++i) {  // L y' = y
            double v = y[i];
            for (size_t k = 0; k < i; ++k) v -= dense_[i * m + k] * y[k];
            y[i] = v / dense_[i * m + i];
        }
        for (size_t i = m; i-- > 0;) {  // Lᵀ x = y'
            double v = y[i];
            for (size_t k = i + 1; k < m; ++k) v -= dense_[k * m + i] * y[k];
            y[i] = v / dense_[i * m + i];
        }
        for (size_t i = 0; i < n; ++i) x[i] = s.fixed[i] ? Vec3{} : Vec3{y[3 * i], y[3 * i + 1], y[3 * i + 2]};
        return;
    }
    // The first sweep from x = 0 needs no product.
    for (size_t i = 0; i < n; ++i) x[i] = level.smoother[i] * b[i] * kSmootherWeight;
    for (int sweep = 1; sweep < kSweeps; ++sweep) smooth();
    // The coarse correction: the residual summed over each aggregate, the
    // coarse level solved, its answer added back to every point of it. Twice
    // (a W-cycle) but on the coarsest two levels.
    const Level& next = levels_[index + 1];
    const int corrections = index + 2 < levels_.size() ? 2 : 1;
    for (int c = 0; c < corrections; ++c) {
        s.multiply(x, r);
        std::fill(next.b.begin(), next.b.end(), Vec3{});
        for (size_t i = 0; i < n; ++i)
            if (!s.fixed[i]) next.b[level.coarse[i]] += b[i] - r[i];
        cycle(index + 1);
        for (size_t i = 0; i < n; ++i)
            if (!s.fixed[i]) x[i] += next.x[level.coarse[i]];
    }
    for (int sweep = 0; sweep < kSweeps; ++sweep) smooth();
}

void SpringMultigrid::apply(const std::vector<Vec3>& r, std::vector<Vec3>& z) const {
    const Level& top = levels_.front();
    for (size_t i = 0; i < r.size(); ++i) top.b[i] = top.system.fixed[i] ? Vec3{} : r[i];
    cycle(0);
    z = top.x;
}

}  // namespace solidkit::sim
