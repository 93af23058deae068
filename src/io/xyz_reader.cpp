// XYZ point-cloud reader: one point per line, `x y z`, separated by spaces or tabs.
//
// There is no standard for .xyz; scanners and tools (CloudCompare, MeshLab, PDAL)
// agree on little beyond three numbers per line, and many add per-point colours
// or normals after them. solidkit reads exactly three, because a fourth column
// it silently dropped would be data lost: a line with more (or fewer) is an
// error naming the line. Blank lines and lines whose first non-blank character
// is `#` are skipped; a trailing '\r' (CRLF files) is a blank.
//
// The result is a point cloud: positions and no triangles.
#include <cmath>

#include "core/base/error.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {

std::vector<Vec3> scanXyzPoints(std::string_view bytes, const std::string& name) {
    NumberLines<3> lines(textOf(bytes, name), name);
    std::vector<Vec3> points;
    while (lines.next()) {
        const size_t found = lines.count();
        if (found != 3)
            lines.fail(
                "expected three numbers x y z, found " + std::to_string(found),
                found < 3 ? "give x y z" : "keep x y z only: solidkit reads no extra columns (colours, normals)");
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
            p[k] = lines.number(static_cast<size_t>(k), "point");
            if (!std::isfinite(p[k]))
                lines.fail("point has a NaN or infinite value " + quoted(lines.token(static_cast<size_t>(k))),
                           "fix or remove that line");
        }
        checkIndexLimit(points.size() + 1, "points", name);
        points.push_back(p);
    }
    return points;
}

ReadResult readXyz(std::string_view bytes, const std::string& name) {
    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "ascii";
    result.mesh.positions = scanXyzPoints(bytes, name);
    if (result.mesh.positions.empty())
        fail(name, "has no points (only blank or comment lines)", "an .xyz file holds one 'x y z' line per point");
    result.report.file_vertices = result.mesh.positions.size();
    return result;
}

}  // namespace solidkit::io::detail
