// Scoring a decomposition (score.h) on cases whose answers are known
// analytically: a cube against its own hull (all zero, coverage 1), against
// two boxes that overlap by a slab (the slab's volume), an L prism against
// its one hull (0.5 outside, the hull's face x + y = 3 at most 0.5 from the
// L), a hull set that misses a slab of the cube (the covered area's fraction,
// the missing face 0.3 away), and a hull that sticks out of the cube (its
// far face 0.5 from the cube, its extra volume outside).
#include "core/decompose/score.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/convex/hull.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "shapes.h"

namespace solidkit {
namespace {

ConvexPolyhedron hullOf(const Mesh& m) { return convexHull(m.positions).polyhedron; }
ConvexPolyhedron boxHull(Vec3 lo, Vec3 hi) { return hullOf(shapes::box(lo, hi)); }

ConcavityOptions unitOf(double unit) {
    ConcavityOptions o;
    o.unit = unit;
    return o;
}

TEST(Score, ACubeAgainstItsOwnHullScoresZero) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<ConvexPolyhedron> hulls = {hullOf(cube)};
    const std::vector<HullFit> fits = hullFits(cube, hulls, unitOf(0.5), 1);
    ASSERT_EQ(fits.size(), 1u);
    EXPECT_NEAR(fits[0].volume, 1, 1e-12);
    EXPECT_NEAR(fits[0].part_volume, 1, 1e-12);
    EXPECT_LT(fits[0].concavity.hausdorff, 1e-12);
    const SurfaceCover cover = surfaceCover(cube, hulls, 1e-9, unitOf(0.5), 1);
    EXPECT_EQ(cover.covered, cover.samples);
    EXPECT_EQ(cover.coverage, 1.0);
    EXPECT_EQ(cover.max_distance, 0.0);
    EXPECT_LT(hullsToSolid(cube, hulls, unitOf(0.5), 1), 1e-12);
    const HullOverlap overlap = hullOverlap(hulls, 1);
    EXPECT_EQ(overlap.box_pairs, 0u);
    EXPECT_EQ(overlap.volume, 0.0);
}

TEST(Score, TwoBoxesOverlappingByASlab) {
    // [0, 0.6] and [0.4, 1] in x: they share the slab 0.4 <= x <= 0.6, volume 0.2.
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<ConvexPolyhedron> hulls = {boxHull({0, 0, 0}, {0.6, 1, 1}), boxHull({0.4, 0, 0}, {1, 1, 1})};
    const HullOverlap overlap = hullOverlap(hulls, 1);
    EXPECT_EQ(overlap.box_pairs, 1u);
    EXPECT_EQ(overlap.pairs, 1u);
    EXPECT_NEAR(overlap.volume, 0.2, 1e-12);
    const std::vector<HullFit> fits = hullFits(cube, hulls, unitOf(0.5), 1);
    EXPECT_NEAR(fits[0].volume - fits[0].part_volume, 0, 1e-12);  // each box is all inside the cube
    EXPECT_NEAR(fits[1].part_volume, 0.6, 1e-12);
    EXPECT_EQ(surfaceCover(cube, hulls, 1e-9, unitOf(0.5), 1).coverage, 1.0);
}

TEST(Score, BoxesThatOnlyTouchDoNotOverlap) {
    const std::vector<ConvexPolyhedron> hulls = {boxHull({0, 0, 0}, {0.5, 1, 1}), boxHull({0.5, 0, 0}, {1, 1, 1}),
                                                 boxHull({3, 0, 0}, {4, 1, 1})};
    const HullOverlap overlap = hullOverlap(hulls, 1);
    EXPECT_EQ(overlap.box_pairs, 1u);  // the first two; the third is apart
    EXPECT_EQ(overlap.pairs, 0u);
    EXPECT_EQ(overlap.volume, 0.0);
}

TEST(Score, HullsOfACutMeetOnTheirPlaneWithoutOverlap) {
    // The cube cut by a tilted plane: the two sides' hulls share the cut's
    // face, its corners rounded from the exact meets. The overlap is a
    // rounding's volume, not a pair (a sliver policy would keep the whole of
    // one side and report half the cube).
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const double s = std::sqrt(1 + 0.09 + 0.49);
    const Plane plane{{1 / s, 0.3 / s, 0.7 / s}, -0.61 / s};
    const std::vector<Plane> below = {plane}, above = {Plane{plane.n * -1, -plane.d}};
    CutOptions cut;
    cut.removed_meshes = false;
    const Mesh a = cropByPlanes(cube, below, cut).kept, b = cropByPlanes(cube, above, cut).kept;
    const std::vector<ConvexPolyhedron> hulls = {hullOf(a), hullOf(b)};
    EXPECT_NEAR(volume(hulls[0]) + volume(hulls[1]), 1, 1e-12);
    const HullOverlap overlap = hullOverlap(hulls, 1);
    EXPECT_EQ(overlap.box_pairs, 1u);
    EXPECT_EQ(overlap.pairs, 0u);
    EXPECT_LT(overlap.volume, 1e-12);
    EXPECT_EQ(surfaceCover(cube, hulls, 1e-9 * std::sqrt(3.0), unitOf(0.5), 1).coverage, 1.0);
}

TEST(Score, AnLAgainstItsOneHull) {
    // The L prism (volume 3) and its hull (3.5): 0.5 outside. The hull's face
    // x + y = 3 is at most 0.5 from the L, at its middle (1.5, 1.5, z), where
    // both inner walls are 0.5 away; the samples come close to it from below.
    const Mesh l = shapes::lShape();
    const std::vector<ConvexPolyhedron> hulls = {hullOf(l)};
    const std::vector<HullFit> fits = hullFits(l, hulls, unitOf(1), 1);
    EXPECT_NEAR(fits[0].volume, 3.5, 1e-12);
    EXPECT_NEAR(fits[0].part_volume, 3, 1e-12);
    const double h = hullsToSolid(l, hulls, unitOf(1), 1);
    EXPECT_LE(h, 0.5 + 1e-12);
    EXPECT_GT(h, 0.49);
    // CoACD's concavity of the L is max(H_b, 0.3 ∛(3·0.5/4π)) = 0.5 (concavity_test).
    EXPECT_NEAR(fits[0].concavity.value(), 0.5, 0.01);
    const SurfaceCover cover = surfaceCover(l, hulls, 1e-9, unitOf(1), 1);
    EXPECT_EQ(cover.coverage, 1.0);
    EXPECT_EQ(cover.max_distance, 0.0);
}

TEST(Score, AHullSetMissingASlab) {
    // Only x <= 0.7 of the unit cube is covered: of its area 6, the face x = 0
    // and 0.7 of each of the four side faces, 3.8; the face x = 1 is 0.3 from
    // the hull everywhere.
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<ConvexPolyhedron> hulls = {boxHull({0, 0, 0}, {0.7, 1, 1})};
    const SurfaceCover cover = surfaceCover(cube, hulls, 1e-9, unitOf(0.5), 1);
    EXPECT_GT(cover.samples, 10000u);
    // Samples are stratified over triangles, uniform within each: the
    // fraction has at most the binomial noise, within three deviations here.
    const double p = 3.8 / 6;
    EXPECT_NEAR(cover.coverage, p, 3 * std::sqrt(p * (1 - p) / static_cast<double>(cover.samples)));
    EXPECT_NEAR(cover.max_distance, 0.3, 1e-12);
    EXPECT_LT(hullsToSolid(cube, hulls, unitOf(0.5), 1), 1e-12);  // the hull is inside the cube
}

TEST(Score, AHullStickingOut) {
    // [0, 1.5] in x against the unit cube: 0.5 of its volume is outside, and
    // its face x = 1.5 is 0.5 from the cube (its corners exactly).
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<ConvexPolyhedron> hulls = {boxHull({0, 0, 0}, {1.5, 1, 1})};
    const std::vector<HullFit> fits = hullFits(cube, hulls, unitOf(0.5), 1);
    EXPECT_NEAR(fits[0].volume - fits[0].part_volume, 0.5, 1e-12);
    EXPECT_NEAR(hullsToSolid(cube, hulls, unitOf(0.5), 1), 0.5, 1e-12);
}

TEST(Score, TheSameOnAnyThreadCount) {
    const Mesh l = shapes::lShape();
    const std::vector<ConvexPolyhedron> hulls = {boxHull({0, 0, 0}, {2, 1, 1}), boxHull({0, 0.5, 0}, {1, 2, 1}),
                                                 boxHull({1.2, 1.2, 0.2}, {1.8, 1.8, 0.8})};
    const SurfaceCover a = surfaceCover(l, hulls, 1e-9, unitOf(1), 1), b = surfaceCover(l, hulls, 1e-9, unitOf(1), 3);
    EXPECT_EQ(a.covered, b.covered);
    EXPECT_EQ(a.max_distance, b.max_distance);
    EXPECT_EQ(hullsToSolid(l, hulls, unitOf(1), 1), hullsToSolid(l, hulls, unitOf(1), 3));
    const HullOverlap o1 = hullOverlap(hulls, 1), o3 = hullOverlap(hulls, 3);
    EXPECT_EQ(o1.volume, o3.volume);
    EXPECT_NEAR(o1.volume, 0.5, 1e-12);  // the two arms share [0, 1] × [0.5, 1] × [0, 1]
    const std::vector<HullFit> f1 = hullFits(l, hulls, unitOf(1), 1), f3 = hullFits(l, hulls, unitOf(1), 3);
    for (size_t i = 0; i < hulls.size(); ++i) {
        EXPECT_EQ(f1[i].part_volume, f3[i].part_volume);
        EXPECT_EQ(f1[i].concavity.value(), f3[i].concavity.value());
    }
}

TEST(Score, PartsBecomeHullsAndANonConvexPartIsCounted) {
    Mesh parts = shapes::box({0, 0, 0}, {1, 1, 1});
    parts.triangle_parts.assign(parts.triangles.size(), 0);
    parts.parts = {Part{"box"}, Part{"ell"}};
    Mesh l = shapes::lShape();
    const uint32_t base = static_cast<uint32_t>(parts.positions.size());
    parts.positions.insert(parts.positions.end(), l.positions.begin(), l.positions.end());
    for (const Triangle& t : l.triangles) {
        parts.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
        parts.triangle_parts.push_back(1);
    }
    const PartHulls h = hullsOfParts(parts, 1e-9);
    ASSERT_EQ(h.hulls.size(), 2u);
    EXPECT_EQ(h.names[0], "box");
    EXPECT_EQ(h.names[1], "ell");
    EXPECT_EQ(h.part_vertices[1], 12u);
    EXPECT_TRUE(h.convex[0]);
    EXPECT_FALSE(h.convex[1]);  // the L's inner corner edge is inside its hull
    EXPECT_EQ(h.nonconvex, 1u);
    EXPECT_NEAR(volume(h.hulls[1]), 3.5, 1e-12);
    // No part ids: the whole mesh is one hull.
    const PartHulls one = hullsOfParts(l, 1e-9);
    ASSERT_EQ(one.hulls.size(), 1u);
    EXPECT_EQ(one.nonconvex, 1u);
}

TEST(Score, AFlatPartIsLeftOutAndNamed) {
    Mesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    flat.triangles = {{0, 1, 2}, {1, 3, 2}};
    const PartHulls h = hullsOfParts(flat, 1e-9);
    EXPECT_TRUE(h.hulls.empty());
    EXPECT_EQ(h.flat, std::vector<std::string>{"part0"});
}

}  // namespace
}  // namespace solidkit
