// solidkit_check_bench: time solidkit's solid checks of one mesh file, for
// bench/check.sh, split as the trimesh peer (check_trimesh.py) is:
//
//   solidkit_check_bench FILE [--repeat N]
//
// (a) read: solidkit::io::readMesh(path);
// (b) topology: checkSolid with the self-intersection pass off (weld at 1e-9 of
//     the diagonal, edges, holes, fans, orientation, degenerate and duplicate
//     triangles, components with volume and genus, T-junctions): the part that
//     answers trimesh's is_watertight and is_winding_consistent, and more;
// (c) self-intersections: findSelfIntersections on the same weld, reported
//     apart (trimesh has no such check);
// (d) both: read + topology, one block, as the peer's "both".
// One untimed warm-up each, then N timed runs (default 5); medians. One JSON
// line on stdout. No time is asserted.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/check/solid_check.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"
#include "io/mesh_io.h"

int main(int argc, char** argv) {
    using namespace solidkit;
    using bench::Clock;
    bench::Args args;
    if (!bench::parseArgs(argc, argv, false, args) || args.help) {
        std::fprintf(stderr, "usage: solidkit_check_bench FILE [--repeat N]\n");
        return args.help ? 0 : 2;
    }
    const int repeat = args.repeat > 0 ? args.repeat : 5;
    std::vector<double> read_s, topo_s, self_s, both_s;
    Mesh mesh = io::readMesh(args.file).mesh;
    const double tol = absoluteTolerance(bounds(mesh));
    SolidCheckOptions options;
    options.weld_tolerance = tol;
    options.self_intersections = false;
    SolidCheck check = checkSolid(mesh, options);
    size_t self = findSelfIntersections(mesh, weldPositions(mesh.positions, tol), 10).count;
    for (int r = 0; r < repeat; ++r) {
        auto t0 = Clock::now();
        Mesh m = io::readMesh(args.file).mesh;
        auto t1 = Clock::now();
        read_s.push_back(bench::seconds(t0, t1));
        t0 = Clock::now();
        check = checkSolid(mesh, options);
        t1 = Clock::now();
        topo_s.push_back(bench::seconds(t0, t1));
        const Weld weld = weldPositions(mesh.positions, tol);
        t0 = Clock::now();
        self = findSelfIntersections(mesh, weld, 10).count;
        t1 = Clock::now();
        self_s.push_back(bench::seconds(t0, t1));
        t0 = Clock::now();
        Mesh again = io::readMesh(args.file).mesh;
        const SolidCheck c = checkSolid(again, options);
        t1 = Clock::now();
        both_s.push_back(bench::seconds(t0, t1));
        if (c.closed() != check.closed()) return 70;
    }
    nlohmann::ordered_json line{{"file", args.file.substr(args.file.find_last_of('/') + 1)},
                                {"tool", "solidkit"},
                                {"triangles", mesh.triangles.size()},
                                {"repeat", repeat},
                                {"read_median_s", bench::median(read_s)},
                                {"compute_median_s", bench::median(topo_s)},
                                {"both_median_s", bench::median(both_s)},
                                {"self_intersections_median_s", bench::median(self_s)},
                                {"watertight", check.closed()},
                                {"winding_consistent", check.oriented()},
                                {"self_intersections", self}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
}
