//! Mouse camera control: orbit around the target, pan in the view plane, zoom along the view;
//! and turning a light with the mouse.
//!
//! The camera is changed in place, never rebuilt, so a camera read from a `--camera` file is
//! used exactly until the user moves it. Near and far planes follow the eye after each move.

use std::f32::consts::PI;

use glam::{Mat4, Quat, Vec3};
use gongbi::scene::Bounds;
use gongbi::Camera;

/// Radians of orbit per pixel of mouse travel.
const ORBIT_RAD_PER_PX: f32 = 0.006;
/// The distance kept per wheel notch when zooming in.
const ZOOM_PER_NOTCH: f32 = 0.9;
/// The closest the eye comes to the target above the up axis, in radians.
const POLE_MARGIN: f32 = 0.02;
/// Radians a light turns per pixel of mouse travel.
const LIGHT_RAD_PER_PX: f32 = 0.01;

/// Turns the eye around the target: `dx` pixels about the up axis, `dy` pixels over it.
pub fn orbit(camera: &mut Camera, bounds: &Bounds, dx: f32, dy: f32) {
    let up = camera.up.normalize_or(Vec3::Y);
    let offset = camera.eye - camera.target;
    let yawed = Quat::from_axis_angle(up, -dx * ORBIT_RAD_PER_PX) * offset;
    let right = up.cross(yawed).normalize_or_zero();
    let pitched = Quat::from_axis_angle(right, -dy * ORBIT_RAD_PER_PX) * yawed;
    // Stop short of the poles: looking along `up` has no defined view.
    let angle = pitched.angle_between(up);
    let offset = if right != Vec3::ZERO && angle > POLE_MARGIN && angle < PI - POLE_MARGIN {
        pitched
    } else {
        yawed
    };
    camera.eye = camera.target + offset;
    fit_planes(camera, bounds);
}

/// Moves eye and target together so the point under the cursor follows it (at the target's
/// depth), for a drag of `dx`, `dy` pixels in a view `height` pixels high.
pub fn pan(camera: &mut Camera, bounds: &Bounds, dx: f32, dy: f32, height: f32) {
    let forward = camera.target - camera.eye;
    let distance = forward.length();
    let right = forward.cross(camera.up).normalize_or_zero();
    let up = right.cross(forward).normalize_or_zero();
    let world_per_px = 2.0 * distance * (camera.fov_y_deg.to_radians() * 0.5).tan() / height;
    let shift = (-dx * right + dy * up) * world_per_px;
    camera.eye += shift;
    camera.target += shift;
    fit_planes(camera, bounds);
}

/// Moves the eye toward the target by `notches` wheel notches (negative: away).
pub fn zoom(camera: &mut Camera, bounds: &Bounds, notches: f32) {
    let offset = camera.eye - camera.target;
    let min = bounds.diagonal().max(1e-6) * 0.01;
    let length = (offset.length() * ZOOM_PER_NOTCH.powf(notches)).max(min);
    camera.eye = camera.target + offset.normalize_or(Vec3::Z) * length;
    fit_planes(camera, bounds);
}

/// Turns a light's direction (towards the light) for a drag of `dx`, `dy` pixels so that the
/// light follows the cursor across the picture: right moves it right, down moves it down, and
/// on round behind the model. `to_view` takes the light's space to view space (the identity for
/// a view-space light); the result is a unit vector in the light's space.
pub fn turn_light(direction: Vec3, to_view: Mat4, dx: f32, dy: f32) -> Vec3 {
    let seen = to_view.transform_vector3(direction).normalize_or(Vec3::Z);
    let yawed = Quat::from_axis_angle(Vec3::Y, dx * LIGHT_RAD_PER_PX) * seen;
    let turned = Quat::from_axis_angle(Vec3::X, dy * LIGHT_RAD_PER_PX) * yawed;
    to_view.inverse().transform_vector3(turned).normalize_or(Vec3::Z)
}

/// Near and far planes that hold the scene's bounding sphere, as [`Camera::framing`] chooses
/// them, for the eye's current distance from the scene.
fn fit_planes(camera: &mut Camera, bounds: &Bounds) {
    let radius = (bounds.diagonal() * 0.5).max(1e-6);
    let distance = (camera.eye - bounds.center()).length();
    camera.near = (distance - radius * 1.5).max(distance * 0.01).max(radius * 1e-3);
    camera.far = distance + radius * 1.5;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Camera, Bounds) {
        let bounds = Bounds { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        (Camera::framing(&bounds, 1.5), bounds)
    }

    #[test]
    fn orbit_keeps_the_distance_and_the_target() {
        let (mut camera, bounds) = setup();
        let distance = (camera.eye - camera.target).length();
        orbit(&mut camera, &bounds, 120.0, -40.0);
        assert!(((camera.eye - camera.target).length() - distance).abs() < 1e-4);
        assert_eq!(camera.target, setup().0.target);
        assert!(camera.validate().is_ok());
    }

    #[test]
    fn orbit_stops_at_the_pole() {
        let (mut camera, bounds) = setup();
        orbit(&mut camera, &bounds, 0.0, 1e5);
        assert!(camera.validate().is_ok());
    }

    #[test]
    fn zoom_in_then_out_returns() {
        let (mut camera, bounds) = setup();
        let eye = camera.eye;
        zoom(&mut camera, &bounds, 3.0);
        assert!((camera.eye - camera.target).length() < (eye - camera.target).length());
        zoom(&mut camera, &bounds, -3.0);
        assert!((camera.eye - eye).length() < 1e-4);
    }

    #[test]
    fn a_turned_light_follows_the_cursor_in_the_picture() {
        // In view space: a light in front, dragged right and down, moves right and down.
        let turned = turn_light(Vec3::Z, Mat4::IDENTITY, 50.0, 30.0);
        assert!(turned.x > 0.3 && turned.y < -0.2, "{turned}");
        assert!((turned.length() - 1.0).abs() < 1e-5);
        // Dragged back, it returns.
        let back = turn_light(turned, Mat4::IDENTITY, 0.0, -30.0);
        let back = turn_light(back, Mat4::IDENTITY, -50.0, 0.0);
        assert!(back.distance(Vec3::Z) < 1e-4, "{back}");
        // In world space, seen by a camera: right in the picture is the camera's right.
        let (camera, _) = setup();
        let view = camera.view();
        let towards_eye = (camera.eye - camera.target).normalize();
        let turned = turn_light(towards_eye, view, 40.0, 0.0);
        let right = view.inverse().transform_vector3(Vec3::X);
        assert!(turned.dot(right) > 0.3, "{turned} against the camera's right {right}");
    }

    #[test]
    fn pan_moves_eye_and_target_together() {
        let (mut camera, bounds) = setup();
        let before = camera.eye - camera.target;
        pan(&mut camera, &bounds, 30.0, 10.0, 600.0);
        assert!((camera.eye - camera.target - before).length() < 1e-5);
        assert_ne!(camera.target, setup().0.target);
    }
}
