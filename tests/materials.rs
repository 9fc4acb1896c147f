//! Per-material styles (SPEC §5): `[materials."NAME"]` overrides a material's lines, steps,
//! wash and k_a, through the material table the passes index by the G-buffer's material id,
//! and the frame matches the CPU reference with the overrides applied.

mod common;

use std::path::Path;

use glam::Vec3;
use gongbi::reference::{self, linear_to_srgb8, srgb_to_linear};
use gongbi::renderer::line_colors;
use gongbi::shaders::shared::{EDGE_CREASE, EDGE_MATERIAL_SHIFT};
use gongbi::{Camera, Renderer, Style, View};

const W: u32 = 160;
const H: u32 = 120;

/// One OBJ cube of two materials: the faces facing +x, +y and +z are `near`, the others `far`
/// (so every crease of the view's three faces is `near`'s and the outline is both's).
fn cube() -> gongbi::Scene {
    let obj = "mtllib two.mtl\n\
        v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n\
        v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n\
        usemtl near\nf 2 3 7 6\nf 4 8 7 3\nf 5 6 7 8\n\
        usemtl far\nf 1 5 8 4\nf 1 2 6 5\nf 1 4 3 2\n";
    let mtl = "newmtl near\nKd 0.8 0.7 0.5\nnewmtl far\nKd 0.3 0.5 0.7\n";
    let (scene, _) = gongbi::obj::load_obj_from_memory("cube.obj", obj.as_bytes(), |name| {
        (name == "two.mtl").then(|| mtl.as_bytes().to_vec())
    })
    .expect("the cube loads");
    scene
}

/// Three faces of the cube, from above its +x −z corner: near's +x and +y faces and far's −z
/// face, so that both materials have creases in view (and a material boundary between them).
fn camera() -> Camera {
    let eye = Vec3::new(2.0, 1.5, -2.6);
    Camera {
        eye,
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg: 38.0,
        near: 0.3,
        far: 30.0,
        projection: Default::default(),
    }
}

/// A style from a style file's text.
fn style(text: &str) -> Style {
    Style::from_toml(text, Path::new("test.toml")).expect("the style reads")
}

/// Renders the lines view and checks it, pixel for pixel, against the reference: the GPU's
/// flags equal `reference::edge_flags`, and each pixel is the lines view's colours over the
/// ground at the coverage `reference::ink_coverage` gives with each material's widths.
/// Returns the flags and the coverage.
fn lines_match(renderer: &mut Renderer) -> (Vec<u32>, Vec<[f32; 3]>) {
    renderer.set_view(View::Lines).unwrap();
    let camera = camera();
    let image = renderer.render(&camera).unwrap();
    let gbuffer = renderer.read_gbuffer().unwrap();
    let flags = renderer.read_edges().unwrap();
    let expected = reference::edge_flags(&gbuffer, &renderer.edge_params(&camera));
    assert_eq!(flags, expected, "the edge flags differ from the reference");
    let widths = renderer.ink_widths();
    let widest = widths.iter().flatten().copied().fold(0.0, f32::max);
    let radius = gongbi::passes::composite::ink_radius([widest, 0.0, 0.0]);
    let coverage = reference::ink_coverage(&flags, W, H, &widths, radius);
    let paper = Vec3::from(renderer.style().paper_color.map(srgb_to_linear));
    let colors = line_colors().map(|c| Vec3::from(c.map(|v| srgb_to_linear(v as f32 / 255.0))));
    for (i, pixel) in image.pixels().enumerate() {
        let [s, c, m] = coverage[i];
        // A cube's creases are convex.
        let color = paper.lerp(colors[3], m).lerp(colors[1], c).lerp(colors[0], s);
        let expected = linear_to_srgb8(color);
        let close = (0..3).all(|k| (pixel[k] as i32 - expected[k] as i32).abs() <= 1);
        assert!(close, "pixel {i}: {pixel:?} vs {expected:?} (coverage {:?})", coverage[i]);
    }
    (flags, coverage)
}

/// Each material's creases in its own ink and width match the reference, in the lines view
/// and in the painting.
#[test]
fn two_materials_draw_their_creases_in_their_own_ink_and_width() {
    let ctx = common::context();
    let scene = cube();
    let text = "[silk]\nenabled = false\n[wash]\nenabled = false\n[water_line]\nenabled = false\n\
        [materials.near.lines.crease]\nwidth = 3.0\nink = \"#C00000\"\n\
        [materials.far.lines.crease]\nwidth = 1.0\nink = \"#0000C0\"\n";
    let mut renderer = common::renderer(&ctx, &scene, W, H, style(text));
    // At 120 px high the widths scale by 1/9: near's creases are 1/3 px, far's 1/9 px.
    let widths = renderer.ink_widths();
    let near = scene.materials.iter().position(|m| m.name == "near").unwrap();
    let far = scene.materials.iter().position(|m| m.name == "far").unwrap();
    assert!((widths[near][1] - 3.0 / 9.0).abs() < 1e-6, "{widths:?}");
    assert!((widths[far][1] - 1.0 / 9.0).abs() < 1e-6, "{widths:?}");
    let (flags, coverage) = lines_match(&mut renderer);
    let creases = |m: usize| {
        let carried = flags.iter().filter(|f| *f & EDGE_CREASE != 0);
        carried.filter(|f| (*f >> EDGE_MATERIAL_SHIFT) as usize == m).count()
    };
    assert!(creases(near) > 60, "near's creases are in view: {}", creases(near));
    assert!(creases(far) > 30, "far's creases are in view: {}", creases(far));

    // In the painting, each pixel is its pigment with the inks over it, each line type's in
    // the ink of the material whose pixel carries the nearest line.
    renderer.set_view(View::Final).unwrap();
    let image = renderer.render(&camera()).unwrap();
    let shaded = renderer.read_shaded().unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let flags = renderer.read_edges().unwrap();
    let ink = reference::ink(&flags, W, H, &widths, 1);
    let inks = renderer.inks();
    let paper = Vec3::from(renderer.style().paper_color.map(srgb_to_linear));
    let mut red = 0;
    for (i, pixel) in image.pixels().enumerate() {
        let base = if g.surface[i][0] > 0.0 {
            Vec3::new(shaded[i][0], shaded[i][1], shaded[i][2])
        } else {
            paper
        };
        let t = ink[i];
        let ink_of = |k: usize| Vec3::from(inks[t.owner[k] as usize][k]);
        let color = base.lerp(ink_of(2), t.coverage[2]).lerp(ink_of(1), t.coverage[1]);
        let color = color.lerp(ink_of(0), t.coverage[0]);
        let expected = linear_to_srgb8(color);
        let close = (0..3).all(|k| (pixel[k] as i32 - expected[k] as i32).abs() <= 1);
        assert!(close, "pixel {i}: {pixel:?} vs {expected:?} ({t:?})");
        red += usize::from(t.coverage[1] > 0.2 && t.owner[1] as usize == near);
    }
    assert!(red > 50, "{red} pixels in near's crease ink");
    assert!(coverage.iter().any(|c| c[1] > 0.0));
    common::assert_silent(&ctx.validation());
}

/// Turning one material's creases off removes exactly its creases: the same flags, no crease
/// ink on the pixels it owns, everything else as before.
#[test]
fn one_materials_creases_off_removes_exactly_its_creases() {
    let ctx = common::context();
    let scene = cube();
    let near = scene.materials.iter().position(|m| m.name == "near").unwrap();
    let base = "[materials.far.lines.crease]\nwidth = 2.0\n";
    let mut on = common::renderer(&ctx, &scene, W, H, style(base));
    let (flags_on, coverage_on) = lines_match(&mut on);
    let off_text = format!("{base}[materials.near.lines.crease]\nenabled = false\n");
    let mut off = common::renderer(&ctx, &scene, W, H, style(&off_text));
    let (flags_off, coverage_off) = lines_match(&mut off);
    // The lines are still found (the wash still deepens towards them)...
    assert_eq!(flags_on, flags_off);
    // ... but no crease ink is left that near's pixels carried, and the rest is unchanged.
    let owner = |i: usize| (flags_on[i] >> EDGE_MATERIAL_SHIFT) as usize;
    let near_creases =
        (0..flags_on.len()).filter(|&i| flags_on[i] & EDGE_CREASE != 0 && owner(i) == near).count();
    assert!(near_creases > 60, "{near_creases} crease pixels of near");
    assert!(coverage_on.iter().any(|c| c[1] > 0.0));
    let crease_off: f32 = coverage_off.iter().map(|c| c[1]).sum();
    let far_creases: f32 =
        (0..flags_on.len()).filter(|&i| owner(i) != near).map(|i| coverage_on[i][1]).sum();
    assert!(
        crease_off <= far_creases + 1e-3,
        "{crease_off} crease ink left, far had {far_creases}"
    );
    for (a, b) in coverage_on.iter().zip(&coverage_off) {
        assert_eq!((a[0], a[2]), (b[0], b[2]), "silhouettes and boundaries unchanged");
    }
    common::assert_silent(&ctx.validation());
}

/// A material's steps, wash and k_a come from its table; an unknown material name is only a
/// warning, and errors name the material and the key.
#[test]
fn material_tables_override_steps_and_k_a_and_errors_name_the_material() {
    let ctx = common::context();
    let scene = cube();
    let text =
        "[materials.near]\nk_a = 0.3\n[materials.near.steps]\nlevels = [0.2, 0.4, 0.6, 0.8, 0.9]\n\
        [materials.\"no such material\"]\nk_a = 1.0\n";
    let style = style(text);
    assert_eq!(style.unknown_materials(&["near", "far"]), ["no such material"]);
    let mut renderer = common::renderer(&ctx, &scene, W, H, style);
    renderer.render(&camera()).unwrap();
    let g = renderer.read_gbuffer().unwrap();
    let inputs = renderer.shading_inputs(&camera());
    let near = scene.materials.iter().position(|m| m.name == "near").unwrap();
    assert_eq!(inputs.steps_of(near).levels, [0.2, 0.4, 0.6, 0.8, 0.9]);
    let far = 1 - near;
    assert_eq!(inputs.steps_of(far).levels, Style::gongbi().steps.levels);
    let mut seen = [false; 2];
    for i in 0..g.surface.len() {
        if g.surface[i][0] > 0.0 {
            let m = g.facet[i][3] as usize;
            let expected = if m == near { 0.3 } else { 1.0 };
            assert!(
                (g.surface[i][1] - expected).abs() < 1e-6,
                "pixel {i}: k_a {}",
                g.surface[i][1]
            );
            seen[m] = true;
        }
    }
    assert_eq!(seen, [true; 2]);
    common::assert_silent(&ctx.validation());

    for (text, says) in [
        (
            "[materials.near.lines.crease]\nwidth = 9\n",
            "test.toml:2:9: materials.near.lines.crease.width: 9",
        ),
        (
            "[materials.\"lotus bud\".steps]\nlevels = [0.5]\n",
            "materials.\"lotus bud\".steps.thresholds",
        ),
        ("[materials.near]\nk_a = 2\n", "test.toml:2:7: materials.near.k_a: 2"),
        (
            "[materials.near.lines.crease]\ncolour = 1\n",
            "test.toml:2:1: materials.near.lines.crease.colour: unknown field",
        ),
    ] {
        let message = Style::from_toml(text, Path::new("test.toml")).unwrap_err().to_string();
        assert!(message.starts_with(says) || message.contains(says), "{message}");
    }
}
