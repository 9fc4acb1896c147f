//! Object-space contours (SPEC §5, `lines.method = "object"`): the scene's mesh edges with their
//! adjacency, for the contour pass ([`crate::passes::contours`]) to test against the eye on the
//! GPU every frame and draw as anti-aliased quads of uniform width.
//!
//! The edges are those of [`crate::ground_truth`]: positions welded across all meshes (so a seam
//! between two materials' meshes is an ordinary edge, not an open boundary), triangles without a
//! plane dropped. Each edge becomes one or more [`ContourRecord`]s:
//!
//! - one face: an open boundary, always a silhouette;
//! - two faces: one record with both far corners; the shader finds which of the two wedges of
//!   space around the edge the eye is in and classifies the edge from that wedge;
//! - three or more (non-manifold): one record per wedge between faces adjacent in angle around the
//!   edge (counter-clockwise about `b − a`); only the record of the eye's wedge can draw.
//!
//! Classified from the eye's wedge, as the ground truth does (`ground_truth::classify`): a
//! silhouette where exactly one of the wedge's faces is seen from the front, a crease where both
//! are and the angle between them (Blender's convention) is below the concave or convex threshold,
//! and otherwise a material boundary where the two faces' materials differ.

use std::f64::consts::TAU;

use glam::DVec3;

use crate::ground_truth::Welded;

/// What a record's edge is; `ContourRecord::a[3]`, the `CONTOUR_*` constants of `glsl/shared.h`.
const TWO_FACES: f32 = crate::shaders::shared::CONTOUR_TWO_FACES as f32;
const WEDGE: f32 = crate::shaders::shared::CONTOUR_WEDGE as f32;
const BOUNDARY: f32 = crate::shaders::shared::CONTOUR_BOUNDARY as f32;

/// One edge (or one wedge of a non-manifold edge) as the contour pass reads it: an instance of
/// its quad, 64 bytes, world coordinates.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContourRecord {
    /// xyz: one end; w: the kind (`CONTOUR_TWO_FACES`, `CONTOUR_WEDGE`, `CONTOUR_BOUNDARY`).
    pub a: [f32; 4],
    /// xyz: the other end; w: 1 when the two faces' materials differ (a material boundary).
    pub b: [f32; 4],
    /// xyz: the far corner of the first face (the wedge's start, counter-clockwise about b − a).
    pub c0: [f32; 4],
    /// xyz: the far corner of the second face (the wedge's end); `c0` at an open boundary.
    pub c1: [f32; 4],
}

/// The records of meshes given as (positions, triangle indices, material), welded together.
pub fn records<'a, P>(meshes: impl Iterator<Item = (P, &'a [u32], usize)>) -> Vec<ContourRecord>
where
    P: Iterator<Item = [f32; 3]>,
{
    let welded = Welded::of(meshes);
    let mut out = Vec::new();
    let mut sorted = Vec::new();
    welded.edges(|a, b, far, materials| {
        let record = |kind: f32, c0: DVec3, c1: DVec3, boundary: bool| {
            let v = |p: DVec3, w: f32| [p.x as f32, p.y as f32, p.z as f32, w];
            let material = if boundary { 1.0 } else { 0.0 };
            ContourRecord { a: v(a, kind), b: v(b, material), c0: v(c0, 0.0), c1: v(c1, 0.0) }
        };
        match far {
            [] => {}
            [c] => out.push(record(BOUNDARY, *c, *c, false)),
            [c0, c1] => out.push(record(TWO_FACES, *c0, *c1, materials[0] != materials[1])),
            _ => {
                let d = (b - a).normalize_or_zero();
                if d == DVec3::ZERO {
                    return;
                }
                // Angles about d in the plane perpendicular to it (as ground_truth::classify).
                let x = d.any_orthonormal_vector();
                let y = d.cross(x);
                sorted.clear();
                sorted.extend(far.iter().zip(materials).map(|(&p, &m)| {
                    let r = p - a;
                    (r.dot(y).atan2(r.dot(x)).rem_euclid(TAU), p, m)
                }));
                sorted.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
                for k in 0..sorted.len() {
                    let (this, next) = (sorted[k], sorted[(k + 1) % sorted.len()]);
                    out.push(record(WEDGE, this.1, next.1, this.2 != next.2));
                }
            }
        }
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(positions: &[[f32; 3]], indices: &[u32]) -> Vec<ContourRecord> {
        records(std::iter::once((positions.iter().copied(), indices, 0)))
    }

    #[test]
    fn a_quad_has_four_boundary_edges_and_one_inner_edge() {
        let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let r = of(&positions, &[0, 1, 2, 0, 2, 3]);
        assert_eq!(r.len(), 5);
        assert_eq!(r.iter().filter(|r| r.a[3] == BOUNDARY).count(), 4);
        assert_eq!(r.iter().filter(|r| r.a[3] == TWO_FACES).count(), 1);
    }

    #[test]
    fn a_fin_gives_one_record_per_wedge_in_angle_order() {
        // Three faces on the edge (0,0,0)–(1,0,0): two making a plane, one standing up.
        let positions =
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, -1.0, 0.0], [0.5, 0.0, 1.0]];
        let r = of(&positions, &[0, 1, 2, 1, 0, 3, 0, 1, 4]);
        let wedges: Vec<_> = r.iter().filter(|r| r.a[3] == WEDGE).collect();
        assert_eq!(wedges.len(), 3);
        // Each wedge ends where the next starts, and all three corners are used.
        for k in 0..3 {
            assert_eq!(wedges[k].c1, wedges[(k + 1) % 3].c0);
        }
    }

    #[test]
    fn meshes_weld_into_one_surface() {
        // Two triangles of a quad in two meshes: the shared edge is an inner edge.
        let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let first: &[u32] = &[0, 1, 2];
        let second: &[u32] = &[0, 2, 3];
        for (second_material, boundary) in [(0, 0.0), (1, 1.0)] {
            let meshes = [
                (positions.iter().copied(), first, 0),
                (positions.iter().copied(), second, second_material),
            ];
            let r = records(meshes.into_iter());
            let inner: Vec<_> = r.iter().filter(|r| r.a[3] == TWO_FACES).collect();
            assert_eq!(inner.len(), 1);
            assert_eq!(inner[0].b[3], boundary, "materials 0 and {second_material}");
            assert_eq!(r.iter().filter(|r| r.a[3] == BOUNDARY).count(), 4);
        }
    }
}
