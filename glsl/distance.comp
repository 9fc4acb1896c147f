#version 460
#extension GL_GOOGLE_include_directive : require
// The distance field to the lines the wash and the water line follow (SPEC section 5), in three
// kinds of dispatch (the specialization constant MODE):
//
// DISTANCE_MASK: the line mask, one R32_UINT texel per 8 x 4 block of pixels, bit ry * 8 + rx
//   set where pixel (8 bx + rx, 4 by + ry) carries such a line (EDGE_WASH_LINES or a valley in
//   the edge flags; with object-space lines, the contour pass's centre-line mask). The
//   composite finds the exact distance to the nearest line within a few pixels from it (the
//   water line).
// DISTANCE_SEED: the quarter-resolution seeds, one texel per 4 x 4 block of pixels: of the
//   block's line pixels, the one nearest the block's centre, packed x | y << 16 in full-size
//   pixels (NO_SEED: none).
// DISTANCE_FLOOD: a jump flood of the seeds at quarter resolution: each texel keeps, of the
//   seeds of the 3 x 3 texels `step` apart, the one nearest its block's centre. The wash, soft
//   over tens of pixels, takes its distance from the seed of the pixel's block.
// DISTANCE_WIDTH: the local form's width at the centre of each 8 x 8 block of pixels (a float's
//   bits; 0: no line within reach), for a wash in proportion to the form (wash.share): the
//   chord from the nearest line through the centre, on to the line it meets beyond, traced
//   over the flooded seeds (`step`: the field's reach in pixels). A disc's is its diameter
//   wherever the block is; a band's its width. Blocks whose centre shows the ground get none.
//   The form changes slowly: an eighth of the resolution is enough, and costs a quarter of the
//   seeds' traces.
// DISTANCE_WIDTH_BLUR: the widths averaged over 5 x 5 of those blocks (a tent, the ground's
//   left out), so that the wash's reach follows the form smoothly and not the chords' jumps
//   where a ray just passes the end of a line.
#include "shared.h"

layout(local_size_x = DISTANCE_GROUP_SIZE, local_size_y = DISTANCE_GROUP_SIZE) in;
// The kind of dispatch in bits 0-3; where the mask comes from in bits 4-7: the edge flags
// (SEED_FLAGS) or the centre lines (SEED_CENTRES).
layout(constant_id = 0) const uint VARIANT = DISTANCE_FLOOD;
const uint MODE = VARIANT & 15u;
const uint SOURCE = VARIANT >> DISTANCE_SOURCE_SHIFT;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D source;  // flags, mask or seeds
layout(set = 0, binding = 2, r32ui) uniform writeonly uimage2D target;
layout(set = 0, binding = 3, r8) uniform readonly image2D centres;  // glsl/contour.frag
layout(set = 0, binding = 5, r32f) uniform readonly image2D view_depth;  // the G-buffer's
// `step`: the flood's (the field's reach for the widths); [lo, hi): the seeds' texels the field
// is made in (the model's area and a margin; the seed, flood and width dispatches start at lo):
// the texels outside are read as no seed (no width), so that a small model's field costs its
// area, not the frame's.
layout(push_constant) uniform Push {
    int step;
    int pad;
    ivec2 lo;
    ivec2 hi;
};
#define EDGE_TILES_BINDING 4
#include "edge_tiles.glsl"

const uint NO_SEED = 0xFFFFFFFFu;

// Whether pixel q (inside the output) carries a line the wash follows: an outline, a material
// boundary or a valley; ridges carry ink only.
bool wash_line(ivec2 q) {
    if (SOURCE == SEED_CENTRES) {
        return imageLoad(centres, q).r > 0.5;
    }
    uint bits = imageLoad(source, q).r;
    bool valley = (bits & (EDGE_CREASE | EDGE_CONCAVE)) == (EDGE_CREASE | EDGE_CONCAVE);
    // With interior lines, their centres too (src/passes/interior.rs).
    bool interior = SOURCE == SEED_BOTH && imageLoad(centres, q).r > 0.5;
    return (bits & EDGE_WASH_LINES) != 0u || valley || interior;
}

ivec2 unpack_seed(uint seed) {
    return ivec2(seed & 0xFFFFu, seed >> 16);
}

// The width of the form at `centre`, `seed` its nearest line pixel (see DISTANCE_WIDTH): sphere
// tracing away from the seed, each step the distance to the nearest line there (by its block's
// seed, which may lie up to WIDTH_SLACK px further than the nearest line pixel, so the step is
// that much shorter), until a line ahead is within WIDTH_HIT px.
const float WIDTH_SLACK = 4.5;
const float WIDTH_HIT = 6.0;
const int WIDTH_STEPS = 16;

float form_width(vec2 centre, uint seed, ivec2 size, float reach) {
    vec2 offset = centre - vec2(unpack_seed(seed));
    float d = length(offset);
    vec2 u = offset / max(d, 1e-6);
    float t = 0.0;
    float last = 0.0;
    for (int i = 0; i < WIDTH_STEPS; ++i) {
        vec2 x = centre + t * u;
        ivec2 block = ivec2(floor(x / float(SEED_BLOCK)));
        if (any(lessThan(block, ivec2(0))) || any(greaterThanEqual(block, size))) {
            // The frame's edge: the form runs on beyond it.
            last = 0.0;
            break;
        }
        bool in_area = all(greaterThanEqual(block, lo)) && all(lessThan(block, hi));
        uint there = in_area ? imageLoad(source, block).r : NO_SEED;
        if (there == NO_SEED) {
            // No line within the field's reach: the form is wider than this.
            last = reach;
            break;
        }
        vec2 to = vec2(unpack_seed(there)) - x;
        last = length(to);
        if (last < WIDTH_HIT && dot(to, u) > 0.0) {
            break;
        }
        t += max(last - WIDTH_SLACK, 1.0);
    }
    return d + t + last;
}

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(target);
    // The seed, flood and width dispatches run over the area only (the widths over its
    // eighth-resolution blocks).
    ivec2 lo8 = lo / 2;
    ivec2 hi8 = (hi + 1) / 2;
    if (MODE == DISTANCE_SEED || MODE == DISTANCE_FLOOD) {
        texel += lo;
        if (any(greaterThanEqual(texel, hi))) {
            return;
        }
    } else if (MODE == DISTANCE_WIDTH || MODE == DISTANCE_WIDTH_BLUR) {
        texel += lo8;
        if (any(greaterThanEqual(texel, hi8))) {
            return;
        }
    }
    bool listed = SOURCE == SEED_FLAGS || SOURCE == SEED_BOTH;
    if (any(greaterThanEqual(texel, size)) && !(MODE == DISTANCE_MASK && listed)) {
        return;
    }
    ivec2 extent = ivec2(frame.extent);
    if (MODE == DISTANCE_MASK) {
        if (listed) {
            // Of the tiles the edge pass listed: the others' flags are 0, and the pass clears
            // the mask first.
            texel = listed_mask_texel();
            if (texel.x < 0 || any(greaterThanEqual(texel, size))) {
                return;
            }
        }
        uint bits = 0u;
        for (int ry = 0; ry < 4; ++ry) {
            for (int rx = 0; rx < 8; ++rx) {
                ivec2 q = texel * ivec2(8, 4) + ivec2(rx, ry);
                bool inside = all(lessThan(q, extent));
                bool line = inside && wash_line(min(q, extent - 1));
                bits |= line ? 1u << uint(ry * 8 + rx) : 0u;
            }
        }
        imageStore(target, texel, uvec4(bits));
        return;
    }
    // The block's centre, in full-size pixels.
    vec2 centre = vec2(texel * 4) + 1.5;
    ivec2 eighth = (size + 1) / 2;
    if (MODE == DISTANCE_WIDTH) {
        // Over the eighth-resolution grid (the dispatch covers the seeds' size).
        if (any(greaterThanEqual(texel, eighth))) {
            return;
        }
        vec2 middle = vec2(texel * 8) + 3.5;
        ivec2 block = min(texel * 2 + 1, size - 1);
        uint seed = imageLoad(source, block).r;
        bool model = imageLoad(view_depth, min(texel * 8 + 4, extent - 1)).x > 0.0;
        float width = seed != NO_SEED && model ? form_width(middle, seed, size, float(step)) : 0.0;
        imageStore(target, texel, uvec4(floatBitsToUint(width)));
        return;
    }
    if (MODE == DISTANCE_WIDTH_BLUR) {
        if (any(greaterThanEqual(texel, eighth))) {
            return;
        }
        size = eighth;
        const int R = 2;
        float sum = 0.0;
        float weights = 0.0;
        for (int dy = -R; dy <= R; ++dy) {
            for (int dx = -R; dx <= R; ++dx) {
                ivec2 q = clamp(texel + ivec2(dx, dy), ivec2(0), size - 1);
                // Outside the area, the ground (whose blocks have no width).
                bool in_area = all(greaterThanEqual(q, lo8)) && all(lessThan(q, hi8));
                float width = in_area ? uintBitsToFloat(imageLoad(source, q).r) : 0.0;
                float weight = width > 0.0 ? float((R + 1 - abs(dx)) * (R + 1 - abs(dy))) : 0.0;
                sum += weight * width;
                weights += weight;
            }
        }
        float width = weights > 0.0 ? sum / weights : 0.0;
        imageStore(target, texel, uvec4(floatBitsToUint(width)));
        return;
    }
    uint best = NO_SEED;
    float best_d2 = 3.0e38;
    if (MODE == DISTANCE_SEED) {
        // The block is one half of a mask texel.
        uint word = imageLoad(source, ivec2(texel.x >> 1, texel.y)).r;
        int half_shift = (texel.x & 1) * 4;
        for (int ry = 0; ry < 4; ++ry) {
            for (int rx = 0; rx < 4; ++rx) {
                bool line = ((word >> uint(ry * 8 + half_shift + rx)) & 1u) != 0u;
                ivec2 q = texel * 4 + ivec2(rx, ry);
                vec2 offset = vec2(q) - centre;
                float d2 = dot(offset, offset);
                bool better = line && d2 < best_d2;
                best = better ? uint(q.x) | (uint(q.y) << 16) : best;
                best_d2 = better ? d2 : best_d2;
            }
        }
        imageStore(target, texel, uvec4(best));
        return;
    }
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 q = texel + ivec2(dx, dy) * step;
            bool inside = all(greaterThanEqual(q, lo)) && all(lessThan(q, hi));
            uint seed = inside ? imageLoad(source, clamp(q, ivec2(0), size - 1)).r : NO_SEED;
            vec2 offset = vec2(unpack_seed(seed)) - centre;
            float d2 = seed != NO_SEED ? dot(offset, offset) : 3.0e38;
            // Ties go to the smaller packed seed, so the result does not depend on the order.
            bool better = d2 < best_d2 || (d2 == best_d2 && seed < best);
            best = better ? seed : best;
            best_d2 = better ? d2 : best_d2;
        }
    }
    imageStore(target, texel, uvec4(best));
}
