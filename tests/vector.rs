//! Vector ink (SPEC §5): the SVG of a frame's visible lines, rasterised by a real SVG renderer
//! (resvg), is the object-space ground truth's lines; a cube gives its visible edges as a few
//! polylines and no hidden one; the chaining joins edges into fewer paths.

mod common;

use std::path::PathBuf;

use glam::Vec3;
use gongbi::ground_truth::{object_space_lines, precision_recall, EdgeThresholds};
use gongbi::vector::{LineType, VectorLines};
use gongbi::{Camera, Scene, Style};

/// Renders `scene` and returns its vector lines and the frame's depth.
fn lines_of(
    scene: &Scene,
    camera: &Camera,
    (w, h): (u32, u32),
    style: &Style,
) -> (VectorLines, Vec<f32>) {
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, scene, w, h, style.clone());
    renderer.render(camera).unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let depth: Vec<f32> = g.surface.iter().map(|s| s[0]).collect();
    common::assert_silent(&ctx.validation());
    (VectorLines::of(scene, camera, (w, h), &depth, style), depth)
}

/// The pixels resvg inks (alpha over a quarter) for the groups of `types`.
fn rasterise(lines: &VectorLines, style: &Style, types: &[LineType]) -> Vec<bool> {
    let only = VectorLines {
        groups: lines.groups.iter().filter(|(k, _)| types.contains(k)).cloned().collect(),
        ..lines.clone()
    };
    let svg = only.to_svg(style);
    let tree =
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default(), &Default::default())
            .unwrap_or_else(|e| panic!("the SVG does not parse: {e}"));
    let mut pixmap = resvg::tiny_skia::Pixmap::new(lines.width, lines.height).unwrap();
    resvg::render(&tree, resvg::tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    // GONGBI_SVG_OUT=FOLDER keeps each rasterised SVG, to look at.
    if let Ok(dir) = std::env::var("GONGBI_SVG_OUT") {
        let n = std::fs::read_dir(&dir).map_or(0, |d| d.count());
        pixmap.save_png(format!("{dir}/svg-{n:02}.png")).unwrap();
    }
    pixmap.pixels().iter().map(|p| p.alpha() > 64).collect()
}

/// Scores the SVG against the ground truth on the same depth: silhouettes and creases.
fn scores(scene: &Scene, camera: &Camera, size: (u32, u32), style: &Style, least: f64) {
    let (lines, depth) = lines_of(scene, camera, size, style);
    let thresholds = EdgeThresholds::from(&style.lines);
    let truth = object_space_lines(scene, camera, size.0, size.1, &depth, &thresholds).unwrap();
    let silhouette = rasterise(&lines, style, &[LineType::Silhouette]);
    let crease = rasterise(&lines, style, &[LineType::ConvexCrease, LineType::ConcaveCrease]);
    for (what, truth, found) in
        [("silhouette", &truth.silhouette, &silhouette), ("crease", &truth.crease, &crease)]
    {
        if !truth.iter().any(|&t| t) {
            continue;
        }
        let q = precision_recall(truth, found, size.0, size.1, 1.5).unwrap();
        eprintln!("{what}: precision {:.3}, recall {:.3}", q.precision, q.recall);
        assert!(q.precision >= least && q.recall >= least, "{what}: {q:?}");
    }
    assert!(
        lines.paths() < lines.visible_edges,
        "{} paths for {} edges",
        lines.paths(),
        lines.visible_edges
    );
    eprintln!(
        "{} visible edges in {} paths ({:.1} edges a path)",
        lines.visible_edges,
        lines.paths(),
        lines.visible_edges as f64 / lines.paths() as f64
    );
}

#[test]
fn the_built_in_scenes_svg_is_its_visible_lines() {
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let size = (960, 540);
    let camera = Camera::framing_scene(&scene, 960.0 / 540.0).unwrap();
    for style in [Style::gongbi(), Style::paper()] {
        scores(&scene, &camera, size, &style, 0.95);
    }
    // In parallel projection too.
    scores(&scene, &camera.orthographic(), size, &Style::paper(), 0.95);
}

fn shared_model(path: &str) -> Option<Scene> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/models").join(path);
    if !path.exists() {
        eprintln!("{} is not here: skipped", path.display());
        return None;
    }
    Some(gongbi::obj::load_obj(&path).unwrap().0)
}

#[test]
fn fandisk_and_the_bunny_in_svg() {
    for (model, least) in [("fandisk/fandisk.obj", 0.95), ("bunny/stanford-bunny.obj", 0.9)] {
        let Some(scene) = shared_model(model) else { continue };
        let camera = Camera::framing_scene(&scene, 16.0 / 9.0).unwrap();
        scores(&scene, &camera, (960, 540), &Style::paper(), least);
    }
}

#[test]
fn a_cube_gives_its_visible_edges_as_a_few_polylines_and_no_hidden_one() {
    let cube = gongbi::shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let scene = common::one_mesh_scene(
        gongbi::shapes::mesh("cube", &cube, 0).unwrap(),
        Default::default(),
        Default::default(),
    );
    // From the (+x, +y, +z) corner's side: three faces seen, their nine edges visible.
    let eye = Vec3::new(2.0, 1.6, 2.4);
    let camera = Camera { eye, ..common::front_camera(3.0, 35.0) };
    let camera = Camera { target: Vec3::ZERO, ..camera };
    let (w, h) = (320, 240);
    let style = Style::paper();
    let (lines, _) = lines_of(&scene, &camera, (w, h), &style);
    let group = |kind: LineType| {
        lines.groups.iter().find(|(k, _)| *k == kind).map_or(&[][..], |(_, l)| &l[..])
    };
    let silhouette = group(LineType::Silhouette);
    let creases = group(LineType::ConvexCrease);
    assert!(group(LineType::ConcaveCrease).is_empty() && group(LineType::Material).is_empty());
    assert!(!silhouette.is_empty() && silhouette.len() <= 3, "{silhouette:?}");
    assert!(!creases.is_empty() && creases.len() <= 3, "{creases:?}");
    assert_eq!(lines.visible_edges, 9, "the outline's six edges and the near corner's three");
    assert!(lines.paths() <= 6, "{} paths", lines.paths());
    // Every point lies on the projection of a visible edge, none near the hidden corner.
    let clip = camera.proj(w as f32 / h as f32) * camera.view();
    let screen = |p: Vec3| {
        let n = clip.project_point3(p);
        glam::Vec2::new((n.x + 1.0) * 0.5 * w as f32, (n.y + 1.0) * 0.5 * h as f32)
    };
    let hidden = screen(Vec3::splat(-0.5));
    let near = screen(Vec3::splat(0.5));
    for line in silhouette.iter().chain(creases) {
        for &[x, y] in &line.points {
            let p = glam::Vec2::new(x, y);
            assert!(p.distance(hidden) > 8.0, "a line through the hidden corner at {p}");
        }
    }
    // The three creases meet at the near corner.
    let ends = creases.iter().map(|l| &l.points).flat_map(|l| [l[0], l[l.len() - 1]]);
    let at_near = ends.filter(|&[x, y]| glam::Vec2::new(x, y).distance(near) < 1.0).count();
    assert_eq!(at_near, 3, "{creases:?}");
    // The SVG parses, with a group named for each type drawn.
    let svg = lines.to_svg(&style);
    let tree =
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default(), &Default::default())
            .unwrap();
    assert_eq!(tree.size().width(), w as f32);
    assert!(svg.contains("<g id=\"silhouette\"") && svg.contains("<g id=\"crease-convex\""));
    assert!(svg.contains("stroke-linecap=\"round\"") && svg.contains("viewBox=\"0 0 320 240\""));
}

#[test]
fn tapered_strokes_thin_towards_their_free_ends() {
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, 960.0 / 540.0).unwrap();
    let plain = Style::gongbi();
    let mut tapered = plain.clone();
    tapered.lines.taper = 40.0;
    let (lines, _) = lines_of(&scene, &camera, (960, 540), &plain);
    let svg = lines.to_svg(&tapered);
    assert!(svg.contains("stroke=\"none\"") && svg.contains(" Z\""), "filled outlines");
    resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default(), &Default::default())
        .unwrap();
    let inked = |style: &Style| {
        let all = [LineType::Silhouette, LineType::ConvexCrease, LineType::ConcaveCrease];
        rasterise(&lines, style, &all).iter().filter(|&&p| p).count()
    };
    let (full, thin) = (inked(&plain), inked(&tapered));
    // The open lines lose ink towards their ends; the closed outlines keep theirs.
    assert!(thin < full && thin * 10 > full * 6, "{thin} inked pixels tapered, {full} not");
}

#[test]
fn a_materials_line_style_is_its_own_group() {
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/styles/lotus-materials.toml");
    let style = Style::from_toml(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let camera = Camera::framing_scene(&scene, 960.0 / 540.0).unwrap();
    let (lines, _) = lines_of(&scene, &camera, (960, 540), &style);
    let svg = lines.to_svg(&style);
    // Every material whose resolved silhouette differs from the style's gets a group.
    let differing: Vec<&String> = lines
        .materials
        .iter()
        .filter(|name| style.resolve(name).lines[0] != style.lines.silhouette)
        .collect();
    assert!(!differing.is_empty(), "the example style overrides no silhouette");
    for name in differing {
        let line = style.resolve(name).lines[0];
        let width = line.width * 540.0 / 1080.0;
        let group = format!("<g class=\"{name}\"");
        if line.enabled {
            assert!(svg.contains(&group), "no group for {name}");
            assert!(svg.contains(&format!("stroke-width=\"{width:.3}\"")), "{name}'s width");
        } else {
            assert!(!svg.contains(&group), "{name}'s lines are off");
        }
    }
    resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default(), &Default::default())
        .unwrap();
}

#[test]
fn strokes_under_the_minimum_length_are_not_in_the_svg_and_an_outline_in_pieces_stays() {
    // lines.min_length in the SVG as in the PNG: a tiny sphere's outline (a loop about 16 px
    // around at 320 px high) goes at 64 px at 1080 p (19 px here); the big sphere's outline,
    // however the chaining breaks it, stays whole.
    let big = gongbi::shapes::uv_sphere(Vec3::new(-0.3, 0.0, 0.0), 0.8, 64, 32);
    let speck = gongbi::shapes::uv_sphere(Vec3::new(0.85, 0.6, 0.0), 0.02, 12, 6);
    let scene = Scene {
        meshes: vec![
            gongbi::shapes::mesh("big", &big, 0).unwrap(),
            gongbi::shapes::mesh("speck", &speck, 0).unwrap(),
        ],
        materials: vec![Default::default()],
        textures: Vec::new(),
        lights: Default::default(),
    };
    let (w, h) = (320, 320);
    let camera = common::front_camera(3.0, 45.0);
    let clip = camera.proj(1.0) * camera.view() * Vec3::new(0.85, 0.6, 0.0).extend(1.0);
    let centre =
        [(clip.x / clip.w * 0.5 + 0.5) * w as f32, (clip.y / clip.w * 0.5 + 0.5) * h as f32];
    let near_speck = |p: &[f32; 2]| (p[0] - centre[0]).hypot(p[1] - centre[1]) < 8.0;
    let measure = |min_length: f32| {
        let mut style = Style::gongbi();
        style.lines.min_length = min_length;
        let (lines, _) = lines_of(&scene, &camera, (w, h), &style);
        let points =
            || lines.groups.iter().flat_map(|(_, l)| l.iter()).flat_map(|l| l.points.iter());
        let speck = points().filter(|p| near_speck(p)).count();
        let length: f64 = lines
            .groups
            .iter()
            .flat_map(|(_, l)| l.iter())
            .filter(|l| !l.points.iter().any(near_speck))
            .map(|l| {
                l.points
                    .windows(2)
                    .map(|w| f64::from((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])))
                    .sum::<f64>()
            })
            .sum();
        (speck, length)
    };
    let (speck_kept, length_kept) = measure(0.0);
    let (speck_cut, length_cut) = measure(64.0);
    eprintln!("svg: speck points {speck_kept} -> {speck_cut}, other lines {length_kept:.0} -> {length_cut:.0} px");
    assert!(speck_kept > 0, "the speck is in the SVG without the filter");
    assert_eq!(speck_cut, 0, "the speck stays in the SVG");
    assert!(length_cut >= 0.98 * length_kept, "{length_cut:.0} of {length_kept:.0} px kept");
}

/// Bilinear sample of `image` (`w` wide, row-major) at `p`, 0 outside.
fn sample(image: &[f32], (w, h): (u32, u32), p: glam::Vec2) -> f32 {
    let (x, y) = (p.x - 0.5, p.y - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |i: f32, j: f32| {
        if i < 0.0 || j < 0.0 || i >= w as f32 || j >= h as f32 {
            0.0
        } else {
            image[j as usize * w as usize + i as usize]
        }
    };
    let top = at(x0, y0) * (1.0 - fx) + at(x0 + 1.0, y0) * fx;
    let bottom = at(x0, y0 + 1.0) * (1.0 - fx) + at(x0 + 1.0, y0 + 1.0) * fx;
    top * (1.0 - fy) + bottom * fy
}

#[test]
fn the_svg_draws_the_frames_own_strokes() {
    // SPEC §5, "Brush strokes": the SVG writes the strokes the PNG draws (the same chains,
    // breaks, profiles and smoothing). On the built-in scene with object-space lines (every
    // line a stroke), each stroke is cut across every 2 px along it, away from its ends and
    // from other strokes, in the frame's own line coverage and in the SVG rasterised by resvg:
    // the ink's centre across the stroke (its centroid) and its width (its integral) agree
    // within 1 px and within 25 %.
    let (w, h) = (1920, 1080);
    let style = Style::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/assets/styles/object-lines.toml"
    )))
    .expect("the shipped style reads");
    let (scene, _) = gongbi::default_scene::load().expect("the built-in scene");
    let camera = Camera::framing_scene(&scene, w as f32 / h as f32).expect("a camera");
    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &scene, w, h, style.clone());
    renderer.render(&camera).unwrap();
    let strokes = renderer.read_strokes().unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let depth: Vec<f32> = g.surface.iter().map(|s| s[0]).collect();
    // The contours' channels: silhouette, convex and concave crease, material boundary (the
    // leaf's veins, the bud's petals); the interior lines': suggestive contour, ridge, valley.
    let coverage = |texels: Vec<[u8; 4]>, channels: usize| -> Vec<f32> {
        texels.iter().map(|t| f32::from(*t[..channels].iter().max().unwrap()) / 255.0).collect()
    };
    let contours = coverage(renderer.read_contours().unwrap(), 4);
    let interior = coverage(renderer.read_interior().unwrap(), 3);
    common::assert_silent(&ctx.validation());
    let png: Vec<f32> = contours.iter().zip(&interior).map(|(a, b)| a.max(*b)).collect();
    assert!(!strokes.contours.is_empty() && !strokes.interior.is_empty(), "{strokes:?}");

    let lines = VectorLines::of_frame(&scene, &camera, (w, h), &depth, &style, &strokes);
    let svg = lines.to_svg(&style);
    let tree =
        resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default(), &Default::default())
            .unwrap_or_else(|e| panic!("the SVG does not parse: {e}"));
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).unwrap();
    resvg::render(&tree, resvg::tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    if let Ok(dir) = std::env::var("GONGBI_SVG_OUT") {
        pixmap.save_png(format!("{dir}/strokes-svg.png")).unwrap();
        std::fs::write(format!("{dir}/strokes.svg"), &svg).unwrap();
    }
    let drawn: Vec<f32> = pixmap.pixels().iter().map(|p| f32::from(p.alpha()) / 255.0).collect();

    // Which stroke's centre line crosses each pixel (u32::MAX: more than one).
    let all: Vec<&gongbi::passes::strokes::Stroke> =
        strokes.contours.iter().chain(&strokes.interior).collect();
    let mut owner = vec![u32::MAX - 1; (w * h) as usize];
    for (k, stroke) in all.iter().enumerate() {
        for pair in stroke.points.windows(2) {
            let (a, b) = (glam::Vec2::from(pair[0]), glam::Vec2::from(pair[1]));
            let steps = (a.distance(b) * 2.0).ceil().max(1.0) as usize;
            for i in 0..=steps {
                let p = a.lerp(b, i as f32 / steps as f32);
                let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
                if x < 0 || y < 0 || x >= i64::from(w) || y >= i64::from(h) {
                    continue;
                }
                let cell = &mut owner[(y * i64::from(w) + x) as usize];
                *cell = match *cell {
                    c if c == u32::MAX - 1 || c == k as u32 => k as u32,
                    _ => u32::MAX,
                };
            }
        }
    }
    let (mut samples, mut centred, mut wide, mut both) = (0usize, 0usize, 0usize, 0usize);
    // The cuts where the profile thins the stroke (below 0.8 of its widest), and of them those
    // that agree: an SVG of one width all along would fail these.
    let (mut thinned, mut thinned_agree) = (0usize, 0usize);
    let mut worst = Vec::new();
    for (k, stroke) in all.iter().enumerate() {
        let points: Vec<glam::Vec2> = stroke.points.iter().map(|&p| p.into()).collect();
        let widest = stroke.widths.iter().copied().fold(0.0, f32::max);
        let length: f32 = points.windows(2).map(|p| p[0].distance(p[1])).sum();
        let mut along = 0.0;
        for (i, pair) in points.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let d = a.distance(b);
            let mut u = (2.0 - along % 2.0) % 2.0;
            while u < d {
                let s = along + u;
                let t = u / d;
                let width = stroke.widths[i] * (1.0 - t) + stroke.widths[i + 1] * t;
                let reach = 0.5 * width + 2.5;
                u += 2.0;
                // Away from the stroke's ends (its caps) and from other strokes.
                if s < reach + 2.0 || length - s < reach + 2.0 {
                    continue;
                }
                let centre = a.lerp(b, t);
                let normal = (b - a).normalize().perp();
                // Another stroke's centre line within the cut's reach (a disc around it), or
                // along the stroke within 6 px.
                let r = (reach + 2.0).ceil() as i32;
                let disc = (-r..=r)
                    .flat_map(|dy| (-r..=r).map(move |dx| glam::Vec2::new(dx as f32, dy as f32)))
                    .filter(|d| d.length() <= reach + 2.0)
                    .map(|d| centre + d);
                let crowded = disc
                    .chain((-6..=6).map(|j| centre + (b - a).normalize() * (j as f32)))
                    .any(|p| {
                        let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
                        x >= 0
                            && y >= 0
                            && x < i64::from(w)
                            && y < i64::from(h)
                            && !matches!(owner[(y * i64::from(w) + x) as usize], o if o == k as u32 || o == u32::MAX - 1)
                    });
                if crowded {
                    continue;
                }
                // The ink across the stroke, in 0.25 px steps.
                let profile = |image: &[f32]| {
                    let (mut mass, mut moment) = (0.0, 0.0);
                    let n = (reach * 4.0) as i32;
                    for j in -n..=n {
                        let off = j as f32 * 0.25;
                        let c = sample(image, (w, h), centre + normal * off);
                        mass += c * 0.25;
                        moment += c * off * 0.25;
                    }
                    (mass, if mass > 0.0 { moment / mass } else { f32::NAN })
                };
                let (png_mass, png_at) = profile(&png);
                let (svg_mass, svg_at) = profile(&drawn);
                if svg_mass < 0.2 {
                    // A pale stroke (an interior line fading in): nothing to measure.
                    continue;
                }
                samples += 1;
                let near = (png_at - svg_at).abs() <= 1.0;
                let like = (png_mass - svg_mass).abs() <= 0.25 * svg_mass;
                centred += usize::from(near);
                wide += usize::from(like);
                both += usize::from(near && like);
                if width < 0.8 * widest {
                    thinned += 1;
                    thinned_agree += usize::from(near && like);
                }
                if !(near && like) && worst.len() < 12 {
                    worst.push((centre, png_mass, svg_mass, png_at - svg_at));
                }
            }
            along += d;
        }
    }
    let share = |n: usize| n as f64 / samples.max(1) as f64;
    eprintln!(
        "{samples} cuts across {} strokes: centre within 1 px {:.3}, width within 25 % {:.3}, both {:.3}",
        all.len(),
        share(centred),
        share(wide),
        share(both)
    );
    eprintln!("disagreeing (centre, PNG width, SVG width, centre offset): {worst:?}");
    eprintln!("{thinned_agree} of the {thinned} cuts where the profile thins the stroke agree");
    assert!(samples >= 500, "{samples} cuts");
    assert!(share(both) >= 0.98, "only {:.3} of the cuts agree", share(both));
    assert!(
        thinned >= 20 && thinned_agree as f64 >= 0.9 * thinned as f64,
        "{thinned_agree} of {thinned} thinned cuts agree"
    );
}
