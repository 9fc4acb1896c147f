// The G-buffer's vertex shader, included by gbuffer.vert (meshes drawn once, in world
// coordinates) and gbuffer_instanced.vert (INSTANCED: meshes drawn at their instances).

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(push_constant) uniform Push { MaterialUniforms material; };

#include "common.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in float in_curvature;
layout(location = 4) in vec4 in_color;       // sRGB-encoded, multiplies c_d
// The shading field (src/scene/smoothing.rs): the shading normal and curvature smoothed by the
// style's shading.smoothing; read when frame.smoothed is 1, the vertex's own normal and
// curvature otherwise. The silhouette test reads the vertex's own normal either way.
layout(location = 5) in vec4 in_shading;
#ifdef INSTANCED
// The instance (InstanceData of src/gpu/types.rs): the rows of the affine matrix world <- mesh,
// then those of the matrix that takes the mesh's normals to the world's.
layout(location = 6) in vec4 in_model_x;
layout(location = 7) in vec4 in_model_y;
layout(location = 8) in vec4 in_model_z;
layout(location = 9) in vec4 in_normal_x;
layout(location = 10) in vec4 in_normal_y;
layout(location = 11) in vec4 in_normal_z;
#endif

// Packed into as few slots as they fit: a CPU driver's draw stage pays per slot and triangle.
layout(location = 0) out vec4 out_position_kv;  // view-space position, k_v
layout(location = 1) out vec3 out_normal;       // view space, not normalised
layout(location = 2) out vec3 out_own_normal;   // view space, not normalised: the silhouette's
layout(location = 3) out vec2 out_uv;
layout(location = 4) out vec3 out_color;        // linear

void main() {
    vec4 field = frame.smoothed > 0.5 ? in_shading : vec4(in_normal, in_curvature);
#ifdef INSTANCED
    vec4 mesh_position = vec4(in_position, 1.0);
    vec3 world = vec3(dot(in_model_x, mesh_position), dot(in_model_y, mesh_position),
                      dot(in_model_z, mesh_position));
    mat3 normals = transpose(mat3(in_normal_x.xyz, in_normal_y.xyz, in_normal_z.xyz));
    vec3 normal = normals * field.xyz;
    vec3 own_normal = normals * in_normal;
#else
    vec3 world = in_position;
    vec3 normal = field.xyz;
    vec3 own_normal = in_normal;
#endif
    vec4 position = frame.view * vec4(world, 1.0);
    // k_v in [1 - strength, 1]: only concave curvature (negative H) darkens.
    float concavity = clamp(-field.w / CURVATURE_SATURATION, 0.0, 1.0);
    out_position_kv = vec4(position.xyz, 1.0 - frame.curvature_strength * concavity);
    // The view matrix is rigid, so its upper 3x3 maps normals too.
    out_normal = mat3(frame.view) * normal;
    out_own_normal = mat3(frame.view) * own_normal;
    out_uv = in_uv;
    out_color = srgb_to_linear(in_color.rgb);
    gl_Position = frame.proj * position;
}
