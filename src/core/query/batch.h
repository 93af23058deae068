// Many queries at once: rays against a RayTracer, points against a surface.
// The work runs in parallel chunks and every answer goes to its own slot, in
// input order, so the results are the same for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/query/ray.h"
#include "core/query/raycast.h"
#include "core/query/winding.h"

namespace solidkit {

enum class RayQuery {
    Closest,  // the nearest hit
    Any,      // whether anything is hit
    All,      // every hit, nearest first
    Count,    // how many triangles the ray crosses
};

// One slot per ray in input order, in the array of the query (the others stay empty).
struct RayResults {
    std::vector<std::optional<RayHit>> closest;  // Closest
    std::vector<uint32_t> count;                 // Any: 1 when hit, else 0; Count: crossings
    std::vector<std::vector<RayHit>> all;        // All
    size_t hits = 0;                             // rays that hit anything
};

// How far a long batch has gone: called on the calling thread with the rays
// (or points) done so far, after each block of kProgressBlock of them.
using BatchProgress = std::function<void(size_t done)>;
inline constexpr size_t kProgressBlock = size_t{1} << 18;

// Traces `rays` for `query` on up to `threads` threads (0: one per core), in
// the tracer's batches; the answers do not depend on `progress`.
RayResults traceRays(const RayTracer& tracer, std::span<const Ray> rays, RayQuery query, int threads,
                     const BatchProgress& progress = {});

struct PointClass {
    bool inside = false;
    double winding = 0;       // the winding number (the ray test's: its signed crossing count)
    bool on_surface = false;  // within the surface tolerance of a triangle
};

// How points are classified. `surface` always measures the distance to the
// surface (on_surface: at most `surface_tolerance`); inside is decided by
// `ray` when given (the ray test of the talk Interaction With 3D Geometry,
// slide 18, on a closed, consistently oriented, outward surface), else by
// surface's winding number (inside above 1/2), negated when `inward` says the
// surface faces inward.
struct Containment {
    const WindingNumber& surface;
    const RayTracer* ray = nullptr;
    bool inward = false;
    double surface_tolerance = 0;
};

// The class of each point, on up to `threads` threads (0: one per core).
std::vector<PointClass> classifyPoints(const Containment& containment, std::span<const Vec3> points, int threads,
                                       const BatchProgress& progress = {});

}  // namespace solidkit
