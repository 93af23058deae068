// A file that grows by whole lines as results arrive: `batch`'s NDJSON, one
// line per job as it finishes, so that an interrupted batch keeps every
// result it had and `--resume` can read them back.
//
// The one exception to writeFileAtomically's rename (mesh_io.h), and kept as
// close to its promise as a growing file can be: the file is opened once
// (refusing an input of the process, as every output does), each line is
// appended with one write(2) of the whole line on an O_APPEND descriptor and
// flushed to the disk (fdatasync), so a crash or a kill leaves whole lines
// and at most one torn last line, which readers skip.
#pragma once

#include <string>
#include <string_view>

namespace solidkit::io {

class LineLog {
public:
    // Opens `path` to append to it (`append`), or creates it empty (replacing
    // a file there). "-" is stdout. Throws Error{Usage} when `path` is an
    // input (file_guard.h) and Error{OutputFailed} when it cannot be opened.
    LineLog(const std::string& path, bool append);
    ~LineLog();
    LineLog(const LineLog&) = delete;
    LineLog& operator=(const LineLog&) = delete;

    // Appends `line` and a newline. Throws Error{OutputFailed} when the
    // write fails (a full disk).
    void line(std::string_view line);

private:
    std::string path_;
    int fd_ = -1;  // -1: stdout
};

}  // namespace solidkit::io
