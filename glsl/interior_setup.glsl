// The interior-line pass's line setup (glsl/line_setup.glsl): segment `index` of the frame's
// segments, its width along its stroke in its material's profile, its ends on the stroke's
// smoothed path, the triangle it crosses in view space and its strength. Needs `frame`, the
// records (glsl/interior_records.glsl), the material table, `stroke_params`, glsl/strokes.glsl
// and glsl/line_quad.glsl before it.

// The pass's values: the strength at the ends in a.w, b.w, the stroke's mean ink (0: not a
// stroke) in c0.w; its bits in c1.w: the line type (INTERIOR_*).
LineSetup interior_setup(uint index) {
    InteriorSegment s = segment_at(index);
    // The cull stage's copy: the kind, and the material under the line.
    uint kind = min(s.info.y & INTERIOR_KIND_MASK, INTERIOR_VALLEY);
    uint material = s.info.y >> INTERIOR_MATERIAL_SHIFT;
    float width = material_texel(material, MATERIAL_INTERIOR_INK + kind).a;
    vec2 widths = vec2(width);
    vec4 offsets = vec4(0.0);
    float load = 0.0;
    uint stroke_flags = index < STROKE_CAPACITY
        ? imageLoad(stroke_params, int(2u * index + 1u)).x
        : STROKE_UNCHAINED;
    if ((stroke_flags & STROKE_UNCHAINED) == 0u) {
        // Along its stroke, in the style's profile; nothing of a stroke too short or hidden.
        vec4 place = uintBitsToFloat(imageLoad(stroke_params, int(2u * index)));
        uint flags = stroke_flags;
        load = place.w;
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
        uvec4 placed = imageLoad(stroke_params, int(2u * index + 1u));
        offsets = vec4(unpackHalf2x16(placed.y), unpackHalf2x16(placed.z));
    }
    LineSetup setup;
    vec2 depths;
    if (width <= 0.0 || max(widths.x, widths.y) <= 0.0
        || !line_ends(s.a.xyz, s.b.xyz, offsets, setup.segment, depths)) {
        widths = vec2(0.0);
    }
    setup.line = vec4(depths, widths);
    uvec4 t = triangle_at(s.info.x);
    setup.a = vec4((frame.view * vec4(vertex_position(t.x), 1.0)).xyz, s.a.w);
    setup.b = vec4((frame.view * vec4(vertex_position(t.y), 1.0)).xyz, s.b.w);
    setup.c0 = vec4((frame.view * vec4(vertex_position(t.z), 1.0)).xyz, load);
    setup.c1 = vec4(0.0, 0.0, 0.0, uintBitsToFloat(kind));
    return setup;
}
