// The contour pass's edge records (src/gpu/contours.rs: ContourRecord, EdgeSet), read by its cull
// and draw stages: four indices into the welded positions each.

struct Record {
    vec4 a;   // xyz: one end, w: CONTOUR_*
    vec4 b;   // xyz: the other end, w: 1 when the faces' materials differ
    vec4 c0;  // far corner of the first face
    vec4 c1;  // far corner of the second
};
layout(set = 1, binding = 0, std430) readonly buffer Records { uvec4 records[]; };
layout(set = 1, binding = 3, std430) readonly buffer Positions { vec4 positions[]; };
// Per record, its two faces' materials: the first's | the second's << 16.
layout(set = 1, binding = 4, std430) readonly buffer RecordMaterials { uint record_materials[]; };
// How each material is painted: its lines' widths, profiles and inks.
layout(set = 0, binding = 2, std430) readonly buffer Materials { MaterialStyle materials[]; };

// The material of line `line` (the cull stage's entry: the record's index and CONTOUR_* bits).
uint line_material(uint line) {
    uint m = record_materials[line & CONTOUR_INDEX_MASK];
    return (line & CONTOUR_SECOND_FACE) != 0u ? m >> 16 : m & 0xFFFFu;
}

// Which of the table's inks (silhouette, crease, material boundary) line type `kind` takes.
uint ink_of(uint kind) {
    return kind == 0u ? 0u : (kind == 3u ? 2u : 1u);
}

// Record i with its positions (src/gpu/contours.rs: ContourRecord).
Record load_record(uint i) {
    uvec4 r = records[i];
    Record record;
    record.a = vec4(positions[r.x & CONTOUR_VERTEX_MASK].xyz, float(r.x >> 30));
    record.b = vec4(positions[r.y & CONTOUR_VERTEX_MASK].xyz, (r.y & CONTOUR_MATERIAL_BIT) != 0u ? 1.0 : 0.0);
    record.c0 = positions[r.z];
    record.c1 = positions[r.w];
    return record;
}
