//! Vector ink (SPEC §5): the frame's visible lines as SVG, for print, pen plotters and
//! illustration tools.
//!
//! [`VectorLines::of_frame`] (what `gongbi render --svg` writes) draws the frame as the
//! renderer drew it: its brush strokes ([`crate::frame::renderer::Renderer::read_strokes`]: the
//! interior lines, and the outlines with `lines.method = "object"`) are the stroke stage's own,
//! read back from the GPU: the same chains and breaks, each stroke's joints on its smoothed
//! path, its width at each joint the raster frame's in its profile, its specks dropped. Each is
//! a filled outline (round ends; a closed stroke two rings, even-odd), an interior stroke in
//! its ink load's opacity. With the screen-space method the outlines are pixels, not strokes,
//! and the SVG finds them as [`VectorLines::of`] does.
//!
//! [`VectorLines::of`] finds every line on the mesh itself, whatever the style's
//! `lines.method`: silhouettes and open boundaries, convex and concave creases below the
//! style's angles, and material boundaries (both faces seen, their materials differ), classified
//! as [`crate::check::ground_truth`] classifies them. Each edge is sampled every half pixel on screen
//! and each sample tested against the frame's own depth buffer with the object-space method's
//! visibility test; a run of visible samples is a segment. Segments of one line type that
//! meet end to end are chained into polylines, and each polyline is simplified within 0.25 px
//! (Douglas–Peucker). Coordinates are the PNG's pixels (`viewBox = 0 0 W H`, y down).
//!
//! In the SVG, each line type is a `<g>` whose `id` names it (`silhouette`, `crease-convex`,
//! `crease-concave`, `material`), stroked with the style's ink and width for that type (the
//! widths scaled to the frame's height and capped as the raster lines are), round caps and
//! joins. A line takes its material's line style (`[materials."NAME"].lines`, the first seen
//! face's material): a material whose style differs is a `<g>` of its own inside its type's,
//! with a `class` naming the material. With `lines.taper` an open polyline found on the mesh
//! is a filled outline instead, thinning linearly to nothing over the taper's length towards
//! both its ends (closed ones keep their width); brush strokes take their profiles instead.
//!
//! The interior lines the style draws (SPEC §5, "Interior lines": `suggestive`, `ridge`,
//! `valley` groups) are found by [`VectorLines::of`] as the renderer finds them, from the same
//! curvature, at least as strong as their thresholds, in their material's style
//! (`[materials."NAME"].lines.ridge`…), and drawn whole (the PNG fades a line in over 1.5 times
//! its threshold). `lines.min_length` takes specks out as the PNG does: an interior polyline
//! shorter than it, and outline polylines that, with the outline polylines they touch, are
//! shorter together (a scan's silhouettes chain into short polylines that are still the
//! outline).

use std::collections::HashMap;
use std::fmt::Write as _;

use glam::{DVec2, DVec3};

use crate::check::ground_truth::{each_line, EdgeThresholds, Line, Raster, Viewer};
use crate::scene::camera::Camera;
use crate::scene::Scene;
use crate::style::{LineType as LineStyle, Style, MAX_LINE_WIDTH_PX};

/// The distance within which a polyline is simplified, in pixels.
pub const SIMPLIFY_PX: f64 = 0.25;

/// A line type of the vector ink.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LineType {
    /// Silhouettes and open boundaries.
    Silhouette,
    /// Convex creases (ridges).
    ConvexCrease,
    /// Concave creases (valleys).
    ConcaveCrease,
    /// Material boundaries.
    Material,
    /// Suggestive contours (interior lines).
    Suggestive,
    /// Ridges (interior lines).
    Ridge,
    /// Valleys (interior lines).
    Valley,
}

impl LineType {
    /// Every type, in the SVG's order.
    pub const ALL: [LineType; 7] = [
        LineType::Silhouette,
        LineType::ConvexCrease,
        LineType::ConcaveCrease,
        LineType::Material,
        LineType::Suggestive,
        LineType::Ridge,
        LineType::Valley,
    ];

    /// The `id` of the type's `<g>`.
    pub fn id(self) -> &'static str {
        match self {
            LineType::Silhouette => "silhouette",
            LineType::ConvexCrease => "crease-convex",
            LineType::ConcaveCrease => "crease-concave",
            LineType::Material => "material",
            LineType::Suggestive => "suggestive",
            LineType::Ridge => "ridge",
            LineType::Valley => "valley",
        }
    }

    fn of(line: Line) -> Option<LineType> {
        match line {
            Line::Silhouette => Some(LineType::Silhouette),
            Line::Crease { concave: false } => Some(LineType::ConvexCrease),
            Line::Crease { concave: true } => Some(LineType::ConcaveCrease),
            Line::Seen => Some(LineType::Material),
        }
    }

    /// The style's line for the type.
    fn style(self, style: &Style) -> LineStyle {
        match self {
            LineType::Silhouette => style.lines.silhouette,
            LineType::ConvexCrease | LineType::ConcaveCrease => style.lines.crease,
            LineType::Material => style.lines.material,
            LineType::Suggestive | LineType::Ridge | LineType::Valley => {
                let k = self as usize - LineType::Suggestive as usize;
                let line = style.lines.interior()[k];
                LineStyle {
                    enabled: line.enabled,
                    width: line.width,
                    ink: line.ink,
                    profile: line.profile,
                }
            }
        }
    }

    /// The line for the type of material `name` in `style` (its overrides applied).
    fn style_of(self, style: &Style, name: &str) -> LineStyle {
        let lines = style.resolve(name).lines;
        match self {
            LineType::Silhouette => lines[0],
            LineType::ConvexCrease | LineType::ConcaveCrease => lines[1],
            LineType::Material => lines[2],
            LineType::Suggestive | LineType::Ridge | LineType::Valley => {
                style.resolve(name).interior[self as usize - LineType::Suggestive as usize]
            }
        }
    }
}

/// No specks (`lines.min_length`, as the PNG's strokes): an interior line's polyline shorter than
/// `min_length` pixels is dropped; an outline's (silhouettes, creases, material boundaries) only
/// when it and the outline polylines it touches (within a pixel, end to line) are together
/// shorter: a scan's contour breaks into short polylines that are still the outline.
fn drop_specks(groups: &mut Vec<(LineType, Vec<Polyline>)>, min_length: f64) {
    if min_length <= 1.0 {
        return;
    }
    let length = |points: &[[f32; 2]]| -> f64 {
        points.windows(2).map(|w| f64::from((w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))).sum()
    };
    let interior = |kind: LineType| kind >= LineType::Suggestive;
    // The outline polylines, their segments in a grid of 8 px cells.
    let outlines: Vec<(usize, usize)> = groups
        .iter()
        .enumerate()
        .filter(|(_, (kind, _))| !interior(*kind))
        .flat_map(|(g, (_, lines))| (0..lines.len()).map(move |i| (g, i)))
        .collect();
    const CELL: f32 = 8.0;
    let cell = |p: [f32; 2]| ((p[0] / CELL).floor() as i32, (p[1] / CELL).floor() as i32);
    let mut grid: HashMap<(i32, i32), Vec<(usize, usize)>> = HashMap::new();
    for (k, &(g, i)) in outlines.iter().enumerate() {
        let points = &groups[g].1[i].points;
        for (s, w) in points.windows(2).enumerate() {
            let (a, b) = (cell(w[0]), cell(w[1]));
            for x in a.0.min(b.0)..=a.0.max(b.0) {
                for y in a.1.min(b.1)..=a.1.max(b.1) {
                    grid.entry((x, y)).or_default().push((k, s));
                }
            }
        }
    }
    // Union-find over the outline polylines that touch.
    let mut parent: Vec<usize> = (0..outlines.len()).collect();
    fn root(parent: &mut [usize], mut k: usize) -> usize {
        while parent[k] != k {
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        k
    }
    for (k, &(g, i)) in outlines.iter().enumerate() {
        let points = &groups[g].1[i].points;
        for end in [points[0], points[points.len() - 1]] {
            let (cx, cy) = cell(end);
            let p = DVec2::new(end[0].into(), end[1].into());
            for x in cx - 1..=cx + 1 {
                for y in cy - 1..=cy + 1 {
                    for &(other, s) in grid.get(&(x, y)).map_or(&[][..], Vec::as_slice) {
                        if other == k {
                            continue;
                        }
                        let (og, oi) = outlines[other];
                        let q = &groups[og].1[oi].points;
                        let a = DVec2::new(q[s][0].into(), q[s][1].into());
                        let b = DVec2::new(q[s + 1][0].into(), q[s + 1][1].into());
                        let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12))
                            .clamp(0.0, 1.0);
                        if p.distance(a + t * (b - a)) <= 1.0 {
                            let (r, o) = (root(&mut parent, k), root(&mut parent, other));
                            parent[r] = o;
                        }
                    }
                }
            }
        }
    }
    let mut component = vec![0.0; outlines.len()];
    for (k, &(g, i)) in outlines.iter().enumerate() {
        let r = root(&mut parent, k);
        component[r] += length(&groups[g].1[i].points);
    }
    let mut keep: HashMap<(usize, usize), bool> = HashMap::new();
    for (k, &line) in outlines.iter().enumerate() {
        let r = root(&mut parent, k);
        keep.insert(line, component[r] >= min_length);
    }
    for (g, (kind, lines)) in groups.iter_mut().enumerate() {
        let kind = *kind;
        let mut i = 0;
        lines.retain(|line| {
            let kept = if interior(kind) {
                length(&line.points) >= min_length
            } else {
                keep.get(&(g, i)).copied().unwrap_or(true)
            };
            i += 1;
            kept
        });
    }
    groups.retain(|(_, lines)| !lines.is_empty());
}

/// One polyline of the vector ink.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Polyline {
    /// Its material, an index into [`VectorLines::materials`].
    pub material: usize,
    /// Its points, in pixels.
    pub points: Vec<[f32; 2]>,
    /// A brush stroke's full width at each point, pixels (filled as an outline); empty: the
    /// line type's width all along (stroked).
    pub widths: Vec<f32>,
    /// Its ink's opacity (a brush stroke's ink load; 1 for a line).
    pub opacity: f32,
}

/// The visible lines of one frame, as polylines in pixels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VectorLines {
    /// The frame's width in pixels.
    pub width: u32,
    /// The frame's height in pixels.
    pub height: u32,
    /// The polylines of each line type, in [`LineType::ALL`]'s order (types without a line
    /// left out), each with its material (an index into `materials`).
    pub groups: Vec<(LineType, Vec<Polyline>)>,
    /// The scene's material names, whose styles the lines take.
    pub materials: Vec<String>,
    /// How many mesh edges had a visible part (before chaining): with the paths, how much the
    /// chaining joined.
    pub visible_edges: usize,
}

impl VectorLines {
    /// The visible lines of `scene` seen by `camera` at `width` × `height`, against `depth`,
    /// the frame's linear view depth per pixel (`y · width + x`, 0 = background:
    /// [`crate::frame::renderer::GBufferReadback::surface`]'s x), for the line types `style` draws.
    pub fn of(
        scene: &Scene,
        camera: &Camera,
        size: (u32, u32),
        depth: &[f32],
        style: &Style,
    ) -> VectorLines {
        let mut lines = VectorLines::found(scene, camera, size, depth, style, [true, true]);
        drop_specks(&mut lines.groups, f64::from(style.lines.min_length_px(size.1)));
        lines
    }

    /// The lines of the frame a renderer drew of `scene` from `camera` at `width` × `height`,
    /// as it drew them: its brush strokes (`strokes`, [`crate::frame::renderer::Renderer::read_strokes`]),
    /// each a filled outline of its widths along it in its profile, on its smoothed path, specks
    /// dropped as the frame drops them; and, where the style finds its outlines in screen space
    /// (pixels, not strokes), the outlines [`VectorLines::of`] finds against `depth`, stroked in
    /// their types' widths. `lines.taper` tapers only those.
    pub fn of_frame(
        scene: &Scene,
        camera: &Camera,
        size: (u32, u32),
        depth: &[f32],
        style: &Style,
        strokes: &crate::passes::strokes::FrameStrokes,
    ) -> VectorLines {
        let screen = style.lines.method == crate::style::LineMethod::Screen;
        let mut lines = VectorLines::found(scene, camera, size, depth, style, [screen, false]);
        drop_specks(&mut lines.groups, f64::from(style.lines.min_length_px(size.1)));
        let outlines = [
            LineType::Silhouette,
            LineType::ConvexCrease,
            LineType::ConcaveCrease,
            LineType::Material,
        ];
        let interior = [LineType::Suggestive, LineType::Ridge, LineType::Valley];
        let mut brushed: Vec<(LineType, Polyline)> = Vec::new();
        for (types, list, interior) in
            [(&outlines[..], &strokes.contours, false), (&interior[..], &strokes.interior, true)]
        {
            for stroke in list {
                let Some(&kind) = types.get(stroke.kind() as usize) else { continue };
                let opacity = if interior { (4.0 * stroke.load).min(1.0) } else { 1.0 };
                brushed.push((
                    kind,
                    Polyline {
                        material: stroke.material(),
                        points: stroke.points.clone(),
                        widths: stroke.widths.clone(),
                        opacity,
                    },
                ));
            }
        }
        // In the groups' order, by material within a type as the found lines are.
        brushed.sort_by_key(|(kind, line)| (*kind, line.material));
        for (kind, line) in brushed {
            match lines.groups.iter_mut().find(|(k, _)| *k == kind) {
                Some((_, group)) => group.push(line),
                None => lines.groups.push((kind, vec![line])),
            }
        }
        lines.groups.sort_by_key(|(kind, _)| *kind);
        lines
    }

    /// The lines `of` finds: the outlines (mesh edges) with `types[0]`, the interior lines with
    /// `types[1]`; no speck dropped.
    fn found(
        scene: &Scene,
        camera: &Camera,
        (width, height): (u32, u32),
        depth: &[f32],
        style: &Style,
        types: [bool; 2],
    ) -> VectorLines {
        let thresholds = EdgeThresholds::from(&style.lines);
        let view = camera.view().as_dmat4();
        let proj = camera.proj(width as f32 / height.max(1) as f32).as_dmat4();
        let raster = Raster::new(camera, width, height, depth);
        let mut segments: HashMap<(LineType, usize), Vec<[DVec2; 2]>> = HashMap::new();
        let mut visible_edges = 0;
        let materials: Vec<String> = scene.materials.iter().map(|m| m.name.clone()).collect();
        let name = |m: usize| materials.get(m).map_or("", String::as_str);
        if depth.len() == width as usize * height as usize && !depth.is_empty() {
            let viewer = Viewer::of(camera);
            let mut outline =
                |a: glam::Vec3, b: glam::Vec3, faces: [glam::Vec3; 2], line, seen: [usize; 2]| {
                    let material = seen[0];
                    let Some(kind) = LineType::of(line) else { return };
                    if !kind.style_of(style, name(material)).enabled {
                        return;
                    }
                    let [a, b] = [a, b].map(|p| view.transform_point3(p.as_dvec3()));
                    let faces = faces.map(|c| [a, b, view.transform_point3(c.as_dvec3())]);
                    let out = segments.entry((kind, material)).or_default();
                    let before = out.len();
                    visible_runs(&raster, proj * a.extend(1.0), proj * b.extend(1.0), &faces, out);
                    visible_edges += usize::from(out.len() > before);
                };
            if types[0] {
                each_line(scene, viewer, &thresholds, &mut outline);
            }
            let mut interior =
                |kind, material, a: glam::Vec3, b: glam::Vec3, triangle: [glam::Vec3; 3]| {
                    let [a, b] = [a, b].map(|p| view.transform_point3(p.as_dvec3()));
                    let triangle = triangle.map(|c| view.transform_point3(c.as_dvec3()));
                    let out = segments.entry((kind, material)).or_default();
                    visible_runs(
                        &raster,
                        proj * a.extend(1.0),
                        proj * b.extend(1.0),
                        &[triangle; 2],
                        out,
                    );
                };
            if types[1] {
                interior_segments(scene, camera, style, &mut interior);
            }
        }
        let mut keys: Vec<(LineType, usize)> = segments.keys().copied().collect();
        keys.sort();
        let mut groups: Vec<(LineType, Vec<Polyline>)> = Vec::new();
        for key in keys {
            let Some(found) = segments.remove(&key) else { continue };
            let polylines =
                chain(found).into_iter().map(|line| simplify(&line, SIMPLIFY_PX)).map(|line| {
                    Polyline {
                        material: key.1,
                        points: line.iter().map(|p| [p.x as f32, p.y as f32]).collect(),
                        widths: Vec::new(),
                        opacity: 1.0,
                    }
                });
            match groups.last_mut() {
                Some((kind, lines)) if *kind == key.0 => lines.extend(polylines),
                _ => groups.push((key.0, polylines.collect())),
            }
        }
        VectorLines { width, height, groups, materials, visible_edges }
    }

    /// The number of polylines.
    pub fn paths(&self) -> usize {
        self.groups.iter().map(|(_, lines)| lines.len()).sum()
    }

    /// The lines as an SVG document: `viewBox = 0 0 W H`, a `<g>` per line type stroked with
    /// `style`'s ink and width for it (scaled to the height as the raster lines are), round
    /// caps and joins, a `<path>` per polyline.
    pub fn to_svg(&self, style: &Style) -> String {
        let (w, h) = (self.width, self.height);
        let mut svg = String::new();
        let _ = writeln!(svg, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
        );
        let scale = h as f32 / 1080.0;
        let taper = f64::from(style.lines.taper * scale);
        let hex = |line: &LineStyle| {
            let [r, g, b] = line.ink.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
            format!("#{r:02x}{g:02x}{b:02x}")
        };
        let stroke = |line: &LineStyle| (line.width * scale).clamp(0.0, MAX_LINE_WIDTH_PX);
        for (kind, lines) in &self.groups {
            let line = kind.style(style);
            let _ = writeln!(
                svg,
                "  <g id=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:.3}\" \
                 stroke-linecap=\"round\" stroke-linejoin=\"round\">",
                kind.id(),
                hex(&line),
                stroke(&line)
            );
            // Lines of a material whose style differs from the type's: a group of their own.
            let mut open: Option<usize> = None;
            for polyline in lines {
                let material = &polyline.material;
                let name = self.materials.get(*material).map_or("", String::as_str);
                let own = kind.style_of(style, name);
                let differs = own != line;
                if open != Some(*material).filter(|_| differs) {
                    if open.is_some() {
                        let _ = writeln!(svg, "    </g>");
                    }
                    open = None;
                    if differs {
                        let _ = writeln!(
                            svg,
                            "    <g class=\"{}\" stroke=\"{}\" stroke-width=\"{:.3}\">",
                            xml_escape(name),
                            hex(&own),
                            stroke(&own)
                        );
                        open = Some(*material);
                    }
                }
                let line = if differs { own } else { line };
                let width = f64::from(stroke(&line));
                let points: Vec<DVec2> =
                    polyline.points.iter().map(|&[x, y]| DVec2::new(x.into(), y.into())).collect();
                let closed =
                    points.len() > 2 && points[0].distance(points[points.len() - 1]) <= 1e-3;
                let mut attributes = String::new();
                let d = if polyline.widths.len() == points.len() && points.len() >= 2 {
                    // A brush stroke: its outline filled, in its ink's opacity.
                    let _ = write!(attributes, " fill=\"{}\" stroke=\"none\"", hex(&line));
                    if polyline.opacity < 1.0 {
                        let _ = write!(attributes, " fill-opacity=\"{:.3}\"", polyline.opacity);
                    }
                    let widths: Vec<f64> = polyline.widths.iter().map(|&w| f64::from(w)).collect();
                    if closed {
                        attributes.push_str(" fill-rule=\"evenodd\"");
                    }
                    brush_outline(&points, &widths, closed)
                } else if taper > 0.0 && !closed {
                    let _ = write!(attributes, " fill=\"{}\" stroke=\"none\"", hex(&line));
                    path_data(&tapered_outline(&points, width, taper), true)
                } else {
                    path_data(&points, false)
                };
                let _ = writeln!(svg, "    <path d=\"{d}\"{attributes}/>");
            }
            if open.is_some() {
                let _ = writeln!(svg, "    </g>");
            }
            let _ = writeln!(svg, "  </g>");
        }
        svg.push_str("</svg>\n");
        svg
    }
}

/// Each interior-line segment `style` draws of `scene` seen by `camera` (SPEC §5, "Interior
/// lines"): as the renderer finds them ([`crate::gpu::interior::MeshInterior`] on the shading
/// field smoothed as the style shades, [`crate::scene::curvature::suggestive_segments`] from
/// the camera's eye), at least as strong as their type's threshold, with its type, material,
/// ends and the triangle it crosses, world coordinates. (The PNG fades a line in between the
/// threshold and 1.5 times it; the SVG draws it whole.)
fn interior_segments(
    scene: &Scene,
    camera: &Camera,
    style: &Style,
    mut each: impl FnMut(LineType, usize, glam::Vec3, glam::Vec3, [glam::Vec3; 3]),
) {
    use crate::scene::curvature::{self, Eye};
    let lines = style.lines.interior();
    if !lines.iter().any(|l| l.enabled) {
        return;
    }
    let eye = if camera.is_orthographic() {
        Eye::Direction((camera.eye - camera.target).normalize_or_zero().into())
    } else {
        Eye::Point(camera.eye.into())
    };
    let flat = scene.flattened();
    for mesh in &flat.meshes {
        let field = crate::scene::smoothing::smooth_shading(mesh, style.shading.smoothing);
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let normals: Vec<[f32; 3]> = field.iter().map(|f| [f[0], f[1], f[2]]).collect();
        let interior = crate::gpu::interior::MeshInterior::new(&positions, &normals, &mesh.indices);
        let suggestive = match lines[0].enabled {
            true => curvature::suggestive_segments(
                &interior.curvature,
                &mesh.indices,
                eye,
                lines[0].threshold,
            ),
            false => Vec::new(),
        };
        let crests = interior.crests.iter().map(|(s, kind)| {
            let ridge = *kind == crate::vk::shaders::shared::INTERIOR_RIDGE;
            (if ridge { LineType::Ridge } else { LineType::Valley }, *s)
        });
        let all = suggestive.into_iter().map(|s| (LineType::Suggestive, s)).chain(crests);
        let name = scene.materials.get(mesh.material).map_or("", |m| m.name.as_str());
        for (kind, s) in all {
            // The style's type on, and the mesh's material's (which may turn it off).
            let on = kind.style(style).enabled && kind.style_of(style, name).enabled;
            let threshold = lines[kind as usize - LineType::Suggestive as usize].threshold;
            if !on || s.strength[0].max(s.strength[1]) < threshold {
                continue;
            }
            let t = s.triangle as usize * 3;
            let Some(tri) = mesh.indices.get(t..t + 3) else { continue };
            let corner =
                |i: u32| mesh.vertices.get(i as usize).map(|v| glam::Vec3::from(v.position));
            let (Some(p0), Some(p1), Some(p2)) = (corner(tri[0]), corner(tri[1]), corner(tri[2]))
            else {
                continue;
            };
            each(kind, mesh.material, s.a.into(), s.b.into(), [p0, p1, p2]);
        }
    }
}

/// SVG path data for `points`: `M x y L x y …`, closed with `Z` when `close`.
fn path_data(points: &[DVec2], close: bool) -> String {
    let mut d = String::new();
    for (i, p) in points.iter().enumerate() {
        let _ = write!(d, "{}{:.2} {:.2}", if i == 0 { "M" } else { " L" }, p.x, p.y);
    }
    if close && !d.is_empty() {
        d.push_str(" Z");
    }
    d
}

/// SVG path data for the outline of a brush stroke along `points`, `widths[i]` wide at point
/// `i`, as the raster frame draws it: each side offset by half the width along the joint's
/// normal (mitred, at most 3 half-widths), and, for an open stroke, round ends (each segment
/// of the raster stroke is a capsule). A closed stroke (its last point its first) is two
/// rings, for the even-odd rule.
fn brush_outline(points: &[DVec2], widths: &[f64], closed: bool) -> String {
    let mut line: Vec<(DVec2, f64)> = Vec::with_capacity(points.len());
    for (&p, &w) in points.iter().zip(widths) {
        match line.last_mut() {
            Some((q, v)) if q.distance(p) <= 1e-6 => *v = v.max(w),
            _ => line.push((p, w)),
        }
    }
    if closed && line.len() > 2 && line[0].0.distance(line[line.len() - 1].0) <= 1e-6 {
        line.pop();
    }
    let n = line.len();
    if n < 2 {
        // A dot.
        let Some(&(p, w)) = line.first() else { return String::new() };
        let r = 0.5 * w;
        return format!(
            "M{:.2} {:.2} A{r:.2} {r:.2} 0 1 0 {:.2} {:.2} A{r:.2} {r:.2} 0 1 0 {:.2} {:.2} Z",
            p.x - r,
            p.y,
            p.x + r,
            p.y,
            p.x - r,
            p.y
        );
    }
    let points: Vec<DVec2> = line.iter().map(|&(p, _)| p).collect();
    let (left, mut right) = sides(&points, |i| 0.5 * line[i].1, closed);
    if closed {
        right.reverse();
        return format!("{} {}", path_data(&left, true), path_data(&right, true));
    }
    let arc = |d: &mut String, r: f64, to: DVec2| {
        let _ = write!(d, " A{r:.2} {r:.2} 0 0 1 {:.2} {:.2}", to.x, to.y);
    };
    let mut d = path_data(&left, false);
    arc(&mut d, 0.5 * line[n - 1].1, right[n - 1]);
    for p in right.iter().rev().skip(1) {
        let _ = write!(d, " L{:.2} {:.2}", p.x, p.y);
    }
    arc(&mut d, 0.5 * line[0].1, left[0]);
    d.push_str(" Z");
    d
}

/// `text` with XML's five special characters escaped.
fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The outline of the open polyline `points` stroked `width` wide and thinning linearly to
/// nothing over `taper` towards both ends: the left side forward, then the right side back
/// (a closed polygon, the last point not repeated). Breakpoints are added where the taper ends
/// (and at the middle of a line shorter than two tapers), so the profile is exact.
fn tapered_outline(points: &[DVec2], width: f64, taper: f64) -> Vec<DVec2> {
    // Arc length at each point; the points without repeats.
    let mut line: Vec<DVec2> = Vec::with_capacity(points.len() + 3);
    for &p in points {
        if !matches!(line.last(), Some(q) if q.distance(p) <= 1e-9) {
            line.push(p);
        }
    }
    if line.len() < 2 {
        return line;
    }
    let mut s = vec![0.0];
    for pair in line.windows(2) {
        s.push(s.last().copied().unwrap_or(0.0) + pair[0].distance(pair[1]));
    }
    let length = s[s.len() - 1];
    // Breakpoints of the profile, inserted where they fall inside a segment.
    let mut breaks = vec![taper, length - taper, 0.5 * length];
    breaks.retain(|&b| b > 0.0 && b < length);
    for b in breaks {
        if let Some(i) = s.windows(2).position(|w| w[0] < b && b < w[1]) {
            let t = (b - s[i]) / (s[i + 1] - s[i]);
            line.insert(i + 1, line[i].lerp(line[i + 1], t));
            s.insert(i + 1, b);
        }
    }
    let half = |s: f64| 0.5 * width * (s / taper).min((length - s) / taper).clamp(0.0, 1.0);
    let (mut left, right) = sides(&line, |i| half(s[i]), false);
    left.extend(right.into_iter().rev());
    left
}

/// The two sides of a line through `points` (at least two), `half(i)` from point `i` either way
/// along the normal of the tangent there (the mean of the directions before and after it),
/// mitred: the offset grows as the corner closes, capped at 3 half-widths. `closed`: the last
/// point runs on to the first.
fn sides(points: &[DVec2], half: impl Fn(usize) -> f64, closed: bool) -> (Vec<DVec2>, Vec<DVec2>) {
    let n = points.len();
    let direction = |i: usize, j: usize| (points[j] - points[i]).normalize_or_zero();
    let (mut left, mut right) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for (i, &point) in points.iter().enumerate() {
        let (before, after) = if closed {
            (direction((i + n - 1) % n, i), direction(i, (i + 1) % n))
        } else {
            let before = if i > 0 { direction(i - 1, i) } else { direction(0, 1) };
            (before, if i + 1 < n { direction(i, i + 1) } else { before })
        };
        let tangent = (before + after).normalize_or(after);
        let miter = 1.0 / tangent.dot(after).max(1.0 / 3.0);
        let normal = tangent.perp() * half(i) * miter;
        left.push(point + normal);
        right.push(point - normal);
    }
    (left, right)
}

/// Appends to `out` the runs of visible samples of the clip-space segment `c0`–`c1` (each from
/// its first visible sample to its last, in pixels).
fn visible_runs(
    raster: &Raster,
    c0: glam::DVec4,
    c1: glam::DVec4,
    faces: &[[DVec3; 3]; 2],
    out: &mut Vec<[DVec2; 2]>,
) {
    let mut run: Option<[DVec2; 2]> = None;
    raster.sample(c0, c1, faces, |_, _, p, visible| match (visible, run.as_mut()) {
        (true, Some(r)) => r[1] = p,
        (true, None) => run = Some([p, p]),
        (false, Some(_)) => out.extend(run.take()),
        (false, None) => {}
    });
    out.extend(run);
}

/// The segments joined end to end into polylines (ends within 1/64 px of each other meet),
/// each open chain from an end where other than two segments meet, then the closed loops.
fn chain(segments: Vec<[DVec2; 2]>) -> Vec<Vec<DVec2>> {
    let key = |p: DVec2| ((p.x * 64.0).round() as i64, (p.y * 64.0).round() as i64);
    let mut at: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, s) in segments.iter().enumerate() {
        for p in s {
            at.entry(key(*p)).or_default().push(i);
        }
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    let walk = |start: usize, from: DVec2, used: &mut Vec<bool>| {
        let mut line = vec![from];
        let (mut i, mut end) = (start, from);
        loop {
            used[i] = true;
            let s = segments[i];
            let next = if key(s[0]) == key(end) { s[1] } else { s[0] };
            line.push(next);
            end = next;
            let ends = &at[&key(end)];
            // Carry on only through a vertex where exactly two segments meet.
            match (ends.len(), ends.iter().find(|&&j| !used[j])) {
                (2, Some(&j)) => i = j,
                _ => break,
            }
        }
        line
    };
    // Open chains first, from their ends; a segment of zero length is a point: drawn as one.
    for i in 0..segments.len() {
        for p in segments[i] {
            if !used[i] && at[&key(p)].len() != 2 {
                lines.push(walk(i, p, &mut used));
            }
        }
    }
    for i in 0..segments.len() {
        if !used[i] {
            lines.push(walk(i, segments[i][0], &mut used));
        }
    }
    lines
}

/// `points` simplified within `tolerance` (Douglas–Peucker): the ends kept, and every point
/// farther than `tolerance` from the line between the kept points around it.
fn simplify(points: &[DVec2], tolerance: f64) -> Vec<DVec2> {
    if points.len() < 3 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((first, last)) = stack.pop() {
        let (a, b) = (points[first], points[last]);
        let distance = |p: DVec2| {
            let ab = b - a;
            let t = if ab.length_squared() > 0.0 {
                ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (a + ab * t).distance(p)
        };
        let (far, d) = (first + 1..last)
            .map(|i| (i, distance(points[i])))
            .fold((first, 0.0), |m, x| if x.1 > m.1 { x } else { m });
        if d > tolerance {
            keep[far] = true;
            stack.push((first, far));
            stack.push((far, last));
        }
    }
    points.iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| *p).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tapered_outline_thins_to_nothing_at_its_ends() {
        let line = [DVec2::new(0.0, 10.0), DVec2::new(100.0, 10.0)];
        let outline = tapered_outline(&line, 4.0, 20.0);
        // Left side forward at x = 0, 20, 50, 80, 100, then the right side back.
        assert_eq!(outline.len(), 10, "{outline:?}");
        let at = |x: f64| {
            let ys: Vec<f64> =
                outline.iter().filter(|p| (p.x - x).abs() < 1e-9).map(|p| p.y).collect();
            ys.iter().copied().fold(f64::MIN, f64::max)
                - ys.iter().copied().fold(f64::MAX, f64::min)
        };
        assert!(at(0.0).abs() < 1e-9 && at(100.0).abs() < 1e-9, "pointed ends");
        assert!(
            (at(20.0) - 4.0).abs() < 1e-9 && (at(50.0) - 4.0).abs() < 1e-9,
            "full width inside"
        );
        // Shorter than two tapers: thickest in the middle, thinner than the width.
        let short = tapered_outline(&[DVec2::ZERO, DVec2::new(10.0, 0.0)], 4.0, 20.0);
        let widest = short.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
        assert!((widest - 0.5).abs() < 1e-9, "{short:?}");
    }

    #[test]
    fn segments_chain_end_to_end_and_simplify() {
        let p = |x: f64, y: f64| DVec2::new(x, y);
        // A square's four sides, out of order and turned: one closed polyline; and a lone
        // segment beside it.
        let square = vec![
            [p(0.0, 0.0), p(10.0, 0.0)],
            [p(10.0, 10.0), p(10.0, 0.0)],
            [p(0.0, 10.0), p(0.0, 0.0)],
            [p(10.0, 10.0), p(0.0, 10.0)],
            [p(20.0, 0.0), p(25.0, 0.0)],
        ];
        let lines = chain(square);
        assert_eq!(lines.len(), 2, "{lines:?}");
        let closed = lines.iter().find(|l| l.len() == 5).expect("the closed square");
        assert_eq!(closed.first(), closed.last());
        // Collinear points go; a corner stays.
        let line: Vec<DVec2> =
            (0..=10).map(|i| p(i as f64, 0.0)).chain((1..=5).map(|i| p(10.0, i as f64))).collect();
        assert_eq!(simplify(&line, 0.25), vec![p(0.0, 0.0), p(10.0, 0.0), p(10.0, 5.0)]);
        // A bump of 0.2 px is within the tolerance, one of 0.3 px is not.
        let bump = |h: f64| vec![p(0.0, 0.0), p(5.0, h), p(10.0, 0.0)];
        assert_eq!(simplify(&bump(0.2), 0.25).len(), 2);
        assert_eq!(simplify(&bump(0.3), 0.25).len(), 3);
    }
}
