// lodlab info: counts, classes, the noise dropped, the reach bound, the methods a .lodseq holds.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"

#include <cstdio>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::JsonValue;
using lodapp::UsageError;

namespace lodcli {

namespace {

void print_filter(const FilterReport& r) {
    std::printf("read          : %zu vertices, %zu faces (%zu polygons triangulated)\n", r.input_vertex_count,
                r.input_face_count, r.polygon_count);
    std::printf("noise dropped : %zu standalone vertices, %zu welded vertices, %zu lines/points/2-vertex faces,\n"
                "                %zu degenerate triangles, %zu duplicate triangles\n",
                r.standalone_vertex_count, r.welded_vertex_count, r.line_count, r.degenerate_count, r.duplicate_count);
    if (r.double_sided_count)
        std::printf("double-sided  : %zu back faces kept as a shell of their own\n", r.double_sided_count);
    std::printf("kept          : %zu vertices, %zu triangles\n", r.output_vertex_count, r.output_triangle_count);
}

JsonValue filter_json(const FilterReport& r) {
    Json j;
    j.integer("input_vertices", (long long)r.input_vertex_count)
        .integer("input_faces", (long long)r.input_face_count)
        .integer("polygons", (long long)r.polygon_count)
        .integer("standalone_vertices", (long long)r.standalone_vertex_count)
        .integer("welded_vertices", (long long)r.welded_vertex_count)
        .integer("lines", (long long)r.line_count)
        .integer("degenerate_triangles", (long long)r.degenerate_count)
        .integer("duplicate_triangles", (long long)r.duplicate_count)
        .integer("double_sided_triangles", (long long)r.double_sided_count)
        .integer("vertices", (long long)r.output_vertex_count)
        .integer("faces", (long long)r.output_triangle_count);
    return j.json();
}

int run_info(const std::string& path, bool json, const InputArgs& input) {
    if (is_lodseq_file(path)) {
        LodFile file = read_lodseq(path);
        Classification c = classify_vertices(file.base);
        if (json) {
            JsonValue list = JsonValue::array();
            for (size_t i = 0; i < file.sequences.size(); ++i) {
                const ProgressiveSequence& s = file.sequences[i];
                Json j;
                j.str("method", s.method.name())
                    .integer("collapses", (long long)s.collapse_count())
                    .integer("coarsest_vertices", s.level_vertex_count(s.collapse_count()))
                    .integer("coarsest_faces", s.level_triangle_count(s.collapse_count()))
                    .num("coarsest_error", s.level_error(s.collapse_count()));
                // the measured error: level, faces, estimate, Hausdorff, mean
                JsonValue measured = JsonValue::array();
                for (size_t m = 0; m < s.measured_levels.size(); ++m) {
                    uint32_t level = s.measured_levels[m];
                    Json r;
                    r.integer("level", level)
                        .integer("faces", s.level_triangle_count(level))
                        .num("estimate", s.level_deviation(level))
                        .num("max", s.measured_max[m])
                        .num("mean", s.measured_mean[m]);
                    if (m < s.measured_normal_max.size())
                        r.num("normal_max_degrees", s.measured_normal_max[m])
                            .num("normal_mean_degrees", s.measured_normal_mean[m]);
                    if (m < s.measured_texture_max.size())
                        r.num("texture_max", s.measured_texture_max[m]).num("texture_mean", s.measured_texture_mean[m]);
                    measured.push_back(r.json());
                }
                j.value("measured", measured);
                list.push_back(j.json());
            }
            Json j;
            j.str("file", path)
                .str("kind", "lodseq")
                .str("source", file.source_name)
                .integer("vertices", (long long)file.base.vertex_count())
                .integer("faces", (long long)file.base.triangle_count())
                .integer("centre_vertices", (long long)c.centre_count)
                .integer("boundary_vertices", (long long)c.boundary_count)
                .integer("locked_vertices", (long long)c.locked_count)
                .value("filter", filter_json(file.filter))
                .value("methods", list);
            if (!file.parts.empty()) {
                JsonValue parts = JsonValue::array();
                for (const ScenePart& p : file.parts) {
                    Json pj;
                    pj.integer("mesh", p.mesh)
                        .integer("vertices", (long long)p.base.vertex_count())
                        .integer("faces", (long long)p.base.triangle_count());
                    JsonValue coarsest = JsonValue::array();
                    for (const ProgressiveSequence& s : p.sequences)
                        coarsest.push_back(JsonValue((long long)s.level_triangle_count(s.collapse_count())));
                    pj.value("coarsest_faces", coarsest);
                    parts.push_back(pj.json());
                }
                Json sj;
                sj.integer("source_bytes", (long long)file.source_size).value("meshes", parts);
                j.value("scene", sj.json());
            }
            std::cout << j.dump() << "\n";
            return 0;
        }
        std::printf("%s: lodseq, base mesh from %s\n", path.c_str(), file.source_name.c_str());
        print_filter(file.filter);
        std::printf("classes       : %zu Centre, %zu Boundary, %zu locked\n", c.centre_count, c.boundary_count,
                    c.locked_count);
        if (!file.parts.empty()) {
            size_t faces = 0;
            for (const ScenePart& p : file.parts)
                faces += p.base.triangle_count();
            std::printf("scene         : kept whole, %zu mesh%s (%zu faces, each in its own space) with every method; "
                        "lodlab extract to .gltf/.glb writes a level into %s (%llu bytes)\n",
                        file.parts.size(), file.parts.size() == 1 ? "" : "es", faces, file.source_name.c_str(),
                        (unsigned long long)file.source_size);
        }
        std::printf("methods       : %zu\n", file.sequences.size());
        for (const ProgressiveSequence& s : file.sequences)
            std::printf("  %-34s %7zu collapses -> %7u vertices, %7u faces, error %.4g\n", s.method.name().c_str(),
                        s.collapse_count(), s.level_vertex_count(s.collapse_count()),
                        s.level_triangle_count(s.collapse_count()), s.level_error(s.collapse_count()));
        for (const ProgressiveSequence& s : file.sequences) {
            if (!s.measured()) continue;
            std::printf("measured error of %s (relative to the diagonal; --json lists every level):\n",
                        s.method.name().c_str());
            const bool normals = s.measured_normal_max.size() == s.measured_levels.size();
            const bool texture = s.measured_texture_max.size() == s.measured_levels.size();
            std::printf("  %9s %9s %11s %11s %11s%s%s\n", "level", "faces", "estimate", "hausdorff", "mean",
                        normals ? "  normals max / mean (deg)" : "", texture ? "  texture max / mean" : "");
            for (size_t m = 0; m < s.measured_levels.size(); m += std::max<size_t>(1, s.measured_levels.size() / 6)) {
                uint32_t level = s.measured_levels[m];
                std::printf("  %9u %9u %11.4g %11.4g %11.4g", level, s.level_triangle_count(level),
                            double(s.level_deviation(level)), double(s.measured_max[m]), double(s.measured_mean[m]));
                if (normals)
                    std::printf("  %8.2f / %-8.2f", double(s.measured_normal_max[m]),
                                double(s.measured_normal_mean[m]));
                if (texture)
                    std::printf("  %8.4g / %.4g", double(s.measured_texture_max[m]),
                                double(s.measured_texture_mean[m]));
                std::printf("\n");
            }
        }
        return 0;
    }
    FilterReport r;
    Mesh mesh = read_input(path, input, &r);
    // a glTF's scene as simplify and export keep it (lodlab/scene.h)
    std::string ext = file_extension(path);
    bool gltf = ext == "gltf" || ext == "glb";
    SceneSummary scene;
    if (gltf) scene = GltfScene::read(path).summary();
    Classification c = classify_vertices(mesh);
    ReachBound reach = reach_bound(mesh, c);
    double diag = bounding_box_diagonal(mesh.positions.data(), mesh.vertex_count());
    if (json) {
        Json j;
        j.str("file", path)
            .str("kind", "mesh")
            .integer("vertices", (long long)mesh.vertex_count())
            .integer("faces", (long long)mesh.triangle_count())
            .integer("centre_vertices", (long long)c.centre_count)
            .integer("boundary_vertices", (long long)c.boundary_count)
            .integer("locked_vertices", (long long)c.locked_count)
            .integer("boundary_edges", (long long)c.boundary_edge_count)
            .integer("pieces", (long long)reach.pieces)
            .integer("floor_vertices", (long long)reach.floor_vertices)
            .num("max_reach_percent", reach.max_percent)
            .num("diagonal", diag)
            .str("attributes", attribute_summary(mesh))
            .integer("wedges", (long long)mesh.wedges.count())
            .integer("seam_vertices", (long long)seam_vertex_count(mesh))
            .integer("materials", (long long)mesh.materials.size())
            .value("filter", filter_json(r));
        if (gltf) {
            Json sj;
            sj.integer("meshes", (long long)scene.meshes)
                .integer("meshes_drawn", (long long)scene.meshes_drawn)
                .integer("nodes", (long long)scene.nodes)
                .integer("instances", (long long)scene.instances)
                .integer("skins", (long long)scene.skins)
                .integer("animations", (long long)scene.animations)
                .integer("morph_primitives", (long long)scene.morph_primitives)
                .integer("point_line_primitives", (long long)scene.point_line_primitives)
                .integer("cameras", (long long)scene.cameras)
                .integer("images", (long long)scene.images);
            j.value("scene", sj.json());
        }
        std::cout << j.dump() << "\n";
        return 0;
    }
    std::printf("%s: mesh\n", path.c_str());
    if (gltf)
        std::printf("scene         : %zu meshes (%zu drawn with triangles) on %zu of %zu nodes, %zu skins, %zu "
                    "animations,\n                %zu primitives with morph targets, %zu point or line primitives, %zu "
                    "cameras, %zu images\n                (simplify and export from glTF to glTF keep it; below: "
                    "the scene as one mesh in world space)\n",
                    scene.meshes, scene.meshes_drawn, scene.instances, scene.nodes, scene.skins, scene.animations,
                    scene.morph_primitives, scene.point_line_primitives, scene.cameras, scene.images);
    print_filter(r);
    std::printf("classes       : %zu Centre, %zu Boundary, %zu locked (non-manifold)\n", c.centre_count,
                c.boundary_count, c.locked_count);
    std::printf("boundary edges: %zu\n", c.boundary_edge_count);
    // what the mesh allows, whatever the method (docs/engine.md, legality: pieces and locked vertices stay)
    std::printf("reach bound   : at most %.1f %% of the vertices can go (%zu piece%s, %zu vertices must stay)\n",
                reach.max_percent, reach.pieces, reach.pieces == 1 ? "" : "s", reach.floor_vertices);
    std::printf("bbox diagonal : %.6g\n", diag);
    std::printf("attributes    : %s", attribute_summary(mesh).c_str());
    if (mesh.has_attributes())
        std::printf("; %zu wedges, %zu seam vertices (moved along their seams only)", mesh.wedges.count(),
                    seam_vertex_count(mesh));
    std::printf("\n");
    return 0;
}

} // namespace

void add_info_command(CLI::App& app, Command* run) {
    struct InfoArgs {
        std::string path;
        bool json = false;
        InputArgs input;
    };
    auto a = std::make_shared<InfoArgs>();
    CLI::App* cmd = app.add_subcommand("info", "Counts, vertex classes, noise dropped, methods held");
    cmd->add_option("file", a->path, "Mesh or .lodseq")->required();
    cmd->add_flag("--json", a->json, "Print one JSON object");
    add_input_options(cmd, a->input);
    cmd->callback([a, run] { *run = [a] { return run_info(a->path, a->json, a->input); }; });
}

} // namespace lodcli
