#include "ops/massprops.h"

#include <cmath>
#include <span>

#include "core/check/solid_check.h"
#include "core/check/solid_surface.h"
#include "core/mesh/topology.h"

namespace solidkit::ops {
namespace {

// The solid check's facts the result depends on; throws Error{Geometry} unless
// the surface is closed and consistently oriented or allow_open was given.
// `triangles`: the mesh's own, or a part's.
io::Json surfaceFacts(const Mesh& mesh, std::span<const Triangle> triangles, const Weld& weld, const std::string& what,
                      const MassRequest& request, std::vector<std::string>& warnings) {
    const SolidSurface s = solidSurface(mesh.positions, triangles, weld, request.threads);
    const EdgeFacts& e = s.edges;
    const size_t flipped = s.flipped_triangles;
    if (!s.solid) {
        const SurfaceFaults faults = surfaceFaults(e, flipped);
        const std::string allow = flagSet(request.caller, "allow_open");
        if (!request.allow_open)
            throw Error(Errc::Geometry, what + ": not a closed, consistently oriented surface (" + faults.counts +
                                            "); mass properties need a solid: " + faults.fixes + ", or pass " + allow +
                                            " to compute anyway");
        warnings.push_back(what + ": not a closed, consistently oriented surface (" + faults.counts + "); computed anyway (" +
                           allow + "): the result is not a solid's");
    }
    return io::Json{{"closed", e.closed},
                    {"consistently_oriented", e.consistently_oriented},
                    {"boundary_edges", e.boundary_edges},
                    {"nonmanifold_edges", e.nonmanifold_edges},
                    {"flipped_triangles", flipped}};
}

// The density of the body: `mass` fixes it from the density-1 volume.
double densityFor(const MassRequest& request, double volume) {
    if (request.mass) return *request.mass / volume;
    return request.density.value_or(1.0);
}

// What the report says of the body: its properties and the facts they rest on.
struct Body {
    MassProperties properties;
    io::Json facts;
    bool outward = true;
};

// The whole mesh as one body.
Body wholeBody(const Mesh& mesh, const Weld& weld, const MassRequest& request, std::vector<std::string>& warnings) {
    const std::string& what = request.subject;
    Body body;
    body.facts = surfaceFacts(mesh, mesh.triangles, weld, what, request, warnings);
    const SolidMass solid = solidMassProperties(mesh.positions, mesh.triangles, 1.0, request.threads);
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
    const CrossingBodies crossing = crossingBodies(mesh, weld, request.threads);
    if (crossing.pairs > 0)
        warnings.push_back(what + ": its " + std::to_string(crossing.bodies) + " bodies cross one another (" +
                           std::to_string(crossing.pairs) +
                           " pairs of triangles of two bodies intersect): the volume they share counts twice in "
                           "these properties; solidkit check says where");
    if (crossing.nested > 0)
        warnings.push_back(what + ": " + std::to_string(crossing.nested) + " of its " + std::to_string(crossing.bodies) +
                           " bodies lie inside another that faces the same way: their volume counts twice in these "
                           "properties");
    body.properties = withDensity(solid.properties, densityFor(request, solid.properties.volume));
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
Body partsBody(const Mesh& mesh, const Weld& weld, const MassRequest& request, io::Json& parts_json,
               std::vector<std::string>& warnings) {
    const std::vector<std::vector<uint32_t>> members = trianglesByPart(mesh);
    std::vector<SolidMass> parts;
    parts_json = io::Json::array();
    double total_volume = 0;
    for (size_t p = 0; p < members.size(); ++p) {
        if (members[p].empty()) continue;
        const std::string what = request.subject + ": part '" + mesh.parts[p].name + "'";
        std::vector<Triangle> triangles;
        triangles.reserve(members[p].size());
        for (uint32_t t : members[p]) triangles.push_back(mesh.triangles[t]);
        io::Json part_facts = surfaceFacts(mesh, triangles, weld, what, request, warnings);
        SolidMass solid = solidMassProperties(mesh.positions, triangles, 1.0, request.threads);
        total_volume += solid.properties.volume;
        part_facts["outward"] = solid.outward;
        if (!solid.outward) warnings.push_back(what + ": inside-out (negative signed volume); reported with the orientation reversed");
        parts.push_back(solid);
        parts_json.push_back(io::Json{{"name", mesh.parts[p].name}, {"triangles", members[p].size()}, {"facts", part_facts}});
    }
    const double density = densityFor(request, total_volume);
    std::vector<MassProperties> scaled;
    for (size_t i = 0; i < parts.size(); ++i) {
        scaled.push_back(withDensity(parts[i].properties, density));
        appendFields(parts_json[i], propertiesJson(scaled.back()));
    }
    Body body;
    body.properties = combine(scaled);  // parallel-axis sums of the parts, not a recomputation
    body.facts = combinedFacts(parts_json);
    for (const SolidMass& s : parts) body.outward = body.outward && s.outward;
    return body;
}

void refuseNotPositive(const std::optional<double>& value, const char* name, Caller caller) {
    if (value && !(*value > 0 && std::isfinite(*value)))
        throw Error(Errc::Usage, option(caller, name) + " " + std::to_string(*value) + ": not a positive number; give one");
}

}  // namespace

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

MassResult massPropertiesOf(const Mesh& mesh, const MassRequest& request) {
    if (request.density && request.mass)
        throw Error(Errc::Usage, option(request.caller, "density") + " and " + option(request.caller, "mass") +
                                     ": give one of them; the other follows from the volume");
    refuseNotPositive(request.density, "density", request.caller);
    refuseNotPositive(request.mass, "mass", request.caller);
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, request.subject + ": has no triangles; mass properties need a closed surface");
    MassResult result;
    result.box = bounds(mesh);
    result.weld_tolerance = absoluteTolerance(result.box, request.weld_rel);
    const Weld weld = weldPositions(mesh.positions, result.weld_tolerance, request.threads);

    io::Json& out = result.report;
    out["units"] = "lengths in mesh units; mass = density × volume; inertia and covariance in mass × length² "
                   "(kg·m² for a density in kg/m³ and a mesh in metres)";
    Body body;
    if (request.per_part && mesh.hasParts()) {
        io::Json parts_json;
        body = partsBody(mesh, weld, request, parts_json, result.warnings);
        out["parts"] = std::move(parts_json);
    } else {
        if (request.per_part)
            result.warnings.push_back(request.subject + ": has no parts; " + option(request.caller, "per_part") +
                                      " reports the whole mesh as one");
        body = wholeBody(mesh, weld, request, result.warnings);
    }
    body.facts["outward"] = body.outward;
    appendFields(out, propertiesJson(body.properties));
    appendFields(out, body.facts);
    result.properties = body.properties;
    return result;
}

}  // namespace solidkit::ops
