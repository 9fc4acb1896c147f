//! Generates gongbi's default scene: a long-necked celadon vase (长颈瓶) holding a lotus bud and
//! a young lotus leaf, standing on a hexagonal rosewood stand with a recessed waist (束腰) and six
//! small feet. Writes `assets/default_scene.obj` and `assets/default_scene.mtl`.
//!
//! Writes `assets/default_scene_bud.png` too, the bud's colour from base to tip. Run with
//! `cargo run --example make_default_scene`. The program uses std and the `image` crate (for
//! that PNG) and has no randomness, so the output is the same on every run and every machine.
//!
//! Painted as a gongbi painter draws these things: the leaf's veins radiate from its centre
//! and its rim is slightly wavy, the bud is divided into petals and graded from a rouge tip to
//! white at its base, the stand is a light ochre that does not outweigh the vase.
//!
//! The scene is shaped to exercise the renderer:
//! - hard creases, written with split normals (one position, one normal per side), so shading
//!   and crease lines are crisp: every edge of the stand (the 90° rim of the top, the hexagon's
//!   120° corners, the bottom edges, the feet) and the vase's foot ring and cut lip;
//! - concave folds with smooth normals, for the curvature term: the vase's neck-to-shoulder
//!   fold, the inside of its flared lip, the two coves (valleys) around the stand's waist and
//!   the cupped top of the lotus leaf;
//! - smooth convex surfaces that face every direction relative to a key light from the upper
//!   left front, so all five shading steps appear on the vase body and the bud.
//!
//! Every part is one sweep of a 2D profile (radius, height) around an axis: round sections make
//! surfaces of revolution with analytic normals, polygonal sections make the faceted stand and
//! feet (prisms with bevels), and an axis that follows a spline makes the stems.
//! Units: Y up, the scene is scaled to 2 units tall and centred on the origin.

use std::f64::consts::{PI, TAU};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::Path;

type V2 = [f64; 2];
type V3 = [f64; 3];

const UP: V3 = [0.0, 1.0, 0.0];
const RIGHT: V3 = [1.0, 0.0, 0.0];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: V3) -> V3 {
    scale(a, 1.0 / dot(a, a).sqrt())
}

/// A uniform Catmull-Rom spline through hand-placed points: it passes through every point and
/// has a continuous tangent, so a profile drawn as a few points comes out smooth. The end
/// tangents are one-sided, which lets a stroke end at an angle (a crease with the next one).
struct Spline<const N: usize> {
    points: Vec<[f64; N]>,
}

impl<const N: usize> Spline<N> {
    fn spans(&self) -> usize {
        self.points.len() - 1
    }

    fn tangent(&self, k: usize) -> [f64; N] {
        let p = &self.points;
        let last = p.len() - 1;
        let (ahead, behind, weight) = match k {
            0 => (p[1], p[0], 1.0),
            _ if k == last => (p[last], p[last - 1], 1.0),
            _ => (p[k + 1], p[k - 1], 0.5),
        };
        std::array::from_fn(|d| (ahead[d] - behind[d]) * weight)
    }

    /// The point and its derivative on span `k` at `t` in [0, 1] (cubic Hermite form).
    fn eval(&self, k: usize, t: f64) -> ([f64; N], [f64; N]) {
        let (p0, p1, m0, m1) =
            (self.points[k], self.points[k + 1], self.tangent(k), self.tangent(k + 1));
        let (t2, t3) = (t * t, t * t * t);
        let h = [2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + t, -2.0 * t3 + 3.0 * t2, t3 - t2];
        let dh =
            [6.0 * t2 - 6.0 * t, 3.0 * t2 - 4.0 * t + 1.0, -6.0 * t2 + 6.0 * t, 3.0 * t2 - 2.0 * t];
        let mix = |w: [f64; 4]| -> [f64; N] {
            std::array::from_fn(|d| w[0] * p0[d] + w[1] * m0[d] + w[2] * p1[d] + w[3] * m1[d])
        };
        (mix(h), mix(dh))
    }

    /// The point and derivative at `u` in [0, 1] along the whole spline (each span gets an
    /// equal share of `u`).
    fn at(&self, u: f64) -> ([f64; N], [f64; N]) {
        let s = u * self.spans() as f64;
        let k = (s.floor() as usize).min(self.spans() - 1);
        self.eval(k, s - k as f64)
    }
}

/// A point of a profile in the (radius, height) half-plane, with the unit profile normals of the
/// spans below and above it. They are equal on a smooth curve and differ at a crease, where the
/// sweep then writes two normals for the one position.
#[derive(Clone, Copy)]
struct Ring {
    r: f64,
    y: f64,
    below: V2,
    above: V2,
}

/// Builds a profile from strokes. Each stroke is a smooth spline through its points and starts
/// where the previous one ended; the joints between strokes are creases. A two-point stroke is a
/// straight line and is not subdivided (flat faces need no inner vertices); longer strokes are
/// sampled about every `step`.
///
/// Profiles run so that the solid lies on their left (outward along the bottom, up the outside,
/// inward over the top, down any inside), which makes (dy, -dr) the outward normal and the
/// sweep's triangles counter-clockwise seen from outside.
fn profile(strokes: &[&[V2]], step: f64) -> Vec<Ring> {
    let mut rings: Vec<Ring> = Vec::new();
    for stroke in strokes {
        let spline = Spline { points: stroke.to_vec() };
        for k in 0..spline.spans() {
            let [a, b] = [spline.points[k], spline.points[k + 1]];
            let samples = if stroke.len() == 2 {
                1
            } else {
                (((b[0] - a[0]).hypot(b[1] - a[1])) / step).ceil() as usize
            };
            for i in 0..=samples {
                let (p, d) = spline.eval(k, i as f64 / samples as f64);
                let length = d[0].hypot(d[1]);
                let normal = [d[1] / length, -d[0] / length];
                assert!(p[0] >= 0.0, "profile crosses the axis at {p:?}");
                if i == 0 {
                    // A span's first sample is the previous span's last one. Inside a stroke the
                    // tangent is continuous, so it is skipped; at a stroke's start it is the
                    // crease, which keeps the previous stroke's normal below and takes this one.
                    if k > 0 {
                        continue;
                    }
                    if let Some(last) = rings.last_mut() {
                        assert!((last.r - p[0]).abs() + (last.y - p[1]).abs() < 1e-12);
                        last.above = normal;
                        continue;
                    }
                }
                rings.push(Ring { r: p[0], y: p[1], below: normal, above: normal });
            }
        }
    }
    rings
}

/// The cross-section a profile is swept around.
#[derive(Clone, Copy)]
enum Section {
    /// A circle of `segments` columns with smooth normals all round.
    Round { segments: usize },
    /// A regular polygon whose apothem is the profile radius, its first corner on the frame's
    /// `u` axis. Each face keeps its own normals, so the corners are creases; `subdiv` splits a
    /// face into that many columns to keep the triangles from getting too thin.
    Polygon { sides: usize, subdiv: usize },
}

impl Section {
    fn columns(self) -> usize {
        match self {
            Section::Round { segments } => segments,
            Section::Polygon { sides, subdiv } => sides * subdiv,
        }
    }

    /// Column `j` at unit radius (unit apothem), in the frame's (u, w) plane.
    fn point(self, j: usize) -> V2 {
        match self {
            Section::Round { segments } => {
                let angle = TAU * j as f64 / segments as f64;
                [angle.cos(), angle.sin()]
            }
            Section::Polygon { sides, subdiv } => {
                let corner = |c: usize| {
                    let angle = TAU * c as f64 / sides as f64;
                    let reach = 1.0 / (PI / sides as f64).cos();
                    [angle.cos() * reach, angle.sin() * reach]
                };
                let (a, b) = (corner(j / subdiv), corner(j / subdiv + 1));
                let f = (j % subdiv) as f64 / subdiv as f64;
                [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f]
            }
        }
    }

    /// Normals written per ring: one per column on a circle, one per face on a polygon.
    fn normal_slots(self) -> usize {
        match self {
            Section::Round { segments } => segments,
            Section::Polygon { sides, .. } => sides,
        }
    }

    /// The normal slot used at vertex column `j` of the quad in column `quad`.
    fn normal_slot(self, quad: usize, j: usize) -> usize {
        match self {
            Section::Round { segments } => j % segments,
            Section::Polygon { subdiv, .. } => quad / subdiv,
        }
    }

    /// The outward direction of a normal slot, in the frame's (u, w) plane.
    fn slot_direction(self, slot: usize) -> V2 {
        let angle = match self {
            Section::Round { segments } => TAU * slot as f64 / segments as f64,
            Section::Polygon { sides, .. } => TAU * (slot as f64 + 0.5) / sides as f64,
        };
        [angle.cos(), angle.sin()]
    }
}

/// Where a profile height lands: the point on the axis, the axis direction, and the two radial
/// directions, orthonormal with `u × axis = w` so that the sweep's winding stays outward.
#[derive(Clone, Copy)]
struct Frame {
    origin: V3,
    axis: V3,
    u: V3,
    w: V3,
}

impl Frame {
    /// A frame at `origin` around `axis`, with `u` pointing as close to `toward` as it can.
    fn new(origin: V3, axis: V3, toward: V3) -> Frame {
        let axis = normalize(axis);
        let u = normalize(add(toward, scale(axis, -dot(toward, axis))));
        Frame { origin, axis, u, w: cross(u, axis) }
    }

    /// A straight axis: profile height `y` is the distance along `axis` from `origin`.
    fn straight(origin: V3, axis: V3, toward: V3) -> impl Fn(f64) -> Frame {
        let base = Frame::new(origin, axis, toward);
        move |y| Frame { origin: add(origin, scale(base.axis, y)), ..base }
    }

    fn point(&self, r: f64, radial: V2) -> V3 {
        add(self.origin, add(scale(self.u, r * radial[0]), scale(self.w, r * radial[1])))
    }

    fn normal(&self, direction: V2, profile_normal: V2) -> V3 {
        let [nr, ny] = profile_normal;
        let radial = add(scale(self.u, direction[0]), scale(self.w, direction[1]));
        normalize(add(scale(radial, nr), scale(self.axis, ny)))
    }
}

/// A triangle corner: a position index and a normal index, as OBJ's `v//vn` keeps them apart.
type Corner = (usize, usize);

#[derive(Clone, Default)]
struct Mesh {
    positions: Vec<V3>,
    normals: Vec<V3>,
    /// Texture coordinates per position (OBJ `v/vt/vn` with the position's index), or none.
    uvs: Vec<V2>,
    triangles: Vec<[Corner; 3]>,
}

impl Mesh {
    /// The triangles `pick` chooses, and the rest: two meshes that keep every position and
    /// normal, so that the edges they share weld into material boundaries.
    fn split(self, pick: impl Fn(&Mesh, &[Corner; 3]) -> bool) -> (Mesh, Mesh) {
        let (chosen, rest): (Vec<_>, Vec<_>) = self.triangles.iter().partition(|t| pick(&self, t));
        let part = |triangles: Vec<[Corner; 3]>| Mesh { triangles, ..self.clone() };
        (part(chosen), part(rest))
    }

    /// The mean of a triangle's corners and of its normals.
    fn centroid(&self, t: &[Corner; 3]) -> (V3, V3) {
        let mean = |f: &dyn Fn(Corner) -> V3| {
            let [a, b, c] = t.map(f);
            scale(add(add(a, b), c), 1.0 / 3.0)
        };
        (mean(&|c| self.positions[c.0]), mean(&|c| self.normals[c.1]))
    }
}

impl Frame {
    /// A point's distance from the axis, its angle around it (from `u` towards `w`, in
    /// [0, 2π)) and its height along it.
    fn polar(&self, p: V3) -> (f64, f64, f64) {
        let d = add(p, scale(self.origin, -1.0));
        let (x, z) = (dot(d, self.u), dot(d, self.w));
        ((x * x + z * z).sqrt(), z.atan2(x).rem_euclid(TAU), dot(d, self.axis))
    }
}

impl Mesh {
    /// Adds a triangle unless two of its corners share a position: those are the slivers of a
    /// quad that touches the axis, where a whole ring is one pole vertex.
    fn triangle(&mut self, corners: [Corner; 3]) {
        let [a, b, c] = corners.map(|corner| corner.0);
        if a != b && b != c && c != a {
            self.triangles.push(corners);
        }
    }
}

/// Sweeps a profile around the axis that `frame_at` gives for each profile height, into `mesh`.
/// Positions are shared around a ring (no seam) and across a crease; a ring on the axis is a
/// single pole vertex, so every closed profile gives a closed, watertight mesh.
fn sweep(mesh: &mut Mesh, rings: &[Ring], section: Section, frame_at: impl Fn(f64) -> Frame) {
    let columns = section.columns();
    let mut ring_start = Vec::with_capacity(rings.len());
    let mut normal_blocks = Vec::with_capacity(rings.len());
    for ring in rings {
        let frame = frame_at(ring.y);
        ring_start.push(mesh.positions.len());
        if ring.r == 0.0 {
            mesh.positions.push(frame.origin);
        } else {
            mesh.positions.extend((0..columns).map(|j| frame.point(ring.r, section.point(j))));
        }
        let mut block = |profile_normal: V2| {
            let start = mesh.normals.len();
            let slots = 0..section.normal_slots();
            mesh.normals
                .extend(slots.map(|s| frame.normal(section.slot_direction(s), profile_normal)));
            start
        };
        let below = block(ring.below);
        let above = if ring.above == ring.below { below } else { block(ring.above) };
        normal_blocks.push((below, above));
    }
    let position = |i: usize, j: usize| {
        if rings[i].r == 0.0 {
            ring_start[i]
        } else {
            ring_start[i] + j % columns
        }
    };
    for i in 0..rings.len() - 1 {
        let (lower, upper) = (normal_blocks[i].1, normal_blocks[i + 1].0);
        for quad in 0..columns {
            let corner = |ring: usize, block: usize, j: usize| {
                (position(ring, j), block + section.normal_slot(quad, j))
            };
            let a = corner(i, lower, quad);
            let b = corner(i + 1, upper, quad);
            let c = corner(i, lower, quad + 1);
            let d = corner(i + 1, upper, quad + 1);
            mesh.triangle([a, b, c]);
            mesh.triangle([c, b, d]);
        }
    }
}

/// The vase, in the stand's coordinates (its foot stands on the stand's top at y = 0).
/// A round belly on a foot ring, a shoulder that folds into a tall neck, and a flared mouth. The
/// fold is tight enough (its profile radius is well under the neck's) to be concave in mean
/// curvature, not just in profile, so the curvature term darkens it.
fn vase() -> Mesh {
    let rings = profile(
        &[
            // Underside: the recessed base inside the foot ring, then the ring itself. The
            // ring's edges and its join with the belly are creases.
            &[[0.0, 0.03], [0.2, 0.03]],
            &[[0.2, 0.03], [0.212, 0.0]],
            &[[0.212, 0.0], [0.25, 0.0]],
            &[[0.25, 0.0], [0.258, 0.07]],
            // The outside, one smooth curve: the belly swells to its widest low down, narrows
            // through a concave fold into the neck, and flares out to the mouth.
            &[
                [0.258, 0.07],
                [0.33, 0.12],
                [0.415, 0.22],
                [0.462, 0.34],
                [0.458, 0.47],
                [0.41, 0.6],
                [0.33, 0.7],
                [0.24, 0.775],
                [0.165, 0.83],
                [0.125, 0.862],
                [0.108, 0.89],
                [0.103, 0.93],
                [0.102, 1.0],
                [0.104, 1.1],
                [0.108, 1.2],
                [0.118, 1.3],
                [0.138, 1.4],
                [0.172, 1.48],
                [0.215, 1.53],
            ],
            // The cut lip, flat on top, with sharp edges inside and out.
            &[[0.215, 1.53], [0.198, 1.536]],
            // The inside of the flare and the neck, down to a hidden floor.
            &[
                [0.198, 1.536],
                [0.158, 1.49],
                [0.123, 1.42],
                [0.1, 1.33],
                [0.09, 1.24],
                [0.088, 1.18],
            ],
            &[[0.088, 1.18], [0.0, 1.18]],
        ],
        0.016,
    );
    let mut mesh = Mesh::default();
    sweep(&mut mesh, &rings, Section::Round { segments: 96 }, Frame::straight([0.0; 3], UP, RIGHT));
    mesh
}

/// The stand: a hexagonal top slab with a sharp rim over a recessed waist between two coves,
/// a bead moulding below, and six square feet set corner-out under the hexagon's corners.
fn stand() -> Mesh {
    let body = profile(
        &[
            &[[0.0, -0.205], [0.58, -0.205]],
            // The bead, the lower cove, the waist, the upper cove and the slab's underside,
            // smooth from end to end: the coves are the valleys.
            &[
                [0.58, -0.205],
                [0.6, -0.196],
                [0.61, -0.18],
                [0.604, -0.163],
                [0.584, -0.151],
                [0.553, -0.141],
                [0.537, -0.125],
                [0.533, -0.105],
                [0.538, -0.086],
                [0.56, -0.074],
                [0.6, -0.066],
                [0.645, -0.056],
            ],
            &[[0.645, -0.056], [0.645, 0.0]],
            &[[0.645, 0.0], [0.0, 0.0]],
        ],
        0.008,
    );
    let mut mesh = Mesh::default();
    let hexagon = Section::Polygon { sides: 6, subdiv: 10 };
    sweep(&mut mesh, &body, hexagon, Frame::straight([0.0; 3], UP, RIGHT));

    // Each foot is a square prism, tapered and bevelled at the bottom; its top sinks into the
    // stand's bottom so no crack can show between them.
    let foot = profile(
        &[
            &[[0.0, -0.275], [0.034, -0.275]],
            &[[0.034, -0.275], [0.045, -0.263]],
            &[[0.045, -0.263], [0.05, -0.2]],
            &[[0.05, -0.2], [0.0, -0.2]],
        ],
        1.0,
    );
    for k in 0..6 {
        let angle = TAU * k as f64 / 6.0;
        let out = [angle.cos(), 0.0, angle.sin()];
        let frame = Frame::straight(scale(out, 0.6), UP, out);
        sweep(&mut mesh, &foot, Section::Polygon { sides: 4, subdiv: 1 }, frame);
    }
    mesh
}

/// A stem: a round tube along a spline through `path`, flat-capped at both ends (the caps hide
/// inside the vase and inside the bud or leaf). The profile height is the spline parameter.
fn stem(path: &Spline<3>, radius: f64) -> Mesh {
    let rings = profile(
        &[
            &[[0.0, 0.0], [radius, 0.0]],
            &[[radius, 0.0], [radius, 0.5], [radius, 1.0]],
            &[[radius, 1.0], [0.0, 1.0]],
        ],
        0.02,
    );
    let mut mesh = Mesh::default();
    sweep(&mut mesh, &rings, Section::Round { segments: 12 }, |u| {
        let (origin, tangent) = path.at(u);
        Frame::new(origin, tangent, RIGHT)
    });
    mesh
}

/// The tip of a stem and the direction it points there.
fn stem_end(path: &Spline<3>) -> (V3, V3) {
    let (end, tangent) = path.at(1.0);
    (end, normalize(tangent))
}

/// The lotus bud on its stem, rising from the vase's mouth and leaning right, away from the
/// leaf: a plump, pointed surface of revolution.
fn lotus_bud() -> (Mesh, Mesh, Mesh) {
    let path = Spline {
        points: vec![[0.03, 1.2, 0.0], [0.02, 1.45, 0.0], [0.045, 1.6, 0.01], [0.09, 1.7, 0.03]],
    };
    let stalk = stem(&path, 0.012);
    let rings = profile(
        &[&[
            [0.0, 0.0],
            [0.03, 0.008],
            [0.065, 0.04],
            [0.083, 0.095],
            [0.077, 0.15],
            [0.052, 0.2],
            [0.022, 0.236],
            [0.0, 0.255],
        ]],
        0.008,
    );
    let (end, axis) = stem_end(&path);
    // Start the bud a little back along the stem, so the stem's end is buried in it.
    let base = add(end, scale(axis, -0.012));
    let mut bud = Mesh::default();
    sweep(&mut bud, &rings, Section::Round { segments: 60 }, Frame::straight(base, axis, RIGHT));
    // The colour grades from the rouge tip to white at the base: a texture along the height.
    let frame = Frame::new(base, axis, RIGHT);
    bud.uvs = bud
        .positions
        .iter()
        .map(|&p| [0.5, (frame.polar(p).2 / BUD_HEIGHT).clamp(0.0, 1.0)])
        .collect();
    // Six petals, every other one in a material of its own (the same paint): the boundaries
    // between them are the petals' divisions, drawn in every line method.
    let (odd, even) = bud.split(|m, t| {
        let phi = frame.polar(m.centroid(t).0).1;
        (phi / (TAU / 6.0)) as usize % 2 == 1
    });
    (even, odd, stalk)
}

/// The bud's height along its axis (its profile's top).
const BUD_HEIGHT: f64 = 0.255;

/// The bud's paint from its base (`t` 0) to its tip (1), 8-bit sRGB: shell white through a
/// pale pink to rouge (胭脂) in the last third, as a painter grades a lotus bud.
fn bud_color(t: f64) -> [u8; 3] {
    let (white, rouge) = ([247.0, 238.0, 232.0], [214.0, 92.0, 122.0]);
    let s = ((t - 0.2) / 0.8).clamp(0.0, 1.0);
    let s = s * s * (3.0 - 2.0 * s);
    std::array::from_fn(|k| (white[k] + (rouge[k] - white[k]) * s).round() as u8)
}

/// The young lotus leaf on its stalk, rising from the mouth to the upper left and turned toward
/// the viewer: a thin cupped disc whose top is a shallow bowl (concave) and whose rim is a crease.
fn lotus_leaf() -> (Mesh, Mesh, Mesh) {
    let path = Spline {
        points: vec![
            [-0.03, 1.2, 0.0],
            [-0.02, 1.48, 0.0],
            [-0.07, 1.66, 0.05],
            [-0.13, 1.76, 0.14],
        ],
    };
    let stalk = stem(&path, 0.01);
    let rings = profile(
        &[
            &[[0.0, 0.0], [0.05, 0.006], [0.12, 0.035], [0.19, 0.09], [0.235, 0.145]],
            &[[0.235, 0.145], [0.229, 0.151]],
            &[[0.229, 0.151], [0.185, 0.1], [0.115, 0.048], [0.05, 0.017], [0.0, 0.011]],
        ],
        0.012,
    );
    let (end, axis) = stem_end(&path);
    let base = add(end, scale(axis, -0.01));
    let mut leaf = Mesh::default();
    sweep(&mut leaf, &rings, Section::Round { segments: 96 }, Frame::straight(base, axis, RIGHT));
    let frame = Frame::new(base, axis, RIGHT);
    // Twelve veins radiating from the centre over the cup's inside, one column of the sweep
    // each, in a material of their own: their boundaries are the veins' double lines. They
    // start clear of the centre, where they would meet in a blot, and stop short of the rim.
    let (veins, leaf) = leaf.split(|m, t| {
        let (centre, normal) = m.centroid(t);
        let (r, phi, _) = frame.polar(centre);
        let column = (phi / (TAU / 96.0)) as usize;
        dot(normal, frame.axis) > 0.0 && column % 8 == 0 && (0.2..0.9).contains(&(r / LEAF_RIM))
    });
    // A slightly wavy rim: nine slow waves, in and out and up and down, growing towards it.
    let wave = |m: &mut Mesh| {
        for p in &mut m.positions {
            let (r, phi, _) = frame.polar(*p);
            let t = (r / LEAF_RIM).powi(3);
            let radial = scale(add(*p, scale(frame.origin, -1.0)), 0.02 * t * (9.0 * phi).sin());
            let along = scale(frame.axis, 0.006 * t * (9.0 * phi).cos());
            let radial = add(radial, scale(frame.axis, -dot(radial, frame.axis)));
            *p = add(add(*p, radial), along);
        }
    };
    let (mut leaf, mut veins) = (leaf, veins);
    wave(&mut leaf);
    wave(&mut veins);
    (leaf, veins, stalk)
}

/// The leaf's radius at its rim.
const LEAF_RIM: f64 = 0.235;

/// A material: its name, a note for the MTL, and its colour as 8-bit sRGB (how a painter's
/// swatch is written down); the MTL gets it as linear RGB, which is what the renderer reads.
struct Material {
    name: &'static str,
    note: &'static str,
    srgb: [u8; 3],
    /// A diffuse texture (`map_Kd`) the colour multiplies, if any.
    texture: Option<&'static str>,
}

/// The bud's gradient (`bud_color`), one texel wide.
const BUD_TEXTURE: &str = "default_scene_bud.png";

const MATERIALS: [Material; 6] = [
    Material {
        name: "celadon",
        note: "the vase: a pale blue-green celadon glaze (like the mineral green 石绿 thinned)",
        srgb: [150, 192, 172],
        texture: None,
    },
    Material {
        name: "rosewood",
        note: "the stand: a light, soft ochre (赭石) wood, which carries the vase without \
               outweighing it",
        srgb: [158, 112, 82],
        texture: None,
    },
    Material {
        name: "lotus_pink",
        note: "three of the lotus bud's six petals: white at the base graded to a rouge tip \
               (胭脂), the texture's colour",
        srgb: [255, 255, 255],
        texture: Some(BUD_TEXTURE),
    },
    Material {
        name: "lotus_petal",
        note: "the bud's other three petals, painted alike: the boundaries are the petals' \
               divisions",
        srgb: [255, 255, 255],
        texture: Some(BUD_TEXTURE),
    },
    Material {
        name: "lotus_green",
        note: "the lotus leaf and both stalks: a grass green with some indigo in it (草绿)",
        srgb: [104, 146, 92],
        texture: None,
    },
    Material {
        name: "lotus_vein",
        note: "the leaf's veins: the leaf's green, lighter and yellower",
        srgb: [136, 170, 104],
        texture: None,
    },
];

fn srgb_to_linear(c: u8) -> f64 {
    let c = f64::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// One named part of the scene, drawn in one material.
struct Part {
    object: &'static str,
    group: &'static str,
    material: &'static str,
    mesh: Mesh,
}

fn scene() -> Vec<Part> {
    let (bud, petals, bud_stalk) = lotus_bud();
    let (leaf, veins, leaf_stalk) = lotus_leaf();
    let part = |object, group, material, mesh| Part { object, group, material, mesh };
    vec![
        part("stand", "stand", "rosewood", stand()),
        part("vase", "vase", "celadon", vase()),
        part("lotus", "lotus_bud", "lotus_pink", bud),
        part("lotus", "lotus_bud_petals", "lotus_petal", petals),
        part("lotus", "lotus_bud_stalk", "lotus_green", bud_stalk),
        part("lotus", "lotus_leaf", "lotus_green", leaf),
        part("lotus", "lotus_leaf_veins", "lotus_vein", veins),
        part("lotus", "lotus_leaf_stalk", "lotus_green", leaf_stalk),
    ]
}

/// Scales the scene uniformly to `height` units tall and moves it so its bounding box is
/// centred on the origin. The parts are designed in the stand's own units; the renderer's
/// camera and tests expect a scene about 2 units tall around the origin.
fn fit(parts: &mut [Part], height: f64) {
    let mut low = [f64::INFINITY; 3];
    let mut high = [f64::NEG_INFINITY; 3];
    for p in parts.iter().flat_map(|part| &part.mesh.positions) {
        for d in 0..3 {
            low[d] = low[d].min(p[d]);
            high[d] = high[d].max(p[d]);
        }
    }
    let s = height / (high[1] - low[1]);
    let centre: V3 = std::array::from_fn(|d| (low[d] + high[d]) / 2.0);
    for p in parts.iter_mut().flat_map(|part| &mut part.mesh.positions) {
        *p = std::array::from_fn(|d| (p[d] - centre[d]) * s);
    }
}

fn write_obj(out: &mut impl Write, parts: &[Part], mtl_name: &str) -> io::Result<()> {
    let total: usize = parts.iter().map(|part| part.mesh.triangles.len()).sum();
    writeln!(
        out,
        "# gongbi default scene: a celadon vase with a lotus bud and leaf on a rosewood"
    )?;
    writeln!(out, "# stand. Generated by examples/make_default_scene.rs; edit that, not this.")?;
    writeln!(
        out,
        "# Y up, 2 units tall, centred on the origin; counter-clockwise seen from outside."
    )?;
    writeln!(out, "# Positions are shared across creases; normals are split there (v//vn).")?;
    writeln!(out, "# {total} triangles")?;
    writeln!(out, "mtllib {mtl_name}")?;
    let (mut position_base, mut normal_base, mut uv_base) = (1, 1, 1);
    let mut object = "";
    for part in parts {
        let mesh = &part.mesh;
        if part.object != object {
            object = part.object;
            writeln!(out, "o {object}")?;
        }
        writeln!(out, "g {}", part.group)?;
        writeln!(out, "# {} triangles", mesh.triangles.len())?;
        writeln!(out, "usemtl {}", part.material)?;
        for [x, y, z] in &mesh.positions {
            writeln!(out, "v {x:.6} {y:.6} {z:.6}")?;
        }
        for [x, y, z] in &mesh.normals {
            writeln!(out, "vn {x:.6} {y:.6} {z:.6}")?;
        }
        for [u, v] in &mesh.uvs {
            writeln!(out, "vt {u:.6} {v:.6}")?;
        }
        for triangle in &mesh.triangles {
            write!(out, "f")?;
            for (v, n) in triangle {
                match mesh.uvs.is_empty() {
                    true => write!(out, " {}//{}", v + position_base, n + normal_base)?,
                    false => {
                        let (v, vt) = (v + position_base, v + uv_base);
                        write!(out, " {v}/{vt}/{}", n + normal_base)?
                    }
                }
            }
            writeln!(out)?;
        }
        uv_base += mesh.uvs.len();
        position_base += mesh.positions.len();
        normal_base += mesh.normals.len();
    }
    Ok(())
}

fn write_mtl(out: &mut impl Write) -> io::Result<()> {
    writeln!(
        out,
        "# gongbi default scene materials. Generated by examples/make_default_scene.rs."
    )?;
    writeln!(out, "# Kd is linear RGB (the sRGB swatch is in the comment above each; a map_Kd")?;
    writeln!(out, "# texture multiplies it). No Ka is written, so every ambient factor k_a is")?;
    writeln!(out, "# 1: the colours are the pigments as painted, the washes the style's.")?;
    writeln!(out, "# illum 1: diffuse only, no highlights (gongbi has none).")?;
    for m in &MATERIALS {
        let [r, g, b] = m.srgb.map(srgb_to_linear);
        let [sr, sg, sb] = m.srgb;
        writeln!(out)?;
        writeln!(out, "# {}; sRGB #{sr:02x}{sg:02x}{sb:02x}", m.note)?;
        writeln!(out, "newmtl {}", m.name)?;
        writeln!(out, "Kd {r:.4} {g:.4} {b:.4}")?;
        if let Some(texture) = m.texture {
            writeln!(out, "map_Kd {texture}")?;
        }
        writeln!(out, "illum 1")?;
    }
    Ok(())
}

fn main() -> io::Result<()> {
    let mut parts = scene();
    fit(&mut parts, 2.0);
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    fs::create_dir_all(&assets)?;
    let mut obj = BufWriter::new(File::create(assets.join("default_scene.obj"))?);
    write_obj(&mut obj, &parts, "default_scene.mtl")?;
    obj.flush()?;
    let mut mtl = BufWriter::new(File::create(assets.join("default_scene.mtl"))?);
    write_mtl(&mut mtl)?;
    mtl.flush()?;
    // The bud's gradient, tip at the top row (OBJ's v = 1), 64 texels tall.
    let texels: Vec<u8> = (0..64).flat_map(|row| bud_color(1.0 - row as f64 / 63.0)).collect();
    image::RgbImage::from_raw(1, 64, texels)
        .expect("64 texels")
        .save(assets.join(BUD_TEXTURE))
        .map_err(io::Error::other)?;
    for part in &parts {
        println!("{:<18} {:>6} triangles", part.group, part.mesh.triangles.len());
    }
    let total: usize = parts.iter().map(|part| part.mesh.triangles.len()).sum();
    println!("{:<18} {total:>6} triangles, written to {}", "total", assets.display());
    Ok(())
}
