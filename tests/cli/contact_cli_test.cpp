// `solidkit contact` end to end, on unit boxes whose answers are known in
// closed form: apart along an axis (distance 1, a unit square manifold),
// face on face (touching), many poses of B in order on any thread count,
// every pair of a set of boxes (one overlapping, one touching, one within
// the margin), the two spellings of a pose, and bad input with its exit codes.
#include <string>

#include "cli_fixture.h"

namespace {

class Contact : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        cube_ = file("cube.obj", boxObj(0, 1)).string();
    }
    std::string cube_;
};

TEST_F(Contact, CubesApartAlongXFaceEachOther) {
    const Result r = run("contact " + quote(cube_) + " " + quote(cube_) + " --pose-b 2,0,0,0,0,0,1");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["solidkit"]["command"], "contact");
    EXPECT_EQ(j["state"], "apart");
    EXPECT_NEAR(j["distance"].get<double>(), 1.0, 1e-15);
    ASSERT_EQ(j["pairs"].size(), 1u);
    const nlohmann::json& p = j["pairs"][0];
    EXPECT_EQ(p["separated"], true);
    EXPECT_NEAR(p["normal"][0].get<double>(), 1.0, 1e-15);
    EXPECT_EQ(p["manifold"]["kind"], "polygon");
    EXPECT_EQ(p["manifold"]["points"].size(), 4u);
    for (const auto& q : p["manifold"]["points"]) EXPECT_NEAR(q[0].get<double>(), 1.5, 1e-12);
    EXPECT_EQ(p["witness"]["kind"], "face_of_a");
}

TEST_F(Contact, APoseIsATranslationAndQuaternionOrARowMajorMatrix) {
    // A quarter turn about z and a shift along x, both ways.
    const std::string q = "--pose-b 3,0,0,0,0,0.70710678118654752,0.70710678118654752";
    const std::string m = "--pose-b 0,-1,0,3,1,0,0,0,0,0,1,0,0,0,0,1";
    const Result a = run("contact " + quote(cube_) + " " + quote(cube_) + " " + q);
    const Result b = run("contact " + quote(cube_) + " " + quote(cube_) + " " + m);
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    // Turned about its corner at the origin, B spans x in [2, 3]: 1 from A.
    EXPECT_NEAR(a.json()["distance"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(b.json()["distance"].get<double>(), 1.0, 1e-12);
}

TEST_F(Contact, FaceOnFaceTouchesWithDistanceZero) {
    const Result r = run("contact " + quote(cube_) + " " + quote(cube_) + " --pose-b 1,0,0,0,0,0,1");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["state"], "touching");
    EXPECT_EQ(j["distance"].get<double>(), 0.0);
    EXPECT_EQ(j["depth"].get<double>(), 0.0);
    EXPECT_EQ(j["pairs"][0]["manifold"]["kind"], "polygon");
}

TEST_F(Contact, ManyPosesAnswerInOrderOnAnyThreadCount) {
    std::string poses;
    for (int k = 0; k < 200; ++k) poses += std::to_string(0.5 + 0.01 * k) + " 0 0 0 0 0 1\n";
    const fs::path file_path = file("poses.txt", poses);
    const Result one = run("contact " + quote(cube_) + " " + quote(cube_) + " --poses " + quote(file_path.string()) + " --threads 1");
    const Result three = run("contact " + quote(cube_) + " " + quote(cube_) + " --poses " + quote(file_path.string()) + " --threads 3");
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_EQ(one.out, three.out);
    std::istringstream lines(one.out);
    int k = 0;
    for (std::string line; std::getline(lines, line); ++k) {
        const nlohmann::json j = nlohmann::json::parse(line);
        EXPECT_EQ(j["pose"], k);
        const double x = 0.5 + 0.01 * k;  // B's near face is at x; A's far face at 1
        if (x < 1 - 1e-9) {
            EXPECT_EQ(j["state"], "overlapping") << line;
            EXPECT_NEAR(j["depth"].get<double>(), 1 - x, 1e-9) << line;
        } else if (x > 1 + 1e-9) {
            EXPECT_EQ(j["state"], "apart") << line;
            EXPECT_NEAR(j["distance"].get<double>(), x - 1, 1e-9) << line;
        }
    }
    EXPECT_EQ(k, 200);
}

TEST_F(Contact, AllPairsNamesTheOverlappingTouchingAndNearPairs) {
    // Boxes along x: [0, 1], [1, 2] (touching the first), [1.5, 2.5]
    // (overlapping the second by 0.5, 0.5 from the first).
    const fs::path set = file("set.obj", boxObj(0, 1, 1, "b0") + boxObj(1, 2, 9, "b1") + boxObj(1.5, 2.5, 17, "b2"));
    const Result r = run("contact " + quote(set.string()) + " --all-pairs --margin 0.6");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["parts"], 3);
    EXPECT_EQ(j["overlapping"], 1);
    EXPECT_EQ(j["touching"], 1);
    EXPECT_EQ(j["within_margin"], 1);
    EXPECT_NEAR(j["max_depth"].get<double>(), 0.5, 1e-12);
    ASSERT_EQ(j["pairs"].size(), 3u);
    for (const auto& p : j["pairs"]) {
        const std::string names = p["a_name"].get<std::string>() + "-" + p["b_name"].get<std::string>();
        if (names == "b0-b1") EXPECT_EQ(p["state"], "touching");
        else if (names == "b1-b2") EXPECT_EQ(p["state"], "overlapping");
        else if (names == "b0-b2") EXPECT_NEAR(p["distance"].get<double>(), 0.5, 1e-12);
        else ADD_FAILURE() << "unexpected pair " << names;
    }
    // Without the margin the pair 0.5 apart is not reported.
    const Result tight = run("contact " + quote(set.string()) + " --all-pairs");
    ASSERT_EQ(tight.status, 0) << tight.err;
    EXPECT_EQ(tight.json()["pairs"].size(), 2u);
}

TEST_F(Contact, ANonConvexPartIsReplacedByItsHullWithAWarning) {
    // An L prism: its hull is the pentagon prism, which reaches x = 2 at y = 1.
    const fs::path l = file("l.obj",
                            "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
                            "v 0 0 1\nv 2 0 1\nv 2 1 1\nv 1 1 1\nv 1 2 1\nv 0 2 1\n"
                            "f 1 3 2\nf 1 4 3\nf 1 5 4\nf 1 6 5\nf 7 8 9\nf 7 9 10\nf 7 10 11\nf 7 11 12\n"
                            "f 1 2 8\nf 1 8 7\nf 2 3 9\nf 2 9 8\nf 3 4 10\nf 3 10 9\nf 4 5 11\nf 4 11 10\n"
                            "f 5 6 12\nf 5 12 11\nf 6 1 7\nf 6 7 12\n");
    const Result r = run("contact " + quote(l.string()) + " " + quote(cube_) + " --pose-b 1.2,1.2,0,0,0,0,1");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("are not convex; their convex hulls are used"), std::string::npos) << r.err;
    // The cube's corner (1.2, 1.2) is outside the L but inside its hull (x + y <= 3).
    EXPECT_EQ(r.json()["state"], "overlapping");
}

TEST_F(Contact, AFlatPartIsAPolygon) {
    // The unit square at z = 1, lying on the cube's top face: touching, over the whole square.
    const fs::path square = file("square.obj", "v 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\nf 1 2 3\nf 2 4 3\n");
    const Result r = run("contact " + quote(cube_) + " " + quote(square.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("are flat"), std::string::npos) << r.err;
    const nlohmann::json j = r.json();
    EXPECT_EQ(j["state"], "touching");
    EXPECT_EQ(j["pairs"][0]["manifold"]["kind"], "polygon");
    // Lifted by a half: apart by exactly that.
    const Result lifted = run("contact " + quote(cube_) + " " + quote(square.string()) + " --pose-b 0,0,0.5,0,0,0,1");
    ASSERT_EQ(lifted.status, 0) << lifted.err;
    EXPECT_NEAR(lifted.json()["distance"].get<double>(), 0.5, 1e-15);
}

TEST_F(Contact, BadInputHasItsExitCode) {
    const std::string both = "contact " + quote(cube_) + " " + quote(cube_);
    struct Case {
        std::string args;
        int status;
        std::string needle;
    };
    const fs::path bad_poses = file("bad.txt", "0 0 0 0 0 0 1\n1 2 3\n");
    const std::vector<Case> cases = {
        {both + " --pose-b 1,2,3", 2, "--pose-b"},
        {both + " --pose-b -1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1", 2, "determinant"},
        {both + " --pose-b 0,0,0,0,0,0,2", 2, "quaternion"},
        {"contact " + quote(cube_), 2, "B: missing"},
        {both + " --all-pairs", 2, "--all-pairs: takes one input"},
        {both + " --poses " + quote(bad_poses.string()) + " --pose-b 1,0,0,0,0,0,1", 2, "--poses and --pose-b"},
        {"contact " + quote((dir_ / "missing.obj").string()) + " " + quote(cube_), 3, "missing.obj"},
        {both + " --poses " + quote(bad_poses.string()), 3, "line 2"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args;
    }
}

}  // namespace
