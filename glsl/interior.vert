#version 460
#extension GL_GOOGLE_include_directive : require
// The interior-line pass's draw stage: one instance per segment (the ridges and valleys found
// at upload, then the frame's suggestive contours), six vertices of a screen-space quad around
// the projected segment (glsl/line_quad.glsl).
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

#include "interior_records.glsl"
#include "strokes.glsl"
// Each segment's place along its stroke (glsl/strokes.comp), the first STROKE_CAPACITY.
// How each material draws its interior lines (width, profile).
#define MATERIAL_TABLE_BINDING 2
#include "material_table.glsl"
// Two texels each (StrokePlace: the place as float bits, the flags).
layout(set = 1, binding = 9, rgba32ui) uniform readonly uimageBuffer stroke_params;

layout(location = 0) flat out vec4 out_segment;  // the projected ends, pixels
layout(location = 1) flat out vec4 out_line;     // x, y: 1 / view depth at the ends (the depth in parallel), z, w: the widths there, px
layout(location = 2) flat out uint out_kind;     // INTERIOR_*
layout(location = 3) flat out vec3 out_a;        // the triangle the segment crosses, view space
layout(location = 4) flat out vec3 out_b;
layout(location = 5) flat out vec3 out_c;
layout(location = 6) flat out vec2 out_strength; // the line's strength at the ends
layout(location = 7) flat out float out_load;    // the stroke's mean ink (0: not a stroke)

#include "line_quad.glsl"

void main() {
    InteriorSegment s = segment_at(uint(gl_InstanceIndex));
    // The cull stage's copy: the kind, and the material under the line.
    uint kind = min(s.info.y & INTERIOR_KIND_MASK, INTERIOR_VALLEY);
    uint material = s.info.y >> INTERIOR_MATERIAL_SHIFT;
    float width = material_texel(material, MATERIAL_INTERIOR_INK + kind).a;
    vec2 widths = vec2(width);
    vec4 offsets = vec4(0.0);
    out_load = 0.0;
    uint stroke_flags = uint(gl_InstanceIndex) < STROKE_CAPACITY
        ? imageLoad(stroke_params, 2 * gl_InstanceIndex + 1).x
        : STROKE_UNCHAINED;
    if ((stroke_flags & STROKE_UNCHAINED) == 0u) {
        // Along its stroke, in the style's profile; nothing of a stroke too short or hidden.
        vec4 place = uintBitsToFloat(imageLoad(stroke_params, 2 * gl_InstanceIndex));
        uint flags = stroke_flags;
        out_load = place.w;
        vec2 profile = vec2(material_texel(material, MATERIAL_INTERIOR_PROFILES)[kind], frame.strokes.x);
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
    out_kind = kind;
    if (width <= 0.0 || max(widths.x, widths.y) <= 0.0
        || !line_quad(s.a.xyz, s.b.xyz, max(widths.x, widths.y), offsets, segment, depths)) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        return;
    }
    out_segment = segment;
    out_line = vec4(depths, widths);
    uvec4 t = triangle_at(s.info.x);
    out_a = (frame.view * vec4(vertex_position(t.x), 1.0)).xyz;
    out_b = (frame.view * vec4(vertex_position(t.y), 1.0)).xyz;
    out_c = (frame.view * vec4(vertex_position(t.z), 1.0)).xyz;
    out_strength = vec2(s.a.w, s.b.w);
}
