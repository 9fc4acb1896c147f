#version 460
#extension GL_GOOGLE_include_directive : require
#define TEXTURED 1
#define COLOURED 1
#include "shared.h"
#include "gbuffer_frag.glsl"
