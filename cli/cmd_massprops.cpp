// solidkit massprops: volume, centre of mass, inertia and principal frame of the
// solid a closed mesh bounds, optionally cross-checked with TetGen.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "core/check/solid_surface.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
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

io::Json propertiesJson(const MassProperties& p) {
    const PrincipalFrame frame = principalFrame(p.inertia);
    return io::Json{{"volume", p.volume},
                    {"area", p.area},
                    {"density", p.density},
                    {"mass", p.mass},
                    {"center_of_mass", io::toJson(p.center_of_mass)},
                    {"inertia", io::toJson(p.inertia)},
                    {"covariance", io::toJson(p.covariance)},
                    {"principal_moments", io::toJson(frame.moments)},
                    {"principal_axes", io::Json{{"matrix", io::toJson(frame.axes)}, {"quaternion", io::toJson(frame.rotation)}}}};
}

// The solid check's facts the result depends on; throws Error{Geometry} unless
// the surface is closed and consistently oriented or --allow-open was given.
// `triangles`: the mesh's own, or a part's.
io::Json surfaceFacts(const Mesh& mesh, std::span<const Triangle> triangles, const Weld& weld, const std::string& what,
                      bool allow_open, int threads, std::vector<std::string>& warnings) {
    const SolidSurface s = solidSurface(mesh.positions, triangles, weld, threads);
    const EdgeFacts& e = s.edges;
    const size_t flipped = s.flipped_triangles;
    if (!s.solid) {
        const SurfaceFaults faults = surfaceFaults(e, flipped);
        const std::string& counts = faults.counts;
        if (!allow_open)
            throw Error(Errc::Geometry, what + ": not a closed, consistently oriented surface (" + counts +
                                            "); mass properties need a solid: " + faults.fixes +
                                            ", or pass --allow-open to compute anyway");
        warnings.push_back(what + ": not a closed, consistently oriented surface (" + counts +
                           "); computed anyway (--allow-open): the result is not a solid's");
    }
    return io::Json{{"closed", e.closed},
                    {"consistently_oriented", e.consistently_oriented},
                    {"boundary_edges", e.boundary_edges},
                    {"nonmanifold_edges", e.nonmanifold_edges},
                    {"flipped_triangles", flipped}};
}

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

// The density of the body: --mass fixes it from the density-1 volume.
double densityFor(const MasspropsOptions& options, double volume) {
    if (options.mass) return *options.mass / volume;
    return options.density.value_or(1.0);
}

// What the report says of the body: its properties and the facts they rest on.
struct Body {
    MassProperties properties;
    io::Json facts;
    bool outward = true;
};

// The whole mesh as one body.
Body wholeBody(const Mesh& mesh, const Weld& weld, const MasspropsOptions& options, std::vector<std::string>& warnings) {
    const std::string& what = options.input.path;
    Body body;
    body.facts = surfaceFacts(mesh, mesh.triangles, weld, what, options.allow_open, options.threads, warnings);
    const SolidMass solid = solidMassProperties(mesh.positions, mesh.triangles, 1.0, options.threads);
    body.outward = solid.outward;
    if (!body.outward)
        warnings.push_back(what + ": the surface is inside-out (negative signed volume); "
                                  "properties are given with the orientation reversed");
    // Bodies that cross one another (crossingBodies): their integrals are
    // their sum, which counts the volume they share twice. Decision: a
    // warning, not a change: the integrals are exact for the surface as
    // given (trimesh's too), and decompose and score rebuild such input.
    // Not within one body (crossingBodies' `within`): it needs the whole
    // self-intersection pass, most of check's 3.1 s on spot_loop4 against
    // 0.65 s for all of massprops (docs/massprops.md).
    const CrossingBodies crossing = crossingBodies(mesh, weld, options.threads);
    if (crossing.pairs > 0)
        warnings.push_back(what + ": its " + std::to_string(crossing.bodies) + " bodies cross one another (" +
                           std::to_string(crossing.pairs) +
                           " pairs of triangles of two bodies intersect): the volume they share counts twice in "
                           "these properties; solidkit check says where");
    if (crossing.nested > 0)
        warnings.push_back(what + ": " + std::to_string(crossing.nested) + " of its " + std::to_string(crossing.bodies) +
                           " bodies lie inside another that faces the same way: their volume counts twice in these "
                           "properties");
    body.properties = withDensity(solid.properties, densityFor(options, solid.properties.volume));
    return body;
}

// The whole body's facts are those of its parts together.
io::Json combinedFacts(const io::Json& parts_json) {
    io::Json facts{{"closed", true}, {"consistently_oriented", true}, {"boundary_edges", 0}, {"nonmanifold_edges", 0},
                   {"flipped_triangles", 0}};
    for (const io::Json& part : parts_json) {
        const io::Json& f = part["facts"];
        facts["closed"] = facts["closed"].get<bool>() && f["closed"].get<bool>();
        facts["consistently_oriented"] = facts["consistently_oriented"].get<bool>() && f["consistently_oriented"].get<bool>();
        for (const char* count : {"boundary_edges", "nonmanifold_edges", "flipped_triangles"})
            facts[count] = facts[count].get<size_t>() + f[count].get<size_t>();
    }
    return facts;
}

// Each part a body (one density for all, from their total volume), and their
// parallel-axis combination; `parts_json` gets each part's report.
Body partsBody(const Mesh& mesh, const Weld& weld, const MasspropsOptions& options, io::Json& parts_json,
               std::vector<std::string>& warnings) {
    const std::vector<std::vector<uint32_t>> members = trianglesByPart(mesh);
    std::vector<SolidMass> parts;
    parts_json = io::Json::array();
    double total_volume = 0;
    for (size_t p = 0; p < members.size(); ++p) {
        if (members[p].empty()) continue;
        const std::string what = options.input.path + ": part '" + mesh.parts[p].name + "'";
        std::vector<Triangle> triangles;
        triangles.reserve(members[p].size());
        for (uint32_t t : members[p]) triangles.push_back(mesh.triangles[t]);
        io::Json part_facts = surfaceFacts(mesh, triangles, weld, what, options.allow_open, options.threads, warnings);
        SolidMass solid = solidMassProperties(mesh.positions, triangles, 1.0, options.threads);
        total_volume += solid.properties.volume;
        part_facts["outward"] = solid.outward;
        if (!solid.outward) warnings.push_back(what + ": inside-out (negative signed volume); reported with the orientation reversed");
        parts.push_back(solid);
        parts_json.push_back(io::Json{{"name", mesh.parts[p].name}, {"triangles", members[p].size()}, {"facts", part_facts}});
    }
    const double density = densityFor(options, total_volume);
    std::vector<MassProperties> scaled;
    for (size_t i = 0; i < parts.size(); ++i) {
        scaled.push_back(withDensity(parts[i].properties, density));
        io::Json body = propertiesJson(scaled.back());
        for (auto it = body.begin(); it != body.end(); ++it) parts_json[i][it.key()] = it.value();
    }
    Body body;
    body.properties = combine(scaled);  // parallel-axis sums of the parts, not a recomputation
    body.facts = combinedFacts(parts_json);
    for (const SolidMass& s : parts) body.outward = body.outward && s.outward;
    return body;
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
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, options.input.path + ": has no triangles; mass properties need a closed surface");
    std::vector<std::string> warnings = read.report.warnings;
    const Aabb box = bounds(mesh);
    const double tol = absoluteTolerance(box, options.weld_rel);
    const Weld weld = weldPositions(mesh.positions, tol, options.threads);

    io::Json out;
    out["solidkit"] = header("massprops");
    out["input"] = inputJson(options.input, read.report);
    out["units"] = "lengths in mesh units; mass = density × volume; inertia and covariance in mass × length² "
                   "(kg·m² for a density in kg/m³ and a mesh in metres)";
    Body body;
    if (options.per_part && mesh.hasParts()) {
        io::Json parts_json;
        body = partsBody(mesh, weld, options, parts_json, warnings);
        out["parts"] = std::move(parts_json);
    } else {
        if (options.per_part)
            warnings.push_back(options.input.path + ": has no parts; --per-part reports the whole mesh as one");
        body = wholeBody(mesh, weld, options, warnings);
    }
    body.facts["outward"] = body.outward;
    io::Json properties = propertiesJson(body.properties);
    for (auto it = properties.begin(); it != properties.end(); ++it) out[it.key()] = it.value();
    for (auto it = body.facts.begin(); it != body.facts.end(); ++it) out[it.key()] = it.value();

    int status = kExitOk;
    if (options.verify == "tetgen") status = verifyWithTetgen(mesh, tol, box, body.properties, options, out, warnings);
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
