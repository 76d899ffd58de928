#version 330 core
// lodlab mesh shader: positions in model space, per-vertex normal (smooth shading), class and
// deviation from the original (the error map).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_class;
layout(location = 3) in float a_deviation; // distance to the original / bounding-box diagonal

uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform vec3 u_offset; // per-instance translation (field scene)

out vec3 v_world;
out vec3 v_normal;
out float v_class;
out float v_deviation;

void main() {
    vec4 world = u_model * vec4(a_position, 1.0) + vec4(u_offset, 0.0);
    v_world = world.xyz;
    v_normal = mat3(u_model) * a_normal;
    v_class = a_class;
    v_deviation = a_deviation;
    gl_Position = u_view_projection * world;
}
