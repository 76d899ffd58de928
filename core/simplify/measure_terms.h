// lodlab core, internal: the cost of a half-edge collapse under each measure (Ng & Wong §4,
// docs/measures.md; include only from core/*.cpp).
//
// Every vertex measure is a sum over the surviving triangles T_k = (v, a, b) -> T'_k = (w, a, b)
// of v's fan. Each is one small function of the terms of one survivor (kMeasureTerms in
// measure_terms.cpp, beside its equation); the cost model walks the active ones. Adding a measure
// is an enum value and a MeasureInfo row (measures.h/.cpp) and a row of kMeasureTerms.
#pragma once

#include "lodlab/measures.h"
#include "simplify/live_mesh.h"
#include "simplify/quadric.h"

#include <array>
#include <limits>
#include <vector>

namespace lod {
namespace detail {

/// The parts of a triangle T_k = (v, a, b) of v's fan that do not depend on the target:
/// computed once per evaluation of v instead of once per candidate.
struct FanEntry {
    uint32_t a, b;     ///< T_k = (v, a, b), counter-clockwise
    Vec3 pa, pb;       ///< their positions
    Vec3 n_old;        ///< unit normal of T_k
    double area_old;   ///< area of T_k
    double l_va, l_vb; ///< |v - a|, |v - b| (kNeedsEdgeLengths only)
    double l_ab;       ///< |b - a| (kNeedsEdgeLengths only)
    double corner;     ///< C(alpha_k / 2), alpha_k the angle of T_k at v (kNeedsCornerAngle only)
};

/// One survivor T_k -> T'_k of the collapse v -> w, as every measure sees it.
struct Survivor {
    const FanEntry* fan;
    Vec3 pv, pw;     ///< v1 and v6 in the paper's names (Fig. 3)
    double l_vw;     ///< |w - v|, the edge that collapses
    Vec3 n_new;      ///< unit normal of T'_k
    double area_new; ///< area of T'_k
    /// theta_k = 1 - n_k . n'_k, "borrowed from Hussain et al. (2003a)" (paper, below Eq. 1)
    double theta;
};

using TermFn = double (*)(const Survivor&);
/// A measure's sum over v's fan for the candidate w (sv holds pv, pw and l_vw): the loop with the
/// term inlined, for the common case of one active measure.
using FanSumFn = double (*)(const FanEntry* begin, const FanEntry* end, Survivor& sv, uint32_t w);

enum TermNeeds : uint8_t {
    kNeedsEdgeLengths = 1, ///< FanEntry::l_va, l_vb, l_ab
    kNeedsCornerAngle = 2, ///< FanEntry::corner
};

struct MeasureTerm {
    Measure measure;
    MeasureInfo info;       ///< what measure_info() returns
    TermFn term;            ///< null for QEM (a quadric, not a sum over the fan)
    FanSumFn fan_sum;       ///< sum over the survivors of `term`; null for QEM
    bool silhouette_weight; ///< the sum is multiplied by C(phi_v / 2) (PVLOD, Eq. 7)
    uint8_t needs;          ///< TermNeeds
};

/// The row of measure m.
const MeasureTerm& measure_term(Measure m);

constexpr double kInf = std::numeric_limits<double>::infinity();

/// What the cost model says of one candidate.
struct CandidateCost {
    double total = kInf;                     ///< blended cost
    std::array<double, kMeasureCount> per{}; ///< each measure's raw cost (for --ratios auto)
    Vec3 placement;                          ///< where the target ends up
    double outline_turn = 0;                 ///< Boundary vertex: Phi of Eqs. 2, 4, 6, 8 (radians)
};

/// Taylor polynomial of cos to order 4 (paper §4.4: "Cos(X) = 1 - X^2/2 + X^4/24").
inline double cos_taylor4(double x) {
    double x2 = x * x;
    return 1.0 - x2 / 2.0 + x2 * x2 / 24.0;
}

/// The blended vertex-measure cost of paper §6 over the half-edge collapse.
class CostModel {
public:
    /// `weights`: p_m r_m per measure; a measure with weight 0 is skipped.
    void init(const std::array<double, kMeasureCount>& weights, const std::vector<Quadric>* quadrics);
    void set_weights(const std::array<double, kMeasureCount>& weights) { weight_ = weights; }
    bool active(Measure m) const { return (active_mask_ & (1u << int(m))) != 0; }
    /// PVLOD is active: the evaluation needs max_edge_angle_factor.
    bool needs_phi() const { return active(Measure::PVLOD); }

    /// Caches v's fan; the costs of v's candidates then read it.
    void gather_fan(const LiveMesh& mesh, uint32_t v);
    /// Expects gather_fan(v) and `ring_v` = the ring of v. Fills out->per only `with_per`.
    void costs(const LiveMesh& mesh, const std::vector<RingEntry>& ring_v, uint32_t v, uint32_t w, double phi_factor,
               CandidateCost* out, bool with_per) const;
    /// Low & Tan's silhouette weight C(phi_v / 2) of v (Eq. 7), from its ring.
    double max_edge_angle_factor(const LiveMesh& mesh, const std::vector<RingEntry>& ring_v, uint32_t v);

private:
    std::array<double, kMeasureCount> weight_{};
    uint32_t active_mask_ = 0;
    std::vector<const MeasureTerm*> terms_; // the active vertex measures, in id order
    std::vector<int> active_;               // every active measure, QEM included, in id order
    uint8_t needs_ = 0;
    const std::vector<Quadric>* quadrics_ = nullptr;
    std::vector<FanEntry> fan_;
    std::vector<Vec3> unit_edges_;
};

} // namespace detail
} // namespace lod
