// `solidkit simulate rigid` end to end on a 1 x 2 x 3 box, whose mass
// properties are known in closed form (I = m/12 (b² + c², a² + c², a² + b²)):
// the moments and energy it starts from, a spin about the largest axis that
// stays there, Euler gaining energy where RK4 does not, the NDJSON layout,
// the animation file, and bad input with its exit codes. `simulate soft` on
// a grid cloth: its springs counted, hanging to rest, the explicit step
// blowing up where the implicit one does not, the morph animation, bad input;
// the box on a lattice, its cells and springs counted, carried into the frames.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

class Simulate : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};  // the box [0, 1] x [0, 2] x [0, 3]
        box_ = quote(file("box.obj", boxLines(lo, hi)).string());
    }
    std::string box_;
};

TEST_F(Simulate, TheBoxStartsWithItsClosedFormMomentsAndEnergy) {
    const Result r = run("simulate rigid " + box_ + " --omega 5,0,0 --steps 10 --every 0");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<nlohmann::json> out = ndjsonLines(r.out);
    ASSERT_EQ(out.size(), 1u) << r.out;
    const nlohmann::json& s = out[0]["summary"];
    EXPECT_EQ(out[0]["solidkit"]["command"], "simulate rigid");
    // Mass 6 at density 1: moments 6/12 (1 + 4), 6/12 (1 + 9), 6/12 (4 + 9), ascending.
    EXPECT_NEAR(s["mass"].get<double>(), 6.0, 1e-13);
    EXPECT_NEAR(s["principal_moments"][0].get<double>(), 2.5, 1e-13);
    EXPECT_NEAR(s["principal_moments"][1].get<double>(), 5.0, 1e-13);
    EXPECT_NEAR(s["principal_moments"][2].get<double>(), 6.5, 1e-13);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s["center_of_mass"][k].get<double>(), 0.5 * (k + 1), 1e-14);
    // About x (the largest moment, 6.5) at 5 rad/s: E = ½ 6.5 × 25, h = (32.5, 0, 0).
    EXPECT_NEAR(s["kinetic_energy"].get<double>(), 81.25, 1e-12);
    EXPECT_NEAR(s["angular_momentum"][0].get<double>(), 32.5, 1e-12);
    EXPECT_EQ(s["initial_axis"]["axis"], 2);
}

TEST_F(Simulate, ASpinAboutTheLargestAxisStaysThere) {
    const Result r = run("simulate rigid " + box_ + " --omega 5,0.001,0.001 --dt 0.001 --duration 20 --every 0");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json s = ndjsonLines(r.out).back()["summary"];
    EXPECT_EQ(s["steps"], 20000);
    EXPECT_EQ(s["final_axis"]["axis"], 2);
    EXPECT_LT(s["final_axis"]["angle_degrees"].get<double>(), 0.05);
    EXPECT_LT(std::abs(s["max_energy_drift"].get<double>()), 1e-12);
}

TEST_F(Simulate, AboutTheMiddleAxisItTumbles) {
    // The intermediate-axis theorem: a spin about the middle moment (y, 5) nudged by 1e-3 leaves it.
    const Result r = run("simulate rigid " + box_ + " --omega 0.001,5,0.001 --dt 0.001 --duration 10 --every 100");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<nlohmann::json> out = ndjsonLines(r.out);
    // In the body's own axes ω turns over: its y component goes from +5 to
    // about -5 (in the world it stays along h, as the body flips about it).
    double lowest = 5;
    for (size_t k = 0; k + 1 < out.size(); ++k) lowest = std::min(lowest, out[k]["omega_body"][1].get<double>());
    EXPECT_LT(lowest, -4.9) << "the spin did not flip";
}

TEST_F(Simulate, EulerGainsEnergyWhereRk4KeepsIt) {
    const std::string spin = " --omega 1,2,0.5 --dt 0.01 --steps 500 --every 0";
    const Result euler = run("simulate rigid " + box_ + spin + " --integrator euler");
    const Result rk4 = run("simulate rigid " + box_ + spin + " --integrator rk4");
    ASSERT_EQ(euler.status, 0) << euler.err;
    ASSERT_EQ(rk4.status, 0) << rk4.err;
    const double e = ndjsonLines(euler.out).back()["summary"]["final_energy_drift"].get<double>();
    const double r = ndjsonLines(rk4.out).back()["summary"]["final_energy_drift"].get<double>();
    EXPECT_GT(e, 1e-3);
    EXPECT_LT(std::abs(r), 1e-6);
    EXPECT_LT(std::abs(ndjsonLines(euler.out).back()["summary"]["max_momentum_drift"].get<double>()), 1e-14);
}

TEST_F(Simulate, OneLinePerReportedStepThenTheSummary) {
    const Result r = run("simulate rigid " + box_ + " --omega 1,2,0.5 --dt 0.01 --steps 100 --every 10 --integrator splitting");
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<nlohmann::json> out = ndjsonLines(r.out);
    ASSERT_EQ(out.size(), 12u);
    for (size_t k = 0; k < 11; ++k) {
        EXPECT_EQ(out[k]["step"], 10 * k);
        EXPECT_NEAR(out[k]["t"].get<double>(), 0.1 * static_cast<double>(k), 1e-12);
        EXPECT_EQ(out[k]["quaternion"].size(), 4u);
        for (const char* key : {"omega", "omega_body", "kinetic_energy", "angular_momentum", "energy_drift", "momentum_drift"})
            EXPECT_TRUE(out[k].contains(key)) << key;
    }
    EXPECT_EQ(out.back()["summary"]["integrator"], "splitting");
    EXPECT_EQ(out.back()["summary"]["final_quaternion"], out[10]["quaternion"]);
    // Deterministic: the same bytes again.
    EXPECT_EQ(run("simulate rigid " + box_ + " --omega 1,2,0.5 --dt 0.01 --steps 100 --every 10 --integrator splitting").out,
              r.out);
}

// The JSON chunk of a GLB (its first chunk).
nlohmann::json glbJson(const std::string& bytes) {
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return nullptr;
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return nlohmann::json::parse(bytes.substr(20, length));
}

TEST_F(Simulate, TheAnimationTurnsTheMeshAboutItsCentreOfMass) {
    const std::string out = (dir_ / "spin.glb").string();
    const Result r = run("simulate rigid " + box_ + " --omega 1,2,0.5 --steps 50 --every 10 -o " + quote(out));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json last = ndjsonLines(r.out).back();
    EXPECT_EQ(last["output"]["frames"], 6);
    const nlohmann::json g = glbJson(slurp(out));
    ASSERT_TRUE(g.is_object());
    ASSERT_EQ(g["animations"].size(), 1u);
    const nlohmann::json& channel = g["animations"][0]["channels"][0];
    EXPECT_EQ(channel["target"]["path"], "rotation");
    const nlohmann::json& spin = g["nodes"][channel["target"]["node"].get<size_t>()];
    EXPECT_EQ(spin["name"], "spin");
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(spin["translation"][k].get<double>(), 0.5 * (k + 1), 1e-14);
    const nlohmann::json& pivot = g["nodes"][spin["children"][0].get<size_t>()];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pivot["translation"][k].get<double>(), -0.5 * (k + 1), 1e-14);
    const nlohmann::json& input = g["accessors"][g["animations"][0]["samplers"][0]["input"].get<size_t>()];
    EXPECT_EQ(input["count"], 6);
    EXPECT_NEAR(input["max"][0].get<double>(), 0.5, 1e-6);
}

TEST_F(Simulate, BadInputIsRefusedWithItsExitCode) {
    file("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    struct Case {
        std::string args;
        int status;
        std::string says;
    };
    const std::vector<Case> cases = {
        {"simulate rigid " + box_, 2, "--omega"},
        {"simulate rigid " + box_ + " --omega 1,0,0 --angular-momentum 1,0,0", 2, "excludes"},
        {"simulate rigid " + box_ + " --omega 1,0", 2, "--omega 1,0"},
        {"simulate rigid " + box_ + " --omega 1,0,0 -o " + quote((dir_ / "spin.obj").string()), 2, ".glb"},
        {"simulate rigid " + quote((dir_ / "open.obj").string()) + " --omega 1,0,0", 4, "not a closed"},
        {"simulate rigid " + quote((dir_ / "missing.obj").string()) + " --omega 1,0,0", 3, "missing.obj"},
        {"simulate", 2, "subcommand"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args << " printed " << r.out;
    }
    EXPECT_FALSE(fs::exists(dir_ / "spin.obj"));
}

// ---- simulate soft -------------------------------------------------------------

// An n x n grid of the unit square in the x-z plane (a cloth hanging from z = 1).
std::string clothObj(int n) {
    std::string s;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            s += "v " + std::to_string(j / double(n - 1)) + " 0 " + std::to_string(i / double(n - 1)) + "\n";
    for (int i = 0; i + 1 < n; ++i)
        for (int j = 0; j + 1 < n; ++j) {
            const int a = i * n + j + 1, b = a + 1, c = a + n, d = c + 1;
            s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\n";
            s += "f " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
        }
    return s;
}

TEST_F(Simulate, AClothPinnedAtItsTopEdgeHangsAndSettles) {
    const std::string cloth = quote(file("cloth.obj", clothObj(8)).string());
    const Result r = run("simulate soft " + cloth + " --pin 'z>0.99' --springs edges+bending --k 200 --damping 0.5 "
                         "--dt 0.02 --duration 20 --every 0");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json s = ndjsonLines(r.out).back()["summary"];
    EXPECT_EQ(s["points"], 64);
    // 7 x 8 edges each way and 49 diagonals; a bending spring across every interior edge.
    EXPECT_EQ(s["spring_count"].get<int>() - s["bending_springs"].get<int>(), 2 * 7 * 8 + 49);
    EXPECT_GT(s["bending_springs"].get<int>(), 0);
    EXPECT_EQ(s["pinned"], 8);
    EXPECT_EQ(s["finite"], true);
    // It fell (gravity energy went down) and came to rest.
    EXPECT_LT(s["final_energy"].get<double>(), s["initial_energy"].get<double>());
    EXPECT_LT(s["final_kinetic_energy"].get<double>(), 1e-8);
    EXPECT_LT(s["cg"]["worst_residual"].get<double>(), 1e-9);
}

// A 70 x 70 cloth has about 28,000 springs, enough for the implicit step to
// take its largest products in two halves: the report and the animation are
// the same bytes on one thread and on two.
TEST_F(Simulate, TheImplicitStepIsTheSameBytesOnOneAndTwoThreads) {
    const std::string cloth = quote(file("big_cloth.obj", clothObj(70)).string());
    std::string out[2], glb[2];
    for (int t = 1; t <= 2; ++t) {
        const fs::path anim = dir_ / "anim.glb";  // one path, so that the reports may be equal
        const Result r = run("simulate soft " + cloth + " --pin 'z>0.99' --springs edges+bending --k 500 --steps 3 --every 1" +
                             " --threads " + std::to_string(t) + " -o " + quote(anim.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_GT(ndjsonLines(r.out).back()["summary"]["spring_count"].get<int>(), 16384);
        out[t - 1] = r.out;
        glb[t - 1] = slurp(anim);
    }
    EXPECT_EQ(out[0], out[1]);
    EXPECT_EQ(glb[0], glb[1]);
}

TEST_F(Simulate, ExplicitBlowsUpWhereImplicitDoesNotAndSaysSo) {
    const std::string cloth = quote(file("cloth.obj", clothObj(8)).string());
    const std::string args = " --pin 'z>0.99' --k 5000 --dt 0.02 --steps 200 --every 0";
    const Result e = run("simulate soft " + cloth + args + " --solver explicit");
    const Result i = run("simulate soft " + cloth + args + " --solver implicit");
    ASSERT_EQ(e.status, 0) << e.err;
    ASSERT_EQ(i.status, 0) << i.err;
    EXPECT_EQ(ndjsonLines(e.out).back()["summary"]["finite"], false);
    EXPECT_NE(e.err.find("blew up"), std::string::npos) << e.err;
    EXPECT_EQ(ndjsonLines(i.out).back()["summary"]["finite"], true);
}

TEST_F(Simulate, TheSoftAnimationHasAMorphTargetPerFrame) {
    const std::string cloth = quote(file("cloth.obj", clothObj(5)).string());
    const std::string out = (dir_ / "cloth.glb").string();
    const Result r = run("simulate soft " + cloth + " --pin 'z>0.99' --steps 20 --every 5 -o " + quote(out));
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<nlohmann::json> all = ndjsonLines(r.out);
    ASSERT_EQ(all.size(), 6u);  // steps 0, 5, 10, 15, 20 and the summary
    EXPECT_EQ(all.back()["output"]["frames"], 5);
    const nlohmann::json g = glbJson(slurp(out));
    ASSERT_TRUE(g.is_object());
    EXPECT_EQ(g["meshes"][0]["primitives"][0]["targets"].size(), 5u);
    EXPECT_EQ(g["meshes"][0]["weights"].size(), 5u);
    const nlohmann::json& sampler = g["animations"][0]["samplers"][0];
    EXPECT_EQ(sampler["interpolation"], "STEP");
    EXPECT_EQ(g["accessors"][sampler["output"].get<size_t>()]["count"], 25);
    EXPECT_EQ(g["animations"][0]["channels"][0]["target"]["path"], "weights");
}

TEST_F(Simulate, ALatticeCarriesTheBoxAndItsAnimationIsTheMesh) {
    // The 1 x 2 x 3 box on a lattice of 4 points along z (spacing 1): 1 x 2 x 3
    // cells, every one inside; pinned at its top layer, it sags under gravity.
    const std::string out = (dir_ / "box.glb").string();
    const Result r = run("simulate soft " + box_ + " --springs lattice --lattice 4 --k 5000 --pin 'z>2.99' "
                         "--steps 20 --every 0 -o " + quote(out));
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json last = ndjsonLines(r.out).back();
    const nlohmann::json& s = last["summary"];
    EXPECT_EQ(s["springs"], "lattice");
    EXPECT_EQ(s["lattice"]["cells"], nlohmann::json::parse("[1, 2, 3]"));
    EXPECT_EQ(s["lattice"]["kept_cells"], 6);
    EXPECT_EQ(s["points"], 2 * 3 * 4);
    EXPECT_EQ(s["pinned"], 2 * 3);
    // Edges along x 1·3·4, along y 2·2·4, along z 3·2·3; face squares 1·2 in
    // each of 4 xy levels, 1·3 in each of 3 xz, 2·3 in each of 2 yz, two
    // diagonals each; 4 body diagonals a cell.
    EXPECT_EQ(s["lattice"]["edge_springs"], 12 + 16 + 18);
    EXPECT_EQ(s["lattice"]["face_diagonal_springs"], 2 * (1 * 2 * 4 + 1 * 3 * 3 + 2 * 3 * 2));
    EXPECT_EQ(s["lattice"]["body_diagonal_springs"], 4 * 6);
    EXPECT_EQ(s["finite"], true);
    EXPECT_LT(s["final_energy"].get<double>(), s["initial_energy"].get<double>());
    // The frames are the mesh's 8 vertices, carried.
    const nlohmann::json g = glbJson(slurp(out));
    ASSERT_TRUE(g.is_object());
    const size_t position = g["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>();
    EXPECT_EQ(g["accessors"][position]["count"], 8);
}

TEST_F(Simulate, BadSoftInputIsRefusedWithItsExitCode) {
    const std::string cloth = quote(file("cloth.obj", clothObj(4)).string());
    file("pins.txt", "0 1 99\n");
    struct Case {
        std::string args;
        int status;
        std::string says;
    };
    const std::vector<Case> cases = {
        {"simulate soft " + cloth + " --pin 'w<1'", 2, "--pin w<1"},
        {"simulate soft " + cloth + " --pin 'x!1'", 2, "comparison"},
        {"simulate soft " + cloth + " --pin 'x<abc'", 2, "abc"},
        {"simulate soft " + cloth + " --gravity 0,0", 2, "--gravity"},
        {"simulate soft " + cloth + " --pin-vertices " + quote((dir_ / "pins.txt").string()), 3, "\"99\""},
        {"simulate soft " + cloth + " --pin-vertices " + quote((dir_ / "none.txt").string()), 3, "none.txt"},
        {"simulate soft " + cloth + " -o " + quote((dir_ / "cloth.stl").string()), 2, ".glb"},
        {"simulate soft " + cloth + " --solver verlet", 2, "verlet"},
        {"simulate soft " + cloth + " --lattice 4", 2, "--springs lattice"},
        {"simulate soft " + cloth + " --springs lattice --lattice 1", 2, "--lattice"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args << " printed " << r.out;
    }
}

}  // namespace
