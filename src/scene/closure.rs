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
//! - every connected part of the capped surface must enclose a positive volume (its fronts face
//!   outwards: counter-clockwise seen from outside).
//!
//! A view then hides the back faces ([`Closure::hides_backs`]) when the mesh lies wholly beyond
//! the near plane (every ray starts outside the capped volume) and no cap faces the eye: a ray
//! from outside enters the capped surface at its first crossing, through a front face, and,
//! since no cap is front-facing, that crossing is the mesh's own. A mesh seen into one of its
//! holes keeps its back faces, as does one the near plane cuts.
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
/// direction or by more than two triangles, a rim vertex shared by two holes, or a part whose
/// capped volume is not positive. Positions are welded where they are equal; a triangle with
/// two corners at one position is left out (it covers no pixel).
pub fn closure(positions: &[Vec3], indices: &[u32]) -> Option<Closure> {
    let mut points: Vec<DVec3> = Vec::new();
    let welded =
        weld_into(&mut FxMap::default(), &mut points, positions.iter().map(|p| p.to_array()));
    let triangles: Vec<[u32; 3]> = indices
        .chunks_exact(3)
        .filter_map(|t| {
            let corner = |k: usize| welded.get(t[k] as usize).copied();
            let t = [corner(0)?, corner(1)?, corner(2)?];
            (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]).then_some(t)
        })
        .collect();
    if triangles.is_empty() {
        return None;
    }

    // Every directed edge once: sorted, a repeat is an edge used twice in one direction (an
    // inconsistent orientation, or more than two triangles on it).
    let key = |a: u32, b: u32| (u64::from(a) << 32) | u64::from(b);
    let mut edges: Vec<u64> =
        triangles.iter().flat_map(|t| (0..3).map(move |k| key(t[k], t[(k + 1) % 3]))).collect();
    edges.sort_unstable();
    if edges.windows(2).any(|w| w[0] == w[1]) {
        return None;
    }
    // A rim edge a → b has no b → a; its cap runs b → a. One rim edge out of each rim vertex,
    // or the holes' rims are not simple loops.
    let mut rim_next: FxMap<u32, u32> = FxMap::default();
    for &edge in &edges {
        let (a, b) = ((edge >> 32) as u32, edge as u32);
        if edges.binary_search(&key(b, a)).is_err() && rim_next.insert(b, a).is_some() {
            return None;
        }
    }

    // The rims' loops, each capped by a fan around its centroid.
    let mut caps = Vec::new();
    let mut loops: Vec<Vec<u32>> = Vec::new();
    let mut visited: FxMap<u32, ()> = FxMap::default();
    let mut starts: Vec<u32> = rim_next.keys().copied().collect();
    starts.sort_unstable();
    for start in starts {
        if visited.contains_key(&start) {
            continue;
        }
        let mut rim = vec![start];
        visited.insert(start, ());
        let mut at = rim_next[&start];
        while at != start {
            if visited.insert(at, ()).is_some() {
                return None;
            }
            rim.push(at);
            at = *rim_next.get(&at)?;
        }
        let centroid = rim.iter().map(|&v| points[v as usize]).sum::<DVec3>() / rim.len() as f64;
        for (k, &v) in rim.iter().enumerate() {
            let next = rim[(k + 1) % rim.len()];
            caps.push([points[v as usize], points[next as usize], centroid]);
        }
        loops.push(rim);
    }

    // Each connected part's capped volume, about the triangles' centre (the sum of the signed
    // tetrahedra to any origin is the volume of a closed surface; a near one keeps it exact).
    let mut parts = Parts::new(points.len());
    for t in &triangles {
        parts.join(t[0], t[1]);
        parts.join(t[1], t[2]);
    }
    let corners = triangles.iter().flatten().map(|&v| points[v as usize]);
    let centre = corners.sum::<DVec3>() / (3 * triangles.len()) as f64;
    let mut volumes: FxMap<u32, f64> = FxMap::default();
    let tetrahedron =
        |[a, b, c]: [DVec3; 3]| (a - centre).dot((b - centre).cross(c - centre)) / 6.0;
    for t in &triangles {
        let corners = t.map(|v| points[v as usize]);
        *volumes.entry(parts.root(t[0])).or_default() += tetrahedron(corners);
    }
    let mut cap = caps.iter();
    for rim in &loops {
        let part = parts.root(rim[0]);
        for _ in 0..rim.len() {
            *volumes.entry(part).or_default() += cap.next().map_or(0.0, |&c| tetrahedron(c));
        }
    }
    if !volumes.values().all(|&v| v > 0.0) {
        return None;
    }
    let mesh = triangles.iter().map(|t| t.map(|v| points[v as usize]));
    caps_embedded(&caps, mesh).then_some(Closure { caps })
}

/// The most triangle pairs [`caps_embedded`] tests before it gives up (a mesh with many holes
/// spread over many triangles; about half a second): the closure is then refused, and the back
/// faces drawn.
const MAX_PAIR_TESTS: usize = 5_000_000;

/// Whether no cap crosses the mesh or another cap, so that the capped surface does not pass
/// through itself (where the mesh does not): each cap is shrunk a little towards its centre,
/// away from the rim it shares with the mesh and the spokes it shares with its neighbours,
/// and tested against every triangle near it.
fn caps_embedded(caps: &[[DVec3; 3]], mesh: impl Iterator<Item = [DVec3; 3]>) -> bool {
    if caps.is_empty() {
        return true;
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
    let mut tests = 0usize;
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
                tests += 1;
                let other = match is_cap {
                    Some(own) => shrunk[own],
                    None => *t,
                };
                found = triangles_cross(&other, &shrunk[k]);
            }
        });
        (tests <= MAX_PAIR_TESTS).then_some(found)
    };
    for (mark, t) in mesh.enumerate() {
        if crosses(&t, mark as u32, None) != Some(false) {
            return false;
        }
    }
    let offset = u32::MAX / 2;
    for (k, cap) in caps.iter().enumerate() {
        if crosses(cap, offset + k as u32, Some(k)) != Some(false) {
            return false;
        }
    }
    true
}

/// Whether triangles `a` and `b` cross: an edge of one passes through the other.
fn triangles_cross(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    (0..3).any(|k| segment_crosses(a[k], a[(k + 1) % 3], b))
        || (0..3).any(|k| segment_crosses(b[k], b[(k + 1) % 3], a))
}

/// Whether the segment `p`–`q` passes through triangle `t` (Möller–Trumbore; a segment in the
/// triangle's plane does not).
fn segment_crosses(p: DVec3, q: DVec3, t: &[DVec3; 3]) -> bool {
    let (d, e1, e2) = (q - p, t[1] - t[0], t[2] - t[0]);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() <= 1e-300 {
        return false;
    }
    let s = p - t[0];
    let u = s.dot(h) / det;
    let r = s.cross(e1);
    let v = d.dot(r) / det;
    let along = e2.dot(r) / det;
    (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && (0.0..=1.0).contains(&along)
}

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
        // The lidless box, with a plate across its mouth's plane poking out of one side (a
        // closed thin box of its own, in the same mesh): the lid's cap would cross it.
        let (mut p, mut i) = cube();
        i.truncate(30);
        let plate = [
            Vec3::new(0.5, -0.5, 0.9),
            Vec3::new(0.6, -0.5, 0.9),
            Vec3::new(0.5, 0.5, 1.1),
            Vec3::new(0.6, 0.5, 1.1),
        ];
        let mut plate_mesh = (p.clone(), i.clone());
        let base = p.len() as u32;
        p.extend(plate);
        // A closed tetrahedron-like sliver through the lid's plane: four triangles, outwards.
        let tetra = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        for t in tetra {
            i.extend(t.map(|k| base + k));
        }
        assert!(closure(&plate_mesh.0, &plate_mesh.1).is_some(), "without the sliver");
        plate_mesh = (p, i);
        assert_eq!(closure(&plate_mesh.0, &plate_mesh.1), None, "the cap crosses the sliver");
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
