// The decomposition (decompose.h): a queue of pieces split by planes, then a
// greedy merge of their hulls, then the per-hull budget.
#include "core/decompose/decompose.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <tuple>
#include <utility>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/base/tolerance.h"
#include "core/base/union_find.h"
#include "core/convex/halfspace.h"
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
// Pairs whose merge cost (CoACD's, of the merged hull against the two) is
// within this many times the threshold are merged if the input's part inside
// the merged hull is within the threshold. Decision: CoACD merges on its cost
// alone, at the threshold; but its cost also counts where the two hulls stand
// out of the input, and misses either way (on the V-HACD set's chair it was
// 0.045 for a merge whose part's concavity is 0.014, and 0.003 for one of
// 0.016): the part's concavity is the measure the result is held to. Four
// times, measured on 11 meshes of the set (with the crop's caps kept lean):
// test2 43 hulls with twice, 35 with four times, 34 with eight; genus3 23,
// 21, 21; cup 36, 34; cow2 22, 21; the rest unchanged, in at most 1.3 times
// the time.
constexpr double kMergeVerified = 4;
// Rounds of the refinement (step 3): a hull whose part of the input is above
// the threshold is replaced by the hulls of that part split again. Decision:
// a piece is accepted on its own concavity, but its hull can hold more of the
// input than the piece (a neighbour from the same cut that reaches into it),
// and the measure on the part is what the result is held to (`score`'s).
constexpr int kRefineRounds = 3;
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
    bool force = false;  // cut even if within the threshold (a hull's part that is not: step 3)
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

// A cut: one plane, or two parallel ones (a slab). Every candidate is a
// normal n and one or two offsets t along it, the planes {x : n·x = t}.
// Decision: slabs because a cut frees a part only once it is cut all round:
// the four posts of a cage between its two ends, a table's top from its legs,
// take two parallel cuts, and the first of them alone leaves the rest as
// concave as before (a greedy search never takes it). A slab scores both cuts
// at once: a lookahead of one cut along the same normal, for the cost of one
// candidate.
struct Cut {
    Vec3 n;
    double t[2] = {0, 0};
    int planes = 1;
    Plane plane(int i) const { return {n, -t[i]}; }
};

// Sutherland-Hodgman: the part of the convex polygon p (n corners, at most 5)
// with s(x) = n·x - t <= 0 (`below`) or >= 0, into out; the new edge on the
// plane, from where the boundary leaves the kept side to where it comes back,
// into `rim` (rim_from == rim_to when there is none).
int clipPolygon(const Vec3* p, int count, Vec3 n, double t, bool below, Vec3* out, Vec3& rim_from, Vec3& rim_to) {
    int k = 0;
    bool left = false, back = false;
    for (int i = 0; i < count; ++i) {
        const Vec3 a = p[i], b = p[(i + 1) % count];
        double sa = dot(n, a) - t, sb = dot(n, b) - t;
        if (!below) sa = -sa, sb = -sb;
        if (sa <= 0) out[k++] = a;
        if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
            const Vec3 x = a + (b - a) * (sa / (sa - sb));
            out[k++] = x;
            if (sa < 0) rim_from = x, left = true;
            else rim_to = x, back = true;
        }
    }
    if (!(left && back)) rim_to = rim_from;
    return k;
}

// A cut's score, CoACD's search cost (its mcts.cpp scores planes by the
// volume term alone): the largest volume term k · R_v among the pieces the cut
// leaves, each connected part of each side taken apart as the split takes it
// (so a cut that frees a part, a handle, a leg, is seen to); and the pieces'
// hull volume beyond their own. Infinity for a cut that does not leave every
// side with volume.
// Decision: the volume term only, not the sampled Hausdorff term as well. The
// Hausdorff term of a side sampled before the cut misses the cap and the
// side's hull over a hole (a ring's hull spans its hole: the distance across
// is all of its concavity and no sample of the piece sees it); with it the
// V-HACD set's block took 114 hulls, with the volume term 58 (CoACD: 20).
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

// The corners of the convex hull of points on one plane, by their
// coordinates along u and w in it (Andrew's monotone chain, collinear points
// left out), appended to `out`. In floating point: it only thins the points
// whose 3D hull the cut's score takes, which is exact.
void appendPlanarHull(std::span<const Vec3> points, Vec3 u, Vec3 w, std::vector<Vec3>& out) {
    if (points.size() <= 3) {
        out.insert(out.end(), points.begin(), points.end());
        return;
    }
    struct P {
        double x, y;
        uint32_t i;
    };
    std::vector<P> p;
    p.reserve(points.size());
    for (uint32_t i = 0; i < points.size(); ++i) p.push_back({dot(points[i], u), dot(points[i], w), i});
    std::sort(p.begin(), p.end(), [](const P& a, const P& b) { return std::tie(a.x, a.y, a.i) < std::tie(b.x, b.y, b.i); });
    auto turn = [](const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
    std::vector<P> h(2 * p.size());
    size_t k = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
        while (k >= lower && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (size_t i = 0; i + 1 < k; ++i) out.push_back(points[h[i].i]);  // the last is the first again
}

// Samples of each side's hull that the Hausdorff estimate takes (CutScorer).
constexpr size_t kHullSearchSamples = 512;

// A segment of a part's cut boundary on one of the cut's planes, oriented as
// the boundary runs (from where the surface leaves the part's side of the
// plane to where it comes back), so that the segments of a cap wind around
// its inside.
struct Rim {
    uint32_t part;
    int plane;
    Vec3 from, to;
};

// What the rim segment adds to the winding number about the point (qu, qw)
// of its plane, in the plane's coordinates u, w: +1 or -1 where it crosses
// the ray from the point along +u, by its direction, else 0.
int rimCrossing(const Rim& x, double qu, double qw, Vec3 u, Vec3 w) {
    const double au = dot(x.from, u), aw = dot(x.from, w), bu = dot(x.to, u), bw = dot(x.to, w);
    const double side = (bu - au) * (qw - aw) - (qu - au) * (bw - aw);
    if (aw <= qw && qw < bw && side > 0) return 1;
    if (bw <= qw && qw < aw && side < 0) return -1;
    return 0;
}

// The winding number of the closed rims about q on their plane.
int winding(std::span<const Rim> rims, Vec3 q, Vec3 u, Vec3 w) {
    const double qu = dot(q, u), qw = dot(q, w);
    int n = 0;
    for (const Rim& x : rims) n += rimCrossing(x, qu, qw, u, w);
    return n;
}

double pointSegmentDistance(Vec3 q, Vec3 a, Vec3 b) {
    const Vec3 d = b - a;
    const double dd = dot(d, d);
    const double t = dd > 0 ? std::clamp(dot(q - a, d) / dd, 0.0, 1.0) : 0.0;
    return length(q - (a + d * t));
}

class CutScorer {
public:
    // `hausdorff`: score the sides by the Hausdorff estimate too (see
    // chooseCut), against the piece's surface.
    CutScorer(const Piece& piece, const ConvexPolyhedron& hull, double k, bool hausdorff) : piece_(piece), k_(k) {
        const Mesh& m = piece.mesh;
        if (hausdorff) surface_ = std::make_unique<SurfaceDistance>(m.positions, m.triangles);
        samples_ = sampleSurface(m.positions, m.triangles, kSearchSamples, 0x5eed);
        // The hull points: every vertex of a small piece; of a larger one, its
        // hull's corners and an even stride of the rest.
        const size_t n = m.positions.size();
        if (n <= kAllVertices) {
            for (uint32_t v = 0; v < n; ++v) hull_points_.push_back(v);
        } else {
            std::vector<Vec3> corners = hull.vertices();
            auto less = [](const Vec3& x, const Vec3& y) { return std::tie(x.x, x.y, x.z) < std::tie(y.x, y.y, y.z); };
            std::sort(corners.begin(), corners.end(), less);
            const size_t stride = (n + kAllVertices - 1) / kAllVertices;
            for (uint32_t v = 0; v < n; ++v)
                if (v % stride == 0 || std::binary_search(corners.begin(), corners.end(), m.positions[v], less))
                    hull_points_.push_back(v);
        }
        // note: a cut's pieces repeat the positions along their caps' rims;
        // the edges join the vertices at one position.
        representative_ = weldPositions(m.positions, 0).representative;
        for (const Triangle& t : m.triangles)
            for (int i = 0; i < 3; ++i) {
                const uint32_t a = representative_[t[i]], b = representative_[t[(i + 1) % 3]];
                edges_.push_back({std::min(a, b), std::max(a, b)});
            }
        std::sort(edges_.begin(), edges_.end());
        edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
        triangle_edges_.resize(m.triangles.size());
        for (size_t f = 0; f < m.triangles.size(); ++f)
            for (int i = 0; i < 3; ++i) {
                const uint32_t a = representative_[m.triangles[f][i]], b = representative_[m.triangles[f][(i + 1) % 3]];
                const std::pair<uint32_t, uint32_t> e{std::min(a, b), std::max(a, b)};
                triangle_edges_[f][i] = static_cast<uint32_t>(std::lower_bound(edges_.begin(), edges_.end(), e) - edges_.begin());
            }
    }

    const std::vector<Vec3>& samples() const { return samples_; }

    Score operator()(const Cut& cut) const {
        const Mesh& m = piece_.mesh;
        const uint32_t nv = static_cast<uint32_t>(m.positions.size());
        const uint32_t ne = static_cast<uint32_t>(edges_.size());
        const int planes = cut.planes, bands = planes + 1;
        std::vector<double> s(nv);
        for (uint32_t v = 0; v < nv; ++v) s[v] = dot(cut.n, m.positions[v]);
        // Band b lies between planes b - 1 and b (none below the first or
        // above the last); a point on a plane is in the bands on both sides.
        auto lower = [&](int b) { return b == 0 ? -kInf : cut.t[b - 1]; };
        auto upper = [&](int b) { return b == planes ? kInf : cut.t[b]; };
        auto in = [&](double x, int b) { return lower(b) <= x && x <= upper(b); };
        auto crosses = [&](uint32_t e, int j) {
            const double a = s[edges_[e].first], b = s[edges_[e].second], t = cut.t[j];
            return (a < t && t < b) || (b < t && t < a);
        };

        // The connected parts of each band: nodes are the vertices and the
        // points where edges cross the planes (node nv + e * planes + j), and a
        // triangle's part in a band joins the nodes at its corners. (So a band
        // whose parts hold no vertex, a post's long side across it, is seen.)
        // Two parts that meet only through a cap (the surfaces inside and
        // outside a hollow cut across) are joined below, by their rims.
        const uint32_t nodes = nv + ne * static_cast<uint32_t>(planes);
        auto crossing = [&](uint32_t e, int j) { return nv + e * static_cast<uint32_t>(planes) + static_cast<uint32_t>(j); };
        std::vector<UnionFind> parts(static_cast<size_t>(bands), UnionFind(nodes));
        std::vector<std::vector<uint32_t>> corner_nodes(static_cast<size_t>(bands));
        for (size_t f = 0; f < m.triangles.size(); ++f) {
            const Triangle& tri = m.triangles[f];
            for (int b = 0; b < bands; ++b) {
                uint32_t first = UINT32_MAX;
                auto join = [&](uint32_t node) {
                    if (first == UINT32_MAX) first = node;
                    else parts[static_cast<size_t>(b)].unite(first, node);
                };
                for (int i = 0; i < 3; ++i) {
                    const uint32_t v = representative_[tri[i]];
                    if (in(s[v], b)) join(v);
                    for (int j : {b - 1, b})
                        if (j >= 0 && j < planes && crosses(triangle_edges_[f][i], j)) join(crossing(triangle_edges_[f][i], j));
                }
            }
        }
        // Dense part ids per band, by node.
        std::vector<std::vector<uint32_t>> id(static_cast<size_t>(bands), std::vector<uint32_t>(nodes, UINT32_MAX));
        std::vector<uint32_t> count(static_cast<size_t>(bands), 0);
        auto partOf = [&](int b, uint32_t node) {
            std::vector<uint32_t>& ids = id[static_cast<size_t>(b)];
            const uint32_t root = parts[static_cast<size_t>(b)].find(node);
            if (ids[root] == UINT32_MAX) ids[root] = count[static_cast<size_t>(b)]++;
            return ids[root];
        };

        // Each part's volume: its triangles' parts as tetrahedra about a point
        // on the band's lower plane (the first plane for the lowest band), so
        // that cap adds nothing, and the upper cap of a slab's middle band as
        // its area (from its rim, Σ ½ (p × q) · n) times a third of the width;
        // and each part's rims (where the triangles' parts meet the planes).
        std::vector<std::vector<double>> volumes(static_cast<size_t>(bands));
        std::vector<double> total(static_cast<size_t>(bands), 0);
        std::vector<std::vector<Rim>> rims(static_cast<size_t>(bands));  // each part's cut boundary, per band
        for (size_t f = 0; f < m.triangles.size(); ++f) {
            const Triangle& tri = m.triangles[f];
            const Vec3 corners[3] = {m.positions[tri[0]], m.positions[tri[1]], m.positions[tri[2]]};
            const double lo = std::min({s[representative_[tri[0]]], s[representative_[tri[1]]], s[representative_[tri[2]]]});
            const double hi = std::max({s[representative_[tri[0]]], s[representative_[tri[1]]], s[representative_[tri[2]]]});
            for (int b = 0; b < bands; ++b) {
                if (hi < lower(b) || lo > upper(b)) continue;
                Vec3 poly[5], clipped[5], from{}, to{}, low_from{}, low_to{};
                int n = 3;
                std::copy(corners, corners + 3, poly);
                bool rim = false, low_rim = false;
                if (b < planes && hi > upper(b)) {
                    n = clipPolygon(poly, n, cut.n, upper(b), true, clipped, from, to);
                    std::copy(clipped, clipped + n, poly);
                    rim = !(from == to);
                }
                if (b > 0 && lo < lower(b)) {
                    n = clipPolygon(poly, n, cut.n, lower(b), false, clipped, low_from, low_to);
                    std::copy(clipped, clipped + n, poly);
                    low_rim = !(low_from == low_to);
                }
                if (n < 3) continue;
                const Vec3 o = cut.n * (b == 0 ? cut.t[0] : cut.t[b - 1]);
                double part = 0;
                for (int k = 1; k + 1 < n; ++k) part += dot(poly[0] - o, cross(poly[k] - o, poly[k + 1] - o)) / 6;
                if (rim && b > 0) part += (upper(b) - lower(b)) * -0.5 * dot(cross(from - o, to - o), cut.n) / 3;
                // The part's nodes are all in one part of the band: any of them names it.
                uint32_t node = UINT32_MAX;
                for (int i = 0; i < 3 && node == UINT32_MAX; ++i) {
                    const uint32_t v = representative_[tri[i]];
                    if (in(s[v], b)) node = v;
                    for (int j : {b - 1, b})
                        if (node == UINT32_MAX && j >= 0 && j < planes && crosses(triangle_edges_[f][i], j))
                            node = crossing(triangle_edges_[f][i], j);
                }
                if (node == UINT32_MAX) continue;
                const uint32_t c = partOf(b, node);
                if (volumes[static_cast<size_t>(b)].size() <= c) volumes[static_cast<size_t>(b)].resize(c + 1, 0);
                volumes[static_cast<size_t>(b)][c] += part;
                total[static_cast<size_t>(b)] += part;
                if (rim) rims[static_cast<size_t>(b)].push_back({c, b, from, to});
                if (low_rim) rims[static_cast<size_t>(b)].push_back({c, b - 1, low_from, low_to});
            }
        }
        const double tiny = 1e-9 * piece_.volume;
        for (int b = 0; b < bands; ++b)
            if (!(total[static_cast<size_t>(b)] > tiny)) return {};

        // A part of negative volume is the inside of a hollow (a tube's inner
        // wall, a cup's) whose cap joins it to the part around it: it joins
        // the innermost part whose rim on the same plane winds around its own.
        const Vec3 helper = std::fabs(cut.n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        const Vec3 u = normalized(cross(cut.n, helper)), w = cross(cut.n, u);
        std::vector<std::vector<uint32_t>> joined(static_cast<size_t>(bands));
        for (int b = 0; b < bands; ++b) {
            std::vector<double>& vols = volumes[static_cast<size_t>(b)];
            std::vector<uint32_t>& into = joined[static_cast<size_t>(b)];
            into.resize(vols.size());
            for (uint32_t c = 0; c < into.size(); ++c) into[c] = c;
            const std::vector<Rim>& r = rims[static_cast<size_t>(b)];
            for (uint32_t c = 0; c < vols.size(); ++c) {
                if (!(vols[c] < 0)) continue;
                const auto own = std::find_if(r.begin(), r.end(), [&](const Rim& x) { return x.part == c; });
                if (own == r.end()) continue;
                const Vec3 q = (own->from + own->to) * 0.5;
                const double qu = dot(q, u), qw = dot(q, w);
                // Winding of each other part's rim on that plane around q (crossings of the ray +u).
                std::vector<std::pair<int, double>> wind(vols.size(), {0, 0.0});  // winding, rim's area
                for (const Rim& x : r) {
                    if (x.part == c || x.plane != own->plane) continue;
                    const double au = dot(x.from, u), aw = dot(x.from, w), bu = dot(x.to, u), bw = dot(x.to, w);
                    wind[x.part].second += 0.5 * (au * bw - bu * aw);
                    wind[x.part].first += rimCrossing(x, qu, qw, u, w);
                }
                uint32_t best_part = UINT32_MAX;
                for (uint32_t k = 0; k < vols.size(); ++k)
                    if (wind[k].first != 0 && (best_part == UINT32_MAX || std::fabs(wind[k].second) < std::fabs(wind[best_part].second)))
                        best_part = k;
                if (best_part == UINT32_MAX) continue;
                into[c] = best_part;
            }
            // Follow chains (a hollow inside a hollow) to their end, then move the volumes.
            for (uint32_t c = 0; c < into.size(); ++c) {
                uint32_t r2 = c;
                for (size_t guard = 0; into[r2] != r2 && guard < into.size(); ++guard) r2 = into[r2];
                into[c] = r2;
            }
            for (uint32_t c = 0; c < vols.size(); ++c)
                if (into[c] != c) vols[into[c]] += vols[c], vols[c] = 0;
        }

        // Each part's hull points: its vertices among the hull points, and its
        // crossing points, of which only the corners of their hull in their
        // plane: the rest cannot be corners of the part's hull, and on a
        // rebuilt surface they are thousands, all but coplanar, each one a
        // run of exact predicates in the hull's construction.
        std::vector<std::vector<std::vector<Vec3>>> points(static_cast<size_t>(bands));
        std::vector<std::vector<std::array<std::vector<Vec3>, 2>>> rim_points(static_cast<size_t>(bands));  // by lower, upper plane
        auto partIndex = [&](int b, uint32_t node) {
            const uint32_t root = parts[static_cast<size_t>(b)].find(node);
            uint32_t c = id[static_cast<size_t>(b)][root];
            if (c != UINT32_MAX && c < joined[static_cast<size_t>(b)].size()) c = joined[static_cast<size_t>(b)][c];
            return c;  // UINT32_MAX: a part without volume
        };
        for (uint32_t v : hull_points_)
            for (int b = 0; b < bands; ++b)
                if (in(s[representative_[v]], b)) {
                    const uint32_t c = partIndex(b, representative_[v]);
                    if (c == UINT32_MAX) continue;
                    std::vector<std::vector<Vec3>>& p = points[static_cast<size_t>(b)];
                    if (p.size() <= c) p.resize(c + 1);
                    p[c].push_back(m.positions[v]);
                }
        for (uint32_t e = 0; e < ne; ++e)
            for (int j = 0; j < planes; ++j)
                if (crosses(e, j)) {
                    const auto [a, b] = edges_[e];
                    const double sa = s[a] - cut.t[j], sb = s[b] - cut.t[j];
                    const Vec3 x = m.positions[a] + (m.positions[b] - m.positions[a]) * (sa / (sa - sb));
                    for (int side = 0; side < 2; ++side) {  // plane j is band j's upper one and band j + 1's lower
                        const int band = j + side;
                        const uint32_t c = partIndex(band, crossing(e, j));
                        if (c == UINT32_MAX) continue;
                        auto& r = rim_points[static_cast<size_t>(band)];
                        if (r.size() <= c) r.resize(c + 1);
                        r[c][static_cast<size_t>(1 - side)].push_back(x);
                    }
                }
        for (int b = 0; b < bands; ++b)
            for (size_t c = 0; c < rim_points[static_cast<size_t>(b)].size(); ++c) {
                std::vector<std::vector<Vec3>>& p = points[static_cast<size_t>(b)];
                if (p.size() <= c) p.resize(c + 1);
                for (const std::vector<Vec3>& r : rim_points[static_cast<size_t>(b)][c]) appendPlanarHull(r, u, w, p[c]);
            }

        // Each part's rims (the joined ones' with the part they joined), for
        // the Hausdorff estimate.
        std::vector<std::vector<std::vector<Rim>>> part_rims(static_cast<size_t>(bands));
        if (surface_)
            for (int b = 0; b < bands; ++b) {
                std::vector<std::vector<Rim>>& by = part_rims[static_cast<size_t>(b)];
                by.resize(volumes[static_cast<size_t>(b)].size());
                for (const Rim& r : rims[static_cast<size_t>(b)]) by[joined[static_cast<size_t>(b)][r.part]].push_back(r);
            }
        Score score{0, 0};
        for (int b = 0; b < bands; ++b) {
            const std::vector<double>& vols = volumes[static_cast<size_t>(b)];
            const std::vector<std::vector<Vec3>>& p = points[static_cast<size_t>(b)];
            for (size_t c = 0; c < vols.size(); ++c) {
                if (!(vols[c] > tiny) || c >= p.size()) continue;  // a sliver: no volume to cover
                ConvexPolyhedron side_hull;
                try {
                    side_hull = convexHull(p[c]).polyhedron;
                } catch (const Error&) {
                    continue;  // flat: no volume to cover
                }
                const double hull_volume = volume(side_hull);
                score.excess += std::max(0.0, hull_volume - vols[c]);
                score.worst = std::max(score.worst, volumeTerm(hull_volume, vols[c], k_));
                if (surface_)
                    score.worst = std::max(score.worst, hullToSide(side_hull, b, cut, part_rims[static_cast<size_t>(b)][c], u, w, score.worst));
            }
        }
        return score;
    }

private:
    // The largest distance, if more than `floor`, from samples of the hull
    // of a part of band b to that part's boundary (else at most `floor`):
    // the hull->piece half of the Hausdorff term, the half that sees a
    // hull spanning a notch or a slot. The boundary is the piece's surface
    // inside the band and the part's caps (the regions its rims wind around
    // on the band's planes); the distance is the least of those to the
    // piece's whole surface and to each cap, which is the distance to the
    // boundary: the nearest point of the surface beyond a plane is farther
    // than the plane's cap or rim on the way to it.
    double hullToSide(const ConvexPolyhedron& side_hull, int band, const Cut& cut, std::span<const Rim> rims, Vec3 u,
                      Vec3 w, double floor) const {
        const std::vector<Triangle> t = triangulateFaces(side_hull.boundary);
        double worst = floor;
        for (const Vec3& x : sampleSurface(side_hull.boundary.positions, t, kHullSearchSamples, 0x5eed + 1)) {
            if (surface_->within(x, worst)) continue;
            double d = (*surface_)(x);
            const double s = dot(cut.n, x);
            for (int j : {band - 1, band}) {
                if (j < 0 || j >= cut.planes || !(std::fabs(s - cut.t[j]) < d)) continue;
                // Its cap: straight down where x is over it, else its rim.
                std::vector<Rim> cap;
                for (const Rim& r : rims)
                    if (r.plane == j) cap.push_back(r);
                if (winding(cap, x, u, w) != 0) {
                    d = std::fabs(s - cut.t[j]);
                    continue;
                }
                for (const Rim& r : cap) d = std::min(d, pointSegmentDistance(x, r.from, r.to));
            }
            worst = std::max(worst, d);
        }
        return worst;
    }

    const Piece& piece_;
    double k_;
    std::unique_ptr<SurfaceDistance> surface_;  // the piece's surface, when scoring by the Hausdorff estimate
    std::vector<Vec3> samples_;
    std::vector<uint32_t> hull_points_;     // vertices whose positions make the sides' hulls
    std::vector<uint32_t> representative_;  // of each vertex, the lowest at its position
    std::vector<std::pair<uint32_t, uint32_t>> edges_;  // between representatives, sorted
    std::vector<std::array<uint32_t, 3>> triangle_edges_;  // each triangle's edges (k: corner k to k + 1)
};

struct Scored {
    Cut cut;
    Score cost;
};

// Scores every candidate in parallel; the best (lowest cost, then lowest index).
Scored best(const CutScorer& score, const std::vector<Cut>& candidates, int threads) {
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

Cut planeAt(Vec3 n, double t) { return {n, {t, 0}, 1}; }

// The cut for a piece above the threshold (decompose.h, step 1); cost
// infinity when no plane cuts it into two sides with volume. `threshold`:
// the concavity to reach (mesh units).
// `hausdorff`: the piece's volume term is within the threshold and its
// Hausdorff term is not, so the cost is the larger of the two estimates for
// each side (CutScorer::hullToSide). Decision: a thin piece with a notch or a
// slot (the corpus's CAD couplingdown, cut into plates) has a volume term
// far below the threshold whichever cut it gets, and by that term alone the
// search cut it into ever thinner plates, each with the notch: 917 pieces
// at the depth limit, and no end in 300 s.
Scored chooseCut(const Piece& piece, const ConvexPolyhedron& hull, double k, double threshold, bool hausdorff, int threads) {
    const Mesh& m = piece.mesh;
    const CutScorer score(piece, hull, k, hausdorff);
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
    std::vector<Cut> candidates, slabs;
    for (const Vec3& n : directions) {
        // note: named, not a structured binding: clang before 16 cannot capture one.
        const std::pair<double, double> range = extent(m.positions, n);
        const double lo = range.first, hi = range.second;
        auto at = [&](int i) { return lo + (hi - lo) * i / (kOffsets + 1); };
        for (int i = 1; i <= kOffsets; ++i) candidates.push_back(planeAt(n, at(i)));
        // Slabs between every two of every other offset.
        for (int i = 2; i <= kOffsets; i += 2)
            for (int j = i + 2; j <= kOffsets; j += 2) slabs.push_back({n, {at(i), at(j)}, 2});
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

    // Refinement: the offset of each plane around the best, twice, each round
    // an eighth as wide; then a single plane's normal tilted about two axes of
    // its plane, then its offset again. A slab's planes stay parallel.
    auto refineOffset = [&](Scored s, double width) {
        for (int plane = 0; plane < s.cut.planes; ++plane)
            for (double w = width, round = 0; round < 2; ++round, w /= 8) {
                std::vector<Cut> near;
                for (int i = -4; i <= 4; ++i) {
                    if (i == 0) continue;
                    Cut c = s.cut;
                    c.t[plane] += w * i / 4;
                    if (c.planes == 1 || c.t[0] < c.t[1]) near.push_back(c);
                }
                const Scored r = best(score, near, threads);
                if (better(r.cost, s.cost)) s = r;
            }
        return s;
    };
    const auto [lo, hi] = extent(m.positions, top.cut.n);
    const double spacing = (hi - lo) / (kOffsets + 1);
    top = refineOffset(top, spacing);
    {
        // Through the point of the plane nearest the piece's centre.
        Vec3 centre{};
        for (const Vec3& x : score.samples()) centre += x;
        centre = centre / static_cast<double>(score.samples().size());
        const Vec3 n = top.cut.n;
        const Vec3 anchor = centre - n * (dot(n, centre) - top.cut.t[0]);
        const Vec3 helper = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        const Vec3 u = normalized(cross(n, helper)), v = cross(n, u);
        std::vector<Cut> tilted;
        for (double degrees : {12.0, 6.0, 3.0})
            for (const Vec3& axis : {u, v})
                for (double sign : {-1.0, 1.0}) {
                    const Vec3 t = rotated(n, axis, sign * degrees * std::numbers::pi / 180);
                    tilted.push_back(planeAt(t, dot(t, anchor)));
                }
        const Scored r = best(score, tilted, threads);
        if (better(r.cost, top.cost)) top = refineOffset(r, spacing / 4);
    }
    // A slab only where one plane is not enough by the estimate, and the slab
    // is better than it: otherwise a slab's three pieces always beat two.
    if (top.cost.worst > threshold && !slabs.empty()) {
        Scored slab = best(score, slabs, threads);
        if (better(slab.cost, top.cost)) {
            const auto [slo, shi] = extent(m.positions, slab.cut.n);
            slab = refineOffset(slab, (shi - slo) / (kOffsets + 1));
            if (better(slab.cost, top.cost)) top = slab;
        }
    }
    return top;
}

ConvexPolyhedron hullOf(std::span<const Vec3> points) { return convexHull(points).polyhedron; }

// A hull of the merge with what its cost asks of it again and again: its
// boundary's samples and a tree over its boundary.
struct MergeHull {
    ConvexPolyhedron hull;
    std::vector<Vec3> samples;
    std::shared_ptr<const SurfaceDistance> surface;
};
MergeHull mergeHull(ConvexPolyhedron hull, const ConcavityOptions& options) {
    MergeHull m;
    const std::vector<Triangle> t = triangulateFaces(hull.boundary);
    m.samples = sampleSurface(hull.vertices(), t, sampleCount(surfaceArea(hull.vertices(), t), options), options.seed);
    m.surface = std::make_shared<const SurfaceDistance>(hull.vertices(), t);
    m.hull = std::move(hull);
    return m;
}

// CoACD's cost of merging two hulls: the concavity of the merged hull against
// the two (their surfaces' samples to its boundary, its samples to theirs),
// with the volume term on V(a) + V(b) - V(merged). Once the cost is past
// `cutoff` it stops and returns what it has (more than `cutoff`, at most the
// cost): a pair past the threshold is not merged, whatever its cost.
// note: each sample asks only whether it raises the cost: a plane that one
// sample was found below (or above) is tried first for the next, its
// neighbour on the same surface, and mostly answers at once.
double mergeCost(const MergeHull& a, const MergeHull& b, const ConvexPolyhedron& merged, const ConcavityOptions& options,
                 double cutoff) {
    double cost = volumeTerm(volume(merged), volume(a.hull) + volume(b.hull), options.k);
    if (cost > cutoff) return cost;
    // The samples of the two hulls' union's boundary: a sample of one inside
    // or on the other (their shared cut face) is inside the union, and CoACD
    // leaves it out too (its overlap face). Each is inside the merged hull:
    // its distance to the boundary is its least depth below the planes.
    const double on = 1e-7 * options.unit;
    const MergeHull* pair[2] = {&a, &b};
    size_t outside_witness[2] = {0, 0}, depth_witness = 0;
    auto outside = [&](const ConvexPolyhedron& c, size_t& witness, Vec3 x) {  // maxPlaneDistance(c, x) > on
        if (c.planes[witness].signedDistance(x) > on) return true;
        for (size_t f = 0; f < c.planes.size(); ++f)
            if (c.planes[f].signedDistance(x) > on) return witness = f, true;
        return false;
    };
    for (int i = 0; i < 2; ++i)
        for (const Vec3& x : pair[i]->samples) {
            if (!outside(pair[1 - i]->hull, outside_witness[1 - i], x)) continue;
            // Its depth, -maxPlaneDistance(merged, x), where it is above the cost.
            if (-merged.planes[depth_witness].signedDistance(x) <= cost) continue;
            double depth = kInf;
            for (size_t f = 0; f < merged.planes.size() && depth > cost; ++f) {
                const double d = -merged.planes[f].signedDistance(x);
                if (d < depth) depth = d, depth_witness = f;
            }
            cost = std::max(cost, depth);
            if (cost > cutoff) return cost;
        }
    // The merged hull's samples to the union: the nearer hull's boundary
    // (none of them is inside either hull, whose insides are inside the
    // merged one's).
    for (const Vec3& x : hullSamples(merged, options)) {
        if (a.surface->within(x, std::max(cost, on)) || b.surface->within(x, std::max(cost, on))) continue;
        cost = std::max(cost, std::min((*a.surface)(x), (*b.surface)(x)));
        if (cost > cutoff) return cost;
    }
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
    std::vector<Plane> box_planes;
    for (int k = 0; k < 3; ++k) {
        Vec3 n{};
        n[k] = 1;
        box_planes.push_back({n, -hull_box.hi[k]});
        n[k] = -1;
        box_planes.push_back({n, hull_box.lo[k]});
    }
    // Then the hull's planes in one order whatever order the hull has them in
    // (sortByCoefficientHash): the part's triangulation, and so its samples,
    // depend on the order of the cuts, and the same hull read back from a
    // file (score) must measure as it did here. Decision: a hash, not the
    // coefficients' own order, which puts nearly parallel planes one after
    // the other: each then cuts slivers along the edges the one before cut,
    // and the caps fill with points a rounding error apart (on the V-HACD
    // set's cup the crops took 40 times as long, on Sketched-Brunnen they did
    // not end).
    std::vector<Plane> planes = box_planes;
    planes.insert(planes.end(), hull.planes.begin(), hull.planes.end());
    sortByCoefficientHash(std::span<Plane>(planes).subspan(box_planes.size()));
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

PartBound::PartBound(const Mesh& solid) : surface_(solid.positions, solid.triangles), tracer_(solid.positions, solid.triangles) {}

bool PartBound::exceeds(const ConvexPolyhedron& hull, double r, const ConcavityOptions& options) const {
    for (const Vec3& x : hullSamples(hull, options))
        if (!surface_.within(x, r) && !containsByRay(tracer_, x).inside) return true;
    return false;
}

Decomposition decompose(const Mesh& solid, const DecomposeOptions& options) {
    Decomposition out;
    const Aabb box = bounds(solid);
    out.unit = options.unit > 0 ? options.unit : concavityUnit(box);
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
    using Clock = std::chrono::steady_clock;
    auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    auto report = [&](DecomposeProgress::Stage stage, size_t done, size_t total) {
        if (options.progress) options.progress({stage, done, total});
    };
    const double tiny = 1e-12 * out.input_volume;
    // The pieces of `queue` split until each is within the threshold (or at
    // max_depth), their hulls into `finals`.
    auto split = [&](std::deque<Piece> queue, std::vector<Final>& finals, bool progress) {
        size_t settled = 0;
        while (!queue.empty()) {
            if (progress) report(DecomposeProgress::Stage::Split, settled, settled + queue.size());
            ++settled;
            Piece piece = std::move(queue.front());
            queue.pop_front();
            ConvexPolyhedron hull;
            try {
                hull = hullOf(piece.mesh.positions);
            } catch (const Error&) {
                continue;  // flat: no volume to cover
            }
            const Concavity c = concavity(piece.mesh.positions, piece.mesh.triangles, piece.volume, hull, measure);
            const bool done = c.value() <= threshold && !piece.force;
            if (!done && piece.depth < options.max_depth) {
                const bool by_hausdorff = c.volume_term <= threshold && c.hausdorff > threshold;
                const Scored s = chooseCut(piece, hull, measure.k, threshold, by_hausdorff, threads);
                if (s.cost.worst < kInf) {
                    // A slab: the first plane, then the second on what is above it.
                    PlaneCut first = cutByPlane(piece.mesh, s.cut.plane(0), cut);
                    std::vector<Mesh> parts = components(first.below);
                    Mesh rest = std::move(first.above);
                    if (s.cut.planes == 2) {
                        PlaneCut second = cutByPlane(rest, s.cut.plane(1), cut);
                        for (Mesh& p : components(second.below)) parts.push_back(std::move(p));
                        rest = std::move(second.above);
                    }
                    for (Mesh& p : components(rest)) parts.push_back(std::move(p));
                    if (parts.size() >= 2) {
                        out.splits += static_cast<size_t>(s.cut.planes);
                        for (Mesh& p : parts) {
                            const double v = signedVolume(p.positions, p.triangles);
                            if (!(v > tiny)) continue;
                            queue.push_back({std::move(p), v, piece.depth + 1});
                        }
                        continue;
                    }
                }
            }
            if (c.value() > threshold) ++out.depth_limited;
            finals.push_back({std::move(hull), piece.volume});
        }
    };
    std::vector<Final> finals;
    const Clock::time_point split_start = Clock::now();
    {
        Piece first;
        first.mesh.positions = solid.positions;
        first.mesh.triangles = solid.triangles;
        first.volume = out.input_volume;
        std::deque<Piece> queue;
        queue.push_back(std::move(first));
        split(std::move(queue), finals, true);
    }

    out.seconds.split = since(split_start);

    // 2. Merge.
    const Clock::time_point merge_start = Clock::now();
    struct Group {
        MergeHull m;
        Aabb box;
        std::vector<uint32_t> pieces;
        bool alive = true;
    };
    std::vector<Group> groups;
    for (uint32_t i = 0; i < finals.size(); ++i) {
        out.piece_volumes.push_back(finals[i].volume);
        Group& g = groups.emplace_back();  // not an aggregate initialiser: see the merge below
        g.box = boxOf(finals[i].hull);
        g.pieces = {i};
    }
    parallelChunks(groups.size(), 1, threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) groups[i].m = mergeHull(finals[i].hull, measure);
    });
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
    // Costs past those verified matter only for merging down to max_hulls.
    const double cutoff = options.max_hulls != 0 ? kInf : kMergeVerified * threshold;
    std::map<std::pair<uint32_t, uint32_t>, double> costs;  // by (lower, higher) group id
    std::map<std::pair<uint32_t, uint32_t>, ConvexPolyhedron> merged_hulls;
    auto score = [&](const std::vector<std::pair<uint32_t, uint32_t>>& pairs) {
        std::vector<double> c(pairs.size());
        std::vector<ConvexPolyhedron> h(pairs.size());
        parallelChunks(pairs.size(), 1, threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                const Group &a = groups[pairs[i].first], &b = groups[pairs[i].second];
                std::vector<Vec3> points = a.m.hull.vertices();
                points.insert(points.end(), b.m.hull.vertices().begin(), b.m.hull.vertices().end());
                h[i] = hullOf(points);
                c[i] = mergeCost(a.m, b.m, h[i], measure, cutoff);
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
    // A merged hull's concavity bounded from below without the cut of the
    // input by its planes (the dearest step: a large merged hull has
    // thousands): a bound above the threshold refuses exactly the merges the
    // part's measure would (PartBound).
    const PartBound bound(solid);
    // Whether a pair's merged hull keeps the part of the input inside it
    // within the threshold: a pure function of the two groups' hulls, so
    // the next few pairs by cost are checked at once, one per thread, and
    // the answers kept for when (and if) the loop comes to them.
    using Key = std::pair<uint32_t, uint32_t>;
    std::map<Key, bool> fits;
    auto check = [&](const Key& key) {
        const ConvexPolyhedron& merged = merged_hulls.at(key);
        // Refused on the cost's volume term alone: the part inside the
        // merged hull holds the two hulls' parts and, unless other pieces
        // reach into it, no more than their hulls, so its own volume term
        // is at least this.
        if (volumeTerm(volume(merged), volume(groups[key.first].m.hull) + volume(groups[key.second].m.hull), measure.k) > threshold)
            return false;
        if (bound.exceeds(merged, threshold, measure)) return false;
        return hullPart(solid, merged, measure).concavity.value() <= threshold;
    };
    auto checkNext = [&](const Key& first) {
        std::vector<std::pair<double, Key>> next;
        for (const auto& [key, cost] : costs)
            if (key != first && cost <= kMergeVerified * threshold && !fits.count(key)) next.push_back({cost, key});
        const size_t more = std::min(next.size(), static_cast<size_t>(threads) - 1);
        std::partial_sort(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(more), next.end());
        std::vector<Key> keys{first};
        for (size_t i = 0; i < more; ++i) keys.push_back(next[i].second);
        std::vector<uint8_t> answers(keys.size());
        parallelChunks(keys.size(), 1, threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) answers[i] = check(keys[i]);
        });
        for (size_t i = 0; i < keys.size(); ++i) fits[keys[i]] = answers[i] != 0;
    };
    size_t alive = groups.size();
    size_t tried = 0;
    while (alive > 1) {
        report(DecomposeProgress::Stage::Merge, tried, tried + costs.size());
        ++tried;
        auto it = std::min_element(costs.begin(), costs.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
        if (it == costs.end()) break;
        const Key key = it->first;
        const auto [a, b] = key;
        const double cost = it->second;
        const bool forced = options.max_hulls != 0 && alive > options.max_hulls;
        if (cost > kMergeVerified * threshold && !forced) break;
        if (!forced && !fits.count(key)) checkNext(key);
        const bool take = forced || fits.at(key);
        ConvexPolyhedron merged = std::move(merged_hulls[key]);
        merged_hulls.erase(key);
        costs.erase(it);
        if (!take) continue;  // the estimate was wrong: keep them apart
        // note: members assigned one by one, not in an aggregate initialiser
        // whose later member (the pieces' copy) could throw after the hull is
        // built: GCC 12.2 would destroy the hull twice (src/ops/hull.cpp).
        Group g;
        g.m = mergeHull(std::move(merged), measure);
        g.pieces = groups[a].pieces;
        g.box = boxOf(g.m.hull);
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

    out.seconds.merge = since(merge_start);

    // 3. Each hull's part of the input and its concavity; and where that is
    // above the threshold, the part split again and its pieces' hulls in the
    // hull's place (see kRefineRounds).
    const Clock::time_point finish_start = Clock::now();
    for (Group& g : groups) {
        if (!g.alive) continue;
        DecomposedHull h;
        h.hull = std::move(g.m.hull);
        h.pieces = std::move(g.pieces);
        out.hulls.push_back(std::move(h));
    }
    // Measures hulls [from, end) of out.hulls in rounds of a few per thread,
    // so that progress is reported from this thread between them; keeps the
    // parts above the threshold (by hull) in `over`.
    std::map<size_t, Mesh> over;
    auto measureHulls = [&](size_t from, bool keep_over) {
        const size_t round = 4 * static_cast<size_t>(threads);
        std::vector<HullPart> parts(out.hulls.size() - from);
        for (size_t first = from; first < out.hulls.size(); first += round) {
            report(DecomposeProgress::Stage::Finish, first, out.hulls.size());
            const size_t count = std::min(round, out.hulls.size() - first);
            parallelChunks(count, 1, threads, [&](size_t begin, size_t end) {
                for (size_t i = first + begin; i < first + end; ++i) {
                    DecomposedHull& h = out.hulls[i];
                    HullPart part = hullPart(solid, h.hull, measure);
                    h.concavity = part.concavity;
                    h.part_volume = part.volume;
                    if (keep_over && part.concavity.value() > threshold) parts[i - from] = std::move(part);
                }
            });
        }
        for (size_t i = 0; i < parts.size(); ++i)
            if (!parts[i].part.triangles.empty()) over.emplace(from + i, std::move(parts[i].part));
    };
    const bool refine = options.max_hulls == 0;  // asked for fewer hulls: those above it are expected
    measureHulls(0, refine);
    for (int r = 0; r < kRefineRounds && !over.empty(); ++r) {
        std::vector<DecomposedHull> kept;
        std::vector<Final> finals_again;
        for (size_t i = 0; i < out.hulls.size(); ++i) {
            const auto it = over.find(i);
            if (it == over.end()) {
                kept.push_back(std::move(out.hulls[i]));
                continue;
            }
            // The part's connected parts; a part of one is cut whatever its own concavity.
            std::deque<Piece> queue;
            std::vector<Mesh> parts = components(it->second);
            const bool force = parts.size() == 1;
            for (Mesh& p : parts) {
                const double v = signedVolume(p.positions, p.triangles);
                if (v > tiny) queue.push_back({std::move(p), v, 0, force});
            }
            split(std::move(queue), finals_again, false);
            ++out.refined;
        }
        over.clear();
        const size_t from = kept.size();
        out.hulls = std::move(kept);
        for (Final& f : finals_again) {
            DecomposedHull h;
            h.hull = std::move(f.hull);
            h.pieces = {static_cast<uint32_t>(out.piece_volumes.size())};
            out.piece_volumes.push_back(f.volume);
            out.hulls.push_back(std::move(h));
        }
        measureHulls(from, r + 1 < kRefineRounds);
    }

    // A hull inside another (its corners within the tolerance of the
    // other's planes) adds nothing: whatever it covers the other covers, and
    // the other's part of the input holds its part. The refinement's pieces
    // leave some (on the corpus's mengerSponge3, 37 of 1183 hulls). Each is
    // dropped, its pieces going to the first live hull that holds it.
    {
        const double tol = absoluteTolerance(box);
        std::vector<Aabb> boxes;
        for (const DecomposedHull& h : out.hulls) boxes.push_back(boxOf(h.hull));
        auto within = [&](const Aabb& a, const Aabb& b) {
            for (int k = 0; k < 3; ++k)
                if (a.lo[k] < b.lo[k] - tol || a.hi[k] > b.hi[k] + tol) return false;
            return true;
        };
        std::vector<uint8_t> dropped(out.hulls.size(), 0);
        for (size_t i = 0; i < out.hulls.size(); ++i)
            for (size_t j = 0; j < out.hulls.size(); ++j) {
                if (j == i || dropped[j] || !within(boxes[i], boxes[j])) continue;
                const std::vector<Vec3>& corners = out.hulls[i].hull.vertices();
                if (!std::all_of(corners.begin(), corners.end(), [&](Vec3 p) { return contains(out.hulls[j].hull, p, tol); }))
                    continue;
                dropped[i] = 1;
                std::vector<uint32_t>& into = out.hulls[j].pieces;
                into.insert(into.end(), out.hulls[i].pieces.begin(), out.hulls[i].pieces.end());
                std::sort(into.begin(), into.end());
                break;
            }
        std::vector<DecomposedHull> kept;
        for (size_t i = 0; i < out.hulls.size(); ++i)
            if (!dropped[i]) kept.push_back(std::move(out.hulls[i]));
        out.inside_others = out.hulls.size() - kept.size();
        out.hulls = std::move(kept);
    }

    // 4. Limit: each hull over the budget replaced by its outer hull within
    // it, and measured again.
    const HullBudget& budget = options.hull_budget;
    const bool limited = budget.max_vertices || budget.max_planes || budget.max_faces_per_vertex;
    // note: on this thread: the outer mode's exact plane predicates use a few
    // hundred KB of stack per call, more than a worker thread may have.
    if (limited) {
        bool any = false;
        for (DecomposedHull& h : out.hulls) {
            const SimplifiedHull s = simplifyHull(convexHull(h.hull.vertices()), SimplifyMode::Outer, budget);
            if (!s.unchanged) h.hull = s.polyhedron, h.simplified = true, any = true;
        }
        if (any) measureHulls(0, false);
    }
    report(DecomposeProgress::Stage::Finish, out.hulls.size(), out.hulls.size());
    out.seconds.finish = since(finish_start);
    return out;
}

}  // namespace solidkit
