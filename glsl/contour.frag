#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's fragment stage: coverage of the pixel by the line (its box overlap with the
// line's cross-section at the distance to the segment, round at the ends), kept where the line
// is visible against the G-buffer's depth. Visibility is judged at the segment's point nearest
// the pixel, as src/check/ground_truth.rs judges its samples: visible when one pixel of the 3 × 3
// around it is background or has nothing in front of the line (against the edge's own two
// triangles where the pixel's ray meets one of them nearer than the line, exactly; elsewhere
// against the line's depth).
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32f) uniform readonly image2D gbuffer_view_depth;

#include "common.glsl"

layout(location = 0) flat in vec4 in_segment;
layout(location = 1) flat in vec3 in_line;
layout(location = 2) flat in uint in_kind;
layout(location = 3) flat in vec3 in_a;
layout(location = 4) flat in vec3 in_b;
layout(location = 5) flat in vec3 in_c0;
layout(location = 6) flat in vec3 in_c1;

layout(location = 0) out vec4 out_coverage;
// 1 where the line's centre crosses the pixel (within half its diagonal of the centre): the
// distance field's seeds with object-space lines.
layout(location = 1) out float out_centre;

// ground_truth::SURFACE_TOLERANCE and DEPTH_TOLERANCE.
const float SURFACE_TOLERANCE = 1e-4;
const float DEPTH_TOLERANCE = 1e-3;

// The view depth at which the ray origin + t · ray (t > 0) crosses triangle (a, b, c), or 0
// when it misses (Möller–Trumbore). The origin is the eye (0) in perspective, the pixel's
// place on the eye's plane in parallel.
float ray_hit(vec3 origin, vec3 ray, vec3 a, vec3 b, vec3 c) {
    vec3 e1 = b - a;
    vec3 e2 = c - a;
    vec3 p = cross(ray, e2);
    float det = dot(e1, p);
    vec3 s = origin - a;
    float u = dot(s, p) / det;
    vec3 q = cross(s, e1);
    float v = dot(ray, q) / det;
    float t = dot(e2, q) / det;
    bool inside = u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 && !isinf(t) && !isnan(t);
    return inside ? -(origin + ray * t).z : 0.0;
}

bool visible(ivec2 sample_pixel, float depth) {
    ivec2 size = ivec2(frame.extent);
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 q = sample_pixel + ivec2(dx, dy);
            if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
                continue;
            }
            float d = imageLoad(gbuffer_view_depth, q).x;
            if (d < 0.0) {
                // The host's surface (src/passes/host_depth.rs) at -d: it hides a line behind it.
                if (-d >= depth * (1.0 - DEPTH_TOLERANCE)) {
                    return true;
                }
                continue;
            }
            if (!(d > 0.0) || isinf(d)) {
                return true;
            }
            vec3 ray = view_ray(q);
            vec3 origin = frame.orthographic > 0.5 ? view_position(q, 0.0) : vec3(0.0);
            float h0 = ray_hit(origin, ray, in_a, in_b, in_c0);
            float h1 = ray_hit(origin, ray, in_a, in_b, in_c1);
            float hit = h0 > 0.0 && h1 > 0.0 ? min(h0, h1) : max(h0, h1);
            bool clear = hit > 0.0 && hit < depth ? d >= hit * (1.0 - SURFACE_TOLERANCE)
                                                  : d >= depth * (1.0 - DEPTH_TOLERANCE);
            if (clear) {
                return true;
            }
        }
    }
    return false;
}

void main() {
    vec2 sa = in_segment.xy;
    vec2 sb = in_segment.zw;
    vec2 p = gl_FragCoord.xy;
    vec2 ab = sb - sa;
    float t = clamp(dot(p - sa, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    vec2 nearest = sa + t * ab;
    float d = distance(p, nearest);
    float width = in_line.z;
    float coverage = clamp(min(d + 0.5 * width, 0.5) - max(d - 0.5 * width, -0.5), 0.0, 1.0);
    bool centre = d <= 0.7072;
    if (coverage <= 0.0 && !centre) {
        discard;
    }
    // 1 / view depth is linear on screen; in parallel the depth itself.
    float depth = frame.orthographic > 0.5 ? mix(in_line.x, in_line.y, t)
                                           : 1.0 / mix(in_line.x, in_line.y, t);
    ivec2 sample_pixel = clamp(ivec2(floor(nearest)), ivec2(0), ivec2(frame.extent) - 1);
    if (!visible(sample_pixel, depth)) {
        discard;
    }
    // The ink's width over a pixel of the host's surface in front of the line is hidden.
    float own = imageLoad(gbuffer_view_depth, ivec2(p)).x;
    if (own < 0.0 && -own < depth * (1.0 - DEPTH_TOLERANCE)) {
        discard;
    }
    vec4 c = vec4(0.0);
    c[in_kind] = coverage;
    out_coverage = c;
    // Ridges (convex creases) carry ink only: the wash and the water line do not follow them.
    out_centre = centre && in_kind != 1u ? 1.0 : 0.0;
}
