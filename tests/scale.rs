//! Very large and very small models: the camera frames them and the frame is the same
//! painting at any scale the loader accepts.

mod common;

use gongbi::scene::Scene;
use gongbi::{Camera, Style};

fn scene(scale: f32) -> Scene {
    common::sphere_and_cube(scale, 32)
}

/// The same two shapes from 1e-18 to 1e18 times their size, each framed by the default
/// camera: every frame is the unit-scale frame but for at most 0.1 % of its pixels (where the
/// positions' rounding at that scale moves a line's edge; on lavapipe one pixel at 1e-18, none
/// elsewhere), and for pixels off by 1/255 on at most 1 %: the band edges are soft, so the
/// step input's rounding at another scale (the positions, the smoothing's solve) moves their
/// blend continuously instead of flipping a hard edge (19 such pixels at 1e-18 on lavapipe).
#[test]
fn a_model_paints_the_same_at_any_scale_from_1e_minus_18_to_1e18() {
    let ctx = common::context();
    let render = |scale: f32| {
        let s = scene(scale);
        let camera = Camera::framing_scene(&s, 1.0).expect("a camera frames the scene");
        assert!(camera.validate().is_ok(), "1 × {scale:e}: {camera:?}");
        let mut renderer = common::renderer(&ctx, &s, 96, 96, Style::gongbi());
        renderer.render(&camera).unwrap()
    };
    let unit = render(1.0);
    for exponent in [-18, -12, -6, -3, 3, 6, 12, 18] {
        let scale = 10f32.powi(exponent);
        let image = render(scale);
        let diff: Vec<u8> =
            image.as_raw().iter().zip(unit.as_raw()).map(|(a, b)| a.abs_diff(*b)).collect();
        let max = diff.iter().copied().max().unwrap_or(0);
        let off = diff.chunks(4).filter(|px| px.iter().any(|&d| d > 1)).count();
        let nudged = diff.chunks(4).filter(|px| px.contains(&1)).count();
        assert!(
            off * 1000 <= diff.len() / 4 && nudged * 100 <= diff.len() / 4,
            "1e{exponent}: {off} pixels differ by more than 1/255 (up to {max}), {nudged} by 1"
        );
    }
    common::assert_silent(&ctx.validation());
}

/// Beyond the range, a clear error instead of a blank or broken frame.
#[test]
fn scenes_beyond_the_range_are_refused() {
    let ctx = common::context();
    let desc = gongbi::RendererDesc {
        extent: ash::vk::Extent2D { width: 16, height: 16 },
        target_format: ash::vk::Format::R8G8B8A8_SRGB,
        ..gongbi::RendererDesc::default()
    };
    let mut renderer = gongbi::Renderer::new(ctx.clone(), &desc).unwrap();
    for (scale, says) in [(1e20, "beyond"), (1e-20, "across")] {
        match renderer.set_scene(&scene(scale)) {
            Err(gongbi::Error::Invalid { reason, .. }) => {
                assert!(reason.contains(says), "{reason}")
            }
            other => panic!("a scene of 1 × {scale:e}: {other:?}"),
        }
    }
    let big = "v 0 0 0\nv 1e19 0 0\nv 0 1 0\nf 1 2 3\n";
    let tiny = "v 0 0 0\nv 1e-20 0 0\nv 0 1e-20 0\nf 1 2 3\n";
    for (obj, line) in [(big, Some(2)), (tiny, None)] {
        match gongbi::obj::load_obj_from_memory("m.obj", obj.as_bytes(), |_| None) {
            Err(gongbi::Error::Asset { line: got, reason, .. }) => {
                assert_eq!(got, line, "{reason}");
            }
            other => panic!("{obj:?}: {other:?}"),
        }
    }
    drop(renderer);
    common::assert_silent(&ctx.validation());
}
