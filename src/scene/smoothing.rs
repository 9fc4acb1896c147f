//! Broad washes on real meshes (SPEC §5): the shading field — shading normals and mean
//! curvature — smoothed over the surface at a scale relative to the model, so that a scan's small
//! bumps do not cut the bands into confetti. The geometry, the facet normals and so the lines are
//! not touched; only what the shading pass steps is.
//!
//! **Method: implicit heat diffusion over the mesh.** The field `u` (a render vertex's unit
//! shading normal and its scale-free mean curvature `H · d`, four channels) diffuses for a time
//! `t` on the surface: `∂u/∂t = Δu`, with the Laplace–Beltrami operator `Δ = M⁻¹L` of the
//! cotangent scheme (`L` the stiffness matrix with weights `½(cot α + cot β)` per edge, clamped
//! at 0 so that slivers cannot make it indefinite; `M` the lumped mass, a third of the area of
//! the triangles around each vertex). The time is `t = s² / 2` for a smoothing length `s`: heat
//! diffusion for that time is a Gaussian blur whose standard deviation along the surface is `s`.
//! It is taken in [`SUBSTEPS`] backward-Euler steps, `(M + t/K · L) u_{k+1} = M u_k`, each solved
//! by conjugate gradients with a Jacobi preconditioner: unconditionally stable whatever the
//! triangle sizes, and at most a few dozen matrix products a step for the smoothing lengths a
//! style allows (the condition number grows with `s / h`, `h` the edge length).
//!
//! - **The scale.** `s` is [`crate::style::Shading::smoothing`] times the diagonal of the mesh's
//!   bounding box (each mesh its own, as for the curvature's scale), so a model is smoothed alike
//!   at any size and tessellation.
//! - **What diffuses into what.** Render vertices that share a position *and* a normal are one
//!   node (a uv or colour seam does not stop the diffusion); vertices of one position with
//!   different normals — the two sides of a hard edge, a cube's corner — are separate nodes that
//!   share no triangle, so hard edges stay hard and each face group is smoothed on its own.
//! - **After.** Normals are renormalised (a normal that diffuses to zero keeps its own); the
//!   curvature is the diffused value, which to first order is the curvature of the smoothed
//!   surface: a curvature at the model's scale, not at the scan's.

use glam::{DVec3, Vec3};

use crate::scene::{Bounds, Mesh};

/// Backward-Euler steps the diffusion time is split into: one step's kernel has heavy tails
/// (its spectrum falls as `1/k²`), three are close to the Gaussian.
pub const SUBSTEPS: usize = 3;

/// The conjugate-gradient iterations stop when the residual falls below this fraction of the
/// right-hand side (in the mass-weighted norm), or after [`MAX_ITERATIONS`].
pub const TOLERANCE: f64 = 1e-3;

/// The most conjugate-gradient iterations per step (reached only by smoothing lengths far beyond
/// the mesh's edge length, where the field is all but uniform by then anyway).
pub const MAX_ITERATIONS: usize = 400;

/// The largest smoothing a style may ask for, as a fraction of the bounding-box diagonal.
pub const MAX_SMOOTHING: f32 = 0.25;

/// The largest magnitude of a cotangent weight (as [`crate::scene::geometry::MAX_COTANGENT`]).
const MAX_COTANGENT: f32 = 1000.0;

/// The shading field of `mesh`'s vertices, smoothed over a length of `smoothing` times its
/// bounding-box diagonal (see the [module docs](self)): per vertex, xyz the unit shading normal
/// and w the scale-free mean curvature, in vertex order. `smoothing` ≤ 0 (or NaN) gives the
/// vertices' own normals and curvature; values above [`MAX_SMOOTHING`] are clamped.
pub fn smooth_shading(mesh: &Mesh, smoothing: f32) -> Vec<[f32; 4]> {
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
    smooth_field(&positions, &own_field(mesh), &mesh.indices, smoothing)
}

/// [`smooth_shading`] of each of `meshes`, in order, on as many threads as the machine has
/// (up to one per mesh): a scene of many meshes is smoothed in parallel.
pub fn smooth_meshes(meshes: &[&Mesh], smoothing: f32) -> Vec<Vec<[f32; 4]>> {
    parallel_map(meshes, |mesh| smooth_shading(mesh, smoothing))
}

/// `f` of each item, in order, the items split into contiguous runs of equal length over the
/// machine's threads.
pub(crate) fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let chunk = items.len().div_ceil(threads);
    std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(chunk)
            .map(|run| scope.spawn(|| run.iter().map(&f).collect::<Vec<R>>()))
            .collect();
        let mut out = Vec::with_capacity(items.len());
        for handle in handles {
            match handle.join() {
                Ok(part) => out.extend(part),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        out
    })
}

/// The vertices' own shading field: xyz the normal, w the scale-free mean curvature.
pub fn own_field(mesh: &Mesh) -> Vec<[f32; 4]> {
    mesh.vertices.iter().map(|v| [v.normal[0], v.normal[1], v.normal[2], v.curvature]).collect()
}

/// [`smooth_shading`] on plain arrays: the vertex positions, their own field (xyz the unit
/// shading normal, w the curvature) and the triangles' indices. Indices out of range are
/// skipped; a `field` shorter than `positions` is an error of the caller's (panics).
pub fn smooth_field(
    positions: &[[f32; 3]],
    own: &[[f32; 4]],
    indices: &[u32],
    smoothing: f32,
) -> Vec<[f32; 4]> {
    assert!(own.len() >= positions.len(), "one field value per vertex");
    let own = &own[..positions.len()];
    if smoothing.is_nan() || smoothing <= 0.0 || indices.len() < 3 {
        return own.to_vec();
    }
    let smoothing = f64::from(smoothing.min(MAX_SMOOTHING));
    let Some(bounds) = Bounds::of_points(positions.iter().map(|&p| p.into())) else {
        return own.to_vec();
    };
    let diagonal = f64::from(bounds.diagonal());
    if !(diagonal > 0.0 && diagonal.is_finite()) {
        return own.to_vec();
    }

    // Nodes: render vertices of one position and one normal.
    // `nodes`: the first vertex of each node.
    let (node_of, nodes) = crate::scene::geometry::position_normal_nodes(positions, |i| {
        let f = own[i];
        [f[0], f[1], f[2]]
    });
    let n = nodes.len();
    // Positions in units of the diagonal, about the centre: the weights and masses are then
    // free of the model's scale, and t = smoothing² / 2.
    let center = bounds.center().as_dvec3();
    let scaled: Vec<Vec3> = nodes
        .iter()
        .map(|&v| ((DVec3::from(positions[v].map(f64::from)) - center) / diagonal).as_vec3())
        .collect();

    // The triangles over nodes, each with its lumped mass and the half-cotangent weight of
    // each edge (the edge opposite corner k).
    let mut mass = vec![0.0f64; n];
    let mut triangles: Vec<([u32; 3], [f32; 3])> = Vec::with_capacity(indices.len() / 3);
    let mut corners = vec![0u32; n + 1];
    for ids in crate::scene::geometry::node_triangles(indices, &node_of) {
        let x = ids.map(|i| scaled[i as usize]);
        let doubled_area = (x[1] - x[0]).cross(x[2] - x[0]).length();
        if !(doubled_area > 0.0 && doubled_area.is_finite()) {
            continue;
        }
        let weights = std::array::from_fn(|k| {
            let (u, v) = (x[(k + 1) % 3] - x[k], x[(k + 2) % 3] - x[k]);
            0.5 * (u.dot(v) / doubled_area).clamp(-MAX_COTANGENT, MAX_COTANGENT)
        });
        for &id in &ids {
            mass[id as usize] += f64::from(doubled_area) / 6.0;
            corners[id as usize + 1] += 1;
        }
        triangles.push((ids, weights));
    }
    let stiffness = Stiffness::new(&corners, &triangles);
    drop(triangles);

    // The field at the nodes, then K implicit steps of (M + dt L) u' = M u.
    let dt = smoothing * smoothing / 2.0 / SUBSTEPS as f64;
    let system = System::new(stiffness, &mass, dt);
    let mut field: Vec<[f32; 4]> = nodes.iter().map(|&v| own[v]).collect();
    for _ in 0..SUBSTEPS {
        let rhs: Vec<[f32; 4]> =
            field.iter().zip(&system.rhs_mass).map(|(u, &m)| u.map(|c| c * m)).collect();
        system.solve(&rhs, &mut field);
    }

    node_of
        .iter()
        .enumerate()
        .map(|(i, &node)| {
            let u = field[node as usize];
            let normal = Vec3::new(u[0], u[1], u[2]);
            let normal =
                normal.try_normalize().map_or([own[i][0], own[i][1], own[i][2]], |n| n.to_array());
            let curvature = if u[3].is_finite() { u[3] } else { own[i][3] };
            [normal[0], normal[1], normal[2], curvature]
        })
        .collect()
}

/// The stiffness matrix `L` in compressed rows: per node its neighbours and their weights,
/// each clamped at 0.
struct Stiffness {
    start: Vec<u32>,
    neighbour: Vec<u32>,
    weight: Vec<f32>,
}

impl Stiffness {
    /// From the triangles (their nodes and the weight of the edge opposite each corner), with
    /// `corners[v + 1]` the number of triangles at node `v`: each edge's weights summed over its
    /// triangles, clamped at 0. Linear time: every row is first filled with two entries per
    /// triangle at the node (at most), then merged in place.
    fn new(corners: &[u32], triangles: &[([u32; 3], [f32; 3])]) -> Self {
        let n = corners.len() - 1;
        let mut start = vec![0u32; n + 1];
        for v in 0..n {
            start[v + 1] = start[v] + 2 * corners[v + 1];
        }
        let mut fill = start[..n].to_vec();
        let mut neighbour = vec![0u32; start[n] as usize];
        let mut weight = vec![0.0f32; start[n] as usize];
        for (ids, weights) in triangles {
            for k in 0..3 {
                let (a, b) = (ids[(k + 1) % 3], ids[(k + 2) % 3]);
                for (from, to) in [(a, b), (b, a)] {
                    let slot = fill[from as usize] as usize;
                    neighbour[slot] = to;
                    weight[slot] = weights[k];
                    fill[from as usize] += 1;
                }
            }
        }
        // Merge each row's repeated neighbours (an interior edge comes from two triangles),
        // moving the rows down as they shrink.
        let mut out = 0usize;
        let mut merged = vec![0u32; n + 1];
        for row in 0..n {
            let row_start = out;
            for slot in start[row] as usize..start[row + 1] as usize {
                let (j, w) = (neighbour[slot], weight[slot]);
                match neighbour[row_start..out].iter().position(|&k| k == j) {
                    Some(k) => weight[row_start + k] += w,
                    None => {
                        neighbour[out] = j;
                        weight[out] = w;
                        out += 1;
                    }
                }
            }
            merged[row + 1] = out as u32;
        }
        neighbour.truncate(out);
        weight.truncate(out);
        for w in &mut weight {
            *w = if w.is_finite() { w.max(0.0) } else { 0.0 };
        }
        Stiffness { start: merged, neighbour, weight }
    }
}

/// The system `A = M + dt L` of one backward-Euler step, in single precision (the field is
/// unit normals and curvatures of order 1–100: f32 holds the tolerance with room to spare).
struct System {
    start: Vec<u32>,
    neighbour: Vec<u32>,
    /// `dt · w_ij`, the off-diagonal entries' magnitudes.
    off: Vec<f32>,
    /// `A_ii = m_i + dt · Σ_j w_ij` (1 for a node without mass: its row is the identity).
    diagonal: Vec<f32>,
    inverse_diagonal: Vec<f32>,
    /// The mass that multiplies the field into the right-hand side (1 without mass, so such a
    /// node keeps its value).
    rhs_mass: Vec<f32>,
}

impl System {
    fn new(stiffness: Stiffness, mass: &[f64], dt: f64) -> Self {
        let n = mass.len();
        let mut diagonal = Vec::with_capacity(n);
        let mut rhs_mass = Vec::with_capacity(n);
        let mut off = Vec::with_capacity(stiffness.weight.len());
        for (row, &mass) in mass.iter().enumerate() {
            let slots = stiffness.start[row] as usize..stiffness.start[row + 1] as usize;
            let degree: f64 = stiffness.weight[slots.clone()].iter().map(|&w| f64::from(w)).sum();
            // A node without mass belongs to no triangle, so it has no edges either.
            let m = if mass > 0.0 { mass } else { 1.0 };
            diagonal.push((m + dt * degree) as f32);
            rhs_mass.push(m as f32);
            off.extend(stiffness.weight[slots].iter().map(|&w| (dt * f64::from(w)) as f32));
        }
        let inverse_diagonal = diagonal.iter().map(|&d| 1.0 / d).collect();
        System {
            start: stiffness.start,
            neighbour: stiffness.neighbour,
            off,
            diagonal,
            inverse_diagonal,
            rhs_mass,
        }
    }

    /// `out = A x`.
    fn apply(&self, x: &[[f32; 4]], out: &mut [[f32; 4]]) {
        for (row, out) in out.iter_mut().enumerate() {
            let d = self.diagonal[row];
            let mut sum = x[row].map(|c| c * d);
            let slots = self.start[row] as usize..self.start[row + 1] as usize;
            for (&j, &w) in self.neighbour[slots.clone()].iter().zip(&self.off[slots]) {
                let xj = x[j as usize];
                for c in 0..4 {
                    sum[c] -= w * xj[c];
                }
            }
            *out = sum;
        }
    }

    /// Solves `A x = rhs` per channel by Jacobi-preconditioned conjugate gradients, from the
    /// `x` given; each channel stops once its residual is below [`TOLERANCE`] of its
    /// right-hand side, in the preconditioned norm.
    fn solve(&self, rhs: &[[f32; 4]], x: &mut [[f32; 4]]) {
        let n = rhs.len();
        let dot = |a: &[[f32; 4]], b: &[[f32; 4]]| {
            let mut sum = [0.0f64; 4];
            for (a, b) in a.iter().zip(b) {
                for c in 0..4 {
                    sum[c] += f64::from(a[c] * b[c]);
                }
            }
            sum
        };
        let mut r = vec![[0.0f32; 4]; n];
        self.apply(x, &mut r);
        for (r, b) in r.iter_mut().zip(rhs) {
            for c in 0..4 {
                r[c] = b[c] - r[c];
            }
        }
        let goal = {
            let z: Vec<[f32; 4]> =
                rhs.iter().zip(&self.inverse_diagonal).map(|(b, &d)| b.map(|v| v * d)).collect();
            dot(&z, rhs).map(|v| v * TOLERANCE * TOLERANCE)
        };
        let mut z: Vec<[f32; 4]> =
            r.iter().zip(&self.inverse_diagonal).map(|(r, &d)| r.map(|v| v * d)).collect();
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut ap = vec![[0.0f32; 4]; n];
        for _ in 0..MAX_ITERATIONS {
            let active: [bool; 4] = std::array::from_fn(|c| rz[c] > goal[c] && rz[c] > 0.0);
            if !active.contains(&true) {
                break;
            }
            self.apply(&p, &mut ap);
            let pap = dot(&p, &ap);
            let alpha: [f32; 4] = std::array::from_fn(|c| {
                if active[c] && pap[c] > 0.0 {
                    (rz[c] / pap[c]) as f32
                } else {
                    0.0
                }
            });
            let mut rz_next = [0.0f64; 4];
            for i in 0..n {
                let d = self.inverse_diagonal[i];
                for c in 0..4 {
                    x[i][c] += alpha[c] * p[i][c];
                    r[i][c] -= alpha[c] * ap[i][c];
                    z[i][c] = r[i][c] * d;
                    rz_next[c] += f64::from(r[i][c] * z[i][c]);
                }
            }
            let beta: [f32; 4] = std::array::from_fn(|c| {
                if active[c] && rz[c] > 0.0 {
                    (rz_next[c] / rz[c]) as f32
                } else {
                    0.0
                }
            });
            for i in 0..n {
                for c in 0..4 {
                    p[i][c] = z[i][c] + beta[c] * p[i][c];
                }
            }
            rz = rz_next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::geometry::{build_mesh, IndexedMesh};
    use glam::Vec3;

    /// A `n`×`n` grid over the unit square in z = 0, with a height field.
    fn height_field(n: u32, height: impl Fn(f32, f32) -> f32) -> Mesh {
        let mut positions = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                let (u, v) = (x as f32 / n as f32, y as f32 / n as f32);
                positions.push(Vec3::new(u, v, height(u, v)));
            }
        }
        let at = |x: u32, y: u32| y * (n + 1) + x;
        let mut tris = Vec::new();
        for y in 0..n {
            for x in 0..n {
                tris.push([at(x, y), at(x + 1, y), at(x + 1, y + 1)]);
                tris.push([at(x, y), at(x + 1, y + 1), at(x, y + 1)]);
            }
        }
        build_mesh("grid", &IndexedMesh::from_triangles(positions, &tris), 0, 60.0).unwrap().0
    }

    #[test]
    fn zero_smoothing_keeps_the_vertices_own_field() {
        let mesh = height_field(8, |u, v| 0.1 * (u * 9.0).sin() * (v * 7.0).cos());
        let own = own_field(&mesh);
        assert_eq!(smooth_shading(&mesh, 0.0), own);
        assert_eq!(smooth_shading(&mesh, f32::NAN), own);
    }

    #[test]
    fn a_plane_stays_a_plane_and_bumps_flatten() {
        let flat = height_field(16, |_, _| 0.0);
        for s in smooth_shading(&flat, 0.1) {
            assert!((s[2] - 1.0).abs() < 1e-6 && s[3].abs() < 1e-6, "{s:?}");
        }
        // Fine ripples (8 across the square) on a plane: smoothed at a tenth of the diagonal
        // the normals turn back towards +z and the curvature towards 0.
        let bumpy = height_field(64, |u, v| 0.004 * ((u * 50.0).sin() + (v * 50.0).sin()));
        // Away from the grid's border, where the ripples meet the open boundary.
        let spread = |field: &[[f32; 4]]| {
            let inside = bumpy
                .vertices
                .iter()
                .zip(field)
                .filter(|(v, _)| v.position[..2].iter().all(|&c| (0.2..=0.8).contains(&c)));
            let (tilt, curvature) = inside
                .fold((0.0f32, 0.0f32), |(t, c), (_, s)| (t.max(1.0 - s[2]), c.max(s[3].abs())));
            (tilt, curvature)
        };
        let own = spread(&smooth_shading(&bumpy, 0.0));
        let smoothed = spread(&smooth_shading(&bumpy, 0.05));
        assert!(smoothed.0 < own.0 * 0.05, "tilt {own:?} -> {smoothed:?}");
        assert!(smoothed.1 < own.1 * 0.05, "curvature {own:?} -> {smoothed:?}");
    }

    #[test]
    fn smoothing_does_not_depend_on_the_model_size() {
        let mesh = height_field(24, |u, v| 0.05 * (u * 20.0).sin() * (v * 13.0).cos());
        let mut big = mesh.clone();
        for v in &mut big.vertices {
            v.position = v.position.map(|c| c * 1000.0);
        }
        let (a, b) = (smooth_shading(&mesh, 0.03), smooth_shading(&big, 0.03));
        for (a, b) in a.iter().zip(&b) {
            for c in 0..4 {
                assert!((a[c] - b[c]).abs() < 1e-4, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn hard_edges_stay_hard() {
        // A cube: each face's normals stay the face's normal however much it is smoothed.
        let cube = crate::scene::shapes::cuboid(Vec3::ZERO, Vec3::ONE);
        let mesh = build_mesh("cube", &cube, 0, 60.0).unwrap().0;
        for (v, s) in mesh.vertices.iter().zip(smooth_shading(&mesh, 0.2)) {
            let (own, smoothed) = (Vec3::from(v.normal), Vec3::new(s[0], s[1], s[2]));
            assert!(own.distance(smoothed) < 1e-6, "{own} -> {smoothed}");
        }
    }
}
