//! Fault paths, through the test-only hooks (feature `test-hooks`): a lost device and a full
//! heap surface as errors from the public API, leave nothing behind and lose no work; and a
//! steady frame creates no Vulkan object and allocates no memory.

mod common;

use ash::vk;
use glam::Vec3;
use gongbi::hooks::Fault;
use gongbi::scene::{Lights, Material, Scene};
use gongbi::{shapes, Error, Renderer, RendererDesc, Style, View};

fn cube_scene() -> Scene {
    let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    common::one_mesh_scene(
        shapes::mesh("cube", &cube, 0).unwrap(),
        Material::default(),
        Lights::default(),
    )
}

fn sphere_scene() -> Scene {
    let sphere = shapes::uv_sphere(Vec3::ZERO, 0.7, 24, 12);
    common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        Material::default(),
        Lights::default(),
    )
}

fn desc(width: u32, height: u32) -> RendererDesc {
    RendererDesc {
        extent: vk::Extent2D { width, height },
        target_format: vk::Format::R8G8B8A8_SRGB,
        style: Style::gongbi(),
        ..RendererDesc::default()
    }
}

fn is_out_of_memory(result: &gongbi::Result<impl Sized>) -> bool {
    matches!(result, Err(Error::OutOfMemory { .. }))
}

#[test]
fn a_lost_device_is_an_error_from_every_call_that_needs_it() {
    let ctx = common::context();
    let log = ctx.validation();
    let camera = common::front_camera(3.0, 40.0);
    {
        let mut renderer = common::renderer(&ctx, &cube_scene(), 48, 32, Style::gongbi());
        renderer.render(&camera).unwrap();
        ctx.inject_fault(Fault::DeviceLost);
        assert!(matches!(renderer.render(&camera), Err(Error::DeviceLost)));
        // A second frame fails the same way (the device stays lost), and so does everything
        // that uploads, reads back, waits or asks for timings.
        assert!(matches!(renderer.render(&camera), Err(Error::DeviceLost)));
        assert!(matches!(renderer.set_scene(&sphere_scene()), Err(Error::DeviceLost)));
        assert!(matches!(renderer.read_gbuffer(), Err(Error::DeviceLost)));
        assert!(matches!(renderer.timings(), Err(Error::DeviceLost)));
        assert!(matches!(
            renderer.resize(vk::Extent2D { width: 20, height: 20 }),
            Err(Error::DeviceLost)
        ));
        assert!(matches!(Renderer::new(ctx.clone(), &desc(16, 16)), Err(Error::DeviceLost)));
        assert_eq!(renderer.extent(), vk::Extent2D { width: 48, height: 32 });
        // Dropping the renderer and the context on a lost device neither hangs nor panics.
    }
    drop(ctx);
    common::assert_silent(&log);
}

/// Creating a renderer with the k-th allocation failing, for every k until none fails: each
/// attempt is `OutOfMemory` and frees what it made.
#[test]
fn out_of_memory_while_creating_a_renderer_leaks_nothing() {
    let ctx = common::context();
    let log = ctx.validation();
    let mut failures = 0;
    for after in 0.. {
        let before = ctx.object_counts().allocations;
        ctx.inject_fault(Fault::OutOfMemory { after });
        let result = Renderer::new(ctx.clone(), &desc(32, 24));
        match result {
            Ok(mut renderer) => {
                // The fault is still armed when the creation needed fewer allocations:
                // disarm it by letting it fire on a scene upload, which must fail cleanly.
                let made = ctx.object_counts().allocations - before;
                assert_eq!(made, after, "the renderer needs {made} allocations, not {after}");
                assert!(is_out_of_memory(&renderer.set_scene(&cube_scene())));
                renderer.set_scene(&cube_scene()).unwrap();
                renderer.render(&common::front_camera(3.0, 40.0)).unwrap();
                break;
            }
            Err(Error::OutOfMemory { .. }) => failures += 1,
            Err(e) => panic!("allocation {after} failing gave {e}, not OutOfMemory"),
        }
    }
    assert!(failures >= 8, "only {failures} allocations in a renderer?");
    drop(ctx);
    // Every failed attempt destroyed its objects (the layer reports any left at device
    // destruction) and freed its memory (the allocator reports live allocations).
    common::assert_silent(&log);
}

/// Out of memory in a resize or a scene upload: the error comes back and the renderer goes on
/// drawing what it drew, at the size it had.
#[test]
fn out_of_memory_in_resize_or_upload_keeps_the_last_good_state() {
    let ctx = common::context();
    let log = ctx.validation();
    let camera = common::front_camera(3.0, 40.0);
    {
        let mut renderer = common::renderer(&ctx, &cube_scene(), 48, 32, Style::gongbi());
        let good = renderer.render(&camera).unwrap();
        for after in 0..16 {
            ctx.inject_fault(Fault::OutOfMemory { after });
            match renderer.resize(vk::Extent2D { width: 40, height: 40 }) {
                Err(Error::OutOfMemory { .. }) => {
                    assert_eq!(renderer.extent(), vk::Extent2D { width: 48, height: 32 });
                    assert_eq!(renderer.render(&camera).unwrap(), good, "allocation {after}");
                }
                Err(e) => panic!("allocation {after} failing gave {e}"),
                Ok(()) => {
                    // Disarm what is left of the fault on an upload, then undo the resize.
                    let _ = renderer.set_scene(&cube_scene());
                    renderer.resize(vk::Extent2D { width: 48, height: 32 }).unwrap();
                    break;
                }
            }
        }
        for after in 0..4 {
            ctx.inject_fault(Fault::OutOfMemory { after });
            match renderer.set_scene(&sphere_scene()) {
                Err(Error::OutOfMemory { .. }) => {
                    assert_eq!(renderer.render(&camera).unwrap(), good, "allocation {after}")
                }
                Err(e) => panic!("allocation {after} failing gave {e}"),
                Ok(()) => {
                    ctx.inject_fault(Fault::OutOfMemory { after: u64::MAX });
                    break;
                }
            }
        }
        ctx.inject_fault(Fault::OutOfMemory { after: 0 });
        assert!(is_out_of_memory(&renderer.set_style(Style {
            silk: gongbi::style::Silk {
                image: Some("tests/golden/default-paper.png".into()),
                ..Style::gongbi().silk
            },
            ..Style::gongbi()
        })));
        assert_eq!(renderer.style(), &Style::gongbi());
    }
    drop(ctx);
    common::assert_silent(&log);
}

/// Out of memory while switching to object-space lines or adding a mesh with them: the error
/// comes back, and the renderer goes on drawing what it drew.
#[test]
fn out_of_memory_in_object_lines_keeps_the_last_good_state() {
    let ctx = common::context();
    let log = ctx.validation();
    let camera = common::front_camera(3.0, 40.0);
    let object = Style {
        lines: gongbi::style::Lines {
            method: gongbi::style::LineMethod::Object,
            ..Style::gongbi().lines
        },
        ..Style::gongbi()
    };
    {
        let mut renderer = common::renderer(&ctx, &cube_scene(), 48, 32, Style::gongbi());
        let good = renderer.render(&camera).unwrap();
        let mut failures = 0;
        for after in 0..8 {
            ctx.inject_fault(Fault::OutOfMemory { after });
            match renderer.set_style(object.clone()) {
                Err(Error::OutOfMemory { .. }) => {
                    failures += 1;
                    assert_eq!(renderer.style(), &Style::gongbi());
                    assert_eq!(renderer.render(&camera).unwrap(), good, "allocation {after}");
                }
                Err(e) => panic!("allocation {after} failing gave {e}"),
                Ok(()) => {
                    ctx.inject_fault(Fault::OutOfMemory { after: u64::MAX });
                    break;
                }
            }
        }
        assert!(failures > 0, "the records' upload allocates");
        let good = renderer.render(&camera).unwrap();
        let ids = renderer.mesh_ids();
        let extra = gongbi::shapes::cuboid(Vec3::new(0.6, -0.2, -0.2), Vec3::new(1.0, 0.2, 0.2));
        let extra = gongbi::shapes::mesh("extra", &extra, 0).unwrap();
        failures = 0;
        for after in 0..16 {
            ctx.inject_fault(Fault::OutOfMemory { after });
            match renderer.add_mesh(&extra) {
                Err(Error::OutOfMemory { .. }) => {
                    failures += 1;
                    assert_eq!(renderer.mesh_ids(), ids, "allocation {after}");
                    assert_eq!(renderer.render(&camera).unwrap(), good, "allocation {after}");
                }
                Err(e) => panic!("allocation {after} failing gave {e}"),
                Ok(_) => {
                    ctx.inject_fault(Fault::OutOfMemory { after: u64::MAX });
                    break;
                }
            }
        }
        // The mesh's two uploads and the records' (each a staging buffer and a buffer).
        assert!(failures >= 5, "{failures} failing allocations");
    }
    drop(ctx);
    common::assert_silent(&log);
}

/// With object-space lines too, a steady frame creates nothing: the edge records are made
/// when the scene or the method changes, not per frame.
#[test]
fn a_steady_object_lines_frame_creates_nothing() {
    let ctx = common::context();
    let log = ctx.validation();
    {
        let mut style = Style::gongbi();
        style.lines.method = gongbi::style::LineMethod::Object;
        let mut renderer = common::renderer(&ctx, &sphere_scene(), 64, 48, style);
        let mut camera = common::front_camera(3.0, 40.0);
        for view in [View::Lines, View::Final] {
            renderer.set_view(view).unwrap();
            renderer.render(&camera).unwrap();
        }
        renderer.timings().unwrap();
        let before = ctx.object_counts();
        for frame in 0..12 {
            camera.eye = glam::Quat::from_rotation_y(frame as f32 * 0.4) * Vec3::new(0.0, 1.0, 3.0);
            renderer.set_view(if frame % 4 == 3 { View::Lines } else { View::Final }).unwrap();
            renderer.render(&camera).unwrap();
            renderer.timings().unwrap();
        }
        assert_eq!(ctx.object_counts(), before, "12 steady frames created objects or memory");
    }
    drop(ctx);
    common::assert_silent(&log);
}

/// After the first frames, a frame creates no Vulkan object and allocates no memory: not in
/// `render`, not when the camera moves, and not in a view and style already used together.
#[test]
fn a_steady_frame_creates_nothing() {
    let ctx = common::context();
    let log = ctx.validation();
    {
        let mut renderer = common::renderer(&ctx, &cube_scene(), 64, 48, Style::gongbi());
        let mut camera = common::front_camera(3.0, 40.0);
        // Warm-up: every view and style the loop below uses, once (the composite has a
        // pipeline per view and style layers, built when first set).
        for style in [Style::paper(), Style::gongbi()] {
            renderer.set_style(style).unwrap();
            for view in [View::Lines, View::Final] {
                renderer.set_view(view).unwrap();
                renderer.render(&camera).unwrap();
            }
        }
        renderer.timings().unwrap();
        let before = ctx.object_counts();
        assert!(before.objects > 20 && before.memory_blocks > 0 && before.allocations > 10);
        for frame in 0..24 {
            camera.eye = glam::Quat::from_rotation_y(frame as f32 * 0.2) * Vec3::new(0.0, 1.0, 3.0);
            renderer.set_view(if frame % 6 == 5 { View::Lines } else { View::Final }).unwrap();
            if frame % 8 == 7 {
                renderer.set_style(Style::paper()).unwrap();
            } else if frame % 8 == 0 {
                renderer.set_style(Style::gongbi()).unwrap();
            }
            renderer.render(&camera).unwrap();
            renderer.timings().unwrap();
        }
        let after = ctx.object_counts();
        assert_eq!(after, before, "24 steady frames created objects or memory");
    }
    drop(ctx);
    common::assert_silent(&log);
}

/// The counts see creation: a resize makes images and views, and allocates.
#[test]
fn the_counts_see_a_resize() {
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &cube_scene(), 32, 32, Style::gongbi());
    renderer.render(&common::front_camera(3.0, 40.0)).unwrap();
    let before = ctx.object_counts();
    renderer.resize(vk::Extent2D { width: 40, height: 40 }).unwrap();
    renderer.render(&common::front_camera(3.0, 40.0)).unwrap();
    let after = ctx.object_counts();
    assert!(after.objects >= before.objects + 12, "{before:?} → {after:?}");
    assert!(after.allocations >= before.allocations + 6, "{before:?} → {after:?}");
}
