// solidkit_crop_bench: time solidkit's plane cut and box crop of one mesh file
// in memory, for bench/crop.sh (through ../shared/bench/peer_crop.py's --cmd hook).
//
//   solidkit_crop_bench FILE (--plane nx,ny,nz,d | --peer-plane nx,ny,nz,d | --box x0,y0,z0,x1,y1,z1)
//                       [--obj OUT] [--repeat N]
//
// --plane is solidkit's convention (keep n·x + d <= 0, as `solidkit crop
// --plane`); --peer-plane is peer_crop.py's (keep n·x >= d), mapped to ours as
// (-n, d). --box is six planes (keep the inside). Both --plane (or
// --peer-plane) and --box may be given: peer_crop.py fills both fields, so
// --op picks which one runs (--op plane|box; default: whichever was given,
// the plane when both were).
//
// (a) read: solidkit::io::readMesh(FILE), once ("read_s", not part of cut_s);
//     then what `solidkit crop` does before it cuts, timed once ("prepare_s"):
//     the exact weld (and the weld at 1e-9 of the diagonal where that is not
//     closed) and the edge facts (closed, oriented), on every core, and every
//     vertex moved onto its weld representative (cli/cmd_crop.cpp);
// (b') the cut gets the command's options for an output of doubles (OBJ):
//     snap_distance = the weld tolerance;
// (b) cut: cutByPlane(mesh, plane) (both sides and the cap) or
//     cropByPlanes(mesh, six planes in the command's order) (kept, the removed
//     pieces' volumes and six caps: the command keeps only what is below),
//     the computation `solidkit crop` runs; one untimed warm-up, then N timed
//     runs (default 3), median "cut_s";
// (c) what was cut: the exact weld and the edge facts of the kept side, as the
//     command verifies each piece before writing (on every core, as the
//     command runs each check), timed once ("verify_s"); outside any timing,
//     the kept side's solid check (closed, oriented; no self-intersection
//     pass) and the signed volumes of input, kept and removed;
// (d) write: the kept side to OUT as OBJ ("write_s"; the harness measures it).
// The last stdout line is JSON. Nothing is asserted: the times mean something
// only against the peers timed in the same run.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "io/mesh_io.h"

namespace {

using solidkit::bench::Clock;
using solidkit::bench::median;
using solidkit::bench::seconds;

int usage(int status) {
    std::fprintf(status == 0 ? stdout : stderr,
                 "usage: solidkit_crop_bench FILE (--plane nx,ny,nz,d | --peer-plane nx,ny,nz,d | --box x0,y0,z0,x1,y1,z1)\n"
                 "                           [--op plane|box] [--obj OUT] [--repeat N]\n"
                 "  times solidkit::cutByPlane (--plane: keep n.x + d <= 0; --peer-plane: keep n.x >= d) or\n"
                 "  solidkit::cropByPlanes (--box), one warm-up and N timed runs (default 3), writes the kept\n"
                 "  side to OUT (OBJ), prints one JSON line with cut_s (median) and the results.\n");
    return status;
}

bool parseNumbers(const std::string& s, size_t n, std::vector<double>& out) {
    out.clear();
    std::stringstream list(s);
    for (std::string item; std::getline(list, item, ',');) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0') return false;
        out.push_back(v);
    }
    return out.size() == n;
}

double volumeOf(const solidkit::Mesh& m) { return solidkit::integrateVolume(m.positions, m.triangles).volume; }

nlohmann::ordered_json capJson(const solidkit::CapStats& c) {
    return {{"loops", c.loops}, {"cap_triangles", c.triangles}, {"cap_area", c.area}};
}

}  // namespace

int main(int argc, char** argv) {
    std::string file, obj, op;
    std::vector<double> plane, box;
    bool peer_plane = false;
    int repeat = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool has_value = i + 1 < argc;
        if ((arg == "--plane" || arg == "--peer-plane") && has_value) {
            if (!parseNumbers(argv[++i], 4, plane)) return usage(2);
            peer_plane = arg == "--peer-plane";
        } else if (arg == "--box" && has_value) {
            if (!parseNumbers(argv[++i], 6, box)) return usage(2);
        } else if (arg == "--op" && has_value) {
            op = argv[++i];
            if (op != "plane" && op != "box") return usage(2);
        } else if (arg == "--obj" && has_value) {
            obj = argv[++i];
        } else if (arg == "--repeat" && has_value) {
            repeat = std::atoi(argv[++i]);
            if (repeat < 1) return usage(2);
        } else if (arg == "-h" || arg == "--help") {
            return usage(0);
        } else if (!arg.empty() && arg[0] != '-' && file.empty()) {
            file = arg;
        } else {
            return usage(2);
        }
    }
    if (op.empty()) op = plane.empty() ? "box" : "plane";
    if (file.empty() || (op == "plane" && plane.empty()) || (op == "box" && box.empty())) return usage(2);
    try {
        using namespace solidkit;
        const auto r0 = Clock::now();
        io::ReadResult read = io::readMesh(file);
        const auto r1 = Clock::now();
        Mesh& mesh = read.mesh;
        const auto p0 = Clock::now();
        const double tol = absoluteTolerance(bounds(mesh), kDefaultRelTol);
        Weld weld = weldPositions(mesh.positions, 0, 0);
        EdgeFacts edges = analyzeEdges(mesh.triangles, weld, 0);
        if (!(edges.closed && edges.consistently_oriented)) {
            weld = weldPositions(mesh.positions, tol, 0);
            edges = analyzeEdges(mesh.triangles, weld, 0);
        }
        for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.positions[i] = mesh.positions[weld.representative[i]];
        const double prepare_s = seconds(p0, Clock::now());
        if (!(edges.closed && edges.consistently_oriented))
            std::fprintf(stderr, "solidkit_crop_bench: %s: not closed and consistently oriented after the weld\n", file.c_str());

        CutOptions cut_options;
        cut_options.snap_distance = tol;
        Mesh kept;
        double removed_volume = 0;
        nlohmann::ordered_json caps = nlohmann::ordered_json::array();
        std::vector<double> times;
        std::vector<Plane> planes;
        if (op == "plane") {
            const double sign = peer_plane ? -1 : 1;  // peer: n·x >= d  <=>  (-n)·x + d <= 0
            planes.push_back(Plane{{sign * plane[0], sign * plane[1], sign * plane[2]}, plane[3]});
        } else {
            // `solidkit crop --box`'s planes, in its order (each axis: high side, then low).
            planes = {Plane{{1, 0, 0}, -box[3]}, Plane{{-1, 0, 0}, box[0]}, Plane{{0, 1, 0}, -box[4]},
                      Plane{{0, -1, 0}, box[1]}, Plane{{0, 0, 1}, -box[5]}, Plane{{0, 0, -1}, box[2]}};
            cut_options.removed_meshes = false;  // as the command, which keeps what is below
        }
        for (int i = 0; i <= repeat; ++i) {  // run 0 is the warm-up
            const auto start = Clock::now();
            if (op == "plane") {
                PlaneCut cut = cutByPlane(mesh, planes[0], cut_options);
                const auto stop = Clock::now();
                if (i > 0) times.push_back(seconds(start, stop));
                if (i == repeat) {
                    removed_volume = volumeOf(cut.above);
                    caps.push_back(capJson(cut.cap));
                    kept = std::move(cut.below);
                }
            } else {
                Crop crop = cropByPlanes(mesh, planes, cut_options);
                const auto stop = Clock::now();
                if (i > 0) times.push_back(seconds(start, stop));
                if (i == repeat) {
                    for (const double v : crop.removed_volumes) removed_volume += v;
                    for (const CapStats& c : crop.caps) caps.push_back(capJson(c));
                    kept = std::move(crop.kept);
                }
            }
        }
        const auto v0 = Clock::now();
        const EdgeFacts kept_edges = analyzeEdges(kept.triangles, weldPositions(kept.positions, 0, 0), 0);
        const double verify_s = seconds(v0, Clock::now());
        SolidCheckOptions check_options;
        check_options.weld_tolerance = absoluteTolerance(bounds(kept), kDefaultRelTol);
        check_options.self_intersections = false;
        const SolidCheck check = checkSolid(kept, check_options);
        double write_s = 0;
        if (!obj.empty()) {
            const auto w0 = Clock::now();
            io::writeMesh(kept, obj, {});
            write_s = seconds(w0, Clock::now());
        }
        nlohmann::ordered_json out{{"op", op},
                                   {"cut_s", median(times)},
                                   {"cut_times_s", times},
                                   {"read_s", seconds(r0, r1)},
                                   {"prepare_s", prepare_s},
                                   {"verify_s", verify_s},
                                   {"write_s", write_s},
                                   {"input_triangles", mesh.triangles.size()},
                                   {"triangles", kept.triangles.size()},
                                   {"closed", check.closed()},
                                   {"manifold", check.manifold()},
                                   {"verified_closed", kept_edges.closed && kept_edges.consistently_oriented},
                                   {"oriented", check.oriented()},
                                   {"input_volume", volumeOf(mesh)},
                                   {"volume_kept", volumeOf(kept)},
                                   {"volume_removed", removed_volume},
                                   {"caps", caps}};
        if (op == "plane") out["plane"] = {planes[0].n.x, planes[0].n.y, planes[0].n.z, planes[0].d};
        std::printf("%s\n", out.dump().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "solidkit_crop_bench: %s: %s\n", file.c_str(), e.what());
        return 1;
    }
    return 0;
}
