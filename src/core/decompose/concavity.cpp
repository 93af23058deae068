#include "core/decompose/concavity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/base/hash.h"
#include "core/spatial/distance.h"

namespace solidkit {
namespace {

// A double in [0, 1) from the top 53 bits of a hash of (seed, i, stream).
double unitFromHash(uint64_t seed, uint64_t i, uint64_t stream) {
    return static_cast<double>(hashWords(seed, i, stream) >> 11) * 0x1p-53;
}

double triangleArea(Vec3 a, Vec3 b, Vec3 c) { return 0.5 * length(cross(b - a, c - a)); }

}  // namespace

size_t sampleCount(double area, const ConcavityOptions& options) {
    const double frame_area = area / (options.unit * options.unit);
    const double wanted = options.samples_per_area * frame_area;
    if (!(wanted > static_cast<double>(options.min_samples))) return options.min_samples;
    if (!(wanted < static_cast<double>(options.max_samples))) return options.max_samples;
    return static_cast<size_t>(wanted);
}

double surfaceArea(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
    double sum = 0;
    for (const Triangle& t : triangles) sum += triangleArea(positions[t[0]], positions[t[1]], positions[t[2]]);
    return sum;
}

std::vector<Vec3> sampleSurface(std::span<const Vec3> positions, std::span<const Triangle> triangles, size_t count,
                                uint64_t seed) {
    // The triangles by their corners' points, each from its least corner
    // (lexicographic), in lexicographic order of those three points.
    std::vector<std::array<Vec3, 3>> sorted;
    sorted.reserve(triangles.size());
    for (const Triangle& t : triangles) {
        const Vec3 a = positions[t[0]], b = positions[t[1]], c = positions[t[2]];
        if (lexLess(b, a) && !lexLess(c, b)) sorted.push_back({b, c, a});
        else if (lexLess(c, a) && lexLess(c, b)) sorted.push_back({c, a, b});
        else sorted.push_back({a, b, c});
    }
    std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) {
        for (int k = 0; k < 3; ++k) {
            if (lexLess(x[k], y[k])) return true;
            if (lexLess(y[k], x[k])) return false;
        }
        return false;
    });
    std::vector<double> cumulative;
    cumulative.reserve(sorted.size());
    double total = 0;
    for (const auto& t : sorted) {
        total += triangleArea(t[0], t[1], t[2]);
        cumulative.push_back(total);
    }
    std::vector<Vec3> out;
    if (!(total > 0) || count == 0) return out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        const double at = (static_cast<double>(i) + unitFromHash(seed, i, 0)) / static_cast<double>(count) * total;
        // The first triangle whose cumulative area passes `at` (a degenerate
        // one adds nothing and is never the first).
        size_t k = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
        k = std::min(k, sorted.size() - 1);
        // Uniform on the triangle: the square root folds (r1, r2) into it.
        const double r1 = std::sqrt(unitFromHash(seed, i, 1)), r2 = unitFromHash(seed, i, 2);
        const auto& [a, b, c] = sorted[k];
        out.push_back(a * (1 - r1) + b * (r1 * (1 - r2)) + c * (r1 * r2));
    }
    return out;
}

SurfaceDistance::SurfaceDistance(std::span<const Vec3> positions, std::span<const Triangle> triangles)
    : tree_(positions, triangles) {
    slots_.reserve(tree_.slotCount());
    for (uint32_t s = 0; s < tree_.slotCount(); ++s) {
        const Triangle& t = triangles[tree_.primitive(s)];
        slots_.push_back({positions[t[0]], positions[t[1]], positions[t[2]]});
    }
}

double SurfaceDistance::operator()(Vec3 q) const {
    const TriangleTree::Nearest n = tree_.nearest(q, std::numeric_limits<double>::infinity(), [&](uint32_t slot) {
        const Corners& c = slots_[slot];
        return pointTriangleDistanceSquared(q, c.a, c.b, c.c);
    });
    return std::sqrt(n.squared);
}

bool SurfaceDistance::within(Vec3 q, double r) const {
    return tree_.anyWithin(q, r * r, [&](uint32_t slot) {
        const Corners& c = slots_[slot];
        return pointTriangleDistanceSquared(q, c.a, c.b, c.c);
    });
}

std::vector<Vec3> hullSamples(const ConvexPolyhedron& hull, const ConcavityOptions& options) {
    const std::vector<Triangle> triangles = triangulateFaces(hull.boundary);
    const std::vector<Vec3>& points = hull.boundary.positions;
    return sampleSurface(points, triangles, sampleCount(surfaceArea(points, triangles), options), options.seed + 1);
}

double depthInside(const ConvexPolyhedron& c, Vec3 p) { return std::max(0.0, -maxPlaneDistance(c, p)); }

Concavity concavity(std::span<const Vec3> positions, std::span<const Triangle> triangles, double volume,
                    const ConvexPolyhedron& hull, const ConcavityOptions& options) {
    Concavity out;
    const double hull_volume = solidkit::volume(hull);
    out.volume_term = options.k * std::cbrt(3 * std::fabs(hull_volume - volume) / (4 * std::numbers::pi));

    // The two one-sided distances, each through a tree over the other
    // surface's triangles; a sample with a triangle within the largest
    // distance so far cannot raise it and needs no nearest (within()).
    const std::vector<Triangle> hull_triangles = triangulateFaces(hull.boundary);
    const std::vector<Vec3>& hull_points = hull.boundary.positions;
    auto farthest = [&](std::span<const Vec3> samples, const SurfaceDistance& to) {
        for (const Vec3& p : samples)
            if (!to.within(p, out.hausdorff)) out.hausdorff = std::max(out.hausdorff, to(p));
    };
    farthest(sampleSurface(positions, triangles, sampleCount(surfaceArea(positions, triangles), options), options.seed),
             SurfaceDistance(hull_points, hull_triangles));
    farthest(hullSamples(hull, options), SurfaceDistance(positions, triangles));
    return out;
}

}  // namespace solidkit
