// Finding and opening solidkit's modules (plugin.h).
#include "core/base/plugin.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "core/base/error.h"

namespace solidkit {
namespace {

// The folder of the running executable, from /proc/self/exe ("" when unknown).
std::string executableFolder() {
    std::vector<char> path(4096);
    const ssize_t n = ::readlink("/proc/self/exe", path.data(), path.size() - 1);
    if (n <= 0) return {};
    const std::string exe(path.data(), static_cast<size_t>(n));
    const size_t slash = exe.rfind('/');
    return slash == std::string::npos ? std::string{} : exe.substr(0, slash);
}

std::vector<std::string> searchFolders() {
    std::vector<std::string> folders;
    if (const char* dir = std::getenv("SOLIDKIT_PLUGIN_DIR"); dir && *dir) folders.emplace_back(dir);
    if (const std::string exe = executableFolder(); !exe.empty()) {
        folders.push_back(exe);
        folders.push_back(exe + "/../lib/solidkit");
    }
    return folders;
}

}  // namespace

void* pluginSymbol(const std::string& module, const char* symbol) {
    static std::mutex mutex;
    static std::map<std::string, void*> opened;
    const std::lock_guard<std::mutex> lock(mutex);
    void*& handle = opened[module];
    const std::string file = "lib" + module + ".so";
    std::string searched, why;
    if (!handle)
        for (const std::string& folder : searchFolders()) {
            const std::string path = folder + "/" + file;
            searched += (searched.empty() ? "" : ", ") + folder;
            if (::access(path.c_str(), F_OK) != 0) continue;
            handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (handle) break;
            const char* error = ::dlerror();
            why = error ? error : "dlopen failed";
        }
    if (!handle)
        throw Error(Errc::Internal, file + ": " + (why.empty() ? "not found in " + searched : why) +
                                        "; build or install solidkit's modules beside the executable, or set "
                                        "SOLIDKIT_PLUGIN_DIR to their folder");
    void* address = ::dlsym(handle, symbol);
    if (!address) throw Error(Errc::Internal, file + ": has no entry point " + symbol + "; it is from another solidkit build");
    return address;
}

}  // namespace solidkit
