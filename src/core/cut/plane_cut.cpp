// Cutting a mesh by a plane (plane_cut.h has the rules that make it robust).
//
// 1. Every vertex's side, exactly (planeSide), on all cores; then, with a snap
//    distance, vertices near the plane moved onto it, and points on it where
//    a side would pinch or touch itself pushed off it (one after the other).
// 2. Every triangle, in order: wholly on one side (corners on the plane count
//    for either side), lying in the plane (its exact orientation picks the
//    side), or split. A split triangle has one corner on each side and one on
//    the plane (two triangles), or one corner alone on its side (a triangle
//    there and a quad, cut along its shorter diagonal, on the other). The cut
//    vertex of an edge is made once, from its lower-numbered end, and shared.
// 3. The cap: the cut boundary is the algebraic boundary of the below side,
//    its directed edges in the plane with opposite pairs cancelled; reversed,
//    those edges are loops around the cap, counter-clockwise seen from +n for
//    outer boundaries. They are chained into loops (at a corner with several
//    ways on, the first one clockwise from the way in, which keeps loops that
//    touch at a corner apart), projected on the plane of the two axes most
//    orthogonal to n (exact: coordinates dropped, one negated), and
//    triangulated together (triangulateLoops).
// 4. Each side is compacted: its vertices in input order, then its cut
//    vertices in the order they were made, then its cap vertices.
#include "core/cut/plane_cut.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

#include "core/base/error.h"
#include "core/base/hash.h"
#include "core/base/parallel.h"
#include "core/base/summation.h"
#include "core/exact/predicates.h"
#include "core/mass/mass.h"
#include "core/mesh/triangulate.h"

namespace solidkit {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// A vertex made where an edge crosses the plane: a + t (b - a), a < b.
struct CutVertex {
    uint32_t a, b;
    double t;
};

// A triangle of one side, over global vertex ids (input vertices, then cut
// vertices from `positions.size()` on), with the input triangle it came from.
struct SideTriangle {
    Triangle v;
    uint32_t source;
};

// The plane's projection: 2D coordinates, counter-clockwise seen from +n.
struct Projection {
    int u = 0, v = 1;
    bool flip = false;  // negate v

    explicit Projection(Vec3 n) {
        const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
        const int k = (az >= ax && az >= ay) ? 2 : (ax >= ay ? 0 : 1);
        u = (k + 1) % 3;
        v = (k + 2) % 3;
        flip = n[k] < 0;
    }
    Point2 operator()(Vec3 p) const { return {p[u], flip ? -p[v] : p[v]}; }
};

// Orientation of a triangle lying in the plane, seen from +n: +1 when its
// normal points along +n. Exact: the corners are exactly on the plane, so
// the projection's orientation is the normal's.
int inPlaneOrientation(const Projection& proj, Vec3 a, Vec3 b, Vec3 c) {
    const Point2 pa = proj(a), pb = proj(b), pc = proj(c);
    return orient2d(pa.x, pa.y, pb.x, pb.y, pc.x, pc.y);
}

// A vertex against the plane: its exact side, and whether it is off the
// plane but nearer than `snap` (in units of n·x + d), which moves it onto it.
// One definition for the cut and for cropByPlanes' routing, which must agree.
struct VertexSide {
    int side;
    bool near;
};
VertexSide vertexSide(const Plane& plane, Vec3 x, double snap) {
    const int side = planeSide(plane, x);
    if (side == 0 || !(snap > 0)) return {side, false};
    // Far off (the common case) without the accurate value: the plain one,
    // off by at most `bound` (planeSide's filter bound, doubled), clears the
    // snap distance with room for the accurate one's own rounding.
    const double px = plane.n.x * x.x, py = plane.n.y * x.y, pz = plane.n.z * x.z;
    const double value = px + py + pz + plane.d;
    const double bound = 0x1p-50 * (std::fabs(px) + std::fabs(py) + std::fabs(pz) + std::fabs(plane.d));
    if (std::fabs(value) - bound > snap * (1 + 0x1p-50)) return {side, false};
    return {side, std::fabs(planeValue(plane, x)) < snap};
}

// Directed edges tallied so that opposite directions cancel: a surface's
// algebraic boundary (the cap's loops, a cap's own boundary).
class EdgeTally {
public:
    void add(uint32_t a, uint32_t b) { edges_.emplace_back(a < b ? (uint64_t{a} << 32 | b) : (uint64_t{b} << 32 | a), a < b ? 1 : -1); }
    // The edges left, each as often as its net count and in its net
    // direction, in order of their (lower, higher) ids.
    std::vector<std::array<uint32_t, 2>> net() {
        std::sort(edges_.begin(), edges_.end());
        std::vector<std::array<uint32_t, 2>> out;
        for (size_t i = 0; i < edges_.size();) {
            size_t j = i;
            int count = 0;
            while (j < edges_.size() && edges_[j].first == edges_[i].first) count += edges_[j++].second;
            const uint32_t lo = static_cast<uint32_t>(edges_[i].first >> 32), hi = static_cast<uint32_t>(edges_[i].first);
            for (int c = 0; c < std::abs(count); ++c) out.push_back(count > 0 ? std::array{lo, hi} : std::array{hi, lo});
            i = j;
        }
        return out;
    }

private:
    std::vector<std::pair<uint64_t, int>> edges_;  // (lower << 32 | higher, +1 for lower -> higher)
};

// Turning clockwise from the direction v -> back (where the loop came
// from), is v -> a met before v -> b? Exact (orient2d, and signs of
// coordinate differences for collinear directions); the way straight back
// comes last.
bool clockwiseBefore(Point2 v, Point2 back, Point2 a, Point2 b) {
    auto sgn = [](double x) { return (x > 0) - (x < 0); };  // exact for a difference of doubles
    auto rank = [&](Point2 w) {  // 0: (0, π) clockwise, 1: π, 2: (π, 2π), 3: 2π (straight back)
        const int o = orient2d(v.x, v.y, back.x, back.y, w.x, w.y);
        if (o < 0) return 0;
        if (o > 0) return 2;
        const bool same = sgn(back.x - v.x) == sgn(w.x - v.x) && sgn(back.y - v.y) == sgn(w.y - v.y);
        return same ? 3 : 1;
    };
    const int ra = rank(a), rb = rank(b);
    if (ra != rb) return ra < rb;
    if (ra == 1 || ra == 3) return false;
    return orient2d(v.x, v.y, a.x, a.y, b.x, b.y) < 0;  // b clockwise from a: a first
}

// Chains directed edges (each used once) into closed loops.
std::vector<std::vector<uint32_t>> chainLoops(const std::vector<Point2>& pts, const std::vector<std::array<uint32_t, 2>>& e) {
    const size_t nv = pts.size();
    std::vector<uint32_t> start(nv + 1, 0), out(e.size());
    for (const auto& ed : e) ++start[ed[0] + 1];
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    {
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t i = 0; i < e.size(); ++i) out[fill[e[i][0]]++] = i;
    }
    std::vector<char> used(e.size(), 0);
    std::vector<std::vector<uint32_t>> loops;
    for (uint32_t first = 0; first < e.size(); ++first) {
        if (used[first]) continue;
        std::vector<uint32_t> loop;
        uint32_t cur = first;
        used[cur] = 1;
        const uint32_t origin = e[first][0];
        loop.push_back(origin);
        while (true) {
            const uint32_t from = e[cur][0], v = e[cur][1];
            if (v == origin) break;
            loop.push_back(v);
            uint32_t next = kNone;
            for (uint32_t k = start[v]; k < start[v + 1]; ++k) {
                const uint32_t cand = out[k];
                if (used[cand]) continue;
                if (next == kNone || clockwiseBefore(pts[v], pts[from], pts[e[cand][1]], pts[e[next][1]])) next = cand;
            }
            if (next == kNone) break;  // an open chain (the input is open): ends here
            used[next] = 1;
            cur = next;
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

class Cutter {
public:
    Cutter(const Mesh& mesh, const Plane& plane, const CutOptions& options)
        : m_(mesh), plane_(plane), options_(options), proj_(plane.n), n_(static_cast<uint32_t>(mesh.positions.size())) {}

    PlaneCut run() {
        classifyVertices();
        splitTriangles();
        PlaneCut result;
        result.vertices_on_plane = static_cast<size_t>(std::count(side_.begin(), side_.end(), int8_t{0}));
        result.vertices_snapped = snapped_.size();
        result.moved.assign(snapped_.begin(), snapped_.end());
        std::sort(result.moved.begin(), result.moved.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        result.edges_cut = cuts_.size();
        std::vector<Triangle> cap;
        if (options_.caps) cap = makeCap(result.cap);
        // The two sides read the cut and write nothing shared: built at once
        // on two threads where there are two.
        setFrame();
        parallelChunks(2, 1, options_.threads, [&](size_t side, size_t) {
            if (side == 0)
                result.below = buildSide(below_, cap, +1, result.below_origin, result.below_source);
            else
                result.above = buildSide(above_, cap, -1, result.above_origin, result.above_source);
        });
        return result;
    }

private:
    void classifyVertices() {
        side_.resize(n_);
        axisPlane();
        const double norm = length(plane_.n);
        const double snap = options_.snap_distance * norm;  // in units of n·x + d
        std::vector<char> near(n_, 0);
        parallelChunks(n_, 1 << 15, options_.threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                const VertexSide v = vertexSide(plane_, m_.positions[i], snap);
                side_[i] = static_cast<int8_t>(v.side);
                near[i] = v.near;
            }
        });
        // Vertices nearer than the snap distance: moved onto the plane; then
        // those where a side would pinch or touch itself are pushed off it.
        const Vec3 unit = plane_.n / norm;
        std::vector<int8_t> own(snap > 0 ? n_ : 0, 0);  // the side a vertex moved onto the plane came from
        for (uint32_t i = 0; i < n_; ++i) {
            if (!near[i]) continue;
            const Vec3 q = m_.positions[i];
            Vec3 p = q - unit * (planeValue(plane_, q) / norm);
            if (axis_ >= 0) p[axis_] = axis_value_;
            if (options_.float32_positions) p = roundedToFloat32(p);
            own[i] = side_[i];
            side_[i] = 0;
            snapped_.emplace(i, p);
        }
        if (snap > 0) unpinch(own);
    }

    // Points on the plane (exactly, or moved onto it) where a side would pinch
    // or touch itself, pushed off it to four snap distances (the rule:
    // CutOptions::snap_distance in plane_cut.h). A point is judged and moved
    // with all the ids that repeat it (seams), so that the surface stays
    // closed. One after the other, in the order of their first ids: a point
    // pushed off changes what its neighbours on the plane see, and those are
    // judged again.
    void unpinch(const std::vector<int8_t>& own) {
        if (std::find(side_.begin(), side_.end(), int8_t{0}) == side_.end()) return;
        std::unordered_map<PositionKey, uint32_t, PositionHash> point_of;
        std::vector<uint32_t> on, id_start, ids;  // the on-plane ids, and the ids of each point (CSR)
        for (uint32_t i = 0; i < n_; ++i)
            if (side_[i] == 0) on.push_back(i);
        for (const uint32_t i : on) {
            const auto [it, fresh] = point_of.try_emplace(PositionKey{input(i)}, static_cast<uint32_t>(point_of.size()));
            point_.emplace(i, it->second);
        }
        id_start.assign(point_of.size() + 1, 0);
        for (const uint32_t i : on) ++id_start[point_.at(i) + 1];
        for (size_t g = 0; g + 1 < id_start.size(); ++g) id_start[g + 1] += id_start[g];
        ids.resize(on.size());
        {
            std::vector<uint32_t> fill(id_start.begin(), id_start.end() - 1);
            for (const uint32_t i : on) ids[fill[point_.at(i)]++] = i;
        }
        const uint32_t points = static_cast<uint32_t>(id_start.size() - 1);
        // The triangle corners at each point (CSR): triangle * 3 + corner, in
        // one pass over the triangles (the sides are the smaller table).
        std::vector<uint32_t> at;  // the corners on the plane
        for (uint32_t t = 0; t < m_.triangles.size(); ++t)
            for (uint32_t k = 0; k < 3; ++k)
                if (side_[m_.triangles[t][k]] == 0) at.push_back(3 * t + k);
        auto pointAt = [&](uint32_t corner) { return point_.at(m_.triangles[corner / 3][corner % 3]); };
        corner_start_.assign(points + 1, 0);
        for (const uint32_t c : at) ++corner_start_[pointAt(c) + 1];
        for (uint32_t g = 0; g < points; ++g) corner_start_[g + 1] += corner_start_[g];
        corners_.resize(at.size());
        {
            std::vector<uint32_t> fill(corner_start_.begin(), corner_start_.end() - 1);
            for (const uint32_t c : at) corners_[fill[pointAt(c)]++] = c;
        }

        const double norm = length(plane_.n);
        const Vec3 unit = plane_.n / norm;
        std::vector<uint32_t> queue(points);
        std::vector<char> queued(points, 1);
        for (uint32_t g = 0; g < points; ++g) queue[g] = g;
        for (size_t head = 0; head < queue.size(); ++head) {
            const uint32_t g = queue[head];
            queued[g] = 0;
            const uint32_t first = ids[id_start[g]];
            if (side_[first] != 0) continue;
            const int to = pinchSide(g, own[first]);
            if (to == 0) continue;
            const Vec3 q = m_.positions[first];
            Vec3 p = q + unit * (to * 4 * options_.snap_distance - planeValue(plane_, q) / norm);
            if (options_.float32_positions) p = roundedToFloat32(p);
            if (planeSide(plane_, p) != to) continue;  // rounding undid the push: left on the plane
            for (uint32_t j = id_start[g]; j < id_start[g + 1]; ++j) {
                side_[ids[j]] = static_cast<int8_t>(to);
                snapped_[ids[j]] = p;
            }
            for (uint32_t c = corner_start_[g]; c < corner_start_[g + 1]; ++c) {
                const Triangle& t = m_.triangles[corners_[c] / 3];
                for (const uint32_t w : t) {
                    const uint32_t h = pointOf(w);
                    if (h != kNone && h != g && !queued[h] && side_[w] == 0) queued[h] = 1, queue.push_back(h);
                }
            }
        }
    }

    // Where to push on-plane point `g` (`own`: the side it was moved onto the
    // plane from, 0 if it was on it): 0 to leave it, else -1 or +1. Around the
    // point, each triangle is below, above, in the plane (on the side its
    // orientation gives it), or split through the point (a cap edge from the
    // point to the cut). Pushed off:
    // - where the section passes through it more than once (more than two
    //   cap edges there: the edges to the cuts, and those to on-plane
    //   neighbours with a below triangle on one side only; a saddle, or loops
    //   that touch): to its own side, or, on the plane exactly, the side of
    //   most of its neighbours (fewer new cut vertices; below on a tie);
    // - where an edge to an on-plane neighbour has both triangles on one side
    //   and the solid on its reflex side (a valley along the plane: the other
    //   side's cap covers the edge, and the two faces touch that cap along it),
    //   or where all its triangles are on one side with no edge in the plane
    //   and the solid around them (the bottom of a pit touching the other
    //   side's cap): to that side, which cuts none of its triangles.
    int pinchSide(uint32_t g, int own) {
        if (corner_start_[g] == corner_start_[g + 1]) return 0;  // in no triangle
        edges_.clear();
        int cuts = 0, below = 0, above = 0, sides = 0;  // sides: 1 below, 2 above
        bool flat_any = false;
        double link = 0;  // the signed area of its link projected from the point onto a parallel plane
        const Vec3 v = input(m_.triangles[corners_[corner_start_[g]] / 3][corners_[corner_start_[g]] % 3]);
        for (uint32_t c = corner_start_[g]; c < corner_start_[g + 1]; ++c) {
            const Triangle& tri = m_.triangles[corners_[c] / 3];
            const uint32_t k = corners_[c] % 3;
            const uint32_t a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
            if (pointOf(a) == g || pointOf(b) == g) continue;  // a degenerate triangle
            const int sa = side_[a], sb = side_[b];
            below += (sa < 0) + (sb < 0);
            above += (sa > 0) + (sb > 0);
            if (sa * sb < 0) {
                ++cuts;
                continue;
            }
            const bool flat = sa == 0 && sb == 0;
            const int side = flat ? (inPlaneOrientation(proj_, v, input(a), input(b)) >= 0 ? -1 : +1) : (sa < 0 || sb < 0 ? -1 : +1);
            flat_any = flat_any || flat;
            sides |= side < 0 ? 1 : 2;
            if (sa == 0) edges_.push_back({pointOf(a), a, b, +1, side, flat});
            if (sb == 0) edges_.push_back({pointOf(b), b, a, -1, side, flat});
            if (sa != 0 && sb != 0) {
                const Vec3 pa = input(a) - v, pb = input(b) - v;
                link += dot(cross(pa, pb), plane_.n) / (dot(pa, plane_.n) * dot(pb, plane_.n));
            }
        }
        std::sort(edges_.begin(), edges_.end(), [](const FanEdge& x, const FanEdge& y) { return x.to < y.to; });
        int cap_edges = cuts, touch = 0;
        for (size_t i = 0; i < edges_.size();) {
            size_t j = i;
            int net = 0;
            for (; j < edges_.size() && edges_[j].to == edges_[i].to; ++j) net += edges_[j].side < 0 ? edges_[j].dir : 0;
            cap_edges += std::abs(net);
            // An edge of two triangles on one side, reflex: the second
            // triangle's third corner is on the outer side of the first's.
            if (j == i + 2) {
                const FanEdge &e = edges_[i], &f = edges_[i + 1];
                if (e.dir != f.dir && !e.flat && !f.flat && e.side == f.side) {
                    const FanEdge& out = e.dir > 0 ? e : f;
                    const FanEdge& in = e.dir > 0 ? f : e;
                    if (orient3d(v, input(out.to_id), input(out.third), input(in.third)) > 0) touch = e.side;
                }
            }
            i = j;
        }
        if (cap_edges > 2) return own != 0 ? own : (above > below ? +1 : -1);
        if (touch != 0) return touch;
        if (cap_edges == 0 && edges_.empty() && !flat_any && (sides == 1 || sides == 2)) {
            const int side = sides == 1 ? -1 : +1;
            if (side * link > 0) return side;
        }
        return 0;
    }

    // Axis-aligned planes whose offset is a double: cut and moved vertices get
    // that coordinate exactly, so box crops have exactly flat caps.
    void axisPlane() {
        const Vec3 nn = plane_.n;
        if ((nn.x == 0) + (nn.y == 0) + (nn.z == 0) != 2) return;
        const int k = nn.x != 0 ? 0 : (nn.y != 0 ? 1 : 2);
        const double c = -plane_.d / nn[k];
        if (std::isfinite(c) && c * nn[k] == -plane_.d) axis_ = k, axis_value_ = c;
    }

    // An input vertex's position, as moved onto the plane if it was.
    Vec3 input(uint32_t i) const {
        if (snapped_.empty()) return m_.positions[i];
        const auto it = snapped_.find(i);
        return it == snapped_.end() ? m_.positions[i] : it->second;
    }

    bool onPlane(uint32_t id) const { return id >= n_ || side_[id] == 0; }

    // unpinch(): the point of a vertex on the plane (kNone: off it).
    uint32_t pointOf(uint32_t v) const {
        if (side_[v] != 0) return kNone;
        const auto it = point_.find(v);
        return it == point_.end() ? kNone : it->second;
    }

    Vec3 position(uint32_t id) const {
        if (id < n_) return input(id);
        return cut_positions_[id - n_];
    }

    // The cut vertex of edge (a, b), whose ends are strictly on opposite sides.
    uint32_t cutVertex(uint32_t a, uint32_t b) {
        if (a > b) std::swap(a, b);
        const uint64_t key = (uint64_t{a} << 32) | b;
        const auto [it, fresh] = cut_of_edge_.try_emplace(key, kNone);
        if (!fresh) return it->second;
        // From the lexicographically lower end: an edge repeated at a seam
        // (other vertex ids, the same points) gets the same cut point.
        const Vec3 qa = input(a), qb = input(b);
        if (lexLess(qb, qa)) std::swap(a, b);
        const Vec3 pa = input(a), pb = input(b);
        const double va = planeValue(plane_, pa), vb = planeValue(plane_, pb);
        // va and vb have opposite signs (to rounding): t in [0, 1].
        double t = (va - vb) != 0 ? va / (va - vb) : 0.5;
        t = std::clamp(t, 0.0, 1.0);
        Vec3 p = pa + (pb - pa) * t;
        if (axis_ >= 0) p[axis_] = axis_value_;
        if (options_.float32_positions) p = roundedToFloat32(p);
        for (int k = 0; k < 3; ++k) p[k] = std::clamp(p[k], std::min(pa[k], pb[k]), std::max(pa[k], pb[k]));
        cuts_.push_back({a, b, t});  // a: the end t counts from
        cut_positions_.push_back(p);
        it->second = n_ + static_cast<uint32_t>(cuts_.size() - 1);
        return it->second;
    }

    void emit(int side, Triangle v, uint32_t source) { (side < 0 ? below_ : above_).push_back({v, source}); }

    void splitTriangles() {
        below_.reserve(m_.triangles.size() / 2 + 16);
        above_.reserve(m_.triangles.size() / 2 + 16);
        for (uint32_t t = 0; t < m_.triangles.size(); ++t) {
            const Triangle& tri = m_.triangles[t];
            const int s[3] = {side_[tri[0]], side_[tri[1]], side_[tri[2]]};
            const bool has_below = s[0] < 0 || s[1] < 0 || s[2] < 0;
            const bool has_above = s[0] > 0 || s[1] > 0 || s[2] > 0;
            if (!has_above && has_below) {
                emit(-1, tri, t);
            } else if (has_above && !has_below) {
                emit(+1, tri, t);
            } else if (!has_above && !has_below) {
                // In the plane: a normal along +n bounds the solid below, so the
                // triangle stays below; a degenerate one (orientation 0) too.
                const int o = inPlaneOrientation(proj_, input(tri[0]), input(tri[1]), input(tri[2]));
                emit(o >= 0 ? -1 : +1, tri, t);
            } else {
                split(tri, s, t);
            }
        }
    }

    void split(const Triangle& tri, const int s[3], uint32_t source) {
        // Rotate so that corner 0 is the odd one: the corner on the plane, or
        // the corner alone on its side.
        int r = 0;
        const bool one_zero = s[0] == 0 || s[1] == 0 || s[2] == 0;
        for (int k = 0; k < 3; ++k) {
            if (one_zero ? s[k] == 0 : (s[k] != s[(k + 1) % 3] && s[k] != s[(k + 2) % 3])) r = k;
        }
        const uint32_t a = tri[r], b = tri[(r + 1) % 3], c = tri[(r + 2) % 3];
        const int sb = s[(r + 1) % 3], sc = s[(r + 2) % 3];
        if (one_zero) {  // a on the plane, b and c on opposite sides
            const uint32_t m = cutVertex(b, c);
            emit(sb, {a, b, m}, source);
            emit(sc, {a, m, c}, source);
            return;
        }
        // a alone on its side; b and c on the other
        const int sa = s[r];
        const uint32_t mb = cutVertex(a, b), mc = cutVertex(a, c);
        emit(sa, {a, mb, mc}, source);
        // The quad mb, b, c, mc: cut along its shorter diagonal.
        if (lengthSquared(position(b) - position(mc)) <= lengthSquared(position(c) - position(mb))) {
            emit(sb, {mb, b, mc}, source);
            emit(sb, {b, c, mc}, source);
        } else {
            emit(sb, {mb, b, c}, source);
            emit(sb, {mb, c, mc}, source);
        }
    }

    // ---- The cap ----

    std::vector<Triangle> makeCap(CapStats& stats) {
        // Vertices in the plane by their point: where the input repeats a point
        // under several ids (a seam of UVs or normals), the cut boundary runs
        // through one id per point, so that its loops close.
        std::unordered_map<PositionKey, uint32_t, PositionHash> first_at;
        auto canonical = [&](uint32_t id) { return first_at.try_emplace(PositionKey{position(id)}, id).first->second; };
        // The below side's directed edges in the plane, opposite pairs cancelled.
        EdgeTally tally;
        for (const SideTriangle& st : below_)
            for (int k = 0; k < 3; ++k) {
                if (!onPlane(st.v[k]) || !onPlane(st.v[(k + 1) % 3])) continue;
                const uint32_t a = canonical(st.v[k]), b = canonical(st.v[(k + 1) % 3]);
                if (a != b) tally.add(a, b);
            }
        // Cap edges: the below side's boundary in the plane, reversed.
        std::vector<std::array<uint32_t, 2>> cap_edges = tally.net();
        for (auto& e : cap_edges) std::swap(e[0], e[1]);
        if (cap_edges.empty()) return {};

        // Cap vertices: local numbering for the triangulation.
        std::unordered_map<uint32_t, uint32_t> local;
        std::vector<Point2> pts;
        auto localId = [&](uint32_t id) {
            const auto [it, fresh] = local.try_emplace(id, static_cast<uint32_t>(cap_global_.size()));
            if (fresh) {
                cap_global_.push_back(id);
                pts.push_back(proj_(position(id)));
            }
            return it->second;
        };
        std::vector<std::array<uint32_t, 2>> e(cap_edges.size());
        for (size_t i = 0; i < cap_edges.size(); ++i) e[i] = {localId(cap_edges[i][0]), localId(cap_edges[i][1])};
        const std::vector<std::vector<uint32_t>> loops = chainLoops(pts, e);

        LoopTriangulation tri = triangulateLoops(pts, loops);
        stats.loops = loops.size();
        stats.triangles = tri.triangles.size();
        CompensatedSum area;
        for (Triangle& t : tri.triangles) {
            for (uint32_t& v : t) v = cap_global_[v];
            area.add(0.5 * length(cross(position(t[1]) - position(t[0]), position(t[2]) - position(t[0]))));
        }
        stats.area = area.value();
        return std::move(tri.triangles);
    }

    // ---- Output ----

    // One side as a mesh: its triangles and, when capped, the cap (facing +n
    // for below: orientation +1; reversed for above).
    Mesh buildSide(const std::vector<SideTriangle>& tris, const std::vector<Triangle>& cap, int cap_orientation,
                   std::vector<uint32_t>& origin, std::vector<uint32_t>& source) const {
        Mesh out;
        if (tris.empty()) return out;
        const uint32_t total = n_ + static_cast<uint32_t>(cuts_.size());
        std::vector<uint32_t> index(total, kNone);
        for (const SideTriangle& st : tris)
            for (uint32_t v : st.v) index[v] = 0;
        const bool separate_cap = !cap.empty() && (m_.hasNormals() || m_.hasUvs());
        if (!separate_cap)
            for (const Triangle& t : cap)
                for (uint32_t v : t) index[v] = 0;
        uint32_t count = 0;
        for (uint32_t id = 0; id < total; ++id)
            if (index[id] == 0) index[id] = count++;

        out.positions.resize(count);
        origin.resize(count);
        const bool normals = m_.hasNormals(), uvs = m_.hasUvs(), skin = m_.hasSkin();
        if (normals) out.normals.resize(count);
        if (uvs) out.uvs.resize(count);
        if (skin) out.joints.resize(count), out.weights.resize(count);
        out.joint_names = m_.joint_names;
        for (uint32_t id = 0; id < total; ++id) {
            const uint32_t o = index[id];
            if (o == kNone) continue;
            out.positions[o] = position(id);
            origin[o] = id < n_ ? id : kNewVertex;
            if (id < n_) {
                if (normals) out.normals[o] = m_.normals[id];
                if (uvs) out.uvs[o] = m_.uvs[id];
                if (skin) out.joints[o] = m_.joints[id], out.weights[o] = m_.weights[id];
                continue;
            }
            const CutVertex& c = cuts_[id - n_];
            if (normals) out.normals[o] = normalized(m_.normals[c.a] * (1 - c.t) + m_.normals[c.b] * c.t);
            if (uvs)
                for (int k = 0; k < 2; ++k) out.uvs[o][k] = m_.uvs[c.a][k] * (1 - c.t) + m_.uvs[c.b][k] * c.t;
            if (skin) {
                const uint32_t near = c.t <= 0.5 ? c.a : c.b;
                out.joints[o] = m_.joints[near];
                out.weights[o] = m_.weights[near];
            }
        }

        // Parts: the input's (or one named "surface"), then the cap's.
        out.parts = m_.parts.empty() ? std::vector<Part>{Part{"surface"}} : m_.parts;
        uint32_t cap_part = kNone;
        for (uint32_t p = 0; p < out.parts.size(); ++p)
            if (out.parts[p].name == options_.cap_part) cap_part = p;
        if (!cap.empty() && cap_part == kNone) {
            cap_part = static_cast<uint32_t>(out.parts.size());
            out.parts.push_back(Part{options_.cap_part});
        }
        out.triangles.reserve(tris.size() + cap.size());
        out.triangle_parts.reserve(tris.size() + cap.size());
        source.reserve(tris.size() + cap.size());
        for (const SideTriangle& st : tris) {
            out.triangles.push_back({index[st.v[0]], index[st.v[1]], index[st.v[2]]});
            out.triangle_parts.push_back(m_.hasParts() ? m_.triangle_parts[st.source] : 0);
            source.push_back(st.source);
        }
        if (cap.empty()) {
            finish(out);
            return out;
        }

        // Cap vertices: the same vertices, or, where vertices carry normals or
        // UVs, copies with the cap's own (normal ±n, UVs by projection).
        std::unordered_map<uint32_t, uint32_t> cap_index;
        auto capVertex = [&](uint32_t id) {
            if (!separate_cap) return index[id];
            const auto [it, fresh] = cap_index.try_emplace(id, static_cast<uint32_t>(out.positions.size()));
            if (fresh) {
                const Vec3 p = position(id);
                out.positions.push_back(p);
                origin.push_back(kNewVertex);
                if (normals) out.normals.push_back(unit_n_ * static_cast<double>(cap_orientation));
                if (uvs) out.uvs.push_back({dot(p, frame_u_) / options_.cap_uv_scale, dot(p, frame_v_) / options_.cap_uv_scale});
                if (skin) {
                    const uint32_t src = id < n_ ? id : (cuts_[id - n_].t <= 0.5 ? cuts_[id - n_].a : cuts_[id - n_].b);
                    out.joints.push_back(m_.joints[src]);
                    out.weights.push_back(m_.weights[src]);
                }
            }
            return it->second;
        };
        for (const uint32_t id : cap_global_order(cap)) capVertex(id);
        for (const Triangle& t : cap) {
            const Triangle v{capVertex(t[0]), capVertex(t[1]), capVertex(t[2])};
            out.triangles.push_back(cap_orientation > 0 ? v : Triangle{v[0], v[2], v[1]});
            out.triangle_parts.push_back(cap_part);
            source.push_back(kCapTriangle);
        }
        finish(out);
        return out;
    }

    // The cap's vertices in order of their global ids, so that cap vertex
    // copies are numbered the same way on both sides.
    static std::vector<uint32_t> cap_global_order(const std::vector<Triangle>& cap) {
        std::vector<uint32_t> ids;
        for (const Triangle& t : cap) ids.insert(ids.end(), t.begin(), t.end());
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
        return ids;
    }

    // Drops part ids when one part remains, the input had none, and it is not the cap.
    void finish(Mesh& out) const {
        if (m_.parts.empty() && out.parts.size() == 1) {
            out.parts.clear();
            out.triangle_parts.clear();
        }
    }

    // An orthonormal frame of the plane for cap UVs: u along the first
    // projection axis made orthogonal to n, v = n × u.
    void setFrame() {
        unit_n_ = normalized(plane_.n);
        Vec3 axis{};
        axis[proj_.u] = 1;
        frame_u_ = normalized(axis - unit_n_ * dot(axis, unit_n_));
        frame_v_ = cross(unit_n_, frame_u_);
    }

    const Mesh& m_;
    Plane plane_;
    CutOptions options_;
    Projection proj_;
    uint32_t n_;
    int axis_ = -1;
    double axis_value_ = 0;
    std::vector<int8_t> side_;
    std::vector<CutVertex> cuts_;
    std::vector<Vec3> cut_positions_;
    std::unordered_map<uint64_t, uint32_t> cut_of_edge_;
    std::vector<SideTriangle> below_, above_;
    std::vector<uint32_t> cap_global_;
    std::unordered_map<uint32_t, Vec3> snapped_;  // input vertices moved onto the plane or off it
    // unpinch(): each on-plane vertex's point, the triangle corners at each
    // point, and pinchSide()'s edges from a point to its on-plane neighbours.
    struct FanEdge {
        uint32_t to;     // the neighbour's point
        uint32_t to_id;  // the neighbour
        uint32_t third;  // the triangle's third corner
        int dir;         // +1: the triangle runs from the point to the neighbour
        int side;        // the triangle's side
        bool flat;       // the triangle lies in the plane
    };
    std::unordered_map<uint32_t, uint32_t> point_;
    std::vector<uint32_t> corner_start_, corners_;
    std::vector<FanEdge> edges_;
    Vec3 unit_n_, frame_u_, frame_v_;
};

void checkPlane(const Plane& plane) {
    if (!isFinite(plane.n) || !std::isfinite(plane.d))
        throw Error(Errc::Geometry, "the cutting plane has a coefficient that is not finite; give finite nx, ny, nz, d");
    if (plane.n.x == 0 && plane.n.y == 0 && plane.n.z == 0)
        throw Error(Errc::Geometry, "the cutting plane's normal is zero; give a nonzero normal nx, ny, nz");
}

}  // namespace

double cropSnapDistance(const Mesh& mesh, double weld_tolerance, bool float32_output) {
    double largest = 0;
    bool float32 = true;
    for (const Vec3& p : mesh.positions) {
        largest = std::max({largest, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
        float32 = float32 && roundedToFloat32(p) == p;
    }
    return (float32 || float32_output) ? std::max(weld_tolerance, 0x1p-23 * largest) : weld_tolerance;
}

PlaneCut cutByPlane(const Mesh& mesh, const Plane& plane, const CutOptions& options) {
    checkPlane(plane);
    if (!(options.cap_uv_scale > 0) || !std::isfinite(options.cap_uv_scale))
        throw Error(Errc::Usage, "the cap UV scale must be a positive finite length");
    if (mesh.positions.size() >= kNone / 2)
        throw Error(Errc::Geometry, std::to_string(mesh.positions.size()) + " vertices: a cut takes fewer than 2^31; split the mesh first");
    return Cutter(mesh, plane, options).run();
}

namespace {

// One more vertex of `out`: vertex v of `from`, with the attributes `out` has.
void appendVertex(Mesh& out, const Mesh& from, uint32_t v) {
    out.positions.push_back(from.positions[v]);
    if (from.hasNormals()) out.normals.push_back(from.normals[v]);
    if (from.hasUvs()) out.uvs.push_back(from.uvs[v]);
    if (from.hasSkin()) out.joints.push_back(from.joints[v]), out.weights.push_back(from.weights[v]);
}

// The mesh of triangles `tris` (parts `parts`) over the vertices of `pool`,
// joined by `side`, a side of a band's cut (empty: none) whose vertices with
// an origin (`origin`: the band's vertex) are pool vertices `band_global[k]`
// of band vertex k: the pool vertices used, in pool order (with the side's
// position where the side has the vertex: the cut may have moved it), then
// the side's new vertices. `index` is scratch of pool size, all kNone, and is
// left so; `global`, if given, gets each pool vertex's pool id.
Mesh join(const Mesh& pool, std::span<const Triangle> tris, std::span<const uint32_t> parts, const Mesh& side,
          std::span<const uint32_t> origin, std::span<const uint32_t> band_global, std::vector<uint32_t>& index,
          std::vector<uint32_t>* global = nullptr) {
    Mesh out;
    if (tris.empty() && side.triangles.empty()) return out;
    std::vector<uint32_t> used;
    auto use = [&](uint32_t v) {
        if (index[v] == kNone) index[v] = 0, used.push_back(v);
    };
    for (const Triangle& t : tris)
        for (const uint32_t v : t) use(v);
    for (const uint32_t o : origin)
        if (o != kNewVertex) use(band_global[o]);
    std::sort(used.begin(), used.end());
    out.positions.reserve(used.size());
    for (uint32_t k = 0; k < used.size(); ++k) {
        index[used[k]] = k;
        appendVertex(out, pool, used[k]);
    }
    std::vector<uint32_t> map(side.positions.size());
    for (uint32_t o = 0; o < side.positions.size(); ++o) {
        if (origin[o] != kNewVertex) {
            map[o] = index[band_global[origin[o]]];
            out.positions[map[o]] = side.positions[o];
        } else {
            map[o] = static_cast<uint32_t>(out.positions.size());
            appendVertex(out, side, o);
        }
    }
    out.triangles.reserve(tris.size() + side.triangles.size());
    for (const Triangle& t : tris) out.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
    for (const Triangle& t : side.triangles) out.triangles.push_back({map[t[0]], map[t[1]], map[t[2]]});
    out.triangle_parts.assign(parts.begin(), parts.end());
    out.triangle_parts.insert(out.triangle_parts.end(), side.triangle_parts.begin(), side.triangle_parts.end());
    out.parts = pool.parts;
    out.joint_names = pool.joint_names;
    for (const uint32_t v : used) index[v] = kNone;
    if (global) *global = std::move(used);
    return out;
}

// Cut i's seam points, dropped from the kept side (cropByPlanes). Where
// plane i cuts an earlier cap j, it makes a point on each edge of cap j's
// triangulation it crosses: points on the line where the two planes meet,
// used by cap j's pieces and by cap i and by nothing else. Kept, they would be
// corners of both caps' loops, every later cap crossing those fans would
// gain one point per fan edge, and a crop by a few hundred planes (a hull's)
// would grow caps of thousands of slivers. Dropped, each cap stays the
// triangulation of its loops: the points where the surface crosses the
// planes, and where three planes meet.
//
// `tris[first..]` are the triangles cut i added (the band's below side, over
// pool ids), `cap_of` each triangle's cap (its plane, or kNone for the
// surface). Every triangle at a point on plane i is among them (a kept
// triangle has every corner strictly below), so the seam points and their
// triangles are all there. A point (a position: a cap may have its own copy
// of a vertex) is a seam point when its triangles are of cap i and one
// earlier cap only, it is on each cap's loops once, and its two loop
// neighbours lie on either side of it (the line goes straight on). Cap i and
// each cap that loses a point are triangulated again (triangulateLoops) from
// their loops without those points, both sides of a seam at once, so the
// caps still meet edge to edge; a cap that will not triangulate cleanly
// (a fan fallback) keeps its points, and so does the cap across from them.
// Returns cap i's triangle count on the kept side.
size_t dropSeamPoints(const Mesh& pool, std::vector<Triangle>& tris, std::vector<uint32_t>& parts,
                      std::vector<uint32_t>& cap_of, size_t first, uint32_t i, std::span<const Plane> planes) {
    const size_t count = tris.size() - first;
    // The points of the new triangles, and which caps use each.
    struct Point {
        uint32_t cap_a = kNone, cap_b = kNone;
        bool other = false;     // a surface triangle, or a third cap
        bool drop = false;
    };
    std::unordered_map<PositionKey, uint32_t, PositionHash> point_at;
    std::vector<Point> points;
    std::vector<uint32_t> corner_point(3 * count);
    for (size_t t = 0; t < count; ++t) {
        const uint32_t cap = cap_of[first + t];
        for (int k = 0; k < 3; ++k) {
            const auto [it, fresh] = point_at.try_emplace(PositionKey{pool.positions[tris[first + t][k]]}, static_cast<uint32_t>(points.size()));
            if (fresh) points.emplace_back();
            corner_point[3 * t + k] = it->second;
            Point& p = points[it->second];
            if (cap == kNone) p.other = true;
            else if (p.cap_a == kNone || p.cap_a == cap) p.cap_a = cap;
            else if (p.cap_b == kNone || p.cap_b == cap) p.cap_b = cap;
            else p.other = true;
        }
    }
    bool any = false;
    for (Point& p : points) {
        p.drop = !p.other && p.cap_b != kNone && (p.cap_a == i || p.cap_b == i);
        any = any || p.drop;
    }
    if (!any) return static_cast<size_t>(std::count(cap_of.begin() + static_cast<std::ptrdiff_t>(first), cap_of.end(), i));

    // One cap's new triangulation, over pool ids; false where it cannot be
    // made cleanly, after marking its seam points kept.
    struct Retriangulated {
        uint32_t cap;
        std::vector<Triangle> tris;
    };
    auto retriangulate = [&](uint32_t cap, Retriangulated& out) {
        // The cap's boundary: its triangles' directed edges whose reverse is not one of them.
        EdgeTally tally;
        for (size_t t = 0; t < count; ++t)
            if (cap_of[first + t] == cap)
                for (int k = 0; k < 3; ++k) tally.add(tris[first + t][k], tris[first + t][(k + 1) % 3]);
        std::unordered_map<uint32_t, uint32_t> local;
        std::vector<uint32_t> global;
        std::vector<Point2> pts;
        const Projection proj(planes[cap].n);
        auto localId = [&](uint32_t id) {
            const auto [it, fresh] = local.try_emplace(id, static_cast<uint32_t>(global.size()));
            if (fresh) global.push_back(id), pts.push_back(proj(pool.positions[id]));
            return it->second;
        };
        std::vector<std::array<uint32_t, 2>> boundary = tally.net();
        for (auto& e : boundary) e = {localId(e[0]), localId(e[1])};
        const std::vector<std::vector<uint32_t>> loops = chainLoops(pts, boundary);
        auto pointOf = [&](uint32_t local_id) { return point_at.at(PositionKey{pool.positions[global[local_id]]}); };
        // A seam point on the loops more than once, or where they turn back, stays.
        std::unordered_map<uint32_t, int> seen;
        for (const auto& loop : loops)
            for (const uint32_t v : loop) ++seen[pointOf(v)];
        bool kept_some = false;
        for (const auto& loop : loops)
            for (size_t k = 0; k < loop.size(); ++k) {
                const uint32_t p = pointOf(loop[k]);
                if (!points[p].drop) continue;
                const Vec3 at = pool.positions[global[loop[k]]];
                const Vec3 prev = pool.positions[global[loop[(k + loop.size() - 1) % loop.size()]]];
                const Vec3 next = pool.positions[global[loop[(k + 1) % loop.size()]]];
                if (seen[p] != 1 || !(dot(prev - at, next - at) < 0)) points[p].drop = false, kept_some = true;
            }
        if (kept_some) return false;  // the other caps must see it kept too: start again
        std::vector<std::vector<uint32_t>> trimmed;
        for (const auto& loop : loops) {
            std::vector<uint32_t> t;
            for (const uint32_t v : loop)
                if (!points[pointOf(v)].drop) t.push_back(v);
            if (t.size() < 3) {  // a loop of seam points only: leave this cap as it is
                for (const uint32_t v : loop) {
                    if (points[pointOf(v)].drop) kept_some = true;
                    points[pointOf(v)].drop = false;
                }
                continue;
            }
            trimmed.push_back(std::move(t));
        }
        if (kept_some) return false;
        LoopTriangulation tri = triangulateLoops(pts, trimmed);
        if (tri.fallback_fans > 0) {
            for (Point& p : points)
                if (p.cap_a == cap || p.cap_b == cap) p.drop = false;
            return false;
        }
        out.cap = cap;
        out.tris = std::move(tri.triangles);
        for (Triangle& t : out.tris)
            for (uint32_t& v : t) v = global[v];
        return true;
    };

    // The caps that lose a point, triangulated again until every one of them
    // agrees on which points go (each failure keeps more points; it ends).
    std::vector<Retriangulated> done;
    while (true) {
        std::vector<uint32_t> caps;
        for (const Point& p : points)
            if (p.drop) caps.push_back(p.cap_a), caps.push_back(p.cap_b);
        std::sort(caps.begin(), caps.end());
        caps.erase(std::unique(caps.begin(), caps.end()), caps.end());
        done.assign(caps.size(), {});
        bool all = true;
        for (size_t c = 0; c < caps.size() && all; ++c) all = retriangulate(caps[c], done[c]);
        if (all) break;
    }
    if (done.empty()) return static_cast<size_t>(std::count(cap_of.begin() + static_cast<std::ptrdiff_t>(first), cap_of.end(), i));

    // The new triangles replace the old ones of those caps (the same part).
    std::vector<char> redone(planes.size(), 0);
    for (const Retriangulated& r : done) redone[r.cap] = 1;
    uint32_t cap_part = kNone;
    size_t kept = first;
    for (size_t t = first; t < tris.size(); ++t) {
        if (cap_of[t] != kNone && redone[cap_of[t]]) {
            cap_part = parts[t];
            continue;
        }
        tris[kept] = tris[t], parts[kept] = parts[t], cap_of[kept] = cap_of[t];
        ++kept;
    }
    tris.resize(kept), parts.resize(kept), cap_of.resize(kept);
    for (const Retriangulated& r : done)
        for (const Triangle& t : r.tris) tris.push_back(t), parts.push_back(cap_part), cap_of.push_back(r.cap);
    return static_cast<size_t>(std::count(cap_of.begin() + static_cast<std::ptrdiff_t>(first), cap_of.end(), i));
}

}  // namespace

// The cuts one after the other, each on the triangles it can change (see
// plane_cut.h): before cut i, every vertex of the kept side so far is
// classified against plane i as the cut classifies it (its exact side, and
// within the snap distance counts as on it). A triangle with every corner
// strictly below stays as it is; one with every corner strictly above goes
// whole to removed piece i; the rest (the band: every triangle with a corner
// on or near the plane, or corners on both sides) is cut as a mesh of its
// own. That is what cutting the whole side would do: a vertex the cut moves
// or pushes is near the plane, so each triangle using it is in the band, and
// the cap's edges, the points judged for pinches and their neighbours are
// all in the band's triangles. The kept side's vertices stay in one pool
// (the input's, then those each cut adds), compacted once at the end, so a
// box crop of a large mesh costs one classification pass per plane, not one
// full cut.
Crop cropByPlanes(const Mesh& mesh, std::span<const Plane> planes, const CutOptions& options) {
    for (const Plane& p : planes) checkPlane(p);
    Crop crop;
    if (planes.empty()) {
        crop.kept = mesh;
        return crop;
    }
    if (planes.size() == 1) {  // one cut of the whole: its two sides are built at once
        PlaneCut cut = cutByPlane(mesh, planes[0], options);
        crop.caps.push_back(cut.cap);
        crop.vertices_snapped = cut.vertices_snapped;
        if (!cut.above.triangles.empty()) {
            crop.removed_volumes.push_back(signedVolume(cut.above.positions, cut.above.triangles));
            if (options.removed_meshes) crop.removed.push_back(std::move(cut.above));
            crop.removed_plane.push_back(0);
        }
        crop.kept = std::move(cut.below);
        return crop;
    }
    // The pool always has parts (the input's, or one named "surface"), so
    // that the band's cut keeps their ids; a one-part result of an input
    // without parts drops them at the end, as cutByPlane does.
    Mesh pool;
    pool.positions = mesh.positions;
    pool.normals = mesh.normals;
    pool.uvs = mesh.uvs;
    if (mesh.hasSkin()) pool.joints = mesh.joints, pool.weights = mesh.weights;
    pool.joint_names = mesh.joint_names;
    pool.parts = mesh.parts.empty() ? std::vector<Part>{Part{"surface"}} : mesh.parts;
    std::vector<Triangle> tris = mesh.triangles;
    std::vector<uint32_t> parts = mesh.hasParts() ? mesh.triangle_parts : std::vector<uint32_t>(tris.size(), 0);
    std::vector<uint32_t> cap_of(tris.size(), kNone);  // each triangle's cap (its plane), kNone for the surface
    auto finish = [&](Mesh& m) {
        if (mesh.parts.empty() && m.parts.size() == 1) {
            m.parts.clear();
            m.triangle_parts.clear();
        }
    };

    struct RemovedPiece {
        std::vector<Triangle> tris;  // wholly above, over the pool
        std::vector<uint32_t> parts;
        Mesh side;                   // the band's above side
        std::vector<uint32_t> origin, band_global;
    };
    std::vector<RemovedPiece> removed;
    std::vector<int8_t> route;
    std::vector<uint32_t> routed;  // the last plane (+1) each vertex was routed for, where only corners are
    std::vector<uint32_t> index(pool.positions.size(), kNone), band_global;
    for (size_t i = 0; i < planes.size(); ++i) {
        const Plane& plane = planes[i];
        const double snap = options.snap_distance * length(plane.n);  // in units of n·x + d, as the cut's
        route.resize(pool.positions.size());
        index.resize(pool.positions.size(), kNone);
        auto routeOf = [&](size_t v) {
            const VertexSide s = vertexSide(plane, pool.positions[v], snap);
            return static_cast<int8_t>(s.near ? 0 : s.side);
        };
        if (tris.size() < pool.positions.size()) {
            // What is kept is a small part of the pool (a hull's planes after
            // its box): only the corners of its triangles, once each.
            routed.resize(pool.positions.size(), 0);
            const uint32_t stamp = static_cast<uint32_t>(i + 1);
            for (const Triangle& t : tris)
                for (const uint32_t v : t)
                    if (routed[v] != stamp) routed[v] = stamp, route[v] = routeOf(v);
        } else {
            parallelChunks(route.size(), 1 << 15, options.threads, [&](size_t begin, size_t end) {
                for (size_t v = begin; v < end; ++v) route[v] = routeOf(v);
            });
        }
        std::vector<Triangle> band, out;
        std::vector<uint32_t> band_parts, band_caps, out_parts;
        size_t kept = 0;
        for (size_t t = 0; t < tris.size(); ++t) {
            const int a = route[tris[t][0]], b = route[tris[t][1]], c = route[tris[t][2]];
            if (a < 0 && b < 0 && c < 0) {
                tris[kept] = tris[t];
                parts[kept] = parts[t];
                cap_of[kept++] = cap_of[t];
            } else if (a > 0 && b > 0 && c > 0) {
                out.push_back(tris[t]);
                out_parts.push_back(parts[t]);
            } else {
                band.push_back(tris[t]);
                band_parts.push_back(parts[t]);
                band_caps.push_back(cap_of[t]);
            }
        }
        tris.resize(kept);
        parts.resize(kept);
        cap_of.resize(kept);

        PlaneCut cut;
        if (!band.empty()) cut = cutByPlane(join(pool, band, band_parts, {}, {}, {}, index, &band_global), plane, options);
        crop.caps.push_back(cut.cap);
        crop.vertices_snapped += cut.vertices_snapped;
        // The cap's part, where the cut added it: the same id on both sides.
        for (const Mesh* side : {&cut.below, &cut.above})
            for (size_t p = pool.parts.size(); p < side->parts.size(); ++p) pool.parts.push_back(side->parts[p]);

        // Removed piece i: the triangles wholly above and the band's above
        // side, joined at the end (its pool vertices are strictly above plane
        // i, so no later cut uses or moves them).
        if (!out.empty() || !cut.above.triangles.empty()) {
            removed.push_back({std::move(out), std::move(out_parts), std::move(cut.above), std::move(cut.above_origin), band_global});
            crop.removed_plane.push_back(i);
        }
        // The kept side: the band's below side joins the pool (a vertex the
        // cut moved takes its new position there: only band triangles use it).
        std::vector<uint32_t> map(cut.below.positions.size());
        for (uint32_t o = 0; o < map.size(); ++o) {
            if (cut.below_origin[o] != kNewVertex) {
                map[o] = band_global[cut.below_origin[o]];
                pool.positions[map[o]] = cut.below.positions[o];
            } else {
                map[o] = static_cast<uint32_t>(pool.positions.size());
                appendVertex(pool, cut.below, o);
            }
        }
        const size_t first = tris.size();
        for (const Triangle& t : cut.below.triangles) tris.push_back({map[t[0]], map[t[1]], map[t[2]]});
        parts.insert(parts.end(), cut.below.triangle_parts.begin(), cut.below.triangle_parts.end());
        for (const uint32_t source : cut.below_source)
            cap_of.push_back(source == kCapTriangle ? static_cast<uint32_t>(i) : band_caps[source]);
        if (options.caps) crop.caps.back().triangles = dropSeamPoints(pool, tris, parts, cap_of, first, static_cast<uint32_t>(i), planes);
    }
    // The kept side and the removed pieces, each joined (or, without
    // removed_meshes, its volume summed as the joined mesh's would be) on one
    // thread.
    if (options.removed_meshes) crop.removed.resize(removed.size());
    crop.removed_volumes.resize(removed.size());
    parallelChunks(removed.size() + 1, 1, options.threads, [&](size_t job, size_t) {
        if (job > 0 && !options.removed_meshes) {
            const RemovedPiece& r = removed[job - 1];
            crop.removed_volumes[job - 1] = signedVolume(pool.positions, r.tris, r.side.positions, r.side.triangles);
            return;
        }
        std::vector<uint32_t> scratch(pool.positions.size(), kNone);
        if (job == 0) {
            crop.kept = join(pool, tris, parts, {}, {}, {}, scratch);
            finish(crop.kept);
            return;
        }
        const RemovedPiece& r = removed[job - 1];
        Mesh& piece = crop.removed[job - 1];
        piece = join(pool, r.tris, r.parts, r.side, r.origin, r.band_global, scratch);
        finish(piece);
        crop.removed_volumes[job - 1] = signedVolume(piece.positions, piece.triangles);
    });
    return crop;
}

namespace {

// A polytope as a mesh: its corners, each face fanned from its lowest corner
// (lexicographically, as triangulateFaces does), faces on a cutting plane in
// the cap part (part 1), the rest in part 0.
Mesh polytopeMesh(const PlanePolytope& p, std::span<const Plane> cuts, const CutOptions& options, CapStats* stats,
                  const Plane* stats_plane) {
    Mesh m;
    if (p.empty()) return m;
    m.positions = p.points;
    m.parts = {Part{"surface"}, Part{options.cap_part}};
    if (options.float32_positions)
        for (Vec3& q : m.positions) q = roundedToFloat32(q);
    for (size_t f = 0; f < p.faceCount(); ++f) {
        const Plane& plane = p.planes[f];
        const bool cap = std::any_of(cuts.begin(), cuts.end(), [&](const Plane& c) {
            return (c.n == plane.n && c.d == plane.d) || (c.n == -plane.n && c.d == -plane.d);
        });
        const std::span<const uint32_t> corners = p.faceCorners(f);
        size_t low = 0;
        for (size_t i = 1; i < corners.size(); ++i)
            if (lexLess(m.positions[corners[i]], m.positions[corners[low]])) low = i;
        const size_t k = corners.size();
        CompensatedSum area;
        for (size_t i = 1; i + 1 < k; ++i) {
            const Triangle t{corners[low], corners[(low + i) % k], corners[(low + i + 1) % k]};
            m.triangles.push_back(t);
            m.triangle_parts.push_back(cap ? 1 : 0);
            area.add(0.5 * length(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]])));
        }
        if (stats && cap && (stats_plane->n == plane.n || stats_plane->n == -plane.n)) {
            stats->loops = 1;
            stats->triangles = k - 2;
            stats->area = area.value();
        }
    }
    return m;
}

}  // namespace

Crop cropConvex(const PlanePolytope& solid, std::span<const Plane> planes, const CutOptions& options, double rel_tol) {
    for (const Plane& p : planes) checkPlane(p);
    Crop crop;
    const ClipOptions clip_options{rel_tol};
    PlanePolytope kept = solid;
    std::vector<PlanePolytope> removed;
    for (size_t i = 0; i < planes.size(); ++i) {
        CapStats stats;
        if (kept.empty()) {
            crop.caps.push_back(stats);
            continue;
        }
        ClipResult below = clip(kept, planes[i], clip_options);
        ClipResult above = clip(kept, flipped(planes[i]), clip_options);
        if (below.outcome == ClipOutcome::SliverSetAside || above.outcome == ClipOutcome::SliverSetAside) {
            ++crop.sliver_cuts;  // neither side is cut: the pieces still make up the solid
            crop.caps.push_back(stats);
            continue;
        }
        if (below.outcome == ClipOutcome::Cut) polytopeMesh(below.polytope, planes.subspan(i, 1), options, &stats, &planes[i]);
        crop.caps.push_back(stats);
        if (!above.polytope.empty()) {
            Mesh piece = polytopeMesh(above.polytope, planes.subspan(0, i + 1), options, nullptr, nullptr);
            crop.removed_volumes.push_back(signedVolume(piece.positions, piece.triangles));
            if (options.removed_meshes) crop.removed.push_back(std::move(piece));
            crop.removed_plane.push_back(i);
        }
        kept = std::move(below.polytope);
    }
    crop.kept = polytopeMesh(kept, planes, options, nullptr, nullptr);
    return crop;
}

}  // namespace solidkit
