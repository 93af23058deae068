// solidkit_read_bench: read throughput of solidkit::io::readMesh against
// OpenMesh's own OpenMesh::IO::read_mesh, on the same files in the same process.
//
// For each file and each reader: one untimed warm-up read (page cache, allocator),
// then --repeat timed reads; the median is reported. A timed read starts with the
// path and ends with the mesh in memory (file I/O, parsing, building the mesh);
// destroying the mesh is not timed. OpenMesh reads into
// OpenMesh::TriMesh_ArrayKernelT<> with default options (positions and faces),
// which is what a user of OpenMesh calls; it has no glTF reader, so GLB/glTF
// rows carry "openmesh": null. Output: one JSON line per file on stdout
// (schema in bench/README.md); progress and errors on stderr. No timing is ever
// asserted: the numbers are only meaningful as ratios against the peers of the
// same run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/config.h>
#include <OpenMesh/Core/System/omstream.hh>
#include <nlohmann/json.hpp>

#include "io/mesh_io.h"

namespace {

using Clock = std::chrono::steady_clock;
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

struct ReadCounts {
    size_t vertices = 0;
    size_t triangles = 0;
    std::string detail;  // which parser solidkit dispatched to, and its encoding
};

struct Timing {
    std::optional<ReadCounts> counts;  // empty on failure
    std::string error;
    std::vector<double> times_s;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The mesh a timed read builds must be destroyed outside the timed region, so
// each reader keeps it in a holder that `release` empties before the clock starts.
struct Reader {
    std::function<ReadCounts()> read;  // reads the file into the holder
    std::function<void()> release;     // destroys what the last read built
};

// Runs the reader once untimed, then `repeat` times timed. A reader that
// throws (or reports failure) is recorded with its message and not retried.
Timing timeReader(const Reader& reader, int repeat) {
    Timing t;
    try {
        t.counts = reader.read();
        for (int i = 0; i < repeat; ++i) {
            reader.release();
            const auto start = Clock::now();
            const ReadCounts c = reader.read();
            const auto stop = Clock::now();
            t.times_s.push_back(std::chrono::duration<double>(stop - start).count());
            if (c.triangles != t.counts->triangles) throw std::runtime_error("triangle count changed between reads");
        }
    } catch (const std::exception& e) {
        t.counts.reset();
        t.error = e.what();
        t.times_s.clear();
    }
    reader.release();
    return t;
}

struct Holders {
    std::optional<solidkit::io::ReadResult> solidkit_mesh;
    std::optional<OmMesh> openmesh_mesh;
};

ReadCounts readSolidkit(const std::string& path, int threads, Holders& h) {
    solidkit::io::ReadOptions options;
    options.threads = threads;
    h.solidkit_mesh = solidkit::io::readMesh(path, options);
    const auto& r = *h.solidkit_mesh;
    return {r.mesh.positions.size(), r.mesh.triangles.size(), r.report.reader + "/" + r.report.encoding};
}

ReadCounts readOpenMesh(const std::string& path, Holders& h) {
    OmMesh& mesh = h.openmesh_mesh.emplace();
    if (!OpenMesh::IO::read_mesh(mesh, path)) throw std::runtime_error("OpenMesh::IO::read_mesh returned false");
    return {mesh.n_vertices(), mesh.n_faces(), {}};
}

nlohmann::ordered_json toJson(const Timing& t, const char* reader, uintmax_t bytes) {
    nlohmann::ordered_json j{{"reader", reader}};
    if (!t.counts) {
        j["error"] = t.error;
        return j;
    }
    const double med = median(t.times_s);
    j["vertices"] = t.counts->vertices;
    j["triangles"] = t.counts->triangles;
    if (!t.counts->detail.empty()) j["via"] = t.counts->detail;
    j["median_s"] = med;
    j["times_s"] = t.times_s;
    j["mb_per_s"] = med > 0 ? static_cast<double>(bytes) / 1e6 / med : 0.0;
    j["triangles_per_s"] = med > 0 ? static_cast<double>(t.counts->triangles) / med : 0.0;
    return j;
}

int usage() {
    std::fprintf(stderr,
                 "usage: solidkit_read_bench FILE... [--repeat N] [--no-openmesh] [--threads N]\n"
                 "  times solidkit::io::readMesh (on N threads, default 0: one per core) and\n"
                 "  OpenMesh::IO::read_mesh on each FILE\n"
                 "  (one warm-up, then N timed reads each, default 5) and prints one JSON\n"
                 "  line per file: bytes, triangles, median_s, mb_per_s, triangles_per_s.\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> files;
    int repeat = 5;
    bool with_openmesh = true;
    int threads = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc) {
            repeat = std::atoi(argv[++i]);
            if (repeat < 1) return usage();
        } else if (arg == "--threads" && i + 1 < argc) {
            threads = std::atoi(argv[++i]);
            if (threads < 0) return usage();
        } else if (arg == "--no-openmesh") {
            with_openmesh = false;
        } else if (arg == "-h" || arg == "--help") {
            usage();
            return 0;
        } else if (!arg.empty() && arg[0] == '-') {
            return usage();
        } else {
            files.push_back(arg);
        }
    }
    if (files.empty()) return usage();

    // OpenMesh reports every complex edge it refuses on omerr; that is its
    // documented behaviour, not something to time or to print 10^5 times.
    omerr().disable();
    omlog().disable();
    omout().disable();

    int failures = 0;
    for (const std::string& file : files) {
        std::error_code ec;
        const uintmax_t bytes = std::filesystem::file_size(file, ec);
        if (ec) {
            std::fprintf(stderr, "solidkit_read_bench: %s: %s\n", file.c_str(), ec.message().c_str());
            ++failures;
            continue;
        }
        const auto format = solidkit::io::formatFromPath(file);
        const bool openmesh_can = with_openmesh && format && *format != solidkit::io::Format::Gltf &&
                                  *format != solidkit::io::Format::Glb;

        Holders holders;
        std::fprintf(stderr, "solidkit_read_bench: %s: solidkit ...\n", file.c_str());
        const Timing sk = timeReader({[&] { return readSolidkit(file, threads, holders); },
                                      [&] { holders.solidkit_mesh.reset(); }},
                                     repeat);
        nlohmann::ordered_json line{{"file", std::filesystem::path(file).filename().string()},
                            {"format", format ? std::string(solidkit::io::formatName(*format)) : "?"},
                            {"bytes", bytes},
                            {"repeat", repeat},
                            {"threads", threads},
                            {"solidkit", toJson(sk, "solidkit", bytes)}};
        if (openmesh_can) {
            std::fprintf(stderr, "solidkit_read_bench: %s: openmesh ...\n", file.c_str());
            const Timing om = timeReader({[&] { return readOpenMesh(file, holders); },
                                          [&] { holders.openmesh_mesh.reset(); }},
                                         repeat);
            line["openmesh"] = toJson(om, "openmesh", bytes);
        } else {
            line["openmesh"] = nullptr;
        }
        line["openmesh_version"] = std::to_string(OM_GET_VER) + "." + std::to_string(OM_GET_MAJ) + "." +
                                   std::to_string(OM_GET_MIN);
        if (!sk.counts) ++failures;
        std::printf("%s\n", line.dump().c_str());
        std::fflush(stdout);
    }
    return failures == 0 ? 0 : 1;
}
