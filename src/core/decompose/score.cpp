// Scoring a decomposition (score.h): per-hull fits by hullPart, the solid's
// surface samples against the hulls, the hulls' boundary samples against the
// solid, and pairwise intersections of hulls after a box sweep.
//
// Point queries against many hulls test each hull's bounding box first (a
// box that does not hold the point, within the tolerance, rules its hull
// out); the distance to the union visits hulls nearest box first and stops
// at the first box farther than the best distance found. Per point the
// search keeps the largest distance of its chunk so far as a bound: a point
// that is certainly nearer cannot raise the maximum and is not measured
// exactly, so the maximum is exact and the same on any thread count.
#include "core/decompose/score.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/base/error.h"
#include "core/base/summation.h"
#include "core/base/tolerance.h"
#include "core/base/parallel.h"
#include "core/convex/halfspace.h"
#include "core/convex/hull.h"
#include "core/decompose/decompose.h"
#include "core/query/winding.h"

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Points per parallel chunk (each chunk keeps its own running maximum).
constexpr size_t kChunk = 512;

Aabb boxOf(const ConvexPolyhedron& c) {
    Aabb b;
    for (const Vec3& x : c.vertices()) b.grow(x);
    return b;
}

// Distance from p to the box (0 inside it).
double boxDistance(const Aabb& b, Vec3 p) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        const double g = std::max({0.0, b.lo[k] - p[k], p[k] - b.hi[k]});
        s += g * g;
    }
    return std::sqrt(s);
}

bool boxesOverlap(const Aabb& a, const Aabb& b) {
    for (int k = 0; k < 3; ++k)
        if (!(a.lo[k] <= b.hi[k] && b.lo[k] <= a.hi[k])) return false;
    return true;
}

// The largest of per-chunk maxima, each from `value(i, bound)`, which returns
// the exact value of point i or any value at most `bound` when that is
// certain (so a chunk's maximum is exact).
template <class Value>
double chunkedMax(size_t n, int threads, const Value& value) {
    const size_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<double> worst(chunks, 0.0);
    parallelChunks(n, kChunk, threads, [&](size_t begin, size_t end) {
        double w = 0;
        for (size_t i = begin; i < end; ++i) w = std::max(w, value(i, w));
        worst[begin / kChunk] = w;
    });
    double out = 0;
    for (double w : worst) out = std::max(out, w);
    return out;
}

}  // namespace

PartHulls hullsOfParts(const Mesh& parts, double tolerance) {
    std::vector<std::vector<uint32_t>> members = trianglesByPart(parts);
    if (!parts.hasParts()) {
        members.assign(1, {});
        members[0].resize(parts.triangles.size());
        std::iota(members[0].begin(), members[0].end(), 0u);
    }
    PartHulls out;
    std::vector<uint32_t> seen(parts.positions.size(), UINT32_MAX);
    for (size_t p = 0; p < members.size(); ++p) {
        if (members[p].empty()) continue;
        std::vector<Vec3> points;
        for (uint32_t t : members[p])
            for (uint32_t v : parts.triangles[t])
                if (seen[v] != p) {
                    seen[v] = static_cast<uint32_t>(p);
                    points.push_back(parts.positions[v]);
                }
        const std::string name = p < parts.parts.size() && !parts.parts[p].name.empty() ? parts.parts[p].name : "part" + std::to_string(p);
        ConvexPolyhedron hull;
        try {
            hull = convexHull(points).polyhedron;
        } catch (const Error& e) {
            if (e.code() != Errc::Geometry) throw;
            out.flat.push_back(name);
            out.flat_points.push_back(std::move(points));
            out.flat_after.push_back(out.hulls.size());
            continue;
        }
        // Convex when each triangle lies in one of the hull's face planes
        // (its corners within the tolerance of it): a part that is its own
        // hull, triangulated any way. A vertex test would not do: the L
        // prism's inner corner is on its hull's top and bottom.
        bool convex = true;
        for (uint32_t t : members[p]) {
            bool on_face = false;
            for (const Plane& plane : hull.planes) {
                bool all = true;
                for (uint32_t v : parts.triangles[t]) all = all && std::fabs(plane.signedDistance(parts.positions[v])) <= tolerance;
                if (all) {
                    on_face = true;
                    break;
                }
            }
            if (!on_face) {
                convex = false;
                break;
            }
        }
        out.hulls.push_back(std::move(hull));
        out.names.push_back(name);
        out.part_vertices.push_back(points.size());
        out.convex.push_back(convex);
        out.nonconvex += !convex;
    }
    return out;
}

std::vector<HullFit> hullFits(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls, const ConcavityOptions& sampling,
                              int threads) {
    std::vector<HullFit> out(hulls.size());
    parallelChunks(hulls.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const HullPart part = hullPart(solid, hulls[i], sampling);
            out[i].volume = volume(hulls[i]);
            out[i].part_volume = part.volume;
            out[i].concavity = part.concavity;
        }
    });
    return out;
}

SurfaceCover surfaceCover(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls, double tolerance,
                          const ConcavityOptions& sampling, int threads) {
    SurfaceCover out;
    const std::vector<Vec3> samples = sampleSurface(solid.positions, solid.triangles,
                                                    sampleCount(surfaceArea(solid.positions, solid.triangles), sampling), kScoreSeed);
    out.samples = samples.size();
    if (samples.empty()) return out;
    if (hulls.empty()) {
        out.coverage = 0;
        out.max_distance = kInf;
        return out;
    }
    std::vector<Aabb> boxes;
    for (const ConvexPolyhedron& h : hulls) boxes.push_back(boxOf(h));
    std::vector<unsigned char> covered(samples.size(), 0);
    out.max_distance = chunkedMax(samples.size(), threads, [&](size_t i, double bound) {
        const Vec3 p = samples[i];
        // Covered, and then at distance 0: decision, a sample within the
        // tolerance of a hull is on it (the tolerance is the weld's, under
        // which two positions are one), so that a sample on a hull's face, a
        // rounding above it, counts as on it in both measures.
        for (size_t h = 0; h < hulls.size(); ++h) {
            if (!(boxDistance(boxes[h], p) <= tolerance)) continue;
            if (maxPlaneDistance(hulls[h], p) <= tolerance) {
                covered[i] = 1;
                return 0.0;
            }
        }
        double best = kInf;
        // The nearest hull, nearest box first; a box at the bound or farther
        // cannot bring the point above the chunk's maximum.
        std::vector<std::pair<double, size_t>> order;
        for (size_t h = 0; h < hulls.size(); ++h)
            if (const double b = boxDistance(boxes[h], p); b < best) order.push_back({b, h});
        std::sort(order.begin(), order.end());
        for (const auto& [box_distance, h] : order) {
            if (!(box_distance < best)) break;
            best = std::min(best, distanceToConvex(hulls[h], p));
            if (best <= bound) return best;  // certainly no higher than the chunk's maximum
        }
        return best;
    });
    for (unsigned char c : covered) out.covered += c;
    out.coverage = static_cast<double>(out.covered) / static_cast<double>(samples.size());
    return out;
}

double hullsToSolid(const Mesh& solid, const std::vector<ConvexPolyhedron>& hulls, const ConcavityOptions& sampling, int threads) {
    std::vector<Vec3> points;
    for (const ConvexPolyhedron& h : hulls) {
        points.insert(points.end(), h.vertices().begin(), h.vertices().end());
        const std::vector<Triangle> t = triangulateFaces(h.boundary);
        const std::vector<Vec3> s = sampleSurface(h.vertices(), t, sampleCount(surfaceArea(h.vertices(), t), sampling), kScoreSeed + 1);
        points.insert(points.end(), s.begin(), s.end());
    }
    if (points.empty()) return 0;
    const WindingNumber surface(solid.positions, solid.triangles);
    return chunkedMax(points.size(), threads, [&](size_t i, double bound) {
        const Vec3 q = points[i];
        const double near = surface.distance(q, bound);
        if (near <= bound) return near;
        if (surface.at(q) > 0.5) return 0.0;  // inside the solid
        return surface.distance(q);
    });
}

HullOverlap hullOverlap(const std::vector<ConvexPolyhedron>& hulls, int threads) {
    HullOverlap out;
    std::vector<Aabb> boxes;
    for (const ConvexPolyhedron& h : hulls) boxes.push_back(boxOf(h));
    // Sweep along x: hulls by the low end of their box, each paired with the
    // later ones that start before it ends.
    std::vector<size_t> by_x(hulls.size());
    std::iota(by_x.begin(), by_x.end(), size_t{0});
    std::sort(by_x.begin(), by_x.end(), [&](size_t a, size_t b) {
        return boxes[a].lo.x < boxes[b].lo.x || (boxes[a].lo.x == boxes[b].lo.x && a < b);
    });
    std::vector<std::pair<size_t, size_t>> pairs;
    for (size_t i = 0; i < by_x.size(); ++i)
        for (size_t j = i + 1; j < by_x.size() && boxes[by_x[j]].lo.x <= boxes[by_x[i]].hi.x; ++j)
            if (boxesOverlap(boxes[by_x[i]], boxes[by_x[j]]))
                pairs.push_back({std::min(by_x[i], by_x[j]), std::max(by_x[i], by_x[j])});
    std::sort(pairs.begin(), pairs.end());  // index order: the sum does not depend on the sweep
    out.box_pairs = pairs.size();
    if (pairs.empty()) return out;

    std::vector<double> hull_volumes(hulls.size());
    for (size_t i = 0; i < hulls.size(); ++i) hull_volumes[i] = volume(hulls[i]);
    // Each pair's intersection through the dual (intersectionVolume), not
    // by clipping a polytope of each hull's planes, which took minutes on
    // CoACD's hulls of the V-HACD set's drum (thousands of planes each).
    std::vector<double> volumes(pairs.size(), 0.0);
    parallelChunks(pairs.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) volumes[k] = intersectionVolume(hulls[pairs[k].first], hulls[pairs[k].second]);
    });
    // Decision: a pair whose intersection is at most 1e-9 of the smaller
    // hull's volume only touches (the hulls of a split meet on their cut
    // plane, and its corners, rounded on each side, leave a sliver a
    // rounding thick): it adds nothing, to the volume or the pairs.
    CompensatedSum sum;
    for (size_t k = 0; k < pairs.size(); ++k) {
        const double smaller = std::min(hull_volumes[pairs[k].first], hull_volumes[pairs[k].second]);
        if (!(volumes[k] > 1e-9 * smaller)) continue;
        sum.add(volumes[k]);
        ++out.pairs;
    }
    out.volume = sum.value();
    return out;
}

}  // namespace solidkit
