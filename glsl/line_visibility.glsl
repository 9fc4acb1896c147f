// Whether an object-space line is seen against the G-buffer's depth, shared by the line
// fragments (glsl/line_fragment.glsl) and the stroke inputs of the interior lines
// (glsl/interior_cull.comp). Needs `frame`, `gbuffer_view_depth` and common.glsl before it.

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
// pixel is background: the line's end at the outline). Where the ray misses the line's
// triangle the pixel shows a neighbour of it, up to a pixel from the line's point: that
// surface may lie nearer by as much as the triangle's slope across a pixel and a half (steep
// where the surface turns away, as it does along a suggestive contour), so that much is
// allowed too. One sample, not visible()'s nine: an interior line is never a silhouette, so no
// neighbour's background makes it seen.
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
    if (hit > 0.0 && hit < depth) {
        return d >= hit * (1.0 - SURFACE_TOLERANCE);
    }
    vec3 n = cross(b - a, c - a);
    float facing = abs(dot(normalize(n), normalize(ray)));
    float slope = sqrt(max(1.0 - facing * facing, 0.0)) / max(facing, 0.05);
    float pixel = frame.orthographic > 0.5 ? 2.0 * frame.tan_half_fov.y / frame.extent.y
                                           : depth * frame.edge_params.w;
    return d >= depth * (1.0 - DEPTH_TOLERANCE) - 1.5 * pixel * slope;
}
