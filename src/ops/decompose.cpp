#include "ops/decompose.h"

#include <algorithm>
#include <cstdio>

#include "core/convex/hull.h"
#include "core/convex/simplify_hull.h"
#include "core/decompose/concavity.h"
#include "core/decompose/score.h"
#include "core/mass/mass.h"
#include "ops/hull.h"
#include "ops/solid_input.h"

namespace solidkit::ops {

std::string hullName(size_t i) {
    char name[32];
    std::snprintf(name, sizeof name, "hull_%03zu", i);
    return name;
}

HullBudget decomposeBudget(const DecomposeRequest& request) {
    return hullBudgetFor(request.preset, request.max_vertices_per_hull, "max_vertices_per_hull", request.caller);
}

DecomposeResult decomposeMesh(const Mesh& mesh, const DecomposeRequest& request) {
    const HullBudget budget = decomposeBudget(request);
    if (request.preprocess != "auto" && request.preprocess != "on" && request.preprocess != "off")
        throw Error(Errc::Usage, option(request.caller, "preprocess") + " " + request.preprocess + ": give auto, on or off");
    if (mesh.triangles.empty())
        throw Error(Errc::Geometry, "no triangles: a decomposition splits a solid; give a closed mesh, not a point cloud");
    DecomposeResult result;
    std::vector<std::string>& warnings = result.warnings;
    const Aabb box = bounds(mesh);
    const double tol = absoluteTolerance(box, request.weld_rel);

    // The solid split (docs/decompose.md, "Preprocessing"; solid_input.h):
    // the input as it is when it is a closed, consistently oriented surface,
    // otherwise (or always, with `on`) the closed surface that the winding
    // number says it encloses, rebuilt on a grid.
    const double unit = concavityUnit(box);
    const double concavity_threshold = request.concavity_abs ? *request.concavity_abs / unit : request.concavity;
    if (!(concavity_threshold > 0))
        throw Error(Errc::Usage, option(request.caller, request.concavity_abs ? "concavity_abs" : "concavity") +
                                     ": not a positive number; give one");
    // Decision: the rebuild's cell is kPreprocessCellFraction of the concavity
    // threshold in mesh units, so that the rebuild moves the surface by well
    // under what the decomposition tolerates (measured in docs/decompose.md).
    SolidInputOptions solid_options;
    solid_options.preprocess = request.preprocess;
    solid_options.cell = kPreprocessCellFraction * concavity_threshold * unit;
    solid_options.threshold = concavity_threshold * unit;
    solid_options.weld_tolerance = tol;
    solid_options.threads = request.threads;
    solid_options.purpose = "a decomposition splits a solid";
    solid_options.verb = "decomposed";
    SolidInput prepared = solidInput(mesh, solid_options, warnings);
    const Mesh& solid = prepared.solid;
    const double preprocess_s = prepared.preprocess["seconds"].get<double>();

    DecomposeOptions decompose_options;
    decompose_options.concavity = concavity_threshold;
    decompose_options.unit = unit;
    decompose_options.max_hulls = request.max_hulls;
    decompose_options.hull_budget = budget;
    decompose_options.threads = request.threads;
    decompose_options.progress = request.progress;
    const Clock::time_point t_decompose = Clock::now();
    Decomposition d = decompose(solid, decompose_options);
    const double decompose_s = since(t_decompose);
    if (d.depth_limited > 0)
        warnings.push_back(std::to_string(d.depth_limited) + " pieces are still above the concavity after " +
                           std::to_string(decompose_options.max_depth) + " cuts along their branch; they are kept as they are");

    // What is returned: for formats that store float32, each hull's corners
    // rounded and pushed outward past the rounding (simplify-hull's outer
    // rule), so that a written hull still holds its part.
    if (request.float32_output) {
        SimplifyOptions f32;
        f32.float32_corners = true;
        for (DecomposedHull& h : d.hulls) h.hull = simplifyHull(convexHull(h.hull.vertices()), SimplifyMode::Outer, {}, f32).polyhedron;
    }

    // Verified on what the user receives: the fraction of the input's surface
    // samples that some returned hull holds (within the weld tolerance).
    ConcavityOptions sampling;
    sampling.unit = unit;
    // note: score's definition (surfaceCover), so that the two report the same.
    for (const DecomposedHull& h : d.hulls) result.hulls.push_back(h.hull);
    const double coverage = surfaceCover(solid, result.hulls, tol, sampling, request.threads).coverage;

    io::Json hulls = io::Json::array();
    double worst = 0, outside = 0;
    size_t total_vertices = 0;
    for (size_t i = 0; i < d.hulls.size(); ++i) {
        const DecomposedHull& h = d.hulls[i];
        const double v = volume(h.hull);
        worst = std::max(worst, h.concavity.value());
        outside += v - h.part_volume;
        total_vertices += h.hull.vertices().size();
        result.names.push_back(hullName(i));
        io::Json j{{"name", result.names.back()},
                   {"vertices", h.hull.vertices().size()},
                   {"planes", h.hull.faceCount()},
                   {"volume", v},
                   {"concavity", h.concavity.value() / unit},
                   {"pieces", h.pieces.size()},
                   {"simplified", h.simplified}};
        if (request.details) addHullDetails(j, h.hull);
        hulls.push_back(std::move(j));
    }
    io::Json& out = result.report;
    out["unit"] = unit;
    out["concavity_threshold"] = decompose_options.concavity;
    out["input_volume"] = d.input_volume;
    out["hull_count"] = d.hulls.size();
    out["concavity"] = worst / unit;
    out["coverage"] = coverage;
    out["volume_outside"] = outside;
    out["total_vertices"] = total_vertices;
    out["splits"] = d.splits;
    out["merges"] = d.merges;
    out["refined"] = d.refined;
    out["inside_others"] = d.inside_others;
    out["hulls"] = std::move(hulls);
    out["preprocess"] = std::move(prepared.preprocess);
    out["seconds"] = io::Json{{"preprocess", preprocess_s}, {"decompose", decompose_s}, {"split", d.seconds.split},
                              {"merge", d.seconds.merge}, {"measure", d.seconds.finish}};
    return result;
}

}  // namespace solidkit::ops
