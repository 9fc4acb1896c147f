//! The painting's layers: the silk ground, the shading's smoothing, the 分染 wash, the 留水线 water line, and what lies behind the model.

use super::*;

/// The silk ground (SPEC §5): a procedural plain weave, fixed to the canvas, under everything.
/// Its base colour is [`Style::paper_color`]; the pigment is glazed over it (the weave shows
/// through the colour), the ink is not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Silk {
    /// Off: a plain ground of [`Style::paper_color`]. On in the `gongbi` preset, off in `paper`.
    pub enabled: bool,
    /// Warp (and weft) threads across the output's height, whatever its size. Range
    /// [16, 2000], default 480 (2.25 px a thread at 1080 p, as fine as painting silk reads at
    /// a picture's size). Each pixel averages four samples of the weave, and below 2 px a
    /// thread it fades out, to nothing at 1 px, rather than alias.
    pub threads: f32,
    /// How much the weave modulates the brightness, [0, 0.5], default 0.08.
    pub contrast: f32,
    /// Slub: how irregular the threads' thickness is along their length, [0, 1], default 0.4.
    pub slub: f32,
    /// Ageing: the strength of a warm tea-brown tint, mottled over the canvas and deepest at
    /// its margins, [0, 1], default 0.3 (the `gongbi` preset 0.6).
    pub ageing: f32,
    /// How irregular the weave is, [0, 1], default 0.5: the threads' density drifts over the
    /// canvas (the spacing by up to about a tenth), they bow a little rather than run ruler
    /// straight, and a few of them (one in twenty at 0.5) are thicker and of their own tone
    /// along their whole length, as reeled silk is. 0 is a regular weave.
    #[serde(default = "Silk::default_irregularity")]
    pub irregularity: f32,
    /// Faint stains, [0, 1], default 0.3: a few soft blots of the ageing's tint, each with a
    /// slightly deeper rim where the water that made it dried (a tide line). 0 is none.
    #[serde(default = "Silk::default_stains")]
    pub stains: f32,
    /// An image (PNG or JPEG, sRGB) that replaces the procedural weave and its colour: tiled
    /// over the canvas, one image pixel per output pixel at 1080 p (scaled with the output
    /// height), the pigment glazed over it. Relative paths are taken from the working
    /// directory. Default none. A file that cannot be read is an error naming it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<std::path::PathBuf>,
}

impl Default for Silk {
    fn default() -> Self {
        Silk {
            enabled: true,
            threads: 480.0,
            contrast: 0.08,
            slub: 0.4,
            ageing: 0.3,
            irregularity: Silk::default_irregularity(),
            stains: Silk::default_stains(),
            image: None,
        }
    }
}

impl Silk {
    /// The default irregularity of the weave.
    pub fn default_irregularity() -> f32 {
        0.5
    }

    /// The default strength of the stains.
    pub fn default_stains() -> f32 {
        0.3
    }

    /// Checks every value against its range.
    pub fn validate(&self) -> Result<()> {
        let ranges = [
            ("silk.threads", self.threads, 16.0, 2000.0),
            ("silk.contrast", self.contrast, 0.0, 0.5),
            ("silk.slub", self.slub, 0.0, 1.0),
            ("silk.ageing", self.ageing, 0.0, 1.0),
            ("silk.irregularity", self.irregularity, 0.0, 1.0),
            ("silk.stains", self.stains, 0.0, 1.0),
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
    /// The wash's reach as a share of the local form's width, so that a small leaf and a large
    /// vase are washed in proportion: at a pixel `d` px from its nearest line, the form's width
    /// is the chord from that line through the pixel to the line it meets beyond (a disc's
    /// diameter, a band's width), and the wash reaches `share` of it, at most `distance`. 0:
    /// `distance` everywhere. Range [0, 0.45] (beyond, the chords of the form's two sides
    /// would meet inside the wash); default 0 (`gongbi` 0.3).
    #[serde(default)]
    pub share: f32,
}

impl Default for Wash {
    fn default() -> Self {
        Wash { enabled: true, distance: 22.0, strength: 0.3, curve: 1.6, share: 0.0 }
    }
}

/// The pigment of what a model leaves unpainted (SPEC §5, "painted, not lit"): a material
/// with no colour of its own (an OBJ without a material library, a glTF primitive without a
/// material; not one with a colour, a texture or vertex colours, which are kept) is painted in
/// it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pigment {
    /// Off: such a material keeps the loader's mid-grey (`Kd` 0.8). On in the `gongbi` preset,
    /// off in `paper`.
    pub enabled: bool,
    /// The pigment, sRGB in [0, 1] (`"#RRGGBB"` in style files). Default `#FBF8F1`, shell
    /// white (蛤粉): lighter than the silk.
    #[serde(with = "crate::style::file::hex_color")]
    pub color: [f32; 3],
    /// The wash's strength on it, in place of [`Wash::strength`]: a white body is modelled
    /// with pale ink washes at its contours, not with the depth a colour takes. Range [0, 1],
    /// default 0.28.
    pub wash: f32,
}

impl Default for Pigment {
    fn default() -> Self {
        Pigment { enabled: false, color: srgb_hex(0xFBF8F1), wash: 0.28 }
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
    /// (`gongbi` 2.2).
    pub width: f32,
    /// How unevenly the gap runs, as a brush leaves it: its width wanders along the line by up
    /// to this fraction either way (a smooth noise fixed to the canvas, a few tens of pixels
    /// long). Range [0, 1], default 0 (an even gap; `gongbi` 0.3).
    pub variation: f32,
    /// Beside an interior line (a suggestive contour or a valley, which the wash and the water
    /// line follow too), the gap's width as a share of `width`: a fine fold inside a colour
    /// wants a hairline of silk, not the outline's band on both its sides. Range [0, 1],
    /// default 1 (as along the outlines; `gongbi` 0.35).
    #[serde(default = "WaterLine::default_inner")]
    pub inner: f32,
}

impl WaterLine {
    /// The default share of the width beside an interior line: the same as along the outlines.
    pub fn default_inner() -> f32 {
        1.0
    }
}

impl Default for WaterLine {
    fn default() -> Self {
        WaterLine { enabled: true, width: 1.0, variation: 0.0, inner: 1.0 }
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
