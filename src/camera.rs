//! The camera: where it is, what it looks at, and its projection (Vulkan clip space).

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::scene::Bounds;

/// A perspective camera in the scene's own coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The eye position.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// Which way is up (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_deg: f32,
    /// Near plane distance (> 0).
    pub near: f32,
    /// Far plane distance (> near).
    pub far: f32,
}

/// The default vertical field of view.
pub const DEFAULT_FOV_Y_DEG: f32 = 30.0;

/// Where a framing camera puts the model in the picture ([`Camera::framing_scene_in`]): how
/// much of the frame it may span and where its centre goes. A style carries one
/// ([`crate::Style::framing`]); the command line frames with it when no camera file is
/// given.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Framing {
    /// The model fits within this share of the frame around its centre's place: 0.9 keeps
    /// every point inside the central 90 % when centred. Range (0.2, 1].
    pub fill: f32,
    /// Where the model's centre goes, in half-widths and half-heights of the frame from its
    /// centre: x to the right, y up; `[0, 0]` centres it. Each `|offset| + fill` is at most 1,
    /// so that nothing leaves the frame.
    pub offset: [f32; 2],
}

impl Default for Framing {
    /// Centred, within the central 90 %: what [`Camera::framing`] does.
    fn default() -> Self {
        Framing { fill: 0.9, offset: [0.0, 0.0] }
    }
}

impl Framing {
    /// Checks the ranges; errors name `framing.fill` or `framing.offset`.
    pub fn validate(&self) -> Result<()> {
        if !(self.fill > 0.2 && self.fill <= 1.0) {
            return Err(Error::invalid(
                "framing.fill",
                format!("{} (allowed: 0.2 < fill ≤ 1)", self.fill),
            ));
        }
        if self.offset.iter().any(|o| !o.is_finite() || o.abs() + self.fill > 1.0 + 1e-6) {
            return Err(Error::invalid(
                "framing.offset",
                format!("{:?} (each |offset| + fill at most 1)", self.offset),
            ));
        }
        Ok(())
    }
}

impl Camera {
    /// A camera that frames `bounds` for an image of `aspect` = width / height: a three-quarter
    /// view from the front (+z), a little to the right and above, at the distance where every
    /// corner of the box falls inside the central 90 % of the image.
    pub fn framing(bounds: &Bounds, aspect: f32) -> Camera {
        Self::framing_points(bounds, corners(bounds), aspect, &Framing::default())
    }

    /// Like [`Camera::framing`], but fits the scene's vertices rather than its box's corners:
    /// tighter for shapes that fill their box poorly.
    pub fn framing_scene(scene: &crate::scene::Scene, aspect: f32) -> Option<Camera> {
        Self::framing_scene_in(scene, aspect, &Framing::default())
    }

    /// Like [`Camera::framing_scene`], placing the model as `framing` says: the camera moves
    /// parallel to the picture so that the centre of the scene's box lands at
    /// `framing.offset`, at the distance where every vertex falls within `framing.fill` of
    /// the frame around that place.
    pub fn framing_scene_in(
        scene: &crate::scene::Scene,
        aspect: f32,
        framing: &Framing,
    ) -> Option<Camera> {
        let bounds = scene.bounds()?;
        let points = scene.meshes.iter().flat_map(crate::scene::Mesh::placed_positions);
        Some(Self::framing_points(&bounds, points, aspect, framing))
    }

    /// Looks at the centre of `bounds` from the default direction, from where every point of
    /// `points` falls inside the window `framing` gives. In double precision, so that models
    /// of any size `f32` holds are framed alike (squares of 1e20 or 1e-20 overflow `f32`).
    fn framing_points(
        bounds: &Bounds,
        points: impl Iterator<Item = Vec3>,
        aspect: f32,
        framing: &Framing,
    ) -> Camera {
        let margin = f64::from(framing.fill.clamp(0.2, 1.0));
        let [ox, oy] = framing.offset.map(|o| f64::from(if o.is_finite() { o } else { 0.0 }));
        let (min, max) = (bounds.min.as_dvec3(), bounds.max.as_dvec3());
        let center = (min + max) * 0.5;
        // A box of one point has no size: frame a little of the space around it instead.
        let radius = match (max - min).length() * 0.5 {
            r if r > 0.0 => r,
            _ => center.abs().max_element().max(1.0) * 1e-3,
        };
        let full_tan_y = (f64::from(DEFAULT_FOV_Y_DEG).to_radians() * 0.5).tan();
        let full_tan_x = full_tan_y * f64::from(aspect).max(1e-3);
        let (tan_x, tan_y) = (full_tan_x * margin, full_tan_y * margin);
        let (azimuth, elevation) = (20f64.to_radians(), 15f64.to_radians());
        let back = DVec3::new(
            azimuth.sin() * elevation.cos(),
            elevation.sin(),
            azimuth.cos() * elevation.cos(),
        );
        let right = DVec3::Y.cross(back).normalize();
        let up = back.cross(right);
        // The camera sits at distance d, moved parallel to the picture by −(ox tan_x' d) right
        // and −(oy tan_y' d) up (tan' the whole frame's), so the centre lands at the offset.
        // A point at offset p from the centre is inside the window about it when
        // |p·right + ox tan_x' (p·back)| ≤ tan_x (d − p·back), and the same for up.
        let distance = points
            .map(|point| {
                let p = point.as_dvec3() - center;
                let depth = p.dot(back);
                let x = (p.dot(right) + ox * full_tan_x * depth).abs() / tan_x;
                let y = (p.dot(up) + oy * full_tan_y * depth).abs() / tan_y;
                depth + x.max(y)
            })
            .fold(radius * 1e-3, f64::max);
        let shift = -right * (ox * full_tan_x * distance) - up * (oy * full_tan_y * distance);
        Camera {
            eye: (center + back * distance + shift).as_vec3(),
            target: (center + shift).as_vec3(),
            up: Vec3::Y,
            fov_y_deg: DEFAULT_FOV_Y_DEG,
            near: (distance - radius * 1.5).max(distance * 0.01) as f32,
            far: (distance + radius * 1.5) as f32,
        }
    }

    /// Checks that the camera can make a view and a projection.
    pub fn validate(&self) -> Result<()> {
        let finite = [self.eye, self.target, self.up].iter().all(|v| v.is_finite());
        let forward = (self.target - self.eye).as_dvec3();
        let up = self.up.as_dvec3();
        if !finite
            || forward.length() <= 0.0
            || forward.cross(up).length() <= 1e-6 * forward.length() * up.length()
        {
            return Err(Error::invalid(
                "camera",
                "eye, target and up must be finite, eye ≠ target, and up not along the view",
            ));
        }
        if !(self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) {
            return Err(Error::invalid(
                "camera.fov_y_deg",
                format!("{} (allowed: 0 < fov < 180)", self.fov_y_deg),
            ));
        }
        if !(self.near > 0.0 && self.far > self.near && self.far.is_finite()) {
            return Err(Error::invalid(
                "camera.near/far",
                format!("near {} far {} (need 0 < near < far)", self.near, self.far),
            ));
        }
        Ok(())
    }

    /// World → view: right-handed, looking down −z. Computed in double precision (the
    /// direction's length squares the scene's size), then rounded.
    pub fn view(&self) -> Mat4 {
        let eye = self.eye.as_dvec3();
        let forward = (self.target.as_dvec3() - eye).normalize();
        let side = forward.cross(self.up.as_dvec3()).normalize();
        let up = side.cross(forward);
        DMat4::from_cols(
            DVec4::new(side.x, up.x, -forward.x, 0.0),
            DVec4::new(side.y, up.y, -forward.y, 0.0),
            DVec4::new(side.z, up.z, -forward.z, 0.0),
            DVec4::new(-side.dot(eye), -up.dot(eye), forward.dot(eye), 1.0),
        )
        .as_mat4()
    }

    /// View → Vulkan clip space (y down, depth 0..1) for an image of `aspect` = width / height.
    pub fn proj(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::vulkan::perspective(
            self.fov_y_deg.to_radians(),
            aspect,
            self.near,
            self.far,
        )
    }

    /// The camera as written by `--camera-out`, for an output of `width` × `height`.
    pub fn to_file(&self, width: u32, height: u32) -> CameraFile {
        let aspect = width as f32 / height.max(1) as f32;
        CameraFile {
            width,
            height,
            eye: self.eye.to_array(),
            target: self.target.to_array(),
            up: self.up.to_array(),
            fov_y_deg: self.fov_y_deg,
            near: self.near,
            far: self.far,
            view: self.view().to_cols_array(),
            proj: self.proj(aspect).to_cols_array(),
        }
    }

    /// Reads a camera file (`--camera`): eye, target, up, fov and planes are used; the matrices
    /// are recomputed for the output size.
    pub fn from_json(text: &str, path: &std::path::Path) -> Result<Camera> {
        let file: CameraFile = serde_json::from_str(text).map_err(|e| Error::Asset {
            path: path.into(),
            line: Some(e.line()),
            reason: format!("not a gongbi camera file: {e}"),
        })?;
        let camera = Camera {
            eye: file.eye.into(),
            target: file.target.into(),
            up: file.up.into(),
            fov_y_deg: file.fov_y_deg,
            near: file.near,
            far: file.far,
        };
        camera.validate().map_err(|e| Error::asset(path, e.to_string()))?;
        Ok(camera)
    }
}

/// The eight corners of a box.
pub fn corners(bounds: &Bounds) -> impl Iterator<Item = Vec3> + '_ {
    (0..8).map(|i| {
        Vec3::new(
            if i & 1 == 0 { bounds.min.x } else { bounds.max.x },
            if i & 2 == 0 { bounds.min.y } else { bounds.max.y },
            if i & 4 == 0 { bounds.min.z } else { bounds.max.z },
        )
    })
}

/// The JSON camera file of SPEC §8; matrices column-major, `proj` in Vulkan clip space.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CameraFile {
    /// The output width it was written for.
    pub width: u32,
    /// The output height it was written for.
    pub height: u32,
    /// The eye position.
    pub eye: [f32; 3],
    /// The point looked at.
    pub target: [f32; 3],
    /// Which way is up.
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// World → view, column-major.
    #[serde(default)]
    pub view: [f32; 16],
    /// View → clip, column-major.
    #[serde(default)]
    pub proj: [f32; 16],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_puts_the_box_inside_the_frustum() {
        let bounds = Bounds { min: Vec3::new(-1.0, 0.0, -0.5), max: Vec3::new(1.0, 3.0, 0.5) };
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            let camera = Camera::framing(&bounds, aspect);
            camera.validate().unwrap();
            let clip = camera.proj(aspect) * camera.view();
            let mut extent = 0f32;
            for corner in corners(&bounds) {
                let p = clip.project_point3(corner);
                assert!(
                    p.x.abs() <= 0.9001 && p.y.abs() <= 0.9001 && (0.0..1.0).contains(&p.z),
                    "{p}"
                );
                extent = extent.max(p.x.abs()).max(p.y.abs());
            }
            assert!(extent > 0.899, "the box should touch the margin, reaches {extent}");
        }
    }

    #[test]
    fn an_offset_framing_puts_the_centre_there_and_keeps_the_model_in_its_window() {
        let mesh = crate::shapes::mesh(
            "box",
            &crate::shapes::cuboid(Vec3::new(-1.0, 0.0, -0.5), Vec3::new(1.0, 3.0, 0.5)),
            0,
        )
        .unwrap();
        let scene = crate::scene::Scene { meshes: vec![mesh], ..Default::default() };
        let framing = Framing { fill: 0.7, offset: [-0.25, 0.2] };
        framing.validate().unwrap();
        for aspect in [0.5, 1.0, 16.0 / 9.0] {
            let camera = Camera::framing_scene_in(&scene, aspect, &framing).unwrap();
            camera.validate().unwrap();
            let clip = camera.proj(aspect) * camera.view();
            let bounds = scene.bounds().unwrap();
            let centre = clip.project_point3(bounds.center());
            // Vulkan's clip space has y down: up 0.2 is −0.2.
            assert!((centre.x + 0.25).abs() < 1e-4 && (centre.y + 0.2).abs() < 1e-4, "{centre}");
            let mut reach = 0f32;
            for corner in corners(&bounds) {
                let p = clip.project_point3(corner);
                let (dx, dy) = ((p.x + 0.25).abs(), (p.y + 0.2).abs());
                assert!(dx <= 0.7001 && dy <= 0.7001 && (0.0..1.0).contains(&p.z), "{p}");
                reach = reach.max(dx).max(dy);
            }
            assert!(reach > 0.699, "the box should touch the window, reaches {reach}");
        }
        let bad = Framing { fill: 0.9, offset: [0.2, 0.0] };
        assert!(bad.validate().unwrap_err().to_string().contains("framing.offset"));
    }

    #[test]
    fn camera_file_round_trips() {
        let bounds = Bounds { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let camera = Camera::framing(&bounds, 1.5);
        let json = serde_json::to_string(&camera.to_file(300, 200)).unwrap();
        let back = Camera::from_json(&json, std::path::Path::new("c.json")).unwrap();
        assert_eq!(back, camera);
        let err = Camera::from_json("{\"eye\": 1}", std::path::Path::new("c.json")).unwrap_err();
        assert!(err.to_string().starts_with("c.json:1: not a gongbi camera file"), "{err}");
    }
}
