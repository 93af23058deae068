// Soft bodies against physics: a spring-mass oscillator's period, the
// spring Jacobian against finite differences, the explicit step's stability
// limit from a chain's eigenvalues (and the implicit step past it), a
// hanging cloth's static equilibrium, PBD's constraint error against its
// iteration count, and momentum conservation.
#include "sim/soft_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/base/error.h"

namespace solidkit::sim {
namespace {

void addPoint(SoftBody& b, Vec3 x, double m, bool pinned = false) {
    b.positions.push_back(x);
    b.velocities.push_back({});
    b.masses.push_back(m);
    b.pinned.push_back(pinned);
}

void addSpring(SoftBody& b, uint32_t i, uint32_t j, double k, double c = 0) {
    b.springs.push_back({i, j, length(b.positions[i] - b.positions[j]), k, c});
}

// Mass m on a spring of stiffness k from a pinned point, pulled out by `amplitude`.
SoftBody oscillator(double m, double k, double amplitude) {
    SoftBody b;
    addPoint(b, {0, 0, 0}, 1, true);
    addPoint(b, {1, 0, 0}, m);
    addSpring(b, 0, 1, k);
    b.positions[1].x += amplitude;
    return b;
}

TEST(SoftBody, AnOscillatorHasThePeriodOfItsSpring) {
    const double m = 0.5, k = 200, period = 2 * std::numbers::pi * std::sqrt(m / k);
    for (const SoftSolver solver : {SoftSolver::Explicit, SoftSolver::Implicit}) {
        SoftBody b = oscillator(m, k, 0.01);
        SoftStepOptions options;
        options.solver = solver;
        const double h = period / 2000;
        // Upward crossings of the rest length, by linear interpolation.
        std::vector<double> crossings;
        double before = b.positions[1].x - 1;
        for (int s = 1; s <= 2000 * 5; ++s) {
            step(b, h, options);
            const double now = b.positions[1].x - 1;
            if (before < 0 && now >= 0) crossings.push_back((s - 1) * h + h * (-before) / (now - before));
            before = now;
        }
        ASSERT_GE(crossings.size(), 4u);
        const double measured = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
        EXPECT_NEAR(measured, period, 1e-4 * period) << "solver " << static_cast<int>(solver);
    }
}

TEST(SoftBody, TheSpringJacobianIsTheDerivativeOfItsForce) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 50; ++trial) {
        const Vec3 xb{normal(rng), normal(rng), normal(rng)};
        const Vec3 dir = normalized(Vec3{normal(rng), normal(rng), normal(rng)});
        const Spring s{0, 1, 1.0, 30.0, 0.0};
        const Vec3 xa = xb + dir * (1.2 + 0.5 * std::fabs(normal(rng)));  // stretched: the clamp is not in play
        const Mat3 j = springJacobian(s, xa, xb);
        const double e = 1e-6;
        for (int c = 0; c < 3; ++c) {
            Vec3 step_c;
            step_c[c] = e;
            const Vec3 d = (springForce(s, xa + step_c, xb, {}, {}) - springForce(s, xa - step_c, xb, {}, {})) / (2 * e);
            for (int r = 0; r < 3; ++r) EXPECT_NEAR(j[r][c], d[r], 1e-6 * s.stiffness) << "trial " << trial;
        }
    }
    // Compressed, r/|p| is clamped to 1: −J is k P, positive semi-definite.
    const Spring s{0, 1, 1.0, 30.0, 0.0};
    const Mat3 j = springJacobian(s, {0.5, 0.2, 0}, {0, 0, 0});
    for (int trial = 0; trial < 20; ++trial) {
        const Vec3 v{normal(rng), normal(rng), normal(rng)};
        EXPECT_LE(dot(v, j * v), 1e-12);
    }
}

// A chain of `n` free unit masses along x joined by springs of stiffness k,
// hung from a pinned point; the largest eigenvalue of its stiffness matrix
// by power iteration (K is tridiagonal: 2k on the diagonal, k at the free
// end, -k beside it).
double chainOmegaMax(int n, double k) {
    std::vector<double> x(static_cast<size_t>(n), 1.0), y(static_cast<size_t>(n));
    for (int i = 0; i < n; i += 2) x[static_cast<size_t>(i)] = -1;
    double lambda = 0;
    for (int it = 0; it < 20000; ++it) {
        for (int i = 0; i < n; ++i) {
            const double diag = i + 1 < n ? 2 * k : k;
            double v = diag * x[static_cast<size_t>(i)];
            if (i > 0) v -= k * x[static_cast<size_t>(i - 1)];
            if (i + 1 < n) v -= k * x[static_cast<size_t>(i + 1)];
            y[static_cast<size_t>(i)] = v;
        }
        double norm = 0;
        for (double v : y) norm += v * v;
        norm = std::sqrt(norm);
        lambda = norm;
        for (int i = 0; i < n; ++i) x[static_cast<size_t>(i)] = y[static_cast<size_t>(i)] / norm;
    }
    return std::sqrt(lambda);  // unit masses
}

SoftBody chain(int n, double k) {
    SoftBody b;
    addPoint(b, {0, 0, 0}, 1, true);
    for (int i = 1; i <= n; ++i) {
        addPoint(b, {static_cast<double>(i), 0, 0}, 1);
        addSpring(b, static_cast<uint32_t>(i - 1), static_cast<uint32_t>(i), k);
    }
    // Every other point pushed along the chain: the stiffest modes are in it.
    for (int i = 1; i <= n; i += 2) b.positions[static_cast<size_t>(i)].x += 0.01;
    return b;
}

double totalEnergy(const SoftBody& b) {
    const SoftEnergy e = energyOf(b);
    return e.kinetic + e.spring + e.gravity;
}

TEST(SoftBody, ExplicitDivergesAboveItsCriticalStepAndImplicitDoesNot) {
    const int n = 10;
    const double k = 1e4;
    const double critical = 2 / chainOmegaMax(n, k);
    auto run = [&](SoftSolver solver, double h) {
        SoftBody b = chain(n, k);
        const double e0 = totalEnergy(b);
        SoftStepOptions options;
        options.solver = solver;
        double worst = 0;
        for (int s = 0; s < 3000; ++s) {
            step(b, h, options);
            worst = std::max(worst, totalEnergy(b) / e0);
            if (!(worst < 1e12)) break;
        }
        return worst;
    };
    EXPECT_LT(run(SoftSolver::Explicit, 0.9 * critical), 10);
    EXPECT_GT(run(SoftSolver::Explicit, 1.05 * critical), 1e6);
    EXPECT_LE(run(SoftSolver::Implicit, 10 * critical), 1.0 + 1e-9);
}

TEST(SoftBody, AHangingClothComesToRest) {
    // A 7 x 7 cloth in the x-z plane, its top row pinned, structural and
    // shear springs, damped; the implicit step at a large dt.
    SoftBody b;
    const int side = 7;
    const double spacing = 0.1, mass = 0.01;
    auto at = [&](int i, int j) { return static_cast<uint32_t>(i * side + j); };
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) addPoint(b, {j * spacing, 0, -i * spacing}, mass, i == 0);
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            if (j + 1 < side) addSpring(b, at(i, j), at(i, j + 1), 50, 0.05);
            if (i + 1 < side) addSpring(b, at(i, j), at(i + 1, j), 50, 0.05);
            if (i + 1 < side && j + 1 < side) addSpring(b, at(i, j), at(i + 1, j + 1), 20, 0.02);
            if (i + 1 < side && j > 0) addSpring(b, at(i, j), at(i + 1, j - 1), 20, 0.02);
        }
    b.gravity = {0, 0, -9.81};
    SoftStepOptions options;
    options.cg_tolerance = 1e-12;
    for (int s = 0; s < 3000; ++s) step(b, 0.01, options);
    const std::vector<Vec3> f = forces(b);
    double worst = 0;
    for (size_t i = 0; i < f.size(); ++i)
        if (!b.pinned[i]) worst = std::max(worst, length(f[i]));
    EXPECT_LT(worst, 1e-6 * mass * 9.81) << "the net force on a free point";
    EXPECT_LT(b.positions[at(side - 1, 0)].z, -(side - 1) * spacing) << "it sagged";
}

// A SoftStepper keeps the multigrid's aggregates and its buffers from one
// step to the next: its steps must be step()'s, to the bit, and stay so when
// the pins change (the aggregates are built again then).
TEST(SoftBody, AStepperTakesTheStepsStepTakes) {
    SoftBody b;
    const int side = 30;  // 900 points: a multigrid of several levels
    auto at = [&](int i, int j) { return static_cast<uint32_t>(i * side + j); };
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) addPoint(b, {j * 0.05, 0, -i * 0.05}, 1e-3, i == 0 && (j == 0 || j == side - 1));
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            if (j + 1 < side) addSpring(b, at(i, j), at(i, j + 1), 500, 0.05);
            if (i + 1 < side) addSpring(b, at(i, j), at(i + 1, j), 500, 0.05);
            if (i + 1 < side && j + 1 < side) addSpring(b, at(i, j), at(i + 1, j + 1), 200, 0.02);
        }
    b.gravity = {0, 0, -9.81};
    SoftStepOptions options;
    SoftBody fresh = b, kept = b;
    SoftStepper stepper(options);
    auto expectSame = [&](const char* when) {
        for (size_t i = 0; i < fresh.positions.size(); ++i) {
            ASSERT_EQ(fresh.positions[i], kept.positions[i]) << when << ", point " << i;
            ASSERT_EQ(fresh.velocities[i], kept.velocities[i]) << when << ", point " << i;
        }
    };
    for (int s = 0; s < 10; ++s) {
        const SoftStepReport a = step(fresh, 0.01, options), c = stepper.step(kept, 0.01);
        EXPECT_EQ(a.cg_iterations, c.cg_iterations);
        EXPECT_EQ(a.cg_residual, c.cg_residual);
    }
    expectSame("after 10 steps");
    fresh.pinned[at(0, 0)] = kept.pinned[at(0, 0)] = false;  // one corner let go
    for (int s = 0; s < 5; ++s) {
        step(fresh, 0.01, options);
        stepper.step(kept, 0.01);
    }
    expectSame("after the pins changed");
    EXPECT_LT(kept.positions[at(0, 0)].z, -0.01) << "the corner let go falls";
}

TEST(SoftBody, PbdErrorFallsWithIterationsAndNeverGrowsWithoutBound) {
    auto stretchAfter = [](int iterations, int steps) {
        SoftBody b = chain(10, 1.0);
        b.gravity = {0, 0, -9.81};
        SoftStepOptions options;
        options.solver = SoftSolver::Pbd;
        options.iterations = iterations;
        double worst = 0;
        for (int s = 0; s < steps; ++s) {
            step(b, 0.01, options);
            worst = std::max(worst, maxStretch(b));
        }
        return std::pair{maxStretch(b), worst};
    };
    double last = std::numeric_limits<double>::infinity();
    for (const int iterations : {1, 4, 16, 64}) {
        const double now = stretchAfter(iterations, 200).first;
        EXPECT_LT(now, last) << iterations << " iterations";
        last = now;
    }
    EXPECT_LT(stretchAfter(1, 5000).second, 1.0) << "one pass a step, 50 time units: bounded";
}

TEST(SoftBody, MomentumIsConservedWithNoGravityPinsOrDamping) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal;
    SoftBody b;
    for (int i = 0; i < 8; ++i) addPoint(b, {normal(rng), normal(rng), normal(rng)}, 0.5 + std::fabs(normal(rng)));
    for (uint32_t i = 0; i < 8; ++i)
        for (uint32_t j = i + 1; j < 8; ++j) addSpring(b, i, j, 100);
    for (size_t i = 0; i < 8; ++i) {
        b.positions[i] += Vec3{normal(rng), normal(rng), normal(rng)} * 0.1;
        b.velocities[i] = {normal(rng), normal(rng), normal(rng)};
    }
    auto momentum = [](const SoftBody& s) {
        Vec3 p;
        for (size_t i = 0; i < s.positions.size(); ++i) p += s.velocities[i] * s.masses[i];
        return p;
    };
    const Vec3 p0 = momentum(b);
    // PBD's velocity is a difference of positions over the step: their
    // rounding (1e-16 of |x|) over h = 1e-3, a hundred times.
    for (const auto& [solver, tolerance] : {std::pair{SoftSolver::Explicit, 1e-12}, std::pair{SoftSolver::Pbd, 1e-9},
                                            std::pair{SoftSolver::Implicit, 1e-8}}) {
        SoftBody s = b;
        SoftStepOptions options;
        options.solver = solver;
        options.cg_tolerance = 1e-14;
        for (int k = 0; k < 100; ++k) step(s, 0.001, options);
        EXPECT_LT(length(momentum(s) - p0), tolerance * length(p0)) << "solver " << static_cast<int>(solver);
    }
}

TEST(SoftBody, TheGroundStopsAFallingPoint) {
    SoftBody b;
    addPoint(b, {0, 0, 1}, 1);
    b.gravity = {0, 0, -9.81};
    b.ground = 0.0;
    for (const SoftSolver solver : {SoftSolver::Pbd, SoftSolver::Explicit, SoftSolver::Implicit}) {
        SoftBody s = b;
        SoftStepOptions options;
        options.solver = solver;
        for (int k = 0; k < 200; ++k) step(s, 0.01, options);
        EXPECT_GE(s.positions[0].z, 0.0);
        EXPECT_LT(s.positions[0].z, 0.01);
    }
}

TEST(SoftBody, ABodyWhoseArraysDisagreeIsRefused) {
    SoftBody b = oscillator(1, 1, 0.1);
    b.masses.pop_back();
    EXPECT_THROW(step(b, 0.01, {}), Error);
    SoftBody c = oscillator(1, 1, 0.1);
    c.springs.push_back({0, 5, 1, 1, 0});
    EXPECT_THROW(step(c, 0.01, {}), Error);
}

}  // namespace
}  // namespace solidkit::sim
