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
    for (_, points) in silhouette.iter().chain(creases) {
        for &[x, y] in points {
            let p = glam::Vec2::new(x, y);
            assert!(p.distance(hidden) > 8.0, "a line through the hidden corner at {p}");
        }
    }
    // The three creases meet at the near corner.
    let ends = creases.iter().flat_map(|(_, l)| [l[0], l[l.len() - 1]]);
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
        let points = || lines.groups.iter().flat_map(|(_, l)| l.iter()).flat_map(|(_, p)| p.iter());
        let speck = points().filter(|p| near_speck(p)).count();
        let length: f64 = lines
            .groups
            .iter()
            .flat_map(|(_, l)| l.iter())
            .filter(|(_, p)| !p.iter().any(near_speck))
            .map(|(_, p)| {
                p.windows(2)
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
