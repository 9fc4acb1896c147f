#version 460
#extension GL_GOOGLE_include_directive : require
// The silk ground (SPEC section 5), made once for a size and a style rather than every frame:
// per pixel the weave's brightness, the ageing's depth and the water line's wander, packed in
// one R32_UINT texel (GROUND_* in shared.h; glsl/composite.frag unpacks them). All three depend
// only on the pixel, the output size and the style's silk.
#include "shared.h"

layout(local_size_x = GROUND_GROUP_SIZE, local_size_y = GROUND_GROUP_SIZE) in;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform writeonly uimage2D ground;

// A hash of a 2D lattice point in [0, 1) (integer arithmetic: the same on every driver).
float hash(vec2 p) {
    uvec2 q = uvec2(ivec2(p) + 32768);
    uint h = q.x * 0x8da6b343u ^ q.y * 0xd8163841u;
    h = (h ^ (h >> 15)) * 0x2c1b3c6du;
    h = (h ^ (h >> 12)) * 0x297a2d39u;
    return float(h >> 8) / 16777216.0;
}

// Smooth value noise: hashes on the integer lattice, blended with a smoothstep.
float value_noise(vec2 p) {
    vec2 i = floor(p);
    vec2 f = p - i;
    f = f * f * (3.0 - 2.0 * f);
    float a = mix(hash(i), hash(i + vec2(1.0, 0.0)), f.x);
    float b = mix(hash(i + vec2(0.0, 1.0)), hash(i + vec2(1.0, 1.0)), f.x);
    return mix(a, b, f.y);
}

// Ageing: how deep the warm tea-brown tint (GROUND_AGED_TINT) is, mottled over the canvas in
// clouds of several sizes and deepest towards the margins, as old silk browns unevenly where
// it was handled and hung.
float ageing(vec2 pixel) {
    vec2 p = pixel / frame.extent.y;
    float clouds = 0.0;
    float weight = 0.5;
    for (int octave = 0; octave < 4; ++octave) {
        clouds += weight * value_noise(p * (3.0 * exp2(float(octave))) + float(octave) * 17.0);
        weight *= 0.5;
    }
    clouds = clamp((clouds / 0.9375 - 0.3) / 0.6, 0.0, 1.0);
    // Distance to the nearest margin, in units of the short side.
    vec2 edge = min(pixel, frame.extent - pixel) / min(frame.extent.x, frame.extent.y);
    float margin = 1.0 - smoothstep(0.0, 0.22, min(edge.x, edge.y));
    return frame.silk.w * clamp(0.25 + 0.55 * clouds + 0.45 * margin * margin, 0.0, 1.0);
}

// A thread coordinate of the weave at `along_across`: x the position across the threads, in
// threads (its integer part names the thread), y along them, in threads. The density drifts
// over the canvas and the threads bow, together with their neighbours (the noise is smooth
// across them), by `irregular`.
float thread_coordinate(vec2 along_across, float irregular, float seed) {
    float u = along_across.x;
    float v = along_across.y;
    return u + irregular * (3.0 * value_noise(vec2(u / 40.0, v / 160.0 + seed))
                            + 0.8 * value_noise(vec2(u / 11.0 + 3.0, v / 55.0 + seed)));
}

// The silk's brightness at a point before the contrast, from its place in the weave `c` (in
// threads, across the warp and across the weft, thread_coordinate's) and along it `t`: a plain
// weave of warp (vertical) and weft (horizontal) threads, each brightest at its centre, the
// thread on top alternating cell by cell; slub makes each thread's thickness wander along its
// length, and a few threads (irregularity) are thicker and of their own tone all along.
float weave_at(vec2 c, vec2 t) {
    float slub = frame.silk.z;
    float irregular = frame.silk_weave.x;
    vec2 cell = floor(c);
    vec2 f = c - cell;
    // One thread in twenty at irregularity 0.5 (one in ten at 1) is a thick one.
    float thick_x = step(1.0 - 0.1 * irregular, hash(vec2(cell.x, 23.0)));
    float thick_y = step(1.0 - 0.1 * irregular, hash(vec2(29.0, cell.y)));
    float warp_width = 0.78 + 0.2 * thick_x - slub * 0.4 * value_noise(vec2(cell.x * 17.0, t.y * 0.11));
    float weft_width = 0.78 + 0.2 * thick_y - slub * 0.4 * value_noise(vec2(t.x * 0.11, cell.y * 17.0 + 5.0));
    float warp = clamp(1.0 - abs(f.x - 0.5) * 2.0 / warp_width, 0.0, 1.0);
    float weft = clamp(1.0 - abs(f.y - 0.5) * 2.0 / weft_width, 0.0, 1.0);
    bool warp_on_top = mod(cell.x + cell.y, 2.0) < 1.0;
    float top = warp_on_top ? warp : weft;
    float under = warp_on_top ? weft : warp;
    float weave = max(sqrt(top), 0.55 * sqrt(under));
    // Each thread's own faint tone (old silk is streaked along the warp), the thick ones more.
    float tone_x = (hash(vec2(cell.x, 7.0)) - 0.5) * (0.25 + 0.5 * thick_x);
    float tone_y = (hash(vec2(11.0, cell.y)) - 0.5) * (0.2 + 0.5 * thick_y);
    return (weave - 0.75) * 2.0 + (warp_on_top ? tone_x : tone_y) + 0.5 * tone_x;
}

// The silk's brightness at a pixel, to multiply the ground (or the pigment glazed over it):
// the weave averaged over four points of the pixel (a rotated grid; the threads' drift, which
// changes over tens of threads, taken once at its centre), its contrast fading out from 2 px a
// thread down to 1 px, where it would alias.
float weave_brightness(vec2 pixel) {
    const vec2 points[4] = vec2[](vec2(0.125, 0.375), vec2(0.375, -0.125), vec2(-0.125, -0.375),
                                  vec2(-0.375, 0.125));
    float per_pixel = frame.silk.x;
    float irregular = frame.silk_weave.x;
    vec2 t = pixel * per_pixel;
    vec2 drift = vec2(thread_coordinate(t.xy, irregular, 0.0), thread_coordinate(t.yx, irregular, 9.0)) - t;
    float sum = 0.0;
    for (int i = 0; i < 4; ++i) {
        vec2 at = t + points[i] * per_pixel;
        sum += weave_at(at + drift, at);
    }
    float contrast = frame.silk.y * clamp(1.0 / per_pixel - 1.0, 0.0, 1.0);
    return 1.0 + contrast * 0.25 * sum;
}

// Stains: a few soft blots of the ageing's tint, each with a slightly deeper rim where the
// water that made it dried (a tide line), fixed to the canvas at the scale of its height.
float stains(vec2 pixel) {
    vec2 p = pixel / frame.extent.y;
    float n = 0.6 * value_noise(p * 2.3 + 41.0) + 0.28 * value_noise(p * 5.1 + 13.0)
        + 0.12 * value_noise(p * 13.0 + 5.0);
    float blot = smoothstep(0.6, 0.72, n);
    float rim = smoothstep(0.6, 0.62, n) * (1.0 - smoothstep(0.62, 0.65, n));
    return frame.silk_weave.y * (0.4 * blot + 0.2 * rim);
}

void main() {
    ivec2 texel = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(texel, ivec2(frame.extent)))) {
        return;
    }
    vec2 pixel = vec2(texel) + 0.5;
    // Without a weave (no threads), plain: brightness 1, no ageing.
    bool weave = frame.silk.x > 0.0;
    float brightness = weave ? weave_brightness(pixel) : 1.0;
    float age = weave ? ageing(pixel) + stains(pixel) : 0.0;
    // The water line's width wanders along the line: noise fixed to the canvas, ~40 px at
    // 1080 p.
    float wander = value_noise(pixel * (27.0 / frame.extent.y)) * 2.0 - 1.0;
    uint packed = uint(round(clamp(brightness / GROUND_BRIGHTNESS_MAX, 0.0, 1.0) * 4095.0))
        | uint(round(clamp(age, 0.0, 1.0) * 1023.0)) << 12
        | uint(round(clamp(wander * 0.5 + 0.5, 0.0, 1.0) * 1023.0)) << 22;
    imageStore(ground, texel, uvec4(packed));
}
