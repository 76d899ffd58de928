// lodlab core: the collapse engine shared by all measures (simplify.h).
//
// Ng & Wong, "Adaptive Model Simplification in Real-Time Rendering for Visualization", §3:
//   (1) filter noise, classify vertices   (2) user parameters   (3) evaluate every vertex
//   (4) priority queue, vertex linked to its neighbours   (5) collapse the cheapest vertex,
//   update   (6) terminate   (7) re-assemble.
// The operator is the half-edge collapse v -> w (paper: v1 -> v6): v is removed, the two
// triangles on edge (v,w) vanish and every other triangle of v's fan is re-attached to w:
//
/*
            a ------- b                        a ------- b
           / \  T_k  / \                      / \  T'_k / \
         ...  \     /  ...      v -> w      ...  \     /  ...
               \   /           ======>            \   /
          o1 ---- v ---- o2                 o1 ---- w ---- o2
            \     |     /                     (the triangles (v,w,o1)
             \    |    /                       and (v,w,o2) vanish)
                  w
*/
//
// Pure QEM (Garland & Heckbert 1997) runs a full edge collapse instead: w moves to the optimal
// position p of the summed quadric.
//
// The pieces: live_mesh.h (the mesh and its adjacency), classify.h (step 1), legality.h
// (docs/engine.md), measure_terms.h (the measures, paper §4, and their blend, §6), qem.h (QSlim), vertex_heap.h
// (step 4), checker.h (the invariants the tests check after every collapse). This file is the
// loop: evaluation (step 3), the queue, the collapse and its bookkeeping (step 5).
#include "lodlab/simplify.h"
#include "simplify/attribute_quadric.h"
#include "simplify/checker.h"
#include "simplify/legality.h"
#include "simplify/live_mesh.h"
#include "simplify/measure_terms.h"
#include "simplify/qem.h"
#include "simplify/seams.h"
#include "simplify/vertex_heap.h"

#include <algorithm>
#include <chrono>
#include <sstream>

namespace lod {

namespace {

using namespace detail;

// Schedule::Batched: the share of the ranked collapses one pass may take at most.
constexpr double kBatchShare = 0.2;

// The upper median of x (reordered); x not empty.
double median_in_place(std::vector<double>& x) {
    std::nth_element(x.begin(), x.begin() + long(x.size() / 2), x.end());
    return x[x.size() / 2];
}

class Engine {
public:
    Engine(const Mesh& mesh, const SimplifyOptions& options) : input_(mesh), options_(options) {}

    CollapseTrace run();
    CandidateReport probe(uint32_t v, uint32_t w);

private:
    void init(CollapseTrace& trace);
    /// The cost of v -> w, legal or not. Expects ring_v_ (and, for the vertex measures, the
    /// cost model's fan) of v.
    void candidate_cost(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out, bool with_per = false) {
        if (pure_qem_ && wedge_attributes_.active()) {
            // the attribute quadric (attribute_quadric.h): the seam rule first, since the wedge
            // map it builds says which quadrics merge
            if (!seams_.allows(mesh_, v, w)) {
                *out = CandidateCost();
                out->placement = mesh_.pos[w];
                return;
            }
            seams_.wedges_at(mesh_, w, &target_wedges_);
            Quadric extra = wedge_attributes_.collapse_quadric(seams_.map(), target_wedges_);
            // the map holds every wedge of v once: more than one entry, a seam vertex
            qem_collapse_cost(mesh_, quadric_, v, w, &extra, out, seams_.map().size() > 1, target_wedges_.size() > 1);
            return; // the quadric stands for the attributes: no fan term beside it
        }
        if (pure_qem_)
            qem_collapse_cost(mesh_, quadric_, v, w, nullptr, out);
        else
            model_.costs(mesh_, ring_v_, v, w, phi_factor, out, with_per);
        if (attribute_scale_[0] > 0 || attribute_scale_[1] > 0) {
            double dn, duv;
            if (seams_.attribute_change(mesh_, v, w, &dn, &duv))
                out->total += attribute_scale_[0] * dn + attribute_scale_[1] * duv;
        }
    }
    /// Sets attribute_scale_ from a sample of the initial candidates (seams.h, the attribute term).
    void calibrate_attributes();
    /// Pure QEM with attributes: the attribute quadric's weights, from the same sample.
    void calibrate_attribute_quadric();
    /// The calibrations' sample: every k-th vertex, about 4096 of them, that is not locked;
    /// `per_vertex(v)` once its ring is gathered, then `per_candidate(v, w)` for each neighbour
    /// along an edge it may collapse over.
    template <typename PerVertex, typename PerCandidate>
    void for_each_sampled_candidate(PerVertex per_vertex, PerCandidate per_candidate) {
        uint32_t stride = std::max<uint32_t>(1, uint32_t(mesh_.vertex_count / 4096));
        for (uint32_t v = 0; v < mesh_.vertex_count; v += stride) {
            if (mesh_.cls[v] == VertexClass::Locked) continue;
            mesh_.gather_ring(v, ring_v_);
            per_vertex(v);
            bool boundary = mesh_.cls[v] == VertexClass::Boundary;
            for (const RingEntry& r : ring_v_)
                if (r.edge_triangles == (boundary ? 1u : 2u)) per_candidate(v, r.vertex);
        }
    }
    bool candidate_legal(uint32_t v, uint32_t w, Vec3 p) {
        return legality_.legal(mesh_, v, w, p, ring_v_) && seams_.allows(mesh_, v, w);
    }
    bool evaluate_candidate(uint32_t v, uint32_t w, double phi_factor, CandidateCost* out) {
        if (!pure_qem_) model_.gather_fan(mesh_, v);
        candidate_cost(v, w, phi_factor, out, true);
        return candidate_legal(v, w, out->placement);
    }
    double evaluate(uint32_t v, uint32_t* target, Vec3* placement, std::array<double, kMeasureCount>* best_per);
    void auto_ratios(CollapseTrace& trace);
    void run_exact(CollapseTrace& trace);
    void run_batched(CollapseTrace& trace);
    /// Runs v -> w and its bookkeeping (trace, checker, progress); false once cancelled.
    bool commit(uint32_t v, uint32_t w, Vec3 p, double cost, CollapseTrace& trace);
    bool more_wanted(const CollapseTrace& trace) const;
    void collapse(uint32_t v, uint32_t w, Vec3 p, CollapseTrace& trace);
    void validate(size_t collapse_index) const;

    const Mesh& input_;
    const SimplifyOptions& options_;
    LiveMesh mesh_;
    Legality legality_;
    SeamGuard seams_;                         // with attributes: seam vertices move along their seams only
    std::array<double, 2> attribute_scale_{}; // the attribute term's factors (normal, uv); 0: off
    CostModel model_;
    std::vector<Quadric> quadric_;
    WedgeAttributes wedge_attributes_; // pure QEM with attributes: the attribute quadric per wedge
    std::vector<uint32_t> target_wedges_;
    std::vector<WedgeAttributes::UvTriangle> uv_fan_;
    /// Before v -> w: the triangles of both fans in texture space, each with the wedge of w its
    /// chart maps onto (WedgeAttributes::commit keeps the fitted coordinates inside them).
    void gather_uv_fan(uint32_t v, uint32_t w) {
        uv_fan_.clear();
        seams_.allows(mesh_, v, w); // the wedge map of this collapse
        auto add = [&](uint32_t t, uint32_t wedge) {
            WedgeAttributes::UvTriangle f;
            f.wedge = wedge;
            for (int k = 0; k < 3; ++k) {
                const float* uv = wedge_attributes_.uv_now(seams_.corner_wedge(3 * size_t(t) + size_t(k)));
                f.uv[k][0] = uv[0];
                f.uv[k][1] = uv[1];
            }
            uv_fan_.push_back(f);
        };
        for (uint32_t i = 0; i < mesh_.adj.count(v); ++i) {
            uint32_t t = mesh_.adj.begin(v)[i];
            const uint32_t* c = mesh_.corners(t);
            uint32_t a = seams_.corner_wedge(3 * size_t(t) + size_t(c[0] == v ? 0 : c[1] == v ? 1 : 2));
            for (const auto& m : seams_.map())
                if (m.first == a) add(t, m.second);
        }
        for (uint32_t i = 0; i < mesh_.adj.count(w); ++i) {
            uint32_t t = mesh_.adj.begin(w)[i];
            const uint32_t* c = mesh_.corners(t);
            if (holds(c, v)) continue; // among v's, above
            add(t, seams_.corner_wedge(3 * size_t(t) + size_t(c[0] == w ? 0 : c[1] == w ? 1 : 2)));
        }
    }
    bool pure_qem_ = false;
    std::array<double, kMeasureCount> weight_{}; // p_m * r_m
    std::vector<uint32_t> target_;
    std::vector<float> tri_error_;     // accumulated displacement bound per triangle
    std::vector<float> tri_deviation_; // accumulated plane-distance estimate per triangle
    double level_error_ = 0;
    double level_deviation_ = 0;
    std::vector<uint32_t> banned_; // --refuse-folds: per vertex, a target the fold check refused
    // The fold budget's penalty (SimplifyOptions::fold_penalty): per vertex, the cost before the
    // penalty (the cost recorded) once its current collapse was sent back, else 0 (only collapses
    // of positive cost are sent back).
    std::vector<double> deferred_cost_;
    /// After faces_original() passed v's collapse at `cost`: true when it is to go back into the
    /// queue at *penalised instead (once per evaluation of v).
    bool defer(uint32_t v, double cost, double* penalised) {
        if (deferred_cost_.empty() || deferred_cost_[v] > 0 || !(cost > 0)) return false;
        double factor = legality_.fold_penalty_factor();
        if (!(factor > 1)) return false;
        deferred_cost_[v] = cost;
        *penalised = cost * factor;
        return true;
    }
    double recorded_cost(uint32_t v, double cost) const {
        return !deferred_cost_.empty() && deferred_cost_[v] > 0 ? deferred_cost_[v] : cost;
    }
    void forget_deferral(uint32_t v) {
        if (!deferred_cost_.empty()) deferred_cost_[v] = 0;
    }
    std::vector<RingEntry> ring_v_, ring_w_, ring_tmp_;
    struct Candidate {
        double cost;
        double turn; // Boundary vertex: Phi, which picks the target before the cost does
        uint32_t ring_index;
        Vec3 placement;
    };
    std::vector<Candidate> candidates_;
    std::vector<uint32_t> scratch_;
    size_t live_triangles_ = 0;
    size_t progress_step_ = 1;
    // checker state
    TopologySummary topology_;
    std::vector<Vec3> tri_normal_;

    // Paper §4.1 on a Boundary vertex: "Vertex v1 can either be collapsed onto v2 or v9. We will
    // choose the smaller Phi value": Phi first, then the cost. Everything else: the cost.
    bool phi_first(uint32_t v) const {
        return mesh_.cls[v] == VertexClass::Boundary && !pure_qem_ &&
               options_.boundary_target == BoundaryTarget::SmallerTurn;
    }
    static bool precedes(const Candidate& x, const Candidate& y, bool by_turn) {
        if (by_turn && x.turn != y.turn) return x.turn < y.turn;
        if (x.cost != y.cost) return x.cost < y.cost;
        return x.ring_index < y.ring_index;
    }
};

// Paper §3 step (3): the vertex cost is the smallest cost over its legal collapses. The costs
// of all candidates come first (cheap, from the cached fan); legality, which is dearer, is
// tested in cost order and stops at the first legal one. Ties go to the earlier neighbour, as
// a plain scan would.
double Engine::evaluate(uint32_t v, uint32_t* target, Vec3* placement, std::array<double, kMeasureCount>* best_per) {
    *target = kNone;
    if (mesh_.cls[v] == VertexClass::Locked || !mesh_.vertex_alive[v]) return kInf;
    mesh_.gather_ring(v, ring_v_);
    if (!pure_qem_) model_.gather_fan(mesh_, v);
    double phi_factor = model_.needs_phi() ? model_.max_edge_angle_factor(mesh_, ring_v_, v) : 1.0;
    bool boundary = mesh_.cls[v] == VertexClass::Boundary;
    const bool by_turn = phi_first(v);
    if (best_per) {
        // --ratios auto wants every legal candidate's per-measure costs.
        best_per->fill(kInf);
        Candidate best{kInf, kInf, 0, Vec3()};
        for (uint32_t i = 0; i < ring_v_.size(); ++i) {
            const RingEntry& r = ring_v_[i];
            if (boundary && r.edge_triangles != 1) continue;
            if (!banned_.empty() && r.vertex == banned_[v]) continue; // the fold check refused it
            CandidateCost c;
            candidate_cost(v, r.vertex, phi_factor, &c, true);
            if (!candidate_legal(v, r.vertex, c.placement)) continue;
            for (int m = 0; m < kMeasureCount; ++m)
                (*best_per)[m] = std::min((*best_per)[m], c.per[m]);
            Candidate here{c.total, c.outline_turn, i, c.placement};
            if (c.total < kInf && (!(best.cost < kInf) || precedes(here, best, by_turn))) {
                best = here;
                *target = r.vertex;
                *placement = c.placement;
            }
        }
        return best.cost;
    }
    candidates_.clear();
    CandidateCost c;
    if (pure_qem_) {
        // the candidates' quadrics, fetched together rather than waited on one by one
        for (const RingEntry& r : ring_v_)
            __builtin_prefetch(&quadric_[r.vertex]);
        if (wedge_attributes_.active()) {
            // a seam vertex's wedges are found later, by the walk of its fan
            if (seams_.single_wedge(v) != kNone) wedge_attributes_.prefetch(seams_.single_wedge(v));
            for (const RingEntry& r : ring_v_)
                if (seams_.single_wedge(r.vertex) != kNone) wedge_attributes_.prefetch(seams_.single_wedge(r.vertex));
        }
    }
    for (uint32_t i = 0; i < ring_v_.size(); ++i) {
        const RingEntry& r = ring_v_[i];
        // An interior edge has two triangles, a boundary edge one (anything else is refused by
        // topology_legal anyway).
        if (r.edge_triangles != (boundary ? 1u : 2u)) continue;
        candidate_cost(v, r.vertex, phi_factor, &c);
        if (!(c.total < kInf)) continue; // NaN or infinite: never chosen
        if (!banned_.empty() && r.vertex == banned_[v]) continue;
        candidates_.push_back({c.total, c.outline_turn, i, c.placement});
    }
    // Selection rather than a sort: the cheapest candidate is nearly always legal.
    while (!candidates_.empty()) {
        size_t m = 0;
        for (size_t i = 1; i < candidates_.size(); ++i)
            if (precedes(candidates_[i], candidates_[m], by_turn)) m = i;
        Candidate best = candidates_[m];
        uint32_t w = ring_v_[best.ring_index].vertex;
        if (candidate_legal(v, w, best.placement)) {
            *target = w;
            *placement = best.placement;
            return best.cost;
        }
        candidates_[m] = candidates_.back();
        candidates_.pop_back();
    }
    return kInf;
}

void Engine::collapse(uint32_t v, uint32_t w, Vec3 p, CollapseTrace& trace) {
    // Paper §3 step (5): eliminate v, re-attach its fan to w.
    std::vector<uint32_t>& tri = mesh_.tri;
    std::vector<Vec3>& pos = mesh_.pos;
    Adjacency& adj = mesh_.adj;
    double move_v = length(pos[v] - p);
    double move_w = length(pos[w] - p);
    scratch_.assign(adj.begin(v), adj.begin(v) + adj.count(v));
    float worst = float(level_error_);
    // Deviation estimate: how far the removed vertex (and, for QEM, the moved target) lies from
    // the planes of the new triangles, the same distance PVLOD's d_k measures (Eq. 7).
    double step = 0;
    Vec3 pv = pos[v], pw = pos[w];
    for (uint32_t t : scratch_) {
        const uint32_t* c = &tri[3 * t];
        if (holds(c, w)) continue;
        int k = corner_of(c, v);
        Vec3 a = pos[c[(k + 1) % 3]], b = pos[c[(k + 2) % 3]];
        Vec3 n = normalized(cross(a - p, b - p));
        step = std::max(step, std::fabs(dot(pv - a, n)));
        if (pure_qem_) step = std::max(step, std::fabs(dot(pw - a, n)));
    }
    if (wedge_attributes_.has_uvs()) gather_uv_fan(v, w);
    legality_.absorb_cones(mesh_, v, w);
    seams_.commit(mesh_, v, w);
    float worst_dev = float(level_deviation_);
    float dead_dev = 0;
    for (uint32_t t : scratch_)
        if (holds(&tri[3 * t], w)) dead_dev = std::max(dead_dev, tri_deviation_[t]);
    for (uint32_t t : scratch_) {
        uint32_t* c = &tri[3 * t];
        if (holds(c, w)) {
            mesh_.tri_alive[t] = 0;
            for (int k = 0; k < 3; ++k)
                if (c[k] != v) adj.remove(c[k], t);
            trace.dead_triangles.push_back(t);
            continue;
        }
        int k = corner_of(c, v);
        c[k] = w;
        mesh_.update_triangle(t);
        adj.append(w, t);
        tri_error_[t] = float(tri_error_[t] + move_v);
        worst = std::max(worst, tri_error_[t]);
        tri_deviation_[t] = float(std::max(tri_deviation_[t], dead_dev) + step);
        worst_dev = std::max(worst_dev, tri_deviation_[t]);
    }
    adj.clear(v);
    mesh_.vertex_alive[v] = 0;
    if (pure_qem_) {
        const uint32_t* tris = adj.begin(w);
        for (uint32_t i = 0; i < adj.count(w); ++i) {
            uint32_t t = tris[i];
            // triangles that came from v already carry move_v; w's own ones move by move_w
            bool from_v = std::find(scratch_.begin(), scratch_.end(), t) != scratch_.end();
            if (!from_v) {
                tri_error_[t] = float(tri_error_[t] + move_w);
                tri_deviation_[t] = float(tri_deviation_[t] + step);
            }
            worst = std::max(worst, tri_error_[t]);
            worst_dev = std::max(worst_dev, tri_deviation_[t]);
        }
        pos[w] = p;
        for (uint32_t i = 0; i < adj.count(w); ++i)
            mesh_.update_triangle(adj.begin(w)[i]);
        quadric_[w] += quadric_[v];
        if (wedge_attributes_.active()) {
            // w's wedges (v's charts now among them) take the attribute quadric's values at p;
            // seams_.commit above left its wedge map in place
            seams_.wedges_at(mesh_, w, &target_wedges_);
            wedge_attributes_.commit(seams_.map(), target_wedges_, p, uv_fan_, &trace.value_wedges, &trace.new_values);
            trace.value_offsets.push_back(uint32_t(trace.value_wedges.size()));
        }
        Vec3 file = mesh_.file_position(p);
        trace.new_position.push_back(float(file.x));
        trace.new_position.push_back(float(file.y));
        trace.new_position.push_back(float(file.z));
    }
    level_error_ = worst;
    level_deviation_ = worst_dev;
    trace.deviation.push_back(float(level_deviation_));
    trace.removed_vertex.push_back(v);
    trace.target_vertex.push_back(w);
    trace.dead_offsets.push_back(uint32_t(trace.dead_triangles.size()));
    trace.error.push_back(float(level_error_));
}

// The checker, run after every collapse when check_invariants is set.
void Engine::validate(size_t index) const {
    auto fail = [&](const std::string& what) {
        std::ostringstream ss;
        ss << "invariant broken after collapse " << index << ": " << what;
        throw std::logic_error(ss.str());
    };
    size_t nt = mesh_.triangle_count();
    for (size_t t = 0; t < nt; ++t) {
        if (!mesh_.tri_alive[t]) continue;
        const uint32_t* c = mesh_.corners(uint32_t(t));
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
            fail("triangle " + std::to_string(t) + " has a repeated vertex");
        for (int k = 0; k < 3; ++k)
            if (!mesh_.vertex_alive[c[k]]) fail("triangle " + std::to_string(t) + " uses a removed vertex");
        Vec3 n = cross(mesh_.pos[c[1]] - mesh_.pos[c[0]], mesh_.pos[c[2]] - mesh_.pos[c[0]]);
        if (!(length(n) > 0)) {
            // Only a collapse that makes a triangle degenerate is a fault: with an extreme
            // coordinate range (1e17 beside 1) the unit-diagonal normalisation can leave input
            // triangles degenerate from the start.
            if (dot(tri_normal_[t], tri_normal_[t]) > 0) fail("triangle " + std::to_string(t) + " became degenerate");
            continue;
        }
        if (dot(normalized(n), tri_normal_[t]) < legality_.cos_max_angle() - 1e-9)
            fail("triangle " + std::to_string(t) + " flipped");
    }
    std::vector<std::pair<uint32_t, uint32_t>> links;
    for (uint32_t v = 0; v < mesh_.vertex_count; ++v) {
        if (!mesh_.vertex_alive[v] || mesh_.cls[v] == VertexClass::Locked) continue;
        VertexClass now = classify_fan(v, mesh_.adj.begin(v), mesh_.adj.count(v), mesh_.tri, links);
        if (now != mesh_.cls[v])
            fail("vertex " + std::to_string(v) + " changed class (fan no longer a single " +
                 (mesh_.cls[v] == VertexClass::Centre ? "cycle)" : "path)"));
    }
    if (std::string seam = seams_.broken_single(mesh_); !seam.empty()) fail(seam);
    // the fans were checked above, vertex by vertex: the summary skips them
    std::string change =
        topology_change(topology_, summarize_topology(mesh_.tri, mesh_.vertex_count, mesh_.tri_alive.data(), false));
    if (!change.empty()) fail(change);
}

void Engine::init(CollapseTrace& trace) {
    trace.classification = classify_vertices(input_);
    mesh_.init(input_, trace.classification.classes);
    size_t nt = mesh_.triangle_count();
    tri_error_.assign(nt, 0.0f);
    tri_deviation_.assign(nt, 0.0f);
    target_.assign(mesh_.vertex_count, kNone);

    // Blend (paper §6): cost = sum_m p_m r_m cost_m with p the normalised weights.
    const MethodDescriptor& method = options_.method;
    auto p = method.normalized_weights();
    pure_qem_ = method.is_pure_qem();
    legality_.init(mesh_, options_, pure_qem_);
    seams_.init(input_);
    if (legality_.checks_folds()) banned_.assign(mesh_.vertex_count, kNone);
    if (legality_.penalises()) deferred_cost_.assign(mesh_.vertex_count, 0.0);
    for (int m = 0; m < kMeasureCount; ++m) {
        trace.ratios[m] = initial_ratio(method, Measure(m));
        weight_[m] = p[m] * trace.ratios[m];
    }
    if (p[int(Measure::QEM)] > 0) quadric_ = vertex_quadrics(mesh_);
    if (pure_qem_ && input_.has_attributes()) {
        wedge_attributes_.init(input_, mesh_);
        if (wedge_attributes_.active()) {
            trace.value_stride = uint32_t(wedge_attributes_.stride());
            trace.value_offsets.assign(1, 0);
        }
    }
    model_.init(weight_, &quadric_);
}

void Engine::calibrate_attributes() {
    attribute_scale_ = {0.0, 0.0};
    if (wedge_attributes_.active()) {
        calibrate_attribute_quadric();
        return;
    }
    const double weight[2] = {seams_.has_normals() ? options_.normal_weight : 0.0,
                              seams_.has_uvs() ? options_.uv_weight : 0.0};
    if (!(weight[0] > 0) && !(weight[1] > 0)) return;
    // each sampled candidate's geometric cost and both terms
    std::vector<double> geometric, term[2];
    CandidateCost c;
    double phi = 1.0;
    for_each_sampled_candidate(
        [&](uint32_t v) {
            if (!pure_qem_) model_.gather_fan(mesh_, v);
            phi = model_.needs_phi() ? model_.max_edge_angle_factor(mesh_, ring_v_, v) : 1.0;
        },
        [&](uint32_t v, uint32_t w) {
            double d[2];
            if (!seams_.attribute_change(mesh_, v, w, &d[0], &d[1])) return;
            candidate_cost(v, w, phi, &c);
            if (std::isfinite(c.total) && c.total > 0) geometric.push_back(c.total);
            for (int k = 0; k < 2; ++k)
                if (d[k] > 0) term[k].push_back(d[k]);
        });
    // a flat or otherwise cost-free sample (every geometric cost 0): the terms alone order it
    double g = geometric.empty() ? 1.0 : median_in_place(geometric);
    std::array<double, 2> scale{};
    for (int k = 0; k < 2; ++k)
        if (weight[k] > 0 && !term[k].empty()) scale[k] = weight[k] * g / median_in_place(term[k]);
    attribute_scale_ = scale;
}

void Engine::calibrate_attribute_quadric() {
    const size_t ng = wedge_attributes_.group_count();
    std::vector<double> weight(ng, 0.0);
    for (size_t g = 0; g < ng; ++g) {
        auto kind = wedge_attributes_.group_kind(g);
        // colours share the texture coordinates' weight: both are what the surface shows
        weight[g] = kind == WedgeAttributes::kNormals ? options_.normal_weight : options_.uv_weight;
    }
    std::vector<double> factor(ng, 0.0);
    bool any = false;
    for (double x : weight)
        any = any || x > 0;
    if (any) {
        // As calibrate_attributes: each sampled candidate's geometric cost at its geometric
        // placement and each group's error there; a median error of a group then weighs `weight`
        // times a median collapse.
        std::vector<double> geometric, errors;
        std::vector<std::vector<double>> term(ng);
        CandidateCost c;
        for_each_sampled_candidate([](uint32_t) {},
                                   [&](uint32_t v, uint32_t w) {
                                       if (!seams_.allows(mesh_, v, w)) return;
                                       seams_.wedges_at(mesh_, w, &target_wedges_);
                                       qem_collapse_cost(mesh_, quadric_, v, w, nullptr, &c, seams_.map().size() > 1,
                                                         target_wedges_.size() > 1);
                                       wedge_attributes_.group_errors(seams_.map(), target_wedges_, c.placement,
                                                                      &errors);
                                       if (std::isfinite(c.total) && c.total > 0) geometric.push_back(c.total);
                                       for (size_t g = 0; g < ng; ++g)
                                           if (errors[g] > 0) term[g].push_back(errors[g]);
                                   });
        double gm = geometric.empty() ? 1.0 : median_in_place(geometric);
        for (size_t g = 0; g < ng; ++g)
            if (weight[g] > 0 && !term[g].empty()) factor[g] = weight[g] * gm / median_in_place(term[g]);
    }
    wedge_attributes_.set_weights(factor);
}

CandidateReport Engine::probe(uint32_t v, uint32_t w) {
    CandidateReport report;
    CollapseTrace trace;
    init(trace);
    calibrate_attributes();
    report.ratios = trace.ratios;
    if (v >= mesh_.vertex_count || w >= mesh_.vertex_count || mesh_.cls[v] == VertexClass::Locked) return report;
    mesh_.gather_ring(v, ring_v_);
    bool neighbour = false;
    for (const RingEntry& r : ring_v_)
        neighbour |= r.vertex == w;
    if (!neighbour) return report;
    double phi = model_.needs_phi() ? model_.max_edge_angle_factor(mesh_, ring_v_, v) : 1.0;
    CandidateCost c;
    report.legal = evaluate_candidate(v, w, phi, &c);
    if (report.legal) {
        report.total = c.total;
        report.per_measure = c.per;
        Vec3 file = mesh_.file_position(c.placement);
        report.placement = {float(file.x), float(file.y), float(file.z)};
        report.outline_turn = c.outline_turn;
    }
    Vec3 chosen_placement;
    evaluate(v, &report.chosen_target, &chosen_placement, nullptr);
    return report;
}

void Engine::auto_ratios(CollapseTrace& trace) {
    // With --ratios auto the per-measure costs are collected first and r_m = 1 / median(initial
    // costs of m) (docs/measures.md, the blend).
    const MethodDescriptor& method = options_.method;
    auto p = method.normalized_weights();
    std::array<double, kMeasureCount> unit{};
    for (int m = 0; m < kMeasureCount; ++m)
        unit[m] = model_.active(Measure(m)) ? 1.0 : 0.0;
    model_.set_weights(unit);
    std::vector<std::vector<double>> per(kMeasureCount);
    for (uint32_t v = 0; v < mesh_.vertex_count; ++v) {
        uint32_t t;
        Vec3 pl;
        std::array<double, kMeasureCount> best_per;
        evaluate(v, &t, &pl, &best_per);
        if (t == kNone) continue;
        for (int m = 0; m < kMeasureCount; ++m)
            if (model_.active(Measure(m)) && std::isfinite(best_per[m]) && best_per[m] > 0)
                per[m].push_back(best_per[m]);
    }
    for (int m = 0; m < kMeasureCount; ++m) {
        double r = 1.0;
        if (!per[m].empty()) r = 1.0 / median_in_place(per[m]);
        trace.ratios[m] = model_.active(Measure(m)) ? r : 1.0;
        weight_[m] = p[m] * trace.ratios[m];
    }
    model_.set_weights(weight_);
}

bool Engine::commit(uint32_t v, uint32_t w, Vec3 p, double cost, CollapseTrace& trace) {
    if (legality_.checks_folds()) legality_.commit_folds(mesh_); // the fold check just passed it
    trace.fold_refusals_at_end = 0;
    collapse(v, w, p, trace);
    trace.cost.push_back(float(cost));
    size_t n = trace.collapse_count();
    live_triangles_ -= trace.dead_offsets[n] - trace.dead_offsets[n - 1];
    if (options_.check_invariants) {
        validate(n - 1);
        for (uint32_t t : scratch_) // v's fan: the triangles that moved to w (or vanished)
            if (mesh_.tri_alive[t]) tri_normal_[t] = mesh_.unit_normal(t);
        if (pure_qem_) {
            const uint32_t* tris = mesh_.adj.begin(w);
            for (uint32_t i = 0; i < mesh_.adj.count(w); ++i)
                tri_normal_[tris[i]] = mesh_.unit_normal(tris[i]);
        }
    }
    if (options_.progress && n % progress_step_ == 0 && !options_.progress(double(n) / double(mesh_.vertex_count))) {
        trace.cancelled = true;
        return false;
    }
    return true;
}

bool Engine::more_wanted(const CollapseTrace& trace) const {
    return trace.collapse_count() < options_.max_collapses && live_triangles_ > options_.min_triangles;
}

CollapseTrace Engine::run() {
    auto start = std::chrono::steady_clock::now();
    CollapseTrace trace;
    init(trace);
    const MethodDescriptor& method = options_.method;
    if (method.active_count() != 1 && method.ratio_mode == RatioMode::Auto) auto_ratios(trace);
    calibrate_attributes();
    size_t nt = mesh_.triangle_count();
    size_t vertex_count = mesh_.vertex_count;
    if (options_.check_invariants) {
        topology_ = summarize_topology(mesh_.tri, vertex_count, mesh_.tri_alive.data(), false);
        tri_normal_.resize(nt);
        for (size_t t = 0; t < nt; ++t)
            tri_normal_[t] = mesh_.unit_normal(uint32_t(t));
    }
    // Every vertex but a handful goes: room for all collapses up front (no regrowth copies).
    trace.removed_vertex.reserve(vertex_count);
    trace.target_vertex.reserve(vertex_count);
    trace.dead_offsets.reserve(vertex_count + 1);
    trace.dead_triangles.reserve(nt);
    trace.error.reserve(vertex_count);
    trace.deviation.reserve(vertex_count);
    trace.cost.reserve(vertex_count);
    if (pure_qem_) trace.new_position.reserve(3 * vertex_count);
    if (trace.value_stride > 0) { // about one fitted wedge per collapse and wedge of the input
        trace.value_offsets.reserve(vertex_count + 1);
        trace.value_wedges.reserve(input_.wedges.count());
        trace.new_values.reserve(size_t(trace.value_stride) * input_.wedges.count());
    }
    trace.dead_offsets.push_back(0);
    progress_step_ = std::max<size_t>(1, vertex_count / 100);
    live_triangles_ = nt;
    if (options_.schedule == Schedule::Batched)
        run_batched(trace);
    else
        run_exact(trace);
    if (seams_.active()) trace.wedge_target = seams_.wedge_targets();
    trace.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return trace;
}

void Engine::run_exact(CollapseTrace& trace) {
    const MethodDescriptor& method = options_.method;
    size_t vertex_count = mesh_.vertex_count;
    const std::vector<uint8_t>& alive = mesh_.vertex_alive;
    // Initial evaluation (step 3) into the priority queue (step 4).
    VertexHeap heap(vertex_count);
    std::vector<uint32_t> stuck; // alive, unlocked vertices with no legal collapse right now
    auto refresh = [&](uint32_t v) {
        Vec3 pl;
        forget_deferral(v);
        double c = evaluate(v, &target_[v], &pl, nullptr);
        if (target_[v] == kNone) {
            heap.erase(v);
            if (alive[v] && mesh_.cls[v] != VertexClass::Locked) stuck.push_back(v);
        } else {
            heap.update(v, c);
        }
    };
    for (uint32_t v = 0; v < vertex_count; ++v)
        refresh(v);

    std::vector<uint32_t> affected;
    while (more_wanted(trace)) {
        if (heap.empty()) {
            // No queued collapse: re-test the stuck vertices once, their neighbourhoods may
            // have changed in ways their own fans did not show (the link condition looks at w).
            std::vector<uint32_t> retry;
            retry.swap(stuck);
            std::sort(retry.begin(), retry.end());
            retry.erase(std::unique(retry.begin(), retry.end()), retry.end());
            for (uint32_t v : retry)
                if (alive[v]) refresh(v);
            if (heap.empty()) break;
        }
        uint32_t v = heap.top();
        uint32_t w = target_[v];
        double cost = heap.key(v);
        // Lazy validation: the neighbourhood of w may have changed since v was evaluated.
        // A vertex measure's cost of v -> w depends on v's fan only, which has not changed
        // (v would have been re-evaluated), so legality is all there is to check; QEM's
        // placement is recomputed.
        CandidateCost check;
        mesh_.gather_ring(v, ring_v_);
        bool still_legal = w != kNone && alive[w];
        if (still_legal) {
            ring_tmp_ = ring_v_;
            if (pure_qem_) {
                still_legal = evaluate_candidate(v, w, 1.0, &check);
            } else {
                check.placement = mesh_.pos[w];
                still_legal = candidate_legal(v, w, mesh_.pos[w]);
            }
        }
        if (still_legal && legality_.checks_folds() && !legality_.faces_original(mesh_, v, w, check.placement)) {
            // Tested here, once per collapse, rather than for every candidate of every
            // evaluation: v is evaluated again without w until its neighbourhood changes. A
            // second refusal before then takes v out of the queue until a neighbour's collapse
            // re-evaluates it (not into `stuck`: the retry when the queue runs dry would pick the
            // same targets again, forever).
            ++trace.fold_refusals_at_end;
            if (banned_[v] != kNone) {
                heap.erase(v);
                continue;
            }
            banned_[v] = w;
            still_legal = false;
        }
        if (!still_legal) {
            refresh(v);
            continue;
        }
        double penalised;
        if (defer(v, cost, &penalised)) {
            heap.update(v, penalised); // it adds folded area: back into the queue, dearer
            continue;
        }
        heap.erase(v);
        // Neighbours to re-evaluate (step 5): the target and v's former neighbours; for QEM,
        // whose target moves, the whole new ring of w.
        affected.clear();
        for (const RingEntry& r : ring_tmp_)
            affected.push_back(r.vertex);
        if (!commit(v, w, pure_qem_ ? check.placement : mesh_.pos[w], recorded_cost(v, cost), trace)) break;
        if (pure_qem_) {
            mesh_.gather_ring(w, ring_w_);
            for (const RingEntry& r : ring_w_)
                affected.push_back(r.vertex);
        }
        if (!method.fastest) {
            std::sort(affected.begin(), affected.end());
            affected.erase(std::unique(affected.begin(), affected.end()), affected.end());
            for (uint32_t x : affected)
                if (alive[x]) {
                    if (!banned_.empty()) banned_[x] = kNone; // its neighbourhood changed
                    refresh(x);
                }
        }
    }
}

// After meshoptimizer's simplifier: each pass ranks the best collapse of every
// vertex, then runs the cheapest ones that touch no fan an earlier collapse of the pass touched.
// Such a collapse meets exactly the neighbourhood it was evaluated on, so it is legal and costs
// what it was ranked at; the queue of the exact schedule and its re-evaluation after every
// collapse are gone. A vertex is evaluated again at the next pass only when its fan or its
// target's fan changed.
void Engine::run_batched(CollapseTrace& trace) {
    size_t vertex_count = mesh_.vertex_count;
    const std::vector<uint8_t>& alive = mesh_.vertex_alive;
    std::vector<double> cost(vertex_count, kInf);
    std::vector<Vec3> placement(vertex_count);
    std::vector<uint8_t> dirty(vertex_count, 1);    // fan changed since the last evaluation
    std::vector<uint32_t> touched(vertex_count, 0); // pass number that last touched the fan
    std::vector<std::pair<double, uint32_t>> ranked;
    bool retried = false;
    for (uint32_t pass = 1; more_wanted(trace); ++pass) {
        // A vertex whose target's fan changed is evaluated again too (the link condition and the
        // duplicate test look at the target's fan).
        for (uint32_t v = 0; v < vertex_count; ++v)
            if (alive[v] && !dirty[v] && target_[v] != kNone && dirty[target_[v]]) dirty[v] = 2;
        ranked.clear();
        for (uint32_t v = 0; v < vertex_count; ++v) {
            if (!alive[v] || mesh_.cls[v] == VertexClass::Locked) continue;
            if (dirty[v]) {
                forget_deferral(v);
                cost[v] = evaluate(v, &target_[v], &placement[v], nullptr);
                if (!banned_.empty() && dirty[v] == 1) banned_[v] = kNone;
            }
            if (target_[v] != kNone) ranked.push_back({cost[v], v});
        }
        std::fill(dirty.begin(), dirty.end(), 0);
        if (ranked.empty()) break;
        // The cheapest kBatchShare of the ranked collapses, and none dearer than 1.5 times the
        // last of those (meshoptimizer's error goal), in cost order, ties by vertex id.
        size_t goal = std::max<size_t>(1, size_t(double(ranked.size()) * kBatchShare));
        std::nth_element(ranked.begin(), ranked.begin() + (goal - 1), ranked.end());
        double limit = 1.5 * ranked[goal - 1].first;
        size_t keep = 0;
        for (const auto& r : ranked)
            if (r.first <= limit) ranked[keep++] = r;
        ranked.resize(keep);
        std::sort(ranked.begin(), ranked.end());
        size_t done = 0, sent_back = 0;
        for (const auto& r : ranked) {
            if (done >= goal || !more_wanted(trace)) break;
            uint32_t v = r.second, w = target_[v];
            if (touched[v] == pass || touched[w] == pass) continue; // its neighbourhood changed
            if (legality_.checks_folds() && !legality_.faces_original(mesh_, v, w, placement[v])) {
                ++trace.fold_refusals_at_end;
                banned_[v] = w;
                dirty[v] = 2; // evaluated again next pass, without w
                continue;
            }
            if (defer(v, r.first, &cost[v])) {
                ++sent_back; // it adds folded area: ranked again next pass, dearer
                continue;
            }
            // Every vertex whose fan this collapse changes: v's ring (its triangles on v move to w)
            // and, when w moves (pure QEM), w's new ring too. A vertex next to w only keeps its fan;
            // if w is its target, the target rule above has it evaluated again.
            mesh_.gather_ring(v, ring_v_);
            for (const RingEntry& e : ring_v_)
                touched[e.vertex] = pass, dirty[e.vertex] = 1;
            touched[v] = touched[w] = pass;
            if (!commit(v, w, placement[v], recorded_cost(v, r.first), trace)) return;
            ++done;
            if (pure_qem_) {
                mesh_.gather_ring(w, ring_w_);
                for (const RingEntry& e : ring_w_)
                    touched[e.vertex] = pass, dirty[e.vertex] = 1;
            }
            dirty[w] = 1;
        }
        if (done == 0 && sent_back == 0) {
            // Nothing went (every candidate refused by the fold test): try every vertex once more,
            // as the exact schedule retries its stuck vertices.
            if (retried) break;
            retried = true;
            for (uint32_t v = 0; v < vertex_count; ++v)
                dirty[v] = alive[v];
        } else {
            retried = false;
        }
    }
}

} // namespace

CollapseTrace simplify(const Mesh& mesh, const SimplifyOptions& options) {
    Engine engine(mesh, options);
    return engine.run();
}

CandidateReport evaluate_collapse(const Mesh& mesh, uint32_t removed_vertex, uint32_t target_vertex,
                                  const SimplifyOptions& options) {
    Engine engine(mesh, options);
    return engine.probe(removed_vertex, target_vertex);
}

} // namespace lod
