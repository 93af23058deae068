// solidkit simplify-hull: a convex hull within a vertex, plane or error budget
// (an engine's limits), inner (corners are input points) or outer (contains
// every input point), with its error measured against the full hull.
#include <memory>
#include <optional>

#include "command.h"
#include "convex_output.h"
#include "core/convex/simplify_hull.h"
#include "core/base/tolerance.h"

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

// Engine limits, from their documentation: PhysX's PxConvexMeshDesc (at most
// 255 vertices and 255 polygons; GPU-compatible: 64 and 64, and 32 faces per
// vertex) and Jolt's ConvexHullShape::cMaxPointsInHull (256).
// The tighter of two limits, 0 meaning none.
size_t tighter(size_t a, size_t b) { return a == 0 ? b : b == 0 ? a : std::min(a, b); }

io::Json distanceJson(double d, double diag) { return io::Json{{"absolute", d}, {"relative", diag > 0 ? d / diag : 0.0}}; }

int runSimplifyHull(const SimplifyCommandOptions& options) {
    HullBudget budget;
    if (!options.preset.empty()) {
        // note: CLI11 has already checked the name against the presets' list.
        const std::optional<HullBudget> preset = engineBudget(options.preset);
        if (!preset) throw Error(Errc::Usage, "--preset " + options.preset + ": not an engine preset; use physx, physx-gpu or jolt");
        budget = *preset;
    }
    if (options.max_vertices) {
        if (*options.max_vertices < 4) throw Error(Errc::Usage, "--max-vertices " + std::to_string(*options.max_vertices) + ": a hull has at least 4 vertices; give 4 or more");
        budget.max_vertices = tighter(budget.max_vertices, *options.max_vertices);
    }
    if (options.max_planes) {
        if (*options.max_planes < 4) throw Error(Errc::Usage, "--max-planes " + std::to_string(*options.max_planes) + ": a hull has at least 4 planes; give 4 or more");
        budget.max_planes = tighter(budget.max_planes, *options.max_planes);
    }
    if (options.max_faces_per_vertex) {
        if (*options.max_faces_per_vertex < 3)
            throw Error(Errc::Usage, "--max-faces-per-vertex " + std::to_string(*options.max_faces_per_vertex) + ": at least 3 planes meet at a corner; give 3 or more");
        budget.max_faces_per_vertex = tighter(budget.max_faces_per_vertex, *options.max_faces_per_vertex);
    }
    if (budget.max_vertices == 0 && budget.max_planes == 0 && budget.max_faces_per_vertex == 0 && !options.max_error_rel)
        throw Error(Errc::Usage, "simplify-hull: no budget given; give --max-vertices, --max-planes, --max-error or --preset");
    const bool planes_only = options.max_planes && !options.max_vertices && options.preset.empty();
    const SimplifyMode mode = options.mode == "outer" || (options.mode.empty() && planes_only) ? SimplifyMode::Outer : SimplifyMode::Inner;

    const io::WriteOptions write = convexWriteOptions(options.output, options.output_format, options.ascii, options.polygons);

    const io::ReadResult read = readInput(options.input);
    printWarnings(read.report.warnings);
    const std::vector<Vec3>& points = read.mesh.positions;
    Aabb box;
    for (const Vec3& p : points) box.grow(p);
    const double diag = box.diagonal();
    if (options.max_error_rel) budget.max_error = *options.max_error_rel * diag;

    const ConvexHull full = convexHull(points);
    SimplifyOptions simplify;
    // Binary STL, glTF and GLB store float32: outer corners are pushed past that rounding.
    simplify.float32_corners = io::storesFloat32(*write.format, write);
    const SimplifiedHull result = simplifyHull(full, mode, budget, simplify);
    const ConvexPolyhedron& c = result.polyhedron;

    // Verification: the limits hold, and in outer mode every input point is
    // inside what is written: the exact hull of the written corners (the
    // copied planes would prove nothing). It is enough to test the full
    // hull's corners, which are input points whose exact hull holds every
    // other. A failure is solidkit's bug.
    const size_t per_vertex = maxFacesPerVertex(c);
    if ((budget.max_vertices && c.vertices().size() > budget.max_vertices) || (budget.max_planes && c.faceCount() > budget.max_planes) ||
        (budget.max_faces_per_vertex && per_vertex > budget.max_faces_per_vertex))
        throw Error(Errc::Internal, options.input.path + ": the simplified hull breaks its budget; please report this input");
    if (mode == SimplifyMode::Outer) {
        const ConvexHull written = convexHull(c.vertices());
        if (countOutside(written.polyhedron, full.polyhedron.vertices()) > 0) {
            throw Error(Errc::Internal, options.input.path + ": an input point is " +
                                            std::to_string(maxOutsideDistance(written.polyhedron, points)) +
                                            " outside the written outer hull; please report this input");
        }
    }
    const HullDistances d = hullDistances(c, full.polyhedron);

    const io::WriteReport written = writeConvex(c, options.output, write, options.polygons);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("simplify-hull");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = convexOutputJson(options.output, written, options.polygons);
    out["mode"] = mode == SimplifyMode::Inner ? "inner" : "outer";
    out["budget"] = io::Json{{"max_vertices", budget.max_vertices ? io::Json(budget.max_vertices) : io::Json(nullptr)},
                             {"max_planes", budget.max_planes ? io::Json(budget.max_planes) : io::Json(nullptr)},
                             {"max_faces_per_vertex", budget.max_faces_per_vertex ? io::Json(budget.max_faces_per_vertex) : io::Json(nullptr)},
                             {"max_error", options.max_error_rel ? distanceJson(budget.max_error, diag) : io::Json(nullptr)},
                             {"preset", options.preset.empty() ? io::Json(nullptr) : io::Json(options.preset)}};
    out["unchanged"] = result.unchanged;
    out["points"] = points.size();
    out["vertices"] = c.vertices().size();
    out["planes"] = c.faceCount();
    out["max_faces_per_vertex"] = per_vertex;
    out["triangles"] = c.boundary.corners.size() - 2 * c.faceCount();  // a fan per face
    out["volume"] = volume(c);
    out["full_hull"] = io::Json{{"vertices", full.polyhedron.vertices().size()}, {"planes", full.polyhedron.faceCount()},
                                {"volume", volume(full.polyhedron)}};
    out["max_outside_distance"] = distanceJson(mode == SimplifyMode::Outer ? 0.0 : d.full_to_result, diag);  // outer: proved 0 above
    if (mode == SimplifyMode::Outer)
        out["corners"] = io::Json{{"merged", result.corners_merged},
                                  {"max_push", distanceJson(result.max_corner_push, diag)},
                                  {"sliver_cuts", result.sliver_cuts}};
    out["hausdorff"] = io::Json{{"full_to_result", distanceJson(d.full_to_result, diag)},
                                {"result_to_full", distanceJson(d.result_to_full, diag)}};
    if (options.details) {
        if (mode == SimplifyMode::Inner) out["vertex_sources"] = result.vertex_source;
        else out["plane_sources"] = result.plane_source;
    }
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
