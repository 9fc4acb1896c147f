#version 460
// The benchmark's baseline: a plain Lambert forward pass (src/check/baseline.rs).

layout(push_constant) uniform Push {
    mat4 view_proj;
    vec4 light;   // xyz: unit direction towards the light, world space
    vec4 color;   // rgb: the material's diffuse colour
};

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(location = 0) out vec3 out_normal;

void main() {
    out_normal = in_normal;
    gl_Position = view_proj * vec4(in_position, 1.0);
}
