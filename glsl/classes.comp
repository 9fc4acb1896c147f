#version 460
#extension GL_GOOGLE_include_directive : require
// The composite's classes (src/passes/classes.rs), in two kinds of dispatch (the
// specialization constant MODE):
//
// CLASSES_MASK: the ink mask, one R32_UINT texel per 8 x 4 block of pixels, bit ry * 8 + rx set
//   where pixel (8 bx + rx, 4 by + ry) carries a line of any type (EDGE_LINES): of the tiles the
//   edge pass listed (the others' flags are 0, and the pass clears the mask first).
// CLASSES_MASK_INTERIOR: the same, the interior lines' coverage counted as ink too.
// CLASSES_MASK_OBJECT: every texel, from the object-space lines' coverage: the contour pass's
//   and the interior lines'.
// CLASSES_RUNS: one invocation per row of the mask: the runs of consecutive blocks with an
//   inked pixel at most `radius` pixels away in x and in y (radius <= LINE_MASK_HEIGHT, so the
//   3 x 3 blocks around a block hold every such pixel), appended to the runs buffer and counted
//   in its indirect draw. The composite draws them into the stencil, then the full composite
//   there and the cheaper classes elsewhere.
#include "shared.h"

layout(local_size_x = CLASSES_GROUP_SIZE, local_size_y = CLASSES_GROUP_SIZE) in;
layout(constant_id = 0) const uint MODE = CLASSES_MASK;

layout(set = 0, binding = 0, r32ui) uniform readonly uimage2D edges;
layout(set = 0, binding = 1, r32ui) uniform uimage2D mask;
// A VkDrawIndirectCommand (6 vertices, `instances` runs), then the runs: x0 | x1 << 16 (mask
// texels, x1 past the last), and the row.
// The interior lines' coverage (glsl/interior.frag), read by CLASSES_MASK_INTERIOR.
layout(set = 0, binding = 4, rgba8) uniform readonly image2D interior;
// The contour pass's coverage (glsl/contour.frag), read by CLASSES_MASK_OBJECT.
layout(set = 0, binding = 5, rgba8) uniform readonly image2D contours;
layout(set = 0, binding = 2, std430) buffer Runs {
    uint vertices;
    uint instances;
    uint first_vertex;
    uint first_instance;
    uvec2 runs[];
};
layout(push_constant) uniform Push { uint radius; };
#define EDGE_TILES_BINDING 3
#include "edge_tiles.glsl"

// The three mask texels of column x around `row`, the rows within `radius` of the row's
// block kept from the texels above and below, ORed (0 outside the mask).
uint column(int x, int row, ivec2 size, uint above, uint below) {
    if (x < 0 || x >= size.x) {
        return 0u;
    }
    uint up = row > 0 ? imageLoad(mask, ivec2(x, max(row - 1, 0))).r : 0u;
    uint at = imageLoad(mask, ivec2(x, row)).r;
    uint down = row + 1 < size.y ? imageLoad(mask, ivec2(x, min(row + 1, size.y - 1))).r : 0u;
    return (up & above) | at | (down & below);
}

void main() {
    if (MODE == CLASSES_MASK || MODE == CLASSES_MASK_INTERIOR || MODE == CLASSES_MASK_OBJECT) {
        bool object = MODE == CLASSES_MASK_OBJECT;
        ivec2 texel = object ? ivec2(gl_GlobalInvocationID.xy) : listed_mask_texel();
        ivec2 size = imageSize(mask);
        if (texel.x < 0 || any(greaterThanEqual(texel, size))) {
            return;
        }
        ivec2 extent = imageSize(edges);
        uint bits = 0u;
        for (int ry = 0; ry < LINE_MASK_HEIGHT; ++ry) {
            for (int rx = 0; rx < LINE_MASK_WIDTH; ++rx) {
                ivec2 q = texel * ivec2(LINE_MASK_WIDTH, LINE_MASK_HEIGHT) + ivec2(rx, ry);
                bool inside = all(lessThan(q, extent));
                bool line = false;
                if (object) {
                    ivec2 p = min(q, extent - 1);
                    line = inside && (any(greaterThan(imageLoad(contours, p), vec4(0.0)))
                                      || any(greaterThan(imageLoad(interior, p).rgb, vec3(0.0))));
                } else {
                    line = inside && (imageLoad(edges, min(q, extent - 1)).r & EDGE_LINES) != 0u;
                }
                if (MODE == CLASSES_MASK_INTERIOR && inside && !line) {
                    line = any(greaterThan(imageLoad(interior, min(q, extent - 1)).rgb, vec3(0.0)));
                }
                bits |= line ? 1u << uint(ry * LINE_MASK_WIDTH + rx) : 0u;
            }
        }
        imageStore(mask, texel, uvec4(bits));
        return;
    }
    int row = int(gl_WorkGroupID.x) * CLASSES_ROWS_PER_GROUP + int(gl_LocalInvocationIndex);
    ivec2 size = imageSize(mask);
    if (row >= size.y) {
        return;
    }
    // A texel's byte ry is its pixel row ry; bit rx of each byte its column rx.
    uint r = clamp(radius, 1u, uint(LINE_MASK_HEIGHT));
    uint above = 0xFFFFFFFFu << (8u * (4u - r));
    uint below = r >= 4u ? 0xFFFFFFFFu : (1u << (8u * r)) - 1u;
    uint left = ((0xFFu << (8u - r)) & 0xFFu) * 0x01010101u;
    uint right = ((1u << r) - 1u) * 0x01010101u;
    uint previous = 0u;
    uint current = column(0, row, size, above, below);
    int start = -1;
    for (int x = 0; x < size.x; ++x) {
        uint next = column(x + 1, row, size, above, below);
        bool near = ((previous & left) | current | (next & right)) != 0u;
        int end = near ? -1 : x;
        if (near && start < 0) {
            start = x;
        }
        if (!near && start >= 0) {
            uint i = atomicAdd(instances, 1u);
            if (i < runs.length()) {
                runs[i] = uvec2(uint(start) | (uint(end) << 16), uint(row));
            }
            start = -1;
        }
        previous = current;
        current = next;
    }
    if (start >= 0) {
        uint i = atomicAdd(instances, 1u);
        if (i < runs.length()) {
            runs[i] = uvec2(uint(start) | (uint(size.x) << 16), uint(row));
        }
    }
}
