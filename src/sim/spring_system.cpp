// Spring systems and their aggregation multigrid.
#include "sim/spring_system.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "core/base/csr.h"
#include "core/base/error.h"
#include "core/base/parallel.h"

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

// The next level's shape for the piecewise-constant P of `of` (Pᵀ A P):
// its fixed points, and a spring for each two aggregates that springs join,
// in the order of the pair; `into` gets each spring's coarse spring, or
// kInside for a spring within one aggregate (Pᵀ A P drops those: A is blind
// to translations). The coarse masses and blocks are sums over `of` and
// `into` (sumMasses, sumBlocks).
constexpr uint32_t kInside = UINT32_MAX;

void coarseShape(const SpringSystem& s, const std::vector<uint32_t>& of, uint32_t count, SpringSystem& c,
                 std::vector<uint32_t>& into) {
    c.masses.assign(count, 0.0);
    c.fixed.assign(count, 0);
    for (size_t i = 0; i < s.points(); ++i)
        if (s.fixed[i]) c.fixed[of[i]] = 1;
    std::vector<std::pair<uint64_t, uint32_t>> keyed;
    keyed.reserve(s.ends.size());
    into.assign(s.ends.size(), kInside);
    for (uint32_t k = 0; k < s.ends.size(); ++k) {
        uint32_t a = of[s.ends[k][0]], b = of[s.ends[k][1]];
        if (a == b) continue;
        if (a > b) std::swap(a, b);
        keyed.push_back({(uint64_t{a} << 32) | b, k});
    }
    std::sort(keyed.begin(), keyed.end());
    c.ends.clear();
    for (size_t k = 0; k < keyed.size(); ++k) {
        if (k == 0 || keyed[k].first != keyed[k - 1].first)
            c.ends.push_back({static_cast<uint32_t>(keyed[k].first >> 32), static_cast<uint32_t>(keyed[k].first)});
        into[keyed[k].second] = static_cast<uint32_t>(c.ends.size() - 1);
    }
}

// The coarse masses and blocks: sums over the aggregates and over the
// springs that join the same two, each in the fine order.
void sumMasses(const SpringSystem& s, const std::vector<uint32_t>& of, SpringSystem& c) {
    c.masses.assign(c.fixed.size(), 0.0);
    for (size_t i = 0; i < s.points(); ++i) c.masses[of[i]] += s.masses[i];
}
void sumBlocks(const SpringSystem& s, const std::vector<uint32_t>& into, SpringSystem& c) {
    c.blocks.assign(c.ends.size(), Mat3{});
    for (size_t k = 0; k < s.ends.size(); ++k)
        if (into[k] != kInside) c.blocks[into[k]] = c.blocks[into[k]] + s.blocks[k];
}

// The six entries of a symmetric block (its off-diagonal pairs averaged,
// which keeps a block that rounding left a little asymmetric symmetric).
template <class T>
Sym3<T> symmetric(const Mat3& m) {
    return {static_cast<T>(m[0][0]), static_cast<T>(m[1][1]), static_cast<T>(m[2][2]),
            static_cast<T>(0.5 * (m[0][1] + m[1][0])), static_cast<T>(0.5 * (m[0][2] + m[2][0])),
            static_cast<T>(0.5 * (m[1][2] + m[2][1]))};
}

template <class T>
Vec3 times(const Sym3<T>& s, Vec3 v) {
    const double xx = s.xx, yy = s.yy, zz = s.zz, xy = s.xy, xz = s.xz, yz = s.yz;
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z};
}

// Springs from which a product is taken in two halves (below).
constexpr size_t kSplitSprings = 16384;

// y = A x: the diagonal, each spring's block on its two ends, fixed rows 0.
// With at least kSplitSprings springs, the first half of them is summed into
// y and the second into `half`, on two threads when there are two, and the
// two added: the same sums whatever the thread count.
template <class T>
void multiplyBlocks(const std::vector<double>& masses, const std::vector<std::array<uint32_t, 2>>& ends,
                    const std::vector<Sym3<T>>& blocks, const std::vector<char>& fixed, const std::vector<Vec3>& x,
                    std::vector<Vec3>& y, std::vector<Vec3>& half, int threads) {
    const size_t n = masses.size();
    auto springs = [&](std::vector<Vec3>& out, size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) {
            const auto [a, b] = ends[k];
            const Vec3 t = times(blocks[k], x[a] - x[b]);
            out[a] += t;
            out[b] -= t;
        }
    };
    if (ends.size() < kSplitSprings) {
        for (size_t i = 0; i < n; ++i) y[i] = x[i] * masses[i];
        springs(y, 0, ends.size());
    } else {
        half.resize(n);
        const size_t middle = ends.size() / 2;
        parallelChunks(2, 1, threads, [&](size_t part, size_t) {
            if (part == 0) {
                for (size_t i = 0; i < n; ++i) y[i] = x[i] * masses[i];
                springs(y, 0, middle);
            } else {
                std::fill(half.begin(), half.end(), Vec3{});
                springs(half, middle, ends.size());
            }
        });
        for (size_t i = 0; i < n; ++i) y[i] += half[i];
    }
    for (size_t i = 0; i < n; ++i)
        if (fixed[i]) y[i] = {};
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

SpringMultigrid::SpringMultigrid(SpringSystem fine, int threads) : fine_(std::move(fine)), threads_(threads) {
    // The shape: the aggregates of every level, from the springs' ends and
    // the fixed points alone.
    coarse_.reserve(kMaxLevels);  // `last` points into it
    const SpringSystem* last = &fine_;
    while (last->points() > kCoarsest && coarse_.size() + 1 < kMaxLevels) {
        auto [of, count] = aggregate(*last);
        if (count > last->points() * 9 / 10) break;  // too little to gain from another level
        coarse_.emplace_back();
        into_.emplace_back();
        coarseShape(*last, of, count, coarse_.back(), into_.back());
        of_.push_back(std::move(of));
        last = &coarse_.back();
    }
    levels_.resize(coarse_.size() + 1);
    for (size_t l = 0; l < levels_.size(); ++l) {
        const SpringSystem& s = l == 0 ? fine_ : coarse_[l - 1];
        Level& level = levels_[l];
        level.ends = s.ends;
        level.fixed = s.fixed;
        if (l < of_.size()) level.coarse = of_[l];
        level.x.resize(s.fixed.size());
        level.b.resize(s.fixed.size());
        level.r.resize(s.fixed.size());
    }
    computeNumbers();
}

bool SpringMultigrid::sameShape(const SpringSystem& s) const {
    return s.ends == fine_.ends && s.fixed == fine_.fixed && s.masses.size() == fine_.masses.size() &&
           s.blocks.size() == fine_.blocks.size();
}

void SpringMultigrid::refresh(const SpringSystem& fine) {
    if (!sameShape(fine))
        throw Error(Errc::Usage, "a multigrid refreshes only for the springs and fixed points it was built for");
    fine_.masses = fine.masses;
    fine_.blocks = fine.blocks;
    computeNumbers();
}

void SpringMultigrid::computeNumbers() {
    fine_blocks_.resize(fine_.blocks.size());
    for (size_t k = 0; k < fine_.blocks.size(); ++k) fine_blocks_[k] = symmetric<double>(fine_.blocks[k]);
    // The coarse levels in double (sums of the fine blocks), then each level
    // in the cycle's single precision.
    for (size_t l = 0; l < coarse_.size(); ++l) {
        const SpringSystem& finer = l == 0 ? fine_ : coarse_[l - 1];
        sumMasses(finer, of_[l], coarse_[l]);
        sumBlocks(finer, into_[l], coarse_[l]);
    }
    for (size_t l = 0; l < levels_.size(); ++l) {
        const SpringSystem& s = l == 0 ? fine_ : coarse_[l - 1];
        Level& level = levels_[l];
        const size_t n = s.points();
        level.masses = s.masses;
        level.blocks.resize(s.blocks.size());
        for (size_t k = 0; k < s.blocks.size(); ++k) level.blocks[k] = symmetric<float>(s.blocks[k]);
        std::vector<Mat3>& diagonal = diagonal_;
        diagonal.resize(n);
        for (size_t i = 0; i < n; ++i) diagonal[i] = Mat3{{{{s.masses[i], 0, 0}, {0, s.masses[i], 0}, {0, 0, s.masses[i]}}}};
        for (size_t k = 0; k < s.ends.size(); ++k) {
            diagonal[s.ends[k][0]] = diagonal[s.ends[k][0]] + s.blocks[k];
            diagonal[s.ends[k][1]] = diagonal[s.ends[k][1]] + s.blocks[k];
        }
        level.smoother.resize(n);
        for (size_t i = 0; i < n; ++i) level.smoother[i] = s.fixed[i] ? Sym3<float>{} : symmetric<float>(inverse(diagonal[i]));
    }
    // The coarsest level, dense: A with the fixed rows and columns the identity.
    const SpringSystem& s = coarse_.empty() ? fine_ : coarse_.back();
    dense_size_ = 0;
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

void SpringMultigrid::multiply(const std::vector<Vec3>& x, std::vector<Vec3>& y) const {
    multiplyBlocks(fine_.masses, fine_.ends, fine_blocks_, fine_.fixed, x, y, half_, threads_);
}

void SpringMultigrid::cycle(size_t index) const {
    const Level& level = levels_[index];
    const Level& s = level;
    const size_t n = s.points();
    std::vector<Vec3>& x = level.x;
    const std::vector<Vec3>& b = level.b;
    std::vector<Vec3>& r = level.r;
    auto product = [&] { multiplyBlocks(s.masses, s.ends, s.blocks, s.fixed, x, r, half_, threads_); };
    auto smooth = [&] {
        product();
        for (size_t i = 0; i < n; ++i) x[i] += times(level.smoother[i], b[i] - r[i]) * kSmootherWeight;
    };
    if (index + 1 == levels_.size() && dense_size_ == 0) {
        for (size_t i = 0; i < n; ++i) x[i] = times(level.smoother[i], b[i]) * kSmootherWeight;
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
    for (size_t i = 0; i < n; ++i) x[i] = times(level.smoother[i], b[i]) * kSmootherWeight;
    for (int sweep = 1; sweep < kSweeps; ++sweep) smooth();
    // The coarse correction: the residual summed over each aggregate, the
    // coarse level solved, its answer added back to every point of it. Twice
    // (a W-cycle) but on the coarsest two levels.
    const Level& next = levels_[index + 1];
    const int corrections = index + 2 < levels_.size() ? 2 : 1;
    for (int c = 0; c < corrections; ++c) {
        product();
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
    for (size_t i = 0; i < r.size(); ++i) top.b[i] = top.fixed[i] ? Vec3{} : r[i];
    cycle(0);
    z = top.x;
}

}  // namespace solidkit::sim
