// The decomposition (decompose.h) on solids whose best decomposition is known:
// a box is one hull, two boxes apart are two, the L is two boxes; every hull
// holds its part (the hulls cover every input point), the budget holds with
// the hulls still covering, the square ring is four, thin or not, and the result does
// not depend on the threads or on watching its progress.
#include "core/decompose/decompose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/base/error.h"
#include "core/convex/hull.h"
#include "core/mass/mass.h"
#include "shapes.h"

namespace solidkit {
namespace {

// Every input point is inside some hull (to rounding).
void expectCovers(const Decomposition& d, const Mesh& m) {
    for (const Vec3& p : m.positions) {
        bool in = false;
        for (const DecomposedHull& h : d.hulls) in = in || contains(h.hull, p, 1e-12);
        EXPECT_TRUE(in) << "(" << p.x << ", " << p.y << ", " << p.z << ") is in no hull";
    }
}

// `m` decomposes into `boxes` hulls, each within the threshold, whose volumes
// add up to the solid's (`solid_volume`, boxes meeting on their cut planes)
// within `slack`: far below its one hull's.
void expectBoxes(const Mesh& m, size_t boxes, double solid_volume, double slack) {
    DecomposeOptions o;
    const Decomposition d = decompose(m, o);
    ASSERT_EQ(d.hulls.size(), boxes);
    double total = 0;
    for (const DecomposedHull& h : d.hulls) {
        EXPECT_LE(h.concavity.value(), o.concavity * d.unit);
        total += volume(h.hull);
    }
    EXPECT_GE(total, solid_volume - 1e-9);
    EXPECT_LT(total, solid_volume + slack);
    expectCovers(d, m);
}

TEST(Decompose, ABoxIsOneHull) {
    const Mesh m = shapes::box({0, 0, 0}, {1, 2, 3});
    const Decomposition d = decompose(m);
    ASSERT_EQ(d.hulls.size(), 1u);
    EXPECT_EQ(d.splits, 0u);
    EXPECT_NEAR(volume(d.hulls[0].hull), 6, 1e-12);
    EXPECT_NEAR(d.hulls[0].part_volume, 6, 1e-12);
    expectCovers(d, m);
}

TEST(Decompose, TwoBoxesApartAreTwoHulls) {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    append(m, shapes::box({3, 0, 0}, {4, 1, 1}));
    const Decomposition d = decompose(m);
    ASSERT_EQ(d.hulls.size(), 2u);
    for (const DecomposedHull& h : d.hulls) EXPECT_NEAR(volume(h.hull), 1, 1e-12);
    expectCovers(d, m);
}

TEST(Decompose, TheLIsTwoBoxesWithinTheThreshold) {
    // Two near-boxes of the L: at least its volume 3, far below its hull's 3.5.
    expectBoxes(shapes::lShape(), 2, 3, 0.05);
}

TEST(Decompose, MaxHullsMergesDownToTheHullOfTheL) {
    const Mesh m = shapes::lShape();
    DecomposeOptions o;
    o.max_hulls = 1;
    const Decomposition d = decompose(m, o);
    ASSERT_EQ(d.hulls.size(), 1u);
    EXPECT_NEAR(volume(d.hulls[0].hull), 3.5, 1e-9);
    expectCovers(d, m);
}

TEST(Decompose, AVertexBudgetKeepsTheHullsCovering) {
    const Mesh m = shapes::sphere(1, 24, 12);
    DecomposeOptions o;
    o.hull_budget.max_vertices = 12;
    const Decomposition d = decompose(m, o);
    ASSERT_EQ(d.hulls.size(), 1u);
    EXPECT_TRUE(d.hulls[0].simplified);
    EXPECT_LE(d.hulls[0].hull.vertices().size(), 12u);
    expectCovers(d, m);
}

TEST(Decompose, TheSameOnOneAndTwoThreads) {
    Mesh m = shapes::lShape();
    append(m, shapes::box({3, 0, 0}, {4, 1, 2}));
    DecomposeOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Decomposition a = decompose(m, one), b = decompose(m, two);
    ASSERT_EQ(a.hulls.size(), b.hulls.size());
    for (size_t i = 0; i < a.hulls.size(); ++i) {
        EXPECT_EQ(a.hulls[i].hull.vertices(), b.hulls[i].hull.vertices()) << "hull " << i;
        EXPECT_EQ(a.hulls[i].concavity.value(), b.hulls[i].concavity.value()) << "hull " << i;
    }
}

TEST(Decompose, TheSquareRingIsFourHulls) {
    // Four boxes of the ring: its volume 8, far below its hull's 9.
    const Mesh m = shapes::squareRing(1);
    ASSERT_NEAR(signedVolume(m.positions, m.triangles), 8, 1e-12);
    expectBoxes(m, 4, 8, 0.1);
}

TEST(Decompose, NoHullIsLeftInsideAnother) {
    // A box with a second, outward box inside it, as given (decompose's
    // callers rebuild such input; here it is what leaves many pieces whose
    // hulls end inside others: the inner box's, and the refinement's pieces
    // of the outer box's part, which holds the inner box's surface).
    Mesh m = shapes::box({0, 0, 0}, {3, 3, 3});
    append(m, shapes::box({1, 1, 1}, {2, 2, 2}));
    const Decomposition d = decompose(m);
    EXPECT_GT(d.inside_others, 0u);
    const double tol = 1e-9 * 3 * std::sqrt(3.0);
    for (size_t i = 0; i < d.hulls.size(); ++i)
        for (size_t j = 0; j < d.hulls.size(); ++j) {
            if (i == j) continue;
            const std::vector<Vec3>& corners = d.hulls[i].hull.vertices();
            EXPECT_FALSE(std::all_of(corners.begin(), corners.end(), [&](Vec3 p) { return contains(d.hulls[j].hull, p, tol); }))
                << "hull " << i << " is inside hull " << j;
        }
    expectCovers(d, m);
}

TEST(Decompose, AThinSquareRingIsFourHulls) {
    // 0.02 thick: the hull's face over the hole is half the hole's width from
    // the ring (a third of the frame's unit), but the hole's volume term is
    // within the threshold (0.3 · ∛(3 · 0.02 / 4π) = 0.050, 0.034 of the
    // unit 1.5), so its cuts are scored by the Hausdorff estimate as well
    // (chooseCut), and must still find the four sides. (The volume term
    // alone finds them too on this ring; the CAD part where it did not,
    // couplingdown, is measured in docs/decompose.md.)
    const Mesh m = shapes::squareRing(0.02);
    ASSERT_NEAR(signedVolume(m.positions, m.triangles), 0.16, 1e-12);
    expectBoxes(m, 4, 0.16, 0.01);
}

TEST(Decompose, AHullsPartMeasuresTheSameWhateverTheOrderOfItsPlanes) {
    // The part of the input inside a hull is cut by its planes one after the
    // other, and the cut's order shapes the part's triangles and so its
    // samples: the same hull with its planes in another order (as `score`
    // reads it back from a file) must measure exactly the same.
    const Mesh m = shapes::squareRing(1);
    std::vector<Vec3> points;
    for (const Vec3& p : m.positions)
        if (p.x < 2.5) points.push_back(p);  // a U of three sides
    ConvexPolyhedron hull = convexHull(points).polyhedron;
    std::reverse(points.begin(), points.end());
    std::rotate(points.begin(), points.begin() + 3, points.end());
    ConvexPolyhedron again = convexHull(points).polyhedron;
    // The same hull, its planes in another order.
    ASSERT_EQ(hull.planes.size(), again.planes.size());
    bool reordered = false;
    for (size_t f = 0; f < hull.planes.size(); ++f)
        reordered = reordered || !(hull.planes[f].n == again.planes[f].n && hull.planes[f].d == again.planes[f].d);
    ASSERT_TRUE(reordered);
    ConcavityOptions measure;
    measure.unit = concavityUnit(bounds(m));
    const HullPart a = hullPart(m, hull, measure), b = hullPart(m, again, measure);
    EXPECT_GT(a.concavity.value(), 0);
    EXPECT_EQ(a.concavity.hausdorff, b.concavity.hausdorff);
    EXPECT_EQ(a.concavity.volume_term, b.concavity.volume_term);
}

TEST(Decompose, AHullsPartIsTheSolidInsideTheHull) {
    // The L against the prism over the triangle x + y <= 2 of [0, 2]²: its
    // slanted face runs through the L's inner corner edge and cuts both arms,
    // its other faces only touch the L, and the part is the whole prism
    // (the L's missing square lies beyond the slanted face): volume 2, its
    // own hull.
    const Mesh m = shapes::lShape();
    const std::vector<Vec3> corners{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, {2, 0, 1}, {0, 2, 1}};
    const ConvexPolyhedron hull = convexHull(corners).polyhedron;
    ConcavityOptions measure;
    measure.unit = concavityUnit(bounds(m));
    const HullPart p = hullPart(m, hull, measure);
    EXPECT_NEAR(p.volume, 2, 1e-12);
    EXPECT_LT(p.concavity.hausdorff, 1e-9);
    EXPECT_LT(p.concavity.volume_term, 1e-4);  // ∛ of a volume difference of rounding size
    for (const Vec3& x : p.part.positions) EXPECT_TRUE(contains(hull, x, 1e-12));
}

TEST(Decompose, APartBoundNeverExceedsThePartsMeasure) {
    // The L's hull stands out of the L over its notch, by at most 0.5 (the
    // middle of the face x + y = 3, from the notch's two walls): the bound
    // sees samples there, and wherever it says a sample is farther than r,
    // the part's measure is above r.
    const Mesh m = shapes::lShape();
    const ConvexPolyhedron hull = convexHull(m.positions).polyhedron;
    ConcavityOptions measure;
    measure.unit = concavityUnit(bounds(m));
    const PartBound bound(m);
    const double h = hullPart(m, hull, measure).concavity.hausdorff;
    EXPECT_LE(h, 0.5 + 1e-12);
    EXPECT_TRUE(bound.exceeds(hull, 0.45, measure));
    EXPECT_FALSE(bound.exceeds(hull, 0.5 + 1e-12, measure));
    for (int i = 0; i < 55; ++i) {
        const double r = 0.01 * i;
        if (bound.exceeds(hull, r, measure)) {
            EXPECT_GT(h, r) << r;
        }
    }
    // A hull inside the solid (one arm's box) stands out nowhere: its face
    // inside the L is inside, the rest on the L's surface.
    EXPECT_FALSE(bound.exceeds(convexHull(shapes::box({0, 0, 0}, {2, 1, 1}).positions).polyhedron, 1e-9, measure));
}

TEST(Decompose, ProgressGoesThroughTheStepsInOrderAndChangesNothing) {
    const Mesh m = shapes::squareRing(1);
    std::vector<DecomposeProgress> seen;
    DecomposeOptions quiet, watched;
    watched.progress = [&](const DecomposeProgress& p) { seen.push_back(p); };
    const Decomposition a = decompose(m, quiet), b = decompose(m, watched);
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.front().stage, DecomposeProgress::Stage::Split);
    EXPECT_EQ(seen.back().stage, DecomposeProgress::Stage::Finish);
    EXPECT_EQ(seen.back().done, seen.back().total);
    EXPECT_EQ(seen.back().total, b.hulls.size());
    for (size_t i = 0; i < seen.size(); ++i) {
        EXPECT_LE(seen[i].done, seen[i].total) << i;
        if (i > 0) {
            EXPECT_GE(static_cast<int>(seen[i].stage), static_cast<int>(seen[i - 1].stage)) << i;
        }
    }
    ASSERT_EQ(a.hulls.size(), b.hulls.size());
    for (size_t i = 0; i < a.hulls.size(); ++i) EXPECT_EQ(a.hulls[i].hull.vertices(), b.hulls[i].hull.vertices()) << i;
}

TEST(Decompose, NoVolumeIsRefused) {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);  // inward
    EXPECT_THROW(decompose(m), Error);
}

}  // namespace
}  // namespace solidkit
