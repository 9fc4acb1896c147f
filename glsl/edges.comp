#version 460
#extension GL_GOOGLE_include_directive : require
// The edge-detection pass's tile list (src/passes/edges.rs): one invocation per tile of
// EDGE_GROUP_SIZE x EDGE_GROUP_SIZE pixels of the area the model's pixels lie in; the tiles with
// a pixel of the model are appended to `tiles` and counted in its indirect dispatch, for the
// passes after it that work on the model's tiles (the speck filter, the distance field, the
// composite's classes). The flags themselves are glsl/edges.frag's.
#include "shared.h"

layout(local_size_x = EDGE_GROUP_SIZE, local_size_y = EDGE_GROUP_SIZE) in;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D gbuffer_lines;
layout(set = 0, binding = 2, r32f) uniform readonly image2D gbuffer_view_depth;
// The tile list (EDGE_TILES_HEADER in glsl/shared.h).
layout(set = 0, binding = 4, std430) buffer Tiles {
    uint groups_x;
    uint groups_y;
    uint groups_z;
    uint pad;
    uint mask_groups_x;
    uint mask_groups_y;
    uint mask_groups_z;
    uint mask_pad;
    uint tiles[];
};

// The first tile of those the dispatch looks at (the model lies within them).
layout(push_constant) uniform Push { uvec2 first_tile; };

#include "common.glsl"

// Lists the tile of `tile` if a pixel of it shows the model.
void list_tile(ivec2 tile) {
    ivec2 size = ivec2(frame.extent);
    ivec2 first = tile * EDGE_GROUP_SIZE;
    if (any(greaterThanEqual(first, size))) {
        return;
    }
    bool covered = false;
    for (int y = 0; y < EDGE_GROUP_SIZE; ++y) {
        for (int x = 0; x < EDGE_GROUP_SIZE; ++x) {
            ivec2 q = min(first + ivec2(x, y), size - 1);
            covered = covered || imageLoad(gbuffer_view_depth, q).x > 0.0;
        }
    }
    if (covered) {
        uint i = atomicAdd(groups_x, 1u);
        if (i < tiles.length()) {
            tiles[i] = uint(tile.x) | (uint(tile.y) << 16);
        }
        if (i % uint(EDGE_TILES_PER_MASK_GROUP) == 0u) {
            atomicAdd(mask_groups_x, 1u);
        }
    }
}

void main() {
    list_tile(ivec2(gl_GlobalInvocationID.xy + first_tile));
}
