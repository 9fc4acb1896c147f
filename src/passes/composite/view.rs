//! What the composite shows ([`View`]) and the colours its debug views paint.

use crate::vk::shaders::shared;

/// What the composite shows: the painting or one channel of a pass (SPEC §2 "debug views").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum View {
    /// The painting.
    #[default]
    Final,
    /// Shading normal, view space, as `n · 0.5 + 0.5`.
    Normal,
    /// Facet normal, view space, as `n · 0.5 + 0.5`.
    FacetNormal,
    /// Linear view depth, black at the nearest point of the scene's bounds, white at the
    /// farthest.
    Depth,
    /// The ambient factor `k_a` as grey.
    Ambient,
    /// The curvature weight `k_v` as grey.
    Curvature,
    /// The step level of each pixel, each level its own flat colour ([`step_color`]).
    Steps,
    /// The ink lines alone on the ground, each type in its own colour ([`line_colors`]).
    Lines,
    /// The distance to the nearest line as grey: black at the line, white at twice the distance
    /// field's reach ([`crate::Style::distance_reach`]; 32 px without a wash). Shows the field
    /// only where the style uses it.
    Distance,
}

impl View {
    /// Every view, with its command-line name.
    pub const ALL: [(View, &'static str); 9] = [
        (View::Final, "final"),
        (View::Normal, "normal"),
        (View::FacetNormal, "facet-normal"),
        (View::Depth, "depth"),
        (View::Ambient, "ambient"),
        (View::Curvature, "curvature"),
        (View::Steps, "steps"),
        (View::Lines, "lines"),
        (View::Distance, "distance"),
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        View::ALL.iter().find(|(v, _)| *v == self).map_or("final", |(_, n)| n)
    }

    /// The view of a command-line name.
    pub fn from_name(name: &str) -> Option<View> {
        View::ALL.iter().find(|(_, n)| *n == name).map(|(v, _)| *v)
    }

    /// The `VIEW_*` constant of `glsl/shared.h`.
    pub fn shader_value(self) -> u32 {
        match self {
            View::Final => shared::VIEW_FINAL,
            View::Normal => shared::VIEW_NORMAL,
            View::FacetNormal => shared::VIEW_FACET_NORMAL,
            View::Depth => shared::VIEW_DEPTH,
            View::Ambient => shared::VIEW_AMBIENT,
            View::Curvature => shared::VIEW_CURVATURE,
            View::Steps => shared::VIEW_STEPS,
            View::Lines => shared::VIEW_LINES,
            View::Distance => shared::VIEW_DISTANCE,
        }
    }
}

/// The sRGB colour the steps view paints level `index` with (levels above 15 share the last).
pub fn step_color(index: usize) -> [u8; 3] {
    const COLORS: [u32; 16] = [
        shared::STEP_COLOR_0,
        shared::STEP_COLOR_1,
        shared::STEP_COLOR_2,
        shared::STEP_COLOR_3,
        shared::STEP_COLOR_4,
        shared::STEP_COLOR_5,
        shared::STEP_COLOR_6,
        shared::STEP_COLOR_7,
        shared::STEP_COLOR_8,
        shared::STEP_COLOR_9,
        shared::STEP_COLOR_10,
        shared::STEP_COLOR_11,
        shared::STEP_COLOR_12,
        shared::STEP_COLOR_13,
        shared::STEP_COLOR_14,
        shared::STEP_COLOR_15,
    ];
    let rgb = COLORS[index.min(15)];
    [(rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8]
}

/// The sRGB colours of the lines view: silhouette, convex crease, concave crease, material
/// boundary.
pub fn line_colors() -> [[u8; 3]; 4] {
    [
        shared::LINE_COLOR_SILHOUETTE,
        shared::LINE_COLOR_CONVEX,
        shared::LINE_COLOR_CONCAVE,
        shared::LINE_COLOR_MATERIAL,
    ]
    .map(|rgb| [(rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8])
}
