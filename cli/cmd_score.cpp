// solidkit score: the quality of a convex decomposition, any tool's, against
// the closed mesh it stands for (docs/score.md).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "command.h"
#include "progress.h"
#include "ops/hull.h"
#include "ops/solid_input.h"
#include "core/base/tolerance.h"
#include "core/check/solid_surface.h"
#include "core/decompose/decompose.h"
#include "core/decompose/score.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"

namespace solidkit::cli {
namespace {

struct ScoreCommandOptions {
    InputOptions mesh;
    InputOptions hulls;                  // a file of parts, or a folder of files
    std::optional<double> concavity_unit;  // mesh units; default half MESH's longest side
    double weld_rel = kDefaultRelTol;
    int threads = 0;
    bool details = false;
    std::string preprocess = "auto";  // auto | on | off, as decompose's
};


// The hulls: each part of a file, or each mesh file of a folder (sorted by
// name, files of other extensions skipped), as its convex hull.
struct Hulls {
    PartHulls parts;
    io::Json input;
};

Hulls readHulls(const ScoreCommandOptions& options, double tol) {
    namespace fs = std::filesystem;
    Hulls out;
    const std::string& path = options.hulls.path;
    std::error_code ec;
    // note: said here, since the reader would take a missing folder's name
    // for a file without an extension (and name --format, which is MESH's).
    if (path != "-" && !fs::exists(path, ec))
        throw Error(Errc::InvalidInput, path + ": no such file or folder; give HULLS as a mesh file or a folder of mesh files");
    if (path != "-" && fs::is_directory(path, ec)) {
        std::vector<fs::path> files;
        for (const fs::directory_entry& e : fs::directory_iterator(path, ec))
            if (e.is_regular_file(ec) && io::formatFromPath(e.path())) files.push_back(e.path());
        if (ec) throw Error(Errc::InvalidInput, path + ": cannot list the folder (" + ec.message() + "); check its permissions");
        // Decision: sorted by the file name's bytes, so the order (and the
        // hulls' names) are the same on any file system.
        std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
        setErrorSubject(path);
        if (files.empty())
            throw Error(Errc::Geometry, "no mesh files in the folder (obj, off, ply, stl, gltf, glb); give one file per hull");
        for (const fs::path& f : files) {
            // Decision: one file is one hull, whatever parts it has.
            InputOptions one{f.string(), {}};
            io::ReadResult read = readInput(one, options.threads);
            printWarnings(read.report.warnings);
            read.mesh.triangle_parts.clear();
            read.mesh.parts.clear();
            PartHulls h = hullsOfParts(read.mesh, tol);
            if (!h.flat.empty()) {
                out.parts.flat.push_back(f.filename().string());
                continue;
            }
            if (h.hulls.empty()) throw Error(Errc::Geometry, "no triangles; each file of a hulls folder is one hull");
            out.parts.hulls.push_back(std::move(h.hulls[0]));
            out.parts.names.push_back(f.filename().string());
            out.parts.part_vertices.push_back(h.part_vertices[0]);
            out.parts.convex.push_back(h.convex[0]);
            out.parts.nonconvex += h.nonconvex;
        }
        if (out.parts.hulls.empty())
            throw Error(Errc::Geometry, "every file is flat (its points span fewer than three dimensions); a hull needs volume");
        out.input = io::Json{{"path", path}, {"kind", "folder"}, {"files", files.size()}};
        return out;
    }
    io::ReadResult read = readInput(options.hulls, options.threads);
    printWarnings(read.report.warnings);
    out.parts = hullsOfParts(read.mesh, tol);
    if (out.parts.hulls.empty() && !out.parts.flat.empty())
        throw Error(Errc::Geometry, "every part is flat (its points span fewer than three dimensions); a hull needs volume");
    if (out.parts.hulls.empty())
        throw Error(Errc::Geometry, "no parts with triangles; give the hulls as an OBJ with one o or g per hull, a glTF with one node "
                                    "per hull, or a folder of meshes");
    out.input = inputJson(options.hulls, read.report);
    out.input["kind"] = "file";
    out.input["parts"] = read.mesh.hasParts() ? read.mesh.parts.size() : size_t{1};
    return out;
}

int runScore(const ScoreCommandOptions& options) {
    if (options.mesh.path == "-" && options.hulls.path == "-")
        throw Error(Errc::Usage, "MESH and HULLS: both are stdin; give at most one of them as -");
    const Clock::time_point start = Clock::now();
    std::vector<std::string> warnings;
    io::ReadResult read = readInput(options.mesh, options.threads);
    printWarnings(read.report.warnings);
    const Aabb box = bounds(read.mesh);
    const double tol = absoluteTolerance(box, options.weld_rel);
    // MESH as decompose prepares it (src/ops/solid_input.h), an open one rebuilt
    // as decompose rebuilds it at its default threshold: a decomposition is
    // scored against the surface it was made from.
    ops::SolidInputOptions solid_options;
    solid_options.preprocess = options.preprocess;
    solid_options.threshold = DecomposeOptions{}.concavity * concavityUnit(box);
    solid_options.cell = ops::kPreprocessCellFraction * solid_options.threshold;
    solid_options.weld_tolerance = tol;
    solid_options.threads = options.threads;
    solid_options.purpose = "a score measures hulls against a solid";
    solid_options.verb = "scored";
    // The stages' shares of a typical run (spot_loop4 against its 64-corner
    // hull: preprocess 2.2 s, fit 3.3, coverage 0.4, hausdorff 1.5).
    ProgressBar bar("score");
    bar.update("preprocess", 0.0, "");
    ops::SolidInput prepared = ops::solidInput(read.mesh, solid_options, warnings);
    const Mesh& solid = prepared.solid;
    // Its time goes with the others in "seconds" (the rest of the report is the same on every run).
    const double preprocess_s = prepared.preprocess["seconds"].get<double>();
    prepared.preprocess.erase("seconds");
    const double mesh_volume = signedVolume(solid.positions, solid.triangles);
    const double diagonal = box.diagonal();

    const Hulls hulls = readHulls(options, tol);
    const std::vector<ConvexPolyhedron>& h = hulls.parts.hulls;
    if (!hulls.parts.flat.empty()) {
        std::string names;
        for (size_t i = 0; i < hulls.parts.flat.size() && i < 5; ++i) names += (i ? ", " : "") + hulls.parts.flat[i];
        if (hulls.parts.flat.size() > 5) names += ", ...";
        warnings.push_back(std::to_string(hulls.parts.flat.size()) + " of " + std::to_string(h.size() + hulls.parts.flat.size()) +
                           " hulls are flat (their points span fewer than three dimensions: " + names +
                           "); they enclose nothing and are left out of the score");
    }
    if (hulls.parts.nonconvex > 0)
        warnings.push_back(std::to_string(hulls.parts.nonconvex) + " of " + std::to_string(h.size()) +
                           " hulls are not convex (a triangle off their hull's faces); each is scored as its convex hull");
    setErrorSubject(options.mesh.path == "-" ? "<stdin>" : options.mesh.path);
    const double read_s = since(start);

    ConcavityOptions sampling;
    sampling.unit = options.concavity_unit ? *options.concavity_unit : concavityUnit(box);
    const double unit = sampling.unit;
    Clock::time_point t = Clock::now();
    bar.update("fit", 0.3, "");
    const std::vector<HullFit> fits = hullFits(solid, h, sampling, options.threads);
    const double fit_s = since(t);
    t = Clock::now();
    bar.update("coverage", 0.75, "");
    const SurfaceCover cover = surfaceCover(solid, h, tol, sampling, options.threads);
    const double cover_s = since(t);
    t = Clock::now();
    bar.update("hausdorff", 0.8, "");
    const double to_solid = hullsToSolid(solid, h, sampling, options.threads);
    const double to_solid_s = since(t);
    t = Clock::now();
    bar.update("overlap", 1.0, "");
    const HullOverlap overlap = hullOverlap(h, options.threads);
    const double overlap_s = since(t);
    bar.clear();

    io::Json per_hull = io::Json::array();
    double worst = 0, outside = 0;
    size_t total_vertices = 0;
    for (size_t i = 0; i < h.size(); ++i) {
        const HullFit& f = fits[i];
        worst = std::max(worst, f.concavity.value());
        outside += f.volume - f.part_volume;
        total_vertices += h[i].vertices().size();
        io::Json j{{"name", hulls.parts.names[i]},
                   {"vertices", h[i].vertices().size()},
                   {"planes", h[i].faceCount()},
                   {"volume", f.volume},
                   {"part_volume", f.part_volume},
                   {"concavity", f.concavity.value() / unit},
                   {"part_vertices", hulls.parts.part_vertices[i]},
                   {"convex", static_cast<bool>(hulls.parts.convex[i])}};
        if (options.details) ops::addHullDetails(j, h[i]);
        per_hull.push_back(std::move(j));
    }
    const auto relative = [](double x, double to) { return to > 0 ? x / to : 0.0; };
    io::Json out;
    out["solidkit"] = header("score");
    out["input"] = inputJson(options.mesh, read.report);
    out["hulls_input"] = hulls.input;
    out["unit"] = unit;
    out["diagonal"] = diagonal;
    out["mesh_volume"] = mesh_volume;
    out["hull_count"] = h.size();
    out["total_vertices"] = total_vertices;
    out["nonconvex_parts"] = hulls.parts.nonconvex;
    out["flat_parts"] = hulls.parts.flat;
    out["concavity"] = worst / unit;
    out["hausdorff_hulls_to_mesh"] = relative(to_solid, diagonal);
    out["hausdorff_mesh_to_hulls"] = relative(cover.max_distance, diagonal);
    out["coverage"] = cover.coverage;
    out["samples"] = cover.samples;
    out["volume_outside"] = outside;
    out["volume_outside_rel"] = relative(outside, mesh_volume);
    out["overlap"] = overlap.volume;
    out["overlap_rel"] = relative(overlap.volume, mesh_volume);
    out["overlap_pairs"] = overlap.pairs;
    out["hulls"] = std::move(per_hull);
    out["preprocess"] = std::move(prepared.preprocess);
    out["seconds"] = io::Json{{"read", read_s - preprocess_s}, {"preprocess", preprocess_s}, {"fit", fit_s},         {"coverage", cover_s},
                              {"hausdorff", to_solid_s}, {"overlap", overlap_s}, {"total", since(start)}};
    out["warnings"] = warnings;
    printWarnings(warnings);
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerScore(CLI::App& app, Action& action) {
    auto options = std::make_shared<ScoreCommandOptions>();
    CLI::App* cmd = app.add_subcommand("score", "The quality of a convex decomposition (any tool's) against its closed mesh");
    cmd->add_option("MESH", options->mesh.path, "the closed mesh the hulls stand for (obj, off, ply, stl, gltf, glb), or - for stdin")
        ->required();
    cmd->add_option("HULLS", options->hulls.path,
                    "the hulls: a file with one part per hull (OBJ o/g, glTF nodes), a folder with one mesh file per hull, or -")
        ->required();
    cmd->add_option("--format", options->mesh.format, "MESH's format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    cmd->add_option("--hulls-format", options->hulls.format, "HULLS's format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    cmd->add_option("--concavity-unit", options->concavity_unit,
                    "mesh units per unit of the reported concavity (default: half MESH's longest bounding-box side, CoACD's unit)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--json", options->details, "also report each hull's corners and planes");
    cmd->add_option("--preprocess", options->preprocess,
                    "auto: score against the closed surface decompose rebuilds (at its default threshold) when MESH is not "
                    "closed, manifold and consistently oriented, else MESH as it is; on: always rebuild; off: refuse such "
                    "MESH (exit 4)")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
    addWeldToleranceOption(*cmd, options->weld_rel);
    addThreadsOption(*cmd, options->threads, "threads for the hulls' fits, the samples, the overlaps and a rebuild");
    cmd->footer(helpFooter("solidkit score chair.obj chair_hulls.obj"));
    cmd->callback([options, &action] { action = [options] { return runScore(*options); }; });
}

}  // namespace solidkit::cli
