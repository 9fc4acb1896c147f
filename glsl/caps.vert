#version 460
#extension GL_GOOGLE_include_directive : require
// The test of a holed mesh's caps (src/passes/gbuffer.rs): their triangles, in world
// coordinates (a mesh drawn once), transformed as gbuffer_vert.glsl transforms the mesh's own
// vertices, so that a cap's rim lands where the mesh's does.
#include "shared.h"

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };

layout(location = 0) in vec3 in_position;

void main() {
    vec4 position = frame.view * vec4(in_position, 1.0);
    gl_Position = frame.proj * position;
}
