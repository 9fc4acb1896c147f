//! Conformance of the edge-detection pass and the ink (SPEC §4) against the CPU reference,
//! on the GPU's own G-buffer readbacks, on constructed scenes whose lines are known.

mod common;

use glam::Vec3;
use gongbi::geometry::IndexedMesh;
use gongbi::reference::{self, linear_to_srgb8, srgb_to_linear};
use gongbi::renderer::{line_colors, GBufferReadback};
use gongbi::scene::{Lights, Material, Mesh, Scene};
use gongbi::shaders::shared::{EDGE_CONCAVE, EDGE_CREASE, EDGE_MATERIAL, EDGE_SILHOUETTE};
use gongbi::{shapes, Camera, Renderer, Style, View};

const W: u32 = 128;
const H: u32 = 96;

/// A frame's GPU flags, checked against the reference, with the G-buffer they came from.
struct Frame {
    flags: Vec<u32>,
    gbuffer: GBufferReadback,
}

impl Frame {
    fn count(&self, bit: u32) -> usize {
        self.flags.iter().filter(|f| *f & bit != 0).count()
    }

    /// Pixels carrying `bit` whose 4-neighbours are all geometry (inside a surface, not at
    /// its outline against the ground).
    fn interior(&self, bit: u32) -> usize {
        let geometry = |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && x < W as i64
                && y < H as i64
                && self.gbuffer.surface[(y * W as i64 + x) as usize][0] > 0.0
        };
        (0..H as i64)
            .flat_map(|y| (0..W as i64).map(move |x| (x, y)))
            .filter(|&(x, y)| self.flags[(y * W as i64 + x) as usize] & bit != 0)
            .filter(|&(x, y)| {
                [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().all(|(dx, dy)| geometry(x + dx, y + dy))
            })
            .count()
    }
}

/// Renders `scene`, reads back the flags and the G-buffer, and checks the flags against
/// `reference::edge_flags` on that G-buffer: they must be equal, pixel for pixel. (The two
/// evaluate the same f32 formulas, possibly in another order; on lavapipe no pixel of these
/// scenes lies within rounding of a threshold.)
fn render(renderer: &mut Renderer, camera: &Camera) -> Frame {
    renderer.render(camera).expect("render");
    let gbuffer = renderer.read_gbuffer().expect("gbuffer");
    let flags = renderer.read_edges().expect("edges");
    let expected = reference::edge_flags(&gbuffer, &renderer.edge_params(camera));
    let differing: Vec<_> = (0..flags.len()).filter(|&i| flags[i] != expected[i]).collect();
    assert!(
        differing.is_empty(),
        "{} pixels differ from the reference, first: {:?}",
        differing.len(),
        differing
            .iter()
            .take(8)
            .map(|&i| (i as u32 % W, i as u32 / W, flags[i], expected[i]))
            .collect::<Vec<_>>()
    );
    common::assert_silent(&renderer.context().validation());
    Frame { flags, gbuffer }
}

fn scene_of(meshes: Vec<(&str, IndexedMesh, usize)>, materials: usize) -> Scene {
    let meshes: Vec<Mesh> =
        meshes.iter().map(|(name, m, mat)| shapes::mesh(name, m, *mat).unwrap()).collect();
    let materials =
        (0..materials).map(|i| Material { name: format!("m{i}"), ..Material::default() }).collect();
    Scene { meshes, materials, textures: Vec::new(), lights: Lights::default() }
}

fn looking_at(eye: Vec3, target: Vec3) -> Camera {
    let d = (eye - target).length();
    Camera {
        eye,
        target,
        up: Vec3::Y,
        fov_y_deg: 40.0,
        near: d * 0.05,
        far: d * 10.0,
        projection: Default::default(),
    }
}

#[test]
fn a_cube_has_convex_creases_and_an_outline() {
    let ctx = common::context();
    let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let scene = scene_of(vec![("cube", cube, 0)], 1);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    let frame = render(&mut renderer, &looking_at(Vec3::new(2.0, 1.6, 2.4), Vec3::ZERO));
    // Three visible 90° edges meet at the near corner: convex creases (90° < 134.43°).
    assert!(frame.interior(EDGE_CREASE) > 60, "crease pixels: {}", frame.interior(EDGE_CREASE));
    assert_eq!(frame.count(EDGE_CONCAVE), 0, "a cube has no valleys");
    assert!(frame.count(EDGE_SILHOUETTE) > 150, "outline: {}", frame.count(EDGE_SILHOUETTE));
    assert_eq!(frame.interior(EDGE_SILHOUETTE), 0, "no silhouette inside the cube's faces");
    assert_eq!(frame.count(EDGE_MATERIAL), 0);
}

#[test]
fn a_60_degree_groove_is_a_valley_line_and_a_90_degree_one_is_not() {
    let ctx = common::context();
    let camera = looking_at(Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.0, 0.4));
    for (opening, line) in [(60.0, true), (90.0, false)] {
        let scene = scene_of(vec![("groove", common::groove(opening), 0)], 1);
        let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
        let frame = render(&mut renderer, &camera);
        let valley = frame.interior(EDGE_CREASE);
        if line {
            assert!(valley > 40, "{opening}° groove: {valley} crease pixels");
            assert_eq!(frame.interior(EDGE_CONCAVE), valley, "{opening}°: the crease is concave");
        } else {
            assert_eq!(valley, 0, "{opening}° groove: no crease at the 75° valley rule");
        }
        assert_eq!(frame.interior(EDGE_SILHOUETTE), 0, "{opening}°: no silhouette inside");
    }
}

#[test]
fn a_smooth_sphere_has_only_its_outline() {
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::ZERO, 1.0, 64, 32);
    let scene = scene_of(vec![("sphere", sphere, 0)], 1);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    let frame = render(&mut renderer, &looking_at(Vec3::new(0.0, 0.5, 4.0), Vec3::ZERO));
    assert_eq!(frame.count(EDGE_CREASE), 0, "a smooth sphere has no creases");
    assert_eq!(frame.count(EDGE_MATERIAL), 0);
    let outline = frame.count(EDGE_SILHOUETTE);
    assert!(outline > 150, "outline: {outline}");
    // The outline is one pixel thick: it hugs the ground (a pixel or so inside at most).
    assert!(
        frame.interior(EDGE_SILHOUETTE) * 10 < outline,
        "{} inside",
        frame.interior(EDGE_SILHOUETTE)
    );
}

#[test]
fn an_object_in_front_of_another_is_outlined_against_it() {
    let ctx = common::context();
    let sphere = shapes::uv_sphere(Vec3::new(0.0, 0.0, 0.5), 0.5, 48, 24);
    let wall = shapes::quad(
        Vec3::new(-3.0, -3.0, -1.0),
        Vec3::new(6.0, 0.0, 0.0),
        Vec3::new(0.0, 6.0, 0.0),
    );
    let scene = scene_of(vec![("sphere", sphere, 0), ("wall", wall, 0)], 1);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    let frame = render(&mut renderer, &looking_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO));
    // The wall fills the view: every silhouette pixel is the depth jump from sphere to wall.
    let jumps = frame.interior(EDGE_SILHOUETTE);
    assert!(jumps > 60, "depth-jump outline: {jumps}");
    assert_eq!(frame.count(EDGE_CREASE), 0, "a depth jump is not a crease");
    // The line sits on the sphere, the nearer side.
    for (i, flags) in frame.flags.iter().enumerate() {
        if flags & EDGE_SILHOUETTE != 0 {
            assert!(frame.gbuffer.surface[i][0] < 4.4, "pixel {i}: line on the far side");
        }
    }
}

#[test]
fn two_materials_on_one_plane_meet_in_a_boundary_line() {
    let ctx = common::context();
    let left = shapes::quad(
        Vec3::new(-2.0, -2.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
    );
    let right =
        shapes::quad(Vec3::new(0.0, -2.0, 0.0), Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 4.0, 0.0));
    let scene = scene_of(vec![("left", left, 0), ("right", right, 1)], 2);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    let frame = render(&mut renderer, &looking_at(Vec3::new(0.3, 0.2, 2.5), Vec3::ZERO));
    // Both sides of a tie may carry it; the boundary is one column on each side at most.
    let boundary = frame.count(EDGE_MATERIAL);
    assert!((H as usize..=2 * H as usize).contains(&boundary), "boundary pixels: {boundary}");
    assert_eq!(frame.count(EDGE_CREASE) + frame.count(EDGE_SILHOUETTE), 0, "one flat plane");
}

#[test]
fn a_plane_seen_at_a_grazing_angle_has_no_false_lines() {
    let ctx = common::context();
    let floor = shapes::quad(
        Vec3::new(-20.0, -1.0, 20.0),
        Vec3::new(40.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, -40.0),
    );
    let scene = scene_of(vec![("floor", floor, 0)], 1);
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::gongbi());
    // Eye 0.25 above the floor: the far floor is seen at 89°+ from its normal.
    let frame =
        render(&mut renderer, &looking_at(Vec3::new(0.0, -0.75, 3.0), Vec3::new(0.0, -1.0, -6.0)));
    assert!(
        frame.gbuffer.surface.iter().filter(|s| s[0] > 0.0).count() > 3000,
        "the floor is in view"
    );
    assert_eq!(frame.interior(EDGE_SILHOUETTE), 0, "false silhouettes inside the floor");
    assert_eq!(frame.interior(EDGE_CREASE), 0, "false creases inside the floor");
}

#[test]
fn ink_coverage_matches_the_reference_and_lines_scale_with_height() {
    let ctx = common::context();
    let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let scene = scene_of(vec![("cube", cube, 0)], 1);
    let camera = looking_at(Vec3::new(2.0, 1.6, 2.4), Vec3::ZERO);
    let style = Style::gongbi();
    let mut inked = Vec::new();
    for (w, h) in [(W, H), (2 * W, 2 * H)] {
        let mut renderer = common::renderer(&ctx, &scene, w, h, style.clone());
        renderer.set_view(View::Lines).unwrap();
        let image = renderer.render(&camera).unwrap();
        let flags = renderer.read_edges().unwrap();
        let widths = style.lines.scaled_widths(h);
        let radius = gongbi::passes::composite::ink_radius(widths);
        let coverage = reference::ink_coverage(&flags, w, h, &renderer.ink_widths(), radius);
        let paper = Vec3::from(style.paper_color.map(srgb_to_linear));
        let colors = line_colors().map(|c| Vec3::from(c.map(|v| srgb_to_linear(v as f32 / 255.0))));
        for (i, pixel) in image.pixels().enumerate() {
            let [s, c, m] = coverage[i];
            // Creases take the convex colour unless the nearest crease pixel is concave; a cube
            // has none.
            let color = paper.lerp(colors[3], m).lerp(colors[1], c).lerp(colors[0], s);
            let expected = linear_to_srgb8(color);
            for k in 0..3 {
                let diff = (pixel[k] as i32 - expected[k] as i32).abs();
                assert!(
                    diff <= 1,
                    "{w}x{h} pixel {i}: {pixel:?} vs {expected:?} (coverage {:?})",
                    coverage[i]
                );
            }
        }
        inked.push(coverage.iter().map(|c| c[0].max(c[1]).max(c[2])).sum::<f32>());
        common::assert_silent(&ctx.validation());
    }
    // Twice the height: lines twice as long and twice as wide, so about 4× the ink.
    let ratio = inked[1] / inked[0];
    assert!((3.0..5.0).contains(&ratio), "ink grew {ratio}× for 2× the size");
}

#[test]
fn disabled_line_types_draw_no_ink() {
    let ctx = common::context();
    let cube = shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5));
    let scene = scene_of(vec![("cube", cube, 0)], 1);
    let camera = looking_at(Vec3::new(2.0, 1.6, 2.4), Vec3::ZERO);
    let mut style = Style::gongbi();
    style.lines.silhouette.enabled = false;
    style.lines.crease.enabled = false;
    let mut renderer = common::renderer(&ctx, &scene, W, H, style);
    renderer.set_view(View::Lines).unwrap();
    let image = renderer.render(&camera).unwrap();
    let paper = Style::gongbi().paper_color.map(|c| (c * 255.0).round() as i32);
    assert!(image.pixels().all(|p| (0..3).all(|k| (p[k] as i32 - paper[k]).abs() <= 1)));
    common::assert_silent(&ctx.validation());
}

#[test]
fn degenerate_gbuffer_normals_make_no_nan_and_no_flood_of_lines() {
    // A G-buffer as the GPU could never write it, straight into the reference: zero and NaN
    // normals must neither panic nor mark every pixel. The shader has the same guards. (The
    // silhouette test reads only the sign of n·v, which the G-buffer pass makes, so the shading
    // normals here do not reach it; the facets do.)
    let (w, h) = (16u32, 8u32);
    let n = (w * h) as usize;
    let gbuffer = GBufferReadback {
        width: w,
        height: h,
        normal: (0..n)
            .map(|i| if i % 2 == 0 { [0.0; 4] } else { [f32::NAN, 0.0, 1.0, 1.0] })
            .collect(),
        facet: (0..n)
            .map(|i| if i % 3 == 0 { [0.0, 0.0, 0.0, 0.0] } else { [f32::NAN; 4] })
            .collect(),
        facing: vec![1.0; n],
        surface: vec![[2.0, 1.0]; n],
        albedo: vec![[0.5; 4]; n],
        material_ambient_factors: vec![1.0],
    };
    let camera = looking_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO);
    let params = reference::EdgeParams::new(
        &Style::gongbi().lines,
        &camera,
        ash::vk::Extent2D { width: w, height: h },
    );
    let flags = reference::edge_flags(&gbuffer, &params);
    let crease_or_silhouette =
        flags.iter().filter(|f| *f & (EDGE_CREASE | EDGE_SILHOUETTE) != 0).count();
    assert_eq!(crease_or_silhouette, 0, "degenerate normals made lines: {flags:?}");
    let coverage = reference::ink_coverage(&flags, w, h, &[[1.0; 3]], 1);
    assert!(coverage.iter().flatten().all(|c| c.is_finite()));
}
