//! Object-space contours (SPEC §5, `lines.method = "object"`): the contour pass's lines against
//! the CPU ground truth of `gongbi::ground_truth` on the GPU's own depth, their ink in the
//! frame, and the records following the scene and the style.

mod common;

use glam::Vec3;
use gongbi::ground_truth::line_quality;
use gongbi::style::LineMethod;
use gongbi::{Camera, Renderer, Scene, Style};

/// The gongbi preset with object-space lines, without the speck filter: these tests score the
/// lines against the ground truth, which has every stroke however short (tests/interior.rs
/// tests the filter).
fn object_style() -> Style {
    let mut style = Style::gongbi();
    style.lines.method = LineMethod::Object;
    style.lines.min_length = 0.0;
    style
}

fn camera(scene: &Scene, width: u32, height: u32) -> Camera {
    Camera::framing_scene(scene, width as f32 / height as f32).unwrap()
}

/// How many pixels have some coverage in channel `channel` (0 silhouette, 1 convex crease,
/// 2 concave crease).
fn covered(renderer: &Renderer, channel: usize) -> usize {
    renderer.read_contours().unwrap().iter().filter(|c| c[channel] > 0).count()
}

#[test]
fn object_lines_match_the_ground_truth() {
    // The sphere's outline is a silhouette of mesh edges, the cube's edges convex creases (or
    // silhouettes where a face turns away), all within 1.5 px of the truth and all of it found.
    let ctx = common::context();
    let scene = common::sphere_and_cube(1.0, 48);
    let (w, h) = (320, 240);
    for eye in [Vec3::new(0.6, 0.8, 2.5), Vec3::new(-2.0, -0.5, 1.2), Vec3::new(1.8, 1.9, -0.9)] {
        let mut renderer = common::renderer(&ctx, &scene, w, h, object_style());
        let camera = Camera { eye, ..camera(&scene, w, h) };
        let q = line_quality(&mut renderer, &scene, &camera, 1.5).unwrap();
        eprintln!("eye {eye}: {q:?}");
        assert!(q.silhouette.truth > 200 && q.crease.truth > 50, "{q:?}");
        for (what, value) in [
            ("silhouette precision", q.silhouette.precision),
            ("silhouette recall", q.silhouette.recall),
            ("crease precision", q.crease.precision),
            ("crease recall", q.crease.recall),
        ] {
            assert!(value >= 0.99, "eye {eye}: {what} {value:.3}");
        }
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_concave_groove_is_a_concave_crease() {
    // A V-groove of 60° opening seen from its open side: its valley is a concave crease (below
    // 75°), drawn in the concave channel only; at 90° (above 75°) there is no valley line.
    let ctx = common::context();
    for (opening_deg, expect_line) in [(60.0f32, true), (90.0, false)] {
        let groove = common::groove(opening_deg);
        let mesh = gongbi::shapes::mesh("groove", &groove, 0).unwrap();
        let scene =
            common::one_mesh_scene(mesh, Default::default(), gongbi::scene::Lights::default());
        let (w, h) = (200, 200);
        let mut renderer = common::renderer(&ctx, &scene, w, h, object_style());
        let eye = Vec3::new(0.0, 0.0, 3.0);
        let target = Vec3::new(0.0, 0.0, 0.4);
        let d = (eye - target).length();
        let camera = Camera {
            eye,
            target,
            up: Vec3::Y,
            fov_y_deg: 40.0,
            near: d * 0.05,
            far: d * 10.0,
            projection: Default::default(),
        };
        renderer.render(&camera).unwrap();
        let (convex, concave) = (covered(&renderer, 1), covered(&renderer, 2));
        eprintln!("{opening_deg}°: convex {convex} px, concave {concave} px");
        assert_eq!(convex, 0, "{opening_deg}°: no convex crease");
        match expect_line {
            true => assert!(concave > 100, "{opening_deg}°: the valley, {concave} px"),
            false => assert_eq!(concave, 0, "{opening_deg}°: no valley line"),
        }
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_frame_inks_the_object_lines() {
    // Where the contour pass covers a pixel fully with a silhouette, the frame shows the
    // silhouette ink (within the 8-bit rounding of the sRGB target). Widths scale with the
    // output height: 4 px at 1080 is 1.8 px here, enough to cover the pixels at its centre.
    let ctx = common::context();
    let scene = common::sphere_and_cube(1.0, 48);
    let (w, h) = (480, 480);
    let mut style = object_style();
    style.lines.silhouette.width = 4.0;
    let mut renderer = common::renderer(&ctx, &scene, w, h, style);
    let image = renderer.render(&camera(&scene, w, h)).unwrap();
    let contours = renderer.read_contours().unwrap();
    let ink = renderer.style().lines.silhouette.ink.map(|c| (c * 255.0).round() as i32);
    let full: Vec<usize> = (0..contours.len()).filter(|&i| contours[i][0] == 255).collect();
    assert!(full.len() > 100, "{} fully covered silhouette pixels", full.len());
    for &i in &full {
        let p = image.get_pixel(i as u32 % w, i as u32 / w).0;
        let off = (0..3).map(|c| (p[c] as i32 - ink[c]).abs()).max().unwrap();
        assert!(off <= 1, "pixel {i}: {p:?} against the ink {ink:?}");
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_records_follow_the_style_and_the_meshes() {
    let ctx = common::context();
    let scene = common::sphere_and_cube(1.0, 32);
    let (w, h) = (256, 192);
    let camera = Camera { eye: Vec3::new(0.0, 0.5, 4.0), ..camera(&scene, w, h) };
    let mut renderer = common::renderer(&ctx, &scene, w, h, Style::gongbi());
    let screen = renderer.render(&camera).unwrap();
    assert_eq!(covered(&renderer, 0), 0, "the screen-space method draws no contours");

    renderer.set_style(object_style()).unwrap();
    let object = renderer.render(&camera).unwrap();
    let before = covered(&renderer, 0);
    assert!(before > 100, "{before} silhouette pixels");
    assert_ne!(object, screen, "the object-space lines are not the screen-space ones");

    // A mesh added off to the side gets its outline; removed, it is gone again.
    let cube = gongbi::shapes::cuboid(Vec3::new(1.1, -0.2, -0.2), Vec3::new(1.5, 0.2, 0.2));
    let id = renderer.add_mesh(&gongbi::shapes::mesh("extra", &cube, 0).unwrap()).unwrap();
    renderer.render(&camera).unwrap();
    let with = covered(&renderer, 0) + covered(&renderer, 1);
    renderer.remove_mesh(id).unwrap();
    assert_eq!(renderer.render(&camera).unwrap(), object, "back to the frame without the mesh");
    let without = covered(&renderer, 0) + covered(&renderer, 1);
    assert!(with > without + 50, "with the mesh {with} px, without {without} px");

    // Back to the screen-space method: the same frame as before.
    renderer.set_style(Style::gongbi()).unwrap();
    assert_eq!(renderer.render(&camera).unwrap(), screen);
    common::assert_silent(&ctx.validation());
}

#[test]
fn two_materials_on_one_plane_meet_at_a_material_line() {
    // A plane in two halves of two materials, seen from above at an angle: the seam is a
    // material boundary (the faces are coplanar, so no crease), in the material channel only;
    // with one material, or after set_mesh_material makes it one, there is none.
    let ctx = common::context();
    let half = |x: f32| {
        gongbi::shapes::quad(
            Vec3::new(x, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, -2.0),
        )
    };
    let scene = |second: usize| Scene {
        meshes: vec![
            gongbi::shapes::mesh("left", &half(-1.0), 0).unwrap(),
            gongbi::shapes::mesh("right", &half(0.0), second).unwrap(),
        ],
        materials: vec![
            gongbi::scene::Material::default(),
            gongbi::scene::Material { diffuse: [0.2, 0.4, 0.8], ..Default::default() },
        ],
        textures: Vec::new(),
        lights: gongbi::scene::Lights::default(),
    };
    let (w, h) = (240, 180);
    // Widths scale with the height: wide enough here to cover whole pixels.
    let mut style = object_style();
    style.lines.material.width = 4.0;
    let camera = Camera {
        eye: Vec3::new(0.3, 2.5, 2.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.1,
        far: 10.0,
        projection: Default::default(),
    };
    let mut renderer = common::renderer(&ctx, &scene(1), w, h, style.clone());
    renderer.render(&camera).unwrap();
    let seam = covered(&renderer, 3);
    eprintln!("two materials: material {seam} px, creases {}", covered(&renderer, 1));
    assert!(seam > 60, "the seam: {seam} px");
    assert_eq!(covered(&renderer, 1) + covered(&renderer, 2), 0, "a plane has no creases");

    let ids = renderer.mesh_ids();
    renderer.set_mesh_material(ids[1], 0).unwrap();
    renderer.render(&camera).unwrap();
    assert_eq!(covered(&renderer, 3), 0, "one material: no boundary");
    renderer.set_mesh_material(ids[1], 1).unwrap();
    renderer.render(&camera).unwrap();
    assert_eq!(covered(&renderer, 3), seam, "the boundary is back");

    let mut same = common::renderer(&ctx, &scene(0), w, h, style);
    same.render(&camera).unwrap();
    assert_eq!(covered(&same, 3), 0, "one material from the start: no boundary");
    common::assert_silent(&ctx.validation());
}

#[test]
fn object_lines_need_no_edge_flags_and_seed_the_distance_field() {
    // With object-space lines nothing reads the edge flags: the edge pass does not run (its
    // flags read back as zero). The wash's distance field is seeded from the contour pass's
    // centre lines instead: every seed is a pixel the lines cover.
    let ctx = common::context();
    let scene = common::sphere_and_cube(1.0, 32);
    let (w, h) = (480, 360);
    let mut style = object_style();
    for line in [&mut style.lines.silhouette, &mut style.lines.crease, &mut style.lines.material] {
        line.width = 4.0;
    }
    let mut renderer = common::renderer(&ctx, &scene, w, h, style);
    renderer.render(&camera(&scene, w, h)).unwrap();
    assert!(renderer.read_edges().unwrap().iter().all(|&f| f == 0), "the edge pass ran");
    let contours = renderer.read_contours().unwrap();
    let mask = renderer.read_line_mask().unwrap();
    let nearest = renderer.read_nearest_lines().unwrap();
    assert!(mask.iter().filter(|&&m| m).count() > 300, "the mask has lines");
    for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
        let c = contours[i];
        let (x, y) = (i as u32 % w, i as u32 / w);
        assert!(c.iter().any(|&v| v > 0), "mask pixel ({x}, {y}) is not on a line: {c:?}");
        // A block with a line pixel finds one of its own.
        let Some((sx, sy)) = nearest[i] else { panic!("pixel ({x}, {y}) has no seed") };
        assert_eq!((sx / 4, sy / 4), (x / 4, y / 4), "pixel ({x}, {y})");
    }
    for &(x, y) in nearest.iter().flatten() {
        assert!(mask[(y * w + x) as usize], "seed ({x}, {y}) is not in the mask");
    }

    // The paper preset, without a distance field, draws the same lines.
    let mut paper = Style::paper();
    paper.lines.method = LineMethod::Object;
    renderer.set_style(paper).unwrap();
    let q = line_quality(&mut renderer, &scene, &camera(&scene, w, h), 1.5).unwrap();
    assert!(renderer.read_edges().unwrap().iter().all(|&f| f == 0));
    assert!(q.silhouette.recall >= 0.99 && q.silhouette.precision >= 0.99, "{q:?}");
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_scene_without_edges_draws_no_object_lines() {
    // Only a degenerate triangle (three points on a line): no face has a plane, so there are
    // no edge records; the frame is the painting without lines, and the coverage is empty
    // (cleared, not left undefined).
    let ctx = common::context();
    let vertex = |x: f32| gongbi::scene::Vertex {
        position: [x, 0.0, 0.0],
        normal: [0.0, 0.0, 1.0],
        ..Default::default()
    };
    let mesh = gongbi::scene::Mesh {
        name: "flat".into(),
        vertices: vec![vertex(-1.0), vertex(0.0), vertex(1.0)],
        indices: vec![0, 1, 2],
        material: 0,
        instances: Vec::new(),
    };
    let scene = common::one_mesh_scene(mesh, Default::default(), gongbi::scene::Lights::default());
    let (w, h) = (64, 48);
    let mut renderer = common::renderer(&ctx, &scene, w, h, object_style());
    renderer.render(&common::front_camera(3.0, 40.0)).unwrap();
    assert!(renderer.read_contours().unwrap().iter().all(|c| *c == [0; 4]));
    common::assert_silent(&ctx.validation());
}

/// Two spheres side by side, the left of material "rouge", the right of "indigo", and with
/// `backdrop` a quad of material "silk" behind them both, larger than any view of them.
fn two_spheres(backdrop: bool) -> Scene {
    let sphere = |x: f32| gongbi::shapes::uv_sphere(Vec3::new(x, 0.0, 0.0), 0.45, 48, 24);
    let material = |name: &str, diffuse| gongbi::scene::Material {
        name: name.into(),
        diffuse,
        ..Default::default()
    };
    let mut meshes = vec![
        gongbi::shapes::mesh("left", &sphere(-0.5), 0).unwrap(),
        gongbi::shapes::mesh("right", &sphere(0.5), 1).unwrap(),
    ];
    if backdrop {
        let quad = gongbi::shapes::quad(
            Vec3::new(-20.0, -20.0, -1.0),
            Vec3::new(40.0, 0.0, 0.0),
            Vec3::new(0.0, 40.0, 0.0),
        );
        meshes.push(gongbi::shapes::mesh("backdrop", &quad, 2).unwrap());
    }
    Scene {
        meshes,
        materials: vec![
            material("rouge", [0.8, 0.6, 0.6]),
            material("indigo", [0.6, 0.6, 0.8]),
            material("silk", [0.9, 0.9, 0.8]),
        ],
        textures: Vec::new(),
        lights: gongbi::scene::Lights::default(),
    }
}

fn front(distance: f32) -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, distance),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: 0.1,
        far: 20.0,
        projection: Default::default(),
    }
}

/// The silhouettes' coverage summed over the left and the right half of the frame.
fn silhouette_halves(renderer: &Renderer, width: u32) -> [f64; 2] {
    let mut sums = [0.0; 2];
    for (i, c) in renderer.read_contours().unwrap().iter().enumerate() {
        sums[usize::from(i as u32 % width >= width / 2)] += f64::from(c[0]) / 255.0;
    }
    sums
}

#[test]
fn each_material_draws_its_object_lines_in_its_own_ink_width_and_profile() {
    // [materials."NAME"].lines with the object-space method: the left sphere's silhouette in
    // rouge at 4 px, the right's in indigo at 2 px. Every fully covered silhouette pixel shows
    // its own material's ink; the left outline carries twice the right's coverage (the same
    // sphere, the same length), and less than twice once the right's profile is orchid, which
    // swells to its middle (by 2/pi x 1/4 on average along the stroke).
    let ctx = common::context();
    let scene = two_spheres(false);
    // 720 px high: 4 px at 1080 p is 2.7 px here, 2 px 1.3.
    let (w, h) = (960, 720);
    let text = |profile: &str| {
        let text = format!(
            "[lines]\nmethod = \"object\"\nmin_length = 0\n\
             [lines.silhouette]\nprofile = \"even\"\n\
             [materials.rouge.lines.silhouette]\nwidth = 4.0\nink = \"#B02030\"\n\
             [materials.indigo.lines.silhouette]\nwidth = 2.0\nink = \"#203070\"\n\
             profile = \"{profile}\"\n"
        );
        Style::from_toml(&text, std::path::Path::new("test.toml")).unwrap()
    };
    let mut renderer = common::renderer(&ctx, &scene, w, h, text("even"));
    let image = renderer.render(&front(3.0)).unwrap();
    let contours = renderer.read_contours().unwrap();
    let mut seen = [0; 2];
    for (i, c) in contours.iter().enumerate() {
        if c[0] < 255 || c[1] > 0 || c[2] > 0 || c[3] > 0 {
            continue;
        }
        let right = usize::from(i as u32 % w >= w / 2);
        let ink = [[0xB0, 0x20, 0x30], [0x20, 0x30, 0x70]][right];
        let p = image.get_pixel(i as u32 % w, i as u32 / w).0;
        let off = (0..3).map(|k| (p[k] as i32 - ink[k]).abs()).max().unwrap();
        assert!(off <= 2, "pixel {i}: {p:?} against {ink:?}");
        seen[right] += 1;
    }
    assert!(seen[0] > 100 && seen[1] > 20, "fully covered pixels: {seen:?}");
    let [left, right] = silhouette_halves(&renderer, w);
    let even = left / right;
    renderer.set_style(text("orchid")).unwrap();
    renderer.render(&front(3.0)).unwrap();
    let [left, right] = silhouette_halves(&renderer, w);
    let orchid = left / right;
    eprintln!("silhouette coverage left / right: even {even:.3}, orchid {orchid:.3}");
    assert!((1.9..2.1).contains(&even), "left / right coverage, even: {even:.3}");
    assert!((1.6..1.85).contains(&orchid), "left / right coverage, orchid: {orchid:.3}");
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_outer_contour_is_heavier_by_its_weight_and_inner_silhouettes_are_not() {
    // lines.outer_weight: a silhouette with none of the model behind it is drawn that many
    // times its width. Alone, the spheres' outlines are all outer: twice the coverage at 2.
    // Before a backdrop that fills the view, none of their silhouette is outer: unchanged.
    let ctx = common::context();
    let (w, h) = (480, 240);
    let mut style = object_style();
    style.lines.silhouette.profile = gongbi::style::StrokeProfile::Even;
    let coverage = |backdrop: bool, weight: f32| {
        let mut style = style.clone();
        style.lines.outer_weight = weight;
        let mut renderer = common::renderer(&ctx, &two_spheres(backdrop), w, h, style);
        renderer.render(&front(3.0)).unwrap();
        let [left, right] = silhouette_halves(&renderer, w);
        left + right
    };
    let alone = coverage(false, 2.0) / coverage(false, 1.0);
    let before = coverage(true, 2.0) / coverage(true, 1.0);
    eprintln!("outer weight 2: alone x{alone:.3}, before a backdrop x{before:.3}");
    assert!((1.85..2.15).contains(&alone), "alone: x{alone:.3}");
    assert!((0.97..1.03).contains(&before), "before a backdrop: x{before:.3}");
    common::assert_silent(&ctx.validation());
}

/// The silhouette's centre line around the frame's centre: per bin of angle (`bins` around),
/// the coverage-weighted mean distance of its ink from the centre, pixels (NaN where a bin has
/// no ink).
fn outline_radii(renderer: &Renderer, width: u32, height: u32, bins: usize) -> Vec<f64> {
    let mut sums = vec![(0.0f64, 0.0f64); bins];
    let centre = (width as f64 / 2.0, height as f64 / 2.0);
    for (i, c) in renderer.read_contours().unwrap().iter().enumerate() {
        if c[0] == 0 {
            continue;
        }
        let (x, y) = ((i as u32 % width) as f64 + 0.5, (i as u32 / width) as f64 + 0.5);
        let (dx, dy) = (x - centre.0, y - centre.1);
        let angle = dy.atan2(dx).rem_euclid(std::f64::consts::TAU);
        let bin = ((angle / std::f64::consts::TAU * bins as f64) as usize).min(bins - 1);
        let w = f64::from(c[0]) / 255.0;
        sums[bin].0 += w * (dx * dx + dy * dy).sqrt();
        sums[bin].1 += w;
    }
    sums.iter().map(|&(r, w)| if w > 0.0 { r / w } else { f64::NAN }).collect()
}

/// The amplitude, pixels, of the ripple of `waves` waves around a closed curve's radii (their
/// Fourier component at that frequency).
fn ripple(radii: &[f64], waves: f64) -> f64 {
    let n = radii.len() as f64;
    let (mut c, mut s) = (0.0, 0.0);
    for (i, r) in radii.iter().enumerate() {
        let angle = (i as f64 + 0.5) / n * std::f64::consts::TAU * waves;
        c += r * angle.cos();
        s += r * angle.sin();
    }
    2.0 * (c * c + s * s).sqrt() / n
}

#[test]
fn a_rippled_outline_is_smoothed_within_its_tolerance_and_does_not_shrink() {
    // lines.stroke_smoothing: a sphere with a mesh-scale ripple around its outline (120 waves,
    // four of its joints each, a third of a pixel high at 1080 p), drawn with object-space
    // lines. Smoothed (0.5 px), the outline's centre (per half degree, its ink's mean distance
    // from the centre) moves no further than the tolerance from the true line (and a quarter
    // pixel for the measure), keeps its mean radius (within 0.1 px: Taubin's smoothing does not
    // shrink it into the model), and keeps less than 60 % of the ripple. Without the
    // smoothing the last fails.
    let ctx = common::context();
    let waves = 120.0;
    let sphere = common::displaced_sphere("rippled sphere", 480, 240, |d| {
        1.0 + 0.0007 * (waves as f32 * d.z.atan2(d.x)).cos()
    });
    let scene = common::one_mesh_scene(sphere, Default::default(), Default::default());
    let (w, h) = (1080, 1080);
    // From above the pole: the outline runs along the mesh's rings, one loop of 480 joints.
    let camera = Camera { eye: Vec3::new(0.0, 3.2, 0.0), up: Vec3::Z, ..front(3.2) };
    let radii = |smoothing: f32| {
        let mut style = object_style();
        style.lines.silhouette.profile = gongbi::style::StrokeProfile::Even;
        style.lines.silhouette.width = 2.0;
        style.lines.outer_weight = 1.0;
        style.lines.stroke_smoothing = smoothing;
        for line in [&mut style.lines.suggestive, &mut style.lines.ridge, &mut style.lines.valley] {
            line.enabled = false;
        }
        let mut renderer = common::renderer(&ctx, &scene, w, h, style);
        renderer.render(&camera).unwrap();
        outline_radii(&renderer, w, h, 720)
    };
    let traced = radii(0.0);
    let smoothed = radii(0.5);
    assert!(traced.iter().chain(&smoothed).all(|r| r.is_finite()), "every bin has ink");
    let moved = traced.iter().zip(&smoothed).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let mean = |r: &[f64]| r.iter().sum::<f64>() / r.len() as f64;
    let (before, after) = (ripple(&traced, waves), ripple(&smoothed, waves));
    eprintln!(
        "outline: moved at most {moved:.3} px; mean radius {:.3} -> {:.3} px; \
         ripple {before:.3} -> {after:.3} px",
        mean(&traced),
        mean(&smoothed)
    );
    assert!(before > 0.15, "the ripple is drawn: {before:.3} px");
    assert!(moved <= 0.75, "the smoothed outline moved {moved:.3} px from the true line");
    let shrunk = mean(&traced) - mean(&smoothed);
    assert!(shrunk.abs() < 0.1, "the smoothed outline's radius changed by {shrunk:.3} px");
    assert!(after < 0.6 * before, "ripple {before:.3} -> {after:.3} px");
    common::assert_silent(&ctx.validation());
}
