//! Conformance of the stepped-shading pass against the CPU reference (SPEC §3), on the GPU's
//! own G-buffer readbacks, on lavapipe with validation.

mod common;

use glam::Vec3;
use gongbi::reference::{self, linear_to_srgb8, ShadingTexel};
use gongbi::scene::{AmbientLight, DirectionalLight, Filter, Lights, Material, Scene, Texture};
use gongbi::style::{StepInput, Style};
use gongbi::{shapes, Renderer};

/// `style` without ink lines, silk, wash and water line: these tests check the shading alone
/// in the final image.
fn shading_only(mut style: Style) -> Style {
    for line in [&mut style.lines.silhouette, &mut style.lines.crease, &mut style.lines.material] {
        line.enabled = false;
    }
    for line in [&mut style.lines.suggestive, &mut style.lines.ridge, &mut style.lines.valley] {
        line.enabled = false;
    }
    style.silk.enabled = false;
    style.wash.enabled = false;
    style.water_line.enabled = false;
    style
}

/// Lights whose exposure on a camera-facing surface is exactly `k_a`: ambient 0.12 plus a
/// light from the camera contributing 0.88.
fn frontal_lights() -> Lights {
    Lights {
        ambient: AmbientLight { intensity: 0.12, color: [1.0; 3] },
        directional: vec![DirectionalLight {
            direction: [0.0, 0.0, 1.0],
            intensity: 0.88 * std::f32::consts::PI,
            color: [1.0; 3],
        }],
        point: Vec::new(),
    }
}

const RAMP_W: u32 = 256;
const RAMP_H: u32 = 8;

/// A camera-facing quad that exactly fills a 256 × 8 view, textured with a 256-texel grey
/// ramp as its ambient-factor map (nearest filtering): pixel column x has k_a = x / 255.
fn ramp_scene() -> (Scene, gongbi::Camera) {
    let camera = common::front_camera(2.0, 10.0);
    let half_h = 2.0 * (camera.fov_y_deg.to_radians() * 0.5).tan();
    let half_w = half_h * RAMP_W as f32 / RAMP_H as f32;
    let quad = shapes::quad(
        Vec3::new(-half_w, -half_h, 0.0),
        Vec3::new(2.0 * half_w, 0.0, 0.0),
        Vec3::new(0.0, 2.0 * half_h, 0.0),
    );
    let ramp: Vec<u8> = (0..=255u8).flat_map(|v| [v, v, v, 255]).collect();
    let texture = Texture {
        name: "ramp".into(),
        width: 256,
        height: 1,
        rgba8: ramp,
        filter: Filter::Nearest,
    };
    let material = Material {
        name: "ramp".into(),
        diffuse: [1.0, 0.5, 0.25],
        ambient_texture: Some(0),
        ..Material::default()
    };
    let mut scene =
        common::one_mesh_scene(shapes::mesh("quad", &quad, 0).unwrap(), material, frontal_lights());
    scene.textures.push(texture);
    (scene, camera)
}

/// Compares every geometry pixel's level and colour with the reference; returns the levels
/// seen. Pixels whose `Lit` exposure lies within `band` of a threshold may differ in level by
/// float rounding (GPU and CPU evaluate dot products in different orders); they are counted,
/// and must be rare.
///
/// Band edges are soft (`steps.feather` and the anti-aliasing): away from them every pixel
/// must equal the hard reference (within 1 in 255, the sRGB rounding); on them it must lie
/// between its band's colour and its neighbour's, and equal the reference of the soft edge
/// (`reference::shade_soft` with `reference::edge_widths`, which recomputes the GPU's
/// derivatives from the readback) within 2 in 255.
fn compare(renderer: &mut Renderer, camera: &gongbi::Camera, band: f32) -> [usize; 16] {
    compare_edges(renderer, camera, band).0
}

/// [`compare`], and how many pixels lie on a soft band edge.
fn compare_edges(
    renderer: &mut Renderer,
    camera: &gongbi::Camera,
    band: f32,
) -> ([usize; 16], usize) {
    let image = renderer.render(camera).expect("render");
    let gbuffer = renderer.read_gbuffer().expect("gbuffer");
    let shaded = renderer.read_shaded().expect("shaded");
    let inputs = renderer.shading_inputs(camera);
    let lens = renderer.edge_params(camera).lens;
    let widths = reference::edge_widths(&inputs, &gbuffer, lens);
    let mut levels = [0usize; 16];
    let (mut geometry, mut near_threshold, mut on_edge) = (0, 0, 0);
    for (i, pixel) in image.pixels().enumerate() {
        let Some(texel) = ShadingTexel::of(&gbuffer, i, lens) else {
            assert_eq!(shaded[i][3], -1.0, "pixel {i}: background must have level -1");
            continue;
        };
        geometry += 1;
        let (level, hard) = reference::shade(&inputs, &texel);
        let (_, soft) = reference::shade_soft(&inputs, &texel, widths[i]);
        let gpu_level = shaded[i][3] as usize;
        if gpu_level != level {
            let e = reference::exposure(&inputs, &texel);
            let steps = inputs.steps_of(texel.material);
            let close = inputs.style.step_input == StepInput::Lit
                && steps.thresholds.iter().any(|t| (e - t).abs() < band);
            assert!(close, "pixel {i}: GPU level {gpu_level}, reference {level} ({texel:?})");
            near_threshold += 1;
            continue;
        }
        levels[level] += 1;
        let close = |expected: [u8; 3], tolerance: i32| {
            (0..3).all(|c| (pixel[c] as i32 - expected[c] as i32).abs() <= tolerance)
        };
        if soft == hard {
            let expected = linear_to_srgb8(hard);
            assert!(close(expected, 1), "pixel {i}: GPU {pixel:?}, reference {expected:?}");
            continue;
        }
        on_edge += 1;
        // Between this band's colour and a neighbour's.
        let steps = inputs.steps_of(texel.material);
        let unstepped = reference::unstepped(&inputs, &texel);
        let scale = |k: f32| linear_to_srgb8(unstepped * k);
        let neighbours = [level.saturating_sub(1), (level + 1).min(steps.levels.len() - 1)];
        let between = neighbours.iter().any(|&n| {
            let (a, b) = (scale(steps.levels[level]), scale(steps.levels[n]));
            (0..3).all(|c| {
                let (lo, hi) = (a[c].min(b[c]) as i32 - 1, a[c].max(b[c]) as i32 + 1);
                (lo..=hi).contains(&(pixel[c] as i32))
            })
        });
        assert!(between, "pixel {i} on a band edge: GPU {pixel:?} not between its levels");
        let expected = linear_to_srgb8(soft);
        assert!(
            close(expected, 2),
            "pixel {i} on a band edge: GPU {pixel:?}, reference {expected:?}"
        );
    }
    assert!(geometry > 0, "nothing was drawn");
    assert!(near_threshold * 1000 <= geometry, "{near_threshold} of {geometry} pixels off");
    common::assert_silent(&renderer.context().validation());
    (levels, on_edge)
}

#[test]
fn ramp_steps_match_the_reference_for_every_byte_in_both_step_inputs() {
    let ctx = common::context();
    let (scene, camera) = ramp_scene();
    for style in [shading_only(Style::paper()), shading_only(Style::gongbi())] {
        let mut renderer = common::renderer(&ctx, &scene, RAMP_W, RAMP_H, style.clone());
        let levels = compare(&mut renderer, &camera, 1e-5);
        assert!(levels[..5].iter().all(|&n| n > 0), "{:?}: levels {levels:?}", style.step_input);

        // k_a is stored exactly: every column holds its texel's byte, and the level is k_s of
        // the byte itself, not just of the readback.
        let gbuffer = renderer.read_gbuffer().unwrap();
        let shaded = renderer.read_shaded().unwrap();
        for y in 0..RAMP_H as usize {
            for x in 0..RAMP_W as usize {
                let i = y * RAMP_W as usize + x;
                let byte = x as f32 / 255.0;
                let k_a = gbuffer.surface[i][1];
                assert!((k_a - byte).abs() <= 1e-6, "column {x}: k_a {k_a}, texel {byte}");
                if style.step_input == StepInput::Reflectance {
                    assert_eq!(shaded[i][3] as usize, style.steps.index(byte), "column {x}");
                }
            }
        }
    }
}

/// A terracotta sphere under the default lights, and a camera in front of it.
fn lit_sphere() -> (Scene, gongbi::Camera) {
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    let material = Material { diffuse: [0.6, 0.3, 0.2], ..Material::default() };
    let scene = common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        material,
        Lights::default(),
    );
    (scene, common::front_camera(4.0, 35.0))
}

#[test]
fn lit_sphere_matches_the_reference_and_shows_all_five_levels() {
    let ctx = common::context();
    let (scene, camera) = lit_sphere();
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, shading_only(Style::gongbi()));
    let levels = compare(&mut renderer, &camera, 1e-4);
    assert!(levels[..5].iter().all(|&n| n > 20), "levels {levels:?}");

    let mut renderer = common::renderer(&ctx, &scene, 160, 120, shading_only(Style::paper()));
    compare(&mut renderer, &camera, 1e-4);
}

#[test]
fn custom_step_lists_are_used() {
    let ctx = common::context();
    let (scene, camera) = ramp_scene();
    let mut style = shading_only(Style::paper());
    style.steps = gongbi::style::StepFunction {
        thresholds: vec![0.25, 0.5],
        levels: vec![0.2, 0.5, 0.9],
        feather: 0.0,
    };
    let mut renderer = common::renderer(&ctx, &scene, RAMP_W, RAMP_H, style);
    let levels = compare(&mut renderer, &camera, 1e-5);
    assert!(
        levels[..3].iter().all(|&n| n > 0) && levels[3..].iter().all(|&n| n == 0),
        "{levels:?}"
    );
}

#[test]
fn default_scene_shows_all_five_levels() {
    let ctx = common::context();
    let (scene, _) = gongbi::default_scene::load().expect("default scene");
    let bounds = scene.bounds().unwrap();
    let camera = gongbi::Camera::framing(&bounds, 16.0 / 9.0);
    let mut renderer = common::renderer(&ctx, &scene, 320, 180, shading_only(Style::gongbi()));
    let levels = compare(&mut renderer, &camera, 1e-4);
    assert!(levels[..5].iter().all(|&n| n >= 50), "levels {levels:?}");
}

/// Vertex colours reach the G-buffer: an OBJ quad with red, green, blue and white corners and
/// no material paints c_d as the colours interpolated (in sRGB, as the vertex attribute is).
#[test]
fn vertex_colours_are_the_diffuse_colour() {
    let obj = "v -1 -1 0 1 0 0\nv 1 -1 0 0 1 0\nv 1 1 0 0 0 1\nv -1 1 0 1 1 1\nf 1 2 3 4\n";
    let (scene, _) = gongbi::obj::load_obj_from_memory("colours.obj", obj.as_bytes(), |_| None)
        .expect("the quad loads");
    let ctx = common::context();
    let camera = common::front_camera(4.0, 40.0);
    let mut renderer = common::renderer(&ctx, &scene, 32, 32, gongbi::Style::gongbi());
    renderer.render(&camera).unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let mut covered = 0;
    for (i, albedo) in g.albedo.iter().enumerate() {
        if g.surface[i][0] <= 0.0 {
            continue;
        }
        covered += 1;
        let srgb = albedo.map(gongbi::reference::linear_to_srgb);
        // Red falls from the left edge, green rises to the bottom right, blue to the top right.
        assert!(srgb.iter().take(3).all(|c| (0.0..=1.0).contains(c)), "pixel {i}: {srgb:?}");
    }
    let at = |x: u32, y: u32| g.albedo[(y * g.width + x) as usize];
    // Near the bottom-left corner (screen y down): mostly red; bottom right: green; top
    // right: blue; top left: white.
    let corners = [(9, 22, 0), (22, 22, 1), (22, 9, 2)];
    for (x, y, channel) in corners {
        let c = at(x, y);
        let strongest = (0..3).max_by(|&a, &b| c[a].total_cmp(&c[b])).unwrap();
        assert_eq!(strongest, channel, "({x}, {y}): {c:?}");
    }
    assert!(at(9, 9).iter().take(3).all(|&c| c > 0.5), "top left: {:?}", at(9, 9));
    assert!(covered > 100, "the quad covers {covered} pixels");
    common::assert_silent(&ctx.validation());
}

/// A style's light rig lights the frame in place of the scene's lights: in view space it turns
/// with the camera, in world space it is the scene's lights by another name, and without it
/// the scene's lights are back.
#[test]
fn a_style_rig_lights_the_frame_in_place_of_the_scenes() {
    use gongbi::style::{LightSpace, StyleLight, StyleLights};
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    let material = Material { diffuse: [0.6, 0.3, 0.2], ..Material::default() };
    let mesh = shapes::mesh("sphere", &sphere, 0).unwrap();
    let scene = common::one_mesh_scene(mesh, material, Lights::default());
    // From the right of the picture, whatever the camera: here one looking down from the
    // upper left, so that the view and world axes differ.
    let camera =
        gongbi::Camera { eye: Vec3::new(-2.5, 2.0, 2.5), ..common::front_camera(4.0, 35.0) };
    let rig = StyleLights {
        space: LightSpace::View,
        directional: vec![StyleLight {
            direction: [2.0, 0.4, 1.2],
            color: [1.0, 0.8, 0.6],
            ..StyleLight::default()
        }],
        ..StyleLights::default()
    };
    let plain = shading_only(Style::gongbi());
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, plain.clone());
    let scene_lit = renderer.render(&camera).unwrap();
    renderer.set_style(Style { lights: Some(rig.clone()), ..plain.clone() }).unwrap();

    // The shading pass sees the rig's direction in view space and its colour decoded to linear.
    let inputs = renderer.shading_inputs(&camera);
    let light = &inputs.lights[0];
    let expected = Vec3::new(2.0, 0.4, 1.2).normalize();
    assert!(light.direction.distance(expected) < 1e-5, "{:?}", light.direction);
    let linear = [1.0, 0.8, 0.6].map(reference::srgb_to_linear);
    assert_eq!(light.color, Vec3::from(linear));
    let levels = compare(&mut renderer, &camera, 1e-4);
    assert!(levels[..5].iter().all(|&n| n > 20), "levels {levels:?}");
    // Lit from the right: the brightest band's pixels lie right of the centre.
    let shaded = renderer.read_shaded().unwrap();
    let top = shaded.iter().map(|t| t[3]).fold(f32::MIN, f32::max);
    let columns: Vec<f32> =
        (0..shaded.len()).filter(|&i| shaded[i][3] == top).map(|i| (i % 160) as f32).collect();
    let mean = columns.iter().sum::<f32>() / columns.len() as f32;
    assert!(mean > 95.0, "the brightest band is centred on column {mean}");

    // In world space the rig is the scene's lights: set those, drop the rig, same frame.
    let world = StyleLights { space: LightSpace::World, ..rig.clone() };
    renderer.set_style(Style { lights: Some(world.clone()), ..plain.clone() }).unwrap();
    let from_rig = renderer.render(&camera).unwrap();
    renderer.set_lights(&world.to_lights(&camera)).unwrap();
    renderer.set_style(plain.clone()).unwrap();
    assert!(renderer.render(&camera).unwrap() == from_rig, "world rig != the same scene lights");
    // And with the scene's own lights back, the first frame again.
    renderer.set_lights(&Lights::default()).unwrap();
    assert!(renderer.render(&camera).unwrap() == scene_lit, "the scene's lights did not return");
    common::assert_silent(&ctx.validation());
}

/// Point lights (SPEC §3's optional kind): the GPU matches the reference with the direction to
/// the light taken per pixel; a far one lights like a directional light from its side, a near
/// one turns the bands round it; one of zero intensity changes nothing; too many or a
/// non-finite one are errors.
#[test]
fn point_lights_match_the_reference_and_turn_the_bands_round_them() {
    use gongbi::scene::PointLight;
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    let material = Material { diffuse: [0.6, 0.3, 0.2], ..Material::default() };
    let mesh = shapes::mesh("sphere", &sphere, 0).unwrap();
    let side = Vec3::new(1.0, 0.6, 0.8).normalize();
    let ambient = AmbientLight { intensity: 0.12, color: [1.0; 3] };
    let intensity = 0.92 * std::f32::consts::PI;
    let directional = Lights {
        ambient,
        directional: vec![DirectionalLight { direction: side.into(), intensity, color: [1.0; 3] }],
        point: Vec::new(),
    };
    let point_at = |position: Vec3| Lights {
        ambient,
        directional: Vec::new(),
        point: vec![PointLight { position: position.into(), intensity, color: [1.0; 3] }],
    };
    let scene = common::one_mesh_scene(mesh, material, directional.clone());
    let camera = common::front_camera(4.0, 35.0);
    let style = shading_only(Style::gongbi());
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, style.clone());
    let levels_of = |renderer: &mut Renderer| {
        let levels = compare(renderer, &camera, 1e-4);
        let shaded = renderer.read_shaded().unwrap();
        (levels, shaded.iter().map(|t| t[3]).collect::<Vec<f32>>())
    };
    let (_, by_direction) = levels_of(&mut renderer);

    // Far away on the same side: the direction hardly turns across the sphere.
    renderer.set_lights(&point_at(side * 1e4)).unwrap();
    let (levels, far) = levels_of(&mut renderer);
    assert!(levels[..5].iter().all(|&n| n > 20), "levels {levels:?}");
    let differ = |a: &[f32], b: &[f32]| a.iter().zip(b).filter(|(x, y)| x != y).count();
    assert!(differ(&far, &by_direction) <= 5, "{} pixels differ", differ(&far, &by_direction));

    // Near, at 1.5 radii from the centre: the lit cap shrinks towards the light.
    renderer.set_lights(&point_at(side * 1.5)).unwrap();
    let (_, near) = levels_of(&mut renderer);
    let brightest = |levels: &[f32]| levels.iter().filter(|&&l| l == 4.0).count();
    let (near_top, far_top) = (brightest(&near), brightest(&far));
    assert!(near_top * 2 < far_top, "brightest band: near {near_top} px, far {far_top} px");

    // Three point lights, the first dark, one coloured behind the sphere: the variant that
    // sums four slots, still the reference's frame.
    let mut three = point_at(side * 1.5);
    three.point.insert(0, PointLight { intensity: 0.0, ..three.point[0] });
    let behind =
        PointLight { position: (-side * 3.0).into(), intensity: 1.0, color: [0.5, 0.7, 1.0] };
    three.point.push(behind);
    renderer.set_lights(&three).unwrap();
    let (_, with_three) = levels_of(&mut renderer);
    assert!(differ(&with_three, &near) > 0, "the lights behind changed nothing");

    // A point light of zero intensity beside the directional light: the same frame, and the
    // variant without point lights.
    let before = renderer.render(&camera).unwrap();
    let mut dark = point_at(side * 1.5);
    dark.point[0].intensity = 0.0;
    dark.directional = directional.directional.clone();
    renderer.set_lights(&directional).unwrap();
    let plain = renderer.render(&camera).unwrap();
    renderer.set_lights(&dark).unwrap();
    assert!(renderer.render(&camera).unwrap() == plain, "a dark point light changed the frame");
    assert!(before != plain);

    let mut five = point_at(side);
    five.point = vec![five.point[0]; 5];
    let message = renderer.set_lights(&five).unwrap_err().to_string();
    assert!(message.contains("5 point lights (at most 4)"), "{message}");
    let message = renderer.set_lights(&point_at(Vec3::NAN)).unwrap_err().to_string();
    assert!(message.contains("lights.point[0]"), "{message}");
    common::assert_silent(&ctx.validation());
}

/// Band edges are anti-aliased over about one pixel at every output size (the step input's
/// change across a pixel), and `steps.feather` widens them; both match the reference.
#[test]
fn band_edges_are_about_a_pixel_wide_at_every_size_and_feathered_wider() {
    let ctx = common::context();
    let (scene, camera) = lit_sphere();
    let edge_share = |feather: f32, w: u32, h: u32| {
        let mut style = shading_only(Style::gongbi());
        style.steps.feather = feather;
        let mut renderer = common::renderer(&ctx, &scene, w, h, style);
        let (_, on_edge) = compare_edges(&mut renderer, &camera, 1e-4);
        let bands: Vec<Option<u32>> = renderer
            .read_shaded()
            .unwrap()
            .iter()
            .map(|t| (t[3] >= 0.0).then_some(t[3] as u32))
            .collect();
        let quality = gongbi::bands::band_quality(&bands, w as usize, h as usize);
        on_edge as f64 / quality.boundary_px as f64
    };
    for (w, h) in [(160, 120), (480, 360)] {
        let share = edge_share(0.0, w, h);
        assert!((0.7..2.5).contains(&share), "{w}x{h}: {share} soft pixels per boundary pixel");
    }
    let feathered = edge_share(0.1, 160, 120);
    assert!(feathered > 3.0, "feather 0.1: {feathered} soft pixels per boundary pixel");
}

/// The shading pass is specialised for what a frame has (its directional and point lights,
/// its step levels): each change of those still gives the reference's frame, so no variant
/// sums too few lights or levels.
#[test]
fn each_count_of_lights_and_levels_matches_the_reference() {
    use gongbi::scene::PointLight;
    let ctx = common::context();
    let (scene, camera) = lit_sphere();
    let ambient = AmbientLight { intensity: 0.1, color: [1.0; 3] };
    let light = |direction: [f32; 3], share: f32| DirectionalLight {
        direction,
        intensity: share * std::f32::consts::PI,
        color: [1.0; 3],
    };
    // Three directional lights, the middle one dark, from three sides.
    let three = Lights {
        ambient,
        directional: vec![
            light([1.0, 0.2, 0.8], 0.4),
            light([0.0, 1.0, 0.0], 0.0),
            light([-0.8, -0.3, 0.6], 0.5),
        ],
        point: Vec::new(),
    };
    let mut style = shading_only(Style::gongbi());
    style.steps = gongbi::style::StepFunction {
        thresholds: vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
        levels: vec![0.3, 0.38, 0.46, 0.54, 0.62, 0.7, 0.78, 0.86, 0.94],
        feather: 0.0,
    };
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, style.clone());
    renderer.set_lights(&three).unwrap();
    let levels = compare(&mut renderer, &camera, 1e-4);
    // Bands past the fifth: thresholds from the second group of four.
    assert!(levels[5..9].iter().filter(|&&n| n > 0).count() >= 2, "levels {levels:?}");
    // The last light alone: a frame of one slot.
    let last = Lights { directional: vec![three.directional[2]], ..three.clone() };
    renderer.set_lights(&last).unwrap();
    compare(&mut renderer, &camera, 1e-4);
    // No directional light, a point light: none summed but the point's.
    let point = Lights {
        directional: Vec::new(),
        point: vec![PointLight { position: [2.0, 1.0, 3.0], intensity: 8.0, color: [1.0; 3] }],
        ..three.clone()
    };
    renderer.set_lights(&point).unwrap();
    compare(&mut renderer, &camera, 1e-4);
    // Two levels, then the three lights again with them.
    style.steps = gongbi::style::StepFunction {
        thresholds: vec![0.45],
        levels: vec![0.4, 0.9],
        feather: 0.0,
    };
    renderer.set_style(style).unwrap();
    let levels = compare(&mut renderer, &camera, 1e-4);
    assert!(levels[0] > 0 && levels[1] > 0 && levels[2..].iter().all(|&n| n == 0), "{levels:?}");
    renderer.set_lights(&three).unwrap();
    compare(&mut renderer, &camera, 1e-4);
    common::assert_silent(&ctx.validation());
}

#[test]
fn orthographic_views_match_the_reference_with_point_and_directional_lights() {
    use gongbi::scene::PointLight;
    let ctx = common::context();
    let (mut scene, camera) = lit_sphere();
    let camera = camera.orthographic();
    assert!(camera.is_orthographic());
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, shading_only(Style::gongbi()));
    let levels = compare(&mut renderer, &camera, 1e-4);
    assert!(levels[..5].iter().all(|&n| n > 20), "levels {levels:?}");
    // A point light near the sphere: the surface points the shading pass rebuilds from the
    // depth are the parallel view's.
    let side = Vec3::new(1.0, 0.6, 0.8).normalize();
    let intensity = 0.92 * std::f32::consts::PI;
    scene.lights.point =
        vec![PointLight { position: (side * 1.5).into(), intensity, color: [1.0; 3] }];
    scene.lights.directional.clear();
    renderer.set_lights(&scene.lights).unwrap();
    compare(&mut renderer, &camera, 1e-4);
    let mut renderer = common::renderer(&ctx, &scene, 160, 120, shading_only(Style::paper()));
    compare(&mut renderer, &camera, 1e-4);
    common::assert_silent(&ctx.validation());
}
