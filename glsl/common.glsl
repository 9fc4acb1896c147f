// Helpers shared by several shaders.

#ifndef GONGBI_COMMON_GLSL
#define GONGBI_COMMON_GLSL

// Rec. 709 luminance weights, for k_a textures.
const vec3 LUMA = vec3(0.2126, 0.7152, 0.0722);

vec3 srgb_to_linear(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec3 linear_to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

// The view-space direction of the ray through the centre of `pixel`, scaled to z = -1: for a
// perspective camera the ray from the eye (a surface point at linear depth d is d times it),
// for an orthographic one (0, 0, -1). src/check/reference.rs (Lens::ray) is the CPU twin.
vec3 view_ray(ivec2 pixel) {
    vec2 ndc = (vec2(pixel) + 0.5) / frame.extent * 2.0 - 1.0;
    vec2 across = vec2(ndc.x * frame.tan_half_fov.x, -ndc.y * frame.tan_half_fov.y);
    return frame.orthographic > 0.5 ? vec3(0.0, 0.0, -1.0) : vec3(across, -1.0);
}

// The view-space point at linear depth `depth` on the ray through the centre of `pixel`: the
// ray times the depth in perspective; in parallel, the pixel's place on the eye's plane (the
// half extents in tan_half_fov) moved `depth` along -z. src/check/reference.rs (Lens::position).
vec3 view_position(ivec2 pixel, float depth) {
    vec2 ndc = (vec2(pixel) + 0.5) / frame.extent * 2.0 - 1.0;
    vec2 across = vec2(ndc.x * frame.tan_half_fov.x, -ndc.y * frame.tan_half_fov.y);
    return vec3(frame.orthographic > 0.5 ? across : across * depth, -depth);
}

// Octahedral normal encoding (Meyer et al. 2010): a unit vector to a point of [-1, 1]^2, and
// back. The decode uses only +, -, *, / and sqrt, as src/gbuffer_codec.rs does, so both give
// the same bits.
vec2 oct_encode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 folded = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    return n.z >= 0.0 ? n.xy : folded;
}

vec3 oct_decode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return n / sqrt(dot(n, n));
}

// A value of [-1, 1] in `bits` bits, and back (the centre of each step).
uint quantize_snorm(float v, int bits) {
    float top = float((1 << bits) - 1);
    return uint(clamp(v * 0.5 + 0.5, 0.0, 1.0) * top + 0.5);
}

float dequantize_snorm(uint q, int bits) {
    return float(q) / float((1 << bits) - 1) * 2.0 - 1.0;
}

// The shading texel: the normal and k_v.
uint pack_shading(vec3 normal, float k_v) {
    vec2 e = oct_encode(normal);
    uint kv = uint(clamp(k_v, 0.0, 1.0) * 255.0 + 0.5);
    return quantize_snorm(e.x, GBUFFER_NORMAL_BITS)
        | (quantize_snorm(e.y, GBUFFER_NORMAL_BITS) << GBUFFER_NORMAL_BITS)
        | (kv << GBUFFER_KV_SHIFT);
}

vec3 shading_normal(uint texel) {
    uint mask = (1u << GBUFFER_NORMAL_BITS) - 1u;
    return oct_decode(vec2(dequantize_snorm(texel & mask, GBUFFER_NORMAL_BITS),
        dequantize_snorm((texel >> GBUFFER_NORMAL_BITS) & mask, GBUFFER_NORMAL_BITS)));
}

float curvature_weight(uint texel) {
    return float(texel >> GBUFFER_KV_SHIFT) / 255.0;
}

// The lines texel: the facet normal, the material id and whether the mesh's own normal faces
// away from the eye.
uint pack_lines(vec3 facet, uint material, bool faces_away) {
    vec2 e = oct_encode(facet);
    return quantize_snorm(e.x, GBUFFER_FACET_BITS)
        | (quantize_snorm(e.y, GBUFFER_FACET_BITS) << GBUFFER_FACET_BITS)
        | ((material & GBUFFER_MATERIAL_MASK) << GBUFFER_MATERIAL_SHIFT)
        | (faces_away ? GBUFFER_FACING_AWAY : 0u);
}

vec3 facet_normal(uint texel) {
    uint mask = (1u << GBUFFER_FACET_BITS) - 1u;
    return oct_decode(vec2(dequantize_snorm(texel & mask, GBUFFER_FACET_BITS),
        dequantize_snorm((texel >> GBUFFER_FACET_BITS) & mask, GBUFFER_FACET_BITS)));
}

uint material_id(uint texel) {
    return (texel >> GBUFFER_MATERIAL_SHIFT) & GBUFFER_MATERIAL_MASK;
}

bool faces_away(uint texel) {
    return (texel & GBUFFER_FACING_AWAY) != 0u;
}

// The paint texel: c_d stored as its square root (a gamma of 2: cheap both ways, finer where
// the eye needs it), and the ambient texture's factor t in alpha (exact for 8-bit texels).
vec4 pack_paint(vec3 diffuse, float ambient_texture) {
    return vec4(sqrt(clamp(diffuse, 0.0, 1.0)), ambient_texture);
}

vec3 paint_diffuse(vec4 texel) {
    return texel.rgb * texel.rgb;
}

// The shaded texel (SHADED_* in shared.h): L_o with a gamma of 2 over [0, SHADED_RANGE], 9 bits
// a channel (within 0.7/255 of the exact colour once sRGB-encoded, at every level), and the
// step level; 0 is background.
uint pack_shaded(vec3 radiance, uint level) {
    const float top = float((1 << SHADED_CHANNEL_BITS) - 1);
    uvec3 q = uvec3(sqrt(clamp(radiance / SHADED_RANGE, 0.0, 1.0)) * top + 0.5);
    return q.r | (q.g << SHADED_CHANNEL_BITS) | (q.b << (2 * SHADED_CHANNEL_BITS))
        | ((level + 1u) << SHADED_LEVEL_SHIFT);
}

vec3 shaded_radiance(uint texel) {
    const uint mask = (1u << SHADED_CHANNEL_BITS) - 1u;
    const float top = float(mask);
    vec3 q = vec3(texel & mask, (texel >> SHADED_CHANNEL_BITS) & mask,
                  (texel >> (2 * SHADED_CHANNEL_BITS)) & mask) / top;
    return q * q * SHADED_RANGE;
}

// The step level, -1 for background.
int shaded_level(uint texel) {
    return int(texel >> SHADED_LEVEL_SHIFT) - 1;
}

#endif
