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
// skipped by its declared size. Counts are checked against the bytes left before
// anything is allocated, so a lying header is an error, not an allocation.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/error.h"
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
};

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
        Tokens tokens(cursor.next());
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
            lineError("unknown header keyword " + quoted(keyword), "fix the header");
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

// Values of one body, ASCII or binary, read in declaration order.
class BodyReader {
public:
    BodyReader(std::string_view body, Encoding encoding, const std::string& name)
        : p_(body.data()), end_(body.data() + body.size()), encoding_(encoding), name_(name) {}

    double read(Scalar type, const char* what) {
        if (encoding_ == Encoding::Ascii) {
            // note: PLY is typed; the text of a `property float` is the float32
            // it was printed from, so it is rounded to float32 as declared.
            const double v = readText(what);
            return type == Scalar::F32 ? static_cast<double>(static_cast<float>(v)) : v;
        }
        const size_t n = sizeOf(type);
        if (static_cast<size_t>(end_ - p_) < n)
            fail(name_, std::string("body ends inside ") + what, "the file is truncated");
        unsigned char b[8];
        std::memcpy(b, p_, n);
        p_ += n;
        if ((encoding_ == Encoding::BinaryBE) == (std::endian::native == std::endian::little)) std::reverse(b, b + n);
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

    size_t remaining() const { return static_cast<size_t>(end_ - p_); }

private:
    double readText(const char* what) {
        while (p_ < end_ && (isBlank(*p_) || *p_ == '\n')) ++p_;
        const char* start = p_;
        while (p_ < end_ && !isBlank(*p_) && *p_ != '\n') ++p_;
        const std::string_view token(start, static_cast<size_t>(p_ - start));
        if (token.empty()) fail(name_, std::string("body ends inside ") + what, "the file is truncated");
        double v = 0;
        if (!parseDouble(token, v)) fail(name_, std::string(what) + " has " + quoted(token) + ", not a number", "fix the body");
        return v;
    }

    const char* p_;
    const char* end_;
    Encoding encoding_;
    const std::string& name_;
};

ReadResult readPlyBody(std::string_view bytes, const Header& header, const std::string& name) {
    ReadResult result;
    result.report.reader = "solidkit";
    result.report.encoding = header.encoding == Encoding::Ascii ? "ascii"
                             : header.encoding == Encoding::BinaryLE ? "binary_little_endian" : "binary_big_endian";
    Mesh& mesh = result.mesh;
    PolygonSoup soup;
    BodyReader body(bytes.substr(header.body_offset), header.encoding, name);
    const size_t min_row = header.encoding == Encoding::Ascii ? 2 : 1;  // a value and a separator, or a byte

    uint64_t vertex_count = 0;
    for (const Element& e : header.elements)
        if (e.name == "vertex") vertex_count = e.count;

    for (const Element& element : header.elements) {
        if (element.count > 0 && element.properties.empty())
            fail(name, "element '" + element.name + "' has rows but no properties", "fix the header");
        if (element.count > body.remaining() / min_row)
            fail(name, "element '" + element.name + "' declares " + std::to_string(element.count) +
                           " rows, more than the file holds",
                 "the file is truncated or its header is wrong");
        const bool is_vertex = element.name == "vertex";
        const bool is_face = element.name == "face";
        const VertexLayout layout = is_vertex ? layoutOf(element) : VertexLayout{};
        const int list = is_face ? faceListOf(element) : -1;
        if (is_vertex) {
            if (layout.x < 0 || layout.y < 0 || layout.z < 0)
                fail(name, "vertex element lacks x, y or z", "fix the header");
            mesh.positions.reserve(element.count);
            if (layout.nx >= 0 && layout.ny >= 0 && layout.nz >= 0) mesh.normals.reserve(element.count);
            if (layout.u >= 0 && layout.v >= 0) mesh.uvs.reserve(element.count);
        }
        if (is_face && list < 0) fail(name, "face element has no vertex_indices list", "fix the header");

        std::vector<double> row(element.properties.size());
        for (uint64_t r = 0; r < element.count; ++r) {
            for (size_t k = 0; k < element.properties.size(); ++k) {
                const Property& p = element.properties[k];
                if (!p.is_list) {
                    row[k] = body.read(p.type, element.name.c_str());
                    continue;
                }
                const double n = body.read(p.count_type, "a list length");
                if (!(n >= 0) || n != std::floor(n) || n > static_cast<double>(body.remaining()))
                    fail(name, element.name + " " + std::to_string(r) + " has an invalid list length", "the file is corrupt");
                const auto count = static_cast<size_t>(n);
                const bool corners = is_face && static_cast<int>(k) == list;
                if (corners && count < 3)
                    fail(name, "face " + std::to_string(r) + " has " + std::to_string(count) + " corners",
                         "a face needs at least three");
                for (size_t i = 0; i < count; ++i) {
                    const double v = body.read(p.type, "a face");
                    if (!corners) continue;
                    if (!(v >= 0) || v != std::floor(v) || v >= static_cast<double>(vertex_count))
                        fail(name, "face " + std::to_string(r) + " indexes vertex " + std::to_string(static_cast<long long>(v)) +
                                       " but the file has " + std::to_string(vertex_count),
                             "fix the index");
                    soup.addCorner(static_cast<uint32_t>(v));
                }
                if (corners) soup.endFace();
            }
            if (is_vertex) {
                const Vec3 p{row[layout.x], row[layout.y], row[layout.z]};
                if (!isFinite(p))
                    fail(name, "vertex " + std::to_string(r) + " has a NaN or infinite coordinate", "fix or remove that vertex");
                mesh.positions.push_back(p);
                if (mesh.normals.capacity() > 0) mesh.normals.push_back({row[layout.nx], row[layout.ny], row[layout.nz]});
                // note: PLY's v axis points up, solidkit's (glTF's) down.
                if (mesh.uvs.capacity() > 0) mesh.uvs.push_back({row[layout.u], 1.0 - row[layout.v]});
            }
        }
    }
    result.report.file_vertices = mesh.positions.size();
    triangulateInto(soup, {}, mesh, result.report);
    return result;
}

}  // namespace

ReadResult readPly(std::string_view bytes, const std::string& name) {
    return readPlyBody(bytes, parseHeader(bytes, name), name);
}

}  // namespace solidkit::io::detail
