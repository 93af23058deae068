// Code solidkit loads only when a command needs it: a shared module built
// beside the executable (a "plugin"), opened with dlopen on first use.
//
// Why: every shared library the executable is linked against is loaded and
// relocated at every start, whatever the command, and start-up is paid on
// every call of a CI content check. TetGen (massprops --verify tetgen) and
// OpenMesh (binary STL output) are each needed by one path only, so each is
// linked into its own module instead (src/verify/tetgen_plugin.cpp,
// src/io/openmesh_plugin.cpp), and the executable carries no C++ shared
// library at all (CMakeLists.txt, SOLIDKIT_STATIC_RUNTIME).
//
// A module's entry points are extern "C" functions on plain data, and catch
// everything inside: the module and the executable may each carry their own
// C++ runtime, so no C++ object, allocation or exception crosses.
//
// Where a module is looked for, first found wins: $SOLIDKIT_PLUGIN_DIR, the
// executable's own folder (a build tree), and ../lib/solidkit beside it (an
// installed tree).
#pragma once

#include <string>

namespace solidkit {

// The address of `symbol` in the module lib<module>.so, loaded once per
// process. Throws Error{Internal} naming the module, the folders searched and
// the loader's reason when it cannot be loaded or lacks the symbol.
void* pluginSymbol(const std::string& module, const char* symbol);

}  // namespace solidkit
