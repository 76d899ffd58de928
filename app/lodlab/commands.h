// lodlab's subcommands (docs/cli.md): one file each in app/lodlab/, and what they share.
#pragma once

#include "cli_main.h"
#include "lodlab/measures.h"
#include "lodlab/mesh.h"
#include "lodlab/parallel.h"
#include "lodlab/simplify.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace lodcli {

/// True for a .gltf or .glb path.
bool is_gltf_path(const std::string& path);

/// The methods a scene's meshes were simplified with (named, or each mesh's default), each once,
/// in the order first used.
struct MethodsUsed {
    std::vector<lod::MethodDescriptor> methods;
    void add(const lod::MethodDescriptor& m);
    std::string names() const;  ///< "qem,vollod"
    std::string labels() const; ///< "QEM (QSlim), VolLOD"
};

/// Mesh k's share of a scene's --faces target, by its triangles among the scene's (as lodlab
/// simplify and extract divide it).
size_t faces_for_mesh(long long faces, size_t mesh_triangles, size_t scene_triangles);

/// The body of the subcommand the command line chose; its exit code.
using Command = std::function<int()>;

// Each adds its subcommand and options to `app`; once parsed, `run` holds the chosen one's body.
void add_simplify_command(CLI::App& app, Command* run);
void add_build_command(CLI::App& app, Command* run);
void add_extract_command(CLI::App& app, Command* run);
void add_export_command(CLI::App& app, Command* run);
void add_info_command(CLI::App& app, Command* run);
void add_metro_command(CLI::App& app, Command* run);
void add_bake_command(CLI::App& app, Command* run);
void add_menu_command(CLI::App& app, Command* run);

// ---- shared by several subcommands -------------------------------------------------------

/// --method, --blend and --ratios.
struct MethodArgs {
    std::string method;
    std::string blend;
    std::string ratios = "paper";
    bool named() const { return !method.empty() || !blend.empty(); }
    /// The method named, or, when none is, lod::default_measure's for `mesh`.
    lod::MethodDescriptor for_mesh(const lod::Mesh& mesh, bool exact_vertices = false) const;
};
void add_method_options(CLI::App* cmd, MethodArgs& a);
/// lod::parse_method, a bad name or list thrown as a UsageError.
lod::MethodDescriptor parse_method(const std::string& method, const std::string& blend, const std::string& ratios);
/// "DCLOD", "Fastest (PVLOD evaluated once)" or the blend's name.
std::string method_label(const lod::MethodDescriptor& d);
/// Throws a UsageError unless `path` ends in a writable mesh format.
void require_output_format(const std::string& path);
/// The paper's text program's summary (Fig. 17).
void print_paper_summary(std::ostream& out, size_t vertices, size_t faces, double percent, size_t removed,
                         double seconds, size_t faces_left);

struct LegalityArgs {
    double angle = 90;
    double deviation = 0;
    bool refuse_folds = false;
    /// "off", or a percentage; on by default (lod::kDefaultFoldBudgetPercent) in every command
    /// that writes a mesh or a sequence
    std::string fold_budget = "1";
    double fold_penalty = -1; ///< -1: not given (the engine's default)
    std::string schedule = "exact";

    /// The budget in percent, 0 when off (or when --refuse-folds takes its place). Throws a
    /// UsageError for a bad value or a penalty without a budget.
    double fold_budget_percent() const;
    void apply(lod::SimplifyOptions& o) const {
        o.max_normal_angle_degrees = angle;
        o.max_normal_deviation_degrees = deviation;
        o.refuse_folds = refuse_folds;
        o.fold_budget_percent = fold_budget_percent();
        if (fold_penalty >= 0) o.fold_penalty = fold_penalty;
        o.schedule = schedule == "batched" ? lod::Schedule::Batched : lod::Schedule::Exact;
        o.threads = lod::default_thread_count(); // one build at a time: it may use them all
    }
};
/// --angle, --max-deviation, --refuse-folds, --fold-budget, --fold-penalty, --schedule.
void add_legality_options(CLI::App* cmd, LegalityArgs& a);

/// The attribute term beside the measure's cost (docs/attributes.md, costs): --attributes
/// none|normals|uv|all, --normal-weight, --uv-weight.
struct AttributeArgs {
    std::string attributes = "all";
    double normal_weight = lod::kDefaultNormalWeight;
    double uv_weight = lod::kDefaultUvWeight;
    void apply(lod::SimplifyOptions& o) const {
        bool normals = attributes == "all" || attributes == "normals";
        bool uv = attributes == "all" || attributes == "uv";
        o.normal_weight = normals ? normal_weight : 0.0;
        o.uv_weight = uv ? uv_weight : 0.0;
    }
};
void add_attribute_options(CLI::App* cmd, AttributeArgs& a);

/// How an input mesh is read: --double-sided keep|drop.
struct InputArgs {
    std::string double_sided = "keep";
    bool geometry_only = false;
    lod::FilterOptions filter() const {
        lod::FilterOptions o;
        o.keep_double_sided = double_sided == "keep";
        o.keep_attributes = !geometry_only;
        return o;
    }
    /// Whether a glTF read so can be kept whole (lodlab/scene.h): every attribute and both sides
    /// kept; --geometry-only and --double-sided drop read it flattened.
    bool keeps_scene() const { return !geometry_only && double_sided == "keep"; }
};
void add_input_options(CLI::App* cmd, InputArgs& a);
/// lod::read_mesh with the filter's options; each warning of the reader and the filter goes to
/// stderr as "PATH: warning: ...".
lod::Mesh read_input(const std::string& path, const InputArgs& a = {}, lod::FilterReport* report = nullptr);
/// lod::write_mesh, printing its warnings as "PATH: warning: ..." on stderr.
void write_output(const std::string& path, const lod::Mesh& mesh);
/// For "no legal collapse left" when a run stopped short: why, where the fold check refused the
/// last collapses offered (lod::CollapseTrace::fold_refusals_at_end), with the option that goes
/// further; empty otherwise.
std::string fold_stop_reason(uint32_t refusals, const lod::SimplifyOptions& options);

} // namespace lodcli
