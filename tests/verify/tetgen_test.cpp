// The TetGen cross-check: TetGen's tetrahedra must give the same integrals as
// the surface formulas, on constructed solids and on every closed corpus mesh
// that corpus.json (TetGen -d, trimesh) marks free of self-intersections; the
// ones it marks self-intersecting must be refused with the faces named.
#include "verify/tetgen_volume.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"
#include "io/io_test_util.h"
#include "io/mesh_io.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

// The tolerances massprops documents (cli/cmd_massprops.cpp, README).
constexpr double kPreserved = 1e-9, kSteiner = 1e-5;

double maxRelativeDifference(const VolumeIntegrals& a, const VolumeIntegrals& b, double diagonal) {
    const Mat3 ia = inertiaFromCovariance(a.covariance), ib = inertiaFromCovariance(b.covariance);
    double scale = 0, diff = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            scale = std::max(scale, std::fabs(ia[i][j]));
            diff = std::max(diff, std::fabs(ia[i][j] - ib[i][j]));
        }
    return std::max({std::fabs(a.volume - b.volume) / std::fabs(a.volume), length(a.center_of_mass - b.center_of_mass) / diagonal,
                     diff / scale});
}

TEST(Tetgen, BoxAndSphereAgreeToRounding) {
    for (const Mesh& m : {shapes::box({1, 2, 3}, {4, 4, 4}), shapes::uvSphere(1.0, 32, 16), shapes::prism(1.0, 3.0, 40)}) {
        const verify::TetgenVolume t = verify::tetgenVolume(m, {1e-9, 30});
        EXPECT_TRUE(t.surface_preserved);
        EXPECT_GT(t.tetrahedra, 0u);
        EXPECT_LE(maxRelativeDifference(integrateVolume(m.positions, m.triangles), t.integrals, bounds(m).diagonal()), kPreserved);
    }
}

// Two interpenetrating boxes: TetGen refuses, and the message names faces.
TEST(Tetgen, SelfIntersectionIsAGeometryErrorNamingFaces) {
    Mesh m = shapes::box({0, 0, 0}, {2, 2, 2});
    append(m, shapes::box({1, 1, 1}, {3, 3, 3}));
    try {
        verify::tetgenVolume(m, {1e-9, 30});
        ADD_FAILURE() << "expected a self-intersection error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::Geometry);
        EXPECT_NE(std::string(e.what()).find("self-intersection"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("intersecting triangles"), std::string::npos) << e.what();
    }
}

class TetgenCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(TetgenCorpus, AgreesOrNamesTheSelfIntersection) {
    std::ifstream in(test::corpusDir() / "corpus.json");
    ASSERT_TRUE(in) << "no corpus at " << test::corpusDir();
    const nlohmann::json facts = nlohmann::json::parse(in);
    for (const auto& entry : facts["meshes"]) {
        if (entry["file"] != GetParam()) continue;
        const Mesh mesh = io::readMesh((test::corpusDir() / GetParam()).string()).mesh;
        const double tol = absoluteTolerance(bounds(mesh));
        if (entry["self_intersecting"] == true) {
            try {
                verify::tetgenVolume(mesh, {tol, 30});
                ADD_FAILURE() << GetParam() << ": corpus.json marks it self-intersecting, but TetGen accepted it";
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()).find("self-intersection"), std::string::npos) << e.what();
            }
            return;
        }
        // note: a short time limit: where TetGen cannot keep the surface quickly
        // (the Menger sponge), the Steiner-point run and its looser tolerance apply.
        const verify::TetgenVolume t = verify::tetgenVolume(mesh, {tol, 10});
        const double d = maxRelativeDifference(integrateVolume(mesh.positions, mesh.triangles), t.integrals, bounds(mesh).diagonal());
        EXPECT_LE(d, t.surface_preserved ? kPreserved : kSteiner) << GetParam();
        return;
    }
    FAIL() << GetParam() << " is not in corpus.json";
}

// Closed, consistently oriented corpus meshes (the solids massprops accepts),
// except the 1.5M-triangle one, which the benchmark covers.
std::vector<std::string> closedCorpusMeshes() {
    std::ifstream in(test::corpusDir() / "corpus.json");
    if (!in) return {"corpus-missing"};
    const nlohmann::json facts = nlohmann::json::parse(in);
    std::vector<std::string> files;
    for (const auto& m : facts["meshes"])
        if (m["closed"] == true && m["consistently_oriented"] == true && !m["file"].get<std::string>().ends_with(".xz"))
            files.push_back(m["file"]);
    return files;
}

INSTANTIATE_TEST_SUITE_P(SharedCorpus, TetgenCorpus, ::testing::ValuesIn(closedCorpusMeshes()), test::paramName);

}  // namespace
}  // namespace solidkit
