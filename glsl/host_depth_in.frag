#version 460
#extension GL_GOOGLE_include_directive : require
// The G-buffer pass's first draw where the frame has the host's depth (src/passes/host_depth.rs):
// the host's depth, read, instead of the clear. The depth buffer gets the host's surfaces in
// gongbi's own depth convention, so that the meshes drawn after it are tested against them;
// the view depth gets -z of the host's surface (a negative depth: the host's, no model), which
// the edge, contour and composite passes read; everything else the clear's zeros.
#include "host_depth.glsl"

layout(set = 0, binding = 0) uniform sampler2D host_depth;

layout(location = 0) out uint out_shading;
layout(location = 1) out uint out_lines;
layout(location = 2) out float out_depth;
layout(location = 3) out vec4 out_paint;

void main() {
    float d = texelFetch(host_depth, ivec2(gl_FragCoord.xy), 0).r;
    float z = view_z_at(map.host, d);
    // Where the host drew nothing (its far end), or nothing ahead of the eye.
    bool empty = (d - map.host_far.x) * map.host_far.y >= 0.0 || !(z < 0.0) || isinf(z);
    out_shading = 0u;
    out_lines = 0u;
    out_depth = empty ? 0.0 : z;
    out_paint = vec4(0.0);
    gl_FragDepth = empty ? 1.0 : clamp(depth_at(map.ours, z), 0.0, 1.0);
}
