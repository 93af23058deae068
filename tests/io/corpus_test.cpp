// Every mesh of tests/corpus read and checked against corpus.json, whose
// facts come from trimesh and TetGen, not from solidkit (its `note` says how
// each is counted: triangles after fan triangulation, distinct positions, and
// topology after welding at 1e-9 of the bounding-box diagonal).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/check/solid_check.h"
#include "core/base/tolerance.h"
#include "core/mesh/topology.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;

nlohmann::json loadCorpusFacts() {
    std::ifstream in(test::corpusDir() / "corpus.json");
    return nlohmann::json::parse(in);
}

// The reference counts distinct positions among the vertices trimesh keeps:
// every vertex of PLY, OFF, STL and glTF files, but only referenced ones for OBJ
// (trimesh's OBJ loader drops vertices no face uses).
size_t distinctPositions(const Mesh& mesh, io::Format format) {
    if (format == io::Format::Obj) return countDistinctReferencedPositions(mesh.positions, mesh.triangles);
    return mesh.positions.size() - weldPositions(mesh.positions, 0.0).merged;
}

class Corpus : public ::testing::TestWithParam<std::string> {};

TEST_P(Corpus, MatchesReferenceFacts) {
    ASSERT_TRUE(fs::exists(test::corpusDir() / "corpus.json")) << "no corpus at " << test::corpusDir();
    const nlohmann::json facts = loadCorpusFacts();
    const nlohmann::json* entry = nullptr;
    for (const auto& m : facts["meshes"])
        if (m["file"] == GetParam()) entry = &m;
    ASSERT_NE(entry, nullptr) << GetParam() << " is not in corpus.json";

    fs::path path = test::corpusDir() / GetParam();
    fs::path scratch;
    if (path.extension() == ".xz") {
        scratch = test::makeTempDir();
        const fs::path unpacked = scratch / path.stem();
        const std::string cmd = "xz -dkc '" + path.string() + "' > '" + unpacked.string() + "'";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        path = unpacked;
    }
    const io::ReadResult read = io::readMesh(path.string());
    const Mesh& mesh = read.mesh;
    EXPECT_EQ(mesh.triangles.size(), (*entry)["triangles"].get<size_t>());
    EXPECT_EQ(distinctPositions(mesh, read.report.format), (*entry)["positions_unique"].get<size_t>());

    const TopologySummary topo = summarizeTopology(mesh, kDefaultRelTol);
    EXPECT_EQ(topo.edges.closed, (*entry)["closed"].get<bool>());
    EXPECT_EQ(topo.edges.consistently_oriented, (*entry)["consistently_oriented"].get<bool>());
    EXPECT_EQ(topo.edges.boundary_edges, (*entry)["boundary_edges"].get<size_t>());
    EXPECT_EQ(topo.edges.nonmanifold_edges, (*entry)["nonmanifold_edges"].get<size_t>());

    // The solid checks count the same edges as trimesh, at the same weld.
    const SolidCheck solid = checkSolid(mesh, {topo.weld_tolerance, 10});
    EXPECT_EQ(solid.closed(), (*entry)["closed"].get<bool>());
    EXPECT_EQ(solid.oriented(), (*entry)["consistently_oriented"].get<bool>());
    EXPECT_EQ(solid.boundary_edges.count, (*entry)["boundary_edges"].get<size_t>());
    EXPECT_EQ(solid.nonmanifold_edges.count, (*entry)["nonmanifold_edges"].get<size_t>());
    // Self-intersections against TetGen's -d verdict, where it gave one.
    if (entry->contains("self_intersecting") && !(*entry)["self_intersecting"].is_null()) {
        EXPECT_EQ(solid.self_intersections.count > 0, (*entry)["self_intersecting"].get<bool>());
    }

    // Surface area is independent of indexing: a cheap check that every
    // coordinate (and glTF node transform) arrived right.
    if (entry->contains("area")) {
        double area = 0;
        for (const Triangle& t : mesh.triangles)
            area += 0.5 * length(cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]));
        EXPECT_NEAR(area, (*entry)["area"].get<double>(), 1e-9 * (*entry)["area"].get<double>());
    }
    if (!scratch.empty()) fs::remove_all(scratch);
}

std::vector<std::string> corpusFiles() {
    std::vector<std::string> files;
    std::ifstream in(test::corpusDir() / "corpus.json");
    if (!in) return {"corpus-missing"};
    const nlohmann::json facts = nlohmann::json::parse(in);
    for (const auto& m : facts["meshes"]) files.push_back(m["file"]);
    return files;
}

INSTANTIATE_TEST_SUITE_P(SharedCorpus, Corpus, ::testing::ValuesIn(corpusFiles()), test::paramName);

}  // namespace
}  // namespace solidkit
