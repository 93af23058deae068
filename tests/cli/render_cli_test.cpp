// `solidkit render` end to end, on the PNG the user receives (decoded here by
// stb_image, not by the code that wrote it): its size, a sphere's silhouette
// against π r² in pixels, the report's covered pixels against the decoded
// ones, identical bytes on reruns and on any thread count, the picture on
// stdout, parts and overlays, and bad input with the usual exit codes.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

struct Png {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
    const uint8_t* at(int x, int y) const { return &rgba[(static_cast<size_t>(y) * width + x) * 4]; }
    size_t nonWhite() const {
        size_t n = 0;
        for (size_t i = 0; i < rgba.size(); i += 4)
            n += !(rgba[i] == 255 && rgba[i + 1] == 255 && rgba[i + 2] == 255 && rgba[i + 3] == 255);
        return n;
    }
};

// The PNG in `bytes`, or width 0 when it is not one.
Png decodePng(const std::string& bytes) {
    Png p;
    int channels = 0;
    stbi_uc* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), static_cast<int>(bytes.size()),
                                          &p.width, &p.height, &channels, 4);
    if (!data) return Png{};
    p.rgba.assign(data, data + static_cast<size_t>(p.width) * p.height * 4);
    stbi_image_free(data);
    return p;
}

// A UV sphere of radius r about the origin as OBJ, its axis along z (seen
// from the front, its outline is its equator, a `slices`-gon).
std::string sphereObj(double r, int slices, int stacks) {
    std::string s = "v 0 0 " + std::to_string(r) + "\n";
    char line[128];
    for (int i = 1; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const double th = std::numbers::pi * i / stacks, ph = 2 * std::numbers::pi * j / slices;
            std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", r * std::sin(th) * std::cos(ph),
                          r * std::sin(th) * std::sin(ph), r * std::cos(th));
            s += line;
        }
    s += "v 0 0 " + std::to_string(-r) + "\n";
    auto ring = [&](int i, int j) { return 2 + (i - 1) * slices + (j % slices); };
    auto face = [&](int a, int b, int c) { s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n"; };
    for (int j = 0; j < slices; ++j) face(1, ring(1, j), ring(1, j + 1));
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) face(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)), face(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    const int south = (stacks - 1) * slices + 2;
    for (int j = 0; j < slices; ++j) face(south, ring(stacks - 1, j + 1), ring(stacks - 1, j));
    return s;
}

class Render : public Cli {
protected:
    std::string p(const std::string& name) const { return quote((dir_ / name).string()); }
    Png picture(const std::string& name) const { return decodePng(slurp(dir_ / name)); }
};

// Seen along its axis the sphere is a 256-gon a ten-thousandth smaller than
// its circle; the picture frames it with 5 % margins, so its radius is
// 0.9 × 400 / 2 = 180 pixels, and with one ray a pixel it covers π 180²
// pixels up to the 2π 180 its edge crosses.
TEST_F(Render, SphereSilhouetteIsPiRSquared) {
    file("sphere.obj", sphereObj(1.5, 256, 128));
    const Result r = run("render " + p("sphere.obj") + " --view front --size 400x400 --samples 1 -o " + p("s.png"));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    const Png png = picture("s.png");
    ASSERT_EQ(png.width, 400);
    ASSERT_EQ(png.height, 400);
    const double radius = 180, area = std::numbers::pi * radius * radius;
    EXPECT_NEAR(j["pixel_size"].get<double>(), 1.5 / radius, 1e-14);
    const auto covered = static_cast<double>(png.nonWhite());
    EXPECT_NEAR(covered, area, 2 * std::numbers::pi * radius);
    EXPECT_EQ(j["covered_pixels"].get<size_t>(), png.nonWhite());
    EXPECT_EQ(j["output"]["bytes"].get<size_t>(), slurp(dir_ / "s.png").size());
}

TEST_F(Render, SizeViewsAndReruns) {
    const std::string spot = quote(data("spot.obj"));
    const Result a = run("render " + spot + " --size 320x200 --threads 1 -o " + p("a.png"));
    ASSERT_EQ(a.status, 0) << a.err;
    const Png png = picture("a.png");
    EXPECT_EQ(png.width, 320);
    EXPECT_EQ(png.height, 200);
    EXPECT_GT(png.nonWhite(), 3000u);
    const nlohmann::json j = a.json();
    EXPECT_EQ(j["solidkit"]["command"], "render");
    EXPECT_EQ(j["width"], 320);
    EXPECT_EQ(j["view"]["name"], "iso");
    // The same bytes on a rerun, on two threads, and on stdout.
    ASSERT_EQ(run("render " + spot + " --size 320x200 --threads 2 -o " + p("b.png")).status, 0);
    EXPECT_EQ(slurp(dir_ / "a.png"), slurp(dir_ / "b.png"));
    const Result out = run("render " + spot + " --size 320x200 -o -");
    ASSERT_EQ(out.status, 0) << out.err;
    EXPECT_EQ(out.out, slurp(dir_ / "a.png"));  // the picture alone, no report
    // Every named view, and one by its angles, draws the cow somewhere else.
    std::vector<std::string> seen{slurp(dir_ / "a.png")};
    for (const std::string view : {"front", "back", "side", "left", "top", "bottom", "30,-20"}) {
        const Result v = run("render " + spot + " --size 160x100 --view " + view + " -o " + p("v.png"));
        ASSERT_EQ(v.status, 0) << view << "\n" << v.err;
        const std::string bytes = slurp(dir_ / "v.png");
        for (const std::string& other : seen) EXPECT_NE(bytes, other) << view;
        seen.push_back(bytes);
    }
}

// Two boxes as two OBJ objects: with --parts each has its own colour; a
// translucent overlay over them changes the pixels it covers.
TEST_F(Render, PartsAndOverlays) {
    file("two.obj", boxObj(0, 1, 1, "left") + boxObj(2, 3, 9, "right"));
    ASSERT_EQ(run("render " + p("two.obj") + " --view front --size 300x100 --samples 1 -o " + p("one.png")).status, 0);
    const Result parts = run("render " + p("two.obj") + " --view front --size 300x100 --samples 1 --parts -o " + p("parts.png"));
    ASSERT_EQ(parts.status, 0) << parts.err;
    EXPECT_EQ(parts.json()["colours"], 2);
    const Png one = picture("one.png"), two = picture("parts.png");
    auto same = [](const uint8_t* a, const uint8_t* b) { return std::equal(a, a + 4, b); };
    EXPECT_TRUE(same(one.at(60, 50), one.at(240, 50)));   // one colour for both
    EXPECT_FALSE(same(two.at(60, 50), two.at(240, 50)));  // a colour each
    const double lo[3] = {-0.5, -0.2, -0.2}, hi[3] = {3.5, 1.2, 1.2};
    file("over.obj", boxLines(lo, hi));
    const Result over = run("render " + p("two.obj") + " --overlay " + p("over.obj") +
                            " --view front --size 300x100 --samples 1 -o " + p("over.png"));
    ASSERT_EQ(over.status, 0) << over.err;
    EXPECT_EQ(over.json()["overlays"].size(), 1u);
    const Png o = picture("over.png");
    EXPECT_GT(o.nonWhite(), one.nonWhite());  // the overlay is wider than the boxes
    const Result edges = run("render " + p("two.obj") + " --overlay " + p("over.obj") +
                             " --overlay-style edges --edges --view front --size 300x100 -o " + p("edges.png"));
    ASSERT_EQ(edges.status, 0) << edges.err;
}

TEST_F(Render, BadInputHasTheUsualExitCodes) {
    const std::string cube = quote(data("cube.obj"));
    // A missing input: 3, naming it.
    Result r = run("render " + p("missing.obj") + " -o " + p("x.png"));
    EXPECT_EQ(r.status, 3);
    EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
    // An unwritable output (its folder is missing): 5, nothing written.
    r = run("render " + cube + " -o " + p("no/such/folder/x.png"));
    EXPECT_EQ(r.status, 5) << r.err;
    // Usage: not a .png, a bad size, view, samples or background; two stdin inputs.
    for (const std::string& args : {"-o " + p("x.jpg"), "--size 0x10 -o " + p("x.png"), "--size 10 -o " + p("x.png"),
                                    "--size 10x20x -o " + p("x.png"), "--view sideways -o " + p("x.png"),
                                    "--view 10,100 -o " + p("x.png"), "--samples 0 -o " + p("x.png"),
                                    "--background pink -o " + p("x.png"), "--up w -o " + p("x.png")}) {
        r = run("render " + cube + " " + args);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    }
    r = run("render - --overlay - --format obj -o " + p("x.png"), data("cube.obj"));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
    // Points alone: nothing to draw, 4.
    file("points.xyz", "0 0 0\n1 0 0\n0 1 0\n");
    r = run("render " + p("points.xyz") + " -o " + p("x.png"));
    EXPECT_EQ(r.status, 4) << r.err;
    EXPECT_NE(r.err.find("points.xyz"), std::string::npos) << r.err;
    // A picture named after an input through a link is refused: 2, the input kept.
    fs::copy_file(data("cube.obj"), dir_ / "m.obj");
    fs::create_symlink(dir_ / "m.obj", dir_ / "link.png");
    const std::string before = slurp(dir_ / "m.obj");
    r = run("render " + p("m.obj") + " -o " + p("link.png"));
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(slurp(dir_ / "m.obj"), before);
    // The input from stdin.
    r = run("render - --format obj -o " + p("stdin.png"), data("cube.obj"));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_GT(picture("stdin.png").width, 0);
}

}  // namespace
