//! A scene's preparation reports its stages and can be cancelled (issue 31, part 2):
//! `Renderer::set_scene_with` with a `Preparation`.

mod common;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use gongbi::scene::{Lights, Material};
use gongbi::style::LineMethod;
use gongbi::{Error, Preparation, Stage, Style};

const W: u32 = 96;
const H: u32 = 96;

/// One bumpy sphere (one mesh: its smoothing reports from one thread, in order).
fn bumpy_scene() -> gongbi::Scene {
    let bumps = common::scan_bumps();
    let mesh = common::displaced_sphere("bumpy sphere", 96, 48, |d| {
        1.0 + 0.5 * common::scan_noise(&bumps, d)
    });
    common::one_mesh_scene(mesh, Material::default(), Lights::default())
}

/// The `gongbi` preset (it smooths and draws interior lines) with object-space outlines: a
/// preparation with every stage.
fn every_stage() -> Style {
    let mut style = Style::gongbi();
    style.lines.method = LineMethod::Object;
    style
}

#[test]
fn a_preparation_reports_every_stage_from_0_to_1_in_order() {
    let ctx = common::context();
    let scene = bumpy_scene();
    let mut renderer =
        common::renderer(&ctx, &common::sphere_and_cube(1.0, 16), W, H, every_stage());
    let seen = Mutex::new(Vec::new());
    let record = |stage: Stage, share: f32| seen.lock().unwrap().push((stage, share));
    renderer.set_scene_with(&scene, &Preparation::new().progress(&record)).unwrap();
    let seen = seen.into_inner().unwrap();
    for stage in Stage::ALL {
        let shares: Vec<f32> = seen.iter().filter(|(s, _)| *s == stage).map(|(_, v)| *v).collect();
        assert!(shares.len() >= 2, "{stage:?}: {shares:?} (all: {seen:?})");
        assert_eq!((shares[0], shares[shares.len() - 1]), (0.0, 1.0), "{stage:?}: {shares:?}");
        assert!(shares.windows(2).all(|w| w[0] <= w[1]), "{stage:?} went back: {shares:?}");
    }
    // The smoothing's three implicit steps each report.
    let smoothing = seen.iter().filter(|(s, _)| *s == Stage::Smoothing).count();
    assert!(smoothing >= 2 + 3, "smoothing reported {smoothing} times");
    // The line records and the curvature follow the upload.
    let last_upload = seen.iter().rposition(|(s, _)| *s == Stage::Upload).unwrap();
    let first_lines = seen.iter().position(|(s, _)| *s == Stage::Lines).unwrap();
    let first_curvature = seen.iter().position(|(s, _)| *s == Stage::Curvature).unwrap();
    assert!(last_upload < first_lines && first_lines < first_curvature, "{seen:?}");
    renderer.render(&common::front_camera(4.0, 40.0)).unwrap();
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_cancelled_preparation_keeps_the_scene_before_it_and_the_renderer_usable() {
    let ctx = common::context();
    let camera = common::front_camera(4.0, 40.0);
    let before = common::sphere_and_cube(1.0, 16);
    let mut renderer = common::renderer(&ctx, &before, W, H, Style::gongbi());
    let first = renderer.render(&camera).unwrap();
    let bumpy = bumpy_scene();

    // Cancelled in the middle of the smoothing: after its first implicit step.
    let cancel = AtomicBool::new(false);
    let stages = Mutex::new(Vec::new());
    let watch = |stage: Stage, share: f32| {
        stages.lock().unwrap().push((stage, share));
        if stage == Stage::Smoothing && share > 0.0 {
            cancel.store(true, Ordering::Relaxed);
        }
    };
    let prep = Preparation::new().progress(&watch).cancel_on(&cancel);
    let result = renderer.set_scene_with(&bumpy, &prep);
    assert!(matches!(result, Err(Error::Cancelled)), "{result:?}");
    let stages = stages.into_inner().unwrap();
    let smoothed = stages.iter().filter(|(s, v)| *s == Stage::Smoothing && *v > 0.0).count();
    assert_eq!(smoothed, 1, "the smoothing went on after the cancel: {stages:?}");
    assert!(
        !stages.iter().any(|(s, _)| matches!(s, Stage::Lines | Stage::Curvature)),
        "stages after the cancel: {stages:?}"
    );
    // The scene before is drawn as before, and a new preparation succeeds.
    assert_eq!(renderer.render(&camera).unwrap(), first, "the cancel changed the scene drawn");
    renderer.set_scene_with(&bumpy, &Preparation::new()).unwrap();
    assert_ne!(renderer.render(&camera).unwrap(), first, "the new scene is not drawn");

    // A flag already set stops before anything is made.
    let set = AtomicBool::new(true);
    let result = renderer
        .set_scene(&before)
        .and_then(|()| renderer.set_scene_with(&bumpy, &Preparation::new().cancel_on(&set)));
    assert!(matches!(result, Err(Error::Cancelled)), "{result:?}");
    assert_eq!(renderer.render(&camera).unwrap(), first);
    common::assert_silent(&ctx.validation());
}
