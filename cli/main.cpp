// solidkit: the command-line front end. Parses, dispatches, and is the only
// place that catches: solidkit::Error codes map to the exit statuses of
// docs/conventions.md, "Errors and exit codes", and anything else is an
// internal error (70).
#include <cerrno>
#include <clocale>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "command.h"

namespace {

int fail(int status, std::string_view message) {
    std::cerr << "solidkit: error: " << message << '\n';
    return status;
}

std::vector<std::string> commandNames(CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
    return names;
}

// The first argument that is not an option names the command. CLI11 alone would
// answer an unknown one with "A subcommand is required" (and `solidkit crop
// --help` with the main help and exit 0), so a script probing for a command
// could not tell; name it, list the real ones, exit 2.
std::string unknownCommand(CLI::App& app, int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-') return {};
    const std::vector<std::string> names = commandNames(app);
    for (const std::string& n : names)
        if (n == argv[1]) return {};
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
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
    using namespace solidkit::cli;
    std::setlocale(LC_ALL, "C");
    std::ios::sync_with_stdio(false);

    CLI::App app{"solidkit: convex hulls, decomposition, cuts, mass properties and ray queries for 3D meshes"};
    app.set_version_flag("--version", std::string("solidkit ") + SOLIDKIT_VERSION);
    app.footer("\nRun 'solidkit COMMAND --help' for a command's options.\n\n" + exitCodesHelp() + "\n");
    app.require_subcommand(1);

    Action action;
    registerInfo(app, action);
    registerConvert(app, action);
    registerMassprops(app, action);
    registerHull(app, action);
    registerRaycast(app, action);
    registerInside(app, action);
    registerCheck(app, action);
    registerSimplifyHull(app, action);
    registerCrop(app, action);
    registerDecompose(app, action);
    registerScore(app, action);
    registerContact(app, action);
    registerSimulate(app, action);

    if (const std::string unknown = unknownCommand(app, argc, argv); !unknown.empty())
        return fail(kExitUsage, unknown);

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
