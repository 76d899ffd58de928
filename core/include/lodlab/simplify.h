// lodlab core: the one half-edge-collapse engine that every measure drives (Ng & Wong §3
// steps 2-6). Its pieces are listed at the top of engine.cpp.
#pragma once

#include "lodlab/classify.h"
#include "lodlab/measures.h"
#include "lodlab/mesh.h"

#include <functional>

namespace lod {

/// How a Boundary vertex picks between its two boundary neighbours.
enum class BoundaryTarget : uint8_t {
    SmallerTurn, ///< the paper (§4.1): the smaller Phi, then the smaller cost (default)
    Cheaper,     ///< the smaller total cost (lodlab 0.1 before the paper's §4.1 reading; kept for comparison)
};

/// In what order collapses are taken.
enum class Schedule : uint8_t {
    /// The paper's step (5): always the cheapest legal collapse of the whole mesh, neighbours
    /// re-evaluated after each one (default).
    Exact,
    /// meshoptimizer's scheme: rank every vertex's best collapse once per pass, collapse an
    /// independent set of the cheapest (no two touching one fan), repeat. Each collapse is still
    /// exactly as evaluated; only the order is coarser.
    Batched,
};

/// The fold budget lodlab's commands and viewer use unless told otherwise (`--fold-budget off`):
/// a folded triangle is a visible defect on a real asset. SimplifyOptions itself defaults to the
/// paper's plain reading (no budget), which the bench's reproduction uses.
constexpr double kDefaultFoldBudgetPercent = 1.0;

/// The attribute term's weights lodlab's commands and viewer use (`--attributes`; chosen by
/// `lodlab bench`'s attribute table, docs/attributes.md, costs).
constexpr double kDefaultNormalWeight = 0.1;
constexpr double kDefaultUvWeight = 0.1;

struct SimplifyOptions {
    MethodDescriptor method = MethodDescriptor::single(Measure::DCLOD);
    /// A collapse is illegal when a surviving triangle's normal turns by more than this (docs/engine.md, legality).
    double max_normal_angle_degrees = 90.0;
    BoundaryTarget boundary_target = BoundaryTarget::SmallerTurn;
    Schedule schedule = Schedule::Exact;
    /// docs/engine.md, legality: against folds that build up over many collapses: a collapse is illegal when a
    /// surviving triangle's normal would lie more than this from any original normal of the
    /// surface it stands for (a cone of normals per triangle; 0 turns the test off).
    double max_normal_deviation_degrees = 0.0;
    /// docs/engine.md, legality: refuse a collapse after which a surviving triangle would face away from the
    /// nearest triangle of the input (tested at its centroid through an AABB tree of the input).
    bool refuse_folds = false;
    /// docs/engine.md, folds: a softer --refuse-folds: refuse a collapse only when it would take
    /// the share of the surface that faces away from the nearest input triangle past this many
    /// percent, and raise it (the engine's estimate, 36 jittered points a triangle; see
    /// legality.cpp). No level's estimated share passes it. 0: off. Set, it takes the place of
    /// refuse_folds.
    double fold_budget_percent = 0.0;
    /// With fold_budget_percent, once the estimated folded share has passed a quarter of the
    /// budget: a collapse that would add a share d of folded surface goes back into the queue,
    /// once, its cost multiplied by 1 + fold_penalty * d / budget, so that the budget goes to the
    /// folds that are cheapest by the measure instead of to the first in line
    /// (docs/engine.md; measured in docs/results.md). The cost recorded is the measure's own. 0: the hard
    /// budget alone.
    double fold_penalty = 16.0;
    /// With attributes (Mesh::wedges): the weights of the attribute term beside the measure's
    /// cost, how far the normal and the texture coordinate the new fan interpolates where the
    /// removed vertex was lie from the vertex's own (docs/attributes.md, costs). 1 puts a median term level with the
    /// median geometric cost; 0 leaves the attribute out. lodlab's commands default to kDefaultNormalWeight and
    /// kDefaultUvWeight; these defaults leave the term out.
    double normal_weight = 0.0;
    double uv_weight = 0.0;
    /// Threads one build may use: with the fold budget, the estimates each collapse needs are
    /// shared among them (docs/engine.md, folds). The sequence is the same for any count.
    unsigned threads = 1;
    /// Stop after this many collapses; the default runs until no legal collapse remains.
    size_t max_collapses = SIZE_MAX;
    /// Also stop as soon as at most this many triangles are left (0: no such bound).
    size_t min_triangles = 0;
    /// Run the connectivity checker after every collapse (tests only: O(V + F) each time).
    /// A violation throws std::logic_error naming the collapse and the broken invariant.
    bool check_invariants = false;
    /// Called about every 1 % of the vertices with the fraction done; return false to cancel.
    std::function<bool(double)> progress;
};

/// The collapses in the order they happened, in the input mesh's vertex and triangle ids.
struct CollapseTrace {
    std::vector<uint32_t> removed_vertex; ///< per collapse
    std::vector<uint32_t> target_vertex;  ///< per collapse: the vertex it collapsed onto
    std::vector<uint32_t> dead_offsets;   ///< CSR, size collapse_count + 1
    std::vector<uint32_t> dead_triangles; ///< triangles that vanish in each collapse (1 or 2)
    std::vector<float> new_position;      ///< 3 per collapse: target's new position (pure QEM only)
    /// With attributes (Mesh::wedges): per wedge of the input, the wedge of the target vertex it
    /// was mapped onto when its vertex collapsed (UINT32_MAX for wedges of vertices that stay).
    /// Each corner that switches takes the target of the wedge it held (docs/attributes.md).
    std::vector<uint32_t> wedge_target;
    /// Pure QEM on a mesh with attributes: the values the attribute quadric gives the target's
    /// wedges at its new position (docs/attributes.md, the attribute quadric). Per collapse, CSR
    /// over value_wedges (input wedge ids); value_stride floats per entry in new_values: the
    /// normal (3), texture coordinate (2) and colour (4), those the mesh has, in that order.
    /// Empty otherwise.
    std::vector<uint32_t> value_offsets;
    std::vector<uint32_t> value_wedges;
    std::vector<float> new_values;
    uint32_t value_stride = 0;
    std::vector<float> error;     ///< per collapse: conservative Hausdorff bound of the
                                  ///< level it yields, relative to the bbox diagonal
    std::vector<float> deviation; ///< per collapse: estimated deviation of the level (removed vertex to the new
                                  ///< planes, accumulated), relative to the diagonal; tighter, not a bound
    std::vector<float> cost;      ///< per collapse: the (blended) cost that chose it
    std::array<double, kMeasureCount> ratios{}; ///< blend ratios r_m that were used
    Classification classification;              ///< of the input mesh
    /// Collapses the fold check (SimplifyOptions::refuse_folds or fold_budget_percent) refused
    /// after the last one committed. Above 0 where the sequence ended short of what was asked,
    /// the fold check is part of why: it refused the last collapses the engine offered.
    uint32_t fold_refusals_at_end = 0;
    double seconds = 0;     ///< wall time of the simplification
    bool cancelled = false; ///< progress() asked to stop

    size_t collapse_count() const { return removed_vertex.size(); }
};

/// One candidate collapse evaluated as the engine would, on the unsimplified mesh.
struct CandidateReport {
    bool legal = false;                              ///< false: illegal, or w is not a neighbour of v
    double total = 0;                                ///< blended cost sum_m p_m r_m cost_m
    std::array<double, kMeasureCount> per_measure{}; ///< raw cost of each active measure
    std::array<double, kMeasureCount> ratios{};      ///< r_m (paper mode; auto needs the whole run)
    std::array<float, 3> placement{};                ///< where the target ends up (file units)
    double outline_turn = 0;             ///< Boundary vertex: Phi of Eqs. 2, 4, 6, 8 for this target (radians)
    uint32_t chosen_target = UINT32_MAX; ///< the target the engine's evaluation of v picks (UINT32_MAX: none)
};

/// Evaluates the collapse removed_vertex -> target_vertex with options.method, as the engine's
/// first evaluation would (costs on the unit-diagonal mesh, docs/measures.md). For tests and tools.
CandidateReport evaluate_collapse(const Mesh& mesh, uint32_t removed_vertex, uint32_t target_vertex,
                                  const SimplifyOptions& options);

/// Runs the collapse engine on a filtered mesh. Throws std::logic_error only when
/// check_invariants finds a broken invariant (a bug).
CollapseTrace simplify(const Mesh& mesh, const SimplifyOptions& options);

} // namespace lod
