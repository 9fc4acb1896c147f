#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's draw stage: one instance per line the cull stage kept
// (glsl/contour_cull.comp), six vertices of a screen-space quad around the projected segment,
// half the line's width plus a pixel of anti-aliasing margin each side and beyond each end.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

#include "contour_record.glsl"
layout(set = 1, binding = 1, std430) readonly buffer Lines { uint lines[]; };

layout(location = 0) flat out vec4 out_segment;  // the projected ends, pixels
layout(location = 1) flat out vec3 out_line;     // x, y: 1 / view depth at the ends (the depth in parallel), z: width px
layout(location = 2) flat out uint out_kind;     // 0 silhouette, 1 convex, 2 concave, 3 material
layout(location = 3) flat out vec3 out_a;        // the two seen triangles (a, b, c0), (a, b, c1),
layout(location = 4) flat out vec3 out_b;        // view space
layout(location = 5) flat out vec3 out_c0;
layout(location = 6) flat out vec3 out_c1;

#include "line_quad.glsl"

void main() {
    uint line = lines[gl_InstanceIndex];
    Record r = load_record(line & CONTOUR_INDEX_MASK);
    uint kind = line >> CONTOUR_KIND_SHIFT;
    bool swapped = (line & CONTOUR_SWAPPED) != 0u;
    vec3 c0 = swapped ? r.c1.xyz : r.c0.xyz;
    vec3 c1 = swapped ? r.c0.xyz : r.c1.xyz;
    float width = frame.ink[kind == 0u ? 0u : (kind == 3u ? 2u : 1u)].a;
    vec4 segment;
    vec2 depths;
    if (!line_quad(r.a.xyz, r.b.xyz, width, segment, depths)) {
        out_kind = 0u;
        return;
    }
    out_segment = segment;
    out_line = vec3(depths, width);
    out_kind = kind;
    out_a = (frame.view * vec4(r.a.xyz, 1.0)).xyz;
    out_b = (frame.view * vec4(r.b.xyz, 1.0)).xyz;
    out_c0 = (frame.view * vec4(c0, 1.0)).xyz;
    out_c1 = (frame.view * vec4(c1, 1.0)).xyz;
}
