#version 460
#extension GL_GOOGLE_include_directive : require
// The stepped-shading pass: SPEC section 3, the paper's formula 15, per G-buffer pixel, as a
// full-screen fragment pass (fragments have screen-space derivatives: the band edges are
// anti-aliased from the step input's) into an image the readbacks read; a frame's composite
// computes the same where it paints (glsl/stepped_shading.glsl).
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D gbuffer_shading;
layout(set = 0, binding = 2, r32f) uniform readonly image2D gbuffer_view_depth;
layout(set = 0, binding = 3, rgba8) uniform readonly image2D gbuffer_paint;
layout(set = 0, binding = 4, r32ui) uniform readonly uimage2D gbuffer_lines;
#define MATERIAL_TABLE_BINDING 5
#include "material_table.glsl"

// L_o and the step level index (the hard band, for the steps view), packed (pack_shaded of
// common.glsl: a 32-bit texel costs a CPU driver half the store of a 64-bit one).
layout(location = 0) out uint out_shaded;

// The stencil test runs before the shader: a CPU driver skips the shader for a block of pixels
// that all fail it (the background).
layout(early_fragment_tests) in;

#include "common.glsl"

// What a frame pays for is what it has (glsl/stepped_shading.glsl).
layout(constant_id = 0) const uint STEP_INPUT = STEP_INPUT_LIT;
layout(constant_id = 1) const uint POINT_LIGHTS = 0u;
layout(constant_id = 2) const bool PER_MATERIAL = false;
layout(constant_id = 3) const uint DIRECTIONAL_LIGHTS = MAX_DIRECTIONAL_LIGHTS;
layout(constant_id = 4) const uint STEP_LEVELS = MAX_STEP_LEVELS;

#include "stepped_shading.glsl"

void main() {
    out_shaded = stepped_shading(ivec2(gl_FragCoord.xy));
}
