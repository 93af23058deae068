// solidkit crop: cut a closed mesh by planes, a box, or a convex mesh, with
// closed caps; or subtract a convex mesh as closed pieces (docs/crop.md).
#include <memory>

#include "command.h"
#include "core/base/tolerance.h"
#include "io/file_guard.h"
#include "ops/crop.h"

namespace solidkit::cli {
namespace {

struct CropCommandOptions {
    InputOptions input;
    std::string output;         // empty: report only
    std::string output_format;  // empty: from the output's extension
    bool ascii = false;
    std::vector<std::string> planes;  // nx,ny,nz,d each
    std::string box;                  // x0,y0,z0,x1,y1,z1
    std::string keep = "below";
    std::string with;      // a convex mesh to intersect with
    std::string subtract;  // a convex mesh to remove
    bool allow_open = false;
    double cap_uv = 1;
    bool details = false;
    double weld_rel = kDefaultRelTol;
    int threads = 0;
    int quantize = 0;  // K: plane normals rounded to integers in [-K, K] (0: planes as given)
};

// The planes the options name, in order: every --plane, then the box's six.
std::vector<Plane> namedPlanes(const CropCommandOptions& options) {
    std::vector<Plane> planes;
    for (const std::string& text : options.planes) {
        const std::vector<double> v = parseNumbers(text, 4, "--plane", "nx,ny,nz,d (keeps nx*x + ny*y + nz*z + d <= 0)");
        if (v[0] == 0 && v[1] == 0 && v[2] == 0)
            throw Error(Errc::Usage, "--plane " + text + ": the normal is zero; give a nonzero nx,ny,nz");
        planes.push_back(Plane{{v[0], v[1], v[2]}, v[3]});
    }
    if (!options.box.empty()) {
        const std::vector<double> v = parseNumbers(options.box, 6, "--box", "x0,y0,z0,x1,y1,z1 with x0 < x1, y0 < y1, z0 < z1");
        const std::vector<Plane> box = ops::boxPlanes({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, ops::Caller::Cli);
        planes.insert(planes.end(), box.begin(), box.end());
    }
    return planes;
}

// The outward planes of a convex mesh's hull, read from `path`.
std::vector<Plane> convexPlanes(const std::string& path, std::vector<std::string>& warnings) {
    const io::ReadResult read = readInput(InputOptions{path, ""});
    printWarnings(read.report.warnings);
    return ops::convexPlanes(read.mesh, path, warnings);
}

int runCrop(const CropCommandOptions& options) {
    if (!options.subtract.empty() && (!options.planes.empty() || !options.box.empty() || !options.with.empty()))
        throw Error(Errc::Usage, "--subtract: removes a convex and does not combine with --plane, --box or --with; subtract first, then crop its output");
    if (options.planes.empty() && options.box.empty() && options.with.empty() && options.subtract.empty())
        throw Error(Errc::Usage, "crop: nothing to cut by; give --plane, --box, --with or --subtract");
    const std::string& tool = options.subtract.empty() ? options.with : options.subtract;
    if (!tool.empty() && tool == "-" && options.input.path == "-")
        throw Error(Errc::Usage, "-: the input and the convex cannot both be stdin; give one of them as a file");
    std::optional<io::WriteOptions> write;
    if (!options.output.empty()) {
        write = meshWriteOptions(options.output, options.output_format, options.ascii, options.threads);
    }

    ops::CropRequest request;
    request.planes = namedPlanes(options);
    std::vector<std::string> warnings;
    if (!tool.empty()) {
        const std::vector<Plane> convex = convexPlanes(tool, warnings);
        request.planes.insert(request.planes.end(), convex.begin(), convex.end());
    }
    request.keep = options.keep;
    request.subtract = !options.subtract.empty();
    request.allow_open = options.allow_open;
    request.cap_uv = options.cap_uv;
    request.weld_rel = options.weld_rel;
    request.quantize = options.quantize;
    request.float32_output = write && io::storesFloat32(*write->format, *write);
    request.details = options.details;
    request.threads = options.threads;

    // The input: read last, so that the core's errors from here on name it.
    io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    // Refused now rather than after the cut: the one write path refuses it too.
    if (write) io::refuseInputOverwrite(options.output);
    ops::CropResult result = ops::cropMesh(std::move(read.mesh), request);
    warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());

    io::WriteReport written;
    if (write) {
        written = io::writeMesh(result.output, options.output, *write);
        for (const std::string& d : written.dropped) warn(std::string(io::formatName(*write->format)) + " cannot hold " + d + ": dropped");
        printWarnings(written.warnings);
    }
    printWarnings(warnings);
    if (options.output == "-") return kExitOk;  // the mesh went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("crop");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = write ? io::Json{{"path", options.output}, {"format", io::formatName(written.format)}, {"encoding", written.encoding}}
                          : io::Json(nullptr);
    ops::appendFields(out, result.report);
    out["dropped"] = written.dropped;
    out["warnings"] = warnings;
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerCrop(CLI::App& app, Action& action) {
    auto options = std::make_shared<CropCommandOptions>();
    CLI::App* cmd = app.add_subcommand("crop", "Cut a closed mesh by planes, a box or a convex mesh, with closed caps; or subtract a convex");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "output mesh file, or - for stdout (needs --output-format)");
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    cmd->add_option("--plane", options->planes, "nx,ny,nz,d: keep the side where nx*x + ny*y + nz*z + d <= 0 (repeatable)");
    cmd->add_option("--box", options->box, "x0,y0,z0,x1,y1,z1: keep what is inside the box (six planes)");
    cmd->add_option("--keep", options->keep, "below: inside every plane; above: the rest, one piece per plane; both")
        ->check(CLI::IsMember({"below", "above", "both"}))
        ->capture_default_str();
    cmd->add_option("--with", options->with, "a convex mesh: keep what is inside it (its hull's planes)");
    cmd->add_option("--subtract", options->subtract, "a convex mesh: remove it; the rest as closed pieces, one per plane it cuts by");
    cmd->add_flag("--allow-open", options->allow_open, "cut a surface that is not closed, without caps (default: exit 4)");
    cmd->add_option("--cap-uv", options->cap_uv, "cap texture coordinates: plane coordinates divided by this length (mesh units)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_flag("--json", options->details, "also report the output's parts (name and triangles)");
    cmd->add_option("--quantize", options->quantize,
                    "round every plane to integer normals in [-K, K] on one grid (1 to 5: corners can then never be closer than the tolerance)")
        ->check(CLI::Range(1, 5));
    addWeldToleranceOption(*cmd, options->weld_rel);
    addThreadsOption(*cmd, options->threads, "threads for the cut, the checks, the volumes and writing");
    cmd->footer(helpFooter("solidkit crop statue.glb -o base.glb --plane 0,0,1,-0.1"));
    cmd->callback([options, &action] { action = [options] { return runCrop(*options); }; });
}

}  // namespace solidkit::cli
