// Contact between convex polyhedra: known answers (cubes at offsets along
// axes, edges and diagonals; diamond prisms edge to edge; a tetrahedron's
// corner on a face; hull spheres against the analytic distance), GJK against
// SAT, and both against a brute force over every pair of features on seeded
// random hulls at random poses.
#include "core/contact/contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "core/base/error.h"
#include "core/contact/convex_shape.h"
#include "core/contact/gjk.h"
#include "core/contact/sat.h"
#include "core/convex/hull.h"
#include "core/spatial/distance.h"

namespace solidkit {
namespace {

ConvexShape shapeOf(const std::vector<Vec3>& points) { return makeConvexShape(convexHull(points).polyhedron); }

// The box [0, size.x] x [0, size.y] x [0, size.z].
ConvexShape box(Vec3 size = {1, 1, 1}) {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i) p.push_back({size.x * (i & 1), size.y * ((i >> 1) & 1), size.z * ((i >> 2) & 1)});
    return shapeOf(p);
}

// A square prism turned 45 degrees about z, exactly: its cross-section has
// corners (±1, 0) and (0, ±1), from z = 0 to z = 1.
ConvexShape diamondPrism() {
    std::vector<Vec3> p;
    for (double z : {0.0, 1.0})
        for (const Vec3 c : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{-1, 0, 0}, Vec3{0, -1, 0}}) p.push_back(c + Vec3{0, 0, z});
    return shapeOf(p);
}

AffineMap at(Vec3 t) { return {Mat3::identity(), t}; }

// Manifolds are clipped with the pair's tolerance as slack (1e-9 of the
// larger diagonal, under 2e-9 for unit cubes): their corners, lengths and
// areas are exact to a few times that.
constexpr double kManifoldSlack = 2e-8;

double polygonArea(const std::vector<Vec3>& p) {
    Vec3 s;
    for (size_t i = 0; i < p.size(); ++i) s += cross(p[i], p[(i + 1) % p.size()]);
    return length(s) / 2;
}

TEST(Contact, CubesApartAlongAnAxisFaceEachOtherInASquare) {
    const ConvexShape a = box(), b = box();
    const Contact c = contact(a, {}, b, at({2, 0, 0}));
    EXPECT_EQ(c.state, Contact::State::Apart);
    EXPECT_NEAR(c.distance, 1.0, 1e-15);
    EXPECT_NEAR(c.normal.x, 1.0, 1e-15);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_EQ(c.manifold.points.size(), 4u);
    EXPECT_NEAR(polygonArea(c.manifold.points), 1.0, kManifoldSlack);
    for (const Vec3& p : c.manifold.points) EXPECT_NEAR(p.x, 1.5, 1e-15);  // midway between the faces
    for (double s : c.manifold.separations) EXPECT_NEAR(s, 1.0, 1e-15);

    // Shifted sideways the faces still face each other, over the 0.7 x 0.8 overlap.
    const Contact d = contact(a, {}, b, at({1.5, 0.3, 0.2}));
    EXPECT_NEAR(d.distance, 0.5, 1e-15);
    ASSERT_EQ(d.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_NEAR(polygonArea(d.manifold.points), 0.7 * 0.8, kManifoldSlack);
}

TEST(Contact, CubesApartAlongAnEdgeDiagonalMeetAlongASegment) {
    const ConvexShape a = box(), b = box();
    const Contact c = contact(a, {}, b, at({2, 2, 0}));
    EXPECT_EQ(c.state, Contact::State::Apart);
    EXPECT_NEAR(c.distance, std::sqrt(2.0), 1e-14);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Segment);
    EXPECT_NEAR(length(c.manifold.points[1] - c.manifold.points[0]), 1.0, kManifoldSlack);
    EXPECT_NEAR(c.manifold.points[0].x, 1.5, 1e-12);
    EXPECT_NEAR(c.manifold.points[0].y, 1.5, 1e-12);
}

TEST(Contact, CubesApartAlongTheBodyDiagonalMeetAtAPoint) {
    const ConvexShape a = box(), b = box();
    const Contact c = contact(a, {}, b, at({2, 2, 2}));
    EXPECT_EQ(c.state, Contact::State::Apart);
    EXPECT_NEAR(c.distance, std::sqrt(3.0), 1e-14);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Point);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.manifold.points[0][i], 1.5, 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.point_a[i], 1.0, 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.point_b[i], 2.0, 1e-12);
}

TEST(Contact, CubesFaceOnFaceTouchExactly) {
    const ConvexShape a = box(), b = box();
    const Contact c = contact(a, {}, b, at({1, 0, 0}));
    EXPECT_EQ(c.state, Contact::State::Touching);
    EXPECT_EQ(c.distance, 0.0);
    EXPECT_EQ(c.depth, 0.0);
    EXPECT_NEAR(c.normal.x, 1.0, 1e-15);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_NEAR(polygonArea(c.manifold.points), 1.0, kManifoldSlack);

    // Half a face on a face: a quarter of the area.
    const Contact d = contact(a, {}, b, at({1, 0.5, 0.5}));
    EXPECT_EQ(d.state, Contact::State::Touching);
    ASSERT_EQ(d.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_NEAR(polygonArea(d.manifold.points), 0.25, kManifoldSlack);

    // Stacked on top, and far from the origin: still touching, not a jitter.
    const Contact e = contact(a, at({1e6, -3e5, 7e4}), b, at({1e6, -3e5, 7e4 + 1}));
    EXPECT_EQ(e.state, Contact::State::Touching);
    EXPECT_NEAR(e.normal.z, 1.0, 1e-12);
}

TEST(Contact, OverlappingCubesPushApartAlongTheShallowestFace) {
    const ConvexShape a = box(), b = box();
    const Contact c = contact(a, {}, b, at({0.75, 0.1, 0.2}));
    EXPECT_EQ(c.state, Contact::State::Overlapping);
    EXPECT_NEAR(c.depth, 0.25, 1e-15);
    EXPECT_NEAR(c.normal.x, 1.0, 1e-15);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_NEAR(polygonArea(c.manifold.points), 0.9 * 0.8, kManifoldSlack);
    for (double s : c.manifold.separations) EXPECT_NEAR(s, -0.25, 1e-15);
    // Moved by the depth along the normal, B touches A.
    const Contact moved = contact(a, {}, b, at(Vec3{0.75, 0.1, 0.2} + c.normal * c.depth));
    EXPECT_EQ(moved.state, Contact::State::Touching);
}

TEST(Contact, DiamondPrismsEdgeToEdgeTouchAlongASegment) {
    // Two square prisms turned 45 degrees, side by side: they touch along
    // their vertical edges (x = 1, y = 0), which are parallel.
    const ConvexShape a = diamondPrism(), b = diamondPrism();
    const Contact c = contact(a, {}, b, at({2, 0, 0}));
    EXPECT_EQ(c.state, Contact::State::Touching);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Segment);
    EXPECT_NEAR(length(c.manifold.points[1] - c.manifold.points[0]), 1.0, kManifoldSlack);
    for (const Vec3& p : c.manifold.points) {
        EXPECT_NEAR(p.x, 1.0, kManifoldSlack);
        EXPECT_NEAR(p.y, 0.0, kManifoldSlack);
    }
    // One apart: no face of either faces the gap, the edges still do.
    const Contact d = contact(a, {}, b, at({3, 0, 0}));
    EXPECT_EQ(d.state, Contact::State::Apart);
    EXPECT_NEAR(d.distance, 1.0, 1e-14);
    EXPECT_LT(d.axis.separation, d.distance - 0.1);  // the best axis is a face of neither shape's gap
    ASSERT_EQ(d.manifold.kind, ContactManifold::Kind::Segment);
    EXPECT_NEAR(length(d.manifold.points[1] - d.manifold.points[0]), 1.0, kManifoldSlack);
    EXPECT_NEAR(d.manifold.points[0].x, 1.5, 1e-12);
}

TEST(Contact, CrossedRidgesOverlapAlongTheirEdges) {
    // A ridge along x (a diamond in y-z) under a ridge along y (a diamond in
    // x-z) whose lowest edge is 0.1 below A's top edge: the shallowest axis
    // is the cross product of the two edges, z; the contact is one point.
    std::vector<Vec3> pa, pb;
    static constexpr std::array<std::array<double, 2>, 4> kDiamond{{{1, 0}, {0, 1}, {-1, 0}, {0, -1}}};
    for (double s : {-1.0, 1.0})
        for (const std::array<double, 2>& d : kDiamond) {
            pa.push_back({s, d[0], d[1]});
            pb.push_back({d[0], s, d[1]});
        }
    const ConvexShape a = shapeOf(pa), b = shapeOf(pb);
    const Contact c = contact(a, {}, b, at({0, 0, 1.9}));
    EXPECT_EQ(c.state, Contact::State::Overlapping);
    EXPECT_EQ(c.axis.kind, SatAxis::Kind::Edges);
    EXPECT_NEAR(c.depth, 0.1, 1e-14);
    EXPECT_NEAR(c.normal.z, 1.0, 1e-14);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Point);
    EXPECT_NEAR(c.manifold.points[0].z, 0.95, 1e-14);
    EXPECT_NEAR(c.manifold.points[0].x, 0.0, 1e-14);
    EXPECT_NEAR(c.manifold.points[0].y, 0.0, 1e-14);

    // Raised to touch exactly: the edges cross at one point.
    const Contact t = contact(a, {}, b, at({0, 0, 2}));
    EXPECT_EQ(t.state, Contact::State::Touching);
    ASSERT_EQ(t.manifold.kind, ContactManifold::Kind::Point);
    EXPECT_NEAR(t.manifold.points[0].z, 1.0, 1e-14);
}

TEST(Contact, ATetrahedronsCornerOnAFaceIsAPoint) {
    const ConvexShape cube = box();
    const ConvexShape tet = shapeOf({{0.5, 0.5, 1}, {0, 0, 2}, {1, 0, 2}, {0.5, 1, 2}});
    const Contact c = contact(cube, {}, tet, {});
    EXPECT_EQ(c.state, Contact::State::Touching);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Point);
    EXPECT_NEAR(c.manifold.points[0].x, 0.5, 1e-15);
    EXPECT_NEAR(c.manifold.points[0].y, 0.5, 1e-15);
    EXPECT_NEAR(c.manifold.points[0].z, 1.0, 1e-15);
    // Lifted by 0.25: apart by exactly that, along the face normal.
    const Contact d = contact(cube, {}, tet, at({0, 0, 0.25}));
    EXPECT_EQ(d.state, Contact::State::Apart);
    EXPECT_NEAR(d.distance, 0.25, 1e-15);
    ASSERT_EQ(d.manifold.kind, ContactManifold::Kind::Point);
}

// Points on the unit sphere (a Fibonacci lattice): their hull lies inside
// the sphere, within its chordal error of it.
std::vector<Vec3> spherePoints(int n) {
    std::vector<Vec3> p;
    const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
        p.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
    }
    return p;
}

TEST(Contact, HullSpheresAreApartByTheSphereDistanceWithinTheirChordalError) {
    const std::vector<Vec3> points = spherePoints(400);
    const ConvexShape s = shapeOf(points);
    // The chordal error: how far inside the sphere the hull's faces come.
    double sag = 0;
    for (const Plane& p : s.polyhedron.planes) sag = std::max(sag, 1 + p.d);
    ASSERT_GT(sag, 0);
    ASSERT_LT(sag, 0.05);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (int k = 0; k < 50; ++k) {
        const Vec3 dir = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        const double centres = 2.5 + 0.01 * k;
        const Contact c = contact(s, {}, s, at(dir * centres));
        ASSERT_EQ(c.state, Contact::State::Apart);
        EXPECT_GE(c.distance, centres - 2 - 1e-12) << "k " << k;
        EXPECT_LE(c.distance, centres - 2 + 2 * sag + 1e-12) << "k " << k;
    }
}

// A hull from a real decomposition (a piece of the corpus's mengerSponge3, as
// `decompose` wrote it): 13 of its 16 corners lie on one cut plane to within
// float32 rounding, in slivers. Along that plane's normal the dot products of
// those corners are equal to rounding, so a climb that moves only on a
// strictly larger value stalls there (it did, at corner 8 from corner 2),
// while the farthest corner is 0.064 away across the plateau. A shape that
// small is scanned (kScanSupportCorners), and one of at most 64 corners has
// its plateaus scanned too, so a small cap of corners is added just beyond
// the farthest corner: the piece's cut face, and its plateau, stay, and a
// climb from every corner must cross the plateau (flooding it) and go on up
// into the cap.
TEST(ConvexShape, TheClimbCrossesAPlateauOfRoundingTies) {
    const std::vector<Vec3> corners{
        {-0.38802083500195295, 0.3888888955116272, -0.1643855836165701},
        {-0.38802083500195295, 0.3888888955116272, -0.086596334670404326},
        {-0.38802083500195295, 0.49314113393638581, -0.16347913874448758},
        {-0.38802083500195295, 0.49437026323338945, -0.1643855836165701},
        {-0.27864583663176745, 0.3888888955116272, -0.1643855836165701},
        {-0.27864583663176745, 0.3888888955116272, -0.085218229076770388},
        {-0.30780788567721457, 0.3888888955116272, -0.085585665726006593},
        {-0.35822354809122647, 0.3888888955116272, -0.086220894136656331},
        {-0.38333914203992797, 0.49445025099397949, -0.1643855836165701},
        {-0.35949681160087293, 0.49485760248723987, -0.1643855836165701},
        {-0.31481480598449707, 0.49562100444394974, -0.1643855836165701},
        {-0.29907961368808716, 0.49588984368745681, -0.1643855836165701},
        {-0.27864583663176745, 0.4962389592916599, -0.1643855836165701},
        {-0.31481480598449707, 0.39827049253109437, -0.092592589557170868},
        {-0.27864583663176745, 0.49510646566014993, -0.1635504045614041},
        {-0.27864583663176745, 0.42512853045012466, -0.11194383991057204}};
    // The cut plane's normal (another piece's face), and then its neighbours.
    std::vector<Vec3> directions{{0.010140002363048259, -0.59349552166259245, -0.8047734129048526}};
    std::mt19937_64 rng(3);
    std::vector<Vec3> points = corners;
    Vec3 top = corners[0];
    for (const Vec3& p : corners)
        if (dot(directions[0], p) > dot(directions[0], top)) top = p;
    std::normal_distribution<double> normal;
    for (int k = 0; k < 400; ++k)
        points.push_back(top + directions[0] * 0.004 + normalized(Vec3{normal(rng), normal(rng), normal(rng)}) * 0.002);
    const ConvexShape s = shapeOf(points);
    ASSERT_GT(s.corners().size(), 64u);
    // The plateau is still there: the 13 corners on the cut plane are corners.
    size_t kept = 0;
    for (const Vec3& p : corners) kept += std::find(s.corners().begin(), s.corners().end(), p) != s.corners().end();
    ASSERT_GE(kept, 13u);
    std::normal_distribution<double> jitter(0, 1e-9);
    for (int k = 0; k < 50; ++k)
        directions.push_back(directions[0] + Vec3{jitter(rng), jitter(rng), jitter(rng)});
    for (const Vec3& d : directions) {
        double best = -std::numeric_limits<double>::infinity();
        for (const Vec3& p : s.corners()) best = std::max(best, dot(d, p));
        for (uint32_t start = 0; start < s.corners().size(); ++start)
            EXPECT_GE(dot(d, s.corners()[climbSupport(s, d, start)]), best - 1e-15) << "start " << start;
    }
}

// ---- Against brute force ---------------------------------------------------

struct Brute {
    std::vector<Vec3> corners;
    std::vector<std::array<Vec3, 3>> triangles;
    std::vector<std::array<Vec3, 2>> edges;
    std::vector<Plane> planes;
};

Brute bruteOf(const ConvexShape& s, const AffineMap& pose) {
    const PosedShape p = posed(s, pose);
    Brute b;
    b.corners = p.corners;
    b.planes = p.planes;
    for (size_t f = 0; f < s.polyhedron.boundary.faceCount(); ++f) {
        const std::span<const uint32_t> face = s.polyhedron.boundary.face(f);
        for (size_t i = 1; i + 1 < face.size(); ++i)
            b.triangles.push_back({p.corners[face[0]], p.corners[face[i]], p.corners[face[i + 1]]});
    }
    for (const std::array<uint32_t, 2>& e : s.edges) b.edges.push_back({p.corners[e[0]], p.corners[e[1]]});
    return b;
}

double pointSegment(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return length(p - (a + ab * t));
}

// Segments: the four ends against the other segment, and the two lines'
// common perpendicular where it meets both segments inside.
double segmentSegment(Vec3 p0, Vec3 p1, Vec3 q0, Vec3 q1) {
    double best = std::min({pointSegment(p0, q0, q1), pointSegment(p1, q0, q1), pointSegment(q0, p0, p1),
                            pointSegment(q1, p0, p1)});
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = dot(d1, d1), b = dot(d1, d2), c = dot(d1, r), e = dot(d2, d2), f = dot(d2, r);
    const double det = a * e - b * b;
    if (det > 1e-12 * a * e) {
        const double s = (b * f - c * e) / det, t = (a * f - b * c) / det;
        if (s > 0 && s < 1 && t > 0 && t < 1) best = std::min(best, length((p0 + d1 * s) - (q0 + d2 * t)));
    }
    return best;
}

// Inside a solid (a flat polygon, a segment or a point encloses nothing: a
// point on one is found by the edge-face crossings instead).
bool inside(const Brute& s, Vec3 p) {
    if (s.planes.size() < 4) return false;
    for (const Plane& plane : s.planes)
        if (plane.signedDistance(p) > 0) return false;
    return true;
}

double volume6(Vec3 a, Vec3 b, Vec3 c, Vec3 d) { return dot(b - a, cross(c - a, d - a)); }

bool segmentCrossesTriangle(Vec3 p, Vec3 q, const std::array<Vec3, 3>& t) {
    const double sp = volume6(t[0], t[1], t[2], p), sq = volume6(t[0], t[1], t[2], q);
    if ((sp > 0) == (sq > 0)) return false;
    const double u = volume6(p, q, t[0], t[1]), v = volume6(p, q, t[1], t[2]), w = volume6(p, q, t[2], t[0]);
    return (u > 0 && v > 0 && w > 0) || (u < 0 && v < 0 && w < 0);
}

// Overlapping by brute force: a corner of one inside the other, or an edge
// of one crossing a face of the other.
bool bruteOverlap(const Brute& a, const Brute& b) {
    for (const Vec3& p : a.corners)
        if (inside(b, p)) return true;
    for (const Vec3& p : b.corners)
        if (inside(a, p)) return true;
    for (const auto& e : a.edges)
        for (const auto& t : b.triangles)
            if (segmentCrossesTriangle(e[0], e[1], t)) return true;
    for (const auto& e : b.edges)
        for (const auto& t : a.triangles)
            if (segmentCrossesTriangle(e[0], e[1], t)) return true;
    return false;
}

// The least distance over corner-face, face-corner and edge-edge pairs.
double bruteDistance(const Brute& a, const Brute& b) {
    double best2 = std::numeric_limits<double>::infinity();
    for (const Vec3& p : a.corners)
        for (const auto& t : b.triangles) best2 = std::min(best2, pointTriangleDistanceSquared(p, t[0], t[1], t[2]));
    for (const Vec3& p : b.corners)
        for (const auto& t : a.triangles) best2 = std::min(best2, pointTriangleDistanceSquared(p, t[0], t[1], t[2]));
    double best = std::sqrt(best2);
    for (const auto& e : a.edges)
        for (const auto& f : b.edges) best = std::min(best, segmentSegment(e[0], e[1], f[0], f[1]));
    return best;
}

AffineMap randomPose(std::mt19937_64& rng, double spread) {
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(-spread, spread);
    const Quat q{normal(rng), normal(rng), normal(rng), normal(rng)};
    return {toMatrix(q), {uniform(rng), uniform(rng), uniform(rng)}};
}

ConvexShape randomHull(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    std::uniform_int_distribution<int> count(8, 40);
    std::uniform_real_distribution<double> stretch(0.3, 1.5);
    const Vec3 scale{stretch(rng), stretch(rng), stretch(rng)};
    std::vector<Vec3> p(static_cast<size_t>(count(rng)));
    for (Vec3& x : p) x = Vec3{normal(rng) * scale.x, normal(rng) * scale.y, normal(rng) * scale.z};
    return shapeOf(p);
}

// Small shapes are scanned, not climbed (kScanSupportCorners): the answer
// is the first farthest corner, on random directions and on the face
// normals and axes where corners tie, for a shape and for it posed.
TEST(ConvexShape, ASmallShapesSupportIsTheFirstFarthestCorner) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> normal;
    int ties = 0;
    for (int k = 0; k < 200; ++k) {
        const ConvexShape s = k % 4 == 0 ? box({1.0 + k * 0.01, 2, 3}) : randomHull(rng);
        if (s.corners().size() > kScanSupportCorners) continue;
        std::vector<Vec3> directions{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {1, 1, 0}};
        for (const Plane& p : s.polyhedron.planes) directions.push_back(p.n);
        for (int d = 0; d < 20; ++d) directions.push_back({normal(rng), normal(rng), normal(rng)});
        for (const Vec3& d : directions) {
            uint32_t first = 0;
            size_t at_top = 0;
            for (uint32_t v = 1; v < s.corners().size(); ++v)
                if (dot(d, s.corners()[v]) > dot(d, s.corners()[first])) first = v;
            for (const Vec3& c : s.corners()) at_top += dot(d, c) == dot(d, s.corners()[first]) ? 1 : 0;
            ties += at_top > 1 ? 1 : 0;
            ASSERT_EQ(climbSupport(s, d, 0), first) << "shape " << k;
            ASSERT_EQ(climbSupport(posed(s, {}), d), first) << "shape " << k;
        }
    }
    EXPECT_GT(ties, 100);
}

TEST(Contact, RandomPairsAgreeWithBruteForce) {
    const uint64_t seed = 20261224;
    std::mt19937_64 rng(seed);
    std::vector<ConvexShape> hulls;
    for (int i = 0; i < 40; ++i) hulls.push_back(randomHull(rng));
    std::uniform_int_distribution<size_t> pick(0, hulls.size() - 1);
    int apart = 0, overlapping = 0;
    for (int k = 0; k < 10000; ++k) {
        const ConvexShape& a = hulls[pick(rng)];
        const ConvexShape& b = hulls[pick(rng)];
        const AffineMap pa = randomPose(rng, 2.0), pb = randomPose(rng, 2.0);
        const Brute ba = bruteOf(a, pa), bb = bruteOf(b, pb);
        const bool brute_overlap = bruteOverlap(ba, bb);
        const double brute = brute_overlap ? 0.0 : bruteDistance(ba, bb);
        if (!brute_overlap && brute < 1e-6) continue;  // too near touching for the brute force to say
        const Contact c = contact(a, pa, b, pb);
        ASSERT_FALSE(c.gjk_exhausted) << "seed " << seed << " pair " << k;
        ASSERT_EQ(c.state == Contact::State::Apart, !brute_overlap) << "seed " << seed << " pair " << k;
        if (brute_overlap) {
            ++overlapping;
            ASSERT_GT(c.depth, 0) << "seed " << seed << " pair " << k;
            // SAT: no axis separates overlapping shapes.
            EXPECT_LT(c.axis.separation, 0) << "seed " << seed << " pair " << k;
            continue;
        }
        ++apart;
        const double scale = std::max(a.diagonal, b.diagonal);
        ASSERT_NEAR(c.distance, brute, 1e-9 * scale) << "seed " << seed << " pair " << k;
        EXPECT_NEAR(length(c.point_b - c.point_a), c.distance, 1e-12 * scale);
        // SAT against GJK: some axis separates shapes that are apart, and
        // none by more than their distance.
        EXPECT_GT(c.axis.separation, 0) << "seed " << seed << " pair " << k;
        EXPECT_LE(c.axis.separation, c.distance + 1e-9 * scale) << "seed " << seed << " pair " << k;
    }
    EXPECT_GT(apart, 2000);
    EXPECT_GT(overlapping, 2000);
}

TEST(Contact, TheDepthIsTheLeastTranslationThatSeparates) {
    const uint64_t seed = 77;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
        const ConvexShape a = randomHull(rng), b = randomHull(rng);
        const AffineMap pa = randomPose(rng, 0.5), pb = randomPose(rng, 0.5);
        const Contact c = contact(a, pa, b, pb);
        if (c.state != Contact::State::Overlapping) continue;
        ++checked;
        // Against the Minkowski difference A - B built as the hull of every
        // corner difference (no SAT, no Gauss map): the origin is inside it,
        // and the depth is its distance to the nearest face plane.
        const PosedShape ca = posed(a, pa), cb = posed(b, pb);
        std::vector<Vec3> difference;
        for (const Vec3& x : ca.corners)
            for (const Vec3& y : cb.corners) difference.push_back(x - y);
        double nearest_face = std::numeric_limits<double>::infinity();
        for (const Plane& plane : convexHull(difference).polyhedron.planes) nearest_face = std::min(nearest_face, -plane.d);
        EXPECT_NEAR(c.depth, nearest_face, 1e-12 * std::max(ca.diagonal, cb.diagonal)) << "seed " << seed << " pair " << k;
        AffineMap out = pb;
        // Along the normal by the depth: touching; a little less: overlapping.
        out.offset = pb.offset + c.normal * c.depth;
        EXPECT_EQ(contact(a, pa, b, out).state, Contact::State::Touching) << "seed " << seed << " pair " << k;
        if (c.depth * 1e-3 > 10 * c.tolerance) {
            out.offset = pb.offset + c.normal * (c.depth * 0.999);
            EXPECT_EQ(contact(a, pa, b, out).state, Contact::State::Overlapping) << "seed " << seed << " pair " << k;
        }
        // Along any other direction by the depth: still overlapping or touching, never apart.
        for (int d = 0; d < 10; ++d) {
            const Vec3 u = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
            out.offset = pb.offset + u * (c.depth * (1 - 1e-9));
            EXPECT_NE(contact(a, pa, b, out).state, Contact::State::Apart) << "seed " << seed << " pair " << k;
        }
    }
    EXPECT_GT(checked, 100);
}

TEST(Contact, GjkIntersectsMatchesTheDistance) {
    std::mt19937_64 rng(5);
    for (int k = 0; k < 2000; ++k) {
        const ConvexShape a = randomHull(rng), b = randomHull(rng);
        const AffineMap pa = randomPose(rng, 2.0), pb = randomPose(rng, 2.0);
        const double tol = contactTolerance(a, pa, b, pb);
        const GjkResult g = gjkDistance(a, pa, b, pb, tol);
        EXPECT_EQ(gjkIntersects(a, pa, b, pb, tol), g.within_tolerance) << "pair " << k;
    }
}

// ---- Degenerate shapes: flat polygons, segments, points --------------------

TEST(ConvexShapeOf, PointsSpanningFewerDimensionsAreFlatASegmentOrAPoint) {
    const ConvexShape flat = convexShapeOf(std::vector<Vec3>{{0, 0, 1}, {1, 0, 1}, {0.5, 0.5, 1}, {1, 1, 1}, {0, 1, 1}});
    EXPECT_EQ(flat.dimension, ConvexShape::Dimension::Flat);
    EXPECT_EQ(flat.corners().size(), 4u);  // the inner point is no corner
    ASSERT_EQ(flat.polyhedron.planes.size(), 2u);  // front and back, opposite, in the plane z = 1
    EXPECT_NEAR(std::fabs(flat.polyhedron.planes[0].n.z), 1.0, 1e-15);
    EXPECT_NEAR(flat.polyhedron.planes[0].n.z, -flat.polyhedron.planes[1].n.z, 1e-15);
    for (const Plane& p : flat.polyhedron.planes) EXPECT_NEAR(p.signedDistance({0.5, 0.5, 1}), 0.0, 1e-15);
    EXPECT_EQ(flat.edges.size(), 4u);
    const ConvexShape needle = convexShapeOf(std::vector<Vec3>{{0, 0, 0}, {0.25, 0.5, 0.75}, {1, 2, 3}, {0.5, 1, 1.5}});
    EXPECT_EQ(needle.dimension, ConvexShape::Dimension::Segment);
    EXPECT_EQ(needle.corners().size(), 2u);
    const ConvexShape point = convexShapeOf(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}});
    EXPECT_EQ(point.dimension, ConvexShape::Dimension::Point);
    const ConvexShape solid = convexShapeOf(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    EXPECT_EQ(solid.dimension, ConvexShape::Dimension::Solid);
}

TEST(Contact, ASquareOnACubeTouchesOverItsArea) {
    const ConvexShape cube = box();
    const ConvexShape square = convexShapeOf(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    const Contact c = contact(cube, {}, square, at({0.5, 0.5, 1}));
    EXPECT_EQ(c.state, Contact::State::Touching);
    ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Polygon);
    EXPECT_NEAR(polygonArea(c.manifold.points), 0.25, kManifoldSlack);
    const Contact above = contact(cube, {}, square, at({0.5, 0.5, 1.25}));
    EXPECT_EQ(above.state, Contact::State::Apart);
    EXPECT_NEAR(above.distance, 0.25, 1e-15);
    // Pushed 0.1 into the cube, the square overlaps it by 0.1 along z.
    const Contact into = contact(cube, {}, square, at({0.5, 0.5, 0.9}));
    EXPECT_EQ(into.state, Contact::State::Overlapping);
    EXPECT_NEAR(into.depth, 0.1, 1e-15);
}

TEST(Contact, NeedlesAndPoints) {
    const ConvexShape cube = box();
    const ConvexShape needle = convexShapeOf(std::vector<Vec3>{{0, 0, 0}, {0, 0, 1}});
    // Through the cube's middle: overlapping, the depth the least way out (0.5 sideways).
    const Contact through = contact(cube, {}, needle, at({0.5, 0.5, 0.25}));
    EXPECT_EQ(through.state, Contact::State::Overlapping);
    EXPECT_NEAR(through.depth, 0.5, 1e-15);
    // Standing beside the cube: apart by 0.5, touching along a segment when moved in.
    const Contact beside = contact(cube, {}, needle, at({1.5, 0.5, 0}));
    EXPECT_EQ(beside.state, Contact::State::Apart);
    EXPECT_NEAR(beside.distance, 0.5, 1e-15);
    ASSERT_EQ(beside.manifold.kind, ContactManifold::Kind::Segment);
    const Contact on = contact(cube, {}, needle, at({1, 0.5, 0}));
    EXPECT_EQ(on.state, Contact::State::Touching);
    ASSERT_EQ(on.manifold.kind, ContactManifold::Kind::Segment);
    EXPECT_NEAR(length(on.manifold.points[1] - on.manifold.points[0]), 1.0, kManifoldSlack);
    // Two needles crossing at right angles, 0.3 apart, then meeting.
    const ConvexShape across = convexShapeOf(std::vector<Vec3>{{-1, 0, 0}, {1, 0, 0}});
    const Contact apart = contact(needle, at({0, 0, -0.5}), across, at({0, 0.3, 0}));
    EXPECT_EQ(apart.state, Contact::State::Apart);
    EXPECT_NEAR(apart.distance, 0.3, 1e-15);
    EXPECT_EQ(contact(needle, at({0, 0, -0.5}), across, {}).state, Contact::State::Touching);
    // Parallel needles side by side: apart by their gap, a segment between them.
    const Contact parallel = contact(needle, {}, needle, at({0.2, 0, 0.5}));
    EXPECT_EQ(parallel.state, Contact::State::Apart);
    EXPECT_NEAR(parallel.distance, 0.2, 1e-15);
    EXPECT_EQ(parallel.manifold.kind, ContactManifold::Kind::Segment);
    // A point inside the cube is overlapping by its distance to the nearest face.
    const ConvexShape point = convexShapeOf(std::vector<Vec3>{{0, 0, 0}});
    const Contact inside = contact(cube, {}, point, at({0.5, 0.8, 0.6}));
    EXPECT_EQ(inside.state, Contact::State::Overlapping);
    EXPECT_NEAR(inside.depth, 0.2, 1e-15);
    EXPECT_NEAR(inside.normal.y, 1.0, 1e-15);
    // Two points: apart by their distance, touching where they meet.
    EXPECT_NEAR(contact(point, {}, point, at({3, 4, 0})).distance, 5.0, 1e-15);
    EXPECT_EQ(contact(point, at({1, 1, 1}), point, at({1, 1, 1})).state, Contact::State::Touching);
}

ConvexShape randomDegenerate(std::mt19937_64& rng, int kind) {
    std::normal_distribution<double> normal;
    std::vector<Vec3> p;
    if (kind == 0) {  // a flat polygon in a random plane
        const Vec3 u = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        const Vec3 v = normalized(cross(u, Vec3{normal(rng), normal(rng), normal(rng)}));
        for (int i = 0; i < 12; ++i) p.push_back(u * normal(rng) + v * normal(rng));
    } else {  // a segment
        p = {Vec3{normal(rng), normal(rng), normal(rng)}, Vec3{normal(rng), normal(rng), normal(rng)}};
    }
    return convexShapeOf(p);
}

TEST(Contact, RandomFlatAndNeedlePairsAgreeWithBruteForce) {
    const uint64_t seed = 31;
    std::mt19937_64 rng(seed);
    int apart = 0, overlapping = 0;
    for (int k = 0; k < 3000; ++k) {
        const ConvexShape a = randomHull(rng);
        const ConvexShape b = randomDegenerate(rng, k % 2);
        const AffineMap pa = randomPose(rng, 1.5), pb = randomPose(rng, 1.5);
        const Brute ba = bruteOf(a, pa), bb = bruteOf(b, pb);
        const bool brute_overlap = bruteOverlap(ba, bb);
        const double brute = brute_overlap ? 0.0 : bruteDistance(ba, bb);
        if (!brute_overlap && brute < 1e-6) continue;
        const Contact c = contact(a, pa, b, pb);
        ASSERT_EQ(c.state == Contact::State::Apart, !brute_overlap) << "seed " << seed << " pair " << k;
        if (brute_overlap) {
            ++overlapping;
            continue;
        }
        ++apart;
        ASSERT_NEAR(c.distance, brute, 1e-9 * std::max(a.diagonal, b.diagonal)) << "seed " << seed << " pair " << k;
    }
    EXPECT_GT(apart, 500);
    EXPECT_GT(overlapping, 500);
}

// A cube whose top is two coplanar triangles with one plane (what a hull
// keeps of faces coplanar to rounding): the edge between them has an arc of
// no length, which gives no axis of its own. Against random hulls at random
// poses it answers as the cube does: the same state, distance and depth.
TEST(Contact, AFaceSplitInTwoAnswersAsTheWholeFace) {
    const ConvexShape cube = box();
    ConvexPolyhedron split = cube.polyhedron;
    PolygonMesh faces;
    faces.positions = split.boundary.positions;
    std::vector<Plane> planes;
    size_t top = SIZE_MAX;
    for (size_t f = 0; f < split.boundary.faceCount(); ++f) {
        const std::span<const uint32_t> face = split.boundary.face(f);
        if (split.planes[f].n.z > 0.5) {
            ASSERT_EQ(face.size(), 4u);
            top = f;
            faces.addFace(std::vector<uint32_t>{face[0], face[1], face[2]});
            faces.addFace(std::vector<uint32_t>{face[0], face[2], face[3]});
            planes.push_back(split.planes[f]);
            planes.push_back(split.planes[f]);
            continue;
        }
        faces.addFace(face);
        planes.push_back(split.planes[f]);
    }
    ASSERT_NE(top, SIZE_MAX);
    split.boundary = faces;
    split.planes = planes;
    const ConvexShape halves = makeConvexShape(split);
    std::mt19937_64 rng(5);
    const PosedShape at_rest = posed(halves, randomPose(rng, 1.0));
    EXPECT_EQ(std::count_if(at_rest.circles.begin(), at_rest.circles.end(), [](const ArcCircle& a) { return a.point; }), 1);
    EXPECT_FALSE(at_rest.degenerate_arcs);
    int overlapping = 0;
    for (int k = 0; k < 2000; ++k) {
        const ConvexShape other = randomHull(rng);
        const AffineMap pa = randomPose(rng, 1.0), pb = randomPose(rng, 1.0);
        const Contact whole = contact(cube, pa, other, pb), parts = contact(halves, pa, other, pb);
        ASSERT_EQ(parts.state, whole.state) << "pair " << k;
        EXPECT_EQ(parts.distance, whole.distance) << "pair " << k;
        EXPECT_EQ(parts.depth, whole.depth) << "pair " << k;
        overlapping += whole.state == Contact::State::Overlapping ? 1 : 0;
    }
    EXPECT_GT(overlapping, 500);
}

TEST(Contact, AnOpenPolyhedronIsNotAShape) {
    ConvexPolyhedron c = convexHull(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}).polyhedron;
    PolygonMesh open;
    open.positions = c.boundary.positions;
    for (size_t f = 1; f < c.boundary.faceCount(); ++f) open.addFace(c.boundary.face(f));
    c.boundary = open;
    c.planes.erase(c.planes.begin());
    EXPECT_THROW(makeConvexShape(c), Error);
}

TEST(Contact, AMirroringPoseIsRefused) {
    const ConvexShape a = box();
    AffineMap mirror;
    mirror.linear[0][0] = -1;
    EXPECT_THROW(contact(a, mirror, a, at({3, 0, 0})), Error);
}

}  // namespace
}  // namespace solidkit
