//! Bad input gets a clear error or a documented fallback: never a panic, never a validation
//! message.

mod common;

use ash::vk;
use glam::Vec3;
use gongbi::scene::{Lights, Material};
use gongbi::{shapes, Context, ContextDesc, Error, Renderer, RendererDesc, Style};

#[test]
fn a_device_that_does_not_exist_is_unsupported() {
    let desc = ContextDesc { validation: true, device_name: Some("no-such-gpu-9000".into()) };
    match Context::new(&desc) {
        Err(Error::Unsupported { what }) => assert!(what.contains("no-such-gpu-9000"), "{what}"),
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("a device was found"),
    }
}

#[test]
fn zero_and_oversized_outputs_are_rejected() {
    let ctx = common::context();
    for (width, height) in [(0, 10), (10, 0), (1 << 20, 8)] {
        let desc = RendererDesc {
            extent: vk::Extent2D { width, height },
            target_format: vk::Format::R8G8B8A8_SRGB,
            style: Style::gongbi(),
            ..RendererDesc::default()
        };
        let err = Renderer::new(ctx.clone(), &desc).err().expect("must fail");
        assert!(err.to_string().contains(&format!("{width}x{height}")), "{err}");
    }
    let mut renderer =
        common::renderer(&ctx, &gongbi::Scene::default().with_cube(), 8, 8, Style::gongbi());
    assert!(renderer.resize(vk::Extent2D { width: 0, height: 0 }).is_err());
    assert!(renderer.render(&common::front_camera(3.0, 30.0)).is_ok(), "the renderer still works");
    common::assert_silent(&ctx.validation());
}

trait WithCube {
    fn with_cube(self) -> gongbi::Scene;
}

impl WithCube for gongbi::Scene {
    fn with_cube(self) -> gongbi::Scene {
        let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
        common::one_mesh_scene(
            shapes::mesh("cube", &cube, 0).unwrap(),
            Material::default(),
            Lights::default(),
        )
    }
}

#[test]
fn inconsistent_scenes_are_refused_before_the_gpu_sees_them() {
    let ctx = common::context();
    let good = gongbi::Scene::default().with_cube();
    let mut renderer = common::renderer(&ctx, &good, 8, 8, Style::gongbi());

    let mut bad_index = good.clone();
    bad_index.meshes[0].indices[4] = 999;
    let mut bad_material = good.clone();
    bad_material.meshes[0].material = 3;
    let mut bad_texture = good.clone();
    bad_texture.materials[0].diffuse_texture = Some(0);
    let mut nan = good.clone();
    nan.meshes[0].vertices[0].position[1] = f32::NAN;
    let mut ragged = good.clone();
    ragged.meshes[0].indices.pop();
    for (scene, expected) in [
        (bad_index, "index 999 out of range"),
        (bad_material, "material 3 does not exist"),
        (bad_texture, "texture 0 does not exist"),
        (nan, "NaN"),
        (ragged, "multiple of 3"),
        (gongbi::Scene::default(), "no vertices"),
    ] {
        let err = renderer.set_scene(&scene).expect_err("must fail");
        assert!(err.to_string().contains(expected), "{err}");
    }
    // The old scene is still there and renders.
    renderer.render(&common::front_camera(3.0, 30.0)).unwrap();
    common::assert_silent(&ctx.validation());
}

#[test]
fn bad_cameras_and_styles_are_errors() {
    let ctx = common::context();
    let mut renderer =
        common::renderer(&ctx, &gongbi::Scene::default().with_cube(), 8, 8, Style::gongbi());
    let mut camera = common::front_camera(3.0, 30.0);
    camera.target = camera.eye;
    assert!(renderer.render(&camera).unwrap_err().to_string().contains("eye ≠ target"));
    let mut camera = common::front_camera(3.0, 30.0);
    camera.near = 0.0;
    assert!(renderer.render(&camera).is_err());
    let mut style = Style::gongbi();
    style.steps.thresholds = vec![0.5, 0.4, 0.6, 0.7];
    assert!(renderer.set_style(style).unwrap_err().to_string().contains("steps.thresholds"));
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_missing_model_names_the_file() {
    let err = gongbi::obj::load_obj(std::path::Path::new("/nonexistent/vase.obj")).unwrap_err();
    let message = err.to_string();
    assert!(message.starts_with("/nonexistent/vase.obj"), "{message}");
    assert!(!message.contains('\n'), "one line: {message}");
}

#[test]
fn a_missing_texture_falls_back_with_a_warning() {
    let dir = std::env::temp_dir().join(format!("gongbi-missing-texture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl paint\nKd 0.5 0.2 0.1\nmap_Kd nowhere.png\n")
        .unwrap();
    std::fs::write(
        dir.join("m.obj"),
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl paint\nf 1/1 2/2 3/3\n",
    )
    .unwrap();
    let (scene, report) = gongbi::obj::load_obj(&dir.join("m.obj")).expect("loads with a fallback");
    assert!(report.warnings.iter().any(|w| w.contains("nowhere.png")), "{:?}", report.warnings);
    assert_eq!(scene.materials[0].diffuse_texture, None);
    assert_eq!(scene.materials[0].diffuse, [0.5, 0.2, 0.1]);
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &scene, 16, 16, Style::gongbi());
    renderer.render(&common::front_camera(3.0, 30.0)).unwrap();
    common::assert_silent(&ctx.validation());
    std::fs::remove_dir_all(&dir).ok();
}
