#version 460
#extension GL_GOOGLE_include_directive : require
// The interior-line pass's draw stage: one instance per segment (the ridges and valleys found
// at upload, then the frame's suggestive contours), six vertices of a screen-space quad around
// the projected segment (glsl/line_quad.glsl).
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

#define INTERIOR_SEGMENTS_ACCESS readonly
#include "interior_records.glsl"

layout(location = 0) flat out vec4 out_segment;  // the projected ends, pixels
layout(location = 1) flat out vec3 out_line;     // x, y: 1 / view depth at the ends (the depth in parallel), z: width px
layout(location = 2) flat out uint out_kind;     // INTERIOR_*
layout(location = 3) flat out vec3 out_a;        // the triangle the segment crosses, view space
layout(location = 4) flat out vec3 out_b;
layout(location = 5) flat out vec3 out_c;
layout(location = 6) flat out vec2 out_strength; // the line's strength at the ends

#include "line_quad.glsl"

void main() {
    InteriorSegment s = segments[gl_InstanceIndex];
    uint kind = min(s.info.y, INTERIOR_VALLEY);
    float width = frame.interior_ink[kind].a;
    vec4 segment;
    vec2 depths;
    out_kind = kind;
    if (width <= 0.0 || !line_quad(s.a.xyz, s.b.xyz, width, segment, depths)) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        return;
    }
    out_segment = segment;
    out_line = vec3(depths, width);
    uvec4 t = triangles[s.info.x];
    out_a = (frame.view * vec4(vertices[t.x].position_kmax.xyz, 1.0)).xyz;
    out_b = (frame.view * vec4(vertices[t.y].position_kmax.xyz, 1.0)).xyz;
    out_c = (frame.view * vec4(vertices[t.z].position_kmax.xyz, 1.0)).xyz;
    out_strength = vec2(s.a.w, s.b.w);
}
