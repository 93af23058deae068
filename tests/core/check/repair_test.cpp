// check --fix's repairs on meshes whose repair is known: what is welded,
// dropped, flipped and reversed, and what is left alone.
#include "core/check/repair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/check/solid_check.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

using namespace shapes;

SolidCheck check(const Mesh& m) { return checkSolid(m, {1e-9, 10}); }

TEST(Repair, CleanMeshesComeBackTheSame) {
    const Mesh m = uvSphere(1, 16, 8);
    const RepairResult r = repairMesh(m, 1e-9);
    EXPECT_EQ(r.mesh.positions, m.positions);
    EXPECT_EQ(r.mesh.triangles, m.triangles);
    EXPECT_EQ(r.report.triangles_flipped, 0u);
    EXPECT_EQ(r.report.vertices_welded, 0u);
}

TEST(Repair, FlipsTheSmallerClassAndTurnsClosedPiecesOutward) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    std::swap(m.triangles[2][1], m.triangles[2][2]);
    std::swap(m.triangles[7][1], m.triangles[7][2]);
    RepairResult r = repairMesh(m, 1e-9);
    EXPECT_EQ(r.report.triangles_flipped, 2u);
    EXPECT_EQ(r.report.components_reversed, 0u);
    EXPECT_TRUE(check(r.mesh).solid());

    // Ten of twelve flipped: the two left become the flipped class, and the
    // now consistent cube faces inward, so it is reversed: net, ten flipped.
    Mesh most = box({0, 0, 0}, {1, 1, 1});
    for (size_t t = 0; t < 10; ++t) std::swap(most.triangles[t][1], most.triangles[t][2]);
    r = repairMesh(most, 1e-9);
    EXPECT_EQ(r.report.components_reversed, 1u);
    EXPECT_EQ(r.report.triangles_flipped, 10u);
    EXPECT_TRUE(check(r.mesh).solid());
}

TEST(Repair, LeavesAMobiusBandAndHolesAlone) {
    // A Möbius band of 12 quads: no consistent orientation exists.
    Mesh band;
    const int n = 12;
    for (int i = 0; i < n; ++i) {
        const double u = 2 * std::numbers::pi * i / n;
        for (double v : {-0.3, 0.3}) {
            const double w = v * std::cos(u / 2);
            band.positions.push_back({(1 + w) * std::cos(u), (1 + w) * std::sin(u), v * std::sin(u / 2)});
        }
    }
    for (int i = 0; i < n; ++i) {
        const auto a = static_cast<uint32_t>(2 * i), b = a + 1;
        // The last quad joins the first edge the other way round (the twist).
        const uint32_t c = i + 1 < n ? a + 2 : 1, d = i + 1 < n ? a + 3 : 0;
        band.triangles.push_back({a, c, b});
        band.triangles.push_back({b, c, d});
    }
    const RepairResult r = repairMesh(band, 1e-9);
    EXPECT_EQ(r.report.nonorientable_pieces, 1u);
    EXPECT_EQ(r.mesh.triangles, band.triangles);  // left as it was

    Mesh open = box({0, 0, 0}, {1, 1, 1});
    open.triangles.pop_back();
    const RepairResult h = repairMesh(open, 1e-9);
    EXPECT_EQ(h.mesh.triangles.size(), 11u);
    EXPECT_EQ(check(h.mesh).boundary_edges.count, 3u);  // the hole stays
}

TEST(Repair, WeldsAndDropsWhatTheChecksCallDegenerateOrDuplicate) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.positions.push_back({1e-13, 0, 0});         // 8: welded onto 0
    m.triangles[0][0] = 8;
    m.triangles.push_back(m.triangles[4]);       // a duplicate
    m.triangles.push_back({0, 1, 8});            // degenerate once welded
    const RepairResult r = repairMesh(m, 1e-9);
    EXPECT_EQ(r.report.vertices_welded, 1u);
    EXPECT_EQ(r.report.duplicates_dropped, 1u);
    EXPECT_EQ(r.report.degenerate_dropped, 1u);
    EXPECT_EQ(r.mesh.positions.size(), 8u);
    EXPECT_TRUE(check(r.mesh).solid());
}

}  // namespace
}  // namespace solidkit

namespace solidkit {
namespace {

// check and repair judge a triangle on the positions the weld gives its
// corners. Corner 3 is welded onto corner 0 (0.09 apart, tolerance 0.1):
// triangle (1, 2, 3) stands 0.15 above its base as written but only 0.06 on
// the welded position, so it is degenerate; triangle (1, 2, 5) stands 0.05 as
// written but 0.14 once corner 5 is welded onto 4, so it is not.
TEST(Repair, DegenerateOnTheWeldedPositionsForCheckAndRepairAlike) {
    Mesh m;
    m.positions = {{0.5, 0.06, 0}, {0, 0, 0}, {1, 0, 0}, {0.5, 0.15, 0},   // the first triangle's
                   {0.5, 0.14, 1}, {0.5, 0.05, 1}, {0, 0, 1}, {1, 0, 1}};  // the second's, one unit along z
    m.triangles = {{1, 2, 3}, {6, 7, 5}};
    const double tol = 0.1;
    const Weld weld = weldPositions(m.positions, tol);
    ASSERT_EQ(weld.representative[3], 0u);
    ASSERT_EQ(weld.representative[5], 4u);
    const SolidCheck c = checkSolid(m, {tol, 10, false});
    EXPECT_EQ(c.degenerate_triangles.count, 1u);
    ASSERT_EQ(c.degenerate_triangles.examples.size(), 1u);
    EXPECT_EQ(c.degenerate_triangles.examples[0], 0u);
    const RepairResult r = repairMesh(m, tol);
    EXPECT_EQ(r.report.degenerate_dropped, 1u);
    ASSERT_EQ(r.mesh.triangles.size(), 1u);
}

}  // namespace
}  // namespace solidkit
