// The separating axis test: face normals of A and of B, and edge pairs that
// pass the Gauss-map test, each separation read from the support function.
#include "core/contact/sat.h"

#include <cmath>
#include <initializer_list>
#include <vector>

namespace solidkit {
namespace {

// Edge pairs closer to parallel than this (sine of their angle) give no axis.
constexpr double kParallelSine = 1e-8;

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

    uint32_t warm = 0;
    for (size_t f = 0; f < a.planes.size(); ++f) {
        const Plane& p = a.planes[f];
        warm = climbSupport(b, -p.n, warm);
        const double s = p.signedDistance(b.corners[warm]);
        if (s > r.face_of_a.separation) {
            r.face_of_a.separation = s;
            r.face_of_a.face = static_cast<uint32_t>(f);
            r.face_of_a.normal = p.n;
            r.face_of_a.corner_b = warm;
        }
    }
    if (r.face_of_a.face != UINT32_MAX)
        r.face_of_a.corner_a =
            climbSupport(a, r.face_of_a.normal, a.shape->polyhedron.boundary.face(r.face_of_a.face)[0]);

    warm = 0;
    for (size_t f = 0; f < b.planes.size(); ++f) {
        const Plane& p = b.planes[f];
        warm = climbSupport(a, -p.n, warm);
        const double s = p.signedDistance(a.corners[warm]);
        if (s > r.face_of_b.separation) {
            r.face_of_b.separation = s;
            r.face_of_b.face = static_cast<uint32_t>(f);
            r.face_of_b.normal = -p.n;
            r.face_of_b.corner_a = warm;
        }
    }
    if (r.face_of_b.face != UINT32_MAX)
        r.face_of_b.corner_b =
            climbSupport(b, r.face_of_b.normal * -1.0, b.shape->polyhedron.boundary.face(r.face_of_b.face)[0]);

    const std::vector<Arc> arcs_a = arcsOf(a, false), arcs_b = arcsOf(b, true);
    for (size_t i = 0; i < arcs_a.size(); ++i) {
        const Arc& p = arcs_a[i];
        const uint32_t start_a = a.shape->edges[i][0];
        for (size_t j = 0; j < arcs_b.size(); ++j) {
            const Arc& q = arcs_b[j];
            if (!crosses(p, q)) continue;
            Vec3 axis = cross(p.edge, q.edge);
            const double len = length(axis);
            if (!(len > kParallelSine * length(p.edge) * length(q.edge))) continue;
            ++r.edge_axes;
            axis = axis / len;
            // Both ways along the axis: out of A is the one that matters for
            // solids (the other only gives a lower separation), but a flat
            // shape's edge points say nothing about which way is out.
            for (const Vec3 u : {axis, -axis}) {
                const uint32_t ca = climbSupport(a, u, start_a);
                const uint32_t cb = climbSupport(b, -u, b.shape->edges[j][0]);
                const double s = dot(u, b.corners[cb]) - dot(u, a.corners[ca]);
                if (s > r.edges.separation) {
                    r.edges.separation = s;
                    r.edges.edge_a = static_cast<uint32_t>(i);
                    r.edges.edge_b = static_cast<uint32_t>(j);
                    r.edges.normal = u;
                    r.edges.corner_a = ca;
                    r.edges.corner_b = cb;
                }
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
