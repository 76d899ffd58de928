// lodlab core: which collapses are allowed (docs/engine.md; see legality.h).
#include "simplify/legality.h"

namespace lod {
namespace detail {

void Legality::init(const LiveMesh& mesh, const SimplifyOptions& options, bool full_collapse) {
    full_collapse_ = full_collapse;
    cos_max_angle_ = std::cos(options.max_normal_angle_degrees * M_PI / 180.0);
    use_cones_ = options.max_normal_deviation_degrees > 0;
    max_deviation_ = options.max_normal_deviation_degrees * M_PI / 180.0;
    size_t nt = mesh.triangle_count();
    fold_budget_ = options.fold_budget_percent / 100.0;
    fold_penalty_ = fold_budget_ > 0 ? std::max(0.0, options.fold_penalty) : 0.0;
    if (options.refuse_folds || fold_budget_ > 0) {
        Mesh normalised;
        normalised.indices = mesh.tri;
        normalised.positions.resize(3 * mesh.vertex_count);
        for (size_t i = 0; i < mesh.vertex_count; ++i) {
            normalised.positions[3 * i] = float(mesh.pos[i].x);
            normalised.positions[3 * i + 1] = float(mesh.pos[i].y);
            normalised.positions[3 * i + 2] = float(mesh.pos[i].z);
        }
        original_ = std::make_unique<ClosestPointTree>(normalised);
        fold_hint_.assign(nt, UINT32_MAX);
        if (fold_budget_ > 0 && fold_penalty_ > 0) removed_hint_.assign(nt, UINT32_MAX);
        if (fold_budget_ > 0) {
            folded_share_.assign(nt, 0.0f); // the input faces itself
            vertex_distance_.assign(mesh.vertex_count, -1.0f);
            original_->build_normal_cones();
            // a check's batch holds some 7 to 20 estimates: more than 4 threads would mostly spin
            if (options.threads > 1) pool_ = std::make_unique<WorkerPool>(std::min(options.threads, 4u));
            folded_area_ = 0;
            total_area_ = 0;
            live_triangles_ = 0;
            since_refresh_ = 0;
            for (size_t t = 0; t < nt; ++t)
                if (mesh.tri_alive[t]) total_area_ += 0.5 * mesh.tri_geometry[t].cross_length, ++live_triangles_;
        }
    }
    if (use_cones_) {
        cone_.resize(nt);
        for (size_t t = 0; t < nt; ++t) {
            Vec3 n = mesh.unit_normal(uint32_t(t));
            cone_[t] = {float(n.x), float(n.y), float(n.z), 0.0f};
        }
    }
}

bool Legality::topology_legal(LiveMesh& mesh, uint32_t v, uint32_t w, const std::vector<RingEntry>& rv) const {
    const Adjacency& adj = mesh.adj;
    if (adj.count(w) + adj.count(v) > 2 * kMaxFanTriangles) return false; // keeps every fan bounded
    uint32_t vw_triangles = 0;
    uint32_t other_boundary = kNone; // v's other boundary neighbour
    for (const RingEntry& r : rv) {
        if (r.vertex == w)
            vw_triangles = r.edge_triangles;
        else if (r.edge_triangles == 1)
            other_boundary = r.vertex;
    }
    if (mesh.cls[v] == VertexClass::Boundary) {
        if (vw_triangles != 1) return false; // a Boundary vertex moves along its boundary only
        // Onto a locked (non-manifold) vertex, a boundary collapse can join boundary loops
        // that meet there: refused, the outline around a pinch stays as it is.
        if (mesh.cls[w] == VertexClass::Locked) return false;
    } else if (vw_triangles != 2) {
        return false;
    }
    // Opposite vertices of the triangles on edge (v, w).
    uint32_t opposite[2] = {kNone, kNone};
    uint32_t n_opp = 0;
    const uint32_t* tris = adj.begin(v);
    for (uint32_t i = 0; i < adj.count(v); ++i) {
        const uint32_t* t = mesh.corners(tris[i]);
        if (!holds(t, w)) continue;
        uint32_t o = t[0] != v && t[0] != w ? t[0] : t[1] != v && t[1] != w ? t[1] : t[2];
        if (n_opp < 2) opposite[n_opp] = o;
        ++n_opp;
    }
    if (n_opp != vw_triangles) return false;
    // One walk over w's fan for the rest:
    // - the link condition (Dey et al. 1999; Hoppe 1996): ring(v) ∩ ring(w) == the opposite
    //   vertices;
    // - a 3-edge boundary loop (v, w, other) must not vanish: w's edge to v's other boundary
    //   neighbour must not be a boundary edge as well (held by one triangle only);
    // - a surviving triangle (v, o1, o2) would become (w, o1, o2): refused if w already has it.
    uint32_t e = mesh.marks.next();
    std::vector<uint32_t>& mark = mesh.marks.mark;
    for (const RingEntry& r : rv)
        mark[r.vertex] = e;
    bool check_loop = mesh.cls[v] == VertexClass::Boundary && other_boundary != kNone;
    uint32_t held = 0;
    bool w_has_both = false;
    const uint32_t* wt = adj.begin(w);
    for (uint32_t i = 0; i < adj.count(w); ++i) {
        const uint32_t* t = mesh.corners(wt[i]);
        for (int k = 0; k < 3; ++k) {
            uint32_t x = t[k];
            if (x != w && x != v && mark[x] == e && x != opposite[0] && x != opposite[1]) return false;
        }
        if (check_loop) held += holds(t, other_boundary);
        if (n_opp == 2 && holds(t, opposite[0]) && holds(t, opposite[1])) w_has_both = true;
    }
    if (check_loop && held == 1) return false;
    if (w_has_both) {
        // rare: does v have the triangle (v, o1, o2) too?
        for (uint32_t i = 0; i < adj.count(v); ++i) {
            const uint32_t* t = mesh.corners(tris[i]);
            if (holds(t, opposite[0]) && holds(t, opposite[1])) return false;
        }
    }
    return true;
}

bool Legality::geometry_legal(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p) const {
    auto check = [&](uint32_t moving, uint32_t other) {
        const uint32_t* tris = mesh.adj.begin(moving);
        uint32_t vanishing[2] = {kNone, kNone};
        uint32_t n_vanishing = use_cones_ ? mesh.vanishing_triangles(moving, other, vanishing) : 0;
        for (uint32_t i = 0; i < mesh.adj.count(moving); ++i) {
            const uint32_t* t = mesh.corners(tris[i]);
            if (holds(t, other)) continue; // vanishes
            int k = corner_of(t, moving);
            Vec3 a = mesh.pos[t[(k + 1) % 3]], b = mesh.pos[t[(k + 2) % 3]];
            Vec3 n_new = cross(a - p, b - p);
            double len_new = length(n_new);
            Vec3 e0 = a - p, e1 = b - p, e2 = b - a;
            double longest = std::max(dot(e0, e0), std::max(dot(e1, e1), dot(e2, e2)));
            if (!(len_new > 1e-10 * longest)) return false; // degenerate sliver
            // the turn against the memoised unit normal (a degenerate old triangle has none)
            const LiveMesh::TriangleGeometry& old = mesh.tri_geometry[tris[i]];
            if (old.cross_length > 0 && dot(old.normal, n_new) < cos_max_angle_ * len_new) return false;
            if (use_cones_) {
                // docs/engine.md, legality: the new normal must stay within the deviation limit of every original
                // normal the triangle will stand for, its own cone's and those of the vanishing
                // triangles it takes over (the ones it shares an edge with).
                NormalCone cone = absorbed_cone(mesh, tris[i], vanishing, n_vanishing);
                if (angle_between((1.0 / len_new) * n_new, cone.axis()) + cone.angle > max_deviation_) return false;
            }
        }
        return true;
    };
    if (!check(v, w)) return false;
    if (full_collapse_ && !check(w, v)) return false;
    return true;
}

NormalCone Legality::absorbed_cone(const LiveMesh& mesh, uint32_t t, const uint32_t* vanishing,
                                   uint32_t n_vanishing) const {
    NormalCone cone = cone_[t];
    const uint32_t* c = mesh.corners(t);
    for (uint32_t j = 0; j < n_vanishing; ++j) {
        const uint32_t* d = mesh.corners(vanishing[j]);
        int shared = 0;
        for (int x = 0; x < 3; ++x)
            shared += (d[x] == c[0]) + (d[x] == c[1]) + (d[x] == c[2]);
        if (shared == 2) cone = merge_cones(cone, cone_[vanishing[j]]);
    }
    return cone;
}

void Legality::absorb_cones(const LiveMesh& mesh, uint32_t v, uint32_t w) {
    if (!use_cones_) return;
    uint32_t vanishing[2] = {kNone, kNone};
    uint32_t n_vanishing = mesh.vanishing_triangles(v, w, vanishing);
    auto absorb = [&](uint32_t moving, uint32_t other) {
        for (uint32_t i = 0; i < mesh.adj.count(moving); ++i) {
            uint32_t t = mesh.adj.begin(moving)[i];
            if (!holds(mesh.corners(t), other)) cone_[t] = absorbed_cone(mesh, t, vanishing, n_vanishing);
        }
    };
    absorb(v, w);
    if (full_collapse_) absorb(w, v); // w moves too: its survivors next to the vanishing pair
}

namespace {

// Triangle t's corners once `moving` is at p (its other corners stay).
void corners_after(const LiveMesh& mesh, uint32_t t, uint32_t moving, Vec3 p, Vec3 q[3]) {
    const uint32_t* c = mesh.corners(t);
    for (int k = 0; k < 3; ++k)
        q[k] = c[k] == moving ? p : mesh.pos[c[k]];
}

} // namespace

bool Legality::faces_away(uint32_t* hint, Vec3 at, Vec3 n) {
    double xyz[3] = {at.x, at.y, at.z}, nearest[3];
    original_->squared_distance(xyz, hint);
    original_->unit_normal(*hint, nearest);
    return n.x * nearest[0] + n.y * nearest[1] + n.z * nearest[2] < 0;
}

bool Legality::faces_original(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p) {
    if (fold_budget_ > 0) return within_budget(mesh, v, w, p);
    // The fold that a chain of per-collapse normal tests lets through: thin parts whose two sides
    // pass each other, folds that build up. Tested at four points of each triangle the collapse
    // changes, against the closest original triangle.
    auto check = [&](uint32_t moving, uint32_t other) {
        const uint32_t* tris = mesh.adj.begin(moving);
        for (uint32_t i = 0; i < mesh.adj.count(moving); ++i) {
            uint32_t t = tris[i];
            if (holds(mesh.corners(t), other)) continue; // vanishes
            Vec3 q[3];
            corners_after(mesh, t, moving, p, q);
            Vec3 n = cross(q[1] - q[0], q[2] - q[0]);
            // the centroid and a point towards each corner (barycentric 2/3, 1/6, 1/6)
            for (int s = 0; s < 4; ++s) {
                Vec3 at = s == 0 ? (1.0 / 3.0) * (q[0] + q[1] + q[2])
                                 : (2.0 / 3.0) * q[s - 1] + (1.0 / 6.0) * (q[s % 3] + q[(s + 1) % 3]);
                if (faces_away(&fold_hint_[t], at, n)) return false;
            }
        }
        return true;
    };
    return check(v, w) && (!full_collapse_ || check(w, v));
}

float Legality::facing_away_share(uint32_t* hint, const Vec3 q[3], int split, double reach, Random& random) {
    // Jittered stratified samples: one uniform point in each of the split^2 equal triangles of a
    // regular subdivision. A fixed pattern would be gamed: the engine keeps the collapses
    // whose folds fall between its points (a 4 x 4 pattern of sub-triangle centroids read less
    // than half the folded share that dense uniform sampling found; docs/engine.md).
    Vec3 n = cross(q[1] - q[0], q[2] - q[0]);
    int samples = split * split;
    double length_n = length(n);
    // A shortcut that gives the same answer: when no input triangle that could be nearest to
    // any point of q faces away from it, every sample reads 0 and the estimate is 0. A point x
    // of q lies within d(x) <= |x - c| + reach of the input, for each corner c; so the triangle
    // nearest x lies within |m - x| + |x - c| + reach of q's centroid m. Cut q into three
    // convex quads, each of a corner c, the midpoints of its two edges and m: over c's quad that
    // convex sum is largest at one of the quad's vertices, hence the radius below. The random
    // numbers the samples would have drawn are skipped, so every later estimate is unchanged.
    bool unfolded = !(length_n > 0); // a degenerate triangle faces nothing away
    if (!unfolded) {
        Vec3 m = (1.0 / 3.0) * (q[0] + q[1] + q[2]);
        double radius = 0;
        for (int k = 0; k < 3; ++k) {
            Vec3 mid = 0.5 * (q[k] + q[(k + 1) % 3]);
            radius = std::max({radius, length(q[k] - m), length(mid - m) + 0.5 * length(q[(k + 1) % 3] - q[k])});
        }
        radius = (radius + reach) * (1 + 1e-6) + 1e-12;
        double centre[3] = {m.x, m.y, m.z}, dir[3] = {n.x / length_n, n.y / length_n, n.z / length_n};
        unfolded = original_->all_face(centre, radius, dir);
    }
    if (unfolded) {
        random.skip(draws(split));
        return 0.0f;
    }
    int away = 0;
    for (int i = 0; i < split; ++i)
        for (int j = 0; j + i < split; ++j)
            for (int up = 0; up < (i + j + 1 < split ? 2 : 1); ++up) {
                // a uniform point of the unit triangle, then into sub-triangle (i, j), upright or
                // (up) the inverted one beside it
                double r1 = random.next(), r2 = random.next();
                if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
                double bi = up ? (i + 1 - r1) / split : (i + r1) / split;
                double bj = up ? (j + 1 - r2) / split : (j + r2) / split;
                away += faces_away(hint, (1.0 - bi - bj) * q[0] + bi * q[1] + bj * q[2], n);
            }
    return float(away) / float(samples);
}

void Legality::estimate(std::vector<Estimate>& batch) {
    // Where each estimate's numbers start: the estimates before it draw theirs first.
    const Random start = fold_random_;
    std::vector<uint64_t>& offsets = batch_offsets_;
    offsets.resize(batch.size());
    uint64_t total = 0;
    for (size_t k = 0; k < batch.size(); ++k) {
        offsets[k] = total;
        total += draws(batch[k].split);
    }
    auto one = [&](size_t k) {
        Estimate& e = batch[k];
        Random random = start;
        random.skip(offsets[k]);
        e.share = facing_away_share(e.hint, e.q, e.split, e.reach, random);
    };
    if (pool_) {
        pool_->run(batch.size(), one);
    } else {
        for (size_t k = 0; k < batch.size(); ++k)
            one(k);
    }
    fold_random_.skip(total);
}

Legality::Estimate Legality::current(const LiveMesh& mesh, uint32_t t) {
    Estimate e{t, kFoldSplit, corners_distance(mesh, mesh.corners(t)), {}, 0.0f, &fold_hint_[t]};
    corners_after(mesh, t, kNone, {}, e.q);
    return e;
}

namespace {

// The float nearest d that is not below it: the cached distances are bounds.
float float_at_least(double d) {
    float f = float(d);
    return double(f) < d ? std::nextafter(f, INFINITY) : f;
}

} // namespace

double Legality::vertex_distance(const LiveMesh& mesh, uint32_t u) {
    if (vertex_distance_[u] < 0) {
        Vec3 x = mesh.pos[u];
        double xyz[3] = {x.x, x.y, x.z};
        uint32_t hint = UINT32_MAX;
        vertex_distance_[u] = float_at_least(std::sqrt(original_->squared_distance(xyz, &hint)));
    }
    return vertex_distance_[u];
}

double Legality::corners_distance(const LiveMesh& mesh, const uint32_t corner[3]) {
    double reach = 0;
    for (int k = 0; k < 3; ++k) {
        double d;
        if (corner[k] != kNone) {
            d = vertex_distance(mesh, corner[k]);
        } else {
            // the point the checked collapse moves to: w's own place for a half-edge collapse
            if (pending_p_distance_ < 0) {
                if (full_collapse_) {
                    double xyz[3] = {pending_p_.x, pending_p_.y, pending_p_.z};
                    uint32_t hint = UINT32_MAX;
                    pending_p_distance_ = std::sqrt(original_->squared_distance(xyz, &hint));
                } else {
                    pending_p_distance_ = vertex_distance(mesh, pending_target_);
                }
            }
            d = pending_p_distance_;
        }
        reach = std::max(reach, d);
    }
    return reach;
}

// Each triangle's folded share is an estimate, and which estimate a decision rests on matters.
// The collapses that pass are partly those whose samples happened to miss their folds, so the
// estimate a check passed reads low; booking it would let the total drift low. What is booked
// when a collapse is committed is a second, independent estimate. The decisions still rest on
// the booked shares of the triangles a collapse replaces, which favours replacing triangles
// booked too high and keeping those booked too low; so near the budget every live triangle is
// estimated afresh each time the collapses since the last time number a sixteenth of them.
// With fewer sample points (16) and no refresh, the booked total read well below what Metro
// finds on the output; docs/engine.md gives the figures, docs/results.md the current ones.
//
// The penalty (SimplifyOptions::fold_penalty): without it the budget goes to the first folding
// collapses in cost order, and once it is spent every collapse that adds any folded area is
// refused, cheap ones included. With it, once the share has passed a quarter of the budget, each
// collapse that adds folded area is estimated and sent back once at a cost raised in proportion
// to the share of the budget it would use. What it costs and gains in Metro error and reach is
// measured by `lodlab bench` (docs/results.md, folded area).
bool Legality::within_budget(const LiveMesh& mesh, uint32_t v, uint32_t w, Vec3 p) {
    penalty_factor_ = 1;
    pending_target_ = w;
    pending_p_ = p;
    pending_p_distance_ = -1;
    bool near = folded_area_ > kFoldNear * fold_budget_ * total_area_;
    if (since_refresh_ >= std::max<size_t>(32, live_triangles_ / 16) && near) refresh_folds(mesh);
    // What the collapse removes and what it makes.
    pending_.clear();
    uint32_t gone[2];
    uint32_t n_gone = mesh.vanishing_triangles(v, w, gone);
    for (uint32_t j = 0; j < n_gone; ++j) {
        double a = 0.5 * mesh.tri_geometry[gone[j]].cross_length;
        pending_.push_back({gone[j], true, {kNone, kNone, kNone}, {}, 0.0, a, folded_share_[gone[j]] * a});
    }
    auto change = [&](uint32_t moving, uint32_t other) {
        const uint32_t* tris = mesh.adj.begin(moving);
        for (uint32_t i = 0; i < mesh.adj.count(moving); ++i) {
            uint32_t t = tris[i];
            if (holds(mesh.corners(t), other)) continue; // vanishes
            PendingTriangle x{t, false, {}, {}, 0.0, 0.5 * mesh.tri_geometry[t].cross_length, 0.0};
            corners_after(mesh, t, moving, p, x.q);
            for (int k = 0; k < 3; ++k)
                x.corner[k] = mesh.corners(t)[k] == moving ? kNone : mesh.corners(t)[k];
            x.area = 0.5 * length(cross(x.q[1] - x.q[0], x.q[2] - x.q[0]));
            x.old_folded = folded_share_[t] * x.old_area;
            pending_.push_back(x);
        }
    };
    change(v, w);
    if (full_collapse_) change(w, v); // w's own triangles move with it (their vanishing ones are v's)
    double made = 0, d_folded = 0, d_area = 0;
    for (const PendingTriangle& x : pending_) {
        made += x.area;
        d_folded -= x.old_folded;
        d_area += x.area - x.old_area;
    }
    // Far from the budget, a collapse passes even if all it makes were folded: no estimate then
    // (nor, below a quarter of the budget, a penalty).
    bool penalise = fold_penalty_ > 0 && near;
    if (!penalise && folded_area_ + made <= fold_budget_ * (total_area_ + d_area)) return true;
    // What the collapse makes, and with the penalty what it removes, as one batch (the removed
    // triangles' estimates search from hints of their own: they are the made ones' triangles)
    double made_folded = 0;
    batch_.clear();
    for (const PendingTriangle& x : pending_)
        if (!x.vanishes)
            batch_.push_back(
                {x.t, kFoldSplit, corners_distance(mesh, x.corner), {x.q[0], x.q[1], x.q[2]}, 0.0f, &fold_hint_[x.t]});
    const size_t made_count = batch_.size();
    if (penalise)
        for (const PendingTriangle& x : pending_) {
            batch_.push_back(current(mesh, x.t));
            removed_hint_[x.t] = fold_hint_[x.t]; // where the made one starts too: both lie near
            batch_.back().hint = &removed_hint_[x.t];
        }
    estimate(batch_);
    for (size_t k = 0, i = 0; i < pending_.size(); ++i)
        if (!pending_[i].vanishes) made_folded += batch_[k++].share * pending_[i].area;
    d_folded += made_folded;
    // within the budget, or no larger a share than before: so no level's share passes it (a
    // collapse can remove folded area and raise the share, when it removes more of the rest)
    double folded = folded_area_ + d_folded, area = total_area_ + d_area;
    if (penalise) {
        // The change the collapse makes, from fresh estimates of what it removes as well as of
        // what it makes: ordering by the booked shares of the triangles it removes would favour
        // replacing triangles booked too high and keep those booked too low, and the booked total
        // would drift below the surface's, and the output would end past its budget.
        double removed = 0;
        for (size_t i = 0; i < pending_.size(); ++i)
            removed += batch_[made_count + i].share * pending_[i].old_area;
        double added = (folded_area_ + made_folded - removed) / area - folded_area_ / total_area_;
        if (added > 0) penalty_factor_ = 1 + fold_penalty_ * added / fold_budget_;
    }
    return folded <= fold_budget_ * area || folded * total_area_ <= folded_area_ * area;
}

void Legality::refresh_folds(const LiveMesh& mesh) {
    folded_area_ = total_area_ = 0;
    live_triangles_ = 0;
    // in chunks, each estimated as a batch and booked in order
    constexpr uint32_t kChunk = 1024;
    for (uint32_t first = 0; first < mesh.triangle_count(); first += kChunk) {
        const uint32_t end = std::min<uint32_t>(uint32_t(mesh.triangle_count()), first + kChunk);
        batch_.clear();
        for (uint32_t t = first; t < end; ++t)
            if (mesh.tri_alive[t]) batch_.push_back(current(mesh, t));
        estimate(batch_);
        for (const Estimate& e : batch_) {
            double area = 0.5 * mesh.tri_geometry[e.t].cross_length;
            folded_share_[e.t] = e.share;
            folded_area_ += folded_share_[e.t] * area;
            total_area_ += area;
            ++live_triangles_;
        }
    }
    since_refresh_ = 0;
}

void Legality::commit_folds(const LiveMesh& mesh) {
    if (fold_budget_ <= 0) return;
    ++since_refresh_;
    // booked with fresh samples, not with the estimate the check decided on (see within_budget);
    // coarsely far from the budget (unbiased, only noisier; the refresh estimates everything
    // finely once the total comes within a quarter of the budget). Each booking can move the
    // total across that line, and with it the next one's split: the batch is estimated with the
    // split of the first, and from a booking whose split differs on they are made one by one.
    auto split_now = [&] { return folded_area_ > kFoldNear * fold_budget_ * total_area_ ? kFoldSplit : 2; };
    const int first_split = split_now();
    batch_.clear();
    for (const PendingTriangle& x : pending_)
        if (!x.vanishes)
            batch_.push_back(
                {x.t, first_split, corners_distance(mesh, x.corner), {x.q[0], x.q[1], x.q[2]}, 0.0f, &fold_hint_[x.t]});
    const Random start = fold_random_;
    if (pool_) estimate(batch_);
    fold_random_ = start;
    bool ahead = pool_ != nullptr; // the batch's shares still hold
    size_t k = 0;
    for (const PendingTriangle& x : pending_) {
        live_triangles_ -= x.vanishes;
        double share = 0.0;
        if (!x.vanishes) {
            Estimate& e = batch_[k++];
            const int split = split_now();
            if (ahead && split == e.split) {
                fold_random_.skip(draws(split));
            } else {
                ahead = false;
                e.split = split;
                e.share = facing_away_share(e.hint, e.q, split, e.reach, fold_random_);
            }
            share = e.share;
        }
        folded_share_[x.t] = float(share);
        folded_area_ += share * x.area - x.old_folded;
        total_area_ += x.area - x.old_area;
    }
    // the kept vertex moves to p when the target moves too (pure QEM)
    if (full_collapse_ && pending_target_ != kNone)
        vertex_distance_[pending_target_] = pending_p_distance_ < 0 ? -1.0f : float_at_least(pending_p_distance_);
    pending_.clear();
}

} // namespace detail
} // namespace lod
