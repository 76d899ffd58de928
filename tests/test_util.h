// Shared helpers for the lodlab tests: tiny inline meshes and running the CLI.
#pragma once

#include "lodlab/io.h"
#include "lodlab/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace lodtest {

inline std::string asset(const std::string& name) { return std::string(LODLAB_ASSETS) + "/" + name; }

inline lod::Mesh make_mesh(std::vector<float> positions, std::vector<uint32_t> indices) {
    lod::Mesh m;
    m.positions = std::move(positions);
    m.indices = std::move(indices);
    return m;
}

/// Regular tetrahedron, consistently oriented (outward normals).
inline lod::Mesh tetrahedron() {
    return make_mesh({1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1}, {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2});
}

/// Apex (vertex 0) at height h over a closed ring of n vertices, plus a bottom cap vertex
/// (index n + 1) so that every vertex is a Centre vertex: a closed double cone ("bipyramid").
inline lod::Mesh bipyramid(int n, float h, float bottom = -1.0f) {
    std::vector<float> p = {0, 0, h};
    for (int k = 0; k < n; ++k) {
        float a = float(2 * M_PI * k / n);
        p.insert(p.end(), {std::cos(a), std::sin(a), 0.0f});
    }
    p.insert(p.end(), {0, 0, bottom});
    std::vector<uint32_t> t;
    for (int k = 0; k < n; ++k) {
        uint32_t a = 1 + k, b = 1 + (k + 1) % n;
        t.insert(t.end(), {0u, a, b});
        t.insert(t.end(), {uint32_t(n + 1), b, a});
    }
    return make_mesh(p, t);
}

/// An open fan: centre vertex 0 at height h with n triangles over an arc (n + 1 rim vertices).
inline lod::Mesh open_fan(int n, float h) {
    std::vector<float> p = {0, 0, h};
    for (int k = 0; k <= n; ++k) {
        float a = float(M_PI * k / n);
        p.insert(p.end(), {std::cos(a), std::sin(a), 0.0f});
    }
    std::vector<uint32_t> t;
    for (int k = 0; k < n; ++k)
        t.insert(t.end(), {0u, uint32_t(1 + k), uint32_t(2 + k)});
    return make_mesh(p, t);
}

/// A regular grid of (n+1) x (n+1) vertices in the plane z = bump(x, y): an open sheet.
inline lod::Mesh grid(int n, float bump = 0.0f) {
    std::vector<float> p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float x = float(i) / float(n), y = float(j) / float(n);
            p.insert(p.end(), {x, y, bump * std::sin(3.0f * x) * std::cos(2.0f * y)});
        }
    std::vector<uint32_t> t;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
            t.insert(t.end(), {a, b, d, a, d, c});
        }
    return make_mesh(p, t);
}

/// A height field over [0, 1]², z = a sin(fx x) cos(fy y) on grid(n)'s vertices, with a wedge a
/// vertex: planar texture coordinates lo + span (x, y) and the surface's analytic unit normals.
inline lod::Mesh textured_height_field(int n, double a, double fx, double fy, double lo = 0.0, double span = 1.0) {
    lod::Mesh m = grid(n);
    const size_t nv = m.vertex_count();
    m.wedges.vertex.resize(nv);
    for (uint32_t v = 0; v < nv; ++v)
        m.wedges.vertex[v] = v;
    m.wedges.corner = m.indices;
    for (size_t v = 0; v < nv; ++v) {
        const double x = m.positions[3 * v], y = m.positions[3 * v + 1];
        m.positions[3 * v + 2] = float(a * std::sin(fx * x) * std::cos(fy * y));
        const double zx = a * fx * std::cos(fx * x) * std::cos(fy * y),
                     zy = -a * fy * std::sin(fx * x) * std::sin(fy * y);
        const double len = std::sqrt(zx * zx + zy * zy + 1);
        m.wedges.uv.insert(m.wedges.uv.end(), {float(lo + span * x), float(lo + span * y)});
        m.wedges.normal.insert(m.wedges.normal.end(), {float(-zx / len), float(-zy / len), float(1 / len)});
    }
    return m;
}

struct CommandResult {
    int exit_code = -1;
    std::string out;
    std::string err;
};

/// Runs a shell command, capturing stdout and stderr separately.
inline CommandResult run(const std::string& command, const std::string& stdin_text = "") {
    char err_path[] = "/tmp/lodlab_test_err_XXXXXX";
    int fd = mkstemp(err_path);
    close(fd);
    std::string full = command + " 2>" + err_path;
    std::string in_file;
    if (!stdin_text.empty()) {
        char in_path[] = "/tmp/lodlab_test_in_XXXXXX";
        int ifd = mkstemp(in_path);
        if (write(ifd, stdin_text.data(), stdin_text.size()) < 0) {
        }
        close(ifd);
        full += std::string(" <") + in_path;
        in_file = in_path;
    } else {
        full += " </dev/null";
    }
    CommandResult r;
    FILE* p = popen(full.c_str(), "r");
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        r.out.append(buf, n);
    int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    FILE* e = fopen(err_path, "rb");
    while ((n = fread(buf, 1, sizeof buf, e)) > 0)
        r.err.append(buf, n);
    fclose(e);
    std::remove(err_path);
    if (!in_file.empty()) std::remove(in_file.c_str());
    return r;
}

#ifdef LODLAB_BINARY // CLI tests only: the core tests use the library alone
inline std::string lodlab() { return LODLAB_BINARY; }
#endif

inline bool file_exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }

/// A whole file's bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

/// The temporary directories a test process made, removed with everything in them when it
/// exits (kept when LODLAB_KEEP_TEST_FILES is set, to look at what a failing test wrote).
class TempDirs {
public:
    void add(const std::string& path) {
        std::lock_guard<std::mutex> lock(mutex_);
        paths_.push_back(path);
    }
    ~TempDirs() {
        if (std::getenv("LODLAB_KEEP_TEST_FILES")) return;
        for (const std::string& p : paths_) {
            std::error_code ec;
            std::filesystem::remove_all(p, ec);
        }
    }

private:
    std::mutex mutex_;
    std::vector<std::string> paths_;
};

inline TempDirs& temp_dirs() {
    static TempDirs dirs;
    return dirs;
}

/// A fresh empty temporary directory, removed when the test process exits.
inline std::string temp_dir() {
    char path[] = "/tmp/lodlab_test_XXXXXX";
    if (!mkdtemp(path)) {
        std::perror("mkdtemp");
        std::abort();
    }
    temp_dirs().add(path);
    return path;
}

// Same triangles (as position triples), whatever the vertex numbering.
inline std::vector<std::array<float, 9>> triangle_soup(const lod::Mesh& m) {
    std::vector<std::array<float, 9>> soup;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        std::array<std::array<float, 3>, 3> c;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                c[k][j] = m.positions[3 * m.indices[3 * t + k] + j];
        // rotate so the smallest corner comes first (keeps orientation)
        int s = 0;
        for (int k = 1; k < 3; ++k)
            if (c[k] < c[s]) s = k;
        std::array<float, 9> f;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                f[3 * k + j] = c[(s + k) % 3][j];
        soup.push_back(f);
    }
    std::sort(soup.begin(), soup.end());
    return soup;
}

} // namespace lodtest
