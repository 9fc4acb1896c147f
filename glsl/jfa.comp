#version 460
#extension GL_GOOGLE_include_directive : require
// The distance field to the ink lines (SPEC section 5): jump flooding. Each texel holds the
// nearest line pixel found so far, packed x | y << 16 (NO_SEED: none). Each pass with step k
// looks at the 3x3 texels k apart and keeps the nearest seed; the first pass (SEED) reads the
// lines instead — the edge flags, or with object-space lines the contour pass's centre-line
// mask — a texel with a line being its own seed (the same result as a seeding pass and then a
// flood, one pass fewer). Steps K, K/2, ..., 1 and one more 1 (JFA+1) find
// the exact nearest seed but in rare configurations, within a pixel; beyond 2K pixels a texel
// may stay unseeded (far).
#include "shared.h"

layout(local_size_x = DISTANCE_GROUP_SIZE, local_size_y = DISTANCE_GROUP_SIZE) in;
// SEED_NONE: a flood of the previous pass's seeds; SEED_FLAGS, SEED_CENTRES: the first flood.
layout(constant_id = 0) const uint SEED = SEED_NONE;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D source;  // flags when seeding
layout(set = 0, binding = 2, r32ui) uniform writeonly uimage2D target;
layout(set = 0, binding = 3, r8) uniform readonly image2D centres;  // glsl/contour.frag
layout(push_constant) uniform Push { int step; };

const uint NO_SEED = 0xFFFFFFFFu;

ivec2 unpack_seed(uint seed) {
    return ivec2(seed & 0xFFFFu, seed >> 16);
}

// The seed a texel inside the image offers: itself where it carries a line when seeding, else
// what the previous pass found.
uint seed_at(ivec2 q) {
    uint itself = uint(q.x) | (uint(q.y) << 16);
    if (SEED == SEED_CENTRES) {
        return imageLoad(centres, q).r > 0.5 ? itself : NO_SEED;
    }
    uint value = imageLoad(source, q).r;
    if (SEED == SEED_FLAGS) {
        // Outlines, boundaries and valleys; not ridges (see EDGE_WASH_LINES).
        bool valley = (value & (EDGE_CREASE | EDGE_CONCAVE)) == (EDGE_CREASE | EDGE_CONCAVE);
        return (value & EDGE_WASH_LINES) != 0u || valley ? itself : NO_SEED;
    }
    return value;
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(frame.extent);
    if (any(greaterThanEqual(pixel, size))) {
        return;
    }
    uint best = NO_SEED;
    float best_d2 = 3.0e38;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 q = pixel + ivec2(dx, dy) * step;
            bool inside = all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size));
            uint seed = inside ? seed_at(clamp(q, ivec2(0), size - 1)) : NO_SEED;
            vec2 offset = vec2(unpack_seed(seed) - pixel);
            float d2 = seed != NO_SEED ? dot(offset, offset) : 3.0e38;
            // Ties go to the smaller packed seed, so the result does not depend on the order.
            bool better = d2 < best_d2 || (d2 == best_d2 && seed < best);
            best = better ? seed : best;
            best_d2 = better ? d2 : best_d2;
        }
    }
    imageStore(target, pixel, uvec4(best));
}
