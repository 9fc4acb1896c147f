//! The winit demo under Xvfb (SPEC §8): a `--frames` run with a scripted resize in the middle
//! saves its screenshot, which must match a headless render of the same scene, camera and
//! size; real input sent with xdotool turns the key light; and bad input ends it with one line
//! on stderr. The Xvfb tests are skipped, with a message, where no X server can be started or
//! xdotool is missing (`scripts/setup.sh` installs both).
//!
//! The metric: the largest difference of any channel of any pixel, in 8-bit steps. The
//! tolerance is 1 step (1/255): both paths run the same passes on the same device, and the
//! composite writes the same linear colour, which the hardware encodes to sRGB for the
//! swapchain's `B8G8R8A8_SRGB` as for the offscreen `R8G8B8A8_SRGB`, so the images are
//! expected to be identical; the step allows for a swapchain format that encodes in the shader.

#![cfg(feature = "window")]

mod common;

#[path = "../examples/demo/orbit.rs"]
mod orbit;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use gongbi::{Camera, Style};

/// The largest per-channel difference allowed, in 8-bit steps.
const TOLERANCE: u8 = 1;

/// The demo example, built by `cargo test` beside this test's binary.
fn demo_binary() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's own path");
    let profile_dir = exe.parent().and_then(Path::parent).expect("target/<profile>/deps");
    let demo = profile_dir.join("examples").join(format!("demo{}", std::env::consts::EXE_SUFFIX));
    assert!(
        demo.exists(),
        "{} is missing: `cargo test` builds it (or `cargo build --example demo`)",
        demo.display()
    );
    demo
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gongbi-demo-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// An Xvfb server of our own, killed when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    /// Starts `Xvfb -screen 0 1024x768x24` on a free display (`-displayfd` picks it and says
    /// when the server is ready), or says why it cannot.
    fn start() -> Result<Xvfb, String> {
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("cannot run Xvfb ({e}); scripts/setup.sh installs it"))?;
        let stdout = child.stdout.take().expect("piped stdout");
        let (send, receive) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let _ = BufReader::new(stdout).read_line(&mut line);
            let _ = send.send(line);
        });
        match receive.recv_timeout(Duration::from_secs(20)) {
            Ok(line) if line.trim().parse::<u32>().is_ok() => {
                Ok(Xvfb { child, display: format!(":{}", line.trim()) })
            }
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                Err("Xvfb started but reported no display".into())
            }
        }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Runs the demo with `args`, validation on, killing it after `limit`.
fn run_demo(args: &[&str], display: Option<&str>, limit: Duration) -> Output {
    let mut command = Command::new(demo_binary());
    command.args(args).env("GONGBI_VALIDATION", "1").stdin(Stdio::null());
    match display {
        Some(display) => command.env("DISPLAY", display),
        None => command.env_remove("DISPLAY"),
    };
    let mut child = command.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let output = child.wait_with_output().unwrap();
            panic!(
                "the demo ran past {} s; stderr:\n{}",
                limit.as_secs(),
                String::from_utf8_lossy(&output.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn demo_screenshot_after_a_resize_matches_the_headless_render() {
    screenshot_after_a_resize_matches_the_headless_render(None);
}

#[test]
fn demo_with_object_lines_matches_the_headless_render() {
    // The contour pass's cull and indirect draw through the swapchain's frames in flight.
    screenshot_after_a_resize_matches_the_headless_render(Some("assets/styles/object-lines.toml"));
}

/// Runs the demo with `style_file` (or its default style), resized during the run, and
/// compares its last frame with a headless render of the same style and camera.
fn screenshot_after_a_resize_matches_the_headless_render(style_file: Option<&str>) {
    let xvfb = match Xvfb::start() {
        Ok(xvfb) => xvfb,
        Err(why) => {
            eprintln!("skipped: no X server for the demo: {why}");
            return;
        }
    };
    let dir = scratch(if style_file.is_some() { "resize-styled" } else { "resize" });
    let style_path = style_file.map(|f| Path::new(env!("CARGO_MANIFEST_DIR")).join(f));
    let style = match &style_path {
        Some(path) => Style::load(path).unwrap(),
        None => Style::default(),
    };
    let (width, height) = (400, 300);
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, width as f32 / height as f32).unwrap();
    let camera_path = dir.join("camera.json");
    let json = serde_json::to_string_pretty(&camera.to_file(width, height)).unwrap();
    std::fs::write(&camera_path, json).unwrap();
    let shot = dir.join("demo.png");

    // Starts at another size and aspect, resized before frame 4 of 10.
    let style_args: Vec<&str> = match &style_path {
        Some(path) => vec!["--style", path.to_str().unwrap()],
        None => Vec::new(),
    };
    let output = run_demo(
        &[
            &style_args[..],
            &[
                "--width",
                "320",
                "--height",
                "200",
                "--camera",
                camera_path.to_str().unwrap(),
                "--frames",
                "10",
                "--resize-at",
                "4",
                &format!("{width}x{height}"),
                "--screenshot",
                shot.to_str().unwrap(),
            ],
        ]
        .concat(),
        Some(&xvfb.display),
        Duration::from_secs(300),
    );
    drop(xvfb);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    // Any validation message is printed on stderr and makes the demo exit 1 with the count.
    assert!(output.status.success(), "demo failed ({}):\n{stderr}", output.status);
    assert!(stderr.is_empty(), "the demo printed on stderr (validation?):\n{stderr}");
    eprintln!("{stdout}");
    assert!(stdout.contains(&format!("last {width}x{height}")), "{stdout}");
    assert!(!stdout.contains(" 0 swapchain recreations"), "the resize recreated nothing: {stdout}");

    let actual = image::open(&shot).unwrap().to_rgba8();
    let ctx = common::context();
    let text = std::fs::read_to_string(&camera_path).unwrap();
    let camera = Camera::from_json(&text, &camera_path).unwrap();
    let expected = {
        let mut renderer = common::renderer(&ctx, &scene, width, height, style);
        renderer.render(&camera).unwrap()
    };
    common::assert_silent(&ctx.validation());
    assert_eq!(actual.dimensions(), expected.dimensions());

    let mut max = 0u8;
    let mut differing = 0usize;
    let mut difference = image::RgbaImage::new(width, height);
    for ((a, e), d) in actual.pixels().zip(expected.pixels()).zip(difference.pixels_mut()) {
        let channel = (0..4).map(|c| a.0[c].abs_diff(e.0[c])).max().unwrap_or(0);
        max = max.max(channel);
        differing += usize::from(channel > 0);
        let v = channel.saturating_mul(64);
        *d = image::Rgba([v, v, v, 255]);
    }
    eprintln!(
        "demo vs headless: max channel difference {max}/255, {differing} of {} pixels differ",
        width * height
    );
    if max > TOLERANCE {
        expected.save(dir.join("expected.png")).unwrap();
        difference.save(dir.join("difference.png")).unwrap();
        panic!(
            "the demo's screenshot differs from the headless render by up to {max}/255 \
             (tolerance {TOLERANCE}/255) in {differing} pixels; see {}",
            dir.display()
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A failed run: exit 1, one line on stderr naming the problem, no panic. Needs no X server:
/// without one the demo reports the model's own error before the missing window.
fn assert_one_line_error(output: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line expected, got: {stderr}");
    assert!(stderr.starts_with("demo: error: ") && stderr.contains(needle), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn demo_with_a_bad_model_says_so_in_one_line() {
    let dir = scratch("bad");
    let missing = dir.join("missing.obj");
    let output = run_demo(&[missing.to_str().unwrap()], None, Duration::from_secs(60));
    assert_one_line_error(&output, "missing.obj");

    let broken = dir.join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let output = run_demo(&[broken.to_str().unwrap()], None, Duration::from_secs(60));
    assert_one_line_error(&output, "broken.obj");

    let style = dir.join("loud.toml");
    std::fs::write(&style, "[lines.silhouette]\nwidth = 9\n").unwrap();
    let output = run_demo(&["--style", style.to_str().unwrap()], None, Duration::from_secs(60));
    assert_one_line_error(&output, "loud.toml:2:9: lines.silhouette.width: 9 (allowed");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn demo_without_a_display_says_so_in_one_line() {
    let output = run_demo(&["--frames", "1"], None, Duration::from_secs(60));
    assert_one_line_error(&output, "window");
}

#[test]
fn demo_reloads_its_style_file_when_it_changes() {
    let xvfb = match Xvfb::start() {
        Ok(xvfb) => xvfb,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let dir = scratch("reload");
    let style = dir.join("style.toml");
    let screenshot = dir.join("last.png");
    // A plain ground, so the corner pixel is the ground colour exactly.
    std::fs::write(&style, "preset = \"paper\"\npaper_color = \"#204060\"\n").unwrap();
    let (style_arg, shot_arg) =
        (style.to_str().unwrap().to_owned(), screenshot.to_str().unwrap().to_owned());
    let display = xvfb.display.clone();
    // ~13 ms a frame at this size on lavapipe: 400 frames run ~5 s, the change lands after 2.
    let demo = std::thread::spawn(move || {
        let args = [
            "--frames",
            "400",
            "--width",
            "64",
            "--height",
            "48",
            "--style",
            &style_arg,
            "--screenshot",
            &shot_arg,
        ];
        run_demo(&args, Some(&display), Duration::from_secs(120))
    });
    std::thread::sleep(Duration::from_secs(2));
    std::fs::write(&style, "preset = \"paper\"\npaper_color = \"#C08040\"\n").unwrap();
    let output = demo.join().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "demo failed: {stderr}");
    assert!(stderr.contains("reloaded style.toml"), "no reload reported: {stderr}");
    let corner = image::open(&screenshot).unwrap().to_rgba8().get_pixel(0, 0).0;
    assert_eq!(&corner[..3], &[0xC0, 0x80, 0x40], "the last frame has the reloaded ground");
    std::fs::remove_dir_all(&dir).ok();
}

/// Real input under Xvfb, sent with xdotool: Shift and a left drag turn the key light — the
/// frame's shading changes and its camera does not (every pixel that differs is geometry in a
/// headless G-buffer from the same camera) — while a plain left drag orbits, a right drag pans
/// and the wheel zooms (pixels off the model change); 8, P, O and L switch the view, the style, the silhouettes and the line method
/// (the title says so); S saves the screenshots, Esc ends the demo, and no validation message
/// is printed. Skipped, with a message, without Xvfb or xdotool (`scripts/setup.sh` installs
/// both).
#[test]
fn the_demo_answers_real_mouse_and_keys() {
    let xvfb = match Xvfb::start() {
        Ok(xvfb) => xvfb,
        Err(why) => {
            eprintln!("skipped: no X server for the demo: {why}");
            return;
        }
    };
    if Command::new("xdotool").arg("version").output().is_err() {
        eprintln!("skipped: no xdotool to send input (scripts/setup.sh installs it)");
        return;
    }
    let dir = scratch("light-drag");
    let (width, height) = (160, 120);
    let (scene, _) = gongbi::default_scene::load().unwrap();
    let camera = Camera::framing_scene(&scene, width as f32 / height as f32).unwrap();
    let camera_path = dir.join("camera.json");
    let json = serde_json::to_string_pretty(&camera.to_file(width, height)).unwrap();
    std::fs::write(&camera_path, json).unwrap();
    let shot = dir.join("shot.png");
    let mut demo = Command::new(demo_binary())
        .args(["--width", &width.to_string(), "--height", &height.to_string()])
        .args(["--camera", camera_path.to_str().unwrap(), "--screenshot", shot.to_str().unwrap()])
        .env("DISPLAY", &xvfb.display)
        .env("GONGBI_VALIDATION", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let xdotool = |args: &[&str]| {
        let output =
            Command::new("xdotool").args(args).env("DISPLAY", &xvfb.display).output().unwrap();
        assert!(output.status.success(), "xdotool {args:?}: {output:?}");
        String::from_utf8_lossy(&output.stdout).trim().to_string()
    };
    fn until(what: &str, mut done: impl FnMut() -> bool) {
        let start = Instant::now();
        while !done() {
            assert!(start.elapsed() < Duration::from_secs(120), "timed out waiting for {what}");
            std::thread::sleep(Duration::from_millis(100));
        }
    }
    let mut window = String::new();
    until("the demo's window", || {
        // `search` fails until the window is there, so not through `xdotool`.
        let found = Command::new("xdotool")
            .args(["search", "--onlyvisible", "--name", "^gongbi"])
            .env("DISPLAY", &xvfb.display)
            .output()
            .unwrap();
        window = String::from_utf8_lossy(&found.stdout).lines().next().unwrap_or("").into();
        !window.is_empty()
    });
    // The window opens before the model is loaded and prepared and answers the mouse and
    // keys only once the model is painted: the title then names its view, style and lines.
    until("the model in the window", || xdotool(&["getwindowname", &window]).contains(" · "));
    // The pointer over the window, and the keyboard's focus on it.
    xdotool(&["mousemove", "--window", &window, "40", "60"]);
    xdotool(&["windowfocus", "--sync", &window]);
    let snap = || {
        std::fs::remove_file(&shot).ok();
        xdotool(&["key", "s"]);
        let mut image = None;
        until("the screenshot", || {
            image = image::open(&shot).ok().map(|i| i.to_rgba8());
            image.is_some()
        });
        image.unwrap()
    };
    // Presses `down`, moves the pointer `steps` times by (`dx`, `dy`), releases with `up`.
    let drag = |down: &[&str], (dx, dy): (i32, i32), steps: usize, up: &[&str]| {
        xdotool(down);
        for _ in 0..steps {
            xdotool(&["mousemove_relative", "--", &dx.to_string(), &dy.to_string()]);
        }
        xdotool(up);
    };
    let before = snap();
    drag(&["keydown", "shift", "mousedown", "1"], (10, 0), 8, &["mouseup", "1", "keyup", "shift"]);
    let after = snap();
    // A plain drag (back across the window) orbits: the model moves on the ground.
    drag(&["mousedown", "1"], (-10, 0), 8, &["mouseup", "1"]);
    let orbited = snap();
    // A right drag pans, the wheel zooms.
    drag(&["mousedown", "3"], (0, 10), 4, &["mouseup", "3"]);
    let panned = snap();
    xdotool(&["click", "--repeat", "3", "4"]);
    let zoomed = snap();
    for (key, shown) in
        [("8", " — lines · "), ("p", " · paper · "), ("o", " lines -cm "), ("l", "(object)")]
    {
        xdotool(&["key", key]);
        until(&format!("the title to show {shown:?} after {key}"), || {
            xdotool(&["getwindowname", &window]).contains(shown)
        });
    }
    xdotool(&["key", "Escape"]);
    until("the demo to exit", || demo.try_wait().unwrap().is_some());
    let output = demo.wait_with_output().unwrap();
    drop(xvfb);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "demo failed ({}):\n{stderr}", output.status);
    assert!(stderr.is_empty(), "the demo printed on stderr (validation?):\n{stderr}");

    let ctx = common::context();
    let mut renderer = common::renderer(&ctx, &scene, width, height, Style::default());
    renderer.render(&camera).unwrap();
    let depth: Vec<f32> = renderer.read_gbuffer().unwrap().surface.iter().map(|s| s[0]).collect();
    common::assert_silent(&ctx.validation());
    let (mut changed, mut off_geometry) = (0, 0);
    for (i, (a, b)) in before.pixels().zip(after.pixels()).enumerate() {
        if a != b {
            changed += 1;
            off_geometry += usize::from(depth[i] <= 0.0);
        }
    }
    eprintln!("{changed} pixels changed, {off_geometry} of them off the model");
    assert!(changed > 200, "the drag changed {changed} pixels");
    assert_eq!(off_geometry, 0, "the camera moved: pixels off the model changed");
    // Each camera move changes pixels off the model (in the first camera's G-buffer).
    let off_model = |a: &image::RgbaImage, b: &image::RgbaImage| {
        let pairs = a.pixels().zip(b.pixels()).zip(&depth);
        pairs.filter(|((a, b), &d)| a != b && d <= 0.0).count()
    };
    for (what, from, to) in
        [("orbit", &after, &orbited), ("pan", &orbited, &panned), ("zoom", &panned, &zoomed)]
    {
        let moved = off_model(from, to);
        assert!(moved > 50, "the {what} left the model where it was ({moved} pixels off it)");
    }
    std::fs::remove_dir_all(&dir).ok();
}
