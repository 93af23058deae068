// What raycast and inside share: the record formats of their inputs (from the
// option or the file's extension), a fast writer for their per-query output, and
// where it goes (stdout, or a file written atomically).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/math.h"
#include "io/records.h"

namespace solidkit::cli {

// --KIND FILE (required; - for stdin) and --KIND-format: the per-query records
// a command reads. `record` describes one record ("x y z").
void addRecordOptions(CLI::App& command, const std::string& kind, const std::string& record, std::string& path,
                      std::string& format);
// -o/--output (default stdout), --output-format (one of `formats`, the first the
// default) and --threads.
void addQueryOutputOptions(CLI::App& command, const std::vector<std::string>& formats, std::string& output,
                           std::string& output_format, int& threads);

// --rays-format / --points-format when given, else from the extension (.txt and
// .xyz: text, .ndjson and .jsonl: ndjson, .f32, .f64), else text.
io::RecordFormat resolveRecordFormat(const std::string& path, const std::string& option);

// Appends numbers and text to one growing buffer: shortest round-trip digits
// (std::to_chars), -0 written as 0, no locale.
class OutputBuffer {
public:
    OutputBuffer& number(double v);
    OutputBuffer& integer(uint64_t v);
    OutputBuffer& text(std::string_view s);
    OutputBuffer& vec(Vec3 v);  // [x,y,z]
    template <class T>
    OutputBuffer& raw(T value);  // little-endian bytes
    void append(const OutputBuffer& other) { s_.append(other.s_); }
    const std::string& str() const { return s_; }

private:
    std::string s_;
};

// Writes `bytes` to `path`, or to stdout when path is empty or "-".
void writeOutput(const std::string& path, std::string_view bytes);

}  // namespace solidkit::cli
