// solidkit_simulate_bench: the soft-body solvers on a square cloth, for
// bench/simulate.sh.
//
//   solidkit_simulate_bench --cloth N [--steps S] [--dt DT] [--k K] [--damping C] [--repeat R]
//                           [--cg-tolerance TOL] [--threads T] --state OUT.json
//
// The cloth: an N x N grid of points over the unit square in the plane
// z = 0, two triangles a cell, as `solidkit simulate soft --springs
// edges+bending` makes its body (sim::meshBody: mass 1 lumped by area,
// springs on the edges and across them), pinned at its two corners at y = 1,
// under gravity (0, 0, -9.81): it swings down from flat. Defaults: N 100
// (10,000 points, 59,202 springs), S 10 steps of DT 0.01, K 1000, C 0.1.
//
// Timed, each from the same start, once untimed (warm-up) and then R times
// (default 5): S implicit steps (the Baraff-Witkin step, CG to its default
// relative residual 1e-10), and S steps of pbd (10 passes) and explicit at
// the same DT; reported per step (the median pass over S), with each
// solver's energy drift over the S steps ((E - E0) over the cloth's weight
// times its size, gravity's energy included; E0 is 0) and its largest
// stretch at the end. OUT.json gets the start
// (points, masses, pins, springs, gravity, DT, S) and the implicit run's
// positions after S steps, for simulate_scipy.py to take the same steps and
// compare. One JSON line on stdout. No time is asserted anywhere.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "sim/soft_body.h"
#include "sim/spring_body.h"

namespace {

using solidkit::Vec3;
using Json = nlohmann::ordered_json;
namespace sim = solidkit::sim;

solidkit::Mesh cloth(int n) {
    solidkit::Mesh m;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) m.positions.push_back({double(i) / (n - 1), double(j) / (n - 1), 0});
    auto at = [n](int i, int j) { return static_cast<uint32_t>(i + n * j); };
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

double total(const sim::SoftEnergy& e) { return e.kinetic + e.spring + e.gravity; }

int usage() {
    std::fprintf(stderr,
                 "usage: solidkit_simulate_bench --cloth N [--steps S] [--dt DT] [--k K] [--damping C] [--repeat R] "
                 "[--cg-tolerance TOL] [--threads T] --state OUT.json\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int n = 100, steps = 10, repeat = 5, threads = 1;
    double dt = 0.01, k = 1000, damping = 0.1, cg_tolerance = sim::SoftStepOptions{}.cg_tolerance;
    std::string state_path;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i + 1 >= argc) return usage();
        if (arg == "--cloth") n = std::atoi(argv[++i]);
        else if (arg == "--steps") steps = std::atoi(argv[++i]);
        else if (arg == "--dt") dt = std::atof(argv[++i]);
        else if (arg == "--k") k = std::atof(argv[++i]);
        else if (arg == "--damping") damping = std::atof(argv[++i]);
        else if (arg == "--repeat") repeat = std::atoi(argv[++i]);
        else if (arg == "--cg-tolerance") cg_tolerance = std::atof(argv[++i]);
        else if (arg == "--threads") threads = std::atoi(argv[++i]);
        else if (arg == "--state") state_path = argv[++i];
        else return usage();
    }
    if (n < 2 || steps < 1 || repeat < 1 || !(dt > 0) || state_path.empty()) return usage();

    sim::SpringOptions springs;
    springs.stiffness = k;
    springs.damping = damping;
    const solidkit::Mesh mesh = cloth(n);
    sim::MeshBody made = sim::meshBody(mesh, true, springs);
    sim::SoftBody start = std::move(made.body);
    start.gravity = {0, 0, -9.81};
    start.pinned[static_cast<size_t>(n * (n - 1))] = true;  // (0, 1, 0)
    start.pinned[static_cast<size_t>(n * n - 1)] = true;    // (1, 1, 0)

    Json line{{"tool", "solidkit"}, {"cloth", n},       {"points", start.positions.size()},
              {"springs", start.springs.size()}, {"bending", made.bending}, {"dt", dt},
              {"steps", steps}, {"k", k}, {"damping", damping}, {"threads", threads}, {"cg_tolerance", cg_tolerance}};
    sim::SoftBody implicit_end;
    for (const sim::SoftSolver solver : {sim::SoftSolver::Implicit, sim::SoftSolver::Pbd, sim::SoftSolver::Explicit}) {
        sim::SoftStepOptions options;
        options.solver = solver;
        options.cg_tolerance = cg_tolerance;
        options.threads = threads;
        sim::SoftBody body;
        long long cg = 0;
        const double s = solidkit::bench::medianTime(
            [&] {
                body = start;
                cg = 0;
                sim::SoftStepper stepper(options);
                for (int i = 0; i < steps; ++i) cg += stepper.step(body, dt).cg_iterations;
            },
            repeat);
        // The drift over the cloth's weight times its size (1): E0 is 0, as it
        // starts at rest and flat at z = 0.
        double weight = 0;
        for (double m : start.masses) weight += m * length(start.gravity);
        const double e0 = total(sim::energyOf(start)), e = total(sim::energyOf(body));
        const char* name = solver == sim::SoftSolver::Implicit ? "implicit" : solver == sim::SoftSolver::Pbd ? "pbd" : "explicit";
        Json result{{"ms_per_step", 1e3 * s / steps},
                    {"energy_drift", (e - e0) / weight},
                    {"max_stretch", sim::maxStretch(body)}};
        if (solver == sim::SoftSolver::Implicit) {
            result["cg_iterations_per_step"] = static_cast<double>(cg) / steps;
            implicit_end = body;
        }
        line[name] = result;
    }

    auto points = [](const std::vector<Vec3>& p) {
        Json out = Json::array();
        for (const Vec3& x : p) out.push_back({x.x, x.y, x.z});
        return out;
    };
    Json springs_json = Json::array();
    for (const sim::Spring& s : start.springs) springs_json.push_back({s.a, s.b, s.rest, s.stiffness, s.damping});
    std::vector<int> pins;
    for (size_t i = 0; i < start.pinned.size(); ++i)
        if (start.pinned[i]) pins.push_back(static_cast<int>(i));
    std::ofstream(state_path) << Json{{"dt", dt},
                                      {"steps", steps},
                                      {"size", 1.0},
                                      {"gravity", {start.gravity.x, start.gravity.y, start.gravity.z}},
                                      {"positions", points(start.positions)},
                                      {"masses", start.masses},
                                      {"pinned", pins},
                                      {"springs", springs_json},
                                      {"final_positions", points(implicit_end.positions)}}
                                     .dump()
                              << "\n";
    std::printf("%s\n", line.dump().c_str());
    return 0;
}
