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

// Clips the clip-space segment p–q to 0 <= z <= w (Vulkan's near and far planes); false when
// nothing is left.
bool clip(inout vec4 p, inout vec4 q) {
    float t0 = 0.0;
    float t1 = 1.0;
    vec2 fp = vec2(p.z, p.w - p.z);
    vec2 fq = vec2(q.z, q.w - q.z);
    for (int i = 0; i < 2; ++i) {
        if (fp[i] < 0.0 && fq[i] < 0.0) {
            return false;
        }
        if (fp[i] < 0.0) {
            t0 = max(t0, fp[i] / (fp[i] - fq[i]));
        } else if (fq[i] < 0.0) {
            t1 = min(t1, fp[i] / (fp[i] - fq[i]));
        }
    }
    vec4 p0 = p;
    p = mix(p0, q, t0);
    q = mix(p0, q, t1);
    return t0 <= t1;
}

void main() {
    uint line = lines[gl_InstanceIndex];
    Record r = load_record(line & CONTOUR_INDEX_MASK);
    uint kind = line >> CONTOUR_KIND_SHIFT;
    bool swapped = (line & CONTOUR_SWAPPED) != 0u;
    vec3 c0 = swapped ? r.c1.xyz : r.c0.xyz;
    vec3 c1 = swapped ? r.c0.xyz : r.c1.xyz;
    float width = frame.ink[kind == 0u ? 0u : (kind == 3u ? 2u : 1u)].a;
    vec4 pa = frame.proj * (frame.view * vec4(r.a.xyz, 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(r.b.xyz, 1.0));
    if (!clip(pa, pb) || !(pa.w > 0.0 && pb.w > 0.0)) {
        // Outside the clip volume and degenerate: no fragments.
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        out_kind = 0u;
        return;
    }
    vec2 sa = (pa.xy / pa.w * 0.5 + 0.5) * frame.extent;
    vec2 sb = (pb.xy / pb.w * 0.5 + 0.5) * frame.extent;
    vec2 along = sb - sa;
    float length_px = length(along);
    along = length_px > 1e-6 ? along / length_px : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    float reach = 0.5 * width + 1.0;
    // Corners: (end, side) for the two triangles of the quad.
    const vec2 corners[6] = vec2[](vec2(0.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                   vec2(0.0, -1.0), vec2(1.0, 1.0), vec2(0.0, 1.0));
    vec2 corner = corners[gl_VertexIndex % 6];
    vec2 end = corner.x > 0.5 ? sb + along * reach : sa - along * reach;
    vec2 pixel = end + across * (corner.y * reach);
    gl_Position = vec4(pixel / frame.extent * 2.0 - 1.0, 0.5, 1.0);
    out_segment = vec4(sa, sb);
    // In parallel, clip w is 1 and the view depth itself is linear on screen.
    out_line = frame.orthographic > 0.5
        ? vec3(-(frame.view * vec4(r.a.xyz, 1.0)).z, -(frame.view * vec4(r.b.xyz, 1.0)).z, width)
        : vec3(1.0 / pa.w, 1.0 / pb.w, width);
    out_kind = kind;
    out_a = (frame.view * vec4(r.a.xyz, 1.0)).xyz;
    out_b = (frame.view * vec4(r.b.xyz, 1.0)).xyz;
    out_c0 = (frame.view * vec4(c0, 1.0)).xyz;
    out_c1 = (frame.view * vec4(c1, 1.0)).xyz;
}
