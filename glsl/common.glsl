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

float threshold_at(uint i) {
    return frame.thresholds[i / 4u][i % 4u];
}

float level_at(uint i) {
    return frame.levels[i / 4u][i % 4u];
}

// The step function k_s: the index of the level x falls in, i.e. the number of thresholds
// strictly below x (x <= threshold stays in the lower level). NaN counts as below everything.
uint step_index(float x) {
    uint index = 0u;
    for (uint i = 0u; i + 1u < frame.level_count; ++i) {
        index += uint(x > threshold_at(i));
    }
    return index;
}

#endif
