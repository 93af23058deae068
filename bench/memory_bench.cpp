// The ray tree's memory, for bench/memory.sh: solidkit::RayTracer on a mesh
// read once, measured two ways in the same process.
//
//   solidkit_memory_bench FILE [--sbvh] [--threads T]
//
// (a) resident: the process's resident set (VmRSS) after the build and one
//     ray, less the resident set before it, over the triangles; and the peak
//     (VmHWM, reset through /proc/self/clear_refs before the build) less the
//     same start: what the build needs at most on top of the mesh.
// (b) held: the tracer's own arrays by their capacities (RayTracer::bytes()):
//     the binary nodes, the slot order, the eight-wide nodes and the corners.
//
// The mesh's own arrays (24 bytes a position, 12 a triangle) are given too, for
// the commands' "3x the mesh" rule. One JSON line on stdout. No time or size
// is asserted.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <chrono>
#include <fstream>
#include <optional>
#include <random>
#include <vector>
#include <malloc.h>
#include <string>

#include <nlohmann/json.hpp>

#include "core/query/raycast.h"
#include "io/mesh_io.h"

namespace {

// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"); 0 where absent.
size_t statusBytes(const std::string& field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(field + ":", 0) == 0) return std::strtoull(line.c_str() + field.size() + 1, nullptr, 10) * 1024;
    return 0;
}

// Sets VmHWM back to the current resident set (Linux's clear_refs, value 5).
bool resetPeak() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    return static_cast<bool>(out.flush());
}

}  // namespace

int main(int argc, char** argv) {
    std::string file;
    bool sbvh = false;
    int threads = 0;
    double traversal_cost = solidkit::rayTreeOptions().traversal_cost;
    uint32_t max_leaf = solidkit::rayTreeOptions().max_leaf;
    size_t rays = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--sbvh") {
            sbvh = true;
        } else if (arg == "--threads" && i + 1 < argc) {
            threads = std::atoi(argv[++i]);
        } else if (arg == "--traversal-cost" && i + 1 < argc) {
            traversal_cost = std::atof(argv[++i]);
        } else if (arg == "--max-leaf" && i + 1 < argc) {
            max_leaf = static_cast<uint32_t>(std::atoi(argv[++i]));
        } else if (arg == "--rays" && i + 1 < argc) {
            rays = static_cast<size_t>(std::atoll(argv[++i]));
        } else if (arg[0] != '-' && file.empty()) {
            file = arg;
        } else {
            std::fprintf(stderr, "usage: solidkit_memory_bench FILE [--sbvh] [--threads T] [--traversal-cost C] [--max-leaf N] [--rays N]\n");
            return 2;
        }
    }
    if (file.empty()) {
        std::fprintf(stderr, "usage: solidkit_memory_bench FILE [--sbvh] [--threads T] [--traversal-cost C] [--max-leaf N] [--rays N]\n");
        return 2;
    }
    // The allocation policy of the solidkit executable (cli/main.cpp).
    mallopt(M_MMAP_THRESHOLD, 1 << 20);
    try {
        const solidkit::io::ReadResult read = solidkit::io::readMesh(file);
        const solidkit::Mesh& mesh = read.mesh;
        const double triangles = static_cast<double>(mesh.triangles.size());
        const bool peak_reset = resetPeak();
        const size_t before = statusBytes("VmRSS");
        solidkit::BvhOptions options = solidkit::rayTreeOptions();
        options.spatial_splits = sbvh;
        options.threads = threads;
        options.traversal_cost = traversal_cost;
        options.max_leaf = max_leaf;
        const solidkit::RayTracer tracer(mesh.positions, mesh.triangles, options);
        const auto hit = tracer.closest(solidkit::Ray{{0, 0, 0}, {0.3, 0.5, 0.8}});
        const size_t after = statusBytes("VmRSS");
        const size_t peak = statusBytes("VmHWM");

        const solidkit::RayTracer::Bytes held = tracer.bytes();
        // --rays N: N rays between two random points of the mesh's box, on one
        // thread (a probe of what a tree's shape costs the rays; bench/raycast.sh
        // is the rays' benchmark).
        double rays_per_s = 0;
        if (rays > 0) {
            const solidkit::Aabb box = solidkit::bounds(mesh);
            std::mt19937_64 rng(1);
            std::uniform_real_distribution<double> u(0, 1);
            auto point = [&] {
                return solidkit::Vec3{box.lo.x + u(rng) * (box.hi.x - box.lo.x), box.lo.y + u(rng) * (box.hi.y - box.lo.y),
                                      box.lo.z + u(rng) * (box.hi.z - box.lo.z)};
            };
            std::vector<solidkit::Ray> batch(rays);
            for (solidkit::Ray& r : batch) {
                const solidkit::Vec3 a = point(), b = point();
                r = solidkit::Ray{a, b - a};
            }
            std::vector<std::optional<solidkit::RayHit>> out(rays);
            const auto t0 = std::chrono::steady_clock::now();
            tracer.closest(batch, out);
            rays_per_s = static_cast<double>(rays) / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        nlohmann::json out = {
            {"tool", "solidkit"},
            {"file", file},
            {"tree", sbvh ? "sbvh" : "sah"},
            {"triangles", mesh.triangles.size()},
            {"vertices", mesh.positions.size()},
            {"mesh_bytes", mesh.positions.size() * sizeof(solidkit::Vec3) + mesh.triangles.size() * sizeof(solidkit::Triangle)},
            {"binary_nodes", tracer.binaryNodeCount()},
            {"wide_nodes", tracer.wideNodeCount()},
            {"slots", tracer.slotCount()},
            {"resident_bytes_per_triangle", (static_cast<double>(after) - static_cast<double>(before)) / triangles},
            {"peak_bytes_per_triangle", peak_reset ? (static_cast<double>(peak) - static_cast<double>(before)) / triangles : -1.0},
            {"held_bytes_per_triangle", static_cast<double>(held.total()) / triangles},
            {"held", {{"binary_nodes", static_cast<double>(held.tree.binary_nodes) / triangles},
                      {"order", static_cast<double>(held.tree.order) / triangles},
                      {"wide_nodes", static_cast<double>(held.tree.wide_nodes) / triangles},
                      {"corners", static_cast<double>(held.corners) / triangles}}},
            {"hit", hit.has_value()},
            {"traversal_cost", traversal_cost},
            {"max_leaf", max_leaf},
            {"rays_per_s", rays_per_s},
        };
        std::printf("%s\n", out.dump().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "solidkit_memory_bench: %s: %s\n", file.c_str(), e.what());
        return 1;
    }
    return 0;
}
