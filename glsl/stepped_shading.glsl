// The stepped shading of one G-buffer pixel: SPEC section 3, the paper's formula 15 with the
// material's step function, packed as pack_shaded (common.glsl). src/check/reference.rs is the
// CPU reference of the same arithmetic. Two shaders include it: glsl/shade.frag (the shading
// pass, which writes it to an image for readbacks) and glsl/composite.frag (which computes it
// where it paints, instead of reading that image: src/passes/composite.rs).
//
// The includer declares the uniform block `frame`, the G-buffer images gbuffer_shading,
// gbuffer_view_depth, gbuffer_paint and gbuffer_lines, the material table
// (material_table.glsl), common.glsl, and these specialization constants, which say what a
// frame pays for (CPU drivers run every iteration of a loop and every arm of a branch): the
// step input STEP_INPUT (STEP_INPUT_*), the point-light and directional-light slots summed
// (POINT_LIGHTS, DIRECTIONAL_LIGHTS), whether each pixel reads its material's entry of the
// material table (PER_MATERIAL: the materials differ), and how many levels the step functions
// have (STEP_LEVELS: the most of any material's).
#ifndef GONGBI_STEPPED_SHADING_GLSL
#define GONGBI_STEPPED_SHADING_GLSL

const float SHADE_PI = 3.14159265358979;

// The step input changes by at most this much across a pixel where a band edge is still
// anti-aliased; a steeper change is a discontinuity of the surface, left hard.
const float MAX_EDGE_WIDTH = 0.25;
// Neighbours whose linear depths differ by more than this fraction are different surfaces: the
// derivative across them means nothing.
const float DEPTH_JUMP = 0.05;

// The unit direction from `position` towards point light j; 0 where the light sits on it (an
// unused slot has zero intensity, so it adds nothing either way).
vec3 point_direction(uint j, vec3 position) {
    vec3 to = frame.point_position[j].xyz - position;
    float length2 = dot(to, to);
    return length2 > 0.0 ? to * inversesqrt(length2) : vec3(0.0);
}

// A material's step function, loaded once per pixel (a storage-buffer read is a gather per
// lane on a CPU driver: the loops below select from these registers with constant indices).
struct Steps {
    vec4 thresholds[MAX_STEP_LEVELS / 4];
    vec4 levels[MAX_STEP_LEVELS / 4];
};

// Threshold i (+inf past the last).
float step_threshold(Steps s, int i) {
    float t = 1.0 / 0.0;
    for (int k = 0; k < int(STEP_LEVELS) - 1; ++k) {
        t = i == k ? s.thresholds[k / 4][k % 4] : t;
    }
    return t;
}

// Level `index`.
float step_level(Steps s, uint index) {
    float l = s.levels[0].x;
    for (uint i = 1u; i < STEP_LEVELS; ++i) {
        l = index == i ? s.levels[i / 4u][i % 4u] : l;
    }
    return l;
}

// The band index of x (the thresholds past the last level's are +inf).
uint step_band(Steps s, float x) {
    float index = 0.0;
    for (uint i = 0u; i < (STEP_LEVELS + 2u) / 4u; ++i) {
        index += dot(vec4(greaterThan(vec4(x), s.thresholds[i])), vec4(1.0));
    }
    return uint(index);
}

// StepFunction::soft_level in src/style/mod.rs: the band's level, ramping to a neighbour's within
// width / 2 of the threshold between them.
float step_soft_level(Steps s, float x, uint index, float width) {
    float own = step_level(s, index);
    if (!(width > 0.0)) {
        return own;
    }
    float half_width = 0.5 * width;
    float below = step_threshold(s, int(index) - 1);
    float above = step_threshold(s, int(index));
    if (index > 0u && x - below < half_width) {
        return mix(step_level(s, index - 1u), own, (x - below) / width + 0.5);
    }
    if (above - x < half_width) {
        return mix(own, step_level(s, index + 1u), (x - above) / width + 0.5);
    }
    return own;
}

// The stepped shading of `pixel`, packed (pack_shaded; 0 on the background). Computes screen-space
// derivatives: call it in uniform control flow, for every pixel of the quad.
uint stepped_shading(ivec2 pixel) {
    float view_depth = imageLoad(gbuffer_view_depth, pixel).x;
    uint shading = imageLoad(gbuffer_shading, pixel).x;
    vec3 n = shading_normal(shading);
    float k_v = curvature_weight(shading);
    vec4 paint = imageLoad(gbuffer_paint, pixel);
    bool background = view_depth <= 0.0;
    uint m = background ? 0u : material_id(imageLoad(gbuffer_lines, pixel).x);
    // k_a = m.k_a t(uv): the material's scalar (the material table) times the G-buffer's
    // texture factor.
    MaterialStyle material = frame.material;
    if (PER_MATERIAL) {
        material = material_at(m);
    }
    // A material the model leaves unpainted takes the style's pigment.
    vec3 c_d = material.pigment.a > 0.0 ? material.pigment.rgb : paint_diffuse(paint);
    float m_k_a = material.factors.x;
    float t = paint.a;
    float k_a = clamp(m_k_a * t, 0.0, 1.0);

    // Where point lights are seen from: the surface point, view space.
    vec3 position = view_position(pixel, view_depth);
    float l_s = frame.ambient.a;
    vec3 c_l = frame.ambient.rgb;

    // The first DIRECTIONAL_LIGHTS slots are summed (unused ones have zero intensity): a
    // constant trip count unrolls, which matters on SIMD CPU drivers where loops cost per lane.
    float x;          // the step input
    float u;          // the step input before m.k_a and the clamp: what its derivative is of
    vec3 light;       // Reflectance: the continuous lighting term
    if (STEP_INPUT == STEP_INPUT_REFLECTANCE) {
        // Formula 15 literally: k_s = k_s(k_a), the lighting stays continuous.
        x = k_a;
        u = t;
        light = l_s * c_l;
        for (uint j = 0u; j < DIRECTIONAL_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, frame.light_dir[j].xyz));
            light += (frame.light_color[j].a * frame.light_color[j].rgb) * (cosine * k_v / SHADE_PI);
        }
        for (uint j = 0u; j < POINT_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, point_direction(j, position)));
            light += (frame.point_color[j].a * frame.point_color[j].rgb) * (cosine * k_v / SHADE_PI);
        }
    } else {
        // Lit: the scalar exposure E is stepped; colour comes from the mean light colour.
        float exposure = l_s;
        for (uint j = 0u; j < DIRECTIONAL_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, frame.light_dir[j].xyz));
            exposure += (frame.light_color[j].a / SHADE_PI) * cosine * k_v;
        }
        for (uint j = 0u; j < POINT_LIGHTS; ++j) {
            float cosine = max(0.0, dot(n, point_direction(j, position)));
            exposure += (frame.point_color[j].a / SHADE_PI) * cosine * k_v;
        }
        x = clamp(k_a * exposure, 0.0, 1.0);
        u = t * exposure;
        light = frame.mean_light.rgb;
    }

    // The band edge's width: the step input's change across one pixel (its gradient from the
    // 2x2 quad's fine derivatives), or the style's feather where that is wider. Across the
    // model's outline or a jump in depth the quad spans two surfaces: the edge stays hard there
    // (the ink covers it). The derivative is of u, which comes from images and uniforms only,
    // times the material's m.k_a: lavapipe 22.3 differentiates a value loaded from a storage
    // buffer wrongly in a quad's first two rows of a frame (their partner reads 0).
    float depth = background ? 0.0 : view_depth;
    float depth_change = max(abs(dFdxFine(depth)), abs(dFdyFine(depth)));
    vec2 gradient = vec2(dFdxFine(u), dFdyFine(u));
    float width = m_k_a * length(gradient);
    bool continuous = !background && depth_change <= DEPTH_JUMP * depth && width <= MAX_EDGE_WIDTH;
    width = max(continuous ? width : 0.0, material.wash.w);

    Steps steps;
    steps.thresholds = material.thresholds;
    steps.levels = material.levels;
    uint index = step_band(steps, x);
    vec3 radiance = step_soft_level(steps, x, index, width) * c_d * light;
    return background ? 0u : pack_shaded(radiance, index);
}

#endif
