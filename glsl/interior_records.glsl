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

layout(set = 1, binding = 0, std430) readonly buffer Vertices { InteriorVertex vertices[]; };
layout(set = 1, binding = 1, std430) readonly buffer Triangles { uvec4 triangles[]; };
layout(set = 1, binding = 2, std430) INTERIOR_SEGMENTS_ACCESS buffer Segments {
    InteriorSegment segments[];
};
