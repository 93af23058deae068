// solidkit_massprops_bench: time solidkit's mass properties of one mesh file,
// split into the read and the computation, for bench/massprops.sh.
//
//   solidkit_massprops_bench FILE [--repeat N]
//
// (a) read: solidkit::io::readMesh(path), path in, mesh in memory out (file I/O,
//     parsing, building the mesh); destroying the mesh is not timed.
// (b) compute: solidkit::solidMassProperties(positions, triangles, 1.0, threads)
//     (volume, area, centre of mass, covariance, inertia about the centre of
//     mass) plus solidkit::principalFrame(inertia), on the mesh read once, on
//     every core (threads 0, as the command) and on one thread, in turns. No topology check
//     and no weld: those belong to `solidkit massprops`, timed whole by the driver.
// (c) checks, to explain the rest of the whole command: the closedness and
//     orientation facts `solidkit massprops` establishes before it integrates,
//     called as cli/cmd_massprops.cpp calls them, on every core (weld:
//     weldPositions at 1e-9 of the bounding-box diagonal; topology: analyzeEdges over all triangles, and
//     countFlippedTriangles only when they are inconsistent). A mirror of that
//     command's path, not the command.
// Each is run once untimed (warm-up: page cache, allocator), then N times timed
// (default 5); medians are reported. Output: one JSON line on stdout; its
// top-level "volume", "center_mass" [3] and "inertia" [[3x3]] (density 1, about
// the centre of mass) follow the --cmd contract of ../shared/bench/peer_massprops.py,
// so the line can be fed to that harness as it is. Progress and errors go to
// stderr. No time is asserted: the figures mean something only as ratios against
// the peer timed in the same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "core/mass/mass.h"
#include "core/mesh/mesh.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"
#include "io/mesh_io.h"

namespace {

using solidkit::bench::Clock;
using solidkit::bench::median;
using solidkit::bench::seconds;
using Json = nlohmann::ordered_json;

Json vec(solidkit::Vec3 v) { return Json::array({v.x, v.y, v.z}); }

Json mat(const solidkit::Mat3& m) {
    Json rows = Json::array();
    for (const auto& r : m.m) rows.push_back(Json::array({r[0], r[1], r[2]}));
    return rows;
}

struct Computed {
    solidkit::SolidMass solid;
    solidkit::PrincipalFrame frame;
};

Computed compute(const solidkit::Mesh& mesh, int threads) {
    Computed c;
    c.solid = solidkit::solidMassProperties(mesh.positions, mesh.triangles, 1.0, threads);
    c.frame = solidkit::principalFrame(c.solid.properties.inertia);
    return c;
}

int usage(int status) {
    std::fprintf(status == 0 ? stdout : stderr,
                 "usage: solidkit_massprops_bench FILE [--repeat N]\n"
                 "  times solidkit::io::readMesh(FILE) and solidkit::solidMassProperties +\n"
                 "  principalFrame on its mesh, and the weld + topology checks `solidkit massprops`\n"
                 "  runs (one warm-up, then N timed runs each, default 5); prints one JSON line:\n"
                 "  read/compute/weld/topology medians, volume, center_mass, inertia.\n");
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    solidkit::bench::Args args;
    if (!solidkit::bench::parseArgs(argc, argv, false, args)) return usage(2);
    if (args.help) return usage(0);
    const std::string& file = args.file;
    const int repeat = args.repeat > 0 ? args.repeat : 5;
    try {
        std::error_code ec;
        const uintmax_t bytes = std::filesystem::file_size(file, ec);
        if (ec) throw std::runtime_error(ec.message());

        // (a) the read.
        std::fprintf(stderr, "solidkit_massprops_bench: %s: read ...\n", file.c_str());
        std::optional<solidkit::io::ReadResult> read = solidkit::io::readMesh(file);
        const size_t triangles = read->mesh.triangles.size();
        std::vector<double> read_s;
        for (int i = 0; i < repeat; ++i) {
            read.reset();
            const auto start = Clock::now();
            read = solidkit::io::readMesh(file);
            const auto stop = Clock::now();
            read_s.push_back(seconds(start, stop));
            if (read->mesh.triangles.size() != triangles) throw std::runtime_error("triangle count changed between reads");
        }
        const solidkit::Mesh& mesh = read->mesh;

        // (b) the computation alone, on the mesh in memory.
        std::fprintf(stderr, "solidkit_massprops_bench: %s: compute ...\n", file.c_str());
        // On every core (as `solidkit massprops` runs it) and on one thread.
        Computed result = compute(mesh, 0);
        std::vector<double> compute_s, compute_one_s;
        for (int i = 0; i < repeat; ++i)
            for (const int threads : {0, 1}) {
                const auto start = Clock::now();
                Computed c = compute(mesh, threads);
                const auto stop = Clock::now();
                (threads == 0 ? compute_s : compute_one_s).push_back(seconds(start, stop));
                // Deterministic: every run, on any thread count, must give the same bits.
                if (c.solid.properties.volume != result.solid.properties.volume ||
                    !(c.solid.properties.inertia == result.solid.properties.inertia) ||
                    !(c.solid.properties.center_of_mass == result.solid.properties.center_of_mass))
                    throw std::runtime_error("the computation gave different results on the same mesh");
                result = c;
            }

        // (c) the checks `solidkit massprops` runs besides (a) and (b).
        std::fprintf(stderr, "solidkit_massprops_bench: %s: checks ...\n", file.c_str());
        const solidkit::Aabb box = solidkit::bounds(mesh);
        const double tol = solidkit::absoluteTolerance(box, solidkit::kDefaultRelTol);
        std::vector<double> weld_s, topology_s;
        bool closed = false;
        size_t flipped = 0;
        for (int i = 0; i <= repeat; ++i) {  // i == 0: warm-up
            const auto t0 = Clock::now();
            const solidkit::Weld weld = solidkit::weldPositions(mesh.positions, tol, 0);
            const auto t1 = Clock::now();
            const solidkit::EdgeFacts edges = solidkit::analyzeEdges(mesh.triangles, weld, 0);
            flipped = edges.consistently_oriented ? 0 : solidkit::countFlippedTriangles(mesh.triangles, weld);
            const auto t2 = Clock::now();
            closed = edges.closed && edges.consistently_oriented;
            if (i == 0) continue;
            weld_s.push_back(seconds(t0, t1));
            topology_s.push_back(seconds(t1, t2));
        }

        const solidkit::MassProperties& p = result.solid.properties;
        const Json line{{"file", std::filesystem::path(file).filename().string()},
                        {"tool", "solidkit"},
                        {"bytes", bytes},
                        {"vertices", mesh.positions.size()},
                        {"triangles", triangles},
                        {"via", read->report.reader + "/" + read->report.encoding},
                        {"repeat", repeat},
                        {"read_median_s", median(read_s)},
                        {"read_times_s", read_s},
                        {"compute_median_s", median(compute_s)},
                        {"compute_times_s", compute_s},
                        {"compute_one_thread_median_s", median(compute_one_s)},
                        {"compute_one_thread_times_s", compute_one_s},
                        {"weld_median_s", median(weld_s)},
                        {"topology_median_s", median(topology_s)},
                        {"closed_and_oriented", closed},
                        {"flipped_triangles", flipped},
                        {"bbox_diagonal", box.diagonal()},
                        {"outward", result.solid.outward},
                        {"volume", p.volume},
                        {"area", p.area},
                        {"center_mass", vec(p.center_of_mass)},
                        {"inertia", mat(p.inertia)},
                        {"principal_moments", vec(result.frame.moments)}};
        std::printf("%s\n", line.dump().c_str());
        std::fflush(stdout);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "solidkit_massprops_bench: %s: %s\n", file.c_str(), e.what());
        const Json line{{"file", std::filesystem::path(file).filename().string()}, {"tool", "solidkit"}, {"error", e.what()}};
        std::printf("%s\n", line.dump().c_str());
        return 1;
    }
}
