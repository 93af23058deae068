#include "ops/solid_input.h"

#include <chrono>
#include <cstdio>

#include "ops/common.h"
#include "core/base/error.h"
#include "core/check/solid_check.h"
#include "core/check/solid_surface.h"
#include "core/decompose/concavity.h"
#include "core/decompose/decompose.h"
#include "core/decompose/remesh.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"

namespace solidkit::ops {

SolidInput solidInput(const Mesh& mesh, const SolidInputOptions& options, std::vector<std::string>& warnings) {
    const Clock::time_point t_pre = Clock::now();
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, "no triangles: " + options.purpose + "; give a closed mesh, not a point cloud");
    const double unit = concavityUnit(bounds(mesh));
    const double tol = options.weld_tolerance;
    SolidInput out;
    Mesh& solid = out.solid;
    io::Json& preprocess = out.preprocess;
    preprocess = io::Json{{"mode", options.preprocess}, {"rebuilt", false}};
    Weld weld = weldPositions(mesh.positions, 0);
    SolidSurface surface = solidSurface(mesh.positions, mesh.triangles, weld);
    if (!(surface.edges.closed && surface.edges.consistently_oriented) && tol > 0) {
        weld = weldPositions(mesh.positions, tol);
        surface = solidSurface(mesh.positions, mesh.triangles, weld);
    }
    const bool solid_input = surface.edges.closed && surface.edges.consistently_oriented;
    // Decision: a closed, oriented surface whose bodies cross one another
    // (the corpus's rabbit: ears and legs pushed into the body), or that is
    // folded through itself (the corpus's self_intersectA), is rebuilt too,
    // in `auto`: as it is, the volume it encloses twice counts twice (the
    // signed volume is the integral of the winding number) and each part's
    // concavity is measured against that, so a hull can measure as far from
    // its part as it is from the union. Crossings within one body that
    // enclose no volume twice at kOverlapProbe of the diagonal (the slivers
    // of a tessellated CAD part, which the V-HACD set has by tens) leave it
    // as it is (crossingBodies). `off` takes the input as given.
    const CrossingBodies crossing = solid_input && options.preprocess == "auto"
                                        ? crossingBodies(mesh, weld, options.threads, /*within=*/true)
                                        : CrossingBodies{};
    const std::string facts = surfaceFaults(surface.edges, surface.flipped_triangles).counts;
    if (!solid_input && options.preprocess == "off")
        throw Error(Errc::Geometry, "not a closed, consistently oriented surface (" + facts +
                                        "); " + options.purpose + ": close it (solidkit check says where), or "
                                        "drop --preprocess off to rebuild it");
    if (solid_input && options.preprocess != "on" && !crossing.overlaps()) {
        preprocess["reason"] = "closed and consistently oriented: " + options.verb + " as it is";
        solid.positions = mesh.positions;
        for (size_t i = 0; i < solid.positions.size(); ++i) solid.positions[i] = mesh.positions[weld.representative[i]];
        solid.triangles = mesh.triangles;
        if (signedVolume(solid.positions, solid.triangles) < 0) {
            // Closed and consistent but facing inward: turned outward, as `inside` does.
            for (Triangle& t : solid.triangles) std::swap(t[1], t[2]);
            warnings.push_back("the surface faces inward; it is " + options.verb + " turned outward");
        }
    } else {
        // The cell: the caller's (decompose: kPreprocessCellFraction of its
        // concavity threshold); rebuildClosedSurface grows it at its cap.
        RemeshOptions remesh;
        remesh.cell = options.cell;
        remesh.threads = options.threads;
        // A soup (no edge shared by two triangles) encloses nothing: its shell.
        remesh.shell_only = surface.edges.edges > 0 && surface.edges.boundary_edges == surface.edges.edges;
        const RemeshResult rebuilt = rebuildClosedSurface(mesh.positions, mesh.triangles, remesh);
        if (rebuilt.mesh.triangles.empty())
            throw Error(Errc::Geometry, "nothing to rebuild: the triangles enclose no volume and cover no area; give a "
                                        "mesh with area");
        ConcavityOptions sampling;
        sampling.unit = unit;
        const SurfaceGap gap =
            surfaceGap(mesh.positions, mesh.triangles, rebuilt.mesh.positions, rebuilt.mesh.triangles, sampling, options.threads);
        const std::string reason =
            !solid_input        ? "not a closed, consistently oriented surface (" + facts + ")"
            : crossing.pairs > 0 ? "closed and consistently oriented, but its " + std::to_string(crossing.bodies) +
                                       " bodies cross one another (" + std::to_string(crossing.pairs) +
                                       " pairs of triangles of two bodies intersect: their shared volume would count twice)"
            : crossing.nested > 0
                ? "closed and consistently oriented, but " + std::to_string(crossing.nested) + " of its " +
                      std::to_string(crossing.bodies) +
                      " bodies lie inside another that faces the same way (their volume would count twice)"
            : crossing.wound_twice > 0
                ? "closed and consistently oriented, but folded through itself (" + std::to_string(crossing.pairs_within) +
                      " pairs of its triangles intersect, and it winds twice around " + std::to_string(crossing.wound_twice) +
                      " of the " + std::to_string(crossing.probes) +
                      " points probed just inside them: that volume would count twice)"
                : std::string("--preprocess on");
        char what[512];
        std::snprintf(what, sizeof what,
                      "%s: rebuilt as the boundary of what it encloses%s on a grid of cell %.6g%s (%zu triangles); the "
                      "rebuilt surface is within %.6g of the input, the input within %.6g of it (%.3g and %.3g in "
                      "the concavity unit)",
                      reason.c_str(), rebuilt.shell ? " and a shell of two cells around the triangles it leaves out" : "",
                      rebuilt.cell, rebuilt.capped ? " (grown to the grid's cap)" : "", rebuilt.mesh.triangles.size(),
                      gap.b_to_a, gap.a_to_b, gap.b_to_a / unit, gap.a_to_b / unit);
        warnings.push_back(what);
        preprocess["rebuilt"] = true;
        preprocess["reason"] = reason;
        preprocess["grid"] = io::Json{{"cell", rebuilt.cell},
                                      {"cell_concavity", rebuilt.cell / options.threshold},
                                      {"points", io::Json::array({rebuilt.grid_points[0], rebuilt.grid_points[1], rebuilt.grid_points[2]})},
                                      {"capped", rebuilt.capped}};
        preprocess["shell"] = rebuilt.shell;
        preprocess["shell_triangles"] = rebuilt.shell_triangles;
        preprocess["triangles"] = rebuilt.mesh.triangles.size();
        preprocess["components"] = rebuilt.components;
        preprocess["dropped_components"] = rebuilt.dropped_components;
        preprocess["volume"] = rebuilt.volume;
        preprocess["distances"] = io::Json{{"input_to_rebuilt", gap.a_to_b},
                                           {"rebuilt_to_input", gap.b_to_a},
                                           {"input_to_rebuilt_concavity", gap.a_to_b / unit},
                                           {"rebuilt_to_input_concavity", gap.b_to_a / unit}};
        solid = rebuilt.mesh;
    }
    preprocess["seconds"] = since(t_pre);
    return out;
}

}  // namespace solidkit::ops
