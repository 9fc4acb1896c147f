//! Creation, change and teardown: nothing leaks, nothing is reported.

mod common;

use ash::vk;
use glam::Vec3;
use gongbi::scene::{Lights, Material};
use gongbi::{shapes, Camera, Style, View};

#[test]
fn resize_restyle_rescene_and_teardown_leave_nothing_behind() {
    let ctx = common::context();
    let log = ctx.validation();
    let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let scene = common::one_mesh_scene(
        shapes::mesh("cube", &cube, 0).unwrap(),
        Material::default(),
        Lights::default(),
    );
    let camera = common::front_camera(3.0, 40.0);
    {
        let mut renderer = common::renderer(&ctx, &scene, 64, 48, Style::gongbi());
        let first = renderer.render(&camera).unwrap();
        assert_eq!(first.dimensions(), (64, 48));
        // Steady state: the same frame again gives the same pixels.
        assert_eq!(renderer.render(&camera).unwrap(), first);
        renderer.resize(vk::Extent2D { width: 40, height: 30 }).unwrap();
        assert_eq!(renderer.render(&camera).unwrap().dimensions(), (40, 30));
        renderer.set_style(Style::paper()).unwrap();
        renderer.set_view(View::Steps).unwrap();
        renderer.render(&camera).unwrap();
        let sphere = shapes::uv_sphere(Vec3::ZERO, 0.7, 16, 8);
        let other = common::one_mesh_scene(
            shapes::mesh("s", &sphere, 0).unwrap(),
            Material::default(),
            Lights::default(),
        );
        renderer.set_scene(&other).unwrap();
        renderer.render(&camera).unwrap();
        let timings = renderer.timings().unwrap().expect("lavapipe has timestamps");
        assert!(timings.frame_ms > 0.0 && timings.frame_ms >= timings.gbuffer_ms);
    }
    drop(ctx);
    // After the context is gone the layer has reported any object left alive, and the
    // allocator any allocation left live.
    common::assert_silent(&log);
}

#[test]
fn a_renderer_without_a_scene_paints_the_ground() {
    let ctx = common::context();
    let desc = |style: Style| gongbi::RendererDesc {
        extent: vk::Extent2D { width: 96, height: 96 },
        target_format: vk::Format::R8G8B8A8_SRGB,
        style,
        ..Default::default()
    };
    let camera = common::front_camera(2.0, 30.0);
    let paper = Style::gongbi().paper_color.map(|c| (c * 255.0).round() as i32);

    // A plain ground is the paper colour everywhere.
    let mut plain = Style::gongbi();
    plain.silk.enabled = false;
    let image = gongbi::Renderer::new(ctx.clone(), &desc(plain)).unwrap().render(&camera).unwrap();
    assert!(image.pixels().all(|p| (0..3).all(|c| (p[c] as i32 - paper[c]).abs() <= 1)));

    // The silk: about the paper colour on average, never far from it, with the weave in it:
    // neighbouring threads (96 px / 240 threads · 96 / 1080 ... a thread every ~4.5 px at
    // 1080 p scales to the output height) differ, and rows repeat with the weave's period.
    let mut silk = Style::gongbi();
    silk.silk.threads = 24.0; // 4 px a thread at 96 px
    let image = gongbi::Renderer::new(ctx.clone(), &desc(silk)).unwrap().render(&camera).unwrap();
    let luma: Vec<f64> =
        image.pixels().map(|p| (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0).collect();
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    let paper_luma = paper.iter().sum::<i32>() as f64 / 3.0;
    assert!((mean - paper_luma).abs() < 12.0, "silk mean {mean} vs paper {paper_luma}");
    assert!(luma.iter().all(|l| (l - paper_luma).abs() < 40.0), "silk strays far from its colour");
    let spread = luma.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luma.len() as f64;
    assert!(spread.sqrt() > 1.0, "no weave visible: spread {}", spread.sqrt());
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_same_scene_frame_after_frame_keeps_its_memory() {
    // A host (or the demo) draws one scene for hours. The line passes' cull kernels, which read
    // the frame's uniforms in branches, made lavapipe (Mesa 22.3: uniform inlining without a
    // variant cache) compile and keep a new shader at every dispatch: 0.5-0.9 MB a frame, 18 GB
    // in half an hour of the demo. Both culls run here: object-space lines and interior lines.
    let ctx = common::context();
    let log = ctx.validation();
    // Spheres in three materials, as `gongbi bench --triangles` draws.
    let scene = shapes::benchmark_scene(3000).unwrap();
    let camera = Camera::framing_scene(&scene, 64.0 / 48.0).unwrap();
    let mut style = Style::gongbi();
    style.lines.method = gongbi::style::LineMethod::Object;
    {
        let mut renderer = common::renderer(&ctx, &scene, 64, 48, style);
        // The camera turns a little every frame, as an orbiting view does (the frame's uniforms
        // change with it).
        let turned = |i: u32| {
            let turn = glam::Quat::from_rotation_y(i as f32 * 0.002);
            Camera { eye: camera.target + turn * (camera.eye - camera.target), ..camera }
        };
        for i in 0..30 {
            renderer.render(&turned(i)).unwrap();
        }
        let before = common::resident_mib();
        for i in 30..330 {
            renderer.render(&turned(i)).unwrap();
            renderer.timings().unwrap();
        }
        let grown = common::resident_mib() - before;
        // The allocators keep a few MiB of freed memory around; a shader a frame is tens.
        assert!(grown < 8.0, "300 frames of one scene grew the process by {grown:.1} MiB");
    }
    drop(ctx);
    common::assert_silent(&log);
}
