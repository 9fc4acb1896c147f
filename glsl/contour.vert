#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's vertex stage: one instance per edge record (src/contours.rs), six vertices
// of a quad. The edge is classified against the eye here (SPEC §5, the paper's edge test on mesh
// edges, as src/ground_truth.rs classifies); an edge that is no line, or whose line type is off,
// collapses to a point and draws nothing. A line becomes a screen-space quad around the
// projected segment, half its width plus a pixel of anti-aliasing margin each side and beyond
// each end.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

layout(location = 0) in vec4 in_a;   // xyz: one end, w: CONTOUR_*
layout(location = 1) in vec4 in_b;
layout(location = 2) in vec4 in_c0;  // far corner of the wedge's first face
layout(location = 3) in vec4 in_c1;  // far corner of its second face

layout(location = 0) flat out vec4 out_segment;  // the projected ends, pixels
layout(location = 1) flat out vec3 out_line;     // x, y: 1 / view depth at the ends, z: width px
layout(location = 2) flat out uint out_kind;     // 0 silhouette, 1 convex, 2 concave crease
layout(location = 3) flat out vec3 out_a;        // the two seen triangles (a, b, c0), (a, b, c1),
layout(location = 4) flat out vec3 out_b;        // view space
layout(location = 5) flat out vec3 out_c0;
layout(location = 6) flat out vec3 out_c1;

const uint NO_LINE = 3u;

// Whether `e` lies in the wedge that runs counter-clockwise about `d` from `u` to `w` (all
// perpendicular to d).
bool in_wedge(vec3 d, vec3 u, vec3 w, vec3 e) {
    float s_ue = dot(d, cross(u, e));
    float s_ew = dot(d, cross(e, w));
    return dot(d, cross(u, w)) >= 0.0 ? (s_ue >= 0.0 && s_ew >= 0.0) : (s_ue >= 0.0 || s_ew >= 0.0);
}

// The line the record is for an eye at `eye` (world space), or NO_LINE; swaps c0 and c1 so
// that they run counter-clockwise round the eye's wedge.
uint classify(vec3 eye, inout vec3 c0, inout vec3 c1) {
    uint kind = uint(in_a.w);
    if (kind == CONTOUR_BOUNDARY) {
        return 0u;
    }
    vec3 a = in_a.xyz;
    vec3 d = normalize(in_b.xyz - a);
    vec3 u = c0 - a;
    vec3 w = c1 - a;
    vec3 e = eye - a;
    u -= d * dot(u, d);
    w -= d * dot(w, d);
    e -= d * dot(e, d);
    if (!in_wedge(d, u, w, e)) {
        if (kind == CONTOUR_WEDGE) {
            return NO_LINE;
        }
        if (!in_wedge(d, w, u, e)) {
            // The two faces coincide: the surface ends here.
            return 0u;
        }
        vec3 t = u; u = w; w = t;
        t = c0; c0 = c1; c1 = t;
    }
    // A face is seen from the front when the eye is less than 180° round from it, inside the
    // wedge.
    bool sees_start = dot(d, cross(u, e)) > 0.0;
    bool sees_end = dot(d, cross(e, w)) > 0.0;
    if (sees_start != sees_end) {
        return 0u;
    }
    // The angle between the faces is the angle between u and w, whichever way round the
    // wedge is: a crease below the threshold, n_p · n_q < limit, i.e. cos(u, w) > -limit.
    bool concave = dot(d, cross(u, w)) > 0.0;
    float limit = concave ? frame.edge_params.y : frame.edge_params.x;
    float cosine = dot(u, w) * inversesqrt(max(dot(u, u) * dot(w, w), 1e-37));
    return cosine > -limit ? (concave ? 2u : 1u) : NO_LINE;
}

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
    // The eye in world space: the view matrix is rigid.
    mat3 rotation = mat3(frame.view);
    vec3 eye = -(transpose(rotation) * frame.view[3].xyz);
    vec3 c0 = in_c0.xyz;
    vec3 c1 = in_c1.xyz;
    uint kind = classify(eye, c0, c1);
    float width = kind == NO_LINE ? 0.0 : frame.ink[min(kind, 1u)].a;
    vec4 pa = frame.proj * (frame.view * vec4(in_a.xyz, 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(in_b.xyz, 1.0));
    if (width <= 0.0 || !clip(pa, pb) || !(pa.w > 0.0 && pb.w > 0.0)) {
        // Outside the clip volume and degenerate: no fragments.
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        out_kind = NO_LINE;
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
    out_line = vec3(1.0 / pa.w, 1.0 / pb.w, width);
    out_kind = kind;
    out_a = (frame.view * vec4(in_a.xyz, 1.0)).xyz;
    out_b = (frame.view * vec4(in_b.xyz, 1.0)).xyz;
    out_c0 = (frame.view * vec4(c0, 1.0)).xyz;
    out_c1 = (frame.view * vec4(c1, 1.0)).xyz;
}
