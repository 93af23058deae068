// OBJ reader (Wavefront): solidkit's own, because OpenMesh 9 parses coordinates
// as float32 and its read_mesh drops non-manifold faces.
//
// What it reads:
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
//
// How: the text is cut at line ends into ranges (a few MiB or more each; one
// range for a small file), and every range is parsed on its own, on every
// core, straight from a pointer (a file's range a block at a time, read into
// the range's own buffer: the whole text is never held, readObjFile): a line's first byte picks its statement,
// std::from_chars parses each number (exact: correctly rounded to double). A
// range knows neither the elements nor the lines before it, so it keeps what
// depends on them apart: relative indices (resolved against its own counts,
// finished when the ranges are joined), line numbers (its own, offset when
// joined), `o`/`g` statements (by the count of faces before them), and its
// first error (it stops there). The join walks the ranges in file order, so
// the error reported is the first one in the file, as a reader of one line
// after another would report it, and the mesh is the same bits whatever the
// number of ranges (tests/io/obj_test.cpp reads files cut at every line).
#include <algorithm>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <numeric>
#include <optional>
#include <utility>
#include <unordered_map>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "io/huge_pages.h"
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

// The three element lists a corner indexes.
enum Member : uint8_t { kVertex, kUv, kNormal };
constexpr const char* kSingular[] = {"vertex", "texture coordinate", "normal"};
constexpr const char* kPlural[] = {"vertices", "texture coordinates", "normals"};

// A corner index given relative (negative): the range's own count at that
// line plus `raw`, finished by adding the count of the ranges before (a
// negative result reaches before the first element).
struct Relative {
    size_t corner;  // in the range's corner list; kDropped for a skipped short face's
    uint32_t line;  // in the range
    Member member;
    int32_t raw;
    int32_t local;  // the range's count + raw
};
constexpr size_t kDropped = SIZE_MAX;

// `o` / `g`: the part the next face starts.
struct PartStatement {
    size_t faces_before;  // in the range
    std::string name;
};

// The first error of a range: where, and the message's fact and fix.
struct Failure {
    uint32_t line;
    std::string fact, fix;
    const char* after_line = ": ";  // "line 7: <fact>", or "line 7 <fact>"
};

// One range of whole lines, parsed on its own.
// note: a range holds at most kMaxRangeBytes and the rest of the line it ends
// in, so its lines fit in 32 bits (every line but the last is a byte at least).
struct Range {
    uint64_t begin = 0, end = 0;  // of the text: bytes [begin, end) of the source
    uint32_t lines = 0;
    std::vector<Vec3> positions;
    std::vector<std::array<double, 2>> uvs;
    std::vector<Vec3> normals;
    std::vector<Corner> corners;
    std::vector<size_t> face_ends;     // one past each face's last corner, in `corners` (faces are contiguous)
    std::vector<uint32_t> face_lines;  // each face's line, in the range
    std::vector<Relative> relative;
    std::vector<PartStatement> parts;
    int32_t max_index[3] = {-1, -1, -1};  // largest absolute (positive) index of each member
    bool uses[3] = {false, false, false};  // some corner gives this member
    size_t unknown_statements = 0;
    size_t short_faces[3] = {0, 0, 0};  // `f` lines of 0, 1 and 2 corners, skipped
    size_t line_statements = 0, point_statements = 0;
    std::optional<Failure> failure;
    int read_error = 0;  // errno of a failed read of the range; -1: the file ended before it
};

// The text the ranges are cut from: bytes in memory, or a file of `size`
// bytes read `block` bytes at a time (readObjFile). `begin` skips a UTF-8
// byte-order mark.
struct Source {
    std::string_view bytes;
    int fd = -1;
    uint64_t size = 0;
    size_t block = size_t{1} << 18;
    uint64_t begin = 0;

    uint64_t end() const { return fd < 0 ? bytes.size() : size; }
    // Bytes [at, at + n) (fewer at the end), through `buffer` for a file;
    // empty after a failed read, with `error` set as Range::read_error.
    std::string_view window(uint64_t at, size_t n, std::string& buffer, int& error) const {
        at = std::min(at, end());
        n = static_cast<size_t>(std::min<uint64_t>(n, end() - at));
        if (fd < 0) return bytes.substr(static_cast<size_t>(at), n);
        buffer.resize(n);
        const int64_t got = readAt(fd, buffer.data(), n, at);
        if (got != static_cast<int64_t>(n)) {
            error = got < 0 ? errno : -1;
            return {};
        }
        return buffer;
    }
};

bool isKnownStatement(std::string_view k) {
    return k == "usemtl" || k == "mtllib" || k == "s" || k == "vp" || k == "cstype" || k == "deg" || k == "curv" ||
           k == "curv2" || k == "surf" || k == "parm" || k == "trim" || k == "hole" || k == "end" || k == "mg" ||
           k == "lod" || k == "bevel" || k == "c_interp" || k == "d_interp" || k == "usemap" || k == "maplib" ||
           k == "shadow_obj" || k == "trace_obj" || k == "ctech" || k == "stech";
}

bool isPrintable(std::string_view s) {
    for (unsigned char c : s)
        if (c < 32 || c == 127) return false;
    return true;
}

// Thrown inside a range's parse at its first error (caught by RangeParser::parse).
struct RangeError {};

class RangeParser {
public:
    RangeParser(Range& r, const Source& source) : r_(r), source_(source) {}

    void parse() {
        try {
            reserve();
            if (source_.fd < 0)
                lines(source_.bytes.data() + r_.begin, source_.bytes.data() + r_.end);
            else
                blocks();
        } catch (const RangeError&) {
        }
        r_.lines = line_;
    }

private:
    // The whole lines of [p, end) (the last one may lack its '\n' only at the
    // end of the text).
    void lines(const char* p, const char* const end) {
        text_end_ = end;
        while (p < end) {
            ++line_;
            const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
            if (!eol) eol = end;
            statement(p, eol);
            p = eol + 1;
        }
    }

    // A file's range a block at a time: each read lands after the unfinished
    // line the last block ended in (moved to the buffer's start), and the
    // block's whole lines are parsed. A line longer than the buffer doubles it.
    void blocks() {
        std::string buffer(source_.block, '\0');
        uint64_t at = r_.begin;
        size_t carry = 0;
        for (;;) {
            if (carry == buffer.size()) buffer.resize(2 * buffer.size());
            const auto want = static_cast<size_t>(std::min<uint64_t>(buffer.size() - carry, r_.end - at));
            const int64_t got = readAt(source_.fd, buffer.data() + carry, want, at);
            if (got != static_cast<int64_t>(want)) {
                r_.read_error = got < 0 ? errno : -1;
                throw RangeError{};
            }
            at += want;
            const char* const begin = buffer.data();
            const char* const stop = begin + carry + want;
            const bool last = at == r_.end;
            const char* whole = stop;  // the end of the block's whole lines
            if (!last) {
                const void* nl = memrchr(begin, '\n', carry + want);
                whole = nl ? static_cast<const char*>(nl) + 1 : begin;
            }
            lines(begin, whole);
            if (last) return;
            carry = static_cast<size_t>(stop - whole);
            std::memmove(buffer.data(), whole, carry);
        }
    }

    // Room for what the range holds, from the statements in 16 windows of
    // 4 KiB spread over it, scaled to its size (and 10% more): files hold long
    // runs of one statement (all `v`, then all `f`), and arrays grown by
    // doubling copy themselves over and over.
    void reserve() {
        constexpr size_t kWindows = 16, kWindow = 4096;
        size_t v = 0, vt = 0, vn = 0, faces = 0, corners = 0, sampled = 0;
        const uint64_t range = r_.end - r_.begin;
        std::string buffer;
        for (size_t w = 0; w < kWindows; ++w) {
            // A window from the first whole line at or after its place (none
            // when a line runs through all of it).
            const uint64_t place = r_.begin + range * w / kWindows;
            if (w > 0 && place == r_.begin) continue;  // a range of few bytes: the first window has them
            const uint64_t from = w == 0 ? place : place - 1;
            const std::string_view text = source_.window(from, kWindow, buffer, r_.read_error);
            if (r_.read_error != 0) throw RangeError{};
            size_t at = w == 0 ? 0 : text.find('\n') + 1;  // npos + 1 is 0: none
            if (at == 0 && w > 0) continue;
            const size_t stop = static_cast<size_t>(std::min<uint64_t>(text.size(), r_.end - from));
            if (at >= stop) continue;
            sampled += stop - at;
            while (at < stop) {
                size_t eol = text.find('\n', at);
                if (eol == std::string_view::npos || eol > stop) eol = stop;
                const std::string_view line = text.substr(at, eol - at);
                if (line.size() > 2 && line[0] == 'v') {
                    v += line[1] == ' ';
                    vt += line[1] == 't';
                    vn += line[1] == 'n';
                } else if (line.size() > 2 && line[0] == 'f' && line[1] == ' ') {
                    ++faces;
                    for (size_t i = 1; i < line.size(); ++i) corners += isBlank(line[i - 1]) && !isBlank(line[i]);
                }
                at = eol + 1;
            }
        }
        const double scale = 1.1 * static_cast<double>(range) / static_cast<double>(std::max<size_t>(sampled, 1));
        const auto scaled = [&](size_t n) { return static_cast<size_t>(static_cast<double>(n) * scale) + 16; };
        reserveHuge(r_.positions, scaled(v));
        reserveHuge(r_.uvs, scaled(vt));
        reserveHuge(r_.normals, scaled(vn));
        reserveHuge(r_.corners, scaled(corners));
        reserveHuge(r_.face_ends, scaled(faces));
        reserveHuge(r_.face_lines, scaled(faces));
    }

    [[noreturn]] void lineError(std::string fact, std::string fix) {
        r_.failure = Failure{line_, std::move(fact), std::move(fix)};
        throw RangeError{};
    }

    // The statement on [p, eol): its keyword decides. The line is read from a
    // pointer (at_ .. eol_), token by token, as Tokens reads it.
    void statement(const char* p, const char* eol) {
        at_ = p;
        eol_ = eol;
        const std::string_view keyword = token();
        if (keyword.empty() || keyword[0] == '#') return;
        if (keyword.size() == 1) {
            switch (keyword[0]) {
                case 'v': r_.positions.push_back(readVec3("vertex")); return;
                case 'f': readFace(); return;
                case 'o':
                case 'g': {
                    const std::string_view part = Tokens(std::string_view(at_, static_cast<size_t>(eol_ - at_))).rest();
                    r_.parts.push_back({r_.face_ends.size(), part.empty() ? std::string(keyword[0] == 'o' ? "object" : "group")
                                                                           : std::string(part)});
                    return;
                }
                case 'l': ++r_.line_statements; return;
                case 'p': ++r_.point_statements; return;
                default: break;
            }
        } else if (keyword == "vt") {
            const double u = number("texture coordinate");
            double v = 0;
            skipBlanks();
            if (at_ < eol_) v = number("texture coordinate");
            r_.uvs.push_back({u, v});
            return;
        } else if (keyword == "vn") {
            r_.normals.push_back(readVec3("normal"));
            return;
        }
        if (!isKnownStatement(keyword)) {
            if (!isPrintable(keyword)) {
                r_.failure = Failure{line_, "is not OBJ text (" + quoted(keyword) + ")",
                                     "is this a binary file with an .obj name?", " "};
                throw RangeError{};
            }
            ++r_.unknown_statements;
        }
    }

    void skipBlanks() {
        while (at_ < eol_ && isBlank(*at_)) ++at_;
    }

    // The next token of the line, or empty at its end.
    std::string_view token() {
        skipBlanks();
        const char* start = at_;
        while (at_ < eol_ && !isBlank(*at_)) ++at_;
        return {start, static_cast<size_t>(at_ - start)};
    }

    // The next token as a finite double: std::from_chars straight from the
    // line, the token's end checked after; anything else goes the way of
    // readNumber for its message.
    double number(const char* what) {
        skipBlanks();
        const char* b = at_;
        if (b < eol_ && *b == '+') ++b;
        double out = 0;
        if (const char* end = shortDecimal(b, eol_, text_end_, out)) {
            at_ = end;
            return out;
        }
        const auto [ptr, ec] = std::from_chars(b, eol_, out);
        if (ec == std::errc() && ptr > b && (ptr == eol_ || isBlank(*ptr)) && std::isfinite(out)) {
            at_ = ptr;
            return out;
        }
        readNumber(token(), out, what);  // throws: the token is not a finite number
        return out;
    }

    void readNumber(std::string_view token, double& out, const char* what) {
        if (token.empty()) lineError(std::string(what) + " has too few numbers", "give x y z");
        if (!parseDouble(token, out)) lineError(std::string(what) + " has " + quoted(token) + ", not a number", "fix the line");
        if (!std::isfinite(out))
            lineError(std::string(what) + " has a NaN or infinite value " + quoted(token), "fix or remove that line");
    }

    Vec3 readVec3(const char* what) {
        Vec3 p;
        p.x = number(what);
        p.y = number(what);
        p.z = number(what);
        return p;
    }

    // parseInteger's rule for all of [b, e) (a '+' skipped, then a decimal
    // int32 with an optional '-'), inline: indices are most of a face.
    static bool decimal(const char* b, const char* e, int32_t& out) {
        if (b < e && *b == '+') ++b;
        const bool negative = b < e && *b == '-';
        if (negative) ++b;
        if (b == e) return false;
        int64_t v = 0;
        for (; b < e; ++b) {
            const auto d = static_cast<unsigned>(*b - '0');
            if (d > 9) return false;
            v = v * 10 + d;
            if (v > int64_t{INT32_MAX} + 1) return false;
        }
        if (!negative && v > INT32_MAX) return false;
        out = static_cast<int32_t>(negative ? -v : v);
        return true;
    }

    // Corner `corner`'s index of `member` from `token`: 1-based kept 0-based,
    // negative kept relative to this range's count (a Relative entry).
    int32_t index(std::string_view token, Member member, size_t corner) {
        int32_t i = 0;
        if (!decimal(token.data(), token.data() + token.size(), i))
            lineError(std::string("face has ") + quoted(token) + ", not an index (or one past 2^31)", "fix the line");
        if (i == 0)
            lineError(std::string("face has ") + kSingular[member] + " index 0", "OBJ indices start at 1 (or are negative)");
        face_uses_[member] = true;
        if (i < 0) {
            const size_t count = member == kVertex ? r_.positions.size() : member == kUv ? r_.uvs.size() : r_.normals.size();
            // note: count < 2^31 in a range of kMaxRangeBytes, and i >= -2^31: no overflow.
            const auto local = static_cast<int32_t>(static_cast<int64_t>(count) + i);
            r_.relative.push_back({corner, line_, member, i, local});
            return local;  // finished when the ranges are joined
        }
        face_max_[member] = std::max(face_max_[member], i - 1);
        return i - 1;  // forward references are checked once the file is read
    }

    // Most corners are `v`, `v/vt`, `v//vn` or `v/vt/vn` of positive indices:
    // read in one go. False (nothing read) for anything else.
    bool plainCorner(std::vector<Corner>& corners) {
        const char* q = at_;
        const auto digits = [&](int64_t& v) __attribute__((always_inline)) {
            const char* start = q;
            v = 0;
            if (const int n = leadingDigits(q, text_end_); n > 0) {
                v = static_cast<int64_t>(digitsValue(q, n));
                q += n;
            }
            while (q < eol_ && static_cast<unsigned>(*q - '0') <= 9 && v <= INT32_MAX) v = v * 10 + (*q++ - '0');
            return q > start && v >= 1 && v <= INT32_MAX;
        };
        int64_t index[3] = {0, 0, 0};
        bool given[3] = {true, false, false};
        if (!digits(index[kVertex])) return false;
        if (q < eol_ && *q == '/') {
            ++q;
            if (q < eol_ && *q != '/') {
                if (!digits(index[kUv])) return false;
                given[kUv] = true;
            }
            if (q < eol_ && *q == '/') {
                ++q;
                if (!digits(index[kNormal])) return false;
                given[kNormal] = true;
            } else if (!given[kUv]) {
                return false;
            }
        }
        if (q < eol_ && !isBlank(*q)) return false;
        Corner c{-1, -1, -1};
        int32_t* field[3] = {&c.v, &c.vt, &c.vn};
        for (int m = 0; m < 3; ++m) {
            if (!given[m]) continue;
            *field[m] = static_cast<int32_t>(index[m] - 1);
            face_uses_[m] = true;
            face_max_[m] = std::max(face_max_[m], *field[m]);
        }
        corners.push_back(c);
        at_ = q;
        return true;
    }

    void readFace() {
        std::vector<Corner>& corners = r_.corners;
        const size_t first = corners.size();
        std::fill(std::begin(face_uses_), std::end(face_uses_), false);
        std::fill(std::begin(face_max_), std::end(face_max_), -1);
        for (;;) {
            skipBlanks();
            if (at_ == eol_) break;
            if (plainCorner(corners)) continue;
            // Anything else (relative indices, errors, odd slashes): split at its first two '/'.
            const std::string_view token = this->token();
            const char* const b = token.data();
            const char* const e = b + token.size();
            const size_t at = corners.size();
            Corner c{-1, -1, -1};
            const char* s1 = b;
            while (s1 < e && *s1 != '/') ++s1;
            c.v = index({b, static_cast<size_t>(s1 - b)}, kVertex, at);
            if (s1 < e) {
                const char* const r = s1 + 1;
                const char* s2 = r;
                while (s2 < e && *s2 != '/') ++s2;
                if (s2 > r) c.vt = index({r, static_cast<size_t>(s2 - r)}, kUv, at);
                if (s2 < e && s2 + 1 < e) c.vn = index({s2 + 1, static_cast<size_t>(e - s2 - 1)}, kNormal, at);
            }
            corners.push_back(c);
        }
        const size_t count = corners.size() - first;
        if (count < 3) {
            // note: a point or a line segment, as `p` and `l` would write it (or
            // nothing at all): no surface to read, so it is skipped and counted, as
            // assimp and trimesh skip it, not an error. Its relative indices are
            // still checked when the ranges are joined (a reader of one line
            // after another checks them as it reads them).
            ++r_.short_faces[count];
            for (auto it = r_.relative.rbegin(); it != r_.relative.rend() && it->corner != kDropped && it->corner >= first; ++it)
                it->corner = kDropped;
            corners.resize(first);
            return;
        }
        r_.face_ends.push_back(corners.size());
        r_.face_lines.push_back(line_);
        // Only faces kept count: a skipped segment's texture coordinates give the mesh none.
        for (int m = 0; m < 3; ++m) {
            r_.uses[m] = r_.uses[m] || face_uses_[m];
            r_.max_index[m] = std::max(r_.max_index[m], face_max_[m]);
        }
    }

    Range& r_;
    const Source& source_;
    uint32_t line_ = 0;
    const char* text_end_ = nullptr;  // of the text lines() reads: bytes before it may be read
    const char* at_ = nullptr;   // the line being read, from here
    const char* eol_ = nullptr;  // to its end
    bool face_uses_[3] = {false, false, false};  // of the face being read
    int32_t face_max_[3] = {-1, -1, -1};
};

// The text cut into at most `ranges` ranges of whole lines, about as long as
// one another.
// The first '\n' at or after `at`, plus one (the end when there is none).
// False after a failed read, with `error` set.
bool lineEnd(const Source& source, uint64_t& at, int& error) {
    std::string buffer;
    constexpr size_t kWindow = size_t{1} << 16;
    for (; at < source.end(); at += kWindow) {
        const std::string_view text = source.window(at, kWindow, buffer, error);
        if (error != 0) return false;
        if (const size_t nl = text.find('\n'); nl != std::string_view::npos) {
            at += nl + 1;
            return true;
        }
    }
    at = source.end();
    return true;
}

std::vector<Range> cut(const Source& source, size_t ranges, int& error) {
    std::vector<Range> out;
    const uint64_t first = source.begin, length = source.end() - first;
    uint64_t begin = first;
    for (size_t k = 1; k <= ranges && begin < source.end(); ++k) {
        uint64_t end = k == ranges ? source.end() : first + length * k / ranges;
        if (end <= begin) continue;
        if (k < ranges && (--end, !lineEnd(source, end, error))) return {};
        Range r;
        r.begin = begin;
        r.end = end;
        out.push_back(std::move(r));
        begin = end;
    }
    return out;
}

class ObjReader {
public:
    ObjReader(const std::string& name, const TextSplit& split) : name_(name), split_(split) {}

    ReadResult read(Source source) {
        {
            // What textOf refuses (UTF-16, UTF-32) it tells from the first 64
            // bytes; a byte-order mark is skipped.
            std::string buffer;
            int error = 0;
            const std::string_view head = source.window(0, 64, buffer, error);
            readFailure(error);
            source.begin = head.size() - textOf(head, name_).size();
        }
        int error = 0;
        ranges_ = cut(source, rangeCount(source.end() - source.begin, split_), error);
        readFailure(error);
        parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t r, size_t) { RangeParser(ranges_[r], source).parse(); });
        // A read that failed anywhere is the error, before any line's: what
        // was read is not the file.
        for (const Range& r : ranges_) readFailure(r.read_error);
        join();
        return finish();
    }

private:
    // A failed read (Range::read_error) as the error; nothing for 0.
    void readFailure(int error) const {
        if (error > 0) fail(name_, std::string("read error (") + std::strerror(error) + ")", "check the file system");
        if (error < 0) fail(name_, "read error (the file changed or shrank while it was read)", "check the file system");
    }

    [[noreturn]] void lineError(size_t line, const std::string& fact, const std::string& fix) {
        fail(name_, "line " + std::to_string(line) + ": " + fact, fix);
    }

    // The ranges as one file, in order: the first error in the file stops it.
    void join() {
        size_t count[3] = {0, 0, 0};  // elements before the range
        size_t lines = 0, faces = 0, corners = 0;
        for (Range& r : ranges_) {
            for (const Relative& rel : r.relative) {
                const int64_t global = static_cast<int64_t>(count[rel.member]) + rel.local;
                if (global < 0)
                    lineError(lines + rel.line,
                              std::string("face's relative ") + kSingular[rel.member] + " index " + std::to_string(rel.raw) +
                                  " reaches before the first " + kSingular[rel.member],
                              "only " + std::to_string(global - rel.raw) + " are defined above this line");
                // note: the corner of a face that failed on a later token was never kept.
                if (rel.corner == kDropped || rel.corner >= r.corners.size()) continue;
                Corner& c = r.corners[rel.corner];
                // note: below the count so far, which is checked below: fits in 32 bits.
                (rel.member == kVertex ? c.v : rel.member == kUv ? c.vt : c.vn) = static_cast<int32_t>(global);
            }
            if (r.failure)
                fail(name_, "line " + std::to_string(lines + r.failure->line) + r.failure->after_line + r.failure->fact,
                     r.failure->fix);
            count[kVertex] += r.positions.size();
            count[kUv] += r.uvs.size();
            count[kNormal] += r.normals.size();
            for (int m = 0; m < 3; ++m) checkIndexLimit(count[m], kPlural[m], name_);
            for (int m = 0; m < 3; ++m) max_index_[m] = std::max(max_index_[m], r.max_index[m]);
            for (int m = 0; m < 3; ++m) uses_[m] = uses_[m] || r.uses[m];
            for (const PartStatement& s : r.parts) parts_statements_.push_back({faces + s.faces_before, s.name});
            range_lines_.push_back(lines);
            range_faces_.push_back(faces);
            range_corners_.push_back(corners);
            lines += r.lines;
            faces += r.face_ends.size();
            corners += r.corners.size();
            // note: bounds the part ids (uint32_t, one part at most a face) too.
            checkIndexLimit(faces, "faces", name_);
            unknown_statements_ += r.unknown_statements;
            for (int k = 0; k < 3; ++k) short_faces_[k] += r.short_faces[k];
            line_statements_ += r.line_statements;
            point_statements_ += r.point_statements;
        }
        vertex_count_ = count[kVertex];
        uv_count_ = count[kUv];
        normal_count_ = count[kNormal];
        face_count_ = faces;
        corner_count_ = corners;
    }

    // Calls visit(line, corners, count) for every face in file order.
    template <class Visit>
    void forEachFace(Visit&& visit) const {
        for (size_t r = 0; r < ranges_.size(); ++r) {
            const Range& range = ranges_[r];
            for (size_t f = 0, begin = 0; f < range.face_ends.size(); begin = range.face_ends[f++])
                visit(range_lines_[r] + range.face_lines[f], range.corners.data() + begin, range.face_ends[f] - begin);
        }
    }

    void checkForwardReferences() {
        auto check = [&](Member member, size_t count, auto field) {
            if (max_index_[member] < static_cast<int64_t>(count)) return;
            forEachFace([&](size_t line, const Corner* c, size_t k) {
                for (size_t i = 0; i < k; ++i)
                    if (c[i].*field >= static_cast<int64_t>(count))
                        lineError(line,
                                  std::string("face indexes ") + kSingular[member] + " " + std::to_string(c[i].*field + 1) +
                                      " but the file defines " + std::to_string(count),
                                  "fix the index or add the missing " + std::string(kPlural[member]));
            });
        };
        check(kVertex, vertex_count_, &Corner::v);
        check(kUv, uv_count_, &Corner::vt);
        check(kNormal, normal_count_, &Corner::vn);
    }

    // Each face's part: the name of the last `o`/`g` before it, parts numbered
    // as their names first start a face; kNoPart before the first.
    std::vector<uint32_t> faceParts(std::vector<std::string>& names) const {
        std::vector<uint32_t> parts;
        if (parts_statements_.empty()) return parts;
        parts.assign(face_count_, kNoPart);
        std::unordered_map<std::string, uint32_t> ids;
        for (size_t s = 0; s < parts_statements_.size(); ++s) {
            const size_t from = parts_statements_[s].faces_before;
            const size_t to = s + 1 < parts_statements_.size() ? parts_statements_[s + 1].faces_before : face_count_;
            if (to == from) continue;  // no face before the next statement: it names nothing
            const auto [it, inserted] = ids.emplace(parts_statements_[s].name, static_cast<uint32_t>(names.size()));
            if (inserted) names.push_back(parts_statements_[s].name);
            std::fill(parts.begin() + static_cast<std::ptrdiff_t>(from), parts.begin() + static_cast<std::ptrdiff_t>(to),
                      it->second);
        }
        return parts;
    }

    ReadResult finish() {
        checkForwardReferences();
        ReadResult result;
        result.report.reader = "solidkit";
        result.report.encoding = "ascii";
        result.report.file_vertices = vertex_count_;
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
        // One range's positions are moved, several copied into place on every core.
        std::vector<size_t> range_positions;
        for (size_t before = 0; const Range& r : ranges_) range_positions.push_back(std::exchange(before, before + r.positions.size()));
        if (ranges_.size() == 1) {
            mesh.positions = std::move(ranges_[0].positions);
        } else {
            reserveHuge(mesh.positions, vertex_count_);
            mesh.positions.resize(vertex_count_);
            parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t k, size_t) {
                std::copy(ranges_[k].positions.begin(), ranges_[k].positions.end(),
                          mesh.positions.begin() + static_cast<std::ptrdiff_t>(range_positions[k]));
            });
        }
        // Each corner's mesh vertex: its `v`, or a seam copy (attributes),
        // written straight into the triangles when every face is one (the
        // corners are the triangles' in order), else into the soup's corners.
        const bool triangles = corner_count_ == 3 * face_count_;
        std::vector<uint32_t> vertex;
        if (triangles) {
            reserveHuge(mesh.triangles, face_count_);
            mesh.triangles.resize(face_count_);
            cornerVertices(mesh, [&](size_t g) -> uint32_t& { return mesh.triangles[g / 3][g % 3]; }, result.report);
        } else {
            vertex.resize(corner_count_);
            adviseHugePages(vertex.data(), vertex.size() * sizeof(uint32_t));
            cornerVertices(mesh, [&](size_t g) -> uint32_t& { return vertex[g]; }, result.report);
        }
        std::vector<std::string> names;
        std::vector<uint32_t> face_parts = faceParts(names);
        if (!names.empty()) {
            // Faces before the first `o`/`g` form an unnamed part of their own.
            bool unnamed = false;
            for (uint32_t& part : face_parts)
                if (part == kNoPart) part = static_cast<uint32_t>(names.size()), unnamed = true;
            for (const std::string& n : names) mesh.parts.push_back(Part{n});
            if (unnamed) mesh.parts.push_back(Part{});
        } else {
            face_parts.clear();
        }
        if (triangles) {
            result.report.polygons += face_count_;  // as triangulateInto counts them
            mesh.triangle_parts = std::move(face_parts);
            return result;
        }
        PolygonSoup soup;
        soup.corners = std::move(vertex);
        soup.offsets.resize(face_count_ + 1);
        parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t k, size_t) {
            const Range& r = ranges_[k];
            size_t* offsets = soup.offsets.data() + range_faces_[k] + 1;
            for (size_t f = 0; f < r.face_ends.size(); ++f) offsets[f] = range_corners_[k] + r.face_ends[f];
        });
        triangulateInto(soup, face_parts, mesh, result.report);
        return result;
    }

    // One mesh vertex per distinct (v, vt, vn): vertex v keeps the first
    // combination it is used with (in file order); every other combination
    // gets an appended vertex, numbered in the order it is first met. On every
    // core: the first use of each vertex is a minimum (the same whatever the
    // order it is found in), a corner is its vertex's when it matches that
    // use, and only the others, the seams, are numbered in file order.
    // Sets slot(g), corner g's mesh vertex, for every corner g.
    template <class Slot>
    void cornerVertices(Mesh& mesh, const Slot& slot, ReadReport& report) {
        if (uses_[kUv] || uses_[kNormal]) {
            attributeVertices(mesh, slot, report);
            return;
        }
        parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t k, size_t) {
            const Range& r = ranges_[k];
            for (size_t i = 0; i < r.corners.size(); ++i) slot(range_corners_[k] + i) = static_cast<uint32_t>(r.corners[i].v);
        });
    }

    template <class Slot>
    void attributeVertices(Mesh& mesh, const Slot& slot, ReadReport& report) {
        // Element i of a list kept per range, `before` the counts ahead of each range.
        const auto at = [&](const std::vector<size_t>& before, size_t i) {
            const size_t k = static_cast<size_t>(std::upper_bound(before.begin(), before.end(), i) - before.begin()) - 1;
            return std::pair{k, i - before[k]};
        };
        std::vector<size_t> range_uvs, range_normals;
        for (size_t u = 0, n = 0; const Range& r : ranges_) {
            range_uvs.push_back(std::exchange(u, u + r.uvs.size()));
            range_normals.push_back(std::exchange(n, n + r.normals.size()));
        }
        const auto corner = [&](size_t g) -> const Corner& {
            const auto [k, i] = at(range_corners_, g);
            return ranges_[k].corners[i];
        };
        const size_t base = mesh.positions.size();
        constexpr uint64_t kUnused = UINT64_MAX;
        std::vector<uint64_t> first(base, kUnused);  // each vertex's first corner
        parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t k, size_t) {
            const std::vector<Corner>& corners = ranges_[k].corners;
            for (size_t i = 0; i < corners.size(); ++i) {
                const uint64_t g = range_corners_[k] + i;
                std::atomic_ref<uint64_t> earliest(first[static_cast<size_t>(corners[i].v)]);
                for (uint64_t seen = earliest.load(std::memory_order_relaxed); g < seen && !earliest.compare_exchange_weak(seen, g);) {
                }
            }
        });
        // Each used vertex's own texture coordinate and normal: those of its
        // first corner, looked up once a vertex (a corner's is then one read
        // of this array, not a search for another corner in another range).
        struct Attributes {
            int32_t vt, vn;
            bool operator==(const Attributes& o) const { return vt == o.vt && vn == o.vn; }  // note: inline, where std::array's called memcmp
        };
        constexpr Attributes kNone = {INT32_MIN, INT32_MIN};  // no corner has it
        std::vector<Attributes> own_attributes(base);
        adviseHugePages(own_attributes.data(), base * sizeof(Attributes));
        parallelChunks(base, size_t{1} << 16, split_.threads, [&](size_t begin, size_t end) {
            for (size_t v = begin; v < end; ++v) {
                if (first[v] == kUnused) {
                    own_attributes[v] = kNone;
                    continue;
                }
                const Corner& c = corner(first[v]);
                own_attributes[v] = {c.vt, c.vn};
            }
        });
        first = {};
        // The corners that are no vertex's own, per range, in file order.
        std::vector<std::vector<uint64_t>> range_seams(ranges_.size());
        parallelChunks(ranges_.size(), 1, split_.threads, [&](size_t k, size_t) {
            const std::vector<Corner>& corners = ranges_[k].corners;
            const size_t before = range_corners_[k];
            for (size_t i = 0; i < corners.size(); ++i) {
                const Corner& c = corners[i];
                const bool own = own_attributes[static_cast<size_t>(c.v)] == Attributes{c.vt, c.vn};
                slot(before + i) = static_cast<uint32_t>(c.v);
                if (!own) range_seams[k].push_back(before + i);
            }
        });
        // Room for every seam copy at once: grown one at a time, the arrays
        // copied themselves whole (a third of a textured read).
        size_t seams = 0;
        for (const std::vector<uint64_t>& list : range_seams) seams += list.size();
        mesh.positions.reserve(base + seams);
        const bool with_uv = uses_[kUv], with_normal = uses_[kNormal];
        if (with_uv) {
            reserveHuge(mesh.uvs, base + seams);
            mesh.uvs.assign(base, {0.0, 0.0});
        }
        if (with_normal) {
            reserveHuge(mesh.normals, base + seams);
            mesh.normals.assign(base, Vec3{});
        }
        auto setAttributes = [&](size_t v, int32_t vt, int32_t vn) {
            // note: OBJ's v axis points up, solidkit's (glTF's) down.
            if (with_uv && vt >= 0) {
                const auto [k, i] = at(range_uvs, static_cast<size_t>(vt));
                mesh.uvs[v] = {ranges_[k].uvs[i][0], 1.0 - ranges_[k].uvs[i][1]};
            }
            if (with_normal && vn >= 0) {
                const auto [k, i] = at(range_normals, static_cast<size_t>(vn));
                mesh.normals[v] = ranges_[k].normals[i];
            }
        };
        parallelChunks(base, size_t{1} << 16, split_.threads, [&](size_t begin, size_t end) {
            for (size_t v = begin; v < end; ++v)
                if (own_attributes[v] != kNone) setAttributes(v, own_attributes[v].vt, own_attributes[v].vn);
        });
        std::unordered_map<Corner, uint32_t, CornerHash, CornerEq> extra;
        for (const std::vector<uint64_t>& list : range_seams) {
            for (const uint64_t g : list) {
                const Corner& c = corner(g);
                auto [it, inserted] = extra.emplace(c, static_cast<uint32_t>(mesh.positions.size()));
                if (inserted) {
                    checkIndexLimit(mesh.positions.size() + 1, "vertices (seam copies included)", name_);
                    mesh.positions.push_back(mesh.positions[c.v]);
                    if (with_uv) mesh.uvs.push_back({0.0, 0.0});
                    if (with_normal) mesh.normals.push_back(Vec3{});
                    setAttributes(it->second, c.vt, c.vn);
                }
                slot(g) = it->second;
            }
        }
        report.seam_vertices = mesh.positions.size() - base;
    }

    static constexpr uint32_t kNoPart = UINT32_MAX;
    const std::string& name_;
    TextSplit split_;
    std::vector<Range> ranges_;
    std::vector<size_t> range_lines_, range_faces_, range_corners_;  // before each range
    std::vector<PartStatement> parts_statements_;
    int32_t max_index_[3] = {-1, -1, -1};
    bool uses_[3] = {false, false, false};
    size_t vertex_count_ = 0, uv_count_ = 0, normal_count_ = 0, face_count_ = 0, corner_count_ = 0;
    size_t unknown_statements_ = 0;
    size_t short_faces_[3] = {0, 0, 0};
    size_t line_statements_ = 0, point_statements_ = 0;
};

}  // namespace

ReadResult readObj(std::string_view bytes, const std::string& name, const TextSplit& split) {
    Source source;
    source.bytes = bytes;
    return ObjReader(name, split).read(source);
}

ReadResult readObjFile(int fd, uint64_t size, const std::string& name, const TextSplit& split) {
    Source source;
    source.fd = fd;
    source.size = size;
    if (split.block_bytes > 0) source.block = split.block_bytes;
    return ObjReader(name, split).read(source);
}

}  // namespace solidkit::io::detail
