// lodlab bake-normals: the full-resolution surface's normals baked into an object-space normal
// map over its texture coordinates (lodlab/normal_map.h; Cohen, Olano & Manocha 1998), one PNG a
// material, for an engine to draw every level of the LOD chain with.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/normal_map.h"

#include <stb_image_write.h>

#include <cctype>
#include <cstdio>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::UsageError;

namespace lodcli {

namespace {

// A material's name as a file name's part: letters, digits, '-' and '_' kept, the rest '_'.
std::string file_part(const std::string& name) {
    std::string out;
    for (char c : name)
        out += (std::isalnum((unsigned char)c) || c == '-' || c == '_') ? c : '_';
    return out.substr(0, 64);
}

// One layer as an RGBA PNG: rgb (n + 1) / 2, alpha 255 on the map; off it (0.5, 0.5, 1) and
// alpha 0.
std::string encode_layer(const NormalMap& map, int layer) {
    const size_t texels = size_t(map.size) * size_t(map.size);
    std::vector<unsigned char> rgba(4 * texels);
    const std::vector<unsigned char>& in = map.layers[size_t(layer)];
    for (size_t i = 0; i < texels; ++i) {
        const bool on = in[4 * i + 3] != 0;
        rgba[4 * i + 0] = on ? in[4 * i + 0] : 128;
        rgba[4 * i + 1] = on ? in[4 * i + 1] : 128;
        rgba[4 * i + 2] = on ? in[4 * i + 2] : 255;
        rgba[4 * i + 3] = on ? 255 : 0;
    }
    std::string bytes;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
        },
        &bytes, map.size, map.size, 4, rgba.data(), map.size * 4);
    return bytes;
}

int run_bake(const std::string& input, const std::string& out, int size, const InputArgs& args, bool json) {
    if (file_extension(out) != "png") throw UsageError("-o must name a .png file");
    Mesh mesh = read_input(input, args);
    NormalMapOptions options;
    options.size = size;
    const NormalMap map = bake_normal_map(mesh, options);
    if (map.empty()) throw InputError(input, "no texture coordinates to bake a normal map over");
    // every file encoded before any is written: no partial output
    const std::string stem = out.substr(0, out.size() - 4);
    struct File {
        std::string path, material, bytes;
    };
    std::vector<File> files;
    for (size_t m = 0; m < map.layer_of_material.size(); ++m) {
        const int layer = map.layer_of_material[m];
        if (layer < 0) continue;
        const std::string name = m < mesh.materials.size() ? mesh.materials[m].name : "";
        std::string path = map.layers.size() == 1 ? out : stem + "_" + std::to_string(m);
        if (map.layers.size() > 1 && !file_part(name).empty()) path += "_" + file_part(name);
        if (map.layers.size() > 1) path += ".png";
        std::string bytes = encode_layer(map, layer);
        if (bytes.empty()) throw InputError(path, "PNG encoding failed");
        files.push_back({path, name, std::move(bytes)});
    }
    for (const File& f : files)
        write_file_atomic(f.path, f.bytes);
    const double overlap = map.overlap();
    if (overlap > 0.01)
        std::fprintf(stderr,
                     "%s: warning: %.1f %% of the covered texels lie under two charts with different normals "
                     "(mirrored or reused texture coordinates): they are left off the map\n",
                     input.c_str(), 100 * overlap);
    if (json) {
        JsonValue list = JsonValue::array();
        for (const File& f : files) {
            Json j;
            j.str("path", f.path).str("material", f.material);
            list.push_back(j.json());
        }
        Json j;
        j.str("input", input)
            .integer("size", map.size)
            .value("files", list)
            .integer("covered_texels", (long long)map.covered_texels)
            .integer("overlapping_texels", (long long)map.conflicting_texels)
            .num("overlap", overlap);
        std::cout << j.dump() << "\n";
    } else {
        for (const File& f : files)
            std::printf("wrote %s (%d x %d, material '%s')\n", f.path.c_str(), map.size, map.size, f.material.c_str());
        std::printf("%zu texels on the charts, %.2f %% of them under two charts\n", map.covered_texels, 100 * overlap);
    }
    return 0;
}

} // namespace

void add_bake_command(CLI::App& app, Command* run) {
    struct BakeArgs {
        std::string input, out;
        int size = 1024;
        InputArgs in;
        bool json = false;
    };
    auto a = std::make_shared<BakeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "bake-normals", "Bake the mesh's normals into an object-space normal map over its texture coordinates (PNG, "
                        "one a material), which every level of its LOD chain can be drawn with");
    cmd->add_option("input", a->input, "Mesh with texture coordinates")->required();
    cmd->add_option("-o,--output", a->out, "Output PNG (with several materials: OUT_K_NAME.png each)")->required();
    cmd->add_option("--size", a->size, "Texels a side (default 1024)")->check(CLI::Range(16, 4096));
    add_input_options(cmd, a->in);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_bake(a->input, a->out, a->size, a->in, a->json); }; });
}

} // namespace lodcli
