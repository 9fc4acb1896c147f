//! Object-space contours (SPEC §5, `lines.method = "object"`): the scene's mesh edges with their
//! adjacency, for the contour pass ([`crate::passes::contours`]) to test against the eye on the
//! GPU every frame and draw as anti-aliased quads of uniform width.
//!
//! The edges are those of [`crate::check::ground_truth`]: positions welded across all meshes (so a seam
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

use crate::scene::geometry::Welded;
use crate::vk::shaders::shared::{
    CONTOUR_BOUNDARY, CONTOUR_MATERIAL_BIT, CONTOUR_TWO_FACES, CONTOUR_VERTEX_MASK, CONTOUR_WEDGE,
};

/// Where a record's kind starts in its first index.
const KIND_SHIFT: u32 = CONTOUR_VERTEX_MASK.count_ones();

/// One edge (or one wedge of a non-manifold edge) as the contour pass reads it: an instance of
/// its quad, four indices into [`EdgeSet::positions`], 16 bytes.
///
/// - `0[0]`: one end, with the kind (`CONTOUR_TWO_FACES`, `CONTOUR_WEDGE`, `CONTOUR_BOUNDARY`)
///   in the bits above `CONTOUR_VERTEX_MASK`;
/// - `0[1]`: the other end, with `CONTOUR_MATERIAL_BIT` when the two faces' materials differ;
/// - `0[2]`: the far corner of the first face (the wedge's start, counter-clockwise about
///   b − a);
/// - `0[3]`: the far corner of the second face (the wedge's end); `0[2]` at an open boundary.
#[repr(transparent)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ContourRecord(pub [u32; 4]);

impl ContourRecord {
    /// `CONTOUR_TWO_FACES`, `CONTOUR_WEDGE` or `CONTOUR_BOUNDARY`.
    pub fn kind(&self) -> u32 {
        self.0[0] >> KIND_SHIFT
    }

    /// Whether its two faces' materials differ.
    pub fn material_boundary(&self) -> bool {
        self.0[1] & CONTOUR_MATERIAL_BIT != 0
    }
}

/// A scene's edges for the contour pass: the welded positions and the records over them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeSet {
    /// xyz: a welded position, world coordinates; w: 1.
    pub positions: Vec<[f32; 4]>,
    /// The records.
    pub records: Vec<ContourRecord>,
    /// Per record, the materials of its two faces (the wedge's start and end, as `0[2]` and
    /// `0[3]`): the first's id | the second's << 16. A line takes the style of its material
    /// (`[materials."NAME"].lines`).
    pub materials: Vec<u32>,
}

/// The edges of meshes given as (positions, triangle indices, material), welded together; `None`
/// when the welded positions do not fit the records' indices (more than `CONTOUR_VERTEX_MASK +
/// 1`).
pub fn records<'a, P>(meshes: impl Iterator<Item = (P, &'a [u32], usize)>) -> Option<EdgeSet>
where
    P: Iterator<Item = [f32; 3]>,
{
    let welded = Welded::of(meshes);
    if welded.positions.len() > CONTOUR_VERTEX_MASK as usize + 1 {
        return None;
    }
    let positions =
        welded.positions.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32, 1.0]).collect();
    // About 1.5 edges a face on a closed mesh.
    let mut records = Vec::with_capacity(welded.faces.len() * 3 / 2);
    let mut record_materials = Vec::with_capacity(records.capacity());
    let mut sorted = Vec::new();
    welded.edges(|a, b, far, materials| {
        let mut record = |kind: u32, (c0, m0): (u32, usize), (c1, m1): (u32, usize)| {
            let material = if m0 != m1 { CONTOUR_MATERIAL_BIT } else { 0 };
            records.push(ContourRecord([a | kind << KIND_SHIFT, b | material, c0, c1]));
            // Material ids fit 16 bits (MAX_MATERIALS).
            record_materials.push(m0 as u32 & 0xFFFF | (m1 as u32 & 0xFFFF) << 16);
        };
        match far {
            [] => {}
            [c] => record(CONTOUR_BOUNDARY, (*c, materials[0]), (*c, materials[0])),
            [c0, c1] => record(CONTOUR_TWO_FACES, (*c0, materials[0]), (*c1, materials[1])),
            _ => {
                let at = |v: u32| welded.positions[v as usize];
                let d = (at(b) - at(a)).normalize_or_zero();
                if d == DVec3::ZERO {
                    return;
                }
                // Angles about d in the plane perpendicular to it (as ground_truth::classify).
                let x = d.any_orthonormal_vector();
                let y = d.cross(x);
                sorted.clear();
                sorted.extend(far.iter().zip(materials).map(|(&v, &m)| {
                    let r = at(v) - at(a);
                    (r.dot(y).atan2(r.dot(x)).rem_euclid(TAU), v, m)
                }));
                sorted.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
                for k in 0..sorted.len() {
                    let (this, next) = (sorted[k], sorted[(k + 1) % sorted.len()]);
                    record(CONTOUR_WEDGE, (this.1, this.2), (next.1, next.2));
                }
            }
        }
    });
    Some(EdgeSet { positions, records, materials: record_materials })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(positions: &[[f32; 3]], indices: &[u32]) -> Vec<ContourRecord> {
        records(std::iter::once((positions.iter().copied(), indices, 0))).unwrap().records
    }

    #[test]
    fn a_quad_has_four_boundary_edges_and_one_inner_edge() {
        let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let r = of(&positions, &[0, 1, 2, 0, 2, 3]);
        assert_eq!(r.len(), 5);
        assert_eq!(r.iter().filter(|r| r.kind() == CONTOUR_BOUNDARY).count(), 4);
        assert_eq!(r.iter().filter(|r| r.kind() == CONTOUR_TWO_FACES).count(), 1);
    }

    #[test]
    fn a_fin_gives_one_record_per_wedge_in_angle_order() {
        // Three faces on the edge (0,0,0)–(1,0,0): two making a plane, one standing up.
        let positions =
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, -1.0, 0.0], [0.5, 0.0, 1.0]];
        let r = of(&positions, &[0, 1, 2, 1, 0, 3, 0, 1, 4]);
        let wedges: Vec<_> = r.iter().filter(|r| r.kind() == CONTOUR_WEDGE).collect();
        assert_eq!(wedges.len(), 3);
        // Each wedge ends where the next starts, and all three corners are used.
        for k in 0..3 {
            assert_eq!(wedges[k].0[3], wedges[(k + 1) % 3].0[2]);
        }
    }

    #[test]
    fn meshes_weld_into_one_surface() {
        // Two triangles of a quad in two meshes: the shared edge is an inner edge.
        let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let first: &[u32] = &[0, 1, 2];
        let second: &[u32] = &[0, 2, 3];
        for (second_material, boundary) in [(0, false), (1, true)] {
            let meshes = [
                (positions.iter().copied(), first, 0),
                (positions.iter().copied(), second, second_material),
            ];
            let r = records(meshes.into_iter()).unwrap().records;
            let inner: Vec<_> = r.iter().filter(|r| r.kind() == CONTOUR_TWO_FACES).collect();
            assert_eq!(inner.len(), 1);
            assert_eq!(inner[0].material_boundary(), boundary, "materials 0 and {second_material}");
            assert_eq!(r.iter().filter(|r| r.kind() == CONTOUR_BOUNDARY).count(), 4);
        }
    }
}
