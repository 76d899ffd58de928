#include "lodview/renderer.h"

#include "lodlab/metro.h"
#include "shader_sources.h" // generated at build time from shaders/

#include "lodlab/io.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <stb_image.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace lodview {

// The per-wedge cutoff attribute's value for a glTF alphaMode BLEND material (shaders/mesh.frag;
// -1 is none, 0 and above a MASK cutoff).
constexpr float kBlendCutoff = -2.0f;

// ===========================================================================================
// Cameras
// ===========================================================================================

const char* view_name(View v) {
    switch (v) {
    case View::AngledRight:
        return "angled-right";
    case View::Right:
        return "right";
    case View::Left:
        return "left";
    case View::AngledLeft:
        return "angled-left";
    case View::PosX:
        return "+x";
    case View::NegX:
        return "-x";
    case View::PosY:
        return "+y";
    case View::NegY:
        return "-y";
    case View::PosZ:
        return "+z";
    case View::NegZ:
        return "-z";
    }
    return "?";
}

bool parse_view(const std::string& name, View* out) {
    for (View v : {View::AngledRight, View::Right, View::Left, View::AngledLeft, View::PosX, View::NegX, View::PosY,
                   View::NegY, View::PosZ, View::NegZ})
        if (name == view_name(v)) {
            *out = v;
            return true;
        }
    return false;
}

glm::vec3 Camera::eye() const {
    if (trackball) return target + distance * (orientation * glm::vec3(0, 0, 1));
    float y = glm::radians(yaw), p = glm::radians(pitch);
    return target + distance * glm::vec3(std::sin(y) * std::cos(p), std::sin(p), std::cos(y) * std::cos(p));
}

glm::quat Camera::rotation() const {
    if (trackball) return orientation;
    // yaw about +y after pitch about x (by -pitch, so that +pitch lifts the eye): the same eye
    // as eye()'s spherical angles
    return glm::angleAxis(glm::radians(yaw), glm::vec3(0, 1, 0)) *
           glm::angleAxis(glm::radians(-pitch), glm::vec3(1, 0, 0));
}

void Camera::set_trackball(bool on) {
    if (on == trackball) return;
    if (on) {
        orientation = rotation();
    } else {
        glm::vec3 d = orientation * glm::vec3(0, 0, 1); // from the target to the eye
        pitch = glm::degrees(std::asin(std::max(-1.0f, std::min(1.0f, d.y))));
        pitch = std::max(-89.0f, std::min(89.0f, pitch));
        yaw = glm::degrees(std::atan2(d.x, d.z));
    }
    trackball = on;
}

namespace {

// A point of the view on Shoemake's arcball: inside the unit circle, on the front of the unit
// sphere; outside, on its rim (so that a drag around the rim rolls the view).
glm::vec3 on_ball(glm::vec2 p) {
    float r2 = glm::dot(p, p);
    if (r2 <= 1.0f) return glm::vec3(p, std::sqrt(1.0f - r2));
    return glm::vec3(p / std::sqrt(r2), 0.0f);
}

} // namespace

void Camera::arcball(glm::vec2 from, glm::vec2 to) {
    glm::vec3 a = on_ball(from), b = on_ball(to);
    glm::vec3 axis = glm::cross(a, b);
    float len = glm::length(axis);
    if (len < 1e-7f) return;
    float angle = std::atan2(len, glm::dot(a, b));
    // The model turns by (axis, angle) in view space; the camera turns the other way about the
    // target: R' = R * q^-1.
    orientation = glm::normalize(orientation * glm::angleAxis(-angle, axis / len));
}

glm::mat4 Camera::view() const {
    glm::vec3 up = trackball ? orientation * glm::vec3(0, 1, 0) : glm::vec3(0, 1, 0);
    return glm::lookAt(eye(), target, up);
}

glm::mat4 Camera::upright() const {
    // z up: the model turns by -90 degrees about x, so that its +z points along +y
    return z_up ? glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0)) : glm::mat4(1.0f);
}

float Camera::fit_distance(float aspect) const {
    float half_y = glm::radians(fov_y) / 2.0f;
    float half_x = std::atan(std::tan(half_y) * std::max(aspect, 1e-3f));
    return 0.5f / std::sin(std::min(half_x, half_y)) * 1.05f; // 5 % margin
}

glm::mat4 Camera::projection(float aspect) const {
    if (orthographic) {
        float half = distance * std::tan(glm::radians(fov_y) / 2.0f);
        return glm::ortho(-half * aspect, half * aspect, -half, half, 0.01f, 1000.0f);
    }
    return glm::perspective(glm::radians(fov_y), aspect, 0.01f, 1000.0f);
}

float Camera::pixels_per_unit(float depth, int height) const {
    // orthographic: every depth is drawn at the scale of the target's
    float at = orthographic ? distance : std::max(depth, 1e-4f);
    return float(height) / (2.0f * std::tan(glm::radians(fov_y) / 2.0f) * at);
}

Camera camera_for_view(View v) {
    // Fig. 14: angled right side-view, right side-view, left side-view, angled left side-view.
    // The bundled cow faces +x with +y up: its right flank is seen from +z.
    // Then the axis views: the turntable's eye at yaw 0 lies on +z, at yaw 90 on +x; the views
    // along y stop at a pitch of 89 degrees, where +y still gives the screen's up direction.
    // yaw, pitch in degrees, indexed by View
    static const float kAngles[10][2] = {{40.0f, 15.0f}, {0.0f, 5.0f},   {180.0f, 5.0f}, {140.0f, 15.0f},
                                         {90.0f, 0.0f},  {-90.0f, 0.0f}, {0.0f, 89.0f},  {0.0f, -89.0f},
                                         {0.0f, 0.0f},   {180.0f, 0.0f}};
    Camera c;
    c.yaw = kAngles[int(v)][0];
    c.pitch = kAngles[int(v)][1];
    return c;
}

void reset_camera(Camera& cam, Camera fresh) {
    fresh.orthographic = cam.orthographic;
    fresh.set_trackball(cam.trackball);
    cam = fresh;
}

// ===========================================================================================
// GPU mesh
// ===========================================================================================

GpuMesh::~GpuMesh() {
    if (vao_) glDeleteVertexArrays(1, &vao_);
    if (boundary_vao_) glDeleteVertexArrays(1, &boundary_vao_);
    if (appearance_vao_) glDeleteVertexArrays(1, &appearance_vao_);
    GLuint buffers[27] = {positions_,
                          normals_,
                          classes_,
                          deviation_,
                          indices_,
                          boundary_buffer_,
                          wedge_positions_,
                          wedge_normals_,
                          wedge_uv_,
                          wedge_colour_,
                          wedge_layer_,
                          wedge_cutoff_,
                          wedge_indices_,
                          joints_,
                          weights_,
                          wedge_joints_,
                          wedge_weights_,
                          morph_positions_,
                          morph_normals_,
                          wedge_morph_positions_,
                          wedge_morph_normals_,
                          wedge_morph_uv_,
                          wedge_morph_colour_,
                          target_ranges_,
                          wedge_target_ranges_,
                          target_deltas_,
                          wedge_normal_layer_};
    for (GLuint b : buffers)
        if (b) glDeleteBuffers(1, &b);
    if (textures_) glDeleteTextures(1, &textures_);
    if (target_deltas_texture_) glDeleteTextures(1, &target_deltas_texture_);
}

namespace {

// Floats into a texture buffer of `format` texels, created on first use (`usage`: how often
// they change).
void fill_texture_buffer(GLuint* buffer, GLuint* texture, const std::vector<float>& data, GLenum format, GLenum usage) {
    if (!*buffer) {
        glGenBuffers(1, buffer);
        glGenTextures(1, texture);
    }
    glBindBuffer(GL_TEXTURE_BUFFER, *buffer);
    glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(data.size() * 4), data.data(), usage);
    glBindTexture(GL_TEXTURE_BUFFER, *texture);
    glTexBuffer(GL_TEXTURE_BUFFER, format, *buffer);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
}

// The bytes of a material's base-colour image (embedded, or its file), "" with a warning worded
// as the reader words it (so the status line shows it once) when the file cannot be read.
std::string texture_bytes(const lod::Material& m, std::string* warning) {
    if (!m.base_color_image.empty() || m.base_color_texture.empty()) return m.base_color_image;
    try {
        return lod::read_file(m.base_color_texture);
    } catch (const lod::InputError&) {
        *warning =
            "texture " + m.base_color_texture + " of material '" + m.name + "' is missing: its colour is drawn instead";
        return {};
    }
}

// RGBA8 pixels of an image's `bytes`, resampled (bilinear) to size x size; false, with a
// warning, when they cannot be decoded.
bool load_texture(const std::string& bytes, const std::string& material, int size, std::vector<unsigned char>* out,
                  std::string* warning) {
    int w = 0, h = 0, n = 0;
    unsigned char* pixels = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                                  int(std::min<size_t>(bytes.size(), INT32_MAX)), &w, &h, &n, 4);
    if (!pixels) {
        *warning = "texture of material '" + material + "' cannot be decoded (" + stbi_failure_reason() + ")";
        return false;
    }
    out->resize(size_t(size) * size * 4);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            float fx = (float(x) + 0.5f) * float(w) / float(size) - 0.5f;
            float fy = (float(y) + 0.5f) * float(h) / float(size) - 0.5f;
            int x0 = std::max(0, std::min(w - 1, int(std::floor(fx)))),
                y0 = std::max(0, std::min(h - 1, int(std::floor(fy))));
            int x1 = std::min(w - 1, x0 + 1), y1 = std::min(h - 1, y0 + 1);
            float tx = std::max(0.0f, std::min(1.0f, fx - float(x0))),
                  ty = std::max(0.0f, std::min(1.0f, fy - float(y0)));
            for (int c = 0; c < 4; ++c) {
                auto at = [&](int px, int py) {
                    return float(pixels[(size_t(py) * size_t(w) + size_t(px)) * 4 + size_t(c)]);
                };
                float v = (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x1, y0)) +
                          ty * ((1 - tx) * at(x0, y1) + tx * at(x1, y1));
                (*out)[(size_t(y) * size_t(size) + size_t(x)) * 4 + size_t(c)] = (unsigned char)std::lround(v);
            }
        }
    stbi_image_free(pixels);
    return true;
}

} // namespace

void GpuMesh::create_appearance() {
    const lod::Mesh& base = *base_;
    const lod::ProgressiveSequence& seq = *seq_;
    const lod::Wedges& w = base.wedges;
    const size_t nw = seq.wedge_order.size();
    has_file_normals_ = !w.normal.empty();
    has_uv_ = !w.uv.empty();
    // the textures: one layer a material, all at one size (the largest image's, at most 1024);
    // each image read once
    std::vector<std::string> sources(base.materials.size());
    std::vector<std::vector<unsigned char>> layers(base.materials.size());
    std::vector<int> layer_of(base.materials.size(), -1);
    int size = 0;
    for (size_t m = 0; m < base.materials.size(); ++m) {
        std::string warning;
        sources[m] = texture_bytes(base.materials[m], &warning);
        if (!warning.empty()) texture_warnings_.push_back(warning);
        int iw = 0, ih = 0, in = 0;
        if (sources[m].empty()) continue;
        if (stbi_info_from_memory(reinterpret_cast<const unsigned char*>(sources[m].data()),
                                  int(std::min<size_t>(sources[m].size(), INT32_MAX)), &iw, &ih, &in)) {
            size = std::max(size, std::max(iw, ih));
        } else {
            texture_warnings_.push_back("texture of material '" + base.materials[m].name + "' cannot be decoded (" +
                                        stbi_failure_reason() + ")");
            sources[m].clear();
        }
    }
    size = std::min(size, 1024);
    int count = 0;
    for (size_t m = 0; m < base.materials.size() && size > 0; ++m) {
        std::string warning;
        if (sources[m].empty()) continue;
        if (load_texture(sources[m], base.materials[m].name, size, &layers[m], &warning))
            layer_of[m] = count++;
        else
            texture_warnings_.push_back(warning);
    }
    if (count > 0) {
        glGenTextures(1, &textures_);
        glBindTexture(GL_TEXTURE_2D_ARRAY, textures_);
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_SRGB8_ALPHA8, size, size, count, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
        for (size_t m = 0; m < layers.size(); ++m)
            if (layer_of[m] >= 0)
                glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, layer_of[m], size, size, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                                layers[m].data());
        glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    }
    // per wedge, in the sequence's wedge order
    // the material's texture layer, and its alpha cutoff where it has one (glTF alphaMode MASK),
    // or kBlendCutoff for alphaMode BLEND (drawn in a second, blended pass)
    std::vector<float> normal, uv, colour, layer(nw, -1.0f), cutoff(nw, -1.0f);
    wedge_values(0, nw, &normal, &uv, &colour);
    for (size_t i = 0; i < nw; ++i) {
        uint32_t b = seq.wedge_order[i];
        uint32_t m = w.material.empty() ? 0 : w.material[b];
        if (m < layer_of.size()) layer[i] = float(layer_of[m]);
        if (m < base.materials.size() && base.materials[m].alpha_mode == lod::AlphaMode::Mask)
            cutoff[i] = base.materials[m].alpha_cutoff;
        if (m < base.materials.size() && base.materials[m].alpha_mode == lod::AlphaMode::Blend) {
            cutoff[i] = kBlendCutoff;
            has_blend_ = true;
        }
    }
    // positions per wedge, from the replayer's per-vertex ones (level 0)
    wedge_position_data_.resize(3 * nw);
    for (uint32_t v = 0; v < seq.vertex_count; ++v)
        for (uint32_t i = seq.wedge_offsets[v]; i < seq.wedge_offsets[v + 1]; ++i)
            std::memcpy(&wedge_position_data_[3 * size_t(i)], &replayer_->positions()[3 * size_t(v)], 12);
    glGenVertexArrays(1, &appearance_vao_);
    glBindVertexArray(appearance_vao_);
    auto buffer = [](GLuint* id, const std::vector<float>& data, GLuint location, GLint components, GLenum usage) {
        glGenBuffers(1, id);
        glBindBuffer(GL_ARRAY_BUFFER, *id);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * 4), data.data(), usage);
        glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, components * 4, nullptr);
        glEnableVertexAttribArray(location);
    };
    buffer(&wedge_positions_, wedge_position_data_, 0, 3, GL_DYNAMIC_DRAW);
    const GLenum values = seq.sets_values() ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW; // QEM's replay rewrites them
    buffer(&wedge_normals_, normal, 1, 3, values);
    buffer(&wedge_uv_, uv, 4, 2, values);
    buffer(&wedge_colour_, colour, 5, 4, values);
    buffer(&wedge_layer_, layer, 6, 1, GL_STATIC_DRAW);
    buffer(&wedge_cutoff_, cutoff, 7, 1, GL_STATIC_DRAW);
    glVertexAttrib1f(2, 0);
    glVertexAttrib1f(3, 0);
    glGenBuffers(1, &wedge_indices_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, wedge_indices_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(replayer_->wedge_indices().size() * sizeof(uint32_t)),
                 replayer_->wedge_indices().data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(0);
}

void GpuMesh::wedge_values(size_t begin, size_t end, std::vector<float>* normal, std::vector<float>* uv,
                           std::vector<float>* colour) const {
    const lod::Mesh& base = *base_;
    const lod::Wedges& w = base.wedges;
    const lod::ProgressiveSequence& seq = *seq_;
    // the attribute quadric's values where QEM set them (the replayer's, in the same layout)
    const std::vector<float>& fitted = replayer_->wedge_values();
    const size_t stride = seq.value_stride;
    const size_t n = end - begin;
    normal->assign(3 * n, 0.0f);
    uv->assign(2 * n, 0.0f);
    colour->assign(4 * n, 1.0f);
    for (size_t j = 0; j < n; ++j) {
        const size_t i = begin + j;
        const uint32_t b = seq.wedge_order[i];
        const float* x = fitted.empty() ? nullptr : &fitted[stride * i];
        if (has_file_normals_) {
            std::memcpy(&(*normal)[3 * j], x ? x : &w.normal[3 * size_t(b)], 12);
            if (x) x += 3;
        }
        if (has_uv_) {
            std::memcpy(&(*uv)[2 * j], x ? x : &w.uv[2 * size_t(b)], 8);
            if (x) x += 2;
        }
        uint32_t m = w.material.empty() ? 0 : w.material[b];
        for (int k = 0; k < 4; ++k) {
            float c = w.color.empty() ? 1.0f : x ? x[k] : w.color[4 * size_t(b) + size_t(k)];
            if (m < base.materials.size()) c *= base.materials[m].base_color[k];
            (*colour)[4 * j + size_t(k)] = c;
        }
    }
}

void GpuMesh::draw_appearance(bool with_normal_map) const {
    if (with_normal_map && normal_map_) {
        glActiveTexture(GL_TEXTURE4);
        glBindTexture(GL_TEXTURE_2D_ARRAY, normal_map_->texture());
    }
    glActiveTexture(GL_TEXTURE0);
    if (textures_) glBindTexture(GL_TEXTURE_2D_ARRAY, textures_);
    glBindVertexArray(appearance_vao_);
    glDrawElements(GL_TRIANGLES, GLsizei(3 * replayer_->triangle_count()), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    if (with_normal_map && normal_map_) {
        glActiveTexture(GL_TEXTURE4);
        glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        glActiveTexture(GL_TEXTURE0);
    }
}

void GpuMesh::set_normal_map(std::shared_ptr<const NormalMapTexture> map) {
    normal_map_ = std::move(map);
    if (!normal_map_ || !appearance_vao_) {
        normal_map_.reset();
        return;
    }
    const lod::Mesh& base = *base_;
    const lod::ProgressiveSequence& seq = *seq_;
    const std::vector<int>& layer_of = normal_map_->layer_of_material();
    std::vector<float> layer(seq.wedge_order.size(), -1.0f);
    for (size_t i = 0; i < layer.size(); ++i) {
        uint32_t b = seq.wedge_order[i];
        uint32_t m = base.wedges.material.empty() ? 0 : base.wedges.material[b];
        if (m < layer_of.size()) layer[i] = float(layer_of[m]);
    }
    glBindVertexArray(appearance_vao_);
    if (!wedge_normal_layer_) glGenBuffers(1, &wedge_normal_layer_);
    glBindBuffer(GL_ARRAY_BUFFER, wedge_normal_layer_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(layer.size() * 4), layer.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(15, 1, GL_FLOAT, GL_FALSE, 4, nullptr);
    glEnableVertexAttribArray(15);
    glBindVertexArray(0);
    check_gl("GpuMesh::set_normal_map");
}

NormalMapTexture::NormalMapTexture(const lod::NormalMap& map) : layer_of_material_(map.layer_of_material) {
    if (map.empty()) return;
    overlap_ = map.overlap();
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
    // linear RGBA8, premultiplied by coverage (lod::NormalMap::layers): the mipmaps average the
    // covered texels only once the shader divides by alpha
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, map.size, map.size, GLsizei(map.layers.size()), 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, nullptr);
    for (size_t l = 0; l < map.layers.size(); ++l)
        glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, GLint(l), map.size, map.size, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                        map.layers[l].data());
    glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
    // anisotropic filtering where the driver has it: an isotropic mip level blurs the normals
    // across the long axis of a stretched chart's footprint
    if (GLAD_GL_EXT_texture_filter_anisotropic || GLAD_GL_ARB_texture_filter_anisotropic) {
        GLfloat most = 1.0f;
        glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &most);
        glTexParameterf(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_ANISOTROPY, std::min(16.0f, most));
    }
    glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    check_gl("NormalMapTexture");
}

NormalMapTexture::~NormalMapTexture() {
    if (texture_) glDeleteTextures(1, &texture_);
}

std::shared_ptr<const NormalMapTexture> bake_normal_map_texture(const lod::Mesh& base, int size,
                                                                std::vector<std::string>* warnings) {
    lod::NormalMapOptions options;
    options.size = size;
    const lod::NormalMap map = lod::bake_normal_map(base, options);
    if (map.empty()) {
        warnings->push_back("no texture coordinates to bake a normal map over: drawn with its own normals");
        return nullptr;
    }
    const double overlap = map.overlap();
    if (overlap > 0.01) {
        char line[240];
        std::snprintf(line, sizeof line,
                      "normal map: %.1f %% of the covered texels lie under two charts with different normals "
                      "(mirrored or reused texture coordinates): left off the map, they keep the level's own normals",
                      100.0 * overlap);
        warnings->push_back(line);
    }
    return std::make_shared<NormalMapTexture>(map);
}

std::vector<uint32_t> GpuMesh::animation_elements(bool wedge_path) const {
    const lod::Mesh& base = *base_;
    const lod::ProgressiveSequence& seq = *seq_;
    if (wedge_path) return std::vector<uint32_t>(seq.wedge_order.begin(), seq.wedge_order.end());
    std::vector<uint32_t> out(seq.vertex_order.begin(), seq.vertex_order.begin() + seq.vertex_count);
    if (base.has_attributes()) {
        std::vector<uint32_t> first_wedge(base.vertex_count(), 0);
        for (size_t w = base.wedges.count(); w-- > 0;)
            first_wedge[base.wedges.vertex[w]] = uint32_t(w);
        for (uint32_t& e : out)
            e = first_wedge[e];
    }
    return out;
}

void GpuMesh::create_skin(const lod::SceneAnimation& animation) {
    const lod::Mesh& base = *base_;
    // the binding is per wedge of a mesh with attributes, else per vertex (animation_elements)
    const size_t elements = base.has_attributes() ? base.wedges.count() : base.vertex_count();
    if (animation.joints().size() != 4 * elements) return; // bound to another mesh
    auto gather = [&](const std::vector<uint32_t>& element_of, std::vector<float>* joints,
                      std::vector<float>* weights) {
        const size_t n = element_of.size();
        joints->resize(4 * n);
        weights->resize(4 * n);
        for (size_t i = 0; i < n; ++i) {
            const size_t e = element_of[i];
            for (size_t k = 0; k < 4; ++k) {
                (*joints)[4 * i + k] = float(animation.joints()[4 * e + k]);
                (*weights)[4 * i + k] = animation.weights()[4 * e + k];
            }
        }
    };
    auto buffer = [](GLuint* id, const std::vector<float>& data, GLuint location) {
        glGenBuffers(1, id);
        glBindBuffer(GL_ARRAY_BUFFER, *id);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * 4), data.data(), GL_STATIC_DRAW);
        glVertexAttribPointer(location, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
        glEnableVertexAttribArray(location);
    };
    std::vector<float> joints, weights;
    gather(animation_elements(false), &joints, &weights);
    glBindVertexArray(vao_);
    buffer(&joints_, joints, 8);
    buffer(&weights_, weights, 9);
    if (appearance_vao_) {
        gather(animation_elements(true), &joints, &weights);
        glBindVertexArray(appearance_vao_);
        buffer(&wedge_joints_, joints, 8);
        buffer(&wedge_weights_, weights, 9);
    }
    glBindVertexArray(0);
    skinned_ = true;
}

void GpuMesh::create_targets(const lod::SceneAnimation& animation, std::vector<std::string>* warnings) {
    const lod::Mesh& base = *base_;
    const std::vector<uint32_t>& offsets = animation.morph_offsets();
    const std::vector<lod::SceneAnimation::MorphDelta>& deltas = animation.morph_deltas();
    const size_t elements = base.has_attributes() ? base.wedges.count() : base.vertex_count();
    if (offsets.size() != elements + 1 || deltas.empty()) return; // nothing morphed, or bound to another mesh
    GLint most = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &most);
    if (2 * deltas.size() > size_t(std::max(most, 0))) {
        warnings->push_back("the morph targets are not drawn: their " + std::to_string(deltas.size()) +
                            " deltas exceed the GPU's texture buffer");
        return;
    }
    // two RGBA32F texels a delta: the position's and the weight's slot, the normal's
    std::vector<float> texels(8 * deltas.size());
    for (size_t k = 0; k < deltas.size(); ++k) {
        const auto& d = deltas[k];
        float* t = &texels[8 * k];
        for (int c = 0; c < 3; ++c) {
            t[c] = d.position[c];
            t[4 + c] = d.normal[c];
        }
        t[3] = float(d.slot);
        t[7] = 0;
    }
    fill_texture_buffer(&target_deltas_, &target_deltas_texture_, texels, GL_RGBA32F, GL_STATIC_DRAW);
    // per vertex of each path: its element's first delta and how many (attribute 14, integers)
    auto ranges = [&](const std::vector<uint32_t>& element_of, GLuint* id) {
        std::vector<uint32_t> r(2 * element_of.size());
        for (size_t i = 0; i < element_of.size(); ++i) {
            const size_t e = element_of[i];
            r[2 * i] = offsets[e];
            r[2 * i + 1] = offsets[e + 1] - offsets[e];
        }
        glGenBuffers(1, id);
        glBindBuffer(GL_ARRAY_BUFFER, *id);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(r.size() * 4), r.data(), GL_STATIC_DRAW);
        glVertexAttribIPointer(14, 2, GL_UNSIGNED_INT, 8, nullptr);
        glEnableVertexAttribArray(14);
    };
    glBindVertexArray(vao_);
    ranges(animation_elements(false), &target_ranges_);
    if (appearance_vao_) {
        glBindVertexArray(appearance_vao_);
        ranges(animation_elements(true), &wedge_target_ranges_);
    }
    glBindVertexArray(0);
    target_slots_ = animation.morph_slots();
}

void GpuMesh::create(const lod::Mesh& base, const lod::ProgressiveSequence& seq, const lod::SceneAnimation* animation) {
    base_ = &base;
    seq_ = &seq;
    replayer_ = std::make_unique<lod::Replayer>(base, seq);
    // normalise to a unit diagonal around the origin (docs/measures.md, the blend, uses the same frame for costs)
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (size_t i = 0; i < base.vertex_count(); ++i) {
        glm::vec3 p(base.positions[3 * i], base.positions[3 * i + 1], base.positions[3 * i + 2]);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    diagonal_ = std::max(glm::length(hi - lo), 1e-30f);
    model_ =
        glm::scale(glm::mat4(1.0f), glm::vec3(1.0f / diagonal_)) * glm::translate(glm::mat4(1.0f), -(lo + hi) * 0.5f);

    // vertex classes in the sequence's vertex order
    lod::Classification classes = lod::classify_vertices(base);
    std::vector<float> class_of(seq.vertex_count);
    for (uint32_t i = 0; i < seq.vertex_count; ++i)
        class_of[i] = float(int(classes.classes[seq.vertex_order[i]]));

    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(1, &positions_);
    glBindBuffer(GL_ARRAY_BUFFER, positions_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(replayer_->positions().size() * sizeof(float)),
                 replayer_->positions().data(), GL_DYNAMIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glEnableVertexAttribArray(0);
    glGenBuffers(1, &normals_);
    glBindBuffer(GL_ARRAY_BUFFER, normals_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(replayer_->positions().size() * sizeof(float)), nullptr, GL_DYNAMIC_DRAW);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glEnableVertexAttribArray(1);
    glGenBuffers(1, &classes_);
    glBindBuffer(GL_ARRAY_BUFFER, classes_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(class_of.size() * sizeof(float)), class_of.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 4, nullptr);
    glEnableVertexAttribArray(2);
    glGenBuffers(1, &deviation_); // filled by update_deviation, when the error map is shown
    glBindBuffer(GL_ARRAY_BUFFER, deviation_);
    std::vector<float> zeros(seq.vertex_count, 0.0f);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(zeros.size() * sizeof(float)), zeros.data(), GL_DYNAMIC_DRAW);
    glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, 4, nullptr);
    glEnableVertexAttribArray(3);
    deviation_level_ = SIZE_MAX;
    glGenBuffers(1, &indices_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(replayer_->indices().size() * sizeof(uint32_t)),
                 replayer_->indices().data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(0);

    glGenVertexArrays(1, &boundary_vao_);
    glBindVertexArray(boundary_vao_);
    glGenBuffers(1, &boundary_buffer_);
    glBindBuffer(GL_ARRAY_BUFFER, boundary_buffer_);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 12, nullptr);
    glEnableVertexAttribArray(0);
    glVertexAttrib3f(1, 0, 1, 0);
    glVertexAttrib1f(2, 1);
    glVertexAttrib1f(3, 0);
    glBindVertexArray(0);
    replayer_->clear_dirty();
    update_normals();
    boundary_dirty_ = true;
    boundary_tracker_ = lodapp::BoundaryTracker(); // a new sequence: the first update takes every slot
    boundary_lo_ = SIZE_MAX;
    boundary_hi_ = 0;
    if (seq.has_wedges() && base.has_attributes()) create_appearance();
    if (animation && !animation->empty()) {
        create_skin(*animation);
        create_targets(*animation, &texture_warnings_);
    }
    check_gl("GpuMesh::create");
}

double GpuMesh::set_level(size_t level) {
    auto start = std::chrono::steady_clock::now();
    morphing_ = false;
    replayer_->clear_dirty();
    replayer_->set_level(level);
    size_t b = replayer_->dirty_index_begin(), e = replayer_->dirty_index_end();
    if (b < e) {
        // the slots whose corners the replay wrote, for the boundary tracker (which adds the
        // span between the live counts itself)
        boundary_lo_ = std::min(boundary_lo_, b / 3);
        boundary_hi_ = std::max(boundary_hi_, (e + 2) / 3);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);
        glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, GLintptr(b * 4), GLsizeiptr((e - b) * 4),
                        replayer_->indices().data() + b);
        if (appearance_vao_) {
            // the same corners, over the wedges (the element buffer binding is not VAO state
            // when no VAO is bound, so this does not disturb the geometry VAO)
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, wedge_indices_);
            glBufferSubData(GL_ELEMENT_ARRAY_BUFFER, GLintptr(b * 4), GLsizeiptr((e - b) * 4),
                            replayer_->wedge_indices().data() + b);
        }
    }
    size_t vb = replayer_->dirty_vertex_begin(), ve = replayer_->dirty_vertex_end();
    if (vb < ve) {
        glBindBuffer(GL_ARRAY_BUFFER, positions_);
        glBufferSubData(GL_ARRAY_BUFFER, GLintptr(vb * 12), GLsizeiptr((ve - vb) * 12),
                        replayer_->positions().data() + 3 * vb);
        if (appearance_vao_) { // QEM moved these vertices: their wedges move with them
            uint32_t wb = seq_->wedge_offsets[vb], we = seq_->wedge_offsets[ve];
            for (size_t v = vb; v < ve; ++v)
                for (uint32_t i = seq_->wedge_offsets[v]; i < seq_->wedge_offsets[v + 1]; ++i)
                    std::memcpy(&wedge_position_data_[3 * size_t(i)], &replayer_->positions()[3 * v], 12);
            if (wb < we) {
                glBindBuffer(GL_ARRAY_BUFFER, wedge_positions_);
                glBufferSubData(GL_ARRAY_BUFFER, GLintptr(size_t(wb) * 12), GLsizeiptr(size_t(we - wb) * 12),
                                wedge_position_data_.data() + 3 * size_t(wb));
            }
        }
    }
    size_t wb = replayer_->dirty_wedge_begin(), we = replayer_->dirty_wedge_end();
    if (appearance_vao_ && wb < we) { // QEM's attribute quadric set these wedges' values
        std::vector<float> normal, uv, colour;
        wedge_values(wb, we, &normal, &uv, &colour);
        auto upload = [&](GLuint buffer, const std::vector<float>& data, size_t components) {
            glBindBuffer(GL_ARRAY_BUFFER, buffer);
            glBufferSubData(GL_ARRAY_BUFFER, GLintptr(wb * components * 4), GLsizeiptr(data.size() * 4), data.data());
        };
        upload(wedge_normals_, normal, 3);
        upload(wedge_uv_, uv, 2);
        upload(wedge_colour_, colour, 4);
    }
    double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    if (smooth_ && !base_normals_) update_normals();
    boundary_dirty_ = true; // extracted when next drawn, not on every level change
    return us;
}

void GpuMesh::set_smooth(bool smooth, bool base_normals) {
    if (smooth == smooth_ && base_normals == base_normals_) return;
    smooth_ = smooth;
    base_normals_ = base_normals;
    if (smooth_) update_normals();
    if (morphing_) { // the coarser end's normals change with the shading
        float weight = morph_weight_;
        begin_morph(morph_from_, morph_to_, morph_start_, crossfade_);
        morph_weight_ = weight;
    }
}

namespace {

// Area-weighted vertex normals of the first `triangles` triangles, not normalised, O(F).
std::vector<float> vertex_normals(const std::vector<float>& p, const std::vector<uint32_t>& idx, size_t triangles) {
    std::vector<float> n(p.size(), 0.0f);
    for (size_t t = 0; t < triangles; ++t) {
        const uint32_t* c = &idx[3 * t];
        glm::vec3 a(p[3 * c[0]], p[3 * c[0] + 1], p[3 * c[0] + 2]);
        glm::vec3 b(p[3 * c[1]], p[3 * c[1] + 1], p[3 * c[1] + 2]);
        glm::vec3 d(p[3 * c[2]], p[3 * c[2] + 1], p[3 * c[2] + 2]);
        glm::vec3 f = glm::cross(b - a, d - a);
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                n[3 * c[k] + j] += f[j];
    }
    return n;
}

} // namespace

void GpuMesh::update_normals() {
    // Area-weighted vertex normals: of the current level, or of level 0 (the full resolution's,
    // DrawStyle::base_normals; made again only when the shading changes, never per level, since
    // they never change).
    if (base_normals_) {
        std::vector<float> level0_positions;
        std::vector<uint32_t> level0_indices;
        lod::initial_buffers(*base_, *seq_, &level0_positions, &level0_indices);
        normal_data_ = vertex_normals(level0_positions, level0_indices, seq_->triangle_count);
    } else {
        normal_data_ = vertex_normals(replayer_->positions(), replayer_->indices(), replayer_->triangle_count());
    }
    glBindBuffer(GL_ARRAY_BUFFER, normals_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(normal_data_.size() * 4), normal_data_.data());
}

double GpuMesh::begin_morph(size_t from, size_t to, double start, bool crossfade) {
    auto t0 = std::chrono::steady_clock::now();
    const lod::ProgressiveSequence& seq = *seq_;
    from = std::min(from, seq.collapse_count());
    to = std::min(to, seq.collapse_count());
    const size_t fine = std::min(from, to), coarse = std::max(from, to);
    if (level() != fine) set_level(fine);
    morphing_ = false;
    if (fine == coarse) return 0;
    std::vector<uint32_t> va, wa;
    lod::level_ancestors(seq, fine, coarse, &va, &wa);
    // the coarser end as its level has it: replayed there and back, on the CPU alone (the
    // replay is exact both ways, and what it marks dirty is cleared)
    replayer_->set_level(coarse);
    const std::vector<float>& cp = replayer_->positions();
    std::vector<float> position(3 * va.size()), normal;
    for (size_t v = 0; v < va.size(); ++v)
        std::memcpy(&position[3 * v], &cp[3 * size_t(va[v])], 12);
    if (smooth_) {
        // the normals the coarser level is drawn with: its own, or the full resolution's
        std::vector<float> level_normals =
            base_normals_ ? normal_data_ : vertex_normals(cp, replayer_->indices(), replayer_->triangle_count());
        normal.resize(3 * va.size());
        for (size_t v = 0; v < va.size(); ++v)
            std::memcpy(&normal[3 * v], &level_normals[3 * size_t(va[v])], 12);
    }
    std::vector<float> wedge_position, wedge_normal, wedge_uv, wedge_colour;
    if (appearance_vao_ && !wa.empty()) {
        std::vector<float> n, uv, colour;
        const size_t wc = seq.level_wedge_count(coarse);
        wedge_values(0, wc, &n, &uv, &colour);
        wedge_position.resize(3 * wa.size());
        wedge_normal.resize(3 * wa.size());
        wedge_uv.resize(2 * wa.size());
        wedge_colour.resize(4 * wa.size());
        for (uint32_t v = 0; v < va.size(); ++v)
            for (uint32_t w = seq.wedge_offsets[v]; w < seq.wedge_offsets[v + 1]; ++w) {
                const size_t a = wa[w];
                std::memcpy(&wedge_position[3 * size_t(w)], &cp[3 * size_t(va[v])], 12);
                std::memcpy(&wedge_normal[3 * size_t(w)], &n[3 * a], 12);
                std::memcpy(&wedge_uv[2 * size_t(w)], &uv[2 * a], 8);
                std::memcpy(&wedge_colour[4 * size_t(w)], &colour[4 * a], 16);
            }
    }
    replayer_->set_level(fine);
    replayer_->clear_dirty();
    // the buffers hold every vertex and wedge of level 0; made on the first morph
    auto upload = [](GLuint vao, GLuint* id, GLuint location, GLint components, size_t capacity,
                     const std::vector<float>& data) {
        glBindVertexArray(vao);
        if (!*id) {
            glGenBuffers(1, id);
            glBindBuffer(GL_ARRAY_BUFFER, *id);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity * size_t(components) * 4), nullptr, GL_DYNAMIC_DRAW);
            glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, components * 4, nullptr);
            glEnableVertexAttribArray(location);
        }
        glBindBuffer(GL_ARRAY_BUFFER, *id);
        if (!data.empty()) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(data.size() * 4), data.data());
        glBindVertexArray(0);
    };
    upload(vao_, &morph_positions_, 10, 3, seq.vertex_count, position);
    upload(vao_, &morph_normals_, 11, 3, seq.vertex_count, normal);
    if (!wedge_position.empty()) {
        const size_t nw = seq.wedge_order.size();
        upload(appearance_vao_, &wedge_morph_positions_, 10, 3, nw, wedge_position);
        upload(appearance_vao_, &wedge_morph_normals_, 11, 3, nw, wedge_normal);
        upload(appearance_vao_, &wedge_morph_uv_, 12, 2, nw, wedge_uv);
        upload(appearance_vao_, &wedge_morph_colour_, 13, 4, nw, wedge_colour);
    }
    morphing_ = true;
    crossfade_ = crossfade;
    morph_from_ = from;
    morph_to_ = to;
    morph_start_ = start;
    set_morph(0.0f);
    check_gl("GpuMesh::begin_morph");
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void GpuMesh::set_morph(float progress) {
    progress = std::min(std::max(progress, 0.0f), 1.0f);
    morph_weight_ = morph_to_ > morph_from_ ? progress : 1.0f - progress; // the coarser end's weight
}

void GpuMesh::update_boundary() const {
    // Boundary edges of the current level (edges held by one triangle), as line segments: the
    // tracker looks only at the slots the replay changed since the last time.
    const std::vector<float>& p = replayer_->positions();
    boundary_tracker_.update(replayer_->indices(), replayer_->triangle_count(), boundary_lo_, boundary_hi_);
    boundary_lo_ = SIZE_MAX;
    boundary_hi_ = 0;
    std::vector<float> lines;
    lines.reserve(6 * boundary_tracker_.edges().size());
    for (uint64_t edge : boundary_tracker_.edges()) {
        uint32_t a = uint32_t(edge >> 32), b = uint32_t(edge);
        lines.insert(lines.end(), {p[3 * a], p[3 * a + 1], p[3 * a + 2], p[3 * b], p[3 * b + 1], p[3 * b + 2]});
    }
    boundary_count_ = GLsizei(lines.size() / 3);
    boundary_dirty_ = false;
    glBindBuffer(GL_ARRAY_BUFFER, boundary_buffer_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(lines.size() * 4), lines.data(), GL_DYNAMIC_DRAW);
}

double GpuMesh::update_deviation(const lod::Mesh& original, const lod::ClosestPointTree& tree) {
    if (deviation_level_ == replayer_->level()) return 0;
    auto start = std::chrono::steady_clock::now();
    lod::Mesh level;
    level.positions = replayer_->positions();
    level.indices.assign(replayer_->indices().begin(),
                         replayer_->indices().begin() + 3 * std::ptrdiff_t(replayer_->triangle_count()));
    std::vector<float> d = lod::vertex_deviation(original, tree, level);
    // in the frame the shader sees: the model normalised to a unit diagonal
    float worst = 0;
    for (float& x : d) {
        x /= diagonal_;
        worst = std::max(worst, x);
    }
    max_deviation_ = worst;
    glBindBuffer(GL_ARRAY_BUFFER, deviation_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(d.size() * 4), d.data());
    deviation_level_ = replayer_->level();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void GpuMesh::draw() const {
    glBindVertexArray(vao_);
    glDrawElements(GL_TRIANGLES, GLsizei(3 * replayer_->triangle_count()), GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

void GpuMesh::draw_boundary() const {
    if (boundary_dirty_) update_boundary();
    if (!boundary_count_) return;
    glBindVertexArray(boundary_vao_);
    glDrawArrays(GL_LINES, 0, boundary_count_);
    glBindVertexArray(0);
}

// ===========================================================================================
// Shader and draw calls
// ===========================================================================================

namespace {

GLuint compile(GLenum type, const char* source, const char* name) {
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &source, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string(name) + ": " + log);
    }
    return s;
}

} // namespace

namespace {

// The mesh program: shaders/mesh.vert and mesh.frag, the fragment shader with `defines` after its
// #version line (LODLAB_NORMAL_MAP: the baked normal map's sampling, which a software rasteriser
// would otherwise pay for in every fragment of every draw, even behind a uniform that turns it off).
GLuint link_mesh_program(const std::string& defines) {
    std::string frag = kMeshFrag;
    const size_t eol = frag.find('\n');
    frag.insert(eol == std::string::npos ? frag.size() : eol + 1, defines);
    GLuint vs = compile(GL_VERTEX_SHADER, kMeshVert, "shaders/mesh.vert");
    GLuint fs = compile(GL_FRAGMENT_SHADER, frag.c_str(), "shaders/mesh.frag");
    GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetProgramInfoLog(program, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader link: ") + log);
    }
    return program;
}

} // namespace

void Renderer::locate(GLuint program) {
    if (program == located_) return;
    located_ = program;
    u_model_ = glGetUniformLocation(program, "u_model");
    u_view_projection_ = glGetUniformLocation(program, "u_view_projection");
    u_offset_ = glGetUniformLocation(program, "u_offset");
    u_smooth_ = glGetUniformLocation(program, "u_smooth");
    u_colour_mode_ = glGetUniformLocation(program, "u_colour_mode");
    u_colour_ = glGetUniformLocation(program, "u_colour");
    u_eye_ = glGetUniformLocation(program, "u_eye");
    u_error_scale_ = glGetUniformLocation(program, "u_error_scale");
    u_textures_ = glGetUniformLocation(program, "u_textures");
    u_pass_ = glGetUniformLocation(program, "u_pass");
    u_skinned_ = glGetUniformLocation(program, "u_skinned");
    u_palette_ = glGetUniformLocation(program, "u_palette");
    u_morph_targets_ = glGetUniformLocation(program, "u_morph_targets");
    u_target_deltas_ = glGetUniformLocation(program, "u_target_deltas");
    u_target_weights_ = glGetUniformLocation(program, "u_target_weights");
    u_morph_ = glGetUniformLocation(program, "u_morph");
    u_fade_ = glGetUniformLocation(program, "u_fade");
    u_fade_side_ = glGetUniformLocation(program, "u_fade_side");
    u_normal_map_ = glGetUniformLocation(program, "u_normal_map");
    u_normal_maps_ = glGetUniformLocation(program, "u_normal_maps");
}

void Renderer::create() {
    program_ = link_mesh_program("");
    mapped_program_ = link_mesh_program("#define LODLAB_NORMAL_MAP 1\n");
    locate(program_);
    // a vertex without joints and weights (the boundary, a mesh not skinned) has weights 0
    glVertexAttrib4f(8, 0, 0, 0, 0);
    glVertexAttrib4f(9, 0, 0, 0, 0);
    glVertexAttribI4ui(14, 0, 0, 0, 0); // and no morph targets
    glVertexAttrib1f(15, -1.0f);        // nor a normal map layer
    check_gl("Renderer::create");
}

void Renderer::set_palette(const std::vector<float>& palette) {
    palette_entries_ = palette.size() / 16;
    if (palette.empty()) return;
    fill_texture_buffer(&palette_buffer_, &palette_texture_, palette, GL_RGBA32F, GL_STREAM_DRAW);
    check_gl("Renderer::set_palette");
}

void Renderer::set_target_weights(const std::vector<float>& weights) {
    target_weights_ = weights.size();
    if (weights.empty()) return;
    fill_texture_buffer(&target_weights_buffer_, &target_weights_texture_, weights, GL_R32F, GL_STREAM_DRAW);
    check_gl("Renderer::set_target_weights");
}

void Renderer::set_pose(const lod::SceneAnimation& animation, size_t clip, double time) {
    set_palette(animation.pose(clip, time));
    set_target_weights(animation.morph_weights(clip, time));
}

void Renderer::clear_pose() {
    set_palette({});
    set_target_weights({});
}

Renderer::~Renderer() {
    if (program_) glDeleteProgram(program_);
    if (mapped_program_) glDeleteProgram(mapped_program_);
    if (palette_texture_) glDeleteTextures(1, &palette_texture_);
    if (palette_buffer_) glDeleteBuffers(1, &palette_buffer_);
    if (target_weights_texture_) glDeleteTextures(1, &target_weights_texture_);
    if (target_weights_buffer_) glDeleteBuffers(1, &target_weights_buffer_);
}

void Renderer::begin_frame(int x, int y, int width, int height, glm::vec3 clear, bool clear_all) {
    glViewport(x, y, width, height);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, width, height);
    glClearColor(clear.r, clear.g, clear.b, 1.0f);
    if (clear_all) glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
}

bool Renderer::posed(const GpuMesh& mesh) const {
    return (mesh.skinned() && palette_entries_ > 0) || (mesh.has_targets() && target_weights_ == mesh.target_slots());
}

// The baked normal map: not for a posed skin or morph targets, whose normals the map's rest pose
// does not follow.
bool Renderer::mapped(const GpuMesh& mesh, const DrawStyle& style) const {
    return style.normal_map && mesh.has_normal_map() && !posed(mesh);
}

void Renderer::use(const GpuMesh& mesh, const Camera& camera, float aspect, glm::vec3 offset, bool with_map) {
    const GLuint program = with_map ? mapped_program_ : program_;
    locate(program);
    glUseProgram(program);
    glm::mat4 vp = camera.projection(aspect) * camera.view();
    glm::mat4 model = camera.upright() * mesh.model();
    glUniformMatrix4fv(u_model_, 1, GL_FALSE, glm::value_ptr(model));
    glUniformMatrix4fv(u_view_projection_, 1, GL_FALSE, glm::value_ptr(vp));
    glUniform3fv(u_offset_, 1, glm::value_ptr(offset));
    glm::vec3 eye = camera.eye();
    glUniform3fv(u_eye_, 1, glm::value_ptr(eye));
    const bool skinned = mesh.skinned() && palette_entries_ > 0;
    glUniform1i(u_skinned_, skinned ? 1 : 0);
    // a crossfade draws each end whole, by its own pass (draw)
    glUniform1f(u_morph_, mesh.crossfading() ? (mesh.morph_weight() < 0.5f ? 0.0f : 1.0f) : mesh.morph_weight());
    glUniform1f(u_fade_, -1.0f);
    glUniform1i(u_palette_, 1);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_BUFFER, skinned ? palette_texture_ : 0);
    // morph targets: the mesh's deltas, weighed by this frame's weights (a mesh bound to other
    // weights than those set is drawn unmorphed)
    const bool targeted = mesh.has_targets() && target_weights_ == mesh.target_slots();
    glUniform1i(u_morph_targets_, targeted ? 1 : 0);
    glUniform1i(u_target_deltas_, 2);
    glUniform1i(u_target_weights_, 3);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_BUFFER, targeted ? mesh.target_deltas_texture() : 0);
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_BUFFER, targeted ? target_weights_texture_ : 0);
    glActiveTexture(GL_TEXTURE0);
}

void Renderer::draw(const GpuMesh& mesh, const Camera& camera, float aspect, const DrawStyle& style, glm::vec3 offset) {
    use(mesh, camera, aspect, offset, mapped(mesh, style));
    glUniform1i(u_smooth_, style.smooth ? 1 : 0);
    glUniform1i(u_colour_mode_, style.error_map ? 3 : style.show_classes ? 1 : 0);
    glUniform1f(u_error_scale_, std::max(style.error_scale, 1e-9f));
    glUniform3fv(u_colour_, 1, glm::value_ptr(style.colour));
    glUniform1i(u_textures_, 0);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    if (mesh.crossfading()) {
        // a dithered crossfade (as engines fade LODs): the finer end keeps the pixels whose
        // dither threshold is under its share, the coarser end (the finer level on its
        // ancestors) the others, so that every pixel shows exactly one
        const float finer_share = 1.0f - mesh.morph_weight();
        for (int side = 0; side < 2; ++side) {
            glUniform1f(u_morph_, side == 0 ? 0.0f : 1.0f);
            glUniform1f(u_fade_, finer_share);
            glUniform1i(u_fade_side_, side);
            draw_surface(mesh, style);
        }
        glUniform1f(u_fade_, -1.0f);
        glUniform1f(u_morph_, finer_share > 0.5f ? 0.0f : 1.0f);
    } else {
        draw_surface(mesh, style);
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (style.wireframe) {
        glUniform1i(u_colour_mode_, 2);
        glm::vec3 line(0.08f, 0.09f, 0.1f);
        glUniform3fv(u_colour_, 1, glm::value_ptr(line));
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        mesh.draw();
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
    if (style.show_classes) {
        glUniform1i(u_colour_mode_, 2);
        glm::vec3 orange(1.0f, 0.45f, 0.0f);
        glUniform3fv(u_colour_, 1, glm::value_ptr(orange));
        mesh.draw_boundary();
    }
}

void Renderer::draw_surface(const GpuMesh& mesh, const DrawStyle& style) {
    glUniform1i(u_smooth_, style.smooth ? 1 : 0);
    glUniform1i(u_colour_mode_, style.error_map ? 3 : style.show_classes ? 1 : 0);
    // the file's look, unless a diagnostic colouring (classes, error map) is asked for
    bool appearance = mesh.has_appearance() && style.shading != Shading::Plain && !style.error_map &&
                      !style.show_classes && (style.shading != Shading::Normals || mesh.has_file_normals()) &&
                      (style.shading != Shading::UvChecker || mesh.has_uv());
    if (appearance) {
        glUniform1i(u_colour_mode_, style.shading == Shading::Normals     ? 5
                                    : style.shading == Shading::UvChecker ? 6
                                                                          : 4);
        // the file's normals when it has them (flat otherwise), or the baked map's
        const bool with_map = mapped(mesh, style);
        glUniform1i(u_smooth_, mesh.has_file_normals() || with_map ? 1 : 0);
        glUniform1i(u_normal_map_, with_map ? 1 : 0);
        glUniform1i(u_normal_maps_, 4);
        glUniform1i(u_pass_, 0);
        mesh.draw_appearance(with_map);
        if (mesh.has_blend() && style.shading == Shading::Appearance) {
            // glTF alphaMode BLEND: after the opaque fragments, blended over them, in the
            // level's triangle order (not sorted by depth), writing depth as three.js does by
            // default: a layer behind one already drawn is hidden, and a BLEND material whose
            // alpha is 1 looks as it would opaque
            glUniform1i(u_pass_, 1);
            glEnable(GL_BLEND);
            glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            mesh.draw_appearance(with_map);
            glDisable(GL_BLEND);
            glUniform1i(u_pass_, 0);
        }
        glUniform1i(u_normal_map_, 0);
    } else {
        mesh.draw();
    }
}

const char* shading_name(Shading s) {
    switch (s) {
    case Shading::Appearance:
        return "appearance";
    case Shading::Plain:
        return "plain";
    case Shading::Normals:
        return "normals";
    case Shading::UvChecker:
        return "uv";
    }
    return "?";
}

bool parse_shading(const std::string& name, Shading* out) {
    for (Shading s : {Shading::Appearance, Shading::Plain, Shading::Normals, Shading::UvChecker})
        if (name == shading_name(s)) {
            *out = s;
            return true;
        }
    return false;
}

void Renderer::draw_edges(const GpuMesh& mesh, const Camera& camera, float aspect, glm::vec3 colour) {
    use(mesh, camera, aspect, glm::vec3(0.0f));
    glUniform1i(u_colour_mode_, 2);
    glUniform3fv(u_colour_, 1, glm::value_ptr(colour));
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    mesh.draw();
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

// ===========================================================================================
// Offscreen target
// ===========================================================================================

OffscreenTarget::~OffscreenTarget() {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (colour_) glDeleteRenderbuffers(1, &colour_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
}

void OffscreenTarget::create(int width, int height) {
    width_ = width;
    height_ = height;
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glGenRenderbuffers(1, &colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("offscreen framebuffer incomplete");
    check_gl("OffscreenTarget::create");
}

void OffscreenTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

std::vector<unsigned char> OffscreenTarget::read_rgb() const {
    bind();
    std::vector<unsigned char> rgba(size_t(width_) * height_ * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    std::vector<unsigned char> rgb(size_t(width_) * height_ * 3);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            for (int c = 0; c < 3; ++c)
                rgb[(size_t(y) * width_ + x) * 3 + c] = rgba[(size_t(height_ - 1 - y) * width_ + x) * 4 + c];
    check_gl("glReadPixels");
    return rgb;
}

std::vector<unsigned char> read_covered(int width, int height) {
    std::vector<float> depth(size_t(width) * size_t(height));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    std::vector<unsigned char> covered(depth.size());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            covered[size_t(y) * size_t(width) + size_t(x)] =
                depth[size_t(height - 1 - y) * size_t(width) + size_t(x)] < 1.0f;
    check_gl("glReadPixels (depth)");
    return covered;
}

std::vector<unsigned char> OffscreenTarget::read_coverage() const {
    bind();
    return read_covered(width_, height_);
}

void check_gl(const char* where) {
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "OpenGL error 0x%04x in %s", e, where);
        throw std::runtime_error(buf);
    }
}

} // namespace lodview
