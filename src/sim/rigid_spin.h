// Torque-free spin of a rigid body about its centre of mass (the talk
// Interaction With 3D Geometry, slides 56-59).
//
// With no torque the angular momentum h (world frame) is constant, and the
// state is the orientation q alone: the rotation that takes the body from
// its pose at t = 0 to its pose at t. The inertia tensor I turns with the
// body, I(q) = R(q) I R(q)ᵀ, so the angular velocity is
// ω(q) = R(q) I⁻¹ R(q)ᵀ h (slide 57) and the kinetic energy ½ ω(q)·h.
// The exact motion keeps that energy; how well a step keeps it is what
// tells the integrators apart (slide 59).
//
// The integrators, each one step of size dt from q:
//  - Euler: q + ½ (ω(q), 0) q dt, renormalised (first order).
//  - Rk4: classical fourth-order Runge-Kutta on dq/dt = ½ (ω(q), 0) q,
//    ω recomputed from the constant h at every stage, renormalised once at
//    the end (fourth order).
//  - Exact: q turned by the rotation of ω(q) dt, (ω̂ sin(|ω| dt / 2),
//    cos(|ω| dt / 2)) q (slide 56): exact while ω is constant, which it is
//    only about a principal axis or for a symmetric body; first order
//    otherwise.
//  - Splitting: the Lie-Poisson splitting of McLachlan ("Explicit
//    Lie-Poisson integration and the Euler equations", Phys. Rev. Lett. 71,
//    1993): the energy is a sum of three terms L_i² / (2 I_i) over the
//    principal axes (L = the body-frame momentum), each term's flow is a
//    rotation about its own axis by L_i dt / I_i, exactly; the step is
//    their symmetric composition 1(dt/2) 2(dt/2) 3(dt) 2(dt/2) 1(dt/2).
//    Second order and symplectic: every sub-step is an exact rotation, and
//    the energy error stays bounded over any number of steps instead of
//    drifting.
// The constant h is every integrator's input, so the momentum the state
// implies, I(q) ω(q), equals h up to rounding in all four.
#pragma once

#include "core/base/math.h"

namespace solidkit::sim {

enum class SpinIntegrator { Euler, Rk4, Exact, Splitting };

class TorqueFreeSpin {
public:
    // `inertia`: about the centre of mass, in world axes at t = 0 (what
    // massprops reports), symmetric positive definite; `angular_momentum`:
    // h, world frame. Throws Error{Usage} when the inertia has an
    // eigenvalue that is not positive and finite.
    TorqueFreeSpin(const Mat3& inertia, Vec3 angular_momentum);

    // The body spinning at `omega` (world frame) at t = 0: h = I ω.
    static TorqueFreeSpin fromOmega(const Mat3& inertia, Vec3 omega);

    Vec3 angularMomentum() const { return h_; }
    Vec3 principalMoments() const { return moments_; }  // ascending
    Mat3 principalAxes() const { return axes_; }        // column k: the axis of moments[k], at t = 0

    Vec3 omega(Quat q) const;                // ω(q), world frame
    double energy(Quat q) const;             // ½ ω(q) · h
    Vec3 momentumOf(Quat q, Vec3 omega) const;  // I(q) ω: h again, to rounding, for ω = omega(q)

    // One step of `integrator` from q; the result is a unit quaternion.
    Quat step(Quat q, double dt, SpinIntegrator integrator) const;

private:
    Vec3 bodyPrincipal(Quat q) const;  // h in the principal axes of the body at q

    Vec3 h_;
    Vec3 moments_;
    Mat3 axes_;
};

// The quaternion of the rotation by `angle` about the unit `axis`.
Quat axisAngle(Vec3 axis, double angle);

// q / |q|.
Quat normalizedQuat(Quat q);

}  // namespace solidkit::sim
