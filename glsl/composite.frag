#version 460
#extension GL_GOOGLE_include_directive : require
// The composite: the shaded colour over the paper ground into the caller's target, or one of
// the debug views. Debug views write data, not colour: the byte in the output equals
// round(value * 255) whether the target is sRGB or UNORM.
#include "shared.h"

layout(constant_id = 0) const bool TARGET_IS_SRGB = true;
// The view is a specialization constant, not a uniform: CPU drivers execute every arm of a
// switch under a mask, so a uniform switch costs all views at once.
layout(constant_id = 1) const uint VIEW = VIEW_FINAL;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, rgba16f) uniform readonly image2D gbuffer_normal;
layout(set = 0, binding = 2, rgba16f) uniform readonly image2D gbuffer_facet;
layout(set = 0, binding = 3, rg32f) uniform readonly image2D gbuffer_surface;
layout(set = 0, binding = 4, rgba16f) uniform readonly image2D shaded;

#include "common.glsl"

layout(location = 0) out vec4 out_color;

const uint STEP_COLORS[16] = uint[](STEP_COLOR_0, STEP_COLOR_1, STEP_COLOR_2, STEP_COLOR_3,
    STEP_COLOR_4, STEP_COLOR_5, STEP_COLOR_6, STEP_COLOR_7, STEP_COLOR_8, STEP_COLOR_9,
    STEP_COLOR_10, STEP_COLOR_11, STEP_COLOR_12, STEP_COLOR_13, STEP_COLOR_14, STEP_COLOR_15);

// Colour in linear RGB: what the output should show, encoded as the target needs.
vec4 color_output(vec3 linear) {
    return vec4(TARGET_IS_SRGB ? linear : linear_to_srgb(linear), 1.0);
}

// Data in [0, 1] that must reach the output bytes unchanged.
vec4 data_output(vec3 value) {
    return vec4(TARGET_IS_SRGB ? srgb_to_linear(value) : clamp(value, 0.0, 1.0), 1.0);
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec2 surface = imageLoad(gbuffer_surface, pixel).xy;
    bool geometry = surface.x > 0.0;
    if (!geometry) {
        out_color = color_output(frame.paper.rgb);
        return;
    }
    switch (VIEW) {
    case VIEW_NORMAL:
        out_color = data_output(imageLoad(gbuffer_normal, pixel).xyz * 0.5 + 0.5);
        break;
    case VIEW_FACET_NORMAL:
        out_color = data_output(imageLoad(gbuffer_facet, pixel).xyz * 0.5 + 0.5);
        break;
    case VIEW_DEPTH: {
        float t = (surface.x - frame.depth_range.x) / (frame.depth_range.y - frame.depth_range.x);
        out_color = data_output(vec3(t));
        break;
    }
    case VIEW_AMBIENT:
        out_color = data_output(vec3(surface.y));
        break;
    case VIEW_CURVATURE:
        out_color = data_output(vec3(imageLoad(gbuffer_normal, pixel).w));
        break;
    case VIEW_STEPS: {
        uint index = uint(max(imageLoad(shaded, pixel).a, 0.0));
        uint rgb = STEP_COLORS[min(index, 15u)];
        vec3 srgb = vec3((rgb >> 16) & 0xFFu, (rgb >> 8) & 0xFFu, rgb & 0xFFu) / 255.0;
        out_color = data_output(srgb);
        break;
    }
    default:
        out_color = color_output(imageLoad(shaded, pixel).rgb);
        break;
    }
}
