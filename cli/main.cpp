// solidkit: the command-line front end. Parses, dispatches, and is the only
// place that catches: solidkit::Error codes map to the exit statuses of
// docs/conventions.md, "Errors and exit codes", and anything else is an
// internal error (70).
#include <cerrno>
#include <cstdlib>
#include <clocale>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <malloc.h>
#include <string>
#include <string_view>
#include <vector>

#include "command.h"
#include "core/base/parallel.h"

namespace {

using namespace solidkit::cli;

int fail(int status, std::string_view message) {
    std::cerr << "solidkit: error: " << message << '\n';
    return status;
}

// Every command, in the order `solidkit --help` lists them. Only the one a
// run names is built (its options, checks and help): start-up is paid on
// every call of a CI content check, and building all fifteen parsers took
// about 0.6 ms of every start (bench/README.md, "Start-up"). `solidkit
// --help` (or no command) builds them all; `--version` alone builds none.
struct CommandEntry {
    std::string_view name;
    void (*add)(CLI::App&, Action&);
};
constexpr CommandEntry kCommands[] = {
    {"info", registerInfo},       {"convert", registerConvert},
    {"massprops", registerMassprops}, {"hull", registerHull},
    {"raycast", registerRaycast}, {"inside", registerInside},
    {"check", registerCheck},     {"simplify-hull", registerSimplifyHull},
    {"crop", registerCrop},       {"decompose", registerDecompose},
    {"score", registerScore},     {"contact", registerContact},
    {"simulate", registerSimulate}, {"render", registerRender},
    {"batch", registerBatch},
};

// The command argv[1] names, or nullptr when it names none (an option, or
// nothing).
const CommandEntry* namedCommand(int argc, char** argv) {
    if (argc < 2) return nullptr;
    for (const CommandEntry& command : kCommands)
        if (command.name == argv[1]) return &command;
    return nullptr;
}

// The first argument that is not an option names the command. CLI11 alone would
// answer an unknown one with "A subcommand is required" (and `solidkit crop
// --help` with the main help and exit 0), so a script probing for a command
// could not tell; name it, list the real ones, exit 2.
std::string unknownCommand(int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-' || namedCommand(argc, argv)) return {};
    std::string list;
    for (const CommandEntry& command : kCommands) list += (list.empty() ? "" : ", ") + std::string(command.name);
    return std::string(argv[1]) + ": unknown command; the commands are " + list + " (see solidkit --help)";
}

// A geometry or internal error from the core names no file (the core knows
// none): put the input's path before it, once.
std::string withSubject(const solidkit::Error& e) {
    const std::string& subject = solidkit::cli::errorSubject();
    const std::string message = e.what();
    const bool from_core = e.code() == solidkit::Errc::Geometry || e.code() == solidkit::Errc::Internal;
    std::string out = message;
    if (from_core && !subject.empty() && message.rfind(subject + ":", 0) != 0 && message.rfind(subject + " ", 0) != 0)
        out = subject + ": " + message;
    if (e.code() == solidkit::Errc::Internal && out.find("; ") == std::string::npos)
        out += "; this is a bug in solidkit: please report it with the input";
    return out;
}

// The report is the product: stdout that cannot take it (a full disk, a closed
// file) is a failed run, whatever the command returned. The one place every
// command's exit passes through.
int finish(int status) {
    std::cout.flush();
    const bool lost = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
    using solidkit::cli::kExitOutputFailed;
    if (lost && status != kExitOutputFailed)
        return fail(kExitOutputFailed, "<stdout>: the report could not be written (" + std::string(std::strerror(errno)) +
                                           "); check that the disk has space and the pipe is open");
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    std::setlocale(LC_ALL, "C");
    std::ios::sync_with_stdio(false);
#ifdef M_MMAP_THRESHOLD
    // Every allocation of 1 MiB or more is a mapping of its own, given back to
    // the system when it is freed. glibc's default moves that threshold up to
    // the largest block freed so far (32 MiB at most), after which a command's
    // large scratch arrays (a tree's build, a read's buffer) stay resident in
    // the heap and in each thread's arena once freed: raycast on 1.5M triangles
    // peaked at 228 MB, 175 MB with this (bench/README, "Memory").
    mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif

    // SOLIDKIT_THREADS: what a thread count of 0 (one per core) stands for
    // (docs/command-line.md); batch gives each job its share of the cores so.
    if (const char* text = std::getenv("SOLIDKIT_THREADS"); text && *text) {
        char* end = nullptr;
        const long threads = std::strtol(text, &end, 10);
        if (*end != '\0' || threads < 1 || threads > 1024)
            return fail(kExitUsage, std::string("SOLIDKIT_THREADS=") + text + ": not a thread count; give 1 to 1024, or unset it");
        solidkit::setDefaultThreads(static_cast<int>(threads));
    }

    CLI::App app{"solidkit: convex hulls, decomposition, cuts, mass properties and ray queries for 3D meshes"};
    app.set_version_flag("--version", std::string("solidkit ") + SOLIDKIT_VERSION);
    app.footer("\nRun 'solidkit COMMAND --help' for a command's options.\n\n" + exitCodesHelp() + "\n");
    app.require_subcommand(1);

    if (const std::string unknown = unknownCommand(argc, argv); !unknown.empty()) return fail(kExitUsage, unknown);
    Action action;
    if (const CommandEntry* named = namedCommand(argc, argv))
        named->add(app, action);
    else if (!(argc == 2 && std::string_view(argv[1]) == "--version"))
        for (const CommandEntry& command : kCommands) command.add(app, action);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return finish(app.exit(e));
    } catch (const CLI::CallForAllHelp& e) {
        return finish(app.exit(e));
    } catch (const CLI::CallForVersion& e) {
        return finish(app.exit(e));
    } catch (const CLI::ParseError& e) {
        // `<subject>: <fact>; <fix>` like every other error: the subject is the command line.
        std::string subject = "solidkit";
        for (const CLI::App* sub : app.get_subcommands()) subject += " " + sub->get_name();
        return fail(kExitUsage, subject + ": " + e.what() + "; see " + subject + " --help");
    }

    try {
        return finish(action ? action() : kExitUsage);
    } catch (const solidkit::Error& e) {
        return finish(fail(exitCodeFor(e.code()), withSubject(e)));
    } catch (const std::bad_alloc&) {
        return fail(kExitInternal, "<memory>: out of memory; free memory or process a smaller input");
    } catch (const std::exception& e) {
        return fail(kExitInternal, std::string("<internal>: ") + e.what() + "; this is a bug, please report it");
    }
}
