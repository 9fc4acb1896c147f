//! The painting's layers (SPEC §5): the distance field to the ink lines against an exact
//! brute-force distance, the 分染 wash and the 留水线 water line.

mod common;

use glam::Vec3;
use gongbi::scene::{Lights, Material, Scene};
use gongbi::{shapes, Camera, Style, View};

fn camera() -> Camera {
    let eye = Vec3::new(0.0, 0.0, 4.0);
    Camera {
        eye,
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.4,
        far: 40.0,
        projection: Default::default(),
    }
}

/// Two camera-facing quads of the same colour, side by side in two materials (a boundary line
/// down the middle), and a sphere in front of the left one.
fn scene() -> Scene {
    let left = shapes::quad(
        Vec3::new(-3.0, -3.0, 0.0),
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(0.0, 6.0, 0.0),
    );
    let right =
        shapes::quad(Vec3::new(0.0, -3.0, 0.0), Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.0, 6.0, 0.0));
    let sphere = shapes::uv_sphere(Vec3::new(-0.9, 0.3, 0.6), 0.45, 32, 16);
    let material = |name: &str| Material {
        name: name.into(),
        diffuse: [0.6, 0.35, 0.3],
        ..Material::default()
    };
    Scene {
        meshes: vec![
            shapes::mesh("left", &left, 0).unwrap(),
            shapes::mesh("right", &right, 1).unwrap(),
            shapes::mesh("sphere", &sphere, 0).unwrap(),
        ],
        materials: vec![material("a"), material("b")],
        textures: Vec::new(),
        lights: Lights::default(),
    }
}

/// The exact distance from each pixel to the nearest pixel that seeds the wash
/// (`reference::wash_seed`), by brute force: every line pixel of the rows outwards from the
/// pixel's, until a row is farther than the nearest found.
fn brute_force(flags: &[u32], w: u32) -> Vec<f32> {
    let h = flags.len() as i64 / w as i64;
    let mut rows = vec![Vec::new(); h as usize];
    for i in (0..flags.len()).filter(|&i| gongbi::reference::wash_seed(flags[i])) {
        rows[i / w as usize].push((i % w as usize) as i64);
    }
    (0..flags.len())
        .map(|i| {
            let (x, y) = ((i % w as usize) as i64, (i / w as usize) as i64);
            let mut best = i64::MAX;
            for k in 0..h {
                if k * k >= best {
                    break;
                }
                for row in [y - k, y + k].into_iter().filter(|r| (0..h).contains(r)) {
                    for lx in &rows[row as usize] {
                        best = best.min((lx - x).pow(2) + k * k);
                    }
                }
            }
            if best == i64::MAX {
                f32::MAX
            } else {
                (best as f32).sqrt()
            }
        })
        .collect()
}

#[test]
fn the_distance_field_is_exact_near_the_lines_and_close_beyond() {
    let ctx = common::context();
    let (w, h) = (576, 432);
    let mut style = Style::gongbi();
    style.wash.distance = 64.0; // 25.6 px here
    style.wash.share = 0.0; // a fixed reach: the field reaches the wash's distance
                            // The widest water line (0.4 · 4 · 2 px past the ink): the widest exact window.
    style.water_line.width = 4.0;
    style.water_line.variation = 1.0;
    let radius = gongbi::passes::composite::water_radius(&style, h);
    assert_eq!(radius, gongbi::shaders::shared::MAX_WATER_RADIUS);
    let mut renderer = common::renderer(&ctx, &scene(), w, h, style.clone());
    renderer.render(&camera()).unwrap();
    let flags = renderer.read_edges().unwrap();
    let mask = renderer.read_line_mask().unwrap();
    let nearest = renderer.read_nearest_lines().unwrap();
    assert!(flags.iter().filter(|f| **f != 0).count() > 100, "the scene has lines");
    // The mask is the wash's lines, pixel for pixel.
    for (i, (&bits, &line)) in flags.iter().zip(&mask).enumerate() {
        let what = format!("pixel ({}, {}), flags {bits:#x}", i as u32 % w, i as u32 / w);
        assert_eq!(line, gongbi::reference::wash_seed(bits), "{what}");
    }
    let exact = brute_force(&flags, w);
    let measured = gongbi::reference::line_distances(&mask, &nearest, w, h, Some(radius));
    let reach = style.distance_reach(h);
    let (mut checked, mut exact_hits, mut worst, mut total) = (0, 0, 0f32, 0f32);
    for i in 0..flags.len() {
        if exact[i] > reach {
            continue;
        }
        checked += 1;
        let (x, y) = (i as u32 % w, i as u32 / w);
        let Some((sx, sy)) = nearest[i] else {
            panic!("pixel ({x}, {y}) at {} px has no seed", exact[i])
        };
        assert!(mask[(sy * w + sx) as usize], "pixel ({x}, {y}): its seed carries no line");
        let error = measured[i] - exact[i];
        assert!(error >= -1e-4, "pixel ({x}, {y}): closer than exact?");
        if exact[i] <= radius as f32 {
            // Within the water line's window the distance is exact.
            assert!(error < 1e-4, "pixel ({x}, {y}): {} px, exact {}", measured[i], exact[i]);
        }
        worst = worst.max(error);
        total += error;
        exact_hits += (error < 1e-4) as usize;
    }
    let mean = total / checked as f32;
    eprintln!(
        "{checked} pixels within reach, {exact_hits} exact, mean error {mean} px, worst {worst} px"
    );
    // The seed is the line pixel nearest the block's centre c, at most 1.5√2 px from the
    // pixel p: |p − seed| ≤ |p − c| + |c − nearest to p| ≤ exact + 2 · 1.5√2.
    assert!(worst <= 3.0 * 2f32.sqrt() + 1e-3, "worst error {worst} px");
    assert!(mean <= 0.25, "mean error {mean} px");

    // The composite measures the same distances: the distance view shows them, black at the
    // line, white at twice the wash's reach (a byte is a fifth of a pixel here).
    renderer.set_view(View::Distance).unwrap();
    let image = renderer.render(&camera()).unwrap();
    let white = 2.0 * style.wash.distance * h as f32 / 1080.0;
    for (i, pixel) in image.pixels().enumerate() {
        let expected = (measured[i] / white).min(1.0) * 255.0;
        let what = format!("pixel ({}, {})", i as u32 % w, i as u32 / w);
        assert!((pixel[0] as f32 - expected).abs() <= 1.0, "{what}: {pixel:?}, {expected}");
    }
    common::assert_silent(&ctx.validation());
}

/// The painting of `scene()` with only the layer under test, and the exact line distances.
fn paint(style: Style, w: u32, h: u32) -> (image::RgbaImage, Vec<f32>, Vec<bool>) {
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &scene(), w, h, style);
    renderer.set_view(View::Final).unwrap();
    let image = renderer.render(&camera()).unwrap();
    let flags = renderer.read_edges().unwrap();
    let geometry = renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0] > 0.0).collect();
    common::assert_silent(&ctx.validation());
    (image, brute_force(&flags, w), geometry)
}

fn bare() -> Style {
    let mut style = Style::gongbi();
    style.silk.enabled = false;
    style.wash.enabled = false;
    style.water_line.enabled = false;
    for line in [&mut style.lines.silhouette, &mut style.lines.crease, &mut style.lines.material] {
        line.enabled = false;
    }
    for line in [&mut style.lines.suggestive, &mut style.lines.ridge, &mut style.lines.valley] {
        line.enabled = false;
    }
    style
}

#[test]
fn the_wash_darkens_monotonically_towards_the_line() {
    let (w, h) = (216, 216);
    let mut style = bare();
    style.wash = gongbi::style::Wash {
        enabled: true,
        distance: 40.0,
        strength: 0.5,
        curve: 1.5,
        share: 0.0,
    };
    let (washed, distance, geometry) = paint(style, w, h);
    let (flat, _, _) = paint(bare(), w, h);
    // Along the row through the lower half (the flat quads only), from the boundary line in
    // the middle outwards: the washed colour is darker than the flat one within reach, never
    // lighter as the distance shrinks, and equal to it beyond.
    let reach = 40.0 * h as f32 / 1080.0;
    let y = h * 3 / 4;
    let luma = |img: &image::RgbaImage, x: u32| {
        img.get_pixel(x, y).0[..3].iter().map(|&c| c as i32).sum::<i32>()
    };
    let row: Vec<u32> = (0..w).filter(|&x| geometry[(y * w + x) as usize]).collect();
    let mut by_distance: Vec<(f32, i32, i32)> = row
        .iter()
        .map(|&x| (distance[(y * w + x) as usize], luma(&washed, x), luma(&flat, x)))
        .collect();
    by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
    for pair in by_distance.windows(2) {
        assert!(pair[1].1 >= pair[0].1 - 1, "the wash lightens towards the line: {pair:?}");
    }
    let near = by_distance.iter().find(|p| p.0 <= 1.0).expect("a pixel at the line");
    assert!(near.1 < near.2 - 30, "no deepening at the line: {near:?}");
    for p in by_distance.iter().filter(|p| p.0 > reach + 1.0) {
        assert!((p.1 - p.2).abs() <= 3, "washed beyond reach: {p:?}");
    }
}

#[test]
fn the_water_line_shows_the_ground_between_colour_and_ink() {
    // At 540 px high the scale is 1/2: ink 4 px → 2 px, gap 4 px → 2 px, so the gap spans
    // 1 to 3 px from a line pixel, and pixels 2 px away are wholly in it.
    let (w, h) = (270, 540);
    let mut style = bare();
    style.lines.material.enabled = true;
    style.lines.material.width = 4.0;
    style.water_line =
        gongbi::style::WaterLine { enabled: true, width: 4.0, variation: 0.0, inner: 1.0 };
    let paper = style.paper_color.map(|c| (c * 255.0).round() as i32);
    let (image, distance, geometry) = paint(style, w, h);
    let (flat, _, _) = paint(bare(), w, h);
    let (mut gap, mut colour) = (0, 0);
    for i in 0..distance.len() {
        if !geometry[i] {
            continue;
        }
        let pixel = image.get_pixel(i as u32 % w, i as u32 / w).0;
        if (distance[i] - 2.0).abs() < 1e-3 {
            gap += 1;
            assert!(
                (0..3).all(|c| (pixel[c] as i32 - paper[c]).abs() <= 1),
                "gap pixel {i}: {pixel:?}"
            );
        } else if distance[i] >= 4.0 {
            colour += 1;
            let flat = flat.get_pixel(i as u32 % w, i as u32 / w).0;
            assert_eq!(pixel, flat, "pixel {i} beyond the gap must keep its colour");
        }
    }
    assert!(gap > 100 && colour > 1000, "gap {gap}, colour {colour}");
}

/// `water_line.variation`: the gap's width wanders along the line, and without it the gap is
/// the same all along.
#[test]
fn an_uneven_water_line_wanders_and_an_even_one_does_not() {
    let (w, h) = (270, 540);
    // The silk pixels beside the material boundary down the middle, row by row, in the lower
    // half (the flat quads only).
    let gap_per_row = |variation: f32| {
        let mut style = bare();
        style.lines.material.enabled = true;
        style.lines.material.width = 4.0;
        style.water_line =
            gongbi::style::WaterLine { enabled: true, width: 4.0, variation, inner: 1.0 };
        let paper = style.paper_color.map(|c| (c * 255.0).round() as i32);
        let (image, distance, geometry) = paint(style, w, h);
        (h * 5 / 8..h * 7 / 8)
            .map(|y| {
                (0..w)
                    .filter(|&x| {
                        let i = (y * w + x) as usize;
                        let pixel = image.get_pixel(x, y).0;
                        geometry[i]
                            && distance[i] > 0.5
                            && (0..3).all(|c| (pixel[c] as i32 - paper[c]).abs() <= 6)
                    })
                    .count()
            })
            .collect::<Vec<usize>>()
    };
    let even = gap_per_row(0.0);
    let uneven = gap_per_row(0.8);
    let spread = |rows: &[usize]| rows.iter().max().unwrap() - rows.iter().min().unwrap();
    assert_eq!(spread(&even), 0, "an even gap varies: {even:?}");
    assert!(spread(&uneven) >= 2, "an uneven gap does not wander: {uneven:?}");
    assert!(uneven.iter().all(|&n| n <= 2 * even[0] + 2), "{uneven:?} vs {}", even[0]);
}

/// The silk ground is made once for a size and a silk, not every frame: a restyle or a resize
/// must remake it, so that the frame is the one a new renderer draws.
#[test]
fn the_silk_ground_follows_a_restyle_and_a_resize() {
    let ctx = common::context();
    let mut coarse = Style::gongbi();
    coarse.silk.threads = 120.0;
    coarse.silk.ageing = 1.0;
    let fresh = |style: &Style, w: u32, h: u32| {
        common::renderer(&ctx, &scene(), w, h, style.clone()).render(&camera()).unwrap()
    };
    let mut renderer = common::renderer(&ctx, &scene(), 160, 120, Style::gongbi());
    let first = renderer.render(&camera()).unwrap();
    assert!(first == renderer.render(&camera()).unwrap(), "the same frame twice differs");
    renderer.set_style(coarse.clone()).unwrap();
    let restyled = renderer.render(&camera()).unwrap();
    assert!(restyled != first, "the restyle changed nothing");
    assert!(restyled == fresh(&coarse, 160, 120), "a stale ground after a restyle");
    renderer.resize(ash::vk::Extent2D { width: 200, height: 100 }).unwrap();
    let resized = renderer.render(&camera()).unwrap();
    assert!(resized == fresh(&coarse, 200, 100), "a stale ground after a resize");
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_silk_image_replaces_the_weave_and_a_missing_one_is_named() {
    let ctx = common::context();
    let dir = std::env::temp_dir().join(format!("gongbi-silk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("silk.png");
    let texels: [[u8; 3]; 8] = [
        [200, 180, 150],
        [90, 60, 40],
        [230, 220, 200],
        [120, 140, 160],
        [10, 200, 90],
        [250, 250, 250],
        [60, 60, 60],
        [180, 100, 30],
    ];
    let mut silk = image::RgbaImage::new(4, 2);
    for (i, t) in texels.iter().enumerate() {
        silk.put_pixel(i as u32 % 4, i as u32 / 4, image::Rgba([t[0], t[1], t[2], 255]));
    }
    silk.save(&path).unwrap();

    // At 1080 px high an image pixel is an output pixel: the ground is the image, tiled.
    let (w, h) = (8, 1080);
    let mut style = bare();
    style.silk.enabled = true;
    style.silk.image = Some(path.clone());
    let desc = gongbi::RendererDesc {
        extent: ash::vk::Extent2D { width: w, height: h },
        style,
        ..Default::default()
    };
    let mut renderer = gongbi::Renderer::new(ctx.clone(), &desc).unwrap();
    let image = renderer.render(&camera()).unwrap();
    for (x, y, pixel) in image.enumerate_pixels() {
        let t = texels[((y % 2) * 4 + x % 4) as usize];
        for c in 0..3 {
            assert!((pixel[c] as i32 - t[c] as i32).abs() <= 1, "({x}, {y}): {pixel:?} vs {t:?}");
        }
    }

    // A missing image is an error naming it, and the style in use stays.
    let mut broken = renderer.style().clone();
    broken.silk.image = Some(dir.join("nowhere.png"));
    let err = renderer.set_style(broken).unwrap_err().to_string();
    assert!(err.contains("nowhere.png"), "{err}");
    assert_eq!(renderer.render(&camera()).unwrap(), image);
    common::assert_silent(&ctx.validation());
    std::fs::remove_dir_all(&dir).ok();
}

/// The sphere the ground tests paint.
fn ground_sphere() -> Scene {
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.2, 48, 24);
    common::one_mesh_scene(
        shapes::mesh("sphere", &sphere, 0).unwrap(),
        Material { diffuse: [0.6, 0.35, 0.3], ..Material::default() },
        Lights::default(),
    )
}

/// `background = "transparent"`: alpha 0 where neither model nor ink is, 255 on the model,
/// the silhouette ink's coverage (straight alpha, the ink's colour) on the ground beside the
/// outline; the model itself painted exactly as on the silk (its silk, wash and water line).
#[test]
fn a_transparent_ground_keeps_the_model_and_its_inks_coverage() {
    let ctx = common::context();
    let scene = ground_sphere();
    let (w, h) = (400, 400);
    let mut silk = Style::gongbi();
    // 4 px at 1080 p is 1.5 px here: the outline's ink covers a quarter of the ground pixels
    // beside it.
    silk.lines.silhouette.width = 4.0;
    let transparent = Style { background: gongbi::style::Background::Transparent, ..silk.clone() };
    let mut renderer = common::renderer(&ctx, &scene, w, h, silk);
    let on_silk = renderer.render(&camera()).unwrap();
    renderer.set_style(transparent).unwrap();
    let image = renderer.render(&camera()).unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let flags = renderer.read_edges().unwrap();
    let coverage = gongbi::reference::ink_coverage(&flags, w, h, &renderer.ink_widths(), 1);
    let ink = gongbi::reference::linear_to_srgb8(glam::Vec3::from(
        Style::gongbi().lines.silhouette.ink.map(gongbi::reference::srgb_to_linear),
    ));
    let mut fractional = 0;
    for (i, pixel) in image.pixels().enumerate() {
        let alpha = pixel[3];
        if g.surface[i][0] > 0.0 {
            assert_eq!(alpha, 255, "pixel {i} of the model");
            assert_eq!(pixel.0, on_silk.as_raw()[i * 4..i * 4 + 4], "pixel {i}: as on the silk");
            continue;
        }
        let expected = (coverage[i][0] * 255.0).round() as i32;
        assert!(
            (alpha as i32 - expected).abs() <= 1,
            "pixel {i}: alpha {alpha}, coverage {expected}"
        );
        if alpha > 0 {
            // Straight alpha: the colour is the ink's whatever the coverage.
            let close = (0..3).all(|k| (pixel[k] as i32 - ink[k] as i32).abs() <= 2);
            assert!(close, "pixel {i}: {pixel:?}, ink {ink:?}");
            fractional += usize::from(alpha < 255);
        }
    }
    assert_eq!(image.get_pixel(0, 0).0[3], 0);
    assert_eq!(image.get_pixel(w - 1, h - 1).0[3], 0);
    assert_eq!(image.get_pixel(w / 2, h / 2).0[3], 255);
    assert!(fractional > 100, "{fractional} pixels of fractional alpha along the outline");
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_host_ground_keeps_the_hosts_pixels_and_blends_the_ink_over_them() {
    use gongbi::reference::{linear_to_srgb8, srgb_to_linear};
    let ctx = common::context();
    let scene = ground_sphere();
    let (w, h) = (400, 400);
    let mut base = Style::gongbi();
    base.lines.silhouette.width = 4.0;
    let transparent = Style { background: gongbi::style::Background::Transparent, ..base.clone() };
    let host = Style { background: gongbi::style::Background::Host, ..base };
    // The host's picture: stripes of two colours.
    let under = image::RgbaImage::from_fn(w, h, |x, y| {
        if (x / 7 + y / 11) % 2 == 0 {
            image::Rgba([20, 90, 160, 255])
        } else {
            image::Rgba([230, 200, 40, 255])
        }
    });
    let mut renderer = common::renderer(&ctx, &scene, w, h, transparent);
    let alone = renderer.render(&camera()).unwrap();
    renderer.set_style(host).unwrap();
    let over = renderer.render_over(&camera(), &under).unwrap();
    let (mut kept, mut blended) = (0, 0);
    for ((a, o), u) in alone.pixels().zip(over.pixels()).zip(under.pixels()) {
        let alpha = f32::from(a[3]) / 255.0;
        match a[3] {
            255 => assert_eq!(o, a, "the model is painted as on a transparent ground"),
            0 => {
                assert_eq!(o, u, "where gongbi draws nothing the host's pixel stays");
                kept += 1;
            }
            _ => {
                // The ink's straight-alpha edge over the host's pixel, blended in linear light.
                let mix = |k: usize| {
                    let (s, d) = (f32::from(a[k]) / 255.0, f32::from(u[k]) / 255.0);
                    srgb_to_linear(s) * alpha + srgb_to_linear(d) * (1.0 - alpha)
                };
                let expected = linear_to_srgb8(Vec3::new(mix(0), mix(1), mix(2)));
                let close = (0..3).all(|k| (o[k] as i32 - expected[k] as i32).abs() <= 2);
                assert!(close && o[3] == 255, "{o:?} for ink {a:?} over {u:?} ({expected:?})");
                blended += 1;
            }
        }
    }
    assert!(kept > 40_000 && blended > 100, "{kept} host pixels kept, {blended} blended");
    // The composite in one pass over every pixel blends the same.
    renderer.set_composite_classes(false).unwrap();
    assert_eq!(renderer.render_over(&camera(), &under).unwrap(), over);
    renderer.set_composite_classes(true).unwrap();
    // Without an image of its own, render paints over transparent black: the colours
    // premultiplied by the coverage.
    let alone_host = renderer.render(&camera()).unwrap();
    for (a, o) in alone.pixels().zip(alone_host.pixels()) {
        assert_eq!(a[3], o[3]);
        let alpha = f32::from(a[3]) / 255.0;
        for k in 0..3 {
            let expected =
                linear_to_srgb8(Vec3::splat(srgb_to_linear(f32::from(a[k]) / 255.0) * alpha))[0];
            assert!((o[k] as i32 - expected as i32).abs() <= 2, "{o:?} for {a:?}");
        }
    }
    let wrong = image::RgbaImage::new(w + 1, h);
    assert!(renderer.render_over(&camera(), &wrong).is_err());
    common::assert_silent(&ctx.validation());
}

/// The mean power spectrum of the silk's luminance along rows (`rows`) or columns of a
/// `n` × `n / 2` block at (`x0`, `y0`) of `image`, its mean taken out: index k is k cycles
/// over `n` px (a period of n / k px), k = 0 ..= n / 2.
fn silk_spectrum(image: &image::RgbaImage, (x0, y0): (u32, u32), n: u32, rows: bool) -> Vec<f64> {
    let lum = |x: u32, y: u32| {
        let p = image.get_pixel(x, y).0;
        0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
    };
    let mut power = vec![0.0f64; n as usize / 2 + 1];
    let lines = n / 2;
    for line in 0..lines {
        let samples: Vec<f64> = (0..n)
            .map(|i| if rows { lum(x0 + i, y0 + line) } else { lum(x0 + line, y0 + i) })
            .collect();
        let mean = samples.iter().sum::<f64>() / f64::from(n);
        for (k, p) in power.iter_mut().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, s) in samples.iter().enumerate() {
                let a = std::f64::consts::TAU * (k * i) as f64 / f64::from(n);
                re += (s - mean) * a.cos();
                im -= (s - mean) * a.sin();
            }
            *p += (re * re + im * im) / f64::from(lines);
        }
    }
    power
}

/// Silk, not graph paper (SPEC §5, "Painted, not lit"): at 1080 p a thread (the strongest
/// period of the silk's spectrum between 1.5 and 8 px, along the rows and the columns) is at
/// most 2.5 px; and along the rows (across the warp, the weave's stronger threads) its power is
/// spread, as the threads' spacing drifts: the three bins around the peak hold under half the
/// share of the band's power that a regular weave's do. The silk of before (4.5 px a thread,
/// regular) fails both.
#[test]
fn the_silk_is_fine_and_irregular_by_its_spectrum() {
    let ctx = common::context();
    let (w, h) = (1920, 1080);
    let render = |style: Style| {
        let mut renderer = common::renderer(&ctx, &ground_sphere(), w, h, style);
        renderer.render(&camera()).unwrap()
    };
    let silk = render(Style::gongbi());
    let mut regular = Style::gongbi();
    regular.silk.irregularity = 0.0;
    regular.silk.slub = 0.0;
    regular.silk.stains = 0.0;
    let even = render(regular);
    let mut before = Style::gongbi();
    before.silk.threads = 240.0;
    before.silk.irregularity = 0.0;
    before.silk.stains = 0.0;
    let old = render(before);
    common::assert_silent(&ctx.validation());
    const N: u32 = 512;
    // The top right corner: silk only (the preset frames the sphere left of centre).
    let at = (w - N - 40, 40);
    let band = |p: &[f64]| -> (f64, f64) {
        // Periods 1.5 to 8 px: k from N / 8 to N / 1.5 (up to N / 2).
        let ks = (N as usize / 8)..=(N as usize / 2);
        let peak = ks.clone().max_by(|&a, &b| p[a].total_cmp(&p[b])).unwrap();
        let total: f64 = p[ks.clone()].iter().sum();
        let near: f64 = p[peak - 1..=(peak + 1).min(N as usize / 2)].iter().sum();
        (f64::from(N) / peak as f64, near / total)
    };
    for rows in [true, false] {
        let (period, share) = band(&silk_spectrum(&silk, at, N, rows));
        let (even_period, even_share) = band(&silk_spectrum(&even, at, N, rows));
        let (old_period, old_share) = band(&silk_spectrum(&old, at, N, rows));
        let way = if rows { "along the rows" } else { "along the columns" };
        eprintln!(
            "{way}: a thread {period:.2} px, peak {share:.3} of the band; a regular weave's \
             {even_period:.2} px, {even_share:.3}; the silk before {old_period:.2} px, {old_share:.3}"
        );
        assert!(period <= 2.5, "{way}: a thread is {period:.2} px");
        if rows {
            assert!(
                share < 0.5 * even_share,
                "{way}: {share:.3} of the power at the peak against {even_share:.3}"
            );
        }
    }
}

/// The water line lies on the colour's side only (SPEC §5, "Painted, not lit"): with the
/// `gongbi` preset at 1080 p, no pixel off the model near its outline is lighter than the same
/// silk with no model on it (the ink only darkens it), and on the model, just inside the ink,
/// the silk shows: the pixels 1 px beyond the ink's half width (the band is 1.5 to 2.9 px) are
/// the silk itself. The old 0.8 px gap fails that.
#[test]
fn the_water_line_is_on_the_colours_side_only() {
    let ctx = common::context();
    let (w, h) = (1920, 1080);
    let style = Style::gongbi();
    let mut renderer = common::renderer(&ctx, &ground_sphere(), w, h, style.clone());
    let painted = renderer.render(&camera()).unwrap();
    let mask = renderer.read_line_mask().unwrap();
    let geometry: Vec<bool> =
        renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0] > 0.0).collect();
    // The same silk with the sphere out of the frame.
    let mut away = camera();
    away.target = Vec3::new(0.0, 40.0, 0.0);
    away.eye = Vec3::new(0.0, 40.0, 4.0);
    let silk = renderer.render(&away).unwrap();
    drop(renderer);
    common::assert_silent(&ctx.validation());
    let lum =
        |p: [u8; 4]| 0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2]);
    let half_ink = 0.5 * style.widest_line(h);
    let (mut outside, mut lighter, mut gap, mut silk_like) = (0, 0, 0, 0);
    // Only near the model: its box and 8 px around.
    let on: Vec<usize> = (0..geometry.len()).filter(|&i| geometry[i]).collect();
    let xs = on.iter().map(|&i| i as u32 % w);
    let ys = on.iter().map(|&i| i as u32 / w);
    let (x0, x1) = (xs.clone().min().unwrap().saturating_sub(8), xs.max().unwrap() + 8);
    let (y0, y1) = (ys.clone().min().unwrap().saturating_sub(8), ys.max().unwrap() + 8);
    for (i, &on_model) in geometry.iter().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        if x < x0 || x > x1 || y < y0 || y > y1 {
            continue;
        }
        // The exact distance to the nearest line pixel within 6 px, as the composite measures
        // the water line's.
        let mut d = f64::INFINITY;
        for dy in -6i32..=6 {
            for dx in -6i32..=6 {
                let (qx, qy) = (x as i32 + dx, y as i32 + dy);
                if qx >= 0
                    && qy >= 0
                    && (qx as u32) < w
                    && (qy as u32) < h
                    && mask[(qy as u32 * w + qx as u32) as usize]
                {
                    d = d.min(f64::from(dx).hypot(f64::from(dy)));
                }
            }
        }
        if !d.is_finite() {
            continue;
        }
        let (p, s) = (painted.get_pixel(x, y).0, silk.get_pixel(x, y).0);
        if !on_model && d <= 6.0 {
            outside += 1;
            lighter += usize::from(lum(p) > lum(s) + 1.0);
        } else if on_model && (d - (f64::from(half_ink) + 1.0)).abs() < 0.25 {
            gap += 1;
            silk_like += usize::from((lum(p) - lum(s)).abs() <= 2.0);
        }
    }
    eprintln!("{lighter} of {outside} pixels beside the outline lighter than the silk; {silk_like} of {gap} in the gap are the silk");
    assert!(outside > 1000 && gap > 200, "outside {outside}, gap {gap}");
    assert_eq!(lighter, 0, "the water line (or anything) lighter than the silk off the model");
    assert!(silk_like as f64 >= 0.9 * gap as f64, "{silk_like} of {gap} gap pixels show the silk");
}
