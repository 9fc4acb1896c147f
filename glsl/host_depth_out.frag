#version 460
#extension GL_GOOGLE_include_directive : require
// The write-back (src/passes/host_depth.rs): gongbi's own depth into the host's depth buffer,
// in the host's convention, where the model shows; elsewhere the host's depth stays.
#include "host_depth.glsl"

layout(set = 0, binding = 1, r32f) uniform readonly image2D gbuffer_view_depth;

void main() {
    float view_depth = imageLoad(gbuffer_view_depth, ivec2(gl_FragCoord.xy)).x;
    if (!(view_depth > 0.0)) {
        discard;
    }
    gl_FragDepth = clamp(depth_at(map.host, -view_depth), 0.0, 1.0);
}
