// solidkit simulate: the talk's dynamics. `rigid`: a closed mesh spinning
// torque-free about its centre of mass (src/sim/rigid_spin.h); `soft`: a
// mesh as point masses on springs (src/sim/soft_body.h).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "command.h"
#include "progress.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "query_output.h"
#include "sim/rigid_spin.h"
#include "sim/soft_body.h"
#include "sim/spring_body.h"

namespace solidkit::cli {
namespace {

// What both modes take about time and output: --dt, --steps or --duration,
// --every and -o.
struct RunOptions {
    double dt = 0.01;
    std::optional<long long> steps;
    std::optional<double> duration;
    long long every = 1;
    std::string output;  // -o: the animation (glTF/GLB)
};

void addRunOptions(CLI::App& cmd, RunOptions& run, long long default_steps, const std::string& animation) {
    cmd.add_option("--dt", run.dt, "the time step")->check(CLI::PositiveNumber)->capture_default_str();
    auto* steps = cmd.add_option("--steps", run.steps, "steps to take (default " + std::to_string(default_steps) + ")")
                      ->check(CLI::PositiveNumber);
    auto* duration = cmd.add_option("--duration", run.duration, "time to run: duration / dt steps, rounded")
                         ->check(CLI::PositiveNumber);
    steps->excludes(duration);
    cmd.add_option("--every", run.every, "a line every K steps (0: the summary only)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd.add_option("-o,--output", run.output, "FILE.glb or .gltf: " + animation);
}

// The steps to take; Error{Usage} for a duration under one step, or an
// animation named anything but glTF (before anything runs).
long long stepCount(const RunOptions& run, long long default_steps, const std::string& command) {
    const long long steps = run.steps      ? *run.steps
                            : run.duration ? static_cast<long long>(std::llround(*run.duration / run.dt))
                                           : default_steps;
    if (steps < 1)
        throw Error(Errc::Usage, command + ": --duration " + std::to_string(*run.duration) + " is under one step of --dt " +
                                     std::to_string(run.dt) + "; give a longer --duration or a smaller --dt");
    if (!run.output.empty()) {
        const io::Format format = resolveOutputFormat(run.output, "");
        if (format != io::Format::Glb && format != io::Format::Gltf)
            throw Error(Errc::Usage, "-o " + run.output + ": the animation is glTF; give a name ending in .glb or .gltf");
    }
    return steps;
}

// The animation written (when -o asks), the summary line after the step
// lines, the warnings on stderr: the end of either mode.
int finishRun(const RunOptions& run, const Mesh& mesh, const io::WriteOptions& write, size_t frames, OutputBuffer& lines,
              io::Json last, const std::vector<std::string>& warnings) {
    if (!run.output.empty()) {
        const io::WriteReport written = io::writeMesh(mesh, run.output, write);
        last["output"] = io::Json{{"path", run.output},
                                  {"format", io::formatName(written.format)},
                                  {"frames", frames},
                                  {"dropped", written.dropped}};
    }
    last["warnings"] = warnings;
    lines.text(io::dumpJsonLine(last));
    printWarnings(warnings);
    writeOutput("-", lines.str());
    return kExitOk;
}

struct RigidOptions {
    InputOptions input;
    std::string omega;             // x,y,z: the initial angular velocity, world frame
    std::string angular_momentum;  // x,y,z: h, world frame
    std::optional<double> density;
    std::optional<double> mass;
    std::string integrator = "rk4";
    RunOptions run;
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
    if (!surface.solid) {
        const SurfaceFaults faults = surfaceFaults(surface.edges, surface.flipped_triangles);
        throw Error(Errc::Geometry, what + ": not a closed, consistently oriented surface (" + faults.counts +
                                        "); its inertia needs a solid: " + faults.fixes);
    }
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
    const RunOptions& run = options.run;
    const long long steps = stepCount(run, kDefaultSteps, "simulate rigid");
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
    // The animation's keyframes: every --every steps, or with --every 0 at
    // most 1000 evenly; and the last step.
    const long long key_every =
        run.every > 0 ? run.every : std::max<long long>(1, (steps + 999) / 1000);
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
            animation.times.push_back(static_cast<double>(step) * run.dt);
            animation.rotations.push_back(q);
        }
        if (run.every == 0 || step % run.every != 0) return;
        lines.text(io::dumpJsonLine(io::Json{{"step", step},
                                         {"t", static_cast<double>(step) * run.dt},
                                         {"quaternion", io::toJson(q)},
                                         {"omega", io::toJson(w)},
                                         {"omega_body", io::toJson(transpose(toMatrix(q)) * w)},
                                         {"kinetic_energy", energy},
                                         {"angular_momentum", momentum},
                                         {"energy_drift", energy_drift},
                                         {"momentum_drift", momentum_drift}}));
    };
    report(0);
    ProgressBar bar("simulate");
    const auto tick = bar.counter("rigid", static_cast<size_t>(steps), "steps");
    for (long long s = 1; s <= steps; ++s) {
        q = spin.step(q, run.dt, integrator);
        report(s);
        if (tick) tick(static_cast<size_t>(s));
    }
    bar.clear();

    io::Json summary{{"integrator", options.integrator},
                     {"dt", run.dt},
                     {"steps", steps},
                     {"duration", static_cast<double>(steps) * run.dt},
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
                  {"summary", std::move(summary)}};
    io::WriteOptions write;
    const size_t frames = animation.times.size();
    write.rotation_animation = std::move(animation);
    return finishRun(run, read.mesh, write, frames, lines, std::move(last), warnings);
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
    cmd->add_option("--integrator", options->integrator, "euler, rk4, exact or splitting")
        ->check(CLI::IsMember({"euler", "rk4", "exact", "splitting"}))
        ->capture_default_str();
    addRunOptions(*cmd, options->run, kDefaultSteps, "the mesh with its spin as a node animation (keyframes at the reported steps)");
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->footer(helpFooter("solidkit simulate rigid part.obj --omega 0,5,0.01 --dt 0.001 --duration 20 | tail -1 | jq .summary"));
    cmd->callback([options, &action] { action = [options] { return runRigid(*options); }; });
}

// ---- simulate soft ------------------------------------------------------------

struct SoftOptions {
    InputOptions input;
    std::string springs = "edges";  // edges | edges+bending | lattice
    std::optional<int> lattice_option;  // --lattice N
    int lattice = 8;                    // its value, or the default
    double k = 100;
    double damping = 0.1;
    double mass = 1;
    std::string solver = "implicit";
    int iterations = 10;
    int threads = 0;
    RunOptions run;
    std::string gravity = "0,0,-9.81";
    std::vector<std::string> pins;  // 'x<0.01', ...
    std::string pin_vertices;       // a file of vertex indices
    std::optional<double> ground;
    double weld_rel = kDefaultRelTol;
};

constexpr long long kDefaultSoftSteps = 100;

// --pin 'x<0.01': an axis, a comparison (<, <=, >, >=) and a number.
struct PinRule {
    int axis = 0;
    std::string op;
    double value = 0;
    bool holds(Vec3 p) const {
        const double c = p[axis];
        return op == "<" ? c < value : op == "<=" ? c <= value : op == ">" ? c > value : c >= value;
    }
};

PinRule parsePin(const std::string& text) {
    const std::string form = "give an axis, a comparison and a number, as 'x<0.01' or 'z>=1.5'";
    if (text.size() < 3 || (text[0] != 'x' && text[0] != 'y' && text[0] != 'z'))
        throw Error(Errc::Usage, "--pin " + text + ": not a rule; " + form);
    PinRule rule;
    rule.axis = text[0] - 'x';
    const size_t op_length = text[2] == '=' ? 2 : 1;
    rule.op = text.substr(1, op_length);
    if (rule.op != "<" && rule.op != "<=" && rule.op != ">" && rule.op != ">=")
        throw Error(Errc::Usage, "--pin " + text + ": \"" + rule.op + "\" is not a comparison; " + form);
    rule.value = parseNumbers(text.substr(1 + op_length), 1, "--pin", form)[0];
    return rule;
}

// The vertex indices of --pin-vertices: whitespace-separated, 0-based. Read
// through io's one input path, so that the file is an input of the command
// (no -o may replace it) and a missing one is named as every input is.
std::vector<uint32_t> readPinVertices(const std::string& path, size_t vertices) {
    std::istringstream in(io::readFileBytes(path));
    std::vector<uint32_t> out;
    std::string word;
    while (in >> word) {
        size_t used = 0;
        unsigned long long v = 0;
        try {
            v = std::stoull(word, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != word.size() || word[0] == '-' || v >= vertices)
            throw Error(Errc::InvalidInput, path + ": \"" + word + "\" is not a vertex index of the mesh (0 to " +
                                                std::to_string(vertices - 1) + "); give 0-based indices");
        out.push_back(static_cast<uint32_t>(v));
    }
    return out;
}

sim::SoftSolver solverNamed(const std::string& name) {
    if (name == "pbd") return sim::SoftSolver::Pbd;
    if (name == "explicit") return sim::SoftSolver::Explicit;
    return sim::SoftSolver::Implicit;
}

// The body: sim::meshBody on the mesh's own edges, or sim::latticeBody, a
// cube lattice that fills the mesh and carries it. What the command needs of
// either: the body, and where each mesh vertex is for the frames and pins.
struct MadeBody {
    sim::SoftBody body;
    std::vector<uint32_t> point_of;      // edges modes: per mesh vertex, its point
    std::optional<sim::LatticeBody> lattice;  // lattice mode (its body moved to `body`)
    size_t bending = 0;

    std::vector<Vec3> vertexPositions(size_t vertices) const {
        if (lattice) return sim::carriedPositions(*lattice, body.positions);
        std::vector<Vec3> out(vertices);
        for (size_t v = 0; v < vertices; ++v) out[v] = body.positions[point_of[v]];
        return out;
    }
    // A pinned vertex pins its point, or the points of its lattice cell that carry it.
    void pinVertex(size_t v) {
        if (!lattice) {
            body.pinned[point_of[v]] = true;
            return;
        }
        for (size_t c = 0; c < 8; ++c)
            if (lattice->weights[v][c] > 0) body.pinned[lattice->carrier[v][c]] = true;
    }
};

MadeBody makeBody(const Mesh& mesh, const SoftOptions& options) {
    sim::SpringOptions springs;
    springs.stiffness = options.k;
    springs.damping = options.damping;
    springs.mass = options.mass;
    springs.weld_tolerance = absoluteTolerance(bounds(mesh), options.weld_rel);
    MadeBody out;
    if (options.springs == "lattice") {
        out.lattice = sim::latticeBody(mesh, options.lattice, springs);
        out.body = std::move(out.lattice->body);
        out.lattice->body = {};
        return out;
    }
    sim::MeshBody made = sim::meshBody(mesh, options.springs == "edges+bending", springs);
    out.body = std::move(made.body);
    out.point_of = std::move(made.point_of);
    out.bending = made.bending;
    return out;
}

int runSoft(const SoftOptions& given) {
    SoftOptions options = given;
    if (options.lattice_option) {
        if (options.springs != "lattice")
            throw Error(Errc::Usage, "--lattice " + std::to_string(*options.lattice_option) + ": sizes a lattice, and --springs is " +
                                         options.springs + "; give --springs lattice with it, or leave it out");
        options.lattice = *options.lattice_option;
    }
    const RunOptions& run = options.run;
    const long long steps = stepCount(run, kDefaultSoftSteps, "simulate soft");
    std::vector<PinRule> rules;
    for (const std::string& text : options.pins) rules.push_back(parsePin(text));
    const Vec3 gravity = vectorOption(options.gravity, "--gravity");
    const io::ReadResult read = readInput(options.input, options.threads);
    const Mesh& mesh = read.mesh;
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, options.input.path + ": has no triangles; a soft body needs a surface for its springs");
    std::vector<std::string> warnings = read.report.warnings;
    MadeBody made = makeBody(mesh, options);
    sim::SoftBody& body = made.body;
    body.gravity = gravity;
    body.ground = options.ground;
    // --pin rules hold the body's points where they are (a lattice's own
    // points, which need not be vertices: 'z<0.01' on a mesh resting on
    // z = 0 takes the lattice's bottom layer, which lies a little below).
    for (size_t i = 0; i < body.positions.size(); ++i)
        for (const PinRule& rule : rules)
            if (rule.holds(body.positions[i])) body.pinned[i] = true;
    if (!options.pin_vertices.empty())
        for (uint32_t v : readPinVertices(options.pin_vertices, mesh.positions.size())) made.pinVertex(v);
    const size_t pinned = static_cast<size_t>(std::count(body.pinned.begin(), body.pinned.end(), true));
    if (!rules.empty() && pinned == 0) warnings.push_back("--pin: no point of the body matches; nothing is pinned");

    sim::SoftStepOptions step_options;
    step_options.solver = solverNamed(options.solver);
    step_options.iterations = options.iterations;
    step_options.threads = options.threads;
    const long long key_every = run.every > 0 ? run.every : std::max<long long>(1, (steps + 99) / 100);
    io::WriteOptions::MorphAnimation animation;
    auto frame = [&] { return made.vertexPositions(mesh.positions.size()); };

    OutputBuffer lines;
    const sim::SoftEnergy e0 = sim::energyOf(body);
    double max_stretch = 0;
    long long cg_total = 0;
    int cg_most = 0;
    double cg_worst = 0;
    sim::SoftStepReport last_report;
    auto report = [&](long long step) {
        const double stretch = sim::maxStretch(body);
        if (!(stretch <= max_stretch)) max_stretch = stretch;  // NaN once the body blows up
        if (step % key_every == 0 || step == steps) {
            animation.times.push_back(static_cast<double>(step) * run.dt);
            animation.frames.push_back(frame());
        }
        if (run.every == 0 || step % run.every != 0) return;
        const sim::SoftEnergy e = sim::energyOf(body);
        io::Json line{{"step", step},
                      {"t", static_cast<double>(step) * run.dt},
                      {"kinetic_energy", e.kinetic},
                      {"spring_energy", e.spring},
                      {"gravity_energy", e.gravity},
                      {"max_stretch", stretch}};
        if (step_options.solver == sim::SoftSolver::Implicit && step > 0) {
            line["cg_iterations"] = last_report.cg_iterations;
            line["cg_residual"] = last_report.cg_residual;
        }
        lines.text(io::dumpJsonLine(line));
    };
    report(0);
    sim::SoftStepper stepper(step_options);
    ProgressBar bar("simulate");
    const auto tick = bar.counter("soft", static_cast<size_t>(steps), "steps");
    for (long long s = 1; s <= steps; ++s) {
        last_report = stepper.step(body, run.dt);
        cg_total += last_report.cg_iterations;
        cg_most = std::max(cg_most, last_report.cg_iterations);
        cg_worst = std::max(cg_worst, last_report.cg_residual);
        report(s);
        if (tick) tick(static_cast<size_t>(s));
    }
    bar.clear();
    const sim::SoftEnergy e = sim::energyOf(body);
    bool finite = true;
    for (const Vec3& p : body.positions) finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    if (!finite)
        warnings.push_back("the simulation blew up (positions are no longer finite): " + options.solver +
                           " is unstable at this --dt; take a smaller --dt, or --solver implicit");
    io::Json summary{{"solver", options.solver},
                     {"springs", options.springs},
                     {"dt", run.dt},
                     {"steps", steps},
                     {"duration", static_cast<double>(steps) * run.dt},
                     {"points", body.positions.size()},
                     {"spring_count", body.springs.size()},
                     {"bending_springs", made.bending},
                     {"pinned", pinned},
                     {"mass", options.mass},
                     {"initial_energy", e0.kinetic + e0.spring + e0.gravity},
                     {"final_energy", e.kinetic + e.spring + e.gravity},
                     {"final_kinetic_energy", e.kinetic},
                     {"final_max_stretch", sim::maxStretch(body)},
                     {"max_stretch", max_stretch},
                     {"finite", finite}};
    if (made.lattice)
        summary["lattice"] = io::Json{{"points_along_longest_side", options.lattice},
                                      {"spacing", made.lattice->spacing},
                                      {"cells", {made.lattice->cells[0], made.lattice->cells[1], made.lattice->cells[2]}},
                                      {"kept_cells", made.lattice->kept_cells},
                                      {"edge_springs", made.lattice->edge_springs},
                                      {"face_diagonal_springs", made.lattice->face_springs},
                                      {"body_diagonal_springs", made.lattice->body_springs}};
    if (step_options.solver == sim::SoftSolver::Implicit)
        summary["cg"] = io::Json{{"iterations_per_step", static_cast<double>(cg_total) / static_cast<double>(steps)},
                                 {"most_iterations", cg_most},
                                 {"worst_residual", cg_worst}};
    io::Json last{{"solidkit", header("simulate soft")},
                  {"input", inputJson(options.input, read.report)},
                  {"units", "lengths in mesh units, time in the units of --dt, mass in the units of --mass; stiffness "
                            "in mass / time², energy in mass × length² / time²"},
                  {"summary", std::move(summary)}};
    io::WriteOptions write;
    const size_t frames = animation.times.size();
    write.morph_animation = std::move(animation);
    return finishRun(run, mesh, write, frames, lines, std::move(last), warnings);
}

void registerSoft(CLI::App& simulate, Action& action) {
    auto options = std::make_shared<SoftOptions>();
    CLI::App* cmd = simulate.add_subcommand(
        "soft", "A mesh as point masses on springs: position-based, explicit or implicit (Baraff-Witkin) steps");
    addInputOptions(*cmd, options->input);
    cmd->add_option("--springs", options->springs,
                    "edges (one spring per mesh edge), edges+bending (and one across each edge) or lattice (a cube "
                    "lattice that fills the mesh and carries it)")
        ->check(CLI::IsMember({"edges", "edges+bending", "lattice"}))
        ->capture_default_str();
    cmd->add_option("--lattice", options->lattice_option,
                    "--springs lattice: points along the bounding box's longest side (default 8; at most N^3 points)")
        ->check(CLI::Range(2, 256));
    cmd->add_option("--k", options->k, "spring stiffness (mass / time²)")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--damping", options->damping, "damping along each spring (mass / time)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--mass", options->mass, "total mass, lumped on the vertices by area (on a lattice's points by volume)")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--solver", options->solver, "pbd, explicit or implicit")
        ->check(CLI::IsMember({"pbd", "explicit", "implicit"}))
        ->capture_default_str();
    cmd->add_option("--iterations", options->iterations, "PBD passes over the springs a step")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    addThreadsOption(*cmd, options->threads, "threads for the implicit step's largest products");
    cmd->add_option("--gravity", options->gravity, "x,y,z: the acceleration of gravity")->capture_default_str();
    cmd->add_option("--pin", options->pins, "a rule on the rest position, as 'x<0.01' (<, <=, >, >=): matching vertices never move (repeatable)");
    cmd->add_option("--pin-vertices", options->pin_vertices, "a file of 0-based vertex indices to pin");
    cmd->add_option("--ground", options->ground, "the plane z = GROUND, which no point passes");
    addRunOptions(*cmd, options->run, kDefaultSoftSteps,
                  "the mesh with one morph target per reported step, stepped through by an animation");
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->footer(helpFooter("solidkit simulate soft cloth.obj --pin 'y>0.99' --springs edges+bending --k 500 --duration 2 -o cloth.glb"));
    cmd->callback([options, &action] { action = [options] { return runSoft(*options); }; });
}

}  // namespace

void registerSimulate(CLI::App& app, Action& action) {
    CLI::App* cmd = app.add_subcommand("simulate", "The talk's dynamics: a rigid body's torque-free spin, soft bodies on springs");
    cmd->require_subcommand(1);
    registerRigid(*cmd, action);
    registerSoft(*cmd, action);
}

}  // namespace solidkit::cli
