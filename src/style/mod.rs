//! The style: every knob of the look, with the paper's numbers as defaults.
//!
//! A [`Style`] is one serde struct; [`Style::from_toml`] reads it from a style file (see
//! [`crate::style::file`] and `assets/styles/*.toml`), where every key is optional and takes the
//! value of the preset the file names. Colours are `"#RRGGBB"` sRGB strings in files and
//! `[f32; 3]` sRGB in [0, 1] here ([`srgb_hex`]).

pub mod file;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::scene::{AmbientLight, DirectionalLight, Lights, PointLight};
use crate::vk::shaders::shared::MAX_STEP_LEVELS;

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
    /// [`MAX_STEP_LEVELS`] of them. Default (and `paper`) the paper's 0.1, 0.3, 0.6, 0.8,
    /// 1.0; the `gongbi` preset 0.6, 0.72, 0.84, 0.93, 1.0, so that the light's bands are
    /// secondary to the wash.
    pub levels: Vec<f32>,
    /// How wide the transition between two bands is, in step-input units (Unity Toon Shader's
    /// "step & feather"): the level ramps linearly from one band's to the next's over
    /// `feather` around each threshold. Every band edge is anti-aliased whatever this is (the
    /// ramp is at least the step input's change across one pixel); 0 adds nothing to that.
    /// Range [0, 0.5]; 0.06 in the `gongbi` preset, 0 in `paper` (and by default).
    pub feather: f32,
}

impl StepFunction {
    /// The paper's five steps: 0.1, 0.3, 0.6, 0.8, 1.0 at 0.18, 0.46, 0.71, 0.84.
    pub fn paper() -> Self {
        StepFunction {
            thresholds: vec![0.18, 0.46, 0.71, 0.84],
            levels: vec![0.1, 0.3, 0.6, 0.8, 1.0],
            feather: 0.0,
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
        if !(0.0..=0.5).contains(&self.feather) {
            return Err(Error::invalid(
                "steps.feather",
                format!("{} (allowed: 0 to 0.5)", self.feather),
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

    /// The level with soft band edges: `k_s(x)` wherever `x` is at least `width / 2` from
    /// every threshold; within `width / 2` of a threshold the level ramps linearly from the
    /// band below's to the band above's (half way at the threshold). Only a band's own
    /// thresholds blend, with its neighbours. `width` ≤ 0 gives the hard step. The shading
    /// pass computes the same, with `width = max(feather, the input's change over a pixel)`.
    pub fn soft_level(&self, x: f32, width: f32) -> f32 {
        let index = self.index(x);
        let level = self.levels[index];
        if width.is_nan() || width <= 0.0 {
            return level;
        }
        let half = 0.5 * width;
        if index > 0 && x - self.thresholds[index - 1] < half {
            let t = (x - self.thresholds[index - 1]) / width + 0.5;
            return mix(self.levels[index - 1], level, t);
        }
        if index < self.thresholds.len() && self.thresholds[index] - x < half {
            let t = (x - self.thresholds[index]) / width + 0.5;
            return mix(level, self.levels[index + 1], t);
        }
        level
    }
}

/// GLSL's `mix`: `a · (1 − t) + b · t`.
fn mix(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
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
    /// (0, 4] at 1080 p; the scaled width is capped at [`MAX_LINE_WIDTH_PX`]. Default (and
    /// `paper`) 1.6 for silhouettes, 1.1 for creases and material boundaries; the `gongbi`
    /// preset 2.6 and 1.6, an iron-wire weight that reads as ink.
    pub width: f32,
    /// The ink, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default (and `paper`)
    /// `#291F1A`, a warm brown-black; the `gongbi` preset `#14100E`, near-black.
    #[serde(with = "crate::style::file::hex_color")]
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
pub const MAX_LINE_WIDTH_PX: f32 = crate::vk::shaders::shared::MAX_INK_RADIUS as f32 * 2.0 + 1.0;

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
    /// Default (and `paper`) 134.43° (Blender Freestyle's); the `gongbi` preset 120°, so
    /// that a scan's small sharp ridges draw no specks.
    pub convex_crease_deg: f32,
    /// Concave pairs (valleys) meeting at less than this are creases, degrees in (0, 180).
    /// Default 75° (the paper's valley rule).
    pub concave_crease_deg: f32,
    /// τ_z: neighbours whose linear depths differ by more than τ_z times the nearer one are a
    /// silhouette (scaled up at grazing angles). Range (0, 1], default 0.02.
    pub depth_threshold: f32,
    /// Tapered strokes (工笔's 兰叶描, the way a brush lifts): over this length, in pixels at a
    /// 1080-pixel-high output, a line thins to nothing towards its free ends. Range [0, 200],
    /// default 0 (off). Only the vector ink ([`crate::vector`]) tapers yet; the raster lines
    /// do not.
    #[serde(default)]
    pub taper: f32,
    /// Where a surface of the host's depth buffer ([`crate::frame::renderer::HostDepth`]) cuts in
    /// front of the model, draw a silhouette along the cut. Default false: the host's surface
    /// hides the model there, and the cut is the host's edge, not the model's.
    #[serde(default)]
    pub host_cuts: bool,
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
            taper: 0.0,
            host_cuts: false,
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
        if !(0.0..=200.0).contains(&self.taper) {
            return Err(Error::invalid(
                "lines.taper",
                format!("{} (allowed: 0 to 200 px at 1080 p)", self.taper),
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
    /// Ageing: the strength of a warm tea-brown tint, mottled over the canvas and deepest at
    /// its margins, [0, 1], default 0.3 (the `gongbi` preset 0.6).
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

/// How the shading field is prepared before it is stepped (SPEC §5, "broad washes").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shading {
    /// How far the shading normals and the curvature behind `k_v` are smoothed over the
    /// surface, as a fraction of each mesh's bounding-box diagonal: the standard deviation of
    /// the smoothing, so a scan's small bumps do not cut the bands into specks
    /// ([`crate::scene::smoothing`]). The geometry and the lines are not smoothed. 0 turns it off.
    /// Range [0, 0.25]; default 0.03 in the `gongbi` preset, 0 in `paper` (the paper's field,
    /// literally).
    pub smoothing: f32,
}

impl Default for Shading {
    fn default() -> Self {
        Shading { smoothing: 0.03 }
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
    /// Range [1, 128], default 22 (the `gongbi` preset 90: the dominant tone of the form).
    pub distance: f32,
    /// How much darker the colour is at the line: the colour is multiplied by
    /// `1 − strength · (1 − d / distance)^curve`. Range [0, 1], default 0.3 (`gongbi`
    /// 0.65).
    pub strength: f32,
    /// The falloff's exponent: 1 linear, above 1 hugging the line. Range [0.25, 4], default
    /// 1.6 (`gongbi` 1.5).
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
    /// The gap's width, px at 1080 p (scaled with the output height). Range (0, 4], default 1
    /// (`gongbi` 0.8).
    pub width: f32,
    /// How unevenly the gap runs, as a brush leaves it: its width wanders along the line by up
    /// to this fraction either way (a smooth noise fixed to the canvas, a few tens of pixels
    /// long). Range [0, 1], default 0 (an even gap; `gongbi` 0.6).
    pub variation: f32,
}

impl Default for WaterLine {
    fn default() -> Self {
        WaterLine { enabled: true, width: 1.0, variation: 0.0 }
    }
}

/// What lies behind the model (SPEC §5, "transparent ground"; SPEC §6, the host's image). In
/// style files `"silk"`, `"transparent"` or `"host"`; on the command line `--background` (silk
/// or transparent).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Background {
    /// The style's ground: the silk weave (or its image) when [`Silk::enabled`], else a plain
    /// ground of [`Style::paper_color`].
    #[default]
    Silk,
    /// Nothing: alpha 0 where neither model nor ink is, the ink's coverage at its
    /// anti-aliased edges, 1 on the model (straight alpha: colour values are not
    /// premultiplied). The silk, the wash and the water line stay on the model, which is
    /// painted as on the silk ground.
    Transparent,
    /// The host's own pixels ([`crate::Renderer::record`] into the host's image, or
    /// [`crate::Renderer::render_over`]): kept where neither model nor ink is; the model is
    /// painted over them as on a transparent ground, its ink's anti-aliased edges blended over
    /// them by their coverage. No pass reads the host's image: the blend does, where gongbi
    /// draws. The target's `layout_before` must keep its contents (not `UNDEFINED`).
    /// [`crate::Renderer::render`] paints over transparent black (colours premultiplied by
    /// the coverage). In style files `"host"`; not on the command line.
    Host,
}

/// One line type's overrides for a material: each key replaces the style's where given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineOverride {
    /// Drawn or not.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub enabled: Option<bool>,
    /// Width in px at 1080 p, range (0, 4].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f32>,
    /// The ink, sRGB (`"#RRGGBB"` in style files).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "crate::style::file::hex_color_option"
    )]
    pub ink: Option<[f32; 3]>,
}

impl LineOverride {
    fn apply(&self, line: &LineType) -> LineType {
        LineType {
            enabled: self.enabled.unwrap_or(line.enabled),
            width: self.width.unwrap_or(line.width),
            ink: self.ink.unwrap_or(line.ink),
        }
    }
}

/// A material's line overrides, per line type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialLines {
    /// Silhouettes the material's pixels carry.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub silhouette: Option<LineOverride>,
    /// Creases on the material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crease: Option<LineOverride>,
    /// Material boundaries on the material's side.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<LineOverride>,
}

/// A material's step-function overrides.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepsOverride {
    /// Replaces [`StepFunction::thresholds`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thresholds: Option<Vec<f32>>,
    /// Replaces [`StepFunction::levels`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub levels: Option<Vec<f32>>,
    /// Replaces [`StepFunction::feather`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feather: Option<f32>,
}

/// A material's wash overrides.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WashOverride {
    /// Replaces [`Wash::enabled`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub enabled: Option<bool>,
    /// Replaces [`Wash::distance`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub distance: Option<f32>,
    /// Replaces [`Wash::strength`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strength: Option<f32>,
    /// Replaces [`Wash::curve`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub curve: Option<f32>,
}

/// The overrides of one material (SPEC §5, "per-material style"): a `[materials."NAME"]`
/// table of a style file. Every key is optional and replaces the style's value for the pixels
/// of that material; what a material leaves out is the style's.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialStyle {
    /// Its lines: each type's `enabled`, `width` and `ink`. A line belongs to the material of
    /// the pixel that carries it: the nearer side of a silhouette or crease, either side of a
    /// material boundary (each side draws its half). Screen-space lines only: object-space
    /// lines ([`LineMethod::Object`]) take the style's.
    #[serde(default, skip_serializing_if = "is_default")]
    pub lines: MaterialLines,
    /// Its step function.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<StepsOverride>,
    /// Its wash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wash: Option<WashOverride>,
    /// Its ambient factor `m.k_a` in [0, 1], in place of the material's own (and of an
    /// [`Style::ambient_overrides`] entry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_a: Option<f32>,
}

fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// What a material is painted with: the style's values with the material's overrides applied
/// ([`Style::resolve`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedMaterial {
    /// Silhouette, crease and material-boundary lines.
    pub lines: [LineType; 3],
    /// The step function.
    pub steps: StepFunction,
    /// The wash.
    pub wash: Wash,
    /// The ambient factor override, if any.
    pub k_a: Option<f32>,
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
    #[serde(with = "crate::style::file::hex_color")]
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
    #[serde(with = "crate::style::file::hex_color")]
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
    #[serde(with = "crate::style::file::hex_color")]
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
        let srgb = |c: [f32; 3]| c.map(crate::color::linear_to_srgb);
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
        let linear = |c: [f32; 3]| c.map(crate::color::srgb_to_linear);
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
    /// How the shading field is smoothed before it is stepped.
    pub shading: Shading,
    /// The ground's colour (the silk's base colour, or the plain ground's), sRGB in [0, 1]
    /// (`"#RRGGBB"` in style files). Default `#ECE2CC`, a warm raw-silk tone.
    #[serde(with = "crate::style::file::hex_color")]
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
    #[serde(with = "crate::style::file::sorted_table")]
    pub ambient_overrides: Vec<(String, f32)>,
    /// The ink outlines.
    pub lines: Lines,
    /// What lies behind the model: `"silk"` (the style's ground, default), `"transparent"`
    /// or `"host"` (the host's own pixels).
    #[serde(default)]
    pub background: Background,
    /// Where a camera that frames the model puts it in the picture: `gongbi render`'s and
    /// `gongbi gallery`'s default camera (a camera file overrides it; the demo, which orbits
    /// its target, and the measuring commands frame centred). `gongbi`: off centre, with
    /// empty silk beside it; `paper`: centred.
    pub framing: crate::scene::camera::Framing,
    /// Per-material overrides (`[materials."NAME"]` tables), by material name, sorted by
    /// name. A name that no material of the scene has is a warning when the style meets the
    /// scene, not an error. Default none.
    #[serde(
        default,
        skip_serializing_if = "Vec::is_empty",
        with = "crate::style::file::sorted_table"
    )]
    pub materials: Vec<(String, MaterialStyle)>,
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
        // Chosen by looking, against 工笔 practice (assets/styles/gongbi.toml says why, key by
        // key): form from the contour inwards (a strong, wide 分染 wash) with the light's
        // bands secondary and soft; near-black iron-wire ink of a steady weight; a narrow,
        // uneven water line; aged silk; the subject off centre with empty silk beside it.
        let ink = srgb_hex(0x14100E);
        let paper = Lines::default();
        Style {
            step_input: StepInput::Lit,
            steps: StepFunction {
                levels: vec![0.6, 0.72, 0.84, 0.93, 1.0],
                feather: 0.06,
                ..StepFunction::paper()
            },
            curvature_strength: 0.35,
            shading: Shading::default(),
            paper_color: srgb_hex(0xECE2CC),
            silk: Silk { ageing: 0.6, ..Silk::default() },
            wash: Wash { enabled: true, distance: 90.0, strength: 0.65, curve: 1.5 },
            water_line: WaterLine { enabled: true, width: 0.8, variation: 0.6 },
            ambient_overrides: Vec::new(),
            lines: Lines {
                silhouette: LineType { enabled: true, width: 2.6, ink },
                crease: LineType { enabled: true, width: 1.6, ink },
                material: LineType { enabled: true, width: 1.6, ink },
                convex_crease_deg: 120.0,
                ..paper
            },
            background: Background::Silk,
            framing: crate::scene::camera::Framing { fill: 0.8, offset: [-0.15, -0.06] },
            materials: Vec::new(),
            lights: None,
        }
    }

    /// Formula 15 literally: `Reflectance` steps with the paper's thresholds and levels on a
    /// plain ground, the paper's lines (Blender's convex crease angle, the 75° valley rule),
    /// centred.
    pub fn paper() -> Self {
        Style {
            step_input: StepInput::Reflectance,
            steps: StepFunction::paper(),
            curvature_strength: 0.35,
            shading: Shading { smoothing: 0.0 },
            paper_color: srgb_hex(0xECE2CC),
            silk: Silk { enabled: false, ..Silk::default() },
            wash: Wash { enabled: false, ..Wash::default() },
            water_line: WaterLine { enabled: false, ..WaterLine::default() },
            ambient_overrides: Vec::new(),
            lines: Lines::default(),
            background: Background::Silk,
            framing: crate::scene::camera::Framing::default(),
            materials: Vec::new(),
            lights: None,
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
            ("wash.distance", self.wash.distance, 1.0, 128.0),
            ("wash.strength", self.wash.strength, 0.0, 1.0),
            ("wash.curve", self.wash.curve, 0.25, 4.0),
            ("water_line.width", self.water_line.width, 0.0, 4.0),
            ("water_line.variation", self.water_line.variation, 0.0, 1.0),
            (
                "shading.smoothing",
                self.shading.smoothing,
                0.0,
                crate::scene::smoothing::MAX_SMOOTHING,
            ),
        ];
        for (key, value, lo, hi) in ranges {
            if !(lo..=hi).contains(&value) || (key == "water_line.width" && value == 0.0) {
                return Err(Error::invalid(key, format!("{value} (allowed: {lo} to {hi})")));
            }
        }
        self.framing.validate()?;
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
        for (name, material) in &self.materials {
            self.validate_material(name, material)?;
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

    /// Checks one material's overrides, each against its range, and the step function they
    /// make with the style's; errors name `materials."NAME".key`.
    fn validate_material(&self, name: &str, material: &MaterialStyle) -> Result<()> {
        let key = |k: &str| format!("materials.{}.{k}", crate::style::file::quote_key(name));
        let prefixed = |e: Error| match e {
            Error::Invalid { what, reason } => Error::Invalid { what: key(&what), reason },
            other => other,
        };
        let resolved = self.resolve(name);
        let lines = Lines {
            silhouette: resolved.lines[0],
            crease: resolved.lines[1],
            material: resolved.lines[2],
            ..self.lines.clone()
        };
        lines.validate().map_err(prefixed)?;
        resolved.steps.validate().map_err(prefixed)?;
        for (k, value, lo, hi) in [
            ("wash.distance", resolved.wash.distance, 1.0, 128.0),
            ("wash.strength", resolved.wash.strength, 0.0, 1.0),
            ("wash.curve", resolved.wash.curve, 0.25, 4.0),
        ] {
            if !(lo..=hi).contains(&value) {
                return Err(Error::invalid(key(k), format!("{value} (allowed: {lo} to {hi})")));
            }
        }
        if let Some(k_a) = material.k_a {
            if !(0.0..=1.0).contains(&k_a) {
                return Err(Error::invalid(key("k_a"), format!("{k_a} (allowed: 0 to 1)")));
            }
        }
        Ok(())
    }

    /// How far the distance field must reach on an output `height` pixels high, in pixels
    /// (0: nothing needs it): the longest wash of the style and its materials, or the water
    /// line beyond the widest ink.
    pub fn distance_reach(&self, height: u32) -> f32 {
        let scale = height as f32 / 1080.0;
        let washes = std::iter::once(self.wash)
            .chain(self.materials.iter().map(|(name, _)| self.resolve(name).wash));
        let wash = washes.filter(|w| w.enabled).map(|w| w.distance * scale).fold(0.0, f32::max);
        let water = if self.water_line.enabled {
            let widest_gap = self.water_line.width * (1.0 + self.water_line.variation);
            self.widest_line(height) * 0.5 + widest_gap * scale + 1.0
        } else {
            0.0
        };
        wash.max(water)
    }

    /// The widest enabled line of the style and its materials on an output `height` pixels
    /// high, in pixels.
    pub fn widest_line(&self, height: u32) -> f32 {
        let scale = height as f32 / 1080.0;
        let materials = self.materials.iter().flat_map(|(name, _)| self.resolve(name).lines);
        let widest = materials
            .filter(|l| l.enabled)
            .map(|l| (l.width * scale).min(MAX_LINE_WIDTH_PX))
            .fold(0.0, f32::max);
        widest.max(self.lines.widest(height))
    }

    /// The ambient factor for a material: its `[materials."NAME"]` table's `k_a`, else its
    /// `ambient_overrides` entry, else the material's own.
    pub fn ambient_factor(&self, material: &crate::scene::Material) -> f32 {
        if let Some(k_a) = self.material_style(&material.name).and_then(|m| m.k_a) {
            return k_a;
        }
        self.ambient_overrides
            .iter()
            .find(|(name, _)| *name == material.name)
            .map_or(material.ambient_factor, |(_, v)| *v)
    }

    /// The overrides of the material named `name`, if the style has any.
    pub fn material_style(&self, name: &str) -> Option<&MaterialStyle> {
        self.materials.iter().find(|(n, _)| n == name).map(|(_, m)| m)
    }

    /// What the material named `name` is painted with: the style's lines, steps and wash with
    /// the material's overrides applied.
    pub fn resolve(&self, name: &str) -> ResolvedMaterial {
        let lines = [self.lines.silhouette, self.lines.crease, self.lines.material];
        let Some(m) = self.material_style(name) else {
            return ResolvedMaterial {
                lines,
                steps: self.steps.clone(),
                wash: self.wash,
                k_a: None,
            };
        };
        let overrides = [m.lines.silhouette, m.lines.crease, m.lines.material];
        let lines = std::array::from_fn(|t| overrides[t].map_or(lines[t], |o| o.apply(&lines[t])));
        let mut steps = self.steps.clone();
        if let Some(o) = &m.steps {
            steps.thresholds = o.thresholds.clone().unwrap_or(steps.thresholds);
            steps.levels = o.levels.clone().unwrap_or(steps.levels);
            steps.feather = o.feather.unwrap_or(steps.feather);
        }
        let mut wash = self.wash;
        if let Some(o) = &m.wash {
            wash = Wash {
                enabled: o.enabled.unwrap_or(wash.enabled),
                distance: o.distance.unwrap_or(wash.distance),
                strength: o.strength.unwrap_or(wash.strength),
                curve: o.curve.unwrap_or(wash.curve),
            };
        }
        ResolvedMaterial { lines, steps, wash, k_a: m.k_a }
    }

    /// The names of the style's `[materials."NAME"]` tables that none of `names` is.
    pub fn unknown_materials<'a>(&'a self, names: &[&str]) -> Vec<&'a str> {
        self.materials.iter().map(|(n, _)| n.as_str()).filter(|n| !names.contains(n)).collect()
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
        let steps = StepFunction { thresholds: vec![0.5], levels: vec![1.0], feather: 0.0 };
        assert!(steps.validate().unwrap_err().to_string().contains("1 thresholds for 1 levels"));
        let steps = StepFunction {
            thresholds: (0..16).map(|i| i as f32).collect(),
            levels: vec![0.5; 17],
            feather: 0.0,
        };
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
            projection: Default::default(),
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
