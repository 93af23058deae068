// solidkit render: a PNG picture of meshes, ray-traced by the core's tree
// (src/render/render.h), with a JSON report of how it was framed
// (docs/render.md).
#include <charconv>
#include <memory>

#include "command.h"
#include "progress.h"
#include "io/png.h"
#include "query_output.h"
#include "render/render.h"

namespace solidkit::cli {
namespace {

struct RenderCommandOptions {
    std::vector<std::string> inputs;
    std::string format;                // --format, for a "-" input or overlay
    std::vector<std::string> overlays;
    std::string overlay_style = "translucent";
    std::string output;
    std::string view = "iso";
    std::string up = "y";
    std::string size = "800x600";
    std::string background = "white";
    int samples = 2;
    bool parts = false;
    bool edges = false;
    int threads = 0;
};

// The named views, as (azimuth, elevation) in degrees (render::View).
struct NamedView {
    const char* name;
    double azimuth, elevation;
};
constexpr NamedView kViews[] = {
    {"iso", 45, 35.264389682754654}, {"front", 0, 0}, {"back", 180, 0}, {"side", 90, 0}, {"right", 90, 0},
    {"left", -90, 0},                 {"top", 0, 90}, {"bottom", 0, -90},
};

render::View parseView(const std::string& text, const std::string& up) {
    render::View view;
    view.up = up == "x" ? render::Axis::X : up == "z" ? render::Axis::Z : render::Axis::Y;
    for (const NamedView& v : kViews)
        if (text == v.name) {
            view.azimuth = v.azimuth;
            view.elevation = v.elevation;
            return view;
        }
    const std::vector<double> numbers =
        parseNumbers(text, 2, "--view", "iso, front, back, side (right), left, top, bottom, or AZIMUTH,ELEVATION in degrees");
    if (!(numbers[1] >= -90 && numbers[1] <= 90))
        throw Error(Errc::Usage, "--view " + text + ": the elevation is beyond 90 degrees; give one from -90 to 90");
    view.azimuth = numbers[0];
    view.elevation = numbers[1];
    return view;
}

// "WxH" in pixels.
std::pair<int, int> parseSize(const std::string& text) {
    const size_t x = text.find('x');
    auto side = [&](std::string_view s) {
        int v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || v < 1 || v > render::kMaxSide)
            throw Error(Errc::Usage, "--size " + text + ": not a picture size; give WIDTHxHEIGHT in pixels, each 1 to " +
                                         std::to_string(render::kMaxSide) + " (800x600)");
        return v;
    };
    if (x == std::string::npos) side("");
    return {side(std::string_view(text).substr(0, x)), side(std::string_view(text).substr(x + 1))};
}

// white, black, transparent, or #RRGGBB.
std::array<float, 4> parseBackground(const std::string& text) {
    if (text == "white") return {1, 1, 1, 1};
    if (text == "black") return {0, 0, 0, 1};
    if (text == "transparent") return {1, 1, 1, 0};
    auto hex = [&](size_t at) {
        int v = 0;
        const auto [end, ec] = std::from_chars(text.data() + at, text.data() + at + 2, v, 16);
        if (ec != std::errc{} || end != text.data() + at + 2) return -1;
        return v;
    };
    if (text.size() == 7 && text[0] == '#') {
        const int r = hex(1), g = hex(3), b = hex(5);
        if (r >= 0 && g >= 0 && b >= 0) return {static_cast<float>(r) / 255, static_cast<float>(g) / 255, static_cast<float>(b) / 255, 1};
    }
    throw Error(Errc::Usage, "--background " + text + ": not a colour; give white, black, transparent or #RRGGBB");
}

// A crop's caps are the parts named "cap" or "<piece>.cap" (crop.md): they
// keep this colour whatever --parts says, so a cut shows where it closed.
constexpr render::Colour kCapColour{1.0f, 0.42f, 0.28f};
constexpr render::Colour kOverlayColour{0.95f, 0.55f, 0.10f};

bool isCap(const std::string& name) { return name == "cap" || (name.size() > 4 && name.ends_with(".cap")); }

// Per triangle, its colour: one per part with --parts (counting on from
// `next_part` across the inputs; a mesh without parts is one), else `whole`,
// and caps in kCapColour. Empty when every triangle has `whole`.
std::vector<render::Colour> triangleColours(const Mesh& mesh, bool parts, render::Colour whole, size_t& next_part) {
    std::vector<render::Colour> part_colours;
    std::vector<render::Colour> out;
    if (!mesh.hasParts()) {
        if (!parts) return out;
        out.assign(mesh.triangles.size(), render::partColour(next_part++));
        return out;
    }
    bool any_cap = false;
    for (const Part& p : mesh.parts) {
        const bool cap = isCap(p.name);
        any_cap = any_cap || cap;
        part_colours.push_back(cap ? kCapColour : parts ? render::partColour(next_part++) : whole);
    }
    if (!parts && !any_cap) return out;
    out.resize(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) out[t] = part_colours[mesh.triangle_parts[t]];
    return out;
}

io::Json vecJson(Vec3 v) { return io::Json::array({v.x + 0.0, v.y + 0.0, v.z + 0.0}); }

int runRender(const RenderCommandOptions& options) {
    // Everything the options say is checked before anything is read.
    const bool to_stdout = options.output == "-";
    if (!to_stdout && !(options.output.size() > 4 && options.output.ends_with(".png")))
        throw Error(Errc::Usage, "-o " + options.output + ": render writes PNG; name the output *.png, or - for stdout");
    const auto [width, height] = parseSize(options.size);
    render::RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.samples = options.samples;
    ro.view = parseView(options.view, options.up);
    ro.background = parseBackground(options.background);
    ro.threads = options.threads;
    size_t stdin_inputs = 0;
    for (const std::vector<std::string>* list : {&options.inputs, &options.overlays})
        for (const std::string& path : *list) stdin_inputs += path == "-" ? 1 : 0;
    if (stdin_inputs > 1) throw Error(Errc::Usage, "-: stdin can be read once; give the other inputs as files");

    // The inputs, then the overlays, each read as every command reads one.
    struct Read {
        InputOptions input;
        io::ReadResult result;
    };
    std::vector<Read> reads;
    for (const std::vector<std::string>* list : {&options.inputs, &options.overlays})
        for (const std::string& path : *list) {
            Read r{InputOptions{path, options.format}, {}};
            r.result = readInput(r.input, options.threads);
            printWarnings(r.result.report.warnings);
            if (r.result.mesh.triangles.empty())
                throw Error(Errc::Geometry, (path == "-" ? std::string("<stdin>") : path) +
                                                ": has no triangles; render draws surfaces (for points, draw their hull: "
                                                "solidkit hull POINTS -o hull.obj)");
            reads.push_back(std::move(r));
        }

    std::vector<render::Layer> layers(reads.size());
    size_t next_part = 0;
    const size_t inputs = options.inputs.size();
    for (size_t i = 0; i < reads.size(); ++i) {
        render::Layer& layer = layers[i];
        layer.mesh = &reads[i].result.mesh;
        if (i < inputs) {
            if (inputs > 1) layer.colour = render::partColour(i);
            layer.edges = options.edges;
            layer.triangle_colours = triangleColours(*layer.mesh, options.parts, layer.colour, next_part);
        } else {
            layer.colour = kOverlayColour;
            layer.style = options.overlay_style == "edges" ? render::LayerStyle::Edges : render::LayerStyle::Translucent;
        }
    }
    ProgressBar bar("render");
    ro.progress = bar.counter("tracing", static_cast<size_t>(ro.height), "rows");
    const render::Rendered picture = render::render(layers, ro);
    bar.clear();
    const std::string png = io::encodePng(picture.image.width, picture.image.height, picture.image.rgba);
    writeOutput(options.output, png);
    if (to_stdout) return kExitOk;  // the picture went to stdout; the report stays off it

    io::Json out;
    out["solidkit"] = header("render");
    io::Json in = io::Json::array(), over = io::Json::array();
    for (size_t i = 0; i < reads.size(); ++i) {
        io::Json j = inputJson(reads[i].input, reads[i].result.report);
        j["triangles"] = reads[i].result.mesh.triangles.size();
        j["parts"] = reads[i].result.mesh.parts.size();
        (i < inputs ? in : over).push_back(std::move(j));
    }
    out["inputs"] = std::move(in);
    out["overlays"] = std::move(over);
    out["output"] = io::Json{{"path", options.output}, {"format", "png"}, {"bytes", png.size()}};
    out["width"] = width;
    out["height"] = height;
    out["samples"] = options.samples;
    const render::Frame& f = picture.frame;
    out["view"] = io::Json{{"name", options.view},     {"azimuth", ro.view.azimuth},    {"elevation", ro.view.elevation},
                           {"up_axis", options.up},    {"toward_eye", vecJson(f.toward_eye)},
                           {"screen_right", vecJson(f.right)}, {"screen_up", vecJson(f.up)}};
    out["centre"] = vecJson(f.centre);
    out["pixel_size"] = f.pixel_size;
    out["colours"] = next_part;
    out["covered_pixels"] = picture.covered_pixels;
    printJson(out);
    return kExitOk;
}

}  // namespace

void registerRender(CLI::App& app, Action& action) {
    auto options = std::make_shared<RenderCommandOptions>();
    CLI::App* cmd = app.add_subcommand("render", "A PNG picture of meshes, ray-traced: shaded, parts in colours, hulls over them");
    cmd->add_option("INPUT", options->inputs, "mesh files to draw (obj, off, ply, stl, gltf, glb), or - for stdin")->required();
    cmd->add_option("--format", options->format, "input format when the extension does not tell (required for stdin)")
        ->check(CLI::IsMember(formatNames(), CLI::ignore_case));
    cmd->add_option("-o,--output", options->output, "the picture, a .png file, or - for stdout")->required();
    cmd->add_option("--view", options->view, "iso, front, back, side (right), left, top, bottom, or AZIMUTH,ELEVATION in degrees")
        ->capture_default_str();
    cmd->add_option("--up", options->up, "the model's up axis")->check(CLI::IsMember({"x", "y", "z"}))->capture_default_str();
    cmd->add_option("--size", options->size, "WIDTHxHEIGHT in pixels")->capture_default_str();
    cmd->add_option("--samples", options->samples, "rays per pixel side (anti-aliasing: 2 is 4 rays a pixel)")
        ->check(CLI::Range(1, render::kMaxSamples))
        ->capture_default_str();
    cmd->add_option("--overlay", options->overlays, "a mesh drawn over the inputs (hulls over their mesh); repeatable");
    cmd->add_option("--overlay-style", options->overlay_style, "the overlays translucent with their edges, or edges only")
        ->check(CLI::IsMember({"translucent", "edges"}))
        ->capture_default_str();
    cmd->add_flag("--parts", options->parts, "one colour per part (OBJ object, glTF node, hull of a decomposition)");
    cmd->add_flag("--edges", options->edges, "draw the inputs' crease, boundary and non-manifold edges");
    cmd->add_option("--background", options->background, "white, black, transparent, or #RRGGBB")->capture_default_str();
    addThreadsOption(*cmd, options->threads, "threads that trace the picture");
    cmd->footer(helpFooter("solidkit render chair.obj --overlay chair.hulls.obj -o chair.png --view front"));
    cmd->callback([options, &action] { action = [options] { return runRender(*options); }; });
}

}  // namespace solidkit::cli
