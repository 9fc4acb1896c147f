// What the draw stage of an object-space line pass needs of a line, set up once a line by the
// pass's SETUP dispatch (a compute stage runs on every core of a CPU driver, a vertex shader on
// one, six times a line) and read by its six vertices (glsl/contour.vert, glsl/interior.vert):
// six texels a line, of the first LINE_SETUP_CAPACITY lines (the vertices of a line beyond set
// it up themselves, with the same function). Define LINE_SETUP_BINDING (set 1) and, in the
// stage that writes it, LINE_SETUP_WRITE before including it.

#ifndef GONGBI_LINE_SETUP_GLSL
#define GONGBI_LINE_SETUP_GLSL

struct LineSetup {
    vec4 segment;  // the projected ends, pixels (on the stroke's smoothed path)
    vec4 line;     // x, y: 1 / view depth at the ends (the depth in parallel); z, w: the widths
                   // there, px (both 0: nothing to draw)
    vec4 a;        // the line's triangles, view space (xyz), and three values of the pass's own
    vec4 b;        // (w)
    vec4 c0;
    vec4 c1;       // xyz; w: the pass's bits (floatBitsToUint)
};

#ifdef LINE_SETUP_WRITE
layout(set = 1, binding = LINE_SETUP_BINDING, rgba32ui) uniform writeonly uimageBuffer line_setups;

void store_setup(uint i, LineSetup s) {
    int t = int(6u * i);
    imageStore(line_setups, t, floatBitsToUint(s.segment));
    imageStore(line_setups, t + 1, floatBitsToUint(s.line));
    imageStore(line_setups, t + 2, floatBitsToUint(s.a));
    imageStore(line_setups, t + 3, floatBitsToUint(s.b));
    imageStore(line_setups, t + 4, floatBitsToUint(s.c0));
    imageStore(line_setups, t + 5, floatBitsToUint(s.c1));
}
#else
layout(set = 1, binding = LINE_SETUP_BINDING, rgba32ui) uniform readonly uimageBuffer line_setups;

LineSetup load_setup(uint i) {
    int t = int(6u * i);
    return LineSetup(uintBitsToFloat(imageLoad(line_setups, t)),
                     uintBitsToFloat(imageLoad(line_setups, t + 1)),
                     uintBitsToFloat(imageLoad(line_setups, t + 2)),
                     uintBitsToFloat(imageLoad(line_setups, t + 3)),
                     uintBitsToFloat(imageLoad(line_setups, t + 4)),
                     uintBitsToFloat(imageLoad(line_setups, t + 5)));
}
#endif

#endif
