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
    assert!(output.stderr.is_empty(), "{}", String::from_utf8_lossy(&output.stderr));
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
fn info_names_the_device() {
    let output = gongbi(&["info"]);
    assert!(output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("device:") && stdout.contains("dynamicRendering"), "{stdout}");
    assert!(stdout.contains("validation:  on"), "{stdout}");
}
