// Polygon triangulation by ear clipping (Meisters 1975, "Polygons have ears").
//
// 1. Newell's method gives the polygon's normal even for non-convex or slightly
//    non-planar polygons; the corners are projected on the plane of the two
//    axes most orthogonal to it, oriented so the polygon winds counter-clockwise.
//    The projection only drops and negates coordinates, so it is exact.
// 2. Convexity, exactly: every turn, by orient2d, is left or straight (never
//    back), and the direction turns once around in all. The turns are counted
//    by how often the edge direction passes the +x direction counter-clockwise;
//    with every turn below a half turn that needs only the signs of the edge
//    vectors, which floating-point subtraction gets exactly. A corner-by-corner
//    test alone passes a pentagram, which turns left everywhere but twice around.
// 3. A convex polygon is fanned from corner 0: the common case, and the same
//    triangles every other tool makes.
// 4. Otherwise, if two edges cross (exact orient2d, O(n^2)), the polygon is bad;
//    if not, ears are clipped: a convex corner whose triangle contains no other
//    remaining corner is cut off, until three corners remain. O(n^2) per polygon.
// 5. A bad polygon (self-intersecting, zero-area, or with no ear left) is fanned
//    and the result says so.
#include "core/mesh/triangulate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/base/hash.h"
#include "core/base/summation.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

struct P2 {
    double x, y;
    bool operator==(const P2&) const = default;
};

int orient(P2 a, P2 b, P2 c) { return orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

bool insideOrOnTriangle(P2 p, P2 a, P2 b, P2 c) {
    return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

Vec3 newellNormal(std::span<const Vec3> c) {
    Vec3 n{};
    for (size_t i = 0, k = c.size(); i < k; ++i) {
        const Vec3 a = c[i], b = c[(i + 1) % k];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

void fan(std::vector<uint32_t>& ring, std::vector<Triangle>& out) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
}

int signOf(double v) { return (v > 0) - (v < 0); }

// The direction of b - a lies in the upper half turn [0, π) (from +x, counter-clockwise).
bool upper(P2 a, P2 b) { return b.y > a.y || (b.y == a.y && b.x > a.x); }

// Convex in the sense of step 2: no right turn, no turning back, one turn in all.
bool isConvex(const std::vector<P2>& p) {
    // Corners equal to their predecessor add no edge.
    std::vector<P2> q;
    q.reserve(p.size());
    for (size_t i = 0; i < p.size(); ++i)
        if (!(p[i] == p[(i + p.size() - 1) % p.size()])) q.push_back(p[i]);
    const size_t k = q.size();
    if (k < 3) return false;
    long turns = 0;
    for (size_t i = 0; i < k; ++i) {
        const P2 a = q[i], b = q[(i + 1) % k], c = q[(i + 2) % k];
        const int s = orient(a, b, c);
        if (s < 0) return false;
        if (s == 0) {  // straight on, or back along the same line
            if (signOf(b.x - a.x) != signOf(c.x - b.x) || signOf(b.y - a.y) != signOf(c.y - b.y)) return false;
            continue;
        }
        if (!upper(a, b) && upper(b, c)) ++turns;
    }
    return turns == 1;
}

// Segments ab and cd cross at a point inside both (not at an end, not along a line).
bool properlyCross(P2 a, P2 b, P2 c, P2 d) {
    const int abc = orient(a, b, c), abd = orient(a, b, d);
    if (abc == 0 || abd == 0 || abc == abd) return false;
    const int cda = orient(c, d, a), cdb = orient(c, d, b);
    return cda != 0 && cdb != 0 && cda != cdb;
}

bool hasCrossingEdges(const std::vector<P2>& p) {
    const size_t n = p.size();
    for (size_t i = 0; i < n; ++i) {
        const P2 a = p[i], b = p[(i + 1) % n];
        // Edges i and i + 1 share a corner; so do edge 0 and edge n - 1.
        for (size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;
            if (properlyCross(a, b, p[j], p[(j + 1) % n])) return true;
        }
    }
    return false;
}

}  // namespace

PolygonTriangulation triangulatePolygon(std::span<const Vec3> corners) {
    PolygonTriangulation result;
    const size_t n = corners.size();
    if (n < 3) return result;
    std::vector<uint32_t> ring(n);
    for (size_t i = 0; i < n; ++i) ring[i] = static_cast<uint32_t>(i);
    if (n == 3) {
        result.triangles.push_back({0, 1, 2});
        return result;
    }
    auto bad = [&] {
        result.path = TriangulationPath::BadPolygonFan;
        result.convex = false;
        result.fallback_fan = true;
        result.triangles.clear();
        fan(ring, result.triangles);
        return result;
    };

    const Vec3 normal = newellNormal(corners);
    const double ax = std::fabs(normal.x), ay = std::fabs(normal.y), az = std::fabs(normal.z);
    if (!(ax > 0 || ay > 0 || az > 0)) return bad();
    // Drop the dominant axis; flip one axis so the projection winds counter-clockwise.
    std::vector<P2> p(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3 c = corners[i];
        if (az >= ax && az >= ay)
            p[i] = {c.x, normal.z > 0 ? c.y : -c.y};
        else if (ax >= ay)
            p[i] = {c.y, normal.x > 0 ? c.z : -c.z};
        else
            p[i] = {c.z, normal.y > 0 ? c.x : -c.x};
    }

    if (isConvex(p)) {
        result.path = TriangulationPath::ConvexFan;
        fan(ring, result.triangles);
        return result;
    }
    if (hasCrossingEdges(p)) return bad();

    result.path = TriangulationPath::EarClipping;
    result.convex = false;
    result.triangles.reserve(n - 2);
    size_t guard = 0;  // corners inspected since the last ear was cut
    size_t i = 0;
    while (ring.size() > 3) {
        const size_t k = ring.size();
        const uint32_t a = ring[(i + k - 1) % k], b = ring[i % k], c = ring[(i + 1) % k];
        bool ear = orient(p[a], p[b], p[c]) > 0;
        for (size_t j = 0; ear && j < k; ++j) {
            const uint32_t q = ring[j];
            if (q == a || q == b || q == c) continue;
            // Corners coinciding with the ear's corners do not block it.
            if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
            ear = !insideOrOnTriangle(p[q], p[a], p[b], p[c]);
        }
        if (ear) {
            result.triangles.push_back({a, b, c});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i % k));
            guard = 0;
            if (i >= ring.size()) i = 0;
            continue;
        }
        if (++guard > k) {  // no ear left: the ears cut so far stay, the remainder is fanned
            result.path = TriangulationPath::BadPolygonFan;
            result.fallback_fan = true;
            fan(ring, result.triangles);
            return result;
        }
        i = (i + 1) % k;
    }
    result.triangles.push_back({ring[0], ring[1], ring[2]});
    return result;
}

}  // namespace solidkit

// ---- Regions bounded by several loops (triangulateLoops) ----
namespace solidkit {
namespace {

constexpr uint32_t kNoNode = std::numeric_limits<uint32_t>::max();

int orient(const Point2& a, const Point2& b, const Point2& c) { return orient2d(a.x, a.y, b.x, b.y, c.x, c.y); }

// Twice the signed area (shoelace about the first corner, compensated).
double doubleArea(std::span<const Point2> pts, const std::vector<uint32_t>& loop) {
    CompensatedSum sum;
    const Point2 o = pts[loop[0]];
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
        const Point2 a = pts[loop[i]], b = pts[loop[i + 1]];
        sum.add((a.x - o.x) * (b.y - o.y));
        sum.add(-(a.y - o.y) * (b.x - o.x));
    }
    return sum.value();
}

// Even-odd crossing test of q against the loop, exact: a ray from q towards
// +x crosses an edge when the edge straddles q's height (half-open in y) and
// q is on the side of it that puts the crossing to q's right (orient2d).
bool insideLoop(std::span<const Point2> pts, const std::vector<uint32_t>& loop, Point2 q) {
    bool inside = false;
    for (size_t i = 0, k = loop.size(); i < k; ++i) {
        const Point2 a = pts[loop[i]], b = pts[loop[(i + 1) % k]];
        if ((a.y > q.y) == (b.y > q.y)) continue;
        const int o = orient(a, b, q);
        if (b.y > a.y ? o > 0 : o < 0) inside = !inside;
    }
    return inside;
}

// Segment pq properly crosses segment ab (at one point inside both).
bool crosses(Point2 p, Point2 q, Point2 a, Point2 b) {
    const int o1 = orient(p, q, a), o2 = orient(p, q, b);
    if (o1 == 0 || o2 == 0 || o1 == o2) return false;
    const int o3 = orient(a, b, p), o4 = orient(a, b, q);
    return o3 != 0 && o4 != 0 && o3 != o4;
}

// The bridge m-p crosses no edge of the ring or of the holes still to come.
bool clearBridge(std::span<const Point2> pts, Point2 m, Point2 p, const std::vector<uint32_t>& ring,
                 std::span<const std::vector<uint32_t>* const> holes) {
    auto clear = [&](const std::vector<uint32_t>& r) {
        for (size_t i = 0, k = r.size(); i < k; ++i)
            if (crosses(m, p, pts[r[i]], pts[r[(i + 1) % k]])) return false;
        return true;
    };
    if (!clear(ring)) return false;
    for (const std::vector<uint32_t>* h : holes)
        if (!clear(*h)) return false;
    return true;
}

// Eberly's bridge: the ring position of a corner that hole corner m can see.
size_t bridgeCorner(std::span<const Point2> pts, const std::vector<uint32_t>& ring, Point2 m,
                    std::span<const std::vector<uint32_t>* const> later_holes) {
    const size_t k = ring.size();
    for (size_t i = 0; i < k; ++i)
        if (pts[ring[i]] == m) return i;  // the hole touches the ring at m
    // The nearest edge the ray from m towards +x meets (floating point: the
    // choice only needs to be a visible corner, which is verified exactly below).
    double best_x = std::numeric_limits<double>::infinity();
    size_t best = k;
    for (size_t i = 0; i < k; ++i) {
        const Point2 a = pts[ring[i]], b = pts[ring[(i + 1) % k]];
        if ((a.y > m.y) == (b.y > m.y) && !(a.y == m.y || b.y == m.y)) continue;
        if (a.y == b.y) continue;  // horizontal: its ends are met by their other edges
        if (std::min(a.y, b.y) > m.y || std::max(a.y, b.y) < m.y) continue;
        const double x = a.x + (m.y - a.y) * (b.x - a.x) / (b.y - a.y);
        if (x < m.x || x >= best_x) continue;
        best_x = x;
        best = (a.y == m.y) ? i : (b.y == m.y) ? (i + 1) % k : (a.x > b.x ? i : (i + 1) % k);
    }
    if (best < k) {
        // Reflex corners inside the triangle (m, hit, p) can hide p: take the one
        // at the smallest angle from the ray instead.
        const Point2 p = pts[ring[best]], hit{best_x, m.y};
        double best_slope = std::numeric_limits<double>::infinity();
        size_t hidden = k;
        for (size_t i = 0; i < k && !(p == hit); ++i) {  // the ray meeting a corner sees it
            const Point2 r = pts[ring[i]];
            if (i == best || !(r.x > m.x)) continue;
            if (orient(pts[ring[(i + k - 1) % k]], r, pts[ring[(i + 1) % k]]) > 0) continue;  // convex
            const int o1 = orient(m, hit, r), o2 = orient(hit, p, r), o3 = orient(p, m, r);
            if (!((o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0))) continue;
            const double slope = std::fabs(r.y - m.y) / (r.x - m.x);
            if (slope < best_slope) best_slope = slope, hidden = i;
        }
        if (hidden < k) best = hidden;
        if (clearBridge(pts, m, pts[ring[best]], ring, later_holes)) return best;
    }
    // The ray found no corner that is clearly visible (rounding in the
    // intersection, collinear corners): the nearest corner whose bridge crosses
    // nothing, decided exactly.
    std::vector<size_t> order(k);
    for (size_t i = 0; i < k; ++i) order[i] = i;
    auto dist = [&](size_t i) {
        const Point2 r = pts[ring[i]];
        return (r.x - m.x) * (r.x - m.x) + (r.y - m.y) * (r.y - m.y);
    };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return dist(a) < dist(b); });
    for (size_t i : order)
        if (clearBridge(pts, m, pts[ring[i]], ring, later_holes)) return i;
    return order.empty() ? 0 : order[0];  // none clear: the ear clipping below may fall back to a fan
}

// A corner that occurs more than once in the ring (an earlier bridge ends
// there) must be joined at the occurrence whose wedge, the inside of the ring
// between its two edges there, holds the direction to m; else the new bridge
// would cross the earlier one.
// `probe`: a point whose direction from the corner must lie in the wedge (m
// itself, or, where the hole touches the ring at m, the hole's next corner).
size_t bridgeTarget(std::span<const Point2> pts, const std::vector<uint32_t>& ring, Point2 m, Point2 probe,
                    std::span<const std::vector<uint32_t>* const> later_holes) {
    const size_t chosen = bridgeCorner(pts, ring, m, later_holes);
    const size_t k = ring.size();
    const Point2 p = pts[ring[chosen]];
    auto holds = [&](size_t i) {
        const Point2 a = pts[ring[(i + k - 1) % k]], b = pts[ring[(i + 1) % k]];
        const bool convex = orient(a, p, b) > 0;
        const bool left_in = orient(a, p, probe) > 0, left_out = orient(p, b, probe) > 0;
        return convex ? (left_in && left_out) : (left_in || left_out);
    };
    if (holds(chosen)) return chosen;
    for (size_t i = 0; i < k; ++i)
        if (i != chosen && pts[ring[i]] == p && holds(i)) return i;
    return chosen;
}

// The ring's corners in a grid of cells, so that an ear test visits only the
// corners in cells that the ear's bounding box meets, not every corner of a
// long ring (a cap of the 1M-triangle torus has loops of thousands of corners,
// and the full scan made its box crop quadratic). The same corners block an
// ear either way: a point inside or on a triangle lies in the triangle's box,
// and a point's cell is within the box's cells because the cell arithmetic
// (subtract, multiply, floor, clamp) is monotone in floating point. Only
// the corners that can block an ear are held: those not convex, each dropped
// when it turns convex or is clipped (and held again should it turn straight);
// on a cap's mostly convex loops they are few.
class CornerGrid {
public:
    CornerGrid(std::span<const Point2> pts, const std::vector<uint32_t>& ring, const std::vector<char>& convex) {
        lo_ = hi_ = pts[ring[0]];
        for (const uint32_t v : ring) {
            const Point2 p = pts[v];
            lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
            hi_ = {std::max(hi_.x, p.x), std::max(hi_.y, p.y)};
        }
        // About two cells per corner over the box (a loop's corners lie along
        // a curve: a few per occupied cell); an axis of zero extent has one.
        const size_t held = static_cast<size_t>(std::count(convex.begin(), convex.end(), 0));
        const double ex = hi_.x - lo_.x, ey = hi_.y - lo_.y, k = static_cast<double>(std::max<size_t>(held, 1));
        const double side = ex > 0 && ey > 0 ? std::sqrt(ex * ey / (2 * k)) : std::max(ex, ey) / k;
        auto cells = [&](double extent) { return side > 0 ? static_cast<size_t>(std::clamp(extent / side, 1.0, 4096.0)) : size_t{1}; };
        nx_ = cells(ex);
        ny_ = cells(ey);
        ix_ = ex > 0 ? static_cast<double>(nx_) / ex : 0;
        iy_ = ey > 0 ? static_cast<double>(ny_) / ey : 0;
        start_.assign(nx_ * ny_ + 1, 0);
        // Every node has room in its cell; the held ones come first.
        cell_of_.resize(ring.size());
        for (uint32_t node = 0; node < ring.size(); ++node) cell_of_[node] = static_cast<uint32_t>(cell(pts[ring[node]])), ++start_[cell_of_[node] + 1];
        for (size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
        nodes_.resize(ring.size());
        at_.assign(ring.size(), kNoNode);
        live_at_.assign(ring.size(), kNoNode);
        end_.assign(start_.begin(), start_.end() - 1);
        for (uint32_t node = 0; node < ring.size(); ++node)
            if (!convex[node]) add(node);
    }

    // Holds `node` (if not held): it may block an ear.
    void add(uint32_t node) {
        if (at_[node] != kNoNode) return;
        at_[node] = end_[cell_of_[node]]++;
        nodes_[at_[node]] = node;
        live_at_[node] = static_cast<uint32_t>(live_.size());
        live_.push_back(node);
    }
    // Drops `node` (if held): it blocks no ear.
    void remove(uint32_t node) {
        if (at_[node] == kNoNode) return;
        const uint32_t last = --end_[cell_of_[node]];
        const uint32_t moved = nodes_[last];
        nodes_[at_[node]] = moved;
        at_[moved] = at_[node];
        at_[node] = kNoNode;
        const uint32_t back = live_.back();
        live_[live_at_[node]] = back;
        live_at_[back] = live_at_[node];
        live_.pop_back();
    }

    // Calls visit(node) for every node in the cells that box [lo, hi] meets,
    // until visit returns false; returns whether it never did.
    template <class Visit>
    bool all(Point2 lo, Point2 hi, Visit visit) const {
        const size_t x0 = column(lo.x, lo_.x, ix_, nx_), x1 = column(hi.x, lo_.x, ix_, nx_);
        const size_t y0 = column(lo.y, lo_.y, iy_, ny_), y1 = column(hi.y, lo_.y, iy_, ny_);
        // A box over more cells than there are held corners: every held
        // corner instead (a superset: visit decides exactly).
        if ((x1 - x0 + 1) * (y1 - y0 + 1) > live_.size()) {
            for (const uint32_t node : live_)
                if (!visit(node)) return false;
            return true;
        }
        for (size_t y = y0; y <= y1; ++y)
            for (size_t x = x0; x <= x1; ++x)
                for (size_t i = start_[y * nx_ + x]; i < end_[y * nx_ + x]; ++i)
                    if (!visit(nodes_[i])) return false;
        return true;
    }

private:
    static size_t column(double v, double origin, double inverse, size_t count) {
        const double t = (v - origin) * inverse;
        if (!(t >= 1)) return 0;  // NaN too
        return static_cast<size_t>(std::min(std::floor(t), static_cast<double>(count - 1)));
    }
    size_t cell(Point2 p) const { return column(p.y, lo_.y, iy_, ny_) * nx_ + column(p.x, lo_.x, ix_, nx_); }

    Point2 lo_, hi_;
    size_t nx_ = 1, ny_ = 1;
    double ix_ = 0, iy_ = 0;
    std::vector<uint32_t> start_, nodes_;  // held nodes by cell: cell c's are [start_[c], end_[c])
    std::vector<uint32_t> end_, cell_of_, at_;  // each node's cell and place in nodes_ (kNoNode: not held)
    std::vector<uint32_t> live_, live_at_;      // the held nodes, and each one's place there
};

// Ear clipping of one counter-clockwise ring (corners may repeat: bridges).
// Returns false when it had to fan the remainder.
bool clipEars(std::span<const Point2> pts, const std::vector<uint32_t>& input, std::vector<Triangle>& out) {
    // A corner at the same point as the one after it adds no edge (a bridge to a
    // corner the hole shares, two cut vertices rounded to one point); it could
    // never be an ear, so it is dropped first.
    std::vector<uint32_t> ring;
    ring.reserve(input.size());
    for (size_t i = 0; i < input.size(); ++i)
        if (!(pts[input[i]] == pts[input[(i + 1) % input.size()]])) ring.push_back(input[i]);
    const size_t k = ring.size();
    if (k < 3) return true;
    std::vector<uint32_t> prev(k), next(k);
    for (size_t i = 0; i < k; ++i) {
        prev[i] = static_cast<uint32_t>((i + k - 1) % k);
        next[i] = static_cast<uint32_t>((i + 1) % k);
    }
    auto pt = [&](uint32_t node) { return pts[ring[node]]; };
    std::vector<char> convex(k);
    auto update = [&](uint32_t node) { convex[node] = orient(pt(prev[node]), pt(node), pt(next[node])) > 0; };
    for (uint32_t i = 0; i < k; ++i) update(i);
    // Pass 0 lets no corner lie in the ear or on its sides; when no ear is
    // left that way (corners on bridges and collinear runs of touching holes),
    // pass 1 lets corners lie on its sides and blocks only strictly inside.
    int pass = 0;
    // Does corner q keep the ear (pa, pb, pc) from being cut? Only a reflex
    // (or straight) corner can lie in an ear first; corners coinciding with
    // the ear's do not block it (and the ear's own corners are among those).
    auto blocks = [&](uint32_t q, Point2 pa, Point2 pb, Point2 pc) {
        if (convex[q]) return false;
        const Point2 p = pt(q);
        if (p == pa || p == pb || p == pc) return false;
        const int least = pass == 0 ? 0 : 1;  // pass 0: on a side blocks too
        return orient(pa, pb, p) >= least && orient(pb, pc, p) >= least && orient(pc, pa, p) >= least;
    };
    // note: below 64 corners the scan is as fast as the grid.
    std::optional<CornerGrid> grid;
    if (k >= 64) grid.emplace(pts, ring, convex);
    auto isEar = [&](uint32_t b) {
        if (!convex[b]) return false;
        const uint32_t a = prev[b], c = next[b];
        const Point2 pa = pt(a), pb = pt(b), pc = pt(c);
        if (grid) {
            const Point2 lo{std::min({pa.x, pb.x, pc.x}), std::min({pa.y, pb.y, pc.y})};
            const Point2 hi{std::max({pa.x, pb.x, pc.x}), std::max({pa.y, pb.y, pc.y})};
            // A corner inside or on the ear lies in its box (exact comparisons).
            return grid->all(lo, hi, [&](uint32_t q) {
                const Point2 p = pt(q);
                return p.x < lo.x || p.x > hi.x || p.y < lo.y || p.y > hi.y || !blocks(q, pa, pb, pc);
            });
        }
        for (uint32_t q = next[c]; q != a; q = next[q])
            if (blocks(q, pa, pb, pc)) return false;
        return true;
    };
    // Ears in order of their circumradius, smallest first (ties: the lower
    // node), from a heap whose stale entries (a corner whose neighbours
    // changed) are skipped: the triangles come out near the Delaunay
    // triangulation the flips then reach, where walking around the ring
    // fans from one corner (long, thin ears: slow to test, and many flips).
    // A corner whose ear was blocked may be freed by a clip elsewhere: when
    // the heap runs dry, every corner is tried again; when no ear was cut in
    // a whole round, pass 1, then the fan.
    auto radius = [&](uint32_t b) {  // the squared circumradius; infinite for a reflex or straight corner
        if (!convex[b]) return std::numeric_limits<double>::infinity();
        const Point2 pa = pt(prev[b]), pb = pt(b), pc = pt(next[b]);
        const double ux = pa.x - pb.x, uy = pa.y - pb.y, vx = pc.x - pb.x, vy = pc.y - pb.y, wx = pc.x - pa.x, wy = pc.y - pa.y;
        const double cr = ux * vy - uy * vx;
        return (ux * ux + uy * uy) * (vx * vx + vy * vy) * (wx * wx + wy * wy) / (4 * cr * cr);
    };
    using Entry = std::pair<double, uint32_t>;
    auto later = [](const Entry& x, const Entry& y) { return x.first > y.first || (x.first == y.first && x.second > y.second); };
    std::vector<Entry> heap;
    std::vector<double> current(k);
    std::vector<char> gone(k, 0);
    auto push = [&](uint32_t b) {
        current[b] = radius(b);
        if (current[b] < std::numeric_limits<double>::infinity()) {
            heap.push_back({current[b], b});
            std::push_heap(heap.begin(), heap.end(), later);
        }
    };
    size_t left = k;
    while (left > 3) {
        heap.clear();
        for (uint32_t i = 0; i < k; ++i)
            if (!gone[i]) push(i);
        bool cut = false;
        while (!heap.empty() && left > 3) {
            std::pop_heap(heap.begin(), heap.end(), later);
            const auto [r, b] = heap.back();
            heap.pop_back();
            if (gone[b] || r != current[b] || !isEar(b)) continue;
            const uint32_t a = prev[b], c = next[b];
            out.push_back({ring[a], ring[b], ring[c]});
            gone[b] = 1;
            if (grid) grid->remove(b);
            next[a] = c;
            prev[c] = a;
            --left;
            update(a);
            update(c);
            for (const uint32_t q : {a, c})
                if (grid) convex[q] ? grid->remove(q) : grid->add(q);
            push(a);
            push(c);
            cut = true;
            pass = 0;
        }
        if (left <= 3 || cut) continue;
        if (pass == 0) {
            pass = 1;
            continue;
        }
        // No ear left: fan what remains.
        const uint32_t first = static_cast<uint32_t>(std::find(gone.begin(), gone.end(), 0) - gone.begin());
        for (uint32_t q = next[first]; next[q] != first; q = next[q]) out.push_back({ring[first], ring[q], ring[next[q]]});
        return false;
    }
    const uint32_t node = static_cast<uint32_t>(std::find(gone.begin(), gone.end(), 0) - gone.begin());
    out.push_back({ring[prev[node]], ring[node], ring[next[node]]});
    return true;
}

// Lawson's flips towards the constrained Delaunay triangulation: an edge
// inside the region (shared by two triangles; the loops' own edges are used
// once and never move) is flipped when the far corner of one triangle is
// inside the other's circumcircle and both new triangles are counter-clockwise
// (exact orient2d). Ear clipping leaves slivers wherever a loop corner is
// nearly straight, and a sliver cap triangle lets the cut's rounding (cut
// vertices within an ulp of the plane, not on it) show as a crossing with the
// side triangles that hang from the same corners; the flips replace it with
// triangles to farther corners. The circle test is floating point (it only
// ranks shapes; validity rests on orient2d), and a flip needs a margin, so
// the flips stop; a cap of 20 flips per triangle bounds them in any case.
//
// The triangles know their neighbours (one sort of the directed edges at the
// start: an edge used by two triangles in opposite directions joins them;
// any other edge is a boundary), so a flip rewrites two triangles and the two
// neighbours that change, in constant time. The edges waiting to be tested
// are a stack of (triangle, edge), skipped when the triangle no longer has
// the edge: every flip pushes the four edges around the new pair.
void delaunayFlips(std::span<const Point2> pts, std::vector<Triangle>& tris, size_t first) {
    const uint32_t n = static_cast<uint32_t>(tris.size() - first);
    if (n < 2) return;
    const std::span<Triangle> tri(tris.data() + first, n);
    auto key = [](uint32_t a, uint32_t b) { return a < b ? (uint64_t{a} << 32 | b) : (uint64_t{b} << 32 | a); };
    // nb[t][k]: the triangle across the edge from corner k to corner k + 1 (kNoNode: none).
    std::vector<std::array<uint32_t, 3>> nb(n, {kNoNode, kNoNode, kNoNode});
    struct Half {
        uint64_t key;
        uint32_t t, k;
    };
    std::vector<Half> halves;
    halves.reserve(3 * size_t{n});
    for (uint32_t t = 0; t < n; ++t)
        for (uint32_t k = 0; k < 3; ++k) halves.push_back({key(tri[t][k], tri[t][(k + 1) % 3]), t, k});
    std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) { return x.key != y.key ? x.key < y.key : (x.t != y.t ? x.t < y.t : x.k < y.k); });
    // A corner where the region meets itself (a bridge's end, loops that
    // touch): more than one boundary edge leaves it. Only there can a flip's
    // new edge be an edge already (the corner stands at two places of the
    // region), which would join them twice: checked by a scan.
    std::vector<uint8_t> leaving(pts.size(), 0);
    struct Entry {
        uint32_t t, a, b;
    };
    std::vector<Entry> stack;
    for (size_t i = 0; i < halves.size();) {
        size_t j = i;
        while (j < halves.size() && halves[j].key == halves[i].key) ++j;
        const Half& x = halves[i];
        const uint32_t xa = tri[x.t][x.k], xb = tri[x.t][(x.k + 1) % 3];
        if (j == i + 2 && tri[halves[i + 1].t][halves[i + 1].k] == xb) {
            const Half& y = halves[i + 1];
            nb[x.t][x.k] = y.t;
            nb[y.t][y.k] = x.t;
            stack.push_back({x.t, xa, xb});
        } else {
            for (size_t h = i; h < j; ++h) leaving[tri[halves[h].t][halves[h].k]] += leaving[tri[halves[h].t][halves[h].k]] < 2;
        }
        i = j;
    }
    // Sorted by edge (the halves are): popped from the largest.
    auto hasEdge = [&](uint32_t c, uint32_t d) {
        for (const Triangle& t : tri)
            for (uint32_t k = 0; k < 3; ++k)
                if (key(t[k], t[(k + 1) % 3]) == key(c, d)) return true;
        return false;
    };
    // The corner of triangle t whose edge runs from a to b, or 3.
    auto corner = [&](uint32_t t, uint32_t a, uint32_t b) {
        uint32_t k = 0;
        while (k < 3 && !(tri[t][k] == a && tri[t][(k + 1) % 3] == b)) ++k;
        return k;
    };
    auto relink = [&](uint32_t t, uint32_t a, uint32_t b, uint32_t to) {
        if (t == kNoNode) return;
        const uint32_t k = corner(t, a, b);
        if (k < 3) nb[t][k] = to;
    };
    size_t budget = 20 * size_t{n} + 16;
    while (!stack.empty() && budget > 0) {
        const Entry e = stack.back();
        stack.pop_back();
        uint32_t k1 = corner(e.t, e.a, e.b);
        if (k1 == 3) k1 = corner(e.t, e.b, e.a);
        if (k1 == 3) continue;  // flipped away since
        const uint32_t t1 = e.t, t2 = nb[t1][k1];
        if (t2 == kNoNode) continue;
        // t1 = (a, b, c) with a -> b its edge, t2 = (b, a, d).
        const uint32_t a = tri[t1][k1], b = tri[t1][(k1 + 1) % 3], c = tri[t1][(k1 + 2) % 3];
        const uint32_t k2 = corner(t2, b, a);
        if (k2 == 3) continue;
        const uint32_t d = tri[t2][(k2 + 2) % 3];
        if (d == c) continue;
        const Point2 pa = pts[a], pb = pts[b], pc = pts[c], pd = pts[d];
        // In-circle of d against (a, b, c), relative to a, an end of the
        // shared edge: where one triangle is a sliver and the other's far
        // corner is far (a cap along a wall of many strips, the wall's other
        // side far off: 1002_tray_bottom), two of the three differences are
        // small, and the test's margin is relative to the sliver's size over
        // the distance. Relative to d, it was that ratio cubed, below the
        // margin, and the sliver stayed.
        const double bx = pb.x - pa.x, by = pb.y - pa.y, cx = pc.x - pa.x, cy = pc.y - pa.y, dx = pd.x - pa.x, dy = pd.y - pa.y;
        const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy, d2 = dx * dx + dy * dy;
        const double det = -(bx * (cy * d2 - c2 * dy) - by * (cx * d2 - c2 * dx) + b2 * (cx * dy - cy * dx));
        const double scale = (std::fabs(bx) + std::fabs(by)) * (std::fabs(cx) + std::fabs(cy)) * (std::fabs(dx) + std::fabs(dy)) *
                             (std::fabs(bx) + std::fabs(by) + std::fabs(cx) + std::fabs(cy) + std::fabs(dx) + std::fabs(dy));
        if (!(det > 1e-10 * scale)) continue;
        if (orient(pa, pd, pc) <= 0 || orient(pd, pb, pc) <= 0) continue;  // not strictly convex: no flip
        if ((leaving[c] > 1 || leaving[d] > 1) && hasEdge(c, d)) continue;
        --budget;
        const uint32_t n_bc = nb[t1][(k1 + 1) % 3], n_ca = nb[t1][(k1 + 2) % 3];
        const uint32_t n_ad = nb[t2][(k2 + 1) % 3], n_db = nb[t2][(k2 + 2) % 3];
        tri[t1] = {a, d, c};
        tri[t2] = {d, b, c};
        nb[t1] = {n_ad, t2, n_ca};
        nb[t2] = {n_db, n_bc, t1};
        relink(n_ad, d, a, t1);
        relink(n_bc, c, b, t2);
        stack.push_back({t1, a, d});
        stack.push_back({t2, d, b});
        stack.push_back({t2, b, c});
        stack.push_back({t1, c, a});
    }
}

}  // namespace

LoopTriangulation triangulateLoops(std::span<const Point2> points, std::span<const std::vector<uint32_t>> loops) {
    LoopTriangulation result;
    const size_t n = loops.size();
    std::vector<double> area(n);
    for (size_t i = 0; i < n; ++i) area[i] = loops[i].size() < 3 ? 0.0 : doubleArea(points, loops[i]);

    // Each hole's owner: the smallest counter-clockwise loop containing it.
    std::vector<std::vector<size_t>> holes_of(n);
    std::vector<char> owned(n, 0);
    for (size_t h = 0; h < n; ++h) {
        if (!(area[h] < 0)) continue;
        size_t owner = n;
        for (size_t o = 0; o < n; ++o) {
            if (!(area[o] > -area[h]) || (owner < n && area[o] >= area[owner])) continue;
            const std::vector<uint32_t>& outer = loops[o];
            // A corner of the hole not on the outer loop decides.
            const auto off = std::find_if(loops[h].begin(), loops[h].end(), [&](uint32_t c) {
                return std::find(outer.begin(), outer.end(), c) == outer.end();
            });
            if (off == loops[h].end() || insideLoop(points, outer, points[*off])) owner = o;
        }
        if (owner < n) holes_of[owner].push_back(h), owned[h] = 1;
    }

    for (size_t o = 0; o < n; ++o) {
        if (loops[o].size() < 3) continue;
        if (area[o] < 0) {
            if (owned[o]) continue;
            // A negative region on its own: triangulated reversed, then flipped back.
            std::vector<uint32_t> ring(loops[o].rbegin(), loops[o].rend());
            const size_t first = result.triangles.size();
            if (!clipEars(points, ring, result.triangles)) ++result.fallback_fans;
            delaunayFlips(points, result.triangles, first);
            for (size_t t = first; t < result.triangles.size(); ++t) std::swap(result.triangles[t][1], result.triangles[t][2]);
            continue;
        }
        std::vector<uint32_t> ring = loops[o];
        // Holes by their rightmost corner, right to left (Eberly), each bridged in.
        std::vector<std::pair<size_t, size_t>> order;  // (hole, its rightmost corner's position)
        for (size_t h : holes_of[o]) {
            const std::vector<uint32_t>& hole = loops[h];
            size_t m = 0;
            for (size_t i = 1; i < hole.size(); ++i) {
                const Point2 a = points[hole[i]], b = points[hole[m]];
                if (a.x > b.x || (a.x == b.x && a.y < b.y)) m = i;
            }
            order.emplace_back(h, m);
        }
        std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
            return points[loops[a.first][a.second]].x > points[loops[b.first][b.second]].x;
        });
        std::vector<const std::vector<uint32_t>*> later;
        for (const auto& [h, m] : order) later.push_back(&loops[h]);
        for (size_t j = 0; j < order.size(); ++j) {
            auto [h, m] = order[j];
            const std::vector<uint32_t>& hole = loops[h];
            const std::span<const std::vector<uint32_t>* const> rest(later.data() + j + 1, later.size() - j - 1);
            // A hole that touches the ring at a corner is joined there (a
            // bridge of length 0): bridged elsewhere, it would be joined
            // twice, and the ring would no longer bound one region.
            Point2 probe = points[hole[m]];
            for (size_t i = 0; i < hole.size(); ++i) {
                const Point2 c = points[hole[i]];
                if (std::any_of(ring.begin(), ring.end(), [&](uint32_t r) { return points[r] == c; })) {
                    m = i;
                    probe = points[hole[(i + 1) % hole.size()]];
                    break;
                }
            }
            const size_t p = bridgeTarget(points, ring, points[hole[m]], probe, rest);
            // ring[..p], hole from m around to m, ring[p], ring[p+1..]
            std::vector<uint32_t> spliced;
            spliced.reserve(ring.size() + hole.size() + 2);
            spliced.insert(spliced.end(), ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(p + 1));
            for (size_t i = 0; i <= hole.size(); ++i) spliced.push_back(hole[(m + i) % hole.size()]);
            spliced.push_back(ring[p]);
            spliced.insert(spliced.end(), ring.begin() + static_cast<std::ptrdiff_t>(p + 1), ring.end());
            ring = std::move(spliced);
        }
        const size_t first = result.triangles.size();
        if (!clipEars(points, ring, result.triangles)) ++result.fallback_fans;
        delaunayFlips(points, result.triangles, first);
    }
    return result;
}

}  // namespace solidkit
