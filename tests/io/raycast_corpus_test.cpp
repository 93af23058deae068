// Ray queries on real meshes (data/ and tests/corpus): closest hits and
// crossing counts equal testing every triangle with an independent intersector;
// rays aimed exactly at vertices never slip through; rays from inside a closed
// mesh meet a back face first and cross the surface an odd number of times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/query/raycast.h"
#include "core/mesh/topology.h"
#include "core/query/winding.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;

// Möller-Trumbore, independent of the watertight test; `margin` is the hit's
// barycentric distance to the nearest edge (negative: outside).
bool mollerTrumbore(const Ray& r, Vec3 a, Vec3 b, Vec3 c, double& t, double& margin) {
    const Vec3 e1 = b - a, e2 = c - a, pv = cross(r.direction, e2);
    const double det = dot(e1, pv);
    if (std::fabs(det) < 1e-300) return false;
    const Vec3 tv = r.origin - a;
    const double u = dot(tv, pv) / det;
    const Vec3 qv = cross(tv, e1);
    const double v = dot(r.direction, qv) / det;
    t = dot(e2, qv) / det;
    margin = std::min({u, v, 1 - u - v});
    return margin >= 0 && t >= r.t_min && t <= r.t_max;
}

class RaycastOnMeshes : public ::testing::TestWithParam<std::string> {};

fs::path meshPath(const std::string& name) {
    if (name == "spot.obj") return fs::path(SOLIDKIT_SOURCE_DIR) / "data" / name;
    return test::corpusDir() / name;
}

TEST_P(RaycastOnMeshes, AgreesWithBruteForceAndIsWatertight) {
    const fs::path path = meshPath(GetParam());
    ASSERT_TRUE(fs::exists(path)) << path << " is missing from the repository";
    const Mesh mesh = io::readMesh(path.string()).mesh;
    const RayTracer tracer(mesh.positions, mesh.triangles);
    Aabb box = bounds(mesh);
    const Vec3 centre = (box.lo + box.hi) * 0.5;
    const double radius = box.diagonal() * 0.5;
    std::mt19937_64 rng(17);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, 1);
    auto onSphere = [&] { return centre + normalized(Vec3{g(rng), g(rng), g(rng)}) * (radius * 1.01); };
    auto inBox = [&] { return box.lo + Vec3{u(rng) * (box.hi.x - box.lo.x), u(rng) * (box.hi.y - box.lo.y), u(rng) * (box.hi.z - box.lo.z)}; };

    // 1. Brute force on rays from the bounding sphere into the box.
    int compared = 0;
    for (int i = 0; i < 200; ++i) {
        const Vec3 o = onSphere();
        const Ray ray{o, normalized(inBox() - o)};
        double best = std::numeric_limits<double>::infinity();
        size_t crossings = 0;
        bool ambiguous = false;
        for (const Triangle& t : mesh.triangles) {
            double th = 0, margin = -1;
            if (mollerTrumbore(ray, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]], th, margin)) {
                ++crossings;
                best = std::min(best, th);
            }
            if (std::fabs(margin) < 1e-9) ambiguous = true;
        }
        if (ambiguous) continue;
        ++compared;
        const auto hit = tracer.closest(ray);
        ASSERT_EQ(hit.has_value(), std::isfinite(best)) << GetParam() << " ray " << i;
        if (hit) {
            EXPECT_NEAR(hit->t, best, 1e-12 * radius) << GetParam() << " ray " << i;
        }
        EXPECT_EQ(tracer.count(ray), crossings) << GetParam() << " ray " << i;
        EXPECT_EQ(tracer.all(ray).size(), crossings);
        EXPECT_EQ(tracer.any(ray), crossings > 0);
    }
    EXPECT_GT(compared, 150);

    // 2. Rays aimed exactly at a vertex, from just outside it along its normal,
    //    reach the surface by t = 1: none slips through the fan around it.
    // Normals per position: seams (glTF, OBJ) repeat a position under several indices.
    const Weld same = weldPositions(mesh.positions, 0.0);
    std::vector<Vec3> vertex_normal(mesh.positions.size());
    for (const Triangle& t : mesh.triangles) {
        const Vec3 n = cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
        for (uint32_t v : t) vertex_normal[same.representative[v]] += n;
    }
    for (size_t v = 0; v < vertex_normal.size(); ++v) vertex_normal[v] = vertex_normal[same.representative[v]];
    // Only vertices every incident triangle faces the ray's origin from: there the
    // triangles around the vertex, seen along the ray, cover it without folding,
    // so the ray must enter there. (Where they fold over, at a sharp rim or a
    // zero-thickness fin, the ray grazes: hitting two or none is the rule.)
    std::vector<double> facing(mesh.positions.size(), 1.0);
    for (const Triangle& t : mesh.triangles) {
        const Vec3 n = normalized(cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
        for (uint32_t v : t) {
            const uint32_t r = same.representative[v];
            facing[r] = std::min(facing[r], dot(n, normalized(vertex_normal[r])));
        }
    }
    // Watertightness is a promise for triangles that share exact corner positions:
    // where a file repeats a corner with its last digits changed (featuretype.STL
    // is closed only after welding at 1e-9 of the diagonal), a ray can pass
    // between the copies, and that is the geometry in the file.
    const bool exactly_closed = analyzeEdges(mesh.triangles, same).closed;
    int aimed = 0;
    for (const Triangle& t : mesh.triangles) {
        if (aimed == 2000 || !exactly_closed) break;
        const uint32_t v = t[rng() % 3];
        if (!(length(vertex_normal[v]) > 0) || !(facing[same.representative[v]] > 0.05)) continue;
        ++aimed;
        const Vec3 target = mesh.positions[v];
        const Vec3 o = target + normalized(vertex_normal[v]) * (1e-3 * radius);
        const auto hit = tracer.closest({o, target - o});
        ASSERT_TRUE(hit) << GetParam() << ": slipped through at vertex " << v;
        EXPECT_LE(hit->t, 1 + 1e-9) << GetParam() << ": passed vertex " << v;
    }

    // 3. From points the winding number puts well inside: a back face first, and
    //    an odd number of crossings along the ray.
    const WindingNumber winding(mesh.positions, mesh.triangles);
    int inside = 0;
    for (int i = 0; i < 4000 && inside < 100; ++i) {
        const Vec3 p = inBox();
        if (!(winding.at(p) > 0.9) || winding.distance(p) < 1e-6 * radius) continue;
        ++inside;
        const Ray ray{p, normalized(Vec3{g(rng), g(rng), g(rng)})};
        const auto hit = tracer.closest(ray);
        ASSERT_TRUE(hit) << GetParam();
        EXPECT_FALSE(hit->front) << GetParam() << ": a front face first from inside";
        EXPECT_EQ(tracer.count(ray) % 2, 1u) << GetParam();
    }
    EXPECT_GT(inside, 20) << GetParam();
}

// data/spot.obj and the corpus meshes corpus.json marks closed, consistently
// oriented and free of self-intersections (the inside rays need a solid).
INSTANTIATE_TEST_SUITE_P(Meshes, RaycastOnMeshes,
                         ::testing::Values("spot.obj", "armadillo.off", "fandisk.off", "Fox.glb", "mengerSponge3.glb",
                                           "1002_tray_bottom.STL", "couplingdown.off", "featuretype.STL"),
                         test::paramName);

}  // namespace
}  // namespace solidkit
