// solidkit check: is this mesh a solid? Every defect counted and located, a
// verdict per property, and exit 1 when a required one fails, so that the
// command is a CI step by itself. --fix writes what can be repaired without
// guessing.
#include <memory>

#include "command.h"
#include "progress.h"
#include "core/check/repair.h"
#include "ops/check.h"

namespace solidkit::cli {
namespace {

struct CheckCommandOptions {
    InputOptions input;
    double weld_rel = kDefaultRelTol;
    std::string require = "solid";
    size_t max_examples = 10;
    bool skip_self_intersections = false;
    int threads = 0;
    std::string fix;            // empty: no repaired mesh
    std::string output_format;  // of --fix; empty: from its extension
};

int runCheck(const CheckCommandOptions& options) {
    ops::CheckRequest request;
    request.weld_rel = options.weld_rel;
    request.max_examples = options.max_examples;
    request.self_intersections = !options.skip_self_intersections;
    request.require = options.require;
    request.threads = options.threads;
    ops::requiredProperties(request);  // a usage error before the input is read
    std::optional<io::WriteOptions> write;
    if (!options.fix.empty()) {
        write = meshWriteOptions(options.fix, options.output_format, false, options.threads);  // binary: check has no --ascii
        if (options.fix == "-") throw Error(Errc::Usage, "--fix -: the report is on stdout; write the repaired mesh to a file");
    }
    const io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    const Mesh& mesh = read.mesh;
    ProgressBar bar("check");
    if (bar.enabled()) request.progress = [&bar](std::string_view pass, double done) { bar.update(pass, done, ""); };
    const ops::CheckResult result = ops::checkMesh(mesh, request);
    bar.clear();
    const SolidCheck& c = result.check;
    const double tol = result.weld_tolerance;

    io::Json out;
    out["solidkit"] = header("check");
    out["input"] = inputJson(options.input, read.report);
    ops::appendFields(out, result.report);

    if (write) {
        // A mesh with nothing to repair is written as it was read, attributes
        // and all (self-intersections are not repaired, so they do not count).
        const bool clean = c.closed() && c.manifold() && c.oriented() && c.outward() &&
                           c.degenerate_triangles.count == 0 && c.duplicate_triangles.count == 0;
        io::Json fix;
        fix["output"] = options.fix;
        if (clean) {
            const io::WriteReport w = io::writeMesh(mesh, options.fix, *write);
            printWarnings(w.warnings);
            fix["changed"] = false;
        } else {
            const RepairResult repaired = repairMesh(mesh, tol);
            const io::WriteReport w = io::writeMesh(repaired.mesh, options.fix, *write);
            printWarnings(w.warnings);
            const RepairReport& r = repaired.report;
            fix["changed"] = true;
            fix["vertices_welded"] = r.vertices_welded;
            fix["degenerate_dropped"] = r.degenerate_dropped;
            fix["duplicates_dropped"] = r.duplicates_dropped;
            fix["triangles_flipped"] = r.triangles_flipped;
            fix["components_reversed"] = r.components_reversed;
            fix["nonorientable_pieces"] = r.nonorientable_pieces;
            fix["attributes_dropped"] = mesh.hasUvs() || mesh.hasNormals() || mesh.hasSkin() || mesh.hasParts();
            request.progress = nullptr;
            request.max_examples = 0;
            fix["verdicts"] = ops::checkMesh(repaired.mesh, request).report["verdicts"];
        }
        out["fix"] = std::move(fix);
    }
    out["warnings"] = read.report.warnings;
    printJson(out);
    return result.passed ? kExitOk : kExitCheckFailed;
}

}  // namespace

void registerCheck(CLI::App& app, Action& action) {
    auto options = std::make_shared<CheckCommandOptions>();
    CLI::App* cmd = app.add_subcommand("check", "Is this mesh a solid? Every defect counted and located; exit 1 when a required property fails");
    addInputOptions(*cmd, options->input);
    addWeldToleranceOption(*cmd, options->weld_rel);
    cmd->add_option("--require", options->require,
                    "comma-separated properties that must hold: closed, manifold, oriented, outward, "
                    "self_intersection_free, no_degenerate_triangles, no_duplicate_triangles, no_t_junctions, "
                    "solid (the first five)")
        ->capture_default_str();
    cmd->add_option("--max-examples", options->max_examples, "examples listed per finding (and components listed)")
        ->capture_default_str();
    cmd->add_flag("--no-self-intersections", options->skip_self_intersections,
                  "skip the self-intersection pass (the slowest); then solid and self_intersection_free are null");
    addThreadsOption(*cmd, options->threads, "threads for the weld, the self-intersection pass and writing --fix");
    cmd->add_option("--fix", options->fix,
                    "write a repaired mesh: vertices welded, degenerate and duplicate triangles dropped, pieces "
                    "oriented consistently and closed ones outward (a mesh that needs none of it is written unchanged)");
    cmd->add_option("--output-format", options->output_format, "format of --fix (default: from its extension)")
        ->check(CLI::IsMember(formatNames()));
    cmd->footer(helpFooter("solidkit check asset.glb --require closed,manifold || exit 1"));
    cmd->callback([options, &action] { action = [options] { return runCheck(*options); }; });
}

}  // namespace solidkit::cli
