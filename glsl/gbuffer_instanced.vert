#version 460
#extension GL_GOOGLE_include_directive : require
#define INSTANCED 1
#include "shared.h"
#include "gbuffer_vert.glsl"
