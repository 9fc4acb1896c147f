//! Projections (SPEC §6, the host's frame): orthographic cameras paint what the CPU reference
//! says (edge flags bit for bit, object-space lines against the ground truth, a sphere's
//! outline a great circle), a host's own view and projection matrices in the common
//! conventions give the camera they mean, and bad ones are one-line errors.

mod common;

use glam::{Mat4, Vec3};
use gongbi::camera::Projection;
use gongbi::reference;
use gongbi::shaders::shared::EDGE_SILHOUETTE;
use gongbi::{Camera, Error, Style, View};

const W: u32 = 192;
const H: u32 = 144;

/// Renders the lines view and checks the GPU's edge flags against `reference::edge_flags` on
/// its own G-buffer; returns them.
fn flags_match(renderer: &mut gongbi::Renderer, camera: &Camera) -> Vec<u32> {
    renderer.set_view(View::Lines).unwrap();
    renderer.render(camera).unwrap();
    let gbuffer = renderer.read_gbuffer().unwrap();
    let flags = renderer.read_edges().unwrap();
    let expected = reference::edge_flags(&gbuffer, &renderer.edge_params(camera));
    let differ = flags.iter().zip(&expected).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} pixels' edge flags differ from the reference");
    flags
}

#[test]
fn orthographic_edge_flags_match_the_reference() {
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap().orthographic();
    for style in [Style::gongbi(), Style::paper()] {
        let mut renderer = common::renderer(&ctx, &scene, W, H, style);
        let flags = flags_match(&mut renderer, &camera);
        let lines = flags.iter().filter(|&&f| f != 0).count();
        assert!(lines > 500, "{lines} line pixels");
    }
    let scene = common::sphere_and_cube(1.0, 32);
    let camera = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap().orthographic();
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::paper());
    flags_match(&mut renderer, &camera);
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_spheres_orthographic_outline_is_a_great_circle() {
    // Seen in parallel, a sphere's outline is its great circle facing the view: radius r
    // whatever the distance. In perspective it is the tangent cone's circle, larger than r's
    // projection at the centre's depth (r / sqrt(1 - r²/d²)), and the test tells them apart.
    let ctx = common::context();
    let radius = 1.0;
    let sphere = gongbi::shapes::uv_sphere(Vec3::ZERO, radius, 96, 48);
    let scene = common::one_mesh_scene(
        gongbi::shapes::mesh("sphere", &sphere, 0).unwrap(),
        Default::default(),
        Default::default(),
    );
    let height = 3.0;
    let camera = Camera {
        projection: Projection::Orthographic { height },
        ..common::front_camera(2.5, 40.0)
    };
    let (w, h) = (256, 256);
    let mut renderer = common::renderer(&ctx, &scene, w, h, Style::paper());
    let flags = flags_match(&mut renderer, &camera);
    let pixel = height / h as f32;
    let expected = radius / pixel;
    let mut count = 0;
    for (i, f) in flags.iter().enumerate() {
        if f & EDGE_SILHOUETTE == 0 {
            continue;
        }
        count += 1;
        let (x, y) = ((i as u32 % w) as f32 + 0.5, (i as u32 / w) as f32 + 0.5);
        let r = ((x - w as f32 / 2.0).powi(2) + (y - h as f32 / 2.0).powi(2)).sqrt();
        // The line is on the sphere's own pixels next to the ground: centres within the disc,
        // within a pixel and a half of its rim.
        assert!(
            r <= expected + 0.01 && r >= expected - 1.5,
            "a silhouette pixel at r = {r} px, the great circle at {expected} px"
        );
    }
    let circumference = 2.0 * std::f32::consts::PI * expected;
    assert!(
        count as f32 > circumference * 0.85,
        "{count} silhouette pixels for a {circumference} px circle"
    );
    // The perspective camera at the same eye sees a larger outline: the test above would fail.
    let cone = expected / (1.0f32 - (radius / 2.5).powi(2)).sqrt();
    assert!(cone - expected > 1.5, "the tangent cone's circle {cone} px is not told apart");
    common::assert_silent(&ctx.validation());
}

#[test]
fn orthographic_object_space_lines_match_the_ground_truth() {
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, W as f32 / H as f32).unwrap().orthographic();
    let mut style = Style::paper();
    style.lines.method = gongbi::style::LineMethod::Object;
    let mut renderer = common::renderer(&ctx, &scene, W * 2, H * 2, style);
    let quality = gongbi::ground_truth::line_quality(&mut renderer, &scene, &camera, 1.5).unwrap();
    for (what, q) in [("silhouette", quality.silhouette), ("crease", quality.crease)] {
        assert!(q.precision >= 0.95 && q.recall >= 0.95, "{what}: {q:?}");
    }
    common::assert_silent(&ctx.validation());
}

/// Whether two cameras are the same within rounding.
fn same(a: &Camera, b: &Camera) -> bool {
    let near = |x: Vec3, y: Vec3| (x - y).length() <= 1e-4 * (1.0 + x.length());
    let forward = |c: &Camera| (c.target - c.eye).normalize();
    let projection = match (a.projection, b.projection) {
        (Projection::Perspective, Projection::Perspective) => {
            (a.fov_y_deg - b.fov_y_deg).abs() < 1e-3
        }
        (Projection::Orthographic { height: x }, Projection::Orthographic { height: y }) => {
            (x - y).abs() < 1e-4 * x
        }
        _ => false,
    };
    // The views' rotations (the eyes are compared where they must be equal).
    let rotation = |c: &Camera| glam::Mat3::from_mat4(c.view());
    let views = (rotation(a) - rotation(b)).to_cols_array().iter().all(|e| e.abs() < 1e-4);
    projection && near(forward(a), forward(b)) && views
}

#[test]
fn a_hosts_matrices_give_the_camera_they_mean() {
    let aspect = 4.0 / 3.0;
    let eye = Vec3::new(1.0, 2.0, 5.0);
    let camera = Camera {
        eye,
        target: Vec3::new(0.0, 0.5, 0.0),
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.5,
        far: 20.0,
        projection: Projection::Perspective,
    };
    let view = camera.view();
    let fov = camera.fov_y_deg.to_radians();
    use glam::camera::rh::proj::{opengl, vulkan};
    let projections = [
        ("Vulkan", camera.proj(aspect)),
        ("reversed-Z", vulkan::perspective(fov, aspect, 20.0, 0.5)),
        ("infinite far", vulkan::perspective_infinite(fov, aspect, 0.5)),
        ("reversed-Z, infinite far", vulkan::perspective_infinite_reverse(fov, aspect, 0.5)),
        ("y up", Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * camera.proj(aspect)),
    ];
    for (what, proj) in projections {
        let host =
            Camera::from_matrices(view, proj, aspect).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(same(&host, &camera), "{what}: {host:?}");
        assert!((host.eye - eye).length() < 1e-4, "{what}: {host:?}");
        assert!((host.near - 0.5).abs() < 1e-4, "{what}: near {}", host.near);
        assert!(host.far >= 19.99, "{what}: far {}", host.far);
    }
    let ortho = camera.orthographic();
    let host = Camera::from_matrices(view, ortho.proj(aspect), aspect).unwrap();
    assert!(same(&host, &ortho) && (host.eye - eye).length() < 1e-4, "{host:?}");
    // An orthographic projection whose near plane is behind the eye: the same picture from
    // an eye moved back.
    let Projection::Orthographic { height } = ortho.projection else { unreachable!() };
    let (hw, hh) = (0.5 * height * aspect, 0.5 * height);
    let behind = vulkan::orthographic(-hw, hw, -hh, hh, -3.0, 20.0);
    let host = Camera::from_matrices(view, behind, aspect).unwrap();
    assert!(same(&host, &ortho) && host.near > 0.0, "{host:?}");
    let moved = host.eye - eye;
    assert!(moved.normalize().dot((eye - camera.target).normalize()) > 0.999, "{host:?}");
    let _ = opengl::perspective;

    // The camera read back paints the frame the original paints.
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let framed = Camera::framing_scene(&scene, aspect).unwrap();
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, Style::gongbi());
    for original in [framed, framed.orthographic()] {
        let proj = vulkan::perspective_infinite_reverse(
            framed.fov_y_deg.to_radians(),
            aspect,
            framed.near,
        );
        let proj = if original.is_orthographic() { original.proj(aspect) } else { proj };
        let host = Camera::from_matrices(original.view(), proj, aspect).unwrap();
        let a = renderer.render(&original).unwrap();
        let b = renderer.render(&host).unwrap();
        let far = a
            .pixels()
            .zip(b.pixels())
            .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 24))
            .count();
        assert!(
            far * 200 < (160 * 120) as usize,
            "{far} pixels differ ({:?})",
            original.projection
        );
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn bad_host_matrices_are_one_line_errors() {
    let aspect = 1.5;
    let camera = common::front_camera(4.0, 40.0);
    let (view, proj) = (camera.view(), camera.proj(aspect));
    let mut jittered = proj;
    jittered.z_axis.x = 0.01;
    let mut no_depth = proj;
    no_depth.w_axis.z = 0.0;
    let cases = [
        ("NaN", view, Mat4::from_cols_array(&[f32::NAN; 16]), "NaN"),
        ("a scaled view", Mat4::from_scale(Vec3::splat(2.0)) * view, proj, "not rigid"),
        ("a singular projection", view, Mat4::ZERO, "singular"),
        ("no depth range", view, no_depth, "no depth range"),
        ("an off-centre projection", view, jittered, "off centre"),
        ("another aspect ratio", view, camera.proj(2.0), "aspect ratio"),
    ];
    for (what, v, p, expected) in cases {
        match Camera::from_matrices(v, p, aspect) {
            Err(e @ Error::Invalid { .. }) => {
                let message = e.to_string();
                assert!(message.contains(expected) && !message.contains('\n'), "{what}: {message}");
            }
            other => panic!("{what}: {other:?}"),
        }
    }
}

#[test]
fn an_orthographic_camera_file_round_trips() {
    let camera = common::front_camera(4.0, 40.0).orthographic();
    let file = serde_json::to_string(&camera.to_file(320, 240)).unwrap();
    assert!(
        file.contains("\"projection\":\"ortho\"") && file.contains("\"ortho_height\""),
        "{file}"
    );
    let back = Camera::from_json(&file, std::path::Path::new("camera.json")).unwrap();
    assert_eq!(back, camera);
    let perspective =
        serde_json::to_string(&common::front_camera(4.0, 40.0).to_file(320, 240)).unwrap();
    assert!(!perspective.contains("projection"), "a perspective file is as before: {perspective}");
    let broken = file.replace("\"ortho_height\"", "\"unused\"");
    let message =
        Camera::from_json(&broken, std::path::Path::new("camera.json")).unwrap_err().to_string();
    assert!(message.contains("camera.json") && message.contains("ortho_height"), "{message}");
}
