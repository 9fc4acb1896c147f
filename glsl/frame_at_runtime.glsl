// The frame's uniforms (set 0, binding 0) for compute kernels that branch on them, read at an
// index the compiler cannot fold (a dispatch's z is always 1). lavapipe before Mesa 23.1 inlines
// a uniform buffer's values that feed branches into a new compute shader at every dispatch,
// compiles it and never frees it: for the line culls that was a compile and 0.5-1 MB a frame
// (tests/lifecycle.rs). A non-constant offset is not inlined; the reads stay uniform loads.
// Needs shared.h before it.
layout(set = 0, binding = 0) uniform Frame { FrameUniforms frames[1]; };
#define frame frames[gl_NumWorkGroups.z - 1u]
