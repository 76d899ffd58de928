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

    // Next line with at least one token, split into tokens. False at end of data.
    bool next_line(std::vector<std::string_view>& tokens) {
        while (pos_ < s_.size()) {
            size_t end = pos_;
            while (end < s_.size() && s_[end] != '\n' && s_[end] != '\r')
                ++end;
            std::string_view line(s_.data() + pos_, end - pos_);
            pos_ = end;
            if (pos_ < s_.size() && s_[pos_] == '\r') {
                ++pos_;
                if (pos_ < s_.size() && s_[pos_] == '\n') ++pos_; // CRLF
            } else if (pos_ < s_.size()) {
                ++pos_; // LF
            }
            ++line_number_;
            size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            tokens.clear();
            size_t i = 0;
            while (i < line.size()) {
                while (i < line.size() && is_space(line[i]))
                    ++i;
                size_t j = i;
                while (j < line.size() && !is_space(line[j]))
                    ++j;
                if (j > i) tokens.emplace_back(line.data() + i, j - i);
                i = j;
            }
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
