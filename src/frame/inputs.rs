//! What the formulas take from a style, a scene's lights and a camera, in the terms both sides
//! use: the frame's uniforms are made from these, and the CPU reference ([`crate::check::reference`],
//! which re-exports them) computes with them.

use glam::{Mat4, Vec3};

use crate::scene::camera::Lens;
use crate::scene::Lights;
use crate::style::Style;

/// A directional light as the shading pass sees it: direction in view space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewLight {
    /// Unit direction towards the light, view space.
    pub direction: Vec3,
    /// Intensity `l_{s,j}`.
    pub intensity: f32,
    /// Colour `c_{l,j}`.
    pub color: Vec3,
}

/// A point light as the shading pass sees it: position in view space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewPointLight {
    /// Where the light is, view space.
    pub position: Vec3,
    /// Intensity `l_{s,j}`.
    pub intensity: f32,
    /// Colour `c_{l,j}`.
    pub color: Vec3,
}

/// Everything formula 15 needs besides the pixel: the lights in view space and the style.
#[derive(Clone, Debug)]
pub struct ShadingInputs {
    /// Ambient intensity `l_s`.
    pub ambient_intensity: f32,
    /// Ambient colour `c_l`.
    pub ambient_color: Vec3,
    /// Directional lights in view space.
    pub lights: Vec<ViewLight>,
    /// Point lights in view space.
    pub points: Vec<ViewPointLight>,
    /// The style (step input and step function).
    pub style: Style,
    /// Each material's step function (the style's with the material's overrides), by
    /// material id; a material past the end takes the style's.
    pub material_steps: Vec<crate::style::StepFunction>,
}

impl ShadingInputs {
    /// The lights of a scene seen from a camera with world → view matrix `view`.
    pub fn new(lights: &Lights, view: Mat4, style: &Style) -> Self {
        ShadingInputs {
            ambient_intensity: lights.ambient.intensity,
            ambient_color: lights.ambient.color.into(),
            lights: lights
                .directional
                .iter()
                .map(|l| ViewLight {
                    direction: view.transform_vector3(Vec3::from(l.direction)).normalize_or_zero(),
                    intensity: l.intensity,
                    color: l.color.into(),
                })
                .collect(),
            points: lights
                .point
                .iter()
                .map(|l| ViewPointLight {
                    position: view.transform_point3(Vec3::from(l.position)),
                    intensity: l.intensity,
                    color: l.color.into(),
                })
                .collect(),
            style: style.clone(),
            material_steps: Vec::new(),
        }
    }

    /// The step function of material `material`.
    pub fn steps_of(&self, material: usize) -> &crate::style::StepFunction {
        self.material_steps.get(material).unwrap_or(&self.style.steps)
    }

    /// Every light at a surface point `position` (view space): the unit direction towards it
    /// (0 where a point light sits on the point), its intensity and colour; directional lights
    /// first.
    pub fn lights_at(&self, position: Vec3) -> impl Iterator<Item = (Vec3, f32, Vec3)> + '_ {
        let directional = self.lights.iter().map(|l| (l.direction, l.intensity, l.color));
        let points = self.points.iter().map(move |l| {
            let to = l.position - position;
            let length2 = to.dot(to);
            let direction = if length2 > 0.0 { to / length2.sqrt() } else { Vec3::ZERO };
            (direction, l.intensity, l.color)
        });
        directional.chain(points)
    }
}

impl ShadingInputs {
    /// `c̄_l`: the mean of the ambient, directional and point light colours, weighted by their
    /// intensities (black when every intensity is 0).
    pub fn mean_light_color(&self) -> Vec3 {
        let mut sum = self.ambient_intensity * self.ambient_color;
        let mut weight = self.ambient_intensity;
        let directional = self.lights.iter().map(|l| (l.intensity, l.color));
        for (intensity, color) in
            directional.chain(self.points.iter().map(|l| (l.intensity, l.color)))
        {
            sum += intensity * color;
            weight += intensity;
        }
        if weight > 0.0 {
            sum / weight
        } else {
            Vec3::ZERO
        }
    }
}

/// What the edge-detection pass needs besides the G-buffer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeParams {
    /// Output size in pixels.
    pub width: u32,
    /// Output size in pixels.
    pub height: u32,
    /// The camera's rays.
    pub lens: Lens,
    /// A convex pair of facet normals with a dot product below this is a crease:
    /// `cos(180° − convex_crease_deg)`.
    pub convex_limit: f32,
    /// The same for concave pairs.
    pub concave_limit: f32,
    /// τ_z.
    pub depth_threshold: f32,
    /// The angle one pixel subtends vertically, radians (`2 tan(fov_y / 2) / height`); for an
    /// orthographic camera the pixel's height in world units (`view height / height`).
    pub pixel_angle: f32,
    /// `lines.host_cuts`: a host surface cutting in front of the model draws a silhouette.
    pub host_cuts: bool,
    /// `lines.min_length` in pixels on this output: the speck filter's length (under 2: off).
    pub min_length_px: u32,
}

impl EdgeParams {
    /// The parameters of `lines` for a frame of `extent` seen by `camera`.
    pub fn new(
        lines: &crate::style::Lines,
        camera: &crate::Camera,
        extent: ash::vk::Extent2D,
    ) -> Self {
        let aspect = extent.width as f32 / extent.height.max(1) as f32;
        let lens = camera.lens(aspect);
        let limit = |deg: f32| (180.0 - deg).to_radians().cos();
        EdgeParams {
            width: extent.width,
            height: extent.height,
            lens,
            convex_limit: limit(lines.convex_crease_deg),
            concave_limit: limit(lines.concave_crease_deg),
            depth_threshold: lines.depth_threshold,
            pixel_angle: 2.0 * lens.half[1] / extent.height.max(1) as f32,
            host_cuts: lines.host_cuts,
            min_length_px: lines.min_length_px(extent.height),
        }
    }
}
