#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's fragment stage: the pixel's coverage by the line where it is visible
// (glsl/line_fragment.glsl), in the channel of its type.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32f) uniform readonly image2D gbuffer_view_depth;

#include "common.glsl"
#include "line_fragment.glsl"

layout(location = 0) flat in vec4 in_segment;
layout(location = 1) flat in vec4 in_line;  // x, y: the depths (glsl/line_quad.glsl), z, w: the widths at the ends, px
layout(location = 2) flat in uint in_kind;
layout(location = 3) flat in vec3 in_a;
layout(location = 4) flat in vec3 in_b;
layout(location = 5) flat in vec3 in_c0;
layout(location = 6) flat in vec3 in_c1;
layout(location = 7) flat in vec3 in_ink;

layout(location = 0) out vec4 out_coverage;
// 1 where the line's centre crosses the pixel (within half its diagonal of the centre): the
// distance field's seeds with object-space lines.
layout(location = 1) out float out_centre;
// The line's ink, sRGB-encoded, times its coverage, and the coverage: blended with MAX as the
// coverage is, so where lines of one ink overlap rgb / a is that ink exactly (the composite's
// per-material inks; the attachment is not bound when the materials' inks are alike).
layout(location = 2) out vec4 out_ink;

void main() {
    float coverage;
    bool centre;
    float t;
    if (!line_fragment(in_segment, in_line.xy, in_line.zw, in_a, in_b, in_c0, in_c1, false,
                       coverage, centre, t)) {
        discard;
    }
    vec4 c = vec4(0.0);
    c[in_kind] = coverage;
    out_coverage = c;
    out_ink = vec4(linear_to_srgb(in_ink) * coverage, coverage);
    // Ridges (convex creases) carry ink only: the wash and the water line do not follow them.
    out_centre = centre && in_kind != 1u ? 1.0 : 0.0;
}
