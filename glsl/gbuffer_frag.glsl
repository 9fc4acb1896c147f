// The G-buffer's fragment shader, included by gbuffer.frag and its variants, which define what
// their draws read (src/passes/gbuffer.rs DrawFeatures): TEXTURED, the material's textures;
// COLOURED, the vertex colours. A variant without them has no code that reads them: with the
// reads dead behind specialisation constants, lavapipe's pass took 1.6 times as long.

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 1, binding = 0) uniform sampler2D diffuse_texture;  // sRGB format: decoded here
layout(set = 1, binding = 1) uniform sampler2D ambient_texture;  // UNORM: linear data
layout(push_constant) uniform Push { MaterialUniforms material; };

#include "common.glsl"

// What gbuffer_vert.glsl interpolates: three slots, not six (a CPU driver's draw stage pays per
// slot and triangle).
layout(location = 0) in vec4 in_position_kv;  // view-space position, k_v
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_own_normal;
layout(location = 3) in vec2 in_uv;
layout(location = 4) in vec3 in_color;

// The G-buffer, packed; src/passes/gbuffer.rs documents the layout.
layout(location = 0) out uint out_shading;  // shading normal, k_v
layout(location = 1) out uint out_lines;    // facet normal, material id, n.v < 0
layout(location = 2) out float out_depth;   // linear view depth
layout(location = 3) out vec4 out_paint;    // sqrt(c_d), the ambient texture's factor

void main() {
    vec3 position = in_position_kv.xyz;
    // The triangle's plane from screen-space derivatives of the view-space position: exact for
    // a planar triangle whatever the vertex normals say, and it always faces the viewer
    // (x right, y down on screen).
    // Each derivative is scaled by its largest component first, so that the cross product's
    // square fits a float for models of any size (1e-30 to 1e30). No normal is normalised here:
    // the octahedral encoding divides by its own norm.
    vec3 dy = dFdy(position);
    vec3 dx = dFdx(position);
    dy /= max(max(abs(dy.x), abs(dy.y)), max(abs(dy.z), 1e-37));
    dx /= max(max(abs(dx.x), abs(dx.y)), max(abs(dx.z), 1e-37));
    vec3 facet = cross(dy, dx);
    facet = dot(facet, facet) > 0.0 ? facet : vec3(0.0, 0.0, 1.0);

    vec3 normal = dot(in_normal, in_normal) > 0.0 ? in_normal : facet;
    // The back of an open surface is lit as its front.
    if (!gl_FrontFacing) {
        normal = -normal;
    }
    // The silhouette test's n·v, from the mesh's own normal (smoothing does not move lines),
    // oriented as the shading normal is; only its sign is kept.
    vec3 own = dot(in_own_normal, in_own_normal) > 0.0 ? in_own_normal : facet;
    own = gl_FrontFacing ? own : -own;
    // The view vector: from the eye to the point in perspective, along -z in parallel.
    vec3 from_eye = frame.orthographic > 0.5 ? vec3(0.0, 0.0, -1.0) : position;
    bool faces_away = dot(own, from_eye) > 0.0;

    // t(uv): the material's scalar m.k_a multiplies it in the shading pass (the material
    // table), so that the G-buffer's 8 bits hold every 8-bit texel exactly.
    float reflectance = 1.0;
    vec3 diffuse = material.diffuse.rgb;
#ifdef COLOURED
    diffuse *= in_color;
#endif
#ifdef TEXTURED
    if (material.has_ambient_texture != 0u) {
        reflectance = dot(texture(ambient_texture, in_uv).rgb, LUMA);
    }
    if (material.has_diffuse_texture != 0u) {
        diffuse *= texture(diffuse_texture, in_uv).rgb;
    }
#endif

    out_shading = pack_shading(normal, in_position_kv.w);
    out_lines = pack_lines(facet, material.index, faces_away);
    out_depth = -position.z;
    out_paint = pack_paint(diffuse, reflectance);
}
