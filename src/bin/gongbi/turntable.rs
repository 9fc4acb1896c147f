//! `gongbi render --turntable N`: N frames around the model, as numbered PNGs.

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use gongbi::{Camera, Renderer};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where the `n` frames go for `-o output`: `out.png` gives `out-000.png`, `out-001.png`, …
/// beside it; a folder (an existing one, or a path ending in `/`, created if missing) gives
/// `frame-000.png`, … inside. The numbers have at least 3 digits, more when `n` needs them.
pub fn frame_paths(output: &Path, n: usize) -> Result<Vec<PathBuf>, String> {
    let digits = (n.saturating_sub(1)).to_string().len().max(3);
    let is_folder = output.is_dir() || output.as_os_str().to_string_lossy().ends_with('/');
    if is_folder {
        std::fs::create_dir_all(output)
            .map_err(|e| format!("{}: cannot create the folder: {e}", output.display()))?;
        return Ok((0..n).map(|i| output.join(format!("frame-{i:0digits$}.png"))).collect());
    }
    let stem = output.file_stem().map_or("frame".into(), |s| s.to_string_lossy().into_owned());
    let extension = output.extension().map_or("png".into(), |e| e.to_string_lossy().into_owned());
    Ok((0..n).map(|i| output.with_file_name(format!("{stem}-{i:0digits$}.{extension}"))).collect())
}

/// The camera of frame `i` of `n`: `camera` turned by `i / n` of a full turn about its up
/// axis through `pivot`, keeping the distance and the elevation.
pub fn orbit(camera: &Camera, pivot: Vec3, i: usize, n: usize) -> Camera {
    turn(camera, pivot, std::f32::consts::TAU * i as f32 / n.max(1) as f32)
}

/// `camera` turned by `radians` about its up axis through `pivot`: eye and target turn
/// together, so a model framed off centre about `pivot` (its centre) stays where the framing
/// put it in the picture.
pub fn turn(camera: &Camera, pivot: Vec3, radians: f32) -> Camera {
    let rotation = Quat::from_axis_angle(camera.up.normalize_or(Vec3::Y), radians);
    Camera {
        eye: pivot + rotation * (camera.eye - pivot),
        target: pivot + rotation * (camera.target - pivot),
        ..*camera
    }
}

/// A turntable's frames: the image paths, the part rendered, and with `--svg` the SVG paths
/// and the scene whose lines they hold.
pub type Frames<'a> =
    (&'a [PathBuf], std::ops::RangeInclusive<usize>, Option<(&'a [PathBuf], &'a gongbi::Scene)>);

/// Renders the frames `part` of the turn whose frames are `paths` (frame i to `paths[i]`, and
/// its lines to `svg`'s i-th path) in `format`, the camera orbiting about `pivot`, with a progress bar on a terminal. A frame's
/// camera depends only on its number and the count, so a part's files are the whole run's.
pub fn render(
    renderer: &mut Renderer,
    (camera, pivot): (&Camera, Vec3),
    (paths, part, svg): Frames,
    format: crate::output::Format,
) -> Result<(), String> {
    let target = match std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        true => ProgressDrawTarget::stderr(),
        false => ProgressDrawTarget::hidden(),
    };
    let progress = ProgressBar::with_draw_target(Some(part.clone().count() as u64), target);
    if let Ok(style) =
        ProgressStyle::with_template("gongbi: turntable [{bar:30}] {pos}/{len} frames, eta {eta}")
    {
        progress.set_style(style.progress_chars("=> "));
    }
    for (i, path) in paths.iter().enumerate().filter(|(i, _)| part.contains(i)) {
        // Ctrl-C: the frames written so far stay, each whole; no more.
        crate::progress::check()?;
        let frame = orbit(camera, pivot, i, paths.len());
        let image = renderer.render(&frame).map_err(|e| e.to_string())?;
        crate::output::write_image(path, &image, format)?;
        if let Some((svgs, scene)) = svg {
            crate::write_svg(renderer, scene, &frame, &svgs[i])?;
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_numbered_beside_the_output_or_inside_a_folder() {
        let paths = frame_paths(Path::new("out/spin.png"), 3).unwrap();
        assert_eq!(
            paths,
            ["out/spin-000.png", "out/spin-001.png", "out/spin-002.png"].map(PathBuf::from)
        );
        assert_eq!(frame_paths(Path::new("a"), 1001).unwrap()[1000], PathBuf::from("a-1000.png"));
        let dir = std::env::temp_dir().join(format!("gongbi-turntable-{}/", std::process::id()));
        let paths = frame_paths(&dir, 2).unwrap();
        assert!(dir.is_dir());
        assert_eq!(paths[1], dir.join("frame-001.png"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn the_orbit_keeps_distance_and_elevation_and_closes() {
        let camera = Camera {
            eye: Vec3::new(1.0, 2.0, 3.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_y_deg: 40.0,
            near: 0.1,
            far: 10.0,
            projection: Default::default(),
        };
        for i in 0..8 {
            let frame = orbit(&camera, camera.target, i, 8);
            assert_eq!(frame.target, camera.target);
            assert!((frame.eye.y - camera.eye.y).abs() < 1e-5);
            assert!(
                (frame.eye.distance(frame.target) - camera.eye.distance(camera.target)).abs()
                    < 1e-5
            );
        }
        assert!(orbit(&camera, camera.target, 4, 8)
            .eye
            .abs_diff_eq(Vec3::new(-1.0, 2.0, -3.0), 1e-5));
        assert!(orbit(&camera, camera.target, 8, 8).eye.abs_diff_eq(camera.eye, 1e-5));
        // About another pivot the target turns too, and the pivot's view is kept.
        let pivot = Vec3::new(0.5, 1.0, 0.0);
        let half = orbit(&camera, pivot, 4, 8);
        assert!(half.target.abs_diff_eq(Vec3::new(1.0, 1.0, 0.0), 1e-5), "{}", half.target);
        assert!((half.eye.distance(pivot) - camera.eye.distance(pivot)).abs() < 1e-5);
    }
}
