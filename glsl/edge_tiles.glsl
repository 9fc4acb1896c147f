// The edge pass's tile list (EDGE_TILES_HEADER in glsl/shared.h) as a line-mask dispatch reads
// it: `tile_count` tiles of EDGE_GROUP_SIZE x EDGE_GROUP_SIZE pixels, each two mask texels.
// Declares the buffer at binding EDGE_TILES_BINDING of set 0.
layout(set = 0, binding = EDGE_TILES_BINDING, std430) readonly buffer EdgeTiles {
    uint tile_count;
    uint edge_tiles_header[EDGE_TILES_HEADER - 1];
    uint edge_tiles[];
};

// The mask texel this invocation of a dispatch over the listed tiles makes (one workgroup per
// EDGE_TILES_PER_MASK_GROUP tiles), or -1 past the last tile.
ivec2 listed_mask_texel() {
    uint g = gl_WorkGroupID.x * gl_WorkGroupSize.x * gl_WorkGroupSize.y + gl_LocalInvocationIndex;
    uint t = g >> 1;
    if (t >= tile_count) {
        return ivec2(-1);
    }
    uint tile = edge_tiles[t];
    return ivec2(tile & 0xFFFFu, (tile >> 16) * 2u + (g & 1u));
}
