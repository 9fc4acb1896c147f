//! The style: every knob of the look, with the paper's numbers as defaults.
//!
//! A [`Style`] is one serde struct; [`Style::from_toml`] reads it from a style file (see
//! [`crate::style_file`] and `assets/styles/*.toml`), where every key is optional and takes the
//! value of the preset the file names. Colours are `"#RRGGBB"` sRGB strings in files and
//! `[f32; 3]` sRGB in [0, 1] here ([`srgb_hex`]).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::scene::{AmbientLight, DirectionalLight, Lights, PointLight};
use crate::shaders::shared::MAX_STEP_LEVELS;

/// What the step function is applied to (SPEC §3). In style files `"reflectance"` or `"lit"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepInput {
    /// The paper literally: `k_s = k_s(k_a)`, the lighting term stays continuous.
    Reflectance,
    /// The layered-wash look: the scalar exposure `E` (ambient plus Lambert, times `k_a`) is
    /// stepped, so light falls off in flat bands.
    Lit,
}

/// The step function `k_s`: `levels[i]` for inputs above `thresholds[i - 1]` and at most
/// `thresholds[i]` (an input equal to a threshold takes the lower level).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepFunction {
    /// The thresholds, unitless (the step input's scale, 0 to 1 for in-range inputs): finite,
    /// strictly increasing, one fewer than the levels. Default the paper's 0.18, 0.46, 0.71,
    /// 0.84.
    pub thresholds: Vec<f32>,
    /// The levels `k_s`, darkest band first: unitless factors, finite and ≥ 0, 1 to
    /// [`MAX_STEP_LEVELS`] of them. Default the paper's 0.1, 0.3, 0.6, 0.8, 1.0.
    pub levels: Vec<f32>,
}

impl StepFunction {
    /// The paper's five steps: 0.1, 0.3, 0.6, 0.8, 1.0 at 0.18, 0.46, 0.71, 0.84.
    pub fn paper() -> Self {
        StepFunction {
            thresholds: vec![0.18, 0.46, 0.71, 0.84],
            levels: vec![0.1, 0.3, 0.6, 0.8, 1.0],
        }
    }

    /// Checks the counts (1 to [`MAX_STEP_LEVELS`] levels) and that the thresholds are finite
    /// and strictly increasing and the levels finite and non-negative.
    pub fn validate(&self) -> Result<()> {
        let n = self.levels.len();
        if n == 0 || n > MAX_STEP_LEVELS as usize {
            return Err(Error::invalid(
                "steps.levels",
                format!("{n} levels (allowed: 1 to {MAX_STEP_LEVELS})"),
            ));
        }
        if self.thresholds.len() + 1 != n {
            return Err(Error::invalid(
                "steps.thresholds",
                format!("{} thresholds for {n} levels (need {})", self.thresholds.len(), n - 1),
            ));
        }
        if self.thresholds.iter().any(|t| !t.is_finite())
            || self.thresholds.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(Error::invalid(
                "steps.thresholds",
                format!("{:?} (must be finite and strictly increasing)", self.thresholds),
            ));
        }
        if self.levels.iter().any(|l| !l.is_finite() || *l < 0.0) {
            return Err(Error::invalid(
                "steps.levels",
                format!("{:?} (must be finite and ≥ 0)", self.levels),
            ));
        }
        Ok(())
    }

    /// The index of the band `x` falls in: the number of thresholds strictly below `x`.
    /// NaN falls in band 0, as on the GPU.
    pub fn index(&self, x: f32) -> usize {
        self.thresholds.iter().filter(|&&t| x > t).count()
    }

    /// `k_s(x)`.
    pub fn level(&self, x: f32) -> f32 {
        self.levels[self.index(x)]
    }
}

impl Default for StepFunction {
    fn default() -> Self {
        Self::paper()
    }
}

/// One kind of ink line: whether it is drawn, how wide, in which ink.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineType {
    /// Drawn or not. Default true for every type.
    pub enabled: bool,
    /// Width in pixels at a 1080-pixel-high output; scales with the output height. Range
    /// (0, 4] at 1080 p; the scaled width is capped at [`MAX_LINE_WIDTH_PX`]. Default 1.6 for
    /// silhouettes, 1.1 for creases and material boundaries.
    pub width: f32,
    /// The ink, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default `#291F1A`, a warm
    /// brown-black.
    #[serde(with = "crate::style_file::hex_color")]
    pub ink: [f32; 3],
}

/// How silhouettes and creases are found (SPEC §4 and §5). In style files `"screen"` or
/// `"object"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LineMethod {
    /// The edge-detection pass: the tests of SPEC §4 between neighbouring G-buffer pixels.
    #[default]
    Screen,
    /// The paper's edge test on the mesh's own edges every frame (the contour pass), drawn as
    /// anti-aliased quads of uniform width: exact, sub-pixel lines; a material boundary is an
    /// edge between two seen faces of different materials. Costs 20 bytes of GPU memory per
    /// edge (about 1.5 edges per triangle) and 16 per welded vertex, built on the host from the renderer's copy of the
    /// positions and indices when the scene, its meshes or this method change. The wash and
    /// the water line measure their distance to these lines' centres, and the edge-detection
    /// pass does not run.
    Object,
}

/// The widest a line may be on the output, in pixels, after scaling with the output height.
pub const MAX_LINE_WIDTH_PX: f32 = crate::shaders::shared::MAX_INK_RADIUS as f32 * 2.0 + 1.0;

/// The ink outlines (SPEC §4): three line types and the thresholds that find them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lines {
    /// Silhouettes: n·v changes sign, geometry meets background, or depth jumps.
    pub silhouette: LineType,
    /// Creases: the angle between two faces (Blender's convention, 180° = flat) is below the
    /// threshold for its kind.
    pub crease: LineType,
    /// Material boundaries.
    pub material: LineType,
    /// How silhouettes and creases are found: `Screen` (default) or `Object`.
    pub method: LineMethod,
    /// Convex pairs of faces meeting at less than this are creases, degrees in (0, 180).
    /// Default 134.43° (Blender Freestyle's).
    pub convex_crease_deg: f32,
    /// Concave pairs (valleys) meeting at less than this are creases, degrees in (0, 180).
    /// Default 75° (the paper's valley rule).
    pub concave_crease_deg: f32,
    /// τ_z: neighbours whose linear depths differ by more than τ_z times the nearer one are a
    /// silhouette (scaled up at grazing angles). Range (0, 1], default 0.02.
    pub depth_threshold: f32,
}

impl Default for Lines {
    /// Dark brown-black ink (a little warm, like pine-soot ink on silk), silhouettes a little
    /// heavier than creases.
    fn default() -> Self {
        let ink = srgb_hex(0x291F1A);
        Lines {
            silhouette: LineType { enabled: true, width: 1.6, ink },
            crease: LineType { enabled: true, width: 1.1, ink },
            material: LineType { enabled: true, width: 1.1, ink },
            method: LineMethod::Screen,
            convex_crease_deg: 134.43,
            concave_crease_deg: 75.0,
            depth_threshold: 0.02,
        }
    }
}

impl Lines {
    /// Checks every value against its range.
    pub fn validate(&self) -> Result<()> {
        for (name, line) in [
            ("silhouette", &self.silhouette),
            ("crease", &self.crease),
            ("material", &self.material),
        ] {
            if !(line.width > 0.0 && line.width <= 4.0) {
                return Err(Error::invalid(
                    format!("lines.{name}.width"),
                    format!("{} (allowed: 0 < width ≤ 4 px at 1080 p)", line.width),
                ));
            }
            if line.ink.iter().any(|c| !(0.0..=1.0).contains(c)) {
                return Err(Error::invalid(
                    format!("lines.{name}.ink"),
                    format!("{:?} (each channel 0 to 1)", line.ink),
                ));
            }
        }
        for (name, deg) in [
            ("convex_crease_deg", self.convex_crease_deg),
            ("concave_crease_deg", self.concave_crease_deg),
        ] {
            if !(deg > 0.0 && deg < 180.0) {
                return Err(Error::invalid(
                    format!("lines.{name}"),
                    format!("{deg} (allowed: 0 < deg < 180)"),
                ));
            }
        }
        if !(self.depth_threshold > 0.0 && self.depth_threshold <= 1.0) {
            return Err(Error::invalid(
                "lines.depth_threshold",
                format!("{} (allowed: 0 < τ ≤ 1)", self.depth_threshold),
            ));
        }
        Ok(())
    }

    /// The widest enabled line on an output `height` pixels high.
    pub fn widest(&self, height: u32) -> f32 {
        let widths = self.scaled_widths(height);
        [self.silhouette, self.crease, self.material]
            .iter()
            .zip(widths)
            .filter(|(l, _)| l.enabled)
            .fold(0.0, |w, (_, lw)| f32::max(w, lw))
    }

    /// Each line type's width in pixels on an output `height` pixels high, capped at
    /// [`MAX_LINE_WIDTH_PX`].
    pub fn scaled_widths(&self, height: u32) -> [f32; 3] {
        let scale = height as f32 / 1080.0;
        [self.silhouette, self.crease, self.material]
            .map(|l| (l.width * scale).min(MAX_LINE_WIDTH_PX))
    }
}

/// The silk ground (SPEC §5): a procedural plain weave, fixed to the canvas, under everything.
/// Its base colour is [`Style::paper_color`]; the pigment is glazed over it (the weave shows
/// through the colour), the ink is not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Silk {
    /// Off: a plain ground of [`Style::paper_color`]. On in the `gongbi` preset, off in `paper`.
    pub enabled: bool,
    /// Warp (and weft) threads across the output's height, whatever its size. Range
    /// [16, 2000], default 240 (4.5 px a thread at 1080 p). Below 2 px a thread the weave
    /// fades out rather than alias.
    pub threads: f32,
    /// How much the weave modulates the brightness, [0, 0.5], default 0.08.
    pub contrast: f32,
    /// Slub: how irregular the threads' thickness is along their length, [0, 1], default 0.4.
    pub slub: f32,
    /// Ageing: the strength of a large, soft, warm-brown tint across the canvas, [0, 1],
    /// default 0.3.
    pub ageing: f32,
    /// An image (PNG or JPEG, sRGB) that replaces the procedural weave and its colour: tiled
    /// over the canvas, one image pixel per output pixel at 1080 p (scaled with the output
    /// height), the pigment glazed over it. Relative paths are taken from the working
    /// directory. Default none. A file that cannot be read is an error naming it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<std::path::PathBuf>,
}

impl Default for Silk {
    fn default() -> Self {
        Silk { enabled: true, threads: 240.0, contrast: 0.08, slub: 0.4, ageing: 0.3, image: None }
    }
}

impl Silk {
    /// Checks every value against its range.
    pub fn validate(&self) -> Result<()> {
        let ranges = [
            ("silk.threads", self.threads, 16.0, 2000.0),
            ("silk.contrast", self.contrast, 0.0, 0.5),
            ("silk.slub", self.slub, 0.0, 1.0),
            ("silk.ageing", self.ageing, 0.0, 1.0),
        ];
        for (key, value, lo, hi) in ranges {
            if !(lo..=hi).contains(&value) {
                return Err(Error::invalid(key, format!("{value} (allowed: {lo} to {hi})")));
            }
        }
        Ok(())
    }
}

/// 分染 graded wash (SPEC §5): each colour region deepens towards its outline, over a distance
/// from the ink lines measured by the distance-field pass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wash {
    /// Off: flat colour up to the line. On in the `gongbi` preset, off in `paper`.
    pub enabled: bool,
    /// How far in from a line the wash reaches, px at 1080 p (scaled with the output height).
    /// Range [1, 64], default 22.
    pub distance: f32,
    /// How much darker the colour is at the line: the colour is multiplied by
    /// `1 − strength · (1 − d / distance)^curve`. Range [0, 1], default 0.3.
    pub strength: f32,
    /// The falloff's exponent: 1 linear, above 1 hugging the line. Range [0.25, 4], default 1.6.
    pub curve: f32,
}

impl Default for Wash {
    fn default() -> Self {
        Wash { enabled: true, distance: 22.0, strength: 0.3, curve: 1.6 }
    }
}

/// 留水线 water line (SPEC §5): a thin unpainted gap between the colour and the ink, where the
/// silk shows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterLine {
    /// Off: the colour runs up to the ink. On in the `gongbi` preset, off in `paper`.
    pub enabled: bool,
    /// The gap's width, px at 1080 p (scaled with the output height). Range (0, 4], default 1.
    pub width: f32,
}

impl Default for WaterLine {
    fn default() -> Self {
        WaterLine { enabled: true, width: 1.0 }
    }
}

/// The coordinates a style's light directions are in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LightSpace {
    /// The camera's: x right, y up, z towards the viewer. The rig turns with the camera, so a
    /// model is lit alike from every side, as a painter lights the page. In style files
    /// `"view"`.
    View,
    /// The model file's own coordinates, as the scene's [`Lights`]: the rig stays with the
    /// model as the camera moves round it. In style files `"world"`.
    World,
}

/// The ambient light of a style's rig: SPEC §3's `l_s` and `c_l`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StyleAmbient {
    /// `l_s`, unitless, finite and ≥ 0. Default 0.12.
    pub intensity: f32,
    /// `c_l`, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default white.
    #[serde(with = "crate::style_file::hex_color")]
    pub color: [f32; 3],
}

impl Default for StyleAmbient {
    fn default() -> Self {
        let ambient = Lights::default().ambient;
        StyleAmbient { intensity: ambient.intensity, color: [1.0; 3] }
    }
}

/// A directional light of a style's rig: SPEC §3's `l_j`, `l_{s,j}` and `c_{l,j}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StyleLight {
    /// Towards the light, in the rig's [`LightSpace`]: finite, of any non-zero length
    /// (normalised on use). Default `[-0.45, 0.75, 0.5]`: from the upper left, in front.
    pub direction: [f32; 3],
    /// `l_{s,j}`, finite and ≥ 0. The Lambert term divides it by π: π lights a surface that
    /// faces it to an exposure of 1. Default 0.92 π ≈ 2.89.
    pub intensity: f32,
    /// `c_{l,j}`, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default white.
    #[serde(with = "crate::style_file::hex_color")]
    pub color: [f32; 3],
}

impl Default for StyleLight {
    fn default() -> Self {
        let key = Lights::default().directional[0];
        StyleLight { direction: [-0.45, 0.75, 0.5], intensity: key.intensity, color: [1.0; 3] }
    }
}

/// A point light of a style's rig (see [`crate::scene::PointLight`]: it does not fade with
/// distance).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StylePointLight {
    /// Where the light is, finite. In [`LightSpace::View`] an offset from the camera's target
    /// in units of the camera's distance to it (x right, y up, z towards the viewer), so a rig
    /// fits a model of any size; in [`LightSpace::World`] the model file's coordinates.
    /// Default `[-0.6, 0.6, 0.4]`: up and to the left of the target, a little in front.
    pub position: [f32; 3],
    /// `l_{s,j}`, finite and ≥ 0, as a directional light's. Default 0.92 π ≈ 2.89.
    pub intensity: f32,
    /// `c_{l,j}`, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default white.
    #[serde(with = "crate::style_file::hex_color")]
    pub color: [f32; 3],
}

impl Default for StylePointLight {
    fn default() -> Self {
        let key = StyleLight::default();
        StylePointLight { position: [-0.6, 0.6, 0.4], intensity: key.intensity, color: key.color }
    }
}

/// A light rig carried by the style. While a style has one, it lights the frame in place of the
/// scene's [`Lights`] (see [`crate::Renderer::set_lights`]): so a style file can hold the
/// lighting its bands are tuned for, and the command line and the demo can change it. In
/// style files the `[lights]` table; every key is optional, taking the defaults below.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StyleLights {
    /// What the directions are relative to. Default [`LightSpace::View`].
    pub space: LightSpace,
    /// The ambient light.
    pub ambient: StyleAmbient,
    /// 0 to [`crate::MAX_DIRECTIONAL_LIGHTS`] directional lights (`[[lights.directional]]`
    /// tables in style files; a file's list replaces the default's whole). Default one
    /// [`StyleLight::default`], the scene's default key light.
    pub directional: Vec<StyleLight>,
    /// 0 to [`crate::MAX_POINT_LIGHTS`] point lights (`[[lights.point]]` tables). Default
    /// none.
    pub point: Vec<StylePointLight>,
}

impl Default for StyleLights {
    fn default() -> Self {
        StyleLights {
            space: LightSpace::View,
            ambient: StyleAmbient::default(),
            directional: vec![StyleLight::default()],
            point: Vec::new(),
        }
    }
}

impl StyleLights {
    /// Checks the counts and that intensities are finite and ≥ 0, directions finite and
    /// non-zero, positions finite and colours in [0, 1].
    pub fn validate(&self) -> Result<()> {
        let counts = [
            ("directional", self.directional.len(), crate::MAX_DIRECTIONAL_LIGHTS),
            ("point", self.point.len(), crate::MAX_POINT_LIGHTS),
        ];
        for (kind, count, max) in counts {
            if count > max {
                let reason = format!("{count} lights (at most {max})");
                return Err(Error::invalid(format!("lights.{kind}"), reason));
            }
        }
        let lit = |light: &str, intensity: f32, color: &[f32; 3]| {
            if !(intensity.is_finite() && intensity >= 0.0) {
                let reason = format!("{intensity} (must be finite and ≥ 0)");
                return Err(Error::invalid(format!("{light}.intensity"), reason));
            }
            if color.iter().any(|v| !(0.0..=1.0).contains(v)) {
                return Err(Error::invalid(format!("{light}.color"), "each channel 0 to 1"));
            }
            Ok(())
        };
        lit("lights.ambient", self.ambient.intensity, &self.ambient.color)?;
        for (j, light) in self.directional.iter().enumerate() {
            let name = format!("lights.directional[{j}]");
            let direction = glam::Vec3::from(light.direction);
            if !direction.is_finite() || direction.length_squared() < 1e-12 {
                let reason = format!("{:?} (must be finite and not zero)", light.direction);
                return Err(Error::invalid(format!("{name}.direction"), reason));
            }
            lit(&name, light.intensity, &light.color)?;
        }
        for (j, light) in self.point.iter().enumerate() {
            let name = format!("lights.point[{j}]");
            if !glam::Vec3::from(light.position).is_finite() {
                let reason = format!("{:?} (must be finite)", light.position);
                return Err(Error::invalid(format!("{name}.position"), reason));
            }
            lit(&name, light.intensity, &light.color)?;
        }
        Ok(())
    }

    /// Scene lights as a world-space rig (colours encoded to sRGB, so light colours above 1
    /// are clamped): [`StyleLights::to_lights`] gives them back.
    pub fn from_lights(lights: &Lights) -> StyleLights {
        let srgb = |c: [f32; 3]| c.map(crate::reference::linear_to_srgb);
        StyleLights {
            space: LightSpace::World,
            ambient: StyleAmbient {
                intensity: lights.ambient.intensity,
                color: srgb(lights.ambient.color),
            },
            directional: lights
                .directional
                .iter()
                .map(|l| StyleLight {
                    direction: l.direction,
                    intensity: l.intensity,
                    color: srgb(l.color),
                })
                .collect(),
            point: lights
                .point
                .iter()
                .map(|l| StylePointLight {
                    position: l.position,
                    intensity: l.intensity,
                    color: srgb(l.color),
                })
                .collect(),
        }
    }

    /// The rig as scene lights (world coordinates, linear colours) for `camera`.
    pub fn to_lights(&self, camera: &crate::Camera) -> Lights {
        let to_world = camera.view().inverse();
        let distance = camera.eye.distance(camera.target);
        let linear = |c: [f32; 3]| c.map(crate::reference::srgb_to_linear);
        Lights {
            ambient: AmbientLight {
                intensity: self.ambient.intensity,
                color: linear(self.ambient.color),
            },
            directional: self
                .directional
                .iter()
                .map(|light| {
                    let direction = glam::Vec3::from(light.direction).normalize_or_zero();
                    let direction = match self.space {
                        LightSpace::View => to_world.transform_vector3(direction),
                        LightSpace::World => direction,
                    };
                    DirectionalLight {
                        direction: direction.to_array(),
                        intensity: light.intensity,
                        color: linear(light.color),
                    }
                })
                .collect(),
            point: self
                .point
                .iter()
                .map(|light| {
                    let offset = glam::Vec3::from(light.position);
                    let position = match self.space {
                        LightSpace::View => to_world.transform_point3(
                            glam::Vec3::new(0.0, 0.0, -distance) + offset * distance,
                        ),
                        LightSpace::World => offset,
                    };
                    PointLight {
                        position: position.to_array(),
                        intensity: light.intensity,
                        color: linear(light.color),
                    }
                })
                .collect(),
        }
    }
}

/// The look of a frame. `Style::default()` is the `gongbi` preset.
///
/// Serialized (TOML through [`Style::to_toml`] and [`Style::from_toml`], or any serde format)
/// with the field names as keys; every field but `lights` is required by plain serde, while a
/// style file may leave any key out to take its preset's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Style {
    /// What the step function is applied to: `"lit"` (default, the `gongbi` preset) or
    /// `"reflectance"` (the `paper` preset).
    pub step_input: StepInput,
    /// The step function.
    pub steps: StepFunction,
    /// σ, unitless: the curvature weight `k_v` spans `[1 − σ, 1]`, darkening concave folds; 0
    /// turns it off. Range [0, 1], default 0.35.
    pub curvature_strength: f32,
    /// The ground's colour (the silk's base colour, or the plain ground's), sRGB in [0, 1]
    /// (`"#RRGGBB"` in style files). Default `#ECE2CC`, a warm raw-silk tone.
    #[serde(with = "crate::style_file::hex_color")]
    pub paper_color: [f32; 3],
    /// The silk ground.
    pub silk: Silk,
    /// The graded wash towards the outlines.
    pub wash: Wash,
    /// The water line between colour and ink.
    pub water_line: WaterLine,
    /// Per-material overrides of the ambient factor `m.k_a`: (material name, unitless value in
    /// [0, 1]). In style files a table `[ambient_overrides]` of `name = value`; kept sorted by
    /// name when read from one. Default none.
    #[serde(with = "crate::style_file::overrides_table")]
    pub ambient_overrides: Vec<(String, f32)>,
    /// The ink outlines.
    pub lines: Lines,
    /// A light rig in place of the scene's lights; default none (the scene's). Neither preset
    /// has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lights: Option<StyleLights>,
}

impl Default for Style {
    fn default() -> Self {
        Self::gongbi()
    }
}

/// An sRGB colour written `0xRRGGBB`, as `[f32; 3]` in [0, 1]: the colours style files hold.
pub fn srgb_hex(rgb: u32) -> [f32; 3] {
    [16, 8, 0].map(|shift| ((rgb >> shift) & 0xFF) as f32 / 255.0)
}

/// The names [`Style::preset`] accepts.
pub const PRESETS: &[&str] = &["gongbi", "paper"];

impl Style {
    /// The default look: `Lit` steps with the paper's levels.
    pub fn gongbi() -> Self {
        Style {
            step_input: StepInput::Lit,
            steps: StepFunction::paper(),
            curvature_strength: 0.35,
            paper_color: srgb_hex(0xECE2CC),
            silk: Silk::default(),
            wash: Wash::default(),
            water_line: WaterLine::default(),
            ambient_overrides: Vec::new(),
            lines: Lines::default(),
            lights: None,
        }
    }

    /// Formula 15 literally: `Reflectance` steps with the paper's thresholds, on a plain
    /// ground.
    pub fn paper() -> Self {
        Style {
            step_input: StepInput::Reflectance,
            silk: Silk { enabled: false, ..Silk::default() },
            wash: Wash { enabled: false, ..Wash::default() },
            water_line: WaterLine { enabled: false, ..WaterLine::default() },
            ..Self::gongbi()
        }
    }

    /// A preset by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Result<Self> {
        match name {
            "gongbi" => Ok(Self::gongbi()),
            "paper" => Ok(Self::paper()),
            _ => Err(Error::invalid(
                "style",
                format!("unknown preset {name:?} (presets: {})", PRESETS.join(", ")),
            )),
        }
    }

    /// Checks every value against its allowed range.
    pub fn validate(&self) -> Result<()> {
        self.steps.validate()?;
        self.lines.validate()?;
        self.silk.validate()?;
        if let Some(lights) = &self.lights {
            lights.validate()?;
        }
        let ranges = [
            ("wash.distance", self.wash.distance, 1.0, 64.0),
            ("wash.strength", self.wash.strength, 0.0, 1.0),
            ("wash.curve", self.wash.curve, 0.25, 4.0),
            ("water_line.width", self.water_line.width, 0.0, 4.0),
        ];
        for (key, value, lo, hi) in ranges {
            if !(lo..=hi).contains(&value) || (key == "water_line.width" && value == 0.0) {
                return Err(Error::invalid(key, format!("{value} (allowed: {lo} to {hi})")));
            }
        }
        if !(0.0..=1.0).contains(&self.curvature_strength) {
            return Err(Error::invalid(
                "curvature_strength",
                format!("{} (allowed: 0 to 1)", self.curvature_strength),
            ));
        }
        if self.paper_color.iter().any(|c| !(0.0..=1.0).contains(c)) {
            return Err(Error::invalid(
                "paper_color",
                format!("{:?} (each channel 0 to 1)", self.paper_color),
            ));
        }
        for (name, value) in &self.ambient_overrides {
            if !(0.0..=1.0).contains(value) {
                return Err(Error::invalid(
                    format!("ambient_overrides.{name}"),
                    format!("{value} (allowed: 0 to 1)"),
                ));
            }
        }
        Ok(())
    }

    /// How far the distance field must reach on an output `height` pixels high, in pixels
    /// (0: nothing needs it): the wash's distance, or the water line beyond the ink.
    pub fn distance_reach(&self, height: u32) -> f32 {
        let scale = height as f32 / 1080.0;
        let wash = if self.wash.enabled { self.wash.distance * scale } else { 0.0 };
        let water = if self.water_line.enabled {
            self.lines.widest(height) * 0.5 + self.water_line.width * scale + 1.0
        } else {
            0.0
        };
        wash.max(water)
    }

    /// The ambient factor for a material: the style's override, else the material's own.
    pub fn ambient_factor(&self, material: &crate::scene::Material) -> f32 {
        self.ambient_overrides
            .iter()
            .find(|(name, _)| *name == material.name)
            .map_or(material.ambient_factor, |(_, v)| *v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_steps_match_the_paper_table() {
        let steps = StepFunction::paper();
        steps.validate().unwrap();
        for (x, k) in [(0.0, 0.1), (0.18, 0.1), (0.181, 0.3), (0.46, 0.3), (0.47, 0.6), (0.71, 0.6)]
        {
            assert_eq!(steps.level(x), k, "k_s({x})");
        }
        for (x, k) in [(0.711, 0.8), (0.84, 0.8), (0.841, 1.0), (1.0, 1.0), (f32::NAN, 0.1)] {
            assert_eq!(steps.level(x), k, "k_s({x})");
        }
    }

    #[test]
    fn invalid_steps_are_rejected_with_the_key() {
        let mut steps = StepFunction::paper();
        steps.thresholds[2] = 0.2;
        let message = steps.validate().unwrap_err().to_string();
        assert!(message.contains("steps.thresholds"), "{message}");
        let steps = StepFunction { thresholds: vec![0.5], levels: vec![1.0] };
        assert!(steps.validate().unwrap_err().to_string().contains("1 thresholds for 1 levels"));
        let steps =
            StepFunction { thresholds: (0..16).map(|i| i as f32).collect(), levels: vec![0.5; 17] };
        assert!(steps.validate().is_err());
        assert!(Style { curvature_strength: 1.5, ..Style::gongbi() }.validate().is_err());
        assert!(Style::preset("watercolour").unwrap_err().to_string().contains("gongbi, paper"));
    }

    #[test]
    fn a_view_space_rig_is_placed_by_the_camera() {
        use glam::Vec3;
        // A camera on +x looking at (0, 0, 1) from 4 away: view x is world −z, view z world +x.
        let camera = crate::Camera {
            eye: Vec3::new(4.0, 0.0, 1.0),
            target: Vec3::new(0.0, 0.0, 1.0),
            up: Vec3::Y,
            fov_y_deg: 40.0,
            near: 0.1,
            far: 100.0,
        };
        let rig = StyleLights {
            directional: vec![StyleLight { direction: [2.0, 0.0, 0.0], ..StyleLight::default() }],
            point: vec![StylePointLight { position: [1.0, 0.5, 0.0], ..Default::default() }],
            ..StyleLights::default()
        };
        let lights = rig.to_lights(&camera);
        let direction = Vec3::from(lights.directional[0].direction);
        assert!(direction.distance(Vec3::new(0.0, 0.0, -1.0)) < 1e-6, "{direction}");
        // One camera distance to the right of the target and half of one up.
        let position = Vec3::from(lights.point[0].position);
        assert!(position.distance(Vec3::new(0.0, 2.0, -3.0)) < 1e-5, "{position}");
        let world = StyleLights { space: LightSpace::World, ..rig }.to_lights(&camera);
        assert_eq!(world.point[0].position, [1.0, 0.5, 0.0]);
        assert_eq!(world.directional[0].direction, [1.0, 0.0, 0.0]);
        // And back: a world-space rig of the scene's lights lights the same.
        let again = StyleLights::from_lights(&world).to_lights(&camera);
        assert_eq!(again.directional[0].direction, world.directional[0].direction);
        let close = |a: [f32; 3], b: [f32; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
        assert!(close(again.point[0].color, world.point[0].color));
        assert!(close(again.ambient.color, world.ambient.color));
    }
}
