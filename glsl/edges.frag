#version 460
#extension GL_GOOGLE_include_directive : require
// The edge-detection pass's flags: SPEC section 4, per pixel of the model (the stencil test),
// the line types it carries with its 4-neighbours (glsl/edge_flags.glsl) and its material, as
// a full-screen fragment pass: a CPU driver stores a fragment's colour through the rasteriser's
// tile, a compute kernel's image store one lane at a time. The other pixels keep the clear's
// zero.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D gbuffer_lines;
layout(set = 0, binding = 2, r32f) uniform readonly image2D gbuffer_view_depth;

// The camera is orthographic: known when the pipeline is built, so that a perspective frame's
// flags cost what they did before parallel views.
layout(constant_id = 0) const bool PARALLEL = false;

layout(location = 0) out uint out_flags;

// The stencil test runs before the shader: a CPU driver skips a block of pixels that all fail.
layout(early_fragment_tests) in;

#include "common.glsl"
#include "edge_flags.glsl"

void main() {
    out_flags = edge_flags(ivec2(gl_FragCoord.xy));
}
