// solidkit_hull_bench: time solidkit's convex hull of one point or mesh file in
// memory, for bench/hull.sh (through ../shared/bench/peer_hull.py's --cmd hook).
//
//   solidkit_hull_bench FILE --obj OUT [--repeat N]
//
// (a) read: solidkit::io::readMesh(FILE), once (reported, not part of core_s);
// (b) core: solidkit::convexHull(positions): the exact triangulated hull plus the
//     coplanar merge into the canonical polyhedron, the computation `solidkit
//     hull` runs, on every core (SOLIDKIT_THREADS=N for N threads, as the
//     command takes it); one untimed warm-up, then N timed runs (default 3), median;
// (c) verify: maxOutsideDistance over every input point (the report's check).
// The hull's fan triangles are written to OUT as an OBJ (the harness measures
// them). The last stdout line is JSON: {"core_s", "core_times_s", "verify_s",
// "read_s", "points", "vertices", "planes", "volume", "max_outside_distance"}.
// Nothing is asserted: the times mean something only against the peers timed in
// the same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_util.h"
#include "core/convex/hull.h"
#include "io/mesh_io.h"

namespace {

using solidkit::bench::Clock;
using solidkit::bench::median;
using solidkit::bench::seconds;

int usage(int status) {
    std::fprintf(status == 0 ? stdout : stderr,
                 "usage: solidkit_hull_bench FILE --obj OUT [--repeat N]\n"
                 "  times solidkit::convexHull on FILE's points (one warm-up, N timed runs, default 3),\n"
                 "  writes the hull to OUT (OBJ), prints one JSON line with core_s (median) and the results.\n");
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    solidkit::bench::Args args;
    if (!solidkit::bench::parseArgs(argc, argv, true, args)) return usage(2);
    if (args.help) return usage(0);
    if (args.obj.empty()) return usage(2);
    const std::string& file = args.file;
    const int repeat = args.repeat > 0 ? args.repeat : 3;
    try {
        const auto r0 = Clock::now();
        const solidkit::io::ReadResult read = solidkit::io::readMesh(file);
        const auto r1 = Clock::now();
        const std::vector<solidkit::Vec3>& points = read.mesh.positions;
        const char* threads_env = std::getenv("SOLIDKIT_THREADS");
        const solidkit::HullOptions options{solidkit::kDefaultRelTol, threads_env ? std::atoi(threads_env) : 0};
        solidkit::ConvexHull hull = solidkit::convexHull(points, options);
        std::vector<double> times;
        for (int i = 0; i < repeat; ++i) {
            const auto start = Clock::now();
            solidkit::ConvexHull h = solidkit::convexHull(points, options);
            const auto stop = Clock::now();
            times.push_back(seconds(start, stop));
            if (h.polyhedron.boundary.corners != hull.polyhedron.boundary.corners) throw std::runtime_error("the hull changed between runs");
        }
        const auto v0 = Clock::now();
        const double outside = solidkit::maxOutsideDistance(hull.polyhedron, points);
        const auto v1 = Clock::now();
        solidkit::Mesh mesh;
        mesh.positions = hull.polyhedron.vertices();
        mesh.triangles = solidkit::triangulateFaces(hull.polyhedron.boundary);
        solidkit::io::writeMesh(mesh, args.obj, {});
        const nlohmann::ordered_json out{{"core_s", median(times)},
                                         {"core_times_s", times},
                                         {"verify_s", seconds(v0, v1)},
                                         {"read_s", seconds(r0, r1)},
                                         {"threads", options.threads},
                                         {"points", points.size()},
                                         {"vertices", hull.source.size()},
                                         {"planes", hull.polyhedron.faceCount()},
                                         {"volume", solidkit::volume(hull.polyhedron)},
                                         {"max_outside_distance", outside}};
        std::printf("%s\n", out.dump().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "solidkit_hull_bench: %s: %s\n", file.c_str(), e.what());
        return 1;
    }
    return 0;
}
