// lodlab: what the subcommands share (method and legality options, the paper's summary).
#include "cli_support.h"
#include "commands.h"
#include "lodlab/io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace lod;
using lodapp::UsageError;

namespace lodcli {

void add_method_options(CLI::App* cmd, MethodArgs& a) {
    cmd->add_option("--method", a.method,
                    "Measure: " + measure_names() +
                        ", or fastest (PVLOD evaluated once, paper Fig. 17 choice 5); default qem for a mesh with "
                        "normals, texture coordinates or colours (vollod for a skinned or morphed glTF mesh), " +
                        std::string(measure_info(lod::kDefaultMeasure).name) + " for bare geometry");
    cmd->add_option("--blend", a.blend, "Blend of measures with weights, e.g. dclod=95,tclod=60,vollod=20,pvlod=45");
    cmd->add_option("--ratios", a.ratios, "Blend ratios: paper (Table 1) or auto (1/median of initial costs)")
        ->check(CLI::IsMember({"paper", "auto"}));
}

lod::MethodDescriptor parse_method(const std::string& method, const std::string& blend, const std::string& ratios) {
    MethodDescriptor d;
    std::string error;
    if (!lod::parse_method(method, blend, ratios, &d, &error)) throw UsageError(error);
    return d;
}

lod::MethodDescriptor MethodArgs::for_mesh(const lod::Mesh& mesh, bool exact_vertices) const {
    if (!named()) return MethodDescriptor::single(lod::default_measure(mesh, exact_vertices));
    return parse_method(method, blend, ratios);
}

bool is_gltf_path(const std::string& path) {
    std::string ext = file_extension(path);
    return ext == "gltf" || ext == "glb";
}

void MethodsUsed::add(const lod::MethodDescriptor& m) {
    for (const lod::MethodDescriptor& x : methods)
        if (x.name() == m.name()) return;
    methods.push_back(m);
}

std::string MethodsUsed::names() const {
    std::string out;
    for (const lod::MethodDescriptor& m : methods)
        out += (out.empty() ? "" : ",") + m.name();
    return out;
}

std::string MethodsUsed::labels() const {
    std::string out;
    for (const lod::MethodDescriptor& m : methods)
        out += (out.empty() ? "" : ", ") + method_label(m);
    return out;
}

size_t faces_for_mesh(long long faces, size_t mesh_triangles, size_t scene_triangles) {
    double share = double(mesh_triangles) / double(std::max<size_t>(1, scene_triangles));
    return size_t(std::llround(double(faces) * share));
}

std::string method_label(const lod::MethodDescriptor& d) {
    Measure m;
    if (d.fastest) return "Fastest (PVLOD evaluated once)";
    if (d.is_single(&m)) return measure_info(m).label;
    return d.name();
}

void require_output_format(const std::string& path) {
    if (!is_mesh_extension(file_extension(path)))
        throw UsageError(path + ": unknown output format (expected " + mesh_extension_list() + ")");
}

void print_paper_summary(std::ostream& out, size_t vertices, size_t faces, double percent, size_t removed,
                         double seconds, size_t faces_left) {
    // The wording of the paper's text program (Fig. 17).
    char buf[256];
    out << "Total vertices used : " << vertices << "\n";
    out << "Total faces displayed : " << faces << "\n";
    std::snprintf(buf, sizeof buf, "Simplified %g%% which is %zu vertices.\n", percent, removed);
    out << buf;
    std::snprintf(buf, sizeof buf, "Amount of time used was %.3f seconds.\n", seconds);
    out << buf;
    out << "Faces left is : " << faces_left << "\n";
}

void add_input_options(CLI::App* cmd, InputArgs& a) {
    cmd->add_option("--double-sided", a.double_sided,
                    "A triangle on the same vertices as another, wound the other way: keep (default; a shell of "
                    "its own) or drop (as a duplicate)")
        ->check(CLI::IsMember({"keep", "drop"}));
    cmd->add_flag("--geometry-only", a.geometry_only,
                  "Read positions and triangles only: drop the file's normals, texture coordinates, colours and "
                  "materials (by default they are kept and seams are not crossed)");
}

void add_attribute_options(CLI::App* cmd, AttributeArgs& a) {
    cmd->add_option("--attributes", a.attributes,
                    "Which of the file's attributes the cost weighs beside the measure: how far the normal and the "
                    "texture coordinate the surface shows where a collapse removes a vertex move from the vertex's "
                    "own (default all; none: the measure alone; seams are kept either way)")
        ->check(CLI::IsMember({"none", "normals", "uv", "all"}));
    cmd->add_option("--normal-weight", a.normal_weight,
                    "Weight of the normals' term (1: a median change costs as much as a median collapse)")
        ->check(CLI::Range(0.0, 1e6));
    cmd->add_option("--uv-weight", a.uv_weight, "Weight of the texture coordinates' term")->check(CLI::Range(0.0, 1e6));
}

lod::Mesh read_input(const std::string& path, const InputArgs& a, lod::FilterReport* report) {
    lod::FilterReport r;
    lod::Mesh mesh = lod::read_mesh(path, &r, a.filter());
    for (const std::string& w : r.warnings)
        std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w.c_str());
    if (report) *report = std::move(r);
    return mesh;
}

void write_output(const std::string& path, const lod::Mesh& mesh) {
    for (const std::string& w : lod::write_mesh(path, mesh))
        std::fprintf(stderr, "%s: warning: %s\n", path.c_str(), w.c_str());
}

std::string fold_stop_reason(uint32_t refusals, const lod::SimplifyOptions& options) {
    if (refusals == 0) return "";
    char text[200];
    if (options.refuse_folds)
        std::snprintf(text, sizeof text,
                      "; --refuse-folds refused the last %u collapses offered (without it the engine goes further)",
                      refusals);
    else
        std::snprintf(text, sizeof text,
                      "; the fold budget (%g %% of the area folded) refused the last %u collapses offered "
                      "(--fold-budget off goes further, and folds more)",
                      options.fold_budget_percent, refusals);
    return text;
}

double LegalityArgs::fold_budget_percent() const {
    double percent = lodapp::parse_fold_budget(fold_budget);
    if (refuse_folds) percent = 0; // the stricter test takes the budget's place
    if (percent == 0 && fold_penalty >= 0 && !refuse_folds)
        throw lodapp::UsageError("--fold-penalty needs the fold budget, which is off");
    return percent;
}

void add_legality_options(CLI::App* cmd, LegalityArgs& a) {
    cmd->add_option("--angle", a.angle, "Largest legal turn of a triangle normal, degrees (default 90)")
        ->check(CLI::Range(1.0, 180.0));
    cmd->add_option("--max-deviation", a.deviation,
                    "Refuse a collapse that turns a triangle more than this many degrees from any original "
                    "normal it stands for (a normal cone per triangle; 0, the default: off)")
        ->check(CLI::Range(0.0, 180.0));
    CLI::Option* refuse =
        cmd->add_flag("--refuse-folds", a.refuse_folds,
                      "Refuse a collapse after which a triangle would face away from the nearest input triangle "
                      "(fewer folds, a larger mean error; see docs/engine.md)");
    CLI::Option* budget =
        cmd->add_option("--fold-budget", a.fold_budget,
                        "Refuse a collapse only when it would take the share of the surface that faces away from the "
                        "nearest input triangle past this many percent (the engine's estimate; default 1; off: the "
                        "paper's plain reading)");
    budget->excludes(refuse);
    cmd->add_option("--fold-penalty", a.fold_penalty,
                    "With the fold budget: a collapse that adds folded area d (a share of the surface) goes back "
                    "into the queue once at its cost times 1 + K d / budget (default 16; 0: the hard budget alone)")
        ->check(CLI::Range(0.0, 1e6));
    cmd->add_option("--schedule", a.schedule,
                    "exact: always the cheapest collapse, the paper's step 5 (default); batched: an independent "
                    "set of the cheapest per pass, as meshoptimizer does (faster, a little coarser)")
        ->check(CLI::IsMember({"exact", "batched"}));
}

} // namespace lodcli
