// Input identities for the no-overwrite rule of file_guard.h. A file is known by
// (st_dev, st_ino) of the file a path resolves to, which is what makes links and
// `..` irrelevant; the path as the user gave it is kept for the message.
#include "io/file_guard.h"

#include <sys/stat.h>
#include <unistd.h>

#include <mutex>
#include <vector>

#include "core/base/error.h"

namespace solidkit::io {
namespace {

struct Identity {
    dev_t device;
    ino_t inode;
    std::string path;  // as first given, for messages
};

std::mutex& inputsMutex() {
    static std::mutex m;
    return m;
}

std::vector<Identity>& inputs() {
    static std::vector<Identity> v;
    return v;
}

}  // namespace

void rememberInput(const std::string& path) {
    struct stat st {};
    const int rc = path == "-" ? ::fstat(STDIN_FILENO, &st) : ::stat(path.c_str(), &st);
    if (rc != 0 || !S_ISREG(st.st_mode)) return;
    const std::lock_guard lock(inputsMutex());
    for (const Identity& known : inputs())
        if (known.device == st.st_dev && known.inode == st.st_ino) return;
    inputs().push_back({st.st_dev, st.st_ino, path == "-" ? "<stdin>" : path});
}

void refuseInputOverwrite(const std::string& path) {
    if (path == "-") return;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return;  // nothing there yet (or unreachable: the write reports it)
    const std::lock_guard lock(inputsMutex());
    for (const Identity& known : inputs()) {
        if (known.device != st.st_dev || known.inode != st.st_ino) continue;
        const std::string same = known.path == path ? "" : " (" + known.path + ")";
        throw Error(Errc::Usage, path + ": is an input of this command" + same +
                                     "; write the output to another file");
    }
}

void forgetInputs() {
    const std::lock_guard lock(inputsMutex());
    inputs().clear();
}

}  // namespace solidkit::io
