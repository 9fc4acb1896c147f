//! Procedural meshes for tests, benchmarks and callers who need a quick shape.

use glam::{Vec2, Vec3};

use crate::error::Result;
use crate::scene::geometry::{build_mesh, Corner, IndexedMesh, DEFAULT_SMOOTH_ANGLE_DEG};
use crate::scene::Mesh;

/// A UV sphere with analytic normals and uvs: `segments` around, `rings` from pole to pole.
pub fn uv_sphere(center: Vec3, radius: f32, segments: u32, rings: u32) -> IndexedMesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut mesh = IndexedMesh::default();
    for ring in 0..=rings {
        let v = ring as f32 / rings as f32;
        let theta = v * std::f32::consts::PI;
        for segment in 0..=segments {
            let u = segment as f32 / segments as f32;
            let phi = u * std::f32::consts::TAU;
            // Exact poles and an exact seam: f32 sin(π) and sin(2π) are not 0, and positions
            // that differ by 1e-7 would not weld, leaving the sphere open.
            let phi = if segment == segments { 0.0 } else { phi };
            let normal = match ring {
                0 => Vec3::Y,
                r if r == rings => -Vec3::Y,
                _ => Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()),
            };
            mesh.positions.push(center + radius * normal);
            mesh.normals.push(normal);
            mesh.uvs.push(Vec2::new(u, 1.0 - v));
        }
    }
    let index = |ring: u32, segment: u32| ring * (segments + 1) + segment;
    let corner = |i: u32| Corner::new(i).with_normal(i).with_uv(i);
    for ring in 0..rings {
        for segment in 0..segments {
            let (a, b) = (index(ring, segment), index(ring, segment + 1));
            let (c, d) = (index(ring + 1, segment), index(ring + 1, segment + 1));
            // Counter-clockwise seen from outside; the pole rings' degenerate halves are dropped
            // by `build_mesh`.
            mesh.triangles.push([corner(a), corner(c), corner(d)]);
            mesh.triangles.push([corner(a), corner(d), corner(b)]);
        }
    }
    mesh
}

/// A planar quad `origin`, `origin + u`, `origin + u + v`, `origin + v` (counter-clockwise
/// seen from where `u × v` points), with uv (0, 1) at `origin` and (1, 0) at `origin + u + v`
/// in OBJ convention, so the texture's top-left texel lies at `origin + v`.
pub fn quad(origin: Vec3, u: Vec3, v: Vec3) -> IndexedMesh {
    let positions = vec![origin, origin + u, origin + u + v, origin + v];
    let normal = u.cross(v).normalize_or_zero();
    let uvs =
        vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    let corner = |i: u32| Corner::new(i).with_normal(0).with_uv(i);
    IndexedMesh {
        positions,
        normals: vec![normal],
        uvs,
        colors: Vec::new(),
        triangles: vec![[corner(0), corner(1), corner(2)], [corner(0), corner(2), corner(3)]],
    }
}

/// An axis-aligned box without normals (they are generated: flat faces, sharp edges).
pub fn cuboid(min: Vec3, max: Vec3) -> IndexedMesh {
    let p = |i: u32| {
        Vec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        )
    };
    let positions = (0..8).map(p).collect();
    // Two counter-clockwise triangles per face, seen from outside.
    let faces: [[u32; 4]; 6] =
        [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]];
    let triangles: Vec<[u32; 3]> =
        faces.iter().flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]]).collect();
    IndexedMesh::from_triangles(positions, &triangles)
}

/// Preprocesses an [`IndexedMesh`] with the default smoothing angle into a [`Mesh`].
pub fn mesh(name: &str, indexed: &IndexedMesh, material: usize) -> Result<Mesh> {
    build_mesh(name, indexed, material, DEFAULT_SMOOTH_ANGLE_DEG).map(|(mesh, _)| mesh)
}

/// A benchmark scene of about `triangles` triangles: a square grid of smooth UV spheres in
/// three materials, under the default lights, each sphere finely enough tessellated that the
/// grid has the count (±10 %). Deterministic.
pub fn benchmark_scene(triangles: usize) -> Result<crate::scene::Scene> {
    use crate::scene::{Lights, Material, Scene};
    // k × k spheres of s segments and s / 2 rings: 2 · s · (s / 2) triangles each (less the
    // dropped pole halves), about s² per sphere.
    let spheres_per_side = ((triangles as f64 / 4096.0).sqrt().ceil() as usize).clamp(1, 32);
    let count = spheres_per_side * spheres_per_side;
    let per_sphere = (triangles / count).max(32);
    let segments = ((per_sphere as f64).sqrt().round() as u32).max(6);
    let mut meshes = Vec::with_capacity(count);
    for i in 0..count {
        let (x, y) = ((i % spheres_per_side) as f32, (i / spheres_per_side) as f32);
        let center = Vec3::new(x * 2.2, y * 2.2, 0.0);
        let sphere = uv_sphere(center, 1.0, segments, segments / 2);
        meshes.push(mesh(&format!("sphere {i}"), &sphere, i % 3)?);
    }
    let colors = [[0.31, 0.53, 0.41], [0.81, 0.34, 0.40], [0.22, 0.04, 0.02]];
    let materials = colors
        .iter()
        .enumerate()
        .map(|(i, c)| Material { name: format!("bench {i}"), diffuse: *c, ..Material::default() })
        .collect();
    Ok(Scene { meshes, materials, textures: Vec::new(), lights: Lights::default() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benchmark_scenes_have_about_the_triangles_asked_for() {
        for n in [10_000, 100_000, 1_000_000] {
            let scene = benchmark_scene(n).unwrap();
            let t = scene.triangle_count() as f64;
            assert!((t / n as f64 - 1.0).abs() < 0.1, "{n}: {t} triangles");
        }
    }
}
