//! The host's depth buffer (SPEC §6, issue 20 part 2): gongbi's objects are tested against it,
//! so that the host's geometry hides their colour and ink; no silhouette is drawn along the
//! host's cut unless asked; gongbi writes its own depth back when asked; both depth
//! conventions give the same frame. Every frame runs under validation and synchronization
//! validation.

mod common;

use glam::{Mat4, Vec3, Vec4};
use gongbi::passes::host_depth::HostDepthMap;
use gongbi::scene::{Lights, Material, Scene};
use gongbi::shapes;
use gongbi::style::{Background, LineMethod};
use gongbi::{Camera, HostDepthValues, Style};

const W: u32 = 480;
const H: u32 = 400;
/// The host's wall: the plane z = WALL_Z, over the image's left half. It cuts the sphere
/// (radius 1.2 about the origin): the sphere's cap in front of it shows through.
const WALL_Z: f32 = 0.8;
const HOST_COLOUR: [u8; 4] = [40, 160, 90, 255];

fn camera() -> Camera {
    common::front_camera(5.0, 40.0)
}

fn sphere() -> Scene {
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.2, 64, 32);
    common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        Material { diffuse: [0.6, 0.35, 0.3], ..Material::default() },
        Lights::default(),
    )
}

fn aspect() -> f32 {
    W as f32 / H as f32
}

/// The host's projection: gongbi's own, or the same lens with reversed depth and no far plane.
fn host_view_proj(camera: &Camera, reversed: bool) -> Mat4 {
    let proj = if reversed {
        glam::camera::rh::proj::vulkan::perspective_infinite_reverse(
            camera.fov_y_deg.to_radians(),
            aspect(),
            camera.near,
        )
    } else {
        camera.proj(aspect())
    };
    proj * camera.view()
}

/// The host's depth buffer: the wall over the left half, nothing (the far end) elsewhere.
fn wall(view_proj: Mat4, reversed: bool) -> Vec<f32> {
    let clip = view_proj * Vec4::new(0.0, 0.0, WALL_Z, 1.0);
    let wall = clip.z / clip.w;
    let far = if reversed { 0.0 } else { 1.0 };
    (0..W * H).map(|i| if i % W < W / 2 { wall } else { far }).collect()
}

fn host_image() -> image::RgbaImage {
    image::RgbaImage::from_pixel(W, H, image::Rgba(HOST_COLOUR))
}

fn host_style(base: Style) -> Style {
    Style { background: Background::Host, ..base }
}

/// The wall's view depth.
fn wall_depth(camera: &Camera) -> f32 {
    camera.eye.z - WALL_Z
}

#[test]
fn the_hosts_surface_hides_the_models_colour_and_ink() {
    let ctx = common::context();
    // Perspective and parallel, both line methods.
    let cases = [
        (camera(), LineMethod::Screen),
        (camera(), LineMethod::Object),
        (camera().orthographic(), LineMethod::Screen),
        (camera().orthographic(), LineMethod::Object),
    ];
    for (camera, method) in cases {
        let mut style = host_style(Style::gongbi());
        style.lines.method = method;
        // 4 px at 1080 p is 1.5 px here: the ink reaches the pixels beside its line.
        style.lines.silhouette.width = 4.0;
        let mut renderer = common::renderer(&ctx, &sphere(), W, H, style);
        // The frame without the host's depth: where the sphere is, and how deep.
        renderer.render_over(&camera, &host_image()).unwrap();
        let alone = renderer.read_gbuffer().unwrap();
        let view_proj = host_view_proj(&camera, false);
        let values = wall(view_proj, false);
        let depth = HostDepthValues { values: &values, view_proj, write: false };
        let (image, after) =
            renderer.render_with_depth(&camera, Some(&host_image()), &depth).unwrap();
        assert_eq!(after, values, "without write-back the host's depth stays");
        let g = renderer.read_gbuffer().unwrap();
        let wall_depth = wall_depth(&camera);
        let (mut hidden, mut cap, mut right) = (0, 0, 0);
        for (i, pixel) in image.pixels().enumerate() {
            let x = i as u32 % W;
            let sphere = alone.surface[i][0];
            // (Pixels of the sphere within 1 % of the wall's depth are left out: the cut.)
            if x < W / 2 && (sphere == 0.0 || sphere > wall_depth * 1.01) {
                // The wall is in front: the host's pixel, untouched by colour or ink.
                assert_eq!(
                    pixel.0,
                    HOST_COLOUR,
                    "{method:?}: pixel ({x}, {}) behind the wall",
                    i as u32 / W
                );
                if sphere > 0.0 {
                    // (Within the scene's screen rectangle the G-buffer knows the host's
                    // surface; beyond it no pass looks.)
                    assert!(g.surface[i][0] < 0.0, "{method:?}: the G-buffer marks the host's");
                    hidden += 1;
                }
            } else if x < W / 2 && sphere > 0.0 && sphere < wall_depth * 0.99 {
                // The cap in front of the wall is the model's.
                assert_eq!(g.surface[i][0], sphere, "{method:?}: the cap's depth");
                cap += 1;
            } else if x >= W / 2 + 2 {
                assert_eq!(g.surface[i][0], sphere, "{method:?}: the right half as without");
                right += usize::from(sphere > 0.0);
            }
        }
        assert!(hidden > 4000 && cap > 12_000 && right > 20_000, "{hidden} {cap} {right}");
        common::assert_silent(&ctx.validation());
    }
}

#[test]
fn the_cut_draws_no_silhouette_unless_asked_and_the_flags_match_the_reference() {
    use gongbi::shaders::shared::EDGE_SILHOUETTE;
    let ctx = common::context();
    let camera = camera();
    let view_proj = host_view_proj(&camera, false);
    let values = wall(view_proj, false);
    let depth = HostDepthValues { values: &values, view_proj, write: false };
    let mut counts = Vec::new();
    for host_cuts in [false, true] {
        let mut style = host_style(Style::gongbi());
        style.lines.host_cuts = host_cuts;
        let mut renderer = common::renderer(&ctx, &sphere(), W, H, style);
        renderer.render_with_depth(&camera, None, &depth).unwrap();
        let g = renderer.read_gbuffer().unwrap();
        let flags = renderer.read_edges().unwrap();
        let reference = gongbi::reference::edge_flags(&g, &renderer.edge_params(&camera));
        let differ = flags.iter().zip(&reference).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "host_cuts {host_cuts}: flags against the CPU reference");
        // Silhouette pixels beside the host's surface in front of them and beside no
        // background: the cut (a pixel of the sphere's own outline has a background neighbour).
        let mut along_cut = 0;
        for (i, bits) in flags.iter().enumerate() {
            let (x, y) = (i as i64 % W as i64, i as i64 / W as i64);
            if bits & EDGE_SILHOUETTE == 0 {
                continue;
            }
            let (mut cut, mut background) = (false, false);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let (qx, qy) = (x + dx, y + dy);
                if qx < 0 || qy < 0 || qx >= W as i64 || qy >= H as i64 {
                    continue;
                }
                let q = g.surface[(qy * W as i64 + qx) as usize][0];
                cut |= q < 0.0 && -q < g.surface[i][0] * 1.01;
                background |= q == 0.0;
            }
            along_cut += usize::from(cut && !background);
        }
        counts.push(along_cut);
        common::assert_silent(&ctx.validation());
    }
    assert_eq!(counts[0], 0, "no silhouette along the cut by default");
    assert!(counts[1] > 100, "{} silhouette pixels along the cut with host_cuts", counts[1]);
}

#[test]
fn reversed_depth_paints_the_frame_of_standard_depth() {
    let ctx = common::context();
    let camera = camera();
    let mut renderer = common::renderer(&ctx, &sphere(), W, H, host_style(Style::gongbi()));
    let mut frames = Vec::new();
    for reversed in [false, true] {
        let view_proj = host_view_proj(&camera, reversed);
        let values = wall(view_proj, reversed);
        let depth = HostDepthValues { values: &values, view_proj, write: false };
        frames.push(renderer.render_with_depth(&camera, Some(&host_image()), &depth).unwrap().0);
    }
    let differ = frames[0].pixels().zip(frames[1].pixels()).filter(|(a, b)| a != b).count();
    // Only where the two depths round differently at the cut itself.
    assert!(differ <= (W * H / 500) as usize, "{differ} pixels differ");
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_write_back_puts_gongbis_depth_where_its_objects_show() {
    let ctx = common::context();
    let camera = camera();
    let mut renderer = common::renderer(&ctx, &sphere(), W, H, host_style(Style::gongbi()));
    for reversed in [false, true] {
        let view_proj = host_view_proj(&camera, reversed);
        let values = wall(view_proj, reversed);
        let depth = HostDepthValues { values: &values, view_proj, write: true };
        let (_, after) = renderer.render_with_depth(&camera, None, &depth).unwrap();
        let g = renderer.read_gbuffer().unwrap();
        let map = HostDepthMap::new(view_proj, &camera, aspect()).unwrap();
        let mut written = 0;
        for i in 0..values.len() {
            let view_depth = g.surface[i][0];
            if view_depth > 0.0 {
                let expected = map.host_depth_at(view_depth);
                let error = (after[i] - expected).abs();
                assert!(error <= 1e-6, "pixel {i}: {} for {expected} ({reversed})", after[i]);
                // Nearer than what the host had there (up to the depth buffers' rounding at the
                // cut: gongbi tests in its own 24 bits).
                let ahead = if reversed { after[i] - values[i] } else { values[i] - after[i] };
                let nearer = ahead > -1e-6;
                assert!(nearer, "pixel {i}: {} behind the host's {}", after[i], values[i]);
                written += 1;
            } else {
                assert_eq!(after[i].to_bits(), values[i].to_bits(), "pixel {i}: the host's");
            }
        }
        assert!(written > 10_000, "{written} pixels written back");
        common::assert_silent(&ctx.validation());
    }
}

#[test]
fn a_host_depth_of_another_view_or_size_is_refused() {
    let ctx = common::context();
    let camera = camera();
    let mut renderer = common::renderer(&ctx, &sphere(), W, H, host_style(Style::gongbi()));
    let other = Camera { eye: Vec3::new(1.0, 0.5, 5.0), ..camera };
    let view_proj = host_view_proj(&other, false);
    let values = wall(view_proj, false);
    let depth = HostDepthValues { values: &values, view_proj, write: false };
    let e = renderer.render_with_depth(&camera, None, &depth).unwrap_err().to_string();
    assert!(e.contains("view_proj") && e.contains("not the camera's"), "{e}");
    let short = HostDepthValues { values: &values[1..], ..depth };
    let e = renderer.render_with_depth(&camera, None, &short).unwrap_err().to_string();
    assert!(e.contains("depth values"), "{e}");
    // The renderer still paints.
    let view_proj = host_view_proj(&camera, false);
    let values = wall(view_proj, false);
    let depth = HostDepthValues { values: &values, view_proj, write: false };
    renderer.render_with_depth(&camera, None, &depth).unwrap();
    common::assert_silent(&ctx.validation());
}
