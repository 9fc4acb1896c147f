// The contour pass's edge records (src/gpu/contours.rs: ContourRecord, EdgeSet), read by its cull
// and draw stages: four indices into the welded positions each.

struct Record {
    vec4 a;   // xyz: one end, w: CONTOUR_*
    vec4 b;   // xyz: the other end, w: 1 when the faces' materials differ
    vec4 c0;  // far corner of the first face
    vec4 c1;  // far corner of the second
};
// Texel buffers, not storage buffers: a CPU driver gathers a texel for all lanes at once but
// reads a storage buffer at a per-invocation index one lane and one component at a time.
layout(set = 1, binding = 0, rgba32ui) uniform readonly uimageBuffer records;
layout(set = 1, binding = 3, rgba32f) uniform readonly imageBuffer positions;
// Per record, its two faces' materials: the first's | the second's << 16.
layout(set = 1, binding = 4, r32ui) uniform readonly uimageBuffer record_materials;
// How each material is painted: its lines' widths, profiles and inks.
#define MATERIAL_TABLE_BINDING 2
#include "material_table.glsl"

// The material of line `line` (the cull stage's entry: the record's index and CONTOUR_* bits).
uint line_material(uint line) {
    uint m = imageLoad(record_materials, int(line & CONTOUR_INDEX_MASK)).x;
    return (line & CONTOUR_SECOND_FACE) != 0u ? m >> 16 : m & 0xFFFFu;
}

// Which of the table's inks (silhouette, crease, material boundary) line type `kind` takes.
uint ink_of(uint kind) {
    return kind == 0u ? 0u : (kind == 3u ? 2u : 1u);
}

// Record i with its positions (src/gpu/contours.rs: ContourRecord).
Record load_record(uint i) {
    uvec4 r = imageLoad(records, int(i));
    Record record;
    record.a = vec4(imageLoad(positions, int(r.x & CONTOUR_VERTEX_MASK)).xyz, float(r.x >> 30));
    record.b = vec4(imageLoad(positions, int(r.y & CONTOUR_VERTEX_MASK)).xyz,
                    (r.y & CONTOUR_MATERIAL_BIT) != 0u ? 1.0 : 0.0);
    record.c0 = imageLoad(positions, int(r.z));
    record.c1 = imageLoad(positions, int(r.w));
    return record;
}
