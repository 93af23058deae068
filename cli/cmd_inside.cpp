// solidkit inside: is each point inside the mesh? By the generalized winding
// number (any mesh, soups included) or by the ray test of the talk Interaction
// With 3D Geometry, slide 18 (closed meshes).
#include <memory>
#include <vector>

#include "command.h"
#include "progress.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/query/batch.h"
#include "core/query/raycast.h"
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

int runInside(const InsideOptions& options) {
    const bool by_ray = options.method == "ray";
    const auto out_format = io::parseRecordFormat(options.output_format);
    if (!out_format || (*out_format != io::RecordFormat::Ndjson && *out_format != io::RecordFormat::Text))
        throw Error(Errc::Usage, "--output-format " + options.output_format + ": use ndjson or text");
    if (options.input.path == "-" && options.points == "-")
        throw Error(Errc::Usage, "the mesh and the points cannot both come from stdin; give one of them as a file");
    const io::RecordFormat in_format = resolveRecordFormat(options.points, options.points_format);

    const io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    const Mesh& mesh = read.mesh;
    const std::vector<Vec3> points = io::parsePoints(io::readFileBytes(options.points), in_format, options.points);
    const double tolerance = absoluteTolerance(bounds(mesh), options.surface_rel);

    // Both methods judge the surface after the weld (docs/conventions.md, "Tolerances").
    const SolidSurface surface = solidSurface(mesh, absoluteTolerance(bounds(mesh), options.weld_rel));
    const EdgeFacts& e = surface.edges;
    if (by_ray && !surface.solid)
        throw Error(Errc::Geometry, options.input.path + ": --method ray needs a closed, consistently oriented mesh (" +
                                        surfaceFaults(e, surface.flipped_triangles).counts +
                                        "); use --method winding, which works on any mesh");
    // note: the ray traces the welded triangles, which are what was judged
    // closed (a ray must not slip through a crack the weld closed), and both
    // methods take an inward surface turned outward (as massprops does), so
    // that `inside` and `winding` agree and do not depend on the method.
    if (surface.inward)
        warn(options.input.path + ": the closed surface faces inward (negative signed volume, winding number -1 "
                                  "inside); points are classified against it turned outward (solidkit check --fix "
                                  "writes it outward)");
    // Both methods measure the distance to the surface (for on_surface) with the winding hierarchy.
    const WindingNumber winding(mesh.positions, mesh.triangles);
    std::unique_ptr<RayTracer> tracer;
    if (by_ray) tracer = std::make_unique<RayTracer>(mesh.positions, surface.welded);
    ProgressBar bar("inside");
    const std::vector<PointClass> verdicts = classifyPoints(Containment{winding, tracer.get(), surface.inward, tolerance}, points,
                                                            options.threads, bar.counter("classifying", points.size(), "points"));
    bar.clear();
    OutputBuffer out;
    for (const PointClass& v : verdicts) {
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
    cmd->add_option("--method", options->method, "winding (default: any mesh, soups too) or ray (closed meshes: the talk's slide 18)")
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
