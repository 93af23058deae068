// `check` on a mesh in memory: the solid check's passes, a verdict per
// property, and the report's fields (docs/check.md), for the command and
// for solidkit.check in Python.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "ops/common.h"

namespace solidkit::ops {

// The properties a check can require, in report order. "solid" is the first five.
inline constexpr const char* kCheckProperties[] = {
    "closed", "manifold", "oriented", "outward", "self_intersection_free",
    "no_degenerate_triangles", "no_duplicate_triangles", "no_t_junctions", "solid"};

struct CheckRequest {
    double weld_rel = kDefaultRelTol;  // fraction of the bounding-box diagonal
    size_t max_examples = 10;          // per finding, and components listed
    bool self_intersections = true;    // the slowest pass; off: solid and self_intersection_free are null
    std::string require = "solid";     // comma-separated properties (kCheckProperties)
    int threads = 0;
    std::function<void(std::string_view pass, double done)> progress = nullptr;  // SolidCheckOptions::progress
    Caller caller = Caller::Cli;
};

// The properties `require` names, each once, in its order. Throws
// Error{Usage} for an unknown one, for none, and for one that needs the
// self-intersection pass when it is off.
std::vector<std::string> requiredProperties(const CheckRequest& request);

// Whether the check shows the property (kCheckProperties).
bool holds(const SolidCheck& c, std::string_view property);

// {"closed": ..., ..., "solid": ...}: null for the two that need the
// self-intersection pass when it did not run.
io::Json verdictsJson(const SolidCheck& c);

struct CheckResult {
    SolidCheck check;
    double weld_tolerance = 0;  // mesh units
    bool passed = false;        // every required property holds
    // "vertices", "triangles", "weld", "checks", "components", "verdicts",
    // "solid", "required", "passed".
    io::Json report;
};

CheckResult checkMesh(const Mesh& mesh, const CheckRequest& request);

}  // namespace solidkit::ops
