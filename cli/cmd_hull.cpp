// solidkit hull: the exact convex hull of a mesh's vertices or a point cloud,
// written as a closed, outward mesh, with a JSON report that verifies it.
#include <memory>

#include "command.h"
#include "convex_output.h"
#include "core/convex/hull.h"
#include "core/base/tolerance.h"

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
};

// (n, d) as [nx, ny, nz, d]; adding 0.0 turns -0 into 0.
io::Json planeJson(const Plane& p) { return io::Json::array({p.n.x + 0.0, p.n.y + 0.0, p.n.z + 0.0, p.d + 0.0}); }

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
    const ConvexHull hull = convexHull(points, HullOptions{options.rel_tol});
    const ConvexPolyhedron& c = hull.polyhedron;

    // The verification pass: no input point may be above a face plane by more
    // than the tolerance. A failure here is solidkit's bug, not the input's.
    Aabb box;
    for (const Vec3& p : points) box.grow(p);
    const double tolerance = absoluteTolerance(box, options.rel_tol);
    const double outside = maxOutsideDistance(c, points);
    if (!(outside <= tolerance))
        throw Error(Errc::Internal, options.input.path + ": an input point is " + std::to_string(outside) +
                                        " outside the hull, beyond the tolerance " + std::to_string(tolerance) +
                                        "; please report this input");

    const std::vector<Triangle> triangles = triangulateFaces(c.boundary);
    io::WriteReport written;
    if (write) written = writeConvex(c, options.output, *write, options.polygons);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("hull");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? convexOutputJson(options.output, written, options.polygons) : io::Json(nullptr);
    out["points"] = points.size();
    out["vertices"] = c.vertices().size();
    out["faces"] = options.polygons ? c.faceCount() : triangles.size();
    out["planes"] = c.faceCount();
    out["triangles"] = triangles.size();
    out["volume"] = volume(c);
    out["area"] = area(c);
    out["tolerance"] = tolerance;
    out["max_outside_distance"] = outside;
    out["max_outside_distance_rel"] = box.diagonal() > 0 ? outside / box.diagonal() : 0.0;
    if (options.details) {
        out["vertex_sources"] = hull.source;
        io::Json planes = io::Json::array();
        for (const Plane& p : c.planes) planes.push_back(planeJson(p));
        out["face_planes"] = std::move(planes);
        if (!options.polygons) {
            // Which plane each output triangle lies in (triangles come face by face).
            std::vector<uint32_t> plane_of;
            plane_of.reserve(triangles.size());
            for (uint32_t f = 0; f < c.faceCount(); ++f)
                plane_of.insert(plane_of.end(), c.boundary.face(f).size() - 2, f);
            out["triangle_planes"] = plane_of;
        }
    }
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
    cmd->footer(helpFooter("solidkit hull scan.ply -o hull.obj --polygons"));
    cmd->callback([options, &action] { action = [options] { return runHull(*options); }; });
}

}  // namespace solidkit::cli
