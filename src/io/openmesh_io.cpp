// Binary STL through OpenMesh: what solidkit reports about the write, and the
// call into the OpenMesh module (openmesh_plugin.cpp), loaded on the first
// binary STL a run writes (core/base/plugin.h says why).
#include <string>

#include "core/base/error.h"
#include "core/base/plugin.h"
#include "io/openmesh_stl.h"
#include "io/readers.h"

namespace solidkit::io::detail {

static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(uint32_t),
              "the module reads the mesh's positions and triangles as flat arrays");

std::string writeWithOpenMesh(const Mesh& mesh, Format format, const WriteOptions&, WriteReport& report) {
    if (format != Format::Stl) throw Error(Errc::Internal, "OpenMesh writes binary STL only in solidkit");
    report.encoding = "binary";
    if (mesh.hasUvs()) report.dropped.push_back("uvs");
    if (mesh.hasNormals()) report.dropped.push_back("normals");
    if (mesh.hasSkin()) report.dropped.push_back("skin (joints, weights)");
    if (mesh.hasParts() && mesh.parts.size() > 1) report.dropped.push_back("parts");
    if (roundsInFloat32(mesh))
        report.warnings.push_back("binary STL stores float32: coordinates were rounded (write --ascii STL to keep them)");

    const auto write = reinterpret_cast<WriteStlFunction>(pluginSymbol(kOpenMeshModule, kOpenMeshEntry));
    const StlSurface surface{mesh.positions.empty() ? nullptr : &mesh.positions[0].x, mesh.positions.size(),
                             mesh.triangles.empty() ? nullptr : mesh.triangles[0].data(), mesh.triangles.size()};
    std::string bytes(binaryStlBytes(mesh.triangles.size()), '\0');
    const long written = write(&surface, bytes.data(), bytes.size());
    if (written != static_cast<long>(bytes.size()))
        throw Error(Errc::OutputFailed, "OpenMesh could not encode the mesh as binary STL");
    return bytes;
}

}  // namespace solidkit::io::detail
