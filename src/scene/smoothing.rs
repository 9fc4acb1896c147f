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
//! by conjugate gradients: unconditionally stable whatever the triangle sizes. The condition
//! number grows with `s / h` (`h` the edge length), so that a Jacobi preconditioner alone took
//! hundreds of iterations on a million-triangle scan (180, 115 and 100 for its three steps);
//! the preconditioner is a V-cycle over coarser systems made by plain aggregation (a node and
//! its neighbours become one node; the coarse matrix is `Pᵀ A P`), with damped Jacobi sweeps,
//! down to a system of a few thousand nodes solved outright: 26, 16 and 12 iterations there
//! at the same tolerance. Its residual is measured in another norm (near the energy norm), in
//! which the same tolerance left a smooth bumped sphere's curvature loose enough to draw seven
//! times its ridges; it is solved to a tenth of [`TOLERANCE`], and is then as close to the
//! exact field as the Jacobi solve was (the tests bound both): the solves 7.0 → 3.4 s on the
//! development VM (1.1M triangles, 573k nodes), the bunny's 61 ms.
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

use crate::scene::progress::{Preparation, Stage};
use crate::scene::{Bounds, Mesh};

/// Backward-Euler steps the diffusion time is split into: one step's kernel has heavy tails
/// (its spectrum falls as `1/k²`), three are close to the Gaussian.
pub const SUBSTEPS: usize = 3;

/// The conjugate-gradient iterations stop when the residual falls below this fraction of the
/// right-hand side (in the mass-weighted norm), or after [`MAX_ITERATIONS`].
pub const TOLERANCE: f64 = 1e-3;

/// The tolerance of the V-cycle-preconditioned solve: its norm is another (see the module
/// docs).
pub const VCYCLE_TOLERANCE: f64 = 0.1 * TOLERANCE;

/// The most conjugate-gradient iterations per step (reached only by smoothing lengths far beyond
/// the mesh's edge length, where the field is all but uniform by then anyway).
pub const MAX_ITERATIONS: usize = 400;

/// The coarsest system of a V-cycle has at most this many nodes (or the aggregation stalls
/// above it).
const COARSEST: usize = 2000;

/// The coarsest system is solved to this tolerance: tight enough that the V-cycle is, to the
/// outer iterations, a fixed linear operator.
const COARSEST_TOLERANCE: f64 = 1e-4;

/// The damping of the V-cycle's Jacobi sweeps.
const JACOBI_DAMPING: f32 = 0.6;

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

/// [`smooth_meshes`], reporting [`Stage::Smoothing`] to `prep` as each mesh's implicit steps
/// complete (by their vertices: a step of a big mesh counts for more), and stopping within
/// a conjugate-gradient iteration once `prep` is cancelled: `None` then.
pub fn smooth_meshes_with(
    meshes: &[&Mesh],
    smoothing: f32,
    prep: &Preparation<'_>,
) -> Option<Vec<Vec<[f32; 4]>>> {
    let total = meshes.iter().map(|m| m.vertices.len()).sum::<usize>().max(1) * SUBSTEPS;
    let done = std::sync::atomic::AtomicUsize::new(0);
    prep.report(Stage::Smoothing, 0.0);
    let stop = || prep.cancelled();
    let fields = parallel_map(meshes, |mesh| {
        let step = || {
            let vertices = mesh.vertices.len();
            let done = done.fetch_add(vertices, std::sync::atomic::Ordering::Relaxed) + vertices;
            prep.report(Stage::Smoothing, done as f32 / total as f32);
        };
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let by = (Preconditioner::VCycle, VCYCLE_TOLERANCE);
        let watch = Watch { stop: &stop, step: &step };
        smooth_field_by(&positions, &own_field(mesh), &mesh.indices, smoothing, by, &watch)
    });
    let fields: Option<Vec<_>> = fields.into_iter().collect();
    if fields.is_some() {
        prep.report(Stage::Smoothing, 1.0);
    }
    fields
}

/// What a smoothing tells its caller and asks it: whether to stop (polled once a
/// conjugate-gradient iteration), and that one implicit step is done.
struct Watch<'a> {
    stop: &'a dyn Fn() -> bool,
    step: &'a dyn Fn(),
}

impl Watch<'_> {
    /// Never stops, tells nothing.
    const NONE: Watch<'static> = Watch { stop: &|| false, step: &|| {} };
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
    let by = (Preconditioner::VCycle, VCYCLE_TOLERANCE);
    // Watch::NONE never stops.
    smooth_field_by(positions, own, indices, smoothing, by, &Watch::NONE).unwrap_or_default()
}

/// A preconditioner: `z ≈ A⁻¹ r` for a residual `r`, each of the field's four channels alike.
type Precondition<'a> = dyn Fn(&[[f32; 4]], &mut [[f32; 4]]) + 'a;

/// How each step's conjugate gradients are preconditioned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Preconditioner {
    /// By the diagonal alone (what the smoothing was first solved with; the tests compare).
    #[cfg_attr(not(test), allow(dead_code))]
    Jacobi,
    /// By a V-cycle over coarser systems ([`System::vcycle`]).
    VCycle,
}

/// [`smooth_field`] with each step preconditioned by `preconditioner` and solved to
/// `tolerance`, watched by `watch`: `None` where it asked to stop.
fn smooth_field_by(
    positions: &[[f32; 3]],
    own: &[[f32; 4]],
    indices: &[u32],
    smoothing: f32,
    (preconditioner, tolerance): (Preconditioner, f64),
    watch: &Watch<'_>,
) -> Option<Vec<[f32; 4]>> {
    assert!(own.len() >= positions.len(), "one field value per vertex");
    let own = &own[..positions.len()];
    if smoothing.is_nan() || smoothing <= 0.0 || indices.len() < 3 {
        return Some(own.to_vec());
    }
    let smoothing = f64::from(smoothing.min(MAX_SMOOTHING));
    let Some(bounds) = Bounds::of_points(positions.iter().map(|&p| p.into())) else {
        return Some(own.to_vec());
    };
    let diagonal = f64::from(bounds.diagonal());
    if !(diagonal > 0.0 && diagonal.is_finite()) {
        return Some(own.to_vec());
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
    // The coarser systems once, for every step: each step is solved by conjugate gradients
    // preconditioned by a V-cycle over them (`System::vcycle`).
    let levels = match preconditioner {
        Preconditioner::VCycle => system.hierarchy(),
        Preconditioner::Jacobi => Vec::new(),
    };
    let vcycle = |r: &[[f32; 4]], z: &mut [[f32; 4]]| system.vcycle(&levels, r, z);
    let jacobi = |r: &[[f32; 4]], z: &mut [[f32; 4]]| system.jacobi(r, z);
    let precondition: &Precondition = match preconditioner {
        Preconditioner::VCycle => &vcycle,
        Preconditioner::Jacobi => &jacobi,
    };
    for _ in 0..SUBSTEPS {
        let rhs: Vec<[f32; 4]> =
            field.iter().zip(&system.rhs_mass).map(|(u, &m)| u.map(|c| c * m)).collect();
        if (watch.stop)()
            || !system.solve_with(&rhs, &mut field, tolerance, precondition, watch.stop)
        {
            return None;
        }
        (watch.step)();
    }

    let smoothed = node_of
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
        .collect();
    Some(smoothed)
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

    /// The coarser systems below this one, finest first: each groups the nodes of the one
    /// above into aggregates (a node and its neighbours), its matrix `Pᵀ A P` for the
    /// piecewise-constant `P`, down to [`COARSEST`] nodes or until the grouping stalls.
    fn hierarchy(&self) -> Vec<(Vec<u32>, System)> {
        let mut levels: Vec<(Vec<u32>, System)> = Vec::new();
        loop {
            let above = levels.last().map_or(self, |(_, s)| s);
            let n = above.diagonal.len();
            if n <= COARSEST {
                break;
            }
            let (group, count) = above.aggregates();
            if count * 2 > n {
                break;
            }
            let coarse = above.galerkin(&group, count);
            levels.push((group, coarse));
        }
        levels
    }

    /// Plain aggregation: each node whose neighbours are all free starts an aggregate with
    /// them; a node left over joins the aggregate of a neighbour it is joined to most strongly,
    /// or is one of its own. The aggregate of each node, and how many there are.
    fn aggregates(&self) -> (Vec<u32>, usize) {
        const FREE: u32 = u32::MAX;
        let n = self.diagonal.len();
        let mut group = vec![FREE; n];
        let mut count = 0u32;
        let slots = |row: usize| self.start[row] as usize..self.start[row + 1] as usize;
        for row in 0..n {
            if group[row] != FREE
                || self.neighbour[slots(row)].iter().any(|&j| group[j as usize] != FREE)
            {
                continue;
            }
            group[row] = count;
            for &j in &self.neighbour[slots(row)] {
                group[j as usize] = count;
            }
            count += 1;
        }
        for row in 0..n {
            if group[row] != FREE {
                continue;
            }
            let strongest = self.neighbour[slots(row)]
                .iter()
                .zip(&self.off[slots(row)])
                .filter(|(&j, _)| group[j as usize] != FREE)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(&j, _)| group[j as usize]);
            group[row] = strongest.unwrap_or_else(|| {
                count += 1;
                count - 1
            });
        }
        (group, count as usize)
    }

    /// `Pᵀ A P` for the piecewise-constant `P` of `group`: an aggregate's diagonal is the sum of
    /// its members' rows over its members, its off-diagonal entries the sums of the edges
    /// between aggregates.
    fn galerkin(&self, group: &[u32], count: usize) -> System {
        // The members of each aggregate, by a counting sort.
        let mut first = vec![0u32; count + 1];
        for &g in group {
            first[g as usize + 1] += 1;
        }
        for a in 0..count {
            first[a + 1] += first[a];
        }
        let mut fill = first[..count].to_vec();
        let mut members = vec![0u32; group.len()];
        for (i, &g) in group.iter().enumerate() {
            members[fill[g as usize] as usize] = i as u32;
            fill[g as usize] += 1;
        }
        let (mut start, mut neighbour, mut off) = (vec![0u32], Vec::new(), Vec::new());
        let mut diagonal = Vec::with_capacity(count);
        let mut slot_of = vec![u32::MAX; count];
        for a in 0..count {
            let row_start = neighbour.len();
            let mut d = 0.0f32;
            for &i in &members[first[a] as usize..first[a + 1] as usize] {
                let i = i as usize;
                d += self.diagonal[i];
                let slots = self.start[i] as usize..self.start[i + 1] as usize;
                for (&j, &w) in self.neighbour[slots.clone()].iter().zip(&self.off[slots]) {
                    let b = group[j as usize];
                    if b as usize == a {
                        d -= w;
                        continue;
                    }
                    let slot = slot_of[b as usize];
                    if slot != u32::MAX && slot as usize >= row_start {
                        off[slot as usize] += w;
                    } else {
                        slot_of[b as usize] = neighbour.len() as u32;
                        neighbour.push(b);
                        off.push(w);
                    }
                }
            }
            diagonal.push(d);
            start.push(neighbour.len() as u32);
        }
        let inverse_diagonal =
            diagonal.iter().map(|&d| if d > 0.0 { 1.0 / d } else { 0.0 }).collect();
        System { start, neighbour, off, diagonal, inverse_diagonal, rhs_mass: vec![1.0; count] }
    }

    /// The Jacobi preconditioner: `z = D⁻¹ r`.
    fn jacobi(&self, r: &[[f32; 4]], z: &mut [[f32; 4]]) {
        for ((z, r), &d) in z.iter_mut().zip(r).zip(&self.inverse_diagonal) {
            *z = r.map(|v| v * d);
        }
    }

    /// Solves `A x = rhs` per channel by conjugate gradients preconditioned by
    /// `precondition` (`z ≈ A⁻¹ r`, linear and symmetric), from the `x` given; each channel
    /// stops once its residual is below `tolerance` of its right-hand side, in the
    /// preconditioned norm. `stop` is asked once an iteration: false when it said to stop
    /// (`x` then partly solved), else true.
    fn solve_with(
        &self,
        rhs: &[[f32; 4]],
        x: &mut [[f32; 4]],
        tolerance: f64,
        precondition: &Precondition,
        stop: &dyn Fn() -> bool,
    ) -> bool {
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
        let mut z = vec![[0.0f32; 4]; n];
        precondition(rhs, &mut z);
        let goal = dot(&z, rhs).map(|v| v * tolerance * tolerance);
        precondition(&r, &mut z);
        let mut p = z.clone();
        let mut rz = dot(&r, &z);
        let mut ap = vec![[0.0f32; 4]; n];
        for _ in 0..MAX_ITERATIONS {
            if stop() {
                return false;
            }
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
            for i in 0..n {
                for c in 0..4 {
                    x[i][c] += alpha[c] * p[i][c];
                    r[i][c] -= alpha[c] * ap[i][c];
                }
            }
            precondition(&r, &mut z);
            let rz_next = dot(&r, &z);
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
        true
    }

    /// One V-cycle over this system and the coarser ones of `levels`: `z ≈ A⁻¹ r`, linear and
    /// symmetric, a preconditioner for conjugate gradients. A damped Jacobi sweep from zero,
    /// the residual restricted to the next level (summed over each aggregate) and cycled there,
    /// its correction added back, and the same Jacobi sweep again; the coarsest system is
    /// solved to a tight tolerance.
    fn vcycle(&self, levels: &[(Vec<u32>, System)], r: &[[f32; 4]], z: &mut [[f32; 4]]) {
        let Some(((group, coarse), below)) = levels.split_first() else {
            z.iter_mut().for_each(|z| *z = [0.0; 4]);
            self.solve_with(r, z, COARSEST_TOLERANCE, &|r, z| self.jacobi(r, z), &|| false);
            return;
        };
        let n = r.len();
        for ((z, r), &d) in z.iter_mut().zip(r).zip(&self.inverse_diagonal) {
            *z = r.map(|v| v * d * JACOBI_DAMPING);
        }
        let mut az = vec![[0.0f32; 4]; n];
        self.apply(z, &mut az);
        let count = coarse.diagonal.len();
        let mut r_c = vec![[0.0f32; 4]; count];
        for ((r, az), &g) in r.iter().zip(&az).zip(group) {
            for c in 0..4 {
                r_c[g as usize][c] += r[c] - az[c];
            }
        }
        let mut z_c = vec![[0.0f32; 4]; count];
        coarse.vcycle(below, &r_c, &mut z_c);
        for (z, &g) in z.iter_mut().zip(group) {
            for c in 0..4 {
                z[c] += z_c[g as usize][c];
            }
        }
        self.apply(z, &mut az);
        for (((z, r), az), &d) in z.iter_mut().zip(r).zip(&az).zip(&self.inverse_diagonal) {
            for c in 0..4 {
                z[c] += JACOBI_DAMPING * d * (r[c] - az[c]);
            }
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

    /// The field at the smoothing's tolerance, preconditioned by `by`, against the exact one
    /// (solved to a ten-thousandth of the tolerance): the largest angle between their normals in
    /// radians, the mean, and the largest difference of curvature over the mean magnitude of
    /// the exact one's.
    fn error(mesh: &Mesh, smoothing: f32, by: Preconditioner) -> (f32, f32, f32) {
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let own = own_field(mesh);
        let field = |p| {
            smooth_field_by(&positions, &own, &mesh.indices, smoothing, p, &Watch::NONE).unwrap()
        };
        let exact = (Preconditioner::VCycle, TOLERANCE * 1e-4);
        let tolerance = match by {
            Preconditioner::Jacobi => TOLERANCE,
            Preconditioner::VCycle => VCYCLE_TOLERANCE,
        };
        let (a, b) = (field((by, tolerance)), field(exact));
        let angle = |a: &[f32; 4], b: &[f32; 4]| {
            let (a, b) = (Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]));
            a.dot(b).clamp(-1.0, 1.0).acos()
        };
        let angles: Vec<f32> = a.iter().zip(&b).map(|(a, b)| angle(a, b)).collect();
        let range = b.iter().map(|f| f[3].abs()).sum::<f32>() / b.len() as f32;
        let curvature = a.iter().zip(&b).map(|(a, b)| (a[3] - b[3]).abs()).fold(0.0, f32::max);
        let max = angles.iter().copied().fold(0.0, f32::max);
        (max, angles.iter().sum::<f32>() / angles.len() as f32, curvature / range.max(1e-6))
    }

    /// The V-cycle's field is as close to the exact one as the Jacobi field (the smoothing's
    /// first solver) is: its mean normal error at most twice the Jacobi's (and under 0.005
    /// rad), its largest under 0.06 rad (3.4°) and at most the Jacobi's plus 0.02, its
    /// curvature error at most the Jacobi's plus a tenth of the mean curvature.
    fn assert_as_close(what: &str, mesh: &Mesh) {
        let [jacobi, vcycle] =
            [Preconditioner::Jacobi, Preconditioner::VCycle].map(|by| error(mesh, 0.03, by));
        println!("{what}: error against the exact field (largest and mean normal angle, rad; curvature over its mean): Jacobi {jacobi:?}, V-cycle {vcycle:?}");
        assert!(
            vcycle.1 <= 2.0 * jacobi.1 && vcycle.1 < 0.005,
            "{what}: mean {vcycle:?} {jacobi:?}"
        );
        assert!(
            vcycle.0 < 0.06 && vcycle.0 <= jacobi.0 + 0.02,
            "{what}: largest {vcycle:?} {jacobi:?}"
        );
        assert!(vcycle.2 <= jacobi.2 + 0.1, "{what}: curvature {vcycle:?} {jacobi:?}");
    }

    #[test]
    fn the_v_cycle_gives_the_jacobi_solution_on_a_bumpy_sphere_and_the_bunny() {
        // A sphere of 33k vertices with a scan's noise along its normals.
        let sphere = crate::scene::shapes::uv_sphere(Vec3::ZERO, 1.0, 256, 128);
        let mut mesh = build_mesh("sphere", &sphere, 0, 60.0).unwrap().0;
        for (i, v) in mesh.vertices.iter_mut().enumerate() {
            let noise = ((i as f32 * 12.9898).sin() * 43758.547).fract() - 0.5;
            v.position = (Vec3::from(v.position) * (1.0 + 0.004 * noise)).to_array();
        }
        assert_as_close("bumpy sphere", &mesh);
        let bunny = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../shared/models/bunny/stanford-bunny.obj");
        if !bunny.exists() {
            println!("skipped the bunny: {} is not here", bunny.display());
            return;
        }
        let (scene, _) = crate::scene::obj::load_obj(&bunny).unwrap();
        assert_as_close("bunny", &scene.meshes[0]);
    }
}
