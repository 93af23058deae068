// What every solidkit subcommand shares: exit codes, the input options, JSON
// output with the `solidkit` header, warnings on stderr.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/error.h"
#include "core/mesh/topology.h"
#include "io/json.h"
#include "io/mesh_io.h"
#include "ops/common.h"

namespace solidkit::cli {

// Exit statuses, the same for every command (docs/conventions.md, "Errors and
// exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;  // a requested check does not hold
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInvalidInput = 3;
inline constexpr int kExitGeometry = 4;
inline constexpr int kExitOutputFailed = 5;
inline constexpr int kExitInternal = 70;
// batch, stopped by SIGINT or SIGTERM with its finished results kept: the
// shell's 128 + SIGINT.
inline constexpr int kExitInterrupted = 130;

int exitCodeFor(Errc code);

// The exit-code table, for --help footers.
std::string exitCodesHelp();

// Seconds of the steady clock since `start` (src/ops/common.h).
using ops::Clock;
using ops::since;

// The action a subcommand leaves behind once its options are parsed.
using Action = std::function<int()>;

// INPUT and --format, as every command that reads a mesh takes them.
struct InputOptions {
    std::string path;
    std::string format;  // empty: from the extension
};
void addInputOptions(CLI::App& command, InputOptions& input);
// --weld-tolerance REL: the fraction of the bounding-box diagonal under which
// positions are welded before topology is judged (every command that judges it).
void addWeldToleranceOption(CLI::App& command, double& weld_rel);
// --threads N, 0 to 1024 (0: one per core), for every command that runs threads;
// `what` says what runs on them.
void addThreadsOption(CLI::App& command, int& threads, const std::string& what);

// The output format: --output-format when given, else the output's extension.
// Throws Error{Usage} when neither tells (always the case for "-" without the option).
io::Format resolveOutputFormat(const std::string& output, const std::string& output_format);

// A mesh-writing command's --output-format and --ascii, the same in every one.
void addMeshFormatOptions(CLI::App& command, std::string& output_format, bool& ascii);

// The one way a command turns its output options into io::WriteOptions: the
// format (resolveOutputFormat), binary unless --ascii, and the threads the
// writer may use (the command's --threads, 0 for one per core).
io::WriteOptions meshWriteOptions(const std::string& output, const std::string& output_format, bool ascii, int threads = 0);

// Format names for CLI11's IsMember.
std::vector<std::string> formatNames();
// Reads the command's input mesh, and makes its path the subject of the errors
// the core raises about it (errorSubject). `threads` is the command's
// --threads where it has one (0: one per core), for the readers that parse on
// several (the mesh is the same on any number).
io::ReadResult readInput(const InputOptions& input, int threads = 0);

// The path of the input the command read ("<stdin>" for -), empty before any:
// main.cpp puts it before a geometry or internal error's message, which the
// core writes without a file name (it knows none), so that every error names
// its file (`<file>: <fact>; <fix>`) without each command wrapping its calls.
const std::string& errorSubject();
// Makes `path` the subject of the errors that follow (a command with a
// second input, or a folder of them: score's HULLS).
void setErrorSubject(const std::string& path);

// Why a surface is not a solid, in the words every refusal uses (src/ops/common.h).
using ops::SurfaceFaults;
using ops::surfaceFaults;

// Footer of a subcommand's --help: an example and the exit codes.
std::string helpFooter(std::string_view example);

// {"version": ..., "command": ...}
io::Json header(std::string_view command);

// An option's comma-separated doubles, exactly `count` of them, all finite;
// else Error{Usage} naming the option and `form` (what to give instead).
std::vector<double> parseNumbers(const std::string& text, size_t count, const std::string& option, const std::string& form);

// JSON description of what was read: path, format, encoding, reader.
io::Json inputJson(const InputOptions& input, const io::ReadReport& report);

void printJson(const io::Json& value);
void warn(std::string_view message);
void printWarnings(const std::vector<std::string>& warnings);

// Subcommands; each adds itself to `app` and sets `action` when chosen.
void registerInfo(CLI::App& app, Action& action);
void registerConvert(CLI::App& app, Action& action);
void registerMassprops(CLI::App& app, Action& action);
void registerHull(CLI::App& app, Action& action);
void registerRaycast(CLI::App& app, Action& action);
void registerInside(CLI::App& app, Action& action);
void registerCheck(CLI::App& app, Action& action);
void registerSimplifyHull(CLI::App& app, Action& action);
void registerCrop(CLI::App& app, Action& action);
void registerDecompose(CLI::App& app, Action& action);
void registerScore(CLI::App& app, Action& action);
void registerContact(CLI::App& app, Action& action);
void registerSimulate(CLI::App& app, Action& action);
void registerRender(CLI::App& app, Action& action);
void registerBatch(CLI::App& app, Action& action);

}  // namespace solidkit::cli
