//! Shared test set-up: a validated context per test, scenes, and validation checks.

#![allow(dead_code)]

pub mod gltf;

use std::sync::Arc;

use ash::vk;
use glam::Vec3;
use gongbi::context::ValidationLog;
use gongbi::scene::{Lights, Material, Scene};
use gongbi::{Camera, Context, ContextDesc, Renderer, RendererDesc, Style};

/// A context with validation and synchronization validation on. `GONGBI_DEVICE` picks the
/// device as for the CLI.
pub fn context() -> Arc<Context> {
    let desc = ContextDesc { validation: true, ..ContextDesc::from_env() };
    Arc::new(Context::new(&desc).unwrap_or_else(|e| panic!("cannot create a Vulkan context: {e}")))
}

/// Fails the test on any validation message.
pub fn assert_silent(log: &ValidationLog) {
    let messages = log.messages();
    assert!(
        messages.is_empty(),
        "{} validation messages:\n{}",
        messages.len(),
        messages.join("\n")
    );
}

/// A renderer for `scene` at `width` × `height` with `style`.
pub fn renderer(
    ctx: &Arc<Context>,
    scene: &Scene,
    width: u32,
    height: u32,
    style: Style,
) -> Renderer {
    let desc = RendererDesc {
        extent: vk::Extent2D { width, height },
        target_format: vk::Format::R8G8B8A8_SRGB,
        style,
        ..RendererDesc::default()
    };
    let mut renderer = Renderer::new(ctx.clone(), &desc).expect("renderer");
    renderer.set_scene(scene).expect("scene");
    renderer
}

/// A camera on +z looking at the origin, y up.
pub fn front_camera(distance: f32, fov_y_deg: f32) -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, distance),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg,
        near: distance * 0.1,
        far: distance * 10.0,
        projection: Default::default(),
    }
}

/// A V-groove along y whose faces meet at `opening_deg`, opening towards +z.
pub fn groove(opening_deg: f32) -> gongbi::geometry::IndexedMesh {
    let half = (opening_deg * 0.5).to_radians();
    let (s, c) = (half.sin(), half.cos());
    let positions = vec![
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(-s, -1.0, c),
        Vec3::new(-s, 1.0, c),
        Vec3::new(s, -1.0, c),
        Vec3::new(s, 1.0, c),
    ];
    // Counter-clockwise seen from inside the groove (from +z).
    gongbi::geometry::IndexedMesh::from_triangles(
        positions,
        &[[0, 1, 3], [0, 3, 2], [0, 4, 5], [0, 5, 1]],
    )
}

/// A scene of one mesh and one material.
pub fn one_mesh_scene(mesh: gongbi::scene::Mesh, material: Material, lights: Lights) -> Scene {
    Scene { meshes: vec![mesh], materials: vec![material], textures: Vec::new(), lights }
}

/// A sphere of `segments` × `segments / 2` and a cube beside it, of two materials, `scale`
/// times a unit-sized arrangement around the origin.
pub fn sphere_and_cube(scale: f32, segments: u32) -> Scene {
    let sphere = gongbi::shapes::uv_sphere(
        Vec3::new(-0.4, 0.0, 0.0) * scale,
        0.5 * scale,
        segments,
        segments / 2,
    );
    let cube = gongbi::shapes::cuboid(
        Vec3::new(0.1, -0.4, -0.4) * scale,
        Vec3::new(0.9, 0.4, 0.4) * scale,
    );
    Scene {
        meshes: vec![
            gongbi::shapes::mesh("sphere", &sphere, 0).unwrap(),
            gongbi::shapes::mesh("cube", &cube, 1).unwrap(),
        ],
        materials: vec![
            Material::default(),
            Material { diffuse: [0.7, 0.3, 0.2], ..Material::default() },
        ],
        textures: Vec::new(),
        lights: Lights::default(),
    }
}

/// 400 small bumps at seeded directions on the unit sphere, each with a sign: a scan's noise
/// (a fixed linear congruential sequence: the same bumps every run). See [`scan_noise`].
pub fn scan_bumps() -> Vec<(Vec3, f32)> {
    let mut state = 0x2545_f491_u64;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) as f32) / (1u64 << 31) as f32
    };
    (0..400)
        .map(|_| {
            let z = next() * 2.0 - 1.0;
            let phi = next() * std::f32::consts::TAU;
            let r = (1.0 - z * z).sqrt();
            (Vec3::new(r * phi.cos(), r * phi.sin(), z), next() * 2.0 - 1.0)
        })
        .collect()
}

/// The sum of `bumps` at the unit direction `d`, each about 4° across: a radius displaced by
/// a small multiple of it is a scanned sphere.
pub fn scan_noise(bumps: &[(Vec3, f32)], d: Vec3) -> f32 {
    bumps.iter().map(|&(c, sign)| sign * (-(1.0 - d.dot(c)) / 0.0012).exp()).sum()
}

/// A unit UV sphere of `segments` × `rings` named `name`, each point moved to `radius(d)` along
/// its direction `d`, without normals (the loader makes them, as for a scan).
pub fn displaced_sphere(
    name: &str,
    segments: u32,
    rings: u32,
    radius: impl Fn(Vec3) -> f32,
) -> gongbi::scene::Mesh {
    let smooth = gongbi::shapes::uv_sphere(Vec3::ZERO, 1.0, segments, rings);
    let positions: Vec<Vec3> = smooth
        .positions
        .iter()
        .map(|&p| {
            let d = p.normalize();
            d * radius(d)
        })
        .collect();
    let triangles: Vec<[u32; 3]> = smooth.triangles.iter().map(|t| t.map(|c| c.position)).collect();
    let indexed = gongbi::geometry::IndexedMesh::from_triangles(positions, &triangles);
    gongbi::shapes::mesh(name, &indexed, 0).unwrap()
}

/// The process's resident set in MiB, from `/proc/self/status` (0 where there is none).
pub fn resident_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(0.0, |kib| kib / 1024.0)
}
