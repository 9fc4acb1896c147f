#version 460
#extension GL_GOOGLE_include_directive : require
// The interior-line pass's per-frame stage, in two kinds of dispatch (the specialization
// constant MODE): INTERIOR_RADIAL, one invocation per vertex, writes the vertex's view-dependent
// values (curvature::radial) once; INTERIOR_SEGMENTS, one invocation per triangle and per ridge
// or valley segment of the upload, appends what the frame draws to the segments and counts it
// into the indirect draw:
// - the suggestive contours of every triangle (SPEC §5, "Interior lines"; DeCarlo et al. 2003,
//   2004), as src/scene/curvature.rs's suggestive_segments finds them: where the radial
//   curvature κ_r crosses zero on a triangle seen from the front, with its derivative along
//   the view (over n·v) above the threshold at one end at least;
// - the ridges and valleys of a type the style draws, at least as strong as its threshold at
//   one end, on a triangle that faces the eye (a line on a back face is hidden; most of a
//   scan's weak crests never reach the draw);
// and for each segment it appends, its stroke input (glsl/strokes.glsl) at the same slot: its
// ends in pixels, the keys of the mesh edges they lie on, whether it is seen (at its middle,
// against the G-buffer's depth) and how much of it is inked (its fade there), for the stroke
// stage that follows (glsl/strokes.comp).
#include "shared.h"

layout(local_size_x = INTERIOR_GROUP_SIZE) in;
layout(constant_id = 0) const uint MODE = INTERIOR_SEGMENTS;

#include "frame_at_runtime.glsl"
layout(set = 0, binding = 1, r32f) uniform readonly image2D gbuffer_view_depth;
// How each material draws its interior lines (enabled, width); which material is under a line.
#define MATERIAL_TABLE_BINDING 2
#include "material_table.glsl"
layout(set = 0, binding = 3, r32ui) uniform readonly uimage2D gbuffer_lines;

#include "common.glsl"
#include "line_visibility.glsl"
#include "strokes.glsl"

#define INTERIOR_SEGMENTS_WRITE
#include "interior_records.glsl"
layout(set = 1, binding = 3, std430) buffer Draw {
    uint vertex_count;
    uint instance_count;
    uint first_vertex;
    uint first_instance;
} draw;

// The upload's ridges and valleys.
// Three texels each.
layout(set = 1, binding = 4, rgba32ui) uniform readonly uimageBuffer crests;
// Per vertex, radial()'s (n·v, κ_r sin²θ, the test's numerator, its denominator).
layout(set = 1, binding = 5, rgba32f) uniform restrict imageBuffer view;
// The triangles a suggestive contour may cross (a corner where k_min < 0: src/gpu/interior.rs),
// and their vertices.
layout(set = 1, binding = 6, r32ui) uniform readonly uimageBuffer candidates;
layout(set = 1, binding = 7, r32ui) uniform readonly uimageBuffer candidate_vertices;
// Each appended segment's stroke input (the first STROKE_CAPACITY of them).
layout(set = 1, binding = 8, std430) writeonly buffer Strokes { StrokeInput strokes[]; };

layout(push_constant) uniform Push {
    uint triangle_count;  // of the candidates
    uint crest_count;
    uint suggestive;      // 1: look for suggestive contours
    uint vertex_count;    // of the candidates' vertices
};

// Whether triangle t faces the eye (counter-clockwise seen from the front).
bool faces_eye(uvec4 t, vec3 eye) {
    vec3 a = vertex_position(t.x);
    vec3 b = vertex_position(t.y);
    vec3 c = vertex_position(t.z);
    vec3 to_eye = frame.orthographic > 0.5 ? eye : eye - a;
    return dot(cross(b - a, c - a), to_eye) > 0.0;
}

// Whether the segment a–b lies wholly before the near or beyond the far plane.
bool clipped(vec3 a, vec3 b) {
    vec4 pa = frame.proj * (frame.view * vec4(a, 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(b, 1.0));
    return (pa.z < 0.0 && pb.z < 0.0) || (pa.z > pa.w && pb.z > pb.w);
}

// curvature::radial: (n·v, κ_r sin²θ, the test's numerator, its denominator) of a vertex for
// an eye at `eye` (in parallel the direction to it).
vec4 radial(InteriorVertex vertex, vec3 eye) {
    vec3 p = vertex.position_kmax.xyz;
    vec3 n = vertex.normal_kmin.xyz;
    vec3 e1 = vertex.dir_max.xyz;
    vec3 e2 = cross(n, e1);
    float k_max = vertex.position_kmax.w;
    float k_min = vertex.normal_kmin.w;
    vec4 c = vertex.dcurv;
    vec3 v = frame.orthographic > 0.5 ? eye : normalize(eye - p);
    float ndotv = dot(n, v);
    float u = dot(v, e1);
    float w = dot(v, e2);
    float u2 = u * u;
    float w2 = w * w;
    float kr = k_max * u2 + k_min * w2;
    float num = 0.0;
    if (u2 + w2 >= 1e-12) {
        float csc2 = 1.0 / (u2 + w2);
        num = u2 * (u * c.x + 3.0 * w * c.y) + w2 * (3.0 * u * c.z + w * c.w);
        num *= csc2;
        float tr = (k_min - k_max) * u * w * csc2;
        num -= 2.0 * ndotv * tr * tr;
    }
    return vec4(ndotv, kr, num, ndotv);
}

// The pixel a world point projects to, and its clip w (not positive: behind the eye).
vec3 project(vec3 p) {
    vec4 c = frame.proj * (frame.view * vec4(p, 1.0));
    return vec3((c.xy / c.w * 0.5 + 0.5) * frame.extent, c.w);
}

// The material of the surface under the world point p: the G-buffer's at its pixel (the first
// material off the model, or behind the eye). An interior line lies on its surface, so where it
// is seen this is its own; where it is hidden, the nearer surface's.
uint material_under(vec3 p) {
    vec3 q = project(p);
    ivec2 pixel = ivec2(floor(q.xy));
    if (!(q.z > 0.0) || any(lessThan(pixel, ivec2(0)))
        || any(greaterThanEqual(pixel, ivec2(frame.extent)))) {
        return 0u;
    }
    return material_id(imageLoad(gbuffer_lines, pixel).x);
}

// Records segment `s`'s stroke input at `slot`, its ends on the mesh edges of `keys`.
void stroke_input(uint slot, InteriorSegment s, uvec2 keys) {
    if (slot >= STROKE_CAPACITY) {
        return;
    }
    uint kind = s.info.y & INTERIOR_KIND_MASK;
    uint material = s.info.y >> INTERIOR_MATERIAL_SHIFT;
    vec3 a = project(s.a.xyz);
    vec3 b = project(s.b.xyz);
    vec3 middle = 0.5 * (s.a.xyz + s.b.xyz);
    vec3 m = project(middle);
    bool seen = false;
    if (a.z > 0.0 && b.z > 0.0 && m.z > 0.0) {
        ivec2 pixel = ivec2(floor(m.xy));
        if (all(greaterThanEqual(pixel, ivec2(0))) && all(lessThan(pixel, ivec2(frame.extent)))) {
            uvec4 t = triangle_at(s.info.x);
            vec3 ta = (frame.view * vec4(vertex_position(t.x), 1.0)).xyz;
            vec3 tb = (frame.view * vec4(vertex_position(t.y), 1.0)).xyz;
            vec3 tc = (frame.view * vec4(vertex_position(t.z), 1.0)).xyz;
            float depth = -(frame.view * vec4(middle, 1.0)).z;
            seen = visible_inside(pixel, depth, ta, tb, tc);
        }
    }
    float threshold = frame.interior_params[kind];
    float strength = 0.5 * (s.a.w + s.b.w);
    float inked = clamp((strength / threshold - 1.0) / INTERIOR_FADE, 0.0, 1.0);
    strokes[slot].ends = vec4(a.xy, b.xy);
    uint like = kind | (material << STROKE_MATERIAL_SHIFT);
    strokes[slot].info = uvec4(keys, like | (seen ? STROKE_VISIBLE : 0u), floatBitsToUint(inked));
}

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint index = group * INTERIOR_GROUP_SIZE + gl_LocalInvocationID.x;
    vec3 eye = frame.orthographic > 0.5 ? transpose(mat3(frame.view)) * vec3(0.0, 0.0, 1.0)
                                        : -(transpose(mat3(frame.view)) * frame.view[3].xyz);
    if (MODE == INTERIOR_RADIAL) {
        if (index < vertex_count) {
            uint v = imageLoad(candidate_vertices, int(index)).x;
            imageStore(view, int(v), radial(vertex_at(v), eye));
        }
        return;
    }
    if (index < crest_count) {
        InteriorSegment s = INTERIOR_SEGMENT_AT(crests, 3u * index);
        uint kind = min(s.info.y, INTERIOR_VALLEY);
        // The style's type on (a material may turn it off, or restyle it, not turn it on).
        bool drawn = frame.interior_ink[kind].a > 0.0
            && max(s.a.w, s.b.w) >= frame.interior_params[kind] && faces_eye(triangle_at(s.info.x), eye) && !clipped(s.a.xyz, s.b.xyz);
        uint material = drawn ? material_under(0.5 * (s.a.xyz + s.b.xyz)) : 0u;
        s.info.y = kind | (material << INTERIOR_MATERIAL_SHIFT);
        if (drawn && material_texel(material, MATERIAL_INTERIOR_INK + kind).a > 0.0) {
            uint slot = atomicAdd(draw.instance_count, 1u);
            segments[slot] = s;
            stroke_input(slot, s, s.info.zw);
        }
    }
    if (index >= triangle_count || suggestive == 0u) {
        return;
    }
    uint triangle = imageLoad(candidates, int(index)).x;
    uvec4 t = triangle_at(triangle);
    vec4 r[3] = vec4[](imageLoad(view, int(t.x)), imageLoad(view, int(t.y)), imageLoad(view, int(t.z)));
    // Most triangles: facing away, or κ_r of one sign on all three corners.
    bool front = min(r[0].x, min(r[1].x, r[2].x)) > 0.0;
    bool crossed = min(r[0].y, min(r[1].y, r[2].y)) < 0.0 && max(r[0].y, max(r[1].y, r[2].y)) > 0.0;
    if (!front || !crossed) {
        return;
    }
    vec3 p[3] = vec3[](vertex_position(t.x), vertex_position(t.y),
                       vertex_position(t.z));
    vec3 ends[2];
    float strength[2];
    uint keys[2];
    int crossings = 0;
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        if (r[i].y * r[j].y < 0.0) {
            float w = r[i].y / (r[i].y - r[j].y);
            if (crossings < 2) {
                ends[crossings] = mix(p[i], p[j], w);
                float num = mix(r[i].z, r[j].z, w);
                float den = mix(r[i].w, r[j].w, w);
                strength[crossings] = den > 0.0 ? num / den : 0.0;
                keys[crossings] = stroke_edge_key(p[i], p[j]);
            }
            crossings += 1;
        }
    }
    if (crossings != 2 || max(strength[0], strength[1]) < frame.interior_params.x
        || clipped(ends[0], ends[1])) {
        return;
    }
    uint material = material_under(0.5 * (ends[0] + ends[1]));
    if (material_texel(material, MATERIAL_INTERIOR_INK + INTERIOR_SUGGESTIVE).a <= 0.0) {
        return;
    }
    uint slot = atomicAdd(draw.instance_count, 1u);
    InteriorSegment found;
    found.a = vec4(ends[0], strength[0]);
    found.b = vec4(ends[1], strength[1]);
    found.info = uvec4(triangle, INTERIOR_SUGGESTIVE | (material << INTERIOR_MATERIAL_SHIFT),
                       keys[0], keys[1]);
    segments[slot] = found;
    stroke_input(slot, found, uvec2(keys[0], keys[1]));
}
