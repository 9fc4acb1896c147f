//! Object-space visible contours: the CPU ground truth that the edge-detection pass's lines
//! (SPEC §4) are judged against.
//!
//! The GPU finds lines in screen space, from the G-buffer. Here the same two line types are found
//! on the mesh itself, where they are exact, and then drawn into 1-pixel masks at the GPU's
//! resolution, keeping only what the GPU could see. [`precision_recall`] compares such a mask
//! with the GPU's.
//!
//! [`object_space_lines`] does, in order:
//!
//! 1. **Welding, per scene.** Vertex positions are merged by exact coordinate equality
//!    (`-0.0 == 0.0`) across *all* meshes of the scene. The renderer's meshes are split into
//!    render vertices by normal and uv (a UV sphere's seam, a cube's corners) and OBJ groups are
//!    split into meshes by material, but the GPU sees one continuous surface there: per-mesh
//!    welding would turn every seam between two materials into an open boundary, hence a false
//!    silhouette. Welded, a seam between meshes is an ordinary edge: a fold there is a crease
//!    (the GPU's crease test reads facet normals and does not look at the material either), a flat
//!    one gives no line here at all — the line it does get on the GPU is the *material boundary*,
//!    which is exact in screen space already (the material id changes) and is not part of this
//!    ground truth.
//! 2. **Faces.** Triangles with an index out of range, a repeated (welded) corner or no area to
//!    working precision ([`crate::scene::geometry::face_normal`] is `None`, which also catches non-finite positions) are
//!    dropped: they have no plane, so no side to be seen from.
//! 3. **Edges and the faces around them** (see [`contour_edges`]). An edge with one face is an
//!    open boundary: always a *silhouette*, since the surface ends there. An edge with two or more
//!    faces is classified from the two faces that bound the *wedge of space the eye is in* (the
//!    faces sorted by angle around the edge): only those two can be seen at the edge. With exactly
//!    two faces this is the paper's test — silhouette where one face is front-facing and the other
//!    back-facing, `sign(n_f · (eye − p))` — but it needs no consistent winding (the G-buffer pass
//!    draws both sides and its facet normals always face the viewer, so the GPU does not depend on
//!    winding either), and convex/concave is judged *from the viewer's side*, as the GPU's
//!    "q above p's tangent plane" is: the inside of a bowl is concave when seen from inside. A
//!    non-manifold edge (three or more faces, a fin on a plane) thereby gets the one answer that
//!    matches what is on screen: the pair the eye looks into. The two faces either both face the
//!    eye — then the edge is a *crease* when the angle between them (Blender's convention,
//!    180° = flat) is below [`EdgeThresholds::concave_crease_deg`] for a valley (the wedge the eye
//!    is in is narrower than 180°) or [`EdgeThresholds::convex_crease_deg`] for a ridge — or
//!    exactly one does, and the edge is a *silhouette* (the other face is behind it). An edge is
//!    never both: at a silhouette only one of its faces is on screen.
//! 4. **Projection and clipping.** `camera.proj(width / height) · camera.view()`, Vulkan clip space
//!    (x right, y down, depth 0..1; the centre of pixel (x, y) is NDC `((x + ½)/w · 2 − 1,
//!    (y + ½)/h · 2 − 1)`). Edges are clipped in clip space against the near and far planes (what
//!    the GPU clips cannot be a line) and against the image widened by one pixel each side (which
//!    bounds the work of an edge that would project far off screen).
//! 5. **Visibility against the GPU's own depth.** Each projected edge is sampled every
//!    [`SAMPLE_SPACING_PX`] or less, with the view depth at each sample interpolated
//!    perspective-correctly (1/depth is linear on screen). A sample is *visible* when one pixel
//!    `q` of its 3 × 3 neighbourhood (clipped to the image) is *clear*: `q` is background (depth
//!    0, or anything that is not a finite positive depth: NaN, ±∞, negative), or nothing stands in
//!    front of the edge there. "In front" is judged against the edge's own surface where `q`'s
//!    ray meets one of the two triangles seen at the edge nearer than the sample (a valley's
//!    sides), exactly: `depth(q) ≥ hit · (1 − `[`SURFACE_TOLERANCE`]`)`; elsewhere against the
//!    sample: `depth(q) ≥ sample · (1 − `[`DEPTH_TOLERANCE`]`)`.
//!
//!    *Why one clear pixel, not "no nearer than the nearest pixel".* A visible line lies *on* the
//!    surface, and the surface next to it is nearer than the line by its slope times the
//!    distance; next to a smooth silhouette the slope grows without bound (with a 1 % tolerance
//!    against the 3 × 3 minimum, a 128 × 64 sphere at 256 px loses its whole outline; it takes
//!    10 %). A visible line always has a clear neighbour: at a silhouette its far side
//!    (background or a farther surface), at a ridge the faces falling away, in a valley its own
//!    two faces (hence the exact test there). An occluded line has its occluder over all nine
//!    pixels, except within about a pixel of the occluder's own outline, where the truth has a
//!    line anyway.
//!
//!    *Why these tolerances.* The exact test compares the same plane computed from the same f32
//!    positions on both sides: 10⁻⁴ is about ten times f32 rounding at grazing angles. The sample
//!    test needs no slope allowance at silhouettes and ridges (the clear side is farther), so it
//!    can be tight: 0.1 % tells apart layers 0.1 % of the depth apart — the default scene's vase
//!    neck has an inner wall 0.2 % behind the outer one at the default framing, and a 1 %
//!    tolerance drew the hidden inner rim. The cost: in a valley whose faces are smaller than a
//!    pixel (so no neighbour's ray meets them), the nearest pixel centre is up to half a pixel
//!    across the line and nearer by `slope · ½ px`; one pixel spans about `2 tan(fov/2) / height`
//!    of the depth (5 · 10⁻⁴ at 1080 px and 30°), so at 1080 px such valleys keep their samples
//!    up to faces about 75° from the view direction.
//! 6. **Masks.** The pixel containing each visible sample is set, silhouettes and creases in
//!    separate masks.

use std::f64::consts::{PI, TAU};

use glam::{DMat4, DVec2, DVec3, DVec4, Vec3};

use crate::error::{Error, Result};
use crate::scene::camera::Camera;
use crate::scene::geometry::Welded;
use crate::scene::Scene;

/// The relative tolerance of the visibility test where a neighbouring pixel's ray meets one of the
/// edge's own triangles (module docs, step 5): that pixel shows the triangle when its depth is
/// within 10⁻⁴ of the exact one. Both sides compute the same plane from the same f32 positions,
/// so they differ by f32 rounding (10⁻⁶ relative, ten times that at grazing angles).
pub const SURFACE_TOLERANCE: f64 = 1e-4;

/// The relative tolerance of the visibility test elsewhere (module docs, step 5): a neighbouring
/// pixel is clear of occluders when its depth is no more than 0.1 % nearer than the sample.
pub const DEPTH_TOLERANCE: f64 = 1e-3;

/// The largest distance between two samples of a projected edge, in pixels. Half a pixel sets
/// every pixel a line crosses by more than a corner, so the masks have no gaps.
pub const SAMPLE_SPACING_PX: f64 = 0.5;

/// The crease angles of SPEC §4, in degrees, Blender's convention (the angle between the two
/// faces: 180° = flat, a cube's edge 90°).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeThresholds {
    /// A ridge (convex as seen from the eye) whose faces meet at less than this is a crease.
    pub convex_crease_deg: f32,
    /// A valley (concave as seen from the eye) whose faces meet at less than this is a crease.
    pub concave_crease_deg: f32,
}

impl Default for EdgeThresholds {
    /// The style's defaults: 134.43° convex (Blender Freestyle's), 75° concave (the paper's
    /// valley rule).
    fn default() -> Self {
        EdgeThresholds { convex_crease_deg: 134.43, concave_crease_deg: 75.0 }
    }
}

/// Which line an edge is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// The surface turns away from the eye at the edge, or ends there (an open boundary).
    Silhouette,
    /// Both faces are seen and meet at less than the threshold angle.
    Crease,
}

/// A mesh edge that is a line for a given eye, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContourEdge {
    /// One end.
    pub a: Vec3,
    /// The other end.
    pub b: Vec3,
    /// The far corners of the two faces that bound the eye's wedge at the edge (module docs,
    /// step 3), so `(a, b, faces[i])` are the triangles seen there; the same corner twice at an
    /// open boundary.
    pub faces: [Vec3; 2],
    /// The line it is.
    pub kind: EdgeKind,
}

/// The visible object-space lines of a frame, as 1-pixel masks (`y · width + x`, rows top to
/// bottom, like the G-buffer readback).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TruthLines {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels a visible silhouette (including open boundaries) passes through.
    pub silhouette: Vec<bool>,
    /// Pixels a visible crease passes through.
    pub crease: Vec<bool>,
}

/// How well a found mask matches a truth mask.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrecisionRecall {
    /// The fraction of found pixels within the tolerance of a truth pixel (1 when nothing was
    /// found: nothing found is nothing wrong).
    pub precision: f64,
    /// The fraction of truth pixels within the tolerance of a found pixel (1 when the truth is
    /// empty: nothing to miss).
    pub recall: f64,
    /// The number of found pixels.
    pub found: usize,
    /// The number of truth pixels.
    pub truth: usize,
}

/// Where the lines are judged from: a perspective camera's eye, or for an orthographic camera
/// the direction towards it (its eye is at infinity behind the view).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewer {
    /// The eye's position.
    Eye(Vec3),
    /// The direction from the scene towards the camera.
    Direction(Vec3),
}

impl Viewer {
    /// The viewer of `camera`.
    pub fn of(camera: &Camera) -> Viewer {
        if camera.is_orthographic() {
            Viewer::Direction((camera.eye - camera.target).normalize_or_zero())
        } else {
            Viewer::Eye(camera.eye)
        }
    }

    /// The vector from `a` towards the viewer.
    fn toward(self, a: DVec3) -> DVec3 {
        match self {
            Viewer::Eye(eye) => eye.as_dvec3() - a,
            Viewer::Direction(d) => d.as_dvec3(),
        }
    }
}

/// The scene's mesh edges that are lines for an eye at `eye`, visible or not (module docs,
/// steps 1–3): open boundaries and silhouettes as [`EdgeKind::Silhouette`], folds below the
/// thresholds as [`EdgeKind::Crease`]. A NaN threshold finds no creases.
pub fn contour_edges(scene: &Scene, eye: Vec3, thresholds: &EdgeThresholds) -> Vec<ContourEdge> {
    contour_edges_for(scene, Viewer::Eye(eye), thresholds)
}

/// [`contour_edges`] for any [`Viewer`]: an orthographic camera's lines are those for the
/// direction towards it.
pub fn contour_edges_for(
    scene: &Scene,
    viewer: Viewer,
    thresholds: &EdgeThresholds,
) -> Vec<ContourEdge> {
    let mut lines = Vec::new();
    each_line(scene, viewer, thresholds, |a, b, faces, line, _| {
        let kind = match line {
            Line::Silhouette => EdgeKind::Silhouette,
            Line::Crease { .. } => EdgeKind::Crease,
            Line::Seen => return,
        };
        lines.push(ContourEdge { a, b, faces, kind });
    });
    lines
}

/// The line an edge `a`–`b` is for a viewer `toward` from `a` (the eye minus `a`, or the
/// direction to an orthographic camera), given the far corner of each face around it (module
/// docs, step 3); `faces` is scratch, kept between calls to save an allocation per edge.
fn classify(
    a: DVec3,
    b: DVec3,
    far: &[DVec3],
    toward: DVec3,
    thresholds: &EdgeThresholds,
    faces: &mut Vec<(f64, usize)>,
) -> Option<(Line, [usize; 2])> {
    if far.len() == 1 {
        return Some((Line::Silhouette, [0, 0]));
    }
    let d = (b - a).normalize_or_zero();
    if d == DVec3::ZERO || far.is_empty() {
        return None;
    }
    // Angles around the edge, in a plane perpendicular to it.
    let x = d.any_orthonormal_vector();
    let y = d.cross(x);
    let angle = |p: DVec3| {
        let r = p - a;
        r.dot(y).atan2(r.dot(x))
    };
    faces.clear();
    faces.extend(far.iter().enumerate().map(|(i, &p)| (angle(p), i)));
    faces.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    let eye_angle = toward.dot(y).atan2(toward.dot(x));
    // The wedge the eye is in runs counter-clockwise from `start` to `end`.
    let (start, first) =
        faces.iter().rev().find(|&&(t, _)| t <= eye_angle).or(faces.last()).copied()?;
    let (end, last) = faces.iter().find(|&&(t, _)| t > eye_angle).or(faces.first()).copied()?;
    let seen = [first, last];
    let mut wedge = (end - start).rem_euclid(TAU);
    if wedge == 0.0 {
        // All faces in one half-plane (coincident copies): the surface ends here.
        wedge = TAU;
    }
    let into = (eye_angle - start).rem_euclid(TAU);
    // A face is seen from the front when the eye is less than 180° round from it, inside the
    // wedge (that is n · (eye − a) > 0 for its normal turned into the wedge).
    let sees_start = into < PI;
    let sees_end = wedge - into < PI;
    if sees_start != sees_end {
        return Some((Line::Silhouette, seen));
    }
    let concave = wedge < PI;
    let between_faces = if concave { wedge } else { TAU - wedge }.to_degrees();
    let threshold =
        if concave { thresholds.concave_crease_deg } else { thresholds.convex_crease_deg };
    if between_faces < f64::from(threshold) {
        Some((Line::Crease { concave }, seen))
    } else {
        Some((Line::Seen, seen))
    }
}

/// What [`classify`] finds an edge to be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Line {
    /// A silhouette or an open boundary.
    Silhouette,
    /// A crease below the threshold, concave (a valley) or convex (a ridge).
    Crease {
        /// A valley.
        concave: bool,
    },
    /// Both faces seen, no crease: a line only where their materials differ.
    Seen,
}

/// Every mesh edge of `scene` that is a line for `viewer` (visible or not), with the line it
/// is, its two seen faces' far corners (world coordinates) and materials: what [`contour_edges_for`]
/// gives, and where the two seen faces' materials differ, [`Line::Seen`] edges (material
/// boundaries).
pub(crate) fn each_line(
    scene: &Scene,
    viewer: Viewer,
    thresholds: &EdgeThresholds,
    mut each: impl FnMut(Vec3, Vec3, [Vec3; 2], Line, [usize; 2]),
) {
    let mut angles = Vec::new();
    let welded = Welded::new(scene);
    let mut far = Vec::new();
    welded.edges(|i, j, corners, materials| {
        let at = |v: u32| welded.positions[v as usize];
        let (a, b) = (at(i), at(j));
        far.clear();
        far.extend(corners.iter().map(|&v| at(v)));
        let far = &far[..];
        if let Some((line, seen)) = classify(a, b, far, viewer.toward(a), thresholds, &mut angles) {
            if line == Line::Seen && materials[seen[0]] == materials[seen[1]] {
                return;
            }
            let faces = seen.map(|f| far[f].as_vec3());
            each(a.as_vec3(), b.as_vec3(), faces, line, seen.map(|f| materials[f]));
        }
    });
}

/// The scene's visible object-space lines for `camera` at `width` × `height`, judged against
/// `depth`: the linear view depth the GPU wrote for each pixel (`y · width + x`, 0 = background;
/// [`crate::frame::renderer::GBufferReadback::surface`]'s x). See the module docs for every step.
///
/// Errors: an invalid camera ([`Camera::validate`]), or `depth` not `width · height` long. Any
/// scene is fine: empty, degenerate triangles, bad indices and non-finite positions are skipped;
/// non-finite depths are background.
pub fn object_space_lines(
    scene: &Scene,
    camera: &Camera,
    width: u32,
    height: u32,
    depth: &[f32],
    thresholds: &EdgeThresholds,
) -> Result<TruthLines> {
    camera.validate()?;
    let pixels = (width as usize).checked_mul(height as usize);
    if pixels != Some(depth.len()) {
        return Err(Error::invalid(
            "depth",
            format!("{} values for a {width} × {height} image", depth.len()),
        ));
    }
    let mut lines = TruthLines {
        width,
        height,
        silhouette: vec![false; depth.len()],
        crease: vec![false; depth.len()],
    };
    if depth.is_empty() {
        return Ok(lines);
    }
    let view = camera.view().as_dmat4();
    let proj = camera.proj(width as f32 / height as f32).as_dmat4();
    let raster = Raster::new(camera, width, height, depth);
    for edge in contour_edges_for(scene, Viewer::of(camera), thresholds) {
        let mask = match edge.kind {
            EdgeKind::Silhouette => &mut lines.silhouette,
            EdgeKind::Crease => &mut lines.crease,
        };
        // View space: the eye at the origin, so a pixel's ray is just a direction.
        let [a, b] = [edge.a, edge.b].map(|p| view.transform_point3(p.as_dvec3()));
        let faces = edge.faces.map(|c| [a, b, view.transform_point3(c.as_dvec3())]);
        raster.draw_visible(proj * a.extend(1.0), proj * b.extend(1.0), &faces, mask);
    }
    Ok(lines)
}

/// The image an edge is drawn into, and the GPU depth it is judged against.
pub(crate) struct Raster<'a> {
    width: usize,
    height: usize,
    depth: &'a [f32],
    /// Clip → view space, for the pixels' rays.
    unproject: DMat4,
    /// The rays are parallel (along −z from the pixels' places on the near plane).
    orthographic: bool,
}

impl<'a> Raster<'a> {
    /// The raster of `camera`'s frame of `width` × `height` whose depth is `depth`.
    pub(crate) fn new(camera: &Camera, width: u32, height: u32, depth: &'a [f32]) -> Self {
        let proj = camera.proj(width as f32 / height as f32).as_dmat4();
        Raster {
            width: width as usize,
            height: height as usize,
            depth,
            unproject: proj.inverse(),
            orthographic: camera.is_orthographic(),
        }
    }

    /// Sets the pixels of `mask` that visible samples of the clip-space segment `c0`–`c1` fall
    /// in; `faces` are the edge's two seen triangles in view space.
    fn draw_visible(&self, c0: DVec4, c1: DVec4, faces: &[[DVec3; 3]; 2], mask: &mut [bool]) {
        let width = self.width;
        self.sample(c0, c1, faces, |x, y, _, visible| {
            if visible {
                mask[y * width + x] = true;
            }
        });
    }

    /// Calls `each(x, y, screen point, visible)` for the samples, in order along it, of the
    /// clip-space segment `c0`–`c1` clipped to the image (widened by a pixel) that fall in the
    /// image; `faces` are the edge's two seen triangles in view space.
    pub(crate) fn sample(
        &self,
        c0: DVec4,
        c1: DVec4,
        faces: &[[DVec3; 3]; 2],
        mut each: impl FnMut(usize, usize, DVec2, bool),
    ) {
        let (w, h) = (self.width as f64, self.height as f64);
        // One pixel of margin: a line just outside the image is outside every mask pixel anyway.
        let Some((c0, c1)) = clip_segment(c0, c1, 1.0 + 2.0 / w, 1.0 + 2.0 / h) else {
            return;
        };
        if !(c0.w > 0.0 && c1.w > 0.0) {
            return;
        }
        let screen =
            |c: DVec4| DVec2::new((c.x / c.w + 1.0) * 0.5 * w, (c.y / c.w + 1.0) * 0.5 * h);
        let (s0, s1) = (screen(c0), screen(c1));
        let length = s0.distance(s1);
        if !length.is_finite() {
            return;
        }
        // Clipping bounds the length by the widened image's diagonal; the cap only guards
        // against rounding.
        let cap = 4.0 * (w + h) + 16.0;
        let steps = (length / SAMPLE_SPACING_PX).ceil().clamp(1.0, cap) as usize;
        let (inv0, inv1) = (1.0 / c0.w, 1.0 / c1.w);
        for i in 0..=steps {
            let s = i as f64 / steps as f64;
            let p = s0.lerp(s1, s);
            // Clip w is the view depth and its reciprocal is linear on screen; in parallel, w is
            // 1 and the clip point itself is linear on screen.
            let depth = if self.orthographic {
                -(self.unproject * c0.lerp(c1, s)).z
            } else {
                1.0 / (inv0 + (inv1 - inv0) * s)
            };
            let (x, y) = (p.x.floor(), p.y.floor());
            if x < 0.0 || y < 0.0 || x >= w || y >= h {
                continue;
            }
            let (x, y) = (x as usize, y as usize);
            each(x, y, p, self.visible(x, y, depth, faces));
        }
    }

    /// Whether a sample at view depth `depth` in pixel (x, y) of an edge whose seen triangles are
    /// `faces` is visible (module docs, step 5).
    fn visible(&self, x: usize, y: usize, depth: f64, faces: &[[DVec3; 3]; 2]) -> bool {
        for ny in y.saturating_sub(1)..=(y + 1).min(self.height - 1) {
            for nx in x.saturating_sub(1)..=(x + 1).min(self.width - 1) {
                let d = f64::from(self.depth[ny * self.width + nx]);
                if !(d > 0.0 && d.is_finite()) {
                    return true;
                }
                let (origin, ray) = self.ray(nx, ny);
                let on_face = faces.iter().filter_map(|t| ray_hit(origin, ray, t)).reduce(f64::min);
                let clear = match on_face {
                    Some(f) if f < depth => d >= f * (1.0 - SURFACE_TOLERANCE),
                    _ => d >= depth * (1.0 - DEPTH_TOLERANCE),
                };
                if clear {
                    return true;
                }
            }
        }
        false
    }

    /// The view-space origin and direction of the ray through the centre of pixel (x, y): from
    /// the eye, or in parallel from the pixel's place on the near plane along −z.
    fn ray(&self, x: usize, y: usize) -> (DVec3, DVec3) {
        let ndc = |i: usize, n: usize| (i as f64 + 0.5) / n as f64 * 2.0 - 1.0;
        let p = self.unproject * DVec4::new(ndc(x, self.width), ndc(y, self.height), 0.0, 1.0);
        let p = p.truncate() / p.w;
        if self.orthographic {
            (p, DVec3::NEG_Z)
        } else {
            (DVec3::ZERO, p)
        }
    }
}

/// The view depth at which the ray `origin + t · ray` (t > 0) crosses the triangle `tri`
/// (Möller–Trumbore), or `None` when it misses it or the triangle is edge-on.
fn ray_hit(origin: DVec3, ray: DVec3, [a, b, c]: &[DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (*b - *a, *c - *a);
    let p = ray.cross(e2);
    let det = e1.dot(p);
    let s = origin - *a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = ray.dot(q) / det;
    let t = e2.dot(q) / det;
    // NaN (det = 0) fails every comparison.
    let inside = u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0 && t.is_finite();
    inside.then(|| -(origin + ray * t).z)
}

/// Clips the clip-space segment `c0`–`c1` (Liang–Barsky) to `0 ≤ z ≤ w` (Vulkan's near and far
/// planes) and `|x| ≤ mx · w`, `|y| ≤ my · w`; `None` when nothing is left or a coordinate is not
/// finite. Clip coordinates are linear along the world-space segment, so this is exact.
fn clip_segment(c0: DVec4, c1: DVec4, mx: f64, my: f64) -> Option<(DVec4, DVec4)> {
    let inside =
        |c: DVec4| [c.z, c.w - c.z, mx * c.w - c.x, mx * c.w + c.x, my * c.w - c.y, my * c.w + c.y];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (f0, f1) in inside(c0).into_iter().zip(inside(c1)) {
        if !(f0.is_finite() && f1.is_finite()) || (f0 < 0.0 && f1 < 0.0) {
            return None;
        }
        if f0 < 0.0 {
            t0 = t0.max(f0 / (f0 - f1));
        } else if f1 < 0.0 {
            t1 = t1.min(f0 / (f0 - f1));
        }
    }
    (t0 <= t1).then(|| (c0.lerp(c1, t0), c0.lerp(c1, t1)))
}

/// Compares a `found` line mask with a `truth` mask, both `width · height`, `y · width + x`: a
/// pixel matches when the other mask has a pixel whose centre is within `tolerance_px`
/// (Euclidean; a NaN or negative tolerance is 0, an exact match). Runs in time linear in the
/// pixel count whatever the tolerance (exact Euclidean distance transforms): about 0.1 s for
/// 1920 × 1080, in a release build or the crate's `opt-level = 1` dev profile alike.
///
/// Errors: a mask that is not `width · height` long.
pub fn precision_recall(
    truth: &[bool],
    found: &[bool],
    width: u32,
    height: u32,
    tolerance_px: f32,
) -> Result<PrecisionRecall> {
    let pixels = (width as usize).checked_mul(height as usize);
    for (name, mask) in [("truth", truth), ("found", found)] {
        if pixels != Some(mask.len()) {
            return Err(Error::invalid(
                name,
                format!("a mask of {} pixels for a {width} × {height} image", mask.len()),
            ));
        }
    }
    let tolerance = f64::from(tolerance_px.max(0.0));
    let limit = tolerance * tolerance;
    let (w, h) = (width as usize, height as usize);
    // The fraction of `from`'s pixels near one of `to`'s; 1 when `from` is empty.
    let matched = |from: &[bool], to: &[bool]| {
        let count = from.iter().filter(|&&p| p).count();
        if count == 0 {
            return (1.0, 0);
        }
        let distance = squared_distance_transform(to, w, h);
        let near = from.iter().zip(&distance).filter(|&(&p, &d)| p && d <= limit).count();
        (near as f64 / count as f64, count)
    };
    let (precision, found_count) = matched(found, truth);
    let (recall, truth_count) = matched(truth, found);
    Ok(PrecisionRecall { precision, recall, found: found_count, truth: truth_count })
}

/// "No set pixel": larger than any real squared distance, small enough that sums of two stay
/// finite (infinities would make NaN in the envelope's intersections).
const FAR: f64 = 1e300;

/// For every pixel, the squared Euclidean distance between its centre and the nearest set
/// pixel's of `mask` (`w · h`, `y · w + x`), or about [`FAR`] when none is set: the separable
/// exact transform of Felzenszwalb & Huttenlocher (2012), rows then columns.
fn squared_distance_transform(mask: &[bool], w: usize, h: usize) -> Vec<f64> {
    let mut grid: Vec<f64> = mask.iter().map(|&m| if m { 0.0 } else { FAR }).collect();
    let n = w.max(h);
    let (mut f, mut out) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
    for row in grid.chunks_exact_mut(w.max(1)) {
        f[..w].copy_from_slice(row);
        lower_envelope(&f[..w], &mut out[..w], &mut v, &mut z);
        row.copy_from_slice(&out[..w]);
    }
    for x in 0..w {
        for y in 0..h {
            f[y] = grid[y * w + x];
        }
        lower_envelope(&f[..h], &mut out[..h], &mut v, &mut z);
        for y in 0..h {
            grid[y * w + x] = out[y];
        }
    }
    grid
}

/// The 1-D squared distance transform `d[q] = min_p (q − p)² + f[p]`, by the lower envelope of
/// the parabolas rooted at each `p`; `v` and `z` are scratch of length `f.len()` and one more.
fn lower_envelope(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let root = |q: usize| f[q] + (q * q) as f64;
    let meet = |q: usize, p: usize| (root(q) - root(p)) / (2.0 * (q as f64 - p as f64));
    let mut k = 0;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let mut s = meet(q, v[k]);
        while s <= z[k] && k > 0 {
            k -= 1;
            s = meet(q, v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let dq = q as f64 - v[k] as f64;
        *out = dq * dq + f[v[k]];
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;

    use super::*;
    use crate::scene::shapes;
    use crate::scene::{Material, Mesh, Vertex};

    const W: u32 = 256;
    const H: u32 = 256;

    fn scene(meshes: Vec<Mesh>) -> Scene {
        Scene { meshes, materials: vec![Material::default()], ..Default::default() }
    }

    fn camera(eye: Vec3, target: Vec3, up: Vec3) -> Camera {
        Camera {
            eye,
            target,
            up,
            fov_y_deg: 30.0,
            near: 0.1,
            far: 50.0,
            projection: Default::default(),
        }
    }

    /// What the G-buffer pass writes to `surface.x`: the nearest view depth at each pixel centre
    /// (perspective-correct, both sides drawn, 0 = background). Triangles reaching behind the near
    /// plane are skipped; the tests keep their depth buffers' geometry in front of it.
    fn zbuffer(scene: &Scene, camera: &Camera, w: u32, h: u32) -> Vec<f32> {
        let clip = camera.proj(w as f32 / h as f32) * camera.view();
        let (wf, hf) = (w as f32, h as f32);
        let mut depth = vec![0.0f32; (w * h) as usize];
        let edge = |a: Vec2, b: Vec2, p: Vec2| (b - a).perp_dot(p - a);
        for mesh in &scene.flattened().meshes {
            for t in mesh.indices.chunks_exact(3) {
                let c = [t[0], t[1], t[2]]
                    .map(|i| clip * Vec3::from(mesh.vertices[i as usize].position).extend(1.0));
                if c.iter().any(|c| c.w < camera.near) {
                    continue;
                }
                let s = c
                    .map(|c| Vec2::new((c.x / c.w + 1.0) * 0.5 * wf, (c.y / c.w + 1.0) * 0.5 * hf));
                let area = edge(s[0], s[1], s[2]);
                if area == 0.0 {
                    continue;
                }
                let lo = s[0].min(s[1]).min(s[2]).max(Vec2::ZERO);
                let hi = s[0].max(s[1]).max(s[2]).ceil().min(Vec2::new(wf, hf));
                for y in lo.y as u32..hi.y as u32 {
                    for x in lo.x as u32..hi.x as u32 {
                        let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                        let l = [edge(s[1], s[2], p), edge(s[2], s[0], p), edge(s[0], s[1], p)]
                            .map(|e| e / area);
                        if l.iter().any(|&l| l < 0.0) {
                            continue;
                        }
                        let z = 1.0 / (l[0] / c[0].w + l[1] / c[1].w + l[2] / c[2].w);
                        let d = &mut depth[(y * w + x) as usize];
                        if *d == 0.0 || z < *d {
                            *d = z;
                        }
                    }
                }
            }
        }
        depth
    }

    fn render(scene: &Scene, camera: &Camera, thresholds: &EdgeThresholds) -> TruthLines {
        let depth = zbuffer(scene, camera, W, H);
        object_space_lines(scene, camera, W, H, &depth, thresholds).unwrap()
    }

    /// Where a world point lands, in pixel coordinates (pixel (x, y) covers [x, x + 1) × [y, y + 1)).
    fn project(camera: &Camera, p: Vec3) -> Vec2 {
        let ndc = (camera.proj(W as f32 / H as f32) * camera.view()).project_point3(p);
        Vec2::new((ndc.x + 1.0) * 0.5 * W as f32, (ndc.y + 1.0) * 0.5 * H as f32)
    }

    /// The centres of a mask's set pixels.
    fn pixels(mask: &[bool]) -> Vec<Vec2> {
        (0..mask.len())
            .filter(|&i| mask[i])
            .map(|i| Vec2::new((i % W as usize) as f32 + 0.5, (i / W as usize) as f32 + 0.5))
            .collect()
    }

    fn near(mask: &[bool], p: Vec2, radius: f32) -> bool {
        pixels(mask).iter().any(|c| c.distance(p) <= radius)
    }

    fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
        let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        p.distance(a.lerp(b, t))
    }

    /// Checks that every point of the projected segments (ends excluded by `from..=to` tenths) has
    /// a pixel of `mask` within a pixel, and that every pixel of `mask` lies within 1.5 px of one.
    fn assert_traces(mask: &[bool], camera: &Camera, segments: &[(Vec3, Vec3)], what: &str) {
        for &(a, b) in segments {
            for t in 1..=9 {
                let p = project(camera, a.lerp(b, t as f32 / 10.0));
                assert!(near(mask, p, 1.0), "{what}: no line at {p} ({a} – {b}, t = {t}/10)");
            }
        }
        let projected: Vec<(Vec2, Vec2)> =
            segments.iter().map(|&(a, b)| (project(camera, a), project(camera, b))).collect();
        for c in pixels(mask) {
            let d =
                projected.iter().map(|&(a, b)| segment_distance(c, a, b)).fold(f32::MAX, f32::min);
            assert!(d <= 1.5, "{what}: pixel {c} is {d} px from every expected line");
        }
    }

    fn corner(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z) * 0.5
    }

    /// A unit cube's edges as a camera in the (+, +, +) octant sees them: the three from the
    /// near corner are visible creases, the three from the far corner hidden, the other six the
    /// outline (a hexagon).
    fn cube_edges() -> [Vec<(Vec3, Vec3)>; 3] {
        let (near, far) = (corner(1.0, 1.0, 1.0), corner(-1.0, -1.0, -1.0));
        let visible = [(-1.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, -1.0)]
            .map(|(x, y, z)| (near, corner(x, y, z)))
            .to_vec();
        let hidden = [(1.0, -1.0, -1.0), (-1.0, 1.0, -1.0), (-1.0, -1.0, 1.0)]
            .map(|(x, y, z)| (far, corner(x, y, z)))
            .to_vec();
        let ring = [
            (-1.0, 1.0, 1.0),
            (-1.0, 1.0, -1.0),
            (1.0, 1.0, -1.0),
            (1.0, -1.0, -1.0),
            (1.0, -1.0, 1.0),
            (-1.0, -1.0, 1.0),
        ]
        .map(|(x, y, z)| corner(x, y, z));
        let outline = (0..6).map(|i| (ring[i], ring[(i + 1) % 6])).collect();
        [visible, hidden, outline]
    }

    fn cube_camera() -> Camera {
        camera(Vec3::new(2.6, 2.2, 3.0), Vec3::ZERO, Vec3::Y)
    }

    fn cube_mesh() -> Mesh {
        shapes::mesh("cube", &shapes::cuboid(Vec3::splat(-0.5), Vec3::splat(0.5)), 0).unwrap()
    }

    #[test]
    fn cube_from_a_corner() {
        let cam = cube_camera();
        let lines = render(&scene(vec![cube_mesh()]), &cam, &EdgeThresholds::default());
        let [visible, hidden, outline] = cube_edges();
        assert_traces(&lines.crease, &cam, &visible, "crease");
        assert_traces(&lines.silhouette, &cam, &outline, "silhouette");
        let drawn: Vec<(Vec2, Vec2)> = visible
            .iter()
            .chain(&outline)
            .map(|&(a, b)| (project(&cam, a), project(&cam, b)))
            .collect();
        let mut checked = 0;
        for (a, b) in hidden {
            for t in 1..=19 {
                let p = project(&cam, a.lerp(b, t as f32 / 20.0));
                // Where a hidden edge crosses a drawn one on screen, the drawn one is there.
                if drawn.iter().any(|&(da, db)| segment_distance(p, da, db) < 4.0) {
                    continue;
                }
                checked += 1;
                assert!(!near(&lines.crease, p, 2.0), "hidden edge drawn as a crease at {p}");
                assert!(!near(&lines.silhouette, p, 2.0), "hidden edge drawn as outline at {p}");
            }
        }
        assert!(checked >= 40, "only {checked} hidden points clear of the drawn lines");
        // With a crease threshold below 90° the cube has no creases, and its outline stays.
        let blunt = EdgeThresholds { convex_crease_deg: 89.0, concave_crease_deg: 75.0 };
        let lines_blunt = render(&scene(vec![cube_mesh()]), &cam, &blunt);
        assert!(!lines_blunt.crease.contains(&true));
        assert_eq!(lines_blunt.silhouette, lines.silhouette);
    }

    #[test]
    fn winding_does_not_matter() {
        let cam = cube_camera();
        let lines = render(&scene(vec![cube_mesh()]), &cam, &EdgeThresholds::default());
        let mut flipped = cube_mesh();
        for t in flipped.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        assert_eq!(render(&scene(vec![flipped]), &cam, &EdgeThresholds::default()), lines);
    }

    #[test]
    fn welding_is_per_scene() {
        // The same cube as six one-quad meshes (six materials, say): its edges are shared between
        // meshes and must be the same creases and outline, not twelve open boundaries.
        let (o, x, y, z) = (Vec3::splat(-0.5), Vec3::X, Vec3::Y, Vec3::Z);
        let faces = [(o, z, y), (o + x, y, z), (o, x, z), (o + y, z, x), (o, y, x), (o + z, x, y)];
        let meshes = faces
            .iter()
            .enumerate()
            .map(|(i, &(origin, u, v))| {
                shapes::mesh("face", &shapes::quad(origin, u, v), i).unwrap()
            })
            .collect();
        let cam = cube_camera();
        let split = render(&scene(meshes), &cam, &EdgeThresholds::default());
        let whole = render(&scene(vec![cube_mesh()]), &cam, &EdgeThresholds::default());
        for (truth, found) in
            [(&whole.crease, &split.crease), (&whole.silhouette, &split.silhouette)]
        {
            let pr = precision_recall(truth, found, W, H, 1.0).unwrap();
            assert!(pr.precision >= 0.99 && pr.recall >= 0.99, "{pr:?}");
        }
        let [visible, _, _] = cube_edges();
        assert_traces(&split.crease, &cam, &visible, "split cube crease");
    }

    #[test]
    fn sphere_outline_is_a_circle_without_creases() {
        // `shapes::uv_sphere` computes its seam and south pole with f32 sines, which are not
        // exactly 0 there (sin(τ) ≈ 1.7 · 10⁻⁷): exact welding would leave them open, as a real
        // boundary. Snap them, for a closed sphere.
        let (segments, rings) = (128, 64);
        let mut indexed = shapes::uv_sphere(Vec3::ZERO, 1.0, segments, rings);
        let index = |ring: u32, segment: u32| (ring * (segments + 1) + segment) as usize;
        for ring in 0..=rings {
            indexed.positions[index(ring, segments)] = indexed.positions[index(ring, 0)];
        }
        for segment in 0..=segments {
            indexed.positions[index(0, segment)] = Vec3::Y;
            indexed.positions[index(rings, segment)] = -Vec3::Y;
        }
        let sphere = scene(vec![shapes::mesh("sphere", &indexed, 0).unwrap()]);
        // A sphere centred on the view axis projects to a circle; the tangent cone from the eye
        // has half-angle asin(r / distance). The 128 × 64 mesh's outline zigzags within 0.3 px of
        // it, and a pixel's centre is within 0.71 px of the samples that set it.
        let radius = (1.0 / 24f32.sqrt()) / 15f32.to_radians().tan() * H as f32 / 2.0;
        let centre = Vec2::new(W as f32, H as f32) / 2.0;
        for eye in [Vec3::new(0.0, 0.0, 5.0), Vec3::new(3.0, 2.0, -4.0).normalize() * 5.0] {
            let cam = camera(eye, Vec3::ZERO, Vec3::Y);
            let lines = render(&sphere, &cam, &EdgeThresholds::default());
            assert!(!lines.crease.contains(&true), "a smooth sphere has no creases");
            let mut bins = [false; 180];
            for p in pixels(&lines.silhouette) {
                let r = p.distance(centre);
                assert!((r - radius).abs() <= 1.0, "outline pixel {p} at radius {r}, not {radius}");
                let angle = (p - centre).to_angle().to_degrees().rem_euclid(360.0);
                bins[(angle / 2.0) as usize % 180] = true;
            }
            assert!(bins.iter().all(|&b| b), "the outline has gaps: {bins:?}");
        }
    }

    /// A V-groove of two one-quad meshes (wound inconsistently: both run the shared bottom edge
    /// the same way) opening upwards (+y) at `opening_deg`, its bottom edge on the x axis.
    fn groove(opening_deg: f32) -> (Scene, (Vec3, Vec3)) {
        let half = (opening_deg / 2.0).to_radians();
        let (o, u) = (Vec3::new(-1.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0));
        let side = |s: f32| Vec3::new(0.0, half.cos(), s * half.sin());
        let meshes = [1.0, -1.0]
            .map(|s| shapes::mesh("side", &shapes::quad(o, u, side(s)), 0).unwrap())
            .to_vec();
        (scene(meshes), (o, o + u))
    }

    #[test]
    fn v_groove_creases_by_angle_and_side() {
        let above = camera(Vec3::new(0.35, 3.5, 0.4), Vec3::new(0.0, 0.2, 0.0), Vec3::Z);
        let below = camera(Vec3::new(0.35, -3.5, 0.4), Vec3::new(0.0, 0.2, 0.0), Vec3::Z);
        // Seen from above a groove is a valley (concave threshold 75°); from below, a ridge
        // (convex threshold 134.43°).
        for (opening, cam, crease) in
            [(60.0, above, true), (90.0, above, false), (60.0, below, true), (90.0, below, true)]
        {
            let (scene, (a, b)) = groove(opening);
            let lines = render(&scene, &cam, &EdgeThresholds::default());
            let what = format!("{opening}° from y = {}", cam.eye.y);
            if crease {
                let (pa, pb) = (project(&cam, a), project(&cam, b));
                for t in 3..=7 {
                    let p = project(&cam, a.lerp(b, t as f32 / 10.0));
                    assert!(near(&lines.crease, p, 1.0), "{what}: no crease at {p}");
                }
                for c in pixels(&lines.crease) {
                    assert!(segment_distance(c, pa, pb) <= 1.5, "{what}: crease pixel at {c}");
                }
            } else {
                assert!(!lines.crease.contains(&true), "{what}: a crease");
            }
            for t in 3..=7 {
                // The bottom edge is shared between the two meshes: welded, not a boundary.
                let p = project(&cam, a.lerp(b, t as f32 / 10.0));
                assert!(!near(&lines.silhouette, p, 2.0), "{what}: outline along the bottom");
            }
            // The rims are open boundaries.
            let half = (opening / 2.0f32).to_radians();
            for s in [1.0, -1.0] {
                let rim = Vec3::new(0.0, half.cos(), s * half.sin());
                let p = project(&cam, rim);
                assert!(near(&lines.silhouette, p, 1.0), "{what}: no rim at {p}");
            }
        }
    }

    #[test]
    fn non_manifold_edges_use_the_faces_the_eye_looks_between() {
        // A fin standing on a plane: the base edge (0, 0, ±1) has three faces.
        let q = |o: Vec3, u: Vec3, v: Vec3| shapes::mesh("q", &shapes::quad(o, u, v), 0).unwrap();
        let (x, y, z2) = (Vec3::X, Vec3::Y, Vec3::Z * 2.0);
        let scene = scene(vec![
            q(Vec3::new(-1.0, 0.0, -1.0), x, z2),
            q(Vec3::new(0.0, 0.0, -1.0), x, z2),
            q(Vec3::new(0.0, 0.0, -1.0), z2, y),
        ]);
        let base = |eye: Vec3, concave: f32| {
            let thresholds = EdgeThresholds { concave_crease_deg: concave, ..Default::default() };
            let on_base = |p: Vec3| p.x == 0.0 && p.y == 0.0;
            let edges = contour_edges(&scene, eye, &thresholds);
            let found: Vec<EdgeKind> =
                edges.iter().filter(|e| on_base(e.a) && on_base(e.b)).map(|e| e.kind).collect();
            assert!(found.len() <= 1, "{found:?}");
            found.first().copied()
        };
        // Above, on either side of the fin: a 90° valley, a crease only when 90° < the threshold.
        for eye in [Vec3::new(1.5, 2.0, 0.3), Vec3::new(-1.5, 2.0, 0.3)] {
            assert_eq!(base(eye, 75.0), None);
            assert_eq!(base(eye, 100.0), Some(EdgeKind::Crease));
        }
        // Below, the plane is flat and the fin out of sight.
        assert_eq!(base(Vec3::new(0.5, -2.0, 0.3), 179.0), None);
        // The fin's top and the plane's border are open boundaries.
        let edges = contour_edges(&scene, Vec3::new(1.5, 2.0, 0.3), &EdgeThresholds::default());
        let boundaries = edges.iter().filter(|e| e.kind == EdgeKind::Silhouette).count();
        assert_eq!(boundaries, 3 + 3 + 3);
    }

    #[test]
    fn thin_layers_are_told_apart() {
        // A small square 0.3 % of the depth behind or in front of a large one (a thin wall, a
        // decal): its outline is hidden or visible accordingly.
        let cam = camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let big = shapes::quad(Vec3::new(-1.0, -1.0, 0.0), Vec3::X * 2.0, Vec3::Y * 2.0);
        for (offset, visible) in [(-0.015, false), (0.015, true)] {
            let small = shapes::quad(Vec3::new(-0.5, -0.5, offset), Vec3::X, Vec3::Y);
            let scene = scene(vec![
                shapes::mesh("big", &big, 0).unwrap(),
                shapes::mesh("small", &small, 0).unwrap(),
            ]);
            let lines = render(&scene, &cam, &EdgeThresholds::default());
            let p = small.positions.clone();
            let outline: Vec<(Vec3, Vec3)> = (0..4).map(|i| (p[i], p[(i + 1) % 4])).collect();
            for &(a, b) in &outline {
                for t in 1..=9 {
                    let q = project(&cam, a.lerp(b, t as f32 / 10.0));
                    assert_eq!(near(&lines.silhouette, q, 1.0), visible, "offset {offset} at {q}");
                }
            }
            assert!(!lines.crease.contains(&true));
        }
    }

    #[test]
    fn edges_crossing_the_near_plane_are_clipped() {
        // A floor running from behind the camera to far in front of it.
        let floor = shapes::quad(Vec3::new(-1.0, 0.0, 10.0), Vec3::X * 2.0, Vec3::Z * -20.0);
        let scene = scene(vec![shapes::mesh("floor", &floor, 0).unwrap()]);
        let cam = camera(Vec3::new(0.0, 1.0, 5.0), Vec3::ZERO, Vec3::Y);
        // The z-buffer skips triangles crossing the near plane: feed a depth buffer that is all
        // background, so every in-frustum sample is visible.
        let depth = vec![0.0; (W * H) as usize];
        let lines =
            object_space_lines(&scene, &cam, W, H, &depth, &EdgeThresholds::default()).unwrap();
        let view = cam.view();
        let corners = floor.positions.clone();
        let mut expected = Vec::new();
        for i in 0..4 {
            let (a, b) = (corners[i], corners[(i + 1) % 4]);
            for t in 0..=4000 {
                let p = a.lerp(b, t as f32 / 4000.0);
                if -view.transform_point3(p).z > cam.near * 1.01 {
                    expected.push(project(&cam, p));
                }
            }
        }
        let set = pixels(&lines.silhouette);
        assert!(set.len() > 100);
        for c in set {
            let d = expected.iter().map(|e| e.distance(c)).fold(f32::MAX, f32::min);
            assert!(d <= 1.5, "pixel {c} is {d} px from the floor's visible border");
        }
        for x in [-1.0, 1.0] {
            assert!(near(&lines.silhouette, project(&cam, Vec3::new(x, 0.0, 0.0)), 1.0));
        }
    }

    #[test]
    fn bad_input_is_an_error_or_nothing_never_a_panic() {
        let cam = camera(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let thresholds = EdgeThresholds::default();
        let empty = Scene::default();
        let lines = object_space_lines(&empty, &cam, 16, 8, &[0.0; 128], &thresholds).unwrap();
        assert_eq!((lines.silhouette.len(), lines.crease.len()), (128, 128));
        assert!(!lines.silhouette.contains(&true) && !lines.crease.contains(&true));
        assert!(object_space_lines(&empty, &cam, 0, 0, &[], &thresholds)
            .unwrap()
            .crease
            .is_empty());
        assert!(object_space_lines(&empty, &cam, 16, 8, &[0.0; 127], &thresholds).is_err());
        assert!(object_space_lines(&empty, &cam, u32::MAX, u32::MAX, &[], &thresholds).is_err());
        let bad_camera = Camera { target: cam.eye, ..cam };
        assert!(object_space_lines(&empty, &bad_camera, 16, 8, &[0.0; 128], &thresholds).is_err());

        let v = |position: [f32; 3]| Vertex { position, ..Default::default() };
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let broken = Mesh {
            name: "broken".into(),
            vertices: vec![
                v([0.0, 0.0, 0.0]),
                v([1.0, 0.0, 0.0]),
                v([0.0, 1.0, 0.0]),
                v([nan, 0.0, 0.0]),
                v([inf, 0.0, 0.0]),
                v([2.0, 0.0, 0.0]),
                v([1e38, 1e38, 0.0]),
                v([-1e38, 0.0, 1e38]),
                v([0.0, 0.0, 4.95]),
                v([0.0, 0.5, 30.0]),
                v([-0.0, 0.0, 0.0]),
            ],
            #[rustfmt::skip]
            indices: vec![
                0, 1, 2, // fine
                0, 1, 3, 0, 1, 4, // non-finite
                0, 1, 5, 0, 0, 1, 10, 0, 1, // degenerate (collinear, repeated, welded -0.0)
                0, 1, 99, // out of range
                0, 6, 7, 6, 7, 2, // huge
                0, 8, 1, 2, 9, 1, // into and behind the near plane
                0, 1, // not a whole triangle
            ],
            material: 7,
            instances: Vec::new(),
        };
        let scene = scene(vec![broken.clone(), broken]);
        let n = (W * H) as usize;
        let depths = [vec![0.0; n], vec![f32::NAN; n], vec![inf; n], vec![-1.0; n], vec![1e-30; n]];
        let nan_thresholds = EdgeThresholds { convex_crease_deg: nan, concave_crease_deg: nan };
        for depth in &depths {
            for t in [&thresholds, &nan_thresholds] {
                object_space_lines(&scene, &cam, W, H, depth, t).unwrap();
            }
        }
        // Everything at the eye, on the far plane, or a tiny image.
        let close = Camera { near: 1e-6, far: 1e6, ..cam };
        object_space_lines(&scene, &close, 1, 1, &[0.0], &thresholds).unwrap();
        object_space_lines(&scene, &close, 1, 3000, &vec![1.0; 3000], &thresholds).unwrap();
    }

    /// A `w × h` mask with the given pixels set.
    fn mask(w: u32, h: u32, set: impl IntoIterator<Item = (u32, u32)>) -> Vec<bool> {
        let mut mask = vec![false; (w * h) as usize];
        for (x, y) in set {
            mask[(y * w + x) as usize] = true;
        }
        mask
    }

    #[test]
    fn precision_recall_on_hand_made_masks() {
        let (w, h) = (64, 40);
        let line = |dx: u32, dy: u32| mask(w, h, (5..35).map(|y| (20 + dx, y + dy)));
        let pr = |truth: &[bool], found: &[bool], tol: f32| {
            let r = precision_recall(truth, found, w, h, tol).unwrap();
            (r.precision, r.recall)
        };
        assert_eq!(pr(&line(0, 0), &line(0, 0), 0.0), (1.0, 1.0));
        assert_eq!(pr(&line(0, 0), &line(0, 0), 1.5), (1.0, 1.0));
        assert_eq!(pr(&line(0, 0), &line(1, 0), 1.5), (1.0, 1.0));
        assert_eq!(pr(&line(0, 0), &line(1, 0), 0.5), (0.0, 0.0));
        assert_eq!(pr(&line(0, 0), &line(1, 1), 1.5), (1.0, 1.0), "√2 ≤ 1.5");
        assert_eq!(pr(&line(0, 0), &line(3, 0), 1.5), (0.0, 0.0));
        assert_eq!(pr(&line(0, 0), &line(3, 0), 3.0), (1.0, 1.0));
        assert_eq!(pr(&line(0, 0), &line(0, 0), f32::NAN), (1.0, 1.0), "NaN is exact matching");
        // Half the line found: everything found is right, half the truth is missed.
        let half = mask(w, h, (5..20).map(|y| (20, y)));
        assert_eq!(pr(&line(0, 0), &half, 0.0), (1.0, 0.5));
        assert_eq!(pr(&half, &line(0, 0), 0.0), (0.5, 1.0));
        // Empty sets.
        let none = mask(w, h, []);
        assert_eq!(pr(&none, &none, 1.5), (1.0, 1.0));
        assert_eq!(pr(&none, &line(0, 0), 1.5), (0.0, 1.0));
        assert_eq!(pr(&line(0, 0), &none, 1.5), (1.0, 0.0));
        let counts = precision_recall(&line(0, 0), &half, w, h, 1.0).unwrap();
        assert_eq!((counts.truth, counts.found), (30, 15));
        // Wrong sizes are errors; an empty image is not.
        assert!(precision_recall(&none, &none[1..], w, h, 1.0).is_err());
        assert!(precision_recall(&none[1..], &none, w, h, 1.0).is_err());
        let empty = precision_recall(&[], &[], 0, 7, 1.0).unwrap();
        assert_eq!((empty.precision, empty.recall), (1.0, 1.0));
    }

    #[test]
    fn distance_transform_is_exact() {
        // Random masks (a fixed linear congruential sequence), including an all-empty one, against
        // brute force.
        let mut seed = 12345u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as u32
        };
        for (w, h, density) in [(37, 23, 40), (1, 17, 5), (29, 1, 5), (16, 16, 0), (50, 31, 2)] {
            let mask: Vec<bool> =
                (0..w * h).map(|_| density > 0 && random() % 100 < density).collect();
            let got = squared_distance_transform(&mask, w, h);
            for y in 0..h {
                for x in 0..w {
                    let brute = (0..w * h)
                        .filter(|&i| mask[i])
                        .map(|i| {
                            let (dx, dy) = ((i % w) as f64 - x as f64, (i / w) as f64 - y as f64);
                            dx * dx + dy * dy
                        })
                        .fold(FAR, f64::min);
                    let d = got[y * w + x];
                    assert!(
                        d == brute || (brute >= FAR && d >= FAR),
                        "{w}×{h} at ({x}, {y}): {d} vs {brute}"
                    );
                }
            }
        }
    }

    #[test]
    fn precision_recall_at_full_hd() {
        // Two offset circles on 1920 × 1080: runs in linear time, and the numbers are sane.
        let (w, h) = (1920u32, 1080u32);
        let circle = |cx: f32, r: f32| {
            mask(
                w,
                h,
                (0..20_000).map(move |i| {
                    let a = i as f32 / 20_000.0 * std::f32::consts::TAU;
                    ((cx + r * a.cos()) as u32, (540.0 + r * a.sin()) as u32)
                }),
            )
        };
        let start = std::time::Instant::now();
        let pr = precision_recall(&circle(960.0, 400.0), &circle(961.0, 400.0), w, h, 1.5);
        let pr = pr.unwrap();
        assert!(pr.precision == 1.0 && pr.recall == 1.0, "{pr:?}");
        assert!(start.elapsed().as_secs_f32() < 10.0, "{:?}", start.elapsed());
    }
}

impl From<&crate::style::Lines> for EdgeThresholds {
    fn from(lines: &crate::style::Lines) -> Self {
        EdgeThresholds {
            convex_crease_deg: lines.convex_crease_deg,
            concave_crease_deg: lines.concave_crease_deg,
        }
    }
}

/// How well a frame's screen-space lines match the object-space truth, per line type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineQuality {
    /// Silhouettes (the edge pass's silhouette bit against visible silhouette edges).
    pub silhouette: PrecisionRecall,
    /// Creases (the crease bit against visible crease edges).
    pub crease: PrecisionRecall,
}

/// Renders `scene` with `renderer` from `camera` and compares the frame's silhouette and
/// crease pixels with [`object_space_lines`] computed on the frame's own depth buffer, within
/// `tolerance_px`. The renderer must hold `scene` (see [`crate::Renderer::set_scene`]). The
/// frame's pixels are, with the screen-space line method, those the edge pass flags; with the
/// object-space method, those the contour pass puts any ink on (a line's coverage reaches
/// `width / 2 + 0.5` px from its centre: within 1.5 px for widths up to 2 px on the output).
pub fn line_quality(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    camera: &Camera,
    tolerance_px: f32,
) -> Result<LineQuality> {
    use crate::vk::shaders::shared::{EDGE_CREASE, EDGE_SILHOUETTE};
    renderer.render(camera)?;
    let gbuffer = renderer.read_gbuffer()?;
    let flags = renderer.read_edges()?;
    let (width, height) = (gbuffer.width, gbuffer.height);
    let depth: Vec<f32> = gbuffer.surface.iter().map(|s| s[0]).collect();
    let thresholds = EdgeThresholds::from(&renderer.style().lines);
    let truth = object_space_lines(scene, camera, width, height, &depth, &thresholds)?;
    let (silhouette, crease): (Vec<bool>, Vec<bool>) = match renderer.style().lines.method {
        crate::style::LineMethod::Screen => {
            flags.iter().map(|f| (f & EDGE_SILHOUETTE != 0, f & EDGE_CREASE != 0)).unzip()
        }
        crate::style::LineMethod::Object => {
            renderer.read_contours()?.iter().map(|c| (c[0] > 0, c[1].max(c[2]) > 0)).unzip()
        }
    };
    Ok(LineQuality {
        silhouette: precision_recall(&truth.silhouette, &silhouette, width, height, tolerance_px)?,
        crease: precision_recall(&truth.crease, &crease, width, height, tolerance_px)?,
    })
}
