//! The style: every knob of the look, with the paper's numbers as defaults.
//!
//! A [`Style`] is one serde struct; [`Style::from_toml`] reads it from a style file (see
//! [`crate::style::file`] and `assets/styles/*.toml`), where every key is optional and takes the
//! value of the preset the file names. Colours are `"#RRGGBB"` sRGB strings in files and
//! `[f32; 3]` sRGB in [0, 1] here ([`srgb_hex`]).

pub mod file;
mod lights;
mod lines;
mod materials;
mod painting;
mod steps;

pub use lights::*;
pub use lines::*;
pub use materials::*;
pub use painting::*;
pub use steps::*;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::scene::{AmbientLight, DirectionalLight, Lights, PointLight};
use crate::vk::shaders::shared::MAX_STEP_LEVELS;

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
    /// The pigment of what a model leaves unpainted.
    #[serde(default)]
    pub pigment: Pigment,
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
    /// scene, not an error. A style file's tables replace its preset's whole. Default none;
    /// the `gongbi` preset has the built-in scene's inks ([`Style::built_in_scene_inks`]).
    #[serde(default, with = "crate::style::file::sorted_table")]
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
        let profile = StrokeProfile::Orchid;
        let paper = Lines::default();
        Style {
            step_input: StepInput::Lit,
            // The light as a gentle secondary modelling under the washes: a tenth of the tone.
            steps: StepFunction {
                levels: vec![0.9, 0.925, 0.95, 0.975, 1.0],
                feather: 0.1,
                ..StepFunction::paper()
            },
            curvature_strength: 0.15,
            shading: Shading::default(),
            paper_color: srgb_hex(0xECE2CC),
            silk: Silk { ageing: 0.6, ..Silk::default() },
            wash: Wash { enabled: true, distance: 90.0, strength: 0.65, curve: 1.5, share: 0.3 },
            water_line: WaterLine { enabled: true, width: 2.2, variation: 0.3, inner: 0.35 },
            // Shell white (蛤粉) for what the model leaves unpainted, washed pale.
            pigment: Pigment { enabled: true, ..Pigment::default() },
            ambient_overrides: Vec::new(),
            lines: Lines {
                // Iron wire (铁线描) where the lines are strokes (the object-space method): even,
                // firm at the start, a short lift at the end.
                silhouette: LineType { profile: StrokeProfile::Iron, ..LineType::new(2.6, ink) },
                crease: LineType { profile: StrokeProfile::Iron, ..LineType::new(1.6, ink) },
                material: LineType { profile: StrokeProfile::Iron, ..LineType::new(1.6, ink) },
                // The form's interior drawing (白描), finer than the outline as a painter's
                // inner lines are; thresholds chosen on the bunny, spot and the vase so that
                // only the form's strong folds and turns draw (assets/styles/gongbi.toml).
                // Laid as orchid-leaf strokes (兰叶描), out of the silk and back into it.
                suggestive: InteriorLine {
                    enabled: true,
                    width: 1.5,
                    ink,
                    threshold: 64.0,
                    profile,
                },
                ridge: InteriorLine { enabled: true, width: 1.3, ink, threshold: 20.0, profile },
                valley: InteriorLine { enabled: true, width: 1.5, ink, threshold: 20.0, profile },
                convex_crease_deg: 120.0,
                // A painter draws strokes, not ticks: the bunny's ear ticks are under 20 px.
                min_length: 24.0,
                // The outline over the lines inside it (object-space lines).
                outer_weight: 1.25,
                // Inner lines drawn in one movement: spot's crests no longer zigzag with its
                // triangles; the bunny's folds keep their course.
                interior_smoothing: 2.5,
                ..paper
            },
            background: Background::Silk,
            framing: crate::scene::camera::Framing { fill: 0.8, offset: [-0.15, -0.06] },
            materials: Style::built_in_scene_inks(),
            lights: None,
        }
    }

    /// The `gongbi` preset's inks for the built-in scene's materials (`assets/default_scene.mtl`),
    /// as a painter matches the ink to the subject: rouge (胭脂) for the lotus bud's petals,
    /// indigo ink (花青 with ink) for the leaf, its veins and the stems, drawn as orchid-leaf
    /// strokes, ochre ink (赭石 with ink) for the wooden stand. The celadon vase keeps the near-black ink. A model without
    /// these material names is not touched by them, and they are not warned of.
    pub fn built_in_scene_inks() -> Vec<(String, MaterialStyle)> {
        let lines = |ink: u32, profile: Option<StrokeProfile>| {
            let line =
                Some(LineOverride { ink: Some(srgb_hex(ink)), profile, ..Default::default() });
            MaterialLines { silhouette: line, crease: line, material: line, ..Default::default() }
        };
        let orchid = Some(StrokeProfile::Orchid);
        [
            ("lotus_green", lines(0x1E2A40, orchid)),
            ("lotus_petal", lines(0x7A1F2B, None)),
            ("lotus_pink", lines(0x7A1F2B, None)),
            ("lotus_vein", lines(0x1E2A40, orchid)),
            ("rosewood", lines(0x4F3219, None)),
        ]
        .into_iter()
        .map(|(name, lines)| (name.to_string(), MaterialStyle { lines, ..Default::default() }))
        .collect()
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
            pigment: Pigment::default(),
            ambient_overrides: Vec::new(),
            // The paper's lines as they are found: no smoothing of a stroke's path.
            lines: Lines { stroke_smoothing: 0.0, interior_smoothing: 0.0, ..Lines::default() },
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
            ("wash.share", self.wash.share, 0.0, 0.45),
            ("pigment.wash", self.pigment.wash, 0.0, 1.0),
            ("water_line.width", self.water_line.width, 0.0, 4.0),
            ("water_line.variation", self.water_line.variation, 0.0, 1.0),
            ("water_line.inner", self.water_line.inner, 0.0, 1.0),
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
        for (key, color) in
            [("paper_color", self.paper_color), ("pigment.color", self.pigment.color)]
        {
            if color.iter().any(|c| !(0.0..=1.0).contains(c)) {
                return Err(Error::invalid(key, format!("{color:?} (each channel 0 to 1)")));
            }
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
            ("wash.share", resolved.wash.share, 0.0, 0.45),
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
    /// (0: nothing needs it): the longest wash of the style and its materials (a wash in
    /// proportion to the form, [`Wash::share`], needs the form's half width up to where it
    /// reaches `distance`), or the water line beyond the widest ink.
    pub fn distance_reach(&self, height: u32) -> f32 {
        let scale = height as f32 / 1080.0;
        let reach = |w: Wash| match w.share > 0.0 {
            true => w.distance * (0.5 / w.share).max(1.0),
            false => w.distance,
        };
        let wash = self.washes().map(|w| reach(w) * scale).fold(0.0, f32::max);
        let water = if self.water_line.enabled {
            let widest_gap = self.water_line.width * (1.0 + self.water_line.variation);
            self.widest_line(height) * 0.5 + widest_gap * scale + 1.0
        } else {
            0.0
        };
        wash.max(water)
    }

    /// The enabled washes of the style and its materials.
    pub fn washes(&self) -> impl Iterator<Item = Wash> + '_ {
        let materials = self.materials.iter().map(|(name, _)| self.resolve(name).wash);
        std::iter::once(self.wash).chain(materials).filter(|w| w.enabled)
    }

    /// Whether a wash of the style or of one of its materials reaches in proportion to the
    /// form ([`Wash::share`]): the distance field then measures the form's width too.
    pub fn washes_by_form(&self) -> bool {
        self.washes().any(|w| w.share > 0.0)
    }

    /// The widest enabled line of the style and its materials on an output `height` pixels
    /// high, in pixels (an outer contour with its weight, where the lines take it).
    pub fn widest_line(&self, height: u32) -> f32 {
        let materials = self.materials.iter().map(|(name, _)| self.resolve(name).lines);
        materials
            .map(|lines| self.lines.widest_of(lines, height))
            .fold(self.lines.widest(height), f32::max)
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
        let interior = self.lines.interior().map(|l| LineType {
            enabled: l.enabled,
            width: l.width,
            ink: l.ink,
            profile: l.profile,
        });
        let Some(m) = self.material_style(name) else {
            return ResolvedMaterial {
                lines,
                interior,
                steps: self.steps.clone(),
                wash: self.wash,
                k_a: None,
            };
        };
        let overrides = [m.lines.silhouette, m.lines.crease, m.lines.material];
        let lines = std::array::from_fn(|t| overrides[t].map_or(lines[t], |o| o.apply(&lines[t])));
        let overrides = [m.lines.suggestive, m.lines.ridge, m.lines.valley];
        let interior =
            std::array::from_fn(|t| overrides[t].map_or(interior[t], |o| o.apply(&interior[t])));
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
                share: o.share.unwrap_or(wash.share),
            };
        }
        ResolvedMaterial { lines, interior, steps, wash, k_a: m.k_a }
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
