// The separating axis test: face normals of A and of B, and edge pairs that
// pass the Gauss-map test, each separation read from the support function.
#include "core/contact/sat.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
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

// An edge's arc on the Gauss map: the normals of its two faces, the normal
// of the arc's great circle, and the edge itself.
struct Arc {
    Vec3 from, to, circle, edge;
    bool degenerate = false;  // a segment's edge (no faces) or a flat polygon's (opposite faces): no arc to test
};

std::vector<Arc> arcsOf(const PosedShape& s, bool negate) {
    const ConvexShape& shape = *s.shape;
    std::vector<Arc> arcs(shape.edges.size());
    for (size_t e = 0; e < shape.edges.size(); ++e) {
        // A segment's edge bounds no face: zero normals, an arc that crosses
        // every other (all products 0), so its pairs are all tested. A flat
        // polygon's edges bound its front and back, whose normals are
        // opposite: their circle is the zero vector too, with the same effect.
        const std::array<uint32_t, 2>& f = shape.edge_faces[e];
        Vec3 n0 = f[0] == UINT32_MAX ? Vec3{} : s.planes[f[0]].n, n1 = f[1] == UINT32_MAX ? Vec3{} : s.planes[f[1]].n;
        if (negate) n0 = -n0, n1 = -n1;
        const Vec3 circle = cross(n1, n0);
        arcs[e] = {n0, n1, circle, s.corners[shape.edges[e][1]] - s.corners[shape.edges[e][0]],
                   circle.x == 0 && circle.y == 0 && circle.z == 0};
    }
    return arcs;
}

// Whether arc p (A's) and arc q (B's, negated) cross on the unit sphere:
// q's ends strictly on opposite sides of p's circle, p's ends strictly on
// opposite sides of q's, and the crossing in the hemisphere of both (not its
// antipode). Arcs that only touch (a product exactly 0: parallel edges,
// faces at right angles, as axis-aligned pieces of a decomposition have
// them by the thousand) give a face of A - B of no area, whose normal is a
// face normal already tested. A degenerate arc crosses everything.
bool crosses(const Arc& p, const Arc& q) {
    if (p.degenerate || q.degenerate) return true;
    const double cba = dot(q.from, p.circle), dba = dot(q.to, p.circle);
    const double adc = dot(p.from, q.circle), bdc = dot(p.to, q.circle);
    return cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0;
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

// The face of `own` whose plane `other` is farthest outside of (its
// nearest corner's signed distance; the lowest face index on a tie), with
// that corner of `other` and the corner of `own` farthest along the face's
// normal. The faces are visited in the shape's face_order, each climb on
// `other` starting where its neighbour face's ended.
struct FaceAxis {
    uint32_t face = UINT32_MAX;
    double separation = -std::numeric_limits<double>::infinity();
    uint32_t own_corner = UINT32_MAX, other_corner = UINT32_MAX;
};

FaceAxis bestFace(const PosedShape& own, const PosedShape& other) {
    FaceAxis best;
    const ConvexShape& shape = *own.shape;
    std::vector<uint32_t> nearest(own.planes.size());
    for (uint32_t f : shape.face_order) {
        const Plane& p = own.planes[f];
        const uint32_t from = shape.face_parent[f];
        nearest[f] = climbSupport(other, -p.n, from == f ? 0 : nearest[from]);
        const double s = p.signedDistance(other.corners[nearest[f]]);
        if (s > best.separation || (s == best.separation && f < best.face)) {
            best.separation = s;
            best.face = f;
            best.other_corner = nearest[f];
        }
    }
    if (best.face != UINT32_MAX)
        best.own_corner = climbSupport(own, own.planes[best.face].n, shape.polyhedron.boundary.face(best.face)[0]);
    return best;
}

}  // namespace

const SatAxis& SatResult::best(double tolerance) const {
    const SatAxis& face = face_of_a.separation >= face_of_b.separation - tolerance ? face_of_a : face_of_b;
    return face.separation >= edges.separation - tolerance ? face : edges;
}

SatResult separatingAxes(const PosedShape& a, const PosedShape& b) {
    SatResult r;
    r.face_of_a.kind = SatAxis::Kind::FaceOfA;
    r.face_of_b.kind = SatAxis::Kind::FaceOfB;
    r.edges.kind = SatAxis::Kind::Edges;

    const FaceAxis fa = bestFace(a, b), fb = bestFace(b, a);
    if (fa.face != UINT32_MAX) {
        r.face_of_a.face = fa.face;
        r.face_of_a.separation = fa.separation;
        r.face_of_a.normal = a.planes[fa.face].n;
        r.face_of_a.corner_a = fa.own_corner;
        r.face_of_a.corner_b = fa.other_corner;
    }
    if (fb.face != UINT32_MAX) {
        r.face_of_b.face = fb.face;
        r.face_of_b.separation = fb.separation;
        r.face_of_b.normal = -b.planes[fb.face].n;
        r.face_of_b.corner_a = fb.other_corner;
        r.face_of_b.corner_b = fb.own_corner;
    }

    const bool solids =
        a.shape->dimension == ConvexShape::Dimension::Solid && b.shape->dimension == ConvexShape::Dimension::Solid;
    const std::vector<Arc> arcs_a = arcsOf(a, false), arcs_b = arcsOf(b, true);
    for (const auto& [i, j] : boxedPairs(arcs_a, arcs_b)) {
        const Arc& p = arcs_a[i];
        const Arc& q = arcs_b[j];
        if (!crosses(p, q)) continue;
        Vec3 axis = cross(p.edge, q.edge);
        const double len = length(axis);
        if (!(len > kParallelSine * length(p.edge) * length(q.edge))) continue;
        ++r.edge_axes;
        axis = axis / len;
        // Between solids the face of A - B this pair gives has the normal
        // where the arcs cross: the one of ±axis on A's arc, on the side of
        // its ends (the other way is no face normal of A - B). A flat
        // shape's or a segment's arcs say nothing about which way is out,
        // and an arc of nearly half a circle has no reliable side: both ways
        // are tested then. The largest separation wins; on a tie the first
        // pair in the order of a double loop over A's edges and then B's, as
        // the sweep's order is not that.
        const double side = dot(axis, p.from + p.to);
        const bool one_way = solids && std::fabs(side) > kSideFloor;
        for (const Vec3 u : {side >= 0 ? axis : -axis, side >= 0 ? -axis : axis}) {
            if (one_way && dot(u, p.from + p.to) < 0) break;
            const uint32_t ca = climbSupport(a, u, a.shape->edges[i][0]);
            const uint32_t cb = climbSupport(b, -u, b.shape->edges[j][0]);
            const double s = dot(u, b.corners[cb]) - dot(u, a.corners[ca]);
            if (s > r.edges.separation ||
                (s == r.edges.separation && std::pair{i, j} < std::pair{r.edges.edge_a, r.edges.edge_b})) {
                r.edges.separation = s;
                r.edges.edge_a = i;
                r.edges.edge_b = j;
                r.edges.normal = u;
                r.edges.corner_a = ca;
                r.edges.corner_b = cb;
            }
        }
    }
    if (r.face_of_a.face != UINT32_MAX) r.face_of_a.plane = a.planes[r.face_of_a.face];
    if (r.face_of_b.face != UINT32_MAX) r.face_of_b.plane = b.planes[r.face_of_b.face];
    if (r.edges.edge_a != UINT32_MAX) {
        const std::array<uint32_t, 2>& ea = a.shape->edges[r.edges.edge_a];
        const std::array<uint32_t, 2>& eb = b.shape->edges[r.edges.edge_b];
        r.edges.segment_a = {a.corners[ea[0]], a.corners[ea[1]]};
        r.edges.segment_b = {b.corners[eb[0]], b.corners[eb[1]]};
    }
    return r;
}

}  // namespace solidkit
