// Winding numbers and surface distance against analytic solids: a sphere, a
// torus and a box classified point by point; an open box, whose winding number
// at points on its axis is 1 minus the missing face's solid angle / 4π (a closed
// form); and distances to a box.
#include "core/query/winding.h"

#include "core/query/raycast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/shapes.h"

namespace solidkit {
namespace {

using namespace shapes;

// A torus about the z axis: tube radius r around a circle of radius R.
Mesh torus(double R, double r, int nu, int nv) {
    Mesh m;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
            m.positions.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
        }
    auto id = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

struct Solid {
    const char* name;
    Mesh mesh;
    // +1 surely inside, -1 surely outside, 0 too close to the faceted surface to say.
    int (*classify)(Vec3);
};

std::vector<Solid> solids() {
    return {
        {"sphere", uvSphere(1.0, 48, 24),
         [](Vec3 p) { const double r = length(p); return r < 0.99 ? 1 : (r > 1.0001 ? -1 : 0); }},
        {"torus", torus(2.0, 0.7, 64, 32),
         [](Vec3 p) {
             const double q = std::hypot(std::hypot(p.x, p.y) - 2.0, p.z);
             return q < 0.69 ? 1 : (q > 0.7001 ? -1 : 0);
         }},
        {"box", box({-1, -0.5, -2}, {1, 0.5, 2}),
         [](Vec3 p) {
             const double m = std::max({std::fabs(p.x) - 1, std::fabs(p.y) - 0.5, std::fabs(p.z) - 2});
             return m < -1e-9 ? 1 : (m > 1e-9 ? -1 : 0);
         }},
    };
}

// Calls check(p, truth) for 3000 seeded points in [-3.2, 3.2]³ that `s` classifies
// surely (truth ±1); returns how many.
template <class Check>
int forClassifiedPoints(const Solid& s, std::mt19937_64& rng, Check&& check) {
    std::uniform_real_distribution<double> u(-3.2, 3.2);
    int checked = 0;
    for (int i = 0; i < 3000; ++i) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        const int truth = s.classify(p);
        if (truth == 0) continue;
        ++checked;
        check(p, truth);
    }
    return checked;
}

// The outward torus mesh above winds (u, v) so that its normals point out.
TEST(Winding, ClassifiesPointsInAndAroundAnalyticSolids) {
    std::mt19937_64 rng(8);
    for (const Solid& s : solids()) {
        const WindingNumber fast(s.mesh.positions, s.mesh.triangles);
        const WindingNumber exact(s.mesh.positions, s.mesh.triangles, {std::numeric_limits<double>::infinity()});
        const int checked = forClassifiedPoints(s, rng, [&](Vec3 p, int truth) {
            const double w = exact.at(p), wf = fast.at(p);
            EXPECT_NEAR(w, truth > 0 ? 1.0 : 0.0, 1e-9) << s.name << " at " << p.x << ' ' << p.y << ' ' << p.z;
            EXPECT_NEAR(wf, w, 0.05) << s.name;          // the far field's error at beta = 2 (measured: up to 0.042)
            EXPECT_EQ(wf > 0.5, truth > 0) << s.name;    // and the classification it gives
        });
        EXPECT_GT(checked, 2500) << s.name;
    }
}

// Slide 18's ray test on the same solids: the first hit is a back face exactly
// for the points inside, and the signed crossing count is 1 inside, 0 outside.
TEST(Winding, RayContainmentAgreesOnClosedSolids) {
    std::mt19937_64 rng(9);
    for (const Solid& s : solids()) {
        const RayTracer tracer(s.mesh.positions, s.mesh.triangles);
        const int checked = forClassifiedPoints(s, rng, [&](Vec3 p, int truth) {
            const RayContainment c = containsByRay(tracer, p);
            EXPECT_EQ(c.inside, truth > 0) << s.name << " at " << p.x << ' ' << p.y << ' ' << p.z;
            EXPECT_EQ(c.winding, truth > 0 ? 1 : 0) << s.name;
        });
        EXPECT_GT(checked, 2500) << s.name;
    }
}

// A unit cube without its top face: on the axis, at height h below the opening,
// the winding number is 1 - Ω/4π, with Ω = 4 atan(a² / (d √(d² + 2a²))) the
// solid angle of the missing square (half side a = 1/2, distance d = 1 - h).
TEST(Winding, OpenBoxHasTheFractionalValues) {
    Mesh open = box({0, 0, 0}, {1, 1, 1});
    std::vector<Triangle> kept;
    for (const Triangle& t : open.triangles) {
        const bool top = open.positions[t[0]].z == 1 && open.positions[t[1]].z == 1 && open.positions[t[2]].z == 1;
        if (!top) kept.push_back(t);
    }
    ASSERT_EQ(kept.size(), 10u);
    const WindingNumber w(open.positions, kept, {std::numeric_limits<double>::infinity()});
    const WindingNumber fast(open.positions, kept);
    for (const double h : {0.1, 0.25, 0.5, 0.75, 0.9}) {
        const double a = 0.5, d = 1 - h;
        const double omega = 4 * std::atan(a * a / (d * std::sqrt(d * d + 2 * a * a)));
        const double expected = 1 - omega / (4 * std::numbers::pi);
        EXPECT_NEAR(w.at({0.5, 0.5, h}), expected, 1e-12) << h;
        EXPECT_NEAR(fast.at({0.5, 0.5, h}), expected, 1e-12) << h;  // 10 triangles: every one is near
    }
    EXPECT_NEAR(w.at({0.5, 0.5, 0.5}), 5.0 / 6.0, 1e-12);  // the centre sees the hole as 1/6 of the sphere
    EXPECT_NEAR(w.at({0.5, 0.5, 50}), 0.0, 1e-3);
}

// A soup: the same triangles, every one with its own corners, in shuffled order.
TEST(Winding, TriangleSoupGivesTheSameValues) {
    const Mesh sphere = uvSphere(1.0, 24, 12);
    Mesh soup;
    std::vector<size_t> order(sphere.triangles.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937 rng(2);
    std::shuffle(order.begin(), order.end(), rng);
    for (size_t i : order) {
        const auto base = static_cast<uint32_t>(soup.positions.size());
        for (uint32_t v : sphere.triangles[i]) soup.positions.push_back(sphere.positions[v]);
        soup.triangles.push_back({base, base + 1, base + 2});
    }
    const WindingNumber a(sphere.positions, sphere.triangles), b(soup.positions, soup.triangles);
    for (const Vec3 p : {Vec3{0, 0, 0}, Vec3{0.3, -0.2, 0.5}, Vec3{2, 0, 0}, Vec3{0, 0.99 * std::cos(0.3), 0}})
        EXPECT_NEAR(a.at(p), b.at(p), 1e-3);
}

TEST(Winding, DistanceToABox) {
    const Mesh m = box({0, 0, 0}, {2, 3, 4});
    const WindingNumber w(m.positions, m.triangles);
    EXPECT_NEAR(w.distance({1, 1.5, 2}), 1.0, 1e-15);     // centre: 1 from the x faces
    EXPECT_NEAR(w.distance({1, 1.5, 5}), 1.0, 1e-15);     // above the top face
    EXPECT_NEAR(w.distance({3, 4, 5}), std::sqrt(3.0), 1e-15);  // beyond a corner
    EXPECT_NEAR(w.distance({-1, 1.5, -1}), std::sqrt(2.0), 1e-15);  // beside an edge
    EXPECT_EQ(w.distance({1, 0, 2}), 0.0);                // on a face
    EXPECT_GT(w.distance({10, 10, 10}, 1.0), 1.0);        // the search may stop once it is certainly beyond
    const WindingNumber empty({}, {});
    EXPECT_EQ(empty.at({0, 0, 0}), 0.0);
    EXPECT_TRUE(std::isinf(empty.distance({0, 0, 0})));
}

}  // namespace
}  // namespace solidkit
