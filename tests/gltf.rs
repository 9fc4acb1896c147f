//! glTF 2.0 loading (SPEC §6): the same mesh through the OBJ and glTF paths gives the same
//! frame; node hierarchies, shared meshes, textures, occlusion, primitive modes, index types,
//! sparse accessors and cameras; and every refusal, one line naming the file.

mod common;

use std::path::{Path, PathBuf};

use common::gltf::{png, Writer};
use glam::Vec3;
use gongbi::gltf::load_gltf_from_memory;
use gongbi::obj::LoadReport;
use gongbi::{Camera, LoadLimits, Scene, Style};
use serde_json::json;

/// Loads `bytes` as the glTF `name`, with `files` beside it.
fn load(
    name: &str,
    bytes: &[u8],
    files: &[(&str, Vec<u8>)],
) -> gongbi::Result<(Scene, LoadReport)> {
    load_gltf_from_memory(
        name,
        bytes,
        |wanted| files.iter().find(|(n, _)| *n == wanted).map(|(_, b)| b.clone()),
        &LoadLimits::default(),
    )
}

/// The refusal of `bytes`, checked to be one line naming the file.
fn refusal(bytes: &[u8], files: &[(&str, Vec<u8>)]) -> String {
    let message = match load("bad.gltf", bytes, files) {
        Ok(_) => panic!("the file loads, and should not"),
        Err(e) => e.to_string(),
    };
    assert!(message.contains("bad.gltf") && !message.contains('\n'), "{message}");
    message
}

/// The built-in scene's OBJ written as glTF: one primitive per OBJ object/material, the same
/// triangles, positions, normals and texture coordinates, a material per MTL material with its
/// texture; the meshes under a root node with two identity levels.
fn default_scene_as_gltf() -> Writer {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let options = tobj::LoadOptions { single_index: true, ..Default::default() };
    let (models, materials) = tobj::load_obj(dir.join("default_scene.obj"), &options).unwrap();
    let materials = materials.unwrap();
    let mut w = Writer::new();
    for m in &materials {
        let kd = m.diffuse.unwrap();
        let mut pbr = json!({ "baseColorFactor": [kd[0], kd[1], kd[2], 1.0] });
        if let Some(texture) = &m.diffuse_texture {
            let png = std::fs::read(dir.join(texture)).unwrap();
            let view = w.view(&png);
            let image = w.push("images", json!({ "bufferView": view, "mimeType": "image/png" }));
            let texture = w.push("textures", json!({ "source": image }));
            pbr["baseColorTexture"] = json!({ "index": texture });
        }
        w.push("materials", json!({ "name": m.name, "pbrMetallicRoughness": pbr }));
    }
    let mut children = Vec::new();
    for model in &models {
        let mesh = &model.mesh;
        let position = w.floats(&mesh.positions, "VEC3");
        let normal = w.floats(&mesh.normals, "VEC3");
        let indices = w.indices(&mesh.indices, 5125);
        let mut attributes = json!({ "POSITION": position, "NORMAL": normal });
        if !mesh.texcoords.is_empty() {
            // OBJ's v runs up the image, glTF's down.
            let uvs: Vec<f32> =
                mesh.texcoords.chunks_exact(2).flat_map(|uv| [uv[0], 1.0 - uv[1]]).collect();
            attributes["TEXCOORD_0"] = json!(w.floats(&uvs, "VEC2"));
        }
        let primitive = json!({ "attributes": attributes,
                                "indices": indices, "material": mesh.material_id.unwrap() });
        let m = w.push("meshes", json!({ "name": model.name, "primitives": [primitive] }));
        children.push(w.push("nodes", json!({ "mesh": m })));
    }
    let group = w.push("nodes", json!({ "children": children }));
    let root = w.push(
        "nodes",
        json!({ "children": [group], "matrix":
        [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0] }),
    );
    w.scene(&[root]);
    w
}

#[test]
fn the_built_in_scene_as_gltf_is_the_same_scene_and_frame() {
    let (obj, _) = gongbi::default_scene::load().unwrap();
    let w = default_scene_as_gltf();
    let glb = load("scene.glb", &w.glb(), &[]).expect("the .glb loads").0;
    let embedded = load("scene.gltf", &w.gltf_embedded(), &[]).expect("the data URI loads").0;
    let external =
        load("scene.gltf", &w.gltf_external("scene.bin"), &[("scene.bin", w.bin.clone())])
            .expect("the external buffer loads")
            .0;
    for scene in [&glb, &embedded, &external] {
        assert_eq!(scene.meshes.len(), obj.meshes.len());
        for (a, b) in scene.meshes.iter().zip(&obj.meshes) {
            assert_eq!(a.vertices, b.vertices, "mesh {}: the vertices differ", b.name);
            assert_eq!(a.indices, b.indices, "mesh {}: the triangles differ", b.name);
            assert_eq!(a.material, b.material);
        }
        let names =
            |s: &Scene| s.materials.iter().map(|m| (m.name.clone(), m.diffuse)).collect::<Vec<_>>();
        assert_eq!(names(scene), names(&obj));
    }

    let ctx = common::context();
    let (w, h) = (256, 192);
    let camera = gongbi::Camera::framing_scene(&obj, w as f32 / h as f32).unwrap();
    let mut renderer = common::renderer(&ctx, &obj, w, h, Style::gongbi());
    let from_obj = renderer.render(&camera).unwrap();
    renderer.set_scene(&glb).unwrap();
    let from_gltf = renderer.render(&camera).unwrap();
    let differing = from_obj.pixels().zip(from_gltf.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} pixels differ between the OBJ and the glTF frame");
    common::assert_silent(&ctx.validation());
}

/// A unit cube's 8 corners and 12 counter-clockwise triangles.
fn cube() -> (Vec<[f32; 3]>, Vec<u32>) {
    let corners = (0..8)
        .map(|i| [(i & 1) as f32 - 0.5, ((i >> 1) & 1) as f32 - 0.5, ((i >> 2) & 1) as f32 - 0.5])
        .collect();
    let faces = [
        [1, 3, 7, 5], // +x
        [0, 4, 6, 2], // -x
        [2, 6, 7, 3], // +y
        [0, 1, 5, 4], // -y
        [4, 5, 7, 6], // +z
        [0, 2, 3, 1], // -z
    ];
    let triangles = faces.iter().flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]]).collect();
    (corners, triangles)
}

/// Whether every triangle of `mesh` faces away from `center` (counter-clockwise seen from
/// outside), with its vertex normals on the same side.
fn faces_outward(mesh: &gongbi::scene::Mesh, center: Vec3) -> bool {
    mesh.indices.chunks_exact(3).all(|t| {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(mesh.vertices[t[k] as usize].position));
        let n = (b - a).cross(c - a);
        let outward = ((a + b + c) / 3.0 - center).dot(n) > 0.0;
        let normals = t.iter().all(|&i| Vec3::from(mesh.vertices[i as usize].normal).dot(n) > 0.0);
        outward && normals
    })
}

#[test]
fn a_two_level_hierarchy_places_a_shared_mesh_at_each_node() {
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let cube = w.triangle_mesh(&corners, &triangles, None);
    let left = w.push("nodes", json!({ "mesh": cube, "translation": [-2.0, 0.0, 0.0] }));
    // Mirrored: its triangles must be turned over to stay counter-clockwise from outside.
    let right = w.push(
        "nodes",
        json!({ "mesh": cube, "translation": [2.0, 0.0, 0.0],
                                         "scale": [-1.0, 1.0, 1.0] }),
    );
    let root = w.push(
        "nodes",
        json!({ "children": [left, right], "translation": [0.0, 1.0, 0.0],
                                        "scale": [2.0, 2.0, 2.0] }),
    );
    w.scene(&[root]);
    let (scene, _) = load("two.glb", &w.glb(), &[]).expect("loads");
    assert_eq!(scene.meshes.len(), 1, "the mesh once, drawn at each node that uses it");
    assert_eq!(scene.meshes[0].instances.len(), 2);
    assert_eq!(scene.materials.len(), 1);
    assert_eq!(scene.triangle_count(), 24);
    let flattened = scene.flattened();
    assert_eq!(flattened.meshes.len(), 2);
    for (mesh, x) in flattened.meshes.iter().zip([-4.0, 4.0]) {
        let bounds =
            gongbi::scene::Bounds::of_points(mesh.vertices.iter().map(|v| Vec3::from(v.position)))
                .unwrap();
        let center = Vec3::new(x, 1.0, 0.0);
        assert!((bounds.center() - center).length() < 1e-5, "{bounds:?}");
        assert!((bounds.max - bounds.min - Vec3::splat(2.0)).length() < 1e-5, "{bounds:?}");
        assert!(faces_outward(mesh, center), "the node at x = {x} turned its faces inward");
        assert_eq!(mesh.indices.len(), 36);
    }
}

/// Indices and their component type.
type Indices = (Vec<u32>, u32);

#[test]
fn strips_fans_index_types_and_sparse_accessors() {
    let quad = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
    let area = |scene: &Scene| -> f32 {
        scene
            .meshes
            .iter()
            .flat_map(|m| {
                m.indices.chunks_exact(3).map(move |t| {
                    let [a, b, c] =
                        [0, 1, 2].map(|k| Vec3::from(m.vertices[t[k] as usize].position));
                    (b - a).cross(c - a).z * 0.5 // signed: positive when counter-clockwise from +z
                })
            })
            .sum()
    };
    // (mode, indices): triangles over u8, u16 and u32 indices, a strip, a fan, no indices.
    let cases: [(u32, Option<Indices>); 6] = [
        (4, Some((vec![0, 1, 2, 0, 2, 3], 5121))),
        (4, Some((vec![0, 1, 2, 0, 2, 3], 5123))),
        (4, Some((vec![0, 1, 2, 0, 2, 3], 5125))),
        (5, Some((vec![0, 1, 3, 2], 5123))),
        (6, Some((vec![0, 1, 2, 3], 5121))),
        (5, None),
    ];
    for (mode, indices) in cases {
        let mut w = Writer::new();
        let positions: Vec<f32> = match mode {
            // Without indices, a strip of the corners in strip order.
            5 if indices.is_none() => [0, 1, 3, 2].iter().flat_map(|&i: &usize| quad[i]).collect(),
            _ => quad.iter().flatten().copied().collect(),
        };
        let position = w.floats(&positions, "VEC3");
        let mut primitive = json!({ "attributes": { "POSITION": position }, "mode": mode });
        if let Some((indices, component)) = &indices {
            primitive["indices"] = json!(w.indices(indices, *component));
        }
        let mesh = w.push("meshes", json!({ "primitives": [primitive] }));
        let node = w.push("nodes", json!({ "mesh": mesh }));
        w.scene(&[node]);
        let (scene, _) =
            load("quad.glb", &w.glb(), &[]).unwrap_or_else(|e| panic!("mode {mode}: {e}"));
        assert!(
            (area(&scene) - 1.0).abs() < 1e-6,
            "mode {mode} {indices:?}: area {}",
            area(&scene)
        );
    }

    // A sparse accessor moves corner 2 of the quad from (1, 1) to (2, 2).
    let mut w = Writer::new();
    let flat: Vec<f32> = quad.iter().flatten().copied().collect();
    let position = w.floats(&flat, "VEC3");
    let sparse_indices = w.view(&[2u8]);
    let sparse_values =
        w.view(&[2.0f32, 2.0, 0.0].iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<_>>());
    w.json["accessors"][position]["sparse"] = json!({ "count": 1,
        "indices": { "bufferView": sparse_indices, "componentType": 5121 },
        "values": { "bufferView": sparse_values } });
    w.json["accessors"][position]["max"] = json!([2.0, 2.0, 0.0]);
    let indices = w.indices(&[0, 1, 2, 0, 2, 3], 5121);
    let mesh = w.push(
        "meshes",
        json!({ "primitives": [{ "attributes": { "POSITION": position }, "indices": indices }] }),
    );
    let node = w.push("nodes", json!({ "mesh": mesh }));
    w.scene(&[node]);
    let (scene, _) = load("sparse.glb", &w.glb(), &[]).expect("the sparse accessor loads");
    assert!((area(&scene) - 2.0).abs() < 1e-6, "area {}", area(&scene));
}

/// A square facing +z, 2 units across, with uvs covering a texture once.
fn textured_square(w: &mut Writer, material: usize) -> usize {
    let position =
        w.floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0], "VEC3");
    // glTF's uv (0, 0) is the image's top left.
    let uv = w.floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0], "VEC2");
    let indices = w.indices(&[0, 1, 2, 0, 2, 3], 5121);
    let primitive = json!({ "attributes": { "POSITION": position, "TEXCOORD_0": uv },
                            "indices": indices, "material": material });
    let mesh = w.push("meshes", json!({ "primitives": [primitive] }));
    let node = w.push("nodes", json!({ "mesh": mesh }));
    w.scene(&[node]);
    mesh
}

/// The same square as OBJ text (its uvs in OBJ's bottom-left convention) using `material`.
fn obj_square(mtl: &str) -> String {
    format!(
        "mtllib square.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
         usemtl {mtl}\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
    )
}

/// A 2 × 2 texture of four colours (sRGB).
const TEXELS: [u8; 16] = [200, 40, 40, 255, 40, 200, 40, 255, 40, 40, 200, 255, 220, 220, 40, 255];

/// Renders two scenes from the front and returns how many pixels differ.
fn differing_pixels(a: &Scene, b: &Scene) -> usize {
    let ctx = common::context();
    let camera = common::front_camera(4.0, 40.0);
    let mut renderer = common::renderer(&ctx, a, 128, 128, Style::gongbi());
    let first = renderer.render(&camera).unwrap();
    renderer.set_scene(b).unwrap();
    let second = renderer.render(&camera).unwrap();
    common::assert_silent(&ctx.validation());
    first.pixels().zip(second.pixels()).filter(|(x, y)| x != y).count()
}

#[test]
fn base_colour_texture_times_factor_is_the_diffuse_colour() {
    let mut w = Writer::new();
    let image = w.view(&png(2, 2, &TEXELS));
    w.push("images", json!({ "bufferView": image, "mimeType": "image/png" }));
    w.push("samplers", json!({ "magFilter": 9728, "minFilter": 9728 }));
    w.push("textures", json!({ "source": 0, "sampler": 0 }));
    let material = w.push(
        "materials",
        json!({ "name": "silk", "pbrMetallicRoughness":
        { "baseColorFactor": [0.5, 1.0, 1.0, 1.0], "baseColorTexture": { "index": 0 } } }),
    );
    textured_square(&mut w, material);
    let (gltf, report) = load("box.glb", &w.glb(), &[]).expect("loads");
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    let m = &gltf.materials[0];
    assert_eq!((m.name.as_str(), m.diffuse), ("silk", [0.5, 1.0, 1.0]));
    let texture = &gltf.textures[m.diffuse_texture.expect("a diffuse texture")];
    assert_eq!((texture.width, texture.height, &texture.rgba8[..]), (2, 2, &TEXELS[..]));
    assert_eq!(texture.filter, gongbi::scene::Filter::Nearest);

    // The OBJ path's map_Kd (checked against the CPU reference in tests/shading.rs) paints
    // the same frame.
    let mtl = "newmtl silk\nKd 0.5 1 1\nmap_Kd tex.png\n";
    let (mut obj, _) = gongbi::obj::load_obj_from_memory(
        "square.obj",
        obj_square("silk").as_bytes(),
        |n| match n {
            "square.mtl" => Some(mtl.as_bytes().to_vec()),
            "tex.png" => Some(png(2, 2, &TEXELS)),
            _ => None,
        },
    )
    .unwrap();
    obj.textures[0].filter = gongbi::scene::Filter::Nearest;
    assert_eq!(differing_pixels(&obj, &gltf), 0);
}

#[test]
fn the_occlusion_texture_red_channel_is_the_ambient_factor() {
    // R varies; G and B are noise the occlusion must not read.
    let texels = [64, 250, 3, 255, 128, 0, 255, 255, 255, 9, 9, 255, 0, 200, 100, 255];
    let mut w = Writer::new();
    let image = w.view(&png(2, 2, &texels));
    w.push("images", json!({ "bufferView": image, "mimeType": "image/png" }));
    w.push("textures", json!({ "source": 0 }));
    let material = w.push(
        "materials",
        json!({ "name": "shade", "occlusionTexture": { "index": 0 },
        "pbrMetallicRoughness": { "baseColorFactor": [0.9, 0.6, 0.3, 1.0] } }),
    );
    textured_square(&mut w, material);
    let (gltf, _) = load("ao.glb", &w.glb(), &[]).expect("loads");
    let m = &gltf.materials[0];
    assert_eq!(m.ambient_factor, 1.0);
    let ao = &gltf.textures[m.ambient_texture.expect("an ambient texture")];
    let grey: Vec<u8> = texels.chunks(4).flat_map(|t| [t[0], t[0], t[0], 255]).collect();
    assert_eq!(ao.rgba8, grey, "k_a is R, stored grey");

    // The OBJ path's map_Ka of the same grey texture paints the same frame.
    let mtl = "newmtl shade\nKd 0.9 0.6 0.3\nmap_Ka ao.png\n";
    let (obj, _) = gongbi::obj::load_obj_from_memory(
        "square.obj",
        obj_square("shade").as_bytes(),
        |n| match n {
            "square.mtl" => Some(mtl.as_bytes().to_vec()),
            "ao.png" => Some(png(2, 2, &grey)),
            _ => None,
        },
    )
    .unwrap();
    assert_eq!(differing_pixels(&obj, &gltf), 0);

    // strength 0.5 halves the occlusion: 1 + 0.5 (R - 1).
    w.json["materials"][0]["occlusionTexture"]["strength"] = json!(0.5);
    let (half, _) = load("ao.glb", &w.glb(), &[]).unwrap();
    let ao = &half.textures[half.materials[0].ambient_texture.unwrap()];
    let expected: Vec<u8> = texels
        .chunks(4)
        .flat_map(|t| {
            let v = ((1.0 + 0.5 * (f32::from(t[0]) / 255.0 - 1.0)) * 255.0).round() as u8;
            [v, v, v, 255]
        })
        .collect();
    assert_eq!(ao.rgba8, expected);
}

#[test]
fn missing_normals_are_generated_and_bad_ones_replaced() {
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let flat: Vec<f32> = corners.iter().flatten().copied().collect();
    let position = w.floats(&flat, "VEC3");
    // Zero, NaN and infinite normals (BoxBadNormals' kind), then a proper one.
    let bad: Vec<f32> = (0..8)
        .flat_map(|i| match i % 4 {
            0 => [0.0, 0.0, 0.0],
            1 => [f32::NAN, 0.0, 0.0],
            2 => [f32::INFINITY, 0.0, 0.0],
            _ => corners[i],
        })
        .collect();
    let normal = w.floats(&bad, "VEC3");
    let indices = w.indices(&triangles, 5123);
    let mesh = w.push(
        "meshes",
        json!({ "primitives": [
        { "attributes": { "POSITION": position, "NORMAL": normal }, "indices": indices },
        { "attributes": { "POSITION": position }, "indices": indices } ] }),
    );
    let node = w.push("nodes", json!({ "mesh": mesh }));
    w.scene(&[node]);
    let (scene, report) = load("bad-normals.glb", &w.glb(), &[]).expect("loads with a warning");
    assert!(report.warnings.iter().any(|w| w.contains("zero or NaN")), "{:?}", report.warnings);
    assert_eq!(scene.meshes.len(), 2);
    for mesh in &scene.meshes {
        for v in &mesh.vertices {
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-5, "normal {n}");
        }
    }
    // Without normals, the cube's generated ones are its faces' (its edges are 90°).
    assert!(faces_outward(&scene.meshes[1], Vec3::ZERO));
    assert_eq!(scene.meshes[1].vertices.len(), 24);
}

#[test]
fn the_files_cameras_are_read_in_the_hierarchys_order() {
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let cube = w.triangle_mesh(&corners, &triangles, None);
    let mesh = w.push("nodes", json!({ "mesh": cube }));
    w.push("cameras", json!({ "type": "perspective", "perspective": { "yfov": 0.6, "znear": 0.1, "zfar": 50.0 } }));
    w.push(
        "cameras",
        json!({ "type": "perspective", "perspective": { "yfov": 0.8, "znear": 0.2 } }),
    );
    w.push("cameras", json!({ "type": "orthographic", "orthographic": { "xmag": 1.0, "ymag": 1.0, "znear": 0.1, "zfar": 10.0 } }));
    // Camera 0 on +z looking at the origin; camera 1 under a parent that turns it to +x.
    let front = w.push("nodes", json!({ "camera": 0, "translation": [0.0, 0.0, 5.0] }));
    let side = w.push("nodes", json!({ "camera": 1, "translation": [0.0, 0.0, 4.0] }));
    let turn = std::f32::consts::FRAC_1_SQRT_2;
    let turned = w.push("nodes", json!({ "children": [side], "rotation": [0.0, turn, 0.0, turn] }));
    let ortho = w.push("nodes", json!({ "camera": 2 }));
    w.scene(&[mesh, front, turned, ortho]);
    let (_, report) = load("cameras.glb", &w.glb(), &[]).expect("loads");
    assert!(report.warnings.iter().any(|w| w.contains("orthographic")), "{:?}", report.warnings);
    let [a, b] = &report.cameras[..] else { panic!("{:?}", report.cameras) };
    assert!(
        (a.eye - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-5 && a.target.length() < 1e-5,
        "{a:?}"
    );
    assert!((a.fov_y_deg - 0.6f32.to_degrees()).abs() < 1e-4 && a.near == 0.1 && a.far == 50.0);
    assert!(
        (b.eye - Vec3::new(4.0, 0.0, 0.0)).length() < 1e-5 && b.target.length() < 1e-5,
        "{b:?}"
    );
    assert!((b.up - Vec3::Y).length() < 1e-5);
    assert!(b.far > 4.0 + 0.9, "the infinite far plane lies past the scene: {}", b.far);
}

/// A valid cube glTF to break.
fn cube_writer() -> Writer {
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let cube = w.triangle_mesh(&corners, &triangles, None);
    let node = w.push("nodes", json!({ "mesh": cube }));
    w.scene(&[node]);
    w
}

/// Files beside a glTF: name and bytes.
type Files = Vec<(&'static str, Vec<u8>)>;

#[test]
fn every_refusal_is_one_line_naming_the_file() {
    let cases: Vec<(&str, Vec<u8>, Files, &str)> = {
        let mut cases = Vec::new();
        let bytes = |w: &Writer| w.gltf_embedded();
        let v1 = br#"{"asset": {"version": "1.0"}, "meshes": {"m": {}}}"#.to_vec();
        cases.push(("glTF 1.0", v1, vec![], "glTF 1.0 is not supported"));
        let mut glb1 = cube_writer().glb();
        glb1[4] = 1;
        cases.push(("glTF 1.0 binary", glb1, vec![], "glTF 1.0 (binary)"));
        let mut w = cube_writer();
        w.json["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
        w.json["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
        cases.push((
            "a required extension",
            bytes(&w),
            vec![],
            "requires the extension(s) KHR_draco_mesh_compression, which gongbi does not",
        ));
        let w = cube_writer();
        cases.push(("a missing buffer", w.gltf_external("gone.bin"), vec![], "gone.bin"));
        let short = w.bin[..w.bin.len() - 8].to_vec();
        cases.push((
            "a short buffer",
            w.gltf_external("m.bin"),
            vec![("m.bin", short)],
            "is short",
        ));
        let mut w = cube_writer();
        w.json["accessors"][0]["count"] = json!(9000);
        cases.push(("an accessor past its view", bytes(&w), vec![], "do not fit"));
        let mut w = cube_writer();
        w.json["accessors"][1]["bufferView"] = json!(7);
        cases.push(("a reference out of range", bytes(&w), vec![], "not valid glTF 2.0"));
        let mut w = cube_writer();
        w.json["meshes"] = json!(5);
        cases.push(("a wrong JSON type", bytes(&w), vec![], "not valid glTF 2.0"));
        let mut w = cube_writer();
        w.json["accessors"][0]["type"] = json!("VEC2");
        cases.push(("a POSITION that is not VEC3", bytes(&w), vec![], "POSITION cannot be"));
        let (corners, _) = cube();
        let mut w = Writer::new();
        let m = w.triangle_mesh(&corners, &[0, 1, 8], None);
        let node = w.push("nodes", json!({ "mesh": m }));
        w.scene(&[node]);
        cases.push(("an index past the vertices", bytes(&w), vec![], "index 8 is past"));
        let mut w = cube_writer();
        w.push("nodes", json!({ "children": [2] }));
        w.push("nodes", json!({ "children": [1] }));
        w.json["scenes"][0]["nodes"] = json!([0, 1]);
        cases.push(("a node cycle", bytes(&w), vec![], "cycle"));
        let mut w = Writer::new();
        let m = w.triangle_mesh(
            &[[0.0, 0.0, 0.0], [f32::NAN, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[0, 1, 2],
            None,
        );
        let node = w.push("nodes", json!({ "mesh": m }));
        w.scene(&[node]);
        cases.push(("a NaN position", bytes(&w), vec![], "not finite"));
        let mut w = cube_writer();
        w.json["nodes"][0]["translation"] = json!([1e30, 0.0, 0.0]);
        cases.push(("a position out of range", bytes(&w), vec![], "beyond ±1e18"));
        let mut w = cube_writer();
        w.json["nodes"][0]["translation"] = json!([1e39, 0.0, 0.0]);
        cases.push(("an infinite transform", bytes(&w), vec![], "infinite"));
        let mut w = cube_writer();
        w.json["meshes"][0]["primitives"][0]["mode"] = json!(0);
        cases.push((
            "points only",
            bytes(&w),
            vec![],
            "nothing to draw (1 point or line primitive",
        ));
        let mut w = cube_writer();
        w.json["scenes"][0]["nodes"] = json!([]);
        cases.push(("an empty scene", bytes(&w), vec![], "nothing to draw"));
        let mut w = cube_writer();
        w.json["buffers"] = json!([{ "byteLength": 4, "uri": "http://example.com/m.bin" }]);
        let mut json = w.json.clone();
        json["buffers"] = json!([{ "byteLength": w.bin.len(), "uri": "http://example.com/m.bin" }]);
        cases.push((
            "a remote URI",
            serde_json::to_vec(&json).unwrap(),
            vec![],
            "neither a relative path",
        ));
        cases
    };
    for (what, bytes, files, expected) in cases {
        let message = refusal(&bytes, &files);
        assert!(message.contains(expected), "{what}: {message}");
    }
}

#[test]
fn limits_hold_for_gltf_too() {
    let w = cube_writer();
    let tight = LoadLimits { max_triangles: 11, ..LoadLimits::default() };
    let message =
        load_gltf_from_memory("cube.glb", &w.glb(), |_| None, &tight).unwrap_err().to_string();
    assert!(message.contains("12 triangles") && message.contains("--max-triangles"), "{message}");
    // A buffer over the model's byte limit, read after its JSON under it.
    let mut w = w;
    w.bin.resize(5000, 0);
    let tight = LoadLimits { max_model_bytes: 2000, ..LoadLimits::default() };
    let files = |n: &str| (n == "m.bin").then(|| w.bin.clone());
    let message = load_gltf_from_memory("cube.gltf", &w.gltf_external("m.bin"), files, &tight)
        .unwrap_err()
        .to_string();
    assert!(message.contains("m.bin") && message.contains("--max-file-size"), "{message}");
}

#[test]
fn load_model_picks_the_format_and_reads_only_regular_files() {
    let dir = std::env::temp_dir().join(format!("gongbi-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let w = cube_writer();
    let write = |name: &str, bytes: &[u8]| -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    write("cube.bin", &w.bin);
    for path in [
        write("cube.glb", &w.glb()),
        write("cube.GLTF", &w.gltf_external("cube.bin")),
        write("cube-glb.model", &w.glb()),
    ] {
        let (scene, _) =
            gongbi::load_model(&path, &LoadLimits::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(scene.triangle_count(), 12, "{}", path.display());
    }
    #[cfg(unix)]
    {
        let link = dir.join("zero.gltf");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let message = gongbi::load_model(&link, &LoadLimits::default()).unwrap_err().to_string();
        assert!(message.contains("not a regular file"), "{message}");
        std::fs::write(dir.join("dev.gltf"), w.gltf_external("/dev/zero")).unwrap();
        let message = gongbi::load_model(&dir.join("dev.gltf"), &LoadLimits::default())
            .unwrap_err()
            .to_string();
        assert!(message.contains("not a regular file"), "{message}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn quantised_attributes_load_with_khr_mesh_quantization() {
    // The cube with i16 positions (±1, scaled by its node to ±0.5), i8 normalised normals and
    // u8 texture coordinates, as gltfpack writes them.
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let positions: Vec<u8> = corners
        .iter()
        .flat_map(|c| c.map(|x| (x * 2.0) as i16))
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let view = w.view(&positions);
    let position = w.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5122, "count": 8,
        "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1] }),
    );
    let normals: Vec<u8> =
        corners.iter().flat_map(|c| c.map(|x| (x.signum() * 73.0) as i8 as u8)).collect();
    let view = w.view(&normals);
    let normal = w.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5120,
        "normalized": true, "count": 8, "type": "VEC3" }),
    );
    let uvs: Vec<u8> =
        corners.iter().flat_map(|c| [u8::from(c[0] > 0.0), u8::from(c[1] > 0.0)]).collect();
    let view = w.view(&uvs);
    let uv = w.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5121, "count": 8, "type": "VEC2" }),
    );
    let indices = w.indices(&triangles, 5123);
    let mesh = w.push(
        "meshes",
        json!({ "primitives": [{ "attributes":
        { "POSITION": position, "NORMAL": normal, "TEXCOORD_0": uv }, "indices": indices }] }),
    );
    let node = w.push("nodes", json!({ "mesh": mesh, "scale": [0.5, 0.5, 0.5] }));
    w.scene(&[node]);
    w.json["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    w.json["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    let (scene, report) = load("quantised.glb", &w.glb(), &[]).expect("the quantised cube loads");
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    let bounds = scene.bounds().unwrap();
    assert_eq!((bounds.min, bounds.max), (Vec3::splat(-0.5), Vec3::splat(0.5)));
    assert_eq!(scene.triangle_count(), 12);
    let flat = scene.flattened();
    for v in &flat.meshes[0].vertices {
        assert!((Vec3::from(v.normal).length() - 1.0).abs() < 1e-5);
        assert!(v.uv.iter().all(|&c| c == 0.0 || c == 1.0), "{:?}", v.uv);
    }
    // The same cube in floats (the dequantised values) paints the same frame, within the
    // instance's f32 transform.
    let float = {
        let mut w = Writer::new();
        let p: Vec<f32> = corners.iter().flatten().copied().collect();
        let n: Vec<f32> =
            corners.iter().flat_map(|c| c.map(|x| x.signum() * 73.0 / 127.0)).collect();
        let t: Vec<f32> = corners
            .iter()
            .flat_map(|c| [f32::from(u8::from(c[0] > 0.0)), f32::from(u8::from(c[1] > 0.0))])
            .collect();
        let (p, n, t) = (w.floats(&p, "VEC3"), w.floats(&n, "VEC3"), w.floats(&t, "VEC2"));
        let indices = w.indices(&triangles, 5123);
        let mesh = w.push(
            "meshes",
            json!({ "primitives": [{ "attributes":
            { "POSITION": p, "NORMAL": n, "TEXCOORD_0": t }, "indices": indices }] }),
        );
        let node = w.push("nodes", json!({ "mesh": mesh }));
        w.scene(&[node]);
        load("float.glb", &w.glb(), &[]).unwrap().0
    };
    let ctx = common::context();
    let camera = Camera::framing_scene(&float, 1.0).unwrap();
    let mut renderer = common::renderer(&ctx, &float, 96, 96, Style::paper());
    let a = renderer.render(&camera).unwrap();
    renderer.set_scene(&scene).unwrap();
    let b = renderer.render(&camera).unwrap();
    let far = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 24))
        .count();
    assert!(far < 20, "{far} pixels differ");
    common::assert_silent(&ctx.validation());
}

#[test]
fn a_position_accessor_without_min_and_max_is_bounded_with_a_warning() {
    // Common in exported files (three.js and assimp read them): the bounds come from the data.
    let (corners, triangles) = cube();
    let mut w = Writer::new();
    let cube = w.triangle_mesh(&corners, &triangles, None);
    let position = w.json["meshes"][cube]["primitives"][0]["attributes"]["POSITION"].clone();
    let accessor = &mut w.json["accessors"][position.as_u64().unwrap() as usize];
    accessor.as_object_mut().unwrap().remove("min");
    accessor.as_object_mut().unwrap().remove("max");
    let node = w.push("nodes", json!({ "mesh": cube }));
    w.scene(&[node]);
    let (scene, report) = load("bare.glb", &w.glb(), &[]).expect("loads");
    assert_eq!(scene.triangle_count(), 12);
    let bounds = scene.bounds().unwrap();
    assert!((bounds.diagonal() - 3f32.sqrt()).abs() < 1e-5, "{bounds:?}");
    let warned: Vec<_> = report.warnings.iter().filter(|w| w.contains("min")).collect();
    assert_eq!(warned.len(), 1, "{:?}", report.warnings);
    assert!(warned[0].contains("bare.glb") && warned[0].contains("accessor"), "{warned:?}");
}

/// The gltfpack files of `tests/gltfpack/` (see its README): each and the scene it was made from.
fn gltfpack_file(name: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltfpack").join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn gltfpacks_meshopt_compressed_files_are_the_scene_they_were_made_from() {
    // EXT_meshopt_compression as gltfpack writes it: the vertex codec with no filter (-c), with
    // octahedral normals and exponential float positions (-cc -vpf), the index codec; over
    // KHR_mesh_quantization, with a fallback buffer that has no data.
    let source = gongbi::shapes::benchmark_scene(3000).unwrap();
    let source = &source.flattened().meshes[0];
    let diagonal = {
        let (min, max) = source
            .vertices
            .iter()
            .map(|v| Vec3::from(v.position))
            .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
                (lo.min(p), hi.max(p))
            });
        (max - min).length()
    };
    for name in ["spheres-c.glb", "spheres-cc-vpf.glb"] {
        let (scene, report) = load(name, &gltfpack_file(name), &[]).expect("the packed file loads");
        assert!(report.warnings.is_empty(), "{name}: {:?}", report.warnings);
        assert_eq!(scene.triangle_count(), source.indices.len() / 3, "{name}");
        let packed = scene.flattened();
        let (mut far, mut bent) = (0.0f32, 1.0f32);
        for v in packed.meshes.iter().flat_map(|m| &m.vertices) {
            let p = Vec3::from(v.position);
            let nearest = source
                .vertices
                .iter()
                .min_by(|a, b| {
                    let (a, b) = (Vec3::from(a.position), Vec3::from(b.position));
                    a.distance_squared(p).total_cmp(&b.distance_squared(p))
                })
                .unwrap();
            far = far.max(Vec3::from(nearest.position).distance(p) / diagonal);
            bent = bent.min(Vec3::from(nearest.normal).dot(Vec3::from(v.normal)));
        }
        // 14-bit positions (-c) and 8-bit normals: a vertex within 1e-4 of the model's size of
        // its source, its normal within 3° (cos 0.9986).
        assert!(far < 1e-4, "{name}: a vertex {far} of the model's size from its source");
        assert!(bent > 0.9986, "{name}: a normal turned by acos({bent})");
    }
}

#[test]
fn a_meshopt_view_that_cannot_be_decoded_is_refused_naming_it() {
    let (json, bin) = common::gltf::split_glb(&gltfpack_file("spheres-c.glb"));
    let with = |edit: &dyn Fn(&mut serde_json::Value, &mut Vec<u8>)| {
        let (mut json, mut bin) = (json.clone(), bin.clone());
        edit(&mut json, &mut bin);
        refusal(&common::gltf::join_glb(&json, &bin), &[])
    };
    let ext = |json: &mut serde_json::Value, view: usize| -> serde_json::Value {
        json["bufferViews"][view]["extensions"]["EXT_meshopt_compression"].take()
    };
    // A vertex stream whose header is not the codec's.
    let message = with(&|_, bin| bin[0] = 0);
    assert!(message.contains("buffer view 0") && message.contains("do not decode"), "{message}");
    // A stride the vertex codec does not take.
    let message = with(&|json, _| {
        let mut e = ext(json, 0);
        e["byteStride"] = json!(6);
        json["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = e;
    });
    assert!(message.contains("buffer view 0") && message.contains("byteStride 6"), "{message}");
    // An octahedral filter on the index stream.
    let message = with(&|json, _| {
        let mut e = ext(json, 2);
        e["filter"] = json!("OCTAHEDRAL");
        json["bufferViews"][2]["extensions"]["EXT_meshopt_compression"] = e;
    });
    assert!(message.contains("buffer view 2") && message.contains("Octahedral"), "{message}");
    // Compressed bytes past the buffer's end.
    let message = with(&|json, _| {
        let mut e = ext(json, 1);
        e["byteLength"] = json!(1 << 20);
        json["bufferViews"][1]["extensions"]["EXT_meshopt_compression"] = e;
    });
    assert!(message.contains("buffer view 1") && message.contains("beyond"), "{message}");
    // A count that would decode to more than the model limit.
    let message = with(&|json, _| {
        let mut e = ext(json, 0);
        e["count"] = json!(1u64 << 40);
        json["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = e;
    });
    assert!(message.contains("buffer view 0") && message.contains("limit"), "{message}");
    // A view that reads the fallback buffer without being compressed.
    let message = with(&|json, _| {
        json["bufferViews"][1]["extensions"].as_object_mut().unwrap().clear();
    });
    assert!(message.contains("buffer view 1") && message.contains("fallback"), "{message}");
}

#[test]
fn khr_texture_transform_moves_the_base_colour_coordinates() {
    // As gltfpack writes it to dequantise texture coordinates (offset and scale), with a
    // rotation too, and a texCoord of its own that overrides the texture's.
    let (offset, scale, rotation) = ([0.25f32, 0.5], [0.5f32, 0.25], 0.3f32);
    let mut w = Writer::new();
    let image = w.view(&png(2, 2, &TEXELS));
    w.push("images", json!({ "bufferView": image, "mimeType": "image/png" }));
    w.push("textures", json!({ "source": 0 }));
    let material = w.push(
        "materials",
        json!({ "name": "atlas", "pbrMetallicRoughness": { "baseColorTexture": { "index": 0,
            "extensions": { "KHR_texture_transform":
                { "offset": offset, "scale": scale, "rotation": rotation, "texCoord": 1 } } } } }),
    );
    let mesh = textured_square(&mut w, material);
    // TEXCOORD_1, the one the transform names: TEXCOORD_0 mirrored.
    let uv1 = w.floats(&[1.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0], "VEC2");
    w.json["meshes"][mesh]["primitives"][0]["attributes"]["TEXCOORD_1"] = json!(uv1);
    w.json["extensionsUsed"] = json!(["KHR_texture_transform"]);
    let (scene, report) = load("atlas.glb", &w.glb(), &[]).expect("loads");
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    // The extension's matrix, written out: u' = o.x + cos·s.x·u + sin·s.y·v,
    // v' = o.y − sin·s.x·u + cos·s.y·v; a vertex's uv is glTF's convention too (the image's
    // top left at 0, 0).
    let (c, s) = (rotation.cos(), rotation.sin());
    let expected = |[u, v]: [f32; 2]| {
        let (u, v) = (scale[0] * u, scale[1] * v);
        [offset[0] + c * u + s * v, offset[1] - s * u + c * v]
    };
    let corners = [([-1.0, -1.0], [1.0, 1.0]), ([1.0, -1.0], [0.0, 1.0]), ([1.0, 1.0], [0.0, 0.0])];
    let mesh = &scene.meshes[0];
    for (position, uv1) in corners {
        let v = mesh
            .vertices
            .iter()
            .find(|v| v.position[0] == position[0] && v.position[1] == position[1])
            .expect("the corner is a vertex");
        let want = expected(uv1);
        let close = v.uv.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6);
        assert!(close, "corner {position:?}: uv {:?}, expected {want:?}", v.uv);
    }
}
