// Pictures of meshes, ray-traced with the core's triangle tree (RayTracer):
// no GPU, no window, the same pixels on any machine and thread count.
//
// The camera is orthographic: every ray of the picture runs the same way,
// so a length on the screen is a length of the model (one pixel is
// Frame::pixel_size mesh units everywhere), and a sphere of radius r covers
// π (r / pixel_size)² pixels up to its edge pixels. The view is given as an
// azimuth about the up axis and an elevation above it (View), and the
// picture is framed on the layers' referenced vertices: their extent on the
// screen, centred, fills it but for a margin on each side.
//
// Each ray sample is shaded flat (the triangle's own plane), lit by a key
// light above and to the left of the eye, a fill light to its right and a
// head light at the eye, over an ambient term: I = 0.32 + 0.38 max(0, n·key)
// + 0.12 max(0, n·fill) + 0.30 |n·eye|, n turned to face the eye. A back face
// (the inside of an open surface) is drawn at kBackFaceShade of that, so
// holes show.
//
// Layers: solid ones are opaque (the nearest hit of any solid layer is the
// surface); translucent ones are composited over it, every one of their hits
// in front of the surface, back to front, each at kTranslucentAlpha; an
// edges-only layer draws its edges and nothing else. Edges are a layer's
// crease edges (the two triangles' planes meet at more than kCreaseDegrees)
// and its boundary and non-manifold edges, drawn kEdgeWidthPixels wide on
// the screen: the edges of a hull's faces, not the diagonals that
// triangulate them. Solid layers draw theirs when Layer::edges is set.
//
// Samples: samples × samples rays per pixel on a regular grid, averaged
// (premultiplied by alpha, so a transparent background takes the coverage).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/base/math.h"
#include "core/mesh/mesh.h"

namespace solidkit::render {

// A colour, each channel in [0, 1] (sRGB values, as written to the picture).
struct Colour {
    float r = 0, g = 0, b = 0;
    friend bool operator==(Colour, Colour) = default;
};

inline constexpr double kCreaseDegrees = 1.0;
inline constexpr double kEdgeWidthPixels = 1.25;
inline constexpr float kTranslucentAlpha = 0.2f;
inline constexpr float kEdgeAlpha = 0.9f;
inline constexpr float kBackFaceShade = 0.55f;

enum class LayerStyle { Solid, Translucent, Edges };

struct Layer {
    const Mesh* mesh = nullptr;             // not owned; must outlive render()
    Colour colour{0.72f, 0.76f, 0.82f};     // every triangle's, unless triangle_colours is given
    std::vector<Colour> triangle_colours;   // empty, or one per triangle of *mesh
    LayerStyle style = LayerStyle::Solid;
    bool edges = false;                     // a solid layer's edges too (the others always draw theirs)
};

enum class Axis { X, Y, Z };

// Where the eye is: `azimuth` degrees about the up axis from the front (towards
// the right), `elevation` degrees above the horizon. The front of up = y is +z
// (the eye on +z, looking down -z, x to the right); of up = z it is -y (x to
// the right); of up = x it is +y (z to the right). At elevation ±90 the
// screen's up is away from the front (top view: the front at the bottom).
struct View {
    double azimuth = 45;
    double elevation = 35.264389682754654;  // atan(1/√2): the isometric view
    Axis up = Axis::Y;
};

struct RenderOptions {
    int width = 800, height = 600;  // pixels, each 1..kMaxSide
    int samples = 2;                // per pixel side, 1..kMaxSamples
    View view;
    std::array<float, 4> background{1, 1, 1, 1};  // RGBA in [0, 1]; alpha 0 is transparent
    double margin = 0.05;                         // of the picture's width and height, on each side, in [0, 0.45]
    int threads = 0;                              // 0: one per core; the pixels are the same for any count
    // Called on the calling thread with the rows done, after each of 16
    // rounds of rows (optional: without it the rows run in one round).
    std::function<void(size_t rows_done)> progress;
};
inline constexpr int kMaxSide = 8192;
inline constexpr int kMaxSamples = 8;

// The picture's camera: unit screen axes and the unit direction to the eye
// (right × up = toward_eye), the model point at the picture's centre, and
// the mesh units a pixel spans.
struct Frame {
    Vec3 right, up, toward_eye;
    Vec3 centre;
    double pixel_size = 0;
};

// Row-major RGBA, 8 bits a channel, straight (not premultiplied) alpha, the
// first row the top one.
struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
};

struct Rendered {
    Image image;
    Frame frame;
    size_t covered_pixels = 0;  // pixels at least one of whose samples met a layer's surface or edge
};

// The screen axes of `view` (no framing: centre and pixel_size 0).
Frame viewAxes(const View& view);

// The frame that fits the layers' referenced vertices into the picture.
// Precondition (asserted): the layers reference at least one vertex.
Frame frameFor(std::span<const Layer> layers, const RenderOptions& options);

// Per triangle, a bit for each of its edges (bit i: the edge from corner i to
// corner i + 1) that is drawn: crease, boundary or non-manifold. Corners at
// equal positions are one vertex.
std::vector<uint8_t> drawnEdges(const Mesh& mesh);

// Renders the layers. Throws Error{Usage} for sizes or samples out of range
// and for a layer whose triangle_colours does not have one per triangle, and
// Error{Geometry} when no layer has a triangle.
Rendered render(std::span<const Layer> layers, const RenderOptions& options);

// Distinct colours for parts: part i's is a hue stepped by the golden angle
// from the last one's, at one of three lightness steps, so neighbours in the
// order differ and no two of the first hundreds coincide.
Colour partColour(size_t i);

}  // namespace solidkit::render
