// Greedy hull growth with lazy distances: a candidate's (Euclidean) distance
// outside the growing hull only shrinks as the hull grows, so the last value
// computed is an upper bound. The candidate with the largest bound is re-evaluated; when it
// is still at least the next bound, it is the farthest. Each accepted step
// rebuilds the hull of the chosen points exactly (convexHull), which keeps the
// counts the budget is checked on (corners, merged planes) exact too.
#include "core/convex/simplify_hull.h"

#include <algorithm>
#include <cassert>
#include <array>
#include <cmath>
#include <limits>

#include "core/base/error.h"
#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "core/convex/halfspace.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

// A count of hull corners or planes as a 32-bit index bound: they come from a
// convexHull, which refuses more than 2^31 points, so the cast never narrows.
uint32_t hullIndexCount(size_t n) {
    assert(n < (size_t{1} << 31));
    return static_cast<uint32_t>(n);
}

// Candidates skipped in a row (each would break a limit) before the growth
// ends: a later one might still fit, but rarely does once the budget binds,
// and trying every one costs a hull per candidate.
constexpr int kMaxSkips = 64;

struct Counts {
    size_t vertices = 0, planes = 0, faces_per_vertex = 0;
};

bool within(const Counts& c, const HullBudget& b) {
    return (b.max_vertices == 0 || c.vertices <= b.max_vertices) && (b.max_planes == 0 || c.planes <= b.max_planes) &&
           (b.max_faces_per_vertex == 0 || c.faces_per_vertex <= b.max_faces_per_vertex);
}

Counts primalCounts(const ConvexPolyhedron& c) { return {c.vertices().size(), c.faceCount(), maxFacesPerVertex(c)}; }

// The hull of a growing subset of the candidates q, and the candidates not yet
// in it, in a heap by the bound of their distance outside (distanceToConvex).
class GrowingHull {
public:
    GrowingHull(std::span<const Vec3> q, std::span<const uint32_t> start) : q_(q), chosen_(start.begin(), start.end()) {
        taken_.assign(q.size(), 0);
        for (uint32_t i : start) taken_[i] = 1;
        hull_ = build(chosen_);
        for (uint32_t i = 0, n = hullIndexCount(q.size()); i < n; ++i) {
            if (taken_[i]) continue;
            const double d = distanceToConvex(hull_.polyhedron, q[i]);
            if (d > 0) heap_.push_back({d, i});
        }
        std::make_heap(heap_.begin(), heap_.end(), less);
    }

    // The candidate farthest outside the hull, off the heap; false when none is outside.
    bool farthest(uint32_t& index, double& distance) {
        while (!heap_.empty()) {
            std::pop_heap(heap_.begin(), heap_.end(), less);
            const Entry e = heap_.back();
            heap_.pop_back();
            if (taken_[e.index]) continue;
            const double now = distanceToConvex(hull_.polyhedron, q_[e.index]);
            if (!(now > 0)) continue;  // inside for good: the hull only grows
            if (!heap_.empty() && now < heap_.front().bound) {
                heap_.push_back({now, e.index});
                std::push_heap(heap_.begin(), heap_.end(), less);
                continue;
            }
            index = e.index, distance = now;
            return true;
        }
        return false;
    }
    ConvexHull with(uint32_t index) const {
        std::vector<uint32_t> c = chosen_;
        c.push_back(index);
        return build(c);
    }
    void accept(uint32_t index, ConvexHull hull) {
        chosen_.push_back(index);
        taken_[index] = 1;
        hull_ = std::move(hull);
    }
    const ConvexHull& hull() const { return hull_; }
    const std::vector<uint32_t>& chosen() const { return chosen_; }

private:
    struct Entry {
        double bound;
        uint32_t index;
    };
    // Max-heap on the bound; on equal bounds the lower index comes first.
    static bool less(const Entry& a, const Entry& b) { return a.bound < b.bound || (a.bound == b.bound && a.index > b.index); }

    ConvexHull build(const std::vector<uint32_t>& indices) const {
        std::vector<Vec3> points;
        points.reserve(indices.size());
        for (uint32_t i : indices) points.push_back(q_[i]);
        return convexHull(points);
    }

    std::span<const Vec3> q_;
    std::vector<uint32_t> chosen_;
    std::vector<char> taken_;
    ConvexHull hull_;
    std::vector<Entry> heap_;
};

SimplifiedHull innerHull(const ConvexHull& full, const HullBudget& budget) {
    const std::vector<Vec3>& q = full.polyhedron.vertices();
    const std::array<uint32_t, 4> start = hullSeed(q);
    GrowingHull grow(q, start);
    if (!within(primalCounts(grow.hull().polyhedron), budget))
        throw Error(Errc::Geometry, "no tetrahedron meets the budget");
    uint32_t i = 0;
    double d = 0;
    int skips = 0;
    while (skips < kMaxSkips && grow.farthest(i, d)) {
        if (budget.max_error > 0 && d <= budget.max_error) break;  // the farthest corner left is within it
        ConvexHull trial = grow.with(i);
        const Counts counts = primalCounts(trial.polyhedron);
        if (budget.max_vertices != 0 && counts.vertices > budget.max_vertices) break;  // the vertex budget is spent
        if (!within(counts, budget)) {  // this corner breaks another limit: try the next
            ++skips;
            continue;
        }
        skips = 0;
        grow.accept(i, std::move(trial));
    }
    SimplifiedHull out;
    out.polyhedron = grow.hull().polyhedron;
    for (uint32_t s : grow.hull().source) out.vertex_source.push_back(full.source[grow.chosen()[s]]);
    return out;
}

// A face of the hull d that the origin is not strictly below, decided exactly
// (the faces' corners are strictly convex, so the first three span the plane);
// -1 when the origin is strictly inside.
int faceNotBelowOrigin(const ConvexPolyhedron& d) {
    for (size_t f = 0; f < d.boundary.faceCount(); ++f) {
        const std::span<const uint32_t> face = d.boundary.face(f);
        const std::vector<Vec3>& p = d.boundary.positions;
        if (orient3d(p[face[0]], p[face[1]], p[face[2]], Vec3{0, 0, 0}) >= 0) return static_cast<int>(f);
    }
    return -1;
}

// The corners' centroid, strictly inside h, summed in lexicographic order so
// that it does not depend on the order of the corners.
Vec3 interiorPoint(const ConvexPolyhedron& h) {
    std::vector<Vec3> corners = h.vertices();
    std::sort(corners.begin(), corners.end(), lexLess);
    Vec3 c{};
    for (const Vec3& v : corners) c += v;
    return c * (1.0 / static_cast<double>(corners.size()));
}

// The full hull's planes, exactly: each through the first three corners of
// its face (strictly convex, so not collinear; counter-clockwise from
// outside, so orient3d is positive outside).
std::vector<PointPlane> exactPlanes(const ConvexPolyhedron& h) {
    std::vector<PointPlane> out;
    out.reserve(h.faceCount());
    for (size_t f = 0; f < h.faceCount(); ++f) {
        const std::span<const uint32_t> face = h.boundary.face(f);
        out.push_back({h.boundary.positions[face[0]], h.boundary.positions[face[1]], h.boundary.positions[face[2]]});
    }
    return out;
}

// The solid the chosen planes bound, held by its planes (halfspace.h): its
// connectivity comes from the planes' exact predicates, and corners where four
// or more planes pass through one point are one corner. `plane` maps each face
// to its full-hull face.
struct OuterSolid {
    PointPolytope polytope;
    std::vector<uint32_t> plane;
};

// The corners, the planes and the most planes at one corner.
Counts solidCounts(const PointPolytope& p) {
    std::vector<size_t> faces(p.corners.size(), 0);
    for (uint32_t c : p.face_corners) ++faces[c];
    return {p.corners.size(), p.faceCount(), faces.empty() ? 0 : *std::max_element(faces.begin(), faces.end())};
}

// Planes past three at each corner, summed: the corners a reading of the
// solid that keeps to three planes per corner (the dual hull's triangles)
// would have had in excess, one point with another.
size_t mergedCorners(const PointPolytope& p) {
    std::vector<size_t> faces(p.corners.size(), 0);
    for (uint32_t c : p.face_corners) ++faces[c];
    size_t merged = 0;
    for (size_t k : faces) merged += k - 3;
    return merged;
}

// note: through a volatile float. GCC 12.2 at -O2 (its SLP vectorizer) drops
// the float conversion of x and y in
// `if (float32) v = Vec3{toFloat32(v.x), toFloat32(v.y), toFloat32(v.z)}`
// and converts only z (seen in the assembly; -fno-tree-slp-vectorize or -O1
// round all three); a test here checks that the corners are float32 values.
// True when the solid has a sliver that `solidkit check` would reject: two
// corners within its weld tolerance (kDefaultRelTol of the solid's own
// bounding-box diagonal, doubled for margin), or a triangle of a face, fanned
// as triangulateFaces fans it, that degenerateTriangle calls degenerate there.
// Planes that are distinct but nearly through one point (fandisk: two edges
// of the full hull that pass 3e-16 apart) or nearly coplanar make them; the
// corners are exact, but such a cut is set aside like one that breaks a limit.
bool hasSliver(const PointPolytope& s) {
    Aabb box;
    for (const Vec3& v : s.points) box.grow(v);
    const double tol = 2 * absoluteTolerance(box);
    for (size_t i = 0; i < s.points.size(); ++i)
        for (size_t j = i + 1; j < s.points.size(); ++j)
            if (!(length(s.points[i] - s.points[j]) > tol)) return true;
    PolygonMesh m;
    m.positions = s.points;
    for (size_t f = 0; f < s.faceCount(); ++f) m.addFace(s.faceCorners(f));
    for (const Triangle& t : triangulateFaces(m))
        if (degenerateTriangle(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], tol)) return true;
    return false;
}

double toFloat32(double x) {
    volatile float f = static_cast<float>(x);
    return static_cast<double>(f);
}

// The written corner for the exact meet x: x rounded, kept when it is on or
// above every plane of its faces (decided exactly: then every triangle of a
// face lies on or above that face's plane, and no input point, on or below
// every plane, can be outside), else moved out along x - c (c strictly
// inside, so every plane through x rises along it) by a doubling step until it
// is strictly above them; a float32 corner is rounded to float32 before each
// test.
Vec3 pushedCorner(Vec3 x, Vec3 c, std::span<const uint32_t> corner_faces, const std::vector<PointPlane>& planes,
                  const ConvexPolyhedron& h, bool float32) {
    const Vec3 dir = x - c;
    double rise = std::numeric_limits<double>::infinity();  // the least height gained per unit of t
    for (uint32_t j : corner_faces) rise = std::min(rise, dot(h.planes[j].n, dir));
    // A corner at the origin has no ulp of its own: the interior point's coordinates give the scale.
    const double scale = std::max({std::fabs(x.x), std::fabs(x.y), std::fabs(x.z), std::fabs(c.x), std::fabs(c.y), std::fabs(c.z)});
    const double ulp = (float32 ? 0x1p-24 : 0x1p-53) * scale;
    auto round = [&](Vec3 v) { return float32 ? Vec3{toFloat32(v.x), toFloat32(v.y), toFloat32(v.z)} : v; };
    auto above = [&](Vec3 y, int least) {
        for (uint32_t j : corner_faces)
            if (orient3d(planes[j].a, planes[j].b, planes[j].c, y) < least) return false;
        return true;
    };
    Vec3 y = round(x);
    if (above(y, 0)) return y;
    double t = rise > 0 && ulp > 0 ? ulp / rise : 0x1p-52;
    for (int step = 0; step < 80; ++step, t *= 2) {
        y = round(x + dir * t);
        if (above(y, 1)) return y;
    }
    throw Error(Errc::Internal, "simplify-hull: a corner cannot be moved outside its planes; please report this input");
}

// Until the chosen planes enclose the interior point (the dual hull encloses
// the origin), the solid is unbounded: add, for a face of the dual hull that
// the origin is not below, the dual point farthest above it. One exists,
// since all the dual points q together enclose the origin.
void encloseOrigin(GrowingHull& grow, std::span<const Vec3> q) {
    for (int f = faceNotBelowOrigin(grow.hull().polyhedron); f >= 0; f = faceNotBelowOrigin(grow.hull().polyhedron)) {
        const ConvexPolyhedron& d = grow.hull().polyhedron;
        uint32_t best = UINT32_MAX;
        double best_d = 0;
        for (uint32_t k = 0, n = hullIndexCount(q.size()); k < n; ++k) {
            const double s = d.planes[static_cast<size_t>(f)].signedDistance(q[k]);
            if (s > best_d) best_d = s, best = k;
        }
        if (best == UINT32_MAX) throw Error(Errc::Internal, "simplify-hull: the dual points do not enclose the interior point");
        grow.accept(best, grow.with(best));
    }
}

// The outer result as written: each corner of `solid` (its exact meet,
// rounded) pushed past its rounding (pushedCorner, about the interior point
// c), each face on its full-hull plane.
SimplifiedHull writtenSolid(const OuterSolid& solid, Vec3 c, const std::vector<PointPlane>& planes, const ConvexPolyhedron& h,
                            bool float32) {
    const PointPolytope& p = solid.polytope;
    std::vector<std::vector<uint32_t>> corner_faces(p.corners.size());
    for (size_t f = 0; f < p.faceCount(); ++f)
        for (uint32_t a : p.faceCorners(f)) corner_faces[a].push_back(solid.plane[f]);
    SimplifiedHull out;
    out.corners_merged = mergedCorners(p);
    for (size_t a = 0; a < p.corners.size(); ++a) {
        const Vec3 x = p.points[a];
        const Vec3 y = pushedCorner(x, c, corner_faces[a], planes, h, float32);
        out.max_corner_push = std::max(out.max_corner_push, length(y - x));
        out.polyhedron.boundary.positions.push_back(y);
    }
    for (size_t f = 0; f < p.faceCount(); ++f) {
        out.polyhedron.boundary.addFace(p.faceCorners(f));
        out.polyhedron.planes.push_back(h.planes[solid.plane[f]]);
        out.plane_source.push_back(solid.plane[f]);
    }
    return out;
}

SimplifiedHull outerHull(const ConvexHull& full, const HullBudget& budget, const SimplifyOptions& options) {
    const ConvexPolyhedron& h = full.polyhedron;
    const std::vector<PointPlane> planes = exactPlanes(h);
    // The dual points about the interior point.
    const Vec3 c = interiorPoint(h);
    std::vector<Vec3> q;
    for (const Plane& p : h.planes) q.push_back(p.n * (1.0 / -(dot(p.n, c) + p.d)));

    // The first planes, through the dual: the dual points' extreme
    // tetrahedron, then more until the planes bound a solid.
    GrowingHull grow(q, hullSeed(q));
    encloseOrigin(grow, q);
    OuterSolid solid;
    {
        std::vector<PointPlane> first;
        for (uint32_t j : grow.chosen()) first.push_back(planes[j]);
        solid.polytope = convexFromPlanes(first, &solid.plane);
        for (uint32_t& f : solid.plane) f = grow.chosen()[f];
    }
    if (!within(solidCounts(solid.polytope), budget))
        throw Error(Errc::Geometry, "the fewest of the hull's planes that enclose it (" + std::to_string(grow.chosen().size()) +
                                        ") break the budget");
    // Then cut the worst corner: the corner of the current solid farthest
    // above a plane of the full hull, by the plane it is farthest above (the
    // primal reading of the dual's farthest point, aimed at the error). A
    // plane whose cut would break a limit is set aside, and the next best one
    // for the worst corner that still has one is tried.
    std::vector<char> banned(q.size(), 0);
    for (uint32_t j : solid.plane) banned[j] = 1;  // chosen
    size_t sliver_cuts = 0;
    int skips = 0;
    while (skips < kMaxSkips) {
        const std::vector<Vec3>& corners = solid.polytope.points;
        if (budget.max_error > 0) {
            double worst = 0;
            for (const Vec3& v : corners) worst = std::max(worst, distanceToConvex(h, v));
            if (worst <= budget.max_error) break;
        }
        struct Cut {
            double distance;
            uint32_t plane;
        };
        Cut best{0, UINT32_MAX};
        for (const Vec3& v : corners) {
            for (uint32_t j = 0, m = hullIndexCount(h.planes.size()); j < m; ++j) {
                if (banned[j]) continue;
                const double s = h.planes[j].signedDistance(v);
                if (s > best.distance) best = {s, j};
            }
        }
        if (best.plane == UINT32_MAX) break;  // no corner outside the full hull: it is the full hull
        banned[best.plane] = 1;               // chosen now, or set aside for good
        PointClipResult trial = clip(solid.polytope, planes[best.plane], {.rel_tol = -1});
        // note: a rounded corner can be above a plane that its exact meet is
        // not above; such a plane cuts nothing and is passed over.
        if (trial.outcome != ClipOutcome::Cut) continue;
        const bool fits = within(solidCounts(trial.polytope), budget);
        if (!fits || hasSliver(trial.polytope)) {
            if (fits) ++sliver_cuts;
            ++skips;
            continue;
        }
        skips = 0;
        std::vector<uint32_t> next;
        for (uint32_t f : trial.face_source) next.push_back(f == UINT32_MAX ? best.plane : solid.plane[f]);
        solid = {std::move(trial.polytope), std::move(next)};
    }
    SimplifiedHull out = writtenSolid(solid, c, planes, h, options.float32_corners);
    out.sliver_cuts = sliver_cuts;
    return out;
}

}  // namespace

ConvexPolyhedron polarDual(const ConvexPolyhedron& p, Vec3 center) {
    ConvexPolyhedron out;
    for (const Plane& plane : p.planes) out.boundary.positions.push_back(center + plane.n * (1.0 / -plane.signedDistance(center)));
    // Around each corner u: (face, corner before u, corner after u).
    struct Around {
        uint32_t face, pred, succ;
    };
    std::vector<std::vector<Around>> around(p.vertices().size());
    for (uint32_t f = 0, n = hullIndexCount(p.boundary.faceCount()); f < n; ++f) {
        const std::span<const uint32_t> face = p.boundary.face(f);
        for (size_t k = 0; k < face.size(); ++k)
            around[face[k]].push_back({f, face[(k + face.size() - 1) % face.size()], face[(k + 1) % face.size()]});
    }
    for (uint32_t u = 0, n = hullIndexCount(around.size()); u < n; ++u) {
        const std::vector<Around>& ring = around[u];
        if (ring.empty()) continue;  // not a corner of any face
        std::vector<uint32_t> polygon;
        Around at = ring[0];
        for (size_t step = 0; step < ring.size(); ++step) {
            polygon.push_back(at.face);
            // Across the edge u -> succ lies the face where succ comes before u.
            const auto next = std::find_if(ring.begin(), ring.end(), [&](const Around& a) { return a.pred == at.succ; });
            if (next == ring.end()) throw Error(Errc::Internal, "polarDual: the faces around a corner do not close");
            at = *next;
        }
        // The polar plane of corner u: (u - center)·(x - center) = 1.
        const Vec3 r = p.vertices()[u] - center;
        const double len = length(r);
        Plane plane{r * (1.0 / len), 0};
        plane.d = -dot(plane.n, center) - 1.0 / len;
        // Counter-clockwise seen from outside: Newell's normal along the plane's.
        Vec3 normal{};
        for (size_t k = 0; k < polygon.size(); ++k)
            normal += cross(out.boundary.positions[polygon[k]], out.boundary.positions[polygon[(k + 1) % polygon.size()]]);
        if (dot(normal, plane.n) < 0) std::reverse(polygon.begin(), polygon.end());
        out.boundary.addFace(polygon);
        out.planes.push_back(plane);
    }
    return out;
}

size_t maxFacesPerVertex(const ConvexPolyhedron& c) {
    std::vector<size_t> faces(c.vertices().size(), 0);
    for (uint32_t v : c.boundary.corners) ++faces[v];
    return faces.empty() ? 0 : *std::max_element(faces.begin(), faces.end());
}

namespace {

// The full hull returned as the outer result, for a float32 format: its
// corners (input points) rounded to float32 and pushed out where the
// rounding moved one below a plane of its faces, as outerHull's are.
void pushFloat32Corners(const ConvexPolyhedron& h, SimplifiedHull& out) {
    const std::vector<PointPlane> planes = exactPlanes(h);
    std::vector<std::vector<uint32_t>> corner_faces(h.vertices().size());
    for (size_t f = 0; f < h.faceCount(); ++f)
        for (uint32_t v : h.boundary.face(f)) corner_faces[v].push_back(static_cast<uint32_t>(f));
    const Vec3 c = interiorPoint(h);  // as outerHull's
    std::vector<Vec3>& positions = out.polyhedron.boundary.positions;
    for (size_t v = 0; v < positions.size(); ++v) {
        const Vec3 y = pushedCorner(positions[v], c, corner_faces[v], planes, h, true);
        out.max_corner_push = std::max(out.max_corner_push, length(y - positions[v]));
        positions[v] = y;
    }
}

}  // namespace

SimplifiedHull simplifyHull(const ConvexHull& full, SimplifyMode mode, const HullBudget& budget, const SimplifyOptions& options) {
    if (budget.max_error == 0 && within(primalCounts(full.polyhedron), budget)) {
        SimplifiedHull out;
        out.polyhedron = full.polyhedron;
        out.unchanged = true;
        if (mode == SimplifyMode::Inner) {
            out.vertex_source = full.source;
        } else {
            for (uint32_t f = 0; f < full.polyhedron.faceCount(); ++f) out.plane_source.push_back(f);
            if (options.float32_corners) pushFloat32Corners(full.polyhedron, out);
        }
        return out;
    }
    return mode == SimplifyMode::Inner ? innerHull(full, budget) : outerHull(full, budget, options);
}

std::optional<HullBudget> engineBudget(std::string_view engine) {
    if (engine == "physx") return HullBudget{.max_vertices = 255, .max_planes = 255};
    if (engine == "physx-gpu") return HullBudget{.max_vertices = 64, .max_planes = 64, .max_faces_per_vertex = 32};
    if (engine == "jolt") return HullBudget{.max_vertices = 256};
    return std::nullopt;
}

HullDistances hullDistances(const ConvexPolyhedron& result, const ConvexPolyhedron& full) {
    HullDistances d;
    for (const Vec3& v : full.vertices()) d.full_to_result = std::max(d.full_to_result, distanceToConvex(result, v));
    for (const Vec3& v : result.vertices()) d.result_to_full = std::max(d.result_to_full, distanceToConvex(full, v));
    return d;
}

}  // namespace solidkit
