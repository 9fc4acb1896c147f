#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(push_constant) uniform Push { MaterialUniforms material; };

#include "common.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in float in_curvature;
layout(location = 4) in vec4 in_color;       // sRGB-encoded, multiplies c_d
// The shading field (src/smoothing.rs): the shading normal and curvature smoothed by the
// style's shading.smoothing; read when frame.smoothed is 1, the vertex's own normal and
// curvature otherwise. The silhouette test reads the vertex's own normal either way.
layout(location = 5) in vec4 in_shading;

layout(location = 0) out vec3 out_position;  // view space
layout(location = 1) out vec3 out_normal;    // view space, not normalised
layout(location = 2) out vec2 out_uv;
layout(location = 3) out float out_curvature_weight;
layout(location = 4) out vec3 out_color;     // linear
layout(location = 5) out vec3 out_own_normal; // view space, not normalised: the silhouette's

void main() {
    vec4 position = frame.view * vec4(in_position, 1.0);
    out_position = position.xyz;
    // The view matrix is rigid, so its upper 3x3 maps normals too.
    vec4 field = frame.smoothed > 0.5 ? in_shading : vec4(in_normal, in_curvature);
    out_normal = mat3(frame.view) * field.xyz;
    out_own_normal = mat3(frame.view) * in_normal;
    out_uv = in_uv;
    out_color = srgb_to_linear(in_color.rgb);
    // k_v in [1 - strength, 1]: only concave curvature (negative H) darkens.
    float concavity = clamp(-field.w / CURVATURE_SATURATION, 0.0, 1.0);
    out_curvature_weight = 1.0 - frame.curvature_strength * concavity;
    gl_Position = frame.proj * position;
}
