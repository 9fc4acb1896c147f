#version 460
#extension GL_GOOGLE_include_directive : require
// The composite: the shaded colour over the paper ground into the caller's target, or one of
// the debug views. Debug views write data, not colour: the byte in the output equals
// round(value * 255) whether the target is sRGB or UNORM.
#include "shared.h"

layout(constant_id = 0) const bool TARGET_IS_SRGB = true;
// The view is a specialization constant, not a uniform: CPU drivers execute every arm of a
// switch under a mask, so a uniform switch costs all views at once.
layout(constant_id = 1) const uint VIEW = VIEW_FINAL;
// How far around a pixel the ink coverage looks: ceil(width / 2 + 0.5) - 1 for the widest line.
layout(constant_id = 2) const int INK_RADIUS = 1;
// The painting's layers the style has on (the final view only): SILK_NONE, SILK_WEAVE or
// SILK_IMAGE; the 分染 wash; the 留水线 water line. Off, a layer is compiled out.
layout(constant_id = 3) const uint SILK = SILK_WEAVE;
layout(constant_id = 4) const bool WASH = true;
layout(constant_id = 5) const bool WATER_LINE = true;
// The lines from the contour pass's coverage (lines.method = "object") instead of the edge
// flags.
layout(constant_id = 6) const bool OBJECT_LINES = false;
// GROUND_SILK: the style's ground; GROUND_TRANSPARENT: alpha 0 where neither model nor ink is.
layout(constant_id = 7) const uint GROUND = GROUND_SILK;
// The materials differ: each pixel reads its material's entry of the material table (a gather
// per vec4 on a CPU driver); alike, they are all frame.material.
layout(constant_id = 8) const bool PER_MATERIAL = false;
// How far around a pixel the distance to the nearest line is exact, from the line mask: the
// water line's outer edge, 1 to MAX_WATER_RADIUS. Beyond it the quarter-resolution seeds
// measure it (the wash).
layout(constant_id = 9) const int WATER_RADIUS = 3;
// The pixels this pipeline draws (src/passes/classes.rs): CLASS_ALL any; CLASS_GEOMETRY and
// CLASS_GROUND only the model's or the ground's with no line within the ink's and the water
// line's reach, where the ink and the exact distance are known to be none.
layout(constant_id = 10) const uint CLASS = CLASS_ALL;
// The frame has the host's depth (src/passes/host_depth.rs): where a pixel shows the host's
// surface (a negative view depth), the ink of a line that lies behind that surface is hidden.
layout(constant_id = 11) const bool HOST_DEPTH = false;
// The style draws interior lines (src/passes/interior.rs): their coverage is inked too.
layout(constant_id = 12) const bool INTERIOR_LINES = false;
// The materials' lines differ (ink, width, profile): a line's ink and width are its material's
// entry of the material table (read only near lines), whether or not their painting differs.
layout(constant_id = 13) const bool PER_MATERIAL_LINES = false;
// A wash reaches in proportion to the form (wash.share): the form's widths are read.
layout(constant_id = 14) const bool WASH_FORM = false;
// The stepped shading's (glsl/stepped_shading.glsl; PER_MATERIAL above is its too), which the
// final view's model pixels and the steps view compute here: no pass writes it for them.
layout(constant_id = 15) const uint STEP_INPUT = STEP_INPUT_LIT;
layout(constant_id = 16) const uint POINT_LIGHTS = 0u;
layout(constant_id = 17) const uint DIRECTIONAL_LIGHTS = MAX_DIRECTIONAL_LIGHTS;
layout(constant_id = 18) const uint STEP_LEVELS = MAX_STEP_LEVELS;

// The stencil test that picks the class runs before the shader: a CPU driver skips the
// shader for a block of pixels that all fail it.
layout(early_fragment_tests) in;

layout(set = 0, binding = 0) uniform Frame { FrameUniforms frame; };
layout(set = 0, binding = 1, r32ui) uniform readonly uimage2D gbuffer_shading;
layout(set = 0, binding = 2, r32ui) uniform readonly uimage2D gbuffer_lines;
layout(set = 0, binding = 3, r32f) uniform readonly image2D gbuffer_view_depth;
layout(set = 0, binding = 5, r32ui) uniform readonly uimage2D edges;
// Per 4 x 4 block of pixels, the line pixel nearest its centre, x | y << 16 (NO_SEED: none
// within reach); see glsl/distance.comp.
layout(set = 0, binding = 6, r32ui) uniform readonly uimage2D seeds;
// The style's silk image (sRGB, repeating), or 1 white texel without one.
layout(set = 0, binding = 7) uniform sampler2D silk_image;
// The contour pass's coverage: silhouette, convex crease, concave crease, material boundary
// (see glsl/contour.frag).
layout(set = 0, binding = 8, rgba8) uniform readonly image2D contours;
// How each material is painted: its inks and widths, its wash.
#define MATERIAL_TABLE_BINDING 9
#include "material_table.glsl"
layout(set = 0, binding = 10, rgba8) uniform readonly image2D gbuffer_paint;
// The line mask: a bit a pixel, a texel per 8 x 4 block (glsl/distance.comp).
layout(set = 0, binding = 11, r32ui) uniform readonly uimage2D line_mask;
// The silk ground, made once for the size and the style (glsl/ground.comp).
layout(set = 0, binding = 12, r32ui) uniform readonly uimage2D ground;
// The interior lines' coverage: suggestive contour, ridge, valley (glsl/interior.frag).
layout(set = 0, binding = 14, rgba8) uniform readonly image2D interior;
// The contour pass's inks where the materials differ: rgb the sRGB ink times the coverage, a the
// coverage (glsl/contour.frag).
layout(set = 0, binding = 15, rgba8) uniform readonly image2D contour_inks;
// Per 8 x 8 block of pixels, the local form's width in pixels, a float's bits (0: no line
// within reach; see glsl/distance.comp).
layout(set = 0, binding = 16, r32ui) uniform readonly uimage2D form_widths;

#include "common.glsl"
#include "stepped_shading.glsl"

layout(location = 0) out vec4 out_color;

MaterialStyle material_of(uint m) {
    if (PER_MATERIAL) {
        return material_at(m);
    }
    return frame.material;
}

// Line type k's ink (rgb, linear) and width (a) on material m's pixels.
vec4 ink_of(uint m, int k) {
    if (PER_MATERIAL || PER_MATERIAL_LINES) {
        return material_texel(m, MATERIAL_INK + k);
    }
    return frame.material.ink[k];
}

const uint STEP_COLORS[16] = uint[](STEP_COLOR_0, STEP_COLOR_1, STEP_COLOR_2, STEP_COLOR_3,
    STEP_COLOR_4, STEP_COLOR_5, STEP_COLOR_6, STEP_COLOR_7, STEP_COLOR_8, STEP_COLOR_9,
    STEP_COLOR_10, STEP_COLOR_11, STEP_COLOR_12, STEP_COLOR_13, STEP_COLOR_14, STEP_COLOR_15);

vec3 unpack_srgb(uint rgb) {
    return vec3((rgb >> 16) & 0xFFu, (rgb >> 8) & 0xFFu, rgb & 0xFFu) / 255.0;
}

// The ink of one pixel: each line type's coverage (silhouette, crease, material boundary)
// and colour, and whether the nearest crease is concave.
struct Ink {
    vec3 coverage;
    vec3 interior;  // suggestive contour, ridge, valley (their inks are the style's)
    vec3 silhouette;
    vec3 crease;
    vec3 material;
    bool concave;
};

// Each line type's coverage of this pixel from the distance d to the nearest pixel carrying
// the line (coverage from distance, not a hard mask), with the width and colour of that
// pixel's material. `host`: the depth of the host's surface on this pixel (HOST_DEPTH; 0:
// none), in front of which no line's ink shows unless the line lies within the depth test's
// tolerance of it.
Ink ink_at(ivec2 pixel, float host) {
    Ink ink;
    ink.interior = INTERIOR_LINES ? imageLoad(interior, pixel).rgb : vec3(0.0);
    if (OBJECT_LINES) {
        // Drawn with the style's widths already (0 when off).
        vec4 lines = imageLoad(contours, pixel);
        ink.concave = lines.b > lines.g;
        ink.coverage = vec3(lines.r, max(lines.g, lines.b), lines.a);
        // The materials' one ink where they are alike (a scene of one material may still have
        // its own), each line's where they differ.
        ink.silhouette = frame.material.ink[0].rgb;
        ink.crease = frame.material.ink[1].rgb;
        ink.material = frame.material.ink[2].rgb;
        if (PER_MATERIAL_LINES) {
            // Each line in its material's ink.
            vec4 inked = imageLoad(contour_inks, pixel);
            if (inked.a > 0.0) {
                vec3 color = srgb_to_linear(clamp(inked.rgb / inked.a, 0.0, 1.0));
                ink.silhouette = color;
                ink.crease = color;
                ink.material = color;
            }
        }
        return ink;
    }
    ivec2 last = ivec2(frame.extent) - 1;
    vec3 nearest = vec3(1e9);
    uvec3 owner = uvec3(0u);
    float concave_distance = 1e9;
    for (int dy = -INK_RADIUS; dy <= INK_RADIUS; ++dy) {
        for (int dx = -INK_RADIUS; dx <= INK_RADIUS; ++dx) {
            ivec2 q = clamp(pixel + ivec2(dx, dy), ivec2(0), last);
            uint bits = imageLoad(edges, q).r;
            if (HOST_DEPTH && host > 0.0 && bits != 0u) {
                float line_depth = imageLoad(gbuffer_view_depth, q).x;
                bits = host > line_depth * (1.0 + frame.edge_params.z) ? bits : 0u;
            }
            float d2 = float(dx * dx + dy * dy);
            uint m = bits >> EDGE_MATERIAL_SHIFT;
            bvec3 closer = bvec3((bits & EDGE_SILHOUETTE) != 0u && d2 < nearest.x,
                (bits & EDGE_CREASE) != 0u && d2 < nearest.y,
                (bits & EDGE_MATERIAL) != 0u && d2 < nearest.z);
            nearest = mix(nearest, vec3(d2), closer);
            owner = uvec3(closer.x ? m : owner.x, closer.y ? m : owner.y, closer.z ? m : owner.z);
            concave_distance = (bits & EDGE_CONCAVE) != 0u ? min(concave_distance, d2) : concave_distance;
        }
    }
    ink.concave = concave_distance <= nearest.y;
    vec4 silhouette = ink_of(owner.x, 0);
    vec4 crease = ink_of(owner.y, 1);
    vec4 boundary = ink_of(owner.z, 2);
    vec3 width = vec3(silhouette.a, crease.a, boundary.a);
    // The overlap of the pixel [-0.5, 0.5] with the line's cross-section [d - w/2, d + w/2]:
    // w for a thin line through the pixel centre, 1 inside a wide one. (A type with no pixel
    // in the window is 1e4.5 px away: no coverage.)
    vec3 d = sqrt(nearest);
    vec3 coverage = clamp(min(d + 0.5 * width, 0.5) - max(d - 0.5 * width, -0.5), 0.0, 1.0);
    ink.coverage = mix(vec3(0.0), coverage, greaterThan(width, vec3(0.0)));
    ink.silhouette = silhouette.rgb;
    ink.crease = crease.rgb;
    ink.material = boundary.rgb;
    return ink;
}

// The silk ground's texel (glsl/ground.comp): the weave's brightness times the ageing's tint,
// to multiply the ground (or the pigment glazed over it); the water line's wander in -1..1.
vec3 ground_weave(uint texel) {
    float brightness = float(texel & 0xFFFu) * (GROUND_BRIGHTNESS_MAX / 4095.0);
    float age = float((texel >> 12) & 0x3FFu) / 1023.0;
    return brightness * mix(vec3(1.0), GROUND_AGED_TINT, age);
}

float ground_wander(uint texel) {
    return float(texel >> 22) * (2.0 / 1023.0) - 1.0;
}

// One texel of the line mask; none outside it.
uint mask_word(ivec2 block) {
    ivec2 size = imageSize(line_mask);
    bool inside = all(greaterThanEqual(block, ivec2(0))) && all(lessThan(block, size));
    return inside ? imageLoad(line_mask, clamp(block, ivec2(0), size - 1)).r : 0u;
}

// The exact distance in pixels to the nearest line pixel at most WATER_RADIUS pixels away in
// x and in y (1e9: none), from the 2 x 3 mask texels that cover the window: per row of the
// window, the row's 16 bits from two texels, and the set bits nearest the pixel's column on
// either side (findMSB, findLSB) instead of a loop over pixels.
float near_line_distance(ivec2 pixel, out ivec2 nearest) {
    const int R = WATER_RADIUS;
    ivec2 first = ivec2((pixel.x - R) >> 3, (pixel.y - R) >> 2);
    uint left0 = mask_word(first);
    uint right0 = mask_word(first + ivec2(1, 0));
    uint left1 = mask_word(first + ivec2(0, 1));
    uint right1 = mask_word(first + ivec2(1, 1));
    uint left2 = mask_word(first + ivec2(0, 2));
    uint right2 = mask_word(first + ivec2(1, 2));
    // The pixel's column in the two texels' 16 (R to R + 7).
    int column = pixel.x - first.x * 8;
    int best = 1 << 20;
    nearest = pixel;
    for (int dy = -R; dy <= R; ++dy) {
        int y = pixel.y + dy;
        int r = (y >> 2) - first.y;
        uint shift = uint(y & 3) * 8u;
        uint left = r == 0 ? left0 : (r == 1 ? left1 : left2);
        uint right = r == 0 ? right0 : (r == 1 ? right1 : right2);
        uint row = ((left >> shift) & 0xFFu) | (((right >> shift) & 0xFFu) << 8);
        uint at_or_left = row & ((2u << uint(column)) - 1u);
        uint at_or_right = row >> uint(column);
        int to_left = at_or_left != 0u ? column - findMSB(at_or_left) : R + 1;
        int to_right = at_or_right != 0u ? findLSB(at_or_right) : R + 1;
        int dx = min(to_left, to_right);
        if (dx <= R && dx * dx + dy * dy < best) {
            best = dx * dx + dy * dy;
            nearest = ivec2(pixel.x + (to_right <= to_left ? dx : -dx), y);
        }
    }
    return best < (1 << 20) ? sqrt(float(best)) : 1e9;
}

// The distance in pixels to the seed of the pixel's 4 x 4 block (1e9 beyond the field's
// reach): a line pixel within a few pixels of the nearest, by the block's centre.
float seed_distance(ivec2 pixel) {
    uint seed = imageLoad(seeds, pixel / SEED_BLOCK).r;
    vec2 offset = vec2(ivec2(seed & 0xFFFFu, seed >> 16) - pixel);
    return seed != 0xFFFFFFFFu ? length(offset) : 1e9;
}

// The distance to the nearest line as the painting uses it: exact up to WATER_RADIUS pixels
// (the water line; `exact` false: the wash alone, which does not need it), by the block's
// seed beyond.
float line_distance(ivec2 pixel, bool exact, out bool inner) {
    float d = seed_distance(pixel);
    inner = false;
    if (!exact) {
        return d;
    }
    ivec2 nearest;
    float near = near_line_distance(pixel, nearest);
    // The nearest line an interior line's: a suggestive contour or a valley inks its centre
    // pixel (its ink there at least a tenth, however thin the line at this size).
    vec4 there = INTERIOR_LINES && near < 1e8 ? imageLoad(interior, nearest) : vec4(0.0);
    inner = max(there.r, there.b) >= 0.1;
    return min(d, near);
}

// The form's width at a pixel: the widths of the four 8 x 8 blocks around it, interpolated
// (those with none, the ground's, left out), so that the wash's reach has no steps; 0: none.
float form_width(ivec2 pixel) {
    ivec2 size = (imageSize(form_widths) + 1) / 2;
    vec2 at = (vec2(pixel) + 0.5) / 8.0 - 0.5;
    ivec2 corner = ivec2(floor(at));
    vec2 f = at - vec2(corner);
    float sum = 0.0;
    float weights = 0.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        float width = uintBitsToFloat(imageLoad(form_widths, clamp(corner + o, ivec2(0), size - 1)).r);
        float weight = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
        weight = width > 0.0 ? weight : 0.0;
        sum += weight * width;
        weights += weight;
    }
    return weights > 0.0 ? sum / weights : 0.0;
}

// 分染 and 留水线 on the pigment of a pixel of material m, `d` pixels from the nearest line
// (`inner`: an interior line): the colour deepens towards the line (the material's wash), and
// a thin gap beyond the widest ink's half width shows the silk, narrower by the style's share
// beside an interior line.
vec3 wash_and_water_line(vec3 pigment, vec3 silk, float d, bool inner, uint m, float wander,
                         ivec2 pixel) {
    MaterialStyle material = material_of(m);
    vec4 wash = material.wash;
    if (WASH && wash.x > 0.0) {
        // The reach: the wash's distance, or where it washes in proportion, that share of the
        // form's width through the pixel's block, at most the distance.
        float reach = wash.x;
        if (WASH_FORM && material.form.x > 0.0) {
            float width = form_width(pixel);
            reach = width > 0.0 ? min(material.form.x * width, reach) : reach;
        }
        float w = pow(1.0 - clamp(d / reach, 0.0, 1.0), wash.z);
        pigment *= 1.0 - wash.y * w;
    }
    if (WATER_LINE && frame.water_line.x > 0.0) {
        // The pixel's overlap with the band [h, h + width] beyond the widest ink's half width;
        // the width wanders along the line (the ground's noise, fixed to the canvas).
        float h = frame.water_line.y;
        float width = frame.water_line.x * max(1.0 + frame.water_line.z * wander, 0.0)
            * (inner ? frame.water_line.w : 1.0);
        float gap = clamp(min(d + 0.5, h + width) - max(d - 0.5, h), 0.0, 1.0);
        pigment = mix(pigment, silk, gap);
    }
    return pigment;
}

// Ink over a colour: material boundaries first, the interior lines (valleys, ridges,
// suggestive contours) over them, creases over those, silhouettes on top; `inks` are the
// interior lines' colours.
vec3 ink_over(vec3 color, Ink ink, vec3 silhouette, vec3 crease, vec3 material, vec3 inks[3]) {
    color = mix(color, material, ink.coverage.z);
    if (INTERIOR_LINES) {
        color = mix(color, inks[2], ink.interior.z);
        color = mix(color, inks[1], ink.interior.y);
        color = mix(color, inks[0], ink.interior.x);
    }
    color = mix(color, crease, ink.coverage.y);
    return mix(color, silhouette, ink.coverage.x);
}

// Colour in linear RGB: what the output should show, encoded as the target needs, opaque.
vec4 color_output(vec3 linear) {
    return vec4(TARGET_IS_SRGB ? linear : linear_to_srgb(linear), 1.0);
}

// Data in [0, 1] that must reach the output bytes unchanged.
vec4 data_output(vec3 value) {
    return vec4(TARGET_IS_SRGB ? srgb_to_linear(value) : clamp(value, 0.0, 1.0), 1.0);
}

// Which pipelines shade: the final view's that may draw the model, and the steps view.
const bool SHADES = (VIEW == VIEW_FINAL && CLASS != CLASS_GROUND) || VIEW == VIEW_STEPS;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    // The stepped shading (pack_shaded), before any branch on the pixel: its band edges take
    // the step input's derivative across the pixel's quad.
    uint shaded = SHADES ? stepped_shading(pixel) : 0u;
    float view_depth = CLASS == CLASS_ALL ? imageLoad(gbuffer_view_depth, pixel).x : 0.0;
    bool geometry = CLASS == CLASS_ALL ? view_depth > 0.0 : CLASS == CLASS_GEOMETRY;
    if (VIEW == VIEW_FINAL || VIEW == VIEW_LINES) {
        Ink ink;
        if (CLASS == CLASS_ALL) {
            ink = ink_at(pixel, HOST_DEPTH ? max(-view_depth, 0.0) : 0.0);
        } else {
            // No line within reach: what ink_at gives a pixel whose window is empty.
            ink.coverage = vec3(0.0);
            ink.interior = vec3(0.0);
            ink.silhouette = vec3(0.0);
            ink.crease = vec3(0.0);
            ink.material = vec3(0.0);
            ink.concave = false;
        }
        vec3 coverage = ink.coverage;
        vec3 interior_inks[3] = vec3[](frame.material.interior_ink[0].rgb,
                                       frame.material.interior_ink[1].rgb,
                                       frame.material.interior_ink[2].rgb);
        if ((PER_MATERIAL || PER_MATERIAL_LINES) && INTERIOR_LINES && geometry
            && any(greaterThan(ink.interior, vec3(0.0)))) {
            // An interior line lies on its surface: its ink is the material's under it.
            uint under = material_id(imageLoad(gbuffer_lines, pixel).x);
            for (int k = 0; k < 3; ++k) {
                interior_inks[k] = material_texel(under, MATERIAL_INTERIOR_INK + k).rgb;
            }
        }
        if (VIEW == VIEW_FINAL) {
            // The pigment is glazed over the silk: the weave shows through it.
            vec3 weave = vec3(1.0);
            vec3 silk = frame.paper.rgb;
            uint ground_texel = SILK == SILK_WEAVE || WATER_LINE ? imageLoad(ground, pixel).r : 0u;
            if (SILK == SILK_WEAVE) {
                weave = ground_weave(ground_texel);
                silk = frame.paper.rgb * weave;
            }
            if (SILK == SILK_IMAGE && frame.silk_image.z > 0.0) {
                // An image replaces the weave: the ground is the image, and the pigment is
                // glazed over the image's variation about its mean colour.
                silk = texture(silk_image, gl_FragCoord.xy / frame.silk_image.xy).rgb;
                weave = silk / max(frame.silk_mean.rgb, vec3(1e-4));
            }
            vec3 color = silk;
            if (geometry) {
                vec3 pigment = shaded_radiance(shaded) * weave;
                uint m = material_id(imageLoad(gbuffer_lines, pixel).x);
                bool inner;
                float d = line_distance(pixel, WATER_LINE && CLASS == CLASS_ALL, inner);
                color = WASH || WATER_LINE
                    ? wash_and_water_line(pigment, silk, d, inner, m, ground_wander(ground_texel), pixel)
                    : pigment;
            }
            if (GROUND == GROUND_TRANSPARENT && !geometry) {
                // Only the ink is on the ground: its colour, at its coverage (straight alpha;
                // the lines over each other as over the ground, unpremultiplied).
                float alpha = max(max(coverage.x, coverage.y), coverage.z);
                alpha = max(alpha, max(ink.interior.x, max(ink.interior.y, ink.interior.z)));
                vec3 ink_color = ink_over(vec3(0.0), ink, ink.silhouette, ink.crease, ink.material,
                                          interior_inks);
                ink_color = alpha > 0.0 ? ink_color / alpha : vec3(0.0);
                out_color = vec4(color_output(ink_color).rgb, alpha);
                return;
            }
            color = ink_over(color, ink, ink.silhouette, ink.crease, ink.material, interior_inks);
            out_color = color_output(color);
        } else {
            uint crease = ink.concave ? LINE_COLOR_CONCAVE : LINE_COLOR_CONVEX;
            vec3 view_inks[3] = vec3[](srgb_to_linear(unpack_srgb(LINE_COLOR_SUGGESTIVE)),
                srgb_to_linear(unpack_srgb(LINE_COLOR_RIDGE)),
                srgb_to_linear(unpack_srgb(LINE_COLOR_VALLEY)));
            vec3 color = ink_over(frame.paper.rgb, ink,
                srgb_to_linear(unpack_srgb(LINE_COLOR_SILHOUETTE)),
                srgb_to_linear(unpack_srgb(crease)),
                srgb_to_linear(unpack_srgb(LINE_COLOR_MATERIAL)), view_inks);
            out_color = color_output(color);
        }
        return;
    }
    if (VIEW == VIEW_DISTANCE) {
        // Distance to the nearest line, black at the line, white at twice the field's reach
        // (or 32 px without a wash); the ground too.
        float reach = frame.distance_view.x;
        bool inner;
        out_color = data_output(vec3(clamp(line_distance(pixel, true, inner) / reach, 0.0, 1.0)));
        return;
    }
    if (!geometry) {
        out_color = color_output(frame.paper.rgb);
        return;
    }
    switch (VIEW) {
    case VIEW_NORMAL:
        out_color = data_output(shading_normal(imageLoad(gbuffer_shading, pixel).x) * 0.5 + 0.5);
        break;
    case VIEW_FACET_NORMAL:
        out_color = data_output(facet_normal(imageLoad(gbuffer_lines, pixel).x) * 0.5 + 0.5);
        break;
    case VIEW_DEPTH: {
        float t = (view_depth - frame.depth_range.x) / (frame.depth_range.y - frame.depth_range.x);
        out_color = data_output(vec3(t));
        break;
    }
    case VIEW_AMBIENT:
    {
        // k_a as the shading pass makes it: the material's m.k_a times the texture's factor.
        uint m = material_id(imageLoad(gbuffer_lines, pixel).x);
        float k_a = clamp(material_of(m).factors.x * imageLoad(gbuffer_paint, pixel).a, 0.0, 1.0);
        out_color = data_output(vec3(k_a));
    }
        break;
    case VIEW_CURVATURE:
        out_color = data_output(vec3(curvature_weight(imageLoad(gbuffer_shading, pixel).x)));
        break;
    case VIEW_STEPS: {
        uint index = uint(max(shaded_level(shaded), 0));
        out_color = data_output(unpack_srgb(STEP_COLORS[min(index, 15u)]));
        break;
    }
    default:
        break;
    }
}
