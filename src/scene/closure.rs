//! When a mesh's back faces cannot be seen: the closure of a mesh's surface, and the test of a
//! view against it.
//!
//! The G-buffer draws both sides of every triangle, because the back of an open surface shows
//! through its holes. But where a surface closes around a volume, every ray from outside meets
//! a front face before any back face, so the back faces are hidden; a CPU driver still sets up
//! and rasterises each of them, for about a third of the G-buffer pass on the Stanford bunny.
//! This module finds, once per mesh, what decides that exactly:
//!
//! - the mesh's triangles (its positions welded) must form an oriented manifold: every edge
//!   used once in each direction, or once in one direction (a hole's rim);
//! - each hole's rim is closed by a *cap*, a fan around the rim's centroid, oriented as the
//!   surface is, so the capped surface is closed;
//! - the capped surface must not pass through itself: where a cap crosses the mesh or another
//!   cap (a scanned surface folds over its own hole), or a rim passes twice through a vertex,
//!   the hole is *widened*: the triangles crossed (or those around the vertex, or around the
//!   crossing caps' rim) are left out of the surface ([`Closure::open`]) and the holes capped
//!   again. The triangles left out are drawn with both sides in every view;
//! - every connected part of the capped surface must enclose a positive volume (its fronts face
//!   outwards: counter-clockwise seen from outside).
//!
//! A view then hides the back faces ([`Closure::hides_backs`]) when the mesh lies wholly beyond
//! the near plane (every ray starts outside the capped volume) and no cap faces the eye: a ray
//! from outside enters the capped surface at its first crossing, through a front face, and,
//! since no cap is front-facing, that crossing is the mesh's own. Where a cap faces the eye
//! (a jagged rim's cap has triangles turned every way), the G-buffer pass tests the caps
//! instead ([`crate::passes::gbuffer`]): where no front-facing cap shows in front of the
//! mesh's fronts, no ray enters through a hole first. A mesh seen through the near plane keeps
//! its back faces.
//!
//! The argument holds for a surface that does not pass through itself; separate parts may
//! intersect one another. A mesh that passes through itself can lose a back face it showed
//! before where the crossing lets one be seen from outside.

use glam::{DMat4, DVec3, Vec3};

use crate::scene::geometry::{weld_into, FxMap};

/// The caps that close a mesh's holes, when its surface closes around a volume with its fronts
/// outwards ([`closure`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Closure {
    /// The caps' triangles, counter-clockwise seen from outside; none for a closed mesh.
    pub caps: Vec<[DVec3; 3]>,
    /// The triangles left out of the closed surface, by their place in the index list
    /// (triangle k: indices 3k to 3k + 2), ascending: where a scan's surface folds over its own
    /// hole, a cap across the rim would cross them, so the hole is widened past them. The
    /// argument says nothing about them: both their sides are drawn in every view.
    pub open: Vec<u32>,
}

/// Where a view's rays come from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye {
    /// Perspective: from this point.
    Point(DVec3),
    /// Parallel: along this direction (any length), from the near plane.
    Direction(DVec3),
}

impl Eye {
    /// The eye in the coordinates that `to_local` maps into (an affine world → mesh map).
    pub fn local(self, to_local: &DMat4) -> Eye {
        match self {
            Eye::Point(p) => Eye::Point(to_local.transform_point3(p)),
            Eye::Direction(d) => Eye::Direction(to_local.transform_vector3(d)),
        }
    }
}

impl Closure {
    /// Whether no cap faces `eye` (given in the mesh's coordinates), so that, with the mesh
    /// wholly beyond the near plane, none of its back faces can be seen. A cap seen edge-on
    /// lets no ray in.
    pub fn hides_backs(&self, eye: Eye) -> bool {
        self.caps.iter().all(|&[a, b, c]| {
            let normal = (b - a).cross(c - a);
            match eye {
                Eye::Point(p) => (p - a).dot(normal) <= 0.0,
                Eye::Direction(d) => d.dot(normal) >= 0.0,
            }
        })
    }
}

/// The closure of the triangles `indices` over `positions`, or `None` when they do not close
/// around a volume with their fronts outwards (see the module docs): an edge used twice in one
/// direction or by more than two triangles, a part whose capped volume is not positive, holes
/// whose caps still cross something after 12 widenings or with 1/64 of the triangles (at least
/// 16) left out, or more crossing tests than half a second's. Positions are welded where they
/// are equal; a triangle with two corners at one position is left out (it covers no pixel).
///
/// A cap that crosses the mesh, or a rim that passes twice through one vertex, widens its hole:
/// the triangles it crosses, or those around the vertex, are left out of the surface
/// ([`Closure::open`]) and the holes capped again.
pub fn closure(positions: &[Vec3], indices: &[u32]) -> Option<Closure> {
    let mut points: Vec<DVec3> = Vec::new();
    let welded =
        weld_into(&mut FxMap::default(), &mut points, positions.iter().map(|p| p.to_array()));
    // Each triangle with its place in `indices`.
    let triangles: Vec<(u32, [u32; 3])> = indices
        .chunks_exact(3)
        .enumerate()
        .filter_map(|(k, t)| {
            let corner = |k: usize| welded.get(t[k] as usize).copied();
            let t = [corner(0)?, corner(1)?, corner(2)?];
            (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]).then_some((k as u32, t))
        })
        .collect();
    if triangles.is_empty() {
        return None;
    }

    // Every directed edge once: sorted, a repeat is an edge used twice in one direction (an
    // inconsistent orientation, or more than two triangles on it). Leaving triangles out makes
    // no repeat, so this holds for every widening.
    let mut edges = directed_edges(triangles.iter().map(|(_, t)| t));
    if edges.windows(2).any(|w| w[0] == w[1]) {
        return None;
    }
    let max_open = ((triangles.len() as f64 * MAX_OPEN) as usize).max(MIN_OPEN);
    let mut open = vec![false; triangles.len()];
    let mut tests = 0;
    for _ in 0..MAX_ROUNDS {
        let kept: Vec<usize> = (0..triangles.len()).filter(|&k| !open[k]).collect();
        if kept.is_empty() {
            return None;
        }
        if kept.len() < triangles.len() {
            edges = directed_edges(kept.iter().map(|&k| &triangles[k].1));
        }
        let widen = match cap_holes(&points, &edges) {
            Holes::Capped(caps, loops) => {
                if !volumes_positive(&points, kept.iter().map(|&k| triangles[k].1), &caps, &loops) {
                    return None;
                }
                let mesh = kept.iter().map(|&k| triangles[k].1.map(|v| points[v as usize]));
                let (crossed, crossed_caps) = cap_crossings(&caps, mesh, &mut tests)?;
                if crossed.is_empty() && crossed_caps.is_empty() {
                    let open = (0..triangles.len()).filter(|&k| open[k]);
                    return Some(Closure { caps, open: open.map(|k| triangles[k].0).collect() });
                }
                // A cap that crosses another widens its hole around its rim edge's ends.
                let rims: Vec<[u32; 2]> = loops
                    .iter()
                    .flat_map(|rim| (0..rim.len()).map(|k| [rim[k], rim[(k + 1) % rim.len()]]))
                    .collect();
                let mut ends: Vec<u32> = crossed_caps.iter().flat_map(|&c| rims[c]).collect();
                ends.sort_unstable();
                let around = around(&triangles, &kept, &ends);
                crossed.into_iter().map(|c| kept[c]).chain(around).collect::<Vec<_>>()
            }
            Holes::Pinched(vertices) => around(&triangles, &kept, &vertices),
        };
        for k in widen {
            open[k] = true;
        }
        if open.iter().filter(|&&o| o).count() > max_open {
            return None;
        }
    }
    None
}

/// The triangles of `kept` with a corner in `vertices` (sorted).
fn around(triangles: &[(u32, [u32; 3])], kept: &[usize], vertices: &[u32]) -> Vec<usize> {
    let touches = |k: &&usize| triangles[**k].1.iter().any(|v| vertices.binary_search(v).is_ok());
    kept.iter().filter(touches).copied().collect()
}

/// The most times [`closure`] widens the holes before it gives up.
const MAX_ROUNDS: usize = 12;

/// The largest share of a mesh's triangles [`closure`] leaves out of the surface (each is drawn
/// with both sides), and how many it may leave out whatever the share.
const MAX_OPEN: f64 = 1.0 / 64.0;
const MIN_OPEN: usize = 16;

/// The directed edges of `triangles`, `a << 32 | b` for a → b, sorted.
fn directed_edges<'a>(triangles: impl Iterator<Item = &'a [u32; 3]>) -> Vec<u64> {
    let mut edges: Vec<u64> =
        triangles.flat_map(|t| (0..3).map(move |k| edge_key(t[k], t[(k + 1) % 3]))).collect();
    edges.sort_unstable();
    edges
}

fn edge_key(a: u32, b: u32) -> u64 {
    (u64::from(a) << 32) | u64::from(b)
}

/// The holes of a surface with the sorted directed edges `edges`: capped, or the vertices their
/// rims pass through twice.
enum Holes {
    /// The caps, and the rims' loops (each loop's caps follow the previous loop's).
    Capped(Vec<[DVec3; 3]>, Vec<Vec<u32>>),
    /// The rim vertices with two rim edges out of them, sorted.
    Pinched(Vec<u32>),
}

/// Each hole's rim closed by a fan around its centroid.
fn cap_holes(points: &[DVec3], edges: &[u64]) -> Holes {
    // A rim edge a → b has no b → a; its cap runs b → a. One rim edge out of each rim vertex,
    // or the rims are not simple loops (every vertex has as many edges in as out, so a rim
    // vertex without a second edge out has one in).
    let mut rim_next: FxMap<u32, u32> = FxMap::default();
    let mut pinched = Vec::new();
    for &edge in edges {
        let (a, b) = ((edge >> 32) as u32, edge as u32);
        if edges.binary_search(&edge_key(b, a)).is_err() && rim_next.insert(b, a).is_some() {
            pinched.push(b);
        }
    }
    if !pinched.is_empty() {
        pinched.sort_unstable();
        pinched.dedup();
        return Holes::Pinched(pinched);
    }
    let mut caps = Vec::new();
    let mut loops: Vec<Vec<u32>> = Vec::new();
    let mut visited: FxMap<u32, ()> = FxMap::default();
    let mut starts: Vec<u32> = rim_next.keys().copied().collect();
    starts.sort_unstable();
    for start in starts {
        if visited.insert(start, ()).is_some() {
            continue;
        }
        let mut rim = vec![start];
        let mut at = rim_next[&start];
        while at != start {
            visited.insert(at, ());
            rim.push(at);
            at = rim_next[&at];
        }
        let centroid = rim.iter().map(|&v| points[v as usize]).sum::<DVec3>() / rim.len() as f64;
        for (k, &v) in rim.iter().enumerate() {
            let next = rim[(k + 1) % rim.len()];
            caps.push([points[v as usize], points[next as usize], centroid]);
        }
        loops.push(rim);
    }
    Holes::Capped(caps, loops)
}

/// Whether every connected part of the capped surface encloses a positive volume, each about
/// the triangles' centre (the sum of the signed tetrahedra to any origin is the volume of a
/// closed surface; a near one keeps it exact): more than [`VOLUME_TOLERANCE`] of the sum of
/// the tetrahedra's sizes, so that a flat part (a sheet and its cap, turned over) encloses
/// nothing whatever the rounding.
fn volumes_positive(
    points: &[DVec3],
    triangles: impl Iterator<Item = [u32; 3]> + Clone,
    caps: &[[DVec3; 3]],
    loops: &[Vec<u32>],
) -> bool {
    let mut parts = Parts::new(points.len());
    let mut corners = 0usize;
    let mut centre = DVec3::ZERO;
    for t in triangles.clone() {
        parts.join(t[0], t[1]);
        parts.join(t[1], t[2]);
        centre += t.iter().map(|&v| points[v as usize]).sum::<DVec3>();
        corners += 3;
    }
    let centre = centre / corners.max(1) as f64;
    // Per part: the signed volume, and the sum of the tetrahedra's sizes.
    let mut volumes: FxMap<u32, (f64, f64)> = FxMap::default();
    let mut add = |part: u32, [a, b, c]: [DVec3; 3]| {
        let v = (a - centre).dot((b - centre).cross(c - centre)) / 6.0;
        let entry = volumes.entry(part).or_default();
        *entry = (entry.0 + v, entry.1 + v.abs());
    };
    for t in triangles {
        add(parts.root(t[0]), t.map(|v| points[v as usize]));
    }
    let mut cap = caps.iter();
    for rim in loops {
        let part = parts.root(rim[0]);
        for _ in 0..rim.len() {
            if let Some(&c) = cap.next() {
                add(part, c);
            }
        }
    }
    volumes.values().all(|&(v, size)| v > VOLUME_TOLERANCE * size)
}

/// How small a part's volume may be, against the sum of its tetrahedra's sizes, and still count
/// as none.
const VOLUME_TOLERANCE: f64 = 1e-9;

/// The most triangle pairs [`cap_crossings`] tests for one mesh, over all its widenings,
/// before it gives up (a mesh with many holes spread over many triangles; about half a
/// second): the closure is then refused, and the back faces drawn.
const MAX_PAIR_TESTS: usize = 5_000_000;

/// The mesh's triangles (by their place in `mesh`) that a cap crosses, and the caps (by their
/// place in `caps`) that cross a later cap; `None` when `tests` (the pair tests made so far)
/// passes [`MAX_PAIR_TESTS`]. With neither, the capped surface does not pass through itself
/// (where the mesh does not). Each cap
/// is shrunk a little towards its centre, away from the rim it shares with the mesh and the
/// spokes it shares with its neighbours, and tested against every triangle near it.
fn cap_crossings(
    caps: &[[DVec3; 3]],
    mesh: impl Iterator<Item = [DVec3; 3]>,
    tests: &mut usize,
) -> Option<(Vec<usize>, Vec<usize>)> {
    if caps.is_empty() {
        return Some((Vec::new(), Vec::new()));
    }
    let shrunk: Vec<[DVec3; 3]> = caps
        .iter()
        .map(|t| {
            let centre = (t[0] + t[1] + t[2]) / 3.0;
            t.map(|p| p + (centre - p) * 1e-3)
        })
        .collect();
    // A uniform grid over the caps' bounds, twice the cube root of their count cells an axis.
    let (mut low, mut high) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
    for p in caps.iter().flatten() {
        (low, high) = (low.min(*p), high.max(*p));
    }
    let size = (high - low).max(DVec3::splat(1e-30));
    let cells = ((caps.len() as f64).cbrt().ceil() as usize * 2).clamp(1, 64);
    let cell_range = |t: &[DVec3; 3]| {
        let (lo, hi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        let index = |p: DVec3| {
            let c = ((p - low) / size * cells as f64).floor();
            c.clamp(DVec3::ZERO, DVec3::splat(cells as f64 - 1.0)).as_uvec3()
        };
        let overlaps = hi.cmpge(low).all() && lo.cmple(high).all();
        overlaps.then(|| (index(lo), index(hi)))
    };
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); cells * cells * cells];
    let each_cell = |(lo, hi): (glam::UVec3, glam::UVec3), f: &mut dyn FnMut(usize)| {
        for z in lo.z..=hi.z {
            for y in lo.y..=hi.y {
                for x in lo.x..=hi.x {
                    f(((z as usize * cells) + y as usize) * cells + x as usize);
                }
            }
        }
    };
    for (k, cap) in caps.iter().enumerate() {
        if let Some(range) = cell_range(cap) {
            each_cell(range, &mut |c| grid[c].push(k as u32));
        }
    }
    let mut seen = vec![u32::MAX; caps.len()];
    let mut crosses = |t: &[DVec3; 3], mark: u32, is_cap: Option<usize>| -> Option<bool> {
        let Some(range) = cell_range(t) else { return Some(false) };
        let mut found = false;
        each_cell(range, &mut |c| {
            for &k in &grid[c] {
                let k = k as usize;
                if found || seen[k] == mark || is_cap.is_some_and(|own| own >= k) {
                    continue;
                }
                seen[k] = mark;
                *tests += 1;
                let other = match is_cap {
                    Some(own) => shrunk[own],
                    None => *t,
                };
                found = triangles_cross(&other, &shrunk[k]);
            }
        });
        (*tests <= MAX_PAIR_TESTS).then_some(found)
    };
    let (mut crossed, mut crossed_caps) = (Vec::new(), Vec::new());
    for (mark, t) in mesh.enumerate() {
        if crosses(&t, mark as u32, None)? {
            crossed.push(mark);
        }
    }
    let offset = u32::MAX / 2;
    for (k, cap) in caps.iter().enumerate() {
        if crosses(cap, offset + k as u32, Some(k))? {
            crossed_caps.push(k);
        }
    }
    Some((crossed, crossed_caps))
}

/// Whether triangles `a` and `b` cross: an edge of one passes through the other.
fn triangles_cross(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    (0..3).any(|k| segment_crosses(a[k], a[(k + 1) % 3], b))
        || (0..3).any(|k| segment_crosses(b[k], b[(k + 1) % 3], a))
}

/// Whether the segment `p`–`q` passes through triangle `t`: its ends lie on either side of the
/// triangle's plane, each farther from it than [`PLANE_TOLERANCE`] of the two's size (a segment
/// that only touches the plane, or lies in it, does not), and it meets the plane inside the
/// triangle. Without the tolerance, a rim edge tested against its own cap, shrunk, crosses it
/// by rounding.
fn segment_crosses(p: DVec3, q: DVec3, t: &[DVec3; 3]) -> bool {
    let (d, e1, e2) = (q - p, t[1] - t[0], t[2] - t[0]);
    let normal = e1.cross(e2);
    let length = normal.length();
    if length <= 1e-300 {
        return false;
    }
    let (to_p, to_q) = ((p - t[0]).dot(normal) / length, (q - t[0]).dot(normal) / length);
    let tolerance = PLANE_TOLERANCE * (d.length() + e1.length() + e2.length());
    if to_p * to_q >= 0.0 || to_p.abs() <= tolerance || to_q.abs() <= tolerance {
        return false;
    }
    // Where it meets the plane, in the triangle's barycentric coordinates.
    let at = p + d * (to_p / (to_p - to_q)) - t[0];
    let (v, w) = (at.cross(e2).dot(normal), e1.cross(at).dot(normal));
    let area = length * length;
    v >= 0.0 && w >= 0.0 && v + w <= area
}

/// How near a triangle's plane a point counts as on it, in units of the sizes involved: far
/// below a pixel at any view, far above a double's rounding.
const PLANE_TOLERANCE: f64 = 1e-9;

/// Connected parts of the welded vertices (union–find with path halving).
struct Parts(Vec<u32>);

impl Parts {
    fn new(count: usize) -> Self {
        Parts((0..count as u32).collect())
    }

    fn root(&mut self, mut v: u32) -> u32 {
        while self.0[v as usize] != v {
            let parent = self.0[v as usize];
            self.0[v as usize] = self.0[parent as usize];
            v = parent;
        }
        v
    }

    fn join(&mut self, a: u32, b: u32) {
        let (a, b) = (self.root(a), self.root(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube's corners and its twelve triangles, counter-clockwise seen from outside,
    /// the two of the top face (+z) last.
    fn cube() -> (Vec<Vec3>, Vec<u32>) {
        let corners = (0..8)
            .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
            .collect();
        let quads: [[u32; 4]; 6] = [
            [0, 2, 3, 1], // -z
            [0, 1, 5, 4], // -y
            [2, 6, 7, 3], // +y
            [0, 4, 6, 2], // -x
            [1, 3, 7, 5], // +x
            [4, 5, 7, 6], // +z
        ];
        let indices = quads.iter().flat_map(|q| [q[0], q[1], q[2], q[0], q[2], q[3]]).collect();
        (corners, indices)
    }

    #[test]
    fn a_closed_cube_has_no_caps_and_hides_its_backs_from_anywhere() {
        let (p, i) = cube();
        let closure = closure(&p, &i).expect("closed, fronts outwards");
        assert!(closure.caps.is_empty());
        assert!(closure.hides_backs(Eye::Point(DVec3::new(0.5, 0.5, 10.0))));
        assert!(closure.hides_backs(Eye::Direction(DVec3::new(0.3, -1.0, 0.2))));
    }

    #[test]
    fn a_box_without_its_lid_hides_its_backs_only_when_the_opening_faces_away() {
        let (p, mut i) = cube();
        i.truncate(30);
        let closure = closure(&p, &i).expect("open box: capped");
        assert_eq!(closure.caps.len(), 4, "one rim of four edges, fanned");
        // From above, the opening faces the eye: the inside shows.
        assert!(!closure.hides_backs(Eye::Point(DVec3::new(0.5, 0.5, 3.0))));
        assert!(!closure.hides_backs(Eye::Direction(DVec3::new(0.0, 0.0, -1.0))));
        // From below and from the side (in the lid's plane, edge-on), it does not.
        assert!(closure.hides_backs(Eye::Point(DVec3::new(0.5, 0.5, -3.0))));
        assert!(closure.hides_backs(Eye::Point(DVec3::new(5.0, 0.5, 1.0))));
        assert!(closure.hides_backs(Eye::Direction(DVec3::new(0.0, 0.2, 1.0))));
    }

    #[test]
    fn split_vertices_weld_and_a_flat_sheet_encloses_nothing() {
        // The cube with every triangle's corners duplicated (flat shading's split vertices).
        let (p, i) = cube();
        let split: Vec<Vec3> = i.iter().map(|&k| p[k as usize]).collect();
        let indices: Vec<u32> = (0..split.len() as u32).collect();
        assert_eq!(closure(&split, &indices).map(|c| c.caps.len()), Some(0));
        // The top square alone: capped, it has no volume, so its backs are always drawn.
        assert_eq!(closure(&p, &i[30..]), None);
    }

    #[test]
    fn inside_out_tangled_or_non_manifold_surfaces_have_no_closure() {
        let (p, i) = cube();
        let inside_out: Vec<u32> = i.chunks(3).flat_map(|t| [t[0], t[2], t[1]]).collect();
        assert_eq!(closure(&p, &inside_out), None, "fronts inwards");
        let mut flipped = i.clone();
        flipped.swap(1, 2);
        assert_eq!(closure(&p, &flipped), None, "one triangle turned over");
        // A fin: a third triangle on the edge 0-2.
        let mut fin = p.clone();
        fin.push(Vec3::new(-1.0, -1.0, 0.0));
        let mut with_fin = i.clone();
        with_fin.extend([0, 2, 8]);
        assert_eq!(closure(&fin, &with_fin), None, "an edge of three triangles");
        // A closed cube beside an inside-out one: the second part's volume is negative.
        let mut two = p.clone();
        two.extend(p.iter().map(|v| *v + Vec3::new(3.0, 0.0, 0.0)));
        let mut both = i.clone();
        both.extend(inside_out.iter().map(|k| k + 8));
        assert_eq!(closure(&two, &both), None, "one part inside out");
        assert_eq!(closure(&p, &[]), None, "no triangles");
    }

    #[test]
    fn a_cap_that_would_cross_the_mesh_refuses_the_closure() {
        // The lidless box, with a tetrahedron through its mouth's plane (a closed part of its
        // own, in the same mesh): the lid's cap crosses its sides. Widened past them, the
        // tetrahedron's base is capped by itself, turned over: a part with no volume.
        let (mut p, mut i) = cube();
        i.truncate(30);
        let base = p.len() as u32;
        p.extend([
            Vec3::new(0.5, 0.5, 0.8),
            Vec3::new(0.6, 0.5, 0.8),
            Vec3::new(0.55, 0.6, 0.8),
            Vec3::new(0.55, 0.55, 1.2),
        ]);
        let tetrahedron: Vec<u32> = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
            .iter()
            .flat_map(|t| t.map(|k| base + k))
            .collect();
        let alone: Vec<u32> = tetrahedron.iter().map(|k| k - base).collect();
        assert!(closure(&p[8..], &alone).is_some(), "the tetrahedron alone is closed, outwards");
        assert!(closure(&p, &i).is_some(), "the box alone is capped");
        i.extend(tetrahedron);
        assert_eq!(closure(&p, &i), None, "the cap crosses the tetrahedron");
    }

    #[test]
    fn holes_that_share_a_vertex_are_widened_into_one() {
        // The cube without a triangle of its top and one of its +x face, which meet only at
        // the corner (1, 1, 1): the rims pass twice through it. The triangles around it are
        // left out, and the one hole left is capped.
        let (p, i) = cube();
        let triangles: Vec<&[u32]> = i.chunks(3).collect();
        let kept: Vec<u32> = [0, 1, 2, 3, 4, 5, 6, 7, 9, 11]
            .iter()
            .flat_map(|&k| triangles[k].iter().copied())
            .collect();
        let closure = closure(&p, &kept).expect("widened and capped");
        assert_eq!(closure.open, [4, 5, 8, 9], "the triangles at the corner, by place");
        assert_eq!(closure.caps.len(), 6, "one rim of six edges");
        // The hole faces the corner (1, 1, 1): seen from there its inside shows.
        let corner = Eye::Point(DVec3::splat(3.0));
        assert!(!closure.hides_backs(corner));
        assert!(closure.hides_backs(Eye::Point(DVec3::splat(-2.0))));
    }

    #[test]
    fn a_segment_in_a_triangles_plane_does_not_cross_it_whatever_the_rounding() {
        let t = [DVec3::new(0.1, 0.2, 0.3), DVec3::new(1.3, 0.1, 0.7), DVec3::new(0.4, 1.1, 0.9)];
        // A segment through the triangle in its plane, its ends moved off the plane by
        // rounding-sized amounts on either side.
        let normal = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
        let (p, q) = (t[0] * 0.8 + t[1] * 0.2, t[2] * 0.7 + t[1] * 0.3);
        assert!(!segment_crosses(p + normal * 1e-15, q - normal * 1e-15, &t));
        // Through it, well off the plane: it does.
        let middle = (t[0] + t[1] + t[2]) / 3.0;
        assert!(segment_crosses(middle + normal * 0.1, middle - normal * 0.2, &t));
        assert!(!segment_crosses(middle + normal * 0.1, middle + normal * 0.2, &t));
    }

    #[test]
    fn triangles_cross_only_through_each_other() {
        let a = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let through =
            [DVec3::new(0.2, 0.2, -1.0), DVec3::new(0.2, 0.2, 1.0), DVec3::new(5.0, 5.0, 0.0)];
        assert!(triangles_cross(&a, &through));
        let beside =
            [DVec3::new(2.0, 2.0, -1.0), DVec3::new(2.0, 2.0, 1.0), DVec3::new(3.0, 3.0, 0.0)];
        assert!(!triangles_cross(&a, &beside));
        let above = a.map(|p| p + DVec3::Z);
        assert!(!triangles_cross(&a, &above));
    }

    #[test]
    fn the_eye_is_taken_into_an_instances_coordinates() {
        let to_local = DMat4::from_translation(DVec3::new(-10.0, 0.0, 0.0));
        assert_eq!(
            Eye::Point(DVec3::new(10.5, 0.5, 3.0)).local(&to_local),
            Eye::Point(DVec3::new(0.5, 0.5, 3.0))
        );
        let turned = DMat4::from_rotation_x(std::f64::consts::PI);
        let Eye::Direction(d) = Eye::Direction(DVec3::Z).local(&turned) else { unreachable!() };
        assert!((d - DVec3::NEG_Z).length() < 1e-12);
    }
}
