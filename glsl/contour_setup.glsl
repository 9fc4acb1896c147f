// The contour pass's line setup (glsl/line_setup.glsl): line `line_index` of the cull stage's
// lines, its width along its stroke in its material's profile, its ends on the stroke's
// smoothed path, its two triangles in view space and its ink. Needs `frame`, the records
// (glsl/contour_record.glsl), `lines`, `stroke_params`, glsl/strokes.glsl and
// glsl/line_quad.glsl before it.

// The pass's bits in LineSetup.c1.w: the line type; ink rgb in a.w, b.w, c0.w.
LineSetup contour_setup(uint line_index) {
    uint line = lines[line_index];
    Record r = load_record(line & CONTOUR_INDEX_MASK);
    uint kind = line >> CONTOUR_KIND_SHIFT;
    bool swapped = (line & CONTOUR_SWAPPED) != 0u;
    vec3 c0 = swapped ? r.c1.xyz : r.c0.xyz;
    vec3 c1 = swapped ? r.c0.xyz : r.c1.xyz;
    uint ink = ink_of(kind);
    uint m = line_material(line);
    vec4 material_ink = material_texel(m, MATERIAL_INK + ink);
    // The outer contour is heavier (lines.outer_weight).
    float width = material_ink.a * ((line & CONTOUR_OUTER) != 0u ? frame.strokes.y : 1.0);
    width = min(width, float(MAX_INK_RADIUS * 2 + 1));
    vec2 widths = vec2(width);
    vec4 offsets = vec4(0.0);
    uint stroke_flags = line_index < STROKE_CAPACITY
        ? imageLoad(stroke_params, int(2u * line_index + 1u)).x
        : STROKE_UNCHAINED;
    if ((stroke_flags & STROKE_UNCHAINED) == 0u) {
        // Along its stroke, in the style's profile; nothing of a stroke too short or hidden.
        vec4 place = uintBitsToFloat(imageLoad(stroke_params, int(2u * line_index)));
        uint flags = stroke_flags;
        vec2 profile = vec2(material_texel(m, MATERIAL_FACTORS)[1 + ink], frame.strokes.x);
        widths = width * vec2(stroke_width(place.x, place.z, flags, profile),
                           stroke_width(place.y, place.z, flags, profile));
        // No thinner than a pixel where the line is wider: a thinner point falls apart on the
        // pixel grid into dots (its ink split between two pixels' rows).
        widths = clamp(widths, vec2(min(width, 1.25)), vec2(MAX_INK_RADIUS * 2 + 1));
        if ((flags & STROKE_DROPPED) != 0u) {
            widths = vec2(0.0);
        }
        // Its ends where the stroke's smoothed path has them.
        uvec4 placed = imageLoad(stroke_params, int(2u * line_index + 1u));
        offsets = vec4(unpackHalf2x16(placed.y), unpackHalf2x16(placed.z));
    }
    LineSetup s;
    vec2 depths;
    if (max(widths.x, widths.y) <= 0.0 || !line_ends(r.a.xyz, r.b.xyz, offsets, s.segment, depths)) {
        widths = vec2(0.0);
    }
    s.line = vec4(depths, widths);
    s.a = vec4((frame.view * vec4(r.a.xyz, 1.0)).xyz, material_ink.r);
    s.b = vec4((frame.view * vec4(r.b.xyz, 1.0)).xyz, material_ink.g);
    s.c0 = vec4((frame.view * vec4(c0, 1.0)).xyz, material_ink.b);
    s.c1 = vec4((frame.view * vec4(c1, 1.0)).xyz, uintBitsToFloat(kind));
    return s;
}
