//! Mesh preprocessing: from indexed polygon data (positions, normals and texture coordinates each
//! with their own index, the way OBJ stores them) to the renderer's [`Vertex`] and index lists,
//! with shading normals and the per-vertex mean curvature behind SPEC §3's curvature weight `k_v`.
//!
//! [`build_mesh`] does, in order:
//!
//! 1. **Welding.** Positions are merged by exact coordinate equality (`-0.0 == 0.0`) before any
//!    topology is computed, because many files repeat a position along patch seams (the teapot) or
//!    per face, and unwelded seams would read as open boundaries to the curvature and the normals.
//!    Positions that no triangle uses are left out of the output.
//! 2. **Degenerate triangles** are dropped and counted ([`MeshStats::degenerate_triangles`]): a
//!    repeated (welded) corner, or an area that is zero to working precision (see [`face_normal`]).
//!    They carry no surface, but their cotangents and normals would be NaN or infinite.
//! 3. **Shading normals.** A normal from the file is normalised (files often store non-unit ones);
//!    a zero, NaN or infinite one is replaced by the generated normal. Where a corner has no normal,
//!    it gets an *auto-smooth* normal: the **angle-weighted** average (Thürmer & Wüthrich 1998) of
//!    the normals of the faces around the vertex whose normal is within the smoothing angle of
//!    this face's normal. Angle weighting, rather than area weighting, makes the result independent
//!    of how the surface around a vertex happens to be split into triangles (splitting a face at
//!    the vertex splits its angle, not its weight), and lets neither a long thin triangle nor a
//!    large one dominate. With the default of
//!    [`DEFAULT_SMOOTH_ANGLE_DEG`] a cube keeps flat faces and a finely tessellated sphere is smooth.
//! 4. **Mean curvature.** The discrete Laplace–Beltrami operator with cotangent weights and the
//!    *mixed Voronoi area* of Meyer, Desbrun, Schröder & Barr (2003):
//!    `Δx_i = 1/(2A_i) Σ_j (cot α_ij + cot β_ij)(x_j − x_i)`, and `H_i = −½ Δx_i · n_i` with `n_i`
//!    the angle-weighted vertex normal from the winding (counter-clockwise = front). A sphere of
//!    radius r with outward winding has `H = +1/r`; concave regions are negative. The mixed area
//!    (Voronoi cells, clipped to half/quarter triangle areas at obtuse triangles) keeps the area
//!    positive and the estimate consistent on obtuse triangles, where plain Voronoi areas fail.
//!    The stored value is scale-free: `H · d`, `d` the diagonal of the mesh's bounding box, so the
//!    same shape gives the same value at any size.
//!    - *Boundary vertices* (on an edge that only one triangle uses) have half a one-ring, so the
//!      formula gives a large, meaningless value there; they take instead the mean `H` of their
//!      interior neighbours (0 when they have none), which continues the surface's curvature up to
//!      the hole or seam instead of drawing a dark or bright line along it. Non-manifold edges
//!      (three or more triangles) are treated as interior: the sums simply include every triangle.
//!    - *Clamping.* Cotangents are clamped to ±[`MAX_COTANGENT`] (a sliver's cotangent is huge and
//!      dominated by rounding), the result to ±[`CURVATURE_LIMIT`], and anything non-finite
//!      becomes 0. All of it runs in `f64`, so thin triangles do not lose the sign.
//! 5. **Render vertices** are deduplicated by (welded position, normal, uv) bit patterns; uv is
//!    stored as `(u, 1 − v)` (Vulkan's top-left origin, see [`Vertex::uv`]); a corner without uv
//!    gets (0, 0).
//!
//! [`triangulate_polygon`] turns an OBJ polygon into triangles by ear clipping in the polygon's
//! own plane (the OBJ loader uses it; it is here because it is pure geometry).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use glam::{DVec2, DVec3, Vec2, Vec3};

use crate::color::linear_to_srgb8;
use crate::error::{Error, Result};
use crate::scene::{Bounds, Mesh, Vertex, WHITE};

/// The default auto-smooth angle in degrees: faces whose normals differ by less than this share
/// a smooth normal at a vertex where the file gives none. 60° keeps a cube's and a CAD part's
/// edges sharp (90°) and smooths any reasonably tessellated curved surface (Blender's auto-smooth
/// default is 30°, which leaves coarse models such as a 12-sided cylinder visibly faceted).
pub const DEFAULT_SMOOTH_ANGLE_DEG: f32 = 60.0;

/// The largest magnitude of the stored scale-free curvature `H · d`. A sphere gives about 3.5;
/// a feature whose radius is 1 % of the model's size gives 100. Beyond that the value is noise
/// or a sharp crease, which the curvature weight saturates on anyway.
pub const CURVATURE_LIMIT: f32 = 100.0;

/// The largest magnitude of a cotangent weight in the Laplace–Beltrami operator: the cotangent of
/// about 0.06°. Slivers with smaller angles contribute as if they had that angle, so one bad
/// triangle cannot swamp a vertex's curvature.
pub const MAX_COTANGENT: f64 = 1000.0;

/// A triangle whose doubled area is at most this times the square of its longest edge (i.e. whose
/// height is below this fraction of its longest edge) is degenerate: its normal is rounding noise.
const DEGENERATE_RATIO: f64 = 1e-6;

/// A small multiplicative hasher (the rustc/Firefox "Fx" hash) for the welding and
/// deduplication maps, whose keys are a few `u32`s. The default SipHash guards against
/// adversarial keys, which a mesh loader need not fear (the worst case is a slow load), and costs
/// about a fifth of the bunny's preprocessing time.
#[derive(Default)]
pub(crate) struct FxHasher(u64);

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(4) {
            let mut word = [0u8; 4];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u32(u32::from_le_bytes(word));
        }
    }

    fn write_u32(&mut self, i: u32) {
        self.0 = (self.0.rotate_left(5) ^ u64::from(i)).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

pub(crate) type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// The triangles of `indices` over nodes (`node_of`, from [`position_normal_nodes`]): those
/// whose three corners are in range and on three different nodes.
pub fn node_triangles<'a>(
    indices: &'a [u32],
    node_of: &'a [u32],
) -> impl Iterator<Item = [u32; 3]> + 'a {
    indices.chunks_exact(3).filter_map(move |tri| {
        let node = |k: usize| node_of.get(tri[k] as usize).copied();
        let (a, b, c) = (node(0)?, node(1)?, node(2)?);
        (a != b && b != c && c != a).then_some([a, b, c])
    })
}

/// The nodes of a mesh's render vertices: vertices that share their position *and* their
/// normal, bit for bit (−0 as +0), are one node, so a uv or colour seam does not part the
/// surface while the two sides of a hard edge (one position, two normals) stay apart (the
/// shading field's smoothing and the curvature work on these). Returns each vertex's node and
/// each node's first vertex.
pub fn position_normal_nodes(
    positions: &[[f32; 3]],
    normal: impl Fn(usize) -> [f32; 3],
) -> (Vec<u32>, Vec<usize>) {
    let mut node_of = Vec::with_capacity(positions.len());
    let mut first: Vec<usize> = Vec::new();
    let mut by_key: FxMap<[u32; 6], u32> = Default::default();
    by_key.reserve(positions.len());
    for (i, p) in positions.iter().enumerate() {
        let n = normal(i);
        let mut key = [0u32; 6];
        for k in 0..3 {
            key[k] = (p[k] + 0.0).to_bits();
            key[k + 3] = (n[k] + 0.0).to_bits();
        }
        let next = first.len() as u32;
        let id = *by_key.entry(key).or_insert(next);
        if id == next {
            first.push(i);
        }
        node_of.push(id);
    }
    (node_of, first)
}

/// The triangles of `indices` (over `positions`) in an order that keeps neighbours together:
/// along a Morton curve through their centroids, 10 bits an axis over the mesh's bounds (ties in
/// the order given), unless the order given is already better. A CPU driver shades a vertex
/// again whenever it has left its small vertex cache (lavapipe's: 256 entries, direct-mapped by
/// index): a scanned mesh in its file's order shades 1.8 vertices a triangle, in Morton order
/// 0.65 (the Stanford bunny); a lathed one in its strips' order 0.50, in Morton order 0.68 (the
/// built-in vase), so the order with fewer shadings in that cache is kept
/// ([`vertex_shadings`]). Indices out of range keep their place at the end.
pub fn locality_order(positions: &[Vec3], indices: &[u32]) -> Vec<u32> {
    let morton = morton_order(positions, indices);
    match vertex_shadings(&morton) < vertex_shadings(indices) {
        true => morton,
        false => indices.to_vec(),
    }
}

/// How many times a vertex stage shades a vertex drawing `indices` with a 256-entry vertex cache
/// direct-mapped by index (lavapipe's `draw` module).
pub fn vertex_shadings(indices: &[u32]) -> usize {
    let mut cache = [u32::MAX; 256];
    indices.iter().filter(|&&i| std::mem::replace(&mut cache[i as usize % 256], i) != i).count()
}

/// The triangles of `indices` along a Morton curve through their centroids.
fn morton_order(positions: &[Vec3], indices: &[u32]) -> Vec<u32> {
    let centroid = |t: &[u32]| -> Option<Vec3> {
        let p = |k: usize| positions.get(t[k] as usize).copied();
        Some((p(0)? + p(1)? + p(2)?) / 3.0)
    };
    let triangles: Vec<&[u32]> = indices.chunks_exact(3).collect();
    let centroids: Vec<Option<Vec3>> = triangles.iter().map(|t| centroid(t)).collect();
    let (mut low, mut high) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for c in centroids.iter().flatten() {
        (low, high) = (low.min(*c), high.max(*c));
    }
    let scale = 1023.0 / (high - low).max(Vec3::splat(f32::MIN_POSITIVE));
    let spread = |v: u32| {
        // The 10 bits of v, two zeros between each.
        let mut x = v & 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    };
    let code = |c: &Option<Vec3>| match c {
        Some(c) => {
            let q = ((*c - low) * scale).clamp(Vec3::ZERO, Vec3::splat(1023.0)).as_uvec3();
            spread(q.x) | spread(q.y) << 1 | spread(q.z) << 2
        }
        None => u32::MAX,
    };
    let mut order: Vec<usize> = (0..triangles.len()).collect();
    order.sort_by_key(|&t| code(&centroids[t]));
    let mut sorted: Vec<u32> = order.iter().flat_map(|&t| triangles[t].iter().copied()).collect();
    sorted.extend_from_slice(&indices[triangles.len() * 3..]);
    sorted
}

/// One corner of a polygon or triangle: indices into the arrays of an [`IndexedMesh`], the way OBJ
/// indexes them (`f v/vt/vn`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Corner {
    /// Index into [`IndexedMesh::positions`].
    pub position: u32,
    /// Index into [`IndexedMesh::normals`]; `None` lets [`build_mesh`] generate the normal.
    pub normal: Option<u32>,
    /// Index into [`IndexedMesh::uvs`]; `None` gives the corner uv (0, 0).
    pub uv: Option<u32>,
}

impl Corner {
    /// A corner with only a position.
    pub fn new(position: u32) -> Self {
        Corner { position, normal: None, uv: None }
    }

    /// The same corner with a normal index.
    pub fn with_normal(self, normal: u32) -> Self {
        Corner { normal: Some(normal), ..self }
    }

    /// The same corner with a texture-coordinate index.
    pub fn with_uv(self, uv: u32) -> Self {
        Corner { uv: Some(uv), ..self }
    }
}

/// A triangle mesh as files store it: separate position, normal and uv arrays, each corner
/// indexing them independently. Input to [`build_mesh`].
#[derive(Clone, Debug, Default)]
pub struct IndexedMesh {
    /// Positions, world coordinates. Need not be welded, may contain unused entries.
    pub positions: Vec<Vec3>,
    /// Normals as the file gives them: any length, even zero or NaN (those are regenerated).
    pub normals: Vec<Vec3>,
    /// Texture coordinates in the OBJ convention: (0, 0) is the bottom-left of the image.
    pub uvs: Vec<Vec2>,
    /// Linear RGB colours, one per position, multiplying the material's diffuse colour; empty
    /// for none (white).
    pub colors: Vec<Vec3>,
    /// Triangles, counter-clockwise when seen from the front.
    pub triangles: Vec<[Corner; 3]>,
}

impl IndexedMesh {
    /// A mesh with only positions and triangles given as position indices (normals are then
    /// generated, uvs are zero).
    pub fn from_triangles(positions: Vec<Vec3>, triangles: &[[u32; 3]]) -> Self {
        IndexedMesh {
            positions,
            normals: Vec::new(),
            uvs: Vec::new(),
            colors: Vec::new(),
            triangles: triangles.iter().map(|t| t.map(Corner::new)).collect(),
        }
    }
}

/// What [`build_mesh`] changed or threw away, so that a loader can warn about it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshStats {
    /// Triangles dropped because they repeat a corner or have no area.
    pub degenerate_triangles: usize,
    /// Corners whose given normal was zero, NaN or infinite and was replaced by a generated one.
    pub replaced_normals: usize,
    /// Welded vertices on an open boundary (their curvature is taken from their neighbours).
    pub boundary_vertices: usize,
}

/// The unit normal of the counter-clockwise triangle `(a, b, c)`, or `None` when the triangle is
/// degenerate: its doubled area is at most 10⁻⁶ times the square of its longest edge (its height
/// is below a millionth of its length, which in `f32` coordinates is rounding noise), or a
/// coordinate is not finite.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Option<Vec3> {
    face_normal_f64(a.as_dvec3(), b.as_dvec3(), c.as_dvec3()).map(|n| n.as_vec3())
}

/// [`face_normal`] in `f64`, which the curvature code works in.
fn face_normal_f64(a: DVec3, b: DVec3, c: DVec3) -> Option<DVec3> {
    let cross = (b - a).cross(c - a);
    let longest =
        (b - a).length_squared().max((c - b).length_squared()).max((a - c).length_squared());
    let doubled_area = cross.length();
    if !doubled_area.is_finite()
        || !longest.is_finite()
        || doubled_area <= DEGENERATE_RATIO * longest
    {
        return None;
    }
    Some(cross / doubled_area)
}

/// The interior angle at `p` of the triangle `(p, q, r)`, in radians (0 for a zero-length edge).
fn corner_angle(p: DVec3, q: DVec3, r: DVec3) -> f64 {
    let (u, v) = (q - p, r - p);
    // atan2 of |u×v| and u·v is accurate for angles near 0 and π, where acos of the normalised
    // dot product is not.
    u.cross(v).length().atan2(u.dot(v))
}

/// Polygons with more corners than this are split into a strip, not a fan (see
/// [`triangulate_polygon`]): files' polygons are almost all smaller, and keep their fans.
pub const STRIP_FROM: usize = 64;

/// Turns one polygon into triangles, as indices into `points` (its corners in order,
/// counter-clockwise seen from the front). The result keeps the polygon's winding.
///
/// Method: ear clipping in the polygon's plane. The plane's normal is Newell's normal, which is
/// robust for slightly non-planar polygons and gives the winding's orientation; the corners are
/// projected onto it, and an ear is a convex corner whose triangle contains no other corner.
/// Clipping starts at the second corner, so a convex polygon comes out as the fan from its first
/// corner (what the file's author most likely saw in their modeller). When no ear can be found
/// (a self-intersecting polygon, or one whose area is zero), the rest is triangulated as a fan;
/// the degenerate triangles this may produce are then dropped by [`build_mesh`]. Convex polygons
/// take a linear-time shortcut to the same fan, and a huge concave one (tens of thousands of
/// corners) is fanned once a fixed amount of ear-clipping work is spent, so no input hangs.
/// Past [`STRIP_FROM`] corners the "fan" is a zigzag strip, so that no corner joins more than
/// four triangles.
pub fn triangulate_polygon(points: &[Vec3]) -> Vec<[usize; 3]> {
    let n = points.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    // A convex polygon's (or a fallback's) triangles. Up to STRIP_FROM corners a fan from the
    // first; beyond, a zigzag strip between the two ends, so that no corner is in more than four
    // triangles: a fan's apex in 600,000 of them made the per-vertex work after it (normals,
    // curvature, smoothing) quadratic.
    let fan = |rest: &[usize], out: &mut Vec<[usize; 3]>| {
        if rest.len() <= STRIP_FROM {
            for w in 1..rest.len().saturating_sub(1) {
                out.push([rest[0], rest[w], rest[w + 1]]);
            }
            return;
        }
        let (mut i, mut j) = (0, rest.len() - 1);
        let mut front = true;
        while i + 1 < j {
            if front {
                out.push([rest[i], rest[i + 1], rest[j]]);
                i += 1;
            } else {
                out.push([rest[i], rest[j - 1], rest[j]]);
                j -= 1;
            }
            front = !front;
        }
    };
    let mut out = Vec::with_capacity(n - 2);
    let p: Vec<DVec3> = points.iter().map(|p| p.as_dvec3()).collect();
    // Newell's normal: twice the vector area of the polygon.
    let mut normal = DVec3::ZERO;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        normal += DVec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    let all: Vec<usize> = (0..n).collect();
    let Some(normal) = normal.try_normalize() else {
        fan(&all, &mut out);
        return out;
    };
    // A right-handed basis (u, v, normal), so the projected polygon is counter-clockwise.
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let q: Vec<DVec2> = p.iter().map(|x| DVec2::new(x.dot(u), x.dot(v))).collect();
    let scale = q.iter().fold(0.0f64, |m, x| m.max(x.abs().max_element())).max(f64::MIN_POSITIVE);
    // Turns smaller than this (relative to the polygon's size squared) count as straight, so
    // collinear corners are never clipped as ears of zero area.
    let eps = 1e-12 * scale * scale;
    let cross = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);

    // Convex (no corner turns right): the fan, in linear time. Most polygons in files are.
    if (0..n).all(|k| cross(q[(k + n - 1) % n], q[k], q[(k + 1) % n]) >= -eps) {
        fan(&all, &mut out);
        return out;
    }
    let mut rest = all;
    let mut i = 1;
    let mut misses = 0;
    // Ear clipping is quadratic to cubic in the corner count; past this many containment tests
    // (a fraction of a second) a huge polygon's remainder is fanned instead.
    let mut budget: usize = 50_000_000;
    while rest.len() > 3 {
        let m = rest.len();
        let (ia, ib, ic) = (rest[(i + m - 1) % m], rest[i % m], rest[(i + 1) % m]);
        let (a, b, c) = (q[ia], q[ib], q[ic]);
        budget = budget.saturating_sub(m);
        // Only a corner that does not turn left can lie inside an ear (Meisters' two-ears
        // argument), so the convex ones need no containment test.
        let is_ear = cross(a, b, c) > eps
            && (0..m).all(|j| {
                let k = rest[j];
                let x = q[k];
                if k == ia || k == ib || k == ic || x == a || x == b || x == c {
                    return true;
                }
                if cross(q[rest[(j + m - 1) % m]], x, q[rest[(j + 1) % m]]) > eps {
                    return true;
                }
                // Outside (or on the boundary of) the ear: a point on its edge would be cut off.
                cross(a, b, x) < -eps || cross(b, c, x) < -eps || cross(c, a, x) < -eps
            });
        if is_ear {
            out.push([ia, ib, ic]);
            rest.remove(i % m);
            i %= rest.len();
            misses = 0;
        } else {
            misses += 1;
            if misses > m || budget == 0 {
                // A full round without an ear (not a simple polygon), or out of time.
                fan(&rest, &mut out);
                return out;
            }
            i = (i + 1) % m;
        }
    }
    out.push([rest[0], rest[1], rest[2]]);
    out
}

/// Builds a renderable [`Mesh`] from indexed data: welds positions, drops degenerate triangles,
/// computes shading normals (auto-smoothed at `smooth_angle_deg` where `mesh` has none, see the
/// module docs) and the scale-free mean curvature, and deduplicates the render vertices.
///
/// `smooth_angle_deg` is clamped to [0, 180]; 0 gives flat shading, 180 smooths everything.
///
/// Errors ([`Error::Invalid`], naming the mesh): an index out of range, a non-finite position or
/// uv that a triangle uses, a NaN smoothing angle, or more than 2³² − 1 render vertices. A mesh
/// whose triangles are all degenerate is not an error: it comes back empty, with the count.
pub fn build_mesh(
    name: &str,
    mesh: &IndexedMesh,
    material: usize,
    smooth_angle_deg: f32,
) -> Result<(Mesh, MeshStats)> {
    let what = || format!("mesh '{name}'");
    if smooth_angle_deg.is_nan() {
        return Err(Error::invalid(what(), "the smoothing angle is NaN"));
    }
    validate(mesh, &what)?;
    let mut stats = MeshStats::default();

    // 1. Weld positions by exact equality (the bit pattern after turning -0.0 into 0.0).
    let mut welded_of = vec![u32::MAX; mesh.positions.len()];
    let mut welded: Vec<DVec3> = Vec::new();
    let mut by_bits: FxMap<[u32; 3], u32> = FxMap::default();
    by_bits.reserve(mesh.positions.len());
    for corner in mesh.triangles.iter().flatten() {
        let i = corner.position as usize;
        if welded_of[i] != u32::MAX {
            continue;
        }
        let p = mesh.positions[i];
        let key = (p + Vec3::ZERO).to_array().map(f32::to_bits);
        let next = welded.len() as u32;
        let id = *by_bits.entry(key).or_insert(next);
        if id == next {
            welded.push(p.as_dvec3());
        }
        welded_of[i] = id;
    }

    // 2. Triangles over welded positions, without degenerate ones.
    let mut tris: Vec<[u32; 3]> = Vec::with_capacity(mesh.triangles.len());
    let mut corners: Vec<&[Corner; 3]> = Vec::with_capacity(mesh.triangles.len());
    let mut face_normals: Vec<DVec3> = Vec::with_capacity(mesh.triangles.len());
    for tri in &mesh.triangles {
        let w = tri.map(|c| welded_of[c.position as usize]);
        let normal = if w[0] == w[1] || w[1] == w[2] || w[2] == w[0] {
            None
        } else {
            face_normal_f64(welded[w[0] as usize], welded[w[1] as usize], welded[w[2] as usize])
        };
        match normal {
            Some(n) => {
                tris.push(w);
                corners.push(tri);
                face_normals.push(n);
            }
            None => stats.degenerate_triangles += 1,
        }
    }
    if tris.is_empty() {
        return Ok((Mesh { name: name.to_owned(), material, ..Mesh::default() }, stats));
    }

    // Corner angles, and for every welded vertex the triangles around it.
    let angles: Vec<[f64; 3]> = tris
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| welded[i as usize]);
            [corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)]
        })
        .collect();
    let rings = Rings::new(welded.len(), &tris);

    // 4. Curvature per welded vertex (it does not depend on the shading normals).
    let curvature = mean_curvature(&welded, &tris, &face_normals, &angles, &rings, &mut stats);

    // 3 and 5. Shading normal per corner, then deduplicated render vertices.
    let cos_smooth = f64::from(smooth_angle_deg.clamp(0.0, 180.0)).to_radians().cos();
    let smooth_normal = |t: usize, v: u32| -> Vec3 {
        let own = face_normals[t];
        let mut sum = DVec3::ZERO;
        for &(f, k) in rings.of(v) {
            let n = face_normals[f as usize];
            if f as usize == t || n.dot(own) >= cos_smooth {
                sum += angles[f as usize][k as usize] * n;
            }
        }
        // Faces more than 90° apart can cancel out; the face's own normal is then the best guess.
        sum.try_normalize().unwrap_or(own).as_vec3()
    };
    let mut vertices: Vec<Vertex> = Vec::new();
    let mut indices: Vec<u32> = Vec::with_capacity(tris.len() * 3);
    let mut index_of: FxMap<RenderVertexKey, u32> = FxMap::default();
    index_of.reserve(welded.len() * 2);
    for (t, (w, tri)) in tris.iter().zip(&corners).enumerate() {
        for (&v, corner) in w.iter().zip(tri.iter()) {
            let given = corner.normal.and_then(|i| {
                let n = mesh.normals[i as usize].as_dvec3().try_normalize();
                if n.is_none() {
                    stats.replaced_normals += 1;
                }
                n
            });
            let normal = given.map(|n| n.as_vec3()).unwrap_or_else(|| smooth_normal(t, v));
            let uv = corner
                .uv
                .map(|i| mesh.uvs[i as usize])
                .map_or(Vec2::ZERO, |uv| Vec2::new(uv.x, 1.0 - uv.y));
            let color = mesh.colors.get(corner.position as usize).map_or(WHITE, |&c| {
                let [r, g, b] = linear_to_srgb8(c);
                [r, g, b, 255]
            });
            // Adding 0.0 turns -0.0 into 0.0, so the two do not make separate vertices.
            let key = (
                v,
                (normal + Vec3::ZERO).to_array().map(f32::to_bits),
                (uv + Vec2::ZERO).to_array().map(f32::to_bits),
                color,
            );
            let index = match index_of.get(&key) {
                Some(&i) => i,
                None => {
                    let i = u32::try_from(vertices.len())
                        .ok()
                        .filter(|&i| i != u32::MAX)
                        .ok_or_else(|| Error::invalid(what(), "more than 2^32 - 1 vertices"))?;
                    vertices.push(Vertex {
                        position: welded[v as usize].as_vec3().to_array(),
                        normal: normal.to_array(),
                        uv: uv.to_array(),
                        curvature: curvature[v as usize],
                        color,
                    });
                    index_of.insert(key, i);
                    i
                }
            };
            indices.push(index);
        }
    }
    Ok((Mesh { name: name.to_owned(), vertices, indices, material, instances: Vec::new() }, stats))
}

/// What makes render vertices distinct: the welded position, and the bits of the normal, uv
/// and colour.
type RenderVertexKey = (u32, [u32; 3], [u32; 2], [u8; 4]);

/// For every welded vertex, the triangles around it as (triangle, corner) pairs, in compressed
/// rows (one allocation instead of a `Vec` per vertex).
struct Rings {
    start: Vec<u32>,
    around: Vec<(u32, u8)>,
}

impl Rings {
    fn new(vertex_count: usize, tris: &[[u32; 3]]) -> Self {
        let mut start = vec![0u32; vertex_count + 1];
        for &i in tris.iter().flatten() {
            start[i as usize + 1] += 1;
        }
        for v in 0..vertex_count {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut around = vec![(0u32, 0u8); start[vertex_count] as usize];
        for (t, tri) in tris.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                around[fill[v as usize] as usize] = (t as u32, k as u8);
                fill[v as usize] += 1;
            }
        }
        Rings { start, around }
    }

    /// The (triangle, corner) pairs at vertex `v`.
    fn of(&self, v: u32) -> &[(u32, u8)] {
        &self.around[self.start[v as usize] as usize..self.start[v as usize + 1] as usize]
    }
}

/// Checks every index and every used coordinate, so the rest can index without checks.
fn validate(mesh: &IndexedMesh, what: &dyn Fn() -> String) -> Result<()> {
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for c in tri {
            let bad = |kind: &str, i: u32, len: usize| {
                Error::invalid(
                    what(),
                    format!("triangle {t}: {kind} index {i} out of range (there are {len})"),
                )
            };
            let p = mesh.positions.get(c.position as usize);
            let p = p.ok_or_else(|| bad("position", c.position, mesh.positions.len()))?;
            if !p.is_finite() {
                return Err(Error::invalid(
                    what(),
                    format!("position {} is not finite ({p})", c.position),
                ));
            }
            if let Some(i) = c.normal {
                if i as usize >= mesh.normals.len() {
                    return Err(bad("normal", i, mesh.normals.len()));
                }
            }
            if let Some(i) = c.uv {
                let uv = mesh.uvs.get(i as usize).ok_or_else(|| bad("uv", i, mesh.uvs.len()))?;
                if !uv.is_finite() {
                    return Err(Error::invalid(what(), format!("uv {i} is not finite ({uv})")));
                }
            }
        }
    }
    Ok(())
}

/// Scale-free mean curvature `H · d` per welded vertex (see the module docs for the method).
fn mean_curvature(
    p: &[DVec3],
    tris: &[[u32; 3]],
    face_normals: &[DVec3],
    angles: &[[f64; 3]],
    rings: &Rings,
    stats: &mut MeshStats,
) -> Vec<f32> {
    let n = p.len();
    let mut laplace = vec![DVec3::ZERO; n];
    let mut area = vec![0.0f64; n];
    let mut normal = vec![DVec3::ZERO; n];
    for ((tri, &face_n), angle) in tris.iter().zip(face_normals).zip(angles) {
        let i = tri.map(|i| i as usize);
        let x = i.map(|i| p[i]);
        let doubled_area = (x[1] - x[0]).cross(x[2] - x[0]).length();
        for k in 0..3 {
            let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
            // The cotangent of the angle at corner k weights the opposite edge (k1, k2).
            let (u, v) = (x[k1] - x[k], x[k2] - x[k]);
            let cot = (u.dot(v) / doubled_area).clamp(-MAX_COTANGENT, MAX_COTANGENT);
            let edge = x[k2] - x[k1];
            laplace[i[k1]] += cot * edge;
            laplace[i[k2]] -= cot * edge;
            normal[i[k]] += angle[k] * face_n;
        }
        // Meyer et al.'s mixed area: Voronoi cells for non-obtuse triangles; for obtuse ones
        // half the area to the obtuse corner and a quarter to each other corner.
        let obtuse = (0..3).find(|&k| angle[k] > std::f64::consts::FRAC_PI_2);
        for k in 0..3 {
            let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
            area[i[k]] += match obtuse {
                None => {
                    let cot = |c: usize| {
                        let (a, b) = (x[(c + 1) % 3] - x[c], x[(c + 2) % 3] - x[c]);
                        (a.dot(b) / doubled_area).clamp(-MAX_COTANGENT, MAX_COTANGENT)
                    };
                    ((x[k1] - x[k]).length_squared() * cot(k2)
                        + (x[k2] - x[k]).length_squared() * cot(k1))
                        / 8.0
                }
                Some(o) if o == k => doubled_area / 4.0,
                Some(_) => doubled_area / 8.0,
            };
        }
    }

    // Open boundaries: vertices on an edge that exactly one triangle uses.
    let mut edges: Vec<(u32, u32)> = tris
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    let mut boundary = vec![false; n];
    let mut e = 0;
    while e < edges.len() {
        let run = edges[e..].iter().take_while(|&&x| x == edges[e]).count();
        if run == 1 {
            boundary[edges[e].0 as usize] = true;
            boundary[edges[e].1 as usize] = true;
        }
        e += run;
    }
    stats.boundary_vertices = boundary.iter().filter(|&&b| b).count();

    let scale =
        Bounds::of_points(p.iter().map(|x| x.as_vec3())).map_or(0.0, |b| f64::from(b.diagonal()));
    let mut h: Vec<f64> = (0..n)
        .map(|v| {
            let Some(nv) = normal[v].try_normalize() else { return 0.0 };
            if boundary[v] || area[v] <= 0.0 {
                return 0.0;
            }
            let value = -0.5 * laplace[v].dot(nv) / (2.0 * area[v]) * scale;
            if value.is_finite() {
                value
            } else {
                0.0
            }
        })
        .collect();
    // Boundary vertices: the mean over their interior neighbours (read from the interior values
    // only, so the result does not depend on the order of the vertices).
    let interior = h.clone();
    for v in 0..n {
        if !boundary[v] {
            continue;
        }
        let (mut sum, mut count) = (0.0, 0u32);
        for &(t, k) in rings.of(v as u32) {
            let tri = tris[t as usize];
            for j in [tri[(k as usize + 1) % 3], tri[(k as usize + 2) % 3]] {
                if !boundary[j as usize] {
                    sum += interior[j as usize];
                    count += 1;
                }
            }
        }
        h[v] = if count > 0 { sum / f64::from(count) } else { 0.0 };
    }
    let limit = f64::from(CURVATURE_LIMIT);
    h.into_iter().map(|x| if x.is_finite() { x.clamp(-limit, limit) as f32 } else { 0.0 }).collect()
}

/// Welds `positions` where they are exactly equal: each position's index into `points`, which
/// gets the positions not in `id_of` yet (`id_of` maps a position's bits to its index, so that
/// several meshes weld into one set of points). `+ 0.0` turns -0.0 into 0.0, so the two weld.
pub(crate) fn weld_into(
    id_of: &mut FxMap<[u32; 3], u32>,
    points: &mut Vec<DVec3>,
    positions: impl Iterator<Item = [f32; 3]>,
) -> Vec<u32> {
    positions
        .map(|position| {
            let key = position.map(|c| (c + 0.0).to_bits());
            *id_of.entry(key).or_insert_with(|| {
                points.push(Vec3::from(position).as_dvec3());
                (points.len() - 1) as u32
            })
        })
        .collect()
}

/// The scene's triangles over positions welded across all its meshes (the ground truth's steps 1–2, [`crate::check::ground_truth`]; the object-space contours' edges).
pub(crate) struct Welded {
    /// The distinct positions.
    pub positions: Vec<DVec3>,
    /// The triangles with a plane, over `positions`.
    pub faces: Vec<[u32; 3]>,
    /// Each face's material.
    pub materials: Vec<usize>,
}

impl Welded {
    /// The scene's meshes, flattened (instances placed), welded.
    pub fn new(scene: &crate::scene::Scene) -> Welded {
        let scene = scene.flattened();
        let meshes = scene.meshes.iter().map(|m| (&m.vertices[..], &m.indices[..], m.material));
        Welded::of(meshes.map(|(v, i, m)| (v.iter().map(|v| v.position), i, m)))
    }

    /// Welds meshes given as (positions, triangle indices, material).
    pub fn of<'a, P>(meshes: impl Iterator<Item = (P, &'a [u32], usize)>) -> Welded
    where
        P: Iterator<Item = [f32; 3]>,
    {
        let mut id_of = FxMap::default();
        let mut positions = Vec::new();
        let mut faces = Vec::new();
        let mut materials = Vec::new();
        for (mesh_positions, indices, material) in meshes {
            let welded = weld_into(&mut id_of, &mut positions, mesh_positions);
            for t in indices.chunks_exact(3) {
                let corner = |k: usize| welded.get(t[k] as usize).copied();
                let (Some(i0), Some(i1), Some(i2)) = (corner(0), corner(1), corner(2)) else {
                    continue;
                };
                let face = [i0, i1, i2];
                if face[0] == face[1] || face[1] == face[2] || face[2] == face[0] {
                    continue;
                }
                let [a, b, c] = face.map(|i| positions[i as usize].as_vec3());
                if face_normal(a, b, c).is_some() {
                    faces.push(face);
                    materials.push(material);
                }
            }
        }
        Welded { positions, faces, materials }
    }

    /// Every edge with the far corner and the material of each face around it, in a
    /// deterministic order: the two welded ends (indices into `positions`, lower first), the
    /// far corners (likewise), the faces' materials in the same order.
    pub fn edges(&self, mut each: impl FnMut(u32, u32, &[u32], &[usize])) {
        // Every edge once per face, keyed by its two welded ends (lower first), then sorted so
        // the faces of one edge are adjacent: no per-edge allocation, deterministic order.
        let mut edges: Vec<(u64, u32)> = Vec::with_capacity(self.faces.len() * 3);
        for (f, face) in self.faces.iter().enumerate() {
            for k in 0..3 {
                let (i, j) = (face[k], face[(k + 1) % 3]);
                let key = (u64::from(i.min(j)) << 32) | u64::from(i.max(j));
                edges.push((key, f as u32));
            }
        }
        edges.sort_unstable();
        let (mut far, mut materials) = (Vec::new(), Vec::new());
        for group in edges.chunk_by(|x, y| x.0 == y.0) {
            let key = group[0].0;
            let (i, j) = ((key >> 32) as u32, key as u32);
            far.clear();
            materials.clear();
            for &(_, f) in group {
                if let Some(v) = self.faces[f as usize].into_iter().find(|&v| v != i && v != j) {
                    far.push(v);
                    materials.push(self.materials[f as usize]);
                }
            }
            each(i, j, &far, &materials);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_locality_order_keeps_every_triangle_and_its_winding() {
        // A 40 x 40 grid of quads, its triangles shuffled (a fixed permutation).
        let n = 40u32;
        let positions: Vec<Vec3> = (0..(n + 1) * (n + 1))
            .map(|i| Vec3::new((i % (n + 1)) as f32, (i / (n + 1)) as f32, 0.0))
            .collect();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let i = y * (n + 1) + x;
                triangles.push([i, i + 1, i + n + 2]);
                triangles.push([i, i + n + 2, i + n + 1]);
            }
        }
        let count = triangles.len();
        let shuffled: Vec<u32> = (0..count).flat_map(|k| triangles[(k * 7919) % count]).collect();
        let mut input = shuffled.clone();
        input.extend([1, 2]); // a partial triangle keeps its place at the end
        let ordered = locality_order(&positions, &input);
        assert_eq!(ordered[ordered.len() - 2..], [1, 2]);
        let ordered = &ordered[..ordered.len() - 2];
        let mut before: Vec<[u32; 3]> = shuffled.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        let mut after: Vec<[u32; 3]> = ordered.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        before.sort_unstable();
        after.sort_unstable();
        assert_eq!(before, after, "the same triangles, corners in the same order");
        // Fewer vertex shadings with a 256-entry direct-mapped cache (lavapipe's).
        let (after, before) = (vertex_shadings(ordered), vertex_shadings(&shuffled));
        assert!(after * 2 < before, "{after} vs {before}");
        // The grid in its rows' order shades fewer than along the curve: it stays as it is.
        let rows: Vec<u32> = triangles.iter().flatten().copied().collect();
        assert!(vertex_shadings(&rows) <= vertex_shadings(&morton_order(&positions, &rows)));
        assert_eq!(locality_order(&positions, &rows), rows);
        assert_eq!(locality_order(&positions, &[0, 1, 2, 3]), [0, 1, 2, 3]);
    }

    /// An icosphere of radius `r`: the icosahedron subdivided `levels` times, projected on the
    /// sphere, counter-clockwise seen from outside. Its triangles are nearly equilateral, so the
    /// discrete curvature is close to the continuous one.
    fn icosphere(r: f32, levels: u32) -> IndexedMesh {
        let t = (1.0 + 5f32.sqrt()) / 2.0;
        let mut pos: Vec<Vec3> = [
            [-1.0, t, 0.0],
            [1.0, t, 0.0],
            [-1.0, -t, 0.0],
            [1.0, -t, 0.0],
            [0.0, -1.0, t],
            [0.0, 1.0, t],
            [0.0, -1.0, -t],
            [0.0, 1.0, -t],
            [t, 0.0, -1.0],
            [t, 0.0, 1.0],
            [-t, 0.0, -1.0],
            [-t, 0.0, 1.0],
        ]
        .iter()
        .map(|&p| Vec3::from(p).normalize())
        .collect();
        let mut tris: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..levels {
            let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
            let mut midpoint = |a: u32, b: u32, pos: &mut Vec<Vec3>| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push(((pos[a as usize] + pos[b as usize]) * 0.5).normalize());
                    pos.len() as u32 - 1
                })
            };
            let mut next = Vec::new();
            for [a, b, c] in tris {
                let ab = midpoint(a, b, &mut pos);
                let bc = midpoint(b, c, &mut pos);
                let ca = midpoint(c, a, &mut pos);
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            tris = next;
        }
        IndexedMesh::from_triangles(pos.into_iter().map(|p| p * r).collect(), &tris)
    }

    /// A flat `n`×`n` grid of quads in the z = 0 plane, facing +z.
    fn grid(n: u32) -> IndexedMesh {
        let mut pos = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                pos.push(Vec3::new(x as f32 / n as f32, y as f32 / n as f32, 0.0));
            }
        }
        let mut tris = Vec::new();
        for y in 0..n {
            for x in 0..n {
                let i = y * (n + 1) + x;
                tris.push([i, i + 1, i + n + 2]);
                tris.push([i, i + n + 2, i + n + 1]);
            }
        }
        IndexedMesh::from_triangles(pos, &tris)
    }

    fn diagonal(mesh: &Mesh) -> f32 {
        Bounds::of_points(mesh.vertices.iter().map(|v| Vec3::from(v.position)))
            .map_or(0.0, |b| b.diagonal())
    }

    fn assert_all_finite(mesh: &Mesh) {
        for v in &mesh.vertices {
            let all = v.position.iter().chain(&v.normal).chain(&v.uv).chain([&v.curvature]);
            assert!(all.into_iter().all(|x| x.is_finite()), "non-finite vertex {v:?}");
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-5, "normal not unit: {n}");
        }
    }

    #[test]
    fn sphere_curvature_is_one_over_radius() {
        // Level 4: 5,120 nearly equilateral triangles. The mixed-area cotangent estimate on such
        // a mesh is within 0.03 % of 1/r at every vertex (measured, including the twelve
        // valence-5 vertices); 0.2 % leaves room for f32 rounding of the positions.
        for r in [0.01f32, 1.0, 250.0] {
            let (mesh, stats) = build_mesh("sphere", &icosphere(r, 4), 0, 60.0).unwrap();
            assert_eq!(stats, MeshStats::default());
            let expected = diagonal(&mesh) / r;
            for v in &mesh.vertices {
                let rel = (v.curvature - expected).abs() / expected;
                assert!(rel < 0.002, "r = {r}: H·d = {} vs {expected}", v.curvature);
            }
            assert_all_finite(&mesh);
        }
    }

    #[test]
    fn uv_sphere_curvature_with_slivers_at_the_poles() {
        // A latitude/longitude sphere has slivers and obtuse triangles near the poles (and
        // valence-48 pole vertices), the case the mixed area exists for. Measured worst error with
        // 48 × 24 quads: 0.17 %; the test allows 1 %.
        let (slices, stacks, r) = (48u32, 24u32, 3.0f32);
        let mut pos = vec![Vec3::Y * r, -Vec3::Y * r];
        for i in 1..stacks {
            let theta = std::f32::consts::PI * i as f32 / stacks as f32;
            for j in 0..slices {
                let phi = std::f32::consts::TAU * j as f32 / slices as f32;
                pos.push(
                    Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()) * r,
                );
            }
        }
        let ring = |i: u32, j: u32| 2 + (i - 1) * slices + j % slices;
        let mut tris = Vec::new();
        for j in 0..slices {
            tris.push([0, ring(1, j), ring(1, j + 1)]);
            tris.push([1, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
            for i in 1..stacks - 1 {
                let (a, b, c, d) = (ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
                tris.push([a, b, c]);
                tris.push([a, c, d]);
            }
        }
        let (mesh, stats) =
            build_mesh("uv sphere", &IndexedMesh::from_triangles(pos, &tris), 0, 60.0).unwrap();
        assert_eq!(stats, MeshStats::default());
        let expected = diagonal(&mesh) / r;
        for v in &mesh.vertices {
            let rel = (v.curvature - expected).abs() / expected;
            assert!(rel < 0.01, "H·d = {} vs {expected} at {:?}", v.curvature, v.position);
        }
    }

    #[test]
    fn plane_has_zero_curvature() {
        let (mesh, stats) = build_mesh("plane", &grid(8), 0, 60.0).unwrap();
        assert_eq!(stats.boundary_vertices, 32);
        assert_eq!(mesh.vertices.len(), 81);
        for v in &mesh.vertices {
            assert!(v.curvature.abs() < 1e-5, "H·d = {}", v.curvature);
            assert_eq!(v.normal, [0.0, 0.0, 1.0]);
        }
    }

    #[test]
    fn inside_of_a_sphere_is_concave() {
        let mut inside = icosphere(2.0, 3);
        for t in &mut inside.triangles {
            t.swap(1, 2);
        }
        let (mesh, _) = build_mesh("inside", &inside, 0, 60.0).unwrap();
        let expected = -diagonal(&mesh) / 2.0;
        for v in &mesh.vertices {
            assert!((v.curvature - expected).abs() < 0.03 * -expected, "H·d = {}", v.curvature);
            // Flipped winding: the generated normals point to the centre.
            assert!(Vec3::from(v.normal).dot(Vec3::from(v.position)) < 0.0);
        }
    }

    #[test]
    fn open_bowl_is_concave_up_to_its_rim() {
        // The lower half of a sphere, seen from inside (winding flipped): a bowl, with a rim.
        let sphere = icosphere(1.0, 3);
        let mut bowl = IndexedMesh { positions: sphere.positions.clone(), ..Default::default() };
        for t in &sphere.triangles {
            if t.iter().all(|c| sphere.positions[c.position as usize].y < 1e-3) {
                bowl.triangles.push([t[0], t[2], t[1]]);
            }
        }
        let (mesh, stats) = build_mesh("bowl", &bowl, 0, 60.0).unwrap();
        assert!(stats.boundary_vertices > 0);
        assert!(mesh.vertices.iter().all(|v| v.curvature < 0.0), "a bowl is concave everywhere");
    }

    fn cube(normals: bool) -> IndexedMesh {
        let pos: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
            .collect();
        // Quads counter-clockwise seen from outside: -x, +x, -y, +y, -z, +z.
        let quads: [[u32; 4]; 6] =
            [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
        let mut mesh = IndexedMesh { positions: pos, ..Default::default() };
        for (f, q) in quads.iter().enumerate() {
            let c = |i: usize| {
                let c = Corner::new(q[i]);
                if normals {
                    c.with_normal(f as u32)
                } else {
                    c
                }
            };
            mesh.triangles.push([c(0), c(1), c(2)]);
            mesh.triangles.push([c(0), c(2), c(3)]);
        }
        if normals {
            // Deliberately not unit length, as many files have them.
            mesh.normals = vec![
                Vec3::new(-3.0, 0.0, 0.0),
                Vec3::new(0.5, 0.0, 0.0),
                Vec3::new(0.0, -2.4, 0.0),
                Vec3::new(0.0, 6.3, 0.0),
                Vec3::new(0.0, 0.0, -10.0),
                Vec3::new(0.0, 0.0, 0.01),
            ];
        }
        mesh
    }

    #[test]
    fn cube_without_normals_stays_flat() {
        let (mesh, _) = build_mesh("cube", &cube(false), 0, DEFAULT_SMOOTH_ANGLE_DEG).unwrap();
        assert_eq!(mesh.vertices.len(), 24);
        assert_eq!(mesh.indices.len(), 36);
        for v in &mesh.vertices {
            let n = Vec3::from(v.normal);
            assert_eq!(n.abs().max_element(), 1.0, "normal {n} is not a face normal");
            // Convex.
            assert!(v.curvature > 0.0);
        }
        // At 180° everything is smooth: one vertex per corner position.
        let (smooth, _) = build_mesh("cube", &cube(false), 0, 180.0).unwrap();
        assert_eq!(smooth.vertices.len(), 8);
    }

    #[test]
    fn fine_sphere_without_normals_is_smooth() {
        let sphere = icosphere(1.0, 3);
        let (mesh, _) = build_mesh("sphere", &sphere, 0, DEFAULT_SMOOTH_ANGLE_DEG).unwrap();
        assert_eq!(mesh.vertices.len(), sphere.positions.len(), "one normal per position");
        for v in &mesh.vertices {
            let radial = Vec3::from(v.position).normalize();
            assert!(Vec3::from(v.normal).dot(radial) > 0.9999);
        }
    }

    #[test]
    fn given_normals_come_out_unit() {
        let (mesh, stats) = build_mesh("cube", &cube(true), 0, 60.0).unwrap();
        assert_eq!(stats.replaced_normals, 0);
        assert_eq!(mesh.vertices.len(), 24);
        assert_all_finite(&mesh);
    }

    #[test]
    fn zero_and_nan_normals_are_replaced() {
        let mut mesh = cube(true);
        mesh.normals[0] = Vec3::ZERO;
        mesh.normals[1] = Vec3::NAN;
        mesh.normals[2] = Vec3::new(f32::INFINITY, 0.0, 0.0);
        let (out, stats) = build_mesh("cube", &mesh, 0, 60.0).unwrap();
        assert_eq!(stats.replaced_normals, 18);
        assert_eq!(out.vertices.len(), 24);
        assert_all_finite(&out);
        // The replacement is the generated (flat) normal: -x for the first face.
        let v = out.vertices[out.indices[0] as usize];
        assert_eq!(v.normal, [-1.0, 0.0, 0.0]);
    }

    #[test]
    fn unwelded_seam_is_welded() {
        // Two triangles of a square that do not share position indices, only coordinates.
        let positions = vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::ZERO,
            Vec3::new(1.0, 1.0, -0.0),
            Vec3::Y,
        ];
        let mesh = IndexedMesh::from_triangles(positions, &[[0, 1, 2], [3, 4, 5]]);
        let (out, stats) = build_mesh("seam", &mesh, 0, 60.0).unwrap();
        assert_eq!(out.vertices.len(), 4);
        assert_eq!(stats.boundary_vertices, 4);
    }

    #[test]
    fn uv_is_flipped_and_splits_vertices() {
        let mut mesh = IndexedMesh::from_triangles(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
            &[[0, 1, 2], [2, 1, 3]],
        );
        mesh.uvs = vec![Vec2::new(0.25, 0.0), Vec2::new(0.5, 1.0)];
        mesh.triangles[0][0].uv = Some(0);
        mesh.triangles[1][0].uv = Some(1);
        let (out, _) = build_mesh("uv", &mesh, 3, 60.0).unwrap();
        assert_eq!(out.material, 3);
        assert_eq!(out.vertices[out.indices[0] as usize].uv, [0.25, 1.0]);
        assert_eq!(out.vertices[out.indices[3] as usize].uv, [0.5, 0.0]);
        assert_eq!(out.vertices[out.indices[1] as usize].uv, [0.0, 0.0]);
        // Position 2 appears with two different uvs: five vertices, not four.
        assert_eq!(out.vertices.len(), 5);
    }

    #[test]
    fn degenerate_triangles_are_dropped_and_counted() {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO];
        // A good one; a repeated index; a collinear one; one repeated only after welding.
        let mesh =
            IndexedMesh::from_triangles(positions, &[[0, 1, 2], [0, 0, 1], [0, 1, 3], [0, 4, 2]]);
        let (out, stats) = build_mesh("degenerate", &mesh, 0, 60.0).unwrap();
        assert_eq!(stats.degenerate_triangles, 3);
        assert_eq!(out.indices.len(), 3);
        // Only degenerate triangles: an empty mesh, not an error.
        let only = IndexedMesh::from_triangles(vec![Vec3::ZERO, Vec3::X], &[[0, 1, 1]]);
        let (out, stats) = build_mesh("empty", &only, 0, 60.0).unwrap();
        assert!(out.vertices.is_empty() && out.indices.is_empty());
        assert_eq!(stats.degenerate_triangles, 1);
    }

    #[test]
    fn collinear_and_obtuse_triangles_give_no_nan() {
        let mut pos = vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.5, 1e-9, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.5, 0.001, 0.0),
            Vec3::new(1.5, 0.0, 1e-4),
        ];
        pos.push(Vec3::new(1e-30, 0.0, 0.0));
        let tris = [
            [0, 1, 2], // collinear
            [0, 3, 1], // almost collinear
            [0, 1, 4],
            [0, 5, 1], // very obtuse
            [1, 6, 4], // very obtuse, not planar
            [0, 7, 4], // a tiny edge
            [1, 2, 4],
        ];
        let (out, stats) =
            build_mesh("slivers", &IndexedMesh::from_triangles(pos, &tris), 0, 60.0).unwrap();
        assert!(stats.degenerate_triangles >= 2);
        assert_all_finite(&out);
        assert!(out.vertices.iter().all(|v| v.curvature.abs() <= CURVATURE_LIMIT));
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let out_of_range = IndexedMesh::from_triangles(vec![Vec3::ZERO], &[[0, 1, 2]]);
        assert!(matches!(build_mesh("x", &out_of_range, 0, 60.0), Err(Error::Invalid { .. })));
        let nan = IndexedMesh::from_triangles(vec![Vec3::ZERO, Vec3::X, Vec3::NAN], &[[0, 1, 2]]);
        assert!(matches!(build_mesh("x", &nan, 0, 60.0), Err(Error::Invalid { .. })));
        let mut bad_normal = IndexedMesh::from_triangles(vec![Vec3::ZERO, Vec3::X, Vec3::Y], &[]);
        bad_normal.triangles.push([Corner::new(0).with_normal(0), Corner::new(1), Corner::new(2)]);
        assert!(build_mesh("x", &bad_normal, 0, 60.0).is_err());
        let fine = IndexedMesh::from_triangles(vec![Vec3::ZERO, Vec3::X, Vec3::Y], &[[0, 1, 2]]);
        assert!(build_mesh("x", &fine, 0, f32::NAN).is_err());
        assert!(build_mesh("x", &IndexedMesh::default(), 0, 60.0).is_ok());
    }

    #[test]
    fn face_normal_is_unit_or_none() {
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::Y), Some(Vec3::Z));
        assert_eq!(face_normal(Vec3::ZERO, Vec3::Y, Vec3::X), Some(-Vec3::Z));
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), None);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO), None);
        assert_eq!(face_normal(Vec3::ZERO, Vec3::X, Vec3::INFINITY), None);
        let tiny = face_normal(Vec3::ZERO, Vec3::X * 1e-20, Vec3::Y * 1e-20);
        assert_eq!(tiny, Some(Vec3::Z), "small but well-shaped triangles are fine");
    }

    fn area(points: &[Vec3], tris: &[[usize; 3]]) -> f32 {
        tris.iter()
            .map(|t| (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).z / 2.0)
            .sum()
    }

    #[test]
    fn ear_clipping_handles_concave_polygons() {
        // An L shape whose first corner is the reflex one: the fan from it would cover the notch.
        let l: Vec<Vec3> = [[1.0, 1.0], [1.0, 2.0], [0.0, 2.0], [0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]
            .iter()
            .map(|&[x, y]| Vec3::new(x, y, 0.0))
            .collect();
        let tris = triangulate_polygon(&l);
        assert_eq!(tris.len(), 4);
        assert!((area(&l, &tris) - 3.0).abs() < 1e-6);
        for t in &tris {
            let [a, b, c] = t.map(|i| l[i]);
            assert!((b - a).cross(c - a).z > 0.0, "winding kept, no inverted triangle: {t:?}");
        }
        // A convex polygon comes out as the fan from its first corner.
        let hex: Vec<Vec3> = (0..6)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 6.0;
                Vec3::new(a.cos(), 0.0, -a.sin())
            })
            .collect();
        assert_eq!(triangulate_polygon(&hex), vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]);
        // Degenerate polygons fall back to the fan, without panicking.
        assert_eq!(triangulate_polygon(&[Vec3::ZERO; 5]).len(), 3);
        assert_eq!(triangulate_polygon(&[Vec3::ZERO, Vec3::X]), Vec::<[usize; 3]>::new());
        // A huge concave polygon (a comb of 20,000 teeth) finishes quickly.
        let comb: Vec<Vec3> = (0..40_000)
            .map(|i| Vec3::new(i as f32, if i % 2 == 0 { 0.0 } else { 1.0 }, 0.0))
            .chain([Vec3::new(40_000.0, -1.0, 0.0), Vec3::new(-1.0, -1.0, 0.0)])
            .collect();
        let start = std::time::Instant::now();
        assert_eq!(triangulate_polygon(&comb).len(), comb.len() - 2);
        assert!(start.elapsed().as_secs_f32() < 5.0);
        let bowtie: Vec<Vec3> = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]
            .map(|[x, y]| Vec3::new(x, y, 0.0))
            .into();
        assert_eq!(triangulate_polygon(&bowtie).len(), 2);
    }
}
