// lodlab metro: Metro's sampled surface distance (Cignoni, Rocchini & Scopigno 1998).
#include "lodlab/metro.h"
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"

#include <cstdio>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::UsageError;

namespace lodcli {

namespace {

JsonValue direction_json(const MetroDirection& d) {
    Json j;
    j.num("mean", d.mean)
        .num("max", d.max)
        .num("rms", d.rms)
        .integer("vertex_samples", (long long)d.vertex_samples)
        .integer("edge_samples", (long long)d.edge_samples)
        .integer("face_samples", (long long)d.face_samples)
        .num("area", d.area)
        .num("facing_away", d.facing_away);
    return j.json();
}

int run_metro(const std::string& original_path, const std::string& simplified_path, size_t samples, uint64_t seed,
              bool json) {
    Mesh original = read_input(original_path);
    Mesh simplified = read_input(simplified_path);
    MetroOptions options;
    options.samples = samples;
    options.seed = seed;
    MetroResult r = metro(original, simplified, options);
    AttributeDeviation ad = attribute_deviation(original, simplified, 100000, seed);
    auto appearance_json = [&] {
        Json j;
        j.boolean("shading_normals", ad.shading_normals)
            .integer("samples", (long long)ad.samples)
            .num("normal_mean_degrees", ad.normal_mean_degrees)
            .num("normal_p95_degrees", ad.normal_p95_degrees)
            .num("normal_max_degrees", ad.normal_max_degrees)
            .integer("uv_samples", (long long)ad.uv_samples)
            .num("uv_mean", ad.uv_mean)
            .num("uv_p95", ad.uv_p95)
            .num("uv_max", ad.uv_max);
        return j.json();
    };
    double diag = r.diagonal > 0 ? r.diagonal : 1.0;
    const std::string default_setting = "max(" + std::to_string(kDefaultMetroSamples) + ", 10 x faces)";
    if (json) {
        Json j;
        j.str("original", original_path)
            .str("simplified", simplified_path)
            .num("mean", r.mean)
            .num("max", r.max)
            .num("rms", r.rms)
            .num("diagonal", r.diagonal)
            .num("mean_relative", r.mean / diag)
            .num("max_relative", r.max / diag)
            .num("rms_relative", r.rms / diag)
            .num("folded_area", r.folded_area)
            .value("forward", direction_json(r.forward))
            .value("backward", direction_json(r.backward))
            .integer("samples",
                     (long long)(r.forward.vertex_samples + r.forward.edge_samples + r.forward.face_samples +
                                 r.backward.vertex_samples + r.backward.edge_samples + r.backward.face_samples))
            .str("face_samples_setting", samples ? std::to_string(samples) : default_setting)
            .integer("seed", (long long)seed)
            .value("appearance", appearance_json());
        std::cout << j.dump() << "\n";
        return 0;
    }
    std::printf("original   : %s (%zu vertices, %zu faces, area %.6g)\n", original_path.c_str(),
                original.vertex_count(), original.triangle_count(), r.forward.area);
    std::printf("simplified : %s (%zu vertices, %zu faces, area %.6g)\n", simplified_path.c_str(),
                simplified.vertex_count(), simplified.triangle_count(), r.backward.area);
    std::printf("settings   : face samples per direction %s, edge samples 1/4 of that, every vertex; seed %llu\n",
                samples ? std::to_string(samples).c_str() : default_setting.c_str(), (unsigned long long)seed);
    std::printf("             mean and RMS over the area-uniform face samples only (MeshLab's default mean also\n"
                "             mixes in its vertex and edge samples), max over all samples\n");
    std::printf("bbox diag  : %.6g\n", r.diagonal);
    auto row = [&](const char* name, double mean, double max, double rms) {
        std::printf("%-11s: mean %.6g  max %.6g  rms %.6g   (relative to diagonal: %.4e  %.4e  %.4e)\n", name, mean,
                    max, rms, mean / diag, max / diag, rms / diag);
    };
    row("forward", r.forward.mean, r.forward.max, r.forward.rms);
    std::printf("             (%zu vertex + %zu edge + %zu face samples on the original)\n", r.forward.vertex_samples,
                r.forward.edge_samples, r.forward.face_samples);
    row("backward", r.backward.mean, r.backward.max, r.backward.rms);
    std::printf("             (%zu vertex + %zu edge + %zu face samples on the simplified mesh)\n",
                r.backward.vertex_samples, r.backward.edge_samples, r.backward.face_samples);
    row("symmetric", r.mean, r.max, r.rms);
    std::printf("folded     : %.3f %% of the simplified surface faces away from the nearest original triangle\n",
                100 * r.folded_area);
    std::printf("normals    : mean %.3g deg, 95 %% %.3g deg, max %.3g deg between the %s normals at the closest points "
                "(%zu samples on the original)\n",
                ad.normal_mean_degrees, ad.normal_p95_degrees, ad.normal_max_degrees,
                ad.shading_normals ? "shading" : "face", ad.samples);
    if (ad.uv_samples)
        std::printf("uv         : mean %.3g, 95 %% %.3g, max %.3g (texture coordinates at the closest points, where "
                    "both show the same image)\n",
                    ad.uv_mean, ad.uv_p95, ad.uv_max);
    return 0;
}

} // namespace

void add_metro_command(CLI::App& app, Command* run) {
    struct MetroArgs {
        std::string original, simplified;
        size_t samples = 0;
        uint64_t seed = 1;
        bool json = false;
    };
    auto a = std::make_shared<MetroArgs>();
    CLI::App* cmd =
        app.add_subcommand("metro", "Sampled symmetric surface distance between a mesh and its simplification");
    cmd->add_option("original", a->original, "Original mesh")->required();
    cmd->add_option("simplified", a->simplified, "Simplified mesh")->required();
    cmd->add_option("--samples", a->samples, "Face samples per direction (default max(1000000, 10 x faces))")
        ->check(CLI::Range(size_t(1), size_t(1) << 31));
    cmd->add_option("--seed", a->seed, "Seed of the sample positions (default 1)");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback(
        [a, run] { *run = [a] { return run_metro(a->original, a->simplified, a->samples, a->seed, a->json); }; });
}

} // namespace lodcli
