//! Interior lines and the speck filter (SPEC §5, "Interior lines"): the GPU's suggestive
//! contours against the CPU's (`gongbi::scene::curvature`, the formulas the kernel mirrors) on
//! the GPU's own depth, the ridges of a crest ring where the CPU finds them, a noisy mesh drawing
//! the interior lines of its smooth twin, strokes under `lines.min_length` not drawn, and the
//! paper preset drawing none.

mod common;

use glam::{Vec3, Vec4Swizzles};
use gongbi::geometry::IndexedMesh;
use gongbi::scene::curvature::{self, Crest, Eye, Segment};
use gongbi::scene::{Lights, Material, Mesh};
use gongbi::style::LineMethod;
use gongbi::{shapes, Camera, Renderer, Style};

const W: u32 = 320;
const H: u32 = 320;

/// A unit sphere (poles on ±y) with a smooth bump around +y, `r = 1 + 0.4 exp(−θ²/0.3²)`,
/// and `noise` times the seeded small bumps of tests/washes.rs (a scan's noise), its normals
/// made by the loader.
fn bumped_sphere(noise: f32) -> Mesh {
    let bumps = common::scan_bumps();
    common::displaced_sphere("bumped sphere", 160, 80, |d| {
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let bump = 0.4 * (-(theta * theta) / (0.3 * 0.3)).exp();
        1.0 + bump + noise * common::scan_noise(&bumps, d)
    })
}

/// A disc of radius 2 in the xz plane (a polar grid) lifted into a ring-shaped crest,
/// `y = 0.25 exp(−(ρ − 1)² / 0.3²)`.
fn crest_ring() -> Mesh {
    sampled_crest_ring(0.0, "crest ring")
}

/// [`crest_ring`]'s surface, each vertex moved along it by up to `jitter` of the spacing in
/// angle and of the ring spacing in radius (seeded; 0: the regular grid).
fn sampled_crest_ring(jitter: f32, name: &str) -> Mesh {
    let (rings, around) = (90u32, 240u32);
    let mut seed = 0x2545_F491u32;
    let mut random = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed as f32 / u32::MAX as f32 * 2.0 - 1.0
    };
    let height = |rho: f32| 0.25 * (-(rho - 1.0) * (rho - 1.0) / 0.09).exp();
    let mut positions = vec![Vec3::new(0.0, height(0.0), 0.0)];
    for i in 1..=rings {
        for j in 0..around {
            let moved = jitter * random() * f32::from(i < rings);
            let rho = (2.0 * (i as f32 + moved) / rings as f32).max(0.5 / rings as f32);
            let a = (j as f32 + jitter * random()) / around as f32 * std::f32::consts::TAU;
            positions.push(Vec3::new(rho * a.cos(), height(rho), -rho * a.sin()));
        }
    }
    let at = |i: u32, j: u32| if i == 0 { 0 } else { 1 + (i - 1) * around + j % around };
    let mut triangles = Vec::new();
    for j in 0..around {
        triangles.push([at(0, 0), at(1, j), at(1, j + 1)]);
    }
    for i in 1..rings {
        for j in 0..around {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    shapes::mesh(name, &IndexedMesh::from_triangles(positions, &triangles), 0).unwrap()
}

/// The gongbi preset with only the interior line types in `on` drawn (0 suggestive, 1 ridge,
/// 2 valley), no speck filter.
fn interior_only(on: &[usize]) -> Style {
    let mut style = Style::gongbi();
    style.lines.silhouette.enabled = false;
    style.lines.crease.enabled = false;
    style.lines.material.enabled = false;
    style.lines.min_length = 0.0;
    // The bumped sphere's suggestive contours are 4 to 90 strong (the preset draws from 64).
    style.lines.suggestive.threshold = 8.0;
    for (k, line) in [&mut style.lines.suggestive, &mut style.lines.ridge, &mut style.lines.valley]
        .into_iter()
        .enumerate()
    {
        line.enabled = on.contains(&k);
    }
    style
}

/// The renderer's curvature of `mesh` for `style`: on its shading field smoothed as the style
/// shades (what the renderer uploads).
fn cpu_curvature(mesh: &Mesh, style: &Style) -> (Vec<curvature::VertexCurvature>, Vec<u32>) {
    let field = gongbi::smoothing::smooth_shading(mesh, style.shading.smoothing);
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
    let normals: Vec<[f32; 3]> = field.iter().map(|f| [f[0], f[1], f[2]]).collect();
    (curvature::curvatures(&positions, &normals, &mesh.indices), mesh.indices.clone())
}

/// Renders `mesh` from `camera` with `style` and reads back the interior coverage and the
/// G-buffer's linear depth.
fn render(mesh: &Mesh, style: Style, camera: &Camera) -> (Vec<[u8; 4]>, Vec<f32>) {
    render_at(mesh, style, camera, W, H)
}

/// [`render`] at `w` × `h`.
fn render_at(
    mesh: &Mesh,
    style: Style,
    camera: &Camera,
    w: u32,
    h: u32,
) -> (Vec<[u8; 4]>, Vec<f32>) {
    let ctx = common::context();
    let scene = common::one_mesh_scene(mesh.clone(), Material::default(), Lights::default());
    let mut renderer: Renderer = common::renderer(&ctx, &scene, w, h, style);
    renderer.render(camera).unwrap();
    let coverage = renderer.read_interior().unwrap();
    let depth = renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0]).collect();
    drop(renderer);
    common::assert_silent(&ctx.validation());
    (coverage, depth)
}

/// A point of the world on the frame: its pixel (x, y, with y down) and its view depth.
fn project(camera: &Camera, p: Vec3) -> Option<(f32, f32, f32)> {
    project_at(camera, p, W, H)
}

/// [`project`] on a frame of `w` × `h`.
fn project_at(camera: &Camera, p: Vec3, w: u32, h: u32) -> Option<(f32, f32, f32)> {
    let view = camera.view().transform_point3(p);
    let clip = camera.proj(w as f32 / h as f32) * view.extend(1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xy() / clip.w;
    Some(((ndc.x * 0.5 + 0.5) * w as f32, (ndc.y * 0.5 + 0.5) * h as f32, -view.z))
}

/// Points every half pixel or so along each segment, with the segment's smaller strength.
fn samples(segments: &[Segment], camera: &Camera) -> Vec<(f32, f32, f32, f32)> {
    let mut out = Vec::new();
    for s in segments {
        let (a, b) = (Vec3::from(s.a), Vec3::from(s.b));
        let (Some(pa), Some(pb)) = (project(camera, a), project(camera, b)) else { continue };
        let n = ((pa.0 - pb.0).hypot(pa.1 - pb.1) * 2.0).ceil().max(1.0) as usize;
        for k in 0..=n {
            if let Some((x, y, z)) = project(camera, a.lerp(b, k as f32 / n as f32)) {
                out.push((x, y, z, s.strength[0].min(s.strength[1])));
            }
        }
    }
    out
}

/// Precision and recall of the GPU's coverage in `channel` against the CPU's segments: the
/// share of covered pixels within `reach` px of a CPU sample, and the share of the visible
/// samples at full ink (strength at least twice `threshold`) with a covered pixel within 1 px.
fn agreement(
    coverage: &[[u8; 4]],
    depth: &[f32],
    channel: usize,
    cpu: &[(f32, f32, f32, f32)],
    threshold: f32,
    reach: f32,
) -> (f64, f64, usize, usize) {
    let covered = |x: i32, y: i32| {
        (0..W as i32).contains(&x)
            && (0..H as i32).contains(&y)
            && coverage[(y as u32 * W + x as u32) as usize][channel] > 0
    };
    let mut near = vec![false; (W * H) as usize];
    let r = reach.ceil() as i32;
    for &(x, y, _, _) in cpu {
        for dy in -r..=r {
            for dx in -r..=r {
                let (px, py) = (x.floor() as i32 + dx, y.floor() as i32 + dy);
                let centre = (px as f32 + 0.5 - x).hypot(py as f32 + 0.5 - y);
                if centre <= reach && (0..W as i32).contains(&px) && (0..H as i32).contains(&py) {
                    near[(py as u32 * W + px as u32) as usize] = true;
                }
            }
        }
    }
    let gpu: Vec<usize> = (0..(W * H) as usize).filter(|&i| coverage[i][channel] > 0).collect();
    let precise = gpu.iter().filter(|&&i| near[i]).count();
    let mut strong = 0;
    let mut found = 0;
    for &(x, y, z, strength) in cpu {
        let (px, py) = (x.floor() as i32, y.floor() as i32);
        if strength < 2.0 * threshold
            || !(0..W as i32).contains(&px)
            || !(0..H as i32).contains(&py)
        {
            continue;
        }
        let d = depth[(py as u32 * W + px as u32) as usize];
        if !(d > 0.0 && (d - z).abs() <= 0.01 * z) {
            continue; // hidden, or off the model
        }
        strong += 1;
        found += (-1..=1).any(|dy| (-1..=1).any(|dx| covered(px + dx, py + dy))) as usize;
    }
    let precision = precise as f64 / gpu.len().max(1) as f64;
    let recall = found as f64 / strong.max(1) as f64;
    (precision, recall, gpu.len(), strong)
}

fn side_camera() -> Camera {
    Camera { eye: Vec3::new(3.4, 0.9, 1.6), ..common::front_camera(3.8, 40.0) }
}

#[test]
fn suggestive_contours_are_where_the_cpu_finds_them() {
    // The bump's flank, seen from the side, has suggestive contours (where it turns from the
    // eye); the GPU's lie on the CPU's and the CPU's strong ones are all drawn where seen.
    let mesh = bumped_sphere(0.0);
    let style = interior_only(&[0]);
    let camera = side_camera();
    let threshold = style.lines.suggestive.threshold;
    let (curv, indices) = cpu_curvature(&mesh, &style);
    let cpu =
        curvature::suggestive_segments(&curv, &indices, Eye::Point(camera.eye.into()), threshold);
    let (coverage, depth) = render(&mesh, style, &camera);
    let cpu = samples(&cpu, &camera);
    let (precision, recall, gpu, strong) = agreement(&coverage, &depth, 0, &cpu, threshold, 2.0);
    eprintln!("suggestive: {gpu} px, {strong} strong samples: precision {precision:.3}, recall {recall:.3}");
    assert!(gpu > 60 && strong > 100, "too little to compare: {gpu} px, {strong} samples");
    assert!(precision >= 0.98, "precision {precision:.3}");
    assert!(recall >= 0.95, "recall {recall:.3}");
    // No other type is drawn.
    assert!(coverage.iter().all(|c| c[1] == 0 && c[2] == 0));
}

#[test]
fn a_crest_ring_has_its_ridge_on_the_ring() {
    // The ring's crest is a ridge at ρ = 1 (by symmetry k_max is largest there): the GPU draws
    // the CPU's ridge segments, and those lie on the ring.
    let mesh = crest_ring();
    let mut style = interior_only(&[1]);
    // The ring's crest at the preset's smoothing is k·D ≈ 18: a threshold it passes at twice.
    style.lines.ridge.threshold = 6.0;
    let camera = Camera { eye: Vec3::new(0.0, 3.2, 2.6), ..common::front_camera(4.0, 45.0) };
    let threshold = style.lines.ridge.threshold;
    let (curv, indices) = cpu_curvature(&mesh, &style);
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
    let ridges = curvature::crest_segments(&positions, &curv, &indices, Crest::Ridge, threshold);
    assert!(!ridges.is_empty());
    for s in &ridges {
        for p in [s.a, s.b] {
            let rho = (p[0] * p[0] + p[2] * p[2]).sqrt();
            assert!((rho - 1.0).abs() < 0.05, "a ridge at ρ = {rho}");
        }
    }
    let (coverage, depth) = render(&mesh, style, &camera);
    let cpu = samples(&ridges, &camera);
    let (precision, recall, gpu, strong) = agreement(&coverage, &depth, 1, &cpu, threshold, 2.0);
    eprintln!(
        "ridge: {gpu} px, {strong} strong samples: precision {precision:.3}, recall {recall:.3}"
    );
    assert!(gpu > 100 && strong > 100, "too little to compare: {gpu} px, {strong} samples");
    assert!(precision >= 0.98, "precision {precision:.3}");
    assert!(recall >= 0.95, "recall {recall:.3}");
}

/// Of the pixels covered in `a`'s interior lines, the share with one covered in `b` within
/// `reach` px.
fn covered_near(a: &[[u8; 4]], b: &[[u8; 4]], reach: i32) -> (f64, usize) {
    let on = |c: &[u8; 4]| c[0] > 0 || c[1] > 0 || c[2] > 0;
    let mut total = 0;
    let mut near = 0;
    for y in 0..H as i32 {
        for x in 0..W as i32 {
            if !on(&a[(y as u32 * W + x as u32) as usize]) {
                continue;
            }
            total += 1;
            near += (-reach..=reach).any(|dy| {
                (-reach..=reach).any(|dx| {
                    let (qx, qy) = (x + dx, y + dy);
                    (0..W as i32).contains(&qx)
                        && (0..H as i32).contains(&qy)
                        && on(&b[(qy as u32 * W + qx as u32) as usize])
                })
            }) as usize;
        }
    }
    (near as f64 / total.max(1) as f64, total)
}

#[test]
fn a_noisy_sphere_draws_the_interior_lines_of_its_smooth_twin() {
    // The scan's noise (tests/washes.rs's bumps) on the bumped sphere: found on the smoothed
    // field, its interior lines are the smooth twin's (at least 80 % of each within 3 px of
    // the other's); found on the mesh's own normals they are many more, all over the surface.
    let camera = side_camera();
    let style = interior_only(&[0, 1, 2]);
    let (smooth, _) = render(&bumped_sphere(0.0), style.clone(), &camera);
    let (noisy, _) = render(&bumped_sphere(0.02), style.clone(), &camera);
    let raw_style = Style { shading: gongbi::style::Shading { smoothing: 0.0 }, ..style };
    let (raw, _) = render(&bumped_sphere(0.02), raw_style, &camera);
    let (noisy_near, noisy_px) = covered_near(&noisy, &smooth, 3);
    let (smooth_near, smooth_px) = covered_near(&smooth, &noisy, 3);
    let (_, raw_px) = covered_near(&raw, &smooth, 3);
    eprintln!(
        "smooth {smooth_px} px, noisy {noisy_px} px ({noisy_near:.3} near the smooth's, \
         {smooth_near:.3} of the smooth's near them), unsmoothed {raw_px} px"
    );
    assert!(smooth_px > 50, "the smooth twin draws {smooth_px} px");
    assert!(noisy_near >= 0.8, "{noisy_near:.3} of the noisy lines near the smooth's");
    assert!(smooth_near >= 0.8, "{smooth_near:.3} of the smooth lines near the noisy's");
    assert!(raw_px >= 2 * smooth_px, "unsmoothed {raw_px} px against {smooth_px}");
}

/// A big sphere and, beside it, a tiny one: its outline a few pixels around, a speck.
fn sphere_and_speck() -> gongbi::Scene {
    let big = shapes::uv_sphere(Vec3::new(-0.3, 0.0, 0.0), 0.8, 64, 32);
    let speck = shapes::uv_sphere(Vec3::new(0.85, 0.6, 0.0), 0.02, 12, 6);
    gongbi::Scene {
        meshes: vec![
            shapes::mesh("big", &big, 0).unwrap(),
            shapes::mesh("speck", &speck, 0).unwrap(),
        ],
        materials: vec![Material::default()],
        textures: Vec::new(),
        lights: Lights::default(),
    }
}

#[test]
fn strokes_under_the_minimum_length_are_not_drawn() {
    // The tiny sphere's outline is a loop about 16 px around at 320 px (a speck); the big
    // sphere's is hundreds. With min_length 64 px at 1080 p (19 px here: the loop has fewer
    // pixels than that) the speck's ink goes and the big outline stays, in both line methods.
    let ctx = common::context();
    let scene = sphere_and_speck();
    let camera = common::front_camera(3.0, 45.0);
    let speck_centre = project(&camera, Vec3::new(0.85, 0.6, 0.0)).unwrap();
    let in_speck = |i: usize| {
        let (x, y) = ((i as u32 % W) as f32 + 0.5, (i as u32 / W) as f32 + 0.5);
        (x - speck_centre.0).hypot(y - speck_centre.1) < 6.0
    };
    for method in [LineMethod::Screen, LineMethod::Object] {
        let ink = |min_length: f32| {
            let mut style = Style::gongbi();
            style.lines.method = method;
            style.lines.min_length = min_length;
            let mut renderer = common::renderer(&ctx, &scene, W, H, style);
            renderer.render(&camera).unwrap();
            let lines: Vec<bool> = match method {
                LineMethod::Screen => {
                    renderer.read_edges().unwrap().iter().map(|f| f & 7 != 0).collect()
                }
                LineMethod::Object => renderer
                    .read_contours()
                    .unwrap()
                    .iter()
                    .map(|c| c.iter().any(|&v| v > 0))
                    .collect(),
            };
            let speck = (0..lines.len()).filter(|&i| lines[i] && in_speck(i)).count();
            let rest = (0..lines.len()).filter(|&i| lines[i] && !in_speck(i)).count();
            (speck, rest)
        };
        let (speck_kept, rest_kept) = ink(0.0);
        let (speck_cut, rest_cut) = ink(64.0);
        eprintln!(
            "{method:?}: without the filter {speck_kept} speck px, {rest_kept} others; with it \
             {speck_cut} and {rest_cut}"
        );
        assert!(speck_kept > 0, "{method:?}: the speck has no ink to take off");
        assert_eq!(speck_cut, 0, "{method:?}: the speck's ink stays");
        assert!(rest_cut * 100 >= rest_kept * 98, "{method:?}: {rest_cut} of {rest_kept} kept");
    }
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_paper_preset_draws_no_interior_line_and_runs_neither_pass() {
    let ctx = common::context();
    let scene = common::one_mesh_scene(bumped_sphere(0.0), Material::default(), Lights::default());
    let mut renderer = common::renderer(&ctx, &scene, W, H, Style::paper());
    renderer.render(&side_camera()).unwrap();
    assert!(!renderer.passes_run().interior);
    assert!(renderer.read_interior().unwrap().iter().all(|c| *c == [0; 4]));
    // Switched on in a style, the same renderer draws them.
    let mut style = Style::paper();
    style.lines.suggestive.enabled = true;
    renderer.set_style(style).unwrap();
    renderer.render(&side_camera()).unwrap();
    assert!(renderer.read_interior().unwrap().iter().any(|c| c[0] > 0));
    drop(renderer);
    common::assert_silent(&ctx.validation());
}

#[test]
fn the_svg_draws_the_png_s_interior_lines() {
    // The vector ink's suggestive contours (gongbi::vector, found on the CPU from the same
    // curvature) lie on the frame's own: every point of their polylines within 2 px of a pixel
    // the GPU's suggestive contours cover.
    let mesh = bumped_sphere(0.0);
    let style = interior_only(&[0]);
    let camera = side_camera();
    let scene = common::one_mesh_scene(mesh.clone(), Material::default(), Lights::default());
    let (coverage, depth) = render(&mesh, style.clone(), &camera);
    let lines = gongbi::vector::VectorLines::of(&scene, &camera, (W, H), &depth, &style);
    let suggestive: Vec<[f32; 2]> = lines
        .groups
        .iter()
        .filter(|(kind, _)| *kind == gongbi::vector::LineType::Suggestive)
        .flat_map(|(_, polylines)| polylines.iter().flat_map(|l| l.points.clone()))
        .collect();
    assert!(lines.groups.iter().all(|(kind, _)| *kind == gongbi::vector::LineType::Suggestive));
    assert!(suggestive.len() >= 10, "{} points", suggestive.len());
    let covered = |x: i32, y: i32| {
        (0..W as i32).contains(&x)
            && (0..H as i32).contains(&y)
            && coverage[(y as u32 * W + x as u32) as usize][0] > 0
    };
    let near_ink = suggestive
        .iter()
        .filter(|p| {
            let (x, y) = (p[0].floor() as i32, p[1].floor() as i32);
            (-2..=2).any(|dy| (-2..=2).any(|dx| covered(x + dx, y + dy)))
        })
        .count();
    assert_eq!(near_ink, suggestive.len(), "SVG points off the PNG's lines");
    let svg = lines.to_svg(&style);
    assert!(svg.contains("<g id=\"suggestive\""), "{svg}");
}

/// The crest ring's ridge (at ρ = 1) seen from above, its ink's mean width in px in each of
/// The camera the crest rings are seen from: above, a little tilted.
fn ring_camera() -> Camera {
    Camera {
        eye: Vec3::new(0.0, 4.2, 0.4),
        target: Vec3::new(0.0, 0.25, 0.0),
        ..common::front_camera(4.0, 45.0)
    }
}

/// The crest rings' crest (radius 1 at height 0.25) on a `size` px square frame from `camera`,
/// a point every half degree.
fn ring_on_frame(camera: &Camera, size: u32) -> Vec<(f32, f32)> {
    (0..720)
        .map(|k| {
            let a = k as f32 / 720.0 * std::f32::consts::TAU;
            let p = project_at(camera, Vec3::new(a.cos(), 0.25, -a.sin()), size, size).unwrap();
            (p.0, p.1)
        })
        .collect()
}

/// The ridge's inked pixels of a `size` px square frame's interior coverage: their centres and
/// their ink (0 to 1).
fn ridge_pixels(coverage: &[[u8; 4]], size: u32) -> Vec<(f32, f32, f64)> {
    let at = |i: usize| ((i as u32 % size) as f32 + 0.5, (i as u32 / size) as f32 + 0.5);
    let inked = coverage.iter().enumerate().filter(|(_, c)| c[1] > 0);
    inked.map(|(i, c)| (at(i).0, at(i).1, f64::from(c[1]) / 255.0)).collect()
}

/// The point of `ring` nearest (`x`, `y`): its index and how far it is.
fn nearest_on_ring(ring: &[(f32, f32)], x: f32, y: f32) -> (usize, f32) {
    ring.iter()
        .enumerate()
        .map(|(k, &(rx, ry))| (k, (rx - x).hypot(ry - y)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// `BINS` arcs of the ring, from `style` (the ridge alone, at a threshold the crest passes), on
/// a frame of `SIZE` px square: large enough that the line is a few pixels wide.
fn ring_widths(style_of: impl Fn(&mut Style)) -> Vec<f64> {
    const BINS: usize = 72;
    const SIZE: u32 = 720;
    let mesh = crest_ring();
    let mut style = interior_only(&[1]);
    style.lines.ridge.threshold = 6.0;
    // The widest line (2.7 px at this size), so that its profile is more than a pixel's shade.
    style.lines.ridge.width = 4.0;
    style_of(&mut style);
    let camera = ring_camera();
    let ring = ring_on_frame(&camera, SIZE);
    let (coverage, _) = render_at(&mesh, style, &camera, SIZE, SIZE);
    let mut ink = vec![0.0f64; BINS];
    for (x, y, w) in ridge_pixels(&coverage, SIZE) {
        let (k, d) = nearest_on_ring(&ring, x, y);
        assert!(d < 10.0, "ridge ink {d:.1} px off the ring at ({x}, {y})");
        ink[k * BINS / ring.len()] += w;
    }
    // Ink per px of the ring's length: the line's mean width there.
    (0..BINS)
        .map(|b| {
            let per = ring.len() / BINS;
            let length: f32 = (b * per..(b + 1) * per)
                .map(|k| {
                    let (p, q) = (ring[k], ring[(k + 1) % ring.len()]);
                    (q.0 - p.0).hypot(q.1 - p.1)
                })
                .sum();
            ink[b] / f64::from(length)
        })
        .collect()
}

#[test]
fn a_crest_is_one_stroke_drawn_with_its_profile_along_it() {
    // The ring's ridge is one closed line of ~240 segments of 1 to 2 px. Chained, it is one
    // stroke, opened at one place (a loop has to start somewhere): `even` draws it one width
    // all round; `orchid` swells to the middle of the stroke, opposite the opening, and thins
    // towards the opening. Unchained, each segment would be a stroke of its own: drawn at a
    // point's width everywhere by `orchid`, and dropped by a minimum length of a few pixels.
    let even = ring_widths(|s| s.lines.ridge.profile = gongbi::style::StrokeProfile::Even);
    let orchid = ring_widths(|s| {
        s.lines.ridge.profile = gongbi::style::StrokeProfile::Orchid;
        s.lines.stroke_taper = 40.0;
    });
    let mut sorted = even.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    eprintln!("even: {even:.2?}\norchid: {orchid:.2?}");
    assert!(median > 2.0, "the ridge is hardly drawn: {median:.2} px");
    assert!(sorted[0] > 0.75 * median && sorted[sorted.len() - 1] < 1.3 * median, "{even:.2?}");
    let (widest, &most) = orchid.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap();
    let (thinnest, &least) = orchid.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).unwrap();
    assert!(most > 1.1 * median, "orchid's middle {most:.2} px, even {median:.2}");
    assert!(least < 0.8 * median, "orchid's ends {least:.2} px, even {median:.2}");
    let apart = (widest as i64 - thinnest as i64).rem_euclid(orchid.len() as i64);
    let apart = apart.min(orchid.len() as i64 - apart);
    assert!(
        apart >= 24,
        "the widest arc ({widest}) is {apart} arcs from the thinnest ({thinnest})"
    );
    // A minimum length of 24 px at 1080 p (16 px here, several segments) keeps the whole
    // stroke.
    let kept = ring_widths(|s| {
        s.lines.ridge.profile = gongbi::style::StrokeProfile::Even;
        s.lines.min_length = 24.0;
    });
    let (a, b): (f64, f64) = (kept.iter().sum(), even.iter().sum());
    assert!(a > 0.97 * b, "{a:.1} of {b:.1} px of ink kept under min_length");
}

#[test]
fn a_materials_interior_lines_take_its_width_ink_and_switch() {
    // [materials."NAME"].lines.ridge: the ring's ridge on a material whose ridge is half the
    // style's width carries half the ink all round; in its own ink on the painting where it
    // covers a pixel whole; and a material with its ridges off draws none.
    let half = ring_widths(|s| {
        s.materials = vec![("default".into(), material_ridge(Some(2.0), None, None))];
    });
    let full = ring_widths(|_| {});
    let (h, f) = (half.iter().sum::<f64>(), full.iter().sum::<f64>());
    eprintln!("ridge ink: the material's 2 px {h:.1}, the style's 4 px {f:.1}");
    assert!((0.4..0.6).contains(&(h / f)), "half the width: {:.3} of the ink", h / f);
    let off = ring_widths(|s| {
        s.materials = vec![("default".into(), material_ridge(None, None, Some(false)))];
    });
    assert!(off.iter().all(|&w| w == 0.0), "a material with its ridges off draws none");

    // The ink: a rouge ridge on the painting, where the ridge covers a pixel whole.
    let ctx = common::context();
    let mut style = interior_only(&[1]);
    style.lines.ridge.threshold = 6.0;
    style.lines.ridge.width = 4.0;
    style.materials = vec![("default".into(), material_ridge(None, Some([0.7, 0.1, 0.15]), None))];
    let scene = common::one_mesh_scene(crest_ring(), Material::default(), Lights::default());
    let camera = ring_camera();
    let mut renderer: Renderer = common::renderer(&ctx, &scene, 720, 720, style);
    let image = renderer.render(&camera).unwrap();
    let coverage = renderer.read_interior().unwrap();
    let rouge = [0.7f32, 0.1, 0.15].map(|c| (c * 255.0).round() as i32);
    let full: Vec<usize> = (0..coverage.len()).filter(|&i| coverage[i][1] == 255).collect();
    assert!(full.len() > 50, "{} fully covered ridge pixels", full.len());
    for &i in &full {
        let p = image.get_pixel(i as u32 % 720, i as u32 / 720).0;
        let off = (0..3).map(|k| (p[k] as i32 - rouge[k]).abs()).max().unwrap();
        assert!(off <= 2, "pixel {i}: {p:?} against the material's ink {rouge:?}");
    }
    drop(renderer);
    common::assert_silent(&ctx.validation());
}

/// A material's style with only its ridge's width, ink or switch set.
fn material_ridge(
    width: Option<f32>,
    ink: Option<[f32; 3]>,
    enabled: Option<bool>,
) -> gongbi::style::MaterialStyle {
    let ridge = gongbi::style::LineOverride { width, ink, enabled, profile: None };
    gongbi::style::MaterialStyle {
        lines: gongbi::style::MaterialLines { ridge: Some(ridge), ..Default::default() },
        ..Default::default()
    }
}

/// [`crest_ring`]'s surface sampled irregularly (each vertex moved along it by up to a
/// quarter of the spacing), so that the ridge found on it crosses its triangles at zigzagging
/// places, as a coarse model's crests do.
fn irregular_crest_ring() -> Mesh {
    sampled_crest_ring(0.25, "irregular crest ring")
}

#[test]
fn interior_strokes_are_smoothed_within_their_tolerance() {
    // lines.interior_smoothing: the ridge of an irregularly sampled crest ring zigzags from
    // triangle to triangle; its ink's centre across the ring, in 360 arcs of 3.6 px, bends from
    // arc to arc by a quarter less with the gongbi preset's 2.5 px than unsmoothed (measured:
    // 0.85 -> 0.55 px), and its mean radius stays where it was.
    const SIZE: u32 = 720;
    let mesh = irregular_crest_ring();
    let camera = ring_camera();
    let ring = ring_on_frame(&camera, SIZE);
    let centre = project_at(&camera, Vec3::new(0.0, 0.25, 0.0), SIZE, SIZE).unwrap();
    let course = |smoothing: f32| -> Vec<f64> {
        let mut style = interior_only(&[1]);
        style.lines.ridge.threshold = 6.0;
        style.lines.ridge.width = 2.0;
        style.lines.interior_smoothing = smoothing;
        let (coverage, _) = render_at(&mesh, style, &camera, SIZE, SIZE);
        const BINS: usize = 360;
        let (mut ink, mut moment) = (vec![0.0f64; BINS], vec![0.0f64; BINS]);
        for (x, y, w) in ridge_pixels(&coverage, SIZE) {
            let (k, _) = nearest_on_ring(&ring, x, y);
            // Its distance from the ring's centre on the frame, less the ring's there.
            let (rx, ry) = ring[k];
            let off = (x - centre.0).hypot(y - centre.1) - (rx - centre.0).hypot(ry - centre.1);
            ink[k * BINS / ring.len()] += w;
            moment[k * BINS / ring.len()] += w * f64::from(off);
        }
        let inked = ink.iter().filter(|&&w| w > 0.5).count();
        assert!(inked >= BINS * 9 / 10, "the ridge is drawn in {inked} of {BINS} arcs: {ink:.1?}");
        ink.iter().zip(&moment).map(|(&w, m)| if w > 0.5 { m / w } else { f64::NAN }).collect()
    };
    // How much the ink's course bends from arc to arc: the median of |c[k-1] - 2 c[k] + c[k+1]|
    // over three inked arcs in a row (a median, so that where the ridge breaks into pieces
    // side by side the step between them does not count).
    let wander = |c: &[f64]| {
        let n = c.len();
        let mut bends: Vec<f64> = (0..n)
            .map(|k| (c[(k + n - 1) % n], c[k], c[(k + 1) % n]))
            .filter(|(a, b, d)| !(a.is_nan() || b.is_nan() || d.is_nan()))
            .map(|(a, b, d)| (a - 2.0 * b + d).abs())
            .collect();
        bends.sort_by(f64::total_cmp);
        bends[bends.len() / 2]
    };
    let mean = |c: &[f64]| {
        let inked: Vec<f64> = c.iter().copied().filter(|v| !v.is_nan()).collect();
        inked.iter().sum::<f64>() / inked.len() as f64
    };
    let raw = course(0.0);
    let smooth = course(2.5);
    let (w0, w1) = (wander(&raw), wander(&smooth));
    let (m0, m1) = (mean(&raw), mean(&smooth));
    eprintln!("the ridge wanders {w0:.3} px unsmoothed, {w1:.3} px smoothed; mean offset {m0:.3} -> {m1:.3} px");
    assert!(w0 > 0.5, "the irregular ring's ridge should zigzag: {w0:.3} px");
    assert!(w1 < 0.75 * w0, "smoothed {w1:.3} px against {w0:.3}");
    assert!((m1 - m0).abs() < 0.3, "the ridge moved {:.3} px", m1 - m0);
}

#[test]
fn the_water_line_beside_an_interior_line_takes_its_share() {
    // water_line.inner: beside the interior lines (the bumped sphere's suggestive contours and
    // valleys, seen from the side) the water line is that share of its width. The light it adds
    // to the painting (against the same frame without a water line), more than 8 px inside the
    // sphere's outline (whose own water line is the outline's), at 0.35 is at most 0.6 of what
    // it adds at 1, and at least something.
    let ctx = common::context();
    let scene = common::one_mesh_scene(bumped_sphere(0.0), Material::default(), Lights::default());
    let paint = |water: Option<f32>| {
        let mut style = interior_only(&[0, 2]);
        style.water_line.enabled = water.is_some();
        style.water_line.variation = 0.0;
        style.water_line.inner = water.unwrap_or(1.0);
        let mut renderer: Renderer = common::renderer(&ctx, &scene, W, H, style);
        let image = renderer.render(&side_camera()).unwrap();
        let depth: Vec<f32> =
            renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0]).collect();
        (image, depth)
    };
    let ((none, depth), (share, _), (full, _)) = (paint(None), paint(Some(0.35)), paint(Some(1.0)));
    common::assert_silent(&ctx.validation());
    // The model's pixels with all of the model 8 px around them.
    let on = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < i64::from(W)
            && y < i64::from(H)
            && depth[(y * i64::from(W) + x) as usize] > 0.0
    };
    let inside = |x: i64, y: i64| (-8..=8).all(|dy| (-8..=8).all(|dx| on(x + dx, y + dy)));
    let lum = |p: &image::Rgba<u8>| {
        0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
    };
    let light = |image: &image::RgbaImage| -> f64 {
        let mut sum = 0.0;
        for (x, y, p) in image.enumerate_pixels() {
            if inside(i64::from(x), i64::from(y)) {
                sum += (lum(p) - lum(none.get_pixel(x, y))).max(0.0);
            }
        }
        sum
    };
    let (a, b) = (light(&share), light(&full));
    eprintln!("the water line's light beside the interior lines: {a:.0} at 0.35, {b:.0} at 1");
    assert!(b > 1000.0, "no water line beside the interior lines: {b:.0}");
    assert!(a > 0.0 && a <= 0.6 * b, "{a:.0} at 0.35 against {b:.0} at 1");
}
