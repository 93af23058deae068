// solidkit hull: the exact convex hull of a mesh's vertices or a point cloud,
// written as a closed, outward mesh, with a JSON report that verifies it.
#include <memory>

#include "command.h"
#include "convex_output.h"
#include "ops/hull.h"

namespace solidkit::cli {
namespace {

struct HullCommandOptions {
    InputOptions input;
    std::string output;         // empty: report only
    std::string output_format;  // empty: from the output's extension
    bool polygons = false;      // merged convex faces instead of their triangles
    bool triangles = false;     // the default; accepted to say so explicitly
    bool ascii = false;
    bool details = false;       // --json: per-vertex input indices and per-face planes
    double rel_tol = kDefaultRelTol;
    int threads = 0;
};

int runHull(const HullCommandOptions& options) {
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) {
        write = convexWriteOptions(options.output, options.output_format, options.ascii, options.polygons);
        if (options.output == "-" && options.details)
            throw Error(Errc::Usage, "-o -: --json writes the report to stdout too; write the hull to a file to get both");
    }

    const io::ReadResult read = readInput(options.input);
    printWarnings(read.report.warnings);
    const std::vector<Vec3>& points = read.mesh.positions;
    const VerifiedHull verified = verifiedHull(points, HullOptions{options.rel_tol, options.threads});
    io::WriteReport written;
    if (write) written = writeConvex(verified.hull.polyhedron, options.output, *write, options.polygons);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("hull");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? convexOutputJson(options.output, written, options.polygons) : io::Json(nullptr);
    ops::appendFields(out, ops::hullReport(verified, points.size(), options.polygons, options.details));
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerHull(CLI::App& app, Action& action) {
    auto options = std::make_shared<HullCommandOptions>();
    CLI::App* cmd = app.add_subcommand("hull", "Exact convex hull of a mesh's vertices or a point cloud");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "hull mesh file, or - for stdout (needs --output-format)");
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    auto* polygons = cmd->add_flag("--polygons", options->polygons,
                                   "write each face as one convex polygon (coplanar triangles merged; OBJ, OFF, PLY)");
    auto* triangles = cmd->add_flag("--triangles", options->triangles, "write triangles (the default)");
    polygons->excludes(triangles);
    cmd->add_flag("--json", options->details, "also report every hull vertex's input index and every face's plane");
    cmd->add_option("--tolerance", options->rel_tol,
                    "refuse input flatter than this fraction of the bounding-box diagonal; the verification bound")
        ->check(CLI::Range(0.0, 1e-3))
        ->capture_default_str();
    addThreadsOption(*cmd, options->threads, "threads for handing large conflict lists to new faces (the same hull on any count)");
    cmd->footer(helpFooter("solidkit hull scan.ply -o hull.obj --polygons"));
    cmd->callback([options, &action] { action = [options] { return runHull(*options); }; });
}

}  // namespace solidkit::cli
