#include "convex_output.h"

namespace solidkit::cli {

io::WriteOptions convexWriteOptions(const std::string& output, const std::string& output_format, bool ascii, bool polygons) {
    io::WriteOptions write = meshWriteOptions(output, output_format, ascii);
    const io::Format f = *write.format;
    if (polygons && f != io::Format::Obj && f != io::Format::Off && f != io::Format::Ply)
        throw Error(Errc::Usage, output + ": " + std::string(io::formatName(f)) +
                                     " holds triangles only; write OBJ, OFF or PLY for polygon faces, or leave out --polygons");
    return write;
}

io::WriteReport writeConvex(const ConvexPolyhedron& c, const std::string& output, const io::WriteOptions& options, bool polygons) {
    io::WriteReport written;
    if (polygons) {
        written = io::writePolygonMesh(c.boundary, output, options);
    } else {
        Mesh mesh;
        mesh.positions = c.vertices();
        mesh.triangles = triangulateFaces(c.boundary);
        written = io::writeMesh(mesh, output, options);
    }
    printWarnings(written.warnings);
    return written;
}

io::Json convexOutputJson(const std::string& output, const io::WriteReport& written, bool polygons) {
    return io::Json{{"path", output}, {"format", io::formatName(written.format)},
                    {"encoding", written.encoding}, {"faces", polygons ? "polygons" : "triangles"}};
}

}  // namespace solidkit::cli
