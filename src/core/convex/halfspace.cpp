// Convex polytopes by their planes (the talk Interaction With 3D Geometry,
// slides 34-39: cropping a convex, CSG on convex pieces, robust cropping).
//
// clip(p, h), the one operation everything else is made of:
// 1. The side of h at every corner, exactly (planeSideAtMeet of the corner's
//    three planes): above, on or below.
// 2. Each face's corner cycle is walked: corners on or below are kept, an edge
//    whose ends are strictly on opposite sides gives a new corner, the meet of
//    the edge's two faces and h (one per edge, shared by both faces). The
//    stretch of a face's boundary cut away is replaced by one edge along h.
// 3. Faces left with no corner strictly below h have no area and are dropped;
//    their edges were on h, so their neighbours now see h there.
// 4. h's own face is the cycle of the edges along h, reversed.
// No point is computed for a decision: the rounded corners only size the
// sliver tolerance (halfspace.h, "Slivers").
#include "core/convex/halfspace.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "core/base/error.h"
#include "core/base/hash.h"
#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

constexpr uint32_t kNone = UINT32_MAX;

template <class P>
int sideOfCorner(const BasicPolytope<P>& p, uint32_t c, const P& h) {
    const std::array<uint32_t, 3>& t = p.corners[c];
    return planeSideAtMeet(p.planes[t[0]], p.planes[t[1]], p.planes[t[2]], h);
}

template <class P>
Vec3 roundedMeet(const P& a, const P& b, const P& c) {
    Vec3 x;
    if (!planeMeet(a, b, c, x)) throw Error(Errc::Internal, "halfspace: a corner's planes do not meet in one point");
    return x;
}

template <class P>
double cornerDiagonal(const BasicPolytope<P>& p) {
    Aabb box;
    for (const Vec3& x : p.points) box.grow(x);
    return box.diagonal();
}

// The polytope clipped by h. `tolerance` < 0: no sliver policy.
template <class P>
BasicClipResult<P> clipImpl(const BasicPolytope<P>& p, const P& h, double tolerance) {
    BasicClipResult<P> out;
    std::vector<uint32_t>& face_source = out.face_source;
    if (p.empty()) {
        out.outcome = ClipOutcome::Emptied;
        return out;
    }
    auto unchanged = [&](ClipOutcome outcome) {
        out.polytope = p;
        out.outcome = outcome;
        face_source.resize(p.faceCount());
        for (uint32_t f = 0; f < p.faceCount(); ++f) face_source[f] = f;
        return std::move(out);
    };
    const size_t corner_count = p.corners.size();
    std::vector<int> side(corner_count);
    bool any_above = false, any_below = false;
    for (uint32_t c = 0; c < corner_count; ++c) {
        side[c] = sideOfCorner(p, c, h);
        any_above = any_above || side[c] > 0;
        any_below = any_below || side[c] < 0;
    }
    if (!any_above) return unchanged(ClipOutcome::Missed);
    if (!any_below) {
        out.outcome = ClipOutcome::Emptied;
        return out;
    }

    // Corners of the result: kept corners of p (ids below corner_count) and new
    // ones on crossed edges (ids from corner_count on), keyed by the edge's two faces.
    const uint32_t h_face = static_cast<uint32_t>(p.faceCount());
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_corner;
    std::vector<std::array<uint32_t, 3>> new_triples;
    auto crossing = [&](uint32_t f, uint32_t g) {
        const std::pair<uint32_t, uint32_t> key{std::min(f, g), std::max(f, g)};
        const uint32_t next_id = static_cast<uint32_t>(corner_count + new_triples.size());
        const auto [it, inserted] = edge_corner.try_emplace(key, next_id);
        if (inserted) new_triples.push_back({key.first, key.second, h_face});
        return it->second;
    };

    const size_t face_count = p.faceCount();
    std::vector<std::vector<uint32_t>> cycle(face_count), across(face_count);
    std::vector<char> dropped(face_count, 0);
    for (uint32_t f = 0; f < face_count; ++f) {
        const std::span<const uint32_t> fc = p.faceCorners(f), fn = p.faceNeighbours(f);
        const size_t k = fc.size();
        bool has_below = false;
        for (size_t i = 0; i < k; ++i) {
            const uint32_t a = fc[i], b = fc[(i + 1) % k], g = fn[i];
            const int sa = side[a], sb = side[b];
            // Each emitted corner carries the face across the edge to the next
            // emitted one: the old edge's neighbour while the edge is kept, h
            // where the boundary above h is replaced by the cut.
            if (sa <= 0) {
                cycle[f].push_back(a);
                has_below = has_below || sa < 0;
                if (sb <= 0) {
                    across[f].push_back(g);
                } else if (sa < 0) {
                    across[f].push_back(g);
                    cycle[f].push_back(crossing(f, g));
                    across[f].push_back(h_face);
                } else {
                    across[f].push_back(h_face);
                }
            } else if (sb < 0) {
                cycle[f].push_back(crossing(f, g));
                across[f].push_back(g);
            }
        }
        dropped[f] = !has_below;
    }
    // note: a dropped face has no corner strictly below h, so what is left of
    // it lies in h: an edge that had it across now has h across.
    for (uint32_t f = 0; f < face_count; ++f)
        if (!dropped[f])
            for (uint32_t& g : across[f])
                if (g != h_face && dropped[g]) g = h_face;

    // h's face: every edge u -> v with h across, seen from h as v -> u.
    std::map<uint32_t, std::pair<uint32_t, uint32_t>> h_next;  // v -> (u, the face across)
    uint32_t h_start = kNone;
    for (uint32_t f = 0; f < face_count; ++f) {
        if (dropped[f]) continue;
        const size_t k = cycle[f].size();
        for (size_t i = 0; i < k; ++i) {
            if (across[f][i] != h_face) continue;
            const uint32_t u = cycle[f][i], v = cycle[f][(i + 1) % k];
            if (!h_next.try_emplace(v, std::pair{u, f}).second)
                throw Error(Errc::Internal, "halfspace: two edges along the cut leave one corner");
            if (h_start == kNone) h_start = v;
        }
    }
    std::vector<uint32_t> h_cycle, h_across;
    for (uint32_t v = h_start; h_cycle.size() <= h_next.size();) {
        const auto it = h_next.find(v);
        if (it == h_next.end()) throw Error(Errc::Internal, "halfspace: the cut's boundary is not a cycle");
        h_cycle.push_back(v);
        h_across.push_back(it->second.second);
        v = it->second.first;
        if (v == h_start) break;
    }
    if (h_cycle.size() != h_next.size() || h_cycle.size() < 3)
        throw Error(Errc::Internal, "halfspace: the cut's boundary is not one cycle of three or more corners");

    // Renumber faces (kept ones in order, then h) and corners (in order of first use).
    std::vector<uint32_t> face_id(face_count + 1, kNone);
    BasicPolytope<P>& r = out.polytope;
    for (uint32_t f = 0; f < face_count; ++f) {
        if (dropped[f]) continue;
        face_id[f] = static_cast<uint32_t>(r.planes.size());
        r.planes.push_back(p.planes[f]);
        face_source.push_back(f);
    }
    face_id[h_face] = static_cast<uint32_t>(r.planes.size());
    r.planes.push_back(h);
    face_source.push_back(kNone);
    cycle.push_back(std::move(h_cycle));
    across.push_back(std::move(h_across));
    dropped.push_back(0);

    std::vector<uint32_t> corner_id(corner_count + new_triples.size(), kNone);
    std::vector<std::vector<uint32_t>> corner_faces;  // the faces around each corner of the result
    std::vector<uint32_t> new_corners;                // result ids of the corners the cut made
    for (uint32_t f = 0; f <= face_count; ++f) {
        if (dropped[f]) continue;
        for (size_t i = 0; i < cycle[f].size(); ++i) {
            uint32_t& id = corner_id[cycle[f][i]];
            if (id == kNone) {
                const uint32_t old = cycle[f][i];
                id = static_cast<uint32_t>(r.corners.size());
                if (old < corner_count) {
                    r.corners.push_back(p.corners[old]);
                    r.points.push_back(p.points[old]);
                } else {
                    r.corners.push_back(new_triples[old - corner_count]);
                    r.points.push_back({});
                    new_corners.push_back(id);
                }
                corner_faces.emplace_back();
            }
            corner_faces[id].push_back(face_id[f]);
            r.face_corners.push_back(id);
            r.face_neighbours.push_back(face_id[across[f][i]]);
        }
        r.face_offsets.push_back(static_cast<uint32_t>(r.face_corners.size()));
    }

    // Corner triples in the result's face ids; a corner whose triple named a
    // dropped face takes the first triple of its own faces that meets in one point.
    for (uint32_t c = 0; c < r.corners.size(); ++c) {
        std::array<uint32_t, 3>& t = r.corners[c];
        const bool whole = face_id[t[0]] != kNone && face_id[t[1]] != kNone && face_id[t[2]] != kNone;
        if (whole) {
            for (uint32_t& f : t) f = face_id[f];
            continue;
        }
        std::vector<uint32_t>& fs = corner_faces[c];
        std::sort(fs.begin(), fs.end());
        bool found = false;
        for (size_t i = 0; i < fs.size() && !found; ++i)
            for (size_t j = i + 1; j < fs.size() && !found; ++j)
                for (size_t l = j + 1; l < fs.size() && !found; ++l)
                    if (planesMeetInOnePoint(r.planes[fs[i]], r.planes[fs[j]], r.planes[fs[l]])) {
                        t = {fs[i], fs[j], fs[l]};
                        found = true;
                    }
        if (!found) throw Error(Errc::Internal, "halfspace: a corner has no three faces that meet in one point");
    }
    for (uint32_t c : new_corners) {
        const std::array<uint32_t, 3>& t = r.corners[c];
        r.points[c] = roundedMeet(r.planes[t[0]], r.planes[t[1]], r.planes[t[2]]);
    }

    if (tolerance >= 0) {
        for (uint32_t c : new_corners)
            for (uint32_t o = 0; o < r.points.size(); ++o)
                if (o != c && !(length(r.points[o] - r.points[c]) > tolerance))
                    return unchanged(ClipOutcome::SliverSetAside);
    }
    out.outcome = ClipOutcome::Cut;
    return out;
}

// `what` names the plane in the message ("plane 3", "the cutting plane").
void requireValidPlane(const Plane& p, const std::string& what) {
    if (!isFinite(p.n) || !std::isfinite(p.d))
        throw Error(Errc::InvalidInput, what + " has a non-finite coefficient; give finite n and d");
    if (p.n.x == 0 && p.n.y == 0 && p.n.z == 0)
        throw Error(Errc::InvalidInput, what + " has a zero normal; give a nonzero n");
}

void requireValidPlane(const PointPlane& p, const std::string& what) {
    if (!isFinite(p.a) || !isFinite(p.b) || !isFinite(p.c))
        throw Error(Errc::InvalidInput, what + " has a non-finite point; give finite points");
    // Collinear exactly when every projection on two axes is.
    if (orient2d(p.a.x, p.a.y, p.b.x, p.b.y, p.c.x, p.c.y) == 0 && orient2d(p.a.y, p.a.z, p.b.y, p.b.z, p.c.y, p.c.z) == 0 &&
        orient2d(p.a.z, p.a.x, p.b.z, p.b.x, p.c.z, p.c.x) == 0)
        throw Error(Errc::InvalidInput, what + " is given by three collinear points; give three points that span a plane");
}

// How far from the origin the plane can pass: |d| / |n|, or for a plane
// through three points, their largest coordinate (an upper bound).
double planeScale(const Plane& p) { return std::fabs(p.d) / length(p.n); }
double planeScale(const PointPlane& p) {
    double s = 0;
    for (const Vec3& x : {p.a, p.b, p.c}) s = std::max({s, std::fabs(x.x), std::fabs(x.y), std::fabs(x.z)});
    return s;
}

// The smallest power of two >= x (x > 0).
double powerOfTwoAtLeast(double x) {
    const double p = std::ldexp(1.0, std::ilogb(x));
    return p < x ? 2 * p : p;
}

}  // namespace

template <class P>
BasicPolytope<P> boxPolytope(const Aabb& box) {
    if (!isFinite(box.lo) || !isFinite(box.hi) || !(box.lo.x < box.hi.x && box.lo.y < box.hi.y && box.lo.z < box.hi.z))
        throw Error(Errc::Geometry, "the box is empty, flat or not finite; give lo < hi in every axis");
    BasicPolytope<P> p;
    // Corner i has bit 0 for +x, bit 1 for +y, bit 2 for +z; faces are
    // counter-clockwise seen from outside.
    for (uint32_t i = 0; i < 8; ++i) {
        p.corners.push_back({(i & 1) ? 1u : 0u, (i & 2) ? 3u : 2u, (i & 4) ? 5u : 4u});
        p.points.push_back(
            {(i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z});
    }
    const uint32_t faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& face : faces) {
        p.face_corners.insert(p.face_corners.end(), face, face + 4);
        p.face_offsets.push_back(static_cast<uint32_t>(p.face_corners.size()));
    }
    if constexpr (std::is_same_v<P, Plane>) {
        p.planes = {{{-1, 0, 0}, box.lo.x}, {{1, 0, 0}, -box.hi.x}, {{0, -1, 0}, box.lo.y},
                    {{0, 1, 0}, -box.hi.y}, {{0, 0, -1}, box.lo.z}, {{0, 0, 1}, -box.hi.z}};
    } else {
        // Counter-clockwise from outside: orient3d is positive outside.
        for (const auto& face : faces) p.planes.push_back({p.points[face[0]], p.points[face[1]], p.points[face[2]]});
    }
    // The face across edge a -> b is the other face holding b -> a.
    for (uint32_t f = 0; f < 6; ++f)
        for (uint32_t i = 0; i < 4; ++i) {
            const uint32_t a = faces[f][i], b = faces[f][(i + 1) % 4];
            for (uint32_t g = 0; g < 6; ++g)
                for (uint32_t j = 0; j < 4; ++j)
                    if (faces[g][j] == b && faces[g][(j + 1) % 4] == a) p.face_neighbours.push_back(g);
        }
    return p;
}

namespace {

template <class P>
BasicPolytope<P> convexFromPlanesImpl(std::span<const P> planes, std::vector<uint32_t>* face_plane) {
    double scale = 0;
    for (size_t i = 0; i < planes.size(); ++i) {
        requireValidPlane(planes[i], "plane " + std::to_string(i));
        scale = std::max(scale, planeScale(planes[i]));
    }
    const double base = scale > 0 ? powerOfTwoAtLeast(2 * scale) : 1.0;
    bool emptied = false;
    double reach = base;
    for (int attempt = 0; attempt < 4; ++attempt) {
        reach = std::ldexp(base, 20 * attempt);
        BasicPolytope<P> p = boxPolytope<P>({{-reach, -reach, -reach}, {reach, reach, reach}});
        // source[f]: the input plane of face f, kNone for the box's.
        std::vector<uint32_t> source(6, kNone);
        emptied = false;
        for (size_t i = 0; i < planes.size(); ++i) {
            BasicClipResult<P> r = clipImpl(p, planes[i], -1);
            const std::vector<uint32_t>& face_source = r.face_source;
            if (r.outcome == ClipOutcome::Emptied) {
                emptied = true;
                break;
            }
            std::vector<uint32_t> next(face_source.size());
            for (size_t f = 0; f < face_source.size(); ++f)
                next[f] = face_source[f] == kNone ? static_cast<uint32_t>(i) : source[face_source[f]];
            source = std::move(next);
            p = std::move(r.polytope);
        }
        if (!emptied && std::find(source.begin(), source.end(), kNone) == source.end()) {
            if (face_plane) *face_plane = std::move(source);
            return p;
        }
    }
    if (emptied)
        throw Error(Errc::Geometry,
                    "the planes bound no solid: their half-spaces n·x + d <= 0 share no interior; check that each "
                    "plane's normal points out of the solid");
    char reach_text[32];
    std::snprintf(reach_text, sizeof reach_text, "%.3g", reach);
    throw Error(Errc::Geometry, std::string("the planes do not bound a finite solid (it reaches ") + reach_text +
                                    " mesh units from the origin); add planes that close it (at least four, with "
                                    "normals in no common half-space)");
}

}  // namespace

PlanePolytope convexFromPlanes(std::span<const Plane> planes, std::vector<uint32_t>* face_plane) {
    return convexFromPlanesImpl(planes, face_plane);
}
PointPolytope convexFromPlanes(std::span<const PointPlane> planes, std::vector<uint32_t>* face_plane) {
    return convexFromPlanesImpl(planes, face_plane);
}

PlanePolytope convexFromPolyhedron(const ConvexPolyhedron& c) { return convexFromPlanes(c.planes); }
PlanePolytope convexFromHull(const ConvexHull& hull) { return convexFromPolyhedron(hull.polyhedron); }

ConvexPolyhedron toConvexPolyhedron(const PlanePolytope& p) {
    ConvexPolyhedron c;
    c.boundary.positions = p.points;
    for (size_t f = 0; f < p.faceCount(); ++f) {
        c.boundary.addFace(p.faceCorners(f));
        const Plane& q = p.planes[f];
        const double len = length(q.n);
        c.planes.push_back(len == 1 ? q : Plane{q.n / len, q.d / len});
    }
    return c;
}

namespace {

template <class P>
BasicClipResult<P> clipChecked(const BasicPolytope<P>& p, const P& plane, const ClipOptions& options) {
    requireValidPlane(plane, "the cutting plane");
    const double tolerance = options.rel_tol < 0 ? -1 : options.rel_tol * cornerDiagonal(p);
    return clipImpl(p, plane, tolerance);
}

}  // namespace

ClipResult clip(const PlanePolytope& p, const Plane& plane, const ClipOptions& options) { return clipChecked(p, plane, options); }
PointClipResult clip(const PointPolytope& p, const PointPlane& plane, const ClipOptions& options) {
    return clipChecked(p, plane, options);
}

Plane flipped(const Plane& plane) { return {-plane.n, -plane.d}; }
PointPlane flipped(const PointPlane& plane) { return {plane.a, plane.c, plane.b}; }

Intersection intersect(const PlanePolytope& a, const PlanePolytope& b, const ClipOptions& options) {
    Intersection out;
    if (b.empty()) return out;
    out.polytope = a;
    for (const Plane& plane : b.planes) {
        ClipResult r = clip(out.polytope, plane, options);
        if (r.outcome == ClipOutcome::SliverSetAside) ++out.sliver_cuts;
        out.polytope = std::move(r.polytope);
        if (out.polytope.empty()) break;
    }
    return out;
}

ConvexPieces subtract(const PlanePolytope& a, const PlanePolytope& b, const ClipOptions& options) {
    ConvexPieces out;
    if (a.empty()) return out;
    PlanePolytope rest = a;  // a ∩ below(b_0 .. b_{i-1})
    for (const Plane& plane : b.planes) {
        ClipResult below = clip(rest, plane, options);
        if (below.outcome == ClipOutcome::SliverSetAside) {
            ++out.sliver_cuts;
            continue;
        }
        if (below.outcome == ClipOutcome::Missed) continue;  // rest is below b_i: no piece above it
        if (below.outcome == ClipOutcome::Emptied) {
            // rest lies on or above b_i: all of it is outside b.
            out.pieces.push_back(std::move(rest));
            return out;
        }
        // note: rest has corners strictly on both sides of b_i, so the flipped
        // plane cuts it at the same new corners, which the policy has just
        // accepted: that cut is made without it.
        ClipResult above = clip(rest, flipped(plane), {.rel_tol = -1});
        out.pieces.push_back(std::move(above.polytope));
        rest = std::move(below.polytope);
    }
    return out;
}

QuantizeGrid quantizeGrid(const Aabb& box, int max_normal, int grid_bits) {
    if (max_normal < 1 || max_normal > (1 << 16))
        throw Error(Errc::Usage, "the quantised normal bound K = " + std::to_string(max_normal) +
                                     " is out of range; give 1 to 65536");
    if (grid_bits < 1 || grid_bits > 40)
        throw Error(Errc::Usage, "grid_bits = " + std::to_string(grid_bits) + " is out of range; give 1 to 40");
    const double diagonal = box.diagonal();
    if (!(diagonal > 0) || !std::isfinite(diagonal))
        throw Error(Errc::Geometry, "the box for the quantisation grid is empty or a point; give a box with extent");
    return {std::ldexp(powerOfTwoAtLeast(diagonal), -grid_bits), max_normal};
}

Plane quantize(const Plane& plane, const QuantizeGrid& grid) {
    requireValidPlane(plane, "the plane to quantise");
    const double largest = std::max(std::max(std::fabs(plane.n.x), std::fabs(plane.n.y)), std::fabs(plane.n.z));
    const double s = grid.max_normal / largest;
    Plane q;
    for (int k = 0; k < 3; ++k) q.n[k] = std::nearbyint(plane.n[k] * s);
    const double offset = std::nearbyint(plane.d * s / grid.unit);
    if (!(std::fabs(offset) <= 0x1p53))
        throw Error(Errc::Usage,
                    "a quantised plane's offset needs more than 2^53 grid units; use a coarser grid (fewer grid bits)");
    q.d = offset * grid.unit;
    return q;
}

void sortByCoefficientHash(std::span<Plane> planes) {
    auto key = [](const Plane& p) {
        auto bits = [](double v) { return std::bit_cast<uint64_t>(v + 0.0); };  // -0 as +0
        return std::tuple{hashWords(bits(p.n.x), bits(p.n.y), hashWords(bits(p.n.z), bits(p.d), 0)), p.n.x, p.n.y, p.n.z,
                          p.d};
    };
    std::sort(planes.begin(), planes.end(), [&](const Plane& a, const Plane& b) { return key(a) < key(b); });
}

namespace {

// Where the box is for a plane: every point below it, every point above it,
// or (when the rounding of n·x + d cannot tell) some on each side.
enum class BoxSide { Below, Above, Crossing };

BoxSide boxSide(const Plane& p, const Aabb& box) {
    double centre = p.d, reach = 0, size = std::fabs(p.d);
    for (int k = 0; k < 3; ++k) {
        const double c = 0.5 * (box.lo[k] + box.hi[k]), h = 0.5 * (box.hi[k] - box.lo[k]);
        centre += p.n[k] * c;
        reach += std::fabs(p.n[k]) * h;
        size += std::fabs(p.n[k]) * (std::fabs(c) + h);
    }
    // A few roundings of terms at most `size` each, and the box's own
    // centre and half-sides: 1e-14 of it bounds them all with room.
    const double error = 1e-14 * size;
    if (centre + reach < -error) return BoxSide::Below;
    if (centre - reach > error) return BoxSide::Above;
    return BoxSide::Crossing;
}

constexpr size_t kPlanesPerCell = 32;
constexpr int kMaxHalvings = 24;

double cellVolume(std::span<const Plane> planes, std::span<const uint32_t> parent, const Aabb& cell, int depth) {
    std::vector<uint32_t> crossing;
    for (uint32_t i : parent) switch (boxSide(planes[i], cell)) {
            case BoxSide::Below: break;
            case BoxSide::Above: return 0;
            case BoxSide::Crossing: crossing.push_back(i); break;
        }
    const Vec3 e = cell.hi - cell.lo;
    if (crossing.empty()) return e.x * e.y * e.z;
    const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const double mid = 0.5 * (cell.lo[axis] + cell.hi[axis]);
    const bool halvable = cell.lo[axis] < mid && mid < cell.hi[axis];
    if (crossing.size() <= kPlanesPerCell || depth >= kMaxHalvings || !halvable) {
        ClipOptions exact;
        exact.rel_tol = -1;
        PlanePolytope p = boxPolytope<Plane>(cell);
        for (uint32_t i : crossing) {
            ClipResult r = clip(p, planes[i], exact);
            if (r.outcome == ClipOutcome::Emptied) return 0;
            if (r.outcome == ClipOutcome::Cut) p = std::move(r.polytope);
        }
        return volume(toConvexPolyhedron(p));
    }
    Aabb low = cell, high = cell;
    low.hi[axis] = mid;
    high.lo[axis] = mid;
    return cellVolume(planes, crossing, low, depth + 1) + cellVolume(planes, crossing, high, depth + 1);
}

}  // namespace

double volumeBelowPlanes(std::span<const Plane> planes, const Aabb& box) {
    for (size_t i = 0; i < planes.size(); ++i) requireValidPlane(planes[i], "plane " + std::to_string(i));
    std::vector<uint32_t> all(planes.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<uint32_t>(i);
    return cellVolume(planes, all, box, 0);
}

double intersectionVolume(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
    Aabb box_a, box_b;
    for (const Vec3& x : a.vertices()) box_a.grow(x);
    for (const Vec3& x : b.vertices()) box_b.grow(x);
    const Aabb shared{max(box_a.lo, box_b.lo), min(box_a.hi, box_b.hi)};
    if (!(shared.lo.x < shared.hi.x && shared.lo.y < shared.hi.y && shared.lo.z < shared.hi.z)) return 0;
    std::vector<Plane> planes = a.planes;
    planes.insert(planes.end(), b.planes.begin(), b.planes.end());
    sortByCoefficientHash(planes);
    const double margin = 1e-9 * shared.diagonal();

    // c: the mean of points in both, each inside the other by the margin:
    // corners, and the middles of edges' stretches inside the other (below).
    // Summed in coordinate order, so that a ∩ b and b ∩ a are one sum.
    // Both loops below ask of every corner or edge of p whether some plane
    // of q has it all above; each tries first the plane that answered yes
    // last (neighbours in p's order are most often above the same plane),
    // which makes a pair of large hulls near-linear where a scan of q's
    // planes for each is quadratic. What either loop finds does not depend
    // on the order its planes are read in.
    std::vector<Vec3> inside;
    auto gather = [&](const ConvexPolyhedron& p, const ConvexPolyhedron& q) {
        std::vector<char> corner_inside(p.vertices().size(), 0);
        size_t hint = 0;
        auto below = [&](const Vec3& x, size_t f) { return q.planes[f].signedDistance(x) < -margin; };
        for (const Vec3& x : p.vertices()) {
            bool in = true;
            for (int k = 0; k < 3 && in; ++k) in = shared.lo[k] + margin < x[k] && x[k] < shared.hi[k] - margin;
            if (in) in = below(x, hint);
            for (size_t f = 0; f < q.planes.size() && in; ++f)
                if (!below(x, f)) {
                    in = false;
                    hint = f;
                }
            if (in) {
                inside.push_back(x);
                corner_inside[&x - p.vertices().data()] = 1;
            }
        }
        return corner_inside;
    };
    // And the middle of each edge's stretch inside the other (an overlap
    // often holds no corner of either: a face of one cuts a ridge of the
    // other), the edge clipped by the other's planes pulled in by the margin.
    // An edge with both corners inside is inside whole (q is convex): no
    // plane clips it, and its middle is its stretch's.
    auto edges = [&](const ConvexPolyhedron& p, const ConvexPolyhedron& q, const std::vector<char>& corner_inside) {
        size_t hint = 0;
        for (size_t f = 0; f < p.boundary.faceCount(); ++f) {
            const std::span<const uint32_t> face = p.boundary.face(f);
            for (size_t i = 0; i < face.size(); ++i) {
                const uint32_t u = face[i], v = face[(i + 1) % face.size()];
                if (u > v) continue;  // each edge once, from its lower corner
                const Vec3 x = p.vertices()[u], y = p.vertices()[v];
                if (corner_inside[u] && corner_inside[v]) {
                    inside.push_back(x + (y - x) * 0.5);
                    continue;
                }
                bool near = true;
                for (int k = 0; k < 3 && near; ++k) near = std::max(x[k], y[k]) > shared.lo[k] && std::min(x[k], y[k]) < shared.hi[k];
                auto above = [&](size_t g) {
                    return q.planes[g].signedDistance(x) + margin >= 0 && q.planes[g].signedDistance(y) + margin >= 0;
                };
                if (near && above(hint)) continue;
                double t0 = 0, t1 = 1;
                for (size_t g = 0; g < q.planes.size() && near && t0 < t1; ++g) {
                    const double dx = q.planes[g].signedDistance(x) + margin, dy = q.planes[g].signedDistance(y) + margin;
                    if (dx >= 0 && dy >= 0) {  // all of it above
                        t1 = -1;
                        hint = g;
                    } else if (dx > 0) {
                        t0 = std::max(t0, dx / (dx - dy));  // enters below here
                    } else if (dy > 0) {
                        t1 = std::min(t1, dx / (dx - dy));  // leaves here
                    }
                }
                if (near && t0 < t1) inside.push_back(x + (y - x) * (0.5 * (t0 + t1)));
            }
        }
    };
    const std::vector<char> a_inside = gather(a, b), b_inside = gather(b, a);
    edges(a, b, a_inside);
    edges(b, a, b_inside);
    std::sort(inside.begin(), inside.end(), [](const Vec3& x, const Vec3& y) { return std::tie(x.x, x.y, x.z) < std::tie(y.x, y.y, y.z); });
    Vec3 sum;
    for (const Vec3& x : inside) sum += x;
    if (!inside.empty()) {
        const Vec3 c = sum / static_cast<double>(inside.size());
        std::vector<Vec3> dual;
        dual.reserve(planes.size());
        for (const Plane& p : planes) {
            const double h = -(dot(p.n, c) + p.d);
            if (!(h > 0.5 * margin * length(p.n))) break;  // c is not inside after all (rounding): no dual
            dual.push_back(p.n / h);
        }
        if (dual.size() == planes.size()) try {
                const HullTriangulation facets = triangulatedHull(dual);
                std::vector<Vec3> corners;
                corners.reserve(facets.triangles.size());
                for (const Triangle& t : facets.triangles) {
                    // The facet's plane m·y + e = 0, outward: the dual's interior
                    // holds the origin (c), so e < 0.
                    const Vec3 m = exactCross(dual[t[0]], dual[t[1]], dual[t[2]]);
                    const double e = -dot(m, dual[t[0]]);
                    if (!(e < 0)) throw Error(Errc::Geometry, "a facet of the dual passes the origin");
                    corners.push_back(c - m / e);
                }
                return volume(convexHull(corners).polyhedron);
            } catch (const Error&) {
                // The dual or the corners are flat (a ∩ b is a sliver): by the cells.
            }
    }
    // No point of either inside the other: most often two hulls of a split,
    // which meet on their cut plane; a face plane of one with every corner
    // of the other on or above it (within the margin) says so at once, where
    // the cells would halve along the whole shared face.
    auto separates = [&](const ConvexPolyhedron& p, const ConvexPolyhedron& q) {
        for (const Plane& plane : p.planes) {
            bool all_above = true;
            for (const Vec3& x : q.vertices())
                if (!(plane.signedDistance(x) >= -margin)) {
                    all_above = false;
                    break;
                }
            if (all_above) return true;
        }
        return false;
    };
    if (separates(a, b) || separates(b, a)) return 0;
    return volumeBelowPlanes(planes, shared);
}

template PlanePolytope boxPolytope<Plane>(const Aabb& box);
template PointPolytope boxPolytope<PointPlane>(const Aabb& box);

double cornerSeparation(const QuantizeGrid& grid) {
    const double k = grid.max_normal;
    return grid.unit / (36 * k * k * k * k * k * k);
}

}  // namespace solidkit
