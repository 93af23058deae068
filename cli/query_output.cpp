#include "query_output.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstring>
#include <filesystem>

#include "command.h"
#include "core/base/error.h"
#include "io/mesh_io.h"

namespace solidkit::cli {

io::RecordFormat resolveRecordFormat(const std::string& path, const std::string& option) {
    if (!option.empty()) {
        if (const auto f = io::parseRecordFormat(option)) return *f;
        throw Error(Errc::Usage, "unknown record format '" + option + "'; use text, ndjson, f32 or f64");
    }
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".ndjson" || ext == ".jsonl") return io::RecordFormat::Ndjson;
    if (ext == ".f32") return io::RecordFormat::F32;
    if (ext == ".f64") return io::RecordFormat::F64;
    return io::RecordFormat::Text;
}

void addRecordOptions(CLI::App& command, const std::string& kind, const std::string& record, std::string& path,
                      std::string& format) {
    command.add_option("--" + kind, path, kind + " file, or - for stdin: " + record + " per record")->required();
    command.add_option("--" + kind + "-format", format, "text, ndjson, f32 or f64 (default: from the extension, else text)")
        ->check(CLI::IsMember({"text", "ndjson", "f32", "f64"}, CLI::ignore_case));
}

void addQueryOutputOptions(CLI::App& command, const std::vector<std::string>& formats, std::string& output,
                           std::string& output_format, int& threads) {
    std::string names;
    for (const std::string& f : formats) names += (names.empty() ? "" : ", ") + f;
    output_format = formats.front();
    command.add_option("--output-format", output_format, names + " (default " + formats.front() + ")")
        ->check(CLI::IsMember(formats, CLI::ignore_case));
    command.add_option("-o,--output", output, "results file (default: stdout)");
    addThreadsOption(command, threads, "threads");
}

OutputBuffer& OutputBuffer::number(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v);
    s_.append(buf, r.ptr);
    return *this;
}

OutputBuffer& OutputBuffer::integer(uint64_t v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s_.append(buf, r.ptr);
    return *this;
}

OutputBuffer& OutputBuffer::text(std::string_view t) {
    s_.append(t);
    return *this;
}

OutputBuffer& OutputBuffer::vec(Vec3 v) {
    return text("[").number(v.x).text(",").number(v.y).text(",").number(v.z).text("]");
}

template <class T>
OutputBuffer& OutputBuffer::raw(T value) {
    static_assert(std::endian::native == std::endian::little, "binary output assumes a little-endian host");
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    s_.append(b, sizeof(T));
    return *this;
}
template OutputBuffer& OutputBuffer::raw<float>(float);
template OutputBuffer& OutputBuffer::raw<uint32_t>(uint32_t);

void writeOutput(const std::string& path, std::string_view bytes) {
    io::writeFileAtomically(path.empty() ? "-" : path, bytes);
}

}  // namespace solidkit::cli
