// The test models of the Open Asset Import Library (Debian's assimp-testmodels,
// which scripts/setup installs): real and deliberately broken files nobody here
// wrote. Every OBJ/OFF/PLY/STL/glTF/GLB among them goes through `info` and
// `convert`: no signal, no exit 70, only exit 0 or 3, and exactly the exit code
// of the table below, where every refusal has its reason. What is read converts
// to OBJ and to GLB with its triangle count kept, and the output reads back.
// (Khronos' glTF-Validator checks the GLB files: tests/tools/gltf_validator_test.sh.)
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "cli_fixture.h"

namespace {

const fs::path kModels = "/usr/share/assimp/models";

struct Expected {
    const char* file;  // below kModels
    int exit;
    const char* reason;  // why it is refused (exit 3); empty for exit 0
};

// Every OBJ/OFF/PLY/STL/glTF/GLB of assimp-testmodels 5.2.5, by path below
// kModels: the exit code of `info`, and for a refusal, why.
// clang-format off
const Expected kTable[] = {
    {"OBJ/WusonOBJ.obj", 0, ""},
    {"OBJ/box.obj", 0, ""},
    {"OBJ/box_UTF16BE.obj", 3, "UTF-16 text (big-endian byte-order mark), not ASCII or UTF-8"},
    {"OBJ/box_longline.obj", 0, ""},
    {"OBJ/box_mat_with_spaces.obj", 0, ""},
    {"OBJ/box_without_lineending.obj", 0, ""},
    {"OBJ/concave_polygon.obj", 0, ""},
    {"OBJ/cube_mtllib_after_g.obj", 0, ""},
    {"OBJ/cube_usemtl.obj", 0, ""},
    {"OBJ/cube_with_vertexcolors.obj", 0, ""},
    {"OBJ/cube_with_vertexcolors_uni.obj", 0, ""},
    {"OBJ/empty_mat.obj", 0, ""},
    {"OBJ/multiple_spaces.obj", 0, ""},
    {"OBJ/number_formats.obj", 3, "line 11 has '3.1+e2', which is not a number (assimp's parser stops at '3.1')"},
    {"OBJ/point_cloud.obj", 0, ""},
    {"OBJ/regr01.obj", 0, ""},
    {"OBJ/regr_3429812.obj", 0, ""},
    {"OBJ/space_in_material_name.obj", 0, ""},
    {"OBJ/spider.obj", 0, ""},
    {"OBJ/testline.obj", 0, ""},
    {"OBJ/testmixed.obj", 0, ""},
    {"OBJ/testpoints.obj", 0, ""},
    {"OFF/Cube.off", 0, ""},
    {"OFF/Wuson.off", 0, ""},
    {"OFF/invalid.off", 3, "a face indexes vertex 20 of 3"},
    {"PLY/Wuson.ply", 0, ""},
    {"PLY/cube.ply", 0, ""},
    {"PLY/cube_binary.ply", 0, ""},
    {"PLY/cube_uv.ply", 0, ""},
    {"PLY/float-color.ply", 0, ""},
    {"PLY/issue623.ply", 3, "a list length of 7.94 (the body does not match its header)"},
    {"PLY/points.ply", 0, ""},
    {"PLY/pond.0.ply", 3, "truncated: 69 bytes short of what its header declares"},
    {"STL/3DSMaxExport.STL", 0, ""},
    {"STL/Spider_ascii.stl", 0, ""},
    {"STL/Spider_binary.stl", 0, ""},
    {"STL/Wuson.stl", 0, ""},
    {"STL/sphereWithHole.stl", 0, ""},
    {"STL/triangle.stl", 0, ""},
    {"STL/triangle_with_empty_solid.stl", 0, ""},
    {"STL/triangle_with_two_solids.stl", 0, ""},
    {"glTF/BoxTextured-glTF-Binary/BoxTextured.glb", 3, "glTF 1.0 (GLB version 1)"},
    {"glTF/BoxTextured-glTF-Embedded/BoxTextured.gltf", 3, "glTF 1.0"},
    {"glTF/BoxTextured-glTF-MaterialsCommon/BoxTextured.gltf", 3, "glTF 1.0"},
    {"glTF/BoxTextured-glTF/BoxTextured.gltf", 3, "glTF 1.0"},
    {"glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", 3, "glTF 1.0 (asset.version the number 1)"},
    {"glTF/IncorrectVertexArrays/Cube_v1.gltf", 3, "glTF 1.0"},
    {"glTF/TwoBoxes/TwoBoxes.gltf", 3, "glTF 1.0"},
    {"glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 0, ""},
    {"glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 0, ""},
    {"glTF2/BoxTexcoords-glTF/boxTexcoords.gltf", 0, ""},
    {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 0, ""},
    {"glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 0, ""},
    {"glTF2/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", 0, ""},
    {"glTF2/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", 3, "requires KHR_technique_webgl, which solidkit does not decode"},
    {"glTF2/BoxTextured-glTF/BoxTextured.gltf", 0, ""},
    {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", 3, "infinite coordinates"},
    {"glTF2/ClearCoat-glTF/ClearCoatTest.gltf", 0, ""},
    {"glTF2/IncorrectVertexArrays/Cube.gltf", 0, ""},
    {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", 3, "indices past the primitive's vertices"},
    {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", 3, "an index past the primitive's vertices"},
    {"glTF2/MissingBin/BoxTextured.gltf", 3, "its external buffer BoxTextured0.bin is missing"},
    {"glTF2/RecursiveNodes/RecursiveNodes.gltf", 3, "a node is its own ancestor (nodes form trees)"},
    {"glTF2/SchemaFailures/sceneWrongType.gltf", 3, "`scene` is a string, not an index"},
    {"glTF2/TestNoRootNode/NoScene.gltf", 0, ""},
    {"glTF2/TestNoRootNode/SceneWithoutNodes.gltf", 0, ""},
    {"glTF2/cameras/Cameras.gltf", 0, ""},
    {"glTF2/draco/2CylinderEngine.gltf", 3, "Draco-compressed (KHR_draco_mesh_compression), which solidkit does not decode"},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", 0, ""},
    {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", 0, ""},
    {"glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 0, ""},
    {"glTF2/issue_3269/texcoord_crash.gltf", 0, ""},
    {"glTF2/simple_skin/simple_skin.gltf", 0, ""},
    {"glTF2/textureTransform/TextureTransformTest.gltf", 0, ""},
    {"glTF2/wrongTypes/badArray.gltf", 3, "meshes[0].primitives is an object, not an array"},
    {"glTF2/wrongTypes/badExtension.gltf", 0, ""},
    {"glTF2/wrongTypes/badNumber.gltf", 0, ""},
    {"glTF2/wrongTypes/badObject.gltf", 0, ""},
    {"glTF2/wrongTypes/badString.gltf", 0, ""},
    {"glTF2/wrongTypes/badUint.gltf", 0, ""},
    {"invalid/OutOfMemory.off", 3, "declares 353,535,235,358 vertices, past the 2^31 index limit"},
    {"invalid/empty.obj", 3, "empty file"},
    {"invalid/empty.off", 3, "empty file"},
    {"invalid/empty.ply", 3, "empty file"},
    {"invalid/malformed.obj", 3, "a face has vertex index 0 (OBJ counts from 1)"},
    {"invalid/malformed2.obj", 0, ""},
};
// clang-format on

bool isMeshFile(const fs::path& p) {
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl" || ext == ".gltf" || ext == ".glb";
}

class Assimp : public Cli {};

TEST_F(Assimp, EveryModelIsReadOrRefusedAsTheTableSays) {
    if (!fs::exists(kModels)) GTEST_SKIP() << kModels << " is missing: scripts/setup installs assimp-testmodels";
    std::map<std::string, const Expected*> table;
    for (const Expected& e : kTable) table[e.file] = &e;

    std::vector<fs::path> files;
    for (const auto& f : fs::recursive_directory_iterator(kModels))
        if (f.is_regular_file() && isMeshFile(f.path())) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 90u) << "the package holds about 100 such files";

    size_t read = 0, refused = 0;
    for (const fs::path& path : files) {
        const std::string rel = fs::relative(path, kModels).string();
        const auto row = table.find(rel);
        const Result info = run("info " + quote(path.string()));
        EXPECT_TRUE(info.status == 0 || info.status == 3) << rel << " exits " << info.status << "\n" << info.err;
        if (row == table.end()) {
            ADD_FAILURE() << rel << " is not in the table (exit " << info.status << ": " << info.err << ")";
            continue;
        }
        EXPECT_EQ(info.status, row->second->exit) << rel << "\n" << info.err;
        table.erase(row);
        if (info.status != 0) {
            ++refused;
            continue;
        }
        ++read;
        const size_t triangles = info.json()["triangles"].get<size_t>();
        const size_t vertices = info.json()["vertices"].get<size_t>();
        // OBJ and GLB both hold triangles and points: read back, the output has
        // the same triangles (and, in OBJ, the same distinct positions). A file with no vertices at all (only
        // lines, an empty scene) is "nothing to write": exit 4, and no file.
        for (const char* ext : {"obj", "glb"}) {
            const fs::path out = dir_ / (std::string("out.") + ext);
            const Result to = run("convert " + quote(path.string()) + " -o " + quote(out.string()));
            if (vertices == 0) {
                EXPECT_EQ(to.status, 4) << rel << " -> " << ext << ": nothing to write\n" << to.err;
                EXPECT_FALSE(fs::exists(out)) << rel << " -> " << ext;
                continue;
            }
            ASSERT_EQ(to.status, 0) << rel << " -> " << ext << "\n" << to.err;
            const Result back = run("info " + quote(out.string()));
            ASSERT_EQ(back.status, 0) << rel << " -> " << ext << " read back\n" << back.err;
            EXPECT_EQ(back.json()["triangles"].get<size_t>(), triangles) << rel << " -> " << ext;
            // note: distinct positions, not vertex counts (the glTF writer gives each part its own
            // vertices), and in OBJ only: float32 in glTF can round two positions into one.
            if (std::string(ext) == "obj") {
                EXPECT_EQ(back.json()["positions_unique"], info.json()["positions_unique"])
                    << rel << " -> " << ext << ": the distinct positions the triangles use";
            }
            fs::remove(out);
        }
    }
    for (const auto& [file, e] : table) ADD_FAILURE() << file << " is in the table but not in the package";
    std::cout << "assimp-testmodels: " << read << " read, " << refused << " refused\n";
}

}  // namespace
