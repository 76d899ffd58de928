// lodlab core, internal: the line scanner and number parsing shared by the text readers (OFF,
// ASCII PLY). Every parse is checked: a token that is not wholly a number is refused.
#pragma once

#include "lodlab/mesh.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace lod {
namespace detail {

// Rejects data that is clearly not a text mesh (NUL bytes: binary garbage or UTF-16).
inline void require_text(std::string_view bytes, size_t begin, const std::string& name) {
    size_t n = std::min(bytes.size(), begin + (size_t(1) << 16));
    for (size_t i = begin; i < n; ++i)
        if (bytes[i] == '\0')
            throw InputError(name, "binary data where text was expected (UTF-16 or not a mesh file?)");
}

// The C locale's white space (std::isspace without its locale lookup per byte).
inline bool is_space(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

// Line-oriented scanner; '\n', '\r\n' and a lone '\r' all end a line; '#' starts a comment.
class TextScanner {
public:
    TextScanner(std::string_view bytes, size_t begin, const std::string& name) : s_(bytes), pos_(begin), name_(name) {}

    // Next line with at least one token, split into tokens. False at end of data. One pass over
    // the bytes: the line's end, its comment and its tokens are found together.
    bool next_line(std::vector<std::string_view>& tokens) {
        const char* d = s_.data();
        const size_t n = s_.size();
        while (pos_ < n) {
            tokens.clear();
            size_t i = pos_;
            while (i < n) {
                const char c = d[i];
                if (c == '\n' || c == '\r') break;
                if (c == '#') { // a comment, to the end of the line
                    while (i < n && d[i] != '\n' && d[i] != '\r')
                        ++i;
                    break;
                }
                if (is_space(c)) {
                    ++i;
                    continue;
                }
                size_t j = i + 1;
                while (j < n && !is_space(d[j]) && d[j] != '#') // is_space holds '\n' and '\r'
                    ++j;
                tokens.emplace_back(d + i, j - i);
                i = j;
            }
            pos_ = i;
            if (pos_ < n && d[pos_] == '\r') {
                ++pos_;
                if (pos_ < n && d[pos_] == '\n') ++pos_; // CRLF
            } else if (pos_ < n) {
                ++pos_; // LF
            }
            ++line_number_;
            if (!tokens.empty()) return true;
        }
        return false;
    }

    size_t line_number() const { return line_number_; }
    size_t remaining_bytes() const { return s_.size() - pos_; }
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(name_, "line " + std::to_string(line_number_) + ": " + problem);
    }

private:
    std::string_view s_;
    size_t pos_;
    size_t line_number_ = 0;
    const std::string& name_;
};

// Numbers: std::from_chars (locale-free, correctly rounded as strtod is), and where it does not
// take the whole token (a leading '+', hexadecimal, "inf"), strtod and strtoll as before.
inline bool parse_double(std::string_view t, double* out) {
    if (t.empty() || t.size() > 64) return false;
    {
        double v;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc() && end == t.data() + t.size()) {
            *out = v;
            return true;
        }
    }
    char buf[65];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = 0;
    char* end = nullptr;
    errno = 0;
    double v = std::strtod(buf, &end);
    if (end != buf + t.size()) return false;
    *out = v;
    return true;
}

inline bool parse_int(std::string_view t, long long* out) {
    if (t.empty() || t.size() > 20) return false;
    {
        long long v;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec == std::errc() && end == t.data() + t.size()) {
            *out = v;
            return true;
        }
    }
    char buf[21];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = 0;
    char* end = nullptr;
    errno = 0;
    long long v = std::strtoll(buf, &end, 10);
    if (end != buf + t.size() || errno == ERANGE) return false;
    *out = v;
    return true;
}

inline void check_finite(double v, size_t vertex, const std::string& name) {
    if (!std::isfinite(v) || std::fabs(v) > 3.0e38)
        throw InputError(name, "vertex " + std::to_string(vertex) + " has a non-finite coordinate");
}

inline void check_index(long long index, size_t vertex_count, size_t face, const std::string& name) {
    if (index < 0 || (unsigned long long)index >= vertex_count)
        throw InputError(name, "face " + std::to_string(face) + " has vertex index " + std::to_string(index) +
                                   " outside 0.." + std::to_string(vertex_count == 0 ? 0 : vertex_count - 1));
}

} // namespace detail
} // namespace lod
