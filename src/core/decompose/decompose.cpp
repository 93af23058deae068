// The decomposition (decompose.h): a queue of pieces split by planes, then a
// greedy merge of their hulls, then the per-hull budget.
#include "core/decompose/decompose.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/base/tolerance.h"
#include "core/convex/hull.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "core/mass/symmetric_eigen.h"
#include "core/mesh/topology.h"

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Candidate offsets per direction, evenly spaced inside the piece's extent.
constexpr int kOffsets = 15;
// Surface samples a cut candidate is scored on.
constexpr size_t kSearchSamples = 2000;
// A piece of at most this many vertices is scored with all of them as hull
// points; a larger one with its samples and its hull's corners.
constexpr size_t kAllVertices = 4000;
// Pockets (deepest samples, apart from each other) that get planes through them.
constexpr int kPockets = 3;
// Neighbours per hull that the merge considers beside those within the threshold.
constexpr size_t kMergeNeighbours = 8;

double volumeTerm(double hull_volume, double solid_volume, double k) {
    return k * std::cbrt(3 * std::fabs(hull_volume - solid_volume) / (4 * std::numbers::pi));
}

// A closed piece: positions and triangles only.
struct Piece {
    Mesh mesh;
    double volume = 0;
    size_t depth = 0;
};

Mesh compacted(const Mesh& m, std::span<const uint32_t> triangles) {
    Mesh out;
    std::vector<uint32_t> id(m.positions.size(), UINT32_MAX);
    for (uint32_t t : triangles) {
        Triangle tri;
        for (int k = 0; k < 3; ++k) {
            uint32_t& v = id[m.triangles[t][k]];
            if (v == UINT32_MAX) {
                v = static_cast<uint32_t>(out.positions.size());
                out.positions.push_back(m.positions[m.triangles[t][k]]);
            }
            tri[k] = v;
        }
        out.triangles.push_back(tri);
    }
    return out;
}

// Each connected part of a cut's side (vertices shared exactly).
std::vector<Mesh> components(const Mesh& side) {
    std::vector<Mesh> out;
    if (side.triangles.empty()) return out;
    const Components c = connectedComponents(side.triangles, weldPositions(side.positions, 0));
    std::vector<std::vector<uint32_t>> by(c.count);
    for (uint32_t t = 0; t < side.triangles.size(); ++t) by[c.triangle_component[t]].push_back(t);
    for (const std::vector<uint32_t>& ts : by) out.push_back(compacted(side, ts));
    return out;
}

// The signed volume of the part of the triangles below the unit plane, about
// a point on the plane (so the cap, in the plane, adds nothing).
double volumeBelow(std::span<const Vec3> p, std::span<const Triangle> triangles, std::span<const double> side, const Plane& plane) {
    const Vec3 o = plane.n * -plane.d;
    auto tet = [&](Vec3 a, Vec3 b, Vec3 c) { return dot(a - o, cross(b - o, c - o)); };
    double sum = 0;
    for (const Triangle& t : triangles) {
        const double s[3] = {side[t[0]], side[t[1]], side[t[2]]};
        if (s[0] <= 0 && s[1] <= 0 && s[2] <= 0) {
            sum += tet(p[t[0]], p[t[1]], p[t[2]]);
            continue;
        }
        if (s[0] >= 0 && s[1] >= 0 && s[2] >= 0) continue;
        // Clip the triangle to s <= 0 (Sutherland-Hodgman): at most four corners.
        Vec3 poly[4];
        int n = 0;
        for (int k = 0; k < 3; ++k) {
            const int l = (k + 1) % 3;
            const Vec3 a = p[t[k]], b = p[t[l]];
            if (s[k] <= 0) poly[n++] = a;
            if ((s[k] < 0 && s[l] > 0) || (s[k] > 0 && s[l] < 0)) poly[n++] = a + (b - a) * (s[k] / (s[k] - s[l]));
        }
        for (int k = 1; k + 1 < n; ++k) sum += tet(poly[0], poly[k], poly[k + 1]);
    }
    return sum / 6;
}

// A cut's score: a fast estimate of the concavity it leaves (per side, the
// deeper of the side's surface samples' distance to the side's hull boundary
// and the volume term, the side's hull made of its points: vertices or
// samples, and the section's points on crossing edges; the worse side's),
// and the two sides' hull volume beyond their own. Infinity for a plane that
// does not cut the piece into two sides with volume.
struct Score {
    double worst = kInf;
    double excess = kInf;
};

// Decision: estimates within 2% of each other are a tie, and the cut that
// leaves less hull volume beyond the pieces wins it. A hollow or bowl-shaped
// piece keeps its depth through the first cuts across it whichever they are
// (each half is still a bowl); the excess volume says which of them brings
// the next cut closer.
bool better(const Score& a, const Score& b) {
    if (a.worst == kInf || b.worst == kInf) return a.worst < b.worst;
    if (std::fabs(a.worst - b.worst) > 0.02 * std::max(a.worst, b.worst)) return a.worst < b.worst;
    return a.excess < b.excess;
}
class CutScorer {
public:
    CutScorer(const Piece& piece, const ConvexPolyhedron& hull, double k) : piece_(piece), k_(k) {
        const Mesh& m = piece.mesh;
        samples_ = sampleSurface(m.positions, m.triangles, kSearchSamples, 0x5eed);
        if (m.positions.size() <= kAllVertices) {
            hull_points_ = m.positions;
        } else {
            hull_points_ = samples_;
            hull_points_.insert(hull_points_.end(), hull.vertices().begin(), hull.vertices().end());
        }
        std::vector<std::pair<uint32_t, uint32_t>> edges;
        for (const Triangle& t : m.triangles)
            for (int i = 0; i < 3; ++i) {
                const uint32_t a = t[i], b = t[(i + 1) % 3];
                edges.push_back({std::min(a, b), std::max(a, b)});
            }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        edges_ = std::move(edges);
    }

    const std::vector<Vec3>& samples() const { return samples_; }

    Score operator()(const Plane& plane) const {
        const Mesh& m = piece_.mesh;
        std::vector<double> side(m.positions.size());
        for (size_t v = 0; v < side.size(); ++v) side[v] = dot(plane.n, m.positions[v]) + plane.d;
        const double below_volume = volumeBelow(m.positions, m.triangles, side, plane);
        const double above_volume = piece_.volume - below_volume;
        const double tiny = 1e-9 * piece_.volume;
        if (!(below_volume > tiny) || !(above_volume > tiny)) return {};

        std::vector<Vec3> points[2];
        for (const Vec3& x : hull_points_) {
            const double s = dot(plane.n, x) + plane.d;
            if (s <= 0) points[0].push_back(x);
            if (s >= 0) points[1].push_back(x);
        }
        for (const auto& [a, b] : edges_) {
            const double sa = side[a], sb = side[b];
            if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
                const Vec3 x = m.positions[a] + (m.positions[b] - m.positions[a]) * (sa / (sa - sb));
                points[0].push_back(x);
                points[1].push_back(x);
            }
        }
        Score score{0, 0};
        const double volumes[2] = {below_volume, above_volume};
        for (int s = 0; s < 2; ++s) {
            ConvexPolyhedron h;
            try {
                h = convexHull(points[s]).polyhedron;
            } catch (const Error&) {
                return {};  // a flat side
            }
            const double hull_volume = volume(h);
            score.excess += std::max(0.0, hull_volume - volumes[s]);
            double cost = volumeTerm(hull_volume, volumes[s], k_);
            const std::vector<Triangle> t = triangulateFaces(h.boundary);
            const SurfaceDistance to_hull(h.vertices(), t);
            for (const Vec3& x : samples_) {
                const double sx = dot(plane.n, x) + plane.d;
                if (((s == 0 && sx <= 0) || (s == 1 && sx >= 0)) && !to_hull.within(x, cost)) cost = std::max(cost, to_hull(x));
            }
            score.worst = std::max(score.worst, cost);
        }
        return score;
    }

private:
    const Piece& piece_;
    double k_;
    std::vector<Vec3> samples_;
    std::vector<Vec3> hull_points_;
    std::vector<std::pair<uint32_t, uint32_t>> edges_;
};

// The unit plane with normal n through the point at offset t along n.
Plane planeAt(Vec3 n, double t) { return {n, -t}; }

struct Scored {
    Plane plane;
    Score cost;
};

// Scores every candidate in parallel; the best (lowest cost, then lowest index).
Scored best(const CutScorer& score, const std::vector<Plane>& candidates, int threads) {
    std::vector<Score> cost(candidates.size());
    parallelChunks(candidates.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) cost[i] = score(candidates[i]);
    });
    Scored out;
    for (size_t i = 0; i < candidates.size(); ++i)
        if (better(cost[i], out.cost)) out = {candidates[i], cost[i]};
    return out;
}

// The extent of the points along n.
std::pair<double, double> extent(std::span<const Vec3> points, Vec3 n) {
    double lo = kInf, hi = -kInf;
    for (const Vec3& x : points) {
        const double t = dot(n, x);
        lo = std::min(lo, t), hi = std::max(hi, t);
    }
    return {lo, hi};
}

// Unit vector of n rotated by `angle` about the unit axis a (Rodrigues).
Vec3 rotated(Vec3 n, Vec3 a, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return normalized(n * c + cross(a, n) * s + a * (dot(a, n) * (1 - c)));
}

// The cut for a piece above the threshold (decompose.h, step 1); cost
// infinity when no plane cuts it into two sides with volume.
Scored chooseCut(const Piece& piece, const ConvexPolyhedron& hull, double k, int threads) {
    const Mesh& m = piece.mesh;
    const CutScorer score(piece, hull, k);
    // Directions: the axes, then the principal axes not within about 5° of one.
    std::vector<Vec3> directions{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    {
        Vec3 mean{};
        for (const Vec3& x : score.samples()) mean += x;
        mean = mean / static_cast<double>(std::max<size_t>(1, score.samples().size()));
        Mat3 cov;
        for (const Vec3& x : score.samples()) {
            const Vec3 d = x - mean;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) cov[i][j] += d[i] * d[j];
        }
        const SymmetricEigen e = symmetricEigen(cov);
        for (int c = 0; c < 3; ++c) {
            const Vec3 v = normalized(Vec3{e.vectors[0][c], e.vectors[1][c], e.vectors[2][c]});
            if (std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}) < 0.996) directions.push_back(v);
        }
    }
    std::vector<Plane> candidates;
    for (const Vec3& n : directions) {
        const auto [lo, hi] = extent(m.positions, n);
        for (int i = 1; i <= kOffsets; ++i) candidates.push_back(planeAt(n, lo + (hi - lo) * i / (kOffsets + 1)));
    }
    // Pockets: the samples deepest in the hull, each at least a sixth of the
    // piece's diagonal from the ones before; planes through each, normal to
    // the directions and to the cross products of its nearest hull face's
    // normal with the axes.
    {
        const std::vector<Vec3>& s = score.samples();
        std::vector<std::pair<double, uint32_t>> depth;
        for (uint32_t i = 0; i < s.size(); ++i) depth.push_back({-depthInside(hull, s[i]), i});
        std::sort(depth.begin(), depth.end());
        Aabb box;
        for (const Vec3& x : m.positions) box.grow(x);
        const double apart = box.diagonal() / 6;
        std::vector<Vec3> pockets;
        for (const auto& [d, i] : depth) {
            if (static_cast<int>(pockets.size()) == kPockets || !(-d > 0)) break;
            bool far = true;
            for (const Vec3& q : pockets) far = far && length(q - s[i]) > apart;
            if (far) pockets.push_back(s[i]);
        }
        for (const Vec3& q : pockets) {
            uint32_t face = 0;
            for (uint32_t f = 1; f < hull.planes.size(); ++f)
                if (hull.planes[f].signedDistance(q) > hull.planes[face].signedDistance(q)) face = f;
            std::vector<Vec3> normals = directions;
            for (const Vec3& axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
                const Vec3 c = cross(hull.planes[face].n, axis);
                if (length(c) > 0.1) normals.push_back(normalized(c));
            }
            for (const Vec3& n : normals) candidates.push_back(planeAt(n, dot(n, q)));
        }
    }
    Scored top = best(score, candidates, threads);
    if (top.cost.worst == kInf) return top;

    // Refinement: offsets around the best, twice, each round an eighth as wide;
    // then its normal tilted about two axes of its plane; then offsets again.
    auto refineOffset = [&](Scored s, double width) {
        for (int round = 0; round < 2; ++round, width /= 8) {
            std::vector<Plane> near;
            const double t = -s.plane.d;
            for (int i = -4; i <= 4; ++i)
                if (i != 0) near.push_back(planeAt(s.plane.n, t + width * i / 4));
            const Scored r = best(score, near, threads);
            if (better(r.cost, s.cost)) s = r;
        }
        return s;
    };
    const auto [lo, hi] = extent(m.positions, top.plane.n);
    const double spacing = (hi - lo) / (kOffsets + 1);
    top = refineOffset(top, spacing);
    {
        // Through the point of the plane nearest the piece's centre.
        Vec3 centre{};
        for (const Vec3& x : score.samples()) centre += x;
        centre = centre / static_cast<double>(score.samples().size());
        const Vec3 n = top.plane.n;
        const Vec3 anchor = centre - n * (dot(n, centre) + top.plane.d);
        const Vec3 helper = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        const Vec3 u = normalized(cross(n, helper)), v = cross(n, u);
        std::vector<Plane> tilted;
        for (double degrees : {12.0, 6.0, 3.0})
            for (const Vec3& axis : {u, v})
                for (double sign : {-1.0, 1.0}) {
                    const Vec3 t = rotated(n, axis, sign * degrees * std::numbers::pi / 180);
                    tilted.push_back(planeAt(t, dot(t, anchor)));
                }
        const Scored r = best(score, tilted, threads);
        if (better(r.cost, top.cost)) top = refineOffset(r, spacing / 4);
    }
    return top;
}

ConvexPolyhedron hullOf(std::span<const Vec3> points) { return convexHull(points).polyhedron; }

// Distance from p to the boundary of the convex c, inside or out.
double toBoundary(const ConvexPolyhedron& c, Vec3 p) {
    const double above = maxPlaneDistance(c, p);
    return above > 0 ? distanceToConvex(c, p) : -above;
}

// CoACD's cost of merging two hulls: the concavity of the merged hull against
// the two (their surfaces' samples to its boundary, its samples to theirs),
// with the volume term on V(a) + V(b) - V(merged).
double mergeCost(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const ConvexPolyhedron& merged,
                 const ConcavityOptions& options) {
    double cost = volumeTerm(volume(merged), volume(a) + volume(b), options.k);
    auto samplesOf = [&](const ConvexPolyhedron& c, uint64_t seed) {
        const std::vector<Triangle> t = triangulateFaces(c.boundary);
        return sampleSurface(c.vertices(), t, sampleCount(surfaceArea(c.vertices(), t), options), seed);
    };
    for (const ConvexPolyhedron* c : {&a, &b})
        for (const Vec3& x : samplesOf(*c, options.seed)) cost = std::max(cost, toBoundary(merged, x));
    for (const Vec3& x : samplesOf(merged, options.seed + 1)) cost = std::max(cost, std::min(toBoundary(a, x), toBoundary(b, x)));
    return cost;
}

double boxGap(const Aabb& a, const Aabb& b) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        const double g = std::max({0.0, a.lo[k] - b.hi[k], b.lo[k] - a.hi[k]});
        s += g * g;
    }
    return std::sqrt(s);
}

Aabb boxOf(const ConvexPolyhedron& c) {
    Aabb b;
    for (const Vec3& x : c.vertices()) b.grow(x);
    return b;
}

}  // namespace

double concavityUnit(const Aabb& box) {
    const Vec3 e = box.hi - box.lo;
    return std::max({e.x, e.y, e.z}) / 2;
}

HullPart hullPart(const Mesh& solid, const ConvexPolyhedron& hull, const ConcavityOptions& options) {
    // The hull's box first (six exact axis-aligned cuts that hold the hull,
    // so they change nothing of solid ∩ hull), each on what the one before
    // kept, then the hull's own planes on the small piece left.
    // note: the solid is cut whole, not a subset of its triangles near the
    // hull: a subset is open, and a plane that runs along its open boundary
    // far from the hull would take that boundary for the cut's.
    const Aabb hull_box = boxOf(hull);
    std::vector<Plane> planes;
    for (int k = 0; k < 3; ++k) {
        Vec3 n{};
        n[k] = 1;
        planes.push_back({n, -hull_box.hi[k]});
        n[k] = -1;
        planes.push_back({n, hull_box.lo[k]});
    }
    planes.insert(planes.end(), hull.planes.begin(), hull.planes.end());
    CutOptions cut;
    cut.snap_distance = absoluteTolerance(bounds(solid));
    cut.threads = 1;
    cut.removed_meshes = false;  // the part inside is all it needs
    HullPart out;
    out.part = cropByPlanes(solid, planes, cut).kept;
    out.volume = signedVolume(out.part.positions, out.part.triangles);
    if (!out.part.triangles.empty()) out.concavity = concavity(out.part.positions, out.part.triangles, out.volume, hull, options);
    return out;
}

Decomposition decompose(const Mesh& solid, const DecomposeOptions& options) {
    Decomposition out;
    const Aabb box = bounds(solid);
    out.unit = concavityUnit(box);
    out.input_volume = signedVolume(solid.positions, solid.triangles);
    if (!(out.input_volume > 0) || !(out.unit > 0))
        throw Error(Errc::Geometry, "the solid has no volume; give a closed mesh that faces outward");
    ConcavityOptions measure;
    measure.unit = out.unit;
    const double threshold = options.concavity * out.unit;
    const int threads = resolveThreads(options.threads);
    CutOptions cut;
    cut.snap_distance = absoluteTolerance(box);
    cut.threads = 1;

    // 1. Split.
    struct Final {
        ConvexPolyhedron hull;
        double volume;
    };
    std::vector<Final> finals;
    std::deque<Piece> queue;
    {
        Piece first;
        first.mesh.positions = solid.positions;
        first.mesh.triangles = solid.triangles;
        first.volume = out.input_volume;
        queue.push_back(std::move(first));
    }
    const double tiny = 1e-12 * out.input_volume;
    while (!queue.empty()) {
        Piece piece = std::move(queue.front());
        queue.pop_front();
        ConvexPolyhedron hull;
        try {
            hull = hullOf(piece.mesh.positions);
        } catch (const Error&) {
            continue;  // flat: no volume to cover
        }
        const Concavity c = concavity(piece.mesh.positions, piece.mesh.triangles, piece.volume, hull, measure);
        const bool done = c.value() <= threshold;
        if (!done && piece.depth < options.max_depth) {
            const Scored s = chooseCut(piece, hull, measure.k, threads);
            if (s.cost.worst < kInf) {
                const PlaneCut pc = cutByPlane(piece.mesh, s.plane, cut);
                std::vector<Mesh> parts = components(pc.below);
                for (Mesh& p : components(pc.above)) parts.push_back(std::move(p));
                if (parts.size() >= 2) {
                    ++out.splits;
                    for (Mesh& p : parts) {
                        const double v = signedVolume(p.positions, p.triangles);
                        if (!(v > tiny)) continue;
                        queue.push_back({std::move(p), v, piece.depth + 1});
                    }
                    continue;
                }
            }
        }
        if (!done) ++out.depth_limited;
        finals.push_back({std::move(hull), piece.volume});
    }

    // 2. Merge.
    struct Group {
        ConvexPolyhedron hull;
        Aabb box;
        std::vector<uint32_t> pieces;
        bool alive = true;
    };
    std::vector<Group> groups;
    for (uint32_t i = 0; i < finals.size(); ++i) {
        out.piece_volumes.push_back(finals[i].volume);
        groups.push_back({finals[i].hull, boxOf(finals[i].hull), {i}});
    }
    struct Pair {
        double cost;
        uint32_t a, b;
        ConvexPolyhedron merged;
    };
    // Candidate pairs of group g: those within the threshold of it, and its
    // nearest few by box gap.
    auto partners = [&](uint32_t g) {
        std::vector<std::pair<double, uint32_t>> near;
        for (uint32_t h = 0; h < groups.size(); ++h)
            if (h != g && groups[h].alive) near.push_back({boxGap(groups[g].box, groups[h].box), h});
        std::sort(near.begin(), near.end());
        std::vector<uint32_t> out_ids;
        for (size_t i = 0; i < near.size(); ++i)
            if (i < kMergeNeighbours || near[i].first <= threshold) out_ids.push_back(near[i].second);
        return out_ids;
    };
    std::map<std::pair<uint32_t, uint32_t>, double> costs;  // by (lower, higher) group id
    std::map<std::pair<uint32_t, uint32_t>, ConvexPolyhedron> merged_hulls;
    auto score = [&](const std::vector<std::pair<uint32_t, uint32_t>>& pairs) {
        std::vector<double> c(pairs.size());
        std::vector<ConvexPolyhedron> h(pairs.size());
        parallelChunks(pairs.size(), 1, threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                const Group &a = groups[pairs[i].first], &b = groups[pairs[i].second];
                std::vector<Vec3> points = a.hull.vertices();
                points.insert(points.end(), b.hull.vertices().begin(), b.hull.vertices().end());
                h[i] = hullOf(points);
                c[i] = mergeCost(a.hull, b.hull, h[i], measure);
            }
        });
        for (size_t i = 0; i < pairs.size(); ++i) {
            costs[pairs[i]] = c[i];
            merged_hulls[pairs[i]] = std::move(h[i]);
        }
    };
    {
        std::vector<std::pair<uint32_t, uint32_t>> pairs;
        for (uint32_t g = 0; g < groups.size(); ++g)
            for (uint32_t h : partners(g)) pairs.push_back({std::min(g, h), std::max(g, h)});
        std::sort(pairs.begin(), pairs.end());
        pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
        score(pairs);
    }
    size_t alive = groups.size();
    while (alive > 1) {
        auto it = std::min_element(costs.begin(), costs.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
        if (it == costs.end()) break;
        const auto [a, b] = it->first;
        const double cost = it->second;
        const bool forced = options.max_hulls != 0 && alive > options.max_hulls;
        if (cost > threshold && !forced) break;
        ConvexPolyhedron merged = std::move(merged_hulls[it->first]);
        merged_hulls.erase(it->first);
        costs.erase(it);
        if (!forced && hullPart(solid, merged, measure).concavity.value() > threshold) continue;  // the estimate was wrong: keep them apart
        Group g{std::move(merged), {}, groups[a].pieces};
        g.box = boxOf(g.hull);
        g.pieces.insert(g.pieces.end(), groups[b].pieces.begin(), groups[b].pieces.end());
        std::sort(g.pieces.begin(), g.pieces.end());
        groups[a].alive = groups[b].alive = false;
        for (auto c = costs.begin(); c != costs.end();) {
            if (c->first.first == a || c->first.second == a || c->first.first == b || c->first.second == b) {
                merged_hulls.erase(c->first);
                c = costs.erase(c);
            } else {
                ++c;
            }
        }
        const uint32_t id = static_cast<uint32_t>(groups.size());
        groups.push_back(std::move(g));
        --alive;
        ++out.merges;
        std::vector<std::pair<uint32_t, uint32_t>> pairs;
        for (uint32_t h : partners(id)) pairs.push_back({h, id});
        score(pairs);
    }

    // 3. Limit, and each hull's part and concavity.
    for (Group& g : groups) {
        if (!g.alive) continue;
        DecomposedHull h;
        h.hull = std::move(g.hull);
        h.pieces = std::move(g.pieces);
        out.hulls.push_back(std::move(h));
    }
    const HullBudget& budget = options.hull_budget;
    const bool limited = budget.max_vertices || budget.max_planes || budget.max_faces_per_vertex;
    // note: on this thread: the outer mode's exact plane predicates use a few
    // hundred KB of stack per call, more than a worker thread may have.
    if (limited) {
        for (DecomposedHull& h : out.hulls) {
            const SimplifiedHull s = simplifyHull(convexHull(h.hull.vertices()), SimplifyMode::Outer, budget);
            if (!s.unchanged) h.hull = s.polyhedron, h.simplified = true;
        }
    }
    parallelChunks(out.hulls.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            DecomposedHull& h = out.hulls[i];
            const HullPart part = hullPart(solid, h.hull, measure);
            h.concavity = part.concavity;
            h.part_volume = part.volume;
        }
    });
    return out;
}

}  // namespace solidkit
