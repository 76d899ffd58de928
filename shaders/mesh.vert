#version 330 core
// lodlab mesh shader: positions in model space, per-vertex normal (smooth shading), class and
// deviation from the original (the error map), and, over the wedges, the file's appearance.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_class;
layout(location = 3) in float a_deviation; // distance to the original / bounding-box diagonal
layout(location = 4) in vec2 a_uv;         // the appearance (wedges): texture coordinates,
layout(location = 5) in vec4 a_colour;     // vertex colour times the material's,
layout(location = 6) in float a_layer;     // the material's texture layer (-1: none)
layout(location = 7) in float a_cutoff;    // its alpha cutoff (glTF alphaMode MASK; -1: none)

uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform vec3 u_offset; // per-instance translation (field scene)

out vec3 v_world;
out vec3 v_normal;
out float v_class;
out float v_deviation;
out vec2 v_uv;
out vec4 v_colour;
flat out float v_layer;
flat out float v_cutoff;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0) + vec4(u_offset, 0.0);
    v_world = world.xyz;
    v_normal = mat3(u_model) * a_normal;
    v_class = a_class;
    v_deviation = a_deviation;
    v_uv = a_uv;
    v_colour = a_colour;
    v_layer = a_layer;
    v_cutoff = a_cutoff;
    gl_Position = u_view_projection * world;
}
