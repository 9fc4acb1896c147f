//! gongbi as a backend (SPEC §6, issue 6): the host of `examples/embed.rs`, with its own
//! instance, device, validation messenger, `R8G8B8A8_UNORM` targets and frame loop, on lavapipe.
//!
//! The metric for "the same pixels": the largest difference of any channel of any pixel, in
//! 8-bit steps. The tolerance is 1 step (1/255): both paths run the same passes on the same
//! device with the same scene and camera; the owned path's `R8G8B8A8_SRGB` target has the
//! hardware encode the composite's linear colour to sRGB, while the host's `R8G8B8A8_UNORM`
//! target has the composite encode it in the shader, and the two roundings may differ by one
//! step.
//!
//! The host-depth frames (`run_with_depth`: the host's box through the scene into its own
//! colour and depth, gongbi tested against them, the host's plate after) are checked on their
//! own terms: every pixel of the box with none of the model's nearer pixels within 2 px is the
//! box as the host drew it, byte for byte; the plate never covers a pixel whose depth gongbi
//! wrote; reversed depth and the other formats differ from the standard frame on at most
//! 0.5 % of the pixels (rounding at the cut).
//!
//! Validation: the host's own messenger (the Khronos layer with synchronization validation)
//! counts warnings and errors from instance creation to instance destruction; gongbi is torn
//! down first, so the layer's report of objects left alive at the host's `vkDestroyDevice`
//! would name anything gongbi leaked.

mod common;

#[path = "../examples/embed.rs"]
mod embed;

use ash::vk;
use gongbi::scene::Material;
use gongbi::{Error, Renderer, RendererDesc, Style};

/// The largest per-channel difference allowed, in 8-bit steps.
const TOLERANCE: u8 = 1;

const EXTENT: vk::Extent2D = vk::Extent2D { width: 160, height: 100 };

fn max_difference(a: &image::RgbaImage, b: &image::RgbaImage) -> u8 {
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}

fn save_for_inspection(name: &str, images: &[(&str, &image::RgbaImage)]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gongbi-embed-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (file, image) in images {
        image.save(dir.join(file)).unwrap();
    }
    dir
}

fn assert_host_silent(messages: &embed::Messages) {
    let all = messages.all();
    assert!(all.is_empty(), "{} host validation messages:\n{}", all.len(), all.join("\n"));
}

/// An owned-mode renderer of the example's scene, for comparison.
fn owned_render(ctx: &std::sync::Arc<gongbi::Context>, style: &Style) -> image::RgbaImage {
    let (scene, camera) = embed::scene_and_camera(EXTENT).unwrap();
    let mut renderer = common::renderer(ctx, &scene, EXTENT.width, EXTENT.height, style.clone());
    renderer.render(&camera).unwrap()
}

#[test]
fn host_frames_equal_the_owned_render_and_validation_stays_silent() {
    host_frames_equal_the_owned_render(&Style::default());
}

#[test]
fn host_frames_with_object_lines_equal_the_owned_render() {
    // Frames in flight with the contour pass's per-frame cull and indirect draw, and its edge
    // records rebuilt by the loop's mesh changes.
    let mut style = Style::default();
    style.lines.method = gongbi::style::LineMethod::Object;
    host_frames_equal_the_owned_render(&style);
}

fn host_frames_equal_the_owned_render(style: &Style) {
    let host = embed::Host::new(true, None).expect("the host's Vulkan");
    let messages = host.messages.clone();
    let (embedded, timings) = embed::run(&host, EXTENT, 4, style).expect("the host's frames");
    // gongbi is gone; now the host tears down its device and instance, with its messenger
    // still listening.
    drop(host);
    assert_host_silent(&messages);
    let timings = timings.expect("lavapipe has timestamps, and the frame has finished");
    assert!(timings.frame_ms > 0.0 && timings.frame_ms >= timings.gbuffer_ms, "{timings:?}");

    let ctx = common::context();
    let owned = owned_render(&ctx, style);
    let difference = max_difference(&embedded, &owned);
    if difference > TOLERANCE {
        let dir =
            save_for_inspection("pixels", &[("embedded.png", &embedded), ("owned.png", &owned)]);
        panic!("embedded and owned frames differ by {difference} steps (see {})", dir.display());
    }
    eprintln!("embedded vs owned: largest channel difference {difference} (tolerance {TOLERANCE})");
    drop(ctx);
}

#[test]
fn from_raw_names_a_feature_the_host_did_not_enable() {
    for feature in ["maintenance4", "hostQueryReset"] {
        let host = embed::Host::new(true, Some(feature)).expect("the host's Vulkan");
        let messages = host.messages.clone();
        match host.gongbi_context() {
            Err(Error::Unsupported { what }) => {
                assert!(what.contains(feature), "{what}");
                assert!(what.contains("enable_required_features"), "{what}");
            }
            Err(e) => panic!("expected Error::Unsupported naming {feature}, got {e}"),
            Ok(_) => panic!("a device without {feature} was accepted"),
        }
        drop(host);
        assert_host_silent(&messages);
    }
}

#[test]
fn timings_of_a_frame_are_its_own_or_none() {
    let host = embed::Host::new(true, None).expect("the host's Vulkan");
    let messages = host.messages.clone();
    {
        let ctx = std::sync::Arc::new(host.gongbi_context().unwrap());
        assert!(!ctx.owns_device());
        let (scene, camera) = embed::scene_and_camera(EXTENT).unwrap();
        let desc = RendererDesc {
            extent: EXTENT,
            target_format: embed::TARGET_FORMAT,
            frames_in_flight: embed::FRAMES_IN_FLIGHT as u32,
            ..RendererDesc::default()
        };
        let mut renderer = Renderer::new(ctx.clone(), &desc).unwrap();
        renderer.set_scene(&scene).unwrap();
        assert_eq!(renderer.timings().unwrap(), None, "no frame yet");
        let mut frames = embed::Frames::new(&host, EXTENT).unwrap();
        let ids: Vec<_> = (0..3).map(|_| frames.frame(&mut renderer, &camera).unwrap()).collect();
        assert_eq!(ids.iter().map(|f| f.number()).collect::<Vec<_>>(), [0, 1, 2]);
        frames.wait().unwrap();
        // Frame 0's slot went to frame 2: never frame 2's times under frame 0's name.
        assert_eq!(renderer.timings_of(ids[0]).unwrap(), None);
        let last = renderer.timings_of(ids[2]).unwrap().expect("frame 2 has finished");
        assert!(renderer.timings_of(ids[1]).unwrap().is_some());
        assert_eq!(renderer.try_timings().unwrap(), Some(last));
        assert_eq!(renderer.timings().unwrap(), Some(last));
        // gongbi's own log stays empty on a host's instance: the host's messenger hears all.
        assert_eq!(ctx.validation().count(), 0);
    }
    drop(host);
    assert_host_silent(&messages);
}

#[test]
fn meshes_and_materials_change_between_frames() {
    let ctx = common::context();
    let (scene, camera) = embed::scene_and_camera(EXTENT).unwrap();
    let mut renderer =
        common::renderer(&ctx, &scene, EXTENT.width, EXTENT.height, Style::default());
    let base = renderer.render(&camera).unwrap();
    let ids = renderer.mesh_ids();
    assert_eq!(ids.len(), scene.meshes.iter().filter(|m| !m.indices.is_empty()).count());
    let triangles = renderer.triangle_count();

    // Add a mesh: it shows; remove it: the frame is the base frame again, exactly.
    let extra = embed::extra_mesh(&scene).unwrap();
    let id = renderer.add_mesh(&extra).unwrap();
    assert_eq!(renderer.triangle_count(), triangles + extra.indices.len() / 3);
    let with_extra = renderer.render(&camera).unwrap();
    assert!(max_difference(&with_extra, &base) > 10, "the added mesh does not show");
    renderer.remove_mesh(id).unwrap();
    assert_eq!(max_difference(&renderer.render(&camera).unwrap(), &base), 0);
    assert!(matches!(renderer.remove_mesh(id), Err(Error::Invalid { .. })));

    // Several changes queued between two frames, then undone.
    let first = renderer.add_mesh(&extra).unwrap();
    let second = renderer.add_mesh(&extra).unwrap();
    renderer.remove_mesh(first).unwrap();
    renderer.render(&camera).unwrap();
    renderer.remove_mesh(second).unwrap();
    assert_eq!(max_difference(&renderer.render(&camera).unwrap(), &base), 0);

    // A mesh of the scene itself.
    renderer.remove_mesh(ids[0]).unwrap();
    assert!(max_difference(&renderer.render(&camera).unwrap(), &base) > 10);
    assert!(renderer.set_mesh_material(ids[0], 0).is_err(), "removed meshes have no material");

    // A material's colour, without an upload; its textures cannot change this way. (The
    // material of the last mesh: the first one is gone.)
    let index = scene.meshes.iter().rev().find(|m| !m.indices.is_empty()).unwrap().material;
    let original = scene.materials[index].clone();
    let red = Material { diffuse: [0.8, 0.05, 0.05], ..original.clone() };
    renderer.set_material(index, &red).unwrap();
    let recoloured = renderer.render(&camera).unwrap();
    renderer.set_material(index, &original).unwrap();
    assert!(max_difference(&recoloured, &renderer.render(&camera).unwrap()) > 10);
    let textured = Material { diffuse_texture: Some(usize::MAX), ..original };
    assert!(matches!(renderer.set_material(index, &textured), Err(Error::Invalid { .. })));
    assert!(renderer.set_mesh_material(ids[1], scene.materials.len()).is_err());

    // A new scene replaces every mesh, and old ids with it.
    renderer.set_scene(&scene).unwrap();
    assert!(renderer.remove_mesh(ids[1]).is_err());
    assert_eq!(max_difference(&renderer.render(&camera).unwrap(), &base), 0);
    drop(renderer);
    let log = ctx.validation();
    drop(ctx);
    common::assert_silent(&log);
}

#[test]
fn frames_in_flight_out_of_range_is_an_error() {
    let ctx = common::context();
    for frames_in_flight in [0, gongbi::renderer::MAX_FRAMES_IN_FLIGHT + 1] {
        let desc = RendererDesc { extent: EXTENT, frames_in_flight, ..RendererDesc::default() };
        match Renderer::new(ctx.clone(), &desc) {
            Err(Error::Invalid { what, .. }) => assert_eq!(what, "frames_in_flight"),
            other => panic!("expected Error::Invalid, got {:?}", other.err()),
        }
    }
    common::assert_silent(&ctx.validation());
}

/// The control for the silence checks above: a renderer that is never destroyed leaves its
/// objects alive at the host's `vkDestroyDevice`, and the host's messenger hears of it.
#[test]
fn the_hosts_messenger_hears_of_a_leaked_renderer() {
    let host = embed::Host::new(true, None).expect("the host's Vulkan");
    let messages = host.messages.clone();
    let ctx = std::sync::Arc::new(host.gongbi_context().unwrap());
    let (scene, _camera) = embed::scene_and_camera(EXTENT).unwrap();
    let renderer = common::renderer(&ctx, &scene, EXTENT.width, EXTENT.height, Style::default());
    std::mem::forget(renderer); // on purpose: its pipelines, images and buffers stay alive
    drop(ctx);
    drop(host);
    assert!(!messages.all().is_empty(), "the leak went unreported");
}

/// The host-depth frames' size.
const DEPTH_EXTENT: vk::Extent2D = vk::Extent2D { width: 320, height: 200 };

/// Runs the example's host-depth loop (3 frames: the slots are reused) under the host's
/// messenger, which must stay silent.
fn depth_frame(options: embed::DepthOptions) -> embed::DepthFrame {
    let host = embed::Host::new(true, None).expect("the host's Vulkan");
    let messages = host.messages.clone();
    let frame = embed::run_with_depth(&host, DEPTH_EXTENT, 3, &Style::default(), options)
        .expect("the host's frames");
    drop(host);
    assert_host_silent(&messages);
    frame
}

/// The linear depths of a frame's host depth values (`None`: nothing there).
fn linear(frame: &embed::DepthFrame, values: &[f32]) -> Vec<Option<f32>> {
    let (_, camera) = embed::scene_and_camera(DEPTH_EXTENT).unwrap();
    let aspect = DEPTH_EXTENT.width as f32 / DEPTH_EXTENT.height as f32;
    let map = gongbi::passes::host_depth::HostDepthMap::new(frame.view_proj, &camera, aspect)
        .expect("the host's matrix is the camera's");
    values.iter().map(|&d| map.view_depth_of(d)).collect()
}

/// Whether a pixel shows the host's plate (magenta, whatever the face's shade).
fn plate(pixel: &image::Rgba<u8>) -> bool {
    pixel[0] > 100 && pixel[1] < 40 && pixel[2] > 90
}

/// SPEC §6 (issue 20, part 4): the host's box hides what of the model lies behind it, colour
/// and ink; where the model lies in front of the box it shows; gongbi's written-back depth
/// hides the host's later plate behind the model.
fn check_host_depth_frame(frame: &embed::DepthFrame) {
    let (w, h) = (DEPTH_EXTENT.width as i64, DEPTH_EXTENT.height as i64);
    let ground = *frame.before.get_pixel(0, 0);
    let before = linear(frame, &frame.depth_before);
    let after = linear(frame, &frame.depth_gongbi);
    // gongbi's own pixels: where its depth was written back (nearer than the host's).
    let written: Vec<bool> = frame
        .depth_before
        .iter()
        .zip(&frame.depth_gongbi)
        .map(|(b, a)| a.to_bits() != b.to_bits())
        .collect();
    let (mut hidden, mut through, mut model) = (0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let on_box = *frame.before.get_pixel(x as u32, y as u32) != ground;
            if written[i] {
                model += 1;
                through += usize::from(on_box);
                let pixel = frame.after.get_pixel(x as u32, y as u32);
                assert!(!plate(pixel), "({x}, {y}): the plate over the model");
                continue;
            }
            if !on_box {
                continue;
            }
            // A pixel of the box with none of the model's nearer pixels within the ink's
            // reach shows the box as the host drew it: no colour, no ink of gongbi's.
            let box_depth = before[i].expect("the box's depth");
            let near_model = (-2..=2).any(|dy| {
                (-2..=2).any(|dx| {
                    let (qx, qy) = (x + dx, y + dy);
                    let q = (qy * w + qx) as usize;
                    (0..w).contains(&qx)
                        && (0..h).contains(&qy)
                        && written[q]
                        && after[q].is_some_and(|d| d < box_depth * 0.98)
                })
            });
            if !near_model {
                assert_eq!(
                    frame.after.get_pixel(x as u32, y as u32),
                    frame.before.get_pixel(x as u32, y as u32),
                    "({x}, {y}): the box hides the model behind it"
                );
                hidden += 1;
            }
        }
    }
    let plates = frame.after.pixels().filter(|p| plate(p)).count();
    assert!(hidden > 1500, "{hidden} pixels of the box shown as the host drew them");
    assert!(through > 100, "{through} pixels of the model in front of the box");
    assert!(model > 4000 && plates > 2000, "{model} pixels of the model, {plates} of the plate");
}

#[test]
fn a_hosts_box_cuts_through_the_model_and_its_plate_hides_behind() {
    let options =
        embed::DepthOptions { format: vk::Format::D32_SFLOAT, reversed: false, write: true };
    let standard = depth_frame(options);
    check_host_depth_frame(&standard);
    // Without the write-back the plate covers the model where it lies behind it.
    let over = depth_frame(embed::DepthOptions { write: false, ..options });
    let count = |f: &embed::DepthFrame| f.after.pixels().filter(|p| plate(p)).count();
    assert!(
        count(&over) > count(&standard) + 150,
        "the plate: {} pixels without the write-back, {} with",
        count(&over),
        count(&standard)
    );
    // Reversed depth, and the other two formats, paint the same frame.
    for (format, reversed) in
        [(vk::Format::D24_UNORM_S8_UINT, true), (vk::Format::D32_SFLOAT_S8_UINT, false)]
    {
        let frame = depth_frame(embed::DepthOptions { format, reversed, write: true });
        check_host_depth_frame(&frame);
        let differ = frame.after.pixels().zip(standard.after.pixels()).filter(|(a, b)| a != b);
        let differ = differ.count();
        let limit = (DEPTH_EXTENT.width * DEPTH_EXTENT.height / 200) as usize;
        assert!(differ <= limit, "{format:?} reversed {reversed}: {differ} pixels differ");
    }
}
