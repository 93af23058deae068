// solidkit massprops: volume, centre of mass, inertia and principal frame of the
// solid a closed mesh bounds, optionally cross-checked with TetGen.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "ops/massprops.h"
#ifdef SOLIDKIT_HAVE_TETGEN
#include "verify/tetgen_volume.h"
#endif

namespace solidkit::cli {
namespace {

// Agreement the TetGen cross-check must reach (relative; the centre of mass
// relative to the bounding-box diagonal). When TetGen keeps the surface as given,
// its tetrahedra tile the same polyhedron and the routes differ by rounding only
// (measured on the corpus: below 2e-15). When it has to add Steiner points on the
// boundary, the boundary moves slightly (measured: up to 2.2e-6 on Fox.glb).
constexpr double kVerifyTolerancePreserved = 1e-9;
constexpr double kVerifyToleranceSteiner = 1e-5;

struct MasspropsOptions {
    InputOptions input;
    std::optional<double> density;
    std::optional<double> mass;
    std::string verify;  // "" or "tetgen"
    bool per_part = false;
    bool allow_open = false;
    double weld_rel = kDefaultRelTol;
    double verify_timeout_s = 60;
    int threads = 0;
};

double relativeDifference(double a, double b) {
    const double scale = std::max(std::fabs(a), std::fabs(b));
    return scale > 0 ? std::fabs(a - b) / scale : 0.0;
}

double frobenius(const Mat3& m) {
    double s = 0;
    for (const auto& row : m.m)
        for (double x : row) s += x * x;
    return std::sqrt(s);
}

// --verify tetgen: TetGen's volume integrals against the surface integrals, into
// out["verify"]; returns the exit status (kExitCheckFailed when they disagree).
int verifyWithTetgen(const Mesh& mesh, double tol, const Aabb& box, const MassProperties& result,
                     const MasspropsOptions& options, io::Json& out, std::vector<std::string>& warnings) {
#ifdef SOLIDKIT_HAVE_TETGEN
    const verify::TetgenVolume tet = verify::tetgenVolume(mesh, {tol, options.verify_timeout_s});
    const double tolerance = tet.surface_preserved ? kVerifyTolerancePreserved : kVerifyToleranceSteiner;
    VolumeIntegrals vi = tet.integrals;
    if (vi.volume < 0) vi = reversed(vi);
    const MassProperties ref = massProperties(vi, result.area, result.density);
    const double diag = box.diagonal();
    Mat3 diff;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) diff[i][j] = ref.inertia[i][j] - result.inertia[i][j];
    const double d_volume = relativeDifference(ref.volume, result.volume);
    const double d_com = length(ref.center_of_mass - result.center_of_mass) / diag;
    const double d_inertia = frobenius(diff) / std::max(frobenius(result.inertia), frobenius(ref.inertia));
    const bool agrees = d_volume <= tolerance && d_com <= tolerance && d_inertia <= tolerance;
    out["verify"] = io::Json{{"method", "tetgen"},
                             {"tetrahedra", tet.tetrahedra},
                             {"steiner_points", tet.steiner_points},
                             {"surface_preserved", tet.surface_preserved},
                             {"volume", ref.volume},
                             {"center_of_mass", io::toJson(ref.center_of_mass)},
                             {"inertia", io::toJson(ref.inertia)},
                             {"relative_difference", io::Json{{"volume", d_volume}, {"center_of_mass", d_com}, {"inertia", d_inertia}}},
                             {"tolerance", tolerance},
                             {"agrees", agrees}};
    if (agrees) return kExitOk;
    char buf[160];
    std::snprintf(buf, sizeof buf, "TetGen's integrals disagree with the surface integrals beyond %g relative", tolerance);
    warnings.push_back(buf);
    return kExitCheckFailed;
#else
    (void)mesh, (void)tol, (void)box, (void)result, (void)options, (void)out, (void)warnings;
    throw Error(Errc::Usage, "this solidkit was built without TetGen (SOLIDKIT_TETGEN=OFF); --verify tetgen is unavailable");
#endif
}

int runMassprops(const MasspropsOptions& options) {
    const io::ReadResult read = readInput(options.input, options.threads);
    const Mesh& mesh = read.mesh;
    ops::MassRequest request;
    request.density = options.density;
    request.mass = options.mass;
    request.per_part = options.per_part;
    request.allow_open = options.allow_open;
    request.weld_rel = options.weld_rel;
    request.threads = options.threads;
    request.subject = options.input.path;
    const ops::MassResult result = ops::massPropertiesOf(mesh, request);
    std::vector<std::string> warnings = read.report.warnings;
    warnings.insert(warnings.end(), result.warnings.begin(), result.warnings.end());

    io::Json out;
    out["solidkit"] = header("massprops");
    out["input"] = inputJson(options.input, read.report);
    ops::appendFields(out, result.report);
    int status = kExitOk;
    if (options.verify == "tetgen")
        status = verifyWithTetgen(mesh, result.weld_tolerance, result.box, result.properties, options, out, warnings);
    out["warnings"] = warnings;
    printWarnings(warnings);
    printJson(out);
    return status;
}

}  // namespace

void registerMassprops(CLI::App& app, Action& action) {
    auto options = std::make_shared<MasspropsOptions>();
    CLI::App* cmd = app.add_subcommand("massprops", "Volume, centre of mass, inertia tensor and principal axes of a closed mesh");
    addInputOptions(*cmd, options->input);
    auto* density = cmd->add_option("--density", options->density, "mass per unit volume (default 1)")->check(CLI::PositiveNumber);
    auto* mass = cmd->add_option("--mass", options->mass, "total mass; the density follows from the volume")->check(CLI::PositiveNumber);
    density->excludes(mass);
    cmd->add_option("--verify", options->verify, "cross-check the integrals with an independent method")
        ->check(CLI::IsMember({"tetgen"}));
    cmd->add_flag("--per-part", options->per_part, "properties of each part (glTF node, OBJ object) and their parallel-axis combination");
    cmd->add_flag("--allow-open", options->allow_open, "compute even when the surface is open or inconsistently wound (flagged)");
    cmd->add_option("--verify-timeout", options->verify_timeout_s, "seconds each TetGen run may take")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    addWeldToleranceOption(*cmd, options->weld_rel);
    addThreadsOption(*cmd, options->threads, "threads for the weld, the topology, the integrals and the bodies' crossings");
    cmd->footer(helpFooter("solidkit massprops part.stl --density 7850 --verify tetgen | jq .mass"));
    cmd->callback([options, &action] { action = [options] { return runMassprops(*options); }; });
}

}  // namespace solidkit::cli
