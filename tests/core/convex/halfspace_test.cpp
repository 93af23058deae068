// Plane-based convex polytopes (halfspace.h): known answers with analytic
// volumes, a chain of 100 seeded cuts checked after every cut, with and
// without quantised planes, intersection and subtraction against
// inclusion-exclusion, and determinism. Validity is checked exactly, from the
// planes (planeSideAtMeet, itself checked against GMP in plane_meet_test.cpp),
// never from the structure's own bookkeeping alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/convex/convex.h"
#include "core/convex/halfspace.h"
#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

constexpr double kVolumeRelTol = 1e-12;

template <class P>
int sideAt(const BasicPolytope<P>& p, uint32_t c, const P& h) {
    const auto& t = p.corners[c];
    return planeSideAtMeet(p.planes[t[0]], p.planes[t[1]], p.planes[t[2]], h);
}

// The polytope's rounded corners and faces, each face's plane its own unit
// plane (a PointPlane's normal from its three points).
ConvexPolyhedron asPolyhedron(const PlanePolytope& p) { return toConvexPolyhedron(p); }
ConvexPolyhedron asPolyhedron(const PointPolytope& p) {
    ConvexPolyhedron c;
    c.boundary.positions = p.points;
    for (size_t f = 0; f < p.faceCount(); ++f) {
        c.boundary.addFace(p.faceCorners(f));
        const PointPlane& q = p.planes[f];
        const Vec3 n = normalized(cross(q.b - q.a, q.c - q.a));
        c.planes.push_back({n, -dot(n, q.a)});
    }
    return c;
}

// Empty when p is a valid closed convex polytope; otherwise what is wrong.
// `tolerance` > 0 also requires every two corners farther apart than it.
template <class P>
std::string invalidity(const BasicPolytope<P>& p, double tolerance) {
    const size_t faces = p.faceCount(), corners = p.corners.size();
    if (p.face_offsets.size() != faces + 1 || p.face_corners.size() != p.face_offsets.back() ||
        p.face_neighbours.size() != p.face_corners.size() || p.points.size() != corners)
        return "array sizes disagree";
    // Closed: every directed edge once, its reverse in the face named across it.
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_face;
    std::vector<std::vector<uint32_t>> corner_faces(corners);
    for (uint32_t f = 0; f < faces; ++f) {
        const auto fc = p.faceCorners(f);
        if (fc.size() < 3) return "face " + std::to_string(f) + " has fewer than 3 corners";
        for (size_t i = 0; i < fc.size(); ++i) {
            if (fc[i] >= corners) return "corner index out of range";
            if (!edge_face.emplace(std::pair{fc[i], fc[(i + 1) % fc.size()]}, f).second) return "a directed edge twice";
            corner_faces[fc[i]].push_back(f);
        }
    }
    for (uint32_t f = 0; f < faces; ++f) {
        const auto fc = p.faceCorners(f), fn = p.faceNeighbours(f);
        for (size_t i = 0; i < fc.size(); ++i) {
            const auto it = edge_face.find({fc[(i + 1) % fc.size()], fc[i]});
            if (it == edge_face.end()) return "edge of face " + std::to_string(f) + " has no opposite";
            if (it->second == f || it->second != fn[i])
                return "face " + std::to_string(f) + ": wrong neighbour across an edge";
        }
    }
    for (uint32_t c = 0; c < corners; ++c) {
        const auto& t = p.corners[c];
        if (corner_faces[c].empty()) return "corner " + std::to_string(c) + " is on no face";
        if (t[0] >= faces || t[1] >= faces || t[2] >= faces) return "corner triple out of range";
        if (!planesMeetInOnePoint(p.planes[t[0]], p.planes[t[1]], p.planes[t[2]]))
            return "corner " + std::to_string(c) + ": its planes do not meet in one point";
        int on = 0;
        for (uint32_t f = 0; f < faces; ++f) {
            const int s = sideAt(p, c, p.planes[f]);
            const bool incident = std::find(corner_faces[c].begin(), corner_faces[c].end(), f) != corner_faces[c].end();
            if (s > 0) return "corner " + std::to_string(c) + " is above plane " + std::to_string(f) + " (not convex)";
            if (incident && s != 0) return "corner " + std::to_string(c) + " is not on its face " + std::to_string(f);
            if (!incident && s == 0)
                return "corner " + std::to_string(c) + " is on plane " + std::to_string(f) + " but not on its face";
            on += s == 0;
        }
        if (on < 3) return "corner " + std::to_string(c) + " is on fewer than three planes";
        for (uint32_t o = c + 1; o < corners; ++o) {
            if (p.corners[o] == t) return "two corners with one triple";
            if (tolerance > 0 && !(length(p.points[o] - p.points[c]) > tolerance))
                return "corners " + std::to_string(c) + " and " + std::to_string(o) + " within the tolerance";
        }
    }
    // Counter-clockwise from outside, on the rounded corners: Newell's normal
    // of each face points along its plane's (checked where corners are apart).
    if (tolerance > 0) {
        const ConvexPolyhedron c = asPolyhedron(p);
        for (uint32_t f = 0; f < faces; ++f)
            if (!(dot(facePlane(c.boundary.positions, c.boundary.face(f)).n, c.planes[f].n) > 0.5))
                return "face " + std::to_string(f) + " is not counter-clockwise seen from outside";
    }
    return "";
}

template <class P>
double vol(const BasicPolytope<P>& p) {
    return p.empty() ? 0.0 : volume(asPolyhedron(p));
}

template <class P>
double diagonalOf(const BasicPolytope<P>& p) {
    Aabb box;
    for (const Vec3& x : p.points) box.grow(x);
    return box.diagonal();
}

template <class F>
Errc errorCode(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.code();
    }
    ADD_FAILURE() << "no solidkit::Error thrown";
    return Errc::Internal;
}

const Aabb kUnit{{0, 0, 0}, {1, 1, 1}};

TEST(Halfspace, BoxIsValidWithItsVolume) {
    const PlanePolytope b = boxPolytope({{-1, 0, 2}, {3, 0.5, 5}});
    EXPECT_EQ(invalidity(b, 1e-9), "");
    EXPECT_EQ(b.faceCount(), 6u);
    EXPECT_EQ(b.corners.size(), 8u);
    EXPECT_NEAR(vol(b), 4 * 0.5 * 3, 6 * kVolumeRelTol);
    EXPECT_EQ(errorCode([] { boxPolytope({{0, 0, 0}, {1, 0, 1}}); }), Errc::Geometry);
}

TEST(Halfspace, UnitCubeCutAtHalf) {
    const ClipResult r = clip(boxPolytope(kUnit), {{1, 0, 0}, -0.5});
    ASSERT_EQ(r.outcome, ClipOutcome::Cut);
    EXPECT_EQ(invalidity(r.polytope, 1e-9), "");
    EXPECT_EQ(r.polytope.faceCount(), 6u);
    EXPECT_EQ(r.polytope.corners.size(), 8u);
    EXPECT_NEAR(vol(r.polytope), 0.5, 0.5 * kVolumeRelTol);
    const ClipResult a = clip(boxPolytope(kUnit), flipped(Plane{{1, 0, 0}, -0.5}));
    EXPECT_NEAR(vol(a.polytope), 0.5, 0.5 * kVolumeRelTol);
}

TEST(Halfspace, CutThroughCornersKeepsThem) {
    // x + y = 1 passes exactly through four corners: a prism, no new corner.
    const ClipResult prism = clip(boxPolytope(kUnit), {{1, 1, 0}, -1});
    ASSERT_EQ(prism.outcome, ClipOutcome::Cut);
    EXPECT_EQ(invalidity(prism.polytope, 1e-9), "");
    EXPECT_EQ(prism.polytope.faceCount(), 5u);
    EXPECT_EQ(prism.polytope.corners.size(), 6u);
    EXPECT_NEAR(vol(prism.polytope), 0.5, 0.5 * kVolumeRelTol);
    // x + y + z = 1 through three corners: the corner tetrahedron. The faces
    // x = 1, y = 1, z = 1 keep one corner each and are dropped.
    const ClipResult tet = clip(boxPolytope(kUnit), {{1, 1, 1}, -1});
    ASSERT_EQ(tet.outcome, ClipOutcome::Cut);
    EXPECT_EQ(invalidity(tet.polytope, 1e-9), "");
    EXPECT_EQ(tet.polytope.faceCount(), 4u);
    EXPECT_EQ(tet.polytope.corners.size(), 4u);
    EXPECT_NEAR(vol(tet.polytope), 1.0 / 6, kVolumeRelTol);
}

TEST(Halfspace, CutNearlyThroughCornersIsSetAside) {
    // The plane through the corners (a, 0, 0), (0, b, 0), (0, 0, c) of the box
    // [0, a] × [0, b] × [0, c], its unit normal and offset rounded: it misses
    // some of them by a rounding, so a cut would put new corners within 1e-16
    // of them. The policy sets it aside; with the policy off the cut is made
    // exactly and stays valid.
    const Vec3 e{0.1, 0.3, 0.7};
    const PlanePolytope box = boxPolytope({{0, 0, 0}, e});
    const Vec3 n = normalized({1 / e.x, 1 / e.y, 1 / e.z});
    const Plane h{n, -dot(n, {e.x, 0, 0})};
    const int off = std::abs(planeSide(h, {e.x, 0, 0})) + std::abs(planeSide(h, {0, e.y, 0})) +
                    std::abs(planeSide(h, {0, 0, e.z}));
    ASSERT_GT(off, 0) << "the rounded plane should miss a corner, or this test tests nothing";
    const ClipResult kept = clip(box, h);
    EXPECT_EQ(kept.outcome, ClipOutcome::SliverSetAside);
    EXPECT_EQ(invalidity(kept.polytope, 1e-9 * length(e)), "");
    const ClipResult exact = clip(box, h, {.rel_tol = -1});
    EXPECT_EQ(exact.outcome, ClipOutcome::Cut);
    EXPECT_EQ(invalidity(exact.polytope, 0), "");
    EXPECT_GT(exact.polytope.corners.size(), 4u) << "the close corners are distinct";
    EXPECT_NEAR(vol(exact.polytope), e.x * e.y * e.z / 6, kVolumeRelTol * e.x * e.y * e.z);
}

TEST(Halfspace, PlaneAlongAFaceOrMissing) {
    const PlanePolytope cube = boxPolytope(kUnit);
    EXPECT_EQ(clip(cube, {{1, 0, 0}, -1}).outcome, ClipOutcome::Missed) << "along the face x = 1";
    EXPECT_EQ(clip(cube, flipped(Plane{{1, 0, 0}, -1})).outcome, ClipOutcome::Emptied) << "along it, other side";
    EXPECT_EQ(clip(cube, {{2, 0, 0}, -2}).polytope.faceCount(), 6u) << "the same plane scaled";
    EXPECT_EQ(clip(cube, {{0, 0, 1}, -7}).outcome, ClipOutcome::Missed);
    const ClipResult gone = clip(cube, {{0, 0, 1}, 7});
    EXPECT_EQ(gone.outcome, ClipOutcome::Emptied);
    EXPECT_TRUE(gone.polytope.empty());
    // Touching along an edge or at a corner only: nothing above, nothing cut.
    EXPECT_EQ(clip(cube, {{1, 1, 0}, -2}).outcome, ClipOutcome::Missed);
    EXPECT_EQ(clip(cube, {{1, 1, 1}, -3}).outcome, ClipOutcome::Missed);
    EXPECT_EQ(clip(cube, {{-1, -1, -1}, 0}).outcome, ClipOutcome::Missed);
}

TEST(Halfspace, SamePlaneTwice) {
    const Plane h{normalized({0.3, -0.2, 0.9}), -0.4};
    const ClipResult once = clip(boxPolytope(kUnit), h);
    ASSERT_EQ(once.outcome, ClipOutcome::Cut);
    const ClipResult twice = clip(once.polytope, h);
    EXPECT_EQ(twice.outcome, ClipOutcome::Missed);
    EXPECT_EQ(twice.polytope.faceCount(), once.polytope.faceCount());
    EXPECT_EQ(twice.polytope.points, once.polytope.points);
    EXPECT_EQ(invalidity(twice.polytope, 1e-9), "");
}

TEST(Halfspace, ConvexFromPlanesOctahedronMergesFourPlaneCorners) {
    // |x| + |y| + |z| <= 1: every corner is where four planes meet, one corner each.
    std::vector<Plane> planes;
    for (int i = 0; i < 8; ++i)
        planes.push_back({{(i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0}, -1});
    const PlanePolytope o = convexFromPlanes(planes);
    EXPECT_EQ(invalidity(o, 1e-9), "");
    EXPECT_EQ(o.faceCount(), 8u);
    EXPECT_EQ(o.corners.size(), 6u);
    EXPECT_NEAR(vol(o), 4.0 / 3, 4.0 / 3 * kVolumeRelTol);
}

TEST(Halfspace, ConvexFromPlanesDropsRedundantPlanesAndFarSolids) {
    // A box far from the origin, its planes shuffled, with redundant and duplicate planes.
    const Vec3 o{1e6, -2e6, 3e5};
    std::vector<Plane> planes = boxPolytope({o, o + Vec3{2, 3, 4}}).planes;
    planes.push_back({{1, 0, 0}, -(o.x + 10)});
    planes.push_back(planes[0]);
    planes.push_back({normalized({1, 1, 1}), -1e9});
    std::mt19937_64 rng(7);
    std::shuffle(planes.begin(), planes.end(), rng);
    const PlanePolytope b = convexFromPlanes(planes);
    EXPECT_EQ(invalidity(b, 1e-9 * std::sqrt(29.0)), "");
    EXPECT_EQ(b.faceCount(), 6u);
    EXPECT_NEAR(vol(b), 24, 24 * 1e-9);  // volume() of corners at 1e6: relative 1e-9, not 1e-12
}

TEST(Halfspace, ConvexFromPlanesRefusesUnboundedEmptyAndInvalid) {
    const std::vector<Plane> cube = boxPolytope(kUnit).planes;
    std::vector<Plane> open(cube.begin(), cube.begin() + 5);
    EXPECT_EQ(errorCode([&] { convexFromPlanes(open); }), Errc::Geometry) << "five faces of a cube";
    EXPECT_EQ(errorCode([&] { convexFromPlanes(std::vector<Plane>(cube.begin(), cube.begin() + 3)); }), Errc::Geometry);
    std::vector<Plane> empty = cube;
    empty.push_back({{1, 0, 0}, 2});  // x <= -2
    EXPECT_EQ(errorCode([&] { convexFromPlanes(empty); }), Errc::Geometry);
    std::vector<Plane> flat = cube;
    flat.push_back({{1, 0, 0}, 0});  // x <= 0, with x >= 0: no interior
    EXPECT_EQ(errorCode([&] { convexFromPlanes(flat); }), Errc::Geometry);
    std::vector<Plane> bad = cube;
    bad.push_back({{NAN, 0, 0}, 0});
    EXPECT_EQ(errorCode([&] { convexFromPlanes(bad); }), Errc::InvalidInput);
    bad.back() = {{0, 0, 0}, 1};
    EXPECT_EQ(errorCode([&] { convexFromPlanes(bad); }), Errc::InvalidInput);
}

TEST(Halfspace, FromHullAndBackToPolyhedron) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0, 1);
    std::vector<Vec3> points;
    for (int i = 0; i < 60; ++i) points.push_back({g(rng), g(rng) * 2, g(rng) * 0.5});
    const ConvexHull hull = convexHull(points);
    const PlanePolytope p = convexFromHull(hull);
    // The hull's planes are rounded, so where four faces met the planes' meets
    // can be distinct close corners: exact validity without the tolerance.
    EXPECT_EQ(invalidity(p, 0), "");
    EXPECT_NEAR(vol(p), volume(hull.polyhedron), 1e-9 * volume(hull.polyhedron));
    const ConvexPolyhedron back = toConvexPolyhedron(p);
    EXPECT_EQ(back.faceCount(), p.faceCount());
    for (const Vec3& x : points) EXPECT_TRUE(contains(back, x, 1e-9));
}

// The volume of a box, analytically.
double boxVolume(const Aabb& b) {
    const Vec3 e = b.extent();
    return e.x * e.y * e.z;
}

// vol(a ∩ b) + Σ vol(a − b pieces) = vol(a) to 1e-12 (volume_ab < 0: not
// known analytically), the pieces valid, pairwise interior-disjoint and
// disjoint from b, no cut set aside.
void expectInclusionExclusion(const PlanePolytope& a, const PlanePolytope& b, double volume_a, double volume_ab,
                              const ClipOptions& options = {}) {
    const Intersection ab = intersect(a, b, options);
    EXPECT_EQ(ab.sliver_cuts, 0u);
    if (volume_ab >= 0) {
        EXPECT_NEAR(vol(ab.polytope), volume_ab, volume_a * kVolumeRelTol);
    }
    const ConvexPieces d = subtract(a, b, options);
    EXPECT_EQ(d.sliver_cuts, 0u);
    double total = vol(ab.polytope);
    for (size_t i = 0; i < d.pieces.size(); ++i) {
        const double tolerance = std::max(options.rel_tol, 0.0) * diagonalOf(d.pieces[i]);
        EXPECT_EQ(invalidity(d.pieces[i], tolerance), "") << "piece " << i;
        total += vol(d.pieces[i]);
        EXPECT_TRUE(intersect(d.pieces[i], b, {.rel_tol = -1}).polytope.empty()) << "piece " << i << " overlaps b";
        for (size_t j = i + 1; j < d.pieces.size(); ++j)
            EXPECT_TRUE(intersect(d.pieces[i], d.pieces[j], {.rel_tol = -1}).polytope.empty())
                << "pieces " << i << ", " << j;
    }
    EXPECT_NEAR(total, volume_a, volume_a * kVolumeRelTol);
}

TEST(Halfspace, BoxesIntersectedAndSubtracted) {
    const Aabb a{{0, 0, 0}, {2, 2, 2}};
    const Aabb b{{1, 0.5, -1}, {3, 1.5, 1}};
    expectInclusionExclusion(boxPolytope(a), boxPolytope(b), boxVolume(a), 1.0);
    // b inside a (a tunnel's worth of pieces around it), a inside b, apart, sharing a face.
    const Aabb inner{{0.5, 0.5, 0.5}, {1.5, 1.25, 1}};
    expectInclusionExclusion(boxPolytope(a), boxPolytope(inner), boxVolume(a), boxVolume(inner));
    EXPECT_TRUE(subtract(boxPolytope(inner), boxPolytope(a)).pieces.empty());
    const Aabb apart{{5, 5, 5}, {6, 6, 6}};
    const ConvexPieces whole = subtract(boxPolytope(a), boxPolytope(apart));
    ASSERT_EQ(whole.pieces.size(), 1u);
    EXPECT_NEAR(vol(whole.pieces[0]), 8, 8 * kVolumeRelTol);
    const Aabb touching{{2, 0, 0}, {3, 2, 2}};
    EXPECT_TRUE(intersect(boxPolytope(a), boxPolytope(touching)).polytope.empty());
    expectInclusionExclusion(boxPolytope(a), boxPolytope(touching), boxVolume(a), 0.0);
}

TEST(Halfspace, RotatedConvexSubtractedFromABox) {
    // b: a box turned about a skew axis (rounded planes), and a random hull,
    // whose rounded planes around each corner of five or six triangles meet in
    // distinct points a rounding apart: exact without the sliver policy, and
    // with it some of those cuts are set aside.
    const Mat3 rot = toMatrix(Quat{0.2, -0.5, 0.3, 0.8});
    std::vector<Plane> planes;
    for (const Plane& q : boxPolytope({{-0.6, -0.4, -0.7}, {0.6, 0.4, 0.7}}).planes) {
        const Vec3 n = rot * q.n;
        planes.push_back({n, q.d - dot(n, Vec3{1, 1, 1})});
    }
    const PlanePolytope a = boxPolytope({{0, 0, 0}, {2, 2, 2}});
    expectInclusionExclusion(a, convexFromPlanes(planes), 8, -1);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.2, 2.2);
    std::vector<Vec3> points;
    for (int i = 0; i < 40; ++i) points.push_back({u(rng), u(rng), u(rng)});
    const PlanePolytope hull = convexFromHull(convexHull(points));
    expectInclusionExclusion(a, hull, 8, -1, {.rel_tol = -1});
    const Intersection with_policy = intersect(a, hull);
    EXPECT_GT(with_policy.sliver_cuts, 0u);
    EXPECT_EQ(invalidity(with_policy.polytope, kDefaultRelTol * diagonalOf(with_policy.polytope)), "");
    EXPECT_GE(vol(with_policy.polytope), vol(intersect(a, hull, {.rel_tol = -1}).polytope))
        << "set-aside cuts keep more";
}

struct CutChain {
    std::vector<PlanePolytope> steps;
    size_t cuts = 0, set_aside = 0;
};

// 100 seeded cuts of a cube: each removes a cap (a plane between the corners'
// centroid and the farthest corner along a random direction); every fifth goes
// through a corner up to the rounding of its offset. With `grid`, every plane
// is quantised on it first. The cube is centred on `origin`.
// A unit direction: a point of the cube [-1, 1]³ not near 0, normalised.
Vec3 randomDirection(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    Vec3 n;
    do n = {u(rng), u(rng), u(rng)};
    while (!(length(n) > 0.1));
    return normalized(n);
}

CutChain cutChain(uint64_t seed, const QuantizeGrid* grid, Vec3 origin = {}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> depth(0.2, 0.9);
    CutChain chain;
    PlanePolytope p = boxPolytope({origin - Vec3{1, 1, 1}, origin + Vec3{1, 1, 1}});
    for (int i = 0; i < 100; ++i) {
        const Vec3 n = randomDirection(rng);
        Vec3 centroid;
        double reach = -INFINITY;
        uint32_t far = 0;
        for (uint32_t c = 0; c < p.points.size(); ++c) {
            centroid += p.points[c] / double(p.points.size());
            if (dot(n, p.points[c]) > reach) reach = dot(n, p.points[c]), far = c;
        }
        Plane h{n, 0};
        if (i % 5 == 4) {
            const uint32_t through = static_cast<uint32_t>(rng() % p.points.size());
            h.d = -dot(n, p.points[through == far ? (far + 1) % p.points.size() : through]);
        } else {
            const double t = depth(rng);
            h.d = -((1 - t) * dot(n, centroid) + t * reach);
        }
        if (grid) h = quantize(h, *grid);
        ClipResult r = clip(p, h);
        chain.cuts += r.outcome == ClipOutcome::Cut;
        chain.set_aside += r.outcome == ClipOutcome::SliverSetAside;
        if (!r.polytope.empty()) p = std::move(r.polytope);
        chain.steps.push_back(p);
    }
    return chain;
}

// `volume_rel_tol`: how far volume() may err (it sums about the corners'
// centroid, so it loses digits far from the origin).
void expectValidChain(const CutChain& chain, uint64_t seed, double volume_rel_tol = 1e-12) {
    double last = 8;
    for (size_t i = 0; i < chain.steps.size(); ++i) {
        const PlanePolytope& p = chain.steps[i];
        ASSERT_EQ(invalidity(p, kDefaultRelTol * diagonalOf(p)), "") << "seed " << seed << " after cut " << i;
        const double v = vol(p);
        ASSERT_GT(v, 0) << "seed " << seed << " after cut " << i;
        ASSERT_LE(v, last * (1 + volume_rel_tol)) << "seed " << seed << " after cut " << i << ": a cut added volume";
        last = v;
    }
}

TEST(Halfspace, HundredCutsStayValid) {
    size_t set_aside = 0;
    for (uint64_t seed : {1u, 2u, 3u}) {
        const CutChain chain = cutChain(seed, nullptr);
        expectValidChain(chain, seed);
        EXPECT_GT(chain.cuts, 60u) << "seed " << seed;
        set_aside += chain.set_aside;
    }
    EXPECT_GT(set_aside, 0u) << "the cuts through corners up to a rounding should meet the sliver policy";
}

TEST(Halfspace, HundredCutsFarFromTheOriginStayValid) {
    // Offsets of 1e6 round at 1e-10: many cuts pass within a rounding of a
    // corner, and the exact decisions must not care where the origin is.
    const CutChain chain = cutChain(4, nullptr, {1e6, -1e6, 5e5});
    expectValidChain(chain, 4, 1e-6);
    EXPECT_GT(chain.cuts, 40u);
}

TEST(Halfspace, HundredQuantisedCutsStayValidAndNeverSetAside) {
    // [-1, 1]³ on a grid of 2^-8 units with K = 4: distinct corners are at
    // least 2^-8 / (36·4⁶) = 2.6e-8 apart, above the sliver tolerance (1e-9 of
    // a diagonal of at most 3.5), so no cut may be set aside.
    const QuantizeGrid grid = quantizeGrid({{-1, -1, -1}, {1, 1, 1}}, 4, 10);
    EXPECT_EQ(grid.unit, 0x1p-8);
    const double separation = cornerSeparation(grid);
    EXPECT_NEAR(separation, 0x1p-8 / (36.0 * 4096), 1e-20);
    for (uint64_t seed : {1u, 2u, 3u}) {
        const CutChain chain = cutChain(seed, &grid);
        expectValidChain(chain, seed);
        EXPECT_EQ(chain.set_aside, 0u) << "seed " << seed;
        EXPECT_GT(chain.cuts, 20u) << "seed " << seed;
        for (const PlanePolytope& p : chain.steps) {
            for (const Plane& q : p.planes) {
                for (int k = 0; k < 3; ++k) {
                    ASSERT_EQ(q.n[k], std::nearbyint(q.n[k]));
                    ASSERT_LE(std::fabs(q.n[k]), 4);
                }
                ASSERT_EQ(q.d / grid.unit, std::nearbyint(q.d / grid.unit));
            }
            for (size_t c = 0; c < p.points.size(); ++c)
                for (size_t o = c + 1; o < p.points.size(); ++o)
                    ASSERT_GE(length(p.points[c] - p.points[o]), 0.999 * separation) << "seed " << seed;
        }
    }
}

TEST(Halfspace, Deterministic) {
    const CutChain a = cutChain(9, nullptr), b = cutChain(9, nullptr);
    ASSERT_EQ(a.steps.size(), b.steps.size());
    for (size_t i = 0; i < a.steps.size(); ++i) {
        const PlanePolytope &p = a.steps[i], &q = b.steps[i];
        ASSERT_EQ(p.corners, q.corners) << i;
        ASSERT_EQ(p.face_offsets, q.face_offsets) << i;
        ASSERT_EQ(p.face_corners, q.face_corners) << i;
        ASSERT_EQ(p.face_neighbours, q.face_neighbours) << i;
        ASSERT_EQ(p.points, q.points) << i;
        for (size_t f = 0; f < p.planes.size(); ++f)
            ASSERT_TRUE(p.planes[f].n == q.planes[f].n && p.planes[f].d == q.planes[f].d) << i;
    }
}

TEST(Halfspace, QuantizeRoundsToTheGrid) {
    const QuantizeGrid grid = quantizeGrid(kUnit, 16, 12);  // diagonal 1.73 -> 2 / 2^12
    EXPECT_EQ(grid.unit, 0x1p-11);
    const Plane q = quantize({normalized({0.3, -0.9, 0.1}), -0.37}, grid);
    EXPECT_EQ(q.n.y, -16);  // the largest coefficient becomes -K
    EXPECT_EQ(q.n.x, std::nearbyint(16 * 0.3 / 0.9));
    EXPECT_EQ(q.n.z, std::nearbyint(16 * 0.1 / 0.9));
    EXPECT_EQ(q.d / grid.unit, std::nearbyint(q.d / grid.unit));
    // The offset moved by at most half a unit along the scaled normal.
    const double s = 16 / (0.9 / length({0.3, -0.9, 0.1}));
    EXPECT_LE(std::fabs(q.d - (-0.37 * s)), grid.unit / 2 + 1e-15);
    EXPECT_EQ(errorCode([&] { quantizeGrid(kUnit, 0, 10); }), Errc::Usage);
    EXPECT_EQ(errorCode([&] { quantizeGrid(Aabb{}, 4, 10); }), Errc::Geometry);
    EXPECT_EQ(errorCode([&] { quantize({{1, 0, 0}, -1e30}, grid); }), Errc::Usage);
}


// ---- Planes through three points (PointPlane: simplify-hull's outer mode) ----

// The plane through x0 with normal n (rounded: the three points define it
// exactly, whatever n was), its outside along n.
PointPlane pointPlaneThrough(Vec3 x0, Vec3 n) {
    const Vec3 helper = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 u = normalized(cross(n, helper)), v = cross(n, u);  // u × v = n
    return {x0, x0 + u, x0 + v};
}

TEST(Halfspace, PointPlaneBoxAndCubeFromOffCornerPoints) {
    const PointPolytope box = boxPolytope<PointPlane>(kUnit);
    EXPECT_EQ(invalidity(box, 1e-9), "");
    EXPECT_NEAR(vol(box), 1, kVolumeRelTol);
    // The unit cube from three points on each face that are not its corners,
    // shuffled: the faces map back to the planes given.
    std::vector<PointPlane> planes;
    for (int axis = 0; axis < 3; ++axis)
        for (int high = 0; high < 2; ++high) {
            Vec3 n{};
            n[axis] = high ? 1 : -1;
            Vec3 x0{0.25, 0.5, 0.75};
            x0[axis] = high ? 1 : 0;
            planes.push_back(pointPlaneThrough(x0, n));
        }
    std::mt19937_64 rng(3);
    std::shuffle(planes.begin(), planes.end(), rng);
    std::vector<uint32_t> face_plane;
    const PointPolytope cube = convexFromPlanes(planes, &face_plane);
    EXPECT_EQ(invalidity(cube, 1e-9), "");
    EXPECT_EQ(cube.corners.size(), 8u);
    ASSERT_EQ(face_plane.size(), 6u);
    for (size_t f = 0; f < 6; ++f) {
        const PointPlane& a = cube.planes[f];
        const PointPlane& b = planes[face_plane[f]];
        EXPECT_TRUE(a.a == b.a && a.b == b.b && a.c == b.c) << "face " << f;
    }
    EXPECT_NEAR(vol(cube), 1, kVolumeRelTol);
}

TEST(Halfspace, PointPlanesThroughOneApexMeetInOneCorner) {
    // A pyramid over a quadrilateral in z = 0 with its apex at a point whose
    // planes' coefficients do not round exactly: the four side planes pass
    // through the apex exactly (it is one of their three points), so the apex
    // is one corner of four faces, and the volume is base area × height / 3.
    const Vec3 apex{0.1, 0.3, 0.7}, base[4] = {{-1.1, -0.9, 0}, {1.3, -1.2, 0}, {0.9, 1.7, 0}, {-0.8, 1.1, 0}};
    std::vector<PointPlane> planes{{base[0], base[3], base[2]}};  // the base, facing -z
    for (int i = 0; i < 4; ++i) planes.push_back({base[i], base[(i + 1) % 4], apex});
    const PointPolytope p = convexFromPlanes(planes);
    EXPECT_EQ(invalidity(p, 1e-9), "");
    EXPECT_EQ(p.corners.size(), 5u);
    double area = 0;
    for (int i = 0; i < 4; ++i) area += 0.5 * (base[i].x * base[(i + 1) % 4].y - base[(i + 1) % 4].x * base[i].y);
    EXPECT_NEAR(vol(p), area * apex.z / 3, 1e-12);
}

TEST(Halfspace, PointPlaneClipAndItsFlipSplitTheVolume) {
    const PointPolytope cube = boxPolytope<PointPlane>(kUnit);
    const PointPlane h = pointPlaneThrough({0.5, 0.5, 0.5}, normalized({1, 2, 4}));
    const PointClipResult below = clip(cube, h), above = clip(cube, flipped(h));
    ASSERT_EQ(below.outcome, ClipOutcome::Cut);
    ASSERT_EQ(above.outcome, ClipOutcome::Cut);
    EXPECT_EQ(invalidity(below.polytope, 1e-9), "");
    EXPECT_EQ(invalidity(above.polytope, 1e-9), "");
    // Through the centre: the two halves are congruent (point symmetry).
    EXPECT_NEAR(vol(below.polytope), 0.5, 1e-12);
    EXPECT_NEAR(vol(below.polytope) + vol(above.polytope), 1, 1e-12);
    // face_source: the cut's face last, every other face the cube's face on the same plane.
    ASSERT_EQ(below.face_source.size(), below.polytope.faceCount());
    EXPECT_EQ(below.face_source.back(), UINT32_MAX);
    for (size_t f = 0; f + 1 < below.face_source.size(); ++f) {
        const PointPlane& a = below.polytope.planes[f];
        const PointPlane& b = cube.planes[below.face_source[f]];
        EXPECT_TRUE(a.a == b.a && a.b == b.b && a.c == b.c) << "face " << f;
    }
    EXPECT_EQ(errorCode([&] { clip(cube, PointPlane{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}); }), Errc::InvalidInput);
}

TEST(Halfspace, HundredPointPlaneCutsStayValid) {
    // As cutChain, with each plane given by three points: every fifth through a
    // corner's rounded point, so that it passes exactly through a corner of
    // the box or near one the cuts made (the sliver policy sets those aside).
    for (uint64_t seed : {5u, 6u}) {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> depth(0.2, 0.9);
        PointPolytope p = boxPolytope<PointPlane>({{-1, -1, -1}, {1, 1, 1}});
        double last = 8;
        size_t cuts = 0;
        for (int i = 0; i < 100; ++i) {
            const Vec3 n = randomDirection(rng);
            Vec3 centroid;
            uint32_t far = 0;
            for (uint32_t c = 0; c < p.points.size(); ++c) {
                centroid += p.points[c] / double(p.points.size());
                if (dot(n, p.points[c]) > dot(n, p.points[far])) far = c;
            }
            const double t = depth(rng);
            const Vec3 x0 = i % 5 == 4 ? p.points[static_cast<uint32_t>(rng() % p.points.size())]
                                       : centroid * (1 - t) + p.points[far] * t;
            PointClipResult r = clip(p, pointPlaneThrough(x0, n));
            if (r.outcome != ClipOutcome::Cut) continue;
            ++cuts;
            p = std::move(r.polytope);
            ASSERT_EQ(invalidity(p, kDefaultRelTol * diagonalOf(p)), "") << "seed " << seed << " after cut " << i;
            const double v = vol(p);
            ASSERT_GT(v, 0) << "seed " << seed << " after cut " << i;
            ASSERT_LE(v, last * (1 + 1e-12)) << "seed " << seed << " after cut " << i << ": a cut added volume";
            last = v;
        }
        EXPECT_GT(cuts, 60u) << "seed " << seed;
    }
}

// Points on the sphere of radius r about c, a Fibonacci spiral (no seed).
std::vector<Vec3> spherePoints(Vec3 c, double r, int n) {
    std::vector<Vec3> out;
    const double golden = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - (2 * i + 1) / double(n), s = std::sqrt(1 - z * z);
        out.push_back(c + Vec3{s * std::cos(golden * i), s * std::sin(golden * i), z} * r);
    }
    return out;
}

TEST(VolumeBelowPlanes, BoxesAndACornerCut) {
    const PlanePolytope cube = boxPolytope<Plane>({{0, 0, 0}, {1, 1, 1}});
    EXPECT_NEAR(volumeBelowPlanes(cube.planes, {{-3, -3, -3}, {3, 3, 3}}), 1, 1e-14);
    EXPECT_NEAR(volumeBelowPlanes(cube.planes, {{0.5, 0.5, 0.5}, {2, 2, 2}}), 0.125, 1e-14);  // the box bounds it
    EXPECT_EQ(volumeBelowPlanes(cube.planes, {{2, 2, 2}, {3, 3, 3}}), 0.0);                    // apart
    // The unit cube less its corner x + y + z > 2.5: a tetrahedron of legs 0.5 off, volume 1 − 0.5³/6.
    std::vector<Plane> planes = cube.planes;
    planes.push_back({Vec3{1, 1, 1} / std::sqrt(3.0), -2.5 / std::sqrt(3.0)});
    EXPECT_NEAR(volumeBelowPlanes(planes, {{-1, -1, -1}, {2, 2, 2}}), 1 - 0.125 / 6, 1e-14);
}

ConvexPolyhedron boxHull(Vec3 lo, Vec3 hi) {
    return convexHull(std::vector<Vec3>{{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
                                        {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}})
        .polyhedron;
}

TEST(IntersectionVolume, BoxesNestedTouchingAndCrossing) {
    const ConvexPolyhedron a = boxHull({0, 0, 0}, {1, 1, 1});
    EXPECT_NEAR(intersectionVolume(a, boxHull({0.4, -1, -1}, {2, 2, 2})), 0.6, 1e-12);          // a slab
    EXPECT_NEAR(intersectionVolume(a, boxHull({0.25, 0.25, 0.25}, {0.5, 0.5, 0.75})), 0.03125, 1e-14);  // nested
    EXPECT_EQ(intersectionVolume(a, boxHull({1, 0, 0}, {2, 1, 1})), 0.0);                      // touching
    EXPECT_EQ(intersectionVolume(a, boxHull({3, 0, 0}, {4, 1, 1})), 0.0);                      // apart
    // Two bars crossing: no corner of either is inside the other (the cells
    // answer); they share [-0.5, 0.5] × [-0.5, 0.5] × [-0.25, 0.25], volume 0.5.
    EXPECT_NEAR(intersectionVolume(boxHull({-2, -0.5, -0.5}, {2, 0.5, 0.5}), boxHull({-0.5, -2, -0.25}, {0.5, 2, 0.25})), 0.5,
                1e-14);
}

// Two unit balls' hulls one radius apart: their intersection's volume comes
// under the analytic lens of the balls, π (4r + d)(2r − d)² / 12 for balls of
// radius r whose centres are d apart, by no more than the hulls' chordal loss.
double lensVolume(double r, double d) { return M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12; }

TEST(IntersectionVolume, TwoBallsHullsAgreeWithTheExactClipsAndTheLens) {
    {
        // 300 points each: the dual's volume against intersect's exact clips
        // of both hulls' polytopes and against the cells (both exact).
        const ConvexHull a = convexHull(spherePoints({0, 0, 0}, 1, 300)), b = convexHull(spherePoints({1, 0.01, 0.02}, 1, 300));
        const double dual = intersectionVolume(a.polyhedron, b.polyhedron);
        const double clips =
            volume(toConvexPolyhedron(intersect(convexFromHull(a), convexFromHull(b), {.rel_tol = -1}).polytope));
        std::vector<Plane> planes = a.polyhedron.planes;
        planes.insert(planes.end(), b.polyhedron.planes.begin(), b.polyhedron.planes.end());
        sortByCoefficientHash(planes);
        const double cells = volumeBelowPlanes(planes, {{0, -1, -1}, {1, 1.01, 1.02}});
        EXPECT_NEAR(dual, clips, 1e-11 * clips);
        EXPECT_NEAR(cells, clips, 1e-12 * clips);
        EXPECT_LT(clips, lensVolume(1, 1));
        EXPECT_GT(clips, 0.95 * lensVolume(1, 1));
        // The same planes in another order: the same cells, the same sum.
        std::vector<Plane> reversed(planes.rbegin(), planes.rend());
        sortByCoefficientHash(reversed);
        EXPECT_EQ(volumeBelowPlanes(reversed, {{0, -1, -1}, {1, 1.01, 1.02}}), cells);
    }
    // 10000 points each (20000 faces): what the clips cannot do in a test's time.
    const ConvexHull a = convexHull(spherePoints({0, 0, 0}, 1, 10000)), b = convexHull(spherePoints({1, 0.01, 0.02}, 1, 10000));
    const double dual = intersectionVolume(a.polyhedron, b.polyhedron);
    // Each hull holds the ball of its inradius (its nearest face plane) and
    // lies in the unit ball, so a ∩ b lies between the two balls' lenses.
    auto inradius = [](const ConvexHull& h, Vec3 c) {
        double r = 1;
        for (const Plane& p : h.polyhedron.planes) r = std::min(r, -(dot(p.n, c) + p.d) / length(p.n));
        return r;
    };
    const Vec3 cb{1, 0.01, 0.02};
    const double d = length(cb), r = std::min(inradius(a, {0, 0, 0}), inradius(b, cb));
    EXPECT_GT(r, 0.999);
    EXPECT_LT(dual, lensVolume(1, d));
    EXPECT_GT(dual, lensVolume(r, d));
    EXPECT_EQ(intersectionVolume(b.polyhedron, a.polyhedron), dual);
}

}  // namespace
}  // namespace solidkit
