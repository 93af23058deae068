// The solidkit binary end to end: the command-line contract every command
// inherits (exit codes, JSON header, error form, determinism, atomic output).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <iterator>
#include <sstream>

#include "cli_fixture.h"

namespace {

TEST_F(Cli, VersionAndHelp) {
    const Result v = run("--version");
    EXPECT_EQ(v.status, 0);
    EXPECT_NE(v.out.find("solidkit"), std::string::npos);
    for (const char* command : {"info", "convert", "massprops", "hull"}) {
        const Result h = run(std::string(command) + " --help");
        EXPECT_EQ(h.status, 0) << command;
        EXPECT_NE(h.out.find("Example:"), std::string::npos) << command;
        EXPECT_NE(h.out.find("Exit codes: 0 ok"), std::string::npos) << command;
    }
}

TEST_F(Cli, UsageErrorsExitTwo) {
    EXPECT_EQ(run("").status, 2);
    EXPECT_EQ(run("frobnicate").status, 2);
    const Result r = run("info " + quote(data("cube.obj")) + " --no-such-option");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("solidkit: error: ", 0), 0u) << r.err;
    EXPECT_EQ(run("info " + quote(data("cube.obj")) + " --format xyzw").status, 2);
}

TEST_F(Cli, InfoReportsCountsAndTopology) {
    const Result r = run("info " + quote(data("cube.obj")));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "info");
    EXPECT_TRUE(j["solidkit"].contains("version"));
    EXPECT_EQ(j["vertices"], 8);
    EXPECT_EQ(j["unreferenced_vertices"], 0);
    EXPECT_EQ(j["triangles"], 12);
    EXPECT_EQ(j["polygons"], 6);
    EXPECT_EQ(j["polygons_triangulated"], 6);
    EXPECT_EQ(j["closed"], true);
    EXPECT_EQ(j["consistently_oriented"], true);
    EXPECT_EQ(j["boundary_edges"], 0);
    EXPECT_EQ(j["components"], 1);
    EXPECT_EQ(j["bounds"]["diagonal"], std::sqrt(3.0));
    EXPECT_EQ(j["parts"][0]["name"], "cube");
}

TEST_F(Cli, InfoOnGltfHasPerPartBreakdown) {
    const Result r = run("info " + quote(data("nested.glb")));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["triangles"], 36);
    ASSERT_GE(j["parts"].size(), 1u);
    size_t sum = 0;
    for (const auto& p : j["parts"]) sum += p["triangles"].get<size_t>();
    EXPECT_EQ(sum, 36u);
}

TEST_F(Cli, StdinNeedsFormatAndWorksWithIt) {
    const fs::path cube = data("cube.obj");
    EXPECT_EQ(run("info -", cube.string()).status, 2);
    const Result r = run("info - --format obj", cube.string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.json()["triangles"], 12);
}

// Vertices no face uses (a point cloud, or stray OBJ `v` lines) are kept and counted.
TEST_F(Cli, InfoCountsUnreferencedVertices) {
    const fs::path p = file("stray.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nf 1 2 3\n");
    const auto j = run("info " + quote(p.string())).json();
    EXPECT_EQ(j["vertices"], 4);
    EXPECT_EQ(j["unreferenced_vertices"], 1);
    EXPECT_EQ(j["positions_unique"], 3);
    EXPECT_EQ(j["bounds"]["max"][0], 9.0);
}

// Every bad input: exit 3, one "solidkit: error: FILE: fact; fix" line, no crash.
TEST_F(Cli, BadInputExitsThreeWithTheFileNamed) {
    std::string truncated_stl(84, '\0');
    truncated_stl[80] = 5;  // declares 5 triangles, holds none
    std::string truncated_glb = "glTF";
    truncated_glb += std::string("\x02\0\0\0\xff\0\0\0", 8);
    struct Case {
        std::string name, bytes, needle;
    };
    const std::vector<Case> cases = {
        {"empty.obj", "", "is empty"},
        {"garbage.obj", std::string("\x89PNG\r\n\x1a\n\0\0", 10), "not OBJ text"},
        {"past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4"},
        {"nan.obj", "v 0 0 0\nv nan 1 0\n", "line 2"},
        {"cut.stl", truncated_stl, "250 bytes short of the 84 + 50 × 5 its header declares"},
        {"cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                    "property double z\nend_header\n\x01\x02",
         "46 bytes short"},
        {"cut.glb", truncated_glb, "cut.glb"},
        {"nobuffer.gltf",
         R"({"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":36}],)"
         R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})",
         "nobuffer.gltf"},
        {"mesh.dat", "v 0 0 0\n", "unknown extension"},
    };
    for (const Case& c : cases) {
        const fs::path p = file(c.name, c.bytes);
        const Result r = run("info " + quote(p.string()));
        EXPECT_EQ(r.status, 3) << c.name << ": " << r.err;
        EXPECT_EQ(r.err.rfind("solidkit: error: ", 0), 0u) << c.name << ": " << r.err;
        EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.name << ": " << r.err;
        EXPECT_TRUE(r.out.empty()) << c.name;
    }
    const Result missing = run("info " + quote((dir_ / "absent.obj").string()));
    EXPECT_EQ(missing.status, 3);
    EXPECT_NE(missing.err.find("absent.obj: no such file"), std::string::npos);
    const Result directory = run("info " + quote(dir_.string() + "/"));
    EXPECT_EQ(directory.status, 3);
}

TEST_F(Cli, ConvertRoundTripsAndReports) {
    const fs::path glb = dir_ / "spot.glb", obj = dir_ / "spot.obj";
    Result r = run("convert " + quote(data("spot.obj")) + " -o " + quote(glb.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "convert");
    EXPECT_EQ(j["output"]["format"], "glb");
    EXPECT_EQ(j["triangles"], 5856);
    r = run("convert " + quote(glb.string()) + " -o " + quote(obj.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(run("info " + quote(obj.string())).json()["triangles"], 5856);
}

TEST_F(Cli, ConvertToStdoutNeedsOutputFormat) {
    EXPECT_EQ(run("convert " + quote(data("cube.obj")) + " -o -").status, 2);
    const Result r = run("convert " + quote(data("cube.obj")) + " -o - --output-format off");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.rfind("OFF\n8 12 0\n", 0), 0u) << r.out;
}

// A failed conversion leaves no output (and no temporary) behind.
TEST_F(Cli, FailedConvertWritesNothing) {
    const fs::path bad = file("bad.obj", "v 0 0 0\nf 1 2 3\n");
    const fs::path out = dir_ / "out.ply";
    const Result r = run("convert " + quote(bad.string()) + " -o " + quote(out.string()));
    EXPECT_EQ(r.status, 3);
    EXPECT_FALSE(fs::exists(out));
    const Result unwritable = run("convert " + quote(data("cube.obj")) + " -o " + quote((dir_ / "no" / "x.ply").string()));
    EXPECT_EQ(unwritable.status, 5);
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir_)) entries += e.path().filename().string()[0] == '.' ? 1 : 0;
    EXPECT_EQ(entries, 0u) << "temporary files left behind";
}

// The OpenMesh module (binary STL) is opened on first use (core/base/plugin.h):
// a copy of the executable in a folder without it starts, writes what needs
// no module, and refuses a binary STL with exit 70 naming the module and the
// folders searched, writing nothing; pointed at the build folder by
// SOLIDKIT_PLUGIN_DIR, it writes the same bytes the built executable writes.
TEST_F(Cli, AMissingModuleIsNamedAndNothingIsWritten) {
    const fs::path lone = dir_ / "bin" / "solidkit";
    fs::create_directories(lone.parent_path());
    fs::copy_file(SOLIDKIT_BINARY, lone);
    const std::string modules = fs::path(SOLIDKIT_BINARY).parent_path().string();
    auto runCopy = [&](const std::string& env, const std::string& args) {
        const std::string cmd = "env -u SOLIDKIT_PLUGIN_DIR " + env + " " + quote(lone.string()) + " " + args + " >" +
                                quote((dir_ / "stdout").string()) + " 2>" + quote((dir_ / "stderr").string()) + " </dev/null";
        const int raw = std::system(cmd.c_str());
        Result r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.out = slurp(dir_ / "stdout");
        r.err = slurp(dir_ / "stderr");
        expectErrorForm(r, args);
        return r;
    };
    const fs::path stl = dir_ / "cube.stl", ascii = dir_ / "cube_ascii.stl";
    const Result refused = runCopy("", "convert " + quote(data("cube.obj")) + " -o " + quote(stl.string()));
    EXPECT_EQ(refused.status, 70);
    EXPECT_NE(refused.err.find("libsolidkit-openmesh.so: not found in " + lone.parent_path().string()), std::string::npos) << refused.err;
    EXPECT_FALSE(fs::exists(stl));
    EXPECT_EQ(runCopy("", "convert " + quote(data("cube.obj")) + " -o " + quote(ascii.string()) + " --ascii").status, 0);
    EXPECT_EQ(runCopy("", "--version").status, 0);

    ASSERT_EQ(runCopy("SOLIDKIT_PLUGIN_DIR=" + quote(modules), "convert " + quote(data("cube.obj")) + " -o " + quote(stl.string())).status, 0);
    const fs::path reference = dir_ / "reference.stl";
    ASSERT_EQ(run("convert " + quote(data("cube.obj")) + " -o " + quote(reference.string())).status, 0);
    EXPECT_EQ(slurp(stl), slurp(reference));
    EXPECT_EQ(fs::file_size(stl), 84u + 50u * 12u);  // binary STL: header, count, 12 triangles of 50 bytes
}

TEST_F(Cli, ConvertRefusesToOverwriteItsInput) {
    const fs::path in = file("in.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Result r = run("convert " + quote(in.string()) + " -o " + quote(in.string()));
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(slurp(in), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
}

TEST_F(Cli, DroppedAttributesAreWarned) {
    const Result r = run("convert " + quote(data("spot.obj")) + " -o " + quote((dir_ / "spot.off").string()));
    ASSERT_EQ(r.status, 0);
    EXPECT_NE(r.err.find("solidkit: warning: off cannot hold uvs"), std::string::npos) << r.err;
    EXPECT_EQ(r.json()["dropped"][0], "uvs");
}

TEST_F(Cli, OutputIsByteIdenticalAcrossRuns) {
    for (const char* ext : {"obj", "ply", "stl", "glb", "gltf", "off"}) {
        const fs::path a = dir_ / (std::string("a.") + ext), b = dir_ / (std::string("b.") + ext);
        ASSERT_EQ(run("convert " + quote(data("spot.obj")) + " -o " + quote(a.string())).status, 0) << ext;
        ASSERT_EQ(run("convert " + quote(data("spot.obj")) + " -o " + quote(b.string())).status, 0) << ext;
        EXPECT_EQ(slurp(a), slurp(b)) << ext;
    }
    EXPECT_EQ(run("info " + quote(data("spot.obj"))).out, run("info " + quote(data("spot.obj"))).out);
}

}  // namespace

namespace {

// ---- massprops ----------------------------------------------------------------

const char* kCubeObj = "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 2 2 0\nv 0 0 2\nv 2 0 2\nv 0 2 2\nv 2 2 2\n"
                       "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";

TEST_F(Cli, MasspropsOfACubeMatchesTheFormulas) {
    const fs::path cube = file("cube2.obj", kCubeObj);
    const Result r = run("massprops " + quote(cube.string()) + " --density 3");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "massprops");
    EXPECT_DOUBLE_EQ(j["volume"].get<double>(), 8.0);
    EXPECT_DOUBLE_EQ(j["mass"].get<double>(), 24.0);
    EXPECT_DOUBLE_EQ(j["area"].get<double>(), 24.0);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(j["center_of_mass"][k].get<double>(), 1.0);
    // m (b² + c²) / 12 = 24 · 8 / 12 = 16 on the diagonal.
    EXPECT_NEAR(j["inertia"][0][0].get<double>(), 16.0, 1e-12);
    EXPECT_NEAR(j["inertia"][0][1].get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(j["principal_moments"][2].get<double>(), 16.0, 1e-12);
    EXPECT_EQ(j["principal_axes"]["quaternion"].size(), 4u);
    EXPECT_EQ(j["closed"], true);
    EXPECT_EQ(j["outward"], true);
}

TEST_F(Cli, MasspropsMassSetsTheDensityAndExcludesDensity) {
    const fs::path cube = file("cube2.obj", kCubeObj);
    const auto j = run("massprops " + quote(cube.string()) + " --mass 2").json();
    EXPECT_DOUBLE_EQ(j["density"].get<double>(), 0.25);
    EXPECT_EQ(run("massprops " + quote(cube.string()) + " --mass 2 --density 1").status, 2);
    EXPECT_EQ(run("massprops " + quote(cube.string()) + " --density -1").status, 2);
}

TEST_F(Cli, MasspropsRefusesOpenSurfacesUnlessAllowed) {
    std::string open = kCubeObj;
    open.resize(open.rfind("f 2 4 8 6\n"));  // drop the last face: 4 boundary edges
    const fs::path p = file("open.obj", open);
    Result r = run("massprops " + quote(p.string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("4 boundary edges, 0 non-manifold edges, 0 flipped triangles"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--allow-open"), std::string::npos);
    r = run("massprops " + quote(p.string()) + " --allow-open");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.json()["closed"], false);
    EXPECT_NE(r.err.find("solidkit: warning:"), std::string::npos);
}

// A fin on one edge of the cube: that edge has three triangles.
TEST_F(Cli, MasspropsRefusesNonManifoldSurfaces) {
    const std::string fin = std::string(kCubeObj) + "v 1 -3 0\nf 1 2 9\n";
    const Result r = run("massprops " + quote(file("fin.obj", fin).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("1 non-manifold edges"), std::string::npos) << r.err;
}

TEST_F(Cli, MasspropsCountsFlippedTriangles) {
    std::string flipped = kCubeObj;
    flipped.replace(flipped.find("f 1 3 4 2"), 9, "f 2 4 3 1");  // one quad reversed: two triangles
    const Result r = run("massprops " + quote(file("flipped.obj", flipped).string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("2 flipped triangles"), std::string::npos) << r.err;
}

TEST_F(Cli, MasspropsReversesAnInsideOutMeshWithAWarning) {
    std::string inside_out;
    std::istringstream lines(kCubeObj);
    for (std::string line; std::getline(lines, line);) {
        if (line[0] == 'f') {
            std::istringstream t(line.substr(2));
            std::vector<std::string> c{std::istream_iterator<std::string>(t), {}};
            line = "f " + c[3] + " " + c[2] + " " + c[1] + " " + c[0];
        }
        inside_out += line + "\n";
    }
    const Result r = run("massprops " + quote(file("inside_out.obj", inside_out).string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_DOUBLE_EQ(r.json()["volume"].get<double>(), 8.0);
    EXPECT_EQ(r.json()["outward"], false);
    EXPECT_NE(r.err.find("inside-out"), std::string::npos);
}

TEST_F(Cli, MasspropsOfFlatOrEmptyInputIsAGeometryError) {
    const fs::path flat = file("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 4 3 2 1\n");
    Result r = run("massprops " + quote(flat.string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("encloses no volume"), std::string::npos) << r.err;
    r = run("massprops " + quote(file("cloud.obj", "v 0 0 0\nv 1 0 0\n").string()));
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("no triangles"), std::string::npos) << r.err;
}

TEST_F(Cli, MasspropsPerPartCombinesByParallelAxis) {
    const std::string two = std::string("o a\n") + kCubeObj +
                            "o b\nv 10 0 0\nv 11 0 0\nv 10 1 0\nv 11 1 0\nv 10 0 1\nv 11 0 1\nv 10 1 1\nv 11 1 1\n"
                            "f 9 11 12 10\nf 13 14 16 15\nf 9 10 14 13\nf 11 15 16 12\nf 9 13 15 11\nf 10 12 16 14\n";
    const fs::path p = file("two.obj", two);
    const Result r = run("massprops " + quote(p.string()) + " --per-part");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = r.json();
    ASSERT_EQ(j["parts"].size(), 2u);
    EXPECT_EQ(j["parts"][1]["name"], "b");
    EXPECT_DOUBLE_EQ(j["parts"][1]["volume"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j["volume"].get<double>(), 9.0);
    EXPECT_NEAR(j["center_of_mass"][0].get<double>(), (8 * 1.0 + 1 * 10.5) / 9, 1e-12);
    // The whole mesh integrated at once is the same body.
    const auto whole = run("massprops " + quote(p.string())).json();
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            EXPECT_NEAR(j["inertia"][a][b].get<double>(), whole["inertia"][a][b].get<double>(), 1e-10);
}

TEST_F(Cli, MasspropsVerifyTetgen) {
#ifndef SOLIDKIT_HAVE_TETGEN
    GTEST_SKIP() << "built without TetGen (SOLIDKIT_TETGEN=OFF)";
#endif
    const fs::path cube = file("cube2.obj", kCubeObj);
    Result r = run("massprops " + quote(cube.string()) + " --verify tetgen");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto v = r.json()["verify"];
    EXPECT_EQ(v["method"], "tetgen");
    EXPECT_EQ(v["agrees"], true);
    EXPECT_DOUBLE_EQ(v["volume"].get<double>(), 8.0);
    EXPECT_LE(v["relative_difference"]["inertia"].get<double>(), 1e-12);
    EXPECT_EQ(run("massprops " + quote(cube.string()) + " --verify magic").status, 2);
    // Two interpenetrating cubes: closed and oriented, but self-intersecting.
    const std::string overlap = std::string(kCubeObj) +
                                "v 1 1 1\nv 3 1 1\nv 1 3 1\nv 3 3 1\nv 1 1 3\nv 3 1 3\nv 1 3 3\nv 3 3 3\n"
                                "f 9 11 12 10\nf 13 14 16 15\nf 9 10 14 13\nf 11 15 16 12\nf 9 13 15 11\nf 10 12 16 14\n";
    r = run("massprops " + quote(file("overlap.obj", overlap).string()) + " --verify tetgen");
    EXPECT_EQ(r.status, 4);
    EXPECT_NE(r.err.find("self-intersection"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("among them"), std::string::npos) << r.err;
    // The message names the file, like every other (TetGen's own knows none).
    EXPECT_EQ(r.err.rfind("solidkit: error: " + (dir_ / "overlap.obj").string() + ": ", 0), 0u) << r.err;
}

// The TetGen child's crash output never reaches the user; the answer is the same every run.
TEST_F(Cli, MasspropsIsDeterministic) {
#ifndef SOLIDKIT_HAVE_TETGEN
    GTEST_SKIP() << "built without TetGen (SOLIDKIT_TETGEN=OFF)";
#endif
    const std::string spot = data("spot.obj");
    EXPECT_EQ(run("massprops " + quote(spot) + " --verify tetgen").out, run("massprops " + quote(spot) + " --verify tetgen").out);
}

}  // namespace
