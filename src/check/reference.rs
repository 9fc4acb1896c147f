//! The CPU reference: SPEC §3's formulas in plain Rust, used by the conformance tests on the
//! GPU's own G-buffer readbacks, and by anyone who wants to check a pixel.

use glam::Vec3;

pub use crate::color::{f16_to_f32, linear_to_srgb, linear_to_srgb8, luminance, srgb_to_linear};
pub use crate::frame::inputs::{EdgeParams, ShadingInputs, ViewLight, ViewPointLight};
pub use crate::scene::camera::{view_ray, Lens};
use crate::style::StepInput;
use crate::vk::shaders::shared::CURVATURE_SATURATION;

/// The curvature weight `k_v` from a vertex's scale-free mean curvature `h` (see
/// [`crate::scene::Vertex::curvature`]): `1 − σ · clamp(−h / CURVATURE_SATURATION, 0, 1)`, so
/// convex and flat regions keep 1 and concave folds darken down to `1 − σ`.
pub fn curvature_weight(h: f32, strength: f32) -> f32 {
    1.0 - strength * (-h / CURVATURE_SATURATION).clamp(0.0, 1.0)
}

/// One G-buffer texel, as the shading pass reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingTexel {
    /// Shading normal (need not be unit: it is normalised here, as on the GPU).
    pub normal: Vec3,
    /// Curvature weight `k_v`.
    pub curvature_weight: f32,
    /// Ambient factor `k_a`.
    pub ambient_factor: f32,
    /// Diffuse colour `c_d`, linear.
    pub diffuse: Vec3,
    /// The surface point, view space ([`view_ray`] times the linear depth): where point lights
    /// are seen from.
    pub position: Vec3,
    /// The material id (whose step function the pixel takes, [`ShadingInputs::steps_of`]).
    pub material: usize,
    /// The material's scalar ambient factor `m.k_a`: `ambient_factor` is it times
    /// `ambient_texture`, clamped.
    pub material_ambient_factor: f32,
    /// The ambient texture's factor `t(uv)` (1 without one).
    pub ambient_texture: f32,
}

impl ShadingTexel {
    /// Pixel `i` of a G-buffer readback `g` (whose frame's camera had `lens`), or `None` for
    /// the ground.
    pub fn of(g: &crate::frame::renderer::GBufferReadback, i: usize, lens: Lens) -> Option<Self> {
        let [depth, k_a] = g.surface[i];
        if depth.is_nan() || depth <= 0.0 {
            return None;
        }
        let [nx, ny, nz, k_v] = g.normal[i];
        let [r, gg, b, t] = g.albedo[i];
        let (x, y) = (i as u32 % g.width, i as u32 / g.width);
        Some(ShadingTexel {
            normal: Vec3::new(nx, ny, nz),
            curvature_weight: k_v,
            ambient_factor: k_a,
            diffuse: Vec3::new(r, gg, b),
            position: lens.position(x, y, g.width, g.height, depth),
            material: g.facet[i][3].max(0.0) as usize,
            material_ambient_factor: g
                .material_ambient_factors
                .get(g.facet[i][3].max(0.0) as usize)
                .copied()
                .unwrap_or(1.0),
            ambient_texture: t,
        })
    }
}

/// Formula 15 for one pixel: the step level index and the outgoing radiance `L_o`, linear.
///
/// `Reflectance`: `L_o = k_s c_d ⊙ (l_s c_l) + Σ_j (k_s c_d / π) ⊙ (l_{s,j} c_{l,j})
/// max(0, n·l_j) k_v` with `k_s = k_s(k_a)`.
///
/// `Lit`: `E = clamp(k_a (l_s + Σ_j (l_{s,j} / π) max(0, n·l_j) k_v), 0, 1)`,
/// `L_o = k_s(E) c_d ⊙ c̄_l` with `c̄_l` the intensity-weighted mean light colour.
/// The step function is the texel's material's ([`ShadingInputs::steps_of`]), hard: see
/// [`shade_soft`] for the band edges as the shading pass draws them.
pub fn shade(inputs: &ShadingInputs, texel: &ShadingTexel) -> (usize, Vec3) {
    shade_soft(inputs, texel, 0.0)
}

/// [`shade`] with soft band edges `width` wide in step-input units
/// ([`crate::style::StepFunction::soft_level`]); the index is the hard band's.
pub fn shade_soft(inputs: &ShadingInputs, texel: &ShadingTexel, width: f32) -> (usize, Vec3) {
    let steps = inputs.steps_of(texel.material);
    let x = step_input(inputs, texel);
    let index = steps.index(x);
    let k_s = steps.soft_level(x, width);
    (index, k_s * unstepped(inputs, texel))
}

/// The radiance a pixel would have at `k_s = 1`: `c_d` times the lighting term (`Reflectance`)
/// or the mean light colour (`Lit`); formula 15 is `k_s` times this.
pub fn unstepped(inputs: &ShadingInputs, texel: &ShadingTexel) -> Vec3 {
    texel.diffuse * lighting(inputs, texel)
}

/// What the step function is applied to: `k_a` (`Reflectance`) or the exposure `E` (`Lit`).
pub fn step_input(inputs: &ShadingInputs, texel: &ShadingTexel) -> f32 {
    match inputs.style.step_input {
        StepInput::Reflectance => texel.ambient_factor,
        StepInput::Lit => exposure(inputs, texel),
    }
}

/// The step input before the material's `m.k_a` and the clamp: `t(uv)` (`Reflectance`) or
/// `t(uv) · (l_s + Σ …)` (`Lit`), what the shading pass differentiates.
fn unscaled_input(inputs: &ShadingInputs, texel: &ShadingTexel) -> f32 {
    match inputs.style.step_input {
        StepInput::Reflectance => texel.ambient_texture,
        StepInput::Lit => texel.ambient_texture * unscaled_exposure(inputs, texel),
    }
}

/// `l_s + Σ_j (l_{s,j} / π) max(0, n·l_j) k_v`: the exposure before `k_a` and the clamp.
fn unscaled_exposure(inputs: &ShadingInputs, texel: &ShadingTexel) -> f32 {
    let n = texel.normal.normalize_or_zero();
    let mut e = inputs.ambient_intensity;
    for (direction, intensity, _) in inputs.lights_at(texel.position) {
        e +=
            (intensity / std::f32::consts::PI) * n.dot(direction).max(0.0) * texel.curvature_weight;
    }
    e
}

/// What `k_s c_d` is multiplied by: the continuous lighting term of formula 15
/// (`Reflectance`), or the mean light colour `c̄_l` (`Lit`).
fn lighting(inputs: &ShadingInputs, texel: &ShadingTexel) -> Vec3 {
    match inputs.style.step_input {
        StepInput::Reflectance => {
            let n = texel.normal.normalize_or_zero();
            let pi = std::f32::consts::PI;
            let mut light = inputs.ambient_intensity * inputs.ambient_color;
            for (direction, intensity, color) in inputs.lights_at(texel.position) {
                let cosine = n.dot(direction).max(0.0);
                light += (intensity * color) * (cosine * texel.curvature_weight / pi);
            }
            light
        }
        StepInput::Lit => inputs.mean_light_color(),
    }
}

/// The step input may change by at most this much across a pixel where a band edge is still
/// anti-aliased (`glsl/shade.frag`); a steeper change is a discontinuity, left hard.
pub const MAX_EDGE_WIDTH: f32 = 0.25;

/// Neighbours whose linear depths differ by more than this fraction are different surfaces,
/// and the step input's derivative across them is not used (`glsl/shade.frag`).
pub const DEPTH_JUMP: f32 = 0.05;

/// The width of the band edges at every pixel of a G-buffer readback, as the shading pass
/// computes it: the step input's change across one pixel, from the fine derivatives of its
/// 2 × 2 quad (`dFdxFine` at pixel (x, y) is the input at (x | 1, y) minus at (x & !1, y)),
/// where the quad lies on one continuous surface (no ground in it, no depth jump, a change
/// of at most [`MAX_EDGE_WIDTH`]), and at least the material's `steps.feather`. 0 on the
/// ground.
pub fn edge_widths(
    inputs: &ShadingInputs,
    g: &crate::frame::renderer::GBufferReadback,
    lens: Lens,
) -> Vec<f32> {
    let (w, h) = (g.width as usize, g.height as usize);
    let texels: Vec<Option<ShadingTexel>> =
        (0..w * h).map(|i| ShadingTexel::of(g, i, lens)).collect();
    // The GPU's background input is whatever its arithmetic makes of the cleared texel; it
    // only matters through the continuity test, which rejects the quad anyway.
    // The derivative is of the step input before the material's m.k_a and the clamp, times
    // m.k_a (as the shader takes it).
    let input: Vec<f32> =
        texels.iter().map(|t| t.as_ref().map_or(0.0, |t| unscaled_input(inputs, t))).collect();
    let depth: Vec<f32> = texels.iter().map(|t| t.as_ref().map_or(0.0, |_| 1.0)).collect();
    let depth: Vec<f32> = depth.iter().zip(&g.surface).map(|(m, s)| m * s[0]).collect();
    // A quad's partner outside the image (an odd width or height) is a helper invocation
    // that reads zeros: the ground.
    let at =
        |values: &[f32], x: usize, y: usize| if x < w && y < h { values[y * w + x] } else { 0.0 };
    let fine = |values: &[f32], x: usize, y: usize| {
        let dx = at(values, x | 1, y) - at(values, x & !1, y);
        let dy = at(values, x, y | 1) - at(values, x, y & !1);
        (dx, dy)
    };
    (0..w * h)
        .map(|i| {
            let Some(texel) = &texels[i] else { return 0.0 };
            let (x, y) = (i % w, i / w);
            let (dzx, dzy) = fine(&depth, x, y);
            let (dx, dy) = fine(&input, x, y);
            let width = texel.material_ambient_factor * (dx * dx + dy * dy).sqrt();
            let continuous =
                dzx.abs().max(dzy.abs()) <= DEPTH_JUMP * depth[i] && width <= MAX_EDGE_WIDTH;
            let feather = inputs.steps_of(texel.material).feather;
            if continuous { width } else { 0.0 }.max(feather)
        })
        .collect()
}

/// The exposure `E` the `Lit` input steps (for tests that need its distance to a threshold).
pub fn exposure(inputs: &ShadingInputs, texel: &ShadingTexel) -> f32 {
    (texel.ambient_factor * unscaled_exposure(inputs, texel)).clamp(0.0, 1.0)
}

/// One pixel of the G-buffer as the edge tests see it.
struct EdgeTexel {
    geometry: bool,
    depth: f32,
    position: Vec3,
    n_dot_v: f32,
    facet: Vec3,
    grazing: f32,
    material: f32,
}

fn edge_texel(
    g: &crate::frame::renderer::GBufferReadback,
    params: &EdgeParams,
    x: u32,
    y: u32,
) -> EdgeTexel {
    let i = (y * g.width + x) as usize;
    let depth = g.surface[i][0];
    let ray = params.lens.ray(x, y, params.width, params.height);
    // Only the sign of n·v matters, and the G-buffer keeps only that.
    let n_dot_v = g.facing[i];
    let [fx, fy, fz, material] = g.facet[i];
    let facet = Vec3::new(fx, fy, fz);
    let facet_length = facet.length();
    let facet_ok = facet_length > 0.5 && facet_length < 2.0;
    let facet = if facet_ok { facet / facet_length } else { Vec3::ZERO };
    let f_dot_ray = facet.dot(ray);
    let cos2 = f_dot_ray * f_dot_ray / ray.dot(ray);
    let grazing =
        if facet_ok { ((1.0 - cos2).max(0.0) / cos2.max(1e-6)).sqrt().min(1e3) } else { 0.0 };
    EdgeTexel {
        geometry: depth > 0.0,
        depth,
        position: params.lens.position(x, y, params.width, params.height, depth),
        n_dot_v,
        facet,
        grazing,
        material,
    }
}

/// How far apart in depth two neighbours on one surface may be (`jump_limit` of
/// `glsl/edges.comp`): τ_z of the nearer depth, and twice a pixel's footprint (depth · pixel
/// angle in perspective, the pixel's size in parallel) times the grazing angle's tangent.
fn jump_limit(near: f32, grazing: f32, params: &EdgeParams) -> f32 {
    if params.lens.orthographic {
        params.depth_threshold * near + 2.0 * params.pixel_angle * grazing
    } else {
        (params.depth_threshold + 2.0 * params.pixel_angle * grazing) * near
    }
}

fn pair_edges(p: &EdgeTexel, q: &EdgeTexel, q_after_p: bool, params: &EdgeParams) -> u32 {
    use crate::vk::shaders::shared::{EDGE_CONCAVE, EDGE_CREASE, EDGE_MATERIAL, EDGE_SILHOUETTE};
    if !p.geometry {
        return 0;
    }
    if !q.geometry {
        // A host surface at q (a negative depth) not clearly behind p hides the model there:
        // the cut draws no silhouette unless the style asks.
        if q.depth < 0.0 && !params.host_cuts {
            let host = -q.depth;
            if host - p.depth <= jump_limit(p.depth.min(host), p.grazing, params) {
                return 0;
            }
        }
        return EDGE_SILHOUETTE;
    }
    let nearer = p.depth < q.depth || (p.depth == q.depth && q_after_p);
    if !nearer {
        return 0;
    }
    let mut bits = 0;
    if p.n_dot_v * q.n_dot_v < 0.0 {
        bits |= EDGE_SILHOUETTE;
    }
    let limit = jump_limit(p.depth.min(q.depth), p.grazing.min(q.grazing), params);
    if (p.depth - q.depth).abs() > limit {
        bits |= EDGE_SILHOUETTE;
    } else if p.facet != Vec3::ZERO && q.facet != Vec3::ZERO {
        let concave = (q.position - p.position).dot(p.facet) > 0.0;
        let limit = if concave { params.concave_limit } else { params.convex_limit };
        if p.facet.dot(q.facet) < limit {
            bits |= EDGE_CREASE | if concave { EDGE_CONCAVE } else { 0 };
        }
    }
    if p.material != q.material {
        bits |= EDGE_MATERIAL;
    }
    bits
}

/// SPEC §4's line tests on a G-buffer readback: per pixel, the `EDGE_*` bits of
/// `glsl/shared.h` — what the edge-detection pass writes.
///
/// For a pixel p and each 4-neighbour q inside the image, with the pair's line on its nearer
/// pixel (ties: on p when q is to the right or below): a silhouette where q is background,
/// n·v changes sign, or the linear depths differ by more than
/// `(τ_z + 2 · pixel angle · tan θ) · min(z_p, z_q)` (θ the larger angle between a facet and
/// its view ray: a plane seen edge-on steps by about `z · pixel angle · tan θ` a pixel);
/// otherwise a crease where the facet normals' dot product is below the limit for the pair's
/// kind (concave when q lies above p's plane); and a material boundary where the ids differ.
pub fn edge_flags(g: &crate::frame::renderer::GBufferReadback, params: &EdgeParams) -> Vec<u32> {
    let (w, h) = (g.width, g.height);
    let mut flags = vec![0u32; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let p = edge_texel(g, params, x, y);
            let mut bits = 0;
            let neighbours = [(1i64, 0i64, true), (0, 1, true), (-1, 0, false), (0, -1, false)];
            for (dx, dy, after) in neighbours {
                let (qx, qy) = (x as i64 + dx, y as i64 + dy);
                if qx < 0 || qy < 0 || qx >= w as i64 || qy >= h as i64 {
                    continue;
                }
                let q = edge_texel(g, params, qx as u32, qy as u32);
                bits |= pair_edges(&p, &q, after, params);
            }
            let m = if p.geometry { p.material.max(0.0) as u32 } else { 0 };
            let material = m << crate::vk::shaders::shared::EDGE_MATERIAL_SHIFT;
            flags[(y * w + x) as usize] = if bits != 0 { bits | material } else { 0 };
        }
    }
    drop_specks(&mut flags, w, h, params.min_length_px);
    flags
}

/// The speck filter of `src/passes/specks.rs` on edge flags (`lines.min_length`, `length`
/// pixels on the output; under 2 nothing): per 8 × 4 block and per line type it carries
/// (silhouette, crease, material boundary), the count of that type's flagged pixels within
/// `length − 1` pixels of the block in x and in y; under `length`, the type's bits are taken
/// off the block's pixels (a crease's concave bit with it; a pixel left with no line is 0).
pub fn drop_specks(flags: &mut [u32], width: u32, height: u32, length: u32) {
    use crate::vk::shaders::shared::{
        EDGE_CREASE, EDGE_MATERIAL, EDGE_SILHOUETTE, LINE_MASK_HEIGHT, LINE_MASK_WIDTH,
    };
    let length = length.min(crate::passes::specks::MAX_LENGTH_PX);
    if length < 2 {
        return;
    }
    let (bw, bh) = (LINE_MASK_WIDTH, LINE_MASK_HEIGHT);
    let (blocks_x, blocks_y) = (width.div_ceil(bw), height.div_ceil(bh));
    let types = [EDGE_SILHOUETTE, EDGE_CREASE, EDGE_MATERIAL];
    let at = |x: i64, y: i64| -> u32 {
        let inside = x >= 0 && y >= 0 && x < width as i64 && y < height as i64;
        if inside {
            flags[(y as u32 * width + x as u32) as usize]
        } else {
            0
        }
    };
    let radius = length as i64 - 1;
    let mut off = vec![0u32; (blocks_x * blocks_y) as usize];
    for by in 0..blocks_y as i64 {
        for bx in 0..blocks_x as i64 {
            let (x0, y0) = (bx * bw as i64, by * bh as i64);
            for bit in types {
                let carried =
                    (y0..y0 + bh as i64).any(|y| (x0..x0 + bw as i64).any(|x| at(x, y) & bit != 0));
                if !carried {
                    continue;
                }
                let mut count = 0u32;
                for y in y0 - radius..y0 + bh as i64 + radius {
                    for x in x0 - radius..x0 + bw as i64 + radius {
                        count += (at(x, y) & bit != 0) as u32;
                    }
                }
                if count < length {
                    off[(by as u32 * blocks_x + bx as u32) as usize] |= bit;
                }
            }
        }
    }
    for y in 0..height {
        for x in 0..width {
            let mut bits = off[((y / bh) * blocks_x + x / bw) as usize];
            if bits & EDGE_CREASE != 0 {
                bits |= crate::vk::shaders::shared::EDGE_CONCAVE;
            }
            let flag = &mut flags[(y * width + x) as usize];
            if *flag & bits != 0 {
                let kept = *flag & !bits;
                *flag = if kept & crate::vk::shaders::shared::EDGE_LINES != 0 { kept } else { 0 };
            }
        }
    }
}

/// Whether a pixel of edge flags `bits` seeds the distance field, that is whether the wash and
/// the water line measure their distance to it: it carries a silhouette, a material boundary
/// or a valley (a concave crease), where a painter deepens the colour; a ridge (a convex
/// crease) carries ink only.
pub fn wash_seed(bits: u32) -> bool {
    use crate::vk::shaders::shared::{EDGE_CONCAVE, EDGE_CREASE, EDGE_WASH_LINES};
    let valley = EDGE_CREASE | EDGE_CONCAVE;
    bits & EDGE_WASH_LINES != 0 || bits & valley == valley
}

/// The composite's ink coverage per pixel (silhouette, crease, material) from edge flags: the
/// overlap of the pixel `[−0.5, 0.5]` with the line's cross-section `[d − w/2, d + w/2]`, with
/// `d` the distance to the nearest pixel carrying the line within `radius` pixels (per axis;
/// the first in row order among equally near ones) and `w` the width in pixels (0: off) of
/// that pixel's material, `widths[material id]` (ids past the end take `widths[0]`).
pub fn ink_coverage(
    flags: &[u32],
    width: u32,
    height: u32,
    widths: &[[f32; 3]],
    radius: u32,
) -> Vec<[f32; 3]> {
    ink(flags, width, height, widths, radius).into_iter().map(|t| t.coverage).collect()
}

/// One pixel's ink: each line type's coverage and the material whose ink it is (the
/// material of the nearest pixel carrying the line; 0 where none is within reach).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InkTexel {
    /// Silhouette, crease, material-boundary coverage in [0, 1].
    pub coverage: [f32; 3],
    /// Silhouette, crease, material-boundary ink's material id.
    pub owner: [u32; 3],
}

/// [`ink_coverage`] with the material each line type's ink is of.
pub fn ink(
    flags: &[u32],
    width: u32,
    height: u32,
    widths: &[[f32; 3]],
    radius: u32,
) -> Vec<InkTexel> {
    use crate::vk::shaders::shared::{
        EDGE_CREASE, EDGE_MATERIAL, EDGE_MATERIAL_SHIFT, EDGE_SILHOUETTE,
    };
    let r = radius as i64;
    let widths_of = |m: u32| widths.get(m as usize).or(widths.first()).copied().unwrap_or([0.0; 3]);
    let mut out = Vec::with_capacity(flags.len());
    for y in 0..height as i64 {
        for x in 0..width as i64 {
            let mut nearest = [1e9f32; 3];
            let mut owner = [0u32; 3];
            for dy in -r..=r {
                for dx in -r..=r {
                    let qx = (x + dx).clamp(0, width as i64 - 1);
                    let qy = (y + dy).clamp(0, height as i64 - 1);
                    let bits = flags[(qy * width as i64 + qx) as usize];
                    let d2 = (dx * dx + dy * dy) as f32;
                    for (t, bit) in [EDGE_SILHOUETTE, EDGE_CREASE, EDGE_MATERIAL].iter().enumerate()
                    {
                        if bits & bit != 0 && d2 < nearest[t] {
                            nearest[t] = d2;
                            owner[t] = bits >> EDGE_MATERIAL_SHIFT;
                        }
                    }
                }
            }
            let mut coverage = [0.0; 3];
            for t in 0..3 {
                let w = widths_of(owner[t])[t];
                if w > 0.0 {
                    let (d, half) = (nearest[t].sqrt(), 0.5 * w);
                    coverage[t] = ((d + half).min(0.5) - (d - half).max(-0.5)).clamp(0.0, 1.0);
                }
            }
            out.push(InkTexel { coverage, owner });
        }
    }
    out
}

/// The distance in pixels from each pixel of a `width` × `height` image to the nearest line
/// the wash and the water line follow, as the composite measures it (SPEC §2: exact where the
/// picture needs it, approximate where it is soft): the smaller of the exact distance to the
/// nearest pixel of `mask` at most `radius` pixels away in x and in y (the water line's reach;
/// `None`: the wash alone, which does not look) and the distance to `seeds[i]`, the line pixel
/// the pixel's block found ([`crate::Renderer::read_nearest_lines`]); 1e9 where neither finds
/// one.
pub fn line_distances(
    mask: &[bool],
    seeds: &[Option<(u32, u32)>],
    width: u32,
    height: u32,
    radius: Option<u32>,
) -> Vec<f32> {
    let distance = |(x, y): (i64, i64), (sx, sy): (i64, i64)| {
        (((sx - x).pow(2) + (sy - y).pow(2)) as f32).sqrt()
    };
    let (w, h) = (width as i64, height as i64);
    (0..w * h)
        .map(|i| {
            let p = (i % w, i / w);
            let seed = seeds[i as usize];
            let mut d = seed.map_or(1e9, |(sx, sy)| distance(p, (sx as i64, sy as i64)));
            let r = radius.map_or(-1, |r| r as i64);
            for qy in (p.1 - r).max(0)..=(p.1 + r).min(h - 1) {
                for qx in (p.0 - r).max(0)..=(p.0 + r).min(w - 1) {
                    if mask[(qy * w + qx) as usize] {
                        d = d.min(distance(p, (qx, qy)));
                    }
                }
            }
            d
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::style::Style;

    #[test]
    fn srgb_round_trips_every_byte() {
        for v in 0..=255u8 {
            let c = v as f32 / 255.0;
            assert_eq!((linear_to_srgb(srgb_to_linear(c)) * 255.0).round() as u8, v);
        }
    }

    #[test]
    fn half_floats_decode() {
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x3555), 0.333_251_95);
        assert_eq!(f16_to_f32(0x0001), 2f32.powi(-24));
        assert!(f16_to_f32(0x7e00).is_nan());
    }

    #[test]
    fn curvature_weight_darkens_only_concave() {
        assert_eq!(curvature_weight(5.0, 0.4), 1.0);
        assert_eq!(curvature_weight(0.0, 0.4), 1.0);
        assert!((curvature_weight(-CURVATURE_SATURATION, 0.4) - 0.6).abs() < 1e-6);
        assert!((curvature_weight(-100.0, 0.4) - 0.6).abs() < 1e-6);
        assert_eq!(curvature_weight(-100.0, 0.0), 1.0);
    }

    #[test]
    fn lit_exposure_with_white_lights_is_stepped_diffuse() {
        let style = Style::gongbi();
        let inputs = ShadingInputs {
            material_steps: Vec::new(),
            ambient_intensity: 0.2,
            ambient_color: Vec3::ONE,
            lights: vec![ViewLight {
                direction: Vec3::Z,
                intensity: 0.8 * std::f32::consts::PI,
                color: Vec3::ONE,
            }],
            points: Vec::new(),
            style,
        };
        let texel = |nz: f32| ShadingTexel {
            material: 0,
            material_ambient_factor: 1.0,
            ambient_texture: 1.0,
            normal: Vec3::new((1.0 - nz * nz).sqrt(), 0.0, nz),
            curvature_weight: 1.0,
            ambient_factor: 1.0,
            diffuse: Vec3::new(0.5, 0.25, 1.0),
            position: Vec3::new(0.0, 0.0, -5.0),
        };
        // E = 0.2 + 0.8 cos: 1.0 → level 4, 0.5 (E 0.6) → 2, 0 (E 0.2) → 1.
        for (nz, level) in [(1.0, 4), (0.5, 2), (0.0, 1)] {
            let (index, radiance) = shade(&inputs, &texel(nz));
            assert_eq!(index, level);
            let k_s = inputs.style.steps.levels[level];
            assert!((radiance - k_s * Vec3::new(0.5, 0.25, 1.0)).length() < 1e-6);
        }
    }

    #[test]
    fn a_point_light_shines_from_where_it_is() {
        let inputs = ShadingInputs {
            material_steps: Vec::new(),
            ambient_intensity: 0.0,
            ambient_color: Vec3::ONE,
            lights: Vec::new(),
            points: vec![ViewPointLight {
                position: Vec3::new(3.0, 0.0, -5.0),
                intensity: std::f32::consts::PI,
                color: Vec3::ONE,
            }],
            style: Style::gongbi(),
        };
        let at = |position: Vec3, normal: Vec3| ShadingTexel {
            material: 0,
            material_ambient_factor: 1.0,
            ambient_texture: 1.0,
            normal,
            curvature_weight: 1.0,
            ambient_factor: 1.0,
            diffuse: Vec3::ONE,
            position,
        };
        // Facing it straight: exposure 1; at 60° from it: 0.5; behind it: 0; on it: 0.
        let facing = at(Vec3::new(0.0, 0.0, -5.0), Vec3::X);
        assert!((exposure(&inputs, &facing) - 1.0).abs() < 1e-6);
        let slanted = at(Vec3::new(0.0, 3.0 * 3f32.sqrt(), -5.0), Vec3::X);
        assert!((exposure(&inputs, &slanted) - 0.5).abs() < 1e-6);
        assert_eq!(exposure(&inputs, &at(Vec3::new(6.0, 0.0, -5.0), Vec3::X)), 0.0);
        assert_eq!(exposure(&inputs, &at(Vec3::new(3.0, 0.0, -5.0), Vec3::X)), 0.0);
        assert_eq!(inputs.mean_light_color(), Vec3::ONE);
    }

    #[test]
    fn reflectance_is_formula_15() {
        let inputs = ShadingInputs {
            material_steps: Vec::new(),
            ambient_intensity: 0.5,
            ambient_color: Vec3::new(1.0, 0.5, 0.25),
            lights: vec![ViewLight { direction: Vec3::Y, intensity: 2.0, color: Vec3::ONE }],
            points: Vec::new(),
            style: Style::paper(),
        };
        let texel = ShadingTexel {
            material: 0,
            material_ambient_factor: 1.0,
            ambient_texture: 1.0,
            normal: Vec3::Y * 3.0,
            curvature_weight: 0.5,
            ambient_factor: 0.5,
            diffuse: Vec3::ONE,
            position: Vec3::new(0.0, 0.0, -5.0),
        };
        let (index, radiance) = shade(&inputs, &texel);
        assert_eq!(index, 2); // k_a 0.5 → k_s 0.6
        let expected =
            0.6 * Vec3::new(0.5, 0.25, 0.125) + Vec3::splat(0.6 / std::f32::consts::PI * 2.0 * 0.5);
        assert!((radiance - expected).length() < 1e-6);
    }
}
