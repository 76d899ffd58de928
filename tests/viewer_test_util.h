// Helpers shared by the lodview tests (test_capture.cpp: headless; test_window.cpp: the window
// under Xvfb): pictures, JSON sidecars, running lodview.
#pragma once

#include "test_util.h"

#include <gtest/gtest.h>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

namespace viewertest {

/// stb_image's loader (defined in viewer_test_util.cpp, the one file that compiles stb).
unsigned char* load_rgb(const char* path, int* w, int* h);
void free_rgb(unsigned char* data);

struct Picture {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    bool ok() const { return w > 0; }
    // object pixels: anything that is not the background colour
    std::vector<bool> mask() const {
        std::vector<bool> m(size_t(w) * h);
        const unsigned char* bg = &rgb[0];
        for (size_t i = 0; i < m.size(); ++i)
            m[i] =
                std::abs(rgb[3 * i] - bg[0]) + std::abs(rgb[3 * i + 1] - bg[1]) + std::abs(rgb[3 * i + 2] - bg[2]) > 12;
        return m;
    }
};

inline Picture load(const std::string& path) {
    Picture p;
    unsigned char* data = load_rgb(path.c_str(), &p.w, &p.h);
    if (!data) return Picture();
    p.rgb.assign(data, data + size_t(p.w) * p.h * 3);
    free_rgb(data);
    return p;
}

inline double iou(const Picture& a, const Picture& b) {
    auto ma = a.mask(), mb = b.mask();
    size_t inter = 0, uni = 0;
    for (size_t i = 0; i < ma.size(); ++i) {
        inter += ma[i] && mb[i];
        uni += ma[i] || mb[i];
    }
    return uni ? double(inter) / double(uni) : 0.0;
}

// The mean difference of the colour channels (0..255) over the pixels both pictures cover;
// *both: how many they are.
inline double shade_difference(const Picture& a, const Picture& b, size_t* both) {
    auto ma = a.mask(), mb = b.mask();
    double diff = 0;
    *both = 0;
    for (size_t i = 0; i < ma.size() && i < mb.size(); ++i)
        if (ma[i] && mb[i]) {
            ++*both;
            for (int c = 0; c < 3; ++c)
                diff += std::abs(int(a.rgb[3 * i + size_t(c)]) - int(b.rgb[3 * i + size_t(c)]));
        }
    return *both ? diff / double(3 * *both) : 0.0;
}

inline double coverage(const Picture& p) {
    auto m = p.mask();
    return double(std::count(m.begin(), m.end(), true)) / double(m.size());
}

inline std::string lodview() { return LODVIEW_BINARY; }

inline lodtest::CommandResult capture(const std::string& dir, const std::string& name, const std::string& args) {
    return lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") + " --size 320x240 --out " + dir +
                        "/" + name + ".png " + args);
}

// JSON through a parser, its keys in the order written (a parse error fails the test).
using Json = nlohmann::ordered_json;
inline Json parse(const std::string& text) { return Json::parse(text); }
inline Json read_json(const std::string& path) { return Json::parse(lod::read_file(path)); }

// Every value of `key` anywhere in the document, in document order.
inline void collect(const Json& j, const std::string& key, std::vector<Json>* out) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (it.key() == key) out->push_back(it.value());
            collect(it.value(), key, out);
        }
    } else if (j.is_array()) {
        for (const Json& e : j)
            collect(e, key, out);
    }
}
inline std::vector<Json> values_of(const Json& j, const std::string& key) {
    std::vector<Json> out;
    collect(j, key, &out);
    return out;
}

// A top-level number of a JSON object (-1 when it is missing).
inline double json_number(const std::string& json, const std::string& key) {
    Json j = parse(json);
    return j.contains(key) && j[key].is_number() ? j[key].get<double>() : -1.0;
}

/// A headless cow field (320x240, 2 frames) with `args`; its JSON.
inline std::string cow_field(const std::string& args) {
    auto r = lodtest::run(lodview() + " --headless --mesh " + lodtest::asset("cow.off") +
                          " --scene field --frames 2 --size 320x240 --json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
}

// ===========================================================================================
// The real window, under Xvfb: bootstrap installs xvfb and xauth, so CI runs it.
// --screenshot-after writes the whole window (panel and labels included) and a JSON sidecar.
// ===========================================================================================

inline bool have_xvfb() { return lodtest::run("command -v xvfb-run").exit_code == 0; }

// The window under Xvfb, `cwd` its working directory (where its screenshots and saved levels go).
inline lodtest::CommandResult window(const std::string& args, const std::string& png, const std::string& cwd = ".") {
    // -n from the pid: two tests started at once (ctest -j) do not race for the same display
    std::string server = std::to_string(100 + ::getpid() % 700);
    // a fresh config directory: the window's imgui.ini and recent files stay out of the user's
    std::string config = lodtest::temp_dir();
    return lodtest::run("cd " + cwd + " && XDG_CONFIG_HOME=" + config + " timeout 120 xvfb-run -a -n " + server +
                        " -s '-screen 0 1280x800x24' " + std::string(LODVIEW_BINARY) + " " + args +
                        " --screenshot-after 3 --out " + png);
}

// The 3D view's centre in window pixels, from a capture's sidecar ("view": x, y, width, height).
inline std::array<int, 2> view_centre(const Json& json) {
    const Json& v = json.at("view");
    return {v[0].get<int>() + v[2].get<int>() / 2, v[1].get<int>() + v[3].get<int>() / 2};
}

// A left drag from (x0, y) to (x1, y) in `steps` moves, one event a frame from `frame` on.
inline std::string drag(int frame, int x0, int x1, int y, int steps) {
    std::string s = std::to_string(frame) + " move " + std::to_string(x0) + " " + std::to_string(y) + "\n" +
                    std::to_string(frame + 1) + " button left press\n";
    for (int i = 1; i <= steps; ++i)
        s += std::to_string(frame + 1 + i) + " move " + std::to_string(x0 + (x1 - x0) * i / steps) + " " +
             std::to_string(y) + "\n";
    return s + std::to_string(frame + 2 + steps) + " button left release\n";
}

// Pixels whose colour is within `tolerance` of `rgb` on every channel.
inline size_t pixels_near(const Picture& p, int r, int g, int b, int tolerance) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < p.rgb.size(); i += 3)
        n += std::abs(p.rgb[i] - r) <= tolerance && std::abs(p.rgb[i + 1] - g) <= tolerance &&
             std::abs(p.rgb[i + 2] - b) <= tolerance;
    return n;
}

// Pixels where one channel leads the other two by `margin`: 0 red, 2 blue.
inline size_t dominant(const Picture& p, int channel, int margin) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < p.rgb.size(); i += 3) {
        int c = p.rgb[i + size_t(channel)], a = p.rgb[i + size_t((channel + 1) % 3)],
            b = p.rgb[i + size_t((channel + 2) % 3)];
        n += c > a + margin && c > b + margin;
    }
    return n;
}

} // namespace viewertest
