// Mass properties by signed tetrahedra (the talk Interaction With 3D Geometry,
// slides 48-55).
//
// 1. Pick a reference point r near the mesh (the centre of the used vertices'
//    bounding box): every term below is computed from u = a - r, v = b - r,
//    w = c - r, so nothing is lost to a far origin.
// 2. For each triangle, the tetrahedron (r, a, b, c) has signed volume
//    d/6 with d = u · (v × w), first moment d/24 (u + v + w) and second moment
//    d/120 (u uᵀ + v vᵀ + w wᵀ + s sᵀ), s = u + v + w.
// 3. The sums are compensated (Neumaier) over blocks of 64 triangles, so
//    millions of small signed terms add up to nearly full double precision;
//    blocks make fixed runs of 32,768 triangles, summed on any number of
//    threads and added in order, so the bits do not depend on the count.
// 4. c = r + M₁/V; the covariance about c is C_r - V (c - r)(c - r)ᵀ; the
//    inertia is trace(C)·I - C; the principal frame is its eigen-decomposition.
#include "core/mass/mass.h"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/base/summation.h"
#include "core/mass/symmetric_eigen.h"

namespace solidkit {

namespace {

// Triangles per run of the sums: fixed, so that the runs, and so every sum,
// are the same on any thread count.
constexpr size_t kRun = size_t{1} << 15;
// Within a run, terms are added plainly in blocks of kBlock triangles and the
// block sums compensated (Neumaier): the error stays at the level of one
// block's rounding (kBlock ulps at worst), at a fraction of the cost of
// compensating each term. The runs' compensated sums are then added in order.
constexpr size_t kBlock = 64;

// The centre of the bounding box of the corners of triangles [0, n), where
// corners(i) gives triangle i's three positions; nullopt when there are none.
template <class Corners>
std::optional<Vec3> referencePoint(size_t n, const Corners& corners, int threads) {
    std::vector<Aabb> boxes((n + kRun - 1) / kRun);
    parallelChunks(n, kRun, threads, [&](size_t begin, size_t end) {
        Aabb& box = boxes[begin / kRun];
        for (size_t i = begin; i < end; ++i)
            for (const Vec3& p : corners(i)) box.grow(p);
    });
    Aabb box;
    for (const Aabb& run : boxes)
        if (!run.empty()) box.grow(run.lo), box.grow(run.hi);
    if (box.empty()) return std::nullopt;
    return (box.lo + box.hi) * 0.5;
}

// Σ terms over triangles [0, n), kSums sums at once: terms(i, block) adds
// triangle i's kSums terms into block. Summed in the fixed runs and blocks
// above, the runs on up to `threads` at once: the same bits on any count.
template <size_t kSums, class Terms>
std::array<double, kSums> runSums(size_t n, int threads, const Terms& terms) {
    using Sums = std::array<CompensatedSum, kSums>;
    std::vector<Sums> runs((n + kRun - 1) / kRun);
    parallelChunks(n, kRun, threads, [&](size_t begin, size_t end) {
        Sums& total = runs[begin / kRun];
        std::array<double, kSums> block{};
        size_t in_block = 0;
        for (size_t i = begin; i < end; ++i) {
            terms(i, block);
            if (++in_block == kBlock) {
                for (size_t k = 0; k < kSums; ++k) total[k].add(std::exchange(block[k], 0.0));
                in_block = 0;
            }
        }
        for (size_t k = 0; k < kSums; ++k) total[k].add(block[k]);
    });
    Sums total;
    for (const Sums& run : runs)
        for (size_t k = 0; k < kSums; ++k) total[k].add(run[k]);
    std::array<double, kSums> out;
    for (size_t k = 0; k < kSums; ++k) out[k] = total[k].value();
    return out;
}

}  // namespace

double signedVolume(std::span<const Vec3> positions, std::span<const Triangle> triangles, int threads) {
    return signedVolume(positions, triangles, {}, {}, threads);
}

double signedVolume(std::span<const Vec3> positions_a, std::span<const Triangle> a, std::span<const Vec3> positions_b,
                    std::span<const Triangle> b, int threads) {
    // Triangle i of the joined list: a's, then b's.
    const size_t n = a.size() + b.size();
    auto corners = [&](size_t i) {
        const bool first = i < a.size();
        const std::span<const Vec3> p = first ? positions_a : positions_b;
        const Triangle& t = first ? a[i] : b[i - a.size()];
        return std::array<Vec3, 3>{p[t[0]], p[t[1]], p[t[2]]};
    };
    const std::optional<Vec3> reference = referencePoint(n, corners, threads);
    if (!reference) return 0;
    const Vec3 r = *reference;
    // integrateVolume's first sum, the same runs and blocks: the same number.
    const std::array<double, 1> sum = runSums<1>(n, threads, [&](size_t i, std::array<double, 1>& block) {
        const std::array<Vec3, 3> c = corners(i);
        const Vec3 u = c[0] - r, v = c[1] - r, w = c[2] - r;
        block[0] += dot(u, cross(v, w));
    });
    return sum[0] / 6;
}

VolumeIntegrals integrateVolume(std::span<const Vec3> positions, std::span<const Triangle> triangles, int threads) {
    auto corners = [&](size_t i) {
        const Triangle& t = triangles[i];
        return std::array<Vec3, 3>{positions[t[0]], positions[t[1]], positions[t[2]]};
    };
    const std::optional<Vec3> reference = referencePoint(triangles.size(), corners, threads);
    if (!reference) return {};
    const Vec3 r = *reference;

    // Twelve sums: 6 × volume, 6 × |volume|, 24 × first moments x y z, 120 ×
    // second moments xx yy zz xy xz yz, and 2 × the surface area (one pass
    // serves both). note: each sum's constant factor is divided out once at
    // the end, not from every term: one rounding instead of one per triangle.
    const std::array<double, 12> sum = runSums<12>(triangles.size(), threads, [&](size_t i, std::array<double, 12>& b) {
        const std::array<Vec3, 3> c = corners(i);
        const Vec3 u = c[0] - r, v = c[1] - r, w = c[2] - r;
        const double d = dot(u, cross(v, w));
        const Vec3 s = u + v + w;
        b[0] += d;
        b[1] += std::fabs(d);
        b[2] += d * s.x;
        b[3] += d * s.y;
        b[4] += d * s.z;
        b[5] += d * (u.x * u.x + v.x * v.x + w.x * w.x + s.x * s.x);
        b[6] += d * (u.y * u.y + v.y * v.y + w.y * w.y + s.y * s.y);
        b[7] += d * (u.z * u.z + v.z * v.z + w.z * w.z + s.z * s.z);
        b[8] += d * (u.x * u.y + v.x * v.y + w.x * w.y + s.x * s.y);
        b[9] += d * (u.x * u.z + v.x * v.z + w.x * w.z + s.x * s.z);
        b[10] += d * (u.y * u.z + v.y * v.z + w.y * w.z + s.y * s.z);
        b[11] += length(cross(v - u, w - u));
    });
    RawMoments moments;
    moments.reference = r;
    moments.volume = sum[0] / 6;
    moments.first = {sum[2] / 24, sum[3] / 24, sum[4] / 24};
    for (int k = 0; k < 6; ++k) moments.second[k] = sum[5 + k] / 120;
    VolumeIntegrals out = integralsFromMoments(moments);
    out.unsigned_sum = sum[1] / 6;
    out.area = sum[11] / 2;
    return out;
}

bool enclosesNoVolume(const VolumeIntegrals& integrals) {
    // note: each term carries a relative rounding error of a few ulps; a signed
    // sum below 64 ulps of the unsigned one is indistinguishable from zero.
    return !(std::fabs(integrals.volume) > 64 * std::numeric_limits<double>::epsilon() * integrals.unsigned_sum);
}

VolumeIntegrals reversed(const VolumeIntegrals& integrals) {
    VolumeIntegrals r = integrals;
    r.volume = -integrals.volume;
    for (auto& row : r.covariance.m)
        for (double& x : row) x = -x;
    return r;
}

VolumeIntegrals integralsFromMoments(const RawMoments& m) {
    VolumeIntegrals out;
    out.volume = m.volume;
    if (m.volume == 0) return out;
    const Vec3 d = m.first / m.volume;
    out.center_of_mass = m.reference + d;
    const double V = m.volume;
    const auto& c = m.second;
    out.covariance = Mat3{{{{c[0] - V * d.x * d.x, c[3] - V * d.x * d.y, c[4] - V * d.x * d.z},
                            {c[3] - V * d.x * d.y, c[1] - V * d.y * d.y, c[5] - V * d.y * d.z},
                            {c[4] - V * d.x * d.z, c[5] - V * d.y * d.z, c[2] - V * d.z * d.z}}}};
    return out;
}

Mat3 inertiaFromCovariance(const Mat3& c) {
    const double tr = c[0][0] + c[1][1] + c[2][2];
    Mat3 inertia;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inertia[i][j] = (i == j ? tr : 0.0) - c[i][j];
    return inertia;
}

Quat quaternionFromRotation(const Mat3& m) {
    // Shepperd: pivot on the largest of w², x², y², z² for stability.
    const double tr = m[0][0] + m[1][1] + m[2][2];
    Quat q;
    if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
        const double s = 2 * std::sqrt(1 + tr);
        q = {(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4};
    } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
        const double s = 2 * std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
        q = {s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s};
    } else if (m[1][1] >= m[2][2]) {
        const double s = 2 * std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
        q = {(m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s};
    } else {
        const double s = 2 * std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
        q = {(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s};
    }
    if (q.w < 0) q = {-q.x, -q.y, -q.z, -q.w};
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return {q.x / n, q.y / n, q.z / n, q.w / n};
}

PrincipalFrame principalFrame(const Mat3& inertia) {
    const SymmetricEigen e = symmetricEigen(inertia);
    return {e.values, e.vectors, quaternionFromRotation(e.vectors)};
}

MassProperties massProperties(const VolumeIntegrals& integrals, double area, double density) {
    MassProperties p;
    p.volume = integrals.volume;
    p.area = area;
    p.density = density;
    p.mass = density * integrals.volume;
    p.center_of_mass = integrals.center_of_mass;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.covariance[i][j] = density * integrals.covariance[i][j];
    p.inertia = inertiaFromCovariance(p.covariance);
    return p;
}

SolidMass solidMassProperties(std::span<const Vec3> positions, std::span<const Triangle> triangles, double density,
                              int threads) {
    VolumeIntegrals integrals = integrateVolume(positions, triangles, threads);
    if (enclosesNoVolume(integrals))
        throw Error(Errc::Geometry, "the surface encloses no volume (it is flat, or folds back onto itself); "
                                    "mass properties need a solid");
    SolidMass out;
    out.outward = integrals.volume > 0;
    if (!out.outward) integrals = reversed(integrals);
    out.properties = massProperties(integrals, integrals.area, density);
    return out;
}

MassProperties withDensity(const MassProperties& p, double density) {
    MassProperties r = p;
    const double k = p.density != 0 ? density / p.density : 0.0;
    r.density = density;
    r.mass = density * p.volume;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            r.covariance[i][j] *= k;
            r.inertia[i][j] *= k;
        }
    return r;
}

MassProperties combine(std::span<const MassProperties> parts) {
    MassProperties total;
    CompensatedSum mass, volume, area, moment[3];
    for (const MassProperties& p : parts) {
        mass.add(p.mass);
        volume.add(p.volume);
        area.add(p.area);
        for (int k = 0; k < 3; ++k) moment[k].add(p.mass * p.center_of_mass[k]);
    }
    total.mass = mass.value();
    total.volume = volume.value();
    total.area = area.value();
    total.density = total.volume != 0 ? total.mass / total.volume : 0;
    if (total.mass == 0) return total;
    total.center_of_mass = {moment[0].value() / total.mass, moment[1].value() / total.mass, moment[2].value() / total.mass};
    for (const MassProperties& p : parts) {
        const Vec3 d = p.center_of_mass - total.center_of_mass;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) total.covariance[i][j] += p.covariance[i][j] + p.mass * d[i] * d[j];
    }
    total.inertia = inertiaFromCovariance(total.covariance);
    return total;
}

}  // namespace solidkit
