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
#include <map>

#include "core/base/error.h"
#include "core/base/tolerance.h"
#include "core/base/union_find.h"
#include "core/check/solid_check.h"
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

// The solid bounded by the full hull's planes that the dual hull d's corners
// stand for: its polar dual about the origin, moved to c, with each face's
// plane the full hull's own (so that containment is the full hull's).
ConvexPolyhedron primalOf(const ConvexHull& d, const std::vector<uint32_t>& chosen, const ConvexHull& full, Vec3 c,
                          std::vector<uint32_t>& plane_source) {
    ConvexPolyhedron out = polarDual(d.polyhedron, Vec3{0, 0, 0});
    for (Vec3& v : out.boundary.positions) v += c;
    plane_source.clear();
    for (size_t u = 0; u < out.planes.size(); ++u) {
        const uint32_t j = chosen[d.source[u]];
        out.planes[u] = full.polyhedron.planes[j];
        plane_source.push_back(j);
    }
    return out;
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

// The solid that the chosen planes bound, read off the dual hull with its
// corners merged exactly. The polar dual gives a corner per dual face and a
// face per dual point; the dual hull is exact on the rounded dual points, so
// four planes through one point (whose dual points are coplanar only before
// rounding) come out as two or more corners a rounding apart. Neighbouring
// corners are one when every plane of one passes exactly through the meet of
// three planes of the other. Faces left with fewer than three corners (a plane
// that only touches the solid) are dropped, and then corners on fewer than
// three faces (on an edge) are dropped from their faces.
struct ExactSolid {
    std::vector<std::array<uint32_t, 3>> corner_planes;  // three full-hull faces that meet at each corner
    std::vector<std::vector<uint32_t>> faces;            // corners, counter-clockwise from outside
    std::vector<uint32_t> face_plane;                    // each face's full-hull face
    std::vector<Vec3> meet;                              // each corner: the exact meet of its three planes, rounded
    size_t merged = 0;                                   // corners of the dual reading merged onto another
};

// Exact meets of three planes (rounded), by their sorted full-hull faces:
// most corners outlive a step, so each is computed once.
class MeetCache {
public:
    explicit MeetCache(const std::vector<PointPlane>& planes) : planes_(planes) {}
    Vec3 operator()(std::array<uint32_t, 3> t) {
        std::sort(t.begin(), t.end());
        const auto it = cache_.find(t);
        if (it != cache_.end()) return it->second;
        Vec3 x;
        if (!planeMeet(planes_[t[0]], planes_[t[1]], planes_[t[2]], x)) throw Error(Errc::Internal, "simplify-hull: a corner's planes do not meet; please report this input");
        cache_.emplace(t, x);
        return x;
    }

private:
    const std::vector<PointPlane>& planes_;
    std::map<std::array<uint32_t, 3>, Vec3> cache_;
};

ExactSolid exactSolid(const ConvexHull& d, const std::vector<uint32_t>& chosen, const std::vector<PointPlane>& planes, MeetCache& meets) {
    const ConvexPolyhedron p = polarDual(d.polyhedron, Vec3{0, 0, 0});
    const size_t n = d.polyhedron.faceCount();
    if (p.faceCount() != d.polyhedron.vertices().size()) throw Error(Errc::Internal, "simplify-hull: a dual point is on no dual face; please report this input");
    std::vector<std::vector<uint32_t>> at(n);  // the full-hull faces through each corner of the dual reading
    std::vector<std::array<uint32_t, 3>> triple(n);
    for (size_t a = 0; a < n; ++a) {
        for (uint32_t v : d.polyhedron.boundary.face(a)) at[a].push_back(chosen[d.source[v]]);
        const std::vector<uint32_t>& w = at[a];
        bool found = false;
        for (size_t i = 0; i < w.size() && !found; ++i)
            for (size_t j = i + 1; j < w.size() && !found; ++j)
                for (size_t k = j + 1; k < w.size() && !found; ++k)
                    if (planesMeetInOnePoint(planes[w[i]], planes[w[j]], planes[w[k]])) triple[a] = {w[i], w[j], w[k]}, found = true;
        if (!found) throw Error(Errc::Internal, "simplify-hull: the planes at a corner do not meet in one point; please report this input");
    }
    auto same = [&](uint32_t a, uint32_t b) {
        const std::array<uint32_t, 3>& t = triple[a];
        for (uint32_t w : at[b]) {
            if (w == t[0] || w == t[1] || w == t[2]) continue;
            if (planeSideAtMeet(planes[t[0]], planes[t[1]], planes[t[2]], planes[w]) != 0) return false;
        }
        return true;
    };
    UnionFind uf(n);
    for (size_t f = 0; f < p.faceCount(); ++f) {
        const std::span<const uint32_t> face = p.boundary.face(f);
        for (size_t k = 0; k < face.size(); ++k) {
            const uint32_t a = face[k], b = face[(k + 1) % face.size()];
            if (a < b && uf.find(a) != uf.find(b) && same(a, b)) uf.unite(a, b);
        }
    }
    // Faces over the merged corners (consecutive repeats folded).
    std::vector<std::vector<uint32_t>> faces;
    std::vector<uint32_t> face_plane;
    for (size_t f = 0; f < p.faceCount(); ++f) {
        std::vector<uint32_t> ring;
        for (uint32_t a : p.boundary.face(f)) {
            const uint32_t r = uf.find(a);
            if (ring.empty() || ring.back() != r) ring.push_back(r);
        }
        while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
        faces.push_back(std::move(ring));
        face_plane.push_back(chosen[d.source[f]]);
    }
    // Drop faces of fewer than three corners, then corners on fewer than three
    // faces, until neither is left.
    std::vector<uint32_t> on(n);
    for (bool changed = true; changed;) {
        changed = false;
        std::fill(on.begin(), on.end(), 0);
        for (const std::vector<uint32_t>& f : faces)
            if (f.size() >= 3)
                for (uint32_t a : f) ++on[a];
        for (std::vector<uint32_t>& f : faces) {
            if (f.size() < 3) continue;
            const size_t before = f.size();
            std::erase_if(f, [&](uint32_t a) { return on[a] < 3; });
            changed = changed || f.size() != before;
        }
    }
    ExactSolid out;
    std::vector<uint32_t> id(n, UINT32_MAX);
    for (size_t f = 0; f < faces.size(); ++f) {
        if (faces[f].size() < 3) continue;
        std::vector<uint32_t> face;
        for (uint32_t a : faces[f]) {
            if (id[a] == UINT32_MAX) {
                id[a] = static_cast<uint32_t>(out.corner_planes.size());
                out.corner_planes.push_back(triple[a]);
            }
            face.push_back(id[a]);
        }
        std::vector<uint32_t> sorted = face;
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
            throw Error(Errc::Internal, "simplify-hull: a face passes twice through one corner; please report this input");
        out.faces.push_back(std::move(face));
        out.face_plane.push_back(face_plane[f]);
    }
    out.merged = n - out.corner_planes.size();
    for (const std::array<uint32_t, 3>& t : out.corner_planes) out.meet.push_back(meets(t));
    return out;
}

Counts exactCounts(const ExactSolid& s) {
    std::vector<size_t> faces(s.corner_planes.size(), 0);
    for (const std::vector<uint32_t>& f : s.faces)
        for (uint32_t a : f) ++faces[a];
    return {s.corner_planes.size(), s.faces.size(), faces.empty() ? 0 : *std::max_element(faces.begin(), faces.end())};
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
bool hasSliver(const ExactSolid& s) {
    Aabb box;
    for (const Vec3& v : s.meet) box.grow(v);
    const double tol = 2 * absoluteTolerance(box);
    for (size_t i = 0; i < s.meet.size(); ++i)
        for (size_t j = i + 1; j < s.meet.size(); ++j)
            if (!(length(s.meet[i] - s.meet[j]) > tol)) return true;
    PolygonMesh m;
    m.positions = s.meet;
    for (const std::vector<uint32_t>& f : s.faces) m.addFace(f);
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

// The outer result as written: each exact corner of `solid` pushed past its
// rounding (pushedCorner, about the interior point c), each face on its
// full-hull plane.
SimplifiedHull writtenSolid(const ExactSolid& solid, Vec3 c, const std::vector<PointPlane>& planes, const ConvexPolyhedron& h,
                            bool float32) {
    std::vector<std::vector<uint32_t>> corner_faces(solid.corner_planes.size());
    for (size_t f = 0; f < solid.faces.size(); ++f)
        for (uint32_t a : solid.faces[f]) corner_faces[a].push_back(solid.face_plane[f]);
    SimplifiedHull out;
    out.corners_merged = solid.merged;
    for (size_t a = 0; a < solid.corner_planes.size(); ++a) {
        const Vec3 x = solid.meet[a];
        const Vec3 y = pushedCorner(x, c, corner_faces[a], planes, h, float32);
        out.max_corner_push = std::max(out.max_corner_push, length(y - x));
        out.polyhedron.boundary.positions.push_back(y);
    }
    for (size_t f = 0; f < solid.faces.size(); ++f) {
        out.polyhedron.boundary.addFace(solid.faces[f]);
        out.polyhedron.planes.push_back(h.planes[solid.face_plane[f]]);
        out.plane_source.push_back(solid.face_plane[f]);
    }
    return out;
}

SimplifiedHull outerHull(const ConvexHull& full, const HullBudget& budget, const SimplifyOptions& options) {
    const ConvexPolyhedron& h = full.polyhedron;
    const std::vector<PointPlane> planes = exactPlanes(h);
    MeetCache meets(planes);
    // The dual points about the interior point.
    const Vec3 c = interiorPoint(h);
    std::vector<Vec3> q;
    for (const Plane& p : h.planes) q.push_back(p.n * (1.0 / -(dot(p.n, c) + p.d)));

    const std::array<uint32_t, 4> start = hullSeed(q);
    GrowingHull grow(q, start);
    encloseOrigin(grow, q);
    if (!within(exactCounts(exactSolid(grow.hull(), grow.chosen(), planes, meets)), budget))
        throw Error(Errc::Geometry, "the fewest of the hull's planes that enclose it (" +
                                        std::to_string(grow.hull().polyhedron.vertices().size()) + ") break the budget");
    // Then cut the worst corner: the corner of the current solid farthest
    // above a plane of the full hull, by the plane it is farthest above (the
    // primal reading of the dual's farthest point, aimed at the error). A
    // plane whose cut would break a limit is set aside, and the next best one
    // for the worst corner that still has one is tried.
    std::vector<char> banned(q.size(), 0);
    size_t sliver_cuts = 0;
    std::vector<uint32_t> plane_source;
    int skips = 0;
    while (skips < kMaxSkips) {
        const ConvexPolyhedron r = primalOf(grow.hull(), grow.chosen(), full, c, plane_source);
        if (budget.max_error > 0) {
            double worst = 0;
            for (const Vec3& v : r.vertices()) worst = std::max(worst, distanceToConvex(h, v));
            if (worst <= budget.max_error) break;
        }
        // Each corner's best plane not chosen or set aside; the corners by that distance.
        struct Cut {
            double distance;
            uint32_t plane;
        };
        Cut best{0, UINT32_MAX};
        for (const Vec3& v : r.vertices()) {
            for (uint32_t j = 0, m = hullIndexCount(h.planes.size()); j < m; ++j) {
                if (banned[j]) continue;
                const double s = h.planes[j].signedDistance(v);
                if (s > best.distance) best = {s, j};
            }
        }
        if (best.plane == UINT32_MAX) break;  // no corner outside the full hull: it is the full hull
        ConvexHull trial = grow.with(best.plane);
        std::vector<uint32_t> trial_chosen = grow.chosen();
        trial_chosen.push_back(best.plane);
        const ExactSolid trial_solid = exactSolid(trial, trial_chosen, planes, meets);
        const bool fits = within(exactCounts(trial_solid), budget);
        if (!fits || hasSliver(trial_solid)) {
            if (fits) ++sliver_cuts;
            banned[best.plane] = 1;
            ++skips;
            continue;
        }
        skips = 0;
        grow.accept(best.plane, std::move(trial));
        banned[best.plane] = 1;  // chosen
    }
    SimplifiedHull out = writtenSolid(exactSolid(grow.hull(), grow.chosen(), planes, meets), c, planes, h, options.float32_corners);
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
