// Torque-free spin against physics: the symmetric top's precession in
// closed form, the intermediate-axis flip against the Jacobi elliptic
// solution of Euler's equations, and each integrator's order of accuracy.
#include "sim/rigid_spin.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/base/error.h"

namespace solidkit::sim {
namespace {

Mat3 diagonal(Vec3 d) { return Mat3{{{{d.x, 0, 0}, {0, d.y, 0}, {0, 0, d.z}}}}; }

// A tilted frame, so that no principal axis is a coordinate axis.
const Mat3 kTilt = toMatrix(normalizedQuat(Quat{0.3, -0.5, 0.2, 0.8}));

Mat3 tilted(Vec3 moments) { return kTilt * diagonal(moments) * transpose(kTilt); }

// ω in the body's own axes (the tilted frame at t = 0), at orientation q.
Vec3 bodyOmega(const TorqueFreeSpin& spin, Quat q) {
    return transpose(kTilt) * (transpose(toMatrix(q)) * spin.omega(q));
}

// K(k), the complete elliptic integral of the first kind, from k' = sqrt(1 - k²)
// by the arithmetic-geometric mean: K = π / (2 AGM(1, k')).
double ellipticK(double k_prime) {
    double a = 1, b = k_prime;
    for (int i = 0; i < 60 && std::fabs(a - b) > 1e-17 * a; ++i) {
        const double m = (a + b) / 2;
        b = std::sqrt(a * b);
        a = m;
    }
    return std::numbers::pi / (2 * a);
}

TEST(TorqueFreeSpin, ASymmetricTopPrecessesAtTheClosedFormRate) {
    // I1 = I2: the body-frame ω turns about the symmetry axis at
    // Ω = ω3 (I3 - I1) / I1 (Euler's equations).
    for (const Vec3 moments : {Vec3{2, 2, 1}, Vec3{1, 1, 3}}) {
        const Vec3 w0{0.4, 0, 1.5};  // body axes
        const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted(moments), kTilt * w0);
        const double expected = w0.z * (moments.z - moments.x) / moments.x;
        for (const auto& [integrator, tolerance] :
             {std::pair{SpinIntegrator::Rk4, 1e-9}, std::pair{SpinIntegrator::Splitting, 1e-5}}) {
            Quat q;
            const double dt = 1e-3;
            const int steps = 4000;
            double turned = 0, last = 0;
            for (int s = 0; s < steps; ++s) {
                q = spin.step(q, dt, integrator);
                const Vec3 w = bodyOmega(spin, q);
                const double angle = std::atan2(w.y, w.x);
                double d = angle - last;
                if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
                if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
                turned += d;
                last = angle;
            }
            EXPECT_NEAR(turned / (steps * dt), expected, tolerance * std::fabs(expected))
                << "moments " << moments.x << " " << moments.z << " integrator " << static_cast<int>(integrator);
        }
    }
}

// The times at which the body-frame ω's component along axis 1 (the
// middle one) changes sign, by linear interpolation between steps.
std::vector<double> flips(const TorqueFreeSpin& spin, double dt, double duration, SpinIntegrator integrator) {
    std::vector<double> at;
    Quat q;
    double before = bodyOmega(spin, q).y;
    for (int s = 1; s * dt <= duration; ++s) {
        q = spin.step(q, dt, integrator);
        const double now = bodyOmega(spin, q).y;
        if ((before > 0) != (now > 0)) at.push_back((s - 1) * dt + dt * before / (before - now));
        before = now;
    }
    return at;
}

TEST(TorqueFreeSpin, ASpinAboutTheMiddleAxisFlipsWithTheJacobiPeriod) {
    // I1 < I2 < I3, spin about axis 2 nudged toward axis 3 (so L² > 2 E I2):
    // ω2 = A sn(λ t + K), λ = sqrt((I3 - I2)(L² - 2 E I1) / (I1 I2 I3)),
    // k² = (I2 - I1)(2 E I3 - L²) / ((I3 - I2)(L² - 2 E I1)) (Landau and
    // Lifshitz, Mechanics, §37). ω2 changes sign at λ t = K, 3K, 5K, ...
    const Vec3 moments{1, 2, 3};
    for (const double nudge : {1e-3, 1e-6}) {
        const Vec3 w0{0, 1, nudge};
        const double l2 = std::pow(moments.y * w0.y, 2) + std::pow(moments.z * w0.z, 2);
        const double e2 = moments.y * w0.y * w0.y + moments.z * w0.z * w0.z;  // 2E
        const double lambda = std::sqrt((moments.z - moments.y) * (l2 - e2 * moments.x) /
                                        (moments.x * moments.y * moments.z));
        // k'² = 1 - k², in a form without the cancellation of 1 - k².
        const double k_prime2 = ((moments.z - moments.y) * (l2 - e2 * moments.x) -
                                 (moments.y - moments.x) * (e2 * moments.z - l2)) /
                                ((moments.z - moments.y) * (l2 - e2 * moments.x));
        const double big_k = ellipticK(std::sqrt(k_prime2));
        const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted(moments), kTilt * w0);
        const double half_period = 2 * big_k / lambda;
        const std::vector<double> at = flips(spin, 1e-3, 2.6 * half_period, SpinIntegrator::Rk4);
        ASSERT_GE(at.size(), 2u) << "nudge " << nudge << ": it does not flip";
        // The rounding of the energy near the separatrix moves k' and so the
        // period by a part in 1e4 for the smaller nudge.
        const double tolerance = nudge > 1e-4 ? 1e-7 : 1e-3;
        EXPECT_NEAR(at[0], big_k / lambda, tolerance * half_period) << "nudge " << nudge;
        EXPECT_NEAR(at[1] - at[0], half_period, tolerance * half_period) << "nudge " << nudge;
    }
}

TEST(TorqueFreeSpin, SpinsAboutTheLargestAndSmallestAxesStayNearThem) {
    const Vec3 moments{1, 2, 3};
    for (const int axis : {0, 2}) {
        Vec3 w0{1e-6, 1e-6, 1e-6};
        w0[axis] = 1;
        const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted(moments), kTilt * w0);
        Quat q;
        double widest = 0;
        for (int s = 0; s < 100000; ++s) {  // 100 time units: the middle axis flips within 60
            q = spin.step(q, 1e-3, SpinIntegrator::Rk4);
            const Vec3 w = normalized(bodyOmega(spin, q));
            widest = std::max(widest, std::acos(std::min(1.0, std::fabs(w[axis]))));
        }
        EXPECT_LT(widest, 1e-5) << "axis " << axis;
    }
}

// The energy error after `duration` of steps of size dt, relative to the start.
double energyError(const TorqueFreeSpin& spin, double dt, double duration, SpinIntegrator integrator,
                   double* signed_error = nullptr) {
    Quat q;
    const double e0 = spin.energy(q);
    const int steps = static_cast<int>(std::lround(duration / dt));
    for (int s = 0; s < steps; ++s) q = spin.step(q, dt, integrator);
    const double error = (spin.energy(q) - e0) / e0;
    if (signed_error) *signed_error = error;
    return std::fabs(error);
}

TEST(TorqueFreeSpin, Rk4EnergyErrorFallsAsTheFourthPowerOfTheStep) {
    const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted({1, 2, 3}), kTilt * Vec3{1, 0.5, 0.3});
    const double coarse = energyError(spin, 0.04, 8, SpinIntegrator::Rk4);
    const double fine = energyError(spin, 0.02, 8, SpinIntegrator::Rk4);
    EXPECT_GT(coarse / fine, 12);
    EXPECT_LT(coarse / fine, 20);
}

TEST(TorqueFreeSpin, EulerEnergyGrowsAndItsErrorFallsAsTheStep) {
    // Slide 59: forward Euler gains energy.
    const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted({1, 2, 3}), kTilt * Vec3{1, 0.5, 0.3});
    double coarse_signed = 0, fine_signed = 0;
    const double coarse = energyError(spin, 0.002, 8, SpinIntegrator::Euler, &coarse_signed);
    const double fine = energyError(spin, 0.001, 8, SpinIntegrator::Euler, &fine_signed);
    EXPECT_GT(coarse_signed, 0);
    EXPECT_GT(fine_signed, 0);
    EXPECT_GT(coarse / fine, 1.7);
    EXPECT_LT(coarse / fine, 2.3);
}

TEST(TorqueFreeSpin, SplittingIsSecondOrderWithABoundedEnergyError) {
    const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted({1, 2, 3}), kTilt * Vec3{1, 0.5, 0.3});
    auto largest = [&](double dt, double duration) {  // the largest energy error over the run
        Quat q;
        const double e0 = spin.energy(q);
        double worst = 0;
        for (int s = 0; s * dt < duration; ++s) {
            q = spin.step(q, dt, SpinIntegrator::Splitting);
            worst = std::max(worst, std::fabs(spin.energy(q) - e0) / e0);
        }
        return worst;
    };
    const double coarse = largest(0.02, 20), fine = largest(0.01, 20);
    EXPECT_GT(coarse / fine, 3.5);
    EXPECT_LT(coarse / fine, 4.5);
    // Over 50 times as long, the largest error is no larger: no drift.
    EXPECT_LT(largest(0.02, 1000), 1.05 * coarse);
}

TEST(TorqueFreeSpin, TheMomentumTheStateImpliesIsTheConstantOne) {
    const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted({1, 2, 3}), kTilt * Vec3{1, 0.5, 0.3});
    for (const SpinIntegrator integrator :
         {SpinIntegrator::Euler, SpinIntegrator::Rk4, SpinIntegrator::Exact, SpinIntegrator::Splitting}) {
        Quat q;
        for (int s = 0; s < 1000; ++s) q = spin.step(q, 0.01, integrator);
        const Vec3 h = spin.momentumOf(q, spin.omega(q));
        EXPECT_LT(length(h - spin.angularMomentum()), 1e-14 * length(spin.angularMomentum()));
        EXPECT_NEAR(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, 1e-15);
    }
}

TEST(TorqueFreeSpin, AboutAPrincipalAxisEveryIntegratorTurnsAtTheSpinRate) {
    // ω constant about a principal axis: the angle after time t is |ω| t.
    const Vec3 axis = kTilt * Vec3{0, 0, 1};
    const TorqueFreeSpin spin = TorqueFreeSpin::fromOmega(tilted({1, 2, 3}), axis * 2.0);
    for (const SpinIntegrator integrator : {SpinIntegrator::Rk4, SpinIntegrator::Exact, SpinIntegrator::Splitting}) {
        Quat q;
        for (int s = 0; s < 100; ++s) q = spin.step(q, 0.01, integrator);
        const Quat expected = axisAngle(axis, 2.0);  // 2 rad/s for 1 s
        const double d = std::fabs(q.x * expected.x + q.y * expected.y + q.z * expected.z + q.w * expected.w);
        EXPECT_NEAR(d, 1.0, 1e-13) << static_cast<int>(integrator);
    }
}

TEST(TorqueFreeSpin, AnInertiaThatIsNotPositiveIsRefused) {
    EXPECT_THROW(TorqueFreeSpin(diagonal({1, 0, 2}), Vec3{1, 0, 0}), Error);
    EXPECT_THROW(TorqueFreeSpin(diagonal({1, -1, 2}), Vec3{1, 0, 0}), Error);
}

}  // namespace
}  // namespace solidkit::sim
