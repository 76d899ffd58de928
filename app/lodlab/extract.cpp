// lodlab extract: one level of a stored sequence as a mesh.
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"
#include "lodlab/lodseq.h"
#include "lodlab/scene.h"
#include "lodlab/sequence.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

using namespace lod;
using lodapp::Json;
using lodapp::UsageError;

namespace lodcli {

namespace {

const ProgressiveSequence& find_sequence(const LodFile& file, const std::string& path, const std::string& wanted_raw) {
    if (file.sequences.empty()) throw InputError(path, "holds no sequence");
    if (wanted_raw.empty()) return file.sequences.front();
    std::string wanted = wanted_raw;
    for (char& c : wanted)
        c = char(std::tolower((unsigned char)c));
    for (const ProgressiveSequence& s : file.sequences)
        if (s.method.name() == wanted) return s;
    if (wanted[0] == '#') {
        char* end = nullptr;
        long i = std::strtol(wanted.c_str() + 1, &end, 10);
        if (*end == 0 && i >= 0 && size_t(i) < file.sequences.size()) return file.sequences[size_t(i)];
    }
    // "blend" alone picks the first blend
    for (const ProgressiveSequence& s : file.sequences)
        if (wanted == "blend" && s.method.active_count() > 1) return s;
    std::string held;
    for (size_t i = 0; i < file.sequences.size(); ++i)
        held += (i ? ", " : "") + file.sequences[i].method.name();
    throw InputError(path, "holds no sequence for method '" + wanted_raw + "' (it holds: " + held + ")");
}

struct ExtractArgs {
    std::string input, output, method, source;
    double percent = -1;
    long long faces = -1;
    bool flatten = false;
    bool json = false;
};

bool readable(const std::string& path) { return std::ifstream(path, std::ios::binary).good(); }

// The scene's source: --source, else the path lodlab build was given, else a file of that name
// beside the .lodseq.
std::string find_source(const ExtractArgs& a, const LodFile& file) {
    if (!a.source.empty()) return a.source;
    if (readable(file.source_name)) return file.source_name;
    size_t slash = file.source_name.find_last_of('/');
    std::string name = slash == std::string::npos ? file.source_name : file.source_name.substr(slash + 1);
    size_t dir = a.input.find_last_of('/');
    std::string beside = dir == std::string::npos ? name : a.input.substr(0, dir + 1) + name;
    if (readable(beside)) return beside;
    throw InputError(a.input, "its scene's source " + file.source_name +
                                  " is not found (give it with --source, or --flatten for the flattened asset)");
}

// A level of every mesh of the scene, written back into the source file as lodlab simplify writes
// a scene: each mesh to the same share of its own vertices (--percent), or of the scene's
// triangles (--faces); nodes, skins, animations and every vertex attribute as they are.
int run_extract_scene(const ExtractArgs& a, const LodFile& file, size_t method) {
    std::string source = find_source(a, file);
    std::string bytes = read_file(source);
    bool changed = bytes.size() != file.source_size || file_checksum(bytes) != file.source_checksum;
    std::vector<std::string> warnings;
    GltfScene scene = GltfScene::read(source, &warnings);
    for (const std::string& w : warnings)
        std::fprintf(stderr, "%s: warning: %s\n", source.c_str(), w.c_str());
    size_t total_faces = 0;
    for (size_t k = 0; k < scene.mesh_count(); ++k)
        total_faces += scene.triangle_count(k);
    size_t out_faces = 0, out_vertices = 0;
    double error = 0;
    for (const ScenePart& part : file.parts) {
        if (part.mesh >= scene.mesh_count() || !scene.has_triangles(part.mesh))
            throw InputError(source, "has no mesh " + std::to_string(part.mesh) + " with triangles, which " + a.input +
                                         " was built from; rebuild it");
        Mesh now = scene.mesh(part.mesh);
        if (mesh_hash(now) != mesh_hash(part.base))
            throw InputError(source, scene.mesh_name(part.mesh) + " is not the mesh " + a.input +
                                         " was built from (changed since); rebuild it");
        Mesh base = part.base;
        base.wedges.source = std::move(now.wedges.source); // which file vertex each wedge is
        const ProgressiveSequence& seq = part.sequences[method];
        size_t level;
        if (a.faces >= 0) {
            level = seq.level_for_faces(faces_for_mesh(a.faces, scene.triangle_count(part.mesh), total_faces));
        } else {
            level = seq.level_for_percent(a.percent);
        }
        Mesh out = extract_level(base, seq, level);
        out_faces += out.triangle_count();
        out_vertices += out.vertex_count();
        error = std::max(error, double(seq.level_error(level)));
        scene.set_level(part.mesh, out);
    }
    if (changed)
        std::fprintf(
            stderr, "%s: warning: changed since %s was built, but not its meshes: the levels go into it as it is now\n",
            source.c_str(), a.input.c_str());
    for (const std::string& w : scene.write(a.output))
        std::fprintf(stderr, "%s: warning: %s\n", a.output.c_str(), w.c_str());
    const ProgressiveSequence& flat = file.sequences[method];
    if (a.json) {
        Json j;
        j.str("method", flat.method.name())
            .str("scene", "kept")
            .str("source", source)
            .integer("meshes", (long long)file.parts.size())
            .integer("output_vertices", (long long)out_vertices)
            .integer("output_faces", (long long)out_faces)
            .num("error", error);
        std::cout << j.dump() << "\n";
    } else {
        std::printf("%s: %zu mesh%s of %s, %zu vertices, %zu faces, error up to %.6g of each mesh's diagonal -> %s\n",
                    flat.method.name().c_str(), file.parts.size(), file.parts.size() == 1 ? "" : "es", source.c_str(),
                    out_vertices, out_faces, error, a.output.c_str());
    }
    return 0;
}

int run_extract(const ExtractArgs& a) {
    require_output_format(a.output);
    if (a.percent >= 0 && a.faces >= 0) throw UsageError("give --percent or --faces, not both");
    if (a.percent < 0 && a.faces < 0) throw UsageError("give --percent or --faces");
    LodFile file = read_lodseq(a.input);
    const ProgressiveSequence& seq = find_sequence(file, a.input, a.method);
    if (is_gltf_path(a.output) && !file.parts.empty() && !a.flatten)
        return run_extract_scene(a, file, size_t(&seq - file.sequences.data()));
    size_t level = lodapp::level_for(seq, a.percent, a.faces);
    Mesh out = extract_level(file.base, seq, level);
    write_output(a.output, out);
    if (a.json) {
        Json j;
        j.str("method", seq.method.name())
            .integer("level", (long long)level)
            .integer("output_vertices", (long long)out.vertex_count())
            .integer("output_faces", (long long)out.triangle_count())
            .num("error", seq.level_error(level));
        std::cout << j.dump() << "\n";
    } else {
        std::printf("%s level %zu: %zu vertices, %zu faces, error %.6g of the diagonal -> %s\n",
                    seq.method.name().c_str(), level, out.vertex_count(), out.triangle_count(), seq.level_error(level),
                    a.output.c_str());
    }
    return 0;
}

} // namespace

void add_extract_command(CLI::App& app, Command* run) {
    auto a = std::make_shared<ExtractArgs>();
    CLI::App* cmd = app.add_subcommand("extract", "Write one level of a .lodseq as a mesh");
    cmd->add_option("input", a->input, "Input .lodseq")->required();
    cmd->add_option("-o,--output", a->output, "Output mesh")->required();
    cmd->add_option("--method", a->method, "Method name as 'lodlab info' lists it, or #INDEX (default: the first)");
    cmd->add_option("--percent", a->percent, "Percentage of vertices removed")->check(CLI::Range(0.0, 100.0));
    cmd->add_option("--faces", a->faces, "Coarsest level with at most this many triangles")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--source", a->source,
                    "The glTF a scene's .lodseq was built from, where it is not at the path the build was given");
    cmd->add_flag("--flatten", a->flatten, "From a scene's .lodseq: write the flattened asset, not the scene");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, run] { *run = [a] { return run_extract(*a); }; });
}

} // namespace lodcli
