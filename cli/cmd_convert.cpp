// solidkit convert: any supported mesh format to any other.
#include <memory>

#include "command.h"

namespace solidkit::cli {
namespace {

struct ConvertOptions {
    InputOptions input;
    std::string output;
    std::string output_format;  // empty: from the output's extension
    bool ascii = false;         // PLY and STL: ASCII instead of binary
};

int runConvert(const ConvertOptions& options) {
    const io::WriteOptions write = meshWriteOptions(options.output, options.output_format, options.ascii);
    // note: an output that is the input is refused by the one write path (io/file_guard.h).
    const io::ReadResult read = readInput(options.input);
    printWarnings(read.report.warnings);
    const io::WriteReport written = io::writeMesh(read.mesh, options.output, write);
    for (const std::string& d : written.dropped)
        warn(std::string(io::formatName(*write.format)) + " cannot hold " + d + ": dropped");
    printWarnings(written.warnings);

    // The mesh itself goes to stdout with `-o -`; the report then stays off it.
    if (options.output == "-") return kExitOk;
    io::Json out;
    out["solidkit"] = header("convert");
    out["input"] = inputJson(options.input, read.report);
    out["output"] = io::Json{{"path", options.output}, {"format", io::formatName(written.format)}, {"encoding", written.encoding}};
    out["vertices"] = read.mesh.positions.size();
    out["triangles"] = read.mesh.triangles.size();
    out["polygons_triangulated"] = read.report.polygons_triangulated;
    out["dropped"] = written.dropped;
    std::vector<std::string> warnings = read.report.warnings;
    warnings.insert(warnings.end(), written.warnings.begin(), written.warnings.end());
    out["warnings"] = warnings;
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerConvert(CLI::App& app, Action& action) {
    auto options = std::make_shared<ConvertOptions>();
    CLI::App* cmd = app.add_subcommand("convert", "Convert a mesh between OBJ, OFF, PLY, STL, glTF, GLB and XYZ");
    addInputOptions(*cmd, options->input);
    cmd->add_option("-o,--output", options->output, "output file, or - for stdout (needs --output-format)")->required();
    addMeshFormatOptions(*cmd, options->output_format, options->ascii);
    cmd->footer(helpFooter("solidkit convert scan.ply -o scan.glb"));
    cmd->callback([options, &action] { action = [options] { return runConvert(*options); }; });
}

}  // namespace solidkit::cli
