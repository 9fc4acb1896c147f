//! Untrusted models (SPEC §6): every file a load reads is a regular file within its limits,
//! refused at once otherwise, with one line naming the file and the limit.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use gongbi::obj::load_obj_with_limits;
use gongbi::LoadLimits;

const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
    f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 5 1 4 8\n";

/// A fresh folder for one test.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gongbi-untrusted-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Loads `obj` within `limits`, asserting that it ends within a few seconds.
fn load(
    obj: &Path,
    limits: &LoadLimits,
) -> gongbi::Result<(gongbi::Scene, gongbi::obj::LoadReport)> {
    let started = Instant::now();
    let result = load_obj_with_limits(obj, limits);
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{}: took {:?}",
        obj.display(),
        started.elapsed()
    );
    result
}

#[test]
fn a_model_over_the_byte_or_triangle_limit_is_refused_naming_the_limit() {
    let dir = folder("limits");
    let obj = dir.join("cube.obj");
    std::fs::write(&obj, CUBE).unwrap();
    assert!(load(&obj, &LoadLimits::default()).is_ok());
    let small = LoadLimits { max_model_bytes: 64, ..LoadLimits::default() };
    let error = load(&obj, &small).unwrap_err().to_string();
    assert!(error.contains("cube.obj") && error.contains("limit of 64 bytes"), "{error}");
    assert!(error.contains("--max-file-size") && !error.contains('\n'), "{error}");
    // Six quads are twelve triangles.
    let few = LoadLimits { max_triangles: 11, ..LoadLimits::default() };
    let error = load(&obj, &few).unwrap_err().to_string();
    assert!(error.contains("12 triangles") && error.contains("--max-triangles"), "{error}");
    assert!(load(&obj, &LoadLimits { max_triangles: 12, ..LoadLimits::default() }).is_ok());
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn a_material_library_that_is_a_device_a_pipe_or_a_folder_is_an_error_at_once() {
    let dir = folder("mtllib");
    let mkfifo = |path: &Path| {
        let name = std::ffi::CString::new(path.to_string_lossy().as_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    };
    mkfifo(&dir.join("pipe.mtl"));
    std::fs::create_dir(dir.join("folder.mtl")).unwrap();
    let mut cases = vec![("pipe.mtl", "a named pipe"), ("folder.mtl", "a folder")];
    if Path::new("/dev/zero").exists() {
        // A symlink is judged by the file it opens.
        std::os::unix::fs::symlink("/dev/zero", dir.join("zero.mtl")).unwrap();
        cases.push(("zero.mtl", "a device"));
    } else {
        eprintln!("no /dev/zero here: the device case is skipped");
    }
    for (library, kind) in cases {
        let obj = dir.join(format!("{library}.obj"));
        std::fs::write(&obj, format!("mtllib {library}\n{CUBE}")).unwrap();
        let error = load(&obj, &LoadLimits::default()).unwrap_err().to_string();
        assert!(error.contains(library) && error.contains(kind), "{library}: {error}");
        assert!(!error.contains('\n'), "{error}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn a_texture_that_is_a_device_or_over_the_pixel_limit_is_a_warning_and_the_material_stays() {
    let dir = folder("texture");
    let obj = dir.join("cube.obj");
    std::fs::write(&obj, format!("mtllib cube.mtl\nusemtl paint\n{CUBE}")).unwrap();
    let image = image::RgbaImage::from_pixel(64, 64, image::Rgba([200, 100, 50, 255]));
    image.save(dir.join("big.png")).unwrap();
    let mtl = |map: &str| format!("newmtl paint\nKd 0.8 0.6 0.4\nmap_Kd {map}\n");
    std::fs::write(dir.join("cube.mtl"), mtl("big.png")).unwrap();
    let (scene, report) = load(&obj, &LoadLimits::default()).unwrap();
    assert_eq!(scene.textures.len(), 1, "{:?}", report.warnings);
    let few = LoadLimits { max_texture_pixels: 64 * 64 - 1, ..LoadLimits::default() };
    let (scene, report) = load(&obj, &few).unwrap();
    assert!(scene.textures.is_empty());
    let warning = report.warnings.join("\n");
    assert!(
        warning.contains("64x64 pixels") && warning.contains("--max-texture-pixels"),
        "{warning}"
    );
    assert_eq!(scene.materials[0].name, "paint");
    if Path::new("/dev/urandom").exists() {
        std::os::unix::fs::symlink("/dev/urandom", dir.join("noise.png")).unwrap();
        std::fs::write(dir.join("cube.mtl"), mtl("noise.png")).unwrap();
        let (scene, report) = load(&obj, &LoadLimits::default()).unwrap();
        assert!(scene.textures.is_empty());
        let warning = report.warnings.join("\n");
        assert!(warning.contains("noise.png") && warning.contains("a device"), "{warning}");
    } else {
        eprintln!("no /dev/urandom here: the device case is skipped");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_face_of_200000_corners_loads_in_linear_time_without_a_huge_fan() {
    // Past geometry::STRIP_FROM corners a convex face is a strip, not a fan: a fan's apex in
    // every triangle made the per-vertex work after it quadratic (600,000 corners: over 60 s).
    let n = 200_000;
    let mut obj = String::with_capacity(n * 40);
    for i in 0..n {
        let a = i as f64 / n as f64 * std::f64::consts::TAU;
        obj.push_str(&format!("v {:.7} {:.7} 0\n", a.cos(), a.sin()));
    }
    obj.push('f');
    for i in 1..=n {
        obj.push_str(&format!(" {i}"));
    }
    obj.push('\n');
    let started = Instant::now();
    let (scene, _) = gongbi::obj::load_obj_from_memory("disc.obj", obj.as_bytes(), |_| None)
        .expect("the disc loads");
    let elapsed = started.elapsed();
    assert!(elapsed < Duration::from_secs(10), "took {elapsed:?}");
    let mesh = &scene.meshes[0];
    let mut valence = vec![0u32; mesh.vertices.len()];
    for corner in &mesh.indices {
        valence[*corner as usize] += 1;
    }
    // A strip's corner is in at most four triangles; the few ears clipped first (the rounded
    // circle is not quite convex) add a few more.
    let most = valence.iter().max().copied().unwrap_or(0);
    assert!(most <= 32, "a corner is in {most} triangles");
    assert!(mesh.indices.len() / 3 > n - 100, "{} triangles", mesh.indices.len() / 3);
}
