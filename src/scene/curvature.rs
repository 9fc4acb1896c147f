//! Interior lines of a painter's line drawing (SPEC §5): the principal curvatures of a mesh's
//! vertices and their derivatives, and from them the lines inside the silhouette — ridges and
//! valleys, found once, and suggestive contours, found per view.
//!
//! **Curvature: Rusinkiewicz 2004** ("Estimating curvatures and their derivatives on triangle
//! meshes", as trimesh2 and rtsc compute it). Per triangle, the second fundamental form `II`
//! (2×2, symmetric) is fitted by least squares in a frame of the triangle's plane so that
//! `II · e = Δn` along its three edges, `Δn` the change of the vertices' normals along the edge;
//! each vertex takes the mean of its triangles' tensors, each turned into the vertex's tangent
//! frame (the triangle's frame rotated about the line where the two planes meet, so that its
//! plane is the vertex's) and weighted by the corner's share of the triangle's area; a Jacobi
//! rotation then diagonalises it into `k_max ≥ k_min` and the unit direction `e1` of `k_max`.
//! The derivatives `C = ∇II` (a symmetric 2×2×2 tensor, four numbers `C_111, C_112, C_122,
//! C_222`) are fitted the same way, one level up: per triangle from the change along each edge
//! of the vertices' tensors (diagonal in their own frames, turned into the triangle's), then
//! turned into each vertex's frame `(e1, e2 = n × e1)` and averaged with the same weights.
//!
//! - **The weights** are Meyer et al.'s mixed Voronoi areas, in trimesh2's form: each corner's
//!   Voronoi share where the triangle is acute; where it is obtuse, the two acute corners keep
//!   the parts of their Voronoi cells inside the triangle and the obtuse corner takes the rest.
//!   A third of the area each would do on even meshes; on a scan's slivers the Voronoi share
//!   gives a thin corner the little area it covers, and the mixed rule keeps every share
//!   positive.
//! - **The sign** is that of the normals as given: `II · e = Δn`, so that with outward normals a
//!   sphere of radius r has `k_max = k_min = +1/r` (convex positive, concave negative). The
//!   triangles' winding is not used: each triangle's frame is turned to agree with its corners'
//!   normals, so a mesh wound either way, or both, gives the same curvature.
//! - **Welding.** Render vertices that share their position *and* their normal, bit for bit,
//!   are one node (as [`crate::scene::smoothing`]'s): a uv or colour seam is not a boundary;
//!   the two sides of a hard edge (one position, two normals) stay apart. Each node is computed
//!   once and its result copied to each of its vertices.
//! - **Scale-free units.** Everything is computed on the positions about the bounding box's
//!   centre divided by its diagonal `D`, so the stored curvatures are `k · D` and the
//!   derivatives `C · D²`: the same shape gives the same numbers at any size, and the thresholds
//!   of [`crate::style::Lines`] need not know the model's units. A sphere of diameter `d` in a
//!   box of diagonal `D` has `k · D = 2D/d` (`2√3 ≈ 3.5` alone).
//! - **The inputs** are meant to be the renderer's smoothed shading normals
//!   ([`crate::scene::smoothing`]'s field) with the real positions: the curvature, and so the
//!   lines, follow the form at the model's scale, not a scan's bumps, while the lines lie on the
//!   real surface (the positions enter only as the edges the normals change along).
//!
//! **Ridges and valleys: Ohtake, Belyaev & Seidel 2004** (as rtsc's `draw_face_ridges`): a
//! ridge is where `k_max`, positive, is largest across the line, i.e. where its derivative along
//! its own direction, `C_111 = ∇k_max · e1`, crosses zero from positive to negative; a valley is
//! the ridge of the surface turned inside out, the field `(−k_min, e2, −C_222)`. Per triangle
//! the zero crossings are found on its edges (where `t = dk · e`, which does not depend on the
//! sign `e` happens to have, points opposite ways at the two ends, towards the extremum from
//! both) and joined. A ridge's strength is its curvature there (`k · D`). Our own addition, the
//! **sharpness guard** ([`CREST_SHARPNESS`]): a crossing also needs the curvature to fall off
//! across the line by a measurable amount, or a surface whose curvature is all but constant (a
//! torus's tube, a cylinder) would draw a ridge wherever the rounding in `dk ≈ 0` changes sign.
//!
//! **Suggestive contours: DeCarlo et al. 2003, 2004** (as rtsc's `compute_perview` and its
//! isolines): where the radial curvature `κ_r` (the normal curvature in the direction of the
//! view projected onto the tangent plane) is zero and increasing away from the eye. Per vertex
//! [`radial`] gives `κ_r sin²θ` and the test's value `D_w κ_r · sinθ / cosθ` as a numerator and
//! a denominator (`n·v`); per triangle the zero crossings of `κ_r` on the edges are joined and
//! the test interpolated to the ends. Its strength is scale-free as `k` and `C` are: `C · D²`
//! over `n·v` (and `k² · D²`), i.e. the derivative of the radial curvature times `D²`. The
//! formulas are kept plain, in `f32`, per vertex and then per triangle, because a GLSL kernel
//! (`glsl/interior_cull.comp`) mirrors them on the GPU every frame.

use glam::{DVec3, Vec3};

use crate::scene::Bounds;

/// The sharpness guard of [`crest_segments`], `γ`: a zero crossing of `dk` on an edge of
/// length `L` counts only where `(|dk_i| + |dk_j|) / L ≥ γ · k̄³`, `k̄` the average of the
/// curvature `k` at the edge's two ends. The left side estimates how fast the derivative turns
/// across the line (`|k''|`, at most a factor `cos α` low on an edge at an angle α to `e`), and
/// `k³` is the one scale built from the curvature itself, so the test is free of the model's
/// size and of its tessellation (a finer mesh measures the same `k''`). A crest where `k` falls
/// by half within `w` either side has `k'' ≈ k / w²`: with γ = 0.1 the guard keeps every crest
/// narrower than about three radii of curvature (`w ≤ 1 / (k √γ)`), which a fillet, a fold or
/// a nose's ridge is by far (`w` about one radius: `k'' / k³ ≈ 1`), and drops the rounding on a
/// surface of constant curvature, where `k''` is zero but for noise: on a 200 × 60 torus with
/// normals estimated from its triangles that noise reaches γ ≈ 0.02, while the test crest
/// ring's ridge and valleys pass even at γ = 3.
pub const CREST_SHARPNESS: f32 = 0.1;

/// A triangle whose doubled area is at most this times the square of its longest edge is
/// degenerate (its height is below a millionth of its length, as
/// [`crate::scene::geometry::face_normal`]'s): its plane and its fit are rounding noise.
const DEGENERATE_RATIO: f64 = 1e-6;

/// The curvature of one vertex, as the interior-line pass reads it (`#[repr(C)]`, 64 bytes:
/// four `vec4` in std430).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VertexCurvature {
    /// xyz: the vertex position (as given); w: `k_max`, scale-free (times the mesh's
    /// bounding-box diagonal `D`).
    pub position_kmax: [f32; 4],
    /// xyz: the unit normal used (as given, renormalised); w: `k_min`, scale-free (times `D`).
    pub normal_kmin: [f32; 4],
    /// xyz: the unit principal direction of `k_max`, perpendicular to the normal; w: 0.
    pub dir_max: [f32; 4],
    /// The curvature derivative tensor `C = (C_111, C_112, C_122, C_222)` in the basis
    /// `(e1 = dir_max, e2 = normal × dir_max)`, scale-free (times `D²`).
    pub dcurv: [f32; 4],
}

/// The curvature of each of `positions` (see the [module docs](self)), in order, from the
/// `normals` given (one per position, unit or not; one that cannot be normalised is replaced by
/// its triangles' area-weighted normal) and the triangles' `indices`. Indices out of range and
/// degenerate triangles are skipped; a vertex on no triangle (or whose normal
/// cannot be normalised and has no triangle to take one from) has zero curvature and
/// derivatives and any unit `dir_max` perpendicular to its normal. Everything is zero when the
/// positions' bounding-box diagonal is 0 or not finite. Linear time and memory.
///
/// Panics when `normals` is shorter than `positions` (an error of the caller's).
pub fn curvatures(
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    indices: &[u32],
) -> Vec<VertexCurvature> {
    assert!(normals.len() >= positions.len(), "one normal per position");
    let normals = &normals[..positions.len()];
    let bounds = Bounds::of_points(positions.iter().map(|&p| Vec3::from(p)));
    let diagonal = bounds.map_or(0.0, |b| (b.max.as_dvec3() - b.min.as_dvec3()).length());
    let Some(bounds) = bounds.filter(|_| diagonal > 0.0 && diagonal.is_finite()) else {
        return positions.iter().zip(normals).map(|(&p, &n)| flat(p, n)).collect();
    };

    // Nodes: render vertices of one position and one normal (−0 and +0 alike).
    // `first`: the first vertex of each node.
    let (node_of, first) = crate::scene::geometry::position_normal_nodes(positions, |i| normals[i]);

    // The positions in units of the diagonal about the centre (so every curvature comes out
    // scale-free), the unit normals.
    let center = bounds.center().as_dvec3();
    let point: Vec<DVec3> = first
        .iter()
        .map(|&v| (DVec3::from(positions[v].map(f64::from)) - center) / diagonal)
        .collect();
    let mut normal: Vec<Option<DVec3>> =
        first.iter().map(|&v| DVec3::from(normals[v].map(f64::from)).try_normalize()).collect();

    // The valid triangles over nodes, each with its corners' mixed areas.
    let mut faces: Vec<([u32; 3], [f64; 3])> = Vec::with_capacity(indices.len() / 3);
    for ids in crate::scene::geometry::node_triangles(indices, &node_of) {
        let x = ids.map(|i| point[i as usize]);
        if let Some(areas) = corner_areas(x) {
            faces.push((ids, areas));
        }
    }
    // A normal that cannot be normalised takes its triangles' (area-weighted, as wound).
    if normal.iter().any(Option::is_none) {
        let mut sum = vec![DVec3::ZERO; normal.len()];
        for (ids, _) in &faces {
            let x = ids.map(|i| point[i as usize]);
            let doubled = (x[1] - x[0]).cross(x[2] - x[0]);
            for &i in ids {
                sum[i as usize] += doubled;
            }
        }
        for (n, s) in normal.iter_mut().zip(sum) {
            *n = n.or(s.try_normalize());
        }
        faces.retain(|(ids, _)| ids.iter().all(|&i| normal[i as usize].is_some()));
    }
    let normal: Vec<DVec3> = normal.into_iter().map(|n| n.unwrap_or(DVec3::Z)).collect();

    // Each node's first tangent frame: any, from its normal alone.
    let mut frame: Vec<(DVec3, DVec3)> = normal
        .iter()
        .map(|&n| {
            let u = n.any_orthonormal_vector();
            (u, n.cross(u))
        })
        .collect();

    // The second fundamental form: each triangle's fit, turned into its corners' frames.
    let nodes = first.len();
    let mut tensor = vec![[0.0f64; 3]; nodes];
    let mut weight = vec![0.0f64; nodes];
    for (ids, areas) in &faces {
        let Some((t, b, edges)) = face_frame(ids, &point, &normal) else { continue };
        let mut w = [[0.0f64; 3]; 3];
        let mut m = [0.0f64; 3];
        for (j, e) in edges.iter().enumerate() {
            let (u, v) = (e.dot(t), e.dot(b));
            w[0][0] += u * u;
            w[0][1] += u * v;
            w[2][2] += v * v;
            let dn = normal[ids[(j + 2) % 3] as usize] - normal[ids[(j + 1) % 3] as usize];
            let (dnu, dnv) = (dn.dot(t), dn.dot(b));
            m[0] += dnu * u;
            m[1] += dnu * v + dnv * u;
            m[2] += dnv * v;
        }
        w[1][1] = w[0][0] + w[2][2];
        w[1][2] = w[0][1];
        w[1][0] = w[0][1];
        w[2][1] = w[1][2];
        let Some(fit) = solve_spd(w, m) else { continue };
        for (&i, &area) in ids.iter().zip(areas) {
            let c = tensor_in(fit, turned(frame[i as usize], (t, b)));
            for k in 0..3 {
                tensor[i as usize][k] += area * c[k];
            }
            weight[i as usize] += area;
        }
    }
    // Diagonalised: the principal curvatures and e1; the frames become (e1, e2).
    let mut principal = vec![[0.0f64; 2]; nodes];
    for i in 0..nodes {
        if weight[i] > 0.0 {
            let [ku, kuv, kv] = tensor[i].map(|c| c / weight[i]);
            let (u, v) = frame[i];
            let (kmax, kmin, e1) = diagonalize(ku, kuv, kv, u, v);
            principal[i] = [kmax, kmin];
            frame[i] = (e1, normal[i].cross(e1));
        }
    }

    // The derivatives: each triangle's fit from the change of its corners' tensors along its
    // edges, turned into the corners' principal frames.
    let mut dcurv = vec![[0.0f64; 4]; nodes];
    let mut dweight = vec![0.0f64; nodes];
    for (ids, areas) in &faces {
        let Some((t, b, edges)) = face_frame(ids, &point, &normal) else { continue };
        // Each corner's frame turned into the triangle's plane, and its tensor (diagonal in
        // its frame) in the triangle's frame, by the same rotation backwards.
        let turn = ids.map(|i| turned(frame[i as usize], (t, b)));
        let own: [[f64; 3]; 3] = std::array::from_fn(|j| {
            let [kmax, kmin] = principal[ids[j] as usize];
            let [u1, v1, u2, v2] = turn[j];
            tensor_in([kmax, 0.0, kmin], [u1, u2, v1, v2])
        });
        let mut w = [[0.0f64; 4]; 4];
        let mut m = [0.0f64; 4];
        for (j, e) in edges.iter().enumerate() {
            let (prev, next) = (own[(j + 2) % 3], own[(j + 1) % 3]);
            let d = [prev[0] - next[0], prev[1] - next[1], prev[2] - next[2]];
            let (u, v) = (e.dot(t), e.dot(b));
            w[0][0] += u * u;
            w[0][1] += u * v;
            w[3][3] += v * v;
            m[0] += u * d[0];
            m[1] += v * d[0] + 2.0 * u * d[1];
            m[2] += 2.0 * v * d[1] + u * d[2];
            m[3] += v * d[2];
        }
        w[1][1] = 2.0 * w[0][0] + w[3][3];
        w[1][2] = 2.0 * w[0][1];
        w[2][2] = w[0][0] + 2.0 * w[3][3];
        w[2][3] = w[0][1];
        (w[1][0], w[2][1], w[3][2]) = (w[0][1], w[1][2], w[2][3]);
        let Some(fit) = solve_spd(w, m) else { continue };
        for ((&i, &area), turn) in ids.iter().zip(areas).zip(turn) {
            if weight[i as usize] <= 0.0 {
                continue;
            }
            let c = derivative_in(fit, turn);
            for k in 0..4 {
                dcurv[i as usize][k] += area * c[k];
            }
            dweight[i as usize] += area;
        }
    }

    node_of
        .iter()
        .zip(positions)
        .map(|(&node, &p)| {
            let i = node as usize;
            let n = normal[i].as_vec3().normalize();
            let e1 = frame[i].0.as_vec3();
            let e1 =
                (e1 - n * e1.dot(n)).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
            let [kmax, kmin] = principal[i].map(|k| finite(k as f32));
            let c = if dweight[i] > 0.0 {
                dcurv[i].map(|c| finite((c / dweight[i]) as f32))
            } else {
                [0.0; 4]
            };
            VertexCurvature {
                position_kmax: [p[0], p[1], p[2], kmax],
                normal_kmin: [n.x, n.y, n.z, kmin],
                dir_max: [e1.x, e1.y, e1.z, 0.0],
                dcurv: c,
            }
        })
        .collect()
}

/// A vertex without curvature: its position, its normal renormalised (+z if it cannot be),
/// any direction perpendicular to it.
fn flat(p: [f32; 3], n: [f32; 3]) -> VertexCurvature {
    let n = Vec3::from(n).try_normalize().unwrap_or(Vec3::Z);
    let e1 = n.any_orthonormal_vector();
    VertexCurvature {
        position_kmax: [p[0], p[1], p[2], 0.0],
        normal_kmin: [n.x, n.y, n.z, 0.0],
        dir_max: [e1.x, e1.y, e1.z, 0.0],
        dcurv: [0.0; 4],
    }
}

/// `x`, or 0 when it is not finite.
fn finite(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// The mixed Voronoi areas of a triangle's corners (trimesh2's `compute_pointareas`), or
/// `None` when the triangle is degenerate.
fn corner_areas(x: [DVec3; 3]) -> Option<[f64; 3]> {
    // e[k] is the edge opposite corner k.
    let e = [x[2] - x[1], x[0] - x[2], x[1] - x[0]];
    let doubled = e[0].cross(e[1]).length();
    let l2 = e.map(DVec3::length_squared);
    let longest = l2[0].max(l2[1]).max(l2[2]);
    if !(doubled > DEGENERATE_RATIO * longest && doubled.is_finite()) {
        return None;
    }
    let area = 0.5 * doubled;
    let ew = [
        l2[0] * (l2[1] + l2[2] - l2[0]),
        l2[1] * (l2[2] + l2[0] - l2[1]),
        l2[2] * (l2[0] + l2[1] - l2[2]),
    ];
    // Obtuse at corner k (ew[k] ≤ 0): each other corner keeps the part of its Voronoi cell
    // inside the triangle (cut off by the perpendicular bisector of its edge to k, a right
    // triangle of area |e|² tan β / 8), k the rest.
    for k in 0..3 {
        if ew[k] <= 0.0 {
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let mut out = [0.0; 3];
            out[a] = -0.25 * l2[b] * area / e[k].dot(e[b]);
            out[b] = -0.25 * l2[a] * area / e[k].dot(e[a]);
            out[k] = area - out[a] - out[b];
            return Some(out);
        }
    }
    let scale = 0.5 * area / (ew[0] + ew[1] + ew[2]);
    Some(std::array::from_fn(|k| scale * (ew[(k + 1) % 3] + ew[(k + 2) % 3])))
}

/// A triangle's frame `(t, b)` in its plane, its normal `t × b` turned towards its corners'
/// normals, and its edges (the edge opposite each corner, from the next corner to the
/// previous), or `None` when the plane is undefined.
fn face_frame(
    ids: &[u32; 3],
    point: &[DVec3],
    normal: &[DVec3],
) -> Option<(DVec3, DVec3, [DVec3; 3])> {
    let x = ids.map(|i| point[i as usize]);
    let edges = [x[2] - x[1], x[0] - x[2], x[1] - x[0]];
    let mut n = edges[0].cross(edges[1]);
    let corners: DVec3 = ids.iter().map(|&i| normal[i as usize]).sum();
    if n.dot(corners) < 0.0 {
        n = -n;
    }
    let t = edges[0].try_normalize()?;
    let b = n.cross(t).try_normalize()?;
    Some((t, b, edges))
}

/// The frame `(u, v)` rotated about the line where its plane meets the plane of normal
/// `normal`, onto that plane (trimesh2's `rot_coord_sys`); turned over when the normals are
/// opposite (to rounding: the axis of the rotation is then undefined).
fn rotate_frame((u, v): (DVec3, DVec3), normal: DVec3) -> (DVec3, DVec3) {
    let old = u.cross(v);
    let ndot = old.dot(normal);
    if ndot <= -1.0 + 1e-12 {
        return (-u, -v);
    }
    let perp = normal - ndot * old;
    let dperp = (old + normal) / (1.0 + ndot);
    (u - dperp * u.dot(perp), v - dperp * v.dot(perp))
}

/// The frame `to` turned onto the plane of the frame `from` ([`rotate_frame`]), in `from`'s
/// coordinates: `[u1, v1, u2, v2]`, the turned first axis is `u1 · from.0 + v1 · from.1` and
/// the second `u2 · from.0 + v2 · from.1`. The matrix is orthogonal, and its transpose is
/// `from` turned onto `to`'s plane in `to`'s coordinates (the same rotation, backwards).
fn turned(to: (DVec3, DVec3), from: (DVec3, DVec3)) -> [f64; 4] {
    let (ru, rv) = rotate_frame(to, from.0.cross(from.1));
    [ru.dot(from.0), ru.dot(from.1), rv.dot(from.0), rv.dot(from.1)]
}

/// A symmetric tensor `c = (k_uu, k_uv, k_vv)` in a turned frame, whose axes are `[u1, v1, u2,
/// v2]` in the coordinates of the frame `c` is given in ([`turned`]; trimesh2's `proj_curv`).
fn tensor_in(c: [f64; 3], [u1, v1, u2, v2]: [f64; 4]) -> [f64; 3] {
    [
        c[0] * u1 * u1 + c[1] * 2.0 * u1 * v1 + c[2] * v1 * v1,
        c[0] * u1 * u2 + c[1] * (u1 * v2 + u2 * v1) + c[2] * v1 * v2,
        c[0] * u2 * u2 + c[1] * 2.0 * u2 * v2 + c[2] * v2 * v2,
    ]
}

/// A derivative tensor `c = (C_111, C_112, C_122, C_222)` in a turned frame, whose axes are
/// `[u1, v1, u2, v2]` in the coordinates of the frame `c` is given in ([`turned`]; trimesh2's
/// `proj_dcurv`).
fn derivative_in(c: [f64; 4], [u1, v1, u2, v2]: [f64; 4]) -> [f64; 4] {
    [
        c[0] * u1 * u1 * u1
            + c[1] * 3.0 * u1 * u1 * v1
            + c[2] * 3.0 * u1 * v1 * v1
            + c[3] * v1 * v1 * v1,
        c[0] * u1 * u1 * u2
            + c[1] * (u1 * u1 * v2 + 2.0 * u2 * u1 * v1)
            + c[2] * (u2 * v1 * v1 + 2.0 * u1 * v1 * v2)
            + c[3] * v1 * v1 * v2,
        c[0] * u1 * u2 * u2
            + c[1] * (u2 * u2 * v1 + 2.0 * u1 * u2 * v2)
            + c[2] * (u1 * v2 * v2 + 2.0 * u2 * v2 * v1)
            + c[3] * v1 * v2 * v2,
        c[0] * u2 * u2 * u2
            + c[1] * 3.0 * u2 * u2 * v2
            + c[2] * 3.0 * u2 * v2 * v2
            + c[3] * v2 * v2 * v2,
    ]
}

/// The eigenvalues of the symmetric tensor `(ku, kuv, kv)` in the frame `(u, v)`, larger
/// first, and the unit direction of the larger, by one Jacobi rotation.
fn diagonalize(ku: f64, kuv: f64, kv: f64, u: DVec3, v: DVec3) -> (f64, f64, DVec3) {
    let (mut c, mut s, mut tt) = (1.0, 0.0, 0.0);
    if kuv != 0.0 {
        let h = 0.5 * (kv - ku) / kuv;
        tt = if h < 0.0 {
            1.0 / (h - (1.0 + h * h).sqrt())
        } else {
            1.0 / (h + (1.0 + h * h).sqrt())
        };
        c = 1.0 / (1.0 + tt * tt).sqrt();
        s = tt * c;
    }
    let (k1, k2) = (ku - tt * kuv, kv + tt * kuv);
    if k1 >= k2 {
        (k1, k2, (c * u - s * v).normalize())
    } else {
        (k2, k1, (s * u + c * v).normalize())
    }
}

/// The solution of `a x = b` for a symmetric positive definite `a` by an LDLᵀ factorisation,
/// or `None` when `a` is not (to working precision): a degenerate fit.
fn solve_spd<const N: usize>(mut a: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    let scale = (0..N).map(|i| a[i][i]).fold(0.0, f64::max);
    let mut d = [0.0f64; N];
    for i in 0..N {
        let mut sum = a[i][i];
        for k in 0..i {
            sum -= a[i][k] * a[i][k] * d[k];
        }
        if sum.partial_cmp(&(1e-12 * scale)) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        d[i] = sum;
        for j in i + 1..N {
            let mut sum = a[j][i];
            for k in 0..i {
                sum -= a[j][k] * a[i][k] * d[k];
            }
            a[j][i] = sum / d[i];
        }
    }
    let mut x = b;
    for i in 0..N {
        for k in 0..i {
            x[i] -= a[i][k] * x[k];
        }
    }
    for i in 0..N {
        x[i] /= d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            x[i] -= a[k][i] * x[k];
        }
    }
    x.iter().all(|x| x.is_finite()).then_some(x)
}

/// One segment of an interior line across a triangle: its ends on the triangle's edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// One end.
    pub a: [f32; 3],
    /// The other end.
    pub b: [f32; 3],
    /// The line's strength at each end, scale-free, on the same scale as the threshold that
    /// kept it.
    pub strength: [f32; 2],
    /// The triangle (index of its first index / 3) the segment crosses.
    pub triangle: u32,
}

/// Which crest [`crest_segments`] finds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crest {
    /// Where `k_max` is largest across the line: the surface's convex crests.
    Ridge,
    /// Where `−k_min` is largest across the line: the ridges of the surface turned inside out,
    /// its concave folds.
    Valley,
}

impl Crest {
    /// The field the crest is a ridge of at a vertex: its curvature `k`, direction `e` and
    /// derivative `dk = ∇k · e`, scale-free.
    fn field(self, c: &VertexCurvature) -> (f32, Vec3, f32) {
        let e1 = Vec3::from_slice(&c.dir_max[..3]);
        match self {
            Crest::Ridge => (c.position_kmax[3], e1, c.dcurv[0]),
            Crest::Valley => {
                let n = Vec3::from_slice(&c.normal_kmin[..3]);
                (-c.normal_kmin[3], n.cross(e1), -c.dcurv[3])
            }
        }
    }
}

/// The ridges or valleys (see the [module docs](self)) of the mesh of `positions` (those the
/// `curvature` was computed on) and `indices`: per triangle whose three corners have a positive
/// `k` of the crest's field, the segment between the zero crossings of its derivative on two
/// edges (rtsc's three segments to the centroid where all three edges cross), each crossing a
/// maximum of `k` and sharp by [`CREST_SHARPNESS`]. A segment's strength at each end is `k`
/// there (scale-free, `k · D`); it is kept when the larger is at least `threshold`. Triangles
/// with an index beyond `positions` or `curvature` are skipped.
pub fn crest_segments(
    positions: &[[f32; 3]],
    curvature: &[VertexCurvature],
    indices: &[u32],
    crest: Crest,
    threshold: f32,
) -> Vec<Segment> {
    crests_with(positions, curvature, indices, crest, threshold, CREST_SHARPNESS)
}

/// [`crest_segments`] with the sharpness guard's constant given.
fn crests_with(
    positions: &[[f32; 3]],
    curvature: &[VertexCurvature],
    indices: &[u32],
    crest: Crest,
    threshold: f32,
    sharpness: f32,
) -> Vec<Segment> {
    let n = positions.len().min(curvature.len());
    let positions = &positions[..n];
    // The guard compares a derivative of C · D² over a length with (k · D)³: the length is
    // wanted in units of D too.
    let diagonal = Bounds::of_points(positions.iter().map(|&p| Vec3::from(p)))
        .map_or(0.0, |b| (b.max.as_dvec3() - b.min.as_dvec3()).length());
    if !(diagonal > 0.0 && diagonal.is_finite()) {
        return Vec::new();
    }
    let per_length = (1.0 / diagonal) as f32;
    let field: Vec<(f32, Vec3, f32)> = curvature[..n].iter().map(|c| crest.field(c)).collect();
    let mut out = Vec::new();
    for (triangle, tri) in indices.chunks_exact(3).enumerate() {
        let ids = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        if ids.iter().any(|&i| i >= n) || ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0] {
            continue;
        }
        let f = ids.map(|i| field[i]);
        if !f.iter().all(|&(k, _, _)| k > 0.0) {
            continue;
        }
        let p = ids.map(|i| Vec3::from(positions[i]));
        // Where the curvature increases, at each corner.
        let t = f.map(|(_, e, dk)| e * dk);
        // The crossing on the edge from corner i to corner j: its point and strength.
        let crossing = |i: usize, j: usize| -> Option<(Vec3, f32)> {
            let d = p[j] - p[i];
            let zero = t[i].dot(t[j]) <= 0.0;
            let maximum = t[i].dot(d) >= 0.0 || t[j].dot(d) <= 0.0;
            let (ki, kj) = (f[i].0, f[j].0);
            let (di, dj) = (f[i].2.abs(), f[j].2.abs());
            let mean = 0.5 * (ki + kj);
            let sharp = di + dj >= sharpness * mean * mean * mean * d.length() * per_length;
            if !(zero && maximum && sharp) {
                return None;
            }
            let w = if di + dj > 0.0 { di / (di + dj) } else { 0.5 };
            Some((p[i] + w * d, ki + w * (kj - ki)))
        };
        // Edge k is opposite corner k.
        let cross = [crossing(1, 2), crossing(2, 0), crossing(0, 1)];
        let mut push = |(a, sa): (Vec3, f32), (b, sb): (Vec3, f32)| {
            if sa.max(sb) >= threshold {
                out.push(Segment {
                    a: a.to_array(),
                    b: b.to_array(),
                    strength: [sa, sb],
                    triangle: triangle as u32,
                });
            }
        };
        match cross {
            [None, Some(a), Some(b)] | [Some(a), None, Some(b)] | [Some(a), Some(b), None] => {
                push(a, b)
            }
            [Some(a), Some(b), Some(c)] => {
                // All three edges cross: rtsc joins each crossing to the centroid.
                let centre = ((p[0] + p[1] + p[2]) / 3.0, (f[0].0 + f[1].0 + f[2].0) / 3.0);
                for end in [a, b, c] {
                    push(end, centre);
                }
            }
            _ => {}
        }
    }
    out
}

/// Where the eye is: a point (perspective), or the unit direction towards it (parallel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye {
    /// The eye's position.
    Point([f32; 3]),
    /// The unit direction from the scene towards the eye.
    Direction([f32; 3]),
}

/// The view-dependent values of one vertex: (n·v, κ_r sin²θ, the test's numerator, its
/// denominator). `v` is the unit direction to the eye, `θ` its angle to the normal, `κ_r` the
/// normal curvature along its projection onto the tangent plane; the test (DeCarlo et al.
/// 2004) is the derivative of `κ_r` along that projection times `sinθ / cosθ`, its numerator
/// `C(w, w, w) / sin²θ − 2 (n·v) τ_r²` over `n·v` (`w` the projection, `τ_r` the geodesic
/// torsion along it times `sin²θ`), all scale-free as the curvature is. Plain `f32`, as
/// `glsl/interior_cull.comp` computes it; a vertex at the eye gives zeros.
pub fn radial(vertex: &VertexCurvature, eye: Eye) -> [f32; 4] {
    let p = Vec3::from_slice(&vertex.position_kmax[..3]);
    let n = Vec3::from_slice(&vertex.normal_kmin[..3]);
    let e1 = Vec3::from_slice(&vertex.dir_max[..3]);
    let e2 = n.cross(e1);
    let (k_max, k_min) = (vertex.position_kmax[3], vertex.normal_kmin[3]);
    let [c111, c112, c122, c222] = vertex.dcurv;
    let v = match eye {
        Eye::Point(eye) => (Vec3::from(eye) - p).normalize_or_zero(),
        Eye::Direction(d) => Vec3::from(d),
    };
    let ndotv = n.dot(v);
    let (u, w) = (v.dot(e1), v.dot(e2));
    let (u2, w2) = (u * u, w * w);
    let kr = k_max * u2 + k_min * w2;
    let mut num = 0.0;
    if u2 + w2 >= 1e-12 {
        let csc2 = 1.0 / (u2 + w2);
        num = u2 * (u * c111 + 3.0 * w * c112) + w2 * (3.0 * u * c122 + w * c222);
        num *= csc2;
        let tr = (k_min - k_max) * u * w * csc2;
        num -= 2.0 * ndotv * tr * tr;
    }
    [ndotv, kr, num, ndotv]
}

/// The suggestive contours of the mesh of `curvature` (its vertices' positions) and `indices`
/// seen from `eye`: per triangle whose three corners face the eye (`n·v > 0`), the segment
/// between the zero crossings of `κ_r sin²θ` on two of its edges ([`radial`]); at each end the
/// strength is the test's numerator over its denominator, each interpolated along the edge as
/// the crossing is (0 where the denominator is not positive). A segment is kept when its larger
/// strength is at least `threshold`. Triangles with an index beyond `curvature` are skipped.
pub fn suggestive_segments(
    curvature: &[VertexCurvature],
    indices: &[u32],
    eye: Eye,
    threshold: f32,
) -> Vec<Segment> {
    let view: Vec<[f32; 4]> = curvature.iter().map(|c| radial(c, eye)).collect();
    let mut out = Vec::new();
    for (triangle, tri) in indices.chunks_exact(3).enumerate() {
        let ids = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        if ids.iter().any(|&i| i >= curvature.len()) {
            continue;
        }
        let r = ids.map(|i| view[i]);
        if !r.iter().all(|r| r[0] > 0.0) {
            continue;
        }
        let p = ids.map(|i| Vec3::from_slice(&curvature[i].position_kmax[..3]));
        let mut ends = [(Vec3::ZERO, 0.0f32); 3];
        let mut crossings = 0;
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let (ki, kj) = (r[i][1], r[j][1]);
            if ki * kj < 0.0 {
                let w = ki / (ki - kj);
                let num = r[i][2] + w * (r[j][2] - r[i][2]);
                let den = r[i][3] + w * (r[j][3] - r[i][3]);
                let strength = if den > 0.0 { num / den } else { 0.0 };
                ends[crossings] = (p[i] + w * (p[j] - p[i]), strength);
                crossings += 1;
            }
        }
        if crossings == 2 && ends[0].1.max(ends[1].1) >= threshold {
            out.push(Segment {
                a: ends[0].0.to_array(),
                b: ends[1].0.to_array(),
                strength: [ends[0].1, ends[1].1],
                triangle: triangle as u32,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    use crate::scene::geometry::FxMap;

    /// A mesh for the tests: positions, normals (the surface's own, unit) and triangles.
    #[derive(Clone, Debug, Default)]
    struct Surface {
        positions: Vec<[f32; 3]>,
        normals: Vec<[f32; 3]>,
        indices: Vec<u32>,
    }

    impl Surface {
        fn curvatures(&self) -> Vec<VertexCurvature> {
            curvatures(&self.positions, &self.normals, &self.indices)
        }

        fn triangles(&self) -> usize {
            self.indices.len() / 3
        }

        fn diagonal(&self) -> f64 {
            let b = Bounds::of_points(self.positions.iter().map(|&p| Vec3::from(p))).unwrap();
            (b.max.as_dvec3() - b.min.as_dvec3()).length()
        }
    }

    /// How a grid's parameter closes.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    enum Wrap {
        /// It does not: the surface has a border there.
        Open,
        /// Its last column is its first: the same vertices.
        Welded,
        /// Its last column repeats its first bit for bit, as a uv seam does.
        Split,
    }

    /// A `nu` × `nv` grid over (u, v) ∈ [0, 1]² of the surface `at(u, v)` = (position, normal),
    /// each quad cut along one diagonal.
    fn grid(nu: u32, nv: u32, wrap: [Wrap; 2], at: impl Fn(f64, f64) -> (DVec3, DVec3)) -> Surface {
        let cols = if wrap[0] == Wrap::Welded { nu } else { nu + 1 };
        let rows = if wrap[1] == Wrap::Welded { nv } else { nv + 1 };
        let mut s = Surface::default();
        for j in 0..rows {
            for i in 0..cols {
                let i = if wrap[0] == Wrap::Split && i == nu { 0 } else { i };
                let j = if wrap[1] == Wrap::Split && j == nv { 0 } else { j };
                let (p, n) = at(f64::from(i) / f64::from(nu), f64::from(j) / f64::from(nv));
                s.positions.push(p.as_vec3().to_array());
                s.normals.push(n.normalize().as_vec3().to_array());
            }
        }
        let index = |i: u32, j: u32| (j % rows) * cols + i % cols;
        for j in 0..nv {
            for i in 0..nu {
                let (a, b, c, d) =
                    (index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1));
                s.indices.extend([a, b, c, a, c, d]);
            }
        }
        s
    }

    /// (sin θ, cos θ) for θ = π v, exact at the poles (so that a pole's row welds).
    fn polar(v: f64) -> (f64, f64) {
        match v {
            0.0 => (0.0, 1.0),
            1.0 => (0.0, -1.0),
            _ => (PI * v).sin_cos(),
        }
    }

    /// A star-shaped surface of revolution about z, its radius `r(θ)` = (r, dr/dθ) at the
    /// polar angle θ from +z, `nu` around and `nv` from pole to pole, analytic normals.
    fn revolution(nu: u32, nv: u32, seam: Wrap, r: impl Fn(f64) -> (f64, f64)) -> Surface {
        grid(nu, nv, [seam, Wrap::Open], |u, v| {
            let (s, c) = polar(v);
            let (sp, cp) = (TAU * u).sin_cos();
            let dir = DVec3::new(s * cp, s * sp, c);
            let (radius, slope) = r(PI * v);
            let normal =
                if s == 0.0 { dir } else { radius * dir - slope * DVec3::new(c * cp, c * sp, -s) };
            (radius * dir, normal)
        })
    }

    fn sphere(radius: f64, nu: u32, nv: u32) -> Surface {
        revolution(nu, nv, Wrap::Welded, |_| (radius, 0.0))
    }

    /// The unit sphere with a smooth bump around +z.
    const BUMP: (f64, f64) = (0.25, 0.3);

    fn bump(theta: f64) -> (f64, f64) {
        let (a, s) = BUMP;
        let g = (-theta * theta / (s * s)).exp();
        (1.0 + a * g, -2.0 * a * theta / (s * s) * g)
    }

    const TORUS: (f64, f64) = (1.0, 0.3);

    fn torus(nu: u32, nv: u32) -> Surface {
        let (big, small) = TORUS;
        grid(nu, nv, [Wrap::Welded, Wrap::Welded], |u, v| {
            let (st, ct) = (TAU * u).sin_cos();
            let (sp, cp) = (TAU * v).sin_cos();
            let n = DVec3::new(cp * ct, cp * st, sp);
            (DVec3::new(big * ct, big * st, 0.0) + small * n, n)
        })
    }

    /// The crest ring's profile z(ρ) = h exp(−(ρ − ρ0)² / σ²): (h, ρ0, σ), over ρ in [0, 2].
    const RING: (f64, f64, f64) = (0.2, 1.0, 0.25);

    /// (z, z', z'') of the crest ring's profile.
    fn ring_profile(rho: f64) -> (f64, f64, f64) {
        gaussian(rho - RING.1)
    }

    /// (z, z', z'') of h exp(−x² / σ²), with the crest ring's h and σ.
    fn gaussian(x: f64) -> (f64, f64, f64) {
        let (h, _, sigma) = RING;
        let s2 = sigma * sigma;
        let z = h * (-x * x / s2).exp();
        (z, -2.0 * x / s2 * z, (4.0 * x * x / (s2 * s2) - 2.0 / s2) * z)
    }

    /// The crest ring over a polar grid of the disc of radius 2: `nu` around, `nv` out.
    fn crest_ring(nu: u32, nv: u32) -> Surface {
        disc(nu, nv, ring_profile)
    }

    /// The surface of revolution z(ρ) of `profile` (z, z', z'') over a polar grid of the disc
    /// of radius 2, analytic normals (upwards).
    fn disc(nu: u32, nv: u32, profile: impl Fn(f64) -> (f64, f64, f64)) -> Surface {
        grid(nu, nv, [Wrap::Welded, Wrap::Open], |u, v| {
            let rho = 2.0 * v;
            let (z, dz, _) = profile(rho);
            if v == 0.0 {
                return (DVec3::new(0.0, 0.0, z), DVec3::Z);
            }
            let (sp, cp) = (TAU * u).sin_cos();
            (DVec3::new(rho * cp, rho * sp, z), DVec3::new(-dz * cp, -dz * sp, 1.0))
        })
    }

    /// The radial curvature −z''/(1 + z'²)^1.5 of a profile (convex positive, the normals up).
    fn radial_of(profile: impl Fn(f64) -> (f64, f64, f64), rho: f64) -> f64 {
        let (_, dz, ddz) = profile(rho);
        -ddz / (1.0 + dz * dz).powf(1.5)
    }

    fn k_max(c: &VertexCurvature) -> f64 {
        f64::from(c.position_kmax[3])
    }

    fn k_min(c: &VertexCurvature) -> f64 {
        f64::from(c.normal_kmin[3])
    }

    #[test]
    fn a_vertex_curvature_is_64_bytes() {
        assert_eq!(std::mem::size_of::<VertexCurvature>(), 64);
    }

    #[test]
    fn a_sphere_has_its_radius_everywhere_at_any_size() {
        for radius in [0.5, 50.0] {
            let mesh = sphere(radius, 120, 60);
            let expected = mesh.diagonal() / radius;
            let (mut worst_k, mut worst_c) = (0.0f64, 0.0f64);
            for c in mesh.curvatures() {
                worst_k = worst_k.max((k_max(&c) / expected - 1.0).abs());
                worst_k = worst_k.max((k_min(&c) / expected - 1.0).abs());
                worst_c = c.dcurv.iter().fold(worst_c, |w, &x| w.max(f64::from(x).abs()));
            }
            assert!(worst_k < 0.03, "r = {radius}: k off by {worst_k}");
            assert!(worst_c < 0.05 * expected * expected, "r = {radius}: |C| up to {worst_c}");
        }
    }

    #[test]
    fn a_cylinder_curves_around_its_axis_only() {
        let (radius, height) = (0.5, 2.0);
        let mesh = grid(96, 40, [Wrap::Welded, Wrap::Open], |u, v| {
            let (s, c) = (TAU * u).sin_cos();
            (DVec3::new(radius * c, radius * s, height * v), DVec3::new(c, s, 0.0))
        });
        let expected = mesh.diagonal() / radius;
        let (mut worst_max, mut worst_min, mut worst_dir) = (0.0f64, 0.0f64, 0.0f32);
        for c in mesh.curvatures() {
            worst_max = worst_max.max((k_max(&c) / expected - 1.0).abs());
            worst_min = worst_min.max((k_min(&c) / expected).abs());
            worst_dir = worst_dir.max(c.dir_max[2].abs());
        }
        assert!(worst_max < 0.03, "k_max off by {worst_max}");
        assert!(worst_min < 0.03, "k_min up to {worst_min} of k_max");
        assert!(worst_dir < 0.01, "dir_max along the axis by {worst_dir}");
    }

    /// `mesh` with its normals estimated from its triangles (area-weighted over each position's,
    /// turned to the side of the surface's own), as a mesh without normals would have them.
    fn estimated_normals(mesh: &Surface) -> Surface {
        let mut sum: FxMap<[u32; 3], DVec3> = FxMap::default();
        let key = |p: [f32; 3]| p.map(|c| (c + 0.0).to_bits());
        for t in mesh.indices.chunks_exact(3) {
            let x = [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.positions[i as usize]).as_dvec3());
            let n = (x[1] - x[0]).cross(x[2] - x[0]);
            for &i in t {
                *sum.entry(key(mesh.positions[i as usize])).or_default() += n;
            }
        }
        let mut out = mesh.clone();
        for (n, p) in out.normals.iter_mut().zip(&mesh.positions) {
            let s = sum[&key(*p)].normalize_or_zero().as_vec3();
            *n = if s.dot(Vec3::from(*n)) < 0.0 { -s } else { s }.to_array();
        }
        out
    }

    #[test]
    fn a_torus_has_its_two_curvatures_and_no_crests() {
        let (big, small) = TORUS;
        let mesh = torus(200, 60);
        let d = mesh.diagonal();
        let curvature = mesh.curvatures();
        let (mut worst_max, mut worst_min) = (0.0f64, 0.0f64);
        for c in &curvature {
            let p = Vec3::from_slice(&c.position_kmax[..3]).as_dvec3();
            let cos = (DVec3::new(p.x, p.y, 0.0).length() - big) / small;
            let kmin = cos / (big + small * cos) * d;
            worst_max = worst_max.max((k_max(c) / (d / small) - 1.0).abs());
            worst_min = worst_min.max((k_min(c) - kmin).abs() / (d / big));
        }
        assert!(worst_max < 0.03, "k_max off by {worst_max}");
        assert!(worst_min < 0.03, "k_min off by {worst_min} of 1/R");
        // k_max is constant along its own direction (around the tube), k_min along its own
        // (around the axis): no crests, with the surface's normals or with normals estimated
        // from the triangles, though without the guard the rounding draws hundreds (k · D is
        // 12.4 on the tube, −k_min · D up to 5.3 inside, so the threshold keeps them all).
        let estimated = estimated_normals(&mesh);
        for mesh in [mesh, estimated] {
            let curvature = mesh.curvatures();
            for crest in [Crest::Ridge, Crest::Valley] {
                let find = |guard| {
                    crests_with(&mesh.positions, &curvature, &mesh.indices, crest, 1.0, guard)
                };
                let (guarded, unguarded) = (find(CREST_SHARPNESS).len(), find(0.0).len());
                assert!(
                    guarded == 0 && unguarded > 50,
                    "{crest:?}: {guarded}, {unguarded} unguarded"
                );
            }
        }
    }

    /// Where `f` is smallest on [from, to] (sampled at 10⁵ points).
    fn lowest(f: impl Fn(f64) -> f64, from: f64, to: f64) -> f64 {
        (0..=100_000)
            .map(|i| from + (to - from) * f64::from(i) / 100_000.0)
            .min_by(|&a, &b| f(a).total_cmp(&f(b)))
            .unwrap()
    }

    /// The radii where the crest ring's radial curvature is most negative, inside and outside
    /// the crest.
    fn ring_valleys() -> [f64; 2] {
        let radial = |rho| radial_of(ring_profile, rho);
        [lowest(radial, 0.0, RING.1), lowest(radial, RING.1, 2.0)]
    }

    fn rho(p: [f32; 3]) -> f64 {
        f64::from(p[0]).hypot(f64::from(p[1]))
    }

    fn length(segments: &[Segment]) -> f64 {
        segments.iter().map(|s| Vec3::from(s.a).distance(Vec3::from(s.b)) as f64).sum()
    }

    #[test]
    fn a_crest_ring_has_its_ridge_on_the_crest_and_its_valleys_at_its_feet() {
        // The crest's k_max · D is about 36, each foot's −k_min · D about 12; elsewhere the
        // ring's curvatures stay below 4 (its flanks turn around the axis gently), so the
        // thresholds keep the crest and the feet, each at about a third to a half of its own
        // strength.
        let (nu, nv) = (256, 100);
        let tolerance = 2.0 * 2.0 / f64::from(nv);
        let mesh = crest_ring(nu, nv);
        let curvature = mesh.curvatures();
        let find = |crest, threshold| {
            crest_segments(&mesh.positions, &curvature, &mesh.indices, crest, threshold)
        };
        let ridges = find(Crest::Ridge, 10.0);
        let off = ridges.iter().flat_map(|s| [s.a, s.b]).map(|p| (rho(p) - RING.1).abs());
        let worst = off.fold(0.0, f64::max);
        assert!(worst < tolerance, "a ridge end {worst} from the crest");
        let expected = TAU * RING.1;
        assert!(
            (length(&ridges) / expected - 1.0).abs() < 0.05,
            "ridge length {}",
            length(&ridges)
        );

        let feet = ring_valleys();
        let valleys = find(Crest::Valley, 6.0);
        for end in valleys.iter().flat_map(|s| [s.a, s.b]) {
            let off = feet.map(|r| (rho(end) - r).abs());
            assert!(
                off[0].min(off[1]) < tolerance,
                "a valley end at ρ = {}, feet {feet:?}",
                rho(end)
            );
        }
        for (k, foot) in feet.iter().enumerate() {
            let ring: Vec<Segment> =
                valleys.iter().copied().filter(|s| (rho(s.a) < RING.1) == (k == 0)).collect();
            let expected = TAU * foot;
            assert!(
                (length(&ring) / expected - 1.0).abs() < 0.05,
                "valley at {foot}: {}",
                length(&ring)
            );
        }
    }

    #[test]
    fn a_ridge_is_a_maximum_not_the_trough_between_two() {
        // Two crests 0.3 apart (1.2 σ): the radial curvature has a maximum near each and a
        // positive minimum between them (k · D about 14 there, 17 at the maxima), which
        // rtsc's test of the extremum's kind must not draw.
        let profile = |rho: f64| {
            let (a, b) = (gaussian(rho - 0.85), gaussian(rho - 1.15));
            (a.0 + b.0, a.1 + b.1, a.2 + b.2)
        };
        let (nu, nv) = (256, 100);
        let tolerance = 2.0 * 2.0 / f64::from(nv);
        let crests =
            [0.7, 1.0, 1.3].windows(2).map(|w| lowest(|r| -radial_of(profile, r), w[0], w[1]));
        let crests: Vec<f64> = crests.collect();
        let mesh = disc(nu, nv, profile);
        let curvature = mesh.curvatures();
        let ridges = crest_segments(&mesh.positions, &curvature, &mesh.indices, Crest::Ridge, 10.0);
        let mut mean = 0.0;
        for end in ridges.iter().flat_map(|s| [s.a, s.b]) {
            let off = crests.iter().map(|r| (rho(end) - r).abs()).fold(f64::MAX, f64::min);
            assert!(off < tolerance, "a ridge end at ρ = {}, crests {crests:?}", rho(end));
            mean += off / (2 * ridges.len()) as f64;
        }
        // The crossings interpolated along the edges, not at their middles.
        assert!(mean < 0.1 * tolerance, "the ridge ends {mean} from the crests on average");
        for foot in &crests {
            let ring: Vec<Segment> =
                ridges.iter().copied().filter(|s| (rho(s.a) - foot).abs() < tolerance).collect();
            assert!(
                (length(&ring) / (TAU * foot) - 1.0).abs() < 0.05,
                "crest {foot}: {}",
                length(&ring)
            );
        }
    }

    /// The bumped sphere's meridian and parallel curvatures at the polar angle θ (> 0), and
    /// its meridian's unit tangent (towards growing θ) in (ρ, z).
    fn bump_curvatures(theta: f64) -> (f64, f64, f64, f64) {
        let (a, s) = BUMP;
        let g = (-theta * theta / (s * s)).exp();
        let r = 1.0 + a * g;
        let dr = -2.0 * a * theta / (s * s) * g;
        let ddr = a * g * (4.0 * theta * theta / (s * s * s * s) - 2.0 / (s * s));
        let (st, ct) = theta.sin_cos();
        let (drho, dz) = (dr * st + r * ct, dr * ct - r * st);
        let (ddrho, ddz) = (ddr * st + 2.0 * dr * ct - r * st, ddr * ct - 2.0 * dr * st - r * ct);
        let speed = (drho * drho + dz * dz).sqrt();
        let meridian = -(drho * ddz - dz * ddrho) / speed.powi(3);
        let parallel = -dz / (r * st * speed);
        (meridian, parallel, drho / speed, dz / speed)
    }

    /// κ_r sin²θ of the analytic bumped sphere at the polar angles (θ, φ), seen along `view`.
    fn bump_radial(theta: f64, phi: f64, view: DVec3) -> f64 {
        let (meridian, parallel, drho, dz) = bump_curvatures(theta);
        let (sp, cp) = phi.sin_cos();
        let along = DVec3::new(drho * cp, drho * sp, dz);
        let around = DVec3::new(-sp, cp, 0.0);
        meridian * view.dot(along).powi(2) + parallel * view.dot(around).powi(2)
    }

    /// The analytic bumped sphere at the polar angles (θ, φ): its point, unit normal, meridian
    /// direction (towards growing θ) and parallel direction, its meridian and parallel
    /// curvatures and their derivatives along the meridian (per length).
    fn bump_point(theta: f64, phi: f64) -> ([DVec3; 4], [f64; 2], [f64; 2]) {
        let (meridian, parallel, drho, dz) = bump_curvatures(theta);
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let p = bump(theta).0 * DVec3::new(st * cp, st * sp, ct);
        let along = DVec3::new(drho * cp, drho * sp, dz);
        let around = DVec3::new(-sp, cp, 0.0);
        let n = DVec3::new(-dz * cp, -dz * sp, drho);
        let h = 1e-5;
        let (a, b) = (bump_curvatures(theta + h), bump_curvatures(theta - h));
        let (r, dr) = bump(theta);
        let per_length = 1.0 / (2.0 * h * (r * r + dr * dr).sqrt());
        let dk = [(a.0 - b.0) * per_length, (a.1 - b.1) * per_length];
        ([p, n, along, around], [meridian, parallel], dk)
    }

    /// The bumped sphere's analytic curvature at (θ, φ), as [`curvatures`] would give it on a
    /// surface of diagonal 1. In the principal frame of a surface of revolution, e_m the
    /// meridian and e_p the parallel: C(e_m, e_m, e_m) = dk_m/ds, C(e_m, e_p, e_p) = dk_p/ds
    /// (Codazzi), and the components odd in e_p vanish by symmetry.
    fn bump_vertex(theta: f64, phi: f64) -> VertexCurvature {
        let ([p, n, along, around], [km, kp], [dkm, dkp]) = bump_point(theta, phi);
        let (e1, kmax, kmin, c) = if km >= kp {
            (along, km, kp, [dkm, 0.0, dkp, 0.0])
        } else {
            let sign = n.cross(around).dot(along);
            (around, kp, km, [0.0, sign * dkp, 0.0, sign * dkm])
        };
        let (p, n, e1) = (p.as_vec3(), n.as_vec3(), e1.as_vec3());
        VertexCurvature {
            position_kmax: [p.x, p.y, p.z, kmax as f32],
            normal_kmin: [n.x, n.y, n.z, kmin as f32],
            dir_max: [e1.x, e1.y, e1.z, 0.0],
            dcurv: c.map(|c| c as f32),
        }
    }

    /// The cubic form C(x, x, x) of a vertex's derivative tensor (free of its frame).
    fn cubic(c: &VertexCurvature, x: DVec3) -> f64 {
        let e1 = Vec3::from_slice(&c.dir_max[..3]).as_dvec3();
        let n = Vec3::from_slice(&c.normal_kmin[..3]).as_dvec3();
        let (u, w) = (x.dot(e1), x.dot(n.cross(e1)));
        let [c111, c112, c122, c222] = c.dcurv.map(f64::from);
        u * u * u * c111 + 3.0 * u * u * w * c112 + 3.0 * u * w * w * c122 + w * w * w * c222
    }

    #[test]
    fn derivatives_match_a_surface_of_revolution() {
        // Compared as cubic forms in four directions (which fix all four components), so
        // that the frame, ill-defined where k_m = k_p, does not matter. The estimate converges
        // at about second order (the largest error 14 %, 5 %, 1.3 % of the largest |C| at
        // 128 × 64, 256 × 128, 512 × 256), worst beside the poles' slivers.
        let (nu, nv) = (256, 128);
        let mesh = revolution(nu, nv, Wrap::Welded, bump);
        let d = mesh.diagonal();
        let estimated = mesh.curvatures();
        let (mut worst_c, mut worst_k, mut scale_c, mut scale_k) = (0.0f64, 0.0f64, 0.0, 0.0);
        for (j, row) in estimated.chunks(nu as usize).enumerate() {
            let theta = PI * j as f64 / f64::from(nv);
            for (i, c) in row.iter().enumerate().filter(|_| theta > 0.0 && theta < PI) {
                let phi = TAU * i as f64 / f64::from(nu);
                let exact = bump_vertex(theta, phi);
                let ([_, _, along, around], k, _) = bump_point(theta, phi);
                let half = std::f64::consts::FRAC_1_SQRT_2;
                for x in [along, around, (along + around) * half, (along - around) * half] {
                    let (estimate, exact) = (cubic(c, x), cubic(&exact, x) * d * d);
                    scale_c = exact.abs().max(scale_c);
                    worst_c = (estimate - exact).abs().max(worst_c);
                }
                let (kmax, kmin) = (k[0].max(k[1]) * d, k[0].min(k[1]) * d);
                scale_k = kmax.abs().max(kmin.abs()).max(scale_k);
                worst_k = (k_max(c) - kmax).abs().max((k_min(c) - kmin).abs()).max(worst_k);
            }
        }
        assert!(worst_c < 0.08 * scale_c, "C off by {worst_c} of {scale_c}");
        assert!(worst_k < 0.02 * scale_k, "k off by {worst_k} of {scale_k}");
    }

    #[test]
    fn radial_gives_the_derivative_of_the_radial_curvature() {
        // On the analytic bumped sphere, seen along +x: the test's value is D_w κ_r · tan θ,
        // D_w κ_r measured by central differences of κ_r along the view's projection w (which
        // turns as the normal does: the torsion term).
        let view = DVec3::X;
        let radial_curvature = |theta: f64, phi: f64| {
            let ([_, n, _, _], _, _) = bump_point(theta, phi);
            bump_radial(theta, phi, view) / (1.0 - n.dot(view).powi(2))
        };
        let at = |theta: f64, phi: f64| bump_point(theta, phi).0[0];
        for (theta, phi) in
            [(0.2, 0.1), (0.35, 0.3), (0.4, 0.5), (0.45, 0.2), (0.5, 0.8), (0.8, 0.3)]
        {
            let ([_, n, _, _], _, _) = bump_point(theta, phi);
            let w = (view - n * n.dot(view)).normalize();
            // The step in (θ, φ) that moves the point along w.
            let e = 1e-6;
            let dt = (at(theta + e, phi) - at(theta - e, phi)) / (2.0 * e);
            let dp = (at(theta, phi + e) - at(theta, phi - e)) / (2.0 * e);
            let (a11, a12, a22) = (dt.dot(dt), dt.dot(dp), dp.dot(dp));
            let (b1, b2) = (dt.dot(w), dp.dot(w));
            let det = a11 * a22 - a12 * a12;
            let (st, sp) = ((b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det);
            let h = 1e-4;
            let derivative = (radial_curvature(theta + h * st, phi + h * sp)
                - radial_curvature(theta - h * st, phi - h * sp))
                / (2.0 * h);
            let cos = n.dot(view);
            let expected = derivative * (1.0 - cos * cos).sqrt() / cos;
            let r = radial(&bump_vertex(theta, phi), Eye::Direction([1.0, 0.0, 0.0]));
            let strength = f64::from(r[2] / r[3]);
            assert!(
                (strength - expected).abs() < 1e-3 * expected.abs().max(1.0),
                "at θ {theta} φ {phi}: {strength} for D_w κ_r tan θ = {expected}"
            );
            // And κ_r sin²θ, n·v.
            assert!((f64::from(r[1]) - bump_radial(theta, phi, view)).abs() < 1e-5);
            assert!((f64::from(r[0]) - cos).abs() < 1e-6);
        }
    }

    #[test]
    fn suggestive_contours_lie_on_a_bumps_concave_flank() {
        let (nu, nv) = (256, 128);
        let (d_theta, d_phi) = (PI / f64::from(nv), TAU / f64::from(nu));
        let mesh = revolution(nu, nv, Wrap::Welded, bump);
        let curvature = mesh.curvatures();
        let view = DVec3::X;
        let eye = Eye::Direction([1.0, 0.0, 0.0]);
        // The flank where the meridian curves the concave way, between the bump's inflection
        // ring and its foot: the only place κ_r can be zero (elsewhere both curvatures are
        // positive).
        let concave: Vec<f64> = (1..20_000)
            .map(|i| f64::from(i) * 1.5 / 20_000.0)
            .filter(|&t| bump_curvatures(t).0 < 0.0)
            .collect();
        let (inner, outer) = (concave[0], concave[concave.len() - 1]);
        // Every zero crossing of κ_r (whatever the test says) lies on the flank, where the
        // analytic κ_r changes sign within a grid step and a half.
        let all = suggestive_segments(&curvature, &mesh.indices, eye, f32::NEG_INFINITY);
        let kept = suggestive_segments(&curvature, &mesh.indices, eye, 5.0);
        assert!(!kept.is_empty() && kept.len() < all.len(), "{} of {}", kept.len(), all.len());
        for end in all.iter().flat_map(|s| [s.a, s.b]) {
            let p = Vec3::from(end).as_dvec3();
            let (theta, phi) = ((p.z / p.length()).acos(), p.y.atan2(p.x));
            assert!(p.x > 0.0, "{p} faces away from the eye");
            assert!(
                theta > inner - 2.0 * d_theta && theta < outer + 2.0 * d_theta,
                "θ = {theta} off the flank [{inner}, {outer}]"
            );
            let nearby = (-1..=1).flat_map(|i| (-1..=1).map(move |j| (i, j))).map(|(i, j)| {
                let t = theta + 1.5 * d_theta * f64::from(i);
                bump_radial(t, phi + 1.5 * d_phi * f64::from(j), view)
            });
            let (low, high) = nearby.fold((f64::MAX, f64::MIN), |(l, h), k| (l.min(k), h.max(k)));
            assert!(low < 0.0 && high > 0.0, "κ_r in [{low}, {high}] around θ {theta} φ {phi}");
        }
        // A plain sphere has none: κ_r is positive everywhere.
        let plain = sphere(1.0, nu, nv);
        let eye = Eye::Point([3.0, 0.5, 0.2]);
        assert!(suggestive_segments(&plain.curvatures(), &plain.indices, eye, f32::MIN).is_empty());
    }

    /// `mesh` with each position moved along its normal by up to ± `amplitude`, the same for
    /// equal positions (a seeded LCG over the position's bits), the normals kept.
    fn noisy(mesh: &Surface, amplitude: f64) -> Surface {
        let mut out = mesh.clone();
        for (p, n) in out.positions.iter_mut().zip(&mesh.normals) {
            let mut state = p.iter().fold(0x9e37_79b9_7f4a_7c15u64, |s, &c| {
                (s ^ u64::from(c.to_bits()))
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407)
            });
            for _ in 0..3 {
                state = state
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
            }
            let r = (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            let moved = Vec3::from(*p).as_dvec3() + Vec3::from(*n).as_dvec3() * amplitude * r;
            *p = moved.as_vec3().to_array();
        }
        out
    }

    /// The distance from `p` to the segment `s`.
    fn distance(p: Vec3, s: &Segment) -> f32 {
        let (a, b) = (Vec3::from(s.a), Vec3::from(s.b));
        let ab = b - a;
        let t = if ab.length_squared() > 0.0 {
            ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        p.distance(a + t * ab)
    }

    /// The fraction of the length of `of` within `margin` of a segment of `near`.
    fn near_fraction(of: &[Segment], near: &[Segment], margin: f32) -> f64 {
        let (mut total, mut close) = (0.0, 0.0);
        for s in of {
            let (a, b) = (Vec3::from(s.a), Vec3::from(s.b));
            let piece = f64::from(a.distance(b)) / 4.0;
            for k in 0..4 {
                let p = a.lerp(b, (k as f32 + 0.5) / 4.0);
                total += piece;
                if near.iter().any(|n| distance(p, n) <= margin) {
                    close += piece;
                }
            }
        }
        if total > 0.0 {
            close / total
        } else {
            1.0
        }
    }

    #[test]
    fn noisy_positions_with_smooth_normals_find_the_smooth_lines() {
        // The renderer's case: the real (noisy) positions, the smoothed normals. Ridges and
        // valleys: positions moved along the normal by up to a quarter of the grid spacing;
        // suggestive contours, which read a derivative more: a tenth.
        let margin = |spacing: f64| (2.0 * spacing) as f32;
        let (nu, nv) = (256, 100);
        let spacing = 2.0 / f64::from(nv);
        let smooth = crest_ring(nu, nv);
        let rough = noisy(&smooth, 0.25 * spacing);
        let (sc, rc) = (smooth.curvatures(), rough.curvatures());
        for (crest, threshold) in [(Crest::Ridge, 10.0), (Crest::Valley, 6.0)] {
            let a = crest_segments(&smooth.positions, &sc, &smooth.indices, crest, threshold);
            let b = crest_segments(&rough.positions, &rc, &rough.indices, crest, threshold);
            let (there, back) =
                (near_fraction(&b, &a, margin(spacing)), near_fraction(&a, &b, margin(spacing)));
            assert!(
                there >= 0.9 && back >= 0.9,
                "{crest:?}: {there} of the noisy, {back} of the smooth"
            );
        }
        let (nu, nv) = (256, 128);
        let spacing = PI / f64::from(nv);
        let smooth = revolution(nu, nv, Wrap::Welded, bump);
        let rough = noisy(&smooth, 0.1 * spacing);
        let eye = Eye::Direction([1.0, 0.0, 0.0]);
        let a = suggestive_segments(&smooth.curvatures(), &smooth.indices, eye, 5.0);
        let b = suggestive_segments(&rough.curvatures(), &rough.indices, eye, 5.0);
        let (there, back) =
            (near_fraction(&b, &a, margin(spacing)), near_fraction(&a, &b, margin(spacing)));
        assert!(!a.is_empty() && there >= 0.9 && back >= 0.9, "suggestive: {there}, {back}");
    }

    /// The largest difference of the curvatures of `a` and `b`, relative to `a`'s (k and C
    /// each over its largest component, at least 1), with `dir_max` (and so C) up to its sign.
    fn difference(a: &VertexCurvature, b: &VertexCurvature) -> f64 {
        let sign = if Vec3::from_slice(&a.dir_max[..3]).dot(Vec3::from_slice(&b.dir_max[..3])) < 0.0
        {
            -1.0
        } else {
            1.0
        };
        let k = [(a.position_kmax[3], b.position_kmax[3]), (a.normal_kmin[3], b.normal_kmin[3])];
        let c = (0..4).map(|i| (a.dcurv[i], sign * b.dcurv[i]));
        let scale_k = f64::from(a.position_kmax[3].abs().max(a.normal_kmin[3].abs()).max(1.0));
        let scale_c = a.dcurv.iter().fold(1.0f64, |m, &x| m.max(f64::from(x).abs()));
        let dk = k.iter().map(|&(x, y)| f64::from((x - y).abs()) / scale_k).fold(0.0, f64::max);
        c.map(|(x, y)| f64::from((x - y).abs()) / scale_c).fold(dk, f64::max)
    }

    #[test]
    fn a_uv_seam_is_no_boundary() {
        // A coarse bumped sphere, whose seam runs through the bump: its vertices there have
        // the curvature they have welded, and would not if the seam were a boundary.
        let (nu, nv) = (24, 12);
        let welded = revolution(nu, nv, Wrap::Welded, bump);
        let split = revolution(nu, nv, Wrap::Split, bump);
        assert_eq!(split.positions.len(), welded.positions.len() + nv as usize + 1);
        let (w, s) = (welded.curvatures(), split.curvatures());
        let of = |i: usize| {
            let (row, col) = (i / (nu as usize + 1), i % (nu as usize + 1));
            row * nu as usize + col % nu as usize
        };
        let worst = (0..s.len()).map(|i| difference(&w[of(i)], &s[i])).fold(0.0, f64::max);
        assert!(worst < 1e-5, "split seam differs by {worst}");
        // Its last column's normals a bit off: no longer welded, a boundary.
        let mut open = split.clone();
        for row in 0..=nv as usize {
            let n = &mut open.normals[row * (nu as usize + 1) + nu as usize];
            n[0] = f32::from_bits(n[0].to_bits() ^ 1);
        }
        let o = open.curvatures();
        let worst = (0..o.len()).map(|i| difference(&w[of(i)], &o[i])).fold(0.0, f64::max);
        assert!(worst > 1e-2, "a boundary seam differs by only {worst}");
    }

    #[test]
    fn curvature_is_scale_free() {
        let mesh = revolution(64, 32, Wrap::Welded, bump);
        let mut big = mesh.clone();
        for p in &mut big.positions {
            *p = p.map(|c| c * 1000.0);
        }
        let (a, b) = (mesh.curvatures(), big.curvatures());
        let worst = a.iter().zip(&b).map(|(a, b)| difference(a, b)).fold(0.0, f64::max);
        assert!(worst < 1e-3, "scaled by 1000: differs by {worst}");
    }

    #[test]
    fn bad_triangles_are_skipped_and_lone_vertices_flat() {
        let mut mesh = sphere(1.0, 16, 8);
        let good = mesh.curvatures();
        let lone = mesh.positions.len() as u32;
        mesh.positions.push([5.0, 5.0, 5.0]);
        mesh.normals.push([0.0, 0.0, 2.0]);
        // Out of range, a corner twice, three corners at the pole (one node), half a triangle.
        mesh.indices.extend([0, 1, lone + 7, 3, 3, 4, 5, 6, 7, 0, 1]);
        let c = mesh.curvatures();
        let scale = mesh.diagonal() / sphere(1.0, 16, 8).diagonal();
        for (a, b) in good.iter().zip(&c) {
            assert!(
                (f64::from(b.position_kmax[3]) - f64::from(a.position_kmax[3]) * scale).abs()
                    < 1e-4
            );
        }
        let last = c[lone as usize];
        assert_eq!(
            (last.position_kmax, last.normal_kmin, last.dcurv),
            ([5.0, 5.0, 5.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0; 4])
        );
        assert!(
            last.dir_max[2].abs() < 1e-6
                && (Vec3::from_slice(&last.dir_max[..3]).length() - 1.0).abs() < 1e-6
        );
        // No extent: nothing to measure.
        let point = curvatures(&[[1.0; 3]; 3], &[[0.0, 1.0, 0.0]; 3], &[0, 1, 2]);
        assert!(point.iter().all(|c| c.position_kmax[3] == 0.0 && c.dcurv == [0.0; 4]));
    }

    #[test]
    fn the_winding_does_not_matter() {
        let mesh = revolution(32, 16, Wrap::Welded, bump);
        let mut turned = mesh.clone();
        for (k, t) in turned.indices.chunks_exact_mut(3).enumerate() {
            if k % 3 == 0 {
                t.swap(1, 2);
            }
        }
        let (a, b) = (mesh.curvatures(), turned.curvatures());
        let worst = a.iter().zip(&b).map(|(a, b)| difference(a, b)).fold(0.0, f64::max);
        assert!(worst < 1e-5, "turned triangles differ by {worst}");
    }

    /// `cargo test --release --lib curvature -- --ignored --nocapture`
    #[test]
    #[ignore = "a timing, for release builds"]
    fn timing() {
        let mesh = revolution(190, 190, Wrap::Welded, bump);
        let mut c = Vec::new();
        let mut took = std::time::Duration::MAX;
        for _ in 0..5 {
            let start = std::time::Instant::now();
            c = mesh.curvatures();
            took = took.min(start.elapsed());
        }
        println!(
            "curvatures of {} triangles, {} vertices: {took:?} (best of 5)",
            mesh.triangles(),
            c.len()
        );
        let start = std::time::Instant::now();
        let crests = crest_segments(&mesh.positions, &c, &mesh.indices, Crest::Valley, 1.0);
        let suggestive = suggestive_segments(&c, &mesh.indices, Eye::Point([3.0, 0.0, 0.0]), 1.0);
        println!(
            "{} valley and {} suggestive segments: {:?}",
            crests.len(),
            suggestive.len(),
            start.elapsed()
        );
        let million = sphere(1.0, 710, 705);
        let start = std::time::Instant::now();
        let c = million.curvatures();
        println!("curvatures of {} triangles: {:?}", million.triangles(), start.elapsed());
        assert_eq!(c.len(), million.positions.len());
    }
}
