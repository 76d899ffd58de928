// lodlab core: measured per-level error (see level_error.h).
#include "lodlab/level_error.h"
#include "eval/surface_point.h"
#include "eval/uv_locator.h"
#include "lodlab/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

namespace lod {

LevelErrorMeter::LevelErrorMeter(const Mesh& base, const LevelErrorOptions& options)
    : options_(options), base_tree_(std::make_unique<ClosestPointTree>(base)) {
    diagonal_ = bounding_box_diagonal(base.positions.data(), base.vertex_count());
    if (!(diagonal_ > 0)) diagonal_ = 1;
    // The base's samples, once: its vertices (every k-th when there are more than `samples`),
    // then edge and face samples. Only face samples count for the mean, as in metro().
    size_t cap = std::max<size_t>(1, options_.samples);
    size_t stride = (base.vertex_count() + cap - 1) / cap;
    stride = std::max<size_t>(1, stride);
    size_t vertex_index = 0;
    bool faces_started = false;
    sample_surface(base, options_.samples, options_.seed, [&](const double p[3], SampleKind kind, const double*) {
        if (kind == SampleKind::Vertex && vertex_index++ % stride != 0) return;
        if (kind == SampleKind::Face && !faces_started) {
            faces_started = true;
            base_face_begin_ = base_points_.size() / 3;
        }
        base_points_.insert(base_points_.end(), p, p + 3);
    });
    if (!faces_started) base_face_begin_ = base_points_.size() / 3;
    // the base's shading normal at each face sample: its wedge normals interpolated, or its
    // smooth vertex normals (area-weighted, as lodview's), at the triangle the sample lies on
    const bool wedge_normals = !base.wedges.normal.empty();
    if (!wedge_normals) vertex_normals_ = smooth_vertex_normals(base);
    if (!base.wedges.uv.empty()) {
        textured_base_ = &base;
        uv_locator_ = std::make_unique<detail::UvLocator>(base);
    }
    uint32_t hint = UINT32_MAX;
    for (size_t i = base_face_begin_; i < base_points_.size() / 3; ++i) {
        const double* p = &base_points_[3 * i];
        base_tree_->squared_distance(p, &hint);
        const size_t t = base_tree_->triangle_of(hint);
        std::array<double, 3> n = shading_normal(base, t, detail::closest_weights(base, t, p), nullptr, true);
        for (double x : n)
            base_normals_.push_back(float(x));
    }
}

std::array<double, 3> LevelErrorMeter::shading_normal(const Mesh& m, size_t t, const std::array<double, 3>& b,
                                                      const uint32_t* base_vertex, bool is_base) const {
    const bool carried = !vertex_normals_.empty() && (base_vertex || is_base);
    return detail::shading_normal_at(m, t, b, !m.wedges.normal.empty(), carried ? vertex_normals_.data() : nullptr,
                                     base_vertex);
}

double LevelErrorMeter::texture_distance(const Mesh& level, size_t t, const std::array<double, 3>& b) const {
    const uint32_t* c = &level.indices[3 * t];
    const float* corner_uv[3];
    double x[3] = {0, 0, 0}, uv[2] = {0, 0};
    for (int k = 0; k < 3; ++k) {
        const float* q = &level.positions[3 * size_t(c[k])];
        corner_uv[k] = &level.wedges.uv[2 * size_t(level.wedges.corner[3 * t + size_t(k)])];
        for (int j = 0; j < 3; ++j)
            x[j] += b[size_t(k)] * q[j];
        uv[0] += b[size_t(k)] * corner_uv[k][0];
        uv[1] += b[size_t(k)] * corner_uv[k][1];
    }
    // a triangle with no area in texture space maps a whole region to a line: no point of the
    // base has "its" texture coordinate in a sense worth measuring
    double b1, b2;
    if (!detail::barycentric_2d(corner_uv, uv, &b1, &b2)) return -1;
    const Mesh& base = *textured_base_;
    const uint32_t material = level.triangle_material(t);
    double best = -1;
    uv_locator_->triangles_at(uv, 1e-6, [&](uint32_t bt, const std::array<double, 3>& w) {
        if (base.triangle_material(bt) != material) return;
        double d2 = 0;
        for (int j = 0; j < 3; ++j) {
            double q = 0;
            for (int k = 0; k < 3; ++k)
                q += w[size_t(k)] * base.positions[3 * size_t(base.indices[3 * size_t(bt) + size_t(k)]) + size_t(j)];
            d2 += (q - x[j]) * (q - x[j]);
        }
        double d = std::sqrt(d2);
        if (best < 0 || d < best) best = d;
    });
    return best;
}

LevelErrorMeter::~LevelErrorMeter() = default;

LevelErrorMeter::Reading LevelErrorMeter::measure(const Mesh& level, bool vertices_on_base,
                                                  const uint32_t* base_vertex) const {
    Reading r;
    if (level.triangle_count() == 0) { // nothing left: call it the whole diagonal
        r.max = r.mean = 1.0;
        r.normal_max = r.normal_mean = 180.0;
        if (uv_locator_) r.texture_max = r.texture_mean = 1.0;
        return r;
    }
    // Forward: the base's samples against the level.
    ClosestPointTree tree(level);
    uint32_t hint = UINT32_MAX;
    double max_sq = 0, sum = 0, angle_max = 0, angle_sum = 0, texture_max = 0, texture_sum = 0;
    size_t n = base_points_.size() / 3, angles = 0, textures = 0;
    const bool texture = uv_locator_ && !level.wedges.uv.empty();
    for (size_t i = 0; i < n; ++i) {
        double d2 = tree.squared_distance(&base_points_[3 * i], &hint);
        max_sq = std::max(max_sq, d2);
        if (i < base_face_begin_) continue;
        sum += std::sqrt(d2);
        // the shading normals there: the base's at its sample, the level's at its closest point
        const float* nb = &base_normals_[3 * (i - base_face_begin_)];
        const size_t lt = tree.triangle_of(hint);
        const std::array<double, 3> lb = detail::closest_weights(level, lt, &base_points_[3 * i]);
        if (texture) { // the texture deviation at that closest point
            double d = texture_distance(level, lt, lb);
            if (d >= 0) {
                texture_max = std::max(texture_max, d);
                texture_sum += d;
                ++textures;
            }
        }
        std::array<double, 3> nl = shading_normal(level, lt, lb, base_vertex, false);
        if (nl[0] == 0 && nl[1] == 0 && nl[2] == 0) continue;
        if (nb[0] == 0 && nb[1] == 0 && nb[2] == 0) continue;
        // atan2 of the sine and the cosine: exact to rounding at small angles, where acos is not
        const double b0 = nb[0], b1 = nb[1], b2 = nb[2];
        const double cx = b1 * nl[2] - b2 * nl[1], cy = b2 * nl[0] - b0 * nl[2], cz = b0 * nl[1] - b1 * nl[0];
        double angle = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), b0 * nl[0] + b1 * nl[1] + b2 * nl[2]) *
                       (180.0 / 3.14159265358979323846);
        angle_max = std::max(angle_max, angle);
        angle_sum += angle;
        ++angles;
    }
    r.normal_max = angle_max;
    r.normal_mean = angles ? angle_sum / double(angles) : 0.0;
    r.texture_max = texture_max / diagonal_;
    r.texture_mean = textures ? texture_sum / double(textures) / diagonal_ : 0.0;
    r.texture_samples = textures;
    double forward_mean = n > base_face_begin_ ? sum / double(n - base_face_begin_) : 0.0;
    // Backward: the level's own samples against the base. A level whose vertices are base
    // vertices (every measure but pure QEM) has its vertex samples at distance 0: skipped.
    double back_max_sq = 0, back_sum = 0;
    size_t back_faces = 0;
    hint = UINT32_MAX;
    sample_surface(level, options_.samples, options_.seed, [&](const double p[3], SampleKind kind, const double*) {
        if (kind == SampleKind::Vertex && vertices_on_base) return;
        double d2 = base_tree_->squared_distance(p, &hint);
        back_max_sq = std::max(back_max_sq, d2);
        if (kind == SampleKind::Face) {
            back_sum += std::sqrt(d2);
            ++back_faces;
        }
    });
    double back_mean = back_faces > 0 ? back_sum / double(back_faces) : 0.0;
    r.max = std::sqrt(std::max(max_sq, back_max_sq)) / diagonal_;
    r.mean = std::max(forward_mean, back_mean) / diagonal_;
    return r;
}

std::vector<size_t> levels_to_measure(const ProgressiveSequence& seq, double step) {
    std::vector<size_t> levels;
    size_t k = seq.collapse_count();
    if (k == 0) return levels;
    step = std::max(step, 1.01);
    double goal = double(seq.triangle_count) / step;
    // triangles_after is non-increasing: walk it once
    for (size_t i = 0; i < k; ++i) {
        if (double(seq.triangles_after[i]) > goal) continue;
        levels.push_back(i + 1);
        while (goal >= double(seq.triangles_after[i]))
            goal /= step;
    }
    if (levels.empty() || levels.back() != k) levels.push_back(k);
    return levels;
}

bool measure_levels(const LevelErrorMeter& meter, const Mesh& base, ProgressiveSequence* seq,
                    const std::function<bool(double)>& progress, unsigned threads) {
    std::vector<size_t> levels = levels_to_measure(*seq, meter.options().step);
    std::vector<float> max(levels.size()), mean(levels.size()), normal_max(levels.size()), normal_mean(levels.size()),
        texture_max(levels.size()), texture_mean(levels.size());
    threads = std::max(1u, std::min<unsigned>(threads, unsigned(levels.size())));
    // One replayer per thread at most: parallel_for hands out the levels in increasing order, so
    // a replayer taken from the pool only ever moves on to a finer-indexed, coarser level.
    std::vector<std::unique_ptr<Replayer>> pool;
    std::mutex lock;
    size_t done = 0;
    std::atomic<bool> stopped{false};
    parallel_for(levels.size(), threads, [&](size_t j) {
        if (stopped) return;
        std::unique_ptr<Replayer> replay;
        {
            std::lock_guard<std::mutex> hold(lock);
            if (!pool.empty()) {
                replay = std::move(pool.back());
                pool.pop_back();
            }
        }
        if (!replay) replay = std::make_unique<Replayer>(base, *seq);
        replay->set_level(levels[j]);
        LevelErrorMeter::Reading r = meter.measure(replay->mesh(), !seq->moves_vertices(), seq->vertex_order.data());
        max[j] = float(r.max);
        mean[j] = float(r.mean);
        normal_max[j] = float(r.normal_max);
        normal_mean[j] = float(r.normal_mean);
        texture_max[j] = float(r.texture_max);
        texture_mean[j] = float(r.texture_mean);
        std::lock_guard<std::mutex> hold(lock);
        pool.push_back(std::move(replay));
        ++done;
        if (progress && !stopped && !progress(double(done) / double(levels.size()))) stopped = true;
    });
    if (stopped) return false;
    seq->measured_levels.clear();
    for (size_t level : levels)
        seq->measured_levels.push_back(uint32_t(level));
    seq->measured_max = std::move(max);
    seq->measured_mean = std::move(mean);
    seq->measured_normal_max = std::move(normal_max);
    seq->measured_normal_mean = std::move(normal_mean);
    seq->measured_texture_max.clear();
    seq->measured_texture_mean.clear();
    if (meter.measures_texture()) {
        seq->measured_texture_max = std::move(texture_max);
        seq->measured_texture_mean = std::move(texture_mean);
    }
    derive_level_errors(seq);
    return true;
}

namespace {

void derive(const ProgressiveSequence& seq, const std::vector<float>& reading, std::vector<float>* out) {
    size_t k = seq.collapse_count();
    out->assign(k, 0.0f);
    size_t prev_level = 0;
    double prev_value = 0;
    for (size_t j = 0; j < seq.measured_levels.size(); ++j) {
        size_t level = seq.measured_levels[j];
        double value = std::max(prev_value, double(reading[j])); // running maximum
        double d0 = seq.level_deviation(prev_level), d1 = seq.level_deviation(level);
        for (size_t l = prev_level + 1; l <= level; ++l) {
            double t = d1 > d0 ? (double(seq.level_deviation(l)) - d0) / (d1 - d0)
                               : double(l - prev_level) / double(level - prev_level);
            (*out)[l - 1] = float(prev_value + std::clamp(t, 0.0, 1.0) * (value - prev_value));
        }
        prev_level = level;
        prev_value = value;
    }
    // past the last measured level (a file written by another tool): hold the last value
    for (size_t l = prev_level + 1; l <= k; ++l)
        (*out)[l - 1] = float(prev_value);
    // float rounding must not break monotonicity
    for (size_t i = 1; i < k; ++i)
        (*out)[i] = std::max((*out)[i], (*out)[i - 1]);
}

} // namespace

void derive_level_errors(ProgressiveSequence* seq) {
    if (seq->measured_levels.empty()) {
        seq->lod_max.clear();
        seq->lod_mean.clear();
        return;
    }
    derive(*seq, seq->measured_max, &seq->lod_max);
    derive(*seq, seq->measured_mean, &seq->lod_mean);
}

namespace {

// A reading at the measured levels, at any level: the running maximum, linear between them.
double reading_at(const ProgressiveSequence& seq, const std::vector<float>& reading, size_t level) {
    if (reading.size() != seq.measured_levels.size() || reading.empty() || level == 0) return 0.0;
    double prev_value = 0;
    size_t prev_level = 0;
    for (size_t j = 0; j < reading.size(); ++j) {
        double value = std::max(prev_value, double(reading[j]));
        size_t at = seq.measured_levels[j];
        if (level <= at)
            return prev_value + (value - prev_value) * double(level - prev_level) / double(at - prev_level);
        prev_value = value;
        prev_level = at;
    }
    return prev_value;
}

} // namespace

double level_normal_deviation(const ProgressiveSequence& seq, size_t level, bool max) {
    return reading_at(seq, max ? seq.measured_normal_max : seq.measured_normal_mean, level);
}

double level_texture_deviation(const ProgressiveSequence& seq, size_t level, bool max) {
    return reading_at(seq, max ? seq.measured_texture_max : seq.measured_texture_mean, level);
}

void derive_level_errors(LodFile* file) {
    for (ProgressiveSequence& s : file->sequences)
        derive_level_errors(&s);
}

} // namespace lod
