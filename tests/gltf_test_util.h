// Helpers for tests that write their own glTF: a binary chunk with its buffer views and
// accessors, and the .glb container around a document.
#pragma once

#include "test_util.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lodtest {

struct BinWriter {
    std::string bin;
    nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
    template <class T>
    size_t add(const std::vector<T>& data, int component, const char* type, size_t count, int target = 0,
               bool minmax = false, bool normalized = false) {
        while (bin.size() % 4)
            bin.push_back('\0');
        nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size() * sizeof(T)}};
        if (target) v["target"] = target;
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        views.push_back(v);
        nlohmann::json a = {
            {"bufferView", views.size() - 1}, {"componentType", component}, {"type", type}, {"count", count}};
        if (normalized) a["normalized"] = true;
        if (minmax) {
            size_t k = data.size() / count;
            std::vector<double> lo(k, INFINITY), hi(k, -INFINITY);
            for (size_t i = 0; i < count; ++i)
                for (size_t c = 0; c < k; ++c) {
                    lo[c] = std::min(lo[c], double(data[i * k + c]));
                    hi[c] = std::max(hi[c], double(data[i * k + c]));
                }
            a["min"] = lo;
            a["max"] = hi;
        }
        accessors.push_back(a);
        return accessors.size() - 1;
    }
};

// A .glb's JSON and binary chunk.
struct Glb {
    nlohmann::json doc;
    std::string bin;
};

inline Glb read_glb(const std::string& path) {
    std::string b = slurp(path);
    Glb g;
    if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) return g;
    uint32_t length = 0, bin_length = 0;
    std::memcpy(&length, b.data() + 12, 4);
    g.doc = nlohmann::json::parse(b.substr(20, length));
    if (b.size() >= 20 + length + 8) {
        std::memcpy(&bin_length, b.data() + 20 + length, 4);
        g.bin = b.substr(20 + length + 8, bin_length);
    }
    return g;
}

inline void write_glb(const std::string& path, const nlohmann::json& doc, const std::string& bin) {
    std::string text = doc.dump();
    while (text.size() % 4)
        text.push_back(' ');
    std::string out = "glTF";
    auto u32 = [&](uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
    u32(2);
    u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
    u32(uint32_t(text.size()));
    out += "JSON" + text;
    u32(uint32_t(bin.size()));
    out.append("BIN\0", 4);
    out += bin;
    std::ofstream(path, std::ios::binary) << out;
}

// A mesh of one tiny triangle with its right-angle corner at (x, y, z) and legs d long: a scene
// with one at each corner of its box has the same box in every pose.
inline nlohmann::json marker_mesh(BinWriter& w, double x, double y, double z, double d, int material) {
    std::vector<float> p = {float(x), float(y), float(z),     float(x + d), float(y),
                            float(z), float(x), float(y + d), float(z)};
    return {{"primitives",
             {{{"attributes", {{"POSITION", w.add(p, 5126, "VEC3", 3, 34962, true)}}}, {"material", material}}}}};
}

// A skinned, animated scene whose every pose is known in closed form (docs/viewer.md,
// animation): a sheet (x in [0, 1], y in [0, 2], with texture coordinates) skinned to a root
// joint and a tip joint at y = 1 that turns about z by 90 degrees t (LINEAR, over t in [0, 1]);
// its node's own translation (0.25, 0, 0), which skinning ignores; a block on a node whose
// translation follows a CUBICSPLINE, and a child of it scaled by a STEP; two static markers at
// the corners (-1, -1, -1) and (3, 3, 1), so that every pose has the same bounding box.
//
// With `posed_at` >= 0 the same scene is written without skin or animation, each vertex where
// the clip "bend" puts it at that time (in [0, 1]), computed here from the formulas.
namespace bend {
inline double tip_angle(double t) { return 0.5 * M_PI * std::min(1.0, std::max(0.0, t)); }
// glTF 2.0's cubic Hermite spline between keys 0 (value (1.5, 0, 0), out-tangent (0, 2, 0)) and
// 1 (value (1.5, 1, 0), in-tangent (0, 0, 0)), dt = 1
inline double slider_y(double t) {
    double s = std::min(1.0, std::max(0.0, t)), s2 = s * s, s3 = s2 * s;
    return (s3 - 2 * s2 + s) * 2.0 + (-2 * s3 + 3 * s2) * 1.0;
}
inline double stepper_scale(double t) { return t < 0.4 ? 1.0 : 2.0; }
} // namespace bend

inline void write_bending_scene(const std::string& path, double posed_at = -1) {
    const bool posed = posed_at >= 0;
    const double t = posed_at;
    BinWriter w;
    nlohmann::json meshes = nlohmann::json::array(), nodes = nlohmann::json::array();
    // the sheet
    const int nx = 6, ny = 16;
    std::vector<float> pos, uv, wgt;
    std::vector<uint8_t> joints;
    for (int r = 0; r <= ny; ++r)
        for (int c = 0; c <= nx; ++c) {
            double x = double(c) / nx, y = 2.0 * r / ny;
            double w1 = std::min(1.0, std::max(0.0, y - 0.5));
            double px = x, py = y;
            if (posed) { // (1 - w1) p + w1 (R (p - (0, 1, 0)) + (0, 1, 0))
                double a = bend::tip_angle(t), qx = x, qy = y - 1;
                double tx = std::cos(a) * qx - std::sin(a) * qy, ty = std::sin(a) * qx + std::cos(a) * qy + 1;
                px = (1 - w1) * x + w1 * tx;
                py = (1 - w1) * y + w1 * ty;
            }
            pos.insert(pos.end(), {float(px), float(py), 0.0f});
            uv.insert(uv.end(), {float(x), float(y / 2)});
            joints.insert(joints.end(), {0, 1, 0, 0});
            wgt.insert(wgt.end(), {float(1 - w1), float(w1), 0.0f, 0.0f});
        }
    std::vector<uint16_t> idx;
    for (int r = 0; r < ny; ++r)
        for (int c = 0; c < nx; ++c) {
            uint16_t a = uint16_t(r * (nx + 1) + c), b = uint16_t(a + 1), d = uint16_t(a + nx + 1), e = uint16_t(d + 1);
            idx.insert(idx.end(), {a, b, e, a, e, d});
        }
    const size_t n = pos.size() / 3;
    nlohmann::json sheet_attributes = {{"POSITION", w.add(pos, 5126, "VEC3", n, 34962, true)},
                                       {"TEXCOORD_0", w.add(uv, 5126, "VEC2", n, 34962)}};
    if (!posed) {
        sheet_attributes["JOINTS_0"] = w.add(joints, 5121, "VEC4", n, 34962);
        sheet_attributes["WEIGHTS_0"] = w.add(wgt, 5126, "VEC4", n, 34962);
    }
    const size_t sheet_indices = w.add(idx, 5123, "SCALAR", idx.size(), 34963);
    meshes.push_back(
        {{"name", "sheet"},
         {"primitives", {{{"attributes", sheet_attributes}, {"indices", sheet_indices}, {"material", 0}}}}});
    // a square of side `side` at (x0, y0), as its own mesh
    auto square = [&](double x0, double y0, double side, int material) {
        std::vector<float> p = {float(x0),        float(y0),        0, float(x0 + side), float(y0),        0,
                                float(x0 + side), float(y0 + side), 0, float(x0),        float(y0 + side), 0};
        std::vector<uint16_t> i = {0, 1, 2, 0, 2, 3};
        meshes.push_back({{"primitives",
                           {{{"attributes", {{"POSITION", w.add(p, 5126, "VEC3", 4, 34962, true)}}},
                             {"indices", w.add(i, 5123, "SCALAR", 6, 34963)},
                             {"material", material}}}}});
        return meshes.size() - 1;
    };
    // the markers: tiny triangles with a corner at each corner of the box
    auto marker = [&](double x, double y, double z, double d) {
        meshes.push_back(marker_mesh(w, x, y, z, d, 1));
        return meshes.size() - 1;
    };
    nlohmann::json scene_nodes = nlohmann::json::array();
    if (!posed) {
        const size_t block = square(0, 0, 0.2, 1);
        nodes = {{{"name", "sheet"}, {"mesh", 0}, {"skin", 0}, {"translation", {0.25, 0, 0}}},
                 {{"name", "root"}, {"children", {2}}},
                 {{"name", "tip"}, {"translation", {0, 1, 0}}},
                 {{"name", "slider"}, {"mesh", block}, {"translation", {1.5, 0, 0}}, {"children", {4}}},
                 {{"name", "stepper"}, {"mesh", block}, {"translation", {0.5, 0, 0}}}};
        scene_nodes = {0, 1, 3};
    } else {
        const double y = bend::slider_y(t), s = bend::stepper_scale(t);
        nodes = {{{"name", "sheet"}, {"mesh", 0}},
                 {{"name", "slider"}, {"mesh", square(1.5, y, 0.2, 1)}},
                 {{"name", "stepper"}, {"mesh", square(2.0, y, 0.2 * s, 1)}}};
        scene_nodes = {0, 1, 2};
    }
    nodes.push_back({{"name", "low marker"}, {"mesh", marker(-1, -1, -1, 0.05)}});
    nodes.push_back({{"name", "high marker"}, {"mesh", marker(3, 3, 1, -0.05)}});
    scene_nodes.push_back(nodes.size() - 2);
    scene_nodes.push_back(nodes.size() - 1);
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "lodlab tests"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", scene_nodes}}}},
        {"nodes", nodes},
        {"materials",
         {{{"name", "sheet"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.5, 0.2, 1.0}}}}},
          {{"name", "block"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.5, 0.9, 1.0}}}}}}},
        {"meshes", meshes},
    };
    if (!posed) {
        std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                                  1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
        doc["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", w.add(ibm, 5126, "MAT4", 2)}}};
        const float h = float(std::sqrt(0.5));
        std::vector<float> times = {0, 1}, turns = {0, 0, 0, 1, 0, 0, h, h};
        // CUBICSPLINE: in-tangent, value, out-tangent per key
        std::vector<float> slide = {0, 0, 0, 1.5f, 0, 0, 0, 2, 0, 0, 0, 0, 1.5f, 1, 0, 0, 0, 0};
        std::vector<float> step_times = {0, 0.4f}, scales = {1, 1, 1, 2, 2, 2};
        size_t t_acc = w.add(times, 5126, "SCALAR", 2, 0, true), st_acc = w.add(step_times, 5126, "SCALAR", 2, 0, true);
        doc["animations"] = {
            {{"name", "bend"},
             {"samplers",
              {{{"input", t_acc}, {"output", w.add(turns, 5126, "VEC4", 2)}},
               {{"input", t_acc}, {"output", w.add(slide, 5126, "VEC3", 6)}, {"interpolation", "CUBICSPLINE"}},
               {{"input", st_acc}, {"output", w.add(scales, 5126, "VEC3", 2)}, {"interpolation", "STEP"}}}},
             {"channels",
              {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}},
               {{"sampler", 1}, {"target", {{"node", 3}, {"path", "translation"}}}},
               {{"sampler", 2}, {"target", {{"node", 4}, {"path", "scale"}}}}}}}};
    }
    doc["accessors"] = w.accessors;
    doc["bufferViews"] = w.views;
    doc["buffers"] = {{{"byteLength", w.bin.size()}}};
    write_glb(path, doc, w.bin);
}

// A scene with morph targets whose every pose is known in closed form (docs/viewer.md,
// animation): one mesh, a grid over [0, 1]^2 facing +z with normals and texture coordinates,
// with two targets:
//   - "bulge": z += 0.3 sin(pi x) sin(pi y), with the normals of that surface (a dense accessor);
//   - "stretch": x += 0.25 on the column x = 1 only (a sparse accessor without a buffer view);
// and weights (1, 1) on the mesh. It is drawn twice:
//   - node "wave" (scaled by (1.5, 1, 1), turned 30 degrees about z, moved to (-2, 0, 0)) with
//     its own weights (0.25, 0), which the clip "wave" animates LINEAR from (0, 0) at t = 0 to
//     (1, 0.5) at t = 1;
//   - node "still" at (1, 0, 0), which keeps the mesh's weights;
// with two static markers at (-2.7, -0.2, -0.5) and (2.5, 2, 0.5) so that every pose has the same
// box.
//
// With `posed_at` >= 0 the same scene is written without targets or animation, each vertex and
// normal morphed as the clip puts it at that time (in [0, 1]); `posed_at` = 2: as the file's own
// weights put them (the rest pose).
namespace wave {
inline double bulge(double x, double y) { return 0.3 * std::sin(M_PI * x) * std::sin(M_PI * y); }
inline void bulge_normal(double x, double y, double n[3]) {
    double gx = 0.3 * M_PI * std::cos(M_PI * x) * std::sin(M_PI * y);
    double gy = 0.3 * M_PI * std::sin(M_PI * x) * std::cos(M_PI * y);
    double l = std::sqrt(gx * gx + gy * gy + 1);
    n[0] = -gx / l;
    n[1] = -gy / l;
    n[2] = 1 / l;
}
} // namespace wave

inline void write_morphing_scene(const std::string& path, double posed_at = -1) {
    const bool posed = posed_at >= 0;
    BinWriter w;
    const int nx = 8, ny = 8;
    auto grid = [&](double w0, double w1, bool targets) {
        std::vector<float> pos, nrm, uv, d0, n0;
        std::vector<uint16_t> stretched;
        std::vector<float> stretch;
        for (int r = 0; r <= ny; ++r)
            for (int c = 0; c <= nx; ++c) {
                double x = double(c) / nx, y = double(r) / ny, bn[3];
                wave::bulge_normal(x, y, bn);
                double dn[3] = {bn[0], bn[1], bn[2] - 1};
                double px = x + (c == nx ? w1 * 0.25 : 0.0), pz = w0 * wave::bulge(x, y);
                double m[3] = {w0 * dn[0], w0 * dn[1], 1 + w0 * dn[2]};
                double l = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                pos.insert(pos.end(), {float(px), float(y), float(pz)});
                nrm.insert(nrm.end(), {float(m[0] / l), float(m[1] / l), float(m[2] / l)});
                uv.insert(uv.end(), {float(x), float(y)});
                d0.insert(d0.end(), {0.0f, 0.0f, float(wave::bulge(x, y))});
                n0.insert(n0.end(), {float(dn[0]), float(dn[1]), float(dn[2])});
                if (c == nx) {
                    stretched.push_back(uint16_t(r * (nx + 1) + c));
                    stretch.insert(stretch.end(), {0.25f, 0.0f, 0.0f});
                }
            }
        std::vector<uint16_t> idx;
        for (int r = 0; r < ny; ++r)
            for (int c = 0; c < nx; ++c) {
                uint16_t a = uint16_t(r * (nx + 1) + c), b = uint16_t(a + 1), d = uint16_t(a + nx + 1),
                         e = uint16_t(d + 1);
                idx.insert(idx.end(), {a, b, e, a, e, d});
            }
        const size_t n = pos.size() / 3;
        nlohmann::json prim = {{"attributes",
                                {{"POSITION", w.add(pos, 5126, "VEC3", n, 34962, true)},
                                 {"NORMAL", w.add(nrm, 5126, "VEC3", n, 34962)},
                                 {"TEXCOORD_0", w.add(uv, 5126, "VEC2", n, 34962)}}},
                               {"indices", w.add(idx, 5123, "SCALAR", idx.size(), 34963)},
                               {"material", 0}};
        if (targets) {
            const size_t bulge = w.add(d0, 5126, "VEC3", n, 34962, true);
            const size_t bulge_normals = w.add(n0, 5126, "VEC3", n, 34962);
            // the sparse target: indices and values in views of their own, no view of its own
            const size_t iv = w.views.size();
            w.add(stretched, 5123, "SCALAR", stretched.size());
            const size_t vv = w.views.size();
            w.add(stretch, 5126, "VEC3", stretched.size());
            w.accessors.push_back({{"componentType", 5126},
                                   {"type", "VEC3"},
                                   {"count", n},
                                   {"min", {0, 0, 0}},
                                   {"max", {0.25, 0, 0}},
                                   {"sparse",
                                    {{"count", stretched.size()},
                                     {"indices", {{"bufferView", iv}, {"componentType", 5123}}},
                                     {"values", {{"bufferView", vv}}}}}});
            prim["targets"] = {{{"POSITION", bulge}, {"NORMAL", bulge_normals}},
                               {{"POSITION", w.accessors.size() - 1}}};
        }
        return prim;
    };
    const double turn = M_PI / 6;
    const nlohmann::json wave_rotation = {0, 0, std::sin(turn / 2), std::cos(turn / 2)};
    nlohmann::json meshes = nlohmann::json::array(), nodes = nlohmann::json::array();
    if (!posed) {
        meshes.push_back({{"name", "wave"}, {"primitives", {grid(0, 0, true)}}, {"weights", {1.0, 1.0}}});
        nodes.push_back({{"name", "wave"},
                         {"mesh", 0},
                         {"translation", {-2, 0, 0}},
                         {"rotation", wave_rotation},
                         {"scale", {1.5, 1, 1}},
                         {"weights", {0.25, 0.0}}});
        nodes.push_back({{"name", "still"}, {"mesh", 0}, {"translation", {1, 0, 0}}});
    } else {
        const double t = std::min(1.0, posed_at);
        const double w0 = posed_at > 1 ? 0.25 : t, w1 = posed_at > 1 ? 0.0 : 0.5 * t;
        meshes.push_back({{"name", "wave"}, {"primitives", {grid(w0, w1, false)}}});
        meshes.push_back({{"name", "still"}, {"primitives", {grid(1, 1, false)}}});
        nodes.push_back({{"name", "wave"},
                         {"mesh", 0},
                         {"translation", {-2, 0, 0}},
                         {"rotation", wave_rotation},
                         {"scale", {1.5, 1, 1}}});
        nodes.push_back({{"name", "still"}, {"mesh", 1}, {"translation", {1, 0, 0}}});
    }
    meshes.push_back(marker_mesh(w, -2.7, -0.2, -0.5, 0.05, 1));
    meshes.push_back(marker_mesh(w, 2.5, 2, 0.5, -0.05, 1));
    nodes.push_back({{"name", "low marker"}, {"mesh", meshes.size() - 2}});
    nodes.push_back({{"name", "high marker"}, {"mesh", meshes.size() - 1}});
    nlohmann::json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "lodlab tests"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1, 2, 3}}}}},
        {"nodes", nodes},
        {"materials",
         {{{"name", "wave"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.9, 0.5, 0.2, 1.0}}}}},
          {{"name", "marker"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.5, 0.9, 1.0}}}}}}},
        {"meshes", meshes},
    };
    if (!posed) {
        std::vector<float> times = {0, 1}, weights = {0, 0, 1, 0.5f};
        doc["animations"] = {
            {{"name", "wave"},
             {"samplers",
              {{{"input", w.add(times, 5126, "SCALAR", 2, 0, true)}, {"output", w.add(weights, 5126, "SCALAR", 4)}}}},
             {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
    }
    doc["accessors"] = w.accessors;
    doc["bufferViews"] = w.views;
    doc["buffers"] = {{{"byteLength", w.bin.size()}}};
    write_glb(path, doc, w.bin);
}

} // namespace lodtest
