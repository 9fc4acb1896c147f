//! Interior lines (SPEC §5, "Interior lines"): the scene's data for the interior-line pass
//! ([`crate::passes::interior`]), built on the host when the scene, its meshes or the style's
//! interior lines change, never per frame.
//!
//! Each drawn mesh's curvature is estimated once on its own vertices with the shading field's
//! smoothed normals ([`crate::scene::curvature`]: the lines follow the form at the model's
//! scale, not a scan's bumps, while their positions stay on the real surface), then placed at
//! every instance: positions by the instance's matrix, normals by its normal matrix, the
//! principal direction by its linear part, made perpendicular to the normal again. The
//! curvatures are scale-free (times the mesh's own bounding-box diagonal), so a uniform scale
//! leaves them as they are; a mirror turns the second principal direction (`n × e1`) over, so
//! the derivative's odd components in it change sign. A non-uniform scale is taken as the
//! scale-free curvature of the unscaled mesh (an approximation, documented).
//!
//! The ridges and valleys, view-independent, are found here per mesh and placed with it; the
//! suggestive contours are found on the GPU every frame from the placed vertices.

use glam::{DMat4, DVec3, Mat4};

use crate::scene::curvature::{self, Crest, Segment, VertexCurvature};
use crate::vk::shaders::shared::{INTERIOR_RIDGE, INTERIOR_VALLEY};

/// One segment as the interior-line pass draws it (`InteriorSegment` of
/// `glsl/interior_records.glsl`), 48 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SegmentRecord {
    /// xyz: one end, world coordinates; w: the line's strength there.
    pub a: [f32; 4],
    /// xyz: the other end; w: the strength there.
    pub b: [f32; 4],
    /// x: the triangle the segment crosses (an index into [`InteriorSet::triangles`]); y: its
    /// kind (`INTERIOR_SUGGESTIVE`, `INTERIOR_RIDGE`, `INTERIOR_VALLEY`); z, w: the keys of
    /// the places its ends lie on (a mesh edge, or the triangle for rtsc's centroid), never 0,
    /// by which the stroke stage joins segments end to end ([`crate::passes::strokes`]).
    pub info: [u32; 4],
}

/// One mesh's interior-line data in its own coordinates: the curvature of its vertices and
/// all its ridges and valleys, whatever their strength (the frame's thresholds choose which
/// draw, so a style change needs no new data).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshInterior {
    /// Per vertex, the curvature on the smoothed normals.
    pub curvature: Vec<VertexCurvature>,
    /// The ridges and valleys, with the kind of each.
    pub crests: Vec<(curvature::Segment, u32)>,
}

impl MeshInterior {
    /// The curvature of a mesh's `positions` with `normals` (the shading field's, smoothed as
    /// the style shades), and its ridges and valleys, each segment with the strength of its
    /// whole line ([`chain_strengths`]).
    pub fn new(positions: &[[f32; 3]], normals: &[[f32; 3]], indices: &[u32]) -> MeshInterior {
        let curvature = curvature::curvatures(positions, normals, indices);
        let mut crests = Vec::new();
        for (crest, kind) in [(Crest::Ridge, INTERIOR_RIDGE), (Crest::Valley, INTERIOR_VALLEY)] {
            let mut found = curvature::crest_segments(positions, &curvature, indices, crest, 0.0);
            chain_strengths(positions, indices, &mut found);
            crests.extend(found.into_iter().map(|s| (s, kind)));
        }
        MeshInterior { curvature, crests }
    }
}

/// Gives each segment of a ridge or valley the strength of the line it belongs to: the segments
/// that meet on a triangle edge (the same welded edge, whatever render vertices it has) are
/// one line, whose strength is its strongest segment's. A crest whose curvature wavers about
/// the threshold along its length is then drawn whole, or not at all, instead of as dashes
/// (hysteresis, as an edge detector links its edges), and its ink is even along it.
pub fn chain_strengths(positions: &[[f32; 3]], indices: &[u32], segments: &mut [Segment]) {
    // Welded positions: a uv seam's two vertices are one.
    let mut welded: crate::scene::geometry::FxMap<[u32; 3], u32> = Default::default();
    let ids: Vec<u32> = positions
        .iter()
        .map(|p| {
            let key = p.map(|c| (c + 0.0).to_bits());
            let next = welded.len() as u32;
            *welded.entry(key).or_insert(next)
        })
        .collect();
    // The edge of its triangle an end lies on (the nearest), as a welded pair.
    let edge_of = |triangle: u32, p: [f32; 3]| -> Option<(u32, u32)> {
        let t = indices.get(triangle as usize * 3..triangle as usize * 3 + 3)?;
        let corner = |k: usize| -> Option<glam::Vec3> {
            positions.get(t[k] as usize).map(|&c| glam::Vec3::from(c))
        };
        let p = glam::Vec3::from(p);
        let mut best = (f32::INFINITY, None);
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let (a, b) = (corner(i)?, corner(j)?);
            let ab = b - a;
            let s = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
            let d = (a + ab * s - p).length_squared();
            let (u, v) = (ids[t[i] as usize], ids[t[j] as usize]);
            if d < best.0 {
                best = (d, Some((u.min(v), u.max(v))));
            }
        }
        // An end inside the triangle (rtsc's centroid) lies on no edge.
        let size = (corner(1)? - corner(0)?).length_squared();
        if best.0 > 1e-6 * size {
            return None;
        }
        best.1
    };
    let mut parent: Vec<usize> = (0..segments.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut first_on: crate::scene::geometry::FxMap<(u32, u32), usize> = Default::default();
    for (k, s) in segments.iter().enumerate() {
        for end in [s.a, s.b] {
            if let Some(edge) = edge_of(s.triangle, end) {
                let other = *first_on.entry(edge).or_insert(k);
                let (a, b) = (root(&mut parent, k), root(&mut parent, other));
                parent[a] = b;
            }
        }
    }
    let mut strongest = vec![f32::MIN; segments.len()];
    for (k, s) in segments.iter().enumerate() {
        let r = root(&mut parent, k);
        strongest[r] = strongest[r].max(s.strength[0].max(s.strength[1]));
    }
    for (k, s) in segments.iter_mut().enumerate() {
        let r = root(&mut parent, k);
        s.strength = [strongest[r]; 2];
    }
}

/// The whole scene's interior-line data, placed in the world, as the pass uploads it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InteriorSet {
    /// Every placed vertex.
    pub vertices: Vec<VertexCurvature>,
    /// Every placed triangle: three indices into `vertices`, and 0.
    pub triangles: Vec<[u32; 4]>,
    /// The ridges and valleys, placed.
    pub crests: Vec<SegmentRecord>,
    /// The triangles a suggestive contour may cross (indices into `triangles`): those with a
    /// corner where the surface is not convex (`k_min < 0`). Where both principal curvatures
    /// are positive the radial curvature is too, whatever the view, so no other triangle's
    /// corners can differ in its sign: the frame tests these alone (a sphere none at all).
    pub candidates: Vec<u32>,
    /// The vertices of the candidates (indices into `vertices`, each once): those whose
    /// view-dependent values the frame computes.
    pub candidate_vertices: Vec<u32>,
}

impl InteriorSet {
    /// The set of meshes given as (their interior data, triangle indices, instances: none for
    /// a mesh drawn once where it is).
    pub fn of<'a>(meshes: impl Iterator<Item = (&'a MeshInterior, &'a [u32], &'a [Mat4])>) -> Self {
        let mut set = InteriorSet::default();
        for (mesh, indices, instances) in meshes {
            let identity = [Mat4::IDENTITY];
            let placements = if instances.is_empty() { &identity[..] } else { instances };
            for &t in placements {
                set.place(mesh, indices, t.as_dmat4());
            }
        }
        set.find_candidates();
        set.key_crest_ends();
        set
    }

    /// Gives each crest segment's ends the keys of the places they lie on
    /// ([`SegmentRecord::info`]): the segments of one crest meet on the same mesh edge, whose
    /// key is made of its ends' positions (so a uv seam's two vertices, which lie at one place,
    /// give one key); an end inside its triangle (rtsc's centroid, where three crest segments
    /// meet) takes the triangle's key.
    fn key_crest_ends(&mut self) {
        let point = |p: [f32; 4]| {
            let bits = [p[0], p[1], p[2]].map(|c| (c + 0.0).to_bits());
            mix(bits[0] ^ mix(bits[1] ^ mix(bits[2])))
        };
        for crest in &mut self.crests {
            let Some(t) = self.triangles.get(crest.info[0] as usize) else { continue };
            let Some(corners) = [t[0], t[1], t[2]]
                .iter()
                .map(|&i| self.vertices.get(i as usize).map(|v| v.position_kmax))
                .collect::<Option<Vec<_>>>()
            else {
                continue;
            };
            let xyz = |p: [f32; 4]| glam::Vec3::new(p[0], p[1], p[2]);
            let size = (xyz(corners[1]) - xyz(corners[0])).length_squared();
            let key_of = |end: [f32; 4]| {
                let p = xyz(end);
                let mut best = (f32::INFINITY, 0u32);
                for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                    let (a, b) = (xyz(corners[i]), xyz(corners[j]));
                    let ab = b - a;
                    let s = ((p - a).dot(ab) / ab.length_squared().max(f32::MIN_POSITIVE))
                        .clamp(0.0, 1.0);
                    let d = (a + ab * s - p).length_squared();
                    if d < best.0 {
                        let (ha, hb) = (point(corners[i]), point(corners[j]));
                        best =
                            (d, mix(ha.min(hb).wrapping_mul(0x9E37_79B9).wrapping_add(ha.max(hb))));
                    }
                }
                let key = if best.0 <= 1e-6 * size {
                    best.1
                } else {
                    let mut h = corners.iter().map(|&c| point(c)).collect::<Vec<_>>();
                    h.sort_unstable();
                    mix(h[0] ^ mix(h[1] ^ mix(h[2])))
                };
                key.max(1)
            };
            crest.info[2] = key_of(crest.a);
            crest.info[3] = key_of(crest.b);
        }
    }

    fn place(&mut self, mesh: &MeshInterior, indices: &[u32], world: DMat4) {
        let base = self.vertices.len() as u32;
        let first_triangle = self.triangles.len() as u32;
        let (normal_matrix, mirrored) = crate::scene::normal_matrix(world);
        let linear = glam::DMat3::from_mat4(world);
        let n = mesh.curvature.len() as u32;
        self.vertices.extend(mesh.curvature.iter().map(|v| {
            let xyz = |c: [f32; 4]| DVec3::new(c[0].into(), c[1].into(), c[2].into());
            let p = xyz(v.position_kmax);
            let normal = (normal_matrix * xyz(v.normal_kmin)).normalize_or_zero();
            let e1 = linear * xyz(v.dir_max);
            let e1 = (e1 - normal * e1.dot(normal)).normalize_or(normal.any_orthonormal_vector());
            let position = world.transform_point3(p).as_vec3();
            let mut dcurv = v.dcurv;
            if mirrored {
                dcurv[1] = -dcurv[1];
                dcurv[3] = -dcurv[3];
            }
            let normal = normal.as_vec3();
            let e1 = e1.as_vec3();
            VertexCurvature {
                position_kmax: [position.x, position.y, position.z, v.position_kmax[3]],
                normal_kmin: [normal.x, normal.y, normal.z, v.normal_kmin[3]],
                dir_max: [e1.x, e1.y, e1.z, 0.0],
                dcurv,
            }
        }));
        // Triangles as the curvature module reads them (out-of-range ones skipped there): the
        // same here, so the crests' triangle indices count the same triangles.
        let mut kept = Vec::with_capacity(indices.len() / 3);
        for (k, tri) in indices.chunks_exact(3).enumerate() {
            if tri.iter().all(|&i| i < n) {
                let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i + base);
                kept.push(k as u32);
                self.triangles.push(if mirrored { [a, c, b, 0] } else { [a, b, c, 0] });
            }
        }
        let triangle_of = |k: u32| match kept.binary_search(&k) {
            Ok(i) => first_triangle + i as u32,
            Err(_) => first_triangle,
        };
        self.crests.extend(mesh.crests.iter().map(|(s, kind)| {
            let end = |p: [f32; 3], strength: f32| {
                let q = world.transform_point3(glam::Vec3::from(p).as_dvec3()).as_vec3();
                [q.x, q.y, q.z, strength]
            };
            SegmentRecord {
                a: end(s.a, s.strength[0]),
                b: end(s.b, s.strength[1]),
                info: [triangle_of(s.triangle), *kind, 0, 0],
            }
        }));
    }

    /// Whether there is nothing to draw or test.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Fills [`InteriorSet::candidates`] and [`InteriorSet::candidate_vertices`].
    fn find_candidates(&mut self) {
        let mut used = vec![false; self.vertices.len()];
        self.candidates.clear();
        for (k, t) in self.triangles.iter().enumerate() {
            let corners = [t[0], t[1], t[2]].map(|i| i as usize);
            // (A NaN curvature counts as not convex: the frame tests the triangle.)
            let convex = |i: usize| self.vertices[i].normal_kmin[3] >= 0.0;
            if !corners.iter().all(|&i| convex(i)) {
                self.candidates.push(k as u32);
                for i in corners {
                    used[i] = true;
                }
            }
        }
        self.candidate_vertices =
            (0..self.vertices.len() as u32).filter(|&i| used[i as usize]).collect();
    }
}

/// A 32-bit mix (Wellons' lowbias32, as `glsl/strokes.glsl`'s `stroke_hash`).
fn mix(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_meeting_on_an_edge_take_their_line_s_strength() {
        // A quad (two triangles sharing the edge 0–2, its vertices split in two as at a uv
        // seam) and a triangle apart; a segment on each quad triangle meets on the shared edge.
        let positions = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0], // 0 again
            [1.0, 1.0, 0.0], // 2 again
            [5.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [5.0, 1.0, 0.0],
        ];
        let indices = [0, 1, 2, 4, 5, 3, 6, 7, 8];
        let mid = |a: [f32; 3], b: [f32; 3]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0];
        let p = positions;
        let segment = |a, b, strength, triangle| Segment { a, b, strength, triangle };
        let mut segments = [
            segment(mid(p[0], p[1]), mid(p[2], p[0]), [1.0, 2.0], 0),
            segment(mid(p[0], p[2]), mid(p[2], p[3]), [5.0, 3.0], 1),
            segment(mid(p[6], p[7]), mid(p[7], p[8]), [7.0, 7.0], 2),
        ];
        chain_strengths(&positions, &indices, &mut segments);
        assert_eq!(segments.map(|s| s.strength), [[5.0; 2], [5.0; 2], [7.0; 2]]);
    }

    #[test]
    fn a_segment_record_is_48_bytes() {
        assert_eq!(std::mem::size_of::<SegmentRecord>(), 48);
    }

    #[test]
    fn instances_place_vertices_and_mirror_the_odd_derivatives() {
        let v = VertexCurvature {
            position_kmax: [1.0, 0.0, 0.0, 2.0],
            normal_kmin: [1.0, 0.0, 0.0, 1.0],
            dir_max: [0.0, 1.0, 0.0, 0.0],
            dcurv: [1.0, 2.0, 3.0, 4.0],
        };
        let mesh = MeshInterior { curvature: vec![v; 3], crests: Vec::new() };
        let indices = [0u32, 1, 2];
        let instances = [
            Mat4::from_translation(glam::Vec3::new(0.0, 0.0, 5.0))
                * Mat4::from_scale(glam::Vec3::splat(2.0)),
            Mat4::from_scale(glam::Vec3::new(-1.0, 1.0, 1.0)),
        ];
        let set = InteriorSet::of(std::iter::once((&mesh, &indices[..], &instances[..])));
        assert_eq!(set.vertices.len(), 6);
        assert_eq!(set.triangles, vec![[0, 1, 2, 0], [3, 5, 4, 0]]);
        let scaled = set.vertices[0];
        assert_eq!(scaled.position_kmax, [2.0, 0.0, 5.0, 2.0]);
        assert_eq!(scaled.dcurv, [1.0, 2.0, 3.0, 4.0]);
        let mirrored = set.vertices[3];
        assert_eq!(mirrored.normal_kmin, [-1.0, 0.0, 0.0, 1.0]);
        assert_eq!(mirrored.dcurv, [1.0, -2.0, 3.0, -4.0]);
    }
}
