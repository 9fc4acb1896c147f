#version 460
// The G-buffer pass's test of holed meshes' caps (src/passes/gbuffer.rs): each tested draw's
// indirect draw of its back faces gets one instance where its occlusion query counted a sample
// of a cap in front of the mesh's fronts, and none where it counted none.

layout(local_size_x = 64) in;

// The indirect draws (VkDrawIndexedIndirectCommand: index count, instance count, first index,
// vertex offset, first instance), then the queries' counts.
layout(set = 0, binding = 0, std430) buffer Words { uint words[]; };

layout(push_constant) uniform Push {
    uint count;    // tested draws
    uint samples;  // where the counts start, in words
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < count) {
        words[i * 5u + 1u] = words[samples + i] != 0u ? 1u : 0u;
    }
}
