#version 460
#extension GL_GOOGLE_include_directive : require
// The stepped-shading pass: SPEC section 3, the paper's formula 15, per G-buffer pixel.
// src/reference.rs is the CPU reference of the same arithmetic.
#include "shared.h"

layout(local_size_x = SHADING_GROUP_SIZE, local_size_y = SHADING_GROUP_SIZE) in;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, rgba16f) uniform readonly image2D gbuffer_normal;
layout(set = 0, binding = 2, rg32f) uniform readonly image2D gbuffer_surface;
layout(set = 0, binding = 3, rgba8) uniform readonly image2D gbuffer_albedo;
// rgb: L_o, linear; a: the step level index, or -1 for background.
layout(set = 0, binding = 4, rgba16f) uniform writeonly image2D shaded;

#include "common.glsl"

// The step input, and how many point-light slots are summed (a frame pays only for the point
// lights it has).
layout(constant_id = 0) const uint VARIANT = STEP_INPUT_LIT;
const uint STEP_INPUT = VARIANT & 1u;
const uint POINT_LIGHTS = VARIANT >> SHADE_POINT_SHIFT;

const float PI = 3.14159265358979;

// The unit direction from `position` towards point light j; 0 where the light sits on it (an
// unused slot has zero intensity, so it adds nothing either way).
vec3 point_direction(uint j, vec3 position) {
    vec3 to = frame.point_position[j].xyz - position;
    float length2 = dot(to, to);
    return length2 > 0.0 ? to * inversesqrt(length2) : vec3(0.0);
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(pixel, ivec2(frame.extent)))) {
        return;
    }
    vec2 surface = imageLoad(gbuffer_surface, pixel).xy;
    vec4 normal_kv = imageLoad(gbuffer_normal, pixel);
    float normal_length = length(normal_kv.xyz);
    vec3 n = normal_length > 0.0 ? normal_kv.xyz / normal_length : vec3(0.0);
    float k_v = normal_kv.w;
    float k_a = surface.y;
    vec3 c_d = srgb_to_linear(imageLoad(gbuffer_albedo, pixel).rgb);

    // Where point lights are seen from: the surface point, view space.
    vec3 position = view_ray(pixel) * surface.x;
    float l_s = frame.ambient.a;
    vec3 c_l = frame.ambient.rgb;

    // All MAX_DIRECTIONAL_LIGHTS slots are summed (unused ones have zero intensity): a constant
    // trip count unrolls, which matters on SIMD CPU drivers where loops cost per lane.
    uint index;
    vec3 radiance;
    if (STEP_INPUT == STEP_INPUT_REFLECTANCE) {
        // Formula 15 literally: k_s = k_s(k_a), the lighting stays continuous.
        index = step_index(k_a);
        float k_s = step_level(index);
        vec3 light = l_s * c_l;
        for (uint j = 0u; j < MAX_DIRECTIONAL_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, frame.light_dir[j].xyz));
            light += (frame.light_color[j].a * frame.light_color[j].rgb) * (cosine * k_v / PI);
        }
        for (uint j = 0u; j < POINT_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, point_direction(j, position)));
            light += (frame.point_color[j].a * frame.point_color[j].rgb) * (cosine * k_v / PI);
        }
        radiance = k_s * c_d * light;
    } else {
        // Lit: the scalar exposure E is stepped; colour comes from the mean light colour.
        float exposure = l_s;
        for (uint j = 0u; j < MAX_DIRECTIONAL_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, frame.light_dir[j].xyz));
            exposure += (frame.light_color[j].a / PI) * cosine * k_v;
        }
        for (uint j = 0u; j < POINT_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, point_direction(j, position)));
            exposure += (frame.point_color[j].a / PI) * cosine * k_v;
        }
        exposure = clamp(k_a * exposure, 0.0, 1.0);
        index = step_index(exposure);
        radiance = step_level(index) * c_d * frame.mean_light.rgb;
    }
    bool background = surface.x <= 0.0;
    imageStore(shaded, pixel, background ? vec4(0.0, 0.0, 0.0, -1.0) : vec4(radiance, float(index)));
}
