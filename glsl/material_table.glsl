// The material table (src/frame/inputs.rs: one MaterialStyle per material id) as a texel buffer
// of MATERIAL_TEXELS vec4s a material: a CPU driver gathers a texel for all lanes at once, but
// reads a storage buffer at a per-invocation index one lane and one component at a time (the
// table's index is the pixel's or the line's material). Define MATERIAL_TABLE_BINDING (set 0)
// before including it.

#ifndef GONGBI_MATERIAL_TABLE_GLSL
#define GONGBI_MATERIAL_TABLE_GLSL

layout(set = 0, binding = MATERIAL_TABLE_BINDING, rgba32f) uniform readonly imageBuffer material_table;

// Where each field of MaterialStyle starts, in texels (glsl/shared.h).
const uint MATERIAL_THRESHOLDS = 0u;
const uint MATERIAL_LEVELS = MATERIAL_THRESHOLDS + MAX_STEP_LEVELS / 4u;
const uint MATERIAL_INK = MATERIAL_LEVELS + MAX_STEP_LEVELS / 4u;
const uint MATERIAL_WASH = MATERIAL_INK + 3u;
const uint MATERIAL_FACTORS = MATERIAL_WASH + 1u;
const uint MATERIAL_INTERIOR_INK = MATERIAL_FACTORS + 1u;
const uint MATERIAL_INTERIOR_PROFILES = MATERIAL_INTERIOR_INK + 3u;
const uint MATERIAL_PIGMENT = MATERIAL_INTERIOR_PROFILES + 1u;
const uint MATERIAL_FORM = MATERIAL_PIGMENT + 1u;
const uint MATERIAL_TEXELS = MATERIAL_FORM + 1u;

// Texel `k` of material `m`'s entry.
vec4 material_texel(uint m, uint k) {
    return imageLoad(material_table, int(m * MATERIAL_TEXELS + k));
}

// Material m's whole entry (the compiler drops the loads of fields the caller does not use).
MaterialStyle material_at(uint m) {
    MaterialStyle s;
    for (uint i = 0u; i < MAX_STEP_LEVELS / 4u; ++i) {
        s.thresholds[i] = material_texel(m, MATERIAL_THRESHOLDS + i);
        s.levels[i] = material_texel(m, MATERIAL_LEVELS + i);
    }
    for (uint i = 0u; i < 3u; ++i) {
        s.ink[i] = material_texel(m, MATERIAL_INK + i);
        s.interior_ink[i] = material_texel(m, MATERIAL_INTERIOR_INK + i);
    }
    s.wash = material_texel(m, MATERIAL_WASH);
    s.factors = material_texel(m, MATERIAL_FACTORS);
    s.interior_profiles = material_texel(m, MATERIAL_INTERIOR_PROFILES);
    s.pigment = material_texel(m, MATERIAL_PIGMENT);
    s.form = material_texel(m, MATERIAL_FORM);
    return s;
}

#endif
