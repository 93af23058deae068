// STL reader: solidkit's own, for both encodings.
//
// note: measured with Debian's OpenMesh 9.0, even through an importer: its
// binary STL reader drops every triangle with two equal corners (a file of 2
// triangles, one degenerate, reads as 1), and its ASCII reader rounds the text
// to float32. Neither is lossless, so both are read here; binary records are
// float32 and widen to double exactly, ASCII numbers go through std::from_chars.
//
// Binary or ASCII: a file whose size is exactly 84 + 50 × (the triangle count at
// byte 80) is binary, even when it starts with "solid" (many exporters write
// that); otherwise a file starting with "solid" whose first 512 bytes are text
// is ASCII; anything else is a truncated or padded binary file, reported with
// the size its header declares (readMesh checks this from the first bytes,
// before reading the rest of a large file).
//
// STL has no shared vertices: every corner is written out. Corners with exactly
// the same coordinates (bit for bit) become one vertex, which loses nothing; each
// `solid NAME ... endsolid` block of an ASCII file becomes a part.
#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "core/base/error.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {
namespace {

struct BitKey {
    uint64_t x, y, z;
    bool operator==(const BitKey&) const = default;
};
struct BitHash {
    size_t operator()(const BitKey& k) const noexcept {
        uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= k.y * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= k.z * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        return static_cast<size_t>(h);
    }
};

uint64_t bitsOf(double v) {
    uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

class CornerMerger {
public:
    CornerMerger(Mesh& mesh, size_t expected_vertices, const std::string& name) : mesh_(mesh), name_(name) {
        index_.reserve(expected_vertices);
    }
    uint32_t add(Vec3 p) {
        auto [it, inserted] = index_.emplace(BitKey{bitsOf(p.x), bitsOf(p.y), bitsOf(p.z)},
                                             static_cast<uint32_t>(mesh_.positions.size()));
        if (inserted) {
            // note: up to three vertices a triangle: a count of triangles under the
            // limit does not bound the vertices.
            if (mesh_.positions.size() == kMaxMeshElements) checkIndexLimit(kMaxMeshElements + 1, "vertices", name_);
            mesh_.positions.push_back(p);
        }
        return it->second;
    }

private:
    Mesh& mesh_;
    const std::string& name_;
    std::unordered_map<BitKey, uint32_t, BitHash> index_;
};

ReadResult readAsciiStl(std::string_view bytes, const std::string& name) {
    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "ascii";
    Mesh& mesh = result.mesh;
    CornerMerger merger(mesh, bytes.size() / 500, name);  // an ASCII facet is ~250 bytes, a closed mesh has ~1 vertex per 2 facets
    LineCursor cursor(bytes);
    auto lineError = [&](const std::string& fact, const std::string& fix) {
        fail(name, "line " + std::to_string(cursor.lineNumber()) + ": " + fact, fix);
    };

    std::vector<std::string> solids;
    bool in_solid = false, in_facet = false;
    uint32_t corner[3] = {0, 0, 0};
    int corners = 0;
    size_t corner_count = 0;
    while (!cursor.atEnd()) {
        Tokens tokens(cursor.next());
        const std::string_view keyword = tokens.next();
        if (keyword.empty()) continue;
        if (keyword == "vertex") {
            if (!in_facet) lineError("'vertex' outside a facet", "check the file");
            if (corners == 3) lineError("facet has more than three vertices", "STL facets are triangles");
            Vec3 p;
            for (int k = 0; k < 3; ++k) {
                const std::string_view t = tokens.next();
                double v = 0;
                if (!parseDouble(t, v)) lineError("vertex has " + quoted(t) + ", not a number", "give x y z");
                if (!std::isfinite(v)) lineError("vertex has a NaN or infinite coordinate", "fix the facet");
                p[k] = v;
            }
            corner[corners++] = merger.add(p);
            ++corner_count;
        } else if (keyword == "facet") {
            if (!in_solid) lineError("'facet' outside a solid", "check the file");
            in_facet = true;
            corners = 0;
        } else if (keyword == "endfacet") {
            if (corners != 3) lineError("facet has " + std::to_string(corners) + " vertices", "STL facets have three");
            if (mesh.triangles.size() == kMaxMeshElements) checkIndexLimit(kMaxMeshElements + 1, "triangles", name);
            mesh.triangles.push_back({corner[0], corner[1], corner[2]});
            mesh.triangle_parts.push_back(static_cast<uint32_t>(solids.size() - 1));
            in_facet = false;
        } else if (keyword == "solid") {
            if (in_solid) lineError("'solid' inside another solid", "close it with 'endsolid' first");
            checkIndexLimit(solids.size() + 1, "solids", name);  // part ids are uint32_t
            solids.emplace_back(tokens.rest());
            in_solid = true;
        } else if (keyword == "endsolid") {
            if (in_facet) lineError("'endsolid' inside a facet", "the facet is not closed");
            in_solid = false;
        } else if (keyword == "outer" || keyword == "endloop") {
            // loop markers carry nothing
        } else {
            lineError("unexpected " + quoted(keyword), "is this an ASCII STL file?");
        }
    }
    if (in_facet) fail(name, "ends inside a facet", "the file is truncated");
    if (solids.empty()) fail(name, "has no 'solid'", "is this an STL file?");
    result.report.file_vertices = corner_count;
    result.report.polygons = mesh.triangles.size();
    if (solids.size() > 1) {
        for (size_t i = 0; i < solids.size(); ++i)
            mesh.parts.push_back(Part{solids[i].empty() ? "solid" + std::to_string(i) : solids[i]});
    } else {
        mesh.triangle_parts.clear();
    }
    return result;
}

ReadResult readBinaryStl(std::string_view bytes, uint32_t count, const std::string& name) {
    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = "binary";
    result.report.file_vertices = 3ull * count;
    result.report.polygons = count;
    Mesh& mesh = result.mesh;
    mesh.triangles.reserve(count);
    mesh.positions.reserve(count / 2 + 3);  // closed meshes have about half as many vertices as triangles
    CornerMerger merger(mesh, count / 2 + 3, name);
    const char* record = bytes.data() + 84;
    for (uint32_t t = 0; t < count; ++t, record += 50) {
        float c[9];
        std::memcpy(c, record + 12, sizeof c);  // skip the facet normal; the attribute count is ignored
        Triangle tri;
        for (int k = 0; k < 3; ++k) {
            const Vec3 p{c[3 * k], c[3 * k + 1], c[3 * k + 2]};
            if (!isFinite(p))
                fail(name, "triangle " + std::to_string(t) + " has a NaN or infinite coordinate", "fix or remove that facet");
            tri[k] = merger.add(p);
        }
        mesh.triangles.push_back(tri);
    }
    return result;
}

}  // namespace

namespace {

// A head that has a byte no text has (a control character other than blanks and
// line ends): binary STL, whatever its first five bytes say.
bool hasBinaryBytes(std::string_view head) {
    return std::any_of(head.begin(), head.end(), [](char ch) {
        const auto c = static_cast<unsigned char>(ch);
        return (c < 32 && !isBlank(ch) && c != '\n') || c == 127;
    });
}

enum class StlKind { Binary, Ascii };

// What readStl reads a file as, from its first kStlHeadBytes bytes (`head`) and
// its size; throws for a file that is neither (see the top of this file).
StlKind classify(std::string_view head, uint64_t size, const std::string& name) {
    head = head.substr(0, kStlHeadBytes);
    uint32_t n = 0;
    if (size >= 84 && head.size() >= 84) {
        std::memcpy(&n, head.data() + 80, 4);  // little-endian on every platform solidkit builds for
        if (84 + 50ull * n == size) return StlKind::Binary;
    }
    const std::string_view text = textOf(head, name);  // refuses UTF-16 and UTF-32
    const bool ascii = text.substr(0, 5) == "solid" && !hasBinaryBytes(text);
    if (ascii) return StlKind::Ascii;
    if (size < 84)
        fail(name, "is too short for a binary STL (" + std::to_string(size) + " bytes) and is not ASCII STL",
             "the file is truncated or not STL");
    const uint64_t declared = 84 + 50ull * n;
    if (size < declared)
        fail(name,
             "ends after " + std::to_string(size) + " bytes, " + std::to_string(declared - size) +
                 " bytes short of the 84 + 50 × " + std::to_string(n) + " its header declares",
             "the file is truncated");
    fail(name,
         "has " + std::to_string(size) + " bytes, but its header declares " + std::to_string(n) + " triangle" +
             (n == 1 ? "" : "s") + ": 84 + 50 × " + std::to_string(n) + " = " + std::to_string(declared) + " bytes",
         "the file is corrupt or not a binary STL");
}

}  // namespace

void checkStlSize(std::string_view head, uint64_t file_size, const std::string& name) { classify(head, file_size, name); }

ReadResult readStl(std::string_view bytes, const std::string& name) {
    if (classify(bytes, bytes.size(), name) == StlKind::Binary) {
        uint32_t n = 0;
        std::memcpy(&n, bytes.data() + 80, 4);
        checkIndexLimit(n, "triangles", name);
        return readBinaryStl(bytes, n, name);
    }
    return readAsciiStl(textOf(bytes, name), name);
}

}  // namespace solidkit::io::detail
