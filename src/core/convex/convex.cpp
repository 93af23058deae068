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
    // The exit face of the ray from the centre along d: steepest ascent of the
    // ratio (a linear objective over the polar's vertices: a local maximum is
    // the maximum), moving only where the ratio grows, so the walk ends. The
    // candidates at a face are the faces sharing a corner with it (a superset
    // of its edge neighbours, which keeps the walk going where rounding ties
    // an edge neighbour). A face of more than kScanCorners corners (a flat cap)
    // is not scanned: the wedge of its fan from corner 0 that d passes through
    // is found by bisection, and only the faces at that wedge's corners and at
    // corner 0's neighbours are candidates; the whole face is scanned only
    // when d did not pass through it.
    constexpr size_t kScanCorners = 8;
    auto walk = [&](Vec3 d, uint32_t face) {
        auto ratio = [&](uint32_t g) { return dot(c.planes[g].n, d) / depth[g]; };
        double best = ratio(face);
        for (;;) {
            const std::span<const uint32_t> corners = m.face(face);
            const size_t k = corners.size();
            uint32_t next = UINT32_MAX;
            double next_ratio = best;
            auto around = [&](size_t corner) {
                for (const uint32_t g : at.row(corners[corner])) {
                    const double r = ratio(g);
                    if (r > next_ratio) next_ratio = r, next = g;
                }
            };
            bool scan = k <= kScanCorners;
            if (!scan) {
                // side(j) >= 0: d is at or past the plane through the centre,
                // corner 0 and corner j, turning counter-clockwise.
                const Vec3 a = m.positions[corners[0]] - centre;
                auto side = [&](size_t j) { return dot(cross(a, m.positions[corners[j]] - centre), d); };
                size_t lo = 1, hi = k - 1;
                const bool in_fan = side(1) >= 0 && side(k - 1) <= 0;
                if (in_fan)
                    while (hi - lo > 1) {
                        const size_t mid = (lo + hi) / 2;
                        (side(mid) >= 0 ? lo : hi) = mid;
                    }
                for (const size_t corner : {size_t{0}, size_t{1}, k - 1, lo, lo + 1}) around(corner);
                const bool through = best > 0 && in_fan &&
                                     dot(cross(m.positions[corners[lo]] - centre, m.positions[corners[lo + 1]] - centre), d) >= 0;
                scan = next == UINT32_MAX && !through;
            }
            if (scan)
                for (size_t corner = 0; corner < k; ++corner) around(corner);
            if (next == UINT32_MAX) return face;
            face = next;
            best = next_ratio;
        }
    };
    double worst = 0;
    std::vector<size_t> stamp(nf, SIZE_MAX);  // the point that last visited each face
    std::vector<uint32_t> queue;
    // A point starts where the one before it ended when both are in the same
    // cell (they are visited cell by cell): its exit face is near.
    uint32_t last_cell = UINT32_MAX, last_face = 0;
    for (const size_t i : visit) {
        const uint32_t face = walk(points[i] - centre, cell_of[i] == last_cell ? last_face : start_face[cell_of[i]]);
        last_cell = cell_of[i];
        last_face = face;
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
