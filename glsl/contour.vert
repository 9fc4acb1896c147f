#version 460
#extension GL_GOOGLE_include_directive : require
// The contour pass's draw stage: one instance per line the cull stage kept
// (glsl/contour_cull.comp), six vertices of a screen-space quad around the projected segment,
// half the line's width plus a pixel of anti-aliasing margin each side and beyond each end.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

#include "contour_record.glsl"
layout(set = 1, binding = 1, std430) readonly buffer Lines { uint lines[]; };
#include "strokes.glsl"
// Each line's place along its stroke (glsl/strokes.comp), the first STROKE_CAPACITY.
// Two texels each (StrokePlace: the place as float bits, the flags).
layout(set = 1, binding = 6, rgba32ui) uniform readonly uimageBuffer stroke_params;

layout(location = 0) flat out vec4 out_segment;  // the projected ends, pixels
layout(location = 1) flat out vec4 out_line;     // x, y: 1 / view depth at the ends (the depth in parallel), z, w: the widths there, px
layout(location = 2) flat out uint out_kind;     // 0 silhouette, 1 convex, 2 concave, 3 material
layout(location = 3) flat out vec3 out_a;        // the two seen triangles (a, b, c0), (a, b, c1),
layout(location = 4) flat out vec3 out_b;        // view space
layout(location = 5) flat out vec3 out_c0;
layout(location = 6) flat out vec3 out_c1;
layout(location = 7) flat out vec3 out_ink;      // the line's ink, linear (its material's)

#include "line_quad.glsl"

void main() {
    uint line = lines[gl_InstanceIndex];
    Record r = load_record(line & CONTOUR_INDEX_MASK);
    uint kind = line >> CONTOUR_KIND_SHIFT;
    bool swapped = (line & CONTOUR_SWAPPED) != 0u;
    vec3 c0 = swapped ? r.c1.xyz : r.c0.xyz;
    vec3 c1 = swapped ? r.c0.xyz : r.c1.xyz;
    uint ink = ink_of(kind);
    MaterialStyle material = material_at(line_material(line));
    // The outer contour is heavier (lines.outer_weight).
    float width = material.ink[ink].a * ((line & CONTOUR_OUTER) != 0u ? frame.strokes.y : 1.0);
    width = min(width, float(MAX_INK_RADIUS * 2 + 1));
    vec2 widths = vec2(width);
    vec4 offsets = vec4(0.0);
    uint stroke_flags = uint(gl_InstanceIndex) < STROKE_CAPACITY
        ? imageLoad(stroke_params, 2 * gl_InstanceIndex + 1).x
        : STROKE_UNCHAINED;
    if ((stroke_flags & STROKE_UNCHAINED) == 0u) {
        // Along its stroke, in the style's profile; nothing of a stroke too short or hidden.
        vec4 place = uintBitsToFloat(imageLoad(stroke_params, 2 * gl_InstanceIndex));
        uint flags = stroke_flags;
        vec2 profile = vec2(material.factors[1 + ink], frame.strokes.x);
        widths = width * vec2(stroke_width(place.x, place.z, flags, profile),
                           stroke_width(place.y, place.z, flags, profile));
        // No thinner than a pixel where the line is wider: a thinner point falls apart on the
        // pixel grid into dots (its ink split between two pixels' rows).
        widths = clamp(widths, vec2(min(width, 1.25)), vec2(MAX_INK_RADIUS * 2 + 1));
        if ((flags & STROKE_DROPPED) != 0u) {
            widths = vec2(0.0);
        }
        // Its ends where the stroke's smoothed path has them.
        uvec4 placed = imageLoad(stroke_params, 2 * gl_InstanceIndex + 1);
        offsets = vec4(unpackHalf2x16(placed.y), unpackHalf2x16(placed.z));
    }
    vec4 segment;
    vec2 depths;
    if (max(widths.x, widths.y) <= 0.0
        || !line_quad(r.a.xyz, r.b.xyz, max(widths.x, widths.y), offsets, segment, depths)) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        out_kind = 0u;
        return;
    }
    out_segment = segment;
    out_line = vec4(depths, widths);
    out_kind = kind;
    out_ink = material.ink[ink].rgb;
    out_a = (frame.view * vec4(r.a.xyz, 1.0)).xyz;
    out_b = (frame.view * vec4(r.b.xyz, 1.0)).xyz;
    out_c0 = (frame.view * vec4(c0, 1.0)).xyz;
    out_c1 = (frame.view * vec4(c1, 1.0)).xyz;
}
