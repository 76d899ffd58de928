#version 330 core
// Flat shading takes the face normal from screen-space derivatives (no per-face data needed);
// smooth shading uses the interpolated vertex normal. Colour modes: 0 material, 1 vertex class
// (Centre grey, Boundary orange, Locked red), 2 a flat colour (wireframe overlay), 3 the error
// map: the deviation from the original through a blue-green-yellow-red ramp, red at
// u_error_scale and beyond; over the wedges (docs/attributes.md): 4 the file's appearance
// (base-colour texture times vertex and material colour), 5 its normals as colours, 6 a checker
// over its texture coordinates; in 4, a MASK material's fragments under its alpha cutoff are not
// drawn, and a BLEND material's (v_cutoff -2) are drawn only in the blended pass (u_pass 1), with
// their alpha, while the others are drawn only in the first. Textures are sRGB; the output is
// gamma-encoded by hand. Compiled with LODLAB_NORMAL_MAP and u_normal_map 1, smooth shading takes its normal from the baked
// object-space map (lod::bake_normal_map: the full-resolution surface's normal at the texture
// coordinate; Cohen, Olano & Manocha 1998), premultiplied by its coverage, where the texel is on
// a chart.
in vec3 v_world;
in vec3 v_normal;
in float v_class;
in float v_deviation;
in vec2 v_uv;
in vec4 v_colour;
flat in vec3 v_material; // texture layer, alpha cutoff, normal map layer

uniform int u_smooth;
uniform int u_colour_mode;
uniform vec3 u_colour;
uniform vec3 u_eye;
uniform float u_error_scale;
uniform sampler2DArray u_textures;
uniform int u_pass;
// a dithered crossfade between two levels: the share of the pixels the finer one keeps (< 0:
// none), and which end this pass draws (0 the finer, 1 the coarser)
uniform float u_fade;
uniform int u_fade_side;
uniform int u_normal_map;
uniform sampler2DArray u_normal_maps;
uniform mat4 u_model;

out vec4 frag_colour;

// A 4 x 4 ordered-dither threshold (Bayer) in (0, 1) for the pixel.
float dither_threshold() {
    const float bayer[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0, 9.0, 15.0, 7.0,
                                      13.0, 5.0);
    ivec2 p = ivec2(gl_FragCoord.xy) & 3;
    return (bayer[4 * p.y + p.x] + 0.5) / 16.0;
}

void main() {
    float v_layer = v_material.x, v_cutoff = v_material.y, v_normal_layer = v_material.z;
    if (u_fade >= 0.0 && (dither_threshold() < u_fade) != (u_fade_side == 0)) discard;
    if (u_colour_mode == 2) {
        frag_colour = vec4(u_colour, 1.0);
        return;
    }
    vec3 shading_normal = v_normal;
#ifdef LODLAB_NORMAL_MAP // the renderer's second program (a fragment that never samples the map pays nothing)
    if (u_normal_map == 1 && v_normal_layer >= 0.0) {
        vec4 t = texture(u_normal_maps, vec3(v_uv, v_normal_layer));
        if (t.a > 0.98) shading_normal = mat3(u_model) * (t.rgb / t.a * 2.0 - 1.0);
    }
#endif
    vec3 n = u_smooth == 1 ? normalize(shading_normal) : normalize(cross(dFdx(v_world), dFdy(v_world)));
    vec3 to_eye = normalize(u_eye - v_world);
    if (dot(n, to_eye) < 0.0) n = -n; // two-sided lighting
    vec3 key = normalize(vec3(0.4, 0.8, 0.6));
    float diffuse = max(dot(n, key), 0.0);
    float rim = max(dot(n, to_eye), 0.0);
    if (u_colour_mode == 5) {
        frag_colour = vec4(normalize(shading_normal) * 0.5 + 0.5, 1.0);
        return;
    }
    vec3 base = u_colour;
    float alpha = 1.0;
    if (u_colour_mode == 4) {
        vec4 c = v_colour;
        if (v_layer >= 0.0) c *= texture(u_textures, vec3(v_uv, v_layer));
        bool blend = v_cutoff < -1.5; // glTF alphaMode BLEND
        if (blend != (u_pass == 1)) discard;
        if (v_cutoff >= 0.0 && c.a < v_cutoff) discard; // glTF alphaMode MASK
        base = c.rgb;
        if (blend) alpha = c.a;
    }
    if (u_colour_mode == 6) {
        vec2 cell = floor(v_uv * 16.0);
        base = mod(cell.x + cell.y, 2.0) < 1.0 ? vec3(0.95) : vec3(0.2, 0.35, 0.8);
    }
    if (u_colour_mode == 1) {
        base = v_class < 0.5 ? vec3(0.75) : (v_class < 1.5 ? vec3(1.0, 0.55, 0.1) : vec3(0.9, 0.1, 0.1));
    }
    if (u_colour_mode == 3) {
        float t = clamp(v_deviation / u_error_scale, 0.0, 1.0);
        base = t < 0.333 ? mix(vec3(0.1, 0.25, 0.9), vec3(0.1, 0.8, 0.3), t * 3.0)
             : t < 0.667 ? mix(vec3(0.1, 0.8, 0.3), vec3(0.95, 0.85, 0.1), t * 3.0 - 1.0)
                         : mix(vec3(0.95, 0.85, 0.1), vec3(0.9, 0.1, 0.1), t * 3.0 - 2.0);
    }
    vec3 c = base * (0.18 + 0.62 * diffuse + 0.25 * rim);
    frag_colour = vec4(pow(c, vec3(1.0 / 2.2)), alpha);
}
