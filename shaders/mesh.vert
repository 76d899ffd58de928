#version 330 core
// lodlab mesh shader: positions in model space, per-vertex normal (smooth shading), class and
// deviation from the original (the error map), and, over the wedges, the file's appearance;
// skinned (u_skinned 1) by four palette matrices and weights per vertex (lod::SceneAnimation:
// the rest position to the pose; a vertex whose weights are all 0 stays where it is), after its
// glTF morph targets (u_morph_targets 1) move it.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_class;
layout(location = 3) in float a_deviation; // distance to the original / bounding-box diagonal
layout(location = 4) in vec2 a_uv;         // the appearance (wedges): texture coordinates,
layout(location = 5) in vec4 a_colour;     // vertex colour times the material's,
layout(location = 6) in float a_layer;     // the material's texture layer (-1: none)
layout(location = 7) in float a_cutoff;    // its alpha cutoff (glTF alphaMode MASK; -1: none)
layout(location = 8) in vec4 a_joints;     // palette entries
layout(location = 9) in vec4 a_weights;    // and their weights
// a geomorph (Hoppe 1996, section 4.2): the vertex's ancestor at the coarser level, which
// u_morph weighs (0: the vertex as it is)
layout(location = 10) in vec3 a_morph_position;
layout(location = 11) in vec3 a_morph_normal;
layout(location = 12) in vec2 a_morph_uv;
layout(location = 13) in vec4 a_morph_colour;
uniform float u_morph;

uniform int u_skinned;
uniform samplerBuffer u_palette; // 4 texels (columns) a matrix
// glTF morph targets (glTF 2.0 section 3.7.2.2): the vertex's deltas are a_targets.y texels pairs
// from pair a_targets.x, each the position's delta with its weight slot in w, then the normal's
layout(location = 14) in uvec2 a_targets;
// the wedge's layer in the baked normal map (lod::bake_normal_map; -1: none)
layout(location = 15) in float a_normal_layer;
uniform int u_morph_targets;
uniform samplerBuffer u_target_deltas;
uniform samplerBuffer u_target_weights; // one weight a slot

uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform vec3 u_offset; // per-instance translation (field scene)

out vec3 v_world;
out vec3 v_normal;
out float v_class;
out float v_deviation;
out vec2 v_uv;
out vec4 v_colour;
// the material's: texture layer, alpha cutoff and normal map layer (one varying, not three)
flat out vec3 v_material;

mat4 palette(float entry) {
    int at = 4 * int(entry);
    return mat4(texelFetch(u_palette, at), texelFetch(u_palette, at + 1), texelFetch(u_palette, at + 2),
                texelFetch(u_palette, at + 3));
}

void main() {
    vec3 position = a_position;
    vec3 normal = a_normal;
    vec2 uv = a_uv;
    vec4 colour = a_colour;
    if (u_morph > 0.0) {
        position = mix(position, a_morph_position, u_morph);
        normal = mix(normal, a_morph_normal, u_morph);
        uv = mix(uv, a_morph_uv, u_morph);
        colour = mix(colour, a_morph_colour, u_morph);
    }
    if (u_morph_targets == 1) {
        for (uint k = 0u; k < a_targets.y; ++k) {
            int at = 2 * int(a_targets.x + k);
            vec4 d = texelFetch(u_target_deltas, at);
            float w = texelFetch(u_target_weights, int(d.w)).r;
            position += w * d.xyz;
            normal += w * texelFetch(u_target_deltas, at + 1).xyz;
        }
    }
    if (u_skinned == 1 && dot(a_weights, vec4(1.0)) > 0.0) {
        mat4 skin = a_weights.x * palette(a_joints.x) + a_weights.y * palette(a_joints.y) +
                    a_weights.z * palette(a_joints.z) + a_weights.w * palette(a_joints.w);
        position = (skin * vec4(position, 1.0)).xyz;
        normal = transpose(inverse(mat3(skin))) * normal;
    }
    vec4 world = u_model * vec4(position, 1.0) + vec4(u_offset, 0.0);
    v_world = world.xyz;
    v_normal = mat3(u_model) * normal;
    v_class = a_class;
    v_deviation = a_deviation;
    v_uv = uv;
    v_colour = colour;
    v_material = vec3(a_layer, a_cutoff, a_normal_layer);
    gl_Position = u_view_projection * world;
}
