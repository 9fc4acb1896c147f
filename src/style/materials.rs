//! Per-material styles: a material's own steps, wash, lines and `k_a`, and the style a material resolves to.

use super::*;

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
    /// The width profile along a stroke (object-space lines: [`LineType::profile`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<StrokeProfile>,
}

impl LineOverride {
    pub(super) fn apply(&self, line: &LineType) -> LineType {
        LineType {
            enabled: self.enabled.unwrap_or(line.enabled),
            width: self.width.unwrap_or(line.width),
            ink: self.ink.unwrap_or(line.ink),
            profile: self.profile.unwrap_or(line.profile),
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
    /// Suggestive contours on the material (their threshold is the style's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub suggestive: Option<LineOverride>,
    /// Ridges on the material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ridge: Option<LineOverride>,
    /// Valleys on the material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valley: Option<LineOverride>,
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
    /// Replaces [`Wash::share`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub share: Option<f32>,
}

/// The overrides of one material (SPEC §5, "per-material style"): a `[materials."NAME"]`
/// table of a style file. Every key is optional and replaces the style's value for the pixels
/// of that material; what a material leaves out is the style's.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialStyle {
    /// Its lines: each type's `enabled`, `width`, `ink` and `profile`. With screen-space lines
    /// a line belongs to the material of the pixel that carries it: the nearer side of a
    /// silhouette or crease, either side of a material boundary (each side draws its half).
    /// With object-space lines ([`LineMethod::Object`]) a silhouette is its seen face's, a
    /// crease or boundary the lower-numbered of its two faces' materials'. An interior line is
    /// the material's under it (the G-buffer's at its middle); a material may restyle an
    /// interior line type or turn it off, not turn on one the style has off.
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

pub(super) fn is_default<T: Default + PartialEq>(value: &T) -> bool {
    *value == T::default()
}

/// What a material is painted with: the style's values with the material's overrides applied
/// ([`Style::resolve`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedMaterial {
    /// Silhouette, crease and material-boundary lines.
    pub lines: [LineType; 3],
    /// Suggestive contours, ridges and valleys: enabled, width, ink and profile (their
    /// thresholds are the style's).
    pub interior: [LineType; 3],
    /// The step function.
    pub steps: StepFunction,
    /// The wash.
    pub wash: Wash,
    /// The ambient factor override, if any.
    pub k_a: Option<f32>,
}
