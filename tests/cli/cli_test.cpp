// The solidkit binary end to end: the command-line contract every command
// inherits (exit codes, JSON header, error form, determinism, atomic output).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
    int status = -1;
    std::string out, err;
    nlohmann::json json() const { return nlohmann::json::parse(out); }
};

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        std::string tmpl = (fs::temp_directory_path() / "solidkit-cli-XXXXXX").string();
        ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override { fs::remove_all(dir_); }

    static std::string quote(const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    }

    // Runs `solidkit ARGS` (ARGS already shell-quoted where needed).
    Result run(const std::string& args, const std::string& stdin_path = "") const {
        const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
        std::string cmd = quote(SOLIDKIT_BINARY) + " " + args + " >" + quote(out.string()) + " 2>" + quote(err.string());
        cmd += stdin_path.empty() ? " </dev/null" : " <" + quote(stdin_path);
        const int raw = std::system(cmd.c_str());
        Result r;
        r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
        r.out = slurp(out);
        r.err = slurp(err);
        return r;
    }

    static std::string slurp(const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    }
    fs::path file(const std::string& name, const std::string& bytes) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    static std::string data(const std::string& name) { return (fs::path(SOLIDKIT_SOURCE_DIR) / "data" / name).string(); }

    fs::path dir_;
};

TEST_F(Cli, VersionAndHelp) {
    const Result v = run("--version");
    EXPECT_EQ(v.status, 0);
    EXPECT_NE(v.out.find("solidkit"), std::string::npos);
    for (const char* command : {"info", "convert"}) {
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
    EXPECT_EQ(run("info " + quote(data("cube.obj")) + " --format xyz").status, 2);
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
        {"cut.stl", truncated_stl, "declares 5 triangles"},
        {"cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                    "property double z\nend_header\n\x01\x02",
         "body ends"},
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
