// The ray-traced pictures (src/render/render.h) against what an orthographic
// picture must show: a sphere's silhouette covers π r² pixels up to its edge
// pixels, the framing fills the picture but for the margin, the view axes
// are the named ones, parts and overlays change the pixels they cover and no
// others, and the pixels do not depend on the thread count.
#include "render/render.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/base/error.h"
#include "support/shapes.h"

namespace solidkit::render {
namespace {

constexpr double kPi = std::numbers::pi;

Layer solid(const Mesh& m) {
    Layer l;
    l.mesh = &m;
    return l;
}

RenderOptions front(int w, int h, int samples = 1) {
    RenderOptions o;
    o.width = w, o.height = h, o.samples = samples;
    o.view = {0, 0, Axis::Y};  // the eye on +z, x to the right, y up
    return o;
}

const uint8_t* pixel(const Image& im, int x, int y) { return &im.rgba[(static_cast<size_t>(y) * im.width + x) * 4]; }

bool isBackground(const uint8_t* p) { return p[0] == 255 && p[1] == 255 && p[2] == 255 && p[3] == 255; }

size_t nonBackground(const Image& im) {
    size_t n = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) n += !isBackground(pixel(im, x, y));
    return n;
}

void expectUnit(Vec3 v, Vec3 expected) {
    EXPECT_NEAR(v.x, expected.x, 1e-12);
    EXPECT_NEAR(v.y, expected.y, 1e-12);
    EXPECT_NEAR(v.z, expected.z, 1e-12);
}

TEST(Render, NamedViewsHaveTheirAxes) {
    // Up y: the front is +z; from the right (azimuth 90) the eye is on +x; the
    // top view has the front at the bottom of the picture.
    Frame f = viewAxes({0, 0, Axis::Y});
    expectUnit(f.toward_eye, {0, 0, 1});
    expectUnit(f.right, {1, 0, 0});
    expectUnit(f.up, {0, 1, 0});
    f = viewAxes({90, 0, Axis::Y});
    expectUnit(f.toward_eye, {1, 0, 0});
    expectUnit(f.right, {0, 0, -1});
    expectUnit(f.up, {0, 1, 0});
    f = viewAxes({0, 90, Axis::Y});
    expectUnit(f.toward_eye, {0, 1, 0});
    expectUnit(f.right, {1, 0, 0});
    expectUnit(f.up, {0, 0, -1});
    // Up z: the front is -y, x to the right.
    f = viewAxes({0, 0, Axis::Z});
    expectUnit(f.toward_eye, {0, -1, 0});
    expectUnit(f.right, {1, 0, 0});
    expectUnit(f.up, {0, 0, 1});
    // The isometric default: the eye on the diagonal (1, 1, 1).
    f = viewAxes(View{});
    const double s = 1 / std::sqrt(3.0);
    expectUnit(f.toward_eye, {s, s, s});
    // Any view: orthonormal and right-handed (right × up = toward the eye).
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> az(-360, 360), el(-90, 90);
    for (int i = 0; i < 200; ++i)
        for (Axis up : {Axis::X, Axis::Y, Axis::Z}) {
            const Frame g = viewAxes({az(rng), i == 0 ? 90.0 : i == 1 ? -90.0 : el(rng), up});
            EXPECT_NEAR(length(g.right), 1, 1e-12);
            EXPECT_NEAR(length(g.up), 1, 1e-12);
            EXPECT_NEAR(dot(g.right, g.up), 0, 1e-12);
            const Vec3 c = cross(g.right, g.up);
            EXPECT_NEAR(length(c - g.toward_eye), 0, 1e-12);
        }
}

// Seen along its axis, a UV sphere of 256 slices is a 256-gon a ten-thousandth
// smaller in area than its circle: the covered pixels (one ray each, at the
// pixel's centre) are π R² up to the pixels its edge crosses, 2π R of them,
// where R = 0.9 × 400 / 2 pixels: the framing leaves a margin of 5 % a side.
TEST(Render, SphereCoversPiRSquaredPixels) {
    const Mesh sphere = shapes::uvSphere(1.5, 256, 128);
    const Layer layers[] = {solid(sphere)};
    const Rendered r = render(layers, front(400, 400));
    const double radius = 0.9 * 400 / 2;
    EXPECT_NEAR(r.frame.pixel_size, 1.5 / radius, 1e-14);
    const double area = kPi * radius * radius;
    EXPECT_NEAR(static_cast<double>(r.covered_pixels), area, 2 * kPi * radius);
    EXPECT_EQ(nonBackground(r.image), r.covered_pixels);
    // Tighter, as the edge pixels split about evenly: within a tenth of them.
    EXPECT_NEAR(static_cast<double>(r.covered_pixels), area, 0.2 * kPi * radius);
    // Its centre is in the middle of the picture: the covered pixels of each
    // half, left and right, are within one column's count of each other.
    size_t left = 0, right = 0;
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < 400; ++x) (x < 200 ? left : right) += !isBackground(pixel(r.image, x, y));
    EXPECT_LE(std::abs(static_cast<long>(left) - static_cast<long>(right)), 2 * static_cast<long>(radius));
}

// A box twice as wide as it is high fills the width of a square picture,
// centred: its covered rows are half of its covered columns.
TEST(Render, FramingFillsThePictureButTheMargin) {
    const Mesh box = shapes::box({-3, 10, 0}, {1, 12, 1});
    const Layer layers[] = {solid(box)};
    const Rendered r = render(layers, front(200, 200));
    int x0 = 200, x1 = -1, y0 = 200, y1 = -1;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x)
            if (!isBackground(pixel(r.image, x, y))) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    EXPECT_EQ(x0, 10);  // 5 % of 200
    EXPECT_EQ(x1, 189);
    EXPECT_EQ(y1 - y0 + 1, 90);  // half of 180
    EXPECT_EQ(y0, 55);
    EXPECT_NEAR(r.frame.pixel_size, 4.0 / 180, 1e-14);
}

TEST(Render, PixelsDoNotDependOnTheThreadCount) {
    Mesh sphere = shapes::uvSphere(1, 48, 24);
    const Mesh box = shapes::box({-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2});
    Layer overlay = solid(box);
    overlay.style = LayerStyle::Translucent;
    const Layer layers[] = {solid(sphere), overlay};
    RenderOptions o;
    o.width = 160, o.height = 120, o.samples = 3;
    o.threads = 1;
    const Rendered one = render(layers, o);
    o.threads = 2;
    const Rendered two = render(layers, o);
    EXPECT_EQ(one.image.rgba, two.image.rgba);
    EXPECT_EQ(one.covered_pixels, two.covered_pixels);
    o.threads = 0;
    EXPECT_EQ(render(layers, o).image.rgba, one.image.rgba);
    // In rounds, for a progress display: the same pixels, the rows counted up to all of them.
    std::vector<size_t> done;
    o.progress = [&done](size_t rows) { done.push_back(rows); };
    EXPECT_EQ(render(layers, o).image.rgba, one.image.rgba);
    ASSERT_GE(done.size(), 8u);
    EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
    EXPECT_EQ(done.back(), 120u);
}

// Crease edges: a cube's faces meet at 90 degrees, each face's diagonal is
// flat. An open square: its four boundary edges, not its diagonal.
TEST(Render, DrawnEdgesAreCreasesAndBoundaries) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<uint8_t> bits = drawnEdges(cube);
    ASSERT_EQ(bits.size(), 12u);
    for (uint8_t b : bits) EXPECT_EQ(std::popcount(static_cast<unsigned>(b)), 2) << int(b);
    Mesh square;
    square.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    square.triangles = {{0, 1, 2}, {0, 2, 3}};
    const std::vector<uint8_t> s = drawnEdges(square);
    EXPECT_EQ(s[0], 0b011);  // 0-1 and 1-2; 2-0 is the diagonal
    EXPECT_EQ(s[1], 0b110);  // 2-3 and 3-0; 0-2 is the diagonal
    // The same square with its second triangle wound the other way: still one plane.
    square.triangles[1] = {0, 3, 2};
    EXPECT_EQ(drawnEdges(square)[0], 0b011);
    // Folded by 2 degrees along the diagonal: a crease.
    square.triangles[1] = {0, 2, 3};
    square.positions[3].z = std::sin(2 * kPi / 180);
    EXPECT_EQ(drawnEdges(square)[0], 0b111);
}

// Two boxes as two parts, side by side: each covered pixel has its part's
// colour (shaded), and the two differ.
TEST(Render, PartsTakeTheirColours) {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    const Mesh second = shapes::box({2, 0, 0}, {3, 1, 1});
    append(m, second);
    Layer layer = solid(m);
    for (size_t t = 0; t < m.triangles.size(); ++t) layer.triangle_colours.push_back(t < 12 ? Colour{1, 0, 0} : Colour{0, 0, 1});
    const Layer layers[] = {layer};
    const Rendered r = render(layers, front(300, 100));
    const uint8_t* a = pixel(r.image, 60, 50);
    const uint8_t* b = pixel(r.image, 240, 50);
    EXPECT_GT(a[0], 100);
    EXPECT_EQ(a[1], 0);
    EXPECT_EQ(a[2], 0);
    EXPECT_EQ(b[0], 0);
    EXPECT_EQ(b[1], 0);
    EXPECT_GT(b[2], 100);
    EXPECT_TRUE(isBackground(pixel(r.image, 150, 50)));  // the gap between them
    layer.triangle_colours.pop_back();
    const Layer bad[] = {layer};
    EXPECT_THROW(render(bad, front(30, 10)), Error);
}

// A translucent box over a sphere tints every pixel it covers and no other;
// drawn as edges only, it leaves the sphere's pixels as they are but on its
// edges.
TEST(Render, OverlaysCoverOnlyTheirPixels) {
    const Mesh sphere = shapes::uvSphere(1, 48, 24);
    const Mesh box = shapes::box({-0.5, -0.5, -2}, {0.5, 0.5, 2});
    RenderOptions o = front(200, 200);
    const Layer alone[] = {solid(sphere)};
    const Rendered base = render(alone, o);
    Layer overlay = solid(box);
    overlay.colour = {0, 1, 0};
    overlay.style = LayerStyle::Translucent;
    const Layer translucent[] = {solid(sphere), overlay};
    const Rendered t = render(translucent, o);
    overlay.style = LayerStyle::Edges;
    const Layer edges[] = {solid(sphere), overlay};
    const Rendered e = render(edges, o);
    // The box spans x, y in [-0.5, 0.5]: pixels 55 to 144 around the centre 100.
    const double ps = base.frame.pixel_size;
    size_t tinted = 0, edge_pixels = 0;
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x) {
            const double mx = (x + 0.5 - 100) * ps, my = (100 - y - 0.5) * ps;
            const bool inside = std::fabs(mx) < 0.5 - ps && std::fabs(my) < 0.5 - ps;
            const bool outside = std::fabs(mx) > 0.5 + ps || std::fabs(my) > 0.5 + ps;
            const uint8_t *b = pixel(base.image, x, y), *p = pixel(t.image, x, y), *q = pixel(e.image, x, y);
            const bool same_t = std::equal(b, b + 4, p), same_e = std::equal(b, b + 4, q);
            if (outside) {
                EXPECT_TRUE(same_t && same_e) << x << ", " << y;
            }
            if (inside) {
                EXPECT_FALSE(same_t) << x << ", " << y;
                EXPECT_GT(p[1], b[1]) << x << ", " << y;  // greener
                EXPECT_TRUE(same_e) << x << ", " << y;   // the box's only edges there are its outline
                ++tinted;
            }
            edge_pixels += !same_e;
        }
    EXPECT_GT(tinted, 7000u);
    // The outline, four sides of 90 pixels, about 1.25 pixels wide.
    EXPECT_GT(edge_pixels, 300u);
    EXPECT_LT(edge_pixels, 700u);
}

TEST(Render, TransparentBackgroundKeepsTheCoverage) {
    const Mesh box = shapes::box({0, 0, 0}, {1, 1, 1});
    const Layer layers[] = {solid(box)};
    RenderOptions o = front(50, 50, 2);
    o.background = {1, 1, 1, 0};
    const Rendered r = render(layers, o);
    EXPECT_EQ(pixel(r.image, 0, 0)[3], 0);
    EXPECT_EQ(pixel(r.image, 25, 25)[3], 255);
}

TEST(Render, RefusesWhatItCannotDraw) {
    const Mesh box = shapes::box({0, 0, 0}, {1, 1, 1});
    const Layer layers[] = {solid(box)};
    for (const auto& [w, h, s] : {std::array{0, 10, 1}, std::array{10, kMaxSide + 1, 1}, std::array{10, 10, 0},
                                  std::array{10, 10, kMaxSamples + 1}}) {
        try {
            render(layers, front(w, h, s));
            ADD_FAILURE() << w << "x" << h << " samples " << s;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), Errc::Usage);
        }
    }
    const Mesh empty;
    const Layer nothing[] = {solid(empty)};
    try {
        render(nothing, front(10, 10));
        ADD_FAILURE() << "a mesh with no triangles was drawn";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Geometry);
    }
}

TEST(Render, PartColoursAreDistinct) {
    for (size_t i = 0; i < 300; ++i)
        for (size_t j = 0; j < i; ++j) {
            const Colour a = partColour(i), b = partColour(j);
            const float d = std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b);
            EXPECT_GT(d, 0.004f) << i << " and " << j;
        }
    for (size_t i = 1; i < 300; ++i) {
        const Colour a = partColour(i), b = partColour(i - 1);
        EXPECT_GT(std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b), 0.3f) << i;
    }
}

}  // namespace
}  // namespace solidkit::render
