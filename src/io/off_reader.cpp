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
#include <optional>
#include <vector>

#include "core/base/parallel.h"

#include "core/base/error.h"
#include "io/huge_pages.h"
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

// The body after the header, cut at line ends into ranges parsed at once,
// on every core (as the OBJ reader's; TextSplit): the records (content
// lines: something besides blanks and a `#` comment) are the nv vertices,
// then the nf faces, then anything, which is ignored. A first pass counts
// each range's records and lines, so that each range then knows the index of
// its first record (a vertex goes straight to its slot) and its first line
// (for messages); each range keeps its own faces and its first error, and
// the ranges are joined in file order, so the mesh and the error are those
// of a reader of one line after another (tests/io/formats_test.cpp cuts
// files at every line).
struct OffFailure {
    size_t line;  // in the file
    std::string fact, fix;
};

struct OffRange {
    std::string_view text;
    size_t records = 0, lines = 0;                    // first pass (every range but the last)
    size_t seen = 0;                                  // records parsed, up to the last face
    size_t first_record = 0, first_line = 0;          // of the text before it
    PolygonSoup faces;                                // its faces' corners (every face, short ones left out)
    std::vector<uint32_t> sizes;                      // each kept face's corner count
    size_t short_faces = 0;
    std::optional<OffFailure> failure;
};

// Whether a line is a record: its first non-blank character is there and
// is not `#` (then the part before any `#` is not all blanks).
bool isRecord(std::string_view line) {
    size_t i = 0;
    while (i < line.size() && isBlank(line[i])) ++i;
    return i < line.size() && line[i] != '#';
}

// A record's content: the part before a `#`.
std::string_view content(std::string_view line) {
    const size_t hash = line.find('#');
    return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// Thrown inside a range's parse at its first error (caught by parseRange).
struct OffRangeError {};

class OffRangeParser {
public:
    OffRangeParser(OffRange& r, const OffCounts& counts, Mesh& mesh) : r_(r), counts_(counts), mesh_(mesh) {}

    // `faces`: at most how many of the range's records are faces.
    void parse(size_t faces) {
        LineCursor cursor(r_.text);
        size_t record = r_.first_record;
        const auto nv = static_cast<size_t>(counts_.vertices), end = nv + static_cast<size_t>(counts_.faces);
        // note: a face "3 a b c" takes 8 bytes of text and 12 here: bounded by the text.
        r_.faces.corners.reserve(std::min(3 * faces, r_.text.size() / 2));
        r_.faces.offsets.reserve(faces + 1);
        try {
            // The vertices, then the faces: a loop each, no test of which a record is.
            const size_t vertices_end = std::min(nv, end);
            while (record < vertices_end && !cursor.atEnd()) {
                const std::string_view line = cursor.next();
                if (!isRecord(line)) continue;
                line_ = r_.first_line + cursor.lineNumber();
                vertex(content(line), record++);
            }
            while (record < end && !cursor.atEnd()) {
                const std::string_view line = cursor.next();
                if (!isRecord(line)) continue;
                line_ = r_.first_line + cursor.lineNumber();
                face(content(line));
                ++record;
            }
        } catch (const OffRangeError&) {
            return;  // the range's failure is the error: what it saw counts no more
        }
        r_.seen = record - r_.first_record;
    }

private:
    [[noreturn]] void lineError(std::string fact, std::string fix) {
        r_.failure = OffFailure{line_, std::move(fact), std::move(fix)};
        throw OffRangeError{};
    }

    [[gnu::always_inline]] void vertex(std::string_view line, size_t index) {
        Tokens tokens(line);
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
            const std::string_view t = tokens.next();
            double value = 0;
            if (t.empty()) lineError("vertex has fewer than 3 coordinates", "give x y z");
            if (!parseDouble(t, value)) lineError("vertex has " + quoted(t) + ", not a number", "fix the line");
            if (!std::isfinite(value)) lineError("vertex has a NaN or infinite coordinate", "fix or remove that vertex");
            p[k] = value;
        }
        mesh_.positions[index] = p;
    }

    // `k i0 .. ik-1 [colour]`, each index below the vertex count.
    void face(std::string_view line) {
        const int64_t nv = counts_.vertices;
        Tokens tokens(line);
        int64_t k = 0;
        const std::string_view kt = tokens.next();
        if (!parseInteger(kt, k)) lineError("face starts with " + quoted(kt) + ", not a corner count", "fix the line");
        if (k < 0) lineError("face has " + std::to_string(k) + " corners", "give a corner count of three or more");
        PolygonSoup& soup = r_.faces;
        const size_t first = soup.corners.size();
        for (int64_t c = 0; c < k; ++c) {
            const std::string_view t = tokens.next();
            int64_t v = 0;
            if (t.empty())
                lineError("face declares " + std::to_string(k) + " corners but lists " + std::to_string(c), "fix the line");
            if (!parseInteger(t, v)) lineError("face has " + quoted(t) + ", not a vertex index", "fix the line");
            if (v < 0 || v >= nv)
                lineError("face indexes vertex " + std::to_string(v) + " but the file has " + std::to_string(nv) +
                              " (0-based)",
                          "fix the index");
            soup.addCorner(static_cast<uint32_t>(v));
        }
        if (k < 3) {
            // note: a point or a line segment, not a surface: skipped and counted,
            // as OBJ's one- and two-corner `f` lines are.
            soup.corners.resize(first);
            ++r_.short_faces;
            return;
        }
        soup.endFace();
    }

    OffRange& r_;
    const OffCounts& counts_;
    Mesh& mesh_;
    size_t line_ = 0;
};

void warnShortFaces(size_t short_faces, ReadReport& report) {
    if (short_faces > 0)
        report.warnings.push_back("skipped " + std::to_string(short_faces) + " face" + (short_faces == 1 ? "" : "s") +
                                  " with fewer than three corners (points or line segments): solidkit reads surfaces");
}

std::vector<OffRange> cutOff(std::string_view text, const TextSplit& split) {
    const size_t ranges = rangeCount(text.size(), split);
    std::vector<OffRange> out;
    size_t begin = 0;
    for (size_t k = 1; k <= ranges && begin < text.size(); ++k) {
        size_t end = k == ranges ? text.size() : text.size() * k / ranges;
        if (end <= begin) continue;
        if (k < ranges) {
            const size_t nl = text.find('\n', end - 1);
            end = nl == std::string_view::npos ? text.size() : nl + 1;
        }
        OffRange r;
        r.text = text.substr(begin, end - begin);
        out.push_back(std::move(r));
        begin = end;
    }
    if (out.empty()) out.emplace_back();  // no body: one empty range
    return out;
}

}  // namespace

ReadResult readOff(std::string_view file, const std::string& name, const TextSplit& split) {
    const std::string_view bytes = textOf(file, name);
    LineCursor cursor(bytes);
    const OffCounts counts = readOffHeader(bytes, cursor, name);
    const size_t header_lines = cursor.lineNumber();
    const std::string_view body = bytes.substr(static_cast<size_t>(cursor.position() - bytes.data()));

    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "ascii";
    Mesh& mesh = result.mesh;
    const auto nv = static_cast<size_t>(counts.vertices), nf = static_cast<size_t>(counts.faces);

    std::vector<OffRange> ranges = cutOff(body, split);
    // The last range's records and lines are nobody's start: not counted
    // (one range, one pass).
    parallelChunks(ranges.size() - 1, 1, split.threads, [&](size_t k, size_t) {
        LineCursor lines(ranges[k].text);
        while (!lines.atEnd()) ranges[k].records += isRecord(lines.next());
        ranges[k].lines = lines.lineNumber();
    });
    for (size_t k = 1, lines = header_lines; k < ranges.size() + 1; ++k) {
        OffRange& r = ranges[k - 1];
        r.first_line = lines;
        lines += r.lines;
        if (k < ranges.size()) ranges[k].first_record = r.first_record + r.records;
    }
    // note: the header's check bounds nv by the file's bytes.
    reserveHuge(mesh.positions, nv);
    mesh.positions.resize(nv);
    parallelChunks(ranges.size(), 1, split.threads, [&](size_t k, size_t) {
        const OffRange& r = ranges[k];
        if (r.first_record >= nv + nf) return;
        // The range's records that are faces, at most (the last range's are not counted).
        const size_t to = k + 1 < ranges.size() ? r.first_record + r.records : nv + nf;
        const size_t faces = to > nv ? std::min(to, nv + nf) - std::max(r.first_record, nv) : 0;
        OffRangeParser(ranges[k], counts, mesh).parse(faces);
    });
    size_t records = 0;
    for (const OffRange& r : ranges) {
        if (r.failure) fail(name, "line " + std::to_string(r.failure->line) + ": " + r.failure->fact, r.failure->fix);
        records += r.seen;
    }
    if (records < nv)
        fail(name, "ends after " + std::to_string(records) + " of " + std::to_string(nv) + " vertices",
             "the file is truncated or its header is wrong");
    if (records < nv + nf)
        fail(name, "ends after " + std::to_string(records - nv) + " of " + std::to_string(nf) + " faces",
             "the file is truncated or its header is wrong");
    result.report.file_vertices = mesh.positions.size();

    // The ranges' faces in file order (one range's as they are).
    PolygonSoup soup;
    if (ranges.size() == 1) {
        soup = std::move(ranges.front().faces);
        warnShortFaces(ranges.front().short_faces, result.report);
        triangulateInto(soup, {}, mesh, result.report);
        return result;
    }
    size_t corners = 0, faces = 0, short_faces = 0;
    for (const OffRange& r : ranges) corners += r.faces.corners.size(), faces += r.faces.faces(), short_faces += r.short_faces;
    soup.corners.resize(corners);
    soup.offsets.resize(faces + 1);
    for (size_t k = 0, c = 0, f = 0; k < ranges.size(); ++k) {
        const PolygonSoup& part = ranges[k].faces;
        std::copy(part.corners.begin(), part.corners.end(), soup.corners.begin() + static_cast<std::ptrdiff_t>(c));
        for (size_t i = 1; i < part.offsets.size(); ++i) soup.offsets[f + i] = c + part.offsets[i];
        c += part.corners.size();
        f += part.faces();
        ranges[k].faces = {};
    }
    warnShortFaces(short_faces, result.report);
    triangulateInto(soup, {}, mesh, result.report);
    return result;
}

}  // namespace solidkit::io::detail
