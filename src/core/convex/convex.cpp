// Convex polyhedron queries. Plane clipping for rays and segments (the talk
// Interaction With 3D Geometry, slides 22-23: front-facing planes move the
// entry forward, back-facing ones the exit back), Newell normals for face
// planes, and a walk over the face graph for the outside-distance check.
#include "core/convex/convex.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/base/csr.h"
#include "core/base/summation.h"
#include "core/exact/predicates.h"
#include "core/spatial/distance.h"

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Twice the vector area of a polygon (Newell), about its first corner.
Vec3 newell(std::span<const Vec3> positions, std::span<const uint32_t> face) {
    const Vec3 o = positions[face[0]];
    Vec3 n;
    for (size_t i = 0; i < face.size(); ++i) {
        const Vec3 a = positions[face[i]] - o;
        const Vec3 b = positions[face[(i + 1) % face.size()]] - o;
        n += cross(a, b);
    }
    return n;
}

Vec3 cornerCentroid(const ConvexPolyhedron& c) {
    Vec3 s;
    for (const Vec3& v : c.vertices()) s += v;
    return c.vertices().empty() ? s : s / static_cast<double>(c.vertices().size());
}

// Clips the line origin + t·direction to the planes' negative sides on [t0, t1];
// `entry` is the face that last raised t0 (UINT32_MAX if none did).
bool clipLine(const ConvexPolyhedron& c, Vec3 origin, Vec3 direction, double& t0, double& t1, uint32_t& entry) {
    entry = UINT32_MAX;
    for (size_t f = 0; f < c.planes.size(); ++f) {
        const Plane& p = c.planes[f];
        const double dist = p.signedDistance(origin);
        const double denom = dot(p.n, direction);
        if (denom == 0) {
            if (dist > 0) return false;  // parallel, outside this plane
            continue;
        }
        const double t = -dist / denom;
        if (denom < 0) {  // front-facing: entering
            if (t > t0) t0 = t, entry = static_cast<uint32_t>(f);
        } else if (t < t1) {
            t1 = t;
        }
        if (!(t0 <= t1)) return false;
    }
    return true;
}

}  // namespace

Plane facePlane(std::span<const Vec3> positions, std::span<const uint32_t> face) {
    assert(face.size() >= 3);
    // The normal of the fan triangle (corner 0, i, i + 1) with the largest
    // area, its cross product exact: a hull face can be a sliver (its corners
    // collinear to rounding but not exactly), whose floating-point normal can
    // point anywhere and put hull points far outside the plane.
    const Vec3 a = positions[face[0]];
    size_t best = 1;
    double best_area = -1;
    for (size_t i = 1; i + 1 < face.size(); ++i) {
        const double area2 = length(cross(positions[face[i]] - a, positions[face[i + 1]] - a));
        if (area2 > best_area) best_area = area2, best = i;
    }
    Vec3 n = exactCross(a, positions[face[best]], positions[face[best + 1]]);
    if (n.x == 0 && n.y == 0 && n.z == 0) n = newell(positions, face);  // every fan triangle exactly collinear
    n = normalized(n);
    double top = -kInf;
    for (uint32_t v : face) top = std::max(top, dot(n, positions[v]));
    return {n, -top};
}

std::vector<Triangle> triangulateFaces(const PolygonMesh& boundary) {
    std::vector<Triangle> out;
    out.reserve(boundary.corners.size());
    for (size_t f = 0; f < boundary.faceCount(); ++f) {
        const std::span<const uint32_t> face = boundary.face(f);
        size_t low = 0;
        for (size_t i = 1; i < face.size(); ++i)
            if (lexLess(boundary.positions[face[i]], boundary.positions[face[low]])) low = i;
        const size_t k = face.size();
        for (size_t i = 1; i + 1 < k; ++i)
            out.push_back({face[low], face[(low + i) % k], face[(low + i + 1) % k]});
    }
    return out;
}

double maxPlaneDistance(const ConvexPolyhedron& c, Vec3 p) {
    double worst = -kInf;
    for (const Plane& plane : c.planes) worst = std::max(worst, plane.signedDistance(p));
    return worst;
}

double distanceToConvex(const ConvexPolyhedron& c, Vec3 p) {
    if (!(maxPlaneDistance(c, p) > 0)) return 0.0;
    // Every face, not only those p is above: a point on one face (its
    // distance there 0) can be above a neighbour by a rounding error, and the
    // neighbour alone would give the distance to the wrong face.
    double best = kInf;
    for (size_t f = 0; f < c.planes.size(); ++f) {
        const std::span<const uint32_t> face = c.boundary.face(f);
        const Vec3 a = c.boundary.positions[face[0]];
        for (size_t k = 1; k + 1 < face.size(); ++k)
            best = std::min(best, pointTriangleDistanceSquared(p, a, c.boundary.positions[face[k]], c.boundary.positions[face[k + 1]]));
    }
    return std::sqrt(best);
}

bool contains(const ConvexPolyhedron& c, Vec3 p, double tolerance) {
    for (const Plane& plane : c.planes)
        if (!(plane.signedDistance(p) <= tolerance)) return false;
    return true;
}

double volume(const ConvexPolyhedron& c) {
    const Vec3 o = cornerCentroid(c);
    const std::vector<Vec3>& v = c.vertices();
    CompensatedSum sum;
    for (size_t f = 0; f < c.boundary.faceCount(); ++f) {
        const std::span<const uint32_t> face = c.boundary.face(f);
        const Vec3 a = v[face[0]] - o;
        for (size_t i = 1; i + 1 < face.size(); ++i) sum.add(dot(a, cross(v[face[i]] - o, v[face[i + 1]] - o)));
    }
    return sum.value() / 6;
}

double area(const ConvexPolyhedron& c) {
    CompensatedSum sum;
    for (size_t f = 0; f < c.boundary.faceCount(); ++f) sum.add(length(newell(c.vertices(), c.boundary.face(f))));
    return sum.value() / 2;
}

uint32_t support(const ConvexPolyhedron& c, Vec3 direction) {
    const std::vector<Vec3>& v = c.vertices();
    assert(!v.empty());
    uint32_t best = 0;
    double top = dot(v[0], direction);
    for (size_t i = 1; i < v.size(); ++i) {
        const double h = dot(v[i], direction);
        if (h > top) top = h, best = static_cast<uint32_t>(i);
    }
    return best;
}

std::optional<ConvexRayHit> raycast(const ConvexPolyhedron& c, Vec3 origin, Vec3 direction, double t_min, double t_max) {
    double t0 = t_min, t1 = t_max;
    uint32_t entry;
    if (!clipLine(c, origin, direction, t0, t1, entry)) return std::nullopt;
    ConvexRayHit hit;
    hit.t = t0;
    if (entry == UINT32_MAX) {
        hit.starts_inside = true;
    } else {
        hit.face = entry;
        hit.normal = c.planes[entry].n;
    }
    return hit;
}

std::optional<SegmentClip> clipSegment(const ConvexPolyhedron& c, Vec3 a, Vec3 b) {
    double t0 = 0, t1 = 1;
    uint32_t entry;
    if (!clipLine(c, a, b - a, t0, t1, entry)) return std::nullopt;
    return SegmentClip{t0, t1};
}

size_t countOutside(const ConvexPolyhedron& c, std::span<const Vec3> points) {
    const std::vector<Vec3>& v = c.vertices();
    size_t outside = 0;
    for (const Vec3& p : points)
        for (size_t f = 0; f < c.boundary.faceCount(); ++f) {
            const std::span<const uint32_t> face = c.boundary.face(f);
            if (orient3d(v[face[0]], v[face[1]], v[face[2]], p) > 0) {
                ++outside;
                break;
            }
        }
    return outside;
}

double maxOutsideDistance(const ConvexPolyhedron& c, std::span<const Vec3> points) {
    const PolygonMesh& m = c.boundary;
    const size_t nf = c.faceCount();
    const Vec3 centre = cornerCentroid(c);
    // Faces sharing a corner (a superset of edge neighbours), as CSR lists per corner.
    const Csr<uint32_t, uint32_t> at = buildCsr<uint32_t, uint32_t>(m.positions.size(), [&](auto&& emit) {
        for (size_t f = 0; f < nf; ++f)
            for (uint32_t v : m.face(f)) emit(v, static_cast<uint32_t>(f));
    });
    // Height of the centre below each plane, and the inscribed radius about it.
    std::vector<double> depth(nf);
    double inscribed = kInf;
    for (size_t f = 0; f < nf; ++f) {
        depth[f] = -c.planes[f].signedDistance(centre);
        inscribed = std::min(inscribed, depth[f]);
    }
    // The ray from the centre through p leaves through the face maximising
    // n·(p - centre) / depth: a linear objective over the polar polyhedron's
    // vertices, so steepest ascent over neighbouring faces reaches the maximum.
    // A cube map of face directions gives each point a nearby start.
    const auto cells = static_cast<uint32_t>(std::clamp(std::sqrt(static_cast<double>(nf) / 24.0), 1.0, 512.0));
    auto cell = [cells](Vec3 d) {
        const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
        int axis = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
        const double major = axis == 0 ? ax : (axis == 1 ? ay : az);
        if (!(major > 0)) return uint32_t{0};
        const double u = (axis == 0 ? d.y : d.x) / major, w = (axis == 2 ? d.y : d.z) / major;
        const auto side = static_cast<uint32_t>(axis * 2 + (d[axis] < 0 ? 1 : 0));
        auto bin = [cells](double s) { return std::min(cells - 1, static_cast<uint32_t>((s + 1) * 0.5 * cells)); };
        return (side * cells + bin(u)) * cells + bin(w);
    };
    std::vector<uint32_t> start_face(6 * cells * cells, UINT32_MAX);
    for (size_t f = 0; f < nf; ++f) {
        Vec3 mid;
        for (uint32_t v : m.face(f)) mid += m.positions[v];
        start_face[cell(mid / static_cast<double>(m.face(f).size()) - centre)] = static_cast<uint32_t>(f);
    }
    // Cells no face centre fell in borrow the nearest filled cell of their row
    // (rows with none borrow from any face: the walk is only longer).
    for (size_t row = 0; row < 6 * cells; ++row) {
        uint32_t* r = start_face.data() + row * cells;
        for (uint32_t k = 1; k < cells; ++k)
            if (r[k] == UINT32_MAX) r[k] = r[k - 1];
        for (uint32_t k = cells - 1; k-- > 0;)
            if (r[k] == UINT32_MAX) r[k] = r[k + 1];
        for (uint32_t k = 0; k < cells; ++k)
            if (r[k] == UINT32_MAX) r[k] = 0;
    }
    // The points outside the inscribed ball (the others are inside), visited cell
    // by cell so that consecutive walks touch nearby faces.
    std::vector<uint32_t> cell_of(points.size(), UINT32_MAX);
    for (size_t i = 0; i < points.size(); ++i) {
        const Vec3 d = points[i] - centre;
        if (!(lengthSquared(d) < inscribed * inscribed)) cell_of[i] = cell(d);
    }
    const std::vector<size_t> visit = buildCsr<size_t>(start_face.size(), [&](auto&& emit) {
        for (size_t i = 0; i < points.size(); ++i)
            if (cell_of[i] != UINT32_MAX) emit(cell_of[i], i);
    }).items;
    double worst = 0;
    std::vector<size_t> stamp(nf, SIZE_MAX);  // the point that last visited each face
    std::vector<uint32_t> queue;
    for (const size_t i : visit) {
        const Vec3 d = points[i] - centre;
        uint32_t face = start_face[cell_of[i]];
        double best = dot(c.planes[face].n, d) / depth[face];
        for (bool moved = true; moved;) {
            moved = false;
            for (uint32_t v : m.face(face))
                for (const uint32_t g : at.row(v)) {
                    const double r = dot(c.planes[g].n, d) / depth[g];
                    if (r > best) best = r, face = g, moved = true;
                }
        }
        const double above = c.planes[face].signedDistance(points[i]);
        if (!(above > 0)) continue;
        // Outside: the planes it is above form a connected set around `face`.
        queue.assign(1, face);
        stamp[face] = i;
        for (size_t q = 0; q < queue.size(); ++q) {
            const uint32_t f = queue[q];
            worst = std::max(worst, c.planes[f].signedDistance(points[i]));
            for (uint32_t v : m.face(f))
                for (const uint32_t g : at.row(v)) {
                    if (stamp[g] != i && c.planes[g].signedDistance(points[i]) > 0) stamp[g] = i, queue.push_back(g);
                }
        }
    }
    return worst;
}

}  // namespace solidkit
