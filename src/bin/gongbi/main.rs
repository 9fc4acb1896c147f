//! `gongbi`: render models to PNG in the gongbi style, headless, time the passes, and report
//! on the device.

mod bench;
mod gallery;
mod output;
mod progress;
mod turntable;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use ash::vk;
use clap::{Parser, Subcommand};
use gongbi::{Camera, Context, ContextDesc, Renderer, RendererDesc, Scene, Style, View};

#[derive(Parser)]
#[command(
    name = "gongbi",
    version,
    about = "Chinese meticulous painting (工笔) rendering on Vulkan"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The most bytes a model file or material library may have (files are untrusted input:
    /// only regular files are read, each within its limits).
    #[arg(long, global = true, default_value_t = gongbi::LoadLimits::default().max_model_bytes)]
    max_file_size: u64,
    /// The most triangles a model may have.
    #[arg(long, global = true, default_value_t = gongbi::LoadLimits::default().max_triangles)]
    max_triangles: u64,
    /// The most pixels a texture may have (a larger one is a warning, its material used
    /// without it).
    #[arg(long, global = true, default_value_t = gongbi::LoadLimits::default().max_texture_pixels)]
    max_texture_pixels: u64,
}

/// The limits the command line's loads obey (`--max-file-size` and the others).
static LIMITS: std::sync::OnceLock<gongbi::LoadLimits> = std::sync::OnceLock::new();

fn limits() -> gongbi::LoadLimits {
    LIMITS.get().copied().unwrap_or_default()
}

#[derive(Subcommand)]
enum Command {
    /// Render a model (or the built-in scene) to a PNG (or JPEG).
    Render(RenderArgs),
    /// Time each pass on the GPU (timestamp queries), median over many frames.
    Bench(BenchArgs),
    /// Score the ink lines against the object-space truth: precision and recall of the
    /// screen-space silhouettes and creases against the mesh's visible silhouette and crease
    /// edges, depth-tested against the frame's own depth buffer.
    LineQuality(LineQualityArgs),
    /// Measure how broad the bands are: the step level regions of `--view steps`, how many
    /// are specks under 64 px, and the length of the band boundaries over the square root of
    /// the model's area in pixels.
    BandQuality(BandQualityArgs),
    /// Show the Vulkan device gongbi would use, its limits and what gongbi enables.
    Info,
    /// Render the README's gallery: the built-in scene in each preset, a contact sheet of
    /// every debug view, and a model when given.
    Gallery(gallery::GalleryArgs),
}

/// What a measuring command renders: a model, a size, a style, a camera.
#[derive(clap::Args)]
struct MeasuredFrame {
    /// A model: OBJ, or glTF 2.0 (.gltf, .glb). Without one: the built-in scene.
    model: Option<PathBuf>,
    /// Output width in pixels.
    #[arg(long, default_value_t = 1920)]
    width: u32,
    /// Output height in pixels.
    #[arg(long, default_value_t = 1080)]
    height: u32,
    /// The style: a preset (gongbi, paper) or a style file FILE.toml (see
    /// assets/styles/gongbi.toml).
    #[arg(long, default_value = "gongbi")]
    style: String,
    /// Read the camera from a JSON file (as written by `render --camera-out`), or `gltf` /
    /// `gltf:N` for a glTF model's first or Nth camera (from 0). Without one the model is
    /// framed centred, whatever the style's framing, so that the figures of
    /// different styles compare.
    #[arg(long)]
    camera: Option<PathBuf>,
    /// The projection: perspective, or ortho (parallel: the eye where the perspective
    /// camera's is, the view as tall as the perspective view at its target).
    #[arg(long, default_value = "perspective", value_name = "perspective|ortho")]
    projection: String,
}

impl MeasuredFrame {
    /// The scene, its camera, a context and a renderer with the scene uploaded.
    fn open(&self) -> Result<(Scene, Camera, Arc<Context>, Renderer), String> {
        let style = parse_style(&self.style)?;
        let (scene, cameras) = load_scene(self.model.as_deref())?;
        let centred = gongbi::camera::Framing::default();
        let framed = (&scene, cameras.as_slice());
        let camera = camera(self.camera.as_deref(), framed, self.width, self.height, &centred)?;
        let camera = projected(camera, &self.projection)?;
        let ctx = context()?;
        let renderer = renderer(&ctx, &scene, self.width, self.height, style)?;
        Ok((scene, camera, ctx, renderer))
    }
}

#[derive(clap::Args)]
struct LineQualityArgs {
    #[command(flatten)]
    frame: MeasuredFrame,
    /// A line pixel counts as found (or as true) within this many pixels of the other set.
    #[arg(long, default_value_t = 1.5)]
    tolerance: f32,
}

#[derive(clap::Args)]
struct BandQualityArgs {
    #[command(flatten)]
    frame: MeasuredFrame,
}

#[derive(clap::Args)]
struct BenchArgs {
    /// A model: OBJ, or glTF 2.0 (.gltf, .glb). Without one: the built-in scene.
    model: Option<PathBuf>,
    /// Instead of a model: a project-made benchmark scene of about this many triangles (a grid
    /// of smooth spheres, `gongbi::shapes::benchmark_scene`), e.g. 10000, 100000, 1000000.
    #[arg(long, conflicts_with = "model")]
    triangles: Option<usize>,
    /// Output width in pixels.
    #[arg(long, default_value_t = 1920)]
    width: u32,
    /// Output height in pixels.
    #[arg(long, default_value_t = 1080)]
    height: u32,
    /// The style: a preset (gongbi, paper) or a style file FILE.toml (see
    /// assets/styles/gongbi.toml).
    #[arg(long, default_value = "gongbi")]
    style: String,
    /// Frames to time (after 3 warm-up frames).
    #[arg(long, default_value_t = 30)]
    frames: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Read the camera from a JSON file (as written by `render --camera-out`), or `gltf` /
    /// `gltf:N` for a glTF model's first or Nth camera (from 0).
    #[arg(long)]
    camera: Option<PathBuf>,
    /// Draw the composite in one pass that computes every pixel, without its classes (the same
    /// picture): to measure what the classes save.
    #[arg(long)]
    no_classes: bool,
    /// Draw every back face, also where the view cannot see it (the same picture): to measure
    /// what culling the hidden ones saves.
    #[arg(long)]
    no_culling: bool,
    /// Render each frame in a host's frame with a depth buffer of its own (`D32_SFLOAT`, empty:
    /// the far end everywhere, gongbi's depth written back): to measure what the host's depth
    /// costs (the same picture).
    #[arg(long)]
    host_depth: bool,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// A model: OBJ (with its MTL and textures beside it) or glTF 2.0 (.gltf with its buffers
    /// and images, .glb). Without one: the built-in scene.
    model: Option<PathBuf>,
    /// The image to write: .png (or no extension) or .jpg/.jpeg, written whole or not at all
    /// (an existing file is replaced only once the new one is complete). With --turntable:
    /// `out.png` writes out-000.png, out-001.png, …; a folder (an existing one, or a path
    /// ending in /) gets frame-000.png, … inside.
    #[arg(short, long, default_value = "gongbi.png")]
    output: PathBuf,
    /// Output width in pixels.
    #[arg(long, default_value_t = 1920)]
    width: u32,
    /// Output height in pixels.
    #[arg(long, default_value_t = 1080)]
    height: u32,
    /// The style: a preset (gongbi, paper) or a style file FILE.toml (see
    /// assets/styles/gongbi.toml).
    #[arg(long, default_value = "gongbi")]
    style: String,
    /// What to show: final, normal, facet-normal, depth, ambient, curvature, steps, lines or distance.
    #[arg(long, default_value = "final")]
    view: String,
    /// What lies behind the model: silk (the style's ground) or transparent (alpha 0 where
    /// neither model nor ink is, the ink's coverage at its edges; PNG only). Default: the
    /// style's (`background` in a style file; silk in both presets).
    #[arg(long, value_name = "silk|transparent")]
    background: Option<String>,
    /// Read the camera from a JSON file (as written by --camera-out), or `gltf` / `gltf:N`
    /// for a glTF model's first or Nth camera (from 0).
    #[arg(long)]
    camera: Option<PathBuf>,
    /// Write the camera used to a JSON file (with --turntable: the first frame's).
    #[arg(long)]
    camera_out: Option<PathBuf>,
    /// Render N frames around the model instead of one: the camera orbits the target about
    /// the up axis, a full turn at the same distance and elevation, frame 0 the usual view.
    #[arg(long, value_name = "N")]
    turntable: Option<usize>,
    /// Also write the frame's visible lines as SVG (the mesh's own edges, chained and
    /// simplified, in the PNG's pixels; with --turntable one per frame, named as the images).
    #[arg(long, value_name = "FILE.svg")]
    svg: Option<PathBuf>,
    /// With --turntable: render only frames S..=E of the N-frame turn (from 0), with the
    /// whole run's names and pixels, so that machines or a job runner can split a turntable.
    #[arg(long, value_name = "S", requires = "turntable")]
    start: Option<usize>,
    /// With --turntable: the last frame to render (default N - 1). See --start.
    #[arg(long, value_name = "E", requires = "turntable")]
    end: Option<usize>,
    /// The projection: perspective, or ortho (parallel, as Chinese painting's scrolls are
    /// drawn: the eye where the perspective camera's is, the view as tall as the perspective
    /// view at its target). A camera file's own orthographic projection is kept either way.
    #[arg(long, default_value = "perspective", value_name = "perspective|ortho")]
    projection: String,
}

/// Prints the `log` crate's warnings and errors on stderr, one line each.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            let level = record.level().to_string().to_lowercase();
            eprintln!("gongbi: {level}: {}", record.args());
        }
    }

    fn flush(&self) {}
}

fn main() -> ExitCode {
    static LOGGER: StderrLog = StderrLog;
    let _ = log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Warn));
    let cli = Cli::parse();
    progress::install_interrupt();
    let _ = LIMITS.set(gongbi::LoadLimits {
        max_model_bytes: cli.max_file_size,
        max_triangles: cli.max_triangles,
        max_texture_pixels: cli.max_texture_pixels,
        ..gongbi::LoadLimits::default()
    });
    let result = match cli.command {
        Command::Render(args) => render(&args),
        Command::Bench(args) => run_bench(&args),
        Command::LineQuality(args) => line_quality(&args),
        Command::BandQuality(args) => band_quality(&args),
        Command::Info => info(),
        Command::Gallery(args) => gallery::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // Ctrl-C: whatever stopped, the command wrote no file.
        Err(_) if progress::cancelled() => {
            eprintln!("gongbi: {}", progress::CANCELLED);
            ExitCode::from(130)
        }
        Err(message) => {
            eprintln!("gongbi: error: {message}");
            ExitCode::FAILURE
        }
    }
}

pub(crate) fn context() -> Result<Arc<Context>, String> {
    Context::new(&ContextDesc::from_env()).map(Arc::new).map_err(|e| e.to_string())
}

/// The model (OBJ, glTF) or the built-in scene, and the cameras the file holds.
/// A load that takes longer than a second shows that it is loading, on a terminal.
pub(crate) fn load_scene(model: Option<&Path>) -> Result<(Scene, Vec<Camera>), String> {
    let name = model.map_or("the built-in scene".into(), |p| p.display().to_string());
    let shown = progress::Shown::new(format!("loading {name}"));
    let loaded = match model {
        Some(path) => gongbi::load_model(path, &limits()),
        None => gongbi::default_scene::load(),
    };
    shown.finish();
    progress::check()?;
    loaded.map(|(scene, report)| (scene, report.cameras)).map_err(|e| e.to_string())
}

/// The camera from `--camera` (a camera file, or `gltf` / `gltf:N` for the model's first or
/// Nth camera, counted from 0), or one that frames the scene as `framing` says.
pub(crate) fn camera(
    file: Option<&Path>,
    (scene, cameras): (&Scene, &[Camera]),
    width: u32,
    height: u32,
    framing: &gongbi::camera::Framing,
) -> Result<Camera, String> {
    if let Some(which) = file.and_then(|f| f.to_str()).and_then(|f| f.strip_prefix("gltf")) {
        let n = match which {
            "" => 0,
            _ => which
                .strip_prefix(':')
                .and_then(|n| n.parse::<usize>().ok())
                .ok_or_else(|| format!("--camera gltf{which}: expected gltf or gltf:N"))?,
        };
        return cameras.get(n).copied().ok_or_else(|| match cameras.len() {
            0 => "--camera gltf: the model has no perspective camera".to_owned(),
            k => format!("--camera gltf:{n}: the model has {k} camera(s), numbered from 0"),
        });
    }
    match file {
        Some(path) => {
            let limit = limits().max_image_bytes;
            let text = gongbi::files::read_regular_text(path, limit, gongbi::files::IMAGE_LIMIT)
                .map_err(|e| format!("{}: cannot read camera file: {e}", path.display()))?;
            Camera::from_json(&text, path).map_err(|e| e.to_string())
        }
        None => {
            let aspect = width as f32 / height.max(1) as f32;
            Camera::framing_scene_in(scene, aspect, framing)
                .ok_or_else(|| "the scene has no vertices".into())
        }
    }
}

/// `camera` with `--projection`'s projection: `ortho` makes it orthographic
/// ([`Camera::orthographic`]), `perspective` keeps it as it is.
pub(crate) fn projected(camera: Camera, projection: &str) -> Result<Camera, String> {
    match projection {
        "perspective" => Ok(camera),
        "ortho" | "orthographic" => Ok(camera.orthographic()),
        other => Err(format!("--projection {other} (allowed: perspective, ortho)")),
    }
}

/// An offscreen renderer with `scene` uploaded: a preparation that takes longer than a second
/// shows its stages on a terminal, and Ctrl-C stops it.
pub(crate) fn renderer(
    ctx: &Arc<Context>,
    scene: &Scene,
    width: u32,
    height: u32,
    style: Style,
) -> Result<Renderer, String> {
    let desc = RendererDesc {
        extent: vk::Extent2D { width, height },
        target_format: vk::Format::R8G8B8A8_SRGB,
        style,
        ..RendererDesc::default()
    };
    let mut renderer = Renderer::new(ctx.clone(), &desc).map_err(|e| e.to_string())?;
    let shown = progress::Shown::new("preparing");
    let report = |stage, share| shown.report(stage, share);
    let prep = gongbi::Preparation::new().progress(&report).cancel_on(&progress::CANCEL);
    renderer.set_scene_with(scene, &prep).map_err(|e| match e {
        gongbi::Error::Cancelled => progress::CANCELLED.to_owned(),
        e => e.to_string(),
    })?;
    shown.finish();
    Ok(renderer)
}

/// Fails a run whose validation layer spoke (only with `GONGBI_VALIDATION=1`).
pub(crate) fn check_validation(log: &gongbi::context::ValidationLog) -> Result<(), String> {
    match log.count() {
        0 => Ok(()),
        n => Err(format!("{n} validation messages (see above)")),
    }
}

fn run_bench(args: &BenchArgs) -> Result<(), String> {
    if args.frames == 0 {
        return Err("--frames 0: at least 1 frame".into());
    }
    let style = parse_style(&args.style)?;
    // Loading (parsing and preprocessing: welding, normals, curvature) and uploading are
    // timed by the wall clock, once.
    let started = std::time::Instant::now();
    let (scene, cameras) = match args.triangles {
        Some(n) if n == 0 || n > 20_000_000 => {
            return Err(format!("--triangles {n} (allowed: 1 to 20000000)"));
        }
        Some(n) => (gongbi::shapes::benchmark_scene(n).map_err(|e| e.to_string())?, Vec::new()),
        None => load_scene(args.model.as_deref())?,
    };
    let load_ms = started.elapsed().as_secs_f64() * 1e3;
    // Measurements frame alike whatever the style, so that their figures compare.
    let centred = gongbi::camera::Framing::default();
    let framed = (&scene, cameras.as_slice());
    let camera = camera(args.camera.as_deref(), framed, args.width, args.height, &centred)?;
    let ctx = context()?;
    let started = std::time::Instant::now();
    let mut renderer = renderer(&ctx, &scene, args.width, args.height, style)?;
    let upload_ms = started.elapsed().as_secs_f64() * 1e3;
    // The renderer's GPU memory: the frame's images and the scene (before the baseline's).
    let gpu_mib = ctx.memory_in_use().allocated_bytes as f64 / f64::from(1 << 20);
    if args.no_classes {
        renderer.set_composite_classes(false).map_err(|e| e.to_string())?;
    }
    renderer.set_cull_hidden_backs(!args.no_culling);
    let aspect = args.width as f32 / args.height as f32;
    let empty = vec![1.0f32; args.width as usize * args.height as usize];
    let host_depth = gongbi::HostDepthValues {
        values: &empty,
        view_proj: camera.proj(aspect) * camera.view(),
        write: true,
    };
    let host_depth = args.host_depth.then_some(&host_depth);
    let report = bench::run(&mut renderer, &camera, args.frames, host_depth)?;
    let extent = vk::Extent2D { width: args.width, height: args.height };
    let baseline = bench::baseline(&ctx, &scene, extent, &camera, args.frames)?;
    let device = &ctx.info().name;
    let triangles = renderer.triangle_count();
    let bandwidth = ctx.copy_bandwidth(256 << 20, 5).map_err(|e| e.to_string())?;
    let pixels = args.width as f64 * args.height as f64;
    // The passes this style does not run (their times are only their barriers).
    let run = renderer.passes_run();
    let skipped = |name: &str| match name {
        // The composite computes the shading: no frame runs the pass.
        "shading" => true,
        "edges" => !run.edges,
        "contours" => !run.contours,
        "distance" => !run.distance,
        _ => false,
    };
    // The floor of a pass: the bytes it must move over the copy bandwidth, in ms.
    let floor = |name: &str| {
        bench::PASS_BYTES_PER_PIXEL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, bytes)| bytes * pixels / (bandwidth * 1e9) * 1e3)
    };
    // The frame's floor: the sum of the floors of the passes it runs.
    let frame_floor: f64 = report
        .passes
        .iter()
        .filter(|(name, _)| !skipped(name))
        .filter_map(|(name, _)| floor(name))
        .sum();
    if args.json {
        let passes: serde_json::Map<_, _> =
            report.passes.iter().map(|(name, s)| (name.to_string(), s.median.into())).collect();
        let floors: serde_json::Map<_, _> = report
            .passes
            .iter()
            .filter(|(name, _)| !skipped(name))
            .filter_map(|(name, _)| floor(name).map(|f| (name.to_string(), f.into())))
            .collect();
        let skipped: Vec<_> =
            report.passes.iter().map(|(name, _)| *name).filter(|name| skipped(name)).collect();
        let json = serde_json::json!({
            "device": device,
            "host_depth": args.host_depth,
            "width": args.width,
            "height": args.height,
            "triangles": triangles,
            "frames": args.frames,
            "frame_ms": report.frame.median,
            "cpu_frame_ms": report.cpu_frame.median,
            "cpu_record_ms": report.cpu_record.median,
            "passes": passes,
            "skipped": skipped,
            "copy_bandwidth_gb_s": bandwidth,
            "floor_ms": floors,
            "frame_floor_ms": frame_floor,
            "baseline_forward_ms": baseline.median,
            "load_ms": load_ms,
            "upload_ms": upload_ms,
            "gpu_memory_mib": gpu_mib,
        });
        println!("{json}");
    } else {
        println!(
            "device {device}, {}x{}, {triangles} triangles, {} frames, copy bandwidth {bandwidth:.1} GB/s",
            args.width, args.height, args.frames
        );
        println!(
            "scene loaded (parsed and preprocessed) in {load_ms:.0} ms, renderer made and scene \
             uploaded in {upload_ms:.0} ms, {gpu_mib:.1} MiB of GPU memory"
        );
        println!(
            "{:<12} {:>10} {:>10} {:>10} {:>10} {:>8}",
            "pass", "median ms", "min ms", "max ms", "floor ms", "ratio"
        );
        for (name, s) in &report.passes {
            let (f, ratio) = match (skipped(name), floor(name)) {
                (true, _) => ("skipped".into(), "-".into()),
                (false, Some(f)) => (format!("{f:.2}"), format!("{:.1}x", s.median / f)),
                (false, None) => ("-".into(), "-".into()),
            };
            println!(
                "{name:<12} {:>10.3} {:>10.3} {:>10.3} {f:>10} {ratio:>8}",
                s.median, s.min, s.max
            );
        }
        let s = &report.frame;
        let ratio = s.median / frame_floor;
        println!(
            "{:<12} {:>10.3} {:>10.3} {:>10.3} {frame_floor:>10.2} {ratio:>7.1}x",
            "frame (GPU)", s.median, s.min, s.max
        );
        let s = &report.cpu_frame;
        println!("{:<12} {:>10.3} {:>10.3} {:>10.3}", "frame (CPU)", s.median, s.min, s.max);
        let s = &report.cpu_record;
        println!("{:<12} {:>10.3} {:>10.3} {:>10.3}", "record (CPU)", s.median, s.min, s.max);
        let (b, ratio) = (&baseline, report.frame.median / baseline.median);
        println!(
            "{:<12} {:>10.3} {:>10.3} {:>10.3}   frame / forward {ratio:.2}x",
            "forward", b.median, b.min, b.max
        );
    }
    drop(renderer);
    check_validation(&ctx.validation())
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let started = std::time::Instant::now();
    let view = View::from_name(&args.view).ok_or_else(|| {
        let names: Vec<_> = View::ALL.iter().map(|(_, n)| *n).collect();
        format!("unknown view {:?} (views: {})", args.view, names.join(", "))
    })?;
    let mut style = parse_style(&args.style)?;
    if let Some(background) = &args.background {
        style.background = match background.as_str() {
            "silk" => gongbi::style::Background::Silk,
            "transparent" => gongbi::style::Background::Transparent,
            other => return Err(format!("--background {other:?} (silk or transparent)")),
        };
    }
    let transparent = style.background != gongbi::style::Background::Silk;
    // The format is known before anything is opened, from the (first) file's extension.
    let frames = match args.turntable {
        Some(0) => return Err("--turntable 0: at least 1 frame".into()),
        Some(n) => {
            let (start, end) = (args.start.unwrap_or(0), args.end.unwrap_or(n - 1));
            if end >= n {
                return Err(format!("--end {end}: the turntable's frames are 0 to {}", n - 1));
            }
            if start > end {
                return Err(format!("--start {start} is after --end {end}"));
            }
            let svgs = match &args.svg {
                Some(svg) => Some(turntable::frame_paths(svg, n)?),
                None => None,
            };
            Some((turntable::frame_paths(&args.output, n)?, start..=end, svgs))
        }
        None => None,
    };
    let first = frames.as_ref().and_then(|(f, _, _)| f.first()).unwrap_or(&args.output);
    let format = output::format_of(first, transparent)?;
    let (scene, cameras) = load_scene(args.model.as_deref())?;
    let framed = (&scene, cameras.as_slice());
    let camera = camera(args.camera.as_deref(), framed, args.width, args.height, &style.framing)?;
    let camera = projected(camera, &args.projection)?;
    let ctx = context()?;
    let validation = ctx.validation();
    if let Some((paths, part, svgs)) = frames {
        {
            let mut renderer = renderer(&ctx, &scene, args.width, args.height, style)?;
            renderer.set_view(view).map_err(|e| e.to_string())?;
            // The camera turns about the model's centre (its target without a framing offset
            // or a camera file of the user's).
            let pivot = match args.camera {
                Some(_) => camera.target,
                None => scene.bounds().map_or(camera.target, |b| b.center()),
            };
            let svg = svgs.as_deref().map(|s| (s, &scene));
            let frames = (&paths[..], part.clone(), svg);
            turntable::render(&mut renderer, (&camera, pivot), frames, format)?;
        }
        write_camera(args, &camera)?;
        check_validation(&validation)?;
        let folder = paths[0].parent().filter(|p| !p.as_os_str().is_empty());
        eprintln!(
            "gongbi: wrote {} frames in {} ({}×{}, {:.1} s)",
            part.count(),
            folder.map_or(".".into(), |p| p.display().to_string()),
            args.width,
            args.height,
            started.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let image = {
        let mut renderer = renderer(&ctx, &scene, args.width, args.height, style)?;
        renderer.set_view(view).map_err(|e| e.to_string())?;
        let image = renderer.render(&camera).map_err(|e| e.to_string())?;
        if let Some(svg) = &args.svg {
            write_svg(&renderer, &scene, &camera, svg)?;
        }
        image
    };
    drop(ctx);
    progress::check()?;
    output::write_image(&args.output, &image, format)?;
    write_camera(args, &camera)?;
    check_validation(&validation)?;
    eprintln!(
        "gongbi: wrote {} ({}×{}, {:.1} s)",
        args.output.display(),
        args.width,
        args.height,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `--svg`: the lines of the frame `renderer` just rendered of `scene` from `camera`, as it
/// drew them: its brush strokes, and its screen-space outlines found on the mesh against its
/// own depth buffer.
pub(crate) fn write_svg(
    renderer: &Renderer,
    scene: &Scene,
    camera: &Camera,
    path: &Path,
) -> Result<(), String> {
    let g = renderer.read_gbuffer().map_err(|e| e.to_string())?;
    let strokes = renderer.read_strokes().map_err(|e| e.to_string())?;
    let depth: Vec<f32> = g.surface.iter().map(|s| s[0]).collect();
    let style = renderer.style();
    let size = (g.width, g.height);
    let lines = gongbi::vector::VectorLines::of_frame(scene, camera, size, &depth, style, &strokes);
    output::write_text(path, &lines.to_svg(style), "SVG")
}

/// `--camera-out`: the camera as JSON.
fn write_camera(args: &RenderArgs, camera: &Camera) -> Result<(), String> {
    if let Some(path) = &args.camera_out {
        let json = serde_json::to_string_pretty(&camera.to_file(args.width, args.height))
            .map_err(|e| e.to_string())?;
        output::write_text(path, &(json + "\n"), "camera file")?;
    }
    Ok(())
}

/// `--style`: a preset or a style file.
fn parse_style(name: &str) -> Result<Style, String> {
    Style::from_preset_or_file(name).map_err(|e| e.to_string())
}

fn line_quality(args: &LineQualityArgs) -> Result<(), String> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        return Err(format!("--tolerance {}: a distance in pixels, 0 or more", args.tolerance));
    }
    let (scene, camera, ctx, mut renderer) = args.frame.open()?;
    let quality =
        gongbi::ground_truth::line_quality(&mut renderer, &scene, &camera, args.tolerance)
            .map_err(|e| e.to_string())?;
    println!(
        "{}x{}, {} triangles, tolerance {} px",
        args.frame.width,
        args.frame.height,
        scene.triangle_count(),
        args.tolerance
    );
    println!(
        "{:<11} {:>9} {:>7} {:>12} {:>11}",
        "line", "precision", "recall", "found px", "truth px"
    );
    for (name, pr) in [("silhouette", quality.silhouette), ("crease", quality.crease)] {
        println!(
            "{name:<11} {:>9.3} {:>7.3} {:>12} {:>11}",
            pr.precision, pr.recall, pr.found, pr.truth
        );
    }
    drop(renderer);
    check_validation(&ctx.validation())
}

fn band_quality(args: &BandQualityArgs) -> Result<(), String> {
    let (scene, camera, ctx, mut renderer) = args.frame.open()?;
    let q = gongbi::bands::measure(&mut renderer, &camera).map_err(|e| e.to_string())?;
    let (width, height) = (args.frame.width, args.frame.height);
    println!("{width}x{height}, {} triangles", scene.triangle_count());
    println!(
        "model {} px, {} band regions, {} under {} px, boundary {} px = {:.1} x sqrt(area)",
        q.area_px,
        q.regions,
        q.small_regions,
        gongbi::bands::SMALL_REGION_PX,
        q.boundary_px,
        q.boundary_ratio()
    );
    drop(renderer);
    check_validation(&ctx.validation())
}

fn info() -> Result<(), String> {
    let ctx = context()?;
    let info = ctx.info();
    let version = |v: u32| {
        format!(
            "{}.{}.{}",
            vk::api_version_major(v),
            vk::api_version_minor(v),
            vk::api_version_patch(v)
        )
    };
    println!("device:      {} ({:?})", info.name, info.device_type);
    println!("driver:      {}", info.driver);
    println!("vulkan:      {}", version(info.api_version));
    println!("max image:   {} px", info.max_image_dimension_2d);
    println!(
        "memory:      {:.1} GB (the largest device-local heap)",
        info.device_memory_bytes as f64 / 1e9
    );
    match info.timestamps {
        true => println!("timestamps:  yes, {} ns per tick", info.timestamp_period_ns),
        false => println!("timestamps:  no (per-pass GPU times unavailable)"),
    }
    println!("features:    {}", info.enabled_features.join(", "));
    println!(
        "validation:  {}",
        if info.validation { "on" } else { "off (GONGBI_VALIDATION=1 turns it on)" }
    );
    Ok(())
}
