// lodlab core, internal: which collapses are allowed (docs/engine.md; include only from core/*.cpp).
//
// Topology: the link condition, a boundary vertex moves along its boundary only, no 3-edge
// boundary loop vanishes, no duplicate triangle. Geometry: no surviving triangle turns by more
// than the configured angle or becomes a sliver; optionally no triangle leaves the cone
// of original normals it stands for, and no triangle faces away from the nearest input triangle
// (strictly, or only once the folded share of the whole surface has reached a budget).
#pragma once

#include "lodlab/closest_point.h"
#include "lodlab/simplify.h"
#include "simplify/live_mesh.h"
#include "util/normal_cone.h"
#include "util/random.h"
#include "util/worker_pool.h"

#include <memory>

namespace lod {
namespace detail {

class Legality {
public:
    /// Reads the limits from `options`; `full_collapse`: the target moves too (pure QEM).
    void init(const LiveMesh& mesh, const SimplifyOptions& options, bool full_collapse);

    /// Expects `ring_v` = the ring of v. Uses the mesh's vertex marks.
    bool topology_legal(LiveMesh& mesh, uint32_t v, uint32_t w, const std::vector<RingEntry>& ring_v) const;
    /// v -> w with the target at p (w's position unless the target moves).
    bool geometry_legal(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p) const;
    bool legal(LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p, const std::vector<RingEntry>& ring_v) const {
        return topology_legal(mesh, v, w, ring_v) && geometry_legal(mesh, v, w, p);
    }

    /// --refuse-folds or --fold-budget is on.
    bool checks_folds() const { return original_ != nullptr; }
    /// docs/engine.md, folds: false when a triangle the collapse changes would face away from the
    /// input surface nearest to it. O(log F) per triangle. With --fold-budget: false only when the
    /// collapse adds folded area and the surface's folded share would then pass the budget.
    bool faces_original(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p);
    /// With --fold-budget: books the folded area of the collapse faces_original() last passed
    /// (call it when that collapse is committed, before the next check).
    void commit_folds(const LiveMesh& mesh);
    /// With --fold-budget and a penalty (SimplifyOptions::fold_penalty): the factor the cost of
    /// the collapse faces_original() last passed is to be multiplied by, 1 when it adds no folded
    /// area or the folded share is still below a quarter of the budget.
    double fold_penalty_factor() const { return penalty_factor_; }
    /// --fold-budget with a penalty: collapses may be sent back (fold_penalty_factor()).
    bool penalises() const { return fold_penalty_ > 0; }

    /// Before the collapse v -> w changes the mesh: the survivors next to the vanishing triangles
    /// take over their cones (a no-op without --max-deviation).
    void absorb_cones(const LiveMesh& mesh, uint32_t v, uint32_t w);

    double cos_max_angle() const { return cos_max_angle_; }

private:
    NormalCone absorbed_cone(const LiveMesh& mesh, uint32_t t, const uint32_t* vanishing, uint32_t n_vanishing) const;

    bool full_collapse_ = false;
    double cos_max_angle_ = 0;
    bool use_cones_ = false;
    double max_deviation_ = M_PI;                // radians
    std::vector<NormalCone> cone_;               // per triangle: the original normals it stands for
    std::unique_ptr<ClosestPointTree> original_; // fold check: the input surface (normalised)
    std::vector<uint32_t> fold_hint_;            // per triangle: its last nearest original triangle
    std::vector<uint32_t> removed_hint_;         // the same, for the penalty's estimates of what a collapse removes
    // --fold-budget: per triangle, the share of its area that faces away; the live sums
    double fold_budget_ = 0;             // fraction; 0: strict refusal
    double fold_penalty_ = 0;            // SimplifyOptions::fold_penalty
    double penalty_factor_ = 1;          // of the last collapse checked
    static constexpr int kFoldSplit = 6; // 36 jittered samples a triangle
    // Within this share of the budget, the estimates are made finely and the penalty applies.
    static constexpr double kFoldNear = 0.25;
    Random fold_random_{7};
    std::vector<float> folded_share_;
    double folded_area_ = 0, total_area_ = 0;
    size_t live_triangles_ = 0, since_refresh_ = 0; // collapses booked since the last refresh
    struct PendingTriangle {
        uint32_t t;
        bool vanishes;
        uint32_t corner[3]; // after the collapse: live vertices, kNone for the one moved to p
        Vec3 q[3];          // after the collapse
        double area;        // after the collapse
        double old_area;    // before
        double old_folded;  // before: share x area
    };
    std::vector<PendingTriangle> pending_;
    // The distance bound behind facing_away_share's shortcut: per live vertex, its distance to
    // the input surface (-1 until asked; 0 for every vertex of a half-edge collapse, whose
    // vertices are the input's), and that of the point the checked collapse moves to.
    std::vector<float> vertex_distance_;
    uint32_t pending_target_ = kNone; // the vertex the checked collapse keeps (at pending_p_)
    Vec3 pending_p_{0, 0, 0};
    double pending_p_distance_ = -1;
    double vertex_distance(const LiveMesh& mesh, uint32_t u);
    double corners_distance(const LiveMesh& mesh, const uint32_t corner[3]);
    bool within_budget(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p);
    /// Does a triangle with normal n (any length) at `at` face away from the input triangle
    /// nearest there? `hint`: where the search starts, and where it ends (the slot found).
    bool faces_away(uint32_t* hint, Vec3 at, Vec3 n);
    /// The share of triangle q (live triangle t's corners after a collapse) whose samples face
    /// away; `reach`: an upper bound on its corners' distances to the input surface. Draws
    /// exactly 2 split^2 numbers from `random`, whatever it finds.
    /// `hint`: the search hint of the live triangle it stands for.
    float facing_away_share(uint32_t* hint, const Vec3 q[3], int split, double reach, Random& random);
    /// The random numbers an estimate of split^2 samples draws: two a sample.
    static uint64_t draws(int split) { return 2 * uint64_t(split) * uint64_t(split); }
    /// One estimate of a batch: triangle q of live triangle t, with its split and reach.
    struct Estimate {
        uint32_t t;
        int split;
        double reach;
        Vec3 q[3];
        float share;    // the result
        uint32_t* hint; // of t: estimates of a batch that run at once have hints of their own
    };
    /// Every estimate of `batch` (their hints distinct), each drawing its numbers from
    /// fold_random_ where it would if they were made one after another in order, so that the
    /// shares are the same for any thread count; fold_random_ ends past them all.
    void estimate(std::vector<Estimate>& batch);
    /// The estimate of live triangle t as it stands, fine.
    Estimate current(const LiveMesh& mesh, uint32_t t);
    void refresh_folds(const LiveMesh& mesh);
    std::unique_ptr<WorkerPool> pool_; // SimplifyOptions::threads > 1: the estimates share them
    std::vector<Estimate> batch_;
    std::vector<uint64_t> batch_offsets_;
};

} // namespace detail
} // namespace lod
