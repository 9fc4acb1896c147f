//! The camera: where it is, what it looks at, and its projection (Vulkan clip space):
//! perspective, or orthographic (parallel: the views of Chinese painting's scrolls and album
//! leaves). [`Camera::from_matrices`] reads a host's own view and projection matrices.

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::scene::Bounds;

/// How a camera projects: through a point (perspective) or along parallel rays.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Projection {
    /// Perspective, with the camera's [`Camera::fov_y_deg`].
    #[default]
    Perspective,
    /// Orthographic (parallel): the image spans `height` world units vertically (and height ·
    /// aspect across), whatever the distance; [`Camera::fov_y_deg`] is not used. The linear
    /// depth the passes see is the distance from the eye's plane, so the eye stands where a
    /// perspective camera's would ([`Camera::orthographic`] keeps it).
    Orthographic {
        /// The vertical extent of the view, world units (> 0).
        height: f32,
    },
}

/// A camera in the scene's own coordinates.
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
    /// Far plane distance (> near). A perspective camera's may be `f32::INFINITY` (or
    /// `f32::MAX`, what a camera file writes for it): no far plane.
    pub far: f32,
    /// Perspective or orthographic.
    pub projection: Projection,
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
            projection: Projection::Perspective,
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
        if let Projection::Orthographic { height } = self.projection {
            if !(height > 0.0 && height.is_finite()) {
                return Err(Error::invalid(
                    "camera.projection",
                    format!("orthographic height {height} (allowed: finite, > 0)"),
                ));
            }
        } else if !(self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) {
            return Err(Error::invalid(
                "camera.fov_y_deg",
                format!("{} (allowed: 0 < fov < 180)", self.fov_y_deg),
            ));
        }
        let infinite_ok = !self.is_orthographic() || self.far.is_finite();
        if !(self.near > 0.0 && self.far > self.near && infinite_ok) {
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
        match self.projection {
            // No far plane: near · far would overflow.
            Projection::Perspective if self.far >= f32::MAX => {
                glam::camera::rh::proj::vulkan::perspective_infinite(
                    self.fov_y_deg.to_radians(),
                    aspect,
                    self.near,
                )
            }
            Projection::Perspective => glam::camera::rh::proj::vulkan::perspective(
                self.fov_y_deg.to_radians(),
                aspect,
                self.near,
                self.far,
            ),
            Projection::Orthographic { height } => {
                let (half_w, half_h) = (0.5 * height * aspect, 0.5 * height);
                glam::camera::rh::proj::vulkan::orthographic(
                    -half_w, half_w, -half_h, half_h, self.near, self.far,
                )
            }
        }
    }

    /// Whether the camera projects along parallel rays.
    pub fn is_orthographic(&self) -> bool {
        matches!(self.projection, Projection::Orthographic { .. })
    }

    /// The same camera, orthographic: the eye where it is, the view spanning vertically what the
    /// perspective view spans at the target's distance (`2 · distance · tan(fov / 2)`). An
    /// orthographic camera stays as it is.
    pub fn orthographic(&self) -> Camera {
        if self.is_orthographic() {
            return *self;
        }
        let distance = (self.target - self.eye).length();
        let height = 2.0 * distance * (self.fov_y_deg.to_radians() * 0.5).tan();
        Camera { projection: Projection::Orthographic { height }, ..*self }
    }

    /// What one pixel's ray needs, for an image of `aspect`: for a perspective camera
    /// tan(fov_x / 2) and tan(fov_y / 2) (a pixel's view ray at depth 1 is `(ndc.x · tx,
    /// −ndc.y · ty, −1)`), for an orthographic one the view's half width and half height in
    /// world units (the ray through a pixel starts at `(ndc.x · hx, −ndc.y · hy, 0)` and runs
    /// along −z).
    pub fn lens(&self, aspect: f32) -> Lens {
        match self.projection {
            Projection::Perspective => {
                let tan_y = (self.fov_y_deg.to_radians() * 0.5).tan();
                Lens { half: [tan_y * aspect, tan_y], orthographic: false }
            }
            Projection::Orthographic { height } => {
                Lens { half: [0.5 * height * aspect, 0.5 * height], orthographic: true }
            }
        }
    }

    /// The camera of a host's own `view` (world → view, rigid, right-handed, looking down −z)
    /// and `proj` (view → clip) matrices, for an image of `aspect` = width / height. `proj` may
    /// be any common perspective or orthographic projection: Vulkan's clip space (y down,
    /// depth 0..1) or OpenGL's y up (read as the same camera: gongbi's image is the right way
    /// up), standard or reversed depth (1 at the near plane), a finite or infinite far plane
    /// (an infinite one is `far = f32::INFINITY`).
    /// The depth convention is read, not kept: gongbi draws with its own.
    ///
    /// Errors ([`Error::Invalid`], one line): a non-finite matrix; a view that is not rigid
    /// (scale, shear, mirroring, projection); a projection that is singular, has no depth range
    /// (near = far, or not both in front of the eye), is off centre (jittered, or an
    /// asymmetric frustum) or oblique, or whose aspect ratio is not the image's.
    pub fn from_matrices(view: Mat4, proj: Mat4, aspect: f32) -> Result<Camera> {
        let invalid = |reason: String| Error::invalid("camera matrices", reason);
        if !(view.is_finite() && proj.is_finite() && aspect > 0.0 && aspect.is_finite()) {
            return Err(invalid("a NaN or infinite value (or aspect ratio)".into()));
        }
        let v = view.as_dmat4();
        let r = glam::DMat3::from_mat4(v);
        let orthonormal = (r.transpose() * r - glam::DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|e| e.abs() < 1e-4);
        if !orthonormal || r.determinant() < 0.0 || v.row(3) != DVec4::W {
            return Err(invalid(
                "the view matrix is not rigid (a rotation and a translation only)".into(),
            ));
        }
        let p = proj.as_dmat4();
        let rows = [p.row(0), p.row(1), p.row(2), p.row(3)];
        let tiny = |x: f64, scale: f64| x.abs() <= 1e-6 * scale.abs().max(1e-30);
        let (sx, sy) = (rows[0].x, rows[1].y);
        if sx == 0.0 || sy == 0.0 {
            return Err(invalid("the projection is singular".into()));
        }
        let perspective = tiny(rows[3].x, 1.0)
            && tiny(rows[3].y, 1.0)
            && (rows[3].z + 1.0).abs() < 1e-6
            && tiny(rows[3].w, 1.0);
        let orthographic = tiny(rows[3].x, 1.0)
            && tiny(rows[3].y, 1.0)
            && tiny(rows[3].z, 1.0)
            && (rows[3].w - 1.0).abs() < 1e-6;
        if !perspective && !orthographic {
            return Err(invalid(
                "the projection is neither perspective (w = −z) nor orthographic (w = 1)".into(),
            ));
        }
        // The x and y rows may only scale: an offset (jitter, an asymmetric frustum) or a
        // shear along z (an oblique projection) is refused.
        let skew = [rows[0].y, rows[0].z, rows[0].w, rows[1].x, rows[1].z, rows[1].w];
        if !skew.iter().all(|&e| tiny(e, sx.abs().max(sy.abs()))) {
            return Err(invalid(
                "the projection is off centre or oblique (x and y may only be scaled)".into(),
            ));
        }
        if ((sx * f64::from(aspect)).abs() - sy.abs()).abs() > 1e-4 * sy.abs() {
            return Err(invalid(format!(
                "the projection's aspect ratio {:.4} is not the image's {aspect:.4}",
                sy.abs() / sx.abs()
            )));
        }
        // Depth: z_clip = A z + B over the view z; where it reaches 0 and where w (the eye
        // distance t for perspective, 1 for orthographic) are the near and far planes, in
        // either order (reversed depth).
        let (a, b) = (rows[2].z, rows[2].w);
        let (t0, t1) = if perspective {
            // depth(t) = −A + B / t for t = −z: 0 at B / A, 1 at B / (A + 1).
            (b / a, b / (a + 1.0))
        } else {
            // depth(t) = −A t + B: 0 at B / A, 1 at (B − 1) / A.
            (b / a, (b - 1.0) / a)
        };
        // A plane at ±∞ (B / 0: an infinite far plane) is the plane at infinity.
        let at_infinity = |t: f64| if t.is_infinite() { f64::INFINITY } else { t };
        let (t0, t1) = (at_infinity(t0), at_infinity(t1));
        let (near, far) = (t0.min(t1), t0.max(t1));
        let in_front = if perspective { near > 0.0 } else { near.is_finite() };
        if !(in_front && far > near) || near.is_nan() {
            return Err(invalid(format!(
                "the projection has no depth range in front of the eye (planes at {t0} and {t1})"
            )));
        }
        let inverse = v.inverse();
        let forward = inverse.transform_vector3(-DVec3::Z);
        let up = inverse.transform_vector3(DVec3::Y);
        // The passes measure depth from the eye's plane, and need what they draw in front of
        // it: an orthographic view whose near plane is not in front of the eye is drawn from
        // an eye moved back along the axis (the parallel picture does not change).
        let back = if perspective { 0.0 } else { (1e-3 - near).max(0.0) };
        let eye = inverse.transform_point3(DVec3::ZERO) - forward * back;
        let (near, far) = (near + back, far + back);
        let far = if far < f64::from(f32::MAX) { far as f32 } else { f32::INFINITY };
        // The target: a point ahead on the axis (only turntables and framing offsets use it).
        let reach = if far.is_finite() { 0.5 * (near + f64::from(far)) } else { near * 100.0 };
        let (projection, fov_y_deg) = if perspective {
            (Projection::Perspective, (2.0 * (1.0 / sy.abs()).atan()).to_degrees() as f32)
        } else {
            (Projection::Orthographic { height: (2.0 / sy.abs()) as f32 }, DEFAULT_FOV_Y_DEG)
        };
        let camera = Camera {
            eye: eye.as_vec3(),
            target: (eye + forward * reach.max(1e-6)).as_vec3(),
            up: up.as_vec3(),
            fov_y_deg,
            near: near as f32,
            far,
            projection,
        };
        camera.validate().map_err(|e| invalid(e.to_string()))?;
        Ok(camera)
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
            // JSON has no infinity: f32::MAX is read back as no far plane.
            far: self.far.min(f32::MAX),
            view: self.view().to_cols_array(),
            proj: self.proj(aspect).to_cols_array(),
            projection: self.is_orthographic().then(|| "ortho".to_owned()),
            ortho_height: match self.projection {
                Projection::Orthographic { height } => Some(height),
                Projection::Perspective => None,
            },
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
        let projection = match (file.projection.as_deref(), file.ortho_height) {
            (None | Some("perspective"), _) => Projection::Perspective,
            (Some("ortho" | "orthographic"), Some(height)) => Projection::Orthographic { height },
            (Some("ortho" | "orthographic"), None) => {
                return Err(Error::asset(path, "an \"ortho\" camera needs its \"ortho_height\""));
            }
            (Some(other), _) => {
                return Err(Error::asset(
                    path,
                    format!("projection \"{other}\" (allowed: \"perspective\", \"ortho\")"),
                ));
            }
        };
        let camera = Camera {
            eye: file.eye.into(),
            target: file.target.into(),
            up: file.up.into(),
            fov_y_deg: file.fov_y_deg,
            near: file.near,
            far: file.far,
            projection,
        };
        camera.validate().map_err(|e| Error::asset(path, e.to_string()))?;
        Ok(camera)
    }
}

/// What a pixel's view ray needs ([`crate::Camera::lens`]): for a perspective camera
/// tan(fov_x / 2) and tan(fov_y / 2), for an orthographic one the view's half width and half
/// height in world units. The shaders' twin is `frame.tan_half_fov` and `frame.orthographic`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lens {
    /// tan(fov_x / 2), tan(fov_y / 2); or the half width and height (orthographic).
    pub half: [f32; 2],
    /// Rays are parallel (along −z), starting on the eye's plane.
    pub orthographic: bool,
}

impl Lens {
    /// The direction of the view ray through the centre of pixel (`x`, `y`) of a `width` ×
    /// `height` image, scaled to z = −1: [`view_ray`] for a perspective camera, (0, 0, −1) for
    /// an orthographic one. The shaders' `view_ray`.
    pub fn ray(&self, x: u32, y: u32, width: u32, height: u32) -> Vec3 {
        if self.orthographic {
            Vec3::NEG_Z
        } else {
            view_ray(x, y, width, height, self.half)
        }
    }

    /// The view-space point at linear depth `depth` on the ray through pixel (`x`, `y`): the
    /// ray times the depth for a perspective camera (the same bits as before orthographic
    /// cameras), `(ndc.x · hx, −ndc.y · hy, −depth)` for an orthographic one. The shaders'
    /// `view_position`.
    pub fn position(&self, x: u32, y: u32, width: u32, height: u32, depth: f32) -> Vec3 {
        if self.orthographic {
            let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
            let ndc_y = (y as f32 + 0.5) / height as f32 * 2.0 - 1.0;
            Vec3::new(ndc_x * self.half[0], -ndc_y * self.half[1], -depth)
        } else {
            view_ray(x, y, width, height, self.half) * depth
        }
    }
}

/// The view-space ray through the centre of pixel (`x`, `y`) of a `width` × `height` image
/// of a perspective camera, scaled to depth 1 (z = −1), so a surface point at linear depth `d`
/// is `d` times it; the shaders' `view_ray`.
pub fn view_ray(x: u32, y: u32, width: u32, height: u32, tan_half_fov: [f32; 2]) -> Vec3 {
    let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
    let ndc_y = (y as f32 + 0.5) / height as f32 * 2.0 - 1.0;
    Vec3::new(ndc_x * tan_half_fov[0], -ndc_y * tan_half_fov[1], -1.0)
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
    /// `"perspective"` (the default, and what a file without it means) or `"ortho"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub projection: Option<String>,
    /// An orthographic camera's vertical extent, world units (`height` is the image's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ortho_height: Option<f32>,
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
        let mesh = crate::scene::shapes::mesh(
            "box",
            &crate::scene::shapes::cuboid(Vec3::new(-1.0, 0.0, -0.5), Vec3::new(1.0, 3.0, 0.5)),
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
