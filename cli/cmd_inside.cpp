// solidkit inside: is each point inside the mesh? By the generalized winding
// number (any mesh, soups included) or by slide 18's ray test (closed meshes).
#include <memory>
#include <utility>
#include <vector>

#include "command.h"
#include "core/mass/mass.h"
#include "core/base/parallel.h"
#include "core/query/raycast.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"
#include "core/query/winding.h"
#include "query_output.h"

namespace solidkit::cli {
namespace {

struct InsideOptions {
    InputOptions input;
    std::string points;
    std::string points_format;
    std::string method = "winding";
    std::string output = "-";
    std::string output_format = "ndjson";
    double surface_rel = kDefaultRelTol;
    double weld_rel = kDefaultRelTol;
    int threads = 0;
};

constexpr size_t kChunk = 2048;

struct Verdict {
    bool inside;
    double winding;
    bool on_surface;
};

int runInside(const InsideOptions& options) {
    const bool by_ray = options.method == "ray";
    const auto out_format = io::parseRecordFormat(options.output_format);
    if (!out_format || (*out_format != io::RecordFormat::Ndjson && *out_format != io::RecordFormat::Text))
        throw Error(Errc::Usage, "--output-format " + options.output_format + ": use ndjson or text");
    if (options.input.path == "-" && options.points == "-")
        throw Error(Errc::Usage, "the mesh and the points cannot both come from stdin; give one of them as a file");
    const io::RecordFormat in_format = resolveRecordFormat(options.points, options.points_format);

    const io::ReadResult read = readInput(options.input);
    printWarnings(read.report.warnings);
    const Mesh& mesh = read.mesh;
    const std::vector<Vec3> points = io::parsePoints(io::readFileBytes(options.points), in_format, options.points);
    const double tolerance = absoluteTolerance(bounds(mesh), options.surface_rel);

    // Both methods judge the surface after the weld (DESIGN.md §5).
    const Weld weld = weldPositions(mesh.positions, absoluteTolerance(bounds(mesh), options.weld_rel));
    const EdgeFacts e = analyzeEdges(mesh.triangles, weld);
    const bool solid = !mesh.triangles.empty() && e.closed && e.consistently_oriented;
    if (by_ray && !solid)
        throw Error(Errc::Geometry, options.input.path + ": --method ray needs a closed, consistently oriented mesh (" +
                                        std::to_string(e.boundary_edges) + " boundary edges, " +
                                        std::to_string(e.nonmanifold_edges) + " non-manifold edges" +
                                        (e.consistently_oriented ? "" : ", inconsistent orientation") +
                                        "); use --method winding, which works on any mesh");
    // The welded triangles (corners replaced by their representatives, collapsed
    // ones dropped) are what was judged closed, so the ray traces them: a ray must
    // not slip through a crack the weld closed.
    std::vector<Triangle> welded;
    bool inward = false;
    if (solid) {
        welded.reserve(mesh.triangles.size());
        for (const Triangle& t : mesh.triangles) {
            const Triangle w{weld.representative[t[0]], weld.representative[t[1]], weld.representative[t[2]]};
            if (w[0] != w[1] && w[1] != w[2] && w[2] != w[0]) welded.push_back(w);
        }
        // note: a closed, consistent surface facing inward has winding number -1
        // inside; both methods turn it outward (as massprops does), so that
        // `inside` and `winding` agree and do not depend on the method.
        inward = integrateVolume(mesh.positions, welded).volume < 0;
        if (inward) {
            for (Triangle& t : welded) std::swap(t[1], t[2]);
            warn(options.input.path + ": the closed surface faces inward (negative signed volume, winding number -1 "
                                      "inside); points are classified against it turned outward (solidkit check --fix "
                                      "writes it outward)");
        }
    }
    // Both methods measure the distance to the surface (for on_surface) with the winding hierarchy.
    const WindingNumber winding(mesh.positions, mesh.triangles);
    std::unique_ptr<RayTracer> tracer;
    if (by_ray) tracer = std::make_unique<RayTracer>(mesh.positions, welded);

    std::vector<Verdict> verdicts(points.size());
    parallelChunks(points.size(), kChunk, options.threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Vec3 p = points[i];
            Verdict& v = verdicts[i];
            v.on_surface = winding.distance(p, tolerance) <= tolerance;
            if (by_ray) {
                const RayContainment c = containsByRay(*tracer, p);
                v.inside = c.inside;
                v.winding = static_cast<double>(c.winding);
            } else {
                v.winding = inward ? 0.0 - winding.at(p) : winding.at(p);  // 0 - 0 is +0, not -0
                v.inside = v.winding > 0.5;
            }
        }
    });
    OutputBuffer out;
    for (const Verdict& v : verdicts) {
        if (*out_format == io::RecordFormat::Ndjson) {
            out.text(v.inside ? "{\"inside\":true,\"winding\":" : "{\"inside\":false,\"winding\":").number(v.winding);
            out.text(v.on_surface ? ",\"on_surface\":true}\n" : ",\"on_surface\":false}\n");
        } else {
            out.text(v.inside ? "1 " : "0 ").number(v.winding).text(v.on_surface ? " 1\n" : " 0\n");
        }
    }
    writeOutput(options.output, out.str());
    return kExitOk;
}

}  // namespace

void registerInside(CLI::App& app, Action& action) {
    auto options = std::make_shared<InsideOptions>();
    CLI::App* cmd = app.add_subcommand("inside", "Classify points as inside or outside a mesh (winding number or ray test)");
    addInputOptions(*cmd, options->input);
    addRecordOptions(*cmd, "points", "x y z", options->points, options->points_format);
    cmd->add_option("--method", options->method, "winding (default: any mesh, soups too) or ray (closed meshes: slide 18)")
        ->check(CLI::IsMember({"winding", "ray"}));
    cmd->add_option("--surface-tolerance", options->surface_rel,
                    "points closer to the surface than this fraction of the bounding-box diagonal are on_surface")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    addWeldToleranceOption(*cmd, options->weld_rel);
    addQueryOutputOptions(*cmd, {"ndjson", "text"}, options->output, options->output_format, options->threads);
    cmd->footer(helpFooter("solidkit inside part.stl --points probes.xyz --method winding"));
    cmd->callback([options, &action] { action = [options] { return runInside(*options); }; });
}

}  // namespace solidkit::cli
