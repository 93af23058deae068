// Contact shapes: the edge list with each edge's two faces, the corner graph,
// hill-climbing support, and posed copies.
#include "core/contact/convex_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

#include "core/base/error.h"
#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Aabb boxOf(const std::vector<Vec3>& points) {
    Aabb box;
    for (const Vec3& p : points) box.grow(p);
    return box;
}

Vec3 meanOf(const std::vector<Vec3>& points) {
    Vec3 s;
    for (const Vec3& p : points) s += p;
    return points.empty() ? s : s / static_cast<double>(points.size());
}

// The cofactor matrix of m (det(m)·m^-T): it takes the normals of a surface
// to those of its image under m, up to length, for det(m) > 0.
Mat3 cofactor(const Mat3& m) {
    const Vec3 r0{m[0][0], m[0][1], m[0][2]}, r1{m[1][0], m[1][1], m[1][2]}, r2{m[2][0], m[2][1], m[2][2]};
    const Vec3 c0 = cross(r1, r2), c1 = cross(r2, r0), c2 = cross(r0, r1);
    return Mat3{{{{c0.x, c0.y, c0.z}, {c1.x, c1.y, c1.z}, {c2.x, c2.y, c2.z}}}};
}


// Plateaus larger than this many corners are settled by scanning every
// corner, and so is every plateau of a shape of at most kScanCorners
// corners (the scan is then cheaper than the flood, and gives the same).
constexpr size_t kPlateauCorners = 32;
constexpr size_t kScanCorners = 64;

// Climbs to a corner no neighbour of which is farther along `direction`.
// Where a neighbour is as far to within `slack` (a plateau: an edge or a
// face at right angles to the direction, as every edge-pair axis of the
// separating axis test has, or a nearly flat patch of slivers from float32
// corners), the rounding of the dot products can hide the way on up, which
// may cross the plateau. Then the plateau is flooded: every corner within
// the slack of the best, joined to it through such corners. A corner found
// beyond the best by more than the slack is a way up, and the climb goes on
// from it; else the answer is the plateau's farthest (the lowest index on a
// tie). That is the farthest of all corners, the one a scan of every corner
// gives: the slack (1e-12 of |direction|₁ × radius, where `radius` bounds
// every |x| + |y| + |z|) is thousands of times the dot products' rounding,
// so the corners exactly within half of it of the top are flooded, and
// they are joined (an upper level set of a linear function on a convex
// polyhedron's corner graph is connected). A plateau of more than
// kPlateauCorners corners, or any of a small shape, is settled by that scan.
uint32_t climb(const Csr<uint32_t, uint32_t>& neighbours, std::span<const Vec3> corners, double radius, Vec3 direction,
               uint32_t start) {
    const double slack = 1e-12 * radius * (std::fabs(direction.x) + std::fabs(direction.y) + std::fabs(direction.z));
    uint32_t at = start;
    for (;;) {
        double best = dot(direction, corners[at]);
        double top = -std::numeric_limits<double>::infinity();  // the farthest neighbour of the corner the climb ends at
        for (;;) {
            uint32_t next = at;
            top = -std::numeric_limits<double>::infinity();
            for (uint32_t n : neighbours.row(at)) {
                const double value = dot(direction, corners[n]);
                if (value > top) top = value;
                if (value > best) best = value, next = n;
            }
            if (next == at) break;
            at = next;
        }
        if (!(top >= best - slack)) return at;
        if (corners.size() <= kScanCorners) return scanSupport(corners, direction);

        std::array<uint32_t, kPlateauCorners> plateau;
        size_t size = 0;
        plateau[size++] = at;
        uint32_t answer = at, up = UINT32_MAX;
        double answer_value = best;
        for (size_t k = 0; k < size && up == UINT32_MAX; ++k) {
            for (uint32_t n : neighbours.row(plateau[k])) {
                const double value = dot(direction, corners[n]);
                if (value > best + slack) {
                    up = n;
                    break;
                }
                if (value < best - slack || std::find(plateau.begin(), plateau.begin() + size, n) != plateau.begin() + size)
                    continue;
                if (size == plateau.size()) return scanSupport(corners, direction);
                plateau[size++] = n;
                if (value > answer_value || (value == answer_value && n < answer)) answer_value = value, answer = n;
            }
        }
        if (up == UINT32_MAX) return answer;
        at = up;
    }
}

double radiusOf(const std::vector<Vec3>& points) {
    double r = 0;
    for (const Vec3& p : points) r = std::max(r, std::fabs(p.x) + std::fabs(p.y) + std::fabs(p.z));
    return r;
}

}  // namespace

ConvexShape makeConvexShape(ConvexPolyhedron polyhedron) {
    ConvexShape shape;
    shape.polyhedron = std::move(polyhedron);
    const PolygonMesh& boundary = shape.polyhedron.boundary;
    const size_t n = boundary.positions.size(), faces = boundary.faceCount();
    auto refuse = [&](const std::string& why) {
        throw Error(Errc::Geometry, "a contact shape needs a closed convex polyhedron, a flat convex polygon, a segment "
                                    "or a point; " + why);
    };
    if (n == 0) refuse("this one has no corners");
    if (shape.polyhedron.planes.size() != faces)
        refuse("this one has " + std::to_string(faces) + " faces but " +
               std::to_string(shape.polyhedron.planes.size()) + " planes");
    if (faces == 0) {
        if (n > 2) refuse("this one has " + std::to_string(n) + " corners and no faces");
        shape.dimension = n == 1 ? ConvexShape::Dimension::Point : ConvexShape::Dimension::Segment;
        if (n == 2) {
            shape.edges.push_back({0, 1});
            shape.edge_faces.push_back({UINT32_MAX, UINT32_MAX});
        }
    } else {
        if (faces != 2 && faces < 4) refuse("this one has " + std::to_string(faces) + " faces");
        shape.dimension = faces == 2 ? ConvexShape::Dimension::Flat : ConvexShape::Dimension::Solid;
        // Every directed edge (from, to, face), sorted by its undirected key: an
        // edge of a closed surface appears exactly twice, once each way (a flat
        // polygon's in its front and its back face).
        struct Directed {
            uint32_t lo, hi, face;
            bool forward;  // from lo to hi
        };
        std::vector<Directed> directed;
        directed.reserve(boundary.corners.size());
        for (size_t f = 0; f < faces; ++f) {
            const std::span<const uint32_t> face = boundary.face(f);
            for (size_t i = 0; i < face.size(); ++i) {
                const uint32_t u = face[i], v = face[(i + 1) % face.size()];
                directed.push_back({std::min(u, v), std::max(u, v), static_cast<uint32_t>(f), u < v});
            }
        }
        std::sort(directed.begin(), directed.end(), [](const Directed& a, const Directed& b) {
            return std::tie(a.lo, a.hi, a.face) < std::tie(b.lo, b.hi, b.face);
        });
        for (size_t i = 0; i < directed.size(); i += 2) {
            const bool paired = i + 1 < directed.size() && directed[i + 1].lo == directed[i].lo &&
                                directed[i + 1].hi == directed[i].hi && directed[i + 1].forward != directed[i].forward &&
                                (i + 2 >= directed.size() || directed[i + 2].lo != directed[i].lo ||
                                 directed[i + 2].hi != directed[i].hi);
            if (!paired)
                refuse("its edge " + std::to_string(directed[i].lo) + "-" + std::to_string(directed[i].hi) +
                       " does not bound exactly two faces, one each way");
            shape.edges.push_back({directed[i].lo, directed[i].hi});
            shape.edge_faces.push_back({directed[i].face, directed[i + 1].face});
        }
    }

    shape.neighbours = buildCsr<uint32_t, uint32_t>(n, [&](auto emit) {
        for (const std::array<uint32_t, 2>& e : shape.edges) {
            emit(e[0], e[1]);
            emit(e[1], e[0]);
        }
    });
    const Csr<uint32_t, uint32_t> adjacent_faces = buildCsr<uint32_t, uint32_t>(faces, [&](auto emit) {
        for (const std::array<uint32_t, 2>& f : shape.edge_faces)
            if (f[0] != UINT32_MAX) emit(f[0], f[1]), emit(f[1], f[0]);
    });
    // The faces must be one surface: a flood over shared edges from face 0
    // reaches them all.
    std::vector<uint32_t> reached;
    std::vector<bool> seen(faces, false);
    if (faces > 0) reached.push_back(0), seen[0] = true;
    for (size_t k = 0; k < reached.size(); ++k)
        for (uint32_t g : adjacent_faces.row(reached[k]))
            if (!seen[g]) seen[g] = true, reached.push_back(g);
    if (reached.size() != faces) refuse("its faces are not joined into one surface by shared edges");
    const std::vector<Vec3>& corners = shape.corners();
    shape.centre = meanOf(corners);
    shape.diagonal = boxOf(corners).diagonal();
    shape.radius = radiusOf(corners);
    // The cube map's cells in the order cellOf numbers them, each cell's
    // climb starting where the one before it ended. A shape that
    // climbSupport scans needs none.
    if (corners.size() <= kScanSupportCorners) return shape;
    constexpr size_t cells = ConvexShape::kStartCells;
    shape.starts.resize(6 * cells * cells);
    uint32_t at = 0;
    for (size_t face = 0; face < 6; ++face)
        for (size_t i = 0; i < cells; ++i)
            for (size_t j = 0; j < cells; ++j) {
                const double u = (2.0 * static_cast<double>(i) + 1) / cells - 1, v = (2.0 * static_cast<double>(j) + 1) / cells - 1;
                const size_t axis = face / 2;
                Vec3 d;
                d[static_cast<int>(axis)] = face % 2 == 0 ? 1.0 : -1.0;
                d[static_cast<int>((axis + 1) % 3)] = u;
                d[static_cast<int>((axis + 2) % 3)] = v;
                at = climb(shape.neighbours, corners, shape.radius, d, at);
                shape.starts[(face * cells + i) * cells + j] = at;
            }
    return shape;
}

namespace detail {

uint32_t climbStartOf(const ConvexShape& shape, Vec3 direction) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (std::fabs(direction[k]) > std::fabs(direction[axis])) axis = k;
    const double major = std::fabs(direction[axis]);
    if (!(major > 0)) return 0;  // a zero (or NaN) direction: any corner
    constexpr size_t cells = ConvexShape::kStartCells;
    const double scale = 0.5 * static_cast<double>(cells) / major;
    auto cellOf = [&](double x) {  // x / major in [-1, 1] to its cell
        const double t = x * scale + 0.5 * static_cast<double>(cells);
        return t >= static_cast<double>(cells) ? cells - 1 : t > 0 ? static_cast<size_t>(t) : 0;
    };
    const size_t face = 2 * static_cast<size_t>(axis) + (direction[axis] < 0 ? 1 : 0);
    const size_t i = cellOf(direction[(axis + 1) % 3]), j = cellOf(direction[(axis + 2) % 3]);
    return shape.starts[(face * cells + i) * cells + j];
}

uint32_t climbCorners(const ConvexShape& shape, std::span<const Vec3> corners, double radius, Vec3 direction,
                      uint32_t start) {
    return climb(shape.neighbours, corners, radius, direction, start);
}

}  // namespace detail

ConvexShape convexShapeOf(std::span<const Vec3> points, double rel_tol) {
    if (points.empty()) throw Error(Errc::Geometry, "a convex shape needs at least one point; this set has none");
    try {
        HullOptions options;
        options.rel_tol = rel_tol;
        return makeConvexShape(convexHull(points, options).polyhedron);
    } catch (const Error& e) {
        if (e.code() != Errc::Geometry) throw;
    }
    // Fewer than three dimensions (convexHull's refusal): the point, the
    // segment or the flat polygon, judged with the same tolerance.
    Aabb box;
    for (const Vec3& p : points) box.grow(p);
    const double tol = rel_tol * box.diagonal();
    Vec3 a = points[0];
    for (const Vec3& p : points)
        if (lexLess(p, a)) a = p;
    Vec3 b = a;
    for (const Vec3& p : points)
        if (lengthSquared(p - a) > lengthSquared(b - a)) b = p;
    ConvexPolyhedron c;
    if (!(length(b - a) > tol)) {
        c.boundary.positions = {a};
        return makeConvexShape(std::move(c));
    }
    const Vec3 u = normalized(b - a);
    auto segment = [&] {
        Vec3 lo = a, hi = a;
        for (const Vec3& p : points) {
            if (dot(u, p - a) < dot(u, lo - a)) lo = p;
            if (dot(u, p - a) > dot(u, hi - a)) hi = p;
        }
        ConvexPolyhedron s;
        s.boundary.positions = {lo, hi};
        return makeConvexShape(std::move(s));
    };
    Vec3 far = a;
    double far_distance = 0;
    for (const Vec3& p : points)
        if (const double d = length(cross(p - a, u)); d > far_distance) far_distance = d, far = p;
    if (!(far_distance > tol)) return segment();

    // The 2D hull in the plane of a, b and far (Andrew's monotone chain, exact
    // orient2d on the projected coordinates), counter-clockwise about n.
    const Vec3 n = normalized(cross(b - a, far - a)), w = cross(n, u);
    std::vector<std::array<double, 2>> flat(points.size());
    for (size_t i = 0; i < points.size(); ++i) flat[i] = {dot(u, points[i] - a), dot(w, points[i] - a)};
    std::vector<uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](uint32_t i, uint32_t j) { return flat[i] < flat[j]; });
    std::vector<uint32_t> hull;
    auto turnsLeft = [&](uint32_t i, uint32_t j, uint32_t k) {
        return orient2d(flat[i][0], flat[i][1], flat[j][0], flat[j][1], flat[k][0], flat[k][1]) > 0;
    };
    for (int pass = 0; pass < 2; ++pass) {
        const size_t floor = hull.size();
        for (size_t r = 0; r < order.size(); ++r) {
            const uint32_t i = pass == 0 ? order[r] : order[order.size() - 1 - r];
            while (hull.size() >= floor + 2 && !turnsLeft(hull[hull.size() - 2], hull.back(), i)) hull.pop_back();
            hull.push_back(i);
        }
        hull.pop_back();  // the last point starts the other chain
    }
    if (hull.size() < 3) return segment();
    for (uint32_t i : hull) c.boundary.positions.push_back(points[i]);
    std::vector<uint32_t> front(hull.size()), back(hull.size());
    std::iota(front.begin(), front.end(), 0u);
    std::reverse_copy(front.begin(), front.end(), back.begin());
    c.boundary.addFace(front);
    c.boundary.addFace(back);
    c.planes = {facePlane(c.boundary.positions, front), facePlane(c.boundary.positions, back)};
    return makeConvexShape(std::move(c));
}


PosedShape posed(const ConvexShape& shape, const AffineMap& pose) {
    if (!(determinant(pose.linear) > 0))
        throw Error(Errc::Geometry, "a pose must keep a shape's orientation: its linear part's determinant is " +
                                        std::to_string(determinant(pose.linear)) + ", not positive");
    PosedShape out;
    out.shape = &shape;
    out.pose = pose;
    out.corners.reserve(shape.corners().size());
    for (const Vec3& p : shape.corners()) out.corners.push_back(pose.apply(p));
    const Mat3 normals = cofactor(pose.linear);
    const PolygonMesh& boundary = shape.polyhedron.boundary;
    out.planes.reserve(shape.polyhedron.planes.size());
    for (size_t f = 0; f < boundary.faceCount(); ++f) {
        const Vec3 n = normalized(normals * shape.polyhedron.planes[f].n);
        double top = -kInf;
        for (uint32_t v : boundary.face(f)) top = std::max(top, dot(n, out.corners[v]));
        out.planes.push_back({n, -top});
    }
    out.circles.reserve(shape.edges.size());
    for (size_t e = 0; e < shape.edges.size(); ++e) {
        const std::array<uint32_t, 2>& f = shape.edge_faces[e];
        const Vec3 n0 = f[0] == UINT32_MAX ? Vec3{} : out.planes[f[0]].n, n1 = f[1] == UINT32_MAX ? Vec3{} : out.planes[f[1]].n;
        const Vec3 circle = cross(n1, n0);
        const bool zero = circle.x == 0 && circle.y == 0 && circle.z == 0;
        const bool point = zero && shape.dimension == ConvexShape::Dimension::Solid && dot(n0, n1) > 0;
        out.circles.push_back({circle, zero && !point, point});
        out.degenerate_arcs = out.degenerate_arcs || (zero && !point);
    }
    for (uint32_t i = 0; i < out.corners.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const double v = out.corners[i][k];
            uint32_t& hi = out.extremes[size_t(2 * k)];
            uint32_t& lo = out.extremes[size_t(2 * k + 1)];
            if (v > out.corners[hi][k]) hi = i;
            if (v < out.corners[lo][k]) lo = i;
        }
    out.centre = pose.apply(shape.centre);
    out.diagonal = boxOf(out.corners).diagonal();
    out.radius = radiusOf(out.corners);
    return out;
}

}  // namespace solidkit
