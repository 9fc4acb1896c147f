//! The property the fuzz targets (`fuzz_targets/load_obj.rs`, `fuzz_targets/load_gltf.rs`)
//! and the regular test suite (`tests/fuzz_corpus.rs`) check on any input: loading it as an
//! OBJ (with an MTL and a texture cut from its tail), or as a glTF (with an external buffer
//! cut from its tail), and preprocessing it either fails with a one-line asset or input
//! error, or gives a scene that is renderable as it stands (the object-space lines' edge
//! records included). Never a panic.
//!
//! An OBJ input is `OBJ [MTL_MARK MTL [TEXTURE_MARK TEXTURE]]`: the OBJ may say `mtllib m.mtl`
//! and the MTL `map_Kd t.png` to reach the other two parts. A glTF input is `GLTF [BIN_MARK
//! BIN]`: the `.gltf` or `.glb` may name the file `m.bin` as a buffer's or an image's URI.

use glam::Vec3;
use gongbi::ground_truth::{contour_edges, EdgeThresholds};
use gongbi::{Camera, Error};

/// Where the MTL part begins.
pub const MTL_MARK: &[u8] = b"\n#--mtl--\n";
/// Where the texture part begins.
pub const TEXTURE_MARK: &[u8] = b"\n#--tex--\n";
/// Where a glTF input's external file begins.
#[cfg(feature = "gltf")]
pub const BIN_MARK: &[u8] = b"\n#--bin--\n";

/// `data` before and after the first `mark` (all of it and nothing without one).
pub fn split<'a>(data: &'a [u8], mark: &[u8]) -> (&'a [u8], &'a [u8]) {
    match data.windows(mark.len()).position(|w| w == mark) {
        Some(at) => (&data[..at], &data[at + mark.len()..]),
        None => (data, &[]),
    }
}

/// Limits an input may go over, from its first byte: each refusal is one line too.
fn tight(data: &[u8], model: &[u8]) -> gongbi::LoadLimits {
    let k = u64::from(data.first().copied().unwrap_or(0));
    gongbi::LoadLimits {
        max_model_bytes: model.len() as u64 / 2 + k,
        max_image_bytes: 16 * k,
        max_texture_pixels: k / 4,
        max_triangles: k / 8,
    }
}

/// Checks that `result` is a scene or a one-line asset or input error (never a panic the
/// loader caught, which would hide a bug from the fuzzer); the scene, if any.
fn loaded(
    result: gongbi::Result<(gongbi::Scene, gongbi::obj::LoadReport)>,
) -> Option<gongbi::Scene> {
    match result {
        Ok((scene, _report)) => Some(scene),
        Err(e @ (Error::Asset { .. } | Error::Invalid { .. })) => {
            let message = e.to_string();
            assert!(!message.contains('\n'), "a message of more than one line: {message:?}");
            assert!(!message.contains("failed on this file"), "a caught panic: {message}");
            None
        }
        Err(e) => panic!("the loader failed with neither an asset nor an input error: {e}"),
    }
}

/// Loads and preprocesses `data` as a glTF; panics where the property breaks.
#[cfg(feature = "gltf")]
pub fn check_gltf(data: &[u8]) {
    let (gltf, bin) = split(data, BIN_MARK);
    let files = |name: &str| (name == "m.bin").then(|| bin.to_vec());
    let load = |limits| gongbi::gltf::load_gltf_from_memory("fuzz.gltf", gltf, files, &limits);
    loaded(load(tight(data, gltf)));
    if let Some(scene) = loaded(load(gongbi::LoadLimits::default())) {
        check_scene(&scene);
    }
}

/// Loads and preprocesses `data` as an OBJ; panics where the property breaks.
pub fn check(data: &[u8]) {
    let (obj, rest) = split(data, MTL_MARK);
    let (mtl, texture) = split(rest, TEXTURE_MARK);
    let files = |name: &str| match name {
        "m.mtl" => Some(mtl.to_vec()),
        "t.png" => Some(texture.to_vec()),
        _ => None,
    };
    let load =
        |limits| gongbi::obj::load_obj_from_memory_with_limits("fuzz.obj", obj, files, &limits);
    loaded(load(tight(data, obj)));
    if let Some(scene) = loaded(load(gongbi::LoadLimits::default())) {
        check_scene(&scene);
    }
}

/// The property of a loaded scene: the renderer takes it as it is, and everything the frame
/// derives from it is finite and in range.
fn check_scene(scene: &gongbi::Scene) {
    // What the loader gives is what the renderer takes, unchanged.
    if let Err(e) = gongbi::gpu_scene::validate(scene) {
        panic!("the loader made a scene the renderer refuses: {e}");
    }
    for mesh in &scene.meshes {
        assert_eq!(mesh.indices.len() % 3, 0);
        assert!(mesh.material < scene.materials.len().max(1));
        for &index in &mesh.indices {
            assert!((index as usize) < mesh.vertices.len(), "index {index} out of range");
        }
        for v in &mesh.vertices {
            assert!(v.position.iter().all(|x| x.is_finite()), "position {:?}", v.position);
            assert!(v.uv.iter().all(|x| x.is_finite()), "uv {:?}", v.uv);
            assert!(v.curvature.is_finite(), "curvature {}", v.curvature);
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-3, "normal {n} is not unit length");
        }
    }
    for texture in &scene.textures {
        assert_eq!(texture.rgba8.len(), texture.width as usize * texture.height as usize * 4);
    }
    // A camera frames whatever came out (huge, tiny or flat), and the object-space line
    // extraction (adjacency, facet normals) runs on it.
    if let Some(camera) = Camera::framing_scene(scene, 1.0) {
        let finite = |v: Vec3| v.is_finite();
        assert!(finite(camera.eye) && finite(camera.target), "{camera:?}");
        assert!(camera.near > 0.0 && camera.far > camera.near, "{camera:?}");
        let _ = contour_edges(scene, camera.eye, &EdgeThresholds::default());
    }
    // The contour pass's edge records index only positions that exist.
    let meshes = scene
        .meshes
        .iter()
        .map(|m| (m.vertices.iter().map(|v| v.position), &m.indices[..], m.material));
    if let Some(edges) = gongbi::contours::records(meshes) {
        let mask = gongbi::shaders::shared::CONTOUR_VERTEX_MASK;
        for r in &edges.records {
            let ends = [r.0[0] & mask, r.0[1] & mask, r.0[2], r.0[3]];
            assert!(ends.iter().all(|&i| (i as usize) < edges.positions.len()), "{r:?}");
        }
    }
}
