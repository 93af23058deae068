// The ray-traced pictures of render.h.
#include "render/render.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/mesh/edge_index.h"
#include "core/mesh/topology.h"
#include "core/query/raycast.h"

namespace solidkit::render {
namespace {

constexpr double kDegrees = std::numbers::pi / 180;

struct Basis {
    Vec3 up, front, right;  // the model's up axis, the front's direction and right = up × front
};

Basis basisOf(Axis up) {
    switch (up) {
        case Axis::X: return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        case Axis::Y: return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
        case Axis::Z: break;
    }
    return {{0, 0, 1}, {0, -1, 0}, {1, 0, 0}};
}

// The referenced vertices of every layer, each once per layer.
template <class Visit>
void forEachReferenced(std::span<const Layer> layers, Visit&& visit) {
    for (const Layer& layer : layers) {
        std::vector<char> seen(layer.mesh->positions.size(), 0);
        for (const Triangle& t : layer.mesh->triangles)
            for (uint32_t v : t)
                if (!seen[v]) seen[v] = 1, visit(layer.mesh->positions[v]);
    }
}

// Distance from q to the segment [a, b], in the plane.
double segmentDistance(double qx, double qy, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double s = len2 > 0 ? ((qx - ax) * dx + (qy - ay) * dy) / len2 : 0;
    s = std::clamp(s, 0.0, 1.0);
    const double ex = qx - (ax + s * dx), ey = qy - (ay + s * dy);
    return std::sqrt(ex * ex + ey * ey);
}

struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;  // premultiplied by a
};

// `c` at opacity `alpha` over `under` (both premultiplied).
Rgba over(Colour c, float alpha, Rgba under) {
    const float keep = 1 - alpha;
    return {c.r * alpha + under.r * keep, c.g * alpha + under.g * keep, c.b * alpha + under.b * keep,
            alpha + under.a * keep};
}

Colour scaledColour(Colour c, float s) { return {std::min(1.f, c.r * s), std::min(1.f, c.g * s), std::min(1.f, c.b * s)}; }

// A layer as the renderer walks it: its tree and its drawn edges.
struct Prepared {
    const Layer* layer = nullptr;
    std::unique_ptr<RayTracer> tracer;
    std::vector<uint8_t> edges;  // drawnEdges, when the layer draws them
};

class Scene {
public:
    Scene(std::span<const Layer> layers, const RenderOptions& options)
        : options_(options), frame_(frameFor(layers, options)) {
        const Vec3 r = frame_.right, u = frame_.up, e = frame_.toward_eye;
        key_ = normalized(r * -0.45 + u * 0.65 + e * 0.6);
        fill_ = normalized(r * 0.6 + u * 0.1 + e * 0.5);
        double front = -std::numeric_limits<double>::infinity();
        forEachReferenced(layers, [&](Vec3 p) { front = std::max(front, dot(p - frame_.centre, e)); });
        // The rays start in front of every vertex, by a few pixels.
        front_ = front + 4 * frame_.pixel_size;
        for (const Layer& layer : layers) {
            if (layer.mesh->triangles.empty()) continue;
            Prepared p;
            p.layer = &layer;
            p.tracer = std::make_unique<RayTracer>(layer.mesh->positions, layer.mesh->triangles);
            if (layer.edges || layer.style != LayerStyle::Solid) p.edges = drawnEdges(*layer.mesh);
            (layer.style == LayerStyle::Solid ? solid_ : overlays_).push_back(std::move(p));
        }
        half_edge_ = 0.5 * kEdgeWidthPixels * frame_.pixel_size;
    }

    const Frame& frame() const { return frame_; }

    // The premultiplied colour of the sample at picture coordinates (sx, sy)
    // (pixels, from the top left corner), and whether it met anything.
    Rgba sample(double sx, double sy, bool& met) const {
        const double x = (sx - 0.5 * options_.width) * frame_.pixel_size;
        const double y = (0.5 * options_.height - sy) * frame_.pixel_size;
        Ray ray;
        ray.origin = frame_.centre + frame_.right * x + frame_.up * y + frame_.toward_eye * front_;
        ray.direction = -frame_.toward_eye;
        const auto& bg = options_.background;
        Rgba out{bg[0] * bg[3], bg[1] * bg[3], bg[2] * bg[3], bg[3]};
        // The surface: the nearest hit of the solid layers (on equal t, the first layer's).
        std::optional<RayHit> best;
        const Prepared* best_layer = nullptr;
        for (const Prepared& p : solid_) {
            std::optional<RayHit> hit = p.tracer->closest(ray);
            if (hit && (!best || hit->t < best->t)) best = hit, best_layer = &p;
        }
        if (best) {
            met = true;
            const Colour c = surfaceColour(*best_layer, *best);
            out = {c.r, c.g, c.b, 1};
            if (best_layer->layer->edges && nearEdge(*best_layer, *best, x, y))
                out = over(scaledColour(colourOf(*best_layer, best->triangle), 0.3f), kEdgeAlpha, out);
        }
        if (overlays_.empty()) return out;
        // Every overlay hit in front of the surface, composited back to front.
        if (best) ray.t_max = best->t;
        struct Hit {
            RayHit hit;
            const Prepared* layer;
        };
        std::vector<Hit> hits;
        for (const Prepared& p : overlays_)
            for (const RayHit& h : p.tracer->all(ray)) hits.push_back({h, &p});
        std::stable_sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.hit.t > b.hit.t; });
        for (const Hit& h : hits) {
            const LayerStyle style = h.layer->layer->style;
            if (style == LayerStyle::Translucent) {
                out = over(surfaceColour(*h.layer, h.hit), kTranslucentAlpha, out);
                met = true;
            }
            if (nearEdge(*h.layer, h.hit, x, y)) {
                const float alpha = h.hit.front ? kEdgeAlpha : 0.5f * kEdgeAlpha;
                out = over(scaledColour(colourOf(*h.layer, h.hit.triangle), 0.55f), alpha, out);
                met = true;
            }
        }
        return out;
    }

private:
    static Colour colourOf(const Prepared& p, uint32_t triangle) {
        return p.layer->triangle_colours.empty() ? p.layer->colour : p.layer->triangle_colours[triangle];
    }

    Colour surfaceColour(const Prepared& p, const RayHit& hit) const {
        const Vec3 n = hit.front ? hit.normal : -hit.normal;  // towards the eye
        const double facing = std::fabs(dot(hit.normal, frame_.toward_eye));
        float shade = static_cast<float>(0.32 + 0.38 * std::max(0.0, dot(n, key_)) + 0.12 * std::max(0.0, dot(n, fill_)) +
                                         0.30 * facing);
        if (!hit.front) shade *= kBackFaceShade;
        return scaledColour(colourOf(p, hit.triangle), shade);
    }

    // Whether the hit is within half an edge width, on the screen, of one
    // of its triangle's drawn edges. (x, y): the sample on the screen.
    bool nearEdge(const Prepared& p, const RayHit& hit, double x, double y) const {
        const uint8_t bits = p.edges.empty() ? 0 : p.edges[hit.triangle];
        if (bits == 0) return false;
        const Mesh& m = *p.layer->mesh;
        const Triangle& t = m.triangles[hit.triangle];
        double sx[3], sy[3];
        for (int i = 0; i < 3; ++i) {
            const Vec3 q = m.positions[t[i]] - frame_.centre;
            sx[i] = dot(q, frame_.right);
            sy[i] = dot(q, frame_.up);
        }
        for (int i = 0; i < 3; ++i) {
            if (!(bits & (1u << i))) continue;
            const int j = (i + 1) % 3;
            if (segmentDistance(x, y, sx[i], sy[i], sx[j], sy[j]) <= half_edge_) return true;
        }
        return false;
    }

    const RenderOptions& options_;
    Frame frame_;
    Vec3 key_, fill_;
    double front_ = 0, half_edge_ = 0;
    std::vector<Prepared> solid_, overlays_;
};

uint8_t toByte(float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); }

}  // namespace

Frame viewAxes(const View& view) {
    const Basis b = basisOf(view.up);
    const double az = view.azimuth * kDegrees, el = view.elevation * kDegrees;
    Frame f;
    f.toward_eye = normalized((b.front * std::cos(az) + b.right * std::sin(az)) * std::cos(el) + b.up * std::sin(el));
    const Vec3 side = cross(b.up, f.toward_eye);
    // Looking straight down or up, the up axis gives no side: the right is
    // where the azimuth turns the model's right.
    f.right = length(side) > 1e-9 ? normalized(side) : normalized(b.right * std::cos(az) - b.front * std::sin(az));
    f.up = cross(f.toward_eye, f.right);
    return f;
}

Frame frameFor(std::span<const Layer> layers, const RenderOptions& options) {
    Frame f = viewAxes(options.view);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double largest = 0;
    forEachReferenced(layers, [&](Vec3 p) {
        const double c[3] = {dot(p, f.right), dot(p, f.up), dot(p, f.toward_eye)};
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], c[i]), hi[i] = std::max(hi[i], c[i]);
        largest = std::max({largest, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    });
    assert(lo[0] <= hi[0]);
    f.centre = f.right * (0.5 * (lo[0] + hi[0])) + f.up * (0.5 * (lo[1] + hi[1])) + f.toward_eye * (0.5 * (lo[2] + hi[2]));
    const double fill = 1 - 2 * options.margin;
    f.pixel_size = std::max((hi[0] - lo[0]) / (fill * options.width), (hi[1] - lo[1]) / (fill * options.height));
    // Everything on one point of the screen (a needle seen end-on): a picture
    // as wide as the model is far from the origin, or one unit.
    if (!(f.pixel_size > 0)) f.pixel_size = std::max(largest, 1.0) / options.width;
    return f;
}

std::vector<uint8_t> drawnEdges(const Mesh& mesh) {
    const Weld weld = weldPositions(mesh.positions, 0.0);
    const EdgeIndex index(mesh.triangles, weld.representative);
    std::vector<uint8_t> bits(mesh.triangles.size(), 0);
    auto normalOf = [&](uint32_t t) {
        const Triangle& tri = mesh.triangles[t];
        const Vec3 a = mesh.positions[tri[0]];
        return normalized(cross(mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a));
    };
    auto mark = [&](const EdgeUse& use) {
        const int lo = std::min(use.lo_corner, use.hi_corner), hi = std::max(use.lo_corner, use.hi_corner);
        const int edge = (lo == 0 && hi == 2) ? 2 : lo;  // corners (0,1): edge 0, (1,2): 1, (2,0): 2
        bits[use.triangle] |= static_cast<uint8_t>(1u << edge);
    };
    const double crease = std::cos(kCreaseDegrees * kDegrees);
    for (size_t e = 0; e < index.edges().size(); ++e) {
        const std::span<const EdgeUse> uses = index.uses(e);
        bool drawn = true;
        if (uses.size() == 2 && uses[0].triangle != uses[1].triangle) {
            // Neighbours wound the same way run the edge in opposite
            // directions; wound against each other, one normal is turned.
            const double sign = uses[0].forward != uses[1].forward ? 1.0 : -1.0;
            drawn = !(sign * dot(normalOf(uses[0].triangle), normalOf(uses[1].triangle)) >= crease);
        }
        if (drawn)
            for (const EdgeUse& use : uses) mark(use);
    }
    return bits;
}

Colour partColour(size_t i) {
    constexpr double kGolden = 0.6180339887498949;
    const double h = std::fmod(0.58 + static_cast<double>(i) * kGolden, 1.0) * 6;
    static constexpr double kSaturation[3] = {0.55, 0.70, 0.42}, kValue[3] = {0.92, 0.78, 0.98};
    const double s = kSaturation[i % 3], v = kValue[i % 3];
    const int sector = static_cast<int>(h) % 6;
    const double f = h - std::floor(h);
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = v, g = t, b = p;
    switch (sector) {
        case 0: r = v, g = t, b = p; break;
        case 1: r = q, g = v, b = p; break;
        case 2: r = p, g = v, b = t; break;
        case 3: r = p, g = q, b = v; break;
        case 4: r = t, g = p, b = v; break;
        default: r = v, g = p, b = q; break;
    }
    return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
}

Rendered render(std::span<const Layer> layers, const RenderOptions& options) {
    if (options.width < 1 || options.width > kMaxSide || options.height < 1 || options.height > kMaxSide)
        throw Error(Errc::Usage, "picture size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                                     ": a side beyond 1 to " + std::to_string(kMaxSide) + " pixels; give one within it");
    if (options.samples < 1 || options.samples > kMaxSamples)
        throw Error(Errc::Usage, "samples " + std::to_string(options.samples) + ": beyond 1 to " + std::to_string(kMaxSamples) +
                                     " a pixel side; give a count within it");
    if (!(options.margin >= 0 && options.margin <= 0.45))
        throw Error(Errc::Usage, "margin " + std::to_string(options.margin) + ": beyond 0 to 0.45; give one within it");
    bool any = false;
    for (const Layer& layer : layers) {
        if (!layer.triangle_colours.empty() && layer.triangle_colours.size() != layer.mesh->triangles.size())
            throw Error(Errc::Usage, "layer colours: " + std::to_string(layer.triangle_colours.size()) + " for " +
                                         std::to_string(layer.mesh->triangles.size()) + " triangles; give one per triangle");
        any = any || !layer.mesh->triangles.empty();
    }
    if (!any) throw Error(Errc::Geometry, "render: no layer has a triangle; give a surface to draw");

    const Scene scene(layers, options);
    Rendered out;
    out.frame = scene.frame();
    Image& image = out.image;
    image.width = options.width;
    image.height = options.height;
    image.rgba.assign(static_cast<size_t>(options.width) * options.height * 4, 0);
    std::vector<size_t> covered(static_cast<size_t>(options.height), 0);
    const int n = options.samples;
    const float weight = 1.f / static_cast<float>(n * n);
    const auto& bg = options.background;
    parallelRounds(static_cast<size_t>(options.height), 4, options.threads, [&](size_t begin, size_t end) {
        for (size_t row = begin; row < end; ++row) {
            uint8_t* px = image.rgba.data() + row * static_cast<size_t>(options.width) * 4;
            for (int col = 0; col < options.width; ++col, px += 4) {
                Rgba sum;
                bool met = false;
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        const Rgba s = scene.sample(col + (i + 0.5) / n, static_cast<double>(row) + (j + 0.5) / n, met);
                        sum.r += s.r, sum.g += s.g, sum.b += s.b, sum.a += s.a;
                    }
                const float a = sum.a * weight;
                if (met) ++covered[row];
                if (a > 0) {
                    px[0] = toByte(sum.r * weight / a), px[1] = toByte(sum.g * weight / a), px[2] = toByte(sum.b * weight / a);
                } else {
                    px[0] = toByte(bg[0]), px[1] = toByte(bg[1]), px[2] = toByte(bg[2]);
                }
                px[3] = toByte(a);
            }
        }
    }, options.progress);
    for (size_t c : covered) out.covered_pixels += c;
    return out;
}

}  // namespace solidkit::render
