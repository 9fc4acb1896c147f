//! Writes one of `gongbi bench --triangles N`'s project-made scenes as an OBJ file, for
//! measuring the loader on a model of any size:
//!
//! ```text
//! cargo run --release --example write_obj -- /tmp/spheres-1m.obj 1000000
//! ./target/release/gongbi bench /tmp/spheres-1m.obj --frames 3
//! ```

use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(triangles)) = (args.next(), args.next()) else {
        return Err("usage: write_obj OUT.obj TRIANGLES".into());
    };
    let scene = gongbi::shapes::benchmark_scene(triangles.parse()?)?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(out, "# gongbi::shapes::benchmark_scene({triangles})")?;
    let mut base = 1;
    for mesh in &scene.meshes {
        writeln!(out, "o {}", mesh.name)?;
        for v in &mesh.vertices {
            let ([x, y, z], [a, b, c]) = (v.position, v.normal);
            writeln!(out, "v {x} {y} {z}\nvn {a} {b} {c}")?;
        }
        for t in mesh.indices.chunks_exact(3) {
            let [i, j, k] = [t[0], t[1], t[2]].map(|i| i as usize + base);
            writeln!(out, "f {i}//{i} {j}//{j} {k}//{k}")?;
        }
        base += mesh.vertices.len();
    }
    out.flush()?;
    println!("{path}: {} triangles", scene.triangle_count());
    Ok(())
}
