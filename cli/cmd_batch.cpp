// solidkit batch: many jobs from a manifest, on every core, each a solidkit
// command run as its own process; one NDJSON result line per job as it
// finishes, a summary at the end, and --resume after an interruption
// (docs/batch.md).
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <memory>
#include <sstream>

#include "command.h"
#include "core/base/parallel.h"
#include "io/file_guard.h"
#include "io/line_log.h"
#include "io/manifest.h"
#include "job_runner.h"
#include "progress.h"

namespace solidkit::cli {
namespace {

struct BatchOptions {
    std::string manifest;
    std::string manifest_format;  // empty: from the extension
    std::string output = "-";
    int jobs = 0;
    bool resume = false;
    bool dry_run = false;
};

using BatchJob = io::ManifestJob;

// The words of a "command" field ("simulate rigid" is two).
std::vector<std::string> commandWords(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

// The job's arguments after the executable: COMMAND INPUTS... [-o OUTPUT] ARGS...
std::vector<std::string> launchArgs(const BatchJob& job) {
    std::vector<std::string> args = commandWords(job.command);
    args.insert(args.end(), job.inputs.begin(), job.inputs.end());
    if (!job.output.empty()) {
        args.push_back("-o");
        args.push_back(job.output);
    }
    args.insert(args.end(), job.args.begin(), job.args.end());
    return args;
}

std::vector<BatchJob> readManifest(const BatchOptions& options) {
    const std::string& path = options.manifest;
    const std::string name = path == "-" ? "<stdin>" : path;
    std::string text;
    if (path != "-") {
        if (std::filesystem::is_directory(path)) throw Error(Errc::InvalidInput, path + ": is a folder; give a manifest file");
        std::ifstream file(path, std::ios::binary);
        if (!file) throw Error(Errc::InvalidInput, path + ": cannot be read; check that the manifest exists");
        io::rememberInput(path);
        text.assign(std::istreambuf_iterator<char>(file), {});
        if (file.bad()) throw Error(Errc::InvalidInput, path + ": read failed; check the manifest");
    } else {
        io::rememberInput("-");
        text.assign(std::istreambuf_iterator<char>(std::cin), {});
    }
    const bool csv = options.manifest_format.empty() ? path.size() > 4 && path.ends_with(".csv") : options.manifest_format == "csv";
    return io::parseManifest(text, csv ? io::ManifestFormat::Csv : io::ManifestFormat::Ndjson, name);
}

// The results of an earlier run that --resume keeps: job key to exit code.
std::map<std::string, std::optional<int>> earlierResults(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    std::map<std::string, std::optional<int>> done;
    for (io::EarlierResult& r : io::parseResults(text)) done[r.key] = r.exit_code;
    return done;
}

// The job's line of results: what it was, how it ended, its report.
io::Json resultLine(const BatchJob& job, const JobEnd& end) {
    io::Json j;
    j["job"] = job.line;
    if (!job.id.empty()) j["id"] = job.id;
    j["command"] = job.command;
    j["inputs"] = job.inputs;
    j["output"] = job.output.empty() ? io::Json(nullptr) : io::Json(job.output);
    j["args"] = job.args;
    j["exit_code"] = end.exit_code;
    j["seconds"] = end.seconds;
    io::Json warnings = io::Json::array();
    std::string error;
    std::istringstream err(end.err);
    for (std::string line; std::getline(err, line);) {
        if (line.rfind("solidkit: warning: ", 0) == 0) warnings.push_back(line.substr(19));
        if (line.rfind("solidkit: error: ", 0) == 0) error = line.substr(17);
    }
    // The job's report when its stdout is one JSON document; its size otherwise
    // (NDJSON, or a mesh on stdout: give the job an output file to keep it).
    io::Json report = io::Json::parse(end.out, nullptr, false);
    if (!end.out.empty() && !report.is_discarded())
        j["report"] = std::move(report);
    else
        j["stdout_bytes"] = end.out.size();
    j["error"] = error.empty() ? io::Json(nullptr) : io::Json(error);
    j["warnings"] = std::move(warnings);
    return j;
}

volatile sig_atomic_t g_batch_signal = 0;
void onBatchSignal(int signal) { g_batch_signal = signal; }

int runBatch(const BatchOptions& options) {
    if (options.resume && options.output == "-")
        throw Error(Errc::Usage, "--resume: reads the results of the run before; give them with -o RESULTS.ndjson");
    const std::vector<BatchJob> jobs = readManifest(options);
    namespace fs = std::filesystem;
    // Jobs run in the manifest's folder: its paths are relative to it.
    const std::string folder =
        options.manifest == "-" ? std::string() : fs::absolute(fs::path(options.manifest)).parent_path().string();
    if (options.dry_run) {  // each job as read, its command line, and nothing run
        for (const BatchJob& job : jobs) {
            io::Json line{{"job", job.line}};
            if (!job.id.empty()) line["id"] = job.id;
            line["command"] = job.command;
            line["inputs"] = job.inputs;
            line["output"] = job.output.empty() ? io::Json(nullptr) : io::Json(job.output);
            line["args"] = job.args;
            line["folder"] = folder;
            line["argv"] = launchArgs(job);
            std::cout << line.dump() << '\n';
        }
        return kExitOk;
    }
    const std::map<std::string, std::optional<int>> earlier =
        options.resume && fs::exists(options.output) ? earlierResults(options.output) : std::map<std::string, std::optional<int>>{};
    io::LineLog results(options.output, options.resume);

    const int slots = resolveThreads(options.jobs);
    // Each job's commands take their share of the cores (SOLIDKIT_THREADS,
    // docs/batch.md), so that `slots` jobs do not each start one thread per core.
    const int job_threads = std::max(1, resolveThreads(0) / slots);
    std::vector<size_t> pending;
    std::map<int, size_t> exit_codes;
    size_t skipped = 0;
    for (size_t i = 0; i < jobs.size(); ++i) {
        const auto it = earlier.find(jobs[i].key());
        // A job with a result line (an exit code: a crash has none) and its
        // output is done, whatever its code: a job that fails on its input
        // fails again, and a job whose failure left no output runs again.
        const bool finished = it != earlier.end() && it->second &&
                              (jobs[i].output.empty() || fs::exists(fs::path(folder) / jobs[i].output));
        if (finished) {
            ++skipped;
            ++exit_codes[*it->second];
        } else {
            pending.push_back(i);
        }
    }

    struct sigaction action {}, old_int {}, old_term {};
    action.sa_handler = onBatchSignal;  // no SA_RESTART: the pool's wait returns at once
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int);
    sigaction(SIGTERM, &action, &old_term);
    g_batch_signal = 0;

    const Clock::time_point start = Clock::now();
    ProgressBar bar("batch");
    std::vector<io::Json> ended_jobs;
    size_t next = 0, ran = 0;
    bool forwarded = false;
    {
        JobPool pool(slots);
        while (true) {
            while (!g_batch_signal && next < pending.size() && !pool.full()) {
                const BatchJob& job = jobs[pending[next++]];
                JobLaunch launch;
                launch.args = launchArgs(job);
                if (!job.output.empty()) {
                    // The output's folder is made, so that a manifest can name a tree of outputs.
                    std::error_code ec;
                    const fs::path target = fs::path(folder) / job.output;
                    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
                }
                launch.folder = folder;
                launch.env = {"SOLIDKIT_THREADS=" + std::to_string(job_threads)};
                pool.start(pending[next - 1], launch);
            }
            if (pool.idle() && (g_batch_signal || next == pending.size())) break;
            if (g_batch_signal && !forwarded) {
                bar.clear();
                // Ctrl-C reached the jobs from the terminal already; a signal sent
                // to the batch alone is passed on.
                pool.signalAll(g_batch_signal);
                forwarded = true;
            }
            for (JobEnd& end : pool.wait(std::chrono::milliseconds(200))) {
                if (end.signal != 0 && g_batch_signal) continue;  // interrupted: no result, --resume runs it again
                const BatchJob& job = jobs[end.id];
                io::Json line = resultLine(job, end);
                if (end.signal != 0) line["signal"] = end.signal;  // it crashed: its own failure
                results.line(line.dump());
                ++exit_codes[end.exit_code];
                ++ran;
                ended_jobs.push_back(std::move(line));
            }
            const double elapsed = since(start);
            const size_t done = ran + skipped;
            const double rate = elapsed > 0 ? static_cast<double>(ran) / elapsed : 0;
            std::string detail = std::to_string(done) + "/" + std::to_string(jobs.size()) + " jobs";
            if (rate > 0) {
                char text[96];
                std::snprintf(text, sizeof text, ", %.2f a second, %.0fs left", rate,
                              static_cast<double>(pending.size() - std::min(pending.size(), ran)) / rate);
                detail += text;
            }
            bar.update("jobs", static_cast<double>(done) / static_cast<double>(jobs.size()), detail);
        }
    }
    bar.clear();
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);

    io::Json out;
    out["solidkit"] = header("batch");
    out["manifest"] = options.manifest;
    out["results"] = options.output;
    out["jobs"] = jobs.size();
    out["ran"] = ran;
    out["skipped"] = skipped;
    out["not_run"] = pending.size() - ran;
    out["interrupted"] = g_batch_signal != 0;
    io::Json codes = io::Json::object();
    bool all_ok = true;
    for (const auto& [code, count] : exit_codes) {
        codes[std::to_string(code)] = count;
        all_ok = all_ok && code == 0;
    }
    out["exit_codes"] = std::move(codes);
    io::Json failed = io::Json::array();
    for (const io::Json& j : ended_jobs)
        if (j["exit_code"] != 0)
            failed.push_back({{"job", j["job"]}, {"command", j["command"]}, {"inputs", j["inputs"]},
                              {"exit_code", j["exit_code"]}, {"error", j["error"]}});
    out["failed"] = std::move(failed);
    std::vector<const io::Json*> by_time;
    for (const io::Json& j : ended_jobs) by_time.push_back(&j);
    std::stable_sort(by_time.begin(), by_time.end(),
                     [](const io::Json* a, const io::Json* b) { return (*a)["seconds"].get<double>() > (*b)["seconds"].get<double>(); });
    io::Json slowest = io::Json::array();
    for (size_t i = 0; i < std::min<size_t>(5, by_time.size()); ++i)
        slowest.push_back({{"job", (*by_time[i])["job"]}, {"command", (*by_time[i])["command"]},
                           {"inputs", (*by_time[i])["inputs"]}, {"seconds", (*by_time[i])["seconds"]}});
    out["slowest"] = std::move(slowest);
    out["seconds"] = since(start);
    if (options.output == "-")
        std::cout << io::Json{{"summary", out}}.dump() << '\n';
    else
        printJson(out);
    if (g_batch_signal) {
        std::cerr << "solidkit: warning: batch: interrupted; " << ran << " results kept, " << pending.size() - ran
                  << " jobs not run (--resume runs them)\n";
        return kExitInterrupted;
    }
    return all_ok ? kExitOk : kExitCheckFailed;
}

}  // namespace

void registerBatch(CLI::App& app, Action& action) {
    auto options = std::make_shared<BatchOptions>();
    CLI::App* cmd = app.add_subcommand("batch", "Many solidkit jobs from a manifest, in parallel, one result line each");
    cmd->add_option("MANIFEST", options->manifest, "jobs, one a line: NDJSON objects, or CSV with a header; - for stdin")->required();
    cmd->add_option("--manifest-format", options->manifest_format, "ndjson or csv (default: csv for *.csv, else ndjson)")
        ->check(CLI::IsMember({"ndjson", "csv"}));
    cmd->add_option("-o,--output", options->output, "the results, one NDJSON line a job as it ends; - for stdout")
        ->capture_default_str();
    cmd->add_option("-j,--jobs", options->jobs, "jobs at once (0 to 1024; default 0: one per core)")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    cmd->add_flag("--resume", options->resume,
                  "keep the results already in -o's file and run only the jobs without one, or whose output is gone");
    cmd->add_flag("--dry-run", options->dry_run, "print each job and its command line as NDJSON, and run nothing");
    cmd->footer(helpFooter("solidkit batch assets.ndjson --jobs 2 -o results.ndjson"));
    cmd->callback([options, &action] { action = [options] { return runBatch(*options); }; });
}

}  // namespace solidkit::cli
