// Convex hull: exact small cases with known answers, and seeded property tests
// over many kinds of clouds, checked with the exact predicate (every input point
// on or below every face), with topology (closed 2-manifold, Euler 2), and with
// an independent reference: Qhull's volume (libqhull_r, Debian libqhull-dev).
#include "core/convex/hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "core/base/error.h"
#include "core/exact/predicates.h"

extern "C" {
#include <libqhull_r/libqhull_r.h>
#include <libqhull_r/geom_r.h>
}

namespace solidkit {
namespace {

std::string show(Vec3 p) {
    std::ostringstream s;
    s.precision(17);
    s << '(' << p.x << ' ' << p.y << ' ' << p.z << ')';
    return s.str();
}

// Exact containment (every input point on or below every fan triangle of every
// face; a face's corners are exactly coplanar, so this is exact for the
// polygon), convex corners (every corner below every plane within tolerance), a
// closed 2-manifold made of faces that share each edge once in each direction,
// Euler characteristic 2, and positive volume.
void expectValidHull(std::span<const Vec3> points, const ConvexHull& h, double tol, const std::string& what) {
    const ConvexPolyhedron& c = h.polyhedron;
    const PolygonMesh& m = c.boundary;
    ASSERT_GE(m.positions.size(), 4u) << what;
    ASSERT_EQ(c.planes.size(), m.faceCount()) << what;
    ASSERT_EQ(h.source.size(), m.positions.size()) << what;
    for (size_t v = 0; v < h.source.size(); ++v) {
        ASSERT_EQ(points[h.source[v]], m.positions[v]) << what;
        if (v > 0) {
            ASSERT_LT(h.source[v - 1], h.source[v]) << what;
        }
    }
    for (const Triangle& t : triangulateFaces(m))
        for (size_t i = 0; i < points.size(); ++i)
            ASSERT_LE(orient3d(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], points[i]), 0)
                << what << ": point " << i << ' ' << show(points[i]) << " is outside";
    for (const Vec3& v : m.positions) ASSERT_LE(maxPlaneDistance(c, v), tol) << what;
    for (const Vec3& p : points) ASSERT_LE(maxPlaneDistance(c, p), tol) << what;
    std::map<std::pair<uint32_t, uint32_t>, int> half_edges;
    for (size_t f = 0; f < m.faceCount(); ++f) {
        const auto face = m.face(f);
        ASSERT_GE(face.size(), 3u) << what;
        for (size_t i = 0; i < face.size(); ++i) ++half_edges[{face[i], face[(i + 1) % face.size()]}];
    }
    for (const auto& [e, count] : half_edges) {
        ASSERT_EQ(count, 1) << what << ": half-edge repeated";
        ASSERT_TRUE(half_edges.count({e.second, e.first})) << what << ": open edge";
    }
    const long euler = static_cast<long>(m.positions.size()) - static_cast<long>(half_edges.size() / 2) +
                       static_cast<long>(m.faceCount());
    EXPECT_EQ(euler, 2) << what;
    EXPECT_GT(volume(c), 0.0) << what;
}

double toleranceOf(std::span<const Vec3> p) {
    Aabb box;
    for (const Vec3& v : p) box.grow(v);
    return 1e-9 * box.diagonal();
}

ConvexHull hullOf(const std::vector<Vec3>& p, const std::string& what) {
    ConvexHull h = convexHull(p);
    expectValidHull(p, h, toleranceOf(p), what);
    return h;
}

// The faces as sets of positions: what "the same hull" means across orders.
std::set<std::vector<std::array<double, 3>>> faceSet(const ConvexPolyhedron& c) {
    std::set<std::vector<std::array<double, 3>>> s;
    for (size_t f = 0; f < c.boundary.faceCount(); ++f) {
        std::vector<std::array<double, 3>> face;
        for (uint32_t v : c.boundary.face(f)) face.push_back({c.vertices()[v].x, c.vertices()[v].y, c.vertices()[v].z});
        s.insert(face);  // faces start at their smallest corner: a canonical rotation
    }
    return s;
}

// The fan triangles as position triples: faces fan from their smallest corner, so
// the triangulation is a function of the geometry.
std::set<std::array<std::array<double, 3>, 3>> triangleSet(const ConvexPolyhedron& c) {
    std::set<std::array<std::array<double, 3>, 3>> s;
    for (const Triangle& t : triangulateFaces(c.boundary)) {
        std::array<std::array<double, 3>, 3> tri;
        for (int k = 0; k < 3; ++k) tri[k] = {c.vertices()[t[k]].x, c.vertices()[t[k]].y, c.vertices()[t[k]].z};
        s.insert(tri);
    }
    return s;
}

TEST(Hull, Tetrahedron) {
    const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const ConvexHull h = hullOf(p, "tetrahedron");
    EXPECT_EQ(h.polyhedron.faceCount(), 4u);
    EXPECT_EQ(h.source, (std::vector<uint32_t>{0, 1, 2, 3}));
    EXPECT_NEAR(volume(h.polyhedron), 1.0 / 6, 1e-15);
    EXPECT_NEAR(area(h.polyhedron), 1.5 + std::sqrt(3.0) / 2, 1e-15);
}

// A cube's 8 corners plus points on its faces, edges and inside, and duplicates:
// only the corners are hull vertices, the faces are its 6 squares, the volume 1.
TEST(Hull, CubeWithPointsOnFacesAndEdges) {
    std::vector<Vec3> p;
    p.push_back({0.5, 0.5, 0});    // face centres first: the construction may take them as corners
    p.push_back({0.5, 0.5, 1});
    p.push_back({0, 0.25, 0.75});
    p.push_back({0.5, 0, 0});      // edge midpoints
    p.push_back({1, 1, 0.3});
    p.push_back({0.5, 0.5, 0.5});  // inside
    for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    p.push_back({1, 1, 1});        // duplicates of corners
    p.push_back({0, 0, 0});
    const ConvexHull h = hullOf(p, "cube");
    ASSERT_EQ(h.polyhedron.vertices().size(), 8u);
    for (uint32_t s : h.source) EXPECT_TRUE(s >= 6) << s;
    ASSERT_EQ(h.polyhedron.faceCount(), 6u);
    for (size_t f = 0; f < 6; ++f) EXPECT_EQ(h.polyhedron.boundary.face(f).size(), 4u);
    EXPECT_EQ(triangulateFaces(h.polyhedron.boundary).size(), 12u);
    EXPECT_EQ(volume(h.polyhedron), 1.0);
    EXPECT_EQ(area(h.polyhedron), 6.0);
    for (const Plane& pl : h.polyhedron.planes) {
        EXPECT_EQ(std::fabs(pl.n.x) + std::fabs(pl.n.y) + std::fabs(pl.n.z), 1.0);  // axis-aligned
        EXPECT_TRUE(pl.d == 0 || pl.d == -1) << pl.d;
    }
}

// Points in the middle of each face and edge of a cube, added first, become
// corners of the triangulation; the merge must remove every one of them.
TEST(Hull, FacePointsTakenEarlyAreRemovedByTheMerge) {
    std::vector<Vec3> p;
    for (int i = 0; i < 27; ++i) p.push_back({double(i % 3), double((i / 3) % 3), double(i / 9)});
    std::reverse(p.begin(), p.end());
    const ConvexHull h = hullOf(p, "3x3x3 lattice");
    EXPECT_EQ(h.polyhedron.vertices().size(), 8u);
    EXPECT_EQ(h.polyhedron.faceCount(), 6u);
    EXPECT_EQ(volume(h.polyhedron), 8.0);
}

TEST(Hull, DegenerateInputsSayWhich) {
    auto message = [](const std::vector<Vec3>& p) {
        try {
            convexHull(p);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), Errc::Geometry);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("at least four"), std::string::npos);
    EXPECT_NE(message({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).find("coincident"), std::string::npos);
    EXPECT_NE(message({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-3, -3, -3}, {0.5, 0.5, 0.5}}).find("collinear"), std::string::npos);
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.3, 0.7, 0}}).find("coplanar"), std::string::npos);
    // Within the tolerance (1e-9 of the diagonal) is as flat as exactly flat.
    // The tolerance follows the cloud's size: a tetrahedron 1e-12 across is a hull.
    EXPECT_EQ(message({{0, 0, 0}, {1e-12, 0, 0}, {0, 1e-12, 0}, {0, 0, 1e-12}}), "no error");
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {2, 1e-12, 0}, {3, 0, 1e-12}}).find("collinear"), std::string::npos);
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-11}}).find("coplanar"), std::string::npos);
    EXPECT_EQ(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-6}}), "no error");
    std::vector<Vec3> nan{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}};
    EXPECT_NE(message(nan).find("not finite"), std::string::npos);
}

// The starting simplex, by hand: the lowest point (2), the farthest from it
// (3, 4 away), the farthest from their line (5 and 7 are both 3 away: the
// lower index), the farthest off their plane y = 0 (4; 0 and 1 lie on it).
TEST(Hull, SeedIsTheExtremeTetrahedron) {
    const std::vector<Vec3> p = {{1, 0, 0}, {0, 0, 1}, {0, 0, 0}, {4, 0, 0}, {1, 2, 0}, {1, 0, 3}, {2, 0, 0}, {1, 0, -3}};
    EXPECT_EQ(hullSeed(p), (std::array<uint32_t, 4>{2, 3, 5, 4}));
    // Flat inputs are refused as triangulatedHull refuses them.
    EXPECT_THROW(hullSeed(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), Error);
    EXPECT_THROW(hullSeed(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), Error);
}

// Slide 29: a fifth point almost on a face of the tetrahedron. Above by a hair it
// becomes a corner; on the plane exactly it does not; below it is inside.
TEST(Hull, FifthPointAlmostOnAFace) {
    for (const double dz : {0x1p-40, 0.0, -0x1p-40}) {
        const std::vector<Vec3> p{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -4}, {1, 1, dz}};
        const ConvexHull h = hullOf(p, "dz " + std::to_string(dz));
        EXPECT_EQ(std::count(h.source.begin(), h.source.end(), 4u), dz > 0 ? 1 : 0) << dz;
        EXPECT_EQ(h.polyhedron.faceCount(), dz > 0 ? 6u : 4u) << dz;
    }
}

std::vector<Vec3> permuted(const std::vector<Vec3>& p, std::mt19937& rng) {
    std::vector<Vec3> q = p;
    std::shuffle(q.begin(), q.end(), rng);
    return q;
}

// The same point set in another order gives the same corners and faces; the
// lattice has many exactly coplanar points, so its triangles are not unique but
// its faces are.
TEST(Hull, ShuffledCloudGivesTheSameHull) {
    std::mt19937 rng(21);
    std::normal_distribution<double> g;
    std::vector<std::vector<Vec3>> clouds(3);
    for (int i = 0; i < 500; ++i) clouds[0].push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
    for (int i = 0; i < 216; ++i) clouds[1].push_back({double(i % 6), double((i / 6) % 6), double(i / 36)});
    for (int i = 0; i < 300; ++i) clouds[2].push_back({std::round(g(rng) * 4), std::round(g(rng) * 4), std::round(g(rng) * 4)});
    for (const std::vector<Vec3>& p : clouds) {
        const ConvexHull a = convexHull(p);
        for (int round = 0; round < 5; ++round) {
            const ConvexHull b = convexHull(permuted(p, rng));
            EXPECT_EQ(faceSet(a.polyhedron), faceSet(b.polyhedron));
            EXPECT_EQ(triangleSet(a.polyhedron), triangleSet(b.polyhedron));
            EXPECT_EQ(volume(a.polyhedron), volume(b.polyhedron));
        }
    }
}

// On several threads the large conflict lists are handed out in ranges, one
// per thread (HullOptions::threads): the same hull, to the order of its
// corners and faces, on 1, 2 and 3 threads, for clouds large enough that the
// seed's and the first cones' lists take that path (a ball, a sphere's
// surface, a grid with its coplanar faces).
TEST(Hull, TheSameHullOnAnyThreadCount) {
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::vector<Vec3>> clouds(3);
    while (clouds[0].size() < 150000) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        if (dot(p, p) <= 1) clouds[0].push_back(p);
    }
    for (int i = 0; i < 60000; ++i) clouds[1].push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
    for (int i = 0; i < 64000; ++i) clouds[2].push_back({double(i % 40), double((i / 40) % 40), double(i / 1600)});
    for (const std::vector<Vec3>& p : clouds) {
        const ConvexHull one = convexHull(p, HullOptions{kDefaultRelTol, 1});
        for (int threads : {2, 3}) {
            const ConvexHull many = convexHull(p, HullOptions{kDefaultRelTol, threads});
            EXPECT_EQ(many.source, one.source) << threads;
            EXPECT_EQ(many.polyhedron.boundary.corners, one.polyhedron.boundary.corners) << threads;
            EXPECT_EQ(many.polyhedron.boundary.face_offsets, one.polyhedron.boundary.face_offsets) << threads;
        }
    }
}

// A translation that keeps every coordinate exact (a dyadic grid moved by a
// power-of-two multiple) changes no decision: same faces, moved.
TEST(Hull, ExactTranslationKeepsTheCombinatorics) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> u(-1024, 1024);
    std::vector<Vec3> p;
    for (int i = 0; i < 400; ++i) p.push_back({u(rng) * 0x1p-10, u(rng) * 0x1p-10, u(rng) * 0x1p-10});
    for (const double offset : {0x1p20, -0x1p30, 3.0 * 0x1p12}) {
        std::vector<Vec3> q = p;
        for (Vec3& v : q) v += Vec3{offset, -offset, offset};
        const ConvexHull a = convexHull(p), b = convexHull(q);
        EXPECT_EQ(a.source, b.source) << offset;
        ASSERT_EQ(a.polyhedron.boundary.corners, b.polyhedron.boundary.corners) << offset;
        EXPECT_EQ(a.polyhedron.boundary.face_offsets, b.polyhedron.boundary.face_offsets) << offset;
    }
}

// ---- seeded clouds against Qhull ----------------------------------------------

enum class Kind { Ball, Sphere, Lattice, NearCoplanar, Duplicates, Slab, kCount };

const char* kindName(Kind k) {
    static const char* names[] = {"ball", "sphere", "lattice", "near-coplanar", "duplicates", "slab"};
    return names[static_cast<int>(k)];
}

// A cloud of `kind` about the origin, about 1 across (the caller scales and moves it).
std::vector<Vec3> makeCloud(Kind kind, std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1, 1);
    const int n = 8 + static_cast<int>(rng() % 90);
    std::vector<Vec3> p;
    auto ball = [&] {
        for (;;) {
            const Vec3 v{u(rng), u(rng), u(rng)};
            if (lengthSquared(v) <= 1) return v;
        }
    };
    switch (kind) {
        case Kind::Ball:
            for (int i = 0; i < n; ++i) p.push_back(ball());
            break;
        case Kind::Sphere:  // on the unit sphere up to rounding: every point extreme, many near-coplanar quadruples
            for (int i = 0; i < n; ++i) p.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}));
            break;
        case Kind::Lattice: {  // integer grid: exactly coplanar and collinear points everywhere
            const int k = 2 + static_cast<int>(rng() % 4);
            for (int i = 0; i < n; ++i)
                p.push_back({double(rng() % (k + 1)), double(rng() % (k + 1)), double(rng() % (k + 1))});
            p.push_back({0, 0, 0}), p.push_back({double(k), 0, 0}), p.push_back({0, double(k), 0}), p.push_back({0, 0, double(k)});
            break;
        }
        case Kind::NearCoplanar: {  // points on the faces of a box, each moved off its face by up to 1e-12
            for (int i = 0; i < n; ++i) {
                Vec3 v{u(rng), u(rng), u(rng)};
                const int axis = static_cast<int>(rng() % 3);
                v[axis] = (rng() % 2 ? 1 : -1) * (1 + 1e-12 * u(rng));
                p.push_back(v);
            }
            break;
        }
        case Kind::Duplicates:  // a few points, each repeated many times
            for (int i = 0; i < 6; ++i) {
                const Vec3 v = ball();
                for (int r = 0; r < 1 + static_cast<int>(rng() % 8); ++r) p.push_back(v);
            }
            p.push_back({1, 1, 1}), p.push_back({-1, 1, -1}), p.push_back({1, -1, -1}), p.push_back({-1, -1, 1});
            break;
        default:  // a thin slab, 1e-6 thick: valid 3D input that stresses near-flat faces
            for (int i = 0; i < n; ++i) p.push_back({u(rng), u(rng), 1e-6 * u(rng)});
            break;
    }
    return p;
}

// Qhull's volume of `p`, from libqhull_r in this process (Debian
// libqhull-dev): the hull `qconvex FS` prints the volume of, without a process
// and a file per cloud. NaN when Qhull reports an error.
double qhullVolume(const std::vector<Vec3>& p) {
    std::vector<coordT> coords;
    coords.reserve(3 * p.size());
    for (const Vec3& v : p) coords.insert(coords.end(), {v.x, v.y, v.z});
    qhT state;
    qhT* qh = &state;
    qh_zero(qh, stderr);
    char command[] = "qhull";
    double vol = std::nan("");
    if (qh_new_qhull(qh, 3, static_cast<int>(p.size()), coords.data(), False, command, nullptr, stderr) == 0) {
        qh_getarea(qh, qh->facet_list);
        vol = qh->totvol;
    }
    qh_freeqhull(qh, !qh_ALL);
    int still_long = 0, total_long = 0;
    qh_memfreeshort(qh, &still_long, &total_long);
    return vol;
}

// At least 10,000 seeded clouds of six kinds, scaled from 1e-6 to 1e6 and moved
// up to 1e6 away: a valid hull every time, with Qhull's volume to 1e-9. Qhull's
// tolerances grow with the largest coordinate, so it is given the same cloud
// before the offset (the offset is added exactly: a power of two, with scales
// that keep the coordinates representable, checked below), whose volume is the
// same real number.
TEST(Hull, TenThousandCloudsAgreeWithQhull) {
    constexpr unsigned kSeed = 20261212;
    std::mt19937_64 rng(kSeed);
    const double scales[] = {1e-6, 1e-3, 1, 1e3, 1e6};
    const double offsets[] = {0, 1, 0x1p10, 0x1p20};
    int compared = 0, kinds[static_cast<int>(Kind::kCount)] = {};
    for (int trial = 0; trial < 10200; ++trial) {
        const Kind kind = static_cast<Kind>(trial % static_cast<int>(Kind::kCount));
        const double s = scales[rng() % 5];
        const double o = offsets[rng() % 4] * s;
        std::vector<Vec3> p = makeCloud(kind, rng);
        for (Vec3& v : p) v = v * s + Vec3{o, -o, o};
        // Qhull's input: p - offset where that subtraction is exact for every
        // coordinate (the same point set, translated), else p itself.
        std::vector<Vec3> centred = p;
        bool exact = true;
        for (size_t i = 0; i < p.size() && exact; ++i)
            for (int k = 0; k < 3 && exact; ++k) {
                const double off = k == 1 ? -o : o, diff = p[i][k] - off;
                exact = diff + off == p[i][k] && p[i][k] - diff == off;  // no rounding either way (Sterbenz range)
                centred[i][k] = diff;
            }
        if (!exact) centred = p;
        const std::string what = std::string("seed ") + std::to_string(kSeed) + " trial " + std::to_string(trial) + " (" +
                                 kindName(kind) + ", scale " + std::to_string(s) + ", offset " + std::to_string(o) + ")";
        Aabb box;
        for (const Vec3& v : p) box.grow(v);
        ConvexHull h;
        try {
            h = convexHull(p);
        } catch (const Error& e) {
            ADD_FAILURE() << what << ": " << e.what();
            continue;
        }
        expectValidHull(p, h, 1e-9 * box.diagonal(), what);
        if (HasFatalFailure()) return;
        const double reference = qhullVolume(centred);
        ASSERT_TRUE(std::isfinite(reference)) << what << ": Qhull failed";
        EXPECT_NEAR(volume(h.polyhedron), reference, 1e-9 * reference) << what;
        ++compared, ++kinds[static_cast<int>(kind)];
    }
    EXPECT_GE(compared, 10000);
    for (int k : kinds) EXPECT_GT(k, 1000);
}

}  // namespace
}  // namespace solidkit
