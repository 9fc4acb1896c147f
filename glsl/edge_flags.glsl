// The edge tests of SPEC section 4, shared by the edge pass's fragment stage (glsl/edges.frag)
// and its compute kernel (glsl/edges.comp): a pixel's line types from its 4-neighbours in the
// G-buffer. src/check/reference.rs (edge_flags) is the CPU reference. Needs `frame`,
// `gbuffer_lines`, `gbuffer_view_depth`, common.glsl and the constant PARALLEL (the camera is
// orthographic) before it.

struct Texel {
    bool geometry;
    float depth;     // linear view depth; negative: the host's surface at -depth, no model
    vec3 position;   // view space
    float n_dot_v;   // the sign of the mesh's own normal · view vector: ±1
    vec3 facet;      // unit facet normal
    float grazing;   // tan of the angle between the facet and the view ray, capped
    uint material;
};

Texel fetch(ivec2 pixel) {
    Texel t;
    float depth = imageLoad(gbuffer_view_depth, pixel).x;
    uint lines = imageLoad(gbuffer_lines, pixel).x;
    t.depth = depth;
    t.geometry = depth > 0.0;
    // The view ray through the pixel centre, scaled to z = -1, and the surface point on it
    // (view_ray and view_position of common.glsl, sharing their arithmetic).
    vec2 ndc = (vec2(pixel) + 0.5) / frame.extent * 2.0 - 1.0;
    vec2 across = vec2(ndc.x * frame.tan_half_fov.x, -ndc.y * frame.tan_half_fov.y);
    vec3 ray = PARALLEL ? vec3(0.0, 0.0, -1.0) : vec3(across, -1.0);
    t.position = vec3(PARALLEL ? across : across * depth, -depth);
    // Only the sign of n·v is used: the G-buffer pass keeps it (from the mesh's own normal,
    // not the smoothed one that shading uses).
    t.n_dot_v = faces_away(lines) ? -1.0 : 1.0;
    t.facet = facet_normal(lines);
    // cos² of the angle between facet and ray, then tan = sqrt(1 - cos²) / cos.
    float f_dot_ray = dot(t.facet, ray);
    float cos2 = f_dot_ray * f_dot_ray / dot(ray, ray);
    t.grazing = min(sqrt(max(1.0 - cos2, 0.0) / max(cos2, 1e-6)), 1e3);
    t.material = material_id(lines);
    return t;
}

// How far apart in depth two neighbours on one surface may be: tau_z of the nearer depth, and
// twice a pixel's footprint (depth * pixel angle in perspective, the pixel's size,
// edge_params.w, in parallel) times the tangent of the grazing angle, which a plane seen at
// that angle steps by per pixel.
float jump_limit(float near, float grazing) {
    return PARALLEL ? frame.edge_params.z * near + 2.0 * frame.edge_params.w * grazing
                    : (frame.edge_params.z + 2.0 * frame.edge_params.w * grazing) * near;
}

// The lines the pair (p, q) makes on p: none unless p is geometry and the nearer of the two
// (ties go to p when q comes after it, right or below).
uint pair_edges(Texel p, Texel q, bool q_after_p) {
    if (!p.geometry) {
        return 0u;
    }
    if (!q.geometry) {
        // A host surface at q (glsl/host_depth_in.frag) that is not clearly behind p (within
        // the depth test's limit) hides the model there: the cut is the host's edge, not the
        // model's, and draws no silhouette unless the style asks (lines.host_cuts).
        if (q.depth < 0.0 && frame.host_cuts < 0.5) {
            float host = -q.depth;
            if (host - p.depth <= jump_limit(min(p.depth, host), p.grazing)) {
                return 0u;
            }
        }
        return EDGE_SILHOUETTE;
    }
    bool nearer = p.depth < q.depth || (p.depth == q.depth && q_after_p);
    if (!nearer) {
        return 0u;
    }
    uint bits = 0u;
    if (p.n_dot_v * q.n_dot_v < 0.0) {
        bits |= EDGE_SILHOUETTE;
    }
    bool jump = abs(p.depth - q.depth) > jump_limit(min(p.depth, q.depth), min(p.grazing, q.grazing));
    if (jump) {
        bits |= EDGE_SILHOUETTE;
    } else {
        // A crease between continuous surfaces: concave when q lies above p's plane.
        bool concave = dot(q.position - p.position, p.facet) > 0.0;
        float limit = concave ? frame.edge_params.y : frame.edge_params.x;
        if (dot(p.facet, q.facet) < limit) {
            bits |= EDGE_CREASE | (concave ? EDGE_CONCAVE : 0u);
        }
    }
    if (p.material != q.material) {
        bits |= EDGE_MATERIAL;
    }
    return bits;
}


// The flags of `pixel` (inside the image): its line types with its 4-neighbours and, where it
// has any, its material.
uint edge_flags(ivec2 pixel) {
    ivec2 size = ivec2(frame.extent);
    Texel p = fetch(pixel);
    uint bits = 0u;

    // Neighbours outside the image make no lines: the frame's edge is not a silhouette.
    const ivec2 offsets[4] = ivec2[](ivec2(1, 0), ivec2(0, 1), ivec2(-1, 0), ivec2(0, -1));
    for (int i = 0; i < 4; ++i) {
        ivec2 neighbour = pixel + offsets[i];
        bool inside = all(greaterThanEqual(neighbour, ivec2(0))) && all(lessThan(neighbour, size));
        Texel q = fetch(clamp(neighbour, ivec2(0), size - 1));
        bits |= inside ? pair_edges(p, q, i < 2) : 0u;
    }
    // The pixel's material, whose ink the line takes (the composite; a line type a material
    // has off is still found: the wash deepens towards it, as in boneless 没骨 painting).
    uint m = p.geometry ? p.material : 0u;
    return bits != 0u ? bits | (m << EDGE_MATERIAL_SHIFT) : 0u;
}
