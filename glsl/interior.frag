#version 460
#extension GL_GOOGLE_include_directive : require
// The interior-line pass's fragment stage: the pixel's coverage by the line where it is
// visible (glsl/line_fragment.glsl, against the one triangle it crosses), faded in with the
// line's strength from its type's threshold to 1 + INTERIOR_FADE times that (DeCarlo et al.
// 2004: a line that appears or goes as the view moves does so gradually), in the channel of
// its type.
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
layout(location = 5) flat in vec3 in_c;
layout(location = 6) flat in vec2 in_strength;
layout(location = 7) flat in float in_load;

// r: suggestive contours, g: ridges, b: valleys.
layout(location = 0) out vec4 out_coverage;
// 1 where the line's centre crosses the pixel: the distance field's seeds (src/passes/contours.rs's
// centre-line mask, shared).
layout(location = 1) out float out_centre;

void main() {
    float coverage;
    bool centre;
    float t;
    if (!line_fragment(in_segment, in_line.xy, in_line.zw, in_a, in_b, in_c, in_c, true,
                       coverage, centre, t)) {
        discard;
    }
    float threshold = frame.interior_params[in_kind];
    // A stroke is drawn with one load of ink: full where its mean fade is a quarter or more, and
    // fading in as a whole below that (DeCarlo et al.'s fade, per stroke), so that a pale
    // stretch does not break it into dashes nor its weak ends into dots. A segment beyond the
    // strokes' capacity fades alone.
    float fade = in_load > 0.0
        ? min(1.0, 4.0 * in_load)
        : clamp((mix(in_strength.x, in_strength.y, t) / threshold - 1.0) / INTERIOR_FADE, 0.0,
                1.0);
    if (fade <= 0.0) {
        discard;
    }
    vec4 c = vec4(0.0);
    c[in_kind] = coverage * fade;
    out_coverage = c;
    // Ridges carry ink only, as convex creases do: the wash deepens into folds and turns. A
    // centre only where there is ink (an 8-bit coverage above 0), so that every pixel the wash
    // and the water line measure from counts as inked for the composite's classes.
    bool inked = coverage * fade >= 1.0 / 255.0;
    out_centre = centre && inked && in_kind != INTERIOR_RIDGE && fade >= 0.5 ? 1.0 : 0.0;
}
