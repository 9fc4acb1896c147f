// A line's fragment, shared by the fragment stages of the object-space lines
// (glsl/contour.frag, glsl/interior.frag): the pixel's coverage by the line (its box overlap
// with the line's cross-section at the distance to the segment, round at the ends), kept where
// the line is visible against the G-buffer's depth. Visibility is judged at the segment's
// point nearest the pixel, as src/check/ground_truth.rs judges its samples: visible when one
// pixel of the 3 x 3 around it is background or has nothing in front of the line (against the
// line's own triangles — an edge's two, or the one an interior line crosses, given twice —
// where the pixel's ray meets one of them nearer than the line, exactly; elsewhere against the
// line's depth). Needs `frame`, `gbuffer_view_depth` and common.glsl before it.

// ground_truth::SURFACE_TOLERANCE and DEPTH_TOLERANCE.
const float SURFACE_TOLERANCE = 1e-4;
const float DEPTH_TOLERANCE = 1e-3;

// The view depth at which the ray origin + t · ray (t > 0) crosses triangle (a, b, c), or 0
// when it misses (Möller–Trumbore). The origin is the eye (0) in perspective, the pixel's
// place on the eye's plane in parallel.
float ray_hit(vec3 origin, vec3 ray, vec3 a, vec3 b, vec3 c) {
    vec3 e1 = b - a;
    vec3 e2 = c - a;
    vec3 p = cross(ray, e2);
    float det = dot(e1, p);
    vec3 s = origin - a;
    float u = dot(s, p) / det;
    vec3 q = cross(s, e1);
    float v = dot(ray, q) / det;
    float t = dot(e2, q) / det;
    bool inside = u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 && !isinf(t) && !isnan(t);
    return inside ? -(origin + ray * t).z : 0.0;
}

// Whether a line at view depth `depth` over `sample_pixel`, lying on triangles (a, b, c0)
// and (a, b, c1) (view space), is seen.
bool visible(ivec2 sample_pixel, float depth, vec3 a, vec3 b, vec3 c0, vec3 c1) {
    ivec2 size = ivec2(frame.extent);
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            ivec2 q = sample_pixel + ivec2(dx, dy);
            if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
                continue;
            }
            float d = imageLoad(gbuffer_view_depth, q).x;
            if (d < 0.0) {
                // The host's surface (src/passes/host_depth.rs) at -d: it hides a line behind it.
                if (-d >= depth * (1.0 - DEPTH_TOLERANCE)) {
                    return true;
                }
                continue;
            }
            if (!(d > 0.0) || isinf(d)) {
                return true;
            }
            vec3 ray = view_ray(q);
            vec3 origin = frame.orthographic > 0.5 ? view_position(q, 0.0) : vec3(0.0);
            float h0 = ray_hit(origin, ray, a, b, c0);
            float h1 = ray_hit(origin, ray, a, b, c1);
            float hit = h0 > 0.0 && h1 > 0.0 ? min(h0, h1) : max(h0, h1);
            bool clear = hit > 0.0 && hit < depth ? d >= hit * (1.0 - SURFACE_TOLERANCE)
                                                  : d >= depth * (1.0 - DEPTH_TOLERANCE);
            if (clear) {
                return true;
            }
        }
    }
    return false;
}

// Whether a line inside the model's outline at view depth `depth` over `sample_pixel`, lying on
// triangle (a, b, c) (view space), is seen: the surface the pixel shows is that triangle where
// the pixel's ray meets it, within the surface tolerance, or lies beyond the line (or the
// pixel is background: the line's end at the outline). One sample, not visible()'s nine: an
// interior line is never a silhouette, so no neighbour's background makes it seen.
bool visible_inside(ivec2 sample_pixel, float depth, vec3 a, vec3 b, vec3 c) {
    float d = imageLoad(gbuffer_view_depth, sample_pixel).x;
    if (d < 0.0) {
        return -d >= depth * (1.0 - DEPTH_TOLERANCE);
    }
    if (!(d > 0.0) || isinf(d)) {
        return true;
    }
    vec3 ray = view_ray(sample_pixel);
    vec3 origin = frame.orthographic > 0.5 ? view_position(sample_pixel, 0.0) : vec3(0.0);
    float hit = ray_hit(origin, ray, a, b, c);
    return hit > 0.0 && hit < depth ? d >= hit * (1.0 - SURFACE_TOLERANCE)
                                    : d >= depth * (1.0 - DEPTH_TOLERANCE);
}

// This pixel's coverage by the line from `segment`'s projected ends (pixels), with `depths` as
// glsl/line_quad.glsl made them and `width` in pixels, on triangles (a, b, c0), (a, b, c1);
// `t` where along the segment the pixel's nearest point is, `centre` whether the line's centre
// crosses the pixel (within half its diagonal of the centre: the distance field's seeds).
// False where the fragment is to be discarded: no coverage and no centre, or hidden. `inside`:
// the line lies inside the model's outline (an interior line), so its ink never covers a pixel
// of the host's surface (where the host cuts through the model, a line at the cut would tie
// with it); an outline's ink may, where the line is in front of it.
bool line_fragment(vec4 segment, vec2 depths, float width, vec3 a, vec3 b, vec3 c0, vec3 c1,
                   bool inside, out float coverage, out bool centre, out float t) {
    vec2 sa = segment.xy;
    vec2 sb = segment.zw;
    vec2 p = gl_FragCoord.xy;
    vec2 ab = sb - sa;
    t = clamp(dot(p - sa, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    vec2 nearest = sa + t * ab;
    float d = distance(p, nearest);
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
