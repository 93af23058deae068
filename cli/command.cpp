#include "command.h"

#include <cctype>
#include <cmath>
#include <iostream>
#include <sstream>

namespace solidkit::cli {

int exitCodeFor(Errc code) {
    switch (code) {
        case Errc::Usage: return kExitUsage;
        case Errc::InvalidInput: return kExitInvalidInput;
        case Errc::Geometry: return kExitGeometry;
        case Errc::OutputFailed: return kExitOutputFailed;
        case Errc::Internal: return kExitInternal;
    }
    return kExitInternal;
}

std::string exitCodesHelp() {
    return "Exit codes: 0 ok, 1 a requested check does not hold, 2 usage, 3 input unreadable or invalid,\n"
           "            4 geometry failure, 5 output unwritable, 70 internal error.";
}

std::string helpFooter(std::string_view example) {
    return "\nExample:\n  " + std::string(example) + "\n\n" + exitCodesHelp() + "\n";
}

std::vector<std::string> formatNames() {
    std::vector<std::string> names;
    for (std::string_view n : io::allFormatNames()) names.emplace_back(n);
    return names;
}

void addInputOptions(CLI::App& command, InputOptions& input) {
    command.add_option("INPUT", input.path, "mesh or point file (obj, off, ply, stl, gltf, glb, xyz), or - for stdin")->required();
    command.add_option("--format", input.format, "input format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
}

void addThreadsOption(CLI::App& command, int& threads, const std::string& what) {
    command.add_option("--threads", threads, what + " (0 to 1024; default 0: one per core); the output is the same for any number")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
}

void addWeldToleranceOption(CLI::App& command, double& weld_rel) {
    command.add_option("--weld-tolerance", weld_rel,
                       "weld positions closer than this fraction of the bounding-box diagonal before judging topology")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
}

io::Format resolveOutputFormat(const std::string& output, const std::string& output_format) {
    std::optional<io::Format> format;
    if (!output_format.empty()) format = io::parseFormat(output_format);
    if (!format && output != "-") format = io::formatFromPath(output);
    if (!format) throw Error(Errc::Usage, output + ": cannot tell the output format from the name; pass --output-format");
    return *format;
}

void addMeshFormatOptions(CLI::App& command, std::string& output_format, bool& ascii) {
    command.add_option("--output-format", output_format, "output format when the extension does not tell")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    command.add_flag("--ascii", ascii, "write PLY or STL as ASCII (default: binary)");
}

io::WriteOptions meshWriteOptions(const std::string& output, const std::string& output_format, bool ascii, int threads) {
    io::WriteOptions write;
    write.format = resolveOutputFormat(output, output_format);
    write.binary = !ascii;
    write.threads = threads;
    return write;
}

namespace {
std::string& subject() {
    static std::string s;
    return s;
}
}  // namespace

const std::string& errorSubject() { return subject(); }

void setErrorSubject(const std::string& path) { subject() = path; }

io::ReadResult readInput(const InputOptions& input, int threads) {
    subject() = input.path == "-" ? "<stdin>" : input.path;
    io::ReadOptions options;
    options.threads = threads;
    if (!input.format.empty()) options.format = io::parseFormat(input.format);
    return io::readMesh(input.path, options);
}

io::Json header(std::string_view command) {
    return io::Json{{"version", SOLIDKIT_VERSION}, {"command", command}};
}

io::Json inputJson(const InputOptions& input, const io::ReadReport& report) {
    return io::Json{{"path", input.path},
                    {"format", io::formatName(report.format)},
                    {"encoding", report.encoding},
                    {"reader", report.reader}};
}

void printJson(const io::Json& value) { io::writeStdout(io::dumpJson(value)); }

void warn(std::string_view message) { std::cerr << "solidkit: warning: " << message << '\n'; }

void printWarnings(const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) warn(w);
}

std::vector<double> parseNumbers(const std::string& text, size_t count, const std::string& option, const std::string& form) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
        if (used == 0 || used != item.size() || !std::isfinite(v))
            throw Error(Errc::Usage, option + " " + text + ": \"" + item + "\" is not a finite number; give " + form);
        values.push_back(v);
    }
    if (values.size() != count)
        throw Error(Errc::Usage, option + " " + text + ": " + std::to_string(values.size()) + " numbers; give " + form);
    return values;
}

}  // namespace solidkit::cli
