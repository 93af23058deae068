// solidkit simplify-hull: a convex hull within a vertex, plane or error budget
// (an engine's limits), inner (corners are input points) or outer (contains
// every input point), with its error measured against the full hull.
#include <memory>
#include <optional>

#include "command.h"
#include "convex_output.h"
#include "ops/hull.h"

namespace solidkit::cli {
namespace {

struct SimplifyCommandOptions {
    InputOptions input;
    std::string output;
    std::string output_format;
    std::optional<size_t> max_vertices, max_planes, max_faces_per_vertex;
    std::optional<double> max_error_rel;
    std::string mode;    // empty: inner, or outer when only a plane budget is given
    std::string preset;  // empty, physx, physx-gpu, jolt
    bool polygons = false;
    bool ascii = false;
    bool details = false;
};

int runSimplifyHull(const SimplifyCommandOptions& options) {
    ops::SimplifyRequest request;
    request.max_vertices = options.max_vertices;
    request.max_planes = options.max_planes;
    request.max_faces_per_vertex = options.max_faces_per_vertex;
    request.max_error_rel = options.max_error_rel;
    request.mode = options.mode;
    request.preset = options.preset;
    request.details = options.details;
    ops::simplifyPlan(request);  // usage errors before the input is read

    const io::WriteOptions write = convexWriteOptions(options.output, options.output_format, options.ascii, options.polygons);
    // Binary STL, glTF and GLB store float32: outer corners are pushed past that rounding.
    request.float32_corners = io::storesFloat32(*write.format, write);
    const io::ReadResult read = readInput(options.input);
    printWarnings(read.report.warnings);
    const ops::SimplifyResult result = ops::simplifyHullOf(read.mesh.positions, request);

    const io::WriteReport written = writeConvex(result.result.polyhedron, options.output, write, options.polygons);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("simplify-hull");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = convexOutputJson(options.output, written, options.polygons);
    ops::appendFields(out, result.report);
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerSimplifyHull(CLI::App& app, Action& action) {
    auto options = std::make_shared<SimplifyCommandOptions>();
    CLI::App* cmd = app.add_subcommand("simplify-hull", "A convex hull within a vertex, plane or error budget, inner or outer, with its error");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "hull mesh file, or - for stdout (needs --output-format)")->required();
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    cmd->add_option("--max-vertices", options->max_vertices, "at most this many corners (>= 4)");
    cmd->add_option("--max-planes", options->max_planes, "at most this many planes (faces; >= 4)");
    cmd->add_option("--max-faces-per-vertex", options->max_faces_per_vertex, "at most this many planes at one corner (>= 3)");
    cmd->add_option("--max-error", options->max_error_rel,
                    "stop once the hull is this close to the full hull (fraction of the bounding-box diagonal)")
        ->check(CLI::Range(0.0, 1.0));
    cmd->add_option("--mode", options->mode,
                    "inner: corners are input points, inside the full hull (default); outer: a subset of the full "
                    "hull's planes, containing every point (the default when only --max-planes is given)")
        ->check(CLI::IsMember({"inner", "outer"}));
    cmd->add_option("--preset", options->preset, "an engine's limits: physx (255 vertices, 255 polygons), physx-gpu "
                                                 "(64, 64, 32 faces per vertex), jolt (256 vertices)")
        ->check(CLI::IsMember({"physx", "physx-gpu", "jolt"}));
    cmd->add_flag("--polygons", options->polygons, "write each face as one convex polygon (OBJ, OFF, PLY)");
    cmd->add_flag("--json", options->details, "also report each corner's input index (inner) or each plane's full-hull face (outer)");
    cmd->footer(helpFooter("solidkit simplify-hull scan.ply -o collider.obj --preset physx-gpu --mode outer"));
    cmd->callback([options, &action] { action = [options] { return runSimplifyHull(*options); }; });
}

}  // namespace solidkit::cli
