//! Instancing (`Mesh::instances`): a mesh uploaded once and drawn at several affine matrices
//! paints what the same mesh copied to each place paints (the CPU's `Scene::flattened`), with
//! either line method, mirroring matrices included; bad matrices are refused.

mod common;

use glam::{Mat4, Quat, Vec3};
use gongbi::scene::Scene;
use gongbi::{Error, Style};

/// The sphere and cube, the sphere also at three more places: moved, turned and squashed, and
/// mirrored (its lit side must stay lit).
fn instanced() -> Scene {
    let mut scene = common::sphere_and_cube(1.0, 24);
    scene.meshes[0].instances = vec![
        Mat4::IDENTITY,
        Mat4::from_translation(Vec3::new(0.0, 0.9, -0.6)),
        Mat4::from_scale_rotation_translation(
            Vec3::new(0.6, 0.3, 0.6),
            Quat::from_rotation_z(0.5),
            Vec3::new(0.5, 0.75, 0.2),
        ),
        Mat4::from_translation(Vec3::new(0.2, -0.85, 0.1))
            * Mat4::from_scale(Vec3::new(-0.5, 0.5, 0.5)),
    ];
    scene
}

/// The camera both frames are drawn from.
fn camera(scene: &Scene) -> gongbi::Camera {
    gongbi::Camera::framing_scene(scene, 4.0 / 3.0).unwrap()
}

/// Pixels whose channels differ by more than 24/255, and the mean absolute difference (of 255).
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (usize, f64) {
    let mut far = 0;
    let mut sum = 0u64;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d: Vec<u8> = p.0.iter().zip(q.0).map(|(x, y)| x.abs_diff(y)).collect();
        far += usize::from(d.iter().any(|&d| d > 24));
        sum += d.iter().map(|&d| u64::from(d)).sum::<u64>();
    }
    (far, sum as f64 / (a.len() as f64))
}

#[test]
fn instances_paint_what_copies_paint() {
    let scene = instanced();
    let copies = scene.flattened().into_owned();
    assert_eq!(copies.meshes.len(), 5);
    assert_eq!(scene.triangle_count(), copies.triangle_count());
    assert_eq!(scene.bounds(), copies.bounds());
    let camera = camera(&scene);
    let ctx = common::context();
    let (w, h) = (192, 144);
    let mut object_lines = Style::gongbi();
    object_lines.lines.method = gongbi::style::LineMethod::Object;
    for style in [Style::gongbi(), Style::paper(), object_lines] {
        let mut renderer = common::renderer(&ctx, &scene, w, h, style.clone());
        assert_eq!(renderer.scene_bounds(), scene.bounds());
        let instanced = renderer.render(&camera).unwrap();
        renderer.set_scene(&copies).unwrap();
        let copied = renderer.render(&camera).unwrap();
        // The GPU transforms the instances in f32, the CPU the copies in f64: a position may
        // differ in its last bits, and so a pixel on a triangle's edge or a line's may change
        // side. Nothing else may differ (a wrong normal matrix or front face relights or
        // unlights whole instances: thousands of pixels).
        let (far, mean) = difference(&instanced, &copied);
        let total = (w * h) as usize;
        assert!(far * 200 < total, "{far} of {total} pixels differ by more than 24/255");
        assert!(mean < 0.5, "mean difference {mean:.3}/255");
        let painted = copied.pixels().filter(|p| p.0 != copied.get_pixel(0, 0).0).count();
        assert!(painted > total / 5, "the scene covers {painted} pixels");
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn an_added_mesh_may_have_instances() {
    let base = common::sphere_and_cube(1.0, 16);
    let mut extra =
        gongbi::shapes::mesh("extra", &gongbi::shapes::uv_sphere(Vec3::ZERO, 0.2, 12, 6), 1)
            .unwrap();
    extra.instances = vec![
        Mat4::from_translation(Vec3::new(0.0, 0.7, 0.0)),
        Mat4::from_translation(Vec3::new(-0.6, -0.7, 0.2))
            * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
    ];
    let mut whole = base.clone();
    whole.meshes.push(extra.clone());
    let camera = camera(&whole);
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &base, 160, 120, Style::gongbi());
    let id = renderer.add_mesh(&extra).unwrap();
    let added = renderer.render(&camera).unwrap();
    assert_eq!(renderer.scene_bounds(), whole.bounds());
    renderer.set_scene(&whole).unwrap();
    let together = renderer.render(&camera).unwrap();
    let (far, _) = difference(&added, &together);
    assert_eq!(far, 0, "the added instanced mesh paints as the same mesh in the scene");
    renderer.remove_mesh(id).ok();
    common::assert_silent(&ctx.validation());
}

#[test]
fn bad_matrices_are_refused() {
    let ctx = common::context();
    let mut renderer =
        common::renderer(&ctx, &common::sphere_and_cube(1.0, 8), 64, 48, Style::gongbi());
    let mut projective = Mat4::IDENTITY;
    projective.x_axis.w = 0.5;
    let bad = [
        ("NaN", Mat4::from_translation(Vec3::new(f32::NAN, 0.0, 0.0))),
        ("singular", Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))),
        ("projective", projective),
        ("too far", Mat4::from_translation(Vec3::new(1e19, 0.0, 0.0))),
    ];
    for (what, matrix) in bad {
        let mut scene = common::sphere_and_cube(1.0, 8);
        scene.meshes[1].instances = vec![Mat4::IDENTITY, matrix];
        match renderer.set_scene(&scene) {
            Err(Error::Invalid { what: name, reason }) => {
                assert!(name.contains("mesh 1"), "{what}: {name}: {reason}");
            }
            other => panic!("{what}: {other:?}"),
        }
    }
    common::assert_silent(&ctx.validation());
}
