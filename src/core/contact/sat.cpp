// The separating axis test: face normals of A and of B, and edge pairs that
// pass the Gauss-map test, each separation read from the support function.
#include "core/contact/sat.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

namespace solidkit {
namespace {

// Edge pairs closer to parallel than this (sine of their angle) give no axis.
constexpr double kParallelSine = 1e-8;

// An edge-pair axis u between solids is tested one way only when |u · (the
// sum of A's arc's two unit ends)| is over this: the sum is 2 cos(half the
// arc) long, and the crossing is within half the arc of its middle.
constexpr double kSideFloor = 1e-6;

using Arc = GaussArc;

// B's arcs are taken negated (the Gauss map of -B): the same circle (the
// cross product of the two negated ends is the same) and edge.
Arc negated(const Arc& arc) { return {-arc.from, -arc.to, arc.circle, arc.edge, arc.degenerate, arc.point}; }

// Whether arc p (A's) and arc q (B's, negated) cross on the unit sphere:
// q's ends strictly on opposite sides of p's circle, p's ends strictly on
// opposite sides of q's, and the crossing in the hemisphere of both (not its
// antipode). Arcs that only touch (a dot product exactly 0: parallel edges,
// faces at right angles, as axis-aligned pieces of a decomposition have
// them by the thousand) give a face of A - B of no area, whose normal is a
// face normal already tested. A degenerate arc crosses everything; an arc
// of no length (GaussArc::point) crosses nothing, for the same reason as
// arcs that touch: the face of A - B it could give has the normal of its
// faces to rounding.
int signOf(double x) { return (x > 0) - (x < 0); }

// The test on the signs of q's ends against p's circle (c, d) and of p's
// ends against q's circle (a, b).
bool crossesBySign(int cba, int dba, int adc, int bdc) { return cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0; }

bool crosses(const Arc& p, const Arc& q) {
    if (p.point || q.point) return false;
    if (p.degenerate || q.degenerate) return true;
    return crossesBySign(signOf(dot(q.from, p.circle)), signOf(dot(q.to, p.circle)), signOf(dot(p.from, q.circle)),
                         signOf(dot(p.to, q.circle)));
}

// A box that holds an arc on the unit sphere: the box of the spherical cap
// about the arc's middle direction through its ends (every point of the
// short arc is within the half-angle of its middle). Per coordinate, the
// cap reaches 1 when the axis is inside it and cos(angle to the axis - the
// cap's radius) otherwise. A degenerate arc, or one whose ends are nearly
// opposite (no reliable middle), gets the whole sphere's box. Padded by
// kBoxPad, far above the rounding of these few products, so that a
// crossing the exact test would find is never lost to the boxes.
struct ArcBox {
    std::array<double, 3> lo{}, hi{};
};

constexpr double kBoxPad = 1e-9;

ArcBox boxOf(const Arc& arc) {
    ArcBox box;
    const Vec3 mid = arc.from + arc.to;
    const double mid_len = length(mid);
    if (arc.degenerate || !(mid_len > 1e-3)) {
        box.lo = {-1 - kBoxPad, -1 - kBoxPad, -1 - kBoxPad};
        box.hi = {1 + kBoxPad, 1 + kBoxPad, 1 + kBoxPad};
        return box;
    }
    const Vec3 m = mid / mid_len;
    const double cos_r = std::min(1.0, dot(arc.from, m)), sin_r = std::sqrt(std::max(0.0, 1 - cos_r * cos_r));
    const std::array<double, 3> mc{m.x, m.y, m.z};
    for (size_t c = 0; c < 3; ++c) {
        const double off = std::sqrt(std::max(0.0, 1 - mc[c] * mc[c]));
        box.hi[c] = (mc[c] >= cos_r ? 1.0 : mc[c] * cos_r + off * sin_r) + kBoxPad;
        box.lo[c] = (-mc[c] >= cos_r ? -1.0 : mc[c] * cos_r - off * sin_r) - kBoxPad;
    }
    return box;
}

// The pairs (edge of A, edge of B) whose arcs' boxes overlap, sorted, by a
// sweep along x: a crossing needs overlapping boxes, and of the E_A × E_B
// pairs only O(E_A + E_B) arcs cross (the faces of A - B), so this leaves
// the exact test a short list instead of every pair, in the sweep's order.
std::vector<std::pair<uint32_t, uint32_t>> boxedPairs(const std::vector<Arc>& arcs_a, const std::vector<Arc>& arcs_b) {
    struct Item {
        ArcBox box;
        uint32_t index;
        bool of_a;
    };
    std::vector<Item> items;
    items.reserve(arcs_a.size() + arcs_b.size());
    for (size_t i = 0; i < arcs_a.size(); ++i) items.push_back({boxOf(arcs_a[i]), static_cast<uint32_t>(i), true});
    for (size_t j = 0; j < arcs_b.size(); ++j) items.push_back({boxOf(arcs_b[j]), static_cast<uint32_t>(j), false});
    std::sort(items.begin(), items.end(), [](const Item& x, const Item& y) {
        return std::tie(x.box.lo[0], x.of_a, x.index) < std::tie(y.box.lo[0], y.of_a, y.index);
    });
    // The boxes open at the sweep's place, by value (the test reads them
    // all, in a row, without a branch on its outcome).
    struct Open {
        double hi_x, lo_y, hi_y, lo_z, hi_z;
        uint32_t index;
    };
    std::vector<std::pair<uint32_t, uint32_t>> pairs;
    std::vector<Open> open_a, open_b;
    for (const Item& item : items) {
        std::vector<Open>& others = item.of_a ? open_b : open_a;
        for (size_t k = 0; k < others.size();)  // close the boxes the sweep has passed: no later item reaches them
            if (others[k].hi_x < item.box.lo[0]) others[k] = others.back(), others.pop_back();
            else ++k;
        const size_t before = pairs.size();
        pairs.resize(before + others.size());
        size_t found = before;
        for (const Open& other : others) {
            pairs[found] = item.of_a ? std::pair{item.index, other.index} : std::pair{other.index, item.index};
            found += (other.lo_y <= item.box.hi[1]) & (item.box.lo[1] <= other.hi_y) & (other.lo_z <= item.box.hi[2]) &
                     (item.box.lo[2] <= other.hi_z);
        }
        pairs.resize(found);
        (item.of_a ? open_a : open_b)
            .push_back({item.box.hi[0], item.box.lo[1], item.box.hi[1], item.box.lo[2], item.box.hi[2], item.index});
    }
    return pairs;
}

// Arc sets of at most this many pairs are paired by a double loop: the
// boxes and their sweep cost more than they save on shapes this small.
constexpr size_t kDirectPairs = 8192;

// An edge pair's axis, one way: an upper bound on its separation (from the
// edges' own ends), the edges, which way (0: the side of A's arc first), and
// the unit axis.
struct EdgeAxis {
    double bound;
    uint32_t i, j;
    uint8_t way;
    Vec3 u;
};

// The most of dot(u, w) over the unit vectors u on an arc (its short way
// from `from` to `to`): |w|'s part in the arc's plane where that part points
// into the arc, else the larger end. With c the normal of the arc's plane
// (from × to, minus the stored circle), the directions into the arc at its
// ends are c × from and to × c (each |c| long, in the plane), and the part
// of w in the plane points into the arc when it has no negative part along
// either (the part along c adds nothing to those dot products). Where
// rounding makes that test doubtful (within 1e-9 of |w| |c|, far above the
// rounding of these products) the plane part is taken, which is never less.
double arcMax(const Arc& arc, Vec3 w) {
    auto norm1 = [](Vec3 v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); };
    const Vec3 c = -arc.circle;
    const double slack = 1e-9 * norm1(w) * norm1(c);
    if (dot(w, cross(c, arc.from)) >= -slack && dot(w, cross(arc.to, c)) >= -slack)
        return length(w - c * (dot(w, c) / lengthSquared(c)));
    return std::max(dot(arc.from, w), dot(arc.to, w));
}

// A face's bound and the corner it came from, where its climb starts.
struct FaceBound {
    double value;
    uint32_t face, corner;
};

// The separating axis test's working arrays, kept from call to call on each
// thread: a broad phase makes thousands of calls, each of which would
// otherwise allocate a dozen small arrays. Each call sets what it reads.
struct Columns {
    std::vector<uint32_t> of_face, faces;  // face to column (UINT32_MAX: none); column to face
};

struct Scratch {
    std::vector<FaceBound> bounds;
    std::vector<double> at_x, at_deep;
    std::vector<uint32_t> kept_a, kept_b;
    Columns columns_a, columns_b;
    std::vector<int8_t> side_a, side_b;
    std::vector<EdgeAxis> axes;
};

Scratch& scratch() {
    thread_local Scratch s;
    return s;
}

// Arcs whose edge pairs cannot separate two solids by more than `floor`:
// every axis u of a pair lies on its A edge's arc, where A's farthest point
// along u is that edge's end e, so its separation is at most dot(u, x - e)
// for any point x of B; its most over the arc (arcMax, with x B's corner
// nearest A) bounds every pair of the edge. For B's: u on its negated arc,
// B's nearest point along u is its edge's end e, the separation at most
// dot(u, e - x) for any point x of A (its corner nearest B), and the most of
// that over the negated arc is arcMax of x - e over the arc itself. Each
// bound is also taken at the other shape's corner deepest past the best face
// of `own` (bestFace's witness: in the overlap, where x may not be) and at
// its extreme corner along the axis nearest minus the arc's middle (where
// its point nearest along the arc's axes lies), and the edge is left out
// when any is below. An arc within
// about 0.6 degrees of half a circle (|from + to|^2 <= 1e-4) is kept: a pair
// of such an arc can be read both ways (its side, at least |from + to|^2 / 2,
// may be under kSideFloor only there), and the other way is not on the arc.
// The bound is padded far above the rounding of these products and of the
// axes' own directions.
//
// Most bounds need no arcMax: every u on a short arc is a f + b t of its
// ends f and t with a, b >= 0 and a + b >= 1 (the chord between them is
// inside the sphere), so dot(u, w) is at least the larger end's value E,
// and, where E is negative, at most E. The bound is E then, exactly; and
// where E is at or above the floor the edge is kept whatever the rest of the
// arc gives. Only 0 <= E < floor (shapes apart) asks arcMax. Overlapping
// and touching pairs, whose floor is at most 0, never do.
double arcBound(const Arc& arc, Vec3 w, double floor) {
    const double ends = std::max(dot(arc.from, w), dot(arc.to, w));
    if (ends < 0 || ends >= floor) return ends;
    return arcMax(arc, w);
}

void keptArcs(const PosedShape& own, const PosedShape& other, uint32_t near, uint32_t deep, double floor,
              Scratch& work, std::vector<uint32_t>& kept) {
    std::vector<double>& at_x = work.at_x;
    std::vector<double>& at_deep = work.at_deep;
    const size_t edges = own.circles.size();
    const Vec3 x = other.corners[near];
    const double pad = 1e-9 * (own.radius + other.radius);
    // At x, an edge's ends give dot(n, x - e) for each of its two faces' unit
    // normals n, with e on both faces: each is that face's plane's signed
    // distance of x, to the rounding of the posed corners off their plane
    // (a solid's faces are exactly coplanar triangles merged), far under the
    // pad. So they are taken once per face.
    at_x.resize(own.planes.size());
    for (size_t f = 0; f < own.planes.size(); ++f) at_x[f] = own.planes[f].signedDistance(x);
    // The same at `deep`.
    at_deep.resize(own.planes.size());
    const Vec3 y = other.corners[deep];
    for (size_t f = 0; f < own.planes.size(); ++f) at_deep[f] = own.planes[f].signedDistance(y);
    kept.clear();
    for (uint32_t e = 0; e < edges; ++e) {
        if (own.circles[e].point) continue;  // it crosses no arc
        const auto [f0, f1] = own.shape->edge_faces[e];
        const Vec3 middle = own.planes[f0].n + own.planes[f1].n;
        if (!(lengthSquared(middle) > 1e-4)) {
            kept.push_back(e);
            continue;
        }
        const double ends = std::max(at_x[f0], at_x[f1]);  // arcBound's, at x
        if (ends < 0 || ends >= floor) {
            if (ends + pad < floor) continue;
        } else if (arcMax(own.arc(e), x - own.corners[own.shape->edges[e][0]]) + pad < floor) {
            continue;
        }
        if (const double at = std::max(at_deep[f0], at_deep[f1]); at < 0 && at + pad < floor) continue;
        const Vec3 end = own.corners[own.shape->edges[e][0]];
        if (arcBound(own.arc(e), other.corners[axisExtreme(other, -middle)] - end, floor) + pad < floor) continue;
        kept.push_back(e);
    }
}

// The face of `own` whose plane `other` is farthest outside of (its
// nearest corner's signed distance; the lowest face index on a tie), with
// that corner of `other` and the corner of `own` farthest along the face's
// normal. A face's separation is at most its plane's signed distance of any
// corner of `other`: first of `near` (the one nearest `own`: the faces that
// `other` lies beyond are the ones that matter, and there it is close), and
// then of each corner a read finds, which lowers the bounds of the faces near
// the one read, where it lies deep. The faces are read in falling order of
// their bounds, each by a climb on `other` from the corner its bound came
// from, until the next bound is below the best separation read: the same
// face a loop over all of them finds, from a few climbs. (A second first
// bound, at the extreme corner along the axis nearest the face's inward
// normal, cost more than the reads it saved, measured on the pieces of a
// decomposition.)
struct FaceAxis {
    uint32_t face = UINT32_MAX;
    double separation = -std::numeric_limits<double>::infinity();
    uint32_t own_corner = UINT32_MAX, other_corner = UINT32_MAX;
};


FaceAxis bestFace(const PosedShape& own, const PosedShape& other, uint32_t near, std::vector<FaceBound>& bounds) {
    using Bound = FaceBound;
    FaceAxis best;
    const size_t faces = own.planes.size();
    bounds.resize(faces);
    for (uint32_t f = 0; f < faces; ++f) {
        const Plane& p = own.planes[f];
        bounds[f] = {p.signedDistance(other.corners[near]), f, near};
    }
    auto earlier = [](const Bound& x, const Bound& y) {
        return x.value > y.value || (x.value == y.value && x.face < y.face);
    };
    // A face can still win only if its bound is above the best read, or at
    // it with a lower index (a tie goes to the lowest face): decomposition
    // pieces meet at corners that lie on several faces' planes, whose
    // bounds then tie with the touching face's separation, 0.
    auto can_win = [&](const Bound& b) {
        return b.value > best.separation || (b.value == best.separation && b.face < best.face);
    };
    while (!bounds.empty()) {
        const auto next = std::min_element(bounds.begin(), bounds.end(), earlier);
        const Bound bound = *next;
        if (!can_win(bound)) break;
        *next = bounds.back();
        bounds.pop_back();
        const uint32_t f = bound.face;
        const Plane& p = own.planes[f];
        const uint32_t corner = climbSupport(other, -p.n, bound.corner);
        const double s = p.signedDistance(other.corners[corner]);
        if (s > best.separation || (s == best.separation && f < best.face)) {
            best.separation = s;
            best.face = f;
            best.other_corner = corner;
        }
        // The corner just found is deep along this face's inward normal,
        // and so along those of the faces near it: it bounds them too. The
        // bounds that then cannot win are never read: they go, so that the
        // next search runs over the few left.
        const Vec3 deep = other.corners[corner];
        std::erase_if(bounds, [&](Bound& b) {
            if (const double at = own.planes[b.face].signedDistance(deep); at < b.value) b = {at, b.face, corner};
            return !can_win(b);
        });
    }
    if (best.face != UINT32_MAX)
        best.own_corner = climbSupport(own, own.planes[best.face].n, own.shape->polyhedron.boundary.face(best.face)[0]);
    return best;
}

}  // namespace

const SatAxis& SatResult::best(double tolerance) const {
    const SatAxis& face = face_of_a.separation >= face_of_b.separation - tolerance ? face_of_a : face_of_b;
    return face.separation >= edges.separation - tolerance ? face : edges;
}

SatResult separatingAxes(const PosedShape& a, const PosedShape& b, double stop_at) {
    SatResult r;
    r.face_of_a.kind = SatAxis::Kind::FaceOfA;
    r.face_of_b.kind = SatAxis::Kind::FaceOfB;
    r.edges.kind = SatAxis::Kind::Edges;

    // Each shape's corner nearest the other (farthest towards its centre):
    // the point the faces' and the edges' bounds are taken at.
    const uint32_t near_a = climbSupport(a, b.centre - a.centre), near_b = climbSupport(b, a.centre - b.centre);
    Scratch& work = scratch();
    const FaceAxis fa = bestFace(a, b, near_b, work.bounds);
    if (fa.face != UINT32_MAX) {
        r.face_of_a.face = fa.face;
        r.face_of_a.separation = fa.separation;
        r.face_of_a.normal = a.planes[fa.face].n;
        r.face_of_a.corner_a = fa.own_corner;
        r.face_of_a.corner_b = fa.other_corner;
        r.face_of_a.plane = a.planes[fa.face];
    }
    if (fa.separation >= stop_at) return r;
    const FaceAxis fb = bestFace(b, a, near_a, work.bounds);
    if (fb.face != UINT32_MAX) {
        r.face_of_b.face = fb.face;
        r.face_of_b.separation = fb.separation;
        r.face_of_b.normal = -b.planes[fb.face].n;
        r.face_of_b.corner_a = fb.other_corner;
        r.face_of_b.corner_b = fb.own_corner;
        r.face_of_b.plane = b.planes[fb.face];
    }
    if (fb.separation >= stop_at) return r;

    const bool solids =
        a.shape->dimension == ConvexShape::Dimension::Solid && b.shape->dimension == ConvexShape::Dimension::Solid;
    // B's arcs are to be negated wherever their ends are read.
    const size_t edges_a = a.circles.size(), edges_b = b.circles.size();
    std::vector<EdgeAxis>& axes = work.axes;
    axes.clear();
    auto propose = [&](uint32_t i, uint32_t j) {  // a pair whose arcs cross
        const Arc p = a.arc(i), q = b.arc(j);
        Vec3 axis = cross(p.edge, q.edge);
        const double len = length(axis);
        if (!(len > kParallelSine * length(p.edge) * length(q.edge))) return;
        ++r.edge_axes;
        axis = axis / len;
        // Between solids the face of A - B this pair gives has the normal
        // where the arcs cross: the one of ±axis on A's arc, on the side of
        // its ends (the other way is no face normal of A - B). A flat
        // shape's or a segment's arcs say nothing about which way is out,
        // and an arc of nearly half a circle has no reliable side: both ways
        // are tested then.
        const double side = dot(axis, p.from + p.to);
        const bool one_way = solids && std::fabs(side) > kSideFloor;
        const Vec3 first = side >= 0 ? axis : -axis;
        const Vec3 ea = a.corners[a.shape->edges[i][0]], eb = b.corners[b.shape->edges[j][0]];
        axes.push_back({dot(first, eb) - dot(first, ea), i, j, 0, first});
        if (!one_way) axes.push_back({dot(-first, eb) - dot(-first, ea), i, j, 1, -first});
    };
    const bool arcs_sound = !a.degenerate_arcs && !b.degenerate_arcs;
    // Between solids, the edges that cannot beat the faces are left out:
    // best() takes a face over them whatever they give.
    std::vector<uint32_t>&kept_a = work.kept_a, &kept_b = work.kept_b;
    if (solids && arcs_sound) {
        const double floor = std::max(fa.separation, fb.separation);
        keptArcs(a, b, near_b, fa.other_corner, floor, work, kept_a);
        keptArcs(b, a, near_a, fb.other_corner, floor, work, kept_b);
    } else {
        kept_a.resize(edges_a);
        kept_b.resize(edges_b);
        std::iota(kept_a.begin(), kept_a.end(), 0u);
        std::iota(kept_b.begin(), kept_b.end(), 0u);
    }
    if (kept_a.empty() || kept_b.empty()) {
        // No edge pair (a point has no edge, or no edge can beat the faces).
    } else if (kept_a.size() * kept_b.size() <= kDirectPairs && arcs_sound) {
        // Every pair, by tables of the signs crosses() reads: each arc's
        // circle against the other shape's (negated, for B) face normals,
        // which are the arcs' ends. The same dot products, each taken once
        // instead of once per pair, and only against the faces that end a
        // kept arc (a column each), the only ones a pair reads.
        auto columnsOf = [](const PosedShape& s, const std::vector<uint32_t>& kept, Columns& c) {
            c.of_face.assign(s.planes.size(), UINT32_MAX);
            c.faces.clear();
            for (uint32_t e : kept)
                for (uint32_t f : s.shape->edge_faces[e])
                    if (c.of_face[f] == UINT32_MAX) c.of_face[f] = static_cast<uint32_t>(c.faces.size()), c.faces.push_back(f);
        };
        const Columns &columns_a = work.columns_a, &columns_b = work.columns_b;
        columnsOf(a, kept_a, work.columns_a);
        columnsOf(b, kept_b, work.columns_b);
        const size_t width_a = columns_a.faces.size(), width_b = columns_b.faces.size();
        std::vector<int8_t>&side_a = work.side_a, &side_b = work.side_b;
        side_a.resize(kept_a.size() * width_b);
        side_b.resize(kept_b.size() * width_a);
        for (size_t k = 0; k < kept_a.size(); ++k)
            for (size_t c = 0; c < width_b; ++c)
                side_a[k * width_b + c] =
                    static_cast<int8_t>(signOf(dot(-b.planes[columns_b.faces[c]].n, a.circles[kept_a[k]].normal)));
        for (size_t k = 0; k < kept_b.size(); ++k)
            for (size_t c = 0; c < width_a; ++c)
                side_b[k * width_a + c] =
                    static_cast<int8_t>(signOf(dot(a.planes[columns_a.faces[c]].n, b.circles[kept_b[k]].normal)));
        for (size_t ka = 0; ka < kept_a.size(); ++ka) {
            const int8_t* against_a = &side_a[ka * width_b];
            const auto [a0, a1] = a.shape->edge_faces[kept_a[ka]];
            const uint32_t ca0 = columns_a.of_face[a0], ca1 = columns_a.of_face[a1];
            for (size_t kb = 0; kb < kept_b.size(); ++kb) {
                const auto [b0, b1] = b.shape->edge_faces[kept_b[kb]];
                const int cba = against_a[columns_b.of_face[b0]], dba = against_a[columns_b.of_face[b1]];
                if (cba * dba >= 0) continue;
                if (crossesBySign(cba, dba, side_b[kb * width_a + ca0], side_b[kb * width_a + ca1]))
                    propose(kept_a[ka], kept_b[kb]);
            }
        }
    } else {
        std::vector<Arc> some_a, some_b;
        for (uint32_t i : kept_a) some_a.push_back(a.arc(i));
        for (uint32_t j : kept_b) some_b.push_back(negated(b.arc(j)));
        for (const auto& [ka, kb] : boxedPairs(some_a, some_b))
            if (crosses(some_a[ka], some_b[kb])) propose(kept_a[ka], kept_b[kb]);
    }
    // Each axis's separation is the support function's, read by two climbs;
    // the edges' own ends bound it from above (a corner of B and one of A:
    // the least of B's and the most of A's along it are no farther in, and
    // the climbs' dot products are these same ones), and for a pair that
    // crosses it is that bound, so the axes are read in falling order of
    // their bounds until the next bound is below the best separation read:
    // the few climbs give the largest separation of all the axes. On a tie
    // the first in (edge of A, edge of B, way) order wins, as a double loop
    // would have it.
    auto earlier = [](const EdgeAxis& x, const EdgeAxis& y) {
        return x.bound > y.bound || (x.bound == y.bound && std::tie(x.i, x.j, x.way) < std::tie(y.i, y.j, y.way));
    };
    uint8_t best_way = 0;
    while (!axes.empty()) {
        const auto next = std::min_element(axes.begin(), axes.end(), earlier);
        const EdgeAxis axis = *next;
        // The rest cannot win (a tie goes to the first in that order).
        if (axis.bound < r.edges.separation ||
            (axis.bound == r.edges.separation &&
             std::tie(axis.i, axis.j, axis.way) > std::tie(r.edges.edge_a, r.edges.edge_b, best_way)))
            break;
        *next = axes.back();
        axes.pop_back();
        const uint32_t ca = climbSupport(a, axis.u, a.shape->edges[axis.i][0]);
        const uint32_t cb = climbSupport(b, -axis.u, b.shape->edges[axis.j][0]);
        const double s = dot(axis.u, b.corners[cb]) - dot(axis.u, a.corners[ca]);
        if (s > r.edges.separation ||
            (s == r.edges.separation &&
             std::tie(axis.i, axis.j, axis.way) < std::tie(r.edges.edge_a, r.edges.edge_b, best_way))) {
            r.edges.separation = s;
            r.edges.edge_a = axis.i;
            r.edges.edge_b = axis.j;
            r.edges.normal = axis.u;
            r.edges.corner_a = ca;
            r.edges.corner_b = cb;
            best_way = axis.way;
        }
    }
    if (r.edges.edge_a != UINT32_MAX) {
        const std::array<uint32_t, 2>& ea = a.shape->edges[r.edges.edge_a];
        const std::array<uint32_t, 2>& eb = b.shape->edges[r.edges.edge_b];
        r.edges.segment_a = {a.corners[ea[0]], a.corners[ea[1]]};
        r.edges.segment_b = {b.corners[eb[0]], b.corners[eb[1]]};
    }
    return r;
}

}  // namespace solidkit
