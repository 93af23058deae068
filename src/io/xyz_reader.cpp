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
#include <charconv>
#include <cmath>

#include "core/error.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {
namespace {

// parseDouble refuses both "abc" and "1e999"; only the message tells them apart.
bool outOfRange(std::string_view token) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
    double ignored = 0;
    const auto [ptr, ec] = std::from_chars(b, e, ignored);
    return ec == std::errc::result_out_of_range && ptr == e;
}

}  // namespace

ReadResult readXyz(std::string_view bytes, const std::string& name) {
    LineCursor cursor(bytes);
    auto lineError = [&](const std::string& fact, const std::string& fix) {
        fail(name, "line " + std::to_string(cursor.lineNumber()) + ": " + fact, fix);
    };

    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "ascii";
    std::vector<Vec3>& positions = result.mesh.positions;
    while (!cursor.atEnd()) {
        Tokens tokens(cursor.next());
        std::string_view token[3];
        token[0] = tokens.next();
        if (token[0].empty() || token[0][0] == '#') continue;
        token[1] = tokens.next();
        token[2] = tokens.next();
        size_t found = token[2].empty() ? (token[1].empty() ? 1 : 2) : 3;
        while (!tokens.next().empty()) ++found;
        if (found != 3)
            lineError("expected three numbers x y z, found " + std::to_string(found),
                      found < 3 ? "give x y z" : "keep x y z only: solidkit reads no extra columns (colours, normals)");
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
            if (!parseDouble(token[k], p[k])) {
                if (outOfRange(token[k]))
                    lineError("point has " + quoted(token[k]) + ", outside the range of a double", "fix the line");
                lineError("point has " + quoted(token[k]) + ", not a number", "fix the line");
            }
            if (!std::isfinite(p[k]))
                lineError("point has a NaN or infinite value " + quoted(token[k]), "fix or remove that line");
        }
        positions.push_back(p);
    }
    if (positions.empty())
        fail(name, "has no points (only blank or comment lines)", "an .xyz file holds one 'x y z' line per point");
    result.report.file_vertices = positions.size();
    return result;
}

}  // namespace solidkit::io::detail
