//! The soak: many frames (10,000 by default, `GONGBI_SOAK_FRAMES` to change) with scene
//! changes (a glTF scene among them), meshes added and removed, styles (a light rig among them), views and resizes, under
//! validation. Not in the default run (it takes minutes on lavapipe):
//!
//! ```text
//! cargo test --release --test soak -- --ignored --nocapture
//! ```
//!
//! The schedule repeats every [`PERIOD`] frames, so at each period's end the renderer is in
//! the same state: its live GPU allocations must then be as many, of the same bytes (within the
//! 1 % that alignment padding varies with placement), and the process's resident memory must not grow by more than [`RSS_SLACK_MIB`] from the
//! second checkpoint to the last. Zero validation messages, as everywhere.

mod common;

use ash::vk;
use glam::{Quat, Vec3};
use gongbi::scene::Scene;
use gongbi::{shapes, Style, View};

/// Frames after which the schedule (scenes, sizes, styles, views) is back where it started.
const PERIOD: u64 = 500;

/// How much resident memory may grow between the second and the last checkpoint. The
/// allocator of the C library and the driver keep freed memory around in pools, so a few MiB
/// come and go; a leak of one object per frame would be tens of MiB over 10,000 frames.
const RSS_SLACK_MIB: f64 = 8.0;

fn scene(segments: u32) -> Scene {
    common::sphere_and_cube(1.0, segments)
}

/// The sphere and cube through the glTF loader: a `.glb` whose two nodes draw the same
/// meshes, the second mirrored, turned and smaller.
#[cfg(feature = "gltf")]
fn gltf_scene() -> Scene {
    let mut w = common::gltf::Writer::new();
    let meshes = w.add_scene(&scene(24));
    let nodes: Vec<usize> =
        meshes.iter().map(|&m| w.push("nodes", serde_json::json!({ "mesh": m }))).collect();
    let plain = w.push("nodes", serde_json::json!({ "children": nodes }));
    let nodes: Vec<usize> =
        meshes.iter().map(|&m| w.push("nodes", serde_json::json!({ "mesh": m }))).collect();
    let mirrored = w.push("nodes", serde_json::json!({ "children": nodes,
        "translation": [0.4, 0.3, -0.5], "scale": [-0.5, 0.5, 0.5], "rotation": [0.0, 0.38268343, 0.0, 0.9238795] }));
    w.scene(&[plain, mirrored]);
    gongbi::gltf::load_gltf_from_memory("soak.glb", &w.glb(), |_| None, &Default::default())
        .unwrap()
        .0
}

#[test]
#[ignore = "minutes long; run with --ignored (see the file's docs)"]
fn ten_thousand_frames_with_changes_stay_flat() {
    let frames: u64 = std::env::var("GONGBI_SOAK_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
        .max(3 * PERIOD);
    let ctx = common::context();
    let log = ctx.validation();
    #[cfg(feature = "gltf")]
    let scenes = [scene(24), scene(48), gltf_scene()];
    #[cfg(not(feature = "gltf"))]
    let scenes = [scene(24), scene(48)];
    let sizes = [(160, 120), (128, 128), (200, 96)];
    let mut object_lines = Style::gongbi();
    object_lines.lines.method = gongbi::style::LineMethod::Object;
    // A rig with a point light: the shading pass's other variant.
    let rig = gongbi::style::StyleLights {
        point: vec![gongbi::style::StylePointLight::default()],
        ..Default::default()
    };
    let lit = Style { lights: Some(rig), ..Style::paper() };
    let styles = [Style::gongbi(), Style::paper(), object_lines, lit];
    let views = [View::Final, View::Lines, View::Steps, View::Final];
    let extra = shapes::mesh("extra", &shapes::uv_sphere(Vec3::Y * 0.6, 0.2, 12, 6), 1).unwrap();
    let mut renderer = common::renderer(&ctx, &scenes[0], 160, 120, Style::gongbi());
    let mut added = None;
    let mut checkpoints = Vec::new();
    let started = std::time::Instant::now();
    for frame in 0..frames {
        let phase = frame % PERIOD;
        // At the start of each period: the first scene, size, style and view.
        if phase % 100 == 0 {
            let i = (phase / 100) as usize;
            renderer.set_scene(&scenes[i % scenes.len()]).unwrap();
            added = None;
            let (w, h) = sizes[i % sizes.len()];
            renderer.resize(vk::Extent2D { width: w, height: h }).unwrap();
            renderer.set_style(styles[i % styles.len()].clone()).unwrap();
        }
        if phase % 25 == 10 {
            renderer.set_view(views[(phase / 25) as usize % views.len()]).unwrap();
        }
        if phase % 20 == 5 {
            match added.take() {
                None => added = Some(renderer.add_mesh(&extra).unwrap()),
                Some(id) => renderer.remove_mesh(id).unwrap(),
            }
        }
        let turn = Quat::from_rotation_y(frame as f32 * 0.05);
        let mut camera = common::front_camera(3.0, 40.0);
        camera.eye = turn * Vec3::new(0.0, 0.8, 3.0);
        renderer.render(&camera).unwrap();
        if frame % 10 == 0 {
            renderer.timings().unwrap();
        }
        if phase == PERIOD - 1 {
            let memory = ctx.memory_in_use();
            let rss = common::resident_mib();
            println!(
                "frame {:>6}: {:>3} GPU allocations, {:>8.2} MiB in {} blocks; resident {rss:.1} MiB; \
                 {:.1} ms a frame",
                frame + 1,
                memory.allocations,
                memory.allocated_bytes as f64 / (1 << 20) as f64,
                memory.blocks,
                started.elapsed().as_secs_f64() * 1e3 / (frame + 1) as f64,
            );
            checkpoints.push((memory, rss));
        }
    }
    drop(renderer);
    drop(ctx);
    common::assert_silent(&log);
    let (first_memory, first_rss) = checkpoints[1];
    for (i, (memory, _)) in checkpoints.iter().enumerate().skip(1) {
        // The same allocations, each padded by where it landed: the count is exact, the bytes
        // within 1 %.
        assert_eq!(memory.allocations, first_memory.allocations, "checkpoint {i}: {memory:?}");
        let bytes = memory.allocated_bytes as f64 / first_memory.allocated_bytes as f64;
        assert!((bytes - 1.0).abs() < 0.01, "checkpoint {i}: {memory:?} vs {first_memory:?}");
    }
    let last_rss = checkpoints.last().map_or(0.0, |c| c.1);
    assert!(
        last_rss - first_rss <= RSS_SLACK_MIB,
        "resident memory grew {first_rss:.1} → {last_rss:.1} MiB"
    );
}
