// OBJ reader (Wavefront): solidkit's own, because OpenMesh 9 parses coordinates
// as float32 and its read_mesh drops non-manifold faces.
//
// One pass over the bytes, line by line, std::from_chars for every number:
//  - `v x y z [w]` positions (w and vertex colours ignored), `vt u [v]`, `vn x y z`;
//  - `f` with `v`, `v/vt`, `v//vn`, `v/vt/vn` corners, 1-based or negative
//    (relative to the elements defined so far) indices;
//  - `o NAME` / `g NAME` start parts (a part exists once it has a face);
//  - `f` lines with one or two corners (points and line segments, which some
//    exporters write instead of `p` and `l`), `l` and `p` lines are skipped and
//    counted in one warning each: solidkit reads surfaces;
//  - other statements (`usemtl`, `mtllib`, `s`, ...) are skipped.
// Mesh vertex i is the file's i-th `v`, so point clouds and indices survive; where
// one position is used with several UV/normal combinations (seams), extra vertices
// are appended. Polygons are triangulated after the whole file is read.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/base/error.h"
#include "io/polygons.h"
#include "io/readers.h"
#include "io/text_scan.h"

namespace solidkit::io::detail {
namespace {

struct Corner {
    int32_t v, vt, vn;  // 0-based; -1 when absent (12 bytes: large files hold one per face corner)
};

struct CornerHash {
    size_t operator()(const Corner& c) const noexcept {
        return static_cast<size_t>(int64_t{c.v} * 0x9E3779B97F4A7C15ll ^ int64_t{c.vt + 1} * 0xC2B2AE3D27D4EB4Fll ^
                                   int64_t{c.vn + 1} * 0x165667B1ll);
    }
};
struct CornerEq {
    bool operator()(const Corner& a, const Corner& b) const { return a.v == b.v && a.vt == b.vt && a.vn == b.vn; }
};

class ObjParser {
public:
    explicit ObjParser(const std::string& name) : name_(name) {}

    ReadResult parse(std::string_view bytes) {
        LineCursor cursor(textOf(bytes, name_));
        while (!cursor.atEnd()) {
            const std::string_view line = cursor.next();
            line_ = cursor.lineNumber();
            Tokens tokens(line);
            const std::string_view keyword = tokens.next();
            if (keyword.empty() || keyword[0] == '#') continue;
            if (keyword == "v") {
                checkCount(positions_.size(), "vertices");
                positions_.push_back(readVec3(tokens, "vertex"));
            } else if (keyword == "f") {
                readFace(tokens);
            } else if (keyword == "vt") {
                double u = 0, v = 0;
                readNumber(tokens.next(), u, "texture coordinate");
                const std::string_view tv = tokens.next();
                if (!tv.empty()) readNumber(tv, v, "texture coordinate");
                checkCount(uvs_.size(), "texture coordinates");
                uvs_.push_back({u, v});
            } else if (keyword == "vn") {
                checkCount(normals_.size(), "normals");
                normals_.push_back(readVec3(tokens, "normal"));
            } else if (keyword == "o" || keyword == "g") {
                std::string part(tokens.rest());
                pending_part_ = part.empty() ? std::string(keyword == "o" ? "object" : "group") : part;
                has_pending_part_ = true;
            } else if (keyword == "l") {
                ++line_statements_;
            } else if (keyword == "p") {
                ++point_statements_;
            } else if (!isKnownStatement(keyword)) {
                if (!isPrintable(keyword))
                    fail(name_, "line " + std::to_string(line_) + " is not OBJ text (" + quoted(keyword) + ")",
                         "is this a binary file with an .obj name?");
                ++unknown_statements_;
            }
        }
        return finish();
    }

private:
    static bool isKnownStatement(std::string_view k) {
        return k == "usemtl" || k == "mtllib" || k == "s" || k == "vp" || k == "cstype" ||
               k == "deg" || k == "curv" || k == "curv2" || k == "surf" || k == "parm" || k == "trim" || k == "hole" ||
               k == "end" || k == "mg" || k == "lod" || k == "bevel" || k == "c_interp" || k == "d_interp" ||
               k == "usemap" || k == "maplib" || k == "shadow_obj" || k == "trace_obj" || k == "ctech" || k == "stech";
    }
    static bool isPrintable(std::string_view s) {
        for (unsigned char c : s)
            if (c < 32 || c == 127) return false;
        return true;
    }

    [[noreturn]] void lineError(const std::string& fact, const std::string& fix) {
        fail(name_, "line " + std::to_string(line_) + ": " + fact, fix);
    }

    // Before adding one more element to `count` of them: OBJ indices are int32_t
    // here, and mesh indices uint32_t.
    void checkCount(size_t count, std::string_view what) { checkIndexLimit(count + 1, what, name_); }

    void readNumber(std::string_view token, double& out, const char* what) {
        if (token.empty()) lineError(std::string(what) + " has too few numbers", "give x y z");
        if (!parseDouble(token, out)) lineError(std::string(what) + " has " + quoted(token) + ", not a number", "fix the line");
        if (!std::isfinite(out))
            lineError(std::string(what) + " has a NaN or infinite value " + quoted(token), "fix or remove that line");
    }

    Vec3 readVec3(Tokens& tokens, const char* what) {
        Vec3 p;
        readNumber(tokens.next(), p.x, what);
        readNumber(tokens.next(), p.y, what);
        readNumber(tokens.next(), p.z, what);
        return p;
    }

    // Resolves a 1-based or negative OBJ index against `count` elements so far.
    int32_t resolve(std::string_view token, size_t count, const char* what) {
        int32_t i = 0;
        if (!parseInteger(token, i))
            lineError(std::string("face has ") + quoted(token) + ", not an index (or one past 2^31)", "fix the line");
        if (i == 0) lineError(std::string("face has ") + what + " index 0", "OBJ indices start at 1 (or are negative)");
        if (i < 0) {
            if (static_cast<uint64_t>(-static_cast<int64_t>(i)) > count)
                lineError(std::string("face's relative ") + what + " index " + std::to_string(i) + " reaches before the first " + what,
                          "only " + std::to_string(count) + " are defined above this line");
            return static_cast<int32_t>(static_cast<int64_t>(count) + i);
        }
        return i - 1;  // forward references are checked once the file is read
    }

    void readFace(Tokens& tokens) {
        const size_t first = corners_.size();
        for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
            Corner c{-1, -1, -1};
            const size_t s1 = token.find('/');
            c.v = resolve(token.substr(0, s1), positions_.size(), "vertex");
            if (s1 != std::string_view::npos) {
                const std::string_view rest = token.substr(s1 + 1);
                const size_t s2 = rest.find('/');
                const std::string_view vt = rest.substr(0, s2);
                if (!vt.empty()) c.vt = resolve(vt, uvs_.size(), "texture coordinate");
                if (s2 != std::string_view::npos && s2 + 1 < rest.size())
                    c.vn = resolve(rest.substr(s2 + 1), normals_.size(), "normal");
            }
            corners_.push_back(c);
        }
        const size_t corners = corners_.size() - first;
        if (corners < 3) {
            // note: a point or a line segment, as `p` and `l` would write it (or
            // nothing at all): no surface to read, so it is skipped and counted, as
            // assimp and trimesh skip it, not an error.
            ++short_faces_[corners];
            corners_.resize(first);
            return;
        }
        for (size_t i = first; i < corners_.size(); ++i) {
            const Corner& c = corners_[i];
            has_attributes_ = has_attributes_ || c.vt >= 0 || c.vn >= 0;
            max_vertex_ = std::max(max_vertex_, c.v);
            max_vt_ = std::max(max_vt_, c.vt);
            max_vn_ = std::max(max_vn_, c.vn);
        }
        // note: bounds the part ids (uint32_t, one part at most a face) too.
        checkIndexLimit(face_ends_.size() + 1, "faces", name_);
        face_ends_.push_back(corners_.size());
        face_lines_.push_back(line_);
        if (has_pending_part_) {
            has_pending_part_ = false;
            auto [it, inserted] = part_ids_.emplace(pending_part_, static_cast<uint32_t>(parts_.size()));
            if (inserted) parts_.push_back(pending_part_);
            current_part_ = it->second;
        }
        face_parts_.push_back(current_part_);
    }

    void checkForwardReferences() {
        auto check = [&](int32_t max, size_t count, const char* what, const char* plural, auto member) {
            if (max < static_cast<int64_t>(count)) return;
            for (size_t f = 0, begin = 0; f < face_ends_.size(); begin = face_ends_[f++])
                for (size_t i = begin; i < face_ends_[f]; ++i)
                    if (corners_[i].*member >= static_cast<int64_t>(count)) {
                        line_ = face_lines_[f];
                        lineError(std::string("face indexes ") + what + " " + std::to_string(corners_[i].*member + 1) +
                                      " but the file defines " + std::to_string(count),
                                  "fix the index or add the missing " + std::string(plural));
                    }
        };
        check(max_vertex_, positions_.size(), "vertex", "vertices", &Corner::v);
        check(max_vt_, uvs_.size(), "texture coordinate", "texture coordinates", &Corner::vt);
        check(max_vn_, normals_.size(), "normal", "normals", &Corner::vn);
    }

    ReadResult finish() {
        checkForwardReferences();
        ReadResult result;
        result.report.reader = "solidkit";
        result.report.encoding = "ascii";
        result.report.file_vertices = positions_.size();
        if (unknown_statements_ > 0)
            result.report.warnings.push_back(std::to_string(unknown_statements_) + " unrecognised OBJ statement(s) skipped");
        // note: one warning per kind, with the count: a scene can hold thousands.
        auto skipped = [&](size_t count, const char* kind, const char* one, const char* many) {
            if (count == 0) return;
            std::string w = "skipped " + std::to_string(count) + " " + kind + " line" + (count == 1 ? "" : "s");
            if (*one) w += std::string(" (") + (count == 1 ? one : many) + "): solidkit reads surfaces";
            result.report.warnings.push_back(std::move(w));
        };
        skipped(short_faces_[2], "two-corner `f`", "a line segment", "line segments");
        skipped(short_faces_[1], "one-corner `f`", "a point", "points");
        skipped(short_faces_[0], "empty `f`", "", "");
        skipped(line_statements_, "`l`", "a polyline", "polylines");
        skipped(point_statements_, "`p`", "points", "points");
        Mesh& mesh = result.mesh;
        mesh.positions = std::move(positions_);

        PolygonSoup soup;
        soup.corners.reserve(corners_.size());
        soup.offsets.reserve(face_ends_.size() + 1);
        if (!has_attributes_) {
            for (size_t f = 0, begin = 0; f < face_ends_.size(); begin = face_ends_[f++]) {
                for (size_t i = begin; i < face_ends_[f]; ++i) soup.addCorner(static_cast<uint32_t>(corners_[i].v));
                soup.endFace();
            }
        } else {
            buildAttributeVertices(mesh, soup, result.report);
        }
        if (!parts_.empty()) {
            // Faces before the first `o`/`g` form an unnamed part of their own.
            for (uint32_t& p : face_parts_)
                if (p == kNoPart) p = static_cast<uint32_t>(parts_.size());
            for (const std::string& p : parts_) mesh.parts.push_back(Part{p});
            if (face_parts_.size() > 0 && std::find(face_parts_.begin(), face_parts_.end(), parts_.size()) != face_parts_.end())
                mesh.parts.push_back(Part{});
            triangulateInto(soup, face_parts_, mesh, result.report);
        } else {
            triangulateInto(soup, {}, mesh, result.report);
        }
        return result;
    }

    // One mesh vertex per distinct (v, vt, vn): vertex v keeps the first combination
    // it is used with; every other combination gets an appended vertex.
    void buildAttributeVertices(Mesh& mesh, PolygonSoup& soup, ReadReport& report) {
        const size_t base = mesh.positions.size();
        const bool with_uv = max_vt_ >= 0, with_normal = max_vn_ >= 0;
        std::vector<Corner> first(base, Corner{-2, -2, -2});
        std::unordered_map<Corner, uint32_t, CornerHash, CornerEq> extra;
        if (with_uv) mesh.uvs.assign(base, {0.0, 0.0});
        if (with_normal) mesh.normals.assign(base, Vec3{});
        auto setAttributes = [&](size_t vertex, const Corner& c) {
            // note: OBJ's v axis points up, solidkit's (glTF's) down.
            if (with_uv && c.vt >= 0) mesh.uvs[vertex] = {uvs_[c.vt][0], 1.0 - uvs_[c.vt][1]};
            if (with_normal && c.vn >= 0) mesh.normals[vertex] = normals_[c.vn];
        };
        for (size_t f = 0, begin = 0; f < face_ends_.size(); begin = face_ends_[f++]) {
            for (size_t i = begin; i < face_ends_[f]; ++i) {
                const Corner& c = corners_[i];
                Corner& owner = first[c.v];
                if (owner.v == -2) {
                    owner = c;
                    setAttributes(c.v, c);
                    soup.addCorner(static_cast<uint32_t>(c.v));
                } else if (CornerEq{}(owner, c)) {
                    soup.addCorner(static_cast<uint32_t>(c.v));
                } else {
                    auto [it, inserted] = extra.emplace(c, static_cast<uint32_t>(mesh.positions.size()));
                    if (inserted) {
                        checkIndexLimit(mesh.positions.size() + 1, "vertices (seam copies included)", name_);
                        mesh.positions.push_back(mesh.positions[c.v]);
                        if (with_uv) mesh.uvs.push_back({0.0, 0.0});
                        if (with_normal) mesh.normals.push_back(Vec3{});
                        setAttributes(it->second, c);
                    }
                    soup.addCorner(it->second);
                }
            }
            soup.endFace();
        }
        report.seam_vertices = mesh.positions.size() - base;
    }

    const std::string& name_;
    size_t line_ = 0;
    std::vector<Vec3> positions_;
    std::vector<std::array<double, 2>> uvs_;
    std::vector<Vec3> normals_;
    std::vector<Corner> corners_;
    std::vector<size_t> face_ends_;
    std::vector<size_t> face_lines_;
    std::vector<uint32_t> face_parts_;
    std::vector<std::string> parts_;
    std::unordered_map<std::string, uint32_t> part_ids_;
    std::string pending_part_;
    bool has_pending_part_ = false;
    static constexpr uint32_t kNoPart = UINT32_MAX;
    uint32_t current_part_ = kNoPart;
    bool has_attributes_ = false;
    int32_t max_vertex_ = -1, max_vt_ = -1, max_vn_ = -1;
    size_t unknown_statements_ = 0;
    size_t short_faces_[3] = {0, 0, 0};  // `f` lines of 0, 1 and 2 corners, skipped
    size_t line_statements_ = 0, point_statements_ = 0;
};

}  // namespace

ReadResult readObj(std::string_view bytes, const std::string& name) { return ObjParser(name).parse(bytes); }

}  // namespace solidkit::io::detail
