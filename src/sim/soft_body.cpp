// Soft bodies: spring forces and their Jacobian, and the three steps.
#include "sim/soft_body.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "core/base/error.h"
#include "sim/spring_system.h"

namespace solidkit::sim {
namespace {

Mat3 outer(Vec3 a, Vec3 b) {
    return Mat3{{{{a.x * b.x, a.x * b.y, a.x * b.z}, {a.y * b.x, a.y * b.y, a.y * b.z}, {a.z * b.x, a.z * b.y, a.z * b.z}}}};
}

Mat3 identity() { return Mat3{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }

Mat3 scaled(const Mat3& m, double s) {
    Mat3 out = m;
    for (auto& row : out.m)
        for (double& x : row) x *= s;
    return out;
}

void checkBody(const SoftBody& body) {
    const size_t n = body.positions.size();
    if (body.velocities.size() != n || body.masses.size() != n || body.pinned.size() != n)
        throw Error(Errc::Usage, "a soft body needs as many velocities, masses and pin flags as positions; this one has " +
                                     std::to_string(n) + " positions, " + std::to_string(body.velocities.size()) +
                                     " velocities, " + std::to_string(body.masses.size()) + " masses and " +
                                     std::to_string(body.pinned.size()) + " pin flags");
    for (const Spring& s : body.springs)
        if (s.a >= n || s.b >= n || s.a == s.b)
            throw Error(Errc::Usage, "a spring joins points " + std::to_string(s.a) + " and " + std::to_string(s.b) +
                                         " of a body of " + std::to_string(n) + "; it needs two distinct points of it");
}

double dotAll(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += dot(a[i], b[i]);
    return s;
}

void keepOnTheGround(SoftBody& body) {
    if (!body.ground) return;
    for (size_t i = 0; i < body.positions.size(); ++i) {
        if (body.pinned[i] || !(body.positions[i].z < *body.ground)) continue;
        body.positions[i].z = *body.ground;
        body.velocities[i].z = std::max(0.0, body.velocities[i].z);
    }
}

void explicitStep(SoftBody& body, double h) {
    const std::vector<Vec3> f = forces(body);
    for (size_t i = 0; i < body.positions.size(); ++i) {
        if (body.pinned[i]) continue;
        body.velocities[i] += f[i] * (h / body.masses[i]);
        body.positions[i] += body.velocities[i] * h;
    }
}

void pbdStep(SoftBody& body, double h, int iterations) {
    const size_t n = body.positions.size();
    std::vector<Vec3> predicted = body.positions;
    std::vector<double> inverse(n);
    for (size_t i = 0; i < n; ++i) {
        inverse[i] = body.pinned[i] ? 0.0 : 1.0 / body.masses[i];
        if (body.pinned[i]) continue;
        body.velocities[i] += body.gravity * h;
        predicted[i] += body.velocities[i] * h;
    }
    for (int pass = 0; pass < iterations; ++pass)
        for (const Spring& s : body.springs) {
            const double wa = inverse[s.a], wb = inverse[s.b];
            if (!(wa + wb > 0)) continue;
            const Vec3 p = predicted[s.a] - predicted[s.b];
            const double len = length(p);
            if (!(len > 0)) continue;
            const Vec3 move = p * ((len - s.rest) / (len * (wa + wb)));
            predicted[s.a] -= move * wa;
            predicted[s.b] += move * wb;
        }
    for (size_t i = 0; i < n; ++i) {
        if (body.pinned[i]) continue;
        body.velocities[i] = (predicted[i] - body.positions[i]) / h;
        body.positions[i] = predicted[i];
    }
}

}  // namespace

// What SoftStepper keeps between implicit steps: the multigrid (its shape is
// the springs' and pins'), and the step's vectors.
struct SoftStepper::Cache {
    SpringSystem system;
    std::optional<SpringMultigrid> multigrid;
    std::vector<Vec3> dv, r, z, d, q;
};

namespace {

SoftStepReport implicitStep(SoftBody& body, double h, const SoftStepOptions& options, SoftStepper::Cache& cache) {
    const size_t n = body.positions.size();
    // Per spring the block S = −h ∂f_a/∂v_a − h² ∂f_a/∂x_a: A's blocks are
    // M + Σ S at (a, a) and (b, b), −S at (a, b) and (b, a) (spring_system.h).
    SpringSystem& system = cache.system;
    system.masses = body.masses;
    system.fixed.assign(n, 0);
    for (size_t i = 0; i < n; ++i) system.fixed[i] = body.pinned[i] ? 1 : 0;
    system.ends.resize(body.springs.size());
    system.blocks.resize(body.springs.size());
    std::vector<Vec3> b = forces(body);  // becomes h (f + h ∂f/∂x v)
    for (size_t k = 0; k < body.springs.size(); ++k) {
        const Spring& s = body.springs[k];
        const Vec3 xa = body.positions[s.a], xb = body.positions[s.b];
        const Mat3 jx = springJacobian(s, xa, xb);
        const Vec3 p = xa - xb;
        const double len = length(p);
        const Vec3 u = len > 0 ? p / len : Vec3{};
        const Mat3 jv = scaled(outer(u, u), -s.damping);
        system.ends[k] = {s.a, s.b};
        system.blocks[k] = scaled(jv, -h) + scaled(jx, -h * h);
        const Vec3 jv_rel = jx * (body.velocities[s.a] - body.velocities[s.b]);
        b[s.a] += jv_rel * h;
        b[s.b] -= jv_rel * h;
    }
    for (Vec3& x : b) x = x * h;

    auto filter = [&](std::vector<Vec3>& v) {
        for (size_t i = 0; i < n; ++i)
            if (body.pinned[i]) v[i] = {};
    };
    // The preconditioner: one W-cycle of the aggregation multigrid, its
    // aggregates kept while the springs and pins stay.
    if (cache.multigrid && cache.multigrid->sameShape(system))
        cache.multigrid->refresh(system);
    else
        cache.multigrid.emplace(system, options.threads);
    const SpringMultigrid& multigrid = *cache.multigrid;
    auto multiply = [&](const std::vector<Vec3>& x, std::vector<Vec3>& y) { multigrid.multiply(x, y); };
    auto precondition = [&](const std::vector<Vec3>& r, std::vector<Vec3>& z) { multigrid.apply(r, z); };

    filter(b);
    std::vector<Vec3>&dv = cache.dv, &r = cache.r, &z = cache.z, &d = cache.d, &q = cache.q;
    dv.assign(n, Vec3{});
    r = b;
    z.assign(n, Vec3{});
    d.assign(n, Vec3{});
    q.assign(n, Vec3{});
    const double b_norm = std::sqrt(dotAll(b, b));
    SoftStepReport report;
    if (b_norm > 0) {
        precondition(r, z);
        d = z;
        double delta = dotAll(r, z);
        double r_norm = b_norm;
        while (report.cg_iterations < options.cg_max_iterations && r_norm > options.cg_tolerance * b_norm) {
            multiply(d, q);
            const double dq = dotAll(d, q);
            if (!(dq > 0)) break;  // A is positive definite on the free points; rounding has the last word
            const double alpha = delta / dq;
            for (size_t i = 0; i < n; ++i) {
                dv[i] += d[i] * alpha;
                r[i] -= q[i] * alpha;
            }
            ++report.cg_iterations;
            r_norm = std::sqrt(dotAll(r, r));
            precondition(r, z);
            const double delta_next = dotAll(r, z);
            for (size_t i = 0; i < n; ++i) d[i] = z[i] + d[i] * (delta_next / delta);
            delta = delta_next;
        }
        report.cg_residual = r_norm / b_norm;
    }
    for (size_t i = 0; i < n; ++i) {
        if (body.pinned[i]) continue;
        body.velocities[i] += dv[i];
        body.positions[i] += body.velocities[i] * h;
    }
    return report;
}

}  // namespace

Vec3 springForce(const Spring& s, Vec3 xa, Vec3 xb, Vec3 va, Vec3 vb) {
    const Vec3 p = xa - xb;
    const double len = length(p);
    if (!(len > 0)) return {};
    const Vec3 u = p / len;
    return u * (-s.stiffness * (len - s.rest) - s.damping * dot(va - vb, u));
}

Mat3 springJacobian(const Spring& s, Vec3 xa, Vec3 xb) {
    const Vec3 p = xa - xb;
    const double pp = dot(p, p);
    if (!(pp > 0)) return {};
    const Mat3 projection = scaled(outer(p, p), 1 / pp);
    const double ratio = std::min(1.0, s.rest / std::sqrt(pp));  // clamped: no negative stiffness in compression
    Mat3 rest_part = identity();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rest_part[i][j] = (rest_part[i][j] - projection[i][j]) * (1 - ratio);
    return scaled(projection + rest_part, -s.stiffness);
}

std::vector<Vec3> forces(const SoftBody& body) {
    std::vector<Vec3> f(body.positions.size());
    for (size_t i = 0; i < f.size(); ++i)
        if (!body.pinned[i]) f[i] = body.gravity * body.masses[i];
    for (const Spring& s : body.springs) {
        const Vec3 fa = springForce(s, body.positions[s.a], body.positions[s.b], body.velocities[s.a], body.velocities[s.b]);
        f[s.a] += fa;
        f[s.b] -= fa;
    }
    return f;
}

SoftStepReport step(SoftBody& body, double h, const SoftStepOptions& options) { return SoftStepper(options).step(body, h); }

SoftStepper::SoftStepper(SoftStepOptions options) : options_(options), cache_(std::make_unique<Cache>()) {}
SoftStepper::~SoftStepper() = default;
SoftStepper::SoftStepper(SoftStepper&&) noexcept = default;
SoftStepper& SoftStepper::operator=(SoftStepper&&) noexcept = default;

SoftStepReport SoftStepper::step(SoftBody& body, double h) {
    checkBody(body);
    for (size_t i = 0; i < body.positions.size(); ++i)
        if (body.pinned[i]) body.velocities[i] = {};
    SoftStepReport report;
    switch (options_.solver) {
        case SoftSolver::Pbd: pbdStep(body, h, options_.iterations); break;
        case SoftSolver::Explicit: explicitStep(body, h); break;
        case SoftSolver::Implicit: report = implicitStep(body, h, options_, *cache_); break;
    }
    keepOnTheGround(body);
    return report;
}

SoftEnergy energyOf(const SoftBody& body) {
    SoftEnergy e;
    for (size_t i = 0; i < body.positions.size(); ++i) {
        e.kinetic += 0.5 * body.masses[i] * dot(body.velocities[i], body.velocities[i]);
        e.gravity -= body.masses[i] * dot(body.gravity, body.positions[i]);
    }
    for (const Spring& s : body.springs) {
        const double stretch = length(body.positions[s.a] - body.positions[s.b]) - s.rest;
        e.spring += 0.5 * s.stiffness * stretch * stretch;
    }
    return e;
}

double maxStretch(const SoftBody& body) {
    double worst = 0;
    for (const Spring& s : body.springs) {
        if (!(s.rest > 0)) continue;
        const double stretch = std::fabs(length(body.positions[s.a] - body.positions[s.b]) - s.rest) / s.rest;
        if (!(stretch <= worst)) worst = stretch;  // a NaN (a body that blew up) stays NaN
    }
    return worst;
}

}  // namespace solidkit::sim
