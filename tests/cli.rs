//! The command line as scripts use it (SPEC §8): exit codes, one-line errors, the PNG.

use std::path::PathBuf;
use std::process::{Command, Output};

fn gongbi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gongbi"))
        .args(args)
        .env("GONGBI_VALIDATION", "1")
        .output()
        .expect("run gongbi")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gongbi-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A failed run: exit 1, exactly one line on stderr, no panic.
fn assert_one_line_error(output: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line expected, got: {stderr}");
    assert!(stderr.starts_with("gongbi: error: ") && stderr.contains(needle), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn render_writes_the_default_scene_and_its_camera() {
    let dir = scratch("render");
    let png = dir.join("out.png");
    let camera = dir.join("camera.json");
    let output = gongbi(&[
        "render",
        "-o",
        png.to_str().unwrap(),
        "--width",
        "200",
        "--height",
        "120",
        "--camera-out",
        camera.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    // One line says what was written: the path, the size, the time.
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let said = format!("gongbi: wrote {} (200×120, ", png.display());
    assert!(stderr.starts_with(&said) && stderr.trim_end().ends_with(" s)"), "{stderr}");
    let image = image::open(&png).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (200, 120));
    let painted = image.pixels().filter(|p| p.0 != image.get_pixel(0, 0).0).count();
    assert!(painted > 2000, "the model covers {painted} pixels");

    // The camera file, read back, reproduces the same frame.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&camera).unwrap()).unwrap();
    assert_eq!(json["width"], 200);
    assert_eq!(json["view"].as_array().unwrap().len(), 16);
    let again = dir.join("again.png");
    let args = ["render", "-o", again.to_str().unwrap(), "--width", "200", "--height", "120"];
    let output = gongbi(&[&args[..], &["--camera", camera.to_str().unwrap()]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(image::open(&again).unwrap().to_rgba8(), image);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_view_renders() {
    let dir = scratch("views");
    for view in [
        "final",
        "normal",
        "facet-normal",
        "depth",
        "ambient",
        "curvature",
        "steps",
        "lines",
        "distance",
    ] {
        let png = dir.join(format!("{view}.png"));
        let args = [
            "render",
            "-o",
            png.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "48",
            "--view",
            view,
        ];
        let output = gongbi(&args);
        assert!(output.status.success(), "{view}: {}", String::from_utf8_lossy(&output.stderr));
        assert_eq!(image::open(&png).unwrap().width(), 64);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_one_clear_line() {
    let dir = scratch("bad");
    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n").unwrap();
    let garbage = dir.join("garbage.obj");
    std::fs::write(&garbage, [0u8, 159, 146, 150, 255, 0, 12, 7]).unwrap();
    let out = dir.join("x.png");
    let out = out.to_str().unwrap();
    assert_one_line_error(
        &gongbi(&["render", "/nonexistent/model.obj", "-o", out]),
        "/nonexistent/model.obj",
    );
    assert_one_line_error(&gongbi(&["render", broken.to_str().unwrap(), "-o", out]), "broken.obj");
    assert_one_line_error(
        &gongbi(&["render", garbage.to_str().unwrap(), "-o", out]),
        "garbage.obj",
    );
    assert_one_line_error(&gongbi(&["render", "--width", "0", "-o", out]), "0x1080");
    assert_one_line_error(&gongbi(&["render", "--view", "sepia", "-o", out]), "unknown view");
    assert_one_line_error(&gongbi(&["render", "--style", "oil", "-o", out]), "unknown preset");
    assert_one_line_error(&gongbi(&["bench", "--frames", "0"]), "--frames 0");
    for tolerance in ["--tolerance=-1", "--tolerance=NaN", "--tolerance=inf"] {
        assert_one_line_error(&gongbi(&["line-quality", tolerance]), "--tolerance");
    }
    assert_one_line_error(
        &gongbi(&["render", "-o", "/nonexistent/dir/x.png", "--width", "8", "--height", "8"]),
        "/nonexistent/dir/x.png",
    );
    let output = Command::new(env!("CARGO_BIN_EXE_gongbi"))
        .args(["info"])
        .env("GONGBI_DEVICE", "no-such-gpu")
        .output()
        .unwrap();
    assert_one_line_error(&output, "no-such-gpu");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_turntable_writes_numbered_frames_around_the_model() {
    let dir = scratch("turntable");
    let out = dir.join("spin.png");
    let args = ["render", "-o", out.to_str().unwrap(), "--width", "64", "--height", "48"];
    let output = gongbi(&[&args[..], &["--turntable", "4"]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    // stderr is not a terminal here: no progress bar, only the line that says what was written.
    let stderr = String::from_utf8_lossy(&output.stderr);
    let said = format!("gongbi: wrote 4 frames in {} (64×48, ", dir.display());
    assert!(stderr.starts_with(&said) && stderr.lines().count() == 1, "{stderr}");
    assert!(!out.exists());
    let frames: Vec<_> = (0..4)
        .map(|i| {
            let image = image::open(dir.join(format!("spin-{i:03}.png"))).unwrap().to_rgba8();
            assert_eq!(image.dimensions(), (64, 48), "frame {i}");
            image
        })
        .collect();
    for i in 0..4 {
        for j in i + 1..4 {
            assert_ne!(frames[i], frames[j], "frames {i} and {j} are the same");
        }
    }
    assert!(!dir.join("spin-004.png").exists());
    // Frame 0 is the frame a plain render gives.
    let single = dir.join("single.png");
    let args = ["render", "-o", single.to_str().unwrap(), "--width", "64", "--height", "48"];
    assert!(gongbi(&args).status.success());
    assert_eq!(image::open(&single).unwrap().to_rgba8(), frames[0]);

    // A folder gets frame-NNN.png inside.
    let folder = dir.join("frames/");
    let args = ["render", "-o", folder.to_str().unwrap(), "--width", "16", "--height", "12"];
    let output = gongbi(&[&args[..], &["--turntable", "2"]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(image::open(folder.join("frame-001.png")).unwrap().width(), 16);
    assert_one_line_error(&gongbi(&[&args[..], &["--turntable", "0"]].concat()), "--turntable 0");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_style_file_sets_what_it_names_and_keeps_the_rest() {
    let dir = scratch("style");
    let style = dir.join("red.toml");
    std::fs::write(&style, "preset = \"paper\"\npaper_color = \"#FF0000\"\n").unwrap();
    let png = dir.join("red.png");
    let args = ["render", "-o", png.to_str().unwrap(), "--width", "64", "--height", "48"];
    let output = gongbi(&[&args[..], &["--style", style.to_str().unwrap()]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(image::open(&png).unwrap().to_rgba8().get_pixel(0, 0).0, [255, 0, 0, 255]);

    // The shipped files are the presets: the same pixels as --style NAME.
    let root = env!("CARGO_MANIFEST_DIR");
    for preset in ["gongbi", "paper"] {
        let by_name = dir.join(format!("{preset}.png"));
        let by_file = dir.join(format!("{preset}-file.png"));
        let file = format!("{root}/assets/styles/{preset}.toml");
        for (png, style) in [(&by_name, preset), (&by_file, file.as_str())] {
            let args = ["render", "-o", png.to_str().unwrap(), "--width", "64", "--height", "48"];
            let output = gongbi(&[&args[..], &["--style", style]].concat());
            assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        }
        let (a, b) = (image::open(&by_name).unwrap(), image::open(&by_file).unwrap());
        assert_eq!(a.to_rgba8(), b.to_rgba8(), "{preset}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_broken_style_file_is_one_line_naming_the_file_and_the_key() {
    let dir = scratch("bad-style");
    let out = dir.join("x.png");
    let out = out.to_str().unwrap();
    let cases = [
        ("syntax.toml", "curvature_strength = 0.5\n[lines\n", "syntax.toml:2:"),
        ("unknown.toml", "[lines.crease]\nwidht = 1\n", "unknown.toml:2:1: lines.crease.widht"),
        (
            "range.toml",
            "[lines.crease]\nwidth = 7\n",
            "range.toml:2:9: lines.crease.width: 7 (allowed",
        ),
        ("type.toml", "paper_color = 3\n", "type.toml:1:15: paper_color: invalid type"),
        ("nul.toml", "\u{0}\u{1}", "nul.toml:1:"),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        for command in ["render", "bench", "line-quality"] {
            let args =
                [command, "--style", path.to_str().unwrap(), "--width", "8", "--height", "8"];
            let args = if command == "render" {
                [&args[..], &["-o", out]].concat()
            } else {
                args.to_vec()
            };
            assert_one_line_error(&gongbi(&args), needle);
        }
    }
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, [0u8, 0xff, 1, 0xc3]).unwrap();
    for (path, needle) in [
        (binary.to_str().unwrap(), "binary.toml: cannot read style file"),
        ("/nonexistent/s.toml", "/nonexistent/s.toml: cannot read style file"),
    ] {
        assert_one_line_error(&gongbi(&["render", "--style", path, "-o", out]), needle);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_gallery_renders_every_picture() {
    let dir = scratch("gallery");
    let args = ["gallery", dir.to_str().unwrap(), "--width", "32", "--height", "24"];
    let output = gongbi(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    for (name, size) in
        [("default-gongbi", (32, 24)), ("default-paper", (32, 24)), ("views", (96, 72))]
            .into_iter()
            .chain([("default-side-light", (32, 24)), ("default-ortho", (32, 24))])
    {
        let image = image::open(dir.join(format!("{name}.png"))).unwrap();
        assert_eq!((image.width(), image.height()), size, "{name}");
    }
    let (gongbi_look, paper_look) = (
        image::open(dir.join("default-gongbi.png")).unwrap().to_rgba8(),
        image::open(dir.join("default-paper.png")).unwrap().to_rgba8(),
    );
    assert_ne!(gongbi_look, paper_look);
    let side_lit = image::open(dir.join("default-side-light.png")).unwrap().to_rgba8();
    assert_ne!(side_lit, gongbi_look, "the rig changed nothing");
    let svg = std::fs::read_to_string(dir.join("default-ink.svg")).unwrap();
    assert!(svg.contains("viewBox=\"0 0 32 24\""), "{svg}");
    let ortho = image::open(dir.join("default-ortho.png")).unwrap().to_rgba8();
    assert_ne!(ortho, gongbi_look, "the parallel view is the perspective one");
    // 9 views, 3 × 3; the sheet's first tile is the final view, the gongbi preset's picture.
    assert_eq!(gongbi::View::ALL.len(), 9, "a new view: the sheet's size above changes");
    let sheet = image::open(dir.join("views.png")).unwrap().to_rgba8();
    assert_eq!(image::imageops::crop_imm(&sheet, 0, 0, 32, 24).to_image(), gongbi_look);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn info_names_the_device() {
    let output = gongbi(&["info"]);
    assert!(output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("device:") && stdout.contains("dynamicRendering"), "{stdout}");
    assert!(stdout.contains("validation:  on"), "{stdout}");
}

#[test]
fn bench_json_has_the_passes_and_the_forward_baseline() {
    let output = gongbi(&["bench", "--frames", "2", "--json", "--width", "64", "--height", "48"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).expect("one JSON object");
    for key in ["frame_ms", "baseline_forward_ms", "copy_bandwidth_gb_s"] {
        assert!(json[key].as_f64().is_some_and(|v| v > 0.0), "{key}: {}", json[key]);
    }
    for pass in ["gbuffer", "shading", "edges", "contours", "distance", "composite"] {
        assert!(json["passes"][pass].as_f64().is_some(), "pass {pass}: {json}");
    }
    // The default style finds its lines in screen space: the contour pass does not run; the
    // composite computes the shading, so no frame runs its pass.
    assert_eq!(json["skipped"], serde_json::json!(["shading", "contours"]), "{json}");
    assert_eq!((json["width"].as_u64(), json["height"].as_u64()), (Some(64), Some(48)));
    assert!(json["triangles"].as_u64().is_some_and(|t| t > 1000));
}

/// The format follows the extension; a JPEG replaces a JPEG; a file that cannot be written
/// leaves the old one as it was.
#[test]
fn images_are_written_whole_in_the_format_their_name_says() {
    let dir = scratch("formats");
    let jpg = dir.join("picture.jpg");
    let small = ["--width", "96", "--height", "64"];
    for _ in 0..2 {
        // The second run replaces the first's JPEG (once failed with "Jpeg does not support
        // Rgba8", leaving the old file truncated).
        let output = gongbi(&[&["render", "-o", jpg.to_str().unwrap()], &small[..]].concat());
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let image = image::open(&jpg).unwrap();
        assert_eq!(image.color(), image::ColorType::Rgb8);
        assert_eq!((image.width(), image.height()), (96, 64));
    }
    let before = std::fs::read(&jpg).unwrap();
    // A transparent JPEG and an unknown format are refused before anything is written.
    let output = gongbi(
        &[&["render", "-o", jpg.to_str().unwrap(), "--background", "transparent"], &small[..]]
            .concat(),
    );
    assert_one_line_error(&output, "transparent");
    let bmp = dir.join("picture.bmp");
    std::fs::write(&bmp, b"not an image, but someone's file").unwrap();
    let output = gongbi(&[&["render", "-o", bmp.to_str().unwrap()], &small[..]].concat());
    assert_one_line_error(&output, "cannot write .bmp images");
    assert_eq!(std::fs::read(&bmp).unwrap(), b"not an image, but someone's file");
    assert_eq!(std::fs::read(&jpg).unwrap(), before);
    // Nothing but the two files is in the folder: no temporary file was left behind.
    let mut names: Vec<_> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, ["picture.bmp", "picture.jpg"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// A size whose images do not fit the device's memory is refused before anything is
/// allocated, in one line naming the size and both amounts.
#[test]
fn a_size_beyond_the_devices_memory_is_refused() {
    let output =
        gongbi(&["render", "-o", "/dev/null/never.png", "--width", "16384", "--height", "16384"]);
    assert_one_line_error(&output, "16384x16384 needs ");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("GB of images, the device has "), "{stderr}");
}

/// `--background transparent`: alpha 0 on the ground, 255 on the model, and a turntable
/// says where its frames went.
#[test]
fn a_transparent_turntable_says_what_it_wrote() {
    let dir = scratch("transparent");
    let output = gongbi(&[
        "render",
        "--turntable",
        "2",
        "--background",
        "transparent",
        "-o",
        &format!("{}/", dir.display()),
        "--width",
        "96",
        "--height",
        "64",
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.starts_with(&format!("gongbi: wrote 2 frames in {}", dir.display())),
        "{stderr}"
    );
    let frame = image::open(dir.join("frame-001.png")).unwrap().to_rgba8();
    assert_eq!(frame.get_pixel(0, 0).0[3], 0);
    assert_eq!(frame.get_pixel(48, 40).0[3], 255);
    std::fs::remove_dir_all(&dir).ok();
}

#[allow(dead_code)] // The glTF tests use the rest of the writer.
#[path = "common/gltf.rs"]
mod gltf_writer;

#[cfg(feature = "gltf")]
#[test]
fn a_gltf_model_renders_from_its_own_camera() {
    use serde_json::json;
    let dir = scratch("gltf");
    let mut w = gltf_writer::Writer::new();
    let corners: Vec<[f32; 3]> = (0..8)
        .map(|i| [(i & 1) as f32 - 0.5, ((i >> 1) & 1) as f32 - 0.5, ((i >> 2) & 1) as f32 - 0.5])
        .collect();
    let faces =
        [[1, 3, 7, 5], [0, 4, 6, 2], [2, 6, 7, 3], [0, 1, 5, 4], [4, 5, 7, 6], [0, 2, 3, 1]];
    let triangles: Vec<u32> =
        faces.iter().flat_map(|f| [f[0], f[1], f[2], f[0], f[2], f[3]]).collect();
    let cube = w.triangle_mesh(&corners, &triangles, None);
    let node = w.push("nodes", json!({ "mesh": cube }));
    w.scene(&[node]);
    let plain = dir.join("cube.glb");
    std::fs::write(&plain, w.glb()).unwrap();
    w.push(
        "cameras",
        json!({ "type": "perspective", "perspective": { "yfov": 0.7, "znear": 0.1 } }),
    );
    let camera = w.push("nodes", json!({ "camera": 0, "translation": [1.0, 1.5, 4.0] }));
    w.json["scenes"][0]["nodes"] = json!([node, camera]);
    let with_camera = dir.join("cube-camera.gltf");
    std::fs::write(&with_camera, w.gltf_embedded()).unwrap();

    let png = dir.join("cube.png");
    let camera_out = dir.join("camera.json");
    let (png_arg, model, out) =
        (png.to_str().unwrap(), with_camera.to_str().unwrap(), camera_out.to_str().unwrap());
    let size = ["--width", "96", "--height", "64"];
    let output = gongbi(
        &[&["render", model, "-o", png_arg, "--camera", "gltf", "--camera-out", out], &size[..]]
            .concat(),
    );
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&camera_out).unwrap()).unwrap();
    assert_eq!(json["eye"], json!([1.0, 1.5, 4.0]), "{json}");
    let image = image::open(&png).unwrap().to_rgba8();
    let painted = image.pixels().filter(|p| p.0 != image.get_pixel(0, 0).0).count();
    assert!(painted > 300, "the cube covers {painted} pixels");

    let output =
        gongbi(&[&["render", model, "-o", png_arg, "--camera", "gltf:1"], &size[..]].concat());
    assert_one_line_error(&output, "--camera gltf:1: the model has 1 camera(s)");
    let output = gongbi(
        &[&["render", plain.to_str().unwrap(), "-o", png_arg, "--camera", "gltf"], &size[..]]
            .concat(),
    );
    assert_one_line_error(&output, "the model has no perspective camera");
    let broken = dir.join("broken.glb");
    std::fs::write(&broken, &w.glb()[..40]).unwrap();
    let output =
        gongbi(&[&["render", broken.to_str().unwrap(), "-o", png_arg], &size[..]].concat());
    assert_one_line_error(&output, "broken.glb");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_projection_ortho_writes_a_parallel_camera() {
    let dir = scratch("ortho");
    let (png, camera) = (dir.join("ortho.png"), dir.join("ortho.json"));
    let size = ["--width", "96", "--height", "64"];
    let args = ["render", "-o", png.to_str().unwrap(), "--projection", "ortho", "--camera-out"];
    let output = gongbi(&[&args[..], &[camera.to_str().unwrap()], &size].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&camera).unwrap()).unwrap();
    assert_eq!(json["projection"], "ortho", "{json}");
    assert!(json["ortho_height"].as_f64().unwrap() > 0.0, "{json}");
    // The camera file read back paints the same frame.
    let again = dir.join("again.png");
    let args = ["render", "-o", again.to_str().unwrap(), "--camera", camera.to_str().unwrap()];
    let output = gongbi(&[&args[..], &size].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let (a, b) = (image::open(&png).unwrap().to_rgba8(), image::open(&again).unwrap().to_rgba8());
    assert_eq!(a, b);
    let output = gongbi(&["render", "-o", png.to_str().unwrap(), "--projection", "fisheye"]);
    assert_one_line_error(&output, "--projection fisheye");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_turntable_split_into_parts_writes_the_whole_runs_files() {
    let dir = scratch("turntable-parts");
    let (whole, parts) = (dir.join("whole"), dir.join("parts"));
    std::fs::create_dir_all(&whole).unwrap();
    std::fs::create_dir_all(&parts).unwrap();
    let size = ["--width", "48", "--height", "32", "--turntable", "5"];
    let run = |out: &std::path::Path, extra: &[&str]| {
        let args = ["render", "-o", &format!("{}/", out.display())];
        gongbi(&[&args[..], &size, extra].concat())
    };
    assert!(run(&whole, &[]).status.success());
    for (start, end) in [("0", "1"), ("2", "2"), ("3", "4")] {
        let output = run(&parts, &["--start", start, "--end", end]);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    }
    for i in 0..5 {
        let name = format!("frame-{i:03}.png");
        let (a, b) =
            (std::fs::read(whole.join(&name)).unwrap(), std::fs::read(parts.join(&name)).unwrap());
        assert!(a == b, "{name}: the part's file differs from the whole run's");
    }
    // Only the frames asked for are written.
    let only = dir.join("only");
    let output = run(&only, &["--start", "3"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(String::from_utf8_lossy(&output.stderr).contains("wrote 2 frames"));
    assert!(!only.join("frame-002.png").exists() && only.join("frame-004.png").exists());
    assert_one_line_error(
        &run(&parts, &["--start", "3", "--end", "2"]),
        "--start 3 is after --end 2",
    );
    assert_one_line_error(
        &run(&parts, &["--end", "5"]),
        "--end 5: the turntable's frames are 0 to 4",
    );
    let lone = dir.join("x.png");
    let args = ["render", "-o", lone.to_str().unwrap(), "--start", "1"];
    let output = gongbi(&args);
    assert!(!output.status.success(), "--start without --turntable");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_svg_writes_the_frames_lines_and_a_turntable_one_per_frame() {
    let dir = scratch("svg");
    let (png, svg) = (dir.join("vase.png"), dir.join("vase.svg"));
    let size = ["--width", "160", "--height", "90"];
    let args = ["render", "-o", png.to_str().unwrap(), "--svg", svg.to_str().unwrap()];
    let output = gongbi(&[&args[..], &size].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<?xml") && text.contains("viewBox=\"0 0 160 90\""), "{text}");
    assert!(text.contains("<g id=\"silhouette\"") && text.matches("<path").count() > 3, "{text}");
    let folder = dir.join("turn/");
    let args = ["render", "-o", folder.to_str().unwrap(), "--turntable", "3", "--start", "1"];
    let output =
        gongbi(&[&args[..], &["--svg", dir.join("turn.svg").to_str().unwrap()], &size].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(!dir.join("turn-000.svg").exists(), "frame 0 is not in the part");
    for i in 1..3 {
        assert!(dir.join(format!("turn-{i:03}.svg")).exists(), "frame {i}'s SVG");
    }
    std::fs::remove_dir_all(&dir).ok();
}
