// Torque-free spin: ω from the constant momentum, and the four steps.
#include "sim/rigid_spin.h"

#include <cmath>
#include <string>

#include "core/base/error.h"
#include "core/mass/symmetric_eigen.h"

namespace solidkit::sim {
namespace {

Quat scaled(Quat q, double s) { return {q.x * s, q.y * s, q.z * s, q.w * s}; }
Quat sum(Quat a, Quat b) { return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w}; }

// dq/dt = ½ (ω, 0) q.
Quat derivative(const TorqueFreeSpin& spin, Quat q) {
    const Vec3 w = spin.omega(q);
    return scaled(Quat{w.x, w.y, w.z, 0} * q, 0.5);
}

Vec3 column(const Mat3& m, int c) { return {m[0][c], m[1][c], m[2][c]}; }

}  // namespace

Quat axisAngle(Vec3 axis, double angle) {
    const double s = std::sin(angle / 2);
    return {axis.x * s, axis.y * s, axis.z * s, std::cos(angle / 2)};
}

Quat normalizedQuat(Quat q) {
    const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return n > 0 ? scaled(q, 1 / n) : Quat{};
}

TorqueFreeSpin::TorqueFreeSpin(const Mat3& inertia, Vec3 angular_momentum) : h_(angular_momentum) {
    const SymmetricEigen e = symmetricEigen(inertia);
    for (int k = 0; k < 3; ++k)
        if (!(e.values[k] > 0) || !std::isfinite(e.values[k]))
            throw Error(Errc::Usage, "a spinning body needs an inertia tensor with positive principal moments; this "
                                     "one has " + std::to_string(e.values[k]));
    moments_ = e.values;
    axes_ = e.vectors;
}

TorqueFreeSpin TorqueFreeSpin::fromOmega(const Mat3& inertia, Vec3 omega) {
    return TorqueFreeSpin(inertia, inertia * omega);
}

Vec3 TorqueFreeSpin::bodyPrincipal(Quat q) const { return transpose(axes_) * (transpose(toMatrix(q)) * h_); }

Vec3 TorqueFreeSpin::omega(Quat q) const {
    const Vec3 l = bodyPrincipal(q);
    const Vec3 w{l.x / moments_.x, l.y / moments_.y, l.z / moments_.z};
    return toMatrix(q) * (axes_ * w);
}

double TorqueFreeSpin::energy(Quat q) const { return 0.5 * dot(omega(q), h_); }

Vec3 TorqueFreeSpin::momentumOf(Quat q, Vec3 w) const {
    const Mat3 r = toMatrix(q);
    const Vec3 p = transpose(axes_) * (transpose(r) * w);  // ω in the body's principal axes
    return r * (axes_ * Vec3{moments_.x * p.x, moments_.y * p.y, moments_.z * p.z});
}

Quat TorqueFreeSpin::step(Quat q, double dt, SpinIntegrator integrator) const {
    switch (integrator) {
        case SpinIntegrator::Euler: return normalizedQuat(sum(q, scaled(derivative(*this, q), dt)));
        case SpinIntegrator::Rk4: {
            const Quat k1 = derivative(*this, q);
            const Quat k2 = derivative(*this, sum(q, scaled(k1, dt / 2)));
            const Quat k3 = derivative(*this, sum(q, scaled(k2, dt / 2)));
            const Quat k4 = derivative(*this, sum(q, scaled(k3, dt)));
            const Quat slope = sum(sum(k1, scaled(k2, 2)), sum(scaled(k3, 2), k4));
            return normalizedQuat(sum(q, scaled(slope, dt / 6)));
        }
        case SpinIntegrator::Exact: {
            const Vec3 w = omega(q);
            const double rate = length(w);
            if (!(rate > 0)) return q;
            return normalizedQuat(axisAngle(w / rate, rate * dt) * q);
        }
        case SpinIntegrator::Splitting: {
            // Each sub-flow turns the body about its principal axis k (a
            // body-frame rotation: multiplied on the right) by L_k t / I_k.
            auto turn = [&](int k, double t) {
                const double l = bodyPrincipal(q)[k];
                q = normalizedQuat(q * axisAngle(column(axes_, k), l * t / moments_[k]));
            };
            turn(0, dt / 2);
            turn(1, dt / 2);
            turn(2, dt);
            turn(1, dt / 2);
            turn(0, dt / 2);
            return q;
        }
    }
    return q;
}

}  // namespace solidkit::sim
