#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 1, binding = 0) uniform sampler2D diffuse_texture;  // sRGB format: decoded here
layout(set = 1, binding = 1) uniform sampler2D ambient_texture;  // UNORM: linear data
layout(push_constant) uniform Push { MaterialUniforms material; };

#include "common.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in float in_curvature_weight;
layout(location = 4) in vec3 in_color;
layout(location = 5) in vec3 in_own_normal;

// The G-buffer; src/passes/gbuffer.rs documents the formats.
layout(location = 0) out vec4 out_normal;   // shading normal, k_v
layout(location = 1) out vec4 out_facet;    // facet normal, material id
layout(location = 2) out vec2 out_surface;  // linear depth, k_a
layout(location = 3) out vec4 out_albedo;   // c_d sRGB-encoded, coverage

void main() {
    // The triangle's plane from screen-space derivatives of the view-space position: exact for
    // a planar triangle whatever the vertex normals say, and it always faces the viewer
    // (x right, y down on screen).
    // Each derivative is scaled by its largest component first, so that the cross product's
    // square fits a float for models of any size (1e-30 to 1e30).
    vec3 dy = dFdy(in_position);
    vec3 dx = dFdx(in_position);
    dy /= max(max(abs(dy.x), abs(dy.y)), max(abs(dy.z), 1e-37));
    dx /= max(max(abs(dx.x), abs(dx.y)), max(abs(dx.z), 1e-37));
    vec3 facet = cross(dy, dx);
    float facet_length = length(facet);
    facet = facet_length > 0.0 ? facet / facet_length : vec3(0.0, 0.0, 1.0);

    vec3 normal = in_normal;
    float normal_length = length(normal);
    normal = normal_length > 0.0 ? normal / normal_length : facet;
    // The back of an open surface is lit as its front.
    if (!gl_FrontFacing) {
        normal = -normal;
    }
    // The silhouette test's n·v, from the mesh's own normal (smoothing does not move lines),
    // oriented as the shading normal is; only its sign is kept (the view vector is -position).
    vec3 own = dot(in_own_normal, in_own_normal) > 0.0 ? in_own_normal : facet;
    own = gl_FrontFacing ? own : -own;
    bool faces_away = dot(own, in_position) > 0.0;

    float reflectance = 1.0;
    if (material.has_ambient_texture != 0u) {
        reflectance = dot(texture(ambient_texture, in_uv).rgb, LUMA);
    }
    float ambient_factor = clamp(material.ambient_factor * reflectance, 0.0, 1.0);

    vec3 diffuse = material.diffuse.rgb * in_color;
    if (material.has_diffuse_texture != 0u) {
        diffuse *= texture(diffuse_texture, in_uv).rgb;
    }

    out_normal = vec4(normal, in_curvature_weight);
    // The sign bit of the material id carries n·v < 0 (-0.0 for material 0).
    float id = float(material.index);
    out_facet = vec4(facet, faces_away ? uintBitsToFloat(floatBitsToUint(id) | 0x80000000u) : id);
    out_surface = vec2(-in_position.z, ambient_factor);
    out_albedo = vec4(linear_to_srgb(diffuse), 1.0);
}
