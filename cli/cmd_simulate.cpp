// solidkit simulate: the talk's dynamics. `rigid`: a closed mesh spinning
// torque-free about its centre of mass (src/sim/rigid_spin.h).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "query_output.h"
#include "sim/rigid_spin.h"

namespace solidkit::cli {
namespace {

struct RigidOptions {
    InputOptions input;
    std::string omega;             // x,y,z: the initial angular velocity, world frame
    std::string angular_momentum;  // x,y,z: h, world frame
    std::optional<double> density;
    std::optional<double> mass;
    double dt = 0.01;
    std::optional<long long> steps;
    std::optional<double> duration;
    std::string integrator = "rk4";
    long long every = 1;
    std::string output;  // -o: the animation (glTF/GLB)
    double weld_rel = kDefaultRelTol;
};

constexpr long long kDefaultSteps = 1000;

sim::SpinIntegrator integratorNamed(const std::string& name) {
    if (name == "euler") return sim::SpinIntegrator::Euler;
    if (name == "exact") return sim::SpinIntegrator::Exact;
    if (name == "splitting") return sim::SpinIntegrator::Splitting;
    return sim::SpinIntegrator::Rk4;
}

Vec3 vectorOption(const std::string& text, const std::string& option) {
    const std::vector<double> v = parseNumbers(text, 3, option, "x,y,z");
    return {v[0], v[1], v[2]};
}

// The body's mass properties, by the code massprops runs; a surface that is
// not a closed, consistently oriented one has no inertia to spin with.
MassProperties bodyOf(const Mesh& mesh, const RigidOptions& options, std::vector<std::string>& warnings) {
    const std::string& what = options.input.path;
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, what + ": has no triangles; a spinning body needs a closed surface");
    const Weld weld = weldPositions(mesh.positions, absoluteTolerance(bounds(mesh), options.weld_rel));
    const SolidSurface surface = solidSurface(mesh.positions, mesh.triangles, weld);
    if (!surface.solid)
        throw Error(Errc::Geometry, what + ": not a closed, consistently oriented surface (" +
                                        std::to_string(surface.edges.boundary_edges) + " boundary edges, " +
                                        std::to_string(surface.edges.nonmanifold_edges) + " non-manifold edges, " +
                                        std::to_string(surface.flipped_triangles) +
                                        " flipped triangles); its inertia needs a solid: solidkit check says "
                                        "where, and check --fix mends what it can");
    const SolidMass solid = solidMassProperties(mesh.positions, mesh.triangles, 1.0);
    if (!solid.outward)
        warnings.push_back(what + ": the surface is inside-out (negative signed volume); the body is the solid it bounds");
    const double density = options.mass ? *options.mass / solid.properties.volume : options.density.value_or(1.0);
    return withDensity(solid.properties, density);
}

// Where the spin ends: the principal axis nearest the body-frame ω (0 the
// smallest moment, 2 the largest), and the angle to it in degrees.
io::Json nearestAxis(const sim::TorqueFreeSpin& spin, Quat q) {
    const Vec3 w = spin.omega(q);
    const double rate = length(w);
    if (!(rate > 0)) return nullptr;
    const Mat3 r = toMatrix(q), axes = spin.principalAxes();
    int best = 0;
    double best_cos = -1;
    for (int k = 0; k < 3; ++k) {
        const Vec3 axis = r * Vec3{axes[0][k], axes[1][k], axes[2][k]};
        const double c = std::fabs(dot(axis, w)) / rate;
        if (c > best_cos) best_cos = c, best = k;
    }
    return io::Json{{"axis", best},
                    {"moment", spin.principalMoments()[best]},
                    {"angle_degrees", std::acos(std::min(1.0, best_cos)) * 180 / 3.14159265358979323846}};
}

int runRigid(const RigidOptions& options) {
    if (options.omega.empty() == options.angular_momentum.empty())
        throw Error(Errc::Usage, "simulate rigid: no spin given; give --omega x,y,z or --angular-momentum x,y,z");
    const long long steps = options.steps   ? *options.steps
                            : options.duration ? static_cast<long long>(std::llround(*options.duration / options.dt))
                                               : kDefaultSteps;
    if (steps < 1)
        throw Error(Errc::Usage, "simulate rigid: --duration " + std::to_string(*options.duration) + " is under one step of --dt " +
                                     std::to_string(options.dt) + "; give a longer --duration or a smaller --dt");
    const io::ReadResult read = readInput(options.input);
    std::vector<std::string> warnings = read.report.warnings;
    const MassProperties body = bodyOf(read.mesh, options, warnings);
    const sim::TorqueFreeSpin spin =
        options.omega.empty() ? sim::TorqueFreeSpin(body.inertia, vectorOption(options.angular_momentum, "--angular-momentum"))
                              : sim::TorqueFreeSpin::fromOmega(body.inertia, vectorOption(options.omega, "--omega"));
    const sim::SpinIntegrator integrator = integratorNamed(options.integrator);

    const double e0 = spin.energy(Quat{});
    const double h0 = length(spin.angularMomentum());
    auto relative = [](double value, double reference) {
        return reference > 0 ? (value - reference) / reference : value - reference;
    };
    if (!options.output.empty()) {
        const io::Format format = resolveOutputFormat(options.output, "");
        if (format != io::Format::Glb && format != io::Format::Gltf)
            throw Error(Errc::Usage, "-o " + options.output + ": the animation is glTF; give a name ending in .glb or .gltf");
    }
    // The animation's keyframes: every --every steps, or with --every 0 at
    // most 1000 evenly; and the last step.
    const long long key_every =
        options.every > 0 ? options.every : std::max<long long>(1, (steps + 999) / 1000);
    io::WriteOptions::RotationAnimation animation;
    animation.pivot = body.center_of_mass;

    OutputBuffer lines;
    double max_energy_drift = 0, max_momentum_drift = 0, energy_drift = 0, momentum_drift = 0;
    Quat q;
    auto report = [&](long long step) {
        const Vec3 w = spin.omega(q);
        const double energy = 0.5 * dot(w, spin.angularMomentum());
        const double momentum = length(spin.momentumOf(q, w));
        energy_drift = relative(energy, e0);
        momentum_drift = relative(momentum, h0);
        max_energy_drift = std::max(max_energy_drift, std::fabs(energy_drift));
        max_momentum_drift = std::max(max_momentum_drift, std::fabs(momentum_drift));
        if (step % key_every == 0 || step == steps) {
            animation.times.push_back(static_cast<double>(step) * options.dt);
            animation.rotations.push_back(q);
        }
        if (options.every == 0 || step % options.every != 0) return;
        lines.text(io::dumpJsonLine(io::Json{{"step", step},
                                         {"t", static_cast<double>(step) * options.dt},
                                         {"quaternion", io::toJson(q)},
                                         {"omega", io::toJson(w)},
                                         {"omega_body", io::toJson(transpose(toMatrix(q)) * w)},
                                         {"kinetic_energy", energy},
                                         {"angular_momentum", momentum},
                                         {"energy_drift", energy_drift},
                                         {"momentum_drift", momentum_drift}}));
    };
    report(0);
    for (long long s = 1; s <= steps; ++s) {
        q = spin.step(q, options.dt, integrator);
        report(s);
    }

    io::Json summary{{"integrator", options.integrator},
                     {"dt", options.dt},
                     {"steps", steps},
                     {"duration", static_cast<double>(steps) * options.dt},
                     {"mass", body.mass},
                     {"center_of_mass", io::toJson(body.center_of_mass)},
                     {"principal_moments", io::toJson(spin.principalMoments())},
                     {"principal_axes", io::toJson(spin.principalAxes())},  // column k: moment k's axis, mesh coordinates
                     {"angular_momentum", io::toJson(spin.angularMomentum())},
                     {"initial_omega", io::toJson(spin.omega(Quat{}))},
                     {"kinetic_energy", e0},
                     {"final_quaternion", io::toJson(q)},
                     {"final_omega", io::toJson(spin.omega(q))},
                     {"final_energy_drift", energy_drift},
                     {"max_energy_drift", max_energy_drift},
                     {"final_momentum_drift", momentum_drift},
                     {"max_momentum_drift", max_momentum_drift},
                     {"initial_axis", nearestAxis(spin, Quat{})},
                     {"final_axis", nearestAxis(spin, q)}};
    io::Json last{{"solidkit", header("simulate rigid")},
                  {"input", inputJson(options.input, read.report)},
                  {"units", "lengths in mesh units, time in the units of --dt, angles in radians; mass = density × "
                            "volume; energy in mass × length² / time²"},
                  {"summary", std::move(summary)},
                  {"warnings", warnings}};
    if (!options.output.empty()) {
        io::WriteOptions write;
        write.rotation_animation = std::move(animation);
        const io::WriteReport written = io::writeMesh(read.mesh, options.output, write);
        last["output"] = io::Json{{"path", options.output},
                                  {"format", io::formatName(written.format)},
                                  {"keyframes", write.rotation_animation->times.size()},
                                  {"dropped", written.dropped}};
    }
    lines.text(io::dumpJsonLine(last));
    printWarnings(warnings);
    writeOutput("-", lines.str());
    return kExitOk;
}

void registerRigid(CLI::App& simulate, Action& action) {
    auto options = std::make_shared<RigidOptions>();
    CLI::App* cmd = simulate.add_subcommand(
        "rigid", "A closed mesh spinning with no torque about its centre of mass: Euler, RK4, the exact-rotation step "
                 "or a symplectic splitting");
    addInputOptions(*cmd, options->input);
    auto* omega = cmd->add_option("--omega", options->omega, "x,y,z: the angular velocity at t = 0, world frame (rad per unit time)");
    auto* momentum = cmd->add_option("--angular-momentum", options->angular_momentum,
                                     "x,y,z: the angular momentum, world frame (constant: no torque)");
    omega->excludes(momentum);
    auto* density = cmd->add_option("--density", options->density, "mass per unit volume (default 1)")->check(CLI::PositiveNumber);
    auto* mass = cmd->add_option("--mass", options->mass, "total mass; the density follows from the volume")->check(CLI::PositiveNumber);
    density->excludes(mass);
    cmd->add_option("--dt", options->dt, "the time step")->check(CLI::PositiveNumber)->capture_default_str();
    auto* steps = cmd->add_option("--steps", options->steps, "steps to take (default 1000)")->check(CLI::PositiveNumber);
    auto* duration = cmd->add_option("--duration", options->duration, "time to run: duration / dt steps, rounded")
                         ->check(CLI::PositiveNumber);
    steps->excludes(duration);
    cmd->add_option("--integrator", options->integrator, "euler, rk4, exact or splitting")
        ->check(CLI::IsMember({"euler", "rk4", "exact", "splitting"}))
        ->capture_default_str();
    cmd->add_option("--every", options->every, "a line every K steps (0: the summary only)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("-o,--output", options->output,
                    "FILE.glb or .gltf: the mesh with its spin as a node animation (keyframes at the reported steps)");
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->footer(helpFooter("solidkit simulate rigid part.obj --omega 0,5,0.01 --dt 0.001 --duration 20 | tail -1 | jq .summary"));
    cmd->callback([options, &action] { action = [options] { return runRigid(*options); }; });
}

}  // namespace

void registerSimulate(CLI::App& app, Action& action) {
    CLI::App* cmd = app.add_subcommand("simulate", "The talk's dynamics: a rigid body's torque-free spin");
    cmd->require_subcommand(1);
    registerRigid(*cmd, action);
}

}  // namespace solidkit::cli
