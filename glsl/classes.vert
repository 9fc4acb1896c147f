#version 460
#extension GL_GOOGLE_include_directive : require
// The composite's near runs (glsl/classes.comp) as quads, one instance a run: the pixels of
// its line-mask blocks, clipped to the output.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 13, std430) readonly buffer Runs {
    uint header[4];
    uvec2 runs[];
};

const vec2 CORNERS[6] = vec2[](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0),
    vec2(0.0, 1.0), vec2(1.0, 0.0), vec2(1.0, 1.0));

void main() {
    uvec2 run = runs[gl_InstanceIndex];
    vec2 block = vec2(LINE_MASK_WIDTH, LINE_MASK_HEIGHT);
    vec2 low = vec2(float(run.x & 0xFFFFu), float(run.y)) * block;
    vec2 high = vec2(float(run.x >> 16), float(run.y + 1u)) * block;
    vec2 p = min(mix(low, high, CORNERS[gl_VertexIndex]), frame.extent);
    gl_Position = vec4(p / frame.extent * 2.0 - 1.0, 0.0, 1.0);
}
