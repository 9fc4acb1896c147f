#version 460
#extension GL_GOOGLE_include_directive : require
// The interior-line pass's per-frame stage: the suggestive contours of every triangle (SPEC §5,
// "Interior lines"; DeCarlo et al. 2003, 2004), as src/scene/curvature.rs's
// suggestive_segments finds them: where the radial curvature κ_r crosses zero on a triangle
// seen from the front, with its derivative along the view (over n·v) above the threshold at
// one end at least, appended after the upload's ridges and valleys and counted into the
// indirect draw.
#include "shared.h"

layout(local_size_x = INTERIOR_GROUP_SIZE) in;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

#define INTERIOR_SEGMENTS_ACCESS writeonly
#include "interior_records.glsl"
layout(set = 1, binding = 3, std430) buffer Draw {
    uint vertex_count;
    uint instance_count;
    uint first_vertex;
    uint first_instance;
} draw;

layout(push_constant) uniform Push { uint triangle_count; };

// curvature::radial: (n·v, κ_r sin²θ, the test's numerator, its denominator) of a vertex for
// an eye at `eye` (in parallel the direction to it).
vec4 radial(InteriorVertex vertex, vec3 eye) {
    vec3 p = vertex.position_kmax.xyz;
    vec3 n = vertex.normal_kmin.xyz;
    vec3 e1 = vertex.dir_max.xyz;
    vec3 e2 = cross(n, e1);
    float k_max = vertex.position_kmax.w;
    float k_min = vertex.normal_kmin.w;
    vec4 c = vertex.dcurv;
    vec3 v = frame.orthographic > 0.5 ? eye : normalize(eye - p);
    float ndotv = dot(n, v);
    float u = dot(v, e1);
    float w = dot(v, e2);
    float u2 = u * u;
    float w2 = w * w;
    float kr = k_max * u2 + k_min * w2;
    float num = 0.0;
    if (u2 + w2 >= 1e-12) {
        float csc2 = 1.0 / (u2 + w2);
        num = u2 * (u * c.x + 3.0 * w * c.y) + w2 * (3.0 * u * c.z + w * c.w);
        num *= csc2;
        float tr = (k_min - k_max) * u * w * csc2;
        num -= 2.0 * ndotv * tr * tr;
    }
    return vec4(ndotv, kr, num, ndotv);
}

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint index = group * INTERIOR_GROUP_SIZE + gl_LocalInvocationID.x;
    if (index >= triangle_count) {
        return;
    }
    uvec4 t = triangles[index];
    vec3 eye = frame.orthographic > 0.5 ? transpose(mat3(frame.view)) * vec3(0.0, 0.0, 1.0)
                                        : -(transpose(mat3(frame.view)) * frame.view[3].xyz);
    InteriorVertex corners[3] = InteriorVertex[](vertices[t.x], vertices[t.y], vertices[t.z]);
    vec4 r[3];
    for (int i = 0; i < 3; ++i) {
        r[i] = radial(corners[i], eye);
    }
    if (min(r[0].x, min(r[1].x, r[2].x)) <= 0.0) {
        return;
    }
    vec3 ends[2];
    float strength[2];
    int crossings = 0;
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        if (r[i].y * r[j].y < 0.0) {
            float w = r[i].y / (r[i].y - r[j].y);
            if (crossings < 2) {
                ends[crossings] = mix(corners[i].position_kmax.xyz, corners[j].position_kmax.xyz, w);
                float num = mix(r[i].z, r[j].z, w);
                float den = mix(r[i].w, r[j].w, w);
                strength[crossings] = den > 0.0 ? num / den : 0.0;
            }
            crossings += 1;
        }
    }
    if (crossings != 2 || max(strength[0], strength[1]) < frame.interior_params.x) {
        return;
    }
    vec4 pa = frame.proj * (frame.view * vec4(ends[0], 1.0));
    vec4 pb = frame.proj * (frame.view * vec4(ends[1], 1.0));
    if ((pa.z < 0.0 && pb.z < 0.0) || (pa.z > pa.w && pb.z > pb.w)) {
        return;
    }
    uint slot = atomicAdd(draw.instance_count, 1u);
    segments[slot].a = vec4(ends[0], strength[0]);
    segments[slot].b = vec4(ends[1], strength[1]);
    segments[slot].info = uvec4(index, INTERIOR_SUGGESTIVE, 0u, 0u);
}
