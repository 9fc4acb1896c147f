// The interior lines' scene data (src/gpu/interior.rs), set 1 of the interior-line pass: each
// placed vertex's curvature on the smoothed surface, the triangles, and the segments drawn
// (the ridges and valleys found at upload first, then each frame's suggestive contours).

// src/scene/curvature.rs: VertexCurvature.
struct InteriorVertex {
    vec4 position_kmax;  // xyz: world position, w: k_max (scale-free)
    vec4 normal_kmin;    // xyz: unit smoothed normal, w: k_min
    vec4 dir_max;        // xyz: unit direction of k_max
    vec4 dcurv;          // C_111, C_112, C_122, C_222 in (dir_max, normal x dir_max)
};

// src/gpu/interior.rs: SegmentRecord.
struct InteriorSegment {
    vec4 a;      // xyz: one end, world; w: the line's strength there
    vec4 b;      // the other end
    uvec4 info;  // x: the triangle it crosses, y: INTERIOR_*
};

// Texel buffers where only read: a CPU driver gathers a texel for all lanes at once but reads a
// storage buffer at a per-invocation index one lane and one component at a time. A vertex is
// four texels, a triangle one (its corners' vertices).
layout(set = 1, binding = 0, rgba32f) uniform readonly imageBuffer vertices;
layout(set = 1, binding = 1, rgba32ui) uniform readonly uimageBuffer triangles;

InteriorVertex vertex_at(uint i) {
    InteriorVertex v;
    v.position_kmax = imageLoad(vertices, int(4u * i));
    v.normal_kmin = imageLoad(vertices, int(4u * i + 1u));
    v.dir_max = imageLoad(vertices, int(4u * i + 2u));
    v.dcurv = imageLoad(vertices, int(4u * i + 3u));
    return v;
}

// Vertex i's world position.
vec3 vertex_position(uint i) {
    return imageLoad(vertices, int(4u * i)).xyz;
}

uvec4 triangle_at(uint i) {
    return imageLoad(triangles, int(i));
}

// A segment from three texels of `texels` from `first`.
#define INTERIOR_SEGMENT_AT(texels, first) \
    InteriorSegment(uintBitsToFloat(imageLoad(texels, int(first))), \
                    uintBitsToFloat(imageLoad(texels, int(first) + 1)), \
                    imageLoad(texels, int(first) + 2))

#ifdef INTERIOR_SEGMENTS_WRITE
// The cull stage appends the frame's segments.
layout(set = 1, binding = 2, std430) writeonly buffer Segments { InteriorSegment segments[]; };
#else
// The draw reads them, three texels each.
layout(set = 1, binding = 10, rgba32ui) uniform readonly uimageBuffer segment_texels;

InteriorSegment segment_at(uint i) {
    return INTERIOR_SEGMENT_AT(segment_texels, 3u * i);
}
#endif
