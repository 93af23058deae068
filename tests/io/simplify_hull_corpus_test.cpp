// Budgeted hulls of real meshes (data/ and ../shared/corpus): at 8, 16, 32
// and 64 vertices the budget holds, inner corners are input points and inner
// volume grows with the budget, outer results shrink with the budget, and the
// PhysX GPU limits hold together. Outer results are judged on what a user
// receives: the file written and read back passes the solid check (what
// `check --require solid` runs, and no degenerate triangles), and the exact
// hull of its corners contains every input point (orient3d, not the planes
// the result was built from).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "core/spatial/distance.h"
#include "core/exact/predicates.h"
#include "core/convex/simplify_hull.h"
#include "core/check/solid_check.h"
#include "core/base/tolerance.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;

class SimplifyHullOnMeshes : public ::testing::TestWithParam<std::string> {};

// Input points strictly above a face of the hull c, decided exactly; the
// first one found is described in `first`.
size_t pointsOutsideExactly(const ConvexPolyhedron& c, std::span<const Vec3> points, std::string& first) {
    size_t outside = 0;
    for (size_t i = 0; i < points.size(); ++i)
        for (size_t f = 0; f < c.faceCount(); ++f) {
            const std::span<const uint32_t> face = c.boundary.face(f);
            if (orient3d(c.vertices()[face[0]], c.vertices()[face[1]], c.vertices()[face[2]], points[i]) > 0) {
                if (outside++ == 0) first = "point " + std::to_string(i) + " is " + std::to_string(c.planes[f].signedDistance(points[i])) + " above face " + std::to_string(f);
                break;
            }
        }
    return outside;
}

// The outer hull as the command writes it (its faces fanned into triangles,
// OBJ), read back from disk.
Mesh writtenAndReadBack(const ConvexPolyhedron& c, const fs::path& path) {
    Mesh m;
    m.positions = c.vertices();
    m.triangles = triangulateFaces(c.boundary);
    io::writeMesh(m, path.string());
    return io::readMesh(path.string()).mesh;
}

TEST_P(SimplifyHullOnMeshes, WrittenOuterHullIsASolidContainingEveryPoint) {
    const fs::path path = GetParam() == "spot.obj" ? fs::path(SOLIDKIT_SOURCE_DIR) / "data" / "spot.obj" : test::corpusDir() / GetParam();
    ASSERT_TRUE(fs::exists(path)) << path << " is missing (the corpus is part of the repository)";
    const Mesh mesh = io::readMesh(path.string()).mesh;
    const ConvexHull full = convexHull(mesh.positions);
    const fs::path dir = test::makeTempDir();
    for (size_t n : {8, 16, 32, 64}) {
        const SimplifiedHull outer = simplifyHull(full, SimplifyMode::Outer, HullBudget{n, 0, 0, 0});
        const Mesh back = writtenAndReadBack(outer.polyhedron, dir / ("outer" + std::to_string(n) + ".obj"));
        ASSERT_EQ(back.positions.size(), outer.polyhedron.vertices().size()) << n;
        SolidCheckOptions options;
        options.weld_tolerance = absoluteTolerance(bounds(back));
        const SolidCheck check = checkSolid(back, options);
        EXPECT_TRUE(check.solid()) << n << " vertices: closed " << check.closed() << ", manifold " << check.manifold() << ", oriented "
                                   << check.oriented() << ", outward " << check.outward() << ", self-intersections "
                                   << check.self_intersections.count;
        EXPECT_EQ(check.degenerate_triangles.count, 0u) << n << " vertices";
        EXPECT_EQ(check.welded_vertices, 0u) << n << " vertices: corners within the weld tolerance of another";
        // Containment against the exact hull of the corners as read back.
        const ConvexHull written = convexHull(back.positions);
        std::string first;
        EXPECT_EQ(pointsOutsideExactly(written.polyhedron, mesh.positions, first), 0u) << n << " vertices: " << first;
    }
    fs::remove_all(dir);
}

TEST_P(SimplifyHullOnMeshes, BudgetsHold) {
    const fs::path path = GetParam() == "spot.obj" ? fs::path(SOLIDKIT_SOURCE_DIR) / "data" / "spot.obj" : test::corpusDir() / GetParam();
    ASSERT_TRUE(fs::exists(path)) << path << " is missing (the corpus is part of the repository)";
    const Mesh mesh = io::readMesh(path.string()).mesh;
    const ConvexHull full = convexHull(mesh.positions);
    std::set<std::tuple<double, double, double>> inputs;
    for (const Vec3& p : mesh.positions) inputs.insert({p.x, p.y, p.z});
    double inner_volume = 0, outer_volume = INFINITY;
    for (size_t n : {8, 16, 32, 64}) {
        const HullBudget budget{n, 0, 0, 0};
        const SimplifiedHull inner = simplifyHull(full, SimplifyMode::Inner, budget);
        EXPECT_LE(inner.polyhedron.vertices().size(), n);
        // The reported error against the nearest of all the result's
        // triangles, for every full-hull corner outside it.
        {
            const std::vector<Triangle> tris = triangulateFaces(inner.polyhedron.boundary);
            const std::vector<Vec3>& rv = inner.polyhedron.vertices();
            double brute = 0;
            for (const Vec3& p : full.polyhedron.vertices()) {
                if (!(maxPlaneDistance(inner.polyhedron, p) > 0)) continue;
                double nearest = INFINITY;
                for (const Triangle& t : tris) nearest = std::min(nearest, pointTriangleDistanceSquared(p, rv[t[0]], rv[t[1]], rv[t[2]]));
                brute = std::max(brute, std::sqrt(nearest));
            }
            EXPECT_DOUBLE_EQ(hullDistances(inner.polyhedron, full.polyhedron).full_to_result, brute) << n;
        }
        if (full.polyhedron.vertices().size() > n) {
            EXPECT_EQ(inner.polyhedron.vertices().size(), n);
        }
        for (const Vec3& v : inner.polyhedron.vertices()) EXPECT_TRUE(inputs.count({v.x, v.y, v.z})) << n;
        EXPECT_GE(volume(inner.polyhedron), inner_volume * (1 - 1e-12));
        inner_volume = volume(inner.polyhedron);

        const SimplifiedHull outer = simplifyHull(full, SimplifyMode::Outer, budget);
        EXPECT_LE(outer.polyhedron.vertices().size(), n);
        EXPECT_LE(volume(outer.polyhedron), outer_volume * (1 + 1e-12));
        outer_volume = volume(outer.polyhedron);
        EXPECT_GE(outer_volume, volume(full.polyhedron) * (1 - 1e-12));
    }
    for (SimplifyMode mode : {SimplifyMode::Inner, SimplifyMode::Outer}) {
        const SimplifiedHull s = simplifyHull(full, mode, HullBudget{64, 64, 32, 0});
        EXPECT_LE(s.polyhedron.vertices().size(), 64u);
        EXPECT_LE(s.polyhedron.faceCount(), 64u);
        EXPECT_LE(maxFacesPerVertex(s.polyhedron), 32u);
    }
}

INSTANTIATE_TEST_SUITE_P(Meshes, SimplifyHullOnMeshes,
                         ::testing::Values("spot.obj", "armadillo.off", "bun_zipper.ply", "fandisk.off", "Fox.glb",
                                           "mengerSponge3.glb", "1002_tray_bottom.STL", "couplingdown.off",
                                           "featuretype.STL", "teapot.obj", "rabbit.obj", "CesiumMan.glb"),
                         test::paramName);

}  // namespace
}  // namespace solidkit
