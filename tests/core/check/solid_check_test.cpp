// The solid checks, one constructed defect at a time, with counts worked out by
// hand, and a mesh that has all of them at once.
#include "core/check/solid_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/shapes.h"

namespace solidkit {
namespace {

using namespace shapes;

SolidCheck check(const Mesh& m, double tol = 1e-9) { return checkSolid(m, {tol, 10}); }

// An n × m torus grid (radii 2 and 0.5), outward: genus 1.
Mesh torus(int n, int m) {
    Mesh t;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
            const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
            t.positions.push_back({(2 + 0.5 * std::cos(v)) * std::cos(u), (2 + 0.5 * std::cos(v)) * std::sin(u), 0.5 * std::sin(v)});
        }
    auto at = [&](int i, int j) { return static_cast<uint32_t>((i % n) * m + (j % m)); };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
            t.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            t.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return t;
}

void expectClean(const SolidCheck& c) {
    EXPECT_EQ(c.boundary_edges.count, 0u);
    EXPECT_EQ(c.holes, 0u);
    EXPECT_EQ(c.nonmanifold_edges.count, 0u);
    EXPECT_EQ(c.nonmanifold_vertices.count, 0u);
    EXPECT_EQ(c.misoriented_edges.count, 0u);
    EXPECT_EQ(c.degenerate_triangles.count, 0u);
    EXPECT_EQ(c.duplicate_triangles.count, 0u);
    EXPECT_EQ(c.inward_components.count, 0u);
}

TEST(SolidCheck, ClosedShapesAreClean) {
    for (const Mesh& m : {box({0, 0, 0}, {1, 2, 3}), uvSphere(1, 16, 8), regularTetrahedron(1)}) {
        const SolidCheck c = check(m);
        expectClean(c);
        EXPECT_TRUE(c.closed() && c.manifold() && c.oriented() && c.outward());
        ASSERT_EQ(c.components.size(), 1u);
        EXPECT_EQ(c.components[0].euler, 2);
        EXPECT_EQ(c.components[0].genus, 0);
        EXPECT_GT(c.components[0].volume, 0);
    }
    const SolidCheck t = check(torus(12, 8));
    expectClean(t);
    ASSERT_EQ(t.components.size(), 1u);
    EXPECT_EQ(t.components[0].euler, 0);
    EXPECT_EQ(t.components[0].genus, 1);
    EXPECT_EQ(t.components[0].vertices, 96u);
    EXPECT_EQ(t.components[0].edges, 288u);
}

TEST(SolidCheck, HolesAndTheirBoundary) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.triangles.erase(m.triangles.begin());  // one triangle: a triangular hole
    SolidCheck c = check(m);
    EXPECT_EQ(c.boundary_edges.count, 3u);
    EXPECT_EQ(c.holes, 1u);
    EXPECT_FALSE(c.closed());
    EXPECT_EQ(c.components[0].genus, -1);
    EXPECT_EQ(c.inward_components.count, 0u);  // open components are not judged
    // The edges of triangle {0, 2, 1}, lower vertex first, in order.
    EXPECT_EQ(c.boundary_edges.examples, (std::vector<EdgeRef>{{0, 1}, {0, 2}, {1, 2}}));

    m.triangles.erase(m.triangles.begin());  // the whole z = 0 face: a square hole
    c = check(m);
    EXPECT_EQ(c.boundary_edges.count, 4u);
    EXPECT_EQ(c.holes, 1u);
    m.triangles.erase(m.triangles.begin(), m.triangles.begin() + 2);  // and the opposite face: a tube
    c = check(m);
    EXPECT_EQ(c.boundary_edges.count, 8u);
    EXPECT_EQ(c.holes, 2u);
    EXPECT_EQ(c.components[0].euler, 0);  // a cylinder: 8 - 16 + 8
}

TEST(SolidCheck, FlippedTrianglesAndInsideOutComponents) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    std::swap(m.triangles[3][0], m.triangles[3][1]);
    SolidCheck c = check(m);
    EXPECT_EQ(c.misoriented_edges.count, 3u);
    EXPECT_FALSE(c.oriented());
    EXPECT_TRUE(c.closed());
    EXPECT_EQ(c.components[0].genus, -1);

    Mesh inside_out = box({0, 0, 0}, {1, 1, 1});
    for (Triangle& t : inside_out.triangles) std::swap(t[1], t[2]);
    c = check(inside_out);
    EXPECT_TRUE(c.oriented());
    EXPECT_EQ(c.inward_components.count, 1u);
    EXPECT_EQ(c.inward_components.examples, std::vector<uint32_t>{0});
    EXPECT_NEAR(c.components[0].volume, -1, 1e-15);
}

TEST(SolidCheck, BowTieVerticesAndFins) {
    // Two cubes touching at one corner: (1, 1, 1) is vertex 7 of the first and
    // vertex 8 of the second, welded onto 7.
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    append(m, box({1, 1, 1}, {2, 2, 2}));
    SolidCheck c = check(m);
    EXPECT_EQ(c.nonmanifold_vertices.count, 1u);
    EXPECT_EQ(c.nonmanifold_vertices.examples, std::vector<uint32_t>{7});
    EXPECT_EQ(c.nonmanifold_edges.count, 0u);
    EXPECT_TRUE(c.closed());
    EXPECT_FALSE(c.manifold());
    EXPECT_EQ(c.components.size(), 1u);  // joined through the vertex

    // A fin: one more triangle on the edge (0, 1) of a cube.
    Mesh fin = box({0, 0, 0}, {1, 1, 1});
    fin.positions.push_back({0.5, -1, 0.5});
    fin.triangles.push_back({0, 1, 8});
    c = check(fin);
    EXPECT_EQ(c.nonmanifold_edges.count, 1u);
    EXPECT_EQ(c.nonmanifold_edges.examples, (std::vector<EdgeRef>{{0, 1}}));
    EXPECT_EQ(c.boundary_edges.count, 2u);  // the fin's own free edges
    EXPECT_FALSE(c.closed());
}

TEST(SolidCheck, DegenerateAndDuplicateTriangles) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.positions.push_back({0.5, 0, 0});                   // 8: on the edge 0-1
    m.positions.push_back({1 + 1e-12, 1e-13, 0});         // 9: welded onto 1
    m.triangles.push_back({0, 1, 8});                     // 12: collinear
    m.triangles.push_back({0, 1, 9});                     // 13: two corners welded
    m.triangles.push_back(m.triangles[5]);                // 14: a copy of 5
    m.triangles.push_back({m.triangles[7][0], m.triangles[7][2], m.triangles[7][1]});  // 15: 7 reversed
    const SolidCheck c = check(m);
    EXPECT_EQ(c.degenerate_triangles.count, 2u);
    EXPECT_EQ(c.degenerate_triangles.examples, (std::vector<uint32_t>{12, 13}));
    EXPECT_EQ(c.duplicate_triangles.count, 2u);
    EXPECT_EQ(c.duplicate_triangles.examples, (std::vector<TrianglePair>{{14, 5}, {15, 7}}));
    EXPECT_EQ(c.welded_vertices, 1u);
}

TEST(SolidCheck, EdgesOnlyTheWeldCloses) {
    // The z = 1 face with its own four corners, 1e-12 off: closed at the
    // default tolerance; without it, 8 boundary edges (the face's and its
    // neighbours').
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    for (Triangle& t : m.triangles) {
        if (m.positions[t[0]].z == 1 && m.positions[t[1]].z == 1 && m.positions[t[2]].z == 1) {
            for (uint32_t& v : t) {
                m.positions.push_back(m.positions[v] + Vec3{1e-12, 0, 0});
                v = static_cast<uint32_t>(m.positions.size() - 1);
            }
        }
    }
    const SolidCheck c = check(m, 1e-9 * std::sqrt(3.0));
    EXPECT_TRUE(c.closed());
    EXPECT_EQ(c.edges_closed_by_weld, 8u);
    const SolidCheck strict = check(m, 0);
    EXPECT_EQ(strict.boundary_edges.count, 8u);
    EXPECT_EQ(strict.holes, 2u);  // the loose face's rim and the rim of the gap it leaves
    EXPECT_EQ(strict.components.size(), 2u);
    EXPECT_EQ(strict.edges_closed_by_weld, 0u);
}

TEST(SolidCheck, TJunctions) {
    // Triangle A's edge 0-1 is split on the other side by vertex 3 at its
    // middle, which A does not have.
    Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 0, 0}, {1, -1, 0}};
    m.triangles = {{0, 1, 2}, {0, 4, 3}, {3, 4, 1}};
    SolidCheck c = check(m);
    EXPECT_EQ(c.t_junctions.count, 1u);
    EXPECT_EQ(c.t_junctions.examples, (std::vector<TJunction>{{3, 0, 1}}));
    // Vertex 3 moved 1e-3 off the edge: a gap, not a T.
    m.positions[3].y = -1e-3;
    c = check(m);
    EXPECT_EQ(c.t_junctions.count, 0u);
    // Within the tolerance of the edge it still is one.
    m.positions[3].y = -1e-12;
    EXPECT_EQ(check(m, 1e-9).t_junctions.count, 1u);
    // Closed meshes have none.
    EXPECT_EQ(check(uvSphere(1, 12, 6)).t_junctions.count, 0u);
}

TEST(SolidCheck, EveryDefectAtOnce) {
    // Three components: a cube with a hole and a flipped triangle; an
    // inside-out cube; a cube with a bow-tie partner.
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    m.triangles.erase(m.triangles.begin());
    std::swap(m.triangles[5][0], m.triangles[5][1]);
    Mesh inside_out = box({5, 0, 0}, {6, 1, 1});
    for (Triangle& t : inside_out.triangles) std::swap(t[1], t[2]);
    append(m, inside_out);
    append(m, box({10, 0, 0}, {11, 1, 1}));
    append(m, box({11, 1, 1}, {12, 2, 2}));
    m.triangles.push_back(m.triangles.back());
    // A T-junction (as in TJunctions) and two interpenetrating cubes.
    Mesh t;
    t.positions = {{20, 0, 0}, {22, 0, 0}, {21, 1, 0}, {21, 0, 0}, {21, -1, 0}};
    t.triangles = {{0, 1, 2}, {0, 4, 3}, {3, 4, 1}};
    append(m, t);
    append(m, box({30, 0, 0}, {31, 1, 1}));
    append(m, box({30.5, 0.5, 0.5}, {31.5, 1.5, 1.5}));
    const SolidCheck c = check(m);
    EXPECT_EQ(c.components.size(), 6u);
    EXPECT_EQ(c.boundary_edges.count, 3u + 7u);  // the hole's 3; the T's outline (5) and both sides of its split edge (2)
    EXPECT_EQ(c.holes, 2u);
    EXPECT_EQ(c.t_junctions.count, 1u);
    EXPECT_GT(c.self_intersections.count, 0u);
    EXPECT_EQ(c.misoriented_edges.count, 6u);  // the flipped triangle's 3 and the duplicate's 3
    EXPECT_EQ(c.inward_components.count, 1u);
    EXPECT_EQ(c.inward_components.examples, std::vector<uint32_t>{1});
    // The bow-tie's vertex, and the two ends of the T's split edge: there the
    // unsplit triangle and the split pair meet at the vertex only.
    EXPECT_EQ(c.nonmanifold_vertices.count, 3u);
    EXPECT_EQ(c.duplicate_triangles.count, 1u);
    EXPECT_EQ(c.nonmanifold_edges.count, 3u);  // the duplicate's edges are used three times
    EXPECT_FALSE(c.closed() || c.manifold() || c.oriented() || c.outward() || c.solid());
}

// The progress hook: the passes in order, the share of the work never going
// back, reaching 1 within the self-intersection pass (called there after
// each round of its tasks), and the same findings as without it.
TEST(SolidCheck, ProgressRisesToOneThroughTheSelfIntersectionPass) {
    Mesh m = uvSphere(1.0, 64, 32);
    Mesh other = uvSphere(1.0, 64, 32);
    for (Vec3& p : other.positions) p = p + Vec3{0.7, 0.1, 0.05};
    append(m, other);
    SolidCheckOptions options;
    options.threads = 2;
    const SolidCheck quiet = checkSolid(m, options);
    std::vector<std::pair<std::string, double>> calls;
    options.progress = [&calls](std::string_view pass, double done) { calls.emplace_back(std::string(pass), done); };
    const SolidCheck told = checkSolid(m, options);
    ASSERT_GE(calls.size(), 4u);
    EXPECT_EQ(calls.front().first, "weld");
    EXPECT_EQ(calls.back().first, "self-intersections");
    EXPECT_DOUBLE_EQ(calls.back().second, 1.0);
    size_t within = 0;
    for (size_t i = 1; i < calls.size(); ++i) {
        EXPECT_GE(calls[i].second, calls[i - 1].second) << calls[i].first;
        within += calls[i].first == "self-intersections";
    }
    EXPECT_GE(within, 3u);  // the pass's start and rounds within it
    EXPECT_GT(quiet.self_intersections.count, 0u);
    EXPECT_EQ(told.self_intersections.count, quiet.self_intersections.count);
    EXPECT_EQ(told.self_intersections.examples, quiet.self_intersections.examples);
}

}  // namespace
}  // namespace solidkit
