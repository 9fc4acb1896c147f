// A line's fragment, shared by the fragment stages of the object-space lines
// (glsl/contour.frag, glsl/interior.frag): the pixel's coverage by the line (its box overlap
// with the line's cross-section at the distance to the segment, round at the ends), kept where
// the line is visible against the G-buffer's depth. Visibility is judged at the segment's
// point nearest the pixel, as src/check/ground_truth.rs judges its samples: visible when one
// pixel of the 3 x 3 around it is background or has nothing in front of the line (against the
// line's own triangles — an edge's two, or the one an interior line crosses, given twice —
// where the pixel's ray meets one of them nearer than the line, exactly; elsewhere against the
// line's depth). Needs `frame`, `gbuffer_view_depth` and common.glsl before it.

#include "line_visibility.glsl"

// This pixel's coverage by the line from `segment`'s projected ends (pixels), with `depths` as
// glsl/line_quad.glsl made them and `widths` its width in pixels at the two ends (a stroke's
// profile; linear in between), on triangles (a, b, c0), (a, b, c1); `t` where along the segment the pixel's nearest point is, `centre` whether the line's centre
// crosses the pixel (within half its diagonal of the centre: the distance field's seeds).
// False where the fragment is to be discarded: no coverage and no centre, or hidden. `inside`:
// the line lies inside the model's outline (an interior line), so its ink never covers a pixel
// of the host's surface (where the host cuts through the model, a line at the cut would tie
// with it); an outline's ink may, where the line is in front of it.
bool line_fragment(vec4 segment, vec2 depths, vec2 widths, vec3 a, vec3 b, vec3 c0, vec3 c1,
                   bool inside, out float coverage, out bool centre, out float t) {
    vec2 sa = segment.xy;
    vec2 sb = segment.zw;
    vec2 p = gl_FragCoord.xy;
    vec2 ab = sb - sa;
    t = clamp(dot(p - sa, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    vec2 nearest = sa + t * ab;
    float d = distance(p, nearest);
    float width = mix(widths.x, widths.y, t);
    coverage = clamp(min(d + 0.5 * width, 0.5) - max(d - 0.5 * width, -0.5), 0.0, 1.0);
    centre = d <= 0.7072;
    if (coverage <= 0.0 && !centre) {
        return false;
    }
    // 1 / view depth is linear on screen; in parallel the depth itself.
    float depth = frame.orthographic > 0.5 ? mix(depths.x, depths.y, t)
                                           : 1.0 / mix(depths.x, depths.y, t);
    ivec2 sample_pixel = clamp(ivec2(floor(nearest)), ivec2(0), ivec2(frame.extent) - 1);
    bool seen = inside ? visible_inside(sample_pixel, depth, a, b, c0)
                       : visible(sample_pixel, depth, a, b, c0, c1);
    if (!seen) {
        return false;
    }
    // The ink's width over a pixel of the host's surface in front of the line is hidden.
    float own = imageLoad(gbuffer_view_depth, ivec2(p)).x;
    return !(own < 0.0 && (inside || -own < depth * (1.0 - DEPTH_TOLERANCE)));
}
