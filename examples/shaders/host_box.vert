#version 460
// The embed example's host: a box (the unit cube [-1, 1]^3 under `clip_from_box`), with no
// vertex buffer, each face a shade of the box's colour.

layout(push_constant) uniform Push {
    mat4 clip_from_box;
    vec4 color;
} push;

layout(location = 0) flat out vec3 out_color;

// The 6 faces (+x, -x, +y, -y, +z, -z), each two triangles of its 4 corners.
const vec3 NORMALS[6] = vec3[](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0),
    vec3(0, 0, 1), vec3(0, 0, -1));
const float SHADES[6] = float[](0.85, 0.6, 1.0, 0.5, 0.75, 0.65);
const vec2 CORNERS[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1),
    vec2(-1, 1));

void main() {
    int face = gl_VertexIndex / 6;
    vec3 n = NORMALS[face];
    // Two axes across the face.
    vec3 u = abs(n.x) > 0.5 ? vec3(0, 1, 0) : vec3(1, 0, 0);
    vec3 v = cross(n, u);
    vec2 c = CORNERS[gl_VertexIndex % 6];
    vec3 position = n + c.x * u + c.y * v;
    out_color = push.color.rgb * SHADES[face];
    gl_Position = push.clip_from_box * vec4(position, 1.0);
}
