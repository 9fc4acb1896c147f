// Brush strokes (src/passes/strokes.rs): what a line pass's cull stage writes for the stroke
// stage (glsl/strokes.comp), what the stroke stage gives back to its draw stage, and the width
// profile along a stroke.

#ifndef GONGBI_STROKES_GLSL
#define GONGBI_STROKES_GLSL

// One segment as the stroke stage chains it, written by the cull stage at the segment's slot.
struct StrokeInput {
    vec4 ends;   // the projected ends, pixels: end 0 in xy, end 1 in zw
    uvec4 info;  // x, y: the ends' keys (0: none); z: the line type | STROKE_VISIBLE;
                 // w: the inked share of its length (0 to 1; the fade), as float bits
};

// One segment's place in its stroke: x, y the arc length from the stroke's start to ends 0 and
// 1, px; z the stroke's length, px; w the stroke's mean inked share (its ink load); and its
// flags (STROKE_*).
struct StrokePlace {
    vec4 place;
    uvec4 flags;  // x: STROKE_*; y, z: the ends' offsets on the smoothed path (packHalf2x16);
                  // w: the stroke's name, the same on all its segments (0: none)
};

// A 32-bit mix (Wellons' lowbias32).
uint stroke_hash(uint x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// The key of the mesh edge from a to b, either way round (never 0): the segments that end on
// one edge share it. Made of the positions' bits, so that the two vertices of a uv seam, which
// lie at one place, give one key.
uint stroke_edge_key(vec3 a, vec3 b) {
    uvec3 ba = floatBitsToUint(a + 0.0);
    uvec3 bb = floatBitsToUint(b + 0.0);
    uint ha = stroke_hash(ba.x ^ stroke_hash(ba.y ^ stroke_hash(ba.z)));
    uint hb = stroke_hash(bb.x ^ stroke_hash(bb.y ^ stroke_hash(bb.z)));
    uint key = stroke_hash(min(ha, hb) * 0x9E3779B9u + max(ha, hb));
    return key == 0u ? 1u : key;
}

// The width profile: the share of the line's width at arc length `u` px along a stroke of
// `length` px with `flags` (STROKE_*), in profile `style.x` (PROFILE_*) with a taper of
// `style.y` px (frame.strokes.x). A
// free end tapers; an end where the stroke meets another line or turns keeps enough ink that
// the strokes that meet there overlap with no gap.
float stroke_width(float u, float length_px, uint flags, vec2 style) {
    uint profile = uint(style.x + 0.5);
    float taper = min(style.y, 0.4 * length_px);
    if (profile == PROFILE_EVEN || !(taper > 0.0)) {
        return 1.0;
    }
    float from_start = clamp(u, 0.0, length_px);
    float to_end = clamp(length_px - u, 0.0, length_px);
    bool start_break = (flags & STROKE_START_BREAK) != 0u;
    bool end_break = (flags & STROKE_END_BREAK) != 0u;
    if (profile == PROFILE_IRON) {
        // Even, pressed firmly at the start (no taper), lifted at the end to a third.
        float lift = end_break ? 0.7 : 0.3;
        return mix(lift, 1.0, smoothstep(0.0, taper, to_end));
    }
    // Orchid leaf: from a fine point, swelling to a quarter over the line's width at its middle,
    // back to a point.
    float a = start_break ? 0.6 : 0.15;
    float b = end_break ? 0.6 : 0.15;
    float ends = min(mix(a, 1.0, smoothstep(0.0, taper, from_start)),
                     mix(b, 1.0, smoothstep(0.0, taper, to_end)));
    float s = length_px > 0.0 ? from_start / length_px : 0.5;
    return ends * (1.0 + 0.25 * sin(3.14159265 * s));
}

#endif
