// lodlab core: whole-file reads and atomic writes (temporary file + rename), shared by every
// reader and writer and by .lodseq.
#include "io/formats.h"
#include "lodlab/io.h"
#include "util/flat_map.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace lod {

std::string file_extension(const std::string& path) {
    size_t slash = path.find_last_of("/\\");
    size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext)
        c = char(std::tolower((unsigned char)c));
    return ext;
}

std::string read_file(const std::string& path) {
    // one read into a buffer of the file's size (a stream's copy costs a third of a large read)
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    std::string bytes;
    struct stat st {};
    if (::fstat(::fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        std::fclose(f);
        throw InputError(path, "cannot open: it is a directory");
    }
    if (S_ISREG(st.st_mode)) bytes.resize(size_t(st.st_size));
    size_t got = bytes.empty() ? 0 : std::fread(&bytes[0], 1, bytes.size(), f);
    bytes.resize(got);
    // whatever is there beyond (a file that grew, a pipe), in blocks
    char block[1 << 16];
    for (size_t n; (n = std::fread(block, 1, sizeof block, f)) > 0;)
        bytes.append(block, n);
    const bool bad = std::ferror(f) != 0;
    std::fclose(f);
    if (bad) throw InputError(path, "read error");
    return bytes;
}

namespace detail {

FileBuffer::FileBuffer(const std::string& path) {
    // below it, read_file's string is as good (and HugePageAllocator takes plain memory)
    constexpr size_t kLarge = HugePageAllocator<char>::kLarge;
    struct stat st {};
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && size_t(st.st_size) >= kLarge) {
        // one byte more than the file holds: reading it tells a file that grew meanwhile
        mapped_ = size_t(st.st_size) + 1;
        map_ = HugePageAllocator<char>().allocate(mapped_);
        bool failed = false;
        while (size_ < mapped_) {
            ssize_t n = ::read(fd, map_ + size_, mapped_ - size_);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                failed = n < 0;
                break;
            }
            size_ += size_t(n);
        }
        if (failed || size_ == mapped_) { // an error, or more than fstat said: the plain way
            HugePageAllocator<char>().deallocate(map_, mapped_);
            map_ = nullptr;
            size_ = mapped_ = 0;
        }
    }
    if (fd >= 0) ::close(fd);
    if (!map_) copy_ = read_file(path); // and its messages for what cannot be opened or read
}

FileBuffer::~FileBuffer() {
    if (map_) HugePageAllocator<char>().deallocate(map_, mapped_);
}

} // namespace detail

void write_file_atomic(const std::string& path, const std::string& bytes) {
    std::string tmp = path + ".tmp." + std::to_string(::getpid());
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw InputError(path, std::string("cannot write: ") + std::strerror(errno));
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        int err = errno;
        std::remove(tmp.c_str());
        throw InputError(path, std::string("cannot write: ") + std::strerror(err));
    }
}

namespace detail {

std::string directory_of(const std::string& path) {
    size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string base_name(const std::string& path) {
    size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string file_stem(const std::string& path) {
    std::string b = base_name(path);
    size_t dot = b.find_last_of('.');
    return dot == std::string::npos ? b : b.substr(0, dot);
}

std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    while (!text.empty() && (text.back() == ' ' || text.back() == '.'))
        text.pop_back();
    return text;
}

std::string extension_of_mime(const std::string& mime) { return mime == "image/jpeg" ? "jpg" : "png"; }

std::string missing_texture_warning(const std::string& path, const std::string& material) {
    return "texture " + path + " of material '" + material + "' is missing: its colour is drawn instead";
}

std::string missing_texture_warning(const Material& material) {
    return missing_texture_warning(material.base_color_texture, material.name);
}

std::string TextureNames::unique(std::string name) {
    std::string stem = name, ext;
    size_t dot = name.find_last_of('.');
    if (dot != std::string::npos && dot > 0) {
        stem = name.substr(0, dot);
        ext = name.substr(dot);
    }
    for (int k = 2; std::find(taken_.begin(), taken_.end(), name) != taken_.end(); ++k)
        name = stem + "_" + std::to_string(k) + ext;
    taken_.push_back(name);
    return name;
}

std::string TextureNames::for_file(const std::string& path, bool* fresh) {
    for (const auto& f : files_)
        if (f.first == path) {
            *fresh = false;
            return f.second;
        }
    std::string name = unique(base_name(path));
    files_.emplace_back(path, name);
    *fresh = true;
    return name;
}

std::string TextureNames::for_bytes(const std::string& bytes, const std::string& stem, const std::string& ext,
                                    bool* fresh) {
    for (const auto& b : blobs_)
        if (b.first == bytes) {
            *fresh = false;
            return b.second;
        }
    std::string name = unique(stem + "_image" + std::to_string(blobs_.size()) + "." + ext);
    blobs_.emplace_back(bytes, name);
    *fresh = true;
    return name;
}

bool is_regular_file(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool read_regular_file(const std::string& path, size_t max_bytes, std::string* bytes) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || size_t(st.st_size) > max_bytes) return false;
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) return false;
    *bytes = ss.str();
    return true;
}

} // namespace detail
} // namespace lod
