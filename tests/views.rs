//! Each debug view (SPEC §2) against what the G-buffer readback says it must show.

mod common;

use glam::Vec3;
use gongbi::reference::linear_to_srgb8;
use gongbi::renderer::step_color;
use gongbi::scene::{Lights, Material};
use gongbi::{shapes, Style, View};

const W: u32 = 96;
const H: u32 = 80;

fn byte(value: f32) -> i32 {
    (value.clamp(0.0, 1.0) * 255.0).round() as i32
}

fn assert_close(actual: &[u8], expected: [i32; 3], what: &str) {
    for c in 0..3 {
        assert!(
            (actual[c] as i32 - expected[c]).abs() <= 1,
            "{what}: output {actual:?}, expected {expected:?}"
        );
    }
}

#[test]
fn every_view_shows_its_channel() {
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 48, 24);
    let material =
        Material { diffuse: [0.5, 0.4, 0.3], ambient_factor: 0.7, ..Material::default() };
    let scene = common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        material,
        Lights::default(),
    );
    let camera = common::front_camera(4.0, 35.0);
    let style = Style::gongbi();
    let paper =
        linear_to_srgb8(Vec3::from(style.paper_color.map(gongbi::reference::srgb_to_linear)));
    let mut renderer = common::renderer(&ctx, &scene, W, H, style);

    for (view, name) in View::ALL {
        renderer.set_view(view).unwrap();
        let image = renderer.render(&camera).unwrap();
        let g = renderer.read_gbuffer().unwrap();
        let shaded = renderer.read_shaded().unwrap();
        let radius = gongbi::passes::composite::water_radius(renderer.style(), H);
        let distances = gongbi::reference::line_distances(
            &renderer.read_line_mask().unwrap(),
            &renderer.read_nearest_lines().unwrap(),
            W,
            H,
            Some(radius),
        );
        let mut depth_pairs = Vec::new();
        for (i, pixel) in image.pixels().enumerate() {
            let what = format!("view {name}, pixel ({}, {})", i as u32 % W, i as u32 / W);
            if g.surface[i][0] <= 0.0 {
                // The painting and the lines view ink the ground next to silhouettes: they
                // are checked against the ink reference in tests/lines.rs.
                if !matches!(view, View::Final | View::Lines | View::Distance) {
                    assert_close(&pixel.0, paper.map(i32::from), &format!("{what} (background)"));
                }
                continue;
            }
            let data = |v: [f32; 3]| v.map(byte);
            let n = g.normal[i];
            let f = g.facet[i];
            match view {
                View::Normal => {
                    assert_close(&pixel.0, data([n[0], n[1], n[2]].map(|c| c * 0.5 + 0.5)), &what)
                }
                View::FacetNormal => {
                    assert_close(&pixel.0, data([f[0], f[1], f[2]].map(|c| c * 0.5 + 0.5)), &what)
                }
                View::Ambient => assert_close(&pixel.0, data([g.surface[i][1]; 3]), &what),
                View::Curvature => assert_close(&pixel.0, data([n[3]; 3]), &what),
                View::Steps => {
                    let level = shaded[i][3] as usize;
                    assert_close(&pixel.0, step_color(level).map(i32::from), &what)
                }
                View::Depth => depth_pairs.push((g.surface[i][0], pixel[0])),
                View::Distance => {
                    // Black at the line, white at twice the distance field's reach.
                    let reach = 2.0 * renderer.style().distance_reach(H);
                    assert_close(&pixel.0, data([(distances[i] / reach).min(1.0); 3]), &what)
                }
                View::Final | View::Lines => {}
            }
        }
        if view == View::Depth {
            // Grey rises with depth: sorted by depth, the bytes never fall by more than 1.
            depth_pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
            for pair in depth_pairs.windows(2) {
                assert!(
                    pair[1].1 as i32 >= pair[0].1 as i32 - 1,
                    "depth view not monotonic: {pair:?}"
                );
            }
            assert!(
                depth_pairs.last().unwrap().1 > depth_pairs[0].1 + 10,
                "depth view has no range"
            );
        }
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn sphere_gbuffer_faces_the_camera() {
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    let scene = common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        Material::default(),
        Lights::default(),
    );
    let camera = common::front_camera(4.0, 35.0);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    renderer.render(&camera).unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let (cx, cy) = (W as f32 / 2.0, H as f32 / 2.0);
    let center = (H / 2 * W + W / 2) as usize;
    let n = g.normal[center];
    assert!(n[2] > 0.99, "centre normal {n:?} must face the camera");
    assert!((g.surface[center][0] - 3.0).abs() < 0.01, "centre depth {}", g.surface[center][0]);
    let mut covered = 0;
    for y in 0..H {
        for x in 0..W {
            let i = (y * W + x) as usize;
            let depth = g.surface[i][0];
            if depth <= 0.0 {
                continue;
            }
            covered += 1;
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            let r = (dx * dx + dy * dy).sqrt();
            let [nx, ny, nz, k_v] = g.normal[i];
            // Normals tilt outward from the centre (screen y is down, view y up).
            if r > 6.0 {
                assert!(
                    nx * dx - ny * dy > 0.0,
                    "pixel ({x}, {y}): normal {:?} not outward",
                    [nx, ny, nz]
                );
            }
            // The visible hemisphere faces the viewer: n · v > 0, up to interpolation at the
            // silhouette.
            let tan_y = (camera.fov_y_deg.to_radians() * 0.5).tan();
            let ray = Vec3::new(dx / cy * tan_y, -dy / cy * tan_y, -1.0).normalize();
            let n_dot_v = Vec3::new(nx, ny, nz).dot(-ray);
            assert!(n_dot_v > -0.05, "pixel ({x}, {y}): n·v {n_dot_v}");
            // Depth grows away from the centre of a sphere seen from outside.
            assert!((3.0 - 1e-3..=4.0 + 1e-3).contains(&depth), "depth {depth}");
            // A convex surface keeps k_v = 1 (up to the discrete curvature of the UV sphere's
            // pole fans, a few 1e-4), and the facet normal is close to the smooth one.
            assert!(k_v > 0.998, "pixel ({x}, {y}): k_v {k_v}");
            let f = Vec3::new(g.facet[i][0], g.facet[i][1], g.facet[i][2]);
            assert!(f.dot(Vec3::new(nx, ny, nz)) > 0.9, "pixel ({x}, {y}): facet {f} vs normal");
            assert_eq!(g.facet[i][3], 0.0, "material id");
        }
    }
    assert!(covered > 1000, "sphere covers {covered} pixels");
    common::assert_silent(&ctx.validation());
}
