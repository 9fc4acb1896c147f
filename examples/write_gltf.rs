//! Writes a model (any file `gongbi render` reads, or `--triangles N` for one of `gongbi bench
//! --triangles N`'s project-made scenes) as a binary glTF, for trying and measuring the glTF
//! path on real data:
//!
//! ```text
//! cargo run --release --example write_gltf -- --triangles 1000000 /tmp/spheres-1m.glb
//! cargo run --release --example write_gltf -- MODEL.obj /tmp/grid.glb --grid 3 [--copies]
//! cargo run --release --example write_gltf -- spot_triangulated.obj /tmp/spot.glb \
//!     --texture spot_texture.png
//! ./target/release/gongbi render /tmp/spot.glb -o spot.png
//! ```
//!
//! Each mesh is a glTF mesh of one primitive (positions, normals, the diffuse texture's uvs,
//! vertex colours where they are not white), each material a glTF material (its diffuse colour
//! as `baseColorFactor`, its diffuse texture as a PNG in the file, a scalar `k_a` other than 1
//! as a 1 × 1 occlusion texture; ambient textures are not written). `--grid N` places the
//! whole model N × N times under one root node, a row node per row: a multi-node file whose
//! meshes every instance shares (`--copies`: the same places, each with its own copy of the
//! meshes, for measuring instancing against copies). `--texture IMAGE` puts an image on every material (for a model
//! whose OBJ comes without its MTL, such as spot).

#[allow(dead_code)] // The tests use the rest of the writer.
#[path = "../tests/common/gltf.rs"]
mod gltf_writer;

use serde_json::json;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage =
        "usage: write_gltf (MODEL | --triangles N) OUT.glb [--grid N [--copies]] [--texture IMAGE]";
    let grid = match args.iter().position(|a| a == "--grid") {
        Some(i) => args.get(i + 1).ok_or(usage)?.parse::<usize>()?,
        None => 1,
    };
    let mut scene = match args.iter().position(|a| a == "--triangles") {
        Some(i) => gongbi::shapes::benchmark_scene(args.get(i + 1).ok_or(usage)?.parse()?)?,
        None => gongbi::load_model(args.first().ok_or(usage)?.as_ref(), &Default::default())?.0,
    };
    if let Some(i) = args.iter().position(|a| a == "--texture") {
        // A model whose OBJ comes without its MTL (spot) gets its texture on every material.
        let image = image::open(args.get(i + 1).ok_or(usage)?)?.to_rgba8();
        scene.textures.push(gongbi::scene::Texture {
            name: args[i + 1].clone(),
            width: image.width(),
            height: image.height(),
            rgba8: image.into_raw(),
            filter: gongbi::scene::Filter::Linear,
        });
        for m in &mut scene.materials {
            m.diffuse_texture = Some(scene.textures.len() - 1);
            m.diffuse = [1.0; 3];
        }
    }
    let out = args.iter().find(|a| a.ends_with(".glb")).ok_or(usage)?.clone();

    let bounds = scene.bounds().ok_or("the model has no vertices")?;
    let step = bounds.diagonal() * 0.8;
    let places: Vec<[[f32; 3]; 2]> = (0..grid * grid)
        .map(|i| {
            let (row, column) = (i / grid, i % grid);
            let x = (column as f32 - (grid - 1) as f32 * 0.5) * step;
            [[x, 0.0, 0.0], [0.0, 0.0, -(row as f32) * step]]
        })
        .collect();
    let mut w = gltf_writer::Writer::new();
    if args.iter().any(|a| a == "--copies") {
        // The same places with the meshes copied to each: no mesh is shared.
        let mut copies = scene.clone();
        for mesh in &mut copies.meshes {
            mesh.instances = places
                .iter()
                .map(|[x, z]| {
                    glam::Mat4::from_translation(glam::Vec3::from(*x) + glam::Vec3::from(*z))
                })
                .collect();
        }
        let meshes = w.add_scene(&copies.flattened());
        let children: Vec<usize> =
            meshes.iter().map(|&m| w.push("nodes", json!({ "mesh": m }))).collect();
        let root = w.push("nodes", json!({ "name": "root", "children": children }));
        w.scene(&[root]);
    } else {
        let meshes = w.add_scene(&scene);
        let mut rows = Vec::new();
        for row in places.chunks(grid) {
            let mut instances = Vec::new();
            for [x, _] in row {
                let children: Vec<usize> =
                    meshes.iter().map(|&m| w.push("nodes", json!({ "mesh": m }))).collect();
                instances.push(w.push("nodes", json!({ "children": children, "translation": x })));
            }
            rows.push(w.push("nodes", json!({ "children": instances, "translation": row[0][1] })));
        }
        let root = w.push("nodes", json!({ "name": "root", "children": rows }));
        w.scene(&[root]);
    }
    std::fs::write(&out, w.glb())?;
    println!(
        "{out}: {} meshes, {} triangles, {} instance(s)",
        scene.meshes.len(),
        scene.triangle_count() * grid * grid,
        grid * grid
    );
    Ok(())
}
