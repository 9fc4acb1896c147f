#version 460
// The benchmark's baseline: a plain Lambert forward pass (src/check/baseline.rs).

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 light;
    vec4 color;
};

layout(location = 0) in vec3 in_normal;
layout(location = 0) out vec4 out_color;

void main() {
    float lambert = max(dot(normalize(in_normal), light.xyz), 0.0);
    out_color = vec4(color.rgb * (0.15 + 0.85 * lambert), 1.0);
}
