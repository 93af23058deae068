// solidkit raycast: BVH ray queries against a mesh, one result per ray, in
// input order, for any thread count.
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "command.h"
#include "progress.h"
#include "core/base/parallel.h"
#include "core/query/batch.h"
#include "core/query/raycast.h"
#include "query_output.h"

namespace solidkit::cli {
namespace {

struct RaycastOptions {
    InputOptions input;
    std::string rays;
    std::string rays_format;
    std::string output = "-";
    std::string output_format = "ndjson";
    bool any = false, all = false, count = false, closest = false;
    int threads = 0;
    std::string bvh = "sah";
    bool stats = false;
    bool quiet = false;
};

// Records per chunk of output: small enough to balance two to many cores,
// large enough that a chunk's buffer amortises its bookkeeping.
constexpr size_t kChunk = 4096;

void hitJson(OutputBuffer& out, const Ray& ray, const RayHit& h) {
    out.text("\"t\":").number(h.t).text(",\"point\":").vec(ray.origin + ray.direction * h.t);
    out.text(",\"triangle\":").integer(h.triangle).text(",\"uv\":[").number(h.u).text(",").number(h.v).text("]");
    out.text(",\"normal\":").vec(h.normal).text(",\"front\":").text(h.front ? "true" : "false");
}

void hitText(OutputBuffer& out, const Ray& ray, const RayHit& h) {
    const Vec3 p = ray.origin + ray.direction * h.t;
    out.number(h.t).text(" ").number(p.x).text(" ").number(p.y).text(" ").number(p.z).text(" ").integer(h.triangle);
    out.text(" ").number(h.u).text(" ").number(h.v).text(" ").number(h.normal.x).text(" ").number(h.normal.y).text(" ");
    out.number(h.normal.z).text(h.front ? " 1" : " 0");
}

// Ray i's record in the output format (from the query's array of r).
void formatRecord(const RayResults& r, const Ray& ray, RayQuery query, size_t i, io::RecordFormat format, OutputBuffer& out) {
    const bool ndjson = format == io::RecordFormat::Ndjson, text = format == io::RecordFormat::Text;
    switch (query) {
        case RayQuery::Closest: {
            const std::optional<RayHit>& hit = r.closest[i];
            if (ndjson) {
                if (hit) {
                    out.text("{\"hit\":true,");
                    hitJson(out, ray, *hit);
                    out.text("}\n");
                } else {
                    out.text("{\"hit\":false}\n");
                }
            } else if (text) {
                if (hit) hitText(out, ray, *hit);
                else out.text("inf");
                out.text("\n");
            } else {
                out.raw<float>(hit ? static_cast<float>(hit->t) : INFINITY).raw<uint32_t>(hit ? hit->triangle : UINT32_MAX);
                out.raw<float>(hit ? static_cast<float>(hit->u) : 0.0f).raw<float>(hit ? static_cast<float>(hit->v) : 0.0f);
            }
            return;
        }
        case RayQuery::Any:
            if (ndjson) out.text(r.count[i] ? "{\"hit\":true}\n" : "{\"hit\":false}\n");
            else if (text) out.text(r.count[i] ? "1\n" : "0\n");
            else out.raw<uint32_t>(r.count[i]);
            return;
        case RayQuery::All: {
            const std::vector<RayHit>& hits = r.all[i];
            if (ndjson) {
                out.text("{\"hits\":[");
                for (size_t k = 0; k < hits.size(); ++k) {
                    out.text(k ? ",{" : "{");
                    hitJson(out, ray, hits[k]);
                    out.text("}");
                }
                out.text("]}\n");
            } else {
                out.integer(hits.size());
                for (const RayHit& h : hits) out.text(" ").number(h.t).text(" ").integer(h.triangle);
                out.text("\n");
            }
            return;
        }
        case RayQuery::Count:
            if (ndjson) out.text("{\"count\":").integer(r.count[i]).text("}\n");
            else if (text) out.integer(r.count[i]).text("\n");
            else out.raw<uint32_t>(r.count[i]);
            return;
    }
}

int runRaycast(const RaycastOptions& options) {
    const RayQuery query = options.any     ? RayQuery::Any
                           : options.all   ? RayQuery::All
                           : options.count ? RayQuery::Count
                                           : RayQuery::Closest;
    const auto out_format = io::parseRecordFormat(options.output_format);
    if (!out_format || *out_format == io::RecordFormat::F64)
        throw Error(Errc::Usage, "--output-format " + options.output_format + ": not a raycast output format; use ndjson, text or f32");
    if (*out_format == io::RecordFormat::F32 && query == RayQuery::All)
        throw Error(Errc::Usage, "--all: lists a variable number of hits per ray, which f32 records cannot hold; use --output-format ndjson or text");
    if (options.input.path == "-" && options.rays == "-")
        throw Error(Errc::Usage, "-: the mesh and the rays cannot both come from stdin; give one of them as a file");
    const io::RecordFormat in_format = resolveRecordFormat(options.rays, options.rays_format);

    const io::ReadResult read = readInput(options.input, options.threads);
    printWarnings(read.report.warnings);
    const std::vector<Ray> rays = io::parseRays(io::readFileBytes(options.rays), in_format, options.rays);

    const auto t0 = Clock::now();
    BvhOptions bvh_options = rayTreeOptions();
    bvh_options.spatial_splits = options.bvh == "sbvh";
    bvh_options.threads = options.threads;
    const RayTracer tracer(read.mesh.positions, read.mesh.triangles, bvh_options);
    const auto t1 = Clock::now();
    // Trace, then write the records (in parallel chunks, each chunk's records
    // in its own buffer, joined in order).
    ProgressBar bar("raycast");
    const RayResults results = traceRays(tracer, rays, query, options.threads, bar.counter("tracing", rays.size(), "rays"));
    bar.clear();
    const auto t2 = Clock::now();
    const size_t chunks = (rays.size() + kChunk - 1) / kChunk;
    std::vector<OutputBuffer> parts(chunks);
    parallelChunks(rays.size(), kChunk, options.threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) formatRecord(results, rays[i], query, i, *out_format, parts[begin / kChunk]);
    });
    OutputBuffer all;
    for (size_t c = 0; c < chunks; ++c) all.append(parts[c]);
    const size_t hit_total = results.hits;

    const bool to_file = !options.output.empty() && options.output != "-";
    const double build_s = std::chrono::duration<double>(t1 - t0).count();
    const double trace_s = std::chrono::duration<double>(t2 - t1).count();
    const double rate = trace_s > 0 ? static_cast<double>(rays.size()) / trace_s : 0;
    if (options.stats) {
        // A JSON line last (on stdout when the results go to a file): timings are
        // the only output that varies from run to run.
        OutputBuffer stats_line;
        OutputBuffer& all_or_stats = to_file ? stats_line : all;
        all_or_stats.text("{\"stats\":{\"rays\":").integer(rays.size()).text(",\"hits\":").integer(hit_total);
        all_or_stats.text(",\"triangles\":").integer(read.mesh.triangles.size()).text(",\"bvh_nodes\":").integer(tracer.binaryNodeCount());
        all_or_stats.text(",\"tree_bytes\":").integer(tracer.bytes().total());
        all_or_stats.text(",\"build_s\":").number(build_s).text(",\"trace_s\":").number(trace_s).text(",\"rays_per_s\":").number(rate);
        all_or_stats.text(",\"threads\":").integer(static_cast<uint64_t>(resolveThreads(options.threads))).text("}}\n");
        if (to_file) {
            writeOutput(options.output, all.str());
            writeOutput("-", stats_line.str());
            return kExitOk;
        }
    } else if (!options.quiet) {
        char line[256];
        std::snprintf(line, sizeof line, "raycast: %zu rays, %zu hit; BVH of %zu triangles in %.3g s; traced in %.3g s (%.3g rays/s, %d threads)",
                      rays.size(), hit_total, read.mesh.triangles.size(), build_s, trace_s, rate, resolveThreads(options.threads));
        std::fprintf(stderr, "solidkit: %s\n", line);
    }
    writeOutput(options.output, all.str());
    return kExitOk;
}

}  // namespace

void registerRaycast(CLI::App& app, Action& action) {
    auto options = std::make_shared<RaycastOptions>();
    CLI::App* cmd = app.add_subcommand("raycast", "Trace rays against a mesh (closest hit, any hit, every hit, or crossings)");
    addInputOptions(*cmd, options->input);
    addRecordOptions(*cmd, "rays", "ox oy oz dx dy dz [tmin tmax]", options->rays, options->rays_format);
    auto* closest = cmd->add_flag("--closest", options->closest, "the nearest hit of each ray (the default)");
    auto* any = cmd->add_flag("--any", options->any, "whether each ray hits anything (occlusion)");
    auto* all = cmd->add_flag("--all", options->all, "every hit of each ray, nearest first");
    auto* count = cmd->add_flag("--count", options->count, "how many triangles each ray crosses");
    for (CLI::Option* a : {closest, any, all, count})
        for (CLI::Option* b : {closest, any, all, count})
            if (a != b) a->excludes(b);
    addQueryOutputOptions(*cmd, {"ndjson", "text", "f32"}, options->output, options->output_format, options->threads);
    cmd->add_option("--bvh", options->bvh,
                    "sah (default: binned surface area heuristic) or sbvh (spatial splits: slower to build, "
                    "fewer tests on long thin triangles)")
        ->check(CLI::IsMember({"sah", "sbvh"}))
        ->capture_default_str();
    cmd->add_flag("--stats", options->stats,
                  "a JSON line of counts and timings instead of the summary on stderr: the last line of the output, "
                  "or stdout with -o FILE");
    cmd->add_flag("-q,--quiet", options->quiet, "no summary on stderr");
    cmd->footer(helpFooter("solidkit raycast scene.glb --rays rays.txt --closest > hits.ndjson"));
    cmd->callback([options, &action] { action = [options] { return runRaycast(*options); }; });
}

}  // namespace solidkit::cli
