// Incremental convex hull with conflict lists, in QuickHull order (Barber, Dobkin
// & Huhdanpaa 1996, "The Quickhull algorithm for convex hulls"; the talk
// Interaction With 3D Geometry, slides 25-29).
//
// 1. Start from a tetrahedron of extreme points, chosen by floating-point
//    distances but accepted only when exact orient3d says it is not flat (and
//    refused when it is flatter than the tolerance).
// 2. Give every other point to the first face it is strictly above (exact
//    orient3d > 0); points above no face are inside and are dropped.
// 3. Repeatedly take a face's farthest outside point p; the faces p sees
//    (exact orient3d > 0, grown from that face across neighbours) are removed;
//    their boundary, the horizon, is joined to p by a fan of new triangles; the
//    removed faces' points go to the first new face they are above.
// 4. Faces coplanar with p are not seen, so p never becomes a corner of a flat
//    fan: points on faces and edges, duplicates and coplanar clusters stay out.
// Exact predicates make every visibility decision consistent with every other,
// so the visible faces are always a disk, the horizon one simple loop, and the
// hull stays closed and convex (the failure mode slide 29 warns about cannot
// happen).
//
// Then convexHull merges exactly coplanar neighbours into polygons (their
// boundary loop), drops vertices where fewer than three planes meet, and sorts
// the result into a canonical order.
#include "core/convex/hull.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "core/base/csr.h"
#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

constexpr uint32_t kNone = UINT32_MAX;
// A removed face's outside list is kept for its slot's next face when it
// holds at most this many candidates' room, freed when it holds more.
constexpr size_t kKeptOutside = 1024;
// Candidates handed to new faces at once from which the work is split over
// the threads (below it, one thread: the split's lists cost more than it saves).
constexpr size_t kParallelAssign = 1 << 15;

std::string lengthText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

// Shewchuk's error bound for a 3x3 determinant of rounded coordinate differences
// expanded by cofactors, errboundA = (7 + 56ε)ε × permanent, ε = 2⁻⁵³ (the filter
// of orient3d in predicates.cpp, applied here to the face's cached cofactors).
constexpr double kEps = 0x1p-53;
constexpr double kOrientBound = (7 + 56 * kEps) * kEps;

// An outside point with its coordinates: conflict lists are read in order, so
// the points' positions stream from them instead of being gathered by index.
struct Candidate {
    Vec3 p;
    uint32_t index;
};

struct Face {
    uint32_t v[3];
    uint32_t neighbour[3];  // across edge v[i] -> v[(i + 1) % 3]
    Vec3 normal;            // (v1 - v0) × (v2 - v0) in floating point
    Vec3 permanent;         // the same products in absolute value, summed: the error bound's scale
    double coarse_bound;    // the error bound for any point of the input's box (side(): tried first)
    bool alive = true;
    Vec3 origin;            // the position of v[0]
    uint32_t farthest = kNone;      // the outside point highest above this face
    double farthest_height = 0;
    std::vector<Candidate> outside;  // points strictly above this face
};

// note: point ids and the up to 2n - 4 triangle ids are uint32, UINT32_MAX meaning none.
void checkPointCount(size_t n) {
    if (n > (size_t{1} << 31))
        throw Error(Errc::Geometry, std::to_string(n) +
                                        " points: the hull takes at most 2^31; thin the points (e.g. weld or sample them) first");
}

// The seed's tests on exact predicates: q off the line ab in some coordinate plane.
bool offLine(Vec3 pa, Vec3 pb, Vec3 pq) {
    return orient2d(pa.x, pa.y, pb.x, pb.y, pq.x, pq.y) != 0 || orient2d(pa.y, pa.z, pb.y, pb.z, pq.y, pq.z) != 0 ||
           orient2d(pa.x, pa.z, pb.x, pb.z, pq.x, pq.z) != 0;
}

class Builder {
public:
    Builder(std::span<const Vec3> points, double rel_tol, int threads)
        : p_(points), rel_tol_(rel_tol), threads_(resolveThreads(threads)) {}

    HullTriangulation run() {
        seed();
        for (uint32_t f = 0; f < 4; ++f)
            if (!faces_[f].outside.empty()) pending_.push_back(f);
        while (!pending_.empty()) {
            const uint32_t f = pending_.back();
            pending_.pop_back();
            if (!faces_[f].alive || faces_[f].outside.empty()) continue;
            addPoint(f);
            for (uint32_t g : created_)
                if (!faces_[g].outside.empty()) pending_.push_back(g);
        }
        return collect();
    }

private:
    int orient(const Face& f, Vec3 q) const { return orient3d(p_[f.v[0]], p_[f.v[1]], p_[f.v[2]], q); }

    // The exact sign of orient3d(f, q), from the face's cached cofactors when the
    // floating-point value is beyond its error bound (almost always), else from
    // the exact predicate. `height` is the floating-point value, which ranks the
    // points above one face.
    //
    // First against the face's coarse bound, the error bound with each |q - origin|
    // component replaced by the input box's extent on that axis, which is at least
    // as large (rounding is monotone): one comparison settles almost every point,
    // and only those within it of the plane pay for the bound of their own offset.
    int side(const Face& f, Vec3 q, double& height) const {
        const Vec3 w = q - f.origin;
        height = dot(f.normal, w);
        if (height > f.coarse_bound) return 1;
        if (height < -f.coarse_bound) return -1;
        const double bound =
            kOrientBound * (std::fabs(w.x) * f.permanent.x + std::fabs(w.y) * f.permanent.y + std::fabs(w.z) * f.permanent.z);
        if (height > bound) return 1;
        if (height < -bound) return -1;
        return orient(f, q);
    }

    void seed() {
        const auto n = static_cast<uint32_t>(p_.size());  // below 2^31: checked in triangulatedHull
        Aabb box;
        for (const Vec3& q : p_) box.grow(q);
        extent_ = box.hi - box.lo;  // every |q - origin| component is at most this, rounded (monotone)
        auto [a, b, c, d] = hullSeed(p_, HullOptions{.rel_tol = rel_tol_});
        if (orient3d(p_[a], p_[b], p_[c], p_[d]) > 0) std::swap(b, c);  // d below (a, b, c): faces point outward

        // The tetrahedron's faces, counter-clockwise from outside, and their
        // neighbours across each edge.
        const uint32_t tri[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
        const uint32_t adj[4][3] = {{1, 2, 3}, {3, 2, 0}, {1, 3, 0}, {2, 1, 0}};
        for (int f = 0; f < 4; ++f) {
            const uint32_t id = newFace(tri[f][0], tri[f][1], tri[f][2]);
            for (int k = 0; k < 3; ++k) faces_[id].neighbour[k] = adj[f][k];
        }
        fan_.assign(n, kNone);
        created_ = {0, 1, 2, 3};
        assignAll(n, [&](size_t begin, size_t end, auto take) {
            for (auto i = static_cast<uint32_t>(begin); i < end; ++i)
                if (i != a && i != b && i != c && i != d) take(Candidate{p_[i], i});
        });
    }

    // Hands `count` candidates to the faces of created_, as assign() does one
    // by one in order: walk(begin, end, take) calls take(candidate) for the
    // candidates [begin, end) of the sequence, in order. Large batches go out
    // in contiguous ranges, one per thread, each into lists of its own that
    // are then appended in range order: each face's list, and its farthest
    // point (the highest, ties to the lowest index), are those of the
    // one-thread order.
    template <class Walk>
    void assignAll(size_t count, Walk walk) {
        if (threads_ == 1 || count < kParallelAssign) {
            walk(size_t{0}, count, [this](const Candidate& c) { assign(c); });
            return;
        }
        const size_t parts = static_cast<size_t>(threads_);
        const size_t faces = created_.size();
        std::vector<std::vector<Candidate>> lists(parts * faces);
        struct Best {
            uint32_t index = kNone;
            double height = 0;
        };
        std::vector<Best> best(parts * faces);
        parallelChunks(parts, 1, threads_, [&](size_t part, size_t) {
            walk(count * part / parts, count * (part + 1) / parts, [&](const Candidate& c) {
                for (size_t j = 0; j < faces; ++j) {
                    double h;
                    if (side(faces_[created_[j]], c.p, h) <= 0) continue;
                    lists[part * faces + j].push_back(c);
                    Best& b = best[part * faces + j];
                    if (b.index == kNone || h > b.height || (h == b.height && c.index < b.index)) b = {c.index, h};
                    return;
                }
            });
        });
        for (size_t j = 0; j < faces; ++j) {
            Face& f = faces_[created_[j]];
            for (size_t part = 0; part < parts; ++part) {
                const std::vector<Candidate>& l = lists[part * faces + j];
                f.outside.insert(f.outside.end(), l.begin(), l.end());
                const Best& b = best[part * faces + j];
                if (b.index != kNone &&
                    (f.farthest == kNone || b.height > f.farthest_height || (b.height == f.farthest_height && b.index < f.farthest)))
                    f.farthest = b.index, f.farthest_height = b.height;
            }
        }
    }

    // A face (a, b, c), in a recycled slot when one is free (its outside list
    // keeps its capacity, which saves most allocations on large inputs).
    uint32_t newFace(uint32_t a, uint32_t b, uint32_t c) {
        uint32_t id;
        if (!free_.empty()) {
            id = free_.back();
            free_.pop_back();
        } else {
            id = static_cast<uint32_t>(faces_.size());
            faces_.emplace_back();
            mark_.push_back(0);
        }
        Face& f = faces_[id];
        f.v[0] = a, f.v[1] = b, f.v[2] = c;
        const Vec3 u = p_[b] - p_[a], w = p_[c] - p_[a];
        f.origin = p_[a];
        f.normal = cross(u, w);
        f.permanent = {std::fabs(u.y * w.z) + std::fabs(u.z * w.y), std::fabs(u.z * w.x) + std::fabs(u.x * w.z),
                       std::fabs(u.x * w.y) + std::fabs(u.y * w.x)};
        f.coarse_bound = kOrientBound * (extent_.x * f.permanent.x + extent_.y * f.permanent.y + extent_.z * f.permanent.z);
        f.alive = true;
        f.farthest = kNone;
        f.farthest_height = 0;
        return id;
    }

    // The candidate goes to the first face of created_ it is strictly above.
    void assign(const Candidate& q) {
        for (uint32_t id : created_) {
            Face& f = faces_[id];
            double h;
            if (side(f, q.p, h) <= 0) continue;
            f.outside.push_back(q);
            // Ties go to the lowest index, so a repeated corner enters as its first copy
            // (copies always share an outside list: every test treats them alike).
            if (f.farthest == kNone || h > f.farthest_height || (h == f.farthest_height && q.index < f.farthest))
                f.farthest = q.index, f.farthest_height = h;
            return;
        }
    }

    // Adds the farthest outside point of face `start`; the new faces are created_.
    // note: kept out of line: inlined into run(), the hot loop below lost about
    // 10% on a million points in a ball (bench/before_after.py, hull row).
    [[gnu::noinline]] void addPoint(uint32_t start) {
        const uint32_t q = faces_[start].farthest;
        const Vec3 apex = p_[q];
        // Visible faces, grown from `start` across neighbours q is strictly above.
        // mark_: 2·epoch for visible, 2·epoch + 1 for tested and not visible.
        ++epoch_;
        const uint32_t kVisible = 2 * epoch_, kHidden = 2 * epoch_ + 1;
        visible_.assign(1, start);
        mark_[start] = kVisible;
        for (size_t i = 0; i < visible_.size(); ++i)
            for (uint32_t g : faces_[visible_[i]].neighbour) {
                if (mark_[g] == kVisible || mark_[g] == kHidden) continue;
                double h;
                if (side(faces_[g], apex, h) > 0) {
                    mark_[g] = kVisible;
                    visible_.push_back(g);
                } else {
                    mark_[g] = kHidden;
                }
            }
        // Horizon edges a -> b (as they run in the visible face) and the face beyond.
        horizon_.clear();
        for (uint32_t f : visible_)
            for (int k = 0; k < 3; ++k) {
                const uint32_t g = faces_[f].neighbour[k];
                if (mark_[g] == kHidden) horizon_.push_back({faces_[f].v[k], faces_[f].v[(k + 1) % 3], g});
            }
        for (uint32_t f : visible_) faces_[f].alive = false;
        // The fan: one face (a, b, q) per horizon edge, linked to the face beyond
        // and, through fan_ (horizon vertex -> the new face starting there), to
        // its two fan neighbours.
        created_.clear();
        for (const HorizonEdge& e : horizon_) {
            const uint32_t id = newFace(e.a, e.b, q);
            faces_[id].neighbour[0] = e.beyond;
            Face& beyond = faces_[e.beyond];
            for (int k = 0; k < 3; ++k)
                if (beyond.v[k] == e.b && beyond.v[(k + 1) % 3] == e.a) beyond.neighbour[k] = id;
            fan_[e.a] = id;
            created_.push_back(id);
        }
        for (uint32_t id : created_) {
            const uint32_t next = fan_[faces_[id].v[1]];  // (b, c, q) shares edge b-q
            assert(next != kNone);
            faces_[id].neighbour[1] = next;
            faces_[next].neighbour[2] = id;
        }
        // The removed faces' points go to the new faces; only then are the removed
        // slots free (so no list is copied to a side buffer on the way).
        size_t moving = 0;
        for (uint32_t f : visible_) moving += faces_[f].outside.size();
        if (threads_ > 1 && moving >= kParallelAssign) {
            // The visible faces' lists, one after the other, as one sequence.
            std::vector<size_t> first(visible_.size() + 1, 0);
            for (size_t i = 0; i < visible_.size(); ++i) first[i + 1] = first[i] + faces_[visible_[i]].outside.size();
            assignAll(moving, [&](size_t begin, size_t end, auto take) {
                size_t i = static_cast<size_t>(std::upper_bound(first.begin(), first.end(), begin) - first.begin()) - 1;
                for (size_t k = begin; k < end; ++i) {
                    const std::vector<Candidate>& list = faces_[visible_[i]].outside;
                    const size_t stop = std::min(end, first[i + 1]);
                    for (; k < stop; ++k)
                        if (list[k - first[i]].index != q) take(list[k - first[i]]);
                }
            });
        }
        for (uint32_t f : visible_) {
            std::vector<Candidate>& out = faces_[f].outside;
            if (!(threads_ > 1 && moving >= kParallelAssign))
                for (const Candidate& c : out)
                    if (c.index != q) assign(c);
            // A reused slot keeps a small list's memory (no allocation when
            // it fills again) but not a large one's: the first faces hold
            // every point, and their slots would hold that much for good
            // (74 MB of the hull of spot_loop4's vertices at its peak).
            if (out.capacity() > kKeptOutside) std::vector<Candidate>().swap(out);
            else out.clear();
            free_.push_back(f);
        }
    }

    HullTriangulation collect() const {
        std::vector<uint32_t> index(faces_.size(), kNone);
        HullTriangulation r;
        for (size_t f = 0; f < faces_.size(); ++f)
            if (faces_[f].alive) {
                index[f] = static_cast<uint32_t>(r.triangles.size());
                r.triangles.push_back({faces_[f].v[0], faces_[f].v[1], faces_[f].v[2]});
            }
        r.neighbours.reserve(r.triangles.size());
        for (const Face& f : faces_)
            if (f.alive) r.neighbours.push_back({index[f.neighbour[0]], index[f.neighbour[1]], index[f.neighbour[2]]});
        return r;
    }

    struct HorizonEdge {
        uint32_t a, b, beyond;
    };

    std::span<const Vec3> p_;
    double rel_tol_;
    int threads_;
    Vec3 extent_{};  // the input box's side lengths
    std::vector<Face> faces_;
    std::vector<uint32_t> mark_;
    uint32_t epoch_ = 0;
    std::vector<uint32_t> free_, pending_, visible_, created_, fan_;
    std::vector<HorizonEdge> horizon_;
};

// Coplanar groups of hull triangles -> convex polygon faces over input indices.
class Merger {
public:
    Merger(std::span<const Vec3> points, const HullTriangulation& hull) : p_(points), h_(hull) {}

    ConvexHull run() {
        groupCoplanar();
        traceLoops();
        return canonical();
    }

private:
    // Triangle u's vertex opposite the edge it shares with t lies in t's plane.
    bool coplanar(uint32_t t, uint32_t u) const {
        const Triangle& a = h_.triangles[t];
        const Triangle& b = h_.triangles[u];
        for (uint32_t v : b)
            if (v != a[0] && v != a[1] && v != a[2]) return orient3d(p_[a[0]], p_[a[1]], p_[a[2]], p_[v]) == 0;
        return true;
    }

    void groupCoplanar() {
        const size_t n = h_.triangles.size();
        group_.assign(n, kNone);
        std::vector<uint32_t> stack;
        for (size_t t = 0; t < n; ++t) {
            if (group_[t] != kNone) continue;
            const uint32_t g = groups_++;
            group_[t] = g;
            stack.assign(1, static_cast<uint32_t>(t));
            while (!stack.empty()) {
                const uint32_t s = stack.back();
                stack.pop_back();
                for (uint32_t u : h_.neighbours[s])
                    if (group_[u] == kNone && coplanar(s, u)) group_[u] = g, stack.push_back(u);
            }
        }
    }

    // Each group's boundary half-edges form one loop (a convex face of the hull);
    // loops_ holds them over input indices, in group order.
    void traceLoops() {
        // Triangles by group (counting sort).
        const Csr<uint32_t> by_group = buildCsr<uint32_t>(groups_, [&](auto&& emit) {
            for (size_t t = 0; t < group_.size(); ++t) emit(group_[t], static_cast<uint32_t>(t));
        });

        std::vector<uint32_t> next(p_.size(), kNone);
        std::vector<uint32_t> stamp(p_.size(), kNone);
        planes_at_.assign(p_.size(), 0);
        loops_.face_offsets.assign(1, 0);
        for (uint32_t g = 0; g < groups_; ++g) {
            uint32_t first = kNone, edges = 0;
            for (const uint32_t t : by_group.row(g)) {
                for (int k = 0; k < 3; ++k)
                    if (group_[h_.neighbours[t][k]] != g) {
                        const uint32_t a = h_.triangles[t][k], b = h_.triangles[t][(k + 1) % 3];
                        next[a] = b, stamp[a] = g, ++edges;
                        if (first == kNone) first = a;
                    }
            }
            uint32_t v = first, count = 0;
            do {
                assert(stamp[v] == g);
                loops_.corners.push_back(v);
                ++planes_at_[v];
                v = next[v];
                ++count;
            } while (v != first && count <= edges);
            assert(count == edges && v == first);  // one simple loop
            loops_.face_offsets.push_back(static_cast<uint32_t>(loops_.corners.size()));
        }
    }

    // Corners (three or more planes) in input order; faces rotated to start at
    // their lexicographically smallest corner (so that fanning them depends on
    // the geometry only) and ordered by their first two corners.
    ConvexHull canonical() const {
        ConvexHull r;
        std::vector<uint32_t> index(p_.size(), kNone);
        for (size_t i = 0; i < p_.size(); ++i)
            if (planes_at_[i] >= 3) {
                index[i] = static_cast<uint32_t>(r.source.size());
                r.source.push_back(static_cast<uint32_t>(i));
            }
        // The loops without their non-corners, each rotated to its smallest corner.
        PolygonMesh faces;
        faces.corners.reserve(loops_.corners.size());
        for (size_t f = 0; f < loops_.faceCount(); ++f) {
            const size_t begin = faces.corners.size();
            for (uint32_t v : loops_.face(f))
                if (index[v] != kNone) faces.corners.push_back(v);
            const auto first = faces.corners.begin() + static_cast<std::ptrdiff_t>(begin);
            assert(faces.corners.end() - first >= 3);
            std::rotate(first, std::min_element(first, faces.corners.end(), [&](uint32_t a, uint32_t b) { return lexLess(p_[a], p_[b]); }),
                        faces.corners.end());
            faces.face_offsets.push_back(static_cast<uint32_t>(faces.corners.size()));
        }
        // Faces by (first corner, second corner) in output numbering: a counting
        // sort by the first, then each run by the second (no two faces share both).
        const size_t nv = r.source.size();
        Csr<uint32_t> by_first = buildCsr<uint32_t>(nv, [&](auto&& emit) {
            for (size_t f = 0; f < faces.faceCount(); ++f) emit(index[faces.face(f)[0]], static_cast<uint32_t>(f));
        });
        for (size_t v = 0; v < nv; ++v) {
            const std::span<uint32_t> run = by_first.row(v);
            std::sort(run.begin(), run.end(), [&](uint32_t a, uint32_t b) { return index[faces.face(a)[1]] < index[faces.face(b)[1]]; });
        }
        const std::vector<uint32_t>& order = by_first.items;
        PolygonMesh& m = r.polyhedron.boundary;
        m.positions.reserve(r.source.size());
        for (uint32_t i : r.source) m.positions.push_back(p_[i]);
        m.corners.reserve(faces.corners.size());
        m.face_offsets.reserve(order.size() + 1);
        for (uint32_t f : order) {
            for (uint32_t v : faces.face(f)) m.corners.push_back(index[v]);
            m.face_offsets.push_back(static_cast<uint32_t>(m.corners.size()));
        }
        r.polyhedron.planes.reserve(m.faceCount());
        for (size_t f = 0; f < m.faceCount(); ++f) r.polyhedron.planes.push_back(facePlane(m.positions, m.face(f)));
        return r;
    }

    std::span<const Vec3> p_;
    const HullTriangulation& h_;
    std::vector<uint32_t> group_;
    uint32_t groups_ = 0;
    PolygonMesh loops_;               // positions unused: corners are input indices
    std::vector<uint32_t> planes_at_;  // per input point: the faces whose loop passes through it
};

}  // namespace

std::array<uint32_t, 4> hullSeed(std::span<const Vec3> p, const HullOptions& options) {
    checkPointCount(p.size());
    const auto n = static_cast<uint32_t>(p.size());
    if (n < 4) throw Error(Errc::Geometry, "a 3D hull needs at least four points, got " + std::to_string(n) +
                                                "; give at least four points that are not all on one plane");
    // One pass: the bounding box and a, the lowest point (lexicographically).
    Aabb box;
    uint32_t a = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const Vec3 q = p[i];
        box.grow(q);
        if (lexLess(q, p[a])) a = i;
    }
    const double tol = options.rel_tol * box.diagonal();
    const std::string within = " within " + lengthText(tol) + " (" + lengthText(options.rel_tol) + " of the bounding-box diagonal)";
    uint32_t b = a;
    double best = -1;
    for (uint32_t i = 0; i < n; ++i) {
        const double d = lengthSquared(p[i] - p[a]);
        if (d > best) best = d, b = i;
    }
    if (p[b] == p[a] || !(std::sqrt(best) > tol))
        throw Error(Errc::Geometry, "all points are coincident" + within + "; a hull needs points spanning 3D");
    // c: not on the line ab (exactly), the farthest such in floating point.
    const Vec3 ab = p[b] - p[a];
    uint32_t c = kNone;
    best = -1;
    for (uint32_t i = 0; i < n; ++i) {
        const double d = lengthSquared(cross(ab, p[i] - p[a]));
        if (d > best && offLine(p[a], p[b], p[i])) best = d, c = i;
    }
    if (c == kNone || !(std::sqrt(best) / length(ab) > tol))
        throw Error(Errc::Geometry, "all points are collinear" + within + "; a hull needs points spanning 3D");
    const Vec3 normal = cross(ab, p[c] - p[a]);
    uint32_t d = kNone;
    best = -1;
    for (uint32_t i = 0; i < n; ++i) {
        const double h = std::fabs(dot(normal, p[i] - p[a]));
        if (h > best && orient3d(p[a], p[b], p[c], p[i]) != 0) best = h, d = i;
    }
    if (d == kNone || !(best / length(normal) > tol))
        throw Error(Errc::Geometry, "all points are coplanar" + within + "; a hull needs points spanning 3D");
    return {a, b, c, d};
}

HullTriangulation triangulatedHull(std::span<const Vec3> points, const HullOptions& options) {
    checkPointCount(points.size());
    for (const Vec3& p : points)
        if (!isFinite(p)) throw Error(Errc::Geometry, "a point is not finite; the hull needs finite coordinates");
    return Builder(points, options.rel_tol, options.threads).run();
}

ConvexHull convexHull(std::span<const Vec3> points, const HullOptions& options) {
    const HullTriangulation hull = triangulatedHull(points, options);
    return Merger(points, hull).run();
}

VerifiedHull verifiedHull(std::span<const Vec3> points, const HullOptions& options) {
    // note: not an aggregate initialiser around convexHull, which throws for
    // flat input: GCC 12.2 then destroys an earlier member twice when its
    // default member initialiser allocates (PolygonMesh's face_offsets{0}):
    // a double free, seen here and reproduced in a ten-line program.
    VerifiedHull out;
    out.hull = convexHull(points, options);
    for (const Vec3& p : points) out.box.grow(p);
    out.tolerance = absoluteTolerance(out.box, options.rel_tol);
    out.max_outside = maxOutsideDistance(out.hull.polyhedron, points);
    if (!(out.max_outside <= out.tolerance))
        throw Error(Errc::Internal, "an input point is " + std::to_string(out.max_outside) +
                                        " outside the hull, beyond the tolerance " + std::to_string(out.tolerance) +
                                        "; please report this input");
    return out;
}

}  // namespace solidkit
