// OFF reader (Geomview Object File Format): solidkit's own, because OpenMesh 9
// parses OFF coordinates as float32.
//
// Header keyword `OFF` with the optional prefixes `ST`, `C`, `N`, `4`, `n` (the
// extra per-vertex values are skipped), then `nv nf ne` (on the header line or
// the next), then nv vertex lines and nf face lines `k i0 .. ik-1 [colour]`.
// `#` starts a comment. Indices are 0-based. Binary OFF is refused with a
// message (no tool in the corpus writes it). Before anything is allocated, the
// counts together are checked against the bytes after them (a vertex is at least
// three values, a face one, each value a digit and a separator). Faces of fewer
// than three corners (points, line segments) are skipped with a warning.
#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "io/polygons.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {
namespace {

// Next line that has something other than blanks and comments, without the comment.
std::string_view nextContentLine(LineCursor& cursor) {
    while (!cursor.atEnd()) {
        std::string_view line = cursor.next();
        const size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        if (!Tokens(line).empty()) return line;
    }
    return {};
}

// Throws Error{InvalidInput} "<name>: line N: <fact>; <fix>" for the line `cursor` is on.
[[noreturn]] void lineError(const LineCursor& cursor, const std::string& name, const std::string& fact,
                            const std::string& fix) {
    fail(name, "line " + std::to_string(cursor.lineNumber()) + ": " + fact, fix);
}

// The header's counts, checked against the bytes that follow them.
struct OffCounts {
    int64_t vertices = 0;
    int64_t faces = 0;
    uint64_t bytes_left = 0;  // the bytes after the counts' line
};

// The keyword line and the counts `nv nf ne` (on the keyword's line or the next
// content line). Refuses binary, 4- and n-dimensional OFF, and counts the rest of
// the file cannot hold, before anything is allocated for them.
OffCounts readOffHeader(std::string_view bytes, LineCursor& cursor, const std::string& name) {
    std::string_view line = nextContentLine(cursor);
    Tokens header(line);
    std::string_view keyword = header.next();
    const bool has_keyword = keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF";
    if (!has_keyword) {
        int64_t probe = 0;
        if (!parseInteger(keyword, probe))
            fail(name, "does not start with an OFF header (found " + quoted(keyword) + ")",
                 "is this an OFF file? The first line should be 'OFF'");
    }
    if (has_keyword && keyword.find('4') != std::string_view::npos)
        fail(name, "is a 4-dimensional OFF (" + quoted(keyword) + ")", "solidkit reads 3D meshes only");
    if (has_keyword && keyword.substr(0, keyword.size() - 3).find('n') != std::string_view::npos)
        fail(name, "is an n-dimensional OFF (" + quoted(keyword) + ")", "solidkit reads 3D meshes only");

    // The counts follow the keyword on the same line, or on the next content line.
    Tokens counts = has_keyword ? header : Tokens(line);
    if (has_keyword) {
        std::string_view after = header.next();
        if (after == "BINARY") fail(name, "is a binary OFF", "convert it to ASCII OFF, or to PLY");
        if (after.empty()) {
            line = nextContentLine(cursor);
            counts = Tokens(line);
        } else {
            counts = Tokens(std::string_view(after.data(), static_cast<size_t>(line.data() + line.size() - after.data())));
        }
    }
    int64_t nv = -1, nf = -1;
    if (!parseInteger(counts.next(), nv) || !parseInteger(counts.next(), nf) || nv < 0 || nf < 0)
        lineError(cursor, name, "expected the counts 'vertices faces edges'", "check the header");
    checkIndexLimit(static_cast<uint64_t>(nv), "vertices", name);
    checkIndexLimit(static_cast<uint64_t>(nf), "faces", name);
    // Reject counts the file cannot hold before allocating for them: every value
    // takes a digit and a separator (the file's last value may lack the
    // separator), a vertex three values, a face its corner count at least.
    // note: the counts are at most 2^31 - 1, so these sums cannot overflow.
    const uint64_t left = static_cast<uint64_t>(bytes.data() + bytes.size() - cursor.position());
    const uint64_t need = 6 * static_cast<uint64_t>(nv) + 2 * static_cast<uint64_t>(nf);
    if (need > left + 1)
        lineError(cursor, name,
                  "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                      " faces, more than the file holds: they need at least " + std::to_string(need - 1) +
                      " bytes of text (6 a vertex, 2 a face), and " + std::to_string(left) + " follow",
                  "the file is truncated or its header is wrong");
    return {nv, nf, left};
}

// `nv` vertex lines `x y z [...]` into `mesh.positions`.
void readOffVertices(LineCursor& cursor, int64_t nv, const std::string& name, Mesh& mesh) {
    mesh.positions.reserve(static_cast<size_t>(nv));
    for (int64_t i = 0; i < nv; ++i) {
        const std::string_view line = nextContentLine(cursor);
        if (line.empty())
            fail(name, "ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices",
                 "the file is truncated or its header is wrong");
        Tokens tokens(line);
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
            const std::string_view t = tokens.next();
            double value = 0;
            if (t.empty()) lineError(cursor, name, "vertex has fewer than 3 coordinates", "give x y z");
            if (!parseDouble(t, value))
                lineError(cursor, name, "vertex has " + quoted(t) + ", not a number", "fix the line");
            if (!std::isfinite(value))
                lineError(cursor, name, "vertex has a NaN or infinite coordinate", "fix or remove that vertex");
            p[k] = value;
        }
        mesh.positions.push_back(p);
    }
}

// The face lines `k i0 .. ik-1 [colour]` into `soup`, each index below the
// header's `counts.vertices`; returns how many faces had fewer than three corners
// (skipped).
size_t readOffFaces(LineCursor& cursor, const OffCounts& counts, const std::string& name, PolygonSoup& soup) {
    const int64_t nv = counts.vertices, nf = counts.faces;
    // note: a face "3 a b c" takes 8 bytes of text and 12 here: bounded by the file.
    soup.corners.reserve(std::min(static_cast<size_t>(nf) * 3, static_cast<size_t>(counts.bytes_left / 2)));
    soup.offsets.reserve(static_cast<size_t>(nf) + 1);
    size_t short_faces = 0;
    for (int64_t f = 0; f < nf; ++f) {
        const std::string_view line = nextContentLine(cursor);
        if (line.empty())
            fail(name, "ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces",
                 "the file is truncated or its header is wrong");
        Tokens tokens(line);
        int64_t k = 0;
        const std::string_view kt = tokens.next();
        if (!parseInteger(kt, k))
            lineError(cursor, name, "face starts with " + quoted(kt) + ", not a corner count", "fix the line");
        if (k < 0)
            lineError(cursor, name, "face has " + std::to_string(k) + " corners",
                      "give a corner count of three or more");
        const size_t first = soup.corners.size();
        for (int64_t c = 0; c < k; ++c) {
            const std::string_view t = tokens.next();
            int64_t v = 0;
            if (t.empty())
                lineError(cursor, name,
                          "face declares " + std::to_string(k) + " corners but lists " + std::to_string(c),
                          "fix the line");
            if (!parseInteger(t, v))
                lineError(cursor, name, "face has " + quoted(t) + ", not a vertex index", "fix the line");
            if (v < 0 || v >= nv)
                lineError(cursor, name,
                          "face indexes vertex " + std::to_string(v) + " but the file has " + std::to_string(nv) +
                              " (0-based)",
                          "fix the index");
            soup.addCorner(static_cast<uint32_t>(v));
        }
        if (k < 3) {
            // note: a point or a line segment, not a surface: skipped and counted,
            // as OBJ's one- and two-corner `f` lines are.
            soup.corners.resize(first);
            ++short_faces;
            continue;
        }
        soup.endFace();
    }
    return short_faces;
}

}  // namespace

ReadResult readOff(std::string_view file, const std::string& name) {
    const std::string_view bytes = textOf(file, name);
    LineCursor cursor(bytes);
    const OffCounts counts = readOffHeader(bytes, cursor, name);

    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "ascii";
    Mesh& mesh = result.mesh;
    readOffVertices(cursor, counts.vertices, name, mesh);
    result.report.file_vertices = mesh.positions.size();

    PolygonSoup soup;
    const size_t short_faces = readOffFaces(cursor, counts, name, soup);
    if (short_faces > 0)
        result.report.warnings.push_back("skipped " + std::to_string(short_faces) + " face" +
                                         (short_faces == 1 ? "" : "s") +
                                         " with fewer than three corners (points or line segments): solidkit reads surfaces");
    triangulateInto(soup, {}, mesh, result.report);
    return result;
}

}  // namespace solidkit::io::detail
