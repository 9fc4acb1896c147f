//! The ink outlines (SPEC §4): the three line types, how they are found, their thresholds.

use super::*;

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
    /// How its width runs along a stroke, where its lines are strokes (the object-space
    /// method's, chained on the GPU: [`crate::passes::strokes`]; screen-space lines are
    /// per-pixel edges, with no ends). Default (and `paper`) `Even`; the `gongbi` preset
    /// `Iron`.
    #[serde(default)]
    pub profile: StrokeProfile,
}

impl LineType {
    /// Drawn, `width` px wide at 1080 p in `ink`, of an even width.
    pub const fn new(width: f32, ink: [f32; 3]) -> Self {
        LineType { enabled: true, width, ink, profile: StrokeProfile::Even }
    }
}

/// One kind of interior line (SPEC §5, "Interior lines"): the lines a painter draws inside the
/// form, found on the surface smoothed at the model's scale ([`crate::scene::curvature`]).
/// Drawn by the interior-line pass ([`crate::passes::interior`]) whatever `lines.method`, in
/// the ink, width and profile of the material under the line (`[materials."NAME"].lines`,
/// which may restyle a type or turn it off, not turn on one the style has off).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteriorLine {
    /// Drawn or not. Default (and `paper`) false; the `gongbi` preset true.
    pub enabled: bool,
    /// Width in pixels at a 1080-pixel-high output, as [`LineType::width`]: (0, 4].
    pub width: f32,
    /// The ink, sRGB in [0, 1] (`"#RRGGBB"` in style files).
    #[serde(with = "crate::style::file::hex_color")]
    pub ink: [f32; 3],
    /// The strength below which the line is not drawn; its ink fades in from here to twice
    /// this (DeCarlo et al. 2004's fade against flicker). Scale-free, range (0, 1000]. For
    /// ridges and valleys the principal curvature across the line times the mesh's
    /// bounding-box diagonal (a sphere of diameter d inside a box of diagonal D: 2D/d); for
    /// suggestive contours the derivative of the radial curvature along the view, over n·v,
    /// times the diagonal squared ([`crate::scene::curvature::radial`]).
    pub threshold: f32,
    /// How its width runs along each stroke ([`crate::passes::strokes`]). Default (and
    /// `paper`) `Even`; the `gongbi` preset `Orchid`.
    #[serde(default)]
    pub profile: StrokeProfile,
}

impl InteriorLine {
    /// Off, with `ink`, `width` and `threshold` for when it is turned on, of an even width.
    pub const fn off(width: f32, ink: [f32; 3], threshold: f32) -> Self {
        InteriorLine { enabled: false, width, ink, threshold, profile: StrokeProfile::Even }
    }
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

/// How a stroke's width runs along it (SPEC §5, "Brush strokes"): its share of the line
/// type's width at each point of its length. In style files `"even"`, `"iron"` or `"orchid"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrokeProfile {
    /// The same width all along (the line types' widths as they are).
    #[default]
    Even,
    /// 铁线描, iron wire: even, pressed firmly at the start, lifted to a third over the last
    /// `lines.stroke_taper` at the end.
    Iron,
    /// 兰叶描, orchid leaf: from a fine point, swelling to a quarter over the width at its
    /// middle, back to a point, over `lines.stroke_taper` at each end.
    Orchid,
}

impl StrokeProfile {
    /// The shaders' `PROFILE_*` for it.
    pub fn code(self) -> u32 {
        use crate::vk::shaders::shared::{PROFILE_EVEN, PROFILE_IRON, PROFILE_ORCHID};
        match self {
            StrokeProfile::Even => PROFILE_EVEN,
            StrokeProfile::Iron => PROFILE_IRON,
            StrokeProfile::Orchid => PROFILE_ORCHID,
        }
    }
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
    /// Suggestive contours (DeCarlo et al. 2003): where the surface would turn away from the
    /// eye if the view moved a little; view-dependent, found every frame. Default off.
    #[serde(default = "Lines::default_suggestive")]
    pub suggestive: InteriorLine,
    /// Ridges (Ohtake et al. 2004): crests where the surface bends most across the line,
    /// convex; view-independent, found when the scene is uploaded. Default off.
    #[serde(default = "Lines::default_ridge")]
    pub ridge: InteriorLine,
    /// Valleys: the ridges of the surface turned inside out, folds; found with the ridges.
    /// Default off.
    #[serde(default = "Lines::default_valley")]
    pub valley: InteriorLine,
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
    /// Tapered lines in the vector ink ([`crate::vector`], 工笔's 兰叶描, the way a brush
    /// lifts): over this length, in pixels at a 1080-pixel-high output, every open line the SVG
    /// finds on the mesh (the outlines with the screen-space method, which are pixels in the
    /// PNG, not strokes) thins to nothing towards its ends. Range [0, 200], default 0 (off).
    /// The brush strokes, in the PNG and the SVG alike, thin as their line type's `profile`
    /// says, over `stroke_taper`.
    #[serde(default)]
    pub taper: f32,
    /// How far from a stroke's end its profile thins it, in pixels at a 1080-pixel-high output
    /// (at most 0.4 of the stroke's length): `Iron`'s lift, `Orchid`'s points. Range [0, 200];
    /// 0 draws every profile even. Default 16.
    #[serde(default = "Lines::default_stroke_taper")]
    pub stroke_taper: f32,
    /// A stroke runs on through a turn of at most this many degrees between one segment and
    /// the next; a sharper turn, or three lines meeting, ends it there (a painter lifts the
    /// brush at a corner). Range [0, 180]. Default 60.
    #[serde(default = "Lines::default_stroke_turn")]
    pub stroke_turn_deg: f32,
    /// Steady strokes: each object-space stroke's path is smoothed on screen, its joints moved
    /// by the joints around them along it ([`crate::passes::strokes`]), never further than
    /// this from the true line, in pixels at a 1080-pixel-high output (scaled with the output
    /// height), so that the ink does not trace a scan's ripples. Free ends and breaks stay
    /// where they are. Range [0, 1] (further, a joint moved into the model could be judged
    /// hidden); 0 is off. Default 0.5; the `paper` preset 0.
    #[serde(default = "Lines::default_stroke_smoothing")]
    pub stroke_smoothing: f32,
    /// The same for the interior lines' strokes (suggestive contours, ridges, valleys), which
    /// bound no region: a coarse mesh's crests zigzag from triangle to triangle by a few pixels,
    /// and no silk can show beside them. Range [0, 4] (further, a joint moved off its surface
    /// could be judged hidden); 0 is off. Default 0.5, as `stroke_smoothing`.
    #[serde(default = "Lines::default_stroke_smoothing")]
    pub interior_smoothing: f32,
    /// Where a surface of the host's depth buffer ([`crate::frame::renderer::HostDepth`]) cuts in
    /// front of the model, draw a silhouette along the cut. Default false: the host's surface
    /// hides the model there, and the cut is the host's edge, not the model's.
    #[serde(default)]
    pub host_cuts: bool,
    /// No specks: a visible stroke shorter than this, in pixels at a 1080-pixel-high output
    /// (scaled with the output height), is not drawn, whatever its type and the line method
    /// ([`crate::passes::specks`], [`crate::passes::strokes`]), nor written to the SVG
    /// ([`crate::vector`]). Range [0, 96]; 0 and 1 are off. Default (and `paper`) 0; the
    /// `gongbi` preset 24.
    #[serde(default)]
    pub min_length: f32,
    /// How much heavier the outer contour is: a silhouette with none of the model behind it
    /// (the model against its ground, as a painter weights the outline over the lines inside
    /// it) is drawn this many times its type's width. Object-space lines only (screen-space
    /// silhouettes are drawn at their width). Range [1, 3]; default (and `paper`) 1; the
    /// `gongbi` preset 1.25.
    #[serde(default = "Lines::default_outer_weight")]
    pub outer_weight: f32,
}

impl Default for Lines {
    /// Dark brown-black ink (a little warm, like pine-soot ink on silk), silhouettes a little
    /// heavier than creases.
    fn default() -> Self {
        let ink = srgb_hex(0x291F1A);
        Lines {
            silhouette: LineType::new(1.6, ink),
            crease: LineType::new(1.1, ink),
            material: LineType::new(1.1, ink),
            suggestive: Lines::default_suggestive(),
            ridge: Lines::default_ridge(),
            valley: Lines::default_valley(),
            method: LineMethod::Screen,
            convex_crease_deg: 134.43,
            concave_crease_deg: 75.0,
            depth_threshold: 0.02,
            taper: 0.0,
            stroke_taper: Lines::default_stroke_taper(),
            stroke_turn_deg: Lines::default_stroke_turn(),
            stroke_smoothing: Lines::default_stroke_smoothing(),
            interior_smoothing: Lines::default_stroke_smoothing(),
            host_cuts: false,
            min_length: 0.0,
            outer_weight: Lines::default_outer_weight(),
        }
    }
}

impl Lines {
    /// The default tolerance of a stroke's smoothing, px at 1080 p.
    pub fn default_stroke_smoothing() -> f32 {
        0.5
    }

    /// The default weight of the outer contour: as any silhouette.
    pub fn default_outer_weight() -> f32 {
        1.0
    }

    /// The default taper of the strokes' profiles, px at 1080 p.
    pub fn default_stroke_taper() -> f32 {
        16.0
    }

    /// The default largest turn within a stroke, degrees.
    pub fn default_stroke_turn() -> f32 {
        60.0
    }

    /// The default (and `paper`) suggestive contours: off.
    pub fn default_suggestive() -> InteriorLine {
        InteriorLine::off(1.1, srgb_hex(0x291F1A), 8.0)
    }

    /// The default (and `paper`) ridges: off.
    pub fn default_ridge() -> InteriorLine {
        InteriorLine::off(1.1, srgb_hex(0x291F1A), 12.0)
    }

    /// The default (and `paper`) valleys: off.
    pub fn default_valley() -> InteriorLine {
        InteriorLine::off(1.1, srgb_hex(0x291F1A), 12.0)
    }

    /// The interior line types in the order the shaders take them: suggestive contours,
    /// ridges, valleys.
    pub fn interior(&self) -> [InteriorLine; 3] {
        [self.suggestive, self.ridge, self.valley]
    }

    /// Whether any interior line type is drawn.
    pub fn any_interior(&self) -> bool {
        self.interior().iter().any(|l| l.enabled)
    }

    /// Checks every value against its range.
    pub fn validate(&self) -> Result<()> {
        let interior =
            [("suggestive", &self.suggestive), ("ridge", &self.ridge), ("valley", &self.valley)];
        for (name, line) in interior {
            if !(line.threshold > 0.0 && line.threshold <= 1000.0) {
                return Err(Error::invalid(
                    format!("lines.{name}.threshold"),
                    format!("{} (allowed: 0 < threshold ≤ 1000)", line.threshold),
                ));
            }
        }
        let inked = [
            ("silhouette", self.silhouette.width, self.silhouette.ink),
            ("crease", self.crease.width, self.crease.ink),
            ("material", self.material.width, self.material.ink),
        ];
        let interior = interior.map(|(name, line)| (name, line.width, line.ink));
        for (name, width, ink) in inked.into_iter().chain(interior) {
            if !(width > 0.0 && width <= 4.0) {
                return Err(Error::invalid(
                    format!("lines.{name}.width"),
                    format!("{} (allowed: 0 < width ≤ 4 px at 1080 p)", width),
                ));
            }
            if ink.iter().any(|c| !(0.0..=1.0).contains(c)) {
                return Err(Error::invalid(
                    format!("lines.{name}.ink"),
                    format!("{:?} (each channel 0 to 1)", ink),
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
        // Closed ranges: the key, its value, the range and the unit the message gives.
        let px = " px at 1080 p";
        let ranges = [
            ("min_length", self.min_length, 0.0, 96.0, px),
            ("stroke_smoothing", self.stroke_smoothing, 0.0, 1.0, px),
            ("interior_smoothing", self.interior_smoothing, 0.0, 4.0, px),
            ("outer_weight", self.outer_weight, 1.0, 3.0, ""),
            ("stroke_turn_deg", self.stroke_turn_deg, 0.0, 180.0, " degrees"),
            ("stroke_taper", self.stroke_taper, 0.0, 200.0, px),
            ("taper", self.taper, 0.0, 200.0, px),
        ];
        for (key, value, lo, hi, unit) in ranges {
            if !(lo..=hi).contains(&value) {
                return Err(Error::invalid(
                    format!("lines.{key}"),
                    format!("{value} (allowed: {lo} to {hi}{unit})"),
                ));
            }
        }
        Ok(())
    }

    /// The minimum stroke length in pixels on an output `height` pixels high (rounded; under
    /// 2: no filter).
    pub fn min_length_px(&self, height: u32) -> u32 {
        (self.min_length * height as f32 / 1080.0).round() as u32
    }

    /// The widest enabled line on an output `height` pixels high (an outer contour with its
    /// weight, where the lines take it).
    pub fn widest(&self, height: u32) -> f32 {
        self.widest_of([self.silhouette, self.crease, self.material], height)
    }

    /// The widest enabled one of `lines` (silhouette, crease, material boundary: a material's,
    /// say) as these lines draw them on an output `height` pixels high, capped at
    /// [`MAX_LINE_WIDTH_PX`]; with object-space lines a silhouette at its outer weight.
    pub fn widest_of(&self, lines: [LineType; 3], height: u32) -> f32 {
        let scale = height as f32 / 1080.0;
        let outer = if self.method == LineMethod::Object { self.outer_weight } else { 1.0 };
        lines
            .into_iter()
            .zip([outer, 1.0, 1.0])
            .filter(|(l, _)| l.enabled)
            .map(|(l, weight)| (l.width * scale * weight).min(MAX_LINE_WIDTH_PX))
            .fold(0.0, f32::max)
    }

    /// Each line type's width in pixels on an output `height` pixels high, capped at
    /// [`MAX_LINE_WIDTH_PX`].
    pub fn scaled_widths(&self, height: u32) -> [f32; 3] {
        let scale = height as f32 / 1080.0;
        [self.silhouette, self.crease, self.material]
            .map(|l| (l.width * scale).min(MAX_LINE_WIDTH_PX))
    }
}
