// Contact: GJK for the distance, SAT for the depth and the axis, and the
// manifold clipped from the reference and incident faces.
#include "core/contact/contact.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <tuple>
#include <utility>

namespace solidkit {
namespace {

double largestColumn(const Mat3& m) {
    double best = 0;  // of the squared lengths: one root, the same value (the root is monotone and correctly rounded)
    for (int c = 0; c < 3; ++c) best = std::max(best, lengthSquared(Vec3{m[0][c], m[1][c], m[2][c]}));
    return std::sqrt(best);
}

// Cuts a convex polygon to its part with dot(normal, x) <= offset
// (Sutherland-Hodgman), through `scratch` (so that a polygon clipped by
// several planes is copied between two buffers, not allocated for each).
void clip(std::vector<Vec3>& polygon, Vec3 normal, double offset, std::vector<Vec3>& scratch) {
    scratch.clear();
    for (size_t i = 0; i < polygon.size(); ++i) {
        const Vec3 p = polygon[i], q = polygon[(i + 1) % polygon.size()];
        const double sp = dot(normal, p) - offset, sq = dot(normal, q) - offset;
        if (sp <= 0) scratch.push_back(p);
        if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) scratch.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    polygon.swap(scratch);
}

// Ericson's closest points of segments p0-p1 and q0-q1 (Real-Time Collision
// Detection, 5.1.9).
std::pair<Vec3, Vec3> closestOfSegments(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1) {
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
    double s = 0, t = 0;
    if (!(a > 0) && !(e > 0)) return {p0, q0};
    if (!(a > 0)) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = dot(d1, r);
        if (!(e > 0)) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = dot(d1, d2), denom = a * e - b * b;
            s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return {p0 + d1 * s, q0 + d2 * t};
}

// The manifold's kind from its corners: corners within twice the tolerance
// of one kept before are one; one corner is a point; corners within twice
// the tolerance of the line through the two farthest apart are a segment
// (those two); else a polygon, turned counter-clockwise about `normal`.
// Twice: the clip that made them has the tolerance as its slack, so a
// contact along an edge comes out as a sliver up to that wide.
// The corners come in m.points and m.separations, and are settled there.
ContactManifold finish(ContactManifold m, Vec3 normal, double clip_slack) {
    const double tolerance = 2 * clip_slack, tolerance2 = tolerance * tolerance;  // compared with squared lengths
    size_t kept = 0;  // the corners kept so far, moved down in place
    for (size_t i = 0; i < m.points.size(); ++i) {
        bool repeat = false;
        for (size_t k = 0; k < kept; ++k) repeat = repeat || lengthSquared(m.points[i] - m.points[k]) <= tolerance2;
        if (repeat) continue;
        m.points[kept] = m.points[i];
        m.separations[kept] = m.separations[i];
        ++kept;
    }
    m.points.resize(kept);
    m.separations.resize(kept);
    if (m.points.size() <= 1) {
        m.kind = ContactManifold::Kind::Point;
        return m;
    }
    size_t bi = 0, bj = 1;
    double far2 = -1;
    for (size_t i = 0; i < m.points.size(); ++i)
        for (size_t j = i + 1; j < m.points.size(); ++j)
            if (const double d2 = lengthSquared(m.points[j] - m.points[i]); d2 > far2) far2 = d2, bi = i, bj = j;
    const Vec3 axis = (m.points[bj] - m.points[bi]) / std::sqrt(far2);
    bool collinear = true;
    for (const Vec3& p : m.points) {
        const Vec3 off = p - m.points[bi];
        collinear = collinear && lengthSquared(off - axis * dot(off, axis)) <= tolerance2;
    }
    if (collinear) {
        m.kind = ContactManifold::Kind::Segment;
        m.points = {m.points[bi], m.points[bj]};
        m.separations = {m.separations[bi], m.separations[bj]};
        return m;
    }
    m.kind = ContactManifold::Kind::Polygon;
    Vec3 area;
    for (size_t i = 0; i < m.points.size(); ++i) area += cross(m.points[i], m.points[(i + 1) % m.points.size()]);
    if (dot(area, normal) < 0) {
        std::reverse(m.points.begin(), m.points.end());
        std::reverse(m.separations.begin(), m.separations.end());
    }
    return m;
}

ContactManifold pointManifold(Vec3 point_a, Vec3 point_b, double separation) {
    ContactManifold m;
    m.points = {(point_a + point_b) * 0.5};
    m.separations = {separation};
    return m;
}

// Reference face (the axis's face) and incident face (the other shape's
// face most against the reference normal), the way engines clip them
// (slide 24). Overlapping: the incident face clipped by the reference
// face's side planes and then by its plane (what is within the tolerance of
// it or below it). Touching or apart: the incident face's feature nearest
// the reference plane (its corners within the tolerance of the nearest: a
// corner, an edge or the face) clipped by the side planes; clipping a
// sloping face by a plane moved out by the tolerance would turn a corner
// that touches into a polygon the size of the tolerance.
ContactManifold faceManifold(const PosedShape& a, const PosedShape& b, const SatAxis& axis, bool overlapping,
                             double tolerance) {
    const bool on_a = axis.kind == SatAxis::Kind::FaceOfA;
    const PosedShape& ref = on_a ? a : b;
    const PosedShape& inc = on_a ? b : a;
    const Plane& plane = ref.planes[axis.face];
    const Vec3 n = plane.n;

    // The incident face is the one most against n among the faces at the
    // incident shape's deepest corner along -n (the axis's witness), so the
    // feature nearest the reference face is on it; of all faces, the one
    // most against n can lie elsewhere when the corner's Gauss-map region
    // is long and thin.
    // A segment or a point has no face: its corners stand for it.
    const uint32_t deepest = on_a ? axis.corner_b : axis.corner_a;
    const PolygonMesh& faces = inc.shape->polyhedron.boundary;
    std::vector<Vec3> polygon;
    if (faces.faceCount() == 0) {
        polygon = inc.corners;
    } else {
        size_t incident = SIZE_MAX;
        for (size_t g = 0; g < faces.faceCount(); ++g) {
            const std::span<const uint32_t> f = faces.face(g);
            if (std::find(f.begin(), f.end(), deepest) == f.end()) continue;
            if (incident == SIZE_MAX || dot(inc.planes[g].n, n) < dot(inc.planes[incident].n, n)) incident = g;
        }
        if (incident == SIZE_MAX) return {};
        polygon.reserve(faces.face(incident).size() + 4);  // and the corners clipping adds
        for (uint32_t v : faces.face(incident)) polygon.push_back(inc.corners[v]);
    }

    if (!overlapping) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const Vec3& x : polygon) nearest = std::min(nearest, plane.signedDistance(x));
        // The corners within the tolerance of the nearest are one run about
        // the face (it is convex); start the run after a corner outside it.
        const size_t k = polygon.size();
        auto near = [&](size_t i) { return plane.signedDistance(polygon[i % k]) <= nearest + tolerance; };
        size_t first = 0;
        while (first < k && near(first)) ++first;
        if (first < k) {
            std::vector<Vec3> run;
            for (size_t i = first + 1; i <= first + k; ++i)
                if (near(i)) run.push_back(polygon[i % k]);
            polygon = std::move(run);
        }
    }

    const std::span<const uint32_t> face = ref.shape->polyhedron.boundary.face(axis.face);
    std::vector<Vec3> scratch;
    scratch.reserve(polygon.size() + face.size() + 1);
    for (size_t i = 0; i < face.size() && !polygon.empty(); ++i) {
        const Vec3 p = ref.corners[face[i]], q = ref.corners[face[(i + 1) % face.size()]];
        const Vec3 side = normalized(cross(q - p, n));
        clip(polygon, side, dot(side, p) + tolerance, scratch);
    }
    if (overlapping && !polygon.empty()) clip(polygon, n, -plane.d + tolerance, scratch);

    ContactManifold m;
    m.points.reserve(polygon.size());
    m.separations.reserve(polygon.size());
    for (const Vec3& x : polygon) {
        const double s = plane.signedDistance(x);
        m.points.push_back(x - n * (s * 0.5));
        m.separations.push_back(s);
    }
    return finish(std::move(m), axis.normal, tolerance);
}

std::pair<Vec3, Vec3> edgeWitnesses(const PosedShape& a, const PosedShape& b, const SatAxis& axis) {
    const std::array<uint32_t, 2>& ea = a.shape->edges[axis.edge_a];
    const std::array<uint32_t, 2>& eb = b.shape->edges[axis.edge_b];
    return closestOfSegments(a.corners[ea[0]], a.corners[ea[1]], b.corners[eb[0]], b.corners[eb[1]]);
}

// The witnesses of a touching or overlapping axis: B's deepest corner and
// its projection on A's face, A's deepest corner and its projection on
// B's, or the nearest points of the two edges.
std::pair<Vec3, Vec3> witnesses(const PosedShape& a, const PosedShape& b, const SatAxis& axis) {
    switch (axis.kind) {
        case SatAxis::Kind::FaceOfA: {
            const Vec3 pb = b.corners[axis.corner_b];
            return {pb - axis.normal * axis.separation, pb};
        }
        case SatAxis::Kind::FaceOfB: {
            const Vec3 pa = a.corners[axis.corner_a];
            return {pa, pa + axis.normal * axis.separation};
        }
        case SatAxis::Kind::Edges: return edgeWitnesses(a, b, axis);
    }
    return {};
}

ContactManifold axisManifold(const PosedShape& a, const PosedShape& b, const SatAxis& axis, bool overlapping,
                             double tolerance) {
    if (axis.kind != SatAxis::Kind::Edges) {
        ContactManifold m = faceManifold(a, b, axis, overlapping, tolerance);
        if (!m.points.empty()) return m;
    }
    const auto [pa, pb] = witnesses(a, b, axis);
    return pointManifold(pa, pb, axis.separation);
}

// Apart shapes whose closest features are not a face: the corners of each
// within the tolerance of its extreme along the normal. Two parallel edges
// overlap in a segment; anything else touches at the closest points.
ContactManifold featureManifold(const PosedShape& a, const PosedShape& b, Vec3 normal, Vec3 closest_a,
                                Vec3 closest_b, double distance, double tolerance) {
    auto extreme = [&](const PosedShape& s, Vec3 direction) {
        double top = -std::numeric_limits<double>::infinity();
        for (const Vec3& p : s.corners) top = std::max(top, dot(direction, p));
        std::vector<Vec3> feature;
        for (const Vec3& p : s.corners)
            if (dot(direction, p) >= top - tolerance) feature.push_back(p);
        return feature;
    };
    const std::vector<Vec3> fa = extreme(a, normal), fb = extreme(b, -normal);
    if (fa.size() == 2 && fb.size() == 2) {
        const Vec3 da = fa[1] - fa[0], db = fb[1] - fb[0];
        const double longer = std::max(length(da), length(db));
        if (longer > 0 && length(cross(da, db)) / longer <= tolerance) {
            const Vec3 u = normalized(da);
            const double a0 = std::min(dot(u, fa[0]), dot(u, fa[1])), a1 = std::max(dot(u, fa[0]), dot(u, fa[1]));
            const double b0 = std::min(dot(u, fb[0]), dot(u, fb[1])), b1 = std::max(dot(u, fb[0]), dot(u, fb[1]));
            const double lo = std::max(a0, b0), hi = std::min(a1, b1);
            if (hi - lo > tolerance) {
                auto on_a = [&](double t) { return fa[0] + u * (t - dot(u, fa[0])); };
                const Vec3 mid = normal * (distance * 0.5);
                ContactManifold m;
                m.kind = ContactManifold::Kind::Segment;
                m.points = {on_a(lo) + mid, on_a(hi) + mid};
                m.separations = {distance, distance};
                return m;
            }
        }
    }
    return pointManifold(closest_a, closest_b, distance);
}

}  // namespace

double contactTolerance(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                        double rel_tol) {
    return rel_tol * std::max(a.diagonal * largestColumn(pose_a.linear), b.diagonal * largestColumn(pose_b.linear));
}

Contact contact(const ConvexShape& a, const AffineMap& pose_a, const ConvexShape& b, const AffineMap& pose_b,
                const ContactOptions& options) {
    return contact(posed(a, pose_a), posed(b, pose_b), options);
}

Contact contact(const PosedShape& pa, const PosedShape& pb, const ContactOptions& options) {
    return *contactWithin(pa, pb, std::numeric_limits<double>::infinity(), options);
}

std::optional<Contact> contactWithin(const PosedShape& pa, const PosedShape& pb, double gap,
                                     const ContactOptions& options) {
    const ConvexShape &a = *pa.shape, &b = *pb.shape;
    const AffineMap &pose_a = pa.pose, &pose_b = pb.pose;
    Contact c;
    c.tolerance = contactTolerance(a, pose_a, b, pose_b, options.rel_tol);
    const double tol = c.tolerance;

    const GjkResult g = gjkDistance(a, pose_a, b, pose_b, tol, gap);
    if (g.proved_apart) return std::nullopt;
    c.gjk_iterations = g.iterations;
    c.gjk_exhausted = g.exhausted;
    // No axis separates the shapes by more than their distance, which GJK
    // bounds from above. Apart: once a face reaches that distance less the
    // tolerance, best() would choose it (or a face before it) over any axis
    // still to read, so the separating axis test stops there. Within
    // tolerance: once a face shows them touching (a separation of at least
    // minus the tolerance) they touch, whatever the rest say, and that face
    // is the axis; the axes not read could separate them by at most twice
    // the tolerance more. Touching pieces of a decomposition meet face to
    // face, and so most of their edge pairs go unread.
    const double stop_at = g.within_tolerance ? -tol : g.distance - tol;
    const SatResult sat = separatingAxes(pa, pb, stop_at);
    c.axis = sat.best(tol);

    // GJK's |v| is a point of A - B, so within_tolerance proves touching
    // or overlap; its "apart" is an upper bound that a stalled loop can
    // leave above the distance, so between two solids (whose axes are every
    // face normal of A - B) the separating axis test has the last word
    // there: no axis separating them by more than -tolerance proves overlap.
    const bool solids = a.dimension == ConvexShape::Dimension::Solid && b.dimension == ConvexShape::Dimension::Solid;
    if (!g.within_tolerance && (!solids || c.axis.separation >= -tol)) {
        c.state = Contact::State::Apart;
        c.distance = g.distance;
        c.normal = (g.closest_b - g.closest_a) / g.distance;
        c.point_a = g.closest_a;
        c.point_b = g.closest_b;
        // The distance is along a face of A - B exactly when the best axis
        // reaches it; else the closest features are corners or edges.
        if (c.axis.separation >= c.distance - tol)
            c.manifold = axisManifold(pa, pb, c.axis, false, tol);
        else
            c.manifold = featureManifold(pa, pb, c.normal, g.closest_a, g.closest_b, c.distance, tol);
        return c;
    }
    if (!(c.axis.separation > -std::numeric_limits<double>::infinity())) {
        // No axis at all: two points, or segments on one line, that meet
        // (A - B has no volume and no face). They touch where they meet.
        c.state = Contact::State::Touching;
        const Vec3 between = pb.centre - pa.centre;
        c.normal = lengthSquared(between) > 0 ? normalized(between) : Vec3{0, 0, 1};
        c.point_a = c.point_b = (pa.centre + pb.centre) * 0.5;
        c.manifold = pointManifold(c.point_a, c.point_b, 0.0);
        return c;
    }
    c.state = c.axis.separation >= -tol ? Contact::State::Touching : Contact::State::Overlapping;
    c.depth = c.state == Contact::State::Overlapping ? -c.axis.separation : 0.0;
    c.normal = c.axis.normal;
    std::tie(c.point_a, c.point_b) = witnesses(pa, pb, c.axis);
    c.manifold = axisManifold(pa, pb, c.axis, c.state == Contact::State::Overlapping, tol);
    return c;
}

}  // namespace solidkit
