//! A style's own light rig, which lights the frame in place of the scene's lights.

use super::*;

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
