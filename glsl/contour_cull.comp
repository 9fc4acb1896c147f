#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's cull stage: every edge record (src/gpu/contours.rs) is classified against the
// eye (SPEC §5, the paper's edge test on mesh edges, as src/check/ground_truth.rs classifies; an edge
// between two seen faces of different materials that is no crease is a material boundary); the
// lines — of a type that is on, not wholly behind the near or beyond the far plane — are
// appended to `lines` and counted into the indirect draw's instance count, each with its stroke
// input at the same slot (glsl/strokes.glsl): its ends in pixels, keyed by their welded
// vertices, and whether it is seen at its middle against the G-buffer's depth, for the stroke
// stage that follows (glsl/strokes.comp).
#include "shared.h"

layout(local_size_x = CONTOUR_GROUP_SIZE) in;

#include "frame_at_runtime.glsl"
layout(set = 0, binding = 1, r32f) uniform readonly image2D gbuffer_view_depth;

#include "common.glsl"
#include "line_visibility.glsl"
#include "strokes.glsl"

#include "contour_record.glsl"
layout(set = 1, binding = 1, std430) writeonly buffer Lines { uint lines[]; };
layout(set = 1, binding = 2, std430) buffer Draw {
    uint vertex_count;
    uint instance_count;
    uint first_vertex;
    uint first_instance;
} draw;

// Each kept line's stroke input (the first STROKE_CAPACITY of them).
layout(set = 1, binding = 5, std430) writeonly buffer Strokes { StrokeInput strokes[]; };

layout(push_constant) uniform Push { uint record_count; };

const uint MATERIAL = 3u;
// How far beyond a silhouette, px, the outer-contour test looks for the model.
const float OUTER_REACH = 4.0;
const uint NO_LINE = 4u;

// Whether `e` lies in the wedge that runs counter-clockwise about `d` from `u` to `w` (all
// perpendicular to d).
bool in_wedge(vec3 d, vec3 u, vec3 w, vec3 e) {
    float s_ue = dot(d, cross(u, e));
    float s_ew = dot(d, cross(e, w));
    return dot(d, cross(u, w)) >= 0.0 ? (s_ue >= 0.0 && s_ew >= 0.0) : (s_ue >= 0.0 || s_ew >= 0.0);
}

// The line the record is for an eye at `eye` (world space): 0 silhouette, 1 convex crease,
// 2 concave crease, MATERIAL, or NO_LINE; `swapped` when its faces run the other way round
// (c1 to c0 counter-clockwise) the eye's wedge; `second_seen` when a silhouette's seen face is
// the record's second (c1).
uint classify(Record r, vec3 eye, out bool swapped, out bool second_seen) {
    // In parallel the eye is at infinity behind the view: `eye` is the direction to it.
    swapped = false;
    second_seen = false;
    uint kind = uint(r.a.w);
    if (kind == CONTOUR_BOUNDARY) {
        return 0u;
    }
    vec3 a = r.a.xyz;
    vec3 d = normalize(r.b.xyz - a);
    vec3 u = r.c0.xyz - a;
    vec3 w = r.c1.xyz - a;
    vec3 e = frame.orthographic > 0.5 ? eye : eye - a;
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
        vec3 t = u;
        u = w;
        w = t;
        swapped = true;
    }
    // A face is seen from the front when the eye is less than 180° round from it, inside the
    // wedge.
    bool sees_start = dot(d, cross(u, e)) > 0.0;
    bool sees_end = dot(d, cross(e, w)) > 0.0;
    if (sees_start != sees_end) {
        // The wedge's start is the record's first face unless swapped.
        second_seen = sees_start == swapped;
        return 0u;
    }
    // The angle between the faces is the angle between u and w, whichever way round the
    // wedge is: a crease below the threshold, n_p · n_q < limit, i.e. cos(u, w) > -limit.
    bool concave = dot(d, cross(u, w)) > 0.0;
    float limit = concave ? frame.edge_params.y : frame.edge_params.x;
    float cosine = dot(u, w) * inversesqrt(max(dot(u, u) * dot(w, w), 1e-37));
    if (cosine > -limit) {
        return concave ? 2u : 1u;
    }
    // Both faces seen, no crease: a material boundary where their materials differ.
    return r.b.w > 0.5 ? MATERIAL : NO_LINE;
}

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint index = group * CONTOUR_GROUP_SIZE + gl_LocalInvocationID.x;
    if (index >= record_count) {
        return;
    }
    Record r = load_record(index);
    // The eye in world space (the view matrix is rigid); in parallel the direction to it (the
    // view's +z).
    vec3 eye = frame.orthographic > 0.5 ? transpose(mat3(frame.view)) * vec3(0.0, 0.0, 1.0)
                                        : -(transpose(mat3(frame.view)) * frame.view[3].xyz);
    bool swapped;
    bool second_seen;
    uint kind = classify(r, eye, swapped, second_seen);
    if (kind == NO_LINE) {
        return;
    }
    // The line's material: a silhouette's seen face's; a crease's or a boundary's, the lower id
    // of its two (either way round the same).
    uint faces = imageLoad(record_materials, int(index)).x;
    bool second = kind == 0u ? second_seen : (faces >> 16) < (faces & 0xFFFFu);
    uint line = index | (second ? CONTOUR_SECOND_FACE : 0u) | (swapped ? CONTOUR_SWAPPED : 0u)
        | (kind << CONTOUR_KIND_SHIFT);
    uint material = line_material(line);
    if (material_texel(material, MATERIAL_INK + ink_of(kind)).a <= 0.0) {
        return;
    }
    vec4 pa = frame.proj * (frame.view * vec4(r.a.xyz, 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(r.b.xyz, 1.0));
    if ((pa.z < 0.0 && pb.z < 0.0) || (pa.z > pa.w && pb.z > pb.w)) {
        return;
    }
    vec2 sa = (pa.xy / pa.w * 0.5 + 0.5) * frame.extent;
    vec2 sb = (pb.xy / pb.w * 0.5 + 0.5) * frame.extent;
    // The outer contour: a silhouette with no surface of the model OUTER_REACH px beyond it,
    // away from its seen face.
    bool outer = false;
    if (kind == 0u && frame.strokes.y > 1.0 && pa.w > 0.0 && pb.w > 0.0 && sa != sb) {
        vec3 corner = second_seen ? r.c1.xyz : r.c0.xyz;
        vec4 pc = frame.proj * (frame.view * vec4(corner, 1.0));
        vec2 middle = 0.5 * (sa + sb);
        vec2 across = normalize(vec2(sb.y - sa.y, sa.x - sb.x));
        if (pc.w > 0.0 && dot((pc.xy / pc.w * 0.5 + 0.5) * frame.extent - middle, across) > 0.0) {
            across = -across;
        }
        ivec2 q = ivec2(floor(middle + OUTER_REACH * across));
        float d = 0.0;
        if (all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, ivec2(frame.extent)))) {
            d = imageLoad(gbuffer_view_depth, q).x;
        }
        outer = !(d > 0.0) || isinf(d);
    }
    line |= outer ? CONTOUR_OUTER : 0u;
    uint slot = atomicAdd(draw.instance_count, 1u);
    lines[slot] = line;
    if (slot >= STROKE_CAPACITY) {
        return;
    }
    // Its stroke input: the ends keyed by their welded vertices (+ 1: 0 is no key).
    bool seen = false;
    if (pa.w > 0.0 && pb.w > 0.0) {
        vec3 middle = 0.5 * (r.a.xyz + r.b.xyz);
        vec4 pm = frame.proj * (frame.view * vec4(middle, 1.0));
        ivec2 pixel = ivec2(floor((pm.xy / pm.w * 0.5 + 0.5) * frame.extent));
        if (pm.w > 0.0 && all(greaterThanEqual(pixel, ivec2(0)))
            && all(lessThan(pixel, ivec2(frame.extent)))) {
            vec3 a = (frame.view * vec4(r.a.xyz, 1.0)).xyz;
            vec3 b = (frame.view * vec4(r.b.xyz, 1.0)).xyz;
            vec3 c0 = (frame.view * vec4(r.c0.xyz, 1.0)).xyz;
            vec3 c1 = (frame.view * vec4(r.c1.xyz, 1.0)).xyz;
            seen = visible(pixel, -(0.5 * (a + b)).z, a, b, c0, c1);
        }
    }
    uvec4 raw = imageLoad(records, int(index));
    uvec2 keys = uvec2((raw.x & CONTOUR_VERTEX_MASK) + 1u, (raw.y & CONTOUR_VERTEX_MASK) + 1u);
    strokes[slot].ends = vec4(sa, sb);
    uint like = kind | (outer ? STROKE_OUTER : 0u) | (material << STROKE_MATERIAL_SHIFT);
    strokes[slot].info = uvec4(keys, like | (seen ? STROKE_VISIBLE : 0u), floatBitsToUint(1.0));
}
