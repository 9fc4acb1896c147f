//! `#[repr(C)]` mirrors of the structs in `glsl/shared.h` (std140 / push-constant layout).

pub(crate) use crate::vk::memory::{bytes_of, slice_bytes};
use crate::vk::shaders::shared::{MAX_DIRECTIONAL_LIGHTS, MAX_POINT_LIGHTS, MAX_STEP_LEVELS};

/// `FrameUniforms` of `glsl/shared.h`: one frame's inputs.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct FrameUniforms {
    /// World → view.
    pub view: [[f32; 4]; 4],
    /// View → Vulkan clip space.
    pub proj: [[f32; 4]; 4],
    /// rgb: ambient colour, a: ambient intensity.
    pub ambient: [f32; 4],
    /// xyz: unit direction towards each light, view space.
    pub light_dir: [[f32; 4]; MAX_DIRECTIONAL_LIGHTS as usize],
    /// rgb: colour, a: intensity of each light.
    pub light_color: [[f32; 4]; MAX_DIRECTIONAL_LIGHTS as usize],
    /// xyz: each point light's position, view space.
    pub point_position: [[f32; 4]; MAX_POINT_LIGHTS as usize],
    /// rgb: colour, a: intensity of each point light.
    pub point_color: [[f32; 4]; MAX_POINT_LIGHTS as usize],
    /// rgb: the intensity-weighted mean light colour.
    pub mean_light: [f32; 4],
    /// rgb: ground colour, linear.
    pub paper: [f32; 4],
    /// x: threads per output pixel (0: plain ground), y: weave contrast, z: slub, w: ageing.
    pub silk: [f32; 4],
    /// xy: the silk image's size on the output in pixels; z: 1 when an image replaces the
    /// weave.
    pub silk_image: [f32; 4],
    /// rgb: the silk image's mean colour, linear.
    pub silk_mean: [f32; 4],
    /// x: the water line's width in pixels (0: off); y: the widest ink's half width in
    /// pixels (where the water line starts); z: how much its width wanders (0 to 1).
    pub water_line: [f32; 4],
    /// x: the distance in pixels the distance view shows as white.
    pub distance_view: [f32; 4],
    /// The style's silhouette, crease, material: rgb ink (linear), a: width in pixels (0:
    /// off). Object-space lines are drawn with these; screen-space lines with their
    /// material's ([`MaterialStyle::ink`]).
    pub ink: [[f32; 4]; 3],
    /// x, y: the facet-normal dot below which a convex / concave pair is a crease; z: τ_z;
    /// w: the angle one pixel subtends vertically (radians).
    pub edge_params: [f32; 4],
    /// x, y: the linear depths the depth view shows as black and white.
    pub depth_range: [f32; 4],
    /// Every material's entry of the material table, when they are all alike: the passes then
    /// read this, not the table.
    pub material: MaterialStyle,
    /// Output size in pixels.
    pub extent: [f32; 2],
    /// tan(fov_x / 2), tan(fov_y / 2); for an orthographic camera the view's half width and
    /// half height in world units ([`crate::check::reference::Lens`]).
    pub tan_half_fov: [f32; 2],
    /// The style's curvature strength σ.
    pub curvature_strength: f32,
    /// 1: the G-buffer shades from the shading-field stream (the style smooths); 0: from the
    /// vertices' own normals and curvature.
    pub smoothed: f32,
    /// 1: the camera is orthographic (parallel rays along −z); 0: perspective.
    pub orthographic: f32,
    /// 1: where a host surface cuts in front of the model a silhouette is drawn along the cut
    /// (`lines.host_cuts`); 0: none.
    pub host_cuts: f32,
    /// Suggestive contour, ridge, valley: rgb ink (linear), a: width in pixels (0: off).
    pub interior_ink: [[f32; 4]; 3],
    /// x, y, z: the interior line types' thresholds.
    pub interior_params: [f32; 4],
    /// Brush strokes: x the profiles' taper in pixels (`lines.stroke_taper`); y the outer
    /// contour's weight (`lines.outer_weight`); z, w unused.
    pub strokes: [f32; 4],
    /// x, y, z: the silhouette's, crease's and material boundary's width profiles
    /// (`PROFILE_*`); w unused.
    pub profiles: [f32; 4],
    /// x, y, z: the suggestive contour's, ridge's and valley's width profiles.
    pub interior_profiles: [f32; 4],
    /// The silk's weave: x the threads' irregularity (`silk.irregularity`), y its stains
    /// (`silk.stains`); z, w unused.
    pub silk_weave: [f32; 4],
}

/// `MaterialStyle` of `glsl/shared.h`: how one material is painted (std430).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialStyle {
    /// Step thresholds, four per vec4, increasing; unused ones +∞.
    pub thresholds: [[f32; 4]; MAX_STEP_LEVELS as usize / 4],
    /// Step levels, four per vec4.
    pub levels: [[f32; 4]; MAX_STEP_LEVELS as usize / 4],
    /// Silhouette, crease, material: rgb ink (linear), a: width in pixels (0: off).
    pub ink: [[f32; 4]; 3],
    /// x: the wash's distance in pixels (0: off), y: its strength, z: its curve; w: the
    /// steps' feather.
    pub wash: [f32; 4],
    /// x: the ambient factor `m.k_a` (the style's override applied), in [0, 1]: `k_a` is it
    /// times the G-buffer's texture factor `t(uv)`; y, z, w: the silhouette's, crease's and
    /// material boundary's width profiles (`PROFILE_*`) for object-space lines.
    pub factors: [f32; 4],
    /// Suggestive contour, ridge, valley: rgb ink (linear), a: width in pixels (0: off).
    pub interior_ink: [[f32; 4]; 3],
    /// x, y, z: the suggestive contour's, ridge's and valley's width profiles; w unused.
    pub interior_profiles: [f32; 4],
    /// rgb: the style's pigment (linear), a: 1 where it paints the material in place of the
    /// G-buffer's colour (an unpainted material, [`crate::scene::Material::painted`]).
    pub pigment: [f32; 4],
    /// x: the wash's reach as a share of the local form's width (`wash.share`; 0: the wash's
    /// distance alone); y, z, w unused.
    pub form: [f32; 4],
}

/// One instance of an instanced mesh, as the G-buffer's instanced vertex shader reads it
/// (binding 2, per instance, locations 6–11): the rows of the affine matrix world ← mesh, then
/// the rows of the matrix that takes normals (its cofactor matrix, turned back where it
/// mirrors, scaled so that its largest entry is 1: the shader normalises). 96 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InstanceData {
    /// Rows of the model matrix (world ← mesh); the fourth row is (0, 0, 0, 1).
    pub model: [[f32; 4]; 3],
    /// Rows of the normal matrix; `w` unused.
    pub normal: [[f32; 4]; 3],
}

impl InstanceData {
    /// The instance data of the affine `transform`, and whether it mirrors.
    pub fn of(transform: glam::Mat4) -> (InstanceData, bool) {
        let m = transform.transpose().to_cols_array_2d();
        let (normal, mirrored) = crate::scene::normal_matrix(transform.as_dmat4());
        let scale = normal.to_cols_array().iter().fold(0.0f64, |a, &c| a.max(c.abs()));
        let rows = normal.transpose().to_cols_array_2d();
        let row = |r: [f64; 3]| {
            let [x, y, z] = r.map(|c| if scale > 0.0 { (c / scale) as f32 } else { 0.0 });
            [x, y, z, 0.0]
        };
        let data = InstanceData { model: [m[0], m[1], m[2]], normal: rows.map(row) };
        (data, mirrored)
    }
}

/// `MaterialUniforms` of `glsl/shared.h`: per-draw push constants.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct MaterialUniforms {
    /// rgb: diffuse colour (linear).
    pub diffuse: [f32; 4],
    /// Padding (the ambient factor `m.k_a` is the material table's,
    /// [`MaterialStyle::factors`]).
    pub _pad: f32,
    /// 1 when the diffuse texture is bound.
    pub has_diffuse_texture: u32,
    /// 1 when the ambient-factor texture is bound.
    pub has_ambient_texture: u32,
    /// The material id written to the G-buffer.
    pub index: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_std140_sizes_in_shared_h() {
        // std140: 2 mat4 + vec4 + 2 × 4 vec4 (directional) + 2 × 4 vec4 (point) + 12 vec4
        // + a material + 2 vec2 + 4 float + 4 vec4 (interior lines) + 3 vec4 (strokes) + vec4
        // (the weave).
        assert_eq!(
            std::mem::size_of::<FrameUniforms>(),
            128 + 16 + 128 + 128 + 192 + 304 + 16 + 16 + 64 + 48 + 16
        );
        // std430: 4 + 4 vec4 (steps) + 3 vec4 (ink) + 2 vec4 + 4 vec4 (interior lines)
        // + 2 vec4 (the pigment, the form).
        assert_eq!(std::mem::size_of::<MaterialStyle>(), 64 + 64 + 48 + 32 + 64 + 32);
        assert_eq!(std::mem::size_of::<MaterialUniforms>(), 32);
        assert_eq!(std::mem::size_of::<crate::scene::Vertex>(), 40);
        assert_eq!(MAX_STEP_LEVELS % 4, 0);
    }
}
