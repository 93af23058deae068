// solidkit: the command-line front end. Parses, dispatches, and is the only
// place that catches: solidkit::Error codes map to the exit statuses of
// DESIGN.md §4, and anything else is an internal error (70).
#include <clocale>
#include <iostream>

#include "command.h"

namespace {

int fail(int status, std::string_view message) {
    std::cerr << "solidkit: error: " << message << '\n';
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

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return fail(kExitUsage, std::string(e.what()) + "; see solidkit --help");
    }

    try {
        return action ? action() : kExitUsage;
    } catch (const solidkit::Error& e) {
        return fail(exitCodeFor(e.code()), e.what());
    } catch (const std::bad_alloc&) {
        return fail(kExitInternal, "out of memory");
    } catch (const std::exception& e) {
        return fail(kExitInternal, std::string("internal error: ") + e.what() + " (please report this)");
    }
}
