// Soft bodies of point masses and springs (the talk Interaction With 3D
// Geometry, slides 60-69): every point has its own position and velocity,
// joined by springs whose topology need not be the visual mesh's.
//
// The three solvers, one step of size h each:
//  - Pbd (slide 63, position-based): positions predicted from the
//    velocities and gravity, then `iterations` passes over the springs, each
//    moving both ends toward the rest length (split by inverse mass; a
//    pinned point does not move), and the velocity taken from the move.
//    Never explodes; converges only as the passes allow.
//  - Explicit (slide 64): semi-implicit (symplectic) Euler, v += h M⁻¹ f(x, v),
//    then x += h v. Stable only below h ≈ 2 / ω_max, the stiffest mode's
//    frequency.
//  - Implicit (slides 65-69; Baraff and Witkin, "Large Steps in Cloth
//    Simulation", SIGGRAPH 1998): one linearised backward Euler step,
//    A Δv = b with A = M − h ∂f/∂v − h² ∂f/∂x and b = h (f + h ∂f/∂x v),
//    solved by conjugate gradients preconditioned by an aggregation
//    multigrid (spring_system.h), pinned points held by filtering (their
//    Δv components kept at 0: Baraff and Witkin §5.3). The spring Jacobian is slide 67's with r/|p| clamped to
//    at most 1, so that a compressed spring's matrix stays semi-definite.
//
// Forces: spring i pulls its ends with f = −k (|p| − r) p/|p| (p = x_a − x_b,
// on a), plus a damping force −c ((v_a − v_b)·p̂) p̂ along the spring, and
// gravity m g on every free point. A ground plane z = ground keeps points
// at or above it: a point below after a step is put back on it with its
// downward velocity removed (all three solvers, after the step).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/base/math.h"

namespace solidkit::sim {

struct Spring {
    uint32_t a = 0, b = 0;
    double rest = 0;       // rest length
    double stiffness = 0;  // k
    double damping = 0;    // c, along the spring
};

struct SoftBody {
    std::vector<Vec3> positions, velocities;
    std::vector<double> masses;  // each positive
    std::vector<bool> pinned;    // pinned points never move
    std::vector<Spring> springs;
    Vec3 gravity;
    std::optional<double> ground;  // the plane z = ground, when there is one
};

enum class SoftSolver { Pbd, Explicit, Implicit };

struct SoftStepOptions {
    SoftSolver solver = SoftSolver::Implicit;
    int iterations = 10;              // PBD passes
    double cg_tolerance = 1e-10;      // implicit: relative residual |r| / |b| at which CG stops
    int cg_max_iterations = 1000;
    int threads = 1;                  // implicit: for the largest products (0: one per core); the numbers do not depend on it
};

struct SoftStepReport {
    int cg_iterations = 0;
    double cg_residual = 0;  // |r| / |b| at the end (0 when b is 0)
};

// One step of size h. Throws Error{Usage} for a body whose arrays differ in
// size or whose springs name a point past its end.
SoftStepReport step(SoftBody& body, double h, const SoftStepOptions& options);

// Steps a body again and again: each step is the one step() takes (the same
// numbers), but what the implicit step builds from the body's springs and
// pins alone (the multigrid's aggregates at every level) and its buffers are
// kept from one step to the next, and built again only when the springs or
// pins change.
class SoftStepper {
public:
    explicit SoftStepper(SoftStepOptions options);
    ~SoftStepper();
    SoftStepper(SoftStepper&&) noexcept;
    SoftStepper& operator=(SoftStepper&&) noexcept;
    SoftStepReport step(SoftBody& body, double h);

    struct Cache;  // soft_body.cpp

private:
    SoftStepOptions options_;
    std::unique_ptr<Cache> cache_;
};

// Spring i's force on its end a (its end b gets the opposite), and its
// Jacobian ∂f_a/∂x_a (slide 67, r/|p| clamped to at most 1), for the
// positions given.
Vec3 springForce(const Spring& s, Vec3 xa, Vec3 xb, Vec3 va, Vec3 vb);
Mat3 springJacobian(const Spring& s, Vec3 xa, Vec3 xb);

// The net force on every point: springs, damping and gravity (pinned
// points included).
std::vector<Vec3> forces(const SoftBody& body);

// Energies: kinetic ½ Σ m v², spring ½ Σ k (|p| − r)², gravity −Σ m g·x.
struct SoftEnergy {
    double kinetic = 0, spring = 0, gravity = 0;
};
SoftEnergy energyOf(const SoftBody& body);

// The largest |(|p| − r)| / r over the springs (0 when there are none; NaN
// once a position is not finite).
double maxStretch(const SoftBody& body);

}  // namespace solidkit::sim
