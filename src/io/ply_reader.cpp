// PLY reader (Turk 1994): solidkit's own, for ASCII and both binary byte orders.
//
// note: OpenMesh 9 reads `property double` and ASCII text as float32, and, fed
// through an importer, fuzzing found headers on which its reader never returns
// (element counts in the billions with no properties: can_u_read loops). It is
// exact for float32 binary bodies, but a reader that can hang on bad input is
// not one solidkit can ship, so every PLY is read here.
//
// ASCII values are rounded to their declared type (a `property float` is float32).
// The parser reads any element layout: the `vertex` element's x y z (and nx
// ny nz, u v / s t / texture_u texture_v when present), the `face` element's
// vertex_indices / vertex_index list; every other element and property is
// skipped by its declared size. Before anything is allocated, the counts are
// checked together against the bytes of the body (every row at its smallest: the
// fixed sizes and list counts in binary, two bytes a value in ASCII), so a lying
// header is an error naming the bytes it lacks, not an allocation. Header lines
// that start with no keyword, and faces of fewer than three corners, are skipped
// with a warning.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "core/base/error.h"
#include "io/polygons.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {
namespace {

enum class Scalar { I8, U8, I16, U16, I32, U32, F32, F64 };

size_t sizeOf(Scalar s) {
    switch (s) {
        case Scalar::I8: case Scalar::U8: return 1;
        case Scalar::I16: case Scalar::U16: return 2;
        case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
        case Scalar::F64: return 8;
    }
    return 1;
}

std::optional<Scalar> parseScalar(std::string_view t) {
    if (t == "char" || t == "int8") return Scalar::I8;
    if (t == "uchar" || t == "uint8") return Scalar::U8;
    if (t == "short" || t == "int16") return Scalar::I16;
    if (t == "ushort" || t == "uint16") return Scalar::U16;
    if (t == "int" || t == "int32") return Scalar::I32;
    if (t == "uint" || t == "uint32") return Scalar::U32;
    if (t == "float" || t == "float32") return Scalar::F32;
    if (t == "double" || t == "float64") return Scalar::F64;
    return std::nullopt;
}

struct Property {
    std::string name;
    Scalar type = Scalar::F32;
    bool is_list = false;
    Scalar count_type = Scalar::U8;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Encoding { Ascii, BinaryLE, BinaryBE };

struct Header {
    Encoding encoding = Encoding::Ascii;
    std::vector<Element> elements;
    size_t body_offset = 0;
    size_t foreign_lines = 0;        // header lines that start with no PLY keyword, skipped
    size_t first_foreign_line = 0;   // 1-based
    std::string first_foreign_text;  // that line, quoted
};

std::string shortestText(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

bool isPrintableName(std::string_view s) {
    for (unsigned char c : s)
        if (c <= 32 || c >= 127) return false;
    return !s.empty();
}

Header parseHeader(std::string_view bytes, const std::string& name) {
    LineCursor cursor(bytes);
    auto lineError = [&](const std::string& fact, const std::string& fix) {
        fail(name, "header line " + std::to_string(cursor.lineNumber()) + ": " + fact, fix);
    };
    Tokens first(cursor.next());
    if (first.next() != "ply") fail(name, "does not start with 'ply'", "is this a PLY file?");
    Header header;
    bool have_format = false;
    while (true) {
        if (cursor.atEnd()) fail(name, "header has no 'end_header'", "the file is truncated or not PLY");
        const std::string_view line = cursor.next();
        Tokens tokens(line);
        const std::string_view keyword = tokens.next();
        if (keyword == "end_header") break;
        if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            const std::string_view f = tokens.next();
            if (f == "ascii") header.encoding = Encoding::Ascii;
            else if (f == "binary_little_endian") header.encoding = Encoding::BinaryLE;
            else if (f == "binary_big_endian") header.encoding = Encoding::BinaryBE;
            else lineError("unknown format " + quoted(f), "use ascii, binary_little_endian or binary_big_endian");
            const std::string_view version = tokens.next();
            if (version != "1.0") lineError("unknown PLY version " + quoted(version), "solidkit reads PLY 1.0");
            have_format = true;
        } else if (keyword == "element") {
            Element e;
            e.name = std::string(tokens.next());
            if (!parseInteger(tokens.next(), e.count)) lineError("element '" + e.name + "' has no valid count", "fix the header");
            if (!isPrintableName(e.name)) lineError("element name " + quoted(std::string_view(e.name)) + " is not printable", "fix the header");
            header.elements.push_back(std::move(e));
        } else if (keyword == "property") {
            if (header.elements.empty()) lineError("property before any element", "fix the header");
            Property p;
            std::string_view t = tokens.next();
            if (t == "list") {
                p.is_list = true;
                auto ct = parseScalar(tokens.next());
                auto it = parseScalar(tokens.next());
                if (!ct || !it) lineError("list property has an unknown type", "fix the header");
                p.count_type = *ct;
                p.type = *it;
            } else {
                auto st = parseScalar(t);
                if (!st) lineError("property has unknown type " + quoted(t), "fix the header");
                p.type = *st;
            }
            p.name = std::string(tokens.next());
            if (p.name.empty() || !isPrintableName(p.name)) lineError("property has no printable name", "fix the header");
            header.elements.back().properties.push_back(std::move(p));
        } else {
            // note: not a keyword (Blender 2.47 wrote "Created by Blender" without
            // `comment`): skipped with a warning, as assimp and trimesh do.
            if (header.foreign_lines++ == 0) {
                header.first_foreign_line = cursor.lineNumber();
                header.first_foreign_text = quoted(Tokens(line).rest());
            }
            continue;
        }
        if (!tokens.empty()) lineError("unexpected text after " + quoted(keyword), "fix the header");
    }
    if (!have_format) fail(name, "header has no 'format' line", "fix the header");
    header.body_offset = static_cast<size_t>(cursor.position() - bytes.data());
    return header;
}

// Where the vertex element's fields are; -1 when absent.
struct VertexLayout {
    int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, u = -1, v = -1;
};

VertexLayout layoutOf(const Element& vertex) {
    VertexLayout l;
    for (size_t i = 0; i < vertex.properties.size(); ++i) {
        const std::string& n = vertex.properties[i].name;
        if (vertex.properties[i].is_list) continue;
        const int k = static_cast<int>(i);
        if (n == "x") l.x = k;
        else if (n == "y") l.y = k;
        else if (n == "z") l.z = k;
        else if (n == "nx") l.nx = k;
        else if (n == "ny") l.ny = k;
        else if (n == "nz") l.nz = k;
        else if (n == "u" || n == "s" || n == "texture_u") l.u = k;
        else if (n == "v" || n == "t" || n == "texture_v") l.v = k;
    }
    return l;
}

int faceListOf(const Element& face) {
    for (size_t i = 0; i < face.properties.size(); ++i)
        if (face.properties[i].is_list && (face.properties[i].name == "vertex_indices" || face.properties[i].name == "vertex_index"))
            return static_cast<int>(i);
    return -1;
}

// The fewest bytes a row of `element` can take: in binary, each fixed property's
// size and each list's count (an empty list); in ASCII, two a value (a digit and
// a separator).
uint64_t minRowBytes(const Element& element, Encoding encoding) {
    uint64_t n = 0;
    for (const Property& p : element.properties)
        n += encoding == Encoding::Ascii ? 2 : sizeOf(p.is_list ? p.count_type : p.type);
    return n;
}

bool hasList(const Element& element) {
    return std::any_of(element.properties.begin(), element.properties.end(), [](const Property& p) { return p.is_list; });
}

// Refuses, before anything is allocated, a header whose elements cannot be
// limited by the file: more than kMaxMeshElements vertices or faces, rows with
// no properties, or rows that, all of them together at their smallest, need more
// bytes than the body has.
void checkHeaderAgainstBody(const Header& header, std::string_view bytes, const std::string& name) {
    for (const Element& e : header.elements) {
        if (e.count > 0 && e.properties.empty())
            fail(name, "element '" + e.name + "' has rows but no properties", "fix the header");
        if (e.name == "vertex") checkIndexLimit(e.count, "vertices", name);
        if (e.name == "face") checkIndexLimit(e.count, "faces", name);
    }
    const bool ascii = header.encoding == Encoding::Ascii;
    const uint64_t body = bytes.size() - header.body_offset;
    uint64_t need = 0;
    bool exact = !ascii;
    std::string terms;
    for (const Element& e : header.elements) {
        if (e.count == 0) continue;
        const uint64_t row = minRowBytes(e, header.encoding);
        if (e.count > (UINT64_MAX - need) / row)
            fail(name,
                 "header declares " + std::to_string(e.count) + " '" + e.name + "' rows of at least " +
                     std::to_string(row) + " bytes, more than any file holds",
                 "the header is wrong");
        need += e.count * row;
        exact = exact && !hasList(e);
        terms += ascii ? (terms.empty() ? "" : ", ") + std::to_string(e.count) + " '" + e.name + "' rows of " +
                             std::to_string(row / 2) + (row == 2 ? " value" : " values")
                       : " + " + std::to_string(e.count) + " × " + std::to_string(row);
    }
    // note: the last ASCII value of a file may end it without a separator.
    if (need <= body + (ascii ? 1 : 0)) return;
    if (ascii)
        fail(name,
             "header declares more than the file holds: " + terms + " need at least " + std::to_string(need - 1) +
                 " bytes of text (a digit and a separator a value), and " + std::to_string(body) + " follow the header",
             "the file is truncated, or its header is wrong");
    fail(name,
         "header declares more than the file holds: the file ends after " + std::to_string(bytes.size()) + " bytes, " +
             (exact ? "" : "at least ") + std::to_string(need - body) + " bytes short of the " +
             std::to_string(header.body_offset) + terms + " it declares" + (exact ? "" : " (every list empty)"),
         "the file is truncated");
}

// Values of one body, ASCII or binary, read in declaration order.
template <class T>
T load(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// The binary value of `type` at `p` (its bytes reversed first when `swap`), as a double.
inline double decode(Scalar type, const char* p, bool swap) {
    unsigned char b[8];
    const size_t n = sizeOf(type);
    std::memcpy(b, p, n);
    if (swap) std::reverse(b, b + n);
    switch (type) {
        case Scalar::I8: return static_cast<int8_t>(b[0]);
        case Scalar::U8: return b[0];
        case Scalar::I16: { int16_t v; std::memcpy(&v, b, 2); return v; }
        case Scalar::U16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
        case Scalar::I32: { int32_t v; std::memcpy(&v, b, 4); return v; }
        case Scalar::U32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
        case Scalar::F32: { float v; std::memcpy(&v, b, 4); return v; }
        case Scalar::F64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
}

class BodyReader {
public:
    BodyReader(std::string_view body, Encoding encoding, const std::string& name)
        : p_(body.data()), end_(body.data() + body.size()), encoding_(encoding), name_(name) {}

    // The next value as `type`; false at the end of the body (in binary, fewer
    // than sizeOf(type) bytes left). An ASCII token that is not a number is an
    // error naming `where()`, the row.
    template <class Where>
    bool read(Scalar type, const Where& where, double& out) {
        if (encoding_ == Encoding::Ascii) {
            if (!readText(where, out)) return false;
            // note: PLY is typed; the text of a `property float` is the float32
            // it was printed from, so it is rounded to float32 as declared.
            if (type == Scalar::F32) out = static_cast<double>(static_cast<float>(out));
            return true;
        }
        const size_t n = sizeOf(type);
        if (remaining() < n) return false;
        out = decode(type, p_, swapped());
        p_ += n;
        return true;
    }

    size_t remaining() const { return static_cast<size_t>(end_ - p_); }
    const char* position() const { return p_; }
    void skip(size_t n) { p_ += n; }  // n <= remaining()
    // Binary: the body's byte order is not the machine's.
    bool swapped() const { return (encoding_ == Encoding::BinaryBE) == (std::endian::native == std::endian::little); }
    // True when only blanks and line ends are left.
    bool onlyBlanksLeft() const {
        return std::all_of(p_, end_, [](char c) { return isBlank(c) || c == '\n'; });
    }

private:
    template <class Where>
    bool readText(const Where& where, double& out) {
        while (p_ < end_ && (isBlank(*p_) || *p_ == '\n')) ++p_;
        const char* start = p_;
        while (p_ < end_ && !isBlank(*p_) && *p_ != '\n') ++p_;
        const std::string_view token(start, static_cast<size_t>(p_ - start));
        if (token.empty()) return false;
        if (!parseDouble(token, out)) fail(name_, where() + " has " + notANumber(token), "fix the body");
        return true;
    }

    const char* p_;
    const char* end_;
    Encoding encoding_;
    const std::string& name_;
};

// Throws Error{InvalidInput} for a body of `body_bytes` bytes that ends inside
// row `r` of element `ei`: in ASCII, naming the row; in binary, naming how many
// bytes at least are missing: `missing` of the current value and list, the
// properties from `next_property` on, and the rest of the rows at their smallest.
[[noreturn]] void failTruncated(const Header& header, size_t ei, uint64_t r, uint64_t missing, size_t next_property,
                                size_t body_bytes, const std::string& name) {
    const Element& element = header.elements[ei];
    const std::string where = element.name + " " + std::to_string(r);
    if (header.encoding == Encoding::Ascii)
        fail(name,
             "ends inside " + where + " (its header declares " + std::to_string(element.count) + " '" + element.name +
                 "' rows)",
             "the file is truncated");
    for (size_t k = next_property; k < element.properties.size(); ++k) {
        const Property& q = element.properties[k];
        missing += sizeOf(q.is_list ? q.count_type : q.type);
    }
    missing += (element.count - r - 1) * minRowBytes(element, header.encoding);
    for (size_t later = ei + 1; later < header.elements.size(); ++later)
        missing += header.elements[later].count * minRowBytes(header.elements[later], header.encoding);
    fail(name,
         "ends after " + std::to_string(body_bytes) + " bytes, inside " + where + " of " +
             std::to_string(element.count) + ": at least " + std::to_string(missing) +
             " bytes short of what its header declares",
         "the file is truncated");
}

// Vertex `r`, whose values are `row`, appended to `mesh` with its normal and
// texture coordinates where the mesh keeps them.
void appendVertex(const std::vector<double>& row, const VertexLayout& layout, uint64_t r, const std::string& name,
                  Mesh& mesh) {
    const Vec3 p{row[layout.x], row[layout.y], row[layout.z]};
    if (!isFinite(p))
        fail(name, "vertex " + std::to_string(r) + " has a NaN or infinite coordinate", "fix or remove that vertex");
    mesh.positions.push_back(p);
    if (mesh.normals.capacity() > 0) mesh.normals.push_back({row[layout.nx], row[layout.ny], row[layout.nz]});
    // note: PLY's v axis points up, solidkit's (glTF's) down.
    if (mesh.uvs.capacity() > 0) mesh.uvs.push_back({row[layout.u], 1.0 - row[layout.v]});
}

// Binary records of `element` read in bulk, where their layout allows it:
// records of fixed size (no list: read in place, the vertex's coordinates
// and attributes picked out), or faces whose one property is their list of
// integer corner indices. Returns the first record it did not read; the
// general loop reads from there, so a record that breaks a rule (a short
// body, a NaN, an index out of range) is read, and reported, as it reads
// any record.
uint64_t readBinaryRecords(const Element& element, bool is_vertex, bool is_face, const VertexLayout& layout,
                           uint64_t vertex_count, BodyReader& body, Mesh& mesh, PolygonSoup& soup) {
    const bool swap = body.swapped();
    const std::vector<Property>& properties = element.properties;
    const bool fixed = std::none_of(properties.begin(), properties.end(), [](const Property& p) { return p.is_list; });
    if (fixed) {
        std::vector<size_t> offset(properties.size());
        size_t size = 0;
        for (size_t k = 0; k < properties.size(); ++k) offset[k] = std::exchange(size, size + sizeOf(properties[k].type));
        if (size == 0) return element.count;  // records of nothing
        if (body.remaining() / size < element.count) return 0;  // short: the general loop says where
        const auto count = static_cast<size_t>(element.count);
        const char* const records = body.position();
        size_t r = 0;
        if (is_vertex) {
            const auto value = [&](const char* record, int k) {
                return decode(properties[static_cast<size_t>(k)].type, record + offset[static_cast<size_t>(k)], swap);
            };
            const bool normals = mesh.normals.capacity() > 0, uvs = mesh.uvs.capacity() > 0;
            const auto type = [&](int k) { return properties[static_cast<size_t>(k)].type; };
            // note: the common layout, positions alone of one type in the machine's
            // byte order, loaded as they are (the same values decode gives).
            const auto plain = [&]<class T>(T) {
                const size_t ox = offset[static_cast<size_t>(layout.x)], oy = offset[static_cast<size_t>(layout.y)],
                             oz = offset[static_cast<size_t>(layout.z)];
                for (; r < count; ++r) {
                    const char* record = records + r * size;
                    const Vec3 p{static_cast<double>(load<T>(record + ox)), static_cast<double>(load<T>(record + oy)),
                                 static_cast<double>(load<T>(record + oz))};
                    if (!isFinite(p)) break;
                    mesh.positions.push_back(p);
                }
            };
            if (!swap && !normals && !uvs && type(layout.x) == type(layout.y) && type(layout.x) == type(layout.z)) {
                if (type(layout.x) == Scalar::F32) plain(float{});
                if (type(layout.x) == Scalar::F64) plain(double{});
            }
            for (; r < count; ++r) {
                const char* record = records + r * size;
                const Vec3 p{value(record, layout.x), value(record, layout.y), value(record, layout.z)};
                if (!isFinite(p)) break;
                mesh.positions.push_back(p);
                if (normals) mesh.normals.push_back({value(record, layout.nx), value(record, layout.ny), value(record, layout.nz)});
                // note: PLY's v axis points up, solidkit's (glTF's) down (as appendVertex).
                if (uvs) mesh.uvs.push_back({value(record, layout.u), 1.0 - value(record, layout.v)});
            }
        } else {
            r = count;  // nothing to keep from these records
        }
        body.skip(r * size);
        return r;
    }
    if (!is_face || properties.size() != 1) return 0;
    const Property& list = properties[0];
    if (list.type == Scalar::F32 || list.type == Scalar::F64) return 0;
    const size_t count_bytes = sizeOf(list.count_type), index_bytes = sizeOf(list.type);
    constexpr double kMostCorners = 64;  // beyond, the general loop
    uint64_t r = 0;
    const bool plain = !swap && list.count_type == Scalar::U8 && (list.type == Scalar::I32 || list.type == Scalar::U32) &&
                       vertex_count <= INT32_MAX;
    for (; r < element.count; ++r) {
        if (body.remaining() < count_bytes) break;
        const char* record = body.position();
        // note: the common layout, triangles as a uchar count and 32-bit indices in
        // the machine's byte order, loaded as they are.
        if (plain && static_cast<unsigned char>(*record) == 3 && body.remaining() >= 13) {
            uint32_t t[3];
            std::memcpy(t, record + 1, sizeof t);
            // An int32 index below zero is above 2^31 as uint32: out of range either way.
            if (t[0] < vertex_count && t[1] < vertex_count && t[2] < vertex_count) {
                soup.addCorner(t[0]);
                soup.addCorner(t[1]);
                soup.addCorner(t[2]);
                soup.endFace();
                body.skip(13);
                continue;
            }
        }
        const double n = decode(list.count_type, record, swap);
        if (!(n >= 3 && n <= kMostCorners && n == std::floor(n))) break;
        const auto corners = static_cast<size_t>(n);
        if (body.remaining() - count_bytes < corners * index_bytes) break;
        uint32_t index[64];
        bool valid = true;
        for (size_t i = 0; i < corners; ++i) {
            const double v = decode(list.type, record + count_bytes + i * index_bytes, swap);
            valid = valid && v >= 0 && v < static_cast<double>(vertex_count);
            index[i] = valid ? static_cast<uint32_t>(v) : 0;
        }
        if (!valid) break;
        for (size_t i = 0; i < corners; ++i) soup.addCorner(index[i]);
        soup.endFace();
        body.skip(count_bytes + corners * index_bytes);
    }
    return r;
}

ReadResult readPlyBody(std::string_view bytes, const Header& header, const std::string& name) {
    checkHeaderAgainstBody(header, bytes, name);
    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = header.encoding == Encoding::Ascii ? "ascii"
                             : header.encoding == Encoding::BinaryLE ? "binary_little_endian" : "binary_big_endian";
    if (header.foreign_lines > 0)
        result.report.warnings.push_back(
            "skipped " + std::to_string(header.foreign_lines) + " PLY header line" +
            (header.foreign_lines == 1 ? " that starts" : "s that start") + " with no PLY keyword (first: line " +
            std::to_string(header.first_foreign_line) + ", " + header.first_foreign_text + ")");
    Mesh& mesh = result.mesh;
    PolygonSoup soup;
    BodyReader body(bytes.substr(header.body_offset), header.encoding, name);
    const bool binary = header.encoding != Encoding::Ascii;

    uint64_t vertex_count = 0;
    for (const Element& e : header.elements)
        if (e.name == "vertex") vertex_count = e.count;
    size_t short_faces = 0;

    for (size_t ei = 0; ei < header.elements.size(); ++ei) {
        const Element& element = header.elements[ei];
        const bool is_vertex = element.name == "vertex";
        const bool is_face = element.name == "face";
        const VertexLayout layout = is_vertex ? layoutOf(element) : VertexLayout{};
        const int list = is_face ? faceListOf(element) : -1;
        if (is_vertex) {
            if (layout.x < 0 || layout.y < 0 || layout.z < 0)
                fail(name, "vertex element lacks x, y or z", "fix the header");
            // note: checkHeaderAgainstBody bounded every count by the bytes of the body.
            mesh.positions.reserve(element.count);
            if (layout.nx >= 0 && layout.ny >= 0 && layout.nz >= 0) mesh.normals.reserve(element.count);
            if (layout.u >= 0 && layout.v >= 0) mesh.uvs.reserve(element.count);
        }
        if (is_face && list < 0) fail(name, "face element has no vertex_indices list", "fix the header");

        if (is_face && binary) {
            soup.corners.reserve(soup.corners.size() + 3 * element.count);
            soup.offsets.reserve(soup.offsets.size() + element.count);
        }
        std::vector<double> row(element.properties.size());
        const uint64_t bulk =
            binary ? readBinaryRecords(element, is_vertex, is_face, layout, vertex_count, body, mesh, soup) : 0;
        for (uint64_t r = bulk; r < element.count; ++r) {
            auto where = [&] { return element.name + " " + std::to_string(r); };
            // A body that ends here, at least `missing` bytes short of the current value and list.
            auto truncated = [&](uint64_t missing, size_t next_property) {
                failTruncated(header, ei, r, missing, next_property, bytes.size(), name);
            };
            for (size_t k = 0; k < element.properties.size(); ++k) {
                const Property& p = element.properties[k];
                if (!p.is_list) {
                    if (!body.read(p.type, where, row[k])) truncated(sizeOf(p.type) - body.remaining(), k + 1);
                    continue;
                }
                double n = 0;
                if (!body.read(p.count_type, where, n)) truncated(sizeOf(p.count_type) - body.remaining(), k + 1);
                if (!(n >= 0) || n != std::floor(n))
                    fail(name, where() + ": list '" + p.name + "' has length " + shortestText(n) + ", not a count",
                         "the body does not match the header");
                if (n > static_cast<double>(body.remaining())) {
                    if (n >= 0x1p53)  // a double count: no file holds that many, and no uint64_t product either
                        fail(name, where() + ": list '" + p.name + "' has length " + shortestText(n) + ", more than any file holds",
                             "the body does not match the header");
                    truncated(static_cast<uint64_t>(n) * sizeOf(p.type) - body.remaining(), k + 1);
                }
                const auto count = static_cast<size_t>(n);
                const bool corners = is_face && static_cast<int>(k) == list;
                const size_t first = soup.corners.size();
                for (size_t i = 0; i < count; ++i) {
                    double v = 0;
                    if (!body.read(p.type, where, v)) truncated((count - i) * sizeOf(p.type) - body.remaining(), k + 1);
                    if (!corners) continue;
                    if (!(v >= 0) || v != std::floor(v) || v >= static_cast<double>(vertex_count))
                        fail(name, "face " + std::to_string(r) + " indexes vertex " + shortestText(v) +
                                       " but the file has " + std::to_string(vertex_count),
                             "fix the index");
                    soup.addCorner(static_cast<uint32_t>(v));
                }
                if (!corners) continue;
                if (count < 3) {
                    // note: a point or a line segment, not a surface: skipped and
                    // counted, as OBJ's one- and two-corner `f` lines are.
                    soup.corners.resize(first);
                    ++short_faces;
                } else {
                    soup.endFace();
                }
            }
            if (is_vertex) appendVertex(row, layout, r, name, mesh);
        }
    }
    if (short_faces > 0)
        result.report.warnings.push_back("skipped " + std::to_string(short_faces) + " face" +
                                         (short_faces == 1 ? "" : "s") +
                                         " with fewer than three corners (points or line segments): solidkit reads surfaces");
    if (binary ? body.remaining() > 0 : !body.onlyBlanksLeft())
        result.report.warnings.push_back(std::to_string(body.remaining()) +
                                         " bytes after the last element its header declares were ignored");
    result.report.file_vertices = mesh.positions.size();
    triangulateInto(soup, {}, mesh, result.report);
    return result;
}

}  // namespace

ReadResult readPly(std::string_view bytes, const std::string& name) {
    // note: the header is text; a UTF-8 byte-order mark before it is dropped, and
    // the body offset is counted from what follows it.
    const std::string_view text = textOf(bytes, name);
    return readPlyBody(text, parseHeader(text, name), name);
}

}  // namespace solidkit::io::detail
