// Internal to src/io: the small, fast text scanning the own readers share.
// Numbers are parsed exactly (correctly rounded to double) and independently
// of the locale: plain decimals by Clinger's fast path (shortDecimal), the
// rest with std::from_chars.
#pragma once

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "core/base/parallel.h"
#include "io/readers.h"

namespace solidkit::io::detail {

// The ranges of lines the OBJ reader and the OFF body are cut into
// (TextSplit): at most kMaxRangeBytes each (the OBJ reader counts a range's
// lines in 32 bits); with several threads, four ranges a thread, handed out
// as threads come free, which evens out what one line costs against another
// (a `v` line is cheaper a byte than an `f` line, and files hold long runs of
// each), but none under kMinRangeBytes, below which a range is not worth a
// thread; split.range_bytes, where given, for tests.
constexpr size_t kMaxRangeBytes = size_t{1} << 26;  // 64 MiB
constexpr size_t kMinRangeBytes = size_t{1} << 21;  // 2 MiB

inline size_t rangeCount(uint64_t length, const TextSplit& split) {
    const size_t threads = static_cast<size_t>(resolveThreads(split.threads));
    auto ranges = static_cast<size_t>((length + kMaxRangeBytes - 1) / kMaxRangeBytes);
    if (split.range_bytes > 0) {
        const size_t range_bytes = std::clamp<size_t>(split.range_bytes, 1, kMaxRangeBytes);
        ranges = std::max(ranges, static_cast<size_t>((length + range_bytes - 1) / range_bytes));
    } else if (threads > 1) {
        ranges = std::max(ranges, static_cast<size_t>(std::min<uint64_t>(4 * threads, length / kMinRangeBytes)));
    }
    return std::max<size_t>(ranges, 1);
}

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The encoding of a text in UTF-16 or UTF-32 ("UTF-16 little-endian", ...), told
// by its byte-order mark or, without one, by NUL bytes between ASCII characters
// in its first 64 bytes (two characters at least); empty for any other bytes
// (ASCII, UTF-8, binary).
inline std::string wideTextEncoding(std::string_view bytes) {
    auto starts = [&](std::string_view mark) { return bytes.substr(0, mark.size()) == mark; };
    using namespace std::string_view_literals;
    if (starts("\xFF\xFE\0\0"sv)) return "UTF-32 little-endian";
    if (starts("\0\0\xFE\xFF"sv)) return "UTF-32 big-endian";
    if (starts("\xFF\xFE"sv)) return "UTF-16 little-endian";
    if (starts("\xFE\xFF"sv)) return "UTF-16 big-endian";
    // Without a mark: every character ASCII and not NUL, every other byte NUL.
    auto pattern = [&](size_t width, size_t at) {
        const size_t n = std::min<size_t>(bytes.size(), 64) / width * width;
        if (n < 2 * width) return false;
        for (size_t i = 0; i < n; ++i) {
            const auto c = static_cast<unsigned char>(bytes[i]);
            if (i % width == at ? (c == 0 || c > 127) : c != 0) return false;
        }
        return true;
    };
    if (pattern(4, 0)) return "UTF-32 little-endian";
    if (pattern(4, 3)) return "UTF-32 big-endian";
    if (pattern(2, 0)) return "UTF-16 little-endian";
    if (pattern(2, 1)) return "UTF-16 big-endian";
    return {};
}

// The text of a text-format file, ready to scan: a UTF-8 byte-order mark is
// dropped (Windows tools write one, and it would glue itself to the first
// keyword); UTF-16 and UTF-32 text is an error "<name>: is UTF-16 text
// (little-endian); save it as UTF-8 or ASCII". Every text reader (OBJ, OFF, the
// PLY header, ASCII STL, XYZ, ray and point records) starts here.
inline std::string_view textOf(std::string_view bytes, const std::string& name) {
    if (const std::string wide = wideTextEncoding(bytes); !wide.empty()) {
        const size_t space = wide.find(' ');
        fail(name, "is " + wide.substr(0, space) + " text (" + wide.substr(space + 1) + ")",
             "save it as UTF-8 or ASCII");
    }
    if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    return bytes;
}

// Line-by-line cursor over a buffer; lines end at '\n' (a trailing '\r' is blank).
class LineCursor {
public:
    explicit LineCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}

    bool atEnd() const { return p_ >= end_; }
    size_t lineNumber() const { return line_; }  // of the line last returned, 1-based
    const char* position() const { return p_; }
    void seek(const char* p) { p_ = p; }

    // Next line without its terminator.
    std::string_view next() {
        const char* start = p_;
        const char* nl = static_cast<const char*>(std::memchr(p_, '\n', static_cast<size_t>(end_ - p_)));
        const char* stop = nl ? nl : end_;
        p_ = nl ? nl + 1 : end_;
        ++line_;
        return {start, static_cast<size_t>(stop - start)};
    }

private:
    const char* p_;
    const char* end_;
    size_t line_ = 0;
};

// Whitespace-separated tokens of one line.
class Tokens {
public:
    explicit Tokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}

    // Next token, or empty at the end of the line.
    std::string_view next() {
        while (p_ < end_ && isBlank(*p_)) ++p_;
        const char* start = p_;
        while (p_ < end_ && !isBlank(*p_)) ++p_;
        return {start, static_cast<size_t>(p_ - start)};
    }
    // Remainder of the line with leading and trailing blanks removed.
    std::string_view rest() {
        while (p_ < end_ && isBlank(*p_)) ++p_;
        const char* e = end_;
        while (e > p_ && isBlank(e[-1])) --e;
        std::string_view r{p_, static_cast<size_t>(e - p_)};
        p_ = end_;
        return r;
    }
    bool empty() {
        while (p_ < end_ && isBlank(*p_)) ++p_;
        return p_ >= end_;
    }

private:
    const char* p_;
    const char* end_;
};

// The digits at q, read eight bytes at once where eight are left in the
// text (a line's '\n' ends a run, so they may reach past it): how many
// of them start it, 0 to 7 (8 digits, or fewer than 8 bytes left: 0, and
// the digit loop reads them). Per byte, c is a digit when its high nibble
// is 3 and c + 6 keeps it (c <= '9'); a carry out of a byte reaches only
// the bytes after it, which the count does not read.
[[gnu::always_inline]] inline int leadingDigits(const char* q, const char* text_end) {
    if (text_end - q < 8) return 0;
    uint64_t chunk = 0;
    std::memcpy(&chunk, q, 8);
    constexpr uint64_t kHigh = 0xF0F0F0F0F0F0F0F0, kThree = 0x3030303030303030, kSix = 0x0606060606060606;
    const uint64_t not_digit = ((chunk & kHigh) ^ kThree) | (((chunk + kSix) & kHigh) ^ kThree);
    if (not_digit == 0) return 0;
    return std::countr_zero(not_digit) / 8;
}

// The value of the n (1 to 7) digits at q, eight bytes read at once: each
// byte less '0' (no borrow: every digit byte is at least '0', and the
// bytes past them are shifted out), moved to the top so the rest are
// leading zeros, then pairs, fours and eights combined by multiplies.
[[gnu::always_inline]] inline uint32_t digitsValue(const char* q, int n) {
    uint64_t chunk = 0;
    std::memcpy(&chunk, q, 8);
    uint64_t x = (chunk - 0x3030303030303030) << (8 * (8 - n));
    x = (x * 10 + (x >> 8)) & 0x00FF00FF00FF00FF;
    x = (x * 100 + (x >> 16)) & 0x0000FFFF0000FFFF;
    x = (x * 10000 + (x >> 32)) & 0x00000000FFFFFFFF;
    return static_cast<uint32_t>(x);
}

// A plain decimal ("-1.347764", "0.5", "12") of at most 19 digits, at
// most 22 of them after the point, whose digits m are at most 2^53: m
// and 10^k (k <= 22) are exact doubles, so the one division m / 10^k
// rounds correctly, to the double std::from_chars gives (Clinger 1990's
// fast path). Returns the token's end, or null for anything else (an
// exponent, more digits, m above 2^53, not a number), which
// std::from_chars then reads. The digits before and after the point are
// two runs, each read eight bytes at once (leadingDigits) where it is
// shorter than 8, else by a plain loop. Bytes up to `text_end` may be read;
// the byte at `end`, where it is before text_end, must be no digit (a line's
// '\n'), so that no run reaches past the token.
[[gnu::always_inline]] inline const char* shortDecimal(const char* p, const char* end, const char* text_end, double& out) {
    static constexpr double kTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    constexpr uint64_t kExact = uint64_t{1} << 53;
    const bool negative = p < end && *p == '-';
    if (negative) ++p;
    const char* const first = p;
    uint64_t m = 0;
    // note: 19 digits or fewer fit in 64 bits (below 10^19); longer runs
    // are refused below, before m is used, so wrapping on them is harmless.
    const auto run = [&]() __attribute__((always_inline)) {  // a run of digits: eight bytes at once where it is under 8 long
        static constexpr uint64_t kPower[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};
        if (const int n = leadingDigits(p, text_end); n > 0) {
            m = m * kPower[n] + digitsValue(p, n);
            p += n;
            return;
        }
        for (unsigned d = 0; p < end && (d = static_cast<unsigned>(*p - '0')) <= 9; ++p) m = m * 10 + d;
    };
    run();
    const char* const point = p;
    if (p < end && *p == '.') {
        ++p;
        run();
    }
    const auto after = static_cast<size_t>(p == point ? 0 : p - point - 1);
    const auto digits = static_cast<size_t>(point - first) + after;
    if (digits == 0 || digits > 19 || after > 22 || m > kExact || (p < end && !isBlank(*p))) return nullptr;
    const double v = static_cast<double>(m) / kTen[after];
    out = negative ? -v : v;
    return p;
}

// Parses all of `token` as a double (a leading '+' allowed). False when the
// token is not a number or has trailing characters. NaN and infinity parse;
// callers reject them with the line number. A plain decimal takes the fast
// path (shortDecimal), anything else std::from_chars.
inline bool parseDouble(std::string_view token, double& out) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
    if (shortDecimal(b, e, e, out)) return true;  // note: it stops only at a blank or at e, and the token has none
    auto [ptr, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && ptr == e && b < e;
}

// Parses all of `token` as an Int (a leading '+' allowed); false when it is
// not one, has trailing characters or is out of Int's range. A token of up
// to 18 plain digits is read by a loop (indices, counts: most of a face),
// anything else by std::from_chars.
template <class Int>
bool parseInteger(std::string_view token, Int& out) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
    if (e - b > 0 && e - b <= 18) {
        uint64_t v = 0;
        const char* p = b;
        for (unsigned d = 0; p < e && (d = static_cast<unsigned>(*p - '0')) <= 9; ++p) v = v * 10 + d;
        if (p == e) {  // note: 18 digits fit in 64 bits; the range is Int's
            if (v > static_cast<uint64_t>(std::numeric_limits<Int>::max())) return false;
            out = static_cast<Int>(v);
            return true;
        }
    }
    auto [ptr, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && ptr == e && b < e;
}

inline std::string quoted(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string s(token.substr(0, kMax));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + s + (token.size() > kMax ? "...'" : "'");
}

// True when parseDouble refused `token` only because it is outside the range of
// a double ("1e999"); parseDouble refuses "abc" too, and only messages tell them apart.
inline bool outOfRange(std::string_view token) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
    double ignored = 0;
    const auto [ptr, ec] = std::from_chars(b, e, ignored);
    return ec == std::errc::result_out_of_range && ptr == e;
}

// A token parseDouble refused, for messages: "'abc', not a number" or
// "'1e999', outside the range of a double".
inline std::string notANumber(std::string_view token) {
    return quoted(token) + (outOfRange(token) ? ", outside the range of a double" : ", not a number");
}

// The records of a text of whitespace-separated numbers, one record a line (XYZ
// points, rays): blank lines and lines whose first non-blank character is '#'
// are skipped, CRLF is accepted. Keeps the first Max tokens of a line and counts
// all of them; errors name the line: "<name>: line N: <fact>; <fix>".
template <size_t Max>
class NumberLines {
public:
    NumberLines(std::string_view text, const std::string& name) : cursor_(text), name_(name) {}

    // Moves to the next record line; false at the end of the text.
    bool next() {
        while (!cursor_.atEnd()) {
            Tokens tokens(cursor_.next());
            count_ = 0;
            for (std::string_view t = tokens.next(); !t.empty(); t = tokens.next()) {
                if (count_ < Max) token_[count_] = t;
                ++count_;
            }
            if (count_ > 0 && token_[0][0] != '#') return true;
        }
        return false;
    }
    size_t count() const { return count_; }                      // tokens on the line, all of them
    std::string_view token(size_t k) const { return token_[k]; }  // k < Max and k < count()
    // Token k as a double (NaN and infinity included); a token that is not a
    // number is an error "<what> has 'x', not a number".
    double number(size_t k, std::string_view what) const {
        double value = 0;
        if (!parseDouble(token_[k], value)) fail(std::string(what) + " has " + notANumber(token_[k]), "fix the line");
        return value;
    }
    [[noreturn]] void fail(const std::string& fact, const std::string& fix) const {
        detail::fail(name_, "line " + std::to_string(cursor_.lineNumber()) + ": " + fact, fix);
    }

private:
    LineCursor cursor_;
    const std::string& name_;
    std::string_view token_[Max];
    size_t count_ = 0;
};

}  // namespace solidkit::io::detail
