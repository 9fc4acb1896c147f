//! Painted, not lit (SPEC §5): in the `gongbi` preset the tone comes from the form, not from
//! the light (mirroring the key light barely moves it; the paper preset's lit formula moves a
//! lot), the wash reaches in proportion to the form, and what a model leaves unpainted is
//! shell white, lighter than the silk, while the colours a model has are kept.

mod common;

use glam::Vec3;
use gongbi::scene::{Lights, Material, Scene};
use gongbi::style::{StyleLight, StyleLights};
use gongbi::{shapes, Camera, Style, View};

/// Rec. 709 luminance of an sRGB pixel, in bytes.
fn luminance(p: &image::Rgba<u8>) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

/// `style` lit by the default key light from the upper left (view space), or by its mirror
/// image (x → −x).
fn lit(mut style: Style, mirrored: bool) -> Style {
    let key = StyleLight::default();
    let [x, y, z] = key.direction;
    let direction = [if mirrored { -x } else { x }, y, z];
    style.lights = Some(StyleLights {
        directional: vec![StyleLight { direction, ..key }],
        ..Default::default()
    });
    style
}

/// The model's pixels at least `inset` px inside its outline (the G-buffer's coverage, eroded).
fn inside(geometry: &[bool], w: u32, h: u32, inset: i32) -> Vec<bool> {
    let at = |x: i32, y: i32| {
        x >= 0
            && y >= 0
            && x < w as i32
            && y < h as i32
            && geometry[(y as u32 * w + x as u32) as usize]
    };
    (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as i32, (i / w) as i32);
            (-inset..=inset).all(|dy| {
                (-inset..=inset).all(|dx| dx * dx + dy * dy > inset * inset || at(x + dx, y + dy))
            })
        })
        .collect()
}

/// Renders `scene` seen by `camera` in `style`: the frame and the G-buffer's coverage.
fn render(
    scene: &Scene,
    camera: &Camera,
    style: Style,
    (w, h): (u32, u32),
) -> (image::RgbaImage, Vec<bool>) {
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, scene, w, h, style);
    renderer.set_view(View::Final).unwrap();
    let image = renderer.render(camera).unwrap();
    let geometry = renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0] > 0.0).collect();
    common::assert_silent(&ctx.validation());
    (image, geometry)
}

/// The mean change of luminance, in bytes, 8 px (at 1080 p) inside the model, between the
/// frames lit by the key light and by its mirror image.
fn mirrored_light_change(scene: &Scene, camera: &Camera, style: &Style, size: (u32, u32)) -> f32 {
    let (key, geometry) = render(scene, camera, lit(style.clone(), false), size);
    let (mirrored, _) = render(scene, camera, lit(style.clone(), true), size);
    let inset = (8.0 * size.1 as f32 / 1080.0).ceil() as i32;
    let inside = inside(&geometry, size.0, size.1, inset);
    let changes: Vec<f32> = key
        .pixels()
        .zip(mirrored.pixels())
        .zip(&inside)
        .filter(|(_, &i)| i)
        .map(|((a, b), _)| (luminance(a) - luminance(b)).abs())
        .collect();
    assert!(changes.len() > 1000, "too few pixels inside the model: {}", changes.len());
    changes.iter().sum::<f32>() / changes.len() as f32
}

/// A sphere of radius 1 at the origin in `material`.
fn sphere(material: Material) -> Scene {
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    common::one_mesh_scene(shapes::mesh("sphere", &sphere, 0).unwrap(), material, Lights::default())
}

#[test]
fn mirroring_the_key_light_barely_moves_the_painted_tone() {
    // A pale sphere (unpainted: shell white in gongbi) and the built-in scene, whose vase,
    // leaf, bud and stand have colours of their own. 1080 p measures (scripts/painted-tone.py):
    // the bunny 3.1/255 (13 before), the built-in scene 1.6; the paper preset 37 on the bunny.
    let size = (480, 270);
    let ball = sphere(Material::unpainted());
    let camera = common::front_camera(4.0, 40.0);
    let (built_in, _) = gongbi::default_scene::load().unwrap();
    let framed = Camera::framing_scene(&built_in, 480.0 / 270.0).unwrap();
    for (what, scene, camera) in
        [("sphere", &ball, &camera), ("built-in scene", &built_in, &framed)]
    {
        let painted = mirrored_light_change(scene, camera, &Style::gongbi(), size);
        let lit = mirrored_light_change(scene, camera, &Style::paper(), size);
        println!("{what}: mirrored light moves gongbi by {painted:.2}/255, paper by {lit:.2}/255");
        assert!(painted <= 4.0, "{what}: gongbi's tone follows the light: {painted:.2}/255");
        // The measure sees light: the paper preset's formula 15 is lit.
        assert!(lit > 3.0 * painted.max(1.0), "{what}: paper {lit:.2}/255");
    }
}

#[test]
fn an_unpainted_mesh_is_shell_white_and_a_painted_one_keeps_its_colour() {
    let size = (480, 270);
    let camera = common::front_camera(4.0, 40.0);
    let mean = |image: &image::RgbaImage, mask: &[bool]| {
        let (sum, n) = image
            .pixels()
            .zip(mask)
            .filter(|(_, &m)| m)
            .fold((0.0, 0), |(s, n), (p, _)| (s + luminance(p), n + 1));
        sum / n as f32
    };
    let (white, geometry) = render(&sphere(Material::unpainted()), &camera, Style::gongbi(), size);
    let model = inside(&geometry, size.0, size.1, 0);
    let silk: Vec<bool> =
        inside(&geometry.iter().map(|g| !g).collect::<Vec<_>>(), size.0, size.1, 4);
    let (body, ground) = (mean(&white, &model), mean(&white, &silk));
    println!("unpainted sphere: {body:.1} against the silk's {ground:.1}");
    assert!(
        body > ground + 2.0,
        "shell white is not lighter than the silk: {body:.1}, {ground:.1}"
    );
    // Pale washes at the contours: the rim, 2 to 4 px inside the outline, is darker than the
    // middle, yet still a light grey, not the depth a colour takes.
    let rim: Vec<bool> = inside(&geometry, size.0, size.1, 2)
        .iter()
        .zip(inside(&geometry, size.0, size.1, 4))
        .map(|(a, b)| *a && !b)
        .collect();
    let middle = inside(&geometry, size.0, size.1, 40);
    let (rim, middle) = (mean(&white, &rim), mean(&white, &middle));
    println!("its rim {rim:.1}, its middle {middle:.1}");
    assert!(rim < middle - 8.0 && rim > 150.0, "rim {rim:.1}, middle {middle:.1}");

    // The paper preset keeps the loader's grey; a colour the model has is kept in gongbi.
    let (grey, _) = render(&sphere(Material::unpainted()), &camera, Style::paper(), size);
    let grey = mean(&grey, &inside(&geometry, size.0, size.1, 4));
    assert!(grey < body - 20.0, "paper's unpainted sphere {grey:.1} against gongbi's {body:.1}");
    let red = Material { diffuse: [0.6, 0.1, 0.05], ..Material::default() };
    let (coloured, _) = render(&sphere(red), &camera, Style::gongbi(), size);
    let middle = inside(&geometry, size.0, size.1, 40);
    let (n, rgb) = coloured
        .pixels()
        .zip(&middle)
        .filter(|(_, &m)| m)
        .fold((0.0, [0.0f32; 3]), |(n, s), (p, _)| {
            (n + 1.0, [s[0] + p[0] as f32, s[1] + p[1] as f32, s[2] + p[2] as f32])
        });
    let rgb = rgb.map(|c| c / n);
    println!("painted red sphere: {rgb:?}");
    assert!(rgb[0] > rgb[1] + 60.0 && rgb[1] >= rgb[2] - 2.0, "the colour was replaced: {rgb:?}");
}

/// The wash's darkening along the row through a sphere's centre, from its left outline
/// inwards: the distance in px from the outline at which it falls to a fifth of its depth
/// just inside the ink (with the curve 1.5, at about 0.66 of the reach).
fn half_reach(style: &Style, radius_px: f32, (w, h): (u32, u32)) -> f32 {
    // The sphere fills `radius_px` at the frame's centre: a camera at distance 4 sees
    // tan(fov / 2) · 4 world units over h / 2 px.
    let material = Material { diffuse: [0.5, 0.5, 0.5], ..Material::default() };
    let ball = sphere(material);
    let half_height = 1.0 / (radius_px / (h as f32 / 2.0));
    let fov = 2.0 * (half_height / 4.0f32).atan().to_degrees();
    let camera = common::front_camera(4.0, fov);
    let flat_style =
        Style { wash: gongbi::style::Wash { enabled: false, ..style.wash }, ..style.clone() };
    let (washed, geometry) = render(&ball, &camera, style.clone(), (w, h));
    let (flat, _) = render(&ball, &camera, flat_style, (w, h));
    let y = h / 2;
    let left = (0..w).find(|&x| geometry[(y * w + x) as usize]).expect("the sphere");
    // Past the ink and the water line.
    let start = left + 4;
    let depth = |x: u32| 1.0 - luminance(washed.get_pixel(x, y)) / luminance(flat.get_pixel(x, y));
    let at_line = depth(start);
    assert!(at_line > 0.1, "no wash at the line: {at_line}");
    let fifth = (start..w / 2).find(|&x| depth(x) < 0.2 * at_line).expect("the wash fades");
    (fifth - left) as f32
}

#[test]
fn the_wash_reaches_in_proportion_to_the_form() {
    let size = (640, 360);
    let mut style = Style::gongbi();
    style.silk.enabled = false;
    style.water_line.enabled = false;
    for line in [&mut style.lines.suggestive, &mut style.lines.ridge, &mut style.lines.valley] {
        line.enabled = false;
    }
    // The cap out of the way: 128 px at 1080 p is 42.7 px here.
    style.wash.distance = 128.0;
    style.wash.share = 0.3;
    let (small, large) = (half_reach(&style, 30.0, size), half_reach(&style, 60.0, size));
    println!("by the form: a fifth of the wash's depth {small} px in from the outline of a sphere of radius 30 px, {large} px in one of 60");
    // Twice the size, twice the reach (within 15 %: the ink's width and the pixel grid).
    let ratio = large / small;
    assert!((1.7..=2.3).contains(&ratio), "{small} px and {large} px: {ratio:.2}");
    // A fixed reach does not scale: the measure tells them apart.
    style.wash.share = 0.0;
    style.wash.distance = 40.0;
    let (small, large) = (half_reach(&style, 30.0, size), half_reach(&style, 60.0, size));
    println!("fixed: {small} px and {large} px");
    assert!(large / small < 1.3, "a fixed reach scaled: {small} px, {large} px");
}
