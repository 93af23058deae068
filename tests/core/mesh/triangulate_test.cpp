// Polygon triangulation: the triangles must tile the polygon exactly (same
// area, same winding) and never use a diagonal outside a non-convex polygon.
#include "core/mesh/triangulate.h"

#include "core/exact/predicates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <vector>

namespace solidkit {
namespace {

double signedAreaZ(std::span<const Vec3> c, const std::vector<Triangle>& tris) {
    double a = 0;
    for (const Triangle& t : tris) a += 0.5 * cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z;
    return a;
}

double shoelace(std::span<const Vec3> c) {
    double a = 0;
    for (size_t i = 0; i < c.size(); ++i) a += 0.5 * cross(c[i], c[(i + 1) % c.size()]).z;
    return a;
}

TEST(Triangulate, TriangleIsItself) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 1u);
    EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));
}

// Convex polygons are fanned from corner 0, as every other tool does.
TEST(Triangulate, ConvexQuadIsFanned) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 2u);
    EXPECT_TRUE(r.convex);
    EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(r.triangles[1], (Triangle{0, 2, 3}));
}

// An L-shape whose fan from corner 0 would cross outside: the reflex corner
// forces ear clipping, and the area must equal the polygon's (3 unit squares).
TEST(Triangulate, NonConvexLShapeKeepsArea) {
    const std::vector<Vec3> c{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {1, 0, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 4u);
    EXPECT_FALSE(r.convex);
    EXPECT_FALSE(r.fallback_fan);
    EXPECT_EQ(r.path, TriangulationPath::EarClipping);
    EXPECT_NEAR(signedAreaZ(c, r.triangles), 3.0, 1e-12);
    for (const Triangle& t : r.triangles) EXPECT_GT(cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z, 0.0);
}

// Clockwise polygons (seen from +z) keep their clockwise winding.
TEST(Triangulate, ClockwisePolygonKeepsWinding) {
    std::vector<Vec3> c{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {1, 0, 0}};
    std::reverse(c.begin(), c.end());
    const auto r = triangulatePolygon(c);
    EXPECT_NEAR(signedAreaZ(c, r.triangles), -3.0, 1e-12);
}

// A polygon in a tilted plane (normal mostly along x) is handled in its own plane.
TEST(Triangulate, PolygonInTiltedPlane) {
    const std::vector<Vec3> c{{0, 1, 1}, {0, 2, 1}, {0, 2, 2}, {0, 0, 2}, {0, 0, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    double area = 0;
    for (const Triangle& t : r.triangles) area += 0.5 * cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).x;
    EXPECT_NEAR(area, 3.0, 1e-12);
}

// Seeded star polygons: random radii around a circle give many reflex corners.
TEST(Triangulate, RandomStarPolygonsTileExactly) {
    constexpr unsigned kSeed = 20261212;
    std::mt19937 rng(kSeed);
    std::uniform_real_distribution<double> radius(0.2, 1.0);
    for (int trial = 0; trial < 500; ++trial) {
        const int n = 4 + trial % 40;
        std::vector<Vec3> c;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * M_PI * i / n, r = radius(rng);
            c.push_back({r * std::cos(a), r * std::sin(a), 0});
        }
        const auto res = triangulatePolygon(c);
        ASSERT_EQ(res.triangles.size(), static_cast<size_t>(n - 2)) << "seed " << kSeed << " trial " << trial;
        EXPECT_FALSE(res.fallback_fan) << "seed " << kSeed << " trial " << trial;
        EXPECT_NE(res.path, TriangulationPath::BadPolygonFan) << "seed " << kSeed << " trial " << trial;
        EXPECT_NEAR(signedAreaZ(c, res.triangles), shoelace(c), 1e-12) << "seed " << kSeed << " trial " << trial;
        for (const Triangle& t : res.triangles)
            EXPECT_GE(cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z, 0.0) << "seed " << kSeed << " trial " << trial;
    }
}

// A bow-tie (self-intersecting: edge 0-1 crosses edge 2-3 at (0.5, 0.5)) turns
// both ways, so it is not convex, but ear clipping would cut it without
// complaint: the crossing makes it a bad polygon, fanned and flagged.
TEST(Triangulate, SelfIntersectingIsFlagged) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 2, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_EQ(r.triangles.size(), 3u);
    EXPECT_EQ(r.path, TriangulationPath::BadPolygonFan);
    EXPECT_TRUE(r.fallback_fan);
    EXPECT_FALSE(r.convex);
    EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));  // the fan from corner 0
    EXPECT_EQ(r.triangles[2], (Triangle{0, 3, 4}));
}

// The four-corner bow-tie: its two lobes have opposite windings.
TEST(Triangulate, FourCornerBowTieIsFlagged) {
    const std::vector<Vec3> c{{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 2, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_EQ(r.triangles.size(), 2u);
    EXPECT_EQ(r.path, TriangulationPath::BadPolygonFan);
    EXPECT_TRUE(r.fallback_fan);
}

// The pentagram {5/2}: every corner turns left, so a corner-by-corner
// convexity test passes it, but it turns twice around: self-intersecting.
std::vector<Vec3> pentagram(double z = 0) {
    std::vector<Vec3> c;
    for (int k = 0; k < 5; ++k) {
        const double a = 2 * M_PI * (2 * k) / 5 + 0.3;
        c.push_back({std::cos(a), std::sin(a), z});
    }
    return c;
}

TEST(Triangulate, PentagramIsNotConvexAndIsFlagged) {
    const auto r = triangulatePolygon(pentagram());
    EXPECT_EQ(r.triangles.size(), 3u);
    EXPECT_EQ(r.path, TriangulationPath::BadPolygonFan);
    EXPECT_TRUE(r.fallback_fan);
    EXPECT_FALSE(r.convex);
}

// The same star traced the other way (clockwise), and in a tilted plane.
TEST(Triangulate, PentagramIsFlaggedWhateverItsOrientation) {
    std::vector<Vec3> c = pentagram();
    std::reverse(c.begin(), c.end());
    EXPECT_EQ(triangulatePolygon(c).path, TriangulationPath::BadPolygonFan);
    for (Vec3& p : c) p = {p.z + 0.25 * p.x, p.x, p.y};  // normal mostly along x
    EXPECT_EQ(triangulatePolygon(c).path, TriangulationPath::BadPolygonFan);
}

// A convex polygon traced twice (a square's corners listed twice over): every
// turn is left, but it turns twice around. Not convex; bad.
TEST(Triangulate, ConvexPolygonTracedTwiceIsBad) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_FALSE(r.convex);
    EXPECT_NE(r.path, TriangulationPath::ConvexFan);
}

// The path each kind of polygon takes.
TEST(Triangulate, PathTaken) {
    EXPECT_EQ(triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).path, TriangulationPath::SingleTriangle);
    EXPECT_EQ(triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}).path,
              TriangulationPath::ConvexFan);
    // A corner on a straight edge does not make a convex polygon non-convex.
    EXPECT_EQ(triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}}).path,
              TriangulationPath::ConvexFan);
    // Nor does a repeated corner.
    EXPECT_EQ(triangulatePolygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}).path,
              TriangulationPath::ConvexFan);
    EXPECT_EQ(triangulatePolygon(std::vector<Vec3>{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {1, 0, 0}}).path,
              TriangulationPath::EarClipping);
}

// A corner that turns right by less than rounding can tell (Kettner et al.,
// "Classroom examples of robustness problems in geometric computations": p near
// (0.5, 0.5) on the line through (12, 12) and (24, 24)). Rounded arithmetic calls
// the quadrilateral convex and fans it; the exact predicate sees the reflex
// corner and ear-clips, and every triangle keeps the polygon's winding exactly.
TEST(Triangulate, ReflexCornerBelowRoundingIsSeenExactly) {
    auto rounded = [](Vec3 a, Vec3 b, Vec3 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); };
    const Vec3 q{12, 12, 0}, r{24, 24, 0}, w{0, 30, 0};
    std::optional<Vec3> found;
    for (int k = 0; k < 256 && !found; ++k)
        for (int l = 0; l < 256 && !found; ++l) {
            const Vec3 p{0.5 + k * 0x1p-53, 0.5 + l * 0x1p-53, 0};
            if (rounded(p, q, r) >= 0 && orient2d(p.x, p.y, q.x, q.y, r.x, r.y) < 0) found = p;
        }
    ASSERT_TRUE(found) << "no corner near (0.5, 0.5) that rounding misjudges";
    const std::vector<Vec3> c{*found, q, r, w};
    const auto res = triangulatePolygon(c);
    EXPECT_EQ(res.path, TriangulationPath::EarClipping);
    ASSERT_EQ(res.triangles.size(), 2u);
    for (const Triangle& t : res.triangles)
        EXPECT_GT(orient2d(c[t[0]].x, c[t[0]].y, c[t[1]].x, c[t[1]].y, c[t[2]].x, c[t[2]].y), 0);
}

TEST(Triangulate, ZeroAreaPolygonIsFannedAndFlagged) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_EQ(r.triangles.size(), 2u);
    EXPECT_TRUE(r.fallback_fan);
    EXPECT_EQ(r.path, TriangulationPath::BadPolygonFan);
}

}  // namespace
}  // namespace solidkit

// ---- triangulateLoops: regions with holes and islands ----
namespace solidkit {
namespace {

double signedArea(std::span<const Point2> p, const Triangle& t) {
    const Point2 a = p[t[0]], b = p[t[1]], c = p[t[2]];
    return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

// Square loop of side s centred at (cx, cy): counter-clockwise, or clockwise (a hole).
std::vector<uint32_t> square(std::vector<Point2>& pts, double cx, double cy, double s, bool ccw) {
    const uint32_t base = static_cast<uint32_t>(pts.size());
    const double h = s / 2;
    pts.insert(pts.end(), {{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}});
    std::vector<uint32_t> loop{base, base + 1, base + 2, base + 3};
    if (!ccw) std::reverse(loop.begin(), loop.end());
    return loop;
}

struct Totals {
    double area = 0;
    size_t negative = 0;
};
Totals totals(std::span<const Point2> p, const LoopTriangulation& t) {
    Totals r;
    for (const Triangle& tri : t.triangles) {
        const double a = signedArea(p, tri);
        r.area += a;
        r.negative += a < 0;
    }
    return r;
}

TEST(TriangulateLoops, SquareWithASquareHole) {
    std::vector<Point2> pts;
    const std::vector<std::vector<uint32_t>> loops = {square(pts, 0, 0, 4, true), square(pts, 0.5, 0, 1, false)};
    const LoopTriangulation t = triangulateLoops(pts, loops);
    EXPECT_EQ(t.fallback_fans, 0u);
    EXPECT_EQ(t.triangles.size(), 8u);  // 8 corners, one hole: n + 2h - 2
    const Totals s = totals(pts, t);
    EXPECT_DOUBLE_EQ(s.area, 16.0 - 1.0);
    EXPECT_EQ(s.negative, 0u);
}

TEST(TriangulateLoops, ManyHolesLikeAMengerSection) {
    // A 9 x 9 square with the 3 x 3 grid of unit holes of a Menger sponge level-2 face.
    std::vector<Point2> pts;
    std::vector<std::vector<uint32_t>> loops = {square(pts, 4.5, 4.5, 9, true)};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (i != 1 || j != 1) loops.push_back(square(pts, 1.5 + 3 * i, 1.5 + 3 * j, 1, false));
    loops.push_back(square(pts, 4.5, 4.5, 3, false));
    const LoopTriangulation t = triangulateLoops(pts, loops);
    EXPECT_EQ(t.fallback_fans, 0u);
    const Totals s = totals(pts, t);
    EXPECT_DOUBLE_EQ(s.area, 81.0 - 8.0 - 9.0);
    EXPECT_EQ(s.negative, 0u);
}

TEST(TriangulateLoops, IslandInAHoleInAnOuterLoop) {
    std::vector<Point2> pts;
    const std::vector<std::vector<uint32_t>> loops = {square(pts, 0, 0, 10, true), square(pts, 0, 0, 6, false),
                                                      square(pts, 0, 0, 2, true)};
    const LoopTriangulation t = triangulateLoops(pts, loops);
    const Totals s = totals(pts, t);
    EXPECT_DOUBLE_EQ(s.area, 100.0 - 36.0 + 4.0);
    EXPECT_EQ(s.negative, 0u);
}

TEST(TriangulateLoops, LoneClockwiseLoopIsANegativeRegion) {
    std::vector<Point2> pts;
    const std::vector<std::vector<uint32_t>> loops = {square(pts, 0, 0, 2, false), square(pts, 5, 0, 2, true)};
    const LoopTriangulation t = triangulateLoops(pts, loops);
    const Totals s = totals(pts, t);
    EXPECT_DOUBLE_EQ(s.area, 0.0);  // -4 + 4: signed areas add up
    EXPECT_EQ(s.negative, 2u);
}

TEST(TriangulateLoops, LoopsTouchingAtACorner) {
    // Two squares sharing corner 2 of the first (a figure eight through one vertex).
    std::vector<Point2> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 1}, {2, 2}, {1, 2}};
    const std::vector<std::vector<uint32_t>> loops = {{0, 1, 2, 3}, {2, 4, 5, 6}};
    const LoopTriangulation t = triangulateLoops(pts, loops);
    EXPECT_DOUBLE_EQ(totals(pts, t).area, 2.0);
    EXPECT_EQ(t.triangles.size(), 4u);
}

TEST(TriangulateLoops, HoleTouchingTheOuterLoopAtACorner) {
    // A triangular hole whose corner (0, 2) is a corner of the outer square
    // too: joined there, never bridged a second time (which would leave
    // triangles on an edge three times).
    const std::vector<Point2> pts = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 2}, {2, 3}, {2, 1}};
    const std::vector<std::vector<uint32_t>> loops = {{0, 1, 2, 3, 4}, {4, 5, 6}};
    const LoopTriangulation t = triangulateLoops(pts, loops);
    EXPECT_EQ(t.fallback_fans, 0u);
    const Totals s = totals(pts, t);
    EXPECT_DOUBLE_EQ(s.area, 16.0 - 2.0);
    EXPECT_EQ(s.negative, 0u);
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (const Triangle& tri : t.triangles)
        for (int k = 0; k < 3; ++k) ++uses[std::minmax(tri[k], tri[(k + 1) % 3])];
    for (const auto& [e, n] : uses) EXPECT_LE(n, 2) << e.first << "-" << e.second;
}

TEST(TriangulateLoops, NearlyStraightCornersGetNoSlivers) {
    // A convex polygon whose every other corner is pushed out by 1e-9: ear
    // clipping alone makes slivers there; the flips leave none thinner than
    // the polygon needs.
    std::vector<Point2> pts;
    std::vector<uint32_t> loop;
    const int n = 200;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n, r = (i % 2) ? 1.0 + 1e-9 : 1.0;
        pts.push_back({r * std::cos(a), r * std::sin(a)});
        loop.push_back(static_cast<uint32_t>(i));
    }
    const LoopTriangulation t = triangulateLoops(pts, std::vector<std::vector<uint32_t>>{loop});
    ASSERT_EQ(t.triangles.size(), static_cast<size_t>(n - 2));
    size_t slivers = 0;
    for (const Triangle& tri : t.triangles) slivers += signedArea(pts, tri) < 1e-6;
    EXPECT_LE(slivers, 2u);
}

TEST(TriangulateLoops, ASliverWithAFarCornerIsFlipped) {
    // A corner 1e-15 off the straight edge from (0, 0) to (0.2, 0) is an ear,
    // a sliver; the triangle across its long edge reaches 300 away. The flip
    // to that far corner must happen (a cap along a wall of many strips, the
    // wall's other side far off, kept such slivers: 1002_tray_bottom).
    const std::vector<Point2> pts = {{0.1, -1e-15}, {0.2, 0}, {0.1, 300}, {0, 0}};
    const LoopTriangulation t = triangulateLoops(pts, std::vector<std::vector<uint32_t>>{{0, 1, 2, 3}});
    ASSERT_EQ(t.triangles.size(), 2u);
    for (const Triangle& tri : t.triangles) EXPECT_GT(signedArea(pts, tri), 1.0) << tri[0] << " " << tri[1] << " " << tri[2];
}

// Every edge used by two triangles is locally Delaunay (the far corner of
// one is not inside the other's circumcircle, to the flips' own margin), and
// every edge is used at most twice: the count of those that are not.
size_t nonDelaunayEdges(std::span<const Point2> p, const std::vector<Triangle>& tris) {
    std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> third;  // edge -> far corners
    for (const Triangle& t : tris)
        for (int k = 0; k < 3; ++k) third[std::minmax(t[k], t[(k + 1) % 3])].push_back(t[(k + 2) % 3]);
    size_t bad = 0;
    for (const auto& [e, far] : third) {
        if (far.size() > 2) ++bad;
        if (far.size() != 2) continue;
        // In-circle of far[1] against (e.first, e.second, far[0]) made counter-clockwise.
        Point2 a = p[e.first], b = p[e.second], c = p[far[0]];
        if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0) std::swap(a, b);
        const Point2 d = p[far[1]];
        const double ax = a.x - d.x, ay = a.y - d.y, bx = b.x - d.x, by = b.y - d.y, cx = c.x - d.x, cy = c.y - d.y;
        const double det = (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay) +
                           (cx * cx + cy * cy) * (ax * by - bx * ay);
        const double scale = (ax * ax + ay * ay + bx * bx + by * by + cx * cx + cy * cy);
        bad += det > 1e-6 * scale * scale;
    }
    return bad;
}

TEST(TriangulateLoops, LongEllipseComesOutDelaunay) {
    // 3000 corners on an ellipse of axes 6 and 1: walking around the ring
    // would fan from one corner; ears by circumradius and the flips give the
    // Delaunay triangulation (a strip across the short axis).
    std::vector<Point2> pts;
    std::vector<uint32_t> loop;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.3) / n;
        pts.push_back({3 * std::cos(a), 0.5 * std::sin(a)});
        loop.push_back(static_cast<uint32_t>(i));
    }
    const LoopTriangulation t = triangulateLoops(pts, std::vector<std::vector<uint32_t>>{loop});
    ASSERT_EQ(t.triangles.size(), static_cast<size_t>(n - 2));
    EXPECT_EQ(t.fallback_fans, 0u);
    EXPECT_EQ(totals(pts, t).negative, 0u);
    EXPECT_NEAR(totals(pts, t).area, 0.5 * n * 3 * 0.5 * std::sin(2 * std::numbers::pi / n), 1e-9);
    EXPECT_EQ(nonDelaunayEdges(pts, t.triangles), 0u);
}

TEST(TriangulateLoops, ZigZagAnnulusTilesExactly) {
    // An annulus whose two loops zig-zag (every other corner 1% out), as a
    // plane section through a triangulated surface does: half the corners are
    // reflex, held by the ear test's grid and dropped as they turn convex.
    std::vector<Point2> pts;
    std::vector<std::vector<uint32_t>> loops(2);
    const int n = 1200;
    for (int ring = 0; ring < 2; ++ring)
        for (int i = 0; i < n; ++i) {
            const double a = 2 * std::numbers::pi * i / n * (ring == 0 ? 1 : -1);
            const double r = (ring == 0 ? 2.0 : 1.0) * (i % 2 ? 1.01 : 1.0);
            loops[ring].push_back(static_cast<uint32_t>(pts.size()));
            pts.push_back({r * std::cos(a), r * std::sin(a)});
        }
    const LoopTriangulation t = triangulateLoops(pts, loops);
    EXPECT_EQ(t.fallback_fans, 0u);
    EXPECT_EQ(t.triangles.size(), static_cast<size_t>(2 * n));  // n + 2h - 2 corners with a bridge: 2n + 2 - 2
    const Totals s = totals(pts, t);
    EXPECT_EQ(s.negative, 0u);
    // The exact area: each loop's shoelace sum, outer minus inner.
    double outer = 0, inner = 0;
    for (int i = 0; i < n; ++i) {
        const Point2 a = pts[loops[0][i]], b = pts[loops[0][(i + 1) % n]], c = pts[loops[1][i]], d = pts[loops[1][(i + 1) % n]];
        outer += 0.5 * (a.x * b.y - b.x * a.y);
        inner += 0.5 * (c.x * d.y - d.x * c.y);
    }
    EXPECT_NEAR(s.area, outer + inner, 1e-11);
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (const Triangle& tri : t.triangles)
        for (int k = 0; k < 3; ++k) ++uses[std::minmax(tri[k], tri[(k + 1) % 3])];
    size_t boundary = 0;
    for (const auto& [e, u] : uses) {
        EXPECT_LE(u, 2) << e.first << "-" << e.second;
        boundary += u == 1;
    }
    EXPECT_EQ(boundary, static_cast<size_t>(2 * n));  // the loops' own edges, each once
}

}  // namespace
}  // namespace solidkit
