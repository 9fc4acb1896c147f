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

// The view-space ray through the centre of `pixel`, scaled to depth 1 (z = -1): a surface
// point at linear depth d is d times it. src/reference.rs (view_ray) is the CPU twin.
vec3 view_ray(ivec2 pixel) {
    vec2 ndc = (vec2(pixel) + 0.5) / frame.extent * 2.0 - 1.0;
    return vec3(ndc.x * frame.tan_half_fov.x, -ndc.y * frame.tan_half_fov.y, -1.0);
}

#endif
