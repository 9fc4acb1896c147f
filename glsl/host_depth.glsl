// The host's depth buffer (src/passes/host_depth.rs): the depth rows of the host's projection
// and of gongbi's own, over gongbi's view space. A projection's depth at view z is
// d = (A z + B) / (C z + D) (Vulkan clip space, depth 0..1, standard or reversed).

layout(push_constant) uniform HostDepthMap {
    vec4 host;      // A, B, C, D: the host's clip-from-gongbi's-view depth and w rows
    vec4 host_far;  // x: the host's depth where nothing is drawn (1, or 0 reversed); y: 1, or -1 reversed
    vec4 ours;      // A, B, C, D: gongbi's own projection's
} map;

// A projection's depth at view z.
float depth_at(vec4 m, float z) {
    return (m.x * z + m.y) / (m.z * z + m.w);
}

// The view z at which a projection's depth is d.
float view_z_at(vec4 m, float d) {
    return (m.y - d * m.w) / (d * m.z - m.x);
}
