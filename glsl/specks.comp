#version 460
#extension GL_GOOGLE_include_directive : require
// The speck filter (src/passes/specks.rs; SPEC §5: strokes shorter than lines.min_length are
// not drawn), over the 8 x 4 blocks of the tiles the edge pass listed (screen-space lines) or
// of the model's projected bounds (object-space lines), in two kinds of dispatch (the
// specialization constant MODE; the masks are cleared before):
//
// SPECKS_MASK: per block, one R32_UINT texel per line type, bit ry * 8 + rx set where pixel
//   (8 bx + rx, 4 by + ry) carries that type: from the edge flags (silhouette, crease, material
//   boundary) or the contour pass's coverage (silhouette, convex, concave, material: any
//   coverage), and the interior lines' coverage (suggestive, ridge, valley).
// SPECKS_PRUNE: per block, for each type it carries, the count of that type's pixels within
//   `radius` pixels of the block (in x and in y); under `length` times the type's footprint
//   (the pixels a unit of its length covers: 1 for the edge flags' chains, w + 1 for a line w
//   wide drawn as coverage, whose anti-aliased edge reaches half a pixel beyond it each side),
//   the type is taken off the block's pixels. A stroke at least `length` pixels long has that
//   many pixels within `length - 1` pixels of each of its pixels; a speck has fewer. A faint
//   line (an interior line faded in with its strength) counts as a strong one: length, not
//   ink, makes a speck.
#include "shared.h"

layout(local_size_x = SPECKS_GROUP_SIZE, local_size_y = SPECKS_GROUP_SIZE) in;
layout(constant_id = 0) const uint MODE = SPECKS_MASK;

layout(set = 0, binding = 0, r32ui) uniform uimage2D edges;
layout(set = 0, binding = 1, rgba8) uniform image2D contours;
layout(set = 0, binding = 2, rgba8) uniform image2D interior;
// The centre lines (src/passes/contours.rs, src/passes/interior.rs): a pruned line's centre
// goes too, so that the wash and the water line do not follow what is not drawn.
layout(set = 0, binding = 4, r8) uniform image2D centres;
// SPECKS_TYPES + 1 texels a block: type t of block (bx, by) at (t * width + bx, by), then the
// types the block carries, a bit each (one load tells an empty block, most of them).
layout(set = 0, binding = 3, r32ui) uniform uimage2D masks;

layout(push_constant) uniform Push {
    ivec2 first;   // the first block of the area
    ivec2 blocks;  // the area's size in blocks
    int radius;    // px
    uint length;   // px
    uint sources;  // SPECKS_FROM_FLAGS, SPECKS_FROM_CONTOURS, | SPECKS_FROM_INTERIOR
    uint listed;   // 1: over the edge pass's listed tiles, not the area
    vec4 footprints[2];  // each type's pixels a pixel of its length (see SPECKS_PRUNE)
};

#define EDGE_TILES_BINDING 5
#include "edge_tiles.glsl"

// The types (bit t) pixel q carries.
uint types_at(ivec2 q) {
    uint types = 0u;
    if ((sources & SPECKS_FROM_FLAGS) != 0u) {
        uint bits = imageLoad(edges, q).r;
        types |= (bits & EDGE_SILHOUETTE) != 0u ? 1u : 0u;
        types |= (bits & EDGE_CREASE) != 0u ? 2u : 0u;
        types |= (bits & EDGE_MATERIAL) != 0u ? 8u : 0u;
    }
    if ((sources & SPECKS_FROM_CONTOURS) != 0u) {
        bvec4 on = greaterThan(imageLoad(contours, q), vec4(0.0));
        types |= (on.x ? 1u : 0u) | (on.y ? 2u : 0u) | (on.z ? 4u : 0u) | (on.w ? 8u : 0u);
    }
    if ((sources & SPECKS_FROM_INTERIOR) != 0u) {
        bvec3 on = greaterThan(imageLoad(interior, q).rgb, vec3(0.0));
        types |= (on.x ? 16u : 0u) | (on.y ? 32u : 0u) | (on.z ? 64u : 0u);
    }
    return types;
}

// The mask texel of type t at block b; 0 outside the image.
uint mask_word(uint t, ivec2 b) {
    int width = imageSize(masks).x / int(SPECKS_TYPES + 1u);
    if (any(lessThan(b, ivec2(0))) || b.x >= width || b.y >= imageSize(masks).y) {
        return 0u;
    }
    return imageLoad(masks, ivec2(int(t) * width + b.x, b.y)).r;
}

// The pixels of type t within `radius` of block b (in x and in y).
uint window_count(uint t, ivec2 b) {
    ivec2 lo = b * ivec2(LINE_MASK_WIDTH, LINE_MASK_HEIGHT) - radius;
    ivec2 hi = b * ivec2(LINE_MASK_WIDTH, LINE_MASK_HEIGHT)
        + ivec2(LINE_MASK_WIDTH - 1, LINE_MASK_HEIGHT - 1) + radius;
    ivec2 first_block = ivec2(lo.x >> 3, lo.y >> 2);
    ivec2 last_block = ivec2(hi.x >> 3, hi.y >> 2);
    uint total = 0u;
    for (int by = first_block.y; by <= last_block.y; ++by) {
        // The rows of this block inside the window, as byte lanes.
        int r0 = clamp(lo.y - by * 4, 0, 3);
        int r1 = clamp(hi.y - by * 4, 0, 3);
        uint rows = (0xFFFFFFFFu >> uint(8 * (3 - r1))) & (0xFFFFFFFFu << uint(8 * r0));
        for (int bx = first_block.x; bx <= last_block.x; ++bx) {
            int c0 = clamp(lo.x - bx * 8, 0, 7);
            int c1 = clamp(hi.x - bx * 8, 0, 7);
            uint columns = ((0xFFu >> uint(7 - c1)) & (0xFFu << uint(c0))) * 0x01010101u;
            total += uint(bitCount(mask_word(t, ivec2(bx, by)) & rows & columns));
        }
    }
    return total;
}

void main() {
    ivec2 block;
    if (listed != 0u) {
        block = listed_mask_texel();
        if (block.x < 0) {
            return;
        }
    } else {
        ivec2 rel = ivec2(gl_GlobalInvocationID.xy);
        if (any(greaterThanEqual(rel, blocks))) {
            return;
        }
        block = first + rel;
    }
    if (block.x * LINE_MASK_WIDTH >= imageSize(interior).x
        || block.y * LINE_MASK_HEIGHT >= imageSize(interior).y) {
        return;
    }
    ivec2 extent = imageSize(interior);
    ivec2 origin = block * ivec2(LINE_MASK_WIDTH, LINE_MASK_HEIGHT);
    int width = imageSize(masks).x / int(SPECKS_TYPES + 1u);
    if (MODE == SPECKS_MASK) {
        uint words[SPECKS_TYPES];
        for (uint t = 0u; t < SPECKS_TYPES; ++t) {
            words[t] = 0u;
        }
        for (int ry = 0; ry < LINE_MASK_HEIGHT; ++ry) {
            for (int rx = 0; rx < LINE_MASK_WIDTH; ++rx) {
                ivec2 q = origin + ivec2(rx, ry);
                uint types = all(lessThan(q, extent)) ? types_at(q) : 0u;
                uint bit = 1u << uint(ry * LINE_MASK_WIDTH + rx);
                for (uint t = 0u; t < SPECKS_TYPES; ++t) {
                    words[t] |= (types & (1u << t)) != 0u ? bit : 0u;
                }
            }
        }
        uint present = 0u;
        for (uint t = 0u; t < SPECKS_TYPES; ++t) {
            imageStore(masks, ivec2(int(t) * width + block.x, block.y), uvec4(words[t]));
            present |= words[t] != 0u ? 1u << t : 0u;
        }
        imageStore(masks, ivec2(int(SPECKS_TYPES) * width + block.x, block.y), uvec4(present));
        return;
    }
    // SPECKS_PRUNE: the types this block carries that are specks here.
    uint present = mask_word(SPECKS_TYPES, block);
    if (present == 0u) {
        return;
    }
    uint specks = 0u;
    for (uint t = 0u; t < SPECKS_TYPES; ++t) {
        uint count = uint(ceil(float(length) * footprints[t / 4u][t % 4u]));
        if ((present & (1u << t)) != 0u && window_count(t, block) < count) {
            specks |= 1u << t;
        }
    }
    if (specks == 0u) {
        return;
    }
    // Off the block's pixels.
    for (int ry = 0; ry < LINE_MASK_HEIGHT; ++ry) {
        for (int rx = 0; rx < LINE_MASK_WIDTH; ++rx) {
            ivec2 q = origin + ivec2(rx, ry);
            if (any(greaterThanEqual(q, extent))) {
                continue;
            }
            if ((sources & SPECKS_FROM_FLAGS) != 0u && (specks & 11u) != 0u) {
                uint bits = imageLoad(edges, q).r;
                uint off = ((specks & 1u) != 0u ? EDGE_SILHOUETTE : 0u)
                    | ((specks & 2u) != 0u ? (EDGE_CREASE | EDGE_CONCAVE) : 0u)
                    | ((specks & 8u) != 0u ? EDGE_MATERIAL : 0u);
                if ((bits & off) != 0u) {
                    // A pixel left with no line keeps no material either (0: no line).
                    uint kept = bits & ~off;
                    imageStore(edges, q, uvec4((kept & EDGE_LINES) != 0u ? kept : 0u));
                }
            }
            bool seeded = false;
            if ((sources & SPECKS_FROM_CONTOURS) != 0u && (specks & 15u) != 0u) {
                vec4 c = imageLoad(contours, q);
                bvec4 off = bvec4((specks & 1u) != 0u, (specks & 2u) != 0u, (specks & 4u) != 0u,
                                  (specks & 8u) != 0u);
                if (any(greaterThan(c, vec4(0.0)))) {
                    imageStore(contours, q, mix(c, vec4(0.0), off));
                    // Silhouettes, concave creases and material boundaries seed the wash.
                    seeded = seeded || any(greaterThan(c.xzw * vec3(off.xzw), vec3(0.0)));
                }
            }
            if ((sources & SPECKS_FROM_INTERIOR) != 0u && (specks & 112u) != 0u) {
                vec4 c = imageLoad(interior, q);
                bvec4 off = bvec4((specks & 16u) != 0u, (specks & 32u) != 0u,
                                  (specks & 64u) != 0u, false);
                if (any(greaterThan(c.rgb, vec3(0.0)))) {
                    imageStore(interior, q, mix(c, vec4(0.0), off));
                    // Suggestive contours and valleys seed it (ridges carry ink only).
                    seeded = seeded || any(greaterThan(c.xz * vec2(off.xz), vec2(0.0)));
                }
            }
            if (seeded) {
                imageStore(centres, q, vec4(0.0));
            }
        }
    }
}
