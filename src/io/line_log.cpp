#include "io/line_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/base/error.h"
#include "io/file_guard.h"
#include "io/mesh_io.h"

namespace solidkit::io {

LineLog::LineLog(const std::string& path, bool append) : path_(path) {
    if (path == "-") return;
    refuseInputOverwrite(path);
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC | O_APPEND), 0666);
    if (fd_ < 0)
        throw Error(Errc::OutputFailed, path + ": cannot open it to write (" + std::strerror(errno) +
                                            "); check that its folder exists and can be written");
}

LineLog::~LineLog() {
    if (fd_ >= 0) ::close(fd_);
}

void LineLog::line(std::string_view text) {
    std::string whole(text);
    whole.push_back('\n');
    if (fd_ < 0) return writeStdout(whole);
    size_t written = 0;
    while (written < whole.size()) {
        const ssize_t n = ::write(fd_, whole.data() + written, whole.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
            throw Error(Errc::OutputFailed, path_ + ": write failed (" + std::strerror(errno) + "); check free space");
        written += static_cast<size_t>(n);
    }
    if (::fdatasync(fd_) != 0 && errno != EINVAL)
        throw Error(Errc::OutputFailed, path_ + ": cannot flush it to the disk (" + std::strerror(errno) + "); check the disk");
}

}  // namespace solidkit::io
