// Internal to src/io: the small, fast text scanning the own readers share.
// Numbers are parsed with std::from_chars: exact (correctly rounded to double),
// locale-independent, and several times faster than iostreams.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

namespace solidkit::io::detail {

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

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

// Parses all of `token` as a double (a leading '+' allowed). False when the
// token is not a number or has trailing characters. NaN and infinity parse;
// callers reject them with the line number.
inline bool parseDouble(std::string_view token, double& out) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
    auto [ptr, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && ptr == e && b < e;
}

template <class Int>
bool parseInteger(std::string_view token, Int& out) {
    const char* b = token.data();
    const char* e = b + token.size();
    if (b < e && *b == '+') ++b;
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

}  // namespace solidkit::io::detail
