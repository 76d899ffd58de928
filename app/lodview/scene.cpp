// lodview's scene: loading a mesh or a .lodseq and building the sequences asked for.
#include "lodview/scene.h"

#include "lodlab/io.h"
#include "lodlab/level_error.h"
#include "lodlab/lodseq.h"
#include "lodlab/parallel.h"

namespace lodview {

lod::ProgressiveSequence unsimplified(const lod::Mesh& mesh) {
    lod::SimplifyOptions none;
    none.max_collapses = 0;
    return lod::build_sequence(mesh, none);
}

void Scene::load(const std::string& path) {
    source = path;
    sequences.clear();
    warnings.clear();
    animation = lod::SceneAnimation();
    if (lod::is_lodseq_file(path)) {
        lod::LodFile file = lod::read_lodseq(path);
        lod::derive_level_errors(&file); // automatic LOD reads the measured error per level
        base = std::move(file.base);
        for (auto& s : file.sequences)
            sequences.push_back(std::make_unique<lod::ProgressiveSequence>(std::move(s)));
        bind_source_animation(path, file.source_name);
    } else {
        lod::FilterReport report;
        base = lod::read_mesh(path, &report);
        warnings = report.warnings;
        animation = lod::SceneAnimation::bind(path, base, &warnings);
        // the reader says what the flattened mesh lacks; the viewer draws the skins and clips
        if (!animation.empty())
            for (std::string& w : warnings)
                if (w.rfind("read as one mesh in world space", 0) == 0)
                    w += " (lodview draws it posed by them: the panel's animation combo)";
    }
    classes = lod::classify_vertices(base);
}

void Scene::bind_source_animation(const std::string& lodseq_path, const std::string& source_file) {
    // the source as written in the file (relative to where lodlab build ran), else beside the .lodseq
    std::string ext = lod::file_extension(source_file);
    if (ext != "gltf" && ext != "glb") return;
    std::vector<std::string> candidates = {source_file};
    size_t slash = lodseq_path.rfind('/');
    if (slash != std::string::npos && !source_file.empty() && source_file[0] != '/') {
        size_t base_slash = source_file.rfind('/');
        candidates.push_back(lodseq_path.substr(0, slash + 1) +
                             (base_slash == std::string::npos ? source_file : source_file.substr(base_slash + 1)));
    }
    const uint64_t want = lod::mesh_hash(base);
    for (const std::string& c : candidates) {
        // as lodlab build read it: with attributes, or --geometry-only
        for (bool attributes : {true, false}) {
            lod::FilterOptions fo;
            fo.keep_attributes = attributes;
            lod::Mesh again;
            try {
                again = lod::read_mesh(c, nullptr, fo);
            } catch (const lod::InputError&) {
                break; // not there, or not readable: the next candidate
            }
            if (lod::mesh_hash(again) != want) continue;
            std::vector<std::string> ignored;
            animation = lod::SceneAnimation::bind(c, base, &ignored);
            return;
        }
    }
}

const lod::ProgressiveSequence& Scene::sequence_for(const lod::MethodDescriptor& method,
                                                    const std::function<bool(double)>& progress) {
    if (const lod::ProgressiveSequence* have = find(method)) return *have;
    lod::SimplifyOptions o;
    o.method = method;
    o.fold_budget_percent = fold_budget_percent;
    o.normal_weight = lod::kDefaultNormalWeight;
    o.uv_weight = lod::kDefaultUvWeight;
    o.threads = lod::default_thread_count(); // the one build running
    o.progress = progress;
    sequences.push_back(std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(base, o)));
    if (measure) lod::measure_levels(lod::LevelErrorMeter(base), base, sequences.back().get());
    return *sequences.back();
}

lod::MethodDescriptor Scene::shown_method(const lod::MethodDescriptor& named, bool named_by_user) const {
    if (named_by_user) return named;
    if (!sequences.empty()) return sequences.front()->method;
    // the commands' default for this mesh (read as one mesh in world space, so never skinned)
    return lod::MethodDescriptor::single(lod::default_measure(base));
}

const lod::ProgressiveSequence* Scene::find(const lod::MethodDescriptor& method) const {
    for (auto& s : sequences)
        if (s->method.name() == method.name()) return s.get();
    return nullptr;
}

void Scene::prebuild(const std::vector<lod::MethodDescriptor>& methods, unsigned threads) {
    std::vector<lod::MethodDescriptor> missing;
    for (const lod::MethodDescriptor& m : methods) {
        bool queued = false;
        for (auto& q : missing)
            queued |= q.name() == m.name();
        if (!queued && !find(m)) missing.push_back(m);
    }
    std::vector<std::unique_ptr<lod::ProgressiveSequence>> built(missing.size());
    std::unique_ptr<lod::LevelErrorMeter> meter;
    if (measure && !missing.empty()) meter = std::make_unique<lod::LevelErrorMeter>(base);
    const unsigned spare = lod::threads_per_job(threads, missing.size());
    lod::parallel_for(missing.size(), threads, [&](size_t i) {
        lod::SimplifyOptions o;
        o.method = missing[i];
        o.fold_budget_percent = fold_budget_percent;
        o.normal_weight = lod::kDefaultNormalWeight;
        o.uv_weight = lod::kDefaultUvWeight;
        o.threads = spare; // fewer methods than threads: they share the fold estimates
        built[i] = std::make_unique<lod::ProgressiveSequence>(lod::build_sequence(base, o));
        if (meter) lod::measure_levels(*meter, base, built[i].get());
    });
    for (auto& b : built)
        sequences.push_back(std::move(b));
}

} // namespace lodview
