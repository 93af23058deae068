// Batched queries: the input is cut into fixed chunks (4096 rays, 2048 points),
// parallelChunks runs them on the threads, and each chunk writes only its own
// slots (and its own hit count, summed in chunk order afterwards), so no result
// depends on which thread ran what. A chunk of rays goes to the tracer in one
// call, which walks several rays through the tree interleaved.
#include "core/query/batch.h"

#include <algorithm>

#include "core/base/parallel.h"

namespace solidkit {
namespace {

// Rays per chunk of work: small enough to balance two to many cores, large
// enough that a chunk amortises its bookkeeping.
constexpr size_t kRayChunk = 4096;
constexpr size_t kPointChunk = 2048;

// Traces rays [begin, end) in one batch into their slots; returns how many hit.
size_t traceChunk(const RayTracer& tracer, std::span<const Ray> rays, RayQuery query, size_t begin, size_t end, RayResults& r) {
    const std::span<const Ray> batch = rays.subspan(begin, end - begin);
    size_t hits = 0;
    switch (query) {
        case RayQuery::Closest: {
            const std::span<std::optional<RayHit>> out(r.closest.data() + begin, end - begin);
            tracer.closest(batch, out);
            for (const auto& h : out) hits += h.has_value();
            return hits;
        }
        case RayQuery::Any: {
            std::vector<uint8_t> hit(end - begin);
            tracer.any(batch, hit);
            for (size_t i = begin; i < end; ++i) hits += r.count[i] = hit[i - begin];
            return hits;
        }
        case RayQuery::All: {
            const std::span<std::vector<RayHit>> out(r.all.data() + begin, end - begin);
            tracer.all(batch, out);
            for (const auto& h : out) hits += !h.empty();
            return hits;
        }
        case RayQuery::Count: {
            const std::span<uint32_t> out(r.count.data() + begin, end - begin);
            tracer.count(batch, out);
            for (uint32_t c : out) hits += c != 0;
            return hits;
        }
    }
    return 0;
}

}  // namespace

namespace {

// Runs body(begin, end) over [0, n) in parallel chunks of `chunk`, block by
// block of kProgressBlock (a multiple of every chunk here, so the chunks are
// the same as in one pass), reporting each block done. Without a progress
// callback, one pass.
void inBlocks(size_t n, size_t chunk, int threads, const BatchProgress& progress,
              const std::function<void(size_t, size_t)>& body) {
    static_assert(kProgressBlock % kRayChunk == 0 && kProgressBlock % kPointChunk == 0);
    if (!progress) return parallelChunks(n, chunk, threads, body);
    for (size_t block = 0; block < n; block += kProgressBlock) {
        const size_t end = std::min(n, block + kProgressBlock);
        parallelChunks(end - block, chunk, threads, [&](size_t b, size_t e) { body(block + b, block + e); });
        progress(end);
    }
}

}  // namespace

RayResults traceRays(const RayTracer& tracer, std::span<const Ray> rays, RayQuery query, int threads,
                     const BatchProgress& progress) {
    RayResults r;
    if (query == RayQuery::Closest) r.closest.resize(rays.size());
    else if (query == RayQuery::All) r.all.resize(rays.size());
    else r.count.resize(rays.size());
    std::vector<size_t> hits((rays.size() + kRayChunk - 1) / kRayChunk, 0);
    inBlocks(rays.size(), kRayChunk, threads, progress, [&](size_t begin, size_t end) {
        hits[begin / kRayChunk] = traceChunk(tracer, rays, query, begin, end, r);
    });
    for (size_t h : hits) r.hits += h;
    return r;
}

std::vector<PointClass> classifyPoints(const Containment& c, std::span<const Vec3> points, int threads,
                                       const BatchProgress& progress) {
    std::vector<PointClass> out(points.size());
    inBlocks(points.size(), kPointChunk, threads, progress, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            const Vec3 p = points[i];
            PointClass& v = out[i];
            v.on_surface = c.surface.distance(p, c.surface_tolerance) <= c.surface_tolerance;
            if (c.ray) {
                const RayContainment r = containsByRay(*c.ray, p);
                v.inside = r.inside;
                v.winding = static_cast<double>(r.winding);
            } else {
                const double w = c.surface.at(p);
                v.winding = c.inward ? 0.0 - w : w;  // 0 - 0 is +0, not -0
                v.inside = v.winding > 0.5;
            }
        }
    });
    return out;
}

}  // namespace solidkit
